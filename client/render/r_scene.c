/* r_scene: the 3D view: floor, arm, ghosts, trail, markers, lines and the
 * dummy (see r_scene.h). */
#include "render/r_scene.h"

#include "render/r_gl.h"
#include "sim/rules.h"
#include "sim/swing.h"

#include <math.h>
#include <string.h>

#define R_FLOOR_HALF_M 8.0f
#define R_CAPSULE_SEGMENTS 24
#define R_CAPSULE_HALF_RINGS 8
#define R_PI 3.14159265358979f

static const float r_background[3] = {0.24f, 0.25f, 0.28f};
static const float r_skin_color[4] = {0.80f, 0.62f, 0.50f, 1.0f};
static const float r_segment_color[ARM_BONES][4] = {
    {0.80f, 0.60f, 0.46f, 1.0f}, {0.70f, 0.64f, 0.52f, 1.0f}, {0.84f, 0.70f, 0.56f, 1.0f}};
static const float r_blade_color[4] = {0.80f, 0.82f, 0.88f, 1.0f};
static const float r_dummy_color[4] = {0.46f, 0.52f, 0.62f, 1.0f};
static const float r_body_color[4] = {0.42f, 0.40f, 0.38f, 1.0f};
static const float r_hit_color[4] = {0.90f, 0.22f, 0.18f, 1.0f};
static const float r_tint[3] = {1.0f, 0.85f, 0.25f};
static const float r_hit_tint[3] = {1.0f, 0.15f, 0.10f};

const char *r_mode_name(RMode mode)
{
    switch (mode) {
    case R_MODE_SEGMENTS: return "segments";
    case R_MODE_RIGID: return "rigid";
    case R_MODE_WEIGHTED: return "weighted";
    case R_MODE_DQS: return "dqs";
    case R_MODE_WEIGHTS: return "weights";
    default: return "?";
    }
}

RMode r_mode_find(const char *name)
{
    for (int m = 0; m < R_MODES; m++)
        if (strcmp(name, r_mode_name((RMode)m)) == 0)
            return (RMode)m;
    return R_MODES;
}

void r_scene_init(RScene *s, const Rig *rig)
{
    memset(s, 0, sizeof *s);
    s->mode = R_MODE_WEIGHTED;
    pose_to_rot(&rig->rest, &s->arm);
    s->tint_bone = -1;
    s->heat_bone = ARM_LOWER;
    s->opponent_hit_zone = -1;
    s->trail_color[0] = 1.0f;
    s->trail_color[1] = 0.78f;
    s->trail_color[2] = 0.30f;
}

void r_scene_line(RScene *s, Vec3 a, Vec3 b, const float color[4])
{
    if (s->line_count >= R_MAX_LINES)
        return;
    RLine *l = &s->line[s->line_count++];
    l->a = a;
    l->b = b;
    memcpy(l->color, color, sizeof l->color);
}

void r_scene_marker(RScene *s, Vec3 at, float radius_m, const float color[4])
{
    if (s->marker_count >= R_MAX_MARKERS)
        return;
    RMarker *m = &s->marker[s->marker_count++];
    m->at = at;
    m->radius_m = radius_m;
    memcpy(m->color, color, sizeof m->color);
}

void r_scene_quad(RScene *s, Vec3 a, Vec3 b, Vec3 c, Vec3 d, const float color[4])
{
    if (s->quad_count >= R_MAX_QUADS)
        return;
    RQuad *q = &s->quad[s->quad_count++];
    q->p[0] = a;
    q->p[1] = b;
    q->p[2] = c;
    q->p[3] = d;
    memcpy(q->color, color, sizeof q->color);
}

