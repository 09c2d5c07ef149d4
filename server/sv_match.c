/* sv_match: the queue, the live matches, their ticks, inputs, snapshots,
 * spectators, forfeits and records (see sv_match.h). */
#define _POSIX_C_SOURCE 200809L
#include "server/sv_match.h"

#include "sim/botmatch.h"
#include "base/mem.h"
#include "io/rig_file.h"
#include "io/stock.h"
#include "server/sv.h"

#include <sodium.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* ---- set-up ---- */

int sv_match_init(Sv *sv, int capacity, Db *db, Err *e)
{
    SvMatches *ms = &sv->matches;
    memset(ms, 0, sizeof *ms);
    ms->capacity = capacity;
    ms->nbots = stock_bot_count();
    ms->match = mem_calloc((size_t)capacity, sizeof *ms->match);
    ms->replays = mem_calloc((size_t)capacity, sizeof *ms->replays);
    ms->waiting = mem_calloc((size_t)capacity, sizeof *ms->waiting);
    ms->bot = mem_calloc((size_t)(ms->nbots ? ms->nbots : 1), sizeof *ms->bot);
    ms->blob = mem_alloc(REPLAY_MAX_BYTES);
    ms->snap = mem_alloc(PROTO_MAX_MESSAGE);
    if (!ms->match || !ms->replays || !ms->waiting || !ms->bot || !ms->blob || !ms->snap) {
        sv_match_free(sv);
        return err_set(e, ERR_NOMEM, "out of memory for %d match slots", capacity);
    }
    for (int i = 0; i < capacity; i++)
        ms->match[i].replay = &ms->replays[i];
    int rc = rig_load_builtin(&ms->rig, e);
    if (!rc)
        rc = stock_loadout(&ms->rig, &ms->stock, e);
    for (int i = 0; !rc && i < ms->nbots; i++)
        rc = stock_bot_compile(stock_bot_name(i), &ms->bot[i], e);
    if (!rc)
        rc = db_match_next_id(db, &ms->next_id, e);
    if (rc)
        sv_match_free(sv);
    return rc;
}

void sv_match_free(Sv *sv)
{
    SvMatches *ms = &sv->matches;
    mem_free(ms->match);
    mem_free(ms->replays);
    mem_free(ms->waiting);
    mem_free(ms->bot);
    mem_free(ms->blob);
    mem_free(ms->snap);
    memset(ms, 0, sizeof *ms);
}

/* ---- who is where ---- */

static SvMatch *sv_match_of(Sv *sv, const SvPeer *p)
{
    return p->match > 0 ? &sv->matches.match[p->match - 1] : NULL;
}

static SvPeer *sv_fighter_peer(Sv *sv, const SvFighter *f)
{
    return f->slot >= 0 && !f->gone ? sv_peer_of(sv, f->slot, f->serial) : NULL;
}

/* Is player (on any connection) queued, watching or in a match? */
static int sv_player_busy(Sv *sv, int64_t player, int64_t *match_id)
{
    for (int i = 0; i < sv->npeers; i++) {
        const SvPeer *q = &sv->peer[i];
        if (!q->peer || q->player != player)
            continue;
        if (q->match) {
            *match_id = sv->matches.match[q->match - 1].id;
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
static void sv_snapshot(Sv *sv, SvMatch *m)
{
    ProtoMsg *msg = &sv->out;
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
    if (proto_encode(msg, sv->matches.snap, PROTO_MAX_MESSAGE, &len, NULL))
        return;
    int last = m->st.phase == MATCH_OVER || m->st.tick >= MATCH_MAX_TICKS;
    int channel = last ? PROTO_CHANNEL_RELIABLE : PROTO_CHANNEL_TICK;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        SvPeer *p = sv_fighter_peer(sv, &m->fighter[f]);
        if (p)
            sv_send_on(p, channel, sv->matches.snap, len);
    }
    for (int i = 0; i < m->spectators; i++) {
        SvPeer *p = sv_peer_of(sv, m->spectator_slot[i], m->spectator_serial[i]);
        if (p)
            sv_send_on(p, channel, sv->matches.snap, len);
    }
}

/* match_start for p, as side (a fighter's, or PROTO_SIDE_SPECTATOR). */
static void sv_send_start(Sv *sv, SvPeer *p, const SvMatch *m, int side)
{
    ProtoMsg *msg = &sv->out;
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
    sv_send(sv, p, msg);
}

/* ---- records ---- */

/* The match's row: at its start (live, a replay of no ticks) or its end. */
static int sv_record(Sv *sv, SvMatch *m, int live)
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
        rec.ended_at = (int64_t)time(NULL);
        rec.ticks = m->end.ticks;
        rec.worst_late_us = m->end.worst_late_us;
        rec.final_hash = m->end.final_hash;
    }
    size_t len = 0;
    Err e;
    if (replay_encode(r, sv->matches.blob, REPLAY_MAX_BYTES, &len, &e)) {
        sv_log(sv, NULL, "BUG: match %lld's replay does not encode: %s", (long long)m->id, e.msg);
        return 0; /* nothing to wait for */
    }
    return sv_job(sv, NULL, SV_JOB_MATCH, &rec, sizeof rec, sv->matches.blob, len);
}

