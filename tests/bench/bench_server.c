/* bench_server: fightd on loopback, driven by the real client library: durable
 * saves acknowledged per second (pipelined, so group commit can batch them,
 * beside one save at a time and beside the disk's own fsync rate), the
 * latency of listing with 10,000 stored attacks (beside a request that touches
 * no table), connection setup, and the CPU a live match costs the server per
 * tick with 64 of them on (beside the bare simulation's tick). The server is the real
 * build/bin/fightd, started by the integration tests' harness on a fresh database. */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include "botmatch.h"
#include "cl_net.h"
#include "harness.h"
#include "match_util.h"
#include "rig_file.h"
#include "stock.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define BENCH_SAVE_WINDOW 64 /* saves in flight on the pipelined connection */

static ClNet bench_net;
static int bench_players;

static int bench_fail(const char *what, const Err *e)
{
    fprintf(stderr, "fight-bench server: %s: %s\n", what, e->msg);
    return -1;
}

/* Attack i. Below BENCH_DISTINCT the poses repeat every 50 attacks (so the
 * server's stats memo knows them after the first few); from BENCH_DISTINCT
 * on every attack's poses are its own, never seen before. */
#define BENCH_DISTINCT 1000000
static Attack bench_attack(int i)
{
    Attack a;
    memset(&a, 0, sizeof a);
    snprintf(a.name, sizeof a.name, "bench %d", i);
    a.interp = INTERP_SLERP;
    float twist =
        i < BENCH_DISTINCT ? (float)(i % 50) : -80.0f + (float)(i - BENCH_DISTINCT) * 1e-4f;
    a.start.deg[ARM_UPPER] = vec3_make(150.0f, twist, 0.0f);
    a.start.deg[ARM_LOWER] = vec3_make(90.0f, 0.0f, 0.0f);
    a.end.deg[ARM_UPPER] = vec3_make(40.0f, 0.0f, 10.0f);
    a.end.deg[ARM_LOWER] = vec3_make(10.0f, 0.0f, 0.0f);
    a.end.deg[ARM_HAND] = vec3_make(-30.0f, 0.0f, 0.0f);
    return a;
}

/* Registers a fresh player on c (every run saves as a new one: the store keeps
 * at most DB_MAX_ATTACKS_PER_PLAYER per player). */
static int bench_new_player(ClNet *c)
{
    char name[PROTO_MAX_NAME + 1], server[CL_SERVER_MAX + 1];
    snprintf(name, sizeof name, "bench%d", bench_players++);
    snprintf(server, sizeof server, "%s", c->server);
    ClKey key;
    int64_t id;
    Err e;
    cl_close(c);
    if (cl_cred_new(name, &key))
        return -1;
    int rc = cl_connect(c, server, "fight-bench", 0, &e) || cl_register(c, &key, &id, NULL, &e);
    cl_cred_wipe(&key);
    return rc ? bench_fail("register", &e) : 0;
}

/* n saves (attacks first .. first + n - 1) with up to window in flight;
 * returns the seconds it took. */
static double bench_saves_from(ClNet *c, int first, int n, int window)
{
    int sent = 0, acked = 0;
    double t0 = bench_now_ns();
    Err e;
    while (acked < n) {
        while (sent < n && sent - acked < window) {
            ProtoMsg m;
            memset(&m, 0, sizeof m);
            m.type = PROTO_ATTACK_SAVE;
            m.u.save.privacy = PROTO_PRIVACY_SHARED;
            m.u.save.attack = bench_attack(first + sent);
            if (cl_send(c, &m, &e))
                return bench_fail("send", &e);
            sent++;
        }
        ProtoMsg r;
        if (cl_recv(c, &r, 10000, &e))
            return bench_fail("recv", &e);
        if (r.type != PROTO_ATTACK_SAVED) {
            fprintf(stderr, "fight-bench server: save refused: %s\n", r.u.error.text);
            return -1;
        }
        acked++;
    }
    return (bench_now_ns() - t0) * 1e-9;
}

static double bench_saves(ClNet *c, int n, int window)
{
    return bench_saves_from(c, 0, n, window);
}

/* The disk's own rate of small durable writes: 4 KiB written and fsynced. */
static double bench_fsync_per_s(Bench *b, const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/fsync.bin", dir);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0)
        return 0.0;
    static char block[4096];
    int n = b->quick ? 20 : 200;
    double rates[64];
    int runs = b->runs > 64 ? 64 : b->runs;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < n; i++)
            if (pwrite(fd, block, sizeof block, (off_t)(i % 16) * 4096) < 0 || fsync(fd) != 0)
                break;
        rates[r] = n / ((bench_now_ns() - t0) * 1e-9);
    }
    close(fd);
    unlink(path);
    return bench_median(rates, runs);
}

