/* test_hit: segment and triangle distances against brute-force sampling, the
 * capsule test at its boundary, and the blade's swept area: contacts that
 * sampling the blade and its tip's path would miss, and none that are not
 * there. */
#include "test_util.h"

#include "sim/hit.h"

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

/* The closest distance from segment p to triangle abc, by sampling both. */
static float brute_triangle(Vec3 p0, Vec3 p1, Vec3 a, Vec3 b, Vec3 c)
{
    float best = 1e30f;
    const int n = 60;
    for (int i = 0; i <= n; i++) {
        for (int j = 0; i + j <= n; j++) {
            float u = (float)i / (float)n, v = (float)j / (float)n;
            Vec3 q =
                vec3_add(a, vec3_add(vec3_scale(vec3_sub(b, a), u), vec3_scale(vec3_sub(c, a), v)));
            best = fminf(best, hit_segment_distance2(p0, p1, q, q));
        }
    }
    return best;
}

static void test_triangle_against_brute_force(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 82);
    for (int i = 0; i < 3000; i++) {
        Vec3 p0 = rnd(&r), p1 = rnd(&r), a = rnd(&r), b = rnd(&r), c = rnd(&r);
        if (i % 10 == 0)
            c = vec3_lerp(a, b, 0.3f); /* a sliver: only its edges */
        if (i % 10 == 1)
            b = c = a; /* a point */
        if (i % 10 == 2)
            p1 = p0;
        if (i % 10 == 3) /* the segment through the face */
            p1 = vec3_sub(vec3_scale(vec3_add(a, vec3_add(b, c)), 2.0f / 3.0f), p0);
        float w[3];
        float d = hit_segment_triangle_distance2(p0, p1, a, b, c, w);
        float bf = brute_triangle(p0, p1, a, b, c);
        assert_true(d <= bf + 1e-5f);
        assert_true(sqrtf(bf) - sqrtf(d) < 0.05f);
        /* The weights give the closest point, at that distance. */
        Vec3 q = vec3_add(vec3_add(vec3_scale(a, w[0]), vec3_scale(b, w[1])), vec3_scale(c, w[2]));
        assert_float_near(w[0] + w[1] + w[2], 1.0, 1e-5);
        assert_float_near(sqrtf(hit_segment_distance2(p0, p1, q, q)), sqrtf(d), 1e-4);
    }
    /* By hand: a unit triangle in z = 0. */
    Vec3 a = vec3_make(0, 0, 0), b = vec3_make(1, 0, 0), c = vec3_make(0, 1, 0);
    assert_float_near(hit_segment_triangle_distance2(vec3_make(0.2f, 0.2f, 1),
                                                     vec3_make(0.2f, 0.2f, 2), a, b, c, NULL),
                      1.0, 1e-6);
    assert_float_near(hit_segment_triangle_distance2(vec3_make(0.2f, 0.2f, -1),
                                                     vec3_make(0.2f, 0.2f, 2), a, b, c, NULL),
                      0.0, 0);
    assert_float_near(hit_segment_triangle_distance2(vec3_make(2, 0.5f, -1), vec3_make(2, 0.5f, 1),
                                                     a, b, c, NULL),
                      1.25, 1e-5); /* to the corner (1, 0, 0) */
}

static Capsule sphere(float x, float y, float z, float r)
{
    Capsule c = {vec3_make(x, y, z), vec3_make(x, y, z), r};
    return c;
}

