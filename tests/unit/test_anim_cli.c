/* test_anim_cli: the real fight-anim program, run as a user would: outputs
 * parsed and compared with the library, batch mode, negative numbers, help,
 * and every kind of bad input giving a message on stderr and a non-zero exit. */
#include "test_util.h"

#include "base/file.h"
#include "base/mem.h"

#define ANIM FIGHT_BIN_DIR "/fight-anim"

static char out[65536], err[65536];

static int anim(const char *args, const char *input)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' %s", ANIM, args);
    return test_run(cmd, input, out, sizeof out, err, sizeof err);
}

static Quat parse_quat(const char *line)
{
    Quat q;
    if (sscanf(line, "%f %f %f %f", &q.x, &q.y, &q.z, &q.w) != 4)
        fail_msg("not a quaternion: \"%s\"", line);
    return q;
}

/* Exactly equal as numbers (the printed form drops the sign of a zero). */
static int quat_same(Quat a, Quat b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

/* Every printed number has at least 9 significant digits where it needs them:
 * reading it back gives the float the library computed, exactly. */
static void test_euler2quat(void **state)
{
    (void)state;
    assert_int_equal(anim("euler2quat -332 0 0", NULL), 0);
    Quat q = parse_quat(out);
    Quat want = quat_from_euler_deg(vec3_make(-332, 0, 0));
    assert_true(quat_same(q, want));
    assert_int_equal(anim("euler2quat 10.5 -20.25 30", NULL), 0);
    q = parse_quat(out);
    want = quat_from_euler_deg(vec3_make(10.5f, -20.25f, 30));
    assert_true(quat_same(q, want));
    assert_string_equal(err, "");
    /* The sign of a zero is not printed. */
    assert_int_equal(anim("euler2quat 0 0 0", NULL), 0);
    assert_string_equal(out, "0 0 0 1\n");
}

static void test_batch_mode(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 61);
    char input[16384] = "# Euler angles, one set a line\n\n";
    Vec3 e[200];
    for (int i = 0; i < 200; i++) {
        e[i] = vec3_make(test_rng_float(&r, -400, 400), test_rng_float(&r, -400, 400),
                         test_rng_float(&r, -400, 400));
        size_t used = strlen(input);
        snprintf(input + used, sizeof input - used, "%.9g\t%.9g  %.9g\r\n", (double)e[i].x,
                 (double)e[i].y, (double)e[i].z);
    }
    assert_int_equal(anim("euler2quat", input), 0);
    char *line = out;
    for (int i = 0; i < 200; i++) {
        Quat q = parse_quat(line);
        Quat want = quat_from_euler_deg(e[i]);
        if (!quat_same(q, want))
            fail_msg("line %d: %s", i + 1, line);
        line = strchr(line, '\n');
        assert_non_null(line);
        line++;
    }
    assert_string_equal(line, "");
    /* The first bad line stops the run and is named. */
    assert_int_equal(anim("euler2quat", "1 2 3\n4 5\n"), 1);
    assert_string_equal(err, "fight-anim: stdin:2: expected 3 numbers (X Y Z), found 2\n");
    assert_int_equal(anim("euler2quat", "1 2 3\n4 5 x\n"), 1);
    assert_string_equal(err, "fight-anim: stdin:2: \"x\" is not a number\n");
    assert_int_equal(anim("euler2quat", "1 2 nan\n"), 1);
    assert_string_equal(err, "fight-anim: stdin:1: \"nan\" is not a finite number\n");
    assert_int_equal(anim("euler2quat", "1 2 3 4\n"), 1);
    assert_int_equal(anim("euler2quat", ""), 0);
    assert_string_equal(out, "");
}

