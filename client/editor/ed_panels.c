/* ed_panels: the editor's ImGui panels: the pose and the swing on the left,
 * the stats, the server and the chain on the right, the file at the bottom
 * left, the message bar, the guide and the questions (see ed_edit.h). Every
 * change goes through an ed_* action, so the panels, the keys and the tests
 * act alike. Widget labels are what the UI test clicks (ui_rect). */
#include "editor/ed_panels.h"

#include "assets/assets.h"
#include "fight/fm_practice.h"
#include "mocap/retarget.h"
#include "base/text.h"
#include "ui/theme.h"
#include "ui/ui.h"

#include <stdio.h>
#include <string.h>

#define ED_PANEL_W 318.0f
#define ED_MARGIN 8.0f
#define ED_DEG "\xc2\xb0" /* the degree sign, UTF-8 */

static const char *const ed_mode_items[R_MODES] = {"rigid segments (fig. 2)", "rigid skin (fig. 3)",
                                                   "weighted skin (fig. 4)", "dual quaternion skin",
                                                   "weight heat map"};

static void ed_say_err(Ed *ed, int rc, const Err *e)
{
    if (rc)
        ed_say(ed, 1, "%s", e->msg);
}

/* ---- Pose and swing (left) ---- */

static void ed_panel_bones(Ed *ed)
{
    ui_heading("Bone (1, 2, 3 or click it)");
    static const char *const radio[ARM_BONES] = {"1 upper arm##bone", "2 lower arm##bone",
                                                 "3 hand##bone"};
    for (int b = 0; b < ARM_BONES; b++) {
        if (b)
            ui_same_line();
        if (ui_radio(radio[b], ed->sel.bone == b))
            ed_select_bone(ed, b);
    }
    /* In the preview the sliders show the arm as shown; touching one grabs it. */
    ArmPose shown = ed->work.doc.pose;
    if (ed->play.show == ED_SHOW_PREVIEW) {
        retarget_pose_from_rot(ed->rig, &ed->play.shown, &shown);
        pose_clamp(ed->rig, &shown, NULL);
    }
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &ed->rig->bone[b];
        if (b == ed->sel.bone)
            ui_text_color(THEME_RGB(THEME_BONE_SELECTED), "%s", pose_bone_name(b));
        else
            ui_text_color(THEME_RGB(THEME_DIM), "%s", pose_bone_name(b));
        for (int a = 0; a < 3; a++) {
            char label[64];
            static const char axis[3] = {'X', 'Y', 'Z'};
            int held = ed_at_limit(ed->rig, &shown, b, a);
            snprintf(label, sizeof label, "%c [%g, %g]##%s.%c", axis[a], (double)rb->min_deg[a],
                     (double)rb->max_deg[a], pose_bone_name(b), "xyz"[a]);
            float v = ed_pose_angle(&shown, b, a);
            ui_next_width(150.0f);
            if (!ed_axis_turns(ed->rig, b, a)) {
                ui_begin_disabled(1);
                ui_slider(label, &v, rb->min_deg[a], rb->min_deg[a] + 1.0f, "%.1f" ED_DEG);
                ui_end_disabled();
            } else {
                int f = ui_slider(label, &v, rb->min_deg[a], rb->max_deg[a], "%.1f" ED_DEG);
                if (f & UI_CHANGED)
                    ed_set_angle(ed, b, a, v, 0);
                if (f & UI_DONE)
                    ed_set_angle(ed, b, a, ed_pose_angle(&ed->work.doc.pose, b, a), 1);
            }
            if (held) {
                char tag[64];
                snprintf(tag, sizeof tag, "limit##%s.%c", pose_bone_name(b), "xyz"[a]);
                ui_same_line();
                ui_tag(tag, THEME_RGB(THEME_LIMIT));
            }
        }
    }
    ui_text_color(THEME_RGB(THEME_HINT), "Ctrl+click a slider to type an angle");
}

