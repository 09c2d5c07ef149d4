/* bench_flood: what one hostile host costs fightd and the players it serves.
 *
 * For each attack (a request flood, 128 idle connections, 200 connects that
 * vanish, datagrams over ENet's MTU, a reader that reads once a second, a
 * registration flood) a fresh fightd with its default limits is attacked for
 * a few seconds from its own address (127.0.0.2; the slow reader and the
 * registrations need accounts and come from 127.0.0.1, like the good client).
 * Meanwhile a good client times a fresh connect + hello and a list on a
 * logged-in connection five times a second. The figures: the log's growth,
 * the server's resident memory before, at its peak and after the attack, the
 * good client's latencies (median and worst, beside the same before the
 * attack), and the probes that failed. FIGHT_FIGHTD=PATH measures another
 * fightd (an older build) the same way. */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include "net/cl_net.h"
#include "flood.h"
#include "harness.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

#define FLOOD_PROBE_MS 200.0        /* between the good client's probes */
#define FLOOD_PROBE_TIMEOUT_MS 1000 /* a probe that takes longer has failed */
#define FLOOD_MAX_PROBES 128

typedef enum FloodKind {
    FLOOD_REQUESTS,
    FLOOD_IDLE,
    FLOOD_VANISH,
    FLOOD_OVERSIZED,
    FLOOD_SLOW_READER,
    FLOOD_REGISTER,
    FLOOD_KINDS
} FloodKind;

static const char *const flood_names[FLOOD_KINDS] = {"requests",  "idle128",    "vanish200",
                                                     "oversized", "slowreader", "register"};
/* What the server logs when it has dealt with the attacker (NULL: nothing to
 * wait for): the attack's "dropped_after_ms". */
static const char *const flood_dealt[FLOOD_KINDS] = {"requests per second 3 times: disconnected",
                                                     NULL,
                                                     NULL,
                                                     NULL,
                                                     "a reader this slow is cut off",
                                                     NULL};
static const char *const flood_what[FLOOD_KINDS] = {
    "a request flood from one connection",
    "one host holding 128 connections that never say hello",
    "200 connects from one host that vanish before the handshake ends",
    "datagrams of 4097 and 65000 bytes, no handshake",
    "a reader that asks for 90 list pages a second and reads once a second",
    "registrations as fast as one host can reconnect"};

/* One attack in progress. */
typedef struct Flood {
    FloodKind kind;
    const Harness *h;
    ENetHost *host;
    FloodCount count;
    ClNet *slow;
    double last_read, last_connect;
    int registered, serial, held;
    uint8_t msg[64];
    size_t len;
} Flood;

static ClNet flood_watch, flood_probe, flood_slow, flood_reg;

static int flood_account(ClNet *c, const Harness *h, const char *name, int timeout_ms)
{
    Err e;
    if (cl_connect(c, h->server, "fight-bench", timeout_ms, &e))
        return -1;
    c->timeout_ms = timeout_ms;
    if (cl_account(c, name, NULL, &e)) {
        cl_close(c);
        return -1;
    }
    return 0;
}

/* The request flooder: one connection, hello, then requests without end;
 * once dropped, it connects again. */
static void flood_requests_step(Flood *f)
{
    if (!f->host) {
        f->host = flood_host("127.0.0.2", 1);
        if (!f->host)
            return;
        flood_connect(f->host, f->h->port, 1);
        f->count.connected = f->count.disconnected = 0;
    }
    flood_service(f->host, 1, &f->count);
    ENetPeer *peer = &f->host->peers[0];
    if (peer->state == ENET_PEER_STATE_CONNECTED) {
        if (f->count.connected == 1 && f->len == 0) {
            size_t n = flood_hello(f->msg, sizeof f->msg, 1, "flooder");
            flood_send(peer, f->msg, n);
            f->len = flood_request(f->msg, sizeof f->msg, PROTO_LOADOUT_GET, 2);
        }
        for (int i = 0; i < 300; i++)
            flood_send(peer, f->msg, f->len);
        enet_host_flush(f->host);
    } else if (peer->state == ENET_PEER_STATE_DISCONNECTED) {
        enet_host_destroy(f->host);
        f->host = NULL;
        f->len = 0;
    }
}

