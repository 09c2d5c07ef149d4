/* cl_practice: what a practice match is made of: the bot scripts it can be
 * fought against (the stock ones compiled in from data/bots/, or any script
 * file), and the stock loadout (the four hand-made stock attacks: the Overhead
 * Cleave in slot 1, then the Horizontal Slash, the Thrust and the Rising Cut),
 * which the bots' scripts are written for.
 */
#ifndef FIGHT_CL_PRACTICE_H
#define FIGHT_CL_PRACTICE_H

#include "match.h"
#include "script.h"

#define CL_BOT_NAME_MAX 64
#define CL_DEFAULT_BOT "counter"

/* The stock bots, in file-name order: "aggressive", "chain_heavy", ...;
 * cl_bot_name writes bot i's name into out and returns it (NULL past the
 * last). */
int cl_bot_count(void);
const char *cl_bot_name(int i, char out[CL_BOT_NAME_MAX]);
/* The stock bot called name ("chain-heavy" is "chain_heavy"), or a bot script
 * file when name holds a '/' or ends in ".bot". *shown gets what the HUD
 * calls it. ERR_NOTFOUND naming the stock bots; the script's own errors with
 * their file and line. */
int cl_bot_load(const char *name, ScriptProgram *out, char shown[CL_BOT_NAME_MAX], Err *e);

/* The stock loadout. */
int cl_stock_loadout(const Rig *rig, Loadout *out, Err *e);

#endif
