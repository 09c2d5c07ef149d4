/* fm_practice: what a practice match is made of: the bot scripts it can be
 * fought against (the stock ones compiled in from data/bots/, or any script
 * file), and the stock loadout (the four hand-made stock attacks: the Overhead
 * Cleave in slot 1, then the Horizontal Slash, the Thrust and the Rising Cut),
 * which the bots' scripts are written for.
 */
#ifndef FIGHT_FM_PRACTICE_H
#define FIGHT_FM_PRACTICE_H

#include "sim/match.h"
#include "sim/script.h"

#define FM_BOT_NAME_MAX 64
#define CL_DEFAULT_BOT "counter"

/* The stock bots, in file-name order: "aggressive", "chain_heavy", ...;
 * fm_bot_name writes bot i's name into out and returns it (NULL past the
 * last). */
int fm_bot_count(void);
const char *fm_bot_name(int i, char out[FM_BOT_NAME_MAX]);
/* The stock bot called name ("chain-heavy" is "chain_heavy"), or a bot script
 * file when name holds a '/' or ends in ".bot". *shown gets what the HUD
 * calls it. ERR_NOTFOUND naming the stock bots; the script's own errors with
 * their file and line. */
int fm_bot_load(const char *name, ScriptProgram *out, char shown[FM_BOT_NAME_MAX], Err *e);

/* The stock loadout. */
int fm_stock_loadout(const Rig *rig, Loadout *out, Err *e);

#endif
