/* test_skin: the skinned mesh's invariants, the palettes, and every fast
 * skinning path against the plain reference on seeded random meshes; LBS
 * against cglm's matrix math; DQS with antipodal quaternions.
 *
 * Tolerance, fast path against reference: 1e-5 absolute. Positions here are
 * below 3 m in magnitude, where a float's half ulp is 1.2e-7; each output is a
 * sum of about ten rounded products in either path, in another order (and with
 * fused multiply-adds on AVX2 and AVX-512), so they can differ by about
 * 10 * 2 * 1.2e-7 = 2.4e-6; normals (unit) also carry the 2e-7 of rsqrt (or
 * rsqrt14) plus a Newton step.
 * 1e-5 keeps a margin of four over that, and is still 10 micrometres: any
 * real mistake (a wrong weight, joint, sign or column) is off by millimetres
 * or more.
 */
#include "test_util.h"

#include "skin/dquat.h"
#include "base/mem.h"
#include "skin/skin.h"

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

#define TOL 1e-5f
#define JOINTS 64

static Vec3 rand_unit(TestRng *r)
{
    for (;;) {
        Vec3 v =
            vec3_make(test_rng_float(r, -1, 1), test_rng_float(r, -1, 1), test_rng_float(r, -1, 1));
        float len = vec3_length(v);
        if (len > 0.1f && len <= 1.0f)
            return vec3_scale(v, 1.0f / len);
    }
}

/* n vertices, random positions and unit normals; influences 1..4 random
 * distinct joints with random weights (some exactly zero). */
static void random_skin(Skin *s, TestRng *r, int n, int max_influences)
{
    Err e;
    assert_int_equal(skin_init(s, n, 0, JOINTS, &e), 0);
    for (int v = 0; v < n; v++) {
        s->position[v] =
            vec3_make(test_rng_float(r, -1, 1), test_rng_float(r, 0, 2), test_rng_float(r, -1, 1));
        s->normal[v] = rand_unit(r);
        int count = 1 + (int)(test_rng_next(r) % (uint64_t)max_influences);
        int j[SKIN_MAX_INFLUENCES];
        float w[SKIN_MAX_INFLUENCES];
        for (int k = 0; k < count; k++) {
            int again;
            do {
                j[k] = (int)(test_rng_next(r) % JOINTS);
                again = 0;
                for (int m = 0; m < k; m++)
                    again |= j[m] == j[k];
            } while (again);
            w[k] = k > 0 && test_rng_next(r) % 8 == 0 ? 0.0f : test_rng_float(r, 0.01f, 1.0f);
        }
        assert_int_equal(skin_set_influences(s, v, j, w, count, &e), 0);
    }
    assert_int_equal(skin_check(s, &e), 0);
}

static void random_palette(TestRng *r, Mat4 *palette)
{
    for (int j = 0; j < JOINTS; j++)
        palette[j] = mat4_from_rt(test_rng_quat(r),
                                  vec3_make(test_rng_float(r, -1, 1), test_rng_float(r, -1, 1),
                                            test_rng_float(r, -1, 1)));
}

/* A DQ palette as a skeleton gives one: rotations within 90 degrees of a common
 * one (so any two are within 180 degrees of each other), each with a random
 * sign, so that the hemisphere alignment is exercised on every vertex. */
static void random_palette_dq(TestRng *r, DQuat *dq)
{
    Quat base = test_rng_quat(r);
    for (int j = 0; j < JOINTS; j++) {
        Quat q =
            quat_mul(base, quat_from_axis_angle(rand_unit(r), test_rng_float(r, -1.57f, 1.57f)));
        dq[j] = dquat_from_rt(q, vec3_make(test_rng_float(r, -1, 1), test_rng_float(r, -1, 1),
                                           test_rng_float(r, -1, 1)));
        if (test_rng_next(r) % 2)
            dq[j] = dquat_neg(dq[j]);
    }
}