void r_scene_capsule(RScene *s, const Capsule *c, const float color[4])
{
    enum { SEG = 12 };
    Vec3 axis = vec3_sub(c->b, c->a);
    Vec3 u = vec3_length(axis) > 1e-6f ? vec3_normalize(axis) : vec3_make(0.0f, 1.0f, 0.0f);
    Vec3 helper = fabsf(u.y) < 0.9f ? vec3_make(0.0f, 1.0f, 0.0f) : vec3_make(1.0f, 0.0f, 0.0f);
    Vec3 p = vec3_normalize(vec3_cross(u, helper)), q = vec3_cross(u, p);
    Vec3 ends[3] = {vec3_sub(c->a, vec3_scale(u, c->radius)), vec3_lerp(c->a, c->b, 0.5f),
                    vec3_add(c->b, vec3_scale(u, c->radius))};
    /* Rings at both ends of the straight part and in the middle; the tips'
     * points and four lines along the sides close it. */
    Vec3 centre[3] = {c->a, ends[1], c->b};
    for (int r = 0; r < 3; r++) {
        for (int j = 0; j < SEG; j++) {
            float a0 = 2.0f * R_PI * (float)j / SEG, a1 = 2.0f * R_PI * (float)(j + 1) / SEG;
            Vec3 v0 = vec3_add(
                centre[r],
                vec3_scale(vec3_add(vec3_scale(p, cosf(a0)), vec3_scale(q, sinf(a0))), c->radius));
            Vec3 v1 = vec3_add(
                centre[r],
                vec3_scale(vec3_add(vec3_scale(p, cosf(a1)), vec3_scale(q, sinf(a1))), c->radius));
            r_scene_line(s, v0, v1, color);
        }
    }
    for (int k = 0; k < 4; k++) {
        Vec3 side = k == 0 ? p : (k == 1 ? q : (k == 2 ? vec3_neg(p) : vec3_neg(q)));
        Vec3 a = vec3_add(c->a, vec3_scale(side, c->radius));
        Vec3 b = vec3_add(c->b, vec3_scale(side, c->radius));
        r_scene_line(s, a, b, color);
        r_scene_line(s, a, ends[0], color);
        r_scene_line(s, b, ends[2], color);
    }
}

/* ---- The dummy's capsules and the marker sphere, one static mesh ---- */

/* A capsule from a to b: two hemispheres of R_CAPSULE_HALF_RINGS + 1 rings
 * each, joined by the cylinder between their equators. Every vertex 100% to
 * joint 0: drawn with u_model. */
static void r_capsule_mesh(Skin *s, int *v, int *ix, Vec3 a, Vec3 b, float radius)
{
    Vec3 axis = vec3_sub(b, a);
    Vec3 u = vec3_length(axis) > 1e-6f ? vec3_normalize(axis) : vec3_make(0.0f, 1.0f, 0.0f);
    Vec3 helper = fabsf(u.y) < 0.9f ? vec3_make(0.0f, 1.0f, 0.0f) : vec3_make(1.0f, 0.0f, 0.0f);
    Vec3 p = vec3_normalize(vec3_cross(u, helper)), q = vec3_cross(u, p);
    const int rings = 2 * (R_CAPSULE_HALF_RINGS + 1), seg = R_CAPSULE_SEGMENTS;
    int first = *v;
    for (int i = 0; i < rings; i++) {
        int upper = i > R_CAPSULE_HALF_RINGS;
        int k = upper ? i - (R_CAPSULE_HALF_RINGS + 1) : i;
        float theta =
            R_PI * 0.5f * ((float)k / (float)R_CAPSULE_HALF_RINGS - (upper ? 0.0f : 1.0f));
        Vec3 centre = upper ? b : a;
        for (int j = 0; j < seg; j++) {
            float phi = 2.0f * R_PI * (float)j / (float)seg;
            Vec3 around = vec3_add(vec3_scale(p, cosf(phi)), vec3_scale(q, sinf(phi)));
            Vec3 n = vec3_add(vec3_scale(u, sinf(theta)), vec3_scale(around, cosf(theta)));
            s->position[*v] = vec3_add(centre, vec3_scale(n, radius));
            s->normal[*v] = vec3_normalize(n);
            int joint = 0;
            float w = 1.0f;
            skin_set_influences(s, *v, &joint, &w, 1, NULL);
            (*v)++;
        }
    }
    for (int i = 0; i + 1 < rings; i++) {
        for (int j = 0; j < seg; j++) {
            uint32_t a0 = (uint32_t)(first + i * seg + j);
            uint32_t a1 = (uint32_t)(first + i * seg + (j + 1) % seg);
            uint32_t b0 = a0 + (uint32_t)seg, b1 = a1 + (uint32_t)seg;
            uint32_t tri[6] = {a0, a1, b1, a0, b1, b0};
            memcpy(&s->index[*ix], tri, sizeof tri);
            *ix += 6;
        }
    }
}

