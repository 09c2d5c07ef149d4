/* pose: the arm's posable bones and their poses.
 *
 * An ArmPose is the authoring form: Euler angles in degrees per bone, applied X
 * first, then Y, then Z about fixed axes (R = Rz * Ry * Rx), relative to the
 * parent bone. An ArmRot is the runtime form: one unit quaternion per bone.
 * Every pose that enters the system is checked against the rig's joint limits
 * (pose_check); messages name the bone, the axis, the value and the range.
 */
#ifndef FIGHT_POSE_H
#define FIGHT_POSE_H

#include "base/err.h"
#include "sim/quat.h"
#include "sim/sim_fp.h"

/* The posable bones, in chain order. One index everywhere: a bone is this
 * number in a pose's angles, in the rig's skeleton nodes (so in skinning
 * joints and the arm mesh), in retargeting and in the hurt zones (rig.h). */
enum { ARM_UPPER = 0, ARM_LOWER = 1, ARM_HAND = 2, ARM_BONES = 3 };

typedef enum Interp { INTERP_SLERP = 0, INTERP_NLERP = 1 } Interp;

typedef struct ArmPose {
    Vec3 deg[ARM_BONES]; /* x, y, z Euler angles per bone, degrees */
} ArmPose;

typedef struct ArmRot {
    Quat q[ARM_BONES];
} ArmRot;

struct Rig;

/* "upper_arm", "lower_arm", "hand"; the names used in files and messages. */
const char *pose_bone_name(int bone);
/* Bone index for a name, or ERR_NOTFOUND. */
int pose_bone_find(const char *name);
const char *pose_interp_name(Interp mode);
/* 0 and *mode set for "slerp" / "nlerp", or ERR_NOTFOUND. */
int pose_interp_find(const char *name, Interp *mode);

/* 0 if every angle is finite and within the rig's limits, else ERR_RANGE with
 * "where.bone.axis = value is outside [min, max]" (where may be "") and, if bad
 * is not NULL, *bad = bone * 3 + axis of the first angle at fault. */
int pose_check(const struct Rig *rig, const ArmPose *pose, const char *where, int *bad, Err *e);

/* Clamps every angle into the rig's limits; returns how many were changed and
 * lists them in changed[bone * 3 + axis] if changed is not NULL. */
int pose_clamp(const struct Rig *rig, ArmPose *pose, int changed[ARM_BONES * 3]);

void pose_to_rot(const ArmPose *pose, ArmRot *rot);

/* The pose a fraction t in [0, 1] of the way from a to b, per bone. */
void pose_blend(const ArmRot *a, const ArmRot *b, float t, Interp mode, ArmRot *out);

#endif
