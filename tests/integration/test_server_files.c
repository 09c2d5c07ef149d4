/* test_server_files: fightd and its files and command line. Every command
 * line error exits 2 with its reason; check and attacks refuse a directory,
 * an empty file and someone else's SQLite file, and the server refuses the
 * last too; the database and its -wal and -shm are 0600 under any umask; a
 * clean stop leaves one checkpointed file; and on a full disk (a file-size
 * limit) the client is told what failed, never where the file is, the failed
 * checkpoint is logged, and no acknowledged save is lost; players whose names
 * look alike keep fightd from starting until one is renamed. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "base/mem.h"

#include <sqlite3.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static Rig rig;
static Attack thrust;
static ClNet net;
static Harness server; /* every case's fightd: the teardown kills it if the case fails */

static int teardown(void **state)
{
    (void)state;
    harness_kill(&server);
    return 0;
}
static char out[16384], err[16384];

static int fightd(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%s/fightd %s", FIGHT_BIN_DIR, args);
    return test_run(cmd, NULL, out, sizeof out, err, sizeof err);
}

/* fightd ARGS must exit with status and say want on standard error. */
static void expect_exit(const char *args, int status, const char *want)
{
    int got = fightd(args);
    if (got != status || !strstr(err, want))
        fail_msg("fightd %s: exit %d (wanted %d), stderr \"%s\" (wanted \"%s\")", args, got, status,
                 err, want);
}

static void test_command_line(void **state)
{
    (void)state;
    expect_exit("--port", 2, "--port needs a whole number");
    expect_exit("--port abc", 2, "not \"abc\"");
    expect_exit("--port 70000", 2, "0 .. 65535");
    expect_exit("--port -1", 2, "0 .. 65535");
    expect_exit("--rate 0", 2, "--rate needs a whole number in 1 ..");
    expect_exit("--rate", 2, "--rate");
    expect_exit("--bind", 2, "--bind needs a value");
    expect_exit("--bind ''", 2, "--bind needs a value");
    expect_exit("--db", 2, "--db needs a value");
    expect_exit("--db ''", 2, "--db needs a value");
    expect_exit("--limit", 2, "--limit needs NAME=N");
    expect_exit("--limit nope=1", 2, "no such limit");
    expect_exit("--limit login_ms=5", 2, "100 .. 600000");
    expect_exit("--limit login_ms", 2, "login_ms=N");
    expect_exit("--whatever", 2, "unknown option \"--whatever\"");
    expect_exit("check check", 2, "one command at a time");
    expect_exit("check attacks", 2, "one command at a time");
    expect_exit("replay", 2, "replay needs a match id");
    expect_exit("replay 0", 2, "replay needs a match id");
    expect_exit("replay twelve", 2, "not \"twelve\"");
    expect_exit("replay 1 check", 2, "one command at a time");
    expect_exit("check replay --all", 2, "one command at a time");
    assert_int_equal(fightd("--help"), 0);
    assert_non_null(strstr(out, "--limit NAME=N"));
    assert_non_null(strstr(out, "--normal-priority"));
    assert_non_null(strstr(out, "replay MATCH_ID | --all"));
    /* The README's table of limits is the one fightd has: same names, same
     * defaults, none missing. */
    static char readme[1 << 17];
    FILE *f = fopen(FIGHT_DATA_DIR "/../README.md", "rb");
    assert_non_null(f);
    readme[fread(readme, 1, sizeof readme - 1, f)] = '\0';
    fclose(f);
    const char *line = strstr(out, "Limits (");
    assert_non_null(line);
    int limits = 0;
    while ((line = strchr(line, '\n')) && *++line) {
        char name[64], row[128];
        int def = 0;
        if (sscanf(line, " %63s %d (", name, &def) != 2)
            continue;
        snprintf(row, sizeof row, "| `%s` | %d |", name, def);
        if (!strstr(readme, row))
            fail_msg("README.md has no row \"%s\" for fightd's limit %s", row, name);
        limits++;
    }
    assert_true(limits >= 13);
}

