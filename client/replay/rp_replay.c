/* rp_replay: opening, checking, re-simulating and playing a replay (see
 * rp_replay.h). */
#include "replay/rp_replay.h"

#include "base/file.h"
#include "base/mem.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RP_EVENTS_BEFORE 8 /* events handed to the room's log after a seek */

static const float rp_speeds[RP_SPEEDS] = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f};

float rp_speed_factor(int index)
{
    return rp_speeds[index < 0 ? 0 : (index >= RP_SPEEDS ? RP_SPEEDS - 1 : index)];
}

static RpReplay *rp_of(FmSource *src)
{
    return (RpReplay *)src;
}

/* Steps st one tick with the recorded inputs (nothing after the last). */
static void rp_step_state(const RpReplay *rp, MatchState *st, MatchEvents *ev)
{
    if (st->tick >= rp->ticks) {
        if (ev)
            ev->count = 0;
        return;
    }
    match_step(&rp->setup, st, rp->replay->input[st->tick], ev);
}

/* The one pass at open: keyframes, checkpoint hashes, events. */
static int rp_simulate(RpReplay *rp, Err *e)
{
    const Replay *r = rp->replay;
    rp->key_count = (int)(rp->ticks / RP_KEYFRAME_TICKS) + 1;
    rp->key = mem_alloc((size_t)rp->key_count * sizeof *rp->key);
    rp->hash_at = mem_calloc((size_t)(r->checkpoint_count > 0 ? r->checkpoint_count : 1),
                             sizeof *rp->hash_at);
    if (!rp->key || !rp->hash_at)
        return err_set(e, ERR_NOMEM, "out of memory for the replay's keyframes");
    int cap = 0;
    MatchState st;
    match_start(&rp->setup, &st);
    for (uint32_t t = 0;; t++) {
        if (t % RP_KEYFRAME_TICKS == 0)
            rp->key[t / RP_KEYFRAME_TICKS] = st;
        if (t >= rp->ticks)
            break;
        MatchEvents ev;
        rp_step_state(rp, &st, &ev);
        if (r->checkpoint_ticks > 0 && st.tick % (uint32_t)r->checkpoint_ticks == 0) {
            int i = (int)(st.tick / (uint32_t)r->checkpoint_ticks) - 1;
            if (i >= 0 && i < r->checkpoint_count)
                rp->hash_at[i] = match_hash(&st);
        }
        for (int k = 0; k < ev.count; k++) {
            if (rp->event_count == cap) {
                int grow = cap ? 2 * cap : 256;
                RpEvent *more = mem_realloc(rp->event, (size_t)grow * sizeof *more);
                if (!more)
                    return err_set(e, ERR_NOMEM, "out of memory for the replay's events");
                rp->event = more;
                cap = grow;
            }
            rp->event[rp->event_count].tick = st.tick;
            rp->event[rp->event_count].ev = ev.event[k];
            rp->event_count++;
        }
    }
    return ERR_OK;
}

/* The events of the ticks in (after, upto] go to the room's log. */
static void rp_push_events(RpReplay *rp, uint32_t after, uint32_t upto)
{
    FmEventQueue *q = &rp->src.events;
    /* The first event past `after`: the list is in tick order. */
    int lo = 0, hi = rp->event_count;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (rp->event[mid].tick <= after)
            lo = mid + 1;
        else
            hi = mid;
    }
    for (int i = lo; i < rp->event_count && rp->event[i].tick <= upto; i++) {
        if (q->count >= FM_EVENTS_MAX) {
            q->dropped++;
            continue;
        }
        q->ev[q->count].tick = rp->event[i].tick;
        q->ev[q->count].ev = rp->event[i].ev;
        q->count++;
    }
}

/* cur at tick, next one after it. */
static void rp_goto(RpReplay *rp, uint32_t tick)
{
    if (tick > rp->ticks)
        tick = rp->ticks;
    if (tick != rp->cur.tick) {
        if (tick == rp->cur.tick + 1) {
            rp->cur = rp->next; /* playing on: one step */
        } else {
            rp->cur = rp->key[tick / RP_KEYFRAME_TICKS];
            while (rp->cur.tick < tick)
                rp_step_state(rp, &rp->cur, NULL);
        }
    }
    rp->next = rp->cur;
    rp_step_state(rp, &rp->next, NULL);
}

