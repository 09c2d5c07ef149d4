/* test_match: the fight's rules, one scenario each, played through
 * match_step with the stock attacks: a hit and a miss at the standard
 * distance, stepping out of reach and the distance limits, guard (a parry, a
 * guarded hit, a guard raised too late), a clash, a hit on the opponent's
 * moving arm, chains (timing, the window, the cap, damage scaling), KO, the
 * time limit and draws, the input bits, the serialised state and its checks,
 * and the setup's checks. */
#include "test_util.h"

#include "sim/input.h"
#include "sim/match.h"
#include "sim/rules.h"

#define MAX_TICKS 900
#define MAX_LOG 256

typedef struct Play {
    MatchSetup setup;
    MatchState st;
    uint8_t in[MATCH_FIGHTERS][MAX_TICKS]; /* the input of each tick */
    int count;
    MatchEvent log[MAX_LOG];
    uint32_t tick[MAX_LOG];       /* the tick each event happened in */
    MatchState before[MAX_TICKS]; /* the state before each tick */
} Play;

static Play *play_new(const char *const *a0, int n0, const char *const *a1, int n1,
                      const MatchOptions *opt)
{
    Play *p = calloc(1, sizeof *p);
    assert_non_null(p);
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[MATCH_FIGHTERS];
    memset(lo, 0, sizeof lo);
    lo[0].count = n0;
    lo[1].count = n1;
    for (int i = 0; i < n0; i++)
        test_load_stock(&rig, a0[i], &lo[0].attack[i]);
    for (int i = 0; i < n1; i++)
        test_load_stock(&rig, a1[i], &lo[1].attack[i]);
    Err e;
    if (match_setup(&p->setup, &rig, lo, opt, &e))
        fail_msg("%s", e.msg);
    match_start(&p->setup, &p->st);
    return p;
}

/* Fighter f holds bits over ticks [from, from + len). */
static void hold(Play *p, int f, int from, int len, uint8_t bits)
{
    for (int t = from; t < from + len && t < MAX_TICKS; t++)
        p->in[f][t] |= bits;
}

static void run(Play *p, int ticks)
{
    for (int t = 0; t < ticks; t++) {
        uint32_t now = p->st.tick;
        assert_true(now < MAX_TICKS);
        p->before[now] = p->st;
        uint8_t in[MATCH_FIGHTERS] = {p->in[0][now], p->in[1][now]};
        MatchEvents ev;
        match_step(&p->setup, &p->st, in, &ev);
        for (int i = 0; i < ev.count && p->count < MAX_LOG; i++) {
            p->log[p->count] = ev.event[i];
            p->tick[p->count++] = now;
        }
    }
}

/* The k-th event of a kind (by fighter, -2 for any), or NULL. */
static const MatchEvent *find(const Play *p, int kind, int fighter, int k, uint32_t *tick)
{
    for (int i = 0; i < p->count; i++) {
        const MatchEvent *e = &p->log[i];
        if (e->kind == kind && (fighter == -2 || e->fighter == fighter) && k-- == 0) {
            if (tick)
                *tick = p->tick[i];
            return e;
        }
    }
    return NULL;
}

static int count(const Play *p, int kind)
{
    int n = 0;
    for (int i = 0; i < p->count; i++)
        n += p->log[i].kind == kind;
    return n;
}

/* The damage rule, worked out from the event's contact speed. */
static int expected_damage(float speed, int chain, int guarded)
{
    long raw = lroundf(speed * speed * RULES_DAMAGE_PER_MPS2);
    int d = (int)(raw < RULES_DAMAGE_MIN ? RULES_DAMAGE_MIN
                                         : (raw > RULES_DAMAGE_MAX ? RULES_DAMAGE_MAX : raw));
    d = d * (100 - chain * RULES_CHAIN_DAMAGE_STEP_PCT) / 100;
    if (guarded)
        d = d * RULES_GUARD_DAMAGE_PCT / 100;
    return d < RULES_DAMAGE_MIN ? RULES_DAMAGE_MIN : d;
}

static const char *const CLEAVE[] = {"overhead_cleave.json"};
static const char *const THRUST[] = {"thrust.json"};
static const char *const CLEAVE_SLASH[] = {"overhead_cleave.json", "horizontal_slash.json"};

