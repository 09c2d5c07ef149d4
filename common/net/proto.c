/* proto: the codec of the wire protocol (see proto.h and docs/protocol.md).
 *
 * A ProtoWriter and a ProtoReader walk a byte buffer; each records the first
 * failure and turns every later call into a no-op, so an encoder or decoder is a
 * straight list of fields with one check at the end. The reader checks that
 * every length it is about to read lies inside the buffer before touching it.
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

static uint8_t *proto_w_room(ProtoWriter *w, size_t n, const char *field)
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

static void proto_w_uint(ProtoWriter *w, uint64_t v, size_t bytes, const char *field)
{
    uint8_t *p = proto_w_room(w, bytes, field);
    for (size_t i = 0; p && i < bytes; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

static void proto_w_u8(ProtoWriter *w, unsigned v, const char *f)
{
    proto_w_uint(w, v, 1, f);
}
static void proto_w_u16(ProtoWriter *w, unsigned v, const char *f)
{
    proto_w_uint(w, v, 2, f);
}
static void proto_w_u32(ProtoWriter *w, uint32_t v, const char *f)
{
    proto_w_uint(w, v, 4, f);
}
static void proto_w_u64(ProtoWriter *w, uint64_t v, const char *f)
{
    proto_w_uint(w, v, 8, f);
}
static void proto_w_i32(ProtoWriter *w, int v, const char *f)
{
    proto_w_uint(w, (uint32_t)v, 4, f);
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

static const uint8_t *proto_r_take(ProtoReader *r, size_t n, const char *field)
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

static uint64_t proto_r_uint(ProtoReader *r, size_t bytes, const char *field)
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
static uint16_t proto_r_u16(ProtoReader *r, const char *f)
{
    return (uint16_t)proto_r_uint(r, 2, f);
}
static uint32_t proto_r_u32(ProtoReader *r, const char *f)
{
    return (uint32_t)proto_r_uint(r, 4, f);
}
static int proto_r_i32(ProtoReader *r, const char *f)
{
    uint32_t u = proto_r_u32(r, f);
    /* Two's complement without implementation-defined conversion. */
    return u <= INT32_MAX ? (int)u : -(int)(UINT32_MAX - u) - 1;
}

/* Fails unless cond holds; the message names the field at the current offset. */
static int proto_r_check(ProtoReader *r, int cond, int code, const char *field, const char *what)
{
    if (r->rc || cond)
        return !r->rc;
    r->rc = err_set(r->e, code, "%s before byte %zu: %s", field, r->pos, what);
    return 0;
}

/* Ids are SQLite rowids on the server: positive and below 2^63. */
static uint64_t proto_r_id(ProtoReader *r, const char *field)
{
    uint64_t v = proto_r_uint(r, 8, field);
    proto_r_check(r, v <= INT64_MAX, ERR_INVALID, field, "id above 2^63 - 1");
    return v;
}

