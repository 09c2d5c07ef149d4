/* fight: the game. The command table, the signals, and the one global this
 * program has: the flag SIGINT and SIGTERM raise so that every mode ends its
 * frame, saves what it must and closes cleanly. */
#define _POSIX_C_SOURCE 200809L
#include "app/cl.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>

static volatile sig_atomic_t cl_stop;

static void cl_on_signal(int sig)
{
    (void)sig;
    cl_stop = 1;
}

static const CliCommand *const cl_commands[] = {&cl_cmd_edit,  &cl_cmd_play,   &cl_cmd_fight,
                                                &cl_cmd_replay, &cl_cmd_watch, &cl_cmd_render,
                                                &cl_cmd_bench};
#define CL_COMMAND_COUNT ((int)(sizeof cl_commands / sizeof cl_commands[0]))

static void cl_usage(FILE *out)
{
    fputs("usage: fight [edit] [ATTACK.json] [--server HOST:PORT] [--as NAME]\n"
            "       fight play [--port N] [--db PATH] [--as NAME]\n"
            "       fight fight [--bot NAME] [--attack FILE]... [options]\n"
            "       fight fight --server HOST:PORT [--bot NAME | --queue]\n"
            "       fight replay FILE [--tick N] [options]\n"
            "       fight replay --server HOST:PORT MATCH_ID | --list mine|recent\n"
            "       fight watch [MATCH_ID] --server HOST:PORT\n"
            "       fight render --attack FILE --blend T --out FILE.png [options]\n"
            "       fight COMMAND --help\n\n"
            "Fight's game client. With no command it opens the attack editor (on ATTACK.json,\n"
            "or on a stock attack): pose the arm, set the start and end keys, watch the swing\n"
            "and its stats, save it to a file or to a server, and fight a bot with it.\n\n",
          out);
    cli_print_commands(out, cl_commands, CL_COMMAND_COUNT);
    fprintf(out, "\nExit status: 0 done, 1 failed (no display, a bad file), 2 bad usage.\n");
}

int main(int argc, char **argv)
{
    ClRun run = {&cl_stop, cl_monotonic_s()};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = cl_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    const CliCommand *cmd = &cl_cmd_edit;
    int first = 1;
    if (argc >= 2) {
        if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0 ||
            strcmp(argv[1], "help") == 0) {
            cl_usage(stdout);
            return 0;
        }
        const CliCommand *named = cli_find(cl_commands, CL_COMMAND_COUNT, argv[1]);
        if (named) {
            cmd = named;
            first = 2;
        }
    }
    return cli_run_command("fight", cmd, argc - first, argv + first, &run);
}
