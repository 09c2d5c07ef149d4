/* bench_server: fightd on loopback, driven by the real client library: durable
 * saves acknowledged per second (pipelined, so group commit can batch them,
 * beside one save at a time and beside the disk's own fsync rate), the
 * latency of listing with 10,000 stored attacks (beside a request that touches
 * no table), connection setup, and the CPU a live match costs the server per
 * tick with 64 of them on (beside the bare simulation's tick), and what sealing one
 * message costs (beside copying it). The server is the real build/bin/fightd, started
 * by the integration tests' harness on a fresh database. */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include "sim/botmatch.h"
#include "net/cl_net.h"
#include "harness.h"
#include "match_util.h"
#include "io/rig_file.h"
#include "io/stock.h"

#include <dirent.h>
#include <sodium.h>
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

/* The load generator is one host that registers a player per run and
 * pipelines thousands of requests: not the abuse the limits are for. */
static const char *const bench_fast[] = {"--rate",  "1000000",
                                         "--limit", "register_burst=100000",
                                         "--limit", "register_global_per_min=1000000",
                                         "--limit", "log_per_s=1000000",
                                         "--limit", "log_global_per_s=1000000",
                                         NULL};

/* The round trip sealed and unsealed, on one fightd-bench (fightd, and
 * unsealed sessions offered): two connections, the same requests, in
 * alternate runs. */
static void server_rtt_peer(Bench *b)
{
    char db[600];
    harness_db_path(db, sizeof db, "bench-rtt.db");
    Harness h;
    setenv("FIGHT_FIGHTD", FIGHT_BIN_DIR "/fightd-bench", 1);
    int bad = harness_start(&h, db, bench_fast);
    unsetenv("FIGHT_FIGHTD");
    if (bad) {
        bench_note(b, "fightd-bench did not start: no sealed and unsealed round trips");
        return;
    }
    static ClNet sealed, unsealed;
    Err e;
    int ok = cl_connect(&sealed, h.server, "fight-bench", 0, &e) == 0 &&
             cl_account(&sealed, "rtt sealed", NULL, &e) == 0 &&
             cl_connect(&unsealed, h.server, "fight-bench", 0, &e) == 0;
    if (ok) {
        unsealed.cipher_wish = SEAL_NONE;
        ok = cl_account(&unsealed, "rtt unsealed", NULL, &e) == 0 &&
             unsealed.seal.cipher == SEAL_NONE;
    }
    int runs = b->runs > 64 ? 64 : b->runs;
    int n = b->quick ? 100 : 1000;
    double s50[64], s99[64], u50[64], u99[64];
    for (int r = 0; r < runs && ok; r++)
        ok = bench_latency(&sealed, n, 0, 0, &s50[r], &s99[r]) == 0 &&
             bench_latency(&unsealed, n, 0, 0, &u50[r], &u99[r]) == 0;
    if (ok) {
        bench_note(b, "one fightd-bench, two connections, %d loadout_get per run, alternate runs",
                   n);
        char label[BENCH_LABEL_MAX];
        snprintf(label, sizeof label, "loadout_get round trip, sealed with %s, median",
                 seal_cipher_name(sealed.seal.cipher));
        bench_add(b, "rtt_sealed_p50_us", bench_median(s50, runs), "us", label);
        bench_add(b, "rtt_unsealed_p50_us", bench_median(u50, runs), "us",
                  "the same, unsealed: the peer");
        double ratio[64];
        for (int r = 0; r < runs; r++)
            ratio[r] = s50[r] / u50[r];
        bench_add(b, "rtt_sealed_over_unsealed", bench_median(ratio, runs), "x",
                  "sealed p50 / unsealed p50 of each pair of runs, median");
    } else {
        bench_fail("sealed and unsealed round trips", &e);
    }
    cl_close(&sealed);
    cl_close(&unsealed);
    harness_stop(&h);
}

