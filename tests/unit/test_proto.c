/* test_proto: the wire codec. Every message round-trips; every truncation and
 * every single-byte corruption of every message is either rejected with a
 * message or decodes to a message whose encoding is exactly the corrupted bytes
 * (so the decoder accepts only canonical encodings). Decoding reads from a heap
 * copy of exactly the packet's size, so ASan catches any read past it. */
#include "test_util.h"

#include "base/mem.h"
#include "net/proto.h"
#include "proto_samples.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ProtoMsg samples[PROTO_SAMPLES_MAX];
static int nsamples;

static size_t encode_or_fail(const ProtoMsg *m, uint8_t *buf)
{
    size_t len = 0;
    Err e;
    if (proto_encode(m, buf, PROTO_MAX_MESSAGE, &len, &e))
        fail_msg("%s does not encode: %s", proto_type_name(m->type), e.msg);
    return len;
}

/* Decodes bytes[0..len) from an exact-size heap copy. */
static int decode_exact(const uint8_t *bytes, size_t len, ProtoMsg *m, Err *e)
{
    uint8_t *copy = malloc(len ? len : 1);
    assert_non_null(copy);
    memcpy(copy, bytes, len);
    int rc = proto_decode(copy, len, m, e);
    free(copy);
    return rc;
}

/* The first number between two messages that the protocol never assigned. */
static int first_hole(void)
{
    for (int t = 1; t < 256; t++)
        if (!proto_message_info(t))
            return t;
    fail_msg("no type number is free");
    return 0;
}

static void test_every_type_has_a_sample(void **state)
{
    (void)state;
    int coded = 0;
    for (int k = 0; k < proto_message_count(); k++) {
        const ProtoMessageInfo *row = proto_message_at(k);
        if (!row->coded)
            continue;
        coded++;
        int found = 0;
        for (int i = 0; i < nsamples; i++)
            found |= samples[i].type == row->type;
        if (!found)
            fail_msg("no sample of %s", proto_type_name(row->type));
    }
    assert_true(coded >= 29); /* the messages of protocol 4 */
}

static void test_round_trip(void **state)
{
    (void)state;
    uint8_t a[PROTO_MAX_MESSAGE], b[PROTO_MAX_MESSAGE];
    for (int i = 0; i < nsamples; i++) {
        size_t la = encode_or_fail(&samples[i], a);
        ProtoMsg back;
        Err e;
        if (decode_exact(a, la, &back, &e))
            fail_msg("%s does not decode: %s", proto_type_name(samples[i].type), e.msg);
        assert_int_equal(back.type, samples[i].type);
        assert_int_equal(back.request_id, samples[i].request_id);
        size_t lb = encode_or_fail(&back, b);
        assert_int_equal(la, lb);
        assert_memory_equal(a, b, la);
    }
    /* Spot checks of fields through the round trip. */
    for (int i = 0; i < nsamples; i++) {
        size_t la = encode_or_fail(&samples[i], a);
        ProtoMsg back;
        assert_int_equal(decode_exact(a, la, &back, NULL), 0);
        if (back.type == PROTO_ATTACK_SAVE && back.u.save.privacy == PROTO_PRIVACY_KEEP) {
            assert_string_equal(back.u.save.attack.name, "Overhead Cleave");
            assert_int_equal(back.u.save.attack.interp, INTERP_NLERP);
            assert_float_near(back.u.save.attack.start.deg[2].x, 31.5f, 0.0);
            assert_true(signbit(back.u.save.attack.end.deg[0].z)); /* -0 keeps its sign */
        } else if (back.type == PROTO_REGISTER) {
            assert_string_equal(back.u.auth.name, "Zoë");
            assert_int_equal(back.u.auth.public_key[1], 8);
            assert_int_equal(back.u.auth.signature[63], 189);
        } else if (back.type == PROTO_HELLO_OK) {
            assert_int_equal(back.u.hello_ok.rate, 100);
            assert_int_equal(back.u.hello_ok.burst, 200);
            assert_int_equal(back.u.hello_ok.challenge[31], 0xC0 ^ 31);
        } else if (back.type == PROTO_ATTACK_DELETE) {
            assert_true(back.write_id == 0x0123456789ABCDEFull);
        } else if (back.type == PROTO_ATTACK_LIST_OK) {
            assert_int_equal(back.u.list_ok.entry[2].stats.contact_zone, HURT_LOWER_ARM);
            assert_int_equal(back.u.list_ok.entry[1].stats.damage, 1);
            assert_float_near(back.u.list_ok.entry[0].stats.reach_m, 1.41646957f, 0.0);
        } else if (back.type == PROTO_ATTACK) {
            assert_int_equal(back.u.attack.stats.contact_zone, HURT_HEAD);
            assert_int_equal(back.u.attack.stats.startup_ticks, 12);
        } else if (back.type == PROTO_LOGIN_OK) {
            assert_true(back.u.player.player_id == 0x7FFFFFFFFFFFFFFFull);
        }
    }
}