static void test_hit_and_miss(void **state)
{
    (void)state;
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    run(p, 80);
    uint32_t t = 0;
    const MatchEvent *hit = find(p, MATCH_EV_HIT, 0, 0, &t);
    assert_non_null(hit);
    /* The same fight as the stats' dummy: the same contact and damage. */
    AttackStats s;
    attack_stats(&p->setup.rig, &p->setup.attack[0][0].attack, NULL, &s);
    assert_int_equal(hit->zone, s.contact_zone);
    assert_int_equal(hit->damage, s.damage);
    assert_int_equal((int)t, s.startup_ticks + s.contact_tick);
    assert_int_equal(hit->damage, expected_damage(hit->speed_mps, 0, 0));
    /* and the sample the editor marks is the hit's sub-step */
    AttackStats again;
    int k = attack_contact_sample(&p->setup.rig, &p->setup.attack[0][0].attack, NULL, &again);
    assert_memory_equal(&again, &s, sizeof s);
    assert_int_equal(k, s.contact_tick * RULES_SWING_SUBSTEPS + hit->substep);
    assert_true(hit->substep >= 1 && hit->substep <= RULES_SWING_SUBSTEPS);
    assert_int_equal(p->st.fighter[1].health, RULES_HEALTH - hit->damage);
    assert_int_equal(p->st.fighter[0].hits, 1);
    assert_int_equal(p->st.fighter[0].damage, hit->damage);
    /* The hit staggers: from the next tick, RULES_HIT_STAGGER_TICKS long. */
    assert_int_equal(p->before[t + 1].fighter[1].state, FIGHTER_STAGGER);
    assert_int_equal(p->before[t + RULES_HIT_STAGGER_TICKS].fighter[1].state, FIGHTER_STAGGER);
    assert_int_equal(p->before[t + RULES_HIT_STAGGER_TICKS + 1].fighter[1].state, FIGHTER_IDLE);
    /* One hit per attack. */
    assert_int_equal(count(p, MATCH_EV_HIT), 1);
    free(p);

    /* A swing behind the fighter never reaches the other. */
    p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    Attack *a = &p->setup.attack[0][0].attack;
    memset(&a->start, 0, sizeof a->start);
    memset(&a->end, 0, sizeof a->end);
    a->start.deg[ARM_UPPER] = vec3_make(-60, 0, 0);
    a->end.deg[ARM_UPPER] = vec3_make(-60, 0, 90);
    Loadout lo[2];
    memset(lo, 0, sizeof lo);
    lo[0].count = 1;
    lo[0].attack[0] = *a;
    Rig rig = p->setup.rig;
    assert_int_equal(match_setup(&p->setup, &rig, lo, NULL, NULL), 0);
    match_start(&p->setup, &p->st);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    run(p, 80);
    assert_int_equal(count(p, MATCH_EV_SWING), 1);
    assert_int_equal(count(p, MATCH_EV_HIT), 0);
    assert_int_equal(p->st.fighter[1].health, RULES_HEALTH);
    assert_int_equal(attack_contact_sample(&rig, a, NULL, &s), -1);
    assert_int_equal(s.contact_zone, -1);
    free(p);
}

static void test_stepping(void **state)
{
    (void)state;
    /* The dummy steps back while the cleave comes: out of reach. */
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 0, 30, INPUT_BACK);
    run(p, 80);
    assert_int_equal(count(p, MATCH_EV_HIT), 0);
    assert_int_equal(match_distance_mm(&p->st), RULES_STANDARD_DISTANCE_MM + 30 * RULES_STEP_MM);
    /* Attacking fighters do not step (fighter 0 pressed forward too). */
    free(p);
    p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 0, 0, 20, INPUT_FORWARD);
    run(p, 20);
    assert_int_equal(match_distance_mm(&p->st), RULES_STANDARD_DISTANCE_MM);
    free(p);
    /* Towards each other: they stop at the minimum, sharing the last step. */
    p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 100, INPUT_FORWARD);
    hold(p, 1, 0, 100, INPUT_FORWARD);
    run(p, 100);
    assert_int_equal(match_distance_mm(&p->st), RULES_MIN_DISTANCE_MM);
    assert_int_equal(p->st.fighter[0].z_mm, RULES_MIN_DISTANCE_MM / 2);
    /* Apart: at most the maximum; one alone takes the whole way. */
    hold(p, 0, 100, 200, INPUT_BACK);
    run(p, 200);
    assert_int_equal(match_distance_mm(&p->st), RULES_MAX_DISTANCE_MM);
    assert_int_equal(p->st.fighter[1].z_mm, -RULES_MIN_DISTANCE_MM / 2);
    /* Forward and back together cancel; guarding steps slower. */
    hold(p, 1, 300, 10, INPUT_FORWARD | INPUT_BACK);
    run(p, 10);
    assert_int_equal(match_distance_mm(&p->st), RULES_MAX_DISTANCE_MM);
    hold(p, 1, 310, 10, INPUT_FORWARD | INPUT_GUARD);
    run(p, 10);
    assert_int_equal(match_distance_mm(&p->st), RULES_MAX_DISTANCE_MM - 10 * RULES_GUARD_STEP_MM);
    free(p);
}

