/* bench: the fight-bench framework.
 *
 * A group is a function that measures one area and records results with
 * bench_add. Each result has a stable key (the --json name), a value, a unit and
 * a label saying what was measured and against what; a group records its figure
 * and its peer's (cglm, a plain reference, the machine's limit) one after the
 * other so the table shows them side by side. Timings are medians over
 * b->runs runs (bench_median); --quick shrinks the work for smoke tests.
 */
#ifndef FIGHT_BENCH_H
#define FIGHT_BENCH_H

#include <stddef.h>
#include <stdint.h>

#define BENCH_MAX_RESULTS 256
#define BENCH_KEY_MAX 48
#define BENCH_LABEL_MAX 128

typedef struct BenchResult {
    char group[BENCH_KEY_MAX];
    char key[BENCH_KEY_MAX];
    double value;
    char unit[16];
    char label[BENCH_LABEL_MAX];
} BenchResult;

typedef struct Bench {
    int quick;         /* smaller problem sizes and fewer runs (smoke test) */
    int runs;          /* runs per timing; the median is reported */
    const char *group; /* the group now running */
    int count;
    BenchResult result[BENCH_MAX_RESULTS];
} Bench;

typedef struct BenchGroup {
    const char *name;
    const char *summary;
    void (*run)(Bench *b);
} BenchGroup;

/* Records a result for the current group. */
void bench_add(Bench *b, const char *key, double value, const char *unit, const char *label);
/* A note line in the table (problem size, caveats); not in --json. */
void bench_note(Bench *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Monotonic clock in nanoseconds. */
double bench_now_ns(void);
/* Median of v[0..n) (sorts v). */
double bench_median(double *v, int n);

/* Large aligned buffers for the benchmarks (64-byte aligned; bench_free). */
void *bench_alloc(size_t bytes);
void bench_free(void *p);

/* Keeps a value alive so the compiler cannot drop the work that made it. */
void bench_consume(const void *p, size_t bytes);

/* xorshift64* uniform in [0, 1) from *state (seed it non-zero): the same
 * numbers on every machine, so every run measures the same data. */
double bench_uniform(uint64_t *state);

/* Memory bandwidth of a streaming copy of bytes bytes (GB/s, median of runs). */
double bench_copy_bandwidth_gbps(Bench *b, size_t bytes);

#endif
