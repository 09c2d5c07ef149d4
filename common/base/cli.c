/* cli: option tables, parsing, range checks and help (see cli.h). */
#include "base/cli.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

int cli_parse_int(const char *arg, const char *what, long long lo, long long hi, long long *out,
                  Err *e)
{
    char *end = NULL;
    errno = 0;
    long long v = arg ? strtoll(arg, &end, 10) : 0;
    if (!arg || end == arg || *end != '\0' || errno || v < lo || v > hi) {
        if (hi == LLONG_MAX)
            return err_set(e, ERR_RANGE, "%s needs a whole number from %lld, not \"%s\"", what, lo,
                           arg ? arg : "");
        return err_set(e, ERR_RANGE, "%s needs a whole number in %lld .. %lld, not \"%s\"", what,
                       lo, hi, arg ? arg : "");
    }
    *out = v;
    return ERR_OK;
}

int cli_parse_number(const char *arg, const char *what, double lo, double hi, double *out, Err *e)
{
    char *end = NULL;
    errno = 0;
    double v = arg ? strtod(arg, &end) : 0.0;
    int any = lo == 0.0 && hi == 0.0;
    if (!arg || end == arg || *end != '\0' || errno == ERANGE || !isfinite(v) ||
        (!any && (v < lo || v > hi))) {
        if (any)
            return err_set(e, ERR_RANGE, "%s needs a finite number, not \"%s\"", what,
                           arg ? arg : "");
        return err_set(e, ERR_RANGE, "%s needs a number in %g .. %g, not \"%s\"", what, lo, hi,
                       arg ? arg : "");
    }
    *out = v;
    return ERR_OK;
}

static long long cli_hi(const CliOption *o)
{
    return o->hi >= CLI_UNBOUNDED ? LLONG_MAX : (long long)o->hi;
}

/* The range as the help and the messages say it: "0 .. 65535", "from 1". */
static void cli_range(const CliOption *o, char *out, size_t size)
{
    if (o->type == CLI_INT && cli_hi(o) == LLONG_MAX)
        snprintf(out, size, "from %lld", (long long)o->lo);
    else if (o->type == CLI_INT)
        snprintf(out, size, "in %lld .. %lld", (long long)o->lo, cli_hi(o));
    else
        snprintf(out, size, "in %g .. %g", o->lo, o->hi);
}

/* What the value of o must be, for "--x needs ...". */
static void cli_wants(const CliOption *o, char *out, size_t size)
{
    switch (o->type) {
    case CLI_INT:
    case CLI_NUMBER: {
        char range[64];
        cli_range(o, range, sizeof range);
        if (o->type == CLI_NUMBER && o->lo == 0.0 && o->hi == 0.0)
            snprintf(out, size, "a finite number");
        else
            snprintf(out, size, "a %s %s", o->type == CLI_INT ? "whole number" : "number", range);
        break;
    }
    case CLI_CHOICE: {
        size_t n = (size_t)snprintf(out, size, "one of");
        for (int k = 0; o->choices[k] && n < size; k++)
            n += (size_t)snprintf(out + n, size - n, "%s %s", k ? "," : "", o->choices[k]);
        break;
    }
    default:
        if (o->value && strchr(o->value, '='))
            snprintf(out, size, "%s", o->value); /* NAME=N says more than "a value" */
        else
            snprintf(out, size, "a value");
        break;
    }
}

/* Checks and records one value of option k. */
static int cli_take(Cli *cli, int k, const char *v, Err *e)
{
    const CliOption *o = &cli->options[k];
    CliValue *cv = &cli->value[k];
    char wants[256];
    cli_wants(o, wants, sizeof wants);
    switch (o->type) {
    case CLI_FLAG:
        break;
    case CLI_INT:
        if (cli_parse_int(v, o->name, (long long)o->lo, cli_hi(o), &cv->i, e))
            return e ? e->code : ERR_RANGE;
        break;
    case CLI_NUMBER:
        if (cli_parse_number(v, o->name, o->lo, o->hi, &cv->d, e))
            return e ? e->code : ERR_RANGE;
        break;
    case CLI_CHOICE: {
        int found = -1;
        for (int c = 0; o->choices[c]; c++)
            if (strcmp(o->choices[c], v) == 0)
                found = c;
        if (found < 0)
            return err_set(e, ERR_RANGE, "%s needs %s, not \"%s\"", o->name, wants, v);
        cv->choice = found;
        break;
    }
    case CLI_STRING:
    case CLI_PATH:
        if (!v[0] && (o->type == CLI_PATH || (o->flags & CLI_NONEMPTY)))
            return err_set(e, ERR_INVALID, "%s needs %s", o->name, wants);
        break;
    }
    return ERR_OK;
}

static int cli_index(const Cli *cli, const char *name, size_t len)
{
    for (int k = 0; k < cli->noptions; k++)
        if (strlen(cli->options[k].name) == len && strncmp(cli->options[k].name, name, len) == 0)
            return k;
    return -1;
}

static int cli_is_option(const char *a)
{
    return (a[0] == '-' && a[1] == '-' && a[2]) || strcmp(a, "-h") == 0;
}

