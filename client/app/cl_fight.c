/* cl_fight: `fight fight` (a practice match against a bot, in first person)
 * and `fight replay FILE` (a replay re-simulated, with playback, scrubbing and
 * the hash check), both in the fight room (fm_fight.h) until the player quits
 * or a signal asks it to end. */
#include "app/cl.h"

#include "app/cl_app.h"
#include "app/cl_online.h"
#include "fight/fm_practice.h"
#include "app/cl_room.h"
#include "base/mem.h"

#include <stdlib.h>
#include <string.h>

/* What the commands take. */
typedef struct FightArgs {
    FmDesc room;
    const char *shot;
    int frames, width, height;
    const char *server, *name; /* --server, --as */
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
        strcmp(o, "--keys") != 0 && strcmp(o, "--camera") != 0 && strcmp(o, "--mode") != 0 &&
        strcmp(o, "--server") != 0 && strcmp(o, "--as") != 0)
        return 0;
    if (!(v = cl_option_value(argc, argv, i)))
        return -1;
    if (strcmp(o, "--server") == 0) {
        a->server = v;
        return 1;
    }
    if (strcmp(o, "--as") == 0) {
        a->name = v;
        return 1;
    }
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

/* ---- a match on a server (fight fight --server, fight watch) ---- */

typedef struct NetArgs {
    FightArgs *a;
    FmNetDesc d;
    int list; /* watch --list: print the live matches and quit */
} NetArgs;

static int fight_open_net(ClRoom *room, void *what, Err *e)
{
    NetArgs *na = what;
    ClNet *c = cl_online_connect(na->a->server, na->a->name, e);
    if (!c)
        return e->code;
    int rc = ERR_OK;
    if (na->d.watch == 0 && na->d.queue.loadout.count == 0) {
        int gave = 0;
        rc = fm_net_ensure_loadout(c, &room->app->rig, &gave, e);
        if (!rc && gave)
            printf("fight: your loadout on %s was empty: it is now the stock attacks\n",
                   na->a->server);
    }
    if (!rc && na->d.watch < 0) {
        int64_t id = 0;
        rc = cl_online_newest_live(c, &id, e);
        if (!rc && id == 0)
            rc = err_set(e, ERR_NOTFOUND, "%s has no live match to watch now", na->a->server);
        if (!rc)
            printf("fight: watching match %lld, the newest live one\n", (long long)id);
        na->d.watch = id;
    }
    fflush(stdout);
    if (rc) {
        cl_online_free(c);
        return rc;
    }
    na->d.net = c;
    na->d.own_net = 1;
    return cl_room_net(room, &na->d, &na->a->room, e);
}

static int fight_run_net(const ClRun *run, FightArgs *a, const ClPractice *p, int queue)
{
    NetArgs na;
    memset(&na, 0, sizeof na);
    na.a = a;
    na.d.queue.mode = queue ? PROTO_QUEUE_PLAYER : PROTO_QUEUE_BOT;
    if (!queue)
        snprintf(na.d.queue.bot, sizeof na.d.queue.bot, "%s", p->bot ? p->bot : CL_DEFAULT_BOT);
    na.d.queue.rounds_to_win = (uint8_t)p->options.rounds_to_win;
    na.d.queue.round_seconds = (uint8_t)(p->options.round_ticks / RULES_TICK_HZ);
    return fight_window(run, a, queue ? "Fight - online" : "Fight - against the server's bot",
                        fight_open_net, &na);
}

