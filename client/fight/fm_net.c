/* fm_net: a match on a fightd, fought or watched (see fm_net.h). */
#include "fight/fm_net.h"

#include "sim/input.h"
#include "base/mem.h"
#include "io/stock.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static FmNet *fm_net_of(FmSource *src)
{
    return (FmNet *)src;
}

static void fm_net_status(FmNet *m, int error, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void fm_net_status(FmNet *m, int error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->src.status, sizeof m->src.status, fmt, ap);
    va_end(ap);
    m->src.status_error = error;
}

static void fm_net_fail(FmNet *m, const char *fmt, const char *why)
{
    m->state = FM_NET_FAILED;
    fm_net_status(m, 1, fmt, why);
}

/* What the player waits for, in words. */
static void fm_net_waiting(FmNet *m)
{
    if (m->desc.watch > 0)
        fm_net_status(m, 0, "asking %s to watch match %lld...", m->desc.net->server,
                      (long long)m->desc.watch);
    else if (m->desc.queue.mode == PROTO_QUEUE_BOT)
        fm_net_status(m, 0, "starting a match against the server's bot \"%s\"...",
                      m->desc.queue.bot);
    else
        fm_net_status(m, 0, "in the queue on %s: waiting for another player (Esc to leave)",
                      m->desc.net->server);
}

static int fm_net_ask(FmNet *m, Err *e)
{
    m->request = m->desc.watch > 0 ? cl_watch(m->desc.net, m->desc.watch, e)
                                   : cl_queue(m->desc.net, &m->desc.queue, e);
    if (!m->request)
        return e->code ? e->code : ERR_STATE;
    m->state = FM_NET_WAITING;
    fm_net_waiting(m);
    return ERR_OK;
}

/* match_start: the server's setup, the sides, the names. */
static void fm_net_begin(FmNet *m, const ClMatch *cm)
{
    m->setup = cm->setup;
    m->last = cm->initial;
    int side = cm->side;
    m->src.me = side == PROTO_SIDE_SPECTATOR ? -1 : side;
    snprintf(m->src.match_id, sizeof m->src.match_id, "%llu",
             (unsigned long long)cm->start.match_id);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        if (f == m->src.me)
            snprintf(m->src.name[f], sizeof m->src.name[f], "you");
        else
            snprintf(m->src.name[f], sizeof m->src.name[f], "%s", cm->start.name[f]);
    }
    fm_predict_init(&m->predict, &m->setup, m->src.me >= 0 ? m->src.me : 0);
    /* Joined late (watching): the prediction starts from the state now. */
    m->predict.auth = m->predict.head = m->predict.prev = m->last;
    fm_timeline_reset(&m->timeline);
    fm_timeline_push(&m->timeline, &m->last, cl_now_s());
    m->src.events.reset = 1;
    m->src.status[0] = '\0';
    m->state = FM_NET_LIVE;
    m->lead = 0;
    m->lead_at = 0;
    m->matches++;
}

/* The step from `from` to `to`, when `to` is the next tick: its events, if
 * stepping with the inputs `to` holds gives the server's state. */
static void fm_net_events(FmNet *m, const MatchState *from, const MatchState *to, uint64_t hash)
{
    if (to->tick != from->tick + 1 || from->phase == MATCH_OVER)
        return;
    MatchState st = *from;
    uint8_t in[MATCH_FIGHTERS];
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        in[f] = (uint8_t)(to->fighter[f].held & INPUT_ALL);
    MatchEvents ev;
    match_step(&m->setup, &st, in, &ev);
    if (match_hash(&st) == hash)
        fm_events_push(&m->src.events, to->tick, &ev);
}

/* The snapshots newer than the last one taken, oldest first. */
static void fm_net_snapshots(FmNet *m)
{
    ClNet *c = m->desc.net;
    const ClMatch *cm = cl_match(c);
    for (int age = cm->snap_count - 1; age >= 0; age--) {
        const ClSnapshot *s = cl_match_snapshot(c, age);
        if (!s || s->tick <= m->last.tick)
            continue;
        fm_net_events(m, &m->last, &s->state, s->hash);
        if (m->src.me >= 0 && s->tick > 0 && s->input_next[m->src.me] < s->tick) {
            /* The server stepped tick - 1 without our input: send earlier. */
            m->short_ticks++;
            if (m->lead < FM_NET_LEAD_MAX && s->tick >= m->lead_at + FM_NET_LEAD_EVERY) {
                m->lead++;
                m->lead_at = s->tick;
            }
        }
        if (m->src.me >= 0) {
            /* Where the fighter is drawn now: between prev and head at the
             * server's tick (as present draws it). */
            double t = cl_match_server_tick(c);
            float alpha = (float)(t - (double)m->predict.prev.tick);
            alpha = alpha < 0.0f ? 0.0f : (alpha > 1.0f ? 1.0f : alpha);
            fm_predict_snapshot(&m->predict, &s->state, alpha);
        }
        fm_timeline_push(&m->timeline, &s->state, s->arrived);
        m->last = s->state;
    }
}

