/* bot_replay: fight-bot's commands about stored and live matches: replay
 * (fetch a replay into a file), verify (re-simulate a file offline), matches
 * (the lists) and watch (spectate). */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include "base/file.h"
#include "base/mem.h"
#include "io/replay_text.h"
#include "base/text.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- replay ---- */

static int bot_run_replay(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    const char *out = cli_string(cli, "--out");
    if (cli->npos > 1)
        return cli_fail(cli, "unexpected \"%s\"", cli->pos[1]);
    if (cli->npos != 1 || !out)
        return cli_fail(cli, "MATCH_ID and --out FILE, please");
    int64_t id = bot_parse_number(cli->pos[0], "MATCH_ID", "a match id");
    if (id < 0)
        return 2;
    if (bot_login(bot, 0, NULL))
        return 1;
    BotWork *w;
    if (bot_work(bot, "replay", &w))
        return 1;
    Err e;
    uint8_t *blob = w->blob;
    Replay *r = &w->replay;
    size_t len = 0;
    if (cl_replay_fetch(&bot->net, id, blob, sizeof w->blob, &len, &e)) {
        fprintf(stderr, "fight-bot replay: %s\n", e.msg);
        return 1;
    }
    /* Checked before it is written: a file of this command always decodes. */
    if (replay_decode(blob, len, r, &e)) {
        fprintf(stderr, "fight-bot replay: match %lld's replay from %s does not decode: %s\n",
                (long long)id, bot->server, e.msg);
        return 1;
    }
    FILE *f = fopen(out, "wb");
    int ok = f && fwrite(blob, 1, len, f) == len;
    if (f && fclose(f) != 0)
        ok = 0;
    if (!ok) {
        fprintf(stderr, "fight-bot replay: cannot write %s\n", out);
        return 1;
    }
    printf("match %lld: %zu bytes written to %s (%u ticks, final hash %016llx)\n", (long long)id,
           len, out, r->ticks, (unsigned long long)r->final_hash);
    return 0;
}

static const CliOption bot_replay_options[] = {
    {"--out", CLI_PATH, "FILE", "where the replay goes", NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand bot_cmd_replay = {
    "replay", "fetch a stored match's replay into a file", "MATCH_ID --out FILE",
    "Fetches match MATCH_ID's replay (the blob of docs/replay.md, a chunk at a\n"
    "time), checks that it decodes and writes it to FILE:\n"
    "  match ID: BYTES bytes written to FILE (T ticks, final hash H)\n"
    "fight-bot verify FILE re-simulates it offline. Logs in as NAME (--as).\n",
    bot_replay_options, NULL, bot_run_replay};

/* ---- verify ---- */

static int bot_run_verify(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    if (cli->npos != 1 || cli->pos[0][0] == '-')
        return cli_fail(cli, "exactly one FILE, please");
    char **argv = cli->pos;
    size_t len = 0;
    Err e;
    char *blob = NULL;
    if (file_read(argv[0], REPLAY_MAX_BYTES, &blob, &len, &e)) {
        fprintf(stderr, "fight-bot verify: %s\n", e.msg);
        return 1;
    }
    BotWork *w;
    if (bot_work(bot, "verify", &w)) {
        mem_free(blob);
        return 1;
    }
    Replay *r = &w->replay;
    int rc = replay_decode((const uint8_t *)blob, len, r, &e);
    mem_free(blob);
    if (rc) {
        fprintf(stderr, "fight-bot verify: %s: %s\n", argv[0], e.msg);
        return 1;
    }
    ReplayCheck check;
    rc = replay_verify(r, &bot->rig, &check, &e);
    replay_print(stdout, argv[0], r, &check, rc, e.msg, NULL);
    return rc ? 1 : 0;
}

const CliCommand bot_cmd_verify = {
    "verify", "re-simulate a replay file offline", "FILE",
    "Decodes the replay in FILE (from fight-bot replay) and re-simulates it with\n"
    "this build's simulation, no server needed: prints each round's result, the\n"
    "match's and the final hash with its verdict (verified, MISMATCH and the\n"
    "first checkpoint that differs, not re-simulated: recorded under other\n"
    "rules, or INVALID: an attack in it breaks the rig's limits, named with the\n"
    "joint, the angle and the limit). Exit status 0 only when it verified.\n",
    NULL, NULL, bot_run_verify};

/* ---- matches ---- */

static int bot_print_match(const ProtoMatchInfo *m, void *ctx)
{
    (void)ctx;
    char when[32], result[200], a[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)],
        b[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)], shown[TEXT_ESCAPED_MAX(sizeof result)];
    cl_match_info_when(m, when, sizeof when);
    cl_match_info_result(m, result, sizeof result);
    printf("%llu\t%s\t%s\t%s\t%u\t%s\t%016llx\n", (unsigned long long)m->match_id,
           text_escaped(m->name[0], a, sizeof a), text_escaped(m->name[1], b, sizeof b),
           text_escaped(result, shown, sizeof shown), m->ticks, when,
           (unsigned long long)m->final_hash);
    return 0;
}

