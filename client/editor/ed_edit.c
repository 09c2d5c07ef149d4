/* ed_edit: the editor's document and its actions (see ed_edit.h). It calls
 * none of the files above it: the view, the panels and the frame call it. */
#define _POSIX_C_SOURCE 200809L
#include "editor/ed_edit.h"

#include "assets/assets.h"
#include "base/file.h"
#include "fight/fm_practice.h"
#include "editor/ed_ik.h"
#include "base/mem.h"
#include "mocap/retarget.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define ED_STOCK_DEFAULT "attacks/overhead_cleave.json"

static const char ed_axis_name[3] = {'x', 'y', 'z'};

void ed_say(Ed *ed, int error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ed->panel.message, sizeof ed->panel.message, fmt, ap);
    va_end(ap);
    ed->panel.message_error = error;
    ed->panel.message_age_s = 0.0f;
}

int ed_dirty(const Ed *ed)
{
    const Attack *a = &ed->work.doc.attack, *b = &ed->work.saved;
    return strcmp(a->name, b->name) != 0 || a->interp != b->interp ||
           memcmp(&a->start, &b->start, sizeof a->start) != 0 ||
           memcmp(&a->end, &b->end, sizeof a->end) != 0;
}

/* A fresh document: the attack with its start key on the arm, a new history. */
static void ed_adopt(Ed *ed, const Attack *a)
{
    memset(&ed->work.doc, 0, sizeof ed->work.doc);
    ed->work.doc.attack = *a;
    ed->work.doc.pose = a->start;
    ed->work.doc.key = ED_KEY_START;
    ed->work.saved = *a;
    snprintf(ed->panel.name_field, sizeof ed->panel.name_field, "%s", a->name);
    ed_undo_reset(&ed->work.undo, &ed->work.doc);
    ed->play.show = ED_SHOW_POSE;
    ed->play.playing = 0;
    ed->play.blend = 0.0f;
    ed->work.derived_valid = 0;
}

static int ed_parse_stock(const Rig *rig, const char *name, Attack *a, Err *e)
{
    size_t len = 0;
    const char *text = asset_find(name, &len);
    if (!text)
        return err_set(e, ERR_NOTFOUND, "data/%s is not compiled in", name);
    char source[96];
    snprintf(source, sizeof source, "data/%s", name);
    return attack_parse(rig, text, len, source, a, e);
}

void ed_camera_reset(Ed *ed)
{
    cam_orbit_default(&ed->view.cam[CAM_ORBIT], RULES_STANDARD_DISTANCE_M);
    cam_first_person_default(&ed->view.cam[CAM_FIRST_PERSON], ed->rig->shoulder);
}

int ed_init(Ed *ed, const Rig *rig, const EdArgs *args, Err *e)
{
    memset(ed, 0, sizeof *ed);
    ed->rig = rig;
    ed->sel.bone = ARM_UPPER;
    ed->view.mode = R_MODE_WEIGHTED;
    ed->view.ghosts = ed->view.trail = ed->view.opponent = 1;
    ed->view.inbetweens = 5;
    ed->play.loop = 1;
    ed->work.shared = 1;
    ed->online.list_pick = -1;
    ed->online.matches_pick = -1;
    ed->sel.hover = -1;
    ed->view.cam_kind = CAM_ORBIT;
    ed_camera_reset(ed);
    r_scene_init(&ed->view.scene, rig);
    Attack a;
    int rc;
    if (args->file) {
        if ((rc = attack_load_file(rig, args->file, &a, e)))
            return rc;
        snprintf(ed->work.path, sizeof ed->work.path, "%s", args->file);
    } else if ((rc = ed_parse_stock(rig, ED_STOCK_DEFAULT, &a, e))) {
        return rc;
    }
    for (int i = 0; i < asset_stock_count(); i++)
        if (strcmp(asset_stock_name(i), ED_STOCK_DEFAULT) == 0)
            ed->panel.stock = i;
    for (int i = 0; i < fm_bot_count(); i++) {
        char name[FM_BOT_NAME_MAX];
        if (strcmp(fm_bot_name(i, name), CL_DEFAULT_BOT) == 0)
            ed->fight.bot = i;
    }
    ed_adopt(ed, &a);
    snprintf(ed->panel.path_field, sizeof ed->panel.path_field, "%s",
             ed->work.path[0] ? ed->work.path : "my_attack.json");

    Err ce;
    if (ed_config_load(&ed->cfg, &ce))
        ed_say(ed, 1, "settings: %s", ce.msg);
    else if (ed->cfg.warning[0])
        ed_say(ed, 1, "settings: %s", ed->cfg.warning);
    ed->panel.guide_open = !ed->cfg.guide_dismissed;

    ed_server_init(&ed->online.server, args->server, args->name);
    if (args->server) {
        Err se;
        if (ed_server_connect(&ed->online.server, &se))
            ed_say(ed, 1, "%s", ed->online.server.status);
        else if (ed_chain_load(ed, &se))
            ed_say(ed, 1, "loadout: %s", se.msg);
    }
    ed_update(ed);
    return ERR_OK;
}

