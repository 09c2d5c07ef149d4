/* test_script: the bot script language. Every statement and condition run
 * against a match (the real match_step, or a state set by hand where a
 * condition needs one), reactions and their order, seeded random choices,
 * the interpreter's state copied mid-way, the stock scripts, and every
 * compile error with its line. */
#include "test_util.h"

#include "sim/botmatch.h"
#include "sim/input.h"
#include "base/mem.h"
#include "sim/script.h"
#include "io/script_file.h"

typedef struct Bench {
    MatchSetup setup;
    MatchState st;
    ScriptProgram prog;
    ScriptBot bot;
} Bench;

static Bench *bench_new(const char *text)
{
    Bench *b = calloc(1, sizeof *b);
    assert_non_null(b);
    Rig rig;
    test_load_rig(&rig);
    Loadout lo[2];
    for (int f = 0; f < 2; f++)
        test_stock_loadout(&rig, &lo[f], 0);
    Err e;
    if (match_setup(&b->setup, &rig, lo, NULL, &e))
        fail_msg("%s", e.msg);
    match_start(&b->setup, &b->st);
    if (script_compile(text, strlen(text), "test.bot", &b->prog, &e))
        fail_msg("%s", e.msg);
    script_bot_init(&b->bot, &b->prog, 42);
    return b;
}

/* The bot's inputs for n ticks against a state held still (the match does
 * not run). */
static void still(Bench *b, int n, uint8_t *out)
{
    for (int t = 0; t < n; t++)
        out[t] = script_bot_tick(&b->prog, &b->bot, &b->setup, &b->st, 0);
}

/* n ticks of the real match, the bot as fighter 0 and other's bytes for
 * fighter 1; out (may be NULL) gets the bot's bytes. */
static void fight(Bench *b, int n, const uint8_t *other, uint8_t *out)
{
    for (int t = 0; t < n; t++) {
        uint8_t in[2] = {script_bot_tick(&b->prog, &b->bot, &b->setup, &b->st, 0),
                         other ? other[t] : 0};
        if (out)
            out[t] = in[0];
        match_step(&b->setup, &b->st, in, NULL);
    }
}

static void test_timed_statements(void **state)
{
    (void)state;
    Bench *b = bench_new("wait 3\nstep forward 2\nstep back 1\nguard 2\n");
    uint8_t in[16];
    still(b, 16, in);
    static const uint8_t want[8] = {
        0, 0, 0, INPUT_FORWARD, INPUT_FORWARD, INPUT_BACK, INPUT_GUARD, INPUT_GUARD};
    assert_memory_equal(in, want, sizeof want);
    /* Off its end, the script starts over. */
    assert_memory_equal(in + 8, want, sizeof want);
    free(b);
    /* until: as long as the condition fails; not at all if it holds. */
    b = bench_new("step forward until distance <= 1.2\nguard until distance < 5\nwait 1\n");
    fight(b, 10, NULL, in);
    for (int t = 0; t < 4; t++)
        assert_int_equal(in[t], INPUT_FORWARD);
    assert_int_equal(match_distance_mm(&b->st), 1300 - 4 * RULES_STEP_MM);
    assert_int_equal(in[4], 0); /* reached: guard until holds at once, then the wait */
    free(b);
}

static void test_attack_and_chain(void **state)
{
    (void)state;
    /* attack: one press, held one tick, then released, and the statement
     * lasts until the attack is over. */
    Bench *b = bench_new("attack 2\nwait 1000\n");
    uint8_t in[120];
    fight(b, 120, NULL, in);
    assert_int_equal(in[0], INPUT_SLOT2);
    int presses = 0;
    for (int t = 0; t < 120; t++)
        presses += in[t] != 0;
    assert_int_equal(presses, 1);
    assert_int_equal(b->st.fighter[0].attacks, 1);
    free(b);
    /* It waits for the fighter to be able: pressed only once it is idle. */
    b = bench_new("attack 1\n");
    b->st.fighter[0].state = FIGHTER_STAGGER;
    still(b, 5, in);
    for (int t = 0; t < 5; t++)
        assert_int_equal(in[t], 0);
    b->st.fighter[0].state = FIGHTER_IDLE;
    still(b, 1, in);
    assert_int_equal(in[0], INPUT_SLOT1);
    /* A press that never takes (the state is held still here) is made again
     * after SCRIPT_PRESS_TICKS, released for a tick first. */
    still(b, SCRIPT_PRESS_TICKS + 2, in);
    int again = 0;
    for (int t = 0; t < SCRIPT_PRESS_TICKS + 2; t++)
        again += in[t] == INPUT_SLOT1;
    assert_int_equal(again, 1);
    free(b);
    /* chain: each link pressed as soon as the fighter takes it; the match
     * shows the whole chain. */
    b = bench_new("chain 4 2 1 3\nwait 1000\n");
    fight(b, 200, NULL, NULL);
    assert_int_equal(b->st.fighter[0].attacks, RULES_CHAIN_MAX);
    free(b);
}

