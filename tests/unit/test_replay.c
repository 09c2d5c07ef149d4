/* test_replay: recording a match, the blob's round trip and compactness,
 * every malformed blob refused with its offset, verification (agreement,
 * a divergence found at its checkpoint, other rules named), and replays of
 * forfeits and unfinished matches. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "sim/input.h"
#include "base/mem.h"
#include "sim/replay.h"
#include "io/replay_text.h"
#include "io/script_file.h"

typedef struct Fixture {
    Rig rig;
    MatchSetup setup;
    ScriptProgram bots[2];
    Replay replay, back;
    uint8_t blob[REPLAY_MAX_BYTES];
    size_t len;
    MatchState st;
} Fixture;

static Fixture *fixture(const char *bot0, const char *bot1, uint64_t seed)
{
    Fixture *x = calloc(1, sizeof *x);
    assert_non_null(x);
    test_load_rig(&x->rig);
    Loadout lo[2];
    for (int f = 0; f < 2; f++)
        test_stock_loadout(&x->rig, &lo[f], f);
    MatchOptions o = {2, 20 * RULES_TICK_HZ, 0, seed};
    Err e;
    if (match_setup(&x->setup, &x->rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    const char *names[2] = {bot0, bot1};
    for (int f = 0; f < 2; f++) {
        char path[512];
        snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, names[f]);
        if (script_load_file(path, &x->bots[f], &e))
            fail_msg("%s", e.msg);
    }
    const ScriptProgram *bots[2] = {&x->bots[0], &x->bots[1]};
    botmatch_play(&x->setup, bots, &x->st, &x->replay, NULL);
    if (replay_encode(&x->replay, x->blob, sizeof x->blob, &x->len, &e))
        fail_msg("%s", e.msg);
    return x;
}

static void test_round_trip(void **state)
{
    (void)state;
    Fixture *x = fixture("aggressive", "counter", 7);
    Replay *r = &x->replay;
    assert_int_equal(r->format_version, REPLAY_FORMAT_VERSION);
    assert_int_equal(r->sim_version, RULES_SIM_VERSION);
    assert_true(r->rig_digest == rig_digest(&x->rig));
    assert_int_equal(r->outcome, REPLAY_FINISHED);
    assert_int_equal(r->winner, x->st.winner);
    assert_int_equal(r->ticks, x->st.tick);
    assert_int_equal(r->round_count, x->st.round_count);
    assert_int_equal(r->checkpoint_count, (int)(r->ticks / REPLAY_CHECKPOINT_TICKS));
    assert_true(r->final_hash == match_hash(&x->st));
    assert_string_equal(r->loadout[1].attack[0].name, "Horizontal Slash");
    Err e;
    assert_int_equal(replay_decode(x->blob, x->len, &x->back, &e), 0);
    assert_memory_equal(&x->back, r, sizeof *r);
    /* Compact: far below two bytes a tick plus the rest. */
    size_t raw = 2u * r->ticks;
    print_message("%u ticks: %zu bytes of blob, %zu of raw input\n", (unsigned)r->ticks, x->len,
                  raw);
    assert_true(x->len < raw / 2 + 8u * (size_t)r->checkpoint_count + 1024);
    /* Re-encoding gives the same bytes. */
    static uint8_t again[REPLAY_MAX_BYTES];
    size_t len2;
    assert_int_equal(replay_encode(&x->back, again, sizeof again, &len2, &e), 0);
    assert_int_equal(len2, x->len);
    assert_memory_equal(again, x->blob, x->len);
    /* Too small a buffer is an error, not an overrun. */
    assert_int_equal(replay_encode(r, again, x->len - 1, &len2, &e), ERR_LIMIT);
    assert_int_equal(replay_verify(&x->back, &x->rig, NULL, &e), 0);
    free(x);
}

