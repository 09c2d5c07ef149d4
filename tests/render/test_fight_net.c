/* test_fight_net: fight mode on a real fightd (harness.c), the client driven
 * as a player drives it: synthetic keys through win_push into a hidden
 * window, a frame at a time, at the display's pace (the server's clock is
 * real time).
 *
 *  - A whole match against the server's aggressive bot with 30 ms +- 10 ms
 *    added each way and 5% of the datagrams lost (the client library's
 *    test-only impairment): the match ends on the end screen with the
 *    server's result and match id; the stored replay verifies and holds the
 *    inputs the keys made (but for the ticks the server says it had to
 *    repeat); the player's fighter as predicted is the server's at that tick
 *    in most frames, more often than the newest snapshot's would be, and
 *    corrections happened, and once the match is over its own state is the
 *    server's end (the fighter, the hash, the winner); the HUD's text, with
 *    the frame data panel open, says what the state shown holds every frame,
 *    ping and loss among it (the loss above 0); the rematch queues again and
 *    a new match starts; quitting concedes it (the server stores a forfeit).
 *  - Replay mode on a match fetched from the server: an idle player against
 *    the chain-heavy bot (no random draws, so its pictures are the same every
 *    run): every tick
 *    scrubbed to has the hash of a headless re-simulation of the fetched
 *    blob, and tick 150 from the side matches its golden image.
 *  - The editor's Matches window (F7): a live match (another player, standing
 *    still, against the server's aggressive bot) listed and watched to its
 *    end, both fighters from the
 *    snapshots, ending on the hash the player's own session got, with no
 *    rematch for a spectator; the same match under Recent, replayed in
 *    replay mode, verified, its last tick on the final hash; Mine lists only
 *    the player's stored matches.
 *  - The commands on a server, from the outside: fight replay --list mine
 *    (a line a match, the player's forfeits among them), fight watch --list
 *    and fight watch with nothing live, fight replay --server MATCH_ID
 *    fetched and verified into a screenshot, a match that is not there, and
 *    the usage errors of fight fight --server and fight watch.
 *  - The editor online: "Fight a server bot" plays a server match with the
 *    editor's chain as the loadout (the attacks it saved there), the HUD
 *    shows the link; "Back to the editor" concedes; a server killed during a
 *    match is said plainly ("connection lost") and the editor goes offline.
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "app/cl_app.h"
#include "app/cl_online.h"
#include "app/cl_room.h"
#include "fight/fm_rules.h"
#include "harness.h"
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
#include <time.h>

#define RT_TOLERANCE 8
#define RT_BUDGET_PER_MILLE 4

typedef struct T {
    ClApp app;
    RTarget target;
    ClRoom room;
    Ed *ed;
    Harness h;
    Rig rig;
    double next_frame_s;
    ClNet *other; /* another player's connection, kept alive by every frame */
} T;

