/* test_flood: one hostile host against the real fightd, and a good client that
 * must still be served within a few seconds after (or during) each attack.
 *
 * Each case starts its own fightd (its own knobs, a fresh database, a fresh
 * log) and registers the good client first. The attacks: datagrams over
 * ENet's MTU, a connect from source port 0 (raw socket), 128 connections that
 * never say hello (from one address, then from eight), a household (16
 * silent connections and a good client from one address; 16 logged-in ones
 * and a 17th), 200 connects that
 * vanish (from one address, then from 200), a request flood, a reader that
 * never reads, a registration flood, one connection registering again and
 * again, log injection, and the hello and login deadlines. "One host" is an
 * address of its own on loopback (127.0.0.2 and up), as it would be on a
 * network; the good client is 127.0.0.1. */
#define _GNU_SOURCE /* unshare, CLONE_NEW* */
#include "test_util.h"

#include "net/cl_net.h"
#include "flood.h"
#include "harness.h"
#include "base/mem.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define GOOD_NAME "good client"
#define SERVER_SLOTS 128        /* sv.h's SV_MAX_PEERS */
#define SERVED_WITHIN_MS 5000.0 /* "a few seconds", generous for a loaded machine */

static ClNet good;
static Harness *running; /* killed by the teardown if a case fails midway */

static void start(Harness *h, const char *name, const char *const *extra)
{
    char db[512];
    harness_private_config(name);
    if (harness_start(h, harness_db_path(db, sizeof db, name), extra))
        fail_msg("fightd did not start for %s", name);
    running = h;
}

static int teardown(void **state)
{
    (void)state;
    if (running)
        harness_kill(running);
    running = NULL;
    return 0;
}

/* Connects, logs in (registering the first time) and lists: the whole round a
 * player makes. Returns the milliseconds it took, or fails the test. */
static double good_round(const Harness *h, const char *after)
{
    double t0 = flood_ms();
    Err e;
    if (cl_connect(&good, h->server, "test_flood", 0, &e))
        fail_msg("after %s the good client could not connect: %s", after, e.msg);
    if (cl_account(&good, GOOD_NAME, NULL, &e))
        fail_msg("after %s the good client could not log in: %s", after, e.msg);
    ProtoAttackListOk page;
    if (cl_attack_list(&good, PROTO_LIST_MINE, 0, 10, &page, &e))
        fail_msg("after %s the good client's list failed: %s", after, e.msg);
    double took = flood_ms() - t0;
    cl_close(&good);
    if (took > SERVED_WITHIN_MS)
        fail_msg("after %s the good client took %.0f ms to be served", after, took);
    return took;
}

static int alive(const Harness *h)
{
    return h->pid > 0 && waitpid(h->pid, NULL, WNOHANG) == 0;
}

static void stop(Harness *h)
{
    assert_true(alive(h));
    running = NULL;
    assert_int_equal(harness_stop(h), 0);
}

/* Polls the log for text for up to ms. */
static int log_within(const Harness *h, const char *text, int ms)
{
    double end = flood_ms() + ms;
    do {
        if (harness_log_has(h, text))
            return 1;
        struct timespec pause = {0, 20 * 1000000L};
        nanosleep(&pause, NULL);
    } while (flood_ms() < end);
    return 0;
}

static void test_oversized_datagrams(void **state)
{
    (void)state;
    Harness h;
    start(&h, "oversized", NULL);
    good_round(&h, "starting");
    /* python3 -c "import socket;socket.socket(2,2).sendto(b'x'*4097,('127.0.0.1',PORT))" */
    assert_int_equal(flood_datagrams(h.port, 4097, 500), 500);
    assert_true(flood_datagrams(h.port, 65000, 50) > 0);
    good_round(&h, "550 datagrams over ENet's MTU");
    assert_true(alive(&h));
    assert_true(harness_log_has(&h, "over ENet's 4096-byte limit, dropped; serving on"));
    /* Logged once a second at most; the summary counts the rest. */
    assert_true(test_count_lines(h.log, "network error (") <= 5);
    assert_true(log_within(&h, "network errors not logged", 4000));
    stop(&h);
}

/* The port-0 case proper, without cmocka (it may run in a child): NULL when
 * all went well, else what went wrong (in why, of size ERR_MSG_MAX + 64). */
