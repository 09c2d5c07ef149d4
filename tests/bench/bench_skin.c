/* bench_skin: CPU skinning throughput, one thread: rigid, linear blend and
 * dual quaternion, positions only and positions + normals, the best path (the
 * headline) beside every other path this CPU runs (AVX-512, AVX2, the
 * portable baseline) and the plain reference, and each figure also as bytes
 * moved against the machine's streaming-copy bandwidth measured in the same
 * run. */
#include "bench.h"

#include "base/err.h"
#include "sim/mat4.h"
#include "skin/skin.h"
#include "sim/vec3.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SKIN_BENCH_JOINTS 64

typedef enum SkinBenchMode { SB_RIGID, SB_LBS, SB_DQS, SB_MODES } SkinBenchMode;

typedef struct SkinBench {
    Skin skin;
    /* 64-byte aligned, as skin.h advises (no palette load straddles lines). */
    _Alignas(64) Mat4 palette[SKIN_BENCH_JOINTS];
    _Alignas(64) DQuat palette_dq[SKIN_BENCH_JOINTS];
    Vec3 *out_position, *out_normal;
    int reps; /* kernel calls per timed run */
} SkinBench;

static uint64_t skin_bench_rng = 0x9E3779B97F4A7C15ull;

static float skin_bench_float(float lo, float hi)
{
    return lo + (hi - lo) * (float)bench_uniform(&skin_bench_rng);
}

static Vec3 skin_bench_unit(void)
{
    for (;;) {
        Vec3 v =
            vec3_make(skin_bench_float(-1, 1), skin_bench_float(-1, 1), skin_bench_float(-1, 1));
        float len = vec3_length(v);
        if (len > 0.1f && len <= 1.0f)
            return vec3_scale(v, 1.0f / len);
    }
}

/* n vertices in a 2 m box, unit normals, four distinct random joints each with
 * random weights; a random rigid palette. */
static int skin_bench_setup(SkinBench *sb, int n)
{
    Err e;
    if (skin_init(&sb->skin, n, 0, SKIN_BENCH_JOINTS, &e)) {
        fprintf(stderr, "fight-bench: %s\n", e.msg);
        return -1;
    }
    for (int v = 0; v < n; v++) {
        sb->skin.position[v] =
            vec3_make(skin_bench_float(-1, 1), skin_bench_float(0, 2), skin_bench_float(-1, 1));
        sb->skin.normal[v] = skin_bench_unit();
        int j[SKIN_MAX_INFLUENCES];
        float w[SKIN_MAX_INFLUENCES];
        for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
            int again;
            do {
                j[k] = (int)skin_bench_float(0, SKIN_BENCH_JOINTS) % SKIN_BENCH_JOINTS;
                again = 0;
                for (int m = 0; m < k; m++)
                    again |= j[m] == j[k];
            } while (again);
            w[k] = skin_bench_float(0.05f, 1.0f);
        }
        if (skin_set_influences(&sb->skin, v, j, w, SKIN_MAX_INFLUENCES, &e)) {
            fprintf(stderr, "fight-bench: %s\n", e.msg);
            return -1;
        }
    }
    for (int j = 0; j < SKIN_BENCH_JOINTS; j++) {
        Quat r = quat_from_axis_angle(skin_bench_unit(), skin_bench_float(-3.1f, 3.1f));
        Vec3 t =
            vec3_make(skin_bench_float(-1, 1), skin_bench_float(-1, 1), skin_bench_float(-1, 1));
        sb->palette[j] = mat4_from_rt(r, t);
    }
    skin_palette_dq(sb->palette, SKIN_BENCH_JOINTS, sb->palette_dq);
    sb->out_position = bench_alloc((size_t)n * sizeof(Vec3));
    sb->out_normal = bench_alloc((size_t)n * sizeof(Vec3));
    return 0;
}

static void skin_bench_call(SkinBench *sb, const SkinKernels *k, SkinBenchMode mode, int normals)
{
    Vec3 *on = normals ? sb->out_normal : NULL;
    switch (mode) {
    case SB_RIGID: k->rigid(&sb->skin, sb->palette, sb->out_position, on); break;
    case SB_LBS: k->lbs(&sb->skin, sb->palette, sb->out_position, on); break;
    default: k->dqs(&sb->skin, sb->palette_dq, sb->out_position, on); break;
    }
}

/* Million vertices per second, median over b->runs runs of sb->reps calls. */
static double skin_bench_mvps(Bench *b, SkinBench *sb, const SkinKernels *k, SkinBenchMode mode,
                              int normals, int reps)
{
    double t[64];
    int runs = b->runs > 64 ? 64 : b->runs;
    skin_bench_call(sb, k, mode, normals); /* warm the caches */
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < reps; i++)
            skin_bench_call(sb, k, mode, normals);
        t[r] = (bench_now_ns() - t0) / reps;
        bench_consume(sb->out_position, (size_t)sb->skin.vertex_count * sizeof(Vec3));
    }
    return (double)sb->skin.vertex_count / bench_median(t, runs) * 1e3;
}

/* Bytes a vertex reads and writes: position (and normal) in and out, the joint
 * bytes, and for the blends the unorm16 weights. */
static int skin_bench_bytes(SkinBenchMode mode, int normals)
{
    int influences = SKIN_MAX_INFLUENCES * (int)sizeof(uint8_t) +
                     (mode == SB_RIGID ? 0 : SKIN_MAX_INFLUENCES * (int)sizeof(uint16_t));
    return (normals ? 4 : 2) * (int)sizeof(Vec3) + influences;
}

