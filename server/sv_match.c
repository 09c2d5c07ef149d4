/* sv_match: the queue, the live matches, their ticks, inputs, snapshots,
 * spectators, forfeits and records (see sv_match.h). It reaches the server
 * only through ms->im, the import table sv.c fills in. */
#define _POSIX_C_SOURCE 200809L
#include "server/sv_match.h"

#include "sim/botmatch.h"
#include "base/mem.h"
#include "io/rig_file.h"
#include "io/stock.h"

#include <sodium.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* ---- set-up ---- */

int sv_match_init(SvMatches *ms, int capacity, const SvMatchImports *im, int forfeit_ms,
                  int64_t next_id, Err *e)
{
    memset(ms, 0, sizeof *ms);
    ms->im = *im;
    ms->forfeit_ms = forfeit_ms;
    ms->next_id = next_id;
    ms->capacity = capacity;
    ms->nbots = stock_bot_count();
    ms->match = mem_calloc((size_t)capacity, sizeof *ms->match);
    ms->replays = mem_calloc((size_t)capacity, sizeof *ms->replays);
    ms->waiting = mem_calloc((size_t)capacity, sizeof *ms->waiting);
    ms->seat = mem_calloc((size_t)capacity, sizeof *ms->seat);
    ms->bot = mem_calloc((size_t)(ms->nbots ? ms->nbots : 1), sizeof *ms->bot);
    ms->blob = mem_alloc(REPLAY_MAX_BYTES);
    ms->snap = mem_alloc(PROTO_MAX_MESSAGE);
    if (!ms->match || !ms->replays || !ms->waiting || !ms->seat || !ms->bot || !ms->blob ||
        !ms->snap) {
        sv_match_free(ms);
        return err_set(e, ERR_NOMEM, "out of memory for %d match slots", capacity);
    }
    for (int i = 0; i < capacity; i++)
        ms->match[i].replay = &ms->replays[i];
    int rc = rig_load_builtin(&ms->rig, e);
    if (!rc)
        rc = stock_loadout(&ms->rig, &ms->stock, e);
    for (int i = 0; !rc && i < ms->nbots; i++)
        rc = stock_bot_compile(stock_bot_name(i), &ms->bot[i], e);
    if (rc)
        sv_match_free(ms);
    return rc;
}

void sv_match_free(SvMatches *ms)
{
    mem_free(ms->match);
    mem_free(ms->replays);
    mem_free(ms->waiting);
    mem_free(ms->seat);
    mem_free(ms->bot);
    mem_free(ms->blob);
    mem_free(ms->snap);
    memset(ms, 0, sizeof *ms);
}

/* ---- the imports ---- */

static void sv_match_send(SvMatches *ms, const SvMatchConn *c, ProtoMsg *m)
{
    ms->im.send(ms->im.ctx, c->slot, c->serial, m);
}

static double sv_match_now(SvMatches *ms)
{
    return ms->im.now(ms->im.ctx);
}