static void test_guard(void **state)
{
    (void)state;
    /* A guard raised in time stops the cleave on the blade: a parry. */
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 1, 0, 200, INPUT_GUARD);
    hold(p, 0, 30, 1, INPUT_SLOT1);
    run(p, 120);
    uint32_t t = 0;
    const MatchEvent *e = find(p, MATCH_EV_GUARD, 1, 0, &t);
    assert_non_null(e);
    assert_int_equal((int)t, 0);
    assert_true(p->before[30].fighter[1].guard_up);
    e = find(p, MATCH_EV_PARRY, 0, 0, &t);
    assert_non_null(e);
    assert_int_equal(count(p, MATCH_EV_HIT) + count(p, MATCH_EV_GUARDED), 0);
    assert_int_equal(p->st.fighter[1].health, RULES_HEALTH);
    assert_int_equal(p->st.fighter[1].parries, 1);
    /* The attacker staggers; the defender keeps its guard. */
    assert_int_equal(p->before[t + 1].fighter[0].state, FIGHTER_STAGGER);
    assert_int_equal(p->before[t + 1].fighter[0].state_ticks, RULES_PARRY_STAGGER_TICKS);
    assert_int_equal(p->before[t + RULES_PARRY_STAGGER_TICKS + 1].fighter[0].state, FIGHTER_IDLE);
    assert_int_equal(p->before[t + 1].fighter[1].state, FIGHTER_GUARD);
    free(p);

    /* The thrust goes past the guarding blade: a guarded hit, reduced and
     * without a stagger. */
    p = play_new(THRUST, 1, CLEAVE, 1, NULL);
    hold(p, 1, 0, 200, INPUT_GUARD);
    hold(p, 0, 30, 1, INPUT_SLOT1);
    run(p, 120);
    e = find(p, MATCH_EV_GUARDED, 0, 0, &t);
    assert_non_null(e);
    assert_int_equal(count(p, MATCH_EV_PARRY), 0);
    assert_int_equal(e->damage, expected_damage(e->speed_mps, 0, 1));
    assert_true(e->damage < expected_damage(e->speed_mps, 0, 0));
    assert_int_equal(p->st.fighter[1].health, RULES_HEALTH - e->damage);
    assert_int_equal(p->before[t + 1].fighter[1].state, FIGHTER_GUARD);
    free(p);

    /* A guard raised too late (its arm still on the way): a full hit, and it
     * breaks the guard. */
    p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 34, 100, INPUT_GUARD);
    run(p, 80);
    e = find(p, MATCH_EV_HIT, 0, 0, &t);
    assert_non_null(e);
    assert_int_equal(p->before[t].fighter[1].state, FIGHTER_GUARD);
    assert_false(p->before[t].fighter[1].guard_up);
    assert_int_equal(e->damage, expected_damage(e->speed_mps, 0, 0));
    assert_int_equal(p->before[t + 1].fighter[1].state, FIGHTER_STAGGER);
    free(p);
}

