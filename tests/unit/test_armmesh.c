/* test_armmesh: the generated arm meshes (counts per resolution, weights,
 * closed caps, bind pose) and how they look at the extremes: the elbow bent to
 * its limit and the wrist twisted, under rigid, linear blend and dual
 * quaternion skinning, on every skinning path this CPU runs (the test says
 * which) and the reference.
 *
 * "No vertex crosses its bone's axis", precisely: for every ring vertex, with
 * the ring's bone B (ArmMeshRing.bone), its bind offset o from B's axis (unit,
 * perpendicular to the axis) and its skinned position p', the part of
 * p' - (B's posed axis point at the ring) perpendicular to B's posed axis has a
 * positive dot product with o carried through B's skin matrix. A vertex that
 * collapsed onto the axis or passed through it fails.
 */
#include "test_util.h"

#include "skin/armmesh.h"
#include "base/mem.h"

#include <math.h>
#include <string.h>

#define BIND_TOL 2e-6f

static void build(ArmMesh *m, const Rig *rig, ArmMeshKind kind, int rings, int segments)
{
    Err e;
    ArmMeshDesc d = {kind, rings, segments};
    if (armmesh_build(m, rig, &d, &e))
        fail_msg("armmesh_build: %s", e.msg);
    if (skin_check(&m->skin, &e))
        fail_msg("skin_check: %s", e.msg);
}

/* The palettes for a pose given in degrees (upper arm, lower arm, hand). */
static void posed(const Rig *rig, const Skin *s, Vec3 upper, Vec3 lower, Vec3 hand,
                  Mat4 world[RIG_NODES], Mat4 pal[RIG_NODES], DQuat dq[RIG_NODES])
{
    ArmPose pose = {{upper, lower, hand}};
    ArmRot rot;
    pose_to_rot(&pose, &rot);
    rig_world(rig, NULL, &rot, world);
    skin_palette(s, world, pal);
    skin_palette_dq(pal, RIG_NODES, dq);
}

static void test_counts_per_resolution(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    /* by hand from the table in armmesh.h */
    static const struct {
        ArmMeshKind kind;
        int r, s, rings, vertices, triangles;
    } want[] = {
        {ARMMESH_WEIGHTED, 1, 3, 11, 11 * 3 + 8 + 24, 2 * 3 * 10 + 6 + 12},
        {ARMMESH_WEIGHTED, 4, 16, 20, 20 * 16 + 34 + 24, 2 * 16 * 19 + 32 + 12},
        {ARMMESH_RIGID_SKIN, 2, 8, 14, 14 * 8 + 18 + 24, 2 * 8 * 13 + 16 + 12},
        {ARMMESH_SEGMENTS, 1, 3, 9, 3 * (3 * 3 + 8) + 24, 3 * (2 * 3 * 2 + 6) + 12},
        {ARMMESH_SEGMENTS, 4, 16, 18, 3 * (6 * 16 + 34) + 24, 3 * (2 * 16 * 5 + 32) + 12},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        int rings, vertices, triangles;
        ArmMeshDesc d = {want[i].kind, want[i].r, want[i].s};
        assert_int_equal(armmesh_counts(&d, &rings, &vertices, &triangles, NULL), 0);
        assert_int_equal(rings, want[i].rings);
        assert_int_equal(vertices, want[i].vertices);
        assert_int_equal(triangles, want[i].triangles);
        ArmMesh m;
        build(&m, &rig, want[i].kind, want[i].r, want[i].s);
        assert_int_equal(m.ring_count, rings);
        assert_int_equal(m.skin.vertex_count, vertices);
        assert_int_equal(m.skin.index_count, 3 * triangles);
        assert_int_equal(m.skin.part_count, want[i].kind == ARMMESH_SEGMENTS ? 4 : 2);
        armmesh_free(&m);
    }
    /* zero means the defaults */
    ArmMesh m;
    Err e;
    assert_int_equal(armmesh_build(&m, &rig, NULL, &e), 0);
    assert_int_equal(m.rings_per_bone, ARMMESH_DEFAULT_RINGS);
    assert_int_equal(m.segments, ARMMESH_DEFAULT_SEGMENTS);
    armmesh_free(&m);
    ArmMeshDesc bad[] = {{ARMMESH_WEIGHTED, ARMMESH_MAX_RINGS + 1, 8},
                         {ARMMESH_WEIGHTED, 4, ARMMESH_MIN_SEGMENTS - 1},
                         {ARMMESH_WEIGHTED, -1, 8},
                         {ARMMESH_KINDS, 4, 8}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(armmesh_build(&m, &rig, &bad[i], &e), ERR_RANGE);
        assert_non_null(strstr(e.msg, "arm mesh"));
    }
    long live = mem_live();
    mem_fail_after(2);
    assert_int_equal(armmesh_build(&m, &rig, NULL, &e), ERR_NOMEM);
    mem_fail_after(-1);
    assert_int_equal(mem_live(), live);
}

