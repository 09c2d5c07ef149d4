/* test_db: the SQLite store on real files: players and their keys, CRUD,
 * ownership and privacy, limits, group commit, remembered writes, the
 * migrations from schemas 1 and 2, and hostile files (not a database, corrupt
 * pages, corrupt rows, read-only, a full disk, empty and foreign SQLite files,
 * a directory), the files' modes, and the checkpoint at rest. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "server/db/db.h"
#include "base/mem.h"
#include "sim/replay.h"
#include "io/stock.h"
#include "server/db/db_name.h"

#include <signal.h>
#include <sodium.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static Rig rig;
static Attack stock[4];
static const char *const stock_files[4] = {"overhead_cleave.json", "horizontal_slash.json",
                                           "thrust.json", "rising_cut.json"};

static void load_stock(void)
{
    for (int i = 0; i < 4; i++)
        test_load_stock(&rig, stock_files[i], &stock[i]);
}

/* A fresh file path (old files and their -wal/-shm removed). */
static const char *fresh(char *buf, size_t size, const char *name)
{
    test_tmp_path(buf, size, name);
    char side[600];
    remove(buf);
    snprintf(side, sizeof side, "%s-wal", buf);
    remove(side);
    snprintf(side, sizeof side, "%s-shm", buf);
    remove(side);
    return buf;
}

static Db *open_or_fail(const char *path, const DbOptions *opt)
{
    Db *db = NULL;
    Err e;
    if (db_open(&db, path, opt, &e))
        fail_msg("db_open %s: %s", path, e.msg);
    return db;
}

/* Registers name with a random public key (the store checks no signature:
 * that is the server's part), returned in key. */
static int64_t player_or_fail(Db *db, const char *name, uint8_t key[PROTO_KEY_BYTES])
{
    assert_true(sodium_init() >= 0);
    randombytes_buf(key, PROTO_KEY_BYTES);
    int64_t id = 0;
    int created = 0;
    Err e;
    if (db_player_register(db, name, key, &id, &created, &e))
        fail_msg("register %s: %s", name, e.msg);
    assert_true(id > 0);
    assert_true(created);
    return id;
}

/* Stock attack i % 4 under a name of its own ("Thrust 7"): a player's
 * attacks have names of their own. */
static Attack numbered(int i)
{
    Attack a = stock[i % 4];
    char name[ATTACK_NAME_MAX + 1];
    snprintf(name, sizeof name, "%s %d", stock[i % 4].name, i);
    memcpy(a.name, name, sizeof a.name);
    return a;
}

static int64_t put_or_fail(Db *db, int64_t owner, const Attack *a)
{
    int64_t id = 0;
    Err e;
    if (db_attack_put(db, owner, 1, a, &id, &e))
        fail_msg("put: %s", e.msg);
    return id;
}

/* The names of the players table's columns, comma-separated, in order. */
static void player_columns(const char *path, char *out, size_t size)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_prepare_v2(s, "PRAGMA table_info(players)", -1, &st, NULL), SQLITE_OK);
    out[0] = '\0';
    while (sqlite3_step(st) == SQLITE_ROW)
        snprintf(out + strlen(out), size - strlen(out), "%s%s", out[0] ? "," : "",
                 (const char *)sqlite3_column_text(st, 1));
    sqlite3_finalize(st);
    sqlite3_close(s);
}

static void test_players(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "players.db"), NULL);
    assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
    uint8_t k1[PROTO_KEY_BYTES], k2[PROTO_KEY_BYTES], got[PROTO_KEY_BYTES], other[PROTO_KEY_BYTES];
    int64_t alice = player_or_fail(db, "alice", k1);
    int64_t bob = player_or_fail(db, "x');DROP TABLE players--", k2);
    assert_true(alice != bob);
    assert_memory_not_equal(k1, k2, sizeof k1);
    Err e;
    int64_t id = 0;
    int created = 1;
    /* The same key again is the same player (a lost reply repaired), not an error. */
    assert_int_equal(db_player_register(db, "alice", k1, &id, &created, &e), 0);
    assert_int_equal(id, alice);
    assert_false(created);
    /* Another key is refused, and changes nothing. */
    memcpy(other, k1, sizeof other);
    other[31] ^= 1;
    assert_int_equal(db_player_register(db, "alice", other, &id, &created, &e), ERR_STATE);
    assert_string_equal(e.msg, "the player name \"alice\" is taken by another key");
    assert_false(created);
    assert_int_equal(db_player_register(db, "", other, &id, &created, &e), ERR_INVALID);
    assert_int_equal(db_player_register(db, " alice", other, &id, &created, &e), ERR_INVALID);
    assert_int_equal(db_player_register(db,
                                        "\xE2\x80\xAE"
                                        "ecila",
                                        other, &id, &created, &e),
                     ERR_INVALID);
    assert_non_null(strstr(e.msg, "bidirectional"));
    assert_int_equal(
        db_player_register(db, "a-name-that-is-much-too-long", other, &id, &created, &e),
        ERR_LIMIT);
    /* Keys come back as registered. */
    assert_int_equal(db_player_key(db, "alice", got, &id, &e), 0);
    assert_int_equal(id, alice);
    assert_memory_equal(got, k1, sizeof got);
    assert_int_equal(db_player_key(db, "x');DROP TABLE players--", got, &id, &e), 0);
    assert_int_equal(id, bob);
    assert_memory_equal(got, k2, sizeof got);
    assert_int_equal(db_player_key(db, "nobody", got, &id, &e), ERR_NOTFOUND);
    assert_string_equal(e.msg, "there is no player \"nobody\" on this server");
    /* A name that looks like a player's is that player's, whatever the key
     * (alice's own too); the message quotes both so that they read apart. */
    assert_int_equal(db_player_register(db, "Alice", other, &id, &created, &e), ERR_STATE);
    assert_string_equal(e.msg, "the player name \"Alice\" looks like \"alice\", a player's name "
                               "already");
    assert_int_equal(db_player_register(db, "ALICE", k1, &id, &created, &e), ERR_STATE);
    assert_int_equal(db_player_register(db, "a1ice", other, &id, &created, &e), ERR_STATE);
    assert_false(created);
    /* Invisible characters and mixed scripts break the name rules. */
    assert_int_equal(db_player_register(db,
                                        "alice\xE2\x80\x8B", other, &id, &created, &e),
                     ERR_INVALID);
    assert_non_null(strstr(e.msg, "U+200B ZERO WIDTH SPACE"));
    assert_int_equal(db_player_register(db, "\xD0\xB0lice", other, &id, &created, &e),
                     ERR_INVALID);
    assert_non_null(strstr(e.msg, "mixes scripts"));
    assert_int_equal(db_player_name_check(db, "alice", &e), 0);
    assert_int_equal(db_player_key(db, "Alice", got, &id, &e), ERR_NOTFOUND);
    db_close(db);

    /* Nothing secret is kept: a name, a public key and a date. */
    char cols[256];
    player_columns(path, cols, sizeof cols);
    assert_string_equal(cols, "id,name,created_at,public_key,name_key,shape_key");
}

