/* skel: bone hierarchy and forward kinematics (see skel.h). */
#include "sim/skel.h"

#include <string.h>

void skel_init(Skel *s)
{
    memset(s, 0, sizeof *s);
}

int skel_add(Skel *s, const char *name, int parent, Vec3 offset, Quat bind_rotation, Err *e)
{
    if (s->count >= SKEL_MAX_BONES)
        return err_set(e, ERR_LIMIT, "skeleton: more than %d bones", SKEL_MAX_BONES);
    size_t len = strlen(name);
    if (len == 0 || len >= SKEL_NAME_MAX)
        return err_set(e, ERR_INVALID, "skeleton: bone name \"%.40s\" must be 1 to %d bytes", name,
                       SKEL_NAME_MAX - 1);
    if (parent < -1 || parent >= s->count)
        return err_set(e, ERR_INVALID, "skeleton: bone \"%s\" has parent %d, not an earlier bone",
                       name, parent);
    if (skel_find(s, name) >= 0)
        return err_set(e, ERR_INVALID, "skeleton: bone name \"%s\" is used twice", name);
    if (!vec3_is_finite(offset) || !quat_is_finite(bind_rotation))
        return err_set(e, ERR_RANGE, "skeleton: bone \"%s\" has a non-finite bind transform", name);
    SkelBone *b = &s->bone[s->count];
    memcpy(b->name, name, len + 1);
    b->parent = parent;
    b->offset = offset;
    b->bind_rotation = quat_normalize(bind_rotation);
    return s->count++;
}

int skel_find(const Skel *s, const char *name)
{
    for (int i = 0; i < s->count; i++)
        if (strcmp(s->bone[i].name, name) == 0)
            return i;
    return ERR_NOTFOUND;
}

void skel_pose_rest(const Skel *s, SkelPose *pose)
{
    for (int i = 0; i < s->count; i++) {
        pose->translation[i] = s->bone[i].offset;
        pose->rotation[i] = quat_identity();
    }
}

void skel_pose_to_world(const Skel *s, const SkelPose *pose, Mat4 *world)
{
    for (int i = 0; i < s->count; i++) {
        const SkelBone *b = &s->bone[i];
        Quat r = quat_mul(b->bind_rotation, pose->rotation[i]);
        Mat4 local = mat4_from_rt(r, pose->translation[i]);
        world[i] = b->parent < 0 ? local : mat4_mul(&world[b->parent], &local);
    }
}

void skel_bind_world(const Skel *s, Mat4 *world)
{
    SkelPose rest;
    skel_pose_rest(s, &rest);
    skel_pose_to_world(s, &rest, world);
}
