/* cl_play: `fight play`, the README's play command: the window first (no
 * display is said in one line before anything starts), then a fightd on the
 * loopback (the one already running there, else one started on its default
 * database, cl_fightd.h), then the editor logged in to it, which registers
 * the player on the first run and keeps the key. "Fight a server bot" (F6)
 * is one click away. Quitting stops the fightd this started, and only it. */
#include "app/cl.h"

#include "app/cl_fightd.h"
#include "app/cl_online.h"

#include <stdlib.h>
#include <string.h>

static int play_run(const ClRun *run, int argc, char **argv)
{
    ClFightdDesc sd = {.port = CL_FIGHTD_PORT};
    EdArgs args = {NULL, NULL, NULL};
    const char *shot = NULL;
    int frames = 3, width = 1280, height = 720;
    for (int i = 0; i < argc; i++) {
        const char *o = argv[i];
        static const char *const takes_value[] = {"--port",       "--db",     "--as",  "--fightd",
                                                  "--screenshot", "--frames", "--size"};
        int known = 0;
        for (size_t k = 0; k < sizeof takes_value / sizeof takes_value[0]; k++)
            known |= strcmp(o, takes_value[k]) == 0;
        if (!known) {
            fprintf(stderr, "fight play: unknown %s \"%s\" (see fight play --help)\n",
                    o[0] == '-' ? "option" : "argument", o);
            return 2;
        }
        const char *v = cl_option_value(argc, argv, &i);
        if (!v)
            return 2;
        int bad = 0;
        if (strcmp(o, "--port") == 0)
            bad = cl_parse_int(v, o, 0, 65535, &sd.port);
        else if (strcmp(o, "--db") == 0)
            sd.db = v;
        else if (strcmp(o, "--as") == 0)
            args.name = v;
        else if (strcmp(o, "--fightd") == 0)
            sd.fightd = v;
        else if (strcmp(o, "--screenshot") == 0)
            shot = v;
        else if (strcmp(o, "--frames") == 0)
            bad = cl_parse_int(v, o, 1, 10000, &frames);
        else
            bad = cl_parse_size(v, o, 320, 4096, &width, &height);
        if (bad)
            return 2;
    }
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

const ClCommand cl_cmd_play = {
    "play", "the game on a local server: fightd started for you, the editor logged in",
    "usage: fight play [--port N] [--db PATH] [--as NAME] [--fightd PATH] [--size WxH]\n"
    "                  [--screenshot FILE.png [--frames N]]\n\n"
    "What ./run.sh play runs. Uses the fightd already answering on 127.0.0.1:PORT,\n"
    "or starts one there (the fightd beside this program, on its default database\n"
    "under $XDG_DATA_HOME/fight/ or ~/.local/share/fight/), then opens the attack\n"
    "editor logged in to it: the first run registers NAME with a key kept in the\n"
    "config folder, later runs log in with it. \"Fight a server bot\" (F6) plays the\n"
    "server's bot with your loadout; F5 a practice match on this machine. Quitting\n"
    "the editor stops the fightd it started (one that was already running goes on).\n\n"
    "  --port N            the server's UDP port, default 7777; 0: always start a new\n"
    "                      fightd on a free port\n"
    "  --db PATH           the database of a fightd it starts (default fightd's own)\n"
    "  --as NAME           the player (default $FIGHT_NAME, else $USER, else player)\n"
    "  --fightd PATH       the fightd to start (default the one beside this program)\n"
    "  --size WxH          the window, default 1280x720\n"
    "  --screenshot FILE.png  draw --frames N frames (default 3) in a hidden window,\n"
    "                      write the last as a PNG, then quit as the player would\n\n"
    "A fightd it starts logs to <data folder>/fight/fightd.log, runs in a process\n"
    "group of its own and is stopped (SIGTERM) when this program ends, even by a\n"
    "crash. Exit status: 0 closed, 1 no display, no OpenGL 3.3, or no server, 2 bad\n"
    "usage. SIGINT and SIGTERM close it at the end of the frame, and stop the server.\n",
    play_run};