static int r_dummy_build(R *r, Err *e)
{
    const int verts = 2 * (R_CAPSULE_HALF_RINGS + 1) * R_CAPSULE_SEGMENTS;
    const int idx = (2 * (R_CAPSULE_HALF_RINGS + 1) - 1) * R_CAPSULE_SEGMENTS * 6;
    int rc = skin_init(&r->dummy, 3 * verts, 3 * idx, 1, e);
    if (rc)
        return rc;
    int v = 0, ix = 0;
    r_capsule_mesh(&r->dummy, &v, &ix, r->rig->torso.a, r->rig->torso.b, r->rig->torso.radius);
    r->dummy_torso_indices = ix;
    r->dummy_head_first = ix;
    r_capsule_mesh(&r->dummy, &v, &ix, r->rig->head.a, r->rig->head.b, r->rig->head.radius);
    r->dummy_head_indices = ix - r->dummy_head_first;
    r->sphere_first = ix;
    r_capsule_mesh(&r->dummy, &v, &ix, vec3_make(0, 0, 0), vec3_make(0, 0, 0), 1.0f);
    r->sphere_indices = ix - r->sphere_first;
    return r_skin_mesh_upload(&r->dummy_gpu, &r->dummy, e);
}

/* ---- Set-up ---- */

int r_init(R *r, const Rig *rig, Err *e)
{
    memset(r, 0, sizeof *r);
    r->rig = rig;
    int rc = r_skinner_init(&r->skin, e);
    for (int k = 0; !rc && k < ARMMESH_KINDS; k++) {
        ArmMeshDesc d = {(ArmMeshKind)k, 0, 0};
        rc = armmesh_build(&r->mesh[k], rig, &d, e);
        if (!rc)
            rc = r_skin_mesh_upload(&r->gpu[k], &r->mesh[k].skin, e);
    }
    if (!rc)
        rc = r_dummy_build(r, e);
    if (!rc)
        rc = r_gl_program("flat.vert", "flat.frag", NULL, 0, &r->flat_program, e);
    if (!rc)
        rc = r_gl_program("floor.vert", "floor.frag", NULL, 0, &r->floor_program, e);
    if (rc) {
        r_shutdown(r);
        return rc;
    }
    r->flat_view_proj = glGetUniformLocation(r->flat_program, "u_view_proj");
    r->floor_view_proj = glGetUniformLocation(r->floor_program, "u_view_proj");
    r->floor_half = glGetUniformLocation(r->floor_program, "u_half_m");
    r->floor_eye = glGetUniformLocation(r->floor_program, "u_eye");

    glGenVertexArrays(1, &r->flat_vao);
    glBindVertexArray(r->flat_vao);
    glGenBuffers(1, &r->flat_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->flat_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)sizeof r->flat, NULL, GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(RFlatVertex),
                          (const void *)offsetof(RFlatVertex, p));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(RFlatVertex),
                          (const void *)offsetof(RFlatVertex, c));

    static const float corners[8] = {-1, -1, 1, -1, 1, 1, -1, 1};
    glGenVertexArrays(1, &r->floor_vao);
    glBindVertexArray(r->floor_vao);
    glGenBuffers(1, &r->floor_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->floor_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)sizeof corners, corners, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, NULL);
    glBindVertexArray(0);
    rc = r_gl_check("setting up the renderer", e);
    if (rc)
        r_shutdown(r);
    return rc;
}

void r_shutdown(R *r)
{
    if (r->flat_vbo)
        glDeleteBuffers(1, &r->flat_vbo);
    if (r->flat_vao)
        glDeleteVertexArrays(1, &r->flat_vao);
    if (r->floor_vbo)
        glDeleteBuffers(1, &r->floor_vbo);
    if (r->floor_vao)
        glDeleteVertexArrays(1, &r->floor_vao);
    if (r->flat_program)
        glDeleteProgram(r->flat_program);
    if (r->floor_program)
        glDeleteProgram(r->floor_program);
    for (int k = 0; k < ARMMESH_KINDS; k++) {
        r_skin_mesh_free(&r->gpu[k]);
        armmesh_free(&r->mesh[k]);
    }
    r_skin_mesh_free(&r->dummy_gpu);
    skin_free(&r->dummy);
    r_target_free(&r->msaa_target);
    r_skinner_free(&r->skin);
    memset(r, 0, sizeof *r);
}

/* ---- Drawing ---- */

static ArmMeshKind r_mode_mesh(RMode mode)
{
    return mode == R_MODE_SEGMENTS ? ARMMESH_SEGMENTS
                                   : (mode == R_MODE_RIGID ? ARMMESH_RIGID_SKIN : ARMMESH_WEIGHTED);
}

