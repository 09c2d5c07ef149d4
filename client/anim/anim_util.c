/* anim_util: the argument readers fight-anim's commands share (see anim.h).
 * Kept apart from anim_main.c, which dispatches to the commands, so that no
 * command file and the main file depend on each other. */
#include "anim/anim.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int anim_parse_uint(const char *arg, const char *what, uint64_t max, uint64_t *out)
{
    char *end = NULL;
    errno = 0;
    if (arg[0] < '0' || arg[0] > '9') {
        fprintf(stderr, "fight-anim: %s: \"%s\" is not a whole number\n", what, arg);
        return -1;
    }
    unsigned long long v = strtoull(arg, &end, 10);
    if (*end != '\0') {
        fprintf(stderr, "fight-anim: %s: \"%s\" is not a whole number\n", what, arg);
        return -1;
    }
    if (errno == ERANGE || v > max) {
        fprintf(stderr, "fight-anim: %s: %s is more than %llu\n", what, arg,
                (unsigned long long)max);
        return -1;
    }
    *out = v;
    return 0;
}

int anim_parse_number(const char *arg, const char *what, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(arg, &end);
    if (end == arg || *end != '\0') {
        fprintf(stderr, "fight-anim: %s: \"%s\" is not a number\n", what, arg);
        return -1;
    }
    if (!isfinite(v) || errno == ERANGE) {
        fprintf(stderr, "fight-anim: %s: \"%s\" is not a finite number\n", what, arg);
        return -1;
    }
    *out = v;
    return 0;
}