static void test_attack_crud_and_ownership(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "crud.db"), NULL);
    uint8_t tok[PROTO_KEY_BYTES];
    int64_t alice = player_or_fail(db, "alice", tok), bob = player_or_fail(db, "bob", tok);
    int64_t a1 = put_or_fail(db, alice, &stock[0]);
    int64_t a2 = put_or_fail(db, alice, &stock[1]);
    int64_t private_id = 0;
    Err e;
    assert_int_equal(db_attack_put(db, alice, 0, &stock[2], &private_id, &e), 0);
    int64_t b1 = put_or_fail(db, bob, &stock[3]);

    DbAttack got;
    assert_int_equal(db_attack_get(db, a1, &got, &e), 0);
    assert_string_equal(got.attack.name, stock[0].name);
    assert_string_equal(got.owner, "alice");
    assert_int_equal(got.owner_id, alice);
    assert_memory_equal(&got.attack.start, &stock[0].start, sizeof got.attack.start);
    assert_memory_equal(&got.attack.end, &stock[0].end, sizeof got.attack.end);
    assert_int_equal(got.attack.interp, stock[0].interp);

    /* Update by the owner. */
    Attack renamed = stock[0];
    snprintf(renamed.name, sizeof renamed.name, "Cleave v2");
    renamed.end.deg[ARM_HAND].x = -70.0f;
    int64_t id = a1;
    assert_int_equal(db_attack_put(db, alice, 1, &renamed, &id, &e), 0);
    assert_int_equal(id, a1);
    assert_int_equal(db_attack_get(db, a1, &got, &e), 0);
    assert_string_equal(got.attack.name, "Cleave v2");
    assert_float_near(got.attack.end.deg[ARM_HAND].x, -70.0f, 0.0);

    /* Others may not update or delete it; nothing changes. */
    id = a1;
    assert_int_equal(db_attack_put(db, bob, 1, &stock[3], &id, &e), ERR_DENIED);
    assert_int_equal(db_attack_delete(db, bob, a1, &e), ERR_DENIED);
    assert_int_equal(db_attack_get(db, a1, &got, &e), 0);
    assert_string_equal(got.attack.name, "Cleave v2");
    id = 9999;
    assert_int_equal(db_attack_put(db, alice, 1, &stock[0], &id, &e), ERR_NOTFOUND);
    assert_int_equal(db_attack_delete(db, alice, 9999, &e), ERR_NOTFOUND);
    assert_int_equal(db_attack_get(db, 9999, &got, &e), ERR_NOTFOUND);

    /* A bad attack is refused by the store as well. */
    Attack bad = stock[0];
    bad.start.deg[ARM_LOWER].x = -10.0f; /* the elbow does not bend backwards */
    id = 0;
    assert_int_equal(db_attack_put(db, alice, 1, &bad, &id, &e), ERR_RANGE);

    /* Lists: mine holds private ones, shared holds only others' shared ones. */
    DbAttackPage page;
    assert_int_equal(db_attack_list(db, alice, PROTO_LIST_MINE, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 3);
    assert_int_equal(page.next_after, 0);
    assert_int_equal(page.attack[0].id, a1);
    assert_int_equal(page.attack[2].id, private_id);
    assert_int_equal(page.attack[2].shared, 0);
    assert_int_equal(db_attack_list(db, bob, PROTO_LIST_SHARED, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 2); /* a1, a2; not the private one, not bob's own */
    assert_int_equal(page.attack[1].id, a2);
    assert_string_equal(page.attack[1].owner, "alice");
    assert_int_equal(db_attack_list(db, alice, PROTO_LIST_SHARED, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 1);
    assert_int_equal(page.attack[0].id, b1);
    /* Paging. */
    assert_int_equal(db_attack_list(db, alice, PROTO_LIST_MINE, 0, 2, &page, &e), 0);
    assert_int_equal(page.count, 2);
    assert_int_equal(page.next_after, a2);
    assert_int_equal(
        db_attack_list(db, alice, PROTO_LIST_MINE, (int64_t)page.next_after, 2, &page, &e), 0);
    assert_int_equal(page.count, 1);
    assert_int_equal(page.next_after, 0);
    assert_int_equal(db_attack_list(db, alice, PROTO_LIST_MINE, 0, 0, &page, &e), ERR_LIMIT);

    /* Loadouts: own attacks only, in order, cleaned up on delete. */
    int64_t chain[3] = {a2, a1, a2}, back[PROTO_LOADOUT_MAX];
    int n = 0;
    assert_int_equal(db_loadout_set(db, alice, chain, 3, &e), 0);
    assert_int_equal(db_loadout_get(db, alice, back, &n, &e), 0);
    assert_int_equal(n, 3);
    assert_memory_equal(back, chain, sizeof chain);
    int64_t theirs[2] = {a1, b1};
    assert_int_equal(db_loadout_set(db, alice, theirs, 2, &e), ERR_DENIED);
    assert_non_null(strstr(e.msg, "slot 2"));
    int64_t five[5] = {a1, a1, a1, a1, a1};
    assert_int_equal(db_loadout_set(db, alice, five, 5, &e), ERR_LIMIT);
    assert_int_equal(db_loadout_get(db, alice, back, &n, &e), 0);
    assert_int_equal(n, 3); /* unchanged by the refused sets */
    assert_int_equal(db_attack_delete(db, alice, a1, &e), 0);
    assert_int_equal(db_attack_get(db, a1, &got, &e), ERR_NOTFOUND);
    assert_int_equal(db_loadout_get(db, alice, back, &n, &e), 0);
    assert_int_equal(n, 2);
    assert_int_equal(back[0], a2);
    assert_int_equal(back[1], a2);
    db_close(db);

    /* Everything is still there after closing. */
    db = open_or_fail(path, NULL);
    assert_int_equal(db_attack_get(db, a2, &got, &e), 0);
    assert_int_equal(db_attack_get(db, b1, &got, &e), 0);
    assert_string_equal(got.owner, "bob");
    DbOptions ro = {1, 0};
    Db *check = open_or_fail(path, &ro);
    assert_int_equal(db_check(check, NULL, NULL, &e), 0);
    db_close(check);
    db_close(db);
}

static void test_limit_and_group_commit(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "limit.db"), NULL);
    uint8_t tok[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "hoarder", tok);
    Err e;
    assert_int_equal(db_begin(db, &e), 0);
    assert_true(db_in_transaction(db));
    for (int i = 0; i < DB_MAX_ATTACKS_PER_PLAYER; i++) {
        Attack a = numbered(i);
        put_or_fail(db, p, &a);
    }
    int64_t id = 0;
    Attack one_more = numbered(DB_MAX_ATTACKS_PER_PLAYER);
    assert_int_equal(db_attack_put(db, p, 1, &one_more, &id, &e), ERR_LIMIT);
    assert_int_equal(db_commit(db, &e), 0); /* the refused one did not spoil the batch */
    assert_false(db_in_transaction(db));
    DbAttackPage page;
    int total = 0;
    int64_t after = 0;
    do {
        assert_int_equal(db_attack_list(db, p, PROTO_LIST_MINE, after, PROTO_LIST_MAX, &page, &e),
                         0);
        total += page.count;
        after = (int64_t)page.next_after;
    } while (after);
    assert_int_equal(total, DB_MAX_ATTACKS_PER_PLAYER);

    /* A rolled back batch leaves nothing behind. */
    int64_t q = player_or_fail(db, "undecided", tok);
    assert_int_equal(db_begin(db, &e), 0);
    int64_t gone = put_or_fail(db, q, &stock[1]);
    db_rollback(db);
    DbAttack got;
    assert_int_equal(db_attack_get(db, gone, &got, &e), ERR_NOTFOUND);
    db_close(db);
}

/* ---- migration ---- */

/* Schema 1 as the first fightd wrote it: kept here on its own, not shared with
 * db.c, so a change there cannot quietly change what is being migrated. */
static const char schema_v1[] =
    "CREATE TABLE players (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE,"
    " token_salt BLOB NOT NULL, token_hash BLOB NOT NULL);"
    "CREATE TABLE attacks (id INTEGER PRIMARY KEY,"
    " owner INTEGER NOT NULL REFERENCES players(id), name TEXT NOT NULL, json TEXT NOT NULL);"
    "CREATE TABLE loadouts (player INTEGER NOT NULL REFERENCES players(id),"
    " slot INTEGER NOT NULL, attack INTEGER NOT NULL REFERENCES attacks(id),"
    " PRIMARY KEY (player, slot));"
    "PRAGMA user_version = 1;";

static void raw_exec(sqlite3 *s, const char *sql)
{
    char *msg = NULL;
    if (sqlite3_exec(s, sql, NULL, NULL, &msg) != SQLITE_OK)
        fail_msg("%s: %s", sql, msg);
}

/* Schemas 1 and 2 kept a login token's salted BLAKE2b hash per player. */
#define OLD_TOKEN_BYTES 32
#define OLD_SALT_BYTES 16
#define OLD_HASH_BYTES 32

/* A random token's salt and hash, as fightd of schemas 1 and 2 kept them. */
static void old_token_record(uint8_t salt[OLD_SALT_BYTES], uint8_t hash[OLD_HASH_BYTES])
{
    uint8_t token[OLD_TOKEN_BYTES];
    assert_true(sodium_init() >= 0);
    randombytes_buf(token, sizeof token);
    randombytes_buf(salt, OLD_SALT_BYTES);
    crypto_generichash(hash, OLD_HASH_BYTES, token, sizeof token, salt, OLD_SALT_BYTES);
}

/* Writes a version-1 file with one player, the four stock attacks as JSON,
 * and a loadout; bad_json adds an attack that does not parse. */
static void write_v1(const char *path, int bad_json)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    raw_exec(s, schema_v1);
    uint8_t salt[OLD_SALT_BYTES], hash[OLD_HASH_BYTES];
    old_token_record(salt, hash);
    sqlite3_stmt *st = NULL;
    assert_int_equal(
        sqlite3_prepare_v2(s, "INSERT INTO players VALUES (1, 'veteran', ?1, ?2)", -1, &st, NULL),
        SQLITE_OK);
    sqlite3_bind_blob(st, 1, salt, sizeof salt, SQLITE_STATIC);
    sqlite3_bind_blob(st, 2, hash, sizeof hash, SQLITE_STATIC);
    assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
    assert_int_equal(
        sqlite3_prepare_v2(s, "INSERT INTO attacks VALUES (?1, 1, ?2, ?3)", -1, &st, NULL),
        SQLITE_OK);
    for (int i = 0; i < 4 + (bad_json ? 1 : 0); i++) {
        char *json = i < 4 ? attack_to_json(&stock[i]) : mem_strdup("{\"format\": \"nope\"}");
        assert_non_null(json);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, 10 + i);
        sqlite3_bind_text(st, 2, i < 4 ? stock[i].name : "broken", -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 3, json, -1, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
        mem_free(json);
    }
    sqlite3_finalize(st);
    raw_exec(s, "INSERT INTO loadouts VALUES (1, 0, 12), (1, 1, 10)");
    sqlite3_close(s);
}

static void test_migration_from_v1(void **state)
{
    (void)state;
    char path[512];
    write_v1(fresh(path, sizeof path, "v1.db"), 0);

    /* check on the old file: sound, and says it will be migrated. */
    DbOptions ro = {1, 0};
    Db *db = open_or_fail(path, &ro);
    assert_int_equal(db_schema_version(db), 1);
    Err e;
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);

    db = open_or_fail(path, NULL);
    assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
    /* A player from before keys keeps its id and name, and cannot log in. */
    int64_t id = 0;
    uint8_t key[PROTO_KEY_BYTES];
    assert_int_equal(db_player_key(db, "veteran", key, &id, &e), ERR_DENIED);
    assert_int_equal(id, 1);
    for (int i = 0; i < 4; i++) {
        DbAttack got;
        if (db_attack_get(db, 10 + i, &got, &e))
            fail_msg("attack %d after migration: %s", 10 + i, e.msg);
        assert_string_equal(got.attack.name, stock[i].name);
        assert_int_equal(got.attack.interp, stock[i].interp);
        assert_memory_equal(&got.attack.start, &stock[i].start, sizeof got.attack.start);
        assert_memory_equal(&got.attack.end, &stock[i].end, sizeof got.attack.end);
        assert_int_equal(got.shared, 1);
    }
    int64_t chain[PROTO_LOADOUT_MAX];
    int n = 0;
    assert_int_equal(db_loadout_get(db, 1, chain, &n, &e), 0);
    assert_int_equal(n, 2);
    assert_int_equal(chain[0], 12);
    assert_int_equal(chain[1], 10);
    /* The new schema works: cascading delete from loadouts, new saves. */
    assert_int_equal(db_attack_delete(db, 1, 12, &e), 0);
    assert_int_equal(db_loadout_get(db, 1, chain, &n, &e), 0);
    assert_int_equal(n, 1);
    put_or_fail(db, 1, &stock[2]); /* its name is free again */
    db_close(db);
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}

static void test_failed_migration_changes_nothing(void **state)
{
    (void)state;
    char path[512];
    write_v1(fresh(path, sizeof path, "v1bad.db"), 1);
    Db *db = NULL;
    Err e;
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_INVALID);
    assert_null(db);
    assert_non_null(strstr(e.msg, "attack 14"));
    assert_non_null(strstr(e.msg, "migration"));
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_schema_version(db), 1); /* still the old file, untouched */
    db_close(db);
}

