/* test_seal_net: sealed sessions through the real fightd (docs/protocol.md,
 * "Sealed sessions").
 *
 * The login binds both halves of the session keys and the ciphers: one
 * swapped on the way (the server's half or its ciphers in hello_ok, the
 * client's half in the login) and the login is refused; no cipher at all is
 * refused too. After it every message is sealed: an envelope sent twice (the same
 * bytes, new ENet sequence numbers: what a replaying attacker sends) is taken
 * once, on either channel; one sealed with another session's key, one with a
 * bit flipped and a clear one are dropped; none is answered, the connection
 * goes on, and fightd counts them, per connection (the line when it ends)
 * and in its summary line. The client wipes its keys when it closes, and
 * refuses a login's ok that comes clear (a stand-in server on a thread). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdatomic.h>
#include <sodium.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>

static Harness server;
static char db_path[512];

static int setup(void **state)
{
    (void)state;
    harness_private_config("seal_net");
    harness_db_path(db_path, sizeof db_path, "seal_net.db");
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

static void connect_as(ClNet *c, const char *name)
{
    Err e;
    if (cl_connect(c, server.server, "test_seal_net", 0, &e) || cl_account(c, name, NULL, &e))
        fail_msg("%s: %s", name, e.msg);
    assert_true(seal_on(&c->seal));
}

/* Sends bytes on c's channel as they are (an envelope made here, or a clear
 * message), past cl_transmit: reliably on the reliable channel. */
static void send_as_is(ClNet *c, int channel, const uint8_t *bytes, size_t len)
{
    ENetPacket *pk = enet_packet_create(
        bytes, len, channel == PROTO_CHANNEL_RELIABLE ? ENET_PACKET_FLAG_RELIABLE : 0);
    assert_non_null(pk);
    assert_int_equal(enet_peer_send(c->peer, (enet_uint8)channel, pk), 0);
    enet_host_flush(c->host);
}

/* m encoded and sealed by session s for channel (its counter spent). */
static size_t sealed(Seal *s, int channel, const ProtoMsg *m, uint8_t *out, size_t cap)
{
    uint8_t clear[64];
    size_t len = 0;
    Err e;
    assert_int_equal(proto_encode(m, clear, sizeof clear, &len, &e), 0);
    size_t n = seal_wrap(s, channel, clear, len, out, cap);
    assert_true(n > 0);
    return n;
}

/* A loadout_get of request id rid, sealed by s. */
static size_t sealed_request(Seal *s, uint32_t rid, uint8_t *out, size_t cap)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_LOADOUT_GET;
    m.request_id = rid;
    return sealed(s, PROTO_CHANNEL_RELIABLE, &m, out, cap);
}

/* An input outside a match (answered with a state error), sealed by s. */
static size_t sealed_input(Seal *s, uint8_t *out, size_t cap)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_INPUT;
    m.u.input.match_id = 1;
    m.u.input.count = 1;
    return sealed(s, PROTO_CHANNEL_TICK, &m, out, cap);
}

/* The reply to request rid from the inbox (every other message is dropped). */
static void expect_reply(ClNet *c, uint32_t rid)
{
    Err e;
    ProtoMsg r;
    for (;;) {
        if (cl_recv(c, &r, 5000, &e))
            fail_msg("no reply to request %u: %s", rid, e.msg);
        if (r.request_id == rid)
            break;
    }
    assert_int_equal(r.type, PROTO_LOADOUT);
}

/* A round trip on c; then nothing else may wait in its inbox: whatever was
 * sent before it and answered, was answered before it. */
static void round_trip_and_nothing_else(ClNet *c)
{
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    Err e;
    if (cl_loadout_get(c, ids, &n, &e))
        fail_msg("loadout_get: %s", e.msg);
    assert_int_equal(c->inbox_count, 0);
}

/* Waits for c's match session to have counted errors input errors. */
static void await_input_errors(ClNet *c, long errors)
{
    for (int i = 0; i < 250 && cl_match(c)->errors < errors; i++)
        cl_poll(c, 20, NULL);
    assert_int_equal(cl_match(c)->errors, errors);
    assert_int_equal(cl_match(c)->last_error.code, PROTO_E_STATE);
}

/* The N of "disconnected ("name") (N datagrams dropped unopened)" in the
 * log: what fightd dropped of the connection's, or -1 for nothing. */