static void ed_panel_keys(Ed *ed)
{
    ui_separator();
    ui_heading("Keys");
    if (ui_button("Set start (S)"))
        ed_set_key(ed, ED_KEY_START);
    ui_same_line();
    if (ui_button("Set end (E)"))
        ed_set_key(ed, ED_KEY_END);
    if (ui_small_button("Pose from start"))
        ed_take_key(ed, ED_KEY_START);
    ui_tooltip("Shift+S: the start key back onto the arm");
    ui_same_line();
    if (ui_small_button("Pose from end"))
        ed_take_key(ed, ED_KEY_END);
    ui_tooltip("Shift+E: the end key back onto the arm");
    const ArmPose *key =
        ed->work.doc.key == ED_KEY_START ? &ed->work.doc.attack.start : &ed->work.doc.attack.end;
    int same = memcmp(key, &ed->work.doc.pose, sizeof *key) == 0;
    ui_text("The arm: %s%s", ed->work.doc.key == ED_KEY_START ? "the start key" : "the end key",
            same ? "" : ", changed (not set yet)");
    ui_text("Interpolation (N):");
    ui_same_line();
    if (ui_radio("SLERP##interp", ed->work.doc.attack.interp == INTERP_SLERP))
        ed_set_interp(ed, INTERP_SLERP);
    ui_same_line();
    if (ui_radio("NLERP##interp", ed->work.doc.attack.interp == INTERP_NLERP))
        ed_set_interp(ed, INTERP_NLERP);
}

static void ed_panel_swing(Ed *ed)
{
    float s = ed->play.blend;
    ui_next_width(170.0f);
    if (ui_slider("Blend##blend", &s, 0.0f, 1.0f, "%.2f") & UI_CHANGED)
        ed_set_blend(ed, s);
    ui_tooltip("0 the start key, 1 the end key; Left and Right step it");
    ui_same_line();
    if (ui_button(ed->play.playing ? "Pause (Space)##play" : "Play (Space)##play")) {
        if (ed->play.playing)
            ed->play.playing = 0;
        else
            ed_play(ed, 1);
    }
    ui_same_line();
    ui_checkbox("Loop (L)##loop", &ed->play.loop);
    ui_same_line();
    ui_checkbox("Slow##slow", &ed->play.slow);
    ui_tooltip("a quarter of game speed");
    ui_same_line();
    if (ed->play.show == ED_SHOW_PREVIEW && (ed->play.playing || ed->play.play_s > 0.0f)) {
        static const char *const phase[] = {"startup", "active", "recovery", "done"};
        ui_text("%s %d/%d%s", phase[ed->play.phase], ed->play.phase_tick, ed->play.phase_ticks,
                ed->play.slow ? " (x1/4)" : "");
    } else {
        ui_text("%s", ed->play.show == ED_SHOW_POSE ? "the pose (P)" : "the swing (P)");
    }
}

static void ed_panel_view(Ed *ed)
{
    int mode = (int)ed->view.mode;
    ui_next_width(190.0f);
    if (ui_combo("(M)##mode", &mode, ed_mode_items, R_MODES))
        ed->view.mode = (RMode)mode;
    ui_same_line();
    if (ui_radio("Orbit##cam", ed->view.cam_kind == CAM_ORBIT))
        ed->view.cam_kind = CAM_ORBIT;
    ui_same_line();
    if (ui_radio("First person (C)##cam", ed->view.cam_kind == CAM_FIRST_PERSON))
        ed->view.cam_kind = CAM_FIRST_PERSON;
    ui_checkbox("Ghosts (G)##ghosts", &ed->view.ghosts);
    ui_same_line();
    ui_checkbox("Trail (T)##trail", &ed->view.trail);
    ui_same_line();
    ui_checkbox("Dummy (O)##dummy", &ed->view.opponent);
    ui_same_line();
    ui_checkbox("SLERP/NLERP (V)##compare", &ed->view.compare);
    ui_tooltip("marks where the tip is at each in-between under SLERP (yellow) and NLERP (cyan)");
    ui_same_line();
    ui_begin_disabled(!ed_undo_can_undo(&ed->work.undo));
    if (ui_button("Undo##undo"))
        ed_undo(ed);
    ui_end_disabled();
    ui_tooltip(ed_undo_can_undo(&ed->work.undo) ? ed_undo_next_undo(&ed->work.undo)
                                                : "nothing to undo");
    ui_same_line();
    ui_begin_disabled(!ed_undo_can_redo(&ed->work.undo));
    if (ui_button("Redo##redo"))
        ed_redo(ed);
    ui_end_disabled();
    ui_tooltip(ed_undo_can_redo(&ed->work.undo) ? ed_undo_next_redo(&ed->work.undo)
                                                : "nothing to redo");
    ui_tooltip("Ctrl+Z undoes, Ctrl+Shift+Z redoes");
}

