/* fm_fight: the fight room's frame, cameras, scene, log and menus (see
 * fm_fight.h). */
#define _POSIX_C_SOURCE 200809L
#include "fight/fm_fight.h"

#include "base/file.h"
#include "fight/fm_hud.h"
#include "base/mem.h"
#include "ui/ui.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define FM_FLASH_TICKS 18        /* a zone hit stays red this long (0.3 s of play) */
#define FM_LATENCY_GIVE_UP_S 1.0 /* a press that did nothing by then is not measured */
#define FM_LATENCY_TICKS 3       /* nor one that has not shown within this many ticks shown
                                  * (locally: on a server the input delay comes first) */
#define FM_SIDE_DISTANCE_M 3.4f

static const float fm_body_color[MATCH_FIGHTERS][4] = {{0.42f, 0.40f, 0.38f, 1.0f},
                                                       {0.55f, 0.34f, 0.30f, 1.0f}};
static const float fm_hurt_color[MATCH_FIGHTERS][4] = {{0.30f, 0.85f, 1.0f, 0.75f},
                                                       {1.0f, 0.45f, 0.85f, 0.75f}};
static const float fm_blade_color[4] = {1.0f, 1.0f, 1.0f, 0.6f};
static const float fm_sweep_color[4] = {1.0f, 0.62f, 0.18f, 0.22f};
static const float fm_sweep_now_color[4] = {1.0f, 0.80f, 0.25f, 0.45f};

void fm_say(Fm *fm, int error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(fm->message, sizeof fm->message, fmt, ap);
    va_end(ap);
    fm->message_error = error;
    fm->message_age_s = 0.0f;
}

const Cam *fm_camera(const Fm *fm)
{
    return &fm->cam;
}

int fm_exit(const Fm *fm)
{
    return fm->exit;
}

int fm_init(Fm *fm, FmSource *src, const FmDesc *desc, Err *e)
{
    memset(fm, 0, sizeof *fm);
    fm->src = src;
    fm->desc = *desc;
    if (!fm->desc.mode_set)
        fm->desc.mode = R_MODE_WEIGHTED;
    if (strcmp(src->ops->kind, "practice") == 0)
        fm->local = (FmLocal *)src;
    else if (strcmp(src->ops->kind, "replay") == 0)
        fm->replay = (RpReplay *)src;
    else if (strcmp(src->ops->kind, "network") == 0)
        fm->net = (FmNet *)src;
    fm->hitboxes = desc->hitboxes;
    fm->frames_panel = desc->training;
    fm->camera = (int)desc->camera;
    fm->latency.last_ms = -1.0;
    fm->latency.server_last_ms = -1.0;
    snprintf(fm->save_path, sizeof fm->save_path, "%s",
             desc->replay_out ? desc->replay_out : "practice.replay");
    r_scene_init(&fm->scene, desc->rig);
    Err ke;
    int rc = fm_keys_load(&fm->keys, desc->keys, &ke);
    if (rc) {
        fm_say(fm, 1, "keys: %s; the default keys are in use", ke.msg);
        if (desc->keys) {
            err_set(e, rc, "%s", ke.msg);
            return rc;
        }
    } else if (fm->keys.error_count) {
        fm_say(fm, 1, "keys: %s%s", fm->keys.error[0],
               fm->keys.error_count > 1 ? " (and more: see standard error)" : "");
    }
    src->ops->advance(src, fm->now_s, 0, NULL);
    src->ops->present(src, fm->now_s, &fm->show);
    return ERR_OK;
}

void fm_shutdown(Fm *fm)
{
    if (fm->src) {
        fm->src->ops->close(fm->src);
        mem_free(fm->src);
    }
    fm->src = NULL;
    fm->local = NULL;
    fm->replay = NULL;
    fm->net = NULL;
}

void fm_menu(Fm *fm, int open)
{
    fm->menu_open = open;
    fm_input_release(&fm->input);
    if (fm->src->ops->pause)
        fm->src->ops->pause(fm->src, fm->now_s, open);
}

