/* test_golden: `fight render`, `fight replay` and `fight fight` against
 * golden images. Each render case draws a stock attack at a blend in a render
 * mode (with ghosts, the trail, the dummy or the first-person camera in some);
 * each replay case draws tests/data/replays/aggressive_counter_7.replay at a
 * chosen tick from a camera, with or without the hitbox overlay, and the state
 * hash the program prints for that tick must be a headless re-simulation's; the
 * practice case is a match of two bots seen from the player's eyes after 60
 * frames. Each goes through the real program into build/tests/tmp and is
 * compared with tests/render/golden/NAME.png. The committed replay must be
 * what `fight-anim match` makes (the command is in docs/animation.md, "fight-anim").
 *
 * Mesa's llvmpipe draws the same picture for the same input on every run, so
 * the tolerance only covers the two builds' float results differing in the
 * last bits (clang's and gcc's code for the palettes): a channel may differ
 * by up to RT_TOLERANCE levels, and at most RT_BUDGET_PER_MILLE pixels per
 * thousand may differ more (edges where such a difference moves a pixel).
 * A failure writes NAME-actual.png and NAME-diff.png (the pixels over the
 * tolerance in red) next to it and names them.
 *
 * Regenerating, after a deliberate change to the picture (look at the new
 * images before committing them):
 *
 *   FIGHT_GOLDEN_UPDATE=1 build/tests/test_golden
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "base/mem.h"
#include "render_util.h"

#include <sys/stat.h>

#define RT_TOLERANCE 8
#define RT_BUDGET_PER_MILLE 4

typedef enum GoldenKind { GOLDEN_RENDER = 0, GOLDEN_REPLAY, GOLDEN_PRACTICE } GoldenKind;

typedef struct GoldenCase {
    const char *name;
    const char *attack; /* render: the stock attack */
    const char *args;
    GoldenKind kind;
    int tick; /* replay: the tick drawn */
} GoldenCase;

#define GOLDEN_REPLAY_FILE FIGHT_TEST_DATA_DIR "/replays/aggressive_counter_7.replay"
#define GOLDEN_REPLAY_MAKE                                                                         \
    "match --bots aggressive,counter --seed 7 --loadouts 1234,2341 --rounds 2 --round-ticks 1200"

/* The close-up of the thrust's start key (elbow bent 150 degrees, the
 * wrist 90) shows where the modes differ: the joints. */
#define GOLDEN_CLOSE "--blend 0 --distance 0.9 --yaw 90 --pitch 5 --target 0.25,1.2,-0.2"

static const GoldenCase golden_cases[] = {
    {"thrust_segments", "thrust.json", GOLDEN_CLOSE " --mode segments", GOLDEN_RENDER, 0},
    {"thrust_rigid", "thrust.json", GOLDEN_CLOSE " --mode rigid", GOLDEN_RENDER, 0},
    {"thrust_weighted", "thrust.json", GOLDEN_CLOSE " --mode weighted", GOLDEN_RENDER, 0},
    {"thrust_dqs", "thrust.json", GOLDEN_CLOSE " --mode dqs", GOLDEN_RENDER, 0},
    {"thrust_weights", "thrust.json", GOLDEN_CLOSE " --mode weights", GOLDEN_RENDER, 0},
    {"cleave_weighted", "overhead_cleave.json", "--blend 0.5 --mode weighted", GOLDEN_RENDER, 0},
    {"slash_start", "horizontal_slash.json", "--blend 0 --mode rigid", GOLDEN_RENDER, 0},
    {"slash_end", "horizontal_slash.json", "--blend 1 --mode dqs", GOLDEN_RENDER, 0},
    {"rising_hand_weights", "rising_cut.json", "--blend 0.7 --mode weights --bone hand",
     GOLDEN_RENDER, 0},
    {"cleave_swing", "overhead_cleave.json", "--blend 0.6 --ghosts --trail --opponent --compare",
     GOLDEN_RENDER, 0},
    {"cleave_nlerp", "overhead_cleave.json", "--blend 0.5 --interp nlerp --ghosts --compare",
     GOLDEN_RENDER, 0},
    {"slash_first_person", "horizontal_slash.json",
     "--blend 0.5 --camera first-person --opponent --trail", GOLDEN_RENDER, 0},
    /* Replay mode: fighter 0's rising cut lands (the torso hit red), a parry
     * from the side, the two standing apart, fighter 1's view of its cleave. */
    {"replay_216_eyes", NULL, "--camera eyes --hitboxes", GOLDEN_REPLAY, 216},
    {"replay_252_side", NULL, "--camera side --hitboxes", GOLDEN_REPLAY, 252},
    {"replay_130_side", NULL, "--camera side", GOLDEN_REPLAY, 130},
    {"replay_280_other", NULL, "--camera other --hitboxes", GOLDEN_REPLAY, 280},
    /* Fight mode: the player's own arm linking a chain, its swept blade. */
    {"practice_eyes", NULL, "--autopilot chain_heavy --seed 3 --hitboxes --frames 60",
     GOLDEN_PRACTICE, 0},
};
#define GOLDEN_COUNT (int)(sizeof golden_cases / sizeof golden_cases[0])
#define GOLDEN_SIZE "320x180"