static void server_run(Bench *b)
{
    char dir[512], db[600];
    snprintf(dir, sizeof dir, "%s", FIGHT_TEST_TMP);
    harness_db_path(db, sizeof db, "bench-server.db");
    harness_private_config("bench");
    Harness h;
    if (harness_start(&h, db, bench_fast)) {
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
static MuFighter *bench_all[BENCH_FIGHTERS];
static uint32_t bench_newest[BENCH_FIGHTERS]; /* the newest tick each fighter has seen */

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
    uint64_t sum = 0;
    for (int i = 0; i < BENCH_FIGHTERS; i++) {
        const ClSnapshot *s = cl_match_snapshot(&bench_fighter[i].net, 0);
        if (s && s->tick > bench_newest[i])
            bench_newest[i] = s->tick;
        sum += bench_newest[i];
    }
    return (double)sum / 2.0;
}

/* Starts fightd (or another build: FIGHT_BIN_DIR "/fightd-bench") for the
 * matches on a database of its own. */
static int bench_match_server(Harness *h, const char *fightd, const char *db_name)
{
    static const char *const args[] = {"--limit", "peers=256",
                                       "--limit", "per_address=256",
                                       "--limit", "register_burst=100000",
                                       "--limit", "register_global_per_min=1000000",
                                       "--limit", "log_per_s=1000000",
                                       "--limit", "log_global_per_s=1000000",
                                       NULL};
    char db[600];
    harness_db_path(db, sizeof db, db_name);
    if (fightd)
        setenv("FIGHT_FIGHTD", fightd, 1);
    int rc = harness_start(h, db, args);
    unsetenv("FIGHT_FIGHTD");
    return rc;
}

/* The 128 fighters connect to server, log in asking for cipher wish (0: the
 * fastest), and pair up in 64 matches of one 99-second round; 0 once all are
 * live, or -1 with a note. The stock defensive script on both sides: it
 * swings only at a swing, so no match ends by KO and all 64 stay live for
 * every window (with the random script matches ended by KO during the
 * windows, and the server's fixed costs were shared by fewer). The traffic is
 * the same: an input each way and a snapshot to both, every tick; what the
 * simulation costs in a fight with hits is sim_tick_server_us. */
static int bench_matches_begin(Bench *b, const char *server, int wish)
{
    static ScriptProgram live_bot;
    Err e;
    if (stock_bot_compile("defensive", &live_bot, &e))
        return -1;
    for (int i = 0; i < BENCH_FIGHTERS; i++) {
        char name[32];
        snprintf(name, sizeof name, "bench fighter %d", i);
        bench_all[i] = &bench_fighter[i];
        bench_newest[i] = 0;
        mu_player_with(&bench_fighter[i], server, NULL, name, wish);
        if (wish && bench_fighter[i].net.seal.cipher != wish) {
            bench_note(b, "%s sealed with %s, not %s: no match figures", server,
                       seal_cipher_name(bench_fighter[i].net.seal.cipher), seal_cipher_name(wish));
            return -1;
        }
        bench_script[i] = (MuScript){&live_bot, {0}, &bench_fighter[i].net, 0};
        bench_fighter[i].input = mu_input_script;
        bench_fighter[i].ctx = &bench_script[i];
    }
    for (int i = 0; i < BENCH_FIGHTERS; i++)
        if (mu_queue(&bench_fighter[i], PROTO_QUEUE_PLAYER, NULL, 1, 99, &e)) {
            bench_note(b, "a queue failed: %s", e.msg);
            return -1;
        }
    if (!mu_until(bench_all, BENCH_FIGHTERS, bench_all_live, NULL, 15000)) {
        bench_note(b, "the %d matches did not all begin: no match figures", BENCH_MATCHES);
        return -1;
    }
    return 0;
}

/* fightd's CPU (every thread) per match tick stepped over one window of
 * window_ms, microseconds; -1 with a note when none was stepped. */
static double bench_match_window(Bench *b, pid_t pid, int window_ms)
{
    double t0 = bench_ticks_stepped(), c0 = bench_cpu_s(pid);
    mu_until(bench_all, BENCH_FIGHTERS, NULL, NULL, window_ms);
    double c1 = bench_cpu_s(pid), t1 = bench_ticks_stepped();
    if (t1 <= t0 || c0 < 0.0) {
        bench_note(b, "no match stepped in a window, or fightd's CPU unreadable: no match "
                      "figures");
        return -1.0;
    }
    return (c1 - c0) * 1e6 / (t1 - t0);
}

/* Every fighter concedes; once each has its match_end (the matches stored,
 * so the storage thread is done with them) they close. */
static void bench_matches_end(void)
{
    Err e;
    for (int i = 0; i < BENCH_FIGHTERS; i++)
        cl_leave(&bench_fighter[i].net, &e);
    mu_drive(bench_all, BENCH_FIGHTERS, 15000);
    for (int i = 0; i < BENCH_FIGHTERS; i++)
        cl_close(&bench_fighter[i].net);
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
    int runs = b->quick ? 1 : (b->runs > 9 ? 9 : b->runs);
    int window_ms = b->quick ? 300 : 2000;
    Harness h;
    if (bench_match_server(&h, NULL, "bench-matches.db")) {
        bench_note(b, "fightd did not start: no match figures");
        return;
    }
    double per[16];
    int ok = bench_matches_begin(b, h.server, 0) == 0;
    for (int r = 0; r < runs && ok; r++)
        ok = (per[r] = bench_match_window(b, h.pid, window_ms)) >= 0.0;
    bench_matches_end();
    harness_stop(&h);
    if (!ok)
        return;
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
}

/* What sealing costs a match: one fightd-bench (fightd, and unsealed
 * sessions offered), the same 64 matches in phases that take turns by the
 * fighters' cipher: AES-256-GCM (what a client with AES-NI takes),
 * ChaCha20-Poly1305, none (the peer). Each phase's fighters log in asking
 * for it, play, are measured over one window as match_tick_us is, concede
 * and close; the turns rotate so that no cipher always comes first. */
static void server_seal_matches(Bench *b)
{
    int runs = b->quick ? 1 : (b->runs > 9 ? 9 : b->runs);
    int window_ms = b->quick ? 300 : 2000;
    Harness h;
    if (bench_match_server(&h, FIGHT_BIN_DIR "/fightd-bench", "bench-seal-matches.db")) {
        bench_note(b, "fightd-bench did not start: no sealed and unsealed match figures");
        return;
    }
    static const int turn[3] = {SEAL_AES256_GCM, SEAL_CHACHA20_POLY1305, SEAL_NONE};
    int has_aes = (seal_ciphers() & SEAL_AES256_GCM) != 0;
    double per[3][16];
    int ok = 1;
    for (int r = 0; r < runs && ok; r++)
        for (int k = 0; k < 3 && ok; k++) {
            int c = (k + r) % 3;
            if (turn[c] == SEAL_AES256_GCM && !has_aes) {
                per[c][r] = 0.0;
                continue;
            }
            ok = bench_matches_begin(b, h.server, turn[c]) == 0 &&
                 (per[c][r] = bench_match_window(b, h.pid, window_ms)) >= 0.0;
            bench_matches_end();
        }
    harness_stop(&h);
    if (!ok)
        return;
    bench_note(b,
               "one fightd-bench, %d matches at a time, %d phases of each cipher in turn, a "
               "window of %d ms each%s",
               BENCH_MATCHES, runs, window_ms, has_aes ? "" : "; no AES-NI here: no AES figure");
    /* Each turn's three phases are minutes apart at most: their ratios
     * leave out what the machine's load did between turns. */
    double aes_ratio[16], chacha_ratio[16];
    for (int r = 0; r < runs; r++) {
        aes_ratio[r] = per[0][r] / per[2][r];
        chacha_ratio[r] = per[1][r] / per[2][r];
    }
    if (has_aes)
        bench_add(b, "match_tick_aes_us", bench_median(per[0], runs), "us",
                  "fightd's CPU per live match per tick, sealed with AES-256-GCM (what fight picks)");
    bench_add(b, "match_tick_chacha_us", bench_median(per[1], runs), "us",
              "the same, sealed with ChaCha20-Poly1305 (a CPU without AES-NI)");
    bench_add(b, "match_tick_unsealed_us", bench_median(per[2], runs), "us",
              "the same, unsealed: the peer");
    if (has_aes)
        bench_add(b, "match_tick_aes_over_unsealed", bench_median(aes_ratio, runs), "x",
                  "AES-256-GCM / unsealed of each turn, median");
    bench_add(b, "match_tick_chacha_over_unsealed", bench_median(chacha_ratio, runs), "x",
              "ChaCha20-Poly1305 / unsealed of each turn, median");
}

/* ---- what sealing costs one message ---- */

/* Nanoseconds per seal_wrap + seal_open of msg on the tick channel (peer 0:
 * the same bytes copied there and back instead, what any packet costs). */
static double bench_seal_ns(Bench *b, Seal *from, Seal *to, const uint8_t *msg, size_t len,
                            int peer)
{
    static uint8_t env[PROTO_MAX_MESSAGE + SEAL_OVERHEAD], back[PROTO_MAX_MESSAGE];
    int n = b->quick ? 2000 : 200000;
    int runs = b->quick ? 1 : (b->runs > 64 ? 64 : b->runs);
    double per[64];
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now_ns();
        for (int i = 0; i < n; i++) {
            if (peer) {
                memcpy(env, msg, len);
                memcpy(back, env, len);
                bench_consume(back, 1);
                continue;
            }
            size_t sealed = seal_wrap(from, PROTO_CHANNEL_TICK, msg, len, env, sizeof env);
            size_t opened = 0;
            if (seal_open(to, PROTO_CHANNEL_TICK, env, sealed, &opened) != SEAL_OK)
                return -1.0;
            bench_consume(env, 1);
        }
        per[r] = (bench_now_ns() - t0) / n;
    }
    return bench_median(per, runs);
}

