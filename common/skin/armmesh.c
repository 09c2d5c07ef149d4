/* armmesh: generating the arm's meshes from the rig (see armmesh.h). */
#include "skin/armmesh.h"

#include <math.h>
#include <string.h>

#define ARMMESH_PI 3.14159265358979323846
#define ARMMESH_BLADE_VERTICES 24
#define ARMMESH_BLADE_TRIANGLES 12

/* Where the generator is: the mesh, the rig's bind pose, and the next free
 * vertex and index. */
typedef struct ArmBuild {
    ArmMesh *m;
    const Rig *rig;
    Mat4 bind[RIG_NODES];
    float length[ARM_BONES];
    float joint_s[ARM_BONES + 1]; /* distance from the shoulder of each joint and the end */
    float joint_r[ARM_BONES + 1]; /* the radius there */
    int vertex, index;
} ArmBuild;

const char *armmesh_kind_name(ArmMeshKind kind)
{
    switch (kind) {
    case ARMMESH_WEIGHTED: return "weighted";
    case ARMMESH_RIGID_SKIN: return "rigid-skin";
    case ARMMESH_SEGMENTS: return "segments";
    default: return "unknown";
    }
}

static int armmesh_resolve(const ArmMeshDesc *desc, ArmMeshDesc *out, Err *e)
{
    ArmMeshDesc d = desc ? *desc : (ArmMeshDesc){ARMMESH_WEIGHTED, 0, 0};
    if (d.rings_per_bone == 0)
        d.rings_per_bone = ARMMESH_DEFAULT_RINGS;
    if (d.segments == 0)
        d.segments = ARMMESH_DEFAULT_SEGMENTS;
    if ((int)d.kind < 0 || d.kind >= ARMMESH_KINDS)
        return err_set(e, ERR_RANGE, "arm mesh: kind %d is not one of the %d kinds", (int)d.kind,
                       ARMMESH_KINDS);
    if (d.rings_per_bone < ARMMESH_MIN_RINGS || d.rings_per_bone > ARMMESH_MAX_RINGS)
        return err_set(e, ERR_RANGE, "arm mesh: %d rings per bone is outside [%d, %d]",
                       d.rings_per_bone, ARMMESH_MIN_RINGS, ARMMESH_MAX_RINGS);
    if (d.segments < ARMMESH_MIN_SEGMENTS || d.segments > ARMMESH_MAX_SEGMENTS)
        return err_set(e, ERR_RANGE, "arm mesh: %d segments is outside [%d, %d]", d.segments,
                       ARMMESH_MIN_SEGMENTS, ARMMESH_MAX_SEGMENTS);
    *out = d;
    return ERR_OK;
}

int armmesh_counts(const ArmMeshDesc *desc, int *rings, int *vertices, int *triangles, Err *e)
{
    ArmMeshDesc d;
    int rc = armmesh_resolve(desc, &d, e);
    if (rc)
        return rc;
    int r = d.rings_per_bone, s = d.segments, caps = 2 * (s + 1);
    if (d.kind == ARMMESH_SEGMENTS) {
        *rings = 3 * (r + 2);
        *vertices = 3 * ((r + 2) * s + caps) + ARMMESH_BLADE_VERTICES;
        *triangles = 3 * (2 * s * (r + 1) + 2 * s) + ARMMESH_BLADE_TRIANGLES;
    } else {
        *rings = 3 * r + 8;
        *vertices = (3 * r + 8) * s + caps + ARMMESH_BLADE_VERTICES;
        *triangles = 2 * s * (3 * r + 7) + 2 * s + ARMMESH_BLADE_TRIANGLES;
    }
    return ERR_OK;
}

/* The tube's radius s metres from the shoulder along the straight bind arm. */
static float armmesh_radius(const ArmBuild *b, float s)
{
    int k = 0;
    while (k < ARM_BONES - 1 && s > b->joint_s[k + 1])
        k++;
    float t = (s - b->joint_s[k]) / b->length[k];
    return b->joint_r[k] + (b->joint_r[k + 1] - b->joint_r[k]) * t;
}

static float armmesh_bone_slope(const ArmBuild *b, int arm_bone)
{
    return (b->joint_r[arm_bone + 1] - b->joint_r[arm_bone]) / b->length[arm_bone];
}