/* The rings next to each joint carry figure 4's weights: the 100% ring before,
 * 66/33, 50/50 at the joint, 33/66, the 100% ring after. */
static void test_figure4_weights(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    const float q = 1.0f / 65535.0f; /* one unorm16 step */
    for (int r = 1; r <= 5; r += 2) {
        ArmMesh m;
        build(&m, &rig, ARMMESH_WEIGHTED, r, 12);
        int found = 0;
        for (int i = 0; i < m.ring_count; i++) {
            const ArmMeshRing *ring = &m.ring[i];
            if (ring->bone == ARM_UPPER || ring->along_m != 0.0f)
                continue;
            /* ring i is at a joint: parent ring->bone - 1, child ring->bone */
            int parent = ring->bone - 1, child = ring->bone;
            static const float want_parent[5] = {1.0f, 2.0f / 3.0f, 0.5f, 1.0f / 3.0f, 0.0f};
            assert_true(i >= 2 && i + 2 < m.ring_count);
            for (int k = -2; k <= 2; k++) {
                const ArmMeshRing *rk = &m.ring[i + k];
                for (int s = 0; s < m.segments; s++) {
                    int v = rk->first_vertex + s;
                    assert_float_near(skin_weight_of(&m.skin, v, parent), want_parent[k + 2], q);
                    assert_float_near(skin_weight_of(&m.skin, v, child), 1.0f - want_parent[k + 2],
                                      q);
                }
            }
            found++;
        }
        assert_int_equal(found, 2); /* elbow and wrist */
        armmesh_free(&m);
    }
}

/* Every vertex's weights add up to one over the joints (the heat map's
 * invariant), no vertex has more than two, and the rigid kinds have exactly
 * one joint per vertex. */
static void test_weights_per_kind(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    for (int kind = 0; kind < ARMMESH_KINDS; kind++) {
        ArmMesh m;
        build(&m, &rig, (ArmMeshKind)kind, 3, 10);
        const Skin *s = &m.skin;
        int blended = 0;
        for (int v = 0; v < s->vertex_count; v++) {
            float sum = 0.0f, top = 0.0f;
            for (int j = 0; j < RIG_NODES; j++) {
                float w = skin_weight_of(s, v, j);
                sum += w;
                top = fmaxf(top, w);
            }
            assert_float_near(sum, 1.0, 1e-6);
            /* at most SKIN_MAX_INFLUENCES by the format; the arm needs two */
            int used = 0;
            for (int k = 0; k < SKIN_MAX_INFLUENCES; k++)
                used += s->weights[(size_t)v * SKIN_MAX_INFLUENCES + (size_t)k] > 0;
            assert_true(used >= 1 && used <= 2);
            blended += top < 1.0f;
        }
        if (kind == ARMMESH_WEIGHTED)
            assert_int_equal(blended, 6 * m.segments); /* the six joint rings */
        else
            assert_int_equal(blended, 0);
        for (int p = 0; p < s->part_count; p++) {
            const SkinPart *part = &s->part[p];
            if (part->joint < 0)
                continue;
            for (int v = part->first_vertex; v < part->first_vertex + part->vertex_count; v++)
                assert_float_near(skin_weight_of(s, v, part->joint), 1.0, 0.0);
        }
        assert_int_equal(s->part[m.weapon_part].joint, ARM_WEAPON);
        armmesh_free(&m);
    }
}

/* Index of the first vertex with the same position as v (caps duplicate their
 * rim so that their normals can be flat). */
static int same_place(const Skin *s, int v)
{
    for (int u = 0; u < v; u++)
        if (memcmp(&s->position[u], &s->position[v], sizeof(Vec3)) == 0)
            return u;
    return v;
}

