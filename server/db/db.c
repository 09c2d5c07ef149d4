/* db: the SQLite store (see db.h). Statements are prepared once in db_open and
 * indexed by DbStmt; every write runs between db_write_begin and db_write_end,
 * which wrap it in a savepoint. */
#define _POSIX_C_SOURCE 200809L
#include "server/db/db.h"

#include "base/mem.h"
#include "sim/replay.h"
#include "sim/rig.h"
#include "io/stock.h"
#include "server/db/db_name.h"
#include "base/text.h"

#include <errno.h>
#include <fcntl.h>
#include <sodium.h>
#include <sqlite3.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef enum DbStmt {
    S_SAVEPOINT,
    S_RELEASE,
    S_ROLLBACK_TO,
    S_BEGIN,
    S_COMMIT,
    S_ROLLBACK,
    S_REQ_SAVEPOINT,
    S_REQ_RELEASE,
    S_REQ_ROLLBACK_TO,
    S_PLAYER_INSERT,
    S_PLAYER_BY_NAME,
    S_PLAYER_BY_KEY,
    S_PLAYER_ALL,
    S_WRITE_FIND,
    S_WRITE_INSERT,
    S_WRITE_PRUNE,
    S_ATTACK_COUNT,
    S_ATTACK_INSERT,
    S_ATTACK_OWNER,
    S_ATTACK_NAMED,
    S_ATTACK_UPDATE,
    S_ATTACK_GET,
    S_LIST_MINE,
    S_LIST_SHARED,
    S_ATTACK_DELETE,
    S_LOADOUT_CLEAR,
    S_LOADOUT_INSERT,
    S_LOADOUT_GET,
    S_ATTACK_ALL,
    S_MATCH_NEXT,
    S_MATCH_CLOSE_LIVE,
    S_MATCH_PUT,
    S_MATCH_GET,
    S_MATCH_REPLAY,
    S_MATCH_LIST_ALL,
    S_MATCH_LIST_MINE,
    S_MATCH_ALL,
    S_COUNT
} DbStmt;

/* The columns every attack-reading statement returns, in this order. */
#define DB_ATTACK_COLUMNS "a.id, a.owner, p.name, a.shared, a.name, a.interp, a.poses"
/* And every match-reading one (db_row_match). */
#define DB_MATCH_COLUMNS                                                                           \
    "id, player_a, player_b, name_a, name_b, live, winner, outcome, reason, rounds_a, rounds_b,"   \
    " started_at, ended_at, ticks, worst_late_us, sim_version, final_hash, length(replay),"      \
    " uses_private"

static const char *const db_sql[S_COUNT] = {
    [S_SAVEPOINT] = "SAVEPOINT w",
    [S_RELEASE] = "RELEASE w",
    [S_ROLLBACK_TO] = "ROLLBACK TO w",
    [S_BEGIN] = "BEGIN IMMEDIATE",
    [S_COMMIT] = "COMMIT",
    [S_ROLLBACK] = "ROLLBACK",
    [S_REQ_SAVEPOINT] = "SAVEPOINT request",
    [S_REQ_RELEASE] = "RELEASE request",
    [S_REQ_ROLLBACK_TO] = "ROLLBACK TO request",
    [S_PLAYER_INSERT] = "INSERT INTO players (name, public_key, created_at, name_key, shape_key)"
                        " VALUES (?1, ?2, ?3, ?4, ?5)",
    [S_PLAYER_BY_NAME] = "SELECT id, public_key FROM players WHERE name = ?1",
    /* The player of that very name first, when it is one of them. */
    [S_PLAYER_BY_KEY] = "SELECT id, public_key, name FROM players WHERE name_key = ?1"
                        " OR shape_key = ?2 ORDER BY name <> ?3 LIMIT 1",
    [S_PLAYER_ALL] = "SELECT id, name, name_key, shape_key FROM players ORDER BY id",
    [S_WRITE_FIND] = "SELECT request_hash, reply FROM writes WHERE player = ?1 AND write_id = ?2",
    [S_WRITE_INSERT] =
        "INSERT INTO writes (player, write_id, request_hash, reply) VALUES (?1, ?2, ?3, ?4)",
    /* Everything of the player's from the (kept + 1)th newest answer back. */
    [S_WRITE_PRUNE] = "DELETE FROM writes WHERE player = ?1 AND rowid <= (SELECT rowid FROM writes"
                      " WHERE player = ?1 ORDER BY rowid DESC LIMIT 1 OFFSET ?2)",
    [S_ATTACK_COUNT] = "SELECT count(*) FROM attacks WHERE owner = ?1",
    [S_ATTACK_INSERT] = "INSERT INTO attacks (owner, name, shared, interp, poses, updated_at) "
                        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
    [S_ATTACK_OWNER] = "SELECT owner, shared FROM attacks WHERE id = ?1",
    [S_ATTACK_NAMED] = "SELECT id FROM attacks WHERE owner = ?1 AND name = ?2 AND id <> ?3 LIMIT 1",
    [S_ATTACK_UPDATE] = "UPDATE attacks SET name = ?2, shared = ?3, interp = ?4, poses = ?5, "
                        "updated_at = ?6 WHERE id = ?1",
    [S_ATTACK_GET] = "SELECT " DB_ATTACK_COLUMNS
                     " FROM attacks a LEFT JOIN players p ON p.id = a.owner WHERE a.id = ?1",
    [S_LIST_MINE] = "SELECT " DB_ATTACK_COLUMNS " FROM attacks a "
                    "LEFT JOIN players p ON p.id = a.owner "
                    "WHERE a.owner = ?1 AND a.id > ?2 ORDER BY a.id",
    [S_LIST_SHARED] = "SELECT " DB_ATTACK_COLUMNS " FROM attacks a "
                      "LEFT JOIN players p ON p.id = a.owner "
                      "WHERE a.shared = 1 AND a.owner <> ?1 AND a.id > ?2 ORDER BY a.id",
    [S_ATTACK_DELETE] = "DELETE FROM attacks WHERE id = ?1",
    [S_LOADOUT_CLEAR] = "DELETE FROM loadouts WHERE player = ?1",
    [S_LOADOUT_INSERT] = "INSERT INTO loadouts (player, slot, attack) VALUES (?1, ?2, ?3)",
    [S_LOADOUT_GET] = "SELECT attack FROM loadouts WHERE player = ?1 ORDER BY slot",
    [S_ATTACK_ALL] = "SELECT " DB_ATTACK_COLUMNS
                     " FROM attacks a LEFT JOIN players p ON p.id = a.owner ORDER BY a.id",
    /* Ids are never used twice: sqlite_sequence remembers the largest ever. */
    [S_MATCH_NEXT] = "SELECT max(coalesce((SELECT max(id) FROM matches), 0),"
                     " coalesce((SELECT seq FROM sqlite_sequence WHERE name = 'matches'), 0)) + 1",
    [S_MATCH_CLOSE_LIVE] = "UPDATE matches SET live = 0, ended_at = ?1 WHERE live = 1",
    [S_MATCH_PUT] =
        "INSERT INTO matches (id, player_a, player_b, name_a, name_b, live, winner, outcome,"
        " reason, rounds_a, rounds_b, started_at, ended_at, ticks, worst_late_us, sim_version,"
        " final_hash, replay, uses_private) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11,"
        " ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19) ON CONFLICT (id) DO UPDATE SET"
        " player_a = excluded.player_a,"
        " player_b = excluded.player_b, name_a = excluded.name_a, name_b = excluded.name_b,"
        " live = excluded.live, winner = excluded.winner, outcome = excluded.outcome,"
        " reason = excluded.reason, rounds_a = excluded.rounds_a, rounds_b = excluded.rounds_b,"
        " started_at = excluded.started_at, ended_at = excluded.ended_at, ticks = excluded.ticks,"
        " worst_late_us = excluded.worst_late_us, sim_version = excluded.sim_version,"
        " final_hash = excluded.final_hash, replay = excluded.replay,"
        " uses_private = excluded.uses_private",
    [S_MATCH_GET] = "SELECT " DB_MATCH_COLUMNS " FROM matches WHERE id = ?1",
    [S_MATCH_REPLAY] = "SELECT live, length(replay), substr(replay, ?2, ?3), uses_private,"
                       " player_a, player_b FROM matches WHERE id = ?1",
    /* db_match_visible's rule, in SQL: a private match is its players' alone. */
    [S_MATCH_LIST_ALL] = "SELECT " DB_MATCH_COLUMNS " FROM matches WHERE live = 0 AND id < ?1"
                         " AND (uses_private = 0 OR player_a = ?2 OR player_b = ?2)"
                         " ORDER BY id DESC",
    [S_MATCH_LIST_MINE] = "SELECT " DB_MATCH_COLUMNS " FROM matches WHERE live = 0 AND id < ?1"
                          " AND (player_a = ?2 OR player_b = ?2) ORDER BY id DESC",
    [S_MATCH_ALL] = "SELECT " DB_MATCH_COLUMNS ", replay FROM matches WHERE ?1 = 0 OR id = ?1"
                    " ORDER BY id",
};

struct Db {
    sqlite3 *sql;
    DbNames *names;  /* the name rules and keys (ICU) */
    DbNameKeys keys; /* the keys of the name at hand (large for a stack) */
    sqlite3_stmt *stmt[S_COUNT]; /* NULL when the schema is not current (read-only check) */
    char path[512];
    int version;
    int read_only;
    int batch;      /* inside db_begin .. db_commit */
    int request;    /* inside db_request_begin .. db_request_end */
    int batch_lost; /* SQLite rolled the batch back; every write refuses until db_commit */
    char batch_err[ERR_MSG_MAX];
    int app_id;       /* PRAGMA application_id as found */
    int wal;          /* db_open put the file in WAL mode */
    int checkpointed; /* db_checkpoint succeeded: nothing left to fold at close */
    char notice[ERR_MSG_MAX];
    Rig rig;
};

/* ---- plumbing ---- */

static int db_fail(Db *db, Err *e, const char *what)
{
    int rc = sqlite3_extended_errcode(db->sql);
    int code = ERR_IO;
    if ((rc & 0xFF) == SQLITE_CONSTRAINT)
        code = ERR_INVALID;
    else if ((rc & 0xFF) == SQLITE_NOMEM)
        code = ERR_NOMEM;
    return err_set(e, code, "%s: %s: %s", db->path, what, sqlite3_errmsg(db->sql));
}

/* Resets and clears a statement for its next use. */
static sqlite3_stmt *db_stmt(Db *db, DbStmt s)
{
    sqlite3_stmt *st = db->stmt[s];
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
    return st;
}

/* Runs a statement that returns no rows. */
static int db_run(Db *db, DbStmt s, Err *e, const char *what)
{
    sqlite3_stmt *st = db->stmt[s];
    int rc = sqlite3_step(st);
    sqlite3_reset(st);
    return rc == SQLITE_DONE ? ERR_OK : db_fail(db, e, what);
}

static int db_exec(Db *db, const char *sql, Err *e, const char *what)
{
    char *msg = NULL;
    if (sqlite3_exec(db->sql, sql, NULL, NULL, &msg) == SQLITE_OK)
        return ERR_OK;
    int rc = err_set(e, ERR_IO, "%s: %s: %s", db->path, what, msg ? msg : sqlite3_errmsg(db->sql));
    sqlite3_free(msg);
    return rc;
}

