/* fm_predict: the player's own fighter predicted with the shared simulation,
 * reconciled with the server's states, and the corrections smoothed so that
 * nothing snaps on screen.
 *
 * The network source (fm_net.h) drives it; nothing here knows about
 * packets or clocks, only ticks:
 *
 *   fm_predict_input(p, tick, byte)   the input the player gave for the step
 *                                     from `tick` (what is sent to the server
 *                                     for that tick, with its history)
 *   fm_predict_advance(p, tick)       the prediction stepped up to `tick`: the
 *                                     server's last state, then the player's
 *                                     inputs since, the opponent's last input
 *                                     held (its `held` byte in that state)
 *   fm_predict_snapshot(p, st, alpha) a state from the server: the prediction
 *                                     is rolled back to it and stepped forward
 *                                     again with the inputs kept; if the player's
 *                                     fighter then stands elsewhere than it was
 *                                     drawn, the difference becomes an offset
 *   fm_predict_view(p, alpha, dt, v)  the fighter to draw: between the last two
 *                                     predicted ticks, plus the offset, which
 *                                     then decays by dt (FM_PREDICT_SMOOTH_S)
 *
 * The opponent is not predicted for drawing: the network source draws it
 * between the server's snapshots (FmTimeline), whose inputs it knows.
 *
 * The offset is per bone a rotation applied before the predicted one, and a
 * distance along the line. Right after a correction the fighter is drawn
 * exactly where it was (no jump); the offset then shrinks by exp(-dt / tau)
 * each frame, so a correction is gone to 1% in under 0.4 s and moves the drawn
 * arm by at most its size times dt / tau in one frame. A new round (both
 * fighters put back) snaps. No GL, no allocation: unit-tested against a
 * simulated server with delayed, lossy delivery (tests/unit/test_fm_predict.c).
 */
#ifndef FIGHT_FM_PREDICT_H
#define FIGHT_FM_PREDICT_H

#include "fight/fm_source.h"

#define FM_PREDICT_WINDOW 128     /* ticks of own input kept (about 2 s) */
#define FM_PREDICT_SMOOTH_S 0.08f /* the correction's time constant, seconds */
#define FM_PREDICT_SNAP_M 1.0f    /* a correction that moves the body more than this snaps */

typedef struct FmPredict {
    const MatchSetup *setup;
    int me;
    uint8_t input[FM_PREDICT_WINDOW]; /* own input for the step from tick t, at t % WINDOW */
    uint32_t input_end;               /* inputs are known for ticks before this */
    MatchState auth;                  /* the newest state from the server */
    MatchState head, prev;            /* the prediction's newest tick and the one before */
    Quat offset[ARM_BONES];           /* drawn = offset * predicted, per bone */
    float offset_z_m;
    /* What it has done, for the HUD and the tests. */
    uint32_t snapshots, stale, corrections;
    float last_error_m; /* how far the blade's tip was drawn off at the last correction */
    float max_error_m;
} FmPredict;

/* From the match's first state (match_start), as fighter me. */
void fm_predict_init(FmPredict *p, const MatchSetup *setup, int me);
/* The player's input for the step from tick. Ticks come in order; a tick
 * skipped repeats the input before it. One older than the window is dropped. */
void fm_predict_input(FmPredict *p, uint32_t tick, uint8_t input);
/* Steps the prediction to tick (head.tick == tick); never backwards. */
void fm_predict_advance(FmPredict *p, uint32_t tick);
/* A state from the server (already checked: match_deserialize). alpha is
 * where between prev and head the fighter is drawn now. Returns 1 when the
 * drawn fighter had to be corrected, 0 when the prediction held (or the state
 * was older than the last one: counted in stale). */
int fm_predict_snapshot(FmPredict *p, const MatchState *st, float alpha);
/* The player's fighter to draw at alpha between prev and head, with the
 * offset; the offset then decays by dt_s. */
void fm_predict_view(FmPredict *p, float alpha, float dt_s, FmFighterView *out);
/* The offset's size: its largest bone angle (radians) and its distance (m). */
float fm_predict_offset_rad(const FmPredict *p);

#endif
