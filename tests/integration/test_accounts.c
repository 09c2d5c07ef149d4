/* test_accounts: accounts, privacy and retried writes against the real fightd
 * with the real client library: a captured login or registration is worth
 * nothing on another connection; a lost register_ok locks nobody out; one key
 * serves a name under any address and after a restart on another port; an
 * old client is told what to update; another player's private attack answers
 * every request byte for byte like an id that does not exist; names that
 * look alike are one name (Unicode TR39) and invisible characters are
 * refused; and a save whose
 * reply is lost (a relay drops the server's packets) is retried on a new
 * connection and answered as the first time, not saved twice. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "match_util.h"
#include "base/mem.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static Rig rig;
static Attack stock[4];
static Harness server;
static ClNet a_net, b_net, c_net; /* large: keep them off the stack */
/* Every case registers its own players from this one address. */
static const char *const knobs[] = {"--limit", "register_burst=100", NULL};

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static void connect_or_fail(ClNet *c, const char *at)
{
    Err e;
    if (cl_connect(c, at, "test_accounts", 0, &e))
        fail_msg("connect %s: %s", at, e.msg);
}

static void account_or_fail(ClNet *c, const char *name, int *registered)
{
    Err e;
    connect_or_fail(c, server.server);
    if (cl_account(c, name, registered, &e))
        fail_msg("%s: %s", name, e.msg);
}

/* A register or login of key's name, signed over c's challenge and session
 * keys (c's seal is armed with it: the last one made on c is the one c can
 * use). */
static ProtoMsg auth_msg(ClNet *c, int type, const ClKey *key)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = (uint8_t)type;
    snprintf(m.u.auth.name, sizeof m.u.auth.name, "%s", key->name);
    if (type == PROTO_REGISTER)
        memcpy(m.u.auth.public_key, key->public_key, PROTO_KEY_BYTES);
    Err e;
    if (cl_auth_sign(c, &m, key, &e))
        fail_msg("%s", e.msg);
    return m;
}

/* ---- logins ---- */

static void test_captured_login_does_not_replay(void **state)
{
    (void)state;
    int registered = 0;
    account_or_fail(&a_net, "victim", &registered);
    assert_true(registered);
    cl_close(&a_net);
    Err e;
    ClKey key;
    char path[CL_CRED_PATH_MAX];
    assert_int_equal(cl_cred_load("victim", &key, path, sizeof path, &e), 0);

    /* B's login and registration, as an eavesdropper sees them... */
    connect_or_fail(&b_net, server.server);
    ProtoMsg reg = auth_msg(&b_net, PROTO_REGISTER, &key);
    ProtoMsg login = auth_msg(&b_net, PROTO_LOGIN, &key);
    /* ...are refused on another connection, whose challenge is another. */
    connect_or_fail(&c_net, server.server);
    assert_memory_not_equal(b_net.server_hello.challenge, c_net.server_hello.challenge,
                            PROTO_CHALLENGE_BYTES);
    ProtoMsg r;
    assert_int_equal(cl_call(&c_net, &login, PROTO_LOGIN_OK, &r, &e), ERR_DENIED);
    assert_int_equal(c_net.last_code, PROTO_E_BAD_LOGIN);
    assert_int_equal(cl_call(&c_net, &reg, PROTO_REGISTER_OK, &r, &e), ERR_DENIED);
    assert_int_equal(c_net.last_code, PROTO_E_BAD_LOGIN);
    ProtoAttackListOk page;
    assert_int_equal(cl_attack_list(&c_net, PROTO_LIST_MINE, 0, 10, &page, &e), ERR_STATE);
    assert_int_equal(c_net.last_code, PROTO_E_NOT_LOGGED_IN);
    /* On their own connection they are good, once. */
    assert_int_equal(cl_call(&b_net, &login, PROTO_LOGIN_OK, &r, &e), 0);
    assert_int_equal(cl_call(&b_net, &login, PROTO_LOGIN_OK, &r, &e), ERR_STATE);
    assert_int_equal(cl_attack_list(&b_net, PROTO_LIST_MINE, 0, 10, &page, &e), 0);
    cl_close(&b_net);
    cl_close(&c_net);
    cl_cred_wipe(&key);
}