static void test_newer_schema_is_refused(void **state)
{
    (void)state;
    char path[512];
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(fresh(path, sizeof path, "future.db"), &s), SQLITE_OK);
    raw_exec(s, "PRAGMA user_version = 99");
    sqlite3_close(s);
    Db *db = NULL;
    Err e;
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_VERSION);
    assert_non_null(strstr(e.msg, "99"));
}

/* Schema 2 exactly as fightd wrote it (`sqlite3 FILE .schema` of a version-2
 * file), kept here so that a change in db.c cannot change what is migrated. */
static const char schema_v2[] =
    "CREATE TABLE players (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, token_salt BLOB NOT "
    "NULL, token_hash BLOB NOT NULL, created_at INTEGER NOT NULL DEFAULT 0);"
    "CREATE TABLE attacks (id INTEGER PRIMARY KEY, owner INTEGER NOT NULL REFERENCES players(id) "
    "ON DELETE CASCADE, name TEXT NOT NULL, shared INTEGER NOT NULL DEFAULT 1 CHECK (shared IN "
    "(0, 1)), interp INTEGER NOT NULL CHECK (interp IN (0, 1)), poses BLOB NOT NULL CHECK "
    "(length(poses) = 72), updated_at INTEGER NOT NULL DEFAULT 0);"
    "CREATE TABLE loadouts (player INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE, "
    "slot INTEGER NOT NULL CHECK (slot BETWEEN 0 AND 3), attack INTEGER NOT NULL REFERENCES "
    "attacks(id) ON DELETE CASCADE, PRIMARY KEY (player, slot));"
    "CREATE INDEX attacks_by_owner ON attacks (owner, id);"
    "CREATE INDEX attacks_by_shared ON attacks (shared, id);"
    "CREATE TABLE matches (id INTEGER PRIMARY KEY, player_a INTEGER REFERENCES players(id) ON "
    "DELETE SET NULL, player_b INTEGER REFERENCES players(id) ON DELETE SET NULL, winner INTEGER "
    "CHECK (winner IN (0, 1, 2)), started_at INTEGER NOT NULL, ended_at INTEGER NOT NULL, "
    "sim_version INTEGER NOT NULL, replay BLOB NOT NULL, final_hash INTEGER NOT NULL);"
    "CREATE INDEX matches_by_player_a ON matches (player_a);"
    "CREATE INDEX matches_by_player_b ON matches (player_b);"
    "PRAGMA user_version = 2;";

/* A version-2 file: players 1 "veteran" and 2 "old friend" with token
 * records, veteran's attacks 10 (shared) and 11 (private) and old friend's 12,
 * veteran's loadout 11, 10. The salts are returned to look for afterwards. */
static void write_v2(const char *path, uint8_t salts[2][OLD_SALT_BYTES])
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    raw_exec(s, schema_v2);
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_prepare_v2(s,
                                        "INSERT INTO players VALUES (?1, ?2, ?3, ?4, 1700000000)",
                                        -1, &st, NULL),
                     SQLITE_OK);
    static const char *const names[2] = {"veteran", "old friend"};
    for (int i = 0; i < 2; i++) {
        uint8_t hash[OLD_HASH_BYTES];
        old_token_record(salts[i], hash);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, i + 1);
        sqlite3_bind_text(st, 2, names[i], -1, SQLITE_STATIC);
        sqlite3_bind_blob(st, 3, salts[i], OLD_SALT_BYTES, SQLITE_STATIC);
        sqlite3_bind_blob(st, 4, hash, OLD_HASH_BYTES, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
    assert_int_equal(
        sqlite3_prepare_v2(s, "INSERT INTO attacks VALUES (?1, ?2, ?3, ?4, ?5, ?6, 1700000000)", -1,
                           &st, NULL),
        SQLITE_OK);
    static const int owner[3] = {1, 1, 2}, shared[3] = {1, 0, 1};
    for (int i = 0; i < 3; i++) {
        uint8_t poses[PROTO_POSE_BYTES];
        proto_pose_pack(&stock[i].start, &stock[i].end, poses);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, 10 + i);
        sqlite3_bind_int(st, 2, owner[i]);
        sqlite3_bind_text(st, 3, stock[i].name, -1, SQLITE_STATIC);
        sqlite3_bind_int(st, 4, shared[i]);
        sqlite3_bind_int(st, 5, (int)stock[i].interp);
        sqlite3_bind_blob(st, 6, poses, sizeof poses, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
    raw_exec(s, "INSERT INTO loadouts VALUES (1, 0, 11), (1, 1, 10)");
    /* No fightd wrote a match into schema 2's table; one made by hand shows
     * what the migration keeps of it. */
    raw_exec(s, "INSERT INTO matches VALUES (5, 1, 2, 2, 1700000000, 1700000100, 2, "
                "X'4652504C', 12345)");
    sqlite3_close(s);
}

/* Players from before keys keep their names, attacks and loadouts; their
 * token records are gone, nobody can log in as them or take their names, and
 * new players register beside them. */
static void test_migration_from_v2(void **state)
{
    (void)state;
    char path[512];
    uint8_t salts[2][OLD_SALT_BYTES];
    write_v2(fresh(path, sizeof path, "v2.db"), salts);
    DbOptions ro = {1, 0};
    Db *db = open_or_fail(path, &ro);
    assert_int_equal(db_schema_version(db), 2);
    Err e;
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);

    db = open_or_fail(path, NULL);
    assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
    DbMatch old;
    assert_int_equal(db_match_get(db, 5, &old, &e), 0);
    assert_string_equal(old.name[0], "veteran");
    assert_string_equal(old.name[1], "old friend");
    assert_int_equal(old.result.winner, 1); /* schema 2's winner 2 */
    assert_int_equal(old.live, 0);
    assert_true(old.final_hash == 12345);
    assert_int_equal(old.replay_bytes, 4);
    int64_t next = 0;
    assert_int_equal(db_match_next_id(db, &next, &e), 0);
    assert_int_equal(next, 6);
    uint8_t key[PROTO_KEY_BYTES];
    int64_t id = 0;
    int created = 0;
    assert_int_equal(db_player_key(db, "veteran", key, &id, &e), ERR_DENIED);
    assert_int_equal(id, 1);
    assert_non_null(strstr(e.msg, "before keys"));
    assert_int_equal(db_player_key(db, "old friend", key, &id, &e), ERR_DENIED);
    memset(key, 7, sizeof key);
    assert_int_equal(db_player_register(db, "veteran", key, &id, &created, &e), ERR_STATE);
    assert_non_null(strstr(e.msg, "before keys"));
    static const int owner[3] = {1, 1, 2}, shared[3] = {1, 0, 1};
    for (int i = 0; i < 3; i++) {
        DbAttack got;
        if (db_attack_get(db, 10 + i, &got, &e))
            fail_msg("attack %d after migration: %s", 10 + i, e.msg);
        assert_string_equal(got.attack.name, stock[i].name);
        assert_int_equal(got.owner_id, owner[i]);
        assert_int_equal(got.shared, shared[i]);
        assert_memory_equal(&got.attack.end, &stock[i].end, sizeof got.attack.end);
    }
    int64_t chain[PROTO_LOADOUT_MAX];
    int n = 0;
    assert_int_equal(db_loadout_get(db, 1, chain, &n, &e), 0);
    assert_int_equal(n, 2);
    assert_int_equal(chain[0], 11);
    assert_int_equal(chain[1], 10);
    /* A newcomer sees the veteran's shared attacks, not the private one. */
    int64_t newcomer = player_or_fail(db, "newcomer", key);
    assert_true(newcomer > 2);
    static DbAttackPage page;
    assert_int_equal(db_attack_list(db, newcomer, PROTO_LIST_SHARED, 0, PROTO_LIST_MAX, &page, &e),
                     0);
    assert_int_equal(page.count, 2);
    assert_int_equal(page.attack[0].id, 10);
    assert_int_equal(page.attack[1].id, 12);
    put_or_fail(db, newcomer, &stock[3]);
    db_close(db);

    char cols[256];
    player_columns(path, cols, sizeof cols);
    assert_string_equal(cols, "id,name,created_at,public_key,name_key,shape_key");
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}


/* ---- schema 4 to 6: match privacy, name keys ---- */

/* Schema 4 exactly as fightd wrote it (`sqlite3 FILE .schema` of a version-4
 * file, sqlite_sequence aside: AUTOINCREMENT makes it). */
