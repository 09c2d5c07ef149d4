/* ed_view: the editor's 3D view: its keys and mouse (picking, turning bones,
 * the blade tip's IK handle, the camera) and the scene it draws (see
 * ed_edit.h for the bindings, the README's "The attack editor" for the
 * player's view of them). */
#include "editor/ed_view.h"

#include "editor/ed_scene.h"
#include "editor/ed_pick.h"
#include "ui/theme.h"
#include "ui/ui.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ED_CLICK_SLOP_PX 3.0
#define ED_ORBIT_DEG_PER_PX 0.4f
#define ED_LOOK_DEG_PER_PX 0.2f

static const float ed_handle_color[4] = {1.0f, 0.85f, 0.2f, 1.0f};
static const float ed_handle_hot[4] = {1.0f, 1.0f, 0.55f, 1.0f};
static const float ed_reach_ok[4] = {0.4f, 1.0f, 0.5f, 0.9f};
static const float ed_reach_far[4] = {1.0f, 0.3f, 0.25f, 0.9f};
static const float ed_axis_color[3][4] = {
    {0.95f, 0.35f, 0.30f, 0.85f}, {0.35f, 0.90f, 0.40f, 0.85f}, {0.35f, 0.55f, 1.0f, 0.85f}};

static Cam *ed_cam(Ed *ed)
{
    return &ed->view.cam[ed->view.cam_kind];
}

static void ed_shown_world(const Ed *ed, Mat4 world[RIG_NODES])
{
    rig_world(ed->rig, NULL, &ed->play.shown, world);
}

static Vec3 ed_shown_tip(const Ed *ed)
{
    Mat4 world[RIG_NODES];
    Vec3 base, tip;
    ed_shown_world(ed, world);
    rig_blade(ed->rig, world, &base, &tip);
    return tip;
}

static EdPickWhat ed_pick_at(const Ed *ed, double x, double y)
{
    Mat4 world[RIG_NODES];
    ed_shown_world(ed, world);
    CamRay ray =
        cam_ray_at(&ed->view.cam[ed->view.cam_kind], (float)x, (float)y, ed->view.w, ed->view.h);
    return ed_pick(ed->rig, world, &ray, NULL);
}

static float ed_angle(const ArmPose *p, int bone, int axis)
{
    Vec3 v = p->deg[bone];
    return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}

/* ---- Keys ---- */