/* The registration was done but its reply never came: asking again with the
 * same key is the answer, not "name taken". */
static void test_lost_register_ok_locks_nobody_out(void **state)
{
    (void)state;
    ClKey key;
    assert_int_equal(cl_cred_new("lost reply", &key), 0);
    connect_or_fail(&a_net, server.server);
    ProtoMsg reg = auth_msg(&a_net, PROTO_REGISTER, &key);
    Err e;
    assert_int_equal(cl_send(&a_net, &reg, &e), 0);
    /* Once the server has done it, the client goes without reading the reply
     * (closing at once could race ENet, which drops what a disconnect
     * overtakes). */
    long deadline = now_ms() + 5000;
    while (!harness_log_has(&server, "\"lost reply\" is player") && now_ms() < deadline) {
        struct timespec pause = {0, 20 * 1000000L}; /* waiting for the server's log */
        nanosleep(&pause, NULL);
    }
    assert_true(harness_log_has(&server, "\"lost reply\" is player"));
    cl_close(&a_net); /* the register_ok is never read */
    connect_or_fail(&b_net, server.server);
    int64_t player = 0;
    int created = 1;
    assert_int_equal(cl_register(&b_net, &key, &player, &created, &e), 0);
    assert_false(created);
    assert_true(player > 0);
    assert_true(harness_log_has(&server, "(registered before with this key)"));
    int64_t id = 0;
    assert_int_equal(cl_attack_save(&b_net, 0, 1, &stock[0], &id, NULL, &e), 0);
    cl_close(&b_net);
    cl_cred_wipe(&key);
}

/* The key is the name's, not the address's: localhost works as well as
 * 127.0.0.1, and so does the same database served on another port. */
static void test_one_key_any_address(void **state)
{
    (void)state;
    int registered = 0;
    account_or_fail(&a_net, "traveller", &registered);
    assert_true(registered);
    int64_t id = 0;
    Err e;
    assert_int_equal(cl_attack_save(&a_net, 0, 0, &stock[1], &id, NULL, &e), 0);
    cl_close(&a_net);
    char at[64];
    snprintf(at, sizeof at, "%s:%d", harness_loopback_name(), server.port);
    connect_or_fail(&a_net, at);
    assert_int_equal(cl_login_as(&a_net, "traveller", &e), 0);
    ProtoAttackInfo info;
    assert_int_equal(cl_attack_get(&a_net, id, &info, &e), 0); /* private: mine */
    cl_close(&a_net);

    /* The same file served on another port. */
    assert_int_equal(harness_stop(&server), 0);
    Harness other;
    if (harness_start(&other, server.db, knobs))
        fail_msg("fightd did not start again on %s", server.db);
    assert_true(other.port != server.port);
    connect_or_fail(&a_net, other.server);
    assert_int_equal(cl_login_as(&a_net, "traveller", &e), 0);
    assert_int_equal(cl_attack_get(&a_net, id, &info, &e), 0);
    cl_close(&a_net);
    /* A name the server does not know is told so, and not made. */
    connect_or_fail(&a_net, other.server);
    assert_int_equal(cl_login_as(&a_net, "victim ii", &e), ERR_NOTFOUND);
    assert_non_null(strstr(e.msg, "no account \"victim ii\" on this machine"));
    ClKey key;
    char path[CL_CRED_PATH_MAX];
    int made = 0;
    assert_int_equal(cl_cred_create("victim ii", &key, path, sizeof path, &made, &e), 0);
    assert_true(made);
    cl_cred_wipe(&key);
    assert_int_equal(cl_login_as(&a_net, "victim ii", &e), ERR_NOTFOUND);
    assert_int_equal(a_net.last_code, PROTO_E_NO_PLAYER);
    assert_non_null(strstr(e.msg, "no account \"victim ii\" on"));
    cl_close(&a_net);
    assert_int_equal(harness_stop(&other), 0);
    if (harness_restart(&server, knobs))
        fail_msg("fightd did not restart on port %d", server.port);
}

/* A hello of an older or newer protocol is told both versions and what to
 * update, in words the client can show, and the connection closes. */
