/* ui_drive: driving the fight program's window as a player does, for the UI
 * tests. Synthetic events go through win_push (the path GLFW's callbacks
 * take) and a frame of the test's own runs after each, as a real window
 * would draw one; ImGui's widgets are found by the rectangles they had in the
 * last frame (ui_rect). One window at a time: drive_init names it and the
 * test's frame function. */
#ifndef FIGHT_UI_DRIVE_H
#define FIGHT_UI_DRIVE_H

#include "render/win.h"

void drive_init(Win *win, void (*frame)(void));
void drive_frames(int n);
/* An event into the queue, no frame. */
void drive_push(WinEvent ev);
void drive_key_event(int key, int action, int mods);
/* These run a frame after the event. */
void drive_move(double x, double y);
void drive_button(int button, int action, int mods);
void drive_click_at(double x, double y, int mods);
/* A key, with Ctrl and/or Shift held around it as a keyboard sends them. */
void drive_key(int key, int mods);
void drive_type_text(const char *s);
/* The centre of the widget labelled label, scrolled into the window first
 * when its panel has it below or above the edge; fails the test if it is
 * not there. */
void drive_widget_centre(const char *label, double *x, double *y);
void drive_click_widget(const char *label);
/* Ctrl+click turns a slider into a number field; the text comes in selected. */
void drive_type_into_slider(const char *label, const char *number);
void drive_type_into_field(const char *label, const char *text);

#endif
