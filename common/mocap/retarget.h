/* retarget: a motion-captured arm onto the fighter's arm.
 *
 * Three BVH joints (shoulder, elbow, wrist) give three bones: the upper arm
 * (shoulder to elbow), the lower arm (elbow to wrist) and the hand (wrist to
 * its first child, a joint or its End Site). For each bone the method:
 *
 *  1. Takes the mocap's body frame: BVH's rest pose stands Y up facing +Z, so
 *     its left is +X. The body frame is the root's heading (its forward, +Z,
 *     turned by the root's rotation and laid flat on the floor) at a chosen
 *     frame; the root's tilt and roll are left out, so "up" stays the world's.
 *     The body frame turns into the fighter's (Y up, facing -Z, right at +X) by
 *     half a turn about Y. A left arm (the elbow on the +X side of the root in
 *     the rest pose) is mirrored onto the right: x becomes -x.
 *  2. Matches the bone's direction: our bone (along its local -Y) is turned to
 *     point where the mocap bone points, in the fighter's frame.
 *  3. Keeps the twist (the turn about the bone's own axis) of the mocap joint's
 *     rotation. The two rest poses are matched first: the mocap bone's rest
 *     direction (the T-pose's arm out to the side) is reached from our hanging
 *     arm by the shortest turn, which keeps each bone's forward side forward.
 *     Our bone's world rotation is then the mocap joint's rotation (in the
 *     fighter's frame) after that rest turn, and a final shortest turn makes
 *     the direction exact when the joints are not parent and child.
 *  4. Expresses each bone relative to its parent (the shoulder anchor, the
 *     upper arm, the lower arm) as Euler angles, R = Rz * Ry * Rx; of the two
 *     Euler triples of a rotation it takes the one closer to the rig's limits.
 *
 * Clamping to the limits is the caller's (pose_clamp), so it can report each
 * clamp. Pure functions over caller-owned structs; nothing allocates.
 */
#ifndef FIGHT_RETARGET_H
#define FIGHT_RETARGET_H

#include "mocap/bvh.h"
#include "base/err.h"
#include "sim/pose.h"
#include "sim/rig.h"

typedef struct RetargetArm {
    int node[ARM_BONES];      /* BVH nodes where each bone starts: shoulder, elbow, wrist */
    int end[ARM_BONES];       /* where each ends: elbow, wrist, the wrist's first child */
    int mirror;               /* 1 for a left arm, mirrored onto the right */
    Vec3 rest_dir[ARM_BONES]; /* unit, each bone in the rest pose, fighter frame, mirrored */
} RetargetArm;

/* Finds the three joints by name. ERR_NOTFOUND for a name that is no node,
 * ERR_INVALID when one is an End Site, the elbow is not below the shoulder or
 * the wrist below the elbow, the wrist has no child to point the hand, or a
 * bone has no length in the rest pose. */
int retarget_arm_find(const Bvh *bvh, const char *shoulder, const char *elbow, const char *wrist,
                      RetargetArm *arm, Err *e);

/* The body frame of a world pose: the root's heading, a rotation about Y. */
Quat retarget_heading(const BvhPose *world);

/* Our arm's local rotations (upper arm relative to the shoulder anchor, then
 * each bone relative to the last) for a world pose of the take, in the body
 * frame given by heading. */
void retarget_arm_rot(const RetargetArm *arm, const BvhPose *world, Quat heading, ArmRot *out);

/* An angle this close outside a limit is float noise of the conversions
 * (an elbow that does not bend sideways comes out at 1e-6 degrees), put on the
 * limit rather than reported as a clamp. */
#define RETARGET_LIMIT_SLACK_DEG 1e-3f

/* Euler angles (degrees) of each bone's rotation: of the two triples that give
 * it, the one that lies closer to the rig's limits (the first on a tie); an
 * angle within RETARGET_LIMIT_SLACK_DEG outside a limit is put on it. */
void retarget_pose_from_rot(const Rig *rig, const ArmRot *rot, ArmPose *out);

#endif
