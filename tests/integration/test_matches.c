/* test_matches: matches through the real fightd and the real client library.
 *
 * A match against a server bot played to its end, stored, listed and its
 * replay verified; forfeits (a connection gone, inputs gone silent, a leave)
 * and the server carrying on; 2% loss on the tick channel changing nothing
 * against the same inputs without loss; a stretch of inputs that never
 * arrives stepped with the last input the server had; a spectator seeing the hashes the
 * fighter sees; a private match its players' alone (a third player hears of
 * it what it hears of a match that does not exist); a replay bigger than one
 * message fetched in chunks; fightd
 * replay on what was stored, and on a replay broken on disk. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "sim/botmatch.h"
#include "server/db/db.h"
#include "harness.h"
#include "match_util.h"
#include "base/mem.h"
#include "io/script_file.h"
#include "io/stock.h"

#include <sqlite3.h>
#include <stdio.h>
#include <string.h>

#define ROUND_S 4 /* short matches: best of one round of ROUND_S seconds */

static Harness server;
static char db_path[512];
static Rig rig;
static MuFighter a, b, watcher;
static ScriptProgram counter_bot, random_bot;
static int64_t stored_ids[16];
static int nstored;

static void start_server(void)
{
    /* Every case registers its own players, all from this one address. */
    static const char *const args[] = {"--limit", "forfeit_ms=1500", "--limit", "register_burst=100",
                                       NULL};
    if (harness_start(&server, db_path, args))
        fail_msg("fightd did not start");
}

static int setup(void **state)
{
    (void)state;
    harness_private_config("matches");
    harness_db_path(db_path, sizeof db_path, "matches.db");
    test_load_rig(&rig);
    Err e;
    if (stock_bot_compile("counter", &counter_bot, &e) ||
        stock_bot_compile("random", &random_bot, &e))
        fail_msg("%s", e.msg);
    start_server();
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    harness_stop(&server);
    return 0;
}

static void close_all(void)
{
    cl_close(&a.net);
    cl_close(&b.net);
    cl_close(&watcher.net);
}

/* ---- a match against a server bot ---- */

static void test_bot_match_is_stored_and_replays(void **state)
{
    (void)state;
    mu_player(&a, server.server, NULL, "alice");
    MuScript script = {&random_bot, {0}, &a.net, 0};
    a.input = mu_input_script;
    a.ctx = &script;
    Err e;
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_BOT, "counter", 1, ROUND_S, &e), 0);
    MuFighter *one[1] = {&a};
    assert_int_equal(mu_drive(one, 1, 30000), 0);
    const ProtoMatchEnd *end = &a.end;
    assert_int_equal(end->stored, 1);
    assert_int_equal(end->result.outcome, PROTO_OUTCOME_FINISHED);
    assert_true(end->result.reason == PROTO_END_KO || end->result.reason == PROTO_END_TIME);
    assert_true(end->ticks > 0 && end->ticks <= (uint32_t)(ROUND_S * RULES_TICK_HZ));
    assert_string_equal(a.start.name[0], "alice");
    assert_string_equal(a.start.name[1], "bot:counter");
    assert_int_equal(a.start.side, 0);
    assert_int_equal(a.start.input_delay, 3);
    /* It saw (nearly) every tick, every snapshot checked by the library. */
    assert_int_equal(cl_match(&a.net)->bad, 0);
    assert_true(a.seen_ticks * 10 >= end->ticks * 9);
    /* The stored replay: the attacks as played, the inputs, the same hash. */
    static Replay r;
    mu_fetch_replay(&a.net, (int64_t)end->match_id, &r);
    ReplayCheck check;
    if (replay_verify(&r, &rig, &check, &e))
        fail_msg("replay of match %llu: %s", (unsigned long long)end->match_id, e.msg);
    assert_true(r.final_hash == end->final_hash);
    assert_int_equal(r.ticks, end->ticks);
    assert_int_equal(r.outcome, REPLAY_FINISHED);
    Loadout stock;
    assert_int_equal(stock_loadout(&rig, &stock, &e), 0);
    for (int f = 0; f < 2; f++) {
        assert_int_equal(r.loadout[f].count, 4);
        for (int i = 0; i < 4; i++)
            assert_string_equal(r.loadout[f].attack[i].name, stock.attack[i].name);
    }
    /* The snapshot of the last tick carried the final hash. */
    if (a.hash[end->ticks])
        assert_true(a.hash[end->ticks] == end->final_hash);
    /* Listed: recent and mine, with the fighters' names. */
    static ProtoMatchListOk page;
    assert_int_equal(cl_match_list(&a.net, PROTO_MATCHES_RECENT, 0, 10, &page, &e), 0);
    assert_true(page.count >= 1);
    assert_true(page.entry[0].match_id == end->match_id);
    assert_string_equal(page.entry[0].name[1], "bot:counter");
    assert_int_equal(page.entry[0].ticks, end->ticks);
    assert_true(page.entry[0].final_hash == end->final_hash);
    assert_int_equal(cl_match_list(&a.net, PROTO_MATCHES_MINE, 0, 10, &page, &e), 0);
    assert_true(page.count >= 1 && page.entry[0].match_id == end->match_id);
    stored_ids[nstored++] = (int64_t)end->match_id;
    printf("bot match %llu: %s, %u ticks, worst tick lateness %u us, %u repeated inputs\n",
           (unsigned long long)end->match_id, end->text, end->ticks, end->worst_late_us,
           end->repeated[0]);
    close_all();
}

