/* rp_replay: a replay re-simulated for watching (fm_source.h's "replay"
 * source): play, pause, scrub, step a frame either way, change speed, and the
 * hash check.
 *
 * Opening decodes the blob (replay_decode: a bad one is named with its byte
 * offset), checks it (replay_verify: "verified", where it diverged, or that it
 * was recorded under other rules) and re-simulates it once, keeping a state
 * every RP_KEYFRAME_TICKS ticks, this build's hash at every recorded
 * checkpoint, and every event. Any tick is then that keyframe stepped at most
 * RP_KEYFRAME_TICKS - 1 times (about 20 us): scrubbing is instant. A replay
 * of other rules still plays, as this build simulates its inputs, and says so.
 *
 * Playback position: ticks, fractional (tick 0 is the match's first state,
 * `ticks` its last); the fighters are drawn between the two ticks around it,
 * so a quarter speed is smooth. Speeds: 1/4, 1/2, 1, 2, 4. Room clock in
 * seconds, as every source. rp_open allocates (the replay, the keyframes, the
 * events); rp_close frees.
 */
#ifndef FIGHT_RP_REPLAY_H
#define FIGHT_RP_REPLAY_H

#include "fight/fm_source.h"
#include "sim/replay.h"

#define RP_KEYFRAME_TICKS 30
#define RP_SPEEDS 5
#define RP_SPEED_NORMAL 2 /* the index of 1x */
#define RP_NAME_MAX 256

typedef enum RpCheck {
    RP_VERIFIED = 0,   /* every checkpoint, the final hash, the rounds and the winner agree */
    RP_DIVERGED = 1,   /* ERR_MISMATCH: where is in check_msg and result */
    RP_OTHER_RULES = 2 /* recorded under another simulation version or rig */
} RpCheck;

typedef struct RpEvent {
    uint32_t tick; /* the tick the step ended on */
    MatchEvent ev;
} RpEvent;

typedef struct RpReplay {
    FmSource src; /* first: an RpReplay is an FmSource */
    char name[RP_NAME_MAX];
    Replay *replay;
    MatchSetup setup;
    int check; /* RpCheck */
    char check_msg[ERR_MSG_MAX + 128];
    ReplayCheck result;
    uint32_t ticks;
    MatchState *key; /* key[k]: the state at tick k * RP_KEYFRAME_TICKS */
    int key_count;
    uint64_t *hash_at; /* this build's hash at each recorded checkpoint */
    RpEvent *event;
    int event_count;
    MatchState cur, next; /* at tick cur.tick and the one after (the same at the end) */
    double pos;           /* the playback position, ticks */
    int playing, speed;   /* speed: an index into rp_speed_factor */
    double last_now_s;
    int have_now;
} RpReplay;

/* 0.25, 0.5, 1, 2, 4 for index 0 .. RP_SPEEDS - 1. */
float rp_speed_factor(int index);

/* Decodes, checks and re-simulates blob (len bytes), name naming it in
 * messages. ERR_INVALID and the others of replay_decode with the offset, or
 * a loadout this rig refuses; a replay that diverges or is of other rules
 * opens (see check). */
int rp_open(RpReplay *rp, const Rig *rig, const uint8_t *blob, size_t len, const char *name,
            Err *e);
/* The same from a file ("FILE: replay: offset 30: ..."). */
int rp_open_file(RpReplay *rp, const Rig *rig, const char *path, Err *e);
void rp_close(RpReplay *rp);

/* The state after tick ticks (0 .. rp->ticks; clamped). The pointer is valid
 * until the next call that moves the position. */
const MatchState *rp_state_at(RpReplay *rp, uint32_t tick);
/* Moves the position to tick (clamped to [0, ticks]); the room's log starts
 * again from the events before it. */
void rp_seek(RpReplay *rp, double tick);
/* Pauses and moves one whole tick forward (dir 1) or back (-1). */
void rp_step(RpReplay *rp, int dir);
void rp_play(RpReplay *rp, int on);
/* Speed index moved by delta, held within the speeds. */
void rp_speed_step(RpReplay *rp, int delta);
/* The tick drawn now (the whole part of the position). */
uint32_t rp_tick(const RpReplay *rp);

/* The recorded checkpoint at or before tick: its index (or -1 when none) and
 * whether this build's hash there agrees with the recording. */
int rp_checkpoint_before(const RpReplay *rp, uint32_t tick, uint32_t *at_tick, int *agrees);

#endif
