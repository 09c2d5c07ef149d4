/* anim: the fight-anim command-line tool's commands.
 *
 * Each command takes the arguments after its name and returns the process exit
 * status (0 success, 1 bad input or a failed check, 2 bad usage). Output goes to
 * stdout, errors to stderr, numbers with 9 significant digits.
 */
#ifndef FIGHT_ANIM_H
#define FIGHT_ANIM_H

#include "base/cli.h"

#include <stdint.h>
#include <stdio.h>

/* The commands, in the order fight-anim --help lists them: each named once
 * here and defined once, as `const CliCommand anim_cmd_NAME` (base/cli.h:
 * its options, help and run function), in its file: euler2quat, slerp,
 * nlerp, axis-angle in anim_math.c; attack in anim_attack.c; bvh and
 * import-bvh in anim_bvh.c; balance in anim_balance.c; golden and match in
 * anim_golden.c. */
#define ANIM_COMMANDS(X)                                                                          \
    X(euler2quat) X(slerp) X(nlerp) X(axis_angle) X(attack) X(bvh) X(import_bvh) X(balance)      \
    X(golden) X(match)
#define ANIM_DECLARE_COMMAND(name) extern const CliCommand anim_cmd_##name;
ANIM_COMMANDS(ANIM_DECLARE_COMMAND)

/* ---- the argument readers the commands share (anim_util.c) ---- */

/* Parses a whole argument as a whole number in [0, max]; 0 or -1 with a
 * message on stderr naming the argument. */
int anim_parse_uint(const char *arg, const char *what, uint64_t max, uint64_t *out);

/* Parses a whole argument as a finite number; 0 or -1 with a message on stderr
 * naming the argument. */
int anim_parse_number(const char *arg, const char *what, double *out);

#endif
