/* ed_swing: the swing's timing and sampling for the editor (see ed_swing.h),
 * the simulation's motions (swing.h) seen through time. */
#include "editor/ed_swing.h"

#include "sim/swing.h"

#include <math.h>

float ed_swing_active_s(const AttackStats *st)
{
    return (float)st->active_ticks / (float)RULES_TICK_HZ;
}

float ed_swing_param(float t_s, float duration_s)
{
    if (!(duration_s > 0.0f))
        return 1.0f;
    float s = t_s / duration_s;
    return s > 0.0f ? (s < 1.0f ? s : 1.0f) : 0.0f;
}

int ed_swing_substep_at(float t_s)
{
    float n = floorf(t_s * (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS));
    if (!(n > 0.0f))
        return 0;
    return n < (float)(RULES_MOVE_MAX_TICKS * RULES_SWING_SUBSTEPS)
               ? (int)n
               : RULES_MOVE_MAX_TICKS * RULES_SWING_SUBSTEPS;
}

/* The active window of a under mode, as the simulation sets it up. */
static void ed_swing_strike(const Rig *rig, const Attack *a, Interp mode, ArmRot *start,
                            ArmRot *end, SwingProfile *p)
{
    pose_to_rot(&a->start, start);
    pose_to_rot(&a->end, end);
    swing_profile(rig, start, end, mode, SWING_STRIKE, RULES_ACTIVE_MIN_TICKS,
                  RULES_ACTIVE_MAX_TICKS, p);
}

void ed_swing_sample(const Rig *rig, const Attack *a, Interp interp, const AttackStats *st,
                     EdSwing *out)
{
    (void)st;
    ArmRot start, end;
    SwingProfile p;
    ed_swing_strike(rig, a, interp, &start, &end, &p);
    SwingSample samples[ED_SWING_MAX_SAMPLES];
    int n = swing_sample(rig, &start, &end, interp, &p, samples, ED_SWING_MAX_SAMPLES);
    float dt = 1.0f / (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS);
    out->count = n;
    out->peak_speed_mps = 0.0f;
    out->peak_index = 0;
    for (int k = 0; k < n; k++) {
        EdSwingSample *q = &out->sample[k];
        q->s = samples[k].s;
        q->time_s = (float)samples[k].substep * dt;
        q->base = samples[k].base;
        q->tip = samples[k].tip;
        q->speed_mps = samples[k].tip_speed_mps;
        if (q->speed_mps > out->peak_speed_mps) {
            out->peak_speed_mps = q->speed_mps;
            out->peak_index = k;
        }
    }
    /* The contact is the fight's: the attack played against the dummy. */
    Attack played = *a;
    played.interp = interp;
    AttackStats stats;
    int k = attack_contact_sample(rig, &played, NULL, &stats);
    out->contact_index = k >= 0 && k < n ? k : -1;
    out->contact_zone = out->contact_index >= 0 ? stats.contact_zone : -1;
}

void ed_swing_ghost_params(int n, float *s)
{
    if (n > ED_SWING_MAX_GHOSTS)
        n = ED_SWING_MAX_GHOSTS;
    for (int k = 1; k <= n; k++)
        s[k - 1] = (float)k / (float)(n + 1);
}

float ed_swing_move_s(const AttackStats *st)
{
    return (float)(st->startup_ticks + st->active_ticks + st->recovery_ticks) /
           (float)RULES_TICK_HZ;
}

EdPhase ed_swing_move_at(const Rig *rig, const Attack *a, const ArmPose *from,
                         const AttackStats *st, float t_s, ArmRot *pose, float *s_out)
{
    ArmRot rest, begin, start, end;
    SwingProfile p;
    pose_to_rot(&rig->rest, &rest);
    float hz = (float)RULES_TICK_HZ;
    float startup = (float)st->startup_ticks / hz, active = ed_swing_active_s(st);
    float recovery = (float)st->recovery_ticks / hz;
    float s;
    EdPhase phase;
    ed_swing_strike(rig, a, a->interp, &start, &end, &p);
    if (t_s < startup) {
        /* as match.c starts an attack: from where the arm is, slerp, a move */
        phase = ED_PHASE_STARTUP;
        pose_to_rot(from ? from : &rig->rest, &begin);
        swing_profile(rig, &begin, &start, INTERP_SLERP, SWING_MOVE, RULES_STARTUP_MIN_TICKS,
                      RULES_STARTUP_MAX_TICKS, &p);
        swing_pose(&begin, &start, INTERP_SLERP, &p, ed_swing_substep_at(t_s), pose);
        s = 0.0f;
    } else if (t_s < startup + active) {
        phase = ED_PHASE_ACTIVE;
        int n = ed_swing_substep_at(t_s - startup);
        s = swing_s(&p, n);
        swing_pose(&start, &end, a->interp, &p, n, pose);
    } else if (t_s < startup + active + recovery) {
        /* and back to rest in at least the recovery's ticks */
        phase = ED_PHASE_RECOVERY;
        swing_profile(rig, &end, &rest, INTERP_SLERP, SWING_MOVE, st->recovery_ticks,
                      RULES_MOVE_MAX_TICKS, &p);
        swing_pose(&end, &rest, INTERP_SLERP, &p, ed_swing_substep_at(t_s - startup - active),
                   pose);
        s = 1.0f;
    } else {
        phase = ED_PHASE_DONE;
        *pose = rest;
        s = 1.0f;
    }
    if (s_out)
        *s_out = s;
    return phase;
}
