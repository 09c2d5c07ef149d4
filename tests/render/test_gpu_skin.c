/* test_gpu_skin: the GPU's skinning against the CPU's. The arm meshes and a
 * random 64-joint skin go up as the four streams common/skin/skin.h defines; the
 * vertex shader skins them (rigid, linear blend, dual quaternion) with the
 * palettes of skin_palette and skin_palette_dq, transform feedback reads the
 * results back, and each must match the plain CPU reference (skin_*_ref)
 * within a tolerance: float rounding of two different orders of the same
 * arithmetic (the GPU blends matrices first, the reference transforms
 * first), a few micrometres on a two-metre arm.
 */
#include "test_util.h"

#include "skin/armmesh.h"
#include "render/win.h"
#include "base/mem.h"
#include "render/r_skin.h"
#include "render_util.h"

#define POS_TOL 5e-6f  /* metres; llvmpipe comes within 1e-6 */
#define NORM_TOL 2e-5f /* unit normals; llvmpipe within 1e-6 */

static Win win;
static RSkinner skinner;

static int setup(void **state)
{
    (void)state;
    Err e;
    WinDesc d = {.title = "test_gpu_skin", .width = 64, .height = 64, .hidden = 1};
    if (win_open(&win, &d, &e)) {
        fprintf(stderr, "test_gpu_skin: %s\n", e.msg);
        return -1;
    }
    if (r_skinner_init(&skinner, &e)) {
        fprintf(stderr, "test_gpu_skin: %s\n", e.msg);
        win_close(&win);
        return -1;
    }
    printf("test_gpu_skin: %s on %s\n", win.gl_version, win.gl_renderer);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    r_skinner_free(&skinner);
    win_close(&win);
    return 0;
}

typedef struct Worst {
    float pos, norm;
} Worst;

/* Skins s with the palette on the GPU in one mode and compares it with the
 * reference; returns the worst differences. */
static Worst compare_mode(const RSkinMesh *gpu, const Skin *s, const Mat4 *pal, const DQuat *dq,
                          RSkinning mode)
{
    size_t n = (size_t)s->vertex_count;
    Vec3 *gp = mem_alloc(n * sizeof *gp), *gn = mem_alloc(n * sizeof *gn);
    Vec3 *cp = mem_alloc(n * sizeof *cp), *cn = mem_alloc(n * sizeof *cn);
    assert_non_null(gp);
    assert_non_null(gn);
    assert_non_null(cp);
    assert_non_null(cn);
    Err e;
    if (r_skin_feedback(&skinner, gpu, mode, gp, gn, &e))
        fail_msg("%s", e.msg);
    if (mode == R_SKIN_RIGID)
        skin_rigid_ref(s, pal, cp, cn);
    else if (mode == R_SKIN_LBS)
        skin_lbs_ref(s, pal, cp, cn);
    else
        skin_dqs_ref(s, dq, cp, cn);
    Worst w = {0.0f, 0.0f};
    for (size_t v = 0; v < n; v++) {
        float dp = vec3_distance(gp[v], cp[v]), dn = vec3_distance(gn[v], cn[v]);
        if (!(dp <= w.pos))
            w.pos = dp;
        if (!(dn <= w.norm))
            w.norm = dn;
    }
    mem_free(gp);
    mem_free(gn);
    mem_free(cp);
    mem_free(cn);
    return w;
}

static void check(const char *what, Worst w)
{
    if (!(w.pos <= POS_TOL) || !(w.norm <= NORM_TOL))
        fail_msg("%s: the GPU is %.3g m and %.3g (normals) from the CPU reference, over %.0e "
                 "and %.0e",
                 what, (double)w.pos, (double)w.norm, (double)POS_TOL, (double)NORM_TOL);
}

static void test_arm_meshes(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng rng;
    test_rng_seed(&rng, 31);
    Worst all[4] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
    for (int kind = 0; kind < ARMMESH_KINDS; kind++) {
        ArmMesh m;
        Err e;
        ArmMeshDesc d = {(ArmMeshKind)kind, 0, 0};
        if (armmesh_build(&m, &rig, &d, &e))
            fail_msg("%s", e.msg);
        RSkinMesh gpu;
        if (r_skin_mesh_upload(&gpu, &m.skin, &e))
            fail_msg("%s", e.msg);
        for (int i = 0; i < 40; i++) {
            /* random legal poses, and the extremes: the elbow at its limit,
             * the wrist twisted to its limit */
            ArmPose p = test_rng_pose(&rng, &rig);
            if (i == 0)
                p = (ArmPose){{{90, 0, 0}, {150, 0, 0}, {0, 90, 0}}};
            if (i == 1)
                p = (ArmPose){{{-60, -90, 160}, {150, 90, 0}, {90, -90, 40}}};
            ArmRot rot;
            Mat4 world[RIG_NODES], pal[RIG_NODES];
            DQuat dq[RIG_NODES];
            pose_to_rot(&p, &rot);
            rig_world(&rig, NULL, &rot, world);
            skin_palette(&m.skin, world, pal);
            skin_palette_dq(pal, RIG_NODES, dq);
            r_skin_palette(&skinner, pal, dq, RIG_NODES);
            RSkinning modes[3] = {R_SKIN_RIGID, R_SKIN_LBS, R_SKIN_DQS};
            for (int k = 0; k < 3; k++) {
                Worst w = compare_mode(&gpu, &m.skin, pal, dq, modes[k]);
                char what[96];
                snprintf(what, sizeof what, "%s mesh, pose %d, mode %d", armmesh_kind_name(m.kind),
                         i, (int)modes[k]);
                check(what, w);
                all[k].pos = w.pos > all[k].pos ? w.pos : all[k].pos;
                all[k].norm = w.norm > all[k].norm ? w.norm : all[k].norm;
            }
        }
        r_skin_mesh_free(&gpu);
        armmesh_free(&m);
    }
    printf("test_gpu_skin: arm meshes, 120 poses: worst rigid %.2g m, LBS %.2g m, DQS %.2g m; "
           "normals %.2g, %.2g, %.2g\n",
           (double)all[0].pos, (double)all[1].pos, (double)all[2].pos, (double)all[0].norm,
           (double)all[1].norm, (double)all[2].norm);
}

