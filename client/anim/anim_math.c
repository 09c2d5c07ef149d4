/* anim_math: the quaternion commands of fight-anim. Each takes its numbers as
 * arguments, or with none reads one set per line from standard input (blank
 * lines and lines starting with '#' are skipped, and a '#' after the numbers
 * starts a comment) and prints one result per line. */
#include "anim/anim.h"

#include "io/quat_conv.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ANIM_MAX_VALUES 9
#define ANIM_LINE_MAX 4096

typedef int (*AnimCompute)(const double *v, const char *where);

/* Reads exactly n finite numbers from a line (which it may modify); -1 with a
 * message otherwise. Each token is judged by anim_parse_number, as arguments
 * are, so a number reads and fails the same way on a line as on the command
 * line. */
static int anim_parse_line(char *line, int n, double *v, const char *where, const char *names)
{
    int got = 0;
    char *p = line;
    for (;;) {
        while (*p && isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        char *tok_end = p;
        while (*tok_end && !isspace((unsigned char)*tok_end))
            tok_end++;
        char after = *tok_end;
        *tok_end = '\0';
        double d;
        if (anim_parse_number(p, where, &d))
            return -1;
        *tok_end = after;
        if (got < n)
            v[got] = d;
        got++;
        p = tok_end;
    }
    if (got != n) {
        fprintf(stderr, "fight-anim: %s: expected %d numbers (%s), found %d\n", where, n, names,
                got);
        return -1;
    }
    return 0;
}

static int anim_run(int argc, char **argv, int n, const char *names, AnimCompute compute)
{
    double v[ANIM_MAX_VALUES];
    if (argc > 0) {
        if (argc != n) {
            fprintf(stderr, "fight-anim: expected %d numbers (%s), found %d arguments\n", n, names,
                    argc);
            return 2;
        }
        for (int i = 0; i < n; i++) {
            char what[32];
            snprintf(what, sizeof what, "argument %d", i + 1);
            if (anim_parse_number(argv[i], what, &v[i]))
                return 2;
        }
        return compute(v, "arguments") ? 1 : 0;
    }
    char line[ANIM_LINE_MAX];
    long line_no = 0;
    while (fgets(line, sizeof line, stdin)) {
        line_no++;
        char where[48];
        snprintf(where, sizeof where, "stdin:%ld", line_no);
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n' && !feof(stdin)) {
            fprintf(stderr, "fight-anim: %s: line longer than %d bytes\n", where,
                    ANIM_LINE_MAX - 2);
            return 1;
        }
        char *p = line;
        while (*p && isspace((unsigned char)*p))
            p++;
        char *comment = strchr(p, '#');
        if (comment)
            *comment = '\0'; /* "28 0 0  # the column's case" */
        if (!*p || comment == p)
            continue;
        if (anim_parse_line(p, n, v, where, names) || compute(v, where))
            return 1;
    }
    if (ferror(stdin)) {
        fprintf(stderr, "fight-anim: error reading standard input\n");
        return 1;
    }
    return fflush(stdout) == 0 ? 0 : 1;
}

static void anim_print_quat(Quat q)
{
    /* + 0.0f turns -0 into 0: the sign of a zero is noise to a reader. */
    printf("%.9g %.9g %.9g %.9g\n", (double)(q.x + 0.0f), (double)(q.y + 0.0f),
           (double)(q.z + 0.0f), (double)(q.w + 0.0f));
}

/* Normalises a quaternion given by a person; the zero quaternion is an error. */
static int anim_quat_arg(const double *v, const char *where, const char *which, Quat *out)
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (!(len > 1e-12) || !isfinite(len)) {
        fprintf(stderr, "fight-anim: %s: %s quaternion has zero length\n", where, which);
        return -1;
    }
    *out = quat_make((float)(v[0] / len), (float)(v[1] / len), (float)(v[2] / len),
                     (float)(v[3] / len));
    return 0;
}

static int anim_euler2quat(const double *v, const char *where)
{
    (void)where;
    anim_print_quat(quat_from_euler_deg(vec3_make((float)v[0], (float)v[1], (float)v[2])));
    return 0;
}