static T t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A frame of 1/60 s, no sooner than the display would draw it. */
static void frame(void)
{
    double wait = t.next_frame_s - now_s();
    if (wait > 0.0 && wait < 1.0) {
        struct timespec ts = {0, (long)(wait * 1e9)};
        nanosleep(&ts, NULL);
    }
    double n = now_s();
    t.next_frame_s = (t.next_frame_s > n - 0.05 ? t.next_frame_s : n) + 1.0 / 60.0;
    win_poll(&t.app.win);
    if (t.other) {
        /* The other player stands still, and says so every frame (a player
         * who sends nothing forfeits). */
        cl_poll(t.other, 0, NULL);
        const ClMatch *cm = cl_match(t.other);
        uint32_t due = cl_match_next_tick(t.other);
        Err e;
        if (cm->phase == CL_MATCH_LIVE && cm->side < MATCH_FIGHTERS && due >= cm->input_next &&
            cl_match_input(t.other, due, 0, &e))
            fail_msg("the other player's input: %s", e.msg);
    }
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

static int setup(void **state)
{
    (void)state;
    harness_private_config("fight_net");
    char db[512];
    Err e;
    if (harness_start(&t.h, harness_db_path(db, sizeof db, "fight_net.db"), NULL))
        return -1;
    ClAppDesc d = {.title = "test_fight_net", .width = 1280, .height = 720, .hidden = 1};
    if (cl_app_open(&t.app, &d, &e) ||
        r_target_init(&t.target, t.app.win.fb_width, t.app.win.fb_height, &e)) {
        fprintf(stderr, "test_fight_net: %s\n", e.msg);
        return -1;
    }
    test_load_rig(&t.rig);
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
    harness_stop(&t.h);
    return 0;
}

/* A connection logged in as name with the stock loadout on the server. */
static ClNet *player(const char *name)
{
    Err e;
    ClNet *c = cl_online_connect(t.h.server, name, &e);
    if (!c)
        fail_msg("%s", e.msg);
    int gave = 0;
    if (fm_net_ensure_loadout(c, &t.rig, &gave, &e))
        fail_msg("%s", e.msg);
    return c;
}

/* training: the frame data panel open from the start (fight --training). */
static FmNet *open_match(ClNet *c, const char *bot, int seconds, int training)
{
    FmNetDesc d;
    memset(&d, 0, sizeof d);
    d.net = c;
    d.own_net = 1;
    d.queue.mode = PROTO_QUEUE_BOT;
    snprintf(d.queue.bot, sizeof d.queue.bot, "%s", bot);
    d.queue.rounds_to_win = 1;
    d.queue.round_seconds = (uint8_t)seconds;
    FmDesc fd;
    memset(&fd, 0, sizeof fd);
    fd.training = training;
    Err e;
    cl_room_init(&t.room, &t.app, t.ed);
    if (cl_room_net(&t.room, &d, &fd, &e))
        fail_msg("%s", e.msg);
    assert_non_null(t.room.fm);
    assert_non_null(fm_room_net(t.room.fm));
    return fm_room_net(t.room.fm);
}

/* Frames until the match has started (fails after 5 s). */
static void until_live(FmNet *m)
{
    double end = now_s() + 5.0;
    while (m->state == FM_NET_WAITING) {
        assert_true(now_s() < end);
        frame();
    }
    assert_int_equal(m->state, FM_NET_LIVE);
}

/* The stored match's replay, fetched on its own connection and decoded. */
static size_t fetch(int64_t id, uint8_t *blob, Replay *r)
{
    Err e;
    ClNet *c = cl_online_connect(t.h.server, "fetcher", &e);
    if (!c)
        fail_msg("%s", e.msg);
    size_t len = 0;
    if (cl_replay_fetch(c, id, blob, REPLAY_MAX_BYTES, &len, &e) ||
        replay_decode(blob, len, r, &e))
        fail_msg("match %lld: %s", (long long)id, e.msg);
    cl_online_free(c);
    return len;
}

/* The fighter f at every tick of replay r, re-simulated headless. */
static uint32_t truth(const Replay *r, int f, Fighter *out, uint64_t *hash)
{
    static MatchSetup s;
    Err e;
    if (match_setup(&s, &t.rig, r->loadout, &r->options, &e))
        fail_msg("%s", e.msg);
    MatchState st;
    match_start(&s, &st);
    for (uint32_t k = 0; k <= r->ticks; k++) {
        if (out)
            out[k] = st.fighter[f];
        if (hash)
            hash[k] = match_hash(&st);
        if (k < r->ticks)
            match_step(&s, &st, r->input[k], NULL);
    }
    return r->ticks;
}

/* ---- A whole match under latency and loss ---- */

static uint8_t sent[MATCH_MAX_TICKS];
static Fighter predicted[MATCH_MAX_TICKS + 1], newest[MATCH_MAX_TICKS + 1],
    real[MATCH_MAX_TICKS + 1];
static uint8_t seen[MATCH_MAX_TICKS + 1];
static uint8_t blob[REPLAY_MAX_BYTES];
static Replay replay;

static void test_whole_match_impaired(void **state)
{
    (void)state;
    ClNet *c = player("alice");
    ClImpair imp = {.loss_pct = 5, .latency_ms = 30, .jitter_ms = 10, .seed = 7};
    cl_impair(c, &imp);
    FmNet *m = open_match(c, "aggressive", 12, 1);
    Fm *fm = t.room.fm;
    assert_non_null(strstr(m->src.status, "aggressive")); /* "starting a match against..." */
    until_live(m);
    int me = m->src.me;
    assert_true(me == 0 || me == 1);
    assert_string_equal(m->src.status, "");
    uint32_t recorded = 0;
    int w_down = 0, space_down = 0, attacks = 0, frames = 0;
    /* The HUD, every frame held to what it was drawn from (hud_check). */
    hud_keep();
    HudTally ty;
    memset(&ty, 0, sizeof ty);
    HudSeen hud;
    double end = now_s() + 40.0;
    while (m->state == FM_NET_LIVE) {
        assert_true(now_s() < end);
        const MatchState *st = &fm_room_shown(fm)->state;
        const Fighter *mine = &st->fighter[me], *bot = &st->fighter[1 - me];
        int free_to_act = mine->state == FIGHTER_IDLE || mine->state == FIGHTER_GUARD;
        /* Close in; guard the bot's swings; swing into every opening (the
         * bot idle or recovering), from guard too. The aggressive bot is
         * seldom open, so an opening is taken on the frame it is seen. */
        int want_w = match_distance_mm(st) > 1350 && free_to_act;
        int want_guard =
            free_to_act && (bot->state == FIGHTER_STARTUP || bot->state == FIGHTER_ACTIVE);
        int want_swing = free_to_act && !want_w && !want_guard;
        if (want_w != w_down)
            press(GLFW_KEY_W, w_down = want_w);
        if (want_guard != space_down)
            press(GLFW_KEY_SPACE, space_down = want_guard);
        if (want_swing) {
            press(FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, 1);
            press(FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, 0);
        }
        frame();
        frames++;
        hud_tally(&ty, fm, &hud);
        /* What the session sent, tick by tick. */
        const ClMatch *cm = cl_match(c);
        for (; recorded < cm->input_next && recorded < MATCH_MAX_TICKS; recorded++)
            sent[recorded] = cm->input[recorded % CL_INPUT_RING];
        if (m->state == FM_NET_LIVE && m->predict.head.tick <= MATCH_MAX_TICKS) {
            uint32_t h = m->predict.head.tick;
            predicted[h] = m->predict.head.fighter[me];
            newest[h] = m->last.fighter[me];
            seen[h] = 1;
        }
        attacks = fm_room_shown(fm)->state.fighter[me].attacks;
    }
    assert_int_equal(m->state, FM_NET_OVER);
    const ProtoMatchEnd *pe = &m->end;
    printf("match %s: %u ticks, %s; %d frames, %d attacks, %u corrections, %ld snapshots lost "
           "of %ld, %u repeated, %u late, lead %d\n",
           m->src.match_id, (unsigned)pe->ticks, pe->text, frames, attacks,
           (unsigned)m->predict.corrections, c->line_in.dropped, cl_match(c)->snapshots,
           (unsigned)pe->repeated[me], (unsigned)pe->late[me], m->lead);
    /* The keys made attacks (the bot may KO a slow client in 3 s: three
     * to five attacks under the sanitizers with both processors busy). */
    assert_true(attacks >= 1);
    assert_int_equal(pe->result.outcome, PROTO_OUTCOME_FINISHED);
    assert_true(pe->stored);
    /* The HUD during the match: the clock went down and never up within a
     * round, ping and loss were shown, the loss above 0 (5% of the
     * snapshots are dropped), the frame data panel open throughout
     * (training). */
    hud_tally_print(&ty);
    assert_int_equal(ty.frames, frames);
    assert_true(ty.clock_down >= 1 && ty.clock_down >= (int)pe->ticks / RULES_TICK_HZ - 2);
    assert_int_equal(ty.clock_up, 0);
    assert_true(ty.ping_shown > frames / 2);
    assert_true(ty.loss_shown > 0);
    assert_int_equal(ty.frames_open, frames);
    /* The client shows the server's result. */
    drive_frames(2);
    assert_int_equal(fm_room_shown(fm)->state.phase, MATCH_OVER);
    assert_int_equal(fm_room_shown(fm)->state.winner, pe->result.winner);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        assert_int_equal(fm_room_shown(fm)->state.fighter[f].rounds_won, pe->result.rounds_won[f]);
    /* ... and so does the HUD: no clock, the winner's round filled. */
    hud_check(fm, &hud);
    assert_int_equal(hud.clock, -1);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        assert_int_equal(hud.rounds_won[f], pe->result.rounds_won[f]);
    assert_int_equal(hud.rounds_won[0] + hud.rounds_won[1], pe->result.winner >= 0 ? 1 : 0);
    char id[32];
    snprintf(id, sizeof id, "%llu", (unsigned long long)pe->match_id);
    assert_string_equal(m->src.match_id, id);
    FmLink link;
    m->src.ops->link(&m->src, &link);
    assert_true(link.online);
    double x, y;
    drive_widget_centre("Rematch##end", &x, &y);

    /* The stored replay verifies and holds the keys' inputs. */
    fetch((int64_t)pe->match_id, blob, &replay);
    ReplayCheck check;
    Err e;
    if (replay_verify(&replay, &t.rig, &check, &e))
        fail_msg("%s", e.msg);
    assert_true(replay.final_hash == pe->final_hash);
    assert_int_equal(replay.winner, pe->result.winner);
    assert_int_equal(replay.ticks, pe->ticks);
    uint32_t differ = 0;
    for (uint32_t k = 0; k < replay.ticks; k++)
        differ += k < recorded && replay.input[k][me] != sent[k];
    printf("inputs: %u of %u ticks differ from what the keys made\n", (unsigned)differ,
           (unsigned)replay.ticks);
    assert_true(differ <= pe->repeated[me]);

    /* The prediction against the server's own states. */
    truth(&replay, me, real, NULL);
    int frames_seen = 0, right = 0, naive_right = 0;
    for (uint32_t k = 1; k <= replay.ticks; k++) {
        if (!seen[k])
            continue;
        frames_seen++;
        right += memcmp(&predicted[k], &real[k], sizeof real[k]) == 0;
        naive_right += memcmp(&newest[k], &real[k], sizeof real[k]) == 0;
    }
    printf("prediction: %d of %d ticks as the server had them (the newest snapshot: %d)\n", right,
           frames_seen, naive_right);
    /* Ticks compared: at least half the frames drawn (two frames may fall
     * in one tick), and a second's worth. Not half the match's ticks: a
     * slow machine under the sanitizers once drew 103 frames in 220. */
    assert_true(frames_seen * 2 >= frames && frames_seen >= RULES_TICK_HZ);
    assert_true(right * 10 >= frames_seen * 7);
    assert_true(right > naive_right);
    assert_true(m->predict.corrections > 0);
    /* Once the last snapshot is in (a finished match's comes reliably,
     * before match_end), the prediction's own state is the server's end:
     * the player's fighter as the server had it, the same hash, and the
     * outcome it reached is the server's. */
    const MatchState *ended = &m->predict.head;
    assert_int_equal(ended->tick, replay.ticks);
    assert_memory_equal(&ended->fighter[me], &real[replay.ticks], sizeof real[0]);
    assert_true(match_hash(ended) == pe->final_hash);
    assert_int_equal(ended->phase, MATCH_OVER);
    assert_int_equal(ended->winner, replay.winner);
    assert_int_equal(ended->winner, pe->result.winner);

    /* Rematch: queued again, a new match. */
    drive_click_widget("Rematch##end");
    until_live(m);
    assert_int_equal(m->matches, 2);
    assert_string_not_equal(m->src.match_id, id);
    char second[FM_MATCH_ID_MAX];
    snprintf(second, sizeof second, "%s", m->src.match_id);
    drive_frames(30);
    /* Quitting concedes: the server stores a forfeit for the bot. */
    drive_key(GLFW_KEY_ESCAPE, 0);
    assert_true(fm_room_menu_open(fm));
    drive_click_widget("Quit##menu");
    assert_true(cl_room_done(&t.room));
    ClNet *a = cl_online_connect(t.h.server, "alice", &e);
    assert_non_null(a);
    static ProtoMatchListOk list;
    double until = now_s() + 5.0;
    int found = 0;
    while (!found && now_s() < until) {
        if (cl_match_list(a, PROTO_MATCHES_MINE, 0, 10, &list, &e))
            fail_msg("%s", e.msg);
        for (int i = 0; i < list.count; i++)
            if (list.entry[i].match_id == strtoull(second, NULL, 10) && !list.entry[i].live) {
                found = 1;
                assert_int_equal(list.entry[i].result.outcome, PROTO_OUTCOME_FORFEIT);
                assert_int_equal(list.entry[i].result.winner, 1 - me);
            }
        if (!found)
            cl_poll(a, 100, NULL);
    }
    assert_true(found);
    cl_online_free(a);
}

/* ---- Replay mode on a match from the server ---- */

static uint64_t hash_at[MATCH_MAX_TICKS + 1];

static void test_replay_from_server(void **state)
{
    (void)state;
    /* An idle player against the chain-heavy bot, whose script draws no
     * random numbers: the same fight every run whatever seed the server
     * picks (the seed changes the hashes, not the fighters). */
    FmNet *m = open_match(player("idle"), "chain_heavy", 10, 0);
    until_live(m);
    double end = now_s() + 30.0;
    while (m->state == FM_NET_LIVE) {
        assert_true(now_s() < end);
        frame();
    }
    assert_int_equal(m->state, FM_NET_OVER);
    int64_t id = (int64_t)m->end.match_id;
    uint64_t final_hash = m->end.final_hash;
    assert_true(m->end.stored);
    cl_room_close(&t.room);

    size_t len = fetch(id, blob, &replay);
    uint32_t ticks = truth(&replay, 0, NULL, hash_at);
    assert_true(hash_at[ticks] == final_hash);
    assert_true(ticks > 150);
    FmDesc d;
    memset(&d, 0, sizeof d);
    d.no_hud = 1;
    d.camera = FM_CAM_SIDE;
    cl_room_init(&t.room, &t.app, NULL);
    Err e;
    if (cl_room_replay_blob(&t.room, blob, len, "match", &d, &e))
        fail_msg("%s", e.msg);
    RpReplay *rp = fm_room_replay(t.room.fm);
    assert_non_null(rp);
    assert_int_equal(rp->check, RP_VERIFIED);
    assert_int_equal(rp->ticks, ticks);
    rp_play(rp, 0);
    const uint32_t at[] = {0, 1, 37, 150, ticks / 2, ticks - 1, ticks};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        rp_seek(rp, (double)at[i]);
        drive_frames(1);
        assert_int_equal(rp_tick(rp), at[i]);
        assert_true(match_hash(&rp->cur) == hash_at[at[i]]);
    }
    /* Tick 150 from the side, against its golden image. */
    rp_seek(rp, 150.0);
    drive_frames(2);
    size_t bytes = (size_t)t.target.width * (size_t)t.target.height * 4;
    uint8_t *rgba = mem_alloc(bytes);
    assert_non_null(rgba);
    char actual[512], diff[512], golden[512];
    test_tmp_path(actual, sizeof actual, "fight_net_replay_150.png");
    test_tmp_path(diff, sizeof diff, "fight_net_replay_150_diff.png");
    snprintf(golden, sizeof golden, "%s/server_replay_150_side.png", FIGHT_GOLDEN_DIR);
    int update = getenv("FIGHT_GOLDEN_UPDATE") != NULL;
    if (r_target_read(&t.target, rgba, &e) ||
        r_png_write(update ? golden : actual, rgba, t.target.width, t.target.height, &e))
        fail_msg("%s", e.msg);
    mem_free(rgba);
    if (update) {
        printf("test_fight_net: wrote %s\n", golden);
    } else {
        RtCompare cmp;
        long budget = (long)t.target.width * t.target.height * RT_BUDGET_PER_MILLE / 1000;
        if (rt_compare_png(actual, golden, RT_TOLERANCE, budget, diff, &cmp))
            fail_msg("tick 150 differs from %s: %ld pixels over %d levels (budget %ld); see %s",
                     golden, cmp.over, RT_TOLERANCE, budget, diff);
    }
    cl_room_close(&t.room);
}

