/* fm_predict: prediction, reconciliation and the smoothing of corrections
 * (see fm_predict.h). */
#include "fight/fm_predict.h"

#include <math.h>
#include <string.h>

void fm_predict_init(FmPredict *p, const MatchSetup *setup, int me)
{
    memset(p, 0, sizeof *p);
    p->setup = setup;
    p->me = me;
    match_start(setup, &p->auth);
    p->head = p->prev = p->auth;
    for (int b = 0; b < ARM_BONES; b++)
        p->offset[b] = quat_identity();
}

void fm_predict_input(FmPredict *p, uint32_t tick, uint8_t input)
{
    if (tick + FM_PREDICT_WINDOW < p->input_end)
        return; /* too old to keep */
    /* A gap repeats the input before it, as the server does. */
    uint8_t last = p->input_end ? p->input[(p->input_end - 1) % FM_PREDICT_WINDOW] : 0;
    while (p->input_end < tick) {
        p->input[p->input_end % FM_PREDICT_WINDOW] = last;
        p->input_end++;
    }
    p->input[tick % FM_PREDICT_WINDOW] = input;
    if (tick >= p->input_end)
        p->input_end = tick + 1;
}

/* Own input for the step from tick t: the one given, else the last known. */
static uint8_t fm_predict_own(const FmPredict *p, uint32_t t)
{
    if (p->input_end == 0)
        return 0;
    if (t >= p->input_end)
        t = p->input_end - 1;
    if (t + FM_PREDICT_WINDOW < p->input_end)
        return 0; /* forgotten: cannot happen for a state within the window */
    return p->input[t % FM_PREDICT_WINDOW];
}

/* One step of the prediction from st. */
static void fm_predict_step(const FmPredict *p, MatchState *st, uint8_t their)
{
    uint8_t in[MATCH_FIGHTERS];
    in[p->me] = fm_predict_own(p, st->tick);
    in[1 - p->me] = their;
    match_step(p->setup, st, in, NULL);
}

/* The opponent's input while the server has not said: the last it gave. */
static uint8_t fm_predict_theirs(const FmPredict *p)
{
    return (uint8_t)p->auth.fighter[1 - p->me].held;
}

void fm_predict_advance(FmPredict *p, uint32_t tick)
{
    uint8_t their = fm_predict_theirs(p);
    while (p->head.tick < tick && p->head.phase != MATCH_OVER) {
        p->prev = p->head;
        fm_predict_step(p, &p->head, their);
    }
}

/* The player's fighter drawn at alpha between two states, moved by an offset. */
static void fm_predict_drawn(const FmPredict *p, const MatchState *a, const MatchState *b,
                             float alpha, const Quat offset[ARM_BONES], float offset_z,
                             FmFighterView *out)
{
    fm_view_fighter(p->setup, a, b, alpha, p->me, out);
    for (int bone = 0; bone < ARM_BONES; bone++)
        out->arm.q[bone] = quat_normalize(quat_mul(offset[bone], out->arm.q[bone]));
    out->z_m += offset_z;
}

static Vec3 fm_predict_tip(const FmPredict *p, const ArmRot *arm, float z_m)
{
    RigArm ra;
    rig_arm(&p->setup->rig, arm, &ra);
    Mat4 body = fm_body(p->me, z_m);
    return mat4_transform_point(&body, ra.blade_tip);
}

int fm_predict_snapshot(FmPredict *p, const MatchState *st, float alpha)
{
    if (p->snapshots && st->tick <= p->auth.tick) {
        p->stale++;
        return 0; /* sequenced: an older state is worth nothing */
    }
    p->snapshots++;
    /* A server ahead of the prediction: compare at its tick. */
    if (st->tick > p->head.tick)
        fm_predict_advance(p, st->tick);
    FmFighterView was_view, now_view;
    fm_predict_drawn(p, &p->prev, &p->head, alpha, p->offset, p->offset_z_m, &was_view);
    Fighter was = p->head.fighter[p->me];
    int was_round = p->head.round;
    uint32_t target = p->head.tick;

    p->auth = *st;
    p->head = p->prev = *st;
    uint8_t their = fm_predict_theirs(p);
    while (p->head.tick < target && p->head.phase != MATCH_OVER) {
        p->prev = p->head;
        fm_predict_step(p, &p->head, their);
    }
    if (memcmp(&was, &p->head.fighter[p->me], sizeof was) == 0)
        return 0;

    /* The prediction was wrong: draw the fighter where it was drawn, and let
     * the difference go over the next frames. */
    p->corrections++;
    Quat none[ARM_BONES];
    for (int b = 0; b < ARM_BONES; b++)
        none[b] = quat_identity();
    fm_predict_drawn(p, &p->prev, &p->head, alpha, none, 0.0f, &now_view);
    const ArmRot *was_arm = &was_view.arm, *now_arm = &now_view.arm;
    float was_z = was_view.z_m, now_z = now_view.z_m;
    float error =
        vec3_distance(fm_predict_tip(p, was_arm, was_z), fm_predict_tip(p, now_arm, now_z));
    p->last_error_m = error;
    if (error > p->max_error_m)
        p->max_error_m = error;
    if (p->head.round != was_round || fabsf(was_z - now_z) > FM_PREDICT_SNAP_M) {
        for (int b = 0; b < ARM_BONES; b++)
            p->offset[b] = quat_identity();
        p->offset_z_m = 0.0f;
        return 1;
    }
    for (int b = 0; b < ARM_BONES; b++)
        p->offset[b] = quat_normalize(quat_mul(was_arm->q[b], quat_conjugate(now_arm->q[b])));
    p->offset_z_m = was_z - now_z;
    return 1;
}

void fm_predict_view(FmPredict *p, float alpha, float dt_s, FmFighterView *out)
{
    fm_predict_drawn(p, &p->prev, &p->head, alpha, p->offset, p->offset_z_m, out);
    if (!(dt_s > 0.0f))
        return;
    float keep = expf(-dt_s / FM_PREDICT_SMOOTH_S);
    for (int b = 0; b < ARM_BONES; b++)
        p->offset[b] = quat_slerp(quat_identity(), p->offset[b], keep);
    p->offset_z_m *= keep;
}

float fm_predict_offset_rad(const FmPredict *p)
{
    float worst = 0.0f;
    for (int b = 0; b < ARM_BONES; b++) {
        float a = quat_angle_between(quat_identity(), p->offset[b]);
        if (a > worst)
            worst = a;
    }
    return worst;
}
