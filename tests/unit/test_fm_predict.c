/* test_fm_predict: the prediction module against a simulated server.
 *
 * The server is a match stepped a tick at a time, as fightd will: fighter 1 a
 * stock bot script, fighter 0's input whatever has arrived from the client
 * for that tick, else the last one it applied (the rule for a missing
 * input). The client decides its input for tick c + D (the fixed input delay)
 * by a bot script looking at its own prediction, sends it with the seven
 * before it (PROTO_INPUT_HISTORY), and draws two frames a tick. Both ways the
 * packets are delayed by whole ticks and lost at random (seeded).
 *
 * What must hold:
 *  - once the corrections arrive, the client's state is the server's: the
 *    match's last state and its outcome, to the bit;
 *  - the reconciliation is exact: whenever the server applied the client's
 *    inputs as given and the opponent held its last input, the prediction
 *    after a snapshot equals the server's state at the same tick;
 *  - the server's outcome is the authoritative run: its recorded replay
 *    verifies;
 *  - most ticks are predicted right under 100 ms of round trip;
 *  - the smoothing: a correction never moves the drawn fighter at the moment
 *    it arrives, the offset decays as exp(-t / tau), and no frame moves the
 *    drawn blade tip by much more than the prediction itself moved it;
 *  - the opponent's side, FmTimeline: snapshots at jittered times drawn
 *    between the two around a moment, held at both ends.
 */
#include "test_util.h"

#include "fight/fm_predict.h"
#include "sim/input.h"
#include "sim/replay.h"

#define HISTORY 8 /* inputs per packet, as PROTO_INPUT_HISTORY */
#define QUEUE 64
#define FRAMES_PER_TICK 2

typedef struct Packet {
    uint32_t due;  /* the tick it arrives */
    uint32_t tick; /* input: the newest input's tick; snapshot: unused */
    uint8_t input[HISTORY];
    int count;
    MatchState st; /* snapshot */
} Packet;

typedef struct Pipe {
    int delay, jitter, loss_per_mille;
    TestRng rng;
    int count;
    Packet p[QUEUE];
} Pipe;

typedef struct Case {
    const char *name;
    int up, down, jitter, input_delay, loss_per_mille;
    const char *server_bot, *client_bot;
    uint64_t seed;
    double min_agree; /* the share of ticks predicted right */
    int corrects;     /* the case must see corrections of the player's own moves */
} Case;

/* Everything the server did, by tick. */
static uint8_t applied[MATCH_MAX_TICKS][2];
static int on_time[MATCH_MAX_TICKS]; /* the client's input for the tick was there in time */
static uint64_t server_hash[MATCH_MAX_TICKS + 1];
static uint64_t server_own[MATCH_MAX_TICKS + 1]; /* fighter 0's struct, hashed */
static uint64_t first_guess[MATCH_MAX_TICKS + 1];
static int guessed[MATCH_MAX_TICKS + 1];
static uint8_t client_input[MATCH_MAX_TICKS + 16];

static void pipe_send(Pipe *q, const Packet *p, uint32_t now)
{
    if ((int)(test_rng_next(&q->rng) % 1000) < q->loss_per_mille)
        return;
    assert_true(q->count < QUEUE);
    q->p[q->count] = *p;
    q->p[q->count].due =
        now + (uint32_t)q->delay + (uint32_t)(test_rng_next(&q->rng) % (uint64_t)(q->jitter + 1));
    q->count++;
}

/* The next packet due by now, in order sent; 0 when none. */
static int pipe_take(Pipe *q, uint32_t now, Packet *out)
{
    if (!q->count || q->p[0].due > now)
        return 0;
    *out = q->p[0];
    memmove(&q->p[0], &q->p[1], (size_t)(q->count - 1) * sizeof q->p[0]);
    q->count--;
    return 1;
}