static void make_sqlite(const char *path, const char *sql)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    char *msg = NULL;
    if (sqlite3_exec(s, sql, NULL, NULL, &msg) != SQLITE_OK)
        fail_msg("%s: %s", sql, msg);
    sqlite3_close(s);
}

static void test_wrong_files(void **state)
{
    (void)state;
    char dir[512], path[600], args[1400];
    test_tmp_path(dir, sizeof dir, "files");
    snprintf(args, sizeof args, "rm -rf '%s' && mkdir -p '%s'", dir, dir);
    assert_int_equal(system(args), 0);
    /* A directory. */
    for (int k = 0; k < 3; k++) {
        static const char *const cmd[3] = {"check", "attacks", "--port 0"};
        snprintf(args, sizeof args, "--db '%s' %s", dir, cmd[k]);
        expect_exit(args, 1, "is a directory, not a database file");
    }
    /* An empty file: not a database to check; the server makes one of it. */
    snprintf(path, sizeof path, "%s/empty.db", dir);
    test_write_file(path, "");
    snprintf(args, sizeof args, "--db '%s' check", path);
    expect_exit(args, 1, "is empty: not a Fight database yet");
    snprintf(args, sizeof args, "--db '%s' attacks", path);
    expect_exit(args, 1, "is empty");
    assert_int_equal(harness_start(&server, path, NULL), 0);
    assert_int_equal(harness_stop(&server), 0);
    snprintf(args, sizeof args, "--db '%s' check", path);
    assert_int_equal(fightd(args), 0);
    /* Someone else's database: refused by all three, and left as it was. */
    snprintf(path, sizeof path, "%s/notes.db", dir);
    make_sqlite(path, "CREATE TABLE notes (body TEXT); INSERT INTO notes VALUES ('keep me');");
    for (int k = 0; k < 3; k++) {
        static const char *const cmd[3] = {"check", "attacks", "--port 0"};
        snprintf(args, sizeof args, "--db '%s' %s", path, cmd[k]);
        expect_exit(args, 1,
                    "is an SQLite database but not Fight's (user_version 0, tables: notes)");
    }
    char side[700];
    snprintf(side, sizeof side, "%s-wal", path);
    assert_false(test_file_exists(side));
    snprintf(args, sizeof args, "sqlite3 '%s' .tables", path);
    assert_int_equal(test_run(args, NULL, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "notes\n");
    /* A missing file: check looks and creates nothing. */
    snprintf(path, sizeof path, "%s/missing.db", dir);
    snprintf(args, sizeof args, "--db '%s' check", path);
    expect_exit(args, 1, "does not exist");
    assert_false(test_file_exists(path));
}

static void save_or_fail(ClNet *c, int i)
{
    Attack a = thrust;
    snprintf(a.name, sizeof a.name, "kept %d", i);
    Err e;
    if (cl_attack_save(c, 0, 1, &a, NULL, NULL, &e))
        fail_msg("save %d: %s", i, e.msg);
}

static void connect_as(const Harness *h, const char *name)
{
    Err e;
    if (cl_connect(&net, h->server, "test_server_files", 0, &e) || cl_account(&net, name, NULL, &e))
        fail_msg("%s: %s", name, e.msg);
}

static void test_modes_and_checkpoint(void **state)
{
    (void)state;
    harness_private_config("modes");
    char db[512], side[600];
    Harness *h = &server;
    mode_t old = umask(0); /* the child inherits it: the worst case */
    int started = harness_start(h, harness_db_path(db, sizeof db, "modes.db"), NULL);
    umask(old);
    assert_int_equal(started, 0);
    Err e;
    if (cl_connect(&net, h->server, "test_server_files", 0, &e) ||
        cl_account(&net, "private person", NULL, &e))
        fail_msg("%s", e.msg);
    for (int i = 0; i < 20; i++)
        save_or_fail(&net, i);
    assert_int_equal(test_file_mode(db), 0600);
    snprintf(side, sizeof side, "%s-wal", db);
    assert_int_equal(test_file_mode(side), 0600);
    snprintf(side, sizeof side, "%s-shm", db);
    assert_int_equal(test_file_mode(side), 0600);
    cl_close(&net);
    assert_int_equal(harness_stop(h), 0);
    /* At rest: one file, which alone holds everything. */
    assert_false(test_file_exists(side));
    snprintf(side, sizeof side, "%s-wal", db);
    assert_false(test_file_exists(side));
    assert_true(harness_log_has(h, "checkpointed: it is one self-contained file"));
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "cp '%s' '%s.copy' && sqlite3 '%s.copy' 'SELECT count(*) FROM attacks'", db, db, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "20\n");
}

