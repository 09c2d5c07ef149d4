/* replay: a match as data, its compact blob, and re-simulating it.
 *
 * A replay holds everything that decides a match and what came of it: the
 * format and simulation versions, the rig's digest, the options (rounds, time
 * limit, seed), both loadouts as played (names included), the input stream
 * (two bytes a tick), the rounds' results, the outcome, the final state hash
 * and a hash every checkpoint_ticks ticks. Replaying the inputs through
 * match_step from match_start must give every recorded hash; replay_verify
 * does that and says where it first went wrong.
 *
 * The blob (replay_encode / replay_decode) is little-endian with every length
 * and count checked against its cap before it is used, and no trailing bytes;
 * the input stream is run-length coded (a byte pair and a LEB128 count per
 * run), which turns held buttons into a few bytes. A malformed blob gets an
 * error naming its byte offset. docs/replay.md describes the format byte by
 * byte.
 *
 * Recording: replay_begin from the setup, then replay_record after each
 * match_step with that tick's inputs and the state it produced, then
 * replay_end. The Replay struct is plain (no pointers, about 85 KB: allocate it
 * rather than put it on a small stack); nothing here allocates.
 */
#ifndef FIGHT_REPLAY_H
#define FIGHT_REPLAY_H

#include "base/err.h"
#include "sim/match.h"
#include "sim/rig.h"
#include "sim/sim_fp.h"

#include <stddef.h>
#include <stdint.h>

#define REPLAY_MAGIC "FRPL"
#define REPLAY_FORMAT_VERSION 1
#define REPLAY_CHECKPOINT_TICKS 60     /* a hash every second of play, when recording */
#define REPLAY_MIN_CHECKPOINT_TICKS 10 /* the closest a blob may space them */
#define REPLAY_MAX_CHECKPOINTS (MATCH_MAX_TICKS / REPLAY_MIN_CHECKPOINT_TICKS)
/* More than the largest blob any replay encodes to (every tick its own run,
 * the closest checkpoints): a blob longer than this is refused unread. */
#define REPLAY_MAX_BYTES (160u * 1024u)

typedef enum ReplayOutcome {
    REPLAY_FINISHED = 0,  /* the match ran to its end (winner, or -1 for a draw) */
    REPLAY_FORFEIT = 1,   /* the server ended it: the loser left or went silent */
    REPLAY_UNFINISHED = 2 /* stopped early without a result (winner -1) */
} ReplayOutcome;

typedef struct Replay {
    uint32_t format_version;
    uint32_t sim_version; /* RULES_SIM_VERSION of the recording */
    uint64_t rig_digest;  /* rig_digest of the recording's rig */
    MatchOptions options; /* resolved (no zeros) */
    Loadout loadout[MATCH_FIGHTERS];
    uint32_t ticks; /* inputs recorded */
    uint8_t input[MATCH_MAX_TICKS][MATCH_FIGHTERS];
    int round_count;
    MatchRound round[MATCH_MAX_ROUNDS];
    int outcome;          /* ReplayOutcome */
    int winner;           /* 0, 1, or -1 */
    uint64_t final_hash;  /* match_hash after the last input */
    int checkpoint_ticks; /* 0: none */
    int checkpoint_count; /* hashes after checkpoint_ticks, 2 * checkpoint_ticks, ... ticks */
    uint64_t checkpoint[REPLAY_MAX_CHECKPOINTS];
} Replay;

/* Starts a recording of the match setup describes: versions, the rig's
 * digest, options and loadouts; checkpoints every REPLAY_CHECKPOINT_TICKS. */
void replay_begin(Replay *r, const MatchSetup *setup);

/* Appends one tick: the inputs given to match_step and the state it left.
 * ERR_LIMIT once MATCH_MAX_TICKS are recorded. */
int replay_record(Replay *r, const uint8_t input[MATCH_FIGHTERS], const MatchState *after);

/* Closes the recording: the rounds played, the outcome and winner, the final
 * hash, from the last state. outcome REPLAY_FINISHED takes the winner from the
 * state; for a forfeit, winner is the fighter who stayed. */
void replay_end(Replay *r, const MatchState *last, int outcome, int winner);

/* Encodes into out (cap bytes; REPLAY_MAX_BYTES always suffices); *len gets
 * the size. ERR_LIMIT if cap is too small, ERR_INVALID for a replay that
 * breaks its own rules (counts over their caps). */
int replay_encode(const Replay *r, uint8_t *out, size_t cap, size_t *len, Err *e);

/* Decodes and checks a blob: "replay: offset 41: attack name length 0 is
 * outside [1, 32]". Versions are read, not judged: a replay of other rules
 * decodes, and replay_verify names the difference. */
int replay_decode(const uint8_t *blob, size_t len, Replay *out, Err *e);

/* The setup the replay was played with, built again with rig (which must
 * have the replay's digest; ERR_VERSION otherwise, as for replay_verify).
 * ERR_INVALID when its loadouts cannot be played under the rig, an attack
 * outside the rig's limits: "replay is invalid: fighter 0 slot 3 ("Thrust"):
 * start.lower_arm.x = -10 is outside [0, 150]". */
int replay_setup(const Replay *r, const Rig *rig, MatchSetup *setup, Err *e);

typedef struct ReplayCheck {
    uint32_t ticks;          /* ticks re-simulated */
    uint64_t hash;           /* the re-simulated final hash */
    int diverged_checkpoint; /* the first checkpoint that differs, or -1 */
    uint32_t agreed_tick;    /* the last tick known to agree (a checkpoint's), 0 if none */
    int round_count;         /* rounds the re-simulation finished */
    MatchRound round[MATCH_MAX_ROUNDS];
    int winner;
} ReplayCheck;

/* Re-simulates the replay with rig and compares every checkpoint, the final
 * hash, the rounds and the winner. ERR_OK when all agree; ERR_VERSION when it
 * was recorded under another simulation version or rig ("replay was recorded
 * under simulation version 3 with rig digest 0x..., this build has simulation
 * version 2 with rig digest 0x..."); ERR_INVALID when the replay is malformed
 * and nothing could be re-simulated (replay_setup's refusal, naming the attack,
 * the joint, the angle and the limit); ERR_MISMATCH when it diverges, naming
 * the tick ("checkpoint at tick 1260 differs (recorded 0x..., re-simulated
 * 0x...); the last agreement is at tick 1200"). out (may be NULL) gets what
 * the re-simulation found either way. */
int replay_verify(const Replay *r, const Rig *rig, ReplayCheck *out, Err *e);

const char *replay_outcome_name(int outcome);

#endif
