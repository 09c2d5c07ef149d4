/* test_quat: rotations, Euler conversions and interpolation, checked by hand
 * cases, against cglm (an independent implementation), against a double-precision
 * reference, and by seeded property tests. */
#include "test_util.h"

#include "quat_batch.h"
#include "io/quat_conv.h"

#include <cglm/cglm.h>
#include <math.h>
#include <string.h>

#define PI_F 3.14159265f
#define DEG(x) ((x) * (PI_F / 180.0f))
#define PROPERTY_CASES 20000

static void assert_unit(Quat q)
{
    assert_true(quat_is_finite(q));
    assert_float_near(quat_length(q), 1.0f, 2e-6);
}

static Mat4 euler_matrix_by_axes(float x, float y, float z)
{
    /* R = Rz * Ry * Rx from cglm's own axis rotations. */
    mat4 rx, ry, rz, t, r;
    glm_rotate_make(rx, x, (vec3){1, 0, 0});
    glm_rotate_make(ry, y, (vec3){0, 1, 0});
    glm_rotate_make(rz, z, (vec3){0, 0, 1});
    glm_mat4_mul(rz, ry, t);
    glm_mat4_mul(t, rx, r);
    Mat4 out;
    memcpy(out.m, r, sizeof out.m);
    return out;
}

static void assert_mat3_near(const Mat4 *a, const Mat4 *b, float eps)
{
    for (int c = 0; c < 3; c++)
        for (int r = 0; r < 3; r++)
            assert_float_near(a->m[c * 4 + r], b->m[c * 4 + r], eps);
}

static void test_normalize_uses_length(void **state)
{
    (void)state;
    Quat q = quat_normalize(quat_make(2.0f, 0.0f, 0.0f, 0.0f));
    assert_float_near(q.x, 1.0f, 0.0);
    q = quat_normalize(quat_make(1.0f, 1.0f, 1.0f, 1.0f));
    for (int i = 0; i < 4; i++)
        assert_float_near((&q.x)[i], 0.5f, 1e-7);
    /* By the square of the length this would be 0.25 per component. */
    q = quat_normalize(quat_make(2.0f, 2.0f, 2.0f, 2.0f));
    assert_float_near(q.w, 0.5f, 1e-7);
    /* Huge and tiny inputs neither overflow nor underflow. */
    q = quat_normalize(quat_make(3e30f, 0.0f, 0.0f, 4e30f));
    assert_float_near(q.x, 0.6f, 1e-6);
    assert_float_near(q.w, 0.8f, 1e-6);
    q = quat_normalize(quat_make(0.0f, 3e-30f, 4e-30f, 0.0f));
    assert_float_near(q.y, 0.6f, 1e-6);
    /* Zero and non-finite become the identity, never NaN. */
    q = quat_normalize(quat_make(0, 0, 0, 0));
    assert_true(q.w == 1.0f && q.x == 0.0f);
    q = quat_normalize(quat_make(NAN, 0, 0, 1));
    assert_true(q.w == 1.0f);
    q = quat_normalize(quat_make(INFINITY, 0, 0, 1));
    assert_true(q.w == 1.0f);
}

static void test_mul_matches_cglm(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 1);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        Quat a = test_rng_quat(&r), b = test_rng_quat(&r);
        Quat ours = quat_mul(a, b);
        versor ca = {a.x, a.y, a.z, a.w}, cb = {b.x, b.y, b.z, b.w}, cr;
        glm_quat_mul(ca, cb, cr);
        assert_float_near(ours.x, cr[0], 1e-6);
        assert_float_near(ours.y, cr[1], 1e-6);
        assert_float_near(ours.z, cr[2], 1e-6);
        assert_float_near(ours.w, cr[3], 1e-6);
    }
    /* Hamilton convention: i * j = k. */
    Quat k = quat_mul(quat_make(1, 0, 0, 0), quat_make(0, 1, 0, 0));
    assert_true(k.z == 1.0f && k.x == 0.0f && k.y == 0.0f && k.w == 0.0f);
}

