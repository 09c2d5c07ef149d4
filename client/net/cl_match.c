/* cl_match: the match session of a connection (see cl_match.h): what
 * cl_poll files into it, the clock, and the inputs. */
#define _POSIX_C_SOURCE 200809L
#include "net/cl_match.h"

#include "net/cl_net.h"
#include "io/replay_text.h"
#include "io/rig_file.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* How fast the clock may let the server's tick 0 move later, in seconds per
 * second: a server that keeps running late is followed, slowly; the earliest
 * arrival otherwise sets the clock. */
#define CL_CLOCK_DRIFT 0.01

double cl_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cl_match_busy(const ClMatch *m, Err *e)
{
    if (m->phase == CL_MATCH_QUEUED)
        return err_set(e, ERR_STATE, "already asked for a match: wait for it, or leave");
    if (m->phase == CL_MATCH_LIVE)
        return err_set(e, ERR_STATE, "match %llu is on: leave it first",
                       (unsigned long long)m->start.match_id);
    return ERR_OK;
}

/* Sends req for the session and waits for the match in QUEUED. */
static uint32_t cl_match_ask(ClNet *c, ProtoMsg *req, Err *e)
{
    if (cl_match_busy(&c->match, e))
        return 0;
    uint32_t id = cl_request(c, req, e);
    if (!id)
        return 0;
    /* The match before is forgotten: its snapshots are not this one's. */
    ClMatch *m = &c->match;
    memset(m, 0, sizeof *m);
    m->phase = CL_MATCH_QUEUED;
    m->request_id = id;
    m->asked_at = cl_now_s();
    if (req->type == PROTO_QUEUE)
        m->asked = req->u.queue;
    else
        m->watch_id = (int64_t)req->u.watch.id;
    return id;
}

uint32_t cl_queue(ClNet *c, const ProtoQueue *q, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_QUEUE;
    req->u.queue = *q;
    return cl_match_ask(c, req, e);
}

uint32_t cl_watch(ClNet *c, int64_t match_id, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_WATCH;
    req->u.watch.id = (uint64_t)match_id;
    return cl_match_ask(c, req, e);
}

uint32_t cl_leave(ClNet *c, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_LEAVE;
    uint32_t id = cl_request(c, req, e);
    if (!id)
        return 0;
    ClMatch *m = &c->match;
    /* A queue or a watch ends here; a fight ends with the match_end of the
     * forfeit (and a match made just before the leave arrived comes in, and
     * ends, the same way). */
    if (m->phase == CL_MATCH_QUEUED || (m->phase == CL_MATCH_LIVE && m->side > 1))
        m->phase = CL_MATCH_NONE;
    return id;
}

const ClMatch *cl_match(const ClNet *c)
{
    return &c->match;
}

void cl_match_done(ClNet *c)
{
    ClMatch *m = &c->match;
    if (m->phase == CL_MATCH_OVER || m->phase == CL_MATCH_QUEUED || m->phase == CL_MATCH_FAILED) {
        m->phase = CL_MATCH_NONE;
        m->request_id = 0; /* what comes for it now, nothing asked for */
    }
}

const ClSnapshot *cl_match_snapshot(const ClNet *c, int age)
{
    const ClMatch *m = &c->match;
    if (age < 0 || age >= m->snap_count)
        return NULL;
    return &m->snap[(m->snap_head - age + CL_SNAPSHOTS) % CL_SNAPSHOTS];
}

const MatchState *cl_match_state(const ClNet *c)
{
    const ClSnapshot *s = cl_match_snapshot(c, 0);
    return s ? &s->state : &c->match.initial;
}

double cl_match_server_tick(const ClNet *c)
{
    const ClMatch *m = &c->match;
    if (m->phase != CL_MATCH_LIVE && m->phase != CL_MATCH_OVER)
        return 0.0;
    /* The earliest arrivals are the least delayed: t0 is tick 0 as seen
     * through the fastest path; half the ping brings it to the server's now. */
    return (cl_now_s() - m->t0) * RULES_TICK_HZ + cl_ping_ms(c) * 0.5e-3 * RULES_TICK_HZ;
}