static long unopened_at_disconnect(const char *name)
{
    char before[96];
    snprintf(before, sizeof before, "disconnected (\"%s\") (", name);
    return harness_log_number(&server, before, " datagrams dropped unopened");
}

/* ---- the keys ---- */

static ClNet net; /* large: not on the stack */

static void test_login_binds_the_keys(void **state)
{
    (void)state;
    connect_as(&net, "binder");
    cl_close(&net);
    /* The client wipes its keys as it closes. */
    uint8_t zero[sizeof net.seal];
    memset(zero, 0, sizeof zero);
    assert_memory_equal(&net.seal, zero, sizeof net.seal);
    assert_memory_equal(&net.kx, zero, sizeof net.kx);

    Err e;
    ClKey key;
    char path[CL_CRED_PATH_MAX];
    assert_int_equal(cl_cred_load("binder", &key, path, sizeof path, &e), 0);
    if (cl_connect(&net, server.server, "test_seal_net", 0, &e))
        fail_msg("%s", e.msg);
    ProtoMsg m, r;
    memset(&m, 0, sizeof m);
    m.type = PROTO_LOGIN;
    snprintf(m.u.auth.name, sizeof m.u.auth.name, "binder");
    /* A man in the middle put his own half in hello_ok: the client signed
     * over it, the server checks over its own. */
    uint8_t real[PROTO_KX_BYTES];
    memcpy(real, net.server_hello.kx_public, sizeof real);
    SealKx his;
    seal_kx_new(&his);
    memcpy(net.server_hello.kx_public, his.public_key, PROTO_KX_BYTES);
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    memcpy(net.server_hello.kx_public, real, sizeof real);
    assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), ERR_DENIED);
    assert_int_equal(net.last_code, PROTO_E_BAD_LOGIN);
    /* He put his own in the login, after the client signed it. */
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    memcpy(m.u.auth.kx_public, his.public_key, PROTO_KX_BYTES);
    assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), ERR_DENIED);
    assert_int_equal(net.last_code, PROTO_E_BAD_LOGIN);
    /* He struck AES-256-GCM from hello_ok's ciphers, to make the client
     * settle for another: the set the client signed is not the server's. */
    uint8_t offered = net.server_hello.ciphers;
    assert_int_equal(offered, seal_ciphers());
    net.server_hello.ciphers = SEAL_CHACHA20_POLY1305;
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    net.server_hello.ciphers = offered;
    if (offered & SEAL_AES256_GCM) {
        assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), ERR_DENIED);
        assert_int_equal(net.last_code, PROTO_E_BAD_LOGIN);
    }
    /* A login that asks for no cipher: fightd never offers it. */
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    m.u.auth.cipher = SEAL_NONE;
    assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), ERR_INVALID);
    assert_int_equal(net.last_code, PROTO_E_INVALID);
    assert_non_null(strstr(e.msg, "cipher none is not one this server offers"));
    /* Refused logins leave the session clear; a good one seals it, with the
     * fastest cipher both ends run, and its answer is the first sealed
     * message. */
    assert_false(seal_on(&net.seal));
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    assert_int_equal(net.seal.state, SEAL_ARMED);
    assert_int_equal(m.u.auth.cipher, offered & SEAL_AES256_GCM ? SEAL_AES256_GCM
                                                                : SEAL_CHACHA20_POLY1305);
    assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), 0);
    assert_true(seal_on(&net.seal));
    assert_int_equal(net.seal.cipher, m.u.auth.cipher);
    assert_int_equal(net.seal.rx_next, 1);
    /* A second login goes sealed and is refused as before. */
    assert_int_equal(cl_auth_sign(&net, &m, &key, &e), 0);
    assert_int_equal(cl_call(&net, &m, PROTO_LOGIN_OK, &r, &e), ERR_STATE);
    round_trip_and_nothing_else(&net);
    assert_int_equal(net.unopened, 0);
    seal_kx_wipe(&his);
    cl_cred_wipe(&key);
    cl_close(&net);
    assert_int_equal(unopened_at_disconnect("binder"), -1); /* none were dropped */
}

/* ---- replays ---- */

