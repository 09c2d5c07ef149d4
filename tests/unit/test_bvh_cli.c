/* test_bvh_cli: `fight-anim bvh` and `fight-anim import-bvh` run as programs:
 * output formats, exit statuses, messages on stderr, and the stock mocap
 * attack regenerated from the real boxing take. */
#include "test_util.h"

#include "io/attack.h"
#include "mocap/bvh.h"
#include "base/mem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ANIM FIGHT_BIN_DIR "/fight-anim"
#define CMU(name) FIGHT_CMU_BVH_DIR "/" name
#define TEST_BVH(name) FIGHT_TEST_DATA_DIR "/bvh/" name
#define OUT_MAX (64 * 1024)

/* The stock attack's recipe; docs/animation.md gives the same command. */
#define JAB_COMMAND                                                                                \
    ANIM " import-bvh " CMU(                                                                       \
        "Boxing_Toes.bvh") " --joints RightShoulder,RightElbow,RightWrist"                         \
                           " --from 1405 --to 1421 --turn 50 --name 'Mocap Jab'"

static char out[OUT_MAX], err[OUT_MAX];

static int run(const char *cmd)
{
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

/* Runs cmd, expecting the exit status and (if not NULL) a fragment of stderr. */
static void expect_status(const char *cmd, int status, const char *fragment)
{
    int rc = run(cmd);
    if (rc != status || (fragment && !strstr(err, fragment)))
        fail_msg("%s: exit %d, stderr \"%s\"; expected exit %d and \"%s\"", cmd, rc, err, status,
                 fragment ? fragment : "");
}

typedef struct Line {
    char name[BVH_NAME_MAX];
    double v[3];
} Line;

/* Splits `bvh` output into NAME X Y Z lines, checking each has exactly that
 * shape and numbers of at most 9 significant digits. */
static int parse_positions(const char *text, Line *lines, int max)
{
    int n = 0;
    for (const char *p = text; *p; n++) {
        assert_true(n < max);
        const char *eol = strchr(p, '\n');
        assert_non_null(eol);
        char line[256];
        snprintf(line, sizeof line, "%.*s", (int)(eol - p), p);
        char num[3][64], extra[8];
        int got =
            sscanf(line, "%63s %63s %63s %63s %7s", lines[n].name, num[0], num[1], num[2], extra);
        if (got != 4)
            fail_msg("not NAME X Y Z: \"%s\"", line);
        for (int k = 0; k < 3; k++) {
            char *end;
            lines[n].v[k] = strtod(num[k], &end);
            assert_true(*end == '\0');
            char again[64];
            snprintf(again, sizeof again, "%.9g", lines[n].v[k]);
            assert_string_equal(again, num[k]);
        }
        p = eol + 1;
    }
    return n;
}

static void test_positions_hand_computed(void **state)
{
    (void)state;
    static Line l[16];
    /* hand.bvh frame 1, worked out in test_bvh.c. */
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame 1 --end-sites", 0, NULL);
    assert_string_equal(err, "");
    assert_int_equal(parse_positions(out, l, 16), 4);
    const char *names[4] = {"Root", "Arm", "Hand", "Hand_End"};
    const double want[4][3] = {{0, 0, 0}, {0, 10, 0}, {-3, 10, 0}, {-1, 10, 0}};
    for (int i = 0; i < 4; i++) {
        assert_string_equal(l[i].name, names[i]);
        for (int k = 0; k < 3; k++)
            assert_float_near(l[i].v[k], want[i][k], 2e-5);
    }
    /* End Sites only when asked; frame 0 by default. */
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh"), 0, NULL);
    assert_int_equal(parse_positions(out, l, 16), 3);
    assert_string_equal(l[2].name, "Hand");
    assert_float_near(l[2].v[0], 110, 2e-5);
    assert_float_near(l[2].v[1], 5, 2e-5);
    /* Halfway between frames 0 and 1: the root halfway along. */
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --time 0.25", 0, NULL);
    assert_int_equal(parse_positions(out, l, 16), 3);
    assert_float_near(l[0].v[0], 50, 1e-5);
    assert_float_near(l[1].v[1], 7.0710678, 1e-4);
}

/* On a real take the lines follow the file's order and carry what the
 * library computes. */
static void test_positions_real_take(void **state)
{
    (void)state;
    static Line l[BVH_MAX_JOINTS];
    expect_status(ANIM " bvh " CMU("01_03.bvh") " --frame 2000 --end-sites", 0, NULL);
    int n = parse_positions(out, l, BVH_MAX_JOINTS);
    static Bvh bvh;
    Err e;
    assert_int_equal(bvh_load_file(&bvh, CMU("01_03.bvh"), NULL, &e), ERR_OK);
    assert_int_equal(n, bvh.joint_count);
    static BvhPose local, world;
    bvh_frame(&bvh, 2000, &local);
    bvh_world(&bvh, &local, &world);
    for (int i = 0; i < n; i++) {
        assert_string_equal(l[i].name, bvh.joint[i].name);
        const float *p = &world.position[i].x;
        for (int k = 0; k < 3; k++)
            assert_float_near(l[i].v[k], p[k], 1e-7 * (1.0 + fabs(p[k])));
    }
    bvh_free(&bvh);
}

/* The value of "key: value" in the --info output, or fail. */
static const char *info_value(const char *key)
{
    static char value[128];
    size_t n = strlen(key);
    for (const char *p = out; *p; p += strcspn(p, "\n") + (p[strcspn(p, "\n")] != '\0')) {
        if (strncmp(p, key, n) == 0 && strncmp(p + n, ": ", 2) == 0) {
            snprintf(value, sizeof value, "%.*s", (int)strcspn(p + n + 2, "\n"), p + n + 2);
            return value;
        }
    }
    fail_msg("no %s in \"%s\"", key, out);
    return NULL;
}

static int count_lines_starting(const char *prefix)
{
    int n = 0;
    for (const char *p = out; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
        n += strncmp(p, prefix, strlen(prefix)) == 0;
    return n;
}

static void test_info(void **state)
{
    (void)state;
    expect_status(ANIM " bvh " CMU("01_03.bvh") " --info", 0, NULL);
    assert_string_equal(info_value("file"), CMU("01_03.bvh"));
    assert_string_equal(info_value("joints"), "31");
    assert_string_equal(info_value("end_sites"), "7");
    assert_string_equal(info_value("channels"), "96");
    assert_string_equal(info_value("frames"), "4511");
    assert_string_equal(info_value("frame_time_s"), "0.0083333");
    assert_float_near(atof(info_value("frame_rate_hz")), 1.0 / 0.0083333, 1e-3);
    assert_float_near(atof(info_value("duration_s")), 4510 * 0.0083333, 1e-4);
    assert_int_equal(count_lines_starting("joint: "), 31);
    assert_int_equal(count_lines_starting("end_site: "), 7);
    assert_non_null(strstr(out, "\njoint: Hips - 6 Xposition Yposition Zposition Zrotation "
                                "Yrotation Xrotation\n"));
    assert_non_null(strstr(out, "\njoint: LHipJoint Hips 3 Zrotation Yrotation Xrotation\n"));
    assert_non_null(strstr(out, "\nend_site: Head_End Head\n"));
}

static void test_bvh_errors(void **state)
{
    (void)state;
    expect_status(ANIM " bvh /nonexistent.bvh", 1, "/nonexistent.bvh: cannot open");
    char path[512], cmd[1024];
    test_tmp_path(path, sizeof path, "bad.bvh");
    test_write_file(path, "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n"
                          "MOTION\nFrames: 2\nFrame Time: 0.1\n1\nbad\n");
    snprintf(cmd, sizeof cmd, ANIM " bvh '%s'", path);
    expect_status(cmd, 1, "bad.bvh:11: frame 1: value 1 (A.Xrotation) \"bad\" is not a number");
    assert_string_equal(out, "");
    remove(path);
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame 4", 2,
                  "--frame 4: expected a frame number from 0 to 3");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame 1.5", 2, "expected a frame number");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame -1", 2, "expected a frame number");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame one", 2, "\"one\" is not a number");
    /* A frame that is no number is bad usage before the take is read: a
     * file that is not there is not even opened. */
    expect_status(ANIM " bvh /nonexistent.bvh --frame abc", 2, "\"abc\" is not a number");
    expect_status(ANIM " bvh /nonexistent.bvh --frame 2.5", 2,
                  "--frame 2.5: expected a frame number (a whole number from 0)");
    expect_status(ANIM " import-bvh /nonexistent.bvh --joints A,B,C --from x --to 1", 2,
                  "\"x\" is not a number");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --time nan", 2, "not a finite number");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame", 2, "--frame needs a value");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --frame 1 --time 1", 2, "exclude each other");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --info --end-sites", 2, "--info takes no");
    expect_status(ANIM " bvh " TEST_BVH("hand.bvh") " --bogus", 2, "unknown option \"--bogus\"");
    expect_status(ANIM " bvh a.bvh b.bvh", 2, "one FILE only");
    expect_status(ANIM " bvh", 2, "FILE is missing");
    expect_status(ANIM " bvh --help", 0, NULL);
    assert_non_null(strstr(out, "usage: fight-anim bvh FILE [--frame N | --time T] [--end-sites]"));
    /* A warning is not an error. */
    expect_status(
        ANIM " bvh " CMU("Boxing_Toes.bvh") " --frame 3068", 0,
        "fight-anim bvh: warning: " CMU("Boxing_Toes.bvh") ":3199: ignoring 1 line "
                                                           "after the 3069 frames declared");
}

