/* anim: the fight-anim command-line tool's commands.
 *
 * Each command takes the arguments after its name and returns the process exit
 * status (0 success, 1 bad input or a failed check, 2 bad usage). Output goes to
 * stdout, errors to stderr, numbers with 9 significant digits.
 */
#ifndef FIGHT_ANIM_H
#define FIGHT_ANIM_H

#include <stdint.h>
#include <stdio.h>

typedef struct AnimCommand {
    const char *name;
    const char *summary;
    const char *usage; /* the full --help text */
    int (*run)(int argc, char **argv);
} AnimCommand;

/* The math commands: euler2quat, slerp, nlerp, axis-angle (anim_math.c). */
extern const AnimCommand anim_cmd_euler2quat, anim_cmd_slerp, anim_cmd_nlerp, anim_cmd_axis_angle;
/* The attack command (anim_attack.c). */
extern const AnimCommand anim_cmd_attack;
/* The motion capture commands: bvh, import-bvh (anim_bvh.c). */
extern const AnimCommand anim_cmd_bvh, anim_cmd_import_bvh;

/* The simulation's commands: balance (anim_balance.c), golden and match
 * (anim_golden.c); ANIM_SIM_COMMANDS is their entries in anim_main.c's table. */
extern const AnimCommand anim_cmd_balance, anim_cmd_golden, anim_cmd_match;
#define ANIM_SIM_COMMANDS &anim_cmd_balance, &anim_cmd_golden, &anim_cmd_match

/* ---- the argument readers the commands share (anim_util.c) ---- */

/* Parses a whole argument as a whole number in [0, max]; 0 or -1 with a
 * message on stderr naming the argument. */
int anim_parse_uint(const char *arg, const char *what, uint64_t max, uint64_t *out);

/* Parses a whole argument as a finite number; 0 or -1 with a message on stderr
 * naming the argument. */
int anim_parse_number(const char *arg, const char *what, double *out);

/* 1 if argv holds -h or --help. */
int anim_wants_help(int argc, char **argv);

#endif
