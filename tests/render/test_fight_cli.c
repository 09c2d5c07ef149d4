/* test_fight_cli: the fight program from the outside: its help, its usage
 * errors (exit 2), and the bad input it must refuse with a message naming
 * what is wrong (exit 1): no display, a display that is not there, a display
 * without OpenGL 3.3, a bad or missing attack file, no font, a PNG that
 * cannot be written, an unknown or broken bot script, a file that is not a
 * replay (with its offset), a keys file that is missing; a keys file with bad
 * lines is named line by line and the match still opens. fight render writes
 * the size asked for; the editor's, fight's and replay's screenshots too; a
 * practice match played to its end writes its replay, which fight replay
 * verifies; SIGTERM and SIGINT end the editor, a fight and a replay cleanly
 * (exit 0). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "harness.h"
#include "render_util.h"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define FIGHT FIGHT_BIN_DIR "/fight"
#define THRUST FIGHT_DATA_DIR "/attacks/thrust.json"
#define REPLAY FIGHT_TEST_DATA_DIR "/replays/aggressive_counter_7.replay"

static char out[8192], err[8192];

static int run(const char *cmd)
{
    int status = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    return status;
}

static void expect(const char *cmd, int status, const char *in_stderr)
{
    int got = run(cmd);
    if (got != status)
        fail_msg("`%s` exited %d, not %d; stderr: %s", cmd, got, status, err);
    if (in_stderr && !strstr(err, in_stderr))
        fail_msg("`%s`: stderr lacks \"%s\": %s", cmd, in_stderr, err);
}

static void test_help(void **state)
{
    (void)state;
    expect(FIGHT " --help", 0, NULL);
    assert_non_null(strstr(out, "fight render"));
    assert_non_null(strstr(out, "--server HOST:PORT"));
    expect(FIGHT " render --help", 0, NULL);
    assert_non_null(strstr(out, "--mode MODE"));
    assert_non_null(strstr(out, "first-person"));
    expect(FIGHT " edit --help", 0, NULL);
    assert_non_null(strstr(out, "--as NAME"));
    assert_non_null(strstr(out, "Fight"));
    expect(FIGHT " fight --help", 0, NULL);
    assert_non_null(strstr(out, "--bot NAME|FILE"));
    assert_non_null(strstr(out, "keys.conf"));
    expect(FIGHT " replay --help", 0, NULL);
    assert_non_null(strstr(out, "--tick N"));
    assert_non_null(strstr(out, "Shift+Left"));
    expect(FIGHT " --help", 0, NULL);
    assert_non_null(strstr(out, "fight replay FILE"));
}

static void test_usage_errors(void **state)
{
    (void)state;
    expect(FIGHT " render", 2, "--attack FILE is missing");
    expect(FIGHT " render --attack " THRUST " --out x.png", 2, "--blend T is missing");
    expect(FIGHT " render --attack " THRUST " --blend 1.5 --out x.png", 2,
           "--blend needs a number in 0 .. 1, not \"1.5\"");
    expect(FIGHT " render --attack " THRUST " --blend x --out x.png", 2,
           "--blend needs a number in 0 .. 1, not \"x\"");
    expect(FIGHT " render --attack " THRUST " --blend 0 --mode toon --out x.png", 2,
           "--mode needs one of segments, rigid, weighted, dqs, weights, not \"toon\"");
    expect(FIGHT " render --attack " THRUST " --blend 0 --size 10x10 --out x.png", 2,
           "10x10 is outside");
    expect(FIGHT " render --attack " THRUST " --blend 0 --size big --out x.png", 2,
           "is not WIDTHxHEIGHT");
    expect(FIGHT " render --attack " THRUST " --blend 0 --camera top --out x.png", 2,
           "--camera needs one of orbit, first-person, not \"top\"");
    expect(FIGHT " render --attack " THRUST " --blend 0 --target 1,2 --out x.png", 2,
           "is not X,Y,Z");
    expect(FIGHT " render --attack " THRUST " --blend 0 --out", 2, "--out needs a value");
    expect(FIGHT " render --attack " THRUST " --blend 0 --wat --out x.png", 2,
           "unknown option \"--wat\"");
    expect(FIGHT " edit a.json b.json", 2, "one ATTACK.json at a time");
    expect(FIGHT " edit --wat", 2, "unknown option \"--wat\"");
    expect(FIGHT " edit --server", 2, "--server needs a value");
    expect(FIGHT " fight --rounds 4", 2, "--rounds needs a whole number in 1 .. 3, not \"4\"");
    expect(FIGHT " fight --round-time 0", 2, "--round-time needs a whole number in 1 .. 99, not \"0\"");
    expect(FIGHT " fight --health x", 2, "--health needs a whole number in 1 .. 10000, not \"x\"");
    expect(FIGHT " fight --camera top", 2, "--camera needs one of eyes, other, side, not \"top\"");
    expect(FIGHT " fight --mode weights", 2, "--mode needs one of segments, rigid, weighted, dqs, not \"weights\"");
    expect(FIGHT " fight --bot", 2, "--bot needs a value");
    expect(FIGHT " fight --wat", 2, "unknown option \"--wat\"");
    expect(FIGHT " fight extra", 2, "unexpected argument \"extra\"");
    expect(FIGHT " fight --attack a --attack b --attack c --attack d --attack e", 2,
           "at most 4 --attack");
    expect(FIGHT " replay", 2, "FILE is missing");
    expect(FIGHT " replay a.replay b.replay", 2, "one FILE at a time");
    expect(FIGHT " replay " REPLAY " --speed 3", 2, "--speed 3 is not 0.25, 0.5, 1, 2 or 4");
    expect(FIGHT " replay " REPLAY " --tick -1", 2, "--tick needs a whole number in 0 .. ");
    expect(FIGHT " replay " REPLAY " --wat", 2, "unknown option \"--wat\"");
}

static void test_render_writes_the_size(void **state)
{
    (void)state;
    char png[512], cmd[2048];
    test_tmp_path(png, sizeof png, "cli_render.png");
    remove(png);
    snprintf(cmd, sizeof cmd,
             FIGHT " render --attack " THRUST " --blend 0.5 --size 200x100 --out %s", png);
    expect(cmd, 0, NULL);
    int w = 0, h = 0;
    assert_int_equal(rt_png_size(png, &w, &h), 0);
    assert_int_equal(w, 200);
    assert_int_equal(h, 100);
    /* the editor's screenshot: the window's size */
    test_tmp_path(png, sizeof png, "cli_shot.png");
    remove(png);
    char cfg[512];
    test_tmp_path(cfg, sizeof cfg, "cli_config");
    snprintf(cmd, sizeof cmd,
             "XDG_CONFIG_HOME=%s " FIGHT " edit " THRUST " --size 640x360 --screenshot %s", cfg,
             png);
    expect(cmd, 0, "offline");
    assert_int_equal(rt_png_size(png, &w, &h), 0);
    assert_int_equal(w, 640);
    assert_int_equal(h, 360);
}

