/* cl_match: the match session's state machine (see cl_match.h): what a
 * message does to it, its clock, and its inputs. No socket and no clock of
 * its own: cl_net gives it both. */
#define _POSIX_C_SOURCE 200809L
#include "net/cl_match.h"

#include "net/cl_check.h"
#include "io/replay_text.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* How fast the clock may let the server's tick 0 move later, in seconds per
 * second: a server that keeps running late is followed, slowly; the earliest
 * arrival otherwise sets the clock. */
#define CL_CLOCK_DRIFT 0.01

int clm_busy(const ClMatch *m, Err *e)
{
    if (m->phase == CL_MATCH_QUEUED)
        return err_set(e, ERR_STATE, "already asked for a match: wait for it, or leave");
    if (m->phase == CL_MATCH_LIVE)
        return err_set(e, ERR_STATE, "match %llu is on: leave it first",
                       (unsigned long long)m->start.match_id);
    return ERR_OK;
}

void clm_asked(ClMatch *m, const ProtoMsg *req, uint32_t id, double now)
{
    /* The match before is forgotten: its snapshots are not this one's. */
    memset(m, 0, sizeof *m);
    m->phase = CL_MATCH_QUEUED;
    m->request_id = id;
    m->asked_at = now;
    if (req->type == PROTO_QUEUE)
        m->asked = req->u.queue;
    else
        m->watch_id = (int64_t)req->u.watch.id;
}

void clm_left(ClMatch *m)
{
    /* A queue or a watch ends here; a fight ends with the match_end of the
     * forfeit (and a match made just before the leave arrived comes in, and
     * ends, the same way). */
    if (m->phase == CL_MATCH_QUEUED || (m->phase == CL_MATCH_LIVE && m->side > 1))
        m->phase = CL_MATCH_NONE;
}

void clm_done(ClMatch *m)
{
    if (m->phase == CL_MATCH_OVER || m->phase == CL_MATCH_QUEUED || m->phase == CL_MATCH_FAILED) {
        m->phase = CL_MATCH_NONE;
        m->request_id = 0; /* what comes for it now, nothing asked for */
    }
}

const ClSnapshot *clm_snapshot(const ClMatch *m, int age)
{
    if (age < 0 || age >= m->snap_count)
        return NULL;
    return &m->snap[(m->snap_head - age + CL_SNAPSHOTS) % CL_SNAPSHOTS];
}

const MatchState *clm_state(const ClMatch *m)
{
    const ClSnapshot *s = clm_snapshot(m, 0);
    return s ? &s->state : &m->initial;
}

double clm_server_tick(const ClMatch *m, double now, double ping_ms)
{
    if (m->phase != CL_MATCH_LIVE && m->phase != CL_MATCH_OVER)
        return 0.0;
    /* The earliest arrivals are the least delayed: t0 is tick 0 as seen
     * through the fastest path; half the ping brings it to the server's now. */
    return (now - m->t0) * RULES_TICK_HZ + ping_ms * 0.5e-3 * RULES_TICK_HZ;
}

uint32_t clm_next_tick(const ClMatch *m, double now, double ping_ms)
{
    double t = floor(clm_server_tick(m, now, ping_ms)) + m->start.input_delay;
    /* No input is due past the rules' last tick, whatever the clock says. */
    double last = m->phase == CL_MATCH_LIVE || m->phase == CL_MATCH_OVER
                      ? (double)cl_check_max_ticks(&m->start.options)
                      : 0.0;
    if (t > last)
        t = last;
    return t > 0.0 ? (uint32_t)t : 0u;
}

int clm_input(ClMatch *m, uint32_t tick, uint8_t bits, ProtoMsg *out, Err *e)
{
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
    memset(out, 0, sizeof *out);
    out->type = PROTO_INPUT;
    out->u.input.match_id = m->start.match_id;
    out->u.input.tick = tick;
    out->u.input.count =
        (uint8_t)(m->input_next < PROTO_INPUT_HISTORY ? m->input_next : PROTO_INPUT_HISTORY);
    for (unsigned k = 0; k < out->u.input.count; k++)
        out->u.input.input[k] = m->input[(tick - k) % CL_INPUT_RING];
    return ERR_OK;
}

double clm_loss(const ClMatch *m)
{
    if (m->snap_count == 0)
        return 0.0;
    uint32_t newest = clm_snapshot(m, 0)->tick;
    uint32_t first = m->first_tick;
    int window = newest - first + 1 < CL_LOSS_WINDOW ? (int)(newest - first + 1) : CL_LOSS_WINDOW;
    int got = 0;
    for (int k = 0; k < window; k++)
        got += (int)((m->seen >> k) & 1u);
    return window > 0 ? 1.0 - (double)got / window : 0.0;
}

/* ---- what arrives ---- */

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

/* Builds the match's setup from match_start on rig, as the server did. */
static int cl_match_setup(ClMatch *m, const Rig *rig, Err *e)
{
    const ProtoMatchStart *s = &m->start;
    if (!rig)
        return err_set(e, ERR_INTERNAL, "match %llu: the built-in rig did not load",
                       (unsigned long long)s->match_id);
    if (s->sim_version != RULES_SIM_VERSION || s->rig_digest != rig_digest(rig))
        return err_set(e, ERR_VERSION,
                       "the server plays simulation version %u with rig digest %016llx, this "
                       "client version %d with %016llx: update one of them",
                       s->sim_version, (unsigned long long)s->rig_digest, RULES_SIM_VERSION,
                       (unsigned long long)rig_digest(rig));
    Loadout lo[MATCH_FIGHTERS]; /* about 1 KB */
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        lo[f].count = s->loadout_count[f];
        for (int i = 0; i < lo[f].count; i++)
            lo[f].attack[i] = s->loadout[f][i];
    }
    int rc = match_setup(&m->setup, rig, lo, &s->options, e);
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

