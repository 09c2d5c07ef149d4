/* cl_net: connecting to fightd, the non-blocking core (the poll, request
 * handles, the pacing outbox, the inbox) and the blocking calls built on it
 * (see cl_net.h). */
#define _POSIX_C_SOURCE 200809L
#include "net/cl_net.h"

#include "base/text.h"
#include "io/rig_file.h"

#include <sodium.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef FIGHT_VERSION
#define FIGHT_VERSION "0"
#endif

/* enet_host_service sleeps on the socket for its whole timeout without
 * resending or checking its peer's timeouts, so a long wait on a server that
 * has gone quiet would notice nothing: waits are cut into slices of this. */
#define CL_SERVICE_SLICE_MS 20u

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
double cl_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The built-in rig (loaded on first use): the match setups' and the attack
 * checks'. NULL with e set when it does not load. */
static const Rig *cl_rig(ClNet *c, Err *e)
{
    if (!c->rig_loaded) {
        if (rig_load_builtin(&c->rig, e))
            return NULL;
        c->rig_loaded = 1;
    }
    return &c->rig;
}

static enet_uint32 cl_left(enet_uint32 deadline)
{
    enet_uint32 now = enet_time_get();
    return (int32_t)(deadline - now) > 0 ? deadline - now : 0;
}

static int cl_lost_error(const ClNet *c, Err *e)
{
    return err_set(e, ERR_IO,
                   c->lost ? "the server at %s closed the connection or stopped answering"
                           : "not connected to %s",
                   c->server);
}

/* ---- requests in flight ---- */

static ClPendingReq *cl_find(ClNet *c, uint32_t id)
{
    for (int i = 0; i < CL_PENDING_MAX; i++)
        if (c->pending[i].state != CL_REQ_FREE && c->pending[i].id == id)
            return &c->pending[i];
    return NULL;
}

static void cl_free_req(ClNet *c, ClPendingReq *q)
{
    if (q->packet)
        enet_packet_destroy(q->packet);
    memset(q, 0, sizeof *q);
    c->pending_count--;
}

int cl_in_flight(const ClNet *c)
{
    return c->pending_count;
}

/* ---- sending ---- */

/* pk sealed for channel, as a new packet with its flags (pk is freed);
 * NULL when out of memory. */
static ENetPacket *cl_seal(ClNet *c, ENetPacket *pk, int channel)
{
    ENetPacket *sealed = enet_packet_create(NULL, pk->dataLength + SEAL_OVERHEAD, pk->flags);
    if (sealed &&
        !seal_wrap(&c->seal, channel, pk->data, pk->dataLength, sealed->data, sealed->dataLength)) {
        enet_packet_destroy(sealed);
        sealed = NULL;
    }
    enet_packet_destroy(pk);
    return sealed;
}

/* Hands a packet to ENet, or to the delay line while impaired (a
 * tick-channel one may be dropped there), sealed once the session is: every
 * message goes out through here, in the order its channel's counter counts.
 * Takes the packet either way. */
static int cl_transmit(ClNet *c, ENetPacket *pk, int channel, Err *e)
{
    if (seal_on(&c->seal) && !(pk = cl_seal(c, pk, channel)))
        return err_set(e, ERR_NOMEM, "out of memory for a sealed packet to %s", c->server);
    if (cl_impair_active(&c->impair)) {
        double due;
        if (!cl_impair_decide(&c->impair, &c->impair_rng, &c->line_out, channel, cl_now_s(),
                              &due)) {
            enet_packet_destroy(pk);
            return ERR_OK; /* lost on purpose, as a datagram would be */
        }
        if (cl_line_hold(&c->line_out, pk, channel, due) == 0)
            return ERR_OK;
    }
    if (enet_peer_send(c->peer, (enet_uint8)channel, pk) < 0) {
        enet_packet_destroy(pk);
        return err_set(e, ERR_IO, "cannot send to %s", c->server);
    }
    return ERR_OK;
}

int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e)
{
    if (!c->connected)
        return cl_lost_error(c, e);
    ENetPacket *pk = enet_packet_create(
        bytes, len, channel == PROTO_CHANNEL_RELIABLE ? ENET_PACKET_FLAG_RELIABLE : 0);
    if (!pk)
        return err_set(e, ERR_NOMEM, "out of memory for a packet");
    int rc = cl_transmit(c, pk, channel, e);
    if (!rc)
        enet_host_flush(c->host);
    return rc;
}

/* One request's worth of the pacing bucket, if it holds one now. */
static int cl_take_token(ClNet *c)
{
    if (c->pace_rate <= 0.0)
        return 1; /* the hello goes before any rate is known */
    double now = cl_now_s();
    c->tokens += (now - c->refill_at) * c->pace_rate;
    if (c->tokens > c->pace_burst)
        c->tokens = c->pace_burst;
    c->refill_at = now;
    if (c->tokens < 1.0)
        return 0;
    c->tokens -= 1.0;
    return 1;
}

