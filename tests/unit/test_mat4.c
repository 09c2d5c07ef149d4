/* test_mat4: matrices against cglm, and the column-major, column-vector
 * convention itself. */
#include "test_util.h"

#include <cglm/cglm.h>
#include <string.h>

static Mat4 random_mat(TestRng *r)
{
    Mat4 m;
    for (int i = 0; i < 16; i++)
        m.m[i] = test_rng_float(r, -2.0f, 2.0f);
    return m;
}

static void assert_mat_near(const float *a, const float *b, float eps)
{
    for (int i = 0; i < 16; i++)
        assert_float_near(a[i], b[i], eps);
}

static void test_layout(void **state)
{
    (void)state;
    /* Translation lives in m[12..14] (the fourth column), as OpenGL expects. */
    Mat4 t = mat4_translation(vec3_make(1, 2, 3));
    assert_true(t.m[12] == 1.0f && t.m[13] == 2.0f && t.m[14] == 3.0f && t.m[3] == 0.0f);
    Vec3 p = mat4_transform_point(&t, vec3_make(1, 1, 1));
    assert_true(p.x == 2.0f && p.y == 3.0f && p.z == 4.0f);
    Vec3 d = mat4_transform_dir(&t, vec3_make(1, 1, 1));
    assert_true(d.x == 1.0f && d.y == 1.0f && d.z == 1.0f);
    /* (T * R) rotates first, then translates. */
    Mat4 r = mat4_rotation_z(3.14159265f / 2);
    Mat4 tr = mat4_mul(&t, &r);
    p = mat4_transform_point(&tr, vec3_make(1, 0, 0));
    assert_float_near(p.x, 1.0f, 1e-6);
    assert_float_near(p.y, 3.0f, 1e-6);
    Mat4 rt =
        mat4_from_rt(quat_from_axis_angle(vec3_make(0, 0, 1), 3.14159265f / 2), vec3_make(1, 2, 3));
    assert_mat_near(rt.m, tr.m, 1e-6f);
}

static void test_mul_and_inverse_match_cglm(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 21);
    for (int i = 0; i < 5000; i++) {
        Mat4 a = random_mat(&r), b = random_mat(&r);
        Mat4 ours = mat4_mul(&a, &b);
        mat4 ca, cb, cr;
        memcpy(ca, a.m, sizeof ca);
        memcpy(cb, b.m, sizeof cb);
        glm_mat4_mul(ca, cb, cr);
        assert_mat_near(ours.m, (float *)cr, 1e-4f);

        Mat4 inv;
        if (mat4_inverse(&a, &inv) == ERR_OK) {
            Mat4 id = mat4_mul(&a, &inv);
            Mat4 expect = mat4_identity();
            /* Only well-conditioned matrices can be compared tightly. */
            float worst = 0.0f;
            for (int k = 0; k < 16; k++)
                worst = fmaxf(worst, fabsf(id.m[k] - expect.m[k]));
            if (worst < 1e-3f) {
                mat4 ci;
                glm_mat4_inv_precise(ca, ci);
                for (int k = 0; k < 16; k++)
                    assert_float_near(inv.m[k], ((float *)ci)[k],
                                      1e-3 * (1.0 + fabs((double)inv.m[k])));
            }
        }
    }
    Mat4 singular = mat4_scale(vec3_make(1, 0, 1)), out;
    assert_int_equal(mat4_inverse(&singular, &out), ERR_RANGE);
    assert_true(out.m[0] == 1.0f && out.m[5] == 1.0f); /* the identity, not garbage */
}

static void test_quat_matrix_matches_cglm(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 22);
    for (int i = 0; i < 5000; i++) {
        Quat q = test_rng_quat(&r);
        Mat4 ours = mat4_from_quat(q);
        versor cq = {q.x, q.y, q.z, q.w};
        mat4 cm;
        glm_quat_mat4(cq, cm);
        assert_mat_near(ours.m, (float *)cm, 2e-6f);
        /* Rigid inverse: the transpose for a rotation, exact enough. */
        Mat4 rt = mat4_from_rt(q, vec3_make(test_rng_float(&r, -3, 3), 1.0f, -2.0f));
        Mat4 inv = mat4_inverse_rigid(&rt), gen;
        assert_int_equal(mat4_inverse(&rt, &gen), ERR_OK);
        assert_mat_near(inv.m, gen.m, 1e-5f);
    }
}

static void test_axis_rotations_match_cglm(void **state)
{
    (void)state;
    for (int i = -8; i <= 8; i++) {
        float a = (float)i * 0.4f;
        mat4 c;
        Mat4 m = mat4_rotation_x(a);
        glm_rotate_make(c, a, (vec3){1, 0, 0});
        assert_mat_near(m.m, (float *)c, 1e-6f);
        m = mat4_rotation_y(a);
        glm_rotate_make(c, a, (vec3){0, 1, 0});
        assert_mat_near(m.m, (float *)c, 1e-6f);
        m = mat4_rotation_z(a);
        glm_rotate_make(c, a, (vec3){0, 0, 1});
        assert_mat_near(m.m, (float *)c, 1e-6f);
    }
}

static void test_camera_matches_cglm(void **state)
{
    (void)state;
    Mat4 p = mat4_perspective(1.1f, 16.0f / 9.0f, 0.05f, 100.0f);
    mat4 cp;
    glm_perspective(1.1f, 16.0f / 9.0f, 0.05f, 100.0f, cp);
    assert_mat_near(p.m, (float *)cp, 1e-5f);
    Mat4 v =
        mat4_look_at(vec3_make(0.1f, 1.6f, 0.2f), vec3_make(0, 1.4f, -1.3f), vec3_make(0, 1, 0));
    mat4 cv;
    glm_lookat((vec3){0.1f, 1.6f, 0.2f}, (vec3){0, 1.4f, -1.3f}, (vec3){0, 1, 0}, cv);
    assert_mat_near(v.m, (float *)cv, 1e-5f);
    /* The first-person camera looks down -Z: a point ahead lands in front. */
    Mat4 view = mat4_look_at(vec3_make(0, 0, 0), vec3_make(0, 0, -1), vec3_make(0, 1, 0));
    Vec3 ahead = mat4_transform_point(&view, vec3_make(0, 0, -5));
    assert_float_near(ahead.z, -5.0f, 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_mul_and_inverse_match_cglm),
        cmocka_unit_test(test_quat_matrix_matches_cglm),
        cmocka_unit_test(test_axis_rotations_match_cglm),
        cmocka_unit_test(test_camera_matches_cglm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
