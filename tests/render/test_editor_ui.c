/* test_editor_ui: the editor driven like a player drives it. Synthetic mouse
 * and key events go through win_push, the path GLFW's callbacks take, into a
 * hidden 1280 x 720 window, one frame at a time; the ImGui widgets are found
 * by the rectangles they had in the last frame (ui_rect), the 3D view's bones
 * and the tip handle by projecting them with the editor's own camera.
 *
 * The script: dismiss the new player's guide (remembered in the config
 * file), pick the lower arm with a click, drag it, type two angles (one past
 * its limit), set the start key, pose and set the end key, switch to NLERP,
 * drag the blade tip (IK), undo and redo, rename, save to a file, save to a
 * real fightd and put the attack in the loadout, then lose the server and
 * keep working on files, get it back, play the move at game speed and
 * slowed, quit past the unsaved-changes question, and open the editor on a
 * server that is down. Every step checks the document it should have made, and the end
 * checks the attack on disk and on the server against the values the steps
 * put in.
 *
 * Beside that script, each on a fresh editor: the keys 1, 2, 3, the right
 * button's Z drag and a drag stopped by the joint limits (with the "limit"
 * tags); the blend slider and Left/Right against common's reference SLERP;
 * Loop on and off; Open in the File panel; the Server panel's Load,
 * Delete and a refusal by the server shown in the message line; and against
 * a fake server (integration/fake_server.h) that holds its answers, the
 * frames that keep drawing while a save is in flight, and a list whose
 * cursor never moves, refused instead of asked again for ever.
 *
 * The server's calls do not wait (ed_server.h): after a click the script
 * draws frames until the call is back (wait_server), as a player would.
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "app/cl_app.h"
#include "editor/ed_frame.h"
#include "editor/ed_ik.h"
#include "editor/ed_pick.h"
#include "fake_server.h"
#include "harness.h"
#include "base/mem.h"
#include "quat_batch.h"
#include "render/r_target.h"
#include "render_util.h"
#include "ui/ui.h"
#include "ui_drive.h"
#include "sim/swing.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <signal.h>
#include <stdatomic.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct T {
    ClApp app;
    Ed *ed;
    RTarget target;
    Harness h;
    const char *config;
} T;

static T t;

static long frames_drawn;

static void frame(void)
{
    win_poll(&t.app.win);
    r_target_bind(&t.target);
    ed_frame(t.ed, &t.app.win, t.app.r, 1.0f / 60.0f);
    frames_drawn++;
}

/* Frames until the Server panel's call is back (a loaded machine gets a
 * minute); fails when it is not. */
#define WAIT_SERVER_S 60.0
static void wait_server(void)
{
    double until = fake_now() + WAIT_SERVER_S;
    while (ed_server_call(ed_server(t.ed))) {
        if (fake_now() > until)
            fail_msg("the server call %d is still in flight after %.0f s",
                     ed_server_call(ed_server(t.ed)), WAIT_SERVER_S);
        struct timespec ts = {0, 2 * 1000 * 1000};
        nanosleep(&ts, NULL);
        frame();
    }
    /* The call can end inside a frame after its panels were drawn (the reply
     * came late in the frame): one more frame puts what it brought on screen
     * before the test looks for a widget there (a loaded machine found the
     * list's new row missing). */
    frame();
}

/* Where p is on screen; fails if it is behind the camera or under a panel
 * (where a click would reach the panel, not the 3D view). */
static void on_screen(Vec3 p, double *x, double *y)
{
    float fx, fy;
    Ed *ed = t.ed;
    if (cam_project(ed_view_camera(ed), p, ed_view_width(ed), ed_view_height(ed), &fx, &fy))
        fail_msg("the point (%g, %g, %g) is behind the camera", (double)p.x, (double)p.y,
                 (double)p.z);
    *x = fx;
    *y = fy;
    drive_move(*x, *y);
    if (ui_wants_mouse())
        fail_msg("(%.0f, %.0f) is under a panel", *x, *y);
}

static void shown_world(Mat4 world[RIG_NODES])
{
    rig_world(ed_rig(t.ed), NULL, ed_play_shown(t.ed), world);
}

static void assert_pose(const ArmPose *p, int bone, float x, float y, float z)
{
    assert_float_near(p->deg[bone].x, x, 1e-3);
    assert_float_near(p->deg[bone].y, y, 1e-3);
    assert_float_near(p->deg[bone].z, z, 1e-3);
}

static void assert_same_attack(const Attack *a, const Attack *b)
{
    assert_string_equal(a->name, b->name);
    assert_int_equal(a->interp, b->interp);
    assert_memory_equal(&a->start, &b->start, sizeof a->start);
    assert_memory_equal(&a->end, &b->end, sizeof a->end);
}

static void close_editor(void);

static void open_editor(const char *server)
{
    if (t.ed)
        close_editor(); /* a test that failed half way left its editor */
    /* The window is the tests' own: the last test's quit is not this editor's. */
    win_set_should_close(&t.app.win, 0);
    t.ed = mem_calloc(1, sizeof *t.ed);
    assert_non_null(t.ed);
    EdArgs args = {NULL, server, "tester"};
    Err e;
    if (ed_init(t.ed, &t.app.rig, &args, &e))
        fail_msg("ed_init: %s", e.msg);
    drive_frames(2);
    wait_server(); /* the list */
}

static void close_editor(void)
{
    ed_shutdown(t.ed);
    mem_free(t.ed);
    t.ed = NULL;
}

