/* fight-bot: global options, the command table and the connection every
 * command shares (see bot.h). */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const BotCommand *const bot_commands[] = {
    &bot_cmd_register, &bot_cmd_save,    &bot_cmd_list,  &bot_cmd_get,   &bot_cmd_delete,
    &bot_cmd_loadout,  &bot_cmd_play,    &bot_cmd_duel,  &bot_cmd_swarm, &bot_cmd_replay,
    &bot_cmd_verify,   &bot_cmd_matches, &bot_cmd_watch,
};
#define BOT_COMMAND_COUNT (sizeof bot_commands / sizeof bot_commands[0])

int64_t bot_parse_number(const char *arg, const char *what, const char *kind)
{
    char *end = NULL;
    errno = 0;
    long long v = strtoll(arg, &end, 10);
    if (end == arg || *end != '\0' || errno || v < 1) {
        fprintf(stderr, "fight-bot: %s \"%s\" is not %s (a whole number from 1)\n", what, arg,
                kind);
        return -1;
    }
    return (int64_t)v;
}

int64_t bot_parse_id(const char *arg, const char *what)
{
    return bot_parse_number(arg, what, "an attack id");
}

/* NAME as the shell reads it back: bare when it is plain, else quoted. */
static void bot_print_name(FILE *out, const char *name)
{
    int plain = 1;
    for (const char *p = name; *p; p++)
        plain &= (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
                 *p == '.' || *p == '_' || *p == '-';
    if (plain) {
        fputs(name, out);
        return;
    }
    fputc('\'', out);
    for (const char *p = name; *p; p++) {
        if (*p == '\'')
            fputs("'\\''", out);
        else
            fputc(*p, out);
    }
    fputc('\'', out);
}

int bot_login(Bot *bot, int create, int *registered)
{
    Err e;
    if (registered)
        *registered = 0;
    int rc = cl_connect(&bot->net, bot->server, "fight-bot", 0, &e);
    if (!rc)
        rc = create ? cl_account(&bot->net, bot->name, registered, &e)
                    : cl_login_as(&bot->net, bot->name, &e);
    if (!rc)
        return 0;
    fprintf(stderr, "fight-bot: %s", e.msg);
    if (rc == ERR_NOTFOUND && !create) {
        fputs(": run fight-bot --as ", stderr);
        bot_print_name(stderr, bot->name);
        fputs(" register", stderr);
    }
    fputc('\n', stderr);
    cl_close(&bot->net);
    return 1;
}

static void bot_usage(FILE *out)
{
    fprintf(out,
            "usage: fight-bot [--server HOST:PORT] [--as NAME] COMMAND [ARGS...]\n"
            "       fight-bot COMMAND --help\n\n"
            "The testers' client for fightd. A player is a name and a key pair: this\n"
            "machine keeps the key in ~/.config/fight/keys/NAME.key (or\n"
            "$XDG_CONFIG_HOME/fight/keys/), one per name, good on every server. register\n"
            "(and save, the first time) makes the key and registers NAME on the server;\n"
            "the other commands only log in.\n\n"
            "  --server HOST:PORT  default $FIGHT_SERVER, else %s\n"
            "  --as NAME           the player, default $FIGHT_NAME, else $USER, else \"bot\"\n\n"
            "commands:\n",
            CL_DEFAULT_SERVER);
    for (size_t i = 0; i < BOT_COMMAND_COUNT; i++)
        fprintf(out, "  %-10s %s\n", bot_commands[i]->name, bot_commands[i]->summary);
    fprintf(out, "\nExit status: 0 when every request succeeded, 1 when one failed, 2 for "
                 "bad usage.\n");
}

static const char *bot_env(const char *name, const char *fallback)
{
    const char *v = getenv(name);
    return v && v[0] ? v : fallback;
}

int main(int argc, char **argv)
{
    static Bot bot; /* ClNet holds a packet buffer: not on the stack */
    bot.server = bot_env("FIGHT_SERVER", CL_DEFAULT_SERVER);
    bot.name = bot_env("FIGHT_NAME", bot_env("USER", "bot"));
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            bot_usage(stdout);
            return 0;
        }
        if ((strcmp(argv[i], "--server") == 0 || strcmp(argv[i], "--as") == 0)) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fprintf(stderr, "fight-bot: %s needs a value\n", argv[i]);
                return 2;
            }
            if (argv[i][2] == 's')
                bot.server = argv[++i];
            else
                bot.name = argv[++i];
            continue;
        }
        fprintf(stderr, "fight-bot: unknown option \"%s\" (see fight-bot --help)\n", argv[i]);
        return 2;
    }
    if (i >= argc) {
        bot_usage(stderr);
        return 2;
    }
    const BotCommand *cmd = NULL;
    for (size_t k = 0; k < BOT_COMMAND_COUNT; k++)
        if (strcmp(argv[i], bot_commands[k]->name) == 0)
            cmd = bot_commands[k];
    if (!cmd) {
        fprintf(stderr, "fight-bot: unknown command \"%s\" (see fight-bot --help)\n", argv[i]);
        return 2;
    }
    for (int k = i + 1; k < argc; k++)
        if (strcmp(argv[k], "-h") == 0 || strcmp(argv[k], "--help") == 0) {
            fputs(cmd->usage, stdout);
            return 0;
        }
    Err e;
    if (rig_load_builtin(&bot.rig, &e)) {
        fprintf(stderr, "fight-bot: %s\n", e.msg);
        return 1;
    }
    int status = cmd->run(&bot, argc - i - 1, argv + i + 1);
    cl_close(&bot.net);
    if (fflush(stdout) != 0)
        status = 1;
    return status;
}
