/* bot_util: what fight-bot's commands share: logging in as the player and
 * reading the ids of their arguments (see bot.h). Kept apart from
 * bot_main.c, which dispatches to the commands, so that no command file and
 * the main file depend on each other. */
#define _POSIX_C_SOURCE 200809L
#include "bot/bot.h"

#include "base/cli.h"

#include <limits.h>
#include <stdio.h>

int64_t bot_parse_number(const char *arg, const char *what, const char *kind)
{
    long long v = 0;
    if (cli_parse_int(arg, what, 1, LLONG_MAX, &v, NULL)) {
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
