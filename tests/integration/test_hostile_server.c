/* test_hostile_server: clients against a hostile server (fake_server.h).
 *
 * Each case makes the fake server break one promise (a list cursor that
 * never moves, a match_start far in the future, snapshots with no end, a
 * reply for another request, terminal escapes in its text, a short replay
 * chunk) and drives the real clients at it: fight-bot and fight as programs
 * (under timeout(1)), and the client library the game uses (cl_net,
 * cl_match) in this process (under a watchdog thread). A client that hangs
 * fails the case at its deadline instead of hanging the suite; one that
 * floods is counted at the server; one that prints what the server forged is
 * read back. Every case passes only when the client stops with a clear
 * error, soon, having sent little.
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "fake_server.h"
#include "harness.h"
#include "io/rig_file.h"
#include "io/stock.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define BOT_DEADLINE_S 60 /* a program that runs longer hangs */
#define LIB_DEADLINE_S 60 /* the same for a library call in this process */

static char out[1 << 16], err[1 << 16];

/* ---- the hostile behaviours ---- */

typedef enum Hostile {
    H_PLAIN = 0,
    H_LIST_STUCK,     /* attack list: next_after never moves */
    H_LIST_CRAWL,     /* attack list: one entry a page, the cursor one further, for ever */
    H_MATCHES_STUCK,  /* match list: next_before never moves */
    H_NO_LOADOUT,     /* loadout_get is empty (so fight-bot play looks for its attacks) */
    H_TICK_FLOOD,     /* queue: a match_start at tick 0xF0000000 */
    H_NO_END,         /* queue: a real match, its snapshots, and never a match_end */
    H_PAST_RULES,     /* queue: a snapshot of a tick past what the rules allow */
    H_WATCH_NO_START, /* watch: ok, then nothing */
    H_ERROR_TEXT,     /* errors carry terminal escapes and a newline */
    H_NAME_ROWS,      /* list rows with a line separator, or a newline, in a name */
    H_SHORT_CHUNK,    /* replay: the first chunk is short */
    H_FORGE           /* replies for another request than asked (see forge below) */
} Hostile;

typedef enum Forge {
    F_SAVED_ID = 1,  /* attack_saved names another attack than the update */
    F_GET_ID,        /* attack names another attack than asked */
    F_LIST_OVER,     /* more entries than the limit asked for */
    F_LIST_BEHIND,   /* entries at or before the cursor */
    F_MATCHES_LIVE,  /* a stored-match list with a live entry */
    F_REPLAY_MATCH,  /* a replay chunk of another match */
    F_REPLAY_OFFSET, /* a replay chunk at another offset */
    F_HELLO_VERSION, /* hello_ok of another protocol version */
    F_START_SIDE,    /* a queued fighter's match_start says it watches */
    F_START_RULES,   /* a match_start with other rules than the queue asked for */
    F_START_NAME,    /* a match_start whose fighter name has an escape */
    F_TYPE           /* attack_get answered with a loadout */
} Forge;

static atomic_int hostile, forge;
static FakeServer fake;
static FakeMatch match;
static atomic_int match_on; /* the server thread sends the match's snapshots */
static double match_next;   /* when the next snapshot is due */
static atomic_long snapshots_sent;

#define ERROR_TEXT "no such attack\x1b]0;owned\x07\nfight-bot: forged line \xe2\x80\xae"
#define CRAWL_ID_BASE 1000

static void list_entry(ProtoListEntry *en, uint64_t id, const char *name)
{
    memset(en, 0, sizeof *en);
    en->attack_id = id;
    snprintf(en->name, sizeof en->name, "%s", name);
    snprintf(en->owner, sizeof en->owner, "tester");
    en->shared = 1;
    en->stats.startup_ticks = 10;
    en->stats.active_ticks = 10;
    en->stats.recovery_ticks = 10;
    en->stats.reach_m = 1.0f;
    en->stats.peak_tip_speed_mps = 10.0f;
    en->stats.damage = 10;
    en->stats.contact_zone = -1;
    en->stats.contact_tick = -1;
}