/* fight fight's and fight replay's screenshots; a practice match played to
 * its end by an autopilot writes its replay, and fight replay verifies it. */
static void test_fight_and_replay_screenshots(void **state)
{
    (void)state;
    char png[512], cfg[512], rp[512], cmd[2048];
    test_tmp_path(png, sizeof png, "cli_fight.png");
    test_tmp_path(cfg, sizeof cfg, "cli_fight_config");
    test_tmp_path(rp, sizeof rp, "cli_fight.replay");
    remove(png);
    remove(rp);
    snprintf(cmd, sizeof cmd,
             "XDG_CONFIG_HOME=%s " FIGHT " fight --autopilot aggressive --bot chain-heavy "
             "--rounds 1 --round-time 5 --seed 4 --replay-out %s --size 400x240 --frames 500 "
             "--screenshot %s",
             cfg, rp, png);
    expect(cmd, 0, NULL);
    int w = 0, h = 0;
    assert_int_equal(rt_png_size(png, &w, &h), 0);
    assert_int_equal(w, 400);
    assert_int_equal(h, 240);
    snprintf(cmd, sizeof cmd, FIGHT " replay %s --tick 10 --size 400x240 --screenshot %s", rp, png);
    expect(cmd, 0, NULL);
    assert_non_null(strstr(out, "300 ticks; verified: 5 checkpoints")); /* 5 s, by time */
    assert_non_null(strstr(out, "tick 10 hash "));
    /* A replay of another's making: the committed one. */
    snprintf(cmd, sizeof cmd, FIGHT " replay " REPLAY " --paused --screenshot %s", png);
    expect(cmd, 0, NULL);
    assert_non_null(strstr(out, "743 ticks; verified: 12 checkpoints"));
}