static void test_clash(void **state)
{
    (void)state;
    /* Two thrusts at once: the blades cross between the fighters. */
    Play *p = play_new(THRUST, 1, THRUST, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 0, 1, INPUT_SLOT1);
    run(p, 80);
    uint32_t t = 0;
    const MatchEvent *e = find(p, MATCH_EV_CLASH, 0, 0, &t);
    assert_non_null(e);
    assert_int_equal(count(p, MATCH_EV_HIT) + count(p, MATCH_EV_PARRY), 0);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        assert_int_equal(p->before[t].fighter[f].state, FIGHTER_ACTIVE);
        assert_int_equal(p->before[t + 1].fighter[f].state, FIGHTER_STAGGER);
        assert_int_equal(p->before[t + 1].fighter[f].state_ticks, RULES_CLASH_STAGGER_TICKS);
        assert_int_equal(p->st.fighter[f].health, RULES_HEALTH);
        assert_int_equal(p->st.fighter[f].clashes, 1);
    }
    /* Both swings stopped where they met. */
    assert_true(p->before[t + 1].fighter[0].arm.q[ARM_LOWER].w !=
                p->setup.attack[0][0].end.q[ARM_LOWER].w);
    free(p);
}

static void test_moving_arm(void **state)
{
    (void)state;
    /* The thrust against a dummy standing still hits its upper arm; against a
     * fighter swinging a cleave, whose arm is coming down into the thrust's
     * path, it meets that arm earlier, where the arm is at that sub-step. */
    Play *still = play_new(THRUST, 1, CLEAVE, 1, NULL);
    hold(still, 0, 0, 1, INPUT_SLOT1);
    run(still, 60);
    uint32_t t_still = 0, t_moving = 0;
    const MatchEvent *a = find(still, MATCH_EV_HIT, 0, 0, &t_still);
    assert_non_null(a);
    Play *moving = play_new(THRUST, 1, CLEAVE, 1, NULL);
    hold(moving, 0, 0, 1, INPUT_SLOT1);
    hold(moving, 1, 0, 1, INPUT_SLOT1);
    run(moving, 60);
    const MatchEvent *b = find(moving, MATCH_EV_HIT, 0, 0, &t_moving);
    assert_non_null(b);
    assert_true(b->zone == HURT_UPPER_ARM || b->zone == HURT_LOWER_ARM || b->zone == HURT_HAND);
    assert_true(t_moving < t_still || (b->zone != a->zone));
    /* The arm hit was moving: its owner was mid-swing, and the hit stopped
     * it before its own blade could land. */
    assert_int_equal(moving->before[t_moving].fighter[1].state, FIGHTER_ACTIVE);
    assert_int_equal(count(moving, MATCH_EV_HIT), 1);
    assert_int_equal(moving->st.fighter[0].health, RULES_HEALTH);
    free(still);
    free(moving);
}

