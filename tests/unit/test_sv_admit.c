/* test_sv_admit: fightd's limits and meters. --limit parsing (every error
 * named), token buckets (burst, refill, wait), and the address table (what it
 * remembers across connections, how a flood of addresses reuses it without
 * growing, a ban outliving an address merely seen). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "server/sv_admit.h"

#include <stdio.h>
#include <string.h>

static void test_limits(void **state)
{
    (void)state;
    SvLimits l;
    sv_limits_default(&l);
    assert_int_equal(l.per_address, 16);
    assert_int_equal(l.login_ms, 10000);
    Err e;
    assert_int_equal(sv_limits_set(&l, "login_ms=1500", &e), 0);
    assert_int_equal(l.login_ms, 1500);
    assert_int_equal(sv_limits_set(&l, "per_address=1", &e), 0);
    assert_int_equal(l.per_address, 1);
    assert_int_equal(sv_limits_set(&l, "login=5", &e), ERR_NOTFOUND);
    assert_non_null(strstr(e.msg, "login=5"));
    assert_int_equal(sv_limits_set(&l, "login_ms", &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "login_ms=N"));
    assert_int_equal(sv_limits_set(&l, "login_ms=abc", &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "\"abc\""));
    assert_int_equal(sv_limits_set(&l, "login_ms=99", &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "100 .."));
    assert_int_equal(sv_limits_set(&l, "login_ms=12x", &e), ERR_RANGE);
    assert_int_equal(sv_limits_set(&l, "login_ms=", &e), ERR_RANGE);
    assert_int_equal(l.login_ms, 1500); /* refused values change nothing */
    /* Every limit is listed with its default. */
    char path[512];
    test_tmp_path(path, sizeof path, "limits.txt");
    FILE *f = fopen(path, "w+b");
    assert_non_null(f);
    sv_limits_usage(f);
    rewind(f);
    char text[4096];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    assert_non_null(strstr(text, "per_address"));
    assert_non_null(strstr(text, "register_global_per_min"));
    assert_non_null(strstr(text, "10000 (100..600000)"));
}

static void test_bucket(void **state)
{
    (void)state;
    SvBucket b;
    memset(&b, 0, sizeof b);
    double t = 50.0;
    int took = 0;
    for (int i = 0; i < 30; i++)
        took += sv_bucket_take(&b, 10.0, 20.0, t); /* a new bucket is full */
    assert_int_equal(took, 20);
    assert_float_near(sv_bucket_wait(&b, 10.0, 20.0, t), 0.1, 1e-9);
    assert_false(sv_bucket_take(&b, 10.0, 20.0, t + 0.05));
    assert_true(sv_bucket_take(&b, 10.0, 20.0, t + 0.16));
    assert_float_near(sv_bucket_wait(&b, 10.0, 20.0, t + 1000.0), 0.0, 0.0);
    /* Refill stops at the cap. */
    took = 0;
    for (int i = 0; i < 30; i++)
        took += sv_bucket_take(&b, 10.0, 20.0, t + 1000.0);
    assert_int_equal(took, 20);
}

static void test_address_table(void **state)
{
    (void)state;
    static SvAddrTable t;
    memset(&t, 0, sizeof t);
    double now = 10.0;
    SvAddr *a = sv_addr_get(&t, 0x0100007Fu, now);
    assert_non_null(a);
    a->reg.tokens = 3.0;
    a->reg.at = now;
    assert_ptr_equal(sv_addr_find(&t, 0x0100007Fu), a);
    assert_ptr_equal(sv_addr_get(&t, 0x0100007Fu, now + 1.0), a); /* remembered */
    assert_float_near(a->reg.tokens, 3.0, 0.0);
    assert_null(sv_addr_find(&t, 0x0200007Fu));
    /* 100,000 other addresses pass through: the table never grows, and each
     * lookup finds or makes a record. */
    for (uint32_t ip = 1; ip <= 100000; ip++) {
        SvAddr *x = sv_addr_get(&t, ip * 2654435761u, now + 2.0 + ip * 1e-6);
        assert_non_null(x);
        assert_true(x >= t.slot && x < t.slot + SV_ADDR_SLOTS);
        assert_int_equal(x->ip, ip * 2654435761u);
    }
    /* A banned address outlives addresses that were only seen. */
    static SvAddrTable u;
    memset(&u, 0, sizeof u);
    SvAddr *banned = sv_addr_get(&u, 0x0300007Fu, 1.0);
    banned->banned_until = 1e9;
    for (uint32_t ip = 1; ip <= 20000; ip++)
        sv_addr_get(&u, ip * 2654435761u, 2.0 + ip * 1e-6);
    SvAddr *again = sv_addr_find(&u, 0x0300007Fu);
    assert_non_null(again);
    assert_true(again->banned_until > 1e8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_bucket),
        cmocka_unit_test(test_address_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
