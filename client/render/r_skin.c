/* r_skin: skinned meshes on the GPU, their palettes and the transform
 * feedback read-back (see r_skin.h). */
#include "render/r_skin.h"

#include "sim/mat4.h"
#include "base/mem.h"
#include "render/r_gl.h"

#include <string.h>

#define R_SKIN_MAT_BYTES (SKIN_MAX_JOINTS * sizeof(Mat4))
#define R_SKIN_DQ_BYTES (SKIN_MAX_JOINTS * sizeof(DQuat))

static void r_skin_uniforms(GLuint p, RSkinUniforms *u)
{
    u->skinning = glGetUniformLocation(p, "u_skinning");
    u->model = glGetUniformLocation(p, "u_model");
    u->view_proj = glGetUniformLocation(p, "u_view_proj");
    u->heat_joint = glGetUniformLocation(p, "u_heat_joint");
    u->color = glGetUniformLocation(p, "u_color");
    u->tint = glGetUniformLocation(p, "u_tint");
    u->shade = glGetUniformLocation(p, "u_shade");
    u->eye = glGetUniformLocation(p, "u_eye");
}

static int r_skin_blocks(GLuint p, Err *e)
{
    int rc = r_gl_bind_block(p, "SkinPalette", R_SKIN_UBO_MAT, e);
    if (!rc)
        rc = r_gl_bind_block(p, "SkinPaletteDq", R_SKIN_UBO_DQ, e);
    return rc;
}

int r_skinner_init(RSkinner *r, Err *e)
{
    memset(r, 0, sizeof *r);
    static const char *const varyings[2] = {"v_position", "v_normal"};
    int rc = r_gl_program("arm.vert", "lit.frag", NULL, 0, &r->program, e);
    if (!rc)
        rc = r_gl_program("arm.vert", "lit.frag", varyings, 2, &r->feedback, e);
    if (!rc)
        rc = r_skin_blocks(r->program, e);
    if (!rc)
        rc = r_skin_blocks(r->feedback, e);
    if (rc) {
        r_skinner_free(r);
        return rc;
    }
    r_skin_uniforms(r->program, &r->u);
    r_skin_uniforms(r->feedback, &r->fu);
    GLint align = 256;
    glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &align);
    size_t a = align > 0 ? (size_t)align : 256;
    r->mat_stride = (R_SKIN_MAT_BYTES + a - 1) / a * a;
    r->dq_stride = (R_SKIN_DQ_BYTES + a - 1) / a * a;
    r->stage_mat = mem_calloc(R_SKIN_SLOTS, r->mat_stride);
    r->stage_dq = mem_calloc(R_SKIN_SLOTS, r->dq_stride);
    if (!r->stage_mat || !r->stage_dq) {
        r_skinner_free(r);
        return err_set(e, ERR_NOMEM, "out of memory for the palettes");
    }
    glGenBuffers(1, &r->ubo_mat);
    glBindBuffer(GL_UNIFORM_BUFFER, r->ubo_mat);
    glBufferData(GL_UNIFORM_BUFFER, (GLsizeiptr)(R_SKIN_SLOTS * r->mat_stride), NULL,
                 GL_DYNAMIC_DRAW);
    glGenBuffers(1, &r->ubo_dq);
    glBindBuffer(GL_UNIFORM_BUFFER, r->ubo_dq);
    glBufferData(GL_UNIFORM_BUFFER, (GLsizeiptr)(R_SKIN_SLOTS * r->dq_stride), NULL,
                 GL_DYNAMIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
    r_skin_slot_bind(r, 0);
    glGenQueries(1, &r->query);
    return r_gl_check("setting up the skinning shaders", e);
}

void r_skinner_free(RSkinner *r)
{
    if (r->program)
        glDeleteProgram(r->program);
    if (r->feedback)
        glDeleteProgram(r->feedback);
    if (r->ubo_mat)
        glDeleteBuffers(1, &r->ubo_mat);
    if (r->ubo_dq)
        glDeleteBuffers(1, &r->ubo_dq);
    if (r->tf_buffer[0])
        glDeleteBuffers(2, r->tf_buffer);
    mem_free(r->stage_mat);
    mem_free(r->stage_dq);
    if (r->query)
        glDeleteQueries(1, &r->query);
    memset(r, 0, sizeof *r);
}

