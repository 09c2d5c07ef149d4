/* test_num: the decimal-to-float reader against glibc's strtof (correctly
 * rounded), bit for bit, on tricky and on many seeded random inputs. */
#include "test_util.h"

#include "base/err.h"
#include "base/mem.h"
#include "base/num.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parses s (whole string as the range) with ours and with strtof and insists
 * on the same bits and the same stopping point. */
static void same_as_strtof(const char *s)
{
    size_t n = strlen(s);
    /* An exact-size heap copy: no terminating zero to lean on. */
    char *copy = mem_alloc(n ? n : 1);
    assert_non_null(copy);
    memcpy(copy, s, n);
    float ours = 12345.0f;
    const char *stop;
    int rc = num_parse_float(copy, copy + n, &ours, &stop);
    char *end;
    float ref = strtof(s, &end);
    if (end == s) {
        if (rc != ERR_INVALID)
            fail_msg("\"%s\": strtof reads no number, ours gave %s", s, err_name(rc));
    } else if (isinf(ref)) {
        if (rc != ERR_RANGE)
            fail_msg("\"%s\": strtof overflows, ours gave %s %.9g", s, err_name(rc), (double)ours);
        assert_ptr_equal(stop, copy);
    } else {
        if (rc != ERR_OK)
            fail_msg("\"%s\": ours failed (%s), strtof gave %.9g", s, err_name(rc), (double)ref);
        uint32_t a, b;
        memcpy(&a, &ours, 4);
        memcpy(&b, &ref, 4);
        if (a != b)
            fail_msg("\"%s\": ours %.9g (0x%08x), strtof %.9g (0x%08x)", s, (double)ours, a,
                     (double)ref, b);
        if (stop - copy != end - s)
            fail_msg("\"%s\": ours stops at %td, strtof at %td", s, stop - copy, end - s);
    }
    mem_free(copy);
}

static void test_tricky(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "0",
        "-0",
        "+0",
        "0.0",
        "-0.000",
        "00000",
        ".5",
        "5.",
        "-.5e-3",
        "1",
        "-1",
        "10",
        "0.1",
        "0.2",
        "0.3",
        "1.5",
        "123.456",
        "-14.845615",
        "91.753342",
        ".0083333",
        "1e10",
        "1E10",
        "1e+10",
        "1e-10",
        "1e38",
        "1e-38",
        "1e-45",
        "1e-46",
        "3.4028235e38",          /* FLT_MAX */
        "3.40282356e38",         /* below FLT_MAX + half an ulp: FLT_MAX */
        "3.4028235677973366e38", /* FLT_MAX + half an ulp, just below */
        "3.4028235677973367e38", /* just above: overflows */
        "3.4028236e38",
        "1e39",
        "-1e39",
        "1e100000000000",
        "1.17549435e-38", /* FLT_MIN */
        "1.1754942e-38",  /* the largest subnormal */
        "1.4e-45",
        "1.401298464324817e-45",
        "7.006492321624085e-46",
        "7.006492321624086e-46",
        "7e-46",
        "1e-50",
        "1e-100000000000",
        "16777216",
        "16777217", /* 2^24 + 1: a tie, to even */
        "16777218",
        "16777219", /* 2^24 + 3: a tie, up */
        "9007199254740992",
        "9007199254740993",
        "9007199254740994",
        "1234567890123456789",
        "12345678901234567890",
        "123456789012345678901234567890",
        "0.000000000000000000000000000000000000000000001",
        "1.00000005960464477539062500",  /* 1 + 2^-24: a tie, to 1 */
        "1.00000005960464477539062501",  /* a hair above: up */
        "1.000000059604644775390624999", /* a hair below: 1 */
        "1.0000001788139343",            /* 1 + 3 * 2^-24, rounded to 17 digits */
        "0.500000029802322387695312500",
        "33554431",
        "33554433",
        "1e22",
        "1e23",
        "9e22",
        "4.9406564584124654e-324",
        "2.2250738585072014e-308",
        "1e",
        "1e+",
        "1e-",
        "1.e5",
        "1.5e",
        "2e3x",
        "1..2",
        "1.2.3",
        "+.5",
        "-5.",
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        same_as_strtof(cases[i]);
}

static void test_not_numbers(void **state)
{
    (void)state;
    /* strtof takes these; a BVH file may not. */
    static const char *const cases[] = {"",    "-",   "+",    ".",   "-.",       "e5",
                                        ".e5", "inf", "-inf", "nan", "infinity", "0x1p3",
                                        " 1",  "\t1", "x",    "--1"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *s = cases[i];
        float out = 7.0f;
        const char *stop = NULL;
        int rc = num_parse_float(s, s + strlen(s), &out, &stop);
        if (strncmp(s, "0x", 2) == 0) {
            /* "0x1p3" reads as the number 0 followed by "x1p3". */
            assert_int_equal(rc, ERR_OK);
            assert_ptr_equal(stop, s + 1);
            continue;
        }
        if (rc != ERR_INVALID)
            fail_msg("\"%s\" read as a number (%s)", s, err_name(rc));
        assert_ptr_equal(stop, s);
        assert_true(out == 7.0f);
    }
}

