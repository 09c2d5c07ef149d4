/* fuzz_replay_seeds: writes replays of a few stock bot matches into the
 * folder given, the seed corpus of fuzz_replay: one finished match, a
 * forfeit cut short, and an empty one. */
#include "io/attack.h"
#include "sim/botmatch.h"
#include "base/mem.h"
#include "io/rig_file.h"
#include "io/script_file.h"

#include <stdio.h>
#include <string.h>

static int write_seed(const char *dir, const char *name, const Replay *r)
{
    static uint8_t buf[REPLAY_MAX_BYTES];
    size_t len;
    Err e;
    if (replay_encode(r, buf, sizeof buf, &len, &e)) {
        fprintf(stderr, "fuzz_replay_seeds: %s\n", e.msg);
        return 1;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) {
        fprintf(stderr, "fuzz_replay_seeds: cannot write %s\n", path);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_replay_seeds FOLDER\n");
        return 2;
    }
    const char *data = FIGHT_DATA_DIR;
    mem_init();
    static Rig rig;
    static Loadout lo[2];
    static ScriptProgram bots[2];
    static MatchSetup setup;
    static Replay r;
    Err e;
    if (rig_load_builtin(&rig, &e))
        return 1;
    const char *attacks[2] = {"overhead_cleave", "thrust"};
    const char *names[2] = {"aggressive", "counter"};
    for (int f = 0; f < 2; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/attacks/%s.json", data, attacks[f]);
        lo[f].count = 1;
        if (attack_load_file(&rig, path, &lo[f].attack[0], &e)) {
            fprintf(stderr, "fuzz_replay_seeds: %s\n", e.msg);
            return 1;
        }
        snprintf(path, sizeof path, "%s/bots/%s.bot", data, names[f]);
        if (script_load_file(path, &bots[f], &e)) {
            fprintf(stderr, "fuzz_replay_seeds: %s\n", e.msg);
            return 1;
        }
    }
    MatchOptions o = {1, 4 * RULES_TICK_HZ, 30, 9};
    if (match_setup(&setup, &rig, lo, &o, &e))
        return 1;
    const ScriptProgram *pair[2] = {&bots[0], &bots[1]};
    MatchState st;
    botmatch_play(&setup, pair, &st, &r, NULL);
    if (write_seed(argv[1], "finished", &r))
        return 1;
    r.ticks = 100;
    r.checkpoint_count = 1;
    r.round_count = 0;
    r.outcome = REPLAY_FORFEIT;
    r.winner = 1;
    if (write_seed(argv[1], "forfeit", &r))
        return 1;
    replay_begin(&r, &setup);
    match_start(&setup, &st);
    replay_end(&r, &st, REPLAY_UNFINISHED, -1);
    if (write_seed(argv[1], "empty", &r))
        return 1;
    printf("3 seeds in %s\n", argv[1]);
    return 0;
}
