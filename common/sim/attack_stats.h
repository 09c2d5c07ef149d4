/* attack_stats: what an attack is to the simulation, and the stats it gets.
 *
 * An attack is a name, an interpolation mode and two poses (start and end of the
 * swing); everything else is derived from them by the rules (rules.h) and the
 * rig's joint limits. Its file form, the name rules and their checks are
 * fight_common's (attack.h).
 */
#ifndef FIGHT_ATTACK_STATS_H
#define FIGHT_ATTACK_STATS_H

#include "sim/pose.h"
#include "sim/rig.h"
#include "sim/sim_fp.h"

#define ATTACK_NAME_MAX 32 /* bytes of UTF-8, not counting the zero */

typedef struct Attack {
    char name[ATTACK_NAME_MAX + 1];
    Interp interp;
    ArmPose start, end;
} Attack;

typedef struct AttackStats {
    int startup_ticks;
    int active_ticks;
    int recovery_ticks;
    float reach_m;            /* farthest blade tip from the shoulder during the swing */
    float peak_tip_speed_mps; /* fastest the tip moves during the swing */
    int damage;               /* against a standing opponent at the standard distance */
    int contact_zone;         /* HURT_* of the first contact there, or -1 for a miss */
    int contact_tick;         /* tick of the active window at first contact, or -1 */
    float contact_speed_mps;  /* tip speed at that moment, 0 for a miss */
} AttackStats;

/* The stats of an attack played in a real match (match.h) against a dummy:
 * a fighter standing idle at rest at the standard distance. The timing, the
 * contact and the damage are the match's own (the same sweep, the same damage
 * rule); reach and peak tip speed are over the swing's sub-steps. from is the
 * pose the arm is in when the attack begins: NULL for the rig's rest pose (a
 * fresh attack), another attack's end pose for a link of a chain. An attack
 * that breaks the rules (see match_setup) gets zero stats and no contact. */
void attack_stats(const Rig *rig, const Attack *a, const ArmPose *from, AttackStats *out);

/* The same with the dummy distance_mm away. */
void attack_stats_at(const Rig *rig, const Attack *a, const ArmPose *from, int distance_mm,
                     AttackStats *out);

/* attack_stats, and which sample of the swing (as swing_sample numbers them:
 * active tick * RULES_SWING_SUBSTEPS + sub-step, 1 to RULES_SWING_SUBSTEPS
 * within the tick) first touched the dummy, or -1 for a miss. The editor's
 * contact marker. */
int attack_contact_sample(const Rig *rig, const Attack *a, const ArmPose *from, AttackStats *out);

/* How far the dummy can stand and still be hit: the farthest of the standard
 * distance and the distances step_mm apart beyond it, up to
 * RULES_MAX_DISTANCE_MM, at which attack_stats_at finds a contact (stopping
 * at the first miss); 0 if it misses even at the standard distance. The
 * editor's "how far does it reach", the balance tool's range. */
int attack_range_mm(const Rig *rig, const Attack *a, const ArmPose *from, int step_mm);

/* How far sideways (fighter space x) the blade's tip travels during the
 * active window, metres: how wide the swing is. */
float attack_width_m(const Rig *rig, const Attack *a);

#endif
