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

static int bot_count_arg(const char *cmd, const char *opt, const char *arg, long lo, long hi,
                         long *out)
{
    char *end = NULL;
    errno = 0;
    long v = arg ? strtol(arg, &end, 10) : 0;
    if (!arg || end == arg || *end != '\0' || errno || v < lo || v > hi) {
        fprintf(stderr, "fight-bot %s: %s needs a whole number in %ld .. %ld, not \"%s\"\n", cmd,
                opt, lo, hi, arg ? arg : "");
        return -1;
    }
    *out = v;
    return 0;
}

/* The options of the match commands; which of them a command takes. */
enum {
    BOT_ARG_VS = 1 << 0,
    BOT_ARG_MATCHES = 1 << 1,
    BOT_ARG_REPORT = 1 << 2,
    BOT_ARG_BOTS = 1 << 3,
    BOT_ARG_SECONDS = 1 << 4
};

typedef struct BotArgs {
    const char *script[2];
    int nscripts;
    const char *vs, *report;
    long matches, bots, seconds;
    ProtoQueue q; /* --rounds, --round-seconds */
} BotArgs;

/* Parses argv into a (defaults as they are) and compiles the scripts into
 * prog[0 .. scripts), the number of --script it takes. 0, or -1 after
 * telling what is wrong. */
