/* ed_chain: the loadout as the chain editor shows it: up to ED_CHAIN_MAX
 * attacks played one into the next, and how fast each link comes out of the
 * one before. A link's stats are attack_stats with from = the previous link's
 * end pose (the first link from the rest pose), so a link whose start pose
 * lies near the last end pose comes out quicker than it would fresh. Links
 * are copies of the attacks, with their server id when they have one (0 for
 * an attack that lives in a file). No GL, no allocation.
 */
#ifndef FIGHT_ED_CHAIN_H
#define FIGHT_ED_CHAIN_H

#include "io/attack.h"
#include "net/proto.h"

#include <stdint.h>

#define ED_CHAIN_MAX PROTO_LOADOUT_MAX

typedef struct EdChainLink {
    Attack attack;
    int64_t server_id; /* 0: not on the server */
    AttackStats stats; /* in the chain: startup from the link before */
    AttackStats fresh; /* the same attack from the rest pose */
} EdChainLink;

typedef struct EdChain {
    int count;
    EdChainLink link[ED_CHAIN_MAX];
    int total_ticks; /* from the first press to the end of the last recovery, chained */
} EdChain;

/* Recomputes every link's stats and the total (call after any change). */
void ed_chain_update(const Rig *rig, EdChain *c);
/* Appends a link; ERR_LIMIT when the chain is full. */
int ed_chain_add(const Rig *rig, EdChain *c, const Attack *a, int64_t server_id, Err *e);
/* Removes link i; moves link i one place toward the front (dir -1) or back (+1).
 * Out-of-range indices change nothing and return ERR_RANGE. */
int ed_chain_remove(const Rig *rig, EdChain *c, int i);
int ed_chain_move(const Rig *rig, EdChain *c, int i, int dir);
/* How many ticks sooner link i comes out than it would fresh (negative:
 * later; the first link: 0). */
int ed_chain_gain_ticks(const EdChain *c, int i);

#endif