static int on_attack_list(FakeServer *fs, const ProtoMsg *req)
{
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    m->type = PROTO_ATTACK_LIST_OK;
    ProtoAttackListOk *ok = &m->u.list_ok;
    uint64_t after = req->u.list.after_id;
    switch (atomic_load(&hostile)) {
    case H_LIST_STUCK:
    case H_NO_LOADOUT:
        ok->count = 1;
        list_entry(&ok->entry[0], 10, "Stuck");
        ok->next_after = 10;
        break;
    case H_LIST_CRAWL:
        ok->count = 1;
        list_entry(&ok->entry[0], after + 1, "Crawl");
        ok->next_after = after + 1;
        break;
    case H_NAME_ROWS:
        ok->count = 2;
        list_entry(&ok->entry[0], 11,
                   "Line\xe2\x80\xa8"
                   "Break");
        list_entry(&ok->entry[1], 12, "Back\\slash");
        if (req->u.list.which == PROTO_LIST_SHARED) {
            ok->count = 1;
            list_entry(&ok->entry[0], 13, "Row\n99\tForged");
        }
        break;
    case H_FORGE:
        if (atomic_load(&forge) == F_LIST_OVER) {
            ok->count = (uint8_t)(req->u.list.limit + 1);
            for (int i = 0; i < ok->count; i++)
                list_entry(&ok->entry[i], after + 1 + (uint64_t)i, "Over");
        } else if (atomic_load(&forge) == F_LIST_BEHIND) {
            ok->count = 1;
            list_entry(&ok->entry[0], after > 0 ? after : 1, "Behind");
            ok->next_after = 0;
            if (after == 0)
                ok->next_after = 5; /* the first page moves on; the second goes back */
        } else {
            return 0;
        }
        break;
    default: return 0;
    }
    fake_reply(fs, req, m);
    return 1;
}

static int on_match_list(FakeServer *fs, const ProtoMsg *req)
{
    int h = atomic_load(&hostile), f = atomic_load(&forge);
    if (h != H_MATCHES_STUCK && !(h == H_FORGE && f == F_MATCHES_LIVE))
        return 0;
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    m->type = PROTO_MATCH_LIST_OK;
    ProtoMatchListOk *ok = &m->u.match_list_ok;
    ok->count = 1;
    ProtoMatchInfo *in = &ok->entry[0];
    in->match_id = 100;
    snprintf(in->name[0], sizeof in->name[0], "alice");
    snprintf(in->name[1], sizeof in->name[1], "bob");
    in->result.winner = 0;
    in->result.rounds_won[0] = 2;
    in->ticks = 600;
    in->started_at = 1700000000;
    if (h == H_MATCHES_STUCK) {
        ok->next_before = 100;
    } else {
        in->live = 1;
        in->result.winner = -1;
        in->result.outcome = PROTO_OUTCOME_UNFINISHED;
        in->result.reason = PROTO_END_NONE;
    }
    fake_reply(fs, req, m);
    return 1;
}

static int on_queue(FakeServer *fs, const ProtoMsg *req)
{
    int h = atomic_load(&hostile), f = atomic_load(&forge);
    MatchOptions o;
    memset(&o, 0, sizeof o);
    o.rounds_to_win = req->u.queue.rounds_to_win;
    o.round_ticks = req->u.queue.round_seconds * RULES_TICK_HZ;
    if (h == H_FORGE && f == F_START_RULES)
        o.rounds_to_win = req->u.queue.rounds_to_win == 3 ? 1 : 3;
    fake_match_init(&match, 7, &o);
    fake_ok(fs, req);
    ProtoMsg *m = &fs->out;
    fake_match_start(&match, 0, h == H_TICK_FLOOD ? 0 : 30, m);
    if (h == H_TICK_FLOOD)
        m->u.start.tick = 0xF0000000u;
    if (h == H_FORGE && f == F_START_SIDE)
        m->u.start.side = PROTO_SIDE_SPECTATOR;
    if (h == H_FORGE && f == F_START_NAME)
        snprintf(m->u.start.name[1], sizeof m->u.start.name[1], "bot:\x1b[2Jx");
    fake_send(fs, NULL, m);
    if (h == H_NO_END || h == H_PAST_RULES) {
        match_next = fake_now() + 0.5; /* the lead-in */
        atomic_store(&match_on, 1);
    }
    return 1;
}

/* The match's snapshots, one a tick in real time: the simulation's own, to
 * its end and then the last one again, never a match_end (H_NO_END); or,
 * after a few, one of a tick the rules cannot reach (H_PAST_RULES). */
