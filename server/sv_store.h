/* sv_store: fightd's storage thread. It owns the database and answers every
 * request but hello (and but inputs, which never leave the network thread),
 * in the order each connection sent them, so that the network thread, which
 * runs the matches' ticks, never waits for SQLite or for the disk.
 *
 * The two threads talk through two SvQueues (sv_queue.h):
 *
 *   jobs     network -> storage: a request as it arrived, with what the store
 *            needs of its connection (slot, serial, address, challenge); a
 *            match's record at its start and at its end; stop.
 *   results  storage -> network: a reply's bytes; a login or registration
 *            that made the connection a player's; a log line; a queue
 *            request checked (login, loadout loaded) for the network thread
 *            to pair; a request only the network thread can answer (watch,
 *            leave, the live match list), checked for a login (a watch also
 *            says whether its id is a stored match the player may fetch, for
 *            the words of its not_found); a match stored (or not); the
 *            drained mark at the end.
 *
 * Group commit and durability are what they were: the thread takes every job
 * waiting (up to SV_BATCH_MAX) and runs them in one transaction; every result
 * of the batch waits until db_commit returns, and if the commit fails each
 * reply produced after the batch's first write becomes a storage error (and a
 * registration's login is undone), so an acknowledged write is on disk. A
 * batch that writes nothing is answered at once.
 *
 * Logins: the store keeps the session of each connection slot (its player,
 * name and registrations, forgotten when the slot's serial changes), so that
 * a request pipelined right behind a login is served as that player; the
 * network thread learns of the login from its result. Registrations are
 * metered here (per address and server-wide), in the store's own address
 * table: the network thread's never sees them.
 *
 * The store never touches ENet or the network thread's state; everything it
 * says goes through results. Life cycle: sv_store_init (on the caller's
 * thread, with the database open), sv_store_start, ... a STOP job ...,
 * sv_store_join, sv_store_free.
 */
#ifndef FIGHT_SV_STORE_H
#define FIGHT_SV_STORE_H

#include "server/db/db.h"
#include "base/err.h"
#include "net/proto.h"
#include "sim/rig.h"
#include "server/sv_admit.h"
#include "server/sv_queue.h"
#include "server/sv_stats.h"

#include <pthread.h>
#include <stdint.h>

#define SV_BATCH_MAX 64                     /* jobs in one transaction */
#define SV_JOBS_BYTES (4u * 1024 * 1024)    /* the jobs queue */
#define SV_RESULTS_BYTES (8u * 1024 * 1024) /* the results queue */
#define SV_ADDR_LEN 48                      /* "1.2.3.4:5678" */

typedef enum SvJobKind {
    SV_JOB_REQUEST = 1, /* body: the request's bytes */
    SV_JOB_MATCH = 2,   /* body: a DbMatch, then its replay blob */
    SV_JOB_STOP = 3
} SvJobKind;

typedef struct SvJob {
    uint8_t kind;
    int32_t slot;
    uint32_t serial;
    uint32_t ip; /* as ENet keeps it */
    char addr[SV_ADDR_LEN];
    uint8_t challenge[PROTO_CHALLENGE_BYTES];
    uint8_t kx_public[PROTO_KX_BYTES]; /* the server's half of the session keys: signed too */
    uint8_t ciphers;                   /* what hello_ok offered: signed too */
} SvJob;

typedef enum SvResultKind {
    SV_RESULT_REPLY = 1,  /* body: the reply's bytes */
    SV_RESULT_LOGIN = 2,  /* the connection is player/name now; body: its kx_public, cipher */
    SV_RESULT_LOG = 3,    /* body: a log line's text; charged to ip (0: the global budget) */
    SV_RESULT_NOTICE = 4, /* body: a line no limit suppresses */
    SV_RESULT_QUEUE = 5,  /* body: an SvTicket */
    SV_RESULT_PASS = 6,   /* body: the request's bytes, checked for a login */
    SV_RESULT_STORED = 7, /* body: an SvStored */
    SV_RESULT_DRAINED = 8 /* the STOP job's answer: nothing follows */
} SvResultKind;

