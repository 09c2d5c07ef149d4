/* bot_match: fight-bot's match commands: play (one scripted fighter), duel
 * (two through the server, with a summary and every replay verified) and
 * swarm (many, the load test). Each checks all of its arguments first (see
 * bot.h). */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include "base/mem.h"
#include "io/replay_text.h"
#include "io/stock.h"
#include "base/text.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BOT_SLICE_MS 16 /* a fighter is looked at least this often: about a tick */

/* What every match command reads first: no positional arguments, the n
 * --script values compiled into prog[0 .. n) (script[] their names), and
 * the queue request's rules in q (rounds and round_seconds as given, else
 * these defaults: 0, the server's). 0, or 2 after saying what is wrong. */
static int bot_match_args(const Cli *cli, int n, ScriptProgram *prog, const char *script[2],
                          int rounds, int round_seconds, ProtoQueue *q)
{
    memset(q, 0, sizeof *q);
    q->rounds_to_win = (uint8_t)rounds;
    q->round_seconds = (uint8_t)round_seconds;
    bot_rules_read(cli, q);
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected \"%s\"", cli->pos[0]);
    const CliValue *v = cli_value(cli, "--script");
    if (v->count != n)
        return cli_fail(cli, "%s, please", n == 1 ? "--script FILE" : "--script A --script B");
    for (int k = 0; k < n; k++) {
        Err e;
        script[k] = v->text[k];
        if (bot_load_script(script[k], &prog[k], &e)) {
            fprintf(stderr, "fight-bot: %s\n", e.msg);
            return 2;
        }
    }
    return 0;
}

/* The name of the script as the summaries show it: the file's base name. */
static const char *bot_script_label(const char *arg)
{
    const char *slash = strrchr(arg, '/');
    return slash ? slash + 1 : arg;
}

/* "NAME-suffix", cut to fit a player name. */
static void bot_player_name(char *out, const char *base, const char *suffix)
{
    size_t keep = PROTO_MAX_NAME - strlen(suffix) - 1;
    snprintf(out, PROTO_MAX_NAME + 1, "%.*s-%s", (int)keep, base, suffix);
}

/* Prints one match's end as a line. */
static void bot_print_end(const ProtoMatchStart *s, const ProtoMatchEnd *end)
{
    char a[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)], b[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)];
    printf("match %llu: %s vs %s: %s after %u ticks (%.1f s); final hash %016llx; worst tick "
           "lateness %u us%s\n",
           (unsigned long long)end->match_id, text_escaped(s->name[0], a, sizeof a),
           text_escaped(s->name[1], b, sizeof b), end->text, end->ticks,
           (double)end->ticks / RULES_TICK_HZ, (unsigned long long)end->final_hash,
           end->worst_late_us, end->stored ? "" : "; NOT STORED");
    fflush(stdout);
}

/* ---- play ---- */

static int bot_run_play(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    BotWork *w;
    if (bot_work(bot, "play", &w))
        return 1;
    ScriptProgram *prog = &w->prog[0];
    const char *script[2] = {NULL, NULL};
    ProtoQueue q;
    if (bot_match_args(cli, 1, prog, script, 0, 0, &q))
        return 2;
    const char *vs = cli_string(cli, "--vs");
    long matches = (long)cli_int(cli, "--matches");
    if (strcmp(vs, "player") == 0) {
        q.mode = PROTO_QUEUE_PLAYER;
    } else if (strncmp(vs, "bot:", 4) == 0 && stock_bot_source(vs + 4, NULL)) {
        /* The server's bots are the stock scripts this fight-bot has too. */
        q.mode = PROTO_QUEUE_BOT;
        snprintf(q.bot, sizeof q.bot, "%.*s", (int)strcspn(vs + 4, "."), vs + 4);
    } else if (strncmp(vs, "bot:", 4) == 0) {
        char names[256];
        stock_bot_names(names, sizeof names);
        return cli_fail(cli, "--vs %s: there is no stock bot \"%s\" (the stock bots: %s)", vs,
                        vs + 4, names);
    } else {
        return cli_fail(cli, "--vs takes bot:NAME (a stock script) or player, not \"%s\"", vs);
    }
    Err e;
    BotFighter *f = &w->fighter[0];
    int gave = 0;
    if (bot_fighter_open(f, bot->server, NULL, bot->name, prog, &q, &gave, &e)) {
        fprintf(stderr, "fight-bot play: %s\n", e.msg);
        return 1;
    }
    if (gave)
        fprintf(stderr, "fight-bot: \"%s\" had no loadout: it fights with the stock attacks\n",
                bot->name);
    int status = 0;
    BotFighter *one = f;
    for (long n = 0; n < matches; n++) {
        if (bot_fighter_queue(f, &e)) {
            fprintf(stderr, "fight-bot play: %s\n", e.msg);
            status = 1;
            break;
        }
        int r = 0;
        while ((r = bot_fighter_step(f)) == 0)
            bot_fighters_wait(&one, 1, BOT_SLICE_MS, NULL);
        if (r < 0) {
            fprintf(stderr, "fight-bot play: %s\n", f->error);
            status = 1;
            break;
        }
        bot_print_end(&f->start, &f->end);
        if (f->end.result.outcome != PROTO_OUTCOME_FINISHED || !f->end.stored)
            status = 1;
    }
    bot_fighter_close(f);
    return status;
}