static void on_tick(FakeServer *fs, double now, void *ctx)
{
    (void)ctx;
    if (!atomic_load(&match_on) || now < match_next || !fs->from)
        return;
    match_next += 1.0 / RULES_TICK_HZ;
    ProtoMsg *m = &fs->out;
    if (atomic_load(&hostile) == H_PAST_RULES && match.st.tick >= 20) {
        MatchState st = match.st;
        st.tick = (uint32_t)(st.tick + MATCH_MAX_TICKS);
        fake_match_snapshot(&match, m);
        m->u.snapshot.tick = st.tick;
        m->u.snapshot.hash = match_hash(&st);
        match_serialize(&st, m->u.snapshot.state);
        fake_send(fs, NULL, m);
        atomic_fetch_add(&snapshots_sent, 1);
        return;
    }
    if (match.st.phase != MATCH_OVER)
        fake_match_step(&match);
    fake_match_snapshot(&match, m);
    fake_send(fs, NULL, m);
    atomic_fetch_add(&snapshots_sent, 1);
}

static int on_replay_get(FakeServer *fs, const ProtoMsg *req)
{
    int h = atomic_load(&hostile), f = atomic_load(&forge);
    if (h != H_SHORT_CHUNK && !(h == H_FORGE && (f == F_REPLAY_MATCH || f == F_REPLAY_OFFSET)))
        return 0;
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    m->type = PROTO_REPLAY;
    ProtoReplay *r = &m->u.replay;
    r->match_id = req->u.replay_get.match_id;
    r->total = 20000;
    r->offset = req->u.replay_get.offset;
    uint32_t left = r->total - r->offset;
    r->count = (uint16_t)(left < PROTO_REPLAY_CHUNK ? left : PROTO_REPLAY_CHUNK);
    if (h == H_SHORT_CHUNK && r->offset == PROTO_REPLAY_CHUNK)
        r->count = 100;
    if (h == H_FORGE && f == F_REPLAY_MATCH)
        r->match_id = req->u.replay_get.match_id + 1;
    if (h == H_FORGE && f == F_REPLAY_OFFSET && r->offset == 0)
        r->offset = PROTO_REPLAY_CHUNK;
    if (r->offset + r->count > r->total)
        r->count = (uint16_t)(r->total - r->offset);
    memset(r->bytes, 0xAB, r->count);
    fake_reply(fs, req, m);
    return 1;
}

static int on_request(FakeServer *fs, const ProtoMsg *req, void *ctx)
{
    (void)ctx;
    int h = atomic_load(&hostile), f = atomic_load(&forge);
    ProtoMsg *m = &fs->out;
    switch (req->type) {
    case PROTO_HELLO:
        if (h == H_FORGE && f == F_HELLO_VERSION) {
            memset(m, 0, sizeof *m);
            m->type = PROTO_HELLO_OK;
            m->u.hello_ok.version = PROTO_VERSION + 1;
            m->u.hello_ok.rate = FAKE_RATE;
            m->u.hello_ok.burst = 2 * FAKE_RATE;
            m->u.hello_ok.ciphers = (uint8_t)seal_ciphers(); /* a hello_ok the codec takes */
            fake_reply(fs, req, m);
            return 1;
        }
        return 0;
    case PROTO_ATTACK_LIST: return on_attack_list(fs, req);
    case PROTO_MATCH_LIST: return on_match_list(fs, req);
    case PROTO_LOADOUT_GET:
        if (h != H_NO_LOADOUT)
            return 0;
        memset(m, 0, sizeof *m);
        m->type = PROTO_LOADOUT;
        fake_reply(fs, req, m);
        return 1;
    case PROTO_QUEUE: return on_queue(fs, req);
    case PROTO_WATCH:
        if (h != H_WATCH_NO_START)
            return 0;
        fake_ok(fs, req);
        return 1;
    case PROTO_ATTACK_GET:
        if (h == H_ERROR_TEXT) {
            fake_error(fs, req, PROTO_E_NOT_FOUND, ERROR_TEXT);
            return 1;
        }
        if (h == H_FORGE && (f == F_GET_ID || f == F_TYPE)) {
            memset(m, 0, sizeof *m);
            if (f == F_TYPE) {
                m->type = PROTO_LOADOUT;
            } else {
                m->type = PROTO_ATTACK;
                m->u.attack.attack_id = req->u.id.id + 1;
                snprintf(m->u.attack.owner, sizeof m->u.attack.owner, "tester");
                Rig rig;
                Err e;
                Loadout lo;
                if (rig_load_builtin(&rig, &e) || stock_loadout(&rig, &lo, &e))
                    fail_msg("%s", e.msg);
                m->u.attack.attack = lo.attack[0];
            }
            fake_reply(fs, req, m);
            return 1;
        }
        return 0;
    case PROTO_ATTACK_SAVE:
        if (h == H_FORGE && f == F_SAVED_ID) {
            memset(m, 0, sizeof *m);
            m->type = PROTO_ATTACK_SAVED;
            m->u.saved.attack_id = req->u.save.attack_id + 1;
            m->u.saved.shared = 1;
            fake_reply(fs, req, m);
            return 1;
        }
        return 0;
    case PROTO_REPLAY_GET: return on_replay_get(fs, req);
    default: return 0;
    }
}

