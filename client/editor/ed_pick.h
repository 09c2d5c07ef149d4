/* ed_pick: what the cursor points at in the editor's 3D view: a ray against
 * the bones' capsules and the blade tip's handle, and the plane a dragged
 * handle moves in. Pure geometry on fighter space, metres; no GL.
 */
#ifndef FIGHT_ED_PICK_H
#define FIGHT_ED_PICK_H

#include "render/cam.h"
#include "sim/hit.h"
#include "sim/rig.h"

/* A bone's capsule is its radius on the mesh (armmesh's taper) times this, so
 * that a thin wrist is still easy to click. */
#define ED_PICK_SLACK 1.5f
/* The blade tip's IK handle: a sphere this big around the tip. */
#define ED_PICK_TIP_RADIUS_M 0.045f

typedef enum EdPickWhat {
    ED_PICK_NOTHING = -1,
    ED_PICK_UPPER = ARM_UPPER,
    ED_PICK_LOWER = ARM_LOWER,
    ED_PICK_HAND = ARM_HAND, /* the hand or its blade */
    ED_PICK_TIP = 3          /* the IK handle */
} EdPickWhat;

/* Nearest t >= 0 where ray meets the capsule (origin inside: 0), or -1. */
float ed_pick_ray_capsule(const CamRay *ray, const Capsule *c);
/* Nearest t >= 0 where ray meets the plane through point with normal n, or -1
 * (parallel, or behind the origin). */
float ed_pick_ray_plane(const CamRay *ray, Vec3 point, Vec3 n);

/* The capsules of the three bones and of the blade for the pose's world
 * matrices (rig_world): out[ARM_UPPER .. ARM_HAND], then out[3] the blade. */
void ed_pick_capsules(const Rig *rig, const Mat4 world[RIG_NODES], Capsule out[4]);

/* What the ray hits first: the tip handle wins over anything behind it;
 * clicking the blade picks the hand. *t_out (may be NULL) is where. */
EdPickWhat ed_pick(const Rig *rig, const Mat4 world[RIG_NODES], const CamRay *ray, float *t_out);

#endif