static void test_slerp_nlerp(void **state)
{
    (void)state;
    TestRng r;
    test_rng_seed(&r, 62);
    for (int i = 0; i < 20; i++) {
        Quat a = test_rng_quat(&r), b = test_rng_quat(&r);
        float t = test_rng_float(&r, 0, 1);
        char args[512];
        snprintf(args, sizeof args, "slerp %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g",
                 (double)a.x, (double)a.y, (double)a.z, (double)a.w, (double)b.x, (double)b.y,
                 (double)b.z, (double)b.w, (double)t);
        assert_int_equal(anim(args, NULL), 0);
        Quat got = parse_quat(out);
        assert_true(test_quat_diff(got, quat_slerp(a, b, t)) < 1e-6f);
        char nargs[520];
        snprintf(nargs, sizeof nargs, "nlerp%s", args + 5);
        assert_int_equal(anim(nargs, NULL), 0);
        got = parse_quat(out);
        assert_true(test_quat_diff(got, quat_nlerp(a, b, t)) < 1e-6f);
    }
    /* The column's case: the same pose either way, so no motion at all. */
    assert_int_equal(
        anim("slerp -0.241921902 0 0 -0.970295727 0.241921902 0 0 0.970295727 0.5", NULL), 0);
    Quat got = parse_quat(out);
    assert_true(test_quat_diff(got, quat_from_euler_deg(vec3_make(28, 0, 0))) < 1e-6f);
    /* Inputs are normalised; zero is an error; t is clamped. */
    assert_int_equal(anim("slerp 0 0 0 2 0 0 0 2 0.5", NULL), 0);
    assert_string_equal(out, "0 0 0 1\n");
    assert_int_equal(anim("slerp 0 0 0 0 0 0 0 1 0.5", NULL), 1);
    assert_string_equal(err, "fight-anim: arguments: first quaternion has zero length\n");
    assert_int_equal(anim("nlerp 0 0 0 1 1 0 0 0 7", NULL), 0);
    assert_string_equal(out, "1 0 0 0\n");
    assert_int_equal(anim("slerp", "0 0 0 1 0 0 0 1 0.5\n0 0 0 1 0 0 0 1\n"), 1);
    assert_string_equal(out, "0 0 0 1\n");
    assert_non_null(strstr(err, "stdin:2: expected 9 numbers"));
}

static void test_axis_angle(void **state)
{
    (void)state;
    assert_int_equal(anim("axis-angle 0 0 0 1", NULL), 0);
    assert_string_equal(out, "1 0 0 0\n");
    assert_int_equal(anim("axis-angle 0 0.707106781 0 0.707106781", NULL), 0);
    float ax, ay, az, deg;
    assert_int_equal(sscanf(out, "%f %f %f %f", &ax, &ay, &az, &deg), 4);
    assert_float_near(ay, 1.0f, 1e-6);
    assert_float_near(deg, 90.0f, 1e-4);
    /* -q is the same rotation: angle within [0, 180]. */
    assert_int_equal(anim("axis-angle 0 -0.707106781 0 -0.707106781", NULL), 0);
    assert_int_equal(sscanf(out, "%f %f %f %f", &ax, &ay, &az, &deg), 4);
    assert_float_near(deg, 90.0f, 1e-4);
    assert_int_equal(anim("axis-angle 0 0 0 0", NULL), 1);
}

static void test_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(anim("", NULL), 2);
    assert_non_null(strstr(err, "usage: fight-anim COMMAND"));
    assert_int_equal(anim("--help", NULL), 0);
    assert_non_null(strstr(out, "euler2quat"));
    assert_non_null(strstr(out, "attack"));
    /* Every command fight-anim --help lists (its table, client/anim/anim.h). */
    static char commands[32][TEST_COMMAND_NAME];
    int n = test_help_commands(out, commands, 32);
    assert_true(n >= 5);
    for (int i = 0; i < n; i++) {
        char args[64];
        snprintf(args, sizeof args, "%.31s --help", commands[i]);
        assert_int_equal(anim(args, NULL), 0);
        assert_non_null(strstr(out, "usage: fight-anim"));
        assert_non_null(strstr(out, commands[i]));
    }
    assert_int_equal(anim("dance", NULL), 2);
    assert_string_equal(err, "fight-anim: unknown command \"dance\" (try fight-anim --help)\n");
    assert_int_equal(anim("euler2quat 1 2", NULL), 2);
    assert_string_equal(err, "fight-anim: expected 3 numbers (X Y Z), found 2 arguments\n");
    assert_int_equal(anim("euler2quat 1 2 3x", NULL), 2);
    assert_string_equal(err, "fight-anim: argument 3: \"3x\" is not a number\n");
    assert_int_equal(anim("euler2quat 1 2 1e999", NULL), 2);
    assert_string_equal(err, "fight-anim: argument 3: \"1e999\" is not a finite number\n");
    assert_int_equal(anim("euler2quat 1 2 inf", NULL), 2);
    assert_int_equal(anim("euler2quat -- 1 2", NULL), 2);
}