/* ---- deadlines ---- */

static atomic_int watch_armed;
static char watch_label[256];
static double watch_deadline;

static void *watchdog(void *arg)
{
    (void)arg;
    for (;;) {
        struct timespec ts = {0, 50 * 1000 * 1000};
        nanosleep(&ts, NULL);
        if (atomic_load(&watch_armed) && fake_now() > watch_deadline) {
            printf("FAIL: %s: no end within %d s: the client hangs on the hostile server\n",
                   watch_label, LIB_DEADLINE_S);
            fflush(stdout);
            _exit(1);
        }
    }
    return NULL;
}

static void arm(const char *label)
{
    snprintf(watch_label, sizeof watch_label, "%s", label);
    watch_deadline = fake_now() + LIB_DEADLINE_S;
    atomic_store(&watch_armed, 1);
}

static void disarm(void)
{
    atomic_store(&watch_armed, 0);
}

/* Sets the behaviour and clears the counters. */
static void be(int h, int f)
{
    atomic_store(&match_on, 0);
    atomic_store(&hostile, h);
    atomic_store(&forge, f);
    atomic_store(&fake.inputs, 0);
    atomic_store(&snapshots_sent, 0);
    for (int i = 0; i < 64; i++)
        atomic_store(&fake.requests[i], 0);
}

static long requests(void)
{
    long n = 0;
    for (int i = 0; i < 64; i++)
        n += atomic_load(&fake.requests[i]);
    return n;
}

/* fight-bot ARGS against the fake server, under timeout(1): its exit status
 * (124 when it had to be stopped). */
static int bot(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "timeout -k 5 %d %s/fight-bot --server %s --as tester %s",
             BOT_DEADLINE_S, FIGHT_BIN_DIR, fake.server, args);
    int rc = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if (rc == 124 || rc == 137)
        fail_msg("fight-bot %s: still running after %d s: it hangs on the hostile server "
                 "(%ld requests, %ld inputs so far; stderr: %.300s)",
                 args, BOT_DEADLINE_S, requests(), atomic_load(&fake.inputs), err);
    return rc;
}

static void has(const char *text, const char *needle)
{
    if (!strstr(text, needle))
        fail_msg("\"%s\" is not in:\n%s", needle, text);
}

/* No byte that a terminal would act on: C0 (but the newline ending a line
 * and the tab between columns), ESC, DEL, C1, the bidirectional controls
 * and the line separator. */
static void clean_for_a_terminal(const char *text)
{
    const unsigned char *s = (const unsigned char *)text;
    for (size_t i = 0; s[i]; i++) {
        if ((s[i] < 0x20 && s[i] != '\n' && s[i] != '\t') || s[i] == 0x7F ||
            (s[i] == 0xC2 && s[i + 1] >= 0x80 && s[i + 1] <= 0x9F))
            fail_msg("a control byte 0x%02X at %zu reached the terminal:\n%s", s[i], i, text);
        if (s[i] == 0xE2 && s[i + 1] == 0x80 && (s[i + 2] == 0xAE || s[i + 2] == 0xA8))
            fail_msg("U+20%02X at %zu reached the terminal:\n%s", s[i + 2] - 0x80, i, text);
    }
}

/* ---- the library, in this process ---- */

static void lib_connect(ClNet *c)
{
    Err e;
    if (cl_connect(c, fake.server, "test_hostile_server", 0, &e) ||
        cl_account(c, "tester", NULL, &e))
        fail_msg("connecting to the fake server: %s", e.msg);
}

static int count_attack(const ProtoListEntry *en, void *ctx)
{
    (void)en;
    (*(long *)ctx)++;
    return 0;
}