static int db_pragma_int(Db *db, const char *sql, int *out, Err *e)
{
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(db->sql, sql, -1, &st, NULL);
    if (rc == SQLITE_OK && (rc = sqlite3_step(st)) == SQLITE_ROW) {
        *out = sqlite3_column_int(st, 0);
        rc = SQLITE_OK;
    }
    int code = rc == SQLITE_OK ? ERR_OK : db_fail(db, e, sql);
    sqlite3_finalize(st);
    return code;
}

static int db_ready(Db *db, Err *e)
{
    if (!db->stmt[0])
        return err_set(e, ERR_VERSION, "%s: schema version %d is not the current %d", db->path,
                       db->version, DB_SCHEMA_VERSION);
    if (db->batch_lost)
        return err_set(e, ERR_IO, "%s: the transaction was rolled back (%s)", db->path,
                       db->batch_err);
    return ERR_OK;
}

static int db_write_begin(Db *db, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    if (db->read_only)
        return err_set(e, ERR_DENIED, "%s: opened read-only", db->path);
    return db_run(db, S_SAVEPOINT, e, "savepoint");
}

/* Ends a write: keeps it (committing, outside a batch) or undoes it. When SQLite
 * has rolled back the whole transaction on its own, a batch is marked lost. */
/* Ends the savepoint that release and rollback_to name: keeps it or undoes
 * it. nested: it sits inside an outer transaction or savepoint, which its
 * owner ends; otherwise it is the transaction and releasing it commits. */
static int db_savepoint_end(Db *db, int rc, DbStmt release, DbStmt rollback_to, int nested, Err *e)
{
    if (rc == ERR_OK) {
        rc = db_run(db, release, e, nested ? "release" : "commit");
        if (rc && !nested && !sqlite3_get_autocommit(db->sql))
            db_exec(db, "ROLLBACK", NULL, "rollback");
        return rc;
    }
    if (!sqlite3_get_autocommit(db->sql)) {
        db_run(db, rollback_to, NULL, "rollback to");
        db_run(db, release, NULL, "release");
        if (!nested && !sqlite3_get_autocommit(db->sql))
            db_exec(db, "ROLLBACK", NULL, "rollback");
    } else if (db->batch) {
        db->batch_lost = 1;
        snprintf(db->batch_err, sizeof db->batch_err, "%s", e ? e->msg : "a write failed");
    }
    return rc;
}

static int db_write_end(Db *db, int rc, Err *e)
{
    return db_savepoint_end(db, rc, S_RELEASE, S_ROLLBACK_TO, db->batch || db->request, e);
}

/* ---- schema and migrations ---- */

/* Version 1: an attack kept as its JSON file form. Only migrated from now. */
static const char db_schema_v1[] =
    "CREATE TABLE players (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE,"
    " token_salt BLOB NOT NULL, token_hash BLOB NOT NULL);"
    "CREATE TABLE attacks (id INTEGER PRIMARY KEY,"
    " owner INTEGER NOT NULL REFERENCES players(id), name TEXT NOT NULL, json TEXT NOT NULL);"
    "CREATE TABLE loadouts (player INTEGER NOT NULL REFERENCES players(id),"
    " slot INTEGER NOT NULL, attack INTEGER NOT NULL REFERENCES attacks(id),"
    " PRIMARY KEY (player, slot));";

static int db_migrate_to_1(Db *db, Err *e)
{
    return db_exec(db, db_schema_v1, e, "schema 1");
}

/* Version 2: poses as a blob (decoded without a JSON parser, checked by size),
 * the shared flag, timestamps, cascading deletes, and the matches table. */
static const char db_schema_v2_tables[] =
    "ALTER TABLE players ADD COLUMN created_at INTEGER NOT NULL DEFAULT 0;"
    "CREATE TABLE attacks_v2 (id INTEGER PRIMARY KEY,"
    " owner INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE,"
    " name TEXT NOT NULL, shared INTEGER NOT NULL DEFAULT 1 CHECK (shared IN (0, 1)),"
    " interp INTEGER NOT NULL CHECK (interp IN (0, 1)),"
    " poses BLOB NOT NULL CHECK (length(poses) = 72),"
    " updated_at INTEGER NOT NULL DEFAULT 0);";

static const char db_schema_v2_finish[] =
    "CREATE TABLE loadouts_v2 (player INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE,"
    " slot INTEGER NOT NULL CHECK (slot BETWEEN 0 AND 3),"
    " attack INTEGER NOT NULL REFERENCES attacks(id) ON DELETE CASCADE,"
    " PRIMARY KEY (player, slot));"
    "INSERT INTO loadouts_v2 (player, slot, attack)"
    " SELECT player, slot, attack FROM loadouts WHERE slot BETWEEN 0 AND 3"
    " AND attack IN (SELECT id FROM attacks_v2);"
    "DROP TABLE loadouts; DROP TABLE attacks;"
    "ALTER TABLE attacks_v2 RENAME TO attacks;"
    "ALTER TABLE loadouts_v2 RENAME TO loadouts;"
    "CREATE INDEX attacks_by_owner ON attacks (owner, id);"
    "CREATE INDEX attacks_by_shared ON attacks (shared, id);"
    "CREATE TABLE matches (id INTEGER PRIMARY KEY,"
    " player_a INTEGER REFERENCES players(id) ON DELETE SET NULL,"
    " player_b INTEGER REFERENCES players(id) ON DELETE SET NULL,"
    " winner INTEGER CHECK (winner IN (0, 1, 2)),"
    " started_at INTEGER NOT NULL, ended_at INTEGER NOT NULL,"
    " sim_version INTEGER NOT NULL, replay BLOB NOT NULL, final_hash INTEGER NOT NULL);"
    "CREATE INDEX matches_by_player_a ON matches (player_a);"
    "CREATE INDEX matches_by_player_b ON matches (player_b);";

static int db_migrate_to_2(Db *db, Err *e)
{
    int rc = db_exec(db, db_schema_v2_tables, e, "schema 2");
    if (rc)
        return rc;
    sqlite3_stmt *rd = NULL, *wr = NULL;
    if (sqlite3_prepare_v2(db->sql, "SELECT id, owner, json FROM attacks ORDER BY id", -1, &rd,
                           NULL) != SQLITE_OK ||
        sqlite3_prepare_v2(db->sql,
                           "INSERT INTO attacks_v2 (id, owner, name, shared, interp, poses)"
                           " VALUES (?1, ?2, ?3, 1, ?4, ?5)",
                           -1, &wr, NULL) != SQLITE_OK) {
        rc = db_fail(db, e, "migration to 2");
        goto done;
    }
    int step;
    while ((step = sqlite3_step(rd)) == SQLITE_ROW) {
        sqlite3_int64 id = sqlite3_column_int64(rd, 0);
        const char *json = (const char *)sqlite3_column_text(rd, 2);
        size_t len = (size_t)sqlite3_column_bytes(rd, 2);
        Attack a;
        char where[64];
        snprintf(where, sizeof where, "attack %lld", (long long)id);
        if (attack_parse(&db->rig, json ? json : "", json ? len : 0, where, &a, e)) {
            err_prefix(e, "%s: migration to schema 2", db->path);
            rc = ERR_INVALID;
            goto done;
        }
        uint8_t poses[PROTO_POSE_BYTES];
        proto_pose_pack(&a.start, &a.end, poses);
        sqlite3_reset(wr);
        sqlite3_bind_int64(wr, 1, id);
        sqlite3_bind_int64(wr, 2, sqlite3_column_int64(rd, 1));
        sqlite3_bind_text(wr, 3, a.name, -1, SQLITE_TRANSIENT);
        sqlite3_bind_int(wr, 4, (int)a.interp);
        sqlite3_bind_blob(wr, 5, poses, sizeof poses, SQLITE_TRANSIENT);
        if (sqlite3_step(wr) != SQLITE_DONE) {
            rc = db_fail(db, e, "migration to 2: copying an attack");
            goto done;
        }
    }
    if (step != SQLITE_DONE) {
        rc = db_fail(db, e, "migration to 2: reading attacks");
        goto done;
    }
    rc = db_exec(db, db_schema_v2_finish, e, "schema 2");
done:
    sqlite3_finalize(rd);
    sqlite3_finalize(wr);
    return rc;
}

/* Version 3: a public key per player instead of a token's salted hash (NULL
 * for the players migrated from version 2: they keep their names and attacks
 * but cannot log in), attack ids that are never used twice (AUTOINCREMENT: a
 * deleted attack's id stays unused, so an id names one attack forever and an
 * old answer never points at a newer attack), and the remembered answers of
 * writes. */
static const char db_schema_v3[] =
    "ALTER TABLE players ADD COLUMN public_key BLOB"
    " CHECK (public_key IS NULL OR length(public_key) = 32);"
    "ALTER TABLE players DROP COLUMN token_salt;"
    "ALTER TABLE players DROP COLUMN token_hash;"
    "CREATE TABLE attacks_v3 (id INTEGER PRIMARY KEY AUTOINCREMENT,"
    " owner INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE,"
    " name TEXT NOT NULL, shared INTEGER NOT NULL DEFAULT 1 CHECK (shared IN (0, 1)),"
    " interp INTEGER NOT NULL CHECK (interp IN (0, 1)),"
    " poses BLOB NOT NULL CHECK (length(poses) = 72),"
    " updated_at INTEGER NOT NULL DEFAULT 0);"
    "INSERT INTO attacks_v3 (id, owner, name, shared, interp, poses, updated_at)"
    " SELECT id, owner, name, shared, interp, poses, updated_at FROM attacks;"
    "DROP TABLE attacks;"
    "ALTER TABLE attacks_v3 RENAME TO attacks;"
    "CREATE INDEX attacks_by_owner ON attacks (owner, id);"
    "CREATE INDEX attacks_by_shared ON attacks (shared, id);"
    "CREATE TABLE writes (player INTEGER NOT NULL REFERENCES players(id) ON DELETE CASCADE,"
    " write_id INTEGER NOT NULL CHECK (write_id > 0),"
    " request_hash BLOB NOT NULL CHECK (length(request_hash) = 16),"
    " reply BLOB NOT NULL, PRIMARY KEY (player, write_id));";

static int db_migrate_to_3(Db *db, Err *e)
{
    return db_exec(db, db_schema_v3, e, "schema 3");
}

/* Version 4: matches as fightd plays them. Each row is written when the
 * match begins (live 1, the loadouts and options in a replay of no ticks) and
 * again when it ends (the result and the whole replay); the fighters' names
 * as they were (a bot has no player row); match ids never used twice. No
 * fightd before it wrote a match, so the copy of schema 2's rows only keeps
 * what such a row could say: its winner 0 (none), 1 or 2 becomes -1, 0 or 1. */
