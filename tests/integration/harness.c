/* harness: see harness.h. POSIX fork/exec, a pipe for the first line, poll
 * for its deadline. */
#define _POSIX_C_SOURCE 200809L
#include "harness.h"

#include "base/file.h"
#include "base/mem.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define HARNESS_MAX_ARGS 32

static long harness_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

const char *harness_loopback_name(void)
{
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    int rc = getaddrinfo("localhost", NULL, &hints, &res);
    if (res)
        freeaddrinfo(res);
    return rc == 0 ? "localhost" : "127.1";
}

const char *harness_db_path(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%ld-%s", FIGHT_TEST_TMP, (long)getpid(), name);
    const char *suffix[3] = {"", "-wal", "-shm"};
    for (int i = 0; i < 3; i++) {
        char p[600];
        snprintf(p, sizeof p, "%s%s", buf, suffix[i]);
        remove(p);
    }
    return buf;
}

const char *harness_private_config(const char *name)
{
    static char dir[512];
    snprintf(dir, sizeof dir, "%s/%ld-config-%s", FIGHT_TEST_TMP, (long)getpid(), name);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "harness: could not clear %s\n", dir);
    mkdir(dir, 0700);
    setenv("XDG_CONFIG_HOME", dir, 1);
    return dir;
}

static int harness_spawn(Harness *h, int port, const char *const *extra);

static const char *const harness_unmetered[4] = {"--limit", "log_per_s=0", "--limit",
                                                 "log_global_per_s=0"};

void harness_child_dies_with_parent(void)
{
    pid_t parent = getppid();
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) /* it died before the line above */
        _exit(125);
}

int harness_start_limited(Harness *h, const char *db_path, const char *const *extra,
                          long file_limit)
{
    memset(h, 0, sizeof *h);
    snprintf(h->db, sizeof h->db, "%s", db_path);
    snprintf(h->log, sizeof h->log, "%s.log", db_path);
    h->file_limit = file_limit;
    return harness_spawn(h, 0, extra);
}

int harness_start(Harness *h, const char *db_path, const char *const *extra)
{
    return harness_start_limited(h, db_path, extra, 0);
}

int harness_restart(Harness *h, const char *const *extra)
{
    if (h->pid)
        harness_kill(h);
    return harness_spawn(h, h->port, extra);
}

static int harness_spawn(Harness *h, int port, const char *const *extra)
{
    char port_arg[16];
    snprintf(port_arg, sizeof port_arg, "%d", port);
    const char *bin = getenv("FIGHT_FIGHTD");
    int own = !bin || !bin[0];
    const char *argv[HARNESS_MAX_ARGS] = {own ? FIGHT_BIN_DIR "/fightd" : bin, "--port", port_arg,
                                          "--db", h->db};
    int argc = 5;
    /* Every log line a test may look for: this tree's fightd meters nothing
     * unless the test's own --limit (later, so it wins) asks it to. */
    for (int i = 0; own && i < 4; i++)
        argv[argc++] = harness_unmetered[i];
    for (int i = 0; extra && extra[i] && argc < HARNESS_MAX_ARGS - 1; i++)
        argv[argc++] = extra[i];
    argv[argc] = NULL;
    int out[2];
    if (pipe(out) != 0) {
        perror("harness: pipe");
        return -1;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        perror("harness: fork");
        return -1;
    }
    if (pid == 0) {
        harness_child_dies_with_parent();
        int log = open(h->log, O_WRONLY | O_CREAT | O_APPEND, 0600);
        dup2(out[1], 1);
        if (log >= 0)
            dup2(log, 2);
        close(out[0]);
        close(out[1]);
        if (h->file_limit > 0) {
            struct rlimit lim = {(rlim_t)h->file_limit, (rlim_t)h->file_limit};
            setrlimit(RLIMIT_FSIZE, &lim);
        }
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    close(out[1]);
    h->pid = pid;
    char line[256];
    size_t used = 0;
    long deadline = harness_ms() + HARNESS_START_TIMEOUT_MS;
    while (used < sizeof line - 1 && !memchr(line, '\n', used)) {
        long left = deadline - harness_ms();
        struct pollfd pfd = {out[0], POLLIN, 0};
        if (left <= 0 || poll(&pfd, 1, (int)left) <= 0)
            break;
        ssize_t n = read(out[0], line + used, sizeof line - 1 - used);
        if (n <= 0)
            break;
        used += (size_t)n;
    }
    close(out[0]);
    line[used] = '\0';
    unsigned bound = 0;
    char addr[64];
    if (sscanf(line, "listening on %63[^:]:%u", addr, &bound) != 2 || bound == 0) {
        fprintf(stderr, "harness: fightd did not say where it listens (got \"%s\"); log %s\n", line,
                h->log);
        harness_kill(h);
        return -1;
    }
    h->port = (int)bound;
    snprintf(h->server, sizeof h->server, "127.0.0.1:%u", bound);
    return 0;
}

int harness_stop(Harness *h)
{
    if (!h->pid)
        return -1;
    kill(h->pid, SIGTERM);
    long deadline = harness_ms() + HARNESS_STOP_TIMEOUT_MS;
    int status = 0;
    for (;;) {
        pid_t r = waitpid(h->pid, &status, WNOHANG);
        if (r == h->pid)
            break;
        if (r < 0 || harness_ms() > deadline) {
            harness_kill(h);
            return -1;
        }
        struct timespec pause = {0, 5 * 1000000L}; /* polling a child's exit */
        nanosleep(&pause, NULL);
    }
    h->pid = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void harness_kill(Harness *h)
{
    if (!h->pid)
        return;
    kill(h->pid, SIGKILL);
    int status;
    while (waitpid(h->pid, &status, 0) < 0 && errno == EINTR) {
    }
    h->pid = 0;
}

/* The server's log as it is now, whole (mem_free it; an unmetered log can
 * pass a MiB), or NULL. */
#define HARNESS_LOG_MAX (1u << 30)
static char *log_read(const Harness *h)
{
    char *text = NULL;
    size_t len = 0;
    return file_read(h->log, HARNESS_LOG_MAX, &text, &len, NULL) == 0 ? text : NULL;
}

static int log_holds(const Harness *h, const char *text)
{
    char *log = log_read(h);
    int found = log && strstr(log, text) != NULL;
    mem_free(log);
    return found;
}

int harness_log_has(const Harness *h, const char *text)
{
    for (int waited = 0;; waited += 20) {
        if (log_holds(h, text))
            return 1;
        if (waited >= HARNESS_LOG_WAIT_MS)
            return 0;
        poll(NULL, 0, 20);
    }
}

/* The largest N of "before N after" in the log now, or -1. */
static long log_number(const Harness *h, const char *before, const char *after)
{
    char *log = log_read(h);
    long best = -1;
    size_t nb = strlen(before);
    for (const char *at = log; at && (at = strstr(at, before)); at += nb) {
        char *end = NULL;
        long n = strtol(at + nb, &end, 10);
        if (end != at + nb && n >= 0 && strncmp(end, after, strlen(after)) == 0 && n > best)
            best = n;
    }
    mem_free(log);
    return best;
}

long harness_log_number(const Harness *h, const char *before, const char *after)
{
    for (int waited = 0;; waited += 20) {
        long n = log_number(h, before, after);
        if (n >= 0 || waited >= HARNESS_LOG_WAIT_MS)
            return n;
        poll(NULL, 0, 20);
    }
}
