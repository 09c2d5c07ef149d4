/* bench_render: the game client's rendering, measured through the real fight
 * program: `fight bench` (client/app/cl_bench.c) prints samples and this
 * group takes their medians.
 *
 *   render_first_frame_ms   from launching `fight` (fork + exec) to its first
 *                           editor frame on screen, median of --runs launches
 *   render_fps_editor_720p  the editor at 1280x720 with the default arm,
 *                           ghosts, trail and dummy, the swing playing, vsync
 *                           off (target: 60 or more under llvmpipe)
 *   render_fps_fight_720p   fight mode at 1280x720: a practice match of two
 *                           bots seen from the player's eyes, both fighters,
 *                           the HUD with the frame data panel, the hitbox
 *                           overlay on, vsync off (target: 60 or more)
 *   render_press_to_screen_practice_ms  a key press (slot 1's key, J by
 *                           default, through win_push) to the first frame
 *                           that shows the attack, in a practice match: the
 *                           frame loop's stamps
 *   render_input_to_screen_ms  the same key press in a match against a
 *                           fightd's defensive bot over the loopback (a
 *                           harness fightd started for it), to the first
 *                           frame drawn after the server's snapshot with the
 *                           attack came:
 *                           median of RENDER_NET_PRESSES presses
 *   render_input_to_screen_predicted_ms  and to the first frame that draws
 *                           it predicted (after the input delay)
 *   render_gpu_lbs_100k_ms  one GPU skinning pass of 100,000 vertices through
 *   render_gpu_dqs_100k_ms  transform feedback, beside
 *   render_cpu_lbs_100k_ms  common/skin/skin.h's best CPU path on the same skin and
 *   render_cpu_dqs_100k_ms  palette (positions and normals)
 *
 * It needs a display: run it under xvfb-run when there is none (it says so
 * and records nothing otherwise). Mesa's llvmpipe is the "GPU" there: it
 * rasterises and shades on the CPU's cores, all of them. */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include "harness.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/types.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define BENCH_FIGHT FIGHT_BIN_DIR "/fight"
#define BENCH_MAX_SAMPLES 256
#define RENDER_NET_PRESSES 40 /* presses measured against the server's bot */

#define RENDER_KEYS 11

typedef struct RenderSamples {
    int n[RENDER_KEYS];
    double v[RENDER_KEYS][BENCH_MAX_SAMPLES];
    char cpu_path[32];
} RenderSamples;

static const char *const render_keys[RENDER_KEYS] = {
    "first_frame_at_s", "fps",      "gpu_lbs_ms",   "gpu_dqs_ms",       "cpu_lbs_ms", "cpu_dqs_ms",
    "fight_fps",        "press_ms", "net_press_ms", "net_predicted_ms", "net_ping_ms"};