static float max_diff(const Vec3 *a, const Vec3 *b, int n)
{
    float d = 0.0f;
    for (int i = 0; i < n; i++) {
        d = fmaxf(d, fabsf(a[i].x - b[i].x));
        d = fmaxf(d, fabsf(a[i].y - b[i].y));
        d = fmaxf(d, fabsf(a[i].z - b[i].z));
    }
    return d;
}

static void test_influences_normalised(void **state)
{
    (void)state;
    Skin s;
    Err e;
    assert_int_equal(skin_init(&s, 4, 0, 8, &e), 0);
    int j[4] = {3, 1, 5, 7};
    float w[4] = {1.0f, 3.0f, 0.0f, 2.0f};
    assert_int_equal(skin_set_influences(&s, 0, j, w, 4, &e), 0);
    /* sorted by weight: 1 (0.5), 7 (1/3), 3 (1/6); the zero repeats the first */
    assert_int_equal(s.joints[0], 1);
    assert_int_equal(s.joints[1], 7);
    assert_int_equal(s.joints[2], 3);
    assert_int_equal(s.joints[3], 1);
    assert_int_equal(s.weights[3], 0);
    assert_int_equal(s.weights[0] + s.weights[1] + s.weights[2], SKIN_WEIGHT_ONE);
    assert_float_near(skin_weight_of(&s, 0, 1), 0.5, 2e-5);
    assert_float_near(skin_weight_of(&s, 0, 7), 1.0 / 3.0, 2e-5);
    assert_float_near(skin_weight_of(&s, 0, 5), 0.0, 0.0);
    /* 50/50 rounds each half up; the sum is still exact */
    int jj[2] = {2, 4};
    float half[2] = {0.5f, 0.5f};
    assert_int_equal(skin_set_influences(&s, 1, jj, half, 2, &e), 0);
    assert_int_equal(s.weights[4] + s.weights[5], SKIN_WEIGHT_ONE);
    assert_true(s.weights[4] - s.weights[5] <= 1);
    /* a single influence is exactly one */
    assert_int_equal(skin_set_influences(&s, 2, jj, half, 1, &e), 0);
    assert_int_equal(s.weights[8], SKIN_WEIGHT_ONE);
    assert_int_equal(s.joints[9], 2);
    /* bad input changes nothing and says why */
    int dup[2] = {2, 2};
    assert_int_equal(skin_set_influences(&s, 3, dup, half, 2, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "twice"));
    int far[1] = {8};
    assert_int_equal(skin_set_influences(&s, 3, far, half, 1, &e), ERR_RANGE);
    float neg[2] = {-0.1f, 1.0f}, zero[2] = {0.0f, 0.0f}, nan[2] = {NAN, 1.0f};
    assert_int_equal(skin_set_influences(&s, 3, jj, neg, 2, &e), ERR_RANGE);
    assert_int_equal(skin_set_influences(&s, 3, jj, zero, 2, &e), ERR_RANGE);
    assert_int_equal(skin_set_influences(&s, 3, jj, nan, 2, &e), ERR_RANGE);
    assert_int_equal(skin_set_influences(&s, 3, j, w, 5, &e), ERR_RANGE);
    assert_int_equal(skin_set_influences(&s, 4, jj, half, 2, &e), ERR_RANGE);
    skin_free(&s);
}

static void test_check_catches_broken_skins(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 11);
    Skin s;
    Err e;
    random_skin(&s, &r, 10, 4);
    s.weights[4 * 3] += 1;
    assert_int_equal(skin_check(&s, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "vertex 3"));
    s.weights[4 * 3] -= 1;
    s.joints[4 * 5 + 1] = JOINTS;
    assert_int_equal(skin_check(&s, &e), ERR_RANGE);
    s.joints[4 * 5 + 1] = s.joints[4 * 5];
    s.normal[2] = vec3_make(0, 0, 0);
    assert_int_equal(skin_check(&s, &e), ERR_RANGE);
    s.normal[2] = vec3_make(0, 1, 0);
    assert_int_equal(skin_check(&s, &e), 0);
    skin_free(&s);
    Skin empty;
    assert_int_equal(skin_init(&empty, 0, 0, 1, &e), ERR_RANGE);
    assert_int_equal(skin_init(&empty, 1, 4, 1, &e), ERR_RANGE);
    assert_int_equal(skin_init(&empty, 1, 0, SKIN_MAX_JOINTS + 1, &e), ERR_RANGE);
    skin_free(&empty);
}

