/* ed_config: the fight program's few settings that outlive a run, in
 * $XDG_CONFIG_HOME/fight/fight.conf (or ~/.config/fight/fight.conf): one
 * "key value" a line, '#' comments. Today one key:
 *
 *   guide_dismissed 1     the new player's guide was closed with "Got it"
 *
 * Unknown keys are kept as they are (a later version's settings survive an
 * older program); a line that is not "key value" is ignored with a warning,
 * never fatal. The file is replaced atomically (a temporary file, synced and
 * renamed), in a 0700 folder.
 */
#ifndef FIGHT_ED_CONFIG_H
#define FIGHT_ED_CONFIG_H

#include "base/err.h"
#include "base/path.h"

#define ED_CONFIG_MAX_LINES 64
#define ED_CONFIG_LINE_MAX 256

typedef struct EdConfig {
    char path[PATH_MAX_LEN];
    int guide_dismissed;
    int other_count;
    char other[ED_CONFIG_MAX_LINES][ED_CONFIG_LINE_MAX]; /* lines of keys this program does not know */
    char warning[ERR_MSG_MAX];               /* the first bad line, "" if none */
} EdConfig;

/* Reads the file (a missing one is an empty config, not an error). ERR_NOTFOUND
 * when there is no home for it (no XDG_CONFIG_HOME, no HOME); the defaults
 * are filled in either way. */
int ed_config_load(EdConfig *c, Err *e);
/* Writes it back. ERR_IO naming the file. */
int ed_config_save(EdConfig *c, Err *e);

#endif
