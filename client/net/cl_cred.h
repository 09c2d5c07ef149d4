/* cl_cred: the login tokens a client keeps, one file per server and player.
 *
 * A token is shown once, at registration, so losing the file loses the
 * account. Files live in $XDG_CONFIG_HOME/fight/tokens/ (or
 * ~/.config/fight/tokens/), the folders made 0700 and each file 0600; a file
 * that others can read is refused. The file name holds both the player's name
 * and the server's address (bytes other than A-Z a-z 0-9 . - written as %XX),
 * so fight-bot processes playing as different names, or against different
 * servers, never share a file. A file is replaced atomically: written to a
 * temporary file in the same folder, synced, then renamed over the old one.
 *
 * The file:   fight-token/1
 *             server 127.0.0.1:7777
 *             name Alice
 *             player 12
 *             token <64 hex digits>
 */
#ifndef FIGHT_CL_CRED_H
#define FIGHT_CL_CRED_H

#include "err.h"
#include "proto.h"

#include <stddef.h>
#include <stdint.h>

#define CL_CRED_FORMAT "fight-token/1"
#define CL_CRED_PATH_MAX 1024

/* The file for (server, name); creates the folders when create is set. */
int cl_cred_path(const char *server, const char *name, int create, char *path, size_t size, Err *e);
/* ERR_NOTFOUND when there is no file; ERR_DENIED when its mode lets others read
 * it; ERR_INVALID when it is not a token file for (server, name). path receives
 * the file's name either way. */
int cl_cred_load(const char *server, const char *name, uint8_t token[PROTO_TOKEN_BYTES], char *path,
                 size_t size, Err *e);
int cl_cred_save(const char *server, const char *name, const uint8_t token[PROTO_TOKEN_BYTES],
                 int64_t player, char *path, size_t size, Err *e);

#endif