/* The replay's state hash at every tick, re-simulated here. */
static uint64_t golden_hash_at(int tick)
{
    static uint64_t hash[MATCH_MAX_TICKS + 1];
    static int done;
    if (!done)
        test_replay_hashes(GOLDEN_REPLAY_FILE, hash);
    done = 1;
    return hash[tick];
}

static void render_case(const GoldenCase *c, const char *out)
{
    char cmd[2048], sout[1024], serr[2048];
    if (c->kind == GOLDEN_REPLAY)
        snprintf(cmd, sizeof cmd,
                 "%s/fight replay %s --tick %d --size %s %s --no-hud --frames 2 --screenshot %s",
                 FIGHT_BIN_DIR, GOLDEN_REPLAY_FILE, c->tick, GOLDEN_SIZE, c->args, out);
    else if (c->kind == GOLDEN_PRACTICE)
        snprintf(cmd, sizeof cmd, "%s/fight fight --size %s %s --no-hud --screenshot %s",
                 FIGHT_BIN_DIR, GOLDEN_SIZE, c->args, out);
    else
        snprintf(cmd, sizeof cmd, "%s/fight render --attack %s/attacks/%s --size %s %s --out %s",
                 FIGHT_BIN_DIR, FIGHT_DATA_DIR, c->attack, GOLDEN_SIZE, c->args, out);
    int status = test_run(cmd, NULL, sout, sizeof sout, serr, sizeof serr);
    if (status != 0)
        fail_msg("%s: `%s` exited %d: %s", c->name, cmd, status, serr);
    if (c->kind != GOLDEN_REPLAY)
        return;
    /* The right frame: the tick asked for, with the re-simulation's state. */
    unsigned tick = 0;
    unsigned long long hash = 0;
    const char *line = strstr(sout, "\ntick ");
    if (!line || sscanf(line, "\ntick %u hash %llx", &tick, &hash) != 2)
        fail_msg("%s: no \"tick N hash H\" line in: %s", c->name, sout);
    assert_int_equal(tick, c->tick);
    if (hash != golden_hash_at(c->tick))
        fail_msg("%s: drew tick %u with hash %016llx; re-simulated it is %016llx", c->name, tick,
                 hash, (unsigned long long)golden_hash_at(c->tick));
    assert_non_null(strstr(sout, "verified: 12 checkpoints"));
}

/* The committed replay is what the documented command makes. */
static void test_committed_replay(void **state)
{
    (void)state;
    char path[512], cmd[1024], sout[1024], serr[1024];
    test_tmp_path(path, sizeof path, "golden-remade.replay");
    snprintf(cmd, sizeof cmd, "%s/fight-anim %s --out %s", FIGHT_BIN_DIR, GOLDEN_REPLAY_MAKE, path);
    int status = test_run(cmd, NULL, sout, sizeof sout, serr, sizeof serr);
    if (status != 0)
        fail_msg("`%s` exited %d: %s", cmd, status, serr);
    assert_non_null(strstr(sout, "ticks=743"));
    size_t a_len, b_len;
    char *a = test_file_text(path, &a_len), *b = test_file_text(GOLDEN_REPLAY_FILE, &b_len);
    assert_int_equal(a_len, b_len);
    assert_memory_equal(a, b, a_len);
    mem_free(a);
    mem_free(b);
}

