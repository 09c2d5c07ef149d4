/* proto: the codec of the wire protocol (see proto.h and docs/protocol.md).
 *
 * Each message is one table of fields (proto_messages, below: its number,
 * name, whether it is a request or a write, and its fields with their wire
 * type, place and rules); one writer and one reader walk the tables, and
 * proto_type_name, proto_is_request and proto_is_write read the same rows.
 * Adding a field is one line in its message's table.
 *
 * A ProtoWriter and a ProtoReader walk a byte buffer; each records the first
 * failure and turns every later call into a no-op, so a walk needs one check
 * at the end. The reader checks that every length it is about to read lies
 * inside the buffer before touching it.
 */
#include "net/proto.h"

#include <math.h>
#include <string.h>

typedef struct ProtoWriter {
    uint8_t *buf;
    size_t cap, len;
    int rc;
    Err *e;
} ProtoWriter;

typedef struct ProtoReader {
    const uint8_t *buf;
    size_t len, pos;
    int rc;
    Err *e;
} ProtoReader;

/* ---- writing ---- */

static inline uint8_t *proto_w_room(ProtoWriter *w, size_t n, const char *field)
{
    if (w->rc)
        return NULL;
    if (n > w->cap - w->len) {
        w->rc = err_set(w->e, ERR_LIMIT, "%s: message does not fit in %zu bytes", field, w->cap);
        return NULL;
    }
    uint8_t *p = w->buf + w->len;
    w->len += n;
    return p;
}