static uint8_t proto_r_flag(ProtoReader *r, const char *field)
{
    uint8_t v = proto_r_u8(r, field);
    proto_r_check(r, v <= 1, ERR_INVALID, field, "must be 0 or 1");
    return v;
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

static void proto_w_attack(ProtoWriter *w, const Attack *a)
{
    proto_w_str(w, a->name, PROTO_MAX_ATTACK_NAME, "attack.name");
    if (!w->rc && a->interp != INTERP_SLERP && a->interp != INTERP_NLERP)
        w->rc =
            err_set(w->e, ERR_INVALID, "attack.interp: %d is not slerp or nlerp", (int)a->interp);
    proto_w_u8(w, (unsigned)a->interp, "attack.interp");
    const ArmPose *pose[2] = {&a->start, &a->end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            proto_w_f32(w, pose[k]->deg[b].x, "attack pose");
            proto_w_f32(w, pose[k]->deg[b].y, "attack pose");
            proto_w_f32(w, pose[k]->deg[b].z, "attack pose");
        }
}

static void proto_r_attack(ProtoReader *r, Attack *a)
{
    proto_r_str(r, a->name, PROTO_MAX_ATTACK_NAME, "attack.name");
    uint8_t interp = proto_r_u8(r, "attack.interp");
    proto_r_check(r, interp <= INTERP_NLERP, ERR_INVALID, "attack.interp",
                  "must be 0 (slerp) or 1 (nlerp)");
    a->interp = interp == INTERP_NLERP ? INTERP_NLERP : INTERP_SLERP;
    proto_r_poses(r, &a->start, &a->end);
}

/* Stats travel as the server computed them; contact_zone is -1 or a HURT_*. */
static void proto_w_stats(ProtoWriter *w, const AttackStats *s)
{
    proto_w_i32(w, s->startup_ticks, "stats.startup_ticks");
    proto_w_i32(w, s->active_ticks, "stats.active_ticks");
    proto_w_i32(w, s->recovery_ticks, "stats.recovery_ticks");
    proto_w_f32(w, s->reach_m, "stats.reach_m");
    proto_w_f32(w, s->peak_tip_speed_mps, "stats.peak_tip_speed_mps");
    proto_w_i32(w, s->damage, "stats.damage");
    proto_w_i32(w, s->contact_zone, "stats.contact_zone");
    proto_w_i32(w, s->contact_tick, "stats.contact_tick");
    proto_w_f32(w, s->contact_speed_mps, "stats.contact_speed_mps");
}

static void proto_r_stats(ProtoReader *r, AttackStats *s)
{
    s->startup_ticks = proto_r_i32(r, "stats.startup_ticks");
    s->active_ticks = proto_r_i32(r, "stats.active_ticks");
    s->recovery_ticks = proto_r_i32(r, "stats.recovery_ticks");
    s->reach_m = proto_r_f32(r, "stats.reach_m");
    s->peak_tip_speed_mps = proto_r_f32(r, "stats.peak_tip_speed_mps");
    s->damage = proto_r_i32(r, "stats.damage");
    s->contact_zone = proto_r_i32(r, "stats.contact_zone");
    proto_r_check(r, s->contact_zone >= -1 && s->contact_zone < HURT_COUNT, ERR_INVALID,
                  "stats.contact_zone", "not -1 or a hurt zone");
    s->contact_tick = proto_r_i32(r, "stats.contact_tick");
    s->contact_speed_mps = proto_r_f32(r, "stats.contact_speed_mps");
}

/* A write's id: nonzero, below 2^63 (a SQLite integer on the server). */
static void proto_w_write_id(ProtoWriter *w, uint64_t v)
{
    if (!w->rc && (v == 0 || v > INT64_MAX))
        w->rc = err_set(w->e, ERR_INVALID, "write_id: %llu is not 1 .. 2^63 - 1",
                        (unsigned long long)v);
    proto_w_u64(w, v, "write_id");
}

static uint64_t proto_r_write_id(ProtoReader *r)
{
    uint64_t v = proto_r_id(r, "write_id");
    proto_r_check(r, v != 0, ERR_INVALID, "write_id", "must not be 0");
    return v;
}

static void proto_w_loadout(ProtoWriter *w, const ProtoLoadout *l)
{
    if (!w->rc && l->count > PROTO_LOADOUT_MAX)
        w->rc =
            err_set(w->e, ERR_INVALID, "loadout.count: %u is over %d", l->count, PROTO_LOADOUT_MAX);
    proto_w_u8(w, l->count, "loadout.count");
    for (unsigned i = 0; !w->rc && i < l->count; i++)
        proto_w_u64(w, l->attack_id[i], "loadout.attack_id");
}

static void proto_r_loadout(ProtoReader *r, ProtoLoadout *l)
{
    l->count = proto_r_u8(r, "loadout.count");
    if (!proto_r_check(r, l->count <= PROTO_LOADOUT_MAX, ERR_LIMIT, "loadout.count",
                       "more attacks than a loadout holds"))
        return;
    for (unsigned i = 0; i < l->count; i++)
        l->attack_id[i] = proto_r_id(r, "loadout.attack_id");
}

/* An id the wire carries: below 2^63 (a SQLite row id on the server). */
static void proto_w_id(ProtoWriter *w, uint64_t v, const char *field)
{
    if (!w->rc && v > INT64_MAX)
        w->rc =
            err_set(w->e, ERR_INVALID, "%s: %llu is over 2^63 - 1", field, (unsigned long long)v);
    proto_w_u64(w, v, field);
}

static uint64_t proto_r_u64(ProtoReader *r, const char *f)
{
    return proto_r_uint(r, 8, f);
}

/* A signed byte: -1 .. 1 (a winner). */
static void proto_w_winner(ProtoWriter *w, int v, const char *field)
{
    if (!w->rc && (v < -1 || v > 1))
        w->rc = err_set(w->e, ERR_INVALID, "%s: %d is not -1, 0 or 1", field, v);
    proto_w_u8(w, (unsigned)(uint8_t)(int8_t)v, field);
}

static int8_t proto_r_winner(ProtoReader *r, const char *field)
{
    uint8_t u = proto_r_u8(r, field);
    proto_r_check(r, u <= 1 || u == 0xFF, ERR_INVALID, field, "must be -1, 0 or 1");
    return u == 0xFF ? (int8_t)-1 : (int8_t)u;
}

/* A u8 that must be at most max (an enum). */
static void proto_w_enum(ProtoWriter *w, unsigned v, unsigned max, const char *field)
{
    if (!w->rc && v > max)
        w->rc = err_set(w->e, ERR_INVALID, "%s: %u is over %u", field, v, max);
    proto_w_u8(w, v, field);
}

static uint8_t proto_r_enum(ProtoReader *r, unsigned max, const char *field, const char *what)
{
    uint8_t v = proto_r_u8(r, field);
    proto_r_check(r, v <= max, ERR_INVALID, field, what);
    return v;
}

/* A request for one page of a list: which list (an enum up to which_max), an
 * id to start from, and how many (1 .. limit_max). */
typedef struct ProtoPage {
    unsigned which_max, limit_max;
    const char *which, *from, *limit; /* the fields' names */
    const char *which_rule;
} ProtoPage;

static const ProtoPage proto_attack_page = {PROTO_LIST_SHARED, PROTO_LIST_MAX,
                                            "list.which",      "list.after_id",
                                            "list.limit",      "must be 0 (mine) or 1 (shared)"};
static const ProtoPage proto_match_page = {
    PROTO_MATCHES_RECENT,   PROTO_MATCH_LIST_MAX, "match_list.which",
    "match_list.before_id", "match_list.limit",   "must be 0 (live), 1 (mine) or 2 (recent)"};

static void proto_w_page(ProtoWriter *w, const ProtoPage *pg, unsigned which, uint64_t from,
                         unsigned limit)
{
    if (!w->rc && (which > pg->which_max || limit == 0 || limit > pg->limit_max))
        w->rc = err_set(w->e, ERR_INVALID, "%s %u or %s %u out of range", pg->which, which,
                        pg->limit, limit);
    proto_w_u8(w, which, pg->which);
    proto_w_id(w, from, pg->from);
    proto_w_u8(w, limit, pg->limit);
}

static void proto_r_page(ProtoReader *r, const ProtoPage *pg, uint8_t *which, uint64_t *from,
                         uint8_t *limit)
{
    *which = proto_r_enum(r, pg->which_max, pg->which, pg->which_rule);
    *from = proto_r_id(r, pg->from);
    *limit = proto_r_u8(r, pg->limit);
    proto_r_check(r, *limit >= 1, ERR_INVALID, pg->limit, "must be at least 1");
    proto_r_check(r, *limit <= pg->limit_max, ERR_LIMIT, pg->limit, "over the page size cap");
}

static void proto_w_queue(ProtoWriter *w, const ProtoQueue *q)
{
    proto_w_enum(w, q->mode, PROTO_QUEUE_BOT, "queue.mode");
    if (!w->rc && (q->mode == PROTO_QUEUE_BOT) != (q->bot[0] != '\0'))
        w->rc = err_set(w->e, ERR_INVALID, "queue.bot: a bot name goes with mode 1 only");
    proto_w_str(w, q->bot, PROTO_MAX_BOT, "queue.bot");
    proto_w_u8(w, q->rounds_to_win, "queue.rounds_to_win");
    proto_w_u8(w, q->round_seconds, "queue.round_seconds");
    proto_w_loadout(w, &q->loadout);
}

static void proto_r_queue(ProtoReader *r, ProtoQueue *q)
{
    q->mode = proto_r_enum(r, PROTO_QUEUE_BOT, "queue.mode", "must be 0 (player) or 1 (bot)");
    proto_r_str(r, q->bot, PROTO_MAX_BOT, "queue.bot");
    proto_r_check(r, (q->mode == PROTO_QUEUE_BOT) == (q->bot[0] != '\0'), ERR_INVALID, "queue.bot",
                  "a bot name goes with mode 1, and only with it");
    q->rounds_to_win = proto_r_u8(r, "queue.rounds_to_win");
    q->round_seconds = proto_r_u8(r, "queue.round_seconds");
    proto_r_loadout(r, &q->loadout);
}

static void proto_w_names(ProtoWriter *w, const char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1],
                          const char *field)
{
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        proto_w_str(w, name[f], PROTO_MAX_FIGHTER, field);
}