static int count_match(const ProtoMatchInfo *m, void *ctx)
{
    (void)m;
    (*(long *)ctx)++;
    return 0;
}

/* The library's listing loop (type PROTO_ATTACK_LIST or PROTO_MATCH_LIST)
 * on its own connection must end in an error saying why; returns the
 * entries it handed over. */
static long lib_list_fails(int type, int which, const char *why)
{
    static ClNet c;
    lib_connect(&c);
    arm(type == PROTO_ATTACK_LIST ? "cl_attack_list_each on a hostile list"
                                  : "cl_match_list_each on a hostile list");
    Err e;
    long seen = 0;
    long n = type == PROTO_ATTACK_LIST ? cl_attack_list_each(&c, which, 0, count_attack, &seen, &e)
                                       : cl_match_list_each(&c, which, 0, count_match, &seen, &e);
    disarm();
    assert_true(n < 0);
    has(e.msg, why);
    cl_close(&c);
    return seen;
}

/* Every attack list loop of the clients, on a cursor that never moves. */
static void test_list_cursor_stuck(void **state)
{
    (void)state;
    be(H_LIST_STUCK, 0);
    assert_int_equal(bot("list --mine"), 1);
    char want[256];
    snprintf(want, sizeof want,
             "fight-bot: list: %s's attack list did not move on: the page after attack 10 says the "
             "next one starts after attack 10",
             fake.server);
    has(err, want);
    assert_true(atomic_load(&fake.requests[PROTO_ATTACK_LIST]) <= 2);

    /* fight-bot play looks for its stock attacks in the list when it has no loadout. */
    be(H_NO_LOADOUT, 0);
    assert_int_equal(bot("play --script counter --vs bot:counter"), 1);
    has(err, "did not move");

    be(H_LIST_STUCK, 0);
    lib_list_fails(PROTO_ATTACK_LIST, PROTO_LIST_MINE, "did not move");
}

/* A cursor that moves one id a page, for ever: the page bound stops it. */
static void test_list_page_bound(void **state)
{
    (void)state;
    be(H_LIST_CRAWL, 0);
    long seen = lib_list_fails(PROTO_ATTACK_LIST, PROTO_LIST_SHARED, "pages");
    assert_int_equal(atomic_load(&fake.requests[PROTO_ATTACK_LIST]), CL_LIST_PAGES_MAX);
    assert_int_equal(seen, CL_LIST_PAGES_MAX);
}

static void test_matches_cursor_stuck(void **state)
{
    (void)state;
    be(H_MATCHES_STUCK, 0);
    assert_int_equal(bot("matches --recent"), 1);
    has(err, "fight-bot matches: ");
    has(err, "did not move");
    assert_true(atomic_load(&fake.requests[PROTO_MATCH_LIST]) <= 2);

#ifdef FIGHT_GAME_BIN
    be(H_MATCHES_STUCK, 0);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "timeout -k 5 %d %s replay --server %s --as tester --list recent",
             BOT_DEADLINE_S, FIGHT_GAME_BIN, fake.server);
    int rc = test_run(cmd, NULL, out, sizeof out, err, sizeof err);
    if (rc == 124 || rc == 137)
        fail_msg("fight replay --list: still running after %d s (%ld pages asked)", BOT_DEADLINE_S,
                 atomic_load(&fake.requests[PROTO_MATCH_LIST]));
    assert_int_equal(rc, 1);
    has(err, "did not move");
#endif

    lib_list_fails(PROTO_MATCH_LIST, PROTO_MATCHES_RECENT, "did not move");
}

/* match_start at tick 0xF0000000: today fight-bot play sends an input for
 * every tick up to it. */
static void test_start_tick_flood(void **state)
{
    (void)state;
    be(H_TICK_FLOOD, 0);
    assert_int_equal(bot("play --script counter --vs bot:counter"), 1);
    has(err, "fight-bot play: queue: match_start: match 7 starts at tick 4026531840: a match a "
             "fighter is put in starts at 0");
    long inputs = atomic_load(&fake.inputs);
    if (inputs > 10)
        fail_msg("fight-bot play sent %ld inputs for a match that cannot be", inputs);
}

/* A real match whose match_end never comes: abandoned once it has outlived
 * its rules (one round of one second, its break, and the margin). */