static void ed_view_key(Ed *ed, int key, int mods)
{
    int ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
    Err e;
    if (ctrl) {
        if ((key == GLFW_KEY_Z && shift) || key == GLFW_KEY_Y)
            ed_redo(ed);
        else if (key == GLFW_KEY_Z)
            ed_undo(ed);
        else if (key == GLFW_KEY_S &&
                 ed_save_file(ed, ed->work.path[0] ? ed->work.path : ed->panel.path_field, &e))
            ed_say(ed, 1, "%s", e.msg);
        return;
    }
    switch (key) {
    case GLFW_KEY_1:
    case GLFW_KEY_KP_1: ed_select_bone(ed, ARM_UPPER); break;
    case GLFW_KEY_2:
    case GLFW_KEY_KP_2: ed_select_bone(ed, ARM_LOWER); break;
    case GLFW_KEY_3:
    case GLFW_KEY_KP_3: ed_select_bone(ed, ARM_HAND); break;
    case GLFW_KEY_S:
        if (shift)
            ed_take_key(ed, ED_KEY_START);
        else
            ed_set_key(ed, ED_KEY_START);
        break;
    case GLFW_KEY_E:
        if (shift)
            ed_take_key(ed, ED_KEY_END);
        else
            ed_set_key(ed, ED_KEY_END);
        break;
    case GLFW_KEY_N:
        ed_set_interp(ed, ed->work.doc.attack.interp == INTERP_SLERP ? INTERP_NLERP : INTERP_SLERP);
        break;
    case GLFW_KEY_SPACE:
        if (ed->play.playing)
            ed->play.playing = 0;
        else if (ed->play.show == ED_SHOW_PREVIEW && ed->play.play_s > 0.0f &&
                 ed->play.play_s < ed_swing_move_s(&ed->work.stats))
            ed->play.playing = 1; /* go on from the pause */
        else
            ed_play(ed, 1);
        break;
    case GLFW_KEY_L: ed->play.loop = !ed->play.loop; break;
    case GLFW_KEY_P:
        ed->play.show = ed->play.show == ED_SHOW_POSE ? ED_SHOW_PREVIEW : ED_SHOW_POSE;
        ed->play.playing = 0;
        break;
    case GLFW_KEY_M:
        ed->view.mode = (RMode)((ed->view.mode + (shift ? R_MODES - 1 : 1)) % R_MODES);
        break;
    case GLFW_KEY_C:
        ed->view.cam_kind = ed->view.cam_kind == CAM_ORBIT ? CAM_FIRST_PERSON : CAM_ORBIT;
        break;
    case GLFW_KEY_G: ed->view.ghosts = !ed->view.ghosts; break;
    case GLFW_KEY_T: ed->view.trail = !ed->view.trail; break;
    case GLFW_KEY_O: ed->view.opponent = !ed->view.opponent; break;
    case GLFW_KEY_V: ed->view.compare = !ed->view.compare; break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT: {
        float step = (shift ? 0.01f : 0.05f) * (key == GLFW_KEY_LEFT ? -1.0f : 1.0f);
        ed_set_blend(ed, (ed->play.show == ED_SHOW_PREVIEW ? ed->play.blend : 0.0f) + step);
        break;
    }
    case GLFW_KEY_HOME: ed_camera_reset(ed); break;
    case GLFW_KEY_F5: ed_fight(ed); break;
    case GLFW_KEY_F6: ed_fight_server(ed); break;
    case GLFW_KEY_F7: ed_matches_toggle(ed); break;
    case GLFW_KEY_F1:
    case GLFW_KEY_H: ed->panel.guide_open = !ed->panel.guide_open; break;
    case GLFW_KEY_ESCAPE:
        if (ed->sel.drag == ED_DRAG_XY || ed->sel.drag == ED_DRAG_Z ||
            ed->sel.drag == ED_DRAG_TIP) {
            ed->work.doc = ed->sel.drag_before;
            ed->sel.drag = ED_DRAG_NONE;
            ed_say(ed, 0, "drag cancelled");
        } else if (ed->panel.guide_open) {
            ed_guide_dismiss(ed);
        } else if (ed->panel.quit_dialog) {
            ed->panel.quit_dialog = 0;
        }
        break;
    default: break;
    }
}

/* ---- Mouse ---- */

static void ed_view_press(Ed *ed, int button, int mods)
{
    double x = ed->sel.cursor_x, y = ed->sel.cursor_y;
    ed->sel.press_x = ed->sel.drag_x = x;
    ed->sel.press_y = ed->sel.drag_y = y;
    ed->sel.drag_button = button;
    ed->sel.drag_before = ed->work.doc;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE ||
        (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_ALT))) {
        ed->sel.drag = ED_DRAG_ORBIT;
        return;
    }
    EdPickWhat what = ed_pick_at(ed, x, y);
    if (button == GLFW_MOUSE_BUTTON_LEFT && what == ED_PICK_TIP) {
        ed->sel.drag = ED_DRAG_TIP;
        ed->sel.ik_plane_point = ed_shown_tip(ed);
        ed->sel.ik_target = ed->sel.ik_plane_point;
        ed->sel.ik_error_m = 0.0f;
        return;
    }
    if (what >= ED_PICK_UPPER && what <= ED_PICK_HAND)
        ed_select_bone(ed, (int)what);
    if (button == GLFW_MOUSE_BUTTON_RIGHT && !ed_axis_turns(ed->rig, ed->sel.bone, 2)) {
        /* A joint the rig gives no Z (the elbow): say so, rather than a drag
         * that silently does nothing. */
        const RigBone *rb = &ed->rig->bone[ed->sel.bone];
        ed_say(ed, 0,
               "%s does not turn about Z (the rig allows %g to %g): a left drag turns X "
               "and Y",
               pose_bone_name(ed->sel.bone), (double)rb->min_deg[2], (double)rb->max_deg[2]);
        return;
    }
    if (button == GLFW_MOUSE_BUTTON_RIGHT)
        ed->sel.drag = ED_DRAG_Z;
    else if (button == GLFW_MOUSE_BUTTON_LEFT)
        ed->sel.drag = what == ED_PICK_NOTHING ? ED_DRAG_CLICK : ED_DRAG_XY;
}

