/* cl_match: a connection's match session, for fight-bot, the game client and
 * the tests.
 *
 * One per ClNet (c->match), filled by cl_poll as messages arrive; nothing
 * here blocks or allocates, so a 60 fps render loop calls cl_poll(c, 0) and
 * then reads the session each frame:
 *
 *   phase      NONE --cl_queue / cl_watch--> QUEUED --match_start--> LIVE
 *              --match_end--> OVER --cl_match_done--> NONE. A refused queue
 *              or watch goes back to NONE (last_error says why). A session
 *              the server broke faith with goes to FAILED (bad_msg says
 *              why; cl_match_done goes back to NONE): see "Trust".
 *   start      the match_start: the match id, the side (0 or 1, or
 *              PROTO_SIDE_SPECTATOR), the names, the options, both loadouts;
 *              setup is the MatchSetup built from it (checked against the
 *              server's digest), initial the state at tick 0.
 *   snapshots  the CL_SNAPSHOTS newest, each with its tick, hash, the server's
 *              input_next and its arrival time (cl_now_s), and its state
 *              checked: match_deserialize against the setup, and the hash
 *              recomputed. An older one than the newest (datagrams overtake)
 *              is counted as stale and dropped; one that fails the check is
 *              counted as bad (bad_msg says why).
 *   clock      cl_match_server_tick: the tick the server is at now, estimated
 *              from the arrivals of the least delayed snapshots and half the
 *              ping (before the first: from match_start and the lead-in).
 *   inputs     cl_match_next_tick is the tick an input made now is for (the
 *              server's tick now plus the input delay); cl_match_input(c,
 *              tick, bits) records a tick's bits and sends them with the last
 *              PROTO_INPUT_HISTORY ticks, so a lost datagram costs nothing. A
 *              tick skipped holds the bits before it.
 *   end        the match_end, once OVER; its text escaped (text_escape),
 *              as the last error's is.
 *
 * Trust: what the server pushes must fit what was asked for. A match_start
 * comes only to a session that asked (QUEUED, or just left the queue), and
 * must fit the request (cl_check_start: a fighter's side at tick 0 with the
 * rules the queue named, a watch's match on side 2). A snapshot of a tick
 * past what the rules allow (cl_check_max_ticks) or a match_end of more
 * ticks fails the session; a snapshot moves the clock at most
 * CL_CLOCK_JUMP_TICKS ahead, and the tick an input is due for never passes
 * the rules' last, so no server can make a client send inputs faster than
 * ticks pass. Deadlines, checked by every cl_poll: a queue against a server
 * bot, or a watch, without its match_start CL_MATCH_START_S after it was
 * asked; and a match that outlives its rules (its lead-in and every tick it
 * may have, plus a quarter, plus CL_MATCH_MARGIN_S) without its match_end.
 *
 * The game client draws between the newest snapshots (their arrival times
 * tell it how far to interpolate) and may predict its own fighter with the
 * same simulation from the newest state and its own inputs since.
 */
#ifndef FIGHT_CL_MATCH_H
#define FIGHT_CL_MATCH_H

#include "base/err.h"
#include "sim/match.h"
#include "net/proto.h"

#include <stdint.h>

#define CL_SNAPSHOTS 16        /* newest snapshots kept */
#define CL_INPUT_RING 256      /* ticks of this fighter's inputs kept, for the history */
#define CL_LOSS_WINDOW 60      /* ticks over which cl_match_loss counts missing snapshots */
#define CL_CLOCK_JUMP_TICKS 15 /* the clock moves ahead at most this much on one snapshot */
#define CL_MATCH_START_S 15.0  /* a bot queue's or a watch's match_start comes within this */
#define CL_MATCH_MARGIN_S 10.0 /* a match's end comes within its rules and this */

typedef enum ClMatchPhase {
    CL_MATCH_NONE = 0,   /* no match: queue or watch */
    CL_MATCH_QUEUED = 1, /* asked; waiting for the match to start */
    CL_MATCH_LIVE = 2,   /* match_start came: fighting (side 0, 1) or watching (side 2) */
    CL_MATCH_OVER = 3,   /* match_end came */
    CL_MATCH_FAILED = 4  /* given up: what the server sent broke the rules (bad_msg) */
} ClMatchPhase;

typedef struct ClSnapshot {
    uint32_t tick;
    uint64_t hash;
    uint32_t input_next[MATCH_FIGHTERS];
    double arrived; /* cl_now_s() */
    MatchState state;
} ClSnapshot;