static void test_chains(void **state)
{
    (void)state;
    Play *p = play_new(CLEAVE_SLASH, 2, CLEAVE, 1, NULL);
    const MatchAttack *cleave = &p->setup.attack[0][0], *slash = &p->setup.attack[0][1];
    /* The cleave's recovery begins after startup + active; slot 2 pressed two
     * ticks into it links at once, from the pose the arm is in then. */
    int startup = 0;
    hold(p, 0, 0, 1, INPUT_SLOT1);
    run(p, 1);
    startup = p->st.fighter[0].state_ticks;
    int recovery_at = startup + cleave->swing.ticks;
    hold(p, 0, recovery_at + 2, 1, INPUT_SLOT2);
    run(p, recovery_at + 3 - 1);
    assert_int_equal(p->before[recovery_at + 2].fighter[0].state, FIGHTER_RECOVERY);
    uint32_t t = 0;
    const MatchEvent *link = find(p, MATCH_EV_ATTACK, 0, 1, &t);
    assert_non_null(link);
    assert_int_equal((int)t, recovery_at + 2);
    assert_int_equal(link->slot, 1);
    assert_int_equal(link->chain, 1);
    SwingProfile want;
    swing_profile(&p->setup.rig, &p->before[t].fighter[0].arm, &slash->start, INTERP_SLERP,
                  SWING_MOVE, RULES_STARTUP_MIN_TICKS, RULES_STARTUP_MAX_TICKS, &want);
    assert_int_equal(p->st.fighter[0].state_ticks, want.ticks);
    /* From the cleave's end, the slash's start is closer than rest is: the
     * link comes out sooner than a fresh slash would. */
    AttackStats fresh;
    attack_stats(&p->setup.rig, &slash->attack, NULL, &fresh);
    assert_true(want.ticks < fresh.startup_ticks);
    free(p);

    /* Pressed late in the active window: the link starts when the window
     * ends, with no recovery between; pressed earlier, nothing. */
    for (int late = 0; late <= 1; late++) {
        p = play_new(CLEAVE_SLASH, 2, CLEAVE, 1, NULL);
        hold(p, 0, 0, 1, INPUT_SLOT1);
        run(p, 1);
        int active_at = p->st.fighter[0].state_ticks, active = p->setup.attack[0][0].swing.ticks;
        int press = active_at + (late ? active - RULES_CHAIN_WINDOW_TICKS
                                      : active - RULES_CHAIN_WINDOW_TICKS - 1);
        hold(p, 0, press, 1, INPUT_SLOT2);
        run(p, active_at + active + 40);
        link = find(p, MATCH_EV_ATTACK, 0, 1, &t);
        if (late) {
            assert_non_null(link);
            assert_int_equal((int)t, active_at + active - 1);
            assert_int_equal(p->before[t + 1].fighter[0].state, FIGHTER_STARTUP);
            assert_int_equal(p->before[t + 1].fighter[0].chain, 1);
        } else {
            assert_null(link);
            assert_int_equal(p->before[active_at + active].fighter[0].state, FIGHTER_RECOVERY);
        }
        free(p);
    }

    /* The cap: four attacks at most, each press in recovery a link; the
     * fifth press is ignored. Damage scales down along the chain. */
    p = play_new(CLEAVE_SLASH, 2, CLEAVE, 1, &(MatchOptions){0, 0, RULES_HEALTH_MAX, 0});
    hold(p, 0, 0, 1, INPUT_SLOT1);
    int links = 0;
    for (int tick = 0; tick < MAX_TICKS - 1 && p->st.tick < 600; tick++) {
        const Fighter *f0 = &p->st.fighter[0];
        if (f0->state == FIGHTER_RECOVERY && !(p->in[0][p->st.tick - 1] & INPUT_SLOTS)) {
            hold(p, 0, (int)p->st.tick, 1, links % 2 ? INPUT_SLOT1 : INPUT_SLOT2);
            links++;
        }
        run(p, 1);
    }
    assert_true(links >= RULES_CHAIN_MAX);
    assert_int_equal(count(p, MATCH_EV_ATTACK), RULES_CHAIN_MAX);
    for (int k = 0; k < RULES_CHAIN_MAX; k++) {
        const MatchEvent *at = find(p, MATCH_EV_ATTACK, 0, k, NULL);
        assert_int_equal(at->chain, k);
    }
    int hits = 0;
    for (int k = 0; k < RULES_CHAIN_MAX; k++) {
        const MatchEvent *h = find(p, MATCH_EV_HIT, 0, k, NULL);
        if (!h)
            continue;
        hits++;
        assert_int_equal(h->damage, expected_damage(h->speed_mps, h->chain, 0));
        if (h->chain > 0)
            assert_true(h->damage <= expected_damage(h->speed_mps, 0, 0));
    }
    assert_true(hits >= 2);
    free(p);
}

