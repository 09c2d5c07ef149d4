/* fake_server: see fake_server.h. One ENet host served by one thread. */
#define _POSIX_C_SOURCE 200809L
#include "fake_server.h"

#include "test_util.h"

#include "io/rig_file.h"
#include "io/stock.h"

#include <string.h>
#include <time.h>

double fake_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static struct FakeSession *fake_session(FakeServer *fs, const ENetPeer *peer)
{
    size_t i = (size_t)(peer - fs->host->peers);
    return i < FAKE_PEERS ? &fs->session[i] : NULL;
}

void fake_send(FakeServer *fs, ENetPeer *peer, const ProtoMsg *m)
{
    size_t len = 0;
    Err e;
    if (!peer)
        peer = fs->from;
    if (!peer)
        return;
    if (proto_encode(m, fs->buf, sizeof fs->buf, &len, &e)) {
        fprintf(stderr, "fake_server: cannot encode %s: %s\n", proto_type_name(m->type), e.msg);
        return;
    }
    int tick = m->type == PROTO_SNAPSHOT;
    int channel = tick ? PROTO_CHANNEL_TICK : PROTO_CHANNEL_RELIABLE;
    const uint8_t *bytes = fs->buf;
    struct FakeSession *ss = fake_session(fs, peer);
    if (ss && seal_on(&ss->seal)) {
        len = seal_wrap(&ss->seal, channel, fs->buf, len, fs->sealed, sizeof fs->sealed);
        bytes = fs->sealed;
    }
    ENetPacket *pk = enet_packet_create(bytes, len, tick ? 0 : ENET_PACKET_FLAG_RELIABLE);
    if (pk && enet_peer_send(peer, (enet_uint8)channel, pk) < 0)
        enet_packet_destroy(pk);
    enet_host_flush(fs->host);
}

void fake_reply(FakeServer *fs, const ProtoMsg *req, ProtoMsg *m)
{
    m->request_id = req->request_id;
    fake_send(fs, NULL, m);
}

void fake_error(FakeServer *fs, const ProtoMsg *req, int code, const char *text)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_ERROR;
    m.u.error.code = (uint8_t)code;
    m.u.error.request_type = req->type;
    snprintf(m.u.error.text, sizeof m.u.error.text, "%s", text);
    fake_reply(fs, req, &m);
}

void fake_ok(FakeServer *fs, const ProtoMsg *req)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_OK;
    fake_reply(fs, req, &m);
}

/* What a plain server answers: enough for a client to log in and find
 * nothing. */
static void fake_plain(FakeServer *fs, const ProtoMsg *req)
{
    ProtoMsg *m = &fs->out;
    memset(m, 0, sizeof *m);
    switch (req->type) {
    case PROTO_HELLO:
        m->type = PROTO_HELLO_OK;
        m->u.hello_ok.version = PROTO_VERSION;
        snprintf(m->u.hello_ok.software, sizeof m->u.hello_ok.software, "fake fightd");
        snprintf(m->u.hello_ok.software_version, sizeof m->u.hello_ok.software_version, "0");
        m->u.hello_ok.rate = FAKE_RATE;
        m->u.hello_ok.burst = 2 * FAKE_RATE;
        m->u.hello_ok.ciphers = (uint8_t)seal_ciphers();
        memcpy(m->u.hello_ok.kx_public, fake_session(fs, fs->from)->kx.public_key,
               PROTO_KX_BYTES);
        break;
    case PROTO_REGISTER:
        m->type = PROTO_REGISTER_OK;
        m->u.player.player_id = 1;
        m->u.player.created = 1;
        break;
    case PROTO_LOGIN:
        m->type = PROTO_LOGIN_OK;
        m->u.player.player_id = 1;
        break;
    case PROTO_ATTACK_LIST: m->type = PROTO_ATTACK_LIST_OK; break;
    case PROTO_MATCH_LIST: m->type = PROTO_MATCH_LIST_OK; break;
    case PROTO_LOADOUT_GET:
        m->type = PROTO_LOADOUT;
        m->u.loadout.count = 1;
        m->u.loadout.attack_id[0] = 1;
        break;
    case PROTO_ATTACK_GET:
    case PROTO_REPLAY_GET: fake_error(fs, req, PROTO_E_NOT_FOUND, "no such thing here"); return;
    default: m->type = PROTO_OK; break;
    }
    fake_reply(fs, req, m);
}

static void fake_receive(FakeServer *fs, ENetPacket *pk, int channel)
{
    Err e;
    ProtoMsg *in = &fs->in;
    struct FakeSession *ss = fake_session(fs, fs->from);
    size_t len = pk->dataLength;
    int verdict = ss ? seal_open(&ss->seal, channel, pk->data, len, &len) : SEAL_OK;
    int rc = verdict ? ERR_INVALID : proto_decode(pk->data, len, in, &e);
    enet_packet_destroy(pk);
    if (verdict) {
        fprintf(stderr, "fake_server: a datagram that does not open: %s\n",
                seal_verdict_text(verdict));
        return;
    }
    if (rc) {
        fprintf(stderr, "fake_server: a malformed message from the client: %s\n", e.msg);
        return;
    }
    /* The login's answer is the session's first sealed message, as fightd's;
     * the signature is not checked: this server is not the one on trial. */
    if ((in->type == PROTO_REGISTER || in->type == PROTO_LOGIN) && ss &&
        seal_start(&ss->seal, SEAL_SERVER, in->u.auth.cipher, &ss->kx, in->u.auth.kx_public, &e))
        fprintf(stderr, "fake_server: no session keys: %s\n", e.msg);
    if (in->type == PROTO_INPUT) {
        atomic_fetch_add(&fs->inputs, 1);
    } else if (in->type < 64) {
        atomic_fetch_add(&fs->requests[in->type], 1);
    }
    if (fs->on_request && fs->on_request(fs, in, fs->ctx))
        return;
    if (proto_is_request(in->type))
        fake_plain(fs, in);
}