static const CliOption bot_play_options[] = {
    {"--script", CLI_PATH, "FILE", "the bot script (a file, or a stock script's name)", NULL, 0, 0,
     NULL, 0, 0, NULL},
    {"--vs", CLI_STRING, "bot:NAME|player",
     "bot:NAME: against a server bot running the stock\n"
     "script NAME; player: against the next player who\n"
     "queues with the same rules",
     "bot:counter", 0, 0, NULL, 0, 0, NULL},
    {"--matches", CLI_INT, "N", "one after the other", "1", 1, 100000, NULL, 0, 0, NULL},
    BOT_RULES_OPTIONS,
    CLI_END,
};

const CliCommand bot_cmd_play = {
    "play", "fight matches with a bot script, as a real client",
    "--script FILE [--vs bot:NAME | --vs player] [--matches N]\n"
    " [--rounds N] [--round-seconds S]",
    "Fights N matches (default 1) as NAME (--as; registered on first use), the\n"
    "script (docs/bots.md) deciding every tick's input from the snapshots the\n"
    "server sends, through the same client library the game uses. FILE may also\n"
    "be a stock script's name (aggressive, chain_heavy, counter, defensive,\n"
    "random). A player without a loadout gets the stock attacks saved and put in\n"
    "it first. One line per match:\n"
    "  match ID: A vs B: RESULT after T ticks (S s); final hash H; worst tick lateness L us\n",
    bot_play_options,
    "Exit status 0 when every match was played to its end and stored, 1 when one\n"
    "was forfeited, unfinished or lost, 2 for bad usage.\n",
    bot_run_play};

/* ---- duel ---- */

typedef struct BotDuelMatch {
    int64_t id;
    int side_a; /* the side script A fought on */
    ProtoMatchEnd end;
    BotChecked check;
} BotDuelMatch;

/* Totals per script (0: A, 1: B) over the verified matches. */
typedef struct BotDuelTotals {
    int wins[2], draws, rounds[2], hits[2], parries[2], clashes[2], damage[2];
    long ticks;
    int verified, mismatched, unfinished;
} BotDuelTotals;

static void bot_duel_totals(const BotDuelMatch *m, int n, BotDuelTotals *t)
{
    memset(t, 0, sizeof *t);
    for (int i = 0; i < n; i++) {
        const BotChecked *c = &m[i].check;
        if (m[i].end.result.outcome != PROTO_OUTCOME_FINISHED)
            t->unfinished++;
        if (c->rc) {
            t->mismatched++;
            continue;
        }
        t->verified++;
        for (int s = 0; s < 2; s++) {
            int side = s == 0 ? m[i].side_a : 1 - m[i].side_a;
            t->rounds[s] += c->rounds_won[side];
            t->hits[s] += c->hits[side];
            t->parries[s] += c->parries[side];
            t->clashes[s] += c->clashes[side];
            t->damage[s] += c->damage[side];
            t->wins[s] += c->winner == side;
        }
        t->draws += c->winner < 0;
        t->ticks += c->ticks;
    }
}

