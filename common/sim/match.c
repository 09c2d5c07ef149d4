/* match: the fight, tick by tick (see match.h for the rules).
 *
 * A tick runs in four steps: each fighter's input is read (presses start
 * attacks, links and guards; steps move the fighters), the arms move through
 * the tick's sub-steps (swept against each other while a blade is active),
 * the fighters' clocks run out into their next states, and the round's clock
 * and its end are checked. Within a sub-step both fighters are judged from
 * the same poses before either result is applied, so neither fighter is
 * favoured by its index.
 */
#include "sim/match.h"

#include "sim/hash.h"
#include "sim/hit.h"
#include "sim/input.h"

#include <math.h>
#include <string.h>

/* The state is serialised, hashed and checked as 32-bit words: every field
 * must be one (no padding anywhere). A new field changes these counts (and
 * the golden hashes): bump RULES_SIM_VERSION. */
_Static_assert(sizeof(SwingProfile) == 5 * 4, "SwingProfile is five 32-bit words");
_Static_assert(sizeof(FighterMotion) == 31 * 4, "FighterMotion is 31 32-bit words");
_Static_assert(sizeof(Fighter) == 17 * 4 + sizeof(FighterMotion) + 18 * 4, "Fighter words");
_Static_assert(sizeof(MatchRound) == 5 * 4, "MatchRound is five 32-bit words");
_Static_assert(sizeof(MatchState) ==
                   8 * 4 + MATCH_MAX_ROUNDS * sizeof(MatchRound) + MATCH_FIGHTERS * sizeof(Fighter),
               "MatchState words");
_Static_assert(sizeof(float) == 4 && sizeof(int32_t) == 4, "32-bit words");

#define MATCH_SUBSTEP_S (1.0f / (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS))

/* ---- Setup ---- */

static int match_check_attack(const Rig *rig, const Attack *a, int f, int slot, Err *e)
{
    size_t len = 0;
    while (len <= ATTACK_NAME_MAX && a->name[len])
        len++;
    if (len == 0 || len > ATTACK_NAME_MAX)
        return err_set(e, ERR_INVALID, "fighter %d slot %d: the name must be 1 to %d bytes", f,
                       slot + 1, ATTACK_NAME_MAX);
    if (a->interp != INTERP_SLERP && a->interp != INTERP_NLERP)
        return err_set(e, ERR_INVALID,
                       "fighter %d slot %d (\"%s\"): interp %d is not slerp or nlerp", f, slot + 1,
                       a->name, (int)a->interp);
    int rc;
    if ((rc = pose_check(rig, &a->start, "start", NULL, e)) ||
        (rc = pose_check(rig, &a->end, "end", NULL, e)))
        return err_prefix(e, "fighter %d slot %d (\"%s\")", f, slot + 1, a->name);
    return ERR_OK;
}

static uint64_t match_hash_pose(uint64_t h, const ArmPose *p)
{
    for (int b = 0; b < ARM_BONES; b++)
        h = hash_f32(hash_f32(hash_f32(h, p->deg[b].x), p->deg[b].y), p->deg[b].z);
    return h;
}

int match_setup(MatchSetup *s, const Rig *rig, const Loadout loadout[MATCH_FIGHTERS],
                const MatchOptions *options, Err *e)
{
    memset(s, 0, sizeof *s);
    s->rig = *rig;
    MatchOptions o = options ? *options : (MatchOptions){0, 0, 0, 0};
    if (o.rounds_to_win == 0)
        o.rounds_to_win = RULES_ROUNDS_TO_WIN;
    if (o.round_ticks == 0)
        o.round_ticks = RULES_ROUND_TICKS;
    if (o.health == 0)
        o.health = RULES_HEALTH;
    if (o.rounds_to_win < 1 || o.rounds_to_win > RULES_ROUNDS_TO_WIN_MAX)
        return err_set(e, ERR_RANGE, "match: rounds to win %d is outside [1, %d]", o.rounds_to_win,
                       RULES_ROUNDS_TO_WIN_MAX);
    if (o.round_ticks < RULES_ROUND_MIN_TICKS || o.round_ticks > RULES_ROUND_MAX_TICKS)
        return err_set(e, ERR_RANGE, "match: round time %d ticks is outside [%d, %d]",
                       o.round_ticks, RULES_ROUND_MIN_TICKS, RULES_ROUND_MAX_TICKS);
    if (o.health < 1 || o.health > RULES_HEALTH_MAX)
        return err_set(e, ERR_RANGE, "match: health %d is outside [1, %d]", o.health,
                       RULES_HEALTH_MAX);
    s->options = o;
    pose_to_rot(&rig->rest, &s->rest);
    pose_to_rot(&rig->guard, &s->guard);
    s->rig_digest = rig_digest(rig);
    uint64_t h = hash_u32(HASH_FNV_OFFSET, RULES_SIM_VERSION);
    h = hash_u64(h, s->rig_digest);
    h = hash_i32(hash_i32(hash_i32(h, o.rounds_to_win), o.round_ticks), o.health);
    h = hash_u64(h, o.seed);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        int count = loadout[f].count;
        if (count < 0 || count > MATCH_LOADOUT_MAX)
            return err_set(e, ERR_RANGE, "fighter %d: %d attacks is outside [0, %d]", f, count,
                           MATCH_LOADOUT_MAX);
        s->loadout_count[f] = count;
        h = hash_i32(h, count);
        for (int i = 0; i < count; i++) {
            const Attack *a = &loadout[f].attack[i];
            int rc = match_check_attack(rig, a, f, i, e);
            if (rc)
                return rc;
            MatchAttack *m = &s->attack[f][i];
            m->attack = *a;
            pose_to_rot(&a->start, &m->start);
            pose_to_rot(&a->end, &m->end);
            swing_profile(rig, &m->start, &m->end, a->interp, SWING_STRIKE, RULES_ACTIVE_MIN_TICKS,
                          RULES_ACTIVE_MAX_TICKS, &m->swing);
            long recovery = RULES_RECOVERY_BASE_TICKS +
                            lroundf((float)m->swing.ticks * RULES_RECOVERY_PER_ACTIVE);
            m->recovery_ticks =
                (int)(recovery > RULES_RECOVERY_MAX_TICKS ? RULES_RECOVERY_MAX_TICKS : recovery);
            h = hash_str(h, a->name);
            h = hash_i32(h, (int32_t)a->interp);
            h = match_hash_pose(match_hash_pose(h, &a->start), &a->end);
        }
    }
    s->digest = h;
    return ERR_OK;
}