/* ---- The editor online ---- */

static void ed_frame_only(void)
{
    frame();
}

/* Frames until the editor's server call (the list, a save: they do not
 * wait, ed_server.h) is back. */
static void editor_server_idle(void)
{
    double end = now_s() + 60.0;
    while (ed_server_call(ed_server(t.ed))) {
        if (now_s() > end)
            fail_msg("the editor's server call %d is still in flight",
                     ed_server_call(ed_server(t.ed)));
        frame();
    }
}

/* The editor, online as name. */
static void open_editor(const char *name)
{
    EdArgs args = {NULL, t.h.server, name};
    Err e;
    t.ed = mem_calloc(1, sizeof *t.ed);
    assert_non_null(t.ed);
    if (ed_init(t.ed, &t.rig, &args, &e))
        fail_msg("%s", e.msg);
    ed_guide_dismiss(t.ed);
    if (!ed_server_online(ed_server(t.ed)))
        fail_msg("the editor is not online: %s", ed_server_status(ed_server(t.ed)));
    cl_room_init(&t.room, &t.app, t.ed);
    drive_init(&t.app.win, ed_frame_only);
    drive_frames(2);
    editor_server_idle();
}

static void close_editor(void)
{
    cl_room_close(&t.room);
    ed_shutdown(t.ed);
    mem_free(t.ed);
    t.ed = NULL;
}

