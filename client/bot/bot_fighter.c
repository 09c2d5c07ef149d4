/* bot_fighter: a bot script fighting on its own connection, through the
 * client library's match session, and the check of a stored match's replay
 * (see bot.h). */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include "base/mem.h"
#include "sim/botmatch.h"
#include "io/script_file.h"
#include "io/stock.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int bot_load_script(const char *arg, ScriptProgram *out, Err *e)
{
    struct stat st;
    if (stat(arg, &st) == 0 || !stock_bot_source(arg, NULL))
        return script_load_file(arg, out, e);
    return stock_bot_compile(arg, out, e);
}

void bot_rules_read(const Cli *cli, ProtoQueue *q)
{
    if (cli_given(cli, "--rounds"))
        q->rounds_to_win = (uint8_t)cli_int(cli, "--rounds");
    if (cli_given(cli, "--round-seconds"))
        q->round_seconds = (uint8_t)cli_int(cli, "--round-seconds");
}

/* ---- the loadout ---- */

typedef struct BotFind {
    const char *name;
    int64_t id;
} BotFind;

static int bot_find_one(const ProtoListEntry *en, void *ctx)
{
    BotFind *f = ctx;
    if (strcmp(en->name, f->name) != 0)
        return 0;
    f->id = (int64_t)en->attack_id;
    return 1;
}

/* The player's own attack called name, or 0. */
static int64_t bot_find_attack(ClNet *c, const char *name, Err *e, int *failed)
{
    BotFind f = {name, 0};
    *failed = cl_attack_list_each(c, PROTO_LIST_MINE, 0, bot_find_one, &f, e) < 0;
    return f.id;
}

/* A player with no loadout gets the stock one: its attacks saved (or found,
 * saved before) and set in order. */
static int bot_ensure_loadout(BotFighter *f, int *gave, Err *e)
{
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    if (gave)
        *gave = 0;
    int rc = cl_loadout_get(&f->net, ids, &n, e);
    if (rc || n > 0)
        return rc;
    Rig rig;
    Loadout stock; /* about 1 KB */
    if ((rc = rig_load_builtin(&rig, e)) || (rc = stock_loadout(&rig, &stock, e)))
        return rc;
    for (int i = 0; i < stock.count; i++) {
        int failed = 0;
        ids[i] = bot_find_attack(&f->net, stock.attack[i].name, e, &failed);
        if (failed)
            return e ? e->code : ERR_IO;
        if (!ids[i] && (rc = cl_attack_save(&f->net, 0, 1, &stock.attack[i], &ids[i], NULL, e)))
            return err_prefix(e, "saving the stock attack \"%s\"", stock.attack[i].name);
    }
    if ((rc = cl_loadout_set(&f->net, ids, stock.count, e)))
        return rc;
    if (gave)
        *gave = 1;
    return ERR_OK;
}

/* ---- a fighter ---- */

typedef struct BotBeside {
    BotFighter *const *f;
    int n;
    double next_s; /* when to poll them again */
} BotBeside;

/* Polls the fighters beside the one logging in, every 0.1 s: well inside
 * ENet's timeouts (CL_PEER_TIMEOUT_MS here, SV_PEER_TIMEOUT_MS / 2 there). */
static void bot_poll_beside(void *ctx)
{
    BotBeside *b = ctx;
    double now = cl_now_s();
    if (now < b->next_s)
        return;
    b->next_s = now + 0.1;
    for (int i = 0; i < b->n; i++)
        if (b->f[i]->phase != BOT_FAILED && b->f[i]->net.host)
            cl_poll(&b->f[i]->net, 0, NULL);
}

int bot_fighter_open(BotFighter *f, const char *server, const char *source, const char *name,
                     const ScriptProgram *prog, const ProtoQueue *q, int *gave, Err *e)
{
    return bot_fighter_open_beside(f, NULL, 0, server, source, name, prog, q, gave, e);
}

