/* mat4: matrix arithmetic (see mat4.h for the layout). The rotations and the
 * projection take their sines and cosines from fmath, not libm. */
#include "sim/mat4.h"

#include "base/err.h"
#include "sim/fmath.h"

#include <math.h>
#include <string.h>

#define M(mat, r, c) ((mat).m[(c)*4 + (r)])

Mat4 mat4_identity(void)
{
    Mat4 r;
    memset(&r, 0, sizeof r);
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.0f;
    return r;
}

Mat4 mat4_mul(const Mat4 *a, const Mat4 *b)
{
    Mat4 r;
    for (int c = 0; c < 4; c++) {
        for (int row = 0; row < 4; row++) {
            float s = 0.0f;
            for (int k = 0; k < 4; k++)
                s += a->m[k * 4 + row] * b->m[c * 4 + k];
            r.m[c * 4 + row] = s;
        }
    }
    return r;
}

Mat4 mat4_translation(Vec3 t)
{
    Mat4 r = mat4_identity();
    r.m[12] = t.x;
    r.m[13] = t.y;
    r.m[14] = t.z;
    return r;
}

Mat4 mat4_scale(Vec3 s)
{
    Mat4 r = mat4_identity();
    r.m[0] = s.x;
    r.m[5] = s.y;
    r.m[10] = s.z;
    return r;
}

Mat4 mat4_from_quat(Quat q)
{
    float x = q.x, y = q.y, z = q.z, w = q.w;
    Mat4 r = mat4_identity();
    M(r, 0, 0) = 1.0f - 2.0f * (y * y + z * z);
    M(r, 0, 1) = 2.0f * (x * y - w * z);
    M(r, 0, 2) = 2.0f * (x * z + w * y);
    M(r, 1, 0) = 2.0f * (x * y + w * z);
    M(r, 1, 1) = 1.0f - 2.0f * (x * x + z * z);
    M(r, 1, 2) = 2.0f * (y * z - w * x);
    M(r, 2, 0) = 2.0f * (x * z - w * y);
    M(r, 2, 1) = 2.0f * (y * z + w * x);
    M(r, 2, 2) = 1.0f - 2.0f * (x * x + y * y);
    return r;
}

Mat4 mat4_from_rt(Quat q, Vec3 t)
{
    Mat4 r = mat4_from_quat(q);
    r.m[12] = t.x;
    r.m[13] = t.y;
    r.m[14] = t.z;
    return r;
}

Mat4 mat4_rotation_x(float a)
{
    Mat4 r = mat4_identity();
    float s, c;
    fm_sincos(a, &s, &c);
    M(r, 1, 1) = c;
    M(r, 1, 2) = -s;
    M(r, 2, 1) = s;
    M(r, 2, 2) = c;
    return r;
}

Mat4 mat4_rotation_y(float a)
{
    Mat4 r = mat4_identity();
    float s, c;
    fm_sincos(a, &s, &c);
    M(r, 0, 0) = c;
    M(r, 0, 2) = s;
    M(r, 2, 0) = -s;
    M(r, 2, 2) = c;
    return r;
}

Mat4 mat4_rotation_z(float a)
{
    Mat4 r = mat4_identity();
    float s, c;
    fm_sincos(a, &s, &c);
    M(r, 0, 0) = c;
    M(r, 0, 1) = -s;
    M(r, 1, 0) = s;
    M(r, 1, 1) = c;
    return r;
}

Vec3 mat4_transform_point(const Mat4 *m, Vec3 p)
{
    const float *a = m->m;
    return vec3_make(a[0] * p.x + a[4] * p.y + a[8] * p.z + a[12],
                     a[1] * p.x + a[5] * p.y + a[9] * p.z + a[13],
                     a[2] * p.x + a[6] * p.y + a[10] * p.z + a[14]);
}