static int cl_is_auth(int type)
{
    return type == PROTO_REGISTER || type == PROTO_LOGIN;
}

/* Whether a register or login that armed the seal awaits its answer: the
 * server seals from that answer on, so a clear request sent behind it could
 * reach the server after the switch, and be dropped there. */
static int cl_auth_awaited(const ClNet *c)
{
    if (c->seal.state != SEAL_ARMED)
        return 0;
    for (int i = 0; i < CL_PENDING_MAX; i++)
        if (cl_is_auth(c->pending[i].type) && c->pending[i].state == CL_REQ_SENT)
            return 1;
    return 0;
}

/* Sends the outbox's requests, oldest first, while the bucket allows; while
 * a login is answered, only itself. */
static void cl_drain_outbox(ClNet *c)
{
    while (c->connected) {
        ClPendingReq *first = NULL;
        for (int i = 0; i < CL_PENDING_MAX; i++) {
            ClPendingReq *q = &c->pending[i];
            if (q->state == CL_REQ_QUEUED && (!first || (int32_t)(q->id - first->id) < 0))
                first = q;
        }
        if (!first || (!cl_is_auth(first->type) && cl_auth_awaited(c)) || !cl_take_token(c))
            return;
        enet_uint32 now = enet_time_get();
        c->paced_ms += (long)(now - first->since);
        ENetPacket *pk = first->packet;
        first->packet = NULL;
        first->state = CL_REQ_SENT;
        first->since = now;
        first->deadline = now + (enet_uint32)first->timeout_ms;
        if (cl_transmit(c, pk, PROTO_CHANNEL_RELIABLE, NULL)) {
            first->state = CL_REQ_FAILED;
            first->lost = 1;
        }
    }
}

/* A random write id: 1 .. 2^63 - 1, so ids of separate processes never meet. */
static uint64_t cl_write_id(void)
{
    uint64_t v;
    randombytes_buf(&v, sizeof v);
    v &= INT64_MAX;
    return v ? v : 1;
}

/* Gives m its request id (and a write its write id) and encodes it into
 * c->buf; *len its size. */
static int cl_encode_request(ClNet *c, ProtoMsg *m, size_t *len, Err *e)
{
    m->request_id = m->type == PROTO_INPUT ? 0 : c->next_id++;
    if (c->next_id == 0)
        c->next_id = 1;
    if (proto_is_write(m->type) && m->write_id == 0)
        m->write_id = cl_write_id();
    int rc = proto_encode(m, c->buf, sizeof c->buf, len, e);
    return rc ? err_prefix(e, "cannot encode %s", proto_type_name(m->type)) : ERR_OK;
}

uint32_t cl_request(ClNet *c, ProtoMsg *req, Err *e)
{
    if (!c->connected) {
        cl_lost_error(c, e);
        return 0;
    }
    ClPendingReq *q = NULL;
    for (int i = 0; i < CL_PENDING_MAX && !q; i++)
        if (c->pending[i].state == CL_REQ_FREE)
            q = &c->pending[i];
    if (!q) {
        err_set(e, ERR_LIMIT, "%d requests to %s await their replies already", CL_PENDING_MAX,
                c->server);
        return 0;
    }
    size_t len;
    if (cl_encode_request(c, req, &len, e))
        return 0;
    ENetPacket *pk = enet_packet_create(c->buf, len, ENET_PACKET_FLAG_RELIABLE);
    if (!pk) {
        err_set(e, ERR_NOMEM, "out of memory for a packet");
        return 0;
    }
    q->id = req->request_id;
    q->type = req->type;
    cl_check_ask(req, &q->ask);
    q->state = CL_REQ_QUEUED;
    q->since = enet_time_get();
    q->timeout_ms = c->timeout_ms;
    q->packet = pk;
    c->pending_count++;
    cl_drain_outbox(c);
    enet_host_flush(c->host);
    return q->id;
}

void cl_forget(ClNet *c, uint32_t id)
{
    ClPendingReq *q = cl_find(c, id);
    if (!q)
        return;
    if (q->state == CL_REQ_SENT) {
        q->state = CL_REQ_DROPPED; /* kept until its reply or its deadline */
        return;
    }
    cl_free_req(c, q);
}

/* ---- receiving ---- */

static void cl_inbox_put(ClNet *c, ENetPacket *pk)
{
    if (c->inbox_count == CL_INBOX_MAX) {
        enet_packet_destroy(c->inbox[c->inbox_head]);
        c->inbox_head = (c->inbox_head + 1) % CL_INBOX_MAX;
        c->inbox_count--;
        c->inbox_dropped++;
    }
    c->inbox[(c->inbox_head + c->inbox_count) % CL_INBOX_MAX] = pk;
    c->inbox_count++;
}

static int cl_is_push(int type)
{
    return type == PROTO_MATCH_START || type == PROTO_SNAPSHOT || type == PROTO_MATCH_END;
}