/* ---- Fighters ---- */

/* World position of a fighter-space point: fighter 0 faces -Z as it is,
 * fighter 1 is turned half a turn about Y ((x, y, z) -> (-x, y, -z)). */
static Vec3 match_place(const Fighter *fi, int f, Vec3 p)
{
    float z = (float)fi->z_mm * 0.001f;
    return f == 0 ? vec3_make(p.x, p.y, z + p.z) : vec3_make(-p.x, p.y, z - p.z);
}

static void match_motion(const MatchSetup *s, Fighter *fi, const ArmRot *to, Interp mode,
                         SwingKind kind, int min_ticks, int max_ticks)
{
    FighterMotion *m = &fi->motion;
    m->from = fi->arm;
    m->to = *to;
    m->interp = (int32_t)mode;
    m->tick = 0;
    swing_profile(&s->rig, &m->from, &m->to, mode, kind, min_ticks, max_ticks, &m->profile);
}

static int match_motion_done(const Fighter *fi)
{
    return fi->motion.tick >= fi->motion.profile.ticks;
}

static void match_set_blade(const MatchSetup *s, Fighter *fi)
{
    RigArm arm;
    rig_arm(&s->rig, &fi->arm, &arm);
    fi->blade_base = arm.blade_base;
    fi->blade_tip = arm.blade_tip;
}

static void match_reset_fighter(const MatchSetup *s, MatchState *st, int f)
{
    Fighter *fi = &st->fighter[f];
    fi->state = FIGHTER_IDLE;
    fi->state_tick = 0;
    fi->state_ticks = 0;
    fi->slot = -1;
    fi->chain = 0;
    fi->queued_slot = -1;
    fi->landed = 0;
    fi->guard_up = 0;
    fi->health = s->options.health;
    fi->z_mm = f == 0 ? RULES_STANDARD_DISTANCE_MM / 2
                      : RULES_STANDARD_DISTANCE_MM / 2 - RULES_STANDARD_DISTANCE_MM;
    fi->held = 0;
    fi->arm = s->rest;
    memset(&fi->motion, 0, sizeof fi->motion);
    fi->motion.from = fi->motion.to = s->rest;
    match_set_blade(s, fi);
}

void match_start(const MatchSetup *s, MatchState *st)
{
    memset(st, 0, sizeof *st);
    st->setup_digest[0] = (uint32_t)s->digest;
    st->setup_digest[1] = (uint32_t)(s->digest >> 32);
    st->phase = MATCH_FIGHT;
    st->winner = -1;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        match_reset_fighter(s, st, f);
}

void match_set_arm(const MatchSetup *s, MatchState *st, int f, const ArmRot *pose)
{
    Fighter *fi = &st->fighter[f];
    fi->arm = *pose;
    memset(&fi->motion, 0, sizeof fi->motion);
    fi->motion.from = fi->motion.to = *pose;
    match_set_blade(s, fi);
}

/* ---- Events ---- */

static MatchEvent *match_event(MatchEvents *ev, int kind, int fighter)
{
    if (!ev || ev->count >= MATCH_MAX_EVENTS)
        return NULL;
    MatchEvent *e = &ev->event[ev->count++];
    memset(e, 0, sizeof *e);
    e->kind = kind;
    e->fighter = fighter;
    e->slot = e->chain = e->zone = -1;
    return e;
}

static void match_event_attack(MatchEvents *ev, int kind, int f, const Fighter *fi)
{
    MatchEvent *e = match_event(ev, kind, f);
    if (e) {
        e->slot = fi->slot;
        e->chain = fi->chain;
    }
}

/* ---- State changes ---- */

static void match_enter(Fighter *fi, int state, int ticks)
{
    fi->state = state;
    fi->state_tick = 0;
    fi->state_ticks = ticks;
}

