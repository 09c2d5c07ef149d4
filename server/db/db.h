/* db: fightd's store, one SQLite file: players, attacks, loadouts, matches.
 *
 * The schema's version lives in PRAGMA user_version and db_open migrates an
 * older file forward in code, one step per version, the steps a file needs
 * in one transaction, so that one that fails leaves the file as it was
 * (version 1 kept an attack as its JSON text; version 2 keeps the two poses as a
 * 72-byte blob, a shared flag, and adds the matches table; version 3 keeps a
 * public key per player instead of a token's hash, and the answers of recent
 * writes; version 4 keeps matches as fightd plays them: the fighters' names,
 * the result, the length, the server's worst tick lateness, the replay;
 * version 5 marks the matches that use a private attack; version 6 keeps each
 * player's name keys, unique, and which ICU made them). The connection runs in WAL
 * mode with synchronous=FULL, foreign keys on and a busy timeout (db_checkpoint, and db_close,
 * return the file to rollback-journal mode, so a copy at rest reads without a -shm file); every
 * statement is prepared once and bound, never formatted. A Fight file carries
 * PRAGMA application_id DB_APPLICATION_ID; db_open refuses other SQLite files
 * rather than add tables to them.
 *
 * Writes and durability: every write function runs inside a savepoint, so a
 * write that fails changes nothing. Outside db_begin .. db_commit a write
 * commits on its own before it returns 0; inside, several writes share one
 * transaction (the server's group commit) and nothing is durable until
 * db_commit returns 0. A failed write may make SQLite roll the whole
 * transaction back (a full disk): db_commit then fails, and so must every reply
 * that was waiting for it.
 *
 * Players: a name and an Ed25519 public key; nothing secret is stored (the
 * server checks signatures, see sv.c). A player from before keys (schema 2 kept
 * a token's salted hash) has no key after the migration: the hash is dropped,
 * the player keeps its name and its attacks, and nobody can log in as it.
 *
 * Names that look alike are one name: beside each name (kept exactly as its
 * owner wrote it) the store keeps its two keys (db_name.h: TR39 skeletons of
 * its case folding), each unique, so "Bob" or "bоb" cannot join "bob". The migration to
 * schema 6 makes the keys of the players already there; two players whose
 * names share a key stop it (ERR_STATE naming both, escaped, with their ids
 * and how to rename one): nothing is changed and fightd does not serve the
 * file until an operator renames one of them. The keys depend on ICU's data:
 * the file records which ICU made them (table meta), and a writable open with
 * another ICU makes them again, refusing the same way on a collision.
 *
 * Writes and retries: a request that changes data runs between
 * db_request_begin and db_request_end, which stores its reply under the
 * player's write id in the same transaction (the last DB_WRITES_KEPT per
 * player), so that a retry of a committed write finds the first answer
 * (db_write_find) instead of writing twice.
 *
 * Privacy: an attack id that is another player's private attack gets exactly
 * the error of an id that does not exist, in every call that takes one. A
 * match that uses a private attack (in either fighter's loadout, as copied
 * into the match: DbMatch.uses_private, fixed when it is played, whatever its
 * attacks become later) is its players' alone: for any other viewer it does
 * not exist, in db_match_replay's error and db_match_list's pages alike
 * (db_match_visible is the rule).
 *
 * Rows are untrusted on the way out: an attack whose blob, name or angles break
 * the rules gives ERR_INVALID naming the row, never a crash. Errors name the
 * file and what SQLite said. Db is opaque; db_open allocates it, db_close frees.
 */
#ifndef FIGHT_DB_H
#define FIGHT_DB_H

#include "io/attack.h"
#include "base/err.h"
#include "net/proto.h"

#include <stdint.h>

#define DB_SCHEMA_VERSION 6
/* PRAGMA application_id of a Fight database: "FGHT". */
#define DB_APPLICATION_ID 0x46474854
#define DB_MAX_ATTACKS_PER_PLAYER 256
#define DB_BUSY_TIMEOUT_MS 5000
#define DB_WRITES_KEPT 128       /* remembered write answers per player */
#define DB_REQUEST_HASH_BYTES 16 /* BLAKE2b of a write request, to tell a retry from a reuse */
#define DB_MAX_REPLY PROTO_MAX_MESSAGE
#define DB_KEEP_PRIVACY (-1) /* db_attack_save: an update keeps the attack's privacy */

typedef struct Db Db;

typedef struct DbOptions {
    int read_only;  /* open without writing: no create, no migration (operator commands) */
    long max_pages; /* > 0: PRAGMA max_page_count, to simulate a full disk in tests */
} DbOptions;

typedef struct DbAttack {
    int64_t id;
    int64_t owner_id;
    char owner[PROTO_MAX_NAME + 1];
    int shared;
    Attack attack;
} DbAttack;

