/* cl_render: `fight render`, an attack drawn headless into a PNG: a hidden
 * window for the GL context, an offscreen framebuffer of the size asked for,
 * the scene ed_scene builds (as the editor shows it), stb_image_write. The
 * README's pictures and the golden-image tests are made with it. */
#include "app/cl.h"

#include "editor/ed_scene.h"
#include "render/win.h"
#include "base/cli.h"
#include "base/mem.h"
#include "render/r_target.h"

#include <stdlib.h>
#include <string.h>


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

static const char *const render_modes[] = {"segments", "rigid", "weighted", "dqs", "weights",
                                           NULL}; /* RMode */
static const char *const render_cameras[] = {"orbit", "first-person", NULL}; /* CamKind */
static const char *const render_bones[] = {"upper_arm", "lower_arm", "hand", NULL};
static const char *const render_interps[] = {"slerp", "nlerp", NULL}; /* Interp */

static const CliOption render_options[] = {
    {"--attack", CLI_PATH, "FILE", "the attack (fight-attack/1 JSON)", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--blend", CLI_NUMBER, "T", "where in the swing: 0 the start key, 1 the end key", NULL, 0, 1,
     NULL, 0, 0, NULL},
    {"--out", CLI_PATH, "FILE.png", "the picture", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--mode", CLI_CHOICE, "MODE", "how the arm is drawn", "weighted", 0, 0, render_modes, 0, 0,
     NULL},
    {"--size", CLI_STRING, "WxH", "the image (16 .. 4096 each)", "640x360", 0, 0, NULL, 0, 0, NULL},
    {"--camera", CLI_CHOICE, "CAM", "the view", "orbit", 0, 0, render_cameras, 0, 0, NULL},
    {"--yaw", CLI_NUMBER, "DEG", "the orbit camera (default 72; 0 looks from behind, 90\nfrom the right)",
     NULL, -360, 360, NULL, 0, 0, NULL},
    {"--pitch", CLI_NUMBER, "DEG", "the orbit camera (default 10)", NULL, -CAM_MAX_PITCH_DEG,
     CAM_MAX_PITCH_DEG, NULL, 0, 0, NULL},
    {"--distance", CLI_NUMBER, "M", "the orbit camera (default 3.3)", NULL, CAM_MIN_DISTANCE_M,
     CAM_MAX_DISTANCE_M, NULL, 0, 0, NULL},
    {"--target", CLI_STRING, "X,Y,Z",
     "what the orbit camera looks at, in metres (default\n"
     "0.15,1.45,-0.585: the editor's first view)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--ghosts", CLI_FLAG, NULL,
     "the start key (blue), the end key (orange) and 5\n"
     "in-betweens evenly spaced in the blend (grey)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--inbetweens", CLI_INT, "N", "how many in-betweens", NULL, 0, ED_SWING_MAX_GHOSTS, NULL, 0, 0,
     NULL},
    {"--compare", CLI_FLAG, NULL,
     "the tip at each in-between under the attack's\n"
     "interpolation (yellow) and under the other one (cyan),\n"
     "joined by a line",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--trail", CLI_FLAG, NULL,
     "the blade tip's trail (bright up to T) and the blade at\n"
     "each tick",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--opponent", CLI_FLAG, NULL, "the dummy at the standard distance; the zone hit turns red",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--interp", CLI_CHOICE, "I", "instead of the attack's own", NULL, 0, 0, render_interps, 0, 0,
     NULL},
    {"--bone", CLI_CHOICE, "BONE", "the weights mode's bone", "lower_arm", 0, 0, render_bones, 0, 0,
     NULL},
    CLI_END,
};

/* "X,Y,Z" in metres, each within 10 m, into out; 0, or 2 after saying why. */
static int render_target(const Cli *cli, const char *v, Vec3 *out)
{
    float *axis[3] = {&out->x, &out->y, &out->z};
    static const char *const names[3] = {"--target x", "--target y", "--target z"};
    const char *p = v;
    for (int k = 0; k < 3; k++) {
        size_t n = strcspn(p, ",");
        char part[32];
        if ((k < 2 && p[n] != ',') || (k == 2 && p[n] != '\0') || n >= sizeof part)
            return cli_fail(cli, "--target \"%s\" is not X,Y,Z in metres", v);
        memcpy(part, p, n);
        part[n] = '\0';
        double d = 0;
        Err e;
        if (cli_parse_number(part, names[k], -10.0, 10.0, &d, &e))
            return cli_usage_error(cli, &e);
        *axis[k] = (float)d;
        p += n + 1;
    }
    return 0;
}

static int render_parse(const Cli *cli, RenderArgs *a)
{
    memset(a, 0, sizeof *a);
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected argument \"%s\"", cli->pos[0]);
    a->attack = cli_string(cli, "--attack");
    a->out = cli_string(cli, "--out");
    a->have_blend = cli_given(cli, "--blend");
    if (!a->attack || !a->out || !a->have_blend)
        return cli_fail(cli, "%s is missing",
                        !a->attack ? "--attack FILE" : (!a->out ? "--out FILE.png" : "--blend T"));
    a->blend = (float)cli_number(cli, "--blend");
    a->mode = (RMode)cli_choice(cli, "--mode");
    a->camera = (CamKind)cli_choice(cli, "--camera");
    a->interp = cli_choice(cli, "--interp"); /* -1: the attack's own */
    a->view.heat_bone = cli_choice(cli, "--bone");
    a->view.tint_bone = -1;
    if (cl_parse_size(cli_string(cli, "--size"), "--size", 16, R_TARGET_MAX_SIZE, &a->width,
                      &a->height))
        return 2;
    a->have_yaw = cli_given(cli, "--yaw");
    a->yaw = (float)cli_number(cli, "--yaw");
    a->have_pitch = cli_given(cli, "--pitch");
    a->pitch = (float)cli_number(cli, "--pitch");
    a->have_distance = cli_given(cli, "--distance");
    a->distance = (float)cli_number(cli, "--distance");
    a->have_target = cli_given(cli, "--target");
    if (a->have_target && render_target(cli, cli_string(cli, "--target"), &a->target))
        return 2;
    if (cli_flag(cli, "--ghosts") || cli_flag(cli, "--compare"))
        a->view.inbetweens = ED_SCENE_INBETWEENS;
    if (cli_given(cli, "--inbetweens"))
        a->view.inbetweens = (int)cli_int(cli, "--inbetweens");
    a->view.ghosts = cli_flag(cli, "--ghosts");
    a->view.compare = cli_flag(cli, "--compare");
    a->view.trail = cli_flag(cli, "--trail");
    a->view.opponent = cli_flag(cli, "--opponent");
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

static int render_run(void *ctx, Cli *cli)
{
    (void)ctx;
    RenderArgs a;
    if (render_parse(cli, &a))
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

const CliCommand cl_cmd_render = {
    "render", "draw an attack into a PNG, headless",
    "--attack FILE --blend T --out FILE.png [options]",
    "Draws the attack FILE (fight-attack/1 JSON) with the arm at the blend T of its\n"
    "swing (0 the start key, 1 the end key) into an offscreen framebuffer and\n"
    "writes it as a PNG. A hidden window gives the OpenGL 3.3 context, so a display\n"
    "is needed (headless: xvfb-run -a fight render ...).\n",
    render_options, "Exit status: 0 written, 1 a bad file or no display, 2 bad usage.\n",
    render_run};