/* ---- The file (bottom left) ---- */

static void ed_open_pending(Ed *ed)
{
    Err e;
    int rc = ERR_OK;
    if (ed->panel.pending == ED_OPEN_FILE)
        rc = ed_open_file(ed, ed->panel.path_field, &e);
    else if (ed->panel.pending == ED_OPEN_STOCK)
        ed_open_stock(ed, ed->panel.stock);
    else if (ed->panel.pending == ED_OPEN_SERVER)
        rc = ed_server_load(ed, ed->panel.pending_id, &e);
    ed_say_err(ed, rc, &e);
    ed->panel.pending = ED_OPEN_NONE;
}

/* Opens now, or asks first when that would drop unsaved changes. */
static void ed_ask_open(Ed *ed, EdOpen what, int64_t id)
{
    ed->panel.pending = what;
    ed->panel.pending_id = id;
    if (!ed_dirty(ed))
        ed_open_pending(ed);
}

static void ed_panel_file(Ed *ed)
{
    ui_heading(ed_dirty(ed) ? "Attack (unsaved changes)" : "Attack");
    ui_next_width(-60.0f);
    int f = ui_input_text("Name##name", ed->panel.name_field, sizeof ed->panel.name_field);
    if (f & UI_DONE) {
        Err e;
        if (text_check_name(ed->panel.name_field, ATTACK_NAME_MAX, "attack name", &e)) {
            ed_say(ed, 1, "%s", e.msg);
            snprintf(ed->panel.name_field, sizeof ed->panel.name_field, "%s",
                     ed->work.doc.attack.name);
        } else if (strcmp(ed->panel.name_field, ed->work.doc.attack.name) != 0) {
            snprintf(ed->work.doc.attack.name, sizeof ed->work.doc.attack.name, "%s",
                     ed->panel.name_field);
            ed_commit(ed, "rename");
        }
    }
    ui_next_width(-60.0f);
    ui_input_text("File##path", ed->panel.path_field, sizeof ed->panel.path_field);
    if (ui_button("Open##file"))
        ed_ask_open(ed, ED_OPEN_FILE, 0);
    ui_tooltip("import: read the fight-attack/1 JSON file named above");
    ui_same_line();
    if (ui_button("Save##file")) {
        Err e;
        ed_say_err(ed, ed_save_file(ed, ed->panel.path_field, &e), &e);
    }
    ui_tooltip("export: write the attack to the file named above (Ctrl+S)");
    ui_same_line();
    ui_text("%s", ed->work.path[0] ? ed->work.path : "(no file yet)");
    int stock = ed->panel.stock, n = asset_stock_count();
    const char *items[16];
    char names[16][48];
    for (int i = 0; i < n && i < 16; i++) {
        const char *full = asset_stock_name(i);
        snprintf(names[i], sizeof names[i], "%s", full + strlen("attacks/"));
        items[i] = names[i];
    }
    ui_next_width(170.0f);
    if (ui_combo("##stock", &stock, items, n < 16 ? n : 16))
        ed->panel.stock = stock;
    ui_same_line();
    if (ui_button("Load stock##stock"))
        ed_ask_open(ed, ED_OPEN_STOCK, 0);
}

/* ---- Stats (right) ---- */

static void ed_stat_delta(const char *what, int now, int then)
{
    if (now == then)
        ui_text("  %s %d", what, now);
    else
        ui_text_color(THEME_RGB(now < then ? THEME_GOOD : THEME_WORSE), "  %s %d (%+d)", what, now,
                      now - then);
}