/* match_end: the state shown is the end. A finished match's last snapshot
 * came before it (reliably: docs/protocol.md), and the prediction took it;
 * a forfeit's last snapshots may be lost: stepped to with the inputs held,
 * and (the simulation never plays a forfeit) marked over with the server's
 * result. */
static void fm_net_end(FmNet *m, const ClMatch *cm)
{
    m->end = cm->end;
    m->state = FM_NET_OVER;
    MatchState st = m->last;
    while (st.phase != MATCH_OVER && st.tick < m->end.ticks) {
        uint8_t in[MATCH_FIGHTERS];
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            in[f] = (uint8_t)(st.fighter[f].held & INPUT_ALL);
        MatchEvents ev;
        match_step(&m->setup, &st, in, &ev);
        fm_events_push(&m->src.events, st.tick, &ev);
    }
    if (match_hash(&st) == m->end.final_hash)
        m->last = st;
    if (m->last.phase != MATCH_OVER) {
        m->last.phase = MATCH_OVER;
        m->last.winner = m->end.result.winner;
    }
    if (m->end.result.outcome == PROTO_OUTCOME_FORFEIT)
        fm_net_status(m, 1, "forfeit: %s", m->end.text);
    else if (m->end.result.outcome == PROTO_OUTCOME_UNFINISHED)
        fm_net_status(m, 1, "the server stopped the match: %s", m->end.text);
    else
        m->src.status[0] = '\0';
}

static int fm_net_advance(FmSource *src, double now_s, uint8_t input, Err *e)
{
    (void)now_s;
    FmNet *m = fm_net_of(src);
    ClNet *c = m->desc.net;
    if (m->state == FM_NET_FAILED)
        return 0;
    Err pe;
    if (cl_poll(c, 0, &pe) < 0) {
        if (m->state == FM_NET_LIVE)
            fm_net_fail(m, "connection lost: %s; the match is forfeited", pe.msg);
        else
            fm_net_fail(m, "connection lost: %s", pe.msg);
        return 0;
    }
    if (m->request) {
        int rc = cl_reply(c, m->request, PROTO_OK, NULL, &pe);
        if (rc != CL_PENDING)
            m->request = 0;
        if (rc != CL_PENDING && rc != ERR_OK) {
            fm_net_fail(m, "the server refused: %s", pe.msg);
            return 0;
        }
    }
    const ClMatch *cm = cl_match(c);
    if (cm->phase == CL_MATCH_FAILED) {
        /* The server broke the match's rules (cl_match.h's "Trust"). */
        fm_net_fail(m, "the match is given up: %s", cm->bad_msg);
        return 0;
    }
    if (m->state == FM_NET_WAITING) {
        if (cm->phase == CL_MATCH_NONE && cm->last_error.code && !m->request) {
            fm_net_fail(m, "the server refused: %s", cm->last_error.text);
            return 0;
        }
        if (cm->phase != CL_MATCH_LIVE && cm->phase != CL_MATCH_OVER)
            return 0;
        if (!cm->setup_ok) {
            fm_net_fail(m, "the match cannot be shown: %s", cm->bad_msg);
            return 0;
        }
        fm_net_begin(m, cm);
    }
    if (m->state != FM_NET_LIVE)
        return 0;
    fm_net_snapshots(m);
    int taken = 0;
    if (src->me >= 0 && cm->phase == CL_MATCH_LIVE) {
        uint32_t due = cl_match_next_tick(c);
        if (due > 0)
            due += (uint32_t)m->lead;
        if (due >= cm->input_next) {
            taken = (int)(due - cm->input_next) + 1;
            uint8_t bits = (uint8_t)(input & INPUT_ALL);
            int rc = cl_match_input(c, due, bits, e);
            if (rc)
                return rc;
            fm_predict_input(&m->predict, due, bits);
            m->input_ticks += (uint32_t)taken;
            m->last_input = bits;
        }
    }
    if (cm->phase == CL_MATCH_OVER)
        fm_net_end(m, cm);
    return taken;
}

static void fm_net_present(FmSource *src, double now_s, FmPresent *out)
{
    FmNet *m = fm_net_of(src);
    float dt = (float)(now_s - m->last_present_s);
    m->last_present_s = now_s;
    if (m->state != FM_NET_LIVE) {
        fm_view_between(&m->setup, &m->last, &m->last, 1.0f, out);
        return;
    }
    const MatchState *from, *to;
    float alpha;
    if (fm_timeline_sample(&m->timeline, cl_now_s() - FM_NET_INTERP_S, &from, &to, &alpha)) {
        from = to = &m->last;
        alpha = 1.0f;
    }
    fm_view_between(&m->setup, from, to, alpha, out);
    int me = src->me;
    if (me < 0)
        return;
    /* The player's fighter at the server's tick now, predicted. */
    double t = cl_match_server_tick(m->desc.net);
    if (t > 0.0)
        fm_predict_advance(&m->predict, (uint32_t)floor(t) + 1);
    float a = (float)(t - (double)m->predict.prev.tick);
    a = a < 0.0f ? 0.0f : (a > 1.0f ? 1.0f : a);
    fm_predict_view(&m->predict, a, dt, &out->fighter[me]);
    out->state.fighter[me] = out->fighter[me].fighter;
}

