/* test_match_cli: fight-bot's match commands as a tester runs them, the
 * real program against the real fightd: --help for each, usage errors that
 * exit 2 before anything reaches the server, play against a server bot,
 * replay into a file and verify it offline (and a broken file refused),
 * matches and watch; a duel, its table and its --report JSON; and two
 * fight-bot processes playing each other with --vs player. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "harness.h"
#include "base/mem.h"
#include "sim/replay.h"

#include <cjson/cJSON.h>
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
    /* Every command fight-bot --help lists (its table, client/bot/bot.h). */
    static char cmds[32][TEST_COMMAND_NAME];
    assert_int_equal(bot("nobody", "--help"), 0);
    int n = test_help_commands(out, cmds, 32);
    assert_true(n >= 7);
    for (int i = 0; i < n; i++) {
        char args[64], want[64];
        snprintf(args, sizeof args, "%.31s --help", cmds[i]);
        assert_int_equal(bot("nobody", args), 0);
        snprintf(want, sizeof want, "usage: fight-bot %.31s", cmds[i]);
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
        {"play --script counter --report r.json", "unknown option \"--report\""},
        {"duel --script counter", "--script A --script B"},
        {"duel --script a --script b --script c", "more than 2 times"},
        {"swarm --script counter", "--bots N"},
        {"swarm --bots 3 --script counter", "an even number"},
        {"swarm --bots 4 --script counter --seconds 0", "--seconds needs"},
        {"replay 3", "MATCH_ID and --out FILE"},
        {"replay abc --out x.bin", "\"abc\" is not a match id"},
        {"verify", "exactly one FILE"},
        {"verify a b", "exactly one FILE"},
        {"matches --bogus", "unknown option \"--bogus\""},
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
    /* An attack in it moved past the rig's limits: the replay is invalid (the
     * attack, the joint, the angle and the limit named), not a mismatch. */
    size_t len = 0;
    char *blob = test_file_text(path, &len);
    static Replay r;
    static uint8_t bent[REPLAY_MAX_BYTES];
    size_t bent_len = 0;
    Err e;
    if (replay_decode((const uint8_t *)blob, len, &r, &e))
        fail_msg("%s", e.msg);
    r.loadout[0].attack[0].end.deg[ARM_LOWER].x = 170.0f;
    if (replay_encode(&r, bent, sizeof bent, &bent_len, &e))
        fail_msg("%s", e.msg);
    char bent_path[512], bent_args[1024];
    test_tmp_path(bent_path, sizeof bent_path, "cli-bent.replay");
    FILE *bf = fopen(bent_path, "wb");
    assert_non_null(bf);
    assert_int_equal(fwrite(bent, 1, bent_len, bf), bent_len);
    fclose(bf);
    snprintf(bent_args, sizeof bent_args, "verify '%s'", bent_path);
    assert_int_equal(bot("cli player", bent_args), 1);
    if (!strstr(out, ": INVALID: replay is invalid: fighter 0 slot 1 (") ||
        !strstr(out, "): end.lower_arm.x = 170 is outside [0, 150]") || strstr(out, "MISMATCH"))
        fail_msg("verify of a replay outside the rig's limits said:\n%s", out);
    /* A file broken at its fifth byte: refused with its offset. */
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

/* ---- duel ---- */

/* The two numbers of the duel table's row named row ("wins", "hits"). */
static void table_row(const char *row, int got[2])
{
    char head[40];
    snprintf(head, sizeof head, "\n%s ", row);
    const char *at = strstr(out, head);
    if (!at || sscanf(at + strlen(head), "%d %d", &got[0], &got[1]) != 2)
        fail_msg("the duel's table has no row \"%s\":\n%s", row, out);
}

static const cJSON *json_at(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!v)
        fail_msg("the duel's report has no \"%s\"", key);
    return v;
}

static int json_int(const cJSON *o, const char *key)
{
    const cJSON *v = json_at(o, key);
    assert_true(cJSON_IsNumber(v));
    return v->valueint;
}

static const char *json_text(const cJSON *o, const char *key)
{
    const cJSON *v = json_at(o, key);
    assert_true(cJSON_IsString(v));
    return v->valuestring;
}

#define DUEL_MATCHES 2

