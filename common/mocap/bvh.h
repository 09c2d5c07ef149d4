/* bvh: Biovision motion capture files: a strict reader, and the skeleton's pose
 * at any frame or moment of the take.
 *
 * A BVH file is a HIERARCHY (one ROOT, its JOINTs and End Sites, each with an
 * OFFSET from its parent and, for ROOT and JOINTs, a list of 0 to 6 CHANNELS in
 * any order) followed by MOTION: a frame count, a frame time and one line of
 * channel values per frame. The reader checks all of it, every frame included,
 * and refuses anything it cannot read exactly, with "file:line: what was
 * expected". Lines after the declared frames are ignored with a warning.
 *
 * Nodes: the ROOT, the JOINTs and the End Sites are all nodes, numbered in file
 * order, so a parent always comes before its children. An End Site is named
 * after its parent, "<parent>_End" (BVH_END_SUFFIX): "Head_End".
 *
 * Conventions (lengths in the file's units, angles in degrees in the file):
 *  - A node's local rotation is the product of its rotation channels in the
 *    order the file lists them: "Zrotation Xrotation Yrotation" is
 *    R = Rz * Rx * Ry (the last listed is applied first).
 *  - A position channel replaces that component of the node's OFFSET; the
 *    components without one keep the OFFSET's. This is assimp's reading
 *    (tested against it); it differs from "OFFSET + channels" only when a node
 *    with position channels has a non-zero OFFSET, as in files that give every
 *    joint six channels and repeat its offset in them (adding would double
 *    every bone of those).
 *  - world(node) = world(parent) * T(translation) * R(rotation).
 *  - Frames are numbered from 0; frame i is at time i * frame_time, and the
 *    take lasts (frames - 1) * frame_time.
 *
 * Forward kinematics is its own rather than skel.h's: real takes outgrow
 * SKEL_MAX_BONES and SKEL_NAME_MAX once finger joints and End Sites count, and
 * retargeting wants world rotations as quaternions, not matrices.
 *
 * Memory: bvh_parse allocates the motion (one float array, frames x channels,
 * its size checked against overflow and BVH_MAX_VALUES); bvh_free releases it.
 * Poses are plain fixed-size structs owned by the caller.
 */
#ifndef FIGHT_BVH_H
#define FIGHT_BVH_H

#include "base/err.h"
#include "sim/quat.h"

#include <stddef.h>

#define BVH_MAX_JOINTS 256        /* nodes: ROOT, JOINTs and End Sites together */
#define BVH_NAME_MAX 64           /* bytes of a node's name with its zero, End Sites' too */
#define BVH_MAX_CHANNELS 6        /* per node */
#define BVH_MAX_FRAMES 10000000   /* a day at 120 frames per second */
#define BVH_MAX_VALUES (1u << 26) /* frames x channels: 256 MB of floats */
#define BVH_MAX_FILE_BYTES (1u << 30)
#define BVH_MAX_FRAME_TIME_S 60.0f
#define BVH_END_SUFFIX "_End"

typedef enum BvhChannel {
    BVH_XPOSITION = 0,
    BVH_YPOSITION = 1,
    BVH_ZPOSITION = 2,
    BVH_XROTATION = 3,
    BVH_YROTATION = 4,
    BVH_ZROTATION = 5
} BvhChannel;

typedef struct BvhJoint {
    char name[BVH_NAME_MAX];
    int parent;   /* node index, -1 for the ROOT */
    int end_site; /* 1 for an End Site: no channels, no children */
    int line;     /* where the file declares it */
    Vec3 offset;  /* from the parent, file units */
    int channel_count;
    int first_channel; /* column of its first channel in a frame (the next node's if none) */
    unsigned char channel[BVH_MAX_CHANNELS]; /* BvhChannel, in file order */
} BvhJoint;

typedef struct Bvh {
    int joint_count; /* nodes, End Sites included */
    int end_site_count;
    BvhJoint joint[BVH_MAX_JOINTS];
    int channel_count; /* values per frame */
    int frame_count;
    float frame_time; /* seconds */
    float *motion;    /* frame_count rows of channel_count values */
} Bvh;

/* One transform per node: local (relative to the parent) or world, as the
 * function that filled it says. */
typedef struct BvhPose {
    Vec3 position[BVH_MAX_JOINTS];
    Quat rotation[BVH_MAX_JOINTS];
} BvhPose;

/* Where warnings go: fn(user, "file:line: ...") once per warning. A NULL
 * BvhWarn, or a NULL fn, drops them. */
typedef struct BvhWarn {
    void (*fn)(void *user, const char *message);
    void *user;
} BvhWarn;

/* Reads text[0..len) (need not be zero-terminated); source names it in
 * messages. On failure *bvh holds nothing (bvh_free is still safe) and e says
 * "source:line: ..."; codes: ERR_INVALID (syntax, a missing brace, a truncated
 * file, too few frames, a bad number), ERR_RANGE (a count or frame time out of
 * bounds, a value beyond float range), ERR_LIMIT (a fixed maximum), ERR_NOMEM. */
int bvh_parse(Bvh *bvh, const char *text, size_t len, const char *source, const BvhWarn *warn,
              Err *e);
/* Reads a whole file (at most BVH_MAX_FILE_BYTES) and parses it; ERR_IO when it
 * cannot be read. */
int bvh_load_file(Bvh *bvh, const char *path, const BvhWarn *warn, Err *e);
void bvh_free(Bvh *bvh);

/* Index of the node called name, or ERR_NOTFOUND. */
int bvh_find(const Bvh *bvh, const char *name);

/* "Xposition" ... "Zrotation". */
const char *bvh_channel_name(int channel);

/* (frame_count - 1) * frame_time, seconds. */
double bvh_duration(const Bvh *bvh);

/* The rest pose: every channel zero, translations the OFFSETs (local). */
void bvh_rest(const Bvh *bvh, BvhPose *local);

/* The local pose at a frame; ERR_RANGE (and the rest pose) outside
 * [0, frame_count). */
int bvh_frame(const Bvh *bvh, int frame, BvhPose *local);

/* The local pose at t seconds: between frames, rotations SLERP and positions
 * lerp; t is clamped to [0, duration] (a NaN t counts as 0). */
void bvh_at_time(const Bvh *bvh, double t, BvhPose *local);

/* World transforms from local ones (world may not alias local). */
void bvh_world(const Bvh *bvh, const BvhPose *local, BvhPose *world);

#endif
