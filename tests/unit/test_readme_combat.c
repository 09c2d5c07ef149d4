/* test_readme_combat: what the docs (README.md and docs/) say about combat is what the
 * programs do. The rules table against rules.h, the stock attacks' frame
 * data against attack_stats, the example outputs of fight-anim attack,
 * balance and golden against the real programs, and docs/bots.md holding
 * every stock script as it is. */
#include "test_util.h"

#include "base/mem.h"

#include "sim/rules.h"
#include "sim/swing.h"

#define ANIM FIGHT_BIN_DIR "/fight-anim"
#define ROOT FIGHT_DATA_DIR "/.."

/* The line of text that starts with prefix (a copy), or fails. */
static void line_starting(const char *text, const char *prefix, char *out, size_t size)
{
    const char *at = strstr(text, prefix);
    if (!at)
        fail_msg("no line starting \"%s\"", prefix);
    const char *end = strchr(at, '\n');
    size_t n = end ? (size_t)(end - at) : strlen(at);
    assert_true(n < size);
    memcpy(out, at, n);
    out[n] = '\0';
}

typedef struct Constant {
    const char *name;
    double value;
} Constant;

#define C(name)                                                                                    \
    {                                                                                              \
#name, (double)(name)                                                                      \
    }
static const Constant constants[] = {
    C(RULES_SIM_VERSION),          C(RULES_TICK_HZ),
    C(RULES_SWING_SUBSTEPS),       C(RULES_ACTIVE_MIN_TICKS),
    C(RULES_ACTIVE_MAX_TICKS),     C(RULES_STARTUP_MIN_TICKS),
    C(RULES_STARTUP_MAX_TICKS),    C(RULES_RECOVERY_BASE_TICKS),
    C(RULES_RECOVERY_PER_ACTIVE),  C(RULES_RECOVERY_MAX_TICKS),
    C(RULES_MOVE_MAX_TICKS),       C(RULES_DAMAGE_PER_MPS2),
    C(RULES_DAMAGE_MIN),           C(RULES_DAMAGE_MAX),
    C(RULES_GUARD_DAMAGE_PCT),     C(RULES_CHAIN_MAX),
    C(RULES_CHAIN_WINDOW_TICKS),   C(RULES_CHAIN_DAMAGE_STEP_PCT),
    C(RULES_HIT_STAGGER_TICKS),    C(RULES_PARRY_STAGGER_TICKS),
    C(RULES_CLASH_STAGGER_TICKS),  C(RULES_BLADE_RADIUS_M),
    C(RULES_STANDARD_DISTANCE_MM), C(RULES_MIN_DISTANCE_MM),
    C(RULES_MAX_DISTANCE_MM),      C(RULES_STEP_MM),
    C(RULES_GUARD_STEP_MM),        C(RULES_HEALTH),
    C(RULES_HEALTH_MAX),           C(RULES_ROUNDS_TO_WIN),
    C(RULES_ROUNDS_TO_WIN_MAX),    C(RULES_ROUND_TICKS),
    C(RULES_ROUND_MIN_TICKS),      C(RULES_ROUND_MAX_TICKS),
    C(RULES_ROUND_BREAK_TICKS),
};
#undef C

static double constant(const char *name, size_t len)
{
    for (size_t i = 0; i < sizeof constants / sizeof constants[0]; i++)
        if (strlen(constants[i].name) == len && strncmp(constants[i].name, name, len) == 0)
            return constants[i].value;
    fail_msg("the docs name %.*s, which the test does not know", (int)len, name);
    return 0;
}

/* Every row of the rules table: the constants it names, in order, against
 * the numbers of its value column, in order. */
static void test_rules_table(void **state)
{
    (void)state;
    char *text = test_docs_text();
    const char *table = strstr(text, "| rule | constant | value |");
    assert_non_null(table);
    int rows = 0, named = 0;
    for (const char *line = strchr(table, '\n') + 1; line && *line == '|';
         line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        const char *c1 = strchr(line + 1, '|'), *c2 = c1 ? strchr(c1 + 1, '|') : NULL;
        const char *c3 = c2 ? strchr(c2 + 1, '|') : NULL;
        if (!c3 || strncmp(line, "| ---", 5) == 0)
            continue;
        double values[8];
        int nv = 0;
        for (const char *p = c2 + 1; p < c3 && nv < 8;) {
            char *end;
            if ((*p >= '0' && *p <= '9')) {
                values[nv++] = strtod(p, &end);
                p = end;
            } else {
                p++;
            }
        }
        int k = 0;
        for (const char *p = c1; p < c2; p++) {
            if (strncmp(p, "`RULES_", 7) != 0)
                continue;
            const char *end = strchr(p + 1, '`');
            assert_true(k < nv);
            double want = constant(p + 1, (size_t)(end - p - 1));
            if (fabs(values[k] - want) > 1e-6 * fabs(want))
                fail_msg("docs: %.*s is %g in the table, %g in rules.h", (int)(end - p - 1),
                         p + 1, values[k], want);
            k++;
            named++;
            p = end;
        }
        assert_int_equal(k, nv);
        rows++;
    }
    assert_true(rows >= 20);
    assert_int_equal(named, (int)(sizeof constants / sizeof constants[0]));
    mem_free(text);
}

