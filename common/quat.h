/* quat: unit quaternions for rotations, and the interpolation at the heart of an
 * attack.
 *
 * Layout {x, y, z, w}; Hamilton product; q and -q are the same rotation. Angles
 * are radians here; the _deg forms take degrees for the edges a person sees.
 * Euler angles follow the arm's convention: R = Rz * Ry * Rx (X applied first,
 * then Y, then Z, about fixed axes).
 *
 * Interpolation (see DESIGN.md "Interpolation"):
 *   quat_slerp  shortest arc (negates q2 when dot < 0), normalised lerp above
 *               QUAT_SLERP_NLERP_DOT, unit-length result.
 *   quat_nlerp  normalised lerp along the shortest path; the attack's LERP mode.
 *   quat_lerp   plain component lerp, no sign fix, no normalisation: shown only
 *               for comparison (it is not a rotation in general).
 * t is clamped to [0, 1] (a swing never runs past its keys; a NaN t counts as 0),
 * so every result of slerp and nlerp is a unit rotation on the arc between the
 * two. Inputs are expected to be unit length; callers at the edge normalise or
 * reject.
 *
 * The slerp here evaluates acos and sin with polynomials fitted for [0, pi/2]
 * (max error about 2e-7 against double precision, see tests/unit/test_quat.c and
 * fight-bench), so it has no library calls, no branches but one select, and
 * vectorises in the batch form. The simulation uses the scalar form only, so
 * server and client compute the same bits.
 */
#ifndef FIGHT_QUAT_H
#define FIGHT_QUAT_H

#include "vec3.h"

typedef struct Quat {
    float x, y, z, w;
} Quat;

/* Above this dot product slerp falls back to nlerp (angle between the two
 * rotations below about 1.6 degrees). */
#define QUAT_SLERP_NLERP_DOT 0.9995f

static inline Quat quat_make(float x, float y, float z, float w)
{
    Quat q = {x, y, z, w};
    return q;
}
static inline Quat quat_identity(void) { return quat_make(0.0f, 0.0f, 0.0f, 1.0f); }
static inline float quat_dot(Quat a, Quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
static inline Quat quat_neg(Quat q) { return quat_make(-q.x, -q.y, -q.z, -q.w); }
static inline Quat quat_conjugate(Quat q) { return quat_make(-q.x, -q.y, -q.z, q.w); }
static inline float quat_length(Quat q) { return sqrtf(quat_dot(q, q)); }
static inline int quat_is_finite(Quat q)
{
    return isfinite(q.x) && isfinite(q.y) && isfinite(q.z) && isfinite(q.w);
}

/* Hamilton product: (a * b) applies b first, then a. */
static inline Quat quat_mul(Quat a, Quat b)
{
    return quat_make(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
                a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}

/* Divides by the length (not its square). The zero quaternion, or one that is
 * not finite, becomes the identity. */
Quat quat_normalize(Quat q);

/* True inverse: conjugate / |q|^2 (the conjugate for unit q). Zero gives zero. */
Quat quat_inverse(Quat q);

/* v rotated by q (q unit). */
Vec3 quat_rotate(Quat q, Vec3 v);

/* Rotation of angle radians about axis (normalised here; a zero axis gives the
 * identity). */
Quat quat_from_axis_angle(Vec3 axis, float angle);

/* The shortest rotation taking direction from onto direction to (both non-zero;
 * opposite directions turn half a turn about an axis perpendicular to from). */
Quat quat_from_to(Vec3 from, Vec3 to);

/* Unit axis and angle in [0, pi]; q is first brought to w >= 0. The identity
 * (or anything within float noise of it) gives axis (1, 0, 0) and angle 0. */
void quat_to_axis_angle(Quat q, Vec3 *axis, float *angle);

/* Euler angles (radians, the components are the X, Y, Z angles) to a rotation,
 * R = Rz * Ry * Rx. */
Quat quat_from_euler(Vec3 xyz);
Quat quat_from_euler_deg(Vec3 xyz_deg);

/* Back to Euler angles: x, z in (-pi, pi], y in [-pi/2, pi/2]. At gimbal lock
 * (y = +-90 degrees, where X and Z turn about the same axis) x carries the whole
 * turn and z is 0; the rotation is still reproduced exactly. */
Vec3 quat_to_euler(Quat q);
Vec3 quat_to_euler_deg(Quat q);

/* Angle in [0, pi] of the rotation taking a to b: how far a joint travels. */
float quat_angle_between(Quat a, Quat b);

Quat quat_slerp(Quat a, Quat b, float t);
Quat quat_nlerp(Quat a, Quat b, float t);
Quat quat_lerp(Quat a, Quat b, float t);

/* Batched forms: out[i] = interp(a[i], b[i], t) for i < n, one t for all (every
 * bone of a pose at one moment of a swing). out may alias a or b. */
void quat_slerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n);
void quat_nlerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n);

/* Plain double-precision slerp, no approximations: the reference the fast path
 * is tested and benchmarked against. */
void quat_slerp_ref(const double a[4], const double b[4], double t, double out[4]);

#endif
