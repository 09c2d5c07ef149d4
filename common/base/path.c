/* path: XDG folders (see path.h). POSIX mkdir and stat, nothing more. */
#define _POSIX_C_SOURCE 200809L
#include "base/path.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

int path_mkdirs(const char *path, unsigned mode, Err *e)
{
    char buf[PATH_MAX_LEN];
    size_t len = strlen(path);
    if (len == 0 || len >= sizeof buf)
        return err_set(e, ERR_LIMIT, "folder path of %zu bytes is empty or too long", len);
    memcpy(buf, path, len + 1);
    /* Make each prefix ending at a '/', then the whole path. */
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        char saved = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, (mode_t)mode) != 0 && errno != EEXIST)
            return err_set(e, ERR_IO, "cannot create folder %s: %s", buf, strerror(errno));
        struct stat st;
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
            return err_set(e, ERR_IO, "%s is not a folder", buf);
        buf[i] = saved;
    }
    return ERR_OK;
}

int path_user_dir(PathKind kind, const char *sub, int create, char *out, size_t size, Err *e)
{
    const char *xdg = getenv(kind == PATH_DATA ? "XDG_DATA_HOME" : "XDG_CONFIG_HOME");
    const char *home = getenv("HOME");
    int n;
    if (xdg && xdg[0] == '/')
        n = snprintf(out, size, "%s/%s", xdg, sub);
    else if (home && home[0])
        n = snprintf(out, size, "%s/%s/%s", home, kind == PATH_DATA ? ".local/share" : ".config",
                     sub);
    else
        return err_set(e, ERR_NOTFOUND, "neither %s nor HOME is set",
                       kind == PATH_DATA ? "XDG_DATA_HOME" : "XDG_CONFIG_HOME");
    if (n < 0 || (size_t)n >= size)
        return err_set(e, ERR_LIMIT, "the %s folder's path is too long",
                       kind == PATH_DATA ? "data" : "config");
    return create ? path_mkdirs(out, 0700, e) : ERR_OK;
}
