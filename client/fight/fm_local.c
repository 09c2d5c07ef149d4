/* fm_local: the practice match, stepped here (see fm_local.h). */
#include "fight/fm_local.h"

#include "sim/botmatch.h"
#include "sim/input.h"
#include "base/mem.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static FmLocal *fm_local_of(FmSource *src)
{
    return (FmLocal *)src;
}

/* Tick 0 of a fresh match at now_s: the state, the bots, the recording. */
static void fm_local_begin(FmLocal *m, double now_s)
{
    match_start(&m->setup, &m->st);
    uint64_t seed = m->setup.options.seed;
    int other = 1 - m->desc.me;
    script_bot_init(&m->bot, m->desc.bot, botmatch_seed(seed, other));
    if (m->desc.autopilot)
        script_bot_init(&m->pilot, m->desc.autopilot, botmatch_seed(seed, m->desc.me));
    fm_timeline_reset(&m->timeline);
    fm_timeline_push(&m->timeline, &m->st, now_s);
    m->start_s = now_s;
    m->paused_s = -1.0;
    replay_begin(m->replay, &m->setup);
    m->recorded = 0;
    m->src.events.reset = 1;
}

static int fm_local_advance(FmSource *src, double now_s, uint8_t input, Err *e)
{
    (void)e;
    FmLocal *m = fm_local_of(src);
    if (m->paused_s >= 0.0 || m->st.phase == MATCH_OVER)
        return 0;
    double due = (now_s - m->start_s) * RULES_TICK_HZ;
    /* A hair of slack: frames of exactly 1/60 s add up to a tick each. */
    long target = (long)floor(due + 1e-6);
    if (target - (long)m->st.tick > FM_LOCAL_MAX_CATCHUP) {
        /* Stalled: let the clock slip instead of running the fight fast. */
        target = (long)m->st.tick + FM_LOCAL_MAX_CATCHUP;
        m->start_s = now_s - (double)target / RULES_TICK_HZ;
    }
    int stepped = 0;
    while ((long)m->st.tick < target && m->st.phase != MATCH_OVER) {
        uint8_t in[MATCH_FIGHTERS];
        int me = m->desc.me, other = 1 - me;
        in[me] = m->desc.autopilot
                     ? script_bot_tick(m->desc.autopilot, &m->pilot, &m->setup, &m->st, me)
                     : (uint8_t)(input & INPUT_ALL);
        in[other] = script_bot_tick(m->desc.bot, &m->bot, &m->setup, &m->st, other);
        MatchEvents ev;
        match_step(&m->setup, &m->st, in, &ev);
        replay_record(m->replay, in, &m->st);
        fm_events_push(&m->src.events, m->st.tick, &ev);
        fm_timeline_push(&m->timeline, &m->st, m->start_s + (double)m->st.tick / RULES_TICK_HZ);
        stepped++;
    }
    if (m->st.phase == MATCH_OVER && !m->recorded) {
        replay_end(m->replay, &m->st, REPLAY_FINISHED, m->st.winner);
        m->recorded = 1;
    }
    return stepped;
}

static void fm_local_present(FmSource *src, double now_s, FmPresent *out)
{
    FmLocal *m = fm_local_of(src);
    const MatchState *from, *to;
    float alpha;
    /* One tick behind the newest: between the last two. */
    double t = (m->paused_s >= 0.0 ? m->paused_s : now_s) - FM_TICK_S;
    if (m->st.phase == MATCH_OVER || fm_timeline_sample(&m->timeline, t, &from, &to, &alpha)) {
        from = to = &m->st; /* the end as it is */
        alpha = 1.0f;
    }
    fm_view_between(&m->setup, from, to, alpha, out);
}

static void fm_local_link(const FmSource *src, FmLink *out)
{
    (void)src;
    memset(out, 0, sizeof *out);
}

static int fm_local_rematch(FmSource *src, double now_s, Err *e)
{
    (void)e;
    FmLocal *m = fm_local_of(src);
    /* Another seed, so a bot that draws choices plays another match. */
    m->rematches++;
    MatchOptions o = m->desc.options;
    o.seed += (uint64_t)m->rematches;
    int rc = match_setup(&m->setup, m->desc.rig, m->desc.loadout, &o, e);
    if (rc)
        return rc; /* cannot happen: the loadouts were good the first time */
    fm_local_begin(m, now_s);
    return ERR_OK;
}

static void fm_local_pause(FmSource *src, double now_s, int paused)
{
    FmLocal *m = fm_local_of(src);
    if (paused && m->paused_s < 0.0) {
        m->paused_s = now_s;
    } else if (!paused && m->paused_s >= 0.0) {
        double gap = now_s - m->paused_s;
        m->start_s += gap;
        for (int i = 0; i < m->timeline.count; i++)
            m->timeline.at_s[i] += gap;
        m->paused_s = -1.0;
    }
}

static void fm_local_close_op(FmSource *src)
{
    fm_local_close(fm_local_of(src));
}

static const FmSourceOps fm_local_ops = {
    "practice",       fm_local_advance, fm_local_present,  fm_local_link,
    fm_local_rematch, fm_local_pause,   fm_local_close_op,
};

int fm_local_open(FmLocal *m, const FmLocalDesc *desc, double now_s, Err *e)
{
    memset(m, 0, sizeof *m);
    if (desc->me < 0 || desc->me >= MATCH_FIGHTERS || !desc->bot)
        return err_set(e, ERR_INVALID, "practice: no bot, or a fighter other than 0 and 1");
    m->desc = *desc;
    int rc = match_setup(&m->setup, desc->rig, desc->loadout, &desc->options, e);
    if (rc)
        return err_prefix(e, "practice");
    m->desc.options = m->setup.options;
    m->replay = mem_alloc(sizeof *m->replay);
    if (!m->replay)
        return err_set(e, ERR_NOMEM, "out of memory for the practice match's replay");
    m->src.ops = &fm_local_ops;
    m->src.setup = &m->setup;
    m->src.me = desc->me;
    snprintf(m->src.name[desc->me], sizeof m->src.name[0], "%s",
             desc->autopilot ? "you (autopilot)" : "you");
    snprintf(m->src.name[1 - desc->me], sizeof m->src.name[0], "bot: %.50s",
             desc->bot_name ? desc->bot_name : "script");
    m->desc.bot_name = NULL; /* the caller's: read here only */
    fm_local_begin(m, now_s);
    return ERR_OK;
}

void fm_local_close(FmLocal *m)
{
    mem_free(m->replay);
    m->replay = NULL;
}

int fm_local_replay_blob(FmLocal *m, uint8_t *out, size_t cap, size_t *len, Err *e)
{
    if (m->recorded)
        return replay_encode(m->replay, out, cap, len, e);
    Replay *copy = mem_alloc(sizeof *copy);
    if (!copy)
        return err_set(e, ERR_NOMEM, "out of memory for the replay");
    *copy = *m->replay;
    replay_end(copy, &m->st, REPLAY_UNFINISHED, -1);
    int rc = replay_encode(copy, out, cap, len, e);
    mem_free(copy);
    return rc;
}
