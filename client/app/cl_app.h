/* cl_app: what every mode of the fight program shares: the rig, the window
 * with its GL context, the renderer and the UI. The editor is one mode; fights
 * and replays open the same ClApp and bring their own frame. */
#ifndef FIGHT_CL_APP_H
#define FIGHT_CL_APP_H

#include "render/win.h"
#include "render/r_scene.h"
#include "ui/ui.h"

typedef struct ClApp {
    Rig rig;
    Win win;
    R *r; /* large (its vertex staging): allocated */
    int ui_on;
    char font[UI_FONT_PATH_MAX];
} ClApp;

/* Zero fields mean the defaults (a visible 1280 x 720 window with the UI). */
typedef struct ClAppDesc {
    const char *title;
    int width, height;
    int hidden;   /* no window on screen (tests) */
    int no_vsync; /* benchmarks */
} ClAppDesc;

/* Loads the rig, finds the font, opens the window, starts the renderer and
 * the UI. On failure everything made so far is closed again, and the message
 * says what was missing (no display, no OpenGL 3.3, no font). */
int cl_app_open(ClApp *app, const ClAppDesc *desc, Err *e);
void cl_app_close(ClApp *app);

#endif
