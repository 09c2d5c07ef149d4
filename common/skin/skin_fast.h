/* skin_fast: the fast skinning paths behind skin.h (internal to common/).
 *
 * Each path is a file of its own so that only that file is compiled for its
 * instructions (skin_avx2.c with -mavx2 -mfma, skin_avx512.c with the AVX-512
 * flags): nothing in it runs unless skin_kernels has checked the CPU. The
 * kernels share skin.h's contracts (SkinMatFn, SkinDqFn), and the SIMD paths
 * share the blocking below: whole blocks of vertices in place, the last few
 * through a padded copy.
 */
#ifndef FIGHT_SKIN_FAST_H
#define FIGHT_SKIN_FAST_H

#include "skin/skin.h"

#include <string.h>

/* 1 / SKIN_WEIGHT_ONE: unorm16 weights to floats. */
#define SKIN_WEIGHT_SCALE (1.0f / 65535.0f)

/* The most vertices a SIMD path's block holds (AVX-512: 16). */
#define SKIN_FAST_MAX_LANES 16

/* A block of vertices' inputs and outputs, in the mesh or in a SkinFastPad:
 * 4 joints and 4 weights a vertex, and the Vec3 streams as floats, each
 * readable (and writable) for one float beyond the block's last vertex. */
typedef struct SkinFastBlock {
    const uint8_t *joints;
    const uint16_t *weights;
    const float *position, *normal;
    float *out_position, *out_normal; /* out_normal NULL: positions only */
} SkinFastBlock;

/* The last 1..lanes vertices of a mesh, copied so that a block never reads or
 * writes past a stream; spare lanes repeat the last vertex, so they compute
 * ordinary numbers that are thrown away. */
typedef struct SkinFastPad {
    uint8_t joints[SKIN_FAST_MAX_LANES * SKIN_MAX_INFLUENCES];
    uint16_t weights[SKIN_FAST_MAX_LANES * SKIN_MAX_INFLUENCES];
    float position[SKIN_FAST_MAX_LANES * 3 + 1], normal[SKIN_FAST_MAX_LANES * 3 + 1];
    float out_position[SKIN_FAST_MAX_LANES * 3 + 1], out_normal[SKIN_FAST_MAX_LANES * 3 + 1];
} SkinFastPad;

static inline SkinFastBlock skin_fast_block_at(const Skin *s, Vec3 *out_position, Vec3 *out_normal,
                                               int v)
{
    size_t i = (size_t)v, k = (size_t)v * SKIN_MAX_INFLUENCES;
    SkinFastBlock b = {s->joints + k,   s->weights + k,     &s->position[i].x,
                       &s->normal[i].x, &out_position[i].x, out_normal ? &out_normal[i].x : NULL};
    return b;
}

/* Vertices [v, v + m) of s, 1 <= m <= lanes <= SKIN_FAST_MAX_LANES, as a block
 * of `lanes` in pad. */
static inline SkinFastBlock skin_fast_pad(SkinFastPad *pad, const Skin *s, Vec3 *out_normal, int v,
                                          int m, int lanes)
{
    for (int i = 0; i < lanes; i++) {
        size_t src = (size_t)(v + (i < m ? i : m - 1));
        memcpy(pad->joints + SKIN_MAX_INFLUENCES * i, s->joints + src * SKIN_MAX_INFLUENCES,
               SKIN_MAX_INFLUENCES);
        memcpy(pad->weights + SKIN_MAX_INFLUENCES * i, s->weights + src * SKIN_MAX_INFLUENCES,
               SKIN_MAX_INFLUENCES * sizeof *pad->weights);
        memcpy(pad->position + 3 * i, &s->position[src], sizeof(Vec3));
        memcpy(pad->normal + 3 * i, &s->normal[src], sizeof(Vec3));
    }
    pad->position[3 * lanes] = pad->normal[3 * lanes] = 0.0f;
    SkinFastBlock b = {pad->joints, pad->weights,      pad->position,
                       pad->normal, pad->out_position, out_normal ? pad->out_normal : NULL};
    return b;
}

static inline void skin_fast_unpad(const SkinFastPad *pad, Vec3 *out_position, Vec3 *out_normal,
                                   int v, int m)
{
    memcpy(&out_position[v], pad->out_position, (size_t)m * sizeof(Vec3));
    if (out_normal)
        memcpy(&out_normal[v], pad->out_normal, (size_t)m * sizeof(Vec3));
}

/* Runs `step` over s in blocks of `lanes` vertices, a statement that sees
 * the block's index i, the SkinFastBlock b, and next, a pointer to the block
 * after it (NULL for the last) for work prepared a block ahead. Blocks run in
 * place while a block and one float beyond it lie within the streams
 * (strictly fewer than n); the last block, 1..lanes vertices, always goes
 * through a padded copy (made before the first block, so that next can point
 * at it). out_normal NULL: positions only. */