static const char db_schema_v4[] =
    "CREATE TABLE matches_v4 (id INTEGER PRIMARY KEY AUTOINCREMENT,"
    " player_a INTEGER REFERENCES players(id) ON DELETE SET NULL,"
    " player_b INTEGER REFERENCES players(id) ON DELETE SET NULL,"
    " name_a TEXT NOT NULL, name_b TEXT NOT NULL,"
    " live INTEGER NOT NULL DEFAULT 0 CHECK (live IN (0, 1)),"
    " winner INTEGER NOT NULL DEFAULT -1 CHECK (winner BETWEEN -1 AND 1),"
    " outcome INTEGER NOT NULL DEFAULT 2 CHECK (outcome BETWEEN 0 AND 2),"
    " reason INTEGER NOT NULL DEFAULT 3 CHECK (reason BETWEEN 0 AND 3),"
    " rounds_a INTEGER NOT NULL DEFAULT 0 CHECK (rounds_a BETWEEN 0 AND 5),"
    " rounds_b INTEGER NOT NULL DEFAULT 0 CHECK (rounds_b BETWEEN 0 AND 5),"
    " started_at INTEGER NOT NULL, ended_at INTEGER NOT NULL DEFAULT 0,"
    " ticks INTEGER NOT NULL DEFAULT 0 CHECK (ticks >= 0),"
    " worst_late_us INTEGER NOT NULL DEFAULT 0 CHECK (worst_late_us >= 0),"
    " sim_version INTEGER NOT NULL, final_hash INTEGER NOT NULL DEFAULT 0,"
    " replay BLOB NOT NULL);"
    "INSERT INTO matches_v4 (id, player_a, player_b, name_a, name_b, winner, outcome, reason,"
    " started_at, ended_at, sim_version, final_hash, replay)"
    " SELECT m.id, m.player_a, m.player_b, coalesce(pa.name, '?'), coalesce(pb.name, '?'),"
    " CASE m.winner WHEN 1 THEN 0 WHEN 2 THEN 1 ELSE -1 END, 0, 3, m.started_at, m.ended_at,"
    " m.sim_version, m.final_hash, m.replay"
    " FROM matches m LEFT JOIN players pa ON pa.id = m.player_a"
    " LEFT JOIN players pb ON pb.id = m.player_b;"
    "DROP TABLE matches;"
    "ALTER TABLE matches_v4 RENAME TO matches;"
    "CREATE INDEX matches_by_player_a ON matches (player_a, id);"
    "CREATE INDEX matches_by_player_b ON matches (player_b, id);";

static int db_migrate_to_4(Db *db, Err *e)
{
    return db_exec(db, db_schema_v4, e, "schema 4");
}

/* Version 5: a match that uses a private attack (in either fighter's loadout,
 * as copied into the match) is its players' alone, so each row says whether
 * it does; fightd sets it when the match begins. What an older row used is
 * read from its replay, which holds both loadouts as played: the match is
 * public only when every attack of it is, byte for byte, a shared attack of
 * that fighter's player now, or, for a fighter with no player (a server bot),
 * a stock attack. Anything else (an attack private now, edited or deleted
 * since, a replay that does not decode) stays private: what cannot be shown
 * to be public is hidden. */
static const char db_schema_v5[] =
    "ALTER TABLE matches ADD COLUMN uses_private INTEGER NOT NULL DEFAULT 1"
    " CHECK (uses_private IN (0, 1));"
    "CREATE TEMP TABLE public_matches (id INTEGER PRIMARY KEY);";

static const char db_schema_v5_finish[] =
    "UPDATE matches SET uses_private = 0 WHERE id IN (SELECT id FROM temp.public_matches);"
    "DROP TABLE temp.public_matches;";

/* The 72 bytes of an attack's poses, as the attacks table keeps them. */
static void db_poses(const Attack *a, uint8_t poses[PROTO_POSE_BYTES])
{
    proto_pose_pack(&a->start, &a->end, poses);
}

/* Is a, as a replay holds it, one anybody may see: a shared attack of player
 * (shared: the statement looking for one), or with no player a stock one? */