static void ed_panel_stats(Ed *ed)
{
    const AttackStats *st = &ed->work.stats;
    ui_heading(ed->work.doc.attack.name);
    ui_same_line();
    ui_text("(%s)", ed->work.doc.attack.interp == INTERP_SLERP ? "SLERP" : "NLERP");
    double ms = 1000.0 / RULES_TICK_HZ;
    ui_text("startup   %2d ticks  %4.0f ms", st->startup_ticks, st->startup_ticks * ms);
    ui_text("active    %2d ticks  %4.0f ms", st->active_ticks, st->active_ticks * ms);
    ui_text("recovery  %2d ticks  %4.0f ms", st->recovery_ticks, st->recovery_ticks * ms);
    ui_text("reach     %.2f m", (double)st->reach_m);
    ui_text("peak tip  %.1f m/s", (double)st->peak_tip_speed_mps);
    if (st->contact_zone >= 0) {
        ui_text("damage    %d", st->damage);
        ui_text_color(THEME_RGB(THEME_CONTACT), "lands on the %s, tick %d of %d, at %.1f m/s",
                      rig_hurt_name(st->contact_zone), st->contact_tick + 1, st->active_ticks,
                      (double)st->contact_speed_mps);
    } else {
        ui_text("damage    0");
        ui_text_color(THEME_RGB(THEME_DIM), "misses the dummy at %.1f m",
                      (double)RULES_STANDARD_DISTANCE_M);
    }
    /* Speeds from the second sample on: the first has none (nothing before it). */
    float speed[ED_SWING_MAX_SAMPLES];
    int n = ed->work.swing.count - 1;
    for (int k = 0; k < n; k++)
        speed[k] = ed->work.swing.sample[k + 1].speed_mps;
    float vmax = ed->work.swing.peak_speed_mps > ed->work.other.peak_speed_mps
                     ? ed->work.swing.peak_speed_mps
                     : ed->work.other.peak_speed_mps;
    char overlay[64];
    snprintf(overlay, sizeof overlay, "tip speed, peak %.1f m/s",
             (double)ed->work.swing.peak_speed_mps);
    float contact = ed->work.swing.contact_index >= 1 && n > 1
                        ? (float)(ed->work.swing.contact_index - 1) / (float)(n - 1)
                        : -1.0f;
    ui_plot("##tipspeed", speed, n, vmax * 1.1f + 0.01f, 0.0f, 70.0f,
            ed->play.show == ED_SHOW_PREVIEW ? ed->play.blend : -1.0f, contact, overlay);
    ui_text_color(THEME_RGB(THEME_NOTE), "with %s the peak would be %.1f m/s",
                  ed->work.doc.attack.interp == INTERP_SLERP ? "NLERP" : "SLERP",
                  (double)ed->work.other.peak_speed_mps);
    ui_separator();
    ui_text("With the arm's pose as the start key:");
    ed_stat_delta("startup", ed->work.as_start.startup_ticks, st->startup_ticks);
    ui_same_line();
    ed_stat_delta("active", ed->work.as_start.active_ticks, st->active_ticks);
    ui_same_line();
    ed_stat_delta("damage", ed->work.as_start.damage, st->damage);
    ui_text("With it as the end key:");
    ed_stat_delta("startup", ed->work.as_end.startup_ticks, st->startup_ticks);
    ui_same_line();
    ed_stat_delta("active", ed->work.as_end.active_ticks, st->active_ticks);
    ui_same_line();
    ed_stat_delta("damage", ed->work.as_end.damage, st->damage);
}

/* ---- The server and the chain (right) ---- */

