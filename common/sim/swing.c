/* swing: timing and blade path of a swing (see swing.h). */
#include "swing.h"

#include "rules.h"

#include <math.h>

float swing_duration_s(const Rig *rig, const ArmRot *a, const ArmRot *b)
{
    float longest = 0.0f;
    for (int j = 0; j < ARM_BONES; j++) {
        float travel_deg = quat_angle_between(a->q[j], b->q[j]) * (180.0f / 3.14159265f);
        float s = travel_deg / rig->bone[j].top_speed_dps;
        if (s > longest)
            longest = s;
    }
    return longest;
}

int swing_ticks(const Rig *rig, const ArmRot *a, const ArmRot *b, int min_ticks, int max_ticks)
{
    /* The small allowance keeps a travel of exactly n ticks from rounding up to
     * n + 1 through float noise. */
    float ticks = swing_duration_s(rig, a, b) * (float)RULES_TICK_HZ;
    int n = (int)ceilf(ticks - 1e-3f);
    if (n < min_ticks)
        n = min_ticks;
    if (n > max_ticks)
        n = max_ticks;
    return n;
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
