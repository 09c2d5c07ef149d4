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
 * Each command declares its options in a table (base/cli.h), which parses
 * them, and returns the exit status: 0 done, 1 failed (the reason on
 * standard error), 2 bad usage. cl_main.c owns the
 * process (signals, the command table); a ClRun carries what it gives every
 * command: the flag its SIGINT/SIGTERM handler raises.
 */
#ifndef FIGHT_CL_H
#define FIGHT_CL_H

#include "app/cl_app.h"
#include "base/cli.h"
#include "editor/ed_edit.h"

#include <signal.h>
#include <stdio.h>

typedef struct ClRun {
    volatile sig_atomic_t *stop; /* raised by SIGINT or SIGTERM: end cleanly */
    double launch_s;             /* the process's start on win_time's clock's base (monotonic) */
} ClRun;

/* The commands, each a CliCommand (base/cli.h) whose run gets the ClRun as
 * its ctx; cl_main.c's table lists them. */
extern const CliCommand cl_cmd_edit;
extern const CliCommand cl_cmd_fight;
extern const CliCommand cl_cmd_replay;
extern const CliCommand cl_cmd_watch;
extern const CliCommand cl_cmd_play;
extern const CliCommand cl_cmd_render;
extern const CliCommand cl_cmd_bench;

/* The editor's window options, which edit and play take (cl_edit_session's
 * shot and frames, the window's --size, read with cl_parse_size). */
#define CL_EDITOR_WINDOW_OPTIONS                                                                  \
    {"--size", CLI_STRING, "WxH", "the window", "1280x720", 0, 0, NULL, 0, 0, NULL},              \
    {"--screenshot", CLI_PATH, "FILE.png",                                                        \
     "draw --frames N frames in a hidden window and write the\n"                                  \
     "last as a PNG, then quit",                                                                  \
     NULL, 0, 0, NULL, 0, 0, NULL},                                                               \
    {"--frames", CLI_INT, "N", "with --screenshot", "3", 1, 10000, NULL, 0, 0, NULL}

/* "WxH", each within [lo, hi]; 0, or -1 with "fight: WHAT: ..." on stderr. */
int cl_parse_size(const char *arg, const char *what, int lo, int hi, int *w, int *h);

/* The editor in app's window until the player quits (or, with shot, its
 * screenshot after frames frames): fight edit's and fight play's. The
 * server's status line goes to standard error when offline, and when online
 * too if say is given (its prefix, "fight play"). Returns the exit status. */
int cl_edit_session(const ClRun *run, ClApp *app, const EdArgs *args, const char *shot,
                    int frames, const char *say);

/* Seconds on CLOCK_MONOTONIC: the clock of ClRun.launch_s and of fight-bench. */
double cl_monotonic_s(void);

#endif