static int bot_duel_report(const char *path, const char *const label[2],
                           const char *const player[2], const BotDuelMatch *m, int n,
                           const BotDuelTotals *t)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *scripts = cJSON_AddArrayToObject(root, "scripts");
    cJSON *players = cJSON_AddArrayToObject(root, "players");
    for (int s = 0; s < 2; s++) {
        cJSON_AddItemToArray(scripts, cJSON_CreateString(label[s]));
        cJSON_AddItemToArray(players, cJSON_CreateString(player[s]));
    }
    cJSON *tot = cJSON_AddObjectToObject(root, "totals");
    cJSON_AddNumberToObject(tot, "matches", n);
    cJSON_AddNumberToObject(tot, "verified", t->verified);
    cJSON_AddNumberToObject(tot, "mismatched", t->mismatched);
    cJSON_AddNumberToObject(tot, "draws", t->draws);
    cJSON_AddNumberToObject(tot, "average_ticks", t->verified ? (double)t->ticks / t->verified : 0);
    static const char *const keys[2] = {"a", "b"};
    for (int s = 0; s < 2; s++) {
        cJSON *side = cJSON_AddObjectToObject(tot, keys[s]);
        cJSON_AddNumberToObject(side, "wins", t->wins[s]);
        cJSON_AddNumberToObject(side, "rounds", t->rounds[s]);
        cJSON_AddNumberToObject(side, "hits", t->hits[s]);
        cJSON_AddNumberToObject(side, "parries", t->parries[s]);
        cJSON_AddNumberToObject(side, "clashes", t->clashes[s]);
        cJSON_AddNumberToObject(side, "damage", t->damage[s]);
        cJSON_AddNumberToObject(side, "damage_per_hit",
                                t->hits[s] ? (double)t->damage[s] / t->hits[s] : 0);
    }
    cJSON *list = cJSON_AddArrayToObject(root, "matches");
    for (int i = 0; i < n; i++) {
        cJSON *o = cJSON_CreateObject();
        char hash[20];
        snprintf(hash, sizeof hash, "%016llx", (unsigned long long)m[i].end.final_hash);
        cJSON_AddNumberToObject(o, "id", (double)m[i].id);
        cJSON_AddNumberToObject(o, "side_of_a", m[i].side_a);
        int w = m[i].end.result.winner;
        cJSON_AddStringToObject(o, "winner", w < 0 ? "draw" : keys[w == m[i].side_a ? 0 : 1]);
        cJSON_AddStringToObject(o, "outcome", replay_outcome_name(m[i].end.result.outcome));
        cJSON_AddNumberToObject(o, "ticks", m[i].end.ticks);
        cJSON_AddStringToObject(o, "final_hash", hash);
        cJSON_AddNumberToObject(o, "worst_late_us", m[i].end.worst_late_us);
        cJSON_AddBoolToObject(o, "verified", m[i].check.rc == 0);
        if (m[i].check.rc)
            cJSON_AddStringToObject(o, "mismatch", m[i].check.why);
        cJSON_AddItemToArray(list, o);
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    FILE *f = text ? fopen(path, "w") : NULL;
    int ok = f && fputs(text, f) >= 0 && fputc('\n', f) != EOF;
    if (f && fclose(f) != 0)
        ok = 0;
    cJSON_free(text);
    if (!ok) {
        fprintf(stderr, "fight-bot duel: cannot write the report %s: %s\n", path, strerror(errno));
        return 1;
    }
    return 0;
}