Vec3 mat4_transform_dir(const Mat4 *m, Vec3 d)
{
    const float *a = m->m;
    return vec3_make(a[0] * d.x + a[4] * d.y + a[8] * d.z, a[1] * d.x + a[5] * d.y + a[9] * d.z,
                     a[2] * d.x + a[6] * d.y + a[10] * d.z);
}

Vec3 mat4_get_translation(const Mat4 *m)
{
    return vec3_make(m->m[12], m->m[13], m->m[14]);
}

int mat4_inverse(const Mat4 *mat, Mat4 *out)
{
    const float *m = mat->m;
    double inv[16];
    inv[0] = (double)m[5] * m[10] * m[15] - (double)m[5] * m[11] * m[14] -
             (double)m[9] * m[6] * m[15] + (double)m[9] * m[7] * m[14] +
             (double)m[13] * m[6] * m[11] - (double)m[13] * m[7] * m[10];
    inv[4] = -(double)m[4] * m[10] * m[15] + (double)m[4] * m[11] * m[14] +
             (double)m[8] * m[6] * m[15] - (double)m[8] * m[7] * m[14] -
             (double)m[12] * m[6] * m[11] + (double)m[12] * m[7] * m[10];
    inv[8] = (double)m[4] * m[9] * m[15] - (double)m[4] * m[11] * m[13] -
             (double)m[8] * m[5] * m[15] + (double)m[8] * m[7] * m[13] +
             (double)m[12] * m[5] * m[11] - (double)m[12] * m[7] * m[9];
    inv[12] = -(double)m[4] * m[9] * m[14] + (double)m[4] * m[10] * m[13] +
              (double)m[8] * m[5] * m[14] - (double)m[8] * m[6] * m[13] -
              (double)m[12] * m[5] * m[10] + (double)m[12] * m[6] * m[9];
    inv[1] = -(double)m[1] * m[10] * m[15] + (double)m[1] * m[11] * m[14] +
             (double)m[9] * m[2] * m[15] - (double)m[9] * m[3] * m[14] -
             (double)m[13] * m[2] * m[11] + (double)m[13] * m[3] * m[10];
    inv[5] = (double)m[0] * m[10] * m[15] - (double)m[0] * m[11] * m[14] -
             (double)m[8] * m[2] * m[15] + (double)m[8] * m[3] * m[14] +
             (double)m[12] * m[2] * m[11] - (double)m[12] * m[3] * m[10];
    inv[9] = -(double)m[0] * m[9] * m[15] + (double)m[0] * m[11] * m[13] +
             (double)m[8] * m[1] * m[15] - (double)m[8] * m[3] * m[13] -
             (double)m[12] * m[1] * m[11] + (double)m[12] * m[3] * m[9];
    inv[13] = (double)m[0] * m[9] * m[14] - (double)m[0] * m[10] * m[13] -
              (double)m[8] * m[1] * m[14] + (double)m[8] * m[2] * m[13] +
              (double)m[12] * m[1] * m[10] - (double)m[12] * m[2] * m[9];
    inv[2] = (double)m[1] * m[6] * m[15] - (double)m[1] * m[7] * m[14] -
             (double)m[5] * m[2] * m[15] + (double)m[5] * m[3] * m[14] +
             (double)m[13] * m[2] * m[7] - (double)m[13] * m[3] * m[6];
    inv[6] = -(double)m[0] * m[6] * m[15] + (double)m[0] * m[7] * m[14] +
             (double)m[4] * m[2] * m[15] - (double)m[4] * m[3] * m[14] -
             (double)m[12] * m[2] * m[7] + (double)m[12] * m[3] * m[6];
    inv[10] = (double)m[0] * m[5] * m[15] - (double)m[0] * m[7] * m[13] -
              (double)m[4] * m[1] * m[15] + (double)m[4] * m[3] * m[13] +
              (double)m[12] * m[1] * m[7] - (double)m[12] * m[3] * m[5];
    inv[14] = -(double)m[0] * m[5] * m[14] + (double)m[0] * m[6] * m[13] +
              (double)m[4] * m[1] * m[14] - (double)m[4] * m[2] * m[13] -
              (double)m[12] * m[1] * m[6] + (double)m[12] * m[2] * m[5];
    inv[3] = -(double)m[1] * m[6] * m[11] + (double)m[1] * m[7] * m[10] +
             (double)m[5] * m[2] * m[11] - (double)m[5] * m[3] * m[10] -
             (double)m[9] * m[2] * m[7] + (double)m[9] * m[3] * m[6];
    inv[7] = (double)m[0] * m[6] * m[11] - (double)m[0] * m[7] * m[10] -
             (double)m[4] * m[2] * m[11] + (double)m[4] * m[3] * m[10] +
             (double)m[8] * m[2] * m[7] - (double)m[8] * m[3] * m[6];
    inv[11] = -(double)m[0] * m[5] * m[11] + (double)m[0] * m[7] * m[9] +
              (double)m[4] * m[1] * m[11] - (double)m[4] * m[3] * m[9] -
              (double)m[8] * m[1] * m[7] + (double)m[8] * m[3] * m[5];
    inv[15] = (double)m[0] * m[5] * m[10] - (double)m[0] * m[6] * m[9] -
              (double)m[4] * m[1] * m[10] + (double)m[4] * m[2] * m[9] +
              (double)m[8] * m[1] * m[6] - (double)m[8] * m[2] * m[5];
    double det = (double)m[0] * inv[0] + (double)m[1] * inv[4] + (double)m[2] * inv[8] +
                 (double)m[3] * inv[12];
    if (det == 0.0 || !isfinite(det)) {
        *out = mat4_identity();
        return ERR_RANGE;
    }
    for (int i = 0; i < 16; i++)
        out->m[i] = (float)(inv[i] / det);
    return ERR_OK;
}