static const char *port_zero_case(char *why)
{
    Harness h;
    char db[512];
    if (harness_start(&h, harness_db_path(db, sizeof db, "port0.db"), NULL))
        return "fightd did not start";
    uint8_t connect[512];
    size_t len = flood_connect_datagram(connect, sizeof connect);
    const char *fail = NULL;
    Err e;
    if (len == 0) {
        fail = "no ENet connect datagram was captured";
    } else if (flood_send_from_port0(h.port, connect, len, 20) <= 0) {
        fail = "the raw socket sent nothing";
    } else if (!log_within(&h, "dropped a datagram from port 0", 3000)) {
        fail = "the log does not say the datagram from port 0 was dropped";
    } else if (cl_connect(&good, h.server, "test_flood", 0, &e)) {
        snprintf(why, ERR_MSG_MAX + 64, "the good client could not connect: %s", e.msg);
        fail = why;
    } else {
        cl_close(&good);
        if (!alive(&h))
            fail = "fightd died";
    }
    if (harness_stop(&h) != 0 && !fail)
        fail = "fightd did not stop cleanly";
    return fail;
}

/* Raw sockets need CAP_NET_RAW: root has it; anyone else gets it inside a
 * user namespace with its own network namespace (its own loopback, brought up
 * here), where the whole case runs in a child. */
static int bring_up_loopback(void)
{
    int fd = socket(AF_INET, SOCK_DGRAM, 0);
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "lo");
    int ok = fd >= 0 && ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 &&
             (ifr.ifr_flags |= IFF_UP, ioctl(fd, SIOCSIFFLAGS, &ifr) == 0);
    if (fd >= 0)
        close(fd);
    return ok ? 0 : -1;
}

static int write_proc(const char *path, const char *text)
{
    int fd = open(path, O_WRONLY);
    if (fd < 0)
        return -1;
    ssize_t n = write(fd, text, strlen(text));
    close(fd);
    return n == (ssize_t)strlen(text) ? 0 : -1;
}

#define NO_NAMESPACE 3 /* the child's exit status when it cannot make one */

/* The user is root of the new namespace; groups cannot be changed in it. */
static int map_user(uid_t uid, gid_t gid)
{
    char map[64];
    snprintf(map, sizeof map, "0 %ld 1", (long)uid);
    if (write_proc("/proc/self/uid_map", map) || write_proc("/proc/self/setgroups", "deny"))
        return -1;
    snprintf(map, sizeof map, "0 %ld 1", (long)gid);
    return write_proc("/proc/self/gid_map", map);
}

static void test_port_zero(void **state)
{
    (void)state;
    char why[ERR_MSG_MAX + 64];
    harness_private_config("port0");
    if (geteuid() == 0) {
        const char *fail = port_zero_case(why);
        if (fail)
            fail_msg("a connect from port 0: %s", fail);
        printf("test_port_zero: ran as root\n");
        return;
    }
    int pipefd[2];
    assert_int_equal(pipe(pipefd), 0);
    uid_t uid = getuid();
    gid_t gid = getgid();
    fflush(NULL);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        close(pipefd[0]);
        const char *fail = NULL;
        if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0)
            _exit(NO_NAMESPACE);
        if (map_user(uid, gid))
            fail = "cannot map the user into the namespace";
        else if (bring_up_loopback())
            fail = "cannot bring up the namespace's loopback";
        else
            fail = port_zero_case(why);
        if (fail && write(pipefd[1], fail, strlen(fail)) < 0)
            _exit(2);
        _exit(fail ? 1 : 0);
    }
    close(pipefd[1]);
    char msg[512] = "";
    ssize_t n = read(pipefd[0], msg, sizeof msg - 1);
    msg[n > 0 ? n : 0] = '\0';
    close(pipefd[0]);
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    if (WIFEXITED(status) && WEXITSTATUS(status) == NO_NAMESPACE) {
        /* Not root, and no user namespace (a chroot, a container, or
         * kernel.unprivileged_userns_clone = 0): nothing here can send from
         * port 0, so there is nothing to test. Said, not hidden. */
        printf("test_port_zero: NOT RUN: a datagram from port 0 needs root or a user namespace, "
               "and neither is available here\n");
        return;
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fail_msg("a connect from port 0 (in a user namespace): %s", msg[0] ? msg : "crashed");
    printf("test_port_zero: ran in a user and network namespace of its own\n");
}

