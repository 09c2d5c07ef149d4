/* rig_file: the rig file (data/rig/arm.json) read into a Rig.
 *
 * fight_common, not the simulation: it reads JSON with cJSON. The Rig it fills
 * is the simulation's (rig.h); the same file is compiled into every program
 * (rig_load_builtin), so server and client derive the same stats. Every value
 * is checked (lengths and speeds positive and bounded, limits ordered, the rest
 * and guard poses within the limits), and a mistake is named with the file,
 * the line and the key path.
 */
#ifndef FIGHT_RIG_FILE_H
#define FIGHT_RIG_FILE_H

#include "base/err.h"
#include "sim/rig.h"

#include <stddef.h>

int rig_parse(Rig *rig, const char *text, size_t len, const char *source, Err *e);
int rig_load_file(Rig *rig, const char *path, Err *e);
/* The rig compiled in from data/rig/arm.json. */
int rig_load_builtin(Rig *rig, Err *e);
const char *rig_builtin_text(void);

#endif
