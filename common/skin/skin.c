/* skin: the skinned mesh, its palettes, the choice of path, and the plain
 * reference kernels (see skin.h). */
#include "skin/skin.h"

#include "sim/mat4.h"
#include "base/mem.h"
#include "sim/skel.h"
#include "skin/skin_fast.h"
#include "sim/vec3.h"

#include <math.h>
#include <string.h>

_Static_assert(sizeof(Vec3) == 12, "Vec3 streams are tightly packed float x, y, z");
_Static_assert(sizeof(Mat4) == 64, "the palette is std140 mat4s");
_Static_assert(SKIN_MAX_JOINTS == SKEL_MAX_BONES, "a skin has a joint per skeleton bone");
_Static_assert(sizeof(DQuat) == 32, "the DQ palette is pairs of std140 vec4s");
_Static_assert(SKIN_MAX_JOINTS <= 256, "joint indices are uint8");

int skin_init(Skin *s, int vertex_count, int index_count, int joint_count, Err *e)
{
    memset(s, 0, sizeof *s);
    if (vertex_count < 1 || vertex_count > SKIN_MAX_VERTICES)
        return err_set(e, ERR_RANGE, "skin: %d vertices is outside [1, %d]", vertex_count,
                       SKIN_MAX_VERTICES);
    if (index_count < 0 || index_count > 8 * SKIN_MAX_VERTICES || index_count % 3)
        return err_set(e, ERR_RANGE, "skin: %d indices is not whole triangles within [0, %d]",
                       index_count, 8 * SKIN_MAX_VERTICES);
    if (joint_count < 1 || joint_count > SKIN_MAX_JOINTS)
        return err_set(e, ERR_RANGE, "skin: %d joints is outside [1, %d]", joint_count,
                       SKIN_MAX_JOINTS);
    size_t n = (size_t)vertex_count;
    s->position = mem_calloc(n, sizeof *s->position);
    s->normal = mem_calloc(n, sizeof *s->normal);
    s->joints = mem_calloc(n * SKIN_MAX_INFLUENCES, sizeof *s->joints);
    s->weights = mem_calloc(n * SKIN_MAX_INFLUENCES, sizeof *s->weights);
    s->index = index_count ? mem_calloc((size_t)index_count, sizeof *s->index) : NULL;
    if (!s->position || !s->normal || !s->joints || !s->weights || (index_count && !s->index)) {
        skin_free(s);
        return err_set(e, ERR_NOMEM, "skin: out of memory for %d vertices", vertex_count);
    }
    s->vertex_count = vertex_count;
    s->index_count = index_count;
    s->joint_count = joint_count;
    for (int j = 0; j < SKIN_MAX_JOINTS; j++)
        s->inverse_bind[j] = mat4_identity();
    return ERR_OK;
}

void skin_free(Skin *s)
{
    mem_free(s->position);
    mem_free(s->normal);
    mem_free(s->joints);
    mem_free(s->weights);
    mem_free(s->index);
    memset(s, 0, sizeof *s);
}

/* Insertion sort of up to four influences: weight descending, then joint
 * ascending, so equal inputs always give the same order. */
static void skin_sort_influences(int *joint, long *weight, int n)
{
    for (int i = 1; i < n; i++) {
        int j = joint[i];
        long w = weight[i];
        int k = i - 1;
        while (k >= 0 && (weight[k] < w || (weight[k] == w && joint[k] > j))) {
            joint[k + 1] = joint[k];
            weight[k + 1] = weight[k];
            k--;
        }
        joint[k + 1] = j;
        weight[k + 1] = w;
    }
}