typedef struct SvResult {
    uint8_t kind;
    uint8_t request_type; /* of the request answered (0 for none) */
    int32_t slot;
    uint32_t serial;
    uint32_t ip;
    uint32_t request_id;
    int64_t player; /* LOGIN, QUEUE, PASS: the connection's player */
    char name[PROTO_MAX_NAME + 1];
    char addr[SV_ADDR_LEN];
    uint8_t stored_match; /* PASS of a watch: its id is a stored match the player may fetch */
} SvResult;

/* A queue request, checked: the player, the rules asked for and the attacks
 * as they are now (the loadout copied into the match), and whether one of
 * them is private now (then so is the match, for good). */
typedef struct SvTicket {
    ProtoQueue queue;
    Loadout loadout;
    int uses_private;
} SvTicket;

/* A match record's fate. */
typedef struct SvStored {
    int64_t match_id;
    int ok;
    int live;                      /* the record was the match's start */
    char text[PROTO_MAX_TEXT + 1]; /* why not, for a person */
} SvStored;

/* What the store remembers of one connection slot. */
typedef struct SvSession {
    uint32_t serial; /* the connection it is about */
    int64_t player;  /* 0: not logged in */
    char name[PROTO_MAX_NAME + 1];
} SvSession;

/* One result waiting for the batch's commit. */
typedef struct SvPendingResult {
    size_t at, len;  /* in the batch buffer: the SvResult and its body */
    int after_write; /* made after the batch's first write: released only by its commit */
} SvPendingResult;

typedef struct SvStore {
    Db *db;
    const char *db_path; /* for taking the path out of what clients are told */
    Rig rig;
    SvStats stats;
    SvLimits limits;
    SvQueue *jobs, *results;
    pthread_t thread;
    int running;
    /* Sessions, one per connection slot. */
    int slots;
    SvSession *session;
    /* Registrations, metered per address and server-wide. */
    SvAddrTable *addrs;
    SvBucket registrations;
    /* The job being handled. */
    const SvJob *job;
    ProtoMsg in, out;
    uint8_t buf[PROTO_MAX_MESSAGE];
    uint8_t stored[PROTO_MAX_MESSAGE]; /* a write's answer, as the store keeps it */
    uint8_t *job_buf;                  /* SV_QUEUE_RECORD_MAX */
    DbAttackPage page;
    DbMatchPage match_page;
    /* The batch: its results, held until the commit. */
    uint8_t *batch; /* SV_BATCH_BYTES */
    size_t batch_used;
    int npending;
    SvPendingResult pending[SV_BATCH_MAX * 4];
    int wrote;                    /* the batch has begun a transaction */
    int login_slot[SV_BATCH_MAX]; /* registrations of the batch, undone if its commit fails */
    int nlogins;
    char line[ERR_MSG_MAX + 256];
    long requests, commits, failed_commits;
} SvStore;

#define SV_BATCH_BYTES (SV_BATCH_MAX * 4u * (PROTO_MAX_MESSAGE + sizeof(SvResult)))

/* Prepares the store over an open database (the caller keeps db and queues;
 * slots is the server's connection count). */
int sv_store_init(SvStore *st, Db *db, const char *db_path, const SvLimits *limits, int slots,
                  SvQueue *jobs, SvQueue *results, Err *e);
/* Starts the thread; it runs until a STOP job has been answered. */
int sv_store_start(SvStore *st, Err *e);
/* Waits for the thread to end (after a STOP job). */
void sv_store_join(SvStore *st);
void sv_store_free(SvStore *st);

/* The register handler's admission check, made once the request is well
 * formed and signed, before the store is touched: 1 when the job's address
 * may register now; else the request has been answered with a rate error
 * saying when it may try again. Every attempt that gets this far counts (a
 * name taken too), per address and server-wide. */
int sv_store_admit_register(SvStore *st);

#endif