int cli_parse(Cli *cli, const char *prog, const CliOption *options, int argc, char **argv,
              int stop_at_positional, void *ctx, Err *e)
{
    memset(cli, 0, sizeof *cli);
    cli->prog = prog;
    cli->options = options;
    cli->ctx = ctx;
    cli->pos = argv;
    while (options && options[cli->noptions].name) {
        if (cli->noptions == CLI_MAX_OPTIONS)
            return err_set(e, ERR_LIMIT, "%s: more than %d options in one table", prog,
                           CLI_MAX_OPTIONS);
        cli->noptions++;
    }
    for (int k = 0; k < cli->noptions; k++) {
        cli->value[k].choice = -1;
        if (options[k].def && cli_take(cli, k, options[k].def, e))
            return err_prefix(e, "the default of");
    }
    for (int i = 0; i < argc; i++) {
        char *a = argv[i];
        if (!cli_is_option(a)) {
            if (stop_at_positional) {
                for (int k = i; k < argc; k++)
                    argv[cli->npos++] = argv[k];
                break;
            }
            argv[cli->npos++] = a; /* npos <= i: nothing unread is overwritten */
            continue;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            cli->help = 1;
            continue;
        }
        const char *eq = strchr(a, '=');
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        int k = cli_index(cli, a, len);
        if (k < 0)
            return err_set(e, ERR_INVALID, "unknown option \"%.*s\"", (int)len, a);
        const CliOption *o = &options[k];
        CliValue *cv = &cli->value[k];
        const char *v = NULL;
        if (o->type == CLI_FLAG) {
            if (eq)
                return err_set(e, ERR_INVALID, "%s takes no value (\"%s\")", o->name, a);
        } else if (eq) {
            v = eq + 1;
        } else if (i + 1 < argc) {
            v = argv[++i];
        } else {
            char wants[256];
            cli_wants(o, wants, sizeof wants);
            return err_set(e, ERR_INVALID, "%s needs %s", o->name, wants);
        }
        int most = o->most > 0 ? o->most : 1;
        if (cv->count >= most)
            return err_set(e, ERR_INVALID, "%s is given more than %d time%s", o->name, most,
                           most == 1 ? "" : "s");
        int rc = cli_take(cli, k, v ? v : "", e);
        if (rc)
            return rc;
        if (o->apply && (rc = o->apply(ctx, v, e)) != ERR_OK)
            return rc;
        if (cv->count >= CLI_MAX_TIMES) /* keep the last ones */
            memmove(cv->text, cv->text + 1, sizeof cv->text - sizeof cv->text[0]);
        cv->text[cv->count < CLI_MAX_TIMES ? cv->count : CLI_MAX_TIMES - 1] = v;
        cv->count++;
    }
    return ERR_OK;
}

int cli_usage_error(const Cli *cli, const Err *e)
{
    if (strstr(e->msg, "--help")) /* it says where to look already */
        fprintf(stderr, "%s: %s\n", cli->prog, e->msg);
    else
        fprintf(stderr, "%s: %s (see %s --help)\n", cli->prog, e->msg, cli->prog);
    return 2;
}

int cli_fail(const Cli *cli, const char *fmt, ...)
{
    Err e;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e.msg, sizeof e.msg, fmt, ap);
    va_end(ap);
    return cli_usage_error(cli, &e);
}

static const CliValue *cli_find_value(const Cli *cli, const char *name, const CliOption **o)
{
    int k = cli_index(cli, name, strlen(name));
    if (k < 0)
        return NULL;
    if (o)
        *o = &cli->options[k];
    return &cli->value[k];
}

const CliValue *cli_value(const Cli *cli, const char *name)
{
    return cli_find_value(cli, name, NULL);
}

int cli_given(const Cli *cli, const char *name)
{
    const CliValue *v = cli_value(cli, name);
    return v ? v->count : 0;
}

int cli_flag(const Cli *cli, const char *name)
{
    return cli_given(cli, name) > 0;
}

long long cli_int(const Cli *cli, const char *name)
{
    const CliValue *v = cli_value(cli, name);
    return v ? v->i : 0;
}

double cli_number(const Cli *cli, const char *name)
{
    const CliValue *v = cli_value(cli, name);
    return v ? v->d : 0.0;
}

const char *cli_string(const Cli *cli, const char *name)
{
    const CliOption *o = NULL;
    const CliValue *v = cli_find_value(cli, name, &o);
    if (!v)
        return NULL;
    if (v->count)
        return v->text[v->count < CLI_MAX_TIMES ? v->count - 1 : CLI_MAX_TIMES - 1];
    return o->def;
}

int cli_choice(const Cli *cli, const char *name)
{
    const CliValue *v = cli_value(cli, name);
    return v ? v->choice : -1;
}

int cli_wants_help(int argc, char **argv)
{
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0)
            return 1;
    return 0;
}