static void bot_duel_print(const char *const label[2], const BotDuelMatch *m, int n,
                           const BotDuelTotals *t)
{
    printf("%-16s %16s %16s\n", "", label[0], label[1]);
    printf("%-16s %16d %16d\n", "wins", t->wins[0], t->wins[1]);
    printf("%-16s %16d %16d\n", "rounds won", t->rounds[0], t->rounds[1]);
    printf("%-16s %16d %16d\n", "hits", t->hits[0], t->hits[1]);
    printf("%-16s %16d %16d\n", "parries", t->parries[0], t->parries[1]);
    printf("%-16s %16d %16d\n", "clashes", t->clashes[0], t->clashes[1]);
    printf("%-16s %16.1f %16.1f\n", "damage per hit",
           t->hits[0] ? (double)t->damage[0] / t->hits[0] : 0.0,
           t->hits[1] ? (double)t->damage[1] / t->hits[1] : 0.0);
    double avg = t->verified ? (double)t->ticks / t->verified : 0.0;
    printf("draws %d; average match length %.0f ticks (%.1f s)\n", t->draws, avg,
           avg / RULES_TICK_HZ);
    printf("%-6s %-8s %-18s %-7s %-7s %-17s %s\n", "match", "id", "winner", "rounds", "ticks",
           "final hash", "replay");
    for (int i = 0; i < n; i++) {
        const ProtoResult *r = &m[i].end.result;
        int a = m[i].side_a;
        const char *winner = r->winner < 0 ? "draw" : label[r->winner == a ? 0 : 1];
        char rounds[16];
        snprintf(rounds, sizeof rounds, "%u-%u", r->rounds_won[a], r->rounds_won[1 - a]);
        printf("%-6d %-8llu %-18s %-7s %-7u %016llx  %s\n", i + 1, (unsigned long long)m[i].id,
               winner, rounds, m[i].end.ticks, (unsigned long long)m[i].end.final_hash,
               replay_verdict(m[i].check.rc));
        if (m[i].check.rc)
            printf("       %s\n", m[i].check.why);
    }
    printf("replays: %d verified, %d mismatched\n", t->verified, t->mismatched);
}

static int bot_run_duel(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    BotWork *w;
    if (bot_work(bot, "duel", &w))
        return 1;
    ScriptProgram *prog = w->prog;
    const char *script[2] = {NULL, NULL};
    ProtoQueue q;
    if (bot_match_args(cli, 2, prog, script, 0, 0, &q))
        return 2;
    const char *report = cli_string(cli, "--report");
    long matches = (long)cli_int(cli, "--matches");
    q.mode = PROTO_QUEUE_PLAYER;
    Err e;
    char names[2][PROTO_MAX_NAME + 1];
    bot_player_name(names[0], bot->name, "a");
    bot_player_name(names[1], bot->name, "b");
    const char *label[2] = {bot_script_label(script[0]), bot_script_label(script[1])};
    char alabel[40], blabel[40];
    if (strcmp(label[0], label[1]) == 0) { /* the same script on both sides */
        snprintf(alabel, sizeof alabel, "A: %s", label[0]);
        snprintf(blabel, sizeof blabel, "B: %s", label[1]);
        label[0] = alabel;
        label[1] = blabel;
    }
    const char *players[2] = {names[0], names[1]};
    BotFighter *f = w->fighter;
    BotFighter *const first[1] = {&f[0]};
    for (int s = 0; s < 2; s++)
        if (bot_fighter_open_beside(&f[s], first, s, bot->server, NULL, names[s], &prog[s], &q,
                                    NULL, &e)) {
            fprintf(stderr, "fight-bot duel: %s: %s\n", names[s], e.msg);
            if (s)
                bot_fighter_close(&f[0]);
            return 1;
        }
    BotDuelMatch *m = mem_calloc((size_t)matches, sizeof *m);
    if (!m) {
        fprintf(stderr, "fight-bot duel: out of memory\n");
        return 1;
    }
    BotFighter *both[2] = {&f[0], &f[1]};
    int status = 0, n = 0;
    for (; n < matches; n++) {
        int done[2] = {0, 0};
        for (int s = 0; s < 2 && !status; s++)
            if (bot_fighter_queue(&f[s], &e)) {
                fprintf(stderr, "fight-bot duel: %s: %s\n", names[s], e.msg);
                status = 1;
            }
        while (!status && !(done[0] && done[1])) {
            bot_fighters_wait(both, 2, BOT_SLICE_MS, NULL);
            for (int s = 0; s < 2; s++) {
                if (done[s])
                    continue;
                int r = bot_fighter_step(&f[s]);
                if (r < 0) {
                    fprintf(stderr, "fight-bot duel: %s: %s\n", names[s], f[s].error);
                    status = 1;
                }
                done[s] = r == 1;
            }
        }
        if (status)
            break;
        if (f[0].end.match_id != f[1].end.match_id) {
            fprintf(stderr,
                    "fight-bot duel: %s and %s were paired with others (matches %llu and %llu): "
                    "another player queued with the same rules\n",
                    names[0], names[1], (unsigned long long)f[0].end.match_id,
                    (unsigned long long)f[1].end.match_id);
            status = 1;
            break;
        }
        m[n].id = (int64_t)f[0].end.match_id;
        m[n].side_a = f[0].start.side;
        m[n].end = f[0].end;
        bot_print_end(&f[0].start, &f[0].end);
    }
    /* Every stored replay fetched, re-simulated and compared. */
    for (int i = 0; i < n; i++)
        if (bot_check_match(&f[0].net, &bot->rig, m[i].id, m[i].end.final_hash, &m[i].check))
            status = 1;
    BotDuelTotals t;
    bot_duel_totals(m, n, &t);
    if (t.unfinished)
        status = 1;
    printf("duel: %s (%s) vs %s (%s), %d match%s\n", label[0], names[0], label[1], names[1], n,
           n == 1 ? "" : "es");
    bot_duel_print(label, m, n, &t);
    if (report && bot_duel_report(report, label, players, m, n, &t))
        status = 1;
    mem_free(m);
    bot_fighter_close(&f[0]);
    bot_fighter_close(&f[1]);
    return status;
}