static int bot_parse_args(const char *cmd, int argc, char **argv, int takes, int scripts,
                          BotArgs *a, ScriptProgram *prog)
{
    for (int i = 0; i < argc; i++) {
        int r = bot_rules_option(cmd, argc, argv, &i, &a->q);
        if (r < 0)
            return -1;
        if (r)
            continue;
        const char *opt = argv[i], *next = i + 1 < argc ? argv[i + 1] : NULL;
        long *count = NULL, lo = 1, hi = 0;
        if (strcmp(opt, "--script") == 0 && next) {
            if (a->nscripts == scripts) {
                fprintf(stderr, "fight-bot %s: --script is given more than %d time%s\n", cmd,
                        scripts, scripts == 1 ? "" : "s");
                return -1;
            }
            a->script[a->nscripts++] = argv[++i];
            continue;
        } else if ((takes & BOT_ARG_VS) && strcmp(opt, "--vs") == 0 && next) {
            a->vs = argv[++i];
            continue;
        } else if ((takes & BOT_ARG_REPORT) && strcmp(opt, "--report") == 0 && next) {
            a->report = argv[++i];
            continue;
        } else if ((takes & BOT_ARG_MATCHES) && strcmp(opt, "--matches") == 0) {
            count = &a->matches;
            hi = 100000;
        } else if ((takes & BOT_ARG_BOTS) && strcmp(opt, "--bots") == 0) {
            count = &a->bots;
            lo = 2;
            hi = 1000;
        } else if ((takes & BOT_ARG_SECONDS) && strcmp(opt, "--seconds") == 0) {
            count = &a->seconds;
            hi = 86400;
        } else {
            fprintf(stderr, "fight-bot %s: unexpected \"%s\"%s (see fight-bot %s --help)\n", cmd,
                    opt, next || opt[0] != '-' ? "" : " without its value", cmd);
            return -1;
        }
        if (bot_count_arg(cmd, opt, next, lo, hi, count))
            return -1;
        i++;
    }
    if (a->nscripts != scripts) {
        fprintf(stderr, "fight-bot %s: %s, please (see fight-bot %s --help)\n", cmd,
                scripts == 1 ? "--script FILE" : "--script A --script B", cmd);
        return -1;
    }
    for (int k = 0; k < scripts; k++) {
        Err e;
        if (bot_load_script(a->script[k], &prog[k], &e)) {
            fprintf(stderr, "fight-bot: %s\n", e.msg);
            return -1;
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

static int bot_run_play(Bot *bot, int argc, char **argv)
{
    BotArgs a;
    memset(&a, 0, sizeof a);
    a.vs = "bot:counter";
    a.matches = 1;
    BotWork *w;
    if (bot_work(bot, "play", &w))
        return 1;
    ScriptProgram *prog = &w->prog[0];
    if (bot_parse_args("play", argc, argv, BOT_ARG_VS | BOT_ARG_MATCHES, 1, &a, prog))
        return 2;
    const char *vs = a.vs;
    long matches = a.matches;
    ProtoQueue q = a.q;
    if (strcmp(vs, "player") == 0) {
        q.mode = PROTO_QUEUE_PLAYER;
    } else if (strncmp(vs, "bot:", 4) == 0 && stock_bot_source(vs + 4, NULL)) {
        /* The server's bots are the stock scripts this fight-bot has too. */
        q.mode = PROTO_QUEUE_BOT;
        snprintf(q.bot, sizeof q.bot, "%.*s", (int)strcspn(vs + 4, "."), vs + 4);
    } else if (strncmp(vs, "bot:", 4) == 0) {
        char names[256];
        stock_bot_names(names, sizeof names);
        fprintf(stderr,
                "fight-bot play: --vs %s: there is no stock bot \"%s\" (the stock bots: %s)\n", vs,
                vs + 4, names);
        return 2;
    } else {
        fprintf(stderr,
                "fight-bot play: --vs takes bot:NAME (a stock script) or player, not "
                "\"%s\"\n",
                vs);
        return 2;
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

const BotCommand bot_cmd_play = {
    "play", "fight matches with a bot script, as a real client",
    "usage: fight-bot play --script FILE [--vs bot:NAME | --vs player] [--matches N]\n"
    "                      [--rounds N] [--round-seconds S]\n\n"
    "Fights N matches (default 1) as NAME (--as; registered on first use), the\n"
    "script (docs/bots.md) deciding every tick's input from the snapshots the\n"
    "server sends, through the same client library the game uses. FILE may also\n"
    "be a stock script's name (aggressive, chain_heavy, counter, defensive,\n"
    "random). A player without a loadout gets the stock attacks saved and put in\n"
    "it first.\n\n"
    "  --vs bot:NAME   against a server bot running the stock script NAME\n"
    "                  (the default: bot:counter)\n"
    "  --vs player     against the next player who queues with the same rules\n"
    "  --matches N     one after the other\n"
    "  --rounds N      rounds a fighter needs to win the match (1 .. 3; default 2)\n"
    "  --round-seconds S  a round's time limit (1 .. 99; default 60)\n\n"
    "One line per match:\n"
    "  match ID: A vs B: RESULT after T ticks (S s); final hash H; worst tick lateness L us\n"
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

static int bot_run_duel(Bot *bot, int argc, char **argv)
{
    BotArgs a;
    memset(&a, 0, sizeof a);
    a.matches = 1;
    BotWork *w;
    if (bot_work(bot, "duel", &w))
        return 1;
    ScriptProgram *prog = w->prog;
    if (bot_parse_args("duel", argc, argv, BOT_ARG_MATCHES | BOT_ARG_REPORT, 2, &a, prog))
        return 2;
    const char *const *script = a.script, *report = a.report;
    long matches = a.matches;
    ProtoQueue q = a.q;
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

const BotCommand bot_cmd_duel = {
    "duel", "two scripts fight N matches through the server; every replay verified",
    "usage: fight-bot duel --script A --script B [--matches N] [--report FILE.json]\n"
    "                      [--rounds N] [--round-seconds S]\n\n"
    "Two real clients, NAME-a running script A and NAME-b running script B\n"
    "(NAME from --as; each registered on first use and given the stock attacks\n"
    "if it has no loadout), queue against each other and fight N matches (default\n"
    "1) through the server. A script may be a stock script's name. Then every\n"
    "match's stored replay is fetched, re-simulated and compared with the final\n"
    "hash its end announced, and a summary is printed: wins per script, rounds,\n"
    "hits, parries, clashes, average damage per hit, draws, the average match\n"
    "length, and each match's id, winner, rounds, length and final hash.\n\n"
    "  --matches N         one after the other\n"
    "  --report FILE.json  the same summary as JSON (scripts, players, totals\n"
    "                      per script a and b, and every match)\n"
    "  --rounds N, --round-seconds S  the rules (see fight-bot play --help)\n\n"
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

static int bot_run_swarm(Bot *bot, int argc, char **argv)
{
    BotArgs a;
    memset(&a, 0, sizeof a);
    a.seconds = 30;
    a.q.rounds_to_win = 1;
    a.q.round_seconds = 10;
    BotWork *w;
    if (bot_work(bot, "swarm", &w))
        return 1;
    ScriptProgram *prog = &w->prog[0];
    if (bot_parse_args("swarm", argc, argv, BOT_ARG_BOTS | BOT_ARG_SECONDS, 1, &a, prog))
        return 2;
    if (a.bots == 0) {
        fprintf(stderr, "fight-bot swarm: --bots N, please (see fight-bot swarm --help)\n");
        return 2;
    }
    const char *script = a.script[0];
    long nbots = a.bots, seconds = a.seconds;
    ProtoQueue q = a.q;
    q.mode = PROTO_QUEUE_PLAYER;
    if (nbots % 2) {
        fprintf(stderr, "fight-bot swarm: --bots %ld: an even number, two to a match\n", nbots);
        return 2;
    }
    Err e;
    int n = (int)nbots;
    BotFighter *f = mem_calloc((size_t)n, sizeof *f);
    BotFighter **all = mem_calloc((size_t)n, sizeof *all);
    int *ready = mem_calloc((size_t)n, sizeof *ready);
    long cap_ends = (long)n * (seconds + 60) + 64;
    uint32_t *late = mem_calloc((size_t)cap_ends, sizeof *late);
    int64_t *ids = mem_calloc((size_t)cap_ends, sizeof *ids);
    uint64_t *hashes = mem_calloc((size_t)cap_ends, sizeof *hashes);
    if (!f || !all || !ready || !late || !ids || !hashes) {
        fprintf(stderr, "fight-bot swarm: out of memory for %d bots\n", n);
        return 1;
    }
    int loopback = bot_loopback(bot->server);
    if (!loopback && n > 16)
        fprintf(stderr,
                "fight-bot swarm: %s is not on this machine's loopback, so all %d bots come from "
                "one address: fightd must allow them (--limit per_address=%d)\n",
                bot->server, n, n);
    int status = 0;
    double ready_t0 = cl_now_s();
    for (int i = 0; i < n; i++) {
        char name[PROTO_MAX_NAME + 1], index[16], source[32];
        snprintf(index, sizeof index, "%d", i + 1);
        bot_player_name(name, bot->name, index);
        snprintf(source, sizeof source, "127.1.%d.%d", i / BOT_SWARM_PER_ADDRESS / 250,
                 1 + i / BOT_SWARM_PER_ADDRESS % 250);
        all[i] = &f[i];
        /* Logging them all in takes a while on a busy machine (26 s for 128
         * sanitized bots beside a build, 2 s for one whose saves waited on
         * the disk): the bots already in are kept serviced meanwhile. */
        if (bot_fighter_open_beside(&f[i], all, i, bot->server, loopback ? source : NULL, name,
                                    prog, &q, NULL, &e)) {
            bot_swarm_advice(name, i, n, e.msg);
            status = 1;
            for (int k = 0; k < i; k++)
                bot_fighter_close(&f[k]);
            goto done;
        }
    }
    double t0 = cl_now_s(), stop_at = t0 + (double)seconds, login_s = t0 - ready_t0;
    /* A match lasts at most its rounds: give the last ones that long. */
    int rounds = q.rounds_to_win ? q.rounds_to_win : RULES_ROUNDS_TO_WIN;
    int round_s = q.round_seconds ? q.round_seconds : RULES_ROUND_TICKS / RULES_TICK_HZ;
    double give_up = stop_at + (2 * rounds - 1) * (round_s + 2.0) + 10.0;
    for (int i = 0; i < n; i++)
        if (bot_fighter_queue(&f[i], &e)) {
            fprintf(stderr, "fight-bot swarm: %s: %s\n", f[i].name, e.msg);
            status = 1;
        }
    long started = 0, finished = 0, dropped = 0, ends = 0;
    int active = n;
    double next_all = cl_now_s();
    while (active > 0 && cl_now_s() < give_up) {
        double now = cl_now_s();
        int wait = next_all > now ? (int)((next_all - now) * 1000.0) + 1 : 0;
        bot_fighters_wait(all, n, wait, ready);
        now = cl_now_s();
        int every = now >= next_all;
        if (every)
            next_all = now + 1.0 / RULES_TICK_HZ;
        for (int i = 0; i < n; i++) {
            if (f[i].phase == BOT_FAILED || (!ready[i] && !every))
                continue;
            if (f[i].phase == BOT_IDLE && now >= stop_at) {
                /* Done, but kept alive (ENet's pings) until every bot is. */
                cl_poll(&f[i].net, 0, NULL);
                continue;
            }
            /* Past the time, a bot still waiting a second later has nobody
             * left to pair with (pairing is at once): it leaves the queue. */
            if (now >= stop_at + 1.0 && f[i].phase == BOT_QUEUED && !f[i].request &&
                cl_match(&f[i].net)->phase == CL_MATCH_QUEUED) {
                cl_forget(&f[i].net, cl_leave(&f[i].net, NULL));
                f[i].phase = BOT_IDLE;
                active--;
                continue;
            }
            long before = f[i].matches;
            int r = bot_fighter_step(&f[i]);
            if (f[i].matches > before && f[i].start.side == 0)
                started++; /* each match counted once, by its fighter 0 */
            if (r < 0) {
                fprintf(stderr, "fight-bot swarm: %s: %s\n", f[i].name, f[i].error);
                dropped += f[i].start.side == 0 && f[i].matches > 0;
                active--;
                status = 1;
                continue;
            }
            if (r != 1)
                continue;
            if (f[i].start.side == 0 && ends < cap_ends) {
                late[ends] = f[i].end.worst_late_us;
                ids[ends] = (int64_t)f[i].end.match_id;
                hashes[ends] = f[i].end.final_hash;
                ends++;
                if (f[i].end.result.outcome == PROTO_OUTCOME_FINISHED && f[i].end.stored)
                    finished++;
                else
                    dropped++;
            }
            if (now < stop_at) {
                if (bot_fighter_queue(&f[i], &e)) {
                    fprintf(stderr, "fight-bot swarm: %s: %s\n", f[i].name, e.msg);
                    f[i].phase = BOT_FAILED;
                    active--;
                    status = 1;
                }
            } else {
                active--;
            }
        }
    }
    /* Bots still fighting when the time ran out, or still waiting. */
    long unended = started - (long)ends;
    if (unended > 0) {
        dropped += unended;
        status = 1;
    }
    /* Every finished match's replay, fetched and re-simulated. */
    long verified = 0, mismatched = 0;
    for (long k = 0; k < ends; k++) {
        BotChecked c; /* about 600 bytes */
        if (bot_check_match(&f[0].net, &bot->rig, ids[k], hashes[k], &c) == 0) {
            verified++;
        } else {
            mismatched++;
            fprintf(stderr, "fight-bot swarm: match %lld: %s\n", (long long)ids[k], c.why);
        }
    }
    if (mismatched || dropped)
        status = 1;
    qsort(late, (size_t)ends, sizeof *late, bot_cmp_u32);
    uint32_t worst = ends ? late[ends - 1] : 0;
    uint32_t p99 = ends ? late[(size_t)((double)(ends - 1) * 0.99 + 0.5)] : 0;
    printf("swarm: %d bots, %ld s, %s (logging them in took %.1f s)\n", n, seconds,
           bot_script_label(script), login_s);
    printf("matches: %ld started, %ld finished, %ld dropped\n", started, finished, dropped);
    printf("replays: %ld verified, %ld mismatched\n", verified, mismatched);
    printf("tick lateness the match ends reported: worst %u us, p99 %u us\n", worst, p99);
    for (int i = 0; i < n; i++)
        bot_fighter_close(&f[i]);
done:
    mem_free(f);
    mem_free(all);
    mem_free(ready);
    mem_free(late);
    mem_free(ids);
    mem_free(hashes);
    return status;
}

const BotCommand bot_cmd_swarm = {
    "swarm", "many bots fighting each other at once: the server's load test",
    "usage: fight-bot swarm --bots N --script FILE [--seconds S] [--rounds N]\n"
    "                       [--round-seconds S]\n\n"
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
    "stopped it.\n\n"
    "Exit status 0 when no match was dropped and every replay verified; 1\n"
    "otherwise; 2 for bad usage.\n",
    bot_run_swarm};
