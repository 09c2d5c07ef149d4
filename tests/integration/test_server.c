/* test_server: the real fightd on a free loopback port and the real client
 * library: accounts, attack CRUD, ownership, loadouts, restarts, kill -9 during
 * a stream of saves, a vanished server, clean shutdown, operator commands. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_net.h"
#include "harness.h"
#include "base/mem.h"

#include <signal.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static Rig rig;
static Attack stock[4];
static ClNet alice_net, bob_net; /* large: keep them off the stack */

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static void load_stock(void)
{
    static const char *const names[4] = {"overhead_cleave.json", "horizontal_slash.json",
                                         "thrust.json", "rising_cut.json"};
    for (int i = 0; i < 4; i++)
        test_load_stock(&rig, names[i], &stock[i]);
}

static void start_or_fail(Harness *h, const char *db, const char *const *extra)
{
    if (harness_start(h, db, extra))
        fail_msg("fightd did not start on %s", db);
}

static void connect_as(ClNet *c, const Harness *h, const char *name, int *registered)
{
    Err e;
    if (cl_connect(c, h->server, "test_server", 0, &e) || cl_account(c, name, registered, &e))
        fail_msg("%s on %s: %s", name, h->server, e.msg);
}

static int64_t save_or_fail(ClNet *c, int64_t id, int shared, const Attack *a, AttackStats *st)
{
    int64_t out = 0;
    Err e;
    if (cl_attack_save(c, id, shared, a, &out, st, &e))
        fail_msg("save %s: %s", a->name, e.msg);
    return out;
}