/* ---- beginning ---- */

static SvMatch *sv_free_match(Sv *sv)
{
    for (int i = 0; i < sv->matches.capacity; i++)
        if (sv->matches.match[i].phase == SV_MATCH_FREE)
            return &sv->matches.match[i];
    return NULL;
}

static void sv_fighter_init(SvFighter *f, const SvPeer *p, int64_t player, const char *name)
{
    memset(f, 0, sizeof *f);
    f->slot = p ? (int)(p - p->sv->peer) : -1;
    f->serial = p ? p->serial : 0;
    f->player = player;
    snprintf(f->name, sizeof f->name, "%s", name);
    f->heard = sv_now();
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
static int sv_begin(Sv *sv, SvMatch *m, const Loadout lo[MATCH_FIGHTERS], int rounds_to_win,
                    int round_seconds, Err *e)
{
    MatchOptions o;
    memset(&o, 0, sizeof o);
    o.rounds_to_win = rounds_to_win;
    o.round_ticks = round_seconds * SV_TICK_HZ;
    randombytes_buf(&o.seed, sizeof o.seed);
    int rc = match_setup(&m->setup, &sv->matches.rig, lo, &o, e);
    if (rc) {
        m->phase = SV_MATCH_FREE;
        return rc;
    }
    m->id = sv->matches.next_id++;
    m->phase = SV_MATCH_LEAD;
    m->lead = SV_LEAD_TICKS;
    m->started_at = (int64_t)time(NULL);
    m->spectators = 0;
    m->worst_late_s = 0.0;
    m->record_waits = 0;
    memset(&m->end, 0, sizeof m->end);
    match_start(&m->setup, &m->st);
    sv->matches.started++;
    /* The row first (with the loadouts as played), then the replay proper. */
    if (sv_record(sv, m, 1))
        sv_log(sv, NULL, "match %lld: the storage thread is behind: its row is written at its end",
               (long long)m->id);
    replay_begin(m->replay, &m->setup);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        SvFighter *fi = &m->fighter[f];
        if (fi->bot) {
            script_bot_init(&fi->bot_state, fi->bot, botmatch_seed(o.seed, f));
            sv_bot_decide(m, f); /* ticks before the delay are 0 */
        }
        SvPeer *p = sv_fighter_peer(sv, fi);
        if (p) {
            p->match = (int)(m - sv->matches.match) + 1;
            p->side = f;
            p->waiting = 0;
            sv_send_start(sv, p, m, f);
        }
    }
    sv_log(sv, NULL, "match %lld: %s vs %s (first to %d rounds of %d s)", (long long)m->id,
           m->fighter[0].name, m->fighter[1].name, m->setup.options.rounds_to_win,
           m->setup.options.round_ticks / SV_TICK_HZ);
    return ERR_OK;
}

static void sv_ok(Sv *sv, SvPeer *p, uint32_t request_id)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_OK;
    m.request_id = request_id;
    sv_send(sv, p, &m);
}