static void test_idle_connections(void **state)
{
    (void)state;
    Harness h;
    static const char *const knobs[] = {"--limit", "hello_ms=1500", NULL};
    start(&h, "idle", knobs);
    good_round(&h, "starting");
    /* One host asks for 128 connections and never says hello: past its 16th
     * (per_address), each newcomer evicts the host's own oldest connection
     * or handshake that has not logged in, so it churns through its own
     * slots and never holds more than 16, and each one evicted is told. The
     * evictions are logged as refusals are, a line per address every 5 s. */
    ENetHost *idle = flood_host("127.0.0.2", 128);
    assert_non_null(idle);
    FloodCount c = {0, 0, 0};
    assert_int_equal(flood_connect(idle, h.port, 128), 128);
    for (double t0 = flood_ms(); c.connected < 16 && flood_ms() - t0 < 5000;)
        flood_service(idle, 20, &c);
    flood_service(idle, 300, &c);
    assert_true(c.connected >= 16);
    assert_true(c.connected - c.disconnected <= 16);
    good_round(&h, "one host churning through 16 idle connections and asking for 112 more");
    assert_true(log_within(&h, "for a newcomer from the same address", 3000));
    /* The hello deadline frees what is left of them. */
    for (double t0 = flood_ms(); c.disconnected < 16 && flood_ms() - t0 < 6000;)
        flood_service(idle, 20, &c);
    assert_true(c.disconnected >= 16);
    assert_true(log_within(&h, "no hello within 1500 ms of connecting", 6000));
    assert_true(test_count_lines(h.log, "for a newcomer from the same address") <= 3);
    enet_host_destroy(idle);
    stop(&h);

    /* Eight hosts fill every slot, and the deadline is far away: the oldest
     * connection that has not logged in makes room for the newcomer. */
    static const char *const patient[] = {"--limit", "hello_ms=60000", NULL};
    start(&h, "idle8", patient);
    good_round(&h, "starting");
    ENetHost *hosts[8];
    FloodCount all = {0, 0, 0};
    for (int i = 0; i < 8; i++) {
        char ip[32];
        snprintf(ip, sizeof ip, "127.0.0.%d", 3 + i);
        hosts[i] = flood_host(ip, 16);
        assert_non_null(hosts[i]);
        flood_connect(hosts[i], h.port, 16);
    }
    for (double t0 = flood_ms(); all.connected < SERVER_SLOTS && flood_ms() - t0 < 8000;)
        for (int i = 0; i < 8; i++)
            flood_service(hosts[i], 10, &all);
    assert_int_equal(all.connected, SERVER_SLOTS);
    good_round(&h, "eight hosts holding every slot");
    assert_true(harness_log_has(&h, "makes room for a newcomer"));
    for (int i = 0; i < 8; i++)
        enet_host_destroy(hosts[i]);
    stop(&h);
}

/* A household behind one address: 16 silent connections from the good
 * client's own address, then the good client: it gets in, logs in and lists
 * at once (the hello deadline is a minute away), and the oldest silent one,
 * which had not logged in, made room for it. */
static void test_household(void **state)
{
    (void)state;
    Harness h;
    static const char *const patient[] = {"--limit", "hello_ms=60000", NULL};
    start(&h, "household", patient);
    good_round(&h, "starting");
    ENetHost *silent = flood_host("127.0.0.1", 16);
    assert_non_null(silent);
    FloodCount c = {0, 0, 0};
    assert_int_equal(flood_connect(silent, h.port, 16), 16);
    for (double t0 = flood_ms(); c.connected < 16 && flood_ms() - t0 < 5000;)
        flood_service(silent, 20, &c);
    assert_int_equal(c.connected, 16);
    good_round(&h, "16 silent connections from its own address");
    for (double t0 = flood_ms(); c.disconnected < 1 && flood_ms() - t0 < 3000;)
        flood_service(silent, 20, &c);
    flood_service(silent, 200, &c);
    assert_int_equal(c.disconnected, 1); /* one connect, one eviction */
    assert_true(harness_log_has(&h, "evicted for a newcomer from the same address"));
    assert_true(harness_log_has(&h, "no hello yet"));
    enet_host_destroy(silent);
    stop(&h);
}

