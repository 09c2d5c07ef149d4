/* test_retarget: a mocap arm onto the fighter's arm.
 *
 * A synthetic take (a T-pose skeleton facing +Z with both arms along X, as
 * BVH and the CMU files stand) is posed with random channel values; the
 * expectations come from geometry worked out independently of the code: the
 * body frame to the fighter's is (x, y, z) -> (-x, y, -z); our bones must point
 * where the mocap bones point; each bone's forward side (its -Z, the blade's
 * side for the hand) must follow the mocap joint's forward side (its +Z, the
 * thumb's side of a T-pose hand). */
#include "test_util.h"

#include "mocap/bvh.h"
#include "base/mem.h"
#include "mocap/retarget.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Channels per frame: Hips 6, Chest 3, then shoulder, elbow, wrist of the
 * right arm and of the left, 3 each (Zrotation Xrotation Yrotation). */
#define TAKE_CHANNELS 27

static const char *const take_hierarchy =
    "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n"
    "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT Chest\n{\nOFFSET 0 20 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT RightShoulder\n{\nOFFSET -18 10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT RightElbow\n{\nOFFSET -28 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT RightWrist\n{\nOFFSET -25 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "End Site\n{\nOFFSET -9 0 0\n}\n}\n}\n}\n"
    "JOINT LeftShoulder\n{\nOFFSET 18 10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT LeftElbow\n{\nOFFSET 28 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT LeftWrist\n{\nOFFSET 25 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "End Site\n{\nOFFSET 9 0 0\n}\n}\n}\n}\n}\n}\n";

/* Parses the take with the given frames (TAKE_CHANNELS values each). */
static void take_parse(Bvh *bvh, const float *frames, int count)
{
    size_t cap = 4096 + (size_t)count * TAKE_CHANNELS * 24, n = 0;
    char *text = mem_alloc(cap);
    assert_non_null(text);
    n += (size_t)snprintf(text, cap, "%sMOTION\nFrames: %d\nFrame Time: 0.01\n", take_hierarchy,
                          count);
    for (int f = 0; f < count; f++) {
        for (int c = 0; c < TAKE_CHANNELS; c++)
            n += (size_t)snprintf(text + n, cap - n, "%s%.9g", c ? " " : "",
                                  (double)frames[f * TAKE_CHANNELS + c]);
        n += (size_t)snprintf(text + n, cap - n, "\n");
    }
    Err e;
    if (bvh_parse(bvh, text, n, "take", NULL, &e))
        fail_msg("%s", e.msg);
    mem_free(text);
}

static void find_arm(const Bvh *bvh, int left, RetargetArm *arm)
{
    Err e;
    int rc = left ? retarget_arm_find(bvh, "LeftShoulder", "LeftElbow", "LeftWrist", arm, &e)
                  : retarget_arm_find(bvh, "RightShoulder", "RightElbow", "RightWrist", arm, &e);
    if (rc)
        fail_msg("%s", e.msg);
    assert_int_equal(arm->mirror, left);
}

/* The retargeted arm at a frame, the body frame that frame's heading. */
static void arm_at(const Bvh *bvh, const RetargetArm *arm, int frame, ArmRot *rot, BvhPose *world)
{
    BvhPose local;
    assert_int_equal(bvh_frame(bvh, frame, &local), ERR_OK);
    bvh_world(bvh, &local, world);
    retarget_arm_rot(arm, world, retarget_heading(world), rot);
}

/* Euler angles in degrees, to a thousandth. */
#define assert_vec3_near_deg(v, X, Y, Z) assert_vec3_near(v, X, Y, Z, 1e-3)

static Vec3 to_fighter(Vec3 body)
{
    return vec3_make(-body.x, body.y, -body.z);
}

/* The heading of the take's root, done by hand: its +Z laid flat. */
static Vec3 body_of(const BvhPose *world, Vec3 v)
{
    Vec3 f = quat_rotate(world->rotation[0], vec3_make(0, 0, 1));
    float yaw = atan2f(f.x, f.z);
    /* Undo a turn of yaw about +Y. */
    float c = cosf(yaw), s = sinf(yaw);
    return vec3_make(c * v.x - s * v.z, v.y, s * v.x + c * v.z);
}

