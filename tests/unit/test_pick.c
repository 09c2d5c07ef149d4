/* test_pick: rays against capsules and planes, checked by hand and against a
 * brute-force march, and picking the bones, the blade and the tip handle of
 * a posed arm. */
#include "test_util.h"

#include "editor/ed_pick.h"

static CamRay ray(Vec3 o, Vec3 d)
{
    CamRay r = {o, vec3_normalize(d)};
    return r;
}

static void test_capsule_by_hand(void **state)
{
    (void)state;
    Capsule c = {vec3_make(0, 0, 0), vec3_make(0, 1, 0), 0.1f};
    CamRay side = ray(vec3_make(1, 0.5f, 0), vec3_make(-1, 0, 0));
    assert_float_near(ed_pick_ray_capsule(&side, &c), 0.9, 1e-5);
    /* over the top end: the cap's sphere, 5 cm above b */
    CamRay cap = ray(vec3_make(1, 1.05f, 0), vec3_make(-1, 0, 0));
    assert_float_near(ed_pick_ray_capsule(&cap, &c), 1.0 - sqrt(0.01 - 0.0025), 1e-5);
    CamRay over = ray(vec3_make(1, 2, 0), vec3_make(-1, 0, 0));
    assert_float_near(ed_pick_ray_capsule(&over, &c), -1.0, 0.0);
    CamRay away = ray(vec3_make(1, 0.5f, 0), vec3_make(1, 0, 0));
    assert_float_near(ed_pick_ray_capsule(&away, &c), -1.0, 0.0);
    CamRay inside = ray(vec3_make(0.05f, 0.5f, 0), vec3_make(1, 0, 0));
    assert_float_near(ed_pick_ray_capsule(&inside, &c), 0.0, 0.0);
    /* along the axis: the end sphere at the bottom */
    CamRay axial = ray(vec3_make(0, -1, 0), vec3_make(0, 1, 0));
    assert_float_near(ed_pick_ray_capsule(&axial, &c), 0.9, 1e-5);
    /* a capsule of no length is a sphere */
    Capsule s = {vec3_make(0, 0, -2), vec3_make(0, 0, -2), 0.5f};
    CamRay front = ray(vec3_make(0, 0, 0), vec3_make(0, 0, -1));
    assert_float_near(ed_pick_ray_capsule(&front, &s), 1.5, 1e-5);
}

static void test_plane(void **state)
{
    (void)state;
    CamRay r = ray(vec3_make(0, 2, 0), vec3_make(0, -1, 0));
    assert_float_near(ed_pick_ray_plane(&r, vec3_make(5, 0, 5), vec3_make(0, 1, 0)), 2.0, 1e-6);
    assert_float_near(ed_pick_ray_plane(&r, vec3_make(0, 3, 0), vec3_make(0, 1, 0)), -1.0, 0.0);
    CamRay flat = ray(vec3_make(0, 2, 0), vec3_make(1, 0, 0));
    assert_float_near(ed_pick_ray_plane(&flat, vec3_make(0, 0, 0), vec3_make(0, 1, 0)), -1.0, 0.0);
}

/* The first t where the ray comes within r of the segment, by marching. */
static double march(const CamRay *ray, const Capsule *c, double *closest)
{
    double first = -1.0;
    *closest = 1e9;
    for (int i = 0; i <= 40000; i++) {
        double t = i * 1e-4;
        Vec3 p = vec3_add(ray->origin, vec3_scale(ray->dir, (float)t));
        double d = sqrt(hit_segment_distance2(p, p, c->a, c->b));
        if (d < *closest)
            *closest = d;
        if (first < 0.0 && d <= c->radius)
            first = t;
    }
    return first;
}

