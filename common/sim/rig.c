/* rig: the arm's forward kinematics and hurt capsules (see rig.h). */
#include "sim/rig.h"

#include "sim/hash.h"

#include <string.h>

/* The rotation matrix of unit q, by columns: what rotating several vectors
 * by one rotation wants (a third of quat_rotate's work each). */
typedef struct RigFrame {
    Vec3 x, y, z;
} RigFrame;

static RigFrame rig_frame(Quat q)
{
    float x2 = q.x + q.x, y2 = q.y + q.y, z2 = q.z + q.z;
    float xx = q.x * x2, yy = q.y * y2, zz = q.z * z2;
    float xy = q.x * y2, xz = q.x * z2, yz = q.y * z2;
    float wx = q.w * x2, wy = q.w * y2, wz = q.w * z2;
    RigFrame f = {vec3_make(1.0f - (yy + zz), xy + wz, xz - wy),
                  vec3_make(xy - wz, 1.0f - (xx + zz), yz + wx),
                  vec3_make(xz + wy, yz - wx, 1.0f - (xx + yy))};
    return f;
}

static Vec3 rig_apply(const RigFrame *f, Vec3 v)
{
    return vec3_make(f->x.x * v.x + f->y.x * v.y + f->z.x * v.z,
                     f->x.y * v.x + f->y.y * v.y + f->z.y * v.z,
                     f->x.z * v.x + f->y.z * v.y + f->z.z * v.z);
}

void rig_arm(const Rig *rig, const ArmRot *pose, RigArm *out)
{
    Quat r = pose->q[ARM_UPPER];
    RigFrame f = rig_frame(r);
    out->rot[ARM_UPPER] = r;
    out->joint[0] = rig->shoulder;
    for (int b = 0; b < ARM_BONES; b++) {
        if (b > 0) {
            r = quat_mul(r, pose->q[b]);
            out->rot[b] = r;
            f = rig_frame(r);
        }
        /* A bone runs along its local -Y. */
        out->joint[b + 1] = vec3_sub(out->joint[b], vec3_scale(f.y, rig->bone[b].length_m));
    }
    out->rot[ARM_WEAPON] = quat_mul(r, rig->weapon_bind);
    out->blade_base = vec3_add(out->joint[ARM_HAND], rig_apply(&f, rig->grip));
    out->blade_tip =
        vec3_add(out->blade_base, vec3_scale(rig_apply(&f, rig->blade_dir), rig->blade_length_m));
}

void rig_world(const Rig *rig, const Mat4 *body, const ArmRot *pose, Mat4 world[RIG_NODES])
{
    RigArm arm;
    rig_arm(rig, pose, &arm);
    for (int b = 0; b < ARM_BONES; b++)
        world[b] = mat4_from_rt(arm.rot[b], arm.joint[b]);
    world[ARM_WEAPON] = mat4_from_rt(arm.rot[ARM_WEAPON], arm.blade_base);
    if (body) {
        for (int i = 0; i < RIG_NODES; i++)
            world[i] = mat4_mul(body, &world[i]);
    }
}

void rig_blade(const Rig *rig, const Mat4 world[RIG_NODES], Vec3 *base, Vec3 *tip)
{
    *base = mat4_get_translation(&world[ARM_WEAPON]);
    *tip = mat4_transform_point(&world[ARM_WEAPON], vec3_make(0.0f, -rig->blade_length_m, 0.0f));
}

Vec3 rig_bone_end(const Rig *rig, const Mat4 world[RIG_NODES], int arm_bone)
{
    return mat4_transform_point(&world[arm_bone],
                                vec3_make(0.0f, -rig->bone[arm_bone].length_m, 0.0f));
}

void rig_hurt_capsules(const Rig *rig, const Mat4 *body, const ArmRot *pose,
                       Capsule out[HURT_COUNT])
{
    RigArm arm;
    rig_arm(rig, pose, &arm);
    Mat4 place = body ? *body : mat4_identity();
    for (int b = 0; b < ARM_BONES; b++) {
        out[b].a = mat4_transform_point(&place, arm.joint[b]);
        out[b].b = mat4_transform_point(&place, arm.joint[b + 1]);
        out[b].radius = rig->arm_radius_m;
    }
    out[HURT_TORSO].a = mat4_transform_point(&place, rig->torso.a);
    out[HURT_TORSO].b = mat4_transform_point(&place, rig->torso.b);
    out[HURT_TORSO].radius = rig->torso.radius;
    out[HURT_HEAD].a = mat4_transform_point(&place, rig->head.a);
    out[HURT_HEAD].b = mat4_transform_point(&place, rig->head.b);
    out[HURT_HEAD].radius = rig->head.radius;
}

const char *rig_hurt_name(int zone)
{
    static const char *const names[HURT_COUNT] = {"upper_arm", "lower_arm", "hand", "torso",
                                                  "head"};
    return zone >= 0 && zone < HURT_COUNT ? names[zone] : "none";
}

static uint64_t rig_hash_vec3(uint64_t h, Vec3 v)
{
    return hash_f32(hash_f32(hash_f32(h, v.x), v.y), v.z);
}

static uint64_t rig_hash_pose(uint64_t h, const ArmPose *p)
{
    for (int b = 0; b < ARM_BONES; b++)
        h = rig_hash_vec3(h, p->deg[b]);
    return h;
}

static uint64_t rig_hash_capsule(uint64_t h, const Capsule *c)
{
    return hash_f32(rig_hash_vec3(rig_hash_vec3(h, c->a), c->b), c->radius);
}

uint64_t rig_digest(const Rig *rig)
{
    uint64_t h = rig_hash_vec3(HASH_FNV_OFFSET, rig->shoulder);
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &rig->bone[b];
        h = hash_f32(h, rb->length_m);
        for (int a = 0; a < 3; a++)
            h = hash_f32(hash_f32(h, rb->min_deg[a]), rb->max_deg[a]);
        h = hash_f32(hash_f32(h, rb->top_speed_dps), rb->accel_dps2);
    }
    h = rig_hash_vec3(rig_hash_vec3(h, rig->grip), rig->blade_dir);
    h = hash_f32(h, rig->blade_length_m);
    h = rig_hash_pose(rig_hash_pose(h, &rig->rest), &rig->guard);
    h = rig_hash_capsule(rig_hash_capsule(h, &rig->torso), &rig->head);
    return hash_f32(h, rig->arm_radius_m);
}