/* The Matches window's row of match id, or -1. */
static int matches_row(int64_t id)
{
    for (int i = 0; i < ed_matches_shown(t.ed)->count; i++)
        if ((int64_t)ed_matches_shown(t.ed)->entry[i].match_id == id)
            return i;
    return -1;
}

static void click_row(int row)
{
    char label[32];
    snprintf(label, sizeof label, "###mrow%d", row);
    drive_click_widget(label);
    assert_int_equal(ed_matches_picked(t.ed), row);
}

static void test_matches_window(void **state)
{
    (void)state;
    /* A live match to watch: "duelist", standing still, against the
     * server's aggressive bot. */
    ClNet *duel = player("duelist");
    ProtoQueue q;
    memset(&q, 0, sizeof q);
    q.mode = PROTO_QUEUE_BOT;
    snprintf(q.bot, sizeof q.bot, "aggressive");
    q.rounds_to_win = 1;
    q.round_seconds = 6;
    Err e;
    if (!cl_queue(duel, &q, &e))
        fail_msg("%s", e.msg);
    double end = now_s() + 5.0;
    while (cl_match(duel)->phase != CL_MATCH_LIVE) {
        assert_true(now_s() < end);
        cl_poll(duel, 20, NULL);
    }
    t.other = duel;
    int64_t id = (int64_t)cl_match(duel)->start.match_id;

    /* The editor as alice, whose matches the first test stored. F7 opens
     * the live list; its row of the duel, Watch. */
    open_editor("alice");
    drive_key(GLFW_KEY_F7, 0);
    assert_true(ed_matches_is_open(t.ed));
    assert_int_equal(ed_matches_showing(t.ed), PROTO_MATCHES_LIVE);
    int row = matches_row(id);
    if (row < 0)
        fail_msg("live match %lld is not in the list (%d rows)", (long long)id,
                 ed_matches_shown(t.ed)->count);
    assert_true(ed_matches_shown(t.ed)->entry[row].live);
    click_row(row);
    drive_click_widget("Watch##matches");
    Fm *fm = t.room.fm;
    assert_non_null(fm);
    assert_non_null(fm_room_net(fm));
    FmNet *m = fm_room_net(fm);
    assert_true(m->desc.watch == id);
    assert_false(ed_matches_is_open(t.ed));
    until_live(m);
    assert_int_equal(m->src.me, -1);
    assert_string_equal(m->src.name[0], "duelist");
    assert_string_equal(m->src.name[1], "bot:aggressive");
    /* Both fighters come from the server's snapshots, to the end. */
    uint32_t shown_first = fm_room_shown(fm)->state.tick, shown_last = shown_first;
    int went_back = 0;
    end = now_s() + 15.0;
    while (m->state == FM_NET_LIVE) {
        assert_true(now_s() < end);
        frame();
        went_back += fm_room_shown(fm)->state.tick + 1 < shown_last;
        shown_last = fm_room_shown(fm)->state.tick;
    }
    assert_int_equal(m->state, FM_NET_OVER);
    assert_int_equal(went_back, 0);
    assert_true(shown_last > shown_first + 60);
    assert_true((int64_t)m->end.match_id == id);
    assert_int_equal(m->end.result.outcome, PROTO_OUTCOME_FINISHED);
    uint64_t final_hash = m->end.final_hash;
    uint32_t ticks = m->end.ticks;
    /* The duelist's own session ends on the same hash. */
    end = now_s() + 5.0;
    while (cl_match(duel)->phase != CL_MATCH_OVER) {
        assert_true(now_s() < end);
        cl_poll(duel, 20, NULL);
    }
    assert_true(cl_match(duel)->end.final_hash == final_hash);
    drive_frames(2);
    float rx, ry, rw, rh;
    assert_int_equal(ui_rect("Rematch##end", &rx, &ry, &rw, &rh), ERR_NOTFOUND);
    drive_click_widget("Back to the editor##end");
    assert_null(t.room.fm);

    /* Recent: the match just watched, stored; Replay plays it in replay
     * mode, checked against its hash. */
    drive_key(GLFW_KEY_F7, 0);
    assert_true(ed_matches_is_open(t.ed));
    drive_click_widget("Recent##matches");
    assert_int_equal(ed_matches_showing(t.ed), PROTO_MATCHES_RECENT);
    row = matches_row(id);
    assert_true(row >= 0);
    assert_false(ed_matches_shown(t.ed)->entry[row].live);
    click_row(row);
    drive_click_widget("Replay##matches");
    fm = t.room.fm;
    assert_non_null(fm);
    RpReplay *rp = fm_room_replay(fm);
    assert_non_null(rp);
    assert_int_equal(rp->check, RP_VERIFIED);
    assert_int_equal(rp->ticks, ticks);
    rp_seek(rp, (double)ticks);
    drive_frames(1);
    assert_true(match_hash(&rp->cur) == final_hash);
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);

    /* Mine: alice's stored matches, hers every one. */
    drive_key(GLFW_KEY_F7, 0);
    drive_click_widget("Mine##matches");
    assert_int_equal(ed_matches_showing(t.ed), PROTO_MATCHES_MINE);
    assert_true(ed_matches_shown(t.ed)->count >= 2);
    for (int i = 0; i < ed_matches_shown(t.ed)->count; i++) {
        const ProtoMatchInfo *mi = &ed_matches_shown(t.ed)->entry[i];
        assert_false(mi->live);
        assert_true(strcmp(mi->name[0], "alice") == 0 || strcmp(mi->name[1], "alice") == 0);
    }
    assert_int_equal(matches_row(id), -1);
    drive_click_widget("Close##matches");
    assert_false(ed_matches_is_open(t.ed));

    t.other = NULL;
    cl_online_free(duel);
    close_editor();
}

