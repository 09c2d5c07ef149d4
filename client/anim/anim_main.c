/* fight-anim: the command-line animation tool. Dispatches to the commands
 * declared in anim.h (ANIM_COMMANDS); each command's options are parsed from
 * its table before it runs, and every command has its own --help. */
#include "anim/anim.h"

#include <string.h>

#define ANIM_COMMAND_ENTRY(name) &anim_cmd_##name,
static const CliCommand *const anim_commands[] = {ANIM_COMMANDS(ANIM_COMMAND_ENTRY)};
#define ANIM_COMMAND_COUNT ((int)(sizeof anim_commands / sizeof anim_commands[0]))

static void anim_usage(FILE *out)
{
    fprintf(out, "usage: fight-anim COMMAND [ARGS...]\n"
                 "       fight-anim COMMAND --help\n\n"
                 "Animation tools for Fight: quaternion math, attack stats, motion capture.\n"
                 "Angles are degrees; quaternions are x y z w.\n\n");
    cli_print_commands(out, anim_commands, ANIM_COMMAND_COUNT);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        anim_usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0 ||
        strcmp(argv[1], "help") == 0) {
        anim_usage(stdout);
        return 0;
    }
    const CliCommand *c = cli_find(anim_commands, ANIM_COMMAND_COUNT, argv[1]);
    if (!c) {
        fprintf(stderr, "fight-anim: unknown command \"%s\" (try fight-anim --help)\n", argv[1]);
        return 2;
    }
    return cli_run_command("fight-anim", c, argc - 2, argv + 2, NULL);
}