static void ed_panel_server(Ed *ed)
{
    EdServer *sv = &ed->online.server;
    Err e;
    if (sv->online)
        ui_text_color(THEME_RGB(THEME_GOOD), "%s", sv->status);
    else
        ui_text_wrapped("%s", sv->status);
    if (!sv->online) {
        if (sv->address[0] && ui_button("Connect##server")) {
            if (ed_server_connect(sv, &e))
                ed_say(ed, 1, "%s", sv->status);
            else if (ed_chain_load(ed, &e))
                ed_say(ed, 1, "loadout: %s", e.msg);
            else
                ed_say(ed, 0, "%s", sv->status);
        }
        return;
    }
    /* A call in flight is shown, and holds the buttons until it is back. */
    char doing[160];
    int busy = ed_server_doing(sv, doing, sizeof doing) != NULL;
    if (busy)
        ui_text_color(THEME_RGB(THEME_BUSY), "%s", doing);
    for (int i = 0; i < sv->list_count; i++) {
        if (i == 0 && sv->mine_count)
            ui_text_color(THEME_RGB(THEME_LIST_HEAD), "yours:");
        if (i == sv->mine_count)
            ui_text_color(THEME_RGB(THEME_LIST_HEAD), "shared by others:");
        char row[128];
        ed_server_row_label(sv, i, row, sizeof row);
        if (ui_selectable(row, ed->online.list_pick == i))
            ed->online.list_pick = i;
    }
    if (sv->list_count == 0)
        ui_text_color(THEME_RGB(THEME_DIM), "no attacks on the server yet");
    int pick = ed->online.list_pick >= 0 && ed->online.list_pick < sv->list_count
                   ? ed->online.list_pick
                   : -1;
    ui_begin_disabled(busy);
    ui_begin_disabled(pick < 0);
    if (ui_button("Load##server") && pick >= 0)
        ed_ask_open(ed, ED_OPEN_SERVER, (int64_t)sv->list[pick].attack_id);
    ui_same_line();
    ui_begin_disabled(pick >= sv->mine_count);
    if (ui_button("Delete##server") && pick >= 0) {
        ed_say_err(ed, ed_server_remove(ed, (int64_t)sv->list[pick].attack_id, &e), &e);
        ed->online.list_pick = -1;
    }
    ui_end_disabled();
    ui_same_line();
    if (ui_button("Add to chain##server") && pick >= 0) {
        ProtoAttackInfo info;
        int rc = ed_server_get(sv, (int64_t)sv->list[pick].attack_id, &info, &e);
        if (!rc)
            rc = ed_chain_add(ed->rig, &ed->chain, &info.attack, (int64_t)info.attack_id, &e);
        ed_say_err(ed, rc, &e);
    }
    ui_end_disabled();
    ui_same_line();
    if (ui_button("Refresh##server"))
        ed_say_err(ed, ed_server_refresh(sv, &e), &e);
    if (ui_button("Save to server##server"))
        ed_say_err(ed, ed_server_save_doc(ed, 0, &e), &e);
    if (ed->work.server_id)
        ui_tooltip("replaces your attack on the server; \"as new\" keeps it and adds another");
    ui_same_line();
    ui_checkbox("Shared##server", &ed->work.shared);
    ui_tooltip("shared: every player can see it and use it; private: only you");
    if (ed->work.server_id) {
        ui_same_line();
        ui_text("#%lld", (long long)ed->work.server_id);
        ui_same_line();
        if (ui_small_button("as new##server"))
            ed_say_err(ed, ed_server_save_doc(ed, 1, &e), &e);
    }
    ui_end_disabled();
}

/* The way into fight mode: a practice match against a stock bot with the
 * loadout above (or the attack being edited). */
static void ed_panel_fight(Ed *ed)
{
    int n = fm_bot_count();
    char names[16][FM_BOT_NAME_MAX];
    const char *items[16];
    for (int i = 0; i < n && i < 16; i++)
        items[i] = fm_bot_name(i, names[i]);
    ui_separator();
    if (ui_button("Fight a bot (F5)##fight"))
        ed_fight(ed);
    ui_tooltip(ed->chain.count ? "a practice match with this loadout"
                               : "a practice match with the attack being edited (the loadout "
                                 "is empty)");
    ui_same_line();
    ui_next_width(-1.0f);
    ui_combo("##fight_bot", &ed->fight.bot, items, n < 16 ? n : 16);
    if (ed->online.server.online) {
        if (ui_button("Fight a server bot (F6)##fight"))
            ed_fight_server(ed);
        ui_tooltip("a real match on the server against this bot: refereed and stored there");
        ui_same_line();
        if (ui_button("Matches (F7)##fight"))
            ed_matches_toggle(ed);
        ui_tooltip("watch a live match on the server, or replay a stored one");
    }
}

/* The Matches window's contents: a list, its rows, what the selected one
 * opens. */
