/* skin_avx2: the AVX2 + FMA skinning path (x86-64; chosen at run time).
 *
 * This file alone is compiled with -mavx2 -mfma; skin_kernels runs it only
 * after the CPU has said it has both. Skinning does not feed the simulation
 * (hits use the bones), so fused multiply-adds are welcome here.
 *
 * Rigid and LBS, two vertices at a time: a column-major Mat4 is two ymm
 * registers, [c0 | c1] and [c2 | c3], so blending four palette matrices is
 * eight multiply-adds with the weights broadcast, and M p is
 * [c0|c1] * [x x x x|y y y y] + [c2|c3] * [z z z z|1 1 1 1] with the two halves
 * added. DQS, eight vertices at a time: a dual quaternion is one ymm register,
 * so each vertex's blend is four multiply-adds (signs from the dot products of
 * the real parts); the eight blends are transposed into structure-of-arrays
 * form and normalised and applied in eight lanes at once.
 *
 * The loops are bound by instruction count (about 45 a vertex for LBS with
 * normals, at close to four a cycle), so the code counts instructions: two
 * vertices share each weight conversion, reduction and renormalisation, the
 * weights stay unorm16 integers (one multiply of the positions undoes that;
 * normals and DQS normalise it away), and x86 has no cheap gathers here, so
 * the palette is read with plain loads by joint index.
 *
 * Vec3 streams are read and written 16 bytes at a time: a load takes the next
 * vertex's x along (ignored), a store writes junk into the next vertex's x,
 * which the next store overwrites. So the last vertices go through padded
 * copies (SKIN_FAST_FOR_BLOCKS), never past the end of a stream.
 */
#include "skin/skin_fast.h"

#include <immintrin.h>

#define SKIN_AVX2_ALWAYS_INLINE inline __attribute__((always_inline))

/* A vertex's four weights as floats, left SKIN_WEIGHT_ONE times too large:
 * DQS normalises the blend anyway (k = 2 / |r|^2 is scale-free), so the
 * scale would be a multiply for nothing. */
static SKIN_AVX2_ALWAYS_INLINE __m128 skin_avx2_weights_unorm(const uint16_t *w)
{
    return _mm_cvtepi32_ps(_mm_cvtepu16_epi32(_mm_loadl_epi64((const __m128i *)(const void *)w)));
}

/* Lane k of w in all eight lanes. */
static SKIN_AVX2_ALWAYS_INLINE __m256 skin_avx2_lane(__m128 w, int k)
{
    return _mm256_permutevar8x32_ps(_mm256_castps128_ps256(w), _mm256_set1_epi32(k));
}

#define SKIN_AVX2_LANES 8

/* x, y, z lanes from eight [x y z ?] registers. */
static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_soa(const __m128 *v, __m256 *x, __m256 *y, __m256 *z)
{
    __m256 t0 = _mm256_insertf128_ps(_mm256_castps128_ps256(v[0]), v[4], 1);
    __m256 t1 = _mm256_insertf128_ps(_mm256_castps128_ps256(v[1]), v[5], 1);
    __m256 t2 = _mm256_insertf128_ps(_mm256_castps128_ps256(v[2]), v[6], 1);
    __m256 t3 = _mm256_insertf128_ps(_mm256_castps128_ps256(v[3]), v[7], 1);
    __m256 u0 = _mm256_unpacklo_ps(t0, t1), u1 = _mm256_unpackhi_ps(t0, t1);
    __m256 u2 = _mm256_unpacklo_ps(t2, t3), u3 = _mm256_unpackhi_ps(t2, t3);
    *x = _mm256_shuffle_ps(u0, u2, 0x44);
    *y = _mm256_shuffle_ps(u0, u2, 0xEE);
    *z = _mm256_shuffle_ps(u1, u3, 0x44);
}

/* Eight Vec3s (and one float beyond) into x, y, z lanes. */
static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_load_soa(const float *p, __m256 *x, __m256 *y,
                                                       __m256 *z)
{
    __m128 v[SKIN_AVX2_LANES];
    for (int i = 0; i < SKIN_AVX2_LANES; i++)
        v[i] = _mm_loadu_ps(p + 3 * i);
    skin_avx2_soa(v, x, y, z);
}

/* x, y, z lanes back to eight Vec3s (and junk in one float beyond), in
 * ascending order so that each store's junk is overwritten by the next. */
