/* test_skel: bone hierarchy rules and forward kinematics, checked against
 * rotations composed by hand. */
#include "test_util.h"

#include <string.h>

static void test_add_rules(void **state)
{
    (void)state;
    Skel s;
    Err e;
    skel_init(&s);
    assert_int_equal(skel_add(&s, "root", -1, vec3_make(0, 0, 0), quat_identity(), &e), 0);
    assert_int_equal(skel_add(&s, "a", 0, vec3_make(0, 1, 0), quat_identity(), &e), 1);
    /* Parents come first. */
    assert_int_equal(skel_add(&s, "b", 2, vec3_make(0, 1, 0), quat_identity(), &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "not an earlier bone"));
    assert_int_equal(skel_add(&s, "b", -2, vec3_make(0, 1, 0), quat_identity(), &e), ERR_INVALID);
    assert_int_equal(skel_add(&s, "a", 0, vec3_make(0, 1, 0), quat_identity(), &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "used twice"));
    assert_int_equal(skel_add(&s, "", 0, vec3_make(0, 1, 0), quat_identity(), &e), ERR_INVALID);
    char long_name[SKEL_NAME_MAX + 4];
    memset(long_name, 'x', sizeof long_name - 1);
    long_name[sizeof long_name - 1] = '\0';
    assert_int_equal(skel_add(&s, long_name, 0, vec3_make(0, 0, 0), quat_identity(), &e),
                     ERR_INVALID);
    assert_int_equal(skel_add(&s, "nan", 0, vec3_make(NAN, 0, 0), quat_identity(), &e), ERR_RANGE);
    assert_int_equal(s.count, 2);
    assert_int_equal(skel_find(&s, "a"), 1);
    assert_int_equal(skel_find(&s, "zzz"), ERR_NOTFOUND);
    /* Full is full. */
    char name[16];
    for (int i = s.count; i < SKEL_MAX_BONES; i++) {
        snprintf(name, sizeof name, "b%d", i);
        assert_int_equal(skel_add(&s, name, i - 1, vec3_make(0, 1, 0), quat_identity(), &e), i);
    }
    assert_int_equal(skel_add(&s, "over", 0, vec3_make(0, 0, 0), quat_identity(), &e), ERR_LIMIT);
}

static void test_chain_fk(void **state)
{
    (void)state;
    /* A three-bone chain along -Y, lengths 1, 2, 3: bend the middle joint 90
     * degrees about X and the tip swings forward (-Z). */
    Skel s;
    skel_init(&s);
    skel_add(&s, "root", -1, vec3_make(1, 5, 0), quat_identity(), NULL);
    skel_add(&s, "mid", 0, vec3_make(0, -1, 0), quat_identity(), NULL);
    skel_add(&s, "tip", 1, vec3_make(0, -2, 0), quat_identity(), NULL);
    SkelPose p;
    skel_pose_rest(&s, &p);
    Mat4 w[3];
    skel_pose_to_world(&s, &p, w);
    Vec3 tip = mat4_get_translation(&w[2]);
    assert_float_near(tip.x, 1.0f, 1e-6);
    assert_float_near(tip.y, 2.0f, 1e-6);
    p.rotation[1] = quat_from_euler_deg(vec3_make(90, 0, 0));
    skel_pose_to_world(&s, &p, w);
    tip = mat4_get_translation(&w[2]);
    assert_float_near(tip.y, 4.0f, 1e-6);
    assert_float_near(tip.z, -2.0f, 1e-6);
    /* A rotation at the root turns everything below it. */
    p.rotation[0] = quat_from_euler_deg(vec3_make(0, 90, 0));
    skel_pose_to_world(&s, &p, w);
    tip = mat4_get_translation(&w[2]);
    assert_float_near(tip.x, 1.0f - 2.0f, 1e-5);
    assert_float_near(tip.z, 0.0f, 1e-5);
}

static void test_fk_matches_composed_rotations(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 31);
    for (int iter = 0; iter < 500; iter++) {
        Skel s;
        skel_init(&s);
        int n = 2 + (int)(test_rng_next(&r) % 20);
        Vec3 offs[SKEL_MAX_BONES];
        for (int i = 0; i < n; i++) {
            offs[i] = vec3_make(test_rng_float(&r, -1, 1), test_rng_float(&r, -1, 1),
                                test_rng_float(&r, -1, 1));
            char name[16];
            snprintf(name, sizeof name, "j%d", i);
            assert_int_equal(skel_add(&s, name, i - 1, offs[i], test_rng_quat(&r), NULL), i);
        }
        SkelPose p;
        skel_pose_rest(&s, &p);
        for (int i = 0; i < n; i++)
            p.rotation[i] = test_rng_quat(&r);
        Mat4 w[SKEL_MAX_BONES];
        skel_pose_to_world(&s, &p, w);
        /* The same chain by quaternions and vectors alone. */
        Quat acc = quat_identity();
        Vec3 pos = vec3_make(0, 0, 0);
        for (int i = 0; i < n; i++) {
            pos = vec3_add(pos, quat_rotate(acc, offs[i]));
            acc = quat_mul(acc, quat_mul(s.bone[i].bind_rotation, p.rotation[i]));
            Vec3 got = mat4_get_translation(&w[i]);
            assert_float_near(got.x, pos.x, 1e-4);
            assert_float_near(got.y, pos.y, 1e-4);
            assert_float_near(got.z, pos.z, 1e-4);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_add_rules),
        cmocka_unit_test(test_chain_fk),
        cmocka_unit_test(test_fk_matches_composed_rotations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