/* ---- The commands on a server ---- */

static char out[65536], err[4096];

static int fight_cmd(const char *args)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s/fight %s", FIGHT_BIN_DIR, args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

static void test_commands_on_a_server(void **state)
{
    (void)state;
    char args[900], line[128], shot[512];
    /* alice's stored matches, a line each, the id first. */
    snprintf(args, sizeof args, "replay --server %s --as alice --list mine", t.h.server);
    if (fight_cmd(args) != 0)
        fail_msg("fight %s: %s", args, err);
    long lines = 0;
    for (const char *p = out; *p; p++)
        lines += *p == '\n';
    assert_true(lines >= 2);
    assert_non_null(strstr(out, "alice"));
    assert_non_null(strstr(out, "(forfeit)"));
    assert_null(strstr(out, "live ("));
    long first_id = strtol(out, NULL, 10);
    assert_true(first_id > 0);
    /* Nothing live now: the list says so, and watch without an id fails. */
    snprintf(args, sizeof args, "watch --list --server %s", t.h.server);
    assert_int_equal(fight_cmd(args), 0);
    snprintf(line, sizeof line, "%s: no live match", t.h.server);
    assert_non_null(strstr(out, line));
    snprintf(args, sizeof args, "watch --server %s --screenshot /dev/null", t.h.server);
    assert_int_equal(fight_cmd(args), 1);
    assert_non_null(strstr(err, "has no live match to watch now"));
    /* A stored match through replay mode, headless: fetched and verified. */
    test_tmp_path(shot, sizeof shot, "server_replay_cli.png");
    snprintf(args, sizeof args, "replay --server %s %ld --screenshot '%s' --frames 2", t.h.server,
             first_id, shot);
    if (fight_cmd(args) != 0)
        fail_msg("fight %s: %s", args, err);
    assert_non_null(strstr(out, "verified"));
    assert_true(test_file_exists(shot));
    /* What is refused, and how. */
    snprintf(args, sizeof args, "replay --server %s 999999 --screenshot '%s'", t.h.server, shot);
    assert_int_equal(fight_cmd(args), 1);
    assert_non_null(strstr(err, "999999"));
    snprintf(args, sizeof args, "fight --server %s --attack x.json", t.h.server);
    assert_int_equal(fight_cmd(args), 2);
    assert_non_null(strstr(err, "--attack is for a practice match"));
    assert_int_equal(fight_cmd("fight --queue"), 2);
    assert_non_null(strstr(err, "--queue needs --server"));
    snprintf(args, sizeof args, "fight --server %s --queue --bot counter", t.h.server);
    assert_int_equal(fight_cmd(args), 2);
    assert_non_null(strstr(err, "not both"));
    assert_int_equal(fight_cmd("watch"), 2);
    assert_non_null(strstr(err, "no server"));
}