/* A log line about c (NULL: about no connection). */
static void sv_match_log(SvMatches *ms, const SvMatchConn *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void sv_match_log(SvMatches *ms, const SvMatchConn *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ms->im.log(ms->im.ctx, c ? c->slot : -1, c ? c->serial : 0, fmt, ap);
    va_end(ap);
}

/* An error to c about a message of type request_type (request_id as given,
 * 0 for none), logged. */
static void sv_match_refuse(SvMatches *ms, const SvMatchConn *c, uint8_t request_type,
                            uint32_t request_id, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

static void sv_match_refuse(SvMatches *ms, const SvMatchConn *c, uint8_t request_type,
                            uint32_t request_id, uint8_t code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ms->im.refuse(ms->im.ctx, c->slot, c->serial, request_type, request_id, code, fmt, ap);
    va_end(ap);
}

/* ---- who is where ---- */

/* c's seat, made fresh when c is not the connection it was about. */
static SvSeat *sv_seat(SvMatches *ms, const SvMatchConn *c)
{
    SvSeat *seat = &ms->seat[c->slot];
    if (seat->serial != c->serial) {
        memset(seat, 0, sizeof *seat);
        seat->serial = c->serial;
    }
    seat->player = c->player;
    return seat;
}

/* The seat of the connection in slot with serial, or NULL when it has none. */
static SvSeat *sv_seat_of(SvMatches *ms, int slot, uint32_t serial)
{
    if (slot < 0 || slot >= ms->capacity || ms->seat[slot].serial != serial)
        return NULL;
    return &ms->seat[slot];
}

static SvMatch *sv_match_of(SvMatches *ms, const SvSeat *seat)
{
    return seat->match > 0 ? &ms->match[seat->match - 1] : NULL;
}

/* A fighter's connection, while it has one. */
static int sv_fighter_conn(const SvFighter *f, SvMatchConn *c)
{
    if (f->slot < 0 || f->gone)
        return 0;
    c->slot = f->slot;
    c->serial = f->serial;
    c->player = f->player;
    return 1;
}

/* Is player (on any connection) queued, watching or in a match? */
static int sv_player_busy(SvMatches *ms, int64_t player, int64_t *match_id)
{
    for (int i = 0; i < ms->capacity; i++) {
        const SvSeat *q = &ms->seat[i];
        if (q->player != player)
            continue;
        if (q->match) {
            *match_id = ms->match[q->match - 1].id;
            return 1;
        }
        if (q->waiting) {
            *match_id = 0;
            return 1;
        }
    }
    return 0;
}

static const char *sv_fighter_name(const SvMatch *m, int f)
{
    return m->fighter[f].name;
}

/* ---- sending ---- */

/* The snapshot of m's state after this tick, to both fighters and every
 * spectator: the same bytes, sealed for each (sv_send_on). The last one (the
 * match over) goes reliably, on the channel match_end takes after it: every
 * client ends on the server's own final state, whatever was lost before. */
static void sv_snapshot(SvMatches *ms, SvMatch *m)
{
    ProtoMsg *msg = &ms->out;
    memset(msg, 0, offsetof(ProtoMsg, u) + sizeof msg->u.snapshot);
    msg->type = PROTO_SNAPSHOT;
    ProtoSnapshot *s = &msg->u.snapshot;
    s->match_id = (uint64_t)m->id;
    s->tick = m->st.tick;
    s->hash = match_hash(&m->st);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        s->input_next[f] =
            m->fighter[f].bot ? m->st.tick + SV_INPUT_DELAY_TICKS : m->fighter[f].input_next;
    match_serialize(&m->st, s->state);
    size_t len = 0;
    if (proto_encode(msg, ms->snap, PROTO_MAX_MESSAGE, &len, NULL))
        return;
    int last = m->st.phase == MATCH_OVER || m->st.tick >= MATCH_MAX_TICKS;
    int channel = last ? PROTO_CHANNEL_RELIABLE : PROTO_CHANNEL_TICK;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const SvFighter *fi = &m->fighter[f];
        if (fi->slot >= 0 && !fi->gone)
            ms->im.send_bytes(ms->im.ctx, fi->slot, fi->serial, channel, ms->snap, len);
    }
    for (int i = 0; i < m->spectators; i++)
        ms->im.send_bytes(ms->im.ctx, m->spectator_slot[i], m->spectator_serial[i], channel,
                          ms->snap, len);
}

/* match_start for p, as side (a fighter's, or PROTO_SIDE_SPECTATOR). */
static void sv_send_start(SvMatches *ms, const SvMatchConn *c, const SvMatch *m, int side)
{
    ProtoMsg *msg = &ms->out;
    memset(msg, 0, sizeof *msg);
    msg->type = PROTO_MATCH_START;
    ProtoMatchStart *s = &msg->u.start;
    s->match_id = (uint64_t)m->id;
    s->side = (uint8_t)side;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        snprintf(s->name[f], sizeof s->name[f], "%s", sv_fighter_name(m, f));
        s->loadout_count[f] = (uint8_t)m->setup.loadout_count[f];
        for (int i = 0; i < m->setup.loadout_count[f]; i++)
            s->loadout[f][i] = m->setup.attack[f][i].attack;
    }
    s->sim_version = RULES_SIM_VERSION;
    s->rig_digest = m->setup.rig_digest;
    s->setup_digest = m->setup.digest;
    s->options = m->setup.options;
    s->input_delay = SV_INPUT_DELAY_TICKS;
    s->lead_ticks = (uint16_t)(m->phase == SV_MATCH_LEAD ? m->lead : 0);
    s->tick = m->st.tick;
    sv_match_send(ms, c, msg);
}

/* ---- records ---- */

/* The match's row: at its start (live, a replay of no ticks) or its end. */
static int sv_record(SvMatches *ms, SvMatch *m, int live)
{
    DbMatch rec;
    memset(&rec, 0, sizeof rec);
    rec.id = m->id;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        rec.player[f] = m->fighter[f].player;
        snprintf(rec.name[f], sizeof rec.name[f], "%s", m->fighter[f].name);
    }
    rec.live = live;
    rec.uses_private = m->uses_private;
    rec.started_at = m->started_at;
    rec.sim_version = RULES_SIM_VERSION;
    Replay *r = m->replay;
    if (live) {
        rec.result.winner = -1;
        rec.result.outcome = PROTO_OUTCOME_UNFINISHED;
        rec.result.reason = PROTO_END_NONE;
        MatchState zero;
        match_start(&m->setup, &zero);
        replay_begin(r, &m->setup);
        replay_end(r, &zero, REPLAY_UNFINISHED, -1);
    } else {
        rec.result = m->end.result;
        rec.ended_at = ms->im.wall(ms->im.ctx);
        rec.ticks = m->end.ticks;
        rec.worst_late_us = m->end.worst_late_us;
        rec.final_hash = m->end.final_hash;
    }
    size_t len = 0;
    Err e;
    if (replay_encode(r, ms->blob, REPLAY_MAX_BYTES, &len, &e)) {
        sv_match_log(ms, NULL, "BUG: match %lld's replay does not encode: %s", (long long)m->id,
                     e.msg);
        return 0; /* nothing to wait for */
    }
    return ms->im.store(ms->im.ctx, &rec, ms->blob, len);
}