int fm_rematch(Fm *fm, Err *e)
{
    if (!fm->src->ops->rematch)
        return err_set(e, ERR_STATE, "no rematch here");
    int rc = fm->src->ops->rematch(fm->src, fm->now_s, e);
    if (rc)
        return rc;
    fm->menu_open = 0;
    fm->saved_auto = 0;
    fm->last_hit.ev.kind = 0;
    fm->log_count = 0;
    memset(fm->startup_seen, 0, sizeof fm->startup_seen);
    fm_input_release(&fm->input);
    fm_say(fm, 0, "%s", fm->net ? "rematch: queued again" : "rematch: the same bot, another seed");
    return ERR_OK;
}

int fm_save_replay(Fm *fm, const char *path, Err *e)
{
    if (!fm->local)
        return err_set(e, ERR_STATE, "only a practice match's replay is saved from here");
    if (!path || !path[0])
        return err_set(e, ERR_INVALID, "no file name to save the replay to");
    uint8_t *blob = mem_alloc(REPLAY_MAX_BYTES);
    if (!blob)
        return err_set(e, ERR_NOMEM, "out of memory for the replay");
    size_t len = 0;
    int rc = fm_local_replay_blob(fm->local, blob, REPLAY_MAX_BYTES, &len, e);
    if (!rc)
        rc = file_write_atomic(path, blob, len, e);
    mem_free(blob);
    if (!rc)
        fm_say(fm, 0, "saved the replay to %s (%zu bytes): fight replay %s", path, len, path);
    return rc;
}

/* What the HUD's buttons asked for this frame. */
static void fm_hud_wants(Fm *fm, FmHudWants want)
{
    Err e;
    if (want.resume)
        fm_menu(fm, 0);
    if (want.rematch && fm_rematch(fm, &e))
        fm_say(fm, 1, "%s", e.msg);
    if (want.save_replay && fm_save_replay(fm, fm->save_path, &e))
        fm_say(fm, 1, "%s", e.msg);
    if (want.exit != FM_STAY)
        fm->exit = want.exit;
}

/* ---- Input ---- */

static void fm_replay_key(Fm *fm, int key, int mods)
{
    RpReplay *rp = fm->replay;
    int shift = (mods & GLFW_MOD_SHIFT) != 0;
    switch (key) {
    case GLFW_KEY_SPACE: rp_play(rp, !rp->playing); break;
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_PERIOD:
        if (shift) {
            rp->playing = 0;
            rp_seek(rp, (double)rp_tick(rp) + RULES_TICK_HZ);
        } else {
            rp_step(rp, 1);
        }
        break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_COMMA:
        if (shift) {
            rp->playing = 0;
            rp_seek(rp, (double)rp_tick(rp) - RULES_TICK_HZ);
        } else {
            rp_step(rp, -1);
        }
        break;
    case GLFW_KEY_UP:
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD: rp_speed_step(rp, 1); break;
    case GLFW_KEY_DOWN:
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT: rp_speed_step(rp, -1); break;
    case GLFW_KEY_HOME: rp_seek(rp, 0.0); break;
    case GLFW_KEY_END: rp_seek(rp, (double)rp->ticks); break;
    default: break;
    }
}

static int fm_is_replay_key(int key)
{
    static const int keys[] = {
        GLFW_KEY_SPACE, GLFW_KEY_RIGHT, GLFW_KEY_PERIOD,     GLFW_KEY_LEFT, GLFW_KEY_COMMA,
        GLFW_KEY_UP,    GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD,     GLFW_KEY_DOWN, GLFW_KEY_MINUS,
        GLFW_KEY_HOME,  GLFW_KEY_END,   GLFW_KEY_KP_SUBTRACT};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (keys[i] == key)
            return 1;
    return 0;
}

static void fm_toggle(Fm *fm, int action)
{
    switch (action) {
    case FM_ACT_HITBOXES: fm->hitboxes = !fm->hitboxes; break;
    case FM_ACT_FRAMES: fm->frames_panel = !fm->frames_panel; break;
    case FM_ACT_CAMERA: fm->camera = (fm->camera + 1) % FM_CAMS; break;
    case FM_ACT_MENU: fm_menu(fm, !fm->menu_open); break;
    default: break;
    }
}