static void assert_dir_near(Vec3 a, Vec3 b, float eps)
{
    a = vec3_normalize(a);
    b = vec3_normalize(b);
    if (vec3_distance(a, b) > eps)
        fail_msg("direction (%.6f %.6f %.6f), expected (%.6f %.6f %.6f)", (double)a.x, (double)a.y,
                 (double)a.z, (double)b.x, (double)b.y, (double)b.z);
}

static void random_frame(TestRng *rng, float *v, float spread)
{
    for (int c = 0; c < TAKE_CHANNELS; c++)
        v[c] = c < 3 ? test_rng_float(rng, -100.0f, 100.0f) : test_rng_float(rng, -spread, spread);
}

static void test_tpose_and_hanging(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    float frames[3 * TAKE_CHANNELS] = {0};
    /* Frame 1: the right shoulder turned Rz(90), which takes -X to -Y: the arm
     * hangs. Frame 2: Ry(90) takes -X to +Z: the arm points forward. */
    frames[TAKE_CHANNELS + 9] = 90.0f;
    frames[2 * TAKE_CHANNELS + 11] = 90.0f;
    Bvh bvh;
    take_parse(&bvh, frames, 3);
    RetargetArm arm;
    find_arm(&bvh, 0, &arm);
    ArmRot rot;
    ArmPose pose;
    BvhPose world;
    /* The T-pose: the arm straight out to the fighter's right, Rz(90). */
    arm_at(&bvh, &arm, 0, &rot, &world);
    retarget_pose_from_rot(&rig, &rot, &pose);
    assert_vec3_near_deg(pose.deg[ARM_UPPER], 0, 0, 90);
    assert_vec3_near_deg(pose.deg[ARM_LOWER], 0, 0, 0);
    assert_vec3_near_deg(pose.deg[ARM_HAND], 0, 0, 0);
    /* Hanging: our all-zero pose. */
    arm_at(&bvh, &arm, 1, &rot, &world);
    retarget_pose_from_rot(&rig, &rot, &pose);
    assert_vec3_near_deg(pose.deg[ARM_UPPER], 0, 0, 0);
    assert_vec3_near_deg(pose.deg[ARM_LOWER], 0, 0, 0);
    /* Forward: the upper arm along -Z. */
    arm_at(&bvh, &arm, 2, &rot, &world);
    Vec3 dir = quat_rotate(rot.q[ARM_UPPER], vec3_make(0, -1, 0));
    assert_dir_near(dir, vec3_make(0, 0, -1), 1e-5f);
    bvh_free(&bvh);
}

/* Our bones point where the mocap's do and keep their forward sides, over
 * random poses of the whole body. */
static void test_directions_and_twist(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    enum { N = 200 };
    static float frames[N * TAKE_CHANNELS];
    TestRng rng;
    test_rng_seed(&rng, 0xA23);
    for (int f = 0; f < N; f++)
        random_frame(&rng, frames + f * TAKE_CHANNELS, 180.0f);
    static Bvh bvh;
    take_parse(&bvh, frames, N);
    const char *names[2][4] = {{"RightShoulder", "RightElbow", "RightWrist", "RightWrist_End"},
                               {"LeftShoulder", "LeftElbow", "LeftWrist", "LeftWrist_End"}};
    for (int left = 0; left < 2; left++) {
        RetargetArm arm;
        find_arm(&bvh, left, &arm);
        for (int f = 0; f < N; f++) {
            ArmRot rot;
            BvhPose world;
            arm_at(&bvh, &arm, f, &rot, &world);
            Mat4 m[RIG_NODES];
            rig_world(&rig, NULL, &rot, m);
            for (int b = 0; b < ARM_BONES; b++) {
                int from = bvh_find(&bvh, names[left][b]), to = bvh_find(&bvh, names[left][b + 1]);
                Vec3 want =
                    to_fighter(body_of(&world, vec3_sub(world.position[to], world.position[from])));
                Vec3 fwd = to_fighter(
                    body_of(&world, quat_rotate(world.rotation[from], vec3_make(0, 0, 1))));
                if (left) {
                    want.x = -want.x;
                    fwd.x = -fwd.x;
                }
                Vec3 ours = vec3_sub(rig_bone_end(&rig, m, b), mat4_get_translation(&m[b]));
                assert_dir_near(ours, want, 2e-4f);
                assert_dir_near(mat4_transform_dir(&m[b], vec3_make(0, 0, -1)), fwd, 2e-4f);
            }
        }
    }
    bvh_free(&bvh);
}

