/* quat: rotations, Euler conversions and interpolation (see quat.h). */
#include "quat.h"

#include "fmath.h"

#include <math.h>

#define QUAT_PI 3.14159265358979323846

Quat quat_normalize(Quat q)
{
    /* Scale by the largest component first so that neither tiny nor huge
     * quaternions underflow or overflow in the sum of squares. */
    float m = fmaxf(fmaxf(fabsf(q.x), fabsf(q.y)), fmaxf(fabsf(q.z), fabsf(q.w)));
    if (!(m > 0.0f) || !isfinite(m) || !quat_is_finite(q))
        return quat_identity();
    float s = 1.0f / m;
    q = quat_make(q.x * s, q.y * s, q.z * s, q.w * s);
    float inv = 1.0f / quat_length(q);
    return quat_make(q.x * inv, q.y * inv, q.z * inv, q.w * inv);
}

Quat quat_inverse(Quat q)
{
    float n = quat_dot(q, q);
    if (!(n > 0.0f))
        return quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    float inv = 1.0f / n;
    return quat_make(-q.x * inv, -q.y * inv, -q.z * inv, q.w * inv);
}

Vec3 quat_rotate(Quat q, Vec3 v)
{
    /* v' = v + 2w (u x v) + 2 u x (u x v), u = q.xyz */
    Vec3 u = vec3_make(q.x, q.y, q.z);
    Vec3 uv = vec3_cross(u, v);
    Vec3 uuv = vec3_cross(u, uv);
    return vec3_add(v, vec3_add(vec3_scale(uv, 2.0f * q.w), vec3_scale(uuv, 2.0f)));
}

Quat quat_from_axis_angle(Vec3 axis, float angle)
{
    float len = vec3_length(axis);
    if (!(len > 0.0f) || !isfinite(len) || !isfinite(angle))
        return quat_identity();
    float s = sinf(0.5f * angle) / len;
    return quat_make(axis.x * s, axis.y * s, axis.z * s, cosf(0.5f * angle));
}

Quat quat_from_to(Vec3 from, Vec3 to)
{
    Vec3 a = vec3_normalize(from), b = vec3_normalize(to);
    float d = vec3_dot(a, b);
    if (d < -0.999999f) {
        /* Any axis perpendicular to a will do; take the one furthest from X. */
        Vec3 axis = vec3_cross(
            fabsf(a.x) < 0.9f ? vec3_make(1.0f, 0.0f, 0.0f) : vec3_make(0.0f, 1.0f, 0.0f), a);
        return quat_from_axis_angle(axis, (float)QUAT_PI);
    }
    Vec3 c = vec3_cross(a, b);
    return quat_normalize(quat_make(c.x, c.y, c.z, 1.0f + d));
}