/* 250 attacks of player 1 written straight into the -wal as one commit, left
 * there (no checkpoint at close), as a server killed after a batch leaves
 * them. */
static void write_batch_into_wal(const char *db)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(db, &s), SQLITE_OK);
    assert_int_equal(sqlite3_db_config(s, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, NULL), SQLITE_OK);
    char *msg = NULL;
    /* First without free pages (a new file's migrations leave some, where a
     * checkpoint could put the batch without growing the file). */
    if (sqlite3_exec(s, "VACUUM; PRAGMA journal_mode = WAL; BEGIN", NULL, NULL, &msg) != SQLITE_OK)
        fail_msg("%s", msg);
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_prepare_v2(s,
                                        "INSERT INTO attacks (owner, name, shared, interp, poses) "
                                        "VALUES (1, ?1, 1, 0, ?2)",
                                        -1, &st, NULL),
                     SQLITE_OK);
    uint8_t poses[PROTO_POSE_BYTES];
    proto_pose_pack(&thrust.start, &thrust.end, poses);
    for (int i = 0; i < 250; i++) {
        char name[32];
        snprintf(name, sizeof name, "batch %d", i);
        sqlite3_reset(st);
        sqlite3_bind_text(st, 1, name, -1, SQLITE_TRANSIENT);
        sqlite3_bind_blob(st, 2, poses, sizeof poses, SQLITE_STATIC);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
    if (sqlite3_exec(s, "COMMIT", NULL, NULL, &msg) != SQLITE_OK)
        fail_msg("%s", msg);
    sqlite3_close(s);
}

static long size_of(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : 0;
}

static void test_full_disk(void **state)
{
    (void)state;
    harness_private_config("full");
    char db[512], wal[600];
    Harness *h = &server;
    assert_int_equal(harness_start(h, harness_db_path(db, sizeof db, "full.db"), NULL), 0);
    connect_as(h, "filler");
    cl_close(&net);
    assert_int_equal(harness_stop(h), 0);
    write_batch_into_wal(db);
    snprintf(wal, sizeof wal, "%s-wal", db);
    long grown = size_of(wal) > size_of(db) ? size_of(wal) : size_of(db);
    assert_true(size_of(wal) > 0);
    /* Now no file of the server's may pass that size by more than 16 KiB:
     * the -wal has room for a commit or two, and the checkpoint cannot grow
     * the file by the batch's pages. The log is a file of the server's too,
     * so its lines are kept few. */
    h->file_limit = grown + 16 * 1024;
    static const char *const quiet[] = {"--limit", "log_per_s=1", "--limit", "log_global_per_s=1",
                                        NULL};
    assert_int_equal(harness_restart(h, quiet), 0);
    connect_as(h, "filler");
    Err e;
    int acked = 0, refused = 0;
    for (int i = 0; i < 200 && !refused; i++) {
        Attack a = thrust;
        snprintf(a.name, sizeof a.name, "after %d", i);
        if (cl_attack_save(&net, 0, 1, &a, NULL, NULL, &e) == 0) {
            acked++;
            continue;
        }
        refused = 1;
        assert_int_equal(net.last_code, PROTO_E_STORAGE);
        /* What failed, not where the file is. */
        assert_null(strstr(e.msg, db));
        assert_null(strstr(e.msg, FIGHT_TEST_TMP));
        assert_non_null(strstr(e.msg, "not saved"));
        printf("a full disk, as the client hears of it: %s\n", e.msg);
    }
    cl_close(&net);
    assert_true(refused);
    assert_int_equal(harness_stop(h), 0);
    /* The checkpoint could not grow the file: said, with the path, in the log. */
    assert_true(harness_log_has(h, "the write-ahead log could not be folded into the file"));
    snprintf(wal, sizeof wal, "%s-wal, which the next open replays", db);
    assert_true(harness_log_has(h, wal));
    /* With room again nothing acknowledged is missing. */
    h->file_limit = 0;
    assert_int_equal(harness_restart(h, NULL), 0);
    assert_int_equal(harness_stop(h), 0);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "sqlite3 '%s' 'SELECT count(*) FROM attacks'", db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_int_equal(atoi(out), 250 + acked);
    snprintf(cmd, sizeof cmd, "--db '%s' check", db);
    if (fightd(cmd) != 0)
        fail_msg("check after the full disk: %s%s", out, err);
}