static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_store_aos(float *p, __m256 x, __m256 y, __m256 z)
{
    __m256 u0 = _mm256_unpacklo_ps(x, y), u1 = _mm256_unpackhi_ps(x, y);
    __m256 u2 = _mm256_unpacklo_ps(z, z), u3 = _mm256_unpackhi_ps(z, z);
    __m256 v0 = _mm256_shuffle_ps(u0, u2, 0x44), v1 = _mm256_shuffle_ps(u0, u2, 0xEE);
    __m256 v2 = _mm256_shuffle_ps(u1, u3, 0x44), v3 = _mm256_shuffle_ps(u1, u3, 0xEE);
    _mm_storeu_ps(p, _mm256_castps256_ps128(v0));
    _mm_storeu_ps(p + 3, _mm256_castps256_ps128(v1));
    _mm_storeu_ps(p + 6, _mm256_castps256_ps128(v2));
    _mm_storeu_ps(p + 9, _mm256_castps256_ps128(v3));
    _mm_storeu_ps(p + 12, _mm256_extractf128_ps(v0, 1));
    _mm_storeu_ps(p + 15, _mm256_extractf128_ps(v1, 1));
    _mm_storeu_ps(p + 18, _mm256_extractf128_ps(v2, 1));
    _mm_storeu_ps(p + 21, _mm256_extractf128_ps(v3, 1));
}

/* The blended matrix of one vertex as [c0 | c1], [c2 | c3]; w holds its four
 * weights in lanes first .. first + 3 (raw unorm16 values, see
 * skin_avx2_mat_block). */
static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_blend_mat(const Mat4 *restrict palette,
                                                        const uint8_t *j, __m256 w, int first,
                                                        int influences, __m256 *a01, __m256 *a23)
{
    const float *m0 = palette[j[0]].m;
    if (influences == 1) {
        *a01 = _mm256_loadu_ps(m0);
        *a23 = _mm256_loadu_ps(m0 + 8);
        return;
    }
    const float *m1 = palette[j[1]].m, *m2 = palette[j[2]].m, *m3 = palette[j[3]].m;
    __m256 wk = _mm256_permutevar8x32_ps(w, _mm256_set1_epi32(first));
    __m256 lo = _mm256_mul_ps(wk, _mm256_loadu_ps(m0));
    __m256 hi = _mm256_mul_ps(wk, _mm256_loadu_ps(m0 + 8));
    wk = _mm256_permutevar8x32_ps(w, _mm256_set1_epi32(first + 1));
    lo = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m1), lo);
    hi = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m1 + 8), hi);
    wk = _mm256_permutevar8x32_ps(w, _mm256_set1_epi32(first + 2));
    lo = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m2), lo);
    hi = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m2 + 8), hi);
    wk = _mm256_permutevar8x32_ps(w, _mm256_set1_epi32(first + 3));
    *a01 = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m3), lo);
    *a23 = _mm256_fmadd_ps(wk, _mm256_loadu_ps(m3 + 8), hi);
}

/* M v for two vertices at once: [x'y'z'w' of the first | of the second].
 * v points at [x y z ?]; last is 1 for a point, 0 for a direction. */
static SKIN_AVX2_ALWAYS_INLINE __m256 skin_avx2_apply2(__m256 a01, __m256 a23, __m256 b01,
                                                       __m256 b23, const float *va, const float *vb,
                                                       __m128 last)
{
    const __m256i xy = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
    const __m256i zw = _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
    __m256 pa = _mm256_castps128_ps256(_mm_blend_ps(_mm_loadu_ps(va), last, 0x8));
    __m256 pb = _mm256_castps128_ps256(_mm_blend_ps(_mm_loadu_ps(vb), last, 0x8));
    __m256 ra = _mm256_fmadd_ps(a23, _mm256_permutevar8x32_ps(pa, zw),
                                _mm256_mul_ps(a01, _mm256_permutevar8x32_ps(pa, xy)));
    __m256 rb = _mm256_fmadd_ps(b23, _mm256_permutevar8x32_ps(pb, zw),
                                _mm256_mul_ps(b01, _mm256_permutevar8x32_ps(pb, xy)));
    return _mm256_add_ps(_mm256_permute2f128_ps(ra, rb, 0x20),
                         _mm256_permute2f128_ps(ra, rb, 0x31));
}