int skin_set_influences(Skin *s, int v, const int *joints, const float *weights, int n, Err *e)
{
    if (v < 0 || v >= s->vertex_count)
        return err_set(e, ERR_RANGE, "skin: vertex %d is outside [0, %d)", v, s->vertex_count);
    if (n < 1 || n > SKIN_MAX_INFLUENCES)
        return err_set(e, ERR_RANGE, "skin: vertex %d has %d influences, not 1 to %d", v, n,
                       SKIN_MAX_INFLUENCES);
    double sum = 0.0;
    for (int k = 0; k < n; k++) {
        if (joints[k] < 0 || joints[k] >= s->joint_count)
            return err_set(e, ERR_RANGE, "skin: vertex %d: joint %d is outside [0, %d)", v,
                           joints[k], s->joint_count);
        for (int m = 0; m < k; m++)
            if (joints[m] == joints[k])
                return err_set(e, ERR_INVALID, "skin: vertex %d: joint %d is given twice", v,
                               joints[k]);
        if (!isfinite(weights[k]) || weights[k] < 0.0f)
            return err_set(e, ERR_RANGE, "skin: vertex %d: weight %g is not finite and >= 0", v,
                           (double)weights[k]);
        sum += weights[k];
    }
    if (!(sum > 0.0))
        return err_set(e, ERR_RANGE, "skin: vertex %d: the weights sum to 0", v);
    int joint[SKIN_MAX_INFLUENCES];
    long q[SKIN_MAX_INFLUENCES];
    long total = 0;
    for (int k = 0; k < n; k++) {
        joint[k] = joints[k];
        q[k] = lround((double)weights[k] / sum * SKIN_WEIGHT_ONE);
        total += q[k];
    }
    skin_sort_influences(joint, q, n);
    /* Rounding leaves the sum a few units off; the largest weight absorbs it
     * (it can take it: it is at least a quarter of the whole). */
    q[0] += SKIN_WEIGHT_ONE - total;
    skin_sort_influences(joint, q, n);
    uint8_t *oj = s->joints + (size_t)v * SKIN_MAX_INFLUENCES;
    uint16_t *ow = s->weights + (size_t)v * SKIN_MAX_INFLUENCES;
    for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
        int used = k < n && q[k] > 0;
        oj[k] = (uint8_t)(used ? joint[k] : joint[0]);
        ow[k] = (uint16_t)(used ? q[k] : 0);
    }
    return ERR_OK;
}

int skin_check(const Skin *s, Err *e)
{
    if (s->vertex_count < 1 || s->vertex_count > SKIN_MAX_VERTICES || !s->position || !s->normal ||
        !s->joints || !s->weights)
        return err_set(e, ERR_INVALID, "skin: no vertices");
    if (s->joint_count < 1 || s->joint_count > SKIN_MAX_JOINTS)
        return err_set(e, ERR_RANGE, "skin: %d joints is outside [1, %d]", s->joint_count,
                       SKIN_MAX_JOINTS);
    for (int v = 0; v < s->vertex_count; v++) {
        const uint8_t *j = s->joints + (size_t)v * SKIN_MAX_INFLUENCES;
        const uint16_t *w = s->weights + (size_t)v * SKIN_MAX_INFLUENCES;
        long sum = 0;
        for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
            if (j[k] >= s->joint_count)
                return err_set(e, ERR_RANGE, "skin: vertex %d: joint %d is outside [0, %d)", v,
                               j[k], s->joint_count);
            if (k > 0 && w[k] > w[k - 1])
                return err_set(e, ERR_INVALID, "skin: vertex %d: weights are not sorted", v);
            if (w[k] == 0 && j[k] != j[0])
                return err_set(e, ERR_INVALID,
                               "skin: vertex %d: unused influence %d does not repeat joint %d", v,
                               k, j[0]);
            sum += w[k];
        }
        if (sum != SKIN_WEIGHT_ONE)
            return err_set(e, ERR_INVALID, "skin: vertex %d: weights sum to %ld, not %d", v, sum,
                           SKIN_WEIGHT_ONE);
        float len = vec3_length(s->normal[v]);
        if (!vec3_is_finite(s->position[v]) || !(fabsf(len - 1.0f) < 1e-3f))
            return err_set(e, ERR_RANGE, "skin: vertex %d: position not finite or normal not unit",
                           v);
    }
    if (s->index_count < 0 || s->index_count % 3 || (s->index_count && !s->index))
        return err_set(e, ERR_INVALID, "skin: %d indices is not whole triangles", s->index_count);
    for (int i = 0; i < s->index_count; i++)
        if (s->index[i] >= (uint32_t)s->vertex_count)
            return err_set(e, ERR_RANGE, "skin: index %d = %u is outside [0, %d)", i,
                           (unsigned)s->index[i], s->vertex_count);
    if (s->part_count < 0 || s->part_count > SKIN_MAX_PARTS)
        return err_set(e, ERR_RANGE, "skin: %d parts is outside [0, %d]", s->part_count,
                       SKIN_MAX_PARTS);
    for (int p = 0; p < s->part_count; p++) {
        const SkinPart *pt = &s->part[p];
        if (pt->joint < -1 || pt->joint >= s->joint_count || pt->first_vertex < 0 ||
            pt->vertex_count < 0 || pt->first_vertex + pt->vertex_count > s->vertex_count ||
            pt->first_index < 0 || pt->index_count < 0 ||
            pt->first_index + pt->index_count > s->index_count)
            return err_set(e, ERR_RANGE, "skin: part %d is outside the mesh", p);
    }
    return ERR_OK;
}