static void match_start_attack(const MatchSetup *s, Fighter *fi, int f, int slot, int chain,
                               MatchEvents *ev)
{
    const MatchAttack *a = &s->attack[f][slot];
    /* The arm goes from wherever it is: how well the pose it is in flows into
     * the start pose decides how soon the attack comes out. */
    match_motion(s, fi, &a->start, INTERP_SLERP, SWING_MOVE, RULES_STARTUP_MIN_TICKS,
                 RULES_STARTUP_MAX_TICKS);
    match_enter(fi, FIGHTER_STARTUP, fi->motion.profile.ticks);
    fi->slot = slot;
    fi->chain = chain;
    fi->queued_slot = -1;
    fi->landed = 0;
    fi->guard_up = 0;
    fi->attacks++;
    match_event_attack(ev, MATCH_EV_ATTACK, f, fi);
}

static void match_to_rest(const MatchSetup *s, Fighter *fi, int min_ticks)
{
    match_motion(s, fi, &s->rest, INTERP_SLERP, SWING_MOVE, min_ticks, RULES_MOVE_MAX_TICKS);
}

static void match_go_idle(const MatchSetup *s, Fighter *fi)
{
    match_enter(fi, FIGHTER_IDLE, 0);
    fi->slot = -1;
    fi->chain = 0;
    fi->queued_slot = -1;
    fi->guard_up = 0;
    match_to_rest(s, fi, 1);
}

/* The lowest loadout slot pressed this tick, or -1. */
static int match_pressed_slot(const MatchSetup *s, int f, int pressed)
{
    for (int slot = 0; slot < s->loadout_count[f]; slot++)
        if (pressed & INPUT_SLOT(slot))
            return slot;
    return -1;
}

/* The input's effect on one fighter; returns its step (+ towards the other). */
static int match_decide(const MatchSetup *s, Fighter *fi, int f, int in, MatchEvents *ev)
{
    int slot = match_pressed_slot(s, f, in & ~fi->held & INPUT_SLOTS);
    int dir = ((in & INPUT_FORWARD) ? 1 : 0) - ((in & INPUT_BACK) ? 1 : 0);
    fi->held = in;
    switch (fi->state) {
    case FIGHTER_IDLE:
        if (slot >= 0) {
            match_start_attack(s, fi, f, slot, 0, ev);
            return 0;
        }
        if (in & INPUT_GUARD) {
            match_enter(fi, FIGHTER_GUARD, 0);
            fi->guard_up = 0;
            match_motion(s, fi, &s->guard, INTERP_SLERP, SWING_MOVE, 1, RULES_MOVE_MAX_TICKS);
            match_event(ev, MATCH_EV_GUARD, f);
            return dir * RULES_GUARD_STEP_MM;
        }
        return dir * RULES_STEP_MM;
    case FIGHTER_GUARD:
        if (slot >= 0) {
            match_start_attack(s, fi, f, slot, 0, ev);
            return 0;
        }
        if (!(in & INPUT_GUARD)) {
            match_go_idle(s, fi);
            return dir * RULES_STEP_MM;
        }
        return dir * RULES_GUARD_STEP_MM;
    case FIGHTER_ACTIVE:
        if (slot >= 0 && fi->chain + 1 < RULES_CHAIN_MAX &&
            fi->state_tick >= fi->state_ticks - RULES_CHAIN_WINDOW_TICKS)
            fi->queued_slot = slot;
        return 0;
    case FIGHTER_RECOVERY:
        if (slot >= 0 && fi->chain + 1 < RULES_CHAIN_MAX)
            match_start_attack(s, fi, f, slot, fi->chain + 1, ev);
        return 0;
    default: return 0;
    }
}

/* Steps both fighters, keeping the distance within [MIN, MAX]: a step that
 * would pass a limit is shortened, shared between the two when both made it. */
static void match_steps(MatchState *st, int adv0, int adv1)
{
    Fighter *a = &st->fighter[0], *b = &st->fighter[1];
    int d = a->z_mm - b->z_mm;
    int next = d - adv0 - adv1;
    if (next < RULES_MIN_DISTANCE_MM) {
        int excess = RULES_MIN_DISTANCE_MM - next;
        int fa = adv0 > 0 ? adv0 : 0, fb = adv1 > 0 ? adv1 : 0;
        int cut_a = fa && fb ? excess / 2 : (fa ? excess : 0);
        cut_a = cut_a > fa ? fa : cut_a;
        int cut_b = excess - cut_a;
        cut_b = cut_b > fb ? fb : cut_b;
        adv0 -= cut_a;
        adv1 -= cut_b;
    } else if (next > RULES_MAX_DISTANCE_MM) {
        int excess = next - RULES_MAX_DISTANCE_MM;
        int ba = adv0 < 0 ? -adv0 : 0, bb = adv1 < 0 ? -adv1 : 0;
        int cut_a = ba && bb ? excess / 2 : (ba ? excess : 0);
        cut_a = cut_a > ba ? ba : cut_a;
        int cut_b = excess - cut_a;
        cut_b = cut_b > bb ? bb : cut_b;
        adv0 += cut_a;
        adv1 += cut_b;
    }
    a->z_mm -= adv0;
    b->z_mm += adv1;
}