/* The same address holding 16 logged-in connections: a 17th is refused, as
 * before (a login is never evicted for a newcomer), and none of the 16 goes. */
static void test_household_logged_in(void **state)
{
    (void)state;
    Harness h;
    start(&h, "household16", NULL);
    good_round(&h, "starting");
    static ClNet in[16];
    Err e;
    for (int i = 0; i < 16; i++)
        if (cl_connect(&in[i], h.server, "test_flood", 0, &e) ||
            cl_account(&in[i], GOOD_NAME, NULL, &e))
            fail_msg("connection %d of 16 from one address: %s", i + 1, e.msg);
    static ClNet extra;
    assert_int_not_equal(cl_connect(&extra, h.server, "test_flood", 1500, &e), 0);
    cl_close(&extra);
    assert_true(harness_log_has(&h, "refused a connect: 16 connections from this address "
                                    "already, every one logged in or logging in"));
    ProtoAttackListOk page;
    for (int i = 0; i < 16; i++)
        if (cl_attack_list(&in[i], PROTO_LIST_MINE, 0, 10, &page, &e))
            fail_msg("logged-in connection %d of 16 after the refused 17th: %s", i + 1, e.msg);
    assert_int_equal(test_count_lines(h.log, "evicted"), 0);
    assert_int_equal(test_count_lines(h.log, "dropped"), 0);
    for (int i = 0; i < 16; i++)
        cl_close(&in[i]);
    stop(&h);
}

static void test_vanishing_connects(void **state)
{
    (void)state;
    Harness h;
    static const char *const knobs[] = {"--limit", "handshake_ms=1000", NULL};
    start(&h, "vanish", knobs);
    good_round(&h, "starting");
    assert_int_equal(flood_vanish("127.0.0.2", h.port, 200), 200);
    good_round(&h, "200 connects from one host that vanished");
    /* From 200 hosts, one each: every slot holds a handshake that will never
     * finish; a newcomer takes the oldest one's place. */
    for (int i = 0; i < 200; i++) {
        char ip[32];
        snprintf(ip, sizeof ip, "127.0.1.%d", 1 + i);
        assert_int_equal(flood_vanish(ip, h.port, 1), 1);
    }
    good_round(&h, "200 connects from 200 hosts that vanished");
    assert_true(log_within(&h, "evicted an unfinished handshake", 3000));
    assert_true(log_within(&h, "not finished within 1000 ms", 3000));
    stop(&h);
}

static void test_request_flood(void **state)
{
    (void)state;
    Harness h;
    /* The log's meter at fightd's defaults (the harness turns it off): the
     * flood must not flood the log. */
    static const char *const metered[] = {"--limit", "log_per_s=20", "--limit",
                                          "log_global_per_s=200", NULL};
    start(&h, "requests", metered);
    good_round(&h, "starting");
    /* Keep a logged-in good client open to time its lists during the flood. */
    static ClNet watcher;
    Err e;
    if (cl_connect(&watcher, h.server, "test_flood", 0, &e) ||
        cl_account(&watcher, GOOD_NAME, NULL, &e))
        fail_msg("watcher: %s", e.msg);
    ENetHost *bad = flood_host("127.0.0.2", 1);
    assert_non_null(bad);
    FloodCount c = {0, 0, 0};
    flood_connect(bad, h.port, 1);
    for (double t0 = flood_ms(); !c.connected && flood_ms() - t0 < 3000;)
        flood_service(bad, 20, &c);
    assert_int_equal(c.connected, 1);
    ENetPeer *peer = &bad->peers[0];
    uint8_t msg[64];
    size_t len = flood_hello(msg, sizeof msg, 1, "flooder");
    flood_send(peer, msg, len);
    len = flood_request(msg, sizeof msg, PROTO_LOADOUT_GET, 2);
    long lines_before = test_count_lines(h.log, "127.0.0.2");
    double worst = 0.0, t0 = flood_ms();
    int sent = 0;
    while (!c.disconnected && flood_ms() - t0 < 8000) {
        for (int i = 0; i < 300; i++, sent++)
            flood_send(peer, msg, len);
        flood_service(bad, 30, &c);
        double l0 = flood_ms();
        ProtoAttackListOk page;
        if (cl_attack_list(&watcher, PROTO_LIST_MINE, 0, 10, &page, &e))
            fail_msg("a list during the flood failed: %s", e.msg);
        if (flood_ms() - l0 > worst)
            worst = flood_ms() - l0;
    }
    /* Answered up to its burst, told three times, then cut off: not 20,000 replies. */
    assert_int_equal(c.disconnected, 1);
    assert_true(sent > 1000);
    assert_true(c.received < 600);
    assert_true(worst < 2000.0);
    long lines = test_count_lines(h.log, "127.0.0.2") - lines_before;
    if (lines > 400)
        fail_msg("%ld log lines for a flood of %d requests", lines, sent);
    assert_true(harness_log_has(&h, "times: disconnected, and its address may not connect"));
    /* Its address is banned for a while: a reconnect gets nowhere. */
    ENetHost *again = flood_host("127.0.0.2", 1);
    FloodCount c2 = {0, 0, 0};
    flood_connect(again, h.port, 1);
    flood_service(again, 1000, &c2);
    assert_int_equal(c2.connected, 0);
    assert_true(harness_log_has(&h, "the address is banned"));
    enet_host_destroy(again);
    enet_host_destroy(bad);
    cl_close(&watcher);
    good_round(&h, "a request flood");
    /* The summary says what was ignored. */
    assert_true(log_within(&h, "requests ignored from muted connections", 3000));
    stop(&h);
}

