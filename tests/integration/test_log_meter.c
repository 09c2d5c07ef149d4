/* test_log_meter: the harness sees every line of fightd's log, and fightd
 * still meters its log when a test asks it to.
 *
 * fightd meters its log per address (20 lines a second from 127.0.0.1 by
 * default, bursts of 10 s) and in all; a line over the meter is only counted.
 * The harness starts this tree's fightd with --limit log_per_s=0 and
 * log_global_per_s=0 (unmetered), so a test's harness_log_has sees every event
 * however many came before it: 1000 requests from one address, 1000 lines.
 * A test that passes its own --limit log_per_s=N gets the meter back: the
 * same requests then leave most of their lines out, and the summary says how
 * many and from where. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"

#include <poll.h>
#include <stdio.h>
#include <string.h>

static ClNet net; /* large: off the stack */

enum { FIRST_ID = 1000000 }; /* seven digits each: no id's line is a prefix of another's */

/* n attack_gets of ids no attack has, one line each in the log
 * ("attack_get #R: not_found: there is no attack ID"). */
static void ask_for_missing(Harness *h, const char *name, int n)
{
    Err e;
    int registered = 0;
    if (cl_connect(&net, h->server, "test_log_meter", 0, &e) ||
        cl_account(&net, name, &registered, &e))
        fail_msg("%s: %s", name, e.msg);
    for (int i = 0; i < n; i++) {
        ProtoAttackInfo info;
        int rc = cl_attack_get(&net, FIRST_ID + i, &info, &e);
        if (rc != ERR_NOTFOUND)
            fail_msg("attack %d: %d (%s), not \"not found\"", FIRST_ID + i, rc, e.msg);
    }
    cl_close(&net);
}

static void test_the_harness_sees_every_line(void **state)
{
    (void)state;
    enum { N = 1000 }; /* five times the default meter's burst from one address */
    harness_private_config("logmeter-all");
    char db[512];
    Harness h;
    static const char *const fast[] = {"--rate", "100000", NULL};
    if (harness_start(&h, harness_db_path(db, sizeof db, "logmeter-all.db"), fast))
        fail_msg("fightd did not start");
    ask_for_missing(&h, "every-line", N);
    char last[64];
    snprintf(last, sizeof last, "there is no attack %d", FIRST_ID + N - 1);
    assert_true(harness_log_has(&h, last));
    for (int i = 0; i < N; i++) {
        char line[64];
        snprintf(line, sizeof line, "there is no attack %d\n", FIRST_ID + i);
        if (test_count_lines(h.log, line) != 1)
            fail_msg("the log has %ld lines of attack %d, not 1 (of %d requests)",
                     test_count_lines(h.log, line), FIRST_ID + i, N);
    }
    assert_int_equal(test_count_lines(h.log, "log lines suppressed"), 0);
    assert_int_equal(harness_stop(&h), 0);
}

static void test_metering_when_asked(void **state)
{
    (void)state;
    enum { N = 200 };
    harness_private_config("logmeter-metered");
    char db[512];
    Harness h;
    /* 1 line a second from an address, bursts of 10. */
    static const char *const metered[] = {"--rate", "100000", "--limit", "log_per_s=1", NULL};
    if (harness_start(&h, harness_db_path(db, sizeof db, "logmeter-metered.db"), metered))
        fail_msg("fightd did not start");
    ask_for_missing(&h, "metered", N);
    /* The summary comes every 2 s while there is something to say. */
    int summary = 0;
    for (int waited = 0; !summary && waited < 20000; waited += HARNESS_LOG_WAIT_MS)
        summary = harness_log_has(&h, "log lines suppressed (");
    assert_true(summary);
    assert_true(harness_log_has(&h, " from 127.0.0.1)"));
    long seen = test_count_lines(h.log, "there is no attack 1");
    if (seen >= N)
        fail_msg("all %ld lines of %d requests got through a meter of 1 a second", seen, N);
    assert_int_equal(harness_stop(&h), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_harness_sees_every_line),
        cmocka_unit_test(test_metering_when_asked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