static void flood_start(Flood *f)
{
    Err e;
    switch (f->kind) {
    case FLOOD_IDLE:
        f->host = flood_host("127.0.0.2", 128);
        if (f->host)
            flood_connect(f->host, f->h->port, 128);
        break;
    case FLOOD_VANISH: flood_vanish("127.0.0.2", f->h->port, 200); break;
    case FLOOD_SLOW_READER:
        f->slow = &flood_slow;
        if (flood_account(f->slow, f->h, "bench slow", 3000) == 0) {
            Attack a;
            memset(&a, 0, sizeof a);
            a.end.deg[ARM_LOWER].x = 10.0f;
            for (int i = 0; i < PROTO_LIST_MAX; i++) {
                snprintf(a.name, sizeof a.name, "bench slow page filler %02d", i);
                if (cl_attack_save(f->slow, 0, 0, &a, NULL, NULL, &e))
                    break;
            }
        }
        break;
    default: break;
    }
    f->last_read = f->last_connect = flood_ms();
}

/* One step of the attack, a few milliseconds' worth. */
static void flood_step(Flood *f)
{
    double now = flood_ms();
    switch (f->kind) {
    case FLOOD_REQUESTS: flood_requests_step(f); break;
    case FLOOD_IDLE:
        if (f->host) {
            flood_service(f->host, 5, NULL);
            int held = 0, open = 0;
            for (size_t i = 0; i < f->host->peerCount; i++) {
                held += f->host->peers[i].state == ENET_PEER_STATE_CONNECTED;
                open += f->host->peers[i].state != ENET_PEER_STATE_DISCONNECTED;
            }
            f->held = held > f->held ? held : f->held;
            if (now - f->last_connect > 1000.0) { /* take back what was dropped */
                flood_connect(f->host, f->h->port, 128 - open);
                f->last_connect = now;
            }
        }
        break;
    case FLOOD_VANISH: {
        struct timespec pause = {0, 5 * 1000000L}; /* sent at the start; now watch */
        nanosleep(&pause, NULL);
        break;
    }
    case FLOOD_OVERSIZED:
        flood_datagrams(f->h->port, 4097, 50);
        flood_datagrams(f->h->port, 65000, 5);
        break;
    case FLOOD_SLOW_READER:
        if (!f->slow->connected)
            break;
        if (now - f->last_connect >= 1000.0 / 90.0) {
            /* Raw: cl_send would pace itself and read while it waits. */
            if (f->len == 0)
                f->len = flood_request(f->msg, sizeof f->msg, PROTO_ATTACK_LIST, 0x5100);
            Err e;
            cl_send_raw(f->slow, f->msg, f->len, PROTO_CHANNEL_RELIABLE, &e);
            f->last_connect = now;
        }
        if (now - f->last_read >= 1000.0) {
            flood_service(f->slow->host, 0, NULL);
            f->last_read = now;
        }
        break;
    case FLOOD_REGISTER: {
        char name[32];
        snprintf(name, sizeof name, "bench reg %d", f->serial++);
        if (flood_account(&flood_reg, f->h, name, 500) == 0) {
            f->registered++;
            cl_close(&flood_reg);
        }
        break;
    }
    default: break;
    }
}

static void flood_stop(Flood *f)
{
    if (f->host)
        enet_host_destroy(f->host);
    f->host = NULL;
    if (f->slow && f->slow->host) {
        enet_host_destroy(f->slow->host); /* no goodbye: it never read anyway */
        f->slow->host = NULL;
        f->slow->connected = 0;
    }
}

typedef struct FloodProbes {
    double connect[FLOOD_MAX_PROBES], list[FLOOD_MAX_PROBES];
    int n, failed;
} FloodProbes;