static int db_attack_public(sqlite3_stmt *shared, const Loadout *stock, int has_player,
                            int64_t player, const Attack *a)
{
    uint8_t poses[PROTO_POSE_BYTES], other[PROTO_POSE_BYTES];
    db_poses(a, poses);
    if (!has_player) {
        for (int i = 0; i < stock->count; i++) {
            db_poses(&stock->attack[i], other);
            if (strcmp(stock->attack[i].name, a->name) == 0 &&
                stock->attack[i].interp == a->interp && memcmp(poses, other, sizeof poses) == 0)
                return 1;
        }
        return 0;
    }
    sqlite3_reset(shared);
    sqlite3_bind_int64(shared, 1, player);
    sqlite3_bind_text(shared, 2, a->name, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(shared, 3, (int)a->interp);
    sqlite3_bind_blob(shared, 4, poses, sizeof poses, SQLITE_TRANSIENT);
    return sqlite3_step(shared) == SQLITE_ROW;
}

static int db_migrate_to_5(Db *db, Err *e)
{
    int rc = db_exec(db, db_schema_v5, e, "schema 5");
    if (rc)
        return rc;
    Replay *r = mem_alloc(sizeof *r);
    Loadout stock;
    Err ignored;
    if (!r)
        return err_set(e, ERR_NOMEM, "%s: migration to schema 5: out of memory", db->path);
    if (stock_loadout(&db->rig, &stock, &ignored))
        stock.count = 0; /* then no bot's match is shown to be public */
    sqlite3_stmt *rd = NULL, *shared = NULL, *mark = NULL;
    if (sqlite3_prepare_v2(db->sql, "SELECT id, player_a, player_b, replay FROM matches", -1, &rd,
                           NULL) != SQLITE_OK ||
        sqlite3_prepare_v2(db->sql,
                           "SELECT 1 FROM attacks WHERE owner = ?1 AND shared = 1 AND name = ?2"
                           " AND interp = ?3 AND poses = ?4 LIMIT 1",
                           -1, &shared, NULL) != SQLITE_OK ||
        sqlite3_prepare_v2(db->sql, "INSERT INTO temp.public_matches (id) VALUES (?1)", -1, &mark,
                           NULL) != SQLITE_OK) {
        rc = db_fail(db, e, "migration to 5");
        goto done;
    }
    int step;
    while ((step = sqlite3_step(rd)) == SQLITE_ROW) {
        const uint8_t *blob = sqlite3_column_blob(rd, 3);
        size_t len = (size_t)sqlite3_column_bytes(rd, 3);
        if (!blob || replay_decode(blob, len, r, &ignored))
            continue; /* private */
        int open = 1;
        for (int f = 0; f < MATCH_FIGHTERS && open; f++) {
            int has_player = sqlite3_column_type(rd, 1 + f) != SQLITE_NULL;
            int64_t player = sqlite3_column_int64(rd, 1 + f);
            for (int i = 0; i < r->loadout[f].count && open; i++)
                open = db_attack_public(shared, &stock, has_player, player,
                                        &r->loadout[f].attack[i]);
        }
        if (!open)
            continue;
        sqlite3_reset(mark);
        sqlite3_bind_int64(mark, 1, sqlite3_column_int64(rd, 0));
        if (sqlite3_step(mark) != SQLITE_DONE) {
            rc = db_fail(db, e, "migration to 5: marking a public match");
            goto done;
        }
    }
    if (step != SQLITE_DONE)
        rc = db_fail(db, e, "migration to 5: reading matches");
done:
    sqlite3_finalize(rd);
    sqlite3_finalize(shared);
    sqlite3_finalize(mark);
    mem_free(r);
    return rc ? rc : db_exec(db, db_schema_v5_finish, e, "schema 5");
}

/* ---- name keys ---- */

/* A stored player's name keys. A name that has none (not UTF-8: a row made
 * by hand) is its own key, after a byte no key starts with: unique as names
 * are, and like no other. */
static void db_stored_name_keys(Db *db, const char *name, DbNameKeys *k)
{
    if (db_name_keys(db->names, name, k, NULL)) {
        snprintf(k->fold, sizeof k->fold, "\x01%s", name);
        snprintf(k->shape, sizeof k->shape, "\x01%s", name);
    }
}

/* Makes every player's name keys into temp.name_keys (id, name, name_key
 * and shape_key, each unique). Two players whose names share a key: ERR_STATE
 * naming the first such pair (escaped, with their ids), how many more there
 * are, and how to rename one. */
static int db_players_keys(Db *db, Err *e)
{
    int rc = db_exec(db,
                     "DROP TABLE IF EXISTS temp.name_keys;"
                     "CREATE TEMP TABLE name_keys (id INTEGER PRIMARY KEY, name TEXT NOT NULL,"
                     " name_key TEXT NOT NULL UNIQUE, shape_key TEXT NOT NULL UNIQUE)",
                     e, "name keys");
    if (rc)
        return rc;
    sqlite3_stmt *rd = NULL, *wr = NULL, *other = NULL;
    if (sqlite3_prepare_v2(db->sql, "SELECT id, name FROM players ORDER BY id", -1, &rd, NULL) !=
            SQLITE_OK ||
        sqlite3_prepare_v2(db->sql,
                           "INSERT INTO temp.name_keys (id, name, name_key, shape_key)"
                           " VALUES (?1, ?2, ?3, ?4)",
                           -1, &wr, NULL) != SQLITE_OK ||
        sqlite3_prepare_v2(db->sql,
                           "SELECT id, name FROM temp.name_keys WHERE name_key = ?1"
                           " OR shape_key = ?2",
                           -1, &other, NULL) != SQLITE_OK) {
        rc = db_fail(db, e, "making name keys");
        goto done;
    }
    int step, pairs = 0;
    int64_t renamed = 0; /* the second of the first pair */
    char first[ERR_MSG_MAX] = "";
    while ((step = sqlite3_step(rd)) == SQLITE_ROW) {
        int64_t id = sqlite3_column_int64(rd, 0);
        const char *name = (const char *)sqlite3_column_text(rd, 1);
        if (!name)
            name = "";
        db_stored_name_keys(db, name, &db->keys);
        sqlite3_reset(wr);
        sqlite3_bind_int64(wr, 1, id);
        sqlite3_bind_text(wr, 2, name, -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(wr, 3, db->keys.fold, -1, SQLITE_STATIC);
        sqlite3_bind_text(wr, 4, db->keys.shape, -1, SQLITE_STATIC);
        int put = sqlite3_step(wr);
        if (put == SQLITE_DONE)
            continue;
        if ((put & 0xFF) != SQLITE_CONSTRAINT) {
            rc = db_fail(db, e, "making name keys");
            goto done;
        }
        if (pairs++)
            continue;
        sqlite3_reset(other);
        sqlite3_bind_text(other, 1, db->keys.fold, -1, SQLITE_STATIC);
        sqlite3_bind_text(other, 2, db->keys.shape, -1, SQLITE_STATIC);
        if (sqlite3_step(other) != SQLITE_ROW) {
            rc = db_fail(db, e, "making name keys");
            goto done;
        }
        char a[DB_NAME_QUOTED_MAX], b[DB_NAME_QUOTED_MAX];
        const char *was = (const char *)sqlite3_column_text(other, 1);
        snprintf(first, sizeof first,
                 "the players %s (id %lld) and %s (id %lld) have names that look alike",
                 db_name_quote(was ? was : "", a, sizeof a),
                 (long long)sqlite3_column_int64(other, 0), db_name_quote(name, b, sizeof b),
                 (long long)id);
        renamed = id;
    }
    if (step != SQLITE_DONE) {
        rc = db_fail(db, e, "making name keys");
        goto done;
    }
    if (pairs) {
        char more[64] = "";
        if (pairs > 1)
            snprintf(more, sizeof more, " (and %d more such pair%s)", pairs - 1,
                     pairs == 2 ? "" : "s");
        rc = err_set(e, ERR_STATE,
                     "%s: %s%s; names must read apart now (%s, Unicode TR39), so fightd does not "
                     "serve this file until one is renamed; nothing was changed. Rename one, e.g. "
                     "sqlite3 '%s' \"UPDATE players SET name = 'a new name' WHERE id = %lld\", and "
                     "start fightd again",
                     db->path, first, more, db_names_version(db->names), db->path,
                     (long long)renamed);
    }
done:
    sqlite3_finalize(rd);
    sqlite3_finalize(wr);
    sqlite3_finalize(other);
    return rc;
}

/* Records which ICU made the name keys. */
static int db_players_keys_made(Db *db, Err *e)
{
    sqlite3_stmt *st = NULL;
    int rc = ERR_OK;
    if (sqlite3_prepare_v2(db->sql,
                           "INSERT OR REPLACE INTO meta (name, value) VALUES ('name_keys', ?1)",
                           -1, &st, NULL) != SQLITE_OK)
        return db_fail(db, e, "recording the name keys' ICU");
    sqlite3_bind_text(st, 1, db_names_version(db->names), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(st) != SQLITE_DONE)
        rc = db_fail(db, e, "recording the name keys' ICU");
    sqlite3_finalize(st);
    return rc;
}

/* Version 6: each player's name keys (db_name.h: fold and shape), each
 * unique, so that names that look alike are one name; the keys of the
 * players already there are made here, and two that collide stop the
 * migration (db_players_keys). meta records which ICU made the keys. */
static const char db_schema_v6[] =
    "CREATE TABLE players_v6 (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE,"
    " created_at INTEGER NOT NULL DEFAULT 0,"
    " public_key BLOB CHECK (public_key IS NULL OR length(public_key) = 32),"
    " name_key TEXT NOT NULL UNIQUE, shape_key TEXT NOT NULL UNIQUE);"
    "CREATE TABLE meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);";

static const char db_schema_v6_finish[] =
    "INSERT INTO players_v6 (id, name, created_at, public_key, name_key, shape_key)"
    " SELECT p.id, p.name, p.created_at, p.public_key, k.name_key, k.shape_key FROM players p"
    " JOIN temp.name_keys k ON k.id = p.id;"
    "DROP TABLE players;"
    "ALTER TABLE players_v6 RENAME TO players;"
    "DROP TABLE temp.name_keys;";

static int db_migrate_to_6(Db *db, Err *e)
{
    int rc = db_exec(db, db_schema_v6, e, "schema 6");
    if (!rc)
        rc = db_players_keys(db, e);
    if (!rc)
        rc = db_exec(db, db_schema_v6_finish, e, "schema 6");
    if (!rc)
        rc = db_players_keys_made(db, e);
    return rc;
}

/* On a writable open of a current file: when another ICU made the name keys
 * (or none is recorded), makes them again, in one transaction; a collision
 * refuses the open as the migration does, and changes nothing. */
/* Which ICU made the name keys, into was ("" when none is recorded). */
static int db_players_keys_by(Db *db, char *was, size_t cap, Err *e)
{
    sqlite3_stmt *st = NULL;
    was[0] = '\0';
    if (sqlite3_prepare_v2(db->sql, "SELECT value FROM meta WHERE name = 'name_keys'", -1, &st,
                           NULL) != SQLITE_OK)
        return db_fail(db, e, "reading which ICU made the name keys");
    if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0))
        snprintf(was, cap, "%s", (const char *)sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    return ERR_OK;
}

static int db_rekey(Db *db, Err *e)
{
    char was[64];
    int rc = db_players_keys_by(db, was, sizeof was, e);
    if (rc || strcmp(was, db_names_version(db->names)) == 0)
        return rc;
    rc = db_exec(db, "BEGIN IMMEDIATE", e, "begin");
    if (rc)
        return rc;
    rc = db_players_keys(db, e);
    /* Every key out of the way first (no key starts with byte 2), so that no
     * row meets another's old key on the way. */
    if (!rc)
        rc = db_exec(db,
                     "UPDATE players SET name_key = char(2) || id, shape_key = char(2) || id;"
                     "UPDATE players SET"
                     " name_key = (SELECT name_key FROM temp.name_keys k WHERE k.id = players.id),"
                     " shape_key = (SELECT shape_key FROM temp.name_keys k"
                     " WHERE k.id = players.id);"
                     "DROP TABLE temp.name_keys;",
                     e, "making the name keys again");
    if (!rc)
        rc = db_players_keys_made(db, e);
    if (!rc)
        rc = db_exec(db, "COMMIT", e, "commit");
    if (rc) {
        db_exec(db, "ROLLBACK", NULL, "rollback");
        return rc;
    }
    size_t used = strlen(db->notice);
    snprintf(db->notice + used, sizeof db->notice - used,
             "%splayer name keys made again with %s (they were made with %s)", used ? "; " : "",
             db_names_version(db->names), was[0] ? was : "nothing recorded");
    return ERR_OK;
}

typedef struct DbMigration {
    int to;
    int (*run)(Db *db, Err *e);
} DbMigration;

static const DbMigration db_migrations[] = {{1, db_migrate_to_1}, {2, db_migrate_to_2},
                                            {3, db_migrate_to_3}, {4, db_migrate_to_4},
                                            {5, db_migrate_to_5}, {6, db_migrate_to_6}};

/* The steps a file needs run in one transaction with foreign keys off
 * (tables are rebuilt), each followed by foreign_key_check to prove the
 * result consistent: a step that fails (a look-alike pair of players at
 * schema 6) leaves the file exactly as it was, at its old version. */
static int db_migrate(Db *db, Err *e)
{
    int to = db->version;
    for (size_t i = 0; i < sizeof db_migrations / sizeof db_migrations[0]; i++)
        if (db_migrations[i].to > to)
            to = db_migrations[i].to;
    if (to == db->version)
        return ERR_OK;
    int rc = db_exec(db, "PRAGMA foreign_keys = OFF; BEGIN IMMEDIATE", e, "migration");
    if (rc)
        return rc;
    for (size_t i = 0; !rc && i < sizeof db_migrations / sizeof db_migrations[0]; i++) {
        const DbMigration *m = &db_migrations[i];
        if (db->version >= m->to)
            continue;
        rc = m->run(db, e);
        int bad = 0;
        sqlite3_stmt *st = NULL;
        if (!rc && sqlite3_prepare_v2(db->sql, "PRAGMA foreign_key_check", -1, &st, NULL) ==
                       SQLITE_OK)
            bad = sqlite3_step(st) == SQLITE_ROW;
        else if (!rc)
            rc = db_fail(db, e, "foreign_key_check");
        sqlite3_finalize(st);
        if (!rc && bad)
            rc = err_set(e, ERR_IO, "%s: migration to schema %d leaves dangling references",
                         db->path, m->to);
    }
    if (!rc) {
        char sql[64];
        snprintf(sql, sizeof sql, "PRAGMA user_version = %d", to);
        rc = db_exec(db, sql, e, "user_version");
    }
    if (!rc)
        rc = db_exec(db, "COMMIT", e, "migration commit");
    if (rc) {
        db_exec(db, "ROLLBACK", NULL, "rollback");
        db_exec(db, "PRAGMA foreign_keys = ON", NULL, "foreign_keys");
        return rc;
    }
    db->version = to;
    return db_exec(db, "PRAGMA foreign_keys = ON", e, "foreign_keys");
}

/* ---- open and close ---- */

/* Makes a side file's mode (the file, its -wal or -shm) owner-only if it is
 * not; records what was done in db->notice. SQLite gives -wal and -shm the
 * mode of the database file, so a file made 0600 keeps them 0600 too. */
static void db_tighten(Db *db, const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0 || !(st.st_mode & 077))
        return;
    unsigned was = (unsigned)(st.st_mode & 0777);
    size_t used = strlen(db->notice);
    if (chmod(path, st.st_mode & 0700) == 0)
        snprintf(db->notice + used, sizeof db->notice - used,
                 "%s%s was readable by other users (mode %04o): now %04o, as it holds player "
                 "credentials",
                 used ? "; " : "", path, was, (unsigned)(st.st_mode & 0700));
    else
        snprintf(db->notice + used, sizeof db->notice - used,
                 "%s%s is readable by other users (mode %04o) and fightd cannot change that "
                 "(%s): it holds player credentials, chmod 600 it",
                 used ? "; " : "", path, was, strerror(errno));
}

/* What is at path before SQLite sees it: a directory or a missing file gets
 * its own message; a file the server is to create is created here, 0600
 * whatever the umask, so its -wal and -shm are 0600 too. */
static int db_prepare_file(Db *db, const char *path, Err *e)
{
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return err_set(e, ERR_IO, "%s is a directory, not a database file", path);
        if (!S_ISREG(st.st_mode))
            return err_set(e, ERR_IO, "%s is not a regular file", path);
        if (!db->read_only) {
            static const char *const side[3] = {"", "-wal", "-shm"};
            for (int i = 0; i < 3; i++) {
                char p[sizeof db->path + 8];
                snprintf(p, sizeof p, "%s%s", path, side[i]);
                db_tighten(db, p);
            }
        }
        return ERR_OK;
    }
    if (errno != ENOENT)
        return err_set(e, ERR_IO, "%s: %s", path, strerror(errno));
    if (db->read_only)
        return err_set(e, ERR_IO, "%s does not exist", path);
    int fd = open(path, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    int err = errno;
    if (fd < 0 && err != EEXIST)
        return err_set(e, ERR_IO, "cannot create %s: %s%s", path, strerror(err),
                       err == ENOENT ? " (its folder does not exist)" : "");
    if (fd >= 0) {
        if (fchmod(fd, 0600) != 0) { /* the umask may have taken owner bits too */
            err = errno;
            close(fd);
            return err_set(e, ERR_IO, "cannot make %s 0600: %s", path, strerror(err));
        }
        close(fd);
    }
    return ERR_OK;
}

/* Is this Fight's file? Ours carries DB_APPLICATION_ID, or (from a fightd
 * before it was set) a schema version and the players and attacks tables. An
 * empty file (no tables, version 0) may become ours; anything else belongs to
 * someone else, and a read-only open refuses an empty file too. */
static int db_identify(Db *db, Err *e)
{
    int rc = db_pragma_int(db, "PRAGMA application_id", &db->app_id, e);
    if (rc)
        return rc;
    if (db->app_id == DB_APPLICATION_ID)
        return ERR_OK;
    if (db->app_id != 0)
        return err_set(e, ERR_INVALID,
                       "%s belongs to another program (SQLite application_id 0x%08X): not a "
                       "Fight database",
                       db->path, (unsigned)db->app_id);
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db->sql,
                           "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name", -1,
                           &st, NULL) != SQLITE_OK)
        return db_fail(db, e, "reading the schema");
    char names[160] = "";
    int tables = 0, fight = 0, step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(st, 0);
        if (!name)
            continue;
        fight += strcmp(name, "players") == 0 || strcmp(name, "attacks") == 0;
        size_t used = strlen(names);
        if (tables < 5)
            snprintf(names + used, sizeof names - used, "%s%s", tables ? ", " : "", name);
        else if (tables == 5)
            snprintf(names + used, sizeof names - used, ", ...");
        tables++;
    }
    sqlite3_finalize(st);
    if (step != SQLITE_DONE)
        return db_fail(db, e, "reading the schema");
    if (tables == 0 && db->version == 0) {
        if (db->read_only)
            return err_set(e, ERR_INVALID,
                           "%s is empty: not a Fight database yet (fightd makes one there when it "
                           "serves with --db %s)",
                           db->path, db->path);
        return ERR_OK;
    }
    if (db->version >= 1 && fight == 2)
        return ERR_OK;
    return err_set(e, ERR_INVALID,
                   "%s is an SQLite database but not Fight's (user_version %d, tables: %s): "
                   "fightd leaves it alone",
                   db->path, db->version, tables ? names : "none");
}