/* body places the fighter (NULL: fighter space). */
static void r_arm_prepare(R *r, RArm *arm, RMode mode, const ArmRot *pose, const Mat4 *body)
{
    Mat4 world[RIG_NODES];
    DQuat dq[RIG_NODES];
    arm->kind = r_mode_mesh(mode);
    const Skin *skin = &r->mesh[arm->kind].skin;
    rig_world(r->rig, body, pose, world);
    skin_palette(skin, world, arm->palette);
    skin_palette_dq(arm->palette, skin->joint_count, dq);
    arm->slot = r_skin_slot_add(&r->skin, arm->palette, dq, skin->joint_count);
}

/* The arm in a render mode. color NULL: the mode's own colours (opaque);
 * else every part in that rgba (a ghost). */
static void r_draw_arm(R *r, const RArm *arm, RMode mode, const float *color, int tint_bone,
                       int heat_bone, int hit_zone)
{
    ArmMeshKind kind = arm->kind;
    const ArmMesh *mesh = &r->mesh[kind];
    const RSkinMesh *gpu = &r->gpu[kind];
    r_skin_slot_bind(&r->skin, arm->slot);
    RSkinning skinning =
        mode == R_MODE_RIGID ? R_SKIN_RIGID : (mode == R_MODE_DQS ? R_SKIN_DQS : R_SKIN_LBS);
    RShade shade = R_SHADE_PLAIN;
    int heat_joint = -1;
    const float *tint = r_tint;
    if (mode == R_MODE_WEIGHTS && !color) {
        shade = R_SHADE_HEAT;
        heat_joint = ARM_UPPER + heat_bone;
    } else if (hit_zone >= HURT_UPPER_ARM && hit_zone <= HURT_HAND) {
        shade = R_SHADE_TINT;
        heat_joint = hit_zone; /* an arm zone is its bone's index */
        tint = r_hit_tint;
    } else if (tint_bone >= 0 && !color) {
        shade = R_SHADE_TINT;
        heat_joint = ARM_UPPER + tint_bone;
    }
    for (int p = 0; p < mesh->skin.part_count; p++) {
        const SkinPart *part = &mesh->skin.part[p];
        int is_blade = part->joint == ARM_WEAPON;
        const float *c = color;
        if (!c)
            c = is_blade ? r_blade_color
                         : (kind == ARMMESH_SEGMENTS && part->joint >= ARM_UPPER
                                ? r_segment_color[part->joint - ARM_UPPER]
                                : r_skin_color);
        if (kind == ARMMESH_SEGMENTS && part->joint >= 0) {
            /* Figure 2: an object attached to a bone, moved by its matrix. */
            r_skin_set(&r->skin, R_SKIN_MODEL, &arm->palette[part->joint], c,
                       is_blade ? R_SHADE_PLAIN : shade, heat_joint, tint);
        } else {
            r_skin_set(&r->skin, skinning, NULL, c, is_blade ? R_SHADE_PLAIN : shade, heat_joint,
                       tint);
        }
        r_skin_draw(gpu, part->first_index, part->index_count);
    }
}

static Mat4 r_dummy_body(const RScene *s)
{
    return swing_opponent_body(s->opponent_m > 0.0f ? s->opponent_m : RULES_STANDARD_DISTANCE_M);
}

/* A body placed by body: its torso and head (the zone hit in red), then its
 * arm in mode (arm_color NULL: the mode's own colours). */
static void r_draw_figure(R *r, const Mat4 *body, const RArm *arm, RMode mode, int parts,
                          const float *body_color, const float *arm_color, int hit_zone)
{
    if (parts & R_PART_TORSO) {
        r_skin_set(&r->skin, R_SKIN_MODEL, body, hit_zone == HURT_TORSO ? r_hit_color : body_color,
                   R_SHADE_PLAIN, -1, NULL);
        r_skin_draw(&r->dummy_gpu, 0, r->dummy_torso_indices);
    }
    if (parts & R_PART_HEAD) {
        r_skin_set(&r->skin, R_SKIN_MODEL, body, hit_zone == HURT_HEAD ? r_hit_color : body_color,
                   R_SHADE_PLAIN, -1, NULL);
        r_skin_draw(&r->dummy_gpu, r->dummy_head_first, r->dummy_head_indices);
    }
    if (parts & R_PART_ARM)
        r_draw_arm(r, arm, mode, arm_color, -1, 0, hit_zone);
}

static void r_draw_dummy(R *r, const RScene *s, const RArm *arm)
{
    Mat4 body = r_dummy_body(s);
    r_draw_figure(r, &body, arm, R_MODE_WEIGHTED, R_PART_ALL, r_dummy_color, r_dummy_color,
                  s->opponent_hit_zone);
}