void ed_shutdown(Ed *ed)
{
    ed_server_close(&ed->online.server);
}

int ed_done(const Ed *ed)
{
    return ed->panel.quit;
}

void ed_update(Ed *ed)
{
    if (ed->work.derived_valid && ed_doc_equal(&ed->work.derived_for, &ed->work.doc))
        return;
    const Attack *a = &ed->work.doc.attack;
    Attack with = *a;
    attack_stats(ed->rig, a, NULL, &ed->work.stats);
    with.start = ed->work.doc.pose;
    attack_stats(ed->rig, &with, NULL, &ed->work.as_start);
    with = *a;
    with.end = ed->work.doc.pose;
    attack_stats(ed->rig, &with, NULL, &ed->work.as_end);
    ed_swing_sample(ed->rig, a, a->interp, &ed->work.stats, &ed->work.swing);
    ed_swing_sample(ed->rig, a, a->interp == INTERP_SLERP ? INTERP_NLERP : INTERP_SLERP,
                    &ed->work.stats, &ed->work.other);
    ed->work.derived_for = ed->work.doc;
    ed->work.derived_valid = 1;
}

void ed_commit(Ed *ed, const char *what)
{
    ed_undo_push(&ed->work.undo, &ed->work.doc, what);
}

/* The arm as it is shown becomes the working pose (touching a bone in the
 * preview grabs the arm where it is). */
void ed_grab_shown(Ed *ed)
{
    if (ed->play.show != ED_SHOW_PREVIEW)
        return;
    ArmPose p;
    retarget_pose_from_rot(ed->rig, &ed->play.shown, &p);
    pose_clamp(ed->rig, &p, NULL);
    ed->work.doc.pose = p;
    ed->play.show = ED_SHOW_POSE;
    ed->play.playing = 0;
}

void ed_select_bone(Ed *ed, int bone)
{
    if (bone >= 0 && bone < ARM_BONES)
        ed->sel.bone = bone;
}

float ed_pose_angle(const ArmPose *pose, int bone, int axis)
{
    const Vec3 *d = &pose->deg[bone];
    return axis == 0 ? d->x : (axis == 1 ? d->y : d->z);
}

int ed_axis_turns(const Rig *rig, int bone, int axis)
{
    const RigBone *rb = &rig->bone[bone];
    return rb->max_deg[axis] - rb->min_deg[axis] >= 0.5f;
}

int ed_at_limit(const Rig *rig, const ArmPose *pose, int bone, int axis)
{
    if (bone < 0 || bone >= ARM_BONES || axis < 0 || axis > 2 || !ed_axis_turns(rig, bone, axis))
        return 0;
    const RigBone *rb = &rig->bone[bone];
    float v = ed_pose_angle(pose, bone, axis);
    return v <= rb->min_deg[axis] || v >= rb->max_deg[axis];
}

void ed_set_angle(Ed *ed, int bone, int axis, float deg, int commit)
{
    if (bone < 0 || bone >= ARM_BONES || axis < 0 || axis > 2)
        return;
    ed_grab_shown(ed);
    float *v = axis == 0
                   ? &ed->work.doc.pose.deg[bone].x
                   : (axis == 1 ? &ed->work.doc.pose.deg[bone].y : &ed->work.doc.pose.deg[bone].z);
    const RigBone *rb = &ed->rig->bone[bone];
    float lo = rb->min_deg[axis], hi = rb->max_deg[axis];
    if (!(deg >= lo))
        deg = lo;
    else if (deg > hi)
        deg = hi;
    *v = deg;
    if (commit) {
        char what[ED_UNDO_WHAT_MAX];
        snprintf(what, sizeof what, "set %s.%c", pose_bone_name(bone), ed_axis_name[axis]);
        ed_commit(ed, what);
    }
}