static void test_ko_and_rounds(void **state)
{
    (void)state;
    MatchOptions o = {2, 0, 30, 0};
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, &o);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    run(p, 60);
    uint32_t t_ko = 0, t_end = 0;
    assert_non_null(find(p, MATCH_EV_KO, 1, 0, &t_ko));
    const MatchEvent *end = find(p, MATCH_EV_ROUND_END, -2, 0, &t_end);
    assert_non_null(end);
    assert_int_equal(end->fighter, 0);
    assert_int_equal(end->reason, MATCH_END_KO);
    assert_int_equal((int)t_end, (int)t_ko);
    assert_int_equal(p->st.fighter[1].health, 0);
    assert_int_equal(p->st.fighter[1].state, FIGHTER_KO);
    assert_int_equal(p->st.phase, MATCH_BREAK);
    assert_int_equal(p->st.round_count, 1);
    assert_int_equal(p->st.rounds[0].winner, 0);
    assert_int_equal(p->st.rounds[0].tick, t_ko);
    assert_int_equal(p->st.fighter[0].rounds_won, 1);
    /* Inputs are ignored in the break; the next round starts fresh. */
    hold(p, 0, (int)p->st.tick, RULES_ROUND_BREAK_TICKS, INPUT_SLOT1 | INPUT_FORWARD);
    int start = (int)t_ko + 1 + RULES_ROUND_BREAK_TICKS;
    run(p, start - (int)p->st.tick);
    assert_int_equal(p->st.phase, MATCH_FIGHT);
    assert_int_equal(p->st.round, 1);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        assert_int_equal(p->st.fighter[f].health, 30);
        assert_int_equal(p->st.fighter[f].state, FIGHTER_IDLE);
    }
    assert_int_equal(match_distance_mm(&p->st), RULES_STANDARD_DISTANCE_MM);
    assert_int_equal(p->st.fighter[0].attacks, 1);
    hold(p, 0, start + 1, 1, INPUT_SLOT1);
    run(p, 60);
    assert_non_null(find(p, MATCH_EV_ROUND_START, -1, 1, NULL));
    const MatchEvent *over = find(p, MATCH_EV_MATCH_END, -2, 0, NULL);
    assert_non_null(over);
    assert_int_equal(over->fighter, 0);
    assert_int_equal(p->st.phase, MATCH_OVER);
    assert_int_equal(p->st.winner, 0);
    /* Over: nothing moves any more. */
    MatchState was = p->st;
    run(p, 5);
    assert_memory_equal(&was, &p->st, sizeof was);
    free(p);

    /* A trade of cleaves at 30 health: both knocked out in one tick, a draw
     * round that counts for both. */
    p = play_new(CLEAVE, 1, CLEAVE, 1, &(MatchOptions){1, 0, 30, 0});
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 0, 1, INPUT_SLOT1);
    run(p, 60);
    end = find(p, MATCH_EV_ROUND_END, -2, 0, NULL);
    assert_non_null(end);
    assert_int_equal(end->fighter, -1);
    assert_int_equal(p->st.phase, MATCH_OVER);
    assert_int_equal(p->st.winner, -1);
    free(p);
}

static void test_time_limit(void **state)
{
    (void)state;
    /* One second rounds, nobody moves: each round a draw, counted for both;
     * both reach two wins together, a drawn match. */
    MatchOptions o = {2, RULES_TICK_HZ, 0, 0};
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, &o);
    run(p, 400);
    uint32_t t = 0;
    const MatchEvent *end = find(p, MATCH_EV_ROUND_END, -2, 0, &t);
    assert_non_null(end);
    assert_int_equal((int)t, RULES_TICK_HZ - 1);
    assert_int_equal(end->reason, MATCH_END_TIME);
    assert_int_equal(end->fighter, -1);
    assert_int_equal(count(p, MATCH_EV_ROUND_END), 2);
    assert_int_equal(p->st.winner, -1);
    assert_int_equal(p->st.phase, MATCH_OVER);
    assert_int_equal(p->st.tick, 2 * RULES_TICK_HZ + RULES_ROUND_BREAK_TICKS);
    free(p);
    /* A hit inside the limit: more health wins on time. */
    o.round_ticks = 50 + RULES_TICK_HZ / 2;
    p = play_new(CLEAVE, 1, CLEAVE, 1, &o);
    hold(p, 1, 0, 1, INPUT_SLOT1);
    run(p, 80);
    end = find(p, MATCH_EV_ROUND_END, -2, 0, NULL);
    assert_non_null(end);
    assert_int_equal(end->reason, MATCH_END_TIME);
    assert_int_equal(end->fighter, 1);
    assert_true(p->st.rounds[0].health[0] < p->st.rounds[0].health[1]);
    free(p);
}