static const char schema_v4[] =
    "CREATE TABLE players (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, created_at INTEGER "
    "NOT NULL DEFAULT 0, public_key BLOB CHECK (public_key IS NULL OR length(public_key) = 32));"
    "CREATE TABLE IF NOT EXISTS \"loadouts\" (player INTEGER NOT NULL REFERENCES players(id) ON "
    "DELETE CASCADE, slot INTEGER NOT NULL CHECK (slot BETWEEN 0 AND 3), attack INTEGER NOT NULL "
    "REFERENCES attacks(id) ON DELETE CASCADE, PRIMARY KEY (player, slot));"
    "CREATE TABLE IF NOT EXISTS \"attacks\" (id INTEGER PRIMARY KEY AUTOINCREMENT, owner INTEGER "
    "NOT NULL REFERENCES players(id) ON DELETE CASCADE, name TEXT NOT NULL, shared INTEGER NOT "
    "NULL DEFAULT 1 CHECK (shared IN (0, 1)), interp INTEGER NOT NULL CHECK (interp IN (0, 1)), "
    "poses BLOB NOT NULL CHECK (length(poses) = 72), updated_at INTEGER NOT NULL DEFAULT 0);"
    "CREATE INDEX attacks_by_owner ON attacks (owner, id);"
    "CREATE INDEX attacks_by_shared ON attacks (shared, id);"
    "CREATE TABLE writes (player INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE, "
    "write_id INTEGER NOT NULL CHECK (write_id > 0), request_hash BLOB NOT NULL CHECK "
    "(length(request_hash) = 16), reply BLOB NOT NULL, PRIMARY KEY (player, write_id));"
    "CREATE TABLE IF NOT EXISTS \"matches\" (id INTEGER PRIMARY KEY AUTOINCREMENT, player_a "
    "INTEGER REFERENCES players(id) ON DELETE SET NULL, player_b INTEGER REFERENCES players(id) "
    "ON DELETE SET NULL, name_a TEXT NOT NULL, name_b TEXT NOT NULL, live INTEGER NOT NULL "
    "DEFAULT 0 CHECK (live IN (0, 1)), winner INTEGER NOT NULL DEFAULT -1 CHECK (winner BETWEEN "
    "-1 AND 1), outcome INTEGER NOT NULL DEFAULT 2 CHECK (outcome BETWEEN 0 AND 2), reason "
    "INTEGER NOT NULL DEFAULT 3 CHECK (reason BETWEEN 0 AND 3), rounds_a INTEGER NOT NULL "
    "DEFAULT 0 CHECK (rounds_a BETWEEN 0 AND 5), rounds_b INTEGER NOT NULL DEFAULT 0 CHECK "
    "(rounds_b BETWEEN 0 AND 5), started_at INTEGER NOT NULL, ended_at INTEGER NOT NULL DEFAULT "
    "0, ticks INTEGER NOT NULL DEFAULT 0 CHECK (ticks >= 0), worst_late_us INTEGER NOT NULL "
    "DEFAULT 0 CHECK (worst_late_us >= 0), sim_version INTEGER NOT NULL, final_hash INTEGER NOT "
    "NULL DEFAULT 0, replay BLOB NOT NULL);"
    "CREATE INDEX matches_by_player_a ON matches (player_a, id);"
    "CREATE INDEX matches_by_player_b ON matches (player_b, id);"
    "PRAGMA application_id = 1179076692;"
    "PRAGMA user_version = 4;";

static int sql_int(const char *path, const char *sql);
static void sql_file(const char *path, const char *sql);

/* A replay of no ticks between the two loadouts, as fightd writes a match's
 * row when it begins: its blob into blob, its size returned. */
static size_t replay_of(const Loadout lo[2], uint8_t *blob)
{
    static MatchSetup setup;
    static Replay r;
    MatchOptions o = {1, 0, 0, 3};
    Err e;
    if (match_setup(&setup, &rig, lo, &o, &e))
        fail_msg("%s", e.msg);
    MatchState st;
    match_start(&setup, &st);
    replay_begin(&r, &setup);
    replay_end(&r, &st, REPLAY_UNFINISHED, -1);
    size_t len = 0;
    if (replay_encode(&r, blob, REPLAY_MAX_BYTES, &len, &e))
        fail_msg("%s", e.msg);
    return len;
}

static Loadout one_attack(const Attack *a, const char *name)
{
    Loadout lo;
    memset(&lo, 0, sizeof lo);
    lo.count = 1;
    lo.attack[0] = *a;
    snprintf(lo.attack[0].name, sizeof lo.attack[0].name, "%s", name);
    return lo;
}

/* Players a v4 file holds: 1 bob, 2 alice, 3 carol, then extra (NULL-ended)
 * from 4 on. */
static void write_v4_players(sqlite3 *s, const char *const *extra)
{
    static const char *const base[] = {"bob", "alice", "carol"};
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_prepare_v2(s,
                                        "INSERT INTO players (id, name, created_at, public_key)"
                                        " VALUES (?1, ?2, 1767225600, ?3)",
                                        -1, &st, NULL),
                     SQLITE_OK);
    int id = 1;
    for (int k = 0; k < 3 || (extra && extra[k - 3]); k++, id++) {
        uint8_t key[PROTO_KEY_BYTES];
        randombytes_buf(key, sizeof key);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, id);
        sqlite3_bind_text(st, 2, k < 3 ? base[k] : extra[k - 3], -1, SQLITE_TRANSIENT);
        sqlite3_bind_blob(st, 3, key, sizeof key, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
}

/* A version-4 file as fightd played it: bob's attacks 10 "Cleave" (shared)
 * and 11 "Secret" (private), alice's 12 "Thrust" (shared, but edited since
 * match 3, whose replay holds it as it was), and five matches:
 *   1 bob vs bot:counter   Cleave vs the stock loadout     public
 *   2 bob vs alice         Secret vs Thrust                private (Secret)
 *   3 alice vs bob         Thrust as it was vs Cleave      private (not provably public)
 *   4 alice vs carol       a replay that does not decode   private
 *   5 alice vs bob         Thrust vs Cleave                public */
static void write_v4(const char *path, const char *const *extra_players)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    raw_exec(s, schema_v4);
    write_v4_players(s, extra_players);
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_prepare_v2(s,
                                        "INSERT INTO attacks (id, owner, name, shared, interp,"
                                        " poses) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                                        -1, &st, NULL),
                     SQLITE_OK);
    static const int owner[3] = {1, 1, 2}, shared[3] = {1, 0, 1};
    static const char *const names[3] = {"Cleave", "Secret", "Thrust"};
    for (int i = 0; i < 3; i++) {
        uint8_t poses[PROTO_POSE_BYTES];
        proto_pose_pack(&stock[i].start, &stock[i].end, poses);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, 10 + i);
        sqlite3_bind_int(st, 2, owner[i]);
        sqlite3_bind_text(st, 3, names[i], -1, SQLITE_STATIC);
        sqlite3_bind_int(st, 4, shared[i]);
        sqlite3_bind_int(st, 5, (int)stock[i].interp);
        sqlite3_bind_blob(st, 6, poses, sizeof poses, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
    Loadout bots;
    Err e;
    assert_int_equal(stock_loadout(&rig, &bots, &e), 0);
    Loadout cleave = one_attack(&stock[0], "Cleave"), secret = one_attack(&stock[1], "Secret"),
            thrust = one_attack(&stock[2], "Thrust"), thrust_was = one_attack(&stock[3], "Thrust");
    const Loadout lo[5][2] = {
        {cleave, bots}, {secret, thrust}, {thrust_was, cleave}, {thrust, thrust}, {thrust, cleave}};
    static const int a[5] = {1, 1, 2, 2, 2}, b[5] = {0, 2, 1, 3, 1};
    static const char *const who[4] = {"bot:counter", "bob", "alice", "carol"};
    assert_int_equal(sqlite3_prepare_v2(s,
                                        "INSERT INTO matches (id, player_a, player_b, name_a,"
                                        " name_b, winner, outcome, reason, started_at, ended_at,"
                                        " sim_version, replay) VALUES (?1, ?2, ?3, ?4, ?5, 0, 0,"
                                        " 0, 1767225600, 1767225660, ?6, ?7)",
                                        -1, &st, NULL),
                     SQLITE_OK);
    static uint8_t blob[REPLAY_MAX_BYTES];
    for (int m = 0; m < 5; m++) {
        size_t len = m == 3 ? 4 : replay_of(lo[m], blob);
        if (m == 3)
            memcpy(blob, "FRPL", 4);
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, m + 1);
        sqlite3_bind_int(st, 2, a[m]);
        if (b[m])
            sqlite3_bind_int(st, 3, b[m]);
        else
            sqlite3_bind_null(st, 3);
        sqlite3_bind_text(st, 4, who[a[m]], -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 5, who[b[m]], -1, SQLITE_STATIC);
        sqlite3_bind_int(st, 6, RULES_SIM_VERSION);
        sqlite3_bind_blob(st, 7, blob, (int)len, SQLITE_TRANSIENT);
        assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    }
    sqlite3_finalize(st);
    sqlite3_close(s);
}

/* The ids of a page, "5 3 2 1". */
static void page_ids(const DbMatchPage *page, char *out, size_t cap)
{
    out[0] = '\0';
    for (int i = 0; i < page->count; i++)
        snprintf(out + strlen(out), cap - strlen(out), "%s%lld", i ? " " : "",
                 (long long)page->match[i].id);
}

static void assert_recent(Db *db, int64_t viewer, int mine, const char *want)
{
    static DbMatchPage page;
    Err e;
    char got[128];
    assert_int_equal(db_match_list(db, viewer, mine, 0, PROTO_MATCH_LIST_MAX, &page, &e), 0);
    page_ids(&page, got, sizeof got);
    if (strcmp(got, want) != 0)
        fail_msg("player %lld's %s list: \"%s\", not \"%s\"", (long long)viewer,
                 mine ? "own" : "recent", got, want);
}

/* Schema 4's matches are judged by their replays (what cannot be shown to be
 * public is private), its players get their name keys, and the rules hold. */
static void test_migration_from_v4(void **state)
{
    (void)state;
    char path[512];
    write_v4(fresh(path, sizeof path, "v4.db"), NULL);
    Db *db = open_or_fail(path, NULL);
    assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
    static const int want_private[5] = {0, 1, 1, 1, 0};
    Err e;
    for (int m = 0; m < 5; m++) {
        DbMatch got;
        assert_int_equal(db_match_get(db, m + 1, &got, &e), 0);
        if (got.uses_private != want_private[m])
            fail_msg("match %d: uses_private %d after the migration", m + 1, got.uses_private);
    }
    /* carol (3) sees the public ones and her own; bob (1) his and the public. */
    assert_recent(db, 3, 0, "5 4 1");
    assert_recent(db, 1, 0, "5 3 2 1");
    assert_recent(db, 2, 0, "5 4 3 2 1");
    assert_recent(db, 99, 0, "5 1");
    assert_recent(db, 1, 1, "5 3 2 1");
    assert_recent(db, 3, 1, "4");
    uint8_t chunk[64];
    uint32_t total, n;
    assert_int_equal(db_match_replay(db, 3, 2, 0, chunk, sizeof chunk, &total, &n, &e),
                     ERR_NOTFOUND);
    assert_string_equal(e.msg, "there is no match 2");
    assert_int_equal(db_match_replay(db, 1, 2, 0, chunk, sizeof chunk, &total, &n, &e), 0);
    /* The name keys: bob's look-alikes are bob. */
    uint8_t key[PROTO_KEY_BYTES];
    int64_t id = 0;
    int created = 0;
    randombytes_buf(key, sizeof key);
    assert_int_equal(db_player_register(db, "BOB", key, &id, &created, &e), ERR_STATE);
    assert_non_null(strstr(e.msg, "looks like \"bob\""));
    assert_int_equal(db_player_register(db, "dave", key, &id, &created, &e), 0);
    assert_int_equal(id, 4);
    db_close(db);
    char cols[256];
    player_columns(path, cols, sizeof cols);
    assert_string_equal(cols, "id,name,created_at,public_key,name_key,shape_key");
    assert_int_equal(sql_int(path, "SELECT count(*) FROM meta WHERE name = 'name_keys'"
                                   " AND value LIKE 'ICU %'"),
                     1);
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}