void quat_to_axis_angle(Quat q, Vec3 *axis, float *angle)
{
    q = quat_normalize(q);
    if (q.w < 0.0f)
        q = quat_neg(q);
    double s = sqrt((double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z);
    *angle = (float)(2.0 * atan2(s, (double)q.w));
    if (s < 1e-30) {
        *axis = vec3_make(1.0f, 0.0f, 0.0f);
        *angle = 0.0f;
        return;
    }
    *axis = vec3_make((float)(q.x / s), (float)(q.y / s), (float)(q.z / s));
}

Quat quat_from_euler_deg(Vec3 d)
{
    /* q = qz * qy * qx, each a half-angle rotation about its fixed axis. The
     * half angles are exact (a division by two) and fmath reduces degrees
     * exactly, so equal rotations written as -332 and 28 give the same bits. */
    float sx, cx, sy, cy, sz, cz;
    fm_sincos_deg(0.5f * d.x, &sx, &cx);
    fm_sincos_deg(0.5f * d.y, &sy, &cy);
    fm_sincos_deg(0.5f * d.z, &sz, &cz);
    return quat_make(cz * cy * sx - sz * sy * cx, cz * sy * cx + sz * cy * sx,
                     sz * cy * cx - cz * sy * sx, cz * cy * cx + sz * sy * sx);
}

Quat quat_from_euler(Vec3 xyz)
{
    const float to_deg = (float)(180.0 / QUAT_PI);
    return quat_from_euler_deg(vec3_scale(xyz, to_deg));
}

static double quat_rad_to_deg(double r)
{
    return r * (180.0 / QUAT_PI);
}

/* Extraction in double straight from the quaternion. With half angles
 * P = (c + a) / 2 and M = (c - a) / 2 of R = Rz(c) Ry(b) Rx(a), q = qz qy qx
 * expands to
 *   w + y = cos M (cos hb + sin hb)    z - x = sin M (cos hb + sin hb)
 *   w - y = cos P (cos hb - sin hb)    z + x = sin P (cos hb - sin hb)
 * so M and P are two atan2s and b comes from the two lengths. Near gimbal lock
 * (b = +-90 degrees) one of P, M loses its precision but the other, which alone
 * decides the rotation there, keeps it: the round trip stays exact where
 * separate atan2s of matrix entries would not. At the lock itself only a - c
 * (b = +90) or a + c (b = -90) exists; we put it all in a and set c = 0. */
static double quat_wrap_pi(double r)
{
    while (r > QUAT_PI)
        r -= 2.0 * QUAT_PI;
    while (r <= -QUAT_PI)
        r += 2.0 * QUAT_PI;
    return r;
}

static void quat_euler_rad(Quat qf, double out[3])
{
    Quat qn = quat_normalize(qf);
    double x = qn.x, y = qn.y, z = qn.z, w = qn.w;
    double a2 = (w + y) * (w + y) + (z - x) * (z - x);
    double b2 = (w - y) * (w - y) + (z + x) * (z + x);
    double m = atan2(z - x, w + y), p = atan2(z + x, w - y);
    double b = atan2(a2 - b2, 2.0 * sqrt(a2 * b2));
    double a, c;
    if (b2 < 1e-12) {
        a = -2.0 * m;
        c = 0.0;
    } else if (a2 < 1e-12) {
        a = 2.0 * p;
        c = 0.0;
    } else {
        a = p - m;
        c = p + m;
    }
    out[0] = quat_wrap_pi(a);
    out[1] = b;
    out[2] = quat_wrap_pi(c);
}

Vec3 quat_to_euler(Quat q)
{
    double e[3];
    quat_euler_rad(q, e);
    return vec3_make((float)e[0], (float)e[1], (float)e[2]);
}

Vec3 quat_to_euler_deg(Quat q)
{
    double e[3];
    quat_euler_rad(q, e);
    return vec3_make((float)quat_rad_to_deg(e[0]), (float)quat_rad_to_deg(e[1]),
                     (float)quat_rad_to_deg(e[2]));
}

float quat_angle_between(Quat a, Quat b)
{
    /* atan2 of the half-angle's sine and cosine keeps small angles precise,
     * where acos of a dot product near 1 would not. */
    Quat r = quat_mul(quat_conjugate(a), b);
    float s = sqrtf(r.x * r.x + r.y * r.y + r.z * r.z);
    return 2.0f * fm_atan2(s, fabsf(r.w));
}

Quat quat_lerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float u = 1.0f - t;
    return quat_make(u * a.x + t * b.x, u * a.y + t * b.y, u * a.z + t * b.z, u * a.w + t * b.w);
}

/* The batch loops gather QUAT_BLOCK quaternions into arrays of components,
 * compute with every branch a select (the vectoriser's favourite shape), and
 * scatter back. Each lane does exactly the scalar form's operations, so the
 * bits are the same as quat_slerp's and quat_nlerp's. */
#define QUAT_BLOCK 16

/* Built twice where the compiler can: for AVX2 (8 lanes) and for the baseline
 * (SSE2, 4 lanes); the loader picks one at run time. Same operations, same
 * bits: there is no FMA in either (-ffp-contract=off). */
