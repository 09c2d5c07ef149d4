/* sv_match: the matches fightd referees, on its network thread.
 *
 * Finding a match: a queue request, once the storage thread has checked the
 * player and copied the attacks it names (an SvTicket), either pairs with the
 * first waiting player who asked for the same rules or waits for one; against
 * a server bot (a stock script, stock.h, with the stock loadout) the match
 * begins at once. A connection is in at most one match, queue or audience at
 * a time, and so is a player.
 *
 * A match, tick by tick (sv_match_tick, every SV_TICK_HZ-th of a second):
 *   - SV_LEAD_TICKS after match_start, tick 0 is stepped; then one a tick.
 *   - Each fighter's input for the tick is the one its client stamped with
 *     that tick (inputs arrive ahead, up to SV_INPUT_AHEAD_TICKS; the client
 *     stamps what its player does with the server's tick plus
 *     SV_INPUT_DELAY_TICKS); with none, its last input is applied again and
 *     counted. A server bot decides its input for tick T + SV_INPUT_DELAY_TICKS
 *     from the state after tick T, as a client would.
 *   - match_step, replay_record, and one snapshot (the whole state, its hash,
 *     how far each fighter's inputs reach) sent to both fighters and every
 *     spectator: one ENet packet, unreliable and sequenced on channel 1.
 *   - It ends by KO or time (the simulation's), or by forfeit: a fighter's
 *     connection goes, it sends leave, or no input of its arrives for
 *     forfeit_ms. The record (result, the server's worst tick lateness during
 *     the match, the replay) goes to the storage thread; match_end follows to
 *     fighters and spectators once it is stored (or could not be).
 *
 * A match's row is also written when it begins, so that its id is the one
 * spectators see; ids come from db_match_next_id at start-up and are never
 * used twice.
 *
 * Privacy: a match that uses a private attack (either loadout, as copied in:
 * SvTicket.uses_private) is its players' alone. Any other connection gets
 * the answers of a match that does not exist: its watch the same not_found
 * words, and the live list leaves it out. Its opponent sees the attacks (in
 * match_start): it fights them and must simulate them.
 *
 * Inputs have their own budget (SV_INPUT_PER_TICK a tick, bursts of
 * SV_INPUT_BURST, per fighter), never the request rate; errors about inputs
 * (no match, a spectator's, another match's, a tick too far ahead or behind,
 * over the budget) are at most SV_INPUT_ERRORS_PER_S a second per connection,
 * the rest counted. Nothing an input does stops a match.
 *
 * Memory: every match slot and its Replay (about 85 KB) are allocated once,
 * one per connection slot (a match has at least one connection), at
 * sv_match_init; nothing is allocated per tick.
 */
#ifndef FIGHT_SV_MATCH_H
#define FIGHT_SV_MATCH_H

#include "base/err.h"
#include "sim/match.h"
#include "net/proto.h"
#include "sim/replay.h"
#include "sim/script.h"
#include "server/sv_admit.h"
#include "server/sv_store.h"

#include <stdint.h>

#define SV_INPUT_DELAY_TICKS 3   /* 50 ms */
#define SV_LEAD_TICKS 30         /* match_start to tick 0: 0.5 s */
#define SV_INPUT_AHEAD_TICKS 120 /* an input may be for at most this many ticks ahead - 1 */
#define SV_INPUT_BEHIND_TICKS                                                                      \
    120                     /* a newest input further behind is an error, not a late datagram */
#define SV_INPUT_RING 256   /* ticks of inputs held per fighter (> AHEAD) */
#define SV_INPUT_PER_TICK 4 /* input messages a fighter may send a tick */
#define SV_INPUT_BURST 128  /* a client catching up after a stall sends many at once */
#define SV_INPUT_ERRORS_PER_S 4
#define SV_SPECTATORS_MAX 32
#define SV_BOT_PREFIX "bot:"

typedef enum SvMatchPhase {
    SV_MATCH_FREE = 0,
    SV_MATCH_LEAD = 1,    /* begun: tick 0 comes after the lead-in */
    SV_MATCH_RUNNING = 2, /* stepping */
    SV_MATCH_STORING = 3  /* over: its record is with the storage thread */
} SvMatchPhase;

