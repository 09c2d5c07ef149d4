/* test_sv_log: fightd's log lines: metering (per address and global buckets,
 * notices never suppressed, a rate of 0 unmetered), written to a real file and read back, escaped
 * (text_escape, tested in test_text). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "server/sv_log.h"

#include <stdio.h>
#include <string.h>

/* A fresh log file under the tests' scratch folder, its path in path. */
static FILE *open_log(char path[512], const char *name)
{
    test_tmp_path(path, 512, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    return f;
}

static void test_metering(void **state)
{
    (void)state;
    char path[512];
    FILE *f = open_log(path, "svlog.log");
    static SvLog log;
    sv_log_init(&log, f, 2, 5); /* 2 lines/s per address (burst 20), 5/s in all (burst 25) */
    SvAddr a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    double t = 100.0;
    int wrote_a = 0, wrote_b = 0;
    for (int i = 0; i < 100; i++)
        wrote_a += sv_log_line(&log, &a, "10.0.0.1:1", "from a", t);
    assert_int_equal(wrote_a, 2 * SV_LOG_ADDR_BURST_S);
    assert_int_equal(a.log_lost, 100 - wrote_a);
    /* b has its own budget, but the global one runs out first. */
    for (int i = 0; i < 100; i++)
        wrote_b += sv_log_line(&log, &b, "10.0.0.2:1", "from b", t);
    assert_int_equal(wrote_b, 5 * SV_LOG_GLOBAL_BURST_S - wrote_a);
    assert_int_equal(log.lost, 200 - wrote_a - wrote_b);
    assert_int_equal(sv_log_line(&log, NULL, NULL, "global", t), 0);
    sv_log_notice(&log, NULL, "a notice always gets through");
    /* A second later each bucket has refilled by its rate. */
    t += 1.0;
    wrote_a = 0;
    for (int i = 0; i < 10; i++)
        wrote_a += sv_log_line(&log, &a, "10.0.0.1:1", "from a", t);
    assert_int_equal(wrote_a, 2);
    /* What a line quotes cannot make a line of its own. */
    sv_log_notice(&log, NULL, "forged\nline \x1b[2J");
    fclose(f);
    assert_int_equal(test_count_lines(path, NULL), log.written);
    assert_int_equal(test_count_lines(path, "from a"), 2 * SV_LOG_ADDR_BURST_S + 2);
    assert_int_equal(test_count_lines(path, "a notice"), 1);
    assert_int_equal(test_count_lines(path, "Z 10.0.0.2:1 from b"), wrote_b);
    assert_int_equal(test_count_lines(path, "forged\\x0Aline \\x1B[2J"), 1);
}

/* A rate of 0 meters nothing: per address, in all, or both. */
static void test_unmetered(void **state)
{
    (void)state;
    char path[512];
    FILE *f = open_log(path, "svlog-unmetered.log");
    static SvLog log;
    SvAddr a;
    memset(&a, 0, sizeof a);
    sv_log_init(&log, f, 0, 0);
    int wrote = 0;
    for (int i = 0; i < 1000; i++)
        wrote += sv_log_line(&log, &a, "10.0.0.1:1", "from a", 100.0);
    assert_int_equal(wrote, 1000);
    assert_int_equal(a.log_lost, 0);
    assert_int_equal(log.lost, 0);
    /* The address unmetered, the global meter on: its losses are still the address's. */
    sv_log_init(&log, f, 0, 5);
    wrote = 0;
    for (int i = 0; i < 100; i++)
        wrote += sv_log_line(&log, &a, "10.0.0.1:1", "from a", 100.0);
    assert_int_equal(wrote, 5 * SV_LOG_GLOBAL_BURST_S);
    assert_int_equal(a.log_lost, 100 - wrote);
    /* The other way round. */
    memset(&a, 0, sizeof a);
    sv_log_init(&log, f, 2, 0);
    wrote = 0;
    for (int i = 0; i < 100; i++)
        wrote += sv_log_line(&log, &a, "10.0.0.1:1", "from a", 100.0);
    assert_int_equal(wrote, 2 * SV_LOG_ADDR_BURST_S);
    for (int i = 0; i < 100; i++)
        assert_int_equal(sv_log_line(&log, NULL, NULL, "global", 100.0), 1);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_metering),
        cmocka_unit_test(test_unmetered),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