static void test_slow_reader(void **state)
{
    (void)state;
    Harness h;
    static const char *const knobs[] = {"--limit", "queue_kb=64", NULL};
    start(&h, "slow", knobs);
    good_round(&h, "starting");
    static ClNet slow;
    Err e;
    if (cl_connect(&slow, h.server, "test_flood", 0, &e) || cl_account(&slow, "slow", NULL, &e))
        fail_msg("slow reader: %s", e.msg);
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    test_load_stock(&rig, "thrust.json", &a);
    for (int i = 0; i < PROTO_LIST_MAX; i++) {
        snprintf(a.name, sizeof a.name, "page filler number %02d", i);
        if (cl_attack_save(&slow, 0, 0, &a, NULL, NULL, &e))
            fail_msg("save %d: %s", i, e.msg);
    }
    long rss = flood_rss_kb(h.pid);
    /* 120 pages of 50 attacks asked for, within the rate, and never read:
     * about 230 KB of replies for a queue of 64 KiB. */
    uint8_t list[64];
    size_t len = flood_request(list, sizeof list, PROTO_ATTACK_LIST, 0x5100);
    assert_true(len > 0);
    /* Raw sends: cl_send would pace itself, and read while it waits. */
    for (int i = 0; i < 120; i++)
        assert_int_equal(cl_send_raw(&slow, list, len, PROTO_CHANNEL_RELIABLE, &e), 0);
    assert_true(log_within(&h, "a reader this slow is cut off", 5000));
    good_round(&h, "a reader that never reads");
    long after = flood_rss_kb(h.pid);
    if (after > rss + 32 * 1024)
        fail_msg("fightd grew from %ld to %ld KiB", rss, after);
    cl_close(&slow);
    stop(&h);
}

static int register_fresh(const Harness *h, int i, Err *e, uint8_t *code)
{
    static ClNet c;
    char name[32];
    snprintf(name, sizeof name, "flood %d", i);
    *code = 0;
    int rc = cl_connect(&c, h->server, "test_flood", 0, e);
    if (!rc) {
        rc = cl_account(&c, name, NULL, e);
        *code = c.last_code;
    }
    cl_close(&c);
    return rc;
}