const MatchState *rp_state_at(RpReplay *rp, uint32_t tick)
{
    rp_seek(rp, (double)tick);
    return &rp->cur;
}

uint32_t rp_tick(const RpReplay *rp)
{
    return rp->cur.tick;
}

void rp_seek(RpReplay *rp, double tick)
{
    double end = (double)rp->ticks;
    rp->pos = !(tick > 0.0) ? 0.0 : (tick > end ? end : tick);
    uint32_t t = (uint32_t)floor(rp->pos);
    rp_goto(rp, t);
    FmEventQueue *q = &rp->src.events;
    q->count = 0;
    q->reset = 1;
    /* The last few events up to here, so the log reads as if played. */
    int n = 0, i = rp->event_count;
    while (i > 0 && rp->event[i - 1].tick > t)
        i--;
    while (i > 0 && n < RP_EVENTS_BEFORE) {
        i--;
        n++;
    }
    if (n)
        rp_push_events(rp, rp->event[i].tick - 1, t);
}

void rp_step(RpReplay *rp, int dir)
{
    rp->playing = 0;
    uint32_t t = rp->cur.tick;
    if (dir < 0)
        rp_seek(rp, t > 0 ? (double)(t - 1) : 0.0);
    else if (t < rp->ticks)
        rp_seek(rp, (double)(t + 1));
    else
        rp_seek(rp, (double)t);
}

void rp_play(RpReplay *rp, int on)
{
    if (on && rp->cur.tick >= rp->ticks)
        rp_seek(rp, 0.0); /* play again from the start */
    rp->playing = on;
}

void rp_speed_step(RpReplay *rp, int delta)
{
    int s = rp->speed + delta;
    rp->speed = s < 0 ? 0 : (s >= RP_SPEEDS ? RP_SPEEDS - 1 : s);
}

int rp_checkpoint_before(const RpReplay *rp, uint32_t tick, uint32_t *at_tick, int *agrees)
{
    const Replay *r = rp->replay;
    if (r->checkpoint_ticks <= 0 || tick < (uint32_t)r->checkpoint_ticks)
        return -1;
    int i = (int)(tick / (uint32_t)r->checkpoint_ticks) - 1;
    if (i >= r->checkpoint_count)
        i = r->checkpoint_count - 1;
    if (i < 0)
        return -1;
    *at_tick = (uint32_t)(i + 1) * (uint32_t)r->checkpoint_ticks;
    *agrees = rp->hash_at[i] == r->checkpoint[i];
    return i;
}

/* ---- The source ---- */

static int rp_advance(FmSource *src, double now_s, uint8_t input, Err *e)
{
    (void)input;
    (void)e;
    RpReplay *rp = rp_of(src);
    double dt = rp->have_now ? now_s - rp->last_now_s : 0.0;
    rp->last_now_s = now_s;
    rp->have_now = 1;
    if (!rp->playing || !(dt > 0.0))
        return 0;
    uint32_t before = rp->cur.tick;
    double pos = rp->pos + dt * RULES_TICK_HZ * (double)rp_speed_factor(rp->speed);
    if (pos >= (double)rp->ticks) {
        pos = (double)rp->ticks;
        rp->playing = 0;
    }
    rp->pos = pos;
    /* A hair of slack: frames of exactly 1/60 s add up to a tick each. */
    uint32_t t = (uint32_t)floor(pos + 1e-6);
    if (t > rp->ticks)
        t = rp->ticks;
    while (rp->cur.tick < t)
        rp_goto(rp, rp->cur.tick + 1);
    rp_push_events(rp, before, t);
    return 0;
}

static void rp_present(FmSource *src, double now_s, FmPresent *out)
{
    (void)now_s;
    RpReplay *rp = rp_of(src);
    double frac = rp->pos - (double)rp->cur.tick;
    float alpha = (float)(frac < 0.0 ? 0.0 : (frac > 1.0 ? 1.0 : frac));
    fm_view_between(&rp->setup, &rp->cur, &rp->next, alpha, out);
}

