/* test_rp_replay: the replay source. Seeking, scrubbing and stepping land on
 * the exact tick (the state's hash is the straight re-simulation's at every
 * tick, reached in any order); playback runs at the speeds it says and stops
 * at the end; the drawn fighters sit between the two ticks around the
 * position; the events reach the room's log in order, and again after a seek;
 * the hash check says "verified", names where a changed replay diverges, and
 * says so for a replay of other rules, which still plays; a bad blob is named
 * with its offset. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "base/mem.h"
#include "replay/rp_replay.h"

typedef struct Fixture {
    Rig rig;
    MatchSetup setup;
    Replay replay;
    uint8_t blob[REPLAY_MAX_BYTES];
    size_t len;
    uint64_t hash[MATCH_MAX_TICKS + 1];
    RpReplay rp;
} Fixture;

static Fixture *fx;

/* The stock aggressive script against the counter one, seed 7, best of
 * three rounds of 20 s: the match docs/replay.md describes (743 ticks, 1,026
 * bytes). */
static int setup(void **state)
{
    (void)state;
    fx = mem_calloc(1, sizeof *fx);
    assert_non_null(fx);
    test_load_rig(&fx->rig);
    Loadout lo[2];
    test_stock_loadout(&fx->rig, &lo[0], 0);
    test_stock_loadout(&fx->rig, &lo[1], 1);
    MatchOptions o = {2, 20 * RULES_TICK_HZ, 0, 7};
    Err e;
    if (match_setup(&fx->setup, &fx->rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    static ScriptProgram a, c;
    test_load_bot("aggressive", &a);
    test_load_bot("counter", &c);
    const ScriptProgram *bots[2] = {&a, &c};
    MatchState st;
    botmatch_play(&fx->setup, bots, &st, &fx->replay, NULL);
    if (replay_encode(&fx->replay, fx->blob, sizeof fx->blob, &fx->len, &e))
        fail_msg("%s", e.msg);
    match_start(&fx->setup, &st);
    fx->hash[0] = match_hash(&st);
    for (uint32_t t = 0; t < fx->replay.ticks; t++) {
        match_step(&fx->setup, &st, fx->replay.input[t], NULL);
        fx->hash[t + 1] = match_hash(&st);
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    mem_free(fx);
    return 0;
}

static void open_blob(const uint8_t *blob, size_t len)
{
    Err e;
    if (rp_open(&fx->rp, &fx->rig, blob, len, "test.replay", &e))
        fail_msg("%s", e.msg);
}

static void test_seek_and_step(void **state)
{
    (void)state;
    open_blob(fx->blob, fx->len);
    RpReplay *rp = &fx->rp;
    assert_int_equal(rp->check, RP_VERIFIED);
    assert_non_null(strstr(rp->check_msg, "verified"));
    assert_int_equal(rp->ticks, 743);
    assert_int_equal(fx->len, 1026);
    /* Every tick, backwards from the end, then in a scattered order. */
    for (int t = (int)rp->ticks; t >= 0; t--)
        assert_true(match_hash(rp_state_at(rp, (uint32_t)t)) == fx->hash[t]);
    TestRng rng;
    test_rng_seed(&rng, 42);
    for (int i = 0; i < 500; i++) {
        uint32_t t = (uint32_t)(test_rng_next(&rng) % (rp->ticks + 1));
        rp_seek(rp, (double)t + 0.25);
        assert_int_equal(rp_tick(rp), t);
        assert_true(match_hash(&rp->cur) == fx->hash[t]);
        if (t < rp->ticks)
            assert_true(match_hash(&rp->next) == fx->hash[t + 1]);
    }
    /* Stepping a frame either way, and the ends. */
    rp_seek(rp, 300.0);
    rp->playing = 1;
    rp_step(rp, 1);
    assert_false(rp->playing);
    assert_int_equal(rp_tick(rp), 301);
    assert_true(match_hash(&rp->cur) == fx->hash[301]);
    rp_step(rp, -1);
    rp_step(rp, -1);
    assert_int_equal(rp_tick(rp), 299);
    assert_true(match_hash(&rp->cur) == fx->hash[299]);
    rp_seek(rp, 0.0);
    rp_step(rp, -1);
    assert_int_equal(rp_tick(rp), 0);
    rp_seek(rp, 1e9);
    assert_int_equal(rp_tick(rp), rp->ticks);
    rp_step(rp, 1);
    assert_int_equal(rp_tick(rp), rp->ticks);
    assert_true(match_hash(&rp->cur) == fx->replay.final_hash);
    rp_seek(rp, -5.0);
    assert_int_equal(rp_tick(rp), 0);
    rp_close(rp);
}

static void test_playback(void **state)
{
    (void)state;
    open_blob(fx->blob, fx->len);
    RpReplay *rp = &fx->rp;
    FmSource *src = &rp->src;
    Err e;
    assert_string_equal(src->ops->kind, "replay");
    assert_int_equal(src->me, -1);
    assert_null(src->ops->rematch);
    double now = 5.0;
    src->ops->advance(src, now, 0, &e); /* the first call sets the clock */
    rp_play(rp, 1);
    for (int i = 1; i <= 60; i++) {
        now += 1.0 / 60.0;
        src->ops->advance(src, now, 0, &e);
    }
    assert_int_equal(rp_tick(rp), 60);
    /* 4x: four ticks a frame; 1/4x: a tick every four frames, drawn between. */
    rp_speed_step(rp, 2);
    assert_float_near(rp_speed_factor(rp->speed), 4.0, 0.0);
    rp_speed_step(rp, 5);
    assert_float_near(rp_speed_factor(rp->speed), 4.0, 0.0);
    for (int i = 0; i < 10; i++) {
        now += 1.0 / 60.0;
        src->ops->advance(src, now, 0, &e);
    }
    assert_int_equal(rp_tick(rp), 100);
    assert_true(match_hash(&rp->cur) == fx->hash[100]);
    rp_speed_step(rp, -10);
    assert_float_near(rp_speed_factor(rp->speed), 0.25, 0.0);
    now += 2.0 / 60.0;
    src->ops->advance(src, now, 0, &e);
    assert_int_equal(rp_tick(rp), 100);
    assert_float_near(rp->pos, 100.5, 1e-6);
    FmPresent pr;
    src->ops->present(src, now, &pr);
    /* Halfway between ticks 100 and 101: the arm halfway, the nearer state. */
    for (int f = 0; f < 2; f++) {
        Quat a = rp->cur.fighter[f].arm.q[ARM_UPPER], b = rp->next.fighter[f].arm.q[ARM_UPPER];
        Quat half = quat_slerp(a, b, 0.5f);
        assert_true(test_quat_diff(pr.fighter[f].arm.q[ARM_UPPER], half) < 1e-5f);
        float z = 0.5f * (float)(rp->cur.fighter[f].z_mm + rp->next.fighter[f].z_mm) * 0.001f;
        assert_float_near(pr.fighter[f].z_m, z, 1e-6);
    }
    /* Played to the end, it stops there; play again starts over. */
    rp_speed_step(rp, 10);
    for (int i = 0; i < 400; i++) {
        now += 1.0 / 60.0;
        src->ops->advance(src, now, 0, &e);
    }
    assert_int_equal(rp_tick(rp), rp->ticks);
    assert_false(rp->playing);
    rp_play(rp, 1);
    assert_int_equal(rp_tick(rp), 0);
    rp_close(rp);
}

static void test_events(void **state)
{
    (void)state;
    open_blob(fx->blob, fx->len);
    RpReplay *rp = &fx->rp;
    FmSource *src = &rp->src;
    Err e;
    assert_true(rp->event_count > 10);
    /* Played through at 4x: every event once, in order, each at its tick. */
    src->events.count = 0;
    double now = 0.0;
    src->ops->advance(src, now, 0, &e);
    rp_speed_step(rp, 10);
    rp_play(rp, 1);
    int seen = 0;
    while (rp->playing) {
        now += 1.0 / 60.0;
        src->ops->advance(src, now, 0, &e);
        for (int i = 0; i < src->events.count; i++, seen++) {
            assert_true(seen < rp->event_count);
            assert_int_equal(src->events.ev[i].tick, rp->event[seen].tick);
            assert_int_equal(src->events.ev[i].ev.kind, rp->event[seen].ev.kind);
        }
        src->events.count = 0;
    }
    assert_int_equal(seen, rp->event_count);
    /* The events are the simulation's: hits, a KO, the rounds and the end. */
    int kinds[MATCH_EV_MATCH_END + 1] = {0};
    for (int i = 0; i < rp->event_count; i++)
        kinds[rp->event[i].ev.kind]++;
    assert_true(kinds[MATCH_EV_HIT] > 0);
    assert_int_equal(kinds[MATCH_EV_MATCH_END], 1);
    assert_int_equal(kinds[MATCH_EV_ROUND_END], fx->replay.round_count);
    /* A seek: the log starts again, with the last events up to there. */
    src->events.reset = 0;
    rp_seek(rp, 400.0);
    assert_true(src->events.reset);
    assert_true(src->events.count > 0 && src->events.count <= FM_EVENTS_MAX);
    for (int i = 0; i < src->events.count; i++)
        assert_true(src->events.ev[i].tick <= 400);
    rp_close(rp);
}

static void test_hash_check(void **state)
{
    (void)state;
    Err e;
    static Replay r;
    static uint8_t blob[REPLAY_MAX_BYTES];
    size_t len;
    /* An input changed at tick 287 (docs/replay.md's example): it plays,
     * and says where it went wrong. */
    r = fx->replay;
    r.input[287][0] ^= 0x01;
    if (replay_encode(&r, blob, sizeof blob, &len, &e))
        fail_msg("%s", e.msg);
    open_blob(blob, len);
    RpReplay *rp = &fx->rp;
    assert_int_equal(rp->check, RP_DIVERGED);
    assert_non_null(strstr(rp->check_msg, "the checkpoint at tick 300 differs"));
    assert_non_null(strstr(rp->check_msg, "the last agreement is at tick 240"));
    uint32_t at;
    int agrees;
    assert_int_equal(rp_checkpoint_before(rp, 299, &at, &agrees), 3);
    assert_int_equal(at, 240);
    assert_true(agrees);
    assert_int_equal(rp_checkpoint_before(rp, 310, &at, &agrees), 4);
    assert_int_equal(at, 300);
    assert_false(agrees);
    assert_int_equal(rp_checkpoint_before(rp, 59, &at, &agrees), -1);
    rp_close(rp);

    /* Recorded under other rules: said by name, played as this build would. */
    r = fx->replay;
    r.sim_version = RULES_SIM_VERSION + 1;
    if (replay_encode(&r, blob, sizeof blob, &len, &e))
        fail_msg("%s", e.msg);
    open_blob(blob, len);
    assert_int_equal(rp->check, RP_OTHER_RULES);
    char want[128];
    snprintf(want, sizeof want, "recorded under simulation version %d", RULES_SIM_VERSION + 1);
    assert_non_null(strstr(rp->check_msg, want));
    assert_non_null(strstr(rp->check_msg, "as this build simulates its inputs"));
    assert_true(match_hash(rp_state_at(rp, 100)) != 0);
    rp_close(rp);

    /* Not a replay at all, or cut short: named with the offset. */
    assert_int_equal(rp_open(rp, &fx->rig, fx->blob, 10, "cut.replay", &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "cut.replay: replay: offset"));
    static const uint8_t junk[8] = {'J', 'U', 'N', 'K', 0, 0, 0, 0};
    assert_true(rp_open(rp, &fx->rig, junk, sizeof junk, "junk.replay", &e) < 0);
    assert_non_null(strstr(e.msg, "junk.replay: replay: offset 0: not a replay"));
    assert_true(rp_open_file(rp, &fx->rig, "/nonexistent/x.replay", &e) == ERR_IO);
    assert_non_null(strstr(e.msg, "/nonexistent/x.replay"));
    /* A file of the right bytes opens. */
    char path[512];
    test_tmp_path(path, sizeof path, "rp_test.replay");
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(fx->blob, 1, fx->len, f), fx->len);
    fclose(f);
    if (rp_open_file(rp, &fx->rig, path, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(rp->check, RP_VERIFIED);
    rp_close(rp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seek_and_step),
        cmocka_unit_test(test_playback),
        cmocka_unit_test(test_events),
        cmocka_unit_test(test_hash_check),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