/* The fast paths in the order the table lists them, widest first, with
 * their --json key part. */
static const struct {
    SkinPath path;
    const char *key, *label;
} skin_bench_paths[] = {
    {SKIN_PATH_AVX512, "avx512", "AVX-512 path"},
    {SKIN_PATH_AVX2, "avx2", "AVX2 path"},
    {SKIN_PATH_BASELINE, "base", "portable baseline path"},
};
#define SKIN_BENCH_PATHS (int)(sizeof skin_bench_paths / sizeof skin_bench_paths[0])

static void skin_run(Bench *b)
{
    static const char *const mode_key[SB_MODES] = {"rigid", "lbs", "dqs"};
    static const char *const mode_name[SB_MODES] = {"rigid", "linear blend", "dual quaternion"};
    SkinBench sb;
    memset(&sb, 0, sizeof sb);
    int n = b->quick ? 10000 : 100000;
    if (skin_bench_setup(&sb, n))
        return;
    int reps = b->quick ? 1 : 20;
    SkinPath best_path = skin_best_path();
    const SkinKernels *best = skin_kernels(SKIN_PATH_AUTO);
    const SkinKernels *ref = skin_kernels(SKIN_PATH_REF);
    double bw = bench_copy_bandwidth_gbps(b, b->quick ? (8u << 20) : (256u << 20));
    size_t working_set = (size_t)n * (size_t)skin_bench_bytes(SB_LBS, 1);
    double bw_ws = bench_copy_bandwidth_gbps(b, working_set);
    bench_note(b,
               "%d vertices, %d influences each (random weights), %d-joint palette, one thread, "
               "median of %d runs of %d calls",
               n, SKIN_MAX_INFLUENCES, SKIN_BENCH_JOINTS, b->runs, reps);
    bench_note(b, "best path here: %s; Mvps = million vertices per second", best->name);
    for (int p = 0; p < SKIN_BENCH_PATHS; p++)
        if (!skin_kernels(skin_bench_paths[p].path))
            bench_note(b, "no %s figures: this CPU (or OS) lacks it", skin_bench_paths[p].label);
    bench_add(b, "mem_bw_gbps", bw, "GB/s", "streaming copy of 256 MB (read + write), DRAM");
    bench_add(b, "skin_ws_copy_gbps", bw_ws, "GB/s",
              "streaming copy of the LBS p+n working set (it fits in L3)");

    char key[BENCH_KEY_MAX], label[BENCH_LABEL_MAX];
    double lbs_pn = 0.0, dqs_pn = 0.0;
    for (int mode = 0; mode < SB_MODES; mode++) {
        for (int normals = 0; normals <= 1; normals++) {
            const char *what = normals ? "pn" : "p";
            const char *with = normals ? "positions + normals" : "positions";
            int bytes = skin_bench_bytes((SkinBenchMode)mode, normals);
            double mv_path[SKIN_BENCH_PATHS], mv = 0.0;
            for (int p = 0; p < SKIN_BENCH_PATHS; p++) {
                const SkinKernels *k = skin_kernels(skin_bench_paths[p].path);
                mv_path[p] =
                    k ? skin_bench_mvps(b, &sb, k, (SkinBenchMode)mode, normals, reps) : 0.0;
                if (skin_bench_paths[p].path == best_path)
                    mv = mv_path[p];
            }
            double mv_ref =
                skin_bench_mvps(b, &sb, ref, (SkinBenchMode)mode, normals, reps > 4 ? reps / 4 : 1);
            double gbps = mv * bytes * 1e-3;
            snprintf(key, sizeof key, "skin_%s_%s_mvps", mode_key[mode], what);
            snprintf(label, sizeof label, "%s, %s, best path (%s)", mode_name[mode], with,
                     best->name);
            bench_add(b, key, mv, "Mvps", label);
            for (int p = 0; p < SKIN_BENCH_PATHS; p++) {
                if (!skin_kernels(skin_bench_paths[p].path))
                    continue;
                snprintf(key, sizeof key, "skin_%s_%s_%s_mvps", skin_bench_paths[p].key,
                         mode_key[mode], what);
                snprintf(label, sizeof label, "  the same, %s%s", skin_bench_paths[p].label,
                         skin_bench_paths[p].path == best_path ? " (the best, as above)" : "");
                bench_add(b, key, mv_path[p], "Mvps", label);
            }
            snprintf(key, sizeof key, "skin_ref_%s_%s_mvps", mode_key[mode], what);
            bench_add(b, key, mv_ref, "Mvps", "  the same, plain reference");
            snprintf(key, sizeof key, "skin_%s_%s_gbps", mode_key[mode], what);
            snprintf(label, sizeof label, "  %d bytes a vertex read + written at the best rate",
                     bytes);
            bench_add(b, key, gbps, "GB/s", label);
            snprintf(key, sizeof key, "skin_%s_%s_bw_pct", mode_key[mode], what);
            bench_add(b, key, 100.0 * gbps / bw, "%", "  of mem_bw_gbps");
            if (mode == SB_LBS && normals)
                lbs_pn = mv;
            if (mode == SB_DQS && normals)
                dqs_pn = mv;
        }
    }
    bench_add(b, "skin_dqs_over_lbs_time", lbs_pn / dqs_pn, "x",
              "DQS p+n time / LBS p+n time, best path (target <= 1.5)");
    skin_free(&sb.skin);
    bench_free(sb.out_position);
    bench_free(sb.out_normal);
}

const BenchGroup bench_group_skin = {
    "skin", "CPU skinning: rigid, LBS, DQS vs reference and bandwidth", skin_run};