static void test_inputs(void **state)
{
    (void)state;
    Play *p = play_new(CLEAVE_SLASH, 2, CLEAVE, 1, NULL);
    /* Bit 7 is ignored; holding a slot acts once; slot 3 is not in the
     * loadout; with slots 1 and 2 at once the lowest wins. */
    hold(p, 0, 0, 80, 0x80 | INPUT_SLOT2);
    hold(p, 1, 0, 5, INPUT_SLOT3);
    run(p, 80);
    assert_int_equal(count(p, MATCH_EV_ATTACK), 1);
    assert_int_equal(find(p, MATCH_EV_ATTACK, 0, 0, NULL)->slot, 1);
    assert_int_equal(p->st.fighter[0].held, INPUT_SLOT2);
    free(p);
    p = play_new(CLEAVE_SLASH, 2, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1 | INPUT_SLOT2);
    /* A slot pressed while guarding attacks out of the guard. */
    hold(p, 1, 0, 30, INPUT_GUARD);
    hold(p, 1, 20, 1, INPUT_SLOT1);
    run(p, 25);
    assert_int_equal(find(p, MATCH_EV_ATTACK, 0, 0, NULL)->slot, 0);
    uint32_t t = 0;
    assert_non_null(find(p, MATCH_EV_ATTACK, 1, 0, &t));
    assert_int_equal((int)t, 20);
    assert_int_equal(p->before[20].fighter[1].state, FIGHTER_GUARD);
    free(p);
    /* The first tick starts the round. */
    p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    run(p, 1);
    assert_int_equal(p->count, 1);
    assert_int_equal(p->log[0].kind, MATCH_EV_ROUND_START);
    free(p);
}

static void test_serialize(void **state)
{
    (void)state;
    Play *p = play_new(CLEAVE_SLASH, 2, THRUST, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 3, 1, INPUT_SLOT1);
    run(p, 40);
    static uint8_t bytes[MATCH_STATE_BYTES];
    match_serialize(&p->st, bytes);
    /* Little-endian words in declaration order: the tick is the third. */
    uint32_t tick = (uint32_t)bytes[8] | (uint32_t)bytes[9] << 8 | (uint32_t)bytes[10] << 16 |
                    (uint32_t)bytes[11] << 24;
    assert_int_equal(tick, 40);
    MatchState back;
    Err e;
    assert_int_equal(match_deserialize(&p->setup, bytes, sizeof bytes, &back, &e), 0);
    assert_memory_equal(&back, &p->st, sizeof back);
    assert_true(match_hash(&back) == match_hash(&p->st));
    /* Any word changed changes the hash. */
    for (size_t w = 0; w < MATCH_STATE_WORDS; w += 7) {
        MatchState x = p->st;
        unsigned char *raw = (unsigned char *)&x;
        raw[4 * w] ^= 1;
        assert_true(match_hash(&x) != match_hash(&p->st));
    }
    /* The checks of a snapshot from elsewhere. */
    assert_int_equal(match_deserialize(&p->setup, bytes, sizeof bytes - 1, &back, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "bytes, expected"));
    uint8_t bad[MATCH_STATE_BYTES];
    memcpy(bad, bytes, sizeof bad);
    bad[0] ^= 1;
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "setup digest"));
    MatchState x = p->st;
    x.fighter[1].state = 9;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 1: state is not a fighter state");
    x = p->st;
    x.fighter[0].arm.q[1].x = NAN;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 0: a pose is not unit rotations");
    x = p->st;
    x.fighter[1].slot = 1; /* fighter 1 has one attack */
    x.fighter[1].state = FIGHTER_ACTIVE;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 1: slot is not in the loadout");
    x = p->st;
    x.fighter[0].health = 101;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    x = p->st;
    x.fighter[0].motion.tick = 1 << 29; /* far past its motion's end */
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 0: motion profile out of range");
    x = p->st;
    x.fighter[1].state_tick = x.fighter[1].state_ticks + 5;
    x.fighter[1].state_ticks = 10;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 1: state clock out of range");
    x = p->st;
    x.fighter[1].damage = 0x7fffffff; /* fuzz_state's: a hit would overflow it */
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 1: a count is more than a match can reach");
    x = p->st;
    x.fighter[0].hits = MATCH_MAX_TICKS + 1;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match state: fighter 0: a count is more than a match can reach");
    x = p->st;
    x.phase = 7;
    match_serialize(&x, bad);
    assert_int_equal(match_deserialize(&p->setup, bad, sizeof bad, &back, &e), ERR_RANGE);
    free(p);
}