static uint64_t fighter_hash(const Fighter *f)
{
    uint64_t h = 1469598103934665603ull;
    const unsigned char *b = (const unsigned char *)f;
    for (size_t i = 0; i < sizeof *f; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static Vec3 tip_of(const MatchSetup *s, const FmFighterView *v, int f)
{
    RigArm arm;
    rig_arm(&s->rig, &v->arm, &arm);
    Mat4 body = fm_body(f, v->z_m);
    return mat4_transform_point(&body, arm.blade_tip);
}

/* A pending check of the reconciliation: the prediction after the snapshot
 * of tick `from` stood at tick `head` with this hash. */
typedef struct Pending {
    uint32_t from, head;
    uint64_t hash;
    uint8_t their; /* the opponent's input the prediction held */
} Pending;

static void run_case(const Case *c)
{
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    test_stock_loadout(&rig, &lo[0], 0);
    test_stock_loadout(&rig, &lo[1], 1);
    static MatchSetup setup;
    MatchOptions o = {0, 0, 0, c->seed};
    Err e;
    if (match_setup(&setup, &rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    static ScriptProgram server_prog, client_prog;
    test_load_bot(c->server_bot, &server_prog);
    test_load_bot(c->client_bot, &client_prog);

    ScriptBot server_bot, client_bot;
    script_bot_init(&server_bot, &server_prog, c->seed * 7 + 1);
    script_bot_init(&client_bot, &client_prog, c->seed * 7 + 2);
    static Replay replay;
    MatchState server;
    match_start(&setup, &server);
    replay_begin(&replay, &setup);
    static FmPredict p;
    fm_predict_init(&p, &setup, 0);

    static Pipe up, down;
    memset(&up, 0, sizeof up);
    memset(&down, 0, sizeof down);
    up.delay = c->up;
    down.delay = c->down;
    up.jitter = down.jitter = c->jitter;
    up.loss_per_mille = down.loss_per_mille = c->loss_per_mille;
    test_rng_seed(&up.rng, c->seed ^ 0xA5A5);
    test_rng_seed(&down.rng, c->seed ^ 0x5A5A);

    static uint8_t recv[MATCH_MAX_TICKS + 16];
    static int have[MATCH_MAX_TICKS + 16];
    memset(have, 0, sizeof have);
    memset(guessed, 0, sizeof guessed);
    memset(on_time, 0, sizeof on_time);
    uint8_t last_applied = 0;
    server_hash[0] = match_hash(&server);
    server_own[0] = fighter_hash(&server.fighter[0]);

    static Pending pending[4096];
    int pending_count = 0, exact = 0, corrections = 0;
    float worst_jump_excess = 0.0f, worst_at_arrival = 0.0f;
    int decay_checked = 0;
    Vec3 last_drawn = {0, 0, 0}, last_pred = {0, 0, 0};
    int have_last = 0;
    float last_offset_tip = 0.0f;
    const float dt = 1.0f / (RULES_TICK_HZ * FRAMES_PER_TICK);
    float since_correction = 1e9f, offset_at_correction = 0.0f;
    uint32_t end_tick = 0;
    int over_for = 0;

    for (uint32_t now = 0; over_for < c->down + c->jitter + 3; now++) {
        assert_true(now < MATCH_MAX_TICKS);
        /* The server's tick: the inputs that arrived, then the step. */
        Packet pk;
        while (pipe_take(&up, now, &pk))
            for (int k = 0; k < pk.count; k++) {
                uint32_t t = pk.tick - (uint32_t)k;
                if (t >= server.tick && !have[t]) {
                    have[t] = 1;
                    recv[t] = pk.input[k];
                }
            }
        if (server.phase != MATCH_OVER) {
            uint32_t t = server.tick;
            uint8_t in[2];
            in[0] = have[t] ? recv[t] : last_applied;
            on_time[t] = have[t];
            in[1] = script_bot_tick(&server_prog, &server_bot, &setup, &server, 1);
            last_applied = in[0];
            applied[t][0] = in[0];
            applied[t][1] = in[1];
            match_step(&setup, &server, in, NULL);
            replay_record(&replay, in, &server);
            server_hash[server.tick] = match_hash(&server);
            server_own[server.tick] = fighter_hash(&server.fighter[0]);
            end_tick = server.tick;
            /* The reconciliation checks that have come due. */
            for (int i = 0; i < pending_count;) {
                Pending *q = &pending[i];
                if (q->head > server.tick) {
                    i++;
                    continue;
                }
                int known = 1;
                for (uint32_t u = q->from; u < q->head && known; u++)
                    known =
                        on_time[u] && applied[u][0] == client_input[u] && applied[u][1] == q->their;
                if (known) {
                    exact++;
                    if (q->hash != server_hash[q->head])
                        fail_msg("%s: after the snapshot of tick %u the prediction at tick %u "
                                 "differs from the server's, though every input was known",
                                 c->name, q->from, q->head);
                }
                pending[i] = pending[--pending_count];
            }
        } else {
            over_for++;
        }
        /* The server's state goes out; the last one is sent until it lands. */
        pk.st = server;
        pipe_send(&down, &pk, now);

        /* The client: what came from the server, ... */
        float alpha = 1.0f;
        while (pipe_take(&down, now, &pk)) {
            FmFighterView before, after;
            fm_predict_view(&p, alpha, 0.0f, &before);
            if (fm_predict_snapshot(&p, &pk.st, alpha)) {
                corrections++;
                fm_predict_view(&p, alpha, 0.0f, &after);
                float jump = vec3_distance(tip_of(&setup, &before, 0), tip_of(&setup, &after, 0));
                if (p.head.round == p.prev.round && jump > worst_at_arrival)
                    worst_at_arrival = jump;
                since_correction = 0.0f;
                offset_at_correction = fm_predict_offset_rad(&p);
                /* The frames go on from the fighter as drawn now. */
                FmFighterView plain;
                fm_view_fighter(&setup, &p.prev, &p.head, alpha, 0, &plain);
                last_drawn = tip_of(&setup, &after, 0);
                last_pred = tip_of(&setup, &plain, 0);
                last_offset_tip = vec3_distance(last_drawn, last_pred);
            }
            if (pending_count < 4096)
                pending[pending_count++] = (Pending){p.auth.tick, p.head.tick, match_hash(&p.head),
                                                     (uint8_t)p.auth.fighter[1].held};
        }
        /* ... its input for tick now + D, decided on its prediction, ... */
        uint32_t t = now + (uint32_t)c->input_delay;
        fm_predict_advance(&p, t);
        uint8_t mine = p.head.phase == MATCH_OVER
                           ? 0
                           : script_bot_tick(&client_prog, &client_bot, &setup, &p.head, 0);
        if (p.head.tick == t) {
            client_input[t] = mine;
            fm_predict_input(&p, t, mine);
            Packet in;
            memset(&in, 0, sizeof in);
            in.tick = t;
            for (int k = 0; k < HISTORY && (uint32_t)k <= t; k++)
                in.input[in.count++] = client_input[t - (uint32_t)k];
            pipe_send(&up, &in, now);
        }
        if (!guessed[p.head.tick]) {
            guessed[p.head.tick] = 1;
            first_guess[p.head.tick] = fighter_hash(&p.head.fighter[0]);
        }
        /* ... and two frames drawn between the last two predicted ticks. */
        for (int fr = 1; fr <= FRAMES_PER_TICK; fr++) {
            float a = (float)fr / FRAMES_PER_TICK;
            FmFighterView plain, drawn;
            fm_view_fighter(&setup, &p.prev, &p.head, a, 0, &plain);
            float offset_before = fm_predict_offset_rad(&p);
            fm_predict_view(&p, a, dt, &drawn);
            Vec3 dtip = tip_of(&setup, &drawn, 0), ptip = tip_of(&setup, &plain, 0);
            if (have_last && p.head.round == p.prev.round) {
                float excess = vec3_distance(dtip, last_drawn) - vec3_distance(ptip, last_pred);
                /* What the offset may add in a frame: its share that decays,
                 * twice over for turning about a moving arm, and a millimetre. */
                float allowed =
                    2.0f * last_offset_tip * (1.0f - expf(-dt / FM_PREDICT_SMOOTH_S)) + 1e-3f;
                if (excess - allowed > worst_jump_excess)
                    worst_jump_excess = excess - allowed;
            }
            since_correction += dt;
            if (since_correction > 0.4f && since_correction < 0.4f + dt &&
                offset_at_correction > 1e-4f) {
                decay_checked++;
                assert_true(offset_before <= offset_at_correction * expf(-0.39f / 0.08f) + 1e-5f);
            }
            last_drawn = dtip;
            last_pred = ptip;
            last_offset_tip = vec3_distance(dtip, ptip);
            have_last = 1;
        }
    }
    replay_end(&replay, &server, REPLAY_FINISHED, server.winner);

    /* Once the corrections are in, the client's match is the server's. */
    assert_int_equal(server.phase, MATCH_OVER);
    fm_predict_advance(&p, end_tick + 10);
    if (match_hash(&p.head) != match_hash(&server))
        fail_msg("%s: the client ends on %016llx, the server on %016llx", c->name,
                 (unsigned long long)match_hash(&p.head), (unsigned long long)match_hash(&server));
    assert_int_equal(p.head.winner, server.winner);
    assert_int_equal(p.head.round_count, server.round_count);
    /* The server's run is the authority: its replay re-simulates to it. */
    ReplayCheck check;
    if (replay_verify(&replay, &rig, &check, &e))
        fail_msg("%s: %s", c->name, e.msg);
    assert_true(check.hash == match_hash(&server));

    /* How often the first prediction of a tick was right. */
    int right = 0, total = 0;
    for (uint32_t t = 1; t <= end_tick; t++)
        if (guessed[t]) {
            total++;
            right += first_guess[t] == server_own[t];
        }
    double agree = total ? (double)right / total : 0.0;
    printf("%s: %u ticks, %d corrections (%u snapshots, %u stale), %.1f%% of ticks predicted "
           "right, %d exact reconciliations checked, worst tip error %.3f m, drawn jump at a "
           "correction %.6f m, worst excess jump %.6f m, %d decays checked\n",
           c->name, end_tick, corrections, p.snapshots, p.stale, 100.0 * agree, exact,
           (double)p.max_error_m, (double)worst_at_arrival, (double)worst_jump_excess,
           decay_checked);
    assert_true(exact >= 20);
    assert_true(agree >= c->min_agree);
    assert_true(worst_at_arrival < 1e-4f);
    assert_true(worst_jump_excess <= 0.0f);
    if (c->corrects) {
        assert_true(p.max_error_m > 0.01f);
        assert_true(decay_checked > 0);
    }
}

static void test_no_latency(void **state)
{
    (void)state;
    /* The input one tick ahead: it is there when the server steps. */
    Case c = {"no latency", 0, 0, 0, 1, 0, "counter", "aggressive", 11, 1.0, 0};
    run_case(&c);
}

static void test_100ms_with_loss(void **state)
{
    (void)state;
    /* 50 ms each way (3 ticks), the inputs 4 ticks ahead, 2% lost. */
    Case c = {"100 ms, 2% loss", 3, 3, 0, 4, 20, "aggressive", "chain_heavy", 5, 0.95, 0};
    run_case(&c);
    Case d = {"100 ms, 2% loss, random", 3, 3, 0, 4, 20, "random", "counter", 9, 0.95, 0};
    run_case(&d);
}

static void test_jitter_and_late_inputs(void **state)
{
    (void)state;
    /* 33 to 100 ms each way and 10% lost: some inputs come after their tick
     * and the server repeats the last one, so the player's own moves are
     * corrected. */
    Case c = {"jitter, 10% loss", 2, 2, 4, 4, 100, "aggressive", "random", 3, 0.5, 1};
    run_case(&c);
    Case d = {"jitter, late inputs", 2, 2, 4, 3, 50, "defensive", "aggressive", 4, 0.5, 1};
    run_case(&d);
}

/* The opponent's side: snapshots kept with their irregular arrival times
 * and drawn between the two around a moment (now minus the interpolation
 * delay), held at both ends, across the ring's wrap. */
static void test_timeline(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    test_stock_loadout(&rig, &lo[0], 0);
    test_stock_loadout(&rig, &lo[1], 1);
    static MatchSetup setup;
    Err e;
    if (match_setup(&setup, &rig, lo, NULL, &e))
        fail_msg("%s", e.msg);
    static FmTimeline tl;
    fm_timeline_reset(&tl);
    const MatchState *from, *to;
    float alpha;
    assert_int_equal(fm_timeline_sample(&tl, 1.0, &from, &to, &alpha), ERR_STATE);
    assert_null(fm_timeline_newest(&tl));
    MatchState st;
    match_start(&setup, &st);
    TestRng rng;
    test_rng_seed(&rng, 77);
    double at[200];
    uint8_t in[2] = {INPUT_FORWARD, INPUT_SLOT2};
    for (int i = 0; i < 200; i++) {
        match_step(&setup, &st, in, NULL);
        /* 16.7 ms apart on average, jittered by up to 10 ms */
        at[i] = (i ? at[i - 1] : 0.0) + 0.0167 + (double)test_rng_float(&rng, -0.005f, 0.005f);
        fm_timeline_push(&tl, &st, at[i]);
    }
    assert_int_equal(tl.count, FM_TIMELINE_TICKS);
    assert_int_equal(fm_timeline_newest(&tl)->tick, 200);
    int oldest = 200 - FM_TIMELINE_TICKS;
    /* Before the oldest kept, after the newest: held there. */
    assert_int_equal(fm_timeline_sample(&tl, 0.0, &from, &to, &alpha), ERR_OK);
    assert_true(from == to && from->tick == (uint32_t)oldest + 1 && alpha == 0.0f);
    fm_timeline_sample(&tl, at[199] + 1.0, &from, &to, &alpha);
    assert_true(from == to && from->tick == 200 && alpha == 1.0f);
    /* Between: the two around it, alpha its share of their gap. */
    for (int i = oldest + 1; i < 199; i++) {
        double t = at[i] + 0.3 * (at[i + 1] - at[i]);
        fm_timeline_sample(&tl, t, &from, &to, &alpha);
        assert_int_equal(from->tick, i + 1);
        assert_int_equal(to->tick, i + 2);
        assert_float_near(alpha, 0.3, 1e-4);
        FmFighterView v;
        fm_view_fighter(&setup, from, to, alpha, 1, &v);
        float z0 = (float)from->fighter[1].z_mm * 0.001f, z1 = (float)to->fighter[1].z_mm * 0.001f;
        assert_float_near(v.z_m, z0 + 0.3f * (z1 - z0), 1e-4);
        assert_int_equal(v.fighter.state, from->fighter[1].state); /* the nearer tick */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_timeline),
        cmocka_unit_test(test_no_latency),
        cmocka_unit_test(test_100ms_with_loss),
        cmocka_unit_test(test_jitter_and_late_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
