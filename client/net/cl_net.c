/* cl_net: connecting to fightd and making requests (see cl_net.h). */
#define _POSIX_C_SOURCE 200809L
#include "cl_net.h"

#include "cl_cred.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* How long one enet_host_service may wait: ENet retransmits only between
 * calls, and one long wait would leave a lost connect or request unsent
 * again until it ends (a flooded server drops datagrams). */
#define CL_SLICE_MS 50u

static enet_uint32 cl_slice(enet_uint32 deadline)
{
    enet_uint32 left = cl_left(deadline);
    return left < CL_SLICE_MS ? left : CL_SLICE_MS;
}

int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e)
{
    memset(c, 0, sizeof *c);
    c->next_id = 1;
    c->timeout_ms = CL_REQUEST_TIMEOUT_MS;
    if (strlen(server) > CL_SERVER_MAX)
        return err_set(e, ERR_LIMIT, "server address is longer than %d bytes", CL_SERVER_MAX);
    snprintf(c->server, sizeof c->server, "%s", server);
    char host[CL_SERVER_MAX + 1];
    uint16_t port;
    int rc = cl_parse_server(server, host, sizeof host, &port, e);
    if (rc)
        return rc;
    if (enet_initialize() != 0)
        return err_set(e, ERR_INTERNAL, "ENet failed to initialise");
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    if (enet_address_set_host(&addr, host) != 0) {
        enet_deinitialize();
        return err_set(e, ERR_NOTFOUND, "server \"%s\": unknown host", server);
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
        cl_close(c);
        return err_set(e, ERR_IO, "cannot start a connection to %s", server);
    }
    enet_peer_timeout(c->peer, 0, CL_PEER_TIMEOUT_MS / 3, CL_PEER_TIMEOUT_MS);
    enet_uint32 deadline =
        enet_time_get() + (enet_uint32)(timeout_ms > 0 ? timeout_ms : CL_CONNECT_TIMEOUT_MS);
    ENetEvent ev;
    while (!c->connected) {
        enet_uint32 left = cl_left(deadline);
        if (left == 0)
            break;
        int r = enet_host_service(c->host, &ev, left < CL_SLICE_MS ? left : CL_SLICE_MS);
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
        cl_close(c);
        return err_set(e, ERR_IO, "no fightd answered at %s within %d ms", server,
                       timeout_ms > 0 ? timeout_ms : CL_CONNECT_TIMEOUT_MS);
    }
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_HELLO;
    req.u.hello.version = PROTO_VERSION;
    snprintf(req.u.hello.software, sizeof req.u.hello.software, "%s", software);
    snprintf(req.u.hello.software_version, sizeof req.u.hello.software_version, "%s",
             FIGHT_VERSION);
    if ((rc = cl_call(c, &req, PROTO_HELLO_OK, &reply, e))) {
        cl_close(c);
        return rc;
    }
    c->server_hello = reply.u.hello;
    return ERR_OK;
}

void cl_close(ClNet *c)
{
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
    enet_host_destroy(c->host);
    c->host = NULL;
    c->peer = NULL;
    c->connected = 0;
    enet_deinitialize();
}

int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e)
{
    if (!c->connected)
        return err_set(e, ERR_IO, "not connected to %s", c->server);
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

int cl_send(ClNet *c, ProtoMsg *m, Err *e)
{
    m->request_id = m->type == PROTO_INPUT ? 0 : c->next_id++;
    size_t len;
    int rc = proto_encode(m, c->buf, sizeof c->buf, &len, e);
    if (rc)
        return err_prefix(e, "cannot encode %s", proto_type_name(m->type));
    return cl_send_raw(c, c->buf, len,
                       m->type == PROTO_INPUT ? PROTO_CHANNEL_TICK : PROTO_CHANNEL_RELIABLE, e);
}

int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e)
{
    if (!c->connected)
        return err_set(e, ERR_IO, "not connected to %s", c->server);
    enet_uint32 deadline = enet_time_get() + (enet_uint32)(timeout_ms > 0 ? timeout_ms : 0);
    ENetEvent ev;
    for (;;) {
        int r = enet_host_service(c->host, &ev, cl_slice(deadline));
        if (r < 0)
            return err_set(e, ERR_IO, "network error talking to %s", c->server);
        if (r == 0) {
            if (cl_left(deadline) == 0)
                return err_set(e, ERR_IO, "no reply from %s within %d ms", c->server, timeout_ms);
            continue;
        }
        if (ev.type == ENET_EVENT_TYPE_DISCONNECT) {
            c->connected = 0;
            return err_set(e, ERR_IO, "the server at %s closed the connection or stopped answering",
                           c->server);
        }
        if (ev.type != ENET_EVENT_TYPE_RECEIVE)
            continue;
        Err de;
        int rc = proto_decode(ev.packet->data, ev.packet->dataLength, out, &de);
        enet_packet_destroy(ev.packet);
        if (rc)
            return err_set(e, rc, "%s sent a malformed message: %s", c->server, de.msg);
        return ERR_OK;
    }
}