/* The latency probe: a slot pressed. A press that has not shown by then did
 * nothing at once (the fighter was busy, or it queued a link for later), and
 * the next press is measured instead. */
static void fm_latency_press(Fm *fm, int action)
{
    if (action < FM_ACT_ATTACK1 || action > FM_ACT_ATTACK4 || fm->src->me < 0)
        return;
    fm->latency.pending = 1;
    fm->latency.server_pending = fm->net != NULL;
    fm->latency.press_s = fm->now_s;
    fm->latency.press_tick = fm->show.state.tick;
    fm->latency.attacks = fm->show.fighter[fm->src->me].fighter.attacks;
}

static void fm_input(Fm *fm, const WinEvent *ev, int count, int ui_mouse, int ui_keys)
{
    int playing = fm->src->me >= 0 && !fm->menu_open && fm->show.state.phase != MATCH_OVER;
    for (int i = 0; i < count; i++) {
        const WinEvent *v = &ev[i];
        int code = 0;
        if (v->type == WIN_EV_FOCUS && !v->action) {
            /* The keys let go elsewhere will not come back up here: nothing
             * is held any more, and a practice match waits in its menu. */
            fm_input_release(&fm->input);
            if (fm->local && !fm->menu_open && fm->show.state.phase != MATCH_OVER)
                fm_menu(fm, 1);
            playing = 0;
            continue;
        }
        if (v->type == WIN_EV_KEY && v->action != GLFW_REPEAT) {
            if (ui_keys)
                continue;
            code = v->key;
        } else if (v->type == WIN_EV_BUTTON && v->key >= 0 && v->key < FM_MOUSE_BUTTONS) {
            /* A click on a panel is the panel's; one that lets go counts. */
            if (ui_mouse && v->action == GLFW_PRESS)
                continue;
            code = FM_MOUSE + v->key;
        } else {
            continue;
        }
        int down = v->action == GLFW_PRESS;
        if (fm->replay && v->type == WIN_EV_KEY && fm_is_replay_key(code)) {
            if (down && !fm->menu_open)
                fm_replay_key(fm, code, v->mods);
            continue;
        }
        if (!playing) {
            int action = fm_keys_action(&fm->keys, code);
            if (down && action >= FM_ACT_HITBOXES)
                fm_toggle(fm, action);
            continue;
        }
        int action = fm_input_event(&fm->input, &fm->keys, code, down);
        if (down && action >= FM_ACT_HITBOXES)
            fm_toggle(fm, action);
        else if (down)
            fm_latency_press(fm, action);
    }
}

/* ---- The log ---- */

static const char *fm_who(const Fm *fm, int f)
{
    return fm->src->name[f < 0 || f >= MATCH_FIGHTERS ? 0 : f];
}

static const char *fm_attack_name(const Fm *fm, int f, int slot)
{
    const MatchSetup *s = fm->src->setup;
    if (f < 0 || f >= MATCH_FIGHTERS || slot < 0 || slot >= s->loadout_count[f])
        return "?";
    return s->attack[f][slot].attack.name;
}

