/* test_golden: `fight render` against golden images. Each case draws a
 * stock attack at a blend in a render mode (with ghosts, the trail, the
 * dummy or the first-person camera in some) through the real program into
 * build/tests/tmp, and compares it with tests/render/golden/NAME.png.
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
#include "test_util.h"

#include "render_util.h"

#include <sys/stat.h>

#define RT_TOLERANCE 8
#define RT_BUDGET_PER_MILLE 4

typedef struct GoldenCase {
    const char *name;
    const char *attack;
    const char *args;
} GoldenCase;

/* The close-up of the thrust's start key (elbow bent 150 degrees, the
 * wrist 90) shows where the modes differ: the joints. */
#define GOLDEN_CLOSE "--blend 0 --distance 0.9 --yaw 90 --pitch 5 --target 0.25,1.2,-0.2"

static const GoldenCase golden_cases[] = {
    {"thrust_segments", "thrust.json", GOLDEN_CLOSE " --mode segments"},
    {"thrust_rigid", "thrust.json", GOLDEN_CLOSE " --mode rigid"},
    {"thrust_weighted", "thrust.json", GOLDEN_CLOSE " --mode weighted"},
    {"thrust_dqs", "thrust.json", GOLDEN_CLOSE " --mode dqs"},
    {"thrust_weights", "thrust.json", GOLDEN_CLOSE " --mode weights"},
    {"cleave_weighted", "overhead_cleave.json", "--blend 0.5 --mode weighted"},
    {"slash_start", "horizontal_slash.json", "--blend 0 --mode rigid"},
    {"slash_end", "horizontal_slash.json", "--blend 1 --mode dqs"},
    {"rising_hand_weights", "rising_cut.json", "--blend 0.7 --mode weights --bone hand"},
    {"cleave_swing", "overhead_cleave.json", "--blend 0.6 --ghosts --trail --opponent --compare"},
    {"cleave_nlerp", "overhead_cleave.json", "--blend 0.5 --interp nlerp --ghosts --compare"},
    {"slash_first_person", "horizontal_slash.json",
     "--blend 0.5 --camera first-person --opponent --trail"},
};
#define GOLDEN_COUNT (int)(sizeof golden_cases / sizeof golden_cases[0])
#define GOLDEN_SIZE "320x180"

static void render_case(const GoldenCase *c, const char *out)
{
    char cmd[2048], sout[512], serr[2048];
    snprintf(cmd, sizeof cmd, "%s/fight render --attack %s/attacks/%s --size %s %s --out %s",
             FIGHT_BIN_DIR, FIGHT_DATA_DIR, c->attack, GOLDEN_SIZE, c->args, out);
    int status = test_run(cmd, NULL, sout, sizeof sout, serr, sizeof serr);
    if (status != 0)
        fail_msg("%s: fight render exited %d: %s", c->name, status, serr);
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
    GoldenCase other = {"changed", "thrust.json", "--blend 0.5 --mode weighted"};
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
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_images),
        cmocka_unit_test(test_modes_differ),
        cmocka_unit_test(test_compare_catches_a_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