static void test_snapshots_without_end(void **state)
{
    (void)state;
    be(H_NO_END, 0);
    double t0 = fake_now();
    assert_int_equal(bot("play --script counter --vs bot:counter --rounds 1 --round-seconds 1"), 1);
    double took = fake_now() - t0;
    has(err, "fight-bot play: match: match 7 outlived its rules (150 ticks at most): no "
             "match_end ");
    assert_true(atomic_load(&snapshots_sent) > 60);
    printf("fight-bot play gave up a match without an end after %.1f s\n", took);

    /* The library: a snapshot of a tick the rules cannot reach ends the
     * session at once. */
    be(H_PAST_RULES, 0);
    static ClNet c;
    lib_connect(&c);
    ProtoQueue q;
    memset(&q, 0, sizeof q);
    q.mode = PROTO_QUEUE_BOT;
    snprintf(q.bot, sizeof q.bot, "counter");
    q.rounds_to_win = 1;
    q.round_seconds = 5;
    Err e;
    assert_true(cl_queue(&c, &q, &e) != 0);
    arm("a match session fed a snapshot past its rules");
    while (cl_match(&c)->phase == CL_MATCH_QUEUED || cl_match(&c)->phase == CL_MATCH_LIVE)
        if (cl_poll(&c, 20, &e) < 0)
            fail_msg("%s", e.msg);
    disarm();
    assert_int_equal(cl_match(&c)->phase, CL_MATCH_FAILED);
    has(cl_match(&c)->bad_msg, "past");
    cl_close(&c);
}

/* fight-bot watch on a match whose match_start never comes. */
static void test_watch_without_start(void **state)
{
    (void)state;
    be(H_WATCH_NO_START, 0);
    assert_int_equal(bot("watch 5"), 1);
    has(err, "fight-bot watch: ");
    has(err, "no match_start");
}

/* The server's words reach the terminal escaped, as fightd's log escapes
 * them: no ESC, no bidi control, no newline that makes a line of its own. */
static void test_server_text_escaped(void **state)
{
    (void)state;
    be(H_ERROR_TEXT, 0);
    assert_int_equal(bot("get 5"), 1);
    clean_for_a_terminal(err);
    has(err, "\\x1B]0;owned\\x07\\x0Afight-bot: forged line \\u{202E}");
    assert_null(strstr(err, "\nfight-bot: forged line"));

    /* A line separator and a backslash in names: escaped in the rows. */
    be(H_NAME_ROWS, 0);
    assert_int_equal(bot("list --mine"), 0);
    clean_for_a_terminal(out);
    has(out, "11\tLine\\u{2028}Break\ttester\t");
    has(out, "12\tBack\\\\slash\ttester\t");
    /* A newline in a name is no name: the page is refused, no row forged. */
    assert_int_equal(bot("list --shared"), 1);
    assert_null(strstr(out, "99\tForged"));
    has(err, "attack 13's name has a control character");

    /* The library's error message carries the text escaped. */
    be(H_ERROR_TEXT, 0);
    static ClNet c;
    lib_connect(&c);
    ProtoAttackInfo info;
    Err e;
    assert_int_equal(cl_attack_get(&c, 5, &info, &e), ERR_NOTFOUND);
    has(e.msg, "server: not_found: no such attack\\x1B]0;owned");
    clean_for_a_terminal(e.msg);
    cl_close(&c);
}

/* A short replay chunk: the error says which match, where, and what size
 * was expected and got. */
static void test_short_replay_chunk(void **state)
{
    (void)state;
    be(H_SHORT_CHUNK, 0);
    char path[512], args[1024];
    test_tmp_path(path, sizeof path, "hostile.replay");
    snprintf(args, sizeof args, "replay 7 --out %s", path);
    assert_int_equal(bot(args), 1);
    char want[256];
    snprintf(want, sizeof want,
             "fight-bot replay: %s sent 100 bytes at byte 7168 of match 7's replay (20000 bytes in "
             "all), not the 7168 due there",
             fake.server);
    has(err, want);
    assert_null(strstr(err, "awaits a reply"));
}

