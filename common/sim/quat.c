/* quat: rotations, Euler angles to rotations, and interpolation (see quat.h). */
#include "sim/quat.h"

#include "sim/fmath.h"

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
    float s, c;
    fm_sincos(0.5f * angle, &s, &c);
    s /= len;
    return quat_make(axis.x * s, axis.y * s, axis.z * s, c);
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
