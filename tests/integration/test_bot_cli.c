/* test_bot_cli: fight-bot's account commands as a tester runs them: the real
 * program against the real fightd, several names at once, token files. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "attack.h"
#include "harness.h"
#include "mem.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static Harness server;
static Rig rig;
static char out[1 << 16], err[1 << 14];

/* Runs fight-bot --server S --as NAME ARGS; returns the exit status. */
static int bot(const char *name, const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as '%s' %s", FIGHT_BIN_DIR, server.server,
             name, args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

static long first_id(const char *text, const char *prefix)
{
    const char *p = strstr(text, prefix);
    return p ? strtol(p + strlen(prefix), NULL, 10) : -1;
}

static void test_save_list_get_delete(void **state)
{
    (void)state;
    assert_int_equal(bot("tester one", "save " FIGHT_DATA_DIR "/attacks/thrust.json " FIGHT_DATA_DIR
                                       "/attacks/rising_cut.json"),
                     0);
    assert_non_null(strstr(out, "saved "));
    assert_non_null(strstr(out, " Thrust\n"));
    assert_non_null(strstr(out, " Rising Cut\n"));
    assert_non_null(strstr(err, "registered \"tester one\""));
    long thrust = first_id(out, "saved ");
    assert_true(thrust > 0);

    /* A rejected file: the server's message, exit 1, the good file still saved. */
    char bad[512];
    test_tmp_path(bad, sizeof bad, "backwards.json");
    test_write_file(bad, "{ \"format\": \"fight-attack/1\", \"name\": \"Backwards\", "
                         "\"interp\": \"slerp\",\n"
                         "  \"start\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [10, 0, 0], "
                         "\"hand\": [0, 0, 0] },\n"
                         "  \"end\": { \"upper_arm\": [0, 0, 0], \"lower_arm\": [-20, 0, 0], "
                         "\"hand\": [0, 0, 0] } }\n");
    char args[1200];
    snprintf(args, sizeof args, "save %s %s/attacks/overhead_cleave.json", bad, FIGHT_DATA_DIR);
    assert_int_equal(bot("tester one", args), 1);
    assert_non_null(strstr(err, "backwards.json"));
    assert_non_null(strstr(err, "lower_arm"));
    assert_non_null(strstr(out, " Overhead Cleave\n"));
    assert_null(strstr(err, "registered")); /* logged in with the kept token */

    /* list: ID<TAB>NAME<TAB>OWNER. */
    assert_int_equal(bot("tester two", "list"), 0);
    char line[128];
    snprintf(line, sizeof line, "%ld\tThrust\ttester one\n", thrust);
    assert_non_null(strstr(out, line));
    assert_int_equal(bot("tester two", "list --mine"), 0);
    assert_string_equal(out, "");

    /* get prints JSON that reads back as the same attack. */
    snprintf(args, sizeof args, "get %ld", thrust);
    assert_int_equal(bot("tester two", args), 0);
    Attack got, want;
    Err e;
    if (attack_parse(&rig, out, strlen(out), "fight-bot get", &got, &e))
        fail_msg("%s", e.msg);
    test_load_stock(&rig, "thrust.json", &want);
    assert_string_equal(got.name, want.name);
    assert_memory_equal(&got.start, &want.start, sizeof got.start);

    /* Only the owner deletes. */
    snprintf(args, sizeof args, "delete %ld", thrust);
    assert_int_equal(bot("tester two", args), 1);
    assert_non_null(strstr(err, "denied"));
    assert_int_equal(bot("tester one", args), 0);
    assert_int_equal(bot("tester one", args), 1);
    assert_non_null(strstr(err, "not_found"));

    /* Loadouts. */
    assert_int_equal(bot("tester one", "list --mine"), 0);
    long a = strtol(out, NULL, 10);
    assert_true(a > 0);
    snprintf(args, sizeof args, "loadout %ld %ld", a, a);
    assert_int_equal(bot("tester one", args), 0);
    snprintf(line, sizeof line, "loadout %ld %ld\n", a, a);
    assert_string_equal(out, line);
    assert_int_equal(bot("tester one", "loadout"), 0);
    assert_string_equal(out, line);
    assert_int_equal(bot("tester one", "loadout --clear"), 0);
    assert_string_equal(out, "loadout\n");
    assert_int_equal(bot("tester one", "loadout 1 2 3 4 5"), 2);
    assert_int_equal(bot("tester one", "loadout banana"), 2);
    assert_non_null(strstr(err, "banana"));
}

static void test_parallel_bots_keep_their_own_tokens(void **state)
{
    (void)state;
    /* Four processes registering at once, then each logging in again. */
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "for n in 1 2 3 4; do %s/fight-bot --server %s --as \"swarm $n\" save "
             "%s/attacks/thrust.json > /dev/null 2>&1 & done; wait; "
             "for n in 1 2 3 4; do %s/fight-bot --server %s --as \"swarm $n\" list --mine "
             "|| exit 1; done",
             FIGHT_BIN_DIR, server.server, FIGHT_DATA_DIR, FIGHT_BIN_DIR, server.server);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_null(strstr(err, "registered")); /* every second run logged in */
    int lines = 0;
    for (const char *p = out; (p = strchr(p, '\n')); p++)
        lines++;
    assert_int_equal(lines, 4); /* each sees exactly its own attack */

    /* The token files: one per name and server, private. */
    const char *home = getenv("XDG_CONFIG_HOME");
    char dir[600], file[900];
    snprintf(dir, sizeof dir, "%s/fight/tokens", home);
    struct stat st;
    assert_int_equal(stat(dir, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0700);
    snprintf(file, sizeof file, "%s/swarm%%203%%40127.0.0.1%%3A%d.token", dir, server.port);
    assert_int_equal(stat(file, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);

    /* A token file that others can read is refused, with the fix in the message. */
    assert_int_equal(chmod(file, 0644), 0);
    assert_int_equal(bot("swarm 3", "list --mine"), 1);
    assert_non_null(strstr(err, "chmod 600"));
    assert_int_equal(chmod(file, 0600), 0);
    assert_int_equal(bot("swarm 3", "list --mine"), 0);
}

static void test_usage_and_unreachable_server(void **state)
{
    (void)state;
    char cmd[1024];
    static const char *const commands[] = {"save", "list", "get", "delete", "loadout"};
    for (int i = 0; i < 5; i++) {
        snprintf(cmd, sizeof cmd, "%s/fight-bot %s --help", FIGHT_BIN_DIR, commands[i]);
        assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
        assert_non_null(strstr(out, "usage: fight-bot"));
    }
    snprintf(cmd, sizeof cmd, "%s/fight-bot --help", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    snprintf(cmd, sizeof cmd, "%s/fight-bot dance", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 2);
    assert_int_equal(bot("x", "get 0"), 2);
    assert_int_equal(bot("x", "save"), 2);
    /* Nobody listening: a clear message within a few seconds. */
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server 127.0.0.1:9 --as x list", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    assert_non_null(strstr(err, "no fightd answered at 127.0.0.1:9"));
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    harness_private_config("bot");
    char db[512];
    if (harness_start(&server, harness_db_path(db, sizeof db, "bot.db"), NULL))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_save_list_get_delete),
        cmocka_unit_test(test_parallel_bots_keep_their_own_tokens),
        cmocka_unit_test(test_usage_and_unreachable_server),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    if (harness_stop(&server) != 0)
        failed++;
    return failed;
}