/* Files one message that arrived: a reply to its request, a match message
 * to the session, anything else to the inbox. Takes the packet. */
static void cl_deliver(ClNet *c, ENetPacket *pk, double now)
{
    ProtoMsg *m = &c->scratch;
    m->type = 0;
    m->request_id = 0;
    if (proto_decode_header(pk->data, pk->dataLength, m, NULL) == 0 && m->request_id != 0) {
        ClPendingReq *q = cl_find(c, m->request_id);
        if (q && q->state == CL_REQ_DROPPED) {
            enet_packet_destroy(pk);
            cl_free_req(c, q);
            return;
        }
        if (q && q->state == CL_REQ_SENT) {
            if (q->id == c->match.request_id &&
                proto_decode(pk->data, pk->dataLength, m, NULL) == 0)
                clm_reply(&c->match, m);
            q->state = CL_REQ_DONE;
            q->packet = pk;
            return;
        }
    }
    if (m->request_id == 0 && (cl_is_push(m->type) || m->type == PROTO_ERROR)) {
        if (proto_decode(pk->data, pk->dataLength, m, NULL) == 0) {
            if (cl_is_push(m->type) || m->u.error.request_type == PROTO_INPUT) {
                const Rig *rig = m->type == PROTO_MATCH_START ? cl_rig(c, NULL) : NULL;
                clm_file(&c->match, m, rig, now);
                enet_packet_destroy(pk);
                return;
            }
            snprintf(c->notice, sizeof c->notice, "%s", m->u.error.text);
            cl_check_text(c->notice, sizeof c->notice);
        }
    }
    cl_inbox_put(c, pk);
}

/* A received datagram: straight to cl_deliver, or into the delay line. */
static void cl_arrived(ClNet *c, ENetPacket *pk, int channel)
{
    double now = cl_now_s();
    if (cl_impair_active(&c->impair)) {
        double due;
        if (!cl_impair_decide(&c->impair, &c->impair_rng, &c->line_in, channel, now, &due)) {
            enet_packet_destroy(pk);
            return;
        }
        if (due > now && cl_line_hold(&c->line_in, pk, channel, due) == 0)
            return;
    }
    cl_deliver(c, pk, now);
}

/* Releases what the delay lines hold that is due; returns the messages filed. */
static int cl_release(ClNet *c)
{
    int filed = 0, channel;
    double now = cl_now_s();
    ENetPacket *pk;
    while ((pk = cl_line_take(&c->line_out, now, &channel))) {
        if (!c->connected || enet_peer_send(c->peer, (enet_uint8)channel, pk) < 0)
            enet_packet_destroy(pk);
    }
    while ((pk = cl_line_take(&c->line_in, now, &channel))) {
        cl_deliver(c, pk, now);
        filed++;
    }
    return filed;
}

/* Requests past their deadline, or whose connection is gone, fail. */
static void cl_expire(ClNet *c)
{
    enet_uint32 now = enet_time_get();
    for (int i = 0; i < CL_PENDING_MAX; i++) {
        ClPendingReq *q = &c->pending[i];
        int sent = q->state == CL_REQ_SENT || q->state == CL_REQ_DROPPED;
        if (!c->connected && (sent || q->state == CL_REQ_QUEUED)) {
            if (q->state == CL_REQ_DROPPED) {
                cl_free_req(c, q);
                continue;
            }
            if (q->packet)
                enet_packet_destroy(q->packet);
            q->packet = NULL;
            q->state = CL_REQ_FAILED;
            q->lost = 1;
        } else if (sent && (int32_t)(now - q->deadline) >= 0) {
            if (q->state == CL_REQ_DROPPED) {
                cl_free_req(c, q);
                continue;
            }
            q->state = CL_REQ_FAILED;
            q->lost = 0;
        }
    }
}

static int cl_event(ClNet *c, const ENetEvent *ev)
{
    if (ev->type == ENET_EVENT_TYPE_DISCONNECT) {
        c->connected = 0;
        c->lost = 1;
        return 0;
    }
    if (ev->type != ENET_EVENT_TYPE_RECEIVE)
        return 0;
    /* Opened before anything reads it; what does not open is not the
     * server's (or was taken already), and is dropped unread. */
    size_t len = 0;
    if (seal_open(&c->seal, ev->channelID, ev->packet->data, ev->packet->dataLength, &len) !=
        SEAL_OK) {
        c->unopened++;
        enet_packet_destroy(ev->packet);
        return 0;
    }
    ev->packet->dataLength = len;
    cl_arrived(c, ev->packet, ev->channelID);
    return 1;
}