/* Rigid and LBS for eight vertices, two at a time: both blends, then both
 * positions and both normals in one register each (renormalised there). */
static SKIN_AVX2_ALWAYS_INLINE void
skin_avx2_mat_block(const Mat4 *restrict palette, SkinFastBlock b, int influences, int normals)
{
    for (int i = 0; i < SKIN_AVX2_LANES; i += 2) {
        const int k = SKIN_MAX_INFLUENCES;
        /* Both vertices' weights at once, left as unorm16 integers: the
         * blended matrices come out SKIN_WEIGHT_ONE times too large, which
         * one multiply of the two positions undoes and the normals'
         * renormalisation ignores. */
        __m256 w = _mm256_setzero_ps();
        if (influences > 1)
            w = _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(
                _mm_loadu_si128((const __m128i *)(const void *)(b.weights + k * i))));
        __m256 a01, a23, b01, b23;
        skin_avx2_blend_mat(palette, b.joints + k * i, w, 0, influences, &a01, &a23);
        skin_avx2_blend_mat(palette, b.joints + k * (i + 1), w, 4, influences, &b01, &b23);
        __m256 p = skin_avx2_apply2(a01, a23, b01, b23, b.position + 3 * i,
                                    b.position + 3 * (i + 1), _mm_set1_ps(1.0f));
        if (influences > 1)
            p = _mm256_mul_ps(p, _mm256_set1_ps(SKIN_WEIGHT_SCALE));
        _mm_storeu_ps(b.out_position + 3 * i, _mm256_castps256_ps128(p));
        _mm_storeu_ps(b.out_position + 3 * (i + 1), _mm256_extractf128_ps(p, 1));
        if (normals) {
            __m256 n = skin_avx2_apply2(a01, a23, b01, b23, b.normal + 3 * i,
                                        b.normal + 3 * (i + 1), _mm_setzero_ps());
            /* |n|^2 in every lane of each half (w is 0), in-lane shuffles only. */
            __m256 d = _mm256_mul_ps(n, n);
            d = _mm256_add_ps(d, _mm256_permute_ps(d, 0xB1));
            d = _mm256_add_ps(d, _mm256_permute_ps(d, 0x4E));
            d = _mm256_max_ps(d, _mm256_set1_ps(1e-30f));
            /* rsqrt's 12 bits and one Newton step, y (1.5 - 0.5 d y^2): about 2e-7. */
            __m256 g = _mm256_rsqrt_ps(d);
            __m256 hd = _mm256_mul_ps(_mm256_set1_ps(0.5f), d);
            g = _mm256_mul_ps(g, _mm256_fnmadd_ps(_mm256_mul_ps(hd, g), g, _mm256_set1_ps(1.5f)));
            n = _mm256_mul_ps(n, g);
            _mm_storeu_ps(b.out_normal + 3 * i, _mm256_castps256_ps128(n));
            _mm_storeu_ps(b.out_normal + 3 * (i + 1), _mm256_extractf128_ps(n, 1));
        }
    }
}

static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_mat(const Skin *s, const Mat4 *restrict palette,
                                                  Vec3 *restrict out_position,
                                                  Vec3 *restrict out_normal, int influences,
                                                  int normals)
{
    SKIN_FAST_FOR_BLOCKS(s, out_position, normals ? out_normal : NULL, SKIN_AVX2_LANES, i, b, next,
                         skin_avx2_mat_block(palette, b, influences, normals));
}

/* ---- DQS ---- */

/* One vertex's blend of its four dual quaternions, [real | dual]. */
static SKIN_AVX2_ALWAYS_INLINE __m256 skin_avx2_dq_blend(const DQuat *restrict palette,
                                                         const uint8_t *j, const uint16_t *w)
{
    __m256 q0 = _mm256_loadu_ps(&palette[j[0]].real.x);
    __m256 q1 = _mm256_loadu_ps(&palette[j[1]].real.x);
    __m256 q2 = _mm256_loadu_ps(&palette[j[2]].real.x);
    __m256 q3 = _mm256_loadu_ps(&palette[j[3]].real.x);
    __m128 r0 = _mm256_castps256_ps128(q0);
    /* [r0.r0, r0.r1, r0.r2, r0.r3]: the first is >= 0, the others' signs say
     * which influences sit in the other hemisphere. */
    __m128 dots =
        _mm_hadd_ps(_mm_hadd_ps(_mm_mul_ps(r0, r0), _mm_mul_ps(r0, _mm256_castps256_ps128(q1))),
                    _mm_hadd_ps(_mm_mul_ps(r0, _mm256_castps256_ps128(q2)),
                                _mm_mul_ps(r0, _mm256_castps256_ps128(q3))));
    __m128 wv = skin_avx2_weights_unorm(w);
    wv = _mm_xor_ps(wv, _mm_and_ps(dots, _mm_set1_ps(-0.0f)));
    __m256 lo =
        _mm256_fmadd_ps(skin_avx2_lane(wv, 1), q1, _mm256_mul_ps(skin_avx2_lane(wv, 0), q0));
    __m256 hi =
        _mm256_fmadd_ps(skin_avx2_lane(wv, 3), q3, _mm256_mul_ps(skin_avx2_lane(wv, 2), q2));
    return _mm256_add_ps(lo, hi);
}