/* ---- forfeits ---- */

static int past_tick_60(void *ctx)
{
    const MuFighter *f = ctx;
    const ClSnapshot *s = cl_match_snapshot(&f->net, 0);
    return cl_match(&f->net)->phase == CL_MATCH_LIVE && s && s->tick >= 60;
}

/* a and b against each other, both pressing nothing in particular. */
static void pair(void)
{
    static uint8_t guard = PROTO_IN_GUARD;
    a.input = b.input = mu_input_const;
    a.ctx = b.ctx = &guard;
    Err e;
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_PLAYER, NULL, 1, 20, &e), 0);
    assert_int_equal(mu_queue(&b, PROTO_QUEUE_PLAYER, NULL, 1, 20, &e), 0);
    MuFighter *both[2] = {&a, &b};
    if (!mu_until(both, 2, past_tick_60, &a, 10000))
        fail_msg("the paired match did not reach tick 60");
    if (a.start.match_id != b.start.match_id)
        fail_msg("a is in match %llu (side %u), b in %llu (side %u, session phase %d)",
                 (unsigned long long)a.start.match_id, a.start.side,
                 (unsigned long long)b.start.match_id, b.start.side, cl_match(&b.net)->phase);
    assert_int_equal(a.start.side + b.start.side, 1);
}

static void test_forfeits(void **state)
{
    (void)state;
    mu_player(&a, server.server, NULL, "forfeit a");
    mu_player(&b, server.server, NULL, "forfeit b");
    MuFighter *one[1] = {&a}, *both[2] = {&a, &b};
    Err e;
    /* b's connection goes: a wins by forfeit at once. */
    pair();
    cl_close(&b.net);
    assert_int_equal(mu_drive(one, 1, 5000), 0);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FORFEIT);
    assert_int_equal(a.end.result.reason, PROTO_END_FORFEIT);
    assert_int_equal(a.end.result.winner, a.start.side);
    assert_non_null(strstr(a.end.text, "forfeit b left"));
    assert_int_equal(a.end.stored, 1);
    stored_ids[nstored++] = (int64_t)a.end.match_id;
    /* b's inputs stop (the connection stays): after forfeit_ms it forfeits. */
    mu_player(&b, server.server, NULL, "forfeit b");
    pair();
    b.input = NULL;
    assert_int_equal(mu_drive(both, 2, 8000), 0);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FORFEIT);
    assert_int_equal(a.end.result.winner, a.start.side);
    assert_true(b.end.match_id == a.end.match_id && b.end.result.winner == a.start.side);
    assert_non_null(strstr(a.end.text, "sent no input for 1500 ms"));
    stored_ids[nstored++] = (int64_t)a.end.match_id;
    /* a concedes a match against a bot. */
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_BOT, "defensive", 1, 20, &e), 0);
    if (!mu_until(one, 1, past_tick_60, &a, 10000))
        fail_msg("the bot match did not reach tick 60");
    uint32_t leave = cl_leave(&a.net, &e);
    assert_true(leave != 0);
    assert_int_equal(mu_drive(one, 1, 5000), 0);
    assert_int_equal(cl_reply(&a.net, leave, PROTO_OK, NULL, &e), 0);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FORFEIT);
    assert_int_equal(a.end.result.winner, 1);
    assert_non_null(strstr(a.end.text, "conceded"));
    stored_ids[nstored++] = (int64_t)a.end.match_id;
    /* The server carries on: a whole match after the forfeits. */
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_BOT, "aggressive", 1, 2, &e), 0);
    assert_int_equal(mu_drive(one, 1, 10000), 0);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FINISHED);
    /* Each forfeited match's replay verifies and says forfeit. */
    static Replay r;
    for (int i = nstored - 3; i < nstored; i++) {
        mu_fetch_replay(&a.net, stored_ids[i], &r);
        if (replay_verify(&r, &rig, NULL, &e))
            fail_msg("replay of match %lld: %s", (long long)stored_ids[i], e.msg);
        assert_int_equal(r.outcome, REPLAY_FORFEIT);
    }
    close_all();
}

