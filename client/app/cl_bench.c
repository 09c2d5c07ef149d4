/* cl_bench: `fight bench`, the probe fight-bench's render group runs (see
 * tests/bench/bench_render.c and the README's "Benchmarks"). It prints
 * samples, one "key run value" line each, and fight-bench takes the medians:
 *
 *   first_frame_at_s 0 T   with --first-frame: the CLOCK_MONOTONIC second at
 *                          which the editor's first frame was on screen (the
 *                          caller knows when it launched us), then exits
 *   fps R F                the editor at --size (1280x720) with the default
 *                          arm, ghosts, trail and dummy, the swing playing in
 *                          a loop, vsync off: --frames frames per run
 *   fight_fps R F          the fight room at --size: a practice match of two
 *                          bots (an autopilot plays the player), both fighters
 *                          in first person, the HUD with the frame data panel,
 *                          the hitbox overlay on; --frames frames per run
 *   press_ms R T           a practice match against the defensive bot: slot 1
 *                          pressed (a synthetic press of its key, J by
 *                          default, through win_push)
 *                          45 frames after the fighter is idle again, and the
 *                          time from the frame that read it to the first frame
 *                          that shows the attack (the room's FmLatency)
 *   net_press_ms R T       with --server: the same in a match against that
 *                          fightd's defensive bot (--presses presses, 0.75 s
 *                          of idle before each), to the first frame drawn
 *                          after the server's snapshot with the attack came
 *   net_predicted_ms R T   and to the first frame that draws it predicted
 *   net_ping_ms 0 T        ENet's round trip at the end
 *   gpu_lbs_ms R T         one GPU skinning pass of --vertices vertices
 *   gpu_dqs_ms R T         (transform feedback into a buffer, glFinish)
 *   cpu_lbs_ms R T         common/skin/skin.h's best path on the same skin and
 *   cpu_dqs_ms R T         palette, positions and normals
 *
 * The skin is 4 random influences per vertex over 64 joints and a random
 * rigid palette, like fight-bench's skin group. */
#include "app/cl.h"

#include "app/cl_app.h"
#include "app/cl_online.h"
#include "app/cl_room.h"
#include "editor/ed_frame.h"
#include "base/cli.h"
#include "base/mem.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdio.h>
#include <string.h>

#define BENCH_WARMUP_FRAMES 20
#define BENCH_SKIN_CALLS 10

typedef struct BenchArgs {
    int runs, frames, vertices, width, height, first_frame;
    const char *server; /* --server: the network probe's fightd, or NULL */
    int presses;        /* --presses: its presses (default 4 * runs) */
} BenchArgs;

/* xorshift64*, the same numbers on every machine. */
static double bench_rand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 0x2545F4914F6CDD1Dull) >> 11) * (1.0 / 9007199254740992.0);
}

static float bench_rf(uint64_t *s, float lo, float hi)
{
    return lo + (hi - lo) * (float)bench_rand(s);
}

static int bench_skin_build(Skin *s, int n, Mat4 *pal, DQuat *dq, Err *e)
{
    uint64_t seed = 0x5EED5EEDull;
    int rc = skin_init(s, n, 0, SKIN_MAX_JOINTS, e);
    if (rc)
        return rc;
    for (int v = 0; v < n && !rc; v++) {
        s->position[v] =
            vec3_make(bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1));
        s->normal[v] = vec3_normalize(
            vec3_make(bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1), bench_rf(&seed, 0.1f, 1)));
        int j[4];
        float w[4];
        for (int k = 0; k < 4; k++) {
            j[k] = (v * 7 + k * 17) % SKIN_MAX_JOINTS; /* four distinct joints */
            w[k] = bench_rf(&seed, 0.05f, 1.0f);
        }
        rc = skin_set_influences(s, v, j, w, 4, e);
    }
    for (int k = 0; k < SKIN_MAX_JOINTS; k++) {
        Quat q = quat_from_axis_angle(
            vec3_make(bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1), bench_rf(&seed, 0.1f, 1)),
            bench_rf(&seed, -3.0f, 3.0f));
        pal[k] = mat4_from_rt(
            q, vec3_make(bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1), bench_rf(&seed, -1, 1)));
    }
    skin_palette_dq(pal, SKIN_MAX_JOINTS, dq);
    return rc;
}