#if defined(__x86_64__) && defined(__has_attribute)
/* clang 14 emits only the ".ifunc" symbol for target_clones, so calls from
 * other files do not link: clones with GCC only. */
#if __has_attribute(target_clones) && !defined(__SANITIZE_ADDRESS__) && !defined(__clang__)
#define QUAT_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef QUAT_CLONES
#define QUAT_CLONES
#endif

QUAT_CLONES
void quat_slerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n)
{
    t = quat_clamp01(t);
    for (int i0 = 0; i0 < n; i0 += QUAT_BLOCK) {
        int m = n - i0 < QUAT_BLOCK ? n - i0 : QUAT_BLOCK;
        float ax[QUAT_BLOCK] = {0}, ay[QUAT_BLOCK] = {0}, az[QUAT_BLOCK] = {0},
              aw[QUAT_BLOCK] = {0};
        float bx[QUAT_BLOCK] = {0}, by[QUAT_BLOCK] = {0}, bz[QUAT_BLOCK] = {0},
              bw[QUAT_BLOCK] = {0};
        for (int k = 0; k < m; k++) {
            ax[k] = a[i0 + k].x, ay[k] = a[i0 + k].y, az[k] = a[i0 + k].z, aw[k] = a[i0 + k].w;
            bx[k] = b[i0 + k].x, by[k] = b[i0 + k].y, bz[k] = b[i0 + k].z, bw[k] = b[i0 + k].w;
        }
        float ox[QUAT_BLOCK], oy[QUAT_BLOCK], oz[QUAT_BLOCK], ow[QUAT_BLOCK];
        for (int k = 0; k < QUAT_BLOCK; k++) {
            float d = ax[k] * bx[k] + ay[k] * by[k] + az[k] * bz[k] + aw[k] * bw[k];
            float s = copysignf(1.0f, d);
            d = quat_min(d * s, 1.0f);
            int near = d > QUAT_SLERP_NLERP_DOT;
            float wa, wb;
            quat_slerp_weights(d, t, &wa, &wb);
            wa = near ? 1.0f - t : wa;
            wb = (near ? t : wb) * s;
            float x = wa * ax[k] + wb * bx[k], y = wa * ay[k] + wb * by[k];
            float z = wa * az[k] + wb * bz[k], w = wa * aw[k] + wb * bw[k];
            float len2 = x * x + y * y + z * z + w * w;
            float inv = 1.0f / sqrtf(quat_max(len2, 1e-30f));
            inv = near ? inv : 1.0f;
            ox[k] = near ? x * inv : x;
            oy[k] = near ? y * inv : y;
            oz[k] = near ? z * inv : z;
            ow[k] = near ? w * inv : w;
        }
        for (int k = 0; k < m; k++)
            out[i0 + k] = quat_make(ox[k], oy[k], oz[k], ow[k]);
    }
}

QUAT_CLONES
void quat_nlerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n)
{
    t = quat_clamp01(t);
    for (int i = 0; i < n; i++) {
        Quat qa = a[i], qb = b[i];
        float s = copysignf(1.0f, quat_dot(qa, qb));
        out[i] = quat_blend_normalized(qa, qb, 1.0f - t, t * s);
    }
}

void quat_slerp_ref(const double a[4], const double b[4], double t, double out[4])
{
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    double s = d < 0.0 ? -1.0 : 1.0;
    d *= s;
    double wa, wb;
    if (d > 1.0 - 1e-12) {
        wa = 1.0 - t;
        wb = t;
    } else {
        double theta = acos(d > 1.0 ? 1.0 : d);
        double st = sin(theta);
        wa = sin((1.0 - t) * theta) / st;
        wb = sin(t * theta) / st;
    }
    double len = 0.0;
    for (int k = 0; k < 4; k++) {
        out[k] = wa * a[k] + wb * s * b[k];
        len += out[k] * out[k];
    }
    len = sqrt(len);
    for (int k = 0; k < 4; k++)
        out[k] /= len;
}
