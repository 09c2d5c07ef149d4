/* cli: one option table per program, and what every program gets from it.
 *
 * A program (or each of its commands) declares its options once, as a table
 * of CliOption ending with a zero entry: the name ("--port"), the type, what
 * the value is called in the help ("N"), a help line, the default and, for
 * numbers, the range. From the table it gets the parsing of argv (both
 * "--opt value" and "--opt=value"), the range checks with one wording for
 * every program, the --help text and, through cli_usage_error, the one-line
 * error and exit status 2 of a bad command line. fightd's --limit table
 * (server/sv_admit.c) is the same idea for its limits.
 *
 * A command is a CliCommand: its name, one summary line, its usage line(s),
 * the text of its help, its option table and its run function; a program's
 * commands are an array of them, which both the dispatch and the help list
 * come from. Nothing here allocates: parsed values point into argv.
 */
#ifndef FIGHT_CLI_H
#define FIGHT_CLI_H

#include "base/err.h"

#include <stdio.h>

typedef enum CliType {
    CLI_FLAG = 0, /* no value: given or not */
    CLI_INT,      /* a whole number in [lo, hi] */
    CLI_NUMBER,   /* a finite number in [lo, hi] (lo == hi == 0: any finite number) */
    CLI_STRING,   /* any text (CLI_NONEMPTY: not "") */
    CLI_CHOICE,   /* one of choices[] */
    CLI_PATH      /* a file or folder name: never "" */
} CliType;

enum {
    CLI_NONEMPTY = 1 << 0, /* CLI_STRING: "" is refused as a missing value */
    CLI_HIDDEN = 1 << 1    /* parsed, but not listed by --help (a test's option) */
};

/* A number's macro as the text a default is: CLI_TEXT(SV_DEFAULT_PORT). */
#define CLI_TEXT(x) CLI_TEXT_(x)
#define CLI_TEXT_(x) #x

#define CLI_MAX_OPTIONS 40 /* options in one table */
#define CLI_MAX_TIMES 8    /* values kept for an option given more than once */
#define CLI_MANY 1000000   /* CliOption.most: any number of times (each applied) */
#define CLI_UNBOUNDED 9e18 /* CliOption.hi of a CLI_INT with no upper end (an id) */

typedef struct CliOption {
    const char *name;  /* "--port"; NULL ends the table */
    CliType type;
    const char *value; /* the value's name in the help: "N", "HOST:PORT" */
    const char *help;  /* what it does; a '\n' starts a continuation line */
    const char *def;   /* the default, as text (parsed like a given value), or NULL */
    double lo, hi;     /* CLI_INT, CLI_NUMBER: the range, both ends allowed */
    const char *const *choices; /* CLI_CHOICE: the allowed words, NULL-terminated */
    int most;          /* times it may be given: 0 means once */
    int flags;         /* CLI_NONEMPTY, CLI_HIDDEN */
    /* Called with each value given (CLI_MANY options keep only the last
     * CLI_MAX_TIMES): ERR_OK, or an error whose message names the problem. */
    int (*apply)(void *ctx, const char *value, Err *e);
} CliOption;

/* The zero entry that ends a table. */
#define CLI_END {NULL, CLI_FLAG, NULL, NULL, NULL, 0, 0, NULL, 0, 0, NULL}

typedef struct CliValue {
    int count;                       /* times given */
    const char *text[CLI_MAX_TIMES]; /* each value as given, in order */
    long long i;                     /* CLI_INT: the last value (else the default) */
    double d;                        /* CLI_NUMBER: the last value (else the default) */
    int choice;                      /* CLI_CHOICE: its index in choices[] */
} CliValue;

/* One parsed command line. */
typedef struct Cli {
    const char *prog;         /* "fightd", "fight-bot save": the prefix of messages */
    const CliOption *options; /* the table */
    int noptions;
    CliValue value[CLI_MAX_OPTIONS];
    char **pos; /* the positional arguments, in order (argv, reordered) */
    int npos;
    int help;  /* -h or --help was given */
    void *ctx; /* given to the options' apply */
} Cli;

