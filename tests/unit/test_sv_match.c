/* test_sv_match: fightd's matches driven through a fake import table, with
 * no socket, no storage thread and no clock but the test's. Two players
 * queue and are paired; their inputs arrive tick by tick; the match ends on
 * time and its record is stored exactly once, with the result and the final
 * hash the simulation itself gives for the same inputs; match_end goes to
 * both once the store is acknowledged. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "base/mem.h"
#include "io/rig_file.h"
#include "io/stock.h"
#include "server/sv_match.h"
#include "sim/replay.h"

#define SLOTS 4
#define SENT_MAX 64

/* What the fake server saw. */
typedef struct Fake {
    double now;
    int sent_count;
    ProtoMsg sent[SENT_MAX]; /* reliable messages, in order */
    int sent_slot[SENT_MAX];
    long snapshots[SLOTS];     /* snapshot datagrams per slot */
    uint32_t last_snap[SLOTS]; /* the tick of the newest */
    int errors;
    char last_error[PROTO_MAX_TEXT + 1];
    int stores_live, stores_end;
    DbMatch end_rec;
    uint8_t *blob; /* REPLAY_MAX_BYTES: the end record's replay */
    size_t blob_len;
    char log[256];
    ProtoMsg snap; /* the last snapshot, decoded */
} Fake;

static Fake fake;

static void fake_send(void *ctx, int slot, uint32_t serial, ProtoMsg *m)
{
    (void)serial;
    Fake *f = ctx;
    assert_true(f->sent_count < SENT_MAX);
    f->sent[f->sent_count] = *m;
    f->sent_slot[f->sent_count] = slot;
    f->sent_count++;
}

static void fake_send_bytes(void *ctx, int slot, uint32_t serial, int channel,
                            const uint8_t *bytes, size_t len)
{
    (void)serial;
    (void)channel;
    Fake *f = ctx;
    Err e;
    assert_int_equal(proto_decode(bytes, len, &f->snap, &e), 0);
    assert_int_equal(f->snap.type, PROTO_SNAPSHOT);
    f->snapshots[slot]++;
    f->last_snap[slot] = f->snap.u.snapshot.tick;
}

static void fake_refuse(void *ctx, int slot, uint32_t serial, uint8_t request_type,
                        uint32_t request_id, uint8_t code, const char *fmt, va_list ap)
{
    (void)slot;
    (void)serial;
    (void)request_type;
    (void)request_id;
    (void)code;
    Fake *f = ctx;
    vsnprintf(f->last_error, sizeof f->last_error, fmt, ap);
    f->errors++;
}

static int fake_store(void *ctx, const DbMatch *rec, const uint8_t *replay, size_t len)
{
    Fake *f = ctx;
    if (rec->live) {
        f->stores_live++;
        return 0;
    }
    f->stores_end++;
    f->end_rec = *rec;
    assert_true(len <= REPLAY_MAX_BYTES);
    memcpy(f->blob, replay, len);
    f->blob_len = len;
    return 0;
}

static void fake_log(void *ctx, int slot, uint32_t serial, const char *fmt, va_list ap)
{
    (void)slot;
    (void)serial;
    Fake *f = ctx;
    vsnprintf(f->log, sizeof f->log, fmt, ap);
}

static double fake_now(void *ctx)
{
    return ((Fake *)ctx)->now;
}

static int64_t fake_wall(void *ctx)
{
    (void)ctx;
    return 1798000000;
}

/* The inputs both sides play: fighter 0 swings slot 1 now and then and
 * steps in, fighter 1 guards in bursts and swings slot 2. */
static uint8_t script_input(int side, uint32_t tick)
{
    if (side == 0)
        return (uint8_t)((tick % 45 == 5 ? INPUT_SLOT1 : 0) | (tick % 90 < 20 ? INPUT_FORWARD : 0));
    return (uint8_t)((tick % 70 < 12 ? INPUT_GUARD : 0) | (tick % 61 == 30 ? INPUT_SLOT2 : 0));
}

/* The count of sent messages of type to slot. */
static int sent_of(int slot, int type)
{
    int n = 0;
    for (int i = 0; i < fake.sent_count; i++)
        n += fake.sent_slot[i] == slot && fake.sent[i].type == type;
    return n;
}

static const ProtoMsg *last_sent(int slot, int type)
{
    for (int i = fake.sent_count - 1; i >= 0; i--)
        if (fake.sent_slot[i] == slot && fake.sent[i].type == type)
            return &fake.sent[i];
    return NULL;
}

/* The matches on a fresh fake server at now, ids from next_id, and a queue
 * ticket of mode with the stock loadout. */
