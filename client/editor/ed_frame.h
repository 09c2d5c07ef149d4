/* ed_frame: the editor's frame, on top of its view, panels and actions (see
 * ed_edit.h). */
#ifndef FIGHT_ED_FRAME_H
#define FIGHT_ED_FRAME_H

#include "editor/ed_edit.h"

/* One frame: reads the window's events, runs the UI and the view, advances
 * play by dt seconds, and draws into the bound framebuffer, which is the
 * window's size in pixels (the window's own, which the caller then swaps, or
 * an offscreen one for a screenshot). */
void ed_frame(Ed *ed, Win *win, R *r, float dt);

#endif