void ed_set_key(Ed *ed, EdKey key)
{
    ed_grab_shown(ed);
    if (key == ED_KEY_START)
        ed->work.doc.attack.start = ed->work.doc.pose;
    else
        ed->work.doc.attack.end = ed->work.doc.pose;
    ed->work.doc.key = key;
    ed_commit(ed, key == ED_KEY_START ? "set the start key" : "set the end key");
    ed_update(ed);
    ed_say(ed, 0, "%s key set: startup %d, active %d, recovery %d ticks, damage %d",
           key == ED_KEY_START ? "start" : "end", ed->work.stats.startup_ticks,
           ed->work.stats.active_ticks, ed->work.stats.recovery_ticks, ed->work.stats.damage);
}

void ed_take_key(Ed *ed, EdKey key)
{
    ed->work.doc.pose = key == ED_KEY_START ? ed->work.doc.attack.start : ed->work.doc.attack.end;
    ed->work.doc.key = key;
    ed->play.show = ED_SHOW_POSE;
    ed->play.playing = 0;
    ed_commit(ed, key == ED_KEY_START ? "pose from the start key" : "pose from the end key");
}

void ed_set_interp(Ed *ed, Interp mode)
{
    if (ed->work.doc.attack.interp == mode)
        return;
    ed->work.doc.attack.interp = mode;
    ed_commit(ed, mode == INTERP_SLERP ? "interpolate with slerp" : "interpolate with nlerp");
    ed_update(ed);
    ed_say(ed, 0, "%s: peak tip speed %.1f m/s (%s would give %.1f)",
           mode == INTERP_SLERP ? "SLERP" : "NLERP", (double)ed->work.swing.peak_speed_mps,
           mode == INTERP_SLERP ? "NLERP" : "SLERP", (double)ed->work.other.peak_speed_mps);
}

void ed_set_blend(Ed *ed, float s)
{
    ed->play.blend = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    ed->play.show = ED_SHOW_PREVIEW;
    ed->play.playing = 0;
    ed->play.play_s = 0.0f;
}

void ed_play(Ed *ed, int on)
{
    ed->play.playing = on;
    if (on) {
        ed->play.show = ED_SHOW_PREVIEW;
        ed->play.play_s = 0.0f;
    }
}

/* Undo (back) or redo (forward), saying what was taken back or made again. */
static void ed_history(Ed *ed, int forward)
{
    char what[ED_UNDO_WHAT_MAX];
    snprintf(what, sizeof what, "%s",
             forward ? ed_undo_next_redo(&ed->work.undo) : ed_undo_next_undo(&ed->work.undo));
    if (forward ? ed_undo_redo(&ed->work.undo, &ed->work.doc)
                : ed_undo_undo(&ed->work.undo, &ed->work.doc)) {
        ed->play.show = ED_SHOW_POSE;
        ed->play.playing = 0;
        snprintf(ed->panel.name_field, sizeof ed->panel.name_field, "%s", ed->work.doc.attack.name);
        ed_say(ed, 0, "%s: %s", forward ? "redid" : "undid", what);
    } else {
        ed_say(ed, 0, "nothing to %s", forward ? "redo" : "undo");
    }
}

void ed_undo(Ed *ed)
{
    ed_history(ed, 0);
}

void ed_redo(Ed *ed)
{
    ed_history(ed, 1);
}

float ed_move_tip(Ed *ed, Vec3 target)
{
    ed_grab_shown(ed);
    ArmPose out;
    ed->sel.ik_error_m = ed_ik_solve(ed->rig, &ed->work.doc.pose, target, &out);
    ed->work.doc.pose = out;
    ed->sel.ik_target = target;
    return ed->sel.ik_error_m;
}

/* ---- Files ---- */

int ed_open_file(Ed *ed, const char *path, Err *e)
{
    Attack a;
    int rc = attack_load_file(ed->rig, path, &a, e);
    if (rc)
        return rc;
    ed_adopt(ed, &a);
    snprintf(ed->work.path, sizeof ed->work.path, "%s", path);
    snprintf(ed->panel.path_field, sizeof ed->panel.path_field, "%s", path);
    ed->work.server_id = 0;
    ed_say(ed, 0, "opened %s: \"%s\"", path, a.name);
    return ERR_OK;
}

