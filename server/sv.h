/* sv: fightd's network thread: the ENet host, its peers, the door, deadlines,
 * rate limits, the tick that steps the matches (sv_match.h), and the storage
 * thread behind it (sv_store.h).
 *
 * Two threads. This one is the only one that touches ENet, and it never waits
 * for the disk. Each frame (sv_frame) runs the ticks that are due (SV_TICK_HZ
 * a second on absolute deadlines of CLOCK_MONOTONIC, each one's lateness
 * measured: how long after its deadline it began), hands on what the storage
 * thread answered, and services ENet until the next deadline, woken at once
 * by a datagram, an answer or the deadline (poll on the socket, the results'
 * eventfd and a timerfd). Every request but hello goes to the storage thread
 * (sv_store.h), which answers them in the order each connection sent them,
 * with group commit: an acknowledged write is on disk. When its job queue is
 * full a request is answered `busy` at once. Inputs stay here: they are
 * per-tick traffic with a budget of their own (sv_match.h).
 *
 * Accounts: hello_ok gives each connection a random challenge; register and
 * login sign it with the player's Ed25519 key (proto_auth_message), so a
 * captured login is worth nothing on another connection. The storage thread
 * checks the signatures and tells this one who logged in.
 *
 * Sealed sessions (seal.h): hello_ok also carries this connection's half of
 * the session keys, the login the client's, under the signature. When the
 * storage thread says who logged in, this thread derives the keys, and from
 * the login's answer on every message each way is sealed: sv_packet seals
 * what goes out, sv_open opens what comes in before anything reads it. What
 * does not open (a forgery, a replay, a clear message) is dropped unread and
 * unanswered, counted per connection and in the summary line, and told in
 * one line per connection at most every SV_REFUSAL_LOG_S.
 *
 * One host must not stop or starve the server (the limits are SvLimits, see
 * sv_admit.h):
 * - A network error (a datagram over ENet's 4096-byte MTU, a send that fails)
 *   is logged and the frame goes on; datagrams from port 0 or from addresses
 *   no reply can reach are dropped unread by sv's ENet intercept.
 * - The intercept is also the door: a connect from a banned address is
 *   dropped before ENet spends a slot on it. At an address that already
 *   holds per_address connections (a household behind one router), the
 *   address's oldest handshake or connection that has not logged in (nor has
 *   a login under way) makes room for the newcomer; when all of them are
 *   logged in, the connect is dropped. When every slot is taken, the oldest
 *   handshake, else the oldest connection that has not logged in, makes room.
 * - Deadlines: the ENet handshake (handshake_ms), hello (hello_ms after the
 *   connect) and register or login (login_ms after the hello).
 * - Every connection has a token bucket (cfg.rate requests per second, bursts
 *   of SV_BURST_SECONDS worth). The first request over it is answered with a
 *   rate error; the requests of the next mute_ms are dropped unread; the
 *   strikes-th time the connection is dropped and its address banned.
 *   SV_MAX_MALFORMED malformed messages drop it too. Inputs do not count.
 * - What waits to be sent to a connection (the reliable bytes ENet holds for
 *   it, until acknowledged) is capped at queue_kb; a reader that slow is
 *   dropped. Snapshots are unreliable and do not count.
 * - Registrations are metered per address and server-wide (sv_store.h).
 * - The log is one escaped line per event, metered per address and globally
 *   (sv_log.h), with a summary of what was suppressed.
 *
 * Slots: sv->peer[i] belongs to the ENet peer host->peers[i] for the host's
 * whole life (peer->data points at it), so the intercept and the deadlines see
 * handshakes that have not produced an ENet event yet.
 *
 * Life cycle: sv_init (opens and migrates the database, binds, starts the
 * storage thread), then sv_frame until the caller wants to stop, then
 * sv_shutdown (the live matches end unfinished and are stored, the storage
 * thread drains its jobs, every answer goes out, the database is
 * checkpointed).
 */
#ifndef FIGHT_SV_H
#define FIGHT_SV_H

#include "server/db/db.h"
#include "base/err.h"
#include "net/proto.h"
#include "sim/rig.h"
#include "server/sv_admit.h"
#include "server/sv_log.h"
#include "server/sv_match.h"
#include "server/sv_queue.h"
#include "server/sv_store.h"

#include "seal/seal.h"

#include <enet/enet.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>

#define SV_DEFAULT_PORT 7777
#define SV_DEFAULT_BIND "127.0.0.1"
#define SV_MAX_PEERS 128 /* the default of the peers limit: connections and handshakes */
#define SV_EVENTS_PER_FRAME 256
#define SV_RESULTS_PER_FRAME 1024 /* storage answers handed on in one frame */
#define SV_BATCH_S 0.002          /* while matches run, the socket is served at most this often */
#define SV_CATCH_UP_TICKS 8       /* late ticks run back to back in one frame, at most */
#define SV_RT_PRIORITY 10         /* SCHED_FIFO priority of the network thread, when allowed */
#define SV_NICE_PRIORITY (-10)
#define SV_DEFAULT_RATE 100 /* requests per second per connection */
#define SV_BURST_SECONDS 2  /* a full bucket holds this many seconds of requests */
#define SV_MAX_MALFORMED 16 /* malformed messages before a peer is dropped */
/* The largest packet ENet reassembles for us. Bigger than PROTO_MAX_MESSAGE on
 * purpose: an oversized message reaches the codec and gets a limit error
 * naming its size, instead of vanishing unacknowledged. */