float skin_weight_of(const Skin *s, int v, int joint)
{
    const uint8_t *j = s->joints + (size_t)v * SKIN_MAX_INFLUENCES;
    const uint16_t *w = s->weights + (size_t)v * SKIN_MAX_INFLUENCES;
    long sum = 0;
    for (int k = 0; k < SKIN_MAX_INFLUENCES; k++)
        sum += j[k] == joint ? w[k] : 0;
    return (float)sum * SKIN_WEIGHT_SCALE;
}

void skin_set_bind(Skin *s, const Skel *skel)
{
    Mat4 bind[SKEL_MAX_BONES];
    skel_bind_world(skel, bind);
    for (int j = 0; j < s->joint_count && j < skel->count; j++)
        s->inverse_bind[j] = mat4_inverse_rigid(&bind[j]);
}

void skin_palette(const Skin *s, const Mat4 *world, Mat4 *palette)
{
    for (int j = 0; j < s->joint_count; j++)
        palette[j] = mat4_mul(&world[j], &s->inverse_bind[j]);
}

void skin_palette_dq(const Mat4 *palette, int n, DQuat *dq)
{
    for (int j = 0; j < n; j++)
        dq[j] = dquat_from_mat4(&palette[j]);
}

void skin_stream_offsets(int vertex_count, size_t offset[4], size_t *total)
{
    size_t n = vertex_count > 0 ? (size_t)vertex_count : 0;
    offset[0] = 0;
    offset[1] = offset[0] + n * sizeof(Vec3);
    offset[2] = offset[1] + n * sizeof(Vec3);
    offset[3] = offset[2] + n * SKIN_MAX_INFLUENCES * sizeof(uint8_t);
    *total = offset[3] + n * SKIN_MAX_INFLUENCES * sizeof(uint16_t);
}

/* ---- The references: one vertex at a time, each influence's transform
 * applied and the results blended, with the plain helpers. ---- */

void skin_rigid_ref(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal)
{
    for (int v = 0; v < s->vertex_count; v++) {
        const Mat4 *m = &palette[s->joints[(size_t)v * SKIN_MAX_INFLUENCES]];
        out_position[v] = mat4_transform_point(m, s->position[v]);
        if (out_normal)
            out_normal[v] = vec3_normalize(mat4_transform_dir(m, s->normal[v]));
    }
}

void skin_lbs_ref(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal)
{
    for (int v = 0; v < s->vertex_count; v++) {
        Vec3 p = vec3_make(0, 0, 0), n = vec3_make(0, 0, 0);
        for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
            size_t i = (size_t)v * SKIN_MAX_INFLUENCES + (size_t)k;
            const Mat4 *m = &palette[s->joints[i]];
            float w = (float)s->weights[i] * SKIN_WEIGHT_SCALE;
            p = vec3_add(p, vec3_scale(mat4_transform_point(m, s->position[v]), w));
            n = vec3_add(n, vec3_scale(mat4_transform_dir(m, s->normal[v]), w));
        }
        out_position[v] = p;
        if (out_normal)
            out_normal[v] = vec3_normalize(n);
    }
}

/* a + w * b, component by component. */
static Quat skin_quat_axpy(Quat a, float w, Quat b)
{
    return quat_make(a.x + w * b.x, a.y + w * b.y, a.z + w * b.z, a.w + w * b.w);
}