static double mesh_volume(const Vec3 *p, const uint32_t *ix, int first, int count)
{
    double vol = 0.0;
    for (int t = first; t < first + count; t += 3) {
        Vec3 a = p[ix[t]], b = p[ix[t + 1]], c = p[ix[t + 2]];
        vol += (double)vec3_dot(a, vec3_cross(b, c)) / 6.0;
    }
    return vol;
}

/* Each part is closed and outward: every edge (between places) is used once
 * in each direction, and the enclosed volume is positive and what the tube's
 * frustums and the blade's box hold. */
static void test_caps_closed_and_outward(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    for (int kind = 0; kind < ARMMESH_KINDS; kind++) {
        ArmMesh m;
        build(&m, &rig, (ArmMeshKind)kind, 2, 24);
        const Skin *s = &m.skin;
        int *place = mem_calloc((size_t)s->vertex_count, sizeof *place);
        for (int v = 0; v < s->vertex_count; v++)
            place[v] = same_place(s, v);
        for (int p = 0; p < s->part_count; p++) {
            const SkinPart *part = &s->part[p];
            const uint32_t *ix = s->index + part->first_index;
            int n = part->index_count;
            for (int t = 0; t < n; t++) {
                int a = place[ix[t]], b = place[ix[t % 3 == 2 ? t - 2 : t + 1]];
                int forward = 0, back = 0;
                for (int u = 0; u < n; u++) {
                    int c = place[ix[u]], d = place[ix[u % 3 == 2 ? u - 2 : u + 1]];
                    forward += c == a && d == b;
                    back += c == b && d == a;
                }
                if (forward != 1 || back != 1)
                    fail_msg("%s part %d: edge %d-%d used %d times forward, %d back",
                             armmesh_kind_name((ArmMeshKind)kind), p, a, b, forward, back);
            }
            double vol = mesh_volume(s->position, s->index, part->first_index, n);
            assert_true(vol > 0.0);
        }
        /* the blade's box exactly; the arm close to its frustums (a 24-gon
         * holds 24 sin(2 pi / 24) / (2 pi) = 98.9% of the circle) */
        const SkinPart *blade = &s->part[m.weapon_part];
        double box = (double)ARMMESH_BLADE_WIDTH_M * ARMMESH_BLADE_THICK_M * rig.blade_length_m;
        assert_float_near(
            mesh_volume(s->position, s->index, blade->first_index, blade->index_count), box,
            1e-3 * box);
        if (kind == ARMMESH_WEIGHTED) {
            double frustums = 0.0;
            float r[4] = {ARMMESH_RADIUS_SHOULDER, ARMMESH_RADIUS_ELBOW, ARMMESH_RADIUS_WRIST,
                          ARMMESH_RADIUS_HAND_END};
            for (int b = 0; b < ARM_BONES; b++) {
                double r0 = r[b] * rig.arm_radius_m, r1 = r[b + 1] * rig.arm_radius_m;
                frustums +=
                    3.14159265358979 * rig.bone[b].length_m * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
            }
            double arm = mesh_volume(s->position, s->index, 0, s->part[0].index_count);
            double polygon = 24.0 * sin(2.0 * 3.14159265358979 / 24.0) / (2.0 * 3.14159265358979);
            assert_float_near(arm, frustums * polygon, 1e-3 * frustums);
        }
        mem_free(place);
        armmesh_free(&m);
    }
}

/* Skins s with one path's kernel for mode 0 (rigid), 1 (LBS) or 2 (DQS). */
static void skin_mode(const SkinKernels *k, int mode, const Skin *s, const Mat4 *pal,
                      const DQuat *dq, Vec3 *p, Vec3 *n)
{
    if (mode == 0)
        k->rigid(s, pal, p, n);
    else if (mode == 1)
        k->lbs(s, pal, p, n);
    else
        k->dqs(s, dq, p, n);
}

/* The bind pose's palette is the identity up to rounding: every mode gives
 * back the bind positions and normals. */
