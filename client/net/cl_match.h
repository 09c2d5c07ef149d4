/* cl_match: a connection's match session, for fight-bot, the game client and
 * the tests.
 *
 * A state machine with no socket and no clock of its own (the clm_
 * functions below): it takes events (a decoded message, a reply, the time)
 * and says what happened (ClMatchEvent) or fills in what to send (an input).
 * cl_net owns one per ClNet (c->match) and drives it: cl_poll files what
 * arrives, and the session's calls (cl_queue, cl_match_input, ...; see
 * cl_net.h) give it the clock and send what it asks. Nothing here blocks or
 * allocates, so a 60 fps render loop calls cl_poll(c, 0) and then reads the
 * session each frame:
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
#include "sim/rig.h"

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

/* What a message, a reply or the clock did to the session. */
typedef enum ClMatchEvent {
    CLM_NONE = 0,     /* nothing of this session's, or nothing changed */
    CLM_STARTED = 1,  /* match_start taken: LIVE (setup_ok says whether it set up) */
    CLM_SNAPSHOT = 2, /* a snapshot taken: the newest */
    CLM_STALE = 3,    /* a snapshot older than the newest: dropped */
    CLM_BAD = 4,      /* dropped: it failed the check (bad_msg) */
    CLM_ENDED = 5,    /* match_end: OVER */
    CLM_FAILED = 6,   /* given up: FAILED (bad_msg) */
    CLM_ERROR = 7     /* an error about the match (last_error) */
} ClMatchEvent;

/* ---- the state machine: no socket, no clock; cl_net drives it ----
 *
 * Times (now) are the driver's monotonic seconds (cl_now_s), ping_ms its
 * round-trip time. The driver sends what clm_input fills in and counts it in
 * inputs_sent once sent. */

/* ERR_STATE when a match is asked for or on (one at a time), else 0. */
int clm_busy(const ClMatch *m, Err *e);
/* req (PROTO_QUEUE or PROTO_WATCH) went as request id at now: the match
 * before is forgotten and the session waits in QUEUED. */
void clm_asked(ClMatch *m, const ProtoMsg *req, uint32_t id, double now);
/* A leave went: a queue or a watch ends here; a fight ends with the
 * match_end of the forfeit. */
void clm_left(ClMatch *m);
/* OVER, FAILED (or a refused QUEUED) back to NONE, to queue again. */
void clm_done(ClMatch *m);

/* A match message (match_start, snapshot, match_end, or an error about the
 * match) that arrived at now. rig is the built-in rig a match_start's setup
 * is built on (NULL: it could not be loaded, and the setup fails). */
ClMatchEvent clm_file(ClMatch *m, const ProtoMsg *msg, const Rig *rig, double now);
/* The reply to the session's own request (an error refuses a queue). */
ClMatchEvent clm_reply(ClMatch *m, const ProtoMsg *msg);
/* The deadlines (see "Trust"), at now. */
ClMatchEvent clm_expire(ClMatch *m, double now);

/* The age-th newest snapshot (0 the newest), or NULL. */
const ClSnapshot *clm_snapshot(const ClMatch *m, int age);
/* The newest state: the newest snapshot's, else the match's initial state. */
const MatchState *clm_state(const ClMatch *m);
/* The tick the server is at now (negative in the lead-in), and the tick an
 * input made now is for (see cl_match_next_tick). */
double clm_server_tick(const ClMatch *m, double now, double ping_ms);
uint32_t clm_next_tick(const ClMatch *m, double now, double ping_ms);
/* Records bits as the input of tick and fills *out with the PROTO_INPUT to
 * send (the last PROTO_INPUT_HISTORY ticks). As cl_match_input. */
int clm_input(ClMatch *m, uint32_t tick, uint8_t bits, ProtoMsg *out, Err *e);
/* Of the last CL_LOSS_WINDOW ticks up to the newest snapshot, the share whose
 * snapshot never came (0 .. 1). */
double clm_loss(const ClMatch *m);

/* A match list's entry (cl_match_list) in words, as fight-bot matches and
 * fight's lists print it: its result ("live (2 watching)", "alice wins 2-1
 * (finished)") and when it started ("2026-12-24T19:50:19Z", UTC). */
void cl_match_info_result(const ProtoMatchInfo *m, char *out, size_t cap);
void cl_match_info_when(const ProtoMatchInfo *m, char *out, size_t cap);

#endif