static int setup(void **state)
{
    (void)state;
    t.config = harness_private_config("editor_ui");
    char db[512];
    if (harness_start(&t.h, harness_db_path(db, sizeof db, "editor_ui.db"), NULL))
        return -1;
    Err e;
    ClAppDesc d = {.title = "test_editor_ui", .width = 1280, .height = 720, .hidden = 1};
    drive_init(&t.app.win, frame);
    if (cl_app_open(&t.app, &d, &e) ||
        r_target_init(&t.target, t.app.win.fb_width, t.app.win.fb_height, &e)) {
        fprintf(stderr, "test_editor_ui: %s\n", e.msg);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (t.ed)
        close_editor();
    r_target_free(&t.target);
    cl_app_close(&t.app);
    harness_stop(&t.h);
    return 0;
}

static void test_author_an_attack(void **state)
{
    (void)state;
    open_editor(t.h.server);
    Ed *ed = t.ed;
    const Rig *rig = ed_rig(ed);
    assert_true(ed_server_online(ed_server(ed)));
    assert_string_equal(ed_attack(ed)->name, "Overhead Cleave");

    /* The guide greets a new player and stays dismissed. */
    assert_true(ed_guide_is_open(ed));
    drive_click_widget("Got it##guide");
    assert_false(ed_guide_is_open(ed));
    char conf[600], text[256], err[64];
    snprintf(conf, sizeof conf, "cat '%s/fight/fight.conf'", t.config);
    assert_int_equal(test_run(conf, NULL, text, sizeof text, err, sizeof err), 0);
    assert_non_null(strstr(text, "guide_dismissed 1"));

    /* Pick the lower arm with a click: selected, nothing to undo. */
    Mat4 world[RIG_NODES];
    shown_world(world);
    Vec3 mid = vec3_lerp(mat4_get_translation(&world[ARM_LOWER]),
                         rig_bone_end(rig, world, ARM_LOWER), 0.5f);
    double x, y;
    on_screen(mid, &x, &y);
    assert_int_equal(ed_selected_bone(ed), ARM_UPPER);
    drive_click_at(x, y, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_LOWER);
    assert_false(ed_undo_can_undo(ed_attack_history(ed)));

    /* Drag it: up 40 px is +20 degrees of X, right 30 px +15 of Y. */
    ArmPose before = *ed_attack_pose(ed);
    drive_move(x, y);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    for (int i = 1; i <= 4; i++)
        drive_move(x + 30.0 * i / 4, y - 40.0 * i / 4);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    assert_pose(ed_attack_pose(ed), ARM_LOWER, before.deg[ARM_LOWER].x + 20.0f,
                before.deg[ARM_LOWER].y + 15.0f, 0.0f);
    assert_pose(ed_attack_pose(ed), ARM_UPPER, before.deg[ARM_UPPER].x, 0.0f, 0.0f);
    assert_string_equal(ed_undo_next_undo(ed_attack_history(ed)), "turn lower_arm");

    /* Type exact angles; one past its limit is held at the limit. */
    drive_type_into_slider("X [-60, 180]##upper_arm.x", "42.5");
    assert_pose(ed_attack_pose(ed), ARM_UPPER, 42.5f, 0.0f, 0.0f);
    assert_string_equal(ed_undo_next_undo(ed_attack_history(ed)), "set upper_arm.x");
    drive_type_into_slider("X [0, 150]##lower_arm.x", "170");
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].x, 150.0, 0.0);

    /* The start key, then a second pose as the end key (E on the keyboard). */
    drive_click_widget("Set start (S)");
    ArmPose want_start = {{{42.5f, 0, 0}, {150.0f, 15.0f, 0}, {0, 0, 0}}};
    assert_memory_equal(&ed_attack(ed)->start, &want_start, sizeof want_start);
    drive_type_into_slider("X [-60, 180]##upper_arm.x", "100");
    drive_type_into_slider("X [0, 150]##lower_arm.x", "10");
    drive_key(GLFW_KEY_E, 0);
    ArmPose want_end = {{{100.0f, 0, 0}, {10.0f, 15.0f, 0}, {0, 0, 0}}};
    assert_memory_equal(&ed_attack(ed)->end, &want_end, sizeof want_end);
    assert_int_equal(ed_attack_key(ed), ED_KEY_END);
    ed_update(ed);
    AttackStats st;
    attack_stats(rig, ed_attack(ed), NULL, &st);
    assert_int_equal(ed_attack_stats(ed)->active_ticks, st.active_ticks);

    /* NLERP, by the panel and by N. */
    drive_click_widget("NLERP##interp");
    assert_int_equal(ed_attack(ed)->interp, INTERP_NLERP);
    drive_key(GLFW_KEY_N, 0);
    assert_int_equal(ed_attack(ed)->interp, INTERP_SLERP);
    drive_key(GLFW_KEY_N, 0);
    assert_int_equal(ed_attack(ed)->interp, INTERP_NLERP);

    /* Drag the blade tip: IK puts the tip where the cursor's ray meets the
     * plane through the tip facing the camera. */
    ArmPose before_ik = *ed_attack_pose(ed);
    Attack keys_before_ik = *ed_attack(ed);
    shown_world(world);
    Vec3 base, tip;
    rig_blade(rig, world, &base, &tip);
    on_screen(tip, &x, &y);
    assert_int_equal(ed_selection_hover(ed), ED_PICK_TIP);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    assert_int_equal(ed_selection_drag(ed), ED_DRAG_TIP);
    double tx = x - 40.0, ty = y + 30.0;
    for (int i = 1; i <= 5; i++)
        drive_move(x + (tx - x) * i / 5, y + (ty - y) * i / 5);
    drive_button(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    Vec3 f, r, u;
    const Cam *cam = ed_view_camera(ed);
    cam_basis(cam, &f, &r, &u);
    CamRay ray = cam_ray_at(cam, (float)tx, (float)ty, ed_view_width(ed), ed_view_height(ed));
    float hit = ed_pick_ray_plane(&ray, tip, f);
    assert_true(hit > 0.0f);
    Vec3 target = vec3_add(ray.origin, vec3_scale(ray.dir, hit));
    Vec3 now = ed_ik_tip(rig, ed_attack_pose(ed));
    printf("test_editor_ui: the tip moved %.1f cm and ends %.2f mm from its target\n",
           (double)vec3_distance(now, tip) * 100.0, (double)vec3_distance(now, target) * 1000.0);
    assert_true(vec3_distance(now, tip) > 0.05f);
    assert_true(vec3_distance(now, target) < 0.002f);
    Err e;
    if (pose_check(rig, ed_attack_pose(ed), "after IK", NULL, &e))
        fail_msg("%s", e.msg);
    assert_memory_equal(&ed_attack_pose(ed)->deg[ARM_HAND], &before_ik.deg[ARM_HAND], sizeof(Vec3));
    assert_string_equal(ed_undo_next_undo(ed_attack_history(ed)), "drag the blade tip");
    assert_same_attack(ed_attack(ed), &keys_before_ik);

    /* Undo takes the drag back; redo makes it again; undo once more. */
    ArmPose after_ik = *ed_attack_pose(ed);
    drive_key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
    assert_memory_equal(ed_attack_pose(ed), &before_ik, sizeof before_ik);
    drive_key(GLFW_KEY_Z, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT);
    assert_memory_equal(ed_attack_pose(ed), &after_ik, sizeof after_ik);
    drive_key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
    assert_memory_equal(ed_attack_pose(ed), &before_ik, sizeof before_ik);

    /* Rename, and save to a file through the File panel. */
    drive_type_into_field("Name##name", "Test Cleave");
    assert_string_equal(ed_attack(ed)->name, "Test Cleave");
    char path[512];
    test_tmp_path(path, sizeof path, "editor_ui.json");
    remove(path);
    drive_type_into_field("File##path", path);
    assert_string_equal(ed_path_field(ed), path);
    drive_click_widget("Save##file");
    Attack want = {"Test Cleave", INTERP_NLERP, want_start, want_end};
    Attack on_disk;
    if (attack_load_file(rig, path, &on_disk, &e))
        fail_msg("the saved file: %s", e.msg);
    assert_same_attack(&on_disk, &want);
    assert_same_attack(ed_attack(ed), &want);
    assert_false(ed_dirty(ed));

    /* Save to the server, shared; the verdict names the new id. */
    drive_click_widget("Save to server##server");
    wait_server();
    if (!(ed_attack_server_id(ed) > 0))
        fail_msg("not saved to the server: %s", ed_message(ed));
    assert_non_null(strstr(ed_message(ed), "server: saved #"));
    const ProtoListEntry *le = ed_server_find(ed_server(ed), ed_attack_server_id(ed));
    assert_non_null(le);
    assert_true(ed_server_is_mine(ed_server(ed), le));
    assert_int_equal(le->shared, 1);
    int64_t id = ed_attack_server_id(ed);

    /* Into the chain, and the chain into the loadout. */
    drive_click_widget("Add this attack##chain");

    assert_int_equal(ed_chain(ed)->count, 1);
    assert_int_equal(ed_chain(ed)->link[0].server_id, id);
    drive_click_widget("Save loadout##chain");
    assert_false(ed_message_is_error(ed));

    /* What the server holds, asked by a client of its own. */
    ClNet net;
    if (cl_connect(&net, t.h.server, "test_editor_ui", 0, &e) ||
        cl_account(&net, "tester", NULL, &e))
        fail_msg("%s", e.msg);
    ProtoAttackInfo info;
    if (cl_attack_get(&net, id, &info, &e))
        fail_msg("%s", e.msg);
    assert_same_attack(&info.attack, &want);
    assert_string_equal(info.owner, "tester");
    assert_int_equal(info.shared, 1);
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    if (cl_loadout_get(&net, ids, &n, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(n, 1);
    assert_int_equal(ids[0], id);
    cl_close(&net);

    /* The server goes away while editing: the save says so, the editor goes
     * offline and keeps working on files. */
    harness_kill(&t.h);
    drive_key(GLFW_KEY_S, GLFW_MOD_SHIFT); /* the start key back on the arm */
    drive_type_into_slider("Z [-45, 160]##upper_arm.z", "30");
    drive_key(GLFW_KEY_S, 0);
    assert_float_near(ed_attack(ed)->start.deg[ARM_UPPER].z, 30.0, 0.0);
    drive_click_widget("Save to server##server");
    wait_server();
    assert_false(ed_server_online(ed_server(ed)));
    assert_true(ed_message_is_error(ed));
    assert_non_null(strstr(ed_server_status(ed_server(ed)), "offline"));
    assert_non_null(strstr(ed_server_status(ed_server(ed)), "working on files"));
    assert_non_null(strstr(ed_window_title(ed), "offline"));
    drive_click_widget("Save##file");
    if (attack_load_file(rig, path, &on_disk, &e))
        fail_msg("the file saved offline: %s", e.msg);
    assert_same_attack(&on_disk, ed_attack(ed));
    assert_float_near(on_disk.start.deg[ARM_UPPER].z, 30.0, 0.0);

    /* Back again: Connect, and the attack saved before is there. */
    if (harness_restart(&t.h, NULL))
        fail_msg("fightd did not restart");
    drive_click_widget("Connect##server");
    assert_true(ed_server_online(ed_server(ed)));
    wait_server();
    assert_non_null(ed_server_find(ed_server(ed), id));

    /* Play: the whole move at game speed (here one frame is one tick), then
     * slowed to a quarter. Space starts it; a key press and release take two
     * frames, which count. */
    ed_update(ed);
    int startup = ed_attack_stats(ed)->startup_ticks, active = ed_attack_stats(ed)->active_ticks;
    int recovery = ed_attack_stats(ed)->recovery_ticks;
    /* Half-way through the window in time: the swing's s there as the fight
     * runs it (it accelerates, so less than 0.5), give or take a tick. */
    ArmRot from, to;
    pose_to_rot(&ed_attack(ed)->start, &from);
    pose_to_rot(&ed_attack(ed)->end, &to);
    SwingProfile profile;
    swing_profile(ed_rig(ed), &from, &to, ed_attack(ed)->interp, SWING_STRIKE,
                  RULES_ACTIVE_MIN_TICKS, RULES_ACTIVE_MAX_TICKS, &profile);
    const int sub = RULES_SWING_SUBSTEPS, half = active / 2;
    double s_mid = swing_s(&profile, half * sub);
    double tick = swing_s(&profile, (half + 1) * sub) - swing_s(&profile, (half - 1) * sub);
    drive_key(GLFW_KEY_SPACE, 0);
    assert_true(ed_play_running(ed));
    drive_frames(startup + active / 2 - 2);
    assert_int_equal(ed_play_phase(ed), ED_PHASE_ACTIVE);
    assert_float_near(ed_play_blend(ed), s_mid, tick + 1e-3);
    drive_frames(active - active / 2 + recovery / 2);
    assert_int_equal(ed_play_phase(ed), ED_PHASE_RECOVERY);
    drive_key(GLFW_KEY_SPACE, 0);
    assert_false(ed_play_running(ed));
    drive_click_widget("Slow##slow");
    assert_true(ed_play_slow(ed));
    drive_key(GLFW_KEY_P, 0); /* back to the pose, so Space starts over */
    assert_int_equal(ed_play_showing(ed), ED_SHOW_POSE);
    drive_key(GLFW_KEY_SPACE, 0);
    drive_frames(4 * (startup + active / 2) - 2);
    assert_int_equal(ed_play_phase(ed), ED_PHASE_ACTIVE);
    assert_float_near(ed_play_blend(ed), s_mid, tick + 1e-3);
    drive_key(GLFW_KEY_SPACE, 0);
    drive_click_widget("Slow##slow");

    /* Quitting with unsaved changes asks first. */
    drive_type_into_field("Name##name", "Test Cleave 2");
    win_set_should_close(&t.app.win, 1);
    drive_frames(2);
    assert_true(ed_quit_asking(ed));
    assert_false(ed_done(ed));
    drive_click_widget("Cancel##quit");
    assert_false(ed_quit_asking(ed));
    drive_click_widget("Save##file");
    win_set_should_close(&t.app.win, 1);
    frame();
    assert_true(ed_done(ed));
    close_editor();
}

/* ---- The interactions beside the main script, each on a fresh editor ---- */

/* A fresh editor with the guide out of the way (F1 closes it without
 * remembering: the first test is the one that dismisses it for good). */
static Ed *open_posing(const char *server)
{
    open_editor(server);
    if (ed_guide_is_open(t.ed))
        drive_key(GLFW_KEY_F1, 0);
    assert_false(ed_guide_is_open(t.ed));
    return t.ed;
}

/* A spot of the 3D view with nothing under it, near the middle, so that a
 * press there turns the selected bone without picking another. */
static void empty_spot(double *x, double *y)
{
    for (double sy = 260.0; sy <= 460.0; sy += 40.0)
        for (double sx = 560.0; sx <= 720.0; sx += 40.0) {
            drive_move(sx, sy);
            if (!ui_wants_mouse() && ed_selection_hover(t.ed) == ED_PICK_NOTHING) {
                *x = sx;
                *y = sy;
                return;
            }
        }
    fail_msg("no empty spot in the middle of the 3D view");
}

/* A drag with button from an empty spot by (dx, dy) pixels, in steps. */
static void drag_by(int button, double dx, double dy)
{
    double x = 0.0, y = 0.0;
    empty_spot(&x, &y);
    drive_button(button, GLFW_PRESS, 0);
    const int steps = 8;
    for (int i = 1; i <= steps; i++)
        drive_move(x + dx * i / steps, y + dy * i / steps);
    drive_button(button, GLFW_RELEASE, 0);
    assert_int_equal(ed_selection_drag(t.ed), ED_DRAG_NONE);
}

/* The "limit" tag beside an angle's slider was drawn in the last frame. */
static int limit_shown(const char *angle)
{
    char label[64];
    float x, y, w, h;
    snprintf(label, sizeof label, "limit##%s", angle);
    return ui_rect(label, &x, &y, &w, &h) == 0;
}

static int limit_held(int bone, int axis)
{
    return ed_at_limit(ed_rig(t.ed), ed_attack_pose(t.ed), bone, axis);
}

/* Keys 1, 2 and 3 (and the keypad's) pick the bones; the right button turns
 * the selected one about Z; a left drag far past a joint limit stops on it,
 * and "limit" shows beside the slider while the angle is held there. */
static void test_pick_turn_and_limits(void **state)
{
    (void)state;
    Ed *ed = open_posing(NULL);
    assert_int_equal(ed_selected_bone(ed), ARM_UPPER);
    drive_key(GLFW_KEY_2, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_LOWER);
    drive_key(GLFW_KEY_3, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_HAND);
    drive_key(GLFW_KEY_1, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_UPPER);
    drive_key(GLFW_KEY_KP_3, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_HAND);
    drive_key(GLFW_KEY_KP_2, 0);
    assert_int_equal(ed_selected_bone(ed), ARM_LOWER);
    assert_false(ed_undo_can_undo(ed_attack_history(ed)));

    /* Right drag: right 40 px is +20 degrees of Z; the 24 px down turn
     * nothing, and no other angle moves. */
    drive_key(GLFW_KEY_1, 0);
    ArmPose want = *ed_attack_pose(ed);
    want.deg[ARM_UPPER].z += 20.0f;
    drag_by(GLFW_MOUSE_BUTTON_RIGHT, 40.0, 24.0);
    for (int b = 0; b < ARM_BONES; b++)
        assert_pose(ed_attack_pose(ed), b, want.deg[b].x, want.deg[b].y, want.deg[b].z);
    assert_string_equal(ed_undo_next_undo(ed_attack_history(ed)), "turn upper_arm");
    /* and back the other way, past nothing */
    want.deg[ARM_UPPER].z -= 15.0f;
    drag_by(GLFW_MOUSE_BUTTON_RIGHT, -30.0, -10.0);
    for (int b = 0; b < ARM_BONES; b++)
        assert_pose(ed_attack_pose(ed), b, want.deg[b].x, want.deg[b].y, want.deg[b].z);

    /* The lower arm (X [0, 150], Y [-90, 90]) from X 100, Y 0: up 200 px
     * would be X 200 and right 200 px Y 100; both stop on their limits. */
    drive_key(GLFW_KEY_2, 0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].x, 100.0, 0.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].y, 0.0, 0.0);
    assert_false(limit_shown("lower_arm.x"));
    drag_by(GLFW_MOUSE_BUTTON_LEFT, 200.0, -200.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].x, 150.0, 0.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].y, 90.0, 0.0);
    assert_true(limit_held(ARM_LOWER, 0));
    assert_true(limit_held(ARM_LOWER, 1));
    assert_true(limit_shown("lower_arm.x"));
    assert_true(limit_shown("lower_arm.y"));
    assert_false(limit_shown("upper_arm.x"));
    Err e;
    if (pose_check(ed_rig(ed), ed_attack_pose(ed), "after the drag", NULL, &e))
        fail_msg("%s", e.msg);
    /* Held, not wound up: 200 px back left is Y -10 (from the limit, not
     * from the 100 the cursor went to), and 400 px down stops X at 0. */
    drag_by(GLFW_MOUSE_BUTTON_LEFT, -200.0, 400.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].x, 0.0, 0.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].y, -10.0, 1e-4);
    assert_true(limit_held(ARM_LOWER, 0));
    assert_false(limit_held(ARM_LOWER, 1));
    assert_true(limit_shown("lower_arm.x"));
    assert_false(limit_shown("lower_arm.y"));
    /* Off the limit, the tag goes. */
    drag_by(GLFW_MOUSE_BUTTON_LEFT, 0.0, -20.0);
    assert_float_near(ed_attack_pose(ed)->deg[ARM_LOWER].x, 10.0, 1e-4);
    assert_false(limit_held(ARM_LOWER, 0));
    assert_false(limit_shown("lower_arm.x"));
    /* The elbow has no Z: a right drag says so and changes nothing, and
     * leaves nothing to undo. */
    ArmPose before = *ed_attack_pose(ed);
    char undo_before[ED_UNDO_WHAT_MAX];
    snprintf(undo_before, sizeof undo_before, "%s", ed_undo_next_undo(ed_attack_history(ed)));
    drag_by(GLFW_MOUSE_BUTTON_RIGHT, 60.0, 0.0);
    assert_int_equal(ed_selected_bone(ed), ARM_LOWER);
    assert_memory_equal(ed_attack_pose(ed), &before, sizeof before);
    assert_string_equal(ed_undo_next_undo(ed_attack_history(ed)), undo_before);
    assert_non_null(
        strstr(ed_message(ed), "lower_arm does not turn about Z (the rig allows 0 to 0)"));
    close_editor();
}

