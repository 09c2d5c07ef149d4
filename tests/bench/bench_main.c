/* fight-bench: runs the benchmark groups and prints a table or one JSON object.
 *   fight-bench [--json] [--quick] [--runs N] [GROUP...] */
#include "bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern const BenchGroup bench_group_slerp, bench_group_skin, bench_group_bvh, bench_group_server,
    bench_group_render, bench_group_combat, bench_group_flood, bench_group_codec;

static const BenchGroup *const bench_groups[] = {
    &bench_group_slerp,  &bench_group_skin,   &bench_group_bvh,   &bench_group_server,
    &bench_group_render, &bench_group_combat, &bench_group_flood,  &bench_group_codec,
};
#define BENCH_GROUP_COUNT (sizeof bench_groups / sizeof bench_groups[0])

static Bench bench_state;

static void bench_usage(FILE *out)
{
    fprintf(out, "usage: fight-bench [--json] [--quick] [--runs N] [GROUP...]\n\n"
                 "Runs every benchmark group, or only the named ones, one thread each.\n"
                 "Each figure is a median over N runs (default 7) and is printed beside\n"
                 "its peer measured in the same run.\n\n"
                 "  --json     print one JSON object of key: value instead of the table\n"
                 "  --quick    small problem sizes, 1 run (a smoke test, not a measurement)\n"
                 "  --runs N   runs per figure\n\ngroups:\n");
    for (size_t i = 0; i < BENCH_GROUP_COUNT; i++)
        fprintf(out, "  %-8s %s\n", bench_groups[i]->name, bench_groups[i]->summary);
}

static void bench_print_table(const Bench *b)
{
    const char *group = "";
    for (int i = 0; i < b->count; i++) {
        const BenchResult *r = &b->result[i];
        if (strcmp(r->group, group) != 0) {
            group = r->group;
            printf("%s[%s]\n", i ? "\n" : "", group);
        }
        if (!r->key[0])
            printf("  # %s\n", r->label);
        else
            printf("  %-34s %12.4g %-6s %s\n", r->key, r->value, r->unit, r->label);
    }
}

static void bench_print_json(const Bench *b)
{
    printf("{");
    int first = 1;
    for (int i = 0; i < b->count; i++) {
        const BenchResult *r = &b->result[i];
        if (!r->key[0])
            continue;
        printf("%s\"%s\": %.9g", first ? "" : ", ", r->key, r->value);
        first = 0;
    }
    printf("}\n");
}

int main(int argc, char **argv)
{
    Bench *b = &bench_state;
    int json = 0;
    const char *wanted[BENCH_GROUP_COUNT + 8];
    int n_wanted = 0;
    b->runs = 7;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--quick") == 0) {
            b->quick = 1;
        } else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (*end || n < 1 || n > 1000) {
                fprintf(stderr, "fight-bench: --runs takes 1 to 1000, not \"%s\"\n", argv[i]);
                return 2;
            }
            b->runs = (int)n;
        } else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            bench_usage(stdout);
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "fight-bench: unknown option \"%s\"\n", argv[i]);
            bench_usage(stderr);
            return 2;
        } else {
            size_t g = 0;
            while (g < BENCH_GROUP_COUNT && strcmp(bench_groups[g]->name, argv[i]) != 0)
                g++;
            if (g == BENCH_GROUP_COUNT) {
                fprintf(stderr, "fight-bench: unknown group \"%s\"\n", argv[i]);
                bench_usage(stderr);
                return 2;
            }
            if (n_wanted < (int)(sizeof wanted / sizeof wanted[0]))
                wanted[n_wanted++] = argv[i];
        }
    }
    if (b->quick)
        b->runs = 1;
    for (size_t g = 0; g < BENCH_GROUP_COUNT; g++) {
        int run = n_wanted == 0;
        for (int k = 0; k < n_wanted; k++)
            run |= strcmp(wanted[k], bench_groups[g]->name) == 0;
        if (!run)
            continue;
        b->group = bench_groups[g]->name;
        if (!json)
            fprintf(stderr, "fight-bench: running %s...\n", b->group);
        bench_groups[g]->run(b);
    }
    if (json)
        bench_print_json(b);
    else
        bench_print_table(b);
    return 0;
}