static SvMatches *fake_server(double now, int64_t next_id, int mode, SvTicket *ticket)
{
    memset(&fake, 0, sizeof fake);
    fake.now = now;
    fake.blob = mem_alloc(REPLAY_MAX_BYTES);
    assert_non_null(fake.blob);
    const SvMatchImports im = {.ctx = &fake,
                               .send = fake_send,
                               .send_bytes = fake_send_bytes,
                               .refuse = fake_refuse,
                               .store = fake_store,
                               .log = fake_log,
                               .now = fake_now,
                               .wall = fake_wall};
    SvMatches *ms = mem_calloc(1, sizeof *ms);
    assert_non_null(ms);
    Err e;
    assert_int_equal(sv_match_init(ms, SLOTS, &im, 60000, next_id, &e), 0);
    memset(ticket, 0, sizeof *ticket);
    ticket->queue.mode = (uint8_t)mode;
    assert_int_equal(stock_loadout(&ms->rig, &ticket->loadout, &e), 0);
    return ms;
}

static void test_two_fighters_to_a_stored_match(void **state)
{
    (void)state;
    Err e;
    SvTicket ticket;
    SvMatches *ms = fake_server(1000.0, 500, PROTO_QUEUE_PLAYER, &ticket);
    ticket.queue.rounds_to_win = 1;
    ticket.queue.round_seconds = 4;
    const SvMatchConn alice = {1, 41, 7}, bob = {2, 42, 8};

    /* alice waits; bob's queue pairs them at once. */
    sv_match_queue(ms, &alice, alice.player, "alice", 11, &ticket);
    assert_int_equal(sent_of(1, PROTO_OK), 1);
    assert_int_equal(ms->nwaiting, 1);
    assert_int_equal(fake.stores_live, 0);
    sv_match_queue(ms, &bob, bob.player, "bob", 12, &ticket);
    assert_int_equal(fake.errors, 0);
    assert_int_equal(ms->nwaiting, 0);
    assert_int_equal(sent_of(2, PROTO_OK), 1);
    assert_int_equal(fake.stores_live, 1);
    const ProtoMsg *sa = last_sent(1, PROTO_MATCH_START), *sb = last_sent(2, PROTO_MATCH_START);
    assert_non_null(sa);
    assert_non_null(sb);
    assert_int_equal(sa->u.start.match_id, 500);
    assert_int_equal(sa->u.start.side, 0);
    assert_int_equal(sb->u.start.side, 1);
    assert_string_equal(sa->u.start.name[0], "alice");
    assert_string_equal(sa->u.start.name[1], "bob");
    /* One match at a time: alice cannot queue again. */
    sv_match_queue(ms, &alice, alice.player, "alice", 13, &ticket);
    assert_int_equal(fake.errors, 1);
    assert_non_null(strstr(fake.last_error, "one match at a time"));

    /* The simulation's own run of the same match, beside it. */
    const SvMatch *m = &ms->match[0];
    assert_int_equal(m->phase, SV_MATCH_LEAD);
    MatchSetup *setup = mem_alloc(sizeof *setup);
    assert_non_null(setup);
    *setup = m->setup;
    MatchState st;
    match_start(setup, &st);

    /* Each tick: both fighters' inputs for the tick about to be stepped,
     * then the tick. */
    int ticks = 0;
    while (m->phase == SV_MATCH_LEAD || m->phase == SV_MATCH_RUNNING) {
        assert_true(ticks++ < SV_LEAD_TICKS + MATCH_MAX_TICKS);
        uint32_t t = m->st.tick;
        const SvMatchConn *who[2] = {&alice, &bob};
        for (int side = 0; side < 2; side++) {
            ProtoInput in;
            memset(&in, 0, sizeof in);
            in.match_id = 500;
            in.tick = t;
            in.count = 1;
            in.input[0] = script_input(side, t);
            sv_match_input(ms, who[side], &in);
        }
        int stepping = m->phase == SV_MATCH_RUNNING || m->lead == 1;
        fake.now += 1.0 / SV_TICK_HZ;
        sv_match_tick(ms, 0.0);
        if (stepping && st.phase != MATCH_OVER && st.tick < MATCH_MAX_TICKS) {
            uint8_t both[MATCH_FIGHTERS] = {script_input(0, st.tick), script_input(1, st.tick)};
            match_step(setup, &st, both, NULL);
        }
    }
    assert_int_equal(fake.errors, 1); /* no input was refused */
    assert_int_equal(m->phase, SV_MATCH_STORING);
    assert_int_equal(st.phase, MATCH_OVER);

    /* Stored once, with the simulation's result and hash. */
    assert_int_equal(fake.stores_end, 1);
    const DbMatch *rec = &fake.end_rec;
    assert_int_equal(rec->id, 500);
    assert_int_equal(rec->live, 0);
    assert_int_equal(rec->player[0], 7);
    assert_int_equal(rec->player[1], 8);
    assert_int_equal(rec->ticks, st.tick);
    assert_int_equal(rec->result.outcome, PROTO_OUTCOME_FINISHED);
    assert_int_equal(rec->result.winner, st.winner);
    assert_int_equal(rec->result.rounds_won[0], st.fighter[0].rounds_won);
    assert_int_equal(rec->result.rounds_won[1], st.fighter[1].rounds_won);
    assert_true(rec->final_hash == match_hash(&st));
    assert_int_equal(rec->ended_at, 1798000000);
    assert_int_equal(rec->started_at, 1798000000);
    /* Its replay holds the inputs played and re-simulates to that hash. */
    Replay *r = mem_alloc(sizeof *r);
    assert_non_null(r);
    assert_int_equal(replay_decode(fake.blob, fake.blob_len, r, &e), 0);
    assert_int_equal(r->ticks, st.tick);
    for (uint32_t t = 0; t < r->ticks; t++) {
        assert_int_equal(r->input[t][0], script_input(0, t));
        assert_int_equal(r->input[t][1], script_input(1, t));
    }
    assert_true(r->final_hash == match_hash(&st));
    /* Both saw every tick's snapshot, the last one the match's end. */
    for (int slot = 1; slot <= 2; slot++) {
        assert_int_equal(fake.snapshots[slot], st.tick);
        assert_int_equal(fake.last_snap[slot], st.tick);
    }

    /* More ticks store nothing more; match_end waits for the store. */
    for (int k = 0; k < 10; k++)
        sv_match_tick(ms, 0.0);
    assert_int_equal(fake.stores_end, 1);
    assert_int_equal(sent_of(1, PROTO_MATCH_END), 0);
    assert_int_equal(sv_match_storing(ms), 1);
    SvStored stored;
    memset(&stored, 0, sizeof stored);
    stored.match_id = 500;
    stored.ok = 1;
    sv_match_stored(ms, &stored);
    for (int slot = 1; slot <= 2; slot++) {
        const ProtoMsg *end = last_sent(slot, PROTO_MATCH_END);
        assert_non_null(end);
        assert_int_equal(end->u.end.stored, 1);
        assert_true(end->u.end.final_hash == match_hash(&st));
        assert_int_equal(end->u.end.ticks, st.tick);
    }
    assert_int_equal(sv_match_storing(ms), 0);
    assert_int_equal(m->phase, SV_MATCH_FREE);
    assert_int_equal(ms->finished, 1);

    /* Free again: alice may queue once more. */
    sv_match_queue(ms, &alice, alice.player, "alice", 14, &ticket);
    assert_int_equal(fake.errors, 1);
    assert_int_equal(ms->nwaiting, 1);
    /* Her connection goes: out of the queue. */
    sv_match_gone(ms, &alice);
    assert_int_equal(ms->nwaiting, 0);

    sv_match_free(ms);
    mem_free(ms);
    mem_free(setup);
    mem_free(r);
    mem_free(fake.blob);
}

