/* path: where a program keeps its files under the user's home, per the XDG base
 * directory rules, and creating folders for them.
 *
 * The data folder is $XDG_DATA_HOME, else ~/.local/share; the config folder is
 * $XDG_CONFIG_HOME, else ~/.config (a relative XDG value is ignored, as the rules
 * say). Folders are created private (0700). Paths are at most PATH_MAX_LEN bytes.
 */
#ifndef FIGHT_PATH_H
#define FIGHT_PATH_H

#include "base/err.h"

#include <stddef.h>

#define PATH_MAX_LEN 1024

typedef enum PathKind { PATH_DATA = 0, PATH_CONFIG = 1 } PathKind;

/* out = <base for kind>/<sub> (e.g. sub "fight"), created with its parents
 * when create is set. ERR_NOTFOUND when neither the XDG variable nor HOME is
 * set, ERR_IO when a folder cannot be made. */
int path_user_dir(PathKind kind, const char *sub, int create, char *out, size_t size, Err *e);

/* mkdir -p with mode for the folders it creates. */
int path_mkdirs(const char *path, unsigned mode, Err *e);

#endif