static int bench_skinning(ClApp *app, const BenchArgs *a, Err *e)
{
    Skin s;
    _Alignas(64) Mat4 pal[SKIN_MAX_JOINTS]; /* 4 KB */
    _Alignas(64) DQuat dq[SKIN_MAX_JOINTS];
    int rc = bench_skin_build(&s, a->vertices, pal, dq, e);
    RSkinMesh gpu;
    memset(&gpu, 0, sizeof gpu);
    Vec3 *p = mem_alloc((size_t)a->vertices * sizeof *p);
    Vec3 *n = mem_alloc((size_t)a->vertices * sizeof *n);
    if (!rc && (!p || !n))
        rc = err_set(e, ERR_NOMEM, "out of memory for %d vertices", a->vertices);
    if (!rc)
        rc = r_skin_mesh_upload(&gpu, &s, e);
    RSkinner *sk = &app->r->skin;
    if (!rc) {
        r_skin_palette(sk, pal, dq, SKIN_MAX_JOINTS);
        rc = r_skin_feedback_run(sk, &gpu, R_SKIN_LBS, e); /* warm-up: compiles the variant */
    }
    for (int run = 0; run < a->runs && !rc; run++) {
        static const char *const keys[2] = {"lbs", "dqs"};
        for (int m = 0; m < 2 && !rc; m++) {
            RSkinning mode = m ? R_SKIN_DQS : R_SKIN_LBS;
            double t0 = cl_monotonic_s();
            for (int i = 0; i < BENCH_SKIN_CALLS && !rc; i++)
                rc = r_skin_feedback_run(sk, &gpu, mode, e);
            double gpu_ms = (cl_monotonic_s() - t0) * 1000.0 / BENCH_SKIN_CALLS;
            t0 = cl_monotonic_s();
            for (int i = 0; i < BENCH_SKIN_CALLS; i++) {
                if (m)
                    skin_dqs(&s, dq, p, n);
                else
                    skin_lbs(&s, pal, p, n);
            }
            double cpu_ms = (cl_monotonic_s() - t0) * 1000.0 / BENCH_SKIN_CALLS;
            printf("gpu_%s_ms %d %.6f\ncpu_%s_ms %d %.6f\n", keys[m], run, gpu_ms, keys[m], run,
                   cpu_ms);
        }
    }
    printf("cpu_path %s\n", skin_kernels(SKIN_PATH_AUTO)->name);
    r_skin_mesh_free(&gpu);
    mem_free(p);
    mem_free(n);
    skin_free(&s);
    return rc;
}

/* Frames of the room the window is in, timed on the wall clock. */
static double bench_room_frames(ClRoom *room, int frames, double *last)
{
    double t0 = cl_monotonic_s();
    for (int i = 0; i < frames; i++) {
        win_poll(&room->app->win);
        double now = cl_monotonic_s();
        cl_room_frame(room, (float)(now - *last));
        *last = now;
        win_swap(&room->app->win);
    }
    glFinish();
    return frames / (cl_monotonic_s() - t0);
}

/* Slot 1 as a player presses it: its first keyboard key (J by default; a
 * mouse button only when keys.conf left it none) through win_push, down for
 * a frame. */
static void bench_press(ClRoom *room, double *last)
{
    const int *codes = room->fm->keys.key[FM_ACT_ATTACK1];
    int code = codes[0];
    for (int i = FM_KEYS_PER_ACTION - 1; i >= 0; i--)
        if (codes[i] > 0 && codes[i] < FM_MOUSE)
            code = codes[i];
    WinEvent ev = {.type = WIN_EV_KEY, .key = code, .action = GLFW_PRESS};
    if (code >= FM_MOUSE) {
        ev.type = WIN_EV_BUTTON;
        ev.key = code - FM_MOUSE;
    }
    win_push(&room->app->win, &ev);
    bench_room_frames(room, 1, last);
    ev.action = GLFW_RELEASE;
    win_push(&room->app->win, &ev);
}

static int bench_fight(ClApp *app, const ClRun *run, const BenchArgs *a, Err *e)
{
    ClRoom room;
    cl_room_init(&room, app, NULL);
    ClPractice p;
    memset(&p, 0, sizeof p);
    p.bot = "counter";
    p.autopilot = "chain_heavy";
    p.fight.hitboxes = 1;
    p.fight.training = 1;
    int rc = cl_room_practice(&room, &p, e);
    double last = cl_monotonic_s();
    for (int r = 0; !rc && r < a->runs && !*run->stop; r++) {
        if (r == 0)
            bench_room_frames(&room, BENCH_WARMUP_FRAMES, &last);
        if (room.fm->show.state.phase == MATCH_OVER && fm_rematch(room.fm, e))
            break;
        printf("fight_fps %d %.3f\n", r, bench_room_frames(&room, a->frames, &last));
    }
    /* From a press to the screen: against a bot that mostly guards. */
    p.autopilot = NULL;
    p.bot = "defensive";
    if (!rc)
        rc = cl_room_practice(&room, &p, e);
    int measured = 0;
    int wait = 45;
    for (int i = 0; !rc && measured < a->runs && i < 200 * (a->runs + 4) && !*run->stop; i++) {
        /* A press a while after the fighter is idle again: one that acts. */
        const Fighter *me = &room.fm->show.fighter[0].fighter;
        wait = me->state == FIGHTER_IDLE ? wait - 1 : 45;
        if (wait == 0) {
            wait = 45;
            bench_press(&room, &last);
        }
        int before = room.fm->latency.count;
        bench_room_frames(&room, 1, &last);
        if (room.fm->latency.count > before)
            printf("press_ms %d %.3f\n", measured++, room.fm->latency.last_ms);
    }
    cl_room_close(&room);
    return rc;
}

