/* test_pose: joint limits, clamping, conversions and blending of arm poses. */
#include "test_util.h"

#include "io/pose_file.h"

static void test_names(void **state)
{
    (void)state;
    assert_string_equal(pose_bone_name(ARM_UPPER), "upper_arm");
    assert_string_equal(pose_bone_name(ARM_HAND), "hand");
    assert_string_equal(pose_bone_name(7), "?");
    assert_int_equal(pose_bone_find("lower_arm"), ARM_LOWER);
    assert_int_equal(pose_bone_find("elbow"), ERR_NOTFOUND);
    Interp m;
    assert_int_equal(pose_interp_find("nlerp", &m), 0);
    assert_int_equal(m, INTERP_NLERP);
    assert_int_equal(pose_interp_find("lerp", &m), ERR_NOTFOUND);
    assert_string_equal(pose_interp_name(INTERP_SLERP), "slerp");
}

static void test_check_messages(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmPose p;
    memset(&p, 0, sizeof p);
    Err e;
    int bad = -1;
    assert_int_equal(pose_check(&rig, &p, "start", &bad, &e), 0);
    p.deg[ARM_HAND].x = 410.0f;
    assert_int_equal(pose_check(&rig, &p, "end", &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "end.hand.x = 410 is outside [-90, 90]");
    assert_int_equal(bad, ARM_HAND * 3 + 0);
    p.deg[ARM_HAND].x = 0.0f;
    /* An elbow does not bend backwards. */
    p.deg[ARM_LOWER].x = -5.0f;
    assert_int_equal(pose_check(&rig, &p, "", &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "lower_arm.x = -5 is outside [0, 150]");
    p.deg[ARM_LOWER].x = 0.0f;
    p.deg[ARM_UPPER].z = NAN;
    assert_int_equal(pose_check(&rig, &p, "start", &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "start.upper_arm.z is not a finite number");
    assert_int_equal(bad, ARM_UPPER * 3 + 2);
    p.deg[ARM_UPPER].z = INFINITY;
    assert_int_equal(pose_check(&rig, &p, NULL, NULL, &e), ERR_RANGE);
    /* The limits themselves are inside. */
    for (int b = 0; b < ARM_BONES; b++) {
        p.deg[b] =
            vec3_make(rig.bone[b].min_deg[0], rig.bone[b].min_deg[1], rig.bone[b].min_deg[2]);
    }
    assert_int_equal(pose_check(&rig, &p, "", NULL, &e), 0);
}

static void test_clamp(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmPose p;
    memset(&p, 0, sizeof p);
    p.deg[ARM_LOWER] = vec3_make(-20, 200, 3);
    p.deg[ARM_HAND] = vec3_make(NAN, 10, -90);
    int changed[ARM_BONES * 3];
    assert_int_equal(pose_clamp(&rig, &p, changed), 5);
    assert_float_near(p.deg[ARM_LOWER].x, 0.0f, 0);
    assert_float_near(p.deg[ARM_LOWER].y, 90.0f, 0);
    assert_float_near(p.deg[ARM_LOWER].z, 0.0f, 0);
    assert_float_near(p.deg[ARM_HAND].x, 0.0f, 0); /* NaN goes to 0 within the range */
    assert_float_near(p.deg[ARM_HAND].y, 10.0f, 0);
    assert_float_near(p.deg[ARM_HAND].z, -40.0f, 0);
    assert_true(changed[ARM_LOWER * 3 + 0] && changed[ARM_LOWER * 3 + 1] &&
                changed[ARM_LOWER * 3 + 2] && changed[ARM_HAND * 3 + 0] &&
                !changed[ARM_HAND * 3 + 1] && changed[ARM_HAND * 3 + 2]);
    assert_int_equal(pose_check(&rig, &p, "", NULL, NULL), 0);
    assert_int_equal(pose_clamp(&rig, &p, NULL), 0);
}

static void test_rot_round_trip_and_blend(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng r;
    test_rng_seed(&r, 41);
    for (int i = 0; i < 2000; i++) {
        ArmPose a, b, back;
        for (int k = 0; k < ARM_BONES; k++) {
            const RigBone *rb = &rig.bone[k];
            a.deg[k] = vec3_make(test_rng_float(&r, rb->min_deg[0], rb->max_deg[0]),
                                 test_rng_float(&r, rb->min_deg[1], rb->max_deg[1]),
                                 test_rng_float(&r, rb->min_deg[2], rb->max_deg[2]));
            b.deg[k] = vec3_make(test_rng_float(&r, rb->min_deg[0], rb->max_deg[0]),
                                 test_rng_float(&r, rb->min_deg[1], rb->max_deg[1]),
                                 test_rng_float(&r, rb->min_deg[2], rb->max_deg[2]));
        }
        ArmRot ra, rb2, mid, mid2;
        pose_to_rot(&a, &ra);
        pose_to_rot(&b, &rb2);
        pose_from_rot(&ra, &back);
        ArmRot again;
        pose_to_rot(&back, &again);
        for (int k = 0; k < ARM_BONES; k++)
            assert_true(test_quat_diff(again.q[k], ra.q[k]) < 1e-6f);
        float t = test_rng_float(&r, 0, 1);
        Interp mode = (i & 1) ? INTERP_NLERP : INTERP_SLERP;
        pose_blend(&ra, &rb2, t, mode, &mid);
        for (int k = 0; k < ARM_BONES; k++) {
            Quat want = mode == INTERP_NLERP ? quat_nlerp(ra.q[k], rb2.q[k], t)
                                             : quat_slerp(ra.q[k], rb2.q[k], t);
            assert_memory_equal(&mid.q[k], &want, sizeof want);
        }
        /* Blending ends at the keys. */
        pose_blend(&ra, &rb2, 1.0f, mode, &mid2);
        for (int k = 0; k < ARM_BONES; k++)
            assert_true(test_quat_diff(mid2.q[k], rb2.q[k]) < 1e-6f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_check_messages),
        cmocka_unit_test(test_clamp),
        cmocka_unit_test(test_rot_round_trip_and_blend),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
