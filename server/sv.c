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

static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void sv_error(Sv *sv, SvPeer *p, uint8_t code, const char *fmt, ...)
{
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ERROR;
    sv->out.u.error.code = code;
    sv->out.u.error.request_type = sv->in.type;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sv->out.u.error.text, sizeof sv->out.u.error.text, fmt, ap);
    va_end(ap);
    sv_log(sv, p->addr, "%s #%u: %s: %s", proto_type_name(sv->in.type), sv->in.request_id,
           proto_code_name(code), sv->out.u.error.text);
    sv_reply(sv, p, 0);
}

/* The reply for a failed store call: the rule code, or storage for the file's
 * own trouble. read_side: ERR_INVALID from a read means a corrupt row. */
static void sv_db_error(Sv *sv, SvPeer *p, const Err *e, int read_side)
{
    uint8_t code = proto_code_from_err(e->code);
    if (read_side && e->code == ERR_INVALID)
        code = PROTO_E_STORAGE;
    sv_error(sv, p, code, "%s", e->msg);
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

static void sv_on_hello(Sv *sv, SvPeer *p)
{
    const ProtoHello *h = &sv->in.u.hello;
    if (p->hello) {
        sv_error(sv, p, PROTO_E_STATE, "hello was already done on this connection");
        return;
    }
    if (h->version != PROTO_VERSION) {
        sv_error(sv, p, PROTO_E_VERSION,
                 "client speaks protocol version %u, this server speaks %d: update %s", h->version,
                 PROTO_VERSION, h->version < PROTO_VERSION ? "the client" : "fightd");
        sv_commit(sv); /* the error must be queued before the disconnect */
        enet_peer_disconnect_later(p->peer, 0);
        return;
    }
    p->hello = 1;
    sv_log(sv, p->addr, "hello: %s %s", h->software, h->software_version);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_HELLO_OK;
    sv->out.u.hello.version = PROTO_VERSION;
    snprintf(sv->out.u.hello.software, sizeof sv->out.u.hello.software, "fightd");
    snprintf(sv->out.u.hello.software_version, sizeof sv->out.u.hello.software_version, "%s",
             FIGHT_VERSION);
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

static void sv_on_register(Sv *sv, SvPeer *p)
{
    const char *name = sv->in.u.login.name;
    if (p->player) {
        sv_error(sv, p, PROTO_E_STATE, "already logged in as \"%s\"", p->name);
        return;
    }
    if (p->registered >= SV_MAX_REGISTER) {
        sv_error(sv, p, PROTO_E_LIMIT, "a connection registers at most %d players",
                 SV_MAX_REGISTER);
        return;
    }
    if (!sv_check_player_name(sv, p, name))
        return;
    sv_begin_write(sv);
    memset(&sv->out, 0, sizeof sv->out);
    int64_t id = 0;
    Err e;
    int rc = db_player_create(sv->db, name, sv->out.u.player.token, &id, &e);
    if (rc == ERR_STATE) {
        sv_error(sv, p, PROTO_E_NAME_TAKEN, "%s", e.msg);
        return;
    }
    if (rc) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    p->registered++;
    p->player = id;
    snprintf(p->name, sizeof p->name, "%s", name);
    sv_log(sv, p->addr, "register #%u: \"%s\" is player %lld", sv->in.request_id, name,
           (long long)id);
    sv->out.type = PROTO_REGISTER_OK;
    sv->out.u.player.player_id = (uint64_t)id;
    sv_reply(sv, p, 1);
}

static void sv_on_login(Sv *sv, SvPeer *p)
{
    const ProtoLogin *l = &sv->in.u.login;
    if (p->player) {
        sv_error(sv, p, PROTO_E_STATE, "already logged in as \"%s\"", p->name);
        return;
    }
    int64_t id = 0;
    Err e;
    int rc = db_player_login(sv->db, l->name, l->token, &id, &e);
    if (rc == ERR_DENIED) {
        sv_error(sv, p, PROTO_E_BAD_LOGIN, "%s", e.msg);
        return;
    }
    if (rc) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    p->player = id;
    snprintf(p->name, sizeof p->name, "%s", l->name);
    sv_log(sv, p->addr, "login #%u: \"%s\" (player %lld)", sv->in.request_id, l->name,
           (long long)id);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_LOGIN_OK;
    sv->out.u.player.player_id = (uint64_t)id;
    sv_reply(sv, p, 0);
}

static void sv_on_save(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    const ProtoAttackSave *s = &sv->in.u.save;
    sv_begin_write(sv);
    int64_t id = (int64_t)s->attack_id;
    Err e;
    if (db_attack_put(sv->db, p->player, s->shared, &s->attack, &id, &e)) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    sv_log(sv, p->addr, "attack_save #%u: %s attack %lld \"%s\"", sv->in.request_id,
           s->attack_id ? "updated" : "created", (long long)id, s->attack.name);
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_ATTACK_SAVED;
    sv->out.u.saved.attack_id = (uint64_t)id;
    /* The stats are the server's own: computed from the poses just checked. */
    attack_stats(&sv->rig, &s->attack, NULL, &sv->out.u.saved.stats);
    sv_reply(sv, p, 0);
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
    attack_stats(&sv->rig, &a.attack, NULL, &info->stats);
    sv_log(sv, p->addr, "attack_get #%u: attack %lld", sv->in.request_id, (long long)id);
    sv_reply(sv, p, 0);
}

static void sv_on_list(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    const ProtoAttackList *l = &sv->in.u.list;
    memset(&sv->out, 0, sizeof sv->out);
    Err e;
    if (db_attack_list(sv->db, p->player, l->which, (int64_t)l->after_id, l->limit,
                       &sv->out.u.list_ok, &e)) {
        sv_db_error(sv, p, &e, 1);
        return;
    }
    sv->out.type = PROTO_ATTACK_LIST_OK;
    sv_log(sv, p->addr, "attack_list #%u: %s after %llu: %u attacks", sv->in.request_id,
           l->which == PROTO_LIST_MINE ? "mine" : "shared", (unsigned long long)l->after_id,
           sv->out.u.list_ok.count);
    sv_reply(sv, p, 0);
}

static void sv_ok(Sv *sv, SvPeer *p)
{
    memset(&sv->out, 0, sizeof sv->out);
    sv->out.type = PROTO_OK;
    sv_reply(sv, p, 0);
}

static void sv_on_delete(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    int64_t id = (int64_t)sv->in.u.id.id;
    sv_begin_write(sv);
    Err e;
    if (db_attack_delete(sv->db, p->player, id, &e)) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    sv_log(sv, p->addr, "attack_delete #%u: attack %lld", sv->in.request_id, (long long)id);
    sv_ok(sv, p);
}

static void sv_on_loadout_set(Sv *sv, SvPeer *p)
{
    if (!sv_need_login(sv, p))
        return;
    const ProtoLoadout *l = &sv->in.u.loadout;
    int64_t ids[PROTO_LOADOUT_MAX];
    for (int i = 0; i < l->count; i++)
        ids[i] = (int64_t)l->attack_id[i];
    sv_begin_write(sv);
    Err e;
    if (db_loadout_set(sv->db, p->player, ids, l->count, &e)) {
        sv_db_error(sv, p, &e, 0);
        return;
    }
    sv_log(sv, p->addr, "loadout_set #%u: %u attacks", sv->in.request_id, l->count);
    sv_ok(sv, p);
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
    if (channel != PROTO_CHANNEL_RELIABLE) {
        sv_error(sv, p, PROTO_E_STATE, "requests go on channel %d", PROTO_CHANNEL_RELIABLE);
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
    case PROTO_ATTACK_SAVE: sv_on_save(sv, p); break;
    case PROTO_ATTACK_GET: sv_on_get(sv, p); break;
    case PROTO_ATTACK_LIST: sv_on_list(sv, p); break;
    case PROTO_ATTACK_DELETE: sv_on_delete(sv, p); break;
    case PROTO_LOADOUT_SET: sv_on_loadout_set(sv, p); break;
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
    sv->pending_bytes = mem_alloc((size_t)SV_BATCH_MAX * PROTO_MAX_MESSAGE);
    if (!sv->pending_bytes)
        return err_set(e, ERR_NOMEM, "out of memory");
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
    sv_log(sv, NULL, "stopped after %ld requests and %ld commits", sv->requests, sv->commits);
}