static ClMatchEvent cl_match_begin(ClMatch *m, const ProtoMatchStart *s, const Rig *rig, double now)
{
    /* Only a session that asked: queued, or just out of the queue (a match
     * made as the leave went is still this session's). */
    if (m->phase != CL_MATCH_QUEUED && !(m->phase == CL_MATCH_NONE && m->request_id)) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg,
                 "a match_start of match %llu that nothing asked for: dropped",
                 (unsigned long long)s->match_id);
        return CLM_BAD;
    }
    Err e;
    if (cl_check_start(s, m->watch_id, &m->asked, &e)) {
        m->start = *s;
        cl_match_fail(m, "match_start: %s", e.msg);
        return CLM_FAILED;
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
    if (cl_match_setup(m, rig, &e)) {
        m->setup_ok = 0;
        snprintf(m->bad_msg, sizeof m->bad_msg, "%s", e.msg);
    } else {
        m->setup_ok = 1;
    }
    return CLM_STARTED;
}

static ClMatchEvent cl_match_snapshot_in(ClMatch *m, const ProtoSnapshot *s, double now)
{
    if (m->phase != CL_MATCH_LIVE || s->match_id != m->start.match_id)
        return CLM_NONE; /* a match left, or a datagram of the one before */
    uint32_t most = cl_check_max_ticks(&m->start.options);
    if (s->tick > most) {
        cl_match_fail(m, "match %llu: a snapshot of tick %u, past the %u ticks its rules allow",
                      (unsigned long long)s->match_id, s->tick, most);
        return CLM_FAILED;
    }
    const ClSnapshot *newest = clm_snapshot(m, 0);
    if (newest && s->tick <= newest->tick) {
        m->stale++;
        return CLM_STALE;
    }
    ClSnapshot *slot = &m->snap[(m->snap_head + 1) % CL_SNAPSHOTS];
    Err e;
    if (!m->setup_ok) {
        m->bad++;
        return CLM_BAD;
    }
    if (match_deserialize(&m->setup, s->state, PROTO_STATE_BYTES, &slot->state, &e)) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg, "snapshot of tick %u: %s", s->tick, e.msg);
        return CLM_BAD;
    }
    uint64_t hash = match_hash(&slot->state);
    if (hash != s->hash || slot->state.tick != s->tick) {
        m->bad++;
        snprintf(m->bad_msg, sizeof m->bad_msg,
                 "snapshot of tick %u: its state is of tick %u and hashes to %016llx, not the "
                 "%016llx it carries",
                 s->tick, slot->state.tick, (unsigned long long)hash, (unsigned long long)s->hash);
        return CLM_BAD;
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
    return CLM_SNAPSHOT;
}

/* An error about the match, kept (its text escaped) and counted. */
static void cl_match_error(ClMatch *m, const ProtoError *err)
{
    m->last_error = *err;
    cl_check_text(m->last_error.text, sizeof m->last_error.text);
    m->errors++;
}

ClMatchEvent clm_file(ClMatch *m, const ProtoMsg *msg, const Rig *rig, double now)
{
    switch (msg->type) {
    case PROTO_MATCH_START: return cl_match_begin(m, &msg->u.start, rig, now);
    case PROTO_SNAPSHOT: return cl_match_snapshot_in(m, &msg->u.snapshot, now);
    case PROTO_MATCH_END:
        if (m->phase != CL_MATCH_LIVE || msg->u.end.match_id != m->start.match_id)
            return CLM_NONE;
        if (msg->u.end.ticks > cl_check_max_ticks(&m->start.options)) {
            cl_match_fail(m, "match %llu: a match_end after %u ticks, past the %u its rules allow",
                          (unsigned long long)m->start.match_id, msg->u.end.ticks,
                          cl_check_max_ticks(&m->start.options));
            return CLM_FAILED;
        }
        m->end = msg->u.end;
        cl_check_text(m->end.text, sizeof m->end.text);
        m->phase = CL_MATCH_OVER;
        return CLM_ENDED;
    case PROTO_ERROR: cl_match_error(m, &msg->u.error); return CLM_ERROR;
    default: return CLM_NONE;
    }
}

ClMatchEvent clm_reply(ClMatch *m, const ProtoMsg *msg)
{
    if (msg->type != PROTO_ERROR)
        return CLM_NONE;
    cl_match_error(m, &msg->u.error);
    if (m->phase == CL_MATCH_QUEUED)
        m->phase = CL_MATCH_NONE;
    return CLM_ERROR;
}

ClMatchEvent clm_expire(ClMatch *m, double now)
{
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
        return CLM_FAILED;
    }
    if (m->phase == CL_MATCH_LIVE && now > m->give_up_at) {
        cl_match_fail(m,
                      "match %llu outlived its rules (%u ticks at most): no match_end %.0f s "
                      "after its match_start; given up",
                      (unsigned long long)m->start.match_id, cl_check_max_ticks(&m->start.options),
                      now - m->started);
        return CLM_FAILED;
    }
    return CLM_NONE;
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