static void server_seal(Bench *b)
{
    if (sodium_init() < 0) /* it picks the CPU's fastest code for each cipher */
        return;
    static ProtoMsg m;
    static uint8_t snap[PROTO_MAX_MESSAGE], input[64];
    size_t snap_len = 0, input_len = 0;
    Err e;
    memset(&m, 0, sizeof m);
    m.type = PROTO_SNAPSHOT;
    m.u.snapshot.match_id = 1;
    for (size_t i = 0; i < PROTO_STATE_BYTES; i++)
        m.u.snapshot.state[i] = (uint8_t)(i * 31);
    if (proto_encode(&m, snap, sizeof snap, &snap_len, &e))
        return;
    memset(&m, 0, sizeof m);
    m.type = PROTO_INPUT;
    m.u.input.match_id = 1;
    m.u.input.count = PROTO_INPUT_HISTORY;
    if (proto_encode(&m, input, sizeof input, &input_len, &e))
        return;
    bench_note(b, "one message sealed and opened in-process, a snapshot of %zu bytes and an input "
                  "of %zu",
               snap_len, input_len);
    static const struct {
        int cipher;
        const char *snap_key, *input_key;
    } row[] = {{SEAL_AES256_GCM, "seal_snapshot_aes_ns", "seal_input_aes_ns"},
               {SEAL_CHACHA20_POLY1305, "seal_snapshot_chacha_ns", "seal_input_chacha_ns"}};
    for (size_t k = 0; k < sizeof row / sizeof row[0]; k++) {
        if (!(seal_ciphers() & (unsigned)row[k].cipher))
            continue;
        SealKx ck, sk;
        Seal client, server;
        seal_kx_new(&ck);
        seal_kx_new(&sk);
        int bad = seal_start(&client, SEAL_CLIENT, row[k].cipher, &ck, sk.public_key, &e) ||
                  seal_start(&server, SEAL_SERVER, row[k].cipher, &sk, ck.public_key, &e);
        seal_kx_wipe(&ck);
        seal_kx_wipe(&sk);
        if (bad)
            return;
        client.state = SEAL_ON; /* as after the login's answer */
        char label[BENCH_LABEL_MAX];
        snprintf(label, sizeof label,
                 "seal_wrap + seal_open of a snapshot, %s (fightd seals one per receiver a tick)",
                 seal_cipher_name(row[k].cipher));
        bench_add(b, row[k].snap_key, bench_seal_ns(b, &server, &client, snap, snap_len, 0), "ns",
                  label);
        snprintf(label, sizeof label,
                 "seal_wrap + seal_open of an input, %s (one per fighter a tick)",
                 seal_cipher_name(row[k].cipher));
        bench_add(b, row[k].input_key, bench_seal_ns(b, &client, &server, input, input_len, 0),
                  "ns", label);
        if (k + 1 == sizeof row / sizeof row[0])
            bench_add(b, "copy_snapshot_ns", bench_seal_ns(b, &server, &client, snap, snap_len, 1),
                      "ns", "the snapshot's bytes copied there and back instead: the peer");
        seal_wipe(&client);
        seal_wipe(&server);
    }
}

static void server_group(Bench *b)
{
    server_seal(b);
    server_run(b);
    server_rtt_peer(b);
    server_matches(b);
    server_seal_matches(b);
}

const BenchGroup bench_group_server = {
    "server", "fightd on loopback: durable saves/s, list latency, connects, match ticks",
    server_group};