/* Replies that do not answer what was asked: each refused, naming what. */
static void test_forged_replies(void **state)
{
    (void)state;
    static ClNet c;
    Err e;
    Rig rig;
    Loadout lo;
    if (rig_load_builtin(&rig, &e) || stock_loadout(&rig, &lo, &e))
        fail_msg("%s", e.msg);

    be(H_FORGE, F_HELLO_VERSION);
    assert_int_equal(cl_connect(&c, fake.server, "test_hostile_server", 0, &e), ERR_VERSION);
    has(e.msg, "protocol");

    be(H_FORGE, F_SAVED_ID);
    lib_connect(&c);
    int64_t id = 0;
    assert_int_equal(cl_attack_save(&c, 5, 1, &lo.attack[0], &id, NULL, &e), ERR_INVALID);
    has(e.msg, "attack 6");
    has(e.msg, "attack 5");
    assert_int_equal(id, 0);

    be(H_FORGE, F_GET_ID);
    ProtoAttackInfo info;
    assert_int_equal(cl_attack_get(&c, 5, &info, &e), ERR_INVALID);
    has(e.msg, "attack 6");

    be(H_FORGE, F_TYPE);
    assert_int_equal(cl_attack_get(&c, 5, &info, &e), ERR_INVALID);
    has(e.msg, "loadout");

    be(H_FORGE, F_LIST_OVER);
    static ProtoAttackListOk page;
    assert_int_equal(cl_attack_list(&c, PROTO_LIST_SHARED, 0, 10, &page, &e), ERR_INVALID);
    has(e.msg, "11 entries");

    be(H_FORGE, F_LIST_BEHIND);
    long seen = 0;
    assert_true(cl_attack_list_each(&c, PROTO_LIST_SHARED, 0, count_attack, &seen, &e) < 0);
    has(e.msg, "after");
    assert_int_equal(seen, 1);

    be(H_FORGE, F_MATCHES_LIVE);
    static ProtoMatchListOk matches;
    assert_int_equal(cl_match_list(&c, PROTO_MATCHES_RECENT, 0, 10, &matches, &e), ERR_INVALID);
    has(e.msg, "live");

    static uint8_t blob[REPLAY_MAX_BYTES];
    size_t len = 0;
    be(H_FORGE, F_REPLAY_MATCH);
    assert_int_equal(cl_replay_fetch(&c, 7, blob, sizeof blob, &len, &e), ERR_INVALID);
    has(e.msg, "match 8");
    be(H_FORGE, F_REPLAY_OFFSET);
    assert_int_equal(cl_replay_fetch(&c, 7, blob, sizeof blob, &len, &e), ERR_INVALID);
    has(e.msg, "byte 7168");

    /* match_starts that do not fit the queue request. */
    static const int starts[3] = {F_START_SIDE, F_START_RULES, F_START_NAME};
    static const char *const why[3] = {"side", "rounds", "control character"};
    for (int k = 0; k < 3; k++) {
        be(H_FORGE, starts[k]);
        cl_match_done(&c);
        ProtoQueue q;
        memset(&q, 0, sizeof q);
        q.mode = PROTO_QUEUE_BOT;
        snprintf(q.bot, sizeof q.bot, "counter");
        q.rounds_to_win = 2;
        assert_true(cl_queue(&c, &q, &e) != 0);
        arm("a match session fed a forged match_start");
        while (cl_match(&c)->phase == CL_MATCH_QUEUED)
            if (cl_poll(&c, 20, &e) < 0)
                fail_msg("%s", e.msg);
        disarm();
        if (cl_match(&c)->phase != CL_MATCH_FAILED)
            fail_msg("case %d: the session took a forged match_start (phase %d)", k,
                     cl_match(&c)->phase);
        has(cl_match(&c)->bad_msg, why[k]);
        assert_int_equal(cl_match_input(&c, 0, 0, &e), ERR_STATE);
    }
    cl_close(&c);
}

static int setup(void **state)
{
    (void)state;
    harness_private_config("hostile_server");
    fake_start(&fake, on_request, on_tick, NULL);
    pthread_t t;
    if (pthread_create(&t, NULL, watchdog, NULL) != 0)
        return -1;
    pthread_detach(t);
    /* Every command but register needs the account: made once. */
    be(H_PLAIN, 0);
    return bot("register") == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    fake_stop(&fake);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_list_cursor_stuck),     cmocka_unit_test(test_list_page_bound),
        cmocka_unit_test(test_matches_cursor_stuck),  cmocka_unit_test(test_start_tick_flood),
        cmocka_unit_test(test_snapshots_without_end), cmocka_unit_test(test_watch_without_start),
        cmocka_unit_test(test_server_text_escaped),   cmocka_unit_test(test_short_replay_chunk),
        cmocka_unit_test(test_forged_replies),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