int db_open(Db **out, const char *path, const DbOptions *opt, Err *e)
{
    *out = NULL;
    if (sodium_init() < 0)
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    Db *db = mem_calloc(1, sizeof *db);
    if (!db)
        return err_set(e, ERR_NOMEM, "%s: out of memory", path);
    snprintf(db->path, sizeof db->path, "%s", path);
    db->read_only = opt && opt->read_only;
    int rc = rig_load_builtin(&db->rig, e);
    if (rc || (rc = db_names_open(&db->names, e)) || (rc = db_prepare_file(db, path, e)))
        goto fail;
    int flags = db->read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path, &db->sql, flags, NULL) != SQLITE_OK) {
        rc = db->sql ? db_fail(db, e, "cannot open")
                     : err_set(e, ERR_NOMEM, "%s: out of memory", path);
        goto fail;
    }
    sqlite3_extended_result_codes(db->sql, 1);
    sqlite3_busy_timeout(db->sql, DB_BUSY_TIMEOUT_MS);
    /* SQLite falls back to read-only on a file it may not write: say so before
     * anything else fails for that reason. */
    if (!db->read_only && sqlite3_db_readonly(db->sql, "main") == 1) {
        rc = err_set(e, ERR_IO, "%s: the file is read-only; fightd needs to write it", path);
        goto fail;
    }
    /* Reading the version is the first real access: a file that is not a
     * database fails here. */
    if ((rc = db_pragma_int(db, "PRAGMA user_version", &db->version, e)))
        goto fail;
    if (db->version > DB_SCHEMA_VERSION || db->version < 0) {
        rc = err_set(e, ERR_VERSION,
                     "%s: schema version %d is newer than this fightd's %d: use a newer fightd",
                     path, db->version, DB_SCHEMA_VERSION);
        goto fail;
    }
    /* Before anything writes to it: someone else's file stays as it is. */
    if ((rc = db_identify(db, e)))
        goto fail;
    if (!db->read_only) {
        int mode_ok = 0;
        sqlite3_stmt *st = NULL;
        if (sqlite3_prepare_v2(db->sql, "PRAGMA journal_mode = WAL", -1, &st, NULL) == SQLITE_OK &&
            sqlite3_step(st) == SQLITE_ROW)
            mode_ok = sqlite3_stricmp((const char *)sqlite3_column_text(st, 0), "wal") == 0;
        sqlite3_finalize(st);
        if (!mode_ok) {
            rc = db_fail(db, e, "cannot switch to WAL");
            goto fail;
        }
        db->wal = 1;
    }
    if ((rc = db_exec(db, "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON", e, "pragmas")))
        goto fail;
    if (opt && opt->max_pages > 0) {
        char sql[64];
        snprintf(sql, sizeof sql, "PRAGMA max_page_count = %ld", opt->max_pages);
        if ((rc = db_exec(db, sql, e, "max_page_count")))
            goto fail;
    }
    if (!db->read_only && ((rc = db_migrate(db, e)) || (rc = db_rekey(db, e))))
        goto fail;
    if (!db->read_only && db->app_id != DB_APPLICATION_ID) {
        char sql[64];
        snprintf(sql, sizeof sql, "PRAGMA application_id = %d", DB_APPLICATION_ID);
        if ((rc = db_exec(db, sql, e, "application_id")))
            goto fail;
        db->app_id = DB_APPLICATION_ID;
    }
    if (db->version == DB_SCHEMA_VERSION) {
        for (int s = 0; s < S_COUNT; s++)
            if (sqlite3_prepare_v3(db->sql, db_sql[s], -1, SQLITE_PREPARE_PERSISTENT, &db->stmt[s],
                                   NULL) != SQLITE_OK) {
                rc = db_fail(db, e, "preparing a statement");
                goto fail;
            }
    }
    *out = db;
    return ERR_OK;
fail:
    db_close(db);
    return rc;
}

const char *db_notice(Db *db)
{
    return db->notice;
}

int db_checkpoint(Db *db, Err *e)
{
    if (!db->wal || db->checkpointed)
        return ERR_OK;
    if (db->batch)
        return err_set(e, ERR_STATE, "%s: a transaction is open: commit it first", db->path);
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(db->sql, "PRAGMA wal_checkpoint(TRUNCATE)", -1, &st, NULL);
    int busy = 0;
    if (rc == SQLITE_OK && (rc = sqlite3_step(st)) == SQLITE_ROW) {
        busy = sqlite3_column_int(st, 0);
        rc = SQLITE_OK;
    }
    char why[ERR_MSG_MAX];
    snprintf(why, sizeof why, "%s",
             busy ? "another connection is reading it" : sqlite3_errmsg(db->sql));
    sqlite3_finalize(st);
    if (rc == SQLITE_OK && !busy) {
        /* Back to rollback-journal mode: at rest the file needs no -shm beside
         * it, so a read-only copy can be checked. */
        if (sqlite3_prepare_v2(db->sql, "PRAGMA journal_mode = DELETE", -1, &st, NULL) ==
                SQLITE_OK &&
            sqlite3_step(st) == SQLITE_ROW &&
            sqlite3_stricmp((const char *)sqlite3_column_text(st, 0), "delete") == 0)
            db->checkpointed = 1;
        else
            snprintf(why, sizeof why, "%s", sqlite3_errmsg(db->sql));
        sqlite3_finalize(st);
    }
    if (db->checkpointed)
        return ERR_OK;
    return err_set(e, ERR_IO,
                   "%s: the write-ahead log could not be folded into the file (%s): the last "
                   "writes are safe in %s-wal, which the next open replays",
                   db->path, why, db->path);
}

void db_close(Db *db)
{
    if (!db)
        return;
    if (db->batch)
        db_rollback(db);
    for (int s = 0; s < S_COUNT; s++)
        sqlite3_finalize(db->stmt[s]);
    if (db->sql)
        db_checkpoint(db, NULL);
    sqlite3_close(db->sql);
    db_names_close(db->names);
    mem_free(db);
}

int db_schema_version(Db *db)
{
    return db->version;
}

/* ---- transactions ---- */

int db_begin(Db *db, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    if (db->batch)
        return ERR_OK;
    if ((rc = db_run(db, S_BEGIN, e, "begin")))
        return rc;
    db->batch = 1;
    return ERR_OK;
}

int db_commit(Db *db, Err *e)
{
    if (!db->batch)
        return ERR_OK;
    db->batch = 0;
    if (db->batch_lost) {
        db->batch_lost = 0;
        return err_set(e, ERR_IO, "%s: the transaction was rolled back (%s)", db->path,
                       db->batch_err);
    }
    int rc = db_run(db, S_COMMIT, e, "commit");
    if (rc && !sqlite3_get_autocommit(db->sql))
        db_run(db, S_ROLLBACK, NULL, "rollback");
    return rc;
}

void db_rollback(Db *db)
{
    if (db->batch && !sqlite3_get_autocommit(db->sql))
        db_run(db, S_ROLLBACK, NULL, "rollback");
    db->batch = 0;
    db->batch_lost = 0;
}

int db_in_transaction(Db *db)
{
    return db->batch;
}

/* ---- players ---- */

_Static_assert(PROTO_KEY_BYTES == 32, "schema 3 checks public keys of 32 bytes");
_Static_assert(DB_REQUEST_HASH_BYTES == 16, "schema 3 checks request hashes of 16 bytes");

/* A text column of row id (an attack's, a player's: kind) into out[0..cap]. */
static int db_text_column(sqlite3_stmt *st, int col, char *out, size_t cap, const char *what,
                          const char *kind, int64_t id, const char *path, Err *e)
{
    const unsigned char *s = sqlite3_column_text(st, col);
    size_t n = (size_t)sqlite3_column_bytes(st, col);
    if (sqlite3_column_type(st, col) != SQLITE_TEXT || !s || n > cap || memchr(s, 0, n))
        return err_set(e, ERR_INVALID, "%s: %s %lld: the %s is not a text of at most %zu bytes",
                       path, kind, (long long)id, what, cap);
    memcpy(out, s, n);
    out[n] = '\0';
    return ERR_OK;
}

/* The row of the player named name (keys NULL), or of one whose name looks
 * like it (a name key in common; the player named name itself first): 1 with
 * its id, its key (has_key 0 for a player from before keys) and, when found
 * is not NULL, its name; 0 when there is none, or an error. */
static int db_player_row(Db *db, const char *name, const DbNameKeys *keys, int64_t *id,
                         uint8_t key[PROTO_KEY_BYTES], int *has_key, char *found, Err *e)
{
    sqlite3_stmt *st = db_stmt(db, keys ? S_PLAYER_BY_KEY : S_PLAYER_BY_NAME);
    if (keys) {
        sqlite3_bind_text(st, 1, keys->fold, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, keys->shape, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 3, name, -1, SQLITE_STATIC);
    } else {
        sqlite3_bind_text(st, 1, name, -1, SQLITE_STATIC);
    }
    int step = sqlite3_step(st), rc = 0;
    if (step == SQLITE_ROW) {
        *id = sqlite3_column_int64(st, 0);
        *has_key = sqlite3_column_type(st, 1) != SQLITE_NULL;
        if (*has_key && sqlite3_column_bytes(st, 1) != PROTO_KEY_BYTES)
            rc = err_set(e, ERR_INVALID, "%s: player %lld has a corrupt public key", db->path,
                         (long long)*id);
        else if (*has_key)
            memcpy(key, sqlite3_column_blob(st, 1), PROTO_KEY_BYTES);
        if (!rc && found)
            rc = db_text_column(st, 2, found, PROTO_MAX_NAME, "name", "player", *id, db->path,
                                e);
        if (!rc)
            rc = 1;
    } else if (step != SQLITE_DONE) {
        rc = db_fail(db, e, "looking up a player");
    }
    sqlite3_reset(st);
    return rc;
}

int db_player_name_check(Db *db, const char *name, Err *e)
{
    int rc = text_check_name(name, PROTO_MAX_NAME, "player name", e);
    return rc ? rc : db_name_check(db->names, name, "player name", e);
}

