/* fm_local: a practice match against a bot, run here (fm_source.h's
 * "practice" source).
 *
 * The shared simulation steps the match at RULES_TICK_HZ on the room's clock:
 * tick k is due at start + k / 60 s, and every advance steps the ticks that
 * have come due with the player's input of that frame, while the bot (a
 * ScriptBot running one of the bot scripts) reads the state and gives its
 * own. A stalled frame steps at most FM_LOCAL_MAX_CATCHUP ticks and lets the
 * clock slip rather than running the fight fast. Every tick is recorded as a
 * replay (replay.h), which the end screen can save; the practice match is
 * also the reference the network source is tested against (the same inputs
 * re-simulated headless give the same states).
 *
 * The player is fighter `me` (0 unless told); an autopilot script may play the
 * player's fighter instead (the benchmark, demonstrations). Drawn one tick
 * behind the newest, between the last two ticks, so that motion is smooth at
 * any display rate. Allocates the replay (about 85 KB): fm_local_close frees
 * it.
 */
#ifndef FIGHT_FM_LOCAL_H
#define FIGHT_FM_LOCAL_H

#include "fight/fm_source.h"
#include "sim/replay.h"
#include "sim/script.h"

#define FM_LOCAL_MAX_CATCHUP 8 /* ticks one advance may step after a stall */

typedef struct FmLocalDesc {
    const Rig *rig;
    Loadout loadout[MATCH_FIGHTERS]; /* the player's at [me], the bot's at the other */
    MatchOptions options;            /* zero fields: the defaults (best of three, 60 s) */
    int me;                          /* 0 or 1 */
    const ScriptProgram *bot;        /* the opponent's script (kept by pointer) */
    const char *bot_name;            /* "counter": shown as "bot: counter" (read at open) */
    const ScriptProgram *autopilot;  /* plays the player's fighter instead of the input, or NULL */
} FmLocalDesc;

typedef struct FmLocal {
    FmSource src; /* first: an FmLocal is an FmSource */
    MatchSetup setup;
    FmLocalDesc desc;
    MatchState st;       /* the newest tick */
    FmTimeline timeline; /* the ticks stepped, at the times they were due */
    ScriptBot bot, pilot;
    double start_s;  /* the room time tick 0 was due */
    double paused_s; /* when the pause began, or < 0 */
    Replay *replay;  /* every tick so far */
    int recorded;    /* replay_end has closed it */
    int rematches;
} FmLocal;

/* Builds the match (match_setup's checks, with their messages) and starts it
 * at now_s. ERR_NOMEM for the replay. */
int fm_local_open(FmLocal *m, const FmLocalDesc *desc, double now_s, Err *e);
void fm_local_close(FmLocal *m);

/* The replay blob of the match so far (closed as unfinished when it is not
 * over yet), into out (REPLAY_MAX_BYTES is always enough). */
int fm_local_replay_blob(FmLocal *m, uint8_t *out, size_t cap, size_t *len, Err *e);

#endif
