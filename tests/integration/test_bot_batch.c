/* test_bot_batch: fight-bot save with batches larger than the server's
 * request burst, against the real fightd: the batch keeps under the rate the
 * server announces, so nothing is refused for it; and a server that dies
 * (SIGKILL) or stalls (SIGSTOP) in the middle is reported once, within about
 * three seconds, with how many files were saved and which were not. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "io/attack.h"
#include "harness.h"
#include "base/mem.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

static Rig rig;
static char out[1 << 17], err[1 << 17];

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* n attack files "Cut 0" .. "Cut n-1" in a fresh folder; returns the folder. */
static const char *write_batch(const char *name, int n)
{
    static char dir[512];
    test_tmp_path(dir, sizeof dir, name);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    assert_int_equal(system(cmd), 0);
    Attack a;
    test_load_stock(&rig, "overhead_cleave.json", &a);
    for (int i = 0; i < n; i++) {
        snprintf(a.name, sizeof a.name, "Cut %d", i);
        char *json = attack_to_json(&a);
        assert_non_null(json);
        char path[700];
        snprintf(path, sizeof path, "%s/cut%03d.json", dir, i);
        test_write_file(path, json);
        mem_free(json);
    }
    return dir;
}

static int count_lines(const char *text, const char *prefix)
{
    int n = 0;
    size_t len = strlen(prefix);
    for (const char *p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        n += strncmp(p, prefix, len) == 0;
    return n;
}

static void start_or_fail(Harness *h, const char *name, const char *const *extra)
{
    char db[512];
    harness_private_config(name);
    if (harness_start(h, harness_db_path(db, sizeof db, name), extra))
        fail_msg("fightd did not start");
}

/* 260 files at the default rate (100 a second, bursts of 200): every file is
 * sent and answered, none refused for the rate; the four past the 256 a
 * player may keep are refused for that. */
static void test_batch_keeps_under_the_rate(void **state)
{
    (void)state;
    Harness h;
    start_or_fail(&h, "pace", NULL);
    const char *dir = write_batch("pace-files", 260);
    char cmd[1500];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as pacer save %s/*.json", FIGHT_BIN_DIR,
             h.server, dir);
    long t0 = now_ms();
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    long took = now_ms() - t0;
    assert_int_equal(count_lines(out, "saved "), 256);
    assert_int_equal(count_lines(err, "fight-bot: "), 1 + 4); /* registered, 4 over the cap */
    assert_int_equal(count_lines(err, "fight-bot: registered"), 1);
    assert_null(strstr(err, "rate"));
    assert_non_null(strstr(err, "a player keeps at most 256 attacks"));
    assert_false(harness_log_has(&h, ": rate: "));
    printf("260 files at --rate 100: %ld ms\n", took);
    assert_int_equal(harness_stop(&h), 0);
}

/* A server that allows 20 requests a second announces it, and a batch of 60
 * goes through it without one refusal. */
static void test_batch_follows_the_announced_rate(void **state)
{
    (void)state;
    Harness h;
    static const char *const slow[] = {"--rate", "20", NULL};
    start_or_fail(&h, "slow", slow);
    const char *dir = write_batch("slow-files", 60);
    char cmd[1500];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as patient save %s/*.json", FIGHT_BIN_DIR,
             h.server, dir);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_int_equal(count_lines(out, "saved "), 60);
    assert_false(harness_log_has(&h, ": rate: "));
    assert_int_equal(harness_stop(&h), 0);
}

/* Runs a batch of n files and, once `after` of them are saved, sends sig to
 * fightd; checks the one report and returns how many were saved. */
static int batch_interrupted(Harness *h, const char *name, int n, int after, int sig)
{
    const char *dir = write_batch(name, n);
    char errfile[600], cmd[2000];
    snprintf(errfile, sizeof errfile, "%s.err", dir);
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as interrupted save %s/*.json 2> '%s'",
             FIGHT_BIN_DIR, h->server, dir, errfile);
    fflush(NULL);
    FILE *bot = popen(cmd, "r");
    assert_non_null(bot);
    static char seen[256][64];
    int saved = 0;
    long stopped_at = 0;
    char line[512];
    while (fgets(line, sizeof line, bot)) {
        assert_true(strncmp(line, "saved ", 6) == 0);
        if (saved < 256) {
            const char *name_at = strchr(line + 6, ' ');
            assert_non_null(name_at);
            snprintf(seen[saved], sizeof seen[saved], "%.*s", (int)strcspn(name_at + 1, ":"),
                     name_at + 1);
        }
        if (++saved == after) {
            kill(h->pid, sig);
            stopped_at = now_ms();
        }
    }
    int status = pclose(bot);
    long took = now_ms() - stopped_at;
    assert_true(stopped_at > 0);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 1);
    printf("%s mid-batch after %d saves: reported %ld ms later\n",
           sig == SIGKILL ? "SIGKILL" : "SIGSTOP", after, took);
    assert_true(took < 4000); /* about three seconds; generous for a loaded machine */

    /* One report: how many, then each file not saved, the first one marked
     * as sent without an answer. */
    FILE *f = fopen(errfile, "r");
    assert_non_null(f);
    size_t len = fread(err, 1, sizeof err - 1, f);
    fclose(f);
    err[len] = '\0';
    char want[128];
    snprintf(want, sizeof want, ": %d of %d files saved, %d not:\n", saved, n, n - saved);
    if (!strstr(err, want))
        fail_msg("no report \"%s\" in:\n%s", want, err);
    assert_non_null(strstr(err, "lost the server at"));
    assert_int_equal(count_lines(err, "fight-bot: save: "), 1);
    assert_int_equal(count_lines(err, "fight-bot:   "), n - saved);
    assert_int_equal(count_lines(err, "fight-bot: "), 1 + 1 + (n - saved)); /* + registered */
    /* Saved and listed together are every file, each once. */
    static int hit[512];
    memset(hit, 0, sizeof hit);
    for (int i = 0; i < saved; i++) {
        int k = -1;
        assert_int_equal(sscanf(seen[i], "Cut %d", &k), 1);
        hit[k]++;
    }
    int first = 1;
    for (const char *p = strstr(err, "fight-bot:   "); p; p = strstr(p + 1, "fight-bot:   ")) {
        int k = -1;
        const char *file = strstr(p, "/cut");
        assert_non_null(file);
        assert_int_equal(sscanf(file, "/cut%d.json", &k), 1);
        hit[k]++;
        const char *eol = strchr(p, '\n');
        const char *mark = strstr(p, "(sent, not answered");
        assert_int_equal(mark != NULL && mark < eol, first);
        first = 0;
    }
    for (int k = 0; k < n; k++)
        if (hit[k] != 1)
            fail_msg("file cut%03d.json is named %d times", k, hit[k]);
    return saved;
}

static void test_killed_server_mid_batch(void **state)
{
    (void)state;
    Harness h;
    start_or_fail(&h, "killed", NULL);
    batch_interrupted(&h, "killed-files", 200, 120, SIGKILL);
    harness_kill(&h); /* reap it */
}

static void test_stopped_server_mid_batch(void **state)
{
    (void)state;
    Harness h;
    start_or_fail(&h, "stalled", NULL);
    int saved = batch_interrupted(&h, "stalled-files", 200, 120, SIGSTOP);
    /* Woken again, the server holds every acknowledged save and at most the
     * one that was in flight. */
    kill(h.pid, SIGCONT);
    char cmd[1000];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as interrupted list --mine",
             FIGHT_BIN_DIR, h.server);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    int stored = count_lines(out, "");
    assert_true(stored == saved || stored == saved + 1);
    assert_int_equal(harness_stop(&h), 0);
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batch_keeps_under_the_rate),
        cmocka_unit_test(test_batch_follows_the_announced_rate),
        cmocka_unit_test(test_killed_server_mid_batch),
        cmocka_unit_test(test_stopped_server_mid_batch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
