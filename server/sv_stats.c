/* sv_stats: the stats memo (see sv_stats.h). */
#include "server/sv_stats.h"

#include "base/mem.h"

#include <string.h>

int sv_stats_init(SvStats *c, Err *e)
{
    memset(c, 0, sizeof *c);
    c->slot = mem_calloc(SV_STATS_SLOTS, sizeof *c->slot);
    if (!c->slot)
        return err_set(e, ERR_NOMEM, "out of memory for the stats memo");
    return ERR_OK;
}

void sv_stats_free(SvStats *c)
{
    mem_free(c->slot);
    c->slot = NULL;
}

void sv_stats_of(SvStats *c, const Rig *rig, const Attack *a, AttackStats *out)
{
    uint8_t key[SV_STATS_KEY_BYTES];
    key[0] = (uint8_t)a->interp;
    proto_pose_pack(&a->start, &a->end, key + 1);
    uint64_t h = 0xCBF29CE484222325ull; /* FNV-1a */
    for (size_t i = 0; i < sizeof key; i++)
        h = (h ^ key[i]) * 0x100000001B3ull;
    SvStatsSlot *s = &c->slot[(h ^ h >> 29) & (SV_STATS_SLOTS - 1)];
    if (s->used && memcmp(s->key, key, sizeof key) == 0) {
        c->hits++;
        *out = s->stats;
        return;
    }
    c->misses++;
    attack_stats(rig, a, NULL, &s->stats);
    memcpy(s->key, key, sizeof key);
    s->used = 1;
    *out = s->stats;
}