void sv_match_queue(Sv *sv, SvPeer *p, int64_t player, const char *name, uint32_t request_id,
                    const SvTicket *t)
{
    const ProtoQueue *q = &t->queue;
    int64_t busy_id = 0;
    if (p->match || p->waiting || sv_player_busy(sv, player, &busy_id)) {
        if (p->match && sv_match_of(sv, p)->phase == SV_MATCH_STORING)
            sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_STATE,
                      "match %lld is over and being stored: queue again after its match_end",
                      (long long)sv_match_of(sv, p)->id);
        else if (busy_id)
            sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_STATE,
                      "\"%s\" is in match %lld already (one match at a time)", name,
                      (long long)busy_id);
        else
            sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_STATE,
                      "\"%s\" is queued already (one match at a time)", name);
        return;
    }
    if (q->rounds_to_win > RULES_ROUNDS_TO_WIN_MAX ||
        q->round_seconds > RULES_ROUND_MAX_TICKS / RULES_TICK_HZ) {
        sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_RANGE,
                  "rounds_to_win %u or round_seconds %u out of range (0 or 1 .. %d; 0 or 1 .. %d)",
                  q->rounds_to_win, q->round_seconds, RULES_ROUNDS_TO_WIN_MAX,
                  RULES_ROUND_MAX_TICKS / RULES_TICK_HZ);
        return;
    }
    Loadout lo[MATCH_FIGHTERS];
    Err e;
    if (q->mode == PROTO_QUEUE_BOT) {
        int bot = -1;
        for (int i = 0; i < sv->matches.nbots; i++)
            if (strcmp(stock_bot_name(i), q->bot) == 0)
                bot = i;
        if (bot < 0) {
            char names[256];
            stock_bot_names(names, sizeof names);
            sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_NOT_FOUND,
                      "there is no stock bot \"%s\" (the stock bots: %s)", q->bot, names);
            return;
        }
        SvMatch *m = sv_free_match(sv);
        if (!m) {
            sv_refuse(sv, p, PROTO_QUEUE, request_id, PROTO_E_LIMIT, "every match slot is taken");
            return;
        }
        sv_fighter_init(&m->fighter[0], p, player, name);
        sv_fighter_init(&m->fighter[1], NULL, 0, "");
        snprintf(m->fighter[1].name, sizeof m->fighter[1].name, SV_BOT_PREFIX "%s", q->bot);
        m->fighter[1].bot = &sv->matches.bot[bot];
        m->uses_private = t->uses_private;
        lo[0] = t->loadout;
        lo[1] = sv->matches.stock;
        sv_ok(sv, p, request_id);
        if (sv_begin(sv, m, lo, q->rounds_to_win, q->round_seconds, &e))
            sv_refuse(sv, p, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
        return;
    }
    /* Against a player: the first who waits for the same rules. */
    SvMatches *ms = &sv->matches;
    for (int i = 0; i < ms->nwaiting; i++) {
        SvWaiting *w = &ms->waiting[i];
        SvPeer *other = sv_peer_of(sv, w->slot, w->serial);
        if (!other || w->rounds_to_win != q->rounds_to_win ||
            w->round_seconds != q->round_seconds || w->player == player)
            continue;
        SvMatch *m = sv_free_match(sv);
        if (!m)
            break;
        sv_fighter_init(&m->fighter[0], other, w->player, w->name);
        sv_fighter_init(&m->fighter[1], p, player, name);
        m->uses_private = w->uses_private || t->uses_private;
        lo[0] = w->loadout;
        lo[1] = t->loadout;
        other->waiting = 0;
        *w = ms->waiting[--ms->nwaiting];
        sv_ok(sv, p, request_id);
        if (sv_begin(sv, m, lo, q->rounds_to_win, q->round_seconds, &e)) {
            sv_refuse(sv, p, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
            sv_refuse(sv, other, PROTO_QUEUE, 0, PROTO_E_INVALID, "%s", e.msg);
        }
        return;
    }
    SvWaiting *w = &ms->waiting[ms->nwaiting++];
    w->slot = (int)(p - sv->peer);
    w->serial = p->serial;
    w->player = player;
    snprintf(w->name, sizeof w->name, "%s", name);
    w->rounds_to_win = q->rounds_to_win;
    w->round_seconds = q->round_seconds;
    w->loadout = t->loadout;
    w->uses_private = t->uses_private;
    p->waiting = 1;
    sv_log(sv, p->addr, "queue #%u: \"%s\" waits for an opponent", request_id, name);
    sv_ok(sv, p, request_id);
}