static void test_rotate_matches_cglm_and_matrix(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 2);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        Quat q = test_rng_quat(&r);
        Vec3 v = vec3_make(test_rng_float(&r, -2, 2), test_rng_float(&r, -2, 2),
                           test_rng_float(&r, -2, 2));
        Vec3 ours = quat_rotate(q, v);
        versor cq = {q.x, q.y, q.z, q.w};
        vec3 cv = {v.x, v.y, v.z}, cr;
        glm_quat_rotatev(cq, cv, cr);
        assert_float_near(ours.x, cr[0], 5e-6);
        assert_float_near(ours.y, cr[1], 5e-6);
        assert_float_near(ours.z, cr[2], 5e-6);
        Mat4 m = mat4_from_quat(q);
        Vec3 mv = mat4_transform_dir(&m, v);
        assert_float_near(ours.x, mv.x, 5e-6);
        assert_float_near(ours.y, mv.y, 5e-6);
        assert_float_near(ours.z, mv.z, 5e-6);
    }
    /* A quarter turn about +Y takes +X to -Z (right-handed). */
    Vec3 v = quat_rotate(quat_from_axis_angle(vec3_make(0, 1, 0), PI_F / 2), vec3_make(1, 0, 0));
    assert_float_near(v.x, 0.0f, 1e-6);
    assert_float_near(v.z, -1.0f, 1e-6);
}

static void test_inverse(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 3);
    for (int i = 0; i < 2000; i++) {
        Quat q = test_rng_quat(&r);
        float s = test_rng_float(&r, 0.1f, 10.0f);
        Quat big = quat_make(q.x * s, q.y * s, q.z * s, q.w * s);
        Quat p = quat_mul(big, quat_inverse(big));
        assert_true(test_quat_diff(p, quat_identity()) < 2e-6f);
        p = quat_mul(quat_inverse(q), q);
        assert_true(test_quat_diff(p, quat_identity()) < 2e-6f);
    }
    Quat z = quat_inverse(quat_make(0, 0, 0, 0));
    assert_true(z.x == 0.0f && z.w == 0.0f);
}

static void test_euler_to_quat_matches_axis_products(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 4);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        float x = test_rng_float(&r, -400, 400), y = test_rng_float(&r, -400, 400),
              z = test_rng_float(&r, -400, 400);
        Quat q = quat_from_euler_deg(vec3_make(x, y, z));
        assert_unit(q);
        Mat4 ours = mat4_from_quat(q);
        Mat4 ref = euler_matrix_by_axes(DEG(x), DEG(y), DEG(z));
        assert_mat3_near(&ours, &ref, 2e-5f);
        Quat qr = quat_from_euler(vec3_make(DEG(x), DEG(y), DEG(z)));
        assert_true(test_quat_diff(q, qr) < 2e-6f);
    }
    /* X first, then Y, about fixed axes: (90, 90, 0) takes -Y (the hanging arm)
     * first to -Z (forward), then about Y to -X. */
    Vec3 v = quat_rotate(quat_from_euler_deg(vec3_make(90, 90, 0)), vec3_make(0, -1, 0));
    assert_float_near(v.x, -1.0f, 1e-6);
    assert_float_near(v.y, 0.0f, 1e-6);
    assert_float_near(v.z, 0.0f, 1e-6);
}

static void test_euler_round_trip(void **state)
{
    (void)state;
    float worst = 0.0f;
    TestRng r;
    test_rng_seed(&r, 5);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        Vec3 e = vec3_make(test_rng_float(&r, -179, 179), test_rng_float(&r, -89, 89),
                           test_rng_float(&r, -179, 179));
        Quat q = quat_from_euler_deg(e);
        Vec3 back = quat_to_euler_deg(q);
        /* Away from gimbal lock the angles themselves come back. */
        assert_float_near(back.x, e.x, 2e-3);
        assert_float_near(back.y, e.y, 2e-3);
        assert_float_near(back.z, e.z, 2e-3);
        float d = test_quat_diff(quat_from_euler_deg(back), q);
        if (d > worst)
            worst = d;
    }
    print_message("euler round trip: worst rotation difference %.3g\n", (double)worst);
    assert_true(worst < 1e-6f);
}

