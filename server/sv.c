/* sv: the network thread: its peers, the door, deadlines, rate limits, the
 * tick, and the hand-over of requests to the storage thread and of its answers
 * to the peers (see sv.h).
 *
 * Sending may drop the peer (its queue over queue_kb): after a send, code that
 * uses p->peer checks it. */
#define _GNU_SOURCE
#include "server/sv.h"

#include "base/mem.h"
#include "base/text.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <sodium.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#ifndef FIGHT_VERSION
#define FIGHT_VERSION "0"
#endif

static void sv_send_on(SvPeer *p, int channel, const uint8_t *bytes, size_t len);
static void sv_vrefuse(Sv *sv, SvPeer *p, uint8_t request_type, uint32_t request_id, uint8_t code,
                       const char *fmt, va_list ap);

/* The codec's numbers for the seal's (common/ knows no libsodium). */
_Static_assert(PROTO_SEALED == SEAL_TYPE, "the envelope's type");
_Static_assert(PROTO_KX_BYTES == SEAL_KX_BYTES, "a session key half");
_Static_assert(PROTO_CIPHER_CHACHA20_POLY1305 == SEAL_CHACHA20_POLY1305, "a cipher");
_Static_assert(PROTO_CIPHER_AES256_GCM == SEAL_AES256_GCM, "a cipher");
_Static_assert(PROTO_CIPHER_NONE == SEAL_NONE, "a cipher");
_Static_assert(PROTO_CIPHERS_KNOWN == SEAL_CIPHERS_KNOWN, "the ciphers");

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

/* A line told at most every SV_REFUSAL_LOG_S per address (*logged: when it
 * last was, in the address's record); the summary counts every event. */
static void sv_log_meteredv(Sv *sv, double *logged, const char *peer, const char *fmt, va_list ap)
{
    double now = sv_now();
    if (*logged > 0.0 && now - *logged < SV_REFUSAL_LOG_S)
        return;
    *logged = now;
    sv_logv(sv, NULL, peer, fmt, ap);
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
    va_list ap;
    va_start(ap, fmt);
    sv_log_meteredv(sv, &a->refusal_logged, peer, fmt, ap);
    va_end(ap);
}

/* A connection evicted to let in a newcomer from its own address: counted,
 * and told as a refusal is (a host that connects again and again evicts its
 * own connections as fast). */
static void sv_log_eviction(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_log_eviction(Sv *sv, SvAddr *a, const char *peer, const char *fmt, ...)
{
    sv->evicted++;
    va_list ap;
    va_start(ap, fmt);
    sv_log_meteredv(sv, &a->eviction_logged, peer, fmt, ap);
    va_end(ap);
}

void sv_log(Sv *sv, const char *peer, const char *fmt, ...)
{
    SvAddr *a = NULL;
    /* Handlers pass p->addr: that names the slot, and so the address to charge. */
    for (int i = 0; peer && i < sv->npeers; i++)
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
    if (!sv->log.lost && !sv->ignored && !sv->refused && !sv->evicted && !errors && !sv->unopened)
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
             "room, %ld network errors not logged, %ld datagrams dropped unopened",
             span, sv->log.lost, most, sv->ignored, sv->refused, sv->evicted, errors,
             sv->unopened);
    sv_log_notice(&sv->log, NULL, line);
    sv->log.lost = sv->ignored = sv->refused = sv->evicted = sv->unopened = 0;
    sv->net_errors_logged = sv->net_errors;
}

/* ---- sending ---- */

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

/* The one way out to a peer: bytes as a packet for channel (reliable on the
 * reliable channel, and counted in p->queued until ENet lets it go), sealed
 * when p's session is. NULL when out of memory (or, never in practice, when
 * the session's counters are spent). */
static ENetPacket *sv_packet(SvPeer *p, int channel, const uint8_t *bytes, size_t len)
{
    int reliable = channel == PROTO_CHANNEL_RELIABLE;
    int sealed = seal_on(&p->seal);
    ENetPacket *pk = enet_packet_create(sealed ? NULL : bytes, sealed ? len + SEAL_OVERHEAD : len,
                                        reliable ? ENET_PACKET_FLAG_RELIABLE : 0);
    if (!pk)
        return NULL;
    if (sealed && !seal_wrap(&p->seal, channel, bytes, len, pk->data, pk->dataLength)) {
        enet_packet_destroy(pk);
        return NULL;
    }
    if (reliable) {
        pk->userData = p;
        pk->freeCallback = sv_packet_gone;
        p->queued += pk->dataLength;
    }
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
    sv_send_on(p, PROTO_CHANNEL_RELIABLE, bytes, len);
}

