/* cl_fight: `fight fight` (a practice match against a bot, in first person)
 * and `fight replay FILE` (a replay re-simulated, with playback, scrubbing and
 * the hash check), both in the fight room (fm_fight.h) until the player quits
 * or a signal asks it to end. */
#include "cl.h"

#include "cl_app.h"
#include "cl_practice.h"
#include "cl_room.h"
#include "mem.h"

#include <stdlib.h>
#include <string.h>

/* What both commands take. */
typedef struct FightArgs {
    FmDesc room;
    const char *shot;
    int frames, width, height;
} FightArgs;

/* One of the options both commands take: 1 taken (and *i moved past its
 * value), 0 not one of them, -1 bad (the message printed). */
static int fight_common_option(int argc, char **argv, int *i, FightArgs *a)
{
    const char *o = argv[*i], *v;
    if (strcmp(o, "--hitboxes") == 0) {
        a->room.hitboxes = 1;
        return 1;
    }
    if (strcmp(o, "--training") == 0) {
        a->room.training = 1;
        return 1;
    }
    if (strcmp(o, "--no-hud") == 0) {
        a->room.no_hud = 1;
        return 1;
    }
    if (strcmp(o, "--size") != 0 && strcmp(o, "--screenshot") != 0 && strcmp(o, "--frames") != 0 &&
        strcmp(o, "--keys") != 0 && strcmp(o, "--camera") != 0 && strcmp(o, "--mode") != 0)
        return 0;
    if (!(v = cl_option_value(argc, argv, i)))
        return -1;
    if (strcmp(o, "--size") == 0)
        return cl_parse_size(v, o, 160, 4096, &a->width, &a->height) ? -1 : 1;
    if (strcmp(o, "--frames") == 0)
        return cl_parse_int(v, o, 1, 100000, &a->frames) ? -1 : 1;
    if (strcmp(o, "--screenshot") == 0) {
        a->shot = v;
        return 1;
    }
    if (strcmp(o, "--keys") == 0) {
        a->room.keys = v;
        return 1;
    }
    if (strcmp(o, "--mode") == 0) {
        RMode m = r_mode_find(v);
        if (m == R_MODES || m == R_MODE_WEIGHTS) {
            fprintf(stderr, "fight: --mode \"%s\" is not segments, rigid, weighted or dqs\n", v);
            return -1;
        }
        a->room.mode = m;
        a->room.mode_set = 1;
        return 1;
    }
    static const char *const cams[FM_CAMS] = {"eyes", "other", "side"};
    for (int c = 0; c < FM_CAMS; c++)
        if (strcmp(v, cams[c]) == 0) {
            a->room.camera = (FmCamera)c;
            return 1;
        }
    fprintf(stderr, "fight: --camera \"%s\" is not eyes, other or side\n", v);
    return -1;
}

/* The window, the room on its source, the frames, the end. */
static int fight_window(const ClRun *run, FightArgs *a, const char *title,
                        int (*open)(ClRoom *room, void *what, Err *e), void *what)
{
    ClApp app;
    Err e;
    ClAppDesc desc = {
        .title = title, .width = a->width, .height = a->height, .hidden = a->shot != NULL};
    if (cl_app_open(&app, &desc, &e)) {
        fprintf(stderr, "fight: %s\n", e.msg);
        return 1;
    }
    ClRoom room;
    cl_room_init(&room, &app, NULL);
    int rc = open(&room, what, &e);
    if (rc) {
        fprintf(stderr, "fight: %s\n", e.msg);
    } else if (a->shot) {
        rc = cl_room_screenshot(&room, a->shot, a->frames, &e);
        if (rc)
            fprintf(stderr, "fight: %s\n", e.msg);
    } else {
        cl_room_run(&room, run);
    }
    cl_room_close(&room);
    cl_app_close(&app);
    return rc ? 1 : 0;
}

/* ---- fight fight ---- */