static void test_blocks(void **state)
{
    (void)state;
    /* repeat: its block K times, nested too. */
    Bench *b =
        bench_new("repeat 2\n  step forward 1\n  repeat 3\n    guard 1\n  end\nend\nwait 2\n");
    uint8_t in[20];
    still(b, 10, in);
    static const uint8_t want[10] = {
        INPUT_FORWARD, INPUT_GUARD, INPUT_GUARD, INPUT_GUARD, INPUT_FORWARD,
        INPUT_GUARD,   INPUT_GUARD, INPUT_GUARD, 0,           0};
    assert_memory_equal(in, want, sizeof want);
    free(b);
    /* loop: forever; what follows never runs. */
    b = bench_new("loop\n  step back 1\nend\nguard 5\n");
    still(b, 20, in);
    for (int t = 0; t < 20; t++)
        assert_int_equal(in[t], INPUT_BACK);
    free(b);
    /* if / else on the state it sees. */
    b = bench_new("if opponent guard\n  step back 1\nelse\n  step forward 1\nend\n");
    still(b, 1, in);
    assert_int_equal(in[0], INPUT_FORWARD);
    b->st.fighter[1].state = FIGHTER_GUARD;
    still(b, 1, in);
    assert_int_equal(in[0], INPUT_BACK);
    free(b);
    /* A loop of statements that take no time cannot hang: the bot idles. */
    b = bench_new("loop\n  if chance 0\n    wait 1\n  end\nend\n");
    still(b, 3, in);
    assert_int_equal(in[0] | in[1] | in[2], 0);
    free(b);
}

/* The truth of one condition against a state: an if that steps forward. */
static int holds(Bench *b, const char *cond)
{
    char text[256];
    snprintf(text, sizeof text, "if %s\n  step forward 1\nelse\n  step back 1\nend\n", cond);
    Err e;
    if (script_compile(text, strlen(text), "cond.bot", &b->prog, &e))
        fail_msg("%s", e.msg);
    script_bot_init(&b->bot, &b->prog, 1);
    uint8_t in;
    still(b, 1, &in);
    return in == INPUT_FORWARD;
}

static void test_conditions(void **state)
{
    (void)state;
    Bench *b = bench_new("wait 1\n");
    Fighter *me = &b->st.fighter[0], *them = &b->st.fighter[1];
    assert_true(holds(b, "opponent idle"));
    assert_false(holds(b, "opponent startup"));
    them->state = FIGHTER_STARTUP;
    assert_true(holds(b, "opponent startup"));
    assert_true(holds(b, "opponent attacking"));
    them->state = FIGHTER_ACTIVE;
    assert_true(holds(b, "opponent attacking"));
    them->state = FIGHTER_RECOVERY;
    assert_false(holds(b, "opponent attacking"));
    assert_true(holds(b, "opponent recovery"));
    them->state = FIGHTER_KO;
    assert_true(holds(b, "opponent ko"));
    me->state = FIGHTER_STAGGER;
    assert_true(holds(b, "self stagger"));
    assert_true(holds(b, "not self idle"));
    assert_false(holds(b, "not self stagger"));
    /* Distances in metres against the whole millimetres between them. */
    assert_true(holds(b, "distance <= 1.3"));
    assert_false(holds(b, "distance < 1.3"));
    assert_true(holds(b, "distance < 1.301"));
    assert_true(holds(b, "distance > 1.29"));
    assert_true(holds(b, "distance >= 1.3"));
    assert_false(holds(b, "distance > 1.3"));
    me->health = 40;
    them->health = 70;
    assert_true(holds(b, "health < 50"));
    assert_true(holds(b, "opponent health > 50"));
    assert_true(holds(b, "self health <= 40"));
    assert_true(holds(b, "health < 50 and opponent health >= 70 and self stagger"));
    assert_false(holds(b, "health < 50 and opponent health > 70"));
    assert_true(holds(b, "chance 100"));
    assert_false(holds(b, "chance 0"));
    free(b);
}

