/* cl_render: `fight render`, an attack drawn headless into a PNG: a hidden
 * window for the GL context, an offscreen framebuffer of the size asked for,
 * the scene ed_scene builds (as the editor shows it), stb_image_write. The
 * README's pictures and the golden-image tests are made with it. */
#include "app/cl.h"

#include "editor/ed_scene.h"
#include "render/win.h"
#include "base/mem.h"
#include "render/r_target.h"

#include <stdlib.h>
#include <string.h>

#define RENDER_DEFAULT_W 640
#define RENDER_DEFAULT_H 360

typedef struct RenderArgs {
    const char *attack, *out;
    float blend;
    int have_blend;
    RMode mode;
    CamKind camera;
    int width, height;
    EdScene view;
    int interp; /* -1: the attack's own */
    float yaw, pitch, distance;
    int have_yaw, have_pitch, have_distance, have_target;
    Vec3 target;
} RenderArgs;

static int render_parse(int argc, char **argv, RenderArgs *a)
{
    memset(a, 0, sizeof *a);
    a->mode = R_MODE_WEIGHTED;
    a->camera = CAM_ORBIT;
    a->width = RENDER_DEFAULT_W;
    a->height = RENDER_DEFAULT_H;
    a->interp = -1;
    a->view.heat_bone = ARM_LOWER;
    a->view.tint_bone = -1;
    for (int i = 0; i < argc; i++) {
        const char *o = argv[i], *v = NULL;
        if (strcmp(o, "--ghosts") == 0 || strcmp(o, "--trail") == 0 ||
            strcmp(o, "--opponent") == 0 || strcmp(o, "--compare") == 0) {
            if (o[2] == 'g') {
                a->view.ghosts = 1;
                a->view.inbetweens = ED_SCENE_INBETWEENS;
            } else if (o[2] == 't') {
                a->view.trail = 1;
            } else if (o[2] == 'o') {
                a->view.opponent = 1;
            } else {
                a->view.compare = 1;
                if (!a->view.inbetweens)
                    a->view.inbetweens = ED_SCENE_INBETWEENS;
            }
            continue;
        }
        if (o[0] != '-' || !o[1]) {
            fprintf(stderr, "fight render: unexpected argument \"%s\" (see fight render --help)\n",
                    o);
            return -1;
        }
        if (!(v = cl_option_value(argc, argv, &i)))
            return -1;
        if (strcmp(o, "--attack") == 0) {
            a->attack = v;
        } else if (strcmp(o, "--out") == 0) {
            a->out = v;
        } else if (strcmp(o, "--blend") == 0) {
            if (cl_parse_float(v, "--blend", 0.0f, 1.0f, &a->blend))
                return -1;
            a->have_blend = 1;
        } else if (strcmp(o, "--mode") == 0) {
            if ((a->mode = r_mode_find(v)) == R_MODES) {
                fprintf(stderr,
                        "fight render: --mode \"%s\" is not segments, rigid, weighted, dqs or "
                        "weights\n",
                        v);
                return -1;
            }
        } else if (strcmp(o, "--camera") == 0) {
            if ((a->camera = cam_kind_find(v)) == CAM_KINDS) {
                fprintf(stderr, "fight render: --camera \"%s\" is not orbit or first-person\n", v);
                return -1;
            }
        } else if (strcmp(o, "--size") == 0) {
            if (cl_parse_size(v, "--size", 16, R_TARGET_MAX_SIZE, &a->width, &a->height))
                return -1;
        } else if (strcmp(o, "--inbetweens") == 0) {
            if (cl_parse_int(v, "--inbetweens", 0, ED_SWING_MAX_GHOSTS, &a->view.inbetweens))
                return -1;
        } else if (strcmp(o, "--interp") == 0) {
            Interp m;
            if (pose_interp_find(v, &m)) {
                fprintf(stderr, "fight render: --interp \"%s\" is not slerp or nlerp\n", v);
                return -1;
            }
            a->interp = (int)m;
        } else if (strcmp(o, "--bone") == 0) {
            if ((a->view.heat_bone = pose_bone_find(v)) < 0) {
                fprintf(stderr, "fight render: --bone \"%s\" is not upper_arm, lower_arm or hand\n",
                        v);
                return -1;
            }
        } else if (strcmp(o, "--yaw") == 0) {
            if (cl_parse_float(v, "--yaw", -360.0f, 360.0f, &a->yaw))
                return -1;
            a->have_yaw = 1;
        } else if (strcmp(o, "--pitch") == 0) {
            if (cl_parse_float(v, "--pitch", -CAM_MAX_PITCH_DEG, CAM_MAX_PITCH_DEG, &a->pitch))
                return -1;
            a->have_pitch = 1;
        } else if (strcmp(o, "--target") == 0) {
            char *comma1 = strchr(v, ','), *comma2 = comma1 ? strchr(comma1 + 1, ',') : NULL;
            char part[3][32] = {"", "", ""};
            if (comma1 && comma2 && comma1 - v < 32 && comma2 - comma1 < 33 &&
                strlen(comma2 + 1) < 32) {
                memcpy(part[0], v, (size_t)(comma1 - v));
                memcpy(part[1], comma1 + 1, (size_t)(comma2 - comma1 - 1));
                strcpy(part[2], comma2 + 1);
            }
            if (!comma2 || cl_parse_float(part[0], "--target x", -10.0f, 10.0f, &a->target.x) ||
                cl_parse_float(part[1], "--target y", -10.0f, 10.0f, &a->target.y) ||
                cl_parse_float(part[2], "--target z", -10.0f, 10.0f, &a->target.z)) {
                if (!comma2)
                    fprintf(stderr, "fight render: --target \"%s\" is not X,Y,Z in metres\n", v);
                return -1;
            }
            a->have_target = 1;
        } else if (strcmp(o, "--distance") == 0) {
            if (cl_parse_float(v, "--distance", CAM_MIN_DISTANCE_M, CAM_MAX_DISTANCE_M,
                               &a->distance))
                return -1;
            a->have_distance = 1;
        } else {
            fprintf(stderr, "fight render: unknown option \"%s\" (see fight render --help)\n", o);
            return -1;
        }
    }
    if (!a->attack || !a->out || !a->have_blend) {
        fprintf(stderr, "fight render: %s is missing (see fight render --help)\n",
                !a->attack ? "--attack FILE" : (!a->out ? "--out FILE.png" : "--blend T"));
        return -1;
    }
    a->view.mode = a->mode;
    a->view.body = a->camera == CAM_FIRST_PERSON ? 0 : 2;
    a->view.blend = a->blend;
    a->view.trail_s = a->blend;
    return 0;
}

