/* ed_swing: how the editor sees a swing move through time: the one place
 * that turns time into the swing's parameter s, samples the blade over the
 * swing (trail, tip-speed plot, the tip markers of SLERP against NLERP), and
 * places the ghosts.
 *
 * Today s runs linearly in time over the active window, as in common/'s
 * attack_stats (active_ticks ticks of RULES_TICK_HZ, RULES_SWING_SUBSTEPS
 * samples a tick). When the simulation's joints accelerate, ed_swing_s_at and
 * ed_swing_sample switch to its timing function and sampler here, and nothing
 * else in the editor changes. The geometric blend is pose_blend(a, b, s).
 *
 * A whole move, as the play button shows it, is three phases: startup (the arm
 * from the pose it was in to the start key), active (the swing) and recovery
 * (back to the rest pose). Times in seconds, fighter space, metres.
 */
#ifndef FIGHT_ED_SWING_H
#define FIGHT_ED_SWING_H

#include "attack.h"
#include "rules.h"

#define ED_SWING_MAX_SAMPLES (RULES_ACTIVE_MAX_TICKS * RULES_SWING_SUBSTEPS + 1)
#define ED_SWING_MAX_GHOSTS 15

typedef enum EdPhase {
    ED_PHASE_STARTUP = 0,
    ED_PHASE_ACTIVE,
    ED_PHASE_RECOVERY,
    ED_PHASE_DONE
} EdPhase;

typedef struct EdSwingSample {
    float s;         /* the swing's parameter */
    float time_s;    /* since the active window opened */
    Vec3 base, tip;  /* the blade */
    float speed_mps; /* the tip's speed from the sample before (0 for the first) */
} EdSwingSample;

typedef struct EdSwing {
    int count; /* samples: active_ticks * RULES_SWING_SUBSTEPS + 1 */
    EdSwingSample sample[ED_SWING_MAX_SAMPLES];
    float peak_speed_mps;
    int peak_index;
    /* The first sample whose blade (or the tip's path since the sample before)
     * touches the dummy opponent at the standard distance, as attack_stats
     * tests it, and the hurt zone (HURT_*); -1 for a miss. */
    int contact_index;
    int contact_zone;
} EdSwing;

/* The active window's length. */
float ed_swing_active_s(const AttackStats *st);
/* The one timing function: the parameter, in [0, 1], of a blend lasting
 * duration_s at time t_s into it. */
float ed_swing_param(float t_s, float duration_s);
/* s at time t_s into the active window, in [0, 1]. */
float ed_swing_s_at(const AttackStats *st, float t_s);

/* Samples the blade over the swing of a under interp (the attack's own, or
 * the other one to compare), with st the attack's stats, against the dummy
 * opponent standing at RULES_STANDARD_DISTANCE_M in the rest pose. */
void ed_swing_sample(const Rig *rig, const Attack *a, Interp interp, const AttackStats *st,
                     EdSwing *out);

/* The parameters of n evenly spaced in-betweens (n <= ED_SWING_MAX_GHOSTS):
 * s = k / (n + 1), k = 1 .. n. Even in s is the column's figure 1: SLERP's
 * ghosts are evenly spaced along the arc, NLERP's bunch toward the ends. */
void ed_swing_ghost_params(int n, float *s);

/* The whole move for play: its length, and the phase and the arm's pose at
 * time t_s from the press. from is the pose the move starts in (NULL: the rig's
 * rest), and the recovery returns to the rest pose. */
float ed_swing_move_s(const AttackStats *st);
EdPhase ed_swing_move_at(const Rig *rig, const Attack *a, const ArmPose *from,
                         const AttackStats *st, float t_s, ArmRot *pose, float *s_out);

#endif