static void count_line(void *ctx, const char *line)
{
    (void)line;
    (*(int *)ctx)++;
}

/* Players of schema 4 whose names look alike stop the migration: named,
 * escaped, with their ids and how to rename one; nothing changes, and once
 * an operator renames them the migration goes through. */
static void test_migration_refuses_lookalikes(void **state)
{
    (void)state;
    char path[512];
    static const char *const extra[] = {"Bob", "b\xD0\xBE"
                                               "b",
                                        NULL};
    write_v4(fresh(path, sizeof path, "v4-lookalikes.db"), extra);
    Db *db = NULL;
    Err e;
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_STATE);
    assert_null(db);
    printf("the migration says: %s\n", e.msg);
    assert_non_null(strstr(e.msg, "the players \"bob\" (id 1) and \"Bob\" (id 4) have names that "
                                  "look alike"));
    assert_non_null(strstr(e.msg, "(and 1 more such pair)"));
    assert_non_null(strstr(e.msg, "UPDATE players SET name = 'a new name' WHERE id = 4"));
    assert_non_null(strstr(e.msg, "nothing was changed"));
    assert_int_equal(sql_int(path, "PRAGMA user_version"), 4);
    char cols[256];
    player_columns(path, cols, sizeof cols);
    assert_string_equal(cols, "id,name,created_at,public_key");
    /* The second pair is named once the first is fixed, escaped. */
    sql_file(path, "UPDATE players SET name = 'robert' WHERE id = 4");
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_STATE);
    assert_non_null(strstr(e.msg, "\"bob\" (id 1) and \"b\\u{043E}b\" (id 5)"));
    assert_null(strstr(e.msg, "more such pair"));
    sql_file(path, "UPDATE players SET name = 'bobby' WHERE id = 5");
    db = open_or_fail(path, NULL);
    assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
    db_close(db);
    /* A file of the current schema whose keys another ICU made: made again
     * (the notice says so), and stale keys mended. */
    sql_file(path, "UPDATE meta SET value = 'ICU 0.0, Unicode 0.0';"
                   "UPDATE players SET name_key = 'stale' WHERE id = 1");
    DbOptions ro = {1, 0};
    int lines = 0;
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, count_line, &lines, &e), 0); /* told, not a problem */
    db_close(db);
    db = open_or_fail(path, NULL);
    assert_non_null(strstr(db_notice(db), "player name keys made again with ICU"));
    assert_non_null(strstr(db_notice(db), "(they were made with ICU 0.0, Unicode 0.0)"));
    uint8_t key[PROTO_KEY_BYTES];
    int64_t id = 0;
    int created = 0;
    randombytes_buf(key, sizeof key);
    assert_int_equal(db_player_register(db, "Bob", key, &id, &created, &e), ERR_STATE);
    db_close(db);
    /* A stale key under this ICU is a problem for the check. */
    sql_file(path, "UPDATE players SET name_key = 'stale' WHERE id = 1");
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), ERR_INVALID);
    db_close(db);
    /* Made again, two names that now share a key refuse the open, and the
     * file keeps its keys and its record. */
    sql_file(path, "UPDATE players SET name_key = 'stale 1', name = 'BOBBY' WHERE id = 1;"
                   "UPDATE meta SET value = 'ICU 0.0, Unicode 0.0'");
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_STATE);
    assert_non_null(strstr(e.msg, "\"BOBBY\" (id 1) and \"bobby\" (id 5)"));
    assert_int_equal(sql_int(path, "SELECT count(*) FROM meta WHERE value = 'ICU 0.0, Unicode 0.0'"),
                     1);
    assert_int_equal(sql_int(path, "SELECT count(*) FROM players WHERE name_key = 'stale 1'"), 1);
}

/* A match as the server writes it at its start (live, a replay of no ticks
 * stands in) and at its end. */
static DbMatch match_row(int64_t id, int64_t a, int64_t b, int live)
{
    DbMatch m;
    memset(&m, 0, sizeof m);
    m.id = id;
    m.player[0] = a;
    m.player[1] = b;
    snprintf(m.name[0], sizeof m.name[0], "%s", a ? "alice" : "bot:counter");
    snprintf(m.name[1], sizeof m.name[1], "%s", b ? "bob" : "bot:aggressive");
    m.live = live;
    m.result.winner = live ? -1 : 1;
    m.result.outcome = live ? PROTO_OUTCOME_UNFINISHED : PROTO_OUTCOME_FINISHED;
    m.result.reason = live ? PROTO_END_NONE : PROTO_END_KO;
    m.result.rounds_won[1] = live ? 0 : 2;
    m.started_at = 1767225600 + id;
    m.ended_at = live ? 0 : m.started_at + 30;
    m.ticks = live ? 0 : 1800 + (uint32_t)id;
    m.worst_late_us = live ? 0 : 250;
    m.sim_version = RULES_SIM_VERSION;
    m.final_hash = live ? 0 : 0xF000000000000000ull + (uint64_t)id; /* the top bit set */
    return m;
}

static void put_match_or_fail(Db *db, const DbMatch *m, size_t replay_len)
{
    static uint8_t blob[REPLAY_MAX_BYTES];
    for (size_t i = 0; i < replay_len; i++)
        blob[i] = (uint8_t)(i * 31 + (size_t)m->id);
    Err e;
    if (db_match_put(db, m, blob, replay_len, &e))
        fail_msg("match %lld: %s", (long long)m->id, e.msg);
}

/* Matches: ids one past the largest ever, the row of a live match replaced by
 * its end, live rows out of the lists, pages newest first, mine and everyone's,
 * a replay read in chunks, rows a killed server left live closed, and a row
 * that breaks the rules left out and reported. */
static void test_matches(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "matches.db"), NULL);
    uint8_t key[PROTO_KEY_BYTES];
    int64_t alice = player_or_fail(db, "alice", key), bob = player_or_fail(db, "bob", key);
    Err e;
    int64_t next = 0;
    assert_int_equal(db_match_next_id(db, &next, &e), 0);
    assert_int_equal(next, 1);
    for (int64_t id = 1; id <= 40; id++) {
        DbMatch m = match_row(id, id % 3 ? alice : 0, id % 2 ? bob : 0, 1);
        put_match_or_fail(db, &m, 60);
        if (id != 40) {
            m = match_row(id, id % 3 ? alice : 0, id % 2 ? bob : 0, 0);
            put_match_or_fail(db, &m, 1000 + (size_t)id);
        }
    }
    assert_int_equal(db_match_next_id(db, &next, &e), 0);
    assert_int_equal(next, 41);
    DbMatch got;
    assert_int_equal(db_match_get(db, 7, &got, &e), 0);
    assert_int_equal(got.live, 0);
    assert_int_equal(got.player[0], alice);
    assert_int_equal(got.player[1], bob);
    assert_string_equal(got.name[0], "alice");
    assert_int_equal(got.result.winner, 1);
    assert_int_equal(got.result.rounds_won[1], 2);
    assert_int_equal(got.ticks, 1807);
    assert_true(got.final_hash == 0xF000000000000007ull);
    assert_int_equal(got.replay_bytes, 1007);
    assert_int_equal(db_match_get(db, 99, &got, &e), ERR_NOTFOUND);
    assert_non_null(strstr(e.msg, "there is no match 99"));

    /* Everyone's, newest first, without the live one; then alice's. */
    static DbMatchPage page;
    assert_int_equal(db_match_list(db, 0, 0, 0, 32, &page, &e), 0);
    assert_int_equal(page.count, 32);
    assert_int_equal(page.match[0].id, 39);
    assert_int_equal(page.match[31].id, 8);
    assert_int_equal(page.next_before, 8);
    assert_int_equal(db_match_list(db, 0, 0, page.next_before, 32, &page, &e), 0);
    assert_int_equal(page.count, 7);
    assert_int_equal(page.next_before, 0);
    int mine = 0;
    for (int64_t before = 0;;) {
        assert_int_equal(db_match_list(db, alice, 1, before, 5, &page, &e), 0);
        for (int i = 0; i < page.count; i++) {
            assert_true(page.match[i].id % 3 != 0);
            mine++;
        }
        if (!(before = page.next_before))
            break;
    }
    assert_int_equal(mine, 26); /* 1 .. 39 but the multiples of 3 */
    assert_int_equal(db_match_list(db, 0, 0, 0, 0, &page, &e), ERR_LIMIT);

    /* The replay in chunks, and the errors of reading one. */
    static uint8_t chunk[PROTO_REPLAY_CHUNK];
    uint32_t total = 0, n = 0;
    assert_int_equal(db_match_replay(db, 0, 7, 0, chunk, 600, &total, &n, &e), 0);
    assert_int_equal(total, 1007);
    assert_int_equal(n, 600);
    assert_int_equal(chunk[1], (uint8_t)(31 + 7));
    assert_int_equal(db_match_replay(db, 0, 7, 600, chunk, 600, &total, &n, &e), 0);
    assert_int_equal(n, 407);
    assert_int_equal(chunk[0], (uint8_t)(600 * 31 + 7));
    assert_int_equal(db_match_replay(db, 0, 7, 1007, chunk, 600, &total, &n, &e), 0);
    assert_int_equal(n, 0);
    assert_int_equal(db_match_replay(db, 0, 7, 1008, chunk, 600, &total, &n, &e), ERR_RANGE);
    assert_int_equal(db_match_replay(db, 0, 40, 0, chunk, 600, &total, &n, &e), ERR_NOTFOUND);
    assert_non_null(strstr(e.msg, "being played"));
    assert_int_equal(db_match_replay(db, 0, 41, 0, chunk, 600, &total, &n, &e), ERR_NOTFOUND);

    /* A server killed with match 40 live: the next one closes it. */
    int closed = 0;
    assert_int_equal(db_match_close_live(db, &closed, &e), 0);
    assert_int_equal(closed, 1);
    assert_int_equal(db_match_get(db, 40, &got, &e), 0);
    assert_int_equal(got.live, 0);
    assert_int_equal(got.result.outcome, PROTO_OUTCOME_UNFINISHED);
    assert_true(got.ended_at > 0);
    assert_int_equal(db_match_replay(db, 0, 40, 0, chunk, 600, &total, &n, &e), 0);
    assert_int_equal(total, 60);
    db_close(db);

    /* A row broken by hand is left out of a page and named by the check. */
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    raw_exec(s,
             "PRAGMA ignore_check_constraints = ON;"
             "UPDATE matches SET name_a = 'a name much longer than thirty-two bytes' WHERE id = 39;"
             "UPDATE matches SET ticks = 99999999 WHERE id = 38");
    sqlite3_close(s);
    db = open_or_fail(path, NULL);
    assert_int_equal(db_match_list(db, 0, 0, 0, 5, &page, &e), 0);
    assert_int_equal(page.count, 5);
    assert_int_equal(page.match[0].id, 40);
    assert_int_equal(page.match[1].id, 37);
    assert_int_equal(page.skipped, 2);
    assert_non_null(strstr(page.skipped_msg, "match 39"));
    assert_int_equal(db_match_get(db, 38, &got, &e), ERR_INVALID);
    assert_int_equal(db_check(db, NULL, NULL, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "2 problems"));
    db_close(db);
}