/* The preview at blend s against common's double-precision reference
 * SLERP of the two keys, bone by bone. */
static void assert_shown_is_slerp(const Attack *a, float s)
{
    for (int k = 0; k < ARM_BONES; k++) {
        Quat qa = quat_from_euler_deg(a->start.deg[k]), qb = quat_from_euler_deg(a->end.deg[k]);
        double da[4] = {qa.x, qa.y, qa.z, qa.w}, db[4] = {qb.x, qb.y, qb.z, qb.w}, ref[4];
        quat_slerp_ref(da, db, (double)s, ref);
        Quat got = ed_play_shown(t.ed)->q[k];
        assert_float_near(got.x, ref[0], 1e-5);
        assert_float_near(got.y, ref[1], 1e-5);
        assert_float_near(got.z, ref[2], 1e-5);
        assert_float_near(got.w, ref[3], 1e-5);
    }
}

/* The blend slider (typed into) and Left/Right show the swing at that
 * blend: the arm as shown is the SLERP of the keys there. */
static void test_blend_preview(void **state)
{
    (void)state;
    Ed *ed = open_posing(NULL);
    const Attack *a = ed_attack(ed);
    assert_int_equal(a->interp, INTERP_SLERP);
    assert_int_equal(ed_play_showing(ed), ED_SHOW_POSE);
    ArmRot start;
    pose_to_rot(&a->start, &start);
    assert_memory_equal(ed_play_shown(ed), &start, sizeof start);

    drive_type_into_slider("Blend##blend", "0.3");
    assert_int_equal(ed_play_showing(ed), ED_SHOW_PREVIEW);
    assert_float_near(ed_play_blend(ed), 0.3, 1e-6);
    assert_true(memcmp(ed_play_shown(ed), &start, sizeof start) != 0);
    assert_shown_is_slerp(a, ed_play_blend(ed));
    drive_key(GLFW_KEY_RIGHT, 0);
    assert_float_near(ed_play_blend(ed), 0.35, 1e-6);
    assert_shown_is_slerp(a, ed_play_blend(ed));
    drive_key(GLFW_KEY_LEFT, GLFW_MOD_SHIFT);
    assert_float_near(ed_play_blend(ed), 0.34, 1e-6);
    assert_shown_is_slerp(a, ed_play_blend(ed));
    drive_type_into_slider("Blend##blend", "1");
    assert_float_near(ed_play_blend(ed), 1.0, 0.0);
    assert_shown_is_slerp(a, 1.0f);
    drive_key(GLFW_KEY_RIGHT, 0); /* held at the end key */
    assert_float_near(ed_play_blend(ed), 1.0, 0.0);
    /* Nothing of this is an edit. */
    assert_false(ed_undo_can_undo(ed_attack_history(ed)));
    assert_false(ed_dirty(ed));
    close_editor();
}

