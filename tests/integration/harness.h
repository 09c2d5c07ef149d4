/* harness: the real fightd in a child process, for integration tests.
 *
 * harness_start runs build/bin/fightd --port 0 --db PATH --limit log_per_s=0
 * --limit log_global_per_s=0 (plus extra arguments; $FIGHT_FIGHTD, when set,
 * names another fightd to run, e.g. an older build to measure beside this
 * one, and then the two limits are left out) with its log (standard error) in
 * a file, waits for the
 * "listening on ADDR:PORT" line on its standard output and fills h->server
 * with "127.0.0.1:PORT" for cl_connect. harness_stop sends SIGTERM and waits;
 * harness_kill sends SIGKILL (a crash). Each test also gets a private
 * XDG_CONFIG_HOME (harness_private_config) so key files never mix between
 * tests. Later issues (combat, replays) reuse this for their own tests.
 */
#ifndef FIGHT_HARNESS_H
#define FIGHT_HARNESS_H

#include <sys/types.h>

#define HARNESS_START_TIMEOUT_MS 10000
#define HARNESS_STOP_TIMEOUT_MS 10000

typedef struct Harness {
    pid_t pid; /* 0 when not running */
    int port;
    char server[64]; /* "127.0.0.1:PORT" */
    char db[512];
    char log[512];   /* the server's standard error */
    long file_limit; /* > 0: RLIMIT_FSIZE of the server, bytes (a full disk) */
} Harness;

/* Starts fightd on db_path; extra is a NULL-terminated list of more arguments
 * (may be NULL). Returns 0, or -1 with the reason on standard error. */
/* Call in a forked child before exec: the child gets SIGTERM when the test
 * process dies (a ctest timeout kills a test with SIGKILL, and a fightd or a
 * fight it started must not outlive it). harness_start's fightd does. */
void harness_child_dies_with_parent(void);

int harness_start(Harness *h, const char *db_path, const char *const *extra);
/* The same with no file of the server's allowed to grow past file_limit
 * bytes: its writes fail as on a full disk. Restarts keep the limit. */
int harness_start_limited(Harness *h, const char *db_path, const char *const *extra,
                          long file_limit);
/* Starts fightd again on the same database and port as the last run of h (a
 * restart: clients find it at the address they knew). */
int harness_restart(Harness *h, const char *const *extra);
/* SIGTERM, then waits; returns fightd's exit status, or -1 if it did not exit
 * normally within HARNESS_STOP_TIMEOUT_MS (it is then killed). */
int harness_stop(Harness *h);
/* SIGKILL and reap. */
void harness_kill(Harness *h);
/* 1 if the server's log contains text. fightd writes its log from a thread
 * of its own, so a line of an event just seen may still be on its way: this
 * looks again for up to HARNESS_LOG_WAIT_MS before it says 0.
 *
 * Every event's line is there to find: fightd meters its log per address
 * (20 lines a second from 127.0.0.1 by default) and in all, dropping the rest,
 * and the two limits above turn both meters off. A test about the meter
 * itself passes its own --limit log_per_s=N (extra comes later and wins);
 * test_log_meter checks both ways. The whole log is read, however long. */
#define HARNESS_LOG_WAIT_MS 2000
int harness_log_has(const Harness *h, const char *text);
/* The number N written as "before N after" in the server's log (the largest,
 * when several lines have it), looking again as harness_log_has does; -1
 * when no line has it. */
long harness_log_number(const Harness *h, const char *before, const char *after);

/* Another way to write 127.0.0.1 for a client's --server: "localhost" where
 * the resolver knows it, else "127.1" (a minimal Debian, debootstrap's, has
 * no /etc/hosts, and there localhost resolves to nothing). */
const char *harness_loopback_name(void);

/* A fresh db path under the tests' scratch folder (old files removed). */
const char *harness_db_path(char *buf, size_t size, const char *name);
/* Points XDG_CONFIG_HOME at a fresh folder named after name; returns it. */
const char *harness_private_config(const char *name);

#endif
