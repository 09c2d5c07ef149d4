/* sv: the server loop, its peers, rate limits and request handlers (see sv.h).
 *
 * A handler reads sv->in and fills sv->out with the reply (an ok message or an
 * error); sv_reply encodes it and sends it now or queues it behind the open
 * transaction. Handlers never send on their own. */
#define _POSIX_C_SOURCE 200809L
#include "sv.h"

#include "mem.h"
#include "text.h"

#include <arpa/inet.h>
#include <sodium.h>
#include <netinet/in.h>
#include <stdarg.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#ifndef FIGHT_VERSION
#define FIGHT_VERSION "0"
#endif

static double sv_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void sv_log(Sv *sv, const char *peer, const char *fmt, ...)
{
    FILE *log = sv->cfg.log ? sv->cfg.log : stderr;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    struct tm tm;
    gmtime_r(&ts.tv_sec, &tm);
    char when[32];
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
    char line[ERR_MSG_MAX + 128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(log, "%s.%03ldZ %s %s\n", when, ts.tv_nsec / 1000000L, peer ? peer : "-", line);
    fflush(log);
}

/* ---- replies ---- */

static void sv_commit(Sv *sv);

static void sv_send_bytes(SvPeer *p, const uint8_t *bytes, size_t len)
{
    ENetPacket *pk = enet_packet_create(bytes, len, ENET_PACKET_FLAG_RELIABLE);
    if (pk && enet_peer_send(p->peer, PROTO_CHANNEL_RELIABLE, pk) < 0)
        enet_packet_destroy(pk);
}

/* Encodes sv->out for the request in sv->in and sends or queues it. */
static void sv_reply(Sv *sv, SvPeer *p, int logs_in)
{
    sv->out.request_id = sv->in.request_id;
    size_t len = 0;
    Err e;
    if (proto_encode(&sv->out, sv->buf, sizeof sv->buf, &len, &e)) {
        sv_log(sv, p->addr, "BUG: reply %s does not encode: %s", proto_type_name(sv->out.type),
               e.msg);
        memset(&sv->out.u, 0, sizeof sv->out.u);
        sv->out.type = PROTO_ERROR;
        sv->out.u.error.code = PROTO_E_INTERNAL;
        sv->out.u.error.request_type = sv->in.type;
        snprintf(sv->out.u.error.text, sizeof sv->out.u.error.text, "the reply failed to encode");
        if (proto_encode(&sv->out, sv->buf, sizeof sv->buf, &len, NULL))
            return;
    }
    if (db_in_transaction(sv->db) && sv->npending == SV_BATCH_MAX)
        sv_commit(sv); /* the queue is full: this request's write is done, commit it too */
    if (!db_in_transaction(sv->db)) {
        sv_send_bytes(p, sv->buf, len);
        return;
    }
    SvPending *q = &sv->pending[sv->npending];
    q->slot = (int)(p - sv->peer);
    q->serial = p->serial;
    q->type = sv->in.type;
    q->request_id = sv->in.request_id;
    q->logs_in = logs_in;
    q->len = len;
    memcpy(sv->pending_bytes + (size_t)sv->npending * PROTO_MAX_MESSAGE, sv->buf, len);
    sv->npending++;
}

static void sv_vfail(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, va_list ap)
{
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ERROR;
    sv->out.u.error.code = code;
    sv->out.u.error.request_type = sv->in.type;
    vsnprintf(sv->out.u.error.text, sizeof sv->out.u.error.text, fmt, ap);
    sv_log(sv, p->addr, "%s #%u: %s: %s", proto_type_name(sv->in.type), sv->in.request_id,
           proto_code_name(code), sv->out.u.error.text);
}

/* sv_fail makes sv->out the error reply and logs it; sv_error also sends it. */
static void sv_fail(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_fail(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sv_vfail(sv, p, code, fmt, ap);
    va_end(ap);
}

static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sv_vfail(sv, p, code, fmt, ap);
    va_end(ap);
    sv_reply(sv, p, 0);
}

/* The reply for a failed store call: the rule code, or storage for the file's
 * own trouble. read_side: ERR_INVALID from a read means a corrupt row. */
static void sv_db_fail(Sv *sv, SvPeer *p, const Err *e, int read_side)
{
    uint8_t code = proto_code_from_err(e->code);
    if (read_side && e->code == ERR_INVALID)
        code = PROTO_E_STORAGE;
    sv_fail(sv, p, code, "%s", e->msg);
}

static void sv_db_error(Sv *sv, SvPeer *p, const Err *e, int read_side)
{
    sv_db_fail(sv, p, e, read_side);
    sv_reply(sv, p, 0);
}

static void sv_begin_write(Sv *sv)
{
    Err e;
    if (!db_in_transaction(sv->db) && db_begin(sv->db, &e))
        sv_log(sv, NULL, "cannot begin a transaction (each write commits alone): %s", e.msg);
}

/* Commits the frame's writes and releases the queued replies. */
static void sv_commit(Sv *sv)
{
    if (!db_in_transaction(sv->db))
        return;
    Err e;
    int rc = db_commit(sv->db, &e);
    sv->commits++;
    if (rc)
        sv_log(sv, NULL, "commit failed, %d replies become storage errors: %s", sv->npending,
               e.msg);
    for (int i = 0; i < sv->npending; i++) {
        SvPending *q = &sv->pending[i];
        SvPeer *p = &sv->peer[q->slot];
        if (!p->peer || p->serial != q->serial)
            continue; /* gone before the commit */
        if (!rc) {
            sv_send_bytes(p, sv->pending_bytes + (size_t)i * PROTO_MAX_MESSAGE, q->len);
            continue;
        }
        if (q->logs_in) {
            p->player = 0;
            p->name[0] = '\0';
        }
        ProtoMsg m;
        memset(&m, 0, sizeof m);
        m.type = PROTO_ERROR;
        m.request_id = q->request_id;
        m.u.error.code = PROTO_E_STORAGE;
        m.u.error.request_type = q->type;
        /* Truncation of a long message is fine: it is for people. */
        size_t n = strlen(e.msg), room = sizeof m.u.error.text - 12;
        memcpy(m.u.error.text, "not saved: ", 11);
        memcpy(m.u.error.text + 11, e.msg, n < room ? n : room);
        size_t len;
        if (!proto_encode(&m, sv->buf, sizeof sv->buf, &len, NULL))
            sv_send_bytes(p, sv->buf, len);
    }
    sv->npending = 0;
}

/* ---- handlers ---- */

static int sv_need_login(Sv *sv, SvPeer *p)
{
    if (p->player)
        return 1;
    sv_error(sv, p, PROTO_E_NOT_LOGGED_IN, "%s needs a login: register or log in first",
             proto_type_name(sv->in.type));
    return 0;
}

/* The hello's program name, for a message to it: as sent when it is a clean
 * name, else a neutral word. */
static const char *sv_software(const ProtoHello *h)
{
    return text_check_name(h->software, PROTO_MAX_SOFTWARE, "software", NULL) == 0 ? h->software
                                                                                   : "the client";
}

static void sv_on_hello(Sv *sv, SvPeer *p)
{
    const ProtoHello *h = &sv->in.u.hello;
    if (p->hello) {
        sv_error(sv, p, PROTO_E_STATE, "hello was already done on this connection");
        return;
    }
    if (h->version != PROTO_VERSION) {
        /* Every version's hello has this layout, so any client can be told. */
        sv_error(sv, p, PROTO_E_VERSION,
                 "this server speaks protocol %d, the client protocol %u: update %s", PROTO_VERSION,
                 h->version, h->version < PROTO_VERSION ? sv_software(h) : "fightd");
        sv_commit(sv); /* the error must be queued before the disconnect */
        enet_peer_disconnect_later(p->peer, 0);
        return;
    }
    p->hello = 1;
    randombytes_buf(p->challenge, sizeof p->challenge);
    sv_log(sv, p->addr, "hello: %s %s", h->software, h->software_version);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_HELLO_OK;
    ProtoHelloOk *ok = &sv->out.u.hello_ok;
    ok->version = PROTO_VERSION;
    snprintf(ok->software, sizeof ok->software, "fightd");
    snprintf(ok->software_version, sizeof ok->software_version, "%s", FIGHT_VERSION);
    memcpy(ok->challenge, p->challenge, sizeof ok->challenge);
    ok->rate = (uint32_t)sv->cfg.rate;
    ok->burst = (uint32_t)sv->cfg.rate * SV_BURST_SECONDS;
    sv_reply(sv, p, 0);
}

static int sv_check_player_name(Sv *sv, SvPeer *p, const char *name)
{
    Err e;
    int rc = text_check_name(name, PROTO_MAX_NAME, "player name", &e);
    if (rc)
        sv_error(sv, p, proto_code_from_err(rc), "%s", e.msg);
    return rc == 0;
}

_Static_assert(PROTO_KEY_BYTES == crypto_sign_PUBLICKEYBYTES, "an Ed25519 public key");
_Static_assert(PROTO_SIG_BYTES == crypto_sign_BYTES, "an Ed25519 signature");

/* Does the request's signature verify with key over this connection's
 * challenge (and, for register, the key itself)? */
static int sv_signed(const Sv *sv, const SvPeer *p, const uint8_t key[PROTO_KEY_BYTES])
{
    const ProtoAuth *a = &sv->in.u.auth;
    uint8_t msg[PROTO_AUTH_MESSAGE_MAX];
    size_t len =
        proto_auth_message(sv->in.type, p->challenge, a->name,
                           sv->in.type == PROTO_REGISTER ? a->public_key : NULL, msg, sizeof msg);
    return len > 0 && crypto_sign_verify_detached(a->signature, msg, len, key) == 0;
}

static void sv_logged_in(SvPeer *p, int64_t id, const char *name)
{
    p->player = id;
    snprintf(p->name, sizeof p->name, "%s", name);
}

static void sv_on_register(Sv *sv, SvPeer *p)
{
    const ProtoAuth *a = &sv->in.u.auth;
    if (p->player) {
        sv_error(sv, p, PROTO_E_STATE, "already logged in as \"%s\"", p->name);
        return;
    }
    if (p->registered >= SV_MAX_REGISTER) {
        sv_error(sv, p, PROTO_E_LIMIT, "a connection registers at most %d players",
                 SV_MAX_REGISTER);
        return;
    }
    if (!sv_check_player_name(sv, p, a->name))
        return;
    /* The signature proves the key's owner asked, on this connection: a
     * registration seen on the wire cannot be replayed to log in elsewhere. */
    if (!sv_signed(sv, p, a->public_key)) {
        sv_error(sv, p, PROTO_E_BAD_LOGIN,
                 "the signature does not verify with the public key sent for this connection");
        return;
    }
    sv_begin_write(sv);
    int64_t id = 0;
    int created = 0;
    Err e;
    int rc = db_player_register(sv->db, a->name, a->public_key, &id, &created, &e);
    if (rc == ERR_STATE) {
        sv_error(sv, p, PROTO_E_NAME_TAKEN, "%s", e.msg);
        return;
    }
    if (rc) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    p->registered += created;
    sv_logged_in(p, id, a->name);
    sv_log(sv, p->addr, "register #%u: \"%s\" is player %lld%s", sv->in.request_id, a->name,
           (long long)id, created ? "" : " (registered before with this key)");
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_REGISTER_OK;
    sv->out.u.player.player_id = (uint64_t)id;
    sv->out.u.player.created = (uint8_t)created;
    sv_reply(sv, p, 1);
}

static void sv_on_login(Sv *sv, SvPeer *p)
{
    const ProtoAuth *a = &sv->in.u.auth;
    if (p->player) {
        sv_error(sv, p, PROTO_E_STATE, "already logged in as \"%s\"", p->name);
        return;
    }
    uint8_t key[PROTO_KEY_BYTES];
    int64_t id = 0;
    Err e;
    int rc = db_player_key(sv->db, a->name, key, &id, &e);
    if (rc == ERR_NOTFOUND || rc == ERR_DENIED) {
        sv_error(sv, p, rc == ERR_NOTFOUND ? PROTO_E_NO_PLAYER : PROTO_E_BAD_LOGIN, "%s", e.msg);
        return;
    }
    if (rc) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    if (!sv_signed(sv, p, key)) {
        sv_error(sv, p, PROTO_E_BAD_LOGIN,
                 "the signature does not verify: \"%s\" is registered with another key", a->name);
        return;
    }
    sv_logged_in(p, id, a->name);
    sv_log(sv, p->addr, "login #%u: \"%s\" (player %lld)", sv->in.request_id, a->name,
           (long long)id);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_LOGIN_OK;
    sv->out.u.player.player_id = (uint64_t)id;
    sv_reply(sv, p, 0);
}

/* A write's work: makes sv->out its reply and returns 0, or makes it the
 * error (logged) and returns nonzero. It runs inside the request's scope. */
typedef int (*SvWrite)(Sv *sv, SvPeer *p);

/* BLAKE2b of the request after its header, so a retry (another request id,
 * the same write) is told from a reuse of the id for something else. */
static void sv_request_hash(Sv *sv, uint8_t hash[DB_REQUEST_HASH_BYTES])
{
    size_t len = 0;
    memset(hash, 0, DB_REQUEST_HASH_BYTES);
    if (proto_encode(&sv->in, sv->stored, sizeof sv->stored, &len, NULL) == 0)
        crypto_generichash(hash, DB_REQUEST_HASH_BYTES, sv->stored + PROTO_HEADER_BYTES,
                           len - PROTO_HEADER_BYTES, NULL, 0);
}

/* Every write: a retried write id gets its first answer from the store;
 * otherwise the write runs and its answer is kept with it, in one transaction,
 * so either both are on disk or neither. */
static void sv_on_write(Sv *sv, SvPeer *p, SvWrite write)
{
    if (!sv_need_login(sv, p))
        return;
    sv_begin_write(sv);
    DbWriteKey k;
    k.player = p->player;
    k.write_id = sv->in.write_id;
    sv_request_hash(sv, k.request_hash);
    size_t len = 0;
    Err e;
    int rc = db_write_find(sv->db, &k, sv->stored, sizeof sv->stored, &len, &e);
    if (rc == ERR_STATE) {
        sv_error(sv, p, PROTO_E_INVALID, "%s", e.msg);
        return;
    }
    if (rc) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    if (len > 0) {
        if (proto_decode(sv->stored, len, &sv->out, &e)) {
            sv_error(sv, p, PROTO_E_STORAGE, "the answer kept for write %llu is corrupt: %s",
                     (unsigned long long)k.write_id, e.msg);
            return;
        }
        sv_log(sv, p->addr, "%s #%u: write %llu again: its first answer (%s)",
               proto_type_name(sv->in.type), sv->in.request_id, (unsigned long long)k.write_id,
               proto_type_name(sv->out.type));
        sv_reply(sv, p, 0);
        return;
    }
    if (db_request_begin(sv->db, &e)) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    int failed = write(sv, p);
    len = 0;
    if (!failed) {
        sv->out.request_id = 0;
        if (proto_encode(&sv->out, sv->stored, sizeof sv->stored, &len, &e))
            failed = err_set(&e, ERR_INTERNAL, "the answer does not encode: %s", e.msg);
    }
    rc = db_request_end(sv->db, failed, &k, sv->stored, len, &e);
    if (rc && !failed)
        sv_db_fail(sv, p, &e, 0); /* the write was undone with its answer */
    sv_reply(sv, p, 0);
}

static int sv_do_save(Sv *sv, SvPeer *p)
{
    const ProtoAttackSave *s = &sv->in.u.save;
    int privacy =
        s->privacy == PROTO_PRIVACY_KEEP ? DB_KEEP_PRIVACY : s->privacy == PROTO_PRIVACY_SHARED;
    int64_t id = (int64_t)s->attack_id;
    int shared = 0;
    Err e;
    int rc = db_attack_save(sv->db, p->player, privacy, &s->attack, &id, &shared, &e);
    if (rc == ERR_STATE) {
        sv_fail(sv, p, PROTO_E_NAME_TAKEN, "%s", e.msg);
        return rc;
    }
    if (rc) {
        sv_db_fail(sv, p, &e, 0);
        return rc;
    }
    sv_log(sv, p->addr, "attack_save #%u: %s attack %lld \"%s\" (%s)", sv->in.request_id,
           s->attack_id ? "updated" : "created", (long long)id, s->attack.name,
           shared ? "shared" : "private");
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ATTACK_SAVED;
    sv->out.u.saved.attack_id = (uint64_t)id;
    sv->out.u.saved.shared = (uint8_t)shared;
    /* The stats are the server's own: computed from the poses just checked. */
    sv_stats_of(&sv->stats, &sv->rig, &s->attack, &sv->out.u.saved.stats);
    return 0;
}

static void sv_on_get(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    DbAttack a;
    Err e;
    int64_t id = (int64_t)sv->in.u.id.id;
    int rc = db_attack_get(sv->db, id, &a, &e);
    if (!rc && !a.shared && a.owner_id != p->player)
        rc = err_set(&e, ERR_NOTFOUND, "there is no attack %lld", (long long)id); /* private */
    if (rc) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ATTACK;
    ProtoAttackInfo *info = &sv->out.u.attack;
    info->attack_id = (uint64_t)a.id;
    snprintf(info->owner, sizeof info->owner, "%s", a.owner);
    info->shared = (uint8_t)a.shared;
    info->attack = a.attack;
    sv_stats_of(&sv->stats, &sv->rig, &a.attack, &info->stats);
    sv_log(sv, p->addr, "attack_get #%u: attack %lld", sv->in.request_id, (long long)id);
    sv_reply(sv, p, 0);
}

static void sv_on_list(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    const ProtoAttackList *l = &sv->in.u.list;
    DbAttackPage *page = &sv->page;
    Err e;
    if (db_attack_list(sv->db, p->player, l->which, (int64_t)l->after_id, l->limit, page, &e)) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    if (page->skipped)
        sv_log(sv, p->addr, "attack_list #%u: left out %d corrupt attack%s: %s", sv->in.request_id,
               page->skipped, page->skipped == 1 ? "" : "s", page->skipped_msg);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ATTACK_LIST_OK;
    ProtoAttackListOk *ok = &sv->out.u.list_ok;
    ok->next_after = (uint64_t)page->next_after;
    ok->count = (uint8_t)page->count;
    for (int i = 0; i < page->count; i++) {
        const DbAttack *a = &page->attack[i];
        ProtoListEntry *en = &ok->entry[i];
        en->attack_id = (uint64_t)a->id;
        snprintf(en->name, sizeof en->name, "%s", a->attack.name);
        snprintf(en->owner, sizeof en->owner, "%s", a->owner);
        en->shared = (uint8_t)a->shared;
        sv_stats_of(&sv->stats, &sv->rig, &a->attack, &en->stats);
    }
    sv_log(sv, p->addr, "attack_list #%u: %s after %llu: %u attacks", sv->in.request_id,
           l->which == PROTO_LIST_MINE ? "mine" : "shared", (unsigned long long)l->after_id,
           ok->count);
    sv_reply(sv, p, 0);
}

static void sv_ok(Sv *sv)
{
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_OK;
}

static int sv_do_delete(Sv *sv, SvPeer *p)
{
    int64_t id = (int64_t)sv->in.u.id.id;
    Err e;
    int rc = db_attack_delete(sv->db, p->player, id, &e);
    if (rc) {
        sv_db_fail(sv, p, &e, 0);
        return rc;
    }
    sv_log(sv, p->addr, "attack_delete #%u: attack %lld", sv->in.request_id, (long long)id);
    sv_ok(sv);
    return 0;
}

static int sv_do_loadout_set(Sv *sv, SvPeer *p)
{
    const ProtoLoadout *l = &sv->in.u.loadout;
    int64_t ids[PROTO_LOADOUT_MAX];
    for (int i = 0; i < l->count; i++)
        ids[i] = (int64_t)l->attack_id[i];
    Err e;
    int rc = db_loadout_set(sv->db, p->player, ids, l->count, &e);
    if (rc) {
        sv_db_fail(sv, p, &e, 0);
        return rc;
    }
    sv_log(sv, p->addr, "loadout_set #%u: %u attacks", sv->in.request_id, l->count);
    sv_ok(sv);
    return 0;
}

static void sv_on_loadout_get(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    Err e;
    if (db_loadout_get(sv->db, p->player, ids, &n, &e)) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_LOADOUT;
    sv->out.u.loadout.count = (uint8_t)n;
    for (int i = 0; i < n; i++)
        sv->out.u.loadout.attack_id[i] = (uint64_t)ids[i];
    sv_log(sv, p->addr, "loadout_get #%u: %d attacks", sv->in.request_id, n);
    sv_reply(sv, p, 0);
}

/* ---- peers and packets ---- */

static int sv_take_token(Sv *sv, SvPeer *p)
{
    double now = sv_now(), rate = (double)sv->cfg.rate, cap = rate * SV_BURST_SECONDS;
    p->tokens += (now - p->refill_at) * rate;
    if (p->tokens > cap)
        p->tokens = cap;
    p->refill_at = now;
    if (p->tokens < 1.0)
        return 0;
    p->tokens -= 1.0;
    return 1;
}

static void sv_malformed(Sv *sv, SvPeer *p, uint8_t code, const Err *e)
{
    p->malformed++;
    sv_error(sv, p, code, "%s", e->msg);
    if (p->malformed == SV_MAX_MALFORMED) {
        sv_error(sv, p, PROTO_E_MALFORMED, "%d malformed messages: disconnecting",
                 SV_MAX_MALFORMED);
        sv_commit(sv);
        enet_peer_disconnect_later(p->peer, 0);
    }
}

static void sv_on_packet(Sv *sv, SvPeer *p, const ENetPacket *pk, int channel)
{
    if (p->malformed >= SV_MAX_MALFORMED)
        return; /* being dropped */
    sv->requests++;
    memset(&sv->in, 0, sizeof sv->in);
    if (!sv_take_token(sv, p)) {
        /* Read the header only, to name the request in the error. */
        if (proto_decode_header(pk->data, pk->dataLength, &sv->in, NULL))
            memset(&sv->in, 0, sizeof sv->in);
        sv_error(sv, p, PROTO_E_RATE, "over %d requests per second: slow down", sv->cfg.rate);
        return;
    }
    Err e;
    int rc = proto_decode(pk->data, pk->dataLength, &sv->in, &e);
    if (rc) {
        uint8_t code = rc == ERR_NOTFOUND ? PROTO_E_UNKNOWN_TYPE
                       : rc == ERR_RANGE  ? PROTO_E_RANGE
                       : rc == ERR_LIMIT  ? PROTO_E_LIMIT
                                          : PROTO_E_MALFORMED;
        sv_malformed(sv, p, code, &e);
        return;
    }
    if (sv->in.type == PROTO_INPUT) {
        sv_error(sv, p, PROTO_E_STATE, "input outside a match: there is no match in progress");
        return;
    }
    if (!proto_is_request(sv->in.type)) {
        err_set(&e, ERR_INVALID, "%s is not a request", proto_type_name(sv->in.type));
        sv_malformed(sv, p, PROTO_E_UNKNOWN_TYPE, &e);
        return;
    }
    if (channel != PROTO_CHANNEL_RELIABLE || !(pk->flags & ENET_PACKET_FLAG_RELIABLE)) {
        sv_error(sv, p, PROTO_E_STATE, "requests go on channel %d, sent reliably",
                 PROTO_CHANNEL_RELIABLE);
        return;
    }
    if (sv->in.type == PROTO_HELLO) {
        sv_on_hello(sv, p);
        return;
    }
    if (!p->hello) {
        sv_error(sv, p, PROTO_E_STATE, "send hello first");
        return;
    }
    switch (sv->in.type) {
    case PROTO_REGISTER: sv_on_register(sv, p); break;
    case PROTO_LOGIN: sv_on_login(sv, p); break;
    case PROTO_ATTACK_SAVE: sv_on_write(sv, p, sv_do_save); break;
    case PROTO_ATTACK_GET: sv_on_get(sv, p); break;
    case PROTO_ATTACK_LIST: sv_on_list(sv, p); break;
    case PROTO_ATTACK_DELETE: sv_on_write(sv, p, sv_do_delete); break;
    case PROTO_LOADOUT_SET: sv_on_write(sv, p, sv_do_loadout_set); break;
    case PROTO_LOADOUT_GET: sv_on_loadout_get(sv, p); break;
    default:
        sv_error(sv, p, PROTO_E_UNKNOWN_TYPE, "%s is not served yet", proto_type_name(sv->in.type));
    }
}

static void sv_on_connect(Sv *sv, ENetPeer *peer)
{
    char ip[32] = "?";
    enet_address_get_host_ip(&peer->address, ip, sizeof ip);
    SvPeer *p = NULL;
    for (int i = 0; i < SV_MAX_PEERS && !p; i++)
        if (!sv->peer[i].peer)
            p = &sv->peer[i];
    if (!p) {
        sv_log(sv, ip, "refused: %d connections already", SV_MAX_PEERS);
        enet_peer_disconnect_now(peer, 0);
        return;
    }
    memset(p, 0, sizeof *p);
    p->peer = peer;
    p->serial = ++sv->serial;
    snprintf(p->addr, sizeof p->addr, "%s:%u", ip, peer->address.port);
    p->tokens = (double)sv->cfg.rate * SV_BURST_SECONDS;
    p->refill_at = sv_now();
    peer->data = p;
    enet_peer_timeout(peer, 0, SV_PEER_TIMEOUT_MS / 2, SV_PEER_TIMEOUT_MS);
    sv_log(sv, p->addr, "connected");
}

static void sv_on_disconnect(Sv *sv, ENetPeer *peer)
{
    SvPeer *p = peer->data;
    if (!p)
        return;
    sv_log(sv, p->addr, "disconnected%s%s%s", p->player ? " (\"" : "", p->player ? p->name : "",
           p->player ? "\")" : "");
    p->peer = NULL;
    peer->data = NULL;
}

static void sv_event(Sv *sv, ENetEvent *ev)
{
    switch (ev->type) {
    case ENET_EVENT_TYPE_CONNECT: sv_on_connect(sv, ev->peer); break;
    case ENET_EVENT_TYPE_DISCONNECT: sv_on_disconnect(sv, ev->peer); break;
    case ENET_EVENT_TYPE_RECEIVE:
        if (ev->peer->data)
            sv_on_packet(sv, ev->peer->data, ev->packet, ev->channelID);
        enet_packet_destroy(ev->packet);
        break;
    default: break;
    }
}

int sv_frame(Sv *sv, int timeout_ms, Err *e)
{
    ENetEvent ev;
    int rc = enet_host_service(sv->host, &ev, timeout_ms < 0 ? 0u : (enet_uint32)timeout_ms);
    for (int n = 0; rc > 0 && n < SV_EVENTS_PER_FRAME; n++) {
        sv_event(sv, &ev);
        rc = enet_host_service(sv->host, &ev, 0);
    }
    if (rc > 0)
        sv_event(sv, &ev); /* the one taken when the frame's budget ran out */
    sv_commit(sv);
    enet_host_flush(sv->host);
    if (rc < 0)
        return err_set(e, ERR_IO, "the network host failed");
    return ERR_OK;
}

/* ---- life cycle ---- */

int sv_init(Sv *sv, const SvConfig *cfg, Err *e)
{
    memset(sv, 0, sizeof *sv);
    sv->cfg = *cfg;
    if (!sv->cfg.bind)
        sv->cfg.bind = SV_DEFAULT_BIND;
    if (sv->cfg.rate <= 0)
        sv->cfg.rate = SV_DEFAULT_RATE;
    if (cfg->port < 0 || cfg->port > 65535)
        return err_set(e, ERR_RANGE, "--port %d is not 0 .. 65535", cfg->port);
    int rc = rig_load_builtin(&sv->rig, e);
    if (rc)
        return rc;
    if (sodium_init() < 0)
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    if ((rc = sv_stats_init(&sv->stats, e)))
        return rc;
    sv->pending_bytes = mem_alloc((size_t)SV_BATCH_MAX * PROTO_MAX_MESSAGE);
    if (!sv->pending_bytes) {
        sv_stats_free(&sv->stats);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    if ((rc = db_open(&sv->db, cfg->db_path, NULL, e)))
        goto fail;
    if (enet_initialize() != 0) {
        rc = err_set(e, ERR_INTERNAL, "ENet failed to initialise");
        goto fail;
    }
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    if (enet_address_set_host(&addr, sv->cfg.bind) != 0) {
        rc = err_set(e, ERR_INVALID, "--bind %s: not an IPv4 address or a known host name",
                     sv->cfg.bind);
        goto fail_enet;
    }
    addr.port = (enet_uint16)cfg->port;
    sv->host = enet_host_create(&addr, SV_MAX_PEERS, PROTO_CHANNELS, 0, 0);
    if (!sv->host) {
        rc = err_set(e, ERR_IO, "cannot listen on %s:%d (in use, or not an address of this host?)",
                     sv->cfg.bind, cfg->port);
        goto fail_enet;
    }
    sv->host->maximumPacketSize = SV_MAX_PACKET;
    sv->host->maximumWaitingData = SV_MAX_WAITING_DATA;
    struct sockaddr_in sin;
    socklen_t sl = sizeof sin;
    unsigned port = (unsigned)cfg->port;
    if (getsockname(sv->host->socket, (struct sockaddr *)&sin, &sl) == 0)
        port = ntohs(sin.sin_port);
    char ip[32] = "?";
    enet_address_get_host_ip(&addr, ip, sizeof ip);
    snprintf(sv->addr, sizeof sv->addr, "%s:%u", ip, port);
    sv_log(sv, NULL, "fightd %s: database %s (schema %d), listening on %s", FIGHT_VERSION,
           cfg->db_path, db_schema_version(sv->db), sv->addr);
    return ERR_OK;
fail_enet:
    enet_deinitialize();
fail:
    db_close(sv->db);
    sv->db = NULL;
    mem_free(sv->pending_bytes);
    sv->pending_bytes = NULL;
    sv_stats_free(&sv->stats);
    return rc;
}

void sv_shutdown(Sv *sv)
{
    if (!sv->host)
        return;
    sv_commit(sv);
    for (int i = 0; i < SV_MAX_PEERS; i++)
        if (sv->peer[i].peer)
            enet_peer_disconnect(sv->peer[i].peer, 0);
    enet_host_flush(sv->host);
    enet_host_destroy(sv->host);
    sv->host = NULL;
    enet_deinitialize();
    db_close(sv->db);
    sv->db = NULL;
    mem_free(sv->pending_bytes);
    sv->pending_bytes = NULL;
    sv_stats_free(&sv->stats);
    sv_log(sv, NULL, "stopped after %ld requests and %ld commits", sv->requests, sv->commits);
}