/* ---- loss ---- */

/* The inputs of an offline match between two stock scripts, to be played
 * by two clients tick for tick. */
typedef struct Stream {
    uint32_t ticks;
    uint8_t input[MATCH_MAX_TICKS][MATCH_FIGHTERS];
} Stream;
static Stream stream;

static uint8_t stream_input(void *ctx, int side, uint32_t tick)
{
    const Stream *s = ctx;
    return tick < s->ticks ? s->input[tick][side] : s->input[s->ticks - 1][side];
}

/* One server match of the stream; the loss (percent) on both clients' tick
 * channel; returns the match's stored replay in r. */
static void play_stream(int loss, Replay *r)
{
    mu_player(&a, server.server, NULL, "stream a");
    mu_player(&b, server.server, NULL, "stream b");
    ClImpair imp = {loss, 5, 3, 0xD1CEu};
    if (loss) {
        cl_impair(&a.net, &imp);
        imp.seed = 0xFACEu;
        cl_impair(&b.net, &imp);
    }
    a.input = b.input = stream_input;
    a.ctx = b.ctx = &stream;
    /* A second ahead: the inputs are known, and a stall of the machine must
     * not make one late (the history covers the losses). */
    a.ahead = b.ahead = RULES_TICK_HZ;
    Err e;
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    assert_int_equal(mu_queue(&b, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    MuFighter *both[2] = {&a, &b};
    assert_int_equal(mu_drive(both, 2, 20000), 0);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FINISHED);
    long dropped = a.net.line_out.dropped + b.net.line_out.dropped + a.net.line_in.dropped +
                   b.net.line_in.dropped;
    printf("loss %d%%: match %llu, %u ticks, %ld datagrams dropped on purpose, repeated %u %u, "
           "late %u %u\n",
           loss, (unsigned long long)a.end.match_id, a.end.ticks, dropped, a.end.repeated[0],
           a.end.repeated[1], a.end.late[0], a.end.late[1]);
    if (loss)
        assert_true(dropped > 0);
    mu_fetch_replay(&a.net, (int64_t)a.end.match_id, r);
    close_all();
}

/* The stream's players are the sides the server gave them: a is side
 * a.start.side. Their inputs were the stream's, tick for tick. */
static void test_loss_changes_no_outcome(void **state)
{
    (void)state;
    /* The stream: aggressive against counter, offline, the stock loadouts,
     * the rules the server will play. */
    static MatchSetup setup;
    static Replay offline;
    Loadout lo[2];
    Err e;
    assert_int_equal(stock_loadout(&rig, &lo[0], &e), 0);
    lo[1] = lo[0];
    MatchOptions o = {1, ROUND_S * RULES_TICK_HZ, 0, 7};
    assert_int_equal(match_setup(&setup, &rig, lo, &o, &e), 0);
    static ScriptProgram aggressive;
    assert_int_equal(stock_bot_compile("aggressive", &aggressive, &e), 0);
    const ScriptProgram *bots[2] = {&aggressive, &counter_bot};
    MatchState st;
    stream.ticks = botmatch_play(&setup, bots, &st, &offline, NULL);
    memcpy(stream.input, offline.input, sizeof offline.input[0] * stream.ticks);
    static Replay plain, lossy;
    play_stream(0, &plain);
    play_stream(2, &lossy);
    /* Both matches stepped exactly the stream, and so came out as it did:
     * the same ticks, rounds and winner. (Their hashes differ: each match
     * has its own seed, which the state's hash covers.) */
    const Replay *played[2] = {&plain, &lossy};
    for (int k = 0; k < 2; k++) {
        const Replay *r = played[k];
        assert_int_equal(r->ticks, stream.ticks);
        for (uint32_t t = 0; t < stream.ticks; t++)
            if (memcmp(r->input[t], stream.input[t], 2) != 0)
                fail_msg("%s match: tick %u stepped %02x %02x, the stream has %02x %02x",
                         k ? "lossy" : "plain", t, r->input[t][0], r->input[t][1],
                         stream.input[t][0], stream.input[t][1]);
        assert_int_equal(r->winner, offline.winner);
        assert_int_equal(r->round_count, offline.round_count);
        for (int i = 0; i < r->round_count; i++)
            assert_memory_equal(&r->round[i], &offline.round[i], sizeof r->round[i]);
        assert_int_equal(replay_verify(r, &rig, NULL, &e), 0);
    }
}

/* ---- a stretch of inputs that never arrives ---- */

#define HOLD_FROM 60
#define HOLD_TICKS 40 /* five times the history a message carries */

/* A tick's bits from the tick alone: back, forward, nothing, guard, over
 * and over. The tick before the stretch (59) is a guard, the one after it
 * (100) a step back; the stretch itself would be steps forward, but those
 * are never sent. */
static uint8_t hold_input(void *ctx, int side, uint32_t tick)
{
    (void)ctx;
    (void)side;
    static const uint8_t cycle[4] = {PROTO_IN_BACK, PROTO_IN_FORWARD, 0, PROTO_IN_GUARD};
    if (tick >= HOLD_FROM && tick < HOLD_FROM + HOLD_TICKS)
        return PROTO_IN_FORWARD;
    return cycle[tick % 4];
}

static void test_missing_inputs_repeat_the_last(void **state)
{
    (void)state;
    mu_player(&a, server.server, NULL, "holder");
    mu_player(&b, server.server, NULL, "steady");
    static uint8_t guard = PROTO_IN_GUARD;
    a.input = hold_input;
    b.input = mu_input_const;
    b.ctx = &guard;
    /* A second ahead, as in the loss test: a stall of the machine must not
     * make any other input late, so that the stretch is the only one missing. */
    a.ahead = b.ahead = RULES_TICK_HZ;
    a.hold_from = HOLD_FROM;
    a.hold_ticks = HOLD_TICKS;
    Err e;
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    assert_int_equal(mu_queue(&b, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    MuFighter *both[2] = {&a, &b};
    assert_int_equal(mu_drive(both, 2, 20000), 0);
    assert_true(a.end.match_id == b.end.match_id);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FINISHED);
    assert_true(a.end.ticks > HOLD_FROM + HOLD_TICKS);
    int side = a.start.side;
    /* The server counted the stretch, and nothing else, as repeated. */
    assert_int_equal(a.end.repeated[side], HOLD_TICKS);
    assert_int_equal(a.end.repeated[1 - side], 0);
    static Replay r;
    mu_fetch_replay(&a.net, (int64_t)a.end.match_id, &r);
    assert_int_equal(r.ticks, a.end.ticks);
    /* Every tick stepped what was sent; the stretch, the guard of tick 59. */
    uint8_t last = hold_input(NULL, side, HOLD_FROM - 1);
    assert_int_equal(last, PROTO_IN_GUARD);
    for (uint32_t t = 0; t < r.ticks; t++) {
        int held = t >= HOLD_FROM && t < HOLD_FROM + HOLD_TICKS;
        uint8_t want = held ? last : hold_input(NULL, side, t);
        if (r.input[t][side] != want || r.input[t][1 - side] != PROTO_IN_GUARD)
            fail_msg("tick %u%s: stepped %02x for holder, %02x for steady; wanted %02x, %02x", t,
                     held ? " (held back)" : "", r.input[t][side], r.input[t][1 - side], want,
                     PROTO_IN_GUARD);
    }
    /* And the match replays to the hash its end announced. */
    if (replay_verify(&r, &rig, NULL, &e))
        fail_msg("replay of match %llu: %s", (unsigned long long)a.end.match_id, e.msg);
    assert_true(r.final_hash == a.end.final_hash);
    printf("held back ticks %d .. %d: the server repeated the guard of tick %d on all %u\n",
           HOLD_FROM, HOLD_FROM + HOLD_TICKS - 1, HOLD_FROM - 1, a.end.repeated[side]);
    stored_ids[nstored++] = (int64_t)a.end.match_id;
    close_all();
}

/* ---- spectators ---- */

static int watcher_live(void *ctx)
{
    (void)ctx;
    return cl_match(&watcher.net)->phase == CL_MATCH_LIVE;
}

static void test_spectator_sees_the_same_hashes(void **state)
{
    (void)state;
    mu_player(&a, server.server, NULL, "watched");
    mu_player(&watcher, server.server, NULL, "watcher");
    MuScript script = {&random_bot, {0}, &a.net, 0};
    a.input = mu_input_script;
    a.ctx = &script;
    Err e;
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_BOT, "random", 1, ROUND_S, &e), 0);
    MuFighter *one[1] = {&a}, *both[2] = {&a, &watcher};
    if (!mu_until(one, 1, past_tick_60, &a, 10000))
        fail_msg("the match did not reach tick 60");
    /* Listed live, then watched. */
    static ProtoMatchListOk page;
    assert_int_equal(cl_match_list(&watcher.net, PROTO_MATCHES_LIVE, 0, 32, &page, &e), 0);
    int found = 0;
    for (int i = 0; i < page.count; i++)
        found |= page.entry[i].match_id == a.start.match_id && page.entry[i].live;
    assert_true(found);
    assert_int_equal(mu_watch(&watcher, (int64_t)a.start.match_id, &e), 0);
    assert_true(mu_until(both, 2, watcher_live, NULL, 5000));
    const ClMatch *wm = cl_match(&watcher.net);
    assert_int_equal(wm->side, PROTO_SIDE_SPECTATOR);
    assert_true(wm->start.match_id == a.start.match_id);
    assert_true(wm->start.tick >= 60);
    assert_string_equal(wm->start.name[1], "bot:random");
    /* A spectator's input is refused, and the match goes on. */
    ProtoMsg in;
    memset(&in, 0, sizeof in);
    in.type = PROTO_INPUT;
    in.u.input.match_id = a.start.match_id;
    in.u.input.tick = wm->start.tick + 5;
    in.u.input.count = 1;
    uint8_t buf[64];
    size_t len;
    assert_int_equal(proto_encode(&in, buf, sizeof buf, &len, &e), 0);
    assert_int_equal(cl_send_raw(&watcher.net, buf, len, PROTO_CHANNEL_TICK, &e), 0);
    assert_int_equal(mu_drive(both, 2, 30000), 0);
    assert_int_equal(wm->last_error.code, PROTO_E_DENIED);
    assert_non_null(strstr(wm->last_error.text, "spectator"));
    assert_int_equal(wm->bad, 0);
    /* The same match_end, and every tick both saw hashed alike. */
    assert_true(watcher.end.match_id == a.end.match_id);
    assert_true(watcher.end.final_hash == a.end.final_hash);
    assert_int_equal(a.end.result.outcome, PROTO_OUTCOME_FINISHED);
    uint32_t common = 0;
    for (uint32_t t = 0; t <= a.end.ticks; t++)
        if (a.hash[t] && watcher.hash[t]) {
            if (a.hash[t] != watcher.hash[t])
                fail_msg("tick %u: the fighter saw %016llx, the spectator %016llx", t,
                         (unsigned long long)a.hash[t], (unsigned long long)watcher.hash[t]);
            common++;
        }
    uint32_t watched = a.end.ticks - wm->start.tick;
    printf("spectator: %u ticks watched, %u seen by both, all alike\n", watched, common);
    assert_true(common * 10 >= watched * 8);
    /* And the spectator's hashes are the replay's checkpoints. */
    static Replay r;
    mu_fetch_replay(&a.net, (int64_t)a.end.match_id, &r);
    int checked = 0;
    for (int k = 0; k < r.checkpoint_count; k++) {
        uint32_t t = (uint32_t)((k + 1) * r.checkpoint_ticks);
        if (watcher.hash[t]) {
            assert_true(watcher.hash[t] == r.checkpoint[k]);
            checked++;
        }
    }
    assert_true(checked > 0);
    stored_ids[nstored++] = (int64_t)a.end.match_id;
    close_all();
}

