/* cl_fight: `fight fight` (a practice match against a bot, in first person)
 * and `fight replay FILE` (a replay re-simulated, with playback, scrubbing and
 * the hash check), both in the fight room (fm_fight.h) until the player quits
 * or a signal asks it to end. */
#include "app/cl.h"

#include "app/cl_app.h"
#include "app/cl_online.h"
#include "fight/fm_practice.h"
#include "app/cl_room.h"
#include "base/cli.h"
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

static const char *const fight_cameras[] = {"eyes", "other", "side", NULL};  /* FmCamera */
static const char *const fight_modes[] = {"segments", "rigid", "weighted", "dqs", NULL}; /* RMode */

/* The options of the fight room, which fight, watch and replay all take. */
#define FIGHT_ROOM_OPTIONS                                                                        \
    {"--hitboxes", CLI_FLAG, NULL, "the hitbox overlay on (H toggles it)", NULL, 0, 0, NULL, 0,  \
     0, NULL},                                                                                    \
    {"--training", CLI_FLAG, NULL, "open the frame data panel (F toggles it)", NULL, 0, 0, NULL,  \
     0, 0, NULL},                                                                                 \
    {"--camera", CLI_CHOICE, "VIEW", "eyes, other (the other fighter's eyes) or side (C cycles)", \
     "eyes", 0, 0, fight_cameras, 0, 0, NULL},                                                    \
    {"--mode", CLI_CHOICE, "MODE", "the arms", "weighted", 0, 0, fight_modes, 0, 0, NULL},        \
    {"--keys", CLI_PATH, "FILE", "key bindings from FILE instead of keys.conf", NULL, 0, 0, NULL, \
     0, 0, NULL},                                                                                 \
    {"--size", CLI_STRING, "WxH", "the window", "1280x720", 0, 0, NULL, 0, 0, NULL},              \
    {"--screenshot", CLI_PATH, "FILE.png",                                                        \
     "play --frames N frames of 1/60 s in a hidden window\n"                                      \
     "and write the last as a PNG, then quit",                                                    \
     NULL, 0, 0, NULL, 0, 0, NULL},                                                               \
    {"--frames", CLI_INT, "N", "with --screenshot", "3", 1, 100000, NULL, 0, 0, NULL},           \
    {"--no-hud", CLI_FLAG, NULL, "the scene alone, without the HUD", NULL, 0, 0, NULL, 0, 0,      \
     NULL},                                                                                       \
    {"--server", CLI_STRING, "HOST:PORT", "a fightd (see above)", NULL, 0, 0, NULL, 0,            \
     CLI_NONEMPTY, NULL},                                                                         \
    {"--as", CLI_STRING, "NAME",                                                                  \
     "with --server: the player (default $FIGHT_NAME, else\n"                                     \
     "$USER); the first connection registers NAME",                                               \
     NULL, 0, 0, NULL, 0, 0, NULL}

/* The fight room's options from cli into a; 0, or 2 after saying what is
 * wrong. */
