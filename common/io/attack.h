/* attack: a player's attack, its file form, its validation and its stats.
 *
 * An attack is a name, an interpolation mode and two poses (start and end of the
 * swing). The file form, also the import/export and wire-payload format:
 *
 *   { "format": "fight-attack/1", "name": "Overhead Cleave", "interp": "slerp",
 *     "start": { "upper_arm": [x, y, z], "lower_arm": [x, y, z], "hand": [x, y, z] },
 *     "end":   { ... same keys ... } }
 *
 * Angles in degrees. Every key is required and no other key is allowed. The stats
 * are never stored or trusted from outside: they are derived from the poses by
 * attack_stats under the rules in rules.h and the rig's joint speeds.
 *
 * This is fight_common's side of an attack (JSON with cJSON, the name rules of
 * text.h); what an attack is to the simulation, and attack_stats, are in
 * attack_stats.h.
 */
#ifndef FIGHT_ATTACK_H
#define FIGHT_ATTACK_H

#include "sim/attack_stats.h"
#include "base/err.h"
#include "sim/pose.h"
#include "io/rig_file.h"

#define ATTACK_FORMAT "fight-attack/1"

/* Parses and validates (attack_check) an attack file's text. source names it in
 * messages ("attack.json:12: end.hand[0]: ..."). */
int attack_parse(const Rig *rig, const char *text, size_t len, const char *source, Attack *out,
                 Err *e);
int attack_load_file(const Rig *rig, const char *path, Attack *out, Err *e);

/* The name rules (text_check_name), finite angles within the rig's limits. */
int attack_check(const Rig *rig, const Attack *a, Err *e);

/* The file form, pretty-printed, numbers in their shortest exact form. Returns a
 * mem_alloc'd string (mem_free), or NULL when out of memory. */
char *attack_to_json(const Attack *a);

/* The stats as one JSON object with the keys startup_ticks, active_ticks,
 * recovery_ticks, reach_m, peak_tip_speed_mps, damage, contact, contact_tick,
 * contact_speed_mps. mem_alloc'd; NULL when out of memory. */
char *attack_stats_to_json(const AttackStats *s);

#endif