static void test_little_endian_header(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE];
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_ATTACK_GET;
    m.request_id = 0x11223344u;
    m.u.id.id = 0x0102030405060708ull;
    size_t len = encode_or_fail(&m, buf);
    static const uint8_t want[] = {
        PROTO_ATTACK_GET, 0x44, 0x33, 0x22, 0x11, 8, 7, 6, 5, 4, 3, 2, 1};
    assert_int_equal(len, sizeof want);
    assert_memory_equal(buf, want, sizeof want);
}

static void test_every_truncation_is_rejected(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE];
    for (int i = 0; i < nsamples; i++) {
        size_t len = encode_or_fail(&samples[i], buf);
        for (size_t cut = 0; cut < len; cut++) {
            ProtoMsg m;
            Err e;
            err_clear(&e);
            int rc = decode_exact(buf, cut, &m, &e);
            if (rc >= 0)
                fail_msg("%s cut to %zu of %zu bytes decoded", proto_type_name(samples[i].type),
                         cut, len);
            assert_true(e.msg[0] != '\0');
        }
    }
}

static void test_trailing_bytes_are_rejected(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE];
    for (int i = 0; i < nsamples; i++) {
        size_t len = encode_or_fail(&samples[i], buf);
        buf[len] = 0;
        ProtoMsg m;
        Err e;
        assert_int_equal(decode_exact(buf, len + 1, &m, &e), ERR_INVALID);
        assert_non_null(strstr(e.msg, "trailing"));
    }
}

static void test_every_corruption_is_clean(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE], again[PROTO_MAX_MESSAGE];
    long accepted = 0, rejected = 0;
    for (int i = 0; i < nsamples; i++) {
        size_t len = encode_or_fail(&samples[i], buf);
        for (size_t pos = 0; pos < len; pos++) {
            /* A long message (a replay chunk, a match list) is corrupted all
             * through its first 512 bytes and its last 64, and at every
             * seventh byte between: its fields repeat. */
            if (len > 1024 && pos >= 512 && pos + 64 < len && pos % 7 != 0)
                continue;
            uint8_t orig = buf[pos];
            for (int v = 0; v < 256; v++) {
                if (v == orig)
                    continue;
                buf[pos] = (uint8_t)v;
                ProtoMsg m;
                Err e;
                err_clear(&e);
                int rc = decode_exact(buf, len, &m, &e);
                if (rc) {
                    assert_true(rc == ERR_INVALID || rc == ERR_RANGE || rc == ERR_LIMIT ||
                                rc == ERR_NOTFOUND);
                    assert_true(e.msg[0] != '\0');
                    rejected++;
                    continue;
                }
                /* Accepted: it must be a canonical encoding of what it decoded to. */
                size_t l2 = 0;
                if (proto_encode(&m, again, sizeof again, &l2, &e))
                    fail_msg("%s byte %zu = %d decoded but does not re-encode: %s",
                             proto_type_name(samples[i].type), pos, v, e.msg);
                assert_int_equal(l2, len);
                assert_memory_equal(again, buf, len);
                accepted++;
            }
            buf[pos] = orig;
        }
    }
    assert_true(rejected > 0 && accepted > 0);
}