static void test_replayed_datagrams_are_dropped(void **state)
{
    (void)state;
    /* ChaCha20-Poly1305 here, which a client without AES-NI takes; the
     * other tests run the default. */
    Err e;
    if (cl_connect(&net, server.server, "test_seal_net", 0, &e))
        fail_msg("%s", e.msg);
    net.cipher_wish = SEAL_CHACHA20_POLY1305;
    if (cl_account(&net, "replayer", NULL, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(net.seal.cipher, SEAL_CHACHA20_POLY1305);
    /* The reliable channel: the same envelope twice is answered once. */
    uint8_t env[128];
    size_t n = sealed_request(&net.seal, 0x5001, env, sizeof env);
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, env, n);
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, env, n);
    expect_reply(&net, 0x5001);
    round_trip_and_nothing_else(&net);
    /* The tick channel: the same input twice gets one error, the fresh one
     * after it another. */
    n = sealed_input(&net.seal, env, sizeof env);
    send_as_is(&net, PROTO_CHANNEL_TICK, env, n);
    send_as_is(&net, PROTO_CHANNEL_TICK, env, n);
    await_input_errors(&net, 1);
    n = sealed_input(&net.seal, env, sizeof env);
    send_as_is(&net, PROTO_CHANNEL_TICK, env, n);
    await_input_errors(&net, 2);
    round_trip_and_nothing_else(&net);
    assert_int_equal(cl_match(&net)->errors, 2);
    cl_close(&net);
    assert_int_equal(unopened_at_disconnect("replayer"), 2);
    assert_true(harness_log_has(&server, "its counter was taken already (a replay)"));
}

/* ---- forgeries ---- */

static void test_forged_and_clear_messages_are_dropped(void **state)
{
    (void)state;
    connect_as(&net, "tamperer");
    /* Another session's key, at the right counter. */
    SealKx a, b;
    seal_kx_new(&a);
    seal_kx_new(&b);
    Seal other;
    Err e;
    assert_int_equal(seal_start(&other, SEAL_SERVER, net.seal.cipher, &a, b.public_key, &e), 0);
    other.tx_next[0] = net.seal.tx_next[0];
    other.tx_next[1] = net.seal.tx_next[1];
    uint8_t env[128], bad[128];
    size_t n = sealed_request(&other, 0x6001, bad, sizeof bad);
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, bad, n);
    /* The right key, one bit flipped: in the message, then in the tag. */
    n = sealed_request(&net.seal, 0x6002, env, sizeof env);
    memcpy(bad, env, n);
    bad[SEAL_HEADER_BYTES + 2] ^= 0x10;
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, bad, n);
    memcpy(bad, env, n);
    bad[n - 1] ^= 0x80;
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, bad, n);
    /* A clear request, as it would have been before the login. */
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_LOADOUT_GET;
    m.request_id = 0x6003;
    uint8_t clear[64];
    size_t len = 0;
    assert_int_equal(proto_encode(&m, clear, sizeof clear, &len, &e), 0);
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, clear, len);
    /* None moved the counter: the good envelope still opens, and is the
     * only one answered. */
    send_as_is(&net, PROTO_CHANNEL_RELIABLE, env, n);
    expect_reply(&net, 0x6002);
    round_trip_and_nothing_else(&net);
    /* The tick channel: another key, a bit flipped, clear; then the good one. */
    n = sealed_input(&other, bad, sizeof bad);
    send_as_is(&net, PROTO_CHANNEL_TICK, bad, n);
    n = sealed_input(&net.seal, env, sizeof env);
    memcpy(bad, env, n);
    bad[SEAL_HEADER_BYTES] ^= 0x01;
    send_as_is(&net, PROTO_CHANNEL_TICK, bad, n);
    memset(&m, 0, sizeof m);
    m.type = PROTO_INPUT;
    m.u.input.match_id = 1;
    m.u.input.count = 1;
    assert_int_equal(proto_encode(&m, clear, sizeof clear, &len, &e), 0);
    send_as_is(&net, PROTO_CHANNEL_TICK, clear, len);
    send_as_is(&net, PROTO_CHANNEL_TICK, env, n);
    await_input_errors(&net, 1);
    round_trip_and_nothing_else(&net);
    assert_int_equal(cl_match(&net)->errors, 1);
    seal_wipe(&other);
    seal_kx_wipe(&a);
    seal_kx_wipe(&b);
    cl_close(&net);
    assert_int_equal(unopened_at_disconnect("tamperer"), 7);
    assert_true(harness_log_has(&server, "it does not open (another key, or altered)"));
    /* The summary line counts them too (it comes at most every 2 s). */
    long summed = -1;
    for (int tries = 0; tries < 5 && summed <= 0; tries++)
        summed = harness_log_number(&server, "network errors not logged, ",
                                    " datagrams dropped unopened");
    assert_true(summed > 0);
}