static void test_bad_bots_replays_and_keys(void **state)
{
    (void)state;
    char bad[512], cmd[2048], cfg[512], want[700];
    test_tmp_path(cfg, sizeof cfg, "cli_keys_config");
    expect(FIGHT " fight --bot nosuch --screenshot x.png", 1,
           "no stock bot \"nosuch\" (the stock bots: aggressive, chain_heavy, counter, "
           "defensive, random; or a .bot file)");
    test_tmp_path(bad, sizeof bad, "cli_bad.bot");
    test_write_file(bad, "# a bot\natack 1\n");
    snprintf(cmd, sizeof cmd, FIGHT " fight --bot %s --screenshot x.png", bad);
    snprintf(want, sizeof want, "%s:2: unknown statement \"atack\"", bad);
    expect(cmd, 1, want);
    snprintf(cmd, sizeof cmd, FIGHT " fight --autopilot %s --screenshot x.png", bad);
    expect(cmd, 1, want);
    expect(FIGHT " fight --attack /nonexistent/a.json --screenshot x.png", 1,
           "/nonexistent/a.json");
    expect(FIGHT " replay /nonexistent/x.replay", 1, "/nonexistent/x.replay");
    test_tmp_path(bad, sizeof bad, "cli_junk.replay");
    test_write_file(bad, "JUNK and more");
    snprintf(cmd, sizeof cmd, FIGHT " replay %s", bad);
    snprintf(want, sizeof want, "%s: replay: offset 0: not a replay", bad);
    expect(cmd, 1, want);
    /* --keys: must be there; its bad lines are named and the match opens. */
    expect(FIGHT " fight --keys /nonexistent/keys.conf --screenshot x.png", 1,
           "/nonexistent/keys.conf");
    test_tmp_path(bad, sizeof bad, "cli_keys.conf");
    test_write_file(bad, "attack1 q\nblock space\nguard z z\n");
    char png[512];
    test_tmp_path(png, sizeof png, "cli_keys.png");
    snprintf(cmd, sizeof cmd, "XDG_CONFIG_HOME=%s " FIGHT " fight --keys %s --screenshot %s", cfg,
             bad, png);
    snprintf(want, sizeof want, "%s:2: \"block\" is not an action", bad);
    expect(cmd, 0, want);
    snprintf(want, sizeof want, "%s:3: guard: z is given twice", bad);
    assert_non_null(strstr(err, want));
    assert_non_null(strstr(err, "2 lines refused; the default keys stand for them"));
}

static void test_bad_attack_file(void **state)
{
    (void)state;
    char bad[512], cmd[1536];
    test_tmp_path(bad, sizeof bad, "cli_bad.json");
    test_write_file(bad, "{\n  \"format\": \"fight-attack/1\",\n  \"name\": \"Bad\",\n"
                         "  \"interp\": \"slerp\",\n"
                         "  \"start\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [0, 0, 0], "
                         "\"hand\": [0, 0, 0] },\n"
                         "  \"end\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [0, 0, 0], "
                         "\"hand\": [410, 0, 0] }\n}\n");
    char want[600];
    snprintf(want, sizeof want, "%s:6: end.hand.x = 410 is outside [-90, 90]", bad);
    snprintf(cmd, sizeof cmd, FIGHT " render --attack %s --blend 0 --out x.png", bad);
    expect(cmd, 1, want);
    snprintf(cmd, sizeof cmd, FIGHT " edit %s --screenshot x.png", bad);
    expect(cmd, 1, want);
    /* Before any window: without a display the file is what is refused. */
    snprintf(cmd, sizeof cmd, "env -u DISPLAY -u WAYLAND_DISPLAY " FIGHT " edit %s", bad);
    expect(cmd, 1, want);
    expect(FIGHT " render --attack /nonexistent/a.json --blend 0 --out x.png", 1,
           "/nonexistent/a.json");
    test_write_file(bad, "{ \"format\": \"fight-attack/1\", ");
    snprintf(cmd, sizeof cmd, FIGHT " edit %s --screenshot x.png", bad);
    expect(cmd, 1, bad);
}

