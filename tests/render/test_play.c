/* test_play: `fight play` (what ./run.sh play runs) from the outside, with
 * private data and config folders, so that "the embedded default database"
 * and "the first run" are this test's own:
 *
 *  - Without a display: one line that says so, exit 1, and no fightd was
 *    started (nothing answers on the port).
 *  - The first run on a free port: it starts fightd there on its default
 *    database (the file appears under $XDG_DATA_HOME/fight/), the editor is
 *    logged in, registered just now (the screenshot, its synthetic quit,
 *    shows the "Fight a server bot" button's panel); after it exits, that
 *    fightd is gone (its pid, the port). The second run logs in with the kept
 *    key: no registration.
 *  - A fightd already running on the port (the harness's): it plays there and
 *    leaves it running.
 *  - The window's own loop: SIGTERM (as a player's quit) ends the client
 *    with exit 0 and stops the fightd; a client killed outright (SIGKILL)
 *    still takes its fightd with it.
 */
#define _GNU_SOURCE
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "base/mem.h"
#include "render_util.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define FIGHT FIGHT_BIN_DIR "/fight"
#define PLAY_WAIT_MS 20000

static char out[8192], err[8192];
static char data_home[512];

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000L + ts.tv_nsec / 1000000L;
}

/* A UDP port nothing is bound to on the loopback now. */
static int free_port(void)
{
    int s = socket(AF_INET, SOCK_DGRAM, 0);
    assert_true(s >= 0);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    assert_int_equal(bind(s, (struct sockaddr *)&a, sizeof a), 0);
    assert_int_equal(getsockname(s, (struct sockaddr *)&a, &len), 0);
    close(s);
    return ntohs(a.sin_port);
}

/* 1 when a fightd says hello on port. */
static int answers(int port)
{
    char address[64];
    snprintf(address, sizeof address, "127.0.0.1:%d", port);
    ClNet *c = mem_calloc(1, sizeof *c);
    assert_non_null(c);
    Err e;
    int ok = cl_connect(c, address, "test_play", 500, &e) == ERR_OK;
    cl_close(c);
    mem_free(c);
    return ok;
}

/* The pid in "started fightd (pid N)" in text, or fails. */
static pid_t started_pid(const char *text)
{
    const char *p = strstr(text, "started fightd (pid ");
    if (!p)
        fail_msg("no \"started fightd\" line in: %s", text);
    return (pid_t)atol(p + strlen("started fightd (pid "));
}

static int gone(pid_t pid)
{
    return kill(pid, 0) != 0 && errno == ESRCH;
}

static int setup(void **state)
{
    (void)state;
    harness_private_config("play");
    test_tmp_path(data_home, sizeof data_home, "play_data");
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", data_home);
    if (system(cmd) != 0)
        return -1;
    setenv("XDG_DATA_HOME", data_home, 1);
    setenv("FIGHT_NAME", "", 1);
    return 0;
}

static void test_no_display(void **state)
{
    (void)state;
    int port = free_port();
    char cmd[256];
    snprintf(cmd, sizeof cmd, "env -u DISPLAY -u WAYLAND_DISPLAY %s play --port %d", FIGHT, port);
    int status = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    assert_int_equal(status, 1);
    assert_non_null(strstr(err, "fight play: no display"));
    const char *nl = strchr(err, '\n');
    assert_non_null(nl);
    assert_string_equal(nl + 1, ""); /* one line */
    assert_null(strstr(err, "started fightd"));
    assert_false(answers(port));
}

static void test_first_and_second_run(void **state)
{
    (void)state;
    int port = free_port();
    char shot[512], cmd[1024], db[600];
    test_tmp_path(shot, sizeof shot, "play_first.png");
    unlink(shot);
    snprintf(db, sizeof db, "%s/fight/fight.db", data_home);
    assert_false(test_file_exists(db));
    snprintf(cmd, sizeof cmd, "%s play --port %d --as tester --screenshot '%s' --frames 4", FIGHT,
             port, shot);
    int status = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if (status != 0)
        fail_msg("`%s` exited %d: %s", cmd, status, err);
    printf("%s", err);
    pid_t pid = started_pid(err);
    char line[128];
    snprintf(line, sizeof line, "on 127.0.0.1:%d, its default database", port);
    assert_non_null(strstr(err, line));
    snprintf(line, sizeof line, "online: 127.0.0.1:%d as tester (registered just now", port);
    assert_non_null(strstr(err, line));
    snprintf(line, sizeof line, "stopped the fightd it started (pid %ld)", (long)pid);
    assert_non_null(strstr(err, line));
    assert_true(test_file_exists(db));
    assert_true(test_file_exists(shot));
    assert_true(gone(pid));
    assert_false(answers(port));

    /* Again: the key kept from the first run logs in. */
    status = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if (status != 0)
        fail_msg("`%s` exited %d the second time: %s", cmd, status, err);
    pid_t again = started_pid(err);
    snprintf(line, sizeof line, "online: 127.0.0.1:%d as tester\n", port);
    assert_non_null(strstr(err, line));
    assert_null(strstr(err, "registered"));
    assert_true(gone(again));
    assert_false(answers(port));
}

