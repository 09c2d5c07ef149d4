/* bot: fight-bot, the testers' headless client, and its command table.
 *
 * fight-bot [--server HOST:PORT] [--as NAME] COMMAND [ARGS...]. Each command is
 * a CliCommand; bot_main.c parses the global options and the command's own
 * (its table) and runs the command,
 * which checks all of its arguments first (a usage error changes nothing) and
 * then calls bot_login: connect and log in with this machine's key for NAME,
 * registering NAME only for the commands that create (register, save). A
 * command returns the exit status: 0 only when every request succeeded, 1 when
 * one failed, 2 for bad usage. Results go to standard output, one line each;
 * problems to standard error, prefixed "fight-bot: ". A new command is one
 * more name in BOT_COMMANDS and its definition.
 */
#ifndef FIGHT_BOT_H
#define FIGHT_BOT_H

#include "base/cli.h"
#include "net/cl_net.h"
#include "sim/rig.h"
#include "sim/rules.h"
#include "sim/script.h"

#include <stdint.h>

typedef struct Bot {
    const char *server; /* "host:port" */
    const char *name;   /* the player to act as */
    ClNet net;
    Rig rig;
    struct BotWork *work; /* bot_work: made on first use, kept to the end */
} Bot;

/* The commands, in the order fight-bot --help lists them: each is named once
 * here and defined once, as `const CliCommand bot_cmd_NAME` (its options,
 * help and run function, which gets the Bot as ctx), in its file: register,
 * save, list, get, delete, loadout in bot_account.c; play, duel, swarm in
 * bot_match.c; replay, verify, matches, watch in bot_replay.c. The table in
 * bot_main.c and the tests' lists (from fight-bot --help) come from this. */
#define BOT_COMMANDS(X)                                                                           \
    X(register) X(save) X(list) X(get) X(delete) X(loadout) X(play) X(duel) X(swarm) X(replay)    \
    X(verify) X(matches) X(watch)
#define BOT_DECLARE_COMMAND(name) extern const CliCommand bot_cmd_##name;
BOT_COMMANDS(BOT_DECLARE_COMMAND)

/* ---- a scripted fighter on its own connection (bot_fighter.c) ---- */

typedef enum BotPhase {
    BOT_IDLE = 0,     /* connected, no match asked for */
    BOT_QUEUED = 1,   /* the queue request is on its way, or answered: waiting for a match */
    BOT_FIGHTING = 2, /* the match is on: the script gives every tick's input */
    BOT_FAILED = 3    /* the connection is lost, or a request was refused (error says) */
} BotPhase;

typedef struct BotFighter {
    ClNet net;
    char name[PROTO_MAX_NAME + 1];
    const ScriptProgram *prog;
    ScriptBot bot;
    ProtoQueue queue; /* what it asks for, every match */
    int phase;
    uint32_t request;      /* the queue request's handle */
    ProtoMatchStart start; /* of the match on, or the last one */
    ProtoMatchEnd end;     /* of the last match */
    long matches;          /* matches it began */
    char error[ERR_MSG_MAX + 128];
    int error_code; /* BOT_FAILED: the err.h code of error */
} BotFighter;

/* Connects (from source, NULL: any address), logs in as name (registering
 * it when this machine or the server does not know it) and makes sure the
 * player has a loadout: one without gets the stock attacks saved and put in
 * it (*gave 1). prog plays every match; q is the queue request to send. */
int bot_fighter_open(BotFighter *f, const char *server, const char *source, const char *name,
                     const ScriptProgram *prog, const ProtoQueue *q, int *gave, Err *e);
/* The same, keeping the fighters beside[0..n) (open already) serviced while
 * f logs in: on a server slow to commit that takes seconds, and ENet gives up
 * a connection nobody polls (cl_while_waiting). */
