/* skin: skinned meshes and CPU skinning (rigid, linear blend, dual quaternion).
 *
 * A Skin is a mesh in its bind pose (model space, metres) whose every vertex is
 * carried by up to SKIN_MAX_INFLUENCES joints. Joint j of a skin is bone j of the
 * skeleton it was built for (for the arm, the rig's nodes ARM_UPPER ..
 * ARM_WEAPON). Per frame:
 *
 *   palette[j] = world(j) * inverse_bind[j]           skin_palette
 *   rigid:  p' = palette[joint0] p                    skin_rigid  (figure 3)
 *   LBS:    p' = (sum_k w_k palette[joint_k]) p       skin_lbs    (figure 4)
 *   DQS:    p' = normalize(sum_k +-w_k dq[joint_k]) p skin_dqs
 *
 * Normals go through the linear part only and come out unit length. For LBS
 * the blended 3x3 is applied and the result renormalised (what a GL shader
 * does): the palette is rigid (our skeletons have no scale), so each joint's
 * normal matrix is its own rotation and blending them with the vertex's weights
 * is the usual linear-blend normal. DQS applies the blended rotation exactly.
 * DQS aligns every influence to the first one's hemisphere (q and -q are the
 * same transform; blending them unaligned would cancel).
 *
 * Vertex format: four separate tightly packed streams, the same bytes the
 * client's GL 3.3 shader reads (one buffer each, or one buffer at the offsets
 * skin_stream_offsets gives):
 *
 *   stream    type            bytes  GL attribute
 *   position  float x, y, z     12   vec3,  GL_FLOAT
 *   normal    float x, y, z     12   vec3,  GL_FLOAT
 *   joints    uint8 x 4          4   uvec4, glVertexAttribIPointer GL_UNSIGNED_BYTE
 *   weights   uint16 x 4         8   vec4,  GL_UNSIGNED_SHORT, normalized (unorm16)
 *
 * Why streams rather than one interleaved vertex: CPU skinning rewrites only
 * position and normal, so the skinned output is two streams of exactly the bind
 * layout that replace the bind ones in the same vertex array, while joints and
 * weights (also the heat map's input) stay uploaded once. Why u8 joints and
 * unorm16 weights: 12 bytes instead of 32 for the influences, which is most of
 * the bytes a vertex reads (36 instead of 56 for positions and normals), at a
 * weight precision of 1.5e-5 (15 micrometres at a metre).
 *
 * Influences: sorted by weight, largest first (joints[0] is the one rigid
 * skinning uses); the weights are integers summing to exactly SKIN_WEIGHT_ONE;
 * an unused influence has weight 0 and repeats joints[0] (the kernels always
 * blend four; a repeat costs no cache line and is trivially in its hemisphere).
 *
 * Palettes, one entry per joint, ready for a std140 uniform block:
 *   Mat4  (column-major, 64 bytes)  `layout(std140) uniform SkinPalette { mat4 u_skin[64]; };`
 *   DQuat (real xyzw, dual xyzw, 32 bytes)  `... { vec4 u_skin_dq[2 * 64]; };`
 * Any alignment works; 64-byte aligned palettes (`_Alignas(64)`) run the
 * AVX-512 path about 10% faster (no load straddles two cache lines).
 *
 * Kernels: each mode has a plain reference (skin_*_ref: per influence,
 * transform then blend, with the Vec3/Quat helpers; obviously correct and
 * slow) and fast paths (blend first, whole mesh per call, no allocation):
 * SKIN_PATH_BASELINE is portable C; SKIN_PATH_AVX2 uses AVX2 and FMA and
 * SKIN_PATH_AVX512 AVX-512 (F, DQ, VL, BW) and FMA, each chosen at run time
 * when the CPU has them (and for AVX-512, the OS saves the zmm state), the
 * widest first. skin_rigid/skin_lbs/skin_dqs take the best path;
 * skin_kernels(path) gives one path's table (tests compare every available
 * path with the reference). Outputs hold vertex_count Vec3s and must not
 * alias the skin's streams; out_normal NULL skins positions only.
 *
 * Memory: skin_init allocates the streams (mem.h), skin_free releases them.
 */
#ifndef FIGHT_SKIN_H
#define FIGHT_SKIN_H

#include "skin/dquat.h"
#include "base/err.h"
#include "base/types.h"

#include <stddef.h>
#include <stdint.h>

#define SKIN_MAX_INFLUENCES 4
#define SKIN_MAX_JOINTS 64 /* SKEL_MAX_BONES; 64 mat4: 4 KB of a uniform block */

struct Skel;
#define SKIN_MAX_VERTICES (1 << 24)
#define SKIN_MAX_PARTS 8
#define SKIN_WEIGHT_ONE 65535 /* unorm16: the integer weight that means 1.0 */

