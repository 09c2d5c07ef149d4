/* match_util: see match_util.h. */
#define _POSIX_C_SOURCE 200809L
#include "match_util.h"

#include "sim/botmatch.h"
#include "io/rig_file.h"
#include "io/stock.h"

#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The tests fail through cmocka; the benchmark links this too, so a failure
 * here is reported and the process ends. */
static void mu_fail(const char *what, const Err *e)
{
    fprintf(stderr, "match_util: %s: %s\n", what, e ? e->msg : "failed");
    fflush(NULL);
    exit(1);
}

void mu_player(MuFighter *f, const char *server, const char *source, const char *name)
{
    mu_player_with(f, server, source, name, 0);
}

void mu_player_with(MuFighter *f, const char *server, const char *source, const char *name,
                    int cipher_wish)
{
    memset(f, 0, sizeof *f);
    Err e;
    if (cl_connect_from(&f->net, server, source, "match_util", 0, &e))
        mu_fail("connect", &e);
    f->net.cipher_wish = cipher_wish;
    if (cl_account(&f->net, name, NULL, &e))
        mu_fail(name, &e);
    int64_t ids[PROTO_LOADOUT_MAX];
    int n = 0;
    if (cl_loadout_get(&f->net, ids, &n, &e))
        mu_fail("loadout_get", &e);
    if (n > 0)
        return;
    Rig rig;
    static Loadout stock;
    if (rig_load_builtin(&rig, &e) || stock_loadout(&rig, &stock, &e))
        mu_fail("stock loadout", &e);
    for (int i = 0; i < stock.count; i++)
        if (cl_attack_save(&f->net, 0, 1, &stock.attack[i], &ids[i], NULL, &e))
            mu_fail("saving a stock attack", &e);
    if (cl_loadout_set(&f->net, ids, stock.count, &e))
        mu_fail("loadout_set", &e);
}

size_t mu_reply_bytes(ClNet *c, ProtoMsg *req, uint8_t out[PROTO_MAX_MESSAGE])
{
    Err e;
    if (cl_send(c, req, &e))
        mu_fail(proto_type_name(req->type), &e);
    ProtoMsg r;
    do {
        if (cl_recv(c, &r, 5000, &e))
            mu_fail("a reply", &e);
    } while (r.request_id != req->request_id);
    r.request_id = 0;
    size_t len = 0;
    if (proto_encode(&r, out, PROTO_MAX_MESSAGE, &len, &e))
        mu_fail("a reply that does not encode", &e);
    return len;
}

static int mu_answer(MuFighter *f, uint32_t id, Err *e)
{
    if (!id)
        return e ? e->code : ERR_STATE;
    int rc;
    while ((rc = cl_reply(&f->net, id, PROTO_OK, NULL, e)) == CL_PENDING)
        if (cl_poll(&f->net, 20, e) < 0)
            return ERR_IO;
    if (!rc) {
        f->over = 0;
        f->seen_ticks = 0;
        f->hold_next = 0;
        memset(f->hash, 0, sizeof f->hash);
    }
    return rc;
}

int mu_queue(MuFighter *f, int mode, const char *bot, int rounds, int seconds, Err *e)
{
    ProtoQueue q;
    memset(&q, 0, sizeof q);
    q.mode = (uint8_t)mode;
    if (bot)
        snprintf(q.bot, sizeof q.bot, "%s", bot);
    q.rounds_to_win = (uint8_t)rounds;
    q.round_seconds = (uint8_t)seconds;
    return mu_answer(f, cl_queue(&f->net, &q, e), e);
}

int mu_watch(MuFighter *f, int64_t id, Err *e)
{
    return mu_answer(f, cl_watch(&f->net, id, e), e);
}

/* Sends f's inputs up to tick due, skipping the held stretch: each message
 * carries the history of up to PROTO_INPUT_HISTORY ticks, none of them held. */
static int mu_send_holding(MuFighter *f, const ClMatch *m, uint32_t due)
{
    uint32_t resume = f->hold_from + f->hold_ticks;
    for (; f->hold_next <= due; f->hold_next++) {
        uint32_t t = f->hold_next;
        if (t >= f->hold_from && t < resume)
            continue;
        uint32_t reach = t >= resume ? t - resume + 1 : t + 1; /* ticks it may carry */
        ProtoMsg msg;
        memset(&msg, 0, sizeof msg);
        msg.type = PROTO_INPUT;
        msg.u.input.match_id = m->start.match_id;
        msg.u.input.tick = t;
        msg.u.input.count = (uint8_t)(reach < PROTO_INPUT_HISTORY ? reach : PROTO_INPUT_HISTORY);
        for (unsigned k = 0; k < msg.u.input.count; k++)
            msg.u.input.input[k] = (uint8_t)(f->input(f->ctx, m->side, t - k) & INPUT_ALL);
        uint8_t buf[64];
        size_t len = 0;
        Err e;
        if (proto_encode(&msg, buf, sizeof buf, &len, &e) ||
            cl_send_raw(&f->net, buf, len, PROTO_CHANNEL_TICK, &e)) {
            printf("match_util: input: %s\n", e.msg);
            return -1;
        }
    }
    return 0;
}

