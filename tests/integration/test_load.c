/* test_load: fightd under load. 128 bots in 64 matches at a time for 30
 * seconds (fight-bot swarm, the testers' load test, in a child process)
 * while four clients save attacks as fast as fightd allows them (its
 * announced rate, which the client library keeps under). No match may be
 * dropped, every replay must verify, and no tick may begin a whole tick late
 * (the worst lateness the match ends report, and the server's own over the
 * whole run); the figures are printed.
 *
 * The strict bound on lateness is asserted in the normal build, and in the
 * sanitizer build when fightd's network thread got its real-time priority
 * (root, or a user allowed SCHED_FIFO): the sanitizer build's server, swarm
 * and savers are each several times slower, and on a machine shared with
 * other work an unprivileged sanitized server cannot be sure of its ticks;
 * there the bound is reported and everything else asserted (docs/testing.md,
 * "Tests").
 *
 * A tick is allowed to be late by what the machine itself stalled, and no
 * more: a probe thread here on each processor (at a real-time priority, as
 * the server's) sleeps 1 ms at a time for the whole run and keeps its worst
 * oversleep. A virtual machine can
 * freeze every thread for ~100 ms while the host writes a big file back (seen
 * here while the sanitizer build linked beside the test); no server can keep
 * its ticks through that, and the probe sees the same freeze. The p99 of the
 * server's own ticks must still be under one tick: at most 1% of the ticks of
 * the run a tick or more late. (The p99 of what the match ends report is
 * printed, not asserted: one stall is the worst of every match live at that
 * moment, a third of them, so that p99 is the worst again.)
 *
 * The swarm is the load, not what is judged: it runs at a real-time priority
 * too where that is allowed, below the probes and fightd's network thread.
 *
 * fightd runs with --limit peers=256 (the swarm and the savers are 132
 * connections) and registration limits a swarm needs on its first run
 * (fight-bot swarm --help).
 */
#define _GNU_SOURCE
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "base/mem.h"

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define BOTS 128
#define SECONDS 30
#define SAVERS 4
#define SAVER_WINDOW 16  /* requests in flight per saver: the bucket is the limit */
#define SAVER_ATTACKS 16 /* each saver updates these in turn (a player keeps at most 256) */
/* How long the swarm may take in all. Its bots log in one after another, six
 * commits each (registering, the stock attacks, the loadout): on a disk that
 * builds beside the test kept busy a commit took 250 ms, and logging 128 bots
 * in 191 s. Then SECONDS of matches, the last ones' rounds and the replays. */
#define SWARM_DEADLINE_S 420

#ifdef FIGHT_TEST_SANITIZED
#define STRICT_LATENESS 0
#else
#define STRICT_LATENESS 1
#endif

static Harness server;
static Rig rig;
static Attack cleave;

typedef struct Saver {
    ClNet net;
    int64_t id[SAVER_ATTACKS];
    uint32_t pending[SAVER_WINDOW];
    long saved, refused, sent;
    char first_error[ERR_MSG_MAX];
} Saver;
static Saver savers[SAVERS];

static void saver_open(Saver *s, int k)
{
    Err e;
    char name[32];
    snprintf(name, sizeof name, "saver %d", k);
    if (cl_connect(&s->net, server.server, "test_load", 0, &e) ||
        cl_account(&s->net, name, NULL, &e))
        fail_msg("%s: %s", name, e.msg);
    for (int i = 0; i < SAVER_ATTACKS; i++) {
        Attack a = cleave;
        snprintf(a.name, sizeof a.name, "load %d", i);
        if (cl_attack_save(&s->net, 0, 1, &a, &s->id[i], NULL, &e))
            fail_msg("%s: %s", name, e.msg);
    }
}

/* Keeps SAVER_WINDOW updates in flight: the client library paces them. */
static void saver_step(Saver *s)
{
    Err e;
    cl_poll(&s->net, 0, NULL);
    for (int w = 0; w < SAVER_WINDOW; w++) {
        if (s->pending[w]) {
            int rc = cl_reply(&s->net, s->pending[w], PROTO_ATTACK_SAVED, NULL, &e);
            if (rc == CL_PENDING)
                continue;
            s->pending[w] = 0;
            if (rc == 0) {
                s->saved++;
            } else {
                if (!s->refused++)
                    snprintf(s->first_error, sizeof s->first_error, "%s", e.msg);
            }
        }
        ProtoMsg m;
        memset(&m, 0, sizeof m);
        m.type = PROTO_ATTACK_SAVE;
        m.u.save.attack_id = (uint64_t)s->id[s->sent % SAVER_ATTACKS];
        m.u.save.privacy = PROTO_PRIVACY_KEEP;
        m.u.save.attack = cleave;
        snprintf(m.u.save.attack.name, sizeof m.u.save.attack.name, "load %ld",
                 s->sent % SAVER_ATTACKS);
        m.u.save.attack.end.deg[ARM_UPPER].z = (float)(s->sent % 7); /* a change to write */
        s->pending[w] = cl_request(&s->net, &m, &e);
        if (s->pending[w])
            s->sent++;
    }
}

