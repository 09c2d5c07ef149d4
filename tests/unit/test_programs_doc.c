/* test_programs_doc: docs/programs.md holds what every program prints for
 * --help, and for each of its commands' --help, word for word, under its
 * heading: the options a table knows (common/base/cli.h) and the page that
 * lists them cannot drift. A program not built here (fight without GL,
 * fight-bench without FIGHT_BUILD_BENCH) is not checked. The page is made
 * by tests/programs_doc.sh from the programs themselves. */
#include "test_util.h"

#include "base/err.h"
#include "base/file.h"
#include "base/mem.h"

#include <unistd.h>

#define DOC_PATH FIGHT_SOURCE_DIR "/docs/programs.md"
#define REGENERATE "sh tests/programs_doc.sh build/bin > docs/programs.md"

static char *doc;
static char out[1 << 16], err[1 << 14];

/* The help of "PROG[ CMD]" is in the page, fenced, after its heading. */
static void check_help(const char *prog, const char *cmd)
{
    char line[512], heading[160], *block = NULL;
    snprintf(line, sizeof line, "%s/%s%s%s --help", FIGHT_BIN_DIR, prog, cmd ? " " : "",
             cmd ? cmd : "");
    if (test_run(line, NULL, out, sizeof out, err, sizeof err) != 0)
        fail_msg("%s: exit status is not 0: %s", line, err);
    snprintf(heading, sizeof heading, "\n%s %s%s%s\n\n```text\n", cmd ? "###" : "##", prog,
             cmd ? " " : "", cmd ? cmd : "");
    const char *at = strstr(doc, heading);
    if (!at)
        fail_msg("docs/programs.md has no section \"%s %s%s%s\": run %s", cmd ? "###" : "##", prog,
                 cmd ? " " : "", cmd ? cmd : "", REGENERATE);
    size_t n = strlen(out);
    block = mem_alloc(n + 8);
    assert_non_null(block);
    snprintf(block, n + 8, "%s```\n", out);
    at += strlen(heading);
    if (strncmp(at, block, n + 4) != 0) {
        size_t same = 0;
        while (same < n && at[same] == out[same])
            same++;
        const char *bol = out + same;
        while (bol > out && bol[-1] != '\n')
            bol--;
        fail_msg("docs/programs.md's \"%s%s%s\" differs from what `%s%s%s --help` prints, from "
                 "its line \"%.*s\": run %s",
                 prog, cmd ? " " : "", cmd ? cmd : "", prog, cmd ? " " : "", cmd ? cmd : "",
                 (int)strcspn(bol, "\n"), bol, REGENERATE);
    }
    mem_free(block);
}

static void test_every_program(void **state)
{
    (void)state;
    static const char *const programs[] = {"fight", "fightd", "fight-bot", "fight-anim",
                                           "fight-bench"};
    int checked = 0;
    for (size_t p = 0; p < sizeof programs / sizeof programs[0]; p++) {
        char bin[512];
        snprintf(bin, sizeof bin, "%s/%s", FIGHT_BIN_DIR, programs[p]);
        if (access(bin, X_OK) != 0) {
            print_message("%s is not built here: not checked\n", programs[p]);
            continue;
        }
        check_help(programs[p], NULL);
        static char commands[64][TEST_COMMAND_NAME];
        int n = test_help_commands(out, commands, 64);
        for (int c = 0; c < n; c++)
            check_help(programs[p], commands[c]);
        checked++;
    }
    assert_true(checked >= 3); /* fightd, fight-bot and fight-anim are always built */
}

int main(void)
{
    mem_init();
    size_t len = 0;
    Err e;
    if (file_read(DOC_PATH, 1 << 20, &doc, &len, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_every_program)};
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    mem_free(doc);
    return failed;
}