void ed_open_stock(Ed *ed, int i)
{
    const char *name = asset_stock_name(i);
    Attack a;
    Err e;
    if (!name || ed_parse_stock(ed->rig, name, &a, &e)) {
        ed_say(ed, 1, "stock attack %d: %s", i, name ? e.msg : "no such attack");
        return;
    }
    ed_adopt(ed, &a);
    ed->work.path[0] = '\0';
    ed->work.server_id = 0;
    ed->panel.stock = i;
    ed_say(ed, 0, "stock attack \"%s\" (data/%s): save it under a name of your own", a.name, name);
}

int ed_save_file(Ed *ed, const char *path, Err *e)
{
    if (!path || !path[0])
        return err_set(e, ERR_INVALID, "no file name to save to");
    int rc = attack_check(ed->rig, &ed->work.doc.attack, e);
    if (rc)
        return err_prefix(e, "not saved");
    char *text = attack_to_json(&ed->work.doc.attack);
    if (!text)
        return err_set(e, ERR_NOMEM, "out of memory");
    rc = file_write_atomic(path, text, strlen(text), e);
    mem_free(text);
    if (rc)
        return rc;
    if (path != ed->work.path)
        snprintf(ed->work.path, sizeof ed->work.path, "%s", path);
    ed->work.saved = ed->work.doc.attack;
    ed_say(ed, 0, "saved \"%s\" to %s", ed->work.doc.attack.name, path);
    return ERR_OK;
}

/* ---- The server ---- */

int ed_server_save_doc(Ed *ed, int as_new, Err *e)
{
    int rc = attack_check(ed->rig, &ed->work.doc.attack, e);
    if (rc)
        return err_prefix(e, "not sent");
    return ed_server_save(&ed->online.server, as_new ? 0 : ed->work.server_id, ed->work.shared,
                          &ed->work.doc.attack, e);
}

/* A save's result: the document is that attack on the server now (a
 * refused copy leaves it the attack it was). */
static void ed_server_saved(Ed *ed, const EdServerDone *d)
{
    if (d->rc) {
        ed_say(ed, 1, "%s", d->msg);
        return;
    }
    ed->work.server_id = d->id;
    ed->work.saved = d->attack;
    AttackStats mine;
    attack_stats(ed->rig, &d->attack, NULL, &mine);
    int same = d->stats.startup_ticks == mine.startup_ticks &&
               d->stats.active_ticks == mine.active_ticks && d->stats.damage == mine.damage;
    ed_say(ed, 0, "server: saved #%lld \"%s\" (%s): startup %d, active %d, damage %d%s",
           (long long)d->id, d->attack.name, d->shared ? "shared" : "private",
           d->stats.startup_ticks, d->stats.active_ticks, d->stats.damage,
           same ? "" : " (the server's rules differ from this editor's)");
}

static void ed_server_deleted(Ed *ed, const EdServerDone *d)
{
    if (d->rc) {
        ed_say(ed, 1, "%s", d->msg);
        return;
    }
    if (ed->work.server_id == d->id)
        ed->work.server_id = 0;
    for (int i = 0; i < ed->chain.count; i++)
        if (ed->chain.link[i].server_id == d->id)
            ed->chain.link[i].server_id = 0;
    ed_say(ed, 0, "server: deleted #%lld", (long long)d->id);
}

/* What the server's calls that do not wait have come back with. */
void ed_server_results(Ed *ed)
{
    if (ed_server_poll(&ed->online.server))
        ed_say(ed, 1, "%s", ed->online.server.status);
    EdServerDone d;
    if (!ed_server_take(&ed->online.server, &d))
        return;
    if (d.call == ED_CALL_SAVE)
        ed_server_saved(ed, &d);
    else if (d.call == ED_CALL_DELETE)
        ed_server_deleted(ed, &d);
    else if (d.rc)
        ed_say(ed, 1, "server: the list: %s", d.msg);
}

int ed_server_load(Ed *ed, int64_t id, Err *e)
{
    ProtoAttackInfo info;
    int rc = ed_server_get(&ed->online.server, id, &info, e);
    if (rc)
        return rc;
    ed_adopt(ed, &info.attack);
    ed->work.path[0] = '\0';
    int mine = strcmp(info.owner, ed->online.server.name) == 0;
    ed->work.server_id = mine ? id : 0;
    if (mine)
        ed->work.shared = info.shared;
    ed_say(ed, 0, "server: loaded #%lld \"%s\" by %s (%s)%s", (long long)id, info.attack.name,
           info.owner, info.shared ? "shared" : "private",
           mine ? "" : "; saving makes a copy of your own");
    return ERR_OK;
}

