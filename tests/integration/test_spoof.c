/* test_spoof: forged datagrams into a live match, written with a raw socket.
 *
 * A victim fights a server bot, pressing nothing. While the match runs, an
 * attacker who can write any source address (here a raw socket, as root;
 * SOCK_RAW with IP_HDRINCL) sends fightd datagrams from the victim's address
 * and port, with the victim's ENet peer id and session bits and the sequence
 * numbers ENet expects next: well-formed ENet commands that ENet hands to
 * fightd as the victim's own. What they carry: inputs pressing attack 1 (on
 * the tick channel), something shaped like a sealed input, and a `leave`
 * (on the reliable channel: the victim would concede). The attacker reads
 * the peer id, session and sequence numbers from the victim's ENet state,
 * which is what a sniffer on the path would read off the victim's own
 * datagrams.
 *
 * None of it may count: the match runs to its time, the stored replay holds
 * no input of the victim's but 0 and verifies to the hash the victim saw,
 * and fightd's log says every forged datagram was dropped unopened. Where
 * raw sockets are refused (not root, no CAP_NET_RAW) the forging case says
 * NOT RUN with the reason and passes; the match itself still runs. */
#define _DEFAULT_SOURCE
#include "test_util.h"

#include "harness.h"
#include "match_util.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#define ROUND_S 5 /* one round of ROUND_S seconds: idle fighters go to time */

static Harness server;
static char db_path[512];
static Rig rig;
static MuFighter victim;
static MuFighter reader; /* fetches the replay: the victim's reliable channel is the attacker's now */

static int setup(void **state)
{
    (void)state;
    harness_private_config("spoof");
    harness_db_path(db_path, sizeof db_path, "spoof.db");
    test_load_rig(&rig);
    if (harness_start(&server, db_path, NULL))
        fail_msg("fightd did not start");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    harness_stop(&server);
    return 0;
}

/* ---- the attacker ---- */

typedef struct Forger {
    int fd;              /* the raw socket, or -1 */
    char why[128];       /* why there is none */
    struct in_addr from; /* the victim's address and port, network order */
    uint16_t from_port;
    uint16_t to_port; /* fightd's */
    uint16_t unreliable_next, reliable_next; /* the sequence numbers to use next */
    int sent;                                /* forged datagrams written */
} Forger;

static void forger_open(Forger *f)
{
    memset(f, 0, sizeof *f);
    f->fd = socket(AF_INET, SOCK_RAW, IPPROTO_RAW); /* IPPROTO_RAW: IP_HDRINCL is implied */
    if (f->fd < 0) {
        snprintf(f->why, sizeof f->why, "raw sockets are refused here (%s): run as root",
                 strerror(errno));
        return;
    }
    int on = 1;
    if (setsockopt(f->fd, IPPROTO_IP, IP_HDRINCL, &on, sizeof on) != 0) {
        snprintf(f->why, sizeof f->why, "IP_HDRINCL is refused (%s)", strerror(errno));
        close(f->fd);
        f->fd = -1;
    }
}

static void put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v >> 8); /* ENet's headers are big-endian (network order) */
    p[1] = (uint8_t)v;
}

/* One UDP datagram from the victim's address and port to fightd, holding
 * one ENet command on channel that carries payload: the victim's peer id
 * and session, reliably or not with the sequence numbers ENet expects. */
