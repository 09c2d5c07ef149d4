/* test_hit: segment distances against brute-force sampling, and the capsule
 * test at its boundary. */
#include "test_util.h"

#include "hit.h"

static Vec3 rnd(TestRng *r)
{
    return vec3_make(test_rng_float(r, -1, 1), test_rng_float(r, -1, 1), test_rng_float(r, -1, 1));
}

static float brute(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1)
{
    float best = 1e30f;
    const int n = 400;
    for (int i = 0; i <= n; i++) {
        Vec3 p = vec3_lerp(p0, p1, (float)i / (float)n);
        /* For a fixed p the closest point on q is a projection. */
        Vec3 d = vec3_sub(q1, q0);
        float dd = vec3_dot(d, d);
        float t = dd > 0 ? vec3_dot(vec3_sub(p, q0), d) / dd : 0;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        Vec3 q = vec3_add(q0, vec3_scale(d, t));
        Vec3 diff = vec3_sub(p, q);
        best = fminf(best, vec3_dot(diff, diff));
    }
    return best;
}

static void test_distance_against_brute_force(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 81);
    for (int i = 0; i < 20000; i++) {
        Vec3 p0 = rnd(&r), p1 = rnd(&r), q0 = rnd(&r), q1 = rnd(&r);
        if (i % 10 == 0)
            p1 = p0; /* degenerate */
        if (i % 10 == 1)
            q1 = vec3_add(q0, vec3_scale(vec3_sub(p1, p0), 0.5f)); /* parallel */
        float d = hit_segment_distance2(p0, p1, q0, q1);
        float b = brute(p0, p1, q0, q1);
        /* The exact answer is never above the sampled one, and close to it. */
        assert_true(d <= b + 1e-5f);
        assert_true(sqrtf(b) - sqrtf(d) < 0.01f);
    }
}

static void test_capsule(void **state)
{
    (void)state;
    Capsule c = {vec3_make(0, 0, 0), vec3_make(0, 1, 0), 0.2f};
    assert_true(hit_segment_capsule(vec3_make(-1, 0.5f, 0), vec3_make(1, 0.5f, 0), &c));
    assert_true(hit_segment_capsule(vec3_make(0.19f, 0.5f, -1), vec3_make(0.19f, 0.5f, 1), &c));
    assert_false(hit_segment_capsule(vec3_make(0.21f, 0.5f, -1), vec3_make(0.21f, 0.5f, 1), &c));
    /* Round ends. */
    assert_true(hit_segment_capsule(vec3_make(0, 1.19f, -1), vec3_make(0, 1.19f, 1), &c));
    assert_false(hit_segment_capsule(vec3_make(0.15f, 1.15f, -1), vec3_make(0.15f, 1.15f, 1), &c));
    /* A segment that stops short. */
    assert_false(hit_segment_capsule(vec3_make(-1, 0.5f, 0), vec3_make(-0.3f, 0.5f, 0), &c));
    /* A sphere (a == b). */
    Capsule s = {vec3_make(1, 1, 1), vec3_make(1, 1, 1), 0.1f};
    assert_true(hit_segment_capsule(vec3_make(1.05f, 0, 1), vec3_make(1.05f, 2, 1), &s));
    assert_false(hit_segment_capsule(vec3_make(1.15f, 0, 1), vec3_make(1.15f, 2, 1), &s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distance_against_brute_force),
        cmocka_unit_test(test_capsule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
