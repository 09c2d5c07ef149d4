/* ed_swing: how the editor sees a swing move through time: the one place
 * that turns time into the swing's parameter s, samples the blade over the
 * swing (trail, tip-speed plot, the tip markers of SLERP against NLERP), and
 * places the ghosts.
 *
 * s runs in time as the simulation runs it (common/sim/swing.h): the joints
 * accelerate, so a strike starts slow and gathers speed, and the samples are
 * the simulation's own sub-steps (RULES_SWING_SUBSTEPS a tick, swing_sample),
 * its contact the fight's own (attack_contact_sample). The geometric blend is
 * pose_blend(a, b, s).
 *
 * A whole move, as the play button shows it, is three phases, each played
 * with the simulation's motion profile: startup (the arm from the pose it was
 * in to the start key), active (the swing) and recovery (back to the rest
 * pose). Times in seconds, fighter space, metres.
 */
#ifndef FIGHT_ED_SWING_H
#define FIGHT_ED_SWING_H

#include "io/attack.h"
#include "sim/rules.h"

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
    /* The sample at which the blade first touches the dummy opponent at the
     * standard distance, as the fight (and so attack_stats) finds it, and the
     * hurt zone (HURT_*); -1 for a miss. */
    int contact_index;
    int contact_zone;
} EdSwing;

/* The active window's length. */
float ed_swing_active_s(const AttackStats *st);
/* The fraction, in [0, 1], of a span lasting duration_s that time t_s into it
 * has run (1 for an empty span, 0 for NaN). */
float ed_swing_param(float t_s, float duration_s);
/* The sub-step of a motion at t_s seconds into it (RULES_SWING_SUBSTEPS a
 * tick, rounded down, at least 0). */
int ed_swing_substep_at(float t_s);

/* Samples the blade over the swing of a under interp (the attack's own, or
 * the other one to compare), against the dummy opponent standing at
 * RULES_STANDARD_DISTANCE_M in the rest pose: every sub-step of the swing as
 * the simulation plays it under that interpolation (so the other one may
 * last a different number of ticks). st, the attack's stats, is not needed
 * for it any more and may be NULL. */
void ed_swing_sample(const Rig *rig, const Attack *a, Interp interp, const AttackStats *st,
                     EdSwing *out);

/* The parameters of n evenly spaced in-betweens (n <= ED_SWING_MAX_GHOSTS):
 * s = k / (n + 1), k = 1 .. n. Even in s is the column's figure 1: SLERP's
 * ghosts are evenly spaced along the arc, NLERP's bunch toward the ends. */
void ed_swing_ghost_params(int n, float *s);

/* The whole move for play: its length, and the phase and the arm's pose at
 * time t_s from the press, and the swing's s (0 before the active window, 1
 * after). from is the pose the move starts in (NULL: the rig's rest; st must
 * be the stats from it), and the recovery returns to the rest pose. Each
 * phase lasts its stats' ticks and moves as the simulation moves it. */
float ed_swing_move_s(const AttackStats *st);
EdPhase ed_swing_move_at(const Rig *rig, const Attack *a, const ArmPose *from,
                         const AttackStats *st, float t_s, ArmRot *pose, float *s_out);

#endif