static void test_duel(void **state)
{
    (void)state;
    char report[512], args[1024];
    test_tmp_path(report, sizeof report, "duel.json");
    remove(report);
    snprintf(args, sizeof args,
             "duel --script aggressive --script " FIGHT_DATA_DIR "/bots/counter.bot --matches %d "
             "--rounds 1 --round-seconds 2 --report '%s'",
             DUEL_MATCHES, report);
    int rc = bot("dueler", args);
    if (rc != 0)
        fail_msg("fight-bot duel: exit %d\n%s%s", rc, out, err);
    assert_non_null(
        strstr(out, "duel: aggressive (dueler-a) vs counter.bot (dueler-b), 2 matches\n"));
    assert_non_null(strstr(out, "replays: 2 verified, 0 mismatched\n"));
    assert_non_null(strstr(out, "\nmatch  id       winner             rounds  ticks   final hash"));

    size_t len = 0;
    char *text = test_file_text(report, &len);
    cJSON *root = cJSON_Parse(text);
    mem_free(text);
    if (!root)
        fail_msg("the duel's report %s is not JSON", report);
    const cJSON *scripts = json_at(root, "scripts"), *players = json_at(root, "players");
    assert_int_equal(cJSON_GetArraySize(scripts), 2);
    assert_string_equal(cJSON_GetArrayItem(scripts, 0)->valuestring, "aggressive");
    assert_string_equal(cJSON_GetArrayItem(scripts, 1)->valuestring, "counter.bot");
    assert_string_equal(cJSON_GetArrayItem(players, 0)->valuestring, "dueler-a");
    assert_string_equal(cJSON_GetArrayItem(players, 1)->valuestring, "dueler-b");
    const cJSON *tot = json_at(root, "totals");
    assert_int_equal(json_int(tot, "matches"), DUEL_MATCHES);
    assert_int_equal(json_int(tot, "verified"), DUEL_MATCHES);
    assert_int_equal(json_int(tot, "mismatched"), 0);
    const cJSON *side[2] = {json_at(tot, "a"), json_at(tot, "b")};
    /* The table says what the report says. */
    static const char *const rows[] = {"wins", "rounds won", "hits", "parries", "clashes"};
    static const char *const keys[] = {"wins", "rounds", "hits", "parries", "clashes"};
    for (int k = 0; k < 5; k++) {
        int row[2];
        table_row(rows[k], row);
        for (int s = 0; s < 2; s++)
            if (row[s] != json_int(side[s], keys[k]))
                fail_msg("the table's %s is %d for %s, the report's %d", rows[k], row[s],
                         s ? "b" : "a", json_int(side[s], keys[k]));
    }
    const char *dph = strstr(out, "\ndamage per hit ");
    double per_hit[2];
    assert_true(dph && sscanf(dph + 16, "%lf %lf", &per_hit[0], &per_hit[1]) == 2);
    for (int s = 0; s < 2; s++) {
        int hits = json_int(side[s], "hits"), damage = json_int(side[s], "damage");
        double want = hits ? (double)damage / hits : 0.0;
        assert_true(json_at(side[s], "damage_per_hit")->valuedouble == want);
        assert_true(per_hit[s] > want - 0.051 && per_hit[s] < want + 0.051); /* "%.1f" */
    }
    int draws = json_int(tot, "draws");
    assert_int_equal(json_int(side[0], "wins") + json_int(side[1], "wins") + draws, DUEL_MATCHES);
    /* Each match: finished, verified, as its line said, and stored so. */
    const cJSON *list = json_at(root, "matches");
    assert_int_equal(cJSON_GetArraySize(list), DUEL_MATCHES);
    int wins[2] = {0, 0}, drawn = 0;
    long ticks = 0, ids[DUEL_MATCHES];
    for (int i = 0; i < DUEL_MATCHES; i++) {
        const cJSON *m = cJSON_GetArrayItem(list, i);
        ids[i] = json_int(m, "id");
        assert_true(ids[i] > 0);
        assert_true(i == 0 || ids[i] != ids[0]);
        assert_string_equal(json_text(m, "outcome"), "finished");
        assert_true(cJSON_IsTrue(json_at(m, "verified")));
        int t = json_int(m, "ticks");
        assert_true(t > 0 && t <= 2 * RULES_TICK_HZ);
        ticks += t;
        const char *winner = json_text(m, "winner"), *hash = json_text(m, "final_hash");
        assert_int_equal(strlen(hash), 16);
        if (strcmp(winner, "draw") == 0)
            drawn++;
        else if (strcmp(winner, "a") == 0 || strcmp(winner, "b") == 0)
            wins[winner[0] - 'a']++;
        else
            fail_msg("match %ld's winner is \"%s\"", ids[i], winner);
        char line[96], row[96];
        snprintf(line, sizeof line, "match %ld: ", ids[i]);
        const char *at = strstr(out, line);
        assert_non_null(at);
        snprintf(line, sizeof line, "; final hash %s; ", hash);
        const char *eol = strchr(at, '\n'), *h = strstr(at, line);
        assert_true(h && h < eol);
        snprintf(row, sizeof row, "\n%-6d %-8ld ", i + 1, ids[i]);
        at = strstr(out, row);
        assert_non_null(at);
        eol = strchr(at + 1, '\n');
        snprintf(line, sizeof line, " %s  verified", hash);
        h = strstr(at, line);
        assert_true(h && h < eol);
    }
    assert_int_equal(wins[0], json_int(side[0], "wins"));
    assert_int_equal(wins[1], json_int(side[1], "wins"));
    assert_int_equal(drawn, draws);
    assert_true(json_at(tot, "average_ticks")->valuedouble == (double)ticks / DUEL_MATCHES);
    cJSON_Delete(root);
    /* The server stored both, under the duel's players. */
    assert_int_equal(bot("dueler-a", "matches --mine --limit 2"), 0);
    for (int i = 0; i < DUEL_MATCHES; i++) {
        char want[64];
        snprintf(want, sizeof want, "%ld\tdueler-", ids[i]);
        if (!strstr(out, want))
            fail_msg("matches --mine does not list match %ld:\n%s", ids[i], out);
    }
}