static void proto_r_names(ProtoReader *r, char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1],
                          const char *field)
{
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        proto_r_str(r, name[f], PROTO_MAX_FIGHTER, field);
}

static void proto_w_start(ProtoWriter *w, const ProtoMatchStart *s)
{
    proto_w_id(w, s->match_id, "match_start.match_id");
    proto_w_enum(w, s->side, PROTO_SIDE_SPECTATOR, "match_start.side");
    proto_w_names(w, s->name, "match_start.name");
    proto_w_u16(w, s->sim_version, "match_start.sim_version");
    proto_w_u64(w, s->rig_digest, "match_start.rig_digest");
    proto_w_u64(w, s->setup_digest, "match_start.setup_digest");
    const MatchOptions *o = &s->options;
    if (!w->rc && (o->rounds_to_win < 0 || o->rounds_to_win > 0xFF || o->round_ticks < 0 ||
                   o->round_ticks > 0xFFFF || o->health < 0 || o->health > 0xFFFF))
        w->rc = err_set(w->e, ERR_INVALID, "match_start.options: %d, %d, %d do not fit",
                        o->rounds_to_win, o->round_ticks, o->health);
    proto_w_u8(w, (unsigned)o->rounds_to_win & 0xFFu, "match_start.rounds_to_win");
    proto_w_u16(w, (unsigned)o->round_ticks & 0xFFFFu, "match_start.round_ticks");
    proto_w_u16(w, (unsigned)o->health & 0xFFFFu, "match_start.health");
    proto_w_u64(w, o->seed, "match_start.seed");
    proto_w_u8(w, s->input_delay, "match_start.input_delay");
    proto_w_u16(w, s->lead_ticks, "match_start.lead_ticks");
    proto_w_u32(w, s->tick, "match_start.tick");
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        if (!w->rc && s->loadout_count[f] > PROTO_LOADOUT_MAX)
            w->rc = err_set(w->e, ERR_INVALID, "match_start.loadout_count: %u is over %d",
                            s->loadout_count[f], PROTO_LOADOUT_MAX);
        proto_w_u8(w, s->loadout_count[f], "match_start.loadout_count");
        for (unsigned i = 0; !w->rc && i < s->loadout_count[f]; i++)
            proto_w_attack(w, &s->loadout[f][i]);
    }
}

static void proto_r_start(ProtoReader *r, ProtoMatchStart *s)
{
    s->match_id = proto_r_id(r, "match_start.match_id");
    s->side = proto_r_enum(r, PROTO_SIDE_SPECTATOR, "match_start.side",
                           "must be 0, 1 (a fighter) or 2 (a spectator)");
    proto_r_names(r, s->name, "match_start.name");
    s->sim_version = proto_r_u16(r, "match_start.sim_version");
    s->rig_digest = proto_r_u64(r, "match_start.rig_digest");
    s->setup_digest = proto_r_u64(r, "match_start.setup_digest");
    s->options.rounds_to_win = proto_r_u8(r, "match_start.rounds_to_win");
    s->options.round_ticks = proto_r_u16(r, "match_start.round_ticks");
    s->options.health = proto_r_u16(r, "match_start.health");
    s->options.seed = proto_r_u64(r, "match_start.seed");
    s->input_delay = proto_r_u8(r, "match_start.input_delay");
    s->lead_ticks = proto_r_u16(r, "match_start.lead_ticks");
    s->tick = proto_r_u32(r, "match_start.tick");
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        s->loadout_count[f] = proto_r_u8(r, "match_start.loadout_count");
        if (!proto_r_check(r, s->loadout_count[f] <= PROTO_LOADOUT_MAX, ERR_LIMIT,
                           "match_start.loadout_count", "more attacks than a loadout holds"))
            return;
        for (unsigned i = 0; i < s->loadout_count[f]; i++)
            proto_r_attack(r, &s->loadout[f][i]);
    }
}