SKIN_FAST_DQ_APPLY(__m256, skin_avx2_dq_apply)

/* Eight vertices: blend each, transpose, then normalise and apply in lanes. */
static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_dq_block(const DQuat *restrict palette,
                                                       SkinFastBlock blk, int normals)
{
    __m256 b[SKIN_AVX2_LANES];
    for (int i = 0; i < SKIN_AVX2_LANES; i++)
        b[i] = skin_avx2_dq_blend(palette, blk.joints + SKIN_MAX_INFLUENCES * i,
                                  blk.weights + SKIN_MAX_INFLUENCES * i);
    /* 8 x 8 transpose: lane i of component c is vertex i's b[i][c]. */
    __m256 t0 = _mm256_unpacklo_ps(b[0], b[1]), t1 = _mm256_unpackhi_ps(b[0], b[1]);
    __m256 t2 = _mm256_unpacklo_ps(b[2], b[3]), t3 = _mm256_unpackhi_ps(b[2], b[3]);
    __m256 t4 = _mm256_unpacklo_ps(b[4], b[5]), t5 = _mm256_unpackhi_ps(b[4], b[5]);
    __m256 t6 = _mm256_unpacklo_ps(b[6], b[7]), t7 = _mm256_unpackhi_ps(b[6], b[7]);
    __m256 s0 = _mm256_shuffle_ps(t0, t2, 0x44), s1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    __m256 s2 = _mm256_shuffle_ps(t1, t3, 0x44), s3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    __m256 s4 = _mm256_shuffle_ps(t4, t6, 0x44), s5 = _mm256_shuffle_ps(t4, t6, 0xEE);
    __m256 s6 = _mm256_shuffle_ps(t5, t7, 0x44), s7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    __m256 rx = _mm256_permute2f128_ps(s0, s4, 0x20), dx = _mm256_permute2f128_ps(s0, s4, 0x31);
    __m256 ry = _mm256_permute2f128_ps(s1, s5, 0x20), dy = _mm256_permute2f128_ps(s1, s5, 0x31);
    __m256 rz = _mm256_permute2f128_ps(s2, s6, 0x20), dz = _mm256_permute2f128_ps(s2, s6, 0x31);
    __m256 rw = _mm256_permute2f128_ps(s3, s7, 0x20), dw = _mm256_permute2f128_ps(s3, s7, 0x31);

    __m256 x, y, z, nx = _mm256_setzero_ps(), ny = nx, nz = nx;
    skin_avx2_load_soa(blk.position, &x, &y, &z);
    if (normals)
        skin_avx2_load_soa(blk.normal, &nx, &ny, &nz);
    skin_avx2_dq_apply(rx, ry, rz, rw, dx, dy, dz, dw, &x, &y, &z, &nx, &ny, &nz, normals);
    skin_avx2_store_aos(blk.out_position, x, y, z);
    if (normals)
        skin_avx2_store_aos(blk.out_normal, nx, ny, nz);
}

static SKIN_AVX2_ALWAYS_INLINE void skin_avx2_dq(const Skin *s, const DQuat *restrict palette,
                                                 Vec3 *restrict out_position,
                                                 Vec3 *restrict out_normal, int normals)
{
    SKIN_FAST_FOR_BLOCKS(s, out_position, normals ? out_normal : NULL, SKIN_AVX2_LANES, i, b, next,
                         skin_avx2_dq_block(palette, b, normals));
}

SKIN_FAST_ENTRY_POINTS(avx2, skin_avx2_mat, skin_avx2_dq)