static void fm_log(Fm *fm, uint32_t tick, int fighter, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void fm_log(Fm *fm, uint32_t tick, int fighter, const char *fmt, ...)
{
    if (fm->log_count == FM_LOG_MAX) {
        memmove(&fm->log[0], &fm->log[1], (FM_LOG_MAX - 1) * sizeof fm->log[0]);
        fm->log_count--;
    }
    FmLogLine *l = &fm->log[fm->log_count++];
    l->tick = tick;
    l->fighter = fighter;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(l->text, sizeof l->text, fmt, ap);
    va_end(ap);
}

static void fm_take_event(Fm *fm, const FmEvent *fe)
{
    const MatchEvent *ev = &fe->ev;
    int f = ev->fighter, other = 1 - f;
    switch (ev->kind) {
    case MATCH_EV_ROUND_START:
        fm_log(fm, fe->tick, -1, "round %d", fm->show.state.round + 1);
        break;
    case MATCH_EV_ATTACK:
        if (f >= 0 && f < MATCH_FIGHTERS)
            fm->attack_tick[f] = fe->tick;
        if (ev->chain > 0)
            fm_log(fm, fe->tick, f, "%s: %s, link %d (%d%%)", fm_who(fm, f),
                   fm_attack_name(fm, f, ev->slot), ev->chain + 1, fm_chain_damage_pct(ev->chain));
        else
            fm_log(fm, fe->tick, f, "%s: %s", fm_who(fm, f), fm_attack_name(fm, f, ev->slot));
        break;
    case MATCH_EV_SWING:
        /* The startup just done: from the attack's event to this one. */
        if (f >= 0 && f < MATCH_FIGHTERS && ev->slot >= 0 && ev->slot < MATCH_LOADOUT_MAX &&
            fm->attack_tick[f] && fe->tick > fm->attack_tick[f])
            fm->startup_seen[f][ev->slot] = (int)(fe->tick - fm->attack_tick[f]);
        break;
    case MATCH_EV_HIT:
    case MATCH_EV_GUARDED:
        fm_log(fm, fe->tick, f, "%s %s the %s: %d damage at %.1f m/s", fm_who(fm, f),
               ev->kind == MATCH_EV_HIT ? "hits" : "is guarded on", rig_hurt_name(ev->zone),
               ev->damage, (double)ev->speed_mps);
        fm->last_hit = *fe;
        if (other >= 0 && other < MATCH_FIGHTERS) {
            fm->hit_zone[other] = ev->zone;
            fm->hit_tick[other] = fe->tick;
        }
        break;
    case MATCH_EV_PARRY:
        fm_log(fm, fe->tick, other, "%s parries %s's %s", fm_who(fm, other), fm_who(fm, f),
               fm_attack_name(fm, f, ev->slot));
        break;
    case MATCH_EV_CLASH: fm_log(fm, fe->tick, -1, "the blades clash"); break;
    case MATCH_EV_KO: fm_log(fm, fe->tick, f, "%s is knocked out", fm_who(fm, f)); break;
    case MATCH_EV_ROUND_END:
        if (f < 0)
            fm_log(fm, fe->tick, -1, "round %d is a draw (%s)", fm->show.state.round + 1,
                   match_end_name(ev->reason));
        else
            fm_log(fm, fe->tick, f, "round %d to %s (%s)", fm->show.state.round + 1, fm_who(fm, f),
                   match_end_name(ev->reason));
        break;
    case MATCH_EV_MATCH_END:
        if (f < 0)
            fm_log(fm, fe->tick, -1, "the match is a draw");
        else
            fm_log(fm, fe->tick, f, "%s wins the match", fm_who(fm, f));
        break;
    default: break;
    }
}

static void fm_take_events(Fm *fm)
{
    FmEventQueue *q = &fm->src->events;
    if (q->reset) {
        fm->log_count = 0;
        fm->last_hit.ev.kind = 0;
        memset(fm->hit_tick, 0, sizeof fm->hit_tick);
        q->reset = 0;
    }
    for (int i = 0; i < q->count; i++)
        fm_take_event(fm, &q->ev[i]);
    q->count = 0;
    q->dropped = 0;
}

/* ---- The cameras and the scene ---- */

static void fm_place_camera(Fm *fm)
{
    const Rig *rig = fm->desc.rig;
    int me = fm_me(fm);
    if (fm->camera == FM_CAM_SIDE) {
        float z0 = fm->show.fighter[0].z_m, z1 = fm->show.fighter[1].z_m;
        cam_orbit_default(&fm->cam, RULES_STANDARD_DISTANCE_M);
        fm->cam.target = vec3_make(0.0f, 1.15f, 0.5f * (z0 + z1));
        fm->cam.yaw_deg = 90.0f;
        fm->cam.pitch_deg = 8.0f;
        fm->cam.distance_m = FM_SIDE_DISTANCE_M;
        return;
    }
    int f = fm->camera == FM_CAM_OTHER ? 1 - me : me;
    Cam c;
    cam_first_person_default(&c, rig->shoulder);
    Mat4 body = fm_body(f, fm->show.fighter[f].z_m);
    c.eye = mat4_transform_point(&body, c.eye);
    c.yaw_deg = f == 0 ? 0.0f : 180.0f;
    fm->cam = c;
}

/* The fighter whose eyes the camera is at, or -1. */
static int fm_eyes(const Fm *fm)
{
    if (fm->camera == FM_CAM_SIDE)
        return -1;
    return fm->camera == FM_CAM_OTHER ? 1 - fm_me(fm) : fm_me(fm);
}

/* The hurt capsules and the blade as lines, the swept area as quads; the
 * head whose eyes the camera is at is left out (the camera is in it). */
static void fm_overlay(Fm *fm, int f, const Mat4 *body, int at_eyes)
{
    RScene *s = &fm->scene;
    const FmFighterView *v = &fm->show.fighter[f];
    Capsule hurt[HURT_COUNT];
    rig_hurt_capsules(fm->desc.rig, body, &v->arm, hurt);
    s->lines_on_top = 1;
    for (int z = 0; z < HURT_COUNT; z++)
        if (!(at_eyes && z == HURT_HEAD))
            r_scene_capsule(s, &hurt[z], fm_hurt_color[f]);
    RigArm arm;
    rig_arm(fm->desc.rig, &v->arm, &arm);
    Capsule blade = {mat4_transform_point(body, arm.blade_base),
                     mat4_transform_point(body, arm.blade_tip), 2.0f * RULES_BLADE_RADIUS_M};
    r_scene_capsule(s, &blade, fm_blade_color);
    /* The area the blade has swept in this swing; the last tick's brighter. */
    int n = v->sweep_count, now = n - RULES_SWING_SUBSTEPS - 1;
    for (int i = 1; i < n; i++)
        r_scene_quad(s, v->sweep_base[i - 1], v->sweep_tip[i - 1], v->sweep_tip[i],
                     v->sweep_base[i], i > now ? fm_sweep_now_color : fm_sweep_color);
}

static void fm_build_scene(Fm *fm)
{
    RScene *s = &fm->scene;
    r_scene_init(s, fm->desc.rig);
    s->hide_arm = 1;
    s->fighter_count = MATCH_FIGHTERS;
    int eyes = fm_eyes(fm);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        RFighter *rf = &s->fighter[f];
        const FmFighterView *v = &fm->show.fighter[f];
        rf->body = fm_body(f, v->z_m);
        rf->arm = v->arm;
        rf->mode = fm->desc.mode;
        /* At its own eyes the camera is inside the head. */
        rf->parts = f == eyes ? R_PART_ARM | R_PART_TORSO : R_PART_ALL;
        memcpy(rf->body_color, fm_body_color[f], sizeof rf->body_color);
        /* Counted in ticks of play, so a replay shows it at its ticks only. */
        uint32_t now = fm->show.state.tick, at = fm->hit_tick[f];
        rf->hit_zone = at && now >= at && now - at < FM_FLASH_TICKS ? fm->hit_zone[f] : -1;
        if (fm->hitboxes)
            fm_overlay(fm, f, &rf->body, f == eyes);
    }
}