/* A left arm moving as the mirror image of the right gives the same attack. */
static void test_left_arm_mirrors(void **state)
{
    (void)state;
    enum { N = 50 };
    static float frames[N * TAKE_CHANNELS];
    TestRng rng;
    test_rng_seed(&rng, 0x1EF7);
    for (int f = 0; f < N; f++) {
        float *v = frames + f * TAKE_CHANNELS;
        random_frame(&rng, v, 170.0f);
        for (int c = 3; c < 9; c++)
            v[c] = 0.0f; /* a body without turns, its own mirror image */
        /* Mirrored in x: turns about X stay, about Y and Z change sign. */
        for (int k = 0; k < 9; k += 3) {
            v[18 + k] = -v[9 + k];
            v[19 + k] = v[10 + k];
            v[20 + k] = -v[11 + k];
        }
    }
    static Bvh bvh;
    take_parse(&bvh, frames, N);
    RetargetArm right, left;
    find_arm(&bvh, 0, &right);
    find_arm(&bvh, 1, &left);
    for (int f = 0; f < N; f++) {
        ArmRot a, b;
        BvhPose world;
        arm_at(&bvh, &right, f, &a, &world);
        arm_at(&bvh, &left, f, &b, &world);
        for (int k = 0; k < ARM_BONES; k++)
            assert_float_near(test_quat_diff(a.q[k], b.q[k]), 0.0, 2e-5);
    }
    bvh_free(&bvh);
}

/* Turning and moving the whole take about the vertical changes nothing. */
static void test_heading_and_place_do_not_matter(void **state)
{
    (void)state;
    enum { N = 60 };
    static float frames[2 * N * TAKE_CHANNELS];
    TestRng rng;
    test_rng_seed(&rng, 0x4EAD);
    for (int f = 0; f < N; f++) {
        float *v = frames + 2 * f * TAKE_CHANNELS, *turned = v + TAKE_CHANNELS;
        random_frame(&rng, v, 150.0f);
        v[3] = v[4] = v[5] = 0.0f;
        memcpy(turned, v, sizeof(float) * TAKE_CHANNELS);
        turned[0] += 300.0f;
        turned[2] -= 70.0f;
        turned[5] = test_rng_float(&rng, -180.0f, 180.0f); /* Yrotation of the root */
    }
    static Bvh bvh;
    take_parse(&bvh, frames, 2 * N);
    RetargetArm arm;
    find_arm(&bvh, 0, &arm);
    for (int f = 0; f < N; f++) {
        ArmRot a, b;
        BvhPose world;
        arm_at(&bvh, &arm, 2 * f, &a, &world);
        arm_at(&bvh, &arm, 2 * f + 1, &b, &world);
        for (int k = 0; k < ARM_BONES; k++)
            assert_float_near(test_quat_diff(a.q[k], b.q[k]), 0.0, 2e-5);
    }
    bvh_free(&bvh);
}

/* Between the shoulder and the elbow a twist joint: the directions still
 * match exactly (the final shortest turn). */