static void old_client_hello(uint16_t version, const char *software, char *text, size_t size)
{
    ENetHost *host = enet_host_create(NULL, 1, PROTO_CHANNELS, 0, 0);
    assert_non_null(host);
    ENetAddress addr;
    enet_address_set_host(&addr, "127.0.0.1");
    addr.port = (enet_uint16)server.port;
    ENetPeer *peer = enet_host_connect(host, &addr, PROTO_CHANNELS, 0);
    ENetEvent ev;
    int connected = 0;
    for (int i = 0; i < 100 && !connected; i++)
        connected = enet_host_service(host, &ev, 50) > 0 && ev.type == ENET_EVENT_TYPE_CONNECT;
    assert_true(connected);
    /* The hello as protocol 1 wrote it: the layout never changes. */
    const uint8_t head[] = {
        PROTO_HELLO, 1, 0, 0, 0, (uint8_t)(version & 0xFF), (uint8_t)(version >> 8)};
    uint8_t buf[80];
    size_t n = sizeof head, sl = strlen(software);
    memcpy(buf, head, n);
    buf[n++] = (uint8_t)sl;
    memcpy(buf + n, software, sl);
    n += sl;
    buf[n++] = 5;
    memcpy(buf + n, "0.1.0", 5);
    n += 5;
    enet_peer_send(peer, 0, enet_packet_create(buf, n, ENET_PACKET_FLAG_RELIABLE));
    int got = 0, closed = 0;
    for (int i = 0; i < 200 && !closed; i++) {
        if (enet_host_service(host, &ev, 20) <= 0)
            continue;
        if (ev.type == ENET_EVENT_TYPE_DISCONNECT) {
            closed = 1;
        } else if (ev.type == ENET_EVENT_TYPE_RECEIVE) {
            ProtoMsg r;
            assert_int_equal(proto_decode(ev.packet->data, ev.packet->dataLength, &r, NULL), 0);
            enet_packet_destroy(ev.packet);
            assert_int_equal(r.type, PROTO_ERROR);
            assert_int_equal(r.u.error.code, PROTO_E_VERSION);
            snprintf(text, size, "%s", r.u.error.text);
            got = 1;
        }
    }
    enet_host_destroy(host);
    assert_true(got);
    assert_true(closed);
}

static void test_old_client_is_told(void **state)
{
    (void)state;
    char text[PROTO_MAX_TEXT + 1], want[PROTO_MAX_TEXT + 1];
    old_client_hello(1, "fight-bot", text, sizeof text);
    snprintf(want, sizeof want,
             "this server speaks protocol %d, the client protocol 1: update fight-bot",
             PROTO_VERSION);
    assert_string_equal(text, want);
    /* Protocol 3, the last before sealed sessions: its hello is answered in
     * clear words, as every older one's. */
    old_client_hello(3, "fight-bot", text, sizeof text);
    snprintf(want, sizeof want,
             "this server speaks protocol %d, the client protocol 3: update fight-bot",
             PROTO_VERSION);
    assert_string_equal(text, want);
    old_client_hello(PROTO_VERSION - 1, "evil\x1b[2J", text, sizeof text);
    snprintf(want, sizeof want,
             "this server speaks protocol %d, the client protocol %d: update the client",
             PROTO_VERSION, PROTO_VERSION - 1);
    assert_string_equal(text, want);
    old_client_hello(PROTO_VERSION + 1, "fight", text, sizeof text);
    snprintf(want, sizeof want,
             "this server speaks protocol %d, the client protocol %d: update fightd", PROTO_VERSION,
             PROTO_VERSION + 1);
    assert_string_equal(text, want);
}

/* ---- privacy ---- */