static void *fake_main(void *arg)
{
    FakeServer *fs = arg;
    while (!atomic_load(&fs->stop)) {
        ENetEvent ev;
        int r = enet_host_service(fs->host, &ev, 1);
        while (r > 0) {
            if (ev.type == ENET_EVENT_TYPE_CONNECT) {
                fs->from = ev.peer;
                struct FakeSession *ss = fake_session(fs, ev.peer);
                if (ss) {
                    seal_wipe(&ss->seal);
                    seal_kx_new(&ss->kx);
                }
                atomic_fetch_add(&fs->connects, 1);
            } else if (ev.type == ENET_EVENT_TYPE_RECEIVE) {
                fs->from = ev.peer;
                fake_receive(fs, ev.packet, ev.channelID);
            } else if (ev.type == ENET_EVENT_TYPE_DISCONNECT && fs->from == ev.peer) {
                fs->from = NULL;
            }
            r = enet_host_check_events(fs->host, &ev);
        }
        if (fs->on_tick)
            fs->on_tick(fs, fake_now(), fs->ctx);
        enet_host_flush(fs->host);
    }
    return NULL;
}

void fake_start(FakeServer *fs, FakeHandler on_request, FakeTick on_tick, void *ctx)
{
    memset(fs, 0, sizeof *fs);
    fs->on_request = on_request;
    fs->on_tick = on_tick;
    fs->ctx = ctx;
    if (enet_initialize() != 0)
        fail_msg("fake_server: ENet failed to initialise");
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    enet_address_set_host_ip(&addr, "127.0.0.1");
    addr.port = 0;
    if (sodium_init() < 0)
        fail_msg("fake_server: libsodium failed to initialise");
    fs->host = enet_host_create(&addr, FAKE_PEERS, PROTO_CHANNELS, 0, 0);
    if (!fs->host)
        fail_msg("fake_server: cannot create the ENet host");
    ENetAddress bound;
    if (enet_socket_get_address(fs->host->socket, &bound) != 0)
        fail_msg("fake_server: cannot read the port it is bound to");
    fs->port = bound.port;
    snprintf(fs->server, sizeof fs->server, "127.0.0.1:%d", fs->port);
    if (pthread_create(&fs->thread, NULL, fake_main, fs) != 0)
        fail_msg("fake_server: cannot start its thread");
}

void fake_stop(FakeServer *fs)
{
    if (!fs->host)
        return;
    atomic_store(&fs->stop, 1);
    pthread_join(fs->thread, NULL);
    enet_host_destroy(fs->host);
    fs->host = NULL;
    enet_deinitialize();
}

/* ---- matches ---- */

void fake_match_init(FakeMatch *fm, uint64_t id, const MatchOptions *options)
{
    static Rig rig;
    static Loadout lo[MATCH_FIGHTERS];
    Err e;
    memset(fm, 0, sizeof *fm);
    fm->id = id;
    if (rig_load_builtin(&rig, &e) || stock_loadout(&rig, &lo[0], &e))
        fail_msg("fake_server: %s", e.msg);
    lo[1] = lo[0];
    MatchOptions o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    if (match_setup(&fm->setup, &rig, lo, &o, &e))
        fail_msg("fake_server: %s", e.msg);
    match_start(&fm->setup, &fm->st);
}

void fake_match_start(const FakeMatch *fm, int side, int lead_ticks, ProtoMsg *out)
{
    memset(out, 0, sizeof *out);
    out->type = PROTO_MATCH_START;
    ProtoMatchStart *s = &out->u.start;
    s->match_id = fm->id;
    s->side = (uint8_t)side;
    snprintf(s->name[0], sizeof s->name[0], "%s", side == 0 ? "tester" : "bot:counter");
    snprintf(s->name[1], sizeof s->name[1], "%s", side == 1 ? "tester" : "bot:counter");
    s->sim_version = RULES_SIM_VERSION;
    s->rig_digest = fm->setup.rig_digest;
    s->setup_digest = fm->setup.digest;
    s->options = fm->setup.options;
    s->input_delay = 3;
    s->lead_ticks = (uint16_t)lead_ticks;
    s->tick = fm->st.tick;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        s->loadout_count[f] = (uint8_t)fm->setup.loadout_count[f];
        for (int i = 0; i < fm->setup.loadout_count[f]; i++)
            s->loadout[f][i] = fm->setup.attack[f][i].attack;
    }
}

void fake_match_snapshot(const FakeMatch *fm, ProtoMsg *out)
{
    memset(out, 0, sizeof *out);
    out->type = PROTO_SNAPSHOT;
    ProtoSnapshot *s = &out->u.snapshot;
    s->match_id = fm->id;
    s->tick = fm->st.tick;
    s->hash = match_hash(&fm->st);
    s->input_next[0] = s->input_next[1] = fm->st.tick;
    match_serialize(&fm->st, s->state);
}

void fake_match_step(FakeMatch *fm)
{
    uint8_t in[MATCH_FIGHTERS] = {0, 0};
    match_step(&fm->setup, &fm->st, in, NULL);
}