static int fight_room_args(const Cli *cli, FightArgs *a)
{
    a->room.hitboxes = cli_flag(cli, "--hitboxes");
    a->room.training = cli_flag(cli, "--training");
    a->room.no_hud = cli_flag(cli, "--no-hud");
    a->room.keys = cli_string(cli, "--keys");
    a->room.camera = (FmCamera)cli_choice(cli, "--camera");
    if (cli_given(cli, "--mode")) {
        a->room.mode = (RMode)cli_choice(cli, "--mode");
        a->room.mode_set = 1;
    }
    a->shot = cli_string(cli, "--screenshot");
    a->frames = (int)cli_int(cli, "--frames");
    if (cli_given(cli, "--server"))
        a->server = cli_string(cli, "--server");
    a->name = cli_string(cli, "--as");
    if (cl_parse_size(cli_string(cli, "--size"), "--size", 160, 4096, &a->width, &a->height))
        return 2;
    return 0;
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

static int fight_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    PracticeArgs pa;
    memset(&pa, 0, sizeof pa);
    FightArgs a;
    memset(&a, 0, sizeof a);
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected argument \"%s\"", cli->pos[0]);
    if (fight_room_args(cli, &a))
        return 2;
    const CliValue *attacks = cli_value(cli, "--attack");
    if (attacks->count > MATCH_LOADOUT_MAX)
        return cli_fail(cli, "at most %d --attack (a loadout's slots)", MATCH_LOADOUT_MAX);
    for (int i = 0; i < attacks->count; i++)
        pa.attack[pa.attacks++] = attacks->text[i];
    int queue = cli_flag(cli, "--queue");
    pa.p.bot = cli_string(cli, "--bot");
    pa.p.autopilot = cli_string(cli, "--autopilot");
    a.room.replay_out = cli_string(cli, "--replay-out");
    /* The rules given; the others stay 0, "the default", as the queue
     * request says it to a server. */
    if (cli_given(cli, "--rounds"))
        pa.p.options.rounds_to_win = (int)cli_int(cli, "--rounds");
    if (cli_given(cli, "--round-time"))
        pa.p.options.round_ticks = (int)cli_int(cli, "--round-time") * RULES_TICK_HZ;
    if (cli_given(cli, "--health"))
        pa.p.options.health = (int)cli_int(cli, "--health");
    pa.p.options.seed = (uint64_t)cli_int(cli, "--seed");
    pa.p.fight = a.room;
    if (a.server || queue) {
        /* The options a server's rules and loadout stand for. */
        static const char *const local[] = {"--autopilot", "--replay-out", "--attack", "--health",
                                            "--seed"};
        const char *local_only = NULL;
        for (size_t k = 0; k < sizeof local / sizeof local[0]; k++)
            if (cli_given(cli, local[k]) && !local_only)
                local_only = local[k];
        if (!a.server)
            return cli_fail(cli, "--queue needs --server HOST:PORT");
        if (local_only)
            return cli_fail(cli,
                            "%s is for a practice match; with --server the server's rules and "
                            "your loadout there play",
                            local_only);
        if (queue && pa.p.bot)
            return cli_fail(cli, "--queue (another player) or --bot, not both");
        return fight_run_net(run, &a, &pa.p, queue);
    }
    if (a.name)
        return cli_fail(cli, "--as needs --server HOST:PORT");
    return fight_window(run, &a, "Fight - practice", fight_open_practice, &pa);
}

static const CliOption fight_options[] = {
    {"--bot", CLI_STRING, "NAME|FILE",
     "aggressive, defensive, chain_heavy, counter (default) or\n"
     "random (data/bots/), or a bot script file",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--queue", CLI_FLAG, NULL, "with --server: against the next player who queues", NULL, 0, 0,
     NULL, 0, 0, NULL},
    {"--attack", CLI_PATH, "FILE",
     "your loadout, slot by slot (up to 4); default the stock\n"
     "cleave, slash, thrust and rising cut",
     NULL, 0, 0, NULL, CLI_MANY, 0, NULL},
    {"--rounds", CLI_INT, "N", "rounds to win (default 2: best of three)", NULL, 1,
     RULES_ROUNDS_TO_WIN_MAX, NULL, 0, 0, NULL},
    {"--round-time", CLI_INT, "S", "a round's time limit in seconds (default 60)", NULL,
     RULES_ROUND_MIN_TICKS / RULES_TICK_HZ, RULES_ROUND_MAX_TICKS / RULES_TICK_HZ, NULL, 0, 0,
     NULL},
    {"--health", CLI_INT, "N", "each fighter's health (default 100)", NULL, 1, RULES_HEALTH_MAX,
     NULL, 0, 0, NULL},
    {"--seed", CLI_INT, "N", "the seed of the bots' random choices", "0", 0, 2147483647, NULL, 0,
     0, NULL},
    {"--replay-out", CLI_PATH, "FILE", "write the match's replay to FILE when it ends", NULL, 0, 0,
     NULL, 0, 0, NULL},
    {"--autopilot", CLI_STRING, "BOT", "a bot script plays your fighter (a demonstration)", NULL, 0,
     0, NULL, 0, 0, NULL},
    FIGHT_ROOM_OPTIONS,
    CLI_END,
};

