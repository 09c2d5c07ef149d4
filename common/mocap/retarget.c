/* retarget: mocap arm to fighter arm (see retarget.h for the method). */
#include "mocap/retarget.h"

#include "io/quat_conv.h"

#include <math.h>
#include <string.h>

/* A bone shorter than this (file units) has no direction to match. */
#define RETARGET_MIN_BONE 1e-6f

/* Half a turn about Y: the mocap body frame (facing +Z, left at +X) to the
 * fighter's (facing -Z, right at +X). */
static const Quat retarget_body_to_fighter = {0.0f, 1.0f, 0.0f, 0.0f};

static int retarget_is_below(const Bvh *bvh, int node, int ancestor)
{
    for (int p = bvh->joint[node].parent; p >= 0; p = bvh->joint[p].parent)
        if (p == ancestor)
            return 1;
    return 0;
}

/* x -> -x, for vectors and (as the conjugation S q S) for rotations. */
static Vec3 retarget_mirror_vec(Vec3 v, int mirror)
{
    return mirror ? vec3_make(-v.x, v.y, v.z) : v;
}
static Quat retarget_mirror_rot(Quat q, int mirror)
{
    return mirror ? quat_make(q.x, -q.y, -q.z, q.w) : q;
}

/* A direction in the mocap world, seen from the fighter's frame. */
static Vec3 retarget_dir(Vec3 world_dir, Quat heading, int mirror)
{
    Vec3 body = quat_rotate(quat_conjugate(heading), world_dir);
    return retarget_mirror_vec(quat_rotate(retarget_body_to_fighter, body), mirror);
}

/* The first child of node (a joint or an End Site), or -1; children follow
 * their parent in file order. */
static int retarget_first_child(const Bvh *bvh, int node)
{
    for (int i = node + 1; i < bvh->joint_count; i++)
        if (bvh->joint[i].parent == node)
            return i;
    return -1;
}

static int retarget_apart(const BvhPose *world, int a, int b)
{
    return vec3_length(vec3_sub(world->position[a], world->position[b])) > RETARGET_MIN_BONE;
}

/* Bone b of arm has no length (its two ends are at one place, as where a
 * take puts a finger joint on the wrist): the joint to name instead of the
 * one at its far end, or -1. For the hand, the first joint below the wrist,
 * still on it, whose own child is away from it: as the wrist it keeps the
 * forearm and gives the hand a length. For an arm bone, the first joint past
 * its far end (towards the wrist for the upper arm) that is away from its
 * start. */
static int retarget_instead(const Bvh *bvh, const BvhPose *world, const RetargetArm *arm, int b)
{
    int start = arm->node[b];
    if (b == ARM_HAND) {
        for (int c = arm->end[b];
             c >= 0 && !bvh->joint[c].end_site && !retarget_apart(world, c, start);
             c = retarget_first_child(bvh, c)) {
            int k = retarget_first_child(bvh, c);
            if (k >= 0 && retarget_apart(world, k, c))
                return c;
        }
        return -1;
    }
    if (b == ARM_UPPER) {
        /* The joints between the elbow and the wrist, nearest the elbow first. */
        int path[BVH_MAX_JOINTS], n = 0;
        for (int p = bvh->joint[arm->node[2]].parent; p >= 0 && p != arm->node[1];
             p = bvh->joint[p].parent)
            path[n++] = p;
        for (int i = n - 1; i >= 0; i--)
            if (retarget_apart(world, path[i], start))
                return path[i];
        return -1;
    }
    for (int c = retarget_first_child(bvh, arm->end[b]); c >= 0 && !bvh->joint[c].end_site;
         c = retarget_first_child(bvh, c))
        if (retarget_apart(world, c, start) && retarget_first_child(bvh, c) >= 0)
            return c;
    return -1;
}

int retarget_arm_find(const Bvh *bvh, const char *shoulder, const char *elbow, const char *wrist,
                      RetargetArm *arm, Err *e)
{
    memset(arm, 0, sizeof *arm);
    const char *names[ARM_BONES] = {shoulder, elbow, wrist};
    const char *roles[ARM_BONES] = {"shoulder", "elbow", "wrist"};
    for (int b = 0; b < ARM_BONES; b++) {
        int n = bvh_find(bvh, names[b]);
        if (n < 0)
            return err_set(e, ERR_NOTFOUND, "the %s joint \"%s\" is not in the file", roles[b],
                           names[b]);
        if (bvh->joint[n].end_site)
            return err_set(e, ERR_INVALID, "the %s \"%s\" is an End Site, not a joint", roles[b],
                           names[b]);
        arm->node[b] = n;
    }
    for (int b = 1; b < ARM_BONES; b++)
        if (!retarget_is_below(bvh, arm->node[b], arm->node[b - 1]))
            return err_set(e, ERR_INVALID, "the %s \"%s\" is not below the %s \"%s\"", roles[b],
                           names[b], roles[b - 1], names[b - 1]);
    int hand = -1;
    for (int i = arm->node[2] + 1; i < bvh->joint_count && hand < 0; i++)
        if (bvh->joint[i].parent == arm->node[2])
            hand = i;
    if (hand < 0)
        return err_set(e, ERR_INVALID,
                       "the wrist \"%s\" has no child joint or End Site to point the hand", wrist);
    arm->end[0] = arm->node[1];
    arm->end[1] = arm->node[2];
    arm->end[2] = hand;

    BvhPose local, world;
    bvh_rest(bvh, &local);
    bvh_world(bvh, &local, &world);
    /* In the rest pose the root is unturned: the body frame is the world's. */
    Vec3 root = world.position[0];
    arm->mirror = world.position[arm->node[1]].x - root.x > 0.0f;
    for (int b = 0; b < ARM_BONES; b++) {
        Vec3 d = vec3_sub(world.position[arm->end[b]], world.position[arm->node[b]]);
        if (vec3_length(d) > RETARGET_MIN_BONE) {
            arm->rest_dir[b] = vec3_normalize(retarget_dir(d, quat_identity(), arm->mirror));
            continue;
        }
        const char *from = bvh->joint[arm->node[b]].name, *to = bvh->joint[arm->end[b]].name;
        int use = retarget_instead(bvh, &world, arm, b);
        if (use < 0)
            return err_set(e, ERR_INVALID,
                           "the bone from \"%s\" to \"%s\" has no length: the two joints are at "
                           "one place; name joints farther apart",
                           from, to);
        /* The role the suggested joint takes, and the three names with it. */
        int role = b == ARM_HAND ? 2 : b + 1;
        const char *joints[ARM_BONES] = {shoulder, elbow, wrist};
        joints[role] = bvh->joint[use].name;
        return err_set(e, ERR_INVALID,
                       "the bone from \"%s\" to \"%s\" has no length: the two joints are at one "
                       "place; name \"%s\" as the %s instead (%s,%s,%s)",
                       from, to, bvh->joint[use].name, roles[role], joints[0], joints[1],
                       joints[2]);
    }
    return ERR_OK;
}

