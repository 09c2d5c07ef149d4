/* stock: the stock bot scripts (the .bot files of data/bots/) and the stock loadout, compiled
 * in, so that fightd's server bots and fight-bot need no data folder.
 *
 * The scripts are the files as they were at build time (cmake/embed.cmake),
 * named by their file name without ".bot" ("aggressive", "chain_heavy",
 * "counter", "defensive", "random"), in name order. The stock loadout is the
 * four hand-made attacks of data/attacks/ in slots 1 to 4: Overhead Cleave,
 * Horizontal Slash, Thrust, Rising Cut (the server bots' attacks, and what
 * fight-bot gives a player who has none). Nothing here allocates.
 */
#ifndef FIGHT_STOCK_H
#define FIGHT_STOCK_H

#include "base/err.h"
#include "sim/match.h"
#include "sim/script.h"

#include <stddef.h>

#define STOCK_LOADOUT_COUNT 4

int stock_bot_count(void);
/* The i-th script's name, or NULL past the last. */
const char *stock_bot_name(int i);
/* The source of the script called name ("counter" or "counter.bot"), *len
 * its bytes; NULL when there is none. */
const char *stock_bot_source(const char *name, size_t *len);
/* "aggressive, chain_heavy, counter, defensive, random" into out. */
void stock_bot_names(char *out, size_t cap);
/* Compiles the script called name; ERR_NOTFOUND naming the stock ones when
 * there is none. */
int stock_bot_compile(const char *name, ScriptProgram *out, Err *e);

/* The stock loadout, parsed and checked against rig. */
int stock_loadout(const Rig *rig, Loadout *out, Err *e);

#endif