/* Every request that takes an attack id, as bob makes it about id. */
enum { ASKS = 6 };
static size_t ask(int k, int64_t id, uint8_t out[PROTO_MAX_MESSAGE])
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    switch (k) {
    case 0:
        m.type = PROTO_ATTACK_GET;
        m.u.id.id = (uint64_t)id;
        break;
    case 1:
        m.type = PROTO_ATTACK_DELETE;
        m.u.id.id = (uint64_t)id;
        break;
    case 2:
        m.type = PROTO_LOADOUT_SET;
        m.u.loadout.count = 1;
        m.u.loadout.attack_id[0] = (uint64_t)id;
        break;
    case 3:
    case 4:
        m.type = PROTO_ATTACK_SAVE;
        m.u.save.attack_id = (uint64_t)id;
        m.u.save.privacy = k == 3 ? PROTO_PRIVACY_KEEP : PROTO_PRIVACY_SHARED;
        m.u.save.attack = stock[2];
        break;
    default: /* the shared attacks after id: the same page either way */
        m.type = PROTO_ATTACK_LIST;
        m.u.list.which = PROTO_LIST_SHARED;
        m.u.list.after_id = (uint64_t)id - 1;
        m.u.list.limit = PROTO_LIST_MAX;
    }
    return mu_reply_bytes(&b_net, &m, out);
}

static void test_private_attack_does_not_exist_for_others(void **state)
{
    (void)state;
    account_or_fail(&a_net, "alice", NULL);
    account_or_fail(&b_net, "bob", NULL);
    int64_t secret = 0, later = 0;
    Err e;
    assert_int_equal(cl_attack_save(&a_net, 0, 0, &stock[0], &secret, NULL, &e), 0);
    assert_int_equal(cl_attack_save(&a_net, 0, 1, &stock[3], &later, NULL, &e), 0);
    static uint8_t first[ASKS][PROTO_MAX_MESSAGE], then[PROTO_MAX_MESSAGE];
    size_t first_len[ASKS];
    for (int k = 0; k < ASKS; k++)
        first_len[k] = ask(k, secret, first[k]);
    ProtoAttackInfo info;
    assert_int_equal(cl_attack_get(&a_net, secret, &info, &e), 0); /* untouched */
    assert_string_equal(info.attack.name, stock[0].name);
    assert_false(info.shared);
    /* Now the id does not exist. */
    assert_int_equal(cl_attack_delete(&a_net, secret, &e), 0);
    for (int k = 0; k < ASKS; k++) {
        size_t len = ask(k, secret, then);
        ProtoMsg r;
        assert_int_equal(proto_decode(then, len, &r, NULL), 0);
        if (k < ASKS - 1) {
            assert_int_equal(r.type, PROTO_ERROR);
            assert_int_equal(r.u.error.code, PROTO_E_NOT_FOUND);
        } else {
            assert_int_equal(r.type, PROTO_ATTACK_LIST_OK);
            assert_int_equal(r.u.list_ok.entry[0].attack_id, later);
        }
        if (len != first_len[k] || memcmp(then, first[k], len) != 0)
            fail_msg("request %d: another player's private attack is answered otherwise than an "
                     "id that does not exist (%s)",
                     k, r.type == PROTO_ERROR ? r.u.error.text : proto_type_name(r.type));
    }
    cl_close(&a_net);
    cl_close(&b_net);
}

/* ---- names that look alike ---- */

/* cl_account as name on a fresh connection must fail with the wire code
 * code and a message holding want. */
static void refused_as(const char *name, uint8_t code, const char *want)
{
    Err e;
    connect_or_fail(&c_net, server.server);
    if (cl_account(&c_net, name, NULL, &e) == 0)
        fail_msg("\"%s\" registered beside a name it looks like", name);
    if (c_net.last_code != code || !strstr(e.msg, want))
        fail_msg("\"%s\": %s (code %u; wanted %s and \"%s\")", name, e.msg, c_net.last_code,
                 proto_code_name(code), want);
    printf("%s\n", e.msg);
    cl_close(&c_net);
}

/* A name is unique by its look (Unicode TR39): case variants, a zero for an
 * o, a capital I for an l, a whole word in look-alike Cyrillic are the name
 * already taken, and the refusal names it, escaped; invisible characters and
 * Latin mixed with Cyrillic break the name rules, naming the code point or
 * the scripts. The first owner logs in as ever. */
