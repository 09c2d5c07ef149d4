/* file: reading a whole file into memory, the one way every reader in common/
 * does it, and writing one whole or not at all, the one way the programs save
 * what a player made (attacks, replays).
 *
 * The buffer grows as the file is read (a small file costs a small buffer) and
 * is zero-terminated; it is mem_alloc'd and the caller frees it with mem_free.
 * Messages name the path: "cannot open: ...", "cannot read: ...", "larger than
 * the limit of N bytes".
 */
#ifndef FIGHT_FILE_H
#define FIGHT_FILE_H

#include "base/err.h"

#include <stddef.h>
#include <stdio.h>

/* Reads path whole into *text (zero-terminated, *len bytes before the zero).
 * ERR_IO when it cannot be opened or read, ERR_LIMIT when it holds more than
 * max_bytes, ERR_NOMEM. On failure *text is NULL. */
int file_read(const char *path, size_t max_bytes, char **text, size_t *len, Err *e);
/* The same for an open stream (standard input), named name in messages. */
int file_read_stream(FILE *f, const char *name, size_t max_bytes, char **text, size_t *len, Err *e);

/* Writes bytes to path whole or not at all: a temporary file beside it,
 * synced, then renamed over it, so a failure never leaves half a file behind
 * and never damages the old one. ERR_IO "cannot write PATH: reason",
 * ERR_LIMIT for a path too long. */
int file_write_atomic(const char *path, const void *bytes, size_t len, Err *e);

#endif
