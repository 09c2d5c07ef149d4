/* skin_fast: the fast skinning paths behind skin.h (internal to common/).
 *
 * Each path is a file of its own so that only skin_avx2.c is compiled with
 * -mavx2 -mfma: nothing in it runs unless skin_kernels has checked the CPU.
 * The kernels share skin.h's contracts (SkinMatFn, SkinDqFn).
 */
#ifndef FIGHT_SKIN_FAST_H
#define FIGHT_SKIN_FAST_H

#include "skin.h"

/* 1 / SKIN_WEIGHT_ONE: unorm16 weights to floats. */
#define SKIN_WEIGHT_SCALE (1.0f / 65535.0f)

void skin_base_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_base_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_base_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);

/* A path's three entry points, each specialising the path's generic loops by
 * constants so that every (influences, normals) pair compiles to its own
 * branch-free loop: mat_loop(s, palette, out_p, out_n, influences, normals)
 * and dq_loop(s, palette, out_p, out_n, normals). */
#define SKIN_FAST_ENTRY_POINTS(path, mat_loop, dq_loop)                                        \
    void skin_##path##_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position,           \
                             Vec3 *out_normal)                                                 \
    {                                                                                          \
        if (out_normal)                                                                        \
            mat_loop(s, palette, out_position, out_normal, 1, 1);                              \
        else                                                                                   \
            mat_loop(s, palette, out_position, NULL, 1, 0);                                    \
    }                                                                                          \
    void skin_##path##_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position,             \
                           Vec3 *out_normal)                                                   \
    {                                                                                          \
        if (out_normal)                                                                        \
            mat_loop(s, palette, out_position, out_normal, SKIN_MAX_INFLUENCES, 1);            \
        else                                                                                   \
            mat_loop(s, palette, out_position, NULL, SKIN_MAX_INFLUENCES, 0);                  \
    }                                                                                          \
    void skin_##path##_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position,            \
                           Vec3 *out_normal)                                                   \
    {                                                                                          \
        if (out_normal)                                                                        \
            dq_loop(s, palette, out_position, out_normal, 1);                                  \
        else                                                                                   \
            dq_loop(s, palette, out_position, NULL, 0);                                        \
    }

#if defined(SKIN_HAVE_AVX2)
void skin_avx2_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx2_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_avx2_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);
#endif

#endif