static void proto_w_result(ProtoWriter *w, const ProtoResult *res)
{
    proto_w_winner(w, res->winner, "result.winner");
    proto_w_enum(w, res->outcome, PROTO_OUTCOME_UNFINISHED, "result.outcome");
    proto_w_enum(w, res->reason, PROTO_END_NONE, "result.reason");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        proto_w_u8(w, res->rounds_won[f], "result.rounds_won");
}

static void proto_r_result(ProtoReader *r, ProtoResult *res)
{
    res->winner = proto_r_winner(r, "result.winner");
    res->outcome = proto_r_enum(r, PROTO_OUTCOME_UNFINISHED, "result.outcome",
                                "must be 0 (finished), 1 (forfeit) or 2 (unfinished)");
    res->reason = proto_r_enum(r, PROTO_END_NONE, "result.reason",
                               "must be 0 (ko), 1 (time), 2 (forfeit) or 3 (none)");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        res->rounds_won[f] = proto_r_u8(r, "result.rounds_won");
}

static void proto_w_end(ProtoWriter *w, const ProtoMatchEnd *m)
{
    proto_w_id(w, m->match_id, "match_end.match_id");
    proto_w_result(w, &m->result);
    proto_w_u32(w, m->ticks, "match_end.ticks");
    proto_w_u64(w, m->final_hash, "match_end.final_hash");
    proto_w_u32(w, m->worst_late_us, "match_end.worst_late_us");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        proto_w_u32(w, m->repeated[f], "match_end.repeated");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        proto_w_u32(w, m->late[f], "match_end.late");
    proto_w_enum(w, m->stored, 1, "match_end.stored");
    proto_w_str(w, m->text, PROTO_MAX_TEXT, "match_end.text");
}

static void proto_r_end(ProtoReader *r, ProtoMatchEnd *m)
{
    m->match_id = proto_r_id(r, "match_end.match_id");
    proto_r_result(r, &m->result);
    m->ticks = proto_r_u32(r, "match_end.ticks");
    m->final_hash = proto_r_u64(r, "match_end.final_hash");
    m->worst_late_us = proto_r_u32(r, "match_end.worst_late_us");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        m->repeated[f] = proto_r_u32(r, "match_end.repeated");
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        m->late[f] = proto_r_u32(r, "match_end.late");
    m->stored = proto_r_flag(r, "match_end.stored");
    proto_r_str(r, m->text, PROTO_MAX_TEXT, "match_end.text");
}

static void proto_w_replay(ProtoWriter *w, const ProtoReplay *p)
{
    if (!w->rc && (p->total > REPLAY_MAX_BYTES || p->count > PROTO_REPLAY_CHUNK ||
                   p->offset > p->total || p->count > p->total - p->offset))
        w->rc =
            err_set(w->e, ERR_INVALID, "replay: %u bytes at offset %u of %u break the chunk rules",
                    p->count, p->offset, p->total);
    proto_w_id(w, p->match_id, "replay.match_id");
    proto_w_u32(w, p->total, "replay.total");
    proto_w_u32(w, p->offset, "replay.offset");
    proto_w_u16(w, p->count, "replay.count");
    proto_w_bytes(w, p->bytes, w->rc ? 0 : p->count, "replay.bytes");
}

static void proto_r_replay(ProtoReader *r, ProtoReplay *p)
{
    p->match_id = proto_r_id(r, "replay.match_id");
    p->total = proto_r_u32(r, "replay.total");
    proto_r_check(r, p->total <= REPLAY_MAX_BYTES, ERR_LIMIT, "replay.total",
                  "over the largest replay (REPLAY_MAX_BYTES)");
    p->offset = proto_r_u32(r, "replay.offset");
    proto_r_check(r, p->offset <= p->total, ERR_INVALID, "replay.offset", "past the blob's end");
    p->count = proto_r_u16(r, "replay.count");
    if (!proto_r_check(r, p->count <= PROTO_REPLAY_CHUNK, ERR_LIMIT, "replay.count",
                       "over the chunk size cap") ||
        !proto_r_check(r, p->count <= p->total - p->offset, ERR_INVALID, "replay.count",
                       "runs past the blob's end"))
        return;
    proto_r_bytes(r, p->bytes, p->count, "replay.bytes");
}

static void proto_w_match_info(ProtoWriter *w, const ProtoMatchInfo *i)
{
    proto_w_id(w, i->match_id, "match.match_id");
    proto_w_enum(w, i->live, 1, "match.live");
    proto_w_names(w, i->name, "match.name");
    proto_w_result(w, &i->result);
    proto_w_u64(w, i->started_at, "match.started_at");
    proto_w_u32(w, i->ticks, "match.ticks");
    proto_w_u64(w, i->final_hash, "match.final_hash");
    proto_w_u16(w, i->spectators, "match.spectators");
}

static void proto_r_match_info(ProtoReader *r, ProtoMatchInfo *i)
{
    i->match_id = proto_r_id(r, "match.match_id");
    i->live = proto_r_flag(r, "match.live");
    proto_r_names(r, i->name, "match.name");
    proto_r_result(r, &i->result);
    i->started_at = proto_r_u64(r, "match.started_at");
    i->ticks = proto_r_u32(r, "match.ticks");
    i->final_hash = proto_r_u64(r, "match.final_hash");
    i->spectators = proto_r_u16(r, "match.spectators");
}

/* ---- messages ---- */

/* hello_ok's ciphers: known bits, ChaCha20-Poly1305 (which every end runs)
 * among them; a login's cipher: one known cipher. */
static int proto_ciphers_ok(unsigned set)
{
    return (set & ~(unsigned)PROTO_CIPHERS_KNOWN) == 0 && (set & PROTO_CIPHER_CHACHA20_POLY1305);
}

static int proto_cipher_ok(unsigned cipher)
{
    return cipher == PROTO_CIPHER_CHACHA20_POLY1305 || cipher == PROTO_CIPHER_AES256_GCM ||
           cipher == PROTO_CIPHER_NONE;
}