/* ---- The sub-steps ---- */

/* One fighter during a tick: where its arm and blade are at the sub-step
 * being judged. Not part of the state. */
typedef struct MatchLive {
    int moving;               /* its arm moves this tick */
    int frozen;               /* its arm stopped at a contact this tick */
    int fresh;                /* entered its state during the tick: its clock starts next tick */
    ArmRot pose;              /* at the current sub-step */
    Vec3 own_base, own_tip;   /* the blade in fighter space, current sub-step */
    Vec3 base, tip;           /* world, current sub-step */
    Vec3 prev_base, prev_tip; /* world, previous sub-step */
    Capsule hurt[HURT_COUNT]; /* world, current sub-step */
} MatchLive;

static void match_live_arm(const MatchSetup *s, const MatchState *st, int f, MatchLive *lv,
                           const RigArm *arm)
{
    const Fighter *fi = &st->fighter[f];
    lv->own_base = arm->blade_base;
    lv->own_tip = arm->blade_tip;
    lv->base = match_place(fi, f, arm->blade_base);
    lv->tip = match_place(fi, f, arm->blade_tip);
    for (int b = 0; b < ARM_BONES; b++) {
        lv->hurt[b].a = match_place(fi, f, arm->joint[b]);
        lv->hurt[b].b = match_place(fi, f, arm->joint[b + 1]);
        lv->hurt[b].radius = s->rig.arm_radius_m;
    }
}

/* The fighter as the tick begins. The arm's capsules are only needed when
 * blades are judged (full: 1). */
static void match_live_begin(const MatchSetup *s, const MatchState *st, int f, MatchLive *lv,
                             int full)
{
    const Fighter *fi = &st->fighter[f];
    memset(lv, 0, sizeof *lv);
    lv->moving = !match_motion_done(fi);
    lv->pose = fi->arm;
    lv->own_base = fi->blade_base;
    lv->own_tip = fi->blade_tip;
    lv->base = match_place(fi, f, fi->blade_base);
    lv->tip = match_place(fi, f, fi->blade_tip);
    if (!full)
        return;
    RigArm arm;
    rig_arm(&s->rig, &fi->arm, &arm);
    match_live_arm(s, st, f, lv, &arm);
    const Capsule *body[2] = {&s->rig.torso, &s->rig.head};
    for (int k = 0; k < 2; k++) {
        Capsule *c = &lv->hurt[HURT_TORSO + k];
        c->a = match_place(fi, f, body[k]->a);
        c->b = match_place(fi, f, body[k]->b);
        c->radius = body[k]->radius;
    }
}

static void match_live_at(const MatchSetup *s, const MatchState *st, int f, MatchLive *lv, int sub)
{
    const Fighter *fi = &st->fighter[f];
    lv->prev_base = lv->base;
    lv->prev_tip = lv->tip;
    if (!lv->moving || lv->frozen)
        return;
    const FighterMotion *m = &fi->motion;
    swing_pose(&m->from, &m->to, (Interp)m->interp, &m->profile,
               m->tick * RULES_SWING_SUBSTEPS + sub, &lv->pose);
    RigArm arm;
    rig_arm(&s->rig, &lv->pose, &arm);
    match_live_arm(s, st, f, lv, &arm);
}

/* What one fighter's active blade met in a sub-step. */
typedef struct MatchContact {
    int kind; /* 0 none, MATCH_EV_PARRY, MATCH_EV_HIT */
    int zone;
    float speed;     /* of the contact point, m/s */
    int slot, chain; /* the attack that made it (a trade may stop it before it is applied) */
} MatchContact;

static float match_point_speed(const MatchLive *lv, float along)
{
    Vec3 p0 = vec3_lerp(lv->prev_base, lv->prev_tip, along);
    Vec3 p1 = vec3_lerp(lv->base, lv->tip, along);
    return vec3_distance(p0, p1) / MATCH_SUBSTEP_S;
}

static Capsule match_blade_capsule(const MatchLive *lv)
{
    Capsule c = {lv->base, lv->tip, 2.0f * RULES_BLADE_RADIUS_M};
    return c;
}

/* Attacker lv's swept blade against the other fighter: its guarding blade
 * (when it guards) first, then its body. */
static MatchContact match_judge(const MatchLive *lv, const MatchLive *other, int other_guards)
{
    MatchContact c = {0, -1, 0.0f, -1, 0};
    HitSweep sweep;
    hit_sweep_init(&sweep, lv->prev_base, lv->prev_tip, lv->base, lv->tip);
    float along;
    if (other_guards) {
        Capsule blade = match_blade_capsule(other);
        if (hit_sweep_capsule(&sweep, &blade, NULL, &along)) {
            c.kind = MATCH_EV_PARRY;
            c.speed = match_point_speed(lv, along);
            return c;
        }
    }
    float best = -1.0f, best_along = 0.0f;
    for (int z = 0; z < HURT_COUNT; z++) {
        float depth;
        if (hit_sweep_capsule(&sweep, &other->hurt[z], &depth, &along) && depth > best) {
            best = depth;
            best_along = along;
            c.zone = z;
        }
    }
    if (c.zone >= 0) {
        c.kind = MATCH_EV_HIT;
        c.speed = match_point_speed(lv, best_along);
    }
    return c;
}