/* The T-pose and the hanging arm of a written take, through the command. */
static void test_import_known_poses(void **state)
{
    (void)state;
    char path[512], cmd[1024];
    test_tmp_path(path, sizeof path, "tpose.bvh");
    test_write_file(path, "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation "
                          "Xrotation Yrotation\n"
                          "JOINT RightShoulder\n{\nOFFSET -18 30 0\nCHANNELS 3 Zrotation "
                          "Xrotation Yrotation\n"
                          "JOINT RightElbow\n{\nOFFSET -28 0 0\nCHANNELS 0\n"
                          "JOINT RightWrist\n{\nOFFSET -25 0 0\nCHANNELS 0\n"
                          "End Site\n{\nOFFSET -9 0 0\n}\n}\n}\n}\n}\n"
                          "MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 0 0 0\n0 0 0 90 0 0\n");
    snprintf(cmd, sizeof cmd,
             ANIM " import-bvh '%s' --joints RightShoulder,RightElbow,RightWrist --from 0 --to 1",
             path);
    expect_status(cmd, 0, NULL);
    assert_string_equal(err, "");
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    Err e;
    if (attack_parse(&rig, out, strlen(out), "stdout", &a, &e))
        fail_msg("%s", e.msg);
    /* The default name is the file's base name. */
    char name[64];
    snprintf(name, sizeof name, "%s", strrchr(path, '/') + 1);
    name[strcspn(name, ".")] = '\0';
    assert_string_equal(a.name, name);
    assert_int_equal(a.interp, INTERP_SLERP);
    /* Out to the right (Rz 90), then hanging (all zero). */
    assert_vec3_near(a.start.deg[ARM_UPPER], 0, 0, 90, 1e-3);
    assert_vec3_near(a.start.deg[ARM_LOWER], 0, 0, 0, 1e-3);
    assert_vec3_near(a.start.deg[ARM_HAND], 0, 0, 0, 1e-3);
    assert_vec3_near(a.end.deg[ARM_UPPER], 0, 0, 0, 1e-3);
    /* A turn of 90 to the right: the T-pose arm now points forward. */
    snprintf(cmd, sizeof cmd,
             ANIM " import-bvh '%s' --joints RightShoulder,RightElbow,RightWrist --from 0 --to 1 "
                  "--turn 90 --name Turned",
             path);
    expect_status(cmd, 0, NULL);
    assert_int_equal(attack_parse(&rig, out, strlen(out), "stdout", &a, &e), ERR_OK);
    assert_string_equal(a.name, "Turned");
    ArmRot rot;
    pose_to_rot(&a.start, &rot);
    Vec3 dir = quat_rotate(rot.q[ARM_UPPER], vec3_make(0, -1, 0));
    assert_vec3_near(dir, 0, 0, -1, 1e-5);
    remove(path);
}

