/* cl_args: the argument parsers the fight commands share (see cl.h). */
#define _POSIX_C_SOURCE 200809L
#include "app/cl.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int cl_parse_float(const char *arg, const char *what, float lo, float hi, float *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(arg, &end);
    if (end == arg || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "fight: %s: \"%s\" is not a number\n", what, arg);
        return -1;
    }
    if (v < (double)lo || v > (double)hi) {
        fprintf(stderr, "fight: %s: %s is outside [%g, %g]\n", what, arg, (double)lo, (double)hi);
        return -1;
    }
    *out = (float)v;
    return 0;
}

int cl_parse_int(const char *arg, const char *what, int lo, int hi, int *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(arg, &end, 10);
    if (end == arg || *end != '\0' || errno == ERANGE) {
        fprintf(stderr, "fight: %s: \"%s\" is not a whole number\n", what, arg);
        return -1;
    }
    if (v < lo || v > hi) {
        fprintf(stderr, "fight: %s: %s is outside [%d, %d]\n", what, arg, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}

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

const char *cl_option_value(int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        fprintf(stderr, "fight: %s needs a value\n", argv[*i]);
        return NULL;
    }
    (*i)++;
    return argv[*i];
}

double cl_monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}