int ed_server_remove(Ed *ed, int64_t id, Err *e)
{
    return ed_server_delete(&ed->online.server, id, e);
}

int ed_chain_save(Ed *ed, Err *e)
{
    int64_t ids[ED_CHAIN_MAX];
    for (int i = 0; i < ed->chain.count; i++) {
        const EdChainLink *l = &ed->chain.link[i];
        const ProtoListEntry *le =
            l->server_id ? ed_server_find(&ed->online.server, l->server_id) : NULL;
        if (!le || !ed_server_is_mine(&ed->online.server, le))
            return err_set(e, ERR_STATE,
                           "link %d \"%s\" is not one of your attacks on the server: save it first",
                           i + 1, l->attack.name);
        ids[i] = l->server_id;
    }
    int rc = ed_server_loadout_set(&ed->online.server, ids, ed->chain.count, e);
    if (!rc)
        ed_say(ed, 0, "server: loadout saved (%d attacks)", ed->chain.count);
    return rc;
}

int ed_chain_load(Ed *ed, Err *e)
{
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    int rc = ed_server_loadout_get(&ed->online.server, ids, &n, e);
    if (rc)
        return rc;
    EdChain c;
    memset(&c, 0, sizeof c);
    for (int i = 0; i < n; i++) {
        ProtoAttackInfo info;
        if ((rc = ed_server_get(&ed->online.server, ids[i], &info, e)) ||
            (rc = ed_chain_add(ed->rig, &c, &info.attack, ids[i], e)))
            return rc;
    }
    ed->chain = c;
    return ERR_OK;
}

void ed_fight(Ed *ed)
{
    ed->fight.request = ED_FIGHT_LOCAL;
}

void ed_fight_server(Ed *ed)
{
    if (!ed->online.server.online) {
        ed_say(ed, 1, "fight a server bot: %s", ed->online.server.status);
        return;
    }
    ed->fight.request = ED_FIGHT_SERVER;
}

int ed_matches_list(Ed *ed, int which, Err *e)
{
    ed->online.matches_which = which;
    ed->online.matches_page = 0;
    ed->online.matches_before[0] = 0;
    return ed_matches_page(ed, 0, e);
}

int ed_matches_can_page(const Ed *ed, int step)
{
    if (step < 0)
        return ed->online.matches_page > 0;
    return step > 0 && ed->online.matches.next_before > 0 &&
           ed->online.matches_page + 1 < ED_MATCH_PAGES;
}

int ed_matches_page(Ed *ed, int step, Err *e)
{
    if (step && !ed_matches_can_page(ed, step))
        return 0;
    if (step > 0)
        ed->online.matches_before[ed->online.matches_page + 1] =
            (int64_t)ed->online.matches.next_before;
    ed->online.matches_page += step;
    ed->online.matches_pick = -1;
    ed->online.matches.count = 0;
    ed->online.matches.next_before = 0;
    return ed_server_matches(&ed->online.server, ed->online.matches_which,
                             ed->online.matches_before[ed->online.matches_page],
                             &ed->online.matches, e);
}

void ed_matches_toggle(Ed *ed)
{
    if (ed->online.matches_open) {
        ed->online.matches_open = 0;
        return;
    }
    if (!ed->online.server.online) {
        ed_say(ed, 1, "matches: %s", ed->online.server.status);
        return;
    }
    Err e;
    ed->online.matches_open = 1;
    if (ed_matches_list(ed, ed->online.matches_which, &e))
        ed_say(ed, 1, "matches: %s", e.msg);
}

void ed_matches_open_pick(Ed *ed)
{
    int pick = ed->online.matches_pick;
    if (pick < 0 || pick >= ed->online.matches.count)
        return;
    const ProtoMatchInfo *m = &ed->online.matches.entry[pick];
    ed->fight.match = (int64_t)m->match_id;
    ed->fight.request = m->live ? ED_FIGHT_WATCH : ED_FIGHT_REPLAY;
}

int ed_fight_loadout(const Ed *ed, Loadout *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < ed->chain.count && i < MATCH_LOADOUT_MAX; i++)
        out->attack[out->count++] = ed->chain.link[i].attack;
    if (out->count == 0)
        out->attack[out->count++] = ed->work.doc.attack;
    return out->count;
}

void ed_guide_dismiss(Ed *ed)
{
    ed->panel.guide_open = 0;
    if (ed->cfg.guide_dismissed)
        return;
    ed->cfg.guide_dismissed = 1;
    Err e;
    if (ed_config_save(&ed->cfg, &e))
        ed_say(ed, 1, "the guide will show again next time: %s", e.msg);
}

