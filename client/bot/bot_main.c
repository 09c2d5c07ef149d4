/* fight-bot: the global options, the command table (BOT_COMMANDS, see bot.h)
 * and the dispatch: each command's own options parsed from its table before
 * it runs. */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BOT_COMMAND_ENTRY(name) &bot_cmd_##name,
static const CliCommand *const bot_commands[] = {BOT_COMMANDS(BOT_COMMAND_ENTRY)};
#define BOT_COMMAND_COUNT ((int)(sizeof bot_commands / sizeof bot_commands[0]))

static const CliOption bot_options[] = {
    {"--server", CLI_STRING, "HOST:PORT", "default $FIGHT_SERVER, else " CL_DEFAULT_SERVER, NULL, 0,
     0, NULL, 0, CLI_NONEMPTY, NULL},
    {"--as", CLI_STRING, "NAME", "the player, default $FIGHT_NAME, else $USER, else \"bot\"",
     NULL, 0, 0, NULL, 0, CLI_NONEMPTY, NULL},
    CLI_END,
};

static const CliCommand bot_program = {
    NULL, "the testers' client",
    "[--server HOST:PORT] [--as NAME] COMMAND [ARGS...]\n"
    "COMMAND --help",
    "The testers' client for fightd. A player is a name and a key pair: this\n"
    "machine keeps the key in ~/.config/fight/keys/NAME.key (or\n"
    "$XDG_CONFIG_HOME/fight/keys/), one per name, good on every server. register\n"
    "(and save, the first time) makes the key and registers NAME on the server;\n"
    "the other commands only log in.\n",
    bot_options, NULL, NULL};

static void bot_usage(FILE *out)
{
    cli_print_help(out, "fight-bot", &bot_program);
    fputc('\n', out);
    cli_print_commands(out, bot_commands, BOT_COMMAND_COUNT);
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
    Cli cli;
    Err e;
    if (cli_parse(&cli, "fight-bot", bot_options, argc - 1, argv + 1, 1, NULL, &e))
        return cli_usage_error(&cli, &e);
    if (cli.help) {
        bot_usage(stdout);
        return 0;
    }
    bot.server = cli_given(&cli, "--server") ? cli_string(&cli, "--server")
                                              : bot_env("FIGHT_SERVER", CL_DEFAULT_SERVER);
    bot.name = cli_given(&cli, "--as") ? cli_string(&cli, "--as")
                                        : bot_env("FIGHT_NAME", bot_env("USER", "bot"));
    if (cli.npos == 0) {
        bot_usage(stderr);
        return 2;
    }
    const CliCommand *cmd = cli_find(bot_commands, BOT_COMMAND_COUNT, cli.pos[0]);
    if (!cmd)
        return cli_fail(&cli, "unknown command \"%s\"", cli.pos[0]);
    if (rig_load_builtin(&bot.rig, &e)) {
        fprintf(stderr, "fight-bot: %s\n", e.msg);
        return 1;
    }
    int status = cli_run_command("fight-bot", cmd, cli.npos - 1, cli.pos + 1, &bot);
    cl_close(&bot.net);
    if (fflush(stdout) != 0)
        status = 1;
    return status;
}