typedef struct ClMatch {
    int phase;
    uint32_t request_id; /* the queue or watch that asked (0: none since the last done) */
    ProtoQueue asked;    /* the queue's request, when it was a queue */
    int64_t watch_id;    /* the match a watch asked for, else 0 */
    double asked_at;     /* cl_now_s() of the queue or watch */
    double give_up_at;   /* LIVE: when a match without its end is given up on */
    ProtoMatchStart start;
    int side;
    MatchSetup setup;
    MatchState initial;
    int setup_ok;    /* 0: the setup could not be built like the server's (bad_msg) */
    double started;  /* cl_now_s() when match_start came */
    double t0;       /* the clock: when the server stepped (will step) tick 0 */
    double clock_at; /* when t0 was last brought up to date */
    int snap_count, snap_head;
    ClSnapshot snap[CL_SNAPSHOTS];
    uint32_t first_tick; /* of the first snapshot */
    uint64_t seen;       /* bit k: a snapshot of the newest tick - k came */
    long snapshots;      /* accepted */
    long stale;          /* older than the newest: dropped */
    long bad;            /* failed the check: dropped */
    char bad_msg[ERR_MSG_MAX + 64];
    ProtoMatchEnd end;
    uint32_t input_next;          /* one past the newest tick given an input */
    uint8_t input[CL_INPUT_RING]; /* by tick % CL_INPUT_RING */
    long inputs_sent;
    ProtoError last_error; /* the last error about the match: refused queue, input */
    long errors;
} ClMatch;

struct ClNet;

/* Monotonic seconds: the clock of arrival times. */
double cl_now_s(void);

/* Asks for a match (q as the protocol's queue message) or to watch one:
 * returns the request's handle (cl_reply takes its ok), 0 with e set when
 * the session is not NONE or OVER (one match at a time) or the request
 * cannot go. */
uint32_t cl_queue(struct ClNet *c, const ProtoQueue *q, Err *e);
uint32_t cl_watch(struct ClNet *c, int64_t match_id, Err *e);
/* Leaves the queue, stops watching (the session goes back to NONE) or
 * concedes the match (match_end follows). A handle, or 0 with e. */
uint32_t cl_leave(struct ClNet *c, Err *e);

/* The session, to read. */
const ClMatch *cl_match(const struct ClNet *c);
/* OVER, FAILED (or a refused QUEUED) back to NONE, to queue again. */
void cl_match_done(struct ClNet *c);

/* The age-th newest snapshot (0 the newest), or NULL. */
const ClSnapshot *cl_match_snapshot(const struct ClNet *c, int age);
/* The newest state: the newest snapshot's, else the match's initial state. */
const MatchState *cl_match_state(const struct ClNet *c);

/* The tick the server is at now, as a real number (negative in the lead-in). */
double cl_match_server_tick(const struct ClNet *c);
/* The tick an input made now is for: the server's tick now plus the input
 * delay (0 in the lead-in). Every tick from input_next up to it is due an
 * input; a caller that gives one a tick calls cl_match_input for each. */
uint32_t cl_match_next_tick(const struct ClNet *c);
/* Records bits (PROTO_IN_* / INPUT_*) as the input of tick and sends the
 * last PROTO_INPUT_HISTORY ticks. tick must be at least input_next (ticks in
 * between hold the last bits) and at most input_next + CL_INPUT_RING / 2.
 * ERR_STATE when not fighting a live match. */
int cl_match_input(struct ClNet *c, uint32_t tick, uint8_t bits, Err *e);

/* Of the last CL_LOSS_WINDOW ticks up to the newest snapshot, the share whose
 * snapshot never came (0 .. 1). */
double cl_match_loss(const struct ClNet *c);

/* A match list's entry (cl_match_list) in words, as fight-bot matches and
 * fight's lists print it: its result ("live (2 watching)", "alice wins 2-1
 * (finished)") and when it started ("2026-12-24T19:50:19Z", UTC). */
void cl_match_info_result(const ProtoMatchInfo *m, char *out, size_t cap);
void cl_match_info_when(const ProtoMatchInfo *m, char *out, size_t cap);

/* cl_net.c's hooks: a match message arrived (match_start, snapshot,
 * match_end, or an error about the match), a reply to the session's own
 * request, and the deadlines checked at the end of each poll. Not for
 * callers. */
void cl_match_file(struct ClNet *c, const ProtoMsg *m, double now);
void cl_match_reply(struct ClNet *c, const ProtoMsg *m);
void cl_match_expire(struct ClNet *c, double now);
/* The built-in rig (loaded on first use), or NULL with e set. */
const Rig *cl_match_rig(struct ClNet *c, Err *e);

#endif