/* Another player's private attack is, in every call that takes an id, exactly
 * an id that does not exist; a shared one is visible, so denied may say so.
 * Privacy changes only when asked; names are unique among one's attacks. */
static void test_privacy_and_names(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "privacy.db"), NULL);
    uint8_t key[PROTO_KEY_BYTES];
    int64_t alice = player_or_fail(db, "alice", key), bob = player_or_fail(db, "bob", key);
    int64_t secret = 0, open_id = put_or_fail(db, alice, &stock[1]);
    Err e;
    int shared = 1;
    assert_int_equal(db_attack_save(db, alice, 0, &stock[0], &secret, &shared, &e), 0);
    assert_false(shared);

    char said[4][ERR_MSG_MAX];
    int codes[4];
    for (int round = 0; round < 2; round++) {
        /* Round 0: secret is alice's private attack; round 1: it is gone. */
        int64_t id = secret;
        codes[0] = db_attack_put(db, bob, 1, &stock[2], &id, &e);
        snprintf(said[0], sizeof said[0], "%s", e.msg);
        codes[1] = db_attack_delete(db, bob, secret, &e);
        snprintf(said[1], sizeof said[1], "%s", e.msg);
        int64_t chain[2] = {0, secret};
        chain[0] = put_or_fail(db, bob, &stock[3]);
        codes[2] = db_loadout_set(db, bob, chain, 2, &e);
        snprintf(said[2], sizeof said[2], "%s", e.msg);
        id = secret;
        codes[3] = db_attack_save(db, bob, DB_KEEP_PRIVACY, &stock[2], &id, NULL, &e);
        snprintf(said[3], sizeof said[3], "%s", e.msg);
        assert_int_equal(db_attack_delete(db, bob, chain[0], &e), 0);
        for (int k = 0; k < 4; k++) {
            assert_int_equal(codes[k], ERR_NOTFOUND);
            char want[96];
            snprintf(want, sizeof want, "%sthere is no attack %lld",
                     k == 2 ? "loadout slot 2: " : "", (long long)secret);
            assert_string_equal(said[k], want);
        }
        if (round == 0) {
            DbAttack got; /* untouched by all that */
            assert_int_equal(db_attack_get(db, secret, &got, &e), 0);
            assert_string_equal(got.attack.name, stock[0].name);
            assert_int_equal(db_attack_delete(db, alice, secret, &e), 0);
        }
    }
    /* Another player's shared attack: visible, so "denied" tells nothing new. */
    int64_t id = open_id;
    assert_int_equal(db_attack_put(db, bob, 1, &stock[2], &id, &e), ERR_DENIED);
    assert_int_equal(db_attack_delete(db, bob, open_id, &e), ERR_DENIED);

    /* Privacy: kept by an update that does not ask, changed by one that does. */
    secret = 0;
    assert_int_equal(db_attack_save(db, alice, 0, &stock[0], &secret, &shared, &e), 0);
    Attack v2 = stock[0];
    v2.end.deg[ARM_HAND].x = -70.0f;
    assert_int_equal(db_attack_save(db, alice, DB_KEEP_PRIVACY, &v2, &secret, &shared, &e), 0);
    assert_false(shared);
    DbAttack got;
    assert_int_equal(db_attack_get(db, secret, &got, &e), 0);
    assert_false(got.shared);
    assert_float_near(got.attack.end.deg[ARM_HAND].x, -70.0f, 0.0);
    assert_int_equal(db_attack_save(db, alice, 1, &v2, &secret, &shared, &e), 0);
    assert_true(shared);
    assert_int_equal(db_attack_save(db, alice, DB_KEEP_PRIVACY, &v2, &secret, &shared, &e), 0);
    assert_true(shared);
    int64_t fresh_id = 0; /* a new attack that does not ask is shared */
    Attack third = stock[2];
    assert_int_equal(db_attack_save(db, alice, DB_KEEP_PRIVACY, &third, &fresh_id, &shared, &e), 0);
    assert_true(shared);

    /* Names: a second attack of alice's named like one she has is refused with
     * the first one's id; renaming onto it too; keeping one's own name is
     * fine; bob may use the name. */
    id = 0;
    assert_int_equal(db_attack_put(db, alice, 1, &stock[1], &id, &e), ERR_STATE);
    char want[128];
    snprintf(want, sizeof want, "you already have an attack named \"%s\" (attack %lld)",
             stock[1].name, (long long)open_id);
    assert_string_equal(e.msg, want);
    Attack renamed = third;
    snprintf(renamed.name, sizeof renamed.name, "%s", stock[1].name);
    id = fresh_id;
    assert_int_equal(db_attack_put(db, alice, 1, &renamed, &id, &e), ERR_STATE);
    id = open_id;
    assert_int_equal(db_attack_put(db, alice, 1, &stock[1], &id, &e), 0);
    id = 0;
    assert_int_equal(db_attack_put(db, bob, 1, &stock[1], &id, &e), 0);
    db_close(db);
}

/* A write and its remembered answer are one: kept together, undone together,
 * found again by a retry, refused to a reuse; the oldest are forgotten. */
static void test_remembered_writes(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "writes.db"), NULL);
    uint8_t key[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "retrier", key), q = player_or_fail(db, "other", key);
    DbWriteKey k = {p, 0x1234567890ull, {0}};
    memset(k.request_hash, 0xA1, sizeof k.request_hash);
    uint8_t reply[DB_MAX_REPLY];
    size_t len = 99;
    Err e;
    assert_int_equal(db_write_find(db, &k, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, 0);

    /* Inside a batch, as the server does it: the write and its answer. */
    assert_int_equal(db_begin(db, &e), 0);
    assert_int_equal(db_request_begin(db, &e), 0);
    int64_t id = put_or_fail(db, p, &stock[0]);
    static const uint8_t answer[5] = {9, 1, 2, 3, 4};
    assert_int_equal(db_request_end(db, 0, &k, answer, sizeof answer, &e), 0);
    assert_int_equal(db_write_find(db, &k, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, sizeof answer); /* visible inside the batch already */
    /* A failed request leaves neither its write nor an answer. */
    DbWriteKey k2 = k;
    k2.write_id = 77;
    assert_int_equal(db_request_begin(db, &e), 0);
    int64_t undone = put_or_fail(db, p, &stock[1]);
    assert_int_equal(db_request_end(db, ERR_RANGE, &k2, answer, sizeof answer, &e), ERR_RANGE);
    assert_int_equal(db_commit(db, &e), 0);
    DbAttack got;
    assert_int_equal(db_attack_get(db, id, &got, &e), 0);
    assert_int_equal(db_attack_get(db, undone, &got, &e), ERR_NOTFOUND);
    assert_int_equal(db_write_find(db, &k2, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, 0);

    /* After a reopen the answer is there, byte for byte; the same id with
     * other content is refused; another player's same id is new. */
    db_close(db);
    db = open_or_fail(path, NULL);
    assert_int_equal(db_write_find(db, &k, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, sizeof answer);
    assert_memory_equal(reply, answer, sizeof answer);
    DbWriteKey reuse = k;
    reuse.request_hash[3] ^= 1;
    assert_int_equal(db_write_find(db, &reuse, reply, sizeof reply, &len, &e), ERR_STATE);
    assert_non_null(strstr(e.msg, "already used for another request"));
    DbWriteKey theirs = k;
    theirs.player = q;
    assert_int_equal(db_write_find(db, &theirs, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, 0);

    /* Outside a batch a request commits on its own; the last DB_WRITES_KEPT
     * answers of a player are kept, the older forgotten. */
    for (int i = 0; i < DB_WRITES_KEPT + 10; i++) {
        DbWriteKey w = k;
        w.write_id = 1000u + (uint64_t)i;
        assert_int_equal(db_request_begin(db, &e), 0);
        assert_int_equal(db_request_end(db, 0, &w, answer, sizeof answer, &e), 0);
    }
    int kept = 0;
    for (int i = 0; i < DB_WRITES_KEPT + 10; i++) {
        DbWriteKey w = k;
        w.write_id = 1000u + (uint64_t)i;
        assert_int_equal(db_write_find(db, &w, reply, sizeof reply, &len, &e), 0);
        kept += len > 0;
        if (i >= 10)
            assert_true(len > 0); /* the newest are the ones kept */
    }
    assert_int_equal(kept, DB_WRITES_KEPT);
    assert_int_equal(db_write_find(db, &k, reply, sizeof reply, &len, &e), 0);
    assert_int_equal(len, 0); /* the first one is long forgotten */
    db_close(db);
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}

/* ---- hostile files ---- */

static void test_not_a_database(void **state)
{
    (void)state;
    char path[512];
    fresh(path, sizeof path, "text.db");
    test_write_file(path, "this is a text file, long enough to look like something. "
                          "SQLite format 2 it is not; it has no header at all.\n");
    Db *db = NULL;
    Err e;
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "not a database"));
    assert_non_null(strstr(e.msg, path));
    DbOptions ro = {1, 0};
    assert_int_equal(db_open(&db, path, &ro, &e), ERR_IO);
}

static void test_corrupt_pages(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "corrupt.db"), NULL);
    uint8_t tok[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "victim", tok);
    Err e;
    assert_int_equal(db_begin(db, &e), 0);
    for (int i = 0; i < 200; i++) {
        Attack a = numbered(i);
        put_or_fail(db, p, &a);
    }
    assert_int_equal(db_commit(db, &e), 0);
    db_close(db); /* checkpoints the WAL into the file */

    /* Scribble over the middle of the file, past the schema page. */
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    assert_true(size > 4 * 4096);
    fseek(f, 3 * 4096, SEEK_SET);
    for (int i = 0; i < 4096; i++)
        fputc(0xA5 ^ (i & 0x0F), f);
    fclose(f);

    DbOptions ro = {1, 0};
    Db *check = NULL;
    int rc = db_open(&check, path, &ro, &e);
    if (rc == 0) {
        assert_true(db_check(check, NULL, NULL, &e) < 0);
        assert_true(e.msg[0] != '\0');
        db_close(check);
    } else {
        assert_non_null(strstr(e.msg, path));
    }
    /* The server's operations fail with messages, never crash. */
    if (db_open(&db, path, NULL, &e) == 0) {
        DbAttackPage page;
        int64_t after = 0, failures = 0;
        for (int i = 0; i < 10; i++) {
            if (db_attack_list(db, p, PROTO_LIST_MINE, after, PROTO_LIST_MAX, &page, &e)) {
                failures++;
                assert_true(e.msg[0] != '\0');
                break;
            }
            after = (int64_t)page.next_after;
        }
        for (int64_t id = 1; id <= 200; id++) {
            DbAttack got;
            if (db_attack_get(db, id, &got, &e))
                assert_true(e.msg[0] != '\0');
        }
        (void)failures;
        db_close(db);
    }
}