int cl_poll(ClNet *c, int timeout_ms, Err *e)
{
    if (!c->host)
        return cl_lost_error(c, e);
    enet_uint32 deadline = enet_time_get() + (enet_uint32)(timeout_ms > 0 ? timeout_ms : 0);
    int filed = 0;
    for (;;) {
        filed += cl_release(c);
        cl_drain_outbox(c);
        if (!c->connected)
            break;
        enet_uint32 wait = filed ? 0u : cl_left(deadline);
        if (wait > CL_SERVICE_SLICE_MS)
            wait = CL_SERVICE_SLICE_MS;
        double held = cl_line_next_due(&c->line_in);
        double out = cl_line_next_due(&c->line_out);
        if (out < held)
            held = out;
        if (held < 1e299) {
            double ms = (held - cl_now_s()) * 1000.0;
            if (ms < (double)wait)
                wait = ms > 0.0 ? (enet_uint32)ms : 0u;
        }
        ENetEvent ev;
        int r = enet_host_service(c->host, &ev, wait);
        while (r > 0) {
            filed += cl_event(c, &ev);
            r = c->host ? enet_host_check_events(c->host, &ev) : 0;
        }
        if (r < 0) {
            c->connected = 0;
            c->lost = 1;
        }
        cl_expire(c);
        if (filed || !c->connected || cl_left(deadline) == 0)
            break;
    }
    cl_expire(c);
    clm_expire(&c->match, cl_now_s());
    if (c->connected)
        enet_host_flush(c->host);
    else
        return cl_lost_error(c, e);
    return filed;
}

/* Decodes a received packet into out and frees it. */
static int cl_decode(ClNet *c, ENetPacket *pk, ProtoMsg *out, Err *e)
{
    Err de;
    int rc = proto_decode(pk->data, pk->dataLength, out, &de);
    enet_packet_destroy(pk);
    if (rc)
        return err_set(e, rc, "%s sent a malformed message: %s", c->server, de.msg);
    return ERR_OK;
}

int cl_reply(ClNet *c, uint32_t id, int expect, ProtoMsg *reply, Err *e)
{
    ClPendingReq *q = cl_find(c, id);
    if (!q || q->state == CL_REQ_DROPPED)
        return err_set(e, ERR_NOTFOUND, "no request %u awaits a reply", id);
    if (q->state == CL_REQ_QUEUED || q->state == CL_REQ_SENT)
        return CL_PENDING;
    int type = q->type;
    ClAsk ask = q->ask;
    c->last_code = 0;
    if (q->state == CL_REQ_FAILED) {
        int lost = q->lost;
        cl_free_req(c, q);
        if (lost)
            return cl_lost_error(c, e);
        return err_set(e, ERR_IO, "no reply to %s from %s within %d ms", proto_type_name(type),
                       c->server, c->timeout_ms);
    }
    ENetPacket *pk = q->packet;
    q->packet = NULL;
    cl_free_req(c, q);
    ProtoMsg *m = reply ? reply : &c->scratch;
    int rc = cl_decode(c, pk, m, e);
    if (rc)
        return rc;
    if (m->type == PROTO_ERROR) {
        c->last_code = m->u.error.code;
        char text[ERR_MSG_MAX / 2]; /* room for the rest of the line */
        text_escape_shown(m->u.error.text, strlen(m->u.error.text), text, sizeof text);
        return err_set(e, proto_code_to_err(m->u.error.code), "server: %s: %s",
                       proto_code_name(m->u.error.code), text);
    }
    if (m->type != expect)
        return err_set(e, ERR_INVALID, "%s answered %s with %s, not %s", c->server,
                       proto_type_name(type), proto_type_name(m->type), proto_type_name(expect));
    const Rig *rig = NULL;
    if (m->type == PROTO_ATTACK && !(rig = cl_rig(c, e)))
        return ERR_INTERNAL;
    return cl_check_reply(&ask, m, rig, c->server, e);
}

double cl_ping_ms(const ClNet *c)
{
    return c->peer && c->connected ? (double)c->peer->roundTripTime : 0.0;
}

void cl_impair(ClNet *c, const ClImpair *impair)
{
    if (impair) {
        c->impair = *impair;
        c->impair_rng = impair->seed ? impair->seed : 0x9E3779B97F4A7C15ull;
    } else {
        memset(&c->impair, 0, sizeof c->impair);
    }
}

/* ---- the connection ---- */

/* Forgets the connection without a goodbye (it is gone, or being replaced):
 * its requests, its inbox, what the delay lines hold, its session. */
static void cl_drop(ClNet *c)
{
    for (; c->inbox_count > 0; c->inbox_count--) {
        enet_packet_destroy(c->inbox[c->inbox_head]);
        c->inbox_head = (c->inbox_head + 1) % CL_INBOX_MAX;
    }
    c->inbox_head = 0;
    for (int i = 0; i < CL_PENDING_MAX; i++)
        if (c->pending[i].state != CL_REQ_FREE)
            cl_free_req(c, &c->pending[i]);
    cl_line_clear(&c->line_out);
    cl_line_clear(&c->line_in);
    seal_wipe(&c->seal);
    seal_kx_wipe(&c->kx);
    if (!c->host)
        return;
    enet_host_destroy(c->host);
    c->host = NULL;
    c->peer = NULL;
    c->connected = 0;
    enet_deinitialize();
}