static void forge(Forger *f, const ENetPeer *peer, int channel, int reliable,
                  const uint8_t *payload, size_t n)
{
    uint8_t dgram[sizeof(struct iphdr) + sizeof(struct udphdr) + 512];
    memset(dgram, 0, sizeof dgram);
    uint8_t *enet = dgram + sizeof(struct iphdr) + sizeof(struct udphdr);
    size_t len = 0;
    /* The protocol header: peer id, session bits, "sent time follows". */
    uint16_t id = (uint16_t)(peer->outgoingPeerID |
                             (peer->outgoingSessionID << ENET_PROTOCOL_HEADER_SESSION_SHIFT) |
                             ENET_PROTOCOL_HEADER_FLAG_SENT_TIME);
    put16(enet, id);
    put16(enet + 2, (uint16_t)enet_time_get());
    len = 4;
    const ENetChannel *ch = &peer->channels[channel];
    if (reliable) {
        /* The next reliable sequence number of the channel, acknowledged. */
        uint16_t seq = (uint16_t)(ch->outgoingReliableSequenceNumber + 1);
        if ((int16_t)(f->reliable_next - seq) > 0)
            seq = f->reliable_next;
        f->reliable_next = (uint16_t)(seq + 1);
        enet[len++] = ENET_PROTOCOL_COMMAND_SEND_RELIABLE | ENET_PROTOCOL_COMMAND_FLAG_ACKNOWLEDGE;
        enet[len++] = (uint8_t)channel;
        put16(enet + len, seq);
        len += 2;
    } else {
        /* An unreliable one ahead of the victim's own (which ENet then
         * takes for old ones and drops: the victim idles, nothing lost). */
        uint16_t seq = (uint16_t)(ch->outgoingUnreliableSequenceNumber + 20);
        if ((int16_t)(f->unreliable_next - seq) > 0)
            seq = f->unreliable_next;
        f->unreliable_next = (uint16_t)(seq + 1);
        enet[len++] = ENET_PROTOCOL_COMMAND_SEND_UNRELIABLE;
        enet[len++] = (uint8_t)channel;
        put16(enet + len, ch->outgoingReliableSequenceNumber);
        len += 2;
        put16(enet + len, seq);
        len += 2;
    }
    put16(enet + len, (uint16_t)n);
    len += 2;
    assert_true(len + n <= 512);
    memcpy(enet + len, payload, n);
    len += n;
    /* The IP and UDP headers: the kernel fills the IP checksum and length;
     * a UDP checksum of 0 means none. */
    struct iphdr *ip = (struct iphdr *)dgram;
    ip->version = 4;
    ip->ihl = 5;
    ip->ttl = 64;
    ip->protocol = IPPROTO_UDP;
    ip->saddr = f->from.s_addr;
    ip->daddr = htonl(INADDR_LOOPBACK);
    size_t total = sizeof(struct iphdr) + sizeof(struct udphdr) + len;
    ip->tot_len = htons((uint16_t)total);
    struct udphdr *udp = (struct udphdr *)(dgram + sizeof(struct iphdr));
    udp->source = f->from_port;
    udp->dest = htons(f->to_port);
    udp->len = htons((uint16_t)(sizeof(struct udphdr) + len));
    struct sockaddr_in to;
    memset(&to, 0, sizeof to);
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (sendto(f->fd, dgram, total, 0, (struct sockaddr *)&to, sizeof to) != (ssize_t)total)
        fail_msg("raw sendto: %s", strerror(errno));
    f->sent++;
}

/* ---- the match ---- */

static int past_tick(void *ctx)
{
    const uint32_t *tick = ctx;
    const ClSnapshot *s = cl_match_snapshot(&victim.net, 0);
    return cl_match(&victim.net)->phase == CL_MATCH_LIVE && s && s->tick >= *tick;
}

/* The N of "disconnected ("name") (N datagrams dropped unopened)" in the
 * log: what fightd dropped of the connection's, or -1 for nothing. */
static long unopened_at_disconnect(const char *name)
{
    char before[96];
    snprintf(before, sizeof before, "disconnected (\"%s\") (", name);
    return harness_log_number(&server, before, " datagrams dropped unopened");
}

