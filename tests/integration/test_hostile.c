/* test_hostile: malformed and hostile requests against the real fightd. Each
 * case sends its bytes over a real connection and asserts the error code of the
 * reply; between cases a well-behaved client saves and reads back an attack,
 * so the server is shown to serve correctly throughout. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "match_util.h"
#include "base/mem.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* sv.h's SV_MAX_MALFORMED: malformed messages a connection may send. */
#define GARBAGE_BEFORE_DROP 16

static Rig rig;
static Attack cleave;
static Harness server;
static ClNet good, bad, other; /* the well-behaved client, the hostile one, a third player */
static int64_t good_attack, bad_private;
static int cases;

static void load_attack(void)
{
    test_load_stock(&rig, "overhead_cleave.json", &cleave);
}

static void open_client(ClNet *c, const char *name)
{
    Err e;
    if (cl_connect(c, server.server, "test_hostile", 0, &e))
        fail_msg("connect: %s", e.msg);
    if (name && cl_account(c, name, NULL, &e))
        fail_msg("%s: %s", name, e.msg);
}

/* The well-behaved client's round trip: saves, reads back, compares. */
static void good_client_is_served(void)
{
    Err e;
    Attack a = cleave;
    snprintf(a.name, sizeof a.name, "good %d", cases);
    int64_t id = 0;
    if (cl_attack_save(&good, good_attack, 1, &a, &id, NULL, &e))
        fail_msg("after case %d the good client's save failed: %s", cases, e.msg);
    assert_int_equal(id, good_attack);
    ProtoAttackInfo info;
    if (cl_attack_get(&good, good_attack, &info, &e))
        fail_msg("after case %d the good client's get failed: %s", cases, e.msg);
    assert_string_equal(info.attack.name, a.name);
}

/* Encodes m with request id rid (no codec checks bypassed). */
static size_t encode(const ProtoMsg *m, uint8_t *buf)
{
    size_t len = 0;
    Err e;
    if (proto_encode(m, buf, PROTO_MAX_MESSAGE, &len, &e))
        fail_msg("encode: %s", e.msg);
    return len;
}

static void set_rid(uint8_t *buf, uint32_t rid)
{
    for (int i = 0; i < 4; i++)
        buf[1 + i] = (uint8_t)(rid >> (8 * i));
}

/* Sends bytes (their request id is rid) and waits for the reply to rid. */
static void expect_bytes(ClNet *c, const char *label, const uint8_t *bytes, size_t len,
                         uint32_t rid, uint8_t want)
{
    Err e;
    if (cl_send_raw(c, bytes, len, PROTO_CHANNEL_RELIABLE, &e))
        fail_msg("%s: send: %s", label, e.msg);
    ProtoMsg r;
    for (;;) {
        if (cl_recv(c, &r, 5000, &e))
            fail_msg("%s: no reply: %s", label, e.msg);
        if (r.request_id == rid)
            break;
    }
    if (r.type != PROTO_ERROR)
        fail_msg("%s: got %s, wanted error %s", label, proto_type_name(r.type),
                 proto_code_name(want));
    if (r.u.error.code != want)
        fail_msg("%s: got error %s (%s), wanted %s", label, proto_code_name(r.u.error.code),
                 r.u.error.text, proto_code_name(want));
    assert_true(r.u.error.text[0] != '\0');
    cases++;
    good_client_is_served();
}

/* Sends a message made by the codec, patched or not, and checks the code. */
static void expect_msg(ClNet *c, const char *label, ProtoMsg *m, uint8_t want)
{
    uint8_t buf[PROTO_MAX_MESSAGE];
    m->request_id = 0x5000u + (uint32_t)cases;
    size_t len = encode(m, buf);
    expect_bytes(c, label, buf, len, m->request_id, want);
}

static ProtoMsg msg(int type)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = (uint8_t)type;
    return m;
}

static ProtoMsg save_msg(int64_t id, const Attack *a)
{
    static uint64_t write_id = 0x5A00;
    ProtoMsg m = msg(PROTO_ATTACK_SAVE);
    m.write_id = ++write_id;
    m.u.save.attack_id = (uint64_t)id;
    m.u.save.privacy = PROTO_PRIVACY_SHARED;
    m.u.save.attack = *a;
    return m;
}

/* A register or login of name, signed by key over c's challenge and session
 * keys (c's seal armed with it). */
static ProtoMsg auth_msg(ClNet *c, int type, const ClKey *key, const char *name)
{
    ProtoMsg m = msg(type);
    snprintf(m.u.auth.name, sizeof m.u.auth.name, "%s", name);
    if (type == PROTO_REGISTER)
        memcpy(m.u.auth.public_key, key->public_key, PROTO_KEY_BYTES);
    cl_auth_sign(c, &m, key, NULL);
    return m;
}

