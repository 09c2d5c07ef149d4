/* botmatch: two bot scripts fight a whole match, offline.
 *
 * The loop a server runs for a bot-against-bot match, without the network:
 * each tick both bots read the state, then match_step takes both bytes. Used
 * by the golden hashes (fight-anim golden), the determinism tests, the
 * benchmarks and the balance tool, and by anyone who wants to try a script
 * against another without a server.
 */
#ifndef FIGHT_BOTMATCH_H
#define FIGHT_BOTMATCH_H

#include "sim/match.h"
#include "sim/replay.h"
#include "sim/script.h"
#include "sim/sim_fp.h"

#include <stdint.h>

/* The seed of fighter f's bot in a match seeded with match_seed (both bots
 * draw from their own stream, so one's choices never shift the other's). */
uint64_t botmatch_seed(uint64_t match_seed, int fighter);

/* Plays the match setup describes from match_start until it is over: fighter
 * f is run by bot[f], seeded with botmatch_seed(setup->options.seed, f). st
 * gets the last state. replay (may be NULL) records the match (replay_begin,
 * replay_record, replay_end); hashes (may be NULL, else room for
 * MATCH_MAX_TICKS) gets match_hash after every tick. Returns the ticks played. */
uint32_t botmatch_play(const MatchSetup *setup, const ScriptProgram *const bot[MATCH_FIGHTERS],
                       MatchState *st, Replay *replay, uint64_t *hashes);

#endif