static void sv_send_on(SvPeer *p, int channel, const uint8_t *bytes, size_t len)
{
    if (!p->peer || p->peer->state != ENET_PEER_STATE_CONNECTED)
        return;
    ENetPacket *pk = sv_packet(p, channel, bytes, len);
    if (pk && enet_peer_send(p->peer, (enet_uint8)channel, pk) < 0)
        enet_packet_destroy(pk);
}

/* The peer in slot with serial, or NULL when that connection is gone. */
static SvPeer *sv_peer_of(Sv *sv, int slot, uint32_t serial)
{
    if (slot < 0 || slot >= sv->npeers)
        return NULL;
    SvPeer *p = &sv->peer[slot];
    return p->peer && p->serial == serial ? p : NULL;
}

/* Sends m (its request id as set) reliably to p. */
static void sv_send(Sv *sv, SvPeer *p, ProtoMsg *m)
{
    size_t len = 0;
    Err e;
    if (proto_encode(m, sv->buf, sizeof sv->buf, &len, &e)) {
        sv_log(sv, p->addr, "BUG: %s does not encode: %s", proto_type_name(m->type), e.msg);
        return;
    }
    sv_send_bytes(p, sv->buf, len);
}

/* Sends p an error about a message of type request_type (request_id as
 * given, 0 for none) and logs it. */
static void sv_vrefuse(Sv *sv, SvPeer *p, uint8_t request_type, uint32_t request_id, uint8_t code,
                       const char *fmt, va_list ap)
{
    ProtoMsg *m = &sv->out;
    memset(m, 0, sizeof *m);
    m->type = PROTO_ERROR;
    m->request_id = request_id;
    m->u.error.code = code;
    m->u.error.request_type = request_type;
    vsnprintf(m->u.error.text, sizeof m->u.error.text, fmt, ap);
    sv_log(sv, p->addr, "%s #%u: %s: %s", proto_type_name(request_type), request_id,
           proto_code_name(code), m->u.error.text);
    sv_send(sv, p, m);
}

/* An error reply to the request in sv->in, logged. */
static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    uint8_t type = sv->in.type;
    uint32_t id = sv->in.request_id;
    va_list ap;
    va_start(ap, fmt);
    sv_vrefuse(sv, p, type, id, code, fmt, ap);
    va_end(ap);
}

/* Puts a job for the storage thread (body, then more, as one record): 0, or
 * ERR_LIMIT when its queue is full (the code alone: the caller answers busy
 * or tries again). p may be NULL (a job about no connection). */
static int sv_job(Sv *sv, const SvPeer *p, int kind, const void *body, size_t len, const void *more,
                  size_t more_len)
{
    /* One record: the job, then body and more (a match's record and its
     * replay) copied together. */
    SvJob job;
    memset(&job, 0, sizeof job);
    job.kind = (uint8_t)kind;
    job.slot = -1;
    if (p) {
        job.slot = (int32_t)(p - sv->peer);
        job.serial = p->serial;
        job.ip = p->ip;
        memcpy(job.addr, p->addr, sizeof job.addr);
        memcpy(job.challenge, p->challenge, sizeof job.challenge);
        memcpy(job.kx_public, p->kx.public_key, sizeof job.kx_public);
        job.ciphers = (uint8_t)sv->ciphers;
    }
    if (!more_len)
        return sv_queue_try_put(&sv->jobs, &job, sizeof job, body, len) ? ERR_LIMIT : ERR_OK;
    if (len + more_len > SV_QUEUE_RECORD_MAX)
        return ERR_LIMIT;
    memcpy(sv->job_buf, body, len);
    memcpy(sv->job_buf + len, more, more_len);
    return sv_queue_try_put(&sv->jobs, &job, sizeof job, sv->job_buf, len + more_len) ? ERR_LIMIT
                                                                                     : ERR_OK;
}

/* ---- what sv_match reaches of the server (SvMatchImports) ---- */

static SvMatchConn sv_conn(const Sv *sv, const SvPeer *p)
{
    SvMatchConn c = {(int)(p - sv->peer), p->serial, p->player};
    return c;
}

static void sv_im_send(void *ctx, int slot, uint32_t serial, ProtoMsg *m)
{
    Sv *sv = ctx;
    SvPeer *p = sv_peer_of(sv, slot, serial);
    if (p)
        sv_send(sv, p, m);
}

static void sv_im_send_bytes(void *ctx, int slot, uint32_t serial, int channel,
                             const uint8_t *bytes, size_t len)
{
    SvPeer *p = sv_peer_of(ctx, slot, serial);
    if (p)
        sv_send_on(p, channel, bytes, len);
}

static void sv_im_refuse(void *ctx, int slot, uint32_t serial, uint8_t request_type,
                         uint32_t request_id, uint8_t code, const char *fmt, va_list ap)
{
    Sv *sv = ctx;
    SvPeer *p = sv_peer_of(sv, slot, serial);
    if (p)
        sv_vrefuse(sv, p, request_type, request_id, code, fmt, ap);
}

