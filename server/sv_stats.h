/* sv_stats: fightd's memo of attack stats, keyed by what they derive from.
 *
 * attack_stats is a pure function of an attack's interpolation and poses (the
 * rig and the rules are fixed for the life of a fightd). A list page carries
 * the stats of up to PROTO_LIST_MAX attacks at about 20 us each to derive, so
 * fightd remembers them by their inputs: the key is those 73 bytes themselves,
 * compared whole, so a hit is always right and nothing needs forgetting when an
 * attack changes or goes. The table is direct-mapped (SV_STATS_SLOTS entries,
 * about 1 MB); a collision only costs a recomputation. sv_stats_init allocates,
 * sv_stats_free frees.
 */
#ifndef FIGHT_SV_STATS_H
#define FIGHT_SV_STATS_H

#include "io/attack.h"
#include "base/err.h"
#include "net/proto.h"

#include <stdint.h>

#define SV_STATS_SLOTS 8192 /* a power of two */
#define SV_STATS_KEY_BYTES (1 + PROTO_POSE_BYTES)

typedef struct SvStatsSlot {
    uint8_t used;
    uint8_t key[SV_STATS_KEY_BYTES];
    AttackStats stats;
} SvStatsSlot;

typedef struct SvStats {
    SvStatsSlot *slot;
    long hits, misses;
} SvStats;

int sv_stats_init(SvStats *c, Err *e);
void sv_stats_free(SvStats *c);

/* The stats of a (from the rest pose), from the memo or derived and kept. */
void sv_stats_of(SvStats *c, const Rig *rig, const Attack *a, AttackStats *out);

#endif
