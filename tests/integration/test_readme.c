/* test_readme: the README's examples are run and their outputs compared, so
 * that what it shows is what the programs print.
 *
 * The convention (the README's "Tests" section says the same):
 * - A block fenced as ```sh that holds a line starting with "$ " is a
 *   session; other blocks are not run. A fence may be indented (in a list
 *   item): the block's lines lose that much indentation. A "$ COMMAND" line is run by /bin/sh
 *   (a line ending in a backslash goes on on the next one); the lines after
 *   it, up to the next "$ " line or the end of the block, are its output:
 *   standard output and standard error together, as they arrive on one pipe.
 * - A line that is exactly "..." stands for any number of lines, none
 *   included; "..." inside a line stands for any run of characters.
 * - Every session runs in one working folder, shared by the whole README in
 *   order (as a newcomer follows it), where build/bin holds the programs and
 *   data/ is a copy of the repository's. With no server of its own, a session
 *   has FIGHT_SERVER pointing where nothing listens.
 * - "$ build/bin/fightd ... &" starts a fresh fightd for the rest of its
 *   block: the real one, on a free port, with a new database and a new key
 *   folder (XDG_CONFIG_HOME); FIGHT_SERVER points at it. Its own output is
 *   not compared, and it is stopped at the block's end. In the outputs its
 *   address reads as the default, 127.0.0.1:7777, and the key folder as
 *   ~/.config.
 * - A command that runs longer than 60 seconds fails; exit statuses are not
 *   compared (an example may show a failure).
 */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "harness.h"
#include "base/mem.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define README_LINES 4096
#define README_OUT (1 << 20)

typedef struct Readme {
    char *text;
    char *line[README_LINES];
    int count;
} Readme;

static Readme readme;
static char workdir[400], config[512], script[512];
static char got[README_OUT], errs[4096];
static int failures;

static void readme_load(void)
{
    FILE *f = fopen(FIGHT_SOURCE_DIR "/README.md", "rb");
    if (!f)
        fail_msg("cannot open %s", FIGHT_SOURCE_DIR "/README.md");
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    readme.text = buf;
    for (char *p = buf; *p && readme.count < README_LINES;) {
        readme.line[readme.count++] = p;
        char *eol = strchr(p, '\n');
        if (!eol)
            break;
        *eol = '\0';
        p = eol + 1;
    }
}

/* Does line match pattern, in which "..." stands for any run of characters? */
static int line_matches(const char *pattern, const char *line)
{
    const char *dots = strstr(pattern, "...");
    if (!dots)
        return strcmp(pattern, line) == 0;
    size_t head = (size_t)(dots - pattern);
    if (strncmp(pattern, line, head) != 0)
        return 0;
    const char *rest = dots + 3;
    for (const char *at = line + head;; at++) {
        if (line_matches(rest, at))
            return 1;
        if (!*at)
            return 0;
    }
}

/* Do the lines got[0..ng) match want[0..nw), where a "..." line stands for
 * any number of lines? */
static int lines_match(char **want, int nw, char **have, int nh)
{
    if (nw == 0)
        return nh == 0;
    if (strcmp(want[0], "...") == 0) {
        for (int skip = 0; skip <= nh; skip++)
            if (lines_match(want + 1, nw - 1, have + skip, nh - skip))
                return 1;
        return 0;
    }
    return nh > 0 && line_matches(want[0], have[0]) &&
           lines_match(want + 1, nw - 1, have + 1, nh - 1);
}

/* Replaces every `from` in text (of capacity size) with `to`. */
static void replace_all(char *text, size_t size, const char *from, const char *to)
{
    size_t fl = strlen(from), tl = strlen(to);
    if (fl == 0)
        return;
    for (char *p = strstr(text, from); p; p = strstr(p + tl, from)) {
        size_t tail = strlen(p + fl);
        if ((size_t)(p - text) + tl + tail + 1 > size)
            return;
        memmove(p + tl, p + fl, tail + 1);
        memcpy(p, to, tl);
    }
}

/* Runs a command of the session in the working folder; its output into got. */
static void run_command(const char *command, const char *server)
{
    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "%s\n", command);
    fclose(f);
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "{ cd '%s' && FIGHT_SERVER='%s' XDG_CONFIG_HOME='%s' timeout 60 sh '%s' 2>&1; "
             "test $? -ne 124; }",
             workdir, server, config, script);
    int status = test_run(cmd, NULL, got, sizeof got, errs, sizeof errs);
    if (status != 0) {
        printf("README: \"%s\" did not finish within 60 s\n", command);
        failures++;
    }
}

/* Makes a fresh key folder for a session's server. */
static void fresh_config(int serial)
{
    snprintf(config, sizeof config, "%s-config-%d", workdir, serial);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -m 700 '%s'", config, config);
    assert_int_equal(system(cmd), 0);
}

/* The spaces before a fence line's ``` (-1 when it is no fence). */
static int fence_indent(const char *line)
{
    int n = 0;
    while (line[n] == ' ')
        n++;
    return strncmp(line + n, "```", 3) == 0 ? n : -1;
}

/* Runs the session from line `first` (the one after the fence) to the closing
 * fence, its lines indented by indent; returns the line after it. */
