/* sv: fightd's network loop: the ENet host, its peers, and the requests they send.
 *
 * One thread. sv_frame waits for the first event, then drains what else has
 * arrived (at most SV_EVENTS_PER_FRAME), handling each request as it comes.
 * Writes share one database transaction per frame (group commit): their replies
 * wait in a queue until db_commit returns, and are sent only then, so an
 * acknowledged write is on disk; if the commit fails every waiting reply becomes
 * a PROTO_E_STORAGE error instead. Replies produced while no transaction is
 * open go out at once.
 *
 * Accounts: hello_ok gives each connection a random challenge; register and
 * login sign it with the player's Ed25519 key (proto_auth_message), so a
 * captured login is worth nothing on another connection. Writes go through one
 * path that finds a retried write id's first answer in the store, or does the
 * write and keeps its answer in the same transaction.
 *
 * One host must not stop or starve the server (the limits are SvLimits, see
 * sv_admit.h):
 * - A network error (a datagram over ENet's 4096-byte MTU, a send that fails)
 *   is logged and the frame goes on; datagrams from port 0 or from addresses
 *   no reply can reach are dropped unread by sv's ENet intercept.
 * - The intercept is also the door: a connect from an address that already
 *   holds per_address connections, or is banned, is dropped before ENet spends
 *   a slot on it; when every slot is taken, the oldest handshake, else the
 *   oldest connection that has not logged in, makes room for the newcomer.
 * - Deadlines: the ENet handshake (handshake_ms), hello (hello_ms after the
 *   connect) and register or login (login_ms after the hello).
 * - Every connection has a token bucket (cfg.rate requests per second, bursts
 *   of SV_BURST_SECONDS worth). The first request over it is answered with a
 *   rate error; the requests of the next mute_ms are dropped unread; the
 *   strikes-th time the connection is dropped and its address banned.
 *   SV_MAX_MALFORMED malformed messages drop it too.
 * - What waits to be sent to a connection (the bytes ENet holds for it, until
 *   acknowledged) is capped at queue_kb; a reader that slow is dropped.
 * - Registrations are metered per address and server-wide (sv_admit_register).
 * - The log is one escaped line per event, metered per address and globally
 *   (sv_log.h), with a summary of what was suppressed.
 *
 * Slots: sv->peer[i] belongs to the ENet peer host->peers[i] for the host's
 * whole life (peer->data points at it), so the intercept and the deadlines see
 * handshakes that have not produced an ENet event yet.
 *
 * Life cycle: sv_init, then sv_frame until the caller wants to stop (the
 * transaction of a frame always ends within that frame), then sv_shutdown.
 */
#ifndef FIGHT_SV_H
#define FIGHT_SV_H

#include "db.h"
#include "err.h"
#include "proto.h"
#include "rig.h"
#include "sv_admit.h"
#include "sv_log.h"
#include "sv_stats.h"

#include <enet/enet.h>
#include <stdint.h>
#include <stdio.h>

#define SV_DEFAULT_PORT 7777
#define SV_DEFAULT_BIND "127.0.0.1"
#define SV_MAX_PEERS 128 /* ENet peers: connections and handshakes together */
#define SV_BATCH_MAX 64  /* replies waiting for one commit */
#define SV_EVENTS_PER_FRAME 256
#define SV_DEFAULT_RATE 100 /* requests per second per connection */
#define SV_BURST_SECONDS 2  /* a full bucket holds this many seconds of requests */
#define SV_MAX_MALFORMED 16 /* malformed messages before a peer is dropped */
/* The largest packet ENet reassembles for us. Bigger than PROTO_MAX_MESSAGE on
 * purpose: an oversized message reaches the codec and gets a limit error
 * naming its size, instead of vanishing unacknowledged. */
#define SV_MAX_PACKET (64 * 1024)
#define SV_MAX_REGISTER 4              /* registrations per connection */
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
    int64_t player;                           /* 0: not logged in */
    char name[PROTO_MAX_NAME + 1];
    SvBucket requests;
    double muted_until;
    int strikes;      /* times over the rate, forgotten after SV_STRIKE_MEMORY_S */
    double strike_at; /* the last one */
    long ignored;     /* requests dropped unread while muted */
    int malformed;
    int registered;
    size_t queued; /* bytes handed to ENet for this connection and not yet acknowledged */
} SvPeer;

typedef struct SvPending {
    int slot;
    uint32_t serial;
    uint8_t type; /* the request's */
    uint32_t request_id;
    int logs_in; /* a register reply: undo the peer's login if the commit fails */
    size_t len;
} SvPending;

typedef struct Sv {
    SvConfig cfg;
    SvLimits limits;
    ENetHost *host;
    Db *db;
    Rig rig;
    char addr[64]; /* "127.0.0.1:7777" as bound */
    uint32_t serial;
    SvPeer peer[SV_MAX_PEERS];
    SvPending pending[SV_BATCH_MAX];
    int npending;
    uint8_t *pending_bytes; /* SV_BATCH_MAX * PROTO_MAX_MESSAGE */
    SvStats stats;          /* attack stats by their poses */
    DbAttackPage page;      /* a list's rows */
    ProtoMsg in, out;
    uint8_t buf[PROTO_MAX_MESSAGE];
    uint8_t stored[PROTO_MAX_MESSAGE]; /* a write's answer, as the store keeps it */
    SvAddrTable addrs;
    SvBucket registrations; /* server-wide */
    SvLog log;
    double summary_at;
    long net_errors, net_errors_logged; /* errors ENet reported; how many of them a line told */
    double net_error_at;
    long refused, evicted;  /* connects dropped at the door; connections that made room */
    long ignored;           /* requests dropped unread (muted), since the last summary */
    long requests, commits; /* counters for the log */
} Sv;

/* Opens the database (migrating it) and binds the host. sv->addr says where. */
int sv_init(Sv *sv, const SvConfig *cfg, Err *e);
/* One frame: waits up to timeout_ms for traffic, handles it, commits, sends. */
int sv_frame(Sv *sv, int timeout_ms, Err *e);
/* Tells every peer goodbye, closes the database and the host. */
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

/* The register handler's admission check, made once the request is well
 * formed and before the store is touched: 1 when p may register now; else p
 * has been answered with a rate error saying when it may try again. Every
 * attempt that gets this far counts (a name taken too), per address and
 * server-wide. */
int sv_admit_register(Sv *sv, SvPeer *p);

#endif
