/* hit: capsules, and the tests the blade sweep is made of.
 *
 * A capsule is every point within radius of the segment a-b (a sphere when
 * a == b). The blade between two sub-steps sweeps the quad base0-tip0-tip1-base1
 * (its grip and tip at the earlier sample, then at the later one); a contact
 * is that area, as the two triangles base0-tip0-tip1 and base0-tip1-base1,
 * within a capsule's radius of its axis. So a blade that passes through a
 * capsule between samples, or whose whole length crosses it, is caught, not
 * only its tip's path. Distances in metres. Pure functions, no state.
 */
#ifndef FIGHT_HIT_H
#define FIGHT_HIT_H

#include "sim/sim_fp.h"
#include "sim/vec3.h"

typedef struct Capsule {
    Vec3 a, b;
    float radius;
} Capsule;

/* Squared distance between the closest points of segments p0-p1 and q0-q1
 * (either may be degenerate). */
float hit_segment_distance2(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1);

/* 1 if segment p0-p1 touches the capsule. */
int hit_segment_capsule(Vec3 p0, Vec3 p1, const Capsule *c);

/* Squared distance between segment p0-p1 and triangle a-b-c (a degenerate
 * triangle counts as its edges). If w is not NULL it receives the barycentric
 * weights (of a, b, c) of the triangle's point closest to the segment. */
float hit_segment_triangle_distance2(Vec3 p0, Vec3 p1, Vec3 a, Vec3 b, Vec3 c, float w[3]);

/* The blade's sweep between two sub-steps, with a bounding sphere so that
 * capsules nowhere near are rejected with one distance. */
typedef struct HitSweep {
    Vec3 base0, tip0, base1, tip1;
    Vec3 centre;
    float radius;
} HitSweep;

void hit_sweep_init(HitSweep *s, Vec3 base0, Vec3 tip0, Vec3 base1, Vec3 tip1);

/* 1 if the swept quad touches capsule c. Then *depth (if not NULL) is how far
 * inside the capsule's radius the closest point lies (used to pick one zone
 * when several are touched in one sub-step) and *along (if not NULL) where
 * that point is on the blade, 0 at the grip and 1 at the tip. */
int hit_sweep_capsule(const HitSweep *s, const Capsule *c, float *depth, float *along);

#endif