uint32_t cl_match_next_tick(const ClNet *c)
{
    const ClMatch *m = &c->match;
    double t = floor(cl_match_server_tick(c)) + m->start.input_delay;
    /* No input is due past the rules' last tick, whatever the clock says. */
    double last = m->phase == CL_MATCH_LIVE || m->phase == CL_MATCH_OVER
                      ? (double)cl_check_max_ticks(&m->start.options)
                      : 0.0;
    if (t > last)
        t = last;
    return t > 0.0 ? (uint32_t)t : 0u;
}

int cl_match_input(ClNet *c, uint32_t tick, uint8_t bits, Err *e)
{
    ClMatch *m = &c->match;
    if (m->phase != CL_MATCH_LIVE || m->side > 1)
        return err_set(e, ERR_STATE, "not fighting a match");
    if (tick < m->input_next)
        return err_set(e, ERR_INVALID, "tick %u has its input already (the next is %u)", tick,
                       m->input_next);
    if (tick - m->input_next > CL_INPUT_RING / 2)
        return err_set(e, ERR_RANGE, "tick %u is %u ticks past the next input (%u); at most %d",
                       tick, tick - m->input_next, m->input_next, CL_INPUT_RING / 2);
    uint8_t held = m->input_next ? m->input[(m->input_next - 1) % CL_INPUT_RING] : 0;
    for (uint32_t t = m->input_next; t < tick; t++)
        m->input[t % CL_INPUT_RING] = held;
    m->input[tick % CL_INPUT_RING] = (uint8_t)(bits & INPUT_ALL);
    m->input_next = tick + 1;
    ProtoMsg *msg = &c->scratch;
    memset(msg, 0, sizeof *msg);
    msg->type = PROTO_INPUT;
    msg->u.input.match_id = m->start.match_id;
    msg->u.input.tick = tick;
    msg->u.input.count =
        (uint8_t)(m->input_next < PROTO_INPUT_HISTORY ? m->input_next : PROTO_INPUT_HISTORY);
    for (unsigned k = 0; k < msg->u.input.count; k++)
        msg->u.input.input[k] = m->input[(tick - k) % CL_INPUT_RING];
    size_t len;
    int rc = proto_encode(msg, c->buf, sizeof c->buf, &len, e);
    if (!rc)
        rc = cl_send_raw(c, c->buf, len, PROTO_CHANNEL_TICK, e);
    if (!rc)
        m->inputs_sent++;
    return rc;
}

double cl_match_loss(const ClNet *c)
{
    const ClMatch *m = &c->match;
    if (m->snap_count == 0)
        return 0.0;
    uint32_t newest = cl_match_snapshot(c, 0)->tick;
    uint32_t first = m->first_tick;
    int window = newest - first + 1 < CL_LOSS_WINDOW ? (int)(newest - first + 1) : CL_LOSS_WINDOW;
    int got = 0;
    for (int k = 0; k < window; k++)
        got += (int)((m->seen >> k) & 1u);
    return window > 0 ? 1.0 - (double)got / window : 0.0;
}

/* ---- what cl_poll files ---- */

const Rig *cl_match_rig(ClNet *c, Err *e)
{
    if (!c->rig_loaded) {
        if (rig_load_builtin(&c->rig, e))
            return NULL;
        c->rig_loaded = 1;
    }
    return &c->rig;
}

/* The session gives up on the match: the server broke its rules. */
static void cl_match_fail(ClMatch *m, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void cl_match_fail(ClMatch *m, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->bad_msg, sizeof m->bad_msg, fmt, ap);
    va_end(ap);
    m->phase = CL_MATCH_FAILED;
    m->bad++;
}

/* Builds the match's setup from match_start, as the server did. */
static int cl_match_setup(ClNet *c, Err *e)
{
    ClMatch *m = &c->match;
    const ProtoMatchStart *s = &m->start;
    if (!cl_match_rig(c, e))
        return ERR_INTERNAL;
    if (s->sim_version != RULES_SIM_VERSION || s->rig_digest != rig_digest(&c->rig))
        return err_set(e, ERR_VERSION,
                       "the server plays simulation version %u with rig digest %016llx, this "
                       "client version %d with %016llx: update one of them",
                       s->sim_version, (unsigned long long)s->rig_digest, RULES_SIM_VERSION,
                       (unsigned long long)rig_digest(&c->rig));
    static Loadout lo[MATCH_FIGHTERS]; /* a ClNet is one thread's; this is a scratch */
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        lo[f].count = s->loadout_count[f];
        for (int i = 0; i < lo[f].count; i++)
            lo[f].attack[i] = s->loadout[f][i];
    }
    int rc = match_setup(&m->setup, &c->rig, lo, &s->options, e);
    if (rc)
        return err_prefix(e, "match %llu", (unsigned long long)s->match_id);
    if (m->setup.digest != s->setup_digest)
        return err_set(e, ERR_VERSION,
                       "match %llu: the setup's digest here is %016llx, the server's %016llx",
                       (unsigned long long)s->match_id, (unsigned long long)m->setup.digest,
                       (unsigned long long)s->setup_digest);
    match_start(&m->setup, &m->initial);
    return ERR_OK;
}

