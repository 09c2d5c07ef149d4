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
    vsnprintf(ed->message, sizeof ed->message, fmt, ap);
    va_end(ap);
    ed->message_error = error;
    ed->message_age_s = 0.0f;
}

int ed_dirty(const Ed *ed)
{
    const Attack *a = &ed->doc.attack, *b = &ed->saved;
    return strcmp(a->name, b->name) != 0 || a->interp != b->interp ||
           memcmp(&a->start, &b->start, sizeof a->start) != 0 ||
           memcmp(&a->end, &b->end, sizeof a->end) != 0;
}

/* A fresh document: the attack with its start key on the arm, a new history. */
static void ed_adopt(Ed *ed, const Attack *a)
{
    memset(&ed->doc, 0, sizeof ed->doc);
    ed->doc.attack = *a;
    ed->doc.pose = a->start;
    ed->doc.key = ED_KEY_START;
    ed->saved = *a;
    snprintf(ed->name_field, sizeof ed->name_field, "%s", a->name);
    ed_undo_reset(&ed->undo, &ed->doc);
    ed->show = ED_SHOW_POSE;
    ed->playing = 0;
    ed->blend = 0.0f;
    ed->derived_valid = 0;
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
    cam_orbit_default(&ed->cam[CAM_ORBIT], RULES_STANDARD_DISTANCE_M);
    cam_first_person_default(&ed->cam[CAM_FIRST_PERSON], ed->rig->shoulder);
}

int ed_init(Ed *ed, const Rig *rig, const EdArgs *args, Err *e)
{
    memset(ed, 0, sizeof *ed);
    ed->rig = rig;
    ed->bone = ARM_UPPER;
    ed->mode = R_MODE_WEIGHTED;
    ed->ghosts = ed->trail = ed->opponent = 1;
    ed->inbetweens = 5;
    ed->loop = 1;
    ed->shared = 1;
    ed->list_pick = -1;
    ed->matches_pick = -1;
    ed->hover = -1;
    ed->cam_kind = CAM_ORBIT;
    ed_camera_reset(ed);
    r_scene_init(&ed->scene, rig);
    Attack a;
    int rc;
    if (args->file) {
        if ((rc = attack_load_file(rig, args->file, &a, e)))
            return rc;
        snprintf(ed->path, sizeof ed->path, "%s", args->file);
    } else if ((rc = ed_parse_stock(rig, ED_STOCK_DEFAULT, &a, e))) {
        return rc;
    }
    for (int i = 0; i < asset_stock_count(); i++)
        if (strcmp(asset_stock_name(i), ED_STOCK_DEFAULT) == 0)
            ed->stock = i;
    for (int i = 0; i < fm_bot_count(); i++) {
        char name[FM_BOT_NAME_MAX];
        if (strcmp(fm_bot_name(i, name), CL_DEFAULT_BOT) == 0)
            ed->fight_bot = i;
    }
    ed_adopt(ed, &a);
    snprintf(ed->path_field, sizeof ed->path_field, "%s",
             ed->path[0] ? ed->path : "my_attack.json");

    Err ce;
    if (ed_config_load(&ed->cfg, &ce))
        ed_say(ed, 1, "settings: %s", ce.msg);
    else if (ed->cfg.warning[0])
        ed_say(ed, 1, "settings: %s", ed->cfg.warning);
    ed->guide_open = !ed->cfg.guide_dismissed;

    ed_server_init(&ed->server, args->server, args->name);
    if (args->server) {
        Err se;
        if (ed_server_connect(&ed->server, &se))
            ed_say(ed, 1, "%s", ed->server.status);
        else if (ed_chain_load(ed, &se))
            ed_say(ed, 1, "loadout: %s", se.msg);
    }
    ed_update(ed);
    return ERR_OK;
}

void ed_shutdown(Ed *ed)
{
    ed_server_close(&ed->server);
}

int ed_done(const Ed *ed)
{
    return ed->quit;
}