static void test_euler_gimbal_lock(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 6);
    for (int i = 0; i < 2000; i++) {
        float y = (i & 1) ? 90.0f : -90.0f;
        Vec3 e = vec3_make(test_rng_float(&r, -170, 170), y, test_rng_float(&r, -170, 170));
        Quat q = quat_from_euler_deg(e);
        Vec3 back = quat_to_euler_deg(q);
        assert_true(vec3_is_finite(back));
        assert_float_near(back.y, y, 1e-2);
        /* X and Z turn about one axis here: the split is ours to choose (all in
         * X), the rotation must be the same. */
        assert_true(test_quat_diff(quat_from_euler_deg(back), q) < 1e-6f);
    }
    Vec3 back = quat_to_euler_deg(quat_from_euler_deg(vec3_make(30, 90, 20)));
    assert_float_near(back.z, 0.0f, 1e-4);
    assert_float_near(back.x, 10.0f, 1e-2); /* b = +90: only a - c is defined */
    back = quat_to_euler_deg(quat_from_euler_deg(vec3_make(30, -90, 20)));
    assert_float_near(back.x, 50.0f, 1e-2); /* b = -90: only a + c is defined */
}

static void test_axis_angle(void **state)
{
    (void)state;
    Vec3 axis;
    float angle;
    quat_to_axis_angle(quat_identity(), &axis, &angle);
    assert_true(axis.x == 1.0f && axis.y == 0.0f && axis.z == 0.0f && angle == 0.0f);
    quat_to_axis_angle(quat_make(0, 0, 0, -1), &axis, &angle);
    assert_true(axis.x == 1.0f && angle == 0.0f);
    quat_to_axis_angle(quat_make(1e-30f, 0, 0, 1), &axis, &angle);
    assert_true(vec3_is_finite(axis) && isfinite(angle));
    quat_to_axis_angle(quat_make(0, 0, 1, 0), &axis, &angle);
    assert_float_near(axis.z, 1.0f, 1e-7);
    assert_float_near(angle, PI_F, 1e-6);
    /* -q is the same rotation: reported as the same axis and angle <= 180. */
    Quat q = quat_from_axis_angle(vec3_make(0, 1, 0), DEG(270));
    quat_to_axis_angle(q, &axis, &angle);
    assert_float_near(axis.y, -1.0f, 1e-6);
    assert_float_near(angle, DEG(90), 1e-5);

    TestRng r;
    test_rng_seed(&r, 7);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        q = test_rng_quat(&r);
        quat_to_axis_angle(q, &axis, &angle);
        assert_float_near(vec3_length(axis), 1.0f, 1e-6);
        assert_true(angle >= 0.0f && angle <= PI_F + 1e-6f);
        assert_true(test_quat_diff(quat_from_axis_angle(axis, angle), q) < 3e-6f);
    }
}

static void test_angle_between(void **state)
{
    (void)state;
    Quat a = quat_from_euler_deg(vec3_make(10, 20, 30));
    assert_float_near(quat_angle_between(a, a), 0.0f, 1e-6);
    assert_float_near(quat_angle_between(a, quat_neg(a)), 0.0f, 1e-6);
    Quat b = quat_mul(a, quat_from_axis_angle(vec3_make(1, 2, 3), DEG(75)));
    assert_float_near(quat_angle_between(a, b), DEG(75), 1e-5);
    assert_float_near(quat_angle_between(b, a), DEG(75), 1e-5);
    /* Small angles keep their precision (no acos of a dot near 1). */
    b = quat_mul(a, quat_from_axis_angle(vec3_make(0, 0, 1), 1e-4f));
    assert_float_near(quat_angle_between(a, b), 1e-4, 2e-6);
}

static void test_from_to(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 8);
    for (int i = 0; i < 5000; i++) {
        Vec3 a = vec3_normalize(vec3_make(test_rng_float(&r, -1, 1), test_rng_float(&r, -1, 1),
                                          test_rng_float(&r, -1, 1)));
        Vec3 b =
            (i % 10 == 0)
                ? vec3_neg(a)
                : vec3_normalize(vec3_make(test_rng_float(&r, -1, 1), test_rng_float(&r, -1, 1),
                                           test_rng_float(&r, -1, 1)));
        Quat q = quat_from_to(a, b);
        assert_unit(q);
        Vec3 v = quat_rotate(q, a);
        assert_float_near(v.x, b.x, 2e-4);
        assert_float_near(v.y, b.y, 2e-4);
        assert_float_near(v.z, b.z, 2e-4);
    }
}

/* The column's listing (Game Developer, 1998): no shortest-path negation, and
 * for q2 = -q1 a perpendicular quaternion. Kept here only to pin how it fails. */
