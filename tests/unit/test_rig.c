/* test_rig: the rig file reader (every rule it enforces) and the arm's forward
 * kinematics against positions worked out by hand. */
#include "test_util.h"

#include "sim/swing.h"

static const char *rig_text(void)
{
    static char text[16384];
    FILE *f = fopen(FIGHT_DATA_DIR "/rig/arm.json", "rb");
    assert_non_null(f);
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    return text;
}

/* The rig file with the first occurrence of `from` replaced by `to`. */
static int rig_parse_edited(const char *from, const char *to, Err *e)
{
    const char *text = rig_text();
    const char *at = strstr(text, from);
    assert_non_null(at);
    size_t head = (size_t)(at - text), len = strlen(text);
    size_t from_len = strlen(from), to_len = strlen(to);
    char *edited = malloc(len - from_len + to_len + 1);
    memcpy(edited, text, head);
    memcpy(edited + head, to, to_len);
    memcpy(edited + head + to_len, text + head + from_len, len - head - from_len + 1);
    Rig rig;
    int rc = rig_parse(&rig, edited, strlen(edited), "arm.json", e);
    free(edited);
    return rc;
}

static void test_builtin_matches_file(void **state)
{
    (void)state;
    Rig a, b;
    Err e;
    assert_int_equal(rig_load_builtin(&a, &e), 0);
    assert_int_equal(rig_load_file(&b, FIGHT_DATA_DIR "/rig/arm.json", &e), 0);
    assert_memory_equal(&a, &b, sizeof a);
    assert_float_near(a.bone[ARM_UPPER].length_m, 0.30f, 1e-7);
    assert_float_near(a.bone[ARM_LOWER].length_m, 0.27f, 1e-7);
    assert_float_near(a.bone[ARM_HAND].length_m, 0.09f, 1e-7);
    assert_float_near(a.blade_length_m, 0.85f, 1e-7);
    assert_float_near(a.shoulder.y, 1.45f, 1e-7);
    /* An elbow does not bend backwards; the shoulder is the slowest joint. */
    assert_true(a.bone[ARM_LOWER].min_deg[0] >= 0.0f);
    assert_true(a.bone[ARM_UPPER].top_speed_dps < a.bone[ARM_LOWER].top_speed_dps);
    assert_true(a.bone[ARM_LOWER].top_speed_dps < a.bone[ARM_HAND].top_speed_dps);
    for (int k = 0; k < ARM_BONES; k++)
        assert_true(a.bone[k].accel_dps2 > a.bone[k].top_speed_dps);
    /* One index: skeleton node b is bone b, the weapon after them. */
    assert_int_equal(a.skel.count, RIG_NODES);
    for (int k = 0; k < ARM_BONES; k++)
        assert_int_equal(skel_find(&a.skel, pose_bone_name(k)), k);
    assert_int_equal(skel_find(&a.skel, "weapon"), ARM_WEAPON);
}