static void test_bind_pose_is_exact(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    SkinPath paths[SKIN_PATH_COUNT + 1];
    int npaths = test_skin_paths("test_bind_pose_is_exact", paths);
    paths[npaths++] = SKIN_PATH_REF;
    for (int kind = 0; kind < ARMMESH_KINDS; kind++) {
        ArmMesh m;
        build(&m, &rig, (ArmMeshKind)kind, 4, 16);
        const Skin *s = &m.skin;
        Mat4 world[RIG_NODES], pal[RIG_NODES];
        DQuat dq[RIG_NODES];
        posed(&rig, s, vec3_make(0, 0, 0), vec3_make(0, 0, 0), vec3_make(0, 0, 0), world, pal, dq);
        Vec3 *p = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
        Vec3 *n = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
        for (int pi = 0; pi < npaths; pi++) {
            const SkinKernels *k = skin_kernels(paths[pi]);
            for (int mode = 0; mode < 3; mode++) {
                skin_mode(k, mode, s, pal, dq, p, n);
                for (int v = 0; v < s->vertex_count; v++) {
                    if (vec3_distance(p[v], s->position[v]) > BIND_TOL ||
                        vec3_distance(n[v], s->normal[v]) > BIND_TOL)
                        fail_msg("%s, %s mode %d, vertex %d moved in the bind pose",
                                 armmesh_kind_name((ArmMeshKind)kind), k->name, mode, v);
                }
            }
        }
        mem_free(p);
        mem_free(n);
        armmesh_free(&m);
    }
}

/* The smallest margin, as a fraction of the ring's radius, by which a ring
 * vertex stays on its own side of its bone's axis (see the top of the file). */
static float axis_margin(const ArmMesh *m, const Mat4 world[RIG_NODES], const Mat4 pal[RIG_NODES],
                         const Vec3 *skinned, int *worst_ring)
{
    const Skin *s = &m->skin;
    float worst = INFINITY;
    for (int i = 0; i < m->ring_count; i++) {
        const ArmMeshRing *ring = &m->ring[i];
        Mat4 bind = world[ring->bone];
        int ok = mat4_inverse(&s->inverse_bind[ring->bone], &bind);
        assert_int_equal(ok, 0);
        Vec3 local = vec3_make(0.0f, -ring->along_m, 0.0f);
        Vec3 axis_bind = mat4_transform_point(&bind, local);
        Vec3 axis_now = mat4_transform_point(&world[ring->bone], local);
        Vec3 dir_now = vec3_normalize(mat4_transform_dir(&world[ring->bone], vec3_make(0, -1, 0)));
        for (int k = 0; k < m->segments; k++) {
            int v = ring->first_vertex + k;
            Vec3 o = vec3_normalize(vec3_sub(s->position[v], axis_bind));
            Vec3 o_now = mat4_transform_dir(&pal[ring->bone], o);
            Vec3 off = vec3_sub(skinned[v], axis_now);
            off = vec3_sub(off, vec3_scale(dir_now, vec3_dot(off, dir_now)));
            float margin = vec3_dot(off, o_now) / ring->radius_m;
            if (margin < worst) {
                worst = margin;
                *worst_ring = i;
            }
        }
    }
    return worst;
}