static void ed_panel_matches_list(Ed *ed)
{
    static const char *const lists[] = {"Live (watch)##matches", "Mine##matches",
                                        "Recent##matches"};
    Err e;
    for (int i = 0; i < 3; i++) {
        if (i)
            ui_same_line();
        if (ui_radio(lists[i], ed->online.matches_which == i) && ed_matches_list(ed, i, &e))
            ed_say(ed, 1, "matches: %s", e.msg);
    }
    ui_same_line();
    if (ui_button("Refresh##matches") && ed_matches_page(ed, 0, &e))
        ed_say(ed, 1, "matches: %s", e.msg);
    ui_tooltip("fetch this page again");
    /* Paging, newest first: the rows shown, Newer and Older. */
    int first = ed->online.matches_page * PROTO_MATCH_LIST_MAX + 1;
    if (ed->online.matches.count > 0) {
        ui_same_line();
        ui_text("%d-%d%s", first, first + ed->online.matches.count - 1,
                ed_matches_can_page(ed, 1) ? " of more" : "");
    }
    static const char *const pages[] = {"< Newer##matches", "Older >##matches"};
    for (int i = 0; i < 2; i++) {
        int step = i ? 1 : -1;
        ui_same_line();
        ui_begin_disabled(!ed_matches_can_page(ed, step));
        if (ui_button(pages[i]) && ed_matches_page(ed, step, &e))
            ed_say(ed, 1, "matches: %s", e.msg);
        ui_end_disabled();
    }
    ui_separator();
    /* The rows scroll; the buttons and the note below them stay in view. */
    ui_begin_child("##matchrows", 0.0f, -5.5f * ui_line_height());
    for (int i = 0; i < ed->online.matches.count; i++) {
        const ProtoMatchInfo *m = &ed->online.matches.entry[i];
        char what[200], when[32], row[320];
        cl_match_info_result(m, what, sizeof what);
        cl_match_info_when(m, when, sizeof when);
        snprintf(row, sizeof row, "#%llu  %s vs %s  %s  %.1f s  %s###mrow%d",
                 (unsigned long long)m->match_id, m->name[0], m->name[1], what,
                 (double)m->ticks / RULES_TICK_HZ, when, i);
        if (ui_selectable(row, ed->online.matches_pick == i))
            ed->online.matches_pick = i;
    }
    if (ed->online.matches.count == 0)
        ui_text_color(THEME_RGB(THEME_DIM), "%s",
                      ed->online.matches_which == PROTO_MATCHES_LIVE ? "no live match now"
                      : ed->online.matches_which == PROTO_MATCHES_MINE
                          ? "no stored match of yours yet"
                          : "no stored match yet");
    ui_end_child();
    ui_separator();
    int pick = ed->online.matches_pick >= 0 && ed->online.matches_pick < ed->online.matches.count
                   ? ed->online.matches_pick
                   : -1;
    int live = pick >= 0 && ed->online.matches.entry[pick].live;
    ui_begin_disabled(pick < 0 || !live);
    if (ui_button("Watch##matches"))
        ed_matches_open_pick(ed);
    ui_end_disabled();
    ui_same_line();
    ui_begin_disabled(pick < 0 || live);
    if (ui_button("Replay##matches"))
        ed_matches_open_pick(ed);
    ui_end_disabled();
    ui_same_line();
    if (ui_button("Close##matches"))
        ed->online.matches_open = 0;
    ui_text_wrapped("Watching shows both fighters from the server's snapshots to the match's end; "
                    "a replay is fetched and re-simulated here (its hash checked), with pause, "
                    "scrub, step and speed.");
}

static void ed_panel_matches(Ed *ed, float w, float h)
{
    float mw = 700.0f, mh = 400.0f;
    if (mw > w - 40.0f)
        mw = w - 40.0f;
    if (ui_begin("Matches on the server##matches", (w - mw) * 0.5f, (h - mh) * 0.5f, mw, mh,
                 UI_WIN_FIXED))
        ed_panel_matches_list(ed);
    ui_end();
}

