/* quat_batch: many interpolations at one t, and the double-precision
 * reference slerp (see quat_batch.h). */
#include "quat_batch.h"

#include <math.h>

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