static void test_joints_need_not_be_parent_and_child(void **state)
{
    (void)state;
    const char *text =
        "HIERARCHY\nROOT S\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "JOINT Roll\n{\nOFFSET -10 1 0\nCHANNELS 1 Xrotation\n"
        "JOINT E\n{\nOFFSET -15 -1 2\nCHANNELS 1 Xrotation\n"
        "JOINT W\n{\nOFFSET -20 0 0\nCHANNELS 0\n"
        "JOINT Fingers\n{\nOFFSET -8 0 0\nCHANNELS 0\n}\n}\n}\n}\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 1\n10 20 30 40 50\n-60 15 70 -20 80\n";
    Bvh bvh;
    Err e;
    assert_int_equal(bvh_parse(&bvh, text, strlen(text), "roll", NULL, &e), ERR_OK);
    RetargetArm arm;
    assert_int_equal(retarget_arm_find(&bvh, "S", "E", "W", &arm, &e), ERR_OK);
    assert_int_equal(arm.end[ARM_HAND], bvh_find(&bvh, "Fingers"));
    for (int f = 0; f < 2; f++) {
        ArmRot rot;
        BvhPose world;
        arm_at(&bvh, &arm, f, &rot, &world);
        Vec3 want = to_fighter(
            body_of(&world, vec3_sub(world.position[bvh_find(&bvh, "E")], world.position[0])));
        assert_dir_near(quat_rotate(rot.q[ARM_UPPER], vec3_make(0, -1, 0)), want, 1e-5f);
    }
    bvh_free(&bvh);
}

static void test_find_errors(void **state)
{
    (void)state;
    float frame[TAKE_CHANNELS] = {0};
    Bvh bvh;
    take_parse(&bvh, frame, 1);
    RetargetArm arm;
    Err e;
    assert_int_equal(retarget_arm_find(&bvh, "RightShoulder", "RightElbo", "RightWrist", &arm, &e),
                     ERR_NOTFOUND);
    assert_string_equal(e.msg, "the elbow joint \"RightElbo\" is not in the file");
    assert_int_equal(retarget_arm_find(&bvh, "RightShoulder", "LeftElbow", "LeftWrist", &arm, &e),
                     ERR_INVALID);
    assert_string_equal(e.msg,
                        "the elbow \"LeftElbow\" is not below the shoulder \"RightShoulder\"");
    assert_int_equal(
        retarget_arm_find(&bvh, "RightShoulder", "RightElbow", "RightWrist_End", &arm, &e),
        ERR_INVALID);
    assert_string_equal(e.msg, "the wrist \"RightWrist_End\" is an End Site, not a joint");
    bvh_free(&bvh);
    const char *bare = "HIERARCHY\nROOT S\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n"
                       "JOINT E\n{\nOFFSET -15 0 0\nCHANNELS 0\n"
                       "JOINT W\n{\nOFFSET -20 0 0\nCHANNELS 0\n}\n}\n}\n"
                       "MOTION\nFrames: 1\nFrame Time: 1\n0\n";
    assert_int_equal(bvh_parse(&bvh, bare, strlen(bare), "bare", NULL, &e), ERR_OK);
    assert_int_equal(retarget_arm_find(&bvh, "S", "E", "W", &arm, &e), ERR_INVALID);
    assert_string_equal(e.msg, "the wrist \"W\" has no child joint or End Site to point the hand");
    bvh_free(&bvh);
}

/* Of the two Euler triples of a rotation, the one nearer the limits. */
static void test_euler_choice(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    /* upper_arm (-100, 85, 0): x is 40 below its limit of -60. Its twin
     * (80, 95, 180) is 5 past y's and 20 past z's: the nearer. */
    ArmRot rot;
    rot.q[ARM_UPPER] = quat_from_euler_deg(vec3_make(-100, 85, 0));
    rot.q[ARM_LOWER] = quat_from_euler_deg(vec3_make(30, 10, 0));
    rot.q[ARM_HAND] = quat_identity();
    ArmPose pose;
    retarget_pose_from_rot(&rig, &rot, &pose);
    assert_vec3_near_deg(pose.deg[ARM_UPPER], 80, 95, 180);
    assert_vec3_near_deg(pose.deg[ARM_LOWER], 30, 10, 0);
    /* Float noise just past a limit goes onto it; more is left for the clamp. */
    rot.q[ARM_LOWER] = quat_from_euler_deg(vec3_make(30, 0, -2e-4f));
    rot.q[ARM_HAND] = quat_from_euler_deg(vec3_make(0, 0, 45));
    retarget_pose_from_rot(&rig, &rot, &pose);
    assert_true(pose.deg[ARM_LOWER].z == 0.0f);
    assert_float_near(pose.deg[ARM_HAND].z, 45, 1e-3);
    /* Whatever triple is chosen, it is the same rotation. */
    TestRng rng;
    test_rng_seed(&rng, 0xE01);
    for (int i = 0; i < 2000; i++) {
        for (int b = 0; b < ARM_BONES; b++)
            rot.q[b] = test_rng_quat(&rng);
        retarget_pose_from_rot(&rig, &rot, &pose);
        for (int b = 0; b < ARM_BONES; b++)
            assert_float_near(test_quat_diff(quat_from_euler_deg(pose.deg[b]), rot.q[b]), 0.0,
                              2e-5);
    }
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tpose_and_hanging),
        cmocka_unit_test(test_directions_and_twist),
        cmocka_unit_test(test_left_arm_mirrors),
        cmocka_unit_test(test_heading_and_place_do_not_matter),
        cmocka_unit_test(test_joints_need_not_be_parent_and_child),
        cmocka_unit_test(test_find_errors),
        cmocka_unit_test(test_euler_choice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
