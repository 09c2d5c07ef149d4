/* test_cl_match: the client's match session as the state machine it is,
 * with no network and no clock but the test's: a queue asked, the
 * match_start a server would send, snapshots of the server's own simulation
 * (one stale, one whose hash lies), inputs with their history, the clock,
 * and a snapshot of a tick past the rules, which fails the session. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "base/mem.h"
#include "io/rig_file.h"
#include "io/stock.h"
#include "net/cl_check.h"
#include "net/cl_match.h"

/* What a server would have: the setup and the state it steps. */
typedef struct Server {
    Rig rig;
    MatchSetup setup;
    MatchState st;
    ProtoMsg msg; /* the message it sends */
} Server;

static void server_start(Server *sv, const ProtoQueue *q, uint64_t match_id)
{
    Err e;
    assert_int_equal(rig_load_builtin(&sv->rig, &e), 0);
    Loadout lo[MATCH_FIGHTERS];
    assert_int_equal(stock_loadout(&sv->rig, &lo[0], &e), 0);
    lo[1] = lo[0];
    MatchOptions o;
    memset(&o, 0, sizeof o);
    o.rounds_to_win = q->rounds_to_win;
    o.round_ticks = q->round_seconds * RULES_TICK_HZ;
    o.seed = 12345;
    assert_int_equal(match_setup(&sv->setup, &sv->rig, lo, &o, &e), 0);
    match_start(&sv->setup, &sv->st);
    ProtoMsg *m = &sv->msg;
    memset(m, 0, sizeof *m);
    m->type = PROTO_MATCH_START;
    ProtoMatchStart *s = &m->u.start;
    s->match_id = match_id;
    s->side = 0;
    snprintf(s->name[0], sizeof s->name[0], "alice");
    snprintf(s->name[1], sizeof s->name[1], "bob");
    s->sim_version = RULES_SIM_VERSION;
    s->rig_digest = sv->setup.rig_digest;
    s->setup_digest = sv->setup.digest;
    s->options = sv->setup.options;
    s->input_delay = 3;
    s->lead_ticks = 30;
    s->tick = 0;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        s->loadout_count[f] = (uint8_t)lo[f].count;
        for (int i = 0; i < lo[f].count; i++)
            s->loadout[f][i] = lo[f].attack[i];
    }
}

/* The snapshot of the server's state now. */
static const ProtoMsg *server_snapshot(Server *sv, uint64_t match_id)
{
    ProtoMsg *m = &sv->msg;
    memset(m, 0, sizeof *m);
    m->type = PROTO_SNAPSHOT;
    m->u.snapshot.match_id = match_id;
    m->u.snapshot.tick = sv->st.tick;
    m->u.snapshot.hash = match_hash(&sv->st);
    match_serialize(&sv->st, m->u.snapshot.state);
    return m;
}

static void server_step(Server *sv, int ticks)
{
    for (int k = 0; k < ticks; k++) {
        uint8_t in[MATCH_FIGHTERS] = {(uint8_t)(sv->st.tick % 40 == 3 ? INPUT_SLOT1 : 0),
                                      (uint8_t)(sv->st.tick % 50 < 8 ? INPUT_GUARD : 0)};
        match_step(&sv->setup, &sv->st, in, NULL);
    }
}

