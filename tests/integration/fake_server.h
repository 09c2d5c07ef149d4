/* fake_server: a hostile fightd for the clients' tests.
 *
 * It speaks the protocol with the common codec over ENet on loopback, on a
 * thread of its own, so that a client in the test's thread (the library, or
 * fight-bot and fight run as programs) can block on it. Its answers are the
 * test's: a handler sees every request first and answers it as it likes (a
 * page whose cursor never moves, a reply with another id, a short replay
 * chunk, an error text with terminal escapes); what the handler leaves is
 * answered as a plain server would (hello_ok, register_ok, login_ok, an
 * empty list, a loadout of one attack, ok). A tick hook, called about once a
 * millisecond, sends pushes (match_start, snapshots) on the test's schedule.
 *
 * Every message leaves through fake_send, one place (a sealed session adds
 * its seal there). Counters say what came in: requests by type and inputs.
 *
 * The match helpers build what a real server would send for a match of the
 * stock loadouts: a match_start whose setup digest checks, and snapshots of
 * the real simulation, which the client's checks accept; a test then bends
 * one field.
 *
 * Threads: the handler and the tick hook run on the server's thread; a test
 * shares state with them through the counters (atomic) and its own atomics.
 */
#ifndef FIGHT_FAKE_SERVER_H
#define FIGHT_FAKE_SERVER_H

#include "sim/match.h"
#include "net/proto.h"
#include "seal/seal.h"

#include <enet/enet.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#define FAKE_RATE 100000 /* hello_ok's rate: the client never waits for its pacing */

#define FAKE_PEERS 8

typedef struct FakeServer FakeServer;

/* A request arrived (fs->from sent it): 1 when the handler answered it (or
 * chose not to), 0 for the plain answer. */
typedef int (*FakeHandler)(FakeServer *fs, const ProtoMsg *req, void *ctx);
/* Called between services, about every millisecond; now is fake_now(). */
typedef void (*FakeTick)(FakeServer *fs, double now, void *ctx);

struct FakeServer {
    ENetHost *host;
    ENetPeer *from; /* the peer of the message being handled, or the last one connected */
    int port;
    char server[64]; /* "127.0.0.1:PORT" */
    FakeHandler on_request;
    FakeTick on_tick;
    void *ctx;
    pthread_t thread;
    atomic_int stop;
    atomic_long requests[64]; /* by message type */
    atomic_long inputs;       /* input messages */
    atomic_long connects;
    ProtoMsg in, out; /* the server thread's scratch */
    uint8_t buf[PROTO_MAX_MESSAGE];
    uint8_t sealed[PROTO_MAX_MESSAGE + SEAL_OVERHEAD];
    /* Each connection's session, by its peer's slot: a key pair from its
     * connect (in hello_ok), sealed from the login on, as fightd does (the
     * clients refuse a session that goes on in clear). */
    struct FakeSession {
        SealKx kx;
        Seal seal;
    } session[FAKE_PEERS];
};

/* Starts the server on a free loopback port; 0, or fails the test. */
void fake_start(FakeServer *fs, FakeHandler on_request, FakeTick on_tick, void *ctx);
void fake_stop(FakeServer *fs);

/* Monotonic seconds. */
double fake_now(void);

/* The one way a message leaves: m to peer (fs->from when NULL), on the tick
 * channel unreliably for a snapshot, else reliably. */
void fake_send(FakeServer *fs, ENetPeer *peer, const ProtoMsg *m);
/* m as the reply to req (its request id set), to fs->from. */
void fake_reply(FakeServer *fs, const ProtoMsg *req, ProtoMsg *m);
/* An error reply to req with code and text. */
void fake_error(FakeServer *fs, const ProtoMsg *req, int code, const char *text);
/* A bare ok to req. */
void fake_ok(FakeServer *fs, const ProtoMsg *req);

/* ---- matches ---- */

typedef struct FakeMatch {
    MatchSetup setup;
    MatchState st;
    uint64_t id;
} FakeMatch;

/* A match of the stock loadouts under options (zeros: the defaults). */
void fake_match_init(FakeMatch *fm, uint64_t id, const MatchOptions *options);
/* Its match_start for side (0, 1, or PROTO_SIDE_SPECTATOR), at the state's
 * tick, lead_ticks before tick 0. */
void fake_match_start(const FakeMatch *fm, int side, int lead_ticks, ProtoMsg *out);
/* A snapshot of the state now. */
void fake_match_snapshot(const FakeMatch *fm, ProtoMsg *out);
/* One tick with no inputs. */
void fake_match_step(FakeMatch *fm);

#endif
