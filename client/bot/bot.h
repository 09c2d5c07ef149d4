/* bot: fight-bot, the testers' headless client, and its command table.
 *
 * fight-bot [--server HOST:PORT] [--as NAME] COMMAND [ARGS...]. Each command is
 * a BotCommand; bot_main.c parses the global options and runs the command,
 * which checks its own arguments first and then calls bot_login (connect, log
 * in, or register NAME on first use, keeping the token with cl_cred). A command
 * returns the exit status: 0 only when every request succeeded, 1 when one
 * failed, 2 for bad usage. Results go to standard output, one line each;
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

/* The account commands: save, list, get, delete, loadout (bot_account.c). */
extern const BotCommand bot_cmd_save, bot_cmd_list, bot_cmd_get, bot_cmd_delete, bot_cmd_loadout;

/* Connects to bot->server and logs in as bot->name; 0, or 1 with the reason
 * on standard error. */
int bot_login(Bot *bot);

/* A positive attack id from arg, or -1 with a message naming what. */
int64_t bot_parse_id(const char *arg, const char *what);

#endif