int proto_encode(const ProtoMsg *m, uint8_t *buf, size_t cap, size_t *len, Err *e)
{
    ProtoWriter w = {buf, cap, 0, 0, e};
    *len = 0;
    proto_w_u8(&w, m->type, "type");
    proto_w_u32(&w, m->request_id, "request_id");
    if (proto_is_write(m->type))
        proto_w_write_id(&w, m->write_id);
    switch (m->type) {
    case PROTO_HELLO:
        proto_w_u16(&w, m->u.hello.version, "hello.version");
        proto_w_str(&w, m->u.hello.software, PROTO_MAX_SOFTWARE, "hello.software");
        proto_w_str(&w, m->u.hello.software_version, PROTO_MAX_SOFTWARE, "hello.software_version");
        break;
    case PROTO_HELLO_OK:
        proto_w_u16(&w, m->u.hello_ok.version, "hello_ok.version");
        proto_w_str(&w, m->u.hello_ok.software, PROTO_MAX_SOFTWARE, "hello_ok.software");
        proto_w_str(&w, m->u.hello_ok.software_version, PROTO_MAX_SOFTWARE,
                    "hello_ok.software_version");
        proto_w_bytes(&w, m->u.hello_ok.challenge, PROTO_CHALLENGE_BYTES, "hello_ok.challenge");
        proto_w_bytes(&w, m->u.hello_ok.kx_public, PROTO_KX_BYTES, "hello_ok.kx_public");
        if (!w.rc && !proto_ciphers_ok(m->u.hello_ok.ciphers))
            w.rc = err_set(e, ERR_INVALID, "hello_ok.ciphers: 0x%02x is not a set with ChaCha20",
                           m->u.hello_ok.ciphers);
        proto_w_u8(&w, m->u.hello_ok.ciphers, "hello_ok.ciphers");
        if (!w.rc && (m->u.hello_ok.rate == 0 || m->u.hello_ok.burst < m->u.hello_ok.rate))
            w.rc = err_set(e, ERR_INVALID, "hello_ok: rate %u or burst %u out of range",
                           m->u.hello_ok.rate, m->u.hello_ok.burst);
        proto_w_u32(&w, m->u.hello_ok.rate, "hello_ok.rate");
        proto_w_u32(&w, m->u.hello_ok.burst, "hello_ok.burst");
        break;
    case PROTO_ERROR:
        if (!w.rc && (m->u.error.code == 0 || m->u.error.code >= PROTO_CODE_COUNT))
            w.rc = err_set(e, ERR_INVALID, "error.code: %u is not a code", m->u.error.code);
        proto_w_u8(&w, m->u.error.code, "error.code");
        proto_w_u8(&w, m->u.error.request_type, "error.request_type");
        proto_w_str(&w, m->u.error.text, PROTO_MAX_TEXT, "error.text");
        break;
    case PROTO_REGISTER:
        proto_w_str(&w, m->u.auth.name, PROTO_MAX_NAME, "register.name");
        proto_w_bytes(&w, m->u.auth.public_key, PROTO_KEY_BYTES, "register.public_key");
        proto_w_bytes(&w, m->u.auth.kx_public, PROTO_KX_BYTES, "register.kx_public");
        if (!w.rc && !proto_cipher_ok(m->u.auth.cipher))
            w.rc = err_set(e, ERR_INVALID, "register.cipher: 0x%02x is not a cipher",
                           m->u.auth.cipher);
        proto_w_u8(&w, m->u.auth.cipher, "register.cipher");
        proto_w_bytes(&w, m->u.auth.signature, PROTO_SIG_BYTES, "register.signature");
        break;
    case PROTO_LOGIN:
        proto_w_str(&w, m->u.auth.name, PROTO_MAX_NAME, "login.name");
        proto_w_bytes(&w, m->u.auth.kx_public, PROTO_KX_BYTES, "login.kx_public");
        if (!w.rc && !proto_cipher_ok(m->u.auth.cipher))
            w.rc = err_set(e, ERR_INVALID, "login.cipher: 0x%02x is not a cipher", m->u.auth.cipher);
        proto_w_u8(&w, m->u.auth.cipher, "login.cipher");
        proto_w_bytes(&w, m->u.auth.signature, PROTO_SIG_BYTES, "login.signature");
        break;
    case PROTO_REGISTER_OK:
    case PROTO_LOGIN_OK:
        proto_w_u64(&w, m->u.player.player_id, "player_id");
        if (m->type == PROTO_REGISTER_OK)
            proto_w_u8(&w, m->u.player.created ? 1u : 0u, "register_ok.created");
        break;
    case PROTO_ATTACK_SAVE:
        if (!w.rc && m->u.save.privacy > PROTO_PRIVACY_PRIVATE)
            w.rc = err_set(e, ERR_INVALID, "save.privacy: %u is not keep, shared or private",
                           m->u.save.privacy);
        proto_w_u64(&w, m->u.save.attack_id, "save.attack_id");
        proto_w_u8(&w, m->u.save.privacy, "save.privacy");
        proto_w_attack(&w, &m->u.save.attack);
        break;
    case PROTO_ATTACK_SAVED:
        proto_w_u64(&w, m->u.saved.attack_id, "saved.attack_id");
        proto_w_u8(&w, m->u.saved.shared ? 1u : 0u, "saved.shared");
        proto_w_stats(&w, &m->u.saved.stats);
        break;
    case PROTO_ATTACK_GET:
    case PROTO_ATTACK_DELETE: proto_w_u64(&w, m->u.id.id, "attack_id"); break;
    case PROTO_ATTACK:
        proto_w_u64(&w, m->u.attack.attack_id, "attack.attack_id");
        proto_w_str(&w, m->u.attack.owner, PROTO_MAX_NAME, "attack.owner");
        proto_w_u8(&w, m->u.attack.shared ? 1u : 0u, "attack.shared");
        proto_w_attack(&w, &m->u.attack.attack);
        proto_w_stats(&w, &m->u.attack.stats);
        break;
    case PROTO_ATTACK_LIST:
        proto_w_page(&w, &proto_attack_page, m->u.list.which, m->u.list.after_id, m->u.list.limit);
        break;
    case PROTO_ATTACK_LIST_OK:
        if (!w.rc && m->u.list_ok.count > PROTO_LIST_MAX)
            w.rc = err_set(e, ERR_INVALID, "list_ok.count: %u is over %d", m->u.list_ok.count,
                           PROTO_LIST_MAX);
        proto_w_u64(&w, m->u.list_ok.next_after, "list_ok.next_after");
        proto_w_u8(&w, m->u.list_ok.count, "list_ok.count");
        for (unsigned i = 0; !w.rc && i < m->u.list_ok.count; i++) {
            const ProtoListEntry *en = &m->u.list_ok.entry[i];
            proto_w_u64(&w, en->attack_id, "entry.attack_id");
            proto_w_str(&w, en->name, PROTO_MAX_ATTACK_NAME, "entry.name");
            proto_w_str(&w, en->owner, PROTO_MAX_NAME, "entry.owner");
            proto_w_u8(&w, en->shared ? 1u : 0u, "entry.shared");
            proto_w_stats(&w, &en->stats);
        }
        break;
    case PROTO_OK:
    case PROTO_LOADOUT_GET: break;
    case PROTO_LOADOUT_SET:
    case PROTO_LOADOUT: proto_w_loadout(&w, &m->u.loadout); break;
    case PROTO_INPUT:
        if (!w.rc && (m->u.input.count == 0 || m->u.input.count > PROTO_INPUT_HISTORY))
            w.rc = err_set(e, ERR_INVALID, "input.count: %u is not 1 .. %d", m->u.input.count,
                           PROTO_INPUT_HISTORY);
        proto_w_id(&w, m->u.input.match_id, "input.match_id");
        proto_w_u32(&w, m->u.input.tick, "input.tick");
        proto_w_u8(&w, m->u.input.count, "input.count");
        for (unsigned i = 0; !w.rc && i < m->u.input.count; i++) {
            if (m->u.input.input[i] & ~PROTO_IN_ALL)
                w.rc = err_set(e, ERR_INVALID, "input.input[%u]: reserved bit set", i);
            proto_w_u8(&w, m->u.input.input[i], "input.input");
        }
        break;
    case PROTO_QUEUE: proto_w_queue(&w, &m->u.queue); break;
    case PROTO_MATCH_START: proto_w_start(&w, &m->u.start); break;
    case PROTO_SNAPSHOT:
        proto_w_id(&w, m->u.snapshot.match_id, "snapshot.match_id");
        proto_w_u32(&w, m->u.snapshot.tick, "snapshot.tick");
        proto_w_u64(&w, m->u.snapshot.hash, "snapshot.hash");
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            proto_w_u32(&w, m->u.snapshot.input_next[f], "snapshot.input_next");
        proto_w_bytes(&w, m->u.snapshot.state, PROTO_STATE_BYTES, "snapshot.state");
        break;
    case PROTO_MATCH_END: proto_w_end(&w, &m->u.end); break;
    case PROTO_REPLAY_GET:
        proto_w_id(&w, m->u.replay_get.match_id, "replay_get.match_id");
        proto_w_u32(&w, m->u.replay_get.offset, "replay_get.offset");
        break;
    case PROTO_REPLAY: proto_w_replay(&w, &m->u.replay); break;
    case PROTO_MATCH_LIST:
        proto_w_page(&w, &proto_match_page, m->u.match_list.which, m->u.match_list.before_id,
                     m->u.match_list.limit);
        break;
    case PROTO_MATCH_LIST_OK:
        if (!w.rc && m->u.match_list_ok.count > PROTO_MATCH_LIST_MAX)
            w.rc = err_set(e, ERR_INVALID, "match_list_ok.count: %u is over %d",
                           m->u.match_list_ok.count, PROTO_MATCH_LIST_MAX);
        proto_w_id(&w, m->u.match_list_ok.next_before, "match_list_ok.next_before");
        proto_w_u8(&w, m->u.match_list_ok.count, "match_list_ok.count");
        for (unsigned i = 0; !w.rc && i < m->u.match_list_ok.count; i++)
            proto_w_match_info(&w, &m->u.match_list_ok.entry[i]);
        break;
    case PROTO_WATCH: proto_w_id(&w, m->u.watch.id, "watch.match_id"); break;
    case PROTO_LEAVE: break;
    default:
        if (!w.rc)
            w.rc = err_set(e, ERR_INVALID, "type %u has no encoding", m->type);
    }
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
    if (proto_is_write(m->type))
        m->write_id = proto_r_write_id(&r);
    switch (m->type) {
    case PROTO_HELLO:
        m->u.hello.version = proto_r_u16(&r, "hello.version");
        proto_r_str(&r, m->u.hello.software, PROTO_MAX_SOFTWARE, "hello.software");
        proto_r_str(&r, m->u.hello.software_version, PROTO_MAX_SOFTWARE, "hello.software_version");
        break;
    case PROTO_HELLO_OK:
        m->u.hello_ok.version = proto_r_u16(&r, "hello_ok.version");
        proto_r_str(&r, m->u.hello_ok.software, PROTO_MAX_SOFTWARE, "hello_ok.software");
        proto_r_str(&r, m->u.hello_ok.software_version, PROTO_MAX_SOFTWARE,
                    "hello_ok.software_version");
        proto_r_bytes(&r, m->u.hello_ok.challenge, PROTO_CHALLENGE_BYTES, "hello_ok.challenge");
        proto_r_bytes(&r, m->u.hello_ok.kx_public, PROTO_KX_BYTES, "hello_ok.kx_public");
        m->u.hello_ok.ciphers = proto_r_u8(&r, "hello_ok.ciphers");
        proto_r_check(&r, proto_ciphers_ok(m->u.hello_ok.ciphers), ERR_INVALID,
                      "hello_ok.ciphers", "must be known ciphers, ChaCha20-Poly1305 among them");
        m->u.hello_ok.rate = proto_r_u32(&r, "hello_ok.rate");
        proto_r_check(&r, m->u.hello_ok.rate >= 1, ERR_INVALID, "hello_ok.rate",
                      "must be at least 1");
        m->u.hello_ok.burst = proto_r_u32(&r, "hello_ok.burst");
        proto_r_check(&r, m->u.hello_ok.burst >= m->u.hello_ok.rate, ERR_INVALID, "hello_ok.burst",
                      "must be at least the rate");
        break;
    case PROTO_ERROR:
        m->u.error.code = proto_r_u8(&r, "error.code");
        proto_r_check(&r, m->u.error.code > 0 && m->u.error.code < PROTO_CODE_COUNT, ERR_INVALID,
                      "error.code", "not a known code");
        m->u.error.request_type = proto_r_u8(&r, "error.request_type");
        proto_r_str(&r, m->u.error.text, PROTO_MAX_TEXT, "error.text");
        break;
    case PROTO_REGISTER:
        proto_r_str(&r, m->u.auth.name, PROTO_MAX_NAME, "register.name");
        proto_r_bytes(&r, m->u.auth.public_key, PROTO_KEY_BYTES, "register.public_key");
        proto_r_bytes(&r, m->u.auth.kx_public, PROTO_KX_BYTES, "register.kx_public");
        m->u.auth.cipher = proto_r_u8(&r, "register.cipher");
        proto_r_check(&r, proto_cipher_ok(m->u.auth.cipher), ERR_INVALID, "register.cipher",
                      "not a cipher");
        proto_r_bytes(&r, m->u.auth.signature, PROTO_SIG_BYTES, "register.signature");
        break;
    case PROTO_LOGIN:
        proto_r_str(&r, m->u.auth.name, PROTO_MAX_NAME, "login.name");
        proto_r_bytes(&r, m->u.auth.kx_public, PROTO_KX_BYTES, "login.kx_public");
        m->u.auth.cipher = proto_r_u8(&r, "login.cipher");
        proto_r_check(&r, proto_cipher_ok(m->u.auth.cipher), ERR_INVALID, "login.cipher",
                      "not a cipher");
        proto_r_bytes(&r, m->u.auth.signature, PROTO_SIG_BYTES, "login.signature");
        break;
    case PROTO_REGISTER_OK:
    case PROTO_LOGIN_OK:
        m->u.player.player_id = proto_r_id(&r, "player_id");
        if (m->type == PROTO_REGISTER_OK)
            m->u.player.created = proto_r_flag(&r, "register_ok.created");
        break;
    case PROTO_ATTACK_SAVE:
        m->u.save.attack_id = proto_r_id(&r, "save.attack_id");
        m->u.save.privacy = proto_r_u8(&r, "save.privacy");
        proto_r_check(&r, m->u.save.privacy <= PROTO_PRIVACY_PRIVATE, ERR_INVALID, "save.privacy",
                      "must be 0 (keep), 1 (shared) or 2 (private)");
        proto_r_attack(&r, &m->u.save.attack);
        break;
    case PROTO_ATTACK_SAVED:
        m->u.saved.attack_id = proto_r_id(&r, "saved.attack_id");
        m->u.saved.shared = proto_r_flag(&r, "saved.shared");
        proto_r_stats(&r, &m->u.saved.stats);
        break;
    case PROTO_ATTACK_GET:
    case PROTO_ATTACK_DELETE: m->u.id.id = proto_r_id(&r, "attack_id"); break;
    case PROTO_ATTACK:
        m->u.attack.attack_id = proto_r_id(&r, "attack.attack_id");
        proto_r_str(&r, m->u.attack.owner, PROTO_MAX_NAME, "attack.owner");
        m->u.attack.shared = proto_r_flag(&r, "attack.shared");
        proto_r_attack(&r, &m->u.attack.attack);
        proto_r_stats(&r, &m->u.attack.stats);
        break;
    case PROTO_ATTACK_LIST:
        proto_r_page(&r, &proto_attack_page, &m->u.list.which, &m->u.list.after_id,
                     &m->u.list.limit);
        break;
    case PROTO_ATTACK_LIST_OK:
        m->u.list_ok.next_after = proto_r_id(&r, "list_ok.next_after");
        m->u.list_ok.count = proto_r_u8(&r, "list_ok.count");
        if (!proto_r_check(&r, m->u.list_ok.count <= PROTO_LIST_MAX, ERR_LIMIT, "list_ok.count",
                           "over the page size cap"))
            break;
        for (unsigned i = 0; i < m->u.list_ok.count; i++) {
            ProtoListEntry *en = &m->u.list_ok.entry[i];
            en->attack_id = proto_r_id(&r, "entry.attack_id");
            proto_r_str(&r, en->name, PROTO_MAX_ATTACK_NAME, "entry.name");
            proto_r_str(&r, en->owner, PROTO_MAX_NAME, "entry.owner");
            en->shared = proto_r_flag(&r, "entry.shared");
            proto_r_stats(&r, &en->stats);
        }
        break;
    case PROTO_OK:
    case PROTO_LOADOUT_GET: break;
    case PROTO_LOADOUT_SET:
    case PROTO_LOADOUT: proto_r_loadout(&r, &m->u.loadout); break;
    case PROTO_INPUT:
        m->u.input.match_id = proto_r_id(&r, "input.match_id");
        m->u.input.tick = proto_r_u32(&r, "input.tick");
        m->u.input.count = proto_r_u8(&r, "input.count");
        proto_r_check(&r, m->u.input.count >= 1, ERR_INVALID, "input.count", "must be at least 1");
        if (!proto_r_check(&r, m->u.input.count <= PROTO_INPUT_HISTORY, ERR_LIMIT, "input.count",
                           "over the history cap"))
            break;
        for (unsigned i = 0; i < m->u.input.count; i++) {
            m->u.input.input[i] = proto_r_u8(&r, "input.input");
            proto_r_check(&r, (m->u.input.input[i] & ~PROTO_IN_ALL) == 0, ERR_INVALID,
                          "input.input", "reserved bit 7 set");
        }
        break;
    case PROTO_QUEUE: proto_r_queue(&r, &m->u.queue); break;
    case PROTO_MATCH_START: proto_r_start(&r, &m->u.start); break;
    case PROTO_SNAPSHOT:
        m->u.snapshot.match_id = proto_r_id(&r, "snapshot.match_id");
        m->u.snapshot.tick = proto_r_u32(&r, "snapshot.tick");
        m->u.snapshot.hash = proto_r_u64(&r, "snapshot.hash");
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            m->u.snapshot.input_next[f] = proto_r_u32(&r, "snapshot.input_next");
        proto_r_bytes(&r, m->u.snapshot.state, PROTO_STATE_BYTES, "snapshot.state");
        break;
    case PROTO_MATCH_END: proto_r_end(&r, &m->u.end); break;
    case PROTO_REPLAY_GET:
        m->u.replay_get.match_id = proto_r_id(&r, "replay_get.match_id");
        m->u.replay_get.offset = proto_r_u32(&r, "replay_get.offset");
        break;
    case PROTO_REPLAY: proto_r_replay(&r, &m->u.replay); break;
    case PROTO_MATCH_LIST:
        proto_r_page(&r, &proto_match_page, &m->u.match_list.which, &m->u.match_list.before_id,
                     &m->u.match_list.limit);
        break;
    case PROTO_MATCH_LIST_OK:
        m->u.match_list_ok.next_before = proto_r_id(&r, "match_list_ok.next_before");
        m->u.match_list_ok.count = proto_r_u8(&r, "match_list_ok.count");
        if (!proto_r_check(&r, m->u.match_list_ok.count <= PROTO_MATCH_LIST_MAX, ERR_LIMIT,
                           "match_list_ok.count", "over the page size cap"))
            break;
        for (unsigned i = 0; i < m->u.match_list_ok.count; i++)
            proto_r_match_info(&r, &m->u.match_list_ok.entry[i]);
        break;
    case PROTO_WATCH: m->u.watch.id = proto_r_id(&r, "watch.match_id"); break;
    case PROTO_LEAVE: break;
    default:
        return err_set(e, ERR_NOTFOUND, "type %u is not a message this protocol defines", m->type);
    }
    if (!r.rc && r.pos != len)
        r.rc = err_set(e, ERR_INVALID, "%s: %zu trailing bytes after byte %zu",
                       proto_type_name(m->type), len - r.pos, r.pos);
    return r.rc;
}