static int match_clash(const MatchLive *a, const MatchLive *b)
{
    HitSweep sa, sb;
    hit_sweep_init(&sa, a->prev_base, a->prev_tip, a->base, a->tip);
    hit_sweep_init(&sb, b->prev_base, b->prev_tip, b->base, b->tip);
    Capsule ba = match_blade_capsule(a), bb = match_blade_capsule(b);
    return hit_sweep_capsule(&sa, &bb, NULL, NULL) || hit_sweep_capsule(&sb, &ba, NULL, NULL);
}

static int match_damage(float speed, int chain, int guarded)
{
    long raw = lroundf(speed * speed * RULES_DAMAGE_PER_MPS2);
    int d = (int)(raw < RULES_DAMAGE_MIN ? RULES_DAMAGE_MIN
                                         : (raw > RULES_DAMAGE_MAX ? RULES_DAMAGE_MAX : raw));
    d = d * (100 - chain * RULES_CHAIN_DAMAGE_STEP_PCT) / 100;
    if (guarded)
        d = d * RULES_GUARD_DAMAGE_PCT / 100;
    return d < RULES_DAMAGE_MIN ? RULES_DAMAGE_MIN : d;
}

/* A fighter stopped by a contact at this sub-step: its arm holds the pose it
 * has, and from the next tick returns to rest while it staggers (or lies KO). */
static void match_stop(const MatchSetup *s, Fighter *fi, MatchLive *lv, int state, int ticks)
{
    lv->frozen = 1;
    lv->fresh = 1;
    fi->arm = lv->pose;
    match_enter(fi, state, ticks);
    fi->slot = -1;
    fi->chain = 0;
    fi->queued_slot = -1;
    fi->guard_up = 0;
    match_to_rest(s, fi, 1);
}

static void match_apply_hit(const MatchSetup *s, MatchState *st, int f, MatchLive live[2],
                            const MatchContact *c, int sub, MatchEvents *ev)
{
    Fighter *a = &st->fighter[f], *d = &st->fighter[1 - f];
    int guarded = d->state == FIGHTER_GUARD && d->guard_up;
    int damage = match_damage(c->speed, c->chain, guarded);
    a->landed = 1;
    a->hits++;
    a->damage += damage > d->health ? d->health : damage;
    MatchEvent *e = match_event(ev, guarded ? MATCH_EV_GUARDED : MATCH_EV_HIT, f);
    if (e) {
        e->slot = c->slot;
        e->chain = c->chain;
        e->zone = c->zone;
        e->damage = damage;
        e->substep = sub;
        e->speed_mps = c->speed;
    }
    d->health = damage >= d->health ? 0 : d->health - damage;
    if (d->health == 0) {
        match_stop(s, d, &live[1 - f], FIGHTER_KO, 0);
        match_event(ev, MATCH_EV_KO, 1 - f);
    } else if (!guarded) {
        match_stop(s, d, &live[1 - f], FIGHTER_STAGGER, RULES_HIT_STAGGER_TICKS);
    }
}

static void match_substeps(const MatchSetup *s, MatchState *st, MatchLive live[2], MatchEvents *ev)
{
    for (int sub = 1; sub <= RULES_SWING_SUBSTEPS; sub++) {
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            match_live_at(s, st, f, &live[f], sub);
        if (st->phase != MATCH_FIGHT)
            continue;
        Fighter *fa = &st->fighter[0], *fb = &st->fighter[1];
        int act[2] = {fa->state == FIGHTER_ACTIVE && !live[0].frozen,
                      fb->state == FIGHTER_ACTIVE && !live[1].frozen};
        if (act[0] && act[1] && match_clash(&live[0], &live[1])) {
            MatchEvent *e = match_event(ev, MATCH_EV_CLASH, 0);
            if (e)
                e->substep = sub;
            for (int f = 0; f < MATCH_FIGHTERS; f++) {
                st->fighter[f].clashes++;
                match_stop(s, &st->fighter[f], &live[f], FIGHTER_STAGGER,
                           RULES_CLASH_STAGGER_TICKS);
            }
            continue;
        }
        /* Both judged from the same sub-step, then applied: a trade lands
         * both ways. */
        MatchContact c[2] = {{0, -1, 0.0f, -1, 0}, {0, -1, 0.0f, -1, 0}};
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            const Fighter *me = &st->fighter[f], *other = &st->fighter[1 - f];
            if (act[f] && !me->landed) {
                c[f] = match_judge(&live[f], &live[1 - f], other->state == FIGHTER_GUARD);
                c[f].slot = me->slot;
                c[f].chain = me->chain;
            }
        }
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            Fighter *me = &st->fighter[f];
            if (c[f].kind == MATCH_EV_PARRY) {
                me->landed = 1;
                st->fighter[1 - f].parries++;
                MatchEvent *e = match_event(ev, MATCH_EV_PARRY, f);
                if (e) {
                    e->slot = me->slot;
                    e->chain = me->chain;
                    e->substep = sub;
                    e->speed_mps = c[f].speed;
                }
                match_stop(s, me, &live[f], FIGHTER_STAGGER, RULES_PARRY_STAGGER_TICKS);
            }
        }
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            if (c[f].kind == MATCH_EV_HIT)
                match_apply_hit(s, st, f, live, &c[f], sub, ev);
    }
}

