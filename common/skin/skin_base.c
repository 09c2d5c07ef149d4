/* skin_base: the portable fast skinning path (plain C, any CPU).
 *
 * Blend first, then transform once: a vertex's four palette matrices are
 * blended into one, column by column in four-float vectors, and applied to
 * the position and the normal. DQS gathers the blended dual quaternions of
 * SKIN_BASE_BLOCK vertices into structure-of-arrays form and then runs the
 * normalise-and-transform arithmetic the SIMD paths share (SKIN_FAST_DQ_APPLY)
 * as one branch-free loop over the block, which vectorises. Same contracts as
 * skin.h; compiled -O3 (see common/CMakeLists.txt).
 */
#include "skin/skin_fast.h"
#include "sim/vec3.h"

#include <math.h>
#include <string.h>

#define SKIN_BASE_BLOCK 16

static inline float skin_base_weight(const uint16_t *w, int k)
{
    return (float)w[k] * SKIN_WEIGHT_SCALE;
}

/* Four floats as one value, in whatever SIMD the target has (SSE2 on x86-64)
 * or in scalars where it has none: GCC's and clang's generic vectors. */
typedef float SkinV4 __attribute__((vector_size(16)));

static inline SkinV4 skin_base_load4(const float *p)
{
    SkinV4 v;
    memcpy(&v, p, sizeof v);
    return v;
}

/* One routine for rigid (influences 1) and LBS (4), positions with or without
 * normals; the callers pass constants, so each becomes its own loop. The
 * blended matrix is its four columns c0..c3; M p = c0 x + c1 y + c2 z + c3. */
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
        const uint8_t *j = joints + (size_t)v * SKIN_MAX_INFLUENCES;
        const uint16_t *w = weights + (size_t)v * SKIN_MAX_INFLUENCES;
        const float *m = palette[j[0]].m;
        float w0 = influences == 1 ? 1.0f : skin_base_weight(w, 0);
        SkinV4 c0 = skin_base_load4(m) * w0, c1 = skin_base_load4(m + 4) * w0;
        SkinV4 c2 = skin_base_load4(m + 8) * w0, c3 = skin_base_load4(m + 12) * w0;
        for (int k = 1; k < influences; k++) {
            m = palette[j[k]].m;
            float wk = skin_base_weight(w, k);
            c0 += skin_base_load4(m) * wk;
            c1 += skin_base_load4(m + 4) * wk;
            c2 += skin_base_load4(m + 8) * wk;
            c3 += skin_base_load4(m + 12) * wk;
        }
        Vec3 p = pos[v];
        SkinV4 r = c0 * p.x + c1 * p.y + c2 * p.z + c3;
        out_position[v] = vec3_make(r[0], r[1], r[2]);
        if (normals) {
            Vec3 q = nrm[v];
            r = c0 * q.x + c1 * q.y + c2 * q.z;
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
                                      const uint16_t *w, SkinV4 *real, SkinV4 *dual)
{
    const float *q0 = &palette[j[0]].real.x;
    SkinV4 r0 = skin_base_load4(q0);
    float w0 = skin_base_weight(w, 0);
    SkinV4 r = r0 * w0, d = skin_base_load4(q0 + 4) * w0;
    for (int k = 1; k < SKIN_MAX_INFLUENCES; k++) {
        const float *q = &palette[j[k]].real.x;
        SkinV4 rk = skin_base_load4(q), dot = r0 * rk;
        float wk = copysignf(skin_base_weight(w, k), (dot[0] + dot[1]) + (dot[2] + dot[3]));
        r += rk * wk;
        d += skin_base_load4(q + 4) * wk;
    }
    *real = r;
    *dual = d;
}

SKIN_FAST_DQ_APPLY(float, skin_base_dq_apply)

/* The block's normalise-and-apply, one branch-free loop over its lanes. */
static inline void skin_base_dq_lanes(SkinBaseDqBlock *restrict b, int normals)
{
    for (int i = 0; i < SKIN_BASE_BLOCK; i++)
        skin_base_dq_apply(b->rx[i], b->ry[i], b->rz[i], b->rw[i], b->dx[i], b->dy[i], b->dz[i],
                           b->dw[i], &b->px[i], &b->py[i], &b->pz[i], &b->nx[i], &b->ny[i],
                           &b->nz[i], normals);
}

static inline void skin_base_dq(const Skin *s, const DQuat *restrict palette,
                                Vec3 *restrict out_position, Vec3 *restrict out_normal, int normals)
{
    int n = s->vertex_count;
    SkinBaseDqBlock b;
    for (int i0 = 0; i0 < n; i0 += SKIN_BASE_BLOCK) {
        int m = n - i0 < SKIN_BASE_BLOCK ? n - i0 : SKIN_BASE_BLOCK;
        if (m < SKIN_BASE_BLOCK)
            memset(&b, 0, sizeof b); /* the unused lanes compute harmless zeros */
        for (int i = 0; i < m; i++) {
            size_t v = (size_t)(i0 + i);
            SkinV4 r, d;
            skin_base_blend_dq(palette, s->joints + v * SKIN_MAX_INFLUENCES,
                               s->weights + v * SKIN_MAX_INFLUENCES, &r, &d);
            b.rx[i] = r[0], b.ry[i] = r[1], b.rz[i] = r[2], b.rw[i] = r[3];
            b.dx[i] = d[0], b.dy[i] = d[1], b.dz[i] = d[2], b.dw[i] = d[3];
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
