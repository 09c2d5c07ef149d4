/* test_fmath: the deterministic polynomials against libm in double precision,
 * and exact reduction of degrees. */
#include "test_util.h"

#include "sim/fmath.h"

static void test_sincos(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int i = -3600000; i <= 3600000; i += 7) {
        float deg = (float)i * 0.001f;
        float s, c;
        fm_sincos_deg(deg, &s, &c);
        double r = (double)deg * (3.14159265358979323846 / 180.0);
        worst = fmax(worst, fmax(fabs(s - sin(r)), fabs(c - cos(r))));
    }
    print_message("sincos_deg worst error %.3g\n", worst);
    assert_true(worst < 1.5e-7);
    /* Exact at the quadrant points, and equal angles give equal bits. */
    float s, c, s2, c2;
    fm_sincos_deg(90.0f, &s, &c);
    assert_true(s == 1.0f && c == 0.0f);
    fm_sincos_deg(-180.0f, &s, &c);
    assert_true(c == -1.0f && fabsf(s) == 0.0f);
    const float same[][2] = {{-332.0f, 28.0f}, {400.5f, 40.5f}, {-90.0f, 270.0f},
                             {720.0f, 0.0f},   {-0.5f, 359.5f}, {1e6f, 280.0f}};
    for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
        fm_sincos_deg(same[i][0], &s, &c);
        fm_sincos_deg(same[i][1], &s2, &c2);
        assert_true(s == s2 && c == c2);
    }
    /* Huge angles still reduce exactly. */
    fm_sincos_deg(1e10f, &s, &c);
    assert_true(isfinite(s) && isfinite(c));
    assert_float_near(s * s + c * c, 1.0f, 1e-6);
}

static void test_atan2(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 91);
    double worst = 0.0;
    for (int i = 0; i < 200000; i++) {
        float y = test_rng_float(&r, -10, 10), x = test_rng_float(&r, -10, 10);
        if (i % 7 == 0)
            y *= 1e-6f;
        worst = fmax(worst, fabs(fm_atan2(y, x) - atan2(y, x)));
    }
    print_message("atan2 worst error %.3g\n", worst);
    assert_true(worst < 3e-7);
    assert_true(fm_atan2(0.0f, 0.0f) == 0.0f);
    assert_float_near(fm_atan2(0.0f, -1.0f), FM_PI, 1e-7);
    assert_float_near(fm_atan2(-1.0f, 0.0f), -FM_PI / 2, 1e-7);
    assert_float_near(fm_atan2(1.0f, 1.0f), FM_PI / 4, 1e-7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_atan2),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
