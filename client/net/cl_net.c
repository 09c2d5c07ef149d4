/* cl_net: connecting to fightd and making requests (see cl_net.h). */
#define _POSIX_C_SOURCE 200809L
#include "cl_net.h"

#include <sodium.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef FIGHT_VERSION
#define FIGHT_VERSION "0"
#endif

int cl_parse_server(const char *server, char *host, size_t host_size, uint16_t *port, Err *e)
{
    const char *colon = strrchr(server, ':');
    size_t n = colon ? (size_t)(colon - server) : strlen(server);
    if (n == 0 || n >= host_size)
        return err_set(e, ERR_INVALID, "server \"%s\": the host is empty or too long", server);
    memcpy(host, server, n);
    host[n] = '\0';
    *port = 7777;
    if (colon) {
        char *end = NULL;
        long v = strtol(colon + 1, &end, 10);
        if (end == colon + 1 || *end != '\0' || v < 1 || v > 65535)
            return err_set(e, ERR_INVALID, "server \"%s\": the port must be 1 .. 65535", server);
        *port = (uint16_t)v;
    }
    return ERR_OK;
}

/* Milliseconds left until deadline (ENet time wraps; differences do not). */
static enet_uint32 cl_left(enet_uint32 deadline)
{
    enet_uint32 now = enet_time_get();
    return (int32_t)(deadline - now) > 0 ? deadline - now : 0;
}

/* One service of the host, waiting at most CL_SERVICE_SLICE_MS of the
 * deadline. enet_host_service sleeps on the socket for its whole timeout
 * without resending or checking its peer's timeouts, so a long wait on a
 * server that has gone quiet would notice nothing: short slices let ENet
 * resend and declare the peer lost on time. */
#define CL_SERVICE_SLICE_MS 20u
static int cl_service(ClNet *c, ENetEvent *ev, enet_uint32 deadline)
{
    enet_uint32 left = cl_left(deadline);
    return enet_host_service(c->host, ev, left < CL_SERVICE_SLICE_MS ? left : CL_SERVICE_SLICE_MS);
}

static double cl_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Forgets the connection without a goodbye (it is gone, or being replaced). */
static void cl_drop(ClNet *c)
{
    for (; c->inbox_count > 0; c->inbox_count--) {
        enet_packet_destroy(c->inbox[c->inbox_head]);
        c->inbox_head = (c->inbox_head + 1) % CL_INBOX_MAX;
    }
    c->inbox_head = 0;
    if (!c->host)
        return;
    enet_host_destroy(c->host);
    c->host = NULL;
    c->peer = NULL;
    c->connected = 0;
    enet_deinitialize();
}

/* Connects to c->server and says hello within timeout_ms; the pacing bucket
 * starts from what hello_ok announces. */