static void ed_panel_chain(Ed *ed)
{
    EdChain *c = &ed->chain;
    Err e;
    ui_text_color(THEME_RGB(THEME_DIM), "each link from the end pose of the one before");
    for (int i = 0; i < c->count; i++) {
        const EdChainLink *l = &c->link[i];
        int gain = ed_chain_gain_ticks(c, i);
        ui_push_id(i);
        ui_text("%d. %s", i + 1, l->attack.name);
        if (i == 0)
            ui_text("   out in %d ticks, from rest", l->stats.startup_ticks);
        else if (gain > 0)
            ui_text_color(THEME_RGB(THEME_GOOD), "   out in %d ticks, %d sooner than fresh",
                          l->stats.startup_ticks, gain);
        else if (gain < 0)
            ui_text_color(THEME_RGB(THEME_WORSE), "   out in %d ticks, %d later than fresh",
                          l->stats.startup_ticks, -gain);
        else
            ui_text("   out in %d ticks, as fresh", l->stats.startup_ticks);
        if (ui_small_button("up"))
            ed_chain_move(ed->rig, c, i, -1);
        ui_same_line();
        if (ui_small_button("down"))
            ed_chain_move(ed->rig, c, i, 1);
        ui_same_line();
        if (ui_small_button("remove"))
            ed_chain_remove(ed->rig, c, i);
        ui_pop_id();
    }
    if (c->count)
        ui_text("whole chain: %d ticks (%.2f s)", c->total_ticks,
                (double)c->total_ticks / RULES_TICK_HZ);
    if (ui_button("Add this attack##chain")) {
        int64_t id = ed_dirty(ed) ? 0 : ed->work.server_id;
        ed_say_err(ed, ed_chain_add(ed->rig, c, &ed->work.doc.attack, id, &e), &e);
    }
    if (ed->online.server.online) {
        ui_same_line();
        if (ui_button("Save loadout##chain"))
            ed_say_err(ed, ed_chain_save(ed, &e), &e);
        ui_same_line();
        if (ui_button("Load loadout##chain"))
            ed_say_err(ed, ed_chain_load(ed, &e), &e);
    }
}

/* ---- Overlays ---- */

static void ed_panel_message(Ed *ed, float w, float h)
{
    if (!ed->panel.message[0] || ed->panel.message_age_s > (ed->panel.message_error ? 15.0f : 6.0f))
        return;
    float mw = w - 2.0f * (ED_PANEL_W + 2.0f * ED_MARGIN);
    if (mw < 240.0f)
        mw = 240.0f;
    if (ui_begin("##message", (w - mw) * 0.5f, h - 2.2f * ui_line_height(), mw,
                 2.0f * ui_line_height(), UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT)) {
        if (ed->panel.message_error)
            ui_text_color(THEME_RGB(THEME_ERROR), "%s", ed->panel.message);
        else
            ui_text_wrapped("%s", ed->panel.message);
    }
    ui_end();
}

static void ed_panel_guide(Ed *ed, float w, float h)
{
    float gw = 560.0f, gh = 462.0f;
    if (ui_begin("Welcome to the attack editor##guide", (w - gw) * 0.5f, (h - gh) * 0.5f, gw, gh,
                 UI_WIN_FIXED)) {
        ui_text_wrapped("Pose the arm in two keys, the start and the end of a swing; the game "
                        "swings between them. How you pose decides how fast the move comes out, "
                        "how far it reaches and how hard it hits.");
        ui_spacing();
        ui_heading("Mouse, in the 3D view");
        ui_text("click a bone           select it (or keys 1, 2, 3)");
        ui_text("left drag              turn it: up/down X, left/right Y");
        ui_text("right drag             turn it about Z");
        ui_text("drag the yellow tip    move the blade; IK places the arm");
        ui_text("middle drag, Alt+drag  orbit the camera; wheel: zoom");
        ui_spacing();
        ui_heading("Keys");
        ui_text("S / E        set the pose as the start / end key");
        ui_text("Shift+S / E  bring a key back onto the arm");
        ui_text("Space        play the move; L loop; Left/Right scrub");
        ui_text("N            SLERP or NLERP between the keys");
        ui_text("Ctrl+Z, Ctrl+Shift+Z   undo, redo;  Ctrl+S save");
        ui_text("M render mode, G ghosts, T trail, O dummy, C camera");
        ui_text("F5           fight a bot with the loadout (the chain)");
        ui_text("F6           the same against the server's bot (online)");
        ui_text("F7           the server's matches: watch one live, replay one");
        ui_spacing();
        ui_text_wrapped("The stats on the right follow every change. Save to a file below, or to "
                        "a server with --server HOST:PORT. F1 shows this again.");
        if (ui_button("Got it##guide"))
            ed_guide_dismiss(ed);
    }
    ui_end();
}