static void test_fk_by_hand(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmPose p;
    memset(&p, 0, sizeof p);
    ArmRot r;
    pose_to_rot(&p, &r);
    Mat4 w[RIG_NODES];
    rig_world(&rig, NULL, &r, w);
    /* Hanging straight down from the shoulder. */
    Vec3 wrist = rig_bone_end(&rig, w, ARM_LOWER);
    assert_float_near(wrist.x, 0.2f, 1e-6);
    assert_float_near(wrist.y, 1.45f - 0.57f, 1e-6);
    Vec3 base, tip;
    rig_blade(&rig, w, &base, &tip);
    /* The blade leaves the grip (5 cm down the hand) forward, along -Z. */
    assert_float_near(base.y, 1.45f - 0.57f - 0.05f, 1e-6);
    assert_float_near(tip.z, -0.85f, 1e-6);
    assert_float_near(tip.y, base.y, 1e-6);
    /* Arm raised straight forward (X = 90), wrist bent down (hand X = -90): the
     * arm points along -Z, the hand hangs from the wrist (the grip 5 cm below
     * it) and the blade points forward again. */
    p.deg[ARM_UPPER] = vec3_make(90, 0, 0);
    p.deg[ARM_HAND] = vec3_make(-90, 0, 0);
    pose_to_rot(&p, &r);
    rig_world(&rig, NULL, &r, w);
    rig_blade(&rig, w, &base, &tip);
    assert_float_near(base.y, 1.45f - 0.05f, 1e-5);
    assert_float_near(base.z, -(0.30f + 0.27f), 1e-5);
    assert_float_near(tip.y, 1.45f - 0.05f, 1e-5);
    assert_float_near(tip.z, -(0.30f + 0.27f + 0.85f), 1e-5);
    /* Z abducts the arm out to the fighter's right (+X). */
    memset(&p, 0, sizeof p);
    p.deg[ARM_UPPER] = vec3_make(0, 0, 90);
    pose_to_rot(&p, &r);
    rig_world(&rig, NULL, &r, w);
    Vec3 elbow = rig_bone_end(&rig, w, ARM_UPPER);
    assert_float_near(elbow.x, 0.2f + 0.30f, 1e-5);
    assert_float_near(elbow.y, 1.45f, 1e-5);
    /* A body transform moves everything with it. */
    Mat4 body = mat4_translation(vec3_make(0, 0, -2));
    Mat4 w2[RIG_NODES];
    rig_world(&rig, &body, &r, w2);
    Vec3 e2 = rig_bone_end(&rig, w2, ARM_UPPER);
    assert_float_near(e2.z, elbow.z - 2.0f, 1e-6);
}

/* rig_world is built from rig_arm, the kinematics the simulation runs; both
 * agree with the skeleton's own forward kinematics (skinning's bind pose and
 * any posed skeleton) for random poses within the limits. */
static void test_fk_views_agree(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng rng;
    test_rng_seed(&rng, 77);
    for (int i = 0; i < 2000; i++) {
        ArmPose p = test_rng_pose(&rng, &rig);
        if (i == 0)
            memset(&p, 0, sizeof p);
        ArmRot r;
        pose_to_rot(&p, &r);
        RigArm arm;
        rig_arm(&rig, &r, &arm);
        Mat4 w[RIG_NODES], s[RIG_NODES];
        rig_world(&rig, NULL, &r, w);
        SkelPose sp;
        skel_pose_rest(&rig.skel, &sp);
        for (int b = 0; b < ARM_BONES; b++)
            sp.rotation[b] = r.q[b];
        skel_pose_to_world(&rig.skel, &sp, s);
        for (int n = 0; n < RIG_NODES; n++)
            for (int k = 0; k < 16; k++)
                assert_float_near(w[n].m[k], s[n].m[k], 2e-6);
        for (int b = 0; b < ARM_BONES; b++)
            assert_vec3_near(arm.joint[b + 1], rig_bone_end(&rig, w, b).x,
                             rig_bone_end(&rig, w, b).y, rig_bone_end(&rig, w, b).z, 2e-6);
        Vec3 base, tip;
        rig_blade(&rig, w, &base, &tip);
        assert_vec3_near(arm.blade_base, base.x, base.y, base.z, 0);
        assert_vec3_near(arm.blade_tip, tip.x, tip.y, tip.z, 2e-6);
        assert_float_near(vec3_distance(arm.blade_base, arm.blade_tip), rig.blade_length_m, 2e-6);
    }
}

static void test_hurt_capsules(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmRot rest;
    pose_to_rot(&rig.rest, &rest);
    Capsule c[HURT_COUNT];
    Mat4 opp = mat4_translation(vec3_make(0, 0, -1.3f));
    rig_hurt_capsules(&rig, &opp, &rest, c);
    assert_float_near(c[HURT_TORSO].a.z, -1.3f, 1e-6);
    assert_float_near(c[HURT_TORSO].radius, rig.torso.radius, 0);
    assert_float_near(vec3_distance(c[HURT_UPPER_ARM].a, c[HURT_UPPER_ARM].b), 0.30f, 1e-5);
    assert_float_near(vec3_distance(c[HURT_LOWER_ARM].a, c[HURT_LOWER_ARM].b), 0.27f, 1e-5);
    assert_float_near(vec3_distance(c[HURT_HAND].a, c[HURT_HAND].b), 0.09f, 1e-5);
    /* The arm's zones are its bones, joint to joint, with the arm's radius. */
    for (int b = 0; b < ARM_BONES; b++) {
        assert_float_near(c[b].radius, rig.arm_radius_m, 0);
        if (b > 0)
            assert_vec3_near(c[b].a, c[b - 1].b.x, c[b - 1].b.y, c[b - 1].b.z, 0);
        assert_string_equal(rig_hurt_name(b), pose_bone_name(b));
    }
    /* The opponent faces the other way: its shoulder is on our left. */
    Mat4 turned = swing_opponent_body(1.3f);
    rig_hurt_capsules(&rig, &turned, &rest, c);
    assert_float_near(c[HURT_UPPER_ARM].a.x, -rig.shoulder.x, 1e-6);
    assert_string_equal(rig_hurt_name(HURT_TORSO), "torso");
    assert_string_equal(rig_hurt_name(HURT_HEAD), "head");
    assert_string_equal(rig_hurt_name(HURT_COUNT), "none");
    assert_string_equal(rig_hurt_name(-1), "none");
}

