/* ed_chain: the chain's links and their stats (see ed_chain.h). */
#include "editor/ed_chain.h"

#include <string.h>

void ed_chain_update(const Rig *rig, EdChain *c)
{
    c->total_ticks = 0;
    for (int i = 0; i < c->count; i++) {
        EdChainLink *l = &c->link[i];
        attack_stats(rig, &l->attack, i ? &c->link[i - 1].attack.end : NULL, &l->stats);
        attack_stats(rig, &l->attack, NULL, &l->fresh);
        /* A chain cancels the recovery of every link but the last. */
        c->total_ticks += l->stats.startup_ticks + l->stats.active_ticks;
        if (i == c->count - 1)
            c->total_ticks += l->stats.recovery_ticks;
    }
}

int ed_chain_add(const Rig *rig, EdChain *c, const Attack *a, int64_t server_id, Err *e)
{
    if (c->count >= ED_CHAIN_MAX)
        return err_set(e, ERR_LIMIT, "a chain holds at most %d attacks", ED_CHAIN_MAX);
    EdChainLink *l = &c->link[c->count++];
    memset(l, 0, sizeof *l);
    l->attack = *a;
    l->server_id = server_id;
    ed_chain_update(rig, c);
    return ERR_OK;
}

int ed_chain_remove(const Rig *rig, EdChain *c, int i)
{
    if (i < 0 || i >= c->count)
        return ERR_RANGE;
    memmove(&c->link[i], &c->link[i + 1], (size_t)(c->count - i - 1) * sizeof c->link[0]);
    c->count--;
    ed_chain_update(rig, c);
    return ERR_OK;
}

int ed_chain_move(const Rig *rig, EdChain *c, int i, int dir)
{
    int j = i + (dir < 0 ? -1 : 1);
    if (i < 0 || i >= c->count || j < 0 || j >= c->count)
        return ERR_RANGE;
    EdChainLink t = c->link[i];
    c->link[i] = c->link[j];
    c->link[j] = t;
    ed_chain_update(rig, c);
    return ERR_OK;
}

int ed_chain_gain_ticks(const EdChain *c, int i)
{
    if (i <= 0 || i >= c->count)
        return 0;
    return c->link[i].fresh.startup_ticks - c->link[i].stats.startup_ticks;
}
