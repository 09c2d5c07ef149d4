/* test_proto_bytes: the wire's bytes, pinned. tests/data/proto_bytes.txt holds
 * the exact encoding of every sample message (proto_samples) as the codec wrote
 * it when the file was recorded, and a hash of every error the decoder gives
 * for the sample's truncations, one trailing byte and a spread of single-byte
 * corruptions (return code and message, byte offsets and field names
 * included). The test encodes every sample and compares byte for byte,
 * decodes the recorded bytes back to the sample itself, and recomputes the
 * error hashes: a change to the codec that moves a byte or rewords an error
 * fails here and says which message.
 *
 *   test_proto_bytes --write FILE   records the file anew (a deliberate change
 *                                   of the protocol only: bump PROTO_VERSION)
 *   test_proto_bytes --errors N     prints sample N's errors one a line
 */
#include "test_util.h"

#include "net/proto.h"
#include "proto_samples.h"

#include <inttypes.h>

#define BYTES_FILE FIGHT_TEST_DATA_DIR "/proto_bytes.txt"
#define HEX_PER_LINE 64

static ProtoMsg samples[PROTO_SAMPLES_MAX];
static int nsamples;

static size_t encode_sample(const ProtoMsg *m, uint8_t *buf)
{
    size_t len = 0;
    Err e;
    if (proto_encode(m, buf, PROTO_MAX_MESSAGE, &len, &e)) {
        fprintf(stderr, "%s does not encode: %s\n", proto_type_name(m->type), e.msg);
        return 0;
    }
    return len;
}

static uint64_t fnv_bytes(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 0x100000001B3ull;
    return h;
}

/* One decode of bytes[0..len) from an exact-size heap copy; folds what it
 * says into *h and prints it to out when out is set. */
static void fold_decode(const uint8_t *bytes, size_t len, uint64_t *h, FILE *out)
{
    uint8_t *copy = malloc(len ? len : 1);
    if (!copy)
        abort();
    memcpy(copy, bytes, len);
    static ProtoMsg m;
    Err e;
    err_clear(&e);
    int rc = proto_decode(copy, len, &m, &e);
    free(copy);
    if (rc == 0)
        snprintf(e.msg, sizeof e.msg, "ok");
    int32_t rc32 = rc;
    *h = fnv_bytes(*h, &rc32, sizeof rc32);
    *h = fnv_bytes(*h, e.msg, strlen(e.msg) + 1);
    if (out)
        fprintf(out, "%zu %d %s\n", len, rc, e.msg);
}

/* The errors of one sample's encoding: every truncation (of a long message
 * its first 300 and last 100), one trailing byte, and at every byte of its
 * first 512 and its last 64 the values 0x00, 0x01, 0x7F, 0x80, 0xFF and the
 * byte with its low bit flipped. */
static uint64_t error_hash(const uint8_t *enc, size_t len, FILE *out)
{
    static uint8_t buf[PROTO_MAX_MESSAGE + 1];
    uint64_t h = 0xCBF29CE484222325ull;
    for (size_t cut = 0; cut < len; cut++)
        if (len <= 600 || cut < 300 || cut + 100 >= len)
            fold_decode(enc, cut, &h, out);
    memcpy(buf, enc, len);
    buf[len] = 0;
    fold_decode(buf, len + 1, &h, out);
    static const int values[] = {0x00, 0x01, 0x7F, 0x80, 0xFF, -1};
    for (size_t pos = 0; pos < len; pos++) {
        if (pos >= 512 && pos + 64 < len)
            continue;
        for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
            uint8_t v = values[k] < 0 ? (uint8_t)(enc[pos] ^ 1) : (uint8_t)values[k];
            if (v == enc[pos])
                continue;
            buf[pos] = v;
            if (out)
                fprintf(out, "[%zu]=%02x ", pos, v);
            fold_decode(buf, len, &h, out);
            buf[pos] = enc[pos];
        }
    }
    return h;
}

static int write_file(const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "cannot write %s\n", path);
        return 1;
    }
    fprintf(f,
            "# The wire's bytes: every sample message of tests/unit/proto_samples.c as\n"
            "# encoded (hex, %d bytes a line), and the hash of its decode errors.\n"
            "# Written by test_proto_bytes --write; checked by test_proto_bytes.\n",
            HEX_PER_LINE);
    static uint8_t buf[PROTO_MAX_MESSAGE];
    for (int i = 0; i < nsamples; i++) {
        size_t len = encode_sample(&samples[i], buf);
        if (!len) {
            fclose(f);
            return 1;
        }
        fprintf(f, "sample %d %s %zu errors %016" PRIx64 "\n", i, proto_type_name(samples[i].type),
                len, error_hash(buf, len, NULL));
        for (size_t j = 0; j < len; j++)
            fprintf(f, "%02x%s", buf[j], (j + 1) % HEX_PER_LINE == 0 || j + 1 == len ? "\n" : "");
    }
    return fclose(f) != 0;
}

typedef struct Recorded {
    char name[32];
    size_t len;
    uint64_t errors;
    uint8_t bytes[PROTO_MAX_MESSAGE];
} Recorded;