static void test_extremes_stay_off_the_axis(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    float elbow_max = rig.bone[ARM_LOWER].max_deg[0];
    float twist_max = rig.bone[ARM_HAND].max_deg[1], twist_min = rig.bone[ARM_HAND].min_deg[1];
    assert_float_near(elbow_max, 150.0, 0.0);
    assert_float_near(twist_max, 90.0, 0.0);
    const Vec3 poses[][3] = {
        {{0, 0, 0}, {elbow_max, 0, 0}, {0, 0, 0}},
        {{0, 0, 0}, {elbow_max, 0, 0}, {0, twist_max, 0}},
        {{0, 0, 0}, {elbow_max, 0, 0}, {0, twist_min, 0}},
        {{0, 0, 0}, {0, 0, 0}, {0, twist_max, 0}},
        {{90, 30, 45}, {elbow_max, 90, 0}, {90, twist_max, 40}},
        {{-60, -90, 160}, {elbow_max, -90, 0}, {-90, twist_min, -40}},
    };
    /* Every path the CPU runs, and the reference; least[] is over them all. */
    SkinPath paths[SKIN_PATH_COUNT + 1];
    int npaths = test_skin_paths("test_extremes_stay_off_the_axis", paths);
    paths[npaths++] = SKIN_PATH_REF;
    float least[3] = {INFINITY, INFINITY, INFINITY};
    for (int kind = 0; kind < ARMMESH_KINDS; kind++) {
        for (int r = 1; r <= 6; r += 5) {
            ArmMesh m;
            build(&m, &rig, (ArmMeshKind)kind, r, 16);
            const Skin *s = &m.skin;
            Vec3 *p = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
            for (size_t i = 0; i < sizeof poses / sizeof poses[0]; i++) {
                Mat4 world[RIG_NODES], pal[RIG_NODES];
                DQuat dq[RIG_NODES];
                posed(&rig, s, poses[i][0], poses[i][1], poses[i][2], world, pal, dq);
                for (int pi = 0; pi < npaths; pi++) {
                    const SkinKernels *k = skin_kernels(paths[pi]);
                    for (int mode = 0; mode < 3; mode++) {
                        skin_mode(k, mode, s, pal, dq, p, NULL);
                        int ring = -1;
                        float margin = axis_margin(&m, world, pal, p, &ring);
                        if (!(margin > 0.0f))
                            fail_msg("%s R=%d pose %zu, %s mode %d: ring %d crosses its axis (%g)",
                                     armmesh_kind_name((ArmMeshKind)kind), r, i, k->name, mode,
                                     ring, (double)margin);
                        if (kind == ARMMESH_WEIGHTED)
                            least[mode] = fminf(least[mode], margin);
                        /* rigid motions of one bone keep every ring's full radius */
                        if (kind != ARMMESH_WEIGHTED)
                            assert_float_near(margin, 1.0, 1e-4);
                    }
                }
            }
            mem_free(p);
            armmesh_free(&m);
        }
    }
    print_message("weighted skin, smallest distance from the axis over the poses, in radii: "
                  "rigid %.3f, LBS %.3f, DQS %.3f\n",
                  (double)least[0], (double)least[1], (double)least[2]);
}

/* Area of a skinned ring's polygon (vector area about its centroid). */
static double ring_area(const ArmMesh *m, const ArmMeshRing *ring, const Vec3 *p)
{
    int n = m->segments;
    Vec3 c = vec3_make(0, 0, 0);
    for (int k = 0; k < n; k++)
        c = vec3_add(c, vec3_scale(p[ring->first_vertex + k], 1.0f / (float)n));
    Vec3 a = vec3_make(0, 0, 0);
    for (int k = 0; k < n; k++) {
        Vec3 u = vec3_sub(p[ring->first_vertex + k], c);
        Vec3 w = vec3_sub(p[ring->first_vertex + (k + 1) % n], c);
        a = vec3_add(a, vec3_cross(u, w));
    }
    return 0.5 * vec3_length(a);
}

static const ArmMeshRing *wrist_ring(const ArmMesh *m)
{
    for (int i = 0; i < m->ring_count; i++)
        if (m->ring[i].bone == ARM_HAND && m->ring[i].along_m == 0.0f)
            return &m->ring[i];
    fail_msg("no wrist ring");
    return NULL;
}

/* Twisting the wrist: linear blend shrinks the 50/50 ring (the candy
 * wrapper), dual quaternions keep it. 90 degrees is the rig's limit; 180
 * (beyond it) collapses linear blend onto the axis. */
static void test_wrist_twist_keeps_area_with_dqs(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmMesh m;
    build(&m, &rig, ARMMESH_WEIGHTED, 4, 32);
    const Skin *s = &m.skin;
    const ArmMeshRing *wrist = wrist_ring(&m);
    double bind_area = ring_area(&m, wrist, s->position);
    Vec3 *p = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
    const float elbows[2] = {0.0f, rig.bone[ARM_LOWER].max_deg[0]};
    for (int e = 0; e < 2; e++) {
        Mat4 world[RIG_NODES], pal[RIG_NODES];
        DQuat dq[RIG_NODES];
        posed(&rig, s, vec3_make(20, 0, 10), vec3_make(elbows[e], 0, 0), vec3_make(0, 90, 0), world,
              pal, dq);
        skin_lbs(s, pal, p, NULL);
        double lbs = ring_area(&m, wrist, p) / bind_area;
        skin_dqs(s, dq, p, NULL);
        double dqs = ring_area(&m, wrist, p) / bind_area;
        print_message("wrist ring area after a 90 degree twist (elbow %g): LBS %.4f, DQS %.4f\n",
                      (double)elbows[e], lbs, dqs);
        /* LBS blends 0 and 90 degrees half and half: radius cos 45, area 1/2 */
        assert_float_near(lbs, 0.5, 0.01);
        assert_float_near(dqs, 1.0, 0.01);
        posed(&rig, s, vec3_make(20, 0, 10), vec3_make(elbows[e], 0, 0), vec3_make(0, 180, 0),
              world, pal, dq);
        skin_lbs(s, pal, p, NULL);
        lbs = ring_area(&m, wrist, p) / bind_area;
        skin_dqs(s, dq, p, NULL);
        dqs = ring_area(&m, wrist, p) / bind_area;
        assert_true(lbs < 1e-3);
        assert_float_near(dqs, 1.0, 0.01);
    }
    mem_free(p);
    armmesh_free(&m);
}