/* The machine's own stalls (above): the worst oversleep of a 1 ms sleep, on
 * each processor. A virtual machine's processors stall one at a time (the
 * host runs something else on that one): a timer armed on a stalled one
 * fires only when it runs again, and a probe on the other saw nothing (seen:
 * fightd's tick 103 ms late while one unpinned probe saw 12 ms, during heavy
 * writeback on the host). So there is a probe pinned to each processor. */
#define PROBES_MAX 16
typedef struct Probe {
    pthread_t thread;
    int cpu;           /* the processor it is pinned to, or -1 */
    volatile int stop; /* set by the test, read by the probe: a flag, no ordering needed */
    int realtime;      /* the probe runs at SCHED_FIFO, as fightd's network thread asks */
    long worst_us, stalls;
} Probe;
static Probe probes[PROBES_MAX];
static int probe_count;

static void *probe_main(void *arg)
{
    Probe *p = arg;
    struct sched_param sp = {.sched_priority = 2}; /* above the swarm's */
    p->realtime = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    if (p->cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET((size_t)p->cpu, &set);
        if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0)
            p->cpu = -1; /* not allowed there: it measures wherever it runs */
    }
    while (!p->stop) {
        double t = cl_now_s();
        struct timespec ms = {0, 1000000L};
        nanosleep(&ms, NULL);
        long over = (long)((cl_now_s() - t) * 1e6) - 1000;
        if (over > p->worst_us)
            p->worst_us = over;
        if (over >= 1000000 / RULES_TICK_HZ)
            p->stalls++;
    }
    return NULL;
}

/* The number after key in text ("matches: 70 started"), or -1. */
static long number_after(const char *text, const char *key)
{
    const char *p = strstr(text, key);
    long v = -1;
    if (p && sscanf(p + strlen(key), "%ld", &v) == 1)
        return v;
    return -1;
}

