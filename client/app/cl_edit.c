/* cl_edit: `fight edit` (and plain `fight`): the attack editor in a window
 * until the player quits or a signal asks it to end; its Fight button opens
 * a practice match in the same window (cl_room.h). */
#include "app/cl.h"

#include "app/cl_app.h"
#include "app/cl_room.h"
#include "editor/ed_edit.h"
#include "base/cli.h"
#include "base/mem.h"
#include "io/rig_file.h"

#include <stdlib.h>
#include <string.h>

static int edit_run(void *ctx, Cli *cli)
{
    const ClRun *run = ctx;
    EdArgs args = {NULL, getenv("FIGHT_SERVER"), getenv("FIGHT_NAME")};
    if (args.server && !args.server[0])
        args.server = NULL;
    if (cli->npos > 1)
        return cli_fail(cli, "one ATTACK.json at a time (\"%s\" and \"%s\")", cli->pos[0],
                        cli->pos[1]);
    args.file = cli->npos ? cli->pos[0] : NULL;
    if (cli_given(cli, "--server"))
        args.server = cli_string(cli, "--server");
    if (cli_given(cli, "--as"))
        args.name = cli_string(cli, "--as");
    const char *shot = cli_string(cli, "--screenshot");
    int frames = (int)cli_int(cli, "--frames"), width = 0, height = 0;
    if (cl_parse_size(cli_string(cli, "--size"), "--size", 320, 4096, &width, &height))
        return 2;
    if (!args.name || !args.name[0])
        args.name = getenv("USER");
    if (!args.name || !args.name[0])
        args.name = "player";

    Err e;
    if (args.file) {
        /* A bad file is refused before any window opens (ed_init reads it
         * again, into the window's rig). */
        Rig rig;
        Attack a;
        if (rig_load_builtin(&rig, &e) || attack_load_file(&rig, args.file, &a, &e)) {
            fprintf(stderr, "fight: %s\n", e.msg);
            return 1;
        }
    }
    ClApp app;
    ClAppDesc desc = {.title = "Fight", .width = width, .height = height, .hidden = shot != NULL};
    if (cl_app_open(&app, &desc, &e)) {
        fprintf(stderr, "fight: %s\n", e.msg);
        return 1;
    }
    int rc = cl_edit_session(run, &app, &args, shot, frames, NULL);
    cl_app_close(&app);
    return rc;
}

int cl_edit_session(const ClRun *run, ClApp *app, const EdArgs *args, const char *shot,
                    int frames, const char *say)
{
    Err e;
    Ed *ed = mem_calloc(1, sizeof *ed);
    if (!ed || ed_init(ed, &app->rig, args, &e)) {
        fprintf(stderr, "fight: %s\n", ed ? e.msg : "out of memory");
        mem_free(ed);
        return 1;
    }
    const EdServer *sv = ed_server(ed);
    if (!ed_server_online(sv))
        fprintf(stderr, "%s: %s\n", say ? say : "fight", ed_server_status(sv));
    else if (say)
        fprintf(stderr, "%s: %s\n", say, ed_server_status(sv));
    ClRoom room;
    cl_room_init(&room, app, ed);
    int rc = 0;
    if (shot) {
        rc = cl_room_screenshot(&room, shot, frames, &e);
        if (rc)
            fprintf(stderr, "fight: %s\n", e.msg);
    } else {
        cl_room_run(&room, run);
    }
    cl_room_close(&room);
    int dirty = ed_dirty(ed);
    if (!shot && *run->stop && dirty)
        fprintf(stderr, "fight: stopped by a signal; the unsaved changes to \"%s\" are lost\n",
                ed_attack(ed)->name);
    ed_shutdown(ed);
    mem_free(ed);
    return rc ? 1 : 0;
}

static const CliOption edit_options[] = {
    {"--server", CLI_STRING, "HOST:PORT",
     "a fightd to save to (default $FIGHT_SERVER; none: files\n"
     "only)",
     NULL, 0, 0, NULL, 0, CLI_NONEMPTY, NULL},
    {"--as", CLI_STRING, "NAME",
     "the player there (default $FIGHT_NAME, else $USER); the\n"
     "first connection registers NAME, as fight-bot does",
     NULL, 0, 0, NULL, 0, 0, NULL},
    CL_EDITOR_WINDOW_OPTIONS,
    CLI_END,
};

const CliCommand cl_cmd_edit = {
    "edit", "the attack editor (the default command)",
    "[ATTACK.json] [--server HOST:PORT] [--as NAME]",
    "Opens the attack editor on ATTACK.json (fight-attack/1), or on the stock\n"
    "Overhead Cleave; \"edit\" may be left out. Pose the arm, set the start and end\n"
    "keys, watch the swing and its stats, save to a file; with a server, save, load\n"
    "and delete attacks there and edit your loadout. F1 in the editor shows the keys\n"
    "and the mouse; \"Fight a bot\" (F5) opens a practice match with your loadout,\n"
    "and brings you back.\n",
    edit_options,
    "Exit status: 0 closed, 1 no display, no OpenGL 3.3, no font or a bad file,\n"
    "2 bad usage. SIGINT and SIGTERM close it at the end of the frame.\n",
    edit_run};
