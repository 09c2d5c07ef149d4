/* test_fm_rules: the chain indicator says what match_step does. On every
 * tick of seeded bot matches, for both fighters and every slot, a copy of the
 * state is stepped with that slot pressed and another without: a slot the
 * indicator calls fresh or linkable must start (or queue) that attack as the
 * link it names, coming out as soon as it says; one it calls not now must
 * change nothing. The frame numbers and the damage scaling too. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "fight/fm_rules.h"
#include "sim/input.h"

typedef struct Counts {
    int by_kind[FM_CHAIN_NO + 1];
    int startups_checked;
} Counts;

/* The fighters' structs equal but for the input byte they held. */
static int same_but_held(const MatchState *a, const MatchState *b)
{
    MatchState x = *a, y = *b;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        x.fighter[f].held = y.fighter[f].held = 0;
    return memcmp(&x, &y, sizeof x) == 0;
}

static int attack_event(const MatchEvents *ev, int f, int slot, int chain)
{
    for (int i = 0; i < ev->count; i++)
        if (ev->event[i].kind == MATCH_EV_ATTACK && ev->event[i].fighter == f &&
            ev->event[i].slot == slot && ev->event[i].chain == chain)
            return 1;
    return 0;
}

static void check_tick(const MatchSetup *s, const MatchState *st, const uint8_t base[2], Counts *n)
{
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        FmChainOption opt[MATCH_LOADOUT_MAX];
        fm_chain_options(s, st, f, opt);
        for (int slot = 0; slot < MATCH_LOADOUT_MAX; slot++) {
            const FmChainOption *o = &opt[slot];
            n->by_kind[o->kind]++;
            if (o->kind == FM_CHAIN_EMPTY) {
                assert_true(slot >= s->loadout_count[f]);
                continue;
            }
            uint8_t bit = (uint8_t)INPUT_SLOT(slot);
            if (st->fighter[f].held & bit)
                continue; /* held from before: a press is not possible this tick */
            /* The press alone, the other fighter as it was going to play. */
            uint8_t press[2] = {base[0], base[1]}, none[2] = {base[0], base[1]};
            press[f] = bit;
            none[f] = 0;
            MatchState a = *st, b = *st;
            MatchEvents ea, eb;
            match_step(s, &a, press, &ea);
            match_step(s, &b, none, &eb);
            const Fighter *fa = &a.fighter[f];
            assert_int_equal(o->damage_pct, 100 - 15 * o->link);
            /* Hit, parried or clashed in this very tick: whatever was pressed
             * or queued stopped with it. */
            int stopped = fa->state == FIGHTER_STAGGER || fa->state == FIGHTER_KO;
            switch (o->kind) {
            case FM_CHAIN_FRESH:
            case FM_CHAIN_NOW:
                if (stopped && !attack_event(&ea, f, slot, o->link))
                    break;
                if (st->fighter[f].state == FIGHTER_ACTIVE &&
                    !attack_event(&ea, f, slot, o->link)) {
                    /* Late in the swing: queued for its end. */
                    assert_int_equal(fa->queued_slot, slot);
                    assert_int_equal(o->link, st->fighter[f].chain + 1);
                    break;
                }
                if (!attack_event(&ea, f, slot, o->link))
                    fail_msg("tick %u fighter %d slot %d (%s, link %d): no attack started",
                             (unsigned)st->tick, f, slot, match_state_name(st->fighter[f].state),
                             o->link);
                if (fa->state == FIGHTER_STARTUP && fa->slot == slot) {
                    assert_int_equal(fa->state_ticks, o->startup_ticks);
                    n->startups_checked++;
                }
                break;
            case FM_CHAIN_QUEUED:
                assert_int_equal(st->fighter[f].queued_slot, slot);
                if (!same_but_held(&a, &b))
                    fail_msg("tick %u: pressing the queued slot again changed the match",
                             (unsigned)st->tick);
                break;
            case FM_CHAIN_SOON:
                assert_true(o->in_ticks > 0);
                assert_int_equal(st->fighter[f].state, FIGHTER_ACTIVE);
                /* fallthrough */
            case FM_CHAIN_NO:
                if (!same_but_held(&a, &b))
                    fail_msg("tick %u fighter %d slot %d: called %s, but a press changed the "
                             "match",
                             (unsigned)st->tick, f, slot,
                             o->kind == FM_CHAIN_SOON ? "soon" : "not now");
                break;
            default: fail_msg("kind %d", o->kind);
            }
        }
    }
}

