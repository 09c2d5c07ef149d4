/* fm_practice: the bots a practice match can be fought against: the stock
 * ones (common/io/stock: the scripts of data/bots/, compiled in), or any
 * script file. The stock loadout they are written for is stock_loadout's
 * (io/stock.h).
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

#endif
