/* rules: every tuning constant of the game in one place.
 *
 * An attack's stats are derived from its two poses by the rules below (see
 * attack.h and the README's "How an attack's stats are derived"). The joints' top
 * speeds, limits and lengths live in the rig file (data/rig/arm.json); everything
 * else is here. Changing a value here changes the simulation: bump
 * RULES_SIM_VERSION so old replays are recognised as made under other rules.
 */
#ifndef FIGHT_RULES_H
#define FIGHT_RULES_H

#include "sim_fp.h"

/* Version of the simulation rules, recorded in every replay. */
#define RULES_SIM_VERSION 1

/* The fixed simulation rate. */
#define RULES_TICK_HZ 60

/* Active window: the longest joint travel over that joint's top speed, rounded
 * up to whole ticks, then held within these bounds. */
#define RULES_ACTIVE_MIN_TICKS 4
#define RULES_ACTIVE_MAX_TICKS 40

/* Startup: the same measure from the arm's current pose (rest, or the previous
 * attack's end in a chain) to the attack's start pose. */
#define RULES_STARTUP_MIN_TICKS 3
#define RULES_STARTUP_MAX_TICKS 30

/* Recovery grows with the swing: base + active * per_active, rounded to nearest,
 * capped. A chain cancels it. */
#define RULES_RECOVERY_BASE_TICKS 6
#define RULES_RECOVERY_PER_ACTIVE 0.75f
#define RULES_RECOVERY_MAX_TICKS 36

/* The swing is sampled this many times per tick for reach, tip speed and the
 * blade sweep against hurt capsules. */
#define RULES_SWING_SUBSTEPS 8

/* Distance between the two fighters' origins (floor, body centre) at the start
 * of a round, and the range they may step within. */
#define RULES_STANDARD_DISTANCE_M 1.3f
#define RULES_MIN_DISTANCE_M 0.9f
#define RULES_MAX_DISTANCE_M 3.0f

/* Damage from the blade tip's speed at the moment of contact, m/s to points,
 * rounded to nearest and held within [MIN, MAX] for a hit (a miss deals 0). */
#define RULES_DAMAGE_PER_MPS 1.0f
#define RULES_DAMAGE_MIN 1
#define RULES_DAMAGE_MAX 40

#endif