static int cl_open(ClNet *c, int timeout_ms, Err *e)
{
    char host[CL_SERVER_MAX + 1];
    uint16_t port;
    int rc = cl_parse_server(c->server, host, sizeof host, &port, e);
    if (rc)
        return rc;
    if (enet_initialize() != 0)
        return err_set(e, ERR_INTERNAL, "ENet failed to initialise");
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    if (enet_address_set_host(&addr, host) != 0) {
        enet_deinitialize();
        return err_set(e, ERR_NOTFOUND, "server \"%s\": unknown host", c->server);
    }
    addr.port = port;
    c->host = enet_host_create(NULL, 1, PROTO_CHANNELS, 0, 0);
    if (!c->host) {
        enet_deinitialize();
        return err_set(e, ERR_IO, "cannot create a UDP socket");
    }
    c->host->maximumPacketSize = PROTO_MAX_MESSAGE;
    c->peer = enet_host_connect(c->host, &addr, PROTO_CHANNELS, 0);
    if (!c->peer) {
        cl_drop(c);
        return err_set(e, ERR_IO, "cannot start a connection to %s", c->server);
    }
    enet_peer_timeout(c->peer, 0, CL_PEER_TIMEOUT_MS / 2, CL_PEER_TIMEOUT_MS);
    enet_uint32 deadline = enet_time_get() + (enet_uint32)timeout_ms;
    ENetEvent ev;
    while (!c->connected) {
        if (cl_left(deadline) == 0)
            break;
        int r = cl_service(c, &ev, deadline);
        if (r < 0)
            break;
        if (r > 0 && ev.type == ENET_EVENT_TYPE_CONNECT)
            c->connected = 1;
        else if (r > 0 && ev.type == ENET_EVENT_TYPE_DISCONNECT)
            break;
        else if (r > 0 && ev.type == ENET_EVENT_TYPE_RECEIVE)
            enet_packet_destroy(ev.packet);
    }
    if (!c->connected) {
        cl_drop(c);
        return err_set(e, ERR_IO, "no fightd answered at %s within %d ms", c->server, timeout_ms);
    }
    c->lost = 0;
    c->pace_rate = 0.0; /* the hello goes before any rate is known */
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_HELLO;
    req.u.hello.version = PROTO_VERSION;
    snprintf(req.u.hello.software, sizeof req.u.hello.software, "%s", c->software);
    snprintf(req.u.hello.software_version, sizeof req.u.hello.software_version, "%s",
             FIGHT_VERSION);
    if ((rc = cl_call(c, &req, PROTO_HELLO_OK, &reply, e))) {
        cl_drop(c);
        return rc;
    }
    c->server_hello = reply.u.hello_ok;
    /* Half the server's burst is ours to spend (the hello took one of it); the
     * other half absorbs requests that the network delivers bunched up. */
    c->pace_rate = CL_PACE_SHARE * (double)reply.u.hello_ok.rate;
    c->pace_burst = 0.5 * (double)reply.u.hello_ok.burst;
    if (c->pace_burst < 1.0)
        c->pace_burst = 1.0;
    c->tokens = c->pace_burst - 1.0;
    c->refill_at = cl_now();
    return ERR_OK;
}

int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e)
{
    memset(c, 0, sizeof *c);
    c->next_id = 1;
    c->timeout_ms = CL_REQUEST_TIMEOUT_MS;
    if (strlen(server) > CL_SERVER_MAX)
        return err_set(e, ERR_LIMIT, "server address is longer than %d bytes", CL_SERVER_MAX);
    snprintf(c->server, sizeof c->server, "%s", server);
    snprintf(c->software, sizeof c->software, "%s", software);
    if (sodium_init() < 0)
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    return cl_open(c, timeout_ms > 0 ? timeout_ms : CL_CONNECT_TIMEOUT_MS, e);
}

void cl_close(ClNet *c)
{
    cl_cred_wipe(&c->key);
    c->has_key = 0;
    if (!c->host)
        return;
    if (c->peer && c->connected) {
        /* Say goodbye briefly so the server frees the slot at once. */
        enet_peer_disconnect(c->peer, 0);
        ENetEvent ev;
        enet_uint32 deadline = enet_time_get() + 200;
        while (cl_left(deadline) > 0 && enet_host_service(c->host, &ev, cl_left(deadline)) > 0) {
            if (ev.type == ENET_EVENT_TYPE_RECEIVE)
                enet_packet_destroy(ev.packet);
            else if (ev.type == ENET_EVENT_TYPE_DISCONNECT)
                break;
        }
    }
    cl_drop(c);
}

int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e)
{
    if (!c->connected)
        return err_set(e, ERR_IO,
                       c->lost ? "the server at %s closed the connection or stopped answering"
                               : "not connected to %s",
                       c->server);
    ENetPacket *pk = enet_packet_create(
        bytes, len, channel == PROTO_CHANNEL_RELIABLE ? ENET_PACKET_FLAG_RELIABLE : 0);
    if (!pk)
        return err_set(e, ERR_NOMEM, "out of memory for a packet");
    if (enet_peer_send(c->peer, (enet_uint8)channel, pk) < 0) {
        enet_packet_destroy(pk);
        return err_set(e, ERR_IO, "cannot send to %s", c->server);
    }
    enet_host_flush(c->host);
    return ERR_OK;
}

