/* skel: skeletons and forward kinematics.
 *
 * A skeleton is a fixed array of bones in parents-first order (a bone's parent
 * index is smaller than its own; the root's is -1). Each bone has a bind offset
 * (metres, in its parent's space) and a bind rotation. A SkelPose gives every
 * bone a local translation and rotation; forward kinematics composes
 *   world[i] = world[parent(i)] * T(translation[i]) * R(bind_rotation[i] * rotation[i])
 * so the rest pose (translation = offset, rotation = identity) is the bind pose.
 * Everything is fixed-size: no allocation, safe to copy by value.
 */
#ifndef FIGHT_SKEL_H
#define FIGHT_SKEL_H

#include "base/err.h"
#include "sim/mat4.h"
#include "sim/quat.h"
#include "sim/sim_fp.h"

#define SKEL_MAX_BONES 64
#define SKEL_NAME_MAX 32 /* bytes, including the terminating zero */

typedef struct SkelBone {
    char name[SKEL_NAME_MAX];
    int parent; /* -1 for a root */
    Vec3 offset;
    Quat bind_rotation;
} SkelBone;

typedef struct Skel {
    int count;
    SkelBone bone[SKEL_MAX_BONES];
} Skel;

typedef struct SkelPose {
    Vec3 translation[SKEL_MAX_BONES];
    Quat rotation[SKEL_MAX_BONES];
} SkelPose;

void skel_init(Skel *s);

/* Appends a bone; returns its index, or ERR_LIMIT (full), ERR_INVALID (parent
 * not an existing bone, name empty, too long or already used). */
int skel_add(Skel *s, const char *name, int parent, Vec3 offset, Quat bind_rotation, Err *e);

/* Index of the bone called name, or ERR_NOTFOUND. */
int skel_find(const Skel *s, const char *name);

void skel_pose_rest(const Skel *s, SkelPose *pose);

/* world must hold s->count matrices. */
void skel_pose_to_world(const Skel *s, const SkelPose *pose, Mat4 *world);

/* The bind pose's world matrices (the rest pose through skel_pose_to_world). */
void skel_bind_world(const Skel *s, Mat4 *world);

#endif