static void test_lookalike_names_are_one_name(void **state)
{
    (void)state;
    int registered = 0;
    account_or_fail(&a_net, "scope", &registered);
    assert_true(registered);
    cl_close(&a_net);
    account_or_fail(&a_net, "bill", &registered);
    cl_close(&a_net);
    refused_as("Scope", PROTO_E_NAME_TAKEN, "the player name \"Scope\" looks like \"scope\"");
    refused_as("SCOPE", PROTO_E_NAME_TAKEN, "looks like \"scope\"");
    refused_as("sc0pe", PROTO_E_NAME_TAKEN, "looks like \"scope\"");
    refused_as("biII", PROTO_E_NAME_TAKEN, "the player name \"biII\" looks like \"bill\"");
    refused_as("\xD1\x95\xD1\x81\xD0\xBE\xD1\x80\xD0\xB5", PROTO_E_NAME_TAKEN,
               "the player name \"\\u{0455}\\u{0441}\\u{043E}\\u{0440}\\u{0435}\" looks like "
               "\"scope\"");
    refused_as("sc\xD0\xBEpe", PROTO_E_INVALID, "mixes scripts that are not written together "
                                                "(Latin, Cyrillic)");
    refused_as("scope\xE2\x80\x8B", PROTO_E_INVALID,
               "invisible character, U+200B ZERO WIDTH SPACE, at byte 5");
    refused_as("sco\xC2\xADpe", PROTO_E_INVALID, "U+00AD SOFT HYPHEN");
    /* The log names the refusals escaped: nothing in it reads as "scope" but
     * scope. */
    assert_true(harness_log_has(&server, "register #2: \"scope\" is player"));
    assert_true(harness_log_has(&server, "name_taken: the player name "
                                         "\"\\\\u{0455}\\\\u{0441}\\\\u{043E}"));
    assert_int_equal(test_count_lines(server.log, "\xD1\x95\xD1\x81\xD0\xBE\xD1\x80\xD0\xB5"), 0);
    /* The first owner is not disturbed. */
    account_or_fail(&a_net, "scope", &registered);
    assert_false(registered);
    cl_close(&a_net);
}

/* ---- a lost reply and its retry ---- */

/* A UDP relay in a child process between clients and fightd: each client
 * address gets its own socket towards the server. Told to ('b' on its control
 * pipe), it stops passing the server's packets back to the clients it knows,
 * as if their replies were lost, and says so ('k'); clients that come later
 * are relayed as usual. */
typedef struct Relay {
    pid_t pid;
    int port;
    int control, ack;
} Relay;

#define RELAY_CLIENTS 8

static void relay_run(int listen, int server_port, int control, int ack)
{
    struct sockaddr_in client[RELAY_CLIENTS], to;
    int up[RELAY_CLIENTS], lost[RELAY_CLIENTS], n = 0;
    memset(&to, 0, sizeof to);
    to.sin_family = AF_INET;
    to.sin_port = htons((uint16_t)server_port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    static uint8_t buf[1 << 16];
    for (;;) {
        struct pollfd pfd[RELAY_CLIENTS + 2];
        pfd[0] = (struct pollfd){listen, POLLIN, 0};
        pfd[1] = (struct pollfd){control, POLLIN, 0};
        for (int i = 0; i < n; i++)
            pfd[2 + i] = (struct pollfd){up[i], POLLIN, 0};
        if (poll(pfd, (nfds_t)(n + 2), -1) < 0)
            continue;
        if (pfd[1].revents) {
            char c;
            if (read(control, &c, 1) != 1)
                _exit(0);
            for (int i = 0; i < n; i++)
                lost[i] = 1;
            if (write(ack, "k", 1) != 1)
                _exit(1);
        }
        if (pfd[0].revents) {
            struct sockaddr_in from;
            socklen_t fl = sizeof from;
            ssize_t len = recvfrom(listen, buf, sizeof buf, 0, (struct sockaddr *)&from, &fl);
            int i = 0;
            while (i < n && (client[i].sin_port != from.sin_port ||
                             client[i].sin_addr.s_addr != from.sin_addr.s_addr))
                i++;
            if (i == n && n < RELAY_CLIENTS) {
                client[n] = from;
                up[n] = socket(AF_INET, SOCK_DGRAM, 0);
                lost[n] = 0;
                n++;
            }
            if (len > 0 && i < n)
                sendto(up[i], buf, (size_t)len, 0, (struct sockaddr *)&to, sizeof to);
        }
        for (int i = 0; i < n; i++) {
            if (!pfd[2 + i].revents)
                continue;
            ssize_t len = recv(up[i], buf, sizeof buf, 0);
            if (len > 0 && !lost[i])
                sendto(listen, buf, (size_t)len, 0, (struct sockaddr *)&client[i],
                       sizeof client[i]);
        }
    }
}

static void relay_start(Relay *r, int server_port)
{
    int listen = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in at;
    memset(&at, 0, sizeof at);
    at.sin_family = AF_INET;
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(listen, (struct sockaddr *)&at, sizeof at), 0);
    socklen_t al = sizeof at;
    assert_int_equal(getsockname(listen, (struct sockaddr *)&at, &al), 0);
    r->port = ntohs(at.sin_port);
    int control[2], ack[2];
    assert_int_equal(pipe(control), 0);
    assert_int_equal(pipe(ack), 0);
    fflush(NULL);
    r->pid = fork();
    assert_true(r->pid >= 0);
    if (r->pid == 0) {
        harness_child_dies_with_parent();
        close(control[1]);
        close(ack[0]);
        relay_run(listen, server_port, control[0], ack[1]);
    }
    close(listen);
    close(control[0]);
    close(ack[1]);
    r->control = control[1];
    r->ack = ack[0];
}

