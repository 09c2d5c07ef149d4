/* skin_avx512: the AVX-512 skinning path (x86-64; chosen at run time).
 *
 * This file alone is compiled with -mavx512f -mavx512dq -mavx512vl
 * -mavx512bw -mfma; skin_kernels runs it only after the CPU has said it has
 * them and the OS that it saves the zmm and mask registers (skin.c). Fused
 * multiply-adds are welcome here, as on AVX2: skinning does not feed the
 * simulation.
 *
 * Blocks of 16 vertices, as four groups of four, vertex i of a group in
 * 128-bit lane i. Rigid and LBS: a column-major Mat4 is one zmm, so a
 * vertex's blend is four multiply-adds by its weights (one 128-bit broadcast
 * load and in-lane permutes); a group's four blended matrices are transposed
 * by 128-bit lanes (eight shuffles) into [c0 of a | b | c | d] .. [c3 ...],
 * so M p for the four is three multiply-adds with [x_a x4 | x_b x4 | ...]
 * (a masked 12-float load and one permute per component): no horizontal
 * sums. The block's 16 normal lengths meet in one register (an in-lane
 * transpose and add) for one rsqrt14 and Newton step. DQS: influence k of a
 * group is loaded as [dq_a | dq_b], [dq_c | dq_d] and shuffled into
 * [r_a | r_b | r_c | r_d] and the same of the dual parts; the hemisphere dot
 * products of the four vertices are three multiplies and one in-lane
 * transpose-and-add, which puts each dot beside its weight (one ternary-logic
 * takes its sign), and the blend is eight multiply-adds for the four; an
 * in-lane transpose then gives the block's 16 dual quaternions in lanes for
 * the normalise and apply.
 *
 * Measured on Zen 5 rather than assumed: these loops are bound by their
 * zmm loads and shuffles, not by arithmetic. So the palette is read with
 * plain loads at byte offsets, and LBS's weights as floats, both made 16 at a
 * time for the next block while this one runs (SkinAvx512Stage: made for the
 * block itself, the zmm stores forwarded to the 4-byte loads right after
 * stall it, 10-25% slower); the group loops are unrolled so that nothing is
 * spilled; Vec3 streams are read and written 48 floats (16 vertices) at a
 * time and rearranged with two-source permutes: no masked stores, nothing
 * past the block. A palette that is not 64-byte aligned costs about 10%
 * (its Mat4 loads straddle cache lines); copying a misaligned one here would
 * win that back but made the loops 7% slower for every palette, so callers
 * align theirs (skin.h). The last block goes through SKIN_FAST_FOR_BLOCKS'
 * padded copy; nothing is allocated.
 */
#include "skin/skin_fast.h"

#include <immintrin.h>

#define SKIN_AVX512_INLINE inline __attribute__((always_inline))

#define SKIN_AVX512_LANES 16 /* vertices a block */
#define SKIN_AVX512_GROUPS 4 /* of four vertices, vertex i of a group in 128-bit lane i */
#define SKIN_AVX512_PER_BLOCK (SKIN_AVX512_LANES * SKIN_MAX_INFLUENCES)

_Static_assert(SKIN_AVX512_LANES <= SKIN_FAST_MAX_LANES, "the padded tail holds a block");

/* Byte offsets into the palette of a block's 64 influences (vertex v,
 * influence k at 4v + k): joint << shift, 16 at a time. */
static SKIN_AVX512_INLINE void skin_avx512_offsets(const uint8_t *joints, int shift, uint32_t *off)
{
    for (int q = 0; q < SKIN_AVX512_PER_BLOCK; q += 16) {
        __m512i j =
            _mm512_cvtepu8_epi32(_mm_loadu_si128((const __m128i *)(const void *)(joints + q)));
        _mm512_storeu_si512((void *)(off + q), _mm512_slli_epi32(j, (unsigned)shift));
    }
}

/* Group g's sixteen unorm16 weights as integers in float lanes:
 * [a0 a1 a2 a3 | b0 .. | c0 .. | d0 ..]. */