static void r_draw_body(R *r, const RScene *s)
{
    r_skin_set(&r->skin, R_SKIN_MODEL, NULL, r_body_color, R_SHADE_PLAIN, -1, NULL);
    r_skin_draw(&r->dummy_gpu, 0, r->dummy_torso_indices);
    if (s->body > 1)
        r_skin_draw(&r->dummy_gpu, r->dummy_head_first, r->dummy_head_indices);
}

static void r_draw_markers(R *r, const RScene *s)
{
    for (int i = 0; i < s->marker_count; i++) {
        const RMarker *m = &s->marker[i];
        Mat4 t = mat4_translation(m->at);
        Mat4 sc = mat4_scale(vec3_make(m->radius_m, m->radius_m, m->radius_m));
        Mat4 model = mat4_mul(&t, &sc);
        r_skin_set(&r->skin, R_SKIN_MODEL, &model, m->color, R_SHADE_PLAIN, -1, NULL);
        r_skin_draw(&r->dummy_gpu, r->sphere_first, r->sphere_indices);
    }
}

static void r_flat_put(RFlatVertex *v, Vec3 p, float red, float green, float blue, float alpha)
{
    v->p = p;
    v->c[0] = red;
    v->c[1] = green;
    v->c[2] = blue;
    v->c[3] = alpha;
}

static void r_flat_draw(R *r, GLenum prim, int count)
{
    if (count <= 0)
        return;
    glUseProgram(r->flat_program);
    glBindVertexArray(r->flat_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->flat_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)sizeof r->flat, NULL, GL_STREAM_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)((size_t)count * sizeof(RFlatVertex)), r->flat);
    glDrawArrays(prim, 0, count);
}

static void r_draw_lines(R *r, const RScene *s)
{
    int n = 0;
    for (int i = 0; i < s->line_count; i++) {
        const float *c = s->line[i].color;
        r_flat_put(&r->flat[n++], s->line[i].a, c[0], c[1], c[2], c[3]);
        r_flat_put(&r->flat[n++], s->line[i].b, c[0], c[1], c[2], c[3]);
    }
    r_flat_draw(r, GL_LINES, n);
}

static void r_draw_quads(R *r, const RScene *s)
{
    int n = 0;
    for (int i = 0; i < s->quad_count; i++) {
        const RQuad *q = &s->quad[i];
        const float *c = q->color;
        static const int tri[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; k++)
            r_flat_put(&r->flat[n++], q->p[tri[k]], c[0], c[1], c[2], c[3]);
    }
    r_flat_draw(r, GL_TRIANGLES, n);
}

static void r_draw_trail(R *r, const RScene *s)
{
    int count = s->trail_count < R_MAX_TRAIL ? s->trail_count : R_MAX_TRAIL;
    int now = s->trail_now < 0 ? 0 : (s->trail_now >= count ? count - 1 : s->trail_now);
    int n = 0;
    const float *c = s->trail_color;
    for (int k = 1; k < count; k++) {
        /* Swept: from faint at the oldest to strong at now; to come: faint. */
        float a0 = 0.08f, a1 = 0.08f;
        if (k <= now) {
            a0 = 0.12f + 0.6f * (float)(k - 1) / (float)now;
            a1 = 0.12f + 0.6f * (float)k / (float)now;
        }
        Vec3 o0 = s->trail_tip[k - 1], o1 = s->trail_tip[k];
        Vec3 i0 = vec3_lerp(o0, s->trail_base[k - 1], 1.0f / 3.0f);
        Vec3 i1 = vec3_lerp(o1, s->trail_base[k], 1.0f / 3.0f);
        r_flat_put(&r->flat[n++], i0, c[0], c[1], c[2], a0 * 0.3f);
        r_flat_put(&r->flat[n++], o0, c[0], c[1], c[2], a0);
        r_flat_put(&r->flat[n++], o1, c[0], c[1], c[2], a1);
        r_flat_put(&r->flat[n++], i0, c[0], c[1], c[2], a0 * 0.3f);
        r_flat_put(&r->flat[n++], o1, c[0], c[1], c[2], a1);
        r_flat_put(&r->flat[n++], i1, c[0], c[1], c[2], a1 * 0.3f);
    }
    r_flat_draw(r, GL_TRIANGLES, n);
}

static void r_draw_floor(R *r, const Mat4 *view_proj, Vec3 eye)
{
    glUseProgram(r->floor_program);
    glUniformMatrix4fv(r->floor_view_proj, 1, GL_FALSE, view_proj->m);
    glUniform1f(r->floor_half, R_FLOOR_HALF_M);
    glUniform3f(r->floor_eye, eye.x, eye.y, eye.z);
    glBindVertexArray(r->floor_vao);
    glDrawArrays(GL_TRIANGLE_FAN, 0, 4);
}

