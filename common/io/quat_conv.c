/* quat_conv: rotations back to Euler angles and axis-angle (see quat_conv.h). */
#include "io/quat_conv.h"

#include <math.h>

#define QUAT_PI 3.14159265358979323846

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