/* A fighter whose connection goes forfeits: one record, the other wins. */
static void test_a_fighter_gone_forfeits(void **state)
{
    (void)state;
    SvTicket ticket;
    SvMatches *ms = fake_server(50.0, 9, PROTO_QUEUE_BOT, &ticket);
    snprintf(ticket.queue.bot, sizeof ticket.queue.bot, "%s", stock_bot_name(0));
    const SvMatchConn carol = {3, 77, 5};
    sv_match_queue(ms, &carol, carol.player, "carol", 1, &ticket);
    assert_int_equal(fake.errors, 0);
    assert_non_null(last_sent(3, PROTO_MATCH_START));
    for (int k = 0; k < SV_LEAD_TICKS + 20; k++) {
        fake.now += 1.0 / SV_TICK_HZ;
        sv_match_tick(ms, 0.0);
    }
    sv_match_gone(ms, &carol);
    assert_int_equal(fake.stores_end, 1);
    assert_int_equal(fake.end_rec.result.outcome, PROTO_OUTCOME_FORFEIT);
    assert_int_equal(fake.end_rec.result.winner, 1);
    assert_int_equal(ms->forfeits, 1);
    sv_match_free(ms);
    mem_free(ms);
    mem_free(fake.blob);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_fighters_to_a_stored_match),
        cmocka_unit_test(test_a_fighter_gone_forfeits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
