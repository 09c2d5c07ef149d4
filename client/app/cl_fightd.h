/* cl_fightd: the local fightd that `fight play` plays on: found on the
 * loopback when one already answers there, else started as a child process
 * and stopped again when the player quits.
 *
 *   find   a connection (cl_connect, CL_FIGHTD_PROBE_MS) to 127.0.0.1:port;
 *          a fightd that says hello there is used as it is and left running
 *   start  the fightd beside this program (or desc->fightd) with --port and
 *          --db when given (else its default database under the user's data
 *          folder), its log (standard error) appended to desc->log or
 *          <data folder>/fight/fightd.log; ready when its first line on
 *          standard output, "listening on ADDR:PORT", has come. The child is
 *          in a process group of its own (a Ctrl+C in the terminal reaches
 *          the client, which then stops it in order) and gets SIGTERM when
 *          the client dies without stopping it (PR_SET_PDEATHSIG).
 *   stop   only a fightd it started: SIGTERM, then its standard output
 *          closing says it has exited (fightd checkpoints the database
 *          first); SIGKILL after CL_FIGHTD_STOP_MS.
 *
 * Port 0 skips the find and lets the new fightd take a free port.
 */
#ifndef FIGHT_CL_FIGHTD_H
#define FIGHT_CL_FIGHTD_H

#include "base/err.h"

#include <sys/types.h>

#define CL_FIGHTD_PORT 7777        /* fightd's default port */
#define CL_FIGHTD_PROBE_MS 400     /* how long a fightd already running has to answer */
#define CL_FIGHTD_START_MS 10000   /* how long a new one has to say it listens */
#define CL_FIGHTD_STOP_MS 10000    /* and to exit after SIGTERM */
#define CL_FIGHTD_PATH_MAX 1024

typedef struct ClFightdDesc {
    int port;           /* 0: a free one (always a new fightd) */
    const char *db;     /* NULL: fightd's default database */
    const char *fightd; /* NULL: the fightd beside this program */
    const char *log;    /* NULL: <data folder>/fight/fightd.log */
} ClFightdDesc;

typedef struct ClFightd {
    char address[64]; /* "127.0.0.1:PORT" for cl_connect */
    int port;
    int started;   /* 1: this process started it (and stop stops it) */
    pid_t pid;     /* the child, while started */
    int out;       /* the read end of its standard output, or -1 */
    char log[CL_FIGHTD_PATH_MAX];
    char bin[CL_FIGHTD_PATH_MAX];
} ClFightd;

/* Finds or starts a fightd; on failure nothing is left running and e says
 * why (the last line of the new fightd's log when it exited). */
int cl_fightd_open(ClFightd *d, const ClFightdDesc *desc, Err *e);
/* Stops the fightd when this process started it (else does nothing).
 * Returns its exit status (0 when it stopped as asked), or -1 when it had to
 * be killed. */
int cl_fightd_close(ClFightd *d);

#endif