static size_t sample_bytes(int type, uint8_t *buf, ProtoMsg *m)
{
    for (int i = 0; i < nsamples; i++)
        if (samples[i].type == type) {
            *m = samples[i];
            return encode_or_fail(m, buf);
        }
    fail_msg("no sample of %d", type);
    return 0;
}

static void test_specific_rejections(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE];
    ProtoMsg m, out;
    Err e;
    /* A NaN angle: the first float of the poses after the write id, the
     * attack id, privacy, name and interp. */
    size_t len = sample_bytes(PROTO_ATTACK_SAVE, buf, &m);
    size_t at = PROTO_HEADER_BYTES + 8 + 8 + 1 + 1 + strlen(m.u.save.attack.name) + 1;
    static const uint8_t nan_bits[4] = {0x00, 0x00, 0xC0, 0x7F};
    memcpy(buf + at, nan_bits, 4);
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "start.upper_arm"));
    static const uint8_t inf_bits[4] = {0x00, 0x00, 0x80, 0xFF};
    memcpy(buf + at, inf_bits, 4);
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_RANGE);
    /* The header survives a failed decode, to name the request in the reply. */
    assert_int_equal(out.type, PROTO_ATTACK_SAVE);
    assert_int_equal(out.request_id, m.request_id);

    /* A string length over its cap. */
    len = sample_bytes(PROTO_REGISTER, buf, &m);
    buf[PROTO_HEADER_BYTES] = PROTO_MAX_NAME + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);
    /* A zero inside a string. */
    len = sample_bytes(PROTO_REGISTER, buf, &m);
    buf[PROTO_HEADER_BYTES + 1] = 0;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);

    /* Unknown and reserved types. */
    uint8_t unknown[PROTO_HEADER_BYTES] = {200, 1, 0, 0, 0};
    assert_int_equal(decode_exact(unknown, sizeof unknown, &out, &e), ERR_NOTFOUND);
    uint8_t unassigned[PROTO_HEADER_BYTES] = {(uint8_t)first_hole(), 1, 0, 0, 0}; /* a hole */
    assert_int_equal(decode_exact(unassigned, sizeof unassigned, &out, &e), ERR_NOTFOUND);
    /* Every number without a row of the codec, a hole or not a message (sealed). */
    for (int t = 0; t < 256; t++) {
        const ProtoMessageInfo *row = proto_message_info(t);
        if (row && row->coded)
            continue;
        unassigned[0] = (uint8_t)t;
        assert_int_equal(decode_exact(unassigned, sizeof unassigned, &out, &e), ERR_NOTFOUND);
    }
    uint8_t zero[PROTO_HEADER_BYTES] = {0, 1, 0, 0, 0};
    assert_int_equal(decode_exact(zero, sizeof zero, &out, &e), ERR_NOTFOUND);

    /* An id of 2^63 or more. */
    len = sample_bytes(PROTO_ATTACK_GET, buf, &m);
    buf[PROTO_HEADER_BYTES + 7] = 0x80;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);

    /* Input bit 7, an empty history, a too long one, a match id of 2^63.
     * After the header: match id (8), tick (4), count (1), the inputs. */
    len = sample_bytes(PROTO_INPUT, buf, &m);
    buf[PROTO_HEADER_BYTES + 13] = 0x80;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_INPUT, buf, &m);
    buf[PROTO_HEADER_BYTES + 12] = 0;
    assert_true(decode_exact(buf, len, &out, &e) < 0);
    buf[PROTO_HEADER_BYTES + 12] = PROTO_INPUT_HISTORY + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);
    len = sample_bytes(PROTO_INPUT, buf, &m);
    buf[PROTO_HEADER_BYTES + 7] = 0x80;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "match_id"));

    /* Matches. A queue of another mode, a bot name against a player, no bot
     * name against a bot. */
    len = sample_bytes(PROTO_QUEUE, buf, &m);
    buf[PROTO_HEADER_BYTES] = 2;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "queue.mode"));
    buf[PROTO_HEADER_BYTES] = PROTO_QUEUE_PLAYER; /* with the bot's name still there */
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "queue.bot"));
    memset(&m, 0, sizeof m);
    m.type = PROTO_QUEUE;
    m.u.queue.mode = PROTO_QUEUE_BOT;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    m.u.queue.mode = PROTO_QUEUE_PLAYER;
    len = encode_or_fail(&m, buf);
    buf[PROTO_HEADER_BYTES] = PROTO_QUEUE_BOT;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    /* A spectator is side 2, nothing is side 3; a loadout of five. */
    len = sample_bytes(PROTO_MATCH_START, buf, &m);
    buf[PROTO_HEADER_BYTES + 8] = 3;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "side"));
    /* A winner of 2, an outcome or reason past the last, stored not a flag.
     * After the header: match id (8), winner, outcome, reason. */
    len = sample_bytes(PROTO_MATCH_END, buf, &m);
    buf[PROTO_HEADER_BYTES + 8] = 2;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "winner"));
    len = sample_bytes(PROTO_MATCH_END, buf, &m);
    buf[PROTO_HEADER_BYTES + 9] = PROTO_OUTCOME_UNFINISHED + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_MATCH_END, buf, &m);
    buf[PROTO_HEADER_BYTES + 10] = PROTO_END_NONE + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    /* Replay chunks: over the cap, past the blob's end, a blob over the
     * largest replay. After the header: match id (8), total (4), offset (4),
     * count (2). */
    len = sample_bytes(PROTO_REPLAY, buf, &m);
    buf[PROTO_HEADER_BYTES + 16] = (uint8_t)((PROTO_REPLAY_CHUNK + 1) & 0xFF);
    buf[PROTO_HEADER_BYTES + 17] = (uint8_t)((PROTO_REPLAY_CHUNK + 1) >> 8);
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);
    len = sample_bytes(PROTO_REPLAY, buf, &m);
    buf[PROTO_HEADER_BYTES + 8] = 10; /* total: 10 + 256 * the old high byte */
    buf[PROTO_HEADER_BYTES + 9] = 0;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_REPLAY, buf, &m);
    buf[PROTO_HEADER_BYTES + 11] = 0x01; /* total 16 MiB and more */
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);
    memset(&m, 0, sizeof m);
    m.type = PROTO_REPLAY;
    m.u.replay.total = 10;
    m.u.replay.offset = 8;
    m.u.replay.count = 3;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    /* A list of which 3, of 0 or too many. */
    len = sample_bytes(PROTO_MATCH_LIST, buf, &m);
    buf[PROTO_HEADER_BYTES] = 3;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_MATCH_LIST, buf, &m);
    buf[len - 1] = 0;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    buf[len - 1] = PROTO_MATCH_LIST_MAX + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);

    /* A loadout of five, a page of zero or too many. */
    len = sample_bytes(PROTO_LOADOUT_SET, buf, &m);
    buf[PROTO_HEADER_BYTES + 8] = PROTO_LOADOUT_MAX + 1; /* after the write id */
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);
    len = sample_bytes(PROTO_ATTACK_LIST, buf, &m);
    buf[len - 1] = 0;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    buf[len - 1] = PROTO_LIST_MAX + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_LIMIT);

    /* Writes: a write id of 0 or of 2^63 and more; a privacy that is not keep,
     * shared or private. */
    len = sample_bytes(PROTO_ATTACK_DELETE, buf, &m);
    memset(buf + PROTO_HEADER_BYTES, 0, 8);
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "write_id"));
    buf[PROTO_HEADER_BYTES + 7] = 0x80;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_ATTACK_SAVE, buf, &m);
    buf[PROTO_HEADER_BYTES + 8 + 8] = PROTO_PRIVACY_PRIVATE + 1;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "privacy"));
    /* register_ok's created is a flag; hello_ok's rate is at least 1 and its
     * burst at least the rate. */
    len = sample_bytes(PROTO_REGISTER_OK, buf, &m);
    buf[len - 1] = 2;
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    len = sample_bytes(PROTO_HELLO_OK, buf, &m);
    memset(buf + len - 8, 0, 4);
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "rate"));
    len = sample_bytes(PROTO_HELLO_OK, buf, &m);
    memset(buf + len - 4, 0, 4);
    buf[len - 4] = 99; /* burst 99 under a rate of 100 */
    assert_int_equal(decode_exact(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "burst"));

    /* An oversized packet is refused before anything is read. */
    uint8_t *big = calloc(1, PROTO_MAX_MESSAGE + 1);
    assert_non_null(big);
    assert_int_equal(proto_decode(big, PROTO_MAX_MESSAGE + 1, &out, &e), ERR_LIMIT);
    free(big);
    assert_int_equal(decode_exact(buf, 0, &out, &e), ERR_INVALID);
}