static double bench_percentile(double *v, int n, double p)
{
    bench_median(v, n); /* sorts */
    int k = (int)(p * (n - 1) + 0.5);
    return v[k < 0 ? 0 : (k >= n ? n - 1 : k)];
}

/* Round-trip times of n requests made by make(i); p50 and p99 in microseconds. */
static int bench_latency(ClNet *c, int n, int list, int64_t max_id, double *p50, double *p99)
{
    double *us = malloc((size_t)n * sizeof *us);
    if (!us)
        return -1;
    uint64_t rng = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < n; i++) {
        ProtoMsg req, reply;
        memset(&req, 0, sizeof req);
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        if (list) {
            req.type = PROTO_ATTACK_LIST;
            req.u.list.which = PROTO_LIST_SHARED;
            req.u.list.after_id = (uint64_t)(rng % (uint64_t)(max_id > 50 ? max_id - 50 : 1));
            req.u.list.limit = PROTO_LIST_MAX;
        } else {
            req.type = PROTO_LOADOUT_GET;
        }
        Err e;
        double t0 = bench_now_ns();
        if (cl_call(c, &req, list ? PROTO_ATTACK_LIST_OK : PROTO_LOADOUT, &reply, &e)) {
            free(us);
            return bench_fail("latency request", &e);
        }
        us[i] = (bench_now_ns() - t0) * 1e-3;
        if (list && reply.u.list_ok.count != PROTO_LIST_MAX) {
            free(us);
            fprintf(stderr, "fight-bench server: a list page held %u attacks\n",
                    reply.u.list_ok.count);
            return -1;
        }
    }
    *p50 = bench_percentile(us, n, 0.50);
    *p99 = bench_percentile(us, n, 0.99);
    free(us);
    return 0;
}