const CliCommand cl_cmd_fight = {
    "fight", "a practice match against a bot, in first person",
    "[--bot NAME|FILE.bot] [--attack FILE]... [--rounds N]\n"
    " [--server HOST:PORT [--queue] [--as NAME]]\n"
    " [--round-time S] [--health N] [--seed N] [--training]\n"
    " [--hitboxes] [--keys FILE] [--replay-out FILE] [--camera VIEW]\n"
    " [--mode MODE] [--autopilot NAME|FILE.bot] [--size WxH]\n"
    "... --screenshot FILE.png [--frames N] [--no-hud]",
    "A practice match against a bot script, run here by the simulation the server\n"
    "runs, seen through your fighter's eyes. The keys (default: left mouse, J or 1\n"
    "for slot 1; right mouse, K or 2 for slot 2; L or 3; ; or 4; Space or left\n"
    "Shift to guard; W and S to step) are in keys.conf in the config folder\n"
    "(docs/fighting.md, \"Keys\"). Esc pauses: rematch, save the replay, quit.\n\n"
    "With --server HOST:PORT it plays on that fightd instead: against its bot\n"
    "--bot NAME (a stock name), refereed and stored there, your fighter predicted;\n"
    "--rounds and --round-time apply, and your loadout there (the stock attacks\n"
    "when it is empty).\n",
    fight_options,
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

static int watch_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    FightArgs a;
    memset(&a, 0, sizeof a);
    a.server = getenv("FIGHT_SERVER");
    if (fight_room_args(cli, &a))
        return 2;
    NetArgs na;
    memset(&na, 0, sizeof na);
    na.a = &a;
    na.d.watch = -1; /* the newest live match */
    na.list = cli_flag(cli, "--list");
    if (cli->npos > 1)
        return cli_fail(cli, "one MATCH_ID at a time");
    Err e;
    long long id = 0;
    if (cli->npos == 1 && cli_parse_int(cli->pos[0], "MATCH_ID", 1, 2147483647, &id, &e))
        return cli_usage_error(cli, &e);
    if (cli->npos == 1)
        na.d.watch = id;
    if (!a.server || !a.server[0])
        return cli_fail(cli, "no server: give --server HOST:PORT (or set FIGHT_SERVER)");
    if (na.list)
        return watch_list(&a, PROTO_MATCHES_LIVE);
    return fight_window(run, &a, "Fight - watching", fight_open_net, &na);
}

static const CliOption watch_options[] = {
    {"--list", CLI_FLAG, NULL, "print the live matches and quit", NULL, 0, 0, NULL, 0, 0, NULL},
    FIGHT_ROOM_OPTIONS,
    CLI_END,
};

