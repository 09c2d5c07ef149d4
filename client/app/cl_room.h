/* cl_room: the rooms of the one window and the way between them: the attack
 * editor and the fight room (fight mode and replay mode, fm_fight.h).
 *
 * `fight edit` starts in the editor; its "Fight a bot" button (or F5) opens a
 * practice match with the editor's loadout, "Fight a server bot" (F6, when
 * online) a match against the server's bot on the editor's connection, and
 * "Back to the editor" returns to the editor as it was left (conceding a
 * server match still on). Its Matches window (F7) opens a live match to
 * watch, or a stored one fetched into replay mode, the same way. `fight fight` and `fight replay` start in the
 * fight room, and quitting it ends the program. The room owns what the fight
 * room needs to outlive a frame: the bot scripts of a practice match.
 */
#ifndef FIGHT_CL_ROOM_H
#define FIGHT_CL_ROOM_H

#include "app/cl.h"
#include "app/cl_app.h"
#include "editor/ed_edit.h"
#include "fight/fm_fight.h"

/* A practice match to open. */
typedef struct ClPractice {
    Loadout loadout;       /* the player's (count 0: the stock loadout) */
    const char *bot;       /* a stock bot's name or a .bot file (NULL: CL_DEFAULT_BOT) */
    const char *autopilot; /* a bot that plays the player's fighter, or NULL */
    MatchOptions options;
    FmDesc fight; /* how the room opens; rig and from_editor are filled in */
} ClPractice;

typedef struct ClRoom {
    ClApp *app;
    Ed *ed; /* the editor, or NULL when the program opened straight into a fight */
    Fm *fm; /* the fight room while it is open */
    ScriptProgram *bot, *autopilot; /* the open practice match's scripts */
    FmDesc editor_fight;            /* how the editor's fights open (keys, render mode) */
    int quit;
} ClRoom;

void cl_room_init(ClRoom *room, ClApp *app, Ed *ed);
/* Opens the fight room on a source (owned by the room from here on, even on
 * failure). */
int cl_room_open(ClRoom *room, FmSource *src, const FmDesc *desc, Err *e);
/* Opens a practice match (the bot compiled, the match set up). */
int cl_room_practice(ClRoom *room, const ClPractice *p, Err *e);
/* Opens a match on a server (fm_net.h; desc->net owned when desc->own_net). */
int cl_room_net(ClRoom *room, const FmNetDesc *net, const FmDesc *desc, Err *e);
/* Opens a replay file, or a replay blob (a match fetched from a server; name
 * names it in messages and the title). */
int cl_room_replay(ClRoom *room, const char *path, const FmDesc *desc, Err *e);
int cl_room_replay_blob(ClRoom *room, const uint8_t *blob, size_t len, const char *name,
                        const FmDesc *desc, Err *e);
/* One frame of the room the window is in (and a move to another when asked). */
void cl_room_frame(ClRoom *room, float dt);
int cl_room_done(const ClRoom *room);
/* Frames until the player quits or a signal asks to stop. */
void cl_room_run(ClRoom *room, const ClRun *run);
/* frames frames of 1/60 s in an offscreen target of the window's size, the
 * last written as a PNG. */
int cl_room_screenshot(ClRoom *room, const char *out, int frames, Err *e);
void cl_room_close(ClRoom *room);

#endif
