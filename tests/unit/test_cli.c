/* test_cli: the option table (common/base/cli): every type, the ranges and
 * their one wording, unknown options, missing values, repeats, help. */
#include "test_util.h"

#include "base/cli.h"
#include "base/file.h"
#include "base/mem.h"

static const char *const modes[] = {"rigid", "skin", "dq", NULL};

static int applied;
static int apply_limit(void *ctx, const char *value, Err *e)
{
    (void)ctx;
    if (strchr(value, '=') == NULL)
        return err_set(e, ERR_INVALID, "--limit %s needs a value: NAME=N", value);
    applied++;
    return ERR_OK;
}

static const CliOption opts[] = {
    {"--quiet", CLI_FLAG, NULL, "say less", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--port", CLI_INT, "N", "the UDP port", "7777", 0, 65535, NULL, 0, 0, NULL},
    {"--blend", CLI_NUMBER, "T", "where in the swing", "0.5", 0, 1, NULL, 0, 0, NULL},
    {"--turn", CLI_NUMBER, "DEG", "any finite number", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--name", CLI_STRING, "NAME", "a name, maybe empty", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--bind", CLI_STRING, "ADDR", "never empty", NULL, 0, 0, NULL, 0, CLI_NONEMPTY, NULL},
    {"--mode", CLI_CHOICE, "MODE", "how to draw", "skin", 0, 0, modes, 0, 0, NULL},
    {"--db", CLI_PATH, "PATH", "the file", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--script", CLI_PATH, "FILE", "up to two", NULL, 0, 0, NULL, 2, 0, NULL},
    {"--limit", CLI_STRING, "NAME=N", "any number of times", NULL, 0, 0, NULL, CLI_MANY, 0,
     apply_limit},
    {"--id", CLI_INT, "ID", "no upper end", NULL, 1, CLI_UNBOUNDED, NULL, 0, 0, NULL},
    {"--secret", CLI_FLAG, NULL, "not shown", NULL, 0, 0, NULL, 0, CLI_HIDDEN, NULL},
    CLI_END,
};

static Cli cli;
static Err e;

/* Parses the words of line (split at spaces, at most 31). */
static int parse(const char *line, int stop)
{
    static char buf[512];
    static char *argv[32];
    snprintf(buf, sizeof buf, "%s", line);
    int argc = 0;
    for (char *t = strtok(buf, " "); t && argc < 31; t = strtok(NULL, " "))
        argv[argc++] = strcmp(t, "''") == 0 ? t + 2 : t; /* '' is the empty word */
    err_clear(&e);
    return cli_parse(&cli, "prog", opts, argc, argv, stop, NULL, &e);
}

static void expect_error(const char *line, int code, const char *msg)
{
    int rc = parse(line, 0);
    if (rc != code || strcmp(e.msg, msg) != 0)
        fail_msg("\"%s\": %s \"%s\", wanted %s \"%s\"", line, err_name(rc), e.msg, err_name(code),
                 msg);
}

static void test_defaults(void **state)
{
    (void)state;
    assert_int_equal(parse("", 0), ERR_OK);
    assert_int_equal(cli_flag(&cli, "--quiet"), 0);
    assert_int_equal(cli_int(&cli, "--port"), 7777);
    assert_true(cli_number(&cli, "--blend") == 0.5);
    assert_int_equal(cli_choice(&cli, "--mode"), 1);
    assert_null(cli_string(&cli, "--db"));
    assert_string_equal(cli_string(&cli, "--port"), "7777");
    assert_int_equal(cli_given(&cli, "--port"), 0);
    assert_int_equal(cli.npos, 0);
    assert_int_equal(cli.help, 0);
}

static void test_every_type(void **state)
{
    (void)state;
    assert_int_equal(parse("--quiet --port 80 --blend=0.25 --turn -720.5 --name '' --bind host "
                           "--mode dq --db x.db",
                           0),
                     ERR_OK);
    assert_int_equal(cli_flag(&cli, "--quiet"), 1);
    assert_int_equal(cli_int(&cli, "--port"), 80);
    assert_true(cli_number(&cli, "--blend") == 0.25);
    assert_true(cli_number(&cli, "--turn") == -720.5);
    assert_string_equal(cli_string(&cli, "--name"), "");
    assert_string_equal(cli_string(&cli, "--bind"), "host");
    assert_int_equal(cli_choice(&cli, "--mode"), 2);
    assert_string_equal(cli_string(&cli, "--db"), "x.db");
    assert_int_equal(cli_given(&cli, "--port"), 1);
    /* The range's ends are in it. */
    assert_int_equal(parse("--port 0 --blend 1", 0), ERR_OK);
    assert_int_equal(cli_int(&cli, "--port"), 0);
    assert_int_equal(parse("--port=65535", 0), ERR_OK);
    assert_int_equal(cli_int(&cli, "--port"), 65535);
    /* A hidden option is parsed all the same. */
    assert_int_equal(parse("--secret", 0), ERR_OK);
    assert_int_equal(cli_flag(&cli, "--secret"), 1);
}

static void test_ranges(void **state)
{
    (void)state;
    expect_error("--port 65536", ERR_RANGE, "--port needs a whole number in 0 .. 65535, not \"65536\"");
    expect_error("--port -1", ERR_RANGE, "--port needs a whole number in 0 .. 65535, not \"-1\"");
    expect_error("--port 8x", ERR_RANGE, "--port needs a whole number in 0 .. 65535, not \"8x\"");
    expect_error("--port 1.5", ERR_RANGE, "--port needs a whole number in 0 .. 65535, not \"1.5\"");
    expect_error("--port 99999999999999999999", ERR_RANGE,
                 "--port needs a whole number in 0 .. 65535, not \"99999999999999999999\"");
    expect_error("--blend 1.01", ERR_RANGE, "--blend needs a number in 0 .. 1, not \"1.01\"");
    expect_error("--blend nan", ERR_RANGE, "--blend needs a number in 0 .. 1, not \"nan\"");
    expect_error("--turn inf", ERR_RANGE, "--turn needs a finite number, not \"inf\"");
    expect_error("--turn 1e999", ERR_RANGE, "--turn needs a finite number, not \"1e999\"");
    expect_error("--mode wire", ERR_RANGE, "--mode needs one of rigid, skin, dq, not \"wire\"");
    expect_error("--id 0", ERR_RANGE, "--id needs a whole number from 1, not \"0\"");
    assert_int_equal(parse("--id 9223372036854775807", 0), ERR_OK);
    assert_true(cli_int(&cli, "--id") == 9223372036854775807LL);
    expect_error("--db ''", ERR_INVALID, "--db needs a value");
    expect_error("--bind ''", ERR_INVALID, "--bind needs a value");
    /* The parsers the programs use for their positional arguments say the same. */
    long long v = 0;
    assert_int_equal(cli_parse_int("0", "MATCH_ID", 1, 9, &v, &e), ERR_RANGE);
    assert_string_equal(e.msg, "MATCH_ID needs a whole number in 1 .. 9, not \"0\"");
    double d = 0;
    assert_int_equal(cli_parse_number("-3.5", "X", 0, 0, &d, &e), ERR_OK);
    assert_true(d == -3.5);
}

static void test_unknown_and_missing(void **state)
{
    (void)state;
    expect_error("--bogus", ERR_INVALID, "unknown option \"--bogus\"");
    expect_error("--bogus=3", ERR_INVALID, "unknown option \"--bogus\"");
    expect_error("--por 1", ERR_INVALID, "unknown option \"--por\""); /* no abbreviations */
    expect_error("--port", ERR_INVALID, "--port needs a whole number in 0 .. 65535");
    expect_error("--blend", ERR_INVALID, "--blend needs a number in 0 .. 1");
    expect_error("--db", ERR_INVALID, "--db needs a value");
    expect_error("--limit", ERR_INVALID, "--limit needs NAME=N");
    expect_error("--mode", ERR_INVALID, "--mode needs one of rigid, skin, dq");
    expect_error("--quiet=1", ERR_INVALID, "--quiet takes no value (\"--quiet=1\")");
    /* An apply's own error stands as it gave it. */
    expect_error("--limit peers", ERR_INVALID, "--limit peers needs a value: NAME=N");
}

static void test_repeats(void **state)
{
    (void)state;
    expect_error("--port 1 --port 2", ERR_INVALID, "--port is given more than 1 time");
    expect_error("--quiet --quiet", ERR_INVALID, "--quiet is given more than 1 time");
    assert_int_equal(parse("--script a --script b", 0), ERR_OK);
    const CliValue *v = cli_value(&cli, "--script");
    assert_int_equal(v->count, 2);
    assert_string_equal(v->text[0], "a");
    assert_string_equal(v->text[1], "b");
    assert_string_equal(cli_string(&cli, "--script"), "b");
    expect_error("--script a --script b --script c", ERR_INVALID,
                 "--script is given more than 2 times");
    applied = 0;
    assert_int_equal(parse("--limit a=1 --limit b=2 --limit c=3 --limit d=4 --limit e=5 "
                           "--limit f=6 --limit g=7 --limit h=8 --limit i=9",
                           0),
                     ERR_OK);
    assert_int_equal(applied, 9);
    assert_int_equal(cli_given(&cli, "--limit"), 9);
    assert_string_equal(cli_string(&cli, "--limit"), "i=9");
}

static void test_positional(void **state)
{
    (void)state;
    /* Numbers with a sign and "-" are arguments, not options. */
    assert_int_equal(parse("a -332 --port 9 - b", 0), ERR_OK);
    assert_int_equal(cli.npos, 4);
    assert_string_equal(cli.pos[0], "a");
    assert_string_equal(cli.pos[1], "-332");
    assert_string_equal(cli.pos[2], "-");
    assert_string_equal(cli.pos[3], "b");
    assert_int_equal(cli_int(&cli, "--port"), 9);
    /* Global options end at the command: the rest is the command's. */
    assert_int_equal(parse("--port 9 save --bogus x", 1), ERR_OK);
    assert_int_equal(cli.npos, 3);
    assert_string_equal(cli.pos[0], "save");
    assert_string_equal(cli.pos[1], "--bogus");
    assert_string_equal(cli.pos[2], "x");
}

static void test_help(void **state)
{
    (void)state;
    assert_int_equal(parse("--port 1 --help", 0), ERR_OK);
    assert_int_equal(cli.help, 1);
    assert_int_equal(parse("-h", 0), ERR_OK);
    assert_int_equal(cli.help, 1);
    char *argv[] = {"--db", "--help", NULL};
    assert_int_equal(cli_wants_help(2, argv), 1);
    assert_int_equal(cli_wants_help(1, argv), 0);

    static const CliCommand cmd = {"draw", "draws a picture", "[--mode MODE] FILE\n--quiet",
                                   "Draws FILE.\n", opts, "Exit status 0.\n", NULL};
    char path[512];
    test_tmp_path(path, sizeof path, "cli_help.txt");
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    cli_print_help(f, "prog", &cmd);
    const CliCommand *const cmds[] = {&cmd};
    cli_print_commands(f, cmds, 1);
    fclose(f);
    size_t n = 0;
    char *text = NULL;
    assert_int_equal(file_read(path, 1 << 16, &text, &n, &e), ERR_OK);
    assert_string_equal(
        text, "usage: prog draw [--mode MODE] FILE\n"
              "       prog draw --quiet\n"
              "\n"
              "Draws FILE.\n"
              "\n"
              "options:\n"
              "  --quiet         say less\n"
              "  --port N        the UDP port (0 .. 65535; default 7777)\n"
              "  --blend T       where in the swing (0 .. 1; default 0.5)\n"
              "  --turn DEG      any finite number\n"
              "  --name NAME     a name, maybe empty\n"
              "  --bind ADDR     never empty\n"
              "  --mode MODE     how to draw (rigid, skin, dq; default skin)\n"
              "  --db PATH       the file\n"
              "  --script FILE   up to two\n"
              "  --limit NAME=N  any number of times\n"
              "  --id ID         no upper end (from 1)\n"
              "\n"
              "Exit status 0.\n"
              "commands:\n"
              "  draw  draws a picture\n");
    mem_free(text);
    assert_ptr_equal(cli_find(cmds, 1, "draw"), &cmd);
    assert_null(cli_find(cmds, 1, "paint"));
    remove(path);
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),   cmocka_unit_test(test_every_type),
        cmocka_unit_test(test_ranges),     cmocka_unit_test(test_unknown_and_missing),
        cmocka_unit_test(test_repeats),    cmocka_unit_test(test_positional),
        cmocka_unit_test(test_help),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