static void test_a_server_already_running(void **state)
{
    (void)state;
    Harness h;
    char db[512], shot[512], cmd[1024], line[128];
    assert_int_equal(harness_start(&h, harness_db_path(db, sizeof db, "play_running.db"), NULL),
                     0);
    test_tmp_path(shot, sizeof shot, "play_running.png");
    snprintf(cmd, sizeof cmd, "%s play --port %d --as visitor --screenshot '%s'", FIGHT, h.port,
             shot);
    int status = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if (status != 0)
        fail_msg("`%s` exited %d: %s", cmd, status, err);
    snprintf(line, sizeof line, "a fightd already answers on 127.0.0.1:%d", h.port);
    assert_non_null(strstr(err, line));
    assert_null(strstr(err, "started fightd"));
    assert_null(strstr(err, "stopped"));
    assert_non_null(strstr(err, "as visitor (registered just now"));
    assert_false(gone(h.pid));
    assert_true(answers(h.port));
    assert_int_equal(harness_stop(&h), 0);
}

/* fight play in its window, its standard error read line by line until
 * "online:" (or fails): the fightd's pid in *fightd. */
static pid_t play_in_window(int port, pid_t *fightd, int *err_fd)
{
    int p[2];
    assert_int_equal(pipe(p), 0);
    char port_arg[16];
    snprintf(port_arg, sizeof port_arg, "%d", port);
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        harness_child_dies_with_parent();
        dup2(p[1], 2);
        close(p[0]);
        close(p[1]);
        if (!freopen("/dev/null", "w", stdout))
            _exit(126);
        execl(FIGHT, "fight", "play", "--port", port_arg, "--as", "quitter", (char *)NULL);
        _exit(127);
    }
    close(p[1]);
    size_t used = 0;
    long deadline = now_ms() + PLAY_WAIT_MS;
    err[0] = '\0';
    while (!strstr(err, "online:")) {
        long left = deadline - now_ms();
        struct pollfd pfd = {p[0], POLLIN, 0};
        if (left <= 0 || poll(&pfd, 1, (int)left) <= 0)
            fail_msg("fight play did not log in within %d ms: %s", PLAY_WAIT_MS, err);
        ssize_t n = read(p[0], err + used, sizeof err - 1 - used);
        if (n <= 0)
            fail_msg("fight play ended before it logged in: %s", err);
        used += (size_t)n;
        err[used] = '\0';
    }
    *fightd = started_pid(err);
    *err_fd = p[0];
    return pid;
}

/* The exit status of pid within PLAY_WAIT_MS, its standard error after
 * the login appended to err. */
static int play_exit(pid_t pid, int err_fd)
{
    size_t used = strlen(err);
    long deadline = now_ms() + PLAY_WAIT_MS;
    for (;;) {
        long left = deadline - now_ms();
        struct pollfd pfd = {err_fd, POLLIN, 0};
        if (left <= 0 || poll(&pfd, 1, (int)left) <= 0) {
            kill(pid, SIGKILL);
            fail_msg("fight play did not end within %d ms", PLAY_WAIT_MS);
        }
        ssize_t n = read(err_fd, err + used, sizeof err - 1 - used);
        if (n <= 0)
            break;
        used += (size_t)n;
        err[used] = '\0';
    }
    close(err_fd);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

static void test_quit_and_crash(void **state)
{
    (void)state;
    int port = free_port(), fd;
    pid_t fightd;
    pid_t pid = play_in_window(port, &fightd, &fd);
    assert_true(answers(port));
    kill(pid, SIGTERM);
    assert_int_equal(play_exit(pid, fd), 0);
    printf("%s", err);
    assert_non_null(strstr(err, "stopped the fightd it started"));
    assert_true(gone(fightd));
    assert_false(answers(port));

    /* Killed outright, the client cannot stop it: the kernel's death signal
     * does (the fightd's exit seen through a pidfd). */
    pid = play_in_window(port, &fightd, &fd);
    int pidfd = (int)syscall(SYS_pidfd_open, fightd, 0);
    if (pidfd < 0)
        fail_msg("pidfd_open(%ld): %s", (long)fightd, strerror(errno));
    kill(pid, SIGKILL);
    assert_int_equal(play_exit(pid, fd), 128 + SIGKILL);
    struct pollfd pfd = {pidfd, POLLIN, 0};
    assert_int_equal(poll(&pfd, 1, PLAY_WAIT_MS), 1);
    close(pidfd);
    assert_false(answers(port));
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_display),
        cmocka_unit_test(test_first_and_second_run),
        cmocka_unit_test(test_a_server_already_running),
        cmocka_unit_test(test_quit_and_crash),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
