/* cl_file: writing a file whole or not at all, the one way the fight program
 * saves what a player made (attacks, replays): a temporary file beside it,
 * synced, then renamed over it, so a failure never leaves half a file behind
 * and never damages the old one. */
#ifndef FIGHT_CL_FILE_H
#define FIGHT_CL_FILE_H

#include "err.h"

#include <stddef.h>

/* ERR_IO "cannot write PATH: reason", ERR_LIMIT for a path too long. */
int cl_write_atomic(const char *path, const void *bytes, size_t len, Err *e);

#endif
