/* ed_panels: the editor's ImGui panels. They act through the ed_* calls of
 * ed_edit.h. */
#ifndef FIGHT_ED_PANELS_H
#define FIGHT_ED_PANELS_H

#include "editor/ed_edit.h"

/* This frame's panels, laid out for the window's size. */
void ed_panels(Ed *ed, Win *win);

#endif
