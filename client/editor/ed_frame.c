/* ed_frame: the editor's frame: the window's events to the UI and the view,
 * play advanced, the panels run, the scene drawn (see ed_edit.h). It sits on
 * top of the editor's files: it calls the view (ed_view.h), the panels
 * (ed_panels.h) and the actions (ed_edit.h); none of them calls it. */
#include "editor/ed_frame.h"

#include "editor/ed_panels.h"
#include "editor/ed_view.h"
#include "ui/ui.h"

#include <stdio.h>
#include <string.h>

static void ed_advance_play(Ed *ed, float dt)
{
    if (!ed->playing)
        return;
    ed->play_s += dt * (ed->slow ? ED_SLOW_FACTOR : 1.0f);
    float length = ed_swing_move_s(&ed->stats);
    if (ed->play_s >= length + (ed->loop ? ED_LOOP_PAUSE_S : 0.0f)) {
        if (ed->loop) {
            ed->play_s = 0.0f;
        } else {
            ed->playing = 0;
            ed->play_s = length;
        }
    }
}

/* The arm as this frame shows it, and where play is. */
static void ed_pose_shown(Ed *ed)
{
    ArmRot start, end;
    if (ed->show == ED_SHOW_POSE) {
        pose_to_rot(&ed->doc.pose, &ed->shown);
        return;
    }
    if (ed->playing || ed->play_s > 0.0f) {
        float s = 0.0f;
        float t = ed->play_s;
        ed->phase = ed_swing_move_at(ed->rig, &ed->doc.attack, NULL, &ed->stats, t, &ed->shown, &s);
        int ticks[3] = {ed->stats.startup_ticks, ed->stats.active_ticks, ed->stats.recovery_ticks};
        float before = 0.0f;
        for (int p = 0; p < (int)ed->phase && p < 3; p++)
            before += (float)ticks[p] / (float)RULES_TICK_HZ;
        ed->phase_ticks = ed->phase < ED_PHASE_DONE ? ticks[ed->phase] : 0;
        ed->phase_tick = (int)((t - before) * (float)RULES_TICK_HZ) + 1;
        if (ed->phase_tick > ed->phase_ticks)
            ed->phase_tick = ed->phase_ticks;
        if (ed->playing)
            ed->blend = s;
        if (ed->playing || ed->phase != ED_PHASE_DONE)
            return;
    }
    pose_to_rot(&ed->doc.attack.start, &start);
    pose_to_rot(&ed->doc.attack.end, &end);
    pose_blend(&start, &end, ed->blend, ed->doc.attack.interp, &ed->shown);
}

static void ed_title(Ed *ed, Win *win)
{
    char title[sizeof ed->title];
    snprintf(title, sizeof title, "Fight - %s%s - %.160s%s", ed->doc.attack.name,
             ed_dirty(ed) ? " (unsaved)" : "", ed->path[0] ? ed->path : "no file",
             ed->server.online ? "" : " - offline");
    win_set_title_kept(win, ed->title, sizeof ed->title, title);
}

void ed_frame(Ed *ed, Win *win, R *r, float dt)
{
    int count = 0;
    const WinEvent *events = win_events(win, &count);
    ed->view_w = (float)win->width;
    ed->view_h = (float)win->height;
    ed_server_results(ed);
    ui_input(events, count);
    ui_frame_begin(win, dt);
    ed_update(ed);
    ed_pose_shown(ed);
    ed_view_input(ed, events, count, ui_wants_mouse(), ui_wants_keyboard());
    ed_advance_play(ed, dt);
    ed_update(ed);
    ed_pose_shown(ed);
    ed_panels(ed, win);
    ed_update(ed);
    ed_pose_shown(ed);
    ed_view_scene(ed);
    ed_view_labels(ed);
    r_draw(r, &ed->scene, &ed->cam[ed->cam_kind], win->fb_width, win->fb_height);
    ui_frame_end();
    ed->message_age_s += dt;
    ed_title(ed, win);
    if (win_should_close(win)) {
        if (ed_dirty(ed) && !ed->quit_dialog) {
            ed->quit_dialog = 1;
            win_set_should_close(win, 0);
        } else if (!ed->quit_dialog) {
            ed->quit = 1;
        } else {
            win_set_should_close(win, 0);
        }
    }
}
