/* test_edswing: the editor's view of a swing in time (ed_swing) and of a
 * chain (ed_chain), held against common/'s attack_stats for every stock
 * attack: the sampled peak tip speed and the first contact are the stats',
 * s runs with time over the active window as the simulation runs it (slow
 * first: the joints accelerate), a played move passes through its three
 * phases at the stats' tick counts, and a chain's links come out of the
 * previous end pose. */
#include "test_util.h"

#include "editor/ed_chain.h"
#include "editor/ed_swing.h"
#include "sim/swing.h"

static const char *const stock[] = {"overhead_cleave.json", "horizontal_slash.json",
                                    "rising_cut.json", "thrust.json", "mocap_jab.json"};
#define STOCK_COUNT (int)(sizeof stock / sizeof stock[0])

static void test_samples_match_the_stats(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    static EdSwing sw;
    for (int i = 0; i < STOCK_COUNT; i++) {
        Attack a;
        AttackStats st;
        test_load_stock(&rig, stock[i], &a);
        attack_stats(&rig, &a, NULL, &st);
        ed_swing_sample(&rig, &a, a.interp, &st, &sw);
        assert_int_equal(sw.count, st.active_ticks * RULES_SWING_SUBSTEPS + 1);
        assert_float_near(sw.sample[0].s, 0.0, 0.0);
        assert_float_near(sw.sample[sw.count - 1].s, 1.0, 1e-6);
        for (int k = 1; k < sw.count; k++)
            assert_true(sw.sample[k].s >= sw.sample[k - 1].s);
        /* it accelerates: the first sub-step is slower than the peak */
        assert_true(sw.sample[1].speed_mps < 0.5f * sw.peak_speed_mps);
        assert_float_near(sw.peak_speed_mps, st.peak_tip_speed_mps, 1e-3 * st.peak_tip_speed_mps);
        if (st.contact_zone < 0) {
            assert_int_equal(sw.contact_index, -1);
        } else {
            assert_int_equal(sw.contact_zone, st.contact_zone);
            assert_int_equal((sw.contact_index - 1) / RULES_SWING_SUBSTEPS, st.contact_tick);
            assert_float_near(sw.sample[sw.contact_index].speed_mps, st.contact_speed_mps,
                              1e-3 * st.contact_speed_mps);
        }
        /* the far end of the tip's path is the reach */
        float reach = 0.0f;
        for (int k = 0; k < sw.count; k++) {
            float d = vec3_distance(sw.sample[k].tip, rig.shoulder);
            reach = d > reach ? d : reach;
        }
        assert_float_near(reach, st.reach_m, 1e-4);
    }
}

static void test_s_runs_with_time(void **state)
{
    (void)state;
    AttackStats st;
    memset(&st, 0, sizeof st);
    st.active_ticks = 12;
    float d = ed_swing_active_s(&st);
    assert_float_near(d, 0.2, 1e-7);
    assert_float_near(ed_swing_param(0.0f, d), 0.0, 0.0);
    assert_float_near(ed_swing_param(0.05f, d), 0.25, 1e-6);
    assert_float_near(ed_swing_param(0.2f, d), 1.0, 1e-6);
    assert_float_near(ed_swing_param(-1.0f, d), 0.0, 0.0);
    assert_float_near(ed_swing_param(9.0f, d), 1.0, 0.0);
    assert_float_near(ed_swing_param(0.5f, 0.0f), 1.0, 0.0);
    /* sub-steps: RULES_SWING_SUBSTEPS a tick, rounded down, never negative */
    assert_int_equal(ed_swing_substep_at(0.0f), 0);
    assert_int_equal(ed_swing_substep_at(-1.0f), 0);
    assert_int_equal(ed_swing_substep_at(NAN), 0);
    assert_int_equal(ed_swing_substep_at(1.5f / (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS)), 1);
    assert_int_equal(ed_swing_substep_at(1.0f), RULES_TICK_HZ * RULES_SWING_SUBSTEPS);
    assert_int_equal(ed_swing_substep_at(1e9f), RULES_MOVE_MAX_TICKS * RULES_SWING_SUBSTEPS);
    assert_float_near(ed_swing_param(NAN, 1.0f), 0.0, 0.0);
    float s[ED_SWING_MAX_GHOSTS];
    ed_swing_ghost_params(3, s);
    assert_float_near(s[0], 0.25, 0.0);
    assert_float_near(s[1], 0.5, 0.0);
    assert_float_near(s[2], 0.75, 0.0);
}

