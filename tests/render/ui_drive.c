/* ui_drive: synthetic input for the UI tests (see ui_drive.h). */
#include "ui_drive.h"

#include "test_util.h"
#include "ui/ui.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

/* The window and frame of the test running: test state, one per process. */
static Win *drive_win;
static void (*drive_frame)(void);

void drive_init(Win *win, void (*frame)(void))
{
    drive_win = win;
    drive_frame = frame;
}

void drive_frames(int n)
{
    for (int i = 0; i < n; i++)
        drive_frame();
}

void drive_push(WinEvent ev)
{
    win_push(drive_win, &ev);
}

void drive_key_event(int key, int action, int mods)
{
    drive_push((WinEvent){.type = WIN_EV_KEY, .key = key, .action = action, .mods = mods});
}

void drive_move(double x, double y)
{
    drive_push((WinEvent){.type = WIN_EV_MOVE, .x = x, .y = y});
    drive_frame();
}

void drive_button(int button, int action, int mods)
{
    drive_push((WinEvent){.type = WIN_EV_BUTTON, .key = button, .action = action, .mods = mods});
    drive_frame();
}

void drive_click_at(double x, double y, int mods)
{
    drive_move(x, y);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, mods);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, mods);
    drive_frame();
}

void drive_key(int k, int mods)
{
    if (mods & GLFW_MOD_CONTROL)
        drive_key_event(GLFW_KEY_LEFT_CONTROL, GLFW_PRESS, GLFW_MOD_CONTROL);
    if (mods & GLFW_MOD_SHIFT)
        drive_key_event(GLFW_KEY_LEFT_SHIFT, GLFW_PRESS, mods);
    drive_frame();
    drive_key_event(k, GLFW_PRESS, mods);
    drive_frame();
    drive_key_event(k, GLFW_RELEASE, mods);
    if (mods & GLFW_MOD_SHIFT)
        drive_key_event(GLFW_KEY_LEFT_SHIFT, GLFW_RELEASE, mods & ~GLFW_MOD_SHIFT);
    if (mods & GLFW_MOD_CONTROL)
        drive_key_event(GLFW_KEY_LEFT_CONTROL, GLFW_RELEASE, 0);
    drive_frame();
}

void drive_type_text(const char *s)
{
    for (; *s; s++)
        drive_push((WinEvent){.type = WIN_EV_CHAR, .codepoint = (unsigned char)*s});
    drive_frame();
}

/* A widget whose centre is below (or above) where its panel can be seen (the
 * display's edge, or a scrolling region's) is in a panel that scrolls: the wheel over that
 * panel (DRIVE_EDGE in from the edge it is past, beyond the panels'
 * margins) brings it in, as a player would scroll. */
#define DRIVE_SCROLLS_MAX 40
#define DRIVE_EDGE 32.0f

void drive_widget_centre(const char *label, double *x, double *y)
{
    float rx, ry, rw, rh, vx, vy, vw, vh;
    for (int scrolls = 0;; scrolls++) {
        if (ui_rect(label, &rx, &ry, &rw, &rh) || ui_rect_view(label, &vx, &vy, &vw, &vh))
            fail_msg("no widget \"%s\" on screen", label);
        /* Seen enough to click: its centre inside (a selectable's rectangle
         * runs a pixel or two past its region's clip). */
        float cy = ry + rh * 0.5f;
        int below = cy > vy + vh, above = cy < vy;
        if (!below && !above)
            break;
        if (scrolls == DRIVE_SCROLLS_MAX)
            fail_msg("widget \"%s\" stays out of sight (at y %.0f, its panel seen from %.0f to "
                     "%.0f) after %d turns of the wheel",
                     label, (double)ry, (double)vy, (double)(vy + vh), scrolls);
        float edge = vh > 4.0f * DRIVE_EDGE ? DRIVE_EDGE : vh * 0.25f;
        drive_move(rx + rw * 0.5f, below ? vy + vh - edge : vy + edge);
        drive_push((WinEvent){.type = WIN_EV_SCROLL, .x = 0.0, .y = below ? -1.0 : 1.0});
        drive_frame();
    }
    *x = rx + rw * 0.5f;
    *y = ry + rh * 0.5f;
}

void drive_click_widget(const char *label)
{
    double x, y;
    drive_widget_centre(label, &x, &y);
    drive_click_at(x, y, 0);
}

void drive_type_into_slider(const char *label, const char *number)
{
    double x, y;
    drive_widget_centre(label, &x, &y);
    drive_move(x, y);
    drive_key_event(GLFW_KEY_LEFT_CONTROL, GLFW_PRESS, GLFW_MOD_CONTROL);
    drive_frame();
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, GLFW_MOD_CONTROL);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, GLFW_MOD_CONTROL);
    drive_key_event(GLFW_KEY_LEFT_CONTROL, GLFW_RELEASE, 0);
    drive_frame();
    drive_key('A', GLFW_MOD_CONTROL);
    drive_type_text(number);
    drive_key(GLFW_KEY_ENTER, 0);
}

void drive_type_into_field(const char *label, const char *text)
{
    drive_click_widget(label);
    drive_key('A', GLFW_MOD_CONTROL);
    drive_type_text(text);
    drive_key(GLFW_KEY_ENTER, 0);
}