static void test_random_choice(void **state)
{
    (void)state;
    /* either: by weight, from the bot's own seeded stream. */
    const char *text = "either 3\n  step forward 1\nor\n  step back 1\nend\n";
    Bench *b = bench_new(text);
    uint8_t a[4000], c[4000];
    still(b, 4000, a);
    int forward = 0;
    for (int t = 0; t < 4000; t++) {
        assert_true(a[t] == INPUT_FORWARD || a[t] == INPUT_BACK);
        forward += a[t] == INPUT_FORWARD;
    }
    assert_true(forward > 2800 && forward < 3200); /* 3 of 4 */
    /* The same seed, the same choices; another seed, others. */
    script_bot_init(&b->bot, &b->prog, 42);
    still(b, 4000, c);
    assert_memory_equal(a, c, sizeof a);
    script_bot_init(&b->bot, &b->prog, 43);
    still(b, 4000, c);
    assert_true(memcmp(a, c, sizeof a) != 0);
    /* chance: about its percentage. */
    Err e;
    const char *chance = "if chance 25\n  guard 1\nelse\n  wait 1\nend\n";
    assert_int_equal(script_compile(chance, strlen(chance), "c.bot", &b->prog, &e), 0);
    script_bot_init(&b->bot, &b->prog, 5);
    still(b, 4000, a);
    int guards = 0;
    for (int t = 0; t < 4000; t++)
        guards += a[t] == INPUT_GUARD;
    assert_true(guards > 850 && guards < 1150);
    free(b);
}

static void test_reactions(void **state)
{
    (void)state;
    /* A reaction interrupts the main script when its condition becomes true
     * (not while it stays true), and the main script resumes where it was. */
    Bench *b = bench_new("on opponent startup\n  guard 3\nend\nstep forward 10\n");
    uint8_t in[20];
    still(b, 4, in);
    b->st.fighter[1].state = FIGHTER_STARTUP;
    still(b, 8, in + 4);
    static const uint8_t want[12] = {INPUT_FORWARD, INPUT_FORWARD, INPUT_FORWARD, INPUT_FORWARD,
                                     INPUT_GUARD,   INPUT_GUARD,   INPUT_GUARD,   INPUT_FORWARD,
                                     INPUT_FORWARD, INPUT_FORWARD, INPUT_FORWARD, INPUT_FORWARD};
    assert_memory_equal(in, want, sizeof want);
    /* Its step resumed with its remaining ticks: 10 in all, then again. */
    still(b, 2, in);
    assert_int_equal(in[0], INPUT_FORWARD);
    assert_int_equal(in[1], INPUT_FORWARD);
    free(b);
    /* One that becomes true while another runs waits its turn, and runs if
     * it still holds; declaration order breaks ties. */
    b = bench_new("on opponent attacking\n  guard 2\nend\non distance < 2\n  step back 1\nend\n"
                  "wait 50\n");
    b->st.fighter[1].state = FIGHTER_STARTUP; /* both rise at once */
    still(b, 4, in);
    static const uint8_t order[4] = {INPUT_GUARD, INPUT_GUARD, INPUT_BACK, 0};
    assert_memory_equal(in, order, sizeof order);
    free(b);
    /* A new round starts the script afresh. */
    b = bench_new("step forward 100\n");
    still(b, 5, in);
    b->st.round = 1;
    script_bot_tick(&b->prog, &b->bot, &b->setup, &b->st, 0);
    assert_int_equal(b->bot.main.ticks_left, 99);
    free(b);
}

