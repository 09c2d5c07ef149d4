/* cl_play: `fight play`, the README's play command: the window first (no
 * display is said in one line before anything starts), then a fightd on the
 * loopback (the one already running there, else one started on its default
 * database, cl_fightd.h), then the editor logged in to it, which registers
 * the player on the first run and keeps the key. "Fight a server bot" (F6)
 * is one click away. Quitting stops the fightd this started, and only it. */
#include "app/cl.h"

#include "app/cl_fightd.h"
#include "base/cli.h"
#include "app/cl_online.h"

#include <stdlib.h>
#include <string.h>

static int play_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    if (cli->npos > 0)
        return cli_fail(cli, "unknown argument \"%s\"", cli->pos[0]);
    ClFightdDesc sd = {.port = (int)cli_int(cli, "--port")};
    sd.db = cli_string(cli, "--db");
    sd.fightd = cli_string(cli, "--fightd");
    EdArgs args = {NULL, NULL, cli_string(cli, "--as")};
    const char *shot = cli_string(cli, "--screenshot");
    int frames = (int)cli_int(cli, "--frames"), width = 0, height = 0;
    if (cl_parse_size(cli_string(cli, "--size"), "--size", 320, 4096, &width, &height))
        return 2;
    args.name = cl_online_name(args.name);

    ClApp app;
    Err e;
    ClAppDesc desc = {.title = "Fight", .width = width, .height = height, .hidden = shot != NULL};
    if (cl_app_open(&app, &desc, &e)) {
        fprintf(stderr, "fight play: %s\n", e.msg);
        return 1;
    }
    ClFightd sv;
    if (cl_fightd_open(&sv, &sd, &e)) {
        fprintf(stderr, "fight play: %s\n", e.msg);
        cl_app_close(&app);
        return 1;
    }
    if (sv.started)
        fprintf(stderr, "fight play: started fightd (pid %ld) on %s, %s; its log: %s\n",
                (long)sv.pid, sv.address, sd.db ? sd.db : "its default database", sv.log);
    else
        fprintf(stderr, "fight play: a fightd already answers on %s: playing there (it goes on "
                        "after you quit)\n",
                sv.address);
    args.server = sv.address;
    int rc = cl_edit_session(run, &app, &args, shot, frames, "fight play");
    cl_app_close(&app);
    if (sv.started) {
        long pid = (long)sv.pid;
        int status = cl_fightd_close(&sv);
        if (status == 0)
            fprintf(stderr, "fight play: stopped the fightd it started (pid %ld)\n", pid);
        else
            fprintf(stderr, "fight play: the fightd it started (pid %ld) %s\n", pid,
                    status < 0 ? "did not stop when asked and was killed"
                               : "stopped with an error (see its log)");
    }
    return rc;
}

static const CliOption play_options[] = {
    {"--port", CLI_INT, "N",
     "the server's UDP port; 0: always start a new fightd on a\n"
     "free port",
     CLI_TEXT(CL_FIGHTD_PORT), 0, 65535, NULL, 0, 0, NULL},
    {"--db", CLI_PATH, "PATH", "the database of a fightd it starts (default fightd's own)", NULL,
     0, 0, NULL, 0, 0, NULL},
    {"--as", CLI_STRING, "NAME", "the player (default $FIGHT_NAME, else $USER, else player)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--fightd", CLI_PATH, "PATH", "the fightd to start (default the one beside this program)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    CL_EDITOR_WINDOW_OPTIONS,
    CLI_END,
};

const CliCommand cl_cmd_play = {
    "play", "the game on a local server: fightd started for you, the editor logged in",
    "[--port N] [--db PATH] [--as NAME] [--fightd PATH] [--size WxH]\n"
    " [--screenshot FILE.png [--frames N]]",
    "What ./run.sh play runs. Uses the fightd already answering on 127.0.0.1:PORT,\n"
    "or starts one there (the fightd beside this program, on its default database\n"
    "under $XDG_DATA_HOME/fight/ or ~/.local/share/fight/), then opens the attack\n"
    "editor logged in to it: the first run registers NAME with a key kept in the\n"
    "config folder, later runs log in with it. \"Fight a server bot\" (F6) plays the\n"
    "server's bot with your loadout; F5 a practice match on this machine. Quitting\n"
    "the editor stops the fightd it started (one that was already running goes on).\n",
    play_options,
    "A fightd it starts logs to <data folder>/fight/fightd.log, runs in a process\n"
    "group of its own and is stopped (SIGTERM) when this program ends, even by a\n"
    "crash. Exit status: 0 closed, 1 no display, no OpenGL 3.3, or no server, 2 bad\n"
    "usage. SIGINT and SIGTERM close it at the end of the frame, and stop the server.\n",
    play_run};