int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e)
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

static int cl_player_call(ClNet *c, int type, const char *name, const uint8_t *token,
                          ProtoMsg *reply, Err *e)
{
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = (uint8_t)type;
    if (strlen(name) > PROTO_MAX_NAME)
        return err_set(e, ERR_LIMIT, "player name \"%s\" is longer than %d bytes", name,
                       PROTO_MAX_NAME);
    snprintf(req.u.login.name, sizeof req.u.login.name, "%s", name);
    if (token)
        memcpy(req.u.login.token, token, PROTO_TOKEN_BYTES);
    return cl_call(c, &req, type == PROTO_REGISTER ? PROTO_REGISTER_OK : PROTO_LOGIN_OK, reply, e);
}

int cl_register(ClNet *c, const char *name, uint8_t token[PROTO_TOKEN_BYTES], int64_t *player,
                Err *e)
{
    ProtoMsg reply;
    int rc = cl_player_call(c, PROTO_REGISTER, name, NULL, &reply, e);
    if (rc)
        return rc;
    memcpy(token, reply.u.player.token, PROTO_TOKEN_BYTES);
    *player = (int64_t)reply.u.player.player_id;
    return ERR_OK;
}

int cl_login(ClNet *c, const char *name, const uint8_t token[PROTO_TOKEN_BYTES], int64_t *player,
             Err *e)
{
    ProtoMsg reply;
    int rc = cl_player_call(c, PROTO_LOGIN, name, token, &reply, e);
    if (!rc)
        *player = (int64_t)reply.u.player.player_id;
    return rc;
}

int cl_account(ClNet *c, const char *name, int *registered, Err *e)
{
    uint8_t token[PROTO_TOKEN_BYTES];
    int64_t player = 0;
    char path[CL_CRED_PATH_MAX];
    if (registered)
        *registered = 0;
    int rc = cl_cred_load(c->server, name, token, path, sizeof path, e);
    if (rc == ERR_OK) {
        if ((rc = cl_login(c, name, token, &player, e)))
            err_prefix(e, "logging in as \"%s\" with the token in %s", name, path);
        return rc;
    }
    if (rc != ERR_NOTFOUND)
        return rc;
    if ((rc = cl_register(c, name, token, &player, e)))
        return err_prefix(e, "registering \"%s\"", name);
    if ((rc = cl_cred_save(c->server, name, token, player, path, sizeof path, e)))
        return err_prefix(e, "registered \"%s\" but could not keep its token", name);
    if (registered)
        *registered = 1;
    return ERR_OK;
}

int cl_attack_save(ClNet *c, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e)
{
    ProtoMsg req, reply;
    memset(&req, 0, sizeof req);
    req.type = PROTO_ATTACK_SAVE;
    req.u.save.attack_id = (uint64_t)id;
    req.u.save.shared = shared ? 1 : 0;
    req.u.save.attack = *a;
    int rc = cl_call(c, &req, PROTO_ATTACK_SAVED, &reply, e);
    if (rc)
        return rc;
    if (saved_id)
        *saved_id = (int64_t)reply.u.saved.attack_id;
    if (stats)
        *stats = reply.u.saved.stats;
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