static void test_verify(void **state)
{
    (void)state;
    Fixture *x = fixture("random", "chain_heavy", 11);
    Err e;
    ReplayCheck check;
    assert_int_equal(replay_verify(&x->replay, &x->rig, &check, &e), 0);
    assert_int_equal(check.ticks, x->replay.ticks);
    assert_true(check.hash == x->replay.final_hash);
    assert_int_equal(check.diverged_checkpoint, -1);
    assert_int_equal(check.winner, x->st.winner);
    /* One input changed at tick 500: the first checkpoint after it is where
     * it shows, and the one before still agrees. */
    Replay *r = &x->back;
    *r = x->replay;
    /* A tick a third of the way in where the round is on (between rounds
     * inputs are ignored, and a change would change nothing). */
    uint32_t at = 0;
    MatchState st;
    match_start(&x->setup, &st);
    for (uint32_t t = 0; t < r->ticks; t++) {
        if (t >= r->ticks / 3 && st.phase == MATCH_FIGHT) {
            at = t;
            break;
        }
        match_step(&x->setup, &st, r->input[t], NULL);
    }
    assert_true(at < r->ticks && at > REPLAY_CHECKPOINT_TICKS);
    r->input[at][0] ^= INPUT_SLOT1 | INPUT_GUARD;
    int rc = replay_verify(r, &x->rig, &check, &e);
    assert_int_equal(rc, ERR_MISMATCH);
    assert_int_equal(check.diverged_checkpoint, (int)(at / REPLAY_CHECKPOINT_TICKS));
    assert_int_equal(check.agreed_tick, at / REPLAY_CHECKPOINT_TICKS * REPLAY_CHECKPOINT_TICKS);
    char want[96];
    snprintf(want, sizeof want, "the checkpoint at tick %u differs",
             (at / REPLAY_CHECKPOINT_TICKS + 1) * REPLAY_CHECKPOINT_TICKS);
    assert_non_null(strstr(e.msg, want));
    snprintf(want, sizeof want, "the last agreement is at tick %u",
             at / REPLAY_CHECKPOINT_TICKS * REPLAY_CHECKPOINT_TICKS);
    assert_non_null(strstr(e.msg, want));
    /* Without checkpoints only the final hash can tell. */
    r->checkpoint_ticks = 0;
    r->checkpoint_count = 0;
    assert_int_equal(replay_verify(r, &x->rig, &check, &e), ERR_MISMATCH);
    assert_non_null(strstr(e.msg, "the final hash after"));
    /* A recorded result that the inputs do not give. */
    *r = x->replay;
    r->round[0].health[0] ^= 1;
    assert_int_equal(replay_verify(r, &x->rig, NULL, &e), ERR_MISMATCH);
    assert_non_null(strstr(e.msg, "their results differ"));
    /* Other rules are named, not a divergence. */
    *r = x->replay;
    r->sim_version = 3;
    assert_int_equal(replay_verify(r, &x->rig, NULL, &e), ERR_VERSION);
    char digest[32];
    snprintf(digest, sizeof digest, "%016llx", (unsigned long long)rig_digest(&x->rig));
    char expect[512];
    snprintf(expect, sizeof expect,
             "replay was recorded under simulation version 3 with rig digest %s, this build has "
             "simulation version %d with rig digest %s",
             digest, RULES_SIM_VERSION, digest);
    assert_string_equal(e.msg, expect);
    *r = x->replay;
    Rig other = x->rig;
    other.bone[ARM_HAND].accel_dps2 += 1.0f;
    assert_int_equal(replay_verify(r, &other, NULL, &e), ERR_VERSION);
    assert_non_null(strstr(e.msg, "with rig digest"));
    /* replay_setup gives back the setup played. */
    MatchSetup again;
    assert_int_equal(replay_setup(&x->replay, &x->rig, &again, &e), 0);
    assert_true(again.digest == x->setup.digest);
    free(x);
}

/* A replay whose attack breaks the rig's limits is malformed, not a
 * divergence: INVALID, naming the attack, the joint, the angle and the limit,
 * with nothing re-simulated (the recorded rounds are shown). */