static void ed_view_move(Ed *ed)
{
    double dx = ed->sel.cursor_x - ed->sel.drag_x, dy = ed->sel.cursor_y - ed->sel.drag_y;
    if (ed->sel.drag == ED_DRAG_CLICK) {
        if (fabs(ed->sel.cursor_x - ed->sel.press_x) < ED_CLICK_SLOP_PX &&
            fabs(ed->sel.cursor_y - ed->sel.press_y) < ED_CLICK_SLOP_PX)
            return;
        ed->sel.drag = ED_DRAG_XY; /* dragging on empty space turns the selected bone */
    }
    ed->sel.drag_x = ed->sel.cursor_x;
    ed->sel.drag_y = ed->sel.cursor_y;
    const ArmPose *p = &ed->work.doc.pose;
    int b = ed->sel.bone;
    switch (ed->sel.drag) {
    case ED_DRAG_XY:
        /* The column's mapping: up and down turn X, left and right turn Y. */
        ed_grab_shown(ed);
        ed_set_angle(ed, b, 0, ed_angle(p, b, 0) - (float)dy * ED_DEG_PER_PIXEL, 0);
        ed_set_angle(ed, b, 1, ed_angle(p, b, 1) + (float)dx * ED_DEG_PER_PIXEL, 0);
        break;
    case ED_DRAG_Z:
        ed_grab_shown(ed);
        ed_set_angle(ed, b, 2, ed_angle(p, b, 2) + (float)dx * ED_DEG_PER_PIXEL, 0);
        break;
    case ED_DRAG_TIP: {
        Vec3 f, r, u;
        cam_basis(ed_cam(ed), &f, &r, &u);
        CamRay ray = cam_ray_at(ed_cam(ed), (float)ed->sel.cursor_x, (float)ed->sel.cursor_y,
                                ed->view.w, ed->view.h);
        float t = ed_pick_ray_plane(&ray, ed->sel.ik_plane_point, f);
        if (t >= 0.0f)
            ed_move_tip(ed, vec3_add(ray.origin, vec3_scale(ray.dir, t)));
        break;
    }
    case ED_DRAG_ORBIT:
        if (ed->view.cam_kind == CAM_ORBIT)
            cam_turn(ed_cam(ed), -(float)dx * ED_ORBIT_DEG_PER_PX, (float)dy * ED_ORBIT_DEG_PER_PX);
        else
            cam_turn(ed_cam(ed), -(float)dx * ED_LOOK_DEG_PER_PX, -(float)dy * ED_LOOK_DEG_PER_PX);
        break;
    default: break;
    }
}

static void ed_view_release(Ed *ed)
{
    char what[ED_UNDO_WHAT_MAX];
    switch (ed->sel.drag) {
    case ED_DRAG_XY:
    case ED_DRAG_Z:
        snprintf(what, sizeof what, "turn %s", pose_bone_name(ed->sel.bone));
        ed_commit(ed, what);
        break;
    case ED_DRAG_TIP:
        ed_commit(ed, "drag the blade tip");
        if (ed->sel.ik_error_m > 0.01f)
            ed_say(ed, 0, "the tip stops %.0f cm short: the arm's limits allow no closer",
                   (double)ed->sel.ik_error_m * 100.0);
        break;
    default: break;
    }
    ed->sel.drag = ED_DRAG_NONE;
}