/* Draws the attack as the arguments say into rgba (width * height * 4). */
static int render_draw(const Rig *rig, const Attack *attack, const RenderArgs *a, uint8_t *rgba,
                       Err *e)
{
    R *r = mem_calloc(1, sizeof *r);
    RScene *scene = mem_calloc(1, sizeof *scene);
    EdSwing *swing = mem_calloc(1, sizeof *swing);
    int rc = !r || !scene || !swing ? err_set(e, ERR_NOMEM, "out of memory") : ERR_OK;
    RTarget target;
    memset(&target, 0, sizeof target);
    if (!rc)
        rc = r_init(r, rig, e);
    if (!rc && (rc = r_target_init(&target, a->width, a->height, e)))
        r_shutdown(r);
    if (!rc) {
        AttackStats stats;
        attack_stats(rig, attack, NULL, &stats);
        ed_swing_sample(rig, attack, attack->interp, &stats, swing);
        r_scene_init(scene, rig);
        ed_scene_swing(scene, rig, attack, swing, &a->view);
        Cam cam;
        if (a->camera == CAM_FIRST_PERSON)
            cam_first_person_default(&cam, rig->shoulder);
        else
            cam_orbit_default(&cam, RULES_STANDARD_DISTANCE_M);
        if (a->have_yaw)
            cam.yaw_deg = a->yaw;
        if (a->have_pitch)
            cam.pitch_deg = a->pitch;
        if (a->have_distance)
            cam.distance_m = a->distance;
        if (a->have_target)
            cam.target = a->target;
        r_target_bind(&target);
        r_draw(r, scene, &cam, a->width, a->height);
        rc = r_target_read(&target, rgba, e);
        r_target_free(&target);
        r_shutdown(r);
    }
    mem_free(swing);
    mem_free(scene);
    mem_free(r);
    return rc;
}