void ed_update(Ed *ed)
{
    if (ed->derived_valid && ed_doc_equal(&ed->derived_for, &ed->doc))
        return;
    const Attack *a = &ed->doc.attack;
    Attack with = *a;
    attack_stats(ed->rig, a, NULL, &ed->stats);
    with.start = ed->doc.pose;
    attack_stats(ed->rig, &with, NULL, &ed->as_start);
    with = *a;
    with.end = ed->doc.pose;
    attack_stats(ed->rig, &with, NULL, &ed->as_end);
    ed_swing_sample(ed->rig, a, a->interp, &ed->stats, &ed->swing);
    ed_swing_sample(ed->rig, a, a->interp == INTERP_SLERP ? INTERP_NLERP : INTERP_SLERP, &ed->stats,
                    &ed->other);
    ed->derived_for = ed->doc;
    ed->derived_valid = 1;
}

void ed_commit(Ed *ed, const char *what)
{
    ed_undo_push(&ed->undo, &ed->doc, what);
}

/* The arm as it is shown becomes the working pose (touching a bone in the
 * preview grabs the arm where it is). */
void ed_grab_shown(Ed *ed)
{
    if (ed->show != ED_SHOW_PREVIEW)
        return;
    ArmPose p;
    retarget_pose_from_rot(ed->rig, &ed->shown, &p);
    pose_clamp(ed->rig, &p, NULL);
    ed->doc.pose = p;
    ed->show = ED_SHOW_POSE;
    ed->playing = 0;
}

void ed_select_bone(Ed *ed, int bone)
{
    if (bone >= 0 && bone < ARM_BONES)
        ed->bone = bone;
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
    float *v = axis == 0 ? &ed->doc.pose.deg[bone].x
                         : (axis == 1 ? &ed->doc.pose.deg[bone].y : &ed->doc.pose.deg[bone].z);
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
        ed->doc.attack.start = ed->doc.pose;
    else
        ed->doc.attack.end = ed->doc.pose;
    ed->doc.key = key;
    ed_commit(ed, key == ED_KEY_START ? "set the start key" : "set the end key");
    ed_update(ed);
    ed_say(ed, 0, "%s key set: startup %d, active %d, recovery %d ticks, damage %d",
           key == ED_KEY_START ? "start" : "end", ed->stats.startup_ticks, ed->stats.active_ticks,
           ed->stats.recovery_ticks, ed->stats.damage);
}

void ed_take_key(Ed *ed, EdKey key)
{
    ed->doc.pose = key == ED_KEY_START ? ed->doc.attack.start : ed->doc.attack.end;
    ed->doc.key = key;
    ed->show = ED_SHOW_POSE;
    ed->playing = 0;
    ed_commit(ed, key == ED_KEY_START ? "pose from the start key" : "pose from the end key");
}

void ed_set_interp(Ed *ed, Interp mode)
{
    if (ed->doc.attack.interp == mode)
        return;
    ed->doc.attack.interp = mode;
    ed_commit(ed, mode == INTERP_SLERP ? "interpolate with slerp" : "interpolate with nlerp");
    ed_update(ed);
    ed_say(ed, 0, "%s: peak tip speed %.1f m/s (%s would give %.1f)",
           mode == INTERP_SLERP ? "SLERP" : "NLERP", (double)ed->swing.peak_speed_mps,
           mode == INTERP_SLERP ? "NLERP" : "SLERP", (double)ed->other.peak_speed_mps);
}

void ed_set_blend(Ed *ed, float s)
{
    ed->blend = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    ed->show = ED_SHOW_PREVIEW;
    ed->playing = 0;
    ed->play_s = 0.0f;
}

void ed_play(Ed *ed, int on)
{
    ed->playing = on;
    if (on) {
        ed->show = ED_SHOW_PREVIEW;
        ed->play_s = 0.0f;
    }
}

