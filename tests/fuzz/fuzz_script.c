/* fuzz_script: libFuzzer harness for the bot script compiler. Any bytes
 * must compile or fail with "fuzz.bot:LINE: ..."; whatever compiles must run
 * (as fighter 0 against the aggressive stock script's moves: a fixed input
 * pattern) for a few hundred ticks of a real match without tripping the
 * sanitizers, giving only defined input bits. */
#include "sim/input.h"
#include "sim/match.h"
#include "io/rig_file.h"
#include "sim/script.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ScriptProgram prog;
    static MatchSetup setup;
    static int ready;
    Err e;
    if (!ready) {
        static Rig rig;
        Loadout lo[2];
        memset(lo, 0, sizeof lo);
        if (rig_load_builtin(&rig, &e))
            abort();
        for (int f = 0; f < 2; f++) {
            lo[f].count = 3;
            for (int i = 0; i < 3; i++) {
                Attack *a = &lo[f].attack[i];
                snprintf(a->name, sizeof a->name, "Fuzz %d", i);
                a->interp = (Interp)(i & 1);
                a->start = rig.rest;
                a->end = rig.guard;
                a->end.deg[ARM_UPPER].x = (float)(30 * i);
            }
        }
        MatchOptions o = {1, RULES_ROUND_MIN_TICKS * 3, 20, 1};
        if (match_setup(&setup, &rig, lo, &o, &e))
            abort();
        ready = 1;
    }
    e.msg[0] = '\0';
    if (script_compile((const char *)data, size, "fuzz.bot", &prog, &e) != 0) {
        if (strncmp(e.msg, "fuzz.bot", 8) != 0)
            abort();
        return 0;
    }
    ScriptBot bot;
    script_bot_init(&bot, &prog, size);
    MatchState st;
    match_start(&setup, &st);
    for (int t = 0; t < 300 && st.phase != MATCH_OVER; t++) {
        uint8_t in[2] = {script_bot_tick(&prog, &bot, &setup, &st, 0),
                         (uint8_t)(t % 37 == 0 ? INPUT_SLOT1 : (t % 50 < 20 ? INPUT_GUARD : 0))};
        if (in[0] & ~INPUT_ALL)
            abort();
        match_step(&setup, &st, in, NULL);
    }
    return 0;
}
