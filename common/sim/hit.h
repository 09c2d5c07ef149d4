/* hit: capsules and the segment tests the blade sweep is made of.
 *
 * A capsule is every point within radius of the segment a-b (a sphere when
 * a == b). Distances in metres. Pure functions, no state.
 */
#ifndef FIGHT_HIT_H
#define FIGHT_HIT_H

#include "sim_fp.h"
#include "vec3.h"

typedef struct Capsule {
    Vec3 a, b;
    float radius;
} Capsule;

/* Squared distance between the closest points of segments p0-p1 and q0-q1
 * (either may be degenerate). */
float hit_segment_distance2(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1);

/* 1 if segment p0-p1 touches the capsule. */
int hit_segment_capsule(Vec3 p0, Vec3 p1, const Capsule *c);

#endif