/* A queued link comes out as soon as the indicator said when it queued. */
static void check_queued_startup(const MatchSetup *s, const MatchState *st, const MatchState *next,
                                 const MatchEvents *ev, Counts *n)
{
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const Fighter *was = &st->fighter[f], *now = &next->fighter[f];
        if (was->state != FIGHTER_ACTIVE || was->queued_slot < 0 ||
            !attack_event(ev, f, was->queued_slot, was->chain + 1) || now->state != FIGHTER_STARTUP)
            continue;
        FmChainOption opt[MATCH_LOADOUT_MAX];
        fm_chain_options(s, st, f, opt);
        assert_int_equal(opt[was->queued_slot].kind, FM_CHAIN_QUEUED);
        assert_int_equal(now->state_ticks, opt[was->queued_slot].startup_ticks);
        n->startups_checked++;
    }
}

static void play(const char *a, const char *b, uint64_t seed, int rotate, Counts *n)
{
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    test_stock_loadout(&rig, &lo[0], rotate);
    test_stock_loadout(&rig, &lo[1], rotate + 1);
    lo[1].count = 3; /* one slot empty */
    static MatchSetup s;
    MatchOptions o = {2, 20 * RULES_TICK_HZ, 0, seed};
    Err e;
    if (match_setup(&s, &rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    static ScriptProgram prog[2];
    const char *names[2] = {a, b};
    ScriptBot bot[2];
    for (int f = 0; f < 2; f++) {
        test_load_bot(names[f], &prog[f]);
        script_bot_init(&bot[f], &prog[f], botmatch_seed(seed, f));
    }
    MatchState st;
    match_start(&s, &st);
    while (st.phase != MATCH_OVER) {
        uint8_t in[2];
        for (int f = 0; f < 2; f++)
            in[f] = script_bot_tick(&prog[f], &bot[f], &s, &st, f);
        check_tick(&s, &st, in, n);
        MatchState next = st;
        MatchEvents ev;
        match_step(&s, &next, in, &ev);
        check_queued_startup(&s, &st, &next, &ev, n);
        st = next;
    }
}

static void test_chain_indicator(void **state)
{
    (void)state;
    Counts n;
    memset(&n, 0, sizeof n);
    play("chain_heavy", "counter", 1, 0, &n);
    play("aggressive", "defensive", 2, 1, &n);
    play("random", "chain_heavy", 3, 2, &n);
    printf("fresh %d, now %d, queued %d, soon %d, not now %d, empty %d; %d startups checked\n",
           n.by_kind[FM_CHAIN_FRESH], n.by_kind[FM_CHAIN_NOW], n.by_kind[FM_CHAIN_QUEUED],
           n.by_kind[FM_CHAIN_SOON], n.by_kind[FM_CHAIN_NO], n.by_kind[FM_CHAIN_EMPTY],
           n.startups_checked);
    for (int k = FM_CHAIN_EMPTY; k <= FM_CHAIN_NO; k++)
        assert_true(n.by_kind[k] > 0);
    assert_true(n.startups_checked > 50);
}

static void test_frames_and_scaling(void **state)
{
    (void)state;
    assert_int_equal(fm_chain_damage_pct(0), 100);
    assert_int_equal(fm_chain_damage_pct(1), 85);
    assert_int_equal(fm_chain_damage_pct(3), 55);
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    test_stock_loadout(&rig, &lo[0], 0);
    lo[1].count = 0;
    static MatchSetup s;
    Err e;
    if (match_setup(&s, &rig, lo, NULL, &e))
        fail_msg("%s", e.msg);
    MatchState st;
    match_start(&s, &st);
    uint8_t in[2] = {INPUT_SLOT1, 0};
    match_step(&s, &st, in, NULL);
    FmFrame fr;
    fm_frame_of(&s, &st.fighter[0], 0, &fr);
    /* The cleave: startup 24 from rest, active 15, recovery 17 (docs/combat.md). */
    assert_int_equal(fr.state, FIGHTER_STARTUP);
    assert_int_equal(fr.frames, 24);
    assert_int_equal(fr.frame, 2); /* the press tick's clock ran: frame 2 of 24 next */
    assert_int_equal(fr.slot, 0);
    assert_int_equal(fr.active_ticks, 15);
    assert_int_equal(fr.recovery_ticks, 17);
    in[0] = 0;
    while (st.fighter[0].state == FIGHTER_STARTUP)
        match_step(&s, &st, in, NULL);
    fm_frame_of(&s, &st.fighter[0], 0, &fr);
    assert_int_equal(fr.state, FIGHTER_ACTIVE);
    assert_int_equal(fr.frame, 1);
    assert_int_equal(fr.frames, 15);
    fm_frame_of(&s, &st.fighter[1], 1, &fr);
    assert_int_equal(fr.state, FIGHTER_IDLE);
    assert_int_equal(fr.frames, 0);
    assert_int_equal(fr.slot, -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chain_indicator),
        cmocka_unit_test(test_frames_and_scaling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