typedef struct SvFighter {
    int slot;        /* its connection; -1 for a server bot */
    uint32_t serial; /* of that connection */
    int64_t player;  /* 0 for a bot */
    char name[PROTO_MAX_FIGHTER + 1];
    int gone; /* its connection went, or it conceded */
    const ScriptProgram *bot;
    ScriptBot bot_state;
    uint8_t input[SV_INPUT_RING];
    uint32_t held[SV_INPUT_RING]; /* tick + 1 of the input in that cell; 0: none */
    uint32_t input_next;          /* one past the newest tick held */
    uint8_t last;                 /* applied last, repeated when one is missing */
    double heard;                 /* its last input message, monotonic seconds */
    SvBucket budget;
    long over_budget;
    double budget_told; /* when it last heard it was over */
    uint32_t repeated, late;
} SvFighter;

typedef struct SvMatch {
    int phase;
    int64_t id;
    int lead; /* ticks of the lead-in left */
    int64_t started_at;
    MatchSetup setup;
    MatchState st;
    Replay *replay;
    SvFighter fighter[MATCH_FIGHTERS];
    int uses_private; /* a loadout held a private attack: the players' alone */
    int spectators;
    int spectator_slot[SV_SPECTATORS_MAX];
    uint32_t spectator_serial[SV_SPECTATORS_MAX];
    double worst_late_s;
    ProtoMatchEnd end; /* once over */
    int record_waits;  /* the end's record did not fit the job queue yet */
} SvMatch;

/* A player waiting for an opponent. */
typedef struct SvWaiting {
    int slot;
    uint32_t serial;
    int64_t player;
    char name[PROTO_MAX_NAME + 1];
    uint8_t rounds_to_win, round_seconds;
    Loadout loadout;
    int uses_private;
} SvWaiting;

typedef struct SvMatches {
    int capacity; /* match slots: one per connection slot */
    SvMatch *match;
    Replay *replays; /* one per match slot */
    int nwaiting;
    SvWaiting *waiting;
    Rig rig; /* the built-in rig, loaded once */
    int nbots;
    ScriptProgram *bot; /* the stock scripts, compiled */
    Loadout stock;
    int64_t next_id;
    uint8_t *blob; /* REPLAY_MAX_BYTES: a record's replay */
    uint8_t *snap; /* PROTO_MAX_MESSAGE: a snapshot's bytes */
    long started, finished, forfeits, unfinished, not_stored;
    int live; /* matches in their lead-in or running, as of the last tick */
} SvMatches;

struct Sv;
struct SvPeer;

/* Allocates capacity match slots, compiles the stock bots, and takes the
 * next match id from db. */
int sv_match_init(struct Sv *sv, int capacity, Db *db, Err *e);
void sv_match_free(struct Sv *sv);

/* One tick of every match; late is how late this tick began, seconds. */
void sv_match_tick(struct Sv *sv, double late);

/* An input message of p's (decoded). */
void sv_match_input(struct Sv *sv, struct SvPeer *p, const ProtoInput *in);
/* A queue request of p's, checked by the storage thread: answers it (ok or
 * an error) and pairs, waits, or begins a bot match. */
void sv_match_queue(struct Sv *sv, struct SvPeer *p, int64_t player, const char *name,
                    uint32_t request_id, const SvTicket *t);
/* watch, leave and the live list, checked for a login: answers them
 * (stored_match: a watch's id is a stored match p's player may fetch, which
 * its not_found then says). */
void sv_match_request(struct Sv *sv, struct SvPeer *p, const ProtoMsg *req, int stored_match);
/* p's connection is going: out of the queue and the audience; a fighter
 * forfeits. */
void sv_match_gone(struct Sv *sv, struct SvPeer *p);
/* The storage thread stored (or not) a match's record. */
void sv_match_stored(struct Sv *sv, const SvStored *s);
/* The server stops: every match not over ends unfinished and is recorded.
 * Returns how many wait for their records to be stored. */
int sv_match_stop(struct Sv *sv);
/* Matches with a record still to be stored (phase STORING). */
int sv_match_storing(const struct Sv *sv);

#endif