/* ---- private matches ---- */

#define NO_MATCH 999999 /* an id no match of this run has */

/* The answer on c to a watch or a replay_get (type) of match id, or to a
 * match_list (type PROTO_MATCH_LIST, which in id), as bytes with the request
 * id zeroed, into out. */
static size_t answer(ClNet *c, int type, int64_t id, uint8_t *out)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = (uint8_t)type;
    if (type == PROTO_WATCH) {
        m.u.watch.id = (uint64_t)id;
    } else if (type == PROTO_REPLAY_GET) {
        m.u.replay_get.match_id = (uint64_t)id;
    } else {
        m.u.match_list.which = (uint8_t)id;
        m.u.match_list.limit = PROTO_MATCH_LIST_MAX;
    }
    return mu_reply_bytes(c, &m, out);
}

/* An error's bytes about NO_MATCH as they would read about id: what a match
 * id gets that does not exist. */
static size_t as_if_about(const uint8_t *bytes, size_t len, int64_t id, uint8_t *out)
{
    static ProtoMsg m;
    Err e;
    assert_int_equal(proto_decode(bytes, len, &m, &e), 0);
    assert_int_equal(m.type, PROTO_ERROR);
    char from[24], to[24], text[PROTO_MAX_TEXT + 1];
    snprintf(from, sizeof from, "%d", NO_MATCH);
    snprintf(to, sizeof to, "%lld", (long long)id);
    char *at = strstr(m.u.error.text, from);
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - m.u.error.text), m.u.error.text, to,
             at + strlen(from));
    snprintf(m.u.error.text, sizeof m.u.error.text, "%s", text);
    size_t n = 0;
    assert_int_equal(proto_encode(&m, out, PROTO_MAX_MESSAGE, &n, &e), 0);
    return n;
}

