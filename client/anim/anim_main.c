/* fight-anim: the command-line animation tool. Dispatches to the commands
 * declared in anim.h; every command has its own --help. */
#include "anim/anim.h"

#include <string.h>

static const AnimCommand *const anim_commands[] = {
    &anim_cmd_euler2quat, &anim_cmd_slerp, &anim_cmd_nlerp,      &anim_cmd_axis_angle,
    &anim_cmd_attack,     &anim_cmd_bvh,   &anim_cmd_import_bvh, ANIM_SIM_COMMANDS,
};
#define ANIM_COMMAND_COUNT (sizeof anim_commands / sizeof anim_commands[0])

static void anim_usage(FILE *out)
{
    fprintf(out, "usage: fight-anim COMMAND [ARGS...]\n"
                 "       fight-anim COMMAND --help\n\n"
                 "Animation tools for Fight: quaternion math, attack stats, motion capture.\n"
                 "Angles are degrees; quaternions are x y z w.\n\ncommands:\n");
    for (size_t i = 0; i < ANIM_COMMAND_COUNT; i++)
        fprintf(out, "  %-12s %s\n", anim_commands[i]->name, anim_commands[i]->summary);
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
    for (size_t i = 0; i < ANIM_COMMAND_COUNT; i++) {
        const AnimCommand *c = anim_commands[i];
        if (strcmp(argv[1], c->name) == 0) {
            if (anim_wants_help(argc - 2, argv + 2)) {
                fputs(c->usage, stdout);
                return 0;
            }
            return c->run(argc - 2, argv + 2);
        }
    }
    fprintf(stderr, "fight-anim: unknown command \"%s\" (try fight-anim --help)\n", argv[1]);
    return 2;
}