int bot_fighter_open_beside(BotFighter *f, BotFighter *const *beside, int n, const char *server,
                            const char *source, const char *name, const ScriptProgram *prog,
                            const ProtoQueue *q, int *gave, Err *e)
{
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%s", name);
    f->prog = prog;
    f->queue = *q;
    BotBeside others = {beside, n, 0.0};
    bot_poll_beside(&others);
    int rc = cl_connect_from(&f->net, server, source, "fight-bot", 0, e);
    if (!rc && n > 0)
        cl_while_waiting(&f->net, bot_poll_beside, &others);
    if (!rc)
        rc = cl_account(&f->net, name, NULL, e);
    if (!rc && q->loadout.count == 0)
        rc = bot_ensure_loadout(f, gave, e);
    cl_while_waiting(&f->net, NULL, NULL);
    bot_poll_beside(&others);
    if (rc) {
        cl_close(&f->net);
        f->phase = BOT_FAILED;
        snprintf(f->error, sizeof f->error, "%s", e ? e->msg : "failed");
    }
    return rc;
}

void bot_fighter_close(BotFighter *f)
{
    cl_close(&f->net);
}

int bot_fighter_queue(BotFighter *f, Err *e)
{
    f->request = cl_queue(&f->net, &f->queue, e);
    if (!f->request)
        return e ? e->code : ERR_STATE;
    f->phase = BOT_QUEUED;
    return ERR_OK;
}

/* f gives up: code (negative) returned, f->error says why. */
static int bot_fighter_fail(BotFighter *f, int code, const char *what, const char *why)
{
    f->phase = BOT_FAILED;
    f->error_code = code;
    snprintf(f->error, sizeof f->error, "%s%s%s", what, what[0] ? ": " : "", why);
    return code;
}

int bot_fighter_step(BotFighter *f)
{
    if (f->phase == BOT_FAILED)
        return f->error_code;
    Err e;
    if (cl_poll(&f->net, 0, &e) < 0)
        return bot_fighter_fail(f, e.code, f->phase == BOT_FIGHTING ? "during the match" : "",
                                e.msg);
    const ClMatch *m = cl_match(&f->net);
    if (f->phase == BOT_QUEUED) {
        if (f->request) {
            int rc = cl_reply(&f->net, f->request, PROTO_OK, NULL, &e);
            if (rc != CL_PENDING)
                f->request = 0;
            if (rc && rc != CL_PENDING)
                return bot_fighter_fail(f, rc, "queue", e.msg);
        }
        if (m->phase == CL_MATCH_NONE && m->last_error.code)
            return bot_fighter_fail(f, proto_code_to_err(m->last_error.code), "queue",
                                    m->last_error.text);
        if (m->phase == CL_MATCH_FAILED)
            return bot_fighter_fail(f, ERR_INVALID, "queue", m->bad_msg);
        if (m->phase == CL_MATCH_LIVE || m->phase == CL_MATCH_OVER) {
            f->start = m->start;
            f->matches++;
            script_bot_init(&f->bot, f->prog, botmatch_seed(m->start.options.seed, m->side));
            f->phase = BOT_FIGHTING;
            if (!m->setup_ok)
                return bot_fighter_fail(f, ERR_VERSION, "match start", m->bad_msg);
        }
    }
    if (f->phase != BOT_FIGHTING)
        return 0;
    if (m->phase == CL_MATCH_LIVE) {
        /* Every tick up to the one an input made now is for gets the
         * script's decision on the newest state. */
        for (uint32_t due = cl_match_next_tick(&f->net); m->input_next <= due;) {
            uint8_t bits =
                script_bot_tick(f->prog, &f->bot, &m->setup, cl_match_state(&f->net), m->side);
            int rc = cl_match_input(&f->net, m->input_next, bits, &e);
            if (rc)
                return bot_fighter_fail(f, rc, "input", e.msg);
        }
        return 0;
    }
    if (m->phase == CL_MATCH_OVER) {
        f->end = m->end;
        cl_match_done(&f->net);
        f->phase = BOT_IDLE;
        return 1;
    }
    if (m->phase == CL_MATCH_FAILED)
        return bot_fighter_fail(f, ERR_INVALID, "match", m->bad_msg);
    return bot_fighter_fail(f, ERR_STATE, "match", "the session left the match without its end");
}