/* Loop on: play runs past the end, starts over and goes on; Loop off (the
 * checkbox, then L): it stops at the end and stays there. */
static void test_loop(void **state)
{
    (void)state;
    Ed *ed = open_posing(NULL);
    assert_true(ed_play_looping(ed));
    drive_click_widget("Loop (L)##loop");
    assert_false(ed_play_looping(ed));
    drive_key(GLFW_KEY_L, 0);
    assert_true(ed_play_looping(ed));
    float length = ed_swing_move_s(ed_attack_stats(ed));
    /* one pass at 60 frames a second, with the pause between passes */
    int pass = (int)((length + ED_LOOP_PAUSE_S) * 60.0f) + 1;
    assert_true(pass > 10);

    drive_key(GLFW_KEY_SPACE, 0);
    assert_true(ed_play_running(ed));
    int wraps = 0, again = 0;
    float last = ed_play_time_s(ed);
    for (int i = 0; i < 3 * pass && again < 10; i++) {
        drive_frames(1);
        assert_true(ed_play_running(ed));
        if (ed_play_time_s(ed) < last) {
            wraps++;
            assert_true(ed_play_time_s(ed) < 0.1f);
        } else if (wraps) {
            again++; /* going on after the wrap */
        }
        last = ed_play_time_s(ed);
    }
    assert_int_equal(wraps, 1);
    assert_int_equal(again, 10);
    assert_int_equal(ed_play_phase(ed), ED_PHASE_STARTUP);

    drive_key(GLFW_KEY_L, 0);
    assert_false(ed_play_looping(ed));
    assert_true(ed_play_running(ed));
    last = ed_play_time_s(ed);
    int stopped_at = -1;
    for (int i = 0; i < 2 * pass && stopped_at < 0; i++) {
        drive_frames(1);
        assert_true(ed_play_time_s(ed) >= last); /* no wrap */
        last = ed_play_time_s(ed);
        if (!ed_play_running(ed))
            stopped_at = i;
    }
    assert_true(stopped_at >= 0);
    assert_float_near(ed_play_time_s(ed), length, 0.0);
    assert_int_equal(ed_play_phase(ed), ED_PHASE_DONE);
    drive_frames(pass);
    assert_false(ed_play_running(ed));
    assert_float_near(ed_play_time_s(ed), length, 0.0);
    close_editor();
}