static Quat column_slerp(Quat a, Quat b, float t)
{
    double cosom = (double)quat_dot(a, b), s0, s1;
    Quat b2 = b;
    if (1.0 + cosom > 1e-3) {
        if (1.0 - cosom > 1e-3) {
            double omega = acos(cosom), sinom = sin(omega);
            s0 = sin((1.0 - t) * omega) / sinom;
            s1 = sin(t * omega) / sinom;
        } else {
            s0 = 1.0 - t;
            s1 = t;
        }
    } else {
        b2 = quat_make(-a.y, a.x, -a.w, a.z);
        s0 = sin((1.0 - t) * (PI_F / 2));
        s1 = sin(t * (PI_F / 2));
    }
    return quat_make((float)(s0 * a.x + s1 * b2.x), (float)(s0 * a.y + s1 * b2.y),
                     (float)(s0 * a.z + s1 * b2.z), (float)(s0 * a.w + s1 * b2.w));
}

static void test_slerp_column_case(void **state)
{
    (void)state;
    /* X = -332 and X = 28 degrees are one pose; as quaternions q2 = -q1. */
    Quat a = quat_from_euler_deg(vec3_make(-332, 0, 0));
    Quat b = quat_from_euler_deg(vec3_make(28, 0, 0));
    assert_float_near(quat_dot(a, b), -1.0f, 1e-6);
    for (int i = 0; i <= 100; i++) {
        float t = (float)i / 100.0f;
        Quat s = quat_slerp(a, b, t), n = quat_nlerp(a, b, t);
        assert_unit(s);
        assert_float_near(quat_angle_between(s, a), 0.0f, 1e-3);
        assert_float_near(quat_angle_between(n, a), 0.0f, 1e-3);
    }
    /* The listing swings the arm half a turn and ends 180 degrees from the
     * target. */
    Quat col = column_slerp(a, b, 1.0f);
    assert_float_near(quat_angle_between(col, b), PI_F, 1e-3);
    assert_float_near(quat_angle_between(column_slerp(a, b, 0.5f), a), PI_F / 2, 1e-3);
}

static void test_slerp_basics(void **state)
{
    (void)state;
    Quat a = quat_from_euler_deg(vec3_make(10, 0, 0)),
         b = quat_from_euler_deg(vec3_make(100, 0, 0));
    assert_true(test_quat_diff(quat_slerp(a, b, 0.0f), a) < 1e-6f);
    assert_true(test_quat_diff(quat_slerp(a, b, 1.0f), b) < 1e-6f);
    Quat mid = quat_slerp(a, b, 0.5f);
    assert_true(test_quat_diff(mid, quat_from_euler_deg(vec3_make(55, 0, 0))) < 1e-6f);
    /* Shortest arc: with b negated the answer is the same rotations. */
    for (int i = 0; i <= 10; i++) {
        float t = (float)i / 10.0f;
        assert_true(test_quat_diff(quat_slerp(a, quat_neg(b), t), quat_slerp(a, b, t)) < 1e-6f);
    }
    /* 350 -> 10 degrees about X goes through 0, a 20 degree swing. */
    Quat c = quat_slerp(quat_from_euler_deg(vec3_make(350, 0, 0)),
                        quat_from_euler_deg(vec3_make(10, 0, 0)), 0.5f);
    assert_true(test_quat_diff(c, quat_identity()) < 1e-6f);
    /* t outside [0, 1] is clamped; NaN counts as 0. */
    assert_true(test_quat_diff(quat_slerp(a, b, -0.5f), a) < 1e-6f);
    assert_true(test_quat_diff(quat_slerp(a, b, 7.0f), b) < 1e-6f);
    assert_true(test_quat_diff(quat_slerp(a, b, NAN), a) < 1e-6f);
    assert_true(test_quat_diff(quat_nlerp(a, b, 2.0f), b) < 1e-6f);
    assert_true(test_quat_diff(quat_nlerp(a, b, -INFINITY), a) < 1e-6f);
}

