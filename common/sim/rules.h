/* rules: every tuning constant of the game in one place.
 *
 * The combat simulation (match.h) and an attack's stats (attack_stats.h, the
 * same combat against a standing dummy) follow the rules below; the joints'
 * lengths, limits, top speeds and accelerations, the hurt capsules and the
 * rest and guard poses are the rig's (data/rig/arm.json). docs/combat.md ("How
 * combat works") explains each rule with the tools' real output.
 *
 * Changing a value here changes the simulation: bump RULES_SIM_VERSION, so
 * that replays recorded under the old rules say so by name, and regenerate
 * the golden hashes (docs/combat.md, "Determinism and golden hashes").
 */
#ifndef FIGHT_RULES_H
#define FIGHT_RULES_H

#include "sim/sim_fp.h"

/* Version of the simulation rules, recorded in every replay. 1: stats only
 * (linear swings); 2: the fight (accelerating joints, energy damage, swept
 * blade area, matches). */
#define RULES_SIM_VERSION 2

/* ---- Time ---- */

/* The fixed simulation rate. */
#define RULES_TICK_HZ 60

/* Each tick's motion is sampled this many times: the blade sweeps the area
 * between two samples, and tip speeds are measured between them. */
#define RULES_SWING_SUBSTEPS 8

/* ---- Swings: how the arm moves ----
 *
 * A swing's parameter s (pose_blend's blend, 0 at the first pose, 1 at the
 * second) runs as fast as the busiest joint allows: every joint travels its
 * angle times s, so ds/dt and d2s/dt2 are held so that no joint passes its top
 * speed or its acceleration (the rig's, per bone). An attack's active window
 * (a strike) starts from rest and only accelerates: its tip is fastest at the
 * end, and a long swing builds more speed. Every other motion (the startup to
 * the start pose, the guard, the return to rest) accelerates, cruises and
 * brakes to a stop. A motion lasts its time rounded up to whole ticks, held
 * within the bounds below; a motion that comes out shorter than its bound is
 * slowed to fill it, never sped up past the joints' limits. */

/* Active window: the strike from the start pose to the end pose. */
#define RULES_ACTIVE_MIN_TICKS 4
#define RULES_ACTIVE_MAX_TICKS 40

/* Startup: the arm from wherever it is (rest, guard, or mid-recovery in a
 * chain) to the attack's start pose. */
#define RULES_STARTUP_MIN_TICKS 3
#define RULES_STARTUP_MAX_TICKS 30

/* Recovery after the active window grows with the swing: base + active *
 * per_active, rounded to nearest, capped. The arm returns towards rest
 * meanwhile; a chain cancels it. */
#define RULES_RECOVERY_BASE_TICKS 6
#define RULES_RECOVERY_PER_ACTIVE 0.75f
#define RULES_RECOVERY_MAX_TICKS 36

/* Any other motion (to the guard pose, back to rest) is held within this. */
#define RULES_MOVE_MAX_TICKS 60

/* ---- Damage ---- */

/* A hit deals the blade's energy at the contact: the speed of the point of the
 * blade that touched (not the tip), squared, times this, rounded to nearest,
 * then held within [MIN, MAX]. A contact before the blade has travelled is
 * slow and so deals little. */
#define RULES_DAMAGE_PER_MPS2 0.03f
#define RULES_DAMAGE_MIN 1
#define RULES_DAMAGE_MAX 40

/* A hit on a fighter whose guard is up (in guard, the arm at the guard pose)
 * deals this percentage of its damage, rounded down, at least RULES_DAMAGE_MIN. */
#define RULES_GUARD_DAMAGE_PCT 25

/* ---- Chains ---- */

/* A chain is at most this many attacks (the first and its links). */
#define RULES_CHAIN_MAX 4

/* A slot pressed in the last RULES_CHAIN_WINDOW_TICKS ticks of an active
 * window links into that attack as soon as the window ends (no recovery); a
 * slot pressed during recovery links at once. Either way the link's startup
 * runs from the pose the arm is in, so an end pose that flows into the next
 * start pose links fast. Earlier presses are ignored. */
#define RULES_CHAIN_WINDOW_TICKS 6

/* Link k of a chain (0 for the first attack) deals 100 - k * STEP percent of
 * its damage, rounded down (100, 85, 70, 55 for four). */
#define RULES_CHAIN_DAMAGE_STEP_PCT 15

/* ---- What a contact does ---- */

/* A hit staggers the fighter hit (its attack, if any, stops). */
#define RULES_HIT_STAGGER_TICKS 20

/* A swing that meets a guarding blade before any hurt capsule is parried:
 * the attacker staggers this long, and the defender keeps its guard. */
#define RULES_PARRY_STAGGER_TICKS 36

/* Two active blades that cross clash: both swings stop and both fighters
 * stagger this long. */
#define RULES_CLASH_STAGGER_TICKS 14

/* The blade's half thickness for blade-on-blade contacts (parry, clash). */
#define RULES_BLADE_RADIUS_M 0.025f

/* ---- The line ---- */

/* Distance between the two fighters' origins (floor, body centre) at the start
 * of a round, and the range steps keep it within. Millimetres: positions are
 * whole millimetres, so stepping is exact. */
#define RULES_STANDARD_DISTANCE_MM 1300
#define RULES_MIN_DISTANCE_MM 900
#define RULES_MAX_DISTANCE_MM 3000

/* Step speed per tick while idle (1.5 m/s), and while guarding (0.6 m/s).
 * A fighter steps only when idle or guarding. */
#define RULES_STEP_MM 25
#define RULES_GUARD_STEP_MM 10

/* The standard distance in metres, for the stats' dummy. */
#define RULES_STANDARD_DISTANCE_M (RULES_STANDARD_DISTANCE_MM * 0.001f)

/* ---- Rounds ---- */

/* Health at the start of each round; a fighter at 0 is knocked out (KO). */
#define RULES_HEALTH 100
#define RULES_HEALTH_MAX 10000

/* Rounds a fighter must win to take the match: 2 is best of three. */
#define RULES_ROUNDS_TO_WIN 2
#define RULES_ROUNDS_TO_WIN_MAX 3

/* A round's time limit in ticks (60 s), and the range a match may choose. At
 * the limit the fighter with more health wins the round. */
#define RULES_ROUND_TICKS (60 * RULES_TICK_HZ)
#define RULES_ROUND_MIN_TICKS RULES_TICK_HZ
#define RULES_ROUND_MAX_TICKS (99 * RULES_TICK_HZ)

/* The pause after a round, before the next starts: inputs are ignored, and
 * blades no longer hit. */
#define RULES_ROUND_BREAK_TICKS 90

/* A drawn round (a double KO in one tick, or equal health at the time limit)
 * counts as won by both fighters; a match both fighters win at once is a draw.
 * So a match lasts at most 2 * rounds_to_win - 1 rounds. */

#endif
