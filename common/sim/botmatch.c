/* botmatch: two scripts fight a match offline (see botmatch.h). */
#include "sim/botmatch.h"

#include "sim/hash.h"

uint64_t botmatch_seed(uint64_t match_seed, int fighter)
{
    uint64_t lane = (uint64_t)(uint32_t)fighter + 1u;
    return hash_mix(match_seed ^ (0x9E3779B97F4A7C15ull * lane));
}

uint32_t botmatch_play(const MatchSetup *setup, const ScriptProgram *const bot[MATCH_FIGHTERS],
                       MatchState *st, Replay *replay, uint64_t *hashes)
{
    ScriptBot run[MATCH_FIGHTERS];
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        script_bot_init(&run[f], bot[f], botmatch_seed(setup->options.seed, f));
    match_start(setup, st);
    if (replay)
        replay_begin(replay, setup);
    uint32_t ticks = 0;
    while (st->phase != MATCH_OVER && ticks < MATCH_MAX_TICKS) {
        uint8_t input[MATCH_FIGHTERS];
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            input[f] = script_bot_tick(bot[f], &run[f], setup, st, f);
        match_step(setup, st, input, NULL);
        if (replay)
            replay_record(replay, input, st);
        if (hashes)
            hashes[ticks] = match_hash(st);
        ticks++;
    }
    if (replay)
        replay_end(replay, st, REPLAY_FINISHED, st->winner);
    return ticks;
}
