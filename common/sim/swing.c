/* swing: motion profiles, poses along them, and where the blade goes (see
 * swing.h). */
#include "sim/swing.h"

#include "sim/rules.h"

#include <math.h>

#define SWING_SUBSTEP_S (1.0f / (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS))
#define SWING_DEG_PER_RAD (180.0f / 3.14159265f)

/* How many times its travel a joint's angular speed reaches at its fastest:
 * 1 for slerp (uniform), 2 tan(psi / 2) / psi for nlerp along the chord, psi
 * the angle between the unit quaternions (half the joint's turn). */
static float swing_peak_factor(Quat a, Quat b, float turn, Interp mode)
{
    float psi = 0.5f * turn;
    if (mode != INTERP_NLERP || psi < 1e-3f)
        return 1.0f;
    float d = fabsf(quat_dot(a, b));
    d = d > 1.0f ? 1.0f : d;
    float tan_half = sqrtf((1.0f - d) / (1.0f + d));
    float k = 2.0f * tan_half / psi;
    return k > 1.0f ? k : 1.0f;
}

/* The natural length in sub-steps of a profile with these limits. */
static float swing_natural(SwingKind kind, float accel, float top)
{
    float t1 = top / accel; /* sub-steps to reach the top speed */
    if (kind == SWING_STRIKE) {
        if (0.5f * top * t1 >= 1.0f)
            return sqrtf(2.0f / accel);
        return t1 + (1.0f - 0.5f * top * t1) / top;
    }
    if (top * t1 >= 1.0f)
        return 2.0f * sqrtf(1.0f / accel);
    return 2.0f * t1 + (1.0f - top * t1) / top;
}

void swing_profile(const Rig *rig, const ArmRot *a, const ArmRot *b, Interp mode, SwingKind kind,
                   int min_ticks, int max_ticks, SwingProfile *out)
{
    /* The busiest joint sets both limits of s: travel (degrees, at nlerp's
     * peak) over its top speed and over its acceleration. */
    float speed = 0.0f, accel = 0.0f; /* the largest travel / limit, per s and per s^2 */
    for (int j = 0; j < ARM_BONES; j++) {
        float turn = quat_angle_between(a->q[j], b->q[j]);
        float travel = turn * SWING_DEG_PER_RAD * swing_peak_factor(a->q[j], b->q[j], turn, mode);
        float sv = travel / rig->bone[j].top_speed_dps;
        float sa = travel / rig->bone[j].accel_dps2;
        speed = sv > speed ? sv : speed;
        accel = sa > accel ? sa : accel;
    }
    out->kind = (int32_t)kind;
    if (!(speed > 1e-9f) || !(accel > 1e-12f)) {
        /* No travel: the motion is already at its end. */
        out->ticks = min_ticks;
        out->accel = 0.0f;
        out->top = 0.0f;
        out->natural = 0.0f;
        return;
    }
    out->top = SWING_SUBSTEP_S / speed;
    out->accel = SWING_SUBSTEP_S * SWING_SUBSTEP_S / accel;
    out->natural = swing_natural(kind, out->accel, out->top);
    /* The small allowance keeps a motion of exactly n ticks from rounding up
     * to n + 1 through float noise. */
    int n = (int)ceilf(out->natural / (float)RULES_SWING_SUBSTEPS - 1e-3f);
    out->ticks = n < min_ticks ? min_ticks : (n > max_ticks ? max_ticks : n);
}

float swing_s(const SwingProfile *p, int substep)
{
    int total = p->ticks * RULES_SWING_SUBSTEPS;
    if (substep >= total || !(p->accel > 0.0f))
        return 1.0f; /* the end, or no travel at all */
    if (substep <= 0)
        return 0.0f;
    /* Natural time: a motion slowed (or, at its maximum, hurried) to fill
     * whole ticks runs its curve at natural / total. */
    float tau = (float)substep * (p->natural / (float)total);
    float a = p->accel, v = p->top, t1 = v / a, s;
    if (p->kind == SWING_STRIKE) {
        s = tau < t1 ? 0.5f * a * tau * tau : 0.5f * v * t1 + v * (tau - t1);
    } else {
        float T = p->natural, half = 0.5f * T;
        float ramp = t1 < half ? t1 : half;
        float left = T - tau;
        if (tau < ramp)
            s = 0.5f * a * tau * tau;
        else if (left < ramp)
            s = 1.0f - 0.5f * a * left * left;
        else
            s = 0.5f * a * ramp * ramp + v * (tau - ramp);
    }
    return s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
}

void swing_pose(const ArmRot *a, const ArmRot *b, Interp mode, const SwingProfile *p, int substep,
                ArmRot *out)
{
    if (substep >= p->ticks * RULES_SWING_SUBSTEPS) {
        *out = *b;
        return;
    }
    pose_blend(a, b, swing_s(p, substep), mode, out);
}

float swing_natural_s(const SwingProfile *p)
{
    return p->natural * SWING_SUBSTEP_S;
}

int swing_sample(const Rig *rig, const ArmRot *a, const ArmRot *b, Interp mode,
                 const SwingProfile *p, SwingSample *out, int max)
{
    int total = p->ticks * RULES_SWING_SUBSTEPS, count = 0;
    for (int n = 0; n <= total && count < max; n++) {
        ArmRot pose;
        swing_pose(a, b, mode, p, n, &pose);
        RigArm arm;
        rig_arm(rig, &pose, &arm);
        SwingSample *smp = &out[count];
        smp->substep = n;
        smp->s = swing_s(p, n);
        smp->base = arm.blade_base;
        smp->tip = arm.blade_tip;
        smp->tip_speed_mps =
            count ? vec3_distance(arm.blade_tip, out[count - 1].tip) / SWING_SUBSTEP_S : 0.0f;
        count++;
    }
    return count;
}

void swing_blade_at(const Rig *rig, const Mat4 *body, const ArmRot *a, const ArmRot *b, Interp mode,
                    float t, Vec3 *base, Vec3 *tip)
{
    ArmRot p;
    Mat4 world[RIG_NODES];
    pose_blend(a, b, t, mode, &p);
    rig_world(rig, body, &p, world);
    rig_blade(rig, world, base, tip);
}

Mat4 swing_opponent_body(float distance)
{
    Mat4 turn = mat4_from_quat(quat_make(0.0f, 1.0f, 0.0f, 0.0f)); /* half a turn about Y */
    Mat4 place = mat4_translation(vec3_make(0.0f, 0.0f, -distance));
    return mat4_mul(&place, &turn);
}
