/* bench_combat: the combat simulation on one core. Whole bot matches (two
 * stock scripts, the stock attacks in both loadouts, the default rules), the
 * same inputs replayed without the bots, re-verifying a replay, and the state
 * hash every tick pays for, each beside its peer: one arm's forward
 * kinematics and blade sweep (the unit of work in a sub-step), a bare copy of
 * the state's bytes. */
#include "bench.h"

#include "io/attack.h"
#include "sim/botmatch.h"
#include "base/mem.h"
#include "sim/replay.h"
#include "io/script_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef FIGHT_DATA_DIR
#define FIGHT_DATA_DIR "data"
#endif

typedef struct CombatData {
    Rig rig;
    Loadout loadout[2];
    MatchSetup setup;
    ScriptProgram bot[2];
    Replay replay;
} CombatData;

static int combat_load(CombatData *d, const char *bot0, const char *bot1)
{
    Err e;
    if (rig_load_builtin(&d->rig, &e))
        return -1;
    static const char *const files[4] = {"overhead_cleave", "horizontal_slash", "thrust",
                                         "rising_cut"};
    Loadout *lo = d->loadout;
    memset(d->loadout, 0, sizeof d->loadout);
    for (int f = 0; f < 2; f++) {
        lo[f].count = 4;
        for (int i = 0; i < 4; i++) {
            char path[512];
            snprintf(path, sizeof path, "%s/attacks/%s.json", FIGHT_DATA_DIR, files[(i + f) % 4]);
            if (attack_load_file(&d->rig, path, &lo[f].attack[i], &e)) {
                fprintf(stderr, "fight-bench: %s\n", e.msg);
                return -1;
            }
        }
    }
    const char *names[2] = {bot0, bot1};
    for (int f = 0; f < 2; f++) {
        char path[512];
        snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, names[f]);
        if (script_load_file(path, &d->bot[f], &e)) {
            fprintf(stderr, "fight-bench: %s\n", e.msg);
            return -1;
        }
    }
    return 0;
}

static int combat_setup(CombatData *d, uint64_t seed, int quick)
{
    Err e;
    MatchOptions o = {0, quick ? 5 * RULES_TICK_HZ : 0, 0, seed};
    if (match_setup(&d->setup, &d->rig, d->loadout, &o, &e)) {
        fprintf(stderr, "fight-bench: %s\n", e.msg);
        return -1;
    }
    return 0;
}