static int bot_run_matches(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected \"%s\"", cli->pos[0]);
    if (cli_flag(cli, "--recent") + cli_flag(cli, "--mine") + cli_flag(cli, "--live") > 1)
        return cli_fail(cli, "--recent, --mine and --live exclude each other");
    int which = cli_flag(cli, "--live")   ? PROTO_MATCHES_LIVE
                : cli_flag(cli, "--mine") ? PROTO_MATCHES_MINE
                                          : PROTO_MATCHES_RECENT;
    long limit = (long)cli_int(cli, "--limit"); /* 0: no limit */
    if (bot_login(bot, 0, NULL))
        return 1;
    Err e;
    if (cl_match_list_each(&bot->net, which, limit, bot_print_match, NULL, &e) < 0) {
        fprintf(stderr, "fight-bot matches: %s\n", e.msg);
        return 1;
    }
    return 0;
}

static const CliOption bot_matches_options[] = {
    {"--recent", CLI_FLAG, NULL, "every stored match (the default)", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--mine", CLI_FLAG, NULL, "the stored matches NAME (--as) fought in", NULL, 0, 0, NULL, 0, 0,
     NULL},
    {"--live", CLI_FLAG, NULL,
     "the matches being played now (fight-bot watch ID\n"
     "follows one)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--limit", CLI_INT, "N", "the newest N only", NULL, 1, 1000000000, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand bot_cmd_matches = {
    "matches", "list live matches, your matches or recent ones",
    "[--recent | --mine | --live] [--limit N]",
    "One tab-separated line per match, newest first:\n"
    "  ID FIGHTER_A FIGHTER_B RESULT TICKS STARTED FINAL_HASH\n"
    "RESULT is \"alice wins 2-1 (finished)\", \"a draw, 1-1 (finished)\", \"... (forfeit)\"\n"
    "or, for a match being played, \"live (N watching)\"; STARTED is UTC.\n",
    bot_matches_options, NULL, bot_run_matches};

/* ---- watch ---- */

static int bot_run_watch(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    if (cli->npos != 1)
        return cli_fail(cli, "exactly one MATCH_ID, please");
    int64_t id = bot_parse_number(cli->pos[0], "MATCH_ID", "a match id");
    if (id < 0)
        return 2;
    if (bot_login(bot, 0, NULL))
        return 1;
    ClNet *c = &bot->net;
    Err e;
    uint32_t req = cl_watch(c, id, &e);
    int rc = req ? CL_PENDING : ERR_STATE;
    while (rc == CL_PENDING && (rc = cl_reply(c, req, PROTO_OK, NULL, &e)) == CL_PENDING)
        cl_poll(c, 20, NULL);
    if (rc) {
        fprintf(stderr, "fight-bot watch: %s\n", e.msg);
        return 1;
    }
    const ClMatch *m = cl_match(c);
    int told = 0;
    while (m->phase == CL_MATCH_QUEUED || m->phase == CL_MATCH_LIVE) {
        if (cl_poll(c, 100, &e) < 0) {
            fprintf(stderr, "fight-bot watch: %s\n", e.msg);
            return 1;
        }
        if (m->phase == CL_MATCH_LIVE && !told) {
            char a[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)], b[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)];
            printf("watching match %lld: %s vs %s, from tick %u\n", (long long)id,
                   text_escaped(m->start.name[0], a, sizeof a),
                   text_escaped(m->start.name[1], b, sizeof b), m->start.tick);
            fflush(stdout);
            told = 1;
        }
    }
    if (m->phase == CL_MATCH_FAILED) {
        fprintf(stderr, "fight-bot watch: %s\n", m->bad_msg);
        return 1;
    }
    if (m->phase != CL_MATCH_OVER) {
        fprintf(stderr, "fight-bot watch: the match left without its end\n");
        return 1;
    }
    const ClSnapshot *last = cl_match_snapshot(c, 0);
    printf("match %lld: %s after %u ticks; final hash %016llx\n", (long long)id, m->end.text,
           m->end.ticks, (unsigned long long)m->end.final_hash);
    printf("saw %ld snapshots (every one checked), %ld came late, %ld failed the check; the last "
           "is of tick %u%s\n",
           m->snapshots, m->stale, m->bad, last ? last->tick : 0,
           last && last->tick == m->end.ticks && last->hash == m->end.final_hash
               ? ", its hash the final hash"
               : "");
    return m->bad ? 1 : 0;
}

const CliCommand bot_cmd_watch = {
    "watch", "spectate a live match to its end", "MATCH_ID",
    "Watches live match MATCH_ID (fight-bot matches --live lists them) through\n"
    "the snapshots the fighters get, checking each one against the match's\n"
    "setup and its hash, and prints the end:\n"
    "  watching match ID: A vs B, from tick T\n"
    "  match ID: RESULT after T ticks; final hash H\n"
    "  saw N snapshots (every one checked), ...\n"
    "Exit status 1 when a snapshot failed its check or the match was lost.\n",
    NULL, NULL, bot_run_watch};