static const CliOption bot_duel_options[] = {
    {"--script", CLI_PATH, "FILE", "twice: script A, then script B", NULL, 0, 0, NULL, 2, 0, NULL},
    {"--matches", CLI_INT, "N", "one after the other", "1", 1, 100000, NULL, 0, 0, NULL},
    {"--report", CLI_PATH, "FILE.json",
     "the same summary as JSON (scripts, players, totals\n"
     "per script a and b, and every match)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    BOT_RULES_OPTIONS,
    CLI_END,
};

const CliCommand bot_cmd_duel = {
    "duel", "two scripts fight N matches through the server; every replay verified",
    "--script A --script B [--matches N] [--report FILE.json]\n"
    " [--rounds N] [--round-seconds S]",
    "Two real clients, NAME-a running script A and NAME-b running script B\n"
    "(NAME from --as; each registered on first use and given the stock attacks\n"
    "if it has no loadout), queue against each other and fight N matches (default\n"
    "1) through the server. A script may be a stock script's name. Then every\n"
    "match's stored replay is fetched, re-simulated and compared with the final\n"
    "hash its end announced, and a summary is printed: wins per script, rounds,\n"
    "hits, parries, clashes, average damage per hit, draws, the average match\n"
    "length, and each match's id, winner, rounds, length and final hash.\n",
    bot_duel_options,
    "Exit status 0 when every match was played to its end and every replay\n"
    "verified; 1 otherwise (a mismatch, a forfeit, a lost connection); 2 for bad\n"
    "usage.\n",
    bot_run_duel};

/* ---- swarm ---- */

#define BOT_SWARM_PER_ADDRESS 8 /* bots from one loopback address (fightd allows 16) */

/* Is the server on this machine's loopback (127.0.0.0/8)? */
static int bot_loopback(const char *server)
{
    char host[CL_SERVER_MAX + 1];
    uint16_t port;
    if (cl_parse_server(server, host, sizeof host, &port, NULL))
        return 0;
    ENetAddress a;
    if (enet_initialize() != 0)
        return 0;
    int rc = enet_address_set_host(&a, host);
    enet_deinitialize();
    return rc == 0 && (a.host & 0xFFu) == 127u; /* network order: the first byte */
}

static int bot_cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* What went wrong with a bot that could not start, and what to do. */
static void bot_swarm_advice(const char *name, int index, int total, const char *why)
{
    fprintf(stderr, "fight-bot swarm: bot %d of %d (%s) could not start: %s\n", index + 1, total,
            name, why);
    if (strstr(why, "registrations"))
        fprintf(stderr,
                "fight-bot swarm: fightd's registration limits stop this many new players at "
                "once: run the swarm again later (the bots registered so far keep their keys "
                "and only log in), or start fightd with --limit register_burst=1000 --limit "
                "register_global_per_min=1000\n");
    else if (strstr(why, "no fightd answered") || strstr(why, "closed the connection"))
        fprintf(stderr,
                "fight-bot swarm: fightd admits per_address (default 16) connections from one "
                "address and peers (default 128) in all: start it with --limit per_address=N "
                "and --limit peers=N for a swarm this large\n");
}

/* One swarm: its bots and what their match ends reported (fighter 0's). */
typedef struct BotSwarm {
    int n;
    BotFighter *f;
    BotFighter **all; /* &f[i], for the waits */
    int *ready;
    long cap_ends, ends, started, finished, dropped;
    uint32_t *late;
    int64_t *ids;
    uint64_t *hashes;
    int active; /* bots not done yet */
    int status;
} BotSwarm;

static void bot_swarm_free(BotSwarm *s)
{
    mem_free(s->f);
    mem_free(s->all);
    mem_free(s->ready);
    mem_free(s->late);
    mem_free(s->ids);
    mem_free(s->hashes);
}

/* n bots playing for seconds: room for every match end they may report. */
static int bot_swarm_alloc(BotSwarm *s, int n, long seconds)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    s->f = mem_calloc((size_t)n, sizeof *s->f);
    s->all = mem_calloc((size_t)n, sizeof *s->all);
    s->ready = mem_calloc((size_t)n, sizeof *s->ready);
    s->cap_ends = (long)n * (seconds + 60) + 64;
    s->late = mem_calloc((size_t)s->cap_ends, sizeof *s->late);
    s->ids = mem_calloc((size_t)s->cap_ends, sizeof *s->ids);
    s->hashes = mem_calloc((size_t)s->cap_ends, sizeof *s->hashes);
    if (s->f && s->all && s->ready && s->late && s->ids && s->hashes)
        return 0;
    fprintf(stderr, "fight-bot swarm: out of memory for %d bots\n", n);
    bot_swarm_free(s);
    return 1;
}