/* Undo (back) or redo (forward), saying what was taken back or made again. */
static void ed_history(Ed *ed, int forward)
{
    char what[ED_UNDO_WHAT_MAX];
    snprintf(what, sizeof what, "%s",
             forward ? ed_undo_next_redo(&ed->undo) : ed_undo_next_undo(&ed->undo));
    if (forward ? ed_undo_redo(&ed->undo, &ed->doc) : ed_undo_undo(&ed->undo, &ed->doc)) {
        ed->show = ED_SHOW_POSE;
        ed->playing = 0;
        snprintf(ed->name_field, sizeof ed->name_field, "%s", ed->doc.attack.name);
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
    ed->ik_error_m = ed_ik_solve(ed->rig, &ed->doc.pose, target, &out);
    ed->doc.pose = out;
    ed->ik_target = target;
    return ed->ik_error_m;
}

/* ---- Files ---- */

int ed_open_file(Ed *ed, const char *path, Err *e)
{
    Attack a;
    int rc = attack_load_file(ed->rig, path, &a, e);
    if (rc)
        return rc;
    ed_adopt(ed, &a);
    snprintf(ed->path, sizeof ed->path, "%s", path);
    snprintf(ed->path_field, sizeof ed->path_field, "%s", path);
    ed->server_id = 0;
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
    ed->path[0] = '\0';
    ed->server_id = 0;
    ed->stock = i;
    ed_say(ed, 0, "stock attack \"%s\" (data/%s): save it under a name of your own", a.name, name);
}

int ed_save_file(Ed *ed, const char *path, Err *e)
{
    if (!path || !path[0])
        return err_set(e, ERR_INVALID, "no file name to save to");
    int rc = attack_check(ed->rig, &ed->doc.attack, e);
    if (rc)
        return err_prefix(e, "not saved");
    char *text = attack_to_json(&ed->doc.attack);
    if (!text)
        return err_set(e, ERR_NOMEM, "out of memory");
    rc = file_write_atomic(path, text, strlen(text), e);
    mem_free(text);
    if (rc)
        return rc;
    if (path != ed->path)
        snprintf(ed->path, sizeof ed->path, "%s", path);
    ed->saved = ed->doc.attack;
    ed_say(ed, 0, "saved \"%s\" to %s", ed->doc.attack.name, path);
    return ERR_OK;
}

/* ---- The server ---- */

int ed_server_save_doc(Ed *ed, int as_new, Err *e)
{
    int rc = attack_check(ed->rig, &ed->doc.attack, e);
    if (rc)
        return err_prefix(e, "not sent");
    return ed_server_save(&ed->server, as_new ? 0 : ed->server_id, ed->shared, &ed->doc.attack, e);
}

/* A save's result: the document is that attack on the server now (a
 * refused copy leaves it the attack it was). */
static void ed_server_saved(Ed *ed, const EdServerDone *d)
{
    if (d->rc) {
        ed_say(ed, 1, "%s", d->msg);
        return;
    }
    ed->server_id = d->id;
    ed->saved = d->attack;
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
    if (ed->server_id == d->id)
        ed->server_id = 0;
    for (int i = 0; i < ed->chain.count; i++)
        if (ed->chain.link[i].server_id == d->id)
            ed->chain.link[i].server_id = 0;
    ed_say(ed, 0, "server: deleted #%lld", (long long)d->id);
}

/* What the server's calls that do not wait have come back with. */
void ed_server_results(Ed *ed)
{
    if (ed_server_poll(&ed->server))
        ed_say(ed, 1, "%s", ed->server.status);
    EdServerDone d;
    if (!ed_server_take(&ed->server, &d))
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
    int rc = ed_server_get(&ed->server, id, &info, e);
    if (rc)
        return rc;
    ed_adopt(ed, &info.attack);
    ed->path[0] = '\0';
    int mine = strcmp(info.owner, ed->server.name) == 0;
    ed->server_id = mine ? id : 0;
    if (mine)
        ed->shared = info.shared;
    ed_say(ed, 0, "server: loaded #%lld \"%s\" by %s (%s)%s", (long long)id, info.attack.name,
           info.owner, info.shared ? "shared" : "private",
           mine ? "" : "; saving makes a copy of your own");
    return ERR_OK;
}

int ed_server_remove(Ed *ed, int64_t id, Err *e)
{
    return ed_server_delete(&ed->server, id, e);
}

int ed_chain_save(Ed *ed, Err *e)
{
    int64_t ids[ED_CHAIN_MAX];
    for (int i = 0; i < ed->chain.count; i++) {
        const EdChainLink *l = &ed->chain.link[i];
        const ProtoListEntry *le = l->server_id ? ed_server_find(&ed->server, l->server_id) : NULL;
        if (!le || le - ed->server.list >= ed->server.mine_count)
            return err_set(e, ERR_STATE,
                           "link %d \"%s\" is not one of your attacks on the server: save it first",
                           i + 1, l->attack.name);
        ids[i] = l->server_id;
    }
    int rc = ed_server_loadout_set(&ed->server, ids, ed->chain.count, e);
    if (!rc)
        ed_say(ed, 0, "server: loadout saved (%d attacks)", ed->chain.count);
    return rc;
}

int ed_chain_load(Ed *ed, Err *e)
{
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    int rc = ed_server_loadout_get(&ed->server, ids, &n, e);
    if (rc)
        return rc;
    EdChain c;
    memset(&c, 0, sizeof c);
    for (int i = 0; i < n; i++) {
        ProtoAttackInfo info;
        if ((rc = ed_server_get(&ed->server, ids[i], &info, e)) ||
            (rc = ed_chain_add(ed->rig, &c, &info.attack, ids[i], e)))
            return rc;
    }
    ed->chain = c;
    return ERR_OK;
}

void ed_fight(Ed *ed)
{
    ed->fight_request = ED_FIGHT_LOCAL;
}

void ed_fight_server(Ed *ed)
{
    if (!ed->server.online) {
        ed_say(ed, 1, "fight a server bot: %s", ed->server.status);
        return;
    }
    ed->fight_request = ED_FIGHT_SERVER;
}

int ed_matches_list(Ed *ed, int which, Err *e)
{
    ed->matches_which = which;
    ed->matches_page = 0;
    ed->matches_before[0] = 0;
    return ed_matches_page(ed, 0, e);
}

int ed_matches_can_page(const Ed *ed, int step)
{
    if (step < 0)
        return ed->matches_page > 0;
    return step > 0 && ed->matches.next_before > 0 && ed->matches_page + 1 < ED_MATCH_PAGES;
}

int ed_matches_page(Ed *ed, int step, Err *e)
{
    if (step && !ed_matches_can_page(ed, step))
        return 0;
    if (step > 0)
        ed->matches_before[ed->matches_page + 1] = (int64_t)ed->matches.next_before;
    ed->matches_page += step;
    ed->matches_pick = -1;
    ed->matches.count = 0;
    ed->matches.next_before = 0;
    return ed_server_matches(&ed->server, ed->matches_which,
                             ed->matches_before[ed->matches_page], &ed->matches, e);
}

void ed_matches_toggle(Ed *ed)
{
    if (ed->matches_open) {
        ed->matches_open = 0;
        return;
    }
    if (!ed->server.online) {
        ed_say(ed, 1, "matches: %s", ed->server.status);
        return;
    }
    Err e;
    ed->matches_open = 1;
    if (ed_matches_list(ed, ed->matches_which, &e))
        ed_say(ed, 1, "matches: %s", e.msg);
}

void ed_matches_open_pick(Ed *ed)
{
    int pick = ed->matches_pick;
    if (pick < 0 || pick >= ed->matches.count)
        return;
    const ProtoMatchInfo *m = &ed->matches.entry[pick];
    ed->fight_match = (int64_t)m->match_id;
    ed->fight_request = m->live ? ED_FIGHT_WATCH : ED_FIGHT_REPLAY;
}

int ed_fight_loadout(const Ed *ed, Loadout *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < ed->chain.count && i < MATCH_LOADOUT_MAX; i++)
        out->attack[out->count++] = ed->chain.link[i].attack;
    if (out->count == 0)
        out->attack[out->count++] = ed->doc.attack;
    return out->count;
}

void ed_guide_dismiss(Ed *ed)
{
    ed->guide_open = 0;
    if (ed->cfg.guide_dismissed)
        return;
    ed->cfg.guide_dismissed = 1;
    Err e;
    if (ed_config_save(&ed->cfg, &e))
        ed_say(ed, 1, "the guide will show again next time: %s", e.msg);
}
