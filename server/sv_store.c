/* sv_store: the storage thread, its batches and the request handlers that
 * touch the database (see sv_store.h).
 *
 * A handler reads st->in and fills st->out with the reply (an ok message or
 * an error); st_reply encodes it into the batch, to go out after the commit.
 * Handlers never put results on their own but through st_result. */
#define _POSIX_C_SOURCE 200809L
#include "server/sv_store.h"

#include "base/mem.h"
#include "io/rig_file.h"
#include "base/text.h"

#include <sodium.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double st_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- results ---- */

/* A result header about the job's connection. */
static SvResult st_header(const SvStore *st, int kind)
{
    SvResult r;
    memset(&r, 0, sizeof r);
    r.kind = (uint8_t)kind;
    if (st->job) {
        r.slot = st->job->slot;
        r.serial = st->job->serial;
        r.ip = st->job->ip;
        memcpy(r.addr, st->job->addr, sizeof r.addr);
    } else {
        r.slot = -1;
    }
    r.request_type = st->in.type;
    r.request_id = st->in.request_id;
    const SvSession *s = st->job && st->job->slot >= 0 ? &st->session[st->job->slot] : NULL;
    if (s && s->serial == st->job->serial) {
        r.player = s->player;
        memcpy(r.name, s->name, sizeof r.name);
    }
    return r;
}

static void st_commit(SvStore *st);

/* Holds a result until the batch's commit; when the batch is full of them,
 * the batch commits first. */
static void st_hold(SvStore *st, const SvResult *r, const void *body, size_t len)
{
    size_t need = sizeof *r + len;
    if (st->npending == (int)(sizeof st->pending / sizeof st->pending[0]) ||
        st->batch_used + need > SV_BATCH_BYTES)
        st_commit(st);
    SvPendingResult *p = &st->pending[st->npending++];
    p->at = st->batch_used;
    p->len = need;
    p->after_write = st->wrote;
    memcpy(st->batch + st->batch_used, r, sizeof *r);
    if (len)
        memcpy(st->batch + st->batch_used + sizeof *r, body, len);
    st->batch_used += need;
}

/* Puts a result now (log lines: they need no commit). */
static void st_push(SvStore *st, const SvResult *r, const void *body, size_t len)
{
    sv_queue_put(st->results, r, sizeof *r, body, len);
}

static void st_log(SvStore *st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A log line about the job's connection, charged to its address. */
static void st_log(SvStore *st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->line, sizeof st->line, fmt, ap);
    va_end(ap);
    SvResult r = st_header(st, SV_RESULT_LOG);
    st_push(st, &r, st->line, strlen(st->line) + 1);
}

/* A line about the server itself, charged to the global budget. */
static void st_log_server(SvStore *st, int kind, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void st_log_server(SvStore *st, int kind, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->line, sizeof st->line, fmt, ap);
    va_end(ap);
    SvResult r;
    memset(&r, 0, sizeof r);
    r.kind = (uint8_t)kind;
    r.slot = -1;
    snprintf(r.addr, sizeof r.addr, "-");
    st_push(st, &r, st->line, strlen(st->line) + 1);
}

/* Encodes st->out as the reply to st->in and holds it for the commit. */
static void st_reply(SvStore *st)
{
    st->out.request_id = st->in.request_id;
    size_t len = 0;
    Err e;
    if (proto_encode(&st->out, st->buf, sizeof st->buf, &len, &e)) {
        st_log(st, "BUG: reply %s does not encode: %s", proto_type_name(st->out.type), e.msg);
        memset(&st->out.u, 0, sizeof st->out.u);
        st->out.type = PROTO_ERROR;
        st->out.u.error.code = PROTO_E_INTERNAL;
        st->out.u.error.request_type = st->in.type;
        snprintf(st->out.u.error.text, sizeof st->out.u.error.text, "the reply failed to encode");
        if (proto_encode(&st->out, st->buf, sizeof st->buf, &len, NULL))
            return;
    }
    SvResult r = st_header(st, SV_RESULT_REPLY);
    st_hold(st, &r, st->buf, len);
}

/* Makes st->out the error reply to st->in, text for the client, and logs it
 * with detail (NULL: the same text). */
static void st_fail_text(SvStore *st, uint8_t code, const char *text, const char *detail)
{
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_ERROR;
    st->out.u.error.code = code;
    st->out.u.error.request_type = st->in.type;
    snprintf(st->out.u.error.text, sizeof st->out.u.error.text, "%s", text);
    st_log(st, "%s #%u: %s: %s", proto_type_name(st->in.type), st->in.request_id,
           proto_code_name(code), detail ? detail : st->out.u.error.text);
}

