/* test_fm_local: the practice source. Ticks come at 60 a second of the
 * room's clock whatever the frame rate; a stall is caught up a little and
 * then slips; a pause stops the clock; the fighters are drawn between the
 * last two ticks; taps and holds reach the simulation as the player gave
 * them; the replay it records verifies and re-simulates to the same match;
 * with an autopilot on both sides it is botmatch_play to the bit; a rematch
 * starts over with another seed. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "fight/fm_local.h"
#include "sim/input.h"
#include "base/mem.h"

typedef struct Fixture {
    Rig rig;
    ScriptProgram bot[2];
    FmLocal m;
} Fixture;

static Fixture *fx;

static int setup(void **state)
{
    (void)state;
    fx = mem_calloc(1, sizeof *fx);
    assert_non_null(fx);
    test_load_rig(&fx->rig);
    test_load_bot("counter", &fx->bot[0]);
    test_load_bot("aggressive", &fx->bot[1]);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    mem_free(fx);
    return 0;
}

static void open_match(int me, const ScriptProgram *pilot, uint64_t seed)
{
    FmLocalDesc d;
    memset(&d, 0, sizeof d);
    d.rig = &fx->rig;
    test_stock_loadout(&fx->rig, &d.loadout[0], 0);
    test_stock_loadout(&fx->rig, &d.loadout[1], 2);
    d.options.seed = seed;
    d.me = me;
    d.bot = &fx->bot[0];
    d.bot_name = "counter";
    d.autopilot = pilot;
    Err e;
    if (fm_local_open(&fx->m, &d, 10.0, &e))
        fail_msg("%s", e.msg);
}

static void test_clock(void **state)
{
    (void)state;
    open_match(0, NULL, 1);
    FmSource *src = &fx->m.src;
    Err e;
    assert_string_equal(src->ops->kind, "practice");
    assert_string_equal(src->name[1], "bot: counter");
    FmLink link;
    src->ops->link(src, &link);
    assert_false(link.online);
    /* 60 frames of 1/60 s: one tick each. */
    double now = 10.0;
    for (int i = 1; i <= 60; i++) {
        now += 1.0 / 60.0;
        assert_int_equal(src->ops->advance(src, now, 0, &e), 1);
        assert_int_equal((int)fx->m.st.tick, i);
    }
    /* 144 frames a second: ticks where they are due, none twice. */
    int ticks = 0;
    for (int i = 0; i < 144; i++) {
        now += 1.0 / 144.0;
        ticks += src->ops->advance(src, now, 0, &e);
    }
    assert_int_equal(ticks, 60);
    assert_int_equal((int)fx->m.st.tick, 120);
    /* A two-second stall: caught up by at most FM_LOCAL_MAX_CATCHUP, then on
     * from there. */
    now += 2.0;
    assert_int_equal(src->ops->advance(src, now, 0, &e), FM_LOCAL_MAX_CATCHUP);
    now += 1.0 / 60.0;
    assert_int_equal(src->ops->advance(src, now, 0, &e), 1);
    /* Paused: nothing moves, and the clock resumes where it stopped. */
    uint32_t at = fx->m.st.tick;
    src->ops->pause(src, now, 1);
    for (int i = 0; i < 30; i++) {
        now += 1.0 / 60.0;
        assert_int_equal(src->ops->advance(src, now, 0, &e), 0);
    }
    src->ops->pause(src, now, 0);
    now += 1.0 / 60.0;
    assert_int_equal(src->ops->advance(src, now, 0, &e), 1);
    assert_int_equal(fx->m.st.tick, at + 1);

    /* Drawn one tick behind, between the last two: half a tick on, halfway. */
    FmPresent pr;
    const MatchState *newest = fm_timeline_newest(&fx->m.timeline);
    assert_non_null(newest);
    src->ops->present(src, now + 0.5 / 60.0, &pr);
    assert_int_equal(pr.state.tick, newest->tick);
    src->ops->present(src, now, &pr);
    assert_int_equal(pr.state.tick, newest->tick - 1);
    fm_local_close(&fx->m);
}

/* A player holding forward to the bot, then tapping slot 1 every so often
 * (a press and release between two ticks) and guarding a while: the input
 * bytes the simulation got are those. */
static uint8_t player_input(uint32_t tick, const MatchState *st)
{
    if (match_distance_mm(st) > 1300)
        return INPUT_FORWARD;
    if (tick % 50 < 12)
        return INPUT_GUARD;
    return tick % 50 == 20 ? INPUT_SLOT1 : 0;
}

