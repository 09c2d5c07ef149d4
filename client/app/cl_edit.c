/* cl_edit: `fight edit` (and plain `fight`): the attack editor in a window
 * until the player quits or a signal asks it to end; its Fight button opens
 * a practice match in the same window (cl_room.h). */
#include "app/cl.h"

#include "app/cl_app.h"
#include "app/cl_room.h"
#include "editor/ed_edit.h"
#include "base/mem.h"
#include "io/rig_file.h"

#include <stdlib.h>
#include <string.h>

static int edit_run(const ClRun *run, int argc, char **argv)
{
    EdArgs args = {NULL, getenv("FIGHT_SERVER"), getenv("FIGHT_NAME")};
    const char *shot = NULL;
    int frames = 3, width = 1280, height = 720;
    if (args.server && !args.server[0])
        args.server = NULL;
    for (int i = 0; i < argc; i++) {
        const char *o = argv[i];
        if (strcmp(o, "--server") == 0 || strcmp(o, "--as") == 0 ||
            strcmp(o, "--screenshot") == 0 || strcmp(o, "--frames") == 0 ||
            strcmp(o, "--size") == 0) {
            const char *v = cl_option_value(argc, argv, &i);
            if (!v)
                return 2;
            if (strcmp(o, "--server") == 0)
                args.server = v;
            else if (strcmp(o, "--as") == 0)
                args.name = v;
            else if (strcmp(o, "--screenshot") == 0)
                shot = v;
            else if (strcmp(o, "--frames") == 0 ? cl_parse_int(v, o, 1, 10000, &frames)
                                                : cl_parse_size(v, o, 320, 4096, &width, &height))
                return 2;
        } else if (o[0] == '-' && o[1]) {
            fprintf(stderr, "fight edit: unknown option \"%s\" (see fight edit --help)\n", o);
            return 2;
        } else if (args.file) {
            fprintf(stderr, "fight edit: one ATTACK.json at a time (\"%s\" and \"%s\")\n",
                    args.file, o);
            return 2;
        } else {
            args.file = o;
        }
    }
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

const ClCommand cl_cmd_edit = {
    "edit", "the attack editor (the default command)",
    "usage: fight [edit] [ATTACK.json] [--server HOST:PORT] [--as NAME]\n\n"
    "Opens the attack editor on ATTACK.json (fight-attack/1), or on the stock\n"
    "Overhead Cleave. Pose the arm, set the start and end keys, watch the swing and\n"
    "its stats, save to a file; with a server, save, load and delete attacks there\n"
    "and edit your loadout. F1 in the editor shows the keys and the mouse; \"Fight\n"
    "a bot\" (F5) opens a practice match with your loadout, and brings you back.\n\n"
    "  --server HOST:PORT  a fightd to save to (default $FIGHT_SERVER; none: files only)\n"
    "  --as NAME           the player there (default $FIGHT_NAME, else $USER); the\n"
    "                      first connection registers NAME, as fight-bot does\n"
    "  --size WxH          the window, default 1280x720\n"
    "  --screenshot FILE.png  draw --frames N frames (default 3) in a hidden window\n"
    "                      and write the last as a PNG, then quit\n\n"
    "Exit status: 0 closed, 1 no display, no OpenGL 3.3, no font or a bad file,\n"
    "2 bad usage. SIGINT and SIGTERM close it at the end of the frame.\n",
    edit_run};