static void test_a_match_without_a_network(void **state)
{
    (void)state;
    Server *sv = mem_calloc(1, sizeof *sv);
    ClMatch *m = mem_calloc(1, sizeof *m);
    ProtoMsg *out = mem_calloc(1, sizeof *out);
    assert_non_null(sv);
    assert_non_null(m);
    assert_non_null(out);
    Err e;
    double now = 100.0;

    /* Nothing asked: a match_start is dropped, and the session stays NONE. */
    ProtoQueue q;
    memset(&q, 0, sizeof q);
    q.mode = PROTO_QUEUE_PLAYER;
    q.rounds_to_win = 1;
    q.round_seconds = 5;
    server_start(sv, &q, 77);
    assert_int_equal(clm_file(m, &sv->msg, &sv->rig, now), CLM_BAD);
    assert_int_equal(m->phase, CL_MATCH_NONE);
    assert_non_null(strstr(m->bad_msg, "nothing asked for"));
    assert_int_equal(clm_input(m, 0, INPUT_SLOT1, out, &e), ERR_STATE);

    /* Asked: queued, and busy until the match is over. */
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = PROTO_QUEUE;
    req.u.queue = q;
    assert_int_equal(clm_busy(m, &e), 0);
    clm_asked(m, &req, 5, now);
    assert_int_equal(m->phase, CL_MATCH_QUEUED);
    assert_int_equal(clm_busy(m, &e), ERR_STATE);

    /* match_start: LIVE, the setup built as the server's, the clock in the
     * lead-in (half a second before tick 0). */
    assert_int_equal(clm_file(m, &sv->msg, &sv->rig, now), CLM_STARTED);
    assert_int_equal(m->phase, CL_MATCH_LIVE);
    assert_int_equal(m->setup_ok, 1);
    assert_true(m->setup.digest == sv->setup.digest);
    assert_true(clm_server_tick(m, now, 0.0) == -30.0);
    assert_int_equal(clm_next_tick(m, now, 0.0), 0);
    assert_true(clm_state(m)->tick == 0);

    /* Snapshots of the server's own state: taken, newest first. */
    now += 0.5;
    server_step(sv, 1);
    assert_int_equal(clm_file(m, server_snapshot(sv, 77), &sv->rig, now), CLM_SNAPSHOT);
    now += 10.0 / RULES_TICK_HZ;
    server_step(sv, 10);
    assert_int_equal(clm_file(m, server_snapshot(sv, 77), &sv->rig, now), CLM_SNAPSHOT);
    assert_int_equal(m->snapshots, 2);
    assert_int_equal(clm_snapshot(m, 0)->tick, 11);
    assert_int_equal(clm_snapshot(m, 1)->tick, 1);
    assert_null(clm_snapshot(m, 2));
    assert_true(match_hash(clm_state(m)) == match_hash(&sv->st));
    /* The clock follows the arrivals: tick 11 now, plus half the ping. */
    assert_true(fabs(clm_server_tick(m, now, 0.0) - 11.0) < 1e-6);
    assert_true(fabs(clm_server_tick(m, now, 100.0) - 14.0) < 1e-6);
    assert_int_equal(clm_next_tick(m, now, 0.0), 14); /* plus the input delay */
    /* Of ticks 1 .. 11 two came. */
    assert_true(fabs(clm_loss(m) - 9.0 / 11.0) < 1e-9);

    /* The same tick again is stale; a hash that lies is bad; neither is kept. */
    assert_int_equal(clm_file(m, server_snapshot(sv, 77), &sv->rig, now), CLM_STALE);
    server_step(sv, 1);
    ProtoMsg *lie = &sv->msg;
    server_snapshot(sv, 77);
    lie->u.snapshot.hash ^= 1;
    assert_int_equal(clm_file(m, lie, &sv->rig, now), CLM_BAD);
    assert_non_null(strstr(m->bad_msg, "hashes to"));
    assert_int_equal(m->stale, 1);
    assert_int_equal(m->bad, 1); /* the session began afresh at the queue */
    assert_int_equal(clm_snapshot(m, 0)->tick, 11);
    /* Another match's snapshot is nothing of this session's. */
    assert_int_equal(clm_file(m, server_snapshot(sv, 78), &sv->rig, now), CLM_NONE);

    /* Inputs: what to send, with the history; skipped ticks hold the bits. */
    assert_int_equal(clm_input(m, 2, INPUT_SLOT1, out, &e), 0);
    assert_int_equal(out->type, PROTO_INPUT);
    assert_int_equal(out->u.input.match_id, 77);
    assert_int_equal(out->u.input.tick, 2);
    assert_int_equal(out->u.input.count, 3);
    assert_int_equal(out->u.input.input[0], INPUT_SLOT1);
    assert_int_equal(out->u.input.input[1], 0);
    assert_int_equal(clm_input(m, 5, INPUT_GUARD, out, &e), 0);
    assert_int_equal(out->u.input.input[0], INPUT_GUARD);
    assert_int_equal(out->u.input.input[1], INPUT_SLOT1); /* ticks 3, 4 held it */
    assert_int_equal(out->u.input.input[2], INPUT_SLOT1);
    assert_int_equal(out->u.input.input[3], INPUT_SLOT1);
    assert_int_equal(m->input_next, 6);
    assert_int_equal(clm_input(m, 5, 0, out, &e), ERR_INVALID);
    assert_int_equal(clm_input(m, 6 + CL_INPUT_RING, 0, out, &e), ERR_RANGE);
    assert_int_equal(m->inputs_sent, 0); /* the driver counts what it sent */

    /* A snapshot of a tick past the rules fails the session. */
    uint32_t most = cl_check_max_ticks(&m->start.options);
    server_snapshot(sv, 77);
    sv->msg.u.snapshot.tick = most + 1;
    assert_int_equal(clm_file(m, &sv->msg, &sv->rig, now), CLM_FAILED);
    assert_int_equal(m->phase, CL_MATCH_FAILED);
    assert_non_null(strstr(m->bad_msg, "past the"));
    assert_int_equal(clm_input(m, 6, 0, out, &e), ERR_STATE);
    clm_done(m);
    assert_int_equal(m->phase, CL_MATCH_NONE);
    assert_int_equal(m->request_id, 0);

    mem_free(sv);
    mem_free(m);
    mem_free(out);
}

/* The deadlines, on the test's clock: a bot queue without its match_start,
 * and a live match that outlives its rules. */
static void test_deadlines_on_the_given_clock(void **state)
{
    (void)state;
    ClMatch *m = mem_calloc(1, sizeof *m);
    Server *sv = mem_calloc(1, sizeof *sv);
    assert_non_null(m);
    assert_non_null(sv);
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = PROTO_QUEUE;
    req.u.queue.mode = PROTO_QUEUE_BOT;
    snprintf(req.u.queue.bot, sizeof req.u.queue.bot, "counter");
    clm_asked(m, &req, 9, 10.0);
    assert_int_equal(clm_expire(m, 10.0 + CL_MATCH_START_S - 0.1), CLM_NONE);
    assert_int_equal(clm_expire(m, 10.0 + CL_MATCH_START_S + 0.1), CLM_FAILED);
    assert_non_null(strstr(m->bad_msg, "no match_start within"));

    clm_done(m);
    req.u.queue.mode = PROTO_QUEUE_PLAYER;
    req.u.queue.rounds_to_win = 1;
    req.u.queue.round_seconds = 2;
    clm_asked(m, &req, 10, 20.0);
    assert_int_equal(clm_expire(m, 1000.0), CLM_NONE); /* a player may wait */
    server_start(sv, &req.u.queue, 5);
    assert_int_equal(clm_file(m, &sv->msg, &sv->rig, 1000.0), CLM_STARTED);
    assert_int_equal(clm_expire(m, m->give_up_at - 0.1), CLM_NONE);
    assert_int_equal(clm_expire(m, m->give_up_at + 0.1), CLM_FAILED);
    assert_non_null(strstr(m->bad_msg, "outlived its rules"));
    mem_free(m);
    mem_free(sv);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_match_without_a_network),
        cmocka_unit_test(test_deadlines_on_the_given_clock),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
