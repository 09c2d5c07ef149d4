/* cl_impair: TEST ONLY. Latency and loss that the client library adds to one
 * connection's traffic, so that tests can see what a bad network does to a
 * match without one: the integration test holds that 2% loss on the tick
 * channel changes no outcome, and the game client's prediction test plays
 * through latency. A real client never sets it.
 *
 * What it does, in each direction: a datagram on the tick channel (inputs
 * out, snapshots in) is dropped with probability loss_pct; every message is
 * held latency_ms before it goes on (sent to ENet, or filed), tick-channel
 * ones plus or minus a uniform jitter_ms, so they may overtake each other as
 * datagrams do. The reliable channel is delayed, never dropped or reordered:
 * ENet promises it, and a test of the application's own resends would be a
 * test of ENet. Losses and jitter come from a seeded stream: a run replays.
 *
 * ClLine is the delay line: datagrams with the time they are due. Nothing
 * here allocates; a full line lets a message through at once.
 */
#ifndef FIGHT_CL_IMPAIR_H
#define FIGHT_CL_IMPAIR_H

#include <enet/enet.h>
#include <stdint.h>

#define CL_LINE_MAX 1024 /* datagrams held at once, per direction */

typedef struct ClImpair {
    int loss_pct;   /* 0 .. 100: tick-channel datagrams dropped, each way */
    int latency_ms; /* 0 .. 2000: added to every message, each way */
    int jitter_ms;  /* 0 .. latency_ms: tick channel only, uniform in [-jitter, +jitter] */
    uint64_t seed;  /* the stream of losses and jitter; 0: a fixed one */
} ClImpair;

typedef struct ClLineItem {
    ENetPacket *packet;
    uint8_t channel;
    double due; /* cl_now_s() */
} ClLineItem;

typedef struct ClLine {
    int count;
    ClLineItem item[CL_LINE_MAX]; /* in the order they were held */
    long dropped;                 /* tick-channel datagrams lost on purpose */
    long held;                    /* messages delayed */
} ClLine;

/* Is impair on at all? */
int cl_impair_active(const ClImpair *imp);

/* Decides a datagram's fate: 0 dropped (counted in line), else *due is when
 * it may go on. rng is the caller's stream (never 0). */
int cl_impair_decide(const ClImpair *imp, uint64_t *rng, ClLine *line, int channel, double now,
                     double *due);

/* Holds packet until due; 0, or -1 when the line is full (then the caller
 * lets it through at once). */
int cl_line_hold(ClLine *line, ENetPacket *packet, int channel, double due);
/* The oldest held datagram that is due by now (removed from the line), or
 * NULL; *channel gets its channel. */
ENetPacket *cl_line_take(ClLine *line, double now, int *channel);
/* When the next held datagram is due (a large number when none is). */
double cl_line_next_due(const ClLine *line);
/* Destroys what is held. */
void cl_line_clear(ClLine *line);

#endif