static void cl_match_begin(ClNet *c, const ProtoMatchStart *s, double now)
{
    ClMatch *m = &c->match;
    /* Only a session that asked: queued, or just out of the queue (a match
     * made as the leave went is still this session's). */
    if (m->phase != CL_MATCH_QUEUED && !(m->phase == CL_MATCH_NONE && m->request_id)) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg,
                 "a match_start of match %llu that nothing asked for: dropped",
                 (unsigned long long)s->match_id);
        return;
    }
    Err e;
    if (cl_check_start(s, m->watch_id, &m->asked, &e)) {
        m->start = *s;
        cl_match_fail(m, "match_start: %s", e.msg);
        return;
    }
    uint32_t request = m->request_id;
    ProtoQueue asked = m->asked;
    int64_t watch_id = m->watch_id;
    double asked_at = m->asked_at;
    memset(m, 0, sizeof *m);
    m->request_id = request;
    m->asked = asked;
    m->watch_id = watch_id;
    m->asked_at = asked_at;
    m->phase = CL_MATCH_LIVE;
    m->start = *s;
    m->side = s->side;
    m->started = now;
    m->t0 = now + (double)s->lead_ticks / RULES_TICK_HZ - (double)s->tick / RULES_TICK_HZ;
    m->clock_at = now;
    /* Its end is due within its lead-in and every tick it can have (a busy
     * server runs late: a quarter more), and the margin. */
    double rest = (double)(s->lead_ticks + cl_check_max_ticks(&s->options) - s->tick);
    m->give_up_at = now + 1.25 * rest / RULES_TICK_HZ + CL_MATCH_MARGIN_S;
    if (cl_match_setup(c, &e)) {
        m->setup_ok = 0;
        snprintf(m->bad_msg, sizeof m->bad_msg, "%s", e.msg);
    } else {
        m->setup_ok = 1;
    }
}

static void cl_match_snapshot_in(ClNet *c, const ProtoSnapshot *s, double now)
{
    ClMatch *m = &c->match;
    if (m->phase != CL_MATCH_LIVE || s->match_id != m->start.match_id)
        return; /* a match left, or a datagram of the one before */
    uint32_t most = cl_check_max_ticks(&m->start.options);
    if (s->tick > most) {
        cl_match_fail(m, "match %llu: a snapshot of tick %u, past the %u ticks its rules allow",
                      (unsigned long long)s->match_id, s->tick, most);
        return;
    }
    const ClSnapshot *newest = cl_match_snapshot(c, 0);
    if (newest && s->tick <= newest->tick) {
        m->stale++;
        return;
    }
    ClSnapshot *slot = &m->snap[(m->snap_head + 1) % CL_SNAPSHOTS];
    Err e;
    if (!m->setup_ok) {
        m->bad++;
        return;
    }
    if (match_deserialize(&m->setup, s->state, PROTO_STATE_BYTES, &slot->state, &e)) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg, "snapshot of tick %u: %s", s->tick, e.msg);
        return;
    }
    uint64_t hash = match_hash(&slot->state);
    if (hash != s->hash || slot->state.tick != s->tick) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg,
                 "snapshot of tick %u: its state is of tick %u and hashes to %016llx, not the "
                 "%016llx it carries",
                 s->tick, slot->state.tick, (unsigned long long)hash, (unsigned long long)s->hash);
        return;
    }
    slot->tick = s->tick;
    slot->hash = s->hash;
    slot->input_next[0] = s->input_next[0];
    slot->input_next[1] = s->input_next[1];
    slot->arrived = now;
    m->snap_head = (m->snap_head + 1) % CL_SNAPSHOTS;
    if (m->snap_count < CL_SNAPSHOTS)
        m->snap_count++;
    if (!newest) {
        m->first_tick = s->tick;
        m->seen = 1;
    } else {
        uint32_t gap = s->tick - newest->tick;
        m->seen = gap >= 64 ? 1u : (m->seen << gap) | 1u;
    }
    m->snapshots++;
    double t0 = now - (double)s->tick / RULES_TICK_HZ;
    /* Ahead by a few ticks at most per snapshot: a client that stalled
     * catches up over a few, and no server can make the clock leap (and the
     * inputs with it). */
    double jump = m->t0 - (double)CL_CLOCK_JUMP_TICKS / RULES_TICK_HZ;
    if (t0 < jump)
        t0 = jump;
    double drifted = m->t0 + (now - m->clock_at) * CL_CLOCK_DRIFT;
    m->t0 = t0 < drifted ? t0 : drifted;
    m->clock_at = now;
}