/* ---- Lists longer than a page ---- */

static long count_lines(const char *s)
{
    long n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* The ids of the Matches window's page, each below the one before. */
static void page_ids(uint64_t *ids, int *n)
{
    *n = ed_matches_shown(t.ed)->count;
    for (int i = 0; i < *n; i++) {
        ids[i] = ed_matches_shown(t.ed)->entry[i].match_id;
        assert_false(ed_matches_shown(t.ed)->entry[i].live);
        if (i)
            assert_true(ids[i] < ids[i - 1]);
    }
}

/* Every page of the window's list from the one shown on, with Older; the
 * ids of all into ids (falling from page to page), their count returned. */
static int walk_older(uint64_t *ids, int cap)
{
    int n = 0;
    for (;;) {
        int page = ed_matches_page_at(t.ed), k;
        assert_true(n + ed_matches_shown(t.ed)->count <= cap);
        page_ids(ids + n, &k);
        assert_true(k >= 1 && k <= PROTO_MATCH_LIST_MAX);
        if (n)
            assert_true(ids[n] < ids[n - 1]);
        n += k;
        if (!ed_matches_can_page(t.ed, 1)) {
            /* The last page: Older is greyed and does nothing. */
            drive_click_widget("Older >##matches");
            assert_int_equal(ed_matches_page_at(t.ed), page);
            return n;
        }
        assert_int_equal(k, PROTO_MATCH_LIST_MAX);
        drive_click_widget("Older >##matches");
        assert_int_equal(ed_matches_page_at(t.ed), page + 1);
        assert_int_equal(ed_matches_picked(t.ed), -1);
    }
}

static void test_matches_pages(void **state)
{
    (void)state;
    /* More stored matches than a page holds (32): a swarm of 16 bots
     * playing 1-second rounds for 8 s. Whether every one of its matches
     * was played out is the swarm tests' business; here they only fill
     * the list. */
    char cmd[1200];
    snprintf(cmd, sizeof cmd,
             "%s/fight-bot --server %s --as pager swarm --bots 16 --script aggressive "
             "--seconds 8 --round-seconds 1",
             FIGHT_BIN_DIR, t.h.server);
    int rc = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if ((rc != 0 && rc != 1) || !strstr(out, "matches: "))
        fail_msg("%s: exit %d: %s%s", cmd, rc, out, err);
    /* fight-bot and fight list every page. */
    snprintf(cmd, sizeof cmd, "%s/fight-bot --server %s --as pager-1 matches --recent",
             FIGHT_BIN_DIR, t.h.server);
    if (test_run(cmd, NULL, out, sizeof out, err, sizeof err) != 0)
        fail_msg("%s: %s", cmd, err);
    long stored = count_lines(out);
    char args[600];
    snprintf(args, sizeof args, "replay --server %s --as alice --list recent", t.h.server);
    if (fight_cmd(args) != 0)
        fail_msg("fight %s: %s", args, err);
    printf("stored matches: %ld listed by fight-bot, %ld by fight\n", stored, count_lines(out));
    assert_true(stored > PROTO_MATCH_LIST_MAX);
    assert_int_equal(count_lines(out), stored);

    /* The Matches window, Recent: a full first page. */
    open_editor("alice");
    drive_key(GLFW_KEY_F7, 0);
    drive_click_widget("Recent##matches");
    assert_int_equal(ed_matches_showing(t.ed), PROTO_MATCHES_RECENT);
    assert_int_equal(ed_matches_shown(t.ed)->count, PROTO_MATCH_LIST_MAX);
    assert_true(ed_matches_can_page(t.ed, 1));
    assert_false(ed_matches_can_page(t.ed, -1));
    drive_click_widget("< Newer##matches"); /* greyed on the newest page */
    assert_int_equal(ed_matches_page_at(t.ed), 0);
    /* The rows scroll in their region, the buttons below them stay in
     * sight. */
    float bx, by, bw, bh, vx, vy, vw, vh;
    assert_int_equal(ui_rect("Close##matches", &bx, &by, &bw, &bh), 0);
    assert_int_equal(ui_rect_view("Close##matches", &vx, &vy, &vw, &vh), 0);
    assert_true(by >= vy && by + bh <= vy + vh);
    assert_int_equal(ui_rect("###mrow31", &bx, &by, &bw, &bh), 0);
    assert_int_equal(ui_rect_view("###mrow31", &vx, &vy, &vw, &vh), 0);
    assert_true(by > vy + vh); /* out of sight until the wheel brings it */
    click_row(PROTO_MATCH_LIST_MAX - 1);
    /* Older to the last page: every stored match once, newest first. */
    static uint64_t ids[4096];
    int listed = walk_older(ids, 4096);
    assert_int_equal(listed, stored);
    int last_page = ed_matches_page_at(t.ed);
    assert_true(last_page >= 1);
    /* A row of the last page replays. */
    click_row(ed_matches_shown(t.ed)->count - 1);
    drive_click_widget("Replay##matches");
    Fm *fm = t.room.fm;
    assert_non_null(fm);
    assert_non_null(fm_room_replay(fm));
    assert_int_equal(fm_room_replay(fm)->check, RP_VERIFIED);
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);
    /* Reopened, the window starts from the newest again; Older then Newer
     * back to each page shows the same ids. */
    drive_key(GLFW_KEY_F7, 0);
    assert_true(ed_matches_is_open(t.ed));
    assert_int_equal(ed_matches_page_at(t.ed), 0);
    static uint64_t again[4096];
    assert_int_equal(walk_older(again, 4096), listed);
    assert_memory_equal(again, ids, (size_t)listed * sizeof ids[0]);
    for (int page = last_page - 1; page >= 0; page--) {
        drive_click_widget("< Newer##matches");
        assert_int_equal(ed_matches_page_at(t.ed), page);
        int k;
        page_ids(again, &k);
        assert_int_equal(k, PROTO_MATCH_LIST_MAX);
        assert_memory_equal(again, ids + page * PROTO_MATCH_LIST_MAX, (size_t)k * sizeof ids[0]);
    }
    assert_false(ed_matches_can_page(t.ed, -1));
    drive_click_widget("Close##matches");
    close_editor();
}