/* Whether got[0..len) is want[0..want_len), byte for byte; when not, a line
 * saying how is printed. */
static int same_answer(const uint8_t *got, size_t len, const uint8_t *want, size_t want_len,
                       const char *what)
{
    if (len == want_len && memcmp(got, want, len) == 0)
        return 1;
    static ProtoMsg g, w;
    memset(&g, 0, sizeof g);
    memset(&w, 0, sizeof w);
    proto_decode(got, len, &g, NULL);
    proto_decode(want, want_len, &w, NULL);
    printf("%s: %s%s%s (%zu bytes), where a match that does not exist gets %s%s%s (%zu bytes)\n",
           what, proto_type_name(g.type), g.type == PROTO_ERROR ? " " : "",
           g.type == PROTO_ERROR ? g.u.error.text : "", len, proto_type_name(w.type),
           w.type == PROTO_ERROR ? " " : "", w.type == PROTO_ERROR ? w.u.error.text : "",
           want_len);
    return 0;
}

/* What a third player hears of match id (a watch, a replay_get, its three
 * lists) against what it heard of NO_MATCH and before the match (none). */
typedef struct Nothing {
    uint8_t watch[PROTO_MAX_MESSAGE], replay[PROTO_MAX_MESSAGE];
    uint8_t list[3][PROTO_MAX_MESSAGE]; /* by ProtoMatchWhich */
    size_t watch_len, replay_len, list_len[3];
} Nothing;