typedef struct Row {
    const char *name, *file;
} Row;

static void test_frame_data(void **state)
{
    (void)state;
    char *text = test_docs_text();
    static const Row rows[] = {
        {"| Overhead Cleave |", "overhead_cleave.json"},
        {"| Horizontal Slash |", "horizontal_slash.json"},
        {"| Thrust (nlerp) |", "thrust.json"},
        {"| Rising Cut |", "rising_cut.json"},
        {"| Mocap Jab |", "mocap_jab.json"},
    };
    Rig rig;
    test_load_rig(&rig);
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        char line[512];
        line_starting(text, rows[i].name, line, sizeof line);
        int startup, active, recovery, damage;
        char tth[16], contact[16], range[16];
        float peak, reach, width;
        if (sscanf(line + strlen(rows[i].name),
                   " %d | %d | %d | %15s | %d | %15s | %f | %f | %15s | %f |", &startup, &active,
                   &recovery, tth, &damage, contact, &peak, &reach, range, &width) != 10)
            fail_msg("cannot read the row: %s", line);
        Attack a;
        test_load_stock(&rig, rows[i].file, &a);
        AttackStats s;
        attack_stats(&rig, &a, NULL, &s);
        assert_int_equal(startup, s.startup_ticks);
        assert_int_equal(active, s.active_ticks);
        assert_int_equal(recovery, s.recovery_ticks);
        assert_int_equal(damage, s.damage);
        assert_string_equal(contact, rig_hurt_name(s.contact_zone));
        if (s.contact_zone >= 0) {
            assert_int_equal(atoi(tth), s.startup_ticks + s.contact_tick + 1);
            assert_float_near(atof(range), attack_range_mm(&rig, &a, NULL, 25) * 0.001, 1e-4);
        } else {
            assert_string_equal(tth, "-");
            assert_string_equal(range, "-");
        }
        assert_float_near(peak, s.peak_tip_speed_mps, 0.051);
        assert_float_near(reach, s.reach_m, 5.1e-4);
        assert_float_near(width, attack_width_m(&rig, &a), 5.1e-4);
    }
    mem_free(text);
}

/* The block after "$ COMMAND" in text is what COMMAND prints now. */
static void check_block(const char *text, const char *command, const char *run)
{
    char needle[512];
    snprintf(needle, sizeof needle, "$ %s\n", command);
    const char *at = strstr(text, needle);
    if (!at)
        fail_msg("the docs have no \"$ %s\"", command);
    at += strlen(needle);
    static char out[65536], err[65536];
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "cd '%s' && %s", ROOT, run);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    if (strncmp(at, out, strlen(out)) != 0)
        fail_msg("the docs show for %s:\n%.600s\nthe program prints:\n%s", command, at, out);
}

static void test_example_outputs(void **state)
{
    (void)state;
    char *text = test_docs_text();
    check_block(text, "build/bin/fight-anim attack data/attacks/overhead_cleave.json",
                ANIM " attack data/attacks/overhead_cleave.json");
    check_block(text,
                "build/bin/fight-anim attack data/attacks/rising_cut.json --after "
                "data/attacks/overhead_cleave.json",
                ANIM " attack data/attacks/rising_cut.json --after "
                     "data/attacks/overhead_cleave.json");
    check_block(text, "build/bin/fight-anim balance data/attacks/*.json",
                ANIM " balance data/attacks/*.json");
    /* The golden file's check, as shown (its second line). */
    const char *at = strstr(text, "$ build/bin/fight-anim golden tests/data/sim_golden.txt\n");
    assert_non_null(at);
    check_block(text, "build/bin/fight-anim golden tests/data/sim_golden.txt",
                ANIM " golden tests/data/sim_golden.txt");
    mem_free(text);
}

static void test_bot_docs(void **state)
{
    (void)state;
    char *doc = test_file_text(ROOT "/docs/bots.md", NULL);
    static const char *const bots[] = {"aggressive", "defensive", "chain_heavy", "counter",
                                       "random"};
    for (size_t i = 0; i < sizeof bots / sizeof bots[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, bots[i]);
        char *script = test_file_text(path, NULL);
        char block[70000];
        snprintf(block, sizeof block, "```\n%s```\n", script);
        if (!strstr(doc, block))
            fail_msg("docs/bots.md does not show %s as it is", path);
        mem_free(script);
    }
    mem_free(doc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rules_table),
        cmocka_unit_test(test_frame_data),
        cmocka_unit_test(test_example_outputs),
        cmocka_unit_test(test_bot_docs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