static inline void proto_w_uint(ProtoWriter *w, uint64_t v, size_t bytes, const char *field)
{
    uint8_t *p = proto_w_room(w, bytes, field);
    for (size_t i = 0; p && i < bytes; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

static void proto_w_u8(ProtoWriter *w, unsigned v, const char *f)
{
    proto_w_uint(w, v, 1, f);
}
static void proto_w_u32(ProtoWriter *w, uint32_t v, const char *f)
{
    proto_w_uint(w, v, 4, f);
}
static void proto_w_u64(ProtoWriter *w, uint64_t v, const char *f)
{
    proto_w_uint(w, v, 8, f);
}
static void proto_w_f32(ProtoWriter *w, float v, const char *field)
{
    if (!w->rc && !isfinite(v)) {
        w->rc = err_set(w->e, ERR_INVALID, "%s: not a finite number", field);
        return;
    }
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    proto_w_u32(w, bits, field);
}

static void proto_w_str(ProtoWriter *w, const char *s, size_t cap, const char *field)
{
    size_t n = 0;
    while (n <= cap && s[n])
        n++;
    if (!w->rc && n > cap) {
        w->rc = err_set(w->e, ERR_INVALID, "%s: longer than %zu bytes", field, cap);
        return;
    }
    proto_w_u8(w, (unsigned)n, field);
    uint8_t *p = proto_w_room(w, n, field);
    if (p)
        memcpy(p, s, n);
}

static void proto_w_bytes(ProtoWriter *w, const uint8_t *b, size_t n, const char *field)
{
    uint8_t *p = proto_w_room(w, n, field);
    if (p)
        memcpy(p, b, n);
}

/* ---- reading ---- */

static inline const uint8_t *proto_r_take(ProtoReader *r, size_t n, const char *field)
{
    if (r->rc)
        return NULL;
    if (n > r->len - r->pos) {
        r->rc = err_set(r->e, ERR_INVALID, "%s at byte %zu: truncated (%zu bytes needed, %zu left)",
                        field, r->pos, n, r->len - r->pos);
        return NULL;
    }
    const uint8_t *p = r->buf + r->pos;
    r->pos += n;
    return p;
}

static inline uint64_t proto_r_uint(ProtoReader *r, size_t bytes, const char *field)
{
    const uint8_t *p = proto_r_take(r, bytes, field);
    uint64_t v = 0;
    for (size_t i = 0; p && i < bytes; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

static uint8_t proto_r_u8(ProtoReader *r, const char *f)
{
    return (uint8_t)proto_r_uint(r, 1, f);
}
static uint32_t proto_r_u32(ProtoReader *r, const char *f)
{
    return (uint32_t)proto_r_uint(r, 4, f);
}
/* Fails unless cond holds; the message names the field at the current offset. */
static int proto_r_check(ProtoReader *r, int cond, int code, const char *field, const char *what)
{
    if (r->rc || cond)
        return !r->rc;
    r->rc = err_set(r->e, code, "%s before byte %zu: %s", field, r->pos, what);
    return 0;
}

static float proto_f32_bits(uint32_t bits)
{
    float v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static float proto_r_f32(ProtoReader *r, const char *field)
{
    float v = proto_f32_bits(proto_r_u32(r, field));
    if (!proto_r_check(r, isfinite(v), ERR_RANGE, field, "not a finite number"))
        return 0.0f;
    return v;
}

/* A string into out (cap + 1 bytes): no zero byte inside, at most cap bytes. */
static void proto_r_str(ProtoReader *r, char *out, size_t cap, const char *field)
{
    out[0] = '\0';
    size_t n = proto_r_u8(r, field);
    if (!proto_r_check(r, n <= cap, ERR_LIMIT, field, "string longer than its cap"))
        return;
    const uint8_t *p = proto_r_take(r, n, field);
    if (!p)
        return;
    if (!proto_r_check(r, memchr(p, 0, n) == NULL, ERR_INVALID, field, "zero byte in string"))
        return;
    memcpy(out, p, n);
    out[n] = '\0';
}

static void proto_r_bytes(ProtoReader *r, uint8_t *out, size_t n, const char *field)
{
    const uint8_t *p = proto_r_take(r, n, field);
    if (p)
        memcpy(out, p, n);
}

/* ---- the shared pieces ---- */

void proto_pose_pack(const ArmPose *start, const ArmPose *end, uint8_t out[PROTO_POSE_BYTES])
{
    ProtoWriter w = {out, PROTO_POSE_BYTES, 0, 0, NULL};
    const ArmPose *pose[2] = {start, end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            /* Raw bits: packing never fails, unpacking checks. */
            uint32_t bits[3];
            memcpy(&bits[0], &pose[k]->deg[b].x, 4);
            memcpy(&bits[1], &pose[k]->deg[b].y, 4);
            memcpy(&bits[2], &pose[k]->deg[b].z, 4);
            for (int a = 0; a < 3; a++)
                proto_w_u32(&w, bits[a], "pose");
        }
}

static void proto_r_poses(ProtoReader *r, ArmPose *start, ArmPose *end)
{
    static const char *const field[2][ARM_BONES] = {
        {"start.upper_arm", "start.lower_arm", "start.hand"},
        {"end.upper_arm", "end.lower_arm", "end.hand"}};
    ArmPose *pose[2] = {start, end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            pose[k]->deg[b].x = proto_r_f32(r, field[k][b]);
            pose[k]->deg[b].y = proto_r_f32(r, field[k][b]);
            pose[k]->deg[b].z = proto_r_f32(r, field[k][b]);
        }
}

int proto_pose_unpack(const uint8_t in[PROTO_POSE_BYTES], ArmPose *start, ArmPose *end, Err *e)
{
    ProtoReader r = {in, PROTO_POSE_BYTES, 0, 0, e};
    proto_r_poses(&r, start, end);
    return r.rc;
}
/* A write's id: nonzero, below 2^63 (a SQLite integer on the server). */
static void proto_w_write_id(ProtoWriter *w, uint64_t v)
{
    if (!w->rc && (v == 0 || v > INT64_MAX))
        w->rc = err_set(w->e, ERR_INVALID, "write_id: %llu is not 1 .. 2^63 - 1",
                        (unsigned long long)v);
    proto_w_u64(w, v, "write_id");
}

/* Ids are SQLite rowids on the server: positive and below 2^63. */
static uint64_t proto_r_id(ProtoReader *r, const char *field)
{
    uint64_t v = proto_r_uint(r, 8, field);
    proto_r_check(r, v <= INT64_MAX, ERR_INVALID, field, "id above 2^63 - 1");
    return v;
}

static uint64_t proto_r_write_id(ProtoReader *r)
{
    uint64_t v = proto_r_id(r, "write_id");
    proto_r_check(r, v != 0, ERR_INVALID, "write_id", "must not be 0");
    return v;
}

/* ---- the field tables ----
 *
 * Every message is a list of fields, as Quake III's netField_t lists a
 * snapshot's: each field names itself as the errors name it, says how it is
 * written (ProtoKind) and where it lives (an offset into ProtoMsg, or into the
 * struct a PK_STRUCT field or a list's element is), and what it may hold. One
 * writer and one reader walk the lists, so a field is one line here and the
 * encoder and the decoder cannot disagree. The rules of a field: a range
 * lo .. hi (when hi > lo), and a predicate ok against the fields before it
 * (burst at least the rate); the decoder refuses what breaks them, naming the
 * field and the byte, and the encoder refuses to write it (ERR_INVALID),
 * except where a field is marked loose (the encoder has always written those
 * as they are: ids and stats the server takes from its own rows). */

typedef enum ProtoKind {
    PK_U8 = 1,  /* uint8_t */
    PK_U16,     /* uint16_t */
    PK_U32,     /* uint32_t */
    PK_U64,     /* uint64_t, any value */
    PK_ID,      /* uint64_t below 2^63 */
    PK_I32,     /* int, two's complement */
    PK_F32,     /* float, finite */
    PK_FLAG,    /* uint8_t 0 or 1; the encoder writes any nonzero value as 1 */
    PK_WINNER,  /* int8_t -1, 0 or 1; -1 is written 0xFF */
    PK_INT_U8,  /* an int (or an enum) that must fit a u8 */
    PK_INT_U16, /* an int that must fit a u16 */
    PK_STR,     /* char[n + 1]: a u8 length, then the bytes (no zero), at most n */
    PK_BYTES,   /* uint8_t[n], as they are */
    PK_STRUCT,  /* the fields of sub, at at */
    PK_LIST,    /* a uint8_t count at at, written as a u8; then that many elements
                   of n bytes each from at2: sub's fields, or raw bytes (item)
                   when sub is NULL */
    PK_LIST16,  /* the same with a uint16_t count written as a u16 */
    PK_CODEC    /* a part a flat list cannot say: enc and dec */
} ProtoKind;

typedef struct ProtoField ProtoField;
struct ProtoField {
    const char *name;           /* "hello_ok.rate"; NULL ends a list */
    uint8_t kind;               /* ProtoKind */
    uint8_t loose;              /* the encoder writes it without checking its rules */
    uint16_t rep;               /* that many in a row (the fighters' names); 0 is 1 */
    uint32_t at;                /* offset of the value (of a list's count) */
    uint32_t at2;               /* a list's first element */
    size_t n;                   /* a string's cap, a byte run's length, a list element's size */
    int64_t lo, hi;             /* allowed values, when hi > lo */
    int code;                   /* past hi: ERR_INVALID (0) or ERR_LIMIT */
    const char *rule, *lo_rule; /* what the decoder says past hi, and under lo (rule if NULL) */
    int (*ok)(const void *base, int64_t v);
    const char *ok_rule;
    const ProtoField *sub;
    const char *item; /* a raw list's bytes */
    void (*enc)(ProtoWriter *w, const void *p);
    void (*dec)(ProtoReader *r, void *p);
};

/* Where a field lives: in ProtoMsg (F) or in another struct (FT). */
#define FT(T, nm, k, member) .name = nm, .kind = k, .at = (uint32_t)offsetof(T, member)
#define F(nm, k, member) FT(ProtoMsg, nm, k, u.member)
/* clang-format off */
#define PROTO_END {.name = NULL}
/* clang-format on */

_Static_assert(sizeof(Interp) == sizeof(int), "an attack's interp is read as an int");
_Static_assert(MATCH_FIGHTERS == 2, "match_start lists the fighters' loadouts one by one");

static size_t proto_width(int kind)
{
    switch (kind) {
    case PK_U16:
    case PK_INT_U16:
    case PK_LIST16: return 2;
    case PK_U32:
    case PK_I32:
    case PK_F32: return 4;
    case PK_U64:
    case PK_ID: return 8;
    default: return 1;
    }
}

/* The bytes a field's value takes in memory (the stride of a repeat). */
static size_t proto_mem_size(const ProtoField *f)
{
    switch (f->kind) {
    case PK_I32:
    case PK_INT_U8:
    case PK_INT_U16: return sizeof(int);
    case PK_STR: return f->n + 1;
    case PK_BYTES: return f->n;
    default: return proto_width(f->kind);
    }
}

static int64_t proto_load(const uint8_t *p, int kind)
{
    switch (kind) {
    case PK_U16:
    case PK_LIST16: {
        uint16_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case PK_U32: {
        uint32_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case PK_I32:
    case PK_INT_U8:
    case PK_INT_U16: {
        int v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case PK_WINNER: {
        int8_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    default: return *p;
    }
}

static void proto_store(uint8_t *p, int kind, int64_t v)
{
    switch (kind) {
    case PK_U16:
    case PK_LIST16: {
        uint16_t u = (uint16_t)v;
        memcpy(p, &u, sizeof u);
        break;
    }
    case PK_U32: {
        uint32_t u = (uint32_t)v;
        memcpy(p, &u, sizeof u);
        break;
    }
    case PK_I32:
    case PK_INT_U8:
    case PK_INT_U16: {
        int i = (int)v;
        memcpy(p, &i, sizeof i);
        break;
    }
    case PK_WINNER: {
        int8_t i = (int8_t)v;
        memcpy(p, &i, sizeof i);
        break;
    }
    default: *p = (uint8_t)v;
    }
}

/* ---- the rules that need a look at other fields ---- */

/* hello_ok's ciphers: known bits, ChaCha20-Poly1305 (which every end runs)
 * among them; a login's cipher: one known cipher. */
static int proto_ciphers_ok(const void *base, int64_t set)
{
    (void)base;
    return (set & ~(int64_t)PROTO_CIPHERS_KNOWN) == 0 && (set & PROTO_CIPHER_CHACHA20_POLY1305);
}

static int proto_cipher_ok(const void *base, int64_t cipher)
{
    (void)base;
    return cipher == PROTO_CIPHER_CHACHA20_POLY1305 || cipher == PROTO_CIPHER_AES256_GCM ||
           cipher == PROTO_CIPHER_NONE;
}

static int proto_burst_ok(const void *base, int64_t burst)
{
    return burst >= ((const ProtoMsg *)base)->u.hello_ok.rate;
}

static int proto_queue_bot_ok(const void *base, int64_t unused)
{
    (void)unused;
    const ProtoQueue *q = &((const ProtoMsg *)base)->u.queue;
    return (q->mode == PROTO_QUEUE_BOT) == (q->bot[0] != '\0');
}

static int proto_replay_offset_ok(const void *base, int64_t offset)
{
    return offset <= ((const ProtoMsg *)base)->u.replay.total;
}

static int proto_replay_count_ok(const void *base, int64_t count)
{
    const ProtoReplay *p = &((const ProtoMsg *)base)->u.replay;
    return count <= (int64_t)p->total - (int64_t)p->offset;
}

/* ---- the tables ---- */

/* An attack's poses: their own codec, shared with the database's pose blob
 * (proto_pose_unpack), which names each bone in its errors. */
static void proto_w_poses(ProtoWriter *w, const void *p)
{
    const Attack *a = p;
    const ArmPose *pose[2] = {&a->start, &a->end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            proto_w_f32(w, pose[k]->deg[b].x, "attack pose");
            proto_w_f32(w, pose[k]->deg[b].y, "attack pose");
            proto_w_f32(w, pose[k]->deg[b].z, "attack pose");
        }
}

static void proto_r_poses_of(ProtoReader *r, void *p)
{
    Attack *a = p;
    proto_r_poses(r, &a->start, &a->end);
}

/* The tables read best one field a line: clang-format keeps off them. */
/* clang-format off */
static const ProtoField proto_attack_fields[] = {
    {FT(Attack, "attack.name", PK_STR, name), .n = PROTO_MAX_ATTACK_NAME},
    {FT(Attack, "attack.interp", PK_INT_U8, interp), .hi = INTERP_NLERP,
     .rule = "must be 0 (slerp) or 1 (nlerp)"},
    {.name = "attack pose", .kind = PK_CODEC, .enc = proto_w_poses, .dec = proto_r_poses_of},
    PROTO_END};

/* Stats travel as the server computed them; contact_zone is -1 or a HURT_*. */
static const ProtoField proto_stats_fields[] = {
    {FT(AttackStats, "stats.startup_ticks", PK_I32, startup_ticks)},
    {FT(AttackStats, "stats.active_ticks", PK_I32, active_ticks)},
    {FT(AttackStats, "stats.recovery_ticks", PK_I32, recovery_ticks)},
    {FT(AttackStats, "stats.reach_m", PK_F32, reach_m)},
    {FT(AttackStats, "stats.peak_tip_speed_mps", PK_F32, peak_tip_speed_mps)},
    {FT(AttackStats, "stats.damage", PK_I32, damage)},
    {FT(AttackStats, "stats.contact_zone", PK_I32, contact_zone), .loose = 1, .lo = -1,
     .hi = HURT_COUNT - 1, .rule = "not -1 or a hurt zone"},
    {FT(AttackStats, "stats.contact_tick", PK_I32, contact_tick)},
    {FT(AttackStats, "stats.contact_speed_mps", PK_F32, contact_speed_mps)},
    PROTO_END};

static const ProtoField proto_loadout_ids[] = {
    {.name = "loadout.attack_id", .kind = PK_ID, .loose = 1}, PROTO_END};

static const ProtoField proto_loadout_fields[] = {
    {FT(ProtoLoadout, "loadout.count", PK_LIST, count), .at2 = offsetof(ProtoLoadout, attack_id),
     .n = sizeof(uint64_t), .sub = proto_loadout_ids, .hi = PROTO_LOADOUT_MAX, .code = ERR_LIMIT,
     .rule = "more attacks than a loadout holds"},
    PROTO_END};

static const ProtoField proto_entry_fields[] = {
    {FT(ProtoListEntry, "entry.attack_id", PK_ID, attack_id), .loose = 1},
    {FT(ProtoListEntry, "entry.name", PK_STR, name), .n = PROTO_MAX_ATTACK_NAME},
    {FT(ProtoListEntry, "entry.owner", PK_STR, owner), .n = PROTO_MAX_NAME},
    {FT(ProtoListEntry, "entry.shared", PK_FLAG, shared)},
    {FT(ProtoListEntry, "stats", PK_STRUCT, stats), .sub = proto_stats_fields},
    PROTO_END};

static const ProtoField proto_result_fields[] = {
    {FT(ProtoResult, "result.winner", PK_WINNER, winner), .lo = -1, .hi = 1,
     .rule = "must be -1, 0 or 1"},
    {FT(ProtoResult, "result.outcome", PK_U8, outcome), .hi = PROTO_OUTCOME_UNFINISHED,
     .rule = "must be 0 (finished), 1 (forfeit) or 2 (unfinished)"},
    {FT(ProtoResult, "result.reason", PK_U8, reason), .hi = PROTO_END_NONE,
     .rule = "must be 0 (ko), 1 (time), 2 (forfeit) or 3 (none)"},
    {FT(ProtoResult, "result.rounds_won", PK_U8, rounds_won), .rep = MATCH_FIGHTERS},
    PROTO_END};

static const ProtoField proto_match_info_fields[] = {
    {FT(ProtoMatchInfo, "match.match_id", PK_ID, match_id)},
    {FT(ProtoMatchInfo, "match.live", PK_U8, live), .hi = 1, .rule = "must be 0 or 1"},
    {FT(ProtoMatchInfo, "match.name", PK_STR, name), .n = PROTO_MAX_FIGHTER,
     .rep = MATCH_FIGHTERS},
    {FT(ProtoMatchInfo, "result", PK_STRUCT, result), .sub = proto_result_fields},
    {FT(ProtoMatchInfo, "match.started_at", PK_U64, started_at)},
    {FT(ProtoMatchInfo, "match.ticks", PK_U32, ticks)},
    {FT(ProtoMatchInfo, "match.final_hash", PK_U64, final_hash)},
    {FT(ProtoMatchInfo, "match.spectators", PK_U16, spectators)},
    PROTO_END};

static const ProtoField proto_input_bits[] = {
    {.name = "input.input", .kind = PK_U8, .hi = PROTO_IN_ALL, .rule = "reserved bit 7 set"},
    PROTO_END};

static const ProtoField proto_none[] = {PROTO_END};

static const ProtoField proto_hello[] = {
    {F("hello.version", PK_U16, hello.version)},
    {F("hello.software", PK_STR, hello.software), .n = PROTO_MAX_SOFTWARE},
    {F("hello.software_version", PK_STR, hello.software_version), .n = PROTO_MAX_SOFTWARE},
    PROTO_END};

static const ProtoField proto_hello_ok[] = {
    {F("hello_ok.version", PK_U16, hello_ok.version)},
    {F("hello_ok.software", PK_STR, hello_ok.software), .n = PROTO_MAX_SOFTWARE},
    {F("hello_ok.software_version", PK_STR, hello_ok.software_version), .n = PROTO_MAX_SOFTWARE},
    {F("hello_ok.challenge", PK_BYTES, hello_ok.challenge), .n = PROTO_CHALLENGE_BYTES},
    {F("hello_ok.kx_public", PK_BYTES, hello_ok.kx_public), .n = PROTO_KX_BYTES},
    {F("hello_ok.ciphers", PK_U8, hello_ok.ciphers), .ok = proto_ciphers_ok,
     .ok_rule = "must be known ciphers, ChaCha20-Poly1305 among them"},
    {F("hello_ok.rate", PK_U32, hello_ok.rate), .lo = 1, .hi = UINT32_MAX,
     .rule = "must be at least 1"},
    {F("hello_ok.burst", PK_U32, hello_ok.burst), .ok = proto_burst_ok,
     .ok_rule = "must be at least the rate"},
    PROTO_END};

static const ProtoField proto_error[] = {
    {F("error.code", PK_U8, error.code), .lo = 1, .hi = PROTO_CODE_COUNT - 1,
     .rule = "not a known code"},
    {F("error.request_type", PK_U8, error.request_type)},
    {F("error.text", PK_STR, error.text), .n = PROTO_MAX_TEXT},
    PROTO_END};

static const ProtoField proto_register[] = {
    {F("register.name", PK_STR, auth.name), .n = PROTO_MAX_NAME},
    {F("register.public_key", PK_BYTES, auth.public_key), .n = PROTO_KEY_BYTES},
    {F("register.kx_public", PK_BYTES, auth.kx_public), .n = PROTO_KX_BYTES},
    {F("register.cipher", PK_U8, auth.cipher), .ok = proto_cipher_ok, .ok_rule = "not a cipher"},
    {F("register.signature", PK_BYTES, auth.signature), .n = PROTO_SIG_BYTES},
    PROTO_END};

static const ProtoField proto_login[] = {
    {F("login.name", PK_STR, auth.name), .n = PROTO_MAX_NAME},
    {F("login.kx_public", PK_BYTES, auth.kx_public), .n = PROTO_KX_BYTES},
    {F("login.cipher", PK_U8, auth.cipher), .ok = proto_cipher_ok, .ok_rule = "not a cipher"},
    {F("login.signature", PK_BYTES, auth.signature), .n = PROTO_SIG_BYTES},
    PROTO_END};

static const ProtoField proto_register_ok[] = {
    {F("player_id", PK_ID, player.player_id), .loose = 1},
    {F("register_ok.created", PK_FLAG, player.created)},
    PROTO_END};

static const ProtoField proto_login_ok[] = {{F("player_id", PK_ID, player.player_id), .loose = 1},
                                            PROTO_END};

static const ProtoField proto_attack_save[] = {
    {F("save.attack_id", PK_ID, save.attack_id), .loose = 1},
    {F("save.privacy", PK_U8, save.privacy), .hi = PROTO_PRIVACY_PRIVATE,
     .rule = "must be 0 (keep), 1 (shared) or 2 (private)"},
    {F("attack", PK_STRUCT, save.attack), .sub = proto_attack_fields},
    PROTO_END};

static const ProtoField proto_attack_saved[] = {
    {F("saved.attack_id", PK_ID, saved.attack_id), .loose = 1},
    {F("saved.shared", PK_FLAG, saved.shared)},
    {F("stats", PK_STRUCT, saved.stats), .sub = proto_stats_fields},
    PROTO_END};

static const ProtoField proto_attack_id[] = {{F("attack_id", PK_ID, id.id), .loose = 1},
                                             PROTO_END};

static const ProtoField proto_attack[] = {
    {F("attack.attack_id", PK_ID, attack.attack_id), .loose = 1},
    {F("attack.owner", PK_STR, attack.owner), .n = PROTO_MAX_NAME},
    {F("attack.shared", PK_FLAG, attack.shared)},
    {F("attack", PK_STRUCT, attack.attack), .sub = proto_attack_fields},
    {F("stats", PK_STRUCT, attack.stats), .sub = proto_stats_fields},
    PROTO_END};

static const ProtoField proto_attack_list[] = {
    {F("list.which", PK_U8, list.which), .hi = PROTO_LIST_SHARED,
     .rule = "must be 0 (mine) or 1 (shared)"},
    {F("list.after_id", PK_ID, list.after_id)},
    {F("list.limit", PK_U8, list.limit), .lo = 1, .hi = PROTO_LIST_MAX, .code = ERR_LIMIT,
     .lo_rule = "must be at least 1", .rule = "over the page size cap"},
    PROTO_END};

static const ProtoField proto_attack_list_ok[] = {
    {F("list_ok.next_after", PK_ID, list_ok.next_after), .loose = 1},
    {F("list_ok.count", PK_LIST, list_ok.count), .at2 = offsetof(ProtoMsg, u.list_ok.entry),
     .n = sizeof(ProtoListEntry), .sub = proto_entry_fields, .hi = PROTO_LIST_MAX,
     .code = ERR_LIMIT, .rule = "over the page size cap"},
    PROTO_END};

static const ProtoField proto_loadout[] = {
    {F("loadout", PK_STRUCT, loadout), .sub = proto_loadout_fields}, PROTO_END};

static const ProtoField proto_queue[] = {
    {F("queue.mode", PK_U8, queue.mode), .hi = PROTO_QUEUE_BOT,
     .rule = "must be 0 (player) or 1 (bot)"},
    {F("queue.bot", PK_STR, queue.bot), .n = PROTO_MAX_BOT, .ok = proto_queue_bot_ok,
     .ok_rule = "a bot name goes with mode 1, and only with it"},
    {F("queue.rounds_to_win", PK_U8, queue.rounds_to_win)},
    {F("queue.round_seconds", PK_U8, queue.round_seconds)},
    {F("loadout", PK_STRUCT, queue.loadout), .sub = proto_loadout_fields},
    PROTO_END};

#define PROTO_START_LOADOUT(f)                                                                     \
    {F("match_start.loadout_count", PK_LIST, start.loadout_count[f]),                              \
     .at2 = offsetof(ProtoMsg, u.start.loadout[f]), .n = sizeof(Attack),                           \
     .sub = proto_attack_fields, .hi = PROTO_LOADOUT_MAX, .code = ERR_LIMIT,                       \
     .rule = "more attacks than a loadout holds"}

static const ProtoField proto_match_start[] = {
    {F("match_start.match_id", PK_ID, start.match_id)},
    {F("match_start.side", PK_U8, start.side), .hi = PROTO_SIDE_SPECTATOR,
     .rule = "must be 0, 1 (a fighter) or 2 (a spectator)"},
    {F("match_start.name", PK_STR, start.name), .n = PROTO_MAX_FIGHTER, .rep = MATCH_FIGHTERS},
    {F("match_start.sim_version", PK_U16, start.sim_version)},
    {F("match_start.rig_digest", PK_U64, start.rig_digest)},
    {F("match_start.setup_digest", PK_U64, start.setup_digest)},
    {F("match_start.rounds_to_win", PK_INT_U8, start.options.rounds_to_win)},
    {F("match_start.round_ticks", PK_INT_U16, start.options.round_ticks)},
    {F("match_start.health", PK_INT_U16, start.options.health)},
    {F("match_start.seed", PK_U64, start.options.seed)},
    {F("match_start.input_delay", PK_U8, start.input_delay)},
    {F("match_start.lead_ticks", PK_U16, start.lead_ticks)},
    {F("match_start.tick", PK_U32, start.tick)},
    PROTO_START_LOADOUT(0),
    PROTO_START_LOADOUT(1),
    PROTO_END};

static const ProtoField proto_input[] = {
    {F("input.match_id", PK_ID, input.match_id)},
    {F("input.tick", PK_U32, input.tick)},
    {F("input.count", PK_LIST, input.count), .at2 = offsetof(ProtoMsg, u.input.input), .n = 1,
     .sub = proto_input_bits, .lo = 1, .hi = PROTO_INPUT_HISTORY, .code = ERR_LIMIT,
     .lo_rule = "must be at least 1", .rule = "over the history cap"},
    PROTO_END};

static const ProtoField proto_snapshot[] = {
    {F("snapshot.match_id", PK_ID, snapshot.match_id)},
    {F("snapshot.tick", PK_U32, snapshot.tick)},
    {F("snapshot.hash", PK_U64, snapshot.hash)},
    {F("snapshot.input_next", PK_U32, snapshot.input_next), .rep = MATCH_FIGHTERS},
    {F("snapshot.state", PK_BYTES, snapshot.state), .n = PROTO_STATE_BYTES},
    PROTO_END};

static const ProtoField proto_match_end[] = {
    {F("match_end.match_id", PK_ID, end.match_id)},
    {F("result", PK_STRUCT, end.result), .sub = proto_result_fields},
    {F("match_end.ticks", PK_U32, end.ticks)},
    {F("match_end.final_hash", PK_U64, end.final_hash)},
    {F("match_end.worst_late_us", PK_U32, end.worst_late_us)},
    {F("match_end.repeated", PK_U32, end.repeated), .rep = MATCH_FIGHTERS},
    {F("match_end.late", PK_U32, end.late), .rep = MATCH_FIGHTERS},
    {F("match_end.stored", PK_U8, end.stored), .hi = 1, .rule = "must be 0 or 1"},
    {F("match_end.text", PK_STR, end.text), .n = PROTO_MAX_TEXT},
    PROTO_END};

static const ProtoField proto_replay_get[] = {
    {F("replay_get.match_id", PK_ID, replay_get.match_id)},
    {F("replay_get.offset", PK_U32, replay_get.offset)},
    PROTO_END};

static const ProtoField proto_replay[] = {
    {F("replay.match_id", PK_ID, replay.match_id)},
    {F("replay.total", PK_U32, replay.total), .hi = REPLAY_MAX_BYTES, .code = ERR_LIMIT,
     .rule = "over the largest replay (REPLAY_MAX_BYTES)"},
    {F("replay.offset", PK_U32, replay.offset), .ok = proto_replay_offset_ok,
     .ok_rule = "past the blob's end"},
    {F("replay.count", PK_LIST16, replay.count), .at2 = offsetof(ProtoMsg, u.replay.bytes), .n = 1,
     .item = "replay.bytes", .hi = PROTO_REPLAY_CHUNK, .code = ERR_LIMIT,
     .rule = "over the chunk size cap", .ok = proto_replay_count_ok,
     .ok_rule = "runs past the blob's end"},
    PROTO_END};

static const ProtoField proto_match_list[] = {
    {F("match_list.which", PK_U8, match_list.which), .hi = PROTO_MATCHES_RECENT,
     .rule = "must be 0 (live), 1 (mine) or 2 (recent)"},
    {F("match_list.before_id", PK_ID, match_list.before_id)},
    {F("match_list.limit", PK_U8, match_list.limit), .lo = 1, .hi = PROTO_MATCH_LIST_MAX,
     .code = ERR_LIMIT, .lo_rule = "must be at least 1", .rule = "over the page size cap"},
    PROTO_END};

static const ProtoField proto_match_list_ok[] = {
    {F("match_list_ok.next_before", PK_ID, match_list_ok.next_before)},
    {F("match_list_ok.count", PK_LIST, match_list_ok.count),
     .at2 = offsetof(ProtoMsg, u.match_list_ok.entry), .n = sizeof(ProtoMatchInfo),
     .sub = proto_match_info_fields, .hi = PROTO_MATCH_LIST_MAX, .code = ERR_LIMIT,
     .rule = "over the page size cap"},
    PROTO_END};

static const ProtoField proto_watch[] = {{F("watch.match_id", PK_ID, watch.id)}, PROTO_END};

/* One row per message: its number, name, whether it is a request (and a
 * write, which carries a write id), and its fields. Indexed by type: a
 * number without a row is not assigned. */
typedef struct ProtoMessage {
    ProtoMessageInfo info;
    const ProtoField *fields; /* NULL: a number the codec does not serve */
} ProtoMessage;

#define PROTO_MESSAGE(type, name, request, write, fields)                                          \
    [type] = {{type, name, request, write, 1}, fields}

static const ProtoMessage proto_messages[] = {
    PROTO_MESSAGE(PROTO_HELLO, "hello", 1, 0, proto_hello),
    PROTO_MESSAGE(PROTO_HELLO_OK, "hello_ok", 0, 0, proto_hello_ok),
    PROTO_MESSAGE(PROTO_ERROR, "error", 0, 0, proto_error),
    PROTO_MESSAGE(PROTO_REGISTER, "register", 1, 0, proto_register),
    PROTO_MESSAGE(PROTO_REGISTER_OK, "register_ok", 0, 0, proto_register_ok),
    PROTO_MESSAGE(PROTO_LOGIN, "login", 1, 0, proto_login),
    PROTO_MESSAGE(PROTO_LOGIN_OK, "login_ok", 0, 0, proto_login_ok),
    PROTO_MESSAGE(PROTO_ATTACK_SAVE, "attack_save", 1, 1, proto_attack_save),
    PROTO_MESSAGE(PROTO_ATTACK_SAVED, "attack_saved", 0, 0, proto_attack_saved),
    PROTO_MESSAGE(PROTO_ATTACK_GET, "attack_get", 1, 0, proto_attack_id),
    PROTO_MESSAGE(PROTO_ATTACK, "attack", 0, 0, proto_attack),
    PROTO_MESSAGE(PROTO_ATTACK_LIST, "attack_list", 1, 0, proto_attack_list),
    PROTO_MESSAGE(PROTO_ATTACK_LIST_OK, "attack_list_ok", 0, 0, proto_attack_list_ok),
    PROTO_MESSAGE(PROTO_ATTACK_DELETE, "attack_delete", 1, 1, proto_attack_id),
    PROTO_MESSAGE(PROTO_OK, "ok", 0, 0, proto_none),
    PROTO_MESSAGE(PROTO_LOADOUT_SET, "loadout_set", 1, 1, proto_loadout),
    PROTO_MESSAGE(PROTO_LOADOUT_GET, "loadout_get", 1, 0, proto_none),
    PROTO_MESSAGE(PROTO_LOADOUT, "loadout", 0, 0, proto_loadout),
    PROTO_MESSAGE(PROTO_QUEUE, "queue", 1, 0, proto_queue),
    PROTO_MESSAGE(PROTO_MATCH_START, "match_start", 0, 0, proto_match_start),
    PROTO_MESSAGE(PROTO_INPUT, "input", 0, 0, proto_input),
    PROTO_MESSAGE(PROTO_SNAPSHOT, "snapshot", 0, 0, proto_snapshot),
    PROTO_MESSAGE(PROTO_MATCH_END, "match_end", 0, 0, proto_match_end),
    PROTO_MESSAGE(PROTO_REPLAY_GET, "replay_get", 1, 0, proto_replay_get),
    PROTO_MESSAGE(PROTO_REPLAY, "replay", 0, 0, proto_replay),
    PROTO_MESSAGE(PROTO_MATCH_LIST, "match_list", 1, 0, proto_match_list),
    PROTO_MESSAGE(PROTO_MATCH_LIST_OK, "match_list_ok", 0, 0, proto_match_list_ok),
    PROTO_MESSAGE(PROTO_WATCH, "watch", 1, 0, proto_watch),
    PROTO_MESSAGE(PROTO_LEAVE, "leave", 1, 0, proto_none),
    /* The first byte of a sealed message (seal/seal.h): a number taken, never
     * a message of the codec, so proto_decode refuses it as it refuses a hole. */
    [PROTO_SEALED] = {{PROTO_SEALED, "sealed", 0, 0, 0}, NULL},
};

/* clang-format on */

#define PROTO_TYPE_SLOTS ((int)(sizeof proto_messages / sizeof proto_messages[0]))

static const ProtoMessage *proto_message(int type)
{
    if (type < 0 || type >= PROTO_TYPE_SLOTS || !proto_messages[type].info.name)
        return NULL;
    return &proto_messages[type];
}

const ProtoMessageInfo *proto_message_info(int type)
{
    const ProtoMessage *msg = proto_message(type);
    return msg ? &msg->info : NULL;
}

int proto_message_count(void)
{
    int n = 0;
    for (int t = 0; t < PROTO_TYPE_SLOTS; t++)
        n += proto_messages[t].info.name != NULL;
    return n;
}

const ProtoMessageInfo *proto_message_at(int i)
{
    for (int t = 0; t < PROTO_TYPE_SLOTS; t++)
        if (proto_messages[t].info.name && i-- == 0)
            return &proto_messages[t].info;
    return NULL;
}

/* ---- the writer's walk ---- */

static void proto_w_fields(ProtoWriter *w, const ProtoField *f, const uint8_t *base);

/* Has the field a rule at all? (Most have none: the walk skips the call.) */
static int proto_has_rules(const ProtoField *f)
{
    return f->hi > f->lo || f->ok != NULL;
}

/* The encoder's side of a field's rules: it never writes what the decoder
 * would refuse. */
static void proto_w_rules(ProtoWriter *w, const ProtoField *f, const uint8_t *base, int64_t v)
{
    const char *broken = NULL;
    if (w->rc || f->loose)
        return;
    if (f->hi > f->lo && v < f->lo)
        broken = f->lo_rule ? f->lo_rule : f->rule;
    else if (f->hi > f->lo && v > f->hi)
        broken = f->rule;
    else if (f->ok && !f->ok(base, v))
        broken = f->ok_rule;
    if (broken)
        w->rc = err_set(w->e, ERR_INVALID, "%s = %lld: %s", f->name, (long long)v, broken);
}

static void proto_w_field(ProtoWriter *w, const ProtoField *f, const uint8_t *base,
                          const uint8_t *p)
{
    switch (f->kind) {
    case PK_U64: {
        uint64_t v;
        memcpy(&v, p, sizeof v);
        proto_w_u64(w, v, f->name);
        break;
    }
    case PK_ID: {
        uint64_t v;
        memcpy(&v, p, sizeof v);
        if (!w->rc && !f->loose && v > INT64_MAX)
            w->rc = err_set(w->e, ERR_INVALID, "%s: %llu is over 2^63 - 1", f->name,
                            (unsigned long long)v);
        proto_w_u64(w, v, f->name);
        break;
    }
    case PK_F32: {
        float v;
        memcpy(&v, p, sizeof v);
        proto_w_f32(w, v, f->name);
        break;
    }
    case PK_STR:
        if (proto_has_rules(f))
            proto_w_rules(w, f, base, 0);
        proto_w_str(w, (const char *)p, f->n, f->name);
        break;
    case PK_BYTES: proto_w_bytes(w, p, f->n, f->name); break;
    case PK_STRUCT: proto_w_fields(w, f->sub, p); break;
    case PK_CODEC: f->enc(w, p); break;
    default: {
        int64_t v = proto_load(p, f->kind);
        int64_t top = f->kind == PK_INT_U16 ? 0xFFFF : 0xFF;
        if (!w->rc && (f->kind == PK_INT_U8 || f->kind == PK_INT_U16) && (v < 0 || v > top))
            w->rc = err_set(w->e, ERR_INVALID, "%s: %lld does not fit in %zu bytes", f->name,
                            (long long)v, proto_width(f->kind));
        if (proto_has_rules(f))
            proto_w_rules(w, f, base, v);
        if (f->kind == PK_FLAG)
            v = v != 0;
        proto_w_uint(w, (uint64_t)v, proto_width(f->kind), f->name);
        if (f->kind != PK_LIST && f->kind != PK_LIST16)
            break;
        const uint8_t *item = base + f->at2;
        if (!f->sub)
            proto_w_bytes(w, item, w->rc ? 0 : (size_t)v * f->n, f->item);
        for (int64_t i = 0; f->sub && !w->rc && i < v; i++)
            proto_w_fields(w, f->sub, item + (size_t)i * f->n);
    }
    }
}

static void proto_w_fields(ProtoWriter *w, const ProtoField *f, const uint8_t *base)
{
    for (; f->name && !w->rc; f++) {
        proto_w_field(w, f, base, base + f->at);
        for (unsigned k = 1; k < f->rep; k++)
            proto_w_field(w, f, base, base + f->at + k * proto_mem_size(f));
    }
}

/* ---- the reader's walk ---- */

static void proto_r_fields(ProtoReader *r, const ProtoField *f, uint8_t *base);

static void proto_r_rules(ProtoReader *r, const ProtoField *f, const uint8_t *base, int64_t v)
{
    if (f->hi > f->lo && v < f->lo)
        proto_r_check(r, 0, ERR_INVALID, f->name, f->lo_rule ? f->lo_rule : f->rule);
    else if (f->hi > f->lo && v > f->hi)
        proto_r_check(r, 0, f->code ? f->code : ERR_INVALID, f->name, f->rule);
    if (f->ok)
        proto_r_check(r, f->ok(base, v), ERR_INVALID, f->name, f->ok_rule);
}

static void proto_r_field(ProtoReader *r, const ProtoField *f, uint8_t *base, uint8_t *p)
{
    switch (f->kind) {
    case PK_U64:
    case PK_ID: {
        uint64_t v = f->kind == PK_ID ? proto_r_id(r, f->name) : proto_r_uint(r, 8, f->name);
        memcpy(p, &v, sizeof v);
        break;
    }
    case PK_F32: {
        float v = proto_r_f32(r, f->name);
        memcpy(p, &v, sizeof v);
        break;
    }
    case PK_STR:
        proto_r_str(r, (char *)p, f->n, f->name);
        if (proto_has_rules(f))
            proto_r_rules(r, f, base, 0);
        break;
    case PK_BYTES: proto_r_bytes(r, p, f->n, f->name); break;
    case PK_STRUCT: proto_r_fields(r, f->sub, p); break;
    case PK_CODEC: f->dec(r, p); break;
    default: {
        int64_t v = (int64_t)proto_r_uint(r, proto_width(f->kind), f->name);
        /* Two's complement without implementation-defined conversion. */
        if (f->kind == PK_I32 && v > INT32_MAX)
            v -= INT64_C(1) << 32;
        else if (f->kind == PK_WINNER && v > INT8_MAX)
            v -= 256;
        proto_store(p, f->kind, v);
        if (f->kind == PK_FLAG)
            proto_r_check(r, v <= 1, ERR_INVALID, f->name, "must be 0 or 1");
        if (proto_has_rules(f))
            proto_r_rules(r, f, base, v);
        if ((f->kind != PK_LIST && f->kind != PK_LIST16) || r->rc)
            break;
        uint8_t *item = base + f->at2;
        if (!f->sub)
            proto_r_bytes(r, item, (size_t)v * f->n, f->item);
        for (int64_t i = 0; f->sub && !r->rc && i < v; i++)
            proto_r_fields(r, f->sub, item + (size_t)i * f->n);
    }
    }
}

static void proto_r_fields(ProtoReader *r, const ProtoField *f, uint8_t *base)
{
    for (; f->name && !r->rc; f++) {
        proto_r_field(r, f, base, base + f->at);
        for (unsigned k = 1; k < f->rep; k++)
            proto_r_field(r, f, base, base + f->at + k * proto_mem_size(f));
    }
}

/* ---- messages ---- */

int proto_encode(const ProtoMsg *m, uint8_t *buf, size_t cap, size_t *len, Err *e)
{
    ProtoWriter w = {buf, cap, 0, 0, e};
    const ProtoMessage *msg = proto_message(m->type);
    *len = 0;
    proto_w_u8(&w, m->type, "type");
    proto_w_u32(&w, m->request_id, "request_id");
    if (msg && msg->info.write)
        proto_w_write_id(&w, m->write_id);
    if (msg && msg->fields)
        proto_w_fields(&w, msg->fields, (const uint8_t *)m);
    else if (!w.rc)
        w.rc = err_set(e, ERR_INVALID, "type %u has no encoding", m->type);
    if (!w.rc)
        *len = w.len;
    return w.rc;
}

int proto_decode_header(const uint8_t *buf, size_t len, ProtoMsg *m, Err *e)
{
    ProtoReader r = {buf, len, 0, 0, e};
    m->type = proto_r_u8(&r, "type");
    m->request_id = proto_r_u32(&r, "request_id");
    return r.rc;
}

int proto_decode(const uint8_t *buf, size_t len, ProtoMsg *m, Err *e)
{
    memset(m, 0, sizeof *m);
    int rc = proto_decode_header(buf, len, m, e);
    if (rc)
        return rc;
    ProtoReader r = {buf, len, PROTO_HEADER_BYTES, 0, e};
    /* The header is read first even for an oversized message, so that the
     * error reply can name the request it answers. */
    if (len > PROTO_MAX_MESSAGE)
        return err_set(e, ERR_LIMIT, "message of %zu bytes is over the limit of %d", len,
                       PROTO_MAX_MESSAGE);
    const ProtoMessage *msg = proto_message(m->type);
    if (msg && msg->info.write)
        m->write_id = proto_r_write_id(&r);
    if (!msg || !msg->fields)
        return err_set(e, ERR_NOTFOUND, "type %u is not a message this protocol defines", m->type);
    proto_r_fields(&r, msg->fields, (uint8_t *)m);
    if (!r.rc && r.pos != len)
        r.rc = err_set(e, ERR_INVALID, "%s: %zu trailing bytes after byte %zu", msg->info.name,
                       len - r.pos, r.pos);
    return r.rc;
}

/* ---- names ---- */

const char *proto_type_name(int type)
{
    const ProtoMessage *msg = proto_message(type);
    return msg ? msg->info.name : "unknown";
}

const char *proto_code_name(int code)
{
    static const char *const names[PROTO_CODE_COUNT] = {
        "unknown",   "malformed",  "version", "unknown_type", "state",     "not_logged_in",
        "bad_login", "name_taken", "invalid", "range",        "limit",     "not_found",
        "denied",    "rate",       "storage", "internal",     "no_player", "busy"};
    return code > 0 && code < PROTO_CODE_COUNT ? names[code] : "unknown";
}

uint8_t proto_code_from_err(int err_code)
{
    switch (err_code) {
    case ERR_INVALID: return PROTO_E_INVALID;
    case ERR_RANGE: return PROTO_E_RANGE;
    case ERR_LIMIT: return PROTO_E_LIMIT;
    case ERR_NOTFOUND: return PROTO_E_NOT_FOUND;
    case ERR_DENIED: return PROTO_E_DENIED;
    case ERR_VERSION: return PROTO_E_VERSION;
    case ERR_STATE: return PROTO_E_STATE;
    case ERR_IO:
    case ERR_NOMEM: return PROTO_E_STORAGE;
    default: return PROTO_E_INTERNAL;
    }
}

int proto_code_to_err(int code)
{
    switch (code) {
    case PROTO_E_MALFORMED:
    case PROTO_E_UNKNOWN_TYPE:
    case PROTO_E_INVALID: return ERR_INVALID;
    case PROTO_E_VERSION: return ERR_VERSION;
    case PROTO_E_STATE:
    case PROTO_E_NOT_LOGGED_IN:
    case PROTO_E_RATE:
    case PROTO_E_BUSY: return ERR_STATE;
    case PROTO_E_BAD_LOGIN:
    case PROTO_E_DENIED: return ERR_DENIED;
    case PROTO_E_NAME_TAKEN: return ERR_LIMIT;
    case PROTO_E_RANGE: return ERR_RANGE;
    case PROTO_E_LIMIT: return ERR_LIMIT;
    case PROTO_E_NOT_FOUND:
    case PROTO_E_NO_PLAYER: return ERR_NOTFOUND;
    case PROTO_E_STORAGE: return ERR_IO;
    default: return ERR_INTERNAL;
    }
}

int proto_is_request(int type)
{
    const ProtoMessage *msg = proto_message(type);
    return msg && msg->info.request;
}

int proto_is_write(int type)
{
    const ProtoMessage *msg = proto_message(type);
    return msg && msg->info.write;
}

size_t proto_auth_message(int type, const ProtoBinding *b, const char *name,
                          const uint8_t *public_key, uint8_t *out, size_t cap)
{
    ProtoWriter w = {out, cap, 0, 0, NULL};
    proto_w_bytes(&w, (const uint8_t *)PROTO_AUTH_DOMAIN, sizeof PROTO_AUTH_DOMAIN - 1, "domain");
    proto_w_u8(&w, (unsigned)type & 0xFFu, "type");
    proto_w_bytes(&w, b->challenge, PROTO_CHALLENGE_BYTES, "challenge");
    proto_w_bytes(&w, b->server_kx, PROTO_KX_BYTES, "server_kx");
    proto_w_u8(&w, b->ciphers, "ciphers");
    proto_w_bytes(&w, b->client_kx, PROTO_KX_BYTES, "client_kx");
    proto_w_u8(&w, b->cipher, "cipher");
    proto_w_str(&w, name, PROTO_MAX_NAME, "name");
    if (public_key)
        proto_w_bytes(&w, public_key, PROTO_KEY_BYTES, "public_key");
    return w.rc ? 0 : w.len;
}