/* Open in the File panel reads the file named in File: after asking, since
 * the attack has unsaved changes; a file that is not there changes nothing
 * and says why. */
static void test_open_from_the_file_panel(void **state)
{
    (void)state;
    Ed *ed = open_posing(NULL);
    char path[512];
    test_tmp_path(path, sizeof path, "editor_open.json");
    test_write_file(path,
                    "{\n  \"format\": \"fight-attack/1\",\n  \"name\": \"Opened Lunge\",\n"
                    "  \"interp\": \"nlerp\",\n"
                    "  \"start\": { \"upper_arm\": [30, 20, 10], \"lower_arm\": [40, 5, 0], "
                    "\"hand\": [10, -5, 3] },\n"
                    "  \"end\": { \"upper_arm\": [95.5, -12, 40], \"lower_arm\": [15, -30, 0], "
                    "\"hand\": [-60, 12, -8] }\n}\n");
    Attack want = {"Opened Lunge",
                   INTERP_NLERP,
                   {{{30, 20, 10}, {40, 5, 0}, {10, -5, 3}}},
                   {{{95.5f, -12, 40}, {15, -30, 0}, {-60, 12, -8}}}};

    /* Unsaved changes: a start key with an angle held at its limit. */
    drive_type_into_slider("X [-60, 180]##upper_arm.x", "200");
    assert_true(limit_shown("upper_arm.x"));
    drive_key(GLFW_KEY_S, 0);
    assert_true(ed_dirty(ed));
    Attack changed = *ed_attack(ed);

    char missing[600];
    snprintf(missing, sizeof missing, "%s.missing", path);
    remove(missing);
    drive_type_into_field("File##path", missing);
    drive_click_widget("Open##file");
    assert_int_equal(ed_open_waiting(ed), ED_OPEN_FILE);
    assert_same_attack(ed_attack(ed), &changed);
    drive_click_widget("Drop them and open##open");
    assert_int_equal(ed_open_waiting(ed), ED_OPEN_NONE);
    assert_true(ed_message_is_error(ed));
    assert_non_null(strstr(ed_message(ed), missing));
    assert_same_attack(ed_attack(ed), &changed);

    drive_type_into_field("File##path", path);
    drive_click_widget("Open##file");
    assert_int_equal(ed_open_waiting(ed), ED_OPEN_FILE);
    assert_same_attack(ed_attack(ed), &changed); /* it asks first */
    drive_click_widget("Drop them and open##open");
    assert_same_attack(ed_attack(ed), &want);
    assert_memory_equal(ed_attack_pose(ed), &want.start, sizeof want.start);
    assert_string_equal(ed_attack_path(ed), path);
    assert_false(ed_dirty(ed));
    assert_false(ed_message_is_error(ed));
    assert_non_null(strstr(ed_message(ed), "opened"));
    assert_false(limit_shown("upper_arm.x")); /* the old attack's tag went with it */
    assert_false(ed_undo_can_undo(ed_attack_history(ed)));
    Attack on_disk;
    Err e;
    if (attack_load_file(ed_rig(ed), path, &on_disk, &e))
        fail_msg("%s", e.msg);
    assert_same_attack(ed_attack(ed), &on_disk);

    /* Unchanged, Open asks nothing: the same file again is read at once. */
    drive_click_widget("Open##file");
    assert_int_equal(ed_open_waiting(ed), ED_OPEN_NONE);
    assert_same_attack(ed_attack(ed), &want);
    close_editor();
}