/* ---- play --vs player ---- */

/* "match ID: ... final hash H; ..." of a play's output: the id, and H. */
static long play_line(const char *text, char hash[17])
{
    const char *line = strstr(text, "match ");
    if (!line)
        fail_msg("fight-bot play printed no match:\n%s", text);
    long id = strtol(line + 6, NULL, 10);
    const char *h = strstr(line, "final hash ");
    assert_non_null(h);
    memcpy(hash, h + 11, 16);
    hash[16] = '\0';
    assert_null(strstr(line + 1, "\nmatch ")); /* --matches 1: one line */
    return id;
}

static void test_play_vs_player(void **state)
{
    (void)state;
    char one[512], two[512], cmd[4096];
    test_tmp_path(one, sizeof one, "pvp-one.out");
    test_tmp_path(two, sizeof two, "pvp-two.out");
    /* Two processes at once, queued with the same rules: each other's match. */
    snprintf(cmd, sizeof cmd,
             "B='%s/fight-bot --server %s'; "
             "$B --as 'pvp one' play --script aggressive --vs player --rounds 1 "
             "--round-seconds 3 >'%s' 2>&1 & one=$!; "
             "$B --as 'pvp two' play --script defensive --vs player --rounds 1 "
             "--round-seconds 3 >'%s' 2>&1; two=$?; wait $one; echo \"$? $two\"",
             FIGHT_BIN_DIR, server.server, one, two);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    int rc[2] = {-1, -1};
    assert_int_equal(sscanf(out, "%d %d", &rc[0], &rc[1]), 2);
    char *said[2] = {test_file_text(one, NULL), test_file_text(two, NULL)};
    if (rc[0] != 0 || rc[1] != 0)
        fail_msg("play --vs player: exit %d and %d\n%s\n%s", rc[0], rc[1], said[0], said[1]);
    char hash[2][17];
    long id[2] = {play_line(said[0], hash[0]), play_line(said[1], hash[1])};
    assert_true(id[0] > 0);
    assert_int_equal(id[0], id[1]);
    assert_string_equal(hash[0], hash[1]);
    for (int k = 0; k < 2; k++)
        if (!strstr(said[k], ": pvp one vs pvp two: ") &&
            !strstr(said[k], ": pvp two vs pvp one: "))
            fail_msg("play --vs player printed:\n%s", said[k]);
    mem_free(said[0]);
    mem_free(said[1]);
    /* Stored as a finished match with that hash. */
    assert_int_equal(bot("pvp one", "matches --mine --limit 1"), 0);
    char want[64];
    snprintf(want, sizeof want, "%ld\tpvp ", id[0]);
    assert_non_null(strstr(out, want));
    assert_non_null(strstr(out, "(finished)"));
    assert_non_null(strstr(out, hash[0]));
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
        cmocka_unit_test(test_duel),
        cmocka_unit_test(test_play_vs_player),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    harness_stop(&server);
    return failed;
}