static void set_poses(sqlite3 *s, int64_t id, const uint8_t blob[PROTO_POSE_BYTES])
{
    sqlite3_stmt *st = NULL;
    assert_int_equal(
        sqlite3_prepare_v2(s, "UPDATE attacks SET poses = ?1 WHERE id = ?2", -1, &st, NULL),
        SQLITE_OK);
    sqlite3_bind_blob(st, 1, blob, PROTO_POSE_BYTES, SQLITE_STATIC);
    sqlite3_bind_int64(st, 2, id);
    assert_int_equal(sqlite3_step(st), SQLITE_DONE);
    sqlite3_finalize(st);
}

static void test_corrupt_row(void **state)
{
    (void)state;
    char path[512];
    Db *db = open_or_fail(fresh(path, sizeof path, "badrow.db"), NULL);
    uint8_t tok[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "owner", tok);
    int64_t good = put_or_fail(db, p, &stock[0]);
    int64_t bad = put_or_fail(db, p, &stock[1]);
    int64_t wild = put_or_fail(db, p, &stock[2]);
    db_close(db);
    /* Someone edits the file by hand: a NaN angle, and an elbow bent backwards. */
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    uint8_t blob[PROTO_POSE_BYTES];
    proto_pose_pack(&stock[1].start, &stock[1].end, blob);
    static const uint8_t nan_bits[4] = {0x00, 0x00, 0xC0, 0x7F};
    memcpy(blob, nan_bits, 4);
    set_poses(s, bad, blob);
    ArmPose start = stock[2].start;
    start.deg[ARM_LOWER].x = -45.0f;
    proto_pose_pack(&start, &stock[2].end, blob);
    set_poses(s, wild, blob);
    sqlite3_close(s);

    db = open_or_fail(path, NULL);
    DbAttack got;
    Err e;
    assert_int_equal(db_attack_get(db, good, &got, &e), 0);
    assert_int_equal(db_attack_get(db, bad, &got, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "corrupt"));
    assert_int_equal(db_attack_get(db, wild, &got, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "lower_arm"));
    /* A list leaves the two bad rows out and says so, and still shows the good one. */
    static DbAttackPage page;
    assert_int_equal(db_attack_list(db, p, PROTO_LIST_MINE, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 1);
    assert_int_equal(page.attack[0].id, good);
    assert_int_equal(page.skipped, 2);
    assert_non_null(strstr(page.skipped_msg, "corrupt"));
    /* Paging past bad rows: a page of one is followed by the end. */
    assert_int_equal(db_attack_list(db, p, PROTO_LIST_MINE, 0, 1, &page, &e), 0);
    assert_int_equal(page.count, 1);
    assert_int_equal(page.next_after, 0);
    db_close(db);
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "2 problems"));
    db_close(db);
}

static void test_read_only_file(void **state)
{
    (void)state;
    /* Root writes anything, so the check runs as an unprivileged user, who must
     * be able to reach the file: the build tree may lie in a folder only root
     * enters (/root is 0700), so root puts the file in a fresh folder of /tmp. */
    char dir[64] = "", path[512];
    if (geteuid() == 0) {
        snprintf(dir, sizeof dir, "/tmp/fight-test-db-XXXXXX");
        assert_non_null(mkdtemp(dir));
        assert_int_equal(chmod(dir, 0755), 0);
        snprintf(path, sizeof path, "%s/ro.db", dir);
    } else {
        fresh(path, sizeof path, "ro.db");
    }
    Db *db = open_or_fail(path, NULL);
    uint8_t tok[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "reader", tok);
    int64_t id = put_or_fail(db, p, &stock[0]);
    db_close(db);
    assert_int_equal(chmod(path, 0444), 0);

    fflush(NULL);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0))
            _exit(10);
        Db *w = NULL;
        Err e;
        int rc = db_open(&w, path, NULL, &e);
        if (rc != ERR_IO || !strstr(e.msg, "read-only")) {
            fprintf(stderr, "read-write open as uid %d: %d %s\n", (int)getuid(), rc, e.msg);
            _exit(11);
        }
        DbOptions ro = {1, 0};
        if (db_open(&w, path, &ro, &e)) {
            fprintf(stderr, "read-only open as uid %d: %s\n", (int)getuid(), e.msg);
            _exit(12);
        }
        DbAttack got;
        int ok = db_attack_get(w, id, &got, &e) == 0 && strcmp(got.attack.name, stock[0].name) == 0;
        int64_t nid = 0;
        int refused = db_attack_put(w, p, 1, &stock[1], &nid, &e) == ERR_DENIED;
        db_close(w);
        _exit(ok && refused ? 0 : 13);
    }
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    chmod(path, 0600);
    if (dir[0]) {
        remove(path);
        rmdir(dir);
    }
    assert_int_equal(WEXITSTATUS(status), 0);
}

/* The file and its -wal and -shm hold player credentials: 0600 whatever the
 * umask, and a file others could read is made owner-only. */
static void test_file_modes(void **state)
{
    (void)state;
    char path[512], side[600];
    fresh(path, sizeof path, "modes.db");
    mode_t old = umask(0);
    Db *db = open_or_fail(path, NULL);
    uint8_t key[PROTO_KEY_BYTES];
    put_or_fail(db, player_or_fail(db, "private", key), &stock[0]);
    assert_int_equal(test_file_mode(path), 0600);
    snprintf(side, sizeof side, "%s-wal", path);
    assert_int_equal(test_file_mode(side), 0600);
    snprintf(side, sizeof side, "%s-shm", path);
    assert_int_equal(test_file_mode(side), 0600);
    assert_string_equal(db_notice(db), "");
    db_close(db);
    umask(old);

    assert_int_equal(chmod(path, 0644), 0);
    db = open_or_fail(path, NULL);
    assert_int_equal(test_file_mode(path), 0600);
    assert_non_null(strstr(db_notice(db), "0644"));
    assert_non_null(strstr(db_notice(db), path));
    db_close(db);
}

/* A directory, a missing file, a missing folder: each named for what it is. */
static void test_wrong_paths(void **state)
{
    (void)state;
    char dir[512], path[600];
    test_tmp_path(dir, sizeof dir, "a-folder.db");
    mkdir(dir, 0700);
    Db *db = NULL;
    Err e;
    DbOptions ro = {1, 0};
    assert_int_equal(db_open(&db, dir, NULL, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "is a directory"));
    assert_int_equal(db_open(&db, dir, &ro, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "is a directory"));
    snprintf(path, sizeof path, "%s/nothing.db", dir);
    assert_int_equal(db_open(&db, path, &ro, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "does not exist"));
    assert_false(test_file_exists(path)); /* a read-only open creates nothing */
    snprintf(path, sizeof path, "%s/no/such/folder.db", dir);
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "folder does not exist"));
    rmdir(dir);
}

static void sql_file(const char *path, const char *sql)
{
    sqlite3 *s = NULL;
    assert_int_equal(sqlite3_open(path, &s), SQLITE_OK);
    raw_exec(s, sql);
    sqlite3_close(s);
}