static void server_run(Bench *b)
{
    char dir[512], db[600];
    snprintf(dir, sizeof dir, "%s", FIGHT_TEST_TMP);
    harness_db_path(db, sizeof db, "bench-server.db");
    harness_private_config("bench");
    Harness h;
    /* The load generator is one host that registers a player per run and
     * pipelines thousands of requests: not the abuse the limits are for. */
    static const char *const fast[] = {"--rate",  "1000000",
                                       "--limit", "register_burst=100000",
                                       "--limit", "register_global_per_min=1000000",
                                       "--limit", "log_per_s=1000000",
                                       "--limit", "log_global_per_s=1000000",
                                       NULL};
    if (harness_start(&h, db, fast)) {
        bench_note(b, "fightd did not start: no figures");
        return;
    }
    Err e;
    if (cl_connect(&bench_net, h.server, "fight-bench", 0, &e)) {
        bench_fail("connect", &e);
        harness_kill(&h);
        return;
    }
    int runs = b->runs > 64 ? 64 : b->runs;
    int per_run = b->quick ? 40 : 250;
    bench_note(b,
               "fightd and this client on loopback; %d saves per run, new player each run, "
               "median of %d runs; the database in %s",
               per_run, runs, dir);

    /* Durable saves, pipelined and one at a time. */
    double piped[64], single[64];
    int ok = 1;
    for (int r = 0; r < runs && ok; r++) {
        double s;
        ok = bench_new_player(&bench_net) == 0 &&
             (s = bench_saves(&bench_net, per_run, BENCH_SAVE_WINDOW)) > 0;
        if (ok)
            piped[r] = per_run / s;
    }
    int single_n = b->quick ? 10 : 50;
    for (int r = 0; r < runs && ok; r++) {
        double s;
        ok = bench_new_player(&bench_net) == 0 && (s = bench_saves(&bench_net, single_n, 1)) > 0;
        if (ok)
            single[r] = single_n / s;
    }
    if (!ok) {
        bench_note(b, "a save failed: no figures");
        cl_close(&bench_net);
        harness_kill(&h);
        return;
    }
    bench_add(b, "saves_per_s", bench_median(piped, runs), "/s",
              "durable saves acknowledged, 64 in flight on one connection (group commit)");
    bench_add(b, "saves_one_at_a_time_per_s", bench_median(single, runs), "/s",
              "durable saves acknowledged, one in flight (a commit each)");
    bench_add(b, "disk_fsync_per_s", bench_fsync_per_s(b, dir), "/s",
              "the disk's limit: 4 KiB pwrite + fsync, same folder");

    /* Fill up to 10,000 attacks, then time list pages across them. */
    int target = b->quick ? 600 : 10000;
    int stored = per_run * runs + single_n * runs;
    while (stored < target && ok) {
        int n = target - stored > 250 ? 250 : target - stored;
        ok = bench_new_player(&bench_net) == 0 && bench_saves(&bench_net, n, BENCH_SAVE_WINDOW) > 0;
        stored += n;
    }
    /* A player with no attacks of their own sees every stored one as shared. */
    ok = ok && bench_new_player(&bench_net) == 0;
    int lists = b->quick ? 100 : 1000;
    double l50[64], l99[64], n50[64], n99[64];
    for (int r = 0; r < runs && ok; r++)
        ok = bench_latency(&bench_net, lists, 1, stored, &l50[r], &l99[r]) == 0 &&
             bench_latency(&bench_net, lists, 0, stored, &n50[r], &n99[r]) == 0;
    if (ok) {
        bench_note(b, "%d attacks stored; %d requests per run, one in flight", stored, lists);
        bench_add(b, "list_p50_us", bench_median(l50, runs), "us",
                  "list a page of 50 shared attacks at a random offset, median");
        bench_add(b, "list_p99_us", bench_median(l99, runs), "us", "the same, 99th percentile");
        bench_add(b, "rtt_p50_us", bench_median(n50, runs), "us",
                  "loadout_get (one tiny read), median: the round-trip floor");
        bench_add(b, "rtt_p99_us", bench_median(n99, runs), "us", "the same, 99th percentile");
    }
    /* A page whose 50 attacks fightd has not derived the stats of yet: a new
     * player's own, saved just before with poses of their own, listed once. */
    double cold[64];
    for (int r = 0; r < runs && ok; r++) {
        ok = bench_new_player(&bench_net) == 0 &&
             bench_saves_from(&bench_net, BENCH_DISTINCT + r * PROTO_LIST_MAX, PROTO_LIST_MAX,
                              BENCH_SAVE_WINDOW) > 0;
        ProtoMsg req, reply;
        memset(&req, 0, sizeof req);
        req.type = PROTO_ATTACK_LIST;
        req.u.list.which = PROTO_LIST_MINE;
        req.u.list.limit = PROTO_LIST_MAX;
        double t0 = bench_now_ns();
        ok = ok && cl_call(&bench_net, &req, PROTO_ATTACK_LIST_OK, &reply, &e) == 0 &&
             reply.u.list_ok.count == PROTO_LIST_MAX;
        cold[r] = (bench_now_ns() - t0) * 1e-3;
    }
    if (ok)
        bench_add(b, "list_cold_us", bench_median(cold, runs), "us",
                  "list a page of 50 attacks whose stats the server derives now (not memoised)");
    cl_close(&bench_net);
    if (!ok) {
        bench_note(b, "a list failed: no further figures");
        harness_kill(&h);
        return;
    }

    /* Connection setup: ENet connect + hello, and + login. */
    int connects = b->quick ? 5 : 30;
    double conn[64], login[64];
    static ClNet c;
    ClKey key;
    int64_t player = 0;
    if (cl_cred_new("bench connect", &key) || cl_connect(&c, h.server, "fight-bench", 0, &e) ||
        cl_register(&c, &key, &player, NULL, &e)) {
        bench_fail("register", &e);
        ok = 0;
    }
    cl_close(&c);
    for (int r = 0; r < runs && ok; r++) {
        double t[64], tl[64];
        int n = connects > 64 ? 64 : connects;
        for (int i = 0; i < n && ok; i++) {
            double t0 = bench_now_ns();
            ok = cl_connect(&c, h.server, "fight-bench", 0, &e) == 0;
            t[i] = (bench_now_ns() - t0) * 1e-3;
            ok = ok && cl_login(&c, &key, &player, &e) == 0;
            tl[i] = (bench_now_ns() - t0) * 1e-3;
            cl_close(&c);
        }
        conn[r] = bench_median(t, n);
        login[r] = bench_median(tl, n);
    }
    cl_cred_wipe(&key);
    if (ok) {
        bench_add(b, "connect_us", bench_median(conn, runs), "us",
                  "ENet connect + hello/hello_ok, median");
        bench_add(b, "connect_login_us", bench_median(login, runs), "us",
                  "connect + hello + login, median");
    } else {
        bench_fail("connect or login", &e);
    }
    if (harness_stop(&h) != 0)
        bench_note(b, "fightd did not stop cleanly");
}