static SKIN_AVX512_INLINE __m512 skin_avx512_weights_unorm(const uint16_t *w)
{
    return _mm512_cvtepi32_ps(
        _mm512_cvtepu16_epi32(_mm256_loadu_si256((const __m256i *)(const void *)w)));
}

/* The palette entry at byte offset o. */
static SKIN_AVX512_INLINE const float *skin_avx512_at(const char *palette, uint32_t o)
{
    return (const float *)(const void *)(palette + o);
}

/* What a block's kernel reads by index, prepared one block ahead (so that
 * its stores have long retired when the kernel loads from them: forwarding a
 * zmm store to a 4-byte load is slow): the influences' palette offsets and,
 * for LBS, the weights as floats. */
typedef struct SkinAvx512Stage {
    uint32_t off[SKIN_AVX512_PER_BLOCK];
    float w[SKIN_AVX512_PER_BLOCK];
} SkinAvx512Stage;

static SKIN_AVX512_INLINE void skin_avx512_stage(SkinAvx512Stage *st, SkinFastBlock b, int shift,
                                                 int weights, int opaque)
{
    skin_avx512_offsets(b.joints, shift, st->off);
    if (weights)
        for (int q = 0; q < SKIN_AVX512_PER_BLOCK; q += 16)
            _mm512_storeu_ps(st->w + q, _mm512_mul_ps(skin_avx512_weights_unorm(b.weights + q),
                                                      _mm512_set1_ps(SKIN_WEIGHT_SCALE)));
    /* The kernel must load these from memory: GCC 12 has been seen turning
     * DQS's loads back into 64 lane extracts of the stored vectors, which
     * costs more than it saves (LBS measured faster left alone). */
    if (opaque)
        __asm__("" : "+m"(*st));
}

/* Stages st[i & 1] hold block i; the first block stages itself, every block
 * stages the next one. opaque: see skin_avx512_stage. */
static SKIN_AVX512_INLINE void skin_avx512_stage_ahead(SkinAvx512Stage *st, int i, SkinFastBlock b,
                                                       const SkinFastBlock *next, int shift,
                                                       int weights, int opaque)
{
    if (i == 0)
        skin_avx512_stage(&st[0], b, shift, weights, opaque);
    if (next)
        skin_avx512_stage(&st[(i + 1) & 1], *next, shift, weights, opaque);
}

/* ---- Rigid and LBS ---- */

/* The blended matrix of one vertex, sum_k w_k M_k: its four columns in one
 * zmm. o: its four byte offsets; w: its four weights as floats. */
static SKIN_AVX512_INLINE __m512 skin_avx512_blend(const char *palette, const uint32_t *o,
                                                   const float *w, int influences)
{
    __m512 m = _mm512_loadu_ps(skin_avx512_at(palette, o[0]));
    if (influences == 1)
        return m;
    __m512 wi = _mm512_broadcast_f32x4(_mm_loadu_ps(w));
    m = _mm512_mul_ps(m, _mm512_permute_ps(wi, 0x00));
    m = _mm512_fmadd_ps(_mm512_loadu_ps(skin_avx512_at(palette, o[1])), _mm512_permute_ps(wi, 0x55),
                        m);
    m = _mm512_fmadd_ps(_mm512_loadu_ps(skin_avx512_at(palette, o[2])), _mm512_permute_ps(wi, 0xAA),
                        m);
    m = _mm512_fmadd_ps(_mm512_loadu_ps(skin_avx512_at(palette, o[3])), _mm512_permute_ps(wi, 0xFF),
                        m);
    return m;
}

/* Twelve floats (a group's four Vec3s) as [x_a x4 | x_b x4 | x_c x4 | x_d x4]
 * and the same for y and z. */