/* The good client's probe: a fresh connect + hello, then a list on the
 * logged-in watcher (reconnected if it was lost). A failure counts as the
 * probe timeout. */
static void flood_probe_once(const Harness *h, FloodProbes *p)
{
    if (p->n >= FLOOD_MAX_PROBES)
        return;
    Err e;
    double t0 = flood_ms();
    int ok = cl_connect(&flood_probe, h->server, "fight-bench", FLOOD_PROBE_TIMEOUT_MS, &e) == 0;
    double connect = flood_ms() - t0;
    if (ok)
        cl_close(&flood_probe);
    if (!flood_watch.connected)
        flood_account(&flood_watch, h, "bench good", FLOOD_PROBE_TIMEOUT_MS);
    t0 = flood_ms();
    ProtoAttackListOk page;
    int listed = flood_watch.connected &&
                 cl_attack_list(&flood_watch, PROTO_LIST_MINE, 0, 10, &page, &e) == 0;
    double list = flood_ms() - t0;
    if (!ok || !listed)
        p->failed++;
    p->connect[p->n] = ok ? connect : FLOOD_PROBE_TIMEOUT_MS;
    p->list[p->n] = listed ? list : FLOOD_PROBE_TIMEOUT_MS;
    p->n++;
}

static double flood_max(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = v[i] > m ? v[i] : m;
    return m;
}

static void flood_add(Bench *b, const char *attack, const char *what, double value,
                      const char *unit, const char *label)
{
    char key[BENCH_KEY_MAX];
    snprintf(key, sizeof key, "flood_%s_%s", attack, what);
    bench_add(b, key, value, unit, label);
}