Quat retarget_heading(const BvhPose *world)
{
    Vec3 forward = quat_rotate(world->rotation[0], vec3_make(0.0f, 0.0f, 1.0f));
    Vec3 flat = vec3_make(forward.x, 0.0f, forward.z);
    /* A root pitched straight up or down has no heading; keep the world's. */
    if (!(vec3_length(flat) > 1e-3f))
        return quat_identity();
    return quat_from_to(vec3_make(0.0f, 0.0f, 1.0f), flat);
}

void retarget_arm_rot(const RetargetArm *arm, const BvhPose *world, Quat heading, ArmRot *out)
{
    const Vec3 down = vec3_make(0.0f, -1.0f, 0.0f);
    Quat to_body = quat_conjugate(heading);
    Quat bone_world[ARM_BONES];
    for (int b = 0; b < ARM_BONES; b++) {
        /* The joint's turn from its rest, in the body frame, then the fighter's. */
        Quat q = quat_mul(to_body, world->rotation[arm->node[b]]);
        q = quat_mul(quat_mul(retarget_body_to_fighter, q),
                     quat_conjugate(retarget_body_to_fighter));
        q = retarget_mirror_rot(q, arm->mirror);
        Quat rest = quat_from_to(down, arm->rest_dir[b]);
        Quat g = quat_mul(q, rest);
        Vec3 want =
            retarget_dir(vec3_sub(world->position[arm->end[b]], world->position[arm->node[b]]),
                         heading, arm->mirror);
        if (vec3_length(want) > RETARGET_MIN_BONE)
            g = quat_mul(quat_from_to(quat_rotate(g, down), want), g);
        bone_world[b] = quat_normalize(g);
    }
    out->q[ARM_UPPER] = bone_world[0];
    out->q[ARM_LOWER] = quat_normalize(quat_mul(quat_conjugate(bone_world[0]), bone_world[1]));
    out->q[ARM_HAND] = quat_normalize(quat_mul(quat_conjugate(bone_world[1]), bone_world[2]));
}

/* How far angle a (degrees) lies outside [lo, hi]. */
static float retarget_excess(float a, float lo, float hi)
{
    return a < lo ? lo - a : (a > hi ? a - hi : 0.0f);
}

/* a, a - 360 or a + 360: whichever lies closest to [lo, hi]. */
static float retarget_wrap_near(float a, float lo, float hi)
{
    float best = a;
    for (int k = -1; k <= 1; k += 2) {
        float c = a + 360.0f * (float)k;
        if (retarget_excess(c, lo, hi) < retarget_excess(best, lo, hi))
            best = c;
    }
    return best;
}

void retarget_pose_from_rot(const Rig *rig, const ArmRot *rot, ArmPose *out)
{
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &rig->bone[b];
        Vec3 e = quat_to_euler_deg(rot->q[b]);
        /* Rz(c) Ry(b) Rx(a) = Rz(c + 180) Ry(180 - b) Rx(a + 180). */
        float cand[2][3] = {{e.x, e.y, e.z}, {e.x + 180.0f, 180.0f - e.y, e.z + 180.0f}};
        float cost[2] = {0.0f, 0.0f};
        for (int c = 0; c < 2; c++)
            for (int a = 0; a < 3; a++) {
                cand[c][a] = retarget_wrap_near(cand[c][a], rb->min_deg[a], rb->max_deg[a]);
                cost[c] += retarget_excess(cand[c][a], rb->min_deg[a], rb->max_deg[a]);
            }
        float *pick = cost[1] < cost[0] ? cand[1] : cand[0];
        for (int a = 0; a < 3; a++) {
            float over = retarget_excess(pick[a], rb->min_deg[a], rb->max_deg[a]);
            if (over > 0.0f && over <= RETARGET_LIMIT_SLACK_DEG)
                pick[a] = pick[a] < rb->min_deg[a] ? rb->min_deg[a] : rb->max_deg[a];
        }
        out->deg[b] = vec3_make(pick[0], pick[1], pick[2]);
    }
}
