/* ed_scene: an attack as the 3D view shows it. Turns an attack, its stats and
 * its sampled swing (ed_swing) into an RScene: the arm at a blend of the swing
 * (or in a pose being edited), the ghosts of the start and end keys and of
 * evenly spaced in-betweens, the blade tip's trail and the blade at each tick
 * (the sweep), the dummy opponent with the zone the swing lands on, and the
 * tip's place at each in-between under SLERP and under NLERP side by side (the
 * column's figure 1). `fight render` and the editor build their scenes here,
 * so a picture in the README is what the editor shows.
 */
#ifndef FIGHT_ED_SCENE_H
#define FIGHT_ED_SCENE_H

#include "editor/ed_swing.h"
#include "render/r_scene.h"

#define ED_SCENE_INBETWEENS 5

/* Zero fields are "off" (and blend 0). */
typedef struct EdScene {
    RMode mode;
    float blend;        /* s of the arm shown, when pose is NULL */
    const ArmRot *pose; /* the arm in this pose instead */
    int ghosts;         /* the start and end keys and `inbetweens` ghosts */
    int inbetweens;     /* 0 .. ED_SWING_MAX_GHOSTS */
    int trail;          /* the trail and the sweep */
    float trail_s;      /* the trail is bright up to this s (the part swept) */
    int opponent;       /* the dummy, and where the swing lands */
    int compare;        /* the tip markers of both interpolations */
    int tint_bone;      /* ARM_* drawn highlighted, or -1 */
    int heat_bone;      /* ARM_* for the heat map */
    int body;           /* the fighter's body: 0 none, 1 torso, 2 torso and head */
} EdScene;

/* Fills out (r_scene_init first, then this); swing is the attack sampled
 * with its own interpolation (ed_swing_sample). */
void ed_scene_swing(RScene *out, const Rig *rig, const Attack *a, const EdSwing *swing,
                const EdScene *v);

#endif