static void test_encoder_refuses_what_decoder_would(void **state)
{
    (void)state;
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len;
    ProtoMsg m;
    Err e;
    memset(&m, 0, sizeof m);
    m.type = PROTO_REGISTER;
    memset(m.u.auth.name, 'a', PROTO_MAX_NAME + 1); /* one over, unterminated within cap */
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    m.type = PROTO_ERROR;
    m.u.error.code = 0;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    memset(&m, 0, sizeof m);
    m.type = PROTO_ATTACK_SAVE;
    snprintf(m.u.save.attack.name, sizeof m.u.save.attack.name, "x");
    m.u.save.attack.end.deg[1].y = NAN;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    m.write_id = 0; /* a write without its id */
    snprintf(m.u.save.attack.name, sizeof m.u.save.attack.name, "x");
    m.u.save.attack.end.deg[1].y = 0.0f;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "write_id"));
    m.write_id = 1;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), 0);
    m.u.save.privacy = 3;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    m.type = (uint8_t)first_hole(); /* no message of this number */
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
    /* A buffer too small. */
    memset(&m, 0, sizeof m);
    m.type = PROTO_ATTACK_GET;
    assert_int_equal(proto_encode(&m, buf, 6, &len, &e), ERR_LIMIT);
    assert_int_equal(len, 0);
}