static void test_registration_flood(void **state)
{
    (void)state;
    Harness h;
    start(&h, "register", NULL);
    good_round(&h, "starting"); /* the first registration from 127.0.0.1 */
    Err e;
    uint8_t code = 0;
    int made = 0;
    for (int i = 0; i < 30 && register_fresh(&h, i, &e, &code) == 0; i++)
        made++;
    assert_int_equal(made, 9); /* register_burst 10, one of them the good client's */
    assert_int_equal(code, PROTO_E_RATE);
    assert_non_null(strstr(e.msg, "try again in"));
    good_round(&h, "a registration flood"); /* logging in is not registering */
    stop(&h);

    /* Server-wide: many addresses each under their own limit. */
    static const char *const knobs[] = {"--limit", "register_burst=1000", "--limit",
                                        "register_global_per_min=5", NULL};
    start(&h, "register-all", knobs);
    good_round(&h, "starting");
    made = 0;
    for (int i = 0; i < 30 && register_fresh(&h, i, &e, &code) == 0; i++)
        made++;
    assert_int_equal(made, 4);
    assert_int_equal(code, PROTO_E_RATE);
    assert_non_null(strstr(e.msg, "at most 5 registrations a minute"));
    good_round(&h, "a server-wide registration flood");
    stop(&h);
}

/* A connection makes one player at most (a registration logs it in), and one
 * that tries name after taken name draws on its address's budget: no limit per
 * connection is needed beside the address's. */
static void test_one_connection_registers_once(void **state)
{
    (void)state;
    Harness h;
    start(&h, "register-conn", NULL);
    good_round(&h, "starting"); /* registration 1 of register_burst from 127.0.0.1 */
    static ClNet c;
    ClKey mine, second, thief;
    assert_int_equal(cl_cred_new("one conn", &mine), 0);
    assert_int_equal(cl_cred_new("one conn two", &second), 0);
    assert_int_equal(cl_cred_new(GOOD_NAME, &thief), 0); /* another key for a taken name */
    Err e;
    int64_t player = 0;
    int created = 0;
    assert_int_equal(cl_connect(&c, h.server, "test_flood", 0, &e), 0);
    assert_int_equal(cl_register(&c, &mine, &player, &created, &e), 0); /* registration 2 */
    assert_true(created);
    assert_int_not_equal(cl_register(&c, &second, &player, &created, &e), 0);
    assert_int_equal(c.last_code, PROTO_E_STATE);
    assert_non_null(strstr(e.msg, "already logged in as \"one conn\""));
    cl_close(&c);
    /* One connection, the same taken name over and over. */
    assert_int_equal(cl_connect(&c, h.server, "test_flood", 0, &e), 0);
    int taken = 0;
    for (int i = 0; i < 30; i++) {
        if (cl_register(&c, &thief, &player, &created, &e) == 0)
            fail_msg("\"%s\" was registered again with another key", GOOD_NAME);
        if (c.last_code != PROTO_E_NAME_TAKEN)
            break;
        taken++;
    }
    assert_int_equal(taken, 8); /* register_burst 10: the good client, "one conn", these */
    assert_int_equal(c.last_code, PROTO_E_RATE);
    assert_non_null(strstr(e.msg, "try again in"));
    cl_close(&c);
    /* The refused registration made nobody. */
    assert_int_equal(cl_connect(&c, h.server, "test_flood", 0, &e), 0);
    assert_int_not_equal(cl_login(&c, &second, &player, &e), 0);
    assert_int_equal(c.last_code, PROTO_E_NO_PLAYER);
    cl_close(&c);
    cl_cred_wipe(&mine);
    cl_cred_wipe(&second);
    cl_cred_wipe(&thief);
    good_round(&h, "a connection's registrations");
    stop(&h);
}

/* Every line of the log is one event: a timestamp, a peer, text with no byte
 * a terminal would act on. */
static void check_log_is_clean(const Harness *h)
{
    FILE *f = fopen(h->log, "rb");
    assert_non_null(f);
    static char line[1 << 16];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        n++;
        size_t len = strlen(line);
        int y, mo, d, hh, mm, ss, ms;
        if (sscanf(line, "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ ", &y, &mo, &d, &hh, &mm, &ss, &ms) != 7 ||
            y == 2099)
            fail_msg("log line %d is not an event: %s", n, line);
        for (size_t i = 0; i + 1 < len; i++) {
            unsigned char ch = (unsigned char)line[i];
            if (ch < 0x20 || ch == 0x7F || ch == 0xFF)
                fail_msg("log line %d has byte 0x%02X at %zu", n, ch, i);
        }
        assert_null(strstr(line, "\xe2\x80\xae"));
    }
    fclose(f);
    assert_true(n > 3);
}