/* ---- The frame ---- */

static void fm_measure(Fm *fm)
{
    FmLatency *l = &fm->latency;
    if (l->server_pending) {
        /* The newest snapshot has the attack begun: the server answered. */
        if (fm->net->last.fighter[fm->src->me].attacks > l->attacks) {
            l->server_last_ms = (fm->now_s - l->press_s) * 1000.0;
            l->server_count++;
            l->server_pending = 0;
        } else if (fm->now_s - l->press_s > FM_LATENCY_GIVE_UP_S) {
            l->server_pending = 0;
        }
    }
    if (!l->pending)
        return;
    const Fighter *me = &fm->show.fighter[fm->src->me].fighter;
    if (me->attacks > l->attacks) {
        l->last_ms = (fm->now_s - l->press_s) * 1000.0;
        l->sum_ms += l->last_ms;
        l->count++;
        l->pending = 0;
    } else if ((!fm->net && fm->show.state.tick > l->press_tick + FM_LATENCY_TICKS) ||
               fm->now_s - l->press_s > FM_LATENCY_GIVE_UP_S) {
        /* A press that did nothing at once (the server will not show it
         * either). */
        l->pending = l->server_pending = 0;
    }
}

static void fm_title(Fm *fm, Win *win)
{
    char title[WIN_TITLE_MAX];
    if (fm->replay)
        snprintf(title, sizeof title, "Fight - replay %.100s", fm->replay->name);
    else
        snprintf(title, sizeof title, "Fight - %s against %.60s%s", fm->src->ops->kind,
                 fm->src->name[1 - fm_me(fm)], fm->menu_open ? " (paused)" : "");
    win_set_title_kept(win, fm->title, sizeof fm->title, title);
}

