/* proto: the wire protocol between fightd and its clients, and its codec.
 *
 * Every message is one ENet packet: a header (type u8, request id u32) and the
 * type's fields, little-endian and fixed width; a string is a u8 byte count and
 * that many bytes (no zero, none inside), with a hard cap per field; a float is
 * an IEEE-754 binary32 that must be finite; a count is checked against its cap
 * before anything it counts is read; no byte may follow the last field. A
 * request's id is chosen by the client and echoed in the reply (an ok reply or
 * PROTO_ERROR), so a client may keep several requests in flight. Messages that
 * are not requests (input) carry 0. A request that changes data (a write:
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

#include "attack.h"
#include "err.h"
#include "input.h"

#include <stddef.h>
#include <stdint.h>

/* Bumped whenever a message changes shape; exchanged in the hello, whose own
 * layout (version, software, software_version) never changes, so that a server
 * can tell a client of any version which version it speaks. 2: key pairs
 * instead of tokens, write ids, privacy "keep", stats in list entries. */
#define PROTO_VERSION 2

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
#define PROTO_LIST_MAX 50        /* attacks in one list page */
#define PROTO_LOADOUT_MAX 4      /* attacks in a loadout's chain */
#define PROTO_INPUT_HISTORY 8    /* inputs in one input message, newest first */

/* What register and login sign: PROTO_AUTH_DOMAIN, the message type, the
 * connection's challenge, the name (u8 length, bytes) and, for register, the
 * public key. At most PROTO_AUTH_MESSAGE_MAX bytes. */
#define PROTO_AUTH_DOMAIN "fight-auth/2"
#define PROTO_AUTH_MESSAGE_MAX 128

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
    /* Matches (the combat and replay issues). Reserved now so the numbering
     * never shifts; only the input message is defined yet. */
    PROTO_QUEUE = 32,
    PROTO_MATCH_START = 33,
    PROTO_INPUT = 34,
    PROTO_SNAPSHOT = 35,
    PROTO_MATCH_END = 36,
    PROTO_REPLAY_GET = 37,
    PROTO_REPLAY = 38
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
    PROTO_E_NO_PLAYER = 16  /* login with a name no player has on this server */
} ProtoCode;
#define PROTO_CODE_COUNT 17 /* one past the last code */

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
    uint32_t tick;                      /* the tick of input[0] */
    uint8_t count;                      /* 1 .. PROTO_INPUT_HISTORY */
    uint8_t input[PROTO_INPUT_HISTORY]; /* input[k] is for tick - k; PROTO_IN_* bits */
} ProtoInput;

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

/* The bytes register (key set) and login (key NULL) sign, into out[0..cap);
 * returns their count, 0 when cap is too small or the name too long. The
 * server builds the same bytes to verify: see PROTO_AUTH_DOMAIN. */
size_t proto_auth_message(int type, const uint8_t challenge[PROTO_CHALLENGE_BYTES],
                          const char *name, const uint8_t *public_key, uint8_t *out, size_t cap);

#endif
