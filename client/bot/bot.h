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

#include "cl_net.h"
#include "rig.h"

#include <stdint.h>

typedef struct Bot {
    const char *server; /* "host:port" */
    const char *name;   /* the player to act as */
    ClNet net;
    Rig rig;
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

/* Connects to bot->server and logs in as bot->name, registering it first when
 * create is set (*registered, may be NULL, says whether the server made a new
 * player); 0, or 1 with the reason on standard error. Without create, a name
 * this machine or the server does not know is told how to register. */
int bot_login(Bot *bot, int create, int *registered);

/* A positive attack id from arg, or -1 with a message naming what. */
int64_t bot_parse_id(const char *arg, const char *what);

#endif
