/* quat: rotations, Euler conversions and interpolation (see quat.h). */
#include "quat.h"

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
        Vec3 axis = vec3_cross(fabsf(a.x) < 0.9f ? vec3_make(1.0f, 0.0f, 0.0f) : vec3_make(0.0f, 1.0f, 0.0f), a);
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

Quat quat_from_euler(Vec3 xyz)
{
    /* q = qz * qy * qx, each a half-angle rotation about its fixed axis. */
    double hx = 0.5 * xyz.x, hy = 0.5 * xyz.y, hz = 0.5 * xyz.z;
    double sx = sin(hx), cx = cos(hx);
    double sy = sin(hy), cy = cos(hy);
    double sz = sin(hz), cz = cos(hz);
    return quat_make((float)(cz * cy * sx - sz * sy * cx), (float)(cz * sy * cx + sz * cy * sx),
                (float)(sz * cy * cx - cz * sy * sx), (float)(cz * cy * cx + sz * sy * sx));
}

static double quat_deg_to_rad(double d) { return d * (QUAT_PI / 180.0); }
static double quat_rad_to_deg(double r) { return r * (180.0 / QUAT_PI); }

Quat quat_from_euler_deg(Vec3 d)
{
    double hx = 0.5 * quat_deg_to_rad(d.x), hy = 0.5 * quat_deg_to_rad(d.y),
           hz = 0.5 * quat_deg_to_rad(d.z);
    double sx = sin(hx), cx = cos(hx);
    double sy = sin(hy), cy = cos(hy);
    double sz = sin(hz), cz = cos(hz);
    return quat_make((float)(cz * cy * sx - sz * sy * cx), (float)(cz * sy * cx + sz * cy * sx),
                (float)(sz * cy * cx - cz * sy * sx), (float)(cz * cy * cx + sz * sy * sx));
}

/* Extraction in double from the rotation matrix of q. With R = Rz(c) Ry(b) Rx(a):
 * R20 = -sin b, R21 = sin a cos b, R22 = cos a cos b, R10 = cos b sin c,
 * R00 = cos b cos c. At cos b = 0 only a - c (b = +90) or a + c (b = -90) is
 * defined; we put it all in a. */
static void quat_euler_rad(Quat qf, double out[3])
{
    Quat qn = quat_normalize(qf);
    double x = qn.x, y = qn.y, z = qn.z, w = qn.w;
    double r00 = 1.0 - 2.0 * (y * y + z * z);
    double r10 = 2.0 * (x * y + w * z);
    double r20 = 2.0 * (x * z - w * y);
    double r21 = 2.0 * (y * z + w * x);
    double r22 = 1.0 - 2.0 * (x * x + y * y);
    double r01 = 2.0 * (x * y - w * z);
    double r02 = 2.0 * (x * z + w * y);
    double cb = sqrt(r00 * r00 + r10 * r10);
    double b = atan2(-r20, cb);
    double a, c;
    if (cb < 1e-6) {
        c = 0.0;
        if (r20 < 0.0)
            a = atan2(r01, r02); /* b = +90: R01 = sin(a - c), R02 = cos(a - c) */
        else
            a = atan2(-r01, -r02); /* b = -90: R01 = -sin(a + c), R02 = -cos(a + c) */
    } else {
        a = atan2(r21, r22);
        c = atan2(r10, r00);
    }
    out[0] = a;
    out[1] = b;
    out[2] = c;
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
    Quat r = quat_mul(quat_conjugate(a), b);
    double s = sqrt((double)r.x * r.x + (double)r.y * r.y + (double)r.z * r.z);
    return (float)(2.0 * atan2(s, fabs((double)r.w)));
}

/* acos(x) = sqrt(1 - x) * P(x) on [0, 1]; P fitted (Lawson-weighted least squares
 * on Chebyshev nodes) for relative error 1.5e-8. */