static SKIN_AVX512_INLINE void skin_avx512_splat3(const float *p, __m512 *x, __m512 *y, __m512 *z)
{
    const __m512i ix = _mm512_setr_epi32(0, 0, 0, 0, 3, 3, 3, 3, 6, 6, 6, 6, 9, 9, 9, 9);
    const __m512i one = _mm512_set1_epi32(1);
    __m512 v = _mm512_maskz_loadu_ps(0x0FFF, p);
    *x = _mm512_permutexvar_ps(ix, v);
    *y = _mm512_permutexvar_ps(_mm512_add_epi32(ix, one), v);
    *z = _mm512_permutexvar_ps(_mm512_add_epi32(ix, _mm512_add_epi32(one, one)), v);
}

/* Four groups' results, [x y z ? | x y z ? | ...] for vertices 0..15 of the
 * block, stored as 16 Vec3s (48 floats, three full stores). */
static SKIN_AVX512_INLINE void skin_avx512_store_groups(float *out, const __m512 *r)
{
    /* Output float f = 3 v + c comes from group v / 4, lane v % 4, element c;
     * store i draws on groups i and i + 1 (index 16 + e is the second). */
    const __m512i i0 = _mm512_setr_epi32(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 16, 17, 18, 20);
    const __m512i i1 =
        _mm512_setr_epi32(5, 6, 8, 9, 10, 12, 13, 14, 16, 17, 18, 20, 21, 22, 24, 25);
    const __m512i i2 =
        _mm512_setr_epi32(10, 12, 13, 14, 16, 17, 18, 20, 21, 22, 24, 25, 26, 28, 29, 30);
    _mm512_storeu_ps(out, _mm512_permutex2var_ps(r[0], i0, r[1]));
    _mm512_storeu_ps(out + 16, _mm512_permutex2var_ps(r[1], i1, r[2]));
    _mm512_storeu_ps(out + 32, _mm512_permutex2var_ps(r[2], i2, r[3]));
}

/* The four groups' normals [x y z 0 | ...] scaled to unit length: the
 * squared lengths of all 16 in one register (an in-lane transpose and add,
 * lane i of the result = [|n| of group 0, 1, 2, 3 at lane i]), rsqrt14 and a
 * Newton step y (1.5 - 0.5 d y^2) (about 2e-7), and each group's factor
 * broadcast back within its lanes. */
static SKIN_AVX512_INLINE void skin_avx512_normalize_groups(__m512 *n)
{
    __m512 d0 = _mm512_mul_ps(n[0], n[0]), d1 = _mm512_mul_ps(n[1], n[1]);
    __m512 d2 = _mm512_mul_ps(n[2], n[2]), d3 = _mm512_mul_ps(n[3], n[3]);
    __m512 s01 = _mm512_add_ps(_mm512_unpacklo_ps(d0, d1), _mm512_unpackhi_ps(d0, d1));
    __m512 s23 = _mm512_add_ps(_mm512_unpacklo_ps(d2, d3), _mm512_unpackhi_ps(d2, d3));
    __m512 d = _mm512_add_ps(_mm512_shuffle_ps(s01, s23, 0x44), _mm512_shuffle_ps(s01, s23, 0xEE));
    d = _mm512_max_ps(d, _mm512_set1_ps(1e-30f));
    __m512 g = _mm512_rsqrt14_ps(d);
    __m512 hd = _mm512_mul_ps(_mm512_set1_ps(0.5f), d);
    g = _mm512_mul_ps(g, _mm512_fnmadd_ps(_mm512_mul_ps(hd, g), g, _mm512_set1_ps(1.5f)));
    n[0] = _mm512_mul_ps(n[0], _mm512_permute_ps(g, 0x00));
    n[1] = _mm512_mul_ps(n[1], _mm512_permute_ps(g, 0x55));
    n[2] = _mm512_mul_ps(n[2], _mm512_permute_ps(g, 0xAA));
    n[3] = _mm512_mul_ps(n[3], _mm512_permute_ps(g, 0xFF));
}