static void test_golden_images(void **state)
{
    (void)state;
    int update = getenv("FIGHT_GOLDEN_UPDATE") != NULL;
    int failed = 0;
    for (int i = 0; i < GOLDEN_COUNT; i++) {
        const GoldenCase *c = &golden_cases[i];
        char golden[512], actual[512], diff[512], name[128];
        snprintf(golden, sizeof golden, "%s/%s.png", FIGHT_GOLDEN_DIR, c->name);
        snprintf(name, sizeof name, "golden-%s-actual.png", c->name);
        test_tmp_path(actual, sizeof actual, name);
        snprintf(name, sizeof name, "golden-%s-diff.png", c->name);
        test_tmp_path(diff, sizeof diff, name);
        render_case(c, update ? golden : actual);
        if (update) {
            printf("test_golden: wrote %s\n", golden);
            continue;
        }
        RtCompare cmp;
        int w = 0, h = 0;
        rt_png_size(actual, &w, &h);
        long budget = (long)w * h * RT_BUDGET_PER_MILLE / 1000;
        if (rt_compare_png(actual, golden, RT_TOLERANCE, budget, diff, &cmp)) {
            printf("test_golden: %s differs: %ld pixels over %d levels (budget %ld), worst %d; "
                   "the image: %s; the difference: %s\n",
                   c->name, cmp.over, RT_TOLERANCE, budget, cmp.worst, actual,
                   cmp.diff[0] ? cmp.diff : "(none: the files do not compare)");
            failed++;
        } else {
            printf("test_golden: %s matches (%ld pixels over %d levels, worst %d)\n", c->name,
                   cmp.over, RT_TOLERANCE, cmp.worst);
            remove(actual);
        }
    }
    if (failed)
        fail_msg("%d of %d golden images differ (regenerate with FIGHT_GOLDEN_UPDATE=1 "
                 "build/tests/test_golden after checking the new pictures)",
                 failed, GOLDEN_COUNT);
}

/* The five render modes draw five different pictures of one pose: a mode
 * that stopped mattering could not hide behind regenerated images. */
static void test_modes_differ(void **state)
{
    (void)state;
    for (int i = 0; i < 5; i++) {
        for (int j = i + 1; j < 5; j++) {
            char a[512], b[512];
            snprintf(a, sizeof a, "%s/%s.png", FIGHT_GOLDEN_DIR, golden_cases[i].name);
            snprintf(b, sizeof b, "%s/%s.png", FIGHT_GOLDEN_DIR, golden_cases[j].name);
            RtCompare cmp;
            int differ = rt_compare_png(a, b, RT_TOLERANCE, 100, NULL, &cmp) != 0;
            printf("test_golden: %s and %s: %ld pixels differ\n", golden_cases[i].name,
                   golden_cases[j].name, cmp.over);
            assert_true(differ);
        }
    }
}

/* The comparison itself fails when it should: a picture of another attack
 * differs from a golden one by far more than the budget. */
static void test_compare_catches_a_change(void **state)
{
    (void)state;
    char actual[512], diff[512];
    test_tmp_path(actual, sizeof actual, "golden-changed.png");
    test_tmp_path(diff, sizeof diff, "golden-changed-diff.png");
    GoldenCase other = {"changed", "thrust.json", "--blend 0.5 --mode weighted", GOLDEN_RENDER, 0};
    render_case(&other, actual);
    char golden[512];
    snprintf(golden, sizeof golden, "%s/cleave_weighted.png", FIGHT_GOLDEN_DIR);
    RtCompare cmp;
    assert_int_equal(rt_compare_png(actual, golden, RT_TOLERANCE, 320 * 180 / 250, diff, &cmp), -1);
    assert_true(cmp.over > 320 * 180 / 100);
    struct stat st;
    assert_int_equal(stat(diff, &st), 0);
    assert_true(st.st_size > 0);
    /* and a picture matches itself exactly */
    assert_int_equal(rt_compare_png(actual, actual, 0, 0, NULL, &cmp), 0);
    assert_int_equal(cmp.worst, 0);
}

int main(int argc, char **argv)
{
    rt_need_display(argc, argv);
    /* The practice case reads keys.conf: not the developer's own. */
    char config[512];
    test_tmp_path(config, sizeof config, "golden_config");
    setenv("XDG_CONFIG_HOME", config, 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_committed_replay),
        cmocka_unit_test(test_golden_images),
        cmocka_unit_test(test_modes_differ),
        cmocka_unit_test(test_compare_catches_a_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
