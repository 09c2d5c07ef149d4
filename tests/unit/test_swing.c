/* test_swing: the motion profiles. Joints never pass their top speed or
 * acceleration (measured from sampled poses), a strike only speeds up and a
 * move stops at its end, timing worked out by hand, the bounds, and the
 * sampler the editor plots. */
#include "test_util.h"

#include "sim/rules.h"
#include "sim/swing.h"

#define DT (1.0 / (RULES_TICK_HZ * RULES_SWING_SUBSTEPS))
#define DEG (180.0 / 3.14159265358979)

/* Samples every sub-step and checks each joint's speed (and, for slerp, whose
 * speed is uniform in s, its acceleration) against the rig's limits. */
static void check_limits(const Rig *rig, const ArmRot *a, const ArmRot *b, Interp mode,
                         const SwingProfile *p)
{
    int total = p->ticks * RULES_SWING_SUBSTEPS;
    double prev_w[ARM_BONES] = {0, 0, 0};
    ArmRot prev = *a;
    for (int n = 1; n <= total; n++) {
        ArmRot cur;
        swing_pose(a, b, mode, p, n, &cur);
        for (int j = 0; j < ARM_BONES; j++) {
            double w = quat_angle_between(prev.q[j], cur.q[j]) * DEG / DT;
            if (w > rig->bone[j].top_speed_dps * 1.01 + 1.0)
                fail_msg("bone %d at sub-step %d of %d turns %.1f deg/s, top %.1f", j, n, total, w,
                         (double)rig->bone[j].top_speed_dps);
            /* The last step of a motion held at its maximum may jump. */
            if (mode == INTERP_SLERP && n > 1 && n < total) {
                double acc = fabs(w - prev_w[j]) / DT;
                if (acc > rig->bone[j].accel_dps2 * 1.02 + 2000.0)
                    fail_msg("bone %d at sub-step %d accelerates %.0f deg/s^2, limit %.0f", j, n,
                             acc, (double)rig->bone[j].accel_dps2);
            }
            prev_w[j] = w;
        }
        prev = cur;
    }
}

static void test_limits_hold(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng r;
    test_rng_seed(&r, 91);
    for (int i = 0; i < 300; i++) {
        ArmPose pa = test_rng_pose(&r, &rig), pb = test_rng_pose(&r, &rig);
        ArmRot a, b;
        pose_to_rot(&pa, &a);
        pose_to_rot(&pb, &b);
        Interp mode = (i & 1) ? INTERP_NLERP : INTERP_SLERP;
        for (int kind = SWING_STRIKE; kind <= SWING_MOVE; kind++) {
            SwingProfile p;
            swing_profile(&rig, &a, &b, mode, (SwingKind)kind, 1, 200, &p);
            assert_true(p.ticks >= 1 && p.ticks < 200);
            check_limits(&rig, &a, &b, mode, &p);
            /* The bounds slow a motion down, never speed it up. */
            SwingProfile slow;
            swing_profile(&rig, &a, &b, mode, (SwingKind)kind, p.ticks + 5, 200, &slow);
            assert_int_equal(slow.ticks, p.ticks + 5);
            check_limits(&rig, &a, &b, mode, &slow);
        }
    }
}

static void test_shapes(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng r;
    test_rng_seed(&r, 92);
    for (int i = 0; i < 200; i++) {
        ArmPose pa = test_rng_pose(&r, &rig), pb = test_rng_pose(&r, &rig);
        ArmRot a, b;
        pose_to_rot(&pa, &a);
        pose_to_rot(&pb, &b);
        SwingProfile strike, move;
        swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 1, 200, &strike);
        swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_MOVE, 1, 200, &move);
        /* Braking takes time: a move is never shorter than a strike. */
        assert_true(move.ticks >= strike.ticks);
        int ns = strike.ticks * RULES_SWING_SUBSTEPS, nm = move.ticks * RULES_SWING_SUBSTEPS;
        assert_float_near(swing_s(&strike, 0), 0.0, 0);
        assert_float_near(swing_s(&strike, ns), 1.0, 0);
        assert_float_near(swing_s(&move, nm), 1.0, 0);
        assert_float_near(swing_s(&move, nm + 7), 1.0, 0);
        ArmRot end;
        swing_pose(&a, &b, INTERP_SLERP, &strike, ns, &end);
        assert_memory_equal(&end, &b, sizeof b);
        /* A strike starts from rest and never slows down; ds grows. */
        float last = 0.0f;
        for (int n = 1; n <= ns; n++) {
            float ds = swing_s(&strike, n) - swing_s(&strike, n - 1);
            assert_true(ds >= last - 1e-6f);
            last = ds;
        }
        assert_true(swing_s(&strike, 1) < 0.01f);
        /* A move starts and ends at rest, symmetric about its middle. */
        float first = swing_s(&move, 1), final = 1.0f - swing_s(&move, nm - 1);
        assert_true(first < 0.01f && final < 0.01f);
        assert_float_near(first, final, 1e-4);
        for (int n = 0; n < nm; n++)
            assert_true(swing_s(&move, n + 1) >= swing_s(&move, n));
    }
}

static void pose_upper(ArmPose *p, float ux)
{
    memset(p, 0, sizeof *p);
    p->deg[ARM_UPPER] = vec3_make(ux, 0, 0);
}