/* A hello of any version decodes, so that the server can name both versions:
 * these are the bytes protocol 1's fight-bot sent. */
static void test_hello_layout_is_frozen(void **state)
{
    (void)state;
    static const uint8_t v1[] = {PROTO_HELLO, 1,   0,   0,   0,   1, 0,   9,   'f', 'i', 'g', 'h',
                                 't',         '-', 'b', 'o', 't', 5, '0', '.', '1', '.', '0'};
    ProtoMsg m;
    Err e;
    assert_int_equal(decode_exact(v1, sizeof v1, &m, &e), 0);
    assert_int_equal(m.u.hello.version, 1);
    assert_string_equal(m.u.hello.software, "fight-bot");
    assert_string_equal(m.u.hello.software_version, "0.1.0");
    uint8_t buf[PROTO_MAX_MESSAGE];
    m.u.hello.version = PROTO_VERSION;
    size_t len = encode_or_fail(&m, buf);
    assert_int_equal(len, sizeof v1);
    assert_memory_equal(buf + PROTO_HEADER_BYTES + 2, v1 + PROTO_HEADER_BYTES + 2,
                        sizeof v1 - PROTO_HEADER_BYTES - 2);
}

/* What register and login sign: the domain, the type, the challenge, the
 * server's half of the session keys and its ciphers, the client's half and
 * its cipher, the name, and the key for register; nothing else, byte for
 * byte. */
