/* quat_conv: rotations back into the forms people read, Euler angles and
 * axis-angle.
 *
 * These use libm in double precision (atan2, sqrt): they are for the command
 * line, the editor and motion-capture import, never for the simulation, which
 * only turns Euler angles into rotations (quat.h). Euler angles follow the arm's
 * convention, R = Rz * Ry * Rx.
 */
#ifndef FIGHT_QUAT_CONV_H
#define FIGHT_QUAT_CONV_H

#include "sim/quat.h"

/* Unit axis and angle in [0, pi]; q is first brought to w >= 0. The identity
 * (or anything within float noise of it) gives axis (1, 0, 0) and angle 0. */
void quat_to_axis_angle(Quat q, Vec3 *axis, float *angle);

/* Back to Euler angles: x, z in (-pi, pi], y in [-pi/2, pi/2]. At gimbal lock
 * (y = +-90 degrees, where X and Z turn about the same axis) x carries the whole
 * turn and z is 0; the rotation is still reproduced exactly. */
Vec3 quat_to_euler(Quat q);
Vec3 quat_to_euler_deg(Quat q);

#endif