static void test_by_hand(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    /* The shoulder alone, 90 degrees at 720 deg/s and 3600 deg/s^2: 0.2 s to
     * top speed over 72 degrees, then 18 degrees at top speed (0.025 s); a
     * move's two ramps would need 144 degrees, so it accelerates over 45 and
     * brakes over 45: 2 sqrt(90 / 3600) = 0.316 s. */
    ArmPose p0, p1;
    pose_upper(&p0, 0.0f);
    pose_upper(&p1, 90.0f);
    ArmRot a, b;
    pose_to_rot(&p0, &a);
    pose_to_rot(&p1, &b);
    assert_float_near(rig.bone[ARM_UPPER].top_speed_dps, 720, 0);
    assert_float_near(rig.bone[ARM_UPPER].accel_dps2, 3600, 0);
    SwingProfile s, m;
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 1, 100, &s);
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_MOVE, 1, 100, &m);
    assert_float_near(swing_natural_s(&s), 0.225, 1e-5);
    assert_int_equal(s.ticks, 14); /* 13.5 ticks, rounded up */
    assert_float_near(swing_natural_s(&m), 0.31623, 1e-4);
    assert_int_equal(m.ticks, 19);
    /* Its end speed is the top speed, stretched to whole ticks. */
    int n = s.ticks * RULES_SWING_SUBSTEPS;
    double w = (swing_s(&s, n) - swing_s(&s, n - 1)) * 90.0 / DT;
    assert_float_near(w, 720.0 * 0.225 / (14.0 / 60.0), 3.0);
    /* Half the travel in accelerating: 45 degrees never reaches the top
     * speed, sqrt(2 * 45 / 3600) = 0.158 s. */
    pose_upper(&p1, 45.0f);
    pose_to_rot(&p1, &b);
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 1, 100, &s);
    assert_float_near(swing_natural_s(&s), 0.15811, 1e-4);
    /* The bounds: held to the minimum, and to the maximum. */
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 20, 100, &s);
    assert_int_equal(s.ticks, 20);
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 1, 5, &s);
    assert_int_equal(s.ticks, 5);
    assert_float_near(swing_s(&s, 5 * RULES_SWING_SUBSTEPS), 1.0, 0);
    /* No travel: at the end from the start, min ticks long. */
    swing_profile(&rig, &a, &a, INTERP_NLERP, SWING_MOVE, 3, 30, &s);
    assert_int_equal(s.ticks, 3);
    assert_float_near(swing_s(&s, 1), 1.0, 0);
    /* nlerp at half a turn peaks at 4/pi of slerp's speed mid-way: the same
     * turn takes longer. */
    pose_upper(&p1, 170.0f);
    pose_to_rot(&p1, &b);
    SwingProfile sl, nl;
    swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_MOVE, 1, 100, &sl);
    swing_profile(&rig, &a, &b, INTERP_NLERP, SWING_MOVE, 1, 100, &nl);
    assert_true(swing_natural_s(&nl) > swing_natural_s(&sl) * 1.05f);
}

/* A longer strike builds more tip speed: the same direction of swing, more
 * travel, a faster tip at the end. */
static void test_speed_grows_with_travel(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmPose p0, p1;
    ArmRot a, b;
    pose_upper(&p0, 160.0f);
    pose_to_rot(&p0, &a);
    float last = 0.0f;
    for (int travel = 10; travel <= 180; travel += 10) {
        pose_upper(&p1, 160.0f - (float)travel);
        pose_to_rot(&p1, &b);
        SwingProfile p;
        swing_profile(&rig, &a, &b, INTERP_SLERP, SWING_STRIKE, 1, 100, &p);
        SwingSample smp[SWING_MAX_SAMPLES];
        int count = swing_sample(&rig, &a, &b, INTERP_SLERP, &p, smp, SWING_MAX_SAMPLES);
        assert_int_equal(count, p.ticks * RULES_SWING_SUBSTEPS + 1);
        assert_float_near(smp[0].tip_speed_mps, 0.0, 0);
        assert_float_near(smp[0].s, 0.0, 0);
        assert_float_near(smp[count - 1].s, 1.0, 0);
        float end = smp[count - 1].tip_speed_mps;
        assert_true(end >= last - 0.2f);
        last = end;
        /* Every sample is the rig's arm at that s, and the speed is the
         * distance between samples. */
        for (int k = 1; k < count; k++) {
            ArmRot pose;
            pose_blend(&a, &b, smp[k].s, INTERP_SLERP, &pose);
            RigArm arm;
            rig_arm(&rig, &pose, &arm);
            if (k < count - 1)
                assert_memory_equal(&arm.blade_tip, &smp[k].tip, sizeof(Vec3));
            assert_float_near(smp[k].tip_speed_mps, vec3_distance(smp[k].tip, smp[k - 1].tip) / DT,
                              1e-3);
        }
    }
    /* Half a turn of the shoulder reaches its top speed: 720 deg/s (12.6
     * rad/s) with the tip about 1.04 m from the shoulder's axis. */
    assert_float_near(last, 12.57 * 1.04, 0.3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limits_hold),
        cmocka_unit_test(test_shapes),
        cmocka_unit_test(test_by_hand),
        cmocka_unit_test(test_speed_grows_with_travel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