int cli_run_command(const char *prog, const CliCommand *cmd, int argc, char **argv, void *ctx)
{
    if (cli_wants_help(argc, argv)) {
        cli_print_help(stdout, prog, cmd);
        return 0;
    }
    char name[96];
    snprintf(name, sizeof name, "%s %s", prog, cmd->name);
    Cli cli;
    Err e;
    if (cli_parse(&cli, name, cmd->options, argc, argv, 0, ctx, &e))
        return cli_usage_error(&cli, &e);
    return cmd->run(ctx, &cli);
}

const CliCommand *cli_find(const CliCommand *const *cmds, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(cmds[i]->name, name) == 0)
            return cmds[i];
    return NULL;
}

/* Prints text, each line after a newline indented by indent. */
static void cli_print_indented(FILE *out, const char *text, int indent)
{
    for (const char *p = text; *p; p++) {
        fputc(*p, out);
        if (*p == '\n' && p[1])
            fprintf(out, "%*s", indent, "");
    }
}

void cli_print_options(FILE *out, const CliOption *options)
{
    int width = 0;
    for (const CliOption *o = options; o && o->name; o++) {
        int w = (int)strlen(o->name) + (o->value ? 1 + (int)strlen(o->value) : 0);
        if (w > width && w <= 22)
            width = w;
    }
    for (const CliOption *o = options; o && o->name; o++) {
        if (o->flags & CLI_HIDDEN)
            continue;
        char left[128];
        snprintf(left, sizeof left, "%s%s%s", o->name, o->value ? " " : "",
                 o->value ? o->value : "");
        int indent = 2 + width + 2;
        if ((int)strlen(left) > width)
            fprintf(out, "  %s\n%*s", left, indent, "");
        else
            fprintf(out, "  %-*s  ", width, left);
        cli_print_indented(out, o->help ? o->help : "", indent);
        char range[96] = "";
        if (o->type == CLI_INT || (o->type == CLI_NUMBER && !(o->lo == 0.0 && o->hi == 0.0))) {
            cli_range(o, range, sizeof range);
            if (range[0] == 'i') /* "in 0 .. 9" reads "0 .. 9" in brackets */
                memmove(range, range + 3, strlen(range + 3) + 1);
        }
        else if (o->type == CLI_CHOICE) {
            size_t n = 0;
            for (int k = 0; o->choices[k] && n < sizeof range; k++)
                n += (size_t)snprintf(range + n, sizeof range - n, "%s%s", k ? ", " : "",
                                      o->choices[k]);
        }
        char tail[192] = "";
        if (range[0] && o->def)
            snprintf(tail, sizeof tail, "(%s; default %s)", range, o->def);
        else if (range[0])
            snprintf(tail, sizeof tail, "(%s)", range);
        else if (o->def)
            snprintf(tail, sizeof tail, "(default %s)", o->def);
        /* After the help's last line, or on a line of its own past 79 columns. */
        const char *last = o->help ? strrchr(o->help, '\n') : NULL;
        last = last ? last + 1 : o->help ? o->help : "";
        if (tail[0] && indent + (int)strlen(last) + 1 + (int)strlen(tail) > 79)
            fprintf(out, "\n%*s%s", indent, "", tail);
        else if (tail[0])
            fprintf(out, "%s%s", last[0] ? " " : "", tail);
        fputc('\n', out);
    }
}

void cli_print_help(FILE *out, const char *prog, const CliCommand *cmd)
{
    char head[128];
    int named = cmd->name && cmd->name[0];
    snprintf(head, sizeof head, "%s%s%s", prog, named ? " " : "", named ? cmd->name : "");
    /* One usage per line; a line that starts with a space goes on with the
     * usage above it, under its first argument. */
    const char *s = cmd->synopsis ? cmd->synopsis : "";
    fprintf(out, "usage: %s", head);
    for (int first = 1; *s; first = 0) {
        size_t n = strcspn(s, "\n");
        if (s[0] == ' ') {
            size_t skip = strspn(s, " ");
            fprintf(out, "\n%*s%.*s", 7 + (int)strlen(head) + 1, "", (int)(n - skip), s + skip);
        } else {
            fprintf(out, "%s%s %.*s", first ? "" : "\n       ", first ? "" : head, (int)n, s);
        }
        s += n + (s[n] == '\n');
    }
    fputc('\n', out);
    if (cmd->about)
        fprintf(out, "\n%s", cmd->about);
    int any = 0;
    for (const CliOption *o = cmd->options; o && o->name; o++)
        any |= !(o->flags & CLI_HIDDEN);
    if (any) {
        fprintf(out, "\noptions:\n");
        cli_print_options(out, cmd->options);
    }
    if (cmd->after)
        fprintf(out, "\n%s", cmd->after);
}

void cli_print_commands(FILE *out, const CliCommand *const *cmds, int n)
{
    int width = 0;
    for (int i = 0; i < n; i++)
        if ((int)strlen(cmds[i]->name) > width)
            width = (int)strlen(cmds[i]->name);
    fprintf(out, "commands:\n");
    for (int i = 0; i < n; i++)
        if (cmds[i]->summary)
            fprintf(out, "  %-*s  %s\n", width, cmds[i]->name, cmds[i]->summary);
}