static int sv_im_store(void *ctx, const DbMatch *rec, const uint8_t *replay, size_t len)
{
    return sv_job(ctx, NULL, SV_JOB_MATCH, rec, sizeof *rec, replay, len);
}

/* As sv_log: a line about a connection is charged to its address. */
static void sv_im_log(void *ctx, int slot, uint32_t serial, const char *fmt, va_list ap)
{
    Sv *sv = ctx;
    SvPeer *p = slot >= 0 ? sv_peer_of(sv, slot, serial) : NULL;
    SvAddr *a = p ? sv_addr_get(&sv->addrs, p->ip, sv_now()) : NULL;
    sv_logv(sv, a, p ? p->addr : NULL, fmt, ap);
}

static double sv_im_now(void *ctx)
{
    (void)ctx;
    return sv_now();
}

static int64_t sv_im_wall(void *ctx)
{
    (void)ctx;
    return (int64_t)time(NULL);
}

/* c's connection is going: its match, queue or audience hears of it. */
static void sv_match_leaves(Sv *sv, const SvPeer *p)
{
    SvMatchConn c = sv_conn(sv, p);
    sv_match_gone(&sv->matches, &c);
}

/* Asks ENet to close p after what is queued has gone (no-op once dropped). */
static void sv_close_later(SvPeer *p)
{
    if (p->peer)
        enet_peer_disconnect_later(p->peer, 0);
}

/* ---- hello ---- */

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
        sv_close_later(p); /* after the error, which is queued already */
        return;
    }
    p->hello = 1;
    p->hello_at = sv_now();
    randombytes_buf(p->challenge, sizeof p->challenge);
    seal_kx_new(&p->kx);
    sv_log(sv, p->addr, "hello: %s %s", h->software, h->software_version);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_HELLO_OK;
    ProtoHelloOk *ok = &sv->out.u.hello_ok;
    ok->version = PROTO_VERSION;
    snprintf(ok->software, sizeof ok->software, "fightd");
    snprintf(ok->software_version, sizeof ok->software_version, "%s", FIGHT_VERSION);
    memcpy(ok->challenge, p->challenge, sizeof ok->challenge);
    memcpy(ok->kx_public, p->kx.public_key, sizeof ok->kx_public);
    ok->ciphers = (uint8_t)sv->ciphers;
    ok->rate = (uint32_t)sv->cfg.rate;
    ok->burst = (uint32_t)sv->cfg.rate * SV_BURST_SECONDS;
    sv->out.request_id = sv->in.request_id;
    sv_send(sv, p, &sv->out);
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

/* Empties a slot (its server stays); the session's keys are wiped. */
static void sv_slot_clear(SvPeer *p)
{
    Sv *sv = p->sv;
    seal_wipe(&p->seal);
    seal_kx_wipe(&p->kx);
    memset(p, 0, sizeof *p);
    p->sv = sv;
}

/* Drops a connection at once, unannounced and unlogged: out of its match or
 * queue, its ENet peer reset, the slot free on return. */
static void sv_drop_now(Sv *sv, SvPeer *p)
{
    sv_match_leaves(sv, p);
    enet_peer_disconnect_now(p->peer, 0);
    sv_slot_clear(p);
}

/* What a connection's line at its end adds: " (N requests ignored while
 * muted, M datagrams dropped unopened)", or "". */
#define SV_PEER_COUNTS_MAX 96
static void sv_peer_counts(const SvPeer *p, char *out, size_t size)
{
    out[0] = '\0';
    if (p->ignored && p->unopened)
        snprintf(out, size, " (%ld requests ignored while muted, %ld datagrams dropped unopened)",
                 p->ignored, p->unopened);
    else if (p->ignored)
        snprintf(out, size, " (%ld requests ignored while muted)", p->ignored);
    else if (p->unopened)
        snprintf(out, size, " (%ld datagrams dropped unopened)", p->unopened);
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
    char ignored[SV_PEER_COUNTS_MAX];
    sv_peer_counts(p, ignored, sizeof ignored);
    /* Charged to the global budget only: a flood of this peer's own lines must
     * not hide why it was dropped. */
    sv_log_addr(sv, NULL, p->addr, "dropped%s%s%s: %s%s", p->player ? " (\"" : "",
                p->player ? p->name : "", p->player ? "\")" : "", why, ignored);
    if (!code) {
        sv_drop_now(sv, p);
        return;
    }
    sv_match_leaves(sv, p);
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_ERROR;
    m.u.error.code = code;
    snprintf(m.u.error.text, sizeof m.u.error.text, "%s", why);
    size_t len;
    ENetPacket *pk = NULL;
    if (!proto_encode(&m, sv->buf, sizeof sv->buf, &len, NULL) &&
        (pk = sv_packet(p, PROTO_CHANNEL_RELIABLE, sv->buf, len)) &&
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
        sv_close_later(p);
    }
}

