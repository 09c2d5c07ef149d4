/* fm_rules: the chain indicator and the frame data, read from a state by the
 * rules (see fm_rules.h; match.c's match_decide is what they mirror). */
#include "fight/fm_rules.h"

#include <string.h>

int fm_chain_damage_pct(int link)
{
    return 100 - link * RULES_CHAIN_DAMAGE_STEP_PCT;
}

/* How soon an attack's startup would come out from pose. */
static int fm_startup_from(const MatchSetup *s, const ArmRot *pose, const MatchAttack *a)
{
    SwingProfile p;
    swing_profile(&s->rig, pose, &a->start, INTERP_SLERP, SWING_MOVE, RULES_STARTUP_MIN_TICKS,
                  RULES_STARTUP_MAX_TICKS, &p);
    return p.ticks;
}

void fm_chain_options(const MatchSetup *s, const MatchState *st, int f,
                      FmChainOption out[MATCH_LOADOUT_MAX])
{
    const Fighter *fi = &st->fighter[f];
    int fighting = st->phase == MATCH_FIGHT;
    int can_link = fi->chain + 1 < RULES_CHAIN_MAX;
    int window = fi->state_ticks - RULES_CHAIN_WINDOW_TICKS;
    for (int slot = 0; slot < MATCH_LOADOUT_MAX; slot++) {
        FmChainOption *o = &out[slot];
        memset(o, 0, sizeof *o);
        if (slot >= s->loadout_count[f]) {
            o->kind = FM_CHAIN_EMPTY;
            continue;
        }
        const MatchAttack *a = &s->attack[f][slot];
        o->kind = FM_CHAIN_NO;
        o->damage_pct = fm_chain_damage_pct(0);
        if (!fighting)
            continue;
        switch (fi->state) {
        case FIGHTER_IDLE:
        case FIGHTER_GUARD:
            o->kind = FM_CHAIN_FRESH;
            o->startup_ticks = fm_startup_from(s, &fi->arm, a);
            break;
        case FIGHTER_RECOVERY:
            if (can_link) {
                o->kind = FM_CHAIN_NOW;
                o->link = fi->chain + 1;
                o->startup_ticks = fm_startup_from(s, &fi->arm, a);
            }
            break;
        case FIGHTER_ACTIVE:
            if (!can_link)
                break;
            o->link = fi->chain + 1;
            /* The link starts when the swing ends, from its end pose. */
            o->startup_ticks = fm_startup_from(s, &s->attack[f][fi->slot].end, a);
            if (fi->queued_slot == slot)
                o->kind = FM_CHAIN_QUEUED;
            else if (fi->state_tick >= window)
                o->kind = FM_CHAIN_NOW;
            else {
                o->kind = FM_CHAIN_SOON;
                o->in_ticks = window - fi->state_tick;
            }
            break;
        default: break;
        }
        o->damage_pct = fm_chain_damage_pct(o->link);
    }
}

void fm_frame_of(const MatchSetup *s, const Fighter *fi, int f, FmFrame *out)
{
    memset(out, 0, sizeof *out);
    out->state = fi->state;
    out->frames = fi->state_ticks;
    out->frame = fi->state_ticks ? fi->state_tick + 1 : fi->state_tick;
    out->slot = fi->slot;
    out->chain = fi->chain;
    if (fi->slot >= 0 && fi->slot < s->loadout_count[f]) {
        out->active_ticks = s->attack[f][fi->slot].swing.ticks;
        out->recovery_ticks = s->attack[f][fi->slot].recovery_ticks;
    }
}