/* ---- What the editor holds (see ed_edit.h) ---- */

const Rig *ed_rig(const Ed *ed)
{
    return ed->rig;
}

const Attack *ed_attack(const Ed *ed)
{
    return &ed->work.doc.attack;
}

const ArmPose *ed_attack_pose(const Ed *ed)
{
    return &ed->work.doc.pose;
}

EdKey ed_attack_key(const Ed *ed)
{
    return ed->work.doc.key;
}

const EdUndo *ed_attack_history(const Ed *ed)
{
    return &ed->work.undo;
}

const AttackStats *ed_attack_stats(const Ed *ed)
{
    return &ed->work.stats;
}

const char *ed_attack_path(const Ed *ed)
{
    return ed->work.path;
}

int64_t ed_attack_server_id(const Ed *ed)
{
    return ed->work.server_id;
}

EdShow ed_play_showing(const Ed *ed)
{
    return ed->play.show;
}

float ed_play_blend(const Ed *ed)
{
    return ed->play.blend;
}

int ed_play_running(const Ed *ed)
{
    return ed->play.playing;
}

int ed_play_looping(const Ed *ed)
{
    return ed->play.loop;
}

int ed_play_slow(const Ed *ed)
{
    return ed->play.slow;
}

float ed_play_time_s(const Ed *ed)
{
    return ed->play.play_s;
}

EdPhase ed_play_phase(const Ed *ed)
{
    return ed->play.phase;
}

const ArmRot *ed_play_shown(const Ed *ed)
{
    return &ed->play.shown;
}

const Cam *ed_view_camera(const Ed *ed)
{
    return &ed->view.cam[ed->view.cam_kind];
}

float ed_view_width(const Ed *ed)
{
    return ed->view.w;
}

float ed_view_height(const Ed *ed)
{
    return ed->view.h;
}

int ed_selected_bone(const Ed *ed)
{
    return ed->sel.bone;
}

int ed_selection_hover(const Ed *ed)
{
    return ed->sel.hover;
}

EdDrag ed_selection_drag(const Ed *ed)
{
    return ed->sel.drag;
}

EdServer *ed_server(Ed *ed)
{
    return &ed->online.server;
}

int ed_server_pick(const Ed *ed)
{
    return ed->online.list_pick;
}

int ed_matches_is_open(const Ed *ed)
{
    return ed->online.matches_open;
}

int ed_matches_showing(const Ed *ed)
{
    return ed->online.matches_which;
}

const ProtoMatchListOk *ed_matches_shown(const Ed *ed)
{
    return &ed->online.matches;
}

int ed_matches_page_at(const Ed *ed)
{
    return ed->online.matches_page;
}

int ed_matches_picked(const Ed *ed)
{
    return ed->online.matches_pick;
}

const EdChain *ed_chain(const Ed *ed)
{
    return &ed->chain;
}

int ed_fight_bot(const Ed *ed)
{
    return ed->fight.bot;
}

void ed_fight_choose_bot(Ed *ed, int bot)
{
    ed->fight.bot = bot;
}

int ed_fight_take(Ed *ed, int64_t *match)
{
    int ask = ed->fight.request;
    *match = ed->fight.match;
    ed->fight.request = ED_FIGHT_NONE;
    return ask;
}

void ed_matches_close(Ed *ed)
{
    ed->online.matches_open = 0;
}

void ed_view_extras(Ed *ed, int ghosts, int trail, int opponent)
{
    ed->view.ghosts = ghosts;
    ed->view.trail = trail;
    ed->view.opponent = opponent;
}

void ed_title_forget(Ed *ed)
{
    ed->panel.title[0] = '\0';
}

const char *ed_message(const Ed *ed)
{
    return ed->panel.message;
}

int ed_message_is_error(const Ed *ed)
{
    return ed->panel.message_error;
}

int ed_guide_is_open(const Ed *ed)
{
    return ed->panel.guide_open;
}

void ed_guide_show(Ed *ed, int open)
{
    ed->panel.guide_open = open;
}

int ed_quit_asking(const Ed *ed)
{
    return ed->panel.quit_dialog;
}

EdOpen ed_open_waiting(const Ed *ed)
{
    return ed->panel.pending;
}

const char *ed_path_field(const Ed *ed)
{
    return ed->panel.path_field;
}

const char *ed_window_title(const Ed *ed)
{
    return ed->panel.title;
}
