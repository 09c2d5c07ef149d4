/* test_golden_cli: `fight-anim golden` as a maintainer uses it. It writes a
 * file that checks, refuses to overwrite one of the same simulation version
 * without --force, names every line whose match differs, and says plainly
 * when a file was written under other rules, another rig or other stock
 * data. (The checked-in golden file itself is the sim_golden test.) */
#include "test_util.h"

#include "mem.h"

#define ANIM FIGHT_BIN_DIR "/fight-anim"

static char out[65536], err[65536];

static int golden(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' golden %s --data '%s'", ANIM, args, FIGHT_DATA_DIR);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

/* path's text with the first `from` replaced by `to`. */
static void edit(const char *path, const char *from, const char *to)
{
    char *text = test_file_text(path, NULL);
    char *at = strstr(text, from);
    assert_non_null(at);
    static char edited[1 << 16];
    snprintf(edited, sizeof edited, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    mem_free(text);
    test_write_file(path, edited);
}

static void test_write_and_check(void **state)
{
    (void)state;
    char path[512], args[1024];
    test_tmp_path(path, sizeof path, "golden.txt");
    remove(path);
    snprintf(args, sizeof args, "--write '%s' --matches 12", path);
    assert_int_equal(golden(args), 0);
    assert_non_null(strstr(out, "wrote 12 matches"));
    snprintf(args, sizeof args, "'%s'", path);
    assert_int_equal(golden(args), 0);
    assert_non_null(strstr(out, "12 matches agree (simulation version"));
    /* The same again: refused, and the file is untouched. */
    char *before = test_file_text(path, NULL);
    snprintf(args, sizeof args, "--write '%s' --matches 3", path);
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, "already holds golden hashes for simulation version"));
    assert_non_null(strstr(err, "bump RULES_SIM_VERSION"));
    char *after = test_file_text(path, NULL);
    assert_string_equal(after, before);
    mem_free(after);
    mem_free(before);
    /* --force replaces it. */
    snprintf(args, sizeof args, "--write --force '%s' --matches 3", path);
    assert_int_equal(golden(args), 0);
    assert_non_null(strstr(out, "wrote 3 matches"));
    /* A file of another version is replaced without --force. */
    edit(path, "sim_version ", "sim_version 1");
    snprintf(args, sizeof args, "'%s'", path);
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, "the golden hashes are for simulation version 1"));
    snprintf(args, sizeof args, "--write '%s' --matches 3", path);
    assert_int_equal(golden(args), 0);
}

static void test_mismatches(void **state)
{
    (void)state;
    char path[512], args[1024];
    test_tmp_path(path, sizeof path, "golden_bad.txt");
    remove(path);
    snprintf(args, sizeof args, "--write '%s' --matches 4", path);
    assert_int_equal(golden(args), 0);
    snprintf(args, sizeof args, "'%s'", path);
    /* A hash that is not what the match gives: its line is named. */
    edit(path, "hash=", "hash=f");
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, ":10: seed 1: recorded"));
    assert_non_null(strstr(err, "1 of 4 matches differ"));
    /* Another rig, other stock data, another format, a broken line. */
    assert_int_equal(golden("--write --force /dev/null/x --matches 1"), 1);
    remove(path);
    snprintf(args, sizeof args, "--write '%s' --matches 2", path);
    assert_int_equal(golden(args), 0);
    snprintf(args, sizeof args, "'%s'", path);
    edit(path, "rig_digest ", "rig_digest 1");
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, "were made with rig digest"));
    remove(path);
    snprintf(args, sizeof args, "--write '%s' --matches 2", path);
    assert_int_equal(golden(args), 0);
    edit(path, "data_digest ", "data_digest 1");
    snprintf(args, sizeof args, "'%s'", path);
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, "the stock bots and attacks here give"));
    remove(path);
    snprintf(args, sizeof args, "--write '%s' --matches 2", path);
    assert_int_equal(golden(args), 0);
    edit(path, "bots=", "bots=lazy,");
    snprintf(args, sizeof args, "'%s'", path);
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, ":10: bots=lazy,"));
    edit(path, "loadouts=", "loadouts=9");
    assert_int_equal(golden(args), 1);
    edit(path, "format fight-golden/1", "format fight-golden/7");
    assert_int_equal(golden(args), 1);
    assert_non_null(strstr(err, "format fight-golden/7 is not fight-golden/1"));
}

static void test_usage(void **state)
{
    (void)state;
    assert_int_equal(golden(""), 2);
    assert_non_null(strstr(err, "FILE is missing"));
    assert_int_equal(golden("a b"), 2);
    assert_int_equal(golden("--force x"), 2);
    assert_non_null(strstr(err, "--force goes with --write"));
    assert_int_equal(golden("--write x --matches 0"), 2);
    assert_int_equal(golden("--write x --matches lots"), 2);
    assert_int_equal(golden("--quick x"), 2);
    assert_int_equal(golden("/nonexistent/golden.txt"), 1);
    assert_non_null(strstr(err, "cannot open"));
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' golden x --data /nonexistent", ANIM);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    assert_non_null(strstr(err, "/nonexistent/bots/aggressive.bot: cannot open"));
    assert_int_equal(golden("--help"), 0);
    assert_non_null(strstr(out, "usage: fight-anim golden FILE"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write_and_check),
        cmocka_unit_test(test_mismatches),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