static int run_session(int first, int indent, int *sessions, int *commands)
{
    int end = first;
    while (end < readme.count && fence_indent(readme.line[end]) < 0)
        end++;
    for (int i = first; i < end; i++) {
        char *l = readme.line[i];
        int n = 0;
        while (n < indent && l[n] == ' ')
            n++;
        readme.line[i] = l + n;
    }
    int has_command = 0;
    for (int i = first; i < end; i++)
        has_command |= strncmp(readme.line[i], "$ ", 2) == 0;
    if (!has_command)
        return end + 1;
    (*sessions)++;
    Harness h;
    int serving = 0;
    char server[64] = "127.0.0.1:9";
    for (int i = first; i < end;) {
        if (strncmp(readme.line[i], "$ ", 2) != 0) {
            printf("README.md:%d: output with no command before it: \"%s\"\n", i + 1,
                   readme.line[i]);
            failures++;
            i++;
            continue;
        }
        int at = i;
        static char command[8192];
        command[0] = '\0';
        for (const char *l = readme.line[i] + 2;; l = readme.line[i]) {
            size_t used = strlen(command), len = strlen(l);
            snprintf(command + used, sizeof command - used, "%s\n", l);
            i++;
            if (len == 0 || l[len - 1] != '\\' || i >= end)
                break;
        }
        int want_start = i;
        while (i < end && strncmp(readme.line[i], "$ ", 2) != 0)
            i++;
        (*commands)++;
        /* A fightd in the background: the test's own, fresh. */
        if (strncmp(command, "build/bin/fightd", 16) == 0 && strstr(command, "&")) {
            if (serving)
                harness_stop(&h);
            char db[512], name[64];
            snprintf(name, sizeof name, "readme-%d.db", at + 1);
            if (harness_start(&h, harness_db_path(db, sizeof db, name), NULL))
                fail_msg("README.md:%d: fightd did not start", at + 1);
            serving = 1;
            snprintf(server, sizeof server, "%s", h.server);
            fresh_config(at + 1);
            continue;
        }
        run_command(command, server);
        replace_all(got, sizeof got, server, "127.0.0.1:7777");
        replace_all(got, sizeof got, config, "~/.config");
        static char *have[README_LINES];
        int nh = 0;
        for (char *p = got; *p && nh < README_LINES;) {
            have[nh++] = p;
            char *eol = strchr(p, '\n');
            if (!eol)
                break;
            *eol = '\0';
            p = eol + 1;
        }
        if (!lines_match(readme.line + want_start, i - want_start, have, nh)) {
            failures++;
            printf("README.md:%d: the output of\n  %.*s\ndoes not match. The README shows:\n",
                   at + 1, (int)strlen(command) - 1, command);
            for (int k = want_start; k < i; k++)
                printf("  | %s\n", readme.line[k]);
            printf("and the program printed:\n");
            for (int k = 0; k < nh; k++)
                printf("  | %s\n", have[k]);
        }
    }
    if (serving && harness_stop(&h) != 0) {
        printf("README.md:%d: the session's fightd did not stop cleanly\n", first);
        failures++;
    }
    return end + 1;
}

static void test_readme_examples(void **state)
{
    (void)state;
    readme_load();
    test_tmp_path(workdir, sizeof workdir, "readme");
    snprintf(script, sizeof script, "%s.sh", workdir);
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && mkdir -p '%s/build' && ln -s '%s' '%s/build/bin' && "
             "cp -R '%s' '%s/data'",
             workdir, workdir, FIGHT_BIN_DIR, workdir, FIGHT_DATA_DIR, workdir);
    assert_int_equal(system(cmd), 0);
    fresh_config(0);
    int sessions = 0, commands = 0;
    for (int i = 0; i < readme.count;) {
        int indent = fence_indent(readme.line[i]);
        if (indent >= 0 && strcmp(readme.line[i] + indent, "```sh") == 0)
            i = run_session(i + 1, indent, &sessions, &commands);
        else if (indent >= 0) /* another kind of block: to its end, not run */
            for (i++; i < readme.count && fence_indent(readme.line[i++]) < 0;) {
            }
        else
            i++;
    }
    printf("README: %d sessions, %d commands, %d mismatches\n", sessions, commands, failures);
    assert_true(sessions >= 5);
    assert_int_equal(failures, 0);
}

/* The matcher itself: what "..." may and may not stand for. */
static void test_matcher(void **state)
{
    (void)state;
    assert_true(line_matches("abc", "abc"));
    assert_false(line_matches("abc", "abcd"));
    assert_true(line_matches("a...d", "abcd"));
    assert_true(line_matches("a...d", "ad"));
    assert_false(line_matches("a...d", "abc"));
    assert_true(line_matches("{\"x\":1,...,\"y\":2,...}", "{\"x\":1,\"q\":3,\"y\":2,\"z\":0}"));
    assert_false(line_matches("{\"x\":1,...,\"y\":2,...}", "{\"x\":1,\"y\":3}"));
    char l1[] = "one", l2[] = "two", l3[] = "three", dots[] = "...";
    char *have[3] = {l1, l2, l3};
    char *w1[2] = {l1, dots}, *w2[3] = {dots, l2, dots}, *w3[2] = {l1, l3}, *w4[2] = {dots, l1};
    assert_true(lines_match(w1, 2, have, 3));
    assert_true(lines_match(w2, 3, have, 3));
    assert_false(lines_match(w3, 2, have, 3));
    assert_false(lines_match(w4, 2, have, 3));
    assert_true(lines_match(w4 + 1, 1, have, 1));
    char *w5[1] = {dots};
    assert_true(lines_match(w5, 1, have, 0));
}

int main(void)
{
    mem_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matcher),
        cmocka_unit_test(test_readme_examples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
