/* cl_online: what the commands that play on a server share: the connection
 * made and logged in, the match lists printed, a stored match's replay
 * fetched.
 *
 *   fight fight --server HOST:PORT [--bot NAME | --queue]   a match on the server
 *   fight watch --server HOST:PORT [MATCH_ID | --list]      spectate a live match
 *   fight replay --server HOST:PORT MATCH_ID | --list WHICH  a stored match
 *
 * The player is --as NAME, else $FIGHT_NAME, else $USER, else "player"; the
 * first connection registers the name with a key kept in the config folder,
 * as the editor and fight-bot do.
 */
#ifndef FIGHT_CL_ONLINE_H
#define FIGHT_CL_ONLINE_H

#include "net/cl_net.h"

#include <stdio.h>

/* The name to play as: name when given, else $FIGHT_NAME, $USER, "player". */
const char *cl_online_name(const char *name);
/* A new ClNet (mem_alloc) connected to server and logged in as name
 * (registering it when new); NULL with e set. */
ClNet *cl_online_connect(const char *server, const char *name, Err *e);
void cl_online_free(ClNet *c);

/* Prints a match list (PROTO_MATCHES_*) on out, every page of it: a line a
 * match, newest first. Returns the count listed, or a negative ERR_*. */
long cl_online_list(ClNet *c, int which, FILE *out, Err *e);
/* The newest live match's id (0: none), for `fight watch` without an id. */
int cl_online_newest_live(ClNet *c, int64_t *id, Err *e);

#endif