/* Services the host until deadline, keeping what arrives in the inbox (a
 * lost connection is noted for the next send or receive). */
static void cl_wait(ClNet *c, enet_uint32 deadline)
{
    ENetEvent ev;
    while (c->connected && cl_left(deadline) > 0) {
        if (c->inbox_count == CL_INBOX_MAX) {
            struct timespec ts = {0, (long)CL_SERVICE_SLICE_MS * 1000000L};
            nanosleep(&ts, NULL); /* a caller that never reads: just wait */
            continue;
        }
        int r = cl_service(c, &ev, deadline);
        if (r < 0)
            return;
        if (r > 0 && ev.type == ENET_EVENT_TYPE_DISCONNECT) {
            c->connected = 0;
            c->lost = 1;
        } else if (r > 0 && ev.type == ENET_EVENT_TYPE_RECEIVE) {
            c->inbox[(c->inbox_head + c->inbox_count) % CL_INBOX_MAX] = ev.packet;
            c->inbox_count++;
        }
    }
}

/* Waits, when it must, until the bucket holds a request. */
static void cl_pace(ClNet *c)
{
    if (c->pace_rate <= 0.0)
        return;
    double now = cl_now();
    c->tokens += (now - c->refill_at) * c->pace_rate;
    if (c->tokens > c->pace_burst)
        c->tokens = c->pace_burst;
    c->refill_at = now;
    if (c->tokens < 1.0) {
        double wait = (1.0 - c->tokens) / c->pace_rate;
        enet_uint32 ms = (enet_uint32)(wait * 1000.0) + 1u;
        cl_wait(c, enet_time_get() + ms);
        c->paced_ms += (long)ms;
        c->tokens = 1.0;
        c->refill_at = cl_now();
    }
    c->tokens -= 1.0;
}

/* A random write id: 1 .. 2^63 - 1, so ids of separate processes never meet. */
static uint64_t cl_write_id(void)
{
    uint64_t v;
    randombytes_buf(&v, sizeof v);
    v &= INT64_MAX;
    return v ? v : 1;
}

int cl_send(ClNet *c, ProtoMsg *m, Err *e)
{
    m->request_id = m->type == PROTO_INPUT ? 0 : c->next_id++;
    if (proto_is_write(m->type) && m->write_id == 0)
        m->write_id = cl_write_id();
    size_t len;
    int rc = proto_encode(m, c->buf, sizeof c->buf, &len, e);
    if (rc)
        return err_prefix(e, "cannot encode %s", proto_type_name(m->type));
    if (m->type != PROTO_INPUT)
        cl_pace(c);
    return cl_send_raw(c, c->buf, len,
                       m->type == PROTO_INPUT ? PROTO_CHANNEL_TICK : PROTO_CHANNEL_RELIABLE, e);
}

/* Decodes a received packet into out and frees it. */
static int cl_take(ClNet *c, ENetPacket *pk, ProtoMsg *out, Err *e)
{
    Err de;
    int rc = proto_decode(pk->data, pk->dataLength, out, &de);
    enet_packet_destroy(pk);
    if (rc)
        return err_set(e, rc, "%s sent a malformed message: %s", c->server, de.msg);
    return ERR_OK;
}

