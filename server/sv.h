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
 * Every peer has a token bucket (cfg.rate requests per second, bursts of
 * SV_BURST_SECONDS worth) and a count of malformed messages; at
 * SV_MAX_MALFORMED it is told why and disconnected. Every event is one log line:
 * UTC time, the peer's address, what happened.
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
#include "sv_stats.h"

#include <enet/enet.h>
#include <stdint.h>
#include <stdio.h>

#define SV_DEFAULT_PORT 7777
#define SV_DEFAULT_BIND "127.0.0.1"
#define SV_MAX_PEERS 128
#define SV_BATCH_MAX 64 /* replies waiting for one commit */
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
#define SV_MAX_WAITING_DATA (1u << 20) /* bytes a peer may have in flight */

typedef struct SvConfig {
    const char *bind;    /* NULL: SV_DEFAULT_BIND */
    int port;            /* 0: any free port */
    const char *db_path; /* required */
    int rate;            /* 0: SV_DEFAULT_RATE */
    FILE *log;           /* NULL: stderr */
} SvConfig;

typedef struct SvPeer {
    ENetPeer *peer;  /* NULL: free slot */
    uint32_t serial; /* tells a reused slot from the connection a queued reply was for */
    char addr[48];
    int hello;
    uint8_t challenge[PROTO_CHALLENGE_BYTES]; /* sent in hello_ok; register and login sign it */
    int64_t player;                           /* 0: not logged in */
    char name[PROTO_MAX_NAME + 1];
    double tokens;
    double refill_at; /* seconds, monotonic */
    int malformed;
    int registered;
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
    long requests, commits;            /* counters for the log */
} Sv;

/* Opens the database (migrating it) and binds the host. sv->addr says where. */
int sv_init(Sv *sv, const SvConfig *cfg, Err *e);
/* One frame: waits up to timeout_ms for traffic, handles it, commits, sends. */
int sv_frame(Sv *sv, int timeout_ms, Err *e);
/* Tells every peer goodbye, closes the database and the host. */
void sv_shutdown(Sv *sv);

/* A log line "2024-01-31T12:00:00.123Z PEER what" (PEER "-" for none). */
void sv_log(Sv *sv, const char *peer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