static void test_init_reports_nomem(void **state)
{
    (void)state;
    Skin s;
    Err e;
    long live = mem_live();
    for (int fail = 0; fail < 5; fail++) {
        mem_fail_after(fail);
        assert_int_equal(skin_init(&s, 100, 30, 4, &e), ERR_NOMEM);
        mem_fail_after(-1);
        assert_int_equal(mem_live(), live);
    }
    assert_int_equal(skin_init(&s, 100, 30, 4, &e), 0);
    skin_free(&s);
    assert_int_equal(mem_live(), live);
}

/* Every available fast path, every mode, positions only and with normals, on
 * every size from 1 to 48 (each tail length of the 8- and 16-vertex blocks,
 * after zero, one and two whole blocks) and a few larger ones. */
static void test_fast_matches_reference(void **state)
{
    (void)state;
    static const int larger[] = {63, 64, 65, 100, 257, 1001};
    const int small = 48, nsizes = small + (int)(sizeof larger / sizeof larger[0]);
    const SkinKernels *ref = skin_kernels(SKIN_PATH_REF);
    SkinPath paths[SKIN_PATH_COUNT];
    int npaths = test_skin_paths("test_fast_matches_reference", paths);
    assert_true(npaths >= 1);
    for (int pi = 0; pi < npaths; pi++) {
        const SkinKernels *k = skin_kernels(paths[pi]);
        TestRng r;
        test_rng_seed(&r, 1000 + (uint64_t)paths[pi]);
        for (int si = 0; si < nsizes; si++) {
            int n = si < small ? si + 1 : larger[si - small];
            Skin s;
            random_skin(&s, &r, n, 4);
            Mat4 pal[JOINTS];
            DQuat dq[JOINTS];
            random_palette(&r, pal);
            random_palette_dq(&r, dq);
            Vec3 *p0 = mem_calloc((size_t)n, sizeof(Vec3)),
                 *n0 = mem_calloc((size_t)n, sizeof(Vec3));
            Vec3 *p1 = mem_calloc((size_t)n, sizeof(Vec3)),
                 *n1 = mem_calloc((size_t)n, sizeof(Vec3));
            Vec3 *p2 = mem_calloc((size_t)n, sizeof(Vec3));
            for (int mode = 0; mode < 3; mode++) {
                if (mode == 0) {
                    ref->rigid(&s, pal, p0, n0);
                    k->rigid(&s, pal, p1, n1);
                    k->rigid(&s, pal, p2, NULL);
                } else if (mode == 1) {
                    ref->lbs(&s, pal, p0, n0);
                    k->lbs(&s, pal, p1, n1);
                    k->lbs(&s, pal, p2, NULL);
                } else {
                    ref->dqs(&s, dq, p0, n0);
                    k->dqs(&s, dq, p1, n1);
                    k->dqs(&s, dq, p2, NULL);
                }
                float dp = max_diff(p0, p1, n), dn = max_diff(n0, n1, n), dp2 = max_diff(p1, p2, n);
                if (dp > TOL || dn > TOL || dp2 > 0.0f)
                    fail_msg("%s mode %d n %d: position %g, normal %g, p-only vs pn %g", k->name,
                             mode, n, (double)dp, (double)dn, (double)dp2);
                for (int v = 0; v < n; v++)
                    assert_float_near(vec3_length(n1[v]), 1.0, 2e-6);
            }
            mem_free(p0), mem_free(n0), mem_free(p1), mem_free(n1), mem_free(p2);
            skin_free(&s);
        }
    }
}

