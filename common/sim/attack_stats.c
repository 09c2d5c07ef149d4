/* attack_stats: an attack's stats from the fight itself (see attack_stats.h).
 *
 * The attack is played in a real match: fighter 0 has it in slot 1 and
 * presses it on the first tick, fighter 1 stands idle at rest at the standard
 * distance (the dummy, with health to spare, never attacking; moved further
 * away for attack_stats_at). The timing is
 * the match's, the contact and the damage are the match's hit event; reach
 * and peak tip speed come from the same swing's samples (swing_sample), the
 * sub-steps the match sweeps.
 */
#include "sim/attack_stats.h"

#include "sim/input.h"
#include "sim/match.h"
#include "sim/rules.h"
#include "sim/swing.h"

#include <string.h>

void attack_stats(const Rig *rig, const Attack *a, const ArmPose *from, AttackStats *out)
{
    attack_stats_at(rig, a, from, RULES_STANDARD_DISTANCE_MM, out);
}

/* The stats, and the sample of the first contact (tick * RULES_SWING_SUBSTEPS +
 * sub-step) or -1. */
static int attack_play(const Rig *rig, const Attack *a, const ArmPose *from, int distance_mm,
                       AttackStats *out)
{
    memset(out, 0, sizeof *out);
    out->contact_zone = -1;
    out->contact_tick = -1;
    Loadout loadout[MATCH_FIGHTERS];
    memset(loadout, 0, sizeof loadout);
    loadout[0].count = 1;
    loadout[0].attack[0] = *a;
    const MatchOptions options = {1, RULES_ROUND_MAX_TICKS, RULES_HEALTH_MAX, 0};
    MatchSetup setup;
    if (match_setup(&setup, rig, loadout, &options, NULL))
        return -1; /* an attack that breaks the rules has no stats */
    MatchState st;
    match_start(&setup, &st);
    st.fighter[1].z_mm = st.fighter[0].z_mm - distance_mm;
    if (from) {
        ArmRot pose;
        pose_to_rot(from, &pose);
        match_set_arm(&setup, &st, 0, &pose);
    }
    const MatchAttack *ma = &setup.attack[0][0];
    out->active_ticks = ma->swing.ticks;
    out->recovery_ticks = ma->recovery_ticks;
    int swing_tick = -1, contact_substep = 0;
    const int limit = RULES_STARTUP_MAX_TICKS + RULES_ACTIVE_MAX_TICKS + RULES_RECOVERY_MAX_TICKS;
    for (int t = 0; t < limit; t++) {
        uint8_t input[MATCH_FIGHTERS] = {t == 0 ? INPUT_SLOT1 : 0, 0};
        MatchEvents ev;
        match_step(&setup, &st, input, &ev);
        if (t == 0)
            out->startup_ticks = st.fighter[0].state_ticks;
        for (int i = 0; i < ev.count; i++) {
            const MatchEvent *e = &ev.event[i];
            if (e->fighter != 0)
                continue;
            if (e->kind == MATCH_EV_SWING)
                swing_tick = t + 1; /* the window opens on the next tick */
            if ((e->kind == MATCH_EV_HIT || e->kind == MATCH_EV_GUARDED) && out->contact_zone < 0) {
                out->contact_zone = e->zone;
                out->contact_tick = t - swing_tick;
                out->damage = e->damage;
                contact_substep = e->substep;
            }
        }
        if (t > 0 && st.fighter[0].state == FIGHTER_IDLE)
            break;
    }
    SwingSample samples[RULES_ACTIVE_MAX_TICKS * RULES_SWING_SUBSTEPS + 1];
    int n = swing_sample(rig, &ma->start, &ma->end, a->interp, &ma->swing, samples,
                         (int)(sizeof samples / sizeof samples[0]));
    for (int k = 0; k < n; k++) {
        float reach = vec3_distance(samples[k].tip, rig->shoulder);
        out->reach_m = reach > out->reach_m ? reach : out->reach_m;
        float v = samples[k].tip_speed_mps;
        out->peak_tip_speed_mps = v > out->peak_tip_speed_mps ? v : out->peak_tip_speed_mps;
    }
    if (out->contact_zone < 0)
        return -1;
    int k = out->contact_tick * RULES_SWING_SUBSTEPS + contact_substep;
    if (k >= 0 && k < n)
        out->contact_speed_mps = samples[k].tip_speed_mps;
    return k;
}

void attack_stats_at(const Rig *rig, const Attack *a, const ArmPose *from, int distance_mm,
                     AttackStats *out)
{
    (void)attack_play(rig, a, from, distance_mm, out);
}

int attack_contact_sample(const Rig *rig, const Attack *a, const ArmPose *from, AttackStats *out)
{
    return attack_play(rig, a, from, RULES_STANDARD_DISTANCE_MM, out);
}

int attack_range_mm(const Rig *rig, const Attack *a, const ArmPose *from, int step_mm)
{
    int last = 0;
    step_mm = step_mm > 0 ? step_mm : 1;
    for (int d = RULES_STANDARD_DISTANCE_MM; d <= RULES_MAX_DISTANCE_MM; d += step_mm) {
        AttackStats s;
        attack_stats_at(rig, a, from, d, &s);
        if (s.contact_zone < 0)
            break;
        last = d;
    }
    return last;
}

float attack_width_m(const Rig *rig, const Attack *a)
{
    ArmRot s, e;
    pose_to_rot(&a->start, &s);
    pose_to_rot(&a->end, &e);
    SwingProfile p;
    swing_profile(rig, &s, &e, a->interp, SWING_STRIKE, RULES_ACTIVE_MIN_TICKS,
                  RULES_ACTIVE_MAX_TICKS, &p);
    SwingSample samples[RULES_ACTIVE_MAX_TICKS * RULES_SWING_SUBSTEPS + 1];
    int n = swing_sample(rig, &s, &e, a->interp, &p, samples,
                         (int)(sizeof samples / sizeof samples[0]));
    float lo = samples[0].tip.x, hi = samples[0].tip.x;
    for (int k = 1; k < n; k++) {
        lo = samples[k].tip.x < lo ? samples[k].tip.x : lo;
        hi = samples[k].tip.x > hi ? samples[k].tip.x : hi;
    }
    return hi - lo;
}
