/* bench: results, timing and helpers for fight-bench (see bench.h). */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void bench_copy_text(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

void bench_add(Bench *b, const char *key, double value, const char *unit, const char *label)
{
    if (b->count >= BENCH_MAX_RESULTS)
        return;
    BenchResult *r = &b->result[b->count++];
    bench_copy_text(r->group, sizeof r->group, b->group ? b->group : "");
    bench_copy_text(r->key, sizeof r->key, key);
    r->value = value;
    bench_copy_text(r->unit, sizeof r->unit, unit);
    bench_copy_text(r->label, sizeof r->label, label);
}

void bench_note(Bench *b, const char *fmt, ...)
{
    char text[BENCH_LABEL_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    bench_add(b, "", 0.0, "", text);
}

double bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *v, int n)
{
    if (n <= 0)
        return 0.0;
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void *bench_alloc(size_t bytes)
{
    void *p = NULL;
    size_t rounded = (bytes + 63) & ~(size_t)63;
    if (posix_memalign(&p, 64, rounded ? rounded : 64) != 0) {
        fprintf(stderr, "fight-bench: cannot allocate %zu bytes\n", bytes);
        exit(1);
    }
    memset(p, 0, rounded);
    return p;
}

void bench_free(void *p)
{
    free(p);
}

void bench_consume(const void *p, size_t bytes)
{
    static volatile unsigned char sink;
    const unsigned char *c = p;
    unsigned char x = 0;
    for (size_t i = 0; i < bytes; i += 64)
        x ^= c[i];
    sink ^= x;
}

double bench_uniform(uint64_t *state)
{
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return (double)((x * 0x2545F4914F6CDD1Dull) >> 11) * (1.0 / 9007199254740992.0);
}

double bench_copy_bandwidth_gbps(Bench *b, size_t bytes)
{
    unsigned char *src = bench_alloc(bytes), *dst = bench_alloc(bytes);
    memset(src, 1, bytes);
    int runs = b->runs < 3 ? 3 : b->runs;
    double *t = calloc((size_t)runs, sizeof *t);
    memcpy(dst, src, bytes); /* fault the pages in */
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        memcpy(dst, src, bytes);
        t[r] = bench_now_ns() - t0;
        bench_consume(dst, bytes);
    }
    double ns = bench_median(t, runs);
    free(t);
    bench_free(src);
    bench_free(dst);
    /* A copy reads and writes every byte. */
    return 2.0 * (double)bytes / ns;
}