int db_player_register(Db *db, const char *name, const uint8_t key[PROTO_KEY_BYTES], int64_t *id,
                       int *created, Err *e)
{
    *created = 0;
    DbNameKeys *keys = &db->keys;
    int rc = db_player_name_check(db, name, e);
    if (rc || (rc = db_name_keys(db->names, name, keys, e)) || (rc = db_write_begin(db, e)))
        return rc;
    uint8_t stored[PROTO_KEY_BYTES];
    char found_name[PROTO_MAX_NAME + 1];
    int has_key = 0;
    int found = db_player_row(db, name, keys, id, stored, &has_key, found_name, e);
    if (found < 0) {
        rc = found;
    } else if (found && strcmp(found_name, name) != 0) {
        /* Player names are public (lists show them), so naming the other
         * one leaks nothing; both quoted so that they read apart. */
        char a[DB_NAME_QUOTED_MAX], b[DB_NAME_QUOTED_MAX];
        rc = err_set(e, ERR_STATE, "the player name %s looks like %s, a player's name already",
                     db_name_quote(name, a, sizeof a), db_name_quote(found_name, b, sizeof b));
    } else if (found && !has_key) {
        rc = err_set(e, ERR_STATE,
                     "the player name \"%s\" is taken: it belongs to a player from before keys "
                     "(protocol 1), who can no longer log in",
                     name);
    } else if (found) {
        /* The same key again is the same player: a lost reply is repaired by
         * asking again. The key is public, so comparing it leaks nothing. */
        if (memcmp(stored, key, PROTO_KEY_BYTES) != 0)
            rc = err_set(e, ERR_STATE, "the player name \"%s\" is taken by another key", name);
    } else {
        sqlite3_stmt *st = db_stmt(db, S_PLAYER_INSERT);
        sqlite3_bind_text(st, 1, name, -1, SQLITE_STATIC);
        sqlite3_bind_blob(st, 2, key, PROTO_KEY_BYTES, SQLITE_STATIC);
        sqlite3_bind_int64(st, 3, (sqlite3_int64)time(NULL));
        sqlite3_bind_text(st, 4, keys->fold, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 5, keys->shape, -1, SQLITE_STATIC);
        if (sqlite3_step(st) == SQLITE_DONE) {
            *id = sqlite3_last_insert_rowid(db->sql);
            *created = 1;
        } else {
            rc = db_fail(db, e, "registering a player");
        }
        sqlite3_reset(st);
    }
    rc = db_write_end(db, rc, e);
    if (rc)
        *created = 0;
    return rc;
}

int db_player_key(Db *db, const char *name, uint8_t key[PROTO_KEY_BYTES], int64_t *id, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    int has_key = 0;
    int found = db_player_row(db, name, NULL, id, key, &has_key, NULL, e);
    if (found < 0)
        return found;
    if (!found)
        return err_set(e, ERR_NOTFOUND, "there is no player \"%s\" on this server", name);
    if (!has_key)
        return err_set(e, ERR_DENIED,
                       "player \"%s\" is from before keys (protocol 1) and has no key: nobody "
                       "can log in as it",
                       name);
    return ERR_OK;
}

/* ---- remembered writes ---- */

int db_write_find(Db *db, const DbWriteKey *k, uint8_t *reply, size_t cap, size_t *len, Err *e)
{
    *len = 0;
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_WRITE_FIND);
    sqlite3_bind_int64(st, 1, k->player);
    sqlite3_bind_int64(st, 2, (sqlite3_int64)k->write_id);
    int step = sqlite3_step(st);
    if (step == SQLITE_ROW) {
        size_t n = (size_t)sqlite3_column_bytes(st, 1);
        if (sqlite3_column_bytes(st, 0) != DB_REQUEST_HASH_BYTES || n == 0 || n > cap)
            rc = err_set(e, ERR_INVALID, "%s: the answer to write %llu of player %lld is corrupt",
                         db->path, (unsigned long long)k->write_id, (long long)k->player);
        else if (memcmp(sqlite3_column_blob(st, 0), k->request_hash, DB_REQUEST_HASH_BYTES) != 0)
            rc = err_set(e, ERR_STATE,
                         "write id %llu was already used for another request: a retry repeats "
                         "its request exactly, a new request takes a new id",
                         (unsigned long long)k->write_id);
        else {
            memcpy(reply, sqlite3_column_blob(st, 1), n);
            *len = n;
        }
    } else if (step != SQLITE_DONE) {
        rc = db_fail(db, e, "looking up a write");
    }
    sqlite3_reset(st);
    return rc;
}

int db_request_begin(Db *db, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    if (db->read_only)
        return err_set(e, ERR_DENIED, "%s: opened read-only", db->path);
    if (db->request)
        return err_set(e, ERR_STATE, "%s: a request is already open", db->path);
    if ((rc = db_run(db, S_REQ_SAVEPOINT, e, "savepoint")))
        return rc;
    db->request = 1;
    return ERR_OK;
}

int db_request_end(Db *db, int rc, const DbWriteKey *k, const uint8_t *reply, size_t len, Err *e)
{
    if (!db->request)
        return rc ? rc : err_set(e, ERR_STATE, "%s: no request is open", db->path);
    db->request = 0;
    /* SQLite may have rolled the whole transaction back on its own (a full
     * disk): then the request's scope is gone with it. */
    if (sqlite3_get_autocommit(db->sql)) {
        if (!rc)
            rc = err_set(e, ERR_IO, "%s: the transaction was rolled back", db->path);
        return db_savepoint_end(db, rc, S_REQ_RELEASE, S_REQ_ROLLBACK_TO, db->batch, e);
    }
    if (rc == ERR_OK) {
        sqlite3_stmt *st = db_stmt(db, S_WRITE_INSERT);
        sqlite3_bind_int64(st, 1, k->player);
        sqlite3_bind_int64(st, 2, (sqlite3_int64)k->write_id);
        sqlite3_bind_blob(st, 3, k->request_hash, DB_REQUEST_HASH_BYTES, SQLITE_STATIC);
        sqlite3_bind_blob(st, 4, reply, (int)len, SQLITE_STATIC);
        rc = db_run(db, S_WRITE_INSERT, e, "remembering a write");
        if (!rc) {
            st = db_stmt(db, S_WRITE_PRUNE);
            sqlite3_bind_int64(st, 1, k->player);
            sqlite3_bind_int(st, 2, DB_WRITES_KEPT);
            rc = db_run(db, S_WRITE_PRUNE, e, "forgetting old writes");
        }
    }
    return db_savepoint_end(db, rc, S_REQ_RELEASE, S_REQ_ROLLBACK_TO, db->batch, e);
}

/* ---- attacks ---- */

/* Reads DB_ATTACK_COLUMNS into out and checks it by the same rules as a save. */
static int db_row_attack(Db *db, sqlite3_stmt *st, DbAttack *out, Err *e)
{
    memset(out, 0, sizeof *out);
    out->id = sqlite3_column_int64(st, 0);
    out->owner_id = sqlite3_column_int64(st, 1);
    int rc;
    if (sqlite3_column_type(st, 2) == SQLITE_NULL)
        return err_set(e, ERR_INVALID, "%s: attack %lld: owner %lld does not exist", db->path,
                       (long long)out->id, (long long)out->owner_id);
    if ((rc = db_text_column(st, 2, out->owner, PROTO_MAX_NAME, "owner's name", "attack", out->id,
                             db->path, e)) ||
        (rc = db_text_column(st, 4, out->attack.name, ATTACK_NAME_MAX, "name", "attack", out->id,
                             db->path, e)))
        return rc;
    int shared = sqlite3_column_int(st, 3), interp = sqlite3_column_int(st, 5);
    if ((shared != 0 && shared != 1) || (interp != INTERP_SLERP && interp != INTERP_NLERP))
        return err_set(e, ERR_INVALID, "%s: attack %lld: shared %d or interp %d is not 0 or 1",
                       db->path, (long long)out->id, shared, interp);
    out->shared = shared;
    out->attack.interp = interp == INTERP_NLERP ? INTERP_NLERP : INTERP_SLERP;
    if (sqlite3_column_type(st, 6) != SQLITE_BLOB ||
        sqlite3_column_bytes(st, 6) != PROTO_POSE_BYTES)
        return err_set(e, ERR_INVALID, "%s: attack %lld: poses are not a %d-byte blob", db->path,
                       (long long)out->id, PROTO_POSE_BYTES);
    uint8_t poses[PROTO_POSE_BYTES];
    memcpy(poses, sqlite3_column_blob(st, 6), PROTO_POSE_BYTES);
    if ((rc = proto_pose_unpack(poses, &out->attack.start, &out->attack.end, e)) ||
        (rc = attack_check(&db->rig, &out->attack, e))) {
        err_prefix(e, "%s: attack %lld is corrupt", db->path, (long long)out->id);
        return ERR_INVALID;
    }
    return ERR_OK;
}

/* Whether attack id is owner's (its privacy into *shared, may be NULL):
 * ERR_NOTFOUND when there is none or it is another player's private attack,
 * in the same words, so that a private attack does not exist for anyone else;
 * ERR_DENIED for another player's shared one, which everyone can see anyway. */
static int db_attack_owned(Db *db, int64_t owner, int64_t id, int *shared, Err *e)
{
    sqlite3_stmt *st = db_stmt(db, S_ATTACK_OWNER);
    sqlite3_bind_int64(st, 1, id);
    int step = sqlite3_step(st);
    int rc = ERR_OK;
    if (step != SQLITE_ROW && step != SQLITE_DONE)
        rc = db_fail(db, e, "looking up an attack");
    else if (step == SQLITE_DONE ||
             (sqlite3_column_int64(st, 0) != owner && sqlite3_column_int(st, 1) != 1))
        rc = err_set(e, ERR_NOTFOUND, "there is no attack %lld", (long long)id);
    else if (sqlite3_column_int64(st, 0) != owner)
        rc = err_set(e, ERR_DENIED, "attack %lld belongs to another player", (long long)id);
    else if (shared)
        *shared = sqlite3_column_int(st, 1) == 1;
    sqlite3_reset(st);
    return rc;
}

/* ERR_STATE when owner has an attack other than id (0: none) named name. */
static int db_attack_name_free(Db *db, int64_t owner, const char *name, int64_t id, Err *e)
{
    sqlite3_stmt *st = db_stmt(db, S_ATTACK_NAMED);
    sqlite3_bind_int64(st, 1, owner);
    sqlite3_bind_text(st, 2, name, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 3, id);
    int step = sqlite3_step(st), rc = ERR_OK;
    if (step == SQLITE_ROW)
        rc = err_set(e, ERR_STATE, "you already have an attack named \"%s\" (attack %lld)", name,
                     (long long)sqlite3_column_int64(st, 0));
    else if (step != SQLITE_DONE)
        rc = db_fail(db, e, "looking up an attack's name");
    sqlite3_reset(st);
    return rc;
}

static int db_attack_count(Db *db, int64_t owner, int *count, Err *e)
{
    sqlite3_stmt *st = db_stmt(db, S_ATTACK_COUNT);
    sqlite3_bind_int64(st, 1, owner);
    int rc = ERR_OK;
    if (sqlite3_step(st) == SQLITE_ROW)
        *count = sqlite3_column_int(st, 0);
    else
        rc = db_fail(db, e, "counting attacks");
    sqlite3_reset(st);
    return rc;
}