int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e)
{
    if (c->inbox_count > 0) {
        ENetPacket *pk = c->inbox[c->inbox_head];
        c->inbox_head = (c->inbox_head + 1) % CL_INBOX_MAX;
        c->inbox_count--;
        return cl_take(c, pk, out, e);
    }
    if (!c->connected)
        return err_set(e, ERR_IO,
                       c->lost ? "the server at %s closed the connection or stopped answering"
                               : "not connected to %s",
                       c->server);
    enet_uint32 deadline = enet_time_get() + (enet_uint32)(timeout_ms > 0 ? timeout_ms : 0);
    ENetEvent ev;
    for (;;) {
        int r = cl_service(c, &ev, deadline);
        if (r < 0)
            return err_set(e, ERR_IO, "network error talking to %s", c->server);
        if (r == 0) {
            if (cl_left(deadline) == 0)
                return err_set(e, ERR_IO, "no reply from %s within %d ms", c->server, timeout_ms);
            continue;
        }
        if (ev.type == ENET_EVENT_TYPE_DISCONNECT) {
            c->connected = 0;
            c->lost = 1;
            return err_set(e, ERR_IO, "the server at %s closed the connection or stopped answering",
                           c->server);
        }
        if (ev.type != ENET_EVENT_TYPE_RECEIVE)
            continue;
        return cl_take(c, ev.packet, out, e);
    }
}

static int cl_call_once(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e)
{
    c->last_code = 0;
    int rc = cl_send(c, req, e);
    if (rc)
        return rc;
    enet_uint32 deadline = enet_time_get() + (enet_uint32)c->timeout_ms;
    for (;;) {
        enet_uint32 left = cl_left(deadline);
        if (left == 0)
            return err_set(e, ERR_IO, "no reply to %s from %s within %d ms",
                           proto_type_name(req->type), c->server, c->timeout_ms);
        if ((rc = cl_recv(c, reply, (int)left, e)))
            return rc;
        if (reply->request_id != req->request_id)
            continue; /* an answer to something earlier */
        if (reply->type == PROTO_ERROR) {
            c->last_code = reply->u.error.code;
            return err_set(e, proto_code_to_err(reply->u.error.code), "server: %s: %s",
                           proto_code_name(reply->u.error.code), reply->u.error.text);
        }
        if (reply->type != expect)
            return err_set(e, ERR_INVALID, "%s answered %s with %s, not %s", c->server,
                           proto_type_name(req->type), proto_type_name(reply->type),
                           proto_type_name(expect));
        return ERR_OK;
    }
}

/* Connects again and logs in with the same key, after a lost connection;
 * e says what failed, in a sentence about the lost server. */
static int cl_reconnect(ClNet *c, Err *e)
{
    cl_drop(c);
    int rc = cl_open(c, CL_RECONNECT_MS, NULL);
    if (rc)
        return err_set(e, ERR_IO,
                       "lost the server at %s (it closed the connection or stopped answering), "
                       "and it did not answer again within %d ms",
                       c->server, CL_RECONNECT_MS);
    int64_t player = 0;
    if (c->has_key && (rc = cl_login(c, &c->key, &player, e))) {
        cl_drop(c);
        err_prefix(e, "lost the server at %s, and connected again, but logging in again failed",
                   c->server);
        if (e)
            e->code = ERR_IO;
        return ERR_IO;
    }
    c->reconnects++;
    return ERR_OK;
}

int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e)
{
    int rc = cl_call_once(c, req, expect, reply, e);
    /* A lost connection gets one more try on a new one, for every request but
     * the ones that make a connection. A write repeats its write id, so the
     * server answers a write it already did as it did then. */
    if (rc != ERR_IO || !c->lost || req->type == PROTO_HELLO || req->type == PROTO_REGISTER ||
        req->type == PROTO_LOGIN)
        return rc;
    if (cl_reconnect(c, e)) {
        c->lost = 1;
        return ERR_IO;
    }
    return cl_call_once(c, req, expect, reply, e);
}