static int fight_run(const ClRun *run, int argc, char **argv)
{
    PracticeArgs pa;
    memset(&pa, 0, sizeof pa);
    int queue = 0, local_only = 0;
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
        if (strcmp(o, "--queue") == 0) {
            queue = 1;
            continue;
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
        if (strcmp(o, "--bot") != 0 && strcmp(o, "--rounds") != 0 && strcmp(o, "--round-time") != 0)
            local_only = i;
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
    if (a.server || queue) {
        if (!a.server) {
            fprintf(stderr, "fight fight: --queue needs --server HOST:PORT\n");
            return 2;
        }
        if (local_only) {
            fprintf(stderr,
                    "fight fight: %s is for a practice match; with --server the server's rules "
                    "and your loadout there play\n",
                    argv[local_only - 1]);
            return 2;
        }
        if (queue && pa.p.bot) {
            fprintf(stderr, "fight fight: --queue (another player) or --bot, not both\n");
            return 2;
        }
        return fight_run_net(run, &a, &pa.p, queue);
    }
    if (a.name) {
        fprintf(stderr, "fight fight: --as needs --server HOST:PORT\n");
        return 2;
    }
    return fight_window(run, &a, "Fight - practice", fight_open_practice, &pa);
}

const ClCommand cl_cmd_fight = {
    "fight", "a practice match against a bot, in first person",
    "usage: fight fight [--bot NAME|FILE.bot] [--attack FILE]... [--rounds N]\n"
    "                   [--server HOST:PORT [--queue] [--as NAME]]\n"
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
    "  --server HOST:PORT  play on that fightd instead: against its bot --bot NAME\n"
    "                      (a stock name), refereed and stored there, your fighter\n"
    "                      predicted; --rounds and --round-time apply, and your\n"
    "                      loadout there (the stock attacks when it is empty)\n"
    "  --queue             with --server: against the next player who queues\n"
    "  --as NAME           with --server: the player (default $FIGHT_NAME, else\n"
    "                      $USER); the first connection registers NAME\n"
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

/* ---- fight watch ---- */

static int watch_list(FightArgs *a, int which)
{
    Err e;
    ClNet *c = cl_online_connect(a->server, a->name, &e);
    long n = c ? cl_online_list(c, which, stdout, &e) : e.code;
    cl_online_free(c);
    if (n < 0) {
        fprintf(stderr, "fight: %s\n", e.msg);
        return 1;
    }
    if (n == 0)
        printf("%s: %s\n", a->server,
               which == PROTO_MATCHES_LIVE   ? "no live match"
               : which == PROTO_MATCHES_MINE ? "no stored match of yours"
                                             : "no stored match");
    return 0;
}

static int watch_run(const ClRun *run, int argc, char **argv)
{
    FightArgs a = {.frames = 3, .width = 1280, .height = 720};
    a.server = getenv("FIGHT_SERVER");
    NetArgs na;
    memset(&na, 0, sizeof na);
    na.a = &a;
    na.d.watch = -1; /* the newest live match */
    for (int i = 0; i < argc; i++) {
        int c = fight_common_option(argc, argv, &i, &a);
        if (c < 0)
            return 2;
        if (c > 0)
            continue;
        const char *o = argv[i];
        if (strcmp(o, "--list") == 0) {
            na.list = 1;
        } else if (o[0] != '-' && o[0]) {
            int id;
            if (na.d.watch > 0) {
                fprintf(stderr, "fight watch: one MATCH_ID at a time\n");
                return 2;
            }
            if (cl_parse_int(o, "MATCH_ID", 1, 2147483647, &id))
                return 2;
            na.d.watch = id;
        } else {
            fprintf(stderr, "fight watch: unknown option \"%s\" (see fight watch --help)\n", o);
            return 2;
        }
    }
    if (!a.server || !a.server[0]) {
        fprintf(stderr, "fight watch: no server: give --server HOST:PORT (or set FIGHT_SERVER)\n");
        return 2;
    }
    if (na.list)
        return watch_list(&a, PROTO_MATCHES_LIVE);
    return fight_window(run, &a, "Fight - watching", fight_open_net, &na);
}

const ClCommand cl_cmd_watch = {
    "watch", "spectate a live match on a server",
    "usage: fight watch [MATCH_ID] [--server HOST:PORT] [--as NAME] [--hitboxes]\n"
    "                   [--training] [--camera VIEW] [--mode MODE] [--size WxH]\n"
    "       fight watch --list [--server HOST:PORT]\n\n"
    "Spectates live match MATCH_ID on the server (default $FIGHT_SERVER), or the\n"
    "newest live one, to its end: both fighters drawn between the server's\n"
    "snapshots, the HUD, the frame data (F), the hitbox overlay (H), the cameras (C).\n"
    "--list prints the live matches (id, fighters, spectators, length, start) and\n"
    "quits. A server bot match (fight fight --server ...) or fight-bot duel makes\n"
    "one to watch.\n\n"
    "  --as NAME           the player to log in as (default $FIGHT_NAME, else $USER)\n"
    "  --hitboxes, --training, --camera eyes|other|side, --mode MODE, --keys FILE,\n"
    "  --size WxH, --screenshot FILE.png, --frames N, --no-hud: as fight fight's\n\n"
    "Exit status: 0 closed, 1 no server, no such match, no display, 2 bad usage.\n",
    watch_run};

/* ---- fight replay ---- */

typedef struct ReplayArgs {
    const char *file;
    FightArgs *a;
    FmDesc room;
    double tick;
    int have_tick, play, speed;
} ReplayArgs;

/* A stored match's replay from the server, opened as a file would be. */
static int fight_open_server_replay(ClRoom *room, ReplayArgs *ra, Err *e)
{
    int id;
    if (cl_parse_int(ra->file, "MATCH_ID", 1, 2147483647, &id))
        return err_set(e, ERR_INVALID, "with --server, the replay is a match id, not \"%s\"",
                       ra->file);
    ClNet *c = cl_online_connect(ra->a->server, ra->a->name, e);
    uint8_t *blob = mem_alloc(REPLAY_MAX_BYTES);
    size_t len = 0;
    int rc = !c ? e->code
                : (!blob ? err_set(e, ERR_NOMEM, "out of memory for the replay")
                         : cl_replay_fetch(c, id, blob, REPLAY_MAX_BYTES, &len, e));
    cl_online_free(c);
    char name[64];
    snprintf(name, sizeof name, "match %d", id);
    if (!rc)
        rc = cl_room_replay_blob(room, blob, len, name, &ra->room, e);
    mem_free(blob);
    return rc;
}

static int fight_open_replay(ClRoom *room, void *what, Err *e)
{
    ReplayArgs *ra = what;
    int rc = ra->a->server ? fight_open_server_replay(room, ra, e)
                           : cl_room_replay(room, ra->file, &ra->room, e);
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
    ra.a = &a;
    int list = -1;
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
        if (strcmp(o, "--list") == 0) {
            const char *w = cl_option_value(argc, argv, &i);
            if (!w)
                return 2;
            if (strcmp(w, "mine") != 0 && strcmp(w, "recent") != 0) {
                fprintf(stderr, "fight replay: --list \"%s\" is not mine or recent\n", w);
                return 2;
            }
            list = strcmp(w, "mine") == 0 ? PROTO_MATCHES_MINE : PROTO_MATCHES_RECENT;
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
    if (list >= 0) {
        if (!a.server) {
            fprintf(stderr, "fight replay: --list needs --server HOST:PORT\n");
            return 2;
        }
        return watch_list(&a, list);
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
    "       fight replay FILE ... --screenshot FILE.png [--frames N] [--no-hud]\n"
    "       fight replay --server HOST:PORT [--as NAME] MATCH_ID [options as above]\n"
    "       fight replay --server HOST:PORT --list mine|recent\n\n"
    "Re-simulates the replay FILE (the simulation's replay blob, docs/replay.md:\n"
    "what a practice match's end screen saves, or fight-anim match --out writes)\n"
    "and plays it. It checks it first: \"verified\", where it diverges from its\n"
    "recorded hashes, or that it was recorded under other rules (it then plays as\n"
    "this build simulates its inputs). Printed on standard output and shown.\n\n"
    "Keys: Space play or pause; Left and Right (or , and .) a frame back or on;\n"
    "Shift+Left and Shift+Right a second; Up and Down (or + and -) the speed, 1/4x\n"
    "to 4x; Home and End; H the hitbox overlay, F the frame data, C the camera,\n"
    "Esc the menu. The bar at the bottom scrubs.\n\n"
    "  --server HOST:PORT  MATCH_ID is a match stored there: fetched, then played\n"
    "                      as a file is (--as NAME: the player to log in as)\n"
    "  --list mine|recent  with --server: print your stored matches, or everyone's,\n"
    "                      newest first, a line each (the id first), and quit\n"
    "  --tick N            start paused at tick N (prints that tick's state hash)\n"
    "  --paused            start paused at the first tick\n"
    "  --speed X           0.25, 0.5, 1 (default), 2 or 4\n"
    "  --hitboxes, --training, --camera eyes|other|side, --mode MODE, --keys FILE,\n"
    "  --size WxH, --screenshot FILE.png, --frames N, --no-hud: as fight fight's\n\n"
    "Exit status: 0 closed (whatever the check found), 1 a file that is not a\n"
    "replay (named with the byte offset), no display, no OpenGL 3.3 or no font,\n"
    "2 bad usage.\n",
    replay_run};