static void test_range_end_is_respected(void **state)
{
    (void)state;
    const char *s = "123456e7";
    float out;
    const char *stop;
    assert_int_equal(num_parse_float(s, s + 3, &out, &stop), ERR_OK);
    assert_true(out == 123.0f);
    assert_ptr_equal(stop, s + 3);
    assert_int_equal(num_parse_float(s, s + 7, &out, &stop), ERR_OK);
    assert_true(out == 123456.0f); /* "e" without digits ends the number */
    assert_ptr_equal(stop, s + 6);
    assert_int_equal(num_parse_float(s, s, &out, &stop), ERR_INVALID);
}

static void test_too_long(void **state)
{
    (void)state;
    char s[NUM_TEXT_MAX + 8];
    memset(s, '0', sizeof s); /* 0...01: a long way of writing 1 */
    s[NUM_TEXT_MAX - 1] = '1';
    float out;
    const char *stop;
    assert_int_equal(num_parse_float(s, s + NUM_TEXT_MAX, &out, &stop), ERR_OK);
    assert_true(out == 1.0f);
    assert_int_equal(num_parse_float(s, s + NUM_TEXT_MAX + 1, &out, &stop), ERR_LIMIT);
    assert_ptr_equal(stop, s);
}

/* Midpoints between neighbouring floats, exactly and nearly: where rounding a
 * correctly rounded double once more to float would go wrong. */
static void test_midpoints(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 0x5EED0001);
    char buf[256];
    for (int i = 0; i < 20000; i++) {
        /* Exponents within 2^+-40 keep the exact expansion under 128 bytes. */
        uint32_t bits = (uint32_t)((127 - 40 + test_rng_next(&rng) % 81) << 23) |
                        (uint32_t)(test_rng_next(&rng) & 0x7FFFFF);
        float f;
        memcpy(&f, &bits, 4);
        double mid = ((double)f + (double)nextafterf(f, INFINITY)) / 2.0;
        snprintf(buf, sizeof buf, "%.100g", mid); /* exact: the expansion is finite */
        same_as_strtof(buf);
        for (int digits = 9; digits <= 19; digits++) {
            snprintf(buf, sizeof buf, "%.*g", digits, mid);
            same_as_strtof(buf);
            snprintf(buf, sizeof buf, "-%.*e", digits - 1, mid);
            same_as_strtof(buf);
        }
    }
}

/* Every float's shortest forms read back to itself, and strtof agrees. */
static void test_round_trips(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 0x5EED0002);
    char buf[64];
    for (int i = 0; i < 50000; i++) {
        uint32_t bits = (uint32_t)test_rng_next(&rng);
        float f;
        memcpy(&f, &bits, 4);
        if (!isfinite(f))
            continue;
        snprintf(buf, sizeof buf, "%.9g", (double)f);
        same_as_strtof(buf);
        float back;
        const char *stop;
        assert_int_equal(num_parse_float(buf, buf + strlen(buf), &back, &stop), ERR_OK);
        assert_memory_equal(&back, &f, 4);
        snprintf(buf, sizeof buf, "%.6f", (double)f);
        same_as_strtof(buf);
    }
}

/* Random decimals of every shape: digits before and after the point, leading
 * and trailing zeros, exponents. */
static void test_random_decimals(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 0x5EED0003);
    char buf[128];
    for (int i = 0; i < 200000; i++) {
        size_t n = 0;
        uint64_t r = test_rng_next(&rng);
        if (r & 1)
            buf[n++] = r & 2 ? '-' : '+';
        int int_digits = (int)(test_rng_next(&rng) % 22);
        int frac_digits = (int)(test_rng_next(&rng) % 22);
        int zeros = (int)(test_rng_next(&rng) % 4) == 0 ? (int)(test_rng_next(&rng) % 12) : 0;
        for (int k = 0; k < zeros; k++)
            buf[n++] = '0';
        for (int k = 0; k < int_digits; k++)
            buf[n++] = (char)('0' + test_rng_next(&rng) % 10);
        if (int_digits + zeros == 0 || test_rng_next(&rng) % 3) {
            buf[n++] = '.';
            for (int k = 0; k < frac_digits; k++)
                buf[n++] = (char)('0' + test_rng_next(&rng) % 10);
        }
        if (test_rng_next(&rng) % 3 == 0) {
            buf[n++] = test_rng_next(&rng) % 2 ? 'e' : 'E';
            uint64_t s = test_rng_next(&rng) % 3;
            if (s)
                buf[n++] = s == 1 ? '-' : '+';
            n += (size_t)snprintf(buf + n, sizeof buf - n, "%d", (int)(test_rng_next(&rng) % 60));
        }
        buf[n] = '\0';
        if (strspn(buf, "+-.") == n)
            continue; /* no digits at all: not a number, tested above */
        same_as_strtof(buf);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tricky),
        cmocka_unit_test(test_not_numbers),
        cmocka_unit_test(test_range_end_is_respected),
        cmocka_unit_test(test_too_long),
        cmocka_unit_test(test_midpoints),
        cmocka_unit_test(test_round_trips),
        cmocka_unit_test(test_random_decimals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
