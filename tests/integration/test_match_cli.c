/* test_match_cli: fight-bot's match commands as a tester runs them, the
 * real program against the real fightd: --help for each, usage errors that
 * exit 2 before anything reaches the server, play against a server bot,
 * replay into a file and verify it offline (and a broken file refused),
 * matches and watch. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "harness.h"
#include "mem.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static Harness server;
static char out[1 << 16], err[1 << 14];

/* Runs fight-bot --server S --as NAME ARGS; returns the exit status. */
static int bot(const char *name, const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as '%s' %s", FIGHT_BIN_DIR, server.server,
             name, args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

static long connections(void)
{
    return test_count_lines(server.log, " connected");
}

static void test_help_and_usage(void **state)
{
    (void)state;
    static const char *const cmds[] = {"play",   "duel",    "swarm", "replay",
                                       "verify", "matches", "watch"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char args[64], want[64];
        snprintf(args, sizeof args, "%s --help", cmds[i]);
        assert_int_equal(bot("nobody", args), 0);
        snprintf(want, sizeof want, "usage: fight-bot %s", cmds[i]);
        if (!strstr(out, want))
            fail_msg("%s --help printed:\n%s", cmds[i], out);
    }
    assert_int_equal(bot("nobody", "--help"), 0);
    assert_non_null(strstr(out, "swarm"));
    /* Each of these is refused before the first request: no connection. */
    static const struct {
        const char *args, *says;
    } bad[] = {
        {"play", "--script FILE"},
        {"play --script counter --vs nobody", "--vs takes bot:NAME"},
        {"play --script counter --vs bot:berserk", "no stock bot \"berserk\""},
        {"play --script counter --matches 0", "--matches needs a whole number"},
        {"play --script counter --rounds 4", "--rounds needs a whole number in 1 .. 3"},
        {"play --script counter --round-seconds 100", "--round-seconds needs"},
        {"play --script /nonexistent/x.bot", "/nonexistent/x.bot"},
        {"play --script counter --script random", "--script is given more than 1 time"},
        {"play --script counter --report r.json", "unexpected \"--report\""},
        {"duel --script counter", "--script A --script B"},
        {"duel --script a --script b --script c", "more than 2 times"},
        {"swarm --script counter", "--bots N"},
        {"swarm --bots 3 --script counter", "an even number"},
        {"swarm --bots 4 --script counter --seconds 0", "--seconds needs"},
        {"replay 3", "MATCH_ID and --out FILE"},
        {"replay abc --out x.bin", "\"abc\" is not a match id"},
        {"verify", "exactly one FILE"},
        {"verify a b", "exactly one FILE"},
        {"matches --bogus", "unexpected \"--bogus\""},
        {"watch", "exactly one MATCH_ID"},
        {"watch 0", "\"0\" is not a match id"},
    };
    long before = connections();
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = bot("nobody", bad[i].args);
        if (rc != 2 || !strstr(err, bad[i].says))
            fail_msg("fight-bot %s: exit %d, said \"%s\" (wanted 2 and \"%s\")", bad[i].args, rc,
                     err, bad[i].says);
    }
    assert_int_equal(connections(), before);
}

static void test_play_replay_verify(void **state)
{
    (void)state;
    assert_int_equal(bot("cli player", "play --script " FIGHT_DATA_DIR "/bots/aggressive.bot --vs "
                                       "bot:defensive --rounds 1 --round-seconds 2 --matches 2"),
                     0);
    assert_non_null(strstr(err, "had no loadout: it fights with the stock attacks"));
    long id = 0;
    const char *line = strstr(out, "match ");
    assert_non_null(line);
    id = strtol(line + 6, NULL, 10);
    assert_true(id > 0);
    assert_non_null(strstr(out, ": cli player vs bot:defensive: "));
    assert_non_null(strstr(out, "; final hash "));
    assert_non_null(strstr(out, "; worst tick lateness "));
    assert_non_null(strstr(line + 1, "\nmatch ")); /* two matches, a line each */
    char hash[17] = "";
    const char *h = strstr(out, "final hash ");
    memcpy(hash, h + 11, 16);

    char path[512], args[1024];
    test_tmp_path(path, sizeof path, "cli.replay");
    snprintf(args, sizeof args, "replay %ld --out '%s'", id, path);
    assert_int_equal(bot("cli player", args), 0);
    assert_non_null(strstr(out, "bytes written to"));
    assert_non_null(strstr(out, hash));
    snprintf(args, sizeof args, "verify '%s'", path);
    assert_int_equal(bot("cli player", args), 0);
    assert_non_null(strstr(out, "round 1: "));
    char verified[48];
    snprintf(verified, sizeof verified, "final hash %s: verified", hash);
    if (!strstr(out, verified))
        fail_msg("verify said:\n%s", out);
    /* A file broken at its fifth byte: refused with its offset. */
    size_t len = 0;
    char *blob = test_file_text(path, &len);
    blob[4] ^= 0x40;
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(blob, 1, len, f), len);
    fclose(f);
    mem_free(blob);
    assert_int_equal(bot("cli player", args), 1);
    assert_non_null(strstr(err, "replay: offset 4"));
    assert_int_equal(bot("cli player", "verify /nonexistent/replay.bin"), 1);
    /* Lists and watch. */
    assert_int_equal(bot("cli player", "matches --mine --limit 1"), 0);
    char want[64];
    snprintf(want, sizeof want, "\tcli player\tbot:defensive\t");
    assert_non_null(strstr(out, want));
    assert_int_equal(bot("cli player", "matches --live"), 0);
    assert_int_equal(bot("cli player", "watch 99999"), 1);
    assert_non_null(strstr(err, "no live match 99999"));
    assert_int_equal(bot("cli player", "replay 99999 --out /dev/null"), 1);
    assert_non_null(strstr(err, "there is no match 99999"));
}

int main(void)
{
    harness_private_config("match_cli");
    char db[512];
    if (harness_start(&server, harness_db_path(db, sizeof db, "match_cli.db"), NULL))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_and_usage),
        cmocka_unit_test(test_play_replay_verify),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    harness_stop(&server);
    return failed;
}