/* ---- The clocks ---- */

static void match_advance(const MatchSetup *s, MatchState *st, int f, const MatchLive *lv,
                          MatchEvents *ev)
{
    Fighter *fi = &st->fighter[f];
    if (lv->moving && !lv->frozen) {
        fi->arm = lv->pose;
        fi->motion.tick++;
    }
    if (lv->moving || lv->frozen) {
        fi->blade_base = lv->own_base;
        fi->blade_tip = lv->own_tip;
    }
    if (lv->fresh)
        return;
    fi->state_tick++;
    if (fi->state == FIGHTER_GUARD && match_motion_done(fi))
        fi->guard_up = 1;
    if (fi->state_ticks == 0 || fi->state_tick < fi->state_ticks)
        return;
    switch (fi->state) {
    case FIGHTER_STARTUP: {
        const MatchAttack *a = &s->attack[f][fi->slot];
        fi->motion.from = a->start;
        fi->motion.to = a->end;
        fi->motion.interp = (int32_t)a->attack.interp;
        fi->motion.tick = 0;
        fi->motion.profile = a->swing;
        match_enter(fi, FIGHTER_ACTIVE, a->swing.ticks);
        match_event_attack(ev, MATCH_EV_SWING, f, fi);
        break;
    }
    case FIGHTER_ACTIVE:
        if (fi->queued_slot >= 0) {
            match_start_attack(s, fi, f, fi->queued_slot, fi->chain + 1, ev);
        } else {
            int ticks = s->attack[f][fi->slot].recovery_ticks;
            match_enter(fi, FIGHTER_RECOVERY, ticks);
            match_to_rest(s, fi, ticks);
        }
        break;
    case FIGHTER_RECOVERY:
    case FIGHTER_STAGGER:
        match_enter(fi, FIGHTER_IDLE, 0);
        fi->slot = -1;
        fi->chain = 0;
        break;
    default: break;
    }
}

static void match_end_round(const MatchSetup *s, MatchState *st, int winner, int reason,
                            MatchEvents *ev)
{
    MatchRound *r = &st->rounds[st->round_count++];
    r->winner = winner;
    r->reason = reason;
    r->tick = st->tick;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        r->health[f] = st->fighter[f].health;
        if (winner < 0 || winner == f)
            st->fighter[f].rounds_won++;
    }
    MatchEvent *e = match_event(ev, MATCH_EV_ROUND_END, winner);
    if (e)
        e->reason = reason;
    int need = s->options.rounds_to_win;
    int w0 = st->fighter[0].rounds_won >= need, w1 = st->fighter[1].rounds_won >= need;
    if (w0 || w1) {
        st->phase = MATCH_OVER;
        st->winner = w0 && w1 ? -1 : (w0 ? 0 : 1);
        match_event(ev, MATCH_EV_MATCH_END, st->winner);
    } else {
        st->phase = MATCH_BREAK;
    }
    st->phase_tick = 0;
}

static void match_round_clock(const MatchSetup *s, MatchState *st, MatchEvents *ev)
{
    st->phase_tick++;
    if (st->phase == MATCH_BREAK) {
        if (st->phase_tick >= RULES_ROUND_BREAK_TICKS) {
            st->round++;
            st->phase = MATCH_FIGHT;
            st->phase_tick = 0;
            for (int f = 0; f < MATCH_FIGHTERS; f++)
                match_reset_fighter(s, st, f);
        }
        return;
    }
    int ko0 = st->fighter[0].state == FIGHTER_KO, ko1 = st->fighter[1].state == FIGHTER_KO;
    if (ko0 || ko1) {
        match_end_round(s, st, ko0 && ko1 ? -1 : (ko0 ? 1 : 0), MATCH_END_KO, ev);
    } else if (st->phase_tick >= s->options.round_ticks) {
        int h0 = st->fighter[0].health, h1 = st->fighter[1].health;
        match_end_round(s, st, h0 == h1 ? -1 : (h0 > h1 ? 0 : 1), MATCH_END_TIME, ev);
    }
}

void match_step(const MatchSetup *s, MatchState *st, const uint8_t input[MATCH_FIGHTERS],
                MatchEvents *ev)
{
    if (ev)
        ev->count = 0;
    if (st->phase == MATCH_OVER)
        return;
    if (st->phase == MATCH_FIGHT && st->phase_tick == 0)
        match_event(ev, MATCH_EV_ROUND_START, -1);
    int adv[MATCH_FIGHTERS];
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        /* Between rounds nobody acts. */
        int in = st->phase == MATCH_FIGHT ? input[f] & INPUT_ALL : 0;
        adv[f] = match_decide(s, &st->fighter[f], f, in, ev);
    }
    match_steps(st, adv[0], adv[1]);
    int judge = st->phase == MATCH_FIGHT &&
                (st->fighter[0].state == FIGHTER_ACTIVE || st->fighter[1].state == FIGHTER_ACTIVE);
    MatchLive live[MATCH_FIGHTERS];
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        match_live_begin(s, st, f, &live[f], judge);
    if (judge) {
        match_substeps(s, st, live, ev);
    } else {
        /* Nothing can meet: only the end of the tick's motion matters. */
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            match_live_at(s, st, f, &live[f], RULES_SWING_SUBSTEPS);
    }
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        match_advance(s, st, f, &live[f], ev);
    match_round_clock(s, st, ev);
    st->tick++;
}