static void test_state_copy(void **state)
{
    (void)state;
    /* The bot beside the match, copied mid-way (as a rollback does): both
     * copies give the same inputs from there. */
    Bench *b = bench_new("on opponent startup\n  guard until not opponent attacking\nend\n"
                         "either\n  chain 1 2\nor\n  attack 3\nor\n  step forward 20\nend\n");
    uint8_t other[600];
    for (int t = 0; t < 600; t++)
        other[t] = t % 90 == 0 ? INPUT_SLOT1 : 0;
    fight(b, 300, other, NULL);
    Bench copy = *b;
    uint8_t x[300], y[300];
    fight(b, 300, other + 300, x);
    fight(&copy, 300, other + 300, y);
    assert_memory_equal(x, y, sizeof x);
    assert_true(match_hash(&b->st) == match_hash(&copy.st));
    free(b);
}

static void test_stock_scripts(void **state)
{
    (void)state;
    static const char *const names[] = {"aggressive", "defensive", "chain_heavy", "counter",
                                        "random"};
    static ScriptProgram prog[5];
    for (int i = 0; i < 5; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, names[i]);
        Err e;
        if (script_load_file(path, &prog[i], &e))
            fail_msg("%s", e.msg);
    }
    /* Each does what its name says, against the aggressive one. */
    Bench *b = bench_new("wait 1\n");
    b->setup.options.round_ticks = 30 * RULES_TICK_HZ;
    MatchState st;
    int hits[5], parries[5], attacks[5];
    for (int i = 0; i < 5; i++) {
        const ScriptProgram *bots[2] = {&prog[i], &prog[0]};
        botmatch_play(&b->setup, bots, &st, NULL, NULL);
        hits[i] = st.fighter[0].hits;
        parries[i] = st.fighter[0].parries;
        attacks[i] = st.fighter[0].attacks;
        print_message("%-12s vs aggressive: winner %d, hits %d, parries %d, attacks %d\n", names[i],
                      st.winner, hits[i], parries[i], attacks[i]);
        assert_int_equal(st.phase, MATCH_OVER);
    }
    assert_true(hits[0] > 0);
    assert_true(parries[1] > 0 && attacks[1] < attacks[0]); /* defensive */
    /* chain-heavy: against a fighter standing still, whole chains. */
    match_start(&b->setup, &st);
    ScriptBot chainer;
    script_bot_init(&chainer, &prog[2], 3);
    int longest = 0;
    for (int t = 0; t < 600; t++) {
        uint8_t in[2] = {script_bot_tick(&prog[2], &chainer, &b->setup, &st, 0), 0};
        MatchEvents ev;
        match_step(&b->setup, &st, in, &ev);
        for (int i = 0; i < ev.count; i++)
            if (ev.event[i].kind == MATCH_EV_ATTACK && ev.event[i].chain > longest)
                longest = ev.event[i].chain;
    }
    assert_int_equal(longest, RULES_CHAIN_MAX - 1);
    assert_true(parries[3] > 0 && hits[3] > 0); /* counter */
    assert_true(attacks[4] > 0);                /* random */
    free(b);
    Err e;
    assert_int_equal(script_load_file("/nonexistent.bot", &prog[0], &e), ERR_IO);
    assert_non_null(strstr(e.msg, "/nonexistent.bot: cannot open"));
}

static void expect_error(const char *text, int code, const char *msg)
{
    static ScriptProgram p;
    Err e;
    int rc = script_compile(text, strlen(text), "bad.bot", &p, &e);
    if (rc != code || strcmp(e.msg, msg) != 0)
        fail_msg("for:\n%s\ngot %d \"%s\"\nexpected %d \"%s\"", text, rc, rc ? e.msg : "", code,
                 msg);
    assert_int_equal(p.op_count, 0); /* nothing half-compiled is left */
}

