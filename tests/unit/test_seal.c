/* test_seal: the sealed sessions' module (seal/seal.h): both ends of one
 * session made from two key pairs, round trips on both channels, the
 * envelope's bytes, the reliable channel's exact order, the tick channel's
 * replay window at its edges, forgeries (another key, a flipped bit in every
 * byte), the states a client and a server go through, and the wipe; each for
 * every cipher this machine runs. Then the choice of a cipher, and
 * SEAL_NONE, the benchmark's peer, which keeps the counters but no secret. */
#include "seal/seal.h"
#include "test_util.h"

#include <sodium.h>
#include <string.h>

static int cipher; /* the one the tests of the group run with */

/* A client and a server session, keyed from each other's pairs. */
typedef struct Pair {
    Seal client, server;
} Pair;

static void pair_start(Pair *p)
{
    SealKx ck, sk;
    seal_kx_new(&ck);
    seal_kx_new(&sk);
    Err e;
    assert_int_equal(seal_start(&p->client, SEAL_CLIENT, cipher, &ck, sk.public_key, &e), 0);
    assert_int_equal(seal_start(&p->server, SEAL_SERVER, cipher, &sk, ck.public_key, &e), 0);
    seal_kx_wipe(&ck);
    seal_kx_wipe(&sk);
}

/* The same, with the client on as after the login's answer (the server's
 * reliable counter 0 spent on it). */
static void pair_on(Pair *p)
{
    pair_start(p);
    uint8_t env[SEAL_OVERHEAD + 8];
    size_t n = seal_wrap(&p->server, 0, (const uint8_t *)"login_ok", 8, env, sizeof env);
    size_t len = 0;
    assert_int_equal(seal_open(&p->client, 0, env, n, &len), SEAL_OK);
    assert_true(seal_on(&p->client));
}

/* Seals msg on from's channel into env; returns its size. */
static size_t wrap(Seal *from, int channel, const char *msg, uint8_t *env, size_t cap)
{
    size_t n = seal_wrap(from, channel, (const uint8_t *)msg, strlen(msg), env, cap);
    assert_int_equal(n, strlen(msg) + SEAL_OVERHEAD);
    return n;
}

/* Opens a copy of env[0..n) at to; the verdict, and the message in out. */
static int open_copy(Seal *to, int channel, const uint8_t *env, size_t n, char *out, size_t cap)
{
    uint8_t buf[256];
    assert_true(n <= sizeof buf);
    memcpy(buf, env, n);
    size_t len = 0;
    int v = seal_open(to, channel, buf, n, &len);
    if (v == SEAL_OK) {
        assert_true(len < cap);
        memcpy(out, buf, len);
        out[len] = '\0';
    }
    return v;
}

static void test_round_trip(void **state)
{
    (void)state;
    Pair p;
    pair_start(&p);
    /* The server is on at once; the client is armed until the server's
     * first envelope opens. */
    assert_int_equal(p.server.state, SEAL_ON);
    assert_int_equal(p.client.state, SEAL_ARMED);
    assert_false(seal_on(&p.client));
    uint8_t env[256];
    char got[256];
    /* An armed client seals nothing yet. */
    assert_int_equal(seal_wrap(&p.client, 0, (const uint8_t *)"x", 1, env, sizeof env), 0);
    size_t n = wrap(&p.server, 0, "login_ok", env, sizeof env);
    /* The envelope: the type, the counter (0, little-endian), the message
     * not in clear, the tag. */
    assert_int_equal(env[0], SEAL_TYPE);
    for (int i = 1; i < SEAL_HEADER_BYTES; i++)
        assert_int_equal(env[i], 0);
    assert_memory_not_equal(env + SEAL_HEADER_BYTES, "login_ok", 8);
    assert_int_equal(open_copy(&p.client, 0, env, n, got, sizeof got), SEAL_OK);
    assert_string_equal(got, "login_ok");
    assert_int_equal(p.client.state, SEAL_ON);
    /* Both ways, both channels, and an empty message. */
    for (int channel = 0; channel < SEAL_CHANNELS; channel++) {
        n = wrap(&p.client, channel, "a request", env, sizeof env);
        assert_int_equal(env[1], 0); /* the client's first on each channel: each counts from 0 */
        assert_int_equal(open_copy(&p.server, channel, env, n, got, sizeof got), SEAL_OK);
        assert_string_equal(got, "a request");
        n = wrap(&p.server, channel, "", env, sizeof env);
        assert_int_equal(open_copy(&p.client, channel, env, n, got, sizeof got), SEAL_OK);
        assert_string_equal(got, "");
    }
    /* The counters each channel used: the server sent twice on 0, once on 1. */
    assert_int_equal(p.server.tx_next[0], 2);
    assert_int_equal(p.server.tx_next[1], 1);
    /* A buffer too small, or a channel the session does not seal. */
    assert_int_equal(seal_wrap(&p.server, 0, (const uint8_t *)"abc", 3, env, 3 + SEAL_OVERHEAD - 1),
                     0);
    assert_int_equal(seal_wrap(&p.server, 2, (const uint8_t *)"abc", 3, env, sizeof env), 0);
    assert_int_equal(p.server.tx_next[0], 2); /* a refusal spends no counter */
    seal_wipe(&p.client);
    seal_wipe(&p.server);
}