typedef struct PracticeArgs {
    ClPractice p;
    const char *attack[MATCH_LOADOUT_MAX];
    int attacks;
    const Rig *rig;
} PracticeArgs;

static int fight_open_practice(ClRoom *room, void *what, Err *e)
{
    PracticeArgs *pa = what;
    pa->p.loadout.count = 0;
    for (int i = 0; i < pa->attacks; i++) {
        int rc = attack_load_file(&room->app->rig, pa->attack[i],
                                  &pa->p.loadout.attack[pa->p.loadout.count], e);
        if (rc)
            return rc;
        pa->p.loadout.count++;
    }
    return cl_room_practice(room, &pa->p, e);
}

static int fight_run(const ClRun *run, int argc, char **argv)
{
    PracticeArgs pa;
    memset(&pa, 0, sizeof pa);
    FightArgs a = {.frames = 3, .width = 1280, .height = 720};
    for (int i = 0; i < argc; i++) {
        int c = fight_common_option(argc, argv, &i, &a);
        if (c < 0)
            return 2;
        if (c > 0)
            continue;
        const char *o = argv[i], *v;
        if (o[0] != '-' || !o[1]) {
            fprintf(stderr, "fight fight: unexpected argument \"%s\" (see fight fight --help)\n",
                    o);
            return 2;
        }
        static const char *const takes_value[] = {"--bot",    "--autopilot", "--replay-out",
                                                  "--attack", "--rounds",    "--round-time",
                                                  "--health", "--seed"};
        int known = 0;
        for (size_t k = 0; k < sizeof takes_value / sizeof takes_value[0]; k++)
            known |= strcmp(o, takes_value[k]) == 0;
        if (!known) {
            fprintf(stderr, "fight fight: unknown option \"%s\" (see fight fight --help)\n", o);
            return 2;
        }
        if (!(v = cl_option_value(argc, argv, &i)))
            return 2;
        int bad = 0, n = 0;
        if (strcmp(o, "--bot") == 0) {
            pa.p.bot = v;
        } else if (strcmp(o, "--autopilot") == 0) {
            pa.p.autopilot = v;
        } else if (strcmp(o, "--replay-out") == 0) {
            a.room.replay_out = v;
        } else if (strcmp(o, "--attack") == 0) {
            if (pa.attacks == MATCH_LOADOUT_MAX) {
                fprintf(stderr, "fight fight: at most %d --attack (a loadout's slots)\n",
                        MATCH_LOADOUT_MAX);
                return 2;
            }
            pa.attack[pa.attacks++] = v;
        } else if (strcmp(o, "--rounds") == 0) {
            bad = cl_parse_int(v, o, 1, RULES_ROUNDS_TO_WIN_MAX, &pa.p.options.rounds_to_win);
        } else if (strcmp(o, "--round-time") == 0) {
            bad = cl_parse_int(v, o, RULES_ROUND_MIN_TICKS / RULES_TICK_HZ,
                               RULES_ROUND_MAX_TICKS / RULES_TICK_HZ, &n);
            pa.p.options.round_ticks = n * RULES_TICK_HZ;
        } else if (strcmp(o, "--health") == 0) {
            bad = cl_parse_int(v, o, 1, RULES_HEALTH_MAX, &pa.p.options.health);
        } else if (strcmp(o, "--seed") == 0) {
            bad = cl_parse_int(v, o, 0, 2147483647, &n);
            pa.p.options.seed = (uint64_t)n;
        } else {
            fprintf(stderr, "fight fight: unknown option \"%s\" (see fight fight --help)\n", o);
            return 2;
        }
        if (bad)
            return 2;
    }
    pa.p.fight = a.room;
    return fight_window(run, &a, "Fight - practice", fight_open_practice, &pa);
}