/* The slope dr/ds at `along` on a bone; a ring at a joint takes the mean of
 * its two sides' slopes, unless `own` (a separate segment's end). */
static float armmesh_slope(const ArmBuild *b, int arm_bone, float along, int own)
{
    float slope = armmesh_bone_slope(b, arm_bone);
    if (!own && along == 0.0f && arm_bone > 0)
        slope = 0.5f * (slope + armmesh_bone_slope(b, arm_bone - 1));
    return slope;
}

static void armmesh_vertex(ArmBuild *b, int node, Vec3 local_p, Vec3 local_n, const int *joint,
                           const float *weight, int influences)
{
    Skin *s = &b->m->skin;
    int v = b->vertex++;
    s->position[v] = mat4_transform_point(&b->bind[node], local_p);
    s->normal[v] = vec3_normalize(mat4_transform_dir(&b->bind[node], local_n));
    /* Checked inputs (distinct rig nodes, positive weights): cannot fail. */
    skin_set_influences(s, v, joint, weight, influences, NULL);
}

static void armmesh_triangle(ArmBuild *b, int v0, int v1, int v2)
{
    uint32_t *ix = b->m->skin.index + b->index;
    ix[0] = (uint32_t)v0;
    ix[1] = (uint32_t)v1;
    ix[2] = (uint32_t)v2;
    b->index += 3;
}

/* A ring of S vertices about bone `node`'s axis, `along` metres from its
 * joint; the local frame has the bone along -Y. */
static void armmesh_ring(ArmBuild *b, int node, float along, float radius, float slope,
                         const int joint[2], const float weight[2])
{
    ArmMesh *m = b->m;
    ArmMeshRing *r = &m->ring[m->ring_count++];
    r->bone = node;
    r->along_m = along;
    r->radius_m = radius;
    r->first_vertex = b->vertex;
    memcpy(r->joint, joint, sizeof r->joint);
    memcpy(r->weight, weight, sizeof r->weight);
    for (int k = 0; k < m->segments; k++) {
        double a = 2.0 * ARMMESH_PI * k / m->segments;
        float c = (float)cos(a), s = (float)sin(a);
        /* outward and leaning with the taper: (cos, dr/ds, sin) is normal to
         * both d/ds (r' cos, -1, r' sin) and d/dangle (-sin, 0, cos) */
        armmesh_vertex(b, node, vec3_make(radius * c, -along, radius * s), vec3_make(c, slope, s),
                       joint, weight, weight[1] > 0.0f ? 2 : 1);
    }
}

/* Quads between two consecutive rings, counter-clockwise from outside. */
static void armmesh_connect(ArmBuild *b, const ArmMeshRing *upper, const ArmMeshRing *lower)
{
    int n = b->m->segments;
    for (int k = 0; k < n; k++) {
        int k1 = (k + 1) % n;
        int a0 = upper->first_vertex + k, a1 = upper->first_vertex + k1;
        int b0 = lower->first_vertex + k, b1 = lower->first_vertex + k1;
        armmesh_triangle(b, a0, a1, b0);
        armmesh_triangle(b, a1, b1, b0);
    }
}

/* A flat cap over a ring: its own rim vertices (flat normal) and a centre.
 * up: the cap faces back up the bone (the shoulder end) rather than down it. */
static void armmesh_cap(ArmBuild *b, const ArmMeshRing *ring, int up)
{
    int n = b->m->segments;
    Vec3 normal = vec3_make(0.0f, up ? 1.0f : -1.0f, 0.0f);
    int centre = b->vertex;
    armmesh_vertex(b, ring->bone, vec3_make(0.0f, -ring->along_m, 0.0f), normal, ring->joint,
                   ring->weight, ring->weight[1] > 0.0f ? 2 : 1);
    int rim = b->vertex;
    for (int k = 0; k < n; k++) {
        double a = 2.0 * ARMMESH_PI * k / n;
        Vec3 p = vec3_make(ring->radius_m * (float)cos(a), -ring->along_m,
                           ring->radius_m * (float)sin(a));
        armmesh_vertex(b, ring->bone, p, normal, ring->joint, ring->weight,
                       ring->weight[1] > 0.0f ? 2 : 1);
    }
    for (int k = 0; k < n; k++) {
        int k1 = (k + 1) % n;
        if (up)
            armmesh_triangle(b, centre, rim + k1, rim + k);
        else
            armmesh_triangle(b, centre, rim + k, rim + k1);
    }
}