/* ---- a server that answers the login in clear ---- */

static atomic_int clear_server_stop;

/* A stand-in for fightd on host: hello_ok, then an ok to the login, both
 * clear, until told to stop or 10 s pass. */
static void *clear_server(void *arg)
{
    ENetHost *host = arg;
    SealKx kx;
    seal_kx_new(&kx);
    for (int i = 0; i < 500 && !atomic_load(&clear_server_stop); i++) {
        ENetEvent ev;
        if (enet_host_service(host, &ev, 20) <= 0)
            continue;
        if (ev.type == ENET_EVENT_TYPE_DISCONNECT)
            break;
        if (ev.type != ENET_EVENT_TYPE_RECEIVE)
            continue;
        ProtoMsg in, out;
        int rc = proto_decode(ev.packet->data, ev.packet->dataLength, &in, NULL);
        enet_packet_destroy(ev.packet);
        if (rc)
            continue;
        memset(&out, 0, sizeof out);
        out.request_id = in.request_id;
        if (in.type == PROTO_HELLO) {
            out.type = PROTO_HELLO_OK;
            out.u.hello_ok.version = PROTO_VERSION;
            snprintf(out.u.hello_ok.software, sizeof out.u.hello_ok.software, "not fightd");
            randombytes_buf(out.u.hello_ok.challenge, sizeof out.u.hello_ok.challenge);
            memcpy(out.u.hello_ok.kx_public, kx.public_key, PROTO_KX_BYTES);
            out.u.hello_ok.ciphers = (uint8_t)seal_ciphers();
            out.u.hello_ok.rate = 100;
            out.u.hello_ok.burst = 200;
        } else if (in.type == PROTO_LOGIN || in.type == PROTO_REGISTER) {
            out.type = in.type == PROTO_LOGIN ? PROTO_LOGIN_OK : PROTO_REGISTER_OK;
            out.u.player.player_id = 1;
        } else {
            continue;
        }
        uint8_t buf[PROTO_MAX_MESSAGE];
        size_t len = 0;
        if (proto_encode(&out, buf, sizeof buf, &len, NULL) == 0)
            enet_peer_send(ev.peer, PROTO_CHANNEL_RELIABLE,
                           enet_packet_create(buf, len, ENET_PACKET_FLAG_RELIABLE));
        enet_host_flush(host);
    }
    seal_kx_wipe(&kx);
    return NULL;
}

static void test_clear_login_answer_is_refused(void **state)
{
    (void)state;
    assert_int_equal(enet_initialize(), 0);
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    enet_address_set_host_ip(&addr, "127.0.0.1");
    ENetHost *host = enet_host_create(&addr, 4, PROTO_CHANNELS, 0, 0);
    assert_non_null(host);
    struct sockaddr_in sin;
    socklen_t sl = sizeof sin;
    assert_int_equal(getsockname((int)host->socket, (struct sockaddr *)&sin, &sl), 0);
    char at[64];
    snprintf(at, sizeof at, "127.0.0.1:%u", ntohs(sin.sin_port));
    pthread_t thread;
    assert_int_equal(pthread_create(&thread, NULL, clear_server, host), 0);
    ClKey key;
    assert_int_equal(cl_cred_new("clear answer", &key), 0);
    Err e;
    int64_t player = 0;
    if (cl_connect(&net, at, "test_seal_net", 0, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(cl_login(&net, &key, &player, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "answered login without sealing it"));
    assert_false(net.connected);
    cl_cred_wipe(&key);
    cl_close(&net);
    atomic_store(&clear_server_stop, 1);
    pthread_join(thread, NULL);
    enet_host_destroy(host);
    enet_deinitialize();
}

int main(void)
{
    if (sodium_init() < 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_login_binds_the_keys),
        cmocka_unit_test(test_replayed_datagrams_are_dropped),
        cmocka_unit_test(test_forged_and_clear_messages_are_dropped),
        cmocka_unit_test(test_clear_login_answer_is_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