static void fm_net_link(const FmSource *src, FmLink *out)
{
    const FmNet *m = (const FmNet *)src;
    memset(out, 0, sizeof *out);
    out->online = m->state != FM_NET_FAILED;
    out->ping_ms = (float)cl_ping_ms(m->desc.net);
    out->loss_pct = (float)(cl_match_loss(m->desc.net) * 100.0);
}

static int fm_net_rematch(FmSource *src, double now_s, Err *e)
{
    (void)now_s;
    FmNet *m = fm_net_of(src);
    if (m->desc.watch > 0)
        return err_set(e, ERR_STATE, "watching: no rematch (the players choose)");
    if (m->state == FM_NET_FAILED && !m->desc.net->connected)
        return err_set(e, ERR_STATE, "the connection is gone: no rematch");
    if (m->state == FM_NET_LIVE || m->state == FM_NET_WAITING)
        return err_set(e, ERR_STATE, "the match is still on");
    cl_match_done(m->desc.net);
    return fm_net_ask(m, e);
}

static void fm_net_close(FmSource *src)
{
    FmNet *m = fm_net_of(src);
    ClNet *c = m->desc.net;
    if (!c)
        return;
    int phase = cl_match(c)->phase;
    if (c->connected && (phase == CL_MATCH_QUEUED || phase == CL_MATCH_LIVE)) {
        /* Leaving concedes: the server ends the match and stores it. */
        uint32_t id = cl_leave(c, NULL);
        if (id)
            cl_forget(c, id);
        cl_poll(c, 0, NULL);
    }
    if (m->request)
        cl_forget(c, m->request);
    m->request = 0;
    if (m->desc.own_net) {
        cl_close(c);
        mem_free(c);
    }
    m->desc.net = NULL;
}

static const FmSourceOps fm_net_ops = {
    "network", fm_net_advance, fm_net_present, fm_net_link, fm_net_rematch, NULL, fm_net_close,
};

int fm_net_open(FmNet *m, const FmNetDesc *desc, Err *e)
{
    memset(m, 0, sizeof *m);
    m->desc = *desc;
    m->src.ops = &fm_net_ops;
    m->src.setup = &m->setup;
    m->src.me = desc->watch > 0 ? -1 : 0;
    snprintf(m->src.name[0], sizeof m->src.name[0], "%s", desc->watch > 0 ? "fighter 0" : "you");
    snprintf(m->src.name[1], sizeof m->src.name[1], "%s",
             desc->watch > 0                       ? "fighter 1"
             : desc->queue.mode == PROTO_QUEUE_BOT ? "the server's bot"
                                                   : "the next player");
    /* A stand-in until match_start: the stock loadouts at tick 0. */
    Loadout *lo = mem_alloc(sizeof(Loadout) * MATCH_FIGHTERS);
    int rc = lo ? stock_loadout(desc->rig, &lo[0], e)
                : err_set(e, ERR_NOMEM, "out of memory for the match");
    if (!rc) {
        lo[1] = lo[0];
        MatchOptions o;
        memset(&o, 0, sizeof o);
        rc = match_setup(&m->setup, desc->rig, lo, &o, e);
    }
    mem_free(lo);
    if (!rc) {
        match_start(&m->setup, &m->last);
        fm_predict_init(&m->predict, &m->setup, 0);
        fm_timeline_reset(&m->timeline);
        rc = fm_net_ask(m, e);
    }
    if (rc) {
        fm_net_close(&m->src);
        return rc;
    }
    return ERR_OK;
}

int fm_net_ensure_loadout(ClNet *net, const Rig *rig, int *gave, Err *e)
{
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    *gave = 0;
    int rc = cl_loadout_get(net, ids, &n, e);
    if (rc || n > 0)
        return rc;
    Loadout *stock = mem_alloc(sizeof *stock);
    if (!stock)
        return err_set(e, ERR_NOMEM, "out of memory for the stock loadout");
    rc = stock_loadout(rig, stock, e);
    for (int i = 0; !rc && i < stock->count; i++)
        if ((rc = cl_attack_save(net, 0, 1, &stock->attack[i], &ids[i], NULL, e)))
            err_prefix(e, "saving the stock attack \"%s\"", stock->attack[i].name);
    if (!rc)
        rc = cl_loadout_set(net, ids, stock->count, e);
    mem_free(stock);
    if (!rc)
        *gave = 1;
    return rc;
}