static void test_invalid_loadout(void **state)
{
    (void)state;
    Fixture *x = fixture("aggressive", "counter", 7);
    Replay *r = &x->back;
    *r = x->replay;
    r->loadout[0].attack[2].start.deg[ARM_LOWER].x = -10.0f;
    Err e;
    ReplayCheck check;
    assert_int_equal(replay_verify(r, &x->rig, &check, &e), ERR_INVALID);
    assert_string_equal(e.msg, "replay is invalid: fighter 0 slot 3 (\"Thrust\"): "
                               "start.lower_arm.x = -10 is outside [0, 150]");
    assert_int_equal(check.ticks, 0);
    char path[512];
    test_tmp_path(path, sizeof path, "invalid.txt");
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    replay_print(f, "m.rpl", r, &check, ERR_INVALID, e.msg, NULL);
    fclose(f);
    size_t len = 0;
    char *text = test_file_text(path, &len);
    assert_non_null(strstr(text, ": INVALID: replay is invalid: fighter 0 slot 3"));
    assert_null(strstr(text, "MISMATCH"));
    assert_non_null(strstr(text, "  round 1: ")); /* the recorded rounds */
    mem_free(text);
    remove(path);
    /* The names in a replay are anyone's bytes: quoted escaped. */
    snprintf(r->loadout[1].attack[0].name, sizeof r->loadout[1].attack[0].name, "Jab\x1b]0;\xff");
    r->loadout[0].attack[2] = x->replay.loadout[0].attack[2];
    r->loadout[1].attack[0].end.deg[ARM_HAND].y = 1000.0f;
    assert_int_equal(replay_setup(r, &x->rig, &x->setup, &e), ERR_INVALID);
    assert_string_equal(e.msg, "replay is invalid: fighter 1 slot 1 (\"Jab\\x1B]0;\\xFF\"): "
                               "end.hand.y = 1000 is outside [-90, 90]");
    free(x);
}

static void test_forfeit_and_unfinished(void **state)
{
    (void)state;
    /* The server ends a match early: the inputs so far, the rounds so far,
     * the outcome it declared. It verifies like any other. */
    Fixture *x = fixture("aggressive", "defensive", 3);
    Replay *r = &x->back;
    ScriptBot bot[2];
    MatchState st;
    match_start(&x->setup, &st);
    replay_begin(r, &x->setup);
    for (int f = 0; f < 2; f++)
        script_bot_init(&bot[f], &x->bots[f], 1);
    for (int t = 0; t < 777; t++) {
        uint8_t in[2] = {script_bot_tick(&x->bots[0], &bot[0], &x->setup, &st, 0),
                         script_bot_tick(&x->bots[1], &bot[1], &x->setup, &st, 1)};
        match_step(&x->setup, &st, in, NULL);
        assert_int_equal(replay_record(r, in, &st), 0);
    }
    replay_end(r, &st, REPLAY_FORFEIT, 0);
    assert_int_equal(r->winner, 0);
    assert_int_equal(r->outcome, REPLAY_FORFEIT);
    Err e;
    assert_int_equal(replay_encode(r, x->blob, sizeof x->blob, &x->len, &e), 0);
    assert_int_equal(replay_decode(x->blob, x->len, &x->replay, &e), 0);
    assert_int_equal(x->replay.ticks, 777);
    assert_int_equal(x->replay.checkpoint_count, 777 / REPLAY_CHECKPOINT_TICKS);
    assert_int_equal(replay_verify(&x->replay, &x->rig, NULL, &e), 0);
    assert_string_equal(replay_outcome_name(REPLAY_FORFEIT), "forfeit");
    /* Not a single tick played. */
    replay_begin(r, &x->setup);
    match_start(&x->setup, &st);
    replay_end(r, &st, REPLAY_UNFINISHED, -1);
    assert_int_equal(replay_encode(r, x->blob, sizeof x->blob, &x->len, &e), 0);
    assert_int_equal(replay_decode(x->blob, x->len, &x->replay, &e), 0);
    assert_int_equal(replay_verify(&x->replay, &x->rig, NULL, &e), 0);
    /* Full: the longest match and no more. */
    replay_begin(r, &x->setup);
    uint8_t in[2] = {0, 0};
    for (uint32_t t = 0; t < MATCH_MAX_TICKS; t++)
        assert_int_equal(replay_record(r, in, &st), 0);
    assert_int_equal(replay_record(r, in, &st), ERR_LIMIT);
    free(x);
}

/* Every way a blob can be wrong: each refused with the offset of the field. */
static void expect_bad(const uint8_t *blob, size_t len, int code, const char *needle)
{
    static Replay r;
    Err e;
    int rc = replay_decode(blob, len, &r, &e);
    if (rc != code || !strstr(e.msg, needle))
        fail_msg("got %d \"%s\", expected %d with \"%s\"", rc, rc ? e.msg : "", code, needle);
}

static void put32(uint8_t *p, uint32_t v)
{
    for (int k = 0; k < 4; k++)
        p[k] = (uint8_t)(v >> (8 * k));
}