static void test_compile_errors(void **state)
{
    (void)state;
    expect_error("wait 1\natack 1\n", ERR_INVALID,
                 "bad.bot:2: unknown statement \"atack\" (expected wait, step, guard, attack, "
                 "chain, repeat, loop, if, else, either, or, on, end)");
    expect_error("attack 5\n", ERR_RANGE, "bad.bot:1: attack: 5 is outside [1, 4]");
    expect_error("attack\n", ERR_INVALID, "bad.bot:1: attack: expected one slot (1 to 4)");
    expect_error("attack 1 2\n", ERR_INVALID, "bad.bot:1: attack: expected one slot (1 to 4)");
    expect_error("chain 1\n", ERR_INVALID, "bad.bot:1: chain: expected 2 to 4 slots (1 to 4)");
    expect_error("chain 1 2 3 4 1\n", ERR_INVALID,
                 "bad.bot:1: chain: expected 2 to 4 slots (1 to 4)");
    expect_error("chain 1 x\n", ERR_INVALID, "bad.bot:1: chain: \"x\" is not a whole number");
    expect_error("wait\n", ERR_INVALID, "bad.bot:1: wait: expected a number of ticks or until");
    expect_error("wait 0\n", ERR_RANGE, "bad.bot:1: wait: 0 is outside [1, 36000]");
    expect_error("wait 36001\n", ERR_RANGE, "bad.bot:1: wait: 36001 is outside [1, 36000]");
    expect_error("wait -3\n", ERR_INVALID, "bad.bot:1: wait: \"-3\" is not a whole number");
    expect_error("wait 5 more\n", ERR_INVALID, "bad.bot:1: wait: unexpected \"more\"");
    expect_error("step left 5\n", ERR_INVALID, "bad.bot:1: step: expected forward or back");
    expect_error("guard until\n", ERR_INVALID, "bad.bot:1: expected a condition after \"until\"");
    expect_error("guard until moon full\n", ERR_INVALID,
                 "bad.bot:1: \"moon\" is not a test (opponent, self, distance, health, chance)");
    expect_error("wait until opponent asleep\n", ERR_INVALID,
                 "bad.bot:1: opponent: \"asleep\" is not a state (idle, startup, active, "
                 "recovery, guard, stagger, ko, attacking) or health");
    expect_error("wait until distance 3\n", ERR_INVALID,
                 "bad.bot:1: distance: expected <, <=, > or >= and a number");
    expect_error("wait until distance < far\n", ERR_INVALID,
                 "bad.bot:1: distance: \"far\" is not a number of metres");
    expect_error("wait until distance < 1.2345\n", ERR_INVALID,
                 "bad.bot:1: distance: 1.2345 has more than three decimals");
    expect_error("wait until distance < 12\n", ERR_RANGE,
                 "bad.bot:1: distance: 12 m is more than 10 m");
    expect_error("wait until chance 101\n", ERR_RANGE,
                 "bad.bot:1: chance: 101 is outside [0, 100]");
    expect_error("wait until health < 5 or chance 3\n", ERR_INVALID,
                 "bad.bot:1: expected \"and\" or the end of the line, found \"or\"");
    expect_error("wait until self idle and\n", ERR_INVALID,
                 "bad.bot:1: expected a test after \"and\"");
    expect_error("wait until not\n", ERR_INVALID, "bad.bot:1: expected a test after \"not\"");
    expect_error("wait until chance 1 and chance 1 and chance 1 and chance 1 and chance 1\n",
                 ERR_LIMIT, "bad.bot:1: a condition joins at most 4 tests with and");
    expect_error("repeat\n", ERR_INVALID, "bad.bot:1: repeat: expected a count");
    expect_error("repeat 0\nwait 1\nend\n", ERR_RANGE,
                 "bad.bot:1: repeat: 0 is outside [1, 36000]");
    expect_error("wait 1\nend\n", ERR_INVALID, "bad.bot:2: end without a block to close");
    expect_error("else\n", ERR_INVALID, "bad.bot:1: else without an if");
    expect_error("loop\n  wait 1\nor\n", ERR_INVALID, "bad.bot:3: or without an either");
    expect_error("either 0\n", ERR_RANGE, "bad.bot:1: either: 0 is outside [1, 1000]");
    expect_error("loop\n  on chance 5\n", ERR_INVALID,
                 "bad.bot:2: on: a reaction must be at the top level");
    expect_error("wait 1\nrepeat 2\n  wait 1\n\n", ERR_INVALID,
                 "bad.bot:4: the repeat block opened at line 2 has no end");
    expect_error("loop\nend\n", ERR_INVALID, "bad.bot:2: the loop block opened at line 1 is empty");
    expect_error("if chance 5\nelse\n  wait 1\nend\n", ERR_INVALID,
                 "bad.bot:2: the if block opened at line 1 is empty");
    expect_error("either\n  wait 1\nor\nend\n", ERR_INVALID,
                 "bad.bot:4: the either block opened at line 1 is empty");
    expect_error("on chance 1\nend\n", ERR_INVALID,
                 "bad.bot:2: the on block opened at line 1 is empty");
    expect_error("wait 1\n\twait\x01 2\n", ERR_INVALID,
                 "bad.bot:2: control character 0x01 is not allowed");
    /* The words an error quotes are escaped (text_escape): a byte that is not
     * UTF-8, a bidirectional control or a backslash reaches no terminal raw. */
    expect_error("wait \xff\xfe\n", ERR_INVALID, "bad.bot:1: wait: \"\\xFF\\xFE\" is not a whole number");
    expect_error("atack\xe2\x80\xae 1\n", ERR_INVALID,
                 "bad.bot:1: unknown statement \"atack\\u{202E}\" (expected wait, step, guard, "
                 "attack, chain, repeat, loop, if, else, either, or, on, end)");
    expect_error("wait until distance < a\\b\n", ERR_INVALID,
                 "bad.bot:1: distance: \"a\\\\b\" is not a number of metres");
    /* Cut at 32 bytes inside a character: the half left is escaped too. */
    expect_error("wait abcdefghijklmnopqrstuvwxyz01234\xc3\xa9\n", ERR_INVALID,
                 "bad.bot:1: wait: \"abcdefghijklmnopqrstuvwxyz01234\\xC3\" is not a whole number");
    /* Limits. */
    char text[SCRIPT_MAX_TEXT + 2];
    memset(text, 'x', SCRIPT_MAX_LINE + 1);
    text[SCRIPT_MAX_LINE + 1] = '\0';
    expect_error(text, ERR_LIMIT, "bad.bot:1: the line is longer than 256 bytes");
    text[0] = '\0';
    for (int i = 0; i < SCRIPT_MAX_DEPTH + 1; i++)
        strcat(text, "loop\n");
    expect_error(text, ERR_LIMIT, "bad.bot:17: blocks nested more than 16 deep");
    text[0] = '\0';
    for (int i = 0; i < SCRIPT_MAX_REACTIONS + 1; i++)
        strcat(text, "on chance 1\n wait 1\nend\n");
    expect_error(text, ERR_LIMIT, "bad.bot:25: more than 8 reactions");
    text[0] = '\0';
    for (int i = 0; i < SCRIPT_MAX_OPS; i++)
        strcat(text, "wait 1\n");
    expect_error(text, ERR_LIMIT,
                 "bad.bot:1024: the script is too long: more than 1024 operations");
    static ScriptProgram p;
    Err e;
    assert_int_equal(script_compile(text, SCRIPT_MAX_TEXT + 1, "big.bot", &p, &e), ERR_LIMIT);
    assert_string_equal(e.msg, "big.bot: 65537 bytes is more than the limit of 65536");
    /* Comments, blank lines, tabs and CR LF are fine; so is a script of
     * reactions alone (it idles between them). */
    const char *ok = "# a comment\r\n\r\n\ton opponent startup # guard!\r\n\t\tguard 5\r\nend\r\n";
    assert_int_equal(script_compile(ok, strlen(ok), "ok.bot", &p, &e), 0);
    assert_int_equal(p.reaction_count, 1);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_timed_statements), cmocka_unit_test(test_attack_and_chain),
        cmocka_unit_test(test_blocks),           cmocka_unit_test(test_conditions),
        cmocka_unit_test(test_random_choice),    cmocka_unit_test(test_reactions),
        cmocka_unit_test(test_state_copy),       cmocka_unit_test(test_stock_scripts),
        cmocka_unit_test(test_compile_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