static void test_setup_checks(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    memset(lo, 0, sizeof lo);
    lo[0].count = 1;
    test_load_stock(&rig, "thrust.json", &lo[0].attack[0]);
    MatchSetup s;
    Err e;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), 0);
    assert_int_equal(s.options.rounds_to_win, RULES_ROUNDS_TO_WIN);
    assert_int_equal(s.options.round_ticks, RULES_ROUND_TICKS);
    assert_int_equal(s.options.health, RULES_HEALTH);
    uint64_t digest = s.digest;
    MatchOptions bad = {RULES_ROUNDS_TO_WIN_MAX + 1, 0, 0, 0};
    assert_int_equal(match_setup(&s, &rig, lo, &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match: rounds to win 4 is outside [1, 3]");
    bad = (MatchOptions){0, 10, 0, 0};
    assert_int_equal(match_setup(&s, &rig, lo, &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "match: round time 10 ticks is outside [60, 5940]");
    bad = (MatchOptions){0, 0, -5, 0};
    assert_int_equal(match_setup(&s, &rig, lo, &bad, &e), ERR_RANGE);
    lo[1].count = 5;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), ERR_RANGE);
    assert_string_equal(e.msg, "fighter 1: 5 attacks is outside [0, 4]");
    lo[1].count = 1;
    lo[1].attack[0] = lo[0].attack[0];
    lo[1].attack[0].end.deg[ARM_HAND].x = 95.0f;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), ERR_RANGE);
    assert_string_equal(e.msg,
                        "fighter 1 slot 1 (\"Thrust\"): end.hand.x = 95 is outside [-90, 90]");
    lo[1].attack[0] = lo[0].attack[0];
    lo[1].attack[0].interp = (Interp)3;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), ERR_INVALID);
    lo[1].attack[0].interp = INTERP_SLERP;
    memset(lo[1].attack[0].name, 'x', sizeof lo[1].attack[0].name);
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), ERR_INVALID);
    assert_string_equal(e.msg, "fighter 1 slot 1: the name must be 1 to 32 bytes");
    /* Everything that decides an outcome is in the digest. */
    lo[1].count = 0;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), 0);
    assert_true(s.digest == digest);
    MatchOptions seeded = {0, 0, 0, 7};
    assert_int_equal(match_setup(&s, &rig, lo, &seeded, &e), 0);
    assert_true(s.digest != digest);
    lo[0].attack[0].start.deg[ARM_UPPER].x += 1.0f;
    assert_int_equal(match_setup(&s, &rig, lo, NULL, &e), 0);
    assert_true(s.digest != digest);
}

static void test_views(void **state)
{
    (void)state;
    Play *p = play_new(CLEAVE, 1, CLEAVE, 1, NULL);
    hold(p, 0, 0, 1, INPUT_SLOT1);
    hold(p, 1, 2, 1, INPUT_SLOT1);
    run(p, 28);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const Fighter *fi = &p->st.fighter[f];
        Mat4 world[RIG_NODES], want[RIG_NODES];
        match_fighter_world(&p->setup, &p->st, f, world);
        Mat4 body = match_body(&p->st, f);
        rig_world(&p->setup.rig, &body, &fi->arm, want);
        assert_memory_equal(world, want, sizeof world);
        /* The stored blade is the arm's, in fighter space. */
        RigArm arm;
        rig_arm(&p->setup.rig, &fi->arm, &arm);
        assert_memory_equal(&arm.blade_tip, &fi->blade_tip, sizeof(Vec3));
        /* Each faces the other: fighter 1 is turned, so its right shoulder is
         * on fighter 0's left. */
        Vec3 shoulder = mat4_get_translation(&world[ARM_UPPER]);
        assert_float_near(shoulder.x, f == 0 ? p->setup.rig.shoulder.x : -p->setup.rig.shoulder.x,
                          1e-6);
        assert_float_near(shoulder.z, (float)fi->z_mm * 0.001f, 1e-6);
    }
    assert_string_equal(match_state_name(FIGHTER_RECOVERY), "recovery");
    assert_string_equal(match_state_name(99), "?");
    assert_string_equal(match_event_name(MATCH_EV_CLASH), "clash");
    assert_string_equal(match_event_name(0), "?");
    assert_string_equal(match_end_name(MATCH_END_TIME), "time");
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hit_and_miss),  cmocka_unit_test(test_stepping),
        cmocka_unit_test(test_guard),         cmocka_unit_test(test_clash),
        cmocka_unit_test(test_moving_arm),    cmocka_unit_test(test_chains),
        cmocka_unit_test(test_ko_and_rounds), cmocka_unit_test(test_time_limit),
        cmocka_unit_test(test_inputs),        cmocka_unit_test(test_serialize),
        cmocka_unit_test(test_setup_checks),  cmocka_unit_test(test_views),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