/* Connects and logs in every bot, NAME-1 .. NAME-n; 0, or 1 with every bot
 * closed again after saying which could not start. */
static int bot_swarm_open(BotSwarm *s, const Bot *bot, const ScriptProgram *prog,
                          const ProtoQueue *q)
{
    int loopback = bot_loopback(bot->server);
    if (!loopback && s->n > 16)
        fprintf(stderr,
                "fight-bot swarm: %s is not on this machine's loopback, so all %d bots come from "
                "one address: fightd must allow them (--limit per_address=%d)\n",
                bot->server, s->n, s->n);
    for (int i = 0; i < s->n; i++) {
        char name[PROTO_MAX_NAME + 1], index[16], source[32];
        snprintf(index, sizeof index, "%d", i + 1);
        bot_player_name(name, bot->name, index);
        snprintf(source, sizeof source, "127.1.%d.%d", i / BOT_SWARM_PER_ADDRESS / 250,
                 1 + i / BOT_SWARM_PER_ADDRESS % 250);
        s->all[i] = &s->f[i];
        /* Logging them all in takes a while on a busy machine (26 s for 128
         * sanitized bots beside a build, 2 s for one whose saves waited on
         * the disk): the bots already in are kept serviced meanwhile. */
        Err e;
        if (bot_fighter_open_beside(&s->f[i], s->all, i, bot->server, loopback ? source : NULL,
                                    name, prog, q, NULL, &e)) {
            bot_swarm_advice(name, i, s->n, e.msg);
            for (int k = 0; k < i; k++)
                bot_fighter_close(&s->f[k]);
            return 1;
        }
    }
    return 0;
}

/* Bot i's turn at now: it plays, records its match's end, queues again
 * until stop_at, leaves the queue when nobody is left to pair with. */