static inline float quat_acos01(float x)
{
    float p = -0.001253456569880955f;
    p = p * x + 0.006638616678668115f;
    p = p * x - 0.017045099836624278f;
    p = p * x + 0.03086275010982415f;
    p = p * x - 0.050164188066718005f;
    p = p * x + 0.08897731215688215f;
    p = p * x - 0.21459869661424147f;
    p = p * x + 1.5707963039210375f;
    return sqrtf(1.0f - x) * p;
}

/* sin(x) = x + x^3 Q(x^2) on [0, pi/2]; relative error 6e-9. */
static inline float quat_sin_half_pi(float x)
{
    float u = x * x;
    float q = 2.605782148890068e-06f;
    q = q * u - 0.00019809603572737552f;
    q = q * u + 0.008333066255005357f;
    q = q * u - 0.16666659550762136f;
    return x + x * u * q;
}

static inline float quat_clamp01(float t)
{
    /* fmaxf(NaN, 0) is 0: a non-finite t gives the start rotation. */
    return fminf(fmaxf(t, 0.0f), 1.0f);
}

/* The weights of a and of the sign-corrected b. Shared by the scalar and batched
 * forms so that both give the same bits. d is |dot| clamped to [0, 1]. */
static inline void quat_slerp_weights(float d, float t, float *wa, float *wb)
{
    float theta = quat_acos01(d);
    float sin_theta = quat_sin_half_pi(theta);
    float inv = 1.0f / fmaxf(sin_theta, 1e-30f);
    float sa = quat_sin_half_pi((1.0f - t) * theta) * inv;
    float sb = quat_sin_half_pi(t * theta) * inv;
    int near = d > QUAT_SLERP_NLERP_DOT;
    *wa = near ? 1.0f - t : sa;
    *wb = near ? t : sb;
}

static inline Quat quat_blend_normalized(Quat a, Quat b, float wa, float wb)
{
    float x = wa * a.x + wb * b.x, y = wa * a.y + wb * b.y;
    float z = wa * a.z + wb * b.z, w = wa * a.w + wb * b.w;
    float len2 = x * x + y * y + z * z + w * w;
    float inv = 1.0f / sqrtf(fmaxf(len2, 1e-30f));
    return quat_make(x * inv, y * inv, z * inv, w * inv);
}

Quat quat_slerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float d = quat_dot(a, b);
    float s = d < 0.0f ? -1.0f : 1.0f;
    float wa, wb;
    quat_slerp_weights(fminf(d * s, 1.0f), t, &wa, &wb);
    return quat_blend_normalized(a, b, wa, wb * s);
}

Quat quat_nlerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float s = quat_dot(a, b) < 0.0f ? -1.0f : 1.0f;
    return quat_blend_normalized(a, b, 1.0f - t, t * s);
}

Quat quat_lerp(Quat a, Quat b, float t)
{
    t = quat_clamp01(t);
    float u = 1.0f - t;
    return quat_make(u * a.x + t * b.x, u * a.y + t * b.y, u * a.z + t * b.z, u * a.w + t * b.w);
}

/* The batch loops are the scalar bodies with every branch a select, so the
 * compiler vectorises them across quaternions. */
void quat_slerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n)
{
    t = quat_clamp01(t);
    for (int i = 0; i < n; i++) {
        Quat qa = a[i], qb = b[i];
        float d = quat_dot(qa, qb);
        float s = d < 0.0f ? -1.0f : 1.0f;
        float wa, wb;
        quat_slerp_weights(fminf(d * s, 1.0f), t, &wa, &wb);
        out[i] = quat_blend_normalized(qa, qb, wa, wb * s);
    }
}

void quat_nlerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n)
{
    t = quat_clamp01(t);
    for (int i = 0; i < n; i++) {
        Quat qa = a[i], qb = b[i];
        float s = quat_dot(qa, qb) < 0.0f ? -1.0f : 1.0f;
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