static void test_auth_message(void **state)
{
    (void)state;
    ProtoBinding b;
    uint8_t key[PROTO_KEY_BYTES];
    for (int i = 0; i < PROTO_CHALLENGE_BYTES; i++)
        b.challenge[i] = (uint8_t)(i + 1);
    memset(key, 0xAB, sizeof key);
    memset(b.server_kx, 0x5E, sizeof b.server_kx);
    memset(b.client_kx, 0xC1, sizeof b.client_kx);
    b.ciphers = PROTO_CIPHER_CHACHA20_POLY1305 | PROTO_CIPHER_AES256_GCM;
    b.cipher = PROTO_CIPHER_AES256_GCM;
    uint8_t login[PROTO_AUTH_MESSAGE_MAX], reg[PROTO_AUTH_MESSAGE_MAX];
    size_t ln = proto_auth_message(PROTO_LOGIN, &b, "Zoë", NULL, login, sizeof login);
    size_t rn = proto_auth_message(PROTO_REGISTER, &b, "Zoë", key, reg, sizeof reg);
    size_t d = strlen(PROTO_AUTH_DOMAIN);
    size_t at = d + 1 + PROTO_CHALLENGE_BYTES; /* the server's half */
    size_t name_at = at + 2 * PROTO_KX_BYTES + 2;
    assert_int_equal(ln, name_at + 1 + 4);
    assert_int_equal(rn, ln + PROTO_KEY_BYTES);
    assert_memory_equal(login, "fight-auth/4", d);
    assert_int_equal(login[d], PROTO_LOGIN);
    assert_int_equal(reg[d], PROTO_REGISTER);
    assert_memory_equal(login + d + 1, b.challenge, PROTO_CHALLENGE_BYTES);
    assert_memory_equal(login + at, b.server_kx, PROTO_KX_BYTES);
    assert_int_equal(login[at + PROTO_KX_BYTES], 0x03);
    assert_memory_equal(login + at + PROTO_KX_BYTES + 1, b.client_kx, PROTO_KX_BYTES);
    assert_int_equal(login[at + 2 * PROTO_KX_BYTES + 1], PROTO_CIPHER_AES256_GCM);
    assert_int_equal(login[name_at], 4);
    assert_memory_equal(login + name_at + 1, "Zoë", 4);
    assert_memory_equal(reg + ln, key, PROTO_KEY_BYTES);
    /* Another challenge, either half of the keys, the ciphers offered or the
     * one picked: other bytes. */
    uint8_t other[PROTO_AUTH_MESSAGE_MAX];
    for (int k = 0; k < 5; k++) {
        ProtoBinding c = b;
        if (k == 0)
            c.challenge[5] ^= 1;
        else if (k == 1)
            c.server_kx[31] ^= 1;
        else if (k == 2)
            c.client_kx[0] ^= 1;
        else if (k == 3)
            c.ciphers = PROTO_CIPHER_CHACHA20_POLY1305;
        else
            c.cipher = PROTO_CIPHER_CHACHA20_POLY1305;
        assert_int_equal(proto_auth_message(PROTO_LOGIN, &c, "Zoë", NULL, other, sizeof other),
                         ln);
        assert_memory_not_equal(other, login, ln);
    }
    /* The longest name fits PROTO_AUTH_MESSAGE_MAX; a longer one or a small
     * buffer gives 0. */
    char name[PROTO_MAX_NAME + 2];
    memset(name, 'n', PROTO_MAX_NAME);
    name[PROTO_MAX_NAME] = '\0';
    assert_true(proto_auth_message(PROTO_REGISTER, &b, name, key, reg, sizeof reg) > 0);
    name[PROTO_MAX_NAME] = 'n';
    name[PROTO_MAX_NAME + 1] = '\0';
    assert_int_equal(proto_auth_message(PROTO_LOGIN, &b, name, NULL, reg, sizeof reg), 0);
    assert_int_equal(proto_auth_message(PROTO_LOGIN, &b, "Zoë", NULL, reg, 10), 0);
}