void ed_view_input(Ed *ed, const WinEvent *events, int count, int ui_mouse, int ui_keys)
{
    int modal = ed->panel.guide_open || ed->panel.quit_dialog;
    for (int i = 0; i < count; i++) {
        const WinEvent *ev = &events[i];
        switch (ev->type) {
        case WIN_EV_KEY:
            if ((ev->action == GLFW_PRESS || ev->action == GLFW_REPEAT) &&
                (!ui_keys || ev->key == GLFW_KEY_ESCAPE) &&
                (!modal || ev->key == GLFW_KEY_ESCAPE || ev->key == GLFW_KEY_F1))
                ed_view_key(ed, ev->key, ev->mods);
            break;
        case WIN_EV_BUTTON:
            if (ev->action == GLFW_PRESS && ed->sel.drag == ED_DRAG_NONE && !ui_mouse && !modal)
                ed_view_press(ed, ev->key, ev->mods);
            else if (ev->action == GLFW_RELEASE && ed->sel.drag != ED_DRAG_NONE &&
                     ev->key == ed->sel.drag_button)
                ed_view_release(ed);
            break;
        case WIN_EV_MOVE:
            ed->sel.cursor_x = ev->x;
            ed->sel.cursor_y = ev->y;
            if (ed->sel.drag != ED_DRAG_NONE)
                ed_view_move(ed);
            break;
        case WIN_EV_SCROLL:
            if (!ui_mouse && !modal)
                cam_zoom(ed_cam(ed), powf(0.9f, (float)ev->y));
            break;
        case WIN_EV_CHAR:
        case WIN_EV_FOCUS: break;
        }
    }
    ed->sel.hover = ed->sel.drag == ED_DRAG_NONE && !ui_mouse
                        ? (int)ed_pick_at(ed, ed->sel.cursor_x, ed->sel.cursor_y)
                        : -1;
}

/* ---- The scene ---- */

/* The locus of a point on the selected bone as one of its angles sweeps its
 * whole range, the others held: the joint limits, drawn where they act. */
static void ed_limit_arcs(Ed *ed)
{
    int b = ed->sel.bone;
    const RigBone *rb = &ed->rig->bone[b];
    for (int axis = 0; axis < 3; axis++) {
        float lo = rb->min_deg[axis], hi = rb->max_deg[axis];
        if (!(hi - lo > 0.5f))
            continue;
        float c[4];
        memcpy(c, ed_axis_color[axis], sizeof c);
        int hot =
            (ed->sel.drag == ED_DRAG_XY && axis < 2) || (ed->sel.drag == ED_DRAG_Z && axis == 2);
        if (ed->sel.drag != ED_DRAG_NONE && !hot)
            c[3] = 0.3f;
        Vec3 prev = vec3_make(0, 0, 0);
        const int steps = 32;
        for (int k = 0; k <= steps; k++) {
            ArmPose p = ed->work.doc.pose;
            float v = lo + (hi - lo) * (float)k / (float)steps;
            if (axis == 0)
                p.deg[b].x = v;
            else if (axis == 1)
                p.deg[b].y = v;
            else
                p.deg[b].z = v;
            ArmRot rot;
            Mat4 world[RIG_NODES];
            pose_to_rot(&p, &rot);
            rig_world(ed->rig, NULL, &rot, world);
            Vec3 at;
            if (b == ARM_HAND) {
                Vec3 base, tip;
                rig_blade(ed->rig, world, &base, &tip);
                at = vec3_lerp(base, tip, 0.35f);
            } else {
                at = vec3_lerp(mat4_get_translation(&world[b]), rig_bone_end(ed->rig, world, b),
                               0.7f);
            }
            if (k > 0)
                r_scene_line(&ed->view.scene, prev, at, c);
            prev = at;
        }
    }
}