static void setup_players(void)
{
    open_client(&good, "well behaved");
    Err e;
    if (cl_attack_save(&good, 0, 1, &cleave, &good_attack, NULL, &e))
        fail_msg("%s", e.msg);
    open_client(&other, "third party");
    if (cl_attack_save(&other, 0, 0, &cleave, &bad_private, NULL, &e))
        fail_msg("%s", e.msg);
}

static void test_session_rules(void **state)
{
    (void)state;
    ProtoMsg m;
    /* cl_connect has said hello; everything else needs a login. */
    open_client(&bad, NULL);
    m = msg(PROTO_HELLO);
    m.u.hello.version = PROTO_VERSION;
    expect_msg(&bad, "hello twice", &m, PROTO_E_STATE);
    m = save_msg(0, &cleave);
    expect_msg(&bad, "save before login", &m, PROTO_E_NOT_LOGGED_IN);
    m = msg(PROTO_ATTACK_LIST);
    m.u.list.limit = 5;
    expect_msg(&bad, "list before login", &m, PROTO_E_NOT_LOGGED_IN);
    m = msg(PROTO_LOADOUT_GET);
    expect_msg(&bad, "loadout before login", &m, PROTO_E_NOT_LOGGED_IN);
    ClKey stranger;
    assert_int_equal(cl_cred_new("well behaved", &stranger), 0);
    m = auth_msg(&bad, PROTO_LOGIN, &stranger, "well behaved");
    expect_msg(&bad, "login signed by another key", &m, PROTO_E_BAD_LOGIN);
    memset(m.u.auth.signature, 0, sizeof m.u.auth.signature);
    expect_msg(&bad, "login with a zero signature", &m, PROTO_E_BAD_LOGIN);
    m = auth_msg(&bad, PROTO_LOGIN, &stranger, "nobody at all");
    expect_msg(&bad, "unknown player", &m, PROTO_E_NO_PLAYER);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "well behaved");
    expect_msg(&bad, "name taken", &m, PROTO_E_NAME_TAKEN);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "a new name");
    m.u.auth.public_key[0] ^= 1; /* not the key that signed */
    expect_msg(&bad, "register whose signature is not its key's", &m, PROTO_E_BAD_LOGIN);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "");
    expect_msg(&bad, "empty name", &m, PROTO_E_INVALID);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "bell\a");
    expect_msg(&bad, "control character in name", &m, PROTO_E_INVALID);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, " padded");
    expect_msg(&bad, "leading space in name", &m, PROTO_E_INVALID);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "bad \xC3\x28 utf8");
    expect_msg(&bad, "invalid UTF-8 in name", &m, PROTO_E_INVALID);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger,
                 "\xE2\x80\xAE"
                 "evil");
    expect_msg(&bad, "right-to-left override in name", &m, PROTO_E_INVALID);
    /* A name over the cap, which the encoder refuses to write: patch the bytes. */
    uint8_t buf[PROTO_MAX_MESSAGE];
    buf[0] = PROTO_REGISTER;
    set_rid(buf, 0x6001);
    buf[PROTO_HEADER_BYTES] = 40;
    memset(buf + PROTO_HEADER_BYTES + 1, 'n', 40);
    expect_bytes(&bad, "oversized name", buf, PROTO_HEADER_BYTES + 41, 0x6001, PROTO_E_LIMIT);
    /* SQL metacharacters are just characters. */
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "x');DROP TABLE players--");
    ProtoMsg r;
    Err e;
    assert_int_equal(cl_call(&bad, &m, PROTO_REGISTER_OK, &r, &e), 0);
    m = auth_msg(&bad, PROTO_REGISTER, &stranger, "another");
    expect_msg(&bad, "register while logged in", &m, PROTO_E_STATE);
    m = auth_msg(&bad, PROTO_LOGIN, &stranger, "well behaved");
    expect_msg(&bad, "login while logged in", &m, PROTO_E_STATE);
    cl_cred_wipe(&stranger);
    Attack sqlish = cleave;
    snprintf(sqlish.name, sizeof sqlish.name, "'; DELETE FROM attacks;--");
    int64_t id = 0;
    assert_int_equal(cl_attack_save(&bad, 0, 1, &sqlish, &id, NULL, &e), 0);
    ProtoAttackInfo info;
    assert_int_equal(cl_attack_get(&good, id, &info, &e), 0);
    assert_string_equal(info.attack.name, sqlish.name);
    assert_string_equal(info.owner, "x');DROP TABLE players--");
    good_client_is_served(); /* the players and attacks tables are intact */
    cl_close(&bad);
}