void fm_frame(Fm *fm, Win *win, R *r, float dt)
{
    int count = 0;
    const WinEvent *events = win_events(win, &count);
    fm->view_w = (float)win->width;
    fm->view_h = (float)win->height;
    int ui_mouse = ui_wants_mouse(), ui_keys = ui_wants_keyboard();
    ui_input(events, count);
    ui_frame_begin(win, dt);
    fm->now_s += dt > 0.0f ? (double)dt : 0.0;
    fm_input(fm, events, count, ui_mouse, ui_keys);

    Err e;
    FmSource *src = fm->src;
    int taken = src->ops->advance(src, fm->now_s, fm_input_byte(&fm->input), &e);
    if (taken > 0)
        fm_input_spent(&fm->input);
    else if (taken < 0)
        fm_say(fm, 1, "%s", e.msg);
    fm_take_events(fm);
    src->ops->present(src, fm->now_s, &fm->show);
    fm_measure(fm);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        const Fighter *fi = &fm->show.fighter[f].fighter;
        if (fi->state == FIGHTER_STARTUP && fi->slot >= 0 && fi->slot < MATCH_LOADOUT_MAX)
            fm->startup_seen[f][fi->slot] = fi->state_ticks;
    }
    if (fm->local && fm->show.state.phase == MATCH_OVER && fm->desc.replay_out && !fm->saved_auto) {
        fm->saved_auto = 1;
        if (fm_save_replay(fm, fm->desc.replay_out, &e))
            fm_say(fm, 1, "%s", e.msg);
    }

    fm_place_camera(fm);
    fm_build_scene(fm);
    r_draw(r, &fm->scene, &fm->cam, win->fb_width, win->fb_height);
    if (!fm->desc.no_hud)
        fm_hud_wants(fm, fm_hud(fm, win));
    ui_frame_end();
    fm->message_age_s += dt;
    fm_title(fm, win);
    if (win_should_close(win))
        fm->exit = FM_QUIT;
}

/* ---- What the room holds (see fm_fight.h) ---- */

const FmSource *fm_room_source(const Fm *fm)
{
    return fm->src;
}

FmLocal *fm_room_local(const Fm *fm)
{
    return fm->local;
}

FmNet *fm_room_net(const Fm *fm)
{
    return fm->net;
}

RpReplay *fm_room_replay(const Fm *fm)
{
    return fm->replay;
}

const FmPresent *fm_room_shown(const Fm *fm)
{
    return &fm->show;
}

const char *fm_room_message(const Fm *fm)
{
    return fm->message;
}

int fm_room_menu_open(const Fm *fm)
{
    return fm->menu_open;
}

const FmInput *fm_room_input(const Fm *fm)
{
    return &fm->input;
}

const FmDesc *fm_room_desc(const Fm *fm)
{
    return &fm->desc;
}

const FmKeys *fm_room_keys(const Fm *fm)
{
    return &fm->keys;
}

const FmLatency *fm_room_latency(const Fm *fm)
{
    return &fm->latency;
}

int fm_room_hitboxes(const Fm *fm)
{
    return fm->hitboxes;
}

int fm_room_frames_panel(const Fm *fm)
{
    return fm->frames_panel;
}

int fm_room_camera_view(const Fm *fm)
{
    return fm->camera;
}

const RScene *fm_room_scene(const Fm *fm)
{
    return &fm->scene;
}

const FmEvent *fm_room_last_hit(const Fm *fm)
{
    return &fm->last_hit;
}