static void r_draw_scene(R *r, const RScene *s, const Cam *cam, int width, int height);

void r_draw(R *r, const RScene *s, const Cam *cam, int width, int height)
{
    GLint dest = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &dest);
    if (r->msaa > 1) {
        RTarget *t = &r->msaa_target;
        if (t->width != width || t->height != height || !t->fbo) {
            Err e;
            r_target_free(t);
            if (r_target_init_samples(t, width, height, r->msaa, &e))
                r->msaa = 0; /* the driver refuses: draw without */
        }
    }
    if (r->msaa > 1) {
        r_target_bind(&r->msaa_target);
        r_draw_scene(r, s, cam, width, height);
        r_target_resolve_to(&r->msaa_target, (GLuint)dest);
    } else {
        r_draw_scene(r, s, cam, width, height);
    }
}

static void r_draw_scene(R *r, const RScene *s, const Cam *cam, int width, int height)
{
    glViewport(0, 0, width, height);
    glClearColor(r_background[0], r_background[1], r_background[2], 1.0f);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    Mat4 vp = cam_view_proj(cam, height > 0 ? (float)width / (float)height : 1.0f);
    Vec3 eye = cam_eye(cam);

    if (!s->no_floor)
        r_draw_floor(r, &vp, eye);

    /* Every arm's palette first, in one upload. */
    RArm *arms = r->arms;
    RMode ghost_mode = s->mode == R_MODE_WEIGHTS ? R_MODE_WEIGHTED : s->mode;
    int ghosts = s->ghost_count < R_MAX_GHOSTS ? s->ghost_count : R_MAX_GHOSTS;
    r_skin_slots_begin(&r->skin);
    r_arm_prepare(r, &arms[0], s->mode, &s->arm, NULL);
    if (s->opponent) {
        ArmRot rest;
        Mat4 body = r_dummy_body(s);
        pose_to_rot(&r->rig->rest, &rest);
        r_arm_prepare(r, &arms[1], R_MODE_WEIGHTED, &rest, &body);
    }
    for (int g = 0; g < ghosts; g++)
        r_arm_prepare(r, &arms[2 + g], ghost_mode, &s->ghost[g].pose, NULL);
    int fighters = s->fighter_count < R_MAX_FIGHTERS ? s->fighter_count : R_MAX_FIGHTERS;
    RArm *fighter_arms = &arms[2 + R_MAX_GHOSTS];
    for (int f = 0; f < fighters; f++)
        r_arm_prepare(r, &fighter_arms[f], s->fighter[f].mode, &s->fighter[f].arm,
                      &s->fighter[f].body);
    r_skin_slots_upload(&r->skin);

    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    r_skin_begin(&r->skin, &vp, eye);
    if (s->body)
        r_draw_body(r, s);
    if (s->opponent)
        r_draw_dummy(r, s, &arms[1]);
    if (!s->hide_arm)
        r_draw_arm(r, &arms[0], s->mode, NULL, s->tint_bone, s->heat_bone, -1);
    for (int f = 0; f < fighters; f++) {
        const RFighter *fi = &s->fighter[f];
        r_draw_figure(r, &fi->body, &fighter_arms[f], fi->mode, fi->parts, fi->body_color, NULL,
                      fi->hit_zone);
    }
    r_draw_markers(r, s);

    /* Ghosts: each one's nearest surface only (a depth pass, then colour where
     * the depth matches), so a ghost reads as one translucent arm. */
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    for (int g = 0; g < ghosts; g++) {
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        r_draw_arm(r, &arms[2 + g], ghost_mode, s->ghost[g].color, -1, 0, -1);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_FALSE);
        r_draw_arm(r, &arms[2 + g], ghost_mode, s->ghost[g].color, -1, 0, -1);
        glDepthMask(GL_TRUE);
    }

    glDisable(GL_CULL_FACE);
    glDepthMask(GL_FALSE);
    glUseProgram(r->flat_program);
    glUniformMatrix4fv(r->flat_view_proj, 1, GL_FALSE, vp.m);
    r_draw_trail(r, s);
    r_draw_quads(r, s);
    if (s->lines_on_top)
        glDisable(GL_DEPTH_TEST);
    r_draw_lines(r, s);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glBindVertexArray(0);
    glUseProgram(0);
}
