/* rig: the fighter's arm, read from a rig file (data/rig/arm.json).
 *
 * The rig is a fixed shoulder anchor on the body, then upper_arm, lower_arm and
 * hand, and a weapon fixed to the hand. Every bone's frame sits at its joint and
 * the bone extends along its local -Y by its length, so the all-zero pose hangs
 * the arm straight down; positive X swings it forward and up, positive Z out to
 * the fighter's right. The weapon's blade starts at the grip (hand space) and
 * runs along blade_dir for blade_length_m. Joint limits (degrees per Euler axis)
 * and top angular speeds (degrees per second) are per bone. The body's hurt
 * capsules (torso, head; the arm's radius) are in the same file.
 *
 * Fighter space: origin on the floor at the body's centre, Y up, facing -Z; the
 * right arm's shoulder is at +X. The same rig file is compiled into every
 * program (rig_load_builtin), so server and client derive the same stats.
 */
#ifndef FIGHT_RIG_H
#define FIGHT_RIG_H

#include "err.h"
#include "hit.h"
#include "mat4.h"
#include "pose.h"
#include "sim_fp.h"
#include "skel.h"

#define RIG_FORMAT "fight-rig/1"

/* Skeleton nodes of the rig, in skeleton order. */
enum {
    RIG_SHOULDER = 0,
    RIG_UPPER_ARM = 1,
    RIG_LOWER_ARM = 2,
    RIG_HAND = 3,
    RIG_WEAPON = 4,
    RIG_NODES = 5
};

/* Hurt zones of a fighter's body. */
enum { HURT_TORSO = 0, HURT_HEAD = 1, HURT_UPPER_ARM = 2, HURT_LOWER_ARM = 3, HURT_COUNT = 4 };

typedef struct RigBone {
    char name[SKEL_NAME_MAX];
    float length_m;
    float min_deg[3], max_deg[3]; /* per Euler axis x, y, z */
    float top_speed_dps;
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
    Skel skel; /* RIG_NODES bones, built from the above */
} Rig;

/* World matrices of the rig's nodes for a pose; body places the fighter
 * (NULL: fighter space). */
void rig_world(const Rig *rig, const Mat4 *body, const ArmRot *pose, Mat4 world[RIG_NODES]);

/* The blade's base (grip) and tip from rig_world's matrices. */
void rig_blade(const Rig *rig, const Mat4 world[RIG_NODES], Vec3 *base, Vec3 *tip);

/* The end of a bone (its child joint) from rig_world's matrices. */
Vec3 rig_bone_end(const Rig *rig, const Mat4 world[RIG_NODES], int arm_bone);

/* A fighter's hurt capsules for an arm pose; body as for rig_world. */
void rig_hurt_capsules(const Rig *rig, const Mat4 *body, const ArmRot *pose,
                       Capsule out[HURT_COUNT]);

const char *rig_hurt_name(int zone);

#endif