/* Rigid (influences 1) and LBS (4) for 16 vertices. */
static SKIN_AVX512_INLINE void skin_avx512_mat_block(const Mat4 *restrict palette, SkinFastBlock b,
                                                     const SkinAvx512Stage *st, int influences,
                                                     int normals)
{
    const char *pal = (const char *)palette;
    const uint32_t *off = st->off;
    const float *w = st->w;
    __m512 pos[SKIN_AVX512_GROUPS], nrm[SKIN_AVX512_GROUPS];
#pragma GCC unroll 4
    for (int g = 0; g < SKIN_AVX512_GROUPS; g++) {
        const int q = 16 * g, k = SKIN_MAX_INFLUENCES;
        __m512 ma = skin_avx512_blend(pal, off + q, w + q, influences);
        __m512 mb = skin_avx512_blend(pal, off + q + k, w + q + k, influences);
        __m512 mc = skin_avx512_blend(pal, off + q + 2 * k, w + q + 2 * k, influences);
        __m512 md = skin_avx512_blend(pal, off + q + 3 * k, w + q + 3 * k, influences);
        /* [a.c0 a.c1 b.c0 b.c1], [a.c2 a.c3 b.c2 b.c3], the same for c, d;
         * then column j of all four: [a.cj | b.cj | c.cj | d.cj]. */
        __m512 t0 = _mm512_shuffle_f32x4(ma, mb, 0x44), t1 = _mm512_shuffle_f32x4(ma, mb, 0xEE);
        __m512 t2 = _mm512_shuffle_f32x4(mc, md, 0x44), t3 = _mm512_shuffle_f32x4(mc, md, 0xEE);
        __m512 c0 = _mm512_shuffle_f32x4(t0, t2, 0x88), c1 = _mm512_shuffle_f32x4(t0, t2, 0xDD);
        __m512 c2 = _mm512_shuffle_f32x4(t1, t3, 0x88), c3 = _mm512_shuffle_f32x4(t1, t3, 0xDD);
        __m512 x, y, z;
        skin_avx512_splat3(b.position + 12 * g, &x, &y, &z);
        pos[g] = _mm512_fmadd_ps(c2, z, _mm512_fmadd_ps(c1, y, _mm512_fmadd_ps(c0, x, c3)));
        if (normals) {
            skin_avx512_splat3(b.normal + 12 * g, &x, &y, &z);
            nrm[g] = _mm512_fmadd_ps(c2, z, _mm512_fmadd_ps(c1, y, _mm512_mul_ps(c0, x)));
        }
    }
    skin_avx512_store_groups(b.out_position, pos);
    if (normals) {
        skin_avx512_normalize_groups(nrm);
        skin_avx512_store_groups(b.out_normal, nrm);
    }
}

static SKIN_AVX512_INLINE void skin_avx512_mat(const Skin *s, const Mat4 *restrict palette,
                                               Vec3 *restrict out_position,
                                               Vec3 *restrict out_normal, int influences,
                                               int normals)
{
    SkinAvx512Stage st[2];
    SKIN_FAST_FOR_BLOCKS(s, out_position, normals ? out_normal : NULL, SKIN_AVX512_LANES, i, b,
                         next, {
                             skin_avx512_stage_ahead(st, i, b, next, 6, influences > 1, 0);
                             skin_avx512_mat_block(palette, b, &st[i & 1], influences, normals);
                         });
}

/* ---- DQS ---- */

/* The block's lanes for DQS: the in-lane transpose puts vertex 4 g + i
 * (group g, lane i) in element 4 i + g, a permutation that is its own
 * inverse. 16 Vec3s to x, y, z in that order: element e is float
 * 3 * vertex(e) + c of the three loads; the entries >= 32 (in the mask) come
 * from the third. */
static SKIN_AVX512_INLINE void skin_avx512_load_soa(const float *p, __m512 *x, __m512 *y, __m512 *z)
{
    const __m512i ix =
        _mm512_setr_epi32(0, 12, 24, 36, 3, 15, 27, 39, 6, 18, 30, 42, 9, 21, 33, 45);
    const __m512i one = _mm512_set1_epi32(1);
    const __m512i iy = _mm512_add_epi32(ix, one), iz = _mm512_add_epi32(iy, one);
    __m512 l0 = _mm512_loadu_ps(p), l1 = _mm512_loadu_ps(p + 16), l2 = _mm512_loadu_ps(p + 32);
    *x = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(l0, ix, l1), 0xC888, ix, l2);
    *y = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(l0, iy, l1), 0xC888, iy, l2);
    *z = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(l0, iz, l1), 0xCC88, iz, l2);
}