/* ---- matches: the server's CPU per live match per tick ---- */

#define BENCH_MATCHES 64
#define BENCH_FIGHTERS (2 * BENCH_MATCHES)

/* CPU seconds fightd (every thread of it) has used: /proc/PID/task/N/schedstat
 * counts each thread's time on a CPU in nanoseconds. */
static double bench_cpu_s(pid_t pid)
{
    char dir[64];
    snprintf(dir, sizeof dir, "/proc/%ld/task", (long)pid);
    DIR *d = opendir(dir);
    if (!d)
        return -1.0;
    double total = 0.0;
    struct dirent *de;
    while ((de = readdir(d))) {
        if (de->d_name[0] == '.')
            continue;
        char path[400];
        snprintf(path, sizeof path, "%s/%.255s/schedstat", dir, de->d_name);
        FILE *f = fopen(path, "r");
        unsigned long long ns = 0;
        if (f && fscanf(f, "%llu", &ns) == 1)
            total += (double)ns * 1e-9;
        if (f)
            fclose(f);
    }
    closedir(d);
    return total;
}

static MuFighter bench_fighter[BENCH_FIGHTERS];
static MuScript bench_script[BENCH_FIGHTERS];

static int bench_all_live(void *ctx)
{
    (void)ctx;
    for (int i = 0; i < BENCH_FIGHTERS; i++) {
        const ClSnapshot *s = cl_match_snapshot(&bench_fighter[i].net, 0);
        if (cl_match(&bench_fighter[i].net)->phase != CL_MATCH_LIVE || !s || s->tick < 30)
            return 0;
    }
    return 1;
}

/* The match ticks fightd has stepped so far, over every match: the newest
 * tick each fighter has seen, kept once its match is over (a random bot can
 * KO the other before the 99 seconds are up, and a match that ended must not
 * count as still stepping), summed and halved (two fighters see each
 * match). */
static double bench_ticks_stepped(void)
{
    static uint32_t newest[BENCH_FIGHTERS];
    uint64_t sum = 0;
    for (int i = 0; i < BENCH_FIGHTERS; i++) {
        const ClSnapshot *s = cl_match_snapshot(&bench_fighter[i].net, 0);
        if (s && s->tick > newest[i])
            newest[i] = s->tick;
        sum += newest[i];
    }
    return (double)sum / 2.0;
}

/* The bare simulation's cost of one tick, and what the server adds to it
 * besides the network (the replay's record, the hash and the snapshot's
 * serialised state), microseconds, over a recorded match's inputs. */
static void bench_sim_tick(Bench *b, double *bare_us, double *server_us)
{
    static MatchSetup setup;
    static Replay replay, rec;
    static ScriptProgram bots[2];
    Rig rig;
    Loadout lo[2];
    Err e;
    *bare_us = *server_us = 0.0;
    if (rig_load_builtin(&rig, &e) || stock_loadout(&rig, &lo[0], &e) ||
        stock_bot_compile("random", &bots[0], &e) || stock_bot_compile("counter", &bots[1], &e))
        return;
    lo[1] = lo[0];
    MatchOptions o = {1, 99 * RULES_TICK_HZ, 0, 11};
    if (match_setup(&setup, &rig, lo, &o, &e))
        return;
    const ScriptProgram *pair[2] = {&bots[0], &bots[1]};
    MatchState st;
    botmatch_play(&setup, pair, &st, &replay, NULL);
    int runs = b->quick ? 1 : b->runs;
    double bare[1000], full[1000];
    static uint8_t bytes[MATCH_STATE_BYTES];
    for (int r = 0; r < runs && r < 1000; r++) {
        double t0 = bench_now_ns();
        match_start(&setup, &st);
        for (uint32_t t = 0; t < replay.ticks; t++)
            match_step(&setup, &st, replay.input[t], NULL);
        bare[r] = (bench_now_ns() - t0) * 1e-3 / replay.ticks;
        bench_consume(&st, sizeof st);
        uint64_t h = 0;
        t0 = bench_now_ns();
        match_start(&setup, &st);
        replay_begin(&rec, &setup);
        for (uint32_t t = 0; t < replay.ticks; t++) {
            match_step(&setup, &st, replay.input[t], NULL);
            replay_record(&rec, replay.input[t], &st);
            h ^= match_hash(&st);
            match_serialize(&st, bytes);
        }
        full[r] = (bench_now_ns() - t0) * 1e-3 / replay.ticks;
        bench_consume(&h, sizeof h);
        bench_consume(bytes, sizeof bytes);
    }
    *bare_us = bench_median(bare, runs);
    *server_us = bench_median(full, runs);
}

