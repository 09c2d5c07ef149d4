/* pose: joint limits, conversions and blending of arm poses (see pose.h). */
#include "sim/pose.h"

#include "sim/rig.h"

#include <math.h>
#include <string.h>

static const char *const pose_bone_names[ARM_BONES] = {"upper_arm", "lower_arm", "hand"};
static const char pose_axis_names[3] = {'x', 'y', 'z'};

const char *pose_bone_name(int bone)
{
    return bone >= 0 && bone < ARM_BONES ? pose_bone_names[bone] : "?";
}

int pose_bone_find(const char *name)
{
    for (int b = 0; b < ARM_BONES; b++)
        if (strcmp(name, pose_bone_names[b]) == 0)
            return b;
    return ERR_NOTFOUND;
}

const char *pose_interp_name(Interp mode)
{
    return mode == INTERP_NLERP ? "nlerp" : "slerp";
}

int pose_interp_find(const char *name, Interp *mode)
{
    if (strcmp(name, "slerp") == 0)
        *mode = INTERP_SLERP;
    else if (strcmp(name, "nlerp") == 0)
        *mode = INTERP_NLERP;
    else
        return ERR_NOTFOUND;
    return ERR_OK;
}

static float pose_axis(Vec3 v, int axis)
{
    return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}

static void pose_set_axis(Vec3 *v, int axis, float value)
{
    if (axis == 0)
        v->x = value;
    else if (axis == 1)
        v->y = value;
    else
        v->z = value;
}

int pose_check(const Rig *rig, const ArmPose *pose, const char *where, int *bad, Err *e)
{
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &rig->bone[b];
        for (int a = 0; a < 3; a++) {
            float v = pose_axis(pose->deg[b], a);
            const char *dot = where && where[0] ? "." : "";
            if (bad)
                *bad = b * 3 + a;
            if (!isfinite(v))
                return err_set(e, ERR_RANGE, "%s%s%s.%c is not a finite number", where ? where : "",
                               dot, pose_bone_names[b], pose_axis_names[a]);
            if (v < rb->min_deg[a] || v > rb->max_deg[a])
                return err_set(e, ERR_RANGE, "%s%s%s.%c = %g is outside [%g, %g]",
                               where ? where : "", dot, pose_bone_names[b], pose_axis_names[a],
                               (double)v, (double)rb->min_deg[a], (double)rb->max_deg[a]);
        }
    }
    return ERR_OK;
}

int pose_clamp(const Rig *rig, ArmPose *pose, int changed[ARM_BONES * 3])
{
    int count = 0;
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &rig->bone[b];
        for (int a = 0; a < 3; a++) {
            float v = pose_axis(pose->deg[b], a);
            float c = isfinite(v) ? fminf(fmaxf(v, rb->min_deg[a]), rb->max_deg[a])
                                  : fminf(fmaxf(0.0f, rb->min_deg[a]), rb->max_deg[a]);
            int moved = c != v;
            if (changed)
                changed[b * 3 + a] = moved;
            if (moved) {
                pose_set_axis(&pose->deg[b], a, c);
                count++;
            }
        }
    }
    return count;
}

void pose_to_rot(const ArmPose *pose, ArmRot *rot)
{
    for (int b = 0; b < ARM_BONES; b++)
        rot->q[b] = quat_from_euler_deg(pose->deg[b]);
}

void pose_blend(const ArmRot *a, const ArmRot *b, float t, Interp mode, ArmRot *out)
{
    /* Three bones: the inline scalar forms, which the batched ones match bit
     * for bit, without a call into CPU-dispatched code. */
    for (int k = 0; k < ARM_BONES; k++)
        out->q[k] = mode == INTERP_NLERP ? quat_nlerp(a->q[k], b->q[k], t)
                                         : quat_slerp(a->q[k], b->q[k], t);
}
