/* r_scene: the 3D view every mode draws: the floor and its grid, the
 * fighter's skinned arm in one of the render modes, the ghosts of a swing,
 * the blade tip's trail as a ribbon, markers, lines, and the dummy opponent.
 *
 * A mode describes what to draw in an RScene (plain data, zero is "nothing"),
 * and r_draw draws it for a camera into the bound framebuffer. Render modes
 * (the column's figures and two more):
 *
 *   segments  a rigid object per bone, each drawn with its palette matrix
 *             as the model matrix (figure 2)
 *   rigid     the one skin, every vertex 100% to one bone (figure 3)
 *   weighted  the skin weighted across the joints, linear blend (figure 4)
 *   dqs       the weighted skin, dual-quaternion blend
 *   weights   the weighted skin coloured by the weight of one bone (a heat
 *             map: blue 0, green, yellow, red 1)
 *
 * Fighter space, metres; the fighter at the origin facing -Z, the opponent at
 * z = -distance facing +Z. Fight mode places its two fighters in the world
 * instead (RScene.fighter, each with its body matrix), with the hitbox
 * overlay's capsules as lines and its swept blade as translucent quads. Needs a current GL 3.3
 * context; R owns its GL objects and the arm meshes (r_init, r_shutdown).
 */
#ifndef FIGHT_R_SCENE_H
#define FIGHT_R_SCENE_H

#include "skin/armmesh.h"
#include "render/cam.h"
#include "render/r_skin.h"
#include "render/r_target.h"
#include "sim/rig.h"

#define R_MAX_GHOSTS 24
#define R_MAX_TRAIL 512
#define R_MAX_MARKERS 64
#define R_MAX_LINES 1024 /* line segments */
#define R_MAX_QUADS 512  /* translucent quads (the hitbox overlay's swept blade) */
#define R_MAX_FIGHTERS 2 /* fighters placed in the world (fight mode) */

typedef enum RMode {
    R_MODE_SEGMENTS = 0,
    R_MODE_RIGID,
    R_MODE_WEIGHTED,
    R_MODE_DQS,
    R_MODE_WEIGHTS,
    R_MODES
} RMode;

typedef struct RGhost {
    ArmRot pose;
    float color[4]; /* rgba; alpha well below 1 */
} RGhost;

typedef struct RMarker {
    Vec3 at;
    float radius_m;
    float color[4];
} RMarker;

typedef struct RLine {
    Vec3 a, b;
    float color[4];
} RLine;

typedef struct RQuad {
    Vec3 p[4]; /* in order around it */
    float color[4];
} RQuad;

/* What of a fighter to draw (RFighter.parts). */
enum { R_PART_ARM = 1, R_PART_TORSO = 2, R_PART_HEAD = 4, R_PART_ALL = 7 };

/* A fighter anywhere in the world, posed: fight mode's two. */
typedef struct RFighter {
    Mat4 body; /* placement (match_body) */
    ArmRot arm;
    RMode mode;          /* how the arm is drawn */
    int parts;           /* R_PART_*: first person leaves out the player's own head */
    float body_color[4]; /* torso and head */
    int hit_zone;        /* HURT_* drawn in red (a hit just landed), or -1 */
} RFighter;

typedef struct RScene {
    RMode mode;
    ArmRot arm;
    int hide_arm;
    int tint_bone; /* ARM_* bone drawn tinted (the selected one), or -1 */
    int heat_bone; /* ARM_* bone whose weights the heat map shows */
    int ghost_count;
    RGhost ghost[R_MAX_GHOSTS];
    /* The trail: the blade at successive moments; the ribbon runs from the
     * tip a third of the way down the blade. Samples 0 .. trail_now are the
     * part already swept, drawn brighter toward the newest; the rest (still to
     * come) faintly. */
    int trail_count;
    int trail_now;
    Vec3 trail_base[R_MAX_TRAIL], trail_tip[R_MAX_TRAIL];
    float trail_color[3];
    int marker_count;
    RMarker marker[R_MAX_MARKERS];
    int line_count;
    RLine line[R_MAX_LINES];
    int quad_count;
    RQuad quad[R_MAX_QUADS];
    int lines_on_top;  /* lines are not hidden by surfaces (the hitbox overlay) */
    int fighter_count; /* fighters in the world, beside (or instead of) the arm above */
    RFighter fighter[R_MAX_FIGHTERS];
    int body;              /* the fighter's own body: 0 none, 1 torso, 2 torso and head */
    int opponent;          /* draw the dummy */
    float opponent_m;      /* its distance; 0 means RULES_STANDARD_DISTANCE_M */
    int opponent_hit_zone; /* HURT_* drawn in red, or -1 */
    int no_floor;
} RScene;

typedef struct RFlatVertex {
    Vec3 p;
    float c[4];
} RFlatVertex;

/* An arm to draw this frame: its mesh, its palette and the palette's slot
 * among the frame's (all uploaded before the first draw). */
typedef struct RArm {
    ArmMeshKind kind;
    int slot;
    Mat4 palette[RIG_NODES];
} RArm;

typedef struct R {
    const Rig *rig;
    RSkinner skin;
    ArmMesh mesh[ARMMESH_KINDS];
    RSkinMesh gpu[ARMMESH_KINDS];
    Skin dummy; /* the opponent's torso and head, and a unit sphere for markers */
    RSkinMesh dummy_gpu;
    int dummy_torso_indices, dummy_head_first, dummy_head_indices, sphere_first, sphere_indices;
    GLuint flat_program, floor_program;
    GLint flat_view_proj, floor_view_proj, floor_half, floor_eye;
    GLuint flat_vao, flat_vbo, floor_vao, floor_vbo;
    RFlatVertex flat[6 * R_MAX_TRAIL + 2 * R_MAX_LINES];
    /* This frame's: the fighter's, the dummy's, the ghosts, the fighters'. */
    RArm arms[R_MAX_GHOSTS + 2 + R_MAX_FIGHTERS];
    int msaa;            /* samples to antialias with in a framebuffer of R's own (0: none) */
    RTarget msaa_target; /* that framebuffer, resized with the view */
} R;

/* "segments", "rigid", "weighted", "dqs", "weights"; r_mode_find gives
 * R_MODES for any other name. */
const char *r_mode_name(RMode mode);
RMode r_mode_find(const char *name);

/* Builds the arm meshes for rig (kept by pointer: it must outlive R), the
 * dummy, the shaders. ERR_INTERNAL with the driver's words if a shader fails. */
int r_init(R *r, const Rig *rig, Err *e);
void r_shutdown(R *r);

/* Clears and draws the scene into the bound framebuffer's viewport of
 * width x height pixels (the aspect is theirs). With msaa set, it is drawn
 * multisampled into R's own framebuffer and resolved into the bound one. */
void r_draw(R *r, const RScene *scene, const Cam *cam, int width, int height);

/* An empty scene: the arm at rest in weighted mode, no ghosts, no trail. */
void r_scene_init(RScene *s, const Rig *rig);
/* Appends a line, a marker or a quad (silently ignored when full). */
void r_scene_line(RScene *s, Vec3 a, Vec3 b, const float color[4]);
void r_scene_marker(RScene *s, Vec3 at, float radius_m, const float color[4]);
void r_scene_quad(RScene *s, Vec3 a, Vec3 b, Vec3 c, Vec3 d, const float color[4]);
/* A capsule's outline in lines: rings at both ends and the middle, and four
 * lines along it (the hitbox overlay). */
void r_scene_capsule(RScene *s, const Capsule *c, const float color[4]);

#endif
