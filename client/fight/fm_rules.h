/* fm_rules: what the fight HUD reads out of a match state by the rules of
 * rules.h and match.c: which attack can chain right now, how soon it would
 * come out, what the chain does to its damage, and the frame a fighter is on.
 *
 * The chain indicator must say exactly what match_step would do with a press
 * this tick; tests/unit/test_fm_rules.c holds it to that on every tick of bot
 * matches. No GL: unit-tested.
 */
#ifndef FIGHT_FM_RULES_H
#define FIGHT_FM_RULES_H

#include "sim/match.h"

typedef enum FmChainKind {
    FM_CHAIN_EMPTY = 0, /* the loadout has no attack in this slot */
    FM_CHAIN_FRESH,     /* idle or guarding: a press starts a fresh attack (link 0) */
    FM_CHAIN_NOW,       /* a press links now: in recovery at once, late in the swing when it ends */
    FM_CHAIN_QUEUED,    /* this slot is the link queued for the end of the swing */
    FM_CHAIN_SOON,      /* in the swing, before its late window: a press now is ignored */
    FM_CHAIN_NO         /* nothing can start: startup, stagger, KO, between rounds, chain full */
} FmChainKind;

typedef struct FmChainOption {
    int kind;          /* FmChainKind */
    int link;          /* the link it would be: 0 fresh, then 1 .. RULES_CHAIN_MAX - 1 */
    int damage_pct;    /* of its damage, by the link it would be */
    int in_ticks;      /* SOON: ticks until the late window opens */
    int startup_ticks; /* FRESH, NOW, QUEUED: how soon it would come out, from the pose it
                          would start from (the arm now; the swing's end pose for a queued link) */
} FmChainOption;

/* The percent of its damage link k of a chain deals (100 - 15 k). */
int fm_chain_damage_pct(int link);

/* For each loadout slot, what a press by fighter f this tick would do. */
void fm_chain_options(const MatchSetup *setup, const MatchState *st, int f,
                      FmChainOption out[MATCH_LOADOUT_MAX]);

/* The frame a fighter is on: its state, the frame of it (from 1) and how many
 * it lasts (0 for the untimed: idle, guard, KO), and the attack in progress
 * (-1) with its frame data from the setup. */
typedef struct FmFrame {
    int state;
    int frame, frames;
    int slot;           /* the attack, or -1 */
    int chain;          /* its link */
    int active_ticks;   /* the attack's active window */
    int recovery_ticks; /* and its recovery */
} FmFrame;

void fm_frame_of(const MatchSetup *setup, const Fighter *fi, int f, FmFrame *out);

#endif
