/* armmesh: the fighter's arm as a skinned mesh, generated from the rig.
 *
 * Three kinds, the column's three figures, so that each render mode has its
 * mesh:
 *
 *   ARMMESH_WEIGHTED    one skin over the bones (figure 4): a tube of rings from
 *                       the shoulder to the end of the hand, the three rings at
 *                       each joint weighted 66/33, 50/50, 33/66 between the two
 *                       bones, every other ring 100% to its bone, end caps.
 *                       Also the input of the DQS mode and of the heat map.
 *   ARMMESH_RIGID_SKIN  the same tube with every ring 100% to one bone
 *                       (figure 3): the joint ring and the one after go to the
 *                       child, the one before to the parent.
 *   ARMMESH_SEGMENTS    a separate capped tube per bone (figure 2): objects
 *                       attached to bones, one SkinPart each.
 *
 * Every kind ends with the weapon: a thin box (ARMMESH_BLADE_WIDTH_M by
 * ARMMESH_BLADE_THICK_M) from the grip along the blade for blade_length_m, 100%
 * to ARM_WEAPON, its own part. Joint j of the skin is rig node j.
 *
 * Resolution: rings_per_bone R free rings inside each bone (besides the joint
 * rings) and segments S vertices around every ring. Rings of one tube, in order
 * from the shoulder: the shoulder ring, R on the upper arm, three at the elbow
 * (at -d, 0, +d from it), R on the lower arm, three at the wrist, R on the hand,
 * the hand's end ring, where d = min(ARMMESH_BLEND_M, a quarter of the shorter
 * of the joint's two bones). So, with C = 2 (S + 1) for the two caps (a centre
 * and S rim vertices each) and 24 blade vertices (4 a face):
 *
 *   kind                   rings      vertices                  triangles
 *   weighted, rigid skin   3R + 8     (3R + 8) S + C + 24       2 S (3R + 7) + 2 S + 12
 *   segments               3 (R + 2)  3 ((R + 2) S + C) + 24    3 (2 S (R + 1) + 2 S) + 12
 *
 * Radii taper linearly along the arm through ARMMESH_RADIUS_* times the rig's
 * arm radius at the shoulder, elbow, wrist and hand's end; ring normals lean
 * with the taper. Bind pose = the rig's all-zero pose (the arm hanging down).
 * Triangles wind counter-clockwise seen from outside; each tube, with its caps,
 * is closed.
 *
 * Memory: armmesh_build fills an ArmMesh whose skin it allocates; armmesh_free.
 */
#ifndef FIGHT_ARMMESH_H
#define FIGHT_ARMMESH_H

#include "base/err.h"
#include "sim/rig.h"
#include "skin/skin.h"

#define ARMMESH_DEFAULT_RINGS 4
#define ARMMESH_MIN_RINGS 1
#define ARMMESH_MAX_RINGS 32
#define ARMMESH_DEFAULT_SEGMENTS 16
#define ARMMESH_MIN_SEGMENTS 3
#define ARMMESH_MAX_SEGMENTS 64
#define ARMMESH_MAX_MESH_RINGS (3 * ARMMESH_MAX_RINGS + 8)

#define ARMMESH_BLEND_M 0.03f        /* the figure-4 rings' distance either side of a joint */
#define ARMMESH_RADIUS_SHOULDER 1.0f /* times rig->arm_radius_m */
#define ARMMESH_RADIUS_ELBOW 0.8f
#define ARMMESH_RADIUS_WRIST 0.6f
#define ARMMESH_RADIUS_HAND_END 0.55f
#define ARMMESH_BLADE_WIDTH_M 0.04f
#define ARMMESH_BLADE_THICK_M 0.008f

typedef enum ArmMeshKind {
    ARMMESH_WEIGHTED = 0,
    ARMMESH_RIGID_SKIN,
    ARMMESH_SEGMENTS,
    ARMMESH_KINDS
} ArmMeshKind;

/* Zero fields mean the defaults. */
typedef struct ArmMeshDesc {
    ArmMeshKind kind;
    int rings_per_bone; /* R */
    int segments;       /* S */
} ArmMeshDesc;

/* One ring of a tube: S vertices from first_vertex on, at angle 2 pi k / S
 * about the axis of rig node `bone`, `along_m` from its joint. Its influences
 * before rounding to unorm16: joint[0] with weight[0] (the larger) and
 * joint[1] with weight[1] (0 when the ring follows one bone). */
typedef struct ArmMeshRing {
    int bone;
    float along_m;
    float radius_m;
    int first_vertex;
    int joint[2];
    float weight[2];
} ArmMeshRing;

typedef struct ArmMesh {
    ArmMeshKind kind;
    int rings_per_bone, segments;
    Skin skin;
    int ring_count;
    ArmMeshRing ring[ARMMESH_MAX_MESH_RINGS];
    int weapon_part; /* index into skin.part */
} ArmMesh;

/* The counts the table above gives for desc (defaults filled in); ERR_RANGE
 * for a resolution outside [ARMMESH_MIN_*, ARMMESH_MAX_*] or a bad kind. */
int armmesh_counts(const ArmMeshDesc *desc, int *rings, int *vertices, int *triangles, Err *e);

/* Generates the mesh for the rig. ERR_RANGE as armmesh_counts; ERR_NOMEM. */
int armmesh_build(ArmMesh *m, const Rig *rig, const ArmMeshDesc *desc, Err *e);
void armmesh_free(ArmMesh *m);

const char *armmesh_kind_name(ArmMeshKind kind);

#endif