static void test_malformed(void **state)
{
    (void)state;
    Fixture *x = fixture("aggressive", "random", 5);
    static uint8_t b[REPLAY_MAX_BYTES + 1];
    size_t n = x->len;
    memcpy(b, x->blob, n);
    /* Every truncation fails cleanly. */
    static Replay r;
    Err e;
    for (size_t cut = 0; cut < n; cut++)
        assert_int_not_equal(replay_decode(b, cut, &r, &e), 0);
    expect_bad(b, 10, ERR_INVALID, "replay: offset 8: rig digest: the blob ends (2 bytes left)");
    b[0] = 'X';
    expect_bad(b, n, ERR_INVALID, "replay: offset 0: not a replay");
    b[0] = 'F';
    b[4] = 2;
    expect_bad(b, n, ERR_VERSION,
               "replay: offset 4: format version 2 is not the one this build "
               "reads (1)");
    b[4] = 1;
    b[16] = 4;
    expect_bad(b, n, ERR_RANGE, "replay: offset 16: rounds to win 4 is outside [1, 3]");
    b[16] = 2;
    b[17] = 5;
    b[18] = 0;
    expect_bad(b, n, ERR_RANGE, "replay: offset 17: round ticks 5 is outside [60, 5940]");
    memcpy(b, x->blob, n);
    b[19] = 0;
    b[20] = 0;
    expect_bad(b, n, ERR_RANGE, "replay: offset 19: health 0 is outside [1, 10000]");
    memcpy(b, x->blob, n);
    b[29] = 5;
    expect_bad(b, n, ERR_RANGE, "replay: offset 29: loadout size 5 is more than 4 attacks");
    memcpy(b, x->blob, n);
    b[30] = 0;
    expect_bad(b, n, ERR_INVALID, "replay: offset 30: attack name length 0 is outside [1, 32]");
    b[30] = 33;
    expect_bad(b, n, ERR_INVALID, "replay: offset 30: attack name length 33 is outside [1, 32]");
    memcpy(b, x->blob, n);
    b[31 + 2] = 0;
    expect_bad(b, n, ERR_INVALID, "replay: offset 33: attack name byte 0 is not text");
    memcpy(b, x->blob, n);
    size_t interp = 31 + (size_t)b[30];
    b[interp] = 2;
    expect_bad(b, n, ERR_INVALID, "is not 0 (slerp) or 1 (nlerp)");
    memcpy(b, x->blob, n);
    put32(b + interp + 1, 0x7FC00000u); /* a NaN angle */
    char msg[96];
    snprintf(msg, sizeof msg, "replay: offset %zu: pose angle is not a finite number", interp + 1);
    expect_bad(b, n, ERR_RANGE, msg);
    /* Past the loadouts: find the tick count by decoding the good blob's
     * layout (the loadouts' size is known from the replay). */
    size_t at = 29;
    for (int f = 0; f < 2; f++) {
        at++;
        for (int i = 0; i < x->replay.loadout[f].count; i++)
            at += 1 + strlen(x->replay.loadout[f].attack[i].name) + 1 + 72;
    }
    memcpy(b, x->blob, n);
    put32(b + at, MATCH_MAX_TICKS + 1);
    snprintf(msg, sizeof msg, "replay: offset %zu: tick count 30151 is more than", at);
    expect_bad(b, n, ERR_RANGE, msg);
    memcpy(b, x->blob, n);
    put32(b + at + 4, 0);
    snprintf(msg, sizeof msg, "replay: offset %zu: run count 0 does not fit the tick count",
             at + 4);
    expect_bad(b, n, ERR_INVALID, msg);
    memcpy(b, x->blob, n);
    b[at + 8] = 0x80;
    snprintf(msg, sizeof msg, "replay: offset %zu: input 128 has bit 7 set (reserved)", at + 8);
    expect_bad(b, n, ERR_INVALID, msg);
    memcpy(b, x->blob, n);
    b[at + 10] = 0; /* the first run's length */
    snprintf(msg, sizeof msg, "replay: offset %zu: run length 0 is 0 or runs past", at + 10);
    expect_bad(b, n, ERR_INVALID, msg);
    memcpy(b, x->blob, n);
    b[at + 10] = 0xFF;
    b[at + 11] = 0xFF;
    b[at + 12] = 0xFF;
    b[at + 13] = 0xFF;
    b[at + 14] = 0x7F;
    expect_bad(b, n, ERR_INVALID, "bytes: more than a 32-bit count");
    /* Trailing bytes, and a blob over the limit. */
    memcpy(b, x->blob, n);
    b[n] = 0;
    snprintf(msg, sizeof msg, "replay: offset %zu: 1 bytes after the end", n);
    expect_bad(b, n + 1, ERR_INVALID, msg);
    expect_bad(b, REPLAY_MAX_BYTES + 1, ERR_LIMIT, "is more than the limit of");
    /* The tail: outcome, winner, checkpoint spacing and count. */
    memcpy(b, x->blob, n);
    size_t tail = n - 8u * (size_t)x->replay.checkpoint_count - 4 - 2 - 8 - 2;
    b[tail] = 3;
    expect_bad(b, n, ERR_INVALID, "outcome 3 is not 0, 1 or 2");
    memcpy(b, x->blob, n);
    b[tail + 1] = 2;
    expect_bad(b, n, ERR_INVALID, "winner 2 is not -1, 0 or 1");
    memcpy(b, x->blob, n);
    b[tail + 10] = 5;
    b[tail + 11] = 0;
    expect_bad(b, n, ERR_RANGE, "checkpoint spacing 5 ticks is not 0 or at least 10");
    memcpy(b, x->blob, n);
    put32(b + tail + 12, (uint32_t)x->replay.checkpoint_count + 1);
    expect_bad(b, n, ERR_INVALID, "checkpoint count");
    free(x);
}