static void test_wrong_version(void **state)
{
    (void)state;
    /* cl_connect always says a correct hello, so this connection is made with
     * ENet by hand: a request before hello, then a hello of version 999. */
    ENetHost *host = enet_host_create(NULL, 1, PROTO_CHANNELS, 0, 0);
    assert_non_null(host);
    ENetAddress addr;
    enet_address_set_host(&addr, "127.0.0.1");
    addr.port = (enet_uint16)server.port;
    ENetPeer *peer = enet_host_connect(host, &addr, PROTO_CHANNELS, 0);
    assert_non_null(peer);
    ENetEvent ev;
    int connected = 0;
    for (int i = 0; i < 100 && !connected; i++)
        if (enet_host_service(host, &ev, 50) > 0 && ev.type == ENET_EVENT_TYPE_CONNECT)
            connected = 1;
    assert_true(connected);
    ProtoMsg m = msg(PROTO_ATTACK_GET);
    m.request_id = 7;
    m.u.id.id = 1;
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len = encode(&m, buf);
    enet_peer_send(peer, 0, enet_packet_create(buf, len, ENET_PACKET_FLAG_RELIABLE));
    m = msg(PROTO_HELLO);
    m.request_id = 8;
    m.u.hello.version = 999;
    len = encode(&m, buf);
    enet_peer_send(peer, 0, enet_packet_create(buf, len, ENET_PACKET_FLAG_RELIABLE));
    int got_state = 0, got_version = 0, disconnected = 0;
    for (int i = 0; i < 200 && !disconnected; i++) {
        if (enet_host_service(host, &ev, 25) <= 0)
            continue;
        if (ev.type == ENET_EVENT_TYPE_DISCONNECT) {
            disconnected = 1;
        } else if (ev.type == ENET_EVENT_TYPE_RECEIVE) {
            ProtoMsg r;
            assert_int_equal(proto_decode(ev.packet->data, ev.packet->dataLength, &r, NULL), 0);
            enet_packet_destroy(ev.packet);
            assert_int_equal(r.type, PROTO_ERROR);
            if (r.request_id == 7 && r.u.error.code == PROTO_E_STATE)
                got_state = 1; /* a request before hello */
            if (r.request_id == 8 && r.u.error.code == PROTO_E_VERSION) {
                got_version = 1;
                assert_non_null(strstr(r.u.error.text, "999"));
            }
        }
    }
    enet_host_destroy(host);
    assert_true(got_state);
    assert_true(got_version);
    assert_true(disconnected);
    cases += 2;
    good_client_is_served();
}

