/* fightd: the server program. Parses the command line, runs the network loop
 * until SIGINT or SIGTERM, and serves the operator commands `check` and
 * `attacks` on a database file. The stop flag is the one global, as signals
 * need. */
#define _POSIX_C_SOURCE 200809L
#include "server/sv.h"

#include "base/cli.h"
#include "base/mem.h"
#include "base/path.h"
#include "io/replay_text.h"
#include "io/rig_file.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

static volatile sig_atomic_t sv_stop_signal;

static void sv_on_signal(int sig)
{
    sv_stop_signal = sig;
}

static int sv_apply_limit(void *ctx, const char *value, Err *e)
{
    return sv_limits_set(ctx, value, e);
}

/* fightd's options; the operator commands are its positional words. */
static const CliOption sv_options[] = {
    {"--port", CLI_INT, "N",
     "UDP port; 0 takes a free port. The first line on\n"
     "standard output is always \"listening on ADDR:PORT\"",
     CLI_TEXT(SV_DEFAULT_PORT), 0, 65535, NULL, 0, 0, NULL},
    {"--bind", CLI_STRING, "ADDR",
     "IPv4 address or host name to listen on (0.0.0.0:\n"
     "every interface, to host on a LAN)",
     "127.0.0.1", 0, 0, NULL, 0, CLI_NONEMPTY, NULL},
    {"--db", CLI_PATH, "PATH",
     "the SQLite file, default $XDG_DATA_HOME/fight/fight.db or\n"
     "~/.local/share/fight/fight.db (the folder is created)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--rate", CLI_INT, "N", "requests per second allowed per connection",
     CLI_TEXT(SV_DEFAULT_RATE), 1, 1000000, NULL, 0, 0, NULL},
    {"--limit", CLI_STRING, "NAME=N", "sets one of the limits below (repeat for more)", NULL, 0,
     0, NULL, CLI_MANY, 0, sv_apply_limit},
    {"--normal-priority", CLI_FLAG, NULL,
     "do not ask for a real-time priority for the network\n"
     "thread (by default it does, so that a busy machine\n"
     "cannot delay a tick; it falls back to nice -10, then\n"
     "to normal, and logs which)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--all", CLI_FLAG, NULL, "with replay: every stored match", NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

static const CliCommand sv_program = {
    NULL, "the server",
    "[--port N] [--bind ADDR] [--db PATH] [--rate N] [--limit NAME=N]...\n"
    " [--normal-priority]\n"
    "[--db PATH] check\n"
    "[--db PATH] attacks\n"
    "[--db PATH] replay MATCH_ID | --all",
    "Serves Fight's players, attacks, loadouts and matches over ENet (UDP): it\n"
    "referees matches at 60 ticks a second on one thread and keeps the SQLite\n"
    "file on another, so that no tick waits for the disk.\n",
    sv_options,
    "Operator commands (they only read the file):\n"
    "  check        integrity check, schema version, every attack and match\n"
    "               validated, every player's name keys compared; exit status\n"
    "               0 only when the database is sound\n"
    "  attacks      a table of the stored attacks with their derived stats\n"
    "  replay ID    re-simulates stored match ID: each round's result and the\n"
    "               final hash; exit status 1 when it does not match the record\n"
    "  replay --all the same for every stored match, and a count at the end\n\n"
    "The log (one line per event: UTC time, peer, what happened, with every\n"
    "control character or byte that is not UTF-8 escaped) goes to standard error.\n"
    "SIGINT or SIGTERM ends the current frame's transaction, checkpoints and\n"
    "closes the database and exits 0. Exit status 2: a bad command line; 1: the\n"
    "server could not start, or a command found a problem.\n\n"
    "Limits (NAME, default and range, meaning):\n",
    NULL};

static void sv_print_line(void *ctx, const char *line)
{
    (void)ctx;
    printf("%s\n", line);
}

static int sv_cmd_check(const char *path)
{
    Db *db;
    Err e;
    DbOptions opt = {1, 0};
    if (db_open(&db, path, &opt, &e)) {
        fprintf(stderr, "fightd check: %s\n", e.msg);
        return 1;
    }
    int rc = db_check(db, sv_print_line, NULL, &e);
    db_close(db);
    if (rc) {
        fprintf(stderr, "fightd check: %s\n", e.msg);
        return 1;
    }
    printf("%s: ok\n", path);
    return 0;
}

typedef struct SvTable {
    Rig rig;
    int bad;
} SvTable;

static void sv_table_row(void *ctx, const DbAttack *a, const char *bad)
{
    SvTable *t = ctx;
    if (bad) {
        t->bad++;
        printf("%-6lld CORRUPT %s\n", (long long)a->id, bad);
        return;
    }
    AttackStats s;
    attack_stats(&t->rig, &a->attack, NULL, &s);
    printf("%-6lld %-24s %-6s %-5s %3d %3d %3d %6.3f %3d  %s\n", (long long)a->id, a->owner,
           a->shared ? "yes" : "no", pose_interp_name(a->attack.interp), s.startup_ticks,
           s.active_ticks, s.recovery_ticks, (double)s.reach_m, s.damage, a->attack.name);
}

static int sv_cmd_attacks(const char *path)
{
    Db *db;
    Err e;
    DbOptions opt = {1, 0};
    SvTable t;
    memset(&t, 0, sizeof t);
    if (rig_load_builtin(&t.rig, &e) || db_open(&db, path, &opt, &e)) {
        fprintf(stderr, "fightd attacks: %s\n", e.msg);
        return 1;
    }
    printf("%-6s %-24s %-6s %-5s %3s %3s %3s %6s %3s  %s\n", "ID", "OWNER", "SHARED", "INTERP",
           "SU", "ACT", "REC", "REACH", "DMG", "NAME");
    int rc = db_attack_each(db, sv_table_row, &t, &e);
    db_close(db);
    if (rc) {
        fprintf(stderr, "fightd attacks: %s\n", e.msg);
        return 1;
    }
    if (t.bad) {
        fprintf(stderr, "fightd attacks: %d corrupt row%s\n", t.bad, t.bad == 1 ? "" : "s");
        return 1;
    }
    return 0;
}

typedef struct SvReplays {
    Rig rig;
    Replay replay;
    long verified, mismatched, corrupt, other_rules;
} SvReplays;

static void sv_replay_row(void *ctx, const DbMatch *m, const uint8_t *blob, size_t len,
                          const char *bad)
{
    SvReplays *t = ctx;
    char label[48];
    snprintf(label, sizeof label, "match %lld", (long long)m->id);
    if (bad) {
        printf("%s: CORRUPT: %s\n", label, bad);
        t->corrupt++;
        return;
    }
    Err e;
    if (replay_decode(blob, len, &t->replay, &e)) {
        printf("%s: CORRUPT: the replay does not decode: %s\n", label, e.msg);
        t->corrupt++;
        return;
    }
    ReplayCheck check;
    int rc = replay_verify(&t->replay, &t->rig, &check, &e);
    /* A finished row also names its final hash: it must be the replay's. */
    if (rc == ERR_OK && !m->live && m->ticks > 0 && m->final_hash != t->replay.final_hash)
        rc = err_set(&e, ERR_MISMATCH, "the match's row says final hash %016llx",
                     (unsigned long long)m->final_hash);
    const char *names[MATCH_FIGHTERS] = {m->name[0], m->name[1]};
    replay_print(stdout, label, &t->replay, &check, rc, e.msg, names);
    if (rc == ERR_OK)
        t->verified++;
    else if (rc == ERR_VERSION)
        t->other_rules++;
    else if (rc == ERR_INVALID)
        t->corrupt++; /* it decodes, but is no match this rig can play */
    else
        t->mismatched++;
}

static int sv_cmd_replay(const char *path, int64_t id)
{
    Db *db;
    Err e;
    DbOptions opt = {1, 0};
    SvReplays *t = mem_calloc(1, sizeof *t); /* a whole Replay: not for a stack */
    if (!t) {
        fprintf(stderr, "fightd replay: out of memory\n");
        return 1;
    }
    if (rig_load_builtin(&t->rig, &e) || db_open(&db, path, &opt, &e)) {
        fprintf(stderr, "fightd replay: %s\n", e.msg);
        mem_free(t);
        return 1;
    }
    int rc = db_match_each(db, id, sv_replay_row, t, &e);
    db_close(db);
    if (rc) {
        fprintf(stderr, "fightd replay: %s\n", e.msg);
        mem_free(t);
        return 1;
    }
    if (id == 0)
        printf("fightd replay: %ld matches: %ld verified, %ld mismatched, %ld corrupt, %ld "
               "recorded under other rules (not re-simulated)\n",
               t->verified + t->mismatched + t->corrupt + t->other_rules, t->verified,
               t->mismatched, t->corrupt, t->other_rules);
    int status = t->mismatched || t->corrupt ? 1 : 0;
    mem_free(t);
    return status;
}

static int sv_serve(const SvConfig *cfg)
{
    Sv *sv = mem_calloc(1, sizeof *sv); /* large (queues, buffers): not on the stack */
    if (!sv) {
        fprintf(stderr, "fightd: out of memory\n");
        return 1;
    }
    /* Before the listening line: a script that reads it and sends SIGTERM at
     * once must get a clean stop. A full disk or a file-size limit fails the
     * write (and the reply says so); it does not kill the server. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = sv_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
    signal(SIGXFSZ, SIG_IGN);
    Err e;
    if (sv_init(sv, cfg, &e)) {
        fprintf(stderr, "fightd: %s\n", e.msg);
        mem_free(sv);
        return 1;
    }
    printf("listening on %s\n", sv->addr);
    fflush(stdout);
    int status = 0;
    /* A frame's transaction is committed before sv_frame returns, so stopping
     * between frames never leaves one half done. */
    while (!sv_stop_signal) {
        if (sv_frame(sv, 50, &e)) {
            sv_log(sv, NULL, "%s", e.msg);
            status = 1;
            break;
        }
    }
    if (sv_stop_signal)
        sv_log_always(sv, "signal %d: shutting down", (int)sv_stop_signal);
    sv_shutdown(sv);
    mem_free(sv);
    return status;
}

/* --bind must name an IPv4 address of some host: checked before anything
 * starts, so that a typo is a usage error. */
static int sv_check_bind(const char *bind)
{
    struct in_addr in;
    if (inet_pton(AF_INET, bind, &in) == 1)
        return 0;
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    int rc = getaddrinfo(bind, NULL, &hints, &res);
    if (res)
        freeaddrinfo(res);
    if (rc == 0)
        return 0;
    fprintf(stderr, "fightd: --bind %s: not an IPv4 address or a known host name (%s)\n", bind,
            gai_strerror(rc));
    return -1;
}

int main(int argc, char **argv)
{
    SvConfig cfg;
    memset(&cfg, 0, sizeof cfg);
#ifdef FIGHTD_BENCH
    /* fightd-bench (server/CMakeLists.txt): this server, offering fight-bench
     * unsealed sessions beside the sealed ones, for its comparison only. */
    cfg.bench_unsealed = 1;
#endif
    static SvLimits limits;
    sv_limits_default(&limits);
    cfg.limits = &limits;
    Cli cli;
    Err e;
    if (cli_parse(&cli, "fightd", sv_options, argc - 1, argv + 1, 0, &limits, &e))
        return cli_usage_error(&cli, &e);
    if (cli.help) {
        cli_print_help(stdout, "fightd", &sv_program);
        sv_limits_usage(stdout);
        return 0;
    }
    cfg.port = (int)cli_int(&cli, "--port");
    cfg.rate = (int)cli_int(&cli, "--rate");
    cfg.normal_priority = cli_flag(&cli, "--normal-priority");
    cfg.db_path = cli_string(&cli, "--db");
    if (cli_given(&cli, "--bind"))
        cfg.bind = cli_string(&cli, "--bind");
    const char *command = cli.npos ? cli.pos[0] : NULL;
    int64_t replay_id = -1; /* 0: --all */
    int words = 1;          /* the command's words: replay takes its match id */
    if (command && strcmp(command, "replay") == 0) {
        long long id = 0;
        if (cli_flag(&cli, "--all")) {
            replay_id = 0;
        } else if (cli.npos < 2 || cli_parse_int(cli.pos[1], "replay", 1, INT64_MAX, &id, &e)) {
            return cli_fail(&cli,
                            "replay needs a match id (a whole number from 1) or --all, not \"%s\"",
                            cli.npos < 2 ? "" : cli.pos[1]);
        } else {
            replay_id = id;
            words = 2;
        }
    } else if (command && strcmp(command, "check") != 0 && strcmp(command, "attacks") != 0) {
        return cli_fail(&cli, "unknown command \"%s\"", command);
    }
    if (cli.npos > words)
        return cli_fail(&cli, "one command at a time, not \"%s\" and \"%s\"", command,
                        cli.pos[words]);
    if (cli_flag(&cli, "--all") && replay_id != 0)
        return cli_fail(&cli, "--all goes with replay");
    if (cfg.bind && sv_check_bind(cfg.bind))
        return 2;
    char path[PATH_MAX_LEN];
    if (!cfg.db_path) {
        /* The server creates its folder; an operator command only looks. */
        if (path_user_dir(PATH_DATA, "fight", command == NULL, path, sizeof path - 16, &e)) {
            fprintf(stderr, "fightd: no --db and no default: %s\n", e.msg);
            return 1;
        }
        strcat(path, "/fight.db");
        cfg.db_path = path;
    }
    if (command && strcmp(command, "check") == 0)
        return sv_cmd_check(cfg.db_path);
    if (command && strcmp(command, "replay") == 0)
        return sv_cmd_replay(cfg.db_path, replay_id);
    if (command)
        return sv_cmd_attacks(cfg.db_path);
    return sv_serve(&cfg);
}