static void bot_swarm_turn(BotSwarm *s, int i, double now, double stop_at)
{
    BotFighter *f = &s->f[i];
    if (f->phase == BOT_IDLE && now >= stop_at) {
        /* Done, but kept alive (ENet's pings) until every bot is. */
        cl_poll(&f->net, 0, NULL);
        return;
    }
    /* Past the time, a bot still waiting a second later has nobody left to
     * pair with (pairing is at once): it leaves the queue. */
    if (now >= stop_at + 1.0 && f->phase == BOT_QUEUED && !f->request &&
        cl_match(&f->net)->phase == CL_MATCH_QUEUED) {
        cl_forget(&f->net, cl_leave(&f->net, NULL));
        f->phase = BOT_IDLE;
        s->active--;
        return;
    }
    long before = f->matches;
    int r = bot_fighter_step(f);
    if (f->matches > before && f->start.side == 0)
        s->started++; /* each match counted once, by its fighter 0 */
    if (r < 0) {
        fprintf(stderr, "fight-bot swarm: %s: %s\n", f->name, f->error);
        s->dropped += f->start.side == 0 && f->matches > 0;
        s->active--;
        s->status = 1;
        return;
    }
    if (r != 1)
        return;
    if (f->start.side == 0 && s->ends < s->cap_ends) {
        s->late[s->ends] = f->end.worst_late_us;
        s->ids[s->ends] = (int64_t)f->end.match_id;
        s->hashes[s->ends] = f->end.final_hash;
        s->ends++;
        if (f->end.result.outcome == PROTO_OUTCOME_FINISHED && f->end.stored)
            s->finished++;
        else
            s->dropped++;
    }
    Err e;
    if (now >= stop_at) {
        s->active--;
    } else if (bot_fighter_queue(f, &e)) {
        fprintf(stderr, "fight-bot swarm: %s: %s\n", f->name, e.msg);
        f->phase = BOT_FAILED;
        s->active--;
        s->status = 1;
    }
}

/* Every bot queues, and plays until stop_at; the matches still on then are
 * played out, until give_up at the latest. */
static void bot_swarm_play(BotSwarm *s, double stop_at, double give_up)
{
    Err e;
    for (int i = 0; i < s->n; i++)
        if (bot_fighter_queue(&s->f[i], &e)) {
            fprintf(stderr, "fight-bot swarm: %s: %s\n", s->f[i].name, e.msg);
            s->status = 1;
        }
    s->active = s->n;
    double next_all = cl_now_s();
    while (s->active > 0 && cl_now_s() < give_up) {
        double now = cl_now_s();
        int wait = next_all > now ? (int)((next_all - now) * 1000.0) + 1 : 0;
        bot_fighters_wait(s->all, s->n, wait, s->ready);
        now = cl_now_s();
        int every = now >= next_all;
        if (every)
            next_all = now + 1.0 / RULES_TICK_HZ;
        for (int i = 0; i < s->n; i++)
            if (s->f[i].phase != BOT_FAILED && (s->ready[i] || every))
                bot_swarm_turn(s, i, now, stop_at);
    }
    /* Bots still fighting when the time ran out, or still waiting. */
    long unended = s->started - s->ends;
    if (unended > 0) {
        s->dropped += unended;
        s->status = 1;
    }
}

/* Every finished match's replay fetched and re-simulated, and the summary. */
static void bot_swarm_report(BotSwarm *s, const Bot *bot, const char *script, long seconds,
                             double login_s)
{
    long verified = 0, mismatched = 0;
    for (long k = 0; k < s->ends; k++) {
        BotChecked c; /* about 600 bytes */
        if (bot_check_match(&s->f[0].net, &bot->rig, s->ids[k], s->hashes[k], &c) == 0) {
            verified++;
        } else {
            mismatched++;
            fprintf(stderr, "fight-bot swarm: match %lld: %s\n", (long long)s->ids[k], c.why);
        }
    }
    if (mismatched || s->dropped)
        s->status = 1;
    long ends = s->ends;
    qsort(s->late, (size_t)ends, sizeof *s->late, bot_cmp_u32);
    uint32_t worst = ends ? s->late[ends - 1] : 0;
    uint32_t p99 = ends ? s->late[(size_t)((double)(ends - 1) * 0.99 + 0.5)] : 0;
    printf("swarm: %d bots, %ld s, %s (logging them in took %.1f s)\n", s->n, seconds,
           bot_script_label(script), login_s);
    printf("matches: %ld started, %ld finished, %ld dropped\n", s->started, s->finished,
           s->dropped);
    printf("replays: %ld verified, %ld mismatched\n", verified, mismatched);
    printf("tick lateness the match ends reported: worst %u us, p99 %u us\n", worst, p99);
}

