/* fm_net: a match on a fightd as a source of states (fm_source.h's
 * "network"): fighting a server bot or another player, or watching a live
 * match.
 *
 * It drives the connection's match session (cl_match.h) from the room's
 * frames and never waits on the network:
 *
 *   advance   cl_poll(c, 0); the queue's or watch's reply; match_start (the
 *             server's setup replaces the stand-in one shown while waiting);
 *             the player's input byte recorded for the tick an input made now
 *             is for (cl_match_next_tick: the server's tick plus its input
 *             delay) and sent with its history, and given to the prediction;
 *             every new snapshot to the prediction (fm_predict_snapshot) and
 *             to the timeline, with the events it brought; match_end.
 *   present   the player's fighter predicted (fm_predict_view) at the
 *             server's tick now, between two ticks; the opponent between
 *             the server's snapshots FM_NET_INTERP_S behind their arrival; a
 *             spectator sees both that way.
 *   link      ENet's round trip, and the snapshots lost lately.
 *   rematch   the same queue request again once the match is over.
 *   close     a live match is conceded (cl_leave); the connection is closed
 *             when the source owns it.
 *
 * Clocks: the server's ticks are real time, so the network source reads
 * cl_now_s() for them and uses the room's clock only for the smoothing's dt.
 *
 * Input lead: cl_match_next_tick's estimate of the server's clock is as good
 * as ENet's ping, which sees the network but not every delay on the way (a
 * busy host, the test-only impairment). Every snapshot says how far the
 * server holds this fighter's inputs (input_next); when the server had to
 * step a tick without ours, the inputs go one tick earlier (lead), at most
 * once every FM_NET_LEAD_EVERY ticks and up to FM_NET_LEAD_MAX, so that a
 * slow path costs a little delay instead of lost presses.
 *
 * Events: a snapshot of tick n + 1 right after one of tick n is stepped here
 * from tick n with the inputs the newer one holds; when that gives the
 * server's hash, its events go to the room's log (a lost snapshot costs its
 * tick's events, never a wrong one).
 *
 * The status line says what the player is waiting for, that the match ended
 * by forfeit, or that the connection was lost (which forfeits the match: the
 * server plays on without us and stores the result).
 */
#ifndef FIGHT_FM_NET_H
#define FIGHT_FM_NET_H

#include "net/cl_net.h"
#include "fight/fm_predict.h"

#define FM_NET_INTERP_S 0.07 /* the opponent drawn this far behind the newest snapshot */
#define FM_NET_LEAD_MAX 12   /* ticks of extra input lead, at most */
#define FM_NET_LEAD_EVERY 20 /* ticks between two raises of the lead */

typedef enum FmNetState {
    FM_NET_WAITING = 0, /* queued or watching: no match_start yet */
    FM_NET_LIVE = 1,
    FM_NET_OVER = 2,   /* match_end came */
    FM_NET_FAILED = 3, /* refused, the connection went, or the server broke the rules */
} FmNetState;

typedef struct FmNetDesc {
    const Rig *rig;
    ClNet *net;      /* connected and logged in */
    int own_net;     /* 1: the source closes and frees net (mem_free) */
    ProtoQueue queue; /* what to ask for (and a rematch asks again) */
    int64_t watch;   /* > 0: watch this live match instead of queueing */
} FmNetDesc;

typedef struct FmNet {
    FmSource src; /* first: an FmNet is an FmSource */
    FmNetDesc desc;
    int state;               /* FmNetState */
    uint32_t request;        /* the queue or watch awaiting its reply, or 0 */
    MatchSetup setup;        /* the stand-in while waiting, then the server's */
    MatchState last;         /* the newest snapshot's state (or the start) */
    FmPredict predict;       /* fighting: the player's fighter */
    FmTimeline timeline;     /* the server's states, at their arrival (cl_now_s) */
    uint32_t input_ticks;    /* inputs given (ticks), for the tests */
    int lead;                /* ticks added to cl_match_next_tick (see above) */
    uint32_t lead_at;        /* the snapshot tick of the last raise */
    long short_ticks;        /* snapshots that showed a tick stepped without our input */
    uint8_t last_input;
    double last_present_s;   /* the room time of the last present (the smoothing's dt) */
    ProtoMatchEnd end;
    int matches;             /* match_starts seen (a rematch is the second) */
} FmNet;

/* Queues (or asks to watch) and returns at once; the room shows "waiting"
 * until match_start. On failure nothing is left open (net is closed when
 * owned). */
int fm_net_open(FmNet *m, const FmNetDesc *desc, Err *e);

/* Makes the player's server loadout usable for a queue with count 0: when
 * it is empty, saves the stock attacks as the player's and sets them as the
 * loadout (blocking, on a logged-in connection). *gave 1 when it did. */
int fm_net_ensure_loadout(ClNet *net, const Rig *rig, int *gave, Err *e);

#endif