static void test_load(void **state)
{
    (void)state;
    char db[512], out_path[600];
    harness_private_config("load");
    harness_db_path(db, sizeof db, "load.db");
    static const char *const args[] = {"--limit", "peers=256",
                                       "--limit", "register_burst=1000",
                                       "--limit", "register_global_per_min=10000",
                                       NULL};
    if (harness_start(&server, db, args))
        fail_msg("fightd did not start");
    test_load_rig(&rig);
    test_load_stock(&rig, "overhead_cleave.json", &cleave);
    for (int k = 0; k < SAVERS; k++)
        saver_open(&savers[k], k);

    /* The swarm, in a process of its own, its output in a file. */
    snprintf(out_path, sizeof out_path, "%s.swarm", db);
    char seconds[16], bots[16];
    snprintf(seconds, sizeof seconds, "%d", SECONDS);
    snprintf(bots, sizeof bots, "%d", BOTS);
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        harness_child_dies_with_parent();
        int fd = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        dup2(fd, 1);
        dup2(fd, 2);
        /* The swarm is the test's load, not what it judges. At a normal
         * priority beside a build it got a fifth of a processor, its bots fell
         * seconds behind their matches and fightd rightly forfeited them for
         * silence. So it runs at a real-time priority where that is allowed,
         * below fightd's network thread (10) and the probes (2). */
        struct sched_param sp = {.sched_priority = 1};
        printf("load: the swarm runs at %s priority\n",
               sched_setscheduler(0, SCHED_FIFO, &sp) == 0 ? "real-time" : "normal");
        fflush(stdout);
        execl(FIGHT_BIN_DIR "/fight-bot", "fight-bot", "--server", server.server, "--as", "load",
              "swarm", "--bots", bots, "--script", "random", "--seconds", seconds,
              "--round-seconds", "10", (char *)NULL);
        _exit(127);
    }
    /* The savers save until the swarm is done. */
    double t0 = cl_now_s();
    int status = 0;
    {
        cpu_set_t allowed;
        CPU_ZERO(&allowed);
        if (sched_getaffinity(0, sizeof allowed, &allowed) != 0)
            CPU_SET(0, &allowed);
        for (int cpu = 0; cpu < CPU_SETSIZE && probe_count < PROBES_MAX; cpu++) {
            if (!CPU_ISSET((size_t)cpu, &allowed))
                continue;
            probes[probe_count].cpu = cpu;
            assert_int_equal(pthread_create(&probes[probe_count].thread, NULL, probe_main,
                                            &probes[probe_count]),
                             0);
            probe_count++;
        }
    }
    for (;;) {
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid)
            break;
        if (cl_now_s() - t0 > SWARM_DEADLINE_S) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            fail_msg("the swarm did not finish within %d s", SWARM_DEADLINE_S);
        }
        for (int k = 0; k < SAVERS; k++)
            saver_step(&savers[k]);
        struct timespec pause = {0, 2 * 1000000L}; /* the savers' loop: their own pace */
        nanosleep(&pause, NULL);
    }
    double span = cl_now_s() - t0;
    Probe probe = {.realtime = 1}; /* the worst of them */
    for (int k = 0; k < probe_count; k++) {
        probes[k].stop = 1;
        pthread_join(probes[k].thread, NULL);
        printf("load: the probe on processor %d: worst oversleep %ld us\n", probes[k].cpu,
               probes[k].worst_us);
        probe.realtime &= probes[k].realtime;
        probe.stalls += probes[k].stalls;
        if (probes[k].worst_us > probe.worst_us)
            probe.worst_us = probes[k].worst_us;
    }
    long saved = 0, refused = 0;
    for (int k = 0; k < SAVERS; k++) {
        saved += savers[k].saved;
        refused += savers[k].refused;
        if (savers[k].refused)
            printf("saver %d: %ld refused, the first: %s\n", k, savers[k].refused,
                   savers[k].first_error);
        cl_close(&savers[k].net);
    }
    assert_int_equal(harness_stop(&server), 0);

    char *out = test_file_text(out_path, NULL);
    printf("%s", out);
    long started = number_after(out, "matches: "), finished = number_after(out, "started, "),
         dropped = number_after(out, "finished, "), verified = number_after(out, "replays: "),
         mismatched = number_after(out, "verified, "), worst = number_after(out, "worst "),
         p99 = number_after(out, "p99 ");
    /* The server's own, over every tick of the run. */
    long server_worst = -1, late_ticks = -1;
    int realtime = 0;
    {
        char *log = test_file_text(server.log, NULL);
        realtime = strstr(log, "runs at real-time priority") != NULL;
        const char *stop = strstr(log, "stopped after");
        if (stop) {
            server_worst = number_after(stop, "worst tick lateness ");
            late_ticks = number_after(stop, " us, ");
        }
        mem_free(log);
    }
    printf("load: fightd's network thread at %s priority\n", realtime ? "real-time" : "normal");
    printf("load: the machine's own stalls (a %s 1 ms sleep on each of %d processors): worst "
           "oversleep %ld us, %ld of a tick or more\n",
           probe.realtime ? "real-time" : "normal-priority", probe_count, probe.worst_us,
           probe.stalls);
    printf("load: %d bots, %ld matches, %.0f s; savers: %ld saves acknowledged (%.0f a second), "
           "%ld refused; tick lateness: match ends worst %ld us, p99 %ld us; the server's worst "
           "over the run %ld us, %ld ticks a tick or more late\n",
           BOTS, finished, span, saved, (double)saved / span, refused, worst, p99, server_worst,
           late_ticks);
    assert_true(WIFEXITED(status));
    assert_true(started >= BOTS / 2);
    assert_int_equal(dropped, 0);
    assert_int_equal(finished, started);
    assert_int_equal(verified, finished);
    assert_int_equal(mismatched, 0);
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_int_equal(refused, 0);
    /* The savers were busy the whole time: at least half their allowance. */
    assert_true((double)saved / span > SAVERS * 0.9 * 100 * 0.5);
    assert_true(worst >= 0 && p99 >= 0 && server_worst >= 0);
    /* The p99 of the server's ticks under one tick. */
    long ticks_run = (long)(span * RULES_TICK_HZ);
    assert_true(late_ticks >= 0);
    assert_true(late_ticks * 100 <= ticks_run);
    if (STRICT_LATENESS || realtime) {
        long bound = 1000000 / RULES_TICK_HZ + probe.worst_us;
        if (probe.worst_us >= 1000000 / RULES_TICK_HZ)
            printf("(the machine itself stalled %ld us: a tick may be that much later)\n",
                   probe.worst_us);
        assert_true(worst < bound);
        assert_true(server_worst < bound);
    } else {
        printf("(sanitizer build without a real-time priority: the one-tick bound on lateness "
               "is reported, not asserted)\n");
    }
    mem_free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_load)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