int db_attack_save(Db *db, int64_t owner, int privacy, const Attack *a, int64_t *id,
                   int *shared_out, Err *e)
{
    int rc = attack_check(&db->rig, a, e);
    if (rc || (rc = db_write_begin(db, e)))
        return rc;
    int count = 0, was_shared = 1;
    if (*id > 0) {
        rc = db_attack_owned(db, owner, *id, &was_shared, e);
    } else if (!(rc = db_attack_count(db, owner, &count, e)) &&
               count >= DB_MAX_ATTACKS_PER_PLAYER) {
        rc = err_set(e, ERR_LIMIT, "a player keeps at most %d attacks: delete one first",
                     DB_MAX_ATTACKS_PER_PLAYER);
    }
    if (!rc)
        rc = db_attack_name_free(db, owner, a->name, *id > 0 ? *id : 0, e);
    int shared = privacy == DB_KEEP_PRIVACY ? was_shared : privacy != 0;
    if (!rc) {
        uint8_t poses[PROTO_POSE_BYTES];
        proto_pose_pack(&a->start, &a->end, poses);
        sqlite3_stmt *st = db_stmt(db, *id > 0 ? S_ATTACK_UPDATE : S_ATTACK_INSERT);
        sqlite3_bind_int64(st, 1, *id > 0 ? *id : owner);
        sqlite3_bind_text(st, 2, a->name, -1, SQLITE_STATIC);
        sqlite3_bind_int(st, 3, shared);
        sqlite3_bind_int(st, 4, (int)a->interp);
        sqlite3_bind_blob(st, 5, poses, sizeof poses, SQLITE_STATIC);
        sqlite3_bind_int64(st, 6, (sqlite3_int64)time(NULL));
        if (sqlite3_step(st) != SQLITE_DONE)
            rc = db_fail(db, e, "saving an attack");
        else if (*id <= 0)
            *id = sqlite3_last_insert_rowid(db->sql);
        sqlite3_reset(st);
    }
    if (shared_out)
        *shared_out = shared;
    return db_write_end(db, rc, e);
}

int db_attack_put(Db *db, int64_t owner, int shared, const Attack *a, int64_t *id, Err *e)
{
    return db_attack_save(db, owner, shared, a, id, NULL, e);
}

int db_attack_get(Db *db, int64_t id, DbAttack *out, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_ATTACK_GET);
    sqlite3_bind_int64(st, 1, id);
    int step = sqlite3_step(st);
    if (step == SQLITE_ROW)
        rc = db_row_attack(db, st, out, e);
    else if (step == SQLITE_DONE)
        rc = err_set(e, ERR_NOTFOUND, "there is no attack %lld", (long long)id);
    else
        rc = db_fail(db, e, "reading an attack");
    sqlite3_reset(st);
    return rc;
}

int db_attack_list(Db *db, int64_t viewer, int which, int64_t after, int limit, DbAttackPage *out,
                   Err *e)
{
    out->count = 0;
    out->next_after = 0;
    out->skipped = 0;
    out->skipped_msg[0] = '\0';
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    if (limit < 1 || limit > PROTO_LIST_MAX)
        return err_set(e, ERR_LIMIT, "a page holds 1 to %d attacks, not %d", PROTO_LIST_MAX, limit);
    sqlite3_stmt *st = db_stmt(db, which == PROTO_LIST_MINE ? S_LIST_MINE : S_LIST_SHARED);
    sqlite3_bind_int64(st, 1, viewer);
    sqlite3_bind_int64(st, 2, after);
    /* Rows are read until the page is full and one more sound row says that a
     * next page exists; the index walks them in id order. */
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        DbAttack spare, *a = out->count < limit ? &out->attack[out->count] : &spare;
        Err row_err;
        if (db_row_attack(db, st, a, &row_err)) {
            if (out->skipped++ == 0)
                snprintf(out->skipped_msg, sizeof out->skipped_msg, "%s", row_err.msg);
            continue;
        }
        if (out->count == limit) {
            out->next_after = out->attack[limit - 1].id;
            break;
        }
        out->count++;
    }
    if (step != SQLITE_ROW && step != SQLITE_DONE)
        rc = db_fail(db, e, "listing attacks");
    sqlite3_reset(st);
    return rc;
}

int db_attack_delete(Db *db, int64_t owner, int64_t id, Err *e)
{
    int rc = db_write_begin(db, e);
    if (rc)
        return rc;
    if (!(rc = db_attack_owned(db, owner, id, NULL, e))) {
        sqlite3_stmt *st = db_stmt(db, S_ATTACK_DELETE);
        sqlite3_bind_int64(st, 1, id);
        rc = db_run(db, S_ATTACK_DELETE, e, "deleting an attack");
    }
    return db_write_end(db, rc, e);
}

/* ---- loadouts ---- */

int db_loadout_set(Db *db, int64_t player, const int64_t *ids, int n, Err *e)
{
    if (n < 0 || n > PROTO_LOADOUT_MAX)
        return err_set(e, ERR_LIMIT, "a loadout holds at most %d attacks, not %d",
                       PROTO_LOADOUT_MAX, n);
    int rc = db_write_begin(db, e);
    if (rc)
        return rc;
    for (int i = 0; !rc && i < n; i++)
        if ((rc = db_attack_owned(db, player, ids[i], NULL, e)))
            err_prefix(e, "loadout slot %d", i + 1);
    if (!rc) {
        sqlite3_bind_int64(db_stmt(db, S_LOADOUT_CLEAR), 1, player);
        rc = db_run(db, S_LOADOUT_CLEAR, e, "clearing a loadout");
    }
    for (int i = 0; !rc && i < n; i++) {
        sqlite3_stmt *st = db_stmt(db, S_LOADOUT_INSERT);
        sqlite3_bind_int64(st, 1, player);
        sqlite3_bind_int(st, 2, i);
        sqlite3_bind_int64(st, 3, ids[i]);
        rc = db_run(db, S_LOADOUT_INSERT, e, "saving a loadout");
    }
    return db_write_end(db, rc, e);
}

int db_loadout_get(Db *db, int64_t player, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e)
{
    *n = 0;
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_LOADOUT_GET);
    sqlite3_bind_int64(st, 1, player);
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        if (*n == PROTO_LOADOUT_MAX) {
            rc = err_set(e, ERR_INVALID, "%s: player %lld has more than %d loadout slots", db->path,
                         (long long)player, PROTO_LOADOUT_MAX);
            break;
        }
        ids[(*n)++] = sqlite3_column_int64(st, 0);
    }
    if (!rc && step != SQLITE_DONE && step != SQLITE_ROW)
        rc = db_fail(db, e, "reading a loadout");
    sqlite3_reset(st);
    return rc;
}

/* ---- matches ---- */

int db_match_next_id(Db *db, int64_t *id, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_NEXT);
    if (sqlite3_step(st) == SQLITE_ROW)
        *id = sqlite3_column_int64(st, 0);
    else
        rc = db_fail(db, e, "finding the next match id");
    sqlite3_reset(st);
    return rc;
}

int db_match_close_live(Db *db, int *closed, Err *e)
{
    *closed = 0;
    int rc = db_write_begin(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_CLOSE_LIVE);
    sqlite3_bind_int64(st, 1, (sqlite3_int64)time(NULL));
    rc = db_run(db, S_MATCH_CLOSE_LIVE, e, "closing matches left live");
    if (!rc)
        *closed = sqlite3_changes(db->sql);
    return db_write_end(db, rc, e);
}

static void db_bind_player(sqlite3_stmt *st, int col, int64_t player)
{
    if (player > 0)
        sqlite3_bind_int64(st, col, player);
    else
        sqlite3_bind_null(st, col);
}

int db_match_put(Db *db, const DbMatch *m, const uint8_t *replay, size_t len, Err *e)
{
    if (m->id <= 0 || len == 0 || len > REPLAY_MAX_BYTES)
        return err_set(e, ERR_INVALID, "match %lld: id or replay of %zu bytes out of range",
                       (long long)m->id, len);
    int rc = db_write_begin(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_PUT);
    sqlite3_bind_int64(st, 1, m->id);
    db_bind_player(st, 2, m->player[0]);
    db_bind_player(st, 3, m->player[1]);
    sqlite3_bind_text(st, 4, m->name[0], -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 5, m->name[1], -1, SQLITE_STATIC);
    sqlite3_bind_int(st, 6, m->live ? 1 : 0);
    sqlite3_bind_int(st, 7, m->result.winner);
    sqlite3_bind_int(st, 8, m->result.outcome);
    sqlite3_bind_int(st, 9, m->result.reason);
    sqlite3_bind_int(st, 10, m->result.rounds_won[0]);
    sqlite3_bind_int(st, 11, m->result.rounds_won[1]);
    sqlite3_bind_int64(st, 12, m->started_at);
    sqlite3_bind_int64(st, 13, m->ended_at);
    sqlite3_bind_int64(st, 14, m->ticks);
    sqlite3_bind_int64(st, 15, m->worst_late_us);
    sqlite3_bind_int(st, 16, m->sim_version);
    sqlite3_bind_int64(st, 17, (sqlite3_int64)m->final_hash); /* the bits, as a signed integer */
    sqlite3_bind_blob(st, 18, replay, (int)len, SQLITE_STATIC);
    sqlite3_bind_int(st, 19, m->uses_private ? 1 : 0);
    rc = db_run(db, S_MATCH_PUT, e, "storing a match");
    return db_write_end(db, rc, e);
}

/* Reads DB_MATCH_COLUMNS into out and checks them. */
static int db_row_match(Db *db, sqlite3_stmt *st, DbMatch *out, Err *e)
{
    memset(out, 0, sizeof *out);
    out->id = sqlite3_column_int64(st, 0);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        out->player[f] = sqlite3_column_int64(st, 1 + f);
        const unsigned char *s = sqlite3_column_text(st, 3 + f);
        size_t n = (size_t)sqlite3_column_bytes(st, 3 + f);
        if (sqlite3_column_type(st, 3 + f) != SQLITE_TEXT || !s || n > PROTO_MAX_FIGHTER ||
            memchr(s, 0, n))
            return err_set(e, ERR_INVALID,
                           "%s: match %lld: fighter %d's name is not a text of at most %d bytes",
                           db->path, (long long)out->id, f, PROTO_MAX_FIGHTER);
        memcpy(out->name[f], s, n);
        out->name[f][n] = '\0';
    }
    out->live = sqlite3_column_int(st, 5);
    int winner = sqlite3_column_int(st, 6), outcome = sqlite3_column_int(st, 7),
        reason = sqlite3_column_int(st, 8), ra = sqlite3_column_int(st, 9),
        rb = sqlite3_column_int(st, 10);
    sqlite3_int64 ticks = sqlite3_column_int64(st, 13), late = sqlite3_column_int64(st, 14),
                  bytes = sqlite3_column_int64(st, 17);
    out->uses_private = sqlite3_column_int(st, 18);
    if ((out->live != 0 && out->live != 1) || (out->uses_private != 0 && out->uses_private != 1) || winner < -1 || winner > 1 || outcome < 0 ||
        outcome > PROTO_OUTCOME_UNFINISHED || reason < 0 || reason > PROTO_END_NONE || ra < 0 ||
        ra > MATCH_MAX_ROUNDS || rb < 0 || rb > MATCH_MAX_ROUNDS || ticks < 0 ||
        ticks > MATCH_MAX_TICKS || late < 0 || late > UINT32_MAX || bytes < 1 ||
        bytes > REPLAY_MAX_BYTES)
        return err_set(e, ERR_INVALID,
                       "%s: match %lld: a field is out of its range (live %d, winner %d, outcome "
                       "%d, reason %d, rounds %d-%d, ticks %lld, replay %lld bytes)",
                       db->path, (long long)out->id, out->live, winner, outcome, reason, ra, rb,
                       (long long)ticks, (long long)bytes);
    out->result.winner = (int8_t)winner;
    out->result.outcome = (uint8_t)outcome;
    out->result.reason = (uint8_t)reason;
    out->result.rounds_won[0] = (uint8_t)ra;
    out->result.rounds_won[1] = (uint8_t)rb;
    out->started_at = sqlite3_column_int64(st, 11);
    out->ended_at = sqlite3_column_int64(st, 12);
    out->ticks = (uint32_t)ticks;
    out->worst_late_us = (uint32_t)late;
    out->sim_version = sqlite3_column_int(st, 15);
    out->final_hash = (uint64_t)sqlite3_column_int64(st, 16);
    out->replay_bytes = (uint32_t)bytes;
    return ERR_OK;
}

