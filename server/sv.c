/* sv: the server loop, its peers, the door, deadlines, rate limits and request
 * handlers (see sv.h).
 *
 * A handler reads sv->in and fills sv->out with the reply (an ok message or an
 * error); sv_reply encodes it and sends it now or queues it behind the open
 * transaction. Handlers never send on their own. Sending may drop the peer (its
 * queue over queue_kb): after a reply, code that uses p->peer checks it. */
#define _POSIX_C_SOURCE 200809L
#include "sv.h"

#include "mem.h"
#include "text.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <sodium.h>
#include <stdarg.h>
#include <stddef.h>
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

/* ---- the log ---- */

static void sv_logv(Sv *sv, SvAddr *a, const char *peer, const char *fmt, va_list ap)
{
    vsnprintf(sv->log.text, sizeof sv->log.text, fmt, ap);
    sv_log_line(&sv->log, a, peer, sv->log.text, sv_now());
}

/* A line about an address that is not (yet) a connection: a refused connect. */
static void sv_log_addr(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_log_addr(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sv_logv(sv, a, peer, fmt, ap);
    va_end(ap);
}

/* A connect refused at the door, or a datagram dropped there: counted for the
 * summary, and told in a line at most every SV_REFUSAL_LOG_S per address (an
 * attacker's retransmissions would otherwise fill the log). That line is
 * charged to the global budget only: the address's own may be spent by the
 * very flood that earned the refusal. */
static void sv_log_refusal(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_log_refusal(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
{
    sv->refused++;
    double now = sv_now();
    if (a->refusal_logged > 0.0 && now - a->refusal_logged < SV_REFUSAL_LOG_S)
        return;
    a->refusal_logged = now;
    va_list ap;
    va_start(ap, fmt);
    sv_logv(sv, NULL, peer, fmt, ap);
    va_end(ap);
}

void sv_log(Sv *sv, const char *peer, const char *fmt, ...)
{
    SvAddr *a = NULL;
    /* Handlers pass p->addr: that names the slot, and so the address to charge. */
    for (int i = 0; peer && i < SV_MAX_PEERS; i++)
        if (peer == sv->peer[i].addr) {
            a = sv_addr_get(&sv->addrs, sv->peer[i].ip, sv_now());
            break;
        }
    va_list ap;
    va_start(ap, fmt);
    sv_logv(sv, a, peer, fmt, ap);
    va_end(ap);
}

void sv_log_always(Sv *sv, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sv->log.text, sizeof sv->log.text, fmt, ap);
    va_end(ap);
    sv_log_notice(&sv->log, NULL, sv->log.text);
}

/* At most every SV_LOG_SUMMARY_S, one line of what the limits kept out of the
 * log and what the server refused to do. */
static void sv_summary(Sv *sv, double now)
{
    double span = now - sv->summary_at;
    if (span < SV_LOG_SUMMARY_S)
        return;
    sv->summary_at = now;
    long errors = sv->net_errors - sv->net_errors_logged;
    if (!sv->log.lost && !sv->ignored && !sv->refused && !sv->evicted && !errors)
        return;
    SvAddr *worst = NULL;
    for (int i = 0; i < SV_ADDR_SLOTS; i++) {
        SvAddr *a = &sv->addrs.slot[i];
        if (a->log_lost && (!worst || a->log_lost > worst->log_lost))
            worst = a;
    }
    char most[96] = "";
    if (worst) {
        char ip[32] = "?";
        ENetAddress where = {worst->ip, 0};
        enet_address_get_host_ip(&where, ip, sizeof ip);
        snprintf(most, sizeof most, " (%ld from %s)", worst->log_lost, ip);
    }
    for (int i = 0; i < SV_ADDR_SLOTS; i++)
        sv->addrs.slot[i].log_lost = 0;
    char line[SV_LOG_TEXT_MAX];
    snprintf(line, sizeof line,
             "in the last %.1f s: %ld log lines suppressed%s, %ld requests ignored from muted "
             "connections, %ld connects or datagrams refused at the door, %ld connections evicted "
             "to make "
             "room, %ld network errors not logged",
             span, sv->log.lost, most, sv->ignored, sv->refused, sv->evicted, errors);
    sv_log_notice(&sv->log, NULL, line);
    sv->log.lost = sv->ignored = sv->refused = sv->evicted = 0;
    sv->net_errors_logged = sv->net_errors;
}

/* ---- replies ---- */

static void sv_commit(Sv *sv);
static void sv_drop(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ENet destroys a reliable packet once the peer has acknowledged it (or the
 * peer is reset), so what it still holds for a connection is what this
 * counts. A connection's packets are all gone before its slot is reused: ENet
 * resets the peer before the disconnect event, and sv_drop resets it at once. */
static void ENET_CALLBACK sv_packet_gone(ENetPacket *pk)
{
    SvPeer *p = pk->userData;
    if (p)
        p->queued = p->queued > pk->dataLength ? p->queued - pk->dataLength : 0;
}

static ENetPacket *sv_packet(SvPeer *p, const uint8_t *bytes, size_t len)
{
    ENetPacket *pk = enet_packet_create(bytes, len, ENET_PACKET_FLAG_RELIABLE);
    if (!pk)
        return NULL;
    pk->userData = p;
    pk->freeCallback = sv_packet_gone;
    p->queued += len;
    return pk;
}

static void sv_send_bytes(SvPeer *p, const uint8_t *bytes, size_t len)
{
    if (!p->peer || p->peer->state != ENET_PEER_STATE_CONNECTED)
        return; /* gone, or closing: what was queued before the close still goes */
    size_t cap = (size_t)p->sv->limits.queue_kb * 1024u;
    if (p->queued + len > cap) {
        sv_drop(p->sv, p, 0,
                "%zu bytes of replies wait to be sent to it (queue_kb %d): a reader this slow is "
                "cut off",
                p->queued + len, p->sv->limits.queue_kb);
        return;
    }
    ENetPacket *pk = sv_packet(p, bytes, len);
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

/* Makes sv->out the error reply to the request in sv->in, text for the
 * client, and logs it with detail (NULL: the same text). */
static void sv_fail_text(Sv *sv, SvPeer *p, uint8_t code, const char *text, const char *detail)
{
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ERROR;
    sv->out.u.error.code = code;
    sv->out.u.error.request_type = sv->in.type;
    snprintf(sv->out.u.error.text, sizeof sv->out.u.error.text, "%s", text);
    sv_log(sv, p->addr, "%s #%u: %s: %s", proto_type_name(sv->in.type), sv->in.request_id,
           proto_code_name(code), detail ? detail : sv->out.u.error.text);
}

static void sv_vfail(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, va_list ap)
{
    char text[PROTO_MAX_TEXT + 1];
    vsnprintf(text, sizeof text, fmt, ap);
    sv_fail_text(sv, p, code, text, NULL);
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

/* A store message as a client may see it: the server's file is its own
 * business, so "PATH: " goes and any other mention of PATH reads "the
 * database". What the store said about the failure (disk full, corrupt row)
 * stays: that is the error's kind. */
static void sv_client_text(const Sv *sv, const char *msg, char *out, size_t cap)
{
    const char *path = sv->cfg.db_path;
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
static void sv_db_fail(Sv *sv, SvPeer *p, const Err *e, int read_side)
{
    uint8_t code = proto_code_from_err(e->code);
    if (read_side && e->code == ERR_INVALID)
        code = PROTO_E_STORAGE;
    char text[PROTO_MAX_TEXT + 1];
    sv_client_text(sv, e->msg, text, sizeof text);
    sv_fail_text(sv, p, code, text, e->msg);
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
    char text[PROTO_MAX_TEXT + 1] = "";
    if (rc) {
        memcpy(text, "not saved: ", 11);
        sv_client_text(sv, e.msg, text + 11, sizeof text - 11);
    }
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
        snprintf(m.u.error.text, sizeof m.u.error.text, "%s", text);
        size_t len;
        if (!proto_encode(&m, sv->buf, sizeof sv->buf, &len, NULL))
            sv_send_bytes(p, sv->buf, len);
    }
    sv->npending = 0;
}

/* Asks ENet to close p after what is queued has gone (no-op once dropped). */
static void sv_close_later(SvPeer *p)
{
    if (p->peer)
        enet_peer_disconnect_later(p->peer, 0);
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
        sv_close_later(p);
        return;
    }
    p->hello = 1;
    p->hello_at = sv_now();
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
    if (!sv_admit_register(sv, p))
        return;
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

/* ---- admission ---- */

int sv_admit_register(Sv *sv, SvPeer *p)
{
    const SvLimits *l = &sv->limits;
    double now = sv_now();
    SvAddr *a = sv_addr_get(&sv->addrs, p->ip, now);
    double rate = 1.0 / l->register_every_s, cap = l->register_burst;
    double grate = l->register_global_per_min / 60.0, gcap = l->register_global_per_min;
    double wait = sv_bucket_wait(&a->reg, rate, cap, now);
    if (wait > 0.0) {
        sv_error(sv, p, PROTO_E_RATE,
                 "registrations from one address: %d in a row, then one every %d s: try again "
                 "in %d s",
                 l->register_burst, l->register_every_s, (int)(wait + 0.999));
        return 0;
    }
    wait = sv_bucket_wait(&sv->registrations, grate, gcap, now);
    if (wait > 0.0) {
        sv_error(sv, p, PROTO_E_RATE,
                 "the server takes at most %d registrations a minute: try again in %d s",
                 l->register_global_per_min, (int)(wait + 0.999));
        return 0;
    }
    sv_bucket_take(&a->reg, rate, cap, now);
    sv_bucket_take(&sv->registrations, grate, gcap, now);
    return 1;
}

/* 1 when p's next request is to be handled; 0 when it is dropped unread (p is
 * muted) or has just been answered with a rate error (or p was dropped). */
static int sv_admit_request(Sv *sv, SvPeer *p, const ENetPacket *pk)
{
    const SvLimits *l = &sv->limits;
    double now = sv_now();
    if (now < p->muted_until) {
        p->ignored++;
        sv->ignored++;
        return 0;
    }
    double rate = (double)sv->cfg.rate;
    if (sv_bucket_take(&p->requests, rate, rate * SV_BURST_SECONDS, now))
        return 1;
    /* Read the header only, to name the request in the error. */
    if (proto_decode_header(pk->data, pk->dataLength, &sv->in, NULL))
        memset(&sv->in, 0, sizeof sv->in);
    if (now - p->strike_at > SV_STRIKE_MEMORY_S)
        p->strikes = 0;
    p->strike_at = now;
    if (++p->strikes >= l->strikes) {
        SvAddr *a = sv_addr_get(&sv->addrs, p->ip, now);
        a->banned_until = now + l->ban_ms / 1000.0;
        sv_drop(sv, p, PROTO_E_RATE,
                "over %d requests per second %d times: disconnected, and its address may not "
                "connect for %d ms",
                sv->cfg.rate, p->strikes, l->ban_ms);
        return 0;
    }
    p->muted_until = now + l->mute_ms / 1000.0;
    sv_error(sv, p, PROTO_E_RATE,
             "over %d requests per second: the requests of the next %d ms are ignored (%d of %d "
             "times before the connection is dropped)",
             sv->cfg.rate, l->mute_ms, p->strikes, l->strikes);
    return 0;
}

/* ---- peers and packets ---- */

/* Empties a slot (its server stays). */
static void sv_slot_clear(SvPeer *p)
{
    Sv *sv = p->sv;
    memset(p, 0, sizeof *p);
    p->sv = sv;
}

/* Drops a connection. With a code the peer is told why (an error with request
 * id 0) and ENet closes it once that has been acknowledged: the slot is free
 * at the disconnect event, and nothing the peer sends meanwhile is read.
 * Without one (code 0) it goes at once, unannounced, and the slot is free on
 * return: for making room, and for a peer that reads too slowly to be told. */
static void sv_drop(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    if (!p->peer)
        return;
    if (p->peer->state != ENET_PEER_STATE_CONNECTED)
        code = 0; /* closing already: now it goes at once */
    char why[PROTO_MAX_TEXT + 1];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    char ignored[64] = "";
    if (p->ignored)
        snprintf(ignored, sizeof ignored, " (%ld requests ignored while muted)", p->ignored);
    /* Charged to the global budget only: a flood of this peer's own lines must
     * not hide why it was dropped. */
    sv_log_addr(sv, NULL, p->addr, "dropped%s%s%s: %s%s", p->player ? " (\"" : "",
                p->player ? p->name : "", p->player ? "\")" : "", why, ignored);
    if (!code) {
        enet_peer_disconnect_now(p->peer, 0);
        sv_slot_clear(p);
        return;
    }
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_ERROR;
    m.u.error.code = code;
    snprintf(m.u.error.text, sizeof m.u.error.text, "%s", why);
    size_t len;
    ENetPacket *pk = NULL;
    if (!proto_encode(&m, sv->buf, sizeof sv->buf, &len, NULL) &&
        (pk = sv_packet(p, sv->buf, len)) &&
        enet_peer_send(p->peer, PROTO_CHANNEL_RELIABLE, pk) < 0)
        enet_packet_destroy(pk);
    enet_peer_disconnect_later(p->peer, 0);
}

static void sv_malformed(Sv *sv, SvPeer *p, uint8_t code, const Err *e)
{
    p->malformed++;
    sv_error(sv, p, code, "%s", e->msg);
    if (p->malformed == SV_MAX_MALFORMED) {
        sv_error(sv, p, PROTO_E_MALFORMED, "%d malformed messages: disconnecting",
                 SV_MAX_MALFORMED);
        sv_commit(sv);
        sv_close_later(p);
    }
}

static void sv_on_packet(Sv *sv, SvPeer *p, const ENetPacket *pk, int channel)
{
    if (p->malformed >= SV_MAX_MALFORMED)
        return; /* being dropped */
    sv->requests++;
    memset(&sv->in, 0, sizeof sv->in);
    if (!sv_admit_request(sv, p, pk))
        return;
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
    SvPeer *p = peer->data;
    sv_slot_clear(p);
    char ip[32] = "?";
    enet_address_get_host_ip(&peer->address, ip, sizeof ip);
    p->peer = peer;
    p->serial = ++sv->serial;
    p->ip = peer->address.host;
    snprintf(p->addr, sizeof p->addr, "%s:%u", ip, peer->address.port);
    p->connected_at = sv_now();
    enet_peer_timeout(peer, 0, SV_PEER_TIMEOUT_MS / 2, SV_PEER_TIMEOUT_MS);
    sv_log(sv, p->addr, "connected");
}

static void sv_on_disconnect(Sv *sv, ENetPeer *peer)
{
    SvPeer *p = peer->data;
    if (p->peer != peer)
        return; /* dropped already, or never ours */
    char ignored[64] = "";
    if (p->ignored)
        snprintf(ignored, sizeof ignored, " (%ld requests ignored while muted)", p->ignored);
    sv_log(sv, p->addr, "disconnected%s%s%s%s", p->player ? " (\"" : "", p->player ? p->name : "",
           p->player ? "\")" : "", ignored);
    sv_slot_clear(p);
}

static void sv_event(Sv *sv, ENetEvent *ev)
{
    SvPeer *p = ev->peer ? ev->peer->data : NULL;
    switch (ev->type) {
    case ENET_EVENT_TYPE_CONNECT: sv_on_connect(sv, ev->peer); break;
    case ENET_EVENT_TYPE_DISCONNECT: sv_on_disconnect(sv, ev->peer); break;
    case ENET_EVENT_TYPE_RECEIVE:
        /* A connection being closed is not listened to any more. */
        if (p && p->peer == ev->peer && ev->peer->state == ENET_PEER_STATE_CONNECTED)
            sv_on_packet(sv, p, ev->packet, ev->channelID);
        enet_packet_destroy(ev->packet);
        break;
    default: break;
    }
}

/* ---- the door ---- */

static int sv_is_handshake(const ENetPeer *peer)
{
    return peer->state >= ENET_PEER_STATE_ACKNOWLEDGING_CONNECT &&
           peer->state <= ENET_PEER_STATE_CONNECTION_SUCCEEDED;
}

/* Whether a reply could ever reach addr: port 0, 0.0.0.0, broadcast, multicast
 * and class E sources are spoofed, and a send to them fails, which would stop
 * ENet's sends to every peer after that one. */
static int sv_reachable(const ENetAddress *addr)
{
    uint32_t ip = ntohl(addr->host);
    return addr->port != 0 && ip != INADDR_ANY && ip != INADDR_BROADCAST && (ip >> 28) != 0xE &&
           (ip >> 28) != 0xF;
}

/* Decides a connect from addr (ENet's connect id cid): 1 lets ENet take it, 0
 * drops it unanswered. Makes room when every slot is taken. */
static int sv_door(Sv *sv, const ENetAddress *addr, enet_uint32 cid)
{
    ENetHost *host = sv->host;
    double now = sv_now();
    SvAddr *a = sv_addr_get(&sv->addrs, addr->host, now);
    char ip[32] = "?";
    enet_address_get_host_ip(addr, ip, sizeof ip);
    if (a->banned_until > now) {
        sv_log_refusal(sv, a, ip, "refused a connect: the address is banned for %d ms more",
                       (int)((a->banned_until - now) * 1000.0));
        return 0;
    }
    int same = 0;
    ENetPeer *free_slot = NULL, *handshake = NULL;
    SvPeer *guest = NULL;
    double handshake_at = 0.0;
    for (ENetPeer *ep = host->peers; ep < host->peers + host->peerCount; ep++) {
        SvPeer *p = ep->data;
        if (ep->state == ENET_PEER_STATE_DISCONNECTED) {
            if (!free_slot)
                free_slot = ep;
            continue;
        }
        if (ep->address.host == addr->host) {
            if (ep->address.port == addr->port && ep->connectID == cid)
                return 1; /* a repeat of a connect ENet has; it ignores it */
            same++;
        }
        if (sv_is_handshake(ep)) {
            double at = p->tracked && p->connect_id == ep->connectID ? p->seen_at : now;
            if (!handshake || at < handshake_at) {
                handshake = ep;
                handshake_at = at;
            }
        } else if (p->peer == ep && ep->state == ENET_PEER_STATE_CONNECTED && !p->player &&
                   (!guest || p->connected_at < guest->connected_at)) {
            guest = p;
        }
    }
    if (same >= sv->limits.per_address) {
        sv_log_refusal(sv, a, ip, "refused a connect: %d connections from this address already",
                       same);
        return 0;
    }
    if (free_slot)
        return 1;
    if (handshake) {
        SvPeer *p = handshake->data;
        char hip[32] = "?";
        enet_address_get_host_ip(&handshake->address, hip, sizeof hip);
        sv->evicted++;
        sv_log_addr(sv, sv_addr_get(&sv->addrs, handshake->address.host, now), hip,
                    "evicted an unfinished handshake: every slot is taken and %s is knocking", ip);
        enet_peer_reset(handshake);
        p->tracked = 0;
        return 1;
    }
    if (guest) {
        sv->evicted++;
        sv_drop(sv, guest, 0,
                "every slot is taken: the oldest connection that has not logged in makes room "
                "for a newcomer");
        return 1;
    }
    sv_log_refusal(sv, a, ip,
                   "refused a connect: all %d slots hold logged-in players or closing connections",
                   (int)host->peerCount);
    return 0;
}

/* ENet's hook for every datagram before it is parsed: 1 drops it. Only the
 * connect of a new peer (the reserved peer id) goes to the door. */
static int ENET_CALLBACK sv_intercept(ENetHost *host, ENetEvent *event)
{
    (void)event;
    Sv *sv = ((SvPeer *)host->peers[0].data)->sv;
    const ENetAddress *from = &host->receivedAddress;
    if (!sv_reachable(from)) {
        char ip[32] = "?";
        enet_address_get_host_ip(from, ip, sizeof ip);
        sv_log_refusal(sv, sv_addr_get(&sv->addrs, from->host, sv_now()), ip,
                       "dropped a datagram from port %u of %s: no reply could reach it", from->port,
                       ip);
        return 1;
    }
    const enet_uint8 *data = host->receivedData;
    size_t len = host->receivedDataLength;
    enet_uint16 id;
    if (len < sizeof id)
        return 0;
    memcpy(&id, data, sizeof id);
    id = ENET_NET_TO_HOST_16(id);
    enet_uint16 flags = id & ENET_PROTOCOL_HEADER_FLAG_MASK;
    id &= (enet_uint16) ~(ENET_PROTOCOL_HEADER_FLAG_MASK | ENET_PROTOCOL_HEADER_SESSION_MASK);
    if (id != ENET_PROTOCOL_MAXIMUM_PEER_ID || (flags & ENET_PROTOCOL_HEADER_FLAG_COMPRESSED))
        return 0;
    size_t header = (flags & ENET_PROTOCOL_HEADER_FLAG_SENT_TIME)
                        ? sizeof(ENetProtocolHeader)
                        : offsetof(ENetProtocolHeader, sentTime);
    ENetProtocolConnect connect;
    if (len < header + sizeof connect)
        return 0; /* not a connect: ENet ignores it */
    memcpy(&connect, data + header, sizeof connect);
    if ((connect.header.command & ENET_PROTOCOL_COMMAND_MASK) != ENET_PROTOCOL_COMMAND_CONNECT)
        return 0;
    return sv_door(sv, from, connect.connectID) ? 0 : 1;
}

/* ---- deadlines and network errors ---- */

static void sv_watch(Sv *sv)
{
    const SvLimits *l = &sv->limits;
    double now = sv_now();
    for (size_t i = 0; i < sv->host->peerCount; i++) {
        ENetPeer *ep = &sv->host->peers[i];
        SvPeer *p = &sv->peer[i];
        if (ep->state == ENET_PEER_STATE_DISCONNECTED) {
            p->tracked = 0;
            continue;
        }
        if (sv_is_handshake(ep)) {
            if (!p->tracked || p->connect_id != ep->connectID) {
                p->tracked = 1;
                p->connect_id = ep->connectID;
                p->seen_at = now;
            } else if (now - p->seen_at > l->handshake_ms / 1000.0) {
                char ip[32] = "?";
                enet_address_get_host_ip(&ep->address, ip, sizeof ip);
                sv_log_addr(sv, sv_addr_get(&sv->addrs, ep->address.host, now), ip,
                            "dropped a handshake from port %u: not finished within %d ms",
                            ep->address.port, l->handshake_ms);
                enet_peer_reset(ep);
                p->tracked = 0;
            }
            continue;
        }
        if (p->peer != ep || ep->state != ENET_PEER_STATE_CONNECTED)
            continue;
        if (!p->hello && now - p->connected_at > l->hello_ms / 1000.0)
            sv_drop(sv, p, PROTO_E_STATE, "no hello within %d ms of connecting", l->hello_ms);
        else if (p->hello && !p->player && now - p->hello_at > l->login_ms / 1000.0)
            sv_drop(sv, p, PROTO_E_STATE, "no register or login within %d ms of the hello",
                    l->login_ms);
    }
    sv_summary(sv, now);
}

/* After a failed send: ENet stops its sends at the peer that failed, so find
 * the peers it tried last (their lastSendTime is this service's time) whose
 * address refuses even an empty datagram, and drop them, or every peer after
 * them would starve. */
static void sv_drop_unsendable(Sv *sv, int err)
{
    for (size_t i = 0; i < sv->host->peerCount; i++) {
        ENetPeer *ep = &sv->host->peers[i];
        if (ep->state == ENET_PEER_STATE_DISCONNECTED || ep->lastSendTime != sv->host->serviceTime)
            continue;
        struct sockaddr_in sin;
        memset(&sin, 0, sizeof sin);
        sin.sin_family = AF_INET;
        sin.sin_port = htons(ep->address.port);
        sin.sin_addr.s_addr = ep->address.host;
        if (sendto(sv->host->socket, "", 0, 0, (struct sockaddr *)&sin, sizeof sin) == 0 ||
            errno == EAGAIN || errno == EWOULDBLOCK)
            continue;
        SvPeer *p = &sv->peer[i];
        if (p->peer == ep) {
            sv_drop(sv, p, 0, "sends to it fail: %s", strerror(err));
        } else {
            enet_peer_reset(ep);
            p->tracked = 0;
        }
    }
}

/* enet_host_service returned an error: err is errno, or 0 when none was set
 * (ENet refuses a datagram over its MTU that way). Logged at most every
 * SV_NET_ERROR_LOG_S; the summary counts the rest. */
static void sv_net_error(Sv *sv, int err)
{
    sv->net_errors++;
    if (err)
        sv_drop_unsendable(sv, err);
    double now = sv_now();
    if (sv->net_error_at > 0.0 && now - sv->net_error_at < SV_NET_ERROR_LOG_S)
        return;
    sv->net_error_at = now;
    long n = sv->net_errors - sv->net_errors_logged;
    sv->net_errors_logged = sv->net_errors;
    if (err)
        sv_log(sv, NULL, "network error (%ld since the last such line): %s; serving on", n,
               strerror(err));
    else
        sv_log(sv, NULL,
               "network error (%ld since the last such line): a datagram over ENet's %d-byte "
               "limit, dropped; serving on",
               n, ENET_PROTOCOL_MAXIMUM_MTU);
}

int sv_frame(Sv *sv, int timeout_ms, Err *e)
{
    (void)e;
    ENetEvent ev;
    enet_uint32 wait = timeout_ms < 0 ? 0u : (enet_uint32)timeout_ms;
    /* Errors count against the frame's budget too, so a flood of bad
     * datagrams cannot keep the frame from its commit. */
    for (int n = 0; n < SV_EVENTS_PER_FRAME; n++) {
        errno = 0;
        int rc = enet_host_service(sv->host, &ev, wait);
        wait = 0;
        if (rc == 0)
            break;
        if (rc < 0) {
            int err = errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? 0 : errno;
            sv_net_error(sv, err);
            continue;
        }
        sv_event(sv, &ev);
    }
    sv_commit(sv);
    sv_watch(sv);
    enet_host_flush(sv->host);
    return ERR_OK;
}

/* ---- life cycle ---- */

static void ENET_CALLBACK sv_enet_no_memory(void)
{
    /* ENet checks for NULL after calling this; the default would abort(). */
}

int sv_init(Sv *sv, const SvConfig *cfg, Err *e)
{
    memset(sv, 0, sizeof *sv);
    sv->cfg = *cfg;
    if (!sv->cfg.bind)
        sv->cfg.bind = SV_DEFAULT_BIND;
    if (sv->cfg.rate <= 0)
        sv->cfg.rate = SV_DEFAULT_RATE;
    if (cfg->limits)
        sv->limits = *cfg->limits;
    else
        sv_limits_default(&sv->limits);
    sv->cfg.limits = &sv->limits;
    sv_log_init(&sv->log, cfg->log, sv->limits.log_per_s, sv->limits.log_global_per_s);
    for (int i = 0; i < SV_MAX_PEERS; i++)
        sv->peer[i].sv = sv;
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
    ENetCallbacks calls = {mem_alloc, mem_free, sv_enet_no_memory};
    if (enet_initialize_with_callbacks(ENET_VERSION, &calls) != 0) {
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
    sv->host->duplicatePeers =
        (size_t)sv->limits.per_address; /* ENet's own check, behind the door */
    for (size_t i = 0; i < sv->host->peerCount; i++)
        sv->host->peers[i].data = &sv->peer[i];
    sv->host->intercept = sv_intercept;
    struct sockaddr_in sin;
    socklen_t sl = sizeof sin;
    unsigned port = (unsigned)cfg->port;
    if (getsockname(sv->host->socket, (struct sockaddr *)&sin, &sl) == 0)
        port = ntohs(sin.sin_port);
    char ip[32] = "?";
    enet_address_get_host_ip(&addr, ip, sizeof ip);
    snprintf(sv->addr, sizeof sv->addr, "%s:%u", ip, port);
    sv->summary_at = sv_now();
    sv_log_always(sv, "fightd %s: database %s (schema %d), listening on %s", FIGHT_VERSION,
                  cfg->db_path, db_schema_version(sv->db), sv->addr);
    const char *note = db_notice(sv->db);
    if (note[0])
        sv_log_always(sv, "%s", note);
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
    Err e;
    if (db_checkpoint(sv->db, &e))
        sv_log_always(sv, "%s", e.msg);
    else
        sv_log_always(sv, "database %s checkpointed: it is one self-contained file",
                      sv->cfg.db_path);
    db_close(sv->db);
    sv->db = NULL;
    mem_free(sv->pending_bytes);
    sv->pending_bytes = NULL;
    sv_stats_free(&sv->stats);
    sv_log_always(sv, "stopped after %ld requests and %ld commits", sv->requests, sv->commits);
}
