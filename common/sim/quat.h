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
 * fight-bench), so it has no library calls and no branches but one select.
 *
 * This is part of the simulation (fight_sim): everything here uses only exact
 * IEEE operations and fmath's polynomials, never libm's transcendental
 * functions, so the simulation built on it gives the same bits on every
 * machine. The batched interpolations (quat_batch.h) and the conversions back
 * to Euler angles and axis-angle (quat_conv.h, double precision with libm, for
 * people) are in fight_common.
 */
#ifndef FIGHT_QUAT_H
#define FIGHT_QUAT_H

#include "sim/sim_fp.h"
#include "base/types.h"
#include "sim/vec3.h"

/* Above this dot product slerp falls back to nlerp (angle between the two
 * rotations below about 1.6 degrees). */
#define QUAT_SLERP_NLERP_DOT 0.9995f

static inline Quat quat_make(float x, float y, float z, float w)
{
    Quat q = {x, y, z, w};
    return q;
}
static inline Quat quat_identity(void)
{
    return quat_make(0.0f, 0.0f, 0.0f, 1.0f);
}
static inline float quat_dot(Quat a, Quat b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}
static inline Quat quat_neg(Quat q)
{
    return quat_make(-q.x, -q.y, -q.z, -q.w);
}
static inline Quat quat_conjugate(Quat q)
{
    return quat_make(-q.x, -q.y, -q.z, q.w);
}
static inline float quat_length(Quat q)
{
    return sqrtf(quat_dot(q, q));
}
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

/* Euler angles (radians, the components are the X, Y, Z angles) to a rotation,
 * R = Rz * Ry * Rx. */
Quat quat_from_euler(Vec3 xyz);
Quat quat_from_euler_deg(Vec3 xyz_deg);

/* Angle in [0, pi] of the rotation taking a to b: how far a joint travels. */
float quat_angle_between(Quat a, Quat b);

static inline Quat quat_slerp(Quat a, Quat b, float t);
static inline Quat quat_nlerp(Quat a, Quat b, float t);
Quat quat_lerp(Quat a, Quat b, float t);

/* ---- The interpolation fast paths, inline so that loops over poses and
 * batches compile without calls. Internal helpers carry the quat_ prefix too
 * but are not part of the interface. ---- */

/* acos(x) = sqrt(1 - x) * P(x) on [0, 1]: P is a degree-7 fit (Lawson-weighted
 * least squares, relative error 1.5e-8), evaluated by Estrin's scheme so that
 * its dependency chain is short. */
static inline float quat_acos_poly(float x)
{
    float x2 = x * x, x4 = x2 * x2;
    float p01 = 1.5707963039210375f - 0.21459869661424147f * x;
    float p23 = 0.08897731215688215f - 0.050164188066718005f * x;
    float p45 = 0.03086275010982415f - 0.017045099836624278f * x;
    float p67 = 0.006638616678668115f - 0.001253456569880955f * x;
    return (p01 + p23 * x2) + (p45 + p67 * x2) * x4;
}

/* sin(x) = x + x^3 Q(x^2) on [0, pi/2], relative error 6e-9. */
static inline float quat_sin_half_pi(float x)
{
    float u = x * x;
    float q = (-0.16666659550762136f + 0.008333066255005357f * u) +
              (u * u) * (-0.00019809603572737552f + 2.605782148890068e-06f * u);
    return x + (x * u) * q;
}

/* Comparisons rather than fminf/fmaxf: without -ffinite-math-only those are
 * library calls, and these compile to single min/max instructions. */
static inline float quat_min(float a, float b)
{
    return a < b ? a : b;
}
static inline float quat_max(float a, float b)
{
    return a > b ? a : b;
}

static inline float quat_clamp01(float t)
{
    /* NaN fails t > 0: a non-finite t gives the start rotation. */
    return t > 0.0f ? quat_min(t, 1.0f) : 0.0f;
}

/* The slerp weights of a and of b for d = |dot| in [0, QUAT_SLERP_NLERP_DOT]:
 * sin((1-t) theta) / sin theta and sin(t theta) / sin theta. sin theta comes
 * from sqrt(1 - d) sqrt(1 + d), exact to rounding and off the critical path,
 * instead of a third polynomial. Shared by the scalar and the batched forms so
 * that both give the same bits. */
static inline void quat_slerp_weights(float d, float t, float *wa, float *wb)
{
    float r = sqrtf(1.0f - d);
    float theta = r * quat_acos_poly(d);
    float inv = 1.0f / quat_max(r * sqrtf(1.0f + d), 1e-30f);
    float x[2] = {(1.0f - t) * theta, t * theta}, w[2];
    for (int k = 0; k < 2; k++)
        w[k] = quat_sin_half_pi(x[k]) * inv;
    *wa = w[0];
    *wb = w[1];
}

static inline Quat quat_blend(Quat a, Quat b, float wa, float wb)
{
    return quat_make(wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z,
                     wa * a.w + wb * b.w);
}

static inline Quat quat_blend_normalized(Quat a, Quat b, float wa, float wb)
{
    Quat q = quat_blend(a, b, wa, wb);
    float len2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    float inv = 1.0f / sqrtf(quat_max(len2, 1e-30f));
    return quat_make(q.x * inv, q.y * inv, q.z * inv, q.w * inv);
}

static inline Quat quat_slerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float d = quat_dot(a, b);
    float s = copysignf(1.0f, d); /* a sign-bit copy, not a branch */
    d = quat_min(d * s, 1.0f);
    /* Nearly equal rotations are rare and predictable: a branch is cheaper
     * here than computing both paths. The slerp path is unit length by
     * construction (to about 3e-7) and needs no normalisation. */
    if (d > QUAT_SLERP_NLERP_DOT)
        return quat_blend_normalized(a, b, 1.0f - t, t * s);
    float wa, wb;
    quat_slerp_weights(d, t, &wa, &wb);
    return quat_blend(a, b, wa, wb * s);
}

static inline Quat quat_nlerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float s = copysignf(1.0f, quat_dot(a, b));
    return quat_blend_normalized(a, b, 1.0f - t, t * s);
}

#endif