/* x, y, z in that order back to 16 Vec3s: output float 3 v + c is element
 * vertex(v) of x (index e), y (16 + e) or z (e, in the mask). */
static SKIN_AVX512_INLINE void skin_avx512_store_soa(float *p, __m512 x, __m512 y, __m512 z)
{
    const __m512i i0 = _mm512_setr_epi32(0, 16, 0, 4, 20, 4, 8, 24, 8, 12, 28, 12, 1, 17, 1, 5);
    const __m512i i1 = _mm512_setr_epi32(21, 5, 9, 25, 9, 13, 29, 13, 2, 18, 2, 6, 22, 6, 10, 26);
    const __m512i i2 =
        _mm512_setr_epi32(10, 14, 30, 14, 3, 19, 3, 7, 23, 7, 11, 27, 11, 15, 31, 15);
    _mm512_storeu_ps(p,
                     _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(x, i0, y), 0x4924, i0, z));
    _mm512_storeu_ps(p + 16,
                     _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(x, i1, y), 0x2492, i1, z));
    _mm512_storeu_ps(p + 32,
                     _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(x, i2, y), 0x9249, i2, z));
}

/* In-lane 4 x 4 transpose: lane i of (x, y, z, w) gets component x, y, z, w
 * of lane i of g0, g1, g2, g3. */
static SKIN_AVX512_INLINE void skin_avx512_transpose_lanes(const __m512 *g, __m512 *x, __m512 *y,
                                                           __m512 *z, __m512 *w)
{
    __m512 t0 = _mm512_unpacklo_ps(g[0], g[1]), t1 = _mm512_unpackhi_ps(g[0], g[1]);
    __m512 t2 = _mm512_unpacklo_ps(g[2], g[3]), t3 = _mm512_unpackhi_ps(g[2], g[3]);
    *x = _mm512_shuffle_ps(t0, t2, 0x44);
    *y = _mm512_shuffle_ps(t0, t2, 0xEE);
    *z = _mm512_shuffle_ps(t1, t3, 0x44);
    *w = _mm512_shuffle_ps(t1, t3, 0xEE);
}

/* One group's blend, real parts [r_a | r_b | r_c | r_d] and dual parts the
 * same, each influence flipped into its vertex's first one's hemisphere.
 * o: the group's 16 byte offsets; w: its 16 weights. The weights stay unorm16
 * integers: k = 2 / |r|^2 below is scale-free. */