static void server_matches(Bench *b)
{
    char db[600];
    harness_db_path(db, sizeof db, "bench-matches.db");
    Harness h;
    static const char *const args[] = {"--limit", "peers=256",
                                       "--limit", "per_address=256",
                                       "--limit", "register_burst=100000",
                                       "--limit", "register_global_per_min=1000000",
                                       "--limit", "log_per_s=1000000",
                                       "--limit", "log_global_per_s=1000000",
                                       NULL};
    if (harness_start(&h, db, args)) {
        bench_note(b, "fightd did not start: no match figures");
        return;
    }
    /* The stock defensive script on both sides: it swings only at a swing,
     * so no match ends by KO and all 64 stay live for every window (with the
     * random script matches ended by KO during the windows, and the server's
     * fixed costs were shared by fewer). The traffic is the same: an input
     * each way and a snapshot to both, every tick; what the simulation costs
     * in a fight with hits is sim_tick_server_us. */
    static ScriptProgram live_bot;
    Err e;
    if (stock_bot_compile("defensive", &live_bot, &e)) {
        harness_kill(&h);
        return;
    }
    MuFighter *all[BENCH_FIGHTERS];
    for (int i = 0; i < BENCH_FIGHTERS; i++) {
        char name[32];
        snprintf(name, sizeof name, "bench fighter %d", i);
        all[i] = &bench_fighter[i];
        mu_player(&bench_fighter[i], h.server, NULL, name);
        bench_script[i] = (MuScript){&live_bot, {0}, &bench_fighter[i].net, 0};
        bench_fighter[i].input = mu_input_script;
        bench_fighter[i].ctx = &bench_script[i];
    }
    /* Pairs in order: 64 matches of one 99-second round, on at once. */
    for (int i = 0; i < BENCH_FIGHTERS; i++)
        if (mu_queue(&bench_fighter[i], PROTO_QUEUE_PLAYER, NULL, 1, 99, &e)) {
            bench_fail("queue", &e);
            harness_kill(&h);
            return;
        }
    if (!mu_until(all, BENCH_FIGHTERS, bench_all_live, NULL, 10000)) {
        bench_note(b, "the 64 matches did not all begin: no match figures");
        harness_kill(&h);
        return;
    }
    int runs = b->quick ? 1 : (b->runs > 9 ? 9 : b->runs);
    int window_ms = b->quick ? 300 : 2000;
    double per[16];
    for (int r = 0; r < runs; r++) {
        double t0 = bench_ticks_stepped();
        double c0 = bench_cpu_s(h.pid);
        mu_until(all, BENCH_FIGHTERS, NULL, NULL, window_ms);
        double c1 = bench_cpu_s(h.pid);
        double t1 = bench_ticks_stepped();
        if (t1 <= t0 || c0 < 0.0) {
            bench_note(b, "no match stepped in a window, or fightd's CPU unreadable: no match "
                          "figures");
            harness_kill(&h);
            return;
        }
        per[r] = (c1 - c0) * 1e6 / (t1 - t0);
    }
    double bare_us, server_us;
    bench_sim_tick(b, &bare_us, &server_us);
    bench_note(b,
               "%d matches of two clients each (the stock defensive script, one 99-second "
               "round), fightd's CPU over %d windows of %d ms while they ran, by "
               "/proc/PID/task/*/schedstat",
               BENCH_MATCHES, runs, window_ms);
    bench_add(b, "match_tick_us", bench_median(per, runs), "us",
              "fightd's CPU per live match per tick: its two inputs in, the step, the replay, "
              "the snapshot out to both (target 16)");
    bench_add(b, "sim_tick_us", bare_us, "us", "the bare match_step of one tick, in-process");
    bench_add(b, "sim_tick_server_us", server_us, "us",
              "match_step + replay_record + match_hash + match_serialize: the tick without "
              "the network");
    for (int i = 0; i < BENCH_FIGHTERS; i++)
        cl_close(&bench_fighter[i].net);
    harness_stop(&h);
}

static void server_group(Bench *b)
{
    server_run(b);
    server_matches(b);
}

const BenchGroup bench_group_server = {
    "server", "fightd on loopback: durable saves/s, list latency, connects, match ticks",
    server_group};