/* A skin no generator made: four random influences on each of 20,000
 * vertices over 64 joints with random rigid palettes (turns anywhere, moves
 * up to a metre), so every joint index and weight slot is exercised. */
static void test_random_skin(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 4242);
    Skin s;
    Err e;
    const int n = 20000, joints = SKIN_MAX_JOINTS;
    if (skin_init(&s, n, 0, joints, &e))
        fail_msg("%s", e.msg);
    for (int v = 0; v < n; v++) {
        s.position[v] = vec3_make(test_rng_float(&rng, -1, 1), test_rng_float(&rng, -1, 1),
                                  test_rng_float(&rng, -1, 1));
        s.normal[v] =
            vec3_normalize(vec3_make(test_rng_float(&rng, -1, 1), test_rng_float(&rng, -1, 1),
                                     test_rng_float(&rng, -1, 1) + 0.01f));
        int j[4];
        float w[4];
        for (int k = 0; k < 4; k++) {
            int pick;
            int fresh;
            do {
                pick = (int)(test_rng_next(&rng) % (uint64_t)joints);
                fresh = 1;
                for (int m = 0; m < k; m++)
                    fresh = fresh && j[m] != pick;
            } while (!fresh);
            j[k] = pick;
            w[k] = test_rng_float(&rng, 0.05f, 1.0f);
        }
        if (skin_set_influences(&s, v, j, w, 4, &e))
            fail_msg("%s", e.msg);
    }
    if (skin_check(&s, &e))
        fail_msg("%s", e.msg);
    Mat4 pal[SKIN_MAX_JOINTS];
    DQuat dq[SKIN_MAX_JOINTS];
    /* Neighbouring joints turned within 100 degrees of one another, as a
     * skeleton's are: linear blend of opposed turns is ill-conditioned on
     * either processor and says nothing about the shader. */
    for (int k = 0; k < joints; k++) {
        Quat q =
            quat_from_axis_angle(vec3_make(test_rng_float(&rng, -1, 1), test_rng_float(&rng, -1, 1),
                                           test_rng_float(&rng, -1, 1) + 0.01f),
                                 test_rng_float(&rng, -0.87f, 0.87f));
        pal[k] = mat4_from_rt(q, vec3_make(test_rng_float(&rng, -1, 1), test_rng_float(&rng, -1, 1),
                                           test_rng_float(&rng, -1, 1)));
    }
    skin_palette_dq(pal, joints, dq);
    RSkinMesh gpu;
    if (r_skin_mesh_upload(&gpu, &s, &e))
        fail_msg("%s", e.msg);
    r_skin_palette(&skinner, pal, dq, joints);
    Worst lbs = compare_mode(&gpu, &s, pal, dq, R_SKIN_LBS);
    Worst dqs = compare_mode(&gpu, &s, pal, dq, R_SKIN_DQS);
    Worst rigid = compare_mode(&gpu, &s, pal, dq, R_SKIN_RIGID);
    printf("test_gpu_skin: random 20,000-vertex skin: worst rigid %.2g m, LBS %.2g m, DQS %.2g m\n",
           (double)rigid.pos, (double)lbs.pos, (double)dqs.pos);
    check("random skin, rigid", rigid);
    check("random skin, LBS", lbs);
    check("random skin, DQS", dqs);
    /* the comparison is not blind: a palette the CPU did not use is caught */
    pal[s.joints[0]] = mat4_translation(vec3_make(0.0f, 0.01f, 0.0f));
    skin_palette_dq(pal, joints, dq);
    r_skin_palette(&skinner, pal, dq, joints);
    pal[s.joints[0]] = mat4_identity();
    skin_palette_dq(pal, joints, dq);
    Worst off = compare_mode(&gpu, &s, pal, dq, R_SKIN_RIGID);
    assert_true(off.pos > 0.005f);
    r_skin_mesh_free(&gpu);
    skin_free(&s);
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arm_meshes),
        cmocka_unit_test(test_random_skin),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