typedef struct CliCommand {
    const char *name;     /* "save" */
    const char *summary;  /* one line, for the program's list of commands */
    const char *synopsis; /* after "usage: PROG NAME ": one usage per line */
    const char *about;    /* the help's text between the usage and the options, or NULL */
    const CliOption *options; /* may be NULL: none */
    const char *after;    /* the help's text after the options, or NULL */
    int (*run)(void *ctx, Cli *cli);
} CliCommand;

/* Parses argv[0 .. argc) against options (prog names the program, or
 * "program command", in messages). With stop_at_positional, parsing ends at
 * the first positional argument, which with everything after it is left in
 * cli->pos unparsed (a program's global options before its command);
 * otherwise options and positional arguments may come in any order, and
 * cli->pos holds the positional ones in order. An argument is an option when
 * it starts with "--" (and is more than that) or is -h; "-", "-3.5" and
 * other text are positional. argv is reordered in place. ERR_OK; ERR_INVALID
 * (unknown option, missing value, given too often) or ERR_RANGE (a value not
 * of its type or outside its range), e's message naming the option, the
 * value and what is allowed; an apply's error as it gave it. */
int cli_parse(Cli *cli, const char *prog, const CliOption *options, int argc, char **argv,
              int stop_at_positional, void *ctx, Err *e);

/* Prints "PROG: MESSAGE (see PROG --help)" on standard error (the hint left
 * out when the message names --help itself); returns 2, the exit status of
 * a bad command line. */
int cli_usage_error(const Cli *cli, const Err *e);
/* The same for an error the program found itself (a printf format). */
int cli_fail(const Cli *cli, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The values, by option name (one of the table's). */
int cli_given(const Cli *cli, const char *name); /* times given */
int cli_flag(const Cli *cli, const char *name);  /* 1 if given */
long long cli_int(const Cli *cli, const char *name);
double cli_number(const Cli *cli, const char *name);
const char *cli_string(const Cli *cli, const char *name); /* the last value, the default or NULL */
int cli_choice(const Cli *cli, const char *name);         /* index in choices[], -1: none */
const CliValue *cli_value(const Cli *cli, const char *name);

/* 1 when argv[0 .. argc) holds -h or --help anywhere (every program reads
 * help this way: even after an option that wants a value). */
int cli_wants_help(int argc, char **argv);

/* Runs command cmd of program prog on its arguments argv[0 .. argc): its
 * help when they ask for it (exit status 0), else its options parsed from
 * its table ("PROG NAME" in messages; a bad one: exit status 2) and its run
 * given ctx. Returns the exit status. */
int cli_run_command(const char *prog, const CliCommand *cmd, int argc, char **argv, void *ctx);

/* A command of cmds[0 .. n) by name, or NULL. */
const CliCommand *cli_find(const CliCommand *const *cmds, int n, const char *name);

/* The help of command cmd of program prog (cmd->name NULL or "": the program
 * itself): "usage: PROG NAME SYNOPSIS", the about text, "options:" with one
 * entry per option (its value, help, range and default), the after text. */
void cli_print_help(FILE *out, const char *prog, const CliCommand *cmd);
/* "commands:" and one "  NAME  SUMMARY" line each. */
void cli_print_commands(FILE *out, const CliCommand *const *cmds, int n);
/* The entries of options alone, as cli_print_help lists them. */
void cli_print_options(FILE *out, const CliOption *options);

/* A whole argument as a whole number in [lo, hi]: ERR_OK, or ERR_RANGE with
 * "WHAT needs a whole number in LO .. HI, not "ARG"" (the wording of every
 * option's range check) in e. */
int cli_parse_int(const char *arg, const char *what, long long lo, long long hi, long long *out,
                  Err *e);
/* The same for a finite number (lo == hi == 0: any finite number). */
int cli_parse_number(const char *arg, const char *what, double lo, double hi, double *out, Err *e);

#endif