static void test_log_injection(void **state)
{
    (void)state;
    Harness h;
    start(&h, "inject", NULL);
    good_round(&h, "starting");
    static const char evil[] = "x\n2099-01-01T00:00 f\x1b[2J\xe2\x80\xae\xff\\";
    Err e;
    static ClNet c;
    if (cl_connect(&c, h.server, evil, 0, &e))
        fail_msg("connect: %s", e.msg);
    /* A name with an escape and an attack named with a newline: refused, and
     * their errors logged. */
    assert_int_equal(cl_account(&c, "esc\x1b]0;owned\x07", NULL, &e), ERR_INVALID);
    assert_int_equal(cl_account(&c, "injector", NULL, &e), 0);
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    test_load_stock(&rig, "thrust.json", &a);
    snprintf(a.name, sizeof a.name, "two\nlines\xe2\x81\xa6");
    assert_true(cl_attack_save(&c, 0, 1, &a, NULL, NULL, &e) != 0);
    cl_close(&c);
    good_round(&h, "log injection");
    stop(&h);
    check_log_is_clean(&h);
    assert_true(harness_log_has(&h, "hello: x\\x0A2099-01-01T00:00 f\\x1B[2J\\u{202E}\\xFF\\\\ "));
}

static void test_deadlines(void **state)
{
    (void)state;
    Harness h;
    static const char *const knobs[] = {"--limit", "hello_ms=800", "--limit", "login_ms=1200",
                                        NULL};
    start(&h, "deadlines", knobs);
    good_round(&h, "starting");
    /* A player who logs in at once stays, past both deadlines. */
    Err e;
    if (cl_connect(&good, h.server, "test_flood", 0, &e) || cl_account(&good, GOOD_NAME, NULL, &e))
        fail_msg("%s", e.msg);
    ENetHost *mute = flood_host("127.0.0.2", 1), *shy = flood_host("127.0.0.2", 1);
    FloodCount cm = {0, 0, 0}, cs = {0, 0, 0};
    flood_connect(mute, h.port, 1);
    flood_connect(shy, h.port, 1);
    uint8_t msg[64];
    size_t len = flood_hello(msg, sizeof msg, 1, "shy");
    int said = 0;
    for (double t0 = flood_ms(); cm.connected + cs.connected < 2 && flood_ms() - t0 < 3000;) {
        flood_service(mute, 10, &cm);
        flood_service(shy, 10, &cs);
        if (cs.connected && !said)
            said = flood_send(&shy->peers[0], msg, len) == 0; /* at once: only login is late */
    }
    assert_int_equal(cm.connected + cs.connected, 2);
    assert_true(said);
    double t0 = flood_ms();
    while ((!cm.disconnected || !cs.disconnected) && flood_ms() - t0 < 4000) {
        flood_service(mute, 20, &cm);
        flood_service(shy, 20, &cs);
    }
    assert_int_equal(cm.disconnected, 1);
    assert_int_equal(cs.disconnected, 1);
    assert_true(cs.received >= 2); /* hello_ok, then the reason */
    assert_true(harness_log_has(&h, "no hello within 800 ms of connecting"));
    assert_true(harness_log_has(&h, "no register or login within 1200 ms of the hello"));
    ProtoAttackListOk page;
    assert_int_equal(cl_attack_list(&good, PROTO_LIST_MINE, 0, 10, &page, &e), 0);
    cl_close(&good);
    enet_host_destroy(mute);
    enet_host_destroy(shy);
    stop(&h);
}

int main(void)
{
    mem_init();
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_oversized_datagrams, teardown),
        cmocka_unit_test_teardown(test_port_zero, teardown),
        cmocka_unit_test_teardown(test_idle_connections, teardown),
        cmocka_unit_test_teardown(test_household, teardown),
        cmocka_unit_test_teardown(test_household_logged_in, teardown),
        cmocka_unit_test_teardown(test_vanishing_connects, teardown),
        cmocka_unit_test_teardown(test_request_flood, teardown),
        cmocka_unit_test_teardown(test_slow_reader, teardown),
        cmocka_unit_test_teardown(test_registration_flood, teardown),
        cmocka_unit_test_teardown(test_one_connection_registers_once, teardown),
        cmocka_unit_test_teardown(test_log_injection, teardown),
        cmocka_unit_test_teardown(test_deadlines, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