static void bench_combat(Bench *b)
{
    static CombatData d;
    if (combat_load(&d, "random", "counter"))
        return;
    /* The longest of a few seeded matches: a long fight, not a quick KO. */
    const ScriptProgram *pair[2] = {&d.bot[0], &d.bot[1]};
    MatchState st;
    uint64_t best_seed = 1;
    uint32_t best = 0;
    for (uint64_t seed = 1; seed <= (b->quick ? 1u : 24u); seed++) {
        if (combat_setup(&d, seed, b->quick))
            return;
        uint32_t n = botmatch_play(&d.setup, pair, &st, NULL, NULL);
        if (n > best) {
            best = n;
            best_seed = seed;
        }
    }
    combat_setup(&d, best_seed, b->quick);
    int runs = b->quick ? 1 : b->runs;
    double t_bots[1000], t_inputs[1000], t_verify[1000];
    uint32_t ticks = 0;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        ticks = botmatch_play(&d.setup, pair, &st, &d.replay, NULL);
        t_bots[r] = bench_now_ns() - t0;
        /* The same inputs, no bots: what a server or a replay viewer pays. */
        MatchState again;
        t0 = bench_now_ns();
        match_start(&d.setup, &again);
        for (uint32_t t = 0; t < d.replay.ticks; t++)
            match_step(&d.setup, &again, d.replay.input[t], NULL);
        t_inputs[r] = bench_now_ns() - t0;
        bench_consume(&again, sizeof again);
        Err e;
        t0 = bench_now_ns();
        int rc = replay_verify(&d.replay, &d.rig, NULL, &e);
        t_verify[r] = bench_now_ns() - t0;
        if (rc) {
            fprintf(stderr, "fight-bench: %s\n", e.msg);
            return;
        }
    }
    int active = 0;
    {
        MatchState s2;
        match_start(&d.setup, &s2);
        for (uint32_t t = 0; t < d.replay.ticks; t++) {
            match_step(&d.setup, &s2, d.replay.input[t], NULL);
            active +=
                s2.fighter[0].state == FIGHTER_ACTIVE || s2.fighter[1].state == FIGHTER_ACTIVE;
        }
    }
    double bots = bench_median(t_bots, runs), inputs = bench_median(t_inputs, runs),
           verify = bench_median(t_verify, runs);
    bench_note(b,
               "random vs counter, the stock attacks in both loadouts, %u ticks (%.1f s of "
               "play, seed %llu), a blade active in %.0f%% of them",
               (unsigned)ticks, (double)ticks / RULES_TICK_HZ, (unsigned long long)best_seed,
               100.0 * active / (ticks ? ticks : 1));
    bench_add(b, "combat_ticks_per_s", ticks / (bots * 1e-9), "tick/s",
              "match_step with both bots deciding every tick, one core");
    bench_add(b, "combat_inputs_ticks_per_s", ticks / (inputs * 1e-9), "tick/s",
              "the same inputs replayed, no bots (a server's or a replay viewer's cost)");
    const double three_min = 3.0 * 60.0 * RULES_TICK_HZ;
    bench_add(b, "replay_verify_ms_3min", verify * 1e-6 * three_min / ticks, "ms",
              "replay_verify (re-simulate, every checkpoint), scaled to 3 minutes of ticks");
    bench_add(b, "replay_verify_ms", verify * 1e-6, "ms", "replay_verify of this match");

    /* One sub-step's unit of work: one arm posed (FK) and its blade's swept
     * quad against the five hurt capsules. */
    const MatchAttack *a = &d.setup.attack[0][0];
    Capsule hurt[HURT_COUNT];
    Mat4 opp = swing_opponent_body(RULES_STANDARD_DISTANCE_M);
    ArmRot rest;
    pose_to_rot(&d.rig.rest, &rest);
    rig_hurt_capsules(&d.rig, &opp, &rest, hurt);
    int steps = a->swing.ticks * RULES_SWING_SUBSTEPS, reps = b->quick ? 20 : 20000;
    double t_fk[1000];
    int contacts = 0;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int k = 0; k < reps; k++) {
            int n = k % steps;
            ArmRot p0, p1;
            swing_pose(&a->start, &a->end, a->attack.interp, &a->swing, n, &p0);
            swing_pose(&a->start, &a->end, a->attack.interp, &a->swing, n + 1, &p1);
            RigArm r0, r1;
            rig_arm(&d.rig, &p0, &r0);
            rig_arm(&d.rig, &p1, &r1);
            HitSweep sw;
            hit_sweep_init(&sw, r0.blade_base, r0.blade_tip, r1.blade_base, r1.blade_tip);
            for (int z = 0; z < HURT_COUNT; z++)
                contacts += hit_sweep_capsule(&sw, &hurt[z], NULL, NULL);
        }
        t_fk[r] = (bench_now_ns() - t0) / reps;
    }
    bench_consume(&contacts, sizeof contacts);
    bench_add(b, "fk_sweep_ns", bench_median(t_fk, runs), "ns",
              "peer: one blade's sub-step: two poses, their FK, the swept quad against 5 capsules");

    /* The hash every tick pays for, beside a bare copy of the state's bytes. */
    MatchState mid;
    match_start(&d.setup, &mid);
    for (uint32_t t = 0; t < d.replay.ticks / 2; t++)
        match_step(&d.setup, &mid, d.replay.input[t], NULL);
    int calls = b->quick ? 100 : 200000;
    double t_hash[1000], t_copy[1000], t_ser[1000];
    uint64_t h = 0;
    static MatchState copies[2];
    static uint8_t bytes[MATCH_STATE_BYTES];
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int k = 0; k < calls; k++) {
            mid.tick ^= (uint32_t)k & 1u;
            h ^= match_hash(&mid);
        }
        t_hash[r] = (bench_now_ns() - t0) / calls;
        t0 = bench_now_ns();
        for (int k = 0; k < calls; k++) {
            mid.tick ^= (uint32_t)k & 1u;
            memcpy(&copies[k & 1], &mid, sizeof mid);
            bench_consume(&copies[k & 1], 1);
        }
        t_copy[r] = (bench_now_ns() - t0) / calls;
        t0 = bench_now_ns();
        for (int k = 0; k < calls; k++) {
            mid.tick ^= (uint32_t)k & 1u;
            match_serialize(&mid, bytes);
            bench_consume(bytes, 1);
        }
        t_ser[r] = (bench_now_ns() - t0) / calls;
    }
    bench_consume(&h, sizeof h);
    char label[BENCH_LABEL_MAX];
    snprintf(label, sizeof label, "match_hash: FNV-1a over the state's %zu bytes, four lanes",
             (size_t)MATCH_STATE_BYTES);
    bench_add(b, "state_hash_ns", bench_median(t_hash, runs), "ns", label);
    bench_add(b, "state_copy_ns", bench_median(t_copy, runs), "ns",
              "peer: memcpy of the same bytes (what a rollback copy costs)");
    bench_add(b, "state_serialize_ns", bench_median(t_ser, runs), "ns",
              "match_serialize, its little-endian bytes for a snapshot");
}

const BenchGroup bench_group_combat = {
    "combat", "the combat simulation: bot matches, replays, the state hash", bench_combat};