Mat4 mat4_inverse_rigid(const Mat4 *m)
{
    Mat4 r = mat4_identity();
    for (int c = 0; c < 3; c++)
        for (int row = 0; row < 3; row++)
            M(r, row, c) = m->m[row * 4 + c];
    Vec3 t = mat4_get_translation(m);
    Vec3 bt = mat4_transform_dir(&r, t);
    r.m[12] = -bt.x;
    r.m[13] = -bt.y;
    r.m[14] = -bt.z;
    return r;
}

Mat4 mat4_perspective(float fovy, float aspect, float zn, float zf)
{
    Mat4 r;
    memset(&r, 0, sizeof r);
    float s, c;
    fm_sincos(0.5f * fovy, &s, &c);
    float f = c / s;
    M(r, 0, 0) = f / aspect;
    M(r, 1, 1) = f;
    M(r, 2, 2) = (zf + zn) / (zn - zf);
    M(r, 2, 3) = 2.0f * zf * zn / (zn - zf);
    M(r, 3, 2) = -1.0f;
    return r;
}

Mat4 mat4_look_at(Vec3 eye, Vec3 target, Vec3 up)
{
    Vec3 f = vec3_normalize(vec3_sub(target, eye));
    Vec3 s = vec3_normalize(vec3_cross(f, up));
    Vec3 u = vec3_cross(s, f);
    Mat4 r = mat4_identity();
    M(r, 0, 0) = s.x;
    M(r, 0, 1) = s.y;
    M(r, 0, 2) = s.z;
    M(r, 1, 0) = u.x;
    M(r, 1, 1) = u.y;
    M(r, 1, 2) = u.z;
    M(r, 2, 0) = -f.x;
    M(r, 2, 1) = -f.y;
    M(r, 2, 2) = -f.z;
    M(r, 0, 3) = -vec3_dot(s, eye);
    M(r, 1, 3) = -vec3_dot(u, eye);
    M(r, 2, 3) = vec3_dot(f, eye);
    return r;
}