/* ---- Reading the state ---- */

uint64_t match_hash(const MatchState *st)
{
    return hash_words(st, MATCH_STATE_WORDS);
}

/* Little-endian hosts (every one we build for) store the words as the
 * serialised form already: one copy. Others swap each word. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define MATCH_LITTLE_ENDIAN 1
#else
#define MATCH_LITTLE_ENDIAN 0
#endif

void match_serialize(const MatchState *st, uint8_t out[MATCH_STATE_BYTES])
{
    if (MATCH_LITTLE_ENDIAN) {
        memcpy(out, st, MATCH_STATE_BYTES);
        return;
    }
    const unsigned char *p = (const unsigned char *)st;
    for (size_t i = 0; i < MATCH_STATE_WORDS; i++) {
        uint32_t w;
        memcpy(&w, p + 4 * i, 4);
        for (int k = 0; k < 4; k++)
            out[4 * i + (size_t)k] = (uint8_t)(w >> (8 * k));
    }
}

static int match_quat_ok(Quat q)
{
    float n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    return quat_is_finite(q) && n > 0.99f && n < 1.01f;
}

static int match_rot_ok(const ArmRot *r)
{
    for (int b = 0; b < ARM_BONES; b++)
        if (!match_quat_ok(r->q[b]))
            return 0;
    return 1;
}

static int match_profile_ok(const SwingProfile *p)
{
    return (p->kind == SWING_STRIKE || p->kind == SWING_MOVE) && p->ticks >= 0 &&
           p->ticks <= RULES_MOVE_MAX_TICKS && isfinite(p->accel) && p->accel >= 0.0f &&
           isfinite(p->top) && p->top >= 0.0f && isfinite(p->natural) && p->natural >= 0.0f;
}

static int match_check_fighter(const MatchSetup *s, const MatchState *st, int f, Err *e)
{
    const Fighter *fi = &st->fighter[f];
    int n = s->loadout_count[f];
#define MATCH_REQUIRE(cond, what)                                                                  \
    do {                                                                                           \
        if (!(cond))                                                                               \
            return err_set(e, ERR_RANGE, "match state: fighter %d: %s", f, what);                  \
    } while (0)
    MATCH_REQUIRE(fi->state >= 0 && fi->state < FIGHTER_STATES, "state is not a fighter state");
    MATCH_REQUIRE(fi->state_tick >= 0 && fi->state_tick <= MATCH_MAX_TICKS &&
                      fi->state_ticks >= 0 && fi->state_ticks <= RULES_MOVE_MAX_TICKS &&
                      (fi->state_ticks == 0 || fi->state_tick < fi->state_ticks),
                  "state clock out of range");
    int attacking = fi->state == FIGHTER_STARTUP || fi->state == FIGHTER_ACTIVE ||
                    fi->state == FIGHTER_RECOVERY;
    MATCH_REQUIRE(attacking ? fi->slot >= 0 && fi->slot < n : fi->slot >= -1 && fi->slot < n,
                  "slot is not in the loadout");
    MATCH_REQUIRE(fi->chain >= 0 && fi->chain < RULES_CHAIN_MAX, "chain out of range");
    MATCH_REQUIRE(fi->queued_slot >= -1 && fi->queued_slot < n, "queued slot not in the loadout");
    MATCH_REQUIRE((fi->landed == 0 || fi->landed == 1) && (fi->guard_up == 0 || fi->guard_up == 1),
                  "a flag is not 0 or 1");
    MATCH_REQUIRE(fi->health >= 0 && fi->health <= s->options.health, "health out of range");
    MATCH_REQUIRE(fi->z_mm > -1000000 && fi->z_mm < 1000000, "position out of range");
    MATCH_REQUIRE((fi->held & ~INPUT_ALL) == 0, "held input has bit 7 set");
    MATCH_REQUIRE(fi->rounds_won >= 0 && fi->rounds_won <= s->options.rounds_to_win,
                  "rounds won out of range");
    /* Each count grows by at most one a tick, and the damage dealt by at
     * most the other's health a round: a count past that is no state a match
     * reaches, and stepping it on would overflow (fuzz_state found one at
     * 0x7fffffff). */
    MATCH_REQUIRE(fi->attacks >= 0 && fi->hits >= 0 && fi->damage >= 0 && fi->parries >= 0 &&
                      fi->clashes >= 0,
                  "a count is negative");
    MATCH_REQUIRE(fi->attacks <= MATCH_MAX_TICKS && fi->hits <= MATCH_MAX_TICKS &&
                      fi->parries <= MATCH_MAX_TICKS && fi->clashes <= MATCH_MAX_TICKS &&
                      (int64_t)fi->damage <= (int64_t)s->options.health * MATCH_MAX_ROUNDS,
                  "a count is more than a match can reach");
    MATCH_REQUIRE(match_rot_ok(&fi->motion.from) && match_rot_ok(&fi->motion.to) &&
                      match_rot_ok(&fi->arm),
                  "a pose is not unit rotations");
    MATCH_REQUIRE(fi->motion.interp == INTERP_SLERP || fi->motion.interp == INTERP_NLERP,
                  "motion interp is not slerp or nlerp");
    MATCH_REQUIRE(match_profile_ok(&fi->motion.profile) && fi->motion.tick >= 0 &&
                      fi->motion.tick <= fi->motion.profile.ticks,
                  "motion profile out of range");
    MATCH_REQUIRE(vec3_is_finite(fi->blade_base) && vec3_is_finite(fi->blade_tip),
                  "blade not finite");