static void test_from_the_editor(void **state)
{
    (void)state;
    /* The editor's attack saved on the server and put in its chain. */
    open_editor("editor");
    drive_click_widget("Save to server##server");
    editor_server_idle();
    if (!(ed_attack_server_id(t.ed) > 0))
        fail_msg("not saved to the server: %s", ed_message(t.ed));
    drive_click_widget("Add this attack##chain");
    if (ed_chain(t.ed)->count != 1)
        fail_msg("the chain has %d attacks: %s", ed_chain(t.ed)->count, ed_message(t.ed));
    assert_true(ed_chain(t.ed)->link[0].server_id == ed_attack_server_id(t.ed));

    drive_click_widget("Fight a server bot (F6)##fight");
    Fm *fm = t.room.fm;
    assert_non_null(fm);
    assert_non_null(fm_room_net(fm));
    FmNet *m = fm_room_net(fm);
    assert_int_equal(m->desc.queue.mode, PROTO_QUEUE_BOT);
    assert_int_equal(m->desc.queue.loadout.count, 1);
    assert_true((int64_t)m->desc.queue.loadout.attack_id[0] == ed_attack_server_id(t.ed));
    assert_non_null(strstr(fm_room_message(fm), "your chain"));
    until_live(m);
    assert_int_equal(m->setup.loadout_count[m->src.me], 1);
    drive_frames(60);
    FmLink link;
    m->src.ops->link(&m->src, &link);
    assert_true(link.online);
    assert_true(link.ping_ms > 0.0f);
    /* Back to the editor concedes. */
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);
    assert_true(ed_server_online(ed_server(t.ed)));

    /* Again; the server dies during the match. */
    drive_key(GLFW_KEY_F6, 0);
    fm = t.room.fm;
    assert_non_null(fm);
    m = fm_room_net(fm);
    assert_non_null(m);
    until_live(m);
    drive_frames(20);
    harness_kill(&t.h);
    double end = now_s() + CL_PEER_TIMEOUT_MS / 1000.0 + 8.0;
    while (m->state != FM_NET_FAILED) {
        assert_true(now_s() < end);
        frame();
    }
    printf("status: %s\n", m->src.status);
    assert_non_null(strstr(m->src.status, "connection lost"));
    assert_non_null(strstr(m->src.status, "forfeited"));
    assert_true(m->src.status_error);
    drive_frames(2);
    drive_key(GLFW_KEY_ESCAPE, 0);
    drive_click_widget("Back to the editor##menu");
    assert_null(t.room.fm);
    drive_frames(2);
    assert_false(ed_server_online(ed_server(t.ed)));
    assert_non_null(strstr(ed_server_status(ed_server(t.ed)), "offline"));
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole_match_impaired),
        cmocka_unit_test(test_replay_from_server),
        cmocka_unit_test(test_matches_window),
        cmocka_unit_test(test_commands_on_a_server),
        cmocka_unit_test(test_matches_pages),
        cmocka_unit_test(test_from_the_editor),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