static void nothing_now(ClNet *third, Nothing *n)
{
    n->watch_len = answer(third, PROTO_WATCH, NO_MATCH, n->watch);
    n->replay_len = answer(third, PROTO_REPLAY_GET, NO_MATCH, n->replay);
    for (int w = 0; w < 3; w++)
        n->list_len[w] = answer(third, PROTO_MATCH_LIST, w, n->list[w]);
}

/* How many of the five answers differ; each that does is told. */
static int nothing_differs(ClNet *third, const Nothing *none, int64_t id, const char *when)
{
    static uint8_t got[PROTO_MAX_MESSAGE], want[PROTO_MAX_MESSAGE];
    static const char *const lists_of[3] = {"live", "mine", "recent"};
    char what[160];
    int differ = 0;
    size_t len = answer(third, PROTO_REPLAY_GET, id, got);
    size_t want_len = as_if_about(none->replay, none->replay_len, id, want);
    snprintf(what, sizeof what, "%s, a third player's replay_get of private match %lld", when,
             (long long)id);
    differ += !same_answer(got, len, want, want_len, what);
    for (int w = 0; w < 3; w++) {
        len = answer(third, PROTO_MATCH_LIST, w, got);
        snprintf(what, sizeof what, "%s, a third player's %s list", when, lists_of[w]);
        differ += !same_answer(got, len, none->list[w], none->list_len[w], what);
    }
    /* The watch last: where it is let in, the connection watches. */
    len = answer(third, PROTO_WATCH, id, got);
    want_len = as_if_about(none->watch, none->watch_len, id, want);
    snprintf(what, sizeof what, "%s, a third player's watch of private match %lld", when,
             (long long)id);
    differ += !same_answer(got, len, want, want_len, what);
    return differ;
}

/* Whether c's list which holds match id. */
static int listed(ClNet *c, int which, int64_t id)
{
    static uint8_t bytes[PROTO_MAX_MESSAGE];
    static ProtoMsg m;
    size_t len = answer(c, PROTO_MATCH_LIST, which, bytes);
    assert_int_equal(proto_decode(bytes, len, &m, NULL), 0);
    assert_int_equal(m.type, PROTO_MATCH_LIST_OK);
    for (int i = 0; i < m.u.match_list_ok.count; i++)
        if (m.u.match_list_ok.entry[i].match_id == (uint64_t)id)
            return 1;
    return 0;
}

/* A match that uses a private attack is its two players' alone: the opponent
 * fights it (it is in match_start), both list it and fetch its replay; a
 * third player's watch, replay_get and match lists (live, its own, recent)
 * are, while it is played and once it is stored, byte for byte what a match
 * that does not exist gets. Sharing the attack later changes nothing: the
 * match keeps the privacy it was played with. */