/* ---- beginning ---- */

static SvMatch *sv_free_match(SvMatches *ms)
{
    for (int i = 0; i < ms->capacity; i++)
        if (ms->match[i].phase == SV_MATCH_FREE)
            return &ms->match[i];
    return NULL;
}

/* c NULL: a server bot. */
static void sv_fighter_init(SvMatches *ms, SvFighter *f, const SvMatchConn *c, int64_t player,
                            const char *name)
{
    memset(f, 0, sizeof *f);
    f->slot = c ? c->slot : -1;
    f->serial = c ? c->serial : 0;
    f->player = player;
    snprintf(f->name, sizeof f->name, "%s", name);
    f->heard = sv_match_now(ms);
}

/* A server bot's input for tick st->tick + delay, decided from st. */
static void sv_bot_decide(SvMatch *m, int side)
{
    SvFighter *f = &m->fighter[side];
    uint32_t t = m->st.tick + SV_INPUT_DELAY_TICKS;
    f->input[t % SV_INPUT_RING] = script_bot_tick(f->bot, &f->bot_state, &m->setup, &m->st, side);
    f->held[t % SV_INPUT_RING] = t + 1;
    f->input_next = t + 1;
}

/* Begins a match between the two fighters already filled in: setup, lead-in,
 * its first record, match_start to the fighters. An error (the loadouts do
 * not set up) frees the slot and is returned in e. */
static int sv_begin(SvMatches *ms, SvMatch *m, const Loadout lo[MATCH_FIGHTERS], int rounds_to_win,
                    int round_seconds, Err *e)
{
    MatchOptions o;
    memset(&o, 0, sizeof o);
    o.rounds_to_win = rounds_to_win;
    o.round_ticks = round_seconds * SV_TICK_HZ;
    randombytes_buf(&o.seed, sizeof o.seed);
    int rc = match_setup(&m->setup, &ms->rig, lo, &o, e);
    if (rc) {
        m->phase = SV_MATCH_FREE;
        return rc;
    }
    m->id = ms->next_id++;
    m->phase = SV_MATCH_LEAD;
    m->lead = SV_LEAD_TICKS;
    m->started_at = ms->im.wall(ms->im.ctx);
    m->spectators = 0;
    m->worst_late_s = 0.0;
    m->record_waits = 0;
    memset(&m->end, 0, sizeof m->end);
    match_start(&m->setup, &m->st);
    ms->started++;
    /* The row first (with the loadouts as played), then the replay proper. */
    if (sv_record(ms, m, 1))
        sv_match_log(ms, NULL,
                     "match %lld: the storage thread is behind: its row is written at its end",
                     (long long)m->id);
    replay_begin(m->replay, &m->setup);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        SvFighter *fi = &m->fighter[f];
        if (fi->bot) {
            script_bot_init(&fi->bot_state, fi->bot, botmatch_seed(o.seed, f));
            sv_bot_decide(m, f); /* ticks before the delay are 0 */
        }
        SvMatchConn c;
        SvSeat *seat;
        if (sv_fighter_conn(fi, &c) && (seat = sv_seat_of(ms, c.slot, c.serial))) {
            seat->match = (int)(m - ms->match) + 1;
            seat->side = f;
            seat->waiting = 0;
            sv_send_start(ms, &c, m, f);
        }
    }
    sv_match_log(ms, NULL, "match %lld: %s vs %s (first to %d rounds of %d s)", (long long)m->id,
                 m->fighter[0].name, m->fighter[1].name, m->setup.options.rounds_to_win,
                 m->setup.options.round_ticks / SV_TICK_HZ);
    return ERR_OK;
}

static void sv_ok(SvMatches *ms, const SvMatchConn *c, uint32_t request_id)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_OK;
    m.request_id = request_id;
    sv_match_send(ms, c, &m);
}