static int render_run(const ClRun *run, int argc, char **argv)
{
    (void)run;
    RenderArgs a;
    if (render_parse(argc, argv, &a))
        return 2;
    Rig rig;
    Attack attack;
    Err e;
    if (rig_load_builtin(&rig, &e) || attack_load_file(&rig, a.attack, &attack, &e)) {
        fprintf(stderr, "fight render: %s\n", e.msg);
        return 1;
    }
    if (a.interp >= 0)
        attack.interp = (Interp)a.interp;
    Win win;
    WinDesc desc = {
        .title = "Fight (render)", .width = 64, .height = 64, .hidden = 1, .samples = -1};
    if (win_open(&win, &desc, &e)) {
        fprintf(stderr, "fight render: %s\n", e.msg);
        return 1;
    }
    uint8_t *rgba = mem_alloc((size_t)a.width * (size_t)a.height * 4);
    int rc = rgba ? render_draw(&rig, &attack, &a, rgba, &e)
                  : err_set(&e, ERR_NOMEM, "out of memory for a %dx%d image", a.width, a.height);
    win_close(&win);
    if (!rc)
        rc = r_png_write(a.out, rgba, a.width, a.height, &e);
    mem_free(rgba);
    if (rc) {
        fprintf(stderr, "fight render: %s\n", e.msg);
        return 1;
    }
    return 0;
}

const ClCommand cl_cmd_render = {
    "render", "draw an attack into a PNG, headless",
    "usage: fight render --attack FILE --blend T --out FILE.png [options]\n\n"
    "Draws the attack FILE (fight-attack/1 JSON) with the arm at the blend T of its\n"
    "swing (0 the start key, 1 the end key) into an offscreen framebuffer and\n"
    "writes it as a PNG. A hidden window gives the OpenGL 3.3 context, so a display\n"
    "is needed (headless: xvfb-run -a fight render ...).\n\n"
    "  --mode MODE        segments | rigid | weighted (default) | dqs | weights\n"
    "  --size WxH         the image, default 640x360 (16 .. 4096 each)\n"
    "  --camera CAM       orbit (default) | first-person\n"
    "  --yaw DEG, --pitch DEG, --distance M, --target X,Y,Z   move the orbit camera\n"
    "                     (defaults 72, 10, 3.3 and 0.15,1.45,-0.585: the editor's\n"
    "                     first view; yaw 0 looks from behind, 90 from the right)\n"
    "  --ghosts           the start key (blue), the end key (orange) and 5\n"
    "                     in-betweens evenly spaced in the blend (grey)\n"
    "  --inbetweens N     how many in-betweens (0 .. 15)\n"
    "  --compare          the tip at each in-between under the attack's interpolation\n"
    "                     (yellow) and under the other one (cyan), joined by a line\n"
    "  --trail            the blade tip's trail (bright up to T) and the blade at each tick\n"
    "  --opponent         the dummy at the standard distance; the zone hit turns red\n"
    "  --interp I         slerp | nlerp instead of the attack's own\n"
    "  --bone BONE        the weights mode's bone: upper_arm | lower_arm (default) | hand\n\n"
    "Exit status: 0 written, 1 a bad file or no display, 2 bad usage.\n",
    render_run};