const ClCommand cl_cmd_fight = {
    "fight", "a practice match against a bot, in first person",
    "usage: fight fight [--bot NAME|FILE.bot] [--attack FILE]... [--rounds N]\n"
    "                   [--round-time S] [--health N] [--seed N] [--training]\n"
    "                   [--hitboxes] [--keys FILE] [--replay-out FILE] [--camera VIEW]\n"
    "                   [--mode MODE] [--autopilot NAME|FILE.bot] [--size WxH]\n"
    "       fight fight ... --screenshot FILE.png [--frames N] [--no-hud]\n\n"
    "A practice match against a bot script, run here by the simulation the server\n"
    "runs, seen through your fighter's eyes. The keys (default: left mouse, J or 1\n"
    "for slot 1; right mouse, K or 2 for slot 2; L or 3; ; or 4; Space or left\n"
    "Shift to guard; W and S to step) are in keys.conf in the config folder\n"
    "(README, \"Keys\"). Esc pauses: rematch, save the replay, quit.\n\n"
    "  --bot NAME|FILE     aggressive, defensive, chain_heavy, counter (default) or\n"
    "                      random (data/bots/), or a bot script file\n"
    "  --attack FILE       your loadout, slot by slot (up to 4); default the stock\n"
    "                      cleave, slash, thrust and rising cut\n"
    "  --rounds N          rounds to win, 1 to 3 (default 2: best of three)\n"
    "  --round-time S      a round's time limit, 1 to 99 s (default 60)\n"
    "  --health N          each fighter's health, 1 to 10000 (default 100)\n"
    "  --seed N            the seed of the bots' random choices (default 0)\n"
    "  --training          open the frame data panel (F toggles it)\n"
    "  --hitboxes          the hitbox overlay on (H toggles it)\n"
    "  --keys FILE         key bindings from FILE instead of keys.conf\n"
    "  --replay-out FILE   write the match's replay to FILE when it ends\n"
    "  --camera VIEW       eyes (default), other (the bot's eyes) or side (C cycles)\n"
    "  --mode MODE         the arms: weighted (default), dqs, rigid or segments\n"
    "  --autopilot BOT     a bot script plays your fighter (a demonstration)\n"
    "  --size WxH          the window, default 1280x720\n"
    "  --screenshot FILE.png  play --frames N frames (default 3) of 1/60 s in a\n"
    "                      hidden window and write the last as a PNG, then quit\n"
    "  --no-hud            the scene alone, without the HUD\n\n"
    "Exit status: 0 closed, 1 no display, no OpenGL 3.3, no font, a bad attack,\n"
    "bot or --keys file, 2 bad usage. SIGINT and SIGTERM close it at the end of a\n"
    "frame.\n",
    fight_run};

/* ---- fight replay ---- */

typedef struct ReplayArgs {
    const char *file;
    FmDesc room;
    double tick;
    int have_tick, play, speed;
} ReplayArgs;

static int fight_open_replay(ClRoom *room, void *what, Err *e)
{
    ReplayArgs *ra = what;
    int rc = cl_room_replay(room, ra->file, &ra->room, e);
    if (rc)
        return rc;
    RpReplay *rp = room->fm->replay;
    rp->speed = ra->speed;
    if (ra->have_tick)
        rp_seek(rp, ra->tick);
    rp_play(rp, ra->play);
    printf("%s: %u ticks; %s\n", ra->file, (unsigned)rp->ticks, rp->check_msg);
    if (ra->have_tick)
        printf("tick %u hash %016llx\n", (unsigned)rp_tick(rp),
               (unsigned long long)match_hash(&rp->cur));
    fflush(stdout);
    return ERR_OK;
}