static void test_sweep(void **state)
{
    (void)state;
    /* A blade 1 m long along +Y from the origin swings from x = -1 to x = +1
     * in one sub-step. A small ball in the middle of its path, halfway up the
     * blade: neither blade sample nor the tip's path comes near it; the area
     * swept does. */
    Vec3 base0 = vec3_make(-1, 0, 0), tip0 = vec3_make(-1, 1, 0);
    Vec3 base1 = vec3_make(1, 0, 0), tip1 = vec3_make(1, 1, 0);
    HitSweep s;
    hit_sweep_init(&s, base0, tip0, base1, tip1);
    Capsule ball = sphere(0.0f, 0.5f, 0.0f, 0.05f);
    assert_false(hit_segment_capsule(base0, tip0, &ball));
    assert_false(hit_segment_capsule(base1, tip1, &ball));
    assert_false(hit_segment_capsule(tip0, tip1, &ball));
    float depth = -1, along = -1;
    assert_true(hit_sweep_capsule(&s, &ball, &depth, &along));
    assert_float_near(depth, 0.05, 1e-6);
    assert_float_near(along, 0.5, 1e-5);
    /* Off the swept area by more than its radius: no contact. */
    Capsule behind = sphere(0.0f, 0.5f, 0.06f, 0.05f);
    assert_false(hit_sweep_capsule(&s, &behind, NULL, NULL));
    Capsule close = sphere(0.0f, 0.5f, 0.04f, 0.05f);
    assert_true(hit_sweep_capsule(&s, &close, &depth, NULL));
    assert_float_near(depth, 0.01, 1e-5);
    /* Above the tip's path and beyond the grip's: nothing. */
    Capsule high = sphere(0.0f, 1.1f, 0.0f, 0.05f);
    Capsule low = sphere(0.0f, -0.1f, 0.0f, 0.05f);
    assert_false(hit_sweep_capsule(&s, &high, NULL, NULL));
    assert_false(hit_sweep_capsule(&s, &low, NULL, NULL));
    /* Near the tip: along is near 1; near the grip, near 0. */
    Capsule tipward = sphere(0.3f, 0.95f, 0.0f, 0.03f);
    assert_true(hit_sweep_capsule(&s, &tipward, NULL, &along));
    assert_float_near(along, 0.95, 1e-4);
    Capsule gripward = sphere(-0.3f, 0.05f, 0.0f, 0.03f);
    assert_true(hit_sweep_capsule(&s, &gripward, NULL, &along));
    assert_float_near(along, 0.05, 1e-4);
    /* A capsule crossing the swept plane edge-on (a bone through it). */
    Capsule bone = {vec3_make(0.5f, 0.3f, -1), vec3_make(0.5f, 0.3f, 1), 0.01f};
    assert_true(hit_sweep_capsule(&s, &bone, NULL, &along));
    assert_float_near(along, 0.3, 1e-4);
    /* A blade that does not move sweeps no area: it is the blade itself. */
    HitSweep still;
    hit_sweep_init(&still, base0, tip0, base0, tip0);
    assert_true(hit_sweep_capsule(
        &still, &(Capsule){vec3_make(-1, 0.7f, -1), vec3_make(-1, 0.7f, 1), 0.01f}, NULL, &along));
    assert_float_near(along, 0.7, 1e-5);
    assert_false(hit_sweep_capsule(&still, &ball, NULL, NULL));
    /* Against brute force: random sweeps and spheres agree with sampling the
     * quad finely (bilinearly, the blade at many moments of the sub-step). */
    TestRng r;
    test_rng_seed(&r, 83);
    int contacts = 0;
    for (int i = 0; i < 3000; i++) {
        Vec3 b0 = rnd(&r), t0 = rnd(&r), b1 = rnd(&r), t1 = rnd(&r);
        Capsule c = {rnd(&r), rnd(&r), test_rng_float(&r, 0.01f, 0.3f)};
        HitSweep h;
        hit_sweep_init(&h, b0, t0, b1, t1);
        int got = hit_sweep_capsule(&h, &c, NULL, NULL);
        /* Sampling the two triangles can only overestimate the distance, by
         * at most about the grid's spacing. */
        float d1 = brute_triangle(c.a, c.b, b0, t0, t1), d2 = brute_triangle(c.a, c.b, b0, t1, b1);
        float d = sqrtf(fminf(d1, d2));
        if (d < c.radius)
            assert_true(got);
        if (d > c.radius + 0.03f)
            assert_false(got);
        contacts += got;
    }
    assert_true(contacts > 300 && contacts < 2700);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distance_against_brute_force),
        cmocka_unit_test(test_capsule),
        cmocka_unit_test(test_triangle_against_brute_force),
        cmocka_unit_test(test_sweep),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