static void sv_unqueue(Sv *sv, const SvPeer *p)
{
    SvMatches *ms = &sv->matches;
    for (int i = 0; i < ms->nwaiting; i++)
        if (ms->waiting[i].slot == (int)(p - sv->peer) && ms->waiting[i].serial == p->serial) {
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
static void sv_end(Sv *sv, SvMatch *m, int outcome, int winner, const char *why)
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
    m->record_waits = sv_record(sv, m, 0) != 0;
    SvMatches *ms = &sv->matches;
    ms->finished++;
    ms->forfeits += outcome == PROTO_OUTCOME_FORFEIT;
    ms->unfinished += outcome == PROTO_OUTCOME_UNFINISHED;
}

/* f leaves m (its connection gone, conceded, silent): a forfeit, the other
 * wins unless it is gone too. A fighter still connected hears the end. */
static void sv_forfeit(Sv *sv, SvMatch *m, int f, const char *how, int gone)
{
    if (gone)
        m->fighter[f].gone = 1;
    int other = 1 - f;
    int winner = m->fighter[other].gone ? -1 : other;
    char why[96];
    snprintf(why, sizeof why, "%s %s", m->fighter[f].name, how);
    sv_end(sv, m, PROTO_OUTCOME_FORFEIT, winner, why);
}

void sv_match_stored(Sv *sv, const SvStored *s)
{
    if (s->live)
        return; /* the start's row: the end's will say */
    for (int i = 0; i < sv->matches.capacity; i++) {
        SvMatch *m = &sv->matches.match[i];
        if (m->phase != SV_MATCH_STORING || m->id != s->match_id || m->record_waits)
            continue;
        m->end.stored = (uint8_t)(s->ok ? 1 : 0);
        if (!s->ok) {
            size_t used = strlen(m->end.text);
            snprintf(m->end.text + used, sizeof m->end.text - used, " (not stored: %s)", s->text);
            sv->matches.not_stored++;
        }
        ProtoMsg msg;
        memset(&msg, 0, sizeof msg);
        msg.type = PROTO_MATCH_END;
        msg.u.end = m->end;
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            SvPeer *p = sv_fighter_peer(sv, &m->fighter[f]);
            if (p && p->match == i + 1) {
                sv_send(sv, p, &msg);
                p->match = 0;
            }
        }
        for (int k = 0; k < m->spectators; k++) {
            SvPeer *p = sv_peer_of(sv, m->spectator_slot[k], m->spectator_serial[k]);
            if (p && p->match == i + 1) {
                sv_send(sv, p, &msg);
                p->match = 0;
            }
        }
        sv_log(sv, NULL, "match %lld: %s after %u ticks (worst tick lateness %u us)%s",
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

static void sv_step(Sv *sv, SvMatch *m, double now)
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
    sv_snapshot(sv, m);
    if (m->st.phase == MATCH_OVER || m->st.tick >= MATCH_MAX_TICKS) {
        sv_end(sv, m, PROTO_OUTCOME_FINISHED, -1, NULL);
        return;
    }
    double silence = sv->limits.forfeit_ms / 1000.0;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const SvFighter *fi = &m->fighter[f];
        if (!fi->bot && now - fi->heard > silence) {
            char how[64];
            snprintf(how, sizeof how, "sent no input for %d ms", sv->limits.forfeit_ms);
            sv_forfeit(sv, m, f, how, 0);
            return;
        }
    }
}

void sv_match_tick(Sv *sv, double late)
{
    double now = sv_now();
    sv->matches.live = 0;
    for (int i = 0; i < sv->matches.capacity; i++) {
        SvMatch *m = &sv->matches.match[i];
        switch (m->phase) {
        case SV_MATCH_LEAD:
        case SV_MATCH_RUNNING:
            sv->matches.live++;
            if (late > m->worst_late_s)
                m->worst_late_s = late;
            if (m->phase == SV_MATCH_LEAD && --m->lead > 0)
                break;
            m->phase = SV_MATCH_RUNNING;
            sv_step(sv, m, now);
            break;
        case SV_MATCH_STORING:
            if (m->record_waits)
                m->record_waits = sv_record(sv, m, 0) != 0;
            break;
        default: break;
        }
    }
}

/* ---- inputs ---- */

/* An error about one of p's inputs, at most SV_INPUT_ERRORS_PER_S a second. */
static void sv_input_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_input_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    if (!sv_bucket_take(&p->input_errors, SV_INPUT_ERRORS_PER_S, SV_INPUT_ERRORS_PER_S, sv_now())) {
        p->input_errors_lost++;
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    sv_vrefuse(sv, p, PROTO_INPUT, 0, code, fmt, ap);
    va_end(ap);
}

void sv_match_input(Sv *sv, SvPeer *p, const ProtoInput *in)
{
    SvMatch *m = sv_match_of(sv, p);
    if (!m) {
        sv_input_error(sv, p, PROTO_E_STATE,
                       "input outside a match: there is no match in progress");
        return;
    }
    if (p->side == PROTO_SIDE_SPECTATOR) {
        sv_input_error(sv, p, PROTO_E_DENIED,
                       "you are watching match %lld: a spectator's inputs are refused",
                       (long long)m->id);
        return;
    }
    if (in->match_id != (uint64_t)m->id) {
        sv_input_error(sv, p, PROTO_E_DENIED, "you fight in match %lld, not in match %llu",
                       (long long)m->id, (unsigned long long)in->match_id);
        return;
    }
    if (m->phase == SV_MATCH_STORING)
        return; /* over: the last inputs in flight are worth nothing */
    SvFighter *f = &m->fighter[p->side];
    double now = sv_now();
    if (!sv_bucket_take(&f->budget, SV_INPUT_PER_TICK * SV_TICK_HZ, SV_INPUT_BURST, now)) {
        f->over_budget++;
        if (now - f->budget_told >= 1.0) {
            f->budget_told = now;
            sv_input_error(sv, p, PROTO_E_RATE,
                           "over %d input messages a tick: %ld dropped so far (they do not stop "
                           "the match)",
                           SV_INPUT_PER_TICK, f->over_budget);
        }
        return;
    }
    f->heard = now;
    uint32_t cur = m->st.tick;
    if (in->tick >= cur + SV_INPUT_AHEAD_TICKS) {
        sv_input_error(sv, p, PROTO_E_RANGE,
                       "an input for tick %u is %u ticks ahead of match %lld (at tick %u); at "
                       "most %d",
                       in->tick, in->tick - cur, (long long)m->id, cur, SV_INPUT_AHEAD_TICKS - 1);
        return;
    }
    if (in->tick + SV_INPUT_BEHIND_TICKS < cur) {
        sv_input_error(sv, p, PROTO_E_RANGE,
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

/* Whether p may see m: every match but one that uses a private attack, which
 * only its players see (on any connection of theirs); db_match_visible is the
 * same rule for stored matches. */
static int sv_match_visible(const SvMatch *m, const SvPeer *p)
{
    if (!m->uses_private)
        return 1;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        if (p->player > 0 && m->fighter[f].player == p->player)
            return 1;
    return 0;
}

static void sv_watch_match(Sv *sv, SvPeer *p, const ProtoMsg *req, int stored_match)
{
    int64_t id = (int64_t)req->u.watch.id;
    if (p->match || p->waiting) {
        sv_refuse(sv, p, PROTO_WATCH, req->request_id, PROTO_E_STATE,
                  "queued, watching or fighting already: leave first");
        return;
    }
    for (int i = 0; i < sv->matches.capacity; i++) {
        SvMatch *m = &sv->matches.match[i];
        if ((m->phase != SV_MATCH_LEAD && m->phase != SV_MATCH_RUNNING) || m->id != id ||
            !sv_match_visible(m, p))
            continue;
        if (m->spectators == SV_SPECTATORS_MAX) {
            sv_refuse(sv, p, PROTO_WATCH, req->request_id, PROTO_E_LIMIT,
                      "match %lld has %d spectators already", (long long)id, SV_SPECTATORS_MAX);
            return;
        }
        m->spectator_slot[m->spectators] = (int)(p - sv->peer);
        m->spectator_serial[m->spectators] = p->serial;
        m->spectators++;
        p->match = i + 1;
        p->side = PROTO_SIDE_SPECTATOR;
        sv_ok(sv, p, req->request_id);
        sv_send_start(sv, p, m, PROTO_SIDE_SPECTATOR);
        sv_log(sv, p->addr, "watch #%u: match %lld (%d watching)", req->request_id, (long long)id,
               m->spectators);
        return;
    }
    /* A match p may not see gets the words of one that never was. */
    sv_refuse(sv, p, PROTO_WATCH, req->request_id, PROTO_E_NOT_FOUND,
              "there is no live match %lld%s", (long long)id,
              stored_match ? " (it is over: get its replay)" : "");
}

static void sv_unwatch(SvMatch *m, const SvPeer *p)
{
    for (int k = 0; k < m->spectators; k++)
        if (m->spectator_slot[k] == (int)(p - p->sv->peer) && m->spectator_serial[k] == p->serial) {
            m->spectators--;
            m->spectator_slot[k] = m->spectator_slot[m->spectators];
            m->spectator_serial[k] = m->spectator_serial[m->spectators];
            return;
        }
}

static void sv_leave(Sv *sv, SvPeer *p, const ProtoMsg *req)
{
    SvMatch *m = sv_match_of(sv, p);
    if (p->waiting) {
        sv_unqueue(sv, p);
        p->waiting = 0;
    } else if (m && p->side == PROTO_SIDE_SPECTATOR) {
        sv_unwatch(m, p);
        p->match = 0;
    } else if (m && m->phase != SV_MATCH_STORING) {
        sv_forfeit(sv, m, p->side, "conceded", 0);
    } else if (m) {
        sv_refuse(sv, p, PROTO_LEAVE, req->request_id, PROTO_E_STATE,
                  "match %lld is over: its end is on its way", (long long)m->id);
        return;
    } else {
        sv_refuse(sv, p, PROTO_LEAVE, req->request_id, PROTO_E_STATE,
                  "nothing to leave: not queued, watching or fighting");
        return;
    }
    sv_ok(sv, p, req->request_id);
}

static void sv_live_list(Sv *sv, SvPeer *p, const ProtoMsg *req)
{
    ProtoMsg *out = &sv->out;
    memset(out, 0, sizeof *out);
    out->type = PROTO_MATCH_LIST_OK;
    out->request_id = req->request_id;
    ProtoMatchListOk *ok = &out->u.match_list_ok;
    uint64_t before = req->u.match_list.before_id ? req->u.match_list.before_id : UINT64_MAX;
    /* Newest first: the highest ids below before, one page. */
    for (int n = 0; n < req->u.match_list.limit; n++) {
        const SvMatch *best = NULL;
        for (int i = 0; i < sv->matches.capacity; i++) {
            const SvMatch *m = &sv->matches.match[i];
            if ((m->phase == SV_MATCH_LEAD || m->phase == SV_MATCH_RUNNING) &&
                (uint64_t)m->id < before && (!best || m->id > best->id) && sv_match_visible(m, p))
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
    sv_send(sv, p, out);
}

void sv_match_request(Sv *sv, SvPeer *p, const ProtoMsg *req, int stored_match)
{
    switch (req->type) {
    case PROTO_WATCH: sv_watch_match(sv, p, req, stored_match); break;
    case PROTO_LEAVE: sv_leave(sv, p, req); break;
    case PROTO_MATCH_LIST: sv_live_list(sv, p, req); break;
    default: break;
    }
}

void sv_match_gone(Sv *sv, SvPeer *p)
{
    if (p->waiting) {
        sv_unqueue(sv, p);
        p->waiting = 0;
    }
    SvMatch *m = sv_match_of(sv, p);
    p->match = 0;
    if (!m)
        return;
    if (p->side == PROTO_SIDE_SPECTATOR) {
        sv_unwatch(m, p);
        return;
    }
    if (m->phase == SV_MATCH_STORING) {
        m->fighter[p->side].gone = 1;
        return;
    }
    sv_forfeit(sv, m, p->side, "left", 1);
}

int sv_match_stop(Sv *sv)
{
    int waiting = 0;
    for (int i = 0; i < sv->matches.capacity; i++) {
        SvMatch *m = &sv->matches.match[i];
        if (m->phase == SV_MATCH_LEAD || m->phase == SV_MATCH_RUNNING)
            sv_end(sv, m, PROTO_OUTCOME_UNFINISHED, -1, "the server stopped");
        else if (m->phase == SV_MATCH_STORING && m->record_waits)
            m->record_waits = sv_record(sv, m, 0) != 0;
        waiting += m->phase == SV_MATCH_STORING;
    }
    return waiting;
}

int sv_match_storing(const Sv *sv)
{
    int n = 0;
    for (int i = 0; i < sv->matches.capacity; i++)
        n += sv->matches.match[i].phase == SV_MATCH_STORING;
    return n;
}
