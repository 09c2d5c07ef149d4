/* sv_admit: how much one host may take from fightd. The limits (SvLimits, each
 * settable with fightd --limit NAME=VALUE), the token buckets that meter
 * requests, registrations and log lines, and the address table: what the
 * server remembers about an IPv4 address beyond any one connection (its
 * registrations, its log budget, a ban), so that reconnecting resets nothing.
 *
 * The table is fixed in size (SV_ADDR_SLOTS): a flood of addresses reuses the
 * least recently seen slots, it never allocates. Nothing here touches ENet or
 * the database; the loop calls in with addresses and times (seconds on a
 * monotonic clock), so the same code can serve a network thread that does not
 * own the store.
 */
#ifndef FIGHT_SV_ADMIT_H
#define FIGHT_SV_ADMIT_H

#include "base/err.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct SvLimits {
    int per_address;             /* connections (handshakes included) from one address */
    int handshake_ms;            /* ENet's connect handshake must finish within this */
    int hello_ms;                /* hello within this of connecting */
    int login_ms;                /* register or login within this of the hello */
    int queue_kb;                /* replies waiting to be sent to one connection, KiB */
    int mute_ms;                 /* a connection over its request rate is ignored this long */
    int strikes;                 /* the strikes-th time over its rate, it is dropped */
    int ban_ms;                  /* an address dropped for abuse may not connect for this long */
    int register_burst;          /* registrations one address may make in a row */
    int register_every_s;        /* then one more every this many seconds */
    int register_global_per_min; /* registrations per minute from all addresses together */
    int log_per_s;               /* log lines per second per address (bursts of 10 s worth);
                                    0: unmetered (the tests' harness, to see every line) */
    int log_global_per_s;        /* log lines per second in all (bursts of 5 s worth); 0: unmetered */
    int peers;                   /* ENet peers: connections and handshakes together */
    int forfeit_ms;              /* a fighter with no input for this long forfeits */
} SvLimits;

#define SV_LOG_ADDR_BURST_S 10
#define SV_LOG_GLOBAL_BURST_S 5

/* The defaults (the README's fightd table). */
void sv_limits_default(SvLimits *l);
/* Applies one "NAME=VALUE" (a whole number in the limit's range). ERR_NOTFOUND
 * for an unknown name, ERR_RANGE for a bad value; the message names both. */
int sv_limits_set(SvLimits *l, const char *assignment, Err *e);
/* One line per limit: name, default, range, meaning (for --help). */
void sv_limits_usage(FILE *out);

/* A token bucket: tokens refill at rate per second up to cap. A bucket with
 * at == 0 has never been used and is full. */
typedef struct SvBucket {
    double tokens;
    double at; /* when tokens was last brought up to date */
} SvBucket;

/* Takes one token if there is one: 1, else 0 (and nothing is taken). */
int sv_bucket_take(SvBucket *b, double rate, double cap, double now);
/* Seconds until the bucket holds a whole token again (0 when it does). */
double sv_bucket_wait(const SvBucket *b, double rate, double cap, double now);

typedef struct SvAddr {
    uint32_t ip;   /* as ENet keeps it (network order); 0: a free slot */
    double seen;   /* last use, for reuse of the slot */
    SvBucket reg;  /* registrations */
    SvBucket log;  /* log lines */
    long log_lost; /* lines suppressed since the last summary */
    double banned_until;
    double refusal_logged; /* when a refused connect of its was last logged */
    double eviction_logged; /* when a connection of its evicted for a newcomer of its was */
} SvAddr;

#define SV_ADDR_SLOTS 1024 /* a power of two */
#define SV_ADDR_PROBE 8    /* slots looked at per address */

typedef struct SvAddrTable {
    SvAddr slot[SV_ADDR_SLOTS];
} SvAddrTable;

/* The address's record, made (or taken over from the least recently seen of
 * its SV_ADDR_PROBE candidate slots) if it has none. Never NULL. */
SvAddr *sv_addr_get(SvAddrTable *t, uint32_t ip, double now);
/* The record if there is one, else NULL; does not make one. */
SvAddr *sv_addr_find(SvAddrTable *t, uint32_t ip);

#endif
