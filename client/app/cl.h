/* cl: the fight program's commands and what they share.
 *
 *   fight [edit] [ATTACK.json] [--server HOST:PORT] [--as NAME]   the editor
 *   fight fight [--bot NAME] [--attack FILE]... ...                 a practice match
 *   fight fight --server HOST:PORT [--bot NAME | --queue]          a match on a server
 *   fight replay FILE [--tick N] ...                                a replay
 *   fight replay --server HOST:PORT MATCH_ID                        a stored match's
 *   fight watch [MATCH_ID] --server HOST:PORT                       spectate
 *   fight play [--port N] [--db PATH] [--as NAME]                   a local fightd, the editor
 *   fight render --attack FILE --blend T ... --out FILE.png         headless picture
 *   fight bench [...]                                               fight-bench's probe
 *
 * Each command parses its own arguments and returns the exit status: 0 done,
 * 1 failed (the reason on standard error), 2 bad usage. cl_main.c owns the
 * process (signals, the command table); a ClRun carries what it gives every
 * command: the flag its SIGINT/SIGTERM handler raises.
 */
#ifndef FIGHT_CL_H
#define FIGHT_CL_H

#include "app/cl_app.h"
#include "editor/ed_edit.h"

#include <signal.h>
#include <stdio.h>

typedef struct ClRun {
    volatile sig_atomic_t *stop; /* raised by SIGINT or SIGTERM: end cleanly */
    double launch_s;             /* the process's start on win_time's clock's base (monotonic) */
} ClRun;

typedef struct ClCommand {
    const char *name;
    const char *summary;
    const char *usage;
    int (*run)(const ClRun *run, int argc, char **argv);
} ClCommand;

extern const ClCommand cl_cmd_edit;
extern const ClCommand cl_cmd_fight;
extern const ClCommand cl_cmd_replay;
extern const ClCommand cl_cmd_watch;
extern const ClCommand cl_cmd_play;
extern const ClCommand cl_cmd_render;
extern const ClCommand cl_cmd_bench;

/* Whole-argument parsers; 0, or -1 with "fight: WHAT: ..." on stderr. */
int cl_parse_float(const char *arg, const char *what, float lo, float hi, float *out);
int cl_parse_int(const char *arg, const char *what, int lo, int hi, int *out);
/* "WxH", each within [lo, hi]. */
int cl_parse_size(const char *arg, const char *what, int lo, int hi, int *w, int *h);
/* argv[*i + 1] for option argv[*i] (and *i advanced), or NULL with a message. */
const char *cl_option_value(int argc, char **argv, int *i);

/* The editor in app's window until the player quits (or, with shot, its
 * screenshot after frames frames): fight edit's and fight play's. The
 * server's status line goes to standard error when offline, and when online
 * too if say is given (its prefix, "fight play"). Returns the exit status. */
int cl_edit_session(const ClRun *run, ClApp *app, const EdArgs *args, const char *shot,
                    int frames, const char *say);

/* Seconds on CLOCK_MONOTONIC: the clock of ClRun.launch_s and of fight-bench. */
double cl_monotonic_s(void);

#endif