/* One look at f: what arrived recorded, the inputs due given. */
static int mu_step(MuFighter *f)
{
    Err e;
    if (cl_poll(&f->net, 0, &e) < 0) {
        printf("match_util: connection lost: %s\n", e.msg);
        return -1;
    }
    const ClMatch *m = cl_match(&f->net);
    const ClSnapshot *s = cl_match_snapshot(&f->net, 0);
    for (int age = 0; (s = cl_match_snapshot(&f->net, age)) && s->tick < MU_TICKS_MAX; age++) {
        if (f->hash[s->tick])
            break; /* the rest were recorded before */
        f->hash[s->tick] = s->hash;
        f->seen_ticks++;
    }
    if (m->phase == CL_MATCH_LIVE) {
        f->start = m->start;
        if (f->input && m->side < PROTO_SIDE_SPECTATOR) {
            uint32_t due = cl_match_next_tick(&f->net) + (uint32_t)f->ahead;
            if (f->hold_ticks && mu_send_holding(f, m, due) < 0)
                return -1;
            while (!f->hold_ticks && m->input_next <= due)
                if (cl_match_input(&f->net, m->input_next, f->input(f->ctx, m->side, m->input_next),
                                   &e)) {
                    printf("match_util: input: %s\n", e.msg);
                    return -1;
                }
        }
    } else if (m->phase == CL_MATCH_OVER && !f->over) {
        f->start = m->start;
        f->end = m->end;
        f->over = 1;
    }
    return 0;
}

static void mu_wait(MuFighter *const *f, int n, int ms)
{
    struct pollfd fds[512];
    int k = 0;
    for (int i = 0; i < n && k < 512; i++)
        if (f[i]->net.host)
            fds[k++] = (struct pollfd){(int)f[i]->net.host->socket, POLLIN, 0};
    poll(fds, (nfds_t)k, ms);
}

int mu_drive(MuFighter *const *f, int n, int timeout_ms)
{
    double deadline = cl_now_s() + timeout_ms / 1000.0;
    for (;;) {
        int over = 0;
        for (int i = 0; i < n; i++) {
            if (!f[i]->over && mu_step(f[i]) < 0)
                return -1;
            over += f[i]->over;
        }
        if (over == n)
            return 0;
        if (cl_now_s() > deadline) {
            printf("match_util: %d of %d fighters have no match_end after %d ms\n", n - over, n,
                   timeout_ms);
            return -1;
        }
        mu_wait(f, n, 4);
    }
}

int mu_until(MuFighter *const *f, int n, int (*cond)(void *ctx), void *ctx, int timeout_ms)
{
    double deadline = cl_now_s() + timeout_ms / 1000.0;
    while (!cond || !cond(ctx)) {
        if (cl_now_s() > deadline)
            return 0;
        for (int i = 0; i < n; i++)
            if (!f[i]->over)
                mu_step(f[i]);
        mu_wait(f, n, 4);
    }
    return 1;
}

void mu_fetch_replay(ClNet *c, int64_t id, Replay *r)
{
    static uint8_t blob[REPLAY_MAX_BYTES];
    size_t len = 0;
    Err e;
    if (cl_replay_fetch(c, id, blob, sizeof blob, &len, &e))
        mu_fail("replay_get", &e);
    if (replay_decode(blob, len, r, &e))
        mu_fail("replay_decode", &e);
}

uint8_t mu_input_const(void *ctx, int side, uint32_t tick)
{
    (void)side;
    (void)tick;
    return ctx ? *(const uint8_t *)ctx : 0;
}

uint8_t mu_input_script(void *ctx, int side, uint32_t tick)
{
    MuScript *m = ctx;
    const ClMatch *cm = cl_match(m->net);
    (void)tick;
    if (m->match_id != (int64_t)cm->start.match_id) {
        m->match_id = (int64_t)cm->start.match_id;
        script_bot_init(&m->bot, m->prog, botmatch_seed(cm->start.options.seed, side));
    }
    return script_bot_tick(m->prog, &m->bot, &cm->setup, cl_match_state(m->net), side);
}
