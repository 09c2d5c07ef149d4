/* fight-bench: runs the benchmark groups and prints a table or one JSON object.
 *   fight-bench [--json] [--quick] [--runs N] [GROUP...] */
#include "bench.h"

#include "base/cli.h"

#include <stdio.h>
#include <string.h>

extern const BenchGroup bench_group_slerp, bench_group_skin, bench_group_bvh, bench_group_server,
    bench_group_render, bench_group_combat, bench_group_flood, bench_group_codec;

static const BenchGroup *const bench_groups[] = {
    &bench_group_slerp,  &bench_group_skin,   &bench_group_bvh,   &bench_group_server,
    &bench_group_render, &bench_group_combat, &bench_group_flood,  &bench_group_codec,
};
#define BENCH_GROUP_COUNT (sizeof bench_groups / sizeof bench_groups[0])

static Bench bench_state;

static const CliOption bench_options[] = {
    {"--json", CLI_FLAG, NULL, "print one JSON object of key: value instead of the table", NULL, 0,
     0, NULL, 0, 0, NULL},
    {"--quick", CLI_FLAG, NULL, "small problem sizes, 1 run (a smoke test, not a measurement)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--runs", CLI_INT, "N", "runs per figure", "7", 1, 1000, NULL, 0, 0, NULL},
    CLI_END,
};

static const CliCommand bench_program = {
    NULL, "benchmarks", "[--json] [--quick] [--runs N] [GROUP...]",
    "Runs every benchmark group, or only the named ones, one thread each.\n"
    "Each figure is a median over N runs and is printed beside its peer\n"
    "measured in the same run.\n",
    bench_options, NULL, NULL};

static void bench_usage(FILE *out)
{
    cli_print_help(out, "fight-bench", &bench_program);
    fprintf(out, "\ngroups:\n");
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
    Cli cli;
    Err e;
    if (cli_parse(&cli, "fight-bench", bench_options, argc - 1, argv + 1, 0, NULL, &e))
        return cli_usage_error(&cli, &e);
    if (cli.help) {
        bench_usage(stdout);
        return 0;
    }
    int json = cli_flag(&cli, "--json");
    b->quick = cli_flag(&cli, "--quick");
    b->runs = (int)cli_int(&cli, "--runs");
    char **wanted = cli.pos;
    int n_wanted = cli.npos;
    for (int k = 0; k < n_wanted; k++) {
        size_t g = 0;
        while (g < BENCH_GROUP_COUNT && strcmp(bench_groups[g]->name, wanted[k]) != 0)
            g++;
        if (g == BENCH_GROUP_COUNT)
            return cli_fail(&cli, "unknown group \"%s\"", wanted[k]);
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
