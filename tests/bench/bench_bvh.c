/* bench_bvh: BVH parse speed on the largest CMU take (01_03.bvh, 3.4 MB),
 * parsed from memory, beside assimp's importer on the same bytes, and two
 * limits measured in the same run: a plain strtod loop over the same numbers
 * (what a reader built on the C library could at best do) and one pass that
 * only reads the bytes (what no reader can beat). */
#include "bench.h"

#include "mocap/bvh.h"
#include "base/mem.h"

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/scene.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BVH_BENCH_FILE FIGHT_CMU_BVH_DIR "/01_03.bvh"
#define BVH_BENCH_MAX_RUNS 64
/* Passes of the byte-reading loop per timing: one pass is too short to time. */
#define BVH_BENCH_READ_PASSES 20

static char *bvh_bench_read(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = n > 0 ? mem_alloc((size_t)n + 1) : NULL;
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        mem_free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf)
        buf[n] = '\0'; /* for strtod; the parsers get the length */
    *len = (size_t)n;
    return buf;
}

typedef enum BvhKernel { K_OURS, K_ASSIMP, K_STRTOD, K_READ } BvhKernel;

typedef struct BvhBench {
    const char *text;
    size_t len;
    const char *motion; /* the first frame line, where strtod starts */
    struct aiPropertyStore *props;
    double checksum; /* keeps every kernel's work observable */
} BvhBench;

/* One run of a kernel; returns the bytes it went through. */
static size_t bvh_kernel(BvhBench *d, BvhKernel k)
{
    switch (k) {
    case K_OURS: {
        static Bvh bvh;
        Err e;
        if (bvh_parse(&bvh, d->text, d->len, "01_03.bvh", NULL, &e)) {
            fprintf(stderr, "fight-bench: %s\n", e.msg);
            exit(1);
        }
        d->checksum += bvh.motion[bvh.frame_count * bvh.channel_count - 1];
        bvh_free(&bvh);
        return d->len;
    }
    case K_ASSIMP: {
        const struct aiScene *s =
            aiImportFileFromMemoryWithProperties(d->text, (unsigned)d->len, 0, "bvh", d->props);
        if (!s || s->mNumAnimations != 1) {
            fprintf(stderr, "fight-bench: assimp: %s\n", aiGetErrorString());
            exit(1);
        }
        d->checksum += (double)s->mAnimations[0]->mChannels[0]->mRotationKeys[0].mValue.w;
        aiReleaseImport(s);
        return d->len;
    }
    case K_STRTOD: {
        const char *p = d->motion;
        char *end;
        double sum = 0.0;
        for (;;) {
            double v = strtod(p, &end);
            if (end == p)
                break;
            sum += v;
            p = end;
        }
        d->checksum += sum;
        return (size_t)(p - d->motion);
    }
    case K_READ: {
        uint64_t sum = 0;
        size_t words = d->len / 8;
        for (int pass = 0; pass < BVH_BENCH_READ_PASSES; pass++)
            for (size_t i = 0; i < words; i++) {
                uint64_t w;
                memcpy(&w, d->text + i * 8, 8);
                sum += w;
            }
        d->checksum += (double)sum;
        return words * 8 * BVH_BENCH_READ_PASSES;
    }
    }
    return 0;
}

/* Median MB/s (10^6 bytes per second) over the runs. */
static double bvh_mbps(Bench *b, BvhBench *d, BvhKernel k)
{
    double mbps[BVH_BENCH_MAX_RUNS];
    int runs = b->runs < BVH_BENCH_MAX_RUNS ? b->runs : BVH_BENCH_MAX_RUNS;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        size_t bytes = bvh_kernel(d, k);
        double ns = bench_now_ns() - t0;
        mbps[r] = (double)bytes / ns * 1e3;
    }
    return bench_median(mbps, runs);
}

static void bvh_run(Bench *b)
{
    BvhBench d;
    memset(&d, 0, sizeof d);
    char *text = bvh_bench_read(BVH_BENCH_FILE, &d.len);
    if (!text) {
        bench_note(b, "%s cannot be read (install assimp-testmodels): skipped", BVH_BENCH_FILE);
        return;
    }
    d.text = text;
    const char *m = strstr(text, "Frame Time:");
    d.motion = m ? strchr(m, '\n') : text;
    d.props = aiCreatePropertyStore();
    /* assimp would also build a mesh to show the skeleton; ours builds none. */
    aiSetImportPropertyInteger(d.props, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
    bench_note(b, "%s, %.2f MB, parsed from memory, one thread, median of %d runs", BVH_BENCH_FILE,
               (double)d.len / 1e6, b->runs);
    bvh_kernel(&d, K_OURS); /* warm the caches and the allocator */
    double ours = bvh_mbps(b, &d, K_OURS);
    double assimp = bvh_mbps(b, &d, K_ASSIMP);
    double by_strtod = bvh_mbps(b, &d, K_STRTOD);
    double read = bvh_mbps(b, &d, K_READ);
    bench_add(b, "bvh_parse_mbps", ours, "MB/s", "bvh_parse: the whole file, every frame checked");
    bench_add(b, "assimp_bvh_parse_mbps", assimp, "MB/s",
              "assimp 5.2 aiImportFileFromMemory, same bytes, no skeleton mesh");
    bench_add(b, "bvh_speedup_vs_assimp", ours / assimp, "x", "assimp time / our time");
    bench_add(b, "bvh_strtod_mbps", by_strtod, "MB/s",
              "limit: a bare strtod loop over the frame numbers, no checks");
    bench_add(b, "bvh_read_mbps", read, "MB/s", "limit: reading the same bytes once (8-byte sums)");
    bench_consume(&d.checksum, sizeof d.checksum);
    aiReleasePropertyStore(d.props);
    mem_free(text);
}

const BenchGroup bench_group_bvh = {"bvh", "BVH parse speed, ours beside assimp's", bvh_run};