#undef MATCH_REQUIRE
    return ERR_OK;
}

int match_deserialize(const MatchSetup *s, const uint8_t *bytes, size_t len, MatchState *out,
                      Err *e)
{
    if (len != MATCH_STATE_BYTES)
        return err_set(e, ERR_INVALID, "match state: %zu bytes, expected %zu", len,
                       (size_t)MATCH_STATE_BYTES);
    MatchState st;
    unsigned char *p = (unsigned char *)&st;
    if (MATCH_LITTLE_ENDIAN) {
        memcpy(p, bytes, MATCH_STATE_BYTES);
    } else {
        for (size_t i = 0; i < MATCH_STATE_WORDS; i++) {
            uint32_t w = 0;
            for (int k = 0; k < 4; k++)
                w |= (uint32_t)bytes[4 * i + (size_t)k] << (8 * k);
            memcpy(p + 4 * i, &w, 4);
        }
    }
    if (st.setup_digest[0] != (uint32_t)s->digest ||
        st.setup_digest[1] != (uint32_t)(s->digest >> 32))
        return err_set(e, ERR_INVALID,
                       "match state: setup digest %08x%08x is not this match's %016llx",
                       (unsigned)st.setup_digest[1], (unsigned)st.setup_digest[0],
                       (unsigned long long)s->digest);
    if (st.phase < MATCH_FIGHT || st.phase > MATCH_OVER || st.phase_tick < 0 ||
        st.phase_tick > RULES_ROUND_MAX_TICKS)
        return err_set(e, ERR_RANGE, "match state: phase %d at tick %d is out of range",
                       (int)st.phase, (int)st.phase_tick);
    if (st.round < 0 || st.round >= MATCH_MAX_ROUNDS || st.round_count < 0 ||
        st.round_count > MATCH_MAX_ROUNDS || st.round_count > st.round + 1 || st.winner < -1 ||
        st.winner > 1 || st.tick > MATCH_MAX_TICKS)
        return err_set(e, ERR_RANGE, "match state: round %d, %d rounds played, tick %u",
                       (int)st.round, (int)st.round_count, (unsigned)st.tick);
    for (int r = 0; r < st.round_count; r++) {
        const MatchRound *mr = &st.rounds[r];
        if (mr->winner < -1 || mr->winner > 1 || mr->reason < MATCH_END_KO ||
            mr->reason > MATCH_END_FORFEIT || mr->tick > st.tick)
            return err_set(e, ERR_RANGE, "match state: round %d's result is out of range", r);
    }
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        int rc = match_check_fighter(s, &st, f, e);
        if (rc)
            return rc;
    }
    *out = st;
    return ERR_OK;
}

Mat4 match_body(const MatchState *st, int f)
{
    Mat4 place = mat4_translation(vec3_make(0.0f, 0.0f, (float)st->fighter[f].z_mm * 0.001f));
    if (f == 0)
        return place;
    Mat4 turn = mat4_from_quat(quat_make(0.0f, 1.0f, 0.0f, 0.0f));
    return mat4_mul(&place, &turn);
}

void match_fighter_world(const MatchSetup *s, const MatchState *st, int f, Mat4 world[RIG_NODES])
{
    Mat4 body = match_body(st, f);
    rig_world(&s->rig, &body, &st->fighter[f].arm, world);
}

int match_distance_mm(const MatchState *st)
{
    return st->fighter[0].z_mm - st->fighter[1].z_mm;
}

const char *match_state_name(int state)
{
    static const char *const names[FIGHTER_STATES] = {"idle",  "startup", "active", "recovery",
                                                      "guard", "stagger", "ko"};
    return state >= 0 && state < FIGHTER_STATES ? names[state] : "?";
}

const char *match_event_name(int kind)
{
    static const char *const names[] = {"?",     "round_start", "attack",    "swing",
                                        "hit",   "guarded",     "parry",     "clash",
                                        "guard", "ko",          "round_end", "match_end"};
    return kind > 0 && kind <= MATCH_EV_MATCH_END ? names[kind] : "?";
}

const char *match_end_name(int reason)
{
    switch (reason) {
    case MATCH_END_KO: return "ko";
    case MATCH_END_TIME: return "time";
    case MATCH_END_FORFEIT: return "forfeit";
    default: return "?";
    }
}