/* From a press to the screen on a server: a match against its defensive
 * bot over the loopback, slot 1's key pressed after 0.75 s of the fighter
 * idle; a sample for the first frame drawing the attack (predicted) and one
 * for the first frame after the server's snapshot with it came. */
static int bench_net(ClApp *app, const ClRun *run, const BenchArgs *a, Err *e)
{
    ClNet *c = cl_online_connect(a->server, "bench", e);
    if (!c)
        return e->code;
    int gave = 0;
    int rc = fm_net_ensure_loadout(c, &app->rig, &gave, e);
    if (rc) {
        cl_online_free(c);
        return rc;
    }
    FmNetDesc d;
    memset(&d, 0, sizeof d);
    d.net = c;
    d.own_net = 1;
    d.queue.mode = PROTO_QUEUE_BOT;
    snprintf(d.queue.bot, sizeof d.queue.bot, "defensive");
    d.queue.rounds_to_win = RULES_ROUNDS_TO_WIN_MAX;
    d.queue.round_seconds = RULES_ROUND_MAX_TICKS / RULES_TICK_HZ;
    ClRoom room;
    cl_room_init(&room, app, NULL);
    FmDesc fd;
    memset(&fd, 0, sizeof fd);
    if ((rc = cl_room_net(&room, &d, &fd, e)))
        return rc;
    double last = cl_monotonic_s(), idle_since = last, give_up = last + 30.0 + a->presses * 3.0;
    int measured = 0, predicted = 0;
    while (!rc && measured < a->presses && !*run->stop && cl_monotonic_s() < give_up) {
        FmNet *m = room.fm->net;
        if (m->state == FM_NET_FAILED) {
            rc = err_set(e, ERR_IO, "the match on %s: %s", a->server, m->src.status);
            break;
        }
        if (m->state == FM_NET_OVER && (rc = fm_rematch(room.fm, e)))
            break;
        double now = cl_monotonic_s();
        int idle = m->state == FM_NET_LIVE &&
                   room.fm->show.fighter[m->src.me].fighter.state == FIGHTER_IDLE &&
                   m->last.fighter[m->src.me].state == FIGHTER_IDLE &&
                   !room.fm->latency.server_pending;
        if (!idle)
            idle_since = now;
        if (idle && now - idle_since > 0.75) {
            idle_since = now;
            bench_press(&room, &last);
        }
        int before = room.fm->latency.count, server_before = room.fm->latency.server_count;
        bench_room_frames(&room, 1, &last);
        if (room.fm->latency.count > before)
            printf("net_predicted_ms %d %.3f\n", predicted++, room.fm->latency.last_ms);
        if (room.fm->latency.server_count > server_before)
            printf("net_press_ms %d %.3f\n", measured++, room.fm->latency.server_last_ms);
    }
    if (!rc && measured < a->presses && !*run->stop)
        rc = err_set(e, ERR_STATE, "%d of %d presses shown by the server in time", measured,
                     a->presses);
    if (!rc)
        printf("net_ping_ms 0 %.3f\n", cl_ping_ms(room.fm->net->desc.net));
    cl_room_close(&room);
    return rc;
}