static void test_slerp_near_identical(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 9);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        Quat a = test_rng_quat(&r);
        float tiny = test_rng_float(&r, 0.0f, 0.05f);
        Quat b =
            quat_mul(a, quat_from_axis_angle(vec3_make(test_rng_float(&r, -1, 1), 1, 0), tiny));
        if (i % 7 == 0)
            b = a; /* exactly identical: dot = 1 */
        float t = test_rng_float(&r, 0, 1);
        Quat s = quat_slerp(a, b, t);
        assert_unit(s);
        double da[4] = {a.x, a.y, a.z, a.w}, db[4] = {b.x, b.y, b.z, b.w}, ref[4];
        quat_slerp_ref(da, db, t, ref);
        assert_true(test_quat_diff(s, quat_make((float)ref[0], (float)ref[1], (float)ref[2],
                                                (float)ref[3])) < 1e-6f);
    }
}

static void test_slerp_nearly_opposite(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 10);
    int cglm_far_from_unit = 0;
    for (int i = 0; i < 2000; i++) {
        Quat a = test_rng_quat(&r);
        Quat b = quat_neg(
            quat_mul(a, quat_from_axis_angle(vec3_make(0, 1, 0), test_rng_float(&r, 0, 1e-3f))));
        assert_true(quat_dot(a, b) < -0.9999f);
        float t = test_rng_float(&r, 0, 1);
        Quat s = quat_slerp(a, b, t);
        assert_unit(s);
        /* The same rotation as a (to within the tiny offset). */
        assert_true(quat_angle_between(s, a) < 2e-3f);
        versor ca = {a.x, a.y, a.z, a.w}, cb = {b.x, b.y, b.z, b.w}, cr;
        glm_quat_slerp(ca, cb, 0.5f, cr);
        float len = sqrtf(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2] + cr[3] * cr[3]);
        if (fabsf(len - 1.0f) > 0.5f)
            cglm_far_from_unit++;
    }
    /* cglm 0.8.8 negates the wrong input on this path and lerps through zero:
     * this is why the cross-check below skips these pairs. */
    assert_true(cglm_far_from_unit > 1000);
}

static void test_slerp_against_reference_and_cglm(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 11);
    float max_ref = 0.0f, max_cglm = 0.0f;
    for (int i = 0; i < 200000; i++) {
        Quat a = test_rng_quat(&r), b = test_rng_quat(&r);
        float t = test_rng_float(&r, 0, 1);
        Quat s = quat_slerp(a, b, t);
        double da[4] = {a.x, a.y, a.z, a.w}, db[4] = {b.x, b.y, b.z, b.w}, ref[4];
        quat_slerp_ref(da, db, t, ref);
        for (int k = 0; k < 4; k++) {
            float d = fabsf((&s.x)[k] - (float)ref[k]);
            max_ref = fmaxf(max_ref, d);
        }
        float dot = quat_dot(a, b);
        if (fabsf(dot) < 0.999f) { /* where cglm is right */
            versor ca = {a.x, a.y, a.z, a.w}, cb = {b.x, b.y, b.z, b.w}, cr;
            glm_quat_slerp(ca, cb, t, cr);
            max_cglm = fmaxf(max_cglm, test_quat_diff(s, quat_make(cr[0], cr[1], cr[2], cr[3])));
        }
        /* Constant angular velocity: a fraction t of the angle. */
        if (i % 10 == 0)
            assert_float_near(quat_angle_between(a, s), t * quat_angle_between(a, b), 2e-4);
    }
    print_message("slerp max error: %.3g vs double reference, %.3g vs cglm\n", (double)max_ref,
                  (double)max_cglm);
    assert_true(max_ref <= 1e-6f);
    /* cglm's float acosf and 1/sin(theta) lose digits as |dot| nears 1. */
    assert_true(max_cglm <= 1e-5f);
}