/* hello_ok's ciphers and a login's cipher: known ones, ChaCha20 always
 * offered, one picked. */
static void test_ciphers(void **state)
{
    (void)state;
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_HELLO_OK;
    m.u.hello_ok.rate = m.u.hello_ok.burst = 1;
    uint8_t buf[PROTO_MAX_MESSAGE];
    size_t len;
    Err e;
    static const uint8_t sets[] = {0x01, 0x03, 0x81, 0x83};
    for (size_t i = 0; i < sizeof sets; i++) {
        m.u.hello_ok.ciphers = sets[i];
        assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), 0);
    }
    static const uint8_t bad_sets[] = {0x00, 0x02, 0x80, 0x05, 0x41};
    for (size_t i = 0; i < sizeof bad_sets; i++) {
        m.u.hello_ok.ciphers = bad_sets[i];
        assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
        assert_non_null(strstr(e.msg, "hello_ok.ciphers"));
    }
    /* The decoder refuses a bad set in the bytes too. */
    m.u.hello_ok.ciphers = 0x01;
    assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), 0);
    size_t at = len - 9; /* ciphers, then rate and burst */
    assert_int_equal(buf[at], 0x01);
    buf[at] = 0x02;
    ProtoMsg out;
    assert_int_equal(proto_decode(buf, len, &out, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "hello_ok.ciphers"));
    memset(&m, 0, sizeof m);
    m.type = PROTO_LOGIN;
    snprintf(m.u.auth.name, sizeof m.u.auth.name, "x");
    static const uint8_t picks[] = {0x01, 0x02, 0x80};
    for (size_t i = 0; i < sizeof picks; i++) {
        m.u.auth.cipher = picks[i];
        assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), 0);
        assert_int_equal(proto_decode(buf, len, &out, &e), 0);
        assert_int_equal(out.u.auth.cipher, picks[i]);
    }
    static const uint8_t bad_picks[] = {0x00, 0x03, 0x04, 0x81};
    for (size_t i = 0; i < sizeof bad_picks; i++) {
        m.u.auth.cipher = bad_picks[i];
        assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
        m.type = PROTO_REGISTER;
        assert_int_equal(proto_encode(&m, buf, sizeof buf, &len, &e), ERR_INVALID);
        m.type = PROTO_LOGIN;
    }
}

static void test_pose_blob(void **state)
{
    (void)state;
    ArmPose a, b, a2, b2;
    for (int k = 0; k < ARM_BONES; k++) {
        a.deg[k] = vec3_make((float)k, -1.5f * (float)k, 90.0f);
        b.deg[k] = vec3_make(-0.0f, 1e-7f, -180.0f);
    }
    uint8_t blob[PROTO_POSE_BYTES];
    proto_pose_pack(&a, &b, blob);
    assert_int_equal(proto_pose_unpack(blob, &a2, &b2, NULL), 0);
    assert_memory_equal(&a, &a2, sizeof a);
    assert_memory_equal(&b, &b2, sizeof b);
    blob[PROTO_POSE_BYTES - 1] = 0x7F; /* the last float's exponent all ones */
    blob[PROTO_POSE_BYTES - 2] = 0xFF;
    Err e;
    assert_int_equal(proto_pose_unpack(blob, &a2, &b2, &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "end.hand"));
}