static void test_forged_datagrams_change_nothing(void **state)
{
    (void)state;
    Forger forger;
    forger_open(&forger);
    mu_player(&victim, server.server, NULL, "victim");
    victim.input = mu_input_const; /* presses nothing, every tick */
    Err e;
    assert_int_equal(mu_queue(&victim, PROTO_QUEUE_BOT, "defensive", 1, ROUND_S, &e), 0);
    MuFighter *one[1] = {&victim};
    uint32_t at = 40;
    assert_true(mu_until(one, 1, past_tick, &at, 10000));
    const ClMatch *m = cl_match(&victim.net);
    uint64_t match_id = m->start.match_id;
    if (forger.fd >= 0) {
        struct sockaddr_in local;
        socklen_t sl = sizeof local;
        assert_int_equal(getsockname((int)victim.net.host->socket, (struct sockaddr *)&local, &sl),
                         0);
        forger.from.s_addr = htonl(INADDR_LOOPBACK);
        forger.from_port = local.sin_port;
        forger.to_port = (uint16_t)server.port;
        for (int round = 0; round < 5; round++) {
            const ClSnapshot *s = cl_match_snapshot(&victim.net, 0);
            /* An input pressing attack 1 for the coming ticks, as the
             * codec writes it: what the victim's own would look like. */
            ProtoMsg in;
            memset(&in, 0, sizeof in);
            in.type = PROTO_INPUT;
            in.u.input.match_id = match_id;
            in.u.input.tick = s->tick + 12;
            in.u.input.count = PROTO_INPUT_HISTORY;
            memset(in.u.input.input, INPUT_SLOT1, PROTO_INPUT_HISTORY);
            uint8_t buf[PROTO_MAX_MESSAGE];
            size_t len = 0;
            assert_int_equal(proto_encode(&in, buf, sizeof buf, &len, &e), 0);
            forge(&forger, victim.net.peer, PROTO_CHANNEL_TICK, 0, buf, len);
            /* The same bytes dressed as an envelope: a type 43, a counter
             * ahead, the input and 16 bytes of a tag nobody can make. */
            uint8_t fake[256];
            fake[0] = 43;
            for (int i = 1; i < 9; i++)
                fake[i] = (uint8_t)(i == 1 ? 200 + round : 0);
            memcpy(fake + 9, buf, len);
            memset(fake + 9 + len, 0xA5, 16);
            forge(&forger, victim.net.peer, PROTO_CHANNEL_TICK, 0, fake, 9 + len + 16);
            /* A leave, on the reliable channel: the victim would concede. */
            ProtoMsg leave;
            memset(&leave, 0, sizeof leave);
            leave.type = PROTO_LEAVE;
            leave.request_id = 9000u + (uint32_t)round;
            assert_int_equal(proto_encode(&leave, buf, sizeof buf, &len, &e), 0);
            forge(&forger, victim.net.peer, PROTO_CHANNEL_RELIABLE, 1, buf, len);
            /* A match that ended here took the leave: the checks below say so. */
            at = s->tick + 15;
            if (!mu_until(one, 1, past_tick, &at, 10000))
                break;
        }
    } else {
        printf("NOT RUN: the forged datagrams: %s\n", forger.why);
    }
    assert_int_equal(mu_drive(one, 1, 30000), 0);
    /* The match went to its time: no forfeit, no leave. */
    const ProtoMatchEnd *end = &victim.end;
    assert_int_equal(end->match_id, match_id);
    if (end->result.outcome != PROTO_OUTCOME_FINISHED)
        fail_msg("the match ended early (%s): a forged leave was acted on", end->text);
    assert_int_equal(end->result.reason, PROTO_END_TIME);
    assert_int_equal(end->stored, 1);
    /* The replay: the victim pressed nothing, ever; it re-simulates to the
     * hash of match_end and of the last snapshot the victim saw. */
    mu_player(&reader, server.server, NULL, "reader");
    static Replay r;
    mu_fetch_replay(&reader.net, (int64_t)match_id, &r);
    assert_int_equal(r.ticks, end->ticks);
    for (uint32_t t = 0; t < r.ticks; t++)
        if (r.input[t][0] != 0)
            fail_msg("tick %u: the victim's input is 0x%02x, not 0: a forged one was applied", t,
                     r.input[t][0]);
    ReplayCheck check;
    if (replay_verify(&r, &rig, &check, &e))
        fail_msg("%s", e.msg);
    assert_true(r.final_hash == end->final_hash);
    if (victim.hash[end->ticks])
        assert_true(victim.hash[end->ticks] == end->final_hash);
    cl_close(&reader.net);
    cl_close(&victim.net);
    /* Every forged datagram reached fightd, and each was dropped unopened. */
    if (forger.fd >= 0) {
        printf("%d forged datagrams written\n", forger.sent);
        assert_int_equal(unopened_at_disconnect("victim"), forger.sent);
        assert_true(harness_log_has(&server, "a clear message on a sealed session"));
        close(forger.fd);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forged_datagrams_change_nothing),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