/* What each state takes: clear messages pass while off or armed, never once
 * on; an envelope before keys is refused. */
static void test_states(void **state)
{
    (void)state;
    Seal off;
    memset(&off, 0, sizeof off);
    uint8_t clear[] = {1, 2, 3};
    size_t len = 0;
    assert_int_equal(seal_open(&off, 0, clear, sizeof clear, &len), SEAL_OK);
    assert_int_equal(len, sizeof clear);
    assert_int_equal(seal_open(&off, 0, clear, 0, &len), SEAL_OK); /* the codec judges it */
    assert_int_equal(len, 0);
    uint8_t fake[SEAL_OVERHEAD + 4] = {SEAL_TYPE};
    assert_int_equal(seal_open(&off, 0, fake, sizeof fake, &len), SEAL_E_UNKEYED);
    assert_false(seal_on(&off));
    assert_int_equal(seal_wrap(&off, 0, clear, sizeof clear, fake, sizeof fake), 0);

    Pair p;
    pair_start(&p);
    assert_int_equal(seal_open(&p.client, 0, clear, sizeof clear, &len), SEAL_OK); /* armed */
    assert_int_equal(seal_open(&p.server, 0, clear, sizeof clear, &len), SEAL_E_CLEAR);
    assert_int_equal(seal_open(&p.server, 1, clear, 0, &len), SEAL_E_CLEAR);
    uint8_t env[64];
    size_t n = wrap(&p.server, 0, "hi", env, sizeof env);
    char got[64];
    assert_int_equal(open_copy(&p.client, 0, env, n, got, sizeof got), SEAL_OK);
    assert_int_equal(seal_open(&p.client, 0, clear, sizeof clear, &len), SEAL_E_CLEAR); /* on */
    /* Too short to hold a tag, and a channel that is not sealed. */
    uint8_t stub[SEAL_OVERHEAD - 1] = {SEAL_TYPE};
    assert_int_equal(seal_open(&p.server, 0, stub, sizeof stub, &len), SEAL_E_SHORT);
    n = wrap(&p.client, 0, "x", env, sizeof env);
    assert_int_equal(open_copy(&p.server, 2, env, n, got, sizeof got), SEAL_E_CHANNEL);
    assert_int_equal(open_copy(&p.server, 0, env, n, got, sizeof got), SEAL_OK);
    /* A peer's public key that is a low-order point is refused. */
    SealKx mine;
    seal_kx_new(&mine);
    uint8_t zero[SEAL_KX_BYTES] = {0};
    Seal s;
    Err e;
    assert_int_equal(seal_start(&s, SEAL_SERVER, cipher, &mine, zero, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "X25519"));
    assert_int_equal(s.state, SEAL_OFF);
    seal_kx_wipe(&mine);
    /* The wipe leaves nothing of the keys. */
    seal_wipe(&p.server);
    uint8_t none[sizeof p.server];
    memset(none, 0, sizeof none);
    assert_memory_equal(&p.server, none, sizeof none);
    assert_int_equal(p.server.state, SEAL_OFF);
    seal_wipe(&p.client);
}

/* The reliable channel takes exactly the next counter: a repeat, a gap and
 * a reordering are refused, and a refusal moves nothing. */