/* The whole skin's volume under the same twist: linear blend loses some near
 * the wrist, dual quaternions keep nearly all of it. */
static void test_wrist_twist_keeps_volume_with_dqs(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmMesh m;
    build(&m, &rig, ARMMESH_WEIGHTED, 4, 32);
    const Skin *s = &m.skin;
    int n = s->part[0].index_count;
    double bind = mesh_volume(s->position, s->index, 0, n);
    Vec3 *p = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
    Mat4 world[RIG_NODES], pal[RIG_NODES];
    DQuat dq[RIG_NODES];
    posed(&rig, s, vec3_make(0, 0, 0), vec3_make(0, 0, 0), vec3_make(0, 90, 0), world, pal, dq);
    skin_lbs(s, pal, p, NULL);
    double lbs = mesh_volume(p, s->index, 0, n) / bind;
    skin_dqs(s, dq, p, NULL);
    double dqs = mesh_volume(p, s->index, 0, n) / bind;
    print_message("arm volume after a 90 degree wrist twist: LBS %.4f, DQS %.4f\n", lbs, dqs);
    /* (LBS 0.966 and DQS 0.996 at this resolution: what DQS loses is the
     * chords of the twisted quads between rings, not the rings) */
    assert_true(lbs < 0.975);
    assert_float_near(dqs, 1.0, 0.01);
    assert_true(1.0 - lbs > 5.0 * (1.0 - dqs));
    mem_free(p);
    armmesh_free(&m);
}

/* The blade follows the weapon node: its far face's centre is the rig's blade
 * tip in any pose. */
static void test_blade_follows_the_rig(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    ArmMesh m;
    build(&m, &rig, ARMMESH_WEIGHTED, 2, 8);
    const Skin *s = &m.skin;
    const SkinPart *blade = &s->part[m.weapon_part];
    Vec3 *p = mem_calloc((size_t)s->vertex_count, sizeof(Vec3));
    Mat4 world[RIG_NODES], pal[RIG_NODES];
    DQuat dq[RIG_NODES];
    posed(&rig, s, vec3_make(74, 54, 67), vec3_make(63, -53, 0), vec3_make(-31, 16, -19), world,
          pal, dq);
    skin_lbs(s, pal, p, NULL);
    Vec3 base, tip;
    rig_blade(&rig, world, &base, &tip);
    /* the far face is the one whose vertices are all farthest from the grip */
    Vec3 far = vec3_make(0, 0, 0);
    int count = 0;
    for (int v = blade->first_vertex; v < blade->first_vertex + blade->vertex_count; v++) {
        if (vec3_distance(p[v], base) > 0.5f * rig.blade_length_m) {
            far = vec3_add(far, p[v]);
            count++;
        }
    }
    assert_int_equal(count, 4 + 4 * 2); /* the far face, and two corners of each side face */
    far = vec3_scale(far, 1.0f / (float)count);
    assert_true(vec3_distance(far, tip) < 1e-5f);
    mem_free(p);
    armmesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counts_per_resolution),
        cmocka_unit_test(test_figure4_weights),
        cmocka_unit_test(test_weights_per_kind),
        cmocka_unit_test(test_caps_closed_and_outward),
        cmocka_unit_test(test_bind_pose_is_exact),
        cmocka_unit_test(test_extremes_stay_off_the_axis),
        cmocka_unit_test(test_wrist_twist_keeps_area_with_dqs),
        cmocka_unit_test(test_wrist_twist_keeps_volume_with_dqs),
        cmocka_unit_test(test_blade_follows_the_rig),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