static Recorded recorded[PROTO_SAMPLES_MAX];
static int nrecorded;

static int hex_digit(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1;
}

/* Reads the file into recorded[]; fails the test naming the line that is wrong. */
static void read_file(void)
{
    FILE *f = fopen(BYTES_FILE, "r");
    if (!f)
        fail_msg("cannot read %s", BYTES_FILE);
    static char line[4 * PROTO_MAX_MESSAGE];
    int lineno = 0;
    Recorded *r = NULL;
    size_t have = 0;
    nrecorded = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == '#')
            continue;
        if (strncmp(line, "sample ", 7) == 0) {
            if (r && have != r->len)
                fail_msg("%s:%d: sample %s has %zu of its %zu bytes", BYTES_FILE, lineno, r->name,
                         have, r->len);
            if (nrecorded == PROTO_SAMPLES_MAX)
                fail_msg("%s:%d: more than %d samples", BYTES_FILE, lineno, PROTO_SAMPLES_MAX);
            r = &recorded[nrecorded];
            int idx;
            if (sscanf(line, "sample %d %31s %zu errors %" SCNx64, &idx, r->name, &r->len,
                       &r->errors) != 4 ||
                idx != nrecorded || r->len > PROTO_MAX_MESSAGE)
                fail_msg("%s:%d: not \"sample %d NAME LEN errors HASH\"", BYTES_FILE, lineno,
                         nrecorded);
            nrecorded++;
            have = 0;
            continue;
        }
        if (!r)
            fail_msg("%s:%d: bytes before the first sample line", BYTES_FILE, lineno);
        for (char *p = line; *p && *p != '\n'; p += 2) {
            int hi = hex_digit(p[0]), lo = hi < 0 ? -1 : hex_digit(p[1]);
            if (lo < 0 || have == r->len)
                fail_msg("%s:%d: not hex, or more bytes than %zu", BYTES_FILE, lineno, r->len);
            r->bytes[have++] = (uint8_t)(hi << 4 | lo);
        }
    }
    fclose(f);
    if (r && have != r->len)
        fail_msg("%s: the last sample has %zu of its %zu bytes", BYTES_FILE, have, r->len);
}

static void test_bytes_are_recorded(void **state)
{
    (void)state;
    read_file();
    assert_int_equal(nrecorded, nsamples);
    static uint8_t buf[PROTO_MAX_MESSAGE];
    for (int i = 0; i < nsamples; i++) {
        const Recorded *r = &recorded[i];
        assert_string_equal(r->name, proto_type_name(samples[i].type));
        size_t len = encode_sample(&samples[i], buf);
        if (len != r->len)
            fail_msg("sample %d (%s): %zu bytes, recorded %zu", i, r->name, len, r->len);
        for (size_t j = 0; j < len; j++)
            if (buf[j] != r->bytes[j])
                fail_msg("sample %d (%s): byte %zu is %02x, recorded %02x", i, r->name, j, buf[j],
                         r->bytes[j]);
    }
}

static void test_recorded_bytes_decode_to_samples(void **state)
{
    (void)state;
    read_file();
    assert_int_equal(nrecorded, nsamples);
    for (int i = 0; i < nsamples; i++) {
        const Recorded *r = &recorded[i];
        static ProtoMsg back;
        Err e;
        if (proto_decode(r->bytes, r->len, &back, &e))
            fail_msg("sample %d (%s) does not decode: %s", i, r->name, e.msg);
        /* Both sides start from zeroed memory (proto_samples and proto_decode
         * clear the whole message), so the whole value compares. */
        const uint8_t *a = (const uint8_t *)&samples[i], *b = (const uint8_t *)&back;
        for (size_t j = 0; j < sizeof back; j++)
            if (a[j] != b[j])
                fail_msg("sample %d (%s): decoded message differs at byte %zu of ProtoMsg", i,
                         r->name, j);
    }
}

static void test_decode_errors_are_recorded(void **state)
{
    (void)state;
    read_file();
    assert_int_equal(nrecorded, nsamples);
    for (int i = 0; i < nsamples; i++) {
        const Recorded *r = &recorded[i];
        uint64_t h = error_hash(r->bytes, r->len, NULL);
        if (h != r->errors)
            fail_msg("sample %d (%s): decode errors hash %016" PRIx64 ", recorded %016" PRIx64
                     " (see them with test_proto_bytes --errors %d)",
                     i, r->name, h, r->errors, i);
    }
}

int main(int argc, char **argv)
{
    nsamples = proto_samples(samples, PROTO_SAMPLES_MAX);
    if (argc == 3 && strcmp(argv[1], "--write") == 0)
        return write_file(argv[2]);
    if (argc == 3 && strcmp(argv[1], "--errors") == 0) {
        int i = atoi(argv[2]);
        static uint8_t buf[PROTO_MAX_MESSAGE];
        if (i < 0 || i >= nsamples)
            return 2;
        size_t len = encode_sample(&samples[i], buf);
        error_hash(buf, len, stdout);
        return 0;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bytes_are_recorded),
        cmocka_unit_test(test_recorded_bytes_decode_to_samples),
        cmocka_unit_test(test_decode_errors_are_recorded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