void ed_view_scene(Ed *ed)
{
    EdScene v;
    memset(&v, 0, sizeof v);
    v.mode = ed->view.mode;
    v.pose = &ed->play.shown;
    v.ghosts = ed->view.ghosts;
    v.inbetweens = ed->view.inbetweens;
    v.trail = ed->view.trail;
    v.trail_s = ed->play.show == ED_SHOW_POSE ? 1.0f : ed->play.blend;
    v.opponent = ed->view.opponent;
    v.compare = ed->view.compare;
    v.tint_bone = ed->play.show == ED_SHOW_POSE ? ed->sel.bone : -1;
    v.heat_bone = ed->sel.bone;
    v.body = ed->view.cam_kind == CAM_FIRST_PERSON ? 0 : 2;
    r_scene_init(&ed->view.scene, ed->rig);
    ed_scene_swing(&ed->view.scene, ed->rig, &ed->work.doc.attack, &ed->work.swing, &v);
    if (ed->play.show == ED_SHOW_POSE)
        ed_limit_arcs(ed);
    Vec3 tip = ed_shown_tip(ed);
    int hot = ed->sel.drag == ED_DRAG_TIP ||
              (ed->sel.drag == ED_DRAG_NONE && ed->sel.hover == ED_PICK_TIP);
    r_scene_marker(&ed->view.scene, tip, hot ? 0.034f : 0.026f,
                   hot ? ed_handle_hot : ed_handle_color);
    if (ed->sel.drag == ED_DRAG_TIP) {
        const float *c = ed->sel.ik_error_m > 0.01f ? ed_reach_far : ed_reach_ok;
        r_scene_line(&ed->view.scene, tip, ed->sel.ik_target, c);
        r_scene_marker(&ed->view.scene, ed->sel.ik_target, 0.012f, c);
    }
}

static void ed_label_at(const Ed *ed, Vec3 p, ThemeId color, const char *text)
{
    float x, y;
    if (cam_project(&ed->view.cam[ed->view.cam_kind], p, ed->view.w, ed->view.h, &x, &y) == 0)
        ui_label(x + 8.0f, y - 8.0f, THEME_RGB(color), text);
}

void ed_view_labels(Ed *ed)
{
    ArmRot start, end;
    Mat4 world[RIG_NODES];
    Vec3 base, tip;
    if (ed->view.ghosts) {
        pose_to_rot(&ed->work.doc.attack.start, &start);
        pose_to_rot(&ed->work.doc.attack.end, &end);
        rig_world(ed->rig, NULL, &start, world);
        rig_blade(ed->rig, world, &base, &tip);
        ed_label_at(ed, tip, THEME_LABEL_START, "start");
        rig_world(ed->rig, NULL, &end, world);
        rig_blade(ed->rig, world, &base, &tip);
        ed_label_at(ed, tip, THEME_LABEL_END, "end");
    }
    if (ed->view.opponent && ed->work.swing.contact_index >= 0) {
        char text[64];
        snprintf(text, sizeof text, "hits the %s", rig_hurt_name(ed->work.swing.contact_zone));
        ed_label_at(ed, ed->work.swing.sample[ed->work.swing.contact_index].tip, THEME_LABEL_HIT,
                    text);
    }
    if (ed->sel.drag == ED_DRAG_TIP && ed->sel.ik_error_m > 0.01f) {
        char text[64];
        snprintf(text, sizeof text, "out of reach by %.0f cm", (double)ed->sel.ik_error_m * 100.0);
        ed_label_at(ed, ed->sel.ik_target, THEME_LABEL_HIT, text);
    }
    if (ed->play.show == ED_SHOW_POSE && ed->sel.drag == ED_DRAG_NONE) {
        rig_world(ed->rig, NULL, &ed->play.shown, world);
        Vec3 mid = vec3_lerp(mat4_get_translation(&world[ed->sel.bone]),
                             rig_bone_end(ed->rig, world, ed->sel.bone), 0.5f);
        ed_label_at(ed, mid, THEME_LABEL_BONE, pose_bone_name(ed->sel.bone));
    }
}