void skin_dqs_ref(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal)
{
    for (int v = 0; v < s->vertex_count; v++) {
        const uint8_t *j = s->joints + (size_t)v * SKIN_MAX_INFLUENCES;
        const uint16_t *wt = s->weights + (size_t)v * SKIN_MAX_INFLUENCES;
        Quat first = palette[j[0]].real;
        DQuat b = {quat_make(0, 0, 0, 0), quat_make(0, 0, 0, 0)};
        for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
            DQuat q = palette[j[k]];
            float w = (float)wt[k] * SKIN_WEIGHT_SCALE;
            if (quat_dot(first, q.real) < 0.0f)
                w = -w; /* the other hemisphere: -q is the same transform */
            b.real = skin_quat_axpy(b.real, w, q.real);
            b.dual = skin_quat_axpy(b.dual, w, q.dual);
        }
        float len = quat_length(b.real);
        float inv = 1.0f / (len > 1e-30f ? len : 1e-30f);
        b.real = skin_quat_axpy(quat_make(0, 0, 0, 0), inv, b.real);
        b.dual = skin_quat_axpy(quat_make(0, 0, 0, 0), inv, b.dual);
        out_position[v] = dquat_transform_point(b, s->position[v]);
        if (out_normal)
            out_normal[v] = vec3_normalize(dquat_transform_dir(b, s->normal[v]));
    }
}

/* ---- Paths ---- */

static const SkinKernels skin_kernels_ref = {"ref", skin_rigid_ref, skin_lbs_ref, skin_dqs_ref};
static const SkinKernels skin_kernels_base = {"baseline", skin_base_rigid, skin_base_lbs,
                                              skin_base_dqs};
#if defined(SKIN_HAVE_AVX2)
static const SkinKernels skin_kernels_avx2 = {"avx2", skin_avx2_rigid, skin_avx2_lbs,
                                              skin_avx2_dqs};
#endif
#if defined(SKIN_HAVE_AVX512)
static const SkinKernels skin_kernels_avx512 = {"avx512", skin_avx512_rigid, skin_avx512_lbs,
                                                skin_avx512_dqs};
#endif

static int skin_cpu_has_avx2(void)
{
#if defined(SKIN_HAVE_AVX2)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return 0;
#endif
}

/* The CPU has the AVX-512 subsets skin_avx512.c is built for, and the OS
 * saves their state. __builtin_cpu_supports reads CPUID once (the compiler's
 * runtime caches it). libgcc and compiler-rt also test XCR0 before they
 * report AVX-512, but their documentation does not promise it (and
 * compiler-rt skips the test on Darwin, which saves zmm state lazily), so
 * XCR0 is read here: bits 1, 2 (SSE, AVX state) and 5, 6, 7 (opmask, upper
 * halves of zmm0-15, zmm16-31) must all be set. XGETBV faults unless CPUID
 * says OSXSAVE; both runtimes report "avx" only after seeing OSXSAVE (they
 * need XCR0 for it), and that is what this relies on. No CPUID of its own:
 * in a virtual machine each one is a trip to the hypervisor (1-3 us here),
 * and this runs at every skin_* call. */
static int skin_cpu_has_avx512(void)
{
#if defined(SKIN_HAVE_AVX512)
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx") || !__builtin_cpu_supports("fma") ||
        !__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq") ||
        !__builtin_cpu_supports("avx512vl") || !__builtin_cpu_supports("avx512bw"))
        return 0;
    unsigned lo, hi;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    (void)hi;
    return (lo & 0xE6u) == 0xE6u;
#else
    return 0;
#endif
}

SkinPath skin_best_path(void)
{
    if (skin_cpu_has_avx512())
        return SKIN_PATH_AVX512;
    return skin_cpu_has_avx2() ? SKIN_PATH_AVX2 : SKIN_PATH_BASELINE;
}

const SkinKernels *skin_kernels(SkinPath path)
{
    if (path == SKIN_PATH_AUTO)
        path = skin_best_path();
    switch (path) {
    case SKIN_PATH_BASELINE: return &skin_kernels_base;
    case SKIN_PATH_REF: return &skin_kernels_ref;
#if defined(SKIN_HAVE_AVX2)
    case SKIN_PATH_AVX2: return skin_cpu_has_avx2() ? &skin_kernels_avx2 : NULL;
#endif
#if defined(SKIN_HAVE_AVX512)
    case SKIN_PATH_AVX512: return skin_cpu_has_avx512() ? &skin_kernels_avx512 : NULL;
#endif
    default: return NULL;
    }
}

void skin_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal)
{
    skin_kernels(SKIN_PATH_AUTO)->rigid(s, palette, out_position, out_normal);
}

void skin_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal)
{
    skin_kernels(SKIN_PATH_AUTO)->lbs(s, palette, out_position, out_normal);
}

void skin_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal)
{
    skin_kernels(SKIN_PATH_AUTO)->dqs(s, palette, out_position, out_normal);
}
