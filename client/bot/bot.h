/* bot: fight-bot, the testers' headless client, and its command table.
 *
 * fight-bot [--server HOST:PORT] [--as NAME] COMMAND [ARGS...]. Each command is
 * a BotCommand; bot_main.c parses the global options and runs the command,
 * which checks all of its arguments first (a usage error changes nothing) and
 * then calls bot_login: connect and log in with this machine's key for NAME,
 * registering NAME only for the commands that create (register, save). A
 * command returns the exit status: 0 only when every request succeeded, 1 when
 * one failed, 2 for bad usage. Results go to standard output, one line each;
 * problems to standard error, prefixed "fight-bot: ". New commands (matches,
 * scripts) are added as another table entry.
 */
#ifndef FIGHT_BOT_H
#define FIGHT_BOT_H

#include "net/cl_net.h"
#include "sim/rig.h"
#include "sim/script.h"

#include <stdint.h>

typedef struct Bot {
    const char *server; /* "host:port" */
    const char *name;   /* the player to act as */
    ClNet net;
    Rig rig;
    struct BotWork *work; /* bot_work: made on first use, kept to the end */
} Bot;

typedef struct BotCommand {
    const char *name;
    const char *summary;
    const char *usage; /* the full --help text */
    int (*run)(Bot *bot, int argc, char **argv);
} BotCommand;

/* The account commands: register, save, list, get, delete, loadout
 * (bot_account.c). */
extern const BotCommand bot_cmd_register, bot_cmd_save, bot_cmd_list, bot_cmd_get, bot_cmd_delete,
    bot_cmd_loadout;
/* The match commands: play, duel, swarm (bot_match.c); replay, verify,
 * matches, watch (bot_replay.c). */
extern const BotCommand bot_cmd_play, bot_cmd_duel, bot_cmd_swarm, bot_cmd_replay, bot_cmd_verify,
    bot_cmd_matches, bot_cmd_watch;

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

/* Options every match command takes: --rounds N and --round-seconds S into
 * q; 1 when argv[*i] was one of them (and its value taken), 0 when not, -1
 * for a bad value (told). */
int bot_rules_option(const char *cmd, int argc, char **argv, int *i, ProtoQueue *q);

/* Connects to bot->server and logs in as bot->name, registering it first when
 * create is set (*registered, may be NULL, says whether the server made a new
 * player); 0, or 1 with the reason on standard error. Without create, a name
 * this machine or the server does not know is told how to register. */
int bot_login(Bot *bot, int create, int *registered);

/* A positive attack id from arg, or -1 with a message naming what. */
int64_t bot_parse_id(const char *arg, const char *what);
/* The same for any count or id: kind names it ("a match id"). */
int64_t bot_parse_number(const char *arg, const char *what, const char *kind);

#endif