static void test_bad_attacks(void **state)
{
    (void)state;
    open_client(&bad, "attacker");
    ProtoMsg m;
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len;
    /* Non-finite angles cannot be encoded: patch the first angle's bytes. */
    static const uint8_t nan_bits[4] = {0x00, 0x00, 0xC0, 0x7F}, inf_bits[4] = {0, 0, 0x80, 0x7F};
    m = save_msg(0, &cleave);
    m.request_id = 0x7001;
    len = encode(&m, buf);
    size_t angle = PROTO_HEADER_BYTES + 8 + 8 + 1 + 1 + strlen(cleave.name) + 1;
    memcpy(buf + angle, nan_bits, 4);
    expect_bytes(&bad, "NaN angle", buf, len, 0x7001, PROTO_E_RANGE);
    memcpy(buf + angle + 20, inf_bits, 4);
    expect_bytes(&bad, "infinite angle", buf, len, 0x7001, PROTO_E_RANGE);
    Attack a = cleave;
    a.start.deg[ARM_LOWER].x = -30.0f;
    m = save_msg(0, &a);
    expect_msg(&bad, "elbow bent backwards", &m, PROTO_E_RANGE);
    a = cleave;
    a.end.deg[ARM_HAND].z = 400.0f;
    m = save_msg(0, &a);
    expect_msg(&bad, "wrist beyond its limit", &m, PROTO_E_RANGE);
    a = cleave;
    a.name[0] = '\0';
    m = save_msg(0, &a);
    expect_msg(&bad, "empty attack name", &m, PROTO_E_INVALID);
    snprintf(a.name, sizeof a.name, "tab\tname");
    m = save_msg(0, &a);
    expect_msg(&bad, "control character in attack name", &m, PROTO_E_INVALID);
    m = save_msg(0, &cleave);
    m.request_id = 0x7002;
    len = encode(&m, buf);
    buf[angle - 1] = 5; /* interp */
    expect_bytes(&bad, "unknown interp", buf, len, 0x7002, PROTO_E_MALFORMED);
    buf[angle - 1] = 0;
    buf[PROTO_HEADER_BYTES + 16] = 3; /* privacy */
    expect_bytes(&bad, "privacy 3", buf, len, 0x7002, PROTO_E_MALFORMED);
    buf[PROTO_HEADER_BYTES + 16] = 1;
    memset(buf + PROTO_HEADER_BYTES, 0, 8); /* write id 0 */
    expect_bytes(&bad, "write id 0", buf, len, 0x7002, PROTO_E_MALFORMED);
    buf[PROTO_HEADER_BYTES] = 1;
    buf[PROTO_HEADER_BYTES + 17] = ATTACK_NAME_MAX + 10; /* name length over its cap */
    expect_bytes(&bad, "oversized attack name", buf, len, 0x7002, PROTO_E_LIMIT);

    /* Ids: unknown, someone else's, private, absurd. */
    m = save_msg(999999, &cleave);
    expect_msg(&bad, "update of an unknown attack", &m, PROTO_E_NOT_FOUND);
    m = save_msg(good_attack, &cleave);
    expect_msg(&bad, "update of someone else's attack", &m, PROTO_E_DENIED);
    m = msg(PROTO_ATTACK_DELETE);
    m.write_id = 0x6A01;
    m.u.id.id = (uint64_t)good_attack;
    expect_msg(&bad, "delete of someone else's attack", &m, PROTO_E_DENIED);
    m.write_id = 0x6A02;
    m.u.id.id = 999999;
    expect_msg(&bad, "delete of an unknown attack", &m, PROTO_E_NOT_FOUND);
    m = msg(PROTO_ATTACK_GET);
    m.u.id.id = 999999;
    expect_msg(&bad, "get of an unknown attack", &m, PROTO_E_NOT_FOUND);
    m.u.id.id = (uint64_t)bad_private;
    expect_msg(&bad, "get of someone else's private attack", &m, PROTO_E_NOT_FOUND);
    m.request_id = 0x7003;
    len = encode(&m, buf);
    buf[len - 1] = 0xFF; /* id >= 2^63 */
    expect_bytes(&bad, "id above 2^63", buf, len, 0x7003, PROTO_E_MALFORMED);

    /* Loadouts. */
    m = msg(PROTO_LOADOUT_SET);
    m.write_id = 0x6B01;
    m.u.loadout.count = 1;
    m.u.loadout.attack_id[0] = (uint64_t)good_attack;
    expect_msg(&bad, "loadout with someone else's attack", &m, PROTO_E_DENIED);
    m.write_id = 0x6B02;
    m.u.loadout.attack_id[0] = 999999;
    expect_msg(&bad, "loadout with an unknown attack", &m, PROTO_E_NOT_FOUND);
    m.write_id = 0x6B03;
    m.u.loadout.count = 0;
    m.request_id = 0x7004;
    len = encode(&m, buf);
    buf[PROTO_HEADER_BYTES + 8] = PROTO_LOADOUT_MAX + 1;
    memset(buf + len, 0, 8 * (PROTO_LOADOUT_MAX + 1));
    expect_bytes(&bad, "loadout of five", buf, len + 8 * (PROTO_LOADOUT_MAX + 1), 0x7004,
                 PROTO_E_LIMIT);

    /* Lists. */
    m = msg(PROTO_ATTACK_LIST);
    m.u.list.limit = 1;
    m.request_id = 0x7005;
    len = encode(&m, buf);
    buf[len - 1] = 0;
    expect_bytes(&bad, "list of zero", buf, len, 0x7005, PROTO_E_MALFORMED);
    buf[len - 1] = PROTO_LIST_MAX + 1;
    expect_bytes(&bad, "list over the page cap", buf, len, 0x7005, PROTO_E_LIMIT);
    buf[len - 1] = 1;
    buf[PROTO_HEADER_BYTES] = 7;
    expect_bytes(&bad, "list of an unknown kind", buf, len, 0x7005, PROTO_E_MALFORMED);
    cl_close(&bad);
}

