/* cl_fightd: a local fightd found or started, and stopped (see cl_fightd.h). */
#define _GNU_SOURCE
#include "app/cl_fightd.h"

#include "net/cl_net.h"
#include "base/mem.h"
#include "base/path.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CL_FIGHTD_FDS_CLOSED 1024 /* the child closes the descriptors below this it inherited */

static long cl_fightd_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000L + ts.tv_nsec / 1000000L;
}

/* 1 when a fightd says hello at address within CL_FIGHTD_PROBE_MS. */
static int cl_fightd_answers(const char *address)
{
    ClNet *c = mem_calloc(1, sizeof *c);
    if (!c)
        return 0;
    Err e;
    int ok = cl_connect(c, address, "fight", CL_FIGHTD_PROBE_MS, &e) == ERR_OK;
    cl_close(c);
    mem_free(c);
    return ok;
}

/* The fightd beside this program: /proc/self/exe's folder. */
static int cl_fightd_beside(char *out, size_t size, Err *e)
{
    char self[CL_FIGHTD_PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return err_set(e, ERR_IO, "cannot find this program's folder (/proc/self/exe: %s)",
                       strerror(errno));
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    if (slash)
        *slash = '\0';
    if ((size_t)snprintf(out, size, "%s/fightd", self) >= size)
        return err_set(e, ERR_LIMIT, "the path of fightd is too long");
    return ERR_OK;
}

/* The last line of the log, for a fightd that ended before it listened. */
static void cl_fightd_log_tail(const char *log, char *out, size_t size)
{
    out[0] = '\0';
    FILE *f = fopen(log, "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f))
        if (line[0] != '\n')
            snprintf(out, size, "%s", line);
    fclose(f);
    size_t len = strlen(out);
    while (len > 0 && (out[len - 1] == '\n' || out[len - 1] == '\r'))
        out[--len] = '\0';
}

/* The child, after fork: its own process group, SIGTERM when the client
 * dies, standard output to the pipe, the log as standard error, nothing
 * else of the client's open; then fightd. */
static void cl_fightd_child(const ClFightd *d, pid_t parent, int out_w, const char *const *argv)
{
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent)
        _exit(127);
    int in = open("/dev/null", O_RDONLY);
    int log = open(d->log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
    if (in < 0 || log < 0 || dup2(in, 0) < 0 || dup2(out_w, 1) < 0 || dup2(log, 2) < 0)
        _exit(127);
    for (int fd = 3; fd < CL_FIGHTD_FDS_CLOSED; fd++)
        close(fd);
    execv(argv[0], (char *const *)argv);
    _exit(127);
}

/* Reads "listening on ADDR:PORT" from the new fightd within
 * CL_FIGHTD_START_MS; the port it took in d->port. */
static int cl_fightd_ready(ClFightd *d, Err *e)
{
    char line[256];
    size_t used = 0;
    long deadline = cl_fightd_ms() + CL_FIGHTD_START_MS;
    while (used < sizeof line - 1 && !memchr(line, '\n', used)) {
        long left = deadline - cl_fightd_ms();
        struct pollfd pfd = {d->out, POLLIN, 0};
        int n = left > 0 ? poll(&pfd, 1, (int)left) : 0;
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return err_set(e, ERR_IO, "%s did not say it listens within %d ms (its log: %s)",
                           d->bin, CL_FIGHTD_START_MS, d->log);
        ssize_t got = read(d->out, line + used, sizeof line - 1 - used);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        used += (size_t)got;
    }
    line[used] = '\0';
    const char *colon = strrchr(line, ':');
    int port = 0;
    if (strncmp(line, "listening on ", 13) == 0 && colon && sscanf(colon + 1, "%d", &port) == 1 &&
        port > 0 && port < 65536) {
        d->port = port;
        snprintf(d->address, sizeof d->address, "127.0.0.1:%d", port);
        return ERR_OK;
    }
    /* It ended (or said something else): its exit and the log say why. */
    int status = 0;
    char tail[512];
    pid_t gone = waitpid(d->pid, &status, WNOHANG);
    cl_fightd_log_tail(d->log, tail, sizeof tail);
    if (gone == d->pid) {
        d->pid = 0;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
            return err_set(e, ERR_IO, "cannot run %s", d->bin);
        return err_set(e, ERR_IO, "%s exited (status %d) before it listened: %s (its log: %s)",
                       d->bin, WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                       tail[0] ? tail : "no message", d->log);
    }
    return err_set(e, ERR_IO, "%s said \"%.*s\" instead of \"listening on ADDR:PORT\" (its log: %s)",
                   d->bin, (int)strcspn(line, "\n"), line, d->log);
}

static int cl_fightd_start(ClFightd *d, const ClFightdDesc *desc, Err *e)
{
    int rc = desc->fightd ? (snprintf(d->bin, sizeof d->bin, "%s", desc->fightd), ERR_OK)
                          : cl_fightd_beside(d->bin, sizeof d->bin, e);
    if (rc)
        return rc;
    if (access(d->bin, X_OK) != 0)
        return err_set(e, ERR_NOTFOUND, "no fightd to start: %s: %s (build it, or give --fightd PATH)",
                       d->bin, strerror(errno));
    if (desc->log) {
        snprintf(d->log, sizeof d->log, "%s", desc->log);
    } else {
        char dir[PATH_MAX_LEN];
        if ((rc = path_user_dir(PATH_DATA, "fight", 1, dir, sizeof dir, e)))
            return err_prefix(e, "the folder of fightd's log");
        if ((size_t)snprintf(d->log, sizeof d->log, "%s/fightd.log", dir) >= sizeof d->log)
            return err_set(e, ERR_LIMIT, "the path of fightd's log is too long");
    }
    char port[16];
    snprintf(port, sizeof port, "%d", desc->port);
    const char *argv[] = {d->bin, "--port", port, desc->db ? "--db" : NULL, desc->db, NULL};
    int out[2];
    if (pipe2(out, O_CLOEXEC) != 0)
        return err_set(e, ERR_IO, "pipe: %s", strerror(errno));
    pid_t parent = getpid();
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(out[0]);
        close(out[1]);
        return err_set(e, ERR_IO, "fork: %s", strerror(errno));
    }
    if (pid == 0)
        cl_fightd_child(d, parent, out[1], argv);
    close(out[1]);
    d->pid = pid;
    d->out = out[0];
    d->started = 1;
    if ((rc = cl_fightd_ready(d, e)))
        cl_fightd_close(d);
    return rc;
}

int cl_fightd_open(ClFightd *d, const ClFightdDesc *desc, Err *e)
{
    memset(d, 0, sizeof *d);
    d->out = -1;
    if (desc->port < 0 || desc->port > 65535)
        return err_set(e, ERR_RANGE, "port %d is outside [0, 65535]", desc->port);
    if (desc->port > 0) {
        d->port = desc->port;
        snprintf(d->address, sizeof d->address, "127.0.0.1:%d", desc->port);
        if (cl_fightd_answers(d->address))
            return ERR_OK;
    }
    return cl_fightd_start(d, desc, e);
}

int cl_fightd_close(ClFightd *d)
{
    int result = 0;
    if (d->started && d->pid > 0) {
        kill(d->pid, SIGTERM);
        /* Its standard output closes when it exits. */
        long deadline = cl_fightd_ms() + CL_FIGHTD_STOP_MS;
        char sink[256];
        for (;;) {
            long left = deadline - cl_fightd_ms();
            struct pollfd pfd = {d->out, POLLIN, 0};
            int n = left > 0 ? poll(&pfd, 1, (int)left) : 0;
            if (n < 0 && errno == EINTR)
                continue;
            if (n <= 0) {
                kill(d->pid, SIGKILL);
                result = -1;
                break;
            }
            ssize_t got = read(d->out, sink, sizeof sink);
            if (got == 0 || (got < 0 && errno != EINTR))
                break;
        }
        int status = 0;
        while (waitpid(d->pid, &status, 0) < 0 && errno == EINTR)
            ;
        if (result == 0)
            result = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (d->out >= 0)
        close(d->out);
    d->out = -1;
    d->pid = 0;
    d->started = 0;
    return result;
}