/* The server list's row of attack id, clicked; fails when it is not listed. */
static void click_server_row(int64_t id)
{
    const EdServer *sv = ed_server(t.ed);
    const ProtoListEntry *le = ed_server_find(sv, id);
    if (!le)
        fail_msg("attack %lld is not in the editor's server list", (long long)id);
    int i = ed_server_row_of(sv, le);
    char row[128];
    ed_server_row_label(sv, i, row, sizeof row);
    drive_click_widget(row);
    assert_int_equal(ed_server_pick(t.ed), i);
}

static int mine_named(const char *name)
{
    const EdServer *sv = ed_server(t.ed);
    int n = 0;
    for (int i = 0; i < ed_server_mine_count(sv); i++)
        n += strcmp(ed_server_row(sv, i)->name, name) == 0;
    return n;
}

/* The Server panel against a real fightd: load another player's shared
 * attack, save a copy of one's own, the server's refusal of a second copy
 * of the same name (in the message line), and delete (gone from the
 * server); Delete does nothing on another player's attack. */
static void test_server_load_delete_refuse(void **state)
{
    (void)state;
    if (!t.h.pid && harness_restart(&t.h, NULL))
        fail_msg("fightd did not restart");

    /* Another player shares an attack. */
    ClNet rival;
    Err e;
    if (cl_connect(&rival, t.h.server, "test_editor_ui", 0, &e) ||
        cl_account(&rival, "rival", NULL, &e))
        fail_msg("%s", e.msg);
    Attack lunge = {"Rival Lunge",
                    INTERP_SLERP,
                    {{{120, 10, 20}, {90, 0, 0}, {5, 0, 0}}},
                    {{{70, -20, 5}, {20, 10, 0}, {-40, 5, 10}}}};
    int64_t rid = 0;
    AttackStats st;
    if (cl_attack_save(&rival, 0, 1, &lunge, &rid, &st, &e))
        fail_msg("%s", e.msg);

    Ed *ed = open_posing(t.h.server);
    assert_true(ed_server_online(ed_server(ed)));
    /* The verdicts are under test here, not the editor's 3 s deadline
     * (test_author_an_attack loses the server): a loaded machine gets time. */
    ed_server_set_timeout(ed_server(ed), 30000);
    drive_click_widget("Refresh##server");
    wait_server();
    const ProtoListEntry *le = ed_server_find(ed_server(ed), rid);
    assert_non_null(le);
    assert_true(!ed_server_is_mine(ed_server(ed), le));
    assert_string_equal(le->owner, "rival");

    /* Load: the keys are the rival's; saving would make a copy. */
    click_server_row(rid);
    drive_click_widget("Load##server");
    assert_same_attack(ed_attack(ed), &lunge);
    assert_int_equal(ed_attack_server_id(ed), 0);
    assert_false(ed_message_is_error(ed));
    char verdict[160];
    snprintf(verdict, sizeof verdict, "server: loaded #%lld \"Rival Lunge\" by rival (shared)",
             (long long)rid);
    assert_non_null(strstr(ed_message(ed), verdict));

    drive_click_widget("Save to server##server");
    wait_server();
    if (!(ed_attack_server_id(ed) > 0))
        fail_msg("not saved to the server: %s", ed_message(ed));
    int64_t mine = ed_attack_server_id(ed);
    assert_true(mine != rid);
    assert_non_null(strstr(ed_message(ed), "server: saved #"));
    if (mine_named("Rival Lunge") != 1)
        fail_msg("%d of the player's listed attacks are \"Rival Lunge\" (%s; %s)",
                 mine_named("Rival Lunge"), ed_server_status(ed_server(ed)), ed_message(ed));

    /* "as new" with the same name: the server refuses, and the editor shows
     * its words; still online, still the attack it was. */
    drive_click_widget("as new##server");
    wait_server();
    assert_true(ed_message_is_error(ed));
    char refusal[160];
    snprintf(refusal, sizeof refusal,
             "you already have an attack named \"Rival Lunge\" (attack %lld)", (long long)mine);
    if (!strstr(ed_message(ed), refusal))
        fail_msg("the message line: %s", ed_message(ed));
    assert_non_null(strstr(ed_message(ed), "server: "));
    assert_true(ed_server_online(ed_server(ed)));
    assert_int_equal(ed_attack_server_id(ed), mine);
    drive_click_widget("Refresh##server");
    wait_server();
    assert_int_equal(mine_named("Rival Lunge"), 1);

    /* Delete is for one's own attacks: on the rival's row it does nothing. */
    click_server_row(rid);
    char before[ED_MESSAGE_MAX];
    snprintf(before, sizeof before, "%s", ed_message(ed));
    drive_click_widget("Delete##server");
    wait_server();
    assert_string_equal(ed_message(ed), before);
    assert_non_null(ed_server_find(ed_server(ed), rid));

    /* Delete one's own: the verdict, and it is gone from the server. */
    click_server_row(mine);
    drive_click_widget("Delete##server");
    wait_server();
    if (ed_message_is_error(ed))
        fail_msg("not deleted: %s (online %d, pick %d of %d mine)", ed_message(ed),
                 ed_server_online(ed_server(ed)), ed_server_pick(ed),
                 ed_server_mine_count(ed_server(ed)));
    snprintf(verdict, sizeof verdict, "server: deleted #%lld", (long long)mine);
    assert_string_equal(ed_message(ed), verdict);
    assert_null(ed_server_find(ed_server(ed), mine));
    assert_int_equal(ed_attack_server_id(ed), 0);
    assert_int_equal(ed_server_pick(ed), -1);
    ProtoAttackInfo info;
    assert_int_equal(cl_attack_get(&rival, mine, &info, &e), ERR_NOTFOUND);
    ProtoAttackListOk page;
    int64_t after = 0;
    do {
        if (cl_attack_list(&rival, PROTO_LIST_SHARED, after, PROTO_LIST_MAX, &page, &e))
            fail_msg("%s", e.msg);
        for (int i = 0; i < page.count; i++)
            assert_true((int64_t)page.entry[i].attack_id != mine);
        after = (int64_t)page.next_after;
    } while (after > 0);
    if (cl_attack_get(&rival, rid, &info, &e))
        fail_msg("the rival's attack: %s", e.msg);
    cl_close(&rival);
    close_editor();
}