static void relay_lose_replies(Relay *r)
{
    char c;
    assert_int_equal(write(r->control, "b", 1), 1);
    assert_int_equal(read(r->ack, &c, 1), 1);
}

static void relay_stop(Relay *r)
{
    close(r->control);
    close(r->ack);
    kill(r->pid, SIGTERM);
    waitpid(r->pid, NULL, 0);
}

static void test_lost_reply_is_not_saved_twice(void **state)
{
    (void)state;
    Relay relay;
    relay_start(&relay, server.port);
    char via[64];
    snprintf(via, sizeof via, "127.0.0.1:%d", relay.port);
    connect_or_fail(&a_net, via);
    Err e;
    assert_int_equal(cl_account(&a_net, "retrier", NULL, &e), 0);
    int64_t before = 0, id = 0;
    assert_int_equal(cl_attack_save(&a_net, 0, 1, &stock[0], &before, NULL, &e), 0);
    relay_lose_replies(&relay);
    /* The save reaches fightd and is committed; its reply (and every
     * acknowledgement) is lost; cl_net gives the connection up, connects
     * again (a new port, which the relay serves) and repeats the save. */
    long t0 = now_ms();
    AttackStats stats, want;
    if (cl_attack_save(&a_net, 0, 1, &stock[1], &id, &stats, &e))
        fail_msg("the retried save failed: %s", e.msg);
    long took = now_ms() - t0;
    assert_int_equal(a_net.reconnects, 1);
    assert_true(id > before);
    attack_stats(&rig, &stock[1], NULL, &want);
    assert_memory_equal(&stats, &want, sizeof stats);
    assert_true(harness_log_has(&server, "again: its first answer (attack_saved)"));
    /* One attack, not two. */
    ProtoAttackListOk page;
    assert_int_equal(cl_attack_list(&a_net, PROTO_LIST_MINE, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 2);
    assert_int_equal(page.entry[1].attack_id, id);
    assert_string_equal(page.entry[1].name, stock[1].name);
    printf("a save whose reply was lost: answered after a reconnect in %ld ms\n", took);
    cl_close(&a_net);
    relay_stop(&relay);
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    static const char *const files[4] = {"overhead_cleave.json", "horizontal_slash.json",
                                         "thrust.json", "rising_cut.json"};
    for (int i = 0; i < 4; i++)
        test_load_stock(&rig, files[i], &stock[i]);
    harness_private_config("accounts");
    char db[512];
    if (harness_start(&server, harness_db_path(db, sizeof db, "accounts.db"), knobs))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_captured_login_does_not_replay),
        cmocka_unit_test(test_lost_register_ok_locks_nobody_out),
        cmocka_unit_test(test_one_key_any_address),
        cmocka_unit_test(test_old_client_is_told),
        cmocka_unit_test(test_private_attack_does_not_exist_for_others),
        cmocka_unit_test(test_lookalike_names_are_one_name),
        cmocka_unit_test(test_lost_reply_is_not_saved_twice),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    if (harness_stop(&server) != 0)
        failed++;
    return failed;
}