static void test_capsule_against_march(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 99);
    int hits = 0, misses = 0;
    for (int i = 0; i < 300; i++) {
        Capsule c = {vec3_make(test_rng_float(&rng, -0.5f, 0.5f), test_rng_float(&rng, -0.5f, 0.5f),
                               test_rng_float(&rng, -0.5f, 0.5f)),
                     vec3_make(test_rng_float(&rng, -0.5f, 0.5f), test_rng_float(&rng, -0.5f, 0.5f),
                               test_rng_float(&rng, -0.5f, 0.5f)),
                     test_rng_float(&rng, 0.02f, 0.3f)};
        Vec3 o = vec3_make(test_rng_float(&rng, -2, 2), test_rng_float(&rng, -2, 2), 2.0f);
        /* aimed near the segment, so that hits and misses both come up */
        Vec3 aim = vec3_lerp(c.a, c.b, test_rng_float(&rng, -0.3f, 1.3f));
        aim = vec3_add(aim, vec3_make(test_rng_float(&rng, -0.4f, 0.4f),
                                      test_rng_float(&rng, -0.4f, 0.4f),
                                      test_rng_float(&rng, -0.4f, 0.4f)));
        CamRay r = ray(o, vec3_sub(aim, o));
        double closest;
        double want = march(&r, &c, &closest);
        /* A ray that grazes the surface within the march's step is either. */
        if (fabs(closest - c.radius) < 2e-3)
            continue;
        float got = ed_pick_ray_capsule(&r, &c);
        if (want < 0.0) {
            assert_float_near(got, -1.0, 0.0);
            misses++;
        } else {
            assert_float_near(got, want, 2e-3);
            hits++;
        }
    }
    /* the random cases exercised both answers */
    assert_true(hits > 40);
    assert_true(misses > 40);
}

static void test_pick_the_arm(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmRot rest;
    Mat4 world[RIG_NODES];
    pose_to_rot(&rig.rest, &rest);
    rig_world(&rig, NULL, &rest, world);
    Capsule cap[4];
    ed_pick_capsules(&rig, world, cap);
    for (int b = 0; b < ARM_BONES; b++) {
        /* from 2 m out on the fighter's right, at the bone's middle */
        Vec3 mid = vec3_lerp(cap[b].a, cap[b].b, 0.5f);
        CamRay r = ray(vec3_add(mid, vec3_make(2.0f, 0.0f, 0.0f)), vec3_make(-1, 0, 0));
        float t;
        assert_int_equal(ed_pick(&rig, world, &r, &t), b);
        assert_true(t > 1.8f && t < 2.0f);
    }
    Vec3 blade_mid = vec3_lerp(cap[3].a, cap[3].b, 0.5f);
    CamRay blade = ray(vec3_add(blade_mid, vec3_make(2.0f, 0.0f, 0.0f)), vec3_make(-1, 0, 0));
    assert_int_equal(ed_pick(&rig, world, &blade, NULL), ED_PICK_HAND);
    CamRay tip = ray(vec3_add(cap[3].b, vec3_make(2.0f, 0.3f, 0.0f)), vec3_make(-2.0f, -0.3f, 0));
    assert_int_equal(ed_pick(&rig, world, &tip, NULL), ED_PICK_TIP);
    CamRay none = ray(vec3_make(3, 3, 3), vec3_make(1, 0, 0));
    float t = 0.0f;
    assert_int_equal(ed_pick(&rig, world, &none, &t), ED_PICK_NOTHING);
    assert_float_near(t, -1.0, 0.0);
    /* a bone in front of another hides it: from straight above the
     * shoulder, the upper arm's top is met first */
    CamRay down = ray(vec3_add(cap[ARM_UPPER].a, vec3_make(0, 2, 0)), vec3_make(0, -1, 0));
    assert_int_equal(ed_pick(&rig, world, &down, NULL), ED_PICK_UPPER);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capsule_by_hand),
        cmocka_unit_test(test_plane),
        cmocka_unit_test(test_capsule_against_march),
        cmocka_unit_test(test_pick_the_arm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
