/* swing: the motion of the arm from one pose to another over whole ticks, and
 * where the blade goes while it moves.
 *
 * A swing from pose a to pose b takes swing_ticks ticks: the longest joint
 * travel (quaternion angle from a to b) over that joint's top speed, rounded up
 * to whole ticks and held within [min, max]. Its parameter runs linearly in time
 * from 0 to 1; the pose at parameter t is pose_blend(a, b, t). The combat
 * simulation and the stats both sample swings through these functions, at
 * RULES_SWING_SUBSTEPS samples per tick.
 */
#ifndef FIGHT_SWING_H
#define FIGHT_SWING_H

#include "rig.h"
#include "sim_fp.h"

/* Seconds the slowest joint needs to travel from a to b at top speed. */
float swing_duration_s(const Rig *rig, const ArmRot *a, const ArmRot *b);

/* The duration in whole ticks, held within [min_ticks, max_ticks]. */
int swing_ticks(const Rig *rig, const ArmRot *a, const ArmRot *b, int min_ticks, int max_ticks);

/* Blade base and tip at parameter t of the swing from a to b; body places the
 * fighter (NULL: fighter space). */
void swing_blade_at(const Rig *rig, const Mat4 *body, const ArmRot *a, const ArmRot *b, Interp mode,
                    float t, Vec3 *base, Vec3 *tip);

/* The placement of the opponent at distance metres in front of a fighter at the
 * origin: translated to z = -distance and turned to face +Z. */
Mat4 swing_opponent_body(float distance);

#endif