/* Connects to c->server (from c->source) and says hello within timeout_ms;
 * the pacing bucket starts from what hello_ok announces. */
static int cl_open(ClNet *c, int timeout_ms, Err *e)
{
    char host[CL_SERVER_MAX + 1];
    uint16_t port;
    int rc = cl_parse_server(c->server, host, sizeof host, &port, e);
    if (rc)
        return rc;
    if (enet_initialize() != 0)
        return err_set(e, ERR_INTERNAL, "ENet failed to initialise");
    ENetAddress addr, local;
    memset(&addr, 0, sizeof addr);
    memset(&local, 0, sizeof local);
    if (enet_address_set_host(&addr, host) != 0) {
        enet_deinitialize();
        return err_set(e, ERR_NOTFOUND, "server \"%s\": unknown host", c->server);
    }
    addr.port = port;
    if (c->source[0] && enet_address_set_host_ip(&local, c->source) != 0) {
        enet_deinitialize();
        return err_set(e, ERR_INVALID, "source address \"%s\" is not an IPv4 address", c->source);
    }
    c->host = enet_host_create(c->source[0] ? &local : NULL, 1, PROTO_CHANNELS, 0, 0);
    if (!c->host) {
        enet_deinitialize();
        if (c->source[0])
            return err_set(e, ERR_IO, "cannot send from %s (not an address of this machine?)",
                           c->source);
        return err_set(e, ERR_IO, "cannot create a UDP socket");
    }
    c->host->maximumPacketSize = PROTO_MAX_MESSAGE + SEAL_OVERHEAD;
    c->peer = enet_host_connect(c->host, &addr, PROTO_CHANNELS, 0);
    if (!c->peer) {
        cl_drop(c);
        return err_set(e, ERR_IO, "cannot start a connection to %s", c->server);
    }
    enet_peer_timeout(c->peer, 0, CL_PEER_TIMEOUT_MS / 2, CL_PEER_TIMEOUT_MS);
    enet_uint32 deadline = enet_time_get() + (enet_uint32)timeout_ms;
    ENetEvent ev;
    while (!c->connected) {
        enet_uint32 left = cl_left(deadline);
        if (left == 0)
            break;
        int r = enet_host_service(c->host, &ev,
                                  left < CL_SERVICE_SLICE_MS ? left : CL_SERVICE_SLICE_MS);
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
    /* Snapshots and inputs are unreliable: ENet's throttle must never drop
     * them for a round trip that varies (deceleration 0). */
    enet_peer_throttle_configure(c->peer, ENET_PEER_PACKET_THROTTLE_INTERVAL,
                                 ENET_PEER_PACKET_THROTTLE_ACCELERATION, 0);
    c->lost = 0;
    c->pace_rate = 0.0;
    memset(&c->match, 0, sizeof c->match);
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
    c->refill_at = cl_now_s();
    return ERR_OK;
}

int cl_connect_from(ClNet *c, const char *server, const char *source, const char *software,
                    int timeout_ms, Err *e)
{
    memset(c, 0, sizeof *c);
    c->next_id = 1;
    c->timeout_ms = CL_REQUEST_TIMEOUT_MS;
    if (strlen(server) > CL_SERVER_MAX)
        return err_set(e, ERR_LIMIT, "server address is longer than %d bytes", CL_SERVER_MAX);
    if (source && strlen(source) > CL_SOURCE_MAX)
        return err_set(e, ERR_LIMIT, "source address is longer than %d bytes", CL_SOURCE_MAX);
    snprintf(c->server, sizeof c->server, "%s", server);
    snprintf(c->source, sizeof c->source, "%s", source ? source : "");
    snprintf(c->software, sizeof c->software, "%s", software);
    if (sodium_init() < 0)
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    return cl_open(c, timeout_ms > 0 ? timeout_ms : CL_CONNECT_TIMEOUT_MS, e);
}

int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e)
{
    return cl_connect_from(c, server, NULL, software, timeout_ms, e);
}

