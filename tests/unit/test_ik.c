/* test_ik: dragging the blade tip. Targets the arm can reach (tips of random
 * legal poses) are reached to the tolerance from nearby and from the rest
 * pose; every answer is within the joint limits and keeps the angles IK does
 * not own; a target out of reach gets the arm pointed at it, as far as it
 * goes; a target at the tip already changes nothing. */
#include "test_util.h"

#include "editor/ed_ik.h"
#include "sim/swing.h"

static void assert_within_limits(const Rig *rig, const ArmPose *p)
{
    Err e;
    if (pose_check(rig, p, "ik", NULL, &e))
        fail_msg("%s", e.msg);
}

static void assert_kept(const ArmPose *from, const ArmPose *out)
{
    assert_float_near(out->deg[ARM_LOWER].y, from->deg[ARM_LOWER].y, 0.0);
    assert_float_near(out->deg[ARM_LOWER].z, from->deg[ARM_LOWER].z, 0.0);
    assert_float_near(out->deg[ARM_HAND].x, from->deg[ARM_HAND].x, 0.0);
    assert_float_near(out->deg[ARM_HAND].y, from->deg[ARM_HAND].y, 0.0);
    assert_float_near(out->deg[ARM_HAND].z, from->deg[ARM_HAND].z, 0.0);
}

static void test_tip_is_the_blade_tip(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmRot rot;
    pose_to_rot(&rig.guard, &rot);
    Vec3 base, tip;
    swing_blade_at(&rig, NULL, &rot, &rot, INTERP_SLERP, 0.0f, &base, &tip);
    Vec3 got = ed_ik_tip(&rig, &rig.guard);
    assert_vec3_near(got, tip.x, tip.y, tip.z, 1e-6);
}

static void test_reaches_from_nearby(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng rng;
    test_rng_seed(&rng, 2024);
    float worst = 0.0f;
    for (int i = 0; i < 200; i++) {
        ArmPose goal = test_rng_pose(&rng, &rig);
        Vec3 target = ed_ik_tip(&rig, &goal);
        ArmPose from = goal;
        from.deg[ARM_UPPER].x += test_rng_float(&rng, -25.0f, 25.0f);
        from.deg[ARM_UPPER].z += test_rng_float(&rng, -25.0f, 25.0f);
        from.deg[ARM_LOWER].x += test_rng_float(&rng, -25.0f, 25.0f);
        pose_clamp(&rig, &from, NULL);
        ArmPose out;
        float err = ed_ik_solve(&rig, &from, target, &out);
        assert_within_limits(&rig, &out);
        assert_kept(&from, &out);
        /* the error it reports is the truth */
        assert_float_near(err, vec3_distance(ed_ik_tip(&rig, &out), target), 1e-5);
        if (err > worst)
            worst = err;
    }
    printf("test_ik: from nearby, the worst of 200 is %.3g mm\n", (double)worst * 1000.0);
    assert_true(worst <= 0.001f);
}

static void test_reaches_from_rest(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng rng;
    test_rng_seed(&rng, 7);
    int reached = 0, n = 300;
    for (int i = 0; i < n; i++) {
        ArmPose goal = test_rng_pose(&rng, &rig);
        /* the hand and the forearm's twist as the rest pose has them, so the
         * target is one IK can reach from rest */
        goal.deg[ARM_LOWER].y = rig.rest.deg[ARM_LOWER].y;
        goal.deg[ARM_HAND] = rig.rest.deg[ARM_HAND];
        Vec3 target = ed_ik_tip(&rig, &goal);
        ArmPose out;
        float err = ed_ik_solve(&rig, &rig.rest, target, &out);
        assert_within_limits(&rig, &out);
        assert_kept(&rig.rest, &out);
        reached += err <= 0.001f;
    }
    printf("test_ik: from rest, %d of %d reachable targets reached within 1 mm\n", reached, n);
    assert_true(reached >= n * 95 / 100);
}

static void test_out_of_reach(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    /* the farthest the tip gets from the shoulder over every elbow angle */
    float reach = 0.0f;
    for (float a = rig.bone[ARM_LOWER].min_deg[0]; a <= rig.bone[ARM_LOWER].max_deg[0];
         a += 0.25f) {
        ArmPose p = rig.rest;
        p.deg[ARM_UPPER] = vec3_make(0, 0, 0);
        p.deg[ARM_LOWER].x = a;
        float d = vec3_distance(ed_ik_tip(&rig, &p), rig.shoulder);
        if (d > reach)
            reach = d;
    }
    Vec3 targets[2] = {vec3_add(rig.shoulder, vec3_make(0.0f, 0.3f, -3.0f)),
                       vec3_add(rig.shoulder, vec3_make(2.5f, 0.5f, -0.5f))};
    for (int i = 0; i < 2; i++) {
        ArmPose out;
        float err = ed_ik_solve(&rig, &rig.rest, targets[i], &out);
        assert_within_limits(&rig, &out);
        float dist = vec3_distance(targets[i], rig.shoulder);
        assert_true(err >= dist - reach - 1e-3f);
        assert_true(err <= dist - reach + 0.01f);
        Vec3 want = vec3_normalize(vec3_sub(targets[i], rig.shoulder));
        Vec3 got = vec3_normalize(vec3_sub(ed_ik_tip(&rig, &out), rig.shoulder));
        assert_true(vec3_dot(want, got) > cosf(3.0f * 3.14159265f / 180.0f));
    }
    /* behind the back, where the limits forbid the arm: still within them,
     * and no farther off than where it started */
    Vec3 behind = vec3_make(-0.6f, 0.9f, 0.8f);
    ArmPose out;
    float err = ed_ik_solve(&rig, &rig.rest, behind, &out);
    assert_within_limits(&rig, &out);
    assert_true(err <= vec3_distance(ed_ik_tip(&rig, &rig.rest), behind));
}

static void test_already_there(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmPose out;
    float err = ed_ik_solve(&rig, &rig.guard, ed_ik_tip(&rig, &rig.guard), &out);
    assert_float_near(err, 0.0, 1e-5);
    for (int b = 0; b < ARM_BONES; b++) {
        assert_float_near(out.deg[b].x, rig.guard.deg[b].x, 1e-3);
        assert_float_near(out.deg[b].y, rig.guard.deg[b].y, 1e-3);
        assert_float_near(out.deg[b].z, rig.guard.deg[b].z, 1e-3);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tip_is_the_blade_tip), cmocka_unit_test(test_reaches_from_nearby),
        cmocka_unit_test(test_reaches_from_rest),    cmocka_unit_test(test_out_of_reach),
        cmocka_unit_test(test_already_there),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