/* ---- Against a fake server that holds its answers ---- */

static FakeServer fake;
static atomic_int fake_hold;    /* 1: a save is held until fake_release */
static atomic_int fake_release; /* the held save may be answered now */
static atomic_int fake_stuck;   /* 1: the attack list's cursor never moves */
static atomic_int fake_saved;   /* the id the held save was answered with, once it was */
static ProtoMsg fake_held;

static int fake_on_request(FakeServer *fs, const ProtoMsg *req, void *ctx)
{
    (void)ctx;
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    if (req->type == PROTO_LOADOUT_GET) {
        m->type = PROTO_LOADOUT; /* empty: nothing for the chain to fetch */
        fake_reply(fs, req, m);
        return 1;
    }
    if (req->type == PROTO_ATTACK_SAVE && atomic_load(&fake_hold)) {
        fake_held = *req;
        atomic_store(&fake_hold, 2);
        return 1;
    }
    if (req->type == PROTO_ATTACK_LIST && (atomic_load(&fake_stuck) || atomic_load(&fake_saved))) {
        m->type = PROTO_ATTACK_LIST_OK;
        ProtoListEntry *en = &m->u.list_ok.entry[0];
        m->u.list_ok.count = req->u.list.which == PROTO_LIST_MINE ? 1 : 0;
        en->attack_id = 77;
        snprintf(en->name, sizeof en->name, "%s", fake_held.u.save.attack.name);
        snprintf(en->owner, sizeof en->owner, "tester");
        en->shared = 1;
        en->stats.contact_zone = en->stats.contact_tick = -1;
        if (atomic_load(&fake_stuck))
            m->u.list_ok.next_after = 77; /* the page after 77 starts after 77 again */
        fake_reply(fs, req, m);
        return 1;
    }
    return 0;
}