/* import-bvh on the boxing take with args, expecting status and a message. */
static void expect_import(const char *args, int status, const char *fragment)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, ANIM " import-bvh " CMU("Boxing_Toes.bvh") " %s", args);
    expect_status(cmd, status, fragment);
}

static void test_import_errors(void **state)
{
    (void)state;
    const char *arm = "--joints RightShoulder,RightElbow,RightWrist";
    char args[256];
    expect_import("--joints RightShoulder,Elbow,RightWrist --from 0 --to 1", 2,
                  "the elbow joint \"Elbow\" is not in the file");
    expect_import("--joints RightShoulder,RightElbow --from 0 --to 1", 2,
                  "expected three names, SHOULDER,ELBOW,WRIST");
    expect_import("--joints A,B,C,D --from 0 --to 1", 2, "expected three names");
    expect_import("--joints RightWrist,RightElbow,RightShoulder --from 0 --to 1", 2,
                  "the elbow \"RightElbow\" is not below the shoulder \"RightWrist\"");
    snprintf(args, sizeof args, "%s --from 0 --to 3069", arm);
    expect_import(args, 2, "--to 3069: expected a frame number from 0 to 3068");
    snprintf(args, sizeof args, "%s --from 0", arm);
    expect_import(args, 2, "FILE, --joints, --from and --to are all needed");
    snprintf(args, sizeof args, "%s --from 0 --to 1 --name ''", arm);
    expect_import(args, 2, "--name is empty");
    snprintf(args, sizeof args, "%s --from 0 --to 1 --turn left", arm);
    expect_import(args, 2, "--turn: \"left\" is not a number");
    expect_status(ANIM " import-bvh /nonexistent.bvh --joints A,B,C --from 0 --to 1", 1,
                  "cannot open");
    /* 01_01's RightHand and RightFingerBase are at one place: the message
     * names the joint to use instead, and that joint works. */
    expect_status(ANIM " import-bvh " CMU("01_01.bvh") " --joints RightArm,RightForeArm,RightHand"
                                                       " --from 0 --to 10",
                  2,
                  "the bone from \"RightHand\" to \"RightFingerBase\" has no length: the two "
                  "joints are at one place; name \"RightFingerBase\" as the wrist instead "
                  "(RightArm,RightForeArm,RightFingerBase)");
    expect_status(
        ANIM " import-bvh " CMU(
            "01_01.bvh") " --joints RightArm,RightForeArm,RightFingerBase --from 0 --to 10",
        0, NULL);
    assert_non_null(strstr(out, "\"format\": \"fight-attack/1\""));
    /* The same for the other arm's bones: an elbow named on the shoulder's
     * place is told the joint below it. */
    expect_status(ANIM
                  " import-bvh " CMU("01_01.bvh") " --joints RightHand,RightFingerBase,RFingers"
                                                  " --from 0 --to 10",
                  2, "has no length: the two joints are at one place");
    expect_status(ANIM " import-bvh --help", 0, NULL);
    assert_non_null(strstr(out, "usage: fight-anim import-bvh FILE --joints SHOULDER,ELBOW,WRIST"));
}