static void test_no_display(void **state)
{
    (void)state;
    expect("env -u DISPLAY -u WAYLAND_DISPLAY " FIGHT " render --attack " THRUST
           " --blend 0 --out x.png",
           1, "no display: DISPLAY is not set");
    expect("env -u DISPLAY -u WAYLAND_DISPLAY " FIGHT " edit", 1, "no display");
    expect("DISPLAY=:97 " FIGHT " render --attack " THRUST " --blend 0 --out x.png", 1,
           "cannot open the display :97");
}

static void test_no_gl33(void **state)
{
    (void)state;
    /* Mesa can be told to offer an older OpenGL: the message says which. */
    expect("MESA_GL_VERSION_OVERRIDE=3.0 " FIGHT " render --attack " THRUST
           " --blend 0 --out x.png",
           1, "OpenGL 3.3 core is needed, and this display offers OpenGL 3.0");
}

static void test_no_font_no_file(void **state)
{
    (void)state;
    expect("FIGHT_FONT=/nonexistent/font.ttf " FIGHT " edit --screenshot x.png", 1,
           "FIGHT_FONT=/nonexistent/font.ttf cannot be read");
    char notfont[512], cmd[1536];
    test_tmp_path(notfont, sizeof notfont, "cli_notfont.ttf");
    test_write_file(notfont, "not a font at all");
    snprintf(cmd, sizeof cmd, "FIGHT_FONT=%s " FIGHT " edit --screenshot x.png", notfont);
    expect(cmd, 1, "cannot be read as a TrueType file");
    expect(FIGHT " render --attack " THRUST " --blend 0 --out /nonexistent/dir/x.png", 1,
           "/nonexistent/dir/x.png: cannot write the PNG");
}

/* Starts fight with args, signals it after a moment, and waits for its
 * status. */
static int signalled_exit(int sig, const char *a1, const char *a2)
{
    char cfg[512];
    test_tmp_path(cfg, sizeof cfg, "cli_signal_config");
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        harness_child_dies_with_parent();
        setenv("XDG_CONFIG_HOME", cfg, 1);
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        execl(FIGHT, "fight", a1, a2, (char *)NULL);
        _exit(127);
    }
    struct timespec pause = {1, 500 * 1000000L};
    nanosleep(&pause, NULL);
    kill(pid, sig);
    for (int i = 0; i < 400; i++) {
        int status;
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid)
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        struct timespec tick = {0, 25 * 1000000L}; /* polling a child's exit */
        nanosleep(&tick, NULL);
    }
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    fail_msg("fight %s did not end within 10 s of signal %d", a1, sig);
    return -1;
}

static void test_signals_end_it(void **state)
{
    (void)state;
    assert_int_equal(signalled_exit(SIGTERM, "edit", NULL), 0);
    assert_int_equal(signalled_exit(SIGINT, "edit", NULL), 0);
    assert_int_equal(signalled_exit(SIGTERM, "fight", NULL), 0);
    assert_int_equal(signalled_exit(SIGINT, "replay", REPLAY), 0);
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_render_writes_the_size),
        cmocka_unit_test(test_fight_and_replay_screenshots),
        cmocka_unit_test(test_bad_bots_replays_and_keys),
        cmocka_unit_test(test_bad_attack_file),
        cmocka_unit_test(test_no_display),
        cmocka_unit_test(test_no_gl33),
        cmocka_unit_test(test_no_font_no_file),
        cmocka_unit_test(test_signals_end_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
