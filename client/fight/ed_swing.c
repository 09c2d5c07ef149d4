/* ed_swing: the swing's timing and sampling for the editor (see ed_swing.h). */
#include "ed_swing.h"

#include "swing.h"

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

float ed_swing_s_at(const AttackStats *st, float t_s)
{
    return ed_swing_param(t_s, ed_swing_active_s(st));
}

void ed_swing_sample(const Rig *rig, const Attack *a, Interp interp, const AttackStats *st,
                     EdSwing *out)
{
    ArmRot start, end, opp_rest;
    pose_to_rot(&a->start, &start);
    pose_to_rot(&a->end, &end);
    pose_to_rot(&rig->rest, &opp_rest);
    Mat4 opp_body = swing_opponent_body(RULES_STANDARD_DISTANCE_M);
    Capsule hurt[HURT_COUNT];
    rig_hurt_capsules(rig, &opp_body, &opp_rest, hurt);
    int steps = st->active_ticks * RULES_SWING_SUBSTEPS;
    if (steps < 1)
        steps = 1;
    if (steps > ED_SWING_MAX_SAMPLES - 1)
        steps = ED_SWING_MAX_SAMPLES - 1;
    float dt = 1.0f / (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS);
    out->count = steps + 1;
    out->peak_speed_mps = 0.0f;
    out->peak_index = 0;
    out->contact_index = -1;
    out->contact_zone = -1;
    for (int k = 0; k <= steps; k++) {
        EdSwingSample *p = &out->sample[k];
        p->time_s = (float)k * dt;
        p->s = ed_swing_s_at(st, p->time_s);
        swing_blade_at(rig, NULL, &start, &end, interp, p->s, &p->base, &p->tip);
        p->speed_mps = k ? vec3_distance(p->tip, out->sample[k - 1].tip) / dt : 0.0f;
        if (p->speed_mps > out->peak_speed_mps) {
            out->peak_speed_mps = p->speed_mps;
            out->peak_index = k;
        }
        for (int z = 0; k > 0 && out->contact_zone < 0 && z < HURT_COUNT; z++) {
            if (hit_segment_capsule(p->base, p->tip, &hurt[z]) ||
                hit_segment_capsule(out->sample[k - 1].tip, p->tip, &hurt[z])) {
                out->contact_index = k;
                out->contact_zone = z;
            }
        }
    }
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
    pose_to_rot(&rig->rest, &rest);
    pose_to_rot(from ? from : &rig->rest, &begin);
    pose_to_rot(&a->start, &start);
    pose_to_rot(&a->end, &end);
    float hz = (float)RULES_TICK_HZ;
    float startup = (float)st->startup_ticks / hz, active = ed_swing_active_s(st);
    float recovery = (float)st->recovery_ticks / hz;
    float s;
    EdPhase phase;
    if (t_s < startup) {
        phase = ED_PHASE_STARTUP;
        pose_blend(&begin, &start, ed_swing_param(t_s, startup), a->interp, pose);
        s = 0.0f;
    } else if (t_s < startup + active) {
        phase = ED_PHASE_ACTIVE;
        s = ed_swing_s_at(st, t_s - startup);
        pose_blend(&start, &end, s, a->interp, pose);
    } else if (t_s < startup + active + recovery) {
        phase = ED_PHASE_RECOVERY;
        pose_blend(&end, &rest, ed_swing_param(t_s - startup - active, recovery), a->interp, pose);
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