static int replay_run(const ClRun *run, int argc, char **argv)
{
    ReplayArgs ra;
    memset(&ra, 0, sizeof ra);
    ra.speed = RP_SPEED_NORMAL;
    ra.play = 1;
    FightArgs a = {.frames = 3, .width = 1280, .height = 720};
    for (int i = 0; i < argc; i++) {
        int c = fight_common_option(argc, argv, &i, &a);
        if (c < 0)
            return 2;
        if (c > 0)
            continue;
        const char *o = argv[i], *v;
        if (o[0] != '-' || !o[1]) {
            if (ra.file) {
                fprintf(stderr, "fight replay: one FILE at a time (\"%s\" and \"%s\")\n", ra.file,
                        o);
                return 2;
            }
            ra.file = o;
            continue;
        }
        if (strcmp(o, "--paused") == 0) {
            ra.play = 0;
            continue;
        }
        if (strcmp(o, "--tick") != 0 && strcmp(o, "--speed") != 0) {
            fprintf(stderr, "fight replay: unknown option \"%s\" (see fight replay --help)\n", o);
            return 2;
        }
        if (!(v = cl_option_value(argc, argv, &i)))
            return 2;
        if (strcmp(o, "--tick") == 0) {
            int t;
            if (cl_parse_int(v, o, 0, MATCH_MAX_TICKS, &t))
                return 2;
            ra.tick = t;
            ra.have_tick = 1;
            ra.play = 0;
        } else if (strcmp(o, "--speed") == 0) {
            float s;
            if (cl_parse_float(v, o, 0.25f, 4.0f, &s))
                return 2;
            int found = -1;
            for (int k = 0; k < RP_SPEEDS; k++)
                if (rp_speed_factor(k) == s)
                    found = k;
            if (found < 0) {
                fprintf(stderr, "fight: --speed %s is not 0.25, 0.5, 1, 2 or 4\n", v);
                return 2;
            }
            ra.speed = found;
        } else {
            fprintf(stderr, "fight replay: unknown option \"%s\" (see fight replay --help)\n", o);
            return 2;
        }
    }
    if (!ra.file) {
        fprintf(stderr, "fight replay: FILE is missing (see fight replay --help)\n");
        return 2;
    }
    ra.room = a.room;
    return fight_window(run, &a, "Fight - replay", fight_open_replay, &ra);
}

const ClCommand cl_cmd_replay = {
    "replay", "watch a replay file: play, pause, scrub, step, the hash check",
    "usage: fight replay FILE [--tick N] [--paused] [--speed X] [--hitboxes]\n"
    "                    [--training] [--camera VIEW] [--mode MODE] [--keys FILE]\n"
    "                    [--size WxH]\n"
    "       fight replay FILE ... --screenshot FILE.png [--frames N] [--no-hud]\n\n"
    "Re-simulates the replay FILE (the simulation's replay blob, docs/replay.md:\n"
    "what a practice match's end screen saves, or fight-anim match --out writes)\n"
    "and plays it. It checks it first: \"verified\", where it diverges from its\n"
    "recorded hashes, or that it was recorded under other rules (it then plays as\n"
    "this build simulates its inputs). Printed on standard output and shown.\n\n"
    "Keys: Space play or pause; Left and Right (or , and .) a frame back or on;\n"
    "Shift+Left and Shift+Right a second; Up and Down (or + and -) the speed, 1/4x\n"
    "to 4x; Home and End; H the hitbox overlay, F the frame data, C the camera,\n"
    "Esc the menu. The bar at the bottom scrubs.\n\n"
    "  --tick N            start paused at tick N (prints that tick's state hash)\n"
    "  --paused            start paused at the first tick\n"
    "  --speed X           0.25, 0.5, 1 (default), 2 or 4\n"
    "  --hitboxes, --training, --camera eyes|other|side, --mode MODE, --keys FILE,\n"
    "  --size WxH, --screenshot FILE.png, --frames N, --no-hud: as fight fight's\n\n"
    "Exit status: 0 closed (whatever the check found), 1 a file that is not a\n"
    "replay (named with the byte offset), no display, no OpenGL 3.3 or no font,\n"
    "2 bad usage.\n",
    replay_run};