static void test_names_and_codes(void **state)
{
    (void)state;
    for (int c = 1; c < PROTO_CODE_COUNT; c++) {
        assert_string_not_equal(proto_code_name(c), "unknown");
        for (int d = c + 1; d < PROTO_CODE_COUNT; d++)
            assert_string_not_equal(proto_code_name(c), proto_code_name(d));
        assert_true(proto_code_to_err(c) < 0);
    }
    assert_string_equal(proto_code_name(0), "unknown");
    assert_string_equal(proto_code_name(PROTO_CODE_COUNT), "unknown");
    assert_int_equal(proto_code_from_err(ERR_RANGE), PROTO_E_RANGE);
    assert_int_equal(proto_code_from_err(ERR_DENIED), PROTO_E_DENIED);
    for (int i = 0; i < nsamples; i++)
        assert_string_not_equal(proto_type_name(samples[i].type), "unknown");
    assert_true(proto_is_request(PROTO_ATTACK_SAVE));
    assert_false(proto_is_request(PROTO_ATTACK_SAVED));
    assert_false(proto_is_request(PROTO_INPUT));
    assert_true(proto_is_request(PROTO_QUEUE));
    assert_true(proto_is_request(PROTO_WATCH));
    assert_true(proto_is_request(PROTO_LEAVE));
    assert_true(proto_is_request(PROTO_REPLAY_GET));
    assert_true(proto_is_request(PROTO_MATCH_LIST));
    assert_false(proto_is_request(PROTO_SNAPSHOT));
    assert_false(proto_is_request(PROTO_MATCH_START));
    assert_false(proto_is_request(PROTO_MATCH_END));
    assert_false(proto_is_request(PROTO_REPLAY));
    assert_false(proto_is_write(PROTO_QUEUE));
    assert_true(proto_is_write(PROTO_ATTACK_SAVE));
    assert_true(proto_is_write(PROTO_ATTACK_DELETE));
    assert_true(proto_is_write(PROTO_LOADOUT_SET));
    assert_false(proto_is_write(PROTO_ATTACK_GET));
    assert_false(proto_is_write(PROTO_REGISTER));
    /* The table's rows: in number order, named once, and what the lookups say. */
    int rows = proto_message_count();
    assert_true(rows > 0);
    assert_null(proto_message_at(rows));
    assert_null(proto_message_info(0));
    for (int k = 0; k < rows; k++) {
        const ProtoMessageInfo *row = proto_message_at(k);
        assert_non_null(row);
        assert_ptr_equal(proto_message_info(row->type), row);
        if (k > 0)
            assert_true(proto_message_at(k - 1)->type < row->type);
        for (int j = 0; j < k; j++)
            assert_string_not_equal(proto_message_at(j)->name, row->name);
        assert_string_equal(proto_type_name(row->type), row->name);
        assert_int_equal(proto_is_request(row->type), row->request);
        assert_int_equal(proto_is_write(row->type), row->write);
        assert_true(!row->write || row->request);
    }
    assert_false(proto_message_info(PROTO_SEALED)->coded);
    assert_string_equal(proto_type_name(first_hole()), "unknown");
    assert_string_equal(proto_code_name(PROTO_E_NO_PLAYER), "no_player");
    assert_int_equal(proto_code_to_err(PROTO_E_NO_PLAYER), ERR_NOTFOUND);
}

int main(void)
{
    nsamples = proto_samples(samples, PROTO_SAMPLES_MAX);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_type_has_a_sample),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_little_endian_header),
        cmocka_unit_test(test_every_truncation_is_rejected),
        cmocka_unit_test(test_trailing_bytes_are_rejected),
        cmocka_unit_test(test_every_corruption_is_clean),
        cmocka_unit_test(test_specific_rejections),
        cmocka_unit_test(test_encoder_refuses_what_decoder_would),
        cmocka_unit_test(test_hello_layout_is_frozen),
        cmocka_unit_test(test_auth_message), cmocka_unit_test(test_ciphers),
        cmocka_unit_test(test_pose_blob),
        cmocka_unit_test(test_names_and_codes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