void cl_close(ClNet *c)
{
    cl_cred_wipe(&c->key);
    c->has_key = 0;
    if (!c->host)
        return;
    if (c->peer && c->connected) {
        /* What the delay line holds goes first, then a brief goodbye, so the
         * server frees the slot at once. */
        int channel;
        ENetPacket *pk;
        while ((pk = cl_line_take(&c->line_out, 1e300, &channel)))
            if (enet_peer_send(c->peer, (enet_uint8)channel, pk) < 0)
                enet_packet_destroy(pk);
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

/* ---- blocking calls ---- */

void cl_while_waiting(ClNet *c, void (*fn)(void *ctx), void *ctx)
{
    c->waiting = fn;
    c->waiting_ctx = ctx;
}

/* Polls until request id has its answer (or its deadline). */
static int cl_await(ClNet *c, uint32_t id, int expect, ProtoMsg *reply, Err *e)
{
    for (;;) {
        int rc = cl_reply(c, id, expect, reply, e);
        if (rc != CL_PENDING)
            return rc;
        cl_poll(c, (int)CL_SERVICE_SLICE_MS, NULL);
        if (c->waiting)
            c->waiting(c->waiting_ctx);
    }
}

static int cl_call_once(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e)
{
    c->last_code = 0;
    uint32_t id = cl_request(c, req, e);
    if (!id)
        return e ? e->code : ERR_IO;
    return cl_await(c, id, expect, reply, e);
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

/* Requests that belong to the connection they were made on: no retry on
 * another. */
static int cl_no_retry(int type)
{
    return type == PROTO_HELLO || type == PROTO_REGISTER || type == PROTO_LOGIN ||
           type == PROTO_QUEUE || type == PROTO_WATCH || type == PROTO_LEAVE;
}

int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e)
{
    int rc = cl_call_once(c, req, expect, reply, e);
    /* A lost connection gets one more try on a new one. A write repeats its
     * write id, so the server answers a write it already did as it did then. */
    if (rc != ERR_IO || !c->lost || cl_no_retry(req->type))
        return rc;
    if (cl_reconnect(c, e)) {
        c->lost = 1;
        return ERR_IO;
    }
    return cl_call_once(c, req, expect, reply, e);
}

int cl_send(ClNet *c, ProtoMsg *m, Err *e)
{
    if (!c->connected)
        return cl_lost_error(c, e);
    size_t len;
    int rc = cl_encode_request(c, m, &len, e);
    if (rc)
        return rc;
    if (m->type != PROTO_INPUT) {
        /* After what the outbox holds, and within the bucket. */
        enet_uint32 start = enet_time_get();
        for (;;) {
            int queued = 0;
            for (int i = 0; i < CL_PENDING_MAX && !queued; i++)
                queued = c->pending[i].state == CL_REQ_QUEUED;
            if (!queued && cl_take_token(c))
                break;
            if (cl_poll(c, 1, e) < 0)
                return ERR_IO;
        }
        c->paced_ms += (long)(enet_time_get() - start);
    }
    return cl_send_raw(c, c->buf, len,
                       m->type == PROTO_INPUT ? PROTO_CHANNEL_TICK : PROTO_CHANNEL_RELIABLE, e);
}

int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e)
{
    enet_uint32 deadline = enet_time_get() + (enet_uint32)(timeout_ms > 0 ? timeout_ms : 0);
    for (;;) {
        if (c->inbox_count > 0) {
            ENetPacket *pk = c->inbox[c->inbox_head];
            c->inbox_head = (c->inbox_head + 1) % CL_INBOX_MAX;
            c->inbox_count--;
            return cl_decode(c, pk, out, e);
        }
        if (!c->connected)
            return cl_lost_error(c, e);
        enet_uint32 left = cl_left(deadline);
        if (left == 0)
            return err_set(e, ERR_IO, "no reply from %s within %d ms", c->server, timeout_ms);
        if (cl_poll(c, (int)left, NULL) < 0 && c->inbox_count == 0)
            return cl_lost_error(c, e);
    }
}

/* ---- accounts ---- */

int cl_auth_sign(ClNet *c, ProtoMsg *m, const ClKey *key, Err *e)
{
    ProtoAuth *a = &m->u.auth;
    /* Once sealed the session keeps its keys: a second login (refused) goes
     * sealed, with the half they were made from. */
    int sealed = seal_on(&c->seal);
    if (!sealed)
        seal_kx_new(&c->kx);
    memcpy(a->kx_public, c->kx.public_key, PROTO_KX_BYTES);
    a->cipher = (uint8_t)(sealed ? c->seal.cipher
                                 : seal_choose(c->server_hello.ciphers, c->cipher_wish));
    ProtoBinding b;
    memcpy(b.challenge, c->server_hello.challenge, sizeof b.challenge);
    memcpy(b.server_kx, c->server_hello.kx_public, sizeof b.server_kx);
    b.ciphers = c->server_hello.ciphers;
    memcpy(b.client_kx, a->kx_public, sizeof b.client_kx);
    b.cipher = a->cipher;
    uint8_t msg[PROTO_AUTH_MESSAGE_MAX];
    size_t len = proto_auth_message(m->type, &b, a->name,
                                    m->type == PROTO_REGISTER ? a->public_key : NULL, msg,
                                    sizeof msg);
    if (!len)
        return err_set(e, ERR_LIMIT, "player name \"%s\" is longer than %d bytes", a->name,
                       PROTO_MAX_NAME);
    cl_cred_sign(key, msg, len, a->signature);
    if (sealed)
        return ERR_OK;
    /* The keys are made now, so the secret half is needed no more. */
    int rc = seal_start(&c->seal, SEAL_CLIENT, a->cipher, &c->kx, c->server_hello.kx_public, e);
    sodium_memzero(c->kx.secret_key, sizeof c->kx.secret_key);
    return rc ? err_prefix(e, "%s sent an unusable session key in its hello", c->server) : ERR_OK;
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
    int rc = cl_auth_sign(c, &req, key, e);
    if (rc)
        return rc;
    rc = cl_call(c, &req, type == PROTO_REGISTER ? PROTO_REGISTER_OK : PROTO_LOGIN_OK, reply, e);
    if (!rc && !seal_on(&c->seal)) {
        /* A fightd seals its answer to a login that succeeded: a clear one
         * comes from something else, which is not talked to in clear. */
        cl_drop(c);
        return err_set(e, ERR_INVALID,
                       "%s answered %s without sealing it: not a fightd of protocol %d (or "
                       "something between answers for it); disconnected",
                       c->server, proto_type_name(type), PROTO_VERSION);
    }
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

/* ---- attacks and loadouts ---- */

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

/* ---- matches and replays ---- */

/* ---- the match session: cl_match's machine on this connection's clock and
 * socket ---- */

/* Sends req for the session and waits for the match in QUEUED. */
static uint32_t cl_match_ask(ClNet *c, ProtoMsg *req, Err *e)
{
    if (clm_busy(&c->match, e))
        return 0;
    uint32_t id = cl_request(c, req, e);
    if (id)
        clm_asked(&c->match, req, id, cl_now_s());
    return id;
}

uint32_t cl_queue(ClNet *c, const ProtoQueue *q, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_QUEUE;
    req->u.queue = *q;
    return cl_match_ask(c, req, e);
}

uint32_t cl_watch(ClNet *c, int64_t match_id, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_WATCH;
    req->u.watch.id = (uint64_t)match_id;
    return cl_match_ask(c, req, e);
}

uint32_t cl_leave(ClNet *c, Err *e)
{
    ProtoMsg *req = &c->scratch;
    memset(req, 0, sizeof *req);
    req->type = PROTO_LEAVE;
    uint32_t id = cl_request(c, req, e);
    if (id)
        clm_left(&c->match);
    return id;
}

const ClMatch *cl_match(const ClNet *c)
{
    return &c->match;
}

void cl_match_done(ClNet *c)
{
    clm_done(&c->match);
}

const ClSnapshot *cl_match_snapshot(const ClNet *c, int age)
{
    return clm_snapshot(&c->match, age);
}

const MatchState *cl_match_state(const ClNet *c)
{
    return clm_state(&c->match);
}

double cl_match_server_tick(const ClNet *c)
{
    return clm_server_tick(&c->match, cl_now_s(), cl_ping_ms(c));
}

uint32_t cl_match_next_tick(const ClNet *c)
{
    return clm_next_tick(&c->match, cl_now_s(), cl_ping_ms(c));
}

int cl_match_input(ClNet *c, uint32_t tick, uint8_t bits, Err *e)
{
    ProtoMsg *msg = &c->scratch;
    int rc = clm_input(&c->match, tick, bits, msg, e);
    size_t len;
    if (!rc)
        rc = proto_encode(msg, c->buf, sizeof c->buf, &len, e);
    if (!rc)
        rc = cl_send_raw(c, c->buf, len, PROTO_CHANNEL_TICK, e);
    if (!rc)
        c->match.inputs_sent++;
    return rc;
}

double cl_match_loss(const ClNet *c)
{
    return clm_loss(&c->match);
}

int cl_match_list(ClNet *c, int which, int64_t before, int limit, ProtoMatchListOk *out, Err *e)
{
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = PROTO_MATCH_LIST;
    req.u.match_list.which = (uint8_t)which;
    req.u.match_list.before_id = (uint64_t)before;
    req.u.match_list.limit =
        (uint8_t)(limit > 0 && limit <= PROTO_MATCH_LIST_MAX ? limit : PROTO_MATCH_LIST_MAX);
    int rc = cl_call(c, &req, PROTO_MATCH_LIST_OK, &c->msg, e);
    if (!rc)
        *out = c->msg.u.match_list_ok;
    return rc;
}

void cl_listing_init(ClListing *l, int type, int which)
{
    memset(l, 0, sizeof *l);
    l->type = (uint8_t)type;
    l->which = (uint8_t)which;
}

int cl_listing_ask(ClNet *c, ClListing *l, ProtoMsg *req, Err *e)
{
    int attacks = l->type == PROTO_ATTACK_LIST;
    if (l->pages == CL_LIST_PAGES_MAX)
        return err_set(e, ERR_LIMIT,
                       "%s's list of %s did not end after %d pages: given up, as a list that "
                       "never ends",
                       c->server, attacks ? "attacks" : "matches", CL_LIST_PAGES_MAX);
    l->pages++;
    memset(req, 0, sizeof *req);
    req->type = l->type;
    if (attacks) {
        req->u.list.which = l->which;
        req->u.list.after_id = l->cursor;
        req->u.list.limit = PROTO_LIST_MAX;
    } else {
        req->u.match_list.which = l->which;
        req->u.match_list.before_id = l->cursor;
        req->u.match_list.limit = PROTO_MATCH_LIST_MAX;
    }
    return ERR_OK;
}

int cl_listing_next(ClListing *l, const ProtoMsg *page)
{
    l->cursor = page->type == PROTO_ATTACK_LIST_OK ? page->u.list_ok.next_after
                                                   : page->u.match_list_ok.next_before;
    return l->cursor != 0;
}

/* What the listing loops hand each entry to. */
typedef struct ClEach {
    long limit, seen;
    int (*attack)(const ProtoListEntry *en, void *ctx);
    int (*match)(const ProtoMatchInfo *m, void *ctx);
    void *ctx;
} ClEach;

/* Every page of a list through cl_call, each entry to x's callback: the
 * count seen, or the error. */
static long cl_list_each(ClNet *c, int type, int which, ClEach *x, Err *e)
{
    int attacks = type == PROTO_ATTACK_LIST;
    ClListing l;
    cl_listing_init(&l, type, which);
    ProtoMsg req;
    do {
        int rc = cl_listing_ask(c, &l, &req, e);
        if (!rc)
            rc = cl_call(c, &req, attacks ? PROTO_ATTACK_LIST_OK : PROTO_MATCH_LIST_OK, &c->msg, e);
        if (rc)
            return rc;
        int count = attacks ? c->msg.u.list_ok.count : c->msg.u.match_list_ok.count;
        for (int i = 0; i < count; i++) {
            x->seen++;
            int stop = attacks ? x->attack(&c->msg.u.list_ok.entry[i], x->ctx)
                               : x->match(&c->msg.u.match_list_ok.entry[i], x->ctx);
            if (stop || (x->limit && x->seen >= x->limit))
                return x->seen;
        }
    } while (cl_listing_next(&l, &c->msg));
    return x->seen;
}

long cl_attack_list_each(ClNet *c, int which, long limit,
                         int (*fn)(const ProtoListEntry *en, void *ctx), void *ctx, Err *e)
{
    ClEach x = {limit, 0, fn, NULL, ctx};
    return cl_list_each(c, PROTO_ATTACK_LIST, which, &x, e);
}

long cl_match_list_each(ClNet *c, int which, long limit,
                        int (*fn)(const ProtoMatchInfo *m, void *ctx), void *ctx, Err *e)
{
    ClEach x = {limit, 0, NULL, fn, ctx};
    return cl_list_each(c, PROTO_MATCH_LIST, which, &x, e);
}

int cl_replay_fetch(ClNet *c, int64_t match_id, uint8_t *out, size_t cap, size_t *len, Err *e)
{
    *len = 0;
    /* The first chunk tells the size; then up to CL_REPLAY_WINDOW at once.
     * Every chunk is the one asked for and of the size due there (cl_check),
     * so the offsets asked for are the offsets that come. */
    ProtoMsg req;
    memset(&req, 0, sizeof req);
    req.type = PROTO_REPLAY_GET;
    req.u.replay_get.match_id = (uint64_t)match_id;
    int rc = cl_call(c, &req, PROTO_REPLAY, &c->msg, e);
    if (rc)
        return rc;
    size_t total = c->msg.u.replay.total;
    if (total > cap)
        return err_set(e, ERR_LIMIT, "the replay of match %lld is %zu bytes, over %zu",
                       (long long)match_id, total, cap);
    size_t have = c->msg.u.replay.count;
    memcpy(out, c->msg.u.replay.bytes, have);
    uint32_t id[CL_REPLAY_WINDOW];
    size_t next = have;
    int n = 0, head = 0;
    while (have < total) {
        while (n < CL_REPLAY_WINDOW && next < total) {
            memset(&req, 0, sizeof req);
            req.type = PROTO_REPLAY_GET;
            req.u.replay_get.match_id = (uint64_t)match_id;
            req.u.replay_get.offset = (uint32_t)next;
            if (!(id[(head + n) % CL_REPLAY_WINDOW] = cl_request(c, &req, e)))
                goto fail;
            next += PROTO_REPLAY_CHUNK;
            n++;
        }
        rc = cl_await(c, id[head], PROTO_REPLAY, &c->msg, e);
        head = (head + 1) % CL_REPLAY_WINDOW;
        n--;
        const ProtoReplay *r = &c->msg.u.replay;
        if (!rc && r->total != total)
            rc = err_set(e, ERR_INVALID,
                         "%s sent the chunk at byte %u of match %lld's replay as one of %u bytes; "
                         "the first chunk said %zu",
                         c->server, r->offset, (long long)match_id, r->total, total);
        if (rc)
            goto fail;
        memcpy(out + r->offset, r->bytes, r->count);
        have += r->count;
    }
    *len = total;
    return ERR_OK;
fail:
    for (; n > 0; n--, head = (head + 1) % CL_REPLAY_WINDOW)
        cl_forget(c, id[head]);
    return e ? e->code : ERR_IO;
}