static void st_vfail(SvStore *st, uint8_t code, const char *fmt, va_list ap)
{
    char text[PROTO_MAX_TEXT + 1];
    vsnprintf(text, sizeof text, fmt, ap);
    st_fail_text(st, code, text, NULL);
}

/* st_fail makes st->out the error reply and logs it; st_error also sends it. */
static void st_fail(SvStore *st, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void st_error(SvStore *st, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void st_fail(SvStore *st, uint8_t code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    st_vfail(st, code, fmt, ap);
    va_end(ap);
}

static void st_error(SvStore *st, uint8_t code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    st_vfail(st, code, fmt, ap);
    va_end(ap);
    st_reply(st);
}

/* A store message as a client may see it: the server's file is its own
 * business, so "PATH: " goes and any other mention of PATH reads "the
 * database". What the store said about the failure (disk full, corrupt row)
 * stays: that is the error's kind. */
static void st_client_text(const SvStore *st, const char *msg, char *out, size_t cap)
{
    const char *path = st->db_path;
    size_t plen = strlen(path), o = 0;
    while (*msg && o + 1 < cap) {
        if (plen && strncmp(msg, path, plen) == 0) {
            msg += plen;
            const char *instead = "the database";
            if (msg[0] == ':' && msg[1] == ' ') {
                msg += 2;
                instead = "";
            }
            size_t n = strlen(instead);
            if (o + n >= cap)
                break;
            memcpy(out + o, instead, n);
            o += n;
            continue;
        }
        out[o++] = *msg++;
    }
    out[o] = '\0';
}

/* The reply for a failed store call: the rule code, or storage for the file's
 * own trouble. read_side: ERR_INVALID from a read means a corrupt row. The
 * client's text leaves out the file's path; the log keeps the whole message. */
static void st_db_fail(SvStore *st, const Err *e, int read_side)
{
    uint8_t code = proto_code_from_err(e->code);
    if (read_side && e->code == ERR_INVALID)
        code = PROTO_E_STORAGE;
    char text[PROTO_MAX_TEXT + 1];
    st_client_text(st, e->msg, text, sizeof text);
    st_fail_text(st, code, text, e->msg);
}

static void st_db_error(SvStore *st, const Err *e, int read_side)
{
    st_db_fail(st, e, read_side);
    st_reply(st);
}

static void st_begin_write(SvStore *st)
{
    Err e;
    if (!db_in_transaction(st->db) && db_begin(st->db, &e))
        st_log_server(st, SV_RESULT_LOG,
                      "cannot begin a transaction (each write commits alone): %s", e.msg);
    st->wrote = 1;
}

/* Commits the batch and releases what waited for it. A failed commit turns
 * every reply made after its first write into a storage error and undoes the
 * batch's registrations. */
static void st_commit(SvStore *st)
{
    int rc = 0;
    Err e;
    err_clear(&e);
    if (db_in_transaction(st->db)) {
        rc = db_commit(st->db, &e);
        st->commits++;
        if (rc) {
            st->failed_commits++;
            st_log_server(st, SV_RESULT_LOG, "commit failed, %d replies become storage errors: %s",
                          st->npending, e.msg);
        }
    }
    char text[PROTO_MAX_TEXT + 1] = "";
    if (rc) {
        memcpy(text, "not saved: ", 11);
        st_client_text(st, e.msg, text + 11, sizeof text - 11);
        for (int i = 0; i < st->nlogins; i++) {
            SvSession *s = &st->session[st->login_slot[i]];
            s->player = 0;
            s->name[0] = '\0';
        }
    }
    for (int i = 0; i < st->npending; i++) {
        SvPendingResult *p = &st->pending[i];
        SvResult *r = (SvResult *)(st->batch + p->at);
        const uint8_t *body = st->batch + p->at + sizeof *r;
        size_t len = p->len - sizeof *r;
        if (!rc || !p->after_write) {
            st_push(st, r, body, len);
            continue;
        }
        if (r->kind == SV_RESULT_LOGIN)
            continue; /* undone */
        if (r->kind == SV_RESULT_STORED) {
            SvStored stored;
            memcpy(&stored, body, sizeof stored);
            stored.ok = 0;
            snprintf(stored.text, sizeof stored.text, "%s", text);
            st_push(st, r, &stored, sizeof stored);
            continue;
        }
        ProtoMsg m;
        memset(&m, 0, sizeof m);
        m.type = PROTO_ERROR;
        m.request_id = r->request_id;
        m.u.error.code = PROTO_E_STORAGE;
        m.u.error.request_type = r->request_type;
        snprintf(m.u.error.text, sizeof m.u.error.text, "%s", text);
        size_t n;
        r->kind = SV_RESULT_REPLY;
        if (!proto_encode(&m, st->buf, sizeof st->buf, &n, NULL))
            st_push(st, r, st->buf, n);
    }
    st->npending = 0;
    st->batch_used = 0;
    st->wrote = 0;
    st->nlogins = 0;
}

/* ---- sessions ---- */

/* The job's connection's session, fresh when the slot holds a new one. */
static SvSession *st_session(SvStore *st)
{
    SvSession *s = &st->session[st->job->slot];
    if (s->serial != st->job->serial) {
        memset(s, 0, sizeof *s);
        s->serial = st->job->serial;
    }
    return s;
}

static int st_need_login(SvStore *st)
{
    if (st_session(st)->player)
        return 1;
    st_error(st, PROTO_E_NOT_LOGGED_IN, "%s needs a login: register or log in first",
             proto_type_name(st->in.type));
    return 0;
}

/* The connection is player's now: for the rest of the batch here, and for
 * the network thread once the commit holds. */
static void st_logged_in(SvStore *st, int64_t id, const char *name, int registration)
{
    SvSession *s = st_session(st);
    s->player = id;
    snprintf(s->name, sizeof s->name, "%s", name);
    if (registration && st->nlogins < SV_BATCH_MAX)
        st->login_slot[st->nlogins++] = st->job->slot;
    SvResult r = st_header(st, SV_RESULT_LOGIN);
    /* The client's half of the session keys and its cipher, which the
     * signature covered: the network thread seals the session with them. */
    uint8_t session[PROTO_KX_BYTES + 1];
    memcpy(session, st->in.u.auth.kx_public, PROTO_KX_BYTES);
    session[PROTO_KX_BYTES] = st->in.u.auth.cipher;
    st_hold(st, &r, session, sizeof session);
}

/* ---- accounts ---- */

_Static_assert(PROTO_KEY_BYTES == crypto_sign_PUBLICKEYBYTES, "an Ed25519 public key");
_Static_assert(PROTO_SIG_BYTES == crypto_sign_BYTES, "an Ed25519 signature");

/* Does the request's signature verify with key over this connection's
 * challenge, both halves of its session keys and the ciphers (and, for
 * register, the key itself)? */
static int st_signed(const SvStore *st, const uint8_t key[PROTO_KEY_BYTES])
{
    const ProtoAuth *a = &st->in.u.auth;
    ProtoBinding b;
    memcpy(b.challenge, st->job->challenge, sizeof b.challenge);
    memcpy(b.server_kx, st->job->kx_public, sizeof b.server_kx);
    b.ciphers = st->job->ciphers;
    memcpy(b.client_kx, a->kx_public, sizeof b.client_kx);
    b.cipher = a->cipher;
    uint8_t msg[PROTO_AUTH_MESSAGE_MAX];
    size_t len = proto_auth_message(st->in.type, &b, a->name,
                                    st->in.type == PROTO_REGISTER ? a->public_key : NULL, msg,
                                    sizeof msg);
    return len > 0 && crypto_sign_verify_detached(a->signature, msg, len, key) == 0;
}

int sv_store_admit_register(SvStore *st)
{
    const SvLimits *l = &st->limits;
    double now = st_now();
    SvAddr *a = sv_addr_get(st->addrs, st->job->ip, now);
    double rate = 1.0 / l->register_every_s, cap = l->register_burst;
    double grate = l->register_global_per_min / 60.0, gcap = l->register_global_per_min;
    double wait = sv_bucket_wait(&a->reg, rate, cap, now);
    if (wait > 0.0) {
        st_error(st, PROTO_E_RATE,
                 "registrations from one address: %d in a row, then one every %d s: try again "
                 "in %d s",
                 l->register_burst, l->register_every_s, (int)(wait + 0.999));
        return 0;
    }
    wait = sv_bucket_wait(&st->registrations, grate, gcap, now);
    if (wait > 0.0) {
        st_error(st, PROTO_E_RATE,
                 "the server takes at most %d registrations a minute: try again in %d s",
                 l->register_global_per_min, (int)(wait + 0.999));
        return 0;
    }
    sv_bucket_take(&a->reg, rate, cap, now);
    sv_bucket_take(&st->registrations, grate, gcap, now);
    return 1;
}

static void st_on_register(SvStore *st)
{
    const ProtoAuth *a = &st->in.u.auth;
    SvSession *s = st_session(st);
    /* A registration logs the connection in, so a connection makes one player
     * at most; one that tries name after taken name draws on its address's
     * budget like any other (sv_store_admit_register). */
    if (s->player) {
        st_error(st, PROTO_E_STATE, "already logged in as \"%s\"", s->name);
        return;
    }
    Err e;
    int rc = text_check_name(a->name, PROTO_MAX_NAME, "player name", &e);
    if (rc) {
        st_error(st, proto_code_from_err(rc), "%s", e.msg);
        return;
    }
    /* The signature proves the key's owner asked, on this connection: a
     * registration seen on the wire cannot be replayed to log in elsewhere. */
    if (!st_signed(st, a->public_key)) {
        st_error(st, PROTO_E_BAD_LOGIN,
                 "the signature does not verify with the public key sent for this connection");
        return;
    }
    if (!sv_store_admit_register(st))
        return;
    st_begin_write(st);
    int64_t id = 0;
    int created = 0;
    rc = db_player_register(st->db, a->name, a->public_key, &id, &created, &e);
    if (rc == ERR_STATE) {
        st_error(st, PROTO_E_NAME_TAKEN, "%s", e.msg);
        return;
    }
    if (rc) {
        st_db_error(st, &e, 0);
        return;
    }
    st_logged_in(st, id, a->name, 1);
    st_log(st, "register #%u: \"%s\" is player %lld%s", st->in.request_id, a->name, (long long)id,
           created ? "" : " (registered before with this key)");
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_REGISTER_OK;
    st->out.u.player.player_id = (uint64_t)id;
    st->out.u.player.created = (uint8_t)created;
    st_reply(st);
}

static void st_on_login(SvStore *st)
{
    const ProtoAuth *a = &st->in.u.auth;
    SvSession *s = st_session(st);
    if (s->player) {
        st_error(st, PROTO_E_STATE, "already logged in as \"%s\"", s->name);
        return;
    }
    uint8_t key[PROTO_KEY_BYTES];
    int64_t id = 0;
    Err e;
    int rc = db_player_key(st->db, a->name, key, &id, &e);
    if (rc == ERR_NOTFOUND || rc == ERR_DENIED) {
        st_error(st, rc == ERR_NOTFOUND ? PROTO_E_NO_PLAYER : PROTO_E_BAD_LOGIN, "%s", e.msg);
        return;
    }
    if (rc) {
        st_db_error(st, &e, 1);
        return;
    }
    if (!st_signed(st, key)) {
        st_error(st, PROTO_E_BAD_LOGIN,
                 "the signature does not verify: \"%s\" is registered with another key", a->name);
        return;
    }
    st_logged_in(st, id, a->name, 0);
    st_log(st, "login #%u: \"%s\" (player %lld)", st->in.request_id, a->name, (long long)id);
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_LOGIN_OK;
    st->out.u.player.player_id = (uint64_t)id;
    st_reply(st);
}

/* ---- writes ---- */

/* A write's work: makes st->out its reply and returns 0, or makes it the
 * error (logged) and returns nonzero. It runs inside the request's scope. */
typedef int (*StWrite)(SvStore *st, int64_t player);

/* BLAKE2b of the request after its header, so a retry (another request id,
 * the same write) is told from a reuse of the id for something else. */
static void st_request_hash(SvStore *st, uint8_t hash[DB_REQUEST_HASH_BYTES])
{
    size_t len = 0;
    memset(hash, 0, DB_REQUEST_HASH_BYTES);
    if (proto_encode(&st->in, st->stored, sizeof st->stored, &len, NULL) == 0)
        crypto_generichash(hash, DB_REQUEST_HASH_BYTES, st->stored + PROTO_HEADER_BYTES,
                           len - PROTO_HEADER_BYTES, NULL, 0);
}

/* Every write: a retried write id gets its first answer from the store;
 * otherwise the write runs and its answer is kept with it, in one transaction,
 * so either both are on disk or neither. */
static void st_on_write(SvStore *st, StWrite write)
{
    if (!st_need_login(st))
        return;
    int64_t player = st_session(st)->player;
    st_begin_write(st);
    DbWriteKey k;
    k.player = player;
    k.write_id = st->in.write_id;
    st_request_hash(st, k.request_hash);
    size_t len = 0;
    Err e;
    int rc = db_write_find(st->db, &k, st->stored, sizeof st->stored, &len, &e);
    if (rc == ERR_STATE) {
        st_error(st, PROTO_E_INVALID, "%s", e.msg);
        return;
    }
    if (rc) {
        st_db_error(st, &e, 1);
        return;
    }
    if (len > 0) {
        if (proto_decode(st->stored, len, &st->out, &e)) {
            st_error(st, PROTO_E_STORAGE, "the answer kept for write %llu is corrupt: %s",
                     (unsigned long long)k.write_id, e.msg);
            return;
        }
        st_log(st, "%s #%u: write %llu again: its first answer (%s)", proto_type_name(st->in.type),
               st->in.request_id, (unsigned long long)k.write_id, proto_type_name(st->out.type));
        st_reply(st);
        return;
    }
    if (db_request_begin(st->db, &e)) {
        st_db_error(st, &e, 0);
        return;
    }
    int failed = write(st, player);
    len = 0;
    if (!failed) {
        st->out.request_id = 0;
        if (proto_encode(&st->out, st->stored, sizeof st->stored, &len, &e))
            failed = err_set(&e, ERR_INTERNAL, "the answer does not encode: %s", e.msg);
    }
    rc = db_request_end(st->db, failed, &k, st->stored, len, &e);
    if (rc && !failed)
        st_db_fail(st, &e, 0); /* the write was undone with its answer */
    st_reply(st);
}

static int st_do_save(SvStore *st, int64_t player)
{
    const ProtoAttackSave *s = &st->in.u.save;
    int privacy =
        s->privacy == PROTO_PRIVACY_KEEP ? DB_KEEP_PRIVACY : s->privacy == PROTO_PRIVACY_SHARED;
    int64_t id = (int64_t)s->attack_id;
    int shared = 0;
    Err e;
    int rc = db_attack_save(st->db, player, privacy, &s->attack, &id, &shared, &e);
    if (rc == ERR_STATE) {
        st_fail(st, PROTO_E_NAME_TAKEN, "%s", e.msg);
        return rc;
    }
    if (rc) {
        st_db_fail(st, &e, 0);
        return rc;
    }
    st_log(st, "attack_save #%u: %s attack %lld \"%s\" (%s)", st->in.request_id,
           s->attack_id ? "updated" : "created", (long long)id, s->attack.name,
           shared ? "shared" : "private");
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_ATTACK_SAVED;
    st->out.u.saved.attack_id = (uint64_t)id;
    st->out.u.saved.shared = (uint8_t)shared;
    /* The stats are the server's own: computed from the poses just checked. */
    sv_stats_of(&st->stats, &st->rig, &s->attack, &st->out.u.saved.stats);
    return 0;
}

static void st_ok(SvStore *st)
{
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_OK;
}

static int st_do_delete(SvStore *st, int64_t player)
{
    int64_t id = (int64_t)st->in.u.id.id;
    Err e;
    int rc = db_attack_delete(st->db, player, id, &e);
    if (rc) {
        st_db_fail(st, &e, 0);
        return rc;
    }
    st_log(st, "attack_delete #%u: attack %lld", st->in.request_id, (long long)id);
    st_ok(st);
    return 0;
}

static int st_do_loadout_set(SvStore *st, int64_t player)
{
    const ProtoLoadout *l = &st->in.u.loadout;
    int64_t ids[PROTO_LOADOUT_MAX];
    for (int i = 0; i < l->count; i++)
        ids[i] = (int64_t)l->attack_id[i];
    Err e;
    int rc = db_loadout_set(st->db, player, ids, l->count, &e);
    if (rc) {
        st_db_fail(st, &e, 0);
        return rc;
    }
    st_log(st, "loadout_set #%u: %u attacks", st->in.request_id, l->count);
    st_ok(st);
    return 0;
}

/* ---- reads ---- */

static void st_on_get(SvStore *st)
{
    if (!st_need_login(st))
        return;
    int64_t player = st_session(st)->player;
    DbAttack a;
    Err e;
    int64_t id = (int64_t)st->in.u.id.id;
    int rc = db_attack_get(st->db, id, &a, &e);
    if (!rc && !a.shared && a.owner_id != player)
        rc = err_set(&e, ERR_NOTFOUND, "there is no attack %lld", (long long)id); /* private */
    if (rc) {
        st_db_error(st, &e, 1);
        return;
    }
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_ATTACK;
    ProtoAttackInfo *info = &st->out.u.attack;
    info->attack_id = (uint64_t)a.id;
    snprintf(info->owner, sizeof info->owner, "%s", a.owner);
    info->shared = (uint8_t)a.shared;
    info->attack = a.attack;
    sv_stats_of(&st->stats, &st->rig, &a.attack, &info->stats);
    st_log(st, "attack_get #%u: attack %lld", st->in.request_id, (long long)id);
    st_reply(st);
}

static void st_on_list(SvStore *st)
{
    if (!st_need_login(st))
        return;
    const ProtoAttackList *l = &st->in.u.list;
    DbAttackPage *page = &st->page;
    Err e;
    if (db_attack_list(st->db, st_session(st)->player, l->which, (int64_t)l->after_id, l->limit,
                       page, &e)) {
        st_db_error(st, &e, 1);
        return;
    }
    if (page->skipped)
        st_log(st, "attack_list #%u: left out %d corrupt attack%s: %s", st->in.request_id,
               page->skipped, page->skipped == 1 ? "" : "s", page->skipped_msg);
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_ATTACK_LIST_OK;
    ProtoAttackListOk *ok = &st->out.u.list_ok;
    ok->next_after = (uint64_t)page->next_after;
    ok->count = (uint8_t)page->count;
    for (int i = 0; i < page->count; i++) {
        const DbAttack *a = &page->attack[i];
        ProtoListEntry *en = &ok->entry[i];
        en->attack_id = (uint64_t)a->id;
        snprintf(en->name, sizeof en->name, "%s", a->attack.name);
        snprintf(en->owner, sizeof en->owner, "%s", a->owner);
        en->shared = (uint8_t)a->shared;
        sv_stats_of(&st->stats, &st->rig, &a->attack, &en->stats);
    }
    st_log(st, "attack_list #%u: %s after %llu: %u attacks", st->in.request_id,
           l->which == PROTO_LIST_MINE ? "mine" : "shared", (unsigned long long)l->after_id,
           ok->count);
    st_reply(st);
}

static void st_on_loadout_get(SvStore *st)
{
    if (!st_need_login(st))
        return;
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    Err e;
    if (db_loadout_get(st->db, st_session(st)->player, ids, &n, &e)) {
        st_db_error(st, &e, 1);
        return;
    }
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_LOADOUT;
    st->out.u.loadout.count = (uint8_t)n;
    for (int i = 0; i < n; i++)
        st->out.u.loadout.attack_id[i] = (uint64_t)ids[i];
    st_log(st, "loadout_get #%u: %d attacks", st->in.request_id, n);
    st_reply(st);
}

/* ---- matches ---- */

/* A queue request: the attacks it names (or the stored loadout), each the
 * caller's own, copied as they are now; the network thread pairs it. */
static void st_on_queue(SvStore *st)
{
    if (!st_need_login(st))
        return;
    int64_t player = st_session(st)->player;
    SvTicket t;
    memset(&t, 0, sizeof t);
    t.queue = st->in.u.queue;
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = t.queue.loadout.count;
    Err e;
    for (int i = 0; i < n; i++)
        ids[i] = (int64_t)t.queue.loadout.attack_id[i];
    if (n == 0 && db_loadout_get(st->db, player, ids, &n, &e)) {
        st_db_error(st, &e, 1);
        return;
    }
    if (n == 0) {
        st_error(st, PROTO_E_INVALID,
                 "your loadout is empty: set one (loadout_set) or name 1 to %d of your attacks "
                 "in the queue request",
                 PROTO_LOADOUT_MAX);
        return;
    }
    for (int i = 0; i < n; i++) {
        DbAttack a;
        int rc = db_attack_get(st->db, ids[i], &a, &e);
        if (!rc && a.owner_id != player)
            rc = a.shared ? err_set(&e, ERR_DENIED, "attack %lld belongs to another player",
                                    (long long)ids[i])
                          : err_set(&e, ERR_NOTFOUND, "there is no attack %lld", (long long)ids[i]);
        if (rc) {
            err_prefix(&e, "loadout slot %d", i + 1);
            st_db_error(st, &e, 1);
            return;
        }
        t.loadout.attack[i] = a.attack;
        t.uses_private |= !a.shared;
    }
    t.loadout.count = n;
    SvResult r = st_header(st, SV_RESULT_QUEUE);
    st_hold(st, &r, &t, sizeof t);
}

static void st_on_replay_get(SvStore *st)
{
    if (!st_need_login(st))
        return;
    const ProtoReplayGet *g = &st->in.u.replay_get;
    memset(&st->out, 0, sizeof st->out);
    ProtoReplay *r = &st->out.u.replay;
    uint32_t total = 0, n = 0;
    Err e;
    if (db_match_replay(st->db, st_session(st)->player, (int64_t)g->match_id, g->offset, r->bytes,
                        PROTO_REPLAY_CHUNK, &total, &n, &e)) {
        st_db_error(st, &e, 1);
        return;
    }
    st->out.type = PROTO_REPLAY;
    r->match_id = g->match_id;
    r->total = total;
    r->offset = g->offset;
    r->count = (uint16_t)n;
    st_reply(st);
}

static void st_on_match_list(SvStore *st)
{
    if (!st_need_login(st))
        return;
    const ProtoMatchList *l = &st->in.u.match_list;
    DbMatchPage *page = &st->match_page;
    Err e;
    if (db_match_list(st->db, st_session(st)->player, l->which == PROTO_MATCHES_MINE,
                      (int64_t)l->before_id, l->limit, page, &e)) {
        st_db_error(st, &e, 1);
        return;
    }
    if (page->skipped)
        st_log(st, "match_list #%u: left out %d corrupt match%s: %s", st->in.request_id,
               page->skipped, page->skipped == 1 ? "" : "es", page->skipped_msg);
    memset(&st->out, 0, sizeof st->out);
    st->out.type = PROTO_MATCH_LIST_OK;
    ProtoMatchListOk *ok = &st->out.u.match_list_ok;
    ok->next_before = (uint64_t)page->next_before;
    ok->count = (uint8_t)page->count;
    for (int i = 0; i < page->count; i++) {
        const DbMatch *m = &page->match[i];
        ProtoMatchInfo *in = &ok->entry[i];
        in->match_id = (uint64_t)m->id;
        memcpy(in->name, m->name, sizeof in->name);
        in->result = m->result;
        in->started_at = (uint64_t)m->started_at;
        in->ticks = m->ticks;
        in->final_hash = m->final_hash;
    }
    st_reply(st);
}

/* Requests the network thread answers (it holds the live matches): passed
 * on once the login is checked, in their turn. A watch of a match that is not
 * live is refused there, saying that a stored one is fetched as a replay
 * when the player may fetch it; only the store knows that. */
static void st_pass(SvStore *st, const uint8_t *bytes, size_t len)
{
    if (!st_need_login(st))
        return;
    SvResult r = st_header(st, SV_RESULT_PASS);
    DbMatch m;
    if (st->in.type == PROTO_WATCH && db_match_get(st->db, (int64_t)st->in.u.watch.id, &m, NULL) == 0)
        r.stored_match = (uint8_t)(!m.live && db_match_visible(&m, r.player));
    st_hold(st, &r, bytes, len);
}

/* A match's record, at its start or its end. */
static void st_on_match(SvStore *st, const uint8_t *body, size_t len)
{
    DbMatch m;
    SvStored stored;
    memset(&stored, 0, sizeof stored);
    memcpy(&m, body, sizeof m);
    stored.match_id = m.id;
    stored.live = m.live;
    st_begin_write(st);
    Err e;
    if (db_match_put(st->db, &m, body + sizeof m, len - sizeof m, &e)) {
        st_log_server(st, SV_RESULT_LOG, "match %lld: not stored: %s", (long long)m.id, e.msg);
        st_client_text(st, e.msg, stored.text, sizeof stored.text);
    } else {
        stored.ok = 1;
    }
    SvResult r;
    memset(&r, 0, sizeof r);
    r.kind = SV_RESULT_STORED;
    r.slot = -1;
    st_hold(st, &r, &stored, sizeof stored);
}

/* ---- the thread ---- */

/* One request: decoded again (the network thread checked it is well formed)
 * and handled. */
static void st_on_request(SvStore *st, const uint8_t *bytes, size_t len)
{
    st->requests++;
    Err e;
    memset(&st->in, 0, sizeof st->in);
    if (proto_decode(bytes, len, &st->in, &e)) {
        st_error(st, PROTO_E_INTERNAL, "the request no longer decodes: %s", e.msg);
        return;
    }
    switch (st->in.type) {
    case PROTO_REGISTER: st_on_register(st); break;
    case PROTO_LOGIN: st_on_login(st); break;
    case PROTO_ATTACK_SAVE: st_on_write(st, st_do_save); break;
    case PROTO_ATTACK_GET: st_on_get(st); break;
    case PROTO_ATTACK_LIST: st_on_list(st); break;
    case PROTO_ATTACK_DELETE: st_on_write(st, st_do_delete); break;
    case PROTO_LOADOUT_SET: st_on_write(st, st_do_loadout_set); break;
    case PROTO_LOADOUT_GET: st_on_loadout_get(st); break;
    case PROTO_QUEUE: st_on_queue(st); break;
    case PROTO_REPLAY_GET: st_on_replay_get(st); break;
    case PROTO_MATCH_LIST:
        if (st->in.u.match_list.which == PROTO_MATCHES_LIVE)
            st_pass(st, bytes, len);
        else
            st_on_match_list(st);
        break;
    case PROTO_WATCH:
    case PROTO_LEAVE: st_pass(st, bytes, len); break;
    default: st_error(st, PROTO_E_UNKNOWN_TYPE, "%s is not served", proto_type_name(st->in.type));
    }
}

/* Handles one job; 1 when it was the stop. */
static int st_on_job(SvStore *st, size_t len)
{
    if (len < sizeof(SvJob))
        return 0;
    SvJob job;
    memcpy(&job, st->job_buf, sizeof job);
    const uint8_t *body = st->job_buf + sizeof job;
    size_t blen = len - sizeof job;
    st->job = &job;
    switch (job.kind) {
    case SV_JOB_REQUEST:
        if (job.slot >= 0 && job.slot < st->slots)
            st_on_request(st, body, blen);
        break;
    case SV_JOB_MATCH:
        memset(&st->in, 0, sizeof st->in);
        if (blen > sizeof(DbMatch))
            st_on_match(st, body, blen);
        break;
    case SV_JOB_STOP: st->job = NULL; return 1;
    default: break;
    }
    st->job = NULL;
    return 0;
}

static void *st_main(void *arg)
{
    SvStore *st = arg;
    int stop = 0;
    while (!stop) {
        size_t len = sv_queue_take(st->jobs, st->job_buf, SV_QUEUE_RECORD_MAX);
        if (len == 0)
            break; /* closed */
        stop = st_on_job(st, len);
        /* The rest of what waits joins the batch. */
        for (int n = 1; !stop && n < SV_BATCH_MAX; n++) {
            len = sv_queue_try_take(st->jobs, st->job_buf, SV_QUEUE_RECORD_MAX);
            if (len == 0)
                break;
            stop = st_on_job(st, len);
        }
        st_commit(st);
    }
    SvResult r;
    memset(&r, 0, sizeof r);
    r.kind = SV_RESULT_DRAINED;
    r.slot = -1;
    st_push(st, &r, NULL, 0);
    return NULL;
}

int sv_store_init(SvStore *st, Db *db, const char *db_path, const SvLimits *limits, int slots,
                  SvQueue *jobs, SvQueue *results, Err *e)
{
    memset(st, 0, sizeof *st);
    st->db = db;
    st->db_path = db_path;
    st->limits = *limits;
    st->slots = slots;
    st->jobs = jobs;
    st->results = results;
    int rc = rig_load_builtin(&st->rig, e);
    if (rc || (rc = sv_stats_init(&st->stats, e)))
        return rc;
    st->session = mem_calloc((size_t)slots, sizeof *st->session);
    st->addrs = mem_calloc(1, sizeof *st->addrs);
    st->job_buf = mem_alloc(SV_QUEUE_RECORD_MAX);
    st->batch = mem_alloc(SV_BATCH_BYTES);
    if (!st->session || !st->addrs || !st->job_buf || !st->batch) {
        sv_store_free(st);
        return err_set(e, ERR_NOMEM, "out of memory for the storage thread");
    }
    return ERR_OK;
}

int sv_store_start(SvStore *st, Err *e)
{
    int rc = pthread_create(&st->thread, NULL, st_main, st);
    if (rc)
        return err_set(e, ERR_INTERNAL, "cannot start the storage thread: %s", strerror(rc));
    st->running = 1;
    return ERR_OK;
}

void sv_store_join(SvStore *st)
{
    if (!st->running)
        return;
    pthread_join(st->thread, NULL);
    st->running = 0;
}

void sv_store_free(SvStore *st)
{
    sv_stats_free(&st->stats);
    mem_free(st->session);
    mem_free(st->addrs);
    mem_free(st->job_buf);
    mem_free(st->batch);
    st->session = NULL;
    st->addrs = NULL;
    st->job_buf = NULL;
    st->batch = NULL;
}
