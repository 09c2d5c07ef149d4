/* fm_source: where a fight's states come from, and how the fight room draws
 * them between ticks.
 *
 * The fight room (fm_fight.h) does not care who runs the match. A source
 * gives it the MatchSetup, a sequence of MatchStates (ticks) with the times
 * they arrived on the room's clock, and the events of those ticks; the room
 * hands it the player's input byte each frame and asks what to draw now.
 * Three sources fill that slot:
 *
 *   practice  fm_local.h: a match against a bot script, stepped here by the
 *             shared simulation at RULES_TICK_HZ from the player's input
 *   replay    rp_replay.h: a replay blob re-simulated, with playback, scrubbing
 *             and the hash check
 *   network   fm_net.h: the server's snapshots: the player's own fighter
 *             predicted with the simulation (fm_predict.h), the opponent drawn
 *             between snapshots (FmTimeline below, with an interpolation
 *             delay); or both drawn between snapshots when watching
 *
 * A source is a struct whose first member is an FmSource (its ops, setup and
 * what the room reads), so an FmSource pointer is the source itself. What a
 * network source must provide is exactly FmSourceOps; the README's "Fight
 * mode" names the functions it plugs into.
 *
 * Clock: seconds, the room's own (the sum of the frames' dt, so a test that
 * steps frames of 1/60 s gets one tick a frame on any machine). Nothing here
 * allocates; FmTimeline is about 42 KB.
 */
#ifndef FIGHT_FM_SOURCE_H
#define FIGHT_FM_SOURCE_H

#include "base/err.h"
#include "sim/match.h"

#include <stdint.h>

#define FM_TIMELINE_TICKS 64 /* ticks kept for drawing between them (about 1 s) */
#define FM_EVENTS_MAX 64     /* events a frame can carry from the source to the room */
#define FM_MATCH_ID_MAX 64
#define FM_NAME_MAX 64
#define FM_STATUS_MAX 192
/* The blade's samples over a swing shown by the hitbox overlay: the start of
 * every tick of the window so far, then each sub-step of the last one. */
#define FM_SWEEP_MAX (RULES_ACTIVE_MAX_TICKS + RULES_SWING_SUBSTEPS + 2)
#define FM_TICK_S (1.0 / RULES_TICK_HZ)

/* States with the room-clock time each arrived (for a local source, when it
 * was due), newest last; a ring of FM_TIMELINE_TICKS. */
typedef struct FmTimeline {
    int count, head; /* head: where the next one goes */
    MatchState state[FM_TIMELINE_TICKS];
    double at_s[FM_TIMELINE_TICKS];
} FmTimeline;

void fm_timeline_reset(FmTimeline *tl);
void fm_timeline_push(FmTimeline *tl, const MatchState *st, double at_s);
/* The newest state, or NULL when empty. */
const MatchState *fm_timeline_newest(const FmTimeline *tl);
/* The two states around time t_s: *from arrived at or before it and *to is
 * the one after, alpha in [0, 1] how far between (0 before the oldest: both
 * the oldest; 1 after the newest: both the newest). 0, or ERR_STATE when
 * empty. */
int fm_timeline_sample(const FmTimeline *tl, double t_s, const MatchState **from,
                       const MatchState **to, float *alpha);

/* One fighter as the room draws it at one moment. */
typedef struct FmFighterView {
    ArmRot arm;      /* between two ticks */
    float z_m;       /* the body's place on the line (world z) */
    Fighter fighter; /* its state at the nearer of the two ticks (the HUD, the overlay) */
    int sweep_count; /* blade samples of the swing so far, world space (the overlay) */
    Vec3 sweep_base[FM_SWEEP_MAX], sweep_tip[FM_SWEEP_MAX];
} FmFighterView;

/* What the room draws and shows at one moment. */
typedef struct FmPresent {
    MatchState state; /* the match as the HUD reads it: the nearer of the two ticks */
    FmFighterView fighter[MATCH_FIGHTERS];
} FmPresent;

/* Fighter f between two ticks (from == to: at that tick). A new round between
 * them (both fighters reset) shows the newer tick as it is. */
void fm_view_fighter(const MatchSetup *setup, const MatchState *from, const MatchState *to,
                     float alpha, int f, FmFighterView *out);
/* Both fighters between the same two ticks, and the nearer tick as the state. */
void fm_view_between(const MatchSetup *setup, const MatchState *from, const MatchState *to,
                     float alpha, FmPresent *out);
/* Fighter f's placement (what match_body gives) at a position on the line. */
Mat4 fm_body(int f, float z_m);

/* The events of the ticks stepped since the room last took them. reset: the
 * source jumped (a seek, a rematch): the room's log starts again. */
typedef struct FmEvent {
    uint32_t tick; /* the state's tick after the step that made it */
    MatchEvent ev;
} FmEvent;

typedef struct FmEventQueue {
    int count, dropped, reset;
    FmEvent ev[FM_EVENTS_MAX];
} FmEventQueue;

void fm_events_push(FmEventQueue *q, uint32_t tick, const MatchEvents *events);

/* The connection as the HUD shows it: "offline" for a local source. */
typedef struct FmLink {
    int online;
    float ping_ms;  /* round trip */
    float loss_pct; /* snapshots lost lately */
} FmLink;

typedef struct FmSource FmSource;

typedef struct FmSourceOps {
    const char *kind; /* "practice", "replay", "network" */
    /* Brings the source up to now_s with the player's input byte (input.h;
     * ignored by a source the player does not play in): steps or takes the
     * ticks due, pushes their events to src->events. Returns the ticks that
     * took the input (0 when none was due: the room keeps a tapped button for
     * the next one), or a negative ERR_* with e filled. */
    int (*advance)(FmSource *src, double now_s, uint8_t input, Err *e);
    /* The fighters as they are to be drawn at now_s. */
    void (*present)(FmSource *src, double now_s, FmPresent *out);
    void (*link)(const FmSource *src, FmLink *out);
    /* The same opponent again from the start (NULL: not offered). */
    int (*rematch)(FmSource *src, double now_s, Err *e);
    /* Pauses or resumes the match clock (NULL: it cannot be paused). */
    void (*pause)(FmSource *src, double now_s, int paused);
    void (*close)(FmSource *src);
} FmSourceOps;

struct FmSource {
    const FmSourceOps *ops;
    const MatchSetup *setup;
    int me;                                 /* the fighter the player is, or -1 (watching) */
    char match_id[FM_MATCH_ID_MAX];         /* the server's id; "" for a local match */
    char name[MATCH_FIGHTERS][FM_NAME_MAX]; /* "you", "bot: counter", a player's name */
    FmEventQueue events;
    /* A line the HUD shows over the scene while it is not "" ("waiting for
     * the match to start", "connection lost"); status_error: in red. */
    char status[FM_STATUS_MAX];
    int status_error;
};

#endif
