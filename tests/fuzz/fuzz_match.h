/* fuzz_match: the match the state harness and its seeder share: the stock
 * cleave and thrust against each other under short rounds. */
#ifndef FIGHT_FUZZ_MATCH_H
#define FIGHT_FUZZ_MATCH_H

#include "io/attack.h"
#include "sim/match.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline const MatchSetup *fuzz_match_setup(void)
{
    static MatchSetup setup;
    static int ready;
    if (!ready) {
        static Rig rig;
        Err e;
        Loadout lo[2];
        memset(lo, 0, sizeof lo);
        const char *files[2] = {"overhead_cleave", "thrust"};
        if (rig_load_builtin(&rig, &e))
            abort();
        for (int f = 0; f < 2; f++) {
            char path[1024];
            snprintf(path, sizeof path, "%s/attacks/%s.json", FIGHT_DATA_DIR, files[f]);
            lo[f].count = 1;
            if (attack_load_file(&rig, path, &lo[f].attack[0], &e))
                abort();
        }
        MatchOptions o = {2, 3 * RULES_TICK_HZ, 40, 1};
        if (match_setup(&setup, &rig, lo, &o, &e))
            abort();
        ready = 1;
    }
    return &setup;
}

#endif