static void test_garbage(void **state)
{
    (void)state;
    open_client(&bad, "garbage maker");
    ProtoMsg m = msg(PROTO_ATTACK_GET);
    m.u.id.id = (uint64_t)good_attack;
    m.request_id = 0x8001;
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len = encode(&m, buf);
    expect_bytes(&bad, "truncated message", buf, len - 3, 0x8001, PROTO_E_MALFORMED);
    buf[len] = 0xEE;
    expect_bytes(&bad, "trailing bytes", buf, len + 1, 0x8001, PROTO_E_MALFORMED);
    buf[0] = 200;
    expect_bytes(&bad, "unknown message type", buf, len, 0x8001, PROTO_E_UNKNOWN_TYPE);
    for (int t = 1; t < 256; t++) /* the first number never assigned (the codec's table) */
        if (!proto_message_info(t)) {
            buf[0] = (uint8_t)t;
            break;
        }
    expect_bytes(&bad, "unassigned message type", buf, PROTO_HEADER_BYTES, 0x8001,
                 PROTO_E_UNKNOWN_TYPE);
    m = msg(PROTO_SNAPSHOT);
    expect_msg(&bad, "a server's snapshot sent as a request", &m, PROTO_E_UNKNOWN_TYPE);
    m = msg(PROTO_OK);
    expect_msg(&bad, "a reply sent as a request", &m, PROTO_E_UNKNOWN_TYPE);
    uint8_t empty[1] = {PROTO_HELLO};
    expect_bytes(&bad, "a one-byte message", empty, 1, 0, PROTO_E_MALFORMED);
    /* Input outside a match, on its own channel. */
    m = msg(PROTO_INPUT);
    m.u.input.count = 1;
    len = encode(&m, buf);
    Err e;
    assert_int_equal(cl_send_raw(&bad, buf, len, PROTO_CHANNEL_TICK, &e), 0);
    /* The client library files an error about an input with the match
     * session, not in the inbox. */
    for (int i = 0; i < 250 && cl_match(&bad)->errors == 0; i++)
        cl_poll(&bad, 20, NULL);
    assert_int_equal(cl_match(&bad)->errors, 1);
    assert_int_equal(cl_match(&bad)->last_error.code, PROTO_E_STATE);
    assert_int_equal(cl_match(&bad)->last_error.request_type, PROTO_INPUT);
    ProtoMsg r;
    cases++;

    /* Duplicated messages: the same save twice (its write id too) is one
     * attack, answered twice alike; the same delete twice is answered ok
     * twice; a new delete of it finds nothing; a write id used again for
     * another request is refused. */
    ProtoMsg save = save_msg(0, &cleave);
    assert_int_equal(cl_call(&bad, &save, PROTO_ATTACK_SAVED, &r, &e), 0);
    int64_t first = (int64_t)r.u.saved.attack_id;
    AttackStats first_stats = r.u.saved.stats;
    len = encode(&save, buf);
    assert_int_equal(cl_send_raw(&bad, buf, len, PROTO_CHANNEL_RELIABLE, &e), 0);
    assert_int_equal(cl_recv(&bad, &r, 5000, &e), 0);
    assert_int_equal(r.type, PROTO_ATTACK_SAVED);
    assert_int_equal((int64_t)r.u.saved.attack_id, first);
    assert_memory_equal(&r.u.saved.stats, &first_stats, sizeof first_stats);
    ProtoMsg reuse = save;
    snprintf(reuse.u.save.attack.name, sizeof reuse.u.save.attack.name, "Another Name");
    expect_msg(&bad, "a write id used again for another save", &reuse, PROTO_E_INVALID);
    m = msg(PROTO_ATTACK_DELETE);
    m.u.id.id = (uint64_t)first;
    assert_int_equal(cl_call(&bad, &m, PROTO_OK, &r, &e), 0);
    assert_int_equal(cl_call(&bad, &m, PROTO_OK, &r, &e), 0); /* the same write id */
    m.write_id = 0;                                           /* cl_send gives a new one */
    assert_int_equal(cl_call(&bad, &m, PROTO_OK, &r, &e), ERR_NOTFOUND);
    cases++;
    /* A request sent unreliably on the reliable channel is refused. */
    m = msg(PROTO_LOADOUT_GET);
    m.request_id = 0x8002;
    len = encode(&m, buf);
    /* Sealed by hand, as cl_transmit would, but sent without the flag. */
    uint8_t sealed[PROTO_MAX_MESSAGE + SEAL_OVERHEAD];
    len = seal_wrap(&bad.seal, PROTO_CHANNEL_RELIABLE, buf, len, sealed, sizeof sealed);
    assert_true(len > 0);
    ENetPacket *loose = enet_packet_create(sealed, len, 0);
    assert_int_equal(enet_peer_send(bad.peer, PROTO_CHANNEL_RELIABLE, loose), 0);
    enet_host_flush(bad.host);
    for (;;) {
        assert_int_equal(cl_recv(&bad, &r, 5000, &e), 0);
        if (r.request_id == 0x8002)
            break;
    }
    assert_int_equal(r.type, PROTO_ERROR);
    assert_int_equal(r.u.error.code, PROTO_E_STATE);
    assert_non_null(strstr(r.u.error.text, "reliably"));
    cases++;
    good_client_is_served();

    m = msg(PROTO_LOADOUT_GET);
    /* Random bytes: each gets an error, the connection stays usable. */
    TestRng rng;
    test_rng_seed(&rng, 0xF16F7u);
    for (int i = 0; i < 8; i++) {
        uint8_t noise[64];
        size_t n = 1 + (size_t)(test_rng_next(&rng) % sizeof noise);
        for (size_t k = 0; k < n; k++)
            noise[k] = (uint8_t)test_rng_next(&rng);
        noise[0] = (uint8_t)(100 + i); /* no type this protocol defines */
        assert_int_equal(cl_send_raw(&bad, noise, n, PROTO_CHANNEL_RELIABLE, &e), 0);
        assert_int_equal(cl_recv(&bad, &r, 5000, &e), 0);
        assert_int_equal(r.type, PROTO_ERROR);
    }
    assert_int_equal(cl_call(&bad, &m, PROTO_LOADOUT, &r, &e), 0);
    cases++;
    cl_close(&bad);

    /* A message over the cap gets a limit error naming its size... */
    open_client(&bad, NULL);
    bad.host->maximumPacketSize = 1u << 20;
    static uint8_t huge[256 * 1024]; /* past the server's SV_MAX_PACKET (64 KiB) */
    memset(huge, 0, sizeof huge);
    huge[0] = PROTO_ATTACK_GET;
    huge[1] = 0x01;
    huge[2] = 0x90; /* request id 0x9001 */
    expect_bytes(&bad, "oversized message", huge, PROTO_MAX_MESSAGE + 1, 0x9001, PROTO_E_LIMIT);
    /* ...and one over what ENet reassembles is refused unacknowledged: that
     * connection times out, nothing else is disturbed. */
    assert_int_equal(cl_send_raw(&bad, huge, sizeof huge, PROTO_CHANNEL_RELIABLE, &e), 0);
    int lost = 0;
    for (int i = 0; i < 10 && !lost; i++)
        lost = cl_recv(&bad, &r, 5000, &e) == ERR_IO && bad.lost;
    assert_true(lost);
    cl_close(&bad);
    cases++;
    good_client_is_served();

    /* A connection that keeps sending garbage is dropped. */
    open_client(&bad, NULL);
    uint8_t junk[3] = {0xAB, 0xCD, 0xEF};
    for (int i = 0; i < GARBAGE_BEFORE_DROP + 4; i++)
        if (cl_send_raw(&bad, junk, sizeof junk, PROTO_CHANNEL_RELIABLE, &e))
            break;
    int dropped = 0;
    for (int i = 0; i < 100 && !dropped; i++)
        if (cl_recv(&bad, &r, 5000, &e) == ERR_IO)
            dropped = 1;
    assert_true(dropped);
    assert_non_null(strstr(e.msg, "closed"));
    cl_close(&bad);
    cases++;
    good_client_is_served();
}