/* A request the storage thread answers, handed on in its turn; a full queue
 * is answered at once. */
static void sv_forward(Sv *sv, SvPeer *p, const ENetPacket *pk)
{
    if (sv_job(sv, p, SV_JOB_REQUEST, pk->data, pk->dataLength, NULL, 0) == 0) {
        if (sv->in.type == PROTO_REGISTER || sv->in.type == PROTO_LOGIN)
            p->auth_pending++;
        return;
    }
    sv->busy++;
    sv_error(sv, p, PROTO_E_BUSY,
             "the server's storage is behind (%ld requests wait for it): nothing was done, try "
             "again",
             sv_queue_count(&sv->jobs));
}

/* Judges a datagram of p's before anything reads it (seal_open): 1 when it
 * is to be read (an envelope is opened in place: pk holds the message), 0
 * when it is dropped, unread and unanswered. A drop is counted, and told in
 * a line at most every SV_REFUSAL_LOG_S per connection, charged to the
 * global budget (a spoofer must not spend the victim's address's). */
static int sv_open(Sv *sv, SvPeer *p, ENetPacket *pk, int channel)
{
    size_t len = 0;
    int verdict = seal_open(&p->seal, channel, pk->data, pk->dataLength, &len);
    if (verdict == SEAL_OK) {
        pk->dataLength = len;
        return 1;
    }
    p->unopened++;
    sv->unopened++;
    sv->unopened_total++;
    double now = sv_now();
    if (p->unopened_logged > 0.0 && now - p->unopened_logged < SV_REFUSAL_LOG_S)
        return 0;
    p->unopened_logged = now;
    sv_log_addr(sv, NULL, p->addr,
                "dropped a datagram on channel %d unread: %s (%ld so far on this connection)",
                channel, seal_verdict_text(verdict), p->unopened);
    return 0;
}