/* The stock attack: regenerated from the real take, it is the committed file,
 * it validates, and the clamps it needed are reported one per line. */
static void test_stock_mocap_attack(void **state)
{
    (void)state;
    expect_status(JAB_COMMAND, 0, NULL);
    size_t len;
    FILE *f = fopen(FIGHT_DATA_DIR "/attacks/mocap_jab.json", "rb");
    assert_non_null(f);
    static char committed[OUT_MAX];
    len = fread(committed, 1, sizeof committed - 1, f);
    fclose(f);
    committed[len] = '\0';
    assert_string_equal(out, committed);
    /* Every clamp has its own warning line naming key, frame, bone and axis. */
    int clamps = 0;
    for (const char *p = err; (p = strstr(p, "clamped to")); p++)
        clamps++;
    assert_true(clamps >= 1);
    assert_non_null(
        strstr(err, "fight-anim import-bvh: warning: start (frame 1405) lower_arm.z = "));
    assert_non_null(strstr(err, "is outside [0, 0], clamped to 0\n"));
    expect_status(ANIM " attack " FIGHT_DATA_DIR "/attacks/mocap_jab.json", 0, NULL);
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    test_load_stock(&rig, "mocap_jab.json", &a);
    AttackStats s;
    attack_stats(&rig, &a, NULL, &s);
    char *stats = attack_stats_to_json(&s);
    assert_non_null(stats);
    assert_true(strncmp(out, stats, strlen(stats)) == 0);
    mem_free(stats);
    /* A jab: a straight arm at the end, the fist ahead of the shoulder at
     * about its height. */
    ArmRot end;
    pose_to_rot(&a.end, &end);
    Mat4 m[RIG_NODES];
    rig_world(&rig, NULL, &end, m);
    Vec3 fist = rig_bone_end(&rig, m, ARM_HAND);
    assert_true(a.end.deg[ARM_LOWER].x < 20.0f);
    assert_float_near(fist.x, rig.shoulder.x, 0.1);
    assert_true(fist.z < -0.5f);
    assert_float_near(fist.y, rig.shoulder.y, 0.3);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_positions_hand_computed),
        cmocka_unit_test(test_positions_real_take),
        cmocka_unit_test(test_info),
        cmocka_unit_test(test_bvh_errors),
        cmocka_unit_test(test_import_known_poses),
        cmocka_unit_test(test_import_errors),
        cmocka_unit_test(test_stock_mocap_attack),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