/* A fast path writes exactly its vertices: the outputs sit between guard
 * vertices that must come back untouched, for every size 1 to 40. (The
 * skin's streams are exactly vertex_count long, so in the sanitizer build a
 * read past them fails here and in every other test.) */
static void test_fast_stays_within_streams(void **state)
{
    (void)state;
    SkinPath paths[SKIN_PATH_COUNT];
    int npaths = test_skin_paths("test_fast_stays_within_streams", paths);
    TestRng r;
    test_rng_seed(&r, 4242);
    Mat4 pal[JOINTS];
    DQuat dq[JOINTS];
    random_palette(&r, pal);
    random_palette_dq(&r, dq);
    const float guard = 12345.0f;
    for (int n = 1; n <= 40; n++) {
        Skin s;
        random_skin(&s, &r, n, 4);
        Vec3 *op = mem_calloc((size_t)n + 2, sizeof(Vec3)),
             *on = mem_calloc((size_t)n + 2, sizeof(Vec3));
        for (int pi = 0; pi < npaths; pi++) {
            const SkinKernels *k = skin_kernels(paths[pi]);
            for (int mode = 0; mode < 3; mode++) {
                for (int i = 0; i < n + 2; i++)
                    op[i] = on[i] = vec3_make(guard, guard, guard);
                if (mode == 0)
                    k->rigid(&s, pal, op + 1, on + 1);
                else if (mode == 1)
                    k->lbs(&s, pal, op + 1, on + 1);
                else
                    k->dqs(&s, dq, op + 1, on + 1);
                for (int end = 0; end < 2; end++) {
                    int i = end ? n + 1 : 0;
                    if (op[i].x != guard || op[i].y != guard || op[i].z != guard ||
                        on[i].x != guard || on[i].y != guard || on[i].z != guard)
                        fail_msg("%s mode %d n %d: wrote %s the outputs", k->name, mode, n,
                                 end ? "past" : "before");
                }
            }
        }
        mem_free(op), mem_free(on);
        skin_free(&s);
    }
}

static void test_best_path_is_a_real_path(void **state)
{
    (void)state;
    SkinPath best = skin_best_path();
    assert_true(best == SKIN_PATH_BASELINE || best == SKIN_PATH_AVX2 || best == SKIN_PATH_AVX512);
    assert_ptr_equal(skin_kernels(SKIN_PATH_AUTO), skin_kernels(best));
    assert_non_null(skin_kernels(SKIN_PATH_BASELINE));
    assert_null(skin_kernels(SKIN_PATH_COUNT));
    /* The best is the widest path this CPU runs. */
    if (best == SKIN_PATH_BASELINE)
        assert_null(skin_kernels(SKIN_PATH_AVX2));
    if (best != SKIN_PATH_AVX512)
        assert_null(skin_kernels(SKIN_PATH_AVX512));
}

/* The hemisphere alignment: negating palette entries (the same transforms)
 * changes nothing; blending without the alignment would be far off. */
