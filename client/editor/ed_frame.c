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
    if (!ed->play.playing)
        return;
    ed->play.play_s += dt * (ed->play.slow ? ED_SLOW_FACTOR : 1.0f);
    float length = ed_swing_move_s(&ed->work.stats);
    if (ed->play.play_s >= length + (ed->play.loop ? ED_LOOP_PAUSE_S : 0.0f)) {
        if (ed->play.loop) {
            ed->play.play_s = 0.0f;
        } else {
            ed->play.playing = 0;
            ed->play.play_s = length;
        }
    }
}

/* The arm as this frame shows it, and where play is. */
static void ed_pose_shown(Ed *ed)
{
    ArmRot start, end;
    if (ed->play.show == ED_SHOW_POSE) {
        pose_to_rot(&ed->work.doc.pose, &ed->play.shown);
        return;
    }
    if (ed->play.playing || ed->play.play_s > 0.0f) {
        float s = 0.0f;
        float t = ed->play.play_s;
        ed->play.phase = ed_swing_move_at(ed->rig, &ed->work.doc.attack, NULL, &ed->work.stats, t,
                                          &ed->play.shown, &s);
        int ticks[3] = {ed->work.stats.startup_ticks, ed->work.stats.active_ticks,
                        ed->work.stats.recovery_ticks};
        float before = 0.0f;
        for (int p = 0; p < (int)ed->play.phase && p < 3; p++)
            before += (float)ticks[p] / (float)RULES_TICK_HZ;
        ed->play.phase_ticks = ed->play.phase < ED_PHASE_DONE ? ticks[ed->play.phase] : 0;
        ed->play.phase_tick = (int)((t - before) * (float)RULES_TICK_HZ) + 1;
        if (ed->play.phase_tick > ed->play.phase_ticks)
            ed->play.phase_tick = ed->play.phase_ticks;
        if (ed->play.playing)
            ed->play.blend = s;
        if (ed->play.playing || ed->play.phase != ED_PHASE_DONE)
            return;
    }
    pose_to_rot(&ed->work.doc.attack.start, &start);
    pose_to_rot(&ed->work.doc.attack.end, &end);
    pose_blend(&start, &end, ed->play.blend, ed->work.doc.attack.interp, &ed->play.shown);
}

static void ed_title(Ed *ed, Win *win)
{
    char title[sizeof ed->panel.title];
    snprintf(title, sizeof title, "Fight - %s%s - %.160s%s", ed->work.doc.attack.name,
             ed_dirty(ed) ? " (unsaved)" : "", ed->work.path[0] ? ed->work.path : "no file",
             ed->online.server.online ? "" : " - offline");
    win_set_title_kept(win, ed->panel.title, sizeof ed->panel.title, title);
}

void ed_frame(Ed *ed, Win *win, R *r, float dt)
{
    int count = 0;
    const WinEvent *events = win_events(win, &count);
    ed->view.w = (float)win->width;
    ed->view.h = (float)win->height;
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
    r_draw(r, &ed->view.scene, &ed->view.cam[ed->view.cam_kind], win->fb_width, win->fb_height);
    ui_frame_end();
    ed->panel.message_age_s += dt;
    ed_title(ed, win);
    if (win_should_close(win)) {
        if (ed_dirty(ed) && !ed->panel.quit_dialog) {
            ed->panel.quit_dialog = 1;
            win_set_should_close(win, 0);
        } else if (!ed->panel.quit_dialog) {
            ed->panel.quit = 1;
        } else {
            win_set_should_close(win, 0);
        }
    }
}