static void rp_link(const FmSource *src, FmLink *out)
{
    (void)src;
    memset(out, 0, sizeof *out);
}

static void rp_close_op(FmSource *src)
{
    rp_close(rp_of(src));
}

static const FmSourceOps rp_ops = {"replay", rp_advance, rp_present, rp_link,
                                   NULL,     NULL,       rp_close_op};

int rp_open(RpReplay *rp, const Rig *rig, const uint8_t *blob, size_t len, const char *name, Err *e)
{
    memset(rp, 0, sizeof *rp);
    snprintf(rp->name, sizeof rp->name, "%s", name);
    rp->replay = mem_alloc(sizeof *rp->replay);
    if (!rp->replay)
        return err_set(e, ERR_NOMEM, "out of memory for the replay");
    int rc = replay_decode(blob, len, rp->replay, e);
    if (rc) {
        rp_close(rp);
        return err_prefix(e, "%s", name);
    }
    Err ve;
    rc = replay_verify(rp->replay, rig, &rp->result, &ve);
    rp->check = rc == ERR_OK ? RP_VERIFIED : (rc == ERR_VERSION ? RP_OTHER_RULES : RP_DIVERGED);
    if (rc != ERR_OK && rc != ERR_VERSION && rc != ERR_MISMATCH) {
        /* A loadout this rig refuses: nothing to play. */
        err_set(e, rc, "%s: %s", name, ve.msg);
        rp_close(rp);
        return rc;
    }
    if (rc == ERR_OK)
        snprintf(rp->check_msg, sizeof rp->check_msg,
                 "verified: %d checkpoints and the final hash %016llx agree",
                 rp->replay->checkpoint_count, (unsigned long long)rp->result.hash);
    else if (rc == ERR_VERSION)
        snprintf(rp->check_msg, sizeof rp->check_msg,
                 "%.400s: shown as this build simulates its inputs, which need not be how it went",
                 ve.msg);
    else
        snprintf(rp->check_msg, sizeof rp->check_msg, "%s", ve.msg);
    /* Other rules: the setup this build makes of its loadouts and options. */
    rc = rp->check == RP_OTHER_RULES
             ? match_setup(&rp->setup, rig, rp->replay->loadout, &rp->replay->options, e)
             : replay_setup(rp->replay, rig, &rp->setup, e);
    if (rc) {
        err_prefix(e, "%s", name);
        rp_close(rp);
        return rc;
    }
    rp->ticks = rp->replay->ticks;
    if ((rc = rp_simulate(rp, e))) {
        rp_close(rp);
        return rc;
    }
    rp->src.ops = &rp_ops;
    rp->src.setup = &rp->setup;
    rp->src.me = -1;
    snprintf(rp->src.name[0], sizeof rp->src.name[0], "fighter 0");
    snprintf(rp->src.name[1], sizeof rp->src.name[1], "fighter 1");
    rp->speed = RP_SPEED_NORMAL;
    rp->cur = rp->key[0];
    rp_goto(rp, 0);
    rp->src.events.reset = 1;
    return ERR_OK;
}

int rp_open_file(RpReplay *rp, const Rig *rig, const char *path, Err *e)
{
    char *text = NULL;
    size_t len = 0;
    memset(rp, 0, sizeof *rp);
    int rc = file_read(path, REPLAY_MAX_BYTES, &text, &len, e);
    if (rc) {
        if (rc == ERR_LIMIT)
            err_set(e, ERR_LIMIT, "%s: larger than %u bytes: not a replay", path,
                    (unsigned)REPLAY_MAX_BYTES);
        return rc;
    }
    rc = rp_open(rp, rig, (const uint8_t *)text, len, path, e);
    mem_free(text);
    return rc;
}

void rp_close(RpReplay *rp)
{
    mem_free(rp->replay);
    mem_free(rp->key);
    mem_free(rp->hash_at);
    mem_free(rp->event);
    rp->replay = NULL;
    rp->key = NULL;
    rp->hash_at = NULL;
    rp->event = NULL;
}