const CliCommand cl_cmd_watch = {
    "watch", "spectate a live match on a server",
    "[MATCH_ID] [--server HOST:PORT] [--as NAME] [--hitboxes]\n"
    " [--training] [--camera VIEW] [--mode MODE] [--size WxH]\n"
    "--list [--server HOST:PORT]",
    "Spectates live match MATCH_ID on the server (default $FIGHT_SERVER), or the\n"
    "newest live one, to its end: both fighters drawn between the server's\n"
    "snapshots, the HUD, the frame data (F), the hitbox overlay (H), the cameras (C).\n"
    "--list prints the live matches (id, fighters, spectators, length, start) and\n"
    "quits. A server bot match (fight fight --server ...) or fight-bot duel makes\n"
    "one to watch.\n",
    watch_options,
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
    long long id = 0;
    if (cli_parse_int(ra->file, "MATCH_ID", 1, 2147483647, &id, e))
        return err_set(e, ERR_INVALID, "with --server, the replay is a match id, not \"%s\"",
                       ra->file);
    ClNet *c = cl_online_connect(ra->a->server, ra->a->name, e);
    uint8_t *blob = mem_alloc(REPLAY_MAX_BYTES);
    size_t len = 0;
    int rc = !c ? e->code
                : (!blob ? err_set(e, ERR_NOMEM, "out of memory for the replay")
                         : cl_replay_fetch(c, (int64_t)id, blob, REPLAY_MAX_BYTES, &len, e));
    cl_online_free(c);
    char name[64];
    snprintf(name, sizeof name, "match %lld", id);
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

static const char *const replay_lists[] = {"mine", "recent", NULL};

static int replay_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    ReplayArgs ra;
    memset(&ra, 0, sizeof ra);
    ra.speed = RP_SPEED_NORMAL;
    ra.play = !cli_flag(cli, "--paused");
    FightArgs a;
    memset(&a, 0, sizeof a);
    ra.a = &a;
    if (fight_room_args(cli, &a))
        return 2;
    if (cli->npos > 1)
        return cli_fail(cli, "one FILE at a time (\"%s\" and \"%s\")", cli->pos[0], cli->pos[1]);
    ra.file = cli->npos ? cli->pos[0] : NULL;
    if (cli_given(cli, "--tick")) {
        ra.tick = (double)cli_int(cli, "--tick");
        ra.have_tick = 1;
        ra.play = 0;
    }
    if (cli_given(cli, "--speed")) {
        int found = -1;
        for (int k = 0; k < RP_SPEEDS; k++)
            if ((double)rp_speed_factor(k) == cli_number(cli, "--speed"))
                found = k;
        if (found < 0)
            return cli_fail(cli, "--speed %s is not 0.25, 0.5, 1, 2 or 4",
                            cli_string(cli, "--speed"));
        ra.speed = found;
    }
    if (cli_given(cli, "--list")) {
        if (!a.server)
            return cli_fail(cli, "--list needs --server HOST:PORT");
        return watch_list(&a, cli_choice(cli, "--list") == 0 ? PROTO_MATCHES_MINE
                                                              : PROTO_MATCHES_RECENT);
    }
    if (!ra.file)
        return cli_fail(cli, "FILE is missing");
    ra.room = a.room;
    return fight_window(run, &a, "Fight - replay", fight_open_replay, &ra);
}

static const CliOption replay_options[] = {
    {"--list", CLI_CHOICE, "mine|recent",
     "with --server: print your stored matches, or everyone's,\n"
     "newest first, a line each (the id first), and quit",
     NULL, 0, 0, replay_lists, 0, 0, NULL},
    {"--tick", CLI_INT, "N", "start paused at tick N (prints that tick's state hash)", NULL, 0,
     MATCH_MAX_TICKS, NULL, 0, 0, NULL},
    {"--paused", CLI_FLAG, NULL, "start paused at the first tick", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--speed", CLI_NUMBER, "X", "0.25, 0.5, 1, 2 or 4", "1", 0.25, 4, NULL, 0, 0, NULL},
    FIGHT_ROOM_OPTIONS,
    CLI_END,
};

const CliCommand cl_cmd_replay = {
    "replay", "watch a replay file: play, pause, scrub, step, the hash check",
    "FILE [--tick N] [--paused] [--speed X] [--hitboxes]\n"
    " [--training] [--camera VIEW] [--mode MODE] [--keys FILE]\n"
    " [--size WxH]\n"
    "FILE ... --screenshot FILE.png [--frames N] [--no-hud]\n"
    "--server HOST:PORT [--as NAME] MATCH_ID [options as above]\n"
    "--server HOST:PORT --list mine|recent",
    "Re-simulates the replay FILE (the simulation's replay blob, docs/replay.md:\n"
    "what a practice match's end screen saves, or fight-anim match --out writes)\n"
    "and plays it. It checks it first: \"verified\", where it diverges from its\n"
    "recorded hashes, or that it was recorded under other rules (it then plays as\n"
    "this build simulates its inputs). Printed on standard output and shown.\n"
    "With --server HOST:PORT, MATCH_ID is a match stored there: fetched, then\n"
    "played as a file is (--as NAME: the player to log in as).\n\n"
    "Keys: Space play or pause; Left and Right (or , and .) a frame back or on;\n"
    "Shift+Left and Shift+Right a second; Up and Down (or + and -) the speed, 1/4x\n"
    "to 4x; Home and End; H the hitbox overlay, F the frame data, C the camera,\n"
    "Esc the menu. The bar at the bottom scrubs.\n",
    replay_options,
    "Exit status: 0 closed (whatever the check found), 1 a file that is not a\n"
    "replay (named with the byte offset), no display, no OpenGL 3.3 or no font,\n"
    "2 bad usage.\n",
    replay_run};