/* ---- names ---- */

const char *proto_type_name(int type)
{
    switch (type) {
    case PROTO_HELLO: return "hello";
    case PROTO_HELLO_OK: return "hello_ok";
    case PROTO_ERROR: return "error";
    case PROTO_REGISTER: return "register";
    case PROTO_REGISTER_OK: return "register_ok";
    case PROTO_LOGIN: return "login";
    case PROTO_LOGIN_OK: return "login_ok";
    case PROTO_ATTACK_SAVE: return "attack_save";
    case PROTO_ATTACK_SAVED: return "attack_saved";
    case PROTO_ATTACK_GET: return "attack_get";
    case PROTO_ATTACK: return "attack";
    case PROTO_ATTACK_LIST: return "attack_list";
    case PROTO_ATTACK_LIST_OK: return "attack_list_ok";
    case PROTO_ATTACK_DELETE: return "attack_delete";
    case PROTO_OK: return "ok";
    case PROTO_LOADOUT_SET: return "loadout_set";
    case PROTO_LOADOUT_GET: return "loadout_get";
    case PROTO_LOADOUT: return "loadout";
    case PROTO_QUEUE: return "queue";
    case PROTO_MATCH_START: return "match_start";
    case PROTO_INPUT: return "input";
    case PROTO_SNAPSHOT: return "snapshot";
    case PROTO_MATCH_END: return "match_end";
    case PROTO_REPLAY_GET: return "replay_get";
    case PROTO_REPLAY: return "replay";
    case PROTO_MATCH_LIST: return "match_list";
    case PROTO_MATCH_LIST_OK: return "match_list_ok";
    case PROTO_WATCH: return "watch";
    case PROTO_LEAVE: return "leave";
    case PROTO_SEALED: return "sealed";
    default: return "unknown";
    }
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
    switch (type) {
    case PROTO_HELLO:
    case PROTO_REGISTER:
    case PROTO_LOGIN:
    case PROTO_ATTACK_SAVE:
    case PROTO_ATTACK_GET:
    case PROTO_ATTACK_LIST:
    case PROTO_ATTACK_DELETE:
    case PROTO_LOADOUT_SET:
    case PROTO_LOADOUT_GET:
    case PROTO_QUEUE:
    case PROTO_REPLAY_GET:
    case PROTO_MATCH_LIST:
    case PROTO_WATCH:
    case PROTO_LEAVE: return 1;
    default: return 0;
    }
}

int proto_is_write(int type)
{
    return type == PROTO_ATTACK_SAVE || type == PROTO_ATTACK_DELETE || type == PROTO_LOADOUT_SET;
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
