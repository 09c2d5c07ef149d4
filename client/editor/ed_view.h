/* ed_view: the editor's 3D view: its keys and mouse, the scene it draws and
 * the labels over it. It acts through the ed_* calls of ed_edit.h. */
#ifndef FIGHT_ED_VIEW_H
#define FIGHT_ED_VIEW_H

#include "editor/ed_edit.h"

/* The frame's events to the view; ui_mouse, ui_keys: the UI has them. */
void ed_view_input(Ed *ed, const WinEvent *events, int count, int ui_mouse, int ui_keys);
/* The scene of this frame into ed's RScene. */
void ed_view_scene(Ed *ed);
/* The labels over the view (the keys, the hit, the selected bone). */
void ed_view_labels(Ed *ed);

#endif
