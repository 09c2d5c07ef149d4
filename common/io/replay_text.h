/* replay_text: a replay and its re-simulation, told to a person. fightd
 * replay and fight-bot verify print a match this way, so the two read alike:
 *
 *   match 12: alice vs bot:counter, 1432 ticks (23.9 s), simulation version 2
 *     round 1: alice by KO at tick 612 (health 34 to 0)
 *     round 2: bot:counter on time at tick 4301 (health 12 to 40)
 *     alice wins 2-1 (finished)
 *     final hash 0123456789abcdef: verified
 *
 * The rounds and the result are the re-simulation's when it ran (the
 * recorded ones otherwise); the last line says how it compares (verified, or
 * the mismatch, or why it could not run: other rules, or a malformed replay,
 * INVALID). Nothing here allocates.
 */
#ifndef FIGHT_REPLAY_TEXT_H
#define FIGHT_REPLAY_TEXT_H

#include "sim/replay.h"

#include <stdio.h>

/* Prints label ("match 12", a file name), the fighters (names may be NULL:
 * "fighter 0", "fighter 1"), the rounds, the result and the verdict of rc
 * (replay_verify's return, with its message in why). */
void replay_print(FILE *out, const char *label, const Replay *r, const ReplayCheck *check, int rc,
                  const char *why, const char *const names[MATCH_FIGHTERS]);

/* The verdict of replay_verify's return: "verified", "MISMATCH", "not
 * re-simulated" (other rules), "INVALID" (a malformed replay) or, for any
 * other failure (one that kept it from being checked), "not verified". */
const char *replay_verdict(int rc);

/* "alice wins 2-1" / "a draw, 1-1" for a winner and the rounds won. */
void replay_result_text(int winner, const int rounds_won[MATCH_FIGHTERS],
                        const char *const names[MATCH_FIGHTERS], char *out, size_t cap);

#endif
