/* test_cam: the cameras' math: where the eye sits, that the view and
 * projection matrices agree with cam_project, that the ray under a screen
 * point lands back on that point, and the limits of turning and zooming. */
#include "test_util.h"

#include "render/cam.h"

/* The screen point of p through the matrices (what the GPU does). */
static void project_by_matrix(const Cam *c, Vec3 p, float w, float h, float *x, float *y)
{
    Mat4 vp = cam_view_proj(c, w / h);
    const float *m = vp.m;
    float cx = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12];
    float cy = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
    float cw = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
    *x = (cx / cw + 1.0f) * 0.5f * w;
    *y = (1.0f - cy / cw) * 0.5f * h;
}

static void test_orbit_eye(void **state)
{
    (void)state;
    Cam c;
    cam_orbit_default(&c, 1.3f);
    Vec3 eye = cam_eye(&c);
    assert_float_near(vec3_distance(eye, c.target), c.distance_m, 1e-5);
    /* yaw 0, pitch 0: straight behind the target on +Z, looking down -Z */
    c.yaw_deg = 0.0f;
    c.pitch_deg = 0.0f;
    eye = cam_eye(&c);
    assert_vec3_near(eye, c.target.x, c.target.y, c.target.z + c.distance_m, 1e-5);
    /* yaw 90: on the fighter's right (+X) */
    c.yaw_deg = 90.0f;
    eye = cam_eye(&c);
    assert_vec3_near(eye, c.target.x + c.distance_m, c.target.y, c.target.z, 1e-5);
    /* positive pitch looks down from above */
    c.pitch_deg = 30.0f;
    assert_true(cam_eye(&c).y > c.target.y + 0.4f * c.distance_m);
}

static void test_first_person(void **state)
{
    (void)state;
    Cam c;
    cam_first_person_default(&c, vec3_make(0.2f, 1.45f, 0.0f));
    assert_true(c.eye.y > 1.45f);
    c.pitch_deg = 0.0f;
    Vec3 f, r, u;
    cam_basis(&c, &f, &r, &u);
    assert_vec3_near(f, 0.0f, 0.0f, -1.0f, 1e-6);
    assert_vec3_near(r, 1.0f, 0.0f, 0.0f, 1e-6);
    assert_vec3_near(u, 0.0f, 1.0f, 0.0f, 1e-6);
    /* looking up is positive pitch in first person */
    c.pitch_deg = 20.0f;
    cam_basis(&c, &f, &r, &u);
    assert_true(f.y > 0.3f);
}

static void test_view_puts_eye_at_origin(void **state)
{
    (void)state;
    Cam c;
    cam_orbit_default(&c, 1.3f);
    Mat4 v = cam_view(&c);
    Vec3 eye = mat4_transform_point(&v, cam_eye(&c));
    assert_vec3_near(eye, 0.0f, 0.0f, 0.0f, 1e-5);
    /* the target lies straight ahead, on -Z of view space */
    Vec3 t = mat4_transform_point(&v, c.target);
    assert_float_near(t.x, 0.0f, 1e-5);
    assert_float_near(t.y, 0.0f, 1e-5);
    assert_float_near(t.z, -c.distance_m, 1e-5);
}

static void test_project_agrees_with_matrices(void **state)
{
    (void)state;
    TestRng rng;
    test_rng_seed(&rng, 17);
    for (int kind = 0; kind < CAM_KINDS; kind++) {
        Cam c;
        if (kind == CAM_ORBIT)
            cam_orbit_default(&c, 1.3f);
        else
            cam_first_person_default(&c, vec3_make(0.2f, 1.45f, 0.0f));
        for (int i = 0; i < 500; i++) {
            c.yaw_deg = test_rng_float(&rng, 0.0f, 360.0f);
            c.pitch_deg = test_rng_float(&rng, -80.0f, 80.0f);
            Vec3 f, r, u;
            cam_basis(&c, &f, &r, &u);
            /* a point in front of the eye, anywhere in about the view */
            Vec3 p = vec3_add(cam_eye(&c), vec3_scale(f, test_rng_float(&rng, 0.3f, 8.0f)));
            p = vec3_add(p, vec3_scale(r, test_rng_float(&rng, -1.0f, 1.0f)));
            p = vec3_add(p, vec3_scale(u, test_rng_float(&rng, -1.0f, 1.0f)));
            float x, y, mx, my;
            assert_int_equal(cam_project(&c, p, 1280.0f, 720.0f, &x, &y), 0);
            project_by_matrix(&c, p, 1280.0f, 720.0f, &mx, &my);
            assert_float_near(x, mx, 0.05);
            assert_float_near(y, my, 0.05);
        }
        /* behind the eye: refused */
        Vec3 f, r, u;
        cam_basis(&c, &f, &r, &u);
        float x, y;
        assert_int_equal(cam_project(&c, vec3_sub(cam_eye(&c), f), 640.0f, 360.0f, &x, &y),
                         ERR_RANGE);
    }
}

