/* cl_args: what the fight commands share beyond their option tables: the
 * window size reader and the clock (see cl.h). */
#define _POSIX_C_SOURCE 200809L
#include "app/cl.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int cl_parse_size(const char *arg, const char *what, int lo, int hi, int *w, int *h)
{
    char *x = NULL, *end = NULL;
    errno = 0;
    long a = strtol(arg, &x, 10);
    if (x == arg || (*x != 'x' && *x != 'X')) {
        fprintf(stderr, "fight: %s: \"%s\" is not WIDTHxHEIGHT (e.g. 640x360)\n", what, arg);
        return -1;
    }
    long b = strtol(x + 1, &end, 10);
    if (end == x + 1 || *end != '\0' || errno == ERANGE) {
        fprintf(stderr, "fight: %s: \"%s\" is not WIDTHxHEIGHT (e.g. 640x360)\n", what, arg);
        return -1;
    }
    if (a < lo || a > hi || b < lo || b > hi) {
        fprintf(stderr, "fight: %s: %ldx%ld is outside %dx%d .. %dx%d\n", what, a, b, lo, lo, hi,
                hi);
        return -1;
    }
    *w = (int)a;
    *h = (int)b;
    return 0;
}

double cl_monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}
