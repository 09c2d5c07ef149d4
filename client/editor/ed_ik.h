/* ed_ik: dragging the blade tip. Two-bone IK places the arm so that the
 * blade's tip reaches a target, within the rig's joint limits.
 *
 * The two bones are the upper arm (all three axes) and the elbow's hinge
 * (lower_arm.x). The forearm's twist (lower_arm.y) and the hand's angles are
 * kept, so the hand, the grip and the blade ride on the forearm as one rigid
 * piece: the solve is the classic two-bone one with the second bone running
 * from the elbow to the blade tip. The elbow angle comes first, from the
 * distance alone (the shoulder-to-tip distance depends on lower_arm.x only),
 * choosing among the angles that give it the one nearest the current bend;
 * then the upper arm takes the shortest turn that points the shoulder-to-tip
 * line at the target, so the arm keeps its swivel. What the limits take away
 * is won back by damped least squares over the four angles, each step held
 * within the limits. A target out of reach gets the nearest tip the limits
 * allow. Fighter space, metres, degrees; no GL, no allocation.
 */
#ifndef FIGHT_ED_IK_H
#define FIGHT_ED_IK_H

#include "sim/rig.h"

#define ED_IK_TOLERANCE_M 0.0005f /* good enough: half a millimetre */
#define ED_IK_MAX_ITERATIONS 40

/* The blade tip for a pose, fighter space. */
Vec3 ed_ik_tip(const Rig *rig, const ArmPose *pose);

/* From pose from, the pose whose tip comes nearest target; every angle of
 * *out is within the rig's limits, lower_arm.y, lower_arm.z and the hand's
 * are from's. Returns the tip's distance from the target, metres. */
float ed_ik_solve(const Rig *rig, const ArmPose *from, Vec3 target, ArmPose *out);

#endif