#define SV_MAX_PACKET (64 * 1024)
#define SV_PEER_TIMEOUT_MS 10000       /* a silent peer is dropped after this */
#define SV_MAX_WAITING_DATA (1u << 20) /* bytes a peer may have in flight to us */
#define SV_LOG_SUMMARY_S 2.0           /* at most one summary of suppressed lines per */
#define SV_NET_ERROR_LOG_S 1.0         /* at most one line about network errors per */
#define SV_STRIKE_MEMORY_S 60.0        /* a connection's rate strikes are forgotten after */
#define SV_REFUSAL_LOG_S 5.0           /* one line per address about refused connects per */

typedef struct SvConfig {
    const char *bind;       /* NULL: SV_DEFAULT_BIND */
    int port;               /* 0: any free port */
    const char *db_path;    /* required */
    int rate;               /* 0: SV_DEFAULT_RATE */
    FILE *log;              /* NULL: stderr */
    const SvLimits *limits; /* NULL: sv_limits_default */
    int normal_priority;    /* 1: do not ask for a real-time priority (see sv_init) */
    int bench_unsealed;     /* fightd-bench only, never fightd: offer SEAL_NONE (seal.h) */
} SvConfig;

struct Sv;

typedef struct SvPeer {
    struct Sv *sv;   /* the server this slot belongs to (set once) */
    ENetPeer *peer;  /* NULL: no connection of ours in this slot */
    uint32_t serial; /* tells a reused slot from the connection a queued reply was for */
    char addr[48];   /* "1.2.3.4:5678" */
    uint32_t ip;     /* the address, as ENet keeps it: its record is sv_addr_get(ip) */
    /* The handshake before ENet's connect event (times in seconds, monotonic). */
    int tracked;
    enet_uint32 connect_id;
    double seen_at;
    /* The connection. */
    double connected_at, hello_at;
    int hello;
    uint8_t challenge[PROTO_CHALLENGE_BYTES]; /* sent in hello_ok; register and login sign it */
    SealKx kx;                                /* its public half sent in hello_ok */
    Seal seal;                                /* on from the login (wiped with the slot) */
    long unopened;                            /* datagrams dropped because they did not open */
    double unopened_logged;                   /* when a line last told of one */
    int64_t player;                           /* 0: not logged in */
    char name[PROTO_MAX_NAME + 1];
    SvBucket requests;
    double muted_until;
    int strikes;      /* times over the rate, forgotten after SV_STRIKE_MEMORY_S */
    double strike_at; /* the last one */
    long ignored;     /* requests dropped unread while muted */
    int malformed;
    int auth_pending; /* registers and logins the storage thread has not answered yet */
    size_t queued;    /* bytes handed to ENet for this connection and not yet acknowledged */
} SvPeer;

typedef struct Sv {
    SvConfig cfg;
    SvLimits limits;
    ENetHost *host;
    Db *db;        /* the storage thread's while it runs */
    char addr[64]; /* "127.0.0.1:7777" as bound */
    uint32_t serial;
    int npeers;
    SvPeer *peer; /* npeers slots */
    SvQueue jobs, results;
    SvStore store;
    uint8_t *result_buf; /* SV_QUEUE_RECORD_MAX */
    uint8_t *job_buf;    /* SV_QUEUE_RECORD_MAX: a job's body and more, joined (sv_job) */
    SvMatches matches;
    ProtoMsg in, out;
    uint8_t buf[PROTO_MAX_MESSAGE];
    unsigned ciphers; /* what hello_ok offers (seal_ciphers, and SEAL_NONE for fightd-bench) */
    SvAddrTable addrs;
    SvLog log;
    /* The tick. */
    int timer_fd;
    double next_tick; /* the deadline of the next tick, monotonic seconds */
    uint64_t ticks;
    double late_worst_s; /* since the start */
    long late_ticks;     /* ticks that began a whole tick or more after their deadline */
    double summary_at;
    long net_errors, net_errors_logged; /* errors ENet reported; how many of them a line told */
    double net_error_at;
    long refused, evicted; /* connects dropped at the door; connections that made room */
    long ignored;          /* requests dropped unread (muted), since the last summary */
    long unopened;         /* datagrams dropped unopened (seal_open), since the last summary */
    long unopened_total;   /* the same, since the start */
    long requests, busy;   /* counters for the log */
    int stopping;          /* 1 shutting down, 2 the storage thread has drained */
    int events_left;       /* the last frame left ENet events for the next */
    double served_at;      /* when the last frame took what the socket held */
    int priority;          /* the network thread's: 2 real-time, 1 raised nice, 0 normal */
} Sv;

/* Opens the database (migrating it), binds the host and starts the storage
 * thread. sv->addr says where. Then, unless cfg->normal_priority, it asks the
 * kernel to run the calling thread (the network thread) at real-time
 * priority (SCHED_FIFO SV_RT_PRIORITY), or failing that at nice
 * SV_NICE_PRIORITY, so that a busy machine cannot delay a tick: the thread
 * sleeps between its deadlines and uses little CPU. Which it got is logged
 * (an unprivileged user gets neither, and runs as it is); the storage and log
 * threads keep the normal priority. */
int sv_init(Sv *sv, const SvConfig *cfg, Err *e);
/* One frame: the ticks that are due, the storage thread's answers, then what
 * arrives until the next tick's deadline (timeout_ms at most). */
int sv_frame(Sv *sv, int timeout_ms, Err *e);
/* Ends the live matches (unfinished, stored), lets the storage thread finish,
 * sends what is left, tells every peer goodbye, checkpoints and closes. */
void sv_shutdown(Sv *sv);

/* A log line "2024-01-31T12:00:00.123Z PEER what" (PEER "-" for none). A
 * line about a slot's peer (peer is that slot's addr) is charged to its
 * address's log budget, any other to the global one; see sv_log.h. */
void sv_log(Sv *sv, const char *peer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* The same, never suppressed: starting, stopping, signals. */
void sv_log_always(Sv *sv, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif
