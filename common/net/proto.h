/* proto: the wire protocol between fightd and its clients, and its codec.
 *
 * Every message is one ENet packet: a header (type u8, request id u32) and the
 * type's fields, little-endian and fixed width; a string is a u8 byte count and
 * that many bytes (no zero, none inside), with a hard cap per field; a float is
 * an IEEE-754 binary32 that must be finite; a count is checked against its cap
 * before anything it counts is read; no byte may follow the last field. A
 * request's id is chosen by the client and echoed in the reply (an ok reply or
 * PROTO_ERROR), so a client may keep several requests in flight. Messages that
 * are not requests or their replies (inputs, and the server's pushes:
 * match_start, snapshot, match_end) carry 0. A request that changes data (a write:
 * attack_save, attack_delete, loadout_set) also carries a write id right after
 * the header, which the server remembers per player so that a retry gets the
 * first answer instead of doing the write twice. docs/protocol.md describes
 * every message, field, limit and error code; keep the two in step.
 *
 * The codec checks the shape of a message only (lengths, caps, finite floats,
 * known enum values). The rules of the game (name rules, joint limits,
 * ownership) are the server's business. Nothing here allocates: a ProtoMsg is a
 * plain value the caller owns.
 */
#ifndef FIGHT_PROTO_H
#define FIGHT_PROTO_H

#include "io/attack.h"
#include "base/err.h"
#include "sim/input.h"
#include "sim/match.h"
#include "sim/replay.h"

#include <stddef.h>
#include <stdint.h>

/* Bumped whenever a message changes shape; exchanged in the hello, whose own
 * layout (version, software, software_version) never changes, so that a server
 * can tell a client of any version which version it speaks. 2: key pairs
 * instead of tokens, write ids, privacy "keep", stats in list entries. 3:
 * matches (queue, match start and end, snapshots, spectators, replays, match
 * lists), the match id in an input, the busy code. 4: sealed sessions (the
 * session keys' halves in hello_ok, register and login, signed with the
 * login; every message after it sealed, docs/protocol.md "Sealed
 * sessions"). */
#define PROTO_VERSION 4

/* ENet channels: requests and replies in order and reliably; per-tick traffic
 * unreliable and sequenced (a late input or snapshot is worth nothing). */
#define PROTO_CHANNEL_RELIABLE 0
#define PROTO_CHANNEL_TICK 1
#define PROTO_CHANNELS 2

/* Hard caps, in bytes of UTF-8 unless said otherwise. */
#define PROTO_MAX_MESSAGE 8192 /* a whole packet */
#define PROTO_HEADER_BYTES 5   /* type u8 + request id u32 */
#define PROTO_MAX_NAME 24      /* a player's name */
#define PROTO_MAX_ATTACK_NAME ATTACK_NAME_MAX
#define PROTO_MAX_SOFTWARE 32    /* client or server program name / version */
#define PROTO_MAX_TEXT 255       /* an error's text */
#define PROTO_CHALLENGE_BYTES 32 /* the server's random challenge, one per connection */
#define PROTO_KEY_BYTES 32       /* an Ed25519 public key (crypto_sign_PUBLICKEYBYTES) */
#define PROTO_SIG_BYTES 64       /* an Ed25519 signature (crypto_sign_BYTES) */
#define PROTO_KX_BYTES 32        /* an X25519 public key for the session keys (crypto_kx) */
#define PROTO_LIST_MAX 50        /* attacks in one list page */
#define PROTO_LOADOUT_MAX 4      /* attacks in a loadout's chain */
#define PROTO_INPUT_HISTORY 8    /* inputs in one input message, newest first */
#define PROTO_MAX_FIGHTER 32     /* a fighter's name in a match: a player's, or "bot:NAME" */
#define PROTO_MAX_BOT 24         /* a stock bot script's name ("aggressive") */
#define PROTO_MATCH_LIST_MAX 32  /* matches in one list page */
#define PROTO_REPLAY_CHUNK 7168  /* replay bytes in one replay message */
#define PROTO_STATE_BYTES ((size_t)MATCH_STATE_BYTES) /* a snapshot's serialised MatchState */

/* What register and login sign: PROTO_AUTH_DOMAIN, the message type, the
 * connection's challenge, the server's half of the session keys and its
 * ciphers (hello_ok's), the client's half and its cipher (the request's),
 * the name (u8 length, bytes) and, for register, the public key. At most
 * PROTO_AUTH_MESSAGE_MAX bytes. */
#define PROTO_AUTH_DOMAIN "fight-auth/4"
#define PROTO_AUTH_MESSAGE_MAX 192

/* The ciphers of a sealed session (seal/seal.h): bits of hello_ok's set, and
 * one of them as the login's pick. */
#define PROTO_CIPHER_CHACHA20_POLY1305 0x01 /* every server runs it */
#define PROTO_CIPHER_AES256_GCM 0x02
#define PROTO_CIPHER_NONE 0x80 /* fightd-bench only: fight-bench's unsealed peer */
#define PROTO_CIPHERS_KNOWN \
    (PROTO_CIPHER_CHACHA20_POLY1305 | PROTO_CIPHER_AES256_GCM | PROTO_CIPHER_NONE)

/* One attack's poses on the wire and in the database: 2 poses x 3 bones x 3
 * f32 (degrees), start pose first, bones in chain order, axes x y z. */
#define PROTO_POSE_FLOATS (2 * ARM_BONES * 3)
#define PROTO_POSE_BYTES (PROTO_POSE_FLOATS * 4)

/* Message types. Numbers are forever: a removed message leaves a hole. */
typedef enum ProtoType {
    PROTO_HELLO = 1,
    PROTO_HELLO_OK = 2,
    PROTO_ERROR = 3,
    PROTO_REGISTER = 4,
    PROTO_REGISTER_OK = 5,
    PROTO_LOGIN = 6,
    PROTO_LOGIN_OK = 7,
    PROTO_ATTACK_SAVE = 8,
    PROTO_ATTACK_SAVED = 9,
    PROTO_ATTACK_GET = 10,
    PROTO_ATTACK = 11,
    PROTO_ATTACK_LIST = 12,
    PROTO_ATTACK_LIST_OK = 13,
    PROTO_ATTACK_DELETE = 14,
    PROTO_OK = 15, /* a bare acknowledgement: delete, loadout set */
    PROTO_LOADOUT_SET = 16,
    PROTO_LOADOUT_GET = 17,
    PROTO_LOADOUT = 18,
    /* Matches and replays (protocol 3). */
    PROTO_QUEUE = 32,       /* find a match: against a player or a server bot */
    PROTO_MATCH_START = 33, /* server push: a match begins (or you begin watching it) */
    PROTO_INPUT = 34,       /* channel 1: a fighter's last inputs */
    PROTO_SNAPSHOT = 35,    /* channel 1, server push: the state after a tick */
    PROTO_MATCH_END = 36,   /* server push: the result, once stored */
    PROTO_REPLAY_GET = 37,  /* a stored match's replay blob, a chunk at a time */
    PROTO_REPLAY = 38,
    PROTO_MATCH_LIST = 39, /* live matches, your matches, recent matches */
    PROTO_MATCH_LIST_OK = 40,
    PROTO_WATCH = 41, /* spectate a live match */
    PROTO_LEAVE = 42, /* leave the queue, stop watching, or concede the match */
    /* Protocol 4: the first byte of a sealed message (seal/seal.h), never a
     * message of the codec: proto_decode refuses it like an unknown type. */
    PROTO_SEALED = 43
} ProtoType;

/* Error codes carried by PROTO_ERROR. Numbers are forever. */
typedef enum ProtoCode {
    PROTO_E_MALFORMED = 1,     /* the message could not be decoded */
    PROTO_E_VERSION = 2,       /* protocol version mismatch */
    PROTO_E_UNKNOWN_TYPE = 3,  /* a type number the server does not serve */
    PROTO_E_STATE = 4,         /* not now: hello first, hello twice, no match */
    PROTO_E_NOT_LOGGED_IN = 5, /* the request needs a login */
    PROTO_E_BAD_LOGIN = 6,     /* a signature that does not verify, or a player without a key */
    PROTO_E_NAME_TAKEN = 7, /* a player of that name exists (another key), or an attack of yours */
    PROTO_E_INVALID = 8,    /* a value breaks a rule (name rules, interp) */
    PROTO_E_RANGE = 9,      /* a number out of its limits (joint limits, not finite) */
    PROTO_E_LIMIT = 10,     /* a cap would be exceeded (sizes, counts, attacks per player) */
    PROTO_E_NOT_FOUND = 11, /* no such attack (or not visible to you) */
    PROTO_E_DENIED = 12,    /* not yours to change */
    PROTO_E_RATE = 13,      /* too many requests: slow down */
    PROTO_E_STORAGE = 14,   /* the database failed; nothing was changed */
    PROTO_E_INTERNAL = 15,  /* a server bug */
    PROTO_E_NO_PLAYER = 16, /* login with a name no player has on this server */
    PROTO_E_BUSY = 17       /* the server's storage is behind: nothing was done, try again */
} ProtoCode;
#define PROTO_CODE_COUNT 18 /* one past the last code */

/* An attack's privacy in a save: keep what it has (an update; a new attack is
 * shared), shared with every player, or private (for others it does not exist). */
typedef enum ProtoPrivacy {
    PROTO_PRIVACY_KEEP = 0,
    PROTO_PRIVACY_SHARED = 1,
    PROTO_PRIVACY_PRIVATE = 2
} ProtoPrivacy;

/* Which attacks a list asks for. */
typedef enum ProtoListWhich {
    PROTO_LIST_MINE = 0,  /* the caller's own, shared or not */
    PROTO_LIST_SHARED = 1 /* the shared attacks of every other player */
} ProtoListWhich;

/* Input bits, one byte per tick: the simulation's (input.h), carried as they
 * are. */
enum {
    PROTO_IN_SLOT1 = INPUT_SLOT1,
    PROTO_IN_SLOT2 = INPUT_SLOT2,
    PROTO_IN_SLOT3 = INPUT_SLOT3,
    PROTO_IN_SLOT4 = INPUT_SLOT4,
    PROTO_IN_GUARD = INPUT_GUARD,
    PROTO_IN_FORWARD = INPUT_FORWARD,
    PROTO_IN_BACK = INPUT_BACK,
    PROTO_IN_ALL = INPUT_ALL /* bit 7 is reserved and must be 0 */
};

typedef struct ProtoHello {
    uint16_t version;
    char software[PROTO_MAX_SOFTWARE + 1]; /* "fight-bot" */
    char software_version[PROTO_MAX_SOFTWARE + 1];
} ProtoHello; /* PROTO_HELLO: this layout is frozen across versions */

typedef struct ProtoHelloOk {
    uint16_t version;
    char software[PROTO_MAX_SOFTWARE + 1]; /* "fightd" */
    char software_version[PROTO_MAX_SOFTWARE + 1];
    uint8_t challenge[PROTO_CHALLENGE_BYTES]; /* random, this connection's: register and login sign
                                                 it */
    uint8_t kx_public[PROTO_KX_BYTES];        /* the server's half of the session keys */
    uint8_t ciphers;                          /* PROTO_CIPHER_* it runs: ChaCha20 among them */
    uint32_t rate;                            /* requests per second this connection may make */
    uint32_t burst;                           /* requests a full bucket holds (rate x seconds) */
} ProtoHelloOk;

typedef struct ProtoError {
    uint8_t code;         /* ProtoCode */
    uint8_t request_type; /* the type of the message answered, 0 if unknown */
    char text[PROTO_MAX_TEXT + 1];
} ProtoError;

typedef struct ProtoAuth {
    char name[PROTO_MAX_NAME + 1];
    uint8_t public_key[PROTO_KEY_BYTES]; /* PROTO_REGISTER only */
    uint8_t kx_public[PROTO_KX_BYTES];   /* the client's half of the session keys */
    uint8_t cipher;                      /* one PROTO_CIPHER_* of hello_ok's ciphers */
    uint8_t signature[PROTO_SIG_BYTES];  /* of proto_auth_message() */
} ProtoAuth;                             /* PROTO_REGISTER and PROTO_LOGIN */

typedef struct ProtoPlayer {
    uint64_t player_id;
    uint8_t created; /* PROTO_REGISTER_OK only: 1 new player, 0 this key had the name already */
} ProtoPlayer;       /* PROTO_REGISTER_OK and PROTO_LOGIN_OK */

typedef struct ProtoAttackSave {
    uint64_t attack_id; /* 0: create; else update that attack */
    uint8_t privacy;    /* ProtoPrivacy */
    Attack attack;
} ProtoAttackSave;

typedef struct ProtoAttackSaved {
    uint64_t attack_id;
    uint8_t shared; /* the privacy the attack has now */
    AttackStats stats;
} ProtoAttackSaved;

typedef struct ProtoId {
    uint64_t id;
} ProtoId; /* PROTO_ATTACK_GET and PROTO_ATTACK_DELETE */

typedef struct ProtoAttackInfo {
    uint64_t attack_id;
    char owner[PROTO_MAX_NAME + 1];
    uint8_t shared;
    Attack attack;
    AttackStats stats;
} ProtoAttackInfo; /* PROTO_ATTACK */

typedef struct ProtoAttackList {
    uint8_t which;     /* ProtoListWhich */
    uint64_t after_id; /* only ids above this one; 0 from the start */
    uint8_t limit;     /* 1 .. PROTO_LIST_MAX */
} ProtoAttackList;

typedef struct ProtoListEntry {
    uint64_t attack_id;
    char name[PROTO_MAX_ATTACK_NAME + 1];
    char owner[PROTO_MAX_NAME + 1];
    uint8_t shared;
    AttackStats stats; /* as the server computed them */
} ProtoListEntry;

typedef struct ProtoAttackListOk {
    uint64_t next_after; /* the after_id of the next page, 0 at the end */
    uint8_t count;
    ProtoListEntry entry[PROTO_LIST_MAX];
} ProtoAttackListOk;

typedef struct ProtoLoadout {
    uint8_t count; /* 0 .. PROTO_LOADOUT_MAX */
    uint64_t attack_id[PROTO_LOADOUT_MAX];
} ProtoLoadout; /* PROTO_LOADOUT_SET and PROTO_LOADOUT */

typedef struct ProtoInput {
    uint64_t match_id;                  /* the match this fighter is in */
    uint32_t tick;                      /* the tick of input[0] */
    uint8_t count;                      /* 1 .. PROTO_INPUT_HISTORY */
    uint8_t input[PROTO_INPUT_HISTORY]; /* input[k] is for tick - k; PROTO_IN_* bits */
} ProtoInput;

/* Who a queue request wants to fight. */
typedef enum ProtoQueueMode {
    PROTO_QUEUE_PLAYER = 0, /* the next player who queues with the same rules */
    PROTO_QUEUE_BOT = 1     /* a server bot running a stock script, at once */
} ProtoQueueMode;

typedef struct ProtoQueue {
    uint8_t mode;                /* ProtoQueueMode */
    char bot[PROTO_MAX_BOT + 1]; /* PROTO_QUEUE_BOT: the stock script ("counter"); else "" */
    uint8_t rounds_to_win;       /* 0: the server's default (best of three); else 1 .. 3 */
    uint8_t round_seconds;       /* 0: the default 60 s; else 1 .. 99 */
    ProtoLoadout loadout;        /* count 0: the player's stored loadout */
} ProtoQueue;

/* How a match came out (ProtoMatchEnd.outcome; replay.h's ReplayOutcome). */
enum {
    PROTO_OUTCOME_FINISHED = REPLAY_FINISHED,    /* played to its end */
    PROTO_OUTCOME_FORFEIT = REPLAY_FORFEIT,      /* a fighter left, went silent or conceded */
    PROTO_OUTCOME_UNFINISHED = REPLAY_UNFINISHED /* stopped without a result (server stopping) */
};

/* What ended it (ProtoMatchEnd.reason): the deciding round's MatchEnd, or none. */
enum {
    PROTO_END_KO = MATCH_END_KO,
    PROTO_END_TIME = MATCH_END_TIME,
    PROTO_END_FORFEIT = MATCH_END_FORFEIT,
    PROTO_END_NONE = 3
};

#define PROTO_SIDE_SPECTATOR 2 /* ProtoMatchStart.side of a spectator */

typedef struct ProtoMatchStart {
    uint64_t match_id;
    uint8_t side; /* 0 or 1: you are this fighter; 2: watching */
    char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1]; /* "alice", "bot:counter" */
    uint16_t sim_version;                             /* RULES_SIM_VERSION of the server */
    uint64_t rig_digest;                              /* rig_digest of its rig */
    uint64_t setup_digest;                 /* MatchSetup.digest: check yours against it */
    MatchOptions options;                  /* resolved: no zeros */
    uint8_t input_delay;                   /* ticks between an input's making and its tick */
    uint16_t lead_ticks;                   /* ticks until tick 0 is stepped; 0 once running */
    uint32_t tick;                         /* the match's tick now (0 at the start) */
    uint8_t loadout_count[MATCH_FIGHTERS]; /* 1 .. PROTO_LOADOUT_MAX each */
    Attack loadout[MATCH_FIGHTERS][PROTO_LOADOUT_MAX]; /* the attacks as played */
} ProtoMatchStart;

typedef struct ProtoSnapshot {
    uint64_t match_id;
    uint32_t tick;                       /* the state's tick */
    uint64_t hash;                       /* match_hash of the state */
    uint32_t input_next[MATCH_FIGHTERS]; /* one past the newest tick with that fighter's input
                                            held, 0 if none */
    uint8_t state[PROTO_STATE_BYTES];    /* match_serialize; check it with match_deserialize */
} ProtoSnapshot;

/* How a match came out: in match_end and in match lists. */
typedef struct ProtoResult {
    int8_t winner;   /* 0, 1, or -1 (a draw, or nobody) */
    uint8_t outcome; /* PROTO_OUTCOME_* */
    uint8_t reason;  /* PROTO_END_* */
    uint8_t rounds_won[MATCH_FIGHTERS];
} ProtoResult;

typedef struct ProtoMatchEnd {
    uint64_t match_id;
    ProtoResult result;
    uint32_t ticks;                    /* ticks played */
    uint64_t final_hash;               /* match_hash after the last tick */
    uint32_t worst_late_us;            /* the server's worst tick lateness in the match */
    uint32_t repeated[MATCH_FIGHTERS]; /* ticks stepped with no input: the last repeated */
    uint32_t late[MATCH_FIGHTERS];     /* input messages that came after their ticks */
    uint8_t stored;                    /* 1: the replay is stored under match_id */
    char text[PROTO_MAX_TEXT + 1];     /* for a person: "alice wins 2-1 by KO" */
} ProtoMatchEnd;

typedef struct ProtoReplayGet {
    uint64_t match_id;
    uint32_t offset; /* the first byte wanted */
} ProtoReplayGet;

typedef struct ProtoReplay {
    uint64_t match_id;
    uint32_t total;  /* the blob's size, at most REPLAY_MAX_BYTES */
    uint32_t offset; /* of bytes[0] */
    uint16_t count;  /* 0 .. PROTO_REPLAY_CHUNK; offset + count <= total */
    uint8_t bytes[PROTO_REPLAY_CHUNK];
} ProtoReplay;

/* Which matches a list asks for. */
typedef enum ProtoMatchWhich {
    PROTO_MATCHES_LIVE = 0,  /* being played now (watch them) */
    PROTO_MATCHES_MINE = 1,  /* stored matches the caller fought in */
    PROTO_MATCHES_RECENT = 2 /* every stored match */
} ProtoMatchWhich;

typedef struct ProtoMatchList {
    uint8_t which;      /* ProtoMatchWhich */
    uint64_t before_id; /* only ids below this one, newest first; 0 from the newest */
    uint8_t limit;      /* 1 .. PROTO_MATCH_LIST_MAX */
} ProtoMatchList;

typedef struct ProtoMatchInfo {
    uint64_t match_id;
    uint8_t live; /* 1: being played (no result yet: winner -1, unfinished, none); 0: stored */
    char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1];
    ProtoResult result;
    uint64_t started_at; /* Unix time, seconds */
    uint32_t ticks;      /* the length (live: so far) */
    uint64_t final_hash;
    uint16_t spectators; /* live only */
} ProtoMatchInfo;

typedef struct ProtoMatchListOk {
    uint64_t next_before; /* the before_id of the next page, 0 at the end */
    uint8_t count;
    ProtoMatchInfo entry[PROTO_MATCH_LIST_MAX];
} ProtoMatchListOk;

typedef struct ProtoMsg {
    uint8_t type; /* ProtoType */
    uint32_t request_id;
    uint64_t write_id; /* writes only (proto_is_write): 1 .. 2^63 - 1, chosen by the client */
    union {
        ProtoHello hello;
        ProtoHelloOk hello_ok;
        ProtoError error;
        ProtoAuth auth;
        ProtoPlayer player;
        ProtoAttackSave save;
        ProtoAttackSaved saved;
        ProtoId id;
        ProtoAttackInfo attack;
        ProtoAttackList list;
        ProtoAttackListOk list_ok;
        ProtoLoadout loadout;
        ProtoInput input;
        ProtoQueue queue;
        ProtoMatchStart start;
        ProtoSnapshot snapshot;
        ProtoMatchEnd end;
        ProtoReplayGet replay_get;
        ProtoReplay replay;
        ProtoMatchList match_list;
        ProtoMatchListOk match_list_ok;
        ProtoId watch; /* PROTO_WATCH: the match id */
    } u;
} ProtoMsg;

/* Encodes m into buf[0..cap); *len is the packet's size. ERR_LIMIT if it does
 * not fit, ERR_INVALID if a field breaks the codec's own rules (a string over its
 * cap, a count over its cap, a non-finite float, an unknown type): the encoder
 * never writes what the decoder would refuse. */
int proto_encode(const ProtoMsg *m, uint8_t *buf, size_t cap, size_t *len, Err *e);

/* Decodes exactly len bytes into m. ERR_INVALID for a malformed message
 * (truncated, trailing bytes, bad string, unknown enum value), ERR_RANGE for a
 * non-finite float, ERR_LIMIT for a string or count over its cap, ERR_NOTFOUND
 * for an unknown or reserved type; the message names the field and the byte
 * offset. Never reads outside buf[0..len). On failure, m->type and
 * m->request_id hold what could be read of the header (0 otherwise), so an
 * error reply can still name the request. */
int proto_decode(const uint8_t *buf, size_t len, ProtoMsg *m, Err *e);

/* Reads only the header (type, request id) into m, leaving the rest of m as it
 * is: for answering a message that will not be decoded (over the rate limit).
 * ERR_INVALID when len is shorter than PROTO_HEADER_BYTES. */
int proto_decode_header(const uint8_t *buf, size_t len, ProtoMsg *m, Err *e);

/* The 72-byte form of an attack's two poses (PROTO_POSE_BYTES), shared by the
 * wire and the database. unpack fails with ERR_RANGE on a non-finite angle. */
void proto_pose_pack(const ArmPose *start, const ArmPose *end, uint8_t out[PROTO_POSE_BYTES]);
int proto_pose_unpack(const uint8_t in[PROTO_POSE_BYTES], ArmPose *start, ArmPose *end, Err *e);

/* The table of messages (proto.c): one row per type number the protocol
 * assigns, in number order. A number without a row is a hole (never
 * assigned, or freed): proto_decode refuses it with ERR_NOTFOUND. */
typedef struct ProtoMessageInfo {
    uint8_t type;     /* ProtoType */
    const char *name; /* proto_type_name */
    uint8_t request;  /* proto_is_request */
    uint8_t write;    /* proto_is_write */
    uint8_t coded;    /* 1: proto_encode and proto_decode serve it; 0: a number
                         taken by what is not a message (PROTO_SEALED) */
} ProtoMessageInfo;

int proto_message_count(void);
/* The i-th row (0 .. proto_message_count() - 1), NULL past the last. */
const ProtoMessageInfo *proto_message_at(int i);
/* The row of type, NULL for a number the protocol does not assign. */
const ProtoMessageInfo *proto_message_info(int type);

/* Stable names for messages and codes ("attack_save", "denied"); "unknown" for
 * anything else. */
const char *proto_type_name(int type);
const char *proto_code_name(int code);

/* The wire code for a negative err.h code from a rule check (ERR_RANGE ->
 * PROTO_E_RANGE, ...), and the err.h code a client reports for a wire code. */
uint8_t proto_code_from_err(int err_code);
int proto_code_to_err(int code);

/* Is type a request the client sends on the reliable channel? */
int proto_is_request(int type);
/* Is type a request that changes data, and so carries a write id? */
int proto_is_write(int type);

/* What a login binds besides its name and key: the connection's challenge,
 * the server's half of the session keys and its ciphers (from hello_ok), the
 * client's half and its pick (from the request). */
typedef struct ProtoBinding {
    uint8_t challenge[PROTO_CHALLENGE_BYTES];
    uint8_t server_kx[PROTO_KX_BYTES];
    uint8_t ciphers;
    uint8_t client_kx[PROTO_KX_BYTES];
    uint8_t cipher;
} ProtoBinding;

/* The bytes register (key set) and login (key NULL) sign, into out[0..cap);
 * returns their count, 0 when cap is too small or the name too long. The
 * server builds the same bytes to verify: see PROTO_AUTH_DOMAIN. */
size_t proto_auth_message(int type, const ProtoBinding *b, const char *name,
                          const uint8_t *public_key, uint8_t *out, size_t cap);

#endif