int db_match_get(Db *db, int64_t id, DbMatch *out, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_GET);
    sqlite3_bind_int64(st, 1, id);
    int step = sqlite3_step(st);
    if (step == SQLITE_ROW)
        rc = db_row_match(db, st, out, e);
    else if (step == SQLITE_DONE)
        rc = err_set(e, ERR_NOTFOUND, "there is no match %lld", (long long)id);
    else
        rc = db_fail(db, e, "reading a match");
    sqlite3_reset(st);
    return rc;
}

int db_match_visible(const DbMatch *m, int64_t viewer)
{
    return !m->uses_private || (viewer > 0 && (viewer == m->player[0] || viewer == m->player[1]));
}

int db_match_replay(Db *db, int64_t viewer, int64_t id, uint32_t offset, uint8_t *out, size_t cap,
                    uint32_t *total, uint32_t *n, Err *e)
{
    *total = *n = 0;
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_REPLAY);
    sqlite3_bind_int64(st, 1, id);
    sqlite3_bind_int64(st, 2, (sqlite3_int64)offset + 1); /* substr counts from 1 */
    sqlite3_bind_int64(st, 3, (sqlite3_int64)cap);
    int step = sqlite3_step(st);
    DbMatch who; /* what db_match_visible reads */
    memset(&who, 0, sizeof who);
    if (step == SQLITE_ROW) {
        who.uses_private = sqlite3_column_int(st, 3) != 0;
        who.player[0] = sqlite3_column_int64(st, 4);
        who.player[1] = sqlite3_column_int64(st, 5);
    }
    /* A match viewer may not see gets the words of one that never was. */
    if (step == SQLITE_DONE || (step == SQLITE_ROW && !db_match_visible(&who, viewer))) {
        rc = err_set(e, ERR_NOTFOUND, "there is no match %lld", (long long)id);
    } else if (step != SQLITE_ROW) {
        rc = db_fail(db, e, "reading a replay");
    } else if (sqlite3_column_int(st, 0) != 0) {
        rc = err_set(e, ERR_NOTFOUND,
                     "match %lld is being played: watch it, its replay is "
                     "stored when it ends",
                     (long long)id);
    } else {
        sqlite3_int64 len = sqlite3_column_int64(st, 1);
        const void *bytes = sqlite3_column_blob(st, 2);
        size_t got = (size_t)sqlite3_column_bytes(st, 2);
        if (len < 1 || len > REPLAY_MAX_BYTES || got > cap)
            rc = err_set(e, ERR_INVALID, "%s: match %lld: a replay of %lld bytes", db->path,
                         (long long)id, (long long)len);
        else if (offset > (uint64_t)len)
            rc = err_set(e, ERR_RANGE,
                         "offset %u is past the end of match %lld's replay (%lld "
                         "bytes)",
                         offset, (long long)id, (long long)len);
        else {
            if (got)
                memcpy(out, bytes, got);
            *total = (uint32_t)len;
            *n = (uint32_t)got;
        }
    }
    sqlite3_reset(st);
    return rc;
}

int db_match_list(Db *db, int64_t viewer, int mine, int64_t before, int limit, DbMatchPage *out,
                  Err *e)
{
    out->count = 0;
    out->next_before = 0;
    out->skipped = 0;
    out->skipped_msg[0] = '\0';
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    if (limit < 1 || limit > PROTO_MATCH_LIST_MAX)
        return err_set(e, ERR_LIMIT, "a page holds 1 to %d matches, not %d", PROTO_MATCH_LIST_MAX,
                       limit);
    sqlite3_stmt *st = db_stmt(db, mine ? S_MATCH_LIST_MINE : S_MATCH_LIST_ALL);
    sqlite3_bind_int64(st, 1, before > 0 ? before : INT64_MAX);
    sqlite3_bind_int64(st, 2, viewer);
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        DbMatch spare, *m = out->count < limit ? &out->match[out->count] : &spare;
        Err row_err;
        if (db_row_match(db, st, m, &row_err)) {
            if (out->skipped++ == 0)
                snprintf(out->skipped_msg, sizeof out->skipped_msg, "%s", row_err.msg);
            continue;
        }
        if (out->count == limit) {
            out->next_before = out->match[limit - 1].id;
            break;
        }
        out->count++;
    }
    if (step != SQLITE_ROW && step != SQLITE_DONE)
        rc = db_fail(db, e, "listing matches");
    sqlite3_reset(st);
    return rc;
}

int db_match_each(Db *db, int64_t only, DbEachMatch each, void *ctx, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_MATCH_ALL);
    sqlite3_bind_int64(st, 1, only);
    int step, found = 0;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        DbMatch m;
        Err row_err;
        found++;
        int bad = db_row_match(db, st, &m, &row_err);
        const uint8_t *blob = sqlite3_column_blob(st, 19);
        size_t len = (size_t)sqlite3_column_bytes(st, 19);
        if (!bad && sqlite3_column_type(st, 19) != SQLITE_BLOB)
            bad = err_set(&row_err, ERR_INVALID, "%s: match %lld: the replay is not a blob",
                          db->path, (long long)m.id);
        each(ctx, &m, blob, len, bad ? row_err.msg : NULL);
    }
    if (step != SQLITE_DONE)
        rc = db_fail(db, e, "reading matches");
    else if (only > 0 && !found)
        rc = err_set(e, ERR_NOTFOUND, "there is no match %lld", (long long)only);
    sqlite3_reset(st);
    return rc;
}

/* ---- operator commands ---- */

static void db_say(DbReport report, void *ctx, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void db_say(DbReport report, void *ctx, const char *fmt, ...)
{
    if (!report)
        return;
    char line[ERR_MSG_MAX + 64];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    report(ctx, line);
}

/* Runs a pragma whose rows are findings; "ok" alone means none. */
static int db_check_pragma(Db *db, const char *sql, int ok_row, DbReport report, void *ctx,
                           int *problems, Err *e)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(db->sql, sql, -1, &st, NULL) != SQLITE_OK)
        return db_fail(db, e, sql);
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        const char *first = (const char *)sqlite3_column_text(st, 0);
        if (ok_row && first && strcmp(first, "ok") == 0)
            continue;
        (*problems)++;
        char row[256] = "";
        for (int c = 0; c < sqlite3_column_count(st); c++) {
            const char *v = (const char *)sqlite3_column_text(st, c);
            size_t used = strlen(row);
            snprintf(row + used, sizeof row - used, "%s%s", c ? " " : "", v ? v : "NULL");
        }
        db_say(report, ctx, "%s: %s", sql, row);
    }
    int rc = step == SQLITE_DONE ? ERR_OK : db_fail(db, e, sql);
    sqlite3_finalize(st);
    return rc;
}

typedef struct DbCheckCtx {
    DbReport report;
    void *ctx;
    int problems;
} DbCheckCtx;

static void db_check_attack(void *ctx, const DbAttack *a, const char *bad)
{
    DbCheckCtx *c = ctx;
    (void)a;
    if (bad) {
        c->problems++;
        db_say(c->report, c->ctx, "%s", bad);
    }
}

static void db_check_match(void *ctx, const DbMatch *m, const uint8_t *replay, size_t len,
                           const char *bad)
{
    DbCheckCtx *c = ctx;
    (void)m;
    (void)replay;
    (void)len;
    if (bad) {
        c->problems++;
        db_say(c->report, c->ctx, "%s", bad);
    }
}

/* Every player's name key made again and compared with the stored one, when
 * this fightd's ICU made them (else a line says they will be made again). */
static int db_check_name_keys(Db *db, DbReport report, void *ctx, int *problems, Err *e)
{
    char was[64];
    int rc = db_players_keys_by(db, was, sizeof was, e);
    if (rc)
        return rc;
    if (strcmp(was, db_names_version(db->names)) != 0) {
        db_say(report, ctx,
               "player name keys were made with %s; this fightd (%s) makes them again when it "
               "serves the file",
               was[0] ? was : "nothing recorded", db_names_version(db->names));
        return ERR_OK;
    }
    sqlite3_stmt *st = db_stmt(db, S_PLAYER_ALL);
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(st, 1);
        const char *fold = (const char *)sqlite3_column_text(st, 2);
        const char *shape = (const char *)sqlite3_column_text(st, 3);
        char quoted[DB_NAME_QUOTED_MAX];
        if (!name)
            name = "";
        db_stored_name_keys(db, name, &db->keys);
        if (fold && shape && strcmp(fold, db->keys.fold) == 0 &&
            strcmp(shape, db->keys.shape) == 0)
            continue;
        (*problems)++;
        db_say(report, ctx, "player %lld %s: its stored name keys are not the ones %s makes",
               (long long)sqlite3_column_int64(st, 0), db_name_quote(name, quoted, sizeof quoted),
               db_names_version(db->names));
    }
    rc = step == SQLITE_DONE ? ERR_OK : db_fail(db, e, "reading players");
    sqlite3_reset(st);
    return rc;
}

int db_check(Db *db, DbReport report, void *ctx, Err *e)
{
    int problems = 0;
    int rc = db_check_pragma(db, "PRAGMA integrity_check", 1, report, ctx, &problems, e);
    if (!rc)
        rc = db_check_pragma(db, "PRAGMA foreign_key_check", 0, report, ctx, &problems, e);
    if (rc)
        return rc;
    db_say(report, ctx, "schema version %d (this fightd: %d)", db->version, DB_SCHEMA_VERSION);
    if (db->version < DB_SCHEMA_VERSION) {
        db_say(report, ctx, "fightd migrates it to version %d when it opens the file",
               DB_SCHEMA_VERSION);
    } else {
        DbCheckCtx c = {report, ctx, 0};
        if ((rc = db_attack_each(db, db_check_attack, &c, e)) ||
            (rc = db_match_each(db, 0, db_check_match, &c, e)) ||
            (rc = db_check_name_keys(db, report, ctx, &c.problems, e)))
            return rc;
        problems += c.problems;
    }
    if (problems)
        return err_set(e, ERR_INVALID, "%s: %d problem%s found", db->path, problems,
                       problems == 1 ? "" : "s");
    return ERR_OK;
}

int db_attack_each(Db *db, DbEachAttack each, void *ctx, Err *e)
{
    int rc = db_ready(db, e);
    if (rc)
        return rc;
    sqlite3_stmt *st = db_stmt(db, S_ATTACK_ALL);
    int step;
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        DbAttack a;
        Err row_err;
        int bad = db_row_attack(db, st, &a, &row_err);
        each(ctx, &a, bad ? row_err.msg : NULL);
    }
    if (step != SQLITE_DONE)
        rc = db_fail(db, e, "reading attacks");
    sqlite3_reset(st);
    return rc;
}