static void test_private_match_is_its_players_alone(void **state)
{
    (void)state;
    mu_player(&a, server.server, NULL, "private a");
    mu_player(&b, server.server, NULL, "private b");
    mu_player(&watcher, server.server, NULL, "third party");
    Err e;
    Loadout lo;
    assert_int_equal(stock_loadout(&rig, &lo, &e), 0);
    Attack secret = lo.attack[2];
    snprintf(secret.name, sizeof secret.name, "Secret Thrust");
    int64_t secret_id = 0;
    assert_int_equal(cl_attack_save(&a.net, 0, 0, &secret, &secret_id, NULL, &e), 0);
    assert_int_equal(cl_loadout_set(&a.net, &secret_id, 1, &e), 0);
    static Nothing none;
    nothing_now(&watcher.net, &none);

    static uint8_t guard = PROTO_IN_GUARD;
    a.input = b.input = mu_input_const;
    a.ctx = b.ctx = &guard;
    a.ahead = b.ahead = RULES_TICK_HZ; /* the checks below pause the inputs */
    assert_int_equal(mu_queue(&a, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    assert_int_equal(mu_queue(&b, PROTO_QUEUE_PLAYER, NULL, 1, ROUND_S, &e), 0);
    MuFighter *both[2] = {&a, &b};
    if (!mu_until(both, 2, past_tick_60, &a, 10000))
        fail_msg("the private match did not reach tick 60");
    int64_t id = (int64_t)a.start.match_id;
    assert_true(b.start.match_id == a.start.match_id);
    /* The opponent sees what it fights. */
    const ProtoMatchStart *seen = &b.start;
    assert_int_equal(seen->loadout_count[a.start.side], 1);
    assert_string_equal(seen->loadout[a.start.side][0].name, "Secret Thrust");
    /* Counted, not failed at once: every answer that differs is told. */
    int differ = nothing_differs(&watcher.net, &none, id, "while it is played");
    mu_until(both, 2, NULL, NULL, 30);
    assert_true(listed(&b.net, PROTO_MATCHES_LIVE, id));
    assert_true(listed(&a.net, PROTO_MATCHES_LIVE, id));
    assert_int_equal(mu_drive(both, 2, 20000), 0);
    assert_true(a.end.stored);

    differ += nothing_differs(&watcher.net, &none, id, "once it is stored");
    static Replay r;
    for (int k = 0; k < 2; k++) {
        MuFighter *f = both[k];
        assert_true(listed(&f->net, PROTO_MATCHES_RECENT, id));
        assert_true(listed(&f->net, PROTO_MATCHES_MINE, id));
        mu_fetch_replay(&f->net, id, &r);
        if (replay_verify(&r, &rig, NULL, &e))
            fail_msg("replay of private match %lld: %s", (long long)id, e.msg);
        assert_string_equal(r.loadout[a.start.side].attack[0].name, "Secret Thrust");
    }
    /* Its players' own watch is told it is over. */
    static uint8_t got[PROTO_MAX_MESSAGE];
    static ProtoMsg m;
    size_t len = answer(&a.net, PROTO_WATCH, id, got);
    assert_int_equal(proto_decode(got, len, &m, NULL), 0);
    assert_int_equal(m.type, PROTO_ERROR);
    assert_non_null(strstr(m.u.error.text, "it is over: get its replay"));

    /* Shared now, played private: still the players' alone. */
    assert_int_equal(cl_attack_save(&a.net, secret_id, 1, &secret, NULL, NULL, &e), 0);
    differ += nothing_differs(&watcher.net, &none, id, "after its attack was shared");
    if (differ)
        fail_msg("%d of a third player's answers about private match %lld are not those of a "
                 "match that does not exist (above)",
                 differ, (long long)id);
    close_all();
}

/* ---- a replay in chunks, fightd replay ---- */

/* A replay that needs several replay messages: a 99-second round of a
 * random input every tick, stored by hand as match id. */
static size_t write_big_replay(int64_t id, uint8_t *blob)
{
    static MatchSetup setup;
    static Replay r;
    Loadout lo[2];
    Err e;
    assert_int_equal(stock_loadout(&rig, &lo[0], &e), 0);
    lo[1] = lo[0];
    MatchOptions o = {1, RULES_ROUND_MAX_TICKS, RULES_HEALTH_MAX, 99};
    assert_int_equal(match_setup(&setup, &rig, lo, &o, &e), 0);
    MatchState st;
    match_start(&setup, &st);
    replay_begin(&r, &setup);
    TestRng rng;
    test_rng_seed(&rng, 0xB16);
    while (st.phase != MATCH_OVER) {
        uint8_t in[2] = {(uint8_t)(test_rng_next(&rng) & INPUT_ALL),
                         (uint8_t)(test_rng_next(&rng) & INPUT_ALL)};
        match_step(&setup, &st, in, NULL);
        replay_record(&r, in, &st);
    }
    replay_end(&r, &st, REPLAY_FINISHED, st.winner);
    size_t len = 0;
    assert_int_equal(replay_encode(&r, blob, REPLAY_MAX_BYTES, &len, &e), 0);
    DbMatch m;
    memset(&m, 0, sizeof m);
    m.id = id;
    snprintf(m.name[0], sizeof m.name[0], "bot:random");
    snprintf(m.name[1], sizeof m.name[1], "bot:random");
    m.result.winner = (int8_t)st.winner;
    m.result.outcome = PROTO_OUTCOME_FINISHED;
    m.result.reason = PROTO_END_TIME;
    m.started_at = 1767225600;
    m.ended_at = m.started_at + 60;
    m.ticks = r.ticks;
    m.sim_version = RULES_SIM_VERSION;
    m.final_hash = r.final_hash;
    Db *db;
    if (db_open(&db, db_path, NULL, &e) || db_match_put(db, &m, blob, len, &e))
        fail_msg("%s", e.msg);
    db_close(db);
    return len;
}

static int run_fightd(const char *args, char *out, size_t cap)
{
    char cmd[1024], err[4096];
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' %s", FIGHT_BIN_DIR, db_path, args);
    return test_run(cmd, NULL, out, cap, err, sizeof err);
}

static void test_replay_in_chunks_and_fightd_replay(void **state)
{
    (void)state;
    assert_int_equal(harness_stop(&server), 0);
    Db *db;
    Err e;
    int64_t id = 0;
    if (db_open(&db, db_path, NULL, &e) || db_match_next_id(db, &id, &e))
        fail_msg("%s", e.msg);
    db_close(db);
    static uint8_t blob[REPLAY_MAX_BYTES], got[REPLAY_MAX_BYTES];
    size_t len = write_big_replay(id, blob);
    assert_true(len > 2 * PROTO_REPLAY_CHUNK); /* three messages at least */
    /* fightd replay: every match stored so far verifies. */
    static char out[1 << 16];
    assert_int_equal(run_fightd("replay --all", out, sizeof out), 0);
    const char *sum = strstr(out, "fightd replay: ");
    long all = 0, verified = 0, mismatched = -1, corrupt = -1;
    if (!sum || sscanf(sum, "fightd replay: %ld matches: %ld verified, %ld mismatched, %ld corrupt",
                       &all, &verified, &mismatched, &corrupt) != 4)
        fail_msg("fightd replay --all said:\n%s", out);
    assert_true(all >= nstored + 1);
    assert_int_equal(verified, all);
    assert_int_equal(mismatched + corrupt, 0);
    char want[96];
    snprintf(want, sizeof want, "replay %lld", (long long)stored_ids[0]);
    assert_int_equal(run_fightd(want, out, sizeof out), 0);
    assert_non_null(strstr(out, "round 1: "));
    assert_non_null(strstr(out, ": verified"));
    assert_non_null(strstr(out, "alice vs bot:counter"));
    /* Over the protocol, in chunks. */
    start_server();
    mu_player(&a, server.server, NULL, "chunks");
    size_t got_len = 0;
    assert_int_equal(cl_replay_fetch(&a.net, id, got, sizeof got, &got_len, &e), 0);
    assert_int_equal(got_len, len);
    assert_memory_equal(got, blob, len);
    assert_int_equal(cl_replay_fetch(&a.net, id + 1000, got, sizeof got, &got_len, &e),
                     ERR_NOTFOUND);
    assert_int_equal(cl_replay_fetch(&a.net, id, got, 100, &got_len, &e), ERR_LIMIT);
    close_all();
    /* A replay broken on disk: one input changed. fightd replay names it. */
    assert_int_equal(harness_stop(&server), 0);
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(db_path, &s), SQLITE_OK);
    char sql[256];
    size_t at = len / 2; /* inside the runs of inputs */
    snprintf(sql, sizeof sql,
             "UPDATE matches SET replay = substr(replay, 1, %zu) || X'%02X' || substr(replay, %zu) "
             "WHERE id = %lld",
             at, blob[at] ^ 0x01u, at + 2, (long long)id);
    assert_int_equal(sqlite3_exec(s, sql, NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(s);
    snprintf(want, sizeof want, "replay %lld", (long long)id);
    assert_int_equal(run_fightd(want, out, sizeof out), 1);
    if (!strstr(out, "MISMATCH") && !strstr(out, "CORRUPT"))
        fail_msg("fightd replay of a broken replay said:\n%s", out);
    assert_int_equal(run_fightd("replay --all", out, sizeof out), 1);
    assert_int_equal(run_fightd("replay 99999", out, sizeof out), 1);
    start_server();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bot_match_is_stored_and_replays),
        cmocka_unit_test(test_forfeits),
        cmocka_unit_test(test_loss_changes_no_outcome),
        cmocka_unit_test(test_missing_inputs_repeat_the_last),
        cmocka_unit_test(test_spectator_sees_the_same_hashes),
        cmocka_unit_test(test_private_match_is_its_players_alone),
        cmocka_unit_test(test_replay_in_chunks_and_fightd_replay),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
