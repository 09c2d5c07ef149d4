/* mat4: 4x4 float matrices, column-major float[16] with column vectors (OpenGL's
 * convention): element (row r, column c) is m[c * 4 + r], and a point p maps to
 * M * p. Products compose right to left: (A * B) applies B first.
 */
#ifndef FIGHT_MAT4_H
#define FIGHT_MAT4_H

#include "sim/quat.h"
#include "sim/sim_fp.h"
#include "base/types.h"
#include "sim/vec3.h"

Mat4 mat4_identity(void);
Mat4 mat4_mul(const Mat4 *a, const Mat4 *b);
Mat4 mat4_translation(Vec3 t);
Mat4 mat4_scale(Vec3 s);
Mat4 mat4_from_quat(Quat q);
/* T(t) * R(q): rotate, then translate. */
Mat4 mat4_from_rt(Quat q, Vec3 t);
/* Rotation about one axis by radians (for tests and the camera). */
Mat4 mat4_rotation_x(float a);
Mat4 mat4_rotation_y(float a);
Mat4 mat4_rotation_z(float a);

Vec3 mat4_transform_point(const Mat4 *m, Vec3 p);
Vec3 mat4_transform_dir(const Mat4 *m, Vec3 d);
Vec3 mat4_get_translation(const Mat4 *m);

/* General inverse by cofactors; returns 0, or ERR_RANGE (and the identity) for a
 * singular matrix. */
int mat4_inverse(const Mat4 *m, Mat4 *out);
/* Inverse of a rotation + translation (no scale): transpose and back-rotate. */
Mat4 mat4_inverse_rigid(const Mat4 *m);

/* Right-handed projection and view, OpenGL clip space (z in [-1, 1]). */
Mat4 mat4_perspective(float fovy_rad, float aspect, float z_near, float z_far);
Mat4 mat4_look_at(Vec3 eye, Vec3 target, Vec3 up);

#endif