static void test_play_phases(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    AttackStats st;
    test_load_stock(&rig, "thrust.json", &a);
    attack_stats(&rig, &a, NULL, &st);
    float hz = (float)RULES_TICK_HZ;
    float startup = (float)st.startup_ticks / hz, active = (float)st.active_ticks / hz;
    float recovery = (float)st.recovery_ticks / hz;
    assert_float_near(ed_swing_move_s(&st), startup + active + recovery, 1e-6);
    ArmRot pose, want;
    float s;
    assert_int_equal(ed_swing_move_at(&rig, &a, NULL, &st, 0.0f, &pose, &s), ED_PHASE_STARTUP);
    pose_to_rot(&rig.rest, &want);
    for (int b = 0; b < ARM_BONES; b++)
        assert_true(test_quat_diff(pose.q[b], want.q[b]) < 1e-6f);
    assert_int_equal(ed_swing_move_at(&rig, &a, NULL, &st, startup + 0.5f * active, &pose, &s),
                     ED_PHASE_ACTIVE);
    /* half-way through in time is less than half-way in s: the strike
     * accelerates, as in the fight */
    ArmRot start, end;
    pose_to_rot(&a.start, &start);
    pose_to_rot(&a.end, &end);
    SwingProfile p;
    swing_profile(&rig, &start, &end, a.interp, SWING_STRIKE, RULES_ACTIVE_MIN_TICKS,
                  RULES_ACTIVE_MAX_TICKS, &p);
    assert_int_equal(p.ticks, st.active_ticks);
    int half = ed_swing_substep_at(0.5f * active);
    assert_float_near(s, swing_s(&p, half), 0.0);
    assert_true(s > 0.0f && s < 0.5f);
    pose_blend(&start, &end, s, a.interp, &want);
    for (int b = 0; b < ARM_BONES; b++)
        assert_true(test_quat_diff(pose.q[b], want.q[b]) < 1e-6f);
    /* the window's last instant is (nearly) the end key; startup's last is
     * (nearly) the start key */
    assert_int_equal(ed_swing_move_at(&rig, &a, NULL, &st, startup + active - 1e-4f, &pose, &s),
                     ED_PHASE_ACTIVE);
    assert_true(s > 0.95f);
    assert_int_equal(ed_swing_move_at(&rig, &a, NULL, &st, startup - 1e-4f, &pose, &s),
                     ED_PHASE_STARTUP);
    for (int b = 0; b < ARM_BONES; b++)
        assert_true(test_quat_diff(pose.q[b], start.q[b]) < 0.05f);
    assert_int_equal(
        ed_swing_move_at(&rig, &a, NULL, &st, startup + active + 0.5f * recovery, &pose, &s),
        ED_PHASE_RECOVERY);
    assert_int_equal(ed_swing_move_at(&rig, &a, NULL, &st, 10.0f, &pose, &s), ED_PHASE_DONE);
}

static void test_chain(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    EdChain c;
    memset(&c, 0, sizeof c);
    Err e;
    for (int i = 0; i < ED_CHAIN_MAX; i++) {
        Attack a;
        test_load_stock(&rig, stock[i], &a);
        assert_int_equal(ed_chain_add(&rig, &c, &a, i + 1, &e), 0);
    }
    Attack extra;
    test_load_stock(&rig, stock[4], &extra);
    assert_int_equal(ed_chain_add(&rig, &c, &extra, 0, &e), ERR_LIMIT);
    int total = 0;
    for (int i = 0; i < c.count; i++) {
        AttackStats want;
        attack_stats(&rig, &c.link[i].attack, i ? &c.link[i - 1].attack.end : NULL, &want);
        assert_int_equal(c.link[i].stats.startup_ticks, want.startup_ticks);
        assert_int_equal(c.link[i].stats.active_ticks, want.active_ticks);
        attack_stats(&rig, &c.link[i].attack, NULL, &want);
        assert_int_equal(c.link[i].fresh.startup_ticks, want.startup_ticks);
        assert_int_equal(ed_chain_gain_ticks(&c, i),
                         i ? c.link[i].fresh.startup_ticks - c.link[i].stats.startup_ticks : 0);
        total += c.link[i].stats.startup_ticks + c.link[i].stats.active_ticks;
    }
    total += c.link[c.count - 1].stats.recovery_ticks;
    assert_int_equal(c.total_ticks, total);
    /* moving a link re-derives the startups from the new neighbours */
    assert_int_equal(ed_chain_move(&rig, &c, 0, 1), 0);
    assert_string_equal(c.link[0].attack.name, "Horizontal Slash");
    AttackStats want;
    attack_stats(&rig, &c.link[1].attack, &c.link[0].attack.end, &want);
    assert_int_equal(c.link[1].stats.startup_ticks, want.startup_ticks);
    assert_int_equal(ed_chain_move(&rig, &c, 0, -1), ERR_RANGE);
    assert_int_equal(ed_chain_remove(&rig, &c, 0), 0);
    assert_int_equal(c.count, ED_CHAIN_MAX - 1);
    assert_int_equal(c.link[0].server_id, 1);
    assert_int_equal(ed_chain_remove(&rig, &c, 7), ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_samples_match_the_stats),
        cmocka_unit_test(test_s_runs_with_time),
        cmocka_unit_test(test_play_phases),
        cmocka_unit_test(test_chain),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
