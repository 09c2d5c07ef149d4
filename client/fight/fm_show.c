/* fm_show: the parts of fm_source.h every source shares: the timeline of
 * ticks, a fighter drawn between two of them, and the event queue. */
#include "fight/fm_source.h"

#include "sim/swing.h"

#include <string.h>

void fm_timeline_reset(FmTimeline *tl)
{
    tl->count = 0;
    tl->head = 0;
}

void fm_timeline_push(FmTimeline *tl, const MatchState *st, double at_s)
{
    tl->state[tl->head] = *st;
    tl->at_s[tl->head] = at_s;
    tl->head = (tl->head + 1) % FM_TIMELINE_TICKS;
    if (tl->count < FM_TIMELINE_TICKS)
        tl->count++;
}

/* The k-th oldest entry kept. */
static int fm_timeline_at(const FmTimeline *tl, int k)
{
    return (tl->head - tl->count + k + FM_TIMELINE_TICKS) % FM_TIMELINE_TICKS;
}

const MatchState *fm_timeline_newest(const FmTimeline *tl)
{
    return tl->count ? &tl->state[fm_timeline_at(tl, tl->count - 1)] : NULL;
}

int fm_timeline_sample(const FmTimeline *tl, double t_s, const MatchState **from,
                       const MatchState **to, float *alpha)
{
    if (!tl->count)
        return ERR_STATE;
    int oldest = fm_timeline_at(tl, 0), newest = fm_timeline_at(tl, tl->count - 1);
    if (!(t_s > tl->at_s[oldest])) {
        *from = *to = &tl->state[oldest];
        *alpha = 0.0f;
        return ERR_OK;
    }
    if (t_s >= tl->at_s[newest]) {
        *from = *to = &tl->state[newest];
        *alpha = 1.0f;
        return ERR_OK;
    }
    /* The newest entry at or before t; arrivals only grow. */
    int k = tl->count - 2;
    while (k > 0 && tl->at_s[fm_timeline_at(tl, k)] > t_s)
        k--;
    int a = fm_timeline_at(tl, k), b = fm_timeline_at(tl, k + 1);
    double span = tl->at_s[b] - tl->at_s[a];
    double f = span > 0.0 ? (t_s - tl->at_s[a]) / span : 1.0;
    *from = &tl->state[a];
    *to = &tl->state[b];
    *alpha = (float)(f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f));
    return ERR_OK;
}

Mat4 fm_body(int f, float z_m)
{
    Mat4 place = mat4_translation(vec3_make(0.0f, 0.0f, z_m));
    if (f == 0)
        return place;
    Mat4 turn = mat4_from_quat(quat_make(0.0f, 1.0f, 0.0f, 0.0f));
    return mat4_mul(&place, &turn);
}

/* The blade at sub-step n of fighter fi's motion, world space. */
static void fm_sweep_sample(const MatchSetup *s, const Fighter *fi, const Mat4 *body, int n,
                            Vec3 *base, Vec3 *tip)
{
    const FighterMotion *m = &fi->motion;
    ArmRot pose;
    swing_pose(&m->from, &m->to, (Interp)m->interp, &m->profile, n, &pose);
    RigArm arm;
    rig_arm(&s->rig, &pose, &arm);
    *base = mat4_transform_point(body, arm.blade_base);
    *tip = mat4_transform_point(body, arm.blade_tip);
}

/* The swing so far while the blade is active: every tick's start, then each
 * sub-step of the last tick done (where the blade swept just now). */
static void fm_view_sweep(const MatchSetup *s, const Fighter *fi, const Mat4 *body,
                          FmFighterView *out)
{
    out->sweep_count = 0;
    if (fi->state != FIGHTER_ACTIVE || fi->motion.tick <= 0)
        return;
    int last = fi->motion.tick, n = 0;
    int at[FM_SWEEP_MAX];
    for (int t = 0; t < last && n < FM_SWEEP_MAX; t++)
        at[n++] = t * RULES_SWING_SUBSTEPS;
    for (int k = 1; k <= RULES_SWING_SUBSTEPS && n < FM_SWEEP_MAX; k++)
        at[n++] = (last - 1) * RULES_SWING_SUBSTEPS + k;
    for (int i = 0; i < n; i++)
        fm_sweep_sample(s, fi, body, at[i], &out->sweep_base[i], &out->sweep_tip[i]);
    out->sweep_count = n;
}

void fm_view_fighter(const MatchSetup *setup, const MatchState *from, const MatchState *to,
                     float alpha, int f, FmFighterView *out)
{
    const Fighter *a = &from->fighter[f], *b = &to->fighter[f];
    if (from->round != to->round || from->tick > to->tick)
        alpha = 1.0f; /* a new round put both fighters back: no sliding there */
    for (int bone = 0; bone < ARM_BONES; bone++)
        out->arm.q[bone] = quat_slerp(a->arm.q[bone], b->arm.q[bone], alpha);
    float za = (float)a->z_mm * 0.001f, zb = (float)b->z_mm * 0.001f;
    out->z_m = za + (zb - za) * alpha;
    /* The state read out is the nearer of the two ticks. */
    const Fighter *near = alpha < 0.5f ? a : b;
    out->fighter = *near;
    Mat4 body = fm_body(f, (float)near->z_mm * 0.001f);
    fm_view_sweep(setup, near, &body, out);
}

void fm_view_between(const MatchSetup *setup, const MatchState *from, const MatchState *to,
                     float alpha, FmPresent *out)
{
    out->state = alpha < 0.5f && from->round == to->round ? *from : *to;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        fm_view_fighter(setup, from, to, alpha, f, &out->fighter[f]);
}

void fm_events_push(FmEventQueue *q, uint32_t tick, const MatchEvents *events)
{
    for (int i = 0; i < events->count; i++) {
        if (q->count >= FM_EVENTS_MAX) {
            q->dropped++;
            continue;
        }
        q->ev[q->count].tick = tick;
        q->ev[q->count].ev = events->event[i];
        q->count++;
    }
}
