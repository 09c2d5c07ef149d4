/* match_util: clients that fight matches through the real fightd, for the
 * integration tests and fight-bench's server group. They use the client
 * library as the game does: a match session per connection, inputs stamped
 * by its clock, snapshots checked as they arrive.
 *
 * A MuFighter is one connection and what it saw: every snapshot's tick and
 * hash (the library keeps only the newest few), its match_start and
 * match_end. It may hold back a stretch of its inputs for good (hold_from,
 * hold_ticks), as a long loss would: the server must step those ticks with
 * the last input it has. mu_drive runs any number of them, each giving the
 * input that its MuInput says for every due tick, until all are over or a
 * deadline.
 */
#ifndef FIGHT_MATCH_UTIL_H
#define FIGHT_MATCH_UTIL_H

#include "net/cl_net.h"
#include "sim/script.h"

#include <stdint.h>

#define MU_TICKS_MAX MATCH_MAX_TICKS

/* The input a fighter gives for tick; ctx is the caller's. */
typedef uint8_t (*MuInput)(void *ctx, int side, uint32_t tick);

typedef struct MuFighter {
    ClNet net;
    MuInput input; /* NULL: no inputs (a spectator, or a fighter gone silent) */
    void *ctx;
    int ahead;           /* inputs are given this many ticks before they are due (0: when due) */
    int over;            /* match_end came */
    uint32_t seen_ticks; /* snapshots recorded */
    uint64_t hash[MU_TICKS_MAX]; /* by tick: the hash of its snapshot, 0 when none came */
    ProtoMatchStart start;
    ProtoMatchEnd end;
    /* A stretch lost for good: when hold_ticks > 0 no message carries the
     * inputs of ticks [hold_from, hold_from + hold_ticks), and no later
     * message's history reaches back into them. The messages are then made
     * here, not by cl_match_input, and input is asked again for the ticks of
     * each one's history: it must give a tick's bits from the tick alone. */
    uint32_t hold_from, hold_ticks;
    uint32_t hold_next; /* holding: the next tick to send */
} MuFighter;

/* Connects (from source, NULL: any), logs in as name (registering it) and,
 * when it has none, gives the player the four stock attacks as its loadout.
 * 0, or fails the test with what went wrong. */
void mu_player(MuFighter *f, const char *server, const char *source, const char *name);
/* The same, asking for a cipher of the sealed session (ClNet.cipher_wish). */
void mu_player_with(MuFighter *f, const char *server, const char *source, const char *name,
                    int cipher_wish);
/* Sends a queue request (mode, bot for PROTO_QUEUE_BOT, the rules) and waits
 * for its answer: 0, or the error (e says it). */
int mu_queue(MuFighter *f, int mode, const char *bot, int rounds, int seconds, Err *e);
/* The same for watching match id. */
int mu_watch(MuFighter *f, int64_t id, Err *e);
/* Drives the fighters until every one has its match_end, or timeout_ms: 0,
 * or -1 on the timeout or a lost connection (told on stdout). Each records
 * the snapshots it sees. */
int mu_drive(MuFighter *const *f, int n, int timeout_ms);
/* Polls every fighter until cond(ctx) holds or timeout_ms (cond NULL: for
 * timeout_ms); 1 when it held. */
int mu_until(MuFighter *const *f, int n, int (*cond)(void *ctx), void *ctx, int timeout_ms);

/* Sends req on c (cl_send) and returns its reply, whatever it is, as bytes
 * with the request id zeroed: what two answers are compared by, byte for
 * byte. */
size_t mu_reply_bytes(ClNet *c, ProtoMsg *req, uint8_t out[PROTO_MAX_MESSAGE]);

/* The stored replay of match id, fetched on c and decoded into r. */
void mu_fetch_replay(ClNet *c, int64_t id, Replay *r);

/* A fighter that gives the same bits every tick (ctx: a uint8_t, or NULL for 0). */
uint8_t mu_input_const(void *ctx, int side, uint32_t tick);

/* A fighter run by a bot script on the newest snapshot, as fight-bot does
 * (ctx: a MuScript; net its fighter's connection). */
typedef struct MuScript {
    const ScriptProgram *prog;
    ScriptBot bot;
    ClNet *net;
    int64_t match_id; /* the match the bot was started for */
} MuScript;
uint8_t mu_input_script(void *ctx, int side, uint32_t tick);

#endif
