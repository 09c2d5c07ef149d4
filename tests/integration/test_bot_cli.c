/* test_bot_cli: fight-bot's commands as a tester runs them: the real program
 * against the real fightd, several names at once, key files, registering only
 * when asked, usage errors that change nothing, privacy kept on update,
 * attack names of one's own, the stats printed by save and list. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "io/attack.h"
#include "harness.h"
#include "base/mem.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static Harness server;
static Rig rig;
static char out[1 << 16], err[1 << 14];

/* Runs fight-bot --server S --as NAME ARGS; returns the exit status. */
static int bot_at(const char *at, const char *name, const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as '%s' %s", FIGHT_BIN_DIR, at, name,
             args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

static int bot(const char *name, const char *args)
{
    return bot_at(server.server, name, args);
}

static long first_id(const char *text, const char *prefix)
{
    const char *p = strstr(text, prefix);
    return p ? strtol(p + strlen(prefix), NULL, 10) : -1;
}

static int count_of(const char *text, const char *what)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

/* The line save prints for a stock attack, from the stats computed here. */
static void saved_line(char *buf, size_t size, long id, const char *file, const char *privacy)
{
    Attack a;
    AttackStats s;
    test_load_stock(&rig, file, &a);
    attack_stats(&rig, &a, NULL, &s);
    snprintf(buf, size,
             "saved %ld %s: %s, startup %d, active %d, recovery %d ticks, reach %.3f m, peak tip "
             "%.1f m/s, damage %d (%s)\n",
             id, a.name, privacy, s.startup_ticks, s.active_ticks, s.recovery_ticks,
             (double)s.reach_m, (double)s.peak_tip_speed_mps, s.damage,
             rig_hurt_name(s.contact_zone));
}

/* The line list prints for a stock attack. */
static void list_line(char *buf, size_t size, long id, const char *file, const char *owner,
                      const char *privacy)
{
    Attack a;
    AttackStats s;
    test_load_stock(&rig, file, &a);
    attack_stats(&rig, &a, NULL, &s);
    snprintf(buf, size, "%ld\t%s\t%s\t%s\t%d\t%d\t%d\t%.3f\t%.1f\t%d\t%s\n", id, a.name, owner,
             privacy, s.startup_ticks, s.active_ticks, s.recovery_ticks, (double)s.reach_m,
             (double)s.peak_tip_speed_mps, s.damage, rig_hurt_name(s.contact_zone));
}

static void test_save_list_get_delete(void **state)
{
    (void)state;
    assert_int_equal(bot("tester one", "save " FIGHT_DATA_DIR "/attacks/thrust.json " FIGHT_DATA_DIR
                                       "/attacks/rising_cut.json"),
                     0);
    assert_non_null(strstr(err, "registered \"tester one\""));
    long thrust = first_id(out, "saved ");
    assert_true(thrust > 0);
    /* save prints the stats the server computed: the same as ours. */
    char line[512];
    saved_line(line, sizeof line, thrust, "thrust.json", "shared");
    assert_non_null(strstr(out, line));
    saved_line(line, sizeof line, thrust + 1, "rising_cut.json", "shared");
    assert_non_null(strstr(out, line));

    /* A rejected file: the server's message, exit 1, the good file still
     * saved; a file's name is said once, not twice. */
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
    assert_int_equal(count_of(err, "backwards.json"), 1);
    assert_non_null(strstr(err, "fight-bot: "));
    assert_non_null(strstr(err, "backwards.json:3: end.lower_arm"));
    assert_non_null(strstr(out, " Overhead Cleave: shared"));
    assert_null(strstr(err, "registered")); /* logged in with the kept key, */
    assert_false(harness_log_has(&server, "\"tester one\" is player 1 (registered before"));
    assert_true(harness_log_has(&server, "login #2: \"tester one\" (player 1)")); /* not again */

    /* A second attack under a name one already uses is refused with the
     * first one's id and how to replace it; nothing is saved. */
    assert_int_equal(bot("tester one", "save " FIGHT_DATA_DIR "/attacks/thrust.json"), 1);
    snprintf(line, sizeof line, "you already have an attack named \"Thrust\" (attack %ld)", thrust);
    assert_non_null(strstr(err, line));
    assert_non_null(strstr(err, "name_taken"));
    assert_non_null(strstr(err, "--update ID"));
    assert_string_equal(out, "");

    /* Reading needs an account: a new name is told how to make one, and
     * none is made. */
    assert_int_equal(bot("tester two", "list"), 1);
    assert_non_null(strstr(err, "no account \"tester two\" on this machine"));
    assert_non_null(strstr(err, "run fight-bot --as 'tester two' register"));
    assert_int_equal(bot("tester two", "register"), 0);
    assert_non_null(strstr(out, "registered \"tester two\" on "));
    assert_int_equal(bot("tester two", "register"), 0); /* again: fine, the same key */
    assert_non_null(strstr(out, "\"tester two\" was already registered on "));

    /* list: ID NAME OWNER PRIVACY and the stats, tab-separated. */
    assert_int_equal(bot("tester two", "list"), 0);
    list_line(line, sizeof line, thrust, "thrust.json", "tester one", "shared");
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
    assert_int_equal(bot("nobody here", "loadout"), 1);
    assert_non_null(strstr(err, "no account \"nobody here\""));
}

/* Every argument is checked before the first request: a usage error exits 2
 * and changes nothing; with nobody listening it never gets as far as trying. */
static void test_usage_errors_change_nothing(void **state)
{
    (void)state;
    assert_int_equal(bot("checker", "save --private " FIGHT_DATA_DIR "/attacks/thrust.json"), 0);
    long id = first_id(out, "saved ");
    assert_true(id > 0);
    static const char *const bad_args[] = {
        "save --update %ld " FIGHT_DATA_DIR "/attacks/thrust.json " FIGHT_DATA_DIR
        "/attacks/rising_cut.json",
        "save --update %ld --update %ld " FIGHT_DATA_DIR "/attacks/thrust.json",
        "save --shared --private --update %ld " FIGHT_DATA_DIR "/attacks/thrust.json",
        "save --update %ld",
        "save --update x%ld " FIGHT_DATA_DIR "/attacks/thrust.json",
        "save --frobnicate %ld " FIGHT_DATA_DIR "/attacks/thrust.json",
        "list --mine --shared %ld",
        "get %ld %ld",
        "register %ld",
    };
    const char *nowhere = "127.0.0.1:9";
    for (size_t i = 0; i < sizeof bad_args / sizeof bad_args[0]; i++) {
        char args[1024];
        snprintf(args, sizeof args, bad_args[i], id, id);
        if (bot_at(nowhere, "checker", args) != 2)
            fail_msg("fight-bot %s: exit status is not 2: %s", args, err);
        assert_null(strstr(err, "no fightd answered"));
        assert_int_equal(bot("checker", args), 2);
    }
    assert_non_null(strstr(err, "no arguments"));
    /* Attack id is untouched: still Thrust, still private. */
    assert_int_equal(bot("checker", "list --mine"), 0);
    char line[512];
    list_line(line, sizeof line, id, "thrust.json", "checker", "private");
    assert_string_equal(out, line);
}

/* Privacy changes only when asked: an update without --private or --shared
 * keeps what the attack has. */
static void test_update_keeps_privacy(void **state)
{
    (void)state;
    char args[1200], line[512];
    assert_int_equal(bot("keeper", "save --private " FIGHT_DATA_DIR "/attacks/rising_cut.json"), 0);
    long id = first_id(out, "saved ");
    saved_line(line, sizeof line, id, "rising_cut.json", "private");
    assert_string_equal(out, line);
    snprintf(args, sizeof args, "save --update %ld %s/attacks/rising_cut.json", id, FIGHT_DATA_DIR);
    assert_int_equal(bot("keeper", args), 0);
    assert_string_equal(out, line); /* still private */
    assert_int_equal(bot("tester two", "list --shared"), 0);
    /* Others do not see it: no line starts with its id (a bare "5\t" would
     * also match another attack's "15\t"). */
    snprintf(line, sizeof line, "\n%ld\t", id);
    assert_null(strstr(out, line));
    assert_int_not_equal(strncmp(out, line + 1, strlen(line + 1)), 0);
    snprintf(args, sizeof args, "save --shared --update %ld %s/attacks/rising_cut.json", id,
             FIGHT_DATA_DIR);
    assert_int_equal(bot("keeper", args), 0);
    assert_non_null(strstr(out, ": shared, "));
    snprintf(args, sizeof args, "save --update %ld %s/attacks/rising_cut.json", id, FIGHT_DATA_DIR);
    assert_int_equal(bot("keeper", args), 0);
    assert_non_null(strstr(out, ": shared, ")); /* kept again */
    assert_int_equal(bot("tester two", "list --shared"), 0);
    list_line(line, sizeof line, id, "rising_cut.json", "keeper", "shared");
    assert_non_null(strstr(out, line));
}

static void test_parallel_bots_keep_their_own_keys(void **state)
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

    /* The key files: one per name, private, in a private folder. */
    const char *home = getenv("XDG_CONFIG_HOME");
    char dir[600], file[900];
    snprintf(dir, sizeof dir, "%s/fight/keys", home);
    struct stat st;
    assert_int_equal(stat(dir, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0700);
    snprintf(file, sizeof file, "%s/swarm%%203.key", dir);
    assert_int_equal(stat(file, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);

    /* A key file that others can read is refused, with the fix in the message. */
    assert_int_equal(chmod(file, 0644), 0);
    assert_int_equal(bot("swarm 3", "list --mine"), 1);
    assert_non_null(strstr(err, "chmod 600"));
    assert_int_equal(chmod(file, 0600), 0);
    assert_int_equal(bot("swarm 3", "list --mine"), 0);
}

/* One key per name serves every address of the server: localhost and
 * 127.0.0.1 alike. */
static void test_any_address(void **state)
{
    (void)state;
    assert_int_equal(bot("roamer", "register"), 0);
    char at[64];
    snprintf(at, sizeof at, "%s:%d", harness_loopback_name(), server.port);
    assert_int_equal(bot_at(at, "roamer", "save " FIGHT_DATA_DIR "/attacks/thrust.json"), 0);
    assert_null(strstr(err, "registered"));
    assert_int_equal(bot("roamer", "list --mine"), 0);
    assert_non_null(strstr(out, "\tThrust\troamer\tshared\t"));
}

/* A name another key holds: the message says whether this machine has a key
 * for it, and a key made for the attempt is not left behind. */
static void test_name_taken(void **state)
{
    (void)state;
    assert_int_equal(bot("claimed", "register"), 0);
    const char *home = getenv("XDG_CONFIG_HOME");
    char keep[600], other[600], cmd[2048];
    snprintf(keep, sizeof keep, "%s", home);
    snprintf(other, sizeof other, "%s-elsewhere", home);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -m 700 '%s'", other, other);
    assert_int_equal(system(cmd), 0);
    setenv("XDG_CONFIG_HOME", other, 1);
    assert_int_equal(bot("claimed", "register"), 1);
    assert_non_null(strstr(err, "name_taken"));
    assert_non_null(strstr(err, "this machine holds no key for it"));
    char key[900];
    snprintf(key, sizeof key, "%s/fight/keys/claimed.key", other);
    struct stat st;
    assert_int_equal(stat(key, &st), -1); /* no key kept for a name not ours */
    assert_int_equal(bot("claimed", "save " FIGHT_DATA_DIR "/attacks/thrust.json"), 1);
    assert_non_null(strstr(err, "this machine holds no key for it"));
    /* With a key of its own for the name (not the registered one). */
    assert_int_equal(bot("elsewhere", "register"), 0);
    snprintf(cmd, sizeof cmd,
             "sed 's/^name elsewhere$/name claimed/' '%s/fight/keys/elsewhere.key' > '%s'", other,
             key);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(chmod(key, 0600), 0);
    assert_int_equal(bot("claimed", "list"), 1);
    assert_non_null(strstr(err, "registered with another key"));
    assert_int_equal(bot("claimed", "register"), 1);
    assert_non_null(strstr(err, "is not the one registered there"));
    assert_int_equal(stat(key, &st), 0); /* a key this machine had is never removed */
    setenv("XDG_CONFIG_HOME", keep, 1);
    /* A name that shows as another is refused, and leaves no key. */
    assert_int_equal(bot("\xE2\x80\xAE"
                         "evil",
                         "register"),
                     1);
    assert_non_null(strstr(err, "bidirectional"));
}

static void test_usage_and_unreachable_server(void **state)
{
    (void)state;
    char cmd[1024];
    /* Every command fight-bot --help lists (its table, client/bot/bot.h). */
    static char commands[32][TEST_COMMAND_NAME];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --help", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "register"));
    int n = test_help_commands(out, commands, 32);
    assert_true(n >= 6);
    for (int i = 0; i < n; i++) {
        snprintf(cmd, sizeof cmd, "%s/fight-bot %.31s --help", FIGHT_BIN_DIR, commands[i]);
        assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
        assert_non_null(strstr(out, "usage: fight-bot"));
    }
    snprintf(cmd, sizeof cmd, "%s/fight-bot dance", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 2);
    assert_int_equal(bot("x", "get 0"), 2);
    assert_int_equal(bot("x", "save"), 2);
    /* Nobody listening: a clear message within a few seconds. */
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server 127.0.0.1:9 --as x register", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    assert_non_null(strstr(err, "no fightd answered at 127.0.0.1:9"));
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    harness_private_config("bot");
    char db[512];
    /* Every player here registers from 127.0.0.1: more than one address may
     * in a row by default (fightd --limit register_burst). */
    static const char *const many[] = {"--limit", "register_burst=100", NULL};
    if (harness_start(&server, harness_db_path(db, sizeof db, "bot.db"), many))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_save_list_get_delete),
        cmocka_unit_test(test_usage_errors_change_nothing),
        cmocka_unit_test(test_update_keeps_privacy),
        cmocka_unit_test(test_parallel_bots_keep_their_own_keys),
        cmocka_unit_test(test_any_address),
        cmocka_unit_test(test_name_taken),
        cmocka_unit_test(test_usage_and_unreachable_server),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    if (harness_stop(&server) != 0)
        failed++;
    return failed;
}
