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
 *
 * The server, as sv_match sees it: an import table (SvMatchImports, as
 * Quake III's game module sees its engine through gameImport_t) of the few
 * things it needs: send to a connection (a message, an error, a snapshot's
 * bytes), store a match's record, log, the time. sv.c fills it in; a unit test fills it with fakes
 * and drives the matches without a socket (tests/unit/test_sv_match.c). A connection is an
 * SvMatchConn (its slot, the serial that tells it from the slot's next
 * connection, its player); what sv_match keeps about one (its match, side,
 * queue place and input-error budget) is its SvSeat here.
 */
#ifndef FIGHT_SV_MATCH_H
#define FIGHT_SV_MATCH_H

#include "base/err.h"
#include "server/db/db.h"
#include "sim/match.h"
#include "net/proto.h"
#include "sim/replay.h"
#include "sim/script.h"
#include "server/sv_admit.h"
#include "server/sv_store.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#define SV_TICK_HZ RULES_TICK_HZ /* the matches step this often: the simulation's tick */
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

/* A connection: its slot (0 .. capacity - 1), the serial of the connection
 * in it, and its player (0: not logged in). */
typedef struct SvMatchConn {
    int slot;
    uint32_t serial;
    int64_t player;
} SvMatchConn;

/* All sv_match reaches of the server. A connection that has gone (slot and
 * serial no longer one) is sent nothing. */
typedef struct SvMatchImports {
    void *ctx; /* passed back to each */
    /* m (its request id as set) reliably to the connection. */
    void (*send)(void *ctx, int slot, uint32_t serial, ProtoMsg *m);
    /* Encoded bytes on channel (PROTO_CHANNEL_TICK unreliably), without the
     * cap on waiting replies: a snapshot. */
    void (*send_bytes)(void *ctx, int slot, uint32_t serial, int channel, const uint8_t *bytes,
                       size_t len);
    /* An error about a message of type request_type (request_id as given, 0
     * for none) to the connection, and logged. */
    void (*refuse)(void *ctx, int slot, uint32_t serial, uint8_t request_type, uint32_t request_id,
                   uint8_t code, const char *fmt, va_list ap);
    /* A match's row and its replay blob, to be stored: 0, or ERR_LIMIT when
     * the storage cannot take it yet (it is offered again on later ticks). */
    int (*store)(void *ctx, const DbMatch *rec, const uint8_t *replay, size_t len);
    /* A log line about the connection (slot -1: about none). */
    void (*log)(void *ctx, int slot, uint32_t serial, const char *fmt, va_list ap);
    double (*now)(void *ctx);   /* monotonic seconds */
    int64_t (*wall)(void *ctx); /* seconds since 1970 UTC: the records' times */
} SvMatchImports;

/* What sv_match keeps about a connection (by slot). */
typedef struct SvSeat {
    uint32_t serial; /* the connection it is about; another in the slot starts afresh */
    int64_t player;
    int match;             /* 1 + the index of the match fought or watched; 0: none */
    int side;              /* 0, 1: its fighter; PROTO_SIDE_SPECTATOR: watching */
    int waiting;           /* in the queue for a match */
    SvBucket input_errors; /* errors about its inputs, at most SV_INPUT_ERRORS_PER_S a second */
    long input_errors_lost;
} SvSeat;

typedef struct SvMatches {
    SvMatchImports im;
    int forfeit_ms; /* a fighter silent this long forfeits */
    int capacity;   /* match slots: one per connection slot */
    SvMatch *match;
    Replay *replays; /* one per match slot */
    int nwaiting;
    SvWaiting *waiting;
    SvSeat *seat; /* capacity: one per connection slot */
    Rig rig;      /* the built-in rig, loaded once */
    int nbots;
    ScriptProgram *bot; /* the stock scripts, compiled */
    Loadout stock;
    int64_t next_id;
    uint8_t *blob; /* REPLAY_MAX_BYTES: a record's replay */
    uint8_t *snap; /* PROTO_MAX_MESSAGE: a snapshot's bytes */
    ProtoMsg out;  /* what is being sent */
    long started, finished, forfeits, unfinished, not_stored;
    int live; /* matches in their lead-in or running, as of the last tick */
} SvMatches;

/* Allocates capacity match slots (one per connection slot), compiles the
 * stock bots; im is copied; match ids start at next_id. */
int sv_match_init(SvMatches *ms, int capacity, const SvMatchImports *im, int forfeit_ms,
                  int64_t next_id, Err *e);
void sv_match_free(SvMatches *ms);

/* One tick of every match; late is how late this tick began, seconds. */
void sv_match_tick(SvMatches *ms, double late);

/* An input message of c's (decoded). */
void sv_match_input(SvMatches *ms, const SvMatchConn *c, const ProtoInput *in);
/* A queue request of c's, checked by the storage thread: answers it (ok or
 * an error) and pairs, waits, or begins a bot match. */
void sv_match_queue(SvMatches *ms, const SvMatchConn *c, int64_t player, const char *name,
                    uint32_t request_id, const SvTicket *t);
/* watch, leave and the live list, checked for a login: answers them
 * (stored_match: a watch's id is a stored match c's player may fetch, which
 * its not_found then says). */
void sv_match_request(SvMatches *ms, const SvMatchConn *c, const ProtoMsg *req, int stored_match);
/* c's connection is going: out of the queue and the audience; a fighter
 * forfeits. */
void sv_match_gone(SvMatches *ms, const SvMatchConn *c);
/* The storage thread stored (or not) a match's record. */
void sv_match_stored(SvMatches *ms, const SvStored *s);
/* The server stops: every match not over ends unfinished and is recorded.
 * Returns how many wait for their records to be stored. */
int sv_match_stop(SvMatches *ms);
/* Matches with a record still to be stored (phase STORING). */
int sv_match_storing(const SvMatches *ms);

#endif
