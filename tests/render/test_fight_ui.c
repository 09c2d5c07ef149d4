/* test_fight_ui: fight mode and replay mode driven as a player drives them.
 * Synthetic key and mouse events go through win_push (the path GLFW's
 * callbacks take) into a hidden window, one frame of 1/60 s at a time, so
 * that every frame is one tick of the practice match.
 *
 *  - A whole practice match against the stock aggressive bot, played by a
 *    scripted player who looks at what the room shows (stepping in with W,
 *    guarding with Space, attacking with the mouse, linking with K when the
 *    chain indicator says a link is open): every input byte the simulation
 *    got is the one the keys made, the outcome is the same inputs re-simulated
 *    headless with the same bot; every frame the HUD's text as drawn says
 *    what the state shown holds (hud_check.h), the clock counts down, a round
 *    won fills a pip, the chain counter shows a link, F opens the frame data
 *    panel and its last hit is the health lost; and the end screen saves a
 *    replay that verifies; then a rematch, the pause menu (the clock stops),
 *    the window losing the keyboard (nothing stays held, the match pauses),
 *    and quit.
 *  - The editor's "Fight a bot" button and F5: the editor's attack, or its
 *    chain, is the player's loadout; "Back to the editor" returns to it as it
 *    was.
 *  - keys.conf: a rebound key attacks, the old one does nothing, a bad line is
 *    named with its file and line and its action keeps its default.
 *  - Replay mode on the committed replay: keys step, jump and play at the
 *    speeds they say, the scrub bar lands on a whole tick, and every tick it
 *    lands on has the state hash of a headless re-simulation; the overlay and
 *    the cameras; a changed replay is shown as diverged.
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "sim/botmatch.h"
#include "app/cl_app.h"
#include "app/cl_room.h"
#include "fight/fm_rules.h"
#include "hud_check.h"
#include "sim/input.h"
#include "base/mem.h"
#include "render/r_target.h"
#include "render_util.h"
#include "ui/ui.h"
#include "ui_drive.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <sys/stat.h>

#define REPLAY FIGHT_TEST_DATA_DIR "/replays/aggressive_counter_7.replay"

typedef struct T {
    ClApp app;
    RTarget target;
    ClRoom room;
    Ed *ed;
    char config[512];
} T;

static T t;

static void frame(void)
{
    win_poll(&t.app.win);
    r_target_bind(&t.target);
    cl_room_frame(&t.room, 1.0f / 60.0f);
}

static void press(int code, int down)
{
    if (code >= FM_MOUSE)
        drive_push((WinEvent){.type = WIN_EV_BUTTON,
                              .key = code - FM_MOUSE,
                              .action = down ? GLFW_PRESS : GLFW_RELEASE});
    else
        drive_key_event(code, down ? GLFW_PRESS : GLFW_RELEASE, 0);
}

static void write_keys(const char *text)
{
    char dir[600], path[700];
    snprintf(dir, sizeof dir, "%s/fight", t.config);
    mkdir(dir, 0700);
    snprintf(path, sizeof path, "%s/keys.conf", dir);
    if (text)
        test_write_file(path, text);
    else
        remove(path);
}

static int setup(void **state)
{
    (void)state;
    test_tmp_path(t.config, sizeof t.config, "fight_ui_config");
    mkdir(t.config, 0700);
    setenv("XDG_CONFIG_HOME", t.config, 1);
    write_keys(NULL);
    Err e;
    ClAppDesc d = {.title = "test_fight_ui", .width = 1024, .height = 576, .hidden = 1};
    if (cl_app_open(&t.app, &d, &e) ||
        r_target_init(&t.target, t.app.win.fb_width, t.app.win.fb_height, &e)) {
        fprintf(stderr, "test_fight_ui: %s\n", e.msg);
        return -1;
    }
    drive_init(&t.app.win, frame);
    cl_room_init(&t.room, &t.app, NULL);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    cl_room_close(&t.room);
    if (t.ed) {
        ed_shutdown(t.ed);
        mem_free(t.ed);
    }
    r_target_free(&t.target);
    cl_app_close(&t.app);
    return 0;
}

static void open_practice(const char *bot, MatchOptions o)
{
    ClPractice p;
    memset(&p, 0, sizeof p);
    p.bot = bot;
    p.options = o;
    Err e;
    cl_room_init(&t.room, &t.app, t.ed);
    if (cl_room_practice(&t.room, &p, &e))
        fail_msg("%s", e.msg);
    assert_non_null(t.room.fm);
    assert_non_null(fm_room_local(t.room.fm));
}

/* ---- A whole match ---- */