static void expect_rig_error(const char *from, const char *to, int code, const char *needle)
{
    Err e;
    int rc = rig_parse_edited(from, to, &e);
    if (rc != code || !strstr(e.msg, needle))
        fail_msg("editing %s -> %s: got %d \"%s\", expected %d with \"%s\"", from, to, rc, e.msg,
                 code, needle);
}

static void test_rig_errors(void **state)
{
    (void)state;
    expect_rig_error("fight-rig/2", "fight-rig/1", ERR_VERSION,
                     "arm.json:2: format: \"fight-rig/1\" is not \"fight-rig/2\"");
    expect_rig_error("\"name\": \"lower_arm\"", "\"name\": \"forearm\"", ERR_INVALID,
                     "bones[1].name: expected \"lower_arm\"");
    expect_rig_error("\"length\": 0.30", "\"length\": -0.30", ERR_RANGE, "bones[0].length");
    expect_rig_error("\"top_speed_dps\": 720", "\"top_speed_dps\": 0", ERR_RANGE,
                     "bones[0].top_speed_dps");
    expect_rig_error("\"accel_dps2\": 5400", "\"accel_dps2\": -1", ERR_RANGE,
                     "arm.json:7: bones[1].accel_dps2: -1 is outside (0, 1e+07]");
    expect_rig_error(" \"accel_dps2\": 3600,", "", ERR_INVALID,
                     "bones[0]: missing key \"accel_dps2\"");
    expect_rig_error("\"x\": [0, 150]", "\"x\": [150, 0]", ERR_RANGE, "bones[1].limits.x");
    expect_rig_error("\"x\": [0, 150]", "\"x\": [0]", ERR_INVALID, "expected [min, max]");
    expect_rig_error("\"rest\": { \"upper_arm\": [20, 0, 10]",
                     "\"rest\": { \"upper_arm\": [200, 0, 10]", ERR_RANGE,
                     "rest.upper_arm.x = 200 is outside [-60, 180]");
    expect_rig_error("\"arm_radius\"", "\"arm_radius\": 1, \"leg_radius\"", ERR_INVALID,
                     "body.leg_radius: unknown key");
    expect_rig_error("\"shoulder\": [0.2, 1.45, 0.0]", "\"shoulder\": [0.2, 1.45]", ERR_INVALID,
                     "arm.json:3: shoulder: expected 3 numbers");
    expect_rig_error("\"direction\": [0.0, 0.0, -1.0]", "\"direction\": [0, 0, 0]", ERR_RANGE,
                     "weapon.direction: must not be zero");
    expect_rig_error("\"format\"", "\"format\": \"fight-rig/2\", \"format\"", ERR_INVALID,
                     "key appears twice");
    expect_rig_error("{", "[", ERR_INVALID, "arm.json:");
    Rig rig;
    Err e;
    assert_int_equal(rig_load_file(&rig, "/nonexistent/arm.json", &e), ERR_IO);
    assert_non_null(strstr(e.msg, "/nonexistent/arm.json: cannot open"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_matches_file), cmocka_unit_test(test_fk_by_hand),
        cmocka_unit_test(test_fk_views_agree),       cmocka_unit_test(test_hurt_capsules),
        cmocka_unit_test(test_rig_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