static void test_reliable_order(void **state)
{
    (void)state;
    Pair p;
    pair_start(&p);
    uint8_t env[4][64];
    size_t n[4];
    char got[64];
    char text[4][8] = {"zero", "one", "two", "three"};
    for (int i = 0; i < 4; i++)
        n[i] = wrap(&p.server, 0, text[i], env[i], sizeof env[i]);
    assert_int_equal(env[3][1], 3);
    assert_int_equal(open_copy(&p.client, 0, env[1], n[1], got, sizeof got), SEAL_E_ORDER);
    assert_int_equal(open_copy(&p.client, 0, env[0], n[0], got, sizeof got), SEAL_OK);
    assert_string_equal(got, "zero");
    assert_int_equal(open_copy(&p.client, 0, env[0], n[0], got, sizeof got), SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.client, 0, env[2], n[2], got, sizeof got), SEAL_E_ORDER);
    assert_int_equal(open_copy(&p.client, 0, env[1], n[1], got, sizeof got), SEAL_OK);
    assert_string_equal(got, "one");
    /* A forgery with the right counter moves nothing either. */
    uint8_t bad[64];
    memcpy(bad, env[2], n[2]);
    bad[n[2] - 1] ^= 0x01;
    size_t len;
    assert_int_equal(seal_open(&p.client, 0, bad, n[2], &len), SEAL_E_FORGED);
    assert_int_equal(open_copy(&p.client, 0, env[2], n[2], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.client, 0, env[3], n[3], got, sizeof got), SEAL_OK);
    assert_string_equal(got, "three");
    /* One channel's envelope does not open on the other: the nonce differs. */
    size_t m = wrap(&p.server, 1, "tick", env[0], sizeof env[0]);
    memcpy(bad, env[0], m);
    bad[1] = 4; /* the reliable channel's next counter */
    assert_int_equal(seal_open(&p.client, 0, bad, m, &len), SEAL_E_FORGED);
    assert_int_equal(open_copy(&p.client, 1, env[0], m, got, sizeof got), SEAL_OK);
    seal_wipe(&p.client);
    seal_wipe(&p.server);
}

/* The tick channel's window at its edges: SEAL_WINDOW counters judged, the
 * newest included; one just behind it is stale; each taken once only; a
 * jump past the whole window forgets it. */
static void test_replay_window(void **state)
{
    (void)state;
    Pair p;
    pair_on(&p);
    enum { N = 200 };
    static uint8_t env[N][64];
    static size_t n[N];
    char got[64];
    for (int i = 0; i < N; i++) {
        char text[16];
        snprintf(text, sizeof text, "tick %d", i);
        n[i] = wrap(&p.client, 1, text, env[i], sizeof env[i]);
    }
    /* Out of order within the window, each once. */
    assert_int_equal(open_copy(&p.server, 1, env[5], n[5], got, sizeof got), SEAL_OK);
    assert_string_equal(got, "tick 5");
    assert_int_equal(open_copy(&p.server, 1, env[3], n[3], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[5], n[5], got, sizeof got), SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.server, 1, env[3], n[3], got, sizeof got), SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.server, 1, env[0], n[0], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[4], n[4], got, sizeof got), SEAL_OK);
    /* Newest 100: 100 - 63 = 37 is the oldest still judged, 36 is stale. */
    assert_int_equal(open_copy(&p.server, 1, env[100], n[100], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[100 - SEAL_WINDOW], n[100 - SEAL_WINDOW], got,
                               sizeof got),
                     SEAL_E_STALE);
    assert_int_equal(open_copy(&p.server, 1, env[100 - SEAL_WINDOW + 1],
                               n[100 - SEAL_WINDOW + 1], got, sizeof got),
                     SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[100 - SEAL_WINDOW + 1],
                               n[100 - SEAL_WINDOW + 1], got, sizeof got),
                     SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.server, 1, env[99], n[99], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[100], n[100], got, sizeof got), SEAL_E_REPLAY);
    /* Taken below the newest are remembered as the window slides by one. */
    assert_int_equal(open_copy(&p.server, 1, env[101], n[101], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[99], n[99], got, sizeof got), SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.server, 1, env[100 - SEAL_WINDOW + 1],
                               n[100 - SEAL_WINDOW + 1], got, sizeof got),
                     SEAL_E_STALE);
    /* A jump of exactly the window, then of more: everything behind is stale,
     * nothing ahead of it was taken. */
    assert_int_equal(open_copy(&p.server, 1, env[101 + SEAL_WINDOW], n[101 + SEAL_WINDOW], got,
                               sizeof got),
                     SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[101], n[101], got, sizeof got), SEAL_E_STALE);
    assert_int_equal(open_copy(&p.server, 1, env[102], n[102], got, sizeof got), SEAL_OK);
    /* Then a jump of less than the window: what was taken stays taken. */
    assert_int_equal(open_copy(&p.server, 1, env[199], n[199], got, sizeof got), SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[101 + SEAL_WINDOW], n[101 + SEAL_WINDOW], got,
                               sizeof got),
                     SEAL_E_REPLAY);
    assert_int_equal(open_copy(&p.server, 1, env[199 - SEAL_WINDOW], n[199 - SEAL_WINDOW], got,
                               sizeof got),
                     SEAL_E_STALE);
    assert_int_equal(open_copy(&p.server, 1, env[199 - SEAL_WINDOW + 1],
                               n[199 - SEAL_WINDOW + 1], got, sizeof got),
                     SEAL_OK);
    assert_int_equal(open_copy(&p.server, 1, env[198], n[198], got, sizeof got), SEAL_OK);
    assert_string_equal(got, "tick 198");
    /* A forged counter far ahead moves nothing: 197 still opens. */
    uint8_t bad[64];
    memcpy(bad, env[197], n[197]);
    bad[8] = 0x01; /* counter 197 + 2^56 */
    size_t len;
    assert_int_equal(seal_open(&p.server, 1, bad, n[197], &len), SEAL_E_FORGED);
    assert_int_equal(open_copy(&p.server, 1, env[197], n[197], got, sizeof got), SEAL_OK);
    /* A counter no sender reaches is not even decrypted. */
    memcpy(bad, env[196], n[196]);
    bad[8] = 0x40; /* 2^62 and more */
    assert_int_equal(seal_open(&p.server, 1, bad, n[196], &len), SEAL_E_FORGED);
    seal_wipe(&p.client);
    seal_wipe(&p.server);
}