static void test_a_whole_match(void **state)
{
    (void)state;
    /* Two rounds to win, 10 s each: a round is won, and the HUD says so. */
    MatchOptions o = {2, 10 * RULES_TICK_HZ, 0, 11};
    open_practice("aggressive", o);
    Fm *fm = t.room.fm;
    FmLocal *m = fm_room_local(fm);
    const MatchSetup *setup = &m->setup;
    static uint8_t sent[MATCH_MAX_TICKS];
    static int health_at[MATCH_MAX_TICKS + 1][MATCH_FIGHTERS];
    HudTally ty;
    memset(&ty, 0, sizeof ty);
    hud_keep();
    int hits_checked = 0;
    unsigned hit_last = 0;
    int w_down = 0, space_down = 0, links_pressed = 0, linked = 0, attacks = 0;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        health_at[m->st.tick][f] = m->st.fighter[f].health;
    for (int n = 0; m->st.phase != MATCH_OVER; n++) {
        assert_true(n < 6000);
        if (n == 30) {
            /* F: the frame data panel, as training has it. */
            press(GLFW_KEY_F, 1);
            press(GLFW_KEY_F, 0);
        }
        /* The player sees what the room shows. */
        const MatchState *st = &fm_room_shown(fm)->state;
        const Fighter *me = &st->fighter[0], *bot = &st->fighter[1];
        FmChainOption opt[MATCH_LOADOUT_MAX];
        fm_chain_options(setup, st, 0, opt);
        int free_to_act = me->state == FIGHTER_IDLE || me->state == FIGHTER_GUARD;
        int want_w = match_distance_mm(st) > 1350 && free_to_act;
        int want_guard =
            free_to_act && (bot->state == FIGHTER_STARTUP || bot->state == FIGHTER_ACTIVE);
        int tap = 0;
        uint8_t slot = 0;
        if (opt[1].kind == FM_CHAIN_NOW && me->chain == 0 && me->queued_slot < 0) {
            tap = GLFW_KEY_K; /* the indicator says the slash links now */
            slot = INPUT_SLOT2;
            links_pressed++;
        } else if (!want_guard && !want_w && me->state == FIGHTER_IDLE && n % 12 == 0) {
            tap = FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT;
            slot = INPUT_SLOT1;
        }
        if (want_w != w_down)
            press(GLFW_KEY_W, w_down = want_w);
        if (want_guard != space_down)
            press(GLFW_KEY_SPACE, space_down = want_guard);
        if (tap) {
            /* Down and up between two frames: a tap still presses. */
            press(tap, 1);
            press(tap, 0);
        }
        uint8_t byte =
            (uint8_t)((w_down ? INPUT_FORWARD : 0) | (space_down ? INPUT_GUARD : 0) | slot);
        uint32_t tick = m->st.tick;
        sent[tick] = byte;
        frame();
        if (getenv("FIGHT_UI_DEBUG") && tap == GLFW_KEY_K)
            fprintf(stderr, "tick %u K: shown %s %d/%d chain %d q %d; now %s %d/%d chain %d q %d\n",
                    (unsigned)tick, match_state_name(me->state), me->state_tick, me->state_ticks,
                    me->chain, me->queued_slot, match_state_name(m->st.fighter[0].state),
                    m->st.fighter[0].state_tick, m->st.fighter[0].state_ticks,
                    m->st.fighter[0].chain, m->st.fighter[0].queued_slot);
        assert_int_equal(m->st.tick, tick + 1); /* one tick a frame */
        linked |= m->st.fighter[0].chain > 0;
        attacks = m->st.fighter[0].attacks;
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            health_at[m->st.tick][f] = m->st.fighter[f].health;
        HudSeen seen;
        hud_tally(&ty, fm, &seen);
        assert_false(seen.online); /* a practice match: "offline" in the corner */
        if (seen.hit_kind == MATCH_EV_HIT && seen.hit_tick != hit_last) {
            /* The last hit as the panel says it: the health the state lost then. */
            int hurt = 1 - seen.hit_by, t_hit = (int)seen.hit_tick;
            assert_true(t_hit > 0 && t_hit <= (int)m->st.tick);
            int lost = health_at[t_hit - 1][hurt] - health_at[t_hit][hurt];
            if (!(lost == seen.hit_damage || (health_at[t_hit][hurt] == 0 && lost > 0)))
                fail_msg("the panel says %d damage at tick %u; fighter %d lost %d then",
                         seen.hit_damage, seen.hit_tick, hurt, lost);
            hit_last = seen.hit_tick;
            hits_checked++;
        }
    }
    printf("the match: %u ticks, winner %d, %d attacks, %d links pressed\n", (unsigned)m->st.tick,
           m->st.winner, attacks, links_pressed);
    assert_true(attacks > 3);
    assert_true(links_pressed > 0);
    assert_true(linked);
    /* What the HUD showed: the clock went down a second at a time and never
     * up within a round, a round won filled a pip while the match went on,
     * the chain counter showed a link, F opened the frame data panel, and
     * its last hit was the health lost. */
    hud_tally_print(&ty);
    printf("the HUD's last hit held to the health lost %d times\n", hits_checked);
    assert_true(ty.clock_down >= 3);
    assert_int_equal(ty.clock_up, 0);
    assert_true(ty.pips_in_play > 0);
    assert_true(ty.chain_seen > 0);
    assert_int_equal(ty.frames_shut, 30);
    assert_true(ty.frames_open > 0);
    assert_true(hits_checked > 0);

    /* The simulation got the keys' bytes... */
    static uint8_t blob[REPLAY_MAX_BYTES];
    static Replay r;
    size_t len;
    Err e;
    if (fm_local_replay_blob(m, blob, sizeof blob, &len, &e) || replay_decode(blob, len, &r, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(r.ticks, m->st.tick);
    for (uint32_t k = 0; k < r.ticks; k++)
        if (r.input[k][0] != sent[k])
            fail_msg("tick %u: the room gave %02x, the keys made %02x", (unsigned)k, r.input[k][0],
                     sent[k]);
    /* ... and the same inputs re-simulated headless end the same. */
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    test_stock_loadout(&rig, &lo[0], 0);
    test_stock_loadout(&rig, &lo[1], 0);
    static MatchSetup again;
    if (match_setup(&again, &rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    static ScriptProgram aggressive;
    test_load_bot("aggressive", &aggressive);
    ScriptBot bot;
    script_bot_init(&bot, &aggressive, botmatch_seed(o.seed, 1));
    MatchState st;
    match_start(&again, &st);
    for (uint32_t k = 0; k < r.ticks; k++) {
        uint8_t in[2] = {sent[k], script_bot_tick(&aggressive, &bot, &again, &st, 1)};
        match_step(&again, &st, in, NULL);
    }
    assert_int_equal(st.phase, MATCH_OVER);
    assert_true(match_hash(&st) == match_hash(&m->st));
    assert_int_equal(st.winner, m->st.winner);

    /* The end screen: save the replay, and it verifies. */
    drive_frames(2);
    char path[512];
    test_tmp_path(path, sizeof path, "fight_ui_practice.replay");
    remove(path);
    drive_type_into_field("##replay_path##end", path);
    drive_click_widget("Save replay##end");
    RpReplay *rp = mem_calloc(1, sizeof *rp);
    assert_non_null(rp);
    if (rp_open_file(rp, &rig, path, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(rp->check, RP_VERIFIED);
    assert_true(rp->result.hash == match_hash(&m->st));
    rp_close(rp);
    mem_free(rp);
    assert_non_null(strstr(fm_room_message(fm), "saved the replay"));

    /* Rematch: from the start, another seed. */
    drive_click_widget("Rematch##end");
    assert_int_equal(m->st.phase, MATCH_FIGHT);
    assert_true(m->st.tick < 5);
    assert_int_equal(m->rematches, 1);
    /* Esc pauses: the clock stops, and goes on with Resume. */
    drive_frames(10);
    drive_key(GLFW_KEY_ESCAPE, 0);
    assert_true(fm_room_menu_open(fm));
    uint32_t at = m->st.tick;
    drive_frames(20);
    assert_int_equal(m->st.tick, at);
    drive_click_widget("Resume##menu");
    assert_false(fm_room_menu_open(fm));
    drive_frames(5);
    assert_true(m->st.tick > at);
    /* The window loses the keyboard while W is held: nothing stays held, and
     * the match waits in its menu. */
    press(GLFW_KEY_W, 1);
    drive_frames(1);
    assert_true(fm_input_byte(fm_room_input(fm)) & INPUT_FORWARD);
    drive_push((WinEvent){.type = WIN_EV_FOCUS, .action = 0});
    drive_frames(1);
    assert_int_equal(fm_input_byte(fm_room_input(fm)), 0);
    assert_true(fm_room_menu_open(fm));
    drive_push((WinEvent){.type = WIN_EV_FOCUS, .action = 1});
    drive_click_widget("Resume##menu");
    assert_false(fm_room_menu_open(fm));
    /* Quit from the menu ends the room (there is no editor behind it). */
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Quit##menu");
    assert_true(cl_room_done(&t.room));
    assert_null(t.room.fm);
}

/* ---- From the editor and back ---- */

static void test_from_the_editor(void **state)
{
    (void)state;
    t.ed = mem_calloc(1, sizeof *t.ed);
    assert_non_null(t.ed);
    EdArgs args = {NULL, NULL, "tester"};
    Err e;
    if (ed_init(t.ed, &t.app.rig, &args, &e))
        fail_msg("%s", e.msg);
    ed_guide_show(t.ed, 0);
    cl_room_init(&t.room, &t.app, t.ed);
    drive_frames(2);
    Attack before = *ed_attack(t.ed);

    /* The loadout is empty: the attack being edited alone. */
    drive_click_widget("Fight a bot (F5)##fight");
    Fm *fm = t.room.fm;
    assert_non_null(fm);
    assert_true(fm_room_desc(fm)->from_editor);
    assert_int_equal(fm_room_local(fm)->setup.loadout_count[0], 1);
    assert_string_equal(fm_room_local(fm)->setup.attack[0][0].attack.name, before.name);
    assert_non_null(strstr(fm_room_message(fm), "the attack being edited alone"));
    assert_string_equal(fm_room_source(fm)->name[1], "bot: counter");
    drive_frames(30);
    assert_true(fm_room_local(fm)->st.tick >= 30);
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);
    assert_false(cl_room_done(&t.room));
    drive_frames(2);
    assert_memory_equal(ed_attack(t.ed), &before, sizeof before);

    /* With a chain of two and another bot, by F5. */
    drive_click_widget("Add this attack##chain");
    drive_click_widget("Add this attack##chain");
    assert_int_equal(ed_chain(t.ed)->count, 2);
    ed_fight_choose_bot(t.ed, 0); /* the first stock bot: aggressive */
    drive_key(GLFW_KEY_F5, 0);
    fm = t.room.fm;
    assert_non_null(fm);
    assert_int_equal(fm_room_local(fm)->setup.loadout_count[0], 2);
    assert_string_equal(fm_room_source(fm)->name[1], "bot: aggressive");
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);
    ed_shutdown(t.ed);
    mem_free(t.ed);
    t.ed = NULL;
}

/* ---- keys.conf ---- */

static void test_the_key_file(void **state)
{
    (void)state;
    write_keys("attack1 q\nguard nothing\n");
    MatchOptions o = {1, 20 * RULES_TICK_HZ, 0, 2};
    open_practice("defensive", o);
    Fm *fm = t.room.fm;
    FmLocal *m = fm_room_local(fm);
    assert_int_equal(fm_room_keys(fm)->error_count, 1);
    assert_non_null(
        strstr(fm_room_message(fm), "keys.conf:2: guard: \"nothing\" is not a key name"));
    drive_frames(3);
    /* J was slot 1's: now nothing. */
    press(GLFW_KEY_J, 1);
    press(GLFW_KEY_J, 0);
    drive_frames(3);
    assert_int_equal(m->st.fighter[0].attacks, 0);
    /* Q is. The room's probe times it: the tick of the frame that read it
     * is drawn one frame later (the room draws one tick behind). */
    assert_int_equal(fm_room_latency(fm)->count, 0);
    press(GLFW_KEY_Q, 1);
    press(GLFW_KEY_Q, 0);
    drive_frames(2);
    assert_int_equal(m->st.fighter[0].attacks, 1);
    assert_int_equal(m->st.fighter[0].slot, 0);
    assert_int_equal(fm_room_latency(fm)->count, 1);
    assert_float_near(fm_room_latency(fm)->last_ms, 1000.0 / 60.0, 0.01);
    /* The guard kept its default, Space. */
    while (m->st.fighter[0].state != FIGHTER_IDLE)
        drive_frames(1);
    press(GLFW_KEY_SPACE, 1);
    drive_frames(2);
    assert_int_equal(m->st.fighter[0].state, FIGHTER_GUARD);
    press(GLFW_KEY_SPACE, 0);
    write_keys(NULL);
    cl_room_close(&t.room);
}

/* ---- Replay mode ---- */

static uint64_t hash_at[MATCH_MAX_TICKS + 1];

static void expect_tick(const RpReplay *rp, uint32_t tick)
{
    if (rp_tick(rp) != tick)
        fail_msg("at tick %u, expected %u", (unsigned)rp_tick(rp), (unsigned)tick);
    assert_true(match_hash(&rp->cur) == hash_at[tick]);
}

static void test_replay_mode(void **state)
{
    (void)state;
    uint32_t ticks = test_replay_hashes(REPLAY, hash_at);
    cl_room_init(&t.room, &t.app, NULL);
    FmDesc d;
    memset(&d, 0, sizeof d);
    Err e;
    if (cl_room_replay(&t.room, REPLAY, &d, &e))
        fail_msg("%s", e.msg);
    Fm *fm = t.room.fm;
    RpReplay *rp = fm_room_replay(fm);
    assert_non_null(rp);
    assert_int_equal(rp->check, RP_VERIFIED);
    assert_int_equal(rp->ticks, ticks);
    drive_frames(2);
    expect_tick(rp, 0);
    /* Right steps a frame, Shift+Right a second, Left back a frame. */
    for (int i = 0; i < 10; i++)
        drive_key(GLFW_KEY_RIGHT, 0);
    expect_tick(rp, 10);
    drive_key(GLFW_KEY_RIGHT, GLFW_MOD_SHIFT);
    expect_tick(rp, 70);
    drive_key(GLFW_KEY_LEFT, 0);
    expect_tick(rp, 69);
    drive_key(GLFW_KEY_END, 0);
    expect_tick(rp, ticks);
    drive_key(GLFW_KEY_HOME, 0);
    expect_tick(rp, 0);
    /* Space plays, a tick a frame from the frame that read it (a key takes
     * three frames here: before it, down, up). */
    drive_key(GLFW_KEY_SPACE, 0);
    assert_true(rp->playing);
    expect_tick(rp, 2);
    drive_frames(28);
    expect_tick(rp, 30);
    drive_key(GLFW_KEY_SPACE, 0);
    assert_false(rp->playing);
    expect_tick(rp, 31);
    /* Up twice: 4x, four ticks a frame. */
    drive_key(GLFW_KEY_UP, 0);
    drive_key(GLFW_KEY_UP, 0);
    assert_float_near(rp_speed_factor(rp->speed), 4.0, 0.0);
    drive_key(GLFW_KEY_SPACE, 0);
    expect_tick(rp, 39);
    drive_key(GLFW_KEY_SPACE, 0);
    expect_tick(rp, 43);
    /* Down: back to 2x. */
    drive_key(GLFW_KEY_DOWN, 0);
    assert_float_near(rp_speed_factor(rp->speed), 2.0, 0.0);
    /* The scrub bar, a quarter of the way: a whole tick, the right state. */
    float x, y, w, h;
    if (ui_rect("##scrub", &x, &y, &w, &h))
        fail_msg("no scrub bar");
    drive_click_at(x + 0.25f * w, y + 0.5f * h, 0);
    uint32_t at = rp_tick(rp);
    assert_true(rp->pos == (double)at);
    assert_true(at > ticks / 5 && at < ticks * 3 / 10);
    expect_tick(rp, at);
    drive_key(GLFW_KEY_RIGHT, 0);
    expect_tick(rp, at + 1);
    /* The buttons do what the keys do. */
    drive_click_widget("<##replay");
    expect_tick(rp, at);
    drive_click_widget(">|##replay");
    expect_tick(rp, ticks);
    drive_click_widget("|<##replay");
    expect_tick(rp, 0);
    /* H: the overlay's lines and the blade's swept area; C: the cameras. */
    rp_seek(rp, 216.0);
    assert_false(fm_room_hitboxes(fm));
    drive_key(GLFW_KEY_H, 0);
    assert_true(fm_room_hitboxes(fm));
    assert_true(fm_room_scene(fm)->line_count > 0);
    assert_true(fm_room_scene(fm)->quad_count > 0); /* fighter 0's rising cut is active at 216 */
    assert_true(fm_camera(fm)->eye.z > 0.0f); /* fighter 0's eyes, at +z */
    drive_key(GLFW_KEY_C, 0);
    assert_int_equal(fm_room_camera_view(fm), FM_CAM_OTHER);
    assert_true(fm_camera(fm)->eye.z < 0.0f);
    drive_key(GLFW_KEY_C, 0);
    assert_int_equal(fm_room_camera_view(fm), FM_CAM_SIDE);
    expect_tick(rp, 216);
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Quit##menu");
    assert_true(cl_room_done(&t.room));

    /* A replay changed at tick 287 opens, and says where it diverged. */
    char *text;
    size_t len;
    text = test_file_text(REPLAY, &len);
    static Replay r;
    if (replay_decode((const uint8_t *)text, len, &r, &e))
        fail_msg("%s", e.msg);
    mem_free(text);
    r.input[287][0] ^= INPUT_SLOT1;
    static uint8_t blob[REPLAY_MAX_BYTES];
    if (replay_encode(&r, blob, sizeof blob, &len, &e))
        fail_msg("%s", e.msg);
    char path[512];
    test_tmp_path(path, sizeof path, "fight_ui_diverged.replay");
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(blob, 1, len, f), len);
    fclose(f);
    cl_room_init(&t.room, &t.app, NULL);
    if (cl_room_replay(&t.room, path, &d, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(fm_room_replay(t.room.fm)->check, RP_DIVERGED);
    assert_non_null(
        strstr(fm_room_replay(t.room.fm)->check_msg, "the checkpoint at tick 300 differs"));
    drive_frames(2);
    cl_room_close(&t.room);
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_whole_match),
        cmocka_unit_test(test_from_the_editor),
        cmocka_unit_test(test_the_key_file),
        cmocka_unit_test(test_replay_mode),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