static const CliOption bench_options[] = {
    {"--first-frame", CLI_FLAG, NULL, "stop after the first frame", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--runs", CLI_INT, "N", "runs of each measure", "7", 1, 1000, NULL, 0, 0, NULL},
    {"--frames", CLI_INT, "N", "the editor's frames per run", "240", 1, 100000, NULL, 0, 0, NULL},
    {"--vertices", CLI_INT, "N", "the skinning measures' vertices", "100000", 1, SKIN_MAX_VERTICES,
     NULL, 0, 0, NULL},
    {"--size", CLI_STRING, "WxH", "the window", "1280x720", 0, 0, NULL, 0, 0, NULL},
    {"--server", CLI_STRING, "HOST:PORT", "also the presses against that server's bot", NULL, 0, 0,
     NULL, 0, 0, NULL},
    {"--presses", CLI_INT, "N", "presses (default 4 a run)", NULL, 1, 1000, NULL, 0, 0, NULL},
    CLI_END,
};

static int bench_parse(const Cli *cli, BenchArgs *a)
{
    *a = (BenchArgs){.runs = (int)cli_int(cli, "--runs"),
                     .frames = (int)cli_int(cli, "--frames"),
                     .vertices = (int)cli_int(cli, "--vertices"),
                     .first_frame = cli_flag(cli, "--first-frame"),
                     .server = cli_string(cli, "--server"),
                     .presses = (int)cli_int(cli, "--presses")};
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected argument \"%s\"", cli->pos[0]);
    return cl_parse_size(cli_string(cli, "--size"), "--size", 64, 4096, &a->width, &a->height) ? 2
                                                                                                : 0;
}

static int bench_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    BenchArgs a;
    if (bench_parse(cli, &a))
        return 2;
    if (!a.presses)
        a.presses = 4 * a.runs;
    ClApp app;
    Err e;
    ClAppDesc desc = {"Fight (bench)", a.width, a.height, 0, 1};
    if (cl_app_open(&app, &desc, &e)) {
        fprintf(stderr, "fight bench: %s\n", e.msg);
        return 1;
    }
    Ed *ed = mem_calloc(1, sizeof *ed);
    EdArgs ea = {NULL, NULL, "bench"};
    int rc = ed ? ed_init(ed, &app.rig, &ea, &e) : err_set(&e, ERR_NOMEM, "out of memory");
    if (!rc) {
        ed_guide_show(ed, 0);
        ed_play(ed, 1);
        const char *no = getenv("FIGHT_BENCH_NO");
        ed_view_extras(ed, !(no && strstr(no, "ghosts")), !(no && strstr(no, "trail")),
                       !(no && strstr(no, "dummy")));
        win_poll(&app.win);
        ed_frame(ed, &app.win, app.r, 1.0f / 60.0f);
        win_swap(&app.win);
        glFinish();
        printf("first_frame_at_s 0 %.6f\nfirst_frame_ms_in_process 0 %.3f\n", cl_monotonic_s(),
               (cl_monotonic_s() - run->launch_s) * 1000.0);
    }
    for (int r = 0; !rc && !a.first_frame && r < a.runs && !*run->stop; r++) {
        for (int i = 0; i < (r ? 0 : BENCH_WARMUP_FRAMES); i++) {
            win_poll(&app.win);
            ed_frame(ed, &app.win, app.r, 1.0f / 60.0f);
            win_swap(&app.win);
        }
        glFinish();
        double t0 = cl_monotonic_s();
        for (int i = 0; i < a.frames; i++) {
            win_poll(&app.win);
            ed_frame(ed, &app.win, app.r, 1.0f / 60.0f);
            win_swap(&app.win);
        }
        glFinish();
        printf("fps %d %.3f\n", r, a.frames / (cl_monotonic_s() - t0));
    }
    printf("fb %dx%d\nrenderer %s\n", app.win.fb_width, app.win.fb_height, app.win.gl_renderer);
    if (!rc && !a.first_frame)
        rc = bench_fight(&app, run, &a, &e);
    if (!rc && !a.first_frame && a.server)
        rc = bench_net(&app, run, &a, &e);
    if (!rc && !a.first_frame)
        rc = bench_skinning(&app, &a, &e);
    if (rc)
        fprintf(stderr, "fight bench: %s\n", e.msg);
    if (ed)
        ed_shutdown(ed);
    mem_free(ed);
    cl_app_close(&app);
    fflush(stdout);
    return rc ? 1 : 0;
}

const CliCommand cl_cmd_bench = {
    "bench", NULL,
    "[--first-frame] [--runs N] [--frames N] [--vertices N] [--size WxH]\n"
    " [--server HOST:PORT [--presses N]]",
    "The probe behind fight-bench's render group (run that instead: it launches\n"
    "this and reports medians). Prints one \"key run value\" line per sample:\n"
    "first_frame_at_s, fps (the editor at WxH, vsync off, --frames per run),\n"
    "fight_fps (a practice match of two bots in first person, HUD and hitbox\n"
    "overlay), press_ms (slot 1's key, J, to the frame that shows the attack),\n"
    "with --server net_press_ms and net_predicted_ms (the same against that\n"
    "server's bot: to the frame after the server's answer, and to the predicted\n"
    "frame), gpu_lbs_ms, gpu_dqs_ms, cpu_lbs_ms, cpu_dqs_ms (skinning --vertices\n"
    "vertices).\n",
    bench_options, NULL, bench_run};