/* Another session's key, and a flipped bit anywhere in the envelope: none
 * opens, and the good one still does after them all. */
static void test_forgeries(void **state)
{
    (void)state;
    Pair p, other;
    pair_on(&p);
    pair_on(&other);
    uint8_t env[64], bad[64];
    char got[64];
    size_t n = wrap(&p.client, 1, "input 34", env, sizeof env);
    size_t m = wrap(&other.client, 1, "input 34", bad, sizeof bad);
    assert_int_equal(m, n);
    assert_int_equal(open_copy(&p.server, 1, bad, m, got, sizeof got), SEAL_E_FORGED);
    for (size_t i = 1; i < n; i++)
        for (int bit = 0; bit < 8; bit++) {
            memcpy(bad, env, n);
            bad[i] ^= (uint8_t)(1u << bit);
            size_t len;
            int v = seal_open(&p.server, 1, bad, n, &len);
            /* A bit in the counter's top byte makes it one no sender
             * reaches; elsewhere in the counter it is another nonce. */
            assert_int_equal(v, SEAL_E_FORGED);
        }
    /* The first byte flipped is not an envelope at all. */
    memcpy(bad, env, n);
    bad[0] ^= 1;
    size_t len;
    assert_int_equal(seal_open(&p.server, 1, bad, n, &len), SEAL_E_CLEAR);
    /* One byte short, or one more: the tag is read from elsewhere. */
    memcpy(bad, env, n);
    assert_int_equal(seal_open(&p.server, 1, bad, n - 1, &len), SEAL_E_FORGED);
    memcpy(bad, env, n);
    bad[n] = 0;
    assert_int_equal(seal_open(&p.server, 1, bad, n + 1, &len), SEAL_E_FORGED);
    assert_int_equal(open_copy(&p.server, 1, env, n, got, sizeof got), SEAL_OK);
    assert_string_equal(got, "input 34");
    /* The verdicts have words for the log. */
    for (int v = 0; v < SEAL_VERDICTS; v++)
        assert_string_not_equal(seal_verdict_text(v), "an unknown verdict");
    assert_string_equal(seal_verdict_text(SEAL_VERDICTS), "an unknown verdict");
    seal_wipe(&p.client);
    seal_wipe(&p.server);
    seal_wipe(&other.client);
    seal_wipe(&other.server);
}

