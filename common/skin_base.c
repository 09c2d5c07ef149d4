/* skin_base: the portable fast skinning path (plain C, any CPU).
 *
 * Blend first, then transform once: a vertex's four palette matrices are
 * blended into one (16 contiguous floats per influence, a loop the compiler
 * turns into four SSE multiply-adds) and applied to the position and the
 * normal. DQS gathers the blended dual quaternions of SKIN_BASE_BLOCK vertices
 * into structure-of-arrays form and then runs the normalise-and-transform
 * arithmetic as one branch-free loop over the block, which vectorises. Same
 * contracts as skin.h; compiled -O3 (see common/CMakeLists.txt).
 */
#include "skin_fast.h"

#include <math.h>
#include <string.h>

#define SKIN_BASE_BLOCK 16

static inline float skin_base_weight(const uint16_t *w, int k)
{
    return (float)w[k] * SKIN_WEIGHT_SCALE;
}

/* out = sum_k w_k palette[j_k] over the first `influences` influences. */
static inline void skin_base_blend_mat(const Mat4 *restrict palette, const uint8_t *j,
                                       const uint16_t *w, int influences, float *restrict out)
{
    const float *a = palette[j[0]].m;
    float w0 = influences == 1 ? 1.0f : skin_base_weight(w, 0);
    for (int e = 0; e < 16; e++)
        out[e] = w0 * a[e];
    for (int k = 1; k < influences; k++) {
        const float *b = palette[j[k]].m;
        float wk = skin_base_weight(w, k);
        for (int e = 0; e < 16; e++)
            out[e] += wk * b[e];
    }
}

/* One routine for rigid (influences 1) and LBS (4), positions with or without
 * normals; the callers pass constants, so each becomes its own loop. */
static inline void skin_base_mat(const Skin *s, const Mat4 *restrict palette,
                                 Vec3 *restrict out_position, Vec3 *restrict out_normal,
                                 int influences, int normals)
{
    const Vec3 *restrict pos = s->position;
    const Vec3 *restrict nrm = s->normal;
    const uint8_t *restrict joints = s->joints;
    const uint16_t *restrict weights = s->weights;
    int n = s->vertex_count;
    for (int v = 0; v < n; v++) {
        float m[16];
        const uint8_t *j = joints + (size_t)v * SKIN_MAX_INFLUENCES;
        skin_base_blend_mat(palette, j, weights + (size_t)v * SKIN_MAX_INFLUENCES, influences,
                            m);
        Vec3 p = pos[v];
        float r[4];
        for (int c = 0; c < 4; c++)
            r[c] = m[c] * p.x + m[4 + c] * p.y + m[8 + c] * p.z + m[12 + c];
        out_position[v] = vec3_make(r[0], r[1], r[2]);
        if (normals) {
            Vec3 q = nrm[v];
            for (int c = 0; c < 4; c++)
                r[c] = m[c] * q.x + m[4 + c] * q.y + m[8 + c] * q.z;
            float len2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            float inv = 1.0f / sqrtf(len2 > 1e-30f ? len2 : 1e-30f);
            out_normal[v] = vec3_make(r[0] * inv, r[1] * inv, r[2] * inv);
        }
    }
}

/* A block of blended dual quaternions and their vertices, one array per
 * component (the shape the vectoriser wants). */
typedef struct SkinBaseDqBlock {
    float rx[SKIN_BASE_BLOCK], ry[SKIN_BASE_BLOCK], rz[SKIN_BASE_BLOCK], rw[SKIN_BASE_BLOCK];
    float dx[SKIN_BASE_BLOCK], dy[SKIN_BASE_BLOCK], dz[SKIN_BASE_BLOCK], dw[SKIN_BASE_BLOCK];
    float px[SKIN_BASE_BLOCK], py[SKIN_BASE_BLOCK], pz[SKIN_BASE_BLOCK];
    float nx[SKIN_BASE_BLOCK], ny[SKIN_BASE_BLOCK], nz[SKIN_BASE_BLOCK];
} SkinBaseDqBlock;

/* The blend of one vertex's dual quaternions, each flipped to the first one's
 * hemisphere (a sign-bit flip of the weight, not a branch). */