/* docs/replay.md's examples are this match's: the messages it shows are the
 * ones the code gives. */
static void test_doc_examples(void **state)
{
    (void)state;
    FILE *f = fopen(FIGHT_DATA_DIR "/../docs/replay.md", "rb");
    assert_non_null(f);
    static char doc[1 << 16];
    doc[fread(doc, 1, sizeof doc - 1, f)] = '\0';
    fclose(f);
    Fixture *x = fixture("aggressive", "counter", 7);
    char said[512];
    assert_int_equal(x->replay.ticks, 743);
    assert_int_equal(x->len, 1026);
    snprintf(said, sizeof said, "Replay *r = malloc(sizeof *r);       /* %s bytes", "85,496");
    assert_int_equal(sizeof(Replay), 85496);
    assert_non_null(strstr(doc, said));
    Err e;
    Replay *r = &x->back;
    *r = x->replay;
    r->sim_version = 3;
    assert_int_equal(replay_verify(r, &x->rig, NULL, &e), ERR_VERSION);
    if (!strstr(doc, e.msg))
        fail_msg("docs/replay.md does not show: %s", e.msg);
    *r = x->replay;
    r->input[287][0] ^= INPUT_SLOT1 | INPUT_GUARD;
    assert_int_equal(replay_verify(r, &x->rig, NULL, &e), ERR_MISMATCH);
    if (!strstr(doc, e.msg))
        fail_msg("docs/replay.md does not show: %s", e.msg);
    *r = x->replay;
    r->loadout[0].attack[2].start.deg[ARM_LOWER].x = -10.0f;
    assert_int_equal(replay_verify(r, &x->rig, NULL, &e), ERR_INVALID);
    if (!strstr(doc, e.msg))
        fail_msg("docs/replay.md does not show: %s", e.msg);
    /* The broken blobs, one field at a time. */
    static uint8_t b[REPLAY_MAX_BYTES + 1];
    size_t at = 29;
    for (int k = 0; k < 2; k++) {
        at++;
        for (int i = 0; i < x->replay.loadout[k].count; i++)
            at += 1 + strlen(x->replay.loadout[k].attack[i].name) + 1 + 72;
    }
    struct {
        size_t offset;
        uint8_t value;
        size_t len;
    } breaks[] = {{0, 'X', x->len},       {4, 2, x->len},       {30, 0, x->len},
                  {at + 8, 0x80, x->len}, {at + 10, 0, x->len}, {x->len, 0, x->len + 1}};
    for (size_t k = 0; k < sizeof breaks / sizeof breaks[0]; k++) {
        memcpy(b, x->blob, x->len);
        b[breaks[k].offset] = breaks[k].value;
        assert_int_not_equal(replay_decode(b, breaks[k].len, r, &e), 0);
        if (!strstr(doc, e.msg))
            fail_msg("docs/replay.md does not show: %s", e.msg);
    }
    free(x);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_verify),
        cmocka_unit_test(test_invalid_loadout),
        cmocka_unit_test(test_forfeit_and_unfinished),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_doc_examples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
