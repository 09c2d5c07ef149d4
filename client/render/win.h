/* win: the game's one window, its OpenGL 3.3 core context, and the input
 * events every mode reads.
 *
 * win_open makes a GLFW 3.3 window (or a hidden one, for `fight render`, the
 * tests and the benchmarks) with an OpenGL 3.3 core, forward-compatible
 * context, functions through libepoxy. It refuses, with a message saying what
 * was found, when there is no display or the display offers no OpenGL 3.3.
 *
 * Input: GLFW's callbacks turn what the user does into WinEvents and hand
 * them to win_push, the single entry of input. Tests and scripted runs call
 * win_push with synthetic events and get exactly the path a real key or mouse
 * button takes. Events queue until the mode reads them (win_events), once a
 * frame; win_push also keeps the cursor position and the buttons held.
 *
 * Coordinates: cursor positions and window sizes are in window units (what
 * GLFW calls screen coordinates); fb_width/fb_height are pixels, which differ on
 * a high-DPI display (content_scale says by how much).
 *
 * GLFW has one global state, so there is one Win at a time in a process.
 */
#ifndef FIGHT_WIN_H
#define FIGHT_WIN_H

#include "base/err.h"

#include <stddef.h>
#include <stdint.h>

#define WIN_MAX_EVENTS 512
#define WIN_TITLE_MAX 128
#define WIN_BUTTONS 3 /* left, right, middle: GLFW_MOUSE_BUTTON_1..3 */

typedef enum WinEventType {
    WIN_EV_KEY = 1, /* key, scancode, action (GLFW_PRESS/RELEASE/REPEAT), mods */
    WIN_EV_CHAR,    /* codepoint: text input */
    WIN_EV_BUTTON,  /* key = button (GLFW_MOUSE_BUTTON_*), action, mods */
    WIN_EV_MOVE,    /* x, y: the cursor, window units */
    WIN_EV_SCROLL,  /* x, y: offsets */
    WIN_EV_FOCUS    /* action: 1 the window got the keyboard, 0 it lost it */
} WinEventType;

typedef struct WinEvent {
    WinEventType type;
    int key, scancode, action, mods;
    unsigned codepoint;
    double x, y;
} WinEvent;

/* Zero fields mean the defaults. */
typedef struct WinDesc {
    const char *title; /* "Fight" */
    int width, height; /* window units; 1280 x 720 */
    int hidden;        /* no window on screen: offscreen rendering only */
    int no_vsync;      /* swap as fast as possible (benchmarks) */
    int samples;       /* multisampling of the window's own framebuffer; 0 for none (the
                        * renderer antialiases in a framebuffer of its own: r_scene.h) */
} WinDesc;

typedef struct Win {
    struct GLFWwindow *glfw;
    int width, height;       /* window units */
    int fb_width, fb_height; /* pixels */
    float content_scale;     /* pixels per window unit the system asks for */
    double cursor_x, cursor_y;
    int button_down[WIN_BUTTONS];
    int mods; /* GLFW_MOD_* of the last key or button event */
    int event_count, frame_event_count;
    int events_dropped;                   /* since the last win_events */
    WinEvent event[WIN_MAX_EVENTS];       /* the queue */
    WinEvent frame_event[WIN_MAX_EVENTS]; /* what win_events handed out */
    char gl_version[128], gl_renderer[128];
    int software; /* the renderer is a software rasteriser (Mesa's llvmpipe, softpipe) */
} Win;

/* Opens the window and makes its context current. ERR_IO when there is no
 * display, ERR_VERSION when OpenGL 3.3 core is not offered (the message says
 * which version the display has), ERR_STATE if a Win is already open. */
int win_open(Win *w, const WinDesc *desc, Err *e);
void win_close(Win *w);

/* Handles pending window-system events (the callbacks call win_push) and
 * refreshes the sizes. */
void win_poll(Win *w);
void win_swap(Win *w);
int win_should_close(const Win *w);
void win_set_should_close(Win *w, int close);
void win_set_title(Win *w, const char *title);
/* Sets the title only when it differs from kept (the one last set this way,
 * a buffer of cap bytes), and keeps it: a room's title made every frame. */
void win_set_title_kept(Win *w, char *kept, size_t cap, const char *title);

/* The one entry of input (see above). When the queue is full the event is
 * dropped and counted; the cursor and button state are kept either way. */
void win_push(Win *w, const WinEvent *ev);
/* The events queued since the last call, moved out of the queue: the array
 * stays valid until the next win_events. */
const WinEvent *win_events(Win *w, int *count);

/* Seconds since win_open (monotonic). */
double win_time(void);

#endif