static int anim_interp(const double *v, const char *where, int nlerp)
{
    Quat a, b;
    if (anim_quat_arg(v, where, "first", &a) || anim_quat_arg(v + 4, where, "second", &b))
        return -1;
    float t = (float)v[8];
    anim_print_quat(nlerp ? quat_nlerp(a, b, t) : quat_slerp(a, b, t));
    return 0;
}

static int anim_slerp(const double *v, const char *where)
{
    return anim_interp(v, where, 0);
}
static int anim_nlerp(const double *v, const char *where)
{
    return anim_interp(v, where, 1);
}

static int anim_axis_angle(const double *v, const char *where)
{
    Quat q;
    if (anim_quat_arg(v, where, "the", &q))
        return -1;
    Vec3 axis;
    float angle;
    quat_to_axis_angle(q, &axis, &angle);
    printf("%.9g %.9g %.9g %.9g\n", (double)axis.x, (double)axis.y, (double)axis.z,
           (double)angle * (180.0 / 3.14159265358979323846));
    return 0;
}

static int anim_run_euler2quat(void *ctx, Cli *cli)
{
    (void)ctx;
    return anim_run(cli->npos, cli->pos, 3, "X Y Z", anim_euler2quat);
}
static int anim_run_slerp(void *ctx, Cli *cli)
{
    (void)ctx;
    return anim_run(cli->npos, cli->pos, 9, "x1 y1 z1 w1 x2 y2 z2 w2 t", anim_slerp);
}
static int anim_run_nlerp(void *ctx, Cli *cli)
{
    (void)ctx;
    return anim_run(cli->npos, cli->pos, 9, "x1 y1 z1 w1 x2 y2 z2 w2 t", anim_nlerp);
}
static int anim_run_axis_angle(void *ctx, Cli *cli)
{
    (void)ctx;
    return anim_run(cli->npos, cli->pos, 4, "x y z w", anim_axis_angle);
}

#define ANIM_BATCH_NOTE                                                                            \
    "With no numbers, reads one set per line from standard input and prints one\n"                 \
    "result per line; blank lines and lines starting with # are skipped, and a #\n"                \
    "after the numbers starts a comment. The first bad line stops the run with a\n"                \
    "message naming it and exit status 1.\n"

const CliCommand anim_cmd_euler2quat = {
    "euler2quat", "Euler angles (degrees) to a quaternion",
    "[X Y Z]",
    "Prints the unit quaternion `x y z w` of the rotation R = Rz * Ry * Rx\n"
    "(X applied first, then Y, then Z, about fixed axes), angles in degrees.\n"
    "Negative angles are numbers, not options: fight-anim euler2quat -332 0 0\n\n" ANIM_BATCH_NOTE,
    NULL, NULL, anim_run_euler2quat};

const CliCommand anim_cmd_slerp = {
    "slerp", "spherical linear interpolation of two quaternions",
    "[x1 y1 z1 w1 x2 y2 z2 w2 t]",
    "Prints `x y z w`, the rotation a fraction t of the way from the first to the\n"
    "second along the shortest arc. Inputs are normalised (zero is an error); t is\n"
    "clamped to [0, 1]. Above a dot product of 0.9995 it falls back to nlerp.\n\n" ANIM_BATCH_NOTE,
    NULL, NULL, anim_run_slerp};

const CliCommand anim_cmd_nlerp = {
    "nlerp", "normalised linear interpolation (the LERP mode)",
    "[x1 y1 z1 w1 x2 y2 z2 w2 t]",
    "Prints `x y z w`: the normalised lerp along the shortest path. Moves faster in\n"
    "the middle of the arc than slerp. Inputs are normalised; t is clamped to [0, "
    "1].\n\n" ANIM_BATCH_NOTE,
    NULL, NULL, anim_run_nlerp};

const CliCommand anim_cmd_axis_angle = {
    "axis-angle", "a quaternion as a unit axis and an angle in degrees",
    "[x y z w]",
    "Prints `ax ay az degrees`: the unit axis and the angle in [0, 180] of the\n"
    "rotation (q and -q are the same rotation). The identity prints 1 0 0 0.\n\n" ANIM_BATCH_NOTE,
    NULL, NULL, anim_run_axis_angle};