static inline void skin_base_blend_dq(const DQuat *restrict palette, const uint8_t *j,
                                      const uint16_t *w, float out[8])
{
    const float *q0 = &palette[j[0]].real.x;
    float w0 = skin_base_weight(w, 0);
    for (int e = 0; e < 8; e++)
        out[e] = w0 * q0[e];
    for (int k = 1; k < SKIN_MAX_INFLUENCES; k++) {
        const float *q = &palette[j[k]].real.x;
        float d = q0[0] * q[0] + q0[1] * q[1] + q0[2] * q[2] + q0[3] * q[3];
        float wk = copysignf(skin_base_weight(w, k), d);
        for (int e = 0; e < 8; e++)
            out[e] += wk * q[e];
    }
}

/* For an unnormalised real part r, with k = 2 / |r|^2:
 *   rotation    v' = v + k * rv x (rw v + rv x v)
 *   translation t  = k * (rw dv - dw rv + rv x dv)
 * which is the unit dual quaternion's transform without a square root. */
static inline void skin_base_dq_lanes(SkinBaseDqBlock *restrict b, int normals)
{
    for (int i = 0; i < SKIN_BASE_BLOCK; i++) {
        float rx = b->rx[i], ry = b->ry[i], rz = b->rz[i], rw = b->rw[i];
        float n2 = rx * rx + ry * ry + rz * rz + rw * rw;
        float k = 2.0f / (n2 > 1e-30f ? n2 : 1e-30f);
        float dx = b->dx[i], dy = b->dy[i], dz = b->dz[i], dw = b->dw[i];
        float tx = rw * dx - dw * rx + (ry * dz - rz * dy);
        float ty = rw * dy - dw * ry + (rz * dx - rx * dz);
        float tz = rw * dz - dw * rz + (rx * dy - ry * dx);
        float px = b->px[i], py = b->py[i], pz = b->pz[i];
        float cx = rw * px + (ry * pz - rz * py);
        float cy = rw * py + (rz * px - rx * pz);
        float cz = rw * pz + (rx * py - ry * px);
        b->px[i] = px + k * ((ry * cz - rz * cy) + tx);
        b->py[i] = py + k * ((rz * cx - rx * cz) + ty);
        b->pz[i] = pz + k * ((rx * cy - ry * cx) + tz);
        if (normals) {
            float nx = b->nx[i], ny = b->ny[i], nz = b->nz[i];
            float ax = rw * nx + (ry * nz - rz * ny);
            float ay = rw * ny + (rz * nx - rx * nz);
            float az = rw * nz + (rx * ny - ry * nx);
            b->nx[i] = nx + k * (ry * az - rz * ay);
            b->ny[i] = ny + k * (rz * ax - rx * az);
            b->nz[i] = nz + k * (rx * ay - ry * ax);
        }
    }
}

static inline void skin_base_dq(const Skin *s, const DQuat *restrict palette,
                                Vec3 *restrict out_position, Vec3 *restrict out_normal,
                                int normals)
{
    int n = s->vertex_count;
    SkinBaseDqBlock b;
    for (int i0 = 0; i0 < n; i0 += SKIN_BASE_BLOCK) {
        int m = n - i0 < SKIN_BASE_BLOCK ? n - i0 : SKIN_BASE_BLOCK;
        if (m < SKIN_BASE_BLOCK)
            memset(&b, 0, sizeof b); /* the unused lanes compute harmless zeros */
        for (int i = 0; i < m; i++) {
            size_t v = (size_t)(i0 + i);
            float q[8];
            skin_base_blend_dq(palette, s->joints + v * SKIN_MAX_INFLUENCES,
                               s->weights + v * SKIN_MAX_INFLUENCES, q);
            b.rx[i] = q[0], b.ry[i] = q[1], b.rz[i] = q[2], b.rw[i] = q[3];
            b.dx[i] = q[4], b.dy[i] = q[5], b.dz[i] = q[6], b.dw[i] = q[7];
            b.px[i] = s->position[v].x, b.py[i] = s->position[v].y, b.pz[i] = s->position[v].z;
            if (normals)
                b.nx[i] = s->normal[v].x, b.ny[i] = s->normal[v].y, b.nz[i] = s->normal[v].z;
        }
        skin_base_dq_lanes(&b, normals);
        for (int i = 0; i < m; i++) {
            out_position[i0 + i] = vec3_make(b.px[i], b.py[i], b.pz[i]);
            if (normals)
                out_normal[i0 + i] = vec3_make(b.nx[i], b.ny[i], b.nz[i]);
        }
    }
}

SKIN_FAST_ENTRY_POINTS(base, skin_base_mat, skin_base_dq)