static void test_a_whole_match(void **state)
{
    (void)state;
    open_match(0, NULL, 3);
    FmSource *src = &fx->m.src;
    Err e;
    double now = 10.0;
    static uint8_t given[MATCH_MAX_TICKS];
    int events = 0, hits = 0;
    while (fx->m.st.phase != MATCH_OVER) {
        assert_true(fx->m.st.tick < MATCH_MAX_TICKS);
        uint8_t in = player_input(fx->m.st.tick, &fx->m.st);
        given[fx->m.st.tick] = in;
        now += 1.0 / 60.0;
        assert_int_equal(src->ops->advance(src, now, in, &e), 1);
        for (int i = 0; i < src->events.count; i++) {
            events++;
            hits += src->events.ev[i].ev.kind == MATCH_EV_HIT;
            assert_int_equal(src->events.ev[i].tick, fx->m.st.tick);
        }
        src->events.count = 0;
    }
    assert_true(events > 0);
    assert_true(hits > 0);
    /* Its replay: the player's bytes as given, verified, and the same end. */
    static uint8_t blob[REPLAY_MAX_BYTES];
    size_t len;
    if (fm_local_replay_blob(&fx->m, blob, sizeof blob, &len, &e))
        fail_msg("%s", e.msg);
    static Replay r;
    if (replay_decode(blob, len, &r, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(r.ticks, fx->m.st.tick);
    for (uint32_t t = 0; t < r.ticks; t++)
        assert_int_equal(r.input[t][0], given[t]);
    ReplayCheck check;
    if (replay_verify(&r, &fx->rig, &check, &e))
        fail_msg("%s", e.msg);
    assert_true(check.hash == match_hash(&fx->m.st));
    assert_int_equal(r.outcome, REPLAY_FINISHED);
    assert_int_equal(r.winner, fx->m.st.winner);
    /* Nothing more happens once it is over. */
    assert_int_equal(src->ops->advance(src, now + 1.0, INPUT_SLOT1, &e), 0);

    /* A rematch: from the start, another seed, the log starts again. */
    uint64_t seed = fx->m.setup.options.seed;
    src->events.reset = 0;
    if (src->ops->rematch(src, now, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(fx->m.st.tick, 0);
    assert_int_equal(fx->m.st.phase, MATCH_FIGHT);
    assert_true(fx->m.setup.options.seed != seed);
    assert_true(src->events.reset);
    assert_int_equal(src->ops->advance(src, now + 1.0 / 60.0, 0, &e), 1);
    /* Saved before the end: an unfinished replay that still verifies. */
    if (fm_local_replay_blob(&fx->m, blob, sizeof blob, &len, &e))
        fail_msg("%s", e.msg);
    if (replay_decode(blob, len, &r, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(r.outcome, REPLAY_UNFINISHED);
    assert_int_equal(r.ticks, 1);
    if (replay_verify(&r, &fx->rig, &check, &e))
        fail_msg("%s", e.msg);
    fm_local_close(&fx->m);
}

/* The player's fighter under an autopilot is a bot match: botmatch_play's
 * bits, as fighter 0 and as fighter 1. */
static void test_autopilot_is_a_bot_match(void **state)
{
    (void)state;
    for (int me = 0; me < 2; me++) {
        open_match(me, &fx->bot[1], 5);
        FmSource *src = &fx->m.src;
        Err e;
        double now = 10.0;
        while (fx->m.st.phase != MATCH_OVER) {
            now += 1.0 / 30.0; /* 30 frames a second: two ticks each */
            assert_true(src->ops->advance(src, now, INPUT_SLOT1, &e) >= 0);
            assert_true(fx->m.st.tick < MATCH_MAX_TICKS);
        }
        const ScriptProgram *bots[2];
        bots[me] = &fx->bot[1];
        bots[1 - me] = &fx->bot[0];
        static MatchState st;
        uint32_t ticks = botmatch_play(&fx->m.setup, bots, &st, NULL, NULL);
        assert_int_equal(ticks, fx->m.st.tick);
        assert_true(match_hash(&st) == match_hash(&fx->m.st));
        assert_string_equal(src->name[me], "you (autopilot)");
        fm_local_close(&fx->m);
    }
}

static void test_bad_loadout(void **state)
{
    (void)state;
    FmLocalDesc d;
    memset(&d, 0, sizeof d);
    d.rig = &fx->rig;
    test_stock_loadout(&fx->rig, &d.loadout[0], 0);
    test_stock_loadout(&fx->rig, &d.loadout[1], 0);
    d.loadout[0].attack[2].start.deg[ARM_LOWER].x = -10.0f;
    d.bot = &fx->bot[0];
    Err e;
    assert_int_equal(fm_local_open(&fx->m, &d, 0.0, &e), ERR_RANGE);
    assert_non_null(strstr(e.msg, "practice: fighter 0 slot 3"));
    assert_non_null(strstr(e.msg, "lower_arm.x"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock),
        cmocka_unit_test(test_a_whole_match),
        cmocka_unit_test(test_autopilot_is_a_bot_match),
        cmocka_unit_test(test_bad_loadout),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