/* ---- matches ---- */

static MuFighter fighter, hostile, peeker;

/* A queue request from c, answered with want. */
static void expect_queue(ClNet *c, const char *label, int mode, const char *bot, int rounds, int n,
                         const int64_t *ids, uint8_t want)
{
    ProtoMsg m = msg(PROTO_QUEUE);
    m.u.queue.mode = (uint8_t)mode;
    if (bot)
        snprintf(m.u.queue.bot, sizeof m.u.queue.bot, "%s", bot);
    m.u.queue.rounds_to_win = (uint8_t)rounds;
    m.u.queue.loadout.count = (uint8_t)n;
    for (int i = 0; i < n; i++)
        m.u.queue.loadout.attack_id[i] = (uint64_t)ids[i];
    uint8_t buf[PROTO_MAX_MESSAGE];
    m.request_id = 0x7000u + (uint32_t)cases;
    size_t len = encode(&m, buf);
    expect_bytes(c, label, buf, len, m.request_id, want);
}

/* An input of f's, built by hand, answered with the error want (filed with
 * the session, request type input). */
static void expect_input_error(MuFighter *f, const char *label, uint64_t match_id, uint32_t tick,
                               uint8_t want, const char *text)
{
    ProtoMsg m = msg(PROTO_INPUT);
    m.u.input.match_id = match_id;
    m.u.input.tick = tick;
    m.u.input.count = 1;
    uint8_t buf[64];
    size_t len = encode(&m, buf);
    long before = cl_match(&f->net)->errors;
    Err e;
    if (cl_send_raw(&f->net, buf, len, PROTO_CHANNEL_TICK, &e))
        fail_msg("%s: %s", label, e.msg);
    MuFighter *one[1] = {f};
    for (int i = 0; i < 100 && cl_match(&f->net)->errors == before; i++)
        mu_until(one, 1, NULL, NULL, 20);
    const ProtoError *err = &cl_match(&f->net)->last_error;
    if (cl_match(&f->net)->errors == before)
        fail_msg("%s: no error", label);
    if (err->code != want || err->request_type != PROTO_INPUT || !strstr(err->text, text))
        fail_msg("%s: got %s \"%s\", wanted %s \"...%s...\"", label, proto_code_name(err->code),
                 err->text, proto_code_name(want), text);
    cases++;
    /* Errors about inputs are at most 4 a second: the next case waits its turn. */
    mu_until(one, 1, NULL, NULL, 260);
}