/* A part is a range of the mesh drawn as one object: the whole weighted skin,
 * or one rigid segment (figure 2) or the weapon, which a renderer may draw with
 * palette[joint] as its model matrix and no per-vertex skinning. */
typedef struct SkinPart {
    int joint;        /* the one joint every vertex of the part follows, or -1 */
    int first_vertex; /* vertices [first_vertex, first_vertex + vertex_count) */
    int vertex_count;
    int first_index; /* triangles: index[first_index .. first_index + index_count) */
    int index_count;
} SkinPart;

typedef struct Skin {
    int vertex_count;
    Vec3 *position;    /* bind pose, model space */
    Vec3 *normal;      /* bind pose, unit */
    uint8_t *joints;   /* 4 per vertex */
    uint16_t *weights; /* 4 per vertex, unorm16, summing to SKIN_WEIGHT_ONE */
    int index_count;
    uint32_t *index; /* triangles, counter-clockwise seen from outside */
    int joint_count;
    Mat4 inverse_bind[SKIN_MAX_JOINTS];
    int part_count;
    SkinPart part[SKIN_MAX_PARTS];
} Skin;

/* Allocates the streams (zeroed) for vertex_count vertices and index_count
 * indices; the inverse binds start as identities. ERR_RANGE for counts outside
 * [1, SKIN_MAX_VERTICES] (index_count may be 0) or joint_count outside
 * [1, SKIN_MAX_JOINTS]; ERR_NOMEM. On failure *s is left empty (skin_free is
 * safe). */
int skin_init(Skin *s, int vertex_count, int index_count, int joint_count, Err *e);
void skin_free(Skin *s);

/* Sets vertex v's influences from n (joint, weight) pairs, n in
 * [1, SKIN_MAX_INFLUENCES]: weights must be finite and >= 0 with a positive
 * sum; they are normalised, sorted, and rounded to unorm16 so that they sum to
 * exactly SKIN_WEIGHT_ONE (the rounding error goes to the largest). Joints must
 * be in [0, joint_count) and distinct. ERR_RANGE or ERR_INVALID otherwise. */
int skin_set_influences(Skin *s, int v, const int *joints, const float *weights, int n, Err *e);

/* Checks every invariant above (joints in range, weights summing to
 * SKIN_WEIGHT_ONE and sorted, finite positions, unit normals, indices in range,
 * parts within the mesh): the edge where a skin from elsewhere enters. */
int skin_check(const Skin *s, Err *e);

/* Weight of joint j at vertex v, in [0, 1] (0 when j does not influence v):
 * the heat map's value. */
float skin_weight_of(const Skin *s, int v, int joint);

/* Inverse bind matrices from the skeleton's bind pose (joint j = bone j). */
void skin_set_bind(Skin *s, const struct Skel *skel);

/* palette[j] = world[j] * inverse_bind[j] for j < joint_count. */
void skin_palette(const Skin *s, const Mat4 *world, Mat4 *palette);
/* The dual quaternions of n rigid palette matrices. */
void skin_palette_dq(const Mat4 *palette, int n, DQuat *dq);

/* Byte offsets of the four streams packed one after another in one buffer
 * (positions, normals, joints, weights), and the total. */
void skin_stream_offsets(int vertex_count, size_t offset[4], size_t *total);

typedef enum SkinPath {
    SKIN_PATH_AUTO = 0, /* the best this CPU runs */
    SKIN_PATH_BASELINE, /* portable C (SSE2 once the compiler vectorises it) */
    SKIN_PATH_AVX2,     /* AVX2 + FMA intrinsics, x86-64 only */
    SKIN_PATH_AVX512,   /* AVX-512 F/DQ/VL/BW + FMA intrinsics, x86-64 only */
    SKIN_PATH_REF,      /* the plain references */
    SKIN_PATH_COUNT
} SkinPath;

typedef void (*SkinMatFn)(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
typedef void (*SkinDqFn)(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);

typedef struct SkinKernels {
    const char *name; /* "baseline", "avx2", "avx512", "ref" */
    SkinMatFn rigid;
    SkinMatFn lbs;
    SkinDqFn dqs;
} SkinKernels;

/* The kernels of a path, or NULL when this build or this CPU cannot run it.
 * SKIN_PATH_AUTO gives the best available (never NULL). */
const SkinKernels *skin_kernels(SkinPath path);
/* The path SKIN_PATH_AUTO resolves to on this CPU. */
SkinPath skin_best_path(void);

/* The best path's kernels. */
void skin_rigid(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_lbs(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_dqs(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);

/* The references. */
void skin_rigid_ref(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_lbs_ref(const Skin *s, const Mat4 *palette, Vec3 *out_position, Vec3 *out_normal);
void skin_dqs_ref(const Skin *s, const DQuat *palette, Vec3 *out_position, Vec3 *out_normal);

#endif
