/* script_file: a bot script read from a file and compiled (script.h).
 *
 * fight_common, not the simulation (which reads no files): the tools, the
 * server's bots and fight-bot load the stock scripts (data/bots/) through this.
 */
#ifndef FIGHT_SCRIPT_FILE_H
#define FIGHT_SCRIPT_FILE_H

#include "base/err.h"
#include "sim/script.h"

/* Reads and compiles path (at most SCRIPT_MAX_TEXT bytes); messages name it
 * ("data/bots/counter.bot:7: ..."). */
int script_load_file(const char *path, ScriptProgram *out, Err *e);

#endif