int r_skin_mesh_upload(RSkinMesh *m, const Skin *s, Err *e)
{
    memset(m, 0, sizeof *m);
    size_t off[4], total;
    skin_stream_offsets(s->vertex_count, off, &total);
    size_t n = (size_t)s->vertex_count;
    glGenVertexArrays(1, &m->vao);
    glBindVertexArray(m->vao);
    glGenBuffers(1, &m->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, m->vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)total, NULL, GL_STATIC_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, (GLintptr)off[0], (GLsizeiptr)(n * sizeof(Vec3)), s->position);
    glBufferSubData(GL_ARRAY_BUFFER, (GLintptr)off[1], (GLsizeiptr)(n * sizeof(Vec3)), s->normal);
    glBufferSubData(GL_ARRAY_BUFFER, (GLintptr)off[2], (GLsizeiptr)(n * SKIN_MAX_INFLUENCES),
                    s->joints);
    glBufferSubData(GL_ARRAY_BUFFER, (GLintptr)off[3],
                    (GLsizeiptr)(n * SKIN_MAX_INFLUENCES * sizeof(uint16_t)), s->weights);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, (const void *)off[0]);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, (const void *)off[1]);
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 4, GL_UNSIGNED_BYTE, 0, (const void *)off[2]);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_UNSIGNED_SHORT, GL_TRUE, 0, (const void *)off[3]);
    if (s->index_count > 0) {
        glGenBuffers(1, &m->ibo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m->ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     (GLsizeiptr)((size_t)s->index_count * sizeof(uint32_t)), s->index,
                     GL_STATIC_DRAW);
    }
    glBindVertexArray(0);
    m->vertex_count = s->vertex_count;
    m->index_count = s->index_count;
    int rc = r_gl_check("uploading a skinned mesh", e);
    if (rc)
        r_skin_mesh_free(m);
    return rc;
}

void r_skin_mesh_free(RSkinMesh *m)
{
    if (m->ibo)
        glDeleteBuffers(1, &m->ibo);
    if (m->vbo)
        glDeleteBuffers(1, &m->vbo);
    if (m->vao)
        glDeleteVertexArrays(1, &m->vao);
    memset(m, 0, sizeof *m);
}

void r_skin_slots_begin(RSkinner *r)
{
    r->slot_count = 0;
}

int r_skin_slot_add(RSkinner *r, const Mat4 *palette, const DQuat *dq, int n)
{
    if (r->slot_count >= R_SKIN_SLOTS || n < 0 || n > SKIN_MAX_JOINTS)
        return -1;
    int slot = r->slot_count++;
    memcpy(r->stage_mat + (size_t)slot * r->mat_stride, palette, (size_t)n * sizeof(Mat4));
    if (dq)
        memcpy(r->stage_dq + (size_t)slot * r->dq_stride, dq, (size_t)n * sizeof(DQuat));
    return slot;
}

void r_skin_slots_upload(RSkinner *r)
{
    if (r->slot_count == 0)
        return;
    /* A fresh store each frame: the driver need not wait for last frame's draws. */
    glBindBuffer(GL_UNIFORM_BUFFER, r->ubo_mat);
    glBufferData(GL_UNIFORM_BUFFER, (GLsizeiptr)(R_SKIN_SLOTS * r->mat_stride), NULL,
                 GL_DYNAMIC_DRAW);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, (GLsizeiptr)((size_t)r->slot_count * r->mat_stride),
                    r->stage_mat);
    glBindBuffer(GL_UNIFORM_BUFFER, r->ubo_dq);
    glBufferData(GL_UNIFORM_BUFFER, (GLsizeiptr)(R_SKIN_SLOTS * r->dq_stride), NULL,
                 GL_DYNAMIC_DRAW);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, (GLsizeiptr)((size_t)r->slot_count * r->dq_stride),
                    r->stage_dq);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
}

void r_skin_slot_bind(RSkinner *r, int slot)
{
    if (slot < 0)
        slot = 0;
    glBindBufferRange(GL_UNIFORM_BUFFER, R_SKIN_UBO_MAT, r->ubo_mat,
                      (GLintptr)((size_t)slot * r->mat_stride), (GLsizeiptr)R_SKIN_MAT_BYTES);
    glBindBufferRange(GL_UNIFORM_BUFFER, R_SKIN_UBO_DQ, r->ubo_dq,
                      (GLintptr)((size_t)slot * r->dq_stride), (GLsizeiptr)R_SKIN_DQ_BYTES);
}