static void ed_panel_question(Ed *ed, float w, float h)
{
    float qw = 420.0f, qh = 130.0f;
    Err e;
    if (ed->panel.quit_dialog) {
        if (ui_begin("Unsaved changes##quit", (w - qw) * 0.5f, (h - qh) * 0.5f, qw, qh,
                     UI_WIN_FIXED)) {
            ui_text_wrapped("\"%s\" has changes that are not saved.", ed->work.doc.attack.name);
            if (ui_button("Save and quit##quit")) {
                if (ed_save_file(ed, ed->work.path[0] ? ed->work.path : ed->panel.path_field, &e))
                    ed_say(ed, 1, "%s", e.msg);
                else
                    ed->panel.quit = 1;
            }
            ui_same_line();
            if (ui_button("Quit without saving##quit"))
                ed->panel.quit = 1;
            ui_same_line();
            if (ui_button("Cancel##quit"))
                ed->panel.quit_dialog = 0;
        }
        ui_end();
    } else if (ed->panel.pending != ED_OPEN_NONE) {
        if (ui_begin("Unsaved changes##open", (w - qw) * 0.5f, (h - qh) * 0.5f, qw, qh,
                     UI_WIN_FIXED)) {
            ui_text_wrapped("Opening another attack drops the unsaved changes to \"%s\".",
                            ed->work.doc.attack.name);
            if (ui_button("Drop them and open##open"))
                ed_open_pending(ed);
            ui_same_line();
            if (ui_button("Cancel##open"))
                ed->panel.pending = ED_OPEN_NONE;
        }
        ui_end();
    }
}

void ed_panels(Ed *ed, Win *win)
{
    float w = (float)win->width, h = (float)win->height;
    float pw = ED_PANEL_W, m = ED_MARGIN, lh = ui_line_height();
    float file_h = 6.3f * lh, bar_h = 3.5f * lh;
    if (ui_begin("Pose##panel", m, m, pw, h - file_h - 3.0f * m, UI_WIN_FIXED)) {
        ed_panel_bones(ed);
        ed_panel_keys(ed);
    }
    ui_end();
    if (ui_begin("File##panel", m, h - file_h - m, pw, file_h, UI_WIN_FIXED))
        ed_panel_file(ed);
    ui_end();
    float right_h = h * 0.52f;
    if (ui_begin("Stats##panel", w - pw - m, m, pw, right_h - m, UI_WIN_FIXED))
        ed_panel_stats(ed);
    ui_end();
    if (ui_begin(ed->online.server.online ? "Server##panel" : "Server (offline)##panel", w - pw - m,
                 right_h + m, pw, h - right_h - 2.0f * m, UI_WIN_FIXED)) {
        if (ui_collapsing("Attacks##server", 1))
            ed_panel_server(ed);
        if (ui_collapsing("Loadout (chain)##chain", 1))
            ed_panel_chain(ed);
        ed_panel_fight(ed);
    }
    ui_end();
    float bx = pw + 2.0f * m, bw = w - 2.0f * bx;
    if (bw < 300.0f)
        bw = 300.0f;
    if (ui_begin("Swing##panel", bx, h - bar_h - m, bw, bar_h,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT)) {
        ed_panel_swing(ed);
        ed_panel_view(ed);
    }
    ui_end();
    ed_panel_message(ed, w, h - bar_h - m);
    ed_panel_question(ed, w, h);
    if (ed->online.matches_open)
        ed_panel_matches(ed, w, h);
    if (ed->panel.guide_open)
        ed_panel_guide(ed, w, h);
}
