/* test_determinism: the same inputs give the same bits, every tick.
 *
 * 1,000 seeded bot matches (every pair of stock bots, loadouts and options
 * drawn from the seed; rounds shortened by the rules' own options, nothing
 * skipped): each is played twice with every tick's hash kept, recorded,
 * encoded, decoded, verified, and re-simulated from the decoded inputs, and
 * all three hash streams must agree at every tick. Every tenth match is also
 * copied mid-way (state and bots, as a rollback does) and resumed, and
 * resumed again from its serialised state (as a client does from a server's
 * snapshot): the same hashes from there on. The golden hashes (sim_golden)
 * pin the bits across builds; this pins them within one. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "sim/hash.h"
#include "base/mem.h"
#include "sim/replay.h"
#include "io/script_file.h"

#define MATCHES 1000
#define BOTS 5

typedef struct World {
    Rig rig;
    Attack attack[5];
    ScriptProgram bot[BOTS];
    MatchSetup setup;
    Replay replay, decoded;
    uint8_t blob[REPLAY_MAX_BYTES];
    uint64_t first[MATCH_MAX_TICKS], second[MATCH_MAX_TICKS], third[MATCH_MAX_TICKS];
} World;

static World *world_new(void)
{
    World *w = calloc(1, sizeof *w);
    assert_non_null(w);
    test_load_rig(&w->rig);
    static const char *const attacks[5] = {"overhead_cleave.json", "horizontal_slash.json",
                                           "thrust.json", "rising_cut.json", "mocap_jab.json"};
    for (int i = 0; i < 5; i++)
        test_load_stock(&w->rig, attacks[i], &w->attack[i]);
    static const char *const bots[BOTS] = {"aggressive", "defensive", "chain_heavy", "counter",
                                           "random"};
    for (int i = 0; i < BOTS; i++) {
        char path[512];
        Err e;
        snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, bots[i]);
        if (script_load_file(path, &w->bot[i], &e))
            fail_msg("%s", e.msg);
    }
    return w;
}

/* Match i's setup: loadouts of 1-4 stock attacks and short rounds from the
 * seed. */
static void world_setup(World *w, int i, const ScriptProgram **pair)
{
    uint64_t r = hash_mix((uint64_t)i);
    Loadout lo[2];
    memset(lo, 0, sizeof lo);
    for (int f = 0; f < 2; f++) {
        lo[f].count = 1 + (int)(r % 4);
        r /= 4;
        for (int k = 0; k < lo[f].count; k++) {
            lo[f].attack[k] = w->attack[r % 5];
            r /= 5;
        }
    }
    MatchOptions o = {1 + (int)(r % 2), (2 + (int)(r / 2 % 3)) * RULES_TICK_HZ,
                      40 + (int)(r / 6 % 61), (uint64_t)i * 7919u};
    Err e;
    if (match_setup(&w->setup, &w->rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    pair[0] = &w->bot[(i / BOTS) % BOTS];
    pair[1] = &w->bot[i % BOTS];
}

/* Plays from st (already some way in, bots as given) to the end, keeping
 * each tick's hash from index `from` on. */
static uint32_t resume(const World *w, const ScriptProgram **pair, MatchState *st, ScriptBot bot[2],
                       uint64_t *hashes, uint32_t from)
{
    uint32_t t = from;
    while (st->phase != MATCH_OVER) {
        uint8_t in[2] = {script_bot_tick(pair[0], &bot[0], &w->setup, st, 0),
                         script_bot_tick(pair[1], &bot[1], &w->setup, st, 1)};
        match_step(&w->setup, st, in, NULL);
        hashes[t++] = match_hash(st);
    }
    return t;
}

static void test_bot_matches(void **state)
{
    (void)state;
    World *w = world_new();
    long ticks_all = 0, hits = 0;
    int finished = 0;
    static uint8_t snap[MATCH_STATE_BYTES];
    for (int i = 0; i < MATCHES; i++) {
        const ScriptProgram *pair[2];
        world_setup(w, i, pair);
        MatchState a, b;
        uint32_t n = botmatch_play(&w->setup, pair, &a, &w->replay, w->first);
        uint32_t m = botmatch_play(&w->setup, pair, &b, NULL, w->second);
        assert_int_equal(n, m);
        if (memcmp(w->first, w->second, n * sizeof w->first[0]) != 0)
            fail_msg("match %d played twice differs", i);
        assert_memory_equal(&a, &b, sizeof a);
        finished += a.phase == MATCH_OVER;
        ticks_all += n;
        hits += a.fighter[0].hits + a.fighter[1].hits;
        /* Through the blob and back, verified, and re-simulated tick by tick. */
        size_t len;
        Err e;
        if (replay_encode(&w->replay, w->blob, sizeof w->blob, &len, &e) ||
            replay_decode(w->blob, len, &w->decoded, &e) ||
            replay_verify(&w->decoded, &w->rig, NULL, &e))
            fail_msg("match %d: %s", i, e.msg);
        MatchSetup again;
        assert_int_equal(replay_setup(&w->decoded, &w->rig, &again, &e), 0);
        MatchState c;
        match_start(&again, &c);
        for (uint32_t t = 0; t < w->decoded.ticks; t++) {
            match_step(&again, &c, w->decoded.input[t], NULL);
            w->third[t] = match_hash(&c);
        }
        if (memcmp(w->first, w->third, n * sizeof w->first[0]) != 0)
            fail_msg("match %d re-simulated from its replay differs", i);
        if (i % 10 != 0)
            continue;
        /* A rollback: state and bots copied a third of the way in. */
        uint32_t cut = n / 3;
        ScriptBot bot[2];
        for (int f = 0; f < 2; f++)
            script_bot_init(&bot[f], pair[f], botmatch_seed(w->setup.options.seed, f));
        MatchState st;
        match_start(&w->setup, &st);
        for (uint32_t t = 0; t < cut; t++) {
            uint8_t in[2] = {script_bot_tick(pair[0], &bot[0], &w->setup, &st, 0),
                             script_bot_tick(pair[1], &bot[1], &w->setup, &st, 1)};
            match_step(&w->setup, &st, in, NULL);
        }
        MatchState copy = st;
        ScriptBot copy_bot[2] = {bot[0], bot[1]};
        assert_int_equal(resume(w, pair, &copy, copy_bot, w->second, cut), n);
        if (memcmp(w->first + cut, w->second + cut, (n - cut) * sizeof w->first[0]) != 0)
            fail_msg("match %d resumed from a copy at tick %u differs", i, (unsigned)cut);
        /* And from the serialised state, as a snapshot. */
        match_serialize(&st, snap);
        MatchState from_snap;
        assert_int_equal(match_deserialize(&w->setup, snap, sizeof snap, &from_snap, &e), 0);
        assert_int_equal(resume(w, pair, &from_snap, bot, w->second, cut), n);
        if (memcmp(w->first + cut, w->second + cut, (n - cut) * sizeof w->first[0]) != 0)
            fail_msg("match %d resumed from its snapshot at tick %u differs", i, (unsigned)cut);
    }
    print_message("%d matches, %ld ticks each played three times, %d finished, %ld hits\n", MATCHES,
                  ticks_all, finished, hits);
    assert_int_equal(finished, MATCHES);
    assert_true(hits > MATCHES); /* they fought */
    free(w);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bot_matches),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
