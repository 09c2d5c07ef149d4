/* bench_codec: the wire codec on one core. One encode and one decode of the
 * messages that cost the most: a snapshot (fightd writes one per receiver a
 * tick), a full attack list page and a full match list page (the largest
 * replies with many fields; the codec tests' samples, tests/unit/proto_samples.c,
 * the attack list's three entries repeated over a page), each beside its peer: a bare copy of the
 * same bytes, the floor any codec of them pays. */
#include "bench.h"

#include "net/proto.h"
#include "proto_samples.h"

#include <stdio.h>
#include <string.h>

static ProtoMsg codec_samples[PROTO_SAMPLES_MAX], codec_msg, codec_back;
static uint8_t codec_buf[PROTO_MAX_MESSAGE], codec_copy[PROTO_MAX_MESSAGE];

/* The codec tests' sample of type into m (proto_samples.c): 0, or -1 if none. */
static int codec_sample(int type, ProtoMsg *m)
{
    int n = proto_samples(codec_samples, PROTO_SAMPLES_MAX);
    for (int i = 0; i < n; i++)
        if (codec_samples[i].type == type) {
            *m = codec_samples[i];
            return 0;
        }
    return -1;
}

/* The attack list sample's entries over a whole page. */
static int codec_attack_page(ProtoMsg *m)
{
    if (codec_sample(PROTO_ATTACK_LIST_OK, m))
        return -1;
    int have = m->u.list_ok.count;
    for (int i = have; i < PROTO_LIST_MAX; i++) {
        m->u.list_ok.entry[i] = m->u.list_ok.entry[i % have];
        m->u.list_ok.entry[i].attack_id = (uint64_t)i + 1;
    }
    m->u.list_ok.count = PROTO_LIST_MAX;
    return 0;
}

/* ns for one encode and one decode of m, median of b->runs; the bytes'
 * length in *len. -1 if it does not round-trip. */
static double codec_time(Bench *b, const ProtoMsg *m, int n, size_t *len)
{
    double per[64];
    int runs = b->runs < 64 ? b->runs : 64;
    Err e;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < n; i++) {
            if (proto_encode(m, codec_buf, sizeof codec_buf, len, &e) ||
                proto_decode(codec_buf, *len, &codec_back, &e))
                return -1.0;
            bench_consume(&codec_back, 1);
        }
        per[r] = (bench_now_ns() - t0) / n;
    }
    return bench_median(per, runs);
}

static double codec_copy_time(Bench *b, size_t len, int n)
{
    double per[64];
    int runs = b->runs < 64 ? b->runs : 64;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < n; i++) {
            codec_buf[i % 64] = (uint8_t)i;
            memcpy(codec_copy, codec_buf, len); /* out and back: the codec's two passes */
            memcpy(codec_buf, codec_copy, len);
            bench_consume(codec_buf, 1);
        }
        per[r] = (bench_now_ns() - t0) / n;
    }
    return bench_median(per, runs);
}

static void bench_codec(Bench *b)
{
    static const struct {
        int type;
        const char *key, *copy_key, *what;
    } row[] = {
        {PROTO_SNAPSHOT, "codec_snapshot_ns", "codec_snapshot_copy_ns", "a snapshot"},
        {PROTO_ATTACK_LIST_OK, "codec_attack_page_ns", "codec_attack_page_copy_ns",
         "a full attack list page"},
        {PROTO_MATCH_LIST_OK, "codec_match_page_ns", "codec_match_page_copy_ns",
         "a full match list page"},
    };
    int n = b->quick ? 50 : 2000;
    for (size_t k = 0; k < sizeof row / sizeof row[0]; k++) {
        if (row[k].type == PROTO_ATTACK_LIST_OK ? codec_attack_page(&codec_msg)
                                                : codec_sample(row[k].type, &codec_msg))
            continue;
        size_t len = 0;
        double t = codec_time(b, &codec_msg, n, &len);
        if (t < 0.0) {
            bench_note(b, "%s does not round-trip", row[k].what);
            continue;
        }
        char label[BENCH_LABEL_MAX];
        snprintf(label, sizeof label, "proto_encode + proto_decode of %s (%zu bytes)", row[k].what,
                 len);
        bench_add(b, row[k].key, t, "ns", label);
        snprintf(label, sizeof label, "peer: memcpy of its %zu bytes there and back", len);
        bench_add(b, row[k].copy_key, codec_copy_time(b, len, n), "ns", label);
    }
}

const BenchGroup bench_group_codec = {
    "codec", "the wire codec: a snapshot and list pages encoded and decoded", bench_codec};