/* Opens (creating the file if needed, unless read_only) and migrates path.
 * opt may be NULL. A file it creates is 0600 whatever the umask, and so are
 * its -wal and -shm (SQLite gives them the file's mode); an existing one that
 * others may read is made owner-only, said in db_notice. ERR_IO for a
 * directory, a missing file (read_only), a file that cannot be opened, is not
 * a database, is corrupt or read-only; ERR_INVALID for an SQLite file that is
 * not Fight's (another application_id, or tables but not Fight's), which is
 * never written, and, read_only, for an empty one (a server initialises an
 * empty file); ERR_VERSION for a schema newer than DB_SCHEMA_VERSION. */
int db_open(Db **out, const char *path, const DbOptions *opt, Err *e);
/* What db_open did that the operator should hear of ("" if nothing). */
const char *db_notice(Db *db);
/* Folds the write-ahead log into the file and returns it to rollback-journal
 * mode, so at rest the database is one self-contained file. ERR_IO when it
 * cannot (a full disk): nothing is lost, the -wal file keeps the last writes
 * and the next open replays them. db_close tries it too, silently. */
int db_checkpoint(Db *db, Err *e);
void db_close(Db *db);

/* The file's schema version (after migration, DB_SCHEMA_VERSION). */
int db_schema_version(Db *db);

/* Group commit: writes between these share one transaction. db_commit on no
 * open transaction is a no-op returning 0. db_rollback discards. */
int db_begin(Db *db, Err *e);
int db_commit(Db *db, Err *e);
void db_rollback(Db *db);
int db_in_transaction(Db *db);

/* The rules a new player's name keeps: text_check_name (PROTO_MAX_NAME bytes)
 * and db_name_check. 0, or ERR_INVALID / ERR_LIMIT saying what is wrong. */
int db_player_name_check(Db *db, const char *name, Err *e);
/* Registers name (db_player_name_check) with an Ed25519 public key. *created
 * is 1 for a new player, 0 when name already has exactly this key: a repeated
 * registration succeeds, so a lost reply locks nobody out. ERR_STATE when the
 * name belongs to another key, or to a player from before keys, or looks like
 * another player's name (the message quotes both, escaped: db_name_quote). */
int db_player_register(Db *db, const char *name, const uint8_t key[PROTO_KEY_BYTES], int64_t *id,
                       int *created, Err *e);
/* The public key and id of name. ERR_NOTFOUND: no such player; ERR_DENIED: a
 * player from before keys, who has none. */
int db_player_key(Db *db, const char *name, uint8_t key[PROTO_KEY_BYTES], int64_t *id, Err *e);

/* A write request, as the store remembers it: whose, its id, and a hash of the
 * whole request (so a reused id with other content is told from a retry). */
typedef struct DbWriteKey {
    int64_t player;
    uint64_t write_id;
    uint8_t request_hash[DB_REQUEST_HASH_BYTES];
} DbWriteKey;

/* The reply remembered for k into reply[0..cap): *len > 0 when k's write was
 * done before (a retry), 0 when it is new. ERR_STATE when the id was used for
 * a request with other content; ERR_INVALID for a corrupt row. */
int db_write_find(Db *db, const DbWriteKey *k, uint8_t *reply, size_t cap, size_t *len, Err *e);
/* A request's scope: every write until db_request_end is kept or undone as
 * one. db_request_end with rc == 0 stores reply[0..len) under k in the same
 * transaction (and forgets the player's answers older than the last
 * DB_WRITES_KEPT); with rc != 0 it undoes the request's writes. Returns rc, or
 * the store's error when keeping failed (then nothing of the request stays). */
int db_request_begin(Db *db, Err *e);
int db_request_end(Db *db, int rc, const DbWriteKey *k, const uint8_t *reply, size_t len, Err *e);

/* Creates (*id == 0) or updates (*id > 0) an attack of owner's; a is checked
 * (attack_check). privacy: 1 shared, 0 private, DB_KEEP_PRIVACY (an update
 * keeps it, a new attack is shared); *shared (may be NULL) is what it has now.
 * ERR_NOTFOUND "there is no attack N" for an id that does not exist or is
 * another player's private attack (the same words); ERR_DENIED for another
 * player's shared one; ERR_STATE when owner has another attack of that name;
 * ERR_LIMIT: owner has DB_MAX_ATTACKS_PER_PLAYER. On success *id is the id. */
int db_attack_save(Db *db, int64_t owner, int privacy, const Attack *a, int64_t *id, int *shared,
                   Err *e);
/* db_attack_save without the resulting privacy (shared: 1, 0 or DB_KEEP_PRIVACY). */
int db_attack_put(Db *db, int64_t owner, int shared, const Attack *a, int64_t *id, Err *e);
/* Any attack by id, validated; visibility is the caller's rule. */
int db_attack_get(Db *db, int64_t id, DbAttack *out, Err *e);

/* One page of attacks, validated like db_attack_get. A row that breaks the
 * rules is left out (skipped counts them, skipped_msg names the first), so one
 * bad row never hides the others. */