static void fake_on_tick(FakeServer *fs, double now, void *ctx)
{
    (void)now;
    (void)ctx;
    if (atomic_load(&fake_hold) != 2 || !atomic_load(&fake_release))
        return;
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    m->type = PROTO_ATTACK_SAVED;
    m->u.saved.attack_id = 77;
    m->u.saved.shared = 1;
    attack_stats(&t.app.rig, &fake_held.u.save.attack, NULL, &m->u.saved.stats);
    fake_reply(fs, &fake_held, m);
    atomic_store(&fake_saved, 77);
    atomic_store(&fake_hold, 0);
}

#define CALLS_DEADLINE_S 240

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "FAIL: test_server_calls_do_not_wait: no end within the deadline: "
                              "the editor waits inside a frame\n";
    if (write(1, msg, sizeof msg - 1) < 0)
        _exit(2);
    _exit(1);
}

/* A save whose answer the server holds: the editor keeps drawing frames,
 * shows the call in flight and holds its buttons; the verdict comes when
 * the answer does. Then a list whose cursor never moves: refused, said, and
 * the editor goes on. */
static void test_server_calls_do_not_wait(void **state)
{
    (void)state;
    /* An editor that waited inside a frame would never come back to the
     * checks below: the alarm fails the test instead of hanging the suite. */
    signal(SIGALRM, on_alarm);
    alarm(CALLS_DEADLINE_S);
    fake_start(&fake, fake_on_request, fake_on_tick, NULL);
    Ed *ed = open_posing(fake.server);
    assert_true(ed_server_online(ed_server(ed)));
    ed_server_set_timeout(ed_server(ed), 30000);
    atomic_store(&fake_hold, 1);
    drive_click_widget("Save to server##server");
    /* The click's frame is back; the save is out and unanswered. */
    assert_int_equal(ed_server_call(ed_server(ed)), ED_CALL_SAVE);
    assert_true(ed_server_online(ed_server(ed)));
    double until = fake_now() + WAIT_SERVER_S;
    while (atomic_load(&fake_hold) != 2 && fake_now() < until)
        frame();
    assert_int_equal(atomic_load(&fake_hold), 2);
    long before = frames_drawn;
    drive_frames(30);
    assert_int_equal(frames_drawn - before, 30);
    assert_int_equal(ed_server_call(ed_server(ed)), ED_CALL_SAVE); /* still held: still in flight */
    char doing[160];
    assert_non_null(ed_server_doing(ed_server(ed), doing, sizeof doing));
    assert_non_null(strstr(doing, "saving \""));
    assert_int_equal(ed_attack_server_id(ed), 0);
    /* A second call waits for the first. */
    Err e;
    assert_int_equal(ed_server_refresh(ed_server(ed), &e), ERR_STATE);

    atomic_store(&fake_release, 1);
    wait_server();
    assert_false(ed_message_is_error(ed));
    assert_non_null(strstr(ed_message(ed), "server: saved #77"));
    assert_int_equal(ed_attack_server_id(ed), 77);
    assert_non_null(ed_server_find(ed_server(ed), 77)); /* the list fetched after it */

    /* A list that does not move on. */
    atomic_store(&fake_stuck, 1);
    drive_click_widget("Refresh##server");
    wait_server();
    assert_true(ed_message_is_error(ed));
    if (!strstr(ed_message(ed), "did not move"))
        fail_msg("the message line: %s", ed_message(ed));
    assert_true(ed_server_online(ed_server(ed)));
    assert_true(atomic_load(&fake.requests[PROTO_ATTACK_LIST]) < 10);
    close_editor();
    fake_stop(&fake);
    alarm(0);
}

/* A server that is down from the start: the editor opens offline, says so,
 * and saves files. */
static void test_server_down(void **state)
{
    (void)state;
    char down[64];
    snprintf(down, sizeof down, "127.0.0.1:%d", t.h.port);
    harness_stop(&t.h);
    open_editor(down);
    Ed *ed = t.ed;
    assert_false(ed_server_online(ed_server(ed)));
    assert_non_null(strstr(ed_server_status(ed_server(ed)), "offline"));
    assert_non_null(strstr(ed_server_status(ed_server(ed)), "working on files"));
    assert_true(ed_message_is_error(ed));
    double x, y;
    drive_widget_centre("Connect##server", &x, &y);
    char path[512];
    test_tmp_path(path, sizeof path, "editor_offline.json");
    remove(path);
    Err e;
    if (ed_save_file(ed, path, &e))
        fail_msg("%s", e.msg);
    Attack a;
    if (attack_load_file(ed_rig(ed), path, &a, &e))
        fail_msg("%s", e.msg);
    assert_same_attack(&a, ed_attack(ed));
    /* the guide stays away: it was dismissed in the first test */
    assert_false(ed_guide_is_open(ed));
    close_editor();
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_author_an_attack),
        cmocka_unit_test(test_pick_turn_and_limits),
        cmocka_unit_test(test_blend_preview),
        cmocka_unit_test(test_loop),
        cmocka_unit_test(test_open_from_the_file_panel),
        cmocka_unit_test(test_server_load_delete_refuse),
        cmocka_unit_test(test_server_calls_do_not_wait),
        cmocka_unit_test(test_server_down),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