static double bench_render_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Runs fight with its arguments (fork and exec, no shell between, so a
 * launch is the program's own), its standard output parsed into s; returns
 * its exit status. *t0 is when the fork began. */
static int bench_render_spawn(const char *const *args, RenderSamples *s, double *t0)
{
    int out[2];
    if (pipe(out) != 0)
        return -1;
    fflush(NULL);
    *t0 = bench_render_now_s();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        dup2(out[1], 1);
        close(out[0]);
        close(out[1]);
        if (!freopen("/dev/null", "w", stderr))
            _exit(126);
        execv(BENCH_FIGHT, (char *const *)args);
        _exit(127);
    }
    close(out[1]);
    FILE *p = fdopen(out[0], "r");
    char line[256];
    while (p && fgets(line, sizeof line, p)) {
        char key[64];
        int run;
        double v;
        if (sscanf(line, "cpu_path %31s", s->cpu_path) == 1)
            continue;
        if (sscanf(line, "%63s %d %lf", key, &run, &v) != 3)
            continue;
        for (int k = 0; k < RENDER_KEYS; k++)
            if (strcmp(key, render_keys[k]) == 0 && s->n[k] < BENCH_MAX_SAMPLES)
                s->v[k][s->n[k]++] = v;
    }
    if (p)
        fclose(p);
    else
        close(out[0]);
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void bench_render(Bench *b)
{
    const char *display = getenv("DISPLAY");
    if (!display || !display[0]) {
        bench_note(b, "render: no DISPLAY; run it under xvfb-run -a -s \"-screen 0 1280x720x24\"");
        return;
    }
    if (access(BENCH_FIGHT, X_OK) != 0) {
        bench_note(b, "render: %s is not built", BENCH_FIGHT);
        return;
    }
    static RenderSamples s;
    memset(&s, 0, sizeof s);
    int launches = b->quick ? 1 : b->runs;
    double launch_ms[BENCH_MAX_SAMPLES];
    int ok = 0;
    for (int i = 0; i < launches && i < BENCH_MAX_SAMPLES; i++) {
        int before = s.n[0];
        double t0;
        static const char *const first[] = {BENCH_FIGHT, "bench", "--first-frame", NULL};
        if (bench_render_spawn(first, &s, &t0) != 0 || s.n[0] != before + 1) {
            bench_note(b, "render: fight bench --first-frame failed");
            return;
        }
        launch_ms[ok++] = (s.v[0][before] - t0) * 1000.0;
    }
    char runs[16], presses[16];
    snprintf(runs, sizeof runs, "%d", b->quick ? 1 : b->runs);
    snprintf(presses, sizeof presses, "%d", b->quick ? 3 : RENDER_NET_PRESSES);
    /* input_to_screen_ms: a fightd on the loopback for fight bench --server. */
    Harness h;
    memset(&h, 0, sizeof h);
    char db[512];
    harness_private_config("bench-render");
    int net = access(FIGHT_BIN_DIR "/fightd", X_OK) == 0 &&
              harness_start(&h, harness_db_path(db, sizeof db, "bench-render.db"), NULL) == 0;
    if (!net)
        bench_note(b, "render: no fightd to start: input_to_screen_ms is not measured");
    const char *const args[] = {BENCH_FIGHT,  "bench",
                                "--runs",     runs,
                                "--frames",   b->quick ? "10" : "240",
                                "--vertices", b->quick ? "5000" : "100000",
                                "--presses",  presses,
                                net ? "--server" : NULL, h.server,
                                NULL};
    double t0;
    int status = bench_render_spawn(args, &s, &t0);
    if (net)
        harness_stop(&h);
    if (status != 0 || !s.n[1] || !s.n[2]) {
        bench_note(b, "render: fight bench failed");
        return;
    }
    bench_note(b,
               "%d launches; the editor and fight mode %s frames a run; skinning %s vertices, "
               "4 influences, 64 joints; llvmpipe on every core",
               launches, b->quick ? "10" : "240", b->quick ? "5,000" : "100,000");
    bench_add(b, "render_first_frame_ms", bench_median(launch_ms, ok), "ms",
              "launch (fork + exec) to the editor's first frame on screen");
    bench_add(b, "render_fps_editor_720p", bench_median(s.v[1], s.n[1]), "fps",
              "editor 1280x720: arm, ghosts, trail, dummy, panels; target 60");
    if (s.n[6])
        bench_add(b, "render_fps_fight_720p", bench_median(s.v[6], s.n[6]), "fps",
                  "fight mode 1280x720: both fighters, HUD, frame data, hitboxes; target 60");
    if (s.n[7])
        bench_add(b, "render_press_to_screen_practice_ms", bench_median(s.v[7], s.n[7]), "ms",
                  "a key press to the first frame showing the attack (practice, vsync off)");
    if (s.n[8]) {
        char label[BENCH_LABEL_MAX];
        snprintf(label, sizeof label,
                 "a key press to the first frame after the server's answer (loopback, %d "
                 "presses, ping %.0f ms)",
                 s.n[8], s.n[10] ? s.v[10][0] : -1.0);
        bench_add(b, "render_input_to_screen_ms", bench_median(s.v[8], s.n[8]), "ms", label);
        bench_add(b, "render_input_to_screen_predicted_ms", bench_median(s.v[9], s.n[9]), "ms",
                  "the same key press to the first frame drawing it predicted");
    }
    char label[BENCH_LABEL_MAX];
    bench_add(b, "render_gpu_lbs_100k_ms", bench_median(s.v[2], s.n[2]), "ms",
              "GPU skinning pass, linear blend (transform feedback, finished)");
    snprintf(label, sizeof label, "CPU skin_lbs, %s path, positions + normals", s.cpu_path);
    bench_add(b, "render_cpu_lbs_100k_ms", bench_median(s.v[4], s.n[4]), "ms", label);
    bench_add(b, "render_gpu_dqs_100k_ms", bench_median(s.v[3], s.n[3]), "ms",
              "GPU skinning pass, dual quaternion");
    snprintf(label, sizeof label, "CPU skin_dqs, %s path, positions + normals", s.cpu_path);
    bench_add(b, "render_cpu_dqs_100k_ms", bench_median(s.v[5], s.n[5]), "ms", label);
}

const BenchGroup bench_group_render = {
    "render",
    "the client: editor and fight mode frames per second, first frame, GPU vs CPU "
    "skinning",
    bench_render};
