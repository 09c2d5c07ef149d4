/* dquat: unit dual quaternions, the rigid transforms dual-quaternion skinning
 * blends.
 *
 * A DQuat is real + eps * dual: real is the rotation r (unit, {x, y, z, w}),
 * dual is 0.5 * t * r with t the translation as a pure quaternion (t, 0), so the
 * transform is "rotate by r, then translate by t", the same order as
 * mat4_from_rt. q and -q are the same transform (a blend must align them: see
 * skin.h). The layout is 8 floats, real then dual: 32 bytes, two vec4s of a
 * std140 uniform block. Metres; nothing here allocates.
 *
 * This header names only the plain types (types.h), not the simulation's
 * arithmetic, so the skinning paths built for FMA (skin_avx2.c, skin_avx512.c)
 * can include it; dquat.c is built under the simulation's float rules.
 */
#ifndef FIGHT_DQUAT_H
#define FIGHT_DQUAT_H

#include "base/types.h"

typedef struct DQuat {
    Quat real;
    Quat dual;
} DQuat;

/* Rotate by r (unit), then translate by t. */
DQuat dquat_from_rt(Quat r, Vec3 t);

/* The rigid transform of m: m's 3x3 must be a rotation (no scale, no shear),
 * its last column the translation. The sign of the result is whatever the
 * conversion gives; callers never rely on it. */
DQuat dquat_from_mat4(const Mat4 *m);

/* Unit rotation quaternion of a rotation matrix (the 3x3 of m), by Shepperd's
 * method: the largest of w, x, y, z is found first so nothing is divided by a
 * small number. */
Quat dquat_rotation_of(const Mat4 *m);

/* The translation of a unit dual quaternion: 2 * dual * conj(real). */
Vec3 dquat_translation(DQuat q);

/* p rotated, then translated; and a direction only rotated. q unit. */
Vec3 dquat_transform_point(DQuat q, Vec3 p);
Vec3 dquat_transform_dir(DQuat q, Vec3 d);

DQuat dquat_neg(DQuat q);

#endif