static int cl_auth_call(ClNet *c, int type, const ClKey *key, ProtoMsg *reply, Err *e)
{
    if (strlen(key->name) > PROTO_MAX_NAME)
        return err_set(e, ERR_LIMIT, "player name \"%s\" is longer than %d bytes", key->name,
                       PROTO_MAX_NAME);
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = (uint8_t)type;
    ProtoAuth *a = &req.u.auth;
    snprintf(a->name, sizeof a->name, "%s", key->name);
    if (type == PROTO_REGISTER)
        memcpy(a->public_key, key->public_key, PROTO_KEY_BYTES);
    uint8_t msg[PROTO_AUTH_MESSAGE_MAX];
    size_t len = proto_auth_message(type, c->server_hello.challenge, a->name,
                                    type == PROTO_REGISTER ? a->public_key : NULL, msg, sizeof msg);
    cl_cred_sign(key, msg, len, a->signature);
    int rc =
        cl_call(c, &req, type == PROTO_REGISTER ? PROTO_REGISTER_OK : PROTO_LOGIN_OK, reply, e);
    if (!rc && key != &c->key) {
        c->key = *key;
        c->has_key = 1;
    }
    if (!rc)
        c->player = (int64_t)reply->u.player.player_id;
    return rc;
}

int cl_register(ClNet *c, const ClKey *key, int64_t *player, int *created, Err *e)
{
    ProtoMsg reply;
    int rc = cl_auth_call(c, PROTO_REGISTER, key, &reply, e);
    if (rc)
        return rc;
    *player = (int64_t)reply.u.player.player_id;
    if (created)
        *created = reply.u.player.created;
    return ERR_OK;
}

int cl_login(ClNet *c, const ClKey *key, int64_t *player, Err *e)
{
    ProtoMsg reply;
    int rc = cl_auth_call(c, PROTO_LOGIN, key, &reply, e);
    if (!rc)
        *player = (int64_t)reply.u.player.player_id;
    return rc;
}

/* The refusal of a name that another key holds, saying what this machine has. */
static int cl_name_taken(ClNet *c, const char *name, int made, const char *path, Err *e)
{
    if (made)
        return err_prefix(e, "\"%s\" on %s (this machine holds no key for it)", name, c->server);
    return err_prefix(e,
                      "\"%s\" on %s (this machine's key for it, %s, is not the one registered "
                      "there)",
                      name, c->server, path);
}

int cl_account(ClNet *c, const char *name, int *registered, Err *e)
{
    if (registered)
        *registered = 0;
    ClKey key;
    char path[CL_CRED_PATH_MAX];
    int made = 0, created = 0;
    int64_t player = 0;
    int rc = cl_cred_create(name, &key, path, sizeof path, &made, e);
    if (rc)
        return rc;
    /* A key this machine had logs in; only a name the server does not know
     * is registered (so registering stays rare, as a server's limits on it
     * expect). A registration repeated with the same key succeeds, so one
     * whose answer was lost is repaired by this. */
    if (!made) {
        rc = cl_login(c, &key, &player, e);
        if (!rc || c->last_code != PROTO_E_NO_PLAYER) {
            cl_cred_wipe(&key);
            if (rc && c->last_code == PROTO_E_BAD_LOGIN)
                return cl_name_taken(c, name, 0, path, e);
            return rc ? err_prefix(e, "logging in as \"%s\" on %s", name, c->server) : ERR_OK;
        }
    }
    rc = cl_register(c, &key, &player, &created, e);
    cl_cred_wipe(&key);
    uint8_t code = c->last_code;
    if (rc && made && (code == PROTO_E_NAME_TAKEN || code == PROTO_E_INVALID))
        cl_cred_remove(path); /* made for a name the server refused: not ours */
    if (rc && code == PROTO_E_NAME_TAKEN)
        return cl_name_taken(c, name, made, path, e);
    if (rc)
        return err_prefix(e, "registering \"%s\" on %s", name, c->server);
    if (registered)
        *registered = created;
    return ERR_OK;
}

int cl_login_as(ClNet *c, const char *name, Err *e)
{
    ClKey key;
    char path[CL_CRED_PATH_MAX];
    int rc = cl_cred_load(name, &key, path, sizeof path, e);
    if (rc == ERR_NOTFOUND) {
        char dir[CL_CRED_PATH_MAX];
        if (cl_cred_dir(0, dir, sizeof dir, NULL))
            snprintf(dir, sizeof dir, "the key folder");
        return err_set(e, ERR_NOTFOUND, "no account \"%s\" on this machine (no key in %s)", name,
                       dir);
    }
    if (rc)
        return rc;
    int64_t player = 0;
    rc = cl_login(c, &key, &player, e);
    cl_cred_wipe(&key);
    if (rc && c->last_code == PROTO_E_NO_PLAYER)
        return err_set(e, ERR_NOTFOUND, "no account \"%s\" on %s (this machine has its key, %s)",
                       name, c->server, path);
    if (rc)
        return err_prefix(e, "logging in as \"%s\" on %s with %s", name, c->server, path);
    return ERR_OK;
}

