/* test_golden_cli: `fight-anim golden` as a maintainer uses it. It writes a
 * file that checks, refuses to overwrite one of the same simulation version
 * without --force, names every line whose match differs, and says plainly
 * when a file was written under other rules, another rig or other stock
 * data. Its fixture carries the matches to sim-golden, which agrees and
 * refuses what is not a fixture for its build, naming why. (The checked-in
 * golden file itself is the sim_golden test.) */
#include "test_util.h"

#include "base/mem.h"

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

/* ---- the fixture and sim-golden ---- */

static int sim_golden(const char *fixture, const char *file)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' '%s' '%s'", SIM_GOLDEN, fixture, file);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

/* The fixture at from with its bytes [at, at + n) replaced by with (n bytes;
 * with NULL: cut there), or extra bytes appended (at -1), written to to. */
static void fixture_edit(const char *from, const char *to, long at, size_t n, const char *with)
{
    size_t len;
    char *bytes = test_file_text(from, &len);
    FILE *f = fopen(to, "wb");
    assert_non_null(f);
    if (at < 0) {
        fwrite(bytes, 1, len, f);
        fwrite("xx", 1, 2, f);
    } else if (!with) {
        fwrite(bytes, 1, (size_t)at, f);
    } else {
        memcpy(bytes + at, with, n);
        fwrite(bytes, 1, len, f);
    }
    fclose(f);
    mem_free(bytes);
}

static void test_fixture(void **state)
{
    (void)state;
    char golden_path[512], fx[512], bad[512], args[1100];
    test_tmp_path(golden_path, sizeof golden_path, "golden_fx.txt");
    test_tmp_path(fx, sizeof fx, "golden.fixture");
    test_tmp_path(bad, sizeof bad, "golden_bad.fixture");
    remove(golden_path);
    snprintf(args, sizeof args, "--write '%s' --matches 12", golden_path);
    assert_int_equal(golden(args), 0);
    snprintf(args, sizeof args, "--fixture '%s'", fx);
    assert_int_equal(golden(args), 0);
    assert_non_null(strstr(out, "wrote the fixture"));
    /* sim-golden agrees with fight-anim, and finds what fight-anim finds. */
    assert_int_equal(sim_golden(fx, golden_path), 0);
    assert_non_null(strstr(out, "sim-golden: 12 matches agree"));
    edit(golden_path, "hash=", "hash=1");
    assert_int_equal(sim_golden(fx, golden_path), 1);
    assert_non_null(strstr(err, ":10: seed 1: recorded"));
    assert_non_null(strstr(err, "sim-golden: 1 of 12 matches differ"));
    /* What is not a fixture, or not one for this build, is refused by name. */
    assert_int_equal(sim_golden(golden_path, golden_path), 1);
    assert_non_null(strstr(err, "not a golden fixture"));
    fixture_edit(fx, bad, 12, 4, "\x01\x00\x00\x00"); /* the Rig's size */
    assert_int_equal(sim_golden(bad, golden_path), 1);
    assert_non_null(strstr(err, "another layout or version"));
    fixture_edit(fx, bad, 8, 4, "\x01\x02\x03\x04"); /* the byte order, swapped */
    assert_int_equal(sim_golden(bad, golden_path), 1);
    assert_non_null(strstr(err, "another byte order or float format"));
    fixture_edit(fx, bad, 200, 0, NULL);
    assert_int_equal(sim_golden(bad, golden_path), 1);
    assert_non_null(strstr(err, "cut short"));
    fixture_edit(fx, bad, -1, 0, NULL);
    assert_int_equal(sim_golden(bad, golden_path), 1);
    assert_non_null(strstr(err, "2 bytes past the last bot script"));
    assert_int_equal(sim_golden("/nonexistent/fixture", golden_path), 1);
    assert_non_null(strstr(err, "/nonexistent/fixture: cannot open"));
    /* Usage. */
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' only-one", SIM_GOLDEN);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 2);
    assert_non_null(strstr(err, "usage: sim-golden FIXTURE GOLDEN_FILE"));
    snprintf(args, sizeof args, "--fixture '%s' '%s'", fx, golden_path);
    assert_int_equal(golden(args), 2);
    assert_non_null(strstr(err, "--fixture OUT takes no FILE"));
    assert_int_equal(golden("--fixture /nonexistent/dir/fx"), 1);
    assert_non_null(strstr(err, "cannot create /nonexistent/dir/fx"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write_and_check),
        cmocka_unit_test(test_mismatches),
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_fixture),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