void sv_match_queue(SvMatches *ms, const SvMatchConn *c, int64_t player, const char *name,
                    uint32_t request_id, const SvTicket *t)
{
    const ProtoQueue *q = &t->queue;
    int64_t busy_id = 0;
    SvSeat *seat = sv_seat(ms, c);
    if (seat->match || seat->waiting || sv_player_busy(ms, player, &busy_id)) {
        if (seat->match && sv_match_of(ms, seat)->phase == SV_MATCH_STORING)
            sv_match_refuse(ms, c, PROTO_QUEUE, request_id, PROTO_E_STATE,
                            "match %lld is over and being stored: queue again after its match_end",
                            (long long)sv_match_of(ms, seat)->id);
        else if (busy_id)
            sv_match_refuse(ms, c, PROTO_QUEUE, request_id, PROTO_E_STATE,
                            "\"%s\" is in match %lld already (one match at a time)", name,
                            (long long)busy_id);
        else
            sv_match_refuse(ms, c, PROTO_QUEUE, request_id, PROTO_E_STATE,
                            "\"%s\" is queued already (one match at a time)", name);
        return;
    }
    if (q->rounds_to_win > RULES_ROUNDS_TO_WIN_MAX ||
        q->round_seconds > RULES_ROUND_MAX_TICKS / RULES_TICK_HZ) {
        sv_match_refuse(
            ms, c, PROTO_QUEUE, request_id, PROTO_E_RANGE,
            "rounds_to_win %u or round_seconds %u out of range (0 or 1 .. %d; 0 or 1 .. %d)",
            q->rounds_to_win, q->round_seconds, RULES_ROUNDS_TO_WIN_MAX,
            RULES_ROUND_MAX_TICKS / RULES_TICK_HZ);
        return;
    }
    Loadout lo[MATCH_FIGHTERS];
    Err e;
    if (q->mode == PROTO_QUEUE_BOT) {
        int bot = -1;
        for (int i = 0; i < ms->nbots; i++)
            if (strcmp(stock_bot_name(i), q->bot) == 0)
                bot = i;
        if (bot < 0) {
            char names[256];
            stock_bot_names(names, sizeof names);
            sv_match_refuse(ms, c, PROTO_QUEUE, request_id, PROTO_E_NOT_FOUND,
                            "there is no stock bot \"%s\" (the stock bots: %s)", q->bot, names);
            return;
        }
        SvMatch *m = sv_free_match(ms);
        if (!m) {
            sv_match_refuse(ms, c, PROTO_QUEUE, request_id, PROTO_E_LIMIT,
                            "every match slot is taken");
            return;
        }
        sv_fighter_init(ms, &m->fighter[0], c, player, name);
        sv_fighter_init(ms, &m->fighter[1], NULL, 0, "");
        snprintf(m->fighter[1].name, sizeof m->fighter[1].name, SV_BOT_PREFIX "%s", q->bot);
        m->fighter[1].bot = &ms->bot[bot];
        m->uses_private = t->uses_private;
        lo[0] = t->loadout;
        lo[1] = ms->stock;
        sv_ok(ms, c, request_id);
        if (sv_begin(ms, m, lo, q->rounds_to_win, q->round_seconds, &e))
            sv_match_refuse(ms, c, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
        return;
    }
    /* Against a player: the first who waits for the same rules. */
    for (int i = 0; i < ms->nwaiting; i++) {
        SvWaiting *w = &ms->waiting[i];
        SvSeat *other = sv_seat_of(ms, w->slot, w->serial);
        if (!other || !other->waiting || w->rounds_to_win != q->rounds_to_win ||
            w->round_seconds != q->round_seconds || w->player == player)
            continue;
        SvMatch *m = sv_free_match(ms);
        if (!m)
            break;
        SvMatchConn oc = {w->slot, w->serial, w->player};
        sv_fighter_init(ms, &m->fighter[0], &oc, w->player, w->name);
        sv_fighter_init(ms, &m->fighter[1], c, player, name);
        m->uses_private = w->uses_private || t->uses_private;
        lo[0] = w->loadout;
        lo[1] = t->loadout;
        other->waiting = 0;
        *w = ms->waiting[--ms->nwaiting];
        sv_ok(ms, c, request_id);
        if (sv_begin(ms, m, lo, q->rounds_to_win, q->round_seconds, &e)) {
            sv_match_refuse(ms, c, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
            sv_match_refuse(ms, &oc, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
        }
        return;
    }
    SvWaiting *w = &ms->waiting[ms->nwaiting++];
    w->slot = c->slot;
    w->serial = c->serial;
    w->player = player;
    snprintf(w->name, sizeof w->name, "%s", name);
    w->rounds_to_win = q->rounds_to_win;
    w->round_seconds = q->round_seconds;
    w->loadout = t->loadout;
    w->uses_private = t->uses_private;
    seat->waiting = 1;
    sv_match_log(ms, c, "queue #%u: \"%s\" waits for an opponent", request_id, name);
    sv_ok(ms, c, request_id);
}

static void sv_unqueue(SvMatches *ms, const SvMatchConn *c)
{
    for (int i = 0; i < ms->nwaiting; i++)
        if (ms->waiting[i].slot == c->slot && ms->waiting[i].serial == c->serial) {
            ms->waiting[i] = ms->waiting[--ms->nwaiting];
            return;
        }
}

/* ---- ending ---- */

/* "alice wins 2-1 by KO", "a draw, 1-1 on time" into text. */
static void sv_result_text(const SvMatch *m, char *text, size_t cap)
{
    const ProtoResult *r = &m->end.result;
    static const char *const how[4] = {"by KO", "on time", "by forfeit", ""};
    if (r->winner >= 0)
        snprintf(text, cap, "%s wins %u-%u %s", sv_fighter_name(m, r->winner),
                 r->rounds_won[r->winner], r->rounds_won[1 - r->winner], how[r->reason]);
    else
        snprintf(text, cap, "a draw, %u-%u%s%s", r->rounds_won[0], r->rounds_won[1],
                 r->reason < PROTO_END_NONE ? " " : "", how[r->reason]);
}

/* Ends m: the replay closed, the record to the storage thread; match_end
 * follows when it is stored. why prefixes the text ("bob left"). */
static void sv_end(SvMatches *ms, SvMatch *m, int outcome, int winner, const char *why)
{
    replay_end(m->replay, &m->st, outcome, winner);
    ProtoMatchEnd *end = &m->end;
    memset(end, 0, sizeof *end);
    end->match_id = (uint64_t)m->id;
    end->result.winner = (int8_t)m->replay->winner;
    end->result.outcome = (uint8_t)outcome;
    if (outcome == PROTO_OUTCOME_FORFEIT)
        end->result.reason = PROTO_END_FORFEIT;
    else if (outcome == PROTO_OUTCOME_UNFINISHED || m->st.round_count == 0)
        end->result.reason = PROTO_END_NONE;
    else
        end->result.reason = (uint8_t)m->st.rounds[m->st.round_count - 1].reason;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        end->result.rounds_won[f] = (uint8_t)m->st.fighter[f].rounds_won;
        end->repeated[f] = m->fighter[f].repeated;
        end->late[f] = m->fighter[f].late;
    }
    end->ticks = m->st.tick;
    end->final_hash = m->replay->final_hash;
    end->worst_late_us = (uint32_t)(m->worst_late_s * 1e6 + 0.5);
    char result[160];
    sv_result_text(m, result, sizeof result);
    if (outcome == PROTO_OUTCOME_UNFINISHED)
        snprintf(end->text, sizeof end->text, "%s: unfinished", why);
    else
        snprintf(end->text, sizeof end->text, "%s%s%s", why ? why : "", why ? ": " : "", result);
    m->phase = SV_MATCH_STORING;
    m->record_waits = sv_record(ms, m, 0) != 0;
    ms->finished++;
    ms->forfeits += outcome == PROTO_OUTCOME_FORFEIT;
    ms->unfinished += outcome == PROTO_OUTCOME_UNFINISHED;
}

/* f leaves m (its connection gone, conceded, silent): a forfeit, the other
 * wins unless it is gone too. A fighter still connected hears the end. */
static void sv_forfeit(SvMatches *ms, SvMatch *m, int f, const char *how, int gone)
{
    if (gone)
        m->fighter[f].gone = 1;
    int other = 1 - f;
    int winner = m->fighter[other].gone ? -1 : other;
    char why[96];
    snprintf(why, sizeof why, "%s %s", m->fighter[f].name, how);
    sv_end(ms, m, PROTO_OUTCOME_FORFEIT, winner, why);
}

/* Sends msg to the connection (slot, serial) when it is still in match i,
 * and takes it out. */
static void sv_send_end(SvMatches *ms, int slot, uint32_t serial, int i, ProtoMsg *msg)
{
    SvSeat *seat = sv_seat_of(ms, slot, serial);
    if (seat && seat->match == i + 1) {
        SvMatchConn c = {slot, serial, seat->player};
        sv_match_send(ms, &c, msg);
        seat->match = 0;
    }
}

void sv_match_stored(SvMatches *ms, const SvStored *s)
{
    if (s->live)
        return; /* the start's row: the end's will say */
    for (int i = 0; i < ms->capacity; i++) {
        SvMatch *m = &ms->match[i];
        if (m->phase != SV_MATCH_STORING || m->id != s->match_id || m->record_waits)
            continue;
        m->end.stored = (uint8_t)(s->ok ? 1 : 0);
        if (!s->ok) {
            size_t used = strlen(m->end.text);
            snprintf(m->end.text + used, sizeof m->end.text - used, " (not stored: %s)", s->text);
            ms->not_stored++;
        }
        ProtoMsg msg;
        memset(&msg, 0, sizeof msg);
        msg.type = PROTO_MATCH_END;
        msg.u.end = m->end;
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            if (m->fighter[f].slot >= 0 && !m->fighter[f].gone)
                sv_send_end(ms, m->fighter[f].slot, m->fighter[f].serial, i, &msg);
        for (int k = 0; k < m->spectators; k++)
            sv_send_end(ms, m->spectator_slot[k], m->spectator_serial[k], i, &msg);
        sv_match_log(ms, NULL, "match %lld: %s after %u ticks (worst tick lateness %u us)%s",
                     (long long)m->id, m->end.text, m->end.ticks, m->end.worst_late_us,
                     s->ok ? ", stored" : "");
        m->phase = SV_MATCH_FREE;
        return;
    }
}

/* ---- ticks ---- */

/* Fighter f's input for the tick about to be stepped. */
static uint8_t sv_input_for(SvFighter *f, uint32_t tick)
{
    if (f->held[tick % SV_INPUT_RING] == tick + 1) {
        f->last = f->input[tick % SV_INPUT_RING];
        return f->last;
    }
    if (!f->bot)
        f->repeated++; /* a bot has none before its first decision: that is no loss */
    return f->last;
}

static void sv_step(SvMatches *ms, SvMatch *m, double now)
{
    uint8_t in[MATCH_FIGHTERS];
    uint32_t tick = m->st.tick;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        in[f] = sv_input_for(&m->fighter[f], tick);
    match_step(&m->setup, &m->st, in, NULL);
    replay_record(m->replay, in, &m->st);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        if (m->fighter[f].bot)
            sv_bot_decide(m, f);
    sv_snapshot(ms, m);
    if (m->st.phase == MATCH_OVER || m->st.tick >= MATCH_MAX_TICKS) {
        sv_end(ms, m, PROTO_OUTCOME_FINISHED, -1, NULL);
        return;
    }
    double silence = ms->forfeit_ms / 1000.0;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const SvFighter *fi = &m->fighter[f];
        if (!fi->bot && now - fi->heard > silence) {
            char how[64];
            snprintf(how, sizeof how, "sent no input for %d ms", ms->forfeit_ms);
            sv_forfeit(ms, m, f, how, 0);
            return;
        }
    }
}

void sv_match_tick(SvMatches *ms, double late)
{
    double now = sv_match_now(ms);
    ms->live = 0;
    for (int i = 0; i < ms->capacity; i++) {
        SvMatch *m = &ms->match[i];
        switch (m->phase) {
        case SV_MATCH_LEAD:
        case SV_MATCH_RUNNING:
            ms->live++;
            if (late > m->worst_late_s)
                m->worst_late_s = late;
            if (m->phase == SV_MATCH_LEAD && --m->lead > 0)
                break;
            m->phase = SV_MATCH_RUNNING;
            sv_step(ms, m, now);
            break;
        case SV_MATCH_STORING:
            if (m->record_waits)
                m->record_waits = sv_record(ms, m, 0) != 0;
            break;
        default: break;
        }
    }
}

/* ---- inputs ---- */

/* An error about one of p's inputs, at most SV_INPUT_ERRORS_PER_S a second. */
static void sv_input_error(SvMatches *ms, const SvMatchConn *c, SvSeat *seat, uint8_t code,
                           const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static void sv_input_error(SvMatches *ms, const SvMatchConn *c, SvSeat *seat, uint8_t code,
                           const char *fmt, ...)
{
    if (!sv_bucket_take(&seat->input_errors, SV_INPUT_ERRORS_PER_S, SV_INPUT_ERRORS_PER_S,
                        sv_match_now(ms))) {
        seat->input_errors_lost++;
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    ms->im.refuse(ms->im.ctx, c->slot, c->serial, PROTO_INPUT, 0, code, fmt, ap);
    va_end(ap);
}

void sv_match_input(SvMatches *ms, const SvMatchConn *c, const ProtoInput *in)
{
    SvSeat *seat = sv_seat(ms, c);
    SvMatch *m = sv_match_of(ms, seat);
    if (!m) {
        sv_input_error(ms, c, seat, PROTO_E_STATE,
                       "input outside a match: there is no match in progress");
        return;
    }
    if (seat->side == PROTO_SIDE_SPECTATOR) {
        sv_input_error(ms, c, seat, PROTO_E_DENIED,
                       "you are watching match %lld: a spectator's inputs are refused",
                       (long long)m->id);
        return;
    }
    if (in->match_id != (uint64_t)m->id) {
        sv_input_error(ms, c, seat, PROTO_E_DENIED, "you fight in match %lld, not in match %llu",
                       (long long)m->id, (unsigned long long)in->match_id);
        return;
    }
    if (m->phase == SV_MATCH_STORING)
        return; /* over: the last inputs in flight are worth nothing */
    SvFighter *f = &m->fighter[seat->side];
    double now = sv_match_now(ms);
    if (!sv_bucket_take(&f->budget, SV_INPUT_PER_TICK * SV_TICK_HZ, SV_INPUT_BURST, now)) {
        f->over_budget++;
        if (now - f->budget_told >= 1.0) {
            f->budget_told = now;
            sv_input_error(ms, c, seat, PROTO_E_RATE,
                           "over %d input messages a tick: %ld dropped so far (they do not stop "
                           "the match)",
                           SV_INPUT_PER_TICK, f->over_budget);
        }
        return;
    }
    f->heard = now;
    uint32_t cur = m->st.tick;
    if (in->tick >= cur + SV_INPUT_AHEAD_TICKS) {
        sv_input_error(ms, c, seat, PROTO_E_RANGE,
                       "an input for tick %u is %u ticks ahead of match %lld (at tick %u); at "
                       "most %d",
                       in->tick, in->tick - cur, (long long)m->id, cur, SV_INPUT_AHEAD_TICKS - 1);
        return;
    }
    if (in->tick + SV_INPUT_BEHIND_TICKS < cur) {
        sv_input_error(ms, c, seat, PROTO_E_RANGE,
                       "an input for tick %u is %u ticks behind match %lld (at tick %u)", in->tick,
                       cur - in->tick, (long long)m->id, cur);
        return;
    }
    if (in->tick < cur) {
        f->late++;
        return;
    }
    for (unsigned k = 0; k < in->count && k <= in->tick; k++) {
        uint32_t t = in->tick - k;
        if (t < cur)
            break;
        if (f->held[t % SV_INPUT_RING] == t + 1)
            continue; /* the first one wins */
        f->input[t % SV_INPUT_RING] = in->input[k];
        f->held[t % SV_INPUT_RING] = t + 1;
    }
    if (in->tick + 1 > f->input_next)
        f->input_next = in->tick + 1;
}

/* ---- watch, leave, the live list ---- */

/* Whether c may see m: every match but one that uses a private attack, which
 * only its players see (on any connection of theirs); db_match_visible is the
 * same rule for stored matches. */
static int sv_match_visible(const SvMatch *m, const SvMatchConn *c)
{
    if (!m->uses_private)
        return 1;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        if (c->player > 0 && m->fighter[f].player == c->player)
            return 1;
    return 0;
}

static void sv_watch_match(SvMatches *ms, const SvMatchConn *c, const ProtoMsg *req,
                           int stored_match)
{
    int64_t id = (int64_t)req->u.watch.id;
    SvSeat *seat = sv_seat(ms, c);
    if (seat->match || seat->waiting) {
        sv_match_refuse(ms, c, PROTO_WATCH, req->request_id, PROTO_E_STATE,
                        "queued, watching or fighting already: leave first");
        return;
    }
    for (int i = 0; i < ms->capacity; i++) {
        SvMatch *m = &ms->match[i];
        if ((m->phase != SV_MATCH_LEAD && m->phase != SV_MATCH_RUNNING) || m->id != id ||
            !sv_match_visible(m, c))
            continue;
        if (m->spectators == SV_SPECTATORS_MAX) {
            sv_match_refuse(ms, c, PROTO_WATCH, req->request_id, PROTO_E_LIMIT,
                            "match %lld has %d spectators already", (long long)id,
                            SV_SPECTATORS_MAX);
            return;
        }
        m->spectator_slot[m->spectators] = c->slot;
        m->spectator_serial[m->spectators] = c->serial;
        m->spectators++;
        seat->match = i + 1;
        seat->side = PROTO_SIDE_SPECTATOR;
        sv_ok(ms, c, req->request_id);
        sv_send_start(ms, c, m, PROTO_SIDE_SPECTATOR);
        sv_match_log(ms, c, "watch #%u: match %lld (%d watching)", req->request_id, (long long)id,
                     m->spectators);
        return;
    }
    /* A match c may not see gets the words of one that never was. */
    sv_match_refuse(ms, c, PROTO_WATCH, req->request_id, PROTO_E_NOT_FOUND,
                    "there is no live match %lld%s", (long long)id,
                    stored_match ? " (it is over: get its replay)" : "");
}

static void sv_unwatch(SvMatch *m, const SvMatchConn *c)
{
    for (int k = 0; k < m->spectators; k++)
        if (m->spectator_slot[k] == c->slot && m->spectator_serial[k] == c->serial) {
            m->spectators--;
            m->spectator_slot[k] = m->spectator_slot[m->spectators];
            m->spectator_serial[k] = m->spectator_serial[m->spectators];
            return;
        }
}

static void sv_leave(SvMatches *ms, const SvMatchConn *c, const ProtoMsg *req)
{
    SvSeat *seat = sv_seat(ms, c);
    SvMatch *m = sv_match_of(ms, seat);
    if (seat->waiting) {
        sv_unqueue(ms, c);
        seat->waiting = 0;
    } else if (m && seat->side == PROTO_SIDE_SPECTATOR) {
        sv_unwatch(m, c);
        seat->match = 0;
    } else if (m && m->phase != SV_MATCH_STORING) {
        sv_forfeit(ms, m, seat->side, "conceded", 0);
    } else if (m) {
        sv_match_refuse(ms, c, PROTO_LEAVE, req->request_id, PROTO_E_STATE,
                        "match %lld is over: its end is on its way", (long long)m->id);
        return;
    } else {
        sv_match_refuse(ms, c, PROTO_LEAVE, req->request_id, PROTO_E_STATE,
                        "nothing to leave: not queued, watching or fighting");
        return;
    }
    sv_ok(ms, c, req->request_id);
}

static void sv_live_list(SvMatches *ms, const SvMatchConn *c, const ProtoMsg *req)
{
    ProtoMsg *out = &ms->out;
    memset(out, 0, sizeof *out);
    out->type = PROTO_MATCH_LIST_OK;
    out->request_id = req->request_id;
    ProtoMatchListOk *ok = &out->u.match_list_ok;
    uint64_t before = req->u.match_list.before_id ? req->u.match_list.before_id : UINT64_MAX;
    /* Newest first: the highest ids below before, one page. */
    for (int n = 0; n < req->u.match_list.limit; n++) {
        const SvMatch *best = NULL;
        for (int i = 0; i < ms->capacity; i++) {
            const SvMatch *m = &ms->match[i];
            if ((m->phase == SV_MATCH_LEAD || m->phase == SV_MATCH_RUNNING) &&
                (uint64_t)m->id < before && (!best || m->id > best->id) && sv_match_visible(m, c))
                best = m;
        }
        if (!best)
            break;
        ProtoMatchInfo *in = &ok->entry[ok->count++];
        in->match_id = (uint64_t)best->id;
        in->live = 1;
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            snprintf(in->name[f], sizeof in->name[f], "%s", best->fighter[f].name);
            in->result.rounds_won[f] = (uint8_t)best->st.fighter[f].rounds_won;
        }
        in->result.winner = -1;
        in->result.outcome = PROTO_OUTCOME_UNFINISHED;
        in->result.reason = PROTO_END_NONE;
        in->started_at = (uint64_t)best->started_at;
        in->ticks = best->st.tick;
        in->spectators = (uint16_t)best->spectators;
        before = (uint64_t)best->id;
    }
    sv_match_send(ms, c, out);
}

void sv_match_request(SvMatches *ms, const SvMatchConn *c, const ProtoMsg *req, int stored_match)
{
    switch (req->type) {
    case PROTO_WATCH: sv_watch_match(ms, c, req, stored_match); break;
    case PROTO_LEAVE: sv_leave(ms, c, req); break;
    case PROTO_MATCH_LIST: sv_live_list(ms, c, req); break;
    default: break;
    }
}

void sv_match_gone(SvMatches *ms, const SvMatchConn *c)
{
    SvSeat *seat = sv_seat_of(ms, c->slot, c->serial);
    if (!seat)
        return; /* never queued, watched or fought */
    if (seat->waiting) {
        sv_unqueue(ms, c);
        seat->waiting = 0;
    }
    SvMatch *m = sv_match_of(ms, seat);
    seat->match = 0;
    if (!m)
        return;
    if (seat->side == PROTO_SIDE_SPECTATOR) {
        sv_unwatch(m, c);
        return;
    }
    if (m->phase == SV_MATCH_STORING) {
        m->fighter[seat->side].gone = 1;
        return;
    }
    sv_forfeit(ms, m, seat->side, "left", 1);
}

int sv_match_stop(SvMatches *ms)
{
    int waiting = 0;
    for (int i = 0; i < ms->capacity; i++) {
        SvMatch *m = &ms->match[i];
        if (m->phase == SV_MATCH_LEAD || m->phase == SV_MATCH_RUNNING)
            sv_end(ms, m, PROTO_OUTCOME_UNFINISHED, -1, "the server stopped");
        else if (m->phase == SV_MATCH_STORING && m->record_waits)
            m->record_waits = sv_record(ms, m, 0) != 0;
        waiting += m->phase == SV_MATCH_STORING;
    }
    return waiting;
}

int sv_match_storing(const SvMatches *ms)
{
    int n = 0;
    for (int i = 0; i < ms->capacity; i++)
        n += ms->match[i].phase == SV_MATCH_STORING;
    return n;
}