/* Two players whose names look alike in a file (here: made so by hand, and
 * keys from another ICU to be made again; a schema-4 file is refused the
 * same way, test_db): fightd does not start, and says which two, escaped,
 * and how to rename one. Renamed, it starts and makes the keys again. */
static void test_lookalike_players_stop_the_server(void **state)
{
    (void)state;
    harness_private_config("lookalike");
    char db[512], sql[1024];
    Harness *h = &server;
    assert_int_equal(harness_start(h, harness_db_path(db, sizeof db, "lookalike.db"), NULL), 0);
    connect_as(h, "bob");
    cl_close(&net);
    assert_int_equal(harness_stop(h), 0);
    snprintf(sql, sizeof sql,
             "sqlite3 '%s' \"INSERT INTO players (name, created_at, name_key, shape_key)"
             " VALUES ('B' || char(1054) || 'B', 0, 'x', 'y');"
             " UPDATE meta SET value = 'ICU 0.0, Unicode 0.0'\"",
             db);
    assert_int_equal(test_run(sql, NULL, out, sizeof out, err, sizeof err), 0);
    assert_int_not_equal(harness_start(h, db, NULL), 0);
    assert_true(harness_log_has(h, "have names that look alike"));
    /* Escaped: the Cyrillic capital O (U+041E) reads as what it is. */
    assert_true(harness_log_has(h, "the players \"bob\" (id 1) and \"B\\u{041E}B\" (id 2)"));
    assert_true(harness_log_has(h, "UPDATE players SET name = 'a new name' WHERE id = 2"));
    snprintf(sql, sizeof sql, "sqlite3 '%s' \"UPDATE players SET name = 'robert' WHERE id = 2\"",
             db);
    assert_int_equal(test_run(sql, NULL, out, sizeof out, err, sizeof err), 0);
    assert_int_equal(harness_start(h, db, NULL), 0);
    assert_true(harness_log_has(h, "player name keys made again with ICU"));
    assert_int_equal(harness_stop(h), 0);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "--db '%s' check", db);
    if (fightd(cmd) != 0)
        fail_msg("check after the keys were made again: %s%s", out, err);
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    test_load_stock(&rig, "thrust.json", &thrust);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_command_line, teardown),
        cmocka_unit_test_teardown(test_wrong_files, teardown),
        cmocka_unit_test_teardown(test_modes_and_checkpoint, teardown),
        cmocka_unit_test_teardown(test_full_disk, teardown),
        cmocka_unit_test_teardown(test_lookalike_players_stop_the_server, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