/* Which cipher a client picks, and what seal_start takes. */
static void test_choice(void **state)
{
    (void)state;
    unsigned mine = seal_ciphers();
    assert_true(mine & SEAL_CHACHA20_POLY1305);
    assert_int_equal(mine & ~(unsigned)(SEAL_CHACHA20_POLY1305 | SEAL_AES256_GCM), 0);
    int best = mine & SEAL_AES256_GCM ? SEAL_AES256_GCM : SEAL_CHACHA20_POLY1305;
    unsigned all = SEAL_CHACHA20_POLY1305 | SEAL_AES256_GCM;
    assert_int_equal(seal_choose(all, 0), best);
    assert_int_equal(seal_choose(SEAL_CHACHA20_POLY1305, 0), SEAL_CHACHA20_POLY1305);
    assert_int_equal(seal_choose(all, SEAL_CHACHA20_POLY1305), SEAL_CHACHA20_POLY1305);
    assert_int_equal(seal_choose(SEAL_CHACHA20_POLY1305, SEAL_AES256_GCM), SEAL_CHACHA20_POLY1305);
    /* SEAL_NONE only when wished and offered. */
    assert_int_equal(seal_choose(all | SEAL_NONE, 0), best);
    assert_int_equal(seal_choose(all, SEAL_NONE), best);
    assert_int_equal(seal_choose(all | SEAL_NONE, SEAL_NONE), SEAL_NONE);
    assert_int_equal(seal_choose(all, 0x40), best);
    SealKx a, b;
    seal_kx_new(&a);
    seal_kx_new(&b);
    Seal s;
    Err e;
    static const int bad[] = {0, 0x03, 0x04, 0x40, 0x81, -1};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(seal_start(&s, SEAL_SERVER, bad[i], &a, b.public_key, &e), ERR_INVALID);
        assert_non_null(strstr(e.msg, "not one this machine runs"));
    }
    if (!(mine & SEAL_AES256_GCM))
        assert_int_equal(seal_start(&s, SEAL_SERVER, SEAL_AES256_GCM, &a, b.public_key, &e),
                         ERR_INVALID);
    assert_string_equal(seal_cipher_name(SEAL_AES256_GCM), "AES-256-GCM");
    assert_string_equal(seal_cipher_name(SEAL_CHACHA20_POLY1305), "ChaCha20-Poly1305");
    assert_string_equal(seal_cipher_name(SEAL_NONE), "none");
    assert_string_equal(seal_cipher_name(7), "unknown");
    seal_kx_wipe(&a);
    seal_kx_wipe(&b);
}

/* SEAL_NONE: the counters and the window as sealed, the message in clear, a
 * zero tag; what a real cipher refuses it takes, which is why no real
 * session runs it. */
static void test_none(void **state)
{
    (void)state;
    cipher = SEAL_NONE;
    Pair p;
    pair_on(&p);
    uint8_t env[64];
    char got[64];
    size_t n = wrap(&p.client, 1, "input", env, sizeof env);
    assert_memory_equal(env + SEAL_HEADER_BYTES, "input", 5);
    uint8_t zero[SEAL_TAG_BYTES] = {0};
    assert_memory_equal(env + n - SEAL_TAG_BYTES, zero, SEAL_TAG_BYTES);
    assert_int_equal(open_copy(&p.server, 1, env, n, got, sizeof got), SEAL_OK);
    assert_string_equal(got, "input");
    assert_int_equal(open_copy(&p.server, 1, env, n, got, sizeof got), SEAL_E_REPLAY);
    n = wrap(&p.client, 1, "input", env, sizeof env);
    env[n - 1] = 1;
    assert_int_equal(open_copy(&p.server, 1, env, n, got, sizeof got), SEAL_E_FORGED);
    env[n - 1] = 0;
    env[SEAL_HEADER_BYTES] = 'I';
    assert_int_equal(open_copy(&p.server, 1, env, n, got, sizeof got), SEAL_OK);
    assert_string_equal(got, "Input");
    seal_wipe(&p.client);
    seal_wipe(&p.server);
}

int main(void)
{
    if (sodium_init() < 0)
        return 1;
    const struct CMUnitTest per_cipher[] = {
        cmocka_unit_test(test_round_trip),    cmocka_unit_test(test_states),
        cmocka_unit_test(test_reliable_order), cmocka_unit_test(test_replay_window),
        cmocka_unit_test(test_forgeries),
    };
    int failed = 0;
    static const int ciphers[] = {SEAL_CHACHA20_POLY1305, SEAL_AES256_GCM};
    for (size_t i = 0; i < sizeof ciphers / sizeof ciphers[0]; i++) {
        cipher = ciphers[i];
        if (!(seal_ciphers() & (unsigned)cipher)) {
            printf("NOT RUN: %s: this CPU lacks its instructions\n", seal_cipher_name(cipher));
            continue;
        }
        printf("cipher %s\n", seal_cipher_name(cipher));
        failed += _cmocka_run_group_tests(seal_cipher_name(cipher), per_cipher,
                                          sizeof per_cipher / sizeof per_cipher[0], NULL, NULL);
    }
    const struct CMUnitTest once[] = {cmocka_unit_test(test_choice), cmocka_unit_test(test_none)};
    return failed + cmocka_run_group_tests(once, NULL, NULL);
}