static int bot_run_swarm(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    BotWork *w;
    if (bot_work(bot, "swarm", &w))
        return 1;
    ScriptProgram *prog = &w->prog[0];
    const char *script[2] = {NULL, NULL};
    ProtoQueue q;
    if (bot_match_args(cli, 1, prog, script, 1, 10, &q)) /* short matches, unless asked */
        return 2;
    if (!cli_given(cli, "--bots"))
        return cli_fail(cli, "--bots N, please");
    long nbots = (long)cli_int(cli, "--bots"), seconds = (long)cli_int(cli, "--seconds");
    q.mode = PROTO_QUEUE_PLAYER;
    if (nbots % 2)
        return cli_fail(cli, "--bots %ld: an even number, two to a match", nbots);
    BotSwarm s;
    if (bot_swarm_alloc(&s, (int)nbots, seconds))
        return 1;
    double ready_t0 = cl_now_s();
    if (bot_swarm_open(&s, bot, prog, &q)) {
        bot_swarm_free(&s);
        return 1;
    }
    double t0 = cl_now_s(), stop_at = t0 + (double)seconds;
    /* A match lasts at most its rounds: give the last ones that long. */
    int rounds = q.rounds_to_win ? q.rounds_to_win : RULES_ROUNDS_TO_WIN;
    int round_s = q.round_seconds ? q.round_seconds : RULES_ROUND_TICKS / RULES_TICK_HZ;
    bot_swarm_play(&s, stop_at, stop_at + (2 * rounds - 1) * (round_s + 2.0) + 10.0);
    bot_swarm_report(&s, bot, script[0], seconds, t0 - ready_t0);
    for (int i = 0; i < s.n; i++)
        bot_fighter_close(&s.f[i]);
    bot_swarm_free(&s);
    return s.status;
}

static const CliOption bot_swarm_options[] = {
    {"--bots", CLI_INT, "N", "how many (an even number)", NULL, 2, 1000, NULL, 0, 0, NULL},
    {"--script", CLI_PATH, "FILE", "the bot script every bot runs", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--seconds", CLI_INT, "S", "how long bots queue again", "30", 1, 86400, NULL, 0, 0, NULL},
    BOT_RULES_OPTIONS,
    CLI_END,
};

const CliCommand bot_cmd_swarm = {
    "swarm", "many bots fighting each other at once: the server's load test",
    "--bots N --script FILE [--seconds S] [--rounds N]\n"
    " [--round-seconds S]",
    "N bots (an even number), players NAME-1 .. NAME-N (NAME from --as), all\n"
    "running FILE (or a stock script's name), connect from this one process and\n"
    "queue against each other, N/2 matches at a time; each bot queues again when\n"
    "its match ends, for S seconds (default 30); then the matches still on are\n"
    "played out. Each bot is registered on first use and given the stock attacks\n"
    "if it has no loadout. Matches are short by default (--rounds 1,\n"
    "--round-seconds 10). Then every finished match's replay is fetched and\n"
    "re-simulated, and it prints:\n"
    "  matches: STARTED started, FINISHED finished, DROPPED dropped\n"
    "  replays: V verified, M mismatched\n"
    "  tick lateness the match ends reported: worst W us, p99 P us\n"
    "A match is dropped when it did not end by KO or time with its record stored\n"
    "(a forfeit, a lost connection, one still on at the end).\n\n"
    "fightd's limits are for one host, and the swarm is many: against a server on\n"
    "this machine's loopback each group of 8 bots sends from an address of its\n"
    "own (127.1.0.1, 127.1.0.2, ...), so per_address is never met; peers (128)\n"
    "and the registration limits (10 in a row per address, 60 a minute in all)\n"
    "are: the first run of a swarm of more than 60 needs fightd started with\n"
    "--limit register_global_per_min=1000 (later runs only log in), and more than\n"
    "128 bots need --limit peers=N. A bot that cannot start says which limit\n"
    "stopped it.\n",
    bot_swarm_options,
    "Exit status 0 when no match was dropped and every replay verified; 1\n"
    "otherwise; 2 for bad usage.\n",
    bot_run_swarm};