typedef struct DbAttackPage {
    int count;
    int64_t next_after; /* the after of the next page, 0 at the end */
    DbAttack attack[PROTO_LIST_MAX];
    int skipped;
    char skipped_msg[ERR_MSG_MAX];
} DbAttackPage;
/* One page of viewer's own attacks (PROTO_LIST_MINE) or of everyone else's
 * shared ones (PROTO_LIST_SHARED), ids above after, ascending, at most limit. */
int db_attack_list(Db *db, int64_t viewer, int which, int64_t after, int limit, DbAttackPage *out,
                   Err *e);
/* ERR_NOTFOUND / ERR_DENIED as for save. Removes it from loadouts too. */
int db_attack_delete(Db *db, int64_t owner, int64_t id, Err *e);

/* A player's chain: n <= PROTO_LOADOUT_MAX of their own attacks, in order
 * (repeats allowed). ERR_NOTFOUND / ERR_DENIED as for save, naming the slot. */
int db_loadout_set(Db *db, int64_t player, const int64_t *ids, int n, Err *e);
int db_loadout_get(Db *db, int64_t player, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);

/* Matches. A row is written when the match begins (live 1; its replay holds
 * the loadouts and options and no ticks) and again when it ends (live 0, the
 * result, the whole replay): db_match_put does either, by id. Ids are given
 * by the server, from db_match_next_id, and never used twice. */
typedef struct DbMatch {
    int64_t id;
    int64_t player[MATCH_FIGHTERS]; /* 0: a server bot (or a player deleted since) */
    char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1]; /* as they were: "alice", "bot:counter" */
    int live;                                         /* begun, not ended */
    ProtoResult result;
    int64_t started_at, ended_at; /* Unix seconds; ended_at 0 while live */
    uint32_t ticks;
    uint32_t worst_late_us; /* the server's worst tick lateness while it ran */
    int sim_version;
    uint64_t final_hash;
    int uses_private;      /* a fighter's loadout held a private attack when it was copied in */
    uint32_t replay_bytes; /* read only: the stored blob's size */
} DbMatch;

/* Whether viewer (a player id; 0: nobody) may see match m: every match but
 * one that uses a private attack, which only its players see. */
int db_match_visible(const DbMatch *m, int64_t viewer);

/* The id the next match gets: one past any ever stored. */
int db_match_next_id(Db *db, int64_t *id, Err *e);
/* Matches a server left live (it was killed): no longer live, unfinished,
 * their replay as it was written at the start. *closed counts them. */
int db_match_close_live(Db *db, int *closed, Err *e);
/* Inserts or replaces match m->id with replay[0..len) (1 .. REPLAY_MAX_BYTES). */
int db_match_put(Db *db, const DbMatch *m, const uint8_t *replay, size_t len, Err *e);
/* One match without its replay. ERR_NOTFOUND "there is no match N". */
int db_match_get(Db *db, int64_t id, DbMatch *out, Err *e);
/* Up to cap bytes of match id's replay from offset into out (*n of them),
 * as viewer sees it; *total the blob's size. ERR_NOTFOUND "there is no match
 * N" for no such match or one viewer may not see (the same words), another
 * ERR_NOTFOUND for a live one, ERR_RANGE for an offset past the end. */
int db_match_replay(Db *db, int64_t viewer, int64_t id, uint32_t offset, uint8_t *out, size_t cap,
                    uint32_t *total, uint32_t *n, Err *e);

/* One page of stored (not live) matches that viewer may see, newest first,
 * ids below before (0: from the newest): viewer's own (mine 1) or everyone's.
 * A row that breaks the rules is left out and counted, like attacks; one
 * viewer may not see is left out as if it did not exist. */
typedef struct DbMatchPage {
    int count;
    int64_t next_before; /* the before of the next page, 0 at the end */
    DbMatch match[PROTO_MATCH_LIST_MAX];
    int skipped;
    char skipped_msg[ERR_MSG_MAX];
} DbMatchPage;
int db_match_list(Db *db, int64_t viewer, int mine, int64_t before, int limit, DbMatchPage *out,
                  Err *e);

/* Calls each(ctx, match, replay, len, bad) for every match (only == 0) or for
 * match only, in id order, live ones included; a row that breaks the rules is
 * passed with bad holding its message. ERR_NOTFOUND when only names none. */
typedef void (*DbEachMatch)(void *ctx, const DbMatch *m, const uint8_t *replay, size_t len,
                            const char *bad);
int db_match_each(Db *db, int64_t only, DbEachMatch each, void *ctx, Err *e);

/* The operator's check: PRAGMA integrity_check, foreign_key_check, the schema
 * version, every attack and match row validated and every player's name key
 * made again and compared (when this fightd's ICU made them). Writes one line per finding to report
 * (a callback, may be NULL) and returns 0 only when all is sound. */
typedef void (*DbReport)(void *ctx, const char *line);
int db_check(Db *db, DbReport report, void *ctx, Err *e);

/* Calls each(ctx, attack) for every attack in id order; a corrupt row is passed
 * with bad != NULL holding its message. */
typedef void (*DbEachAttack)(void *ctx, const DbAttack *a, const char *bad);
int db_attack_each(Db *db, DbEachAttack each, void *ctx, Err *e);

#endif