void cl_match_file(ClNet *c, const ProtoMsg *msg, double now)
{
    ClMatch *m = &c->match;
    switch (msg->type) {
    case PROTO_MATCH_START: cl_match_begin(c, &msg->u.start, now); break;
    case PROTO_SNAPSHOT: cl_match_snapshot_in(c, &msg->u.snapshot, now); break;
    case PROTO_MATCH_END:
        if (m->phase != CL_MATCH_LIVE || msg->u.end.match_id != m->start.match_id)
            break;
        if (msg->u.end.ticks > cl_check_max_ticks(&m->start.options)) {
            cl_match_fail(m, "match %llu: a match_end after %u ticks, past the %u its rules allow",
                          (unsigned long long)m->start.match_id, msg->u.end.ticks,
                          cl_check_max_ticks(&m->start.options));
            break;
        }
        m->end = msg->u.end;
        cl_check_text(m->end.text, sizeof m->end.text);
        m->phase = CL_MATCH_OVER;
        break;
    case PROTO_ERROR:
        m->last_error = msg->u.error;
        cl_check_text(m->last_error.text, sizeof m->last_error.text);
        m->errors++;
        break;
    default: break;
    }
}

void cl_match_reply(ClNet *c, const ProtoMsg *msg)
{
    ClMatch *m = &c->match;
    if (msg->type != PROTO_ERROR)
        return;
    m->last_error = msg->u.error;
    cl_check_text(m->last_error.text, sizeof m->last_error.text);
    m->errors++;
    if (m->phase == CL_MATCH_QUEUED)
        m->phase = CL_MATCH_NONE;
}

void cl_match_expire(ClNet *c, double now)
{
    ClMatch *m = &c->match;
    /* A server bot's match and a watch start at once; a player may wait as
     * long as it takes for another. */
    int at_once = m->watch_id > 0 || m->asked.mode == PROTO_QUEUE_BOT;
    if (m->phase == CL_MATCH_QUEUED && at_once && now > m->asked_at + CL_MATCH_START_S) {
        if (m->watch_id > 0)
            cl_match_fail(m, "no match_start within %.0f s of the watch of match %lld",
                          CL_MATCH_START_S, (long long)m->watch_id);
        else
            cl_match_fail(m, "no match_start within %.0f s of the queue against bot \"%s\"",
                          CL_MATCH_START_S, m->asked.bot);
    } else if (m->phase == CL_MATCH_LIVE && now > m->give_up_at) {
        cl_match_fail(m,
                      "match %llu outlived its rules (%u ticks at most): no match_end %.0f s "
                      "after its match_start; given up",
                      (unsigned long long)m->start.match_id, cl_check_max_ticks(&m->start.options),
                      now - m->started);
    }
}

void cl_match_info_result(const ProtoMatchInfo *m, char *out, size_t cap)
{
    if (m->live) {
        snprintf(out, cap, "live (%u watching)", m->spectators);
        return;
    }
    int won[MATCH_FIGHTERS] = {m->result.rounds_won[0], m->result.rounds_won[1]};
    const char *names[MATCH_FIGHTERS] = {m->name[0], m->name[1]};
    replay_result_text(m->result.winner, won, names, out, cap);
    size_t used = strlen(out);
    if (used < cap)
        snprintf(out + used, cap - used, " (%s)", replay_outcome_name(m->result.outcome));
}

void cl_match_info_when(const ProtoMatchInfo *m, char *out, size_t cap)
{
    time_t t = (time_t)m->started_at;
    struct tm tm;
    if (cap == 0)
        return;
    if (!gmtime_r(&t, &tm) || strftime(out, cap, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        snprintf(out, cap, "?");
}
