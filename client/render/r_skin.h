/* r_skin: skinned meshes on the GPU. A Skin (common/skin/skin.h) goes up as its
 * four streams packed in one buffer at skin_stream_offsets, the very bytes
 * the CPU kernels read: positions and normals as vec3 floats, joints as a
 * uvec4 of bytes (glVertexAttribIPointer), weights as a normalised unorm16
 * vec4. data/shaders/arm.vert skins them with the palettes of skin_palette
 * and skin_palette_dq, uploaded to two std140 uniform blocks (SkinPalette,
 * SkinPaletteDq) at binding points R_SKIN_UBO_MAT and R_SKIN_UBO_DQ.
 *
 * A frame's palettes go up together (r_skin_slot_add for each arm, then
 * r_skin_slots_upload) and each draw binds its own range of the blocks
 * (r_skin_slot_bind): rewriting one small buffer between draws would make a
 * driver wait for the draws before it (llvmpipe flushes its whole scene).
 *
 * r_skin_feedback runs the same vertex shader with the rasteriser off and
 * reads the skinned world positions and normals back through transform
 * feedback: the tests compare them with the CPU's, the benchmark times them.
 *
 * Needs a current GL 3.3 context. The RSkinner owns its programs and blocks,
 * an RSkinMesh its buffers; each has a matching free.
 */
#ifndef FIGHT_R_SKIN_H
#define FIGHT_R_SKIN_H

#include "base/err.h"
#include "skin/skin.h"

#include <epoxy/gl.h>

#define R_SKIN_UBO_MAT 0
#define R_SKIN_UBO_DQ 1
/* Palettes a frame can hold: every arm drawn (the fighter's, the dummy's,
 * each ghost) has one, all uploaded at once. */
#define R_SKIN_SLOTS 40

/* How arm.vert carries a vertex (its u_skinning). */
typedef enum RSkinning {
    R_SKIN_MODEL = 0, /* u_model only: rigid parts and unskinned meshes */
    R_SKIN_RIGID = 1,
    R_SKIN_LBS = 2,
    R_SKIN_DQS = 3
} RSkinning;

/* How lit.frag colours (its u_shade). */
typedef enum RShade { R_SHADE_PLAIN = 0, R_SHADE_TINT = 1, R_SHADE_HEAT = 2 } RShade;

typedef struct RSkinMesh {
    GLuint vao, vbo, ibo;
    int vertex_count, index_count;
} RSkinMesh;

typedef struct RSkinUniforms {
    GLint skinning, model, view_proj, heat_joint, color, tint, shade, eye;
} RSkinUniforms;

typedef struct RSkinner {
    GLuint program;  /* arm.vert + lit.frag */
    GLuint feedback; /* the same, capturing v_position and v_normal */
    RSkinUniforms u, fu;
    GLuint ubo_mat, ubo_dq;
    size_t mat_stride, dq_stride; /* bytes per slot: the blocks, rounded to the offset alignment */
    int slot_count;
    unsigned char *stage_mat, *stage_dq; /* R_SKIN_SLOTS slots each */
    GLuint tf_buffer[2];                 /* positions, normals; grown as needed */
    size_t tf_bytes;
    GLuint query;
} RSkinner;

int r_skinner_init(RSkinner *r, Err *e);
void r_skinner_free(RSkinner *r);

int r_skin_mesh_upload(RSkinMesh *m, const Skin *s, Err *e);
void r_skin_mesh_free(RSkinMesh *m);

/* Uploads n palette matrices and, when dq is not NULL, their dual quaternions,
 * as the only slot (the tests and the benchmark's one mesh). */
void r_skin_palette(RSkinner *r, const Mat4 *palette, const DQuat *dq, int n);

/* A frame's palettes: start, add each (the slot's index, or -1 when full),
 * upload them all, then bind one before each draw. */
void r_skin_slots_begin(RSkinner *r);
int r_skin_slot_add(RSkinner *r, const Mat4 *palette, const DQuat *dq, int n);
void r_skin_slots_upload(RSkinner *r);
void r_skin_slot_bind(RSkinner *r, int slot);

/* Binds the draw program and sets the uniforms every draw shares. */
void r_skin_begin(RSkinner *r, const Mat4 *view_proj, Vec3 eye);
/* Per-draw settings: how vertices are carried, the model matrix (NULL: the
 * identity), the colour (rgba), the shade with its joint and tint. */
void r_skin_set(RSkinner *r, RSkinning skinning, const Mat4 *model, const float color[4],
                RShade shade, int heat_joint, const float tint[3]);
/* Draws index_count indices from first_index (triangles). */
void r_skin_draw(const RSkinMesh *m, int first_index, int index_count);

/* Skins every vertex of m on the GPU (with the palette already uploaded) and
 * reads the world positions and normals back into out_position/out_normal
 * (m->vertex_count each; out_normal may be NULL). ERR_INTERNAL when GL fails
 * or captures another count. */
int r_skin_feedback(RSkinner *r, const RSkinMesh *m, RSkinning skinning, Vec3 *out_position,
                    Vec3 *out_normal, Err *e);
/* The same without the read-back (the benchmark's measure of the skinning
 * alone); glFinish'ed before it returns. */
int r_skin_feedback_run(RSkinner *r, const RSkinMesh *m, RSkinning skinning, Err *e);

#endif