static void armmesh_ring_at(ArmBuild *b, int arm_bone, float along, int own, int j0, float w0,
                            int j1, float w1)
{
    int joint[2] = {j0, j1};
    float weight[2] = {w0, w1};
    if (b->m->kind == ARMMESH_RIGID_SKIN) {
        joint[1] = j0;
        weight[0] = 1.0f;
        weight[1] = 0.0f;
    }
    float s = b->joint_s[arm_bone] + along;
    armmesh_ring(b, arm_bone, along, armmesh_radius(b, s), armmesh_slope(b, arm_bone, along, own),
                 joint, weight);
}

/* The one tube over the three bones (weighted and rigid skin). */
static void armmesh_tube(ArmBuild *b)
{
    ArmMesh *m = b->m;
    int first = m->ring_count, r = m->rings_per_bone;
    float d[ARM_BONES + 1] = {0.0f, 0.0f, 0.0f, 0.0f}; /* blend distance at each joint */
    for (int j = 1; j < ARM_BONES; j++)
        d[j] = fminf(ARMMESH_BLEND_M, 0.25f * fminf(b->length[j - 1], b->length[j]));
    for (int bone = 0; bone < ARM_BONES; bone++) {
        int node = bone;
        if (bone == 0) {
            armmesh_ring_at(b, 0, 0.0f, 0, node, 1.0f, node, 0.0f);
        } else {
            /* figure 4: 50/50 at the joint, 33/66 just past it (the child leads) */
            armmesh_ring_at(b, bone, 0.0f, 0, node, 0.5f, node - 1, 0.5f);
            armmesh_ring_at(b, bone, d[bone], 0, node, 2.0f / 3.0f, node - 1, 1.0f / 3.0f);
        }
        float from = d[bone],
              to = bone + 1 < ARM_BONES ? b->length[bone] - d[bone + 1] : b->length[bone];
        for (int i = 1; i <= r; i++)
            armmesh_ring_at(b, bone, from + (to - from) * (float)i / (float)(r + 1), 0, node, 1.0f,
                            node, 0.0f);
        if (bone + 1 < ARM_BONES)
            armmesh_ring_at(b, bone, to, 0, node, 2.0f / 3.0f, node + 1, 1.0f / 3.0f);
        else
            armmesh_ring_at(b, bone, to, 0, node, 1.0f, node, 0.0f);
    }
    for (int i = first; i + 1 < m->ring_count; i++)
        armmesh_connect(b, &m->ring[i], &m->ring[i + 1]);
    armmesh_cap(b, &m->ring[first], 1);
    armmesh_cap(b, &m->ring[m->ring_count - 1], 0);
}

/* One capped tube per bone, every vertex 100% to it (figure 2). */
static void armmesh_segment(ArmBuild *b, int bone)
{
    ArmMesh *m = b->m;
    int node = bone, first = m->ring_count, r = m->rings_per_bone;
    for (int i = 0; i <= r + 1; i++)
        armmesh_ring_at(b, bone, b->length[bone] * (float)i / (float)(r + 1), 1, node, 1.0f, node,
                        0.0f);
    for (int i = first; i + 1 < m->ring_count; i++)
        armmesh_connect(b, &m->ring[i], &m->ring[i + 1]);
    armmesh_cap(b, &m->ring[first], 1);
    armmesh_cap(b, &m->ring[m->ring_count - 1], 0);
}

/* The blade: a box in weapon space (which runs along -Y from the grip), 4
 * vertices a face with the face's normal. */