void bot_fighters_wait(BotFighter *const *f, int n, int timeout_ms, int *ready)
{
    enum { MAX = 1024 };
    struct pollfd fds[MAX];
    int map[MAX];
    int k = 0;
    for (int i = 0; i < n && k < MAX; i++) {
        if (ready)
            ready[i] = 0;
        if (f[i]->phase == BOT_FAILED || !f[i]->net.host)
            continue;
        fds[k].fd = (int)f[i]->net.host->socket;
        fds[k].events = POLLIN;
        fds[k].revents = 0;
        map[k++] = i;
    }
    if (k == 0 || poll(fds, (nfds_t)k, timeout_ms) <= 0)
        return;
    for (int j = 0; ready && j < k; j++)
        if (fds[j].revents)
            ready[map[j]] = 1;
}

/* ---- checking a stored match ---- */

/* What a check works in: too large for a stack (a few hundred KB). */
typedef struct BotCheckScratch {
    uint8_t blob[REPLAY_MAX_BYTES];
    Replay replay;
    MatchSetup setup;
} BotCheckScratch;

static int bot_check_in(ClNet *c, const Rig *rig, int64_t match_id, uint64_t want_hash,
                        BotChecked *out, BotCheckScratch *w)
{
    Replay *const r = &w->replay;
    Err e;
    size_t len = 0;
    int rc = cl_replay_fetch(c, match_id, w->blob, sizeof w->blob, &len, &e);
    if (!rc)
        rc = replay_decode(w->blob, len, r, &e);
    ReplayCheck check;
    if (!rc)
        rc = replay_verify(r, rig, &check, &e);
    if (!rc && r->final_hash != want_hash)
        rc = err_set(&e, ERR_MISMATCH,
                     "the replay's final hash is %016llx, the match's end said %016llx",
                     (unsigned long long)r->final_hash, (unsigned long long)want_hash);
    out->bytes = len;
    out->rc = rc;
    if (rc) {
        snprintf(out->why, sizeof out->why, "%s", e.msg);
        return rc;
    }
    /* The last state's counts: the inputs stepped again. */
    MatchState st;
    if ((rc = replay_setup(r, rig, &w->setup, &e))) {
        out->rc = rc;
        snprintf(out->why, sizeof out->why, "%s", e.msg);
        return rc;
    }
    match_start(&w->setup, &st);
    for (uint32_t t = 0; t < r->ticks; t++)
        match_step(&w->setup, &st, r->input[t], NULL);
    out->ticks = r->ticks;
    out->final_hash = r->final_hash;
    out->winner = r->winner;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        out->rounds_won[f] = st.fighter[f].rounds_won;
        out->hits[f] = st.fighter[f].hits;
        out->parries[f] = st.fighter[f].parries;
        out->clashes[f] = st.fighter[f].clashes;
        out->damage[f] = st.fighter[f].damage;
    }
    return ERR_OK;
}

int bot_check_match(ClNet *c, const Rig *rig, int64_t match_id, uint64_t want_hash, BotChecked *out)
{
    memset(out, 0, sizeof *out);
    out->winner = -1;
    BotCheckScratch *w = mem_alloc(sizeof *w);
    if (!w) {
        out->rc = ERR_NOMEM;
        snprintf(out->why, sizeof out->why, "out of memory for a replay check");
        return ERR_NOMEM;
    }
    int rc = bot_check_in(c, rig, match_id, want_hash, out, w);
    mem_free(w);
    return rc;
}

int bot_work(Bot *bot, const char *cmd, BotWork **out)
{
    if (!bot->work && !(bot->work = mem_calloc(1, sizeof *bot->work))) {
        fprintf(stderr, "fight-bot %s: out of memory for its %zu bytes of work\n", cmd,
                sizeof *bot->work);
        return ERR_NOMEM;
    }
    *out = bot->work;
    return ERR_OK;
}
