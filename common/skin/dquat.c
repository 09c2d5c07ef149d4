/* dquat: dual quaternion construction and application (see dquat.h). */
#include "skin/dquat.h"

#include "sim/mat4.h"
#include "sim/quat.h"
#include "sim/vec3.h"

#include <math.h>

DQuat dquat_from_rt(Quat r, Vec3 t)
{
    Quat d = quat_mul(quat_make(t.x, t.y, t.z, 0.0f), r);
    DQuat q = {r, quat_make(0.5f * d.x, 0.5f * d.y, 0.5f * d.z, 0.5f * d.w)};
    return q;
}

Quat dquat_rotation_of(const Mat4 *mat)
{
    /* Element (row r, column c) is m[c * 4 + r]. */
    const float *m = mat->m;
    float m00 = m[0], m11 = m[5], m22 = m[10];
    float m10 = m[1], m01 = m[4], m20 = m[2], m02 = m[8], m21 = m[6], m12 = m[9];
    float trace = m00 + m11 + m22;
    Quat q;
    if (trace > 0.0f) {
        float s = 2.0f * sqrtf(trace + 1.0f); /* 4w */
        q = quat_make((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25f * s);
    } else if (m00 > m11 && m00 > m22) {
        float s = 2.0f * sqrtf(1.0f + m00 - m11 - m22); /* 4x */
        q = quat_make(0.25f * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s);
    } else if (m11 > m22) {
        float s = 2.0f * sqrtf(1.0f + m11 - m00 - m22); /* 4y */
        q = quat_make((m01 + m10) / s, 0.25f * s, (m12 + m21) / s, (m02 - m20) / s);
    } else {
        float s = 2.0f * sqrtf(1.0f + m22 - m00 - m11); /* 4z */
        q = quat_make((m02 + m20) / s, (m12 + m21) / s, 0.25f * s, (m10 - m01) / s);
    }
    return quat_normalize(q);
}

DQuat dquat_from_mat4(const Mat4 *m)
{
    return dquat_from_rt(dquat_rotation_of(m), mat4_get_translation(m));
}

Vec3 dquat_translation(DQuat q)
{
    Quat t = quat_mul(q.dual, quat_conjugate(q.real));
    return vec3_make(2.0f * t.x, 2.0f * t.y, 2.0f * t.z);
}

Vec3 dquat_transform_point(DQuat q, Vec3 p)
{
    return vec3_add(quat_rotate(q.real, p), dquat_translation(q));
}

Vec3 dquat_transform_dir(DQuat q, Vec3 d)
{
    return quat_rotate(q.real, d);
}

DQuat dquat_neg(DQuat q)
{
    DQuat r = {quat_neg(q.real), quat_neg(q.dual)};
    return r;
}