static void test_attack_command(void **state)
{
    (void)state;
    assert_int_equal(anim("attack '" FIGHT_DATA_DIR "/attacks/overhead_cleave.json'", NULL), 0);
    const char *keys[] = {"\"startup_ticks\":", "\"active_ticks\":",       "\"recovery_ticks\":",
                          "\"reach_m\":",       "\"peak_tip_speed_mps\":", "\"damage\":"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        assert_non_null(strstr(out, keys[i]));
    /* Its numbers are the library's. */
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    Err e;
    test_load_stock(&rig, "overhead_cleave.json", &a);
    AttackStats s;
    attack_stats(&rig, &a, NULL, &s);
    char want[64];
    snprintf(want, sizeof want, "\"damage\":%d", s.damage);
    assert_non_null(strstr(out, want));
    snprintf(want, sizeof want, "\"reach_m\":%.9g", (double)s.reach_m);
    assert_non_null(strstr(out, want));
    /* --after measures startup from the previous attack's end. */
    AttackStats chained;
    attack_stats(&rig, &a, &a.end, &chained);
    assert_int_equal(anim("attack '" FIGHT_DATA_DIR
                          "/attacks/overhead_cleave.json' --after '" FIGHT_DATA_DIR
                          "/attacks/overhead_cleave.json'",
                          NULL),
                     0);
    snprintf(want, sizeof want, "\"startup_ticks\":%d,", chained.startup_ticks);
    assert_non_null(strstr(out, want));
    /* --normalized prints the attack, which reads back to the same attack. */
    assert_int_equal(anim("attack '" FIGHT_DATA_DIR "/attacks/thrust.json' --normalized", NULL), 0);
    Attack back, thrust;
    assert_int_equal(attack_parse(&rig, out, strlen(out), "stdout", &back, &e), 0);
    test_load_stock(&rig, "thrust.json", &thrust);
    assert_memory_equal(&back, &thrust, sizeof back);

    char path[512];
    test_tmp_path(path, sizeof path, "bad.json");
    test_write_file(path, "{\n  \"format\": \"fight-attack/1\",\n  \"name\": \"Bad\",\n"
                          "  \"interp\": \"slerp\",\n"
                          "  \"start\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [0, 0, 0], "
                          "\"hand\": [0, 0, 0] },\n"
                          "  \"end\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [0, 0, 0], "
                          "\"hand\": [410, 0, 0] }\n}\n");
    char args[1024];
    snprintf(args, sizeof args, "attack '%s'", path);
    assert_int_equal(anim(args, NULL), 1);
    char expect[1024];
    snprintf(expect, sizeof expect, "fight-anim: %s:6: end.hand.x = 410 is outside [-90, 90]\n",
             path);
    assert_string_equal(err, expect);
    assert_string_equal(out, "");
    remove(path);
    assert_int_equal(anim("attack /nonexistent.json", NULL), 1);
    assert_non_null(strstr(err, "/nonexistent.json: cannot open"));
    assert_int_equal(anim("attack", NULL), 2);
    assert_int_equal(anim("attack a.json b.json", NULL), 2);
    assert_int_equal(anim("attack a.json --after", NULL), 2);
    assert_int_equal(anim("attack a.json --fast", NULL), 2);
    assert_int_equal(anim("attack /", NULL), 1);
    assert_non_null(strstr(err, "/: cannot read"));
}

/* "-" reads the attack from standard input, with "stdin" in its messages. */
static void test_attack_from_stdin(void **state)
{
    (void)state;
    char *text = NULL;
    size_t len = 0;
    Err e;
    if (file_read(FIGHT_DATA_DIR "/attacks/rising_cut.json", 1 << 20, &text, &len, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(anim("attack '" FIGHT_DATA_DIR "/attacks/rising_cut.json'", NULL), 0);
    static char from_file[sizeof out];
    snprintf(from_file, sizeof from_file, "%s", out);
    assert_int_equal(anim("attack -", text), 0);
    assert_string_equal(out, from_file);
    assert_int_equal(anim("attack - --after '" FIGHT_DATA_DIR "/attacks/thrust.json'", text), 0);
    assert_int_equal(anim("attack '" FIGHT_DATA_DIR "/attacks/thrust.json' --after -", text), 0);
    mem_free(text);
    assert_int_equal(anim("attack -", "{\n  \"format\": \"fight-attack/2\"\n}\n"), 1);
    assert_string_equal(err, "fight-anim: stdin:1: (top level): missing key \"name\"\n");
    assert_int_equal(anim("attack - --after -", ""), 2);
    assert_int_equal(anim("attack -", ""), 1);
}

/* A batch line may end with a comment, after its numbers. */
static void test_batch_comments(void **state)
{
    (void)state;
    assert_int_equal(anim("euler2quat", "28 0 0   # the column's case\n-332 0 0#same pose\n"), 0);
    Quat a = parse_quat(out), b = parse_quat(strchr(out, '\n') + 1);
    assert_true(quat_same(a, quat_from_euler_deg(vec3_make(28, 0, 0))));
    assert_true(quat_same(b, quat_from_euler_deg(vec3_make(-332, 0, 0))));
    assert_int_equal(anim("euler2quat", "28 0 # too few\n"), 1);
    assert_non_null(strstr(err, "stdin:1: expected 3 numbers"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_euler2quat),        cmocka_unit_test(test_batch_mode),
        cmocka_unit_test(test_slerp_nlerp),       cmocka_unit_test(test_axis_angle),
        cmocka_unit_test(test_usage_errors),      cmocka_unit_test(test_attack_command),
        cmocka_unit_test(test_attack_from_stdin), cmocka_unit_test(test_batch_comments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