static void test_ray_lands_on_its_pixel(void **state)
{
    (void)state;
    Cam c;
    cam_orbit_default(&c, 1.3f);
    const float w = 1280.0f, h = 720.0f;
    for (float y = 0.0f; y <= h; y += 90.0f) {
        for (float x = 0.0f; x <= w; x += 160.0f) {
            CamRay ray = cam_ray_at(&c, x, y, w, h);
            assert_float_near(vec3_length(ray.dir), 1.0f, 1e-5);
            Vec3 p = vec3_add(ray.origin, vec3_scale(ray.dir, 2.5f));
            float px, py;
            assert_int_equal(cam_project(&c, p, w, h, &px, &py), 0);
            assert_float_near(px, x, 0.02);
            assert_float_near(py, y, 0.02);
        }
    }
    /* the centre's ray is the look direction */
    CamRay mid = cam_ray_at(&c, w / 2, h / 2, w, h);
    Vec3 f, r, u;
    cam_basis(&c, &f, &r, &u);
    assert_vec3_near(mid.dir, f.x, f.y, f.z, 1e-6);
}

static void test_turn_and_zoom_limits(void **state)
{
    (void)state;
    Cam c;
    cam_orbit_default(&c, 1.3f);
    cam_turn(&c, 0.0f, 500.0f);
    assert_float_near(c.pitch_deg, CAM_MAX_PITCH_DEG, 0.0);
    cam_turn(&c, 0.0f, -1000.0f);
    assert_float_near(c.pitch_deg, -CAM_MAX_PITCH_DEG, 0.0);
    c.yaw_deg = 350.0f;
    cam_turn(&c, 20.0f, 0.0f);
    assert_float_near(c.yaw_deg, 10.0f, 1e-4);
    cam_turn(&c, -30.0f, 0.0f);
    assert_float_near(c.yaw_deg, 340.0f, 1e-4);
    cam_zoom(&c, 1e-6f);
    assert_float_near(c.distance_m, CAM_MIN_DISTANCE_M, 0.0);
    cam_zoom(&c, 1e6f);
    assert_float_near(c.distance_m, CAM_MAX_DISTANCE_M, 0.0);
    float d = c.distance_m;
    cam_zoom(&c, NAN);
    cam_zoom(&c, -2.0f);
    assert_float_near(c.distance_m, d, 0.0);
    /* at the pitch limit the basis stays finite and orthonormal */
    cam_turn(&c, 0.0f, 1000.0f);
    Vec3 f, r, u;
    cam_basis(&c, &f, &r, &u);
    assert_float_near(vec3_dot(f, r), 0.0f, 1e-5);
    assert_float_near(vec3_length(r), 1.0f, 1e-5);
    assert_float_near(vec3_length(u), 1.0f, 1e-5);
}

static void test_kind_names(void **state)
{
    (void)state;
    assert_int_equal(cam_kind_find("orbit"), CAM_ORBIT);
    assert_int_equal(cam_kind_find("first-person"), CAM_FIRST_PERSON);
    assert_int_equal(cam_kind_find("firstperson"), CAM_KINDS);
    assert_string_equal(cam_kind_name(CAM_FIRST_PERSON), "first-person");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orbit_eye),
        cmocka_unit_test(test_first_person),
        cmocka_unit_test(test_view_puts_eye_at_origin),
        cmocka_unit_test(test_project_agrees_with_matrices),
        cmocka_unit_test(test_ray_lands_on_its_pixel),
        cmocka_unit_test(test_turn_and_zoom_limits),
        cmocka_unit_test(test_kind_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