static void flood_one(Bench *b, FloodKind kind, double attack_ms, double settle_ms)
{
    const char *name = flood_names[kind];
    char db[600], cfg[64];
    snprintf(cfg, sizeof cfg, "bench-flood-%s", name);
    harness_private_config(cfg);
    snprintf(cfg, sizeof cfg, "bench-flood-%s.db", name);
    harness_db_path(db, sizeof db, cfg);
    Harness h;
    if (harness_start(&h, db, NULL)) {
        bench_note(b, "%s: fightd did not start", name);
        return;
    }
    if (flood_account(&flood_watch, &h, "bench good", 3000)) {
        bench_note(b, "%s: the good client could not register", name);
        harness_kill(&h);
        return;
    }
    FloodProbes quiet = {{0}, {0}, 0, 0}, during = {{0}, {0}, 0, 0};
    /* A second of probes alone: their own share of the log, the peer of the
     * log's growth under attack. */
    long quiet_log = flood_file_size(h.log);
    double quiet_t0 = flood_ms();
    for (int i = 0; i < 5; i++) {
        flood_probe_once(&h, &quiet);
        struct timespec pause = {0, (long)(FLOOD_PROBE_MS * 1e6)};
        nanosleep(&pause, NULL);
    }
    double quiet_Bps =
        (double)(flood_file_size(h.log) - quiet_log) / ((flood_ms() - quiet_t0) / 1e3);
    Flood f;
    memset(&f, 0, sizeof f);
    f.kind = kind;
    f.h = &h;
    flood_start(&f);
    long rss_before = flood_rss_kb(h.pid), rss_peak = rss_before;
    long log_before = flood_file_size(h.log);
    double t0 = flood_ms(), next_probe = t0 + FLOOD_PROBE_MS, dealt = -1.0;
    int died = 0;
    while (flood_ms() - t0 < attack_ms && !died) {
        flood_step(&f);
        if (flood_ms() >= next_probe) {
            flood_probe_once(&h, &during);
            next_probe = flood_ms() + FLOOD_PROBE_MS;
            long rss = flood_rss_kb(h.pid);
            rss_peak = rss > rss_peak ? rss : rss_peak;
            died = waitpid(h.pid, NULL, WNOHANG) == h.pid;
            if (dealt < 0.0 && flood_dealt[kind] && harness_log_has(&h, flood_dealt[kind]))
                dealt = flood_ms() - t0;
        }
    }
    double took = flood_ms() - t0;
    long log_growth = flood_file_size(h.log) - log_before;
    flood_stop(&f);
    cl_close(&flood_watch);
    if (died)
        h.pid = 0;
    /* After the attack: deadlines and timeouts have had time to clear up. */
    double settle_end = flood_ms() + settle_ms;
    while (!died && flood_ms() < settle_end) {
        struct timespec pause = {0, 50 * 1000000L};
        nanosleep(&pause, NULL);
        died = waitpid(h.pid, NULL, WNOHANG) == h.pid;
    }
    long rss_after = died ? 0 : flood_rss_kb(h.pid);

    bench_note(b, "%s: %s, %.1f s", name, flood_what[kind], took / 1e3);
    flood_add(b, name, "alive", died ? 0.0 : 1.0, "",
              "fightd still running after it (1) or not (0)");
    flood_add(b, name, "log_Bps", (double)log_growth / (took / 1e3), "B/s",
              "the log's growth during the attack");
    flood_add(b, name, "log_quiet_Bps", quiet_Bps, "B/s",
              "the same before it: the probes' own lines");
    flood_add(b, name, "rss_before_kb", (double)rss_before, "KiB",
              "fightd's resident memory, before");
    flood_add(b, name, "rss_peak_kb", (double)rss_peak, "KiB", "at its peak during the attack");
    flood_add(b, name, "rss_after_kb", (double)rss_after, "KiB",
              "a while after it (0: fightd died)");
    flood_add(b, name, "connect_quiet_ms", bench_median(quiet.connect, quiet.n), "ms",
              "good client's connect + hello before the attack, median");
    double worst = flood_max(during.connect, during.n);
    flood_add(b, name, "connect_ms", bench_median(during.connect, during.n), "ms",
              "the same during the attack, median (a failure counts 1000)");
    flood_add(b, name, "connect_max_ms", worst, "ms", "the same, worst");
    flood_add(b, name, "list_quiet_ms", bench_median(quiet.list, quiet.n), "ms",
              "good client's list on its connection before the attack, median");
    worst = flood_max(during.list, during.n);
    flood_add(b, name, "list_ms", bench_median(during.list, during.n), "ms",
              "the same during the attack, median (a failure counts 1000)");
    flood_add(b, name, "list_max_ms", worst, "ms", "the same, worst");
    flood_add(b, name, "probes_failed", during.failed, "",
              "probes that failed, of the probes made");
    flood_add(b, name, "probes", during.n, "", "probes made during the attack");
    if (kind == FLOOD_REGISTER)
        flood_add(b, name, "made", f.registered, "", "players the attacker registered");
    if (kind == FLOOD_IDLE)
        flood_add(b, name, "held", f.held, "", "the attacker's connections at most, at once");
    if (flood_dealt[kind])
        flood_add(b, name, "dropped_after_ms", dealt, "ms",
                  "until the log says the attacker was cut off (-1: never)");
    if (!died && harness_stop(&h) != 0)
        bench_note(b, "%s: fightd did not stop cleanly", name);
    if (died)
        harness_kill(&h);
}

static void flood_run(Bench *b)
{
    signal(SIGPIPE, SIG_IGN);
    double attack_ms = b->quick ? 300.0 : 5000.0, settle_ms = b->quick ? 0.0 : 4000.0;
    const char *bin = getenv("FIGHT_FIGHTD");
    bench_note(b, "fightd %s, default limits; attacks from 127.0.0.2 (or .1), probes every %.0f ms",
               bin && bin[0] ? bin : "(this build)", FLOOD_PROBE_MS);
    for (int k = 0; k < FLOOD_KINDS; k++)
        flood_one(b, (FloodKind)k, attack_ms, settle_ms);
}

const BenchGroup bench_group_flood = {
    "flood", "one hostile host: log growth, memory, a good client's latency", flood_run};