static void sv_on_packet(Sv *sv, SvPeer *p, const ENetPacket *pk, int channel)
{
    if (p->malformed >= SV_MAX_MALFORMED)
        return; /* being dropped */
    memset(&sv->in, 0, PROTO_HEADER_BYTES + 16);
    Err e;
    /* Inputs are per-tick traffic: their own budget, never the request rate. */
    ProtoMsg head;
    if (proto_decode_header(pk->data, pk->dataLength, &head, NULL) == 0 &&
        head.type == PROTO_INPUT) {
        if (proto_decode(pk->data, pk->dataLength, &sv->in, &e)) {
            sv->in.type = PROTO_INPUT;
            sv_malformed(sv, p, PROTO_E_MALFORMED, &e);
            return;
        }
        SvMatchConn c = sv_conn(sv, p);
        sv_match_input(&sv->matches, &c, &sv->in.u.input);
        return;
    }
    sv->requests++;
    if (!sv_admit_request(sv, p, pk))
        return;
    int rc = proto_decode(pk->data, pk->dataLength, &sv->in, &e);
    if (rc) {
        uint8_t code = rc == ERR_NOTFOUND ? PROTO_E_UNKNOWN_TYPE
                       : rc == ERR_RANGE  ? PROTO_E_RANGE
                       : rc == ERR_LIMIT  ? PROTO_E_LIMIT
                                          : PROTO_E_MALFORMED;
        sv_malformed(sv, p, code, &e);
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
    if ((sv->in.type == PROTO_REGISTER || sv->in.type == PROTO_LOGIN) &&
        !(sv->ciphers & sv->in.u.auth.cipher)) {
        sv_error(sv, p, PROTO_E_INVALID,
                 "cipher %s is not one this server offers (hello_ok's ciphers 0x%02x)",
                 seal_cipher_name(sv->in.u.auth.cipher), sv->ciphers);
        return;
    }
    sv_forward(sv, p, pk);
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
    char ignored[SV_PEER_COUNTS_MAX];
    sv_peer_counts(p, ignored, sizeof ignored);
    sv_log(sv, p->addr, "disconnected%s%s%s%s", p->player ? " (\"" : "", p->player ? p->name : "",
           p->player ? "\")" : "", ignored);
    sv_match_leaves(sv, p);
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
        if (p && p->peer == ev->peer && ev->peer->state == ENET_PEER_STATE_CONNECTED &&
            sv_open(sv, p, ev->packet, ev->channelID))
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

/* Makes room at an address that holds per_address connections for a newcomer
 * from it (a household, a LAN party behind one router): the address's
 * oldest handshake or connection that has not logged in (and has no login
 * under way) goes, at once. ep is it. */
static void sv_evict_own(Sv *sv, SvAddr *a, ENetPeer *ep, double now)
{
    SvPeer *p = ep->data;
    char ip[32] = "?";
    enet_address_get_host_ip(&ep->address, ip, sizeof ip);
    if (sv_is_handshake(ep)) {
        sv_log_eviction(sv, a, ip,
                        "evicted a handshake from port %u for a newcomer from the same address "
                        "(it holds per_address %d connections; those not logged in make room)",
                        ep->address.port, sv->limits.per_address);
        /* Told, unlike a handshake that makes room at a full server (most of
         * those vanished): one datagram for the one that came, and a client
         * that had its verify already learns at once that it is out. */
        enet_peer_disconnect_now(ep, 0);
        p->tracked = 0;
        return;
    }
    sv_log_eviction(sv, a, p->addr,
                    "evicted for a newcomer from the same address: connected %.1f s ago, %s (it "
                    "holds per_address %d connections; those not logged in make room)",
                    now - p->connected_at, p->hello ? "not logged in" : "no hello yet",
                    sv->limits.per_address);
    sv_drop_now(sv, p);
}

/* Decides a connect from addr (ENet's connect id cid): 1 lets ENet take it, 0
 * drops it unanswered. Makes room at an address at its per_address (its
 * oldest connection that has not logged in goes), and when every slot is
 * taken. */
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
    ENetPeer *free_slot = NULL, *handshake = NULL, *own = NULL;
    SvPeer *guest = NULL;
    double handshake_at = 0.0, own_at = 0.0;
    for (ENetPeer *ep = host->peers; ep < host->peers + host->peerCount; ep++) {
        SvPeer *p = ep->data;
        if (ep->state == ENET_PEER_STATE_DISCONNECTED) {
            if (!free_slot)
                free_slot = ep;
            continue;
        }
        int ours = ep->address.host == addr->host;
        if (ours) {
            if (ep->address.port == addr->port && ep->connectID == cid)
                return 1; /* a repeat of a connect ENet has; it ignores it */
            same++;
        }
        /* Not logged in, and no login under way: what may make room. */
        double at = -1.0;
        if (sv_is_handshake(ep)) {
            at = p->tracked && p->connect_id == ep->connectID ? p->seen_at : now;
            if (!handshake || at < handshake_at) {
                handshake = ep;
                handshake_at = at;
            }
        } else if (p->peer == ep && !p->player) {
            if (ep->state == ENET_PEER_STATE_CONNECTED &&
                (!guest || p->connected_at < guest->connected_at))
                guest = p;
            if (!p->auth_pending)
                at = p->connected_at;
        }
        if (ours && at >= 0.0 && (!own || at < own_at)) {
            own = ep;
            own_at = at;
        }
    }
    if (same >= sv->limits.per_address) {
        if (!own) {
            sv_log_refusal(sv, a, ip,
                           "refused a connect: %d connections from this address already, every "
                           "one logged in or logging in",
                           same);
            return 0;
        }
        sv_evict_own(sv, a, own, now);
        return 1; /* its slot is free now */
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
        else if (p->hello && !p->player && !p->auth_pending &&
                 now - p->hello_at > l->login_ms / 1000.0)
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

/* ---- the storage thread's answers ---- */

/* p has logged in: its session's keys, from our half and the client's, for
 * the cipher it picked (the login's kx_public and cipher, which its
 * signature covered). From here every message each way is sealed, the
 * login's answer first. Our secret half is wiped: nothing needs it again. */
static void sv_seal_start(Sv *sv, SvPeer *p, const uint8_t *session, size_t len)
{
    Err e;
    int rc = len == PROTO_KX_BYTES + 1
                 ? seal_start(&p->seal, SEAL_SERVER, session[PROTO_KX_BYTES], &p->kx, session, &e)
                 : err_set(&e, ERR_INTERNAL, "no session key came with it");
    sodium_memzero(p->kx.secret_key, sizeof p->kx.secret_key);
    if (rc)
        sv_drop(sv, p, PROTO_E_INVALID, "the login's session key: %s", e.msg);
}

/* One result: a reply to send, a login to take note of, a line to log, a
 * request only this thread can answer. */
static void sv_on_result(Sv *sv, const SvResult *r, const uint8_t *body, size_t len)
{
    if (r->kind == SV_RESULT_LOG || r->kind == SV_RESULT_NOTICE) {
        const char *text = len ? (const char *)body : "";
        if (r->kind == SV_RESULT_NOTICE)
            sv_log_notice(&sv->log, NULL, text);
        else
            sv_log_line(&sv->log, r->slot >= 0 ? sv_addr_get(&sv->addrs, r->ip, sv_now()) : NULL,
                        r->addr, text, sv_now());
        return;
    }
    if (r->kind == SV_RESULT_STORED) {
        SvStored stored;
        if (len == sizeof stored) {
            memcpy(&stored, body, sizeof stored);
            sv_match_stored(&sv->matches, &stored);
        }
        return;
    }
    if (r->kind == SV_RESULT_DRAINED) {
        sv->stopping = 2;
        return;
    }
    SvPeer *p = sv_peer_of(sv, r->slot, r->serial);
    if (r->request_type == PROTO_REGISTER || r->request_type == PROTO_LOGIN) {
        if (p && r->kind == SV_RESULT_REPLY && p->auth_pending > 0)
            p->auth_pending--;
    }
    if (!p || p->peer->state != ENET_PEER_STATE_CONNECTED)
        return; /* gone (or closing) before its answer */
    SvMatchConn c = sv_conn(sv, p);
    switch (r->kind) {
    case SV_RESULT_REPLY: sv_send_bytes(p, body, len); break;
    case SV_RESULT_LOGIN:
        p->player = r->player;
        snprintf(p->name, sizeof p->name, "%s", r->name);
        sv_seal_start(sv, p, body, len);
        break;
    case SV_RESULT_QUEUE:
        if (len == sizeof(SvTicket)) {
            SvTicket ticket; /* about 1 KB */
            memcpy(&ticket, body, sizeof ticket);
            sv_match_queue(&sv->matches, &c, r->player, r->name, r->request_id, &ticket);
        }
        break;
    case SV_RESULT_PASS:
        if (proto_decode(body, len, &sv->in, NULL) == 0)
            sv_match_request(&sv->matches, &c, &sv->in, r->stored_match);
        break;
    default: break;
    }
}

/* Hands on what the storage thread has answered, until the next tick is due
 * (a burst of answers, 64 matches beginning at once, waits for the frame
 * after the tick rather than hold the tick up). */
static void sv_results(Sv *sv)
{
    sv_queue_clear_wake(&sv->results);
    for (int n = 0; n < SV_RESULTS_PER_FRAME; n++) {
        if ((n & 7) == 7 && sv_now() >= sv->next_tick)
            return; /* what is left: sv_wait does not wait for it */
        size_t len = sv_queue_try_take(&sv->results, sv->result_buf, SV_QUEUE_RECORD_MAX);
        if (len < sizeof(SvResult))
            return;
        SvResult r;
        memcpy(&r, sv->result_buf, sizeof r);
        sv_on_result(sv, &r, sv->result_buf + sizeof r, len - sizeof r);
    }
}

/* ---- the tick ---- */

/* Arms the timer for the next tick's deadline. */
static void sv_arm_timer(Sv *sv)
{
    struct itimerspec its;
    memset(&its, 0, sizeof its);
    double whole = floor(sv->next_tick);
    its.it_value.tv_sec = (time_t)whole;
    its.it_value.tv_nsec = (long)((sv->next_tick - whole) * 1e9);
    if (its.it_value.tv_nsec >= 1000000000L)
        its.it_value.tv_nsec = 999999999L;
    timerfd_settime(sv->timer_fd, TFD_TIMER_ABSTIME, &its, NULL);
}

/* Runs the ticks that are due; each one's lateness is how long after its
 * deadline it began. */
static void sv_ticks(Sv *sv)
{
    const double period = 1.0 / SV_TICK_HZ;
    double now = sv_now();
    for (int n = 0; n < SV_CATCH_UP_TICKS && now >= sv->next_tick; n++) {
        double late = now - sv->next_tick;
        if (late > sv->late_worst_s)
            sv->late_worst_s = late;
        if (late >= period) {
            /* Rare, and what an operator must hear of: the machine is too
             * busy for the matches' clock. */
            sv->late_ticks++;
            sv_log(sv, NULL, "tick %llu began %.1f ms late (a tick is %.1f ms)",
                   (unsigned long long)sv->ticks, late * 1e3, period * 1e3);
        }
        sv_match_tick(&sv->matches, late);
        sv->ticks++;
        sv->next_tick += period;
        now = sv_now();
    }
    if (now - sv->next_tick > 1.0) {
        /* Stopped for a second or more (a debugger, a suspended process):
         * the lost ticks are not run in a burst; the matches resume. */
        sv_log(sv, NULL, "the tick fell %.1f s behind: it starts again from now",
               now - sv->next_tick);
        sv->next_tick = now + period;
    }
    sv_watch(sv);
}

/* Waits for a datagram, an answer of the storage thread, or the next tick's
 * deadline, at most timeout_ms.
 *
 * While matches run, the socket is served at most every SV_BATCH_S: every
 * fighter sends an input a tick, and a frame per datagram would cost a poll,
 * a pass of ENet over every peer and an empty recvmsg each time; two
 * milliseconds' datagrams are taken in one frame instead (against one
 * millisecond's: 16.5 and 21.8 us of CPU per match tick against 19.8 and 27.0
 * us, in alternate runs of fight-bench server). An input waits at most that
 * (it has the input delay, 50 ms, to arrive), and so does a request; with no
 * match on, each datagram is served as it comes. */
static void sv_wait(Sv *sv, int timeout_ms)
{
    sv_arm_timer(sv);
    struct pollfd fds[3] = {{sv_queue_wake_fd(&sv->results), POLLIN, 0},
                            {sv->timer_fd, POLLIN, 0},
                            {(int)sv->host->socket, POLLIN, 0}};
    /* Answers or events still waiting (a frame cut short by its tick) are
     * taken at once. */
    double now = sv_now();
    if (now >= sv->next_tick || sv->events_left || sv_queue_count(&sv->results) > 0)
        return;
    nfds_t n = 3;
    double rest = SV_BATCH_S - (now - sv->served_at);
    if (sv->matches.live > 0 && rest > 0) {
        n = 2; /* the socket is not watched: the next frame serves it */
        int ms = (int)(rest * 1000.0) + 1;
        timeout_ms = ms < timeout_ms ? ms : timeout_ms;
    }
    if (poll(fds, n, timeout_ms) > 0 && (fds[1].revents & POLLIN)) {
        uint64_t expirations;
        if (read(sv->timer_fd, &expirations, sizeof expirations) < 0) {
            /* EAGAIN: it was read already */
        }
    }
}

int sv_frame(Sv *sv, int timeout_ms, Err *e)
{
    (void)e;
    sv_ticks(sv);
    sv_results(sv);
    ENetEvent ev;
    /* Errors count against the frame's budget too, so a flood of bad
     * datagrams cannot keep the frame from its tick. The first call sends and
     * receives; what else it received comes out without another pass over
     * every peer. */
    errno = 0;
    sv->events_left = 0;
    sv->served_at = sv_now();
    int rc = enet_host_service(sv->host, &ev, 0);
    for (int n = 1; rc != 0; n++) {
        if (rc < 0) {
            int err = errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? 0 : errno;
            sv_net_error(sv, err);
        } else {
            sv_event(sv, &ev); /* an event taken out of ENet is always handled */
        }
        if (n == SV_EVENTS_PER_FRAME || ((n & 15) == 0 && sv_now() >= sv->next_tick)) {
            sv->events_left = 1; /* the rest stays queued in ENet for the next frame */
            break;
        }
        errno = 0;
        rc = rc < 0 ? enet_host_service(sv->host, &ev, 0) : enet_host_check_events(sv->host, &ev);
    }
    enet_host_flush(sv->host);
    sv_wait(sv, timeout_ms);
    return ERR_OK;
}

/* ---- life cycle ---- */

static void ENET_CALLBACK sv_enet_no_memory(void)
{
    /* ENet checks for NULL after calling this; the default would abort(). */
}

static void sv_free(Sv *sv)
{
    sv_match_free(&sv->matches);
    sv_store_free(&sv->store);
    sv_queue_free(&sv->jobs);
    sv_queue_free(&sv->results);
    mem_free(sv->result_buf);
    mem_free(sv->job_buf);
    if (sv->peer)
        sodium_memzero(sv->peer, (size_t)sv->npeers * sizeof *sv->peer); /* the session keys */
    mem_free(sv->peer);
    sv->result_buf = NULL;
    sv->job_buf = NULL;
    sv->peer = NULL;
    if (sv->timer_fd >= 0)
        close(sv->timer_fd);
    sv->timer_fd = -1;
    db_close(sv->db);
    sv->db = NULL;
    sv_log_stop_writer(&sv->log);
}

/* The network thread's priority (see sv_init); called after the other
 * threads are made, which would otherwise inherit it. */
static void sv_raise_priority(Sv *sv)
{
    if (sv->cfg.normal_priority) {
        sv_log_always(sv, "the network thread runs at normal priority (--normal-priority)");
        return;
    }
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = SV_RT_PRIORITY;
    int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
        sv->priority = 2;
        sv_log_always(sv,
                      "the network thread runs at real-time priority (SCHED_FIFO %d): a busy "
                      "machine does not delay its ticks",
                      SV_RT_PRIORITY);
        return;
    }
    if (setpriority(PRIO_PROCESS, (id_t)syscall(SYS_gettid), SV_NICE_PRIORITY) == 0) {
        sv->priority = 1;
        sv_log_always(sv,
                      "the network thread runs at nice %d (a real-time priority is not "
                      "allowed: %s)",
                      SV_NICE_PRIORITY, strerror(rc));
        return;
    }
    sv_log_always(sv, "the network thread runs at normal priority (this user may not raise it: %s)",
                  strerror(rc));
}

int sv_init(Sv *sv, const SvConfig *cfg, Err *e)
{
    memset(sv, 0, sizeof *sv);
    sv->timer_fd = -1;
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
    if (cfg->port < 0 || cfg->port > 65535)
        return err_set(e, ERR_RANGE, "--port %d is not 0 .. 65535", cfg->port);
    /* The log's file is written by a thread of its own: the network thread
     * must not wait for a disk. */
    int rc = sv_log_start_writer(&sv->log, e);
    if (rc)
        return rc;
    if (sodium_init() < 0) {
        sv_log_stop_writer(&sv->log);
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    }
    sv->ciphers = seal_ciphers() | (cfg->bench_unsealed ? (unsigned)SEAL_NONE : 0u);
    sv->npeers = sv->limits.peers;
    sv->peer = mem_calloc((size_t)sv->npeers, sizeof *sv->peer);
    sv->result_buf = mem_alloc(SV_QUEUE_RECORD_MAX);
    sv->job_buf = mem_alloc(SV_QUEUE_RECORD_MAX);
    if (!sv->peer || !sv->result_buf || !sv->job_buf) {
        sv_free(sv);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < sv->npeers; i++)
        sv->peer[i].sv = sv;
    if ((rc = db_open(&sv->db, cfg->db_path, NULL, e)))
        goto fail;
    int closed = 0;
    Err ce;
    if (db_match_close_live(sv->db, &closed, &ce))
        sv_log_always(sv, "%s", ce.msg);
    else if (closed)
        sv_log_always(sv,
                      "%d match%s left live by a server that stopped abruptly: stored as "
                      "unfinished",
                      closed, closed == 1 ? "" : "es");
    const SvMatchImports im = {.ctx = sv,
                               .send = sv_im_send,
                               .send_bytes = sv_im_send_bytes,
                               .refuse = sv_im_refuse,
                               .store = sv_im_store,
                               .log = sv_im_log,
                               .now = sv_im_now,
                               .wall = sv_im_wall};
    int64_t next_match = 0;
    if ((rc = db_match_next_id(sv->db, &next_match, e)) ||
        (rc = sv_match_init(&sv->matches, sv->npeers, &im, sv->limits.forfeit_ms, next_match, e)) ||
        (rc = sv_queue_init(&sv->jobs, SV_JOBS_BYTES, 0, e)) ||
        (rc = sv_queue_init(&sv->results, SV_RESULTS_BYTES, 1, e)) ||
        (rc = sv_store_init(&sv->store, sv->db, sv->cfg.db_path, &sv->limits, sv->npeers, &sv->jobs,
                            &sv->results, e)))
        goto fail;
    sv->timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (sv->timer_fd < 0) {
        rc = err_set(e, ERR_IO, "timerfd: %s", strerror(errno));
        goto fail;
    }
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
    sv->host = enet_host_create(&addr, (size_t)sv->npeers, PROTO_CHANNELS, 0, 0);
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
    if (sv->ciphers & SEAL_NONE)
        sv_log_always(sv, "fightd-bench: unsealed sessions are offered to fight-bench's "
                          "comparison; this is never a real server");
    const char *note = db_notice(sv->db);
    if (note[0])
        sv_log_always(sv, "%s", note);
    /* From here the database is the storage thread's. */
    if ((rc = sv_store_start(&sv->store, e))) {
        enet_host_destroy(sv->host);
        sv->host = NULL;
        goto fail_enet;
    }
    sv_raise_priority(sv);
    sv->next_tick = sv_now() + 1.0 / SV_TICK_HZ;
    return ERR_OK;
fail_enet:
    enet_deinitialize();
fail:
    sv_free(sv);
    return rc;
}

void sv_shutdown(Sv *sv)
{
    if (!sv->host)
        return;
    /* The matches end unfinished and are stored; the storage thread answers
     * every job it holds, then stops; what it answered goes out. */
    sv->stopping = 1;
    sv_match_stop(&sv->matches);
    double give_up = sv_now() + 30.0;
    while (sv_job(sv, NULL, SV_JOB_STOP, NULL, 0, NULL, 0) != 0 && sv_now() < give_up) {
        sv_frame(sv, 5, NULL);
        sv_match_stop(&sv->matches); /* records that did not fit the queue yet */
    }
    while (sv->stopping != 2 && sv_now() < give_up)
        sv_frame(sv, 5, NULL);
    sv_results(sv);
    sv_store_join(&sv->store);
    sv_results(sv);
    for (int i = 0; i < sv->npeers; i++)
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
    sv_log_always(sv,
                  "stopped after %ld requests and %ld commits; %ld matches (%ld forfeits, %ld "
                  "unfinished); worst tick lateness %.0f us, %ld ticks a tick or more late; %ld "
                  "datagrams dropped unopened",
                  sv->requests, sv->store.commits, sv->matches.started, sv->matches.forfeits,
                  sv->matches.unfinished, sv->late_worst_s * 1e6, sv->late_ticks,
                  sv->unopened_total);
    sv_free(sv);
}