#define SKIN_FAST_FOR_BLOCKS(s, out_position, out_normal, lanes, i, b, next, step)                 \
    do {                                                                                           \
        int skin_n_ = (s)->vertex_count;                                                           \
        int skin_blocks_ = (skin_n_ + (lanes)-1) / (lanes);                                        \
        int skin_last_ = (lanes) * (skin_blocks_ - 1);                                             \
        SkinFastPad skin_pad_;                                                                     \
        SkinFastBlock skin_tail_ = skin_fast_pad(&skin_pad_, (s), (out_normal), skin_last_,        \
                                                 skin_n_ - skin_last_, (lanes));                   \
        SkinFastBlock skin_at_ = skin_blocks_ > 1                                                  \
                                     ? skin_fast_block_at((s), (out_position), (out_normal), 0)    \
                                     : skin_tail_;                                                 \
        for (int i = 0; i < skin_blocks_; i++) {                                                   \
            SkinFastBlock b = skin_at_;                                                            \
            if (i + 1 < skin_blocks_)                                                              \
                skin_at_ =                                                                         \
                    i + 2 < skin_blocks_                                                           \
                        ? skin_fast_block_at((s), (out_position), (out_normal), (lanes) * (i + 1)) \
                        : skin_tail_;                                                              \
            const SkinFastBlock *next = i + 1 < skin_blocks_ ? &skin_at_ : NULL;                   \
            (void)next;                                                                            \
            step;                                                                                  \
        }                                                                                          \
        skin_fast_unpad(&skin_pad_, (out_position), (out_normal), skin_last_,                      \
                        skin_n_ - skin_last_);                                                     \
    } while (0)

/* DQS's normalise-and-apply, the arithmetic every fast path shares, written
 * once for any V that has + - * / (float, or a GCC/clang vector type such as
 * __m256 or __m512; a scalar operand is broadcast): SKIN_FAST_DQ_APPLY(V,
 * name) defines name() for one lane, or a register of lanes, of blended dual
 * quaternions r + e d whose real part is not normalised. With k = 2 / |r|^2,
 *   t  = rw dv - dw rv + rv x dv           (the translation, over k)
 *   p' = p + k (rv x (rw p + rv x p) + t)
 *   n' = n + k  rv x (rw n + rv x n)
 * which is the unit dual quaternion's transform without a square root, and
 * scale-free (the SIMD paths leave their weights unorm16). The 1e-30 keeps a
 * zero blend finite. The SIMD files compile it with contraction on (FMAs);
 * the baseline without. */
#define SKIN_FAST_DQ_APPLY(V, name)                                                                \
    static inline __attribute__((always_inline)) void name(V rx, V ry, V rz, V rw, V dx, V dy,     \
                                                           V dz, V dw, V *px, V *py, V *pz, V *nx, \
                                                           V *ny, V *nz, int normals)              \
    {                                                                                              \
        V k = 2.0f / (rx * rx + ry * ry + rz * rz + rw * rw + 1e-30f);                             \
        V tx = rw * dx - dw * rx + (ry * dz - rz * dy);                                            \
        V ty = rw * dy - dw * ry + (rz * dx - rx * dz);                                            \
        V tz = rw * dz - dw * rz + (rx * dy - ry * dx);                                            \
        V x = *px, y = *py, z = *pz;                                                               \
        V cx = rw * x + (ry * z - rz * y);                                                         \
        V cy = rw * y + (rz * x - rx * z);                                                         \
        V cz = rw * z + (rx * y - ry * x);                                                         \
        *px = x + k * ((ry * cz - rz * cy) + tx);                                                  \
        *py = y + k * ((rz * cx - rx * cz) + ty);                                                  \
        *pz = z + k * ((rx * cy - ry * cx) + tz);                                                  \
        if (normals) {                                                                             \
            x = *nx, y = *ny, z = *nz;                                                             \
            cx = rw * x + (ry * z - rz * y);                                                       \
            cy = rw * y + (rz * x - rx * z);                                                       \
            cz = rw * z + (rx * y - ry * x);                                                       \
            *nx = x + k * (ry * cz - rz * cy);                                                     \
            *ny = y + k * (rz * cx - rx * cz);                                                     \
            *nz = z + k * (rx * cy - ry * cx);                                                     \
        }                                                                                          \
    }

void skin_base_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_base_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_base_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);

/* A path's three entry points, each specialising the path's generic loops by
 * constants so that every (influences, normals) pair compiles to its own
 * branch-free loop: mat_loop(s, palette, out_p, out_n, influences, normals)
 * and dq_loop(s, palette, out_p, out_n, normals). */
#define SKIN_FAST_ENTRY_POINTS(path, mat_loop, dq_loop)                                            \
    void skin_##path##_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position,               \
                             Vec3 *out_normal)                                                     \
    {                                                                                              \
        if (out_normal)                                                                            \
            mat_loop(s, palette, out_position, out_normal, 1, 1);                                  \
        else                                                                                       \
            mat_loop(s, palette, out_position, NULL, 1, 0);                                        \
    }                                                                                              \
    void skin_##path##_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position,                 \
                           Vec3 *out_normal)                                                       \
    {                                                                                              \
        if (out_normal)                                                                            \
            mat_loop(s, palette, out_position, out_normal, SKIN_MAX_INFLUENCES, 1);                \
        else                                                                                       \
            mat_loop(s, palette, out_position, NULL, SKIN_MAX_INFLUENCES, 0);                      \
    }                                                                                              \
    void skin_##path##_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position,                \
                           Vec3 *out_normal)                                                       \
    {                                                                                              \
        if (out_normal)                                                                            \
            dq_loop(s, palette, out_position, out_normal, 1);                                      \
        else                                                                                       \
            dq_loop(s, palette, out_position, NULL, 0);                                            \
    }

#if defined(SKIN_HAVE_AVX2)
void skin_avx2_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx2_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx2_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);
#endif
#if defined(SKIN_HAVE_AVX512)
void skin_avx512_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx512_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx512_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);
#endif

#endif