static int never(void *ctx)
{
    (void)ctx;
    return 0;
}

static int reached_tick(void *ctx)
{
    const MuFighter *f = ctx;
    const ClSnapshot *s = cl_match_snapshot(&f->net, 0);
    return cl_match(&f->net)->phase == CL_MATCH_LIVE && s && s->tick >= 200;
}

static void test_match_hostile(void **state)
{
    (void)state;
    static uint8_t guard = PROTO_IN_GUARD;
    Err e;
    /* A queue before any login; then rules and loadouts that break the rules. */
    open_client(&bad, NULL);
    expect_queue(&bad, "queue before login", PROTO_QUEUE_BOT, "counter", 0, 0, NULL,
                 PROTO_E_NOT_LOGGED_IN);
    cl_close(&bad);
    open_client(&bad, "no loadout yet");
    expect_queue(&bad, "a queue with an empty loadout", PROTO_QUEUE_BOT, "counter", 0, 0, NULL,
                 PROTO_E_INVALID);
    int64_t foreign = good_attack; /* the well-behaved player's shared attack */
    expect_queue(&bad, "a queue with another player's shared attack", PROTO_QUEUE_BOT, "counter", 0,
                 1, &foreign, PROTO_E_DENIED);
    foreign = bad_private; /* the third party's private one */
    expect_queue(&bad, "a queue with another player's private attack", PROTO_QUEUE_BOT, "counter",
                 0, 1, &foreign, PROTO_E_NOT_FOUND);
    int64_t mine = 0;
    if (cl_attack_save(&bad, 0, 1, &cleave, &mine, NULL, &e))
        fail_msg("%s", e.msg);
    expect_queue(&bad, "a queue for a bot that is no stock script", PROTO_QUEUE_BOT, "berserk", 0,
                 1, &mine, PROTO_E_NOT_FOUND);
    expect_queue(&bad, "a queue for four rounds to win", PROTO_QUEUE_BOT, "counter", 4, 1, &mine,
                 PROTO_E_RANGE);
    cl_close(&bad);
    good_client_is_served();

    /* A match that must go on through what follows. */
    mu_player(&fighter, server.server, NULL, "fighter");
    fighter.input = mu_input_const;
    fighter.ctx = &guard;
    if (mu_queue(&fighter, PROTO_QUEUE_BOT, "defensive", 1, 15, &e))
        fail_msg("%s", e.msg);
    MuFighter *one[1] = {&fighter};
    if (!mu_until(one, 1, reached_tick, &fighter, 10000))
        fail_msg("the match did not reach tick 200");
    uint64_t id = fighter.start.match_id;
    /* Inputs from someone in no match, and for a match the sender is not in. */
    mu_player(&hostile, server.server, NULL, "hostile");
    expect_input_error(&hostile, "an input for a match one is not in", id, 300, PROTO_E_STATE,
                       "outside a match");
    hostile.input = mu_input_const;
    hostile.ctx = &guard;
    if (mu_queue(&hostile, PROTO_QUEUE_BOT, "defensive", 1, 15, &e))
        fail_msg("%s", e.msg);
    MuFighter *two[2] = {&fighter, &hostile};
    mu_until(two, 2, NULL, NULL, 300);
    expect_input_error(&hostile, "an input for another's match", id, 300, PROTO_E_DENIED,
                       "not in match");
    /* Ticks far ahead and far behind its own match. */
    uint64_t own = cl_match(&hostile.net)->start.match_id;
    expect_input_error(&hostile, "an input 500 ticks ahead", own, 500, PROTO_E_RANGE, "ahead");
    if (!mu_until(two, 2, reached_tick, &hostile, 10000))
        fail_msg("the hostile player's match did not reach tick 200");
    expect_input_error(&hostile, "an input far behind", own, 5, PROTO_E_RANGE, "behind");
    /* A flood: one rate error, the rest dropped, the match goes on. */
    ProtoMsg m = msg(PROTO_INPUT);
    m.u.input.match_id = own;
    m.u.input.tick = cl_match_next_tick(&hostile.net);
    m.u.input.count = 1;
    uint8_t buf[64];
    size_t len = encode(&m, buf);
    long before = cl_match(&hostile.net)->errors;
    for (int i = 0; i < 3000; i++)
        assert_int_equal(cl_send_raw(&hostile.net, buf, len, PROTO_CHANNEL_TICK, &e), 0);
    mu_until(two, 2, never, NULL, 1000);
    assert_true(cl_match(&hostile.net)->errors >= before + 1);
    assert_int_equal(cl_match(&hostile.net)->last_error.code, PROTO_E_RATE);
    assert_int_equal(cl_match(&hostile.net)->phase, CL_MATCH_LIVE);
    cases++;
    /* A second queue and a watch while fighting; then it concedes. */
    expect_queue(&hostile.net, "a second queue while fighting", PROTO_QUEUE_BOT, "counter", 0, 0,
                 NULL, PROTO_E_STATE);
    ProtoMsg w = msg(PROTO_WATCH);
    w.u.watch.id = id;
    expect_msg(&hostile.net, "watching while fighting", &w, PROTO_E_STATE);
    cl_forget(&hostile.net, cl_leave(&hostile.net, &e));
    /* A spectator's inputs. */
    mu_player(&peeker, server.server, NULL, "peeker");
    if (mu_watch(&peeker, (int64_t)id, &e))
        fail_msg("watch: %s", e.msg);
    MuFighter *three[3] = {&fighter, &hostile, &peeker};
    mu_until(three, 3, NULL, NULL, 200);
    expect_input_error(&peeker, "a spectator's input", id, cl_match_next_tick(&peeker.net),
                       PROTO_E_DENIED, "spectator");
    /* Queue, watch and leave at the wrong moments. */
    expect_queue(&peeker.net, "a queue while watching", PROTO_QUEUE_BOT, "counter", 0, 0, NULL,
                 PROTO_E_STATE);
    w.u.watch.id = 999999;
    cl_close(&bad);
    open_client(&bad, "no loadout yet");
    expect_msg(&bad, "watching a match that is not live", &w, PROTO_E_NOT_FOUND);
    ProtoMsg leave = msg(PROTO_LEAVE);
    expect_msg(&bad, "leaving nothing", &leave, PROTO_E_STATE);
    cl_close(&bad);
    /* Through all of it the first match went on to its end, and so did the
     * hostile player's (which it conceded above). */
    if (mu_drive(three, 3, 30000))
        fail_msg("a match did not end");
    assert_int_equal(fighter.end.result.outcome, PROTO_OUTCOME_FINISHED);
    assert_int_equal(fighter.end.stored, 1);
    assert_true(peeker.end.match_id == id);
    assert_int_equal(hostile.end.result.outcome, PROTO_OUTCOME_FORFEIT);
    printf("match %llu went on: %s\n", (unsigned long long)id, fighter.end.text);
    cl_close(&fighter.net);
    cl_close(&hostile.net);
    cl_close(&peeker.net);
    good_client_is_served();
}

