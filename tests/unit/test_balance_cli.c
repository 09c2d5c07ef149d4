/* test_balance_cli: the balance the rules promise, held on the real
 * `fight-anim balance` output: no legal attack that lands within 8 ticks of
 * the button deals more than half the best damage found (over three seeds),
 * the frontier only rises, and each stock attack is the best of them at the
 * thing its name promises. The stock lines agree with attack_stats. */
#include "test_util.h"

#define ANIM FIGHT_BIN_DIR "/fight-anim"
#define STOCK_FILES                                                                                \
    FIGHT_DATA_DIR "/attacks/overhead_cleave.json " FIGHT_DATA_DIR                                 \
                   "/attacks/horizontal_slash.json " FIGHT_DATA_DIR                                \
                   "/attacks/thrust.json " FIGHT_DATA_DIR                                          \
                   "/attacks/rising_cut.json " FIGHT_DATA_DIR "/attacks/mocap_jab.json"

static char out[65536], err[65536];

static int balance(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' balance %s", ANIM, args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

static int value_of(const char *key)
{
    char needle[64];
    snprintf(needle, sizeof needle, "\n%s ", key);
    const char *at = strstr(out, needle);
    if (!at)
        fail_msg("no \"%s\" line in:\n%s", key, out);
    return atoi(at + strlen(needle));
}

/* The frontier's "ticks damage" rows rise with the ticks. */
static void check_frontier(void)
{
    const char *p = strstr(out, "ticks damage\n");
    assert_non_null(p);
    p += strlen("ticks damage\n");
    int last_t = 0, last_d = 0, rows = 0;
    int t, d, n;
    while (sscanf(p, "%d %d%n", &t, &d, &n) == 2) {
        assert_true(t > last_t);
        assert_true(d > last_d);
        last_t = t;
        last_d = d;
        rows++;
        p = strchr(p + n, '\n');
        if (!p)
            break;
        p++;
    }
    assert_true(rows >= 3);
    assert_int_equal(last_d, value_of("best_damage"));
}

static void test_property(void **state)
{
    (void)state;
    static const char *const runs[] = {"--samples 6000 --seed 1", "--samples 2000 --seed 2",
                                       "--samples 2000 --seed 99"};
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        assert_int_equal(balance(runs[i]), 0);
        int best = value_of("best_damage"), quick = value_of("best_quick_damage");
        print_message("balance %s: best %d, quick %d\n", runs[i], best, quick);
        assert_int_equal(value_of("quick_ticks"), 8);
        /* The search must have found strong attacks for the bound to mean
         * anything. */
        assert_true(best >= 30);
        assert_true(2 * quick <= best);
        check_frontier();
        assert_non_null(strstr(out, "sampled (seed "));
    }
}

typedef struct Stock {
    const char *file, *name, *best;
} Stock;

static void test_stock_places(void **state)
{
    (void)state;
    static const Stock stock[] = {
        {"overhead_cleave.json", "Overhead Cleave", "damage"},
        {"horizontal_slash.json", "Horizontal Slash", "widest"},
        {"thrust.json", "Thrust", "longest range"},
        {"rising_cut.json", "Rising Cut", "quickest to hit"},
        {"mocap_jab.json", "Mocap Jab", "shortest commitment"},
    };
    assert_int_equal(balance("--samples 500 " STOCK_FILES), 0);
    Rig rig;
    test_load_rig(&rig);
    for (size_t i = 0; i < sizeof stock / sizeof stock[0]; i++) {
        char needle[64];
        snprintf(needle, sizeof needle, "stock \"%s\" ", stock[i].name);
        const char *line = strstr(out, needle);
        if (!line)
            fail_msg("no line for %s in:\n%s", stock[i].name, out);
        line += strlen(needle);
        int tth, damage, frontier, total;
        float reach, range, width;
        assert_int_equal(sscanf(line, "%d %d %d %f %f %f %d", &tth, &damage, &frontier, &reach,
                                &range, &width, &total),
                         7);
        const char *best = strstr(line, "best at: ");
        assert_non_null(best);
        best += strlen("best at: ");
        /* Each is the best at its one thing, and only that. */
        size_t n = strlen(stock[i].best);
        if (strncmp(best, stock[i].best, n) != 0 || best[n] != '\n')
            fail_msg("%s is best at \"%.40s\", expected \"%s\"", stock[i].name, best,
                     stock[i].best);
        Attack a;
        test_load_stock(&rig, stock[i].file, &a);
        AttackStats s;
        attack_stats(&rig, &a, NULL, &s);
        assert_int_equal(damage, s.damage);
        assert_int_equal(tth, s.contact_zone >= 0 ? s.startup_ticks + s.contact_tick + 1 : 0);
        assert_int_equal(total, s.startup_ticks + s.active_ticks + s.recovery_ticks);
        assert_float_near(reach, s.reach_m, 1e-3);
        assert_true(damage <= frontier || tth == 0);
        /* Range: the dummy still hit there, and not a step further. */
        if (range > 0.0f) {
            AttackStats at, beyond;
            attack_stats_at(&rig, &a, NULL, (int)lroundf(range * 1000.0f), &at);
            attack_stats_at(&rig, &a, NULL, (int)lroundf(range * 1000.0f) + 25, &beyond);
            assert_true(at.contact_zone >= 0);
            assert_int_equal(beyond.contact_zone, -1);
        }
    }
}

static void test_usage(void **state)
{
    (void)state;
    assert_int_equal(balance("--samples many"), 2);
    assert_non_null(strstr(err, "--samples: \"many\" is not a whole number"));
    assert_int_equal(balance("--samples 99999999999"), 2);
    assert_non_null(strstr(err, "is more than 10000000"));
    assert_int_equal(balance("--seed"), 2);
    assert_int_equal(balance("--fast"), 2);
    assert_non_null(strstr(err, "unknown option \"--fast\""));
    assert_int_equal(balance("/nonexistent.json"), 1);
    assert_non_null(strstr(err, "/nonexistent.json: cannot open"));
    assert_int_equal(balance("--help"), 0);
    assert_non_null(strstr(out, "usage: fight-anim balance [--samples N] [--seed S]"));
    /* The same seed, the same output. */
    assert_int_equal(balance("--samples 300 --seed 5"), 0);
    static char first[sizeof out];
    strcpy(first, out);
    assert_int_equal(balance("--samples 300 --seed 5"), 0);
    assert_string_equal(out, first);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_property),
        cmocka_unit_test(test_stock_places),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