static void test_dqs_antipodal(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 77);
    int n = 203;
    Skin s;
    random_skin(&s, &r, n, 4);
    DQuat dq[JOINTS], flipped[JOINTS];
    random_palette_dq(&r, dq);
    for (int j = 0; j < JOINTS; j++)
        flipped[j] = j % 3 ? dquat_neg(dq[j]) : dq[j];
    Vec3 a[203], an[203], b[203], bn[203];
    for (int path = SKIN_PATH_BASELINE; path < SKIN_PATH_COUNT; path++) {
        const SkinKernels *k = skin_kernels((SkinPath)path);
        if (!k)
            continue;
        k->dqs(&s, dq, a, an);
        k->dqs(&s, flipped, b, bn);
        assert_true(max_diff(a, b, n) < TOL);
        assert_true(max_diff(an, bn, n) < TOL);
    }
    /* Vertex 50/50 between q and -q of one joint's transform: the naive sum
     * is zero; aligned it is the transform itself. */
    Skin two;
    Err e;
    assert_int_equal(skin_init(&two, 1, 0, 2, &e), 0);
    two.position[0] = vec3_make(0.3f, -0.2f, 0.1f);
    two.normal[0] = vec3_make(0, 0, 1);
    int j[2] = {0, 1};
    float w[2] = {0.5f, 0.5f};
    assert_int_equal(skin_set_influences(&two, 0, j, w, 2, &e), 0);
    DQuat pair[2];
    pair[0] = dquat_from_rt(quat_from_axis_angle(vec3_make(0, 1, 0), 1.0f), vec3_make(1, 2, 3));
    pair[1] = dquat_neg(pair[0]);
    Vec3 want = dquat_transform_point(pair[0], two.position[0]);
    for (int path = SKIN_PATH_BASELINE; path < SKIN_PATH_COUNT; path++) {
        const SkinKernels *k = skin_kernels((SkinPath)path);
        if (!k)
            continue;
        Vec3 got, gn;
        k->dqs(&two, pair, &got, &gn);
        assert_float_near(got.x, want.x, TOL);
        assert_float_near(got.y, want.y, TOL);
        assert_float_near(got.z, want.z, TOL);
    }
    skin_free(&two);
    skin_free(&s);
}

/* LBS of a few vertices against cglm: palette = world * inverse(bind) with
 * glm_mat4_inv, the blended matrix element by element, glm_mat4_mulv3. */
static void test_lbs_matches_cglm(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 5150);
    Skin s;
    random_skin(&s, &r, 40, 4);
    Mat4 world[JOINTS], bind[JOINTS], pal[JOINTS];
    for (int j = 0; j < JOINTS; j++) {
        world[j] = mat4_from_rt(test_rng_quat(&r), vec3_make(test_rng_float(&r, -1, 1),
                                                             test_rng_float(&r, 0, 2), 0.5f));
        bind[j] = mat4_from_rt(test_rng_quat(&r), vec3_make(0.1f, test_rng_float(&r, 0, 2), 0));
        s.inverse_bind[j] = mat4_inverse_rigid(&bind[j]);
    }
    skin_palette(&s, world, pal);
    Vec3 out[40], on[40];
    skin_lbs(&s, pal, out, on);
    for (int v = 0; v < 40; v++) {
        mat4 blended;
        glm_mat4_zero(blended);
        for (int k = 0; k < SKIN_MAX_INFLUENCES; k++) {
            int j = s.joints[4 * v + k];
            mat4 w, b, inv, m;
            memcpy(w, world[j].m, sizeof w);
            memcpy(b, bind[j].m, sizeof b);
            glm_mat4_inv(b, inv);
            glm_mat4_mul(w, inv, m);
            float wt = (float)s.weights[4 * v + k] / 65535.0f;
            for (int c = 0; c < 4; c++)
                for (int row = 0; row < 4; row++)
                    blended[c][row] += wt * m[c][row];
        }
        vec3 p = {s.position[v].x, s.position[v].y, s.position[v].z}, q;
        glm_mat4_mulv3(blended, p, 1.0f, q);
        assert_float_near(out[v].x, q[0], 2e-5);
        assert_float_near(out[v].y, q[1], 2e-5);
        assert_float_near(out[v].z, q[2], 2e-5);
        vec3 nn = {s.normal[v].x, s.normal[v].y, s.normal[v].z}, qn;
        glm_mat4_mulv3(blended, nn, 0.0f, qn);
        glm_vec3_normalize(qn);
        assert_float_near(on[v].x, qn[0], 2e-5);
        assert_float_near(on[v].y, qn[1], 2e-5);
        assert_float_near(on[v].z, qn[2], 2e-5);
    }
    skin_free(&s);
}