static void armmesh_blade(ArmBuild *b)
{
    const int joint[2] = {ARM_WEAPON, ARM_WEAPON};
    const float weight[2] = {1.0f, 0.0f};
    float len = b->rig->blade_length_m;
    Vec3 centre = vec3_make(0.0f, -0.5f * len, 0.0f);
    float half[3] = {0.5f * ARMMESH_BLADE_THICK_M, 0.5f * len, 0.5f * ARMMESH_BLADE_WIDTH_M};
    for (int axis = 0; axis < 3; axis++) {
        for (int sign = -1; sign <= 1; sign += 2) {
            /* u x v = n, so (-,-) (+,-) (+,+) (-,+) runs counter-clockwise about n */
            int ua = (axis + 1) % 3, va = (axis + 2) % 3;
            if (sign < 0) {
                int t = ua;
                ua = va;
                va = t;
            }
            float n[3] = {0, 0, 0};
            n[axis] = (float)sign;
            int base = b->vertex;
            static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (int c = 0; c < 4; c++) {
                float p[3] = {centre.x, centre.y, centre.z};
                p[axis] += (float)sign * half[axis];
                p[ua] += corner[c][0] * half[ua];
                p[va] += corner[c][1] * half[va];
                armmesh_vertex(b, ARM_WEAPON, vec3_make(p[0], p[1], p[2]),
                               vec3_make(n[0], n[1], n[2]), joint, weight, 1);
            }
            armmesh_triangle(b, base, base + 1, base + 2);
            armmesh_triangle(b, base, base + 2, base + 3);
        }
    }
}

static void armmesh_part(ArmBuild *b, int joint, int first_vertex, int first_index)
{
    Skin *s = &b->m->skin;
    SkinPart *p = &s->part[s->part_count++];
    p->joint = joint;
    p->first_vertex = first_vertex;
    p->vertex_count = b->vertex - first_vertex;
    p->first_index = first_index;
    p->index_count = b->index - first_index;
}

int armmesh_build(ArmMesh *m, const Rig *rig, const ArmMeshDesc *desc, Err *e)
{
    memset(m, 0, sizeof *m);
    ArmMeshDesc d;
    int rings, vertices, triangles;
    int rc = armmesh_resolve(desc, &d, e);
    if (rc || (rc = armmesh_counts(&d, &rings, &vertices, &triangles, e)))
        return rc;
    if ((rc = skin_init(&m->skin, vertices, 3 * triangles, RIG_NODES, e)))
        return rc;
    m->kind = d.kind;
    m->rings_per_bone = d.rings_per_bone;
    m->segments = d.segments;
    skin_set_bind(&m->skin, &rig->skel);

    ArmBuild b;
    memset(&b, 0, sizeof b);
    b.m = m;
    b.rig = rig;
    skel_bind_world(&rig->skel, b.bind);
    static const float radius[ARM_BONES + 1] = {ARMMESH_RADIUS_SHOULDER, ARMMESH_RADIUS_ELBOW,
                                                ARMMESH_RADIUS_WRIST, ARMMESH_RADIUS_HAND_END};
    for (int k = 0; k <= ARM_BONES; k++) {
        if (k < ARM_BONES)
            b.length[k] = rig->bone[k].length_m;
        b.joint_s[k] = k ? b.joint_s[k - 1] + b.length[k - 1] : 0.0f;
        b.joint_r[k] = radius[k] * rig->arm_radius_m;
    }
    if (d.kind == ARMMESH_SEGMENTS) {
        for (int bone = 0; bone < ARM_BONES; bone++) {
            int v0 = b.vertex, i0 = b.index;
            armmesh_segment(&b, bone);
            armmesh_part(&b, bone, v0, i0);
        }
    } else {
        armmesh_tube(&b);
        armmesh_part(&b, -1, 0, 0); /* vertices follow several joints */
    }
    int v0 = b.vertex, i0 = b.index;
    armmesh_blade(&b);
    m->weapon_part = m->skin.part_count;
    armmesh_part(&b, ARM_WEAPON, v0, i0);
    if (b.vertex != vertices || b.index != 3 * triangles || m->ring_count != rings) {
        armmesh_free(m);
        return err_set(e, ERR_INTERNAL,
                       "arm mesh: generated %d vertices, %d indices, %d rings; "
                       "the table says %d, %d, %d",
                       b.vertex, b.index, m->ring_count, vertices, 3 * triangles, rings);
    }
    return ERR_OK;
}

void armmesh_free(ArmMesh *m)
{
    skin_free(&m->skin);
    memset(m, 0, sizeof *m);
}
