/* rig: the arm's forward kinematics and hurt capsules (see rig.h). */
#include "rig.h"

#include <string.h>

void rig_world(const Rig *rig, const Mat4 *body, const ArmRot *pose, Mat4 world[RIG_NODES])
{
    SkelPose p;
    skel_pose_rest(&rig->skel, &p);
    p.rotation[RIG_UPPER_ARM] = pose->q[ARM_UPPER];
    p.rotation[RIG_LOWER_ARM] = pose->q[ARM_LOWER];
    p.rotation[RIG_HAND] = pose->q[ARM_HAND];
    skel_pose_to_world(&rig->skel, &p, world);
    if (body) {
        for (int i = 0; i < RIG_NODES; i++)
            world[i] = mat4_mul(body, &world[i]);
    }
}

void rig_blade(const Rig *rig, const Mat4 world[RIG_NODES], Vec3 *base, Vec3 *tip)
{
    *base = mat4_get_translation(&world[RIG_WEAPON]);
    *tip = mat4_transform_point(&world[RIG_WEAPON], vec3_make(0.0f, -rig->blade_length_m, 0.0f));
}

Vec3 rig_bone_end(const Rig *rig, const Mat4 world[RIG_NODES], int arm_bone)
{
    return mat4_transform_point(&world[RIG_UPPER_ARM + arm_bone],
                                vec3_make(0.0f, -rig->bone[arm_bone].length_m, 0.0f));
}

void rig_hurt_capsules(const Rig *rig, const Mat4 *body, const ArmRot *pose,
                       Capsule out[HURT_COUNT])
{
    Mat4 world[RIG_NODES];
    rig_world(rig, body, pose, world);
    Mat4 place = body ? *body : mat4_identity();
    out[HURT_TORSO].a = mat4_transform_point(&place, rig->torso.a);
    out[HURT_TORSO].b = mat4_transform_point(&place, rig->torso.b);
    out[HURT_TORSO].radius = rig->torso.radius;
    out[HURT_HEAD].a = mat4_transform_point(&place, rig->head.a);
    out[HURT_HEAD].b = mat4_transform_point(&place, rig->head.b);
    out[HURT_HEAD].radius = rig->head.radius;
    out[HURT_UPPER_ARM].a = mat4_get_translation(&world[RIG_UPPER_ARM]);
    out[HURT_UPPER_ARM].b = rig_bone_end(rig, world, ARM_UPPER);
    out[HURT_UPPER_ARM].radius = rig->arm_radius_m;
    out[HURT_LOWER_ARM].a = out[HURT_UPPER_ARM].b;
    out[HURT_LOWER_ARM].b = rig_bone_end(rig, world, ARM_LOWER);
    out[HURT_LOWER_ARM].radius = rig->arm_radius_m;
}

const char *rig_hurt_name(int zone)
{
    switch (zone) {
    case HURT_TORSO: return "torso";
    case HURT_HEAD: return "head";
    case HURT_UPPER_ARM:
    case HURT_LOWER_ARM: return "arm";
    default: return "none";
    }
}