int bot_fighter_open_beside(BotFighter *f, BotFighter *const *beside, int n, const char *server,
                            const char *source, const char *name, const ScriptProgram *prog,
                            const ProtoQueue *q, int *gave, Err *e);
void bot_fighter_close(BotFighter *f);
/* Sends the queue request (BOT_IDLE to BOT_QUEUED). */
int bot_fighter_queue(BotFighter *f, Err *e);
/* Drives f without waiting: polls its connection, follows the match, gives
 * the script's inputs. 1 when a match ended just now (f->end), 0 otherwise,
 * or a negative err.h code when f failed (f->error says why; every step after
 * returns it again). */
int bot_fighter_step(BotFighter *f);
/* Waits until one of the fighters' connections has something to read, or
 * timeout_ms; ready[i] (may be NULL) says which. */
void bot_fighters_wait(BotFighter *const *f, int n, int timeout_ms, int *ready);

/* What a command works in: its scripts, fighters and a replay, too large
 * for a stack. The Bot's (one command runs at a time, on one thread); made
 * zeroed on the first bot_work and kept until the program ends. */
typedef struct BotWork {
    ScriptProgram prog[2];          /* play and swarm: [0]; duel: both */
    BotFighter fighter[2];          /* play: [0]; duel: both */
    uint8_t blob[REPLAY_MAX_BYTES]; /* replay: the blob fetched */
    Replay replay;                  /* replay, verify: the blob decoded */
} BotWork;
/* ERR_NOMEM (said on stderr as command cmd's) when it cannot be made. */
int bot_work(Bot *bot, const char *cmd, BotWork **out);

/* A stored match checked: its replay fetched on c, decoded, re-simulated
 * (replay_verify) and compared with the final hash its match_end gave; the
 * last state's counts, for summaries. */
typedef struct BotChecked {
    int rc;                /* ERR_OK: verified */
    char why[ERR_MSG_MAX]; /* else what */
    uint32_t ticks;
    uint64_t final_hash;
    int winner;
    int rounds_won[MATCH_FIGHTERS];
    int hits[MATCH_FIGHTERS], parries[MATCH_FIGHTERS], clashes[MATCH_FIGHTERS];
    int damage[MATCH_FIGHTERS];
    size_t bytes; /* the blob's size */
} BotChecked;
int bot_check_match(ClNet *c, const Rig *rig, int64_t match_id, uint64_t want_hash,
                    BotChecked *out);

/* A bot script from FILE, or one of the stock scripts by name ("counter",
 * when no such file exists); messages name FILE and line. */
int bot_load_script(const char *arg, ScriptProgram *out, Err *e);

/* The options every match command takes, --rounds N and --round-seconds S
 * (in a command's table through BOT_RULES_OPTIONS), read into q. */
#define BOT_RULES_OPTIONS                                                                         \
    {"--rounds", CLI_INT, "N", "rounds a fighter needs to win the match (the server's\n"       \
     "default: 2)", NULL, 1, RULES_ROUNDS_TO_WIN_MAX, NULL, 0, 0, NULL},                           \
    {"--round-seconds", CLI_INT, "S", "a round's time limit (the server's default: 60)", NULL,   \
     1, RULES_ROUND_MAX_TICKS / RULES_TICK_HZ, NULL, 0, 0, NULL}
void bot_rules_read(const Cli *cli, ProtoQueue *q);

/* Connects to bot->server and logs in as bot->name, registering it first when
 * create is set (*registered, may be NULL, says whether the server made a new
 * player); 0, or 1 with the reason on standard error. Without create, a name
 * this machine or the server does not know is told how to register. */
int bot_login(Bot *bot, int create, int *registered);

/* ---- what the commands share (bot_util.c) ---- */

/* A positive attack id from arg, or -1 with a message naming what. */
int64_t bot_parse_id(const char *arg, const char *what);
/* The same for any count or id: kind names it ("a match id"). */
int64_t bot_parse_number(const char *arg, const char *what, const char *kind);

#endif