int cl_attack_put(ClNet *c, int64_t id, int shared, const Attack *a, ProtoAttackSaved *out, Err *e)
{
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_ATTACK_SAVE;
    req.u.save.attack_id = (uint64_t)id;
    req.u.save.privacy = shared == CL_KEEP_PRIVACY ? PROTO_PRIVACY_KEEP
                         : shared                  ? PROTO_PRIVACY_SHARED
                                                   : PROTO_PRIVACY_PRIVATE;
    req.u.save.attack = *a;
    int rc = cl_call(c, &req, PROTO_ATTACK_SAVED, &reply, e);
    if (!rc && out)
        *out = reply.u.saved;
    return rc;
}

int cl_attack_save(ClNet *c, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e)
{
    ProtoAttackSaved saved;
    int rc = cl_attack_put(c, id, shared, a, &saved, e);
    if (rc)
        return rc;
    if (saved_id)
        *saved_id = (int64_t)saved.attack_id;
    if (stats)
        *stats = saved.stats;
    return ERR_OK;
}

static int cl_id_call(ClNet *c, int type, int64_t id, int expect, ProtoMsg *reply, Err *e)
{
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = (uint8_t)type;
    req.u.id.id = (uint64_t)id;
    return cl_call(c, &req, expect, reply, e);
}

int cl_attack_get(ClNet *c, int64_t id, ProtoAttackInfo *out, Err *e)
{
    ProtoMsg reply;
    int rc = cl_id_call(c, PROTO_ATTACK_GET, id, PROTO_ATTACK, &reply, e);
    if (!rc)
        *out = reply.u.attack;
    return rc;
}

int cl_attack_delete(ClNet *c, int64_t id, Err *e)
{
    ProtoMsg reply;
    return cl_id_call(c, PROTO_ATTACK_DELETE, id, PROTO_OK, &reply, e);
}

int cl_attack_list(ClNet *c, int which, int64_t after, int limit, ProtoAttackListOk *out, Err *e)
{
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_ATTACK_LIST;
    req.u.list.which = (uint8_t)which;
    req.u.list.after_id = (uint64_t)after;
    req.u.list.limit = (uint8_t)(limit > 0 && limit <= PROTO_LIST_MAX ? limit : PROTO_LIST_MAX);
    int rc = cl_call(c, &req, PROTO_ATTACK_LIST_OK, &reply, e);
    if (!rc)
        *out = reply.u.list_ok;
    return rc;
}

int cl_loadout_set(ClNet *c, const int64_t *ids, int n, Err *e)
{
    if (n < 0 || n > PROTO_LOADOUT_MAX)
        return err_set(e, ERR_LIMIT, "a loadout holds at most %d attacks, not %d",
                       PROTO_LOADOUT_MAX, n);
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_LOADOUT_SET;
    req.u.loadout.count = (uint8_t)n;
    for (int i = 0; i < n; i++)
        req.u.loadout.attack_id[i] = (uint64_t)ids[i];
    return cl_call(c, &req, PROTO_OK, &reply, e);
}

int cl_loadout_get(ClNet *c, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e)
{
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_LOADOUT_GET;
    int rc = cl_call(c, &req, PROTO_LOADOUT, &reply, e);
    *n = 0;
    if (rc)
        return rc;
    *n = reply.u.loadout.count;
    for (int i = 0; i < *n; i++)
        ids[i] = (int64_t)reply.u.loadout.attack_id[i];
    return ERR_OK;
}