static SKIN_AVX512_INLINE void skin_avx512_dq_group(const char *palette, const uint32_t *o,
                                                    const uint16_t *w, __m512 *real, __m512 *dual)
{
    __m512 r[SKIN_MAX_INFLUENCES], d[SKIN_MAX_INFLUENCES];
    for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
        __m512 ab = _mm512_insertf32x8(
            _mm512_castps256_ps512(_mm256_loadu_ps(skin_avx512_at(palette, o[k]))),
            _mm256_loadu_ps(skin_avx512_at(palette, o[4 + k])), 1);
        __m512 cd = _mm512_insertf32x8(
            _mm512_castps256_ps512(_mm256_loadu_ps(skin_avx512_at(palette, o[8 + k]))),
            _mm256_loadu_ps(skin_avx512_at(palette, o[12 + k])), 1);
        r[k] = _mm512_shuffle_f32x4(ab, cd, 0x88);
        d[k] = _mm512_shuffle_f32x4(ab, cd, 0xDD);
    }
    /* [0, r0.r1, r0.r2, r0.r3] in each vertex's lane, beside its weights. */
    __m512 p1 = _mm512_mul_ps(r[0], r[1]), p2 = _mm512_mul_ps(r[0], r[2]);
    __m512 p3 = _mm512_mul_ps(r[0], r[3]), zero = _mm512_setzero_ps();
    __m512 s01 = _mm512_add_ps(_mm512_unpacklo_ps(zero, p1), _mm512_unpackhi_ps(zero, p1));
    __m512 s23 = _mm512_add_ps(_mm512_unpacklo_ps(p2, p3), _mm512_unpackhi_ps(p2, p3));
    __m512 dots =
        _mm512_add_ps(_mm512_shuffle_ps(s01, s23, 0x44), _mm512_shuffle_ps(s01, s23, 0xEE));
    /* w ^ (dots & sign): a weight takes its dot product's sign. */
    __m512 wv = _mm512_castsi512_ps(_mm512_ternarylogic_epi32(
        _mm512_castps_si512(skin_avx512_weights_unorm(w)), _mm512_castps_si512(dots),
        _mm512_set1_epi32((int)0x80000000u), 0x78));
    __m512 w0 = _mm512_permute_ps(wv, 0x00), w1 = _mm512_permute_ps(wv, 0x55);
    __m512 w2 = _mm512_permute_ps(wv, 0xAA), w3 = _mm512_permute_ps(wv, 0xFF);
    *real = _mm512_fmadd_ps(
        w3, r[3], _mm512_fmadd_ps(w2, r[2], _mm512_fmadd_ps(w1, r[1], _mm512_mul_ps(w0, r[0]))));
    *dual = _mm512_fmadd_ps(
        w3, d[3], _mm512_fmadd_ps(w2, d[2], _mm512_fmadd_ps(w1, d[1], _mm512_mul_ps(w0, d[0]))));
}

SKIN_FAST_DQ_APPLY(__m512, skin_avx512_dq_apply)

/* 16 vertices: blend by groups, transpose into 16 lanes, normalise and apply. */
static SKIN_AVX512_INLINE void skin_avx512_dq_block(const DQuat *restrict palette,
                                                    SkinFastBlock blk, const SkinAvx512Stage *st,
                                                    int normals)
{
    const char *pal = (const char *)palette;
    const uint32_t *off = st->off;
    __m512 real[SKIN_AVX512_GROUPS], dual[SKIN_AVX512_GROUPS];
#pragma GCC unroll 4
    for (int g = 0; g < SKIN_AVX512_GROUPS; g++)
        skin_avx512_dq_group(pal, off + 16 * g, blk.weights + 16 * g, &real[g], &dual[g]);
    __m512 rx, ry, rz, rw, dx, dy, dz, dw;
    skin_avx512_transpose_lanes(real, &rx, &ry, &rz, &rw);
    skin_avx512_transpose_lanes(dual, &dx, &dy, &dz, &dw);

    __m512 x, y, z, nx = _mm512_setzero_ps(), ny = nx, nz = nx;
    skin_avx512_load_soa(blk.position, &x, &y, &z);
    if (normals)
        skin_avx512_load_soa(blk.normal, &nx, &ny, &nz);
    skin_avx512_dq_apply(rx, ry, rz, rw, dx, dy, dz, dw, &x, &y, &z, &nx, &ny, &nz, normals);
    skin_avx512_store_soa(blk.out_position, x, y, z);
    if (normals)
        skin_avx512_store_soa(blk.out_normal, nx, ny, nz);
}

static SKIN_AVX512_INLINE void skin_avx512_dq(const Skin *s, const DQuat *restrict palette,
                                              Vec3 *restrict out_position,
                                              Vec3 *restrict out_normal, int normals)
{
    SkinAvx512Stage st[2];
    SKIN_FAST_FOR_BLOCKS(s, out_position, normals ? out_normal : NULL, SKIN_AVX512_LANES, i, b,
                         next, {
                             skin_avx512_stage_ahead(st, i, b, next, 5, 0, 1);
                             skin_avx512_dq_block(palette, b, &st[i & 1], normals);
                         });
}

SKIN_FAST_ENTRY_POINTS(avx512, skin_avx512_mat, skin_avx512_dq)