static void test_nlerp(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 12);
    for (int i = 0; i < PROPERTY_CASES; i++) {
        Quat a = test_rng_quat(&r), b = test_rng_quat(&r);
        float t = test_rng_float(&r, 0, 1);
        Quat n = quat_nlerp(a, b, t);
        assert_unit(n);
        versor ca = {a.x, a.y, a.z, a.w}, cb = {b.x, b.y, b.z, b.w}, cr;
        glm_quat_nlerp(ca, cb, t, cr);
        assert_true(test_quat_diff(n, quat_make(cr[0], cr[1], cr[2], cr[3])) < 2e-6f);
    }
    /* The column's figure 1: nlerp is slower at the ends and faster in the middle
     * of the swing; the two agree at the middle. */
    Quat a = quat_from_euler_deg(vec3_make(0, 0, 0)), b = quat_from_euler_deg(vec3_make(160, 0, 0));
    float full = quat_angle_between(a, b);
    assert_true(quat_angle_between(a, quat_nlerp(a, b, 0.25f)) < 0.25f * full - DEG(5));
    assert_true(quat_angle_between(a, quat_nlerp(a, b, 0.75f)) > 0.75f * full + DEG(5));
    assert_true(test_quat_diff(quat_nlerp(a, b, 0.5f), quat_slerp(a, b, 0.5f)) < 1e-6f);
}

static void test_lerp_plain(void **state)
{
    (void)state;
    /* Plain lerp is the comparison case: no sign fix, no normalisation. */
    Quat a = quat_identity(), b = quat_from_euler_deg(vec3_make(170, 0, 0));
    Quat l = quat_lerp(a, b, 0.5f);
    assert_true(quat_length(l) < 0.8f);
    Quat z = quat_lerp(a, quat_neg(a), 0.5f);
    assert_float_near(quat_length(z), 0.0f, 1e-7);
}

static void test_batch_matches_scalar(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 13);
    enum { N = 1037 };
    static Quat a[N], b[N], out[N], out2[N];
    for (int i = 0; i < N; i++) {
        a[i] = test_rng_quat(&r);
        b[i] = (i % 5 == 0) ? quat_neg(a[i]) : test_rng_quat(&r);
    }
    const Quat guard = {-7.0f, -7.0f, -7.0f, -7.0f}; /* no slerp returns it */
    for (int round = 0; round < 20; round++) {
        float t = test_rng_float(&r, -0.2f, 1.2f);
        /* n interpolations write out[0..n) and not one quaternion past it
         * (n = 0 writes nothing). */
        for (int n = 0; n < 40; n++) {
            for (int i = 0; i < 48; i++)
                out[i] = out2[i] = guard;
            quat_slerp_batch(a, b, t, out, n);
            quat_nlerp_batch(a, b, t, out2, n);
            for (int i = 0; i < 48; i++) {
                Quat s = i < n ? quat_slerp(a[i], b[i], t) : guard;
                Quat nl = i < n ? quat_nlerp(a[i], b[i], t) : guard;
                assert_memory_equal(&out[i], &s, sizeof s);
                assert_memory_equal(&out2[i], &nl, sizeof nl);
            }
        }
        quat_slerp_batch(a, b, t, out, N);
        quat_nlerp_batch(a, b, t, out2, N);
        for (int i = 0; i < N; i++) {
            Quat s = quat_slerp(a[i], b[i], t), nl = quat_nlerp(a[i], b[i], t);
            /* Same operations in the same order: the same bits. */
            assert_memory_equal(&out[i], &s, sizeof s);
            assert_memory_equal(&out2[i], &nl, sizeof nl);
        }
    }
    /* out may alias a. */
    memcpy(out, a, sizeof a);
    quat_slerp_batch(out, b, 0.3f, out, N);
    for (int i = 0; i < N; i++) {
        Quat s = quat_slerp(a[i], b[i], 0.3f);
        assert_memory_equal(&out[i], &s, sizeof s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normalize_uses_length),
        cmocka_unit_test(test_mul_matches_cglm),
        cmocka_unit_test(test_rotate_matches_cglm_and_matrix),
        cmocka_unit_test(test_inverse),
        cmocka_unit_test(test_euler_to_quat_matches_axis_products),
        cmocka_unit_test(test_euler_round_trip),
        cmocka_unit_test(test_euler_gimbal_lock),
        cmocka_unit_test(test_axis_angle),
        cmocka_unit_test(test_angle_between),
        cmocka_unit_test(test_from_to),
        cmocka_unit_test(test_slerp_column_case),
        cmocka_unit_test(test_slerp_basics),
        cmocka_unit_test(test_slerp_near_identical),
        cmocka_unit_test(test_slerp_nearly_opposite),
        cmocka_unit_test(test_slerp_against_reference_and_cglm),
        cmocka_unit_test(test_nlerp),
        cmocka_unit_test(test_lerp_plain),
        cmocka_unit_test(test_batch_matches_scalar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
