/* ui: panels, text and widgets, a thin C face of Dear ImGui (Debian's
 * libimgui-dev 1.86, with the GLFW and OpenGL 3 backends built into its
 * library). ui.cpp is the project's only C++: it holds just the calls below,
 * each a line or two over ImGui.
 *
 * Input reaches ImGui through ui_input, from the same WinEvent queue the 3D
 * view reads (win.h), so synthetic events from a test drive the widgets
 * exactly as a real mouse and keyboard do: the backend gets the key, text,
 * scroll and button events through its callback functions (it installs no
 * callbacks of its own), and the cursor position and the buttons held come
 * from the Win, not from polling GLFW.
 *
 * Widgets report with UI_CHANGED (the value moved this frame) and UI_DONE (an
 * edit just finished: the slider let go, the field left or Enter pressed),
 * which is where the editor records an undo step. Every widget made here
 * notes its rectangle under its label, so a test can find where to click
 * (ui_rect). Labels follow ImGui's rules: "Text##id" shows "Text";
 * "Text###id" too, and its id is "###id" alone (for rows whose text
 * changes), which is also the name ui_rect finds it by.
 *
 * The font is the first of data/fonts.txt's files that can be read, or
 * $FIGHT_FONT; ui_init fails with the list it tried when there is none.
 * ImGui keeps one global context: one ui per process, like win. Screen
 * positions and sizes are window units, y down.
 */
#ifndef FIGHT_UI_H
#define FIGHT_UI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" { /* the C headers below too: ui.cpp links against their C functions */
#endif

#include "render/win.h"
#include "base/err.h"

#define UI_CHANGED 1
#define UI_DONE 2

#define UI_FONT_PX 15.0f /* at a content scale of 1 */
#define UI_FONT_PATH_MAX 512

/* Window flags for ui_begin. */
#define UI_WIN_FIXED 1    /* no moving, no resizing, no collapsing */
#define UI_WIN_AUTOSIZE 2 /* the height follows the contents */
#define UI_WIN_NO_TITLE 4
#define UI_WIN_TRANSPARENT 8
#define UI_WIN_NO_INPUT 16 /* the mouse goes through it (the fight HUD) */

/* The font file to use (ui_font.c, in C: it reads the embedded
 * data/fonts.txt): $FIGHT_FONT when set, else the first listed file that can
 * be read. ERR_NOTFOUND naming every file it tried and the package to install. */
int ui_find_font(char *path, size_t size, Err *e);
/* Starts ImGui on the window's GL context with the font at font_path, sized
 * for the window's content scale. ERR_IO when the font cannot be read. */
int ui_init(Win *win, const char *font_path, Err *e);
void ui_shutdown(void);

/* Hands a frame's events to ImGui (see above). */
void ui_input(const WinEvent *events, int count);
/* Starts a UI frame of dt seconds (0: the backend's clock). */
void ui_frame_begin(const Win *win, float dt);
/* Draws the frame's UI over whatever is in the window's framebuffer. */
void ui_frame_end(void);
/* ImGui wants this frame's mouse (the cursor is over a panel, or a widget is
 * held) or keyboard (a text field has focus): the 3D view leaves them alone. */
int ui_wants_mouse(void);
int ui_wants_keyboard(void);
/* The font's size in window units, for laying out. */
float ui_line_height(void);

/* The rectangle the widget labelled label had in the last frame that drew
 * it; 0, or ERR_NOTFOUND. */
int ui_rect(const char *label, float *x, float *y, float *w, float *h);
/* Where on the display that widget can be seen: its window's rectangle (a
 * scrolling region's, inside one) cut to the display. A widget outside it is
 * scrolled out of sight. */
int ui_rect_view(const char *label, float *x, float *y, float *w, float *h);

/* What the panels said, for tests. With ui_keep_text(1) every piece of text
 * a panel draws (ui_text and its kin, a heading, big text, a bar's text) is
 * kept as a line under the title its ui_begin had, in the order drawn; text
 * put on the same line with ui_same_line is a line of its own. ui_drawn
 * answers from the last finished frame, like ui_rect. Off after ui_init:
 * play keeps nothing. At most UI_KEPT_LINES lines a frame, each cut to
 * UI_KEPT_TEXT - 1 bytes. */
#define UI_KEPT_LINES 256
#define UI_KEPT_TEXT 192
void ui_keep_text(int on);
/* The n-th line (from 0) that the panel titled panel drew, or NULL. */
const char *ui_drawn(const char *panel, int n);

/* Windows. ui_begin returns 1 when the contents are visible; ui_end always. */
int ui_begin(const char *title, float x, float y, float w, float h, int flags);
void ui_end(void);
/* A region of the window whose contents scroll on their own, w x h (0: the
 * width left; a negative h leaves that much of the window below it for what
 * follows). Always paired with ui_end_child. */
void ui_begin_child(const char *id, float w, float h);
void ui_end_child(void);

void ui_text(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
void ui_text_color(float r, float g, float b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
void ui_text_wrapped(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
/* Coloured text that a test can find: label's text before "##" is shown, and
 * ui_rect finds it by the whole label (a state tag, such as "limit##bone.x"). */
void ui_tag(const char *label, float r, float g, float b);
void ui_heading(const char *text);
void ui_separator(void);
void ui_same_line(void);
void ui_spacing(void);
/* The next widget's width (window units; negative: leave that much at the right). */
void ui_next_width(float w);
void ui_tooltip(const char *text); /* for the last widget, when hovered */
void ui_push_id(int id);
void ui_pop_id(void);
void ui_begin_disabled(int disabled);
void ui_end_disabled(void);
int ui_collapsing(const char *label, int open_at_first);

/* 1 when clicked. */
int ui_button(const char *label);
int ui_small_button(const char *label);
/* 1 when clicked (the caller sets the choice). */
int ui_radio(const char *label, int active);
int ui_selectable(const char *label, int selected);
/* UI_CHANGED | UI_DONE. */
int ui_checkbox(const char *label, int *v);
/* A slider over [lo, hi] that never leaves it, typed values included
 * (Ctrl+click types a number). */
int ui_slider(const char *label, float *v, float lo, float hi, const char *fmt);
int ui_input_text(const char *label, char *buf, size_t size);
/* A drop-down of count items; *current is the index. */
int ui_combo(const char *label, int *current, const char *const *items, int count);

/* A line plot of values[0..count) on [0, vmax], width x height (0: the
 * panel's width), with a vertical line at fraction mark (yellow) and at
 * fraction contact (red) of the way along when they are in [0, 1]. */
void ui_plot(const char *label, const float *values, int count, float vmax, float width,
             float height, float mark, float contact, const char *overlay);

/* Text drawn over the 3D view (behind the panels), at a screen point. */
void ui_label(float x, float y, float r, float g, float b, const char *text);

/* Text at scale times the font's size (a banner, the round timer). */
void ui_text_big(float scale, float r, float g, float b, const char *text);
/* A bar filled to fraction (0 to 1) in a colour, w x h (w 0: the panel's
 * width), with text over it. */
void ui_bar(float fraction, float w, float h, float r, float g, float b, const char *text);
/* A bar cut into count segments of the given lengths (each in its rgb), and
 * a white mark at fraction marker of the whole (none when outside [0, 1]):
 * an attack's startup, active and recovery frames. */
void ui_segments(const float *length, const float (*rgb)[3], int count, float w, float h,
                 float marker);

#ifdef __cplusplus
}
#endif

#endif
