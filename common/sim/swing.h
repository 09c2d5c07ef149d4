/* swing: the motion of the arm from one pose to another over whole ticks, and
 * where the blade goes while it moves.
 *
 * The pose at parameter s of a motion from a to b is pose_blend(a, b, s, mode):
 * the geometric blend, s in [0, 1] (the editor's blend slider). How s runs in
 * time is the motion's profile (rules.h, "Swings"): each joint turns its
 * travel (the quaternion angle from a to b) times s, so ds/dt is held to the
 * smallest top speed / travel over the joints and d2s/dt2 to the smallest
 * acceleration / travel (for nlerp, whose angular speed peaks mid-way, the
 * travel counts 2 tan(phi / 2) / phi times, phi the half angle, so the peak
 * stays within the limit too). A SWING_STRIKE (an attack's active window)
 * starts at rest and accelerates to its top speed, then holds it to the end;
 * a SWING_MOVE (startup, guard, return to rest) also brakes to a stop at b.
 * The profile's natural time is rounded up to whole ticks and held within the
 * caller's bounds, and its curve is stretched to end exactly on the last
 * tick (so a motion is never faster than its joints allow, unless it was
 * held at its maximum).
 *
 * Time is counted in sub-steps, RULES_SWING_SUBSTEPS per tick: sub-step n of a
 * motion of `ticks` ticks runs from 0 to ticks * RULES_SWING_SUBSTEPS, s is 0
 * at the first and exactly 1 at the last. The combat simulation (match.c), the
 * stats (attack_stats) and the editor's playback and tip-speed plot all run
 * motions through these functions, so they agree to the bit.
 */
#ifndef FIGHT_SWING_H
#define FIGHT_SWING_H

#include "sim/rig.h"
#include "sim/rules.h"
#include "sim/sim_fp.h"

#include <stdint.h>

typedef enum SwingKind {
    SWING_STRIKE = 0, /* from rest, accelerating to its top speed and holding it to b */
    SWING_MOVE = 1    /* from rest to rest: accelerating, cruising, braking to a stop at b */
} SwingKind;

/* A motion's timing; plain 32-bit fields (it is part of the match state). */
typedef struct SwingProfile {
    int32_t kind;  /* SwingKind */
    int32_t ticks; /* whole ticks the motion lasts, after the bounds */
    float accel;   /* d2s/dt2, per sub-step squared */
    float top;     /* the top ds/dt, per sub-step */
    float natural; /* its length at those limits, in sub-steps (at most ticks * SUBSTEPS
                      unless held at max_ticks); the curve runs over it scaled to fill ticks */
} SwingProfile;

/* The motion from a to b blended by mode, as fast as the rig's joints allow,
 * held within [min_ticks, max_ticks]. No travel at all gives min_ticks ticks
 * at s = 1. */
void swing_profile(const Rig *rig, const ArmRot *a, const ArmRot *b, Interp mode, SwingKind kind,
                   int min_ticks, int max_ticks, SwingProfile *out);

/* s at sub-step n (clamped to [0, ticks * RULES_SWING_SUBSTEPS]); exactly 1 at
 * the end. */
float swing_s(const SwingProfile *p, int substep);

/* The pose at sub-step n: pose_blend(a, b, swing_s(p, n)), and exactly b at
 * the end. */
void swing_pose(const ArmRot *a, const ArmRot *b, Interp mode, const SwingProfile *p, int substep,
                ArmRot *out);

/* The profile's natural length in seconds, before whole ticks and bounds. */
float swing_natural_s(const SwingProfile *p);

/* One sample of a motion: where the blade is at a sub-step, fighter space. */
typedef struct SwingSample {
    int substep;
    float s;
    Vec3 base, tip; /* the blade's grip and tip */
    float
        tip_speed_mps; /* the tip's distance from the last sample over a sub-step; 0 at the first */
} SwingSample;

#define SWING_MAX_SAMPLES (RULES_MOVE_MAX_TICKS * RULES_SWING_SUBSTEPS + 1)

/* Every sub-step of the motion, 0 to ticks * RULES_SWING_SUBSTEPS (at most max
 * samples); returns how many were written. The editor's trail and tip-speed
 * plot, and the stats' reach and peak speed. */
int swing_sample(const Rig *rig, const ArmRot *a, const ArmRot *b, Interp mode,
                 const SwingProfile *p, SwingSample *out, int max);

/* Blade base and tip at parameter t of the swing from a to b; body places the
 * fighter (NULL: fighter space). */
void swing_blade_at(const Rig *rig, const Mat4 *body, const ArmRot *a, const ArmRot *b, Interp mode,
                    float t, Vec3 *base, Vec3 *tip);

/* The placement of the opponent at distance metres in front of a fighter at the
 * origin: translated to z = -distance and turned to face +Z. */
Mat4 swing_opponent_body(float distance);

#endif