/* With one influence per vertex all three modes are the same rigid motion. */
static void test_modes_agree_on_rigid_weights(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 31337);
    Skin s;
    random_skin(&s, &r, 57, 1);
    Mat4 pal[JOINTS];
    DQuat dq[JOINTS];
    random_palette(&r, pal);
    skin_palette_dq(pal, JOINTS, dq);
    Vec3 a[57], an[57], b[57], bn[57], c[57], cn[57];
    skin_rigid(&s, pal, a, an);
    skin_lbs(&s, pal, b, bn);
    skin_dqs(&s, dq, c, cn);
    assert_true(max_diff(a, b, 57) < TOL);
    assert_true(max_diff(a, c, 57) < TOL);
    assert_true(max_diff(an, bn, 57) < TOL);
    assert_true(max_diff(an, cn, 57) < TOL);
    skin_free(&s);
}

/* dquat_from_mat4 through each branch of Shepperd's method. */
static void test_dquat_from_matrix(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 9);
    Quat cases[8] = {quat_identity(),
                     quat_from_axis_angle(vec3_make(1, 0, 0), 3.1f),
                     quat_from_axis_angle(vec3_make(0, 1, 0), 3.1f),
                     quat_from_axis_angle(vec3_make(0, 0, 1), 3.1f),
                     quat_from_axis_angle(vec3_make(1, 1, 0), 3.14159f),
                     test_rng_quat(&r),
                     test_rng_quat(&r),
                     test_rng_quat(&r)};
    for (int i = 0; i < 8; i++) {
        Vec3 t = vec3_make(test_rng_float(&r, -2, 2), test_rng_float(&r, -2, 2), 0.25f);
        Mat4 m = mat4_from_rt(cases[i], t);
        DQuat q = dquat_from_mat4(&m);
        assert_true(test_quat_diff(q.real, cases[i]) < 1e-5f);
        Vec3 tt = dquat_translation(q);
        assert_float_near(tt.x, t.x, 1e-5);
        assert_float_near(tt.y, t.y, 1e-5);
        assert_float_near(tt.z, t.z, 1e-5);
        Vec3 p = vec3_make(0.3f, -0.7f, 1.1f);
        Vec3 a = mat4_transform_point(&m, p), b = dquat_transform_point(q, p);
        assert_true(vec3_distance(a, b) < 1e-5f);
        Vec3 da = mat4_transform_dir(&m, p), db = dquat_transform_dir(q, p);
        assert_true(vec3_distance(da, db) < 1e-5f);
    }
}

static void test_streams_and_no_allocation(void **state)
{
    (void)state;
    size_t off[4], total;
    skin_stream_offsets(10, off, &total);
    assert_int_equal(off[0], 0);
    assert_int_equal(off[1], 120);
    assert_int_equal(off[2], 240);
    assert_int_equal(off[3], 280);
    assert_int_equal(total, 360);
    TestRng r;
    test_rng_seed(&r, 3);
    Skin s;
    random_skin(&s, &r, 333, 4);
    Mat4 pal[JOINTS];
    DQuat dq[JOINTS];
    random_palette(&r, pal);
    skin_palette_dq(pal, JOINTS, dq);
    static Vec3 p[333], n[333];
    long live = mem_live();
    mem_fail_after(0); /* any allocation now would fail: there must be none */
    for (int path = SKIN_PATH_BASELINE; path < SKIN_PATH_COUNT; path++) {
        const SkinKernels *k = skin_kernels((SkinPath)path);
        if (!k)
            continue;
        k->rigid(&s, pal, p, n);
        k->lbs(&s, pal, p, n);
        k->dqs(&s, dq, p, NULL);
    }
    mem_fail_after(-1);
    assert_int_equal(mem_live(), live);
    skin_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_influences_normalised),
        cmocka_unit_test(test_check_catches_broken_skins),
        cmocka_unit_test(test_init_reports_nomem),
        cmocka_unit_test(test_fast_matches_reference),
        cmocka_unit_test(test_fast_stays_within_streams),
        cmocka_unit_test(test_best_path_is_a_real_path),
        cmocka_unit_test(test_dqs_antipodal),
        cmocka_unit_test(test_lbs_matches_cglm),
        cmocka_unit_test(test_modes_agree_on_rigid_weights),
        cmocka_unit_test(test_dquat_from_matrix),
        cmocka_unit_test(test_streams_and_no_allocation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