static void test_flood(void **state)
{
    (void)state;
    open_client(&bad, "flooder");
    enum { FLOOD = 600 };
    ProtoMsg m = msg(PROTO_LOADOUT_GET);
    Err e;
    /* Raw sends: cl_send would keep under the rate the server announced. */
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len = encode(&m, buf);
    for (int i = 0; i < FLOOD; i++)
        assert_int_equal(cl_send_raw(&bad, buf, len, PROTO_CHANNEL_RELIABLE, &e), 0);
    /* Served up to its burst, told once, then ignored: silence, not 400 errors. */
    int ok = 0, limited = 0;
    ProtoMsg r;
    while (cl_recv(&bad, &r, 1500, &e) == 0) {
        if (r.type == PROTO_LOADOUT)
            ok++;
        else if (r.type == PROTO_ERROR && r.u.error.code == PROTO_E_RATE)
            limited++;
        else
            fail_msg("flood reply %d: %s", ok + limited, proto_type_name(r.type));
    }
    assert_non_null(strstr(e.msg, "no reply"));
    assert_int_equal(limited, 1);
    assert_true(ok > 0 && ok < FLOOD);
    /* The mute is over: it is served again. */
    assert_int_equal(cl_call(&bad, &m, PROTO_LOADOUT, &r, &e), 0);
    cases++;
    good_client_is_served();
    cl_close(&bad);
    /* Flooding did not hurt anyone else, and the server is still sound. */
    cl_close(&good);
    cl_close(&other);
    assert_int_equal(harness_stop(&server), 0);
    assert_true(cases >= 30);
    printf("hostile cases: %d\n", cases);
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    load_attack();
    harness_private_config("hostile");
    char db[512];
    /* More players than one address may register in a row by default. */
    static const char *const args[] = {"--limit", "register_burst=100", NULL};
    if (harness_start(&server, harness_db_path(db, sizeof db, "hostile.db"), args))
        return 1;
    setup_players();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_session_rules), cmocka_unit_test(test_wrong_version),
        cmocka_unit_test(test_bad_attacks),   cmocka_unit_test(test_garbage),
        cmocka_unit_test(test_match_hostile), cmocka_unit_test(test_flood),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    harness_kill(&server);
    return failed;
}
