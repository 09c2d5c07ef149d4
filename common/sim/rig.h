/* rig: the fighter's arm, read from a rig file (data/rig/arm.json).
 *
 * The rig is a fixed shoulder anchor on the body, then upper_arm, lower_arm and
 * hand, and a weapon fixed to the hand. Every bone's frame sits at its joint and
 * the bone extends along its local -Y by its length, so the all-zero pose hangs
 * the arm straight down; positive X swings it forward and up, positive Z out to
 * the fighter's right. The weapon's blade starts at the grip (hand space) and
 * runs along blade_dir for blade_length_m. Joint limits (degrees per Euler axis)
 * and top angular speeds (degrees per second) are per bone. The body's hurt
 * capsules (torso, head; the arm's radius, which makes a capsule of each bone)
 * are in the same file.
 *
 * Fighter space: origin on the floor at the body's centre, Y up, facing -Z; the
 * right arm's shoulder is at +X. The same rig file is compiled into every
 * program (rig_load_builtin), so server and client derive the same stats.
 */
#ifndef FIGHT_RIG_H
#define FIGHT_RIG_H

#include "base/err.h"
#include "sim/hit.h"
#include "sim/mat4.h"
#include "sim/pose.h"
#include "sim/sim_fp.h"
#include "sim/skel.h"

#include <stdint.h>

#define RIG_FORMAT "fight-rig/2" /* 2: each bone's accel_dps2 */

/* Skeleton nodes of the rig: the three bones under their own index (pose.h),
 * the upper arm the root (its joint is the shoulder anchor), then the weapon.
 * Skinning joint j is node j. */
enum { ARM_WEAPON = ARM_BONES, RIG_NODES = ARM_BONES + 1 };

/* Hurt zones of a fighter's body: each bone of the arm under its own index,
 * then the torso and the head. */
enum {
    HURT_UPPER_ARM = ARM_UPPER,
    HURT_LOWER_ARM = ARM_LOWER,
    HURT_HAND = ARM_HAND,
    HURT_TORSO = ARM_BONES,
    HURT_HEAD = ARM_BONES + 1,
    HURT_COUNT = ARM_BONES + 2
};

typedef struct RigBone {
    char name[SKEL_NAME_MAX];
    float length_m;
    float min_deg[3], max_deg[3]; /* per Euler axis x, y, z */
    float top_speed_dps;
    float accel_dps2; /* how fast the joint gets up to speed, degrees per second squared */
} RigBone;

typedef struct Rig {
    Vec3 shoulder; /* fighter space */
    RigBone bone[ARM_BONES];
    Vec3 grip;      /* blade base, hand space */
    Vec3 blade_dir; /* unit, hand space */
    float blade_length_m;
    ArmPose rest;        /* where a fresh attack starts from */
    ArmPose guard;       /* the guarding pose */
    Capsule torso, head; /* fighter space */
    float arm_radius_m;
    Quat weapon_bind; /* turns the weapon node's -Y onto blade_dir */
    Skel skel;        /* RIG_NODES bones, built from the above (skinning's bind pose) */
} Rig;

/* The arm posed, in fighter space: the forward kinematics the simulation runs
 * (quaternions, no matrices), and the one every other view of a pose is
 * built from. */
typedef struct RigArm {
    Quat rot[RIG_NODES];        /* world rotation of each node; the weapon's includes weapon_bind */
    Vec3 joint[ARM_BONES + 1];  /* the shoulder, the elbow, the wrist, the hand's end */
    Vec3 blade_base, blade_tip; /* the grip and the blade's tip */
} RigArm;

void rig_arm(const Rig *rig, const ArmRot *pose, RigArm *out);

/* World matrices of the rig's nodes for a pose, from rig_arm; body places the
 * fighter (NULL: fighter space). */
void rig_world(const Rig *rig, const Mat4 *body, const ArmRot *pose, Mat4 world[RIG_NODES]);

/* The blade's base (grip) and tip from rig_world's matrices. */
void rig_blade(const Rig *rig, const Mat4 world[RIG_NODES], Vec3 *base, Vec3 *tip);

/* The end of a bone (its child joint) from rig_world's matrices. */
Vec3 rig_bone_end(const Rig *rig, const Mat4 world[RIG_NODES], int arm_bone);

/* A fighter's hurt capsules for an arm pose; body as for rig_world. */
void rig_hurt_capsules(const Rig *rig, const Mat4 *body, const ArmRot *pose,
                       Capsule out[HURT_COUNT]);

/* "upper_arm", "lower_arm", "hand", "torso", "head"; "none" for anything else. */
const char *rig_hurt_name(int zone);

/* FNV-1a 64 (hash.h) over every value of the rig the simulation reads, in a
 * fixed order, little-endian: the shoulder, each bone's length, limits, top
 * speed and acceleration, the grip, blade direction and length, the rest and
 * guard poses, the torso and head capsules and the arm's radius. Recorded in
 * replays: a replay made with another rig says so instead of diverging. */
uint64_t rig_digest(const Rig *rig);

#endif