static int sql_int(const char *path, const char *sql)
{
    sqlite3 *s = NULL;
    sqlite3_stmt *st = NULL;
    assert_int_equal(sqlite3_open_v2(path, &s, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    assert_int_equal(sqlite3_prepare_v2(s, sql, -1, &st, NULL), SQLITE_OK);
    assert_int_equal(sqlite3_step(st), SQLITE_ROW);
    int v = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(s);
    return v;
}

/* An empty file is no Fight database to check, but a server may make one of
 * it; someone else's SQLite file is refused and left exactly as it was. */
static void test_empty_and_foreign_files(void **state)
{
    (void)state;
    char path[512];
    Db *db = NULL;
    Err e;
    DbOptions ro = {1, 0};
    static const char *const empties[2] = {"", "PRAGMA page_size = 4096; VACUUM;"};
    for (int k = 0; k < 2; k++) {
        fresh(path, sizeof path, "empty.db");
        test_write_file(path, "");
        if (k)
            sql_file(path, empties[k]);
        assert_int_equal(db_open(&db, path, &ro, &e), ERR_INVALID);
        assert_null(db);
        assert_non_null(strstr(e.msg, "empty"));
        assert_non_null(strstr(e.msg, path));
        db = open_or_fail(path, NULL);
        assert_int_equal(db_schema_version(db), DB_SCHEMA_VERSION);
        db_close(db);
        db = open_or_fail(path, &ro);
        assert_int_equal(db_check(db, NULL, NULL, &e), 0);
        db_close(db);
        assert_int_equal(sql_int(path, "PRAGMA application_id"), DB_APPLICATION_ID);
    }

    fresh(path, sizeof path, "notes.db");
    sql_file(path, "CREATE TABLE notes (id INTEGER PRIMARY KEY, body TEXT);"
                   "INSERT INTO notes (body) VALUES ('mine, not fightd''s');");
    for (int k = 0; k < 2; k++) {
        assert_int_equal(db_open(&db, path, k ? &ro : NULL, &e), ERR_INVALID);
        assert_non_null(strstr(e.msg, "not Fight's"));
        assert_non_null(strstr(e.msg, "notes"));
    }
    assert_int_equal(sql_int(path, "SELECT count(*) FROM sqlite_master"), 1);
    assert_int_equal(sql_int(path, "SELECT count(*) FROM notes"), 1);
    assert_int_equal(sql_int(path, "PRAGMA user_version"), 0);
    assert_false(
        sql_int(path, "SELECT count(*) FROM pragma_journal_mode WHERE journal_mode = 'wal'"));

    fresh(path, sizeof path, "other-app.db");
    sql_file(path, "PRAGMA application_id = 1234; PRAGMA user_version = 2;"
                   "CREATE TABLE players (id INTEGER PRIMARY KEY);"
                   "CREATE TABLE attacks (id INTEGER PRIMARY KEY);");
    assert_int_equal(db_open(&db, path, NULL, &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "another program"));
    assert_int_equal(sql_int(path, "PRAGMA application_id"), 1234);

    /* A Fight file from before the application id is recognised, and marked. */
    write_v1(fresh(path, sizeof path, "v1-unmarked.db"), 0);
    assert_int_equal(sql_int(path, "PRAGMA application_id"), 0);
    db = open_or_fail(path, &ro);
    db_close(db);
    db = open_or_fail(path, NULL);
    db_close(db);
    assert_int_equal(sql_int(path, "PRAGMA application_id"), DB_APPLICATION_ID);
}

static void copy_file(const char *from, const char *to)
{
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", from, to);
    assert_int_equal(system(cmd), 0);
}

static int count_attacks(const char *path)
{
    return sql_int(path, "SELECT count(*) FROM attacks");
}

/* At rest the database is one file: after db_checkpoint there is no -wal or
 * -shm, and a copy of the file alone holds every write. */
static void test_checkpoint_at_rest(void **state)
{
    (void)state;
    char path[512], side[600], copy[600];
    Db *db = open_or_fail(fresh(path, sizeof path, "rest.db"), NULL);
    uint8_t key[PROTO_KEY_BYTES];
    int64_t p = player_or_fail(db, "keeper", key);
    for (int i = 0; i < 40; i++) {
        Attack a = numbered(i);
        put_or_fail(db, p, &a);
    }
    snprintf(side, sizeof side, "%s-wal", path);
    assert_true(test_file_exists(side));
    Err e;
    assert_int_equal(db_checkpoint(db, &e), 0);
    assert_false(test_file_exists(side));
    snprintf(side, sizeof side, "%s-shm", path);
    assert_false(test_file_exists(side));
    snprintf(copy, sizeof copy, "%s.copy", path);
    copy_file(path, copy);
    assert_int_equal(count_attacks(copy), 40);
    db_close(db);
    remove(copy);
}

/* A checkpoint that cannot write (a file-size limit stands in for a full
 * disk: the file may not grow) says so, and loses nothing: the -wal keeps the
 * writes and the next open replays them. */
static void test_checkpoint_on_full_disk(void **state)
{
    (void)state;
    char path[512], side[600];
    Db *db = open_or_fail(fresh(path, sizeof path, "ckfull.db"), NULL);
    uint8_t key[PROTO_KEY_BYTES];
    for (int k = 0; k < 4; k++) {
        char name[32];
        snprintf(name, sizeof name, "filler %d", k);
        int64_t p = player_or_fail(db, name, key);
        assert_int_equal(db_begin(db, NULL), 0);
        for (int i = 0; i < 200; i++) {
            Attack a = numbered(i);
            put_or_fail(db, p, &a);
        }
        assert_int_equal(db_commit(db, NULL), 0);
    }
    db_close(db);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    fflush(NULL);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        /* No file may grow past the database's size: the -wal (new, small)
         * fits, the checkpoint's growth of the file does not. */
        struct rlimit lim = {(rlim_t)st.st_size, (rlim_t)st.st_size};
        signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &lim) != 0)
            _exit(10);
        Db *w = NULL;
        Err e;
        if (db_open(&w, path, NULL, &e))
            _exit(11);
        int64_t id = 0;
        int created = 0;
        if (db_player_register(w, "late", key, &id, &created, &e))
            _exit(12);
        assert_int_equal(db_begin(w, NULL), 0);
        for (int i = 0; i < 200; i++) {
            int64_t aid = 0;
            Attack a = numbered(i);
            if (db_attack_put(w, id, 1, &a, &aid, &e))
                _exit(13);
        }
        if (db_commit(w, &e))
            _exit(14);
        int rc = db_checkpoint(w, &e);
        if (rc != ERR_IO || !strstr(e.msg, "-wal") || !strstr(e.msg, path)) {
            fprintf(stderr, "checkpoint on a full disk: %d %s\n", rc, e.msg);
            _exit(15);
        }
        db_close(w);
        _exit(0);
    }
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    snprintf(side, sizeof side, "%s-wal", path);
    assert_true(test_file_exists(side));
    db = open_or_fail(path, NULL);
    Err e;
    assert_int_equal(db_checkpoint(db, &e), 0);
    db_close(db);
    assert_false(test_file_exists(side));
    assert_int_equal(count_attacks(path), 5 * 200);
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}

static void test_full_disk(void **state)
{
    (void)state;
    char path[512];
    fresh(path, sizeof path, "full.db");
    Db *db = open_or_fail(path, NULL);
    db_close(db);
    DbOptions small = {0, 24};
    db = open_or_fail(path, &small);
    uint8_t tok[PROTO_KEY_BYTES];
    static int64_t saved[4096];
    int nsaved = 0, full = 0;
    Err e;
    int64_t owner = 0;
    for (int i = 0; i < 4096 && !full; i++) {
        if (i % 200 == 0) {
            char name[32];
            snprintf(name, sizeof name, "filler%d", i / 200);
            int64_t pid = 0;
            int created = 0;
            if (db_player_register(db, name, tok, &pid, &created, &e)) {
                full = 1;
                break;
            }
            owner = pid;
        }
        int64_t id = 0;
        Attack a = numbered(i);
        int rc = db_attack_put(db, owner, 1, &a, &id, &e);
        if (rc) {
            assert_int_equal(rc, ERR_IO);
            full = 1;
            break;
        }
        saved[nsaved++] = id;
    }
    assert_true(full);
    assert_non_null(strstr(e.msg, "full"));
    assert_true(nsaved > 10);

    /* A batch that hits the wall: either it all commits or none of it does. */
    assert_int_equal(db_begin(db, &e), 0);
    int64_t batch[8];
    int nbatch = 0, failed = 0;
    for (int i = 0; i < 8; i++) {
        int64_t id = 0;
        Attack a = numbered(10000 + i);
        if (db_attack_put(db, owner, 1, &a, &id, &e))
            failed = 1;
        else
            batch[nbatch++] = id;
    }
    assert_true(failed);
    int committed = db_commit(db, &e) == 0;
    /* Reads still work on the full file. */
    DbAttack got;
    assert_int_equal(db_attack_get(db, saved[0], &got, &e), 0);
    db_close(db);

    /* Nothing acknowledged was lost. */
    db = open_or_fail(path, NULL);
    for (int i = 0; i < nsaved; i++)
        if (db_attack_get(db, saved[i], &got, &e))
            fail_msg("saved attack %lld lost: %s", (long long)saved[i], e.msg);
    for (int i = 0; i < nbatch; i++) {
        int rc = db_attack_get(db, batch[i], &got, &e);
        if (committed)
            assert_int_equal(rc, 0);
    }
    int64_t id = 0;
    Attack last = numbered(20000);
    assert_int_equal(db_attack_put(db, owner, 1, &last, &id, &e), 0); /* room again */
    db_close(db);
    DbOptions ro = {1, 0};
    db = open_or_fail(path, &ro);
    assert_int_equal(db_check(db, NULL, NULL, &e), 0);
    db_close(db);
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    load_stock();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_players),
        cmocka_unit_test(test_attack_crud_and_ownership),
        cmocka_unit_test(test_limit_and_group_commit),
        cmocka_unit_test(test_migration_from_v1),
        cmocka_unit_test(test_failed_migration_changes_nothing),
        cmocka_unit_test(test_migration_from_v2),
        cmocka_unit_test(test_migration_from_v4),
        cmocka_unit_test(test_migration_refuses_lookalikes),
        cmocka_unit_test(test_privacy_and_names),
        cmocka_unit_test(test_matches),
        cmocka_unit_test(test_remembered_writes),
        cmocka_unit_test(test_newer_schema_is_refused),
        cmocka_unit_test(test_not_a_database),
        cmocka_unit_test(test_corrupt_pages),
        cmocka_unit_test(test_corrupt_row),
        cmocka_unit_test(test_read_only_file),
        cmocka_unit_test(test_full_disk),
        cmocka_unit_test(test_file_modes),
        cmocka_unit_test(test_wrong_paths),
        cmocka_unit_test(test_empty_and_foreign_files),
        cmocka_unit_test(test_checkpoint_at_rest),
        cmocka_unit_test(test_checkpoint_on_full_disk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