void r_skin_palette(RSkinner *r, const Mat4 *palette, const DQuat *dq, int n)
{
    r_skin_slots_begin(r);
    r_skin_slot_add(r, palette, dq, n);
    r_skin_slots_upload(r);
    r_skin_slot_bind(r, 0);
}

void r_skin_begin(RSkinner *r, const Mat4 *view_proj, Vec3 eye)
{
    glUseProgram(r->program);
    glUniformMatrix4fv(r->u.view_proj, 1, GL_FALSE, view_proj->m);
    glUniform3f(r->u.eye, eye.x, eye.y, eye.z);
}

static void r_skin_set_on(const RSkinUniforms *u, RSkinning skinning, const Mat4 *model,
                          const float color[4], RShade shade, int heat_joint, const float tint[3])
{
    Mat4 id = mat4_identity();
    glUniform1i(u->skinning, (GLint)skinning);
    glUniformMatrix4fv(u->model, 1, GL_FALSE, (model ? model : &id)->m);
    if (color)
        glUniform4fv(u->color, 1, color);
    glUniform1i(u->shade, (GLint)shade);
    glUniform1i(u->heat_joint, heat_joint);
    if (tint)
        glUniform3fv(u->tint, 1, tint);
}

void r_skin_set(RSkinner *r, RSkinning skinning, const Mat4 *model, const float color[4],
                RShade shade, int heat_joint, const float tint[3])
{
    r_skin_set_on(&r->u, skinning, model, color, shade, heat_joint, tint);
}

void r_skin_draw(const RSkinMesh *m, int first_index, int index_count)
{
    glBindVertexArray(m->vao);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT,
                   (const void *)((size_t)first_index * sizeof(uint32_t)));
}

static int r_skin_feedback_pass(RSkinner *r, const RSkinMesh *m, RSkinning skinning, Err *e)
{
    size_t bytes = (size_t)m->vertex_count * sizeof(Vec3);
    if (!r->tf_buffer[0])
        glGenBuffers(2, r->tf_buffer);
    if (bytes > r->tf_bytes) {
        for (int k = 0; k < 2; k++) {
            glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, r->tf_buffer[k]);
            glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, (GLsizeiptr)bytes, NULL, GL_STREAM_READ);
        }
        r->tf_bytes = bytes;
    }
    glUseProgram(r->feedback);
    Mat4 id = mat4_identity();
    glUniformMatrix4fv(r->fu.view_proj, 1, GL_FALSE, id.m);
    r_skin_set_on(&r->fu, skinning, NULL, NULL, R_SHADE_PLAIN, -1, NULL);
    for (int k = 0; k < 2; k++)
        glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, (GLuint)k, r->tf_buffer[k], 0,
                          (GLsizeiptr)bytes);
    glEnable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(m->vao);
    glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, r->query);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, m->vertex_count);
    glEndTransformFeedback();
    glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    glDisable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(0);
    GLuint written = 0;
    glGetQueryObjectuiv(r->query, GL_QUERY_RESULT, &written);
    int rc = r_gl_check("skinning through transform feedback", e);
    if (!rc && (int)written != m->vertex_count)
        rc = err_set(e, ERR_INTERNAL, "transform feedback captured %u of %d vertices", written,
                     m->vertex_count);
    return rc;
}

int r_skin_feedback_run(RSkinner *r, const RSkinMesh *m, RSkinning skinning, Err *e)
{
    int rc = r_skin_feedback_pass(r, m, skinning, e);
    glFinish();
    return rc;
}

int r_skin_feedback(RSkinner *r, const RSkinMesh *m, RSkinning skinning, Vec3 *out_position,
                    Vec3 *out_normal, Err *e)
{
    int rc = r_skin_feedback_pass(r, m, skinning, e);
    if (rc)
        return rc;
    size_t bytes = (size_t)m->vertex_count * sizeof(Vec3);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, r->tf_buffer[0]);
    glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, (GLsizeiptr)bytes, out_position);
    if (out_normal) {
        glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, r->tf_buffer[1]);
        glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, (GLsizeiptr)bytes, out_normal);
    }
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    return r_gl_check("reading back the transform feedback", e);
}