static void test_crud_and_ownership(void **state)
{
    (void)state;
    harness_private_config("crud");
    char db[512];
    Harness h;
    start_or_fail(&h, harness_db_path(db, sizeof db, "crud.db"), NULL);
    int registered = 0;
    connect_as(&alice_net, &h, "alice", &registered);
    assert_true(registered);
    assert_int_equal(alice_net.server_hello.version, PROTO_VERSION);
    assert_string_equal(alice_net.server_hello.software, "fightd");

    /* Saves come back with the server's own stats, the same as ours. */
    int64_t ids[4];
    for (int i = 0; i < 4; i++) {
        AttackStats got, want;
        ids[i] = save_or_fail(&alice_net, 0, i != 3, &stock[i], &got);
        attack_stats(&rig, &stock[i], NULL, &want);
        assert_memory_equal(&got, &want, sizeof got);
    }
    ProtoAttackInfo info;
    Err e;
    assert_int_equal(cl_attack_get(&alice_net, ids[0], &info, &e), 0);
    assert_string_equal(info.attack.name, stock[0].name);
    assert_string_equal(info.owner, "alice");
    assert_memory_equal(&info.attack.start, &stock[0].start, sizeof info.attack.start);

    /* Update. */
    Attack v2 = stock[0];
    snprintf(v2.name, sizeof v2.name, "Cleave II");
    v2.start.deg[ARM_UPPER].x = 150.0f;
    assert_int_equal(save_or_fail(&alice_net, ids[0], 1, &v2, NULL), ids[0]);
    assert_int_equal(cl_attack_get(&alice_net, ids[0], &info, &e), 0);
    assert_string_equal(info.attack.name, "Cleave II");
    assert_float_near(info.attack.start.deg[ARM_UPPER].x, 150.0f, 0.0);

    /* List mine. */
    ProtoAttackListOk page;
    assert_int_equal(cl_attack_list(&alice_net, PROTO_LIST_MINE, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 4);
    assert_string_equal(page.entry[0].name, "Cleave II");

    /* A second player: sees the shared three, cannot touch any. */
    connect_as(&bob_net, &h, "bob", NULL);
    assert_int_equal(cl_attack_list(&bob_net, PROTO_LIST_SHARED, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 3);
    for (int i = 0; i < page.count; i++) {
        assert_string_equal(page.entry[i].owner, "alice");
        assert_true(page.entry[i].attack_id != (uint64_t)ids[3]);
    }
    assert_int_equal(cl_attack_get(&bob_net, ids[1], &info, &e), 0);
    assert_int_equal(cl_attack_get(&bob_net, ids[3], &info, &e), ERR_NOTFOUND); /* private */
    assert_int_equal(bob_net.last_code, PROTO_E_NOT_FOUND);
    int64_t out = 0;
    assert_int_equal(cl_attack_save(&bob_net, ids[1], 1, &stock[2], &out, NULL, &e), ERR_DENIED);
    assert_int_equal(bob_net.last_code, PROTO_E_DENIED);
    assert_non_null(strstr(e.msg, "server: denied"));
    assert_int_equal(cl_attack_delete(&bob_net, ids[1], &e), ERR_DENIED);
    int64_t theirs[1] = {ids[1]};
    assert_int_equal(cl_loadout_set(&bob_net, theirs, 1, &e), ERR_DENIED);
    assert_int_equal(cl_attack_get(&alice_net, ids[1], &info, &e), 0);
    assert_string_equal(info.attack.name, stock[1].name); /* unchanged */

    /* Loadouts. */
    int64_t chain[3] = {ids[2], ids[0], ids[1]}, back[PROTO_LOADOUT_MAX];
    int n = 0;
    assert_int_equal(cl_loadout_set(&alice_net, chain, 3, &e), 0);
    assert_int_equal(cl_loadout_get(&alice_net, back, &n, &e), 0);
    assert_int_equal(n, 3);
    assert_memory_equal(back, chain, sizeof chain);

    /* Delete by the owner. */
    assert_int_equal(cl_attack_delete(&alice_net, ids[2], &e), 0);
    assert_int_equal(cl_attack_get(&alice_net, ids[2], &info, &e), ERR_NOTFOUND);
    assert_int_equal(cl_attack_delete(&alice_net, ids[2], &e), ERR_NOTFOUND);
    assert_int_equal(cl_loadout_get(&alice_net, back, &n, &e), 0);
    assert_int_equal(n, 2);
    cl_close(&alice_net);
    cl_close(&bob_net);

    /* A restart keeps everything, and the keys still log in. */
    assert_int_equal(harness_stop(&h), 0);
    assert_true(harness_log_has(&h, "shutting down"));
    if (harness_restart(&h, NULL))
        fail_msg("fightd did not restart");
    registered = 1;
    connect_as(&alice_net, &h, "alice", &registered);
    assert_false(registered);
    assert_int_equal(cl_attack_list(&alice_net, PROTO_LIST_MINE, 0, PROTO_LIST_MAX, &page, &e), 0);
    assert_int_equal(page.count, 3);
    assert_int_equal(cl_attack_get(&alice_net, ids[0], &info, &e), 0);
    assert_string_equal(info.attack.name, "Cleave II");
    assert_int_equal(cl_loadout_get(&alice_net, back, &n, &e), 0);
    assert_int_equal(n, 2);
    cl_close(&alice_net);
    assert_int_equal(harness_stop(&h), 0);
}

/* Pipelined saves, kill -9 in the middle, and every acknowledged save must be
 * in the database after a restart. */
static void test_kill9_loses_no_acknowledged_save(void **state)
{
    (void)state;
    harness_private_config("kill9");
    char db[512];
    Harness h;
    static const char *const fast[] = {"--rate", "100000", NULL};
    start_or_fail(&h, harness_db_path(db, sizeof db, "kill9.db"), fast);
    connect_as(&alice_net, &h, "streamer", NULL);

    enum { TOTAL = 240, IN_FLIGHT = 32, KILL_AFTER = 120 };
    static uint32_t sent_id[TOTAL];
    static int64_t acked[TOTAL];
    int sent = 0, nacked = 0, killed = 0;
    Err e;
    while (sent < TOTAL || (!killed && nacked < sent)) {
        while (sent < TOTAL && sent - nacked < IN_FLIGHT && !killed) {
            ProtoMsg m;
            memset(&m, 0, sizeof m);
            m.type = PROTO_ATTACK_SAVE;
            m.u.save.privacy = PROTO_PRIVACY_SHARED;
            m.u.save.attack = stock[sent % 4];
            snprintf(m.u.save.attack.name, sizeof m.u.save.attack.name, "stream %d", sent);
            if (cl_send(&alice_net, &m, &e))
                fail_msg("send: %s", e.msg);
            sent_id[sent++] = m.request_id;
        }
        if (killed)
            break;
        ProtoMsg r;
        if (cl_recv(&alice_net, &r, 5000, &e))
            fail_msg("recv: %s", e.msg);
        if (r.type != PROTO_ATTACK_SAVED)
            fail_msg("reply %s: %s", proto_type_name(r.type), r.u.error.text);
        /* Request ids were handed out in order: find which save this was. */
        int k = -1;
        for (int i = 0; i < sent; i++)
            if (sent_id[i] == r.request_id)
                k = i;
        assert_true(k >= 0);
        acked[k] = (int64_t)r.u.saved.attack_id;
        nacked++;
        if (nacked == KILL_AFTER) {
            harness_kill(&h);
            killed = 1;
        }
    }
    assert_true(killed);
    assert_true(sent > nacked); /* saves were still in flight when it died */
    cl_close(&alice_net);

    if (harness_restart(&h, NULL))
        fail_msg("fightd did not restart");
    connect_as(&alice_net, &h, "streamer", NULL);
    int found = 0;
    for (int i = 0; i < sent; i++) {
        if (!acked[i])
            continue;
        ProtoAttackInfo info;
        if (cl_attack_get(&alice_net, acked[i], &info, &e))
            fail_msg("acknowledged save %d (attack %lld) was lost: %s", i, (long long)acked[i],
                     e.msg);
        char want[ATTACK_NAME_MAX + 1];
        snprintf(want, sizeof want, "stream %d", i);
        assert_string_equal(info.attack.name, want);
        found++;
    }
    assert_int_equal(found, KILL_AFTER);
    cl_close(&alice_net);
    assert_int_equal(harness_stop(&h), 0);
    /* The file survived the crash intact. */
    char cmd[1024], out[4096], err[4096];
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' check", FIGHT_BIN_DIR, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
}

static void test_vanished_server_is_reported_quickly(void **state)
{
    (void)state;
    harness_private_config("vanish");
    char db[512];
    Harness h;
    start_or_fail(&h, harness_db_path(db, sizeof db, "vanish.db"), NULL);
    connect_as(&alice_net, &h, "lonely", NULL);
    harness_kill(&h);
    long t0 = now_ms();
    ProtoAttackListOk page;
    Err e;
    assert_int_equal(cl_attack_list(&alice_net, PROTO_LIST_MINE, 0, 10, &page, &e), ERR_IO);
    long took = now_ms() - t0;
    assert_true(took < CL_PEER_TIMEOUT_MS + 3000);
    assert_non_null(strstr(e.msg, h.server));
    cl_close(&alice_net);

    /* And connecting to nothing gives up within the connect timeout. */
    t0 = now_ms();
    assert_int_equal(cl_connect(&alice_net, h.server, "test_server", 1000, &e), ERR_IO);
    assert_true(now_ms() - t0 < 3000);
    assert_non_null(strstr(e.msg, "no fightd answered"));
}

static void test_sigint_and_operator_commands(void **state)
{
    (void)state;
    harness_private_config("operator");
    char db[512];
    Harness h;
    start_or_fail(&h, harness_db_path(db, sizeof db, "operator.db"), NULL);
    connect_as(&alice_net, &h, "operator's friend", NULL);
    save_or_fail(&alice_net, 0, 1, &stock[0], NULL);
    save_or_fail(&alice_net, 0, 0, &stock[2], NULL);
    cl_close(&alice_net);
    kill(h.pid, SIGINT);
    int status = 0;
    assert_int_equal(waitpid(h.pid, &status, 0), h.pid);
    h.pid = 0;
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_true(harness_log_has(&h, "signal 2: shutting down"));
    assert_true(harness_log_has(&h, "register #2: \"operator's friend\""));

    char cmd[1024], out[8192], err[4096];
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' check", FIGHT_BIN_DIR, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "schema version 6"));
    assert_non_null(strstr(out, ": ok"));
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' attacks", FIGHT_BIN_DIR, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, stock[0].name));
    assert_non_null(strstr(out, stock[2].name));
    assert_non_null(strstr(out, "operator's friend"));

    /* Bad command lines and bad files. */
    snprintf(cmd, sizeof cmd, "%s/fightd --port 70000", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 2);
    assert_non_null(strstr(err, "--port"));
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' --bind 300.1.2.3 --port 0", FIGHT_BIN_DIR, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 2);
    assert_non_null(strstr(err, "300.1.2.3"));
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s.missing' check", FIGHT_BIN_DIR, db);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    assert_non_null(strstr(err, ".missing"));
    char text[600];
    snprintf(text, sizeof text, "%s.txt", db);
    test_write_file(text, "not a database, not even close, but long enough to be read\n");
    snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' check", FIGHT_BIN_DIR, text);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 1);
    assert_non_null(strstr(err, "not a database"));
    snprintf(cmd, sizeof cmd, "%s/fightd --help", FIGHT_BIN_DIR);
    assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(out, "--bind"));
}

/* Without --db the file goes under the user's data folder, which is created. */
static void test_default_database_path(void **state)
{
    (void)state;
    char home[512], cmd[4096], out[4096], err[4096];
    test_tmp_path(home, sizeof home, "home");
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", home, home);
    assert_int_equal(system(cmd), 0);
    static const char *const xdg[2] = {"", "/xdg"};
    for (int k = 0; k < 2; k++) {
        /* Start, wait for the listening line, stop: the file must exist. */
        snprintf(
            cmd, sizeof cmd,
            "cd '%s' && env -u XDG_DATA_HOME %s%s%s HOME='%s' %s/fightd --port 0 > out 2> log & "
            "pid=$!; for i in $(seq 200); do grep -q listening '%s/out' && break; "
            "sleep 0.05; done; kill $pid; wait $pid",
            home, k ? "XDG_DATA_HOME='" : "", k ? home : "", k ? "/xdg'" : "", home, FIGHT_BIN_DIR,
            home);
        assert_int_equal(test_run(cmd, NULL, out, sizeof out, err, sizeof err), 0);
        char db[700];
        snprintf(db, sizeof db, "%s%s/%sfight/fight.db", home, xdg[k], k ? "" : ".local/share/");
        snprintf(cmd, sizeof cmd, "%s/fightd --db '%s' check", FIGHT_BIN_DIR, db);
        if (test_run(cmd, NULL, out, sizeof out, err, sizeof err) != 0)
            fail_msg("no sound database at %s: %s", db, err);
    }
}

int main(void)
{
    mem_init();
    test_load_rig(&rig);
    load_stock();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crud_and_ownership),
        cmocka_unit_test(test_kill9_loses_no_acknowledged_save),
        cmocka_unit_test(test_vanished_server_is_reported_quickly),
        cmocka_unit_test(test_sigint_and_operator_commands),
        cmocka_unit_test(test_default_database_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
