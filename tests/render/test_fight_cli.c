/* test_fight_cli: the fight program from the outside: its help, its usage
 * errors (exit 2), and the bad input it must refuse with a message naming
 * what is wrong (exit 1): no display, a display that is not there, a display
 * without OpenGL 3.3, a bad or missing attack file, no font, a PNG that
 * cannot be written. fight render writes the size asked for; the editor's
 * screenshot too; SIGTERM and SIGINT end the editor cleanly (exit 0). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "render_util.h"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define FIGHT FIGHT_BIN_DIR "/fight"
#define THRUST FIGHT_DATA_DIR "/attacks/thrust.json"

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
}

static void test_usage_errors(void **state)
{
    (void)state;
    expect(FIGHT " render", 2, "--attack FILE is missing");
    expect(FIGHT " render --attack " THRUST " --out x.png", 2, "--blend T is missing");
    expect(FIGHT " render --attack " THRUST " --blend 1.5 --out x.png", 2,
           "--blend: 1.5 is outside [0, 1]");
    expect(FIGHT " render --attack " THRUST " --blend x --out x.png", 2, "\"x\" is not a number");
    expect(FIGHT " render --attack " THRUST " --blend 0 --mode toon --out x.png", 2,
           "--mode \"toon\"");
    expect(FIGHT " render --attack " THRUST " --blend 0 --size 10x10 --out x.png", 2,
           "10x10 is outside");
    expect(FIGHT " render --attack " THRUST " --blend 0 --size big --out x.png", 2,
           "is not WIDTHxHEIGHT");
    expect(FIGHT " render --attack " THRUST " --blend 0 --camera top --out x.png", 2,
           "--camera \"top\"");
    expect(FIGHT " render --attack " THRUST " --blend 0 --target 1,2 --out x.png", 2,
           "is not X,Y,Z");
    expect(FIGHT " render --attack " THRUST " --blend 0 --out", 2, "--out needs a value");
    expect(FIGHT " render --attack " THRUST " --blend 0 --wat --out x.png", 2,
           "unknown option \"--wat\"");
    expect(FIGHT " edit a.json b.json", 2, "one ATTACK.json at a time");
    expect(FIGHT " edit --wat", 2, "unknown option \"--wat\"");
    expect(FIGHT " edit --server", 2, "--server needs a value");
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

/* Starts the editor, signals it after a moment, and waits for its status. */
static int signalled_exit(int sig)
{
    char cfg[512];
    test_tmp_path(cfg, sizeof cfg, "cli_signal_config");
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        setenv("XDG_CONFIG_HOME", cfg, 1);
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        execl(FIGHT, "fight", "edit", (char *)NULL);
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
    fail_msg("fight edit did not end within 10 s of signal %d", sig);
    return -1;
}

static void test_signals_end_it(void **state)
{
    (void)state;
    assert_int_equal(signalled_exit(SIGTERM), 0);
    assert_int_equal(signalled_exit(SIGINT), 0);
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_render_writes_the_size),
        cmocka_unit_test(test_bad_attack_file),
        cmocka_unit_test(test_no_display),
        cmocka_unit_test(test_no_gl33),
        cmocka_unit_test(test_no_font_no_file),
        cmocka_unit_test(test_signals_end_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
