/* ed_config: the settings file (see ed_config.h). */
#define _POSIX_C_SOURCE 200809L
#include "editor/ed_config.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CFG_FILE "fight.conf"

static int cfg_dir(char *dir, size_t size, int create, Err *e)
{
    return path_user_dir(PATH_CONFIG, "fight", create, dir, size, e);
}

int ed_config_load(EdConfig *c, Err *e)
{
    memset(c, 0, sizeof *c);
    char dir[PATH_MAX_LEN];
    int rc = cfg_dir(dir, sizeof dir, 0, e);
    if (rc)
        return rc;
    if (snprintf(c->path, sizeof c->path, "%s/%s", dir, CFG_FILE) >= (int)sizeof c->path)
        return err_set(e, ERR_LIMIT, "the config folder's path is too long");
    FILE *f = fopen(c->path, "r");
    if (!f)
        return ERR_OK; /* no file yet: the defaults */
    char line[ED_CONFIG_LINE_MAX + 2];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        n++;
        size_t len = strcspn(line, "\r\n");
        line[len] = '\0';
        if (line[0] == '\0' || line[0] == '#')
            continue;
        int v;
        char extra;
        if (sscanf(line, "guide_dismissed %d %c", &v, &extra) == 1 && (v == 0 || v == 1)) {
            c->guide_dismissed = v;
        } else if (strncmp(line, "guide_dismissed", 15) == 0 || !strchr(line, ' ')) {
            if (!c->warning[0])
                snprintf(c->warning, sizeof c->warning, "%.400s:%d: ignoring \"%.60s\"", c->path, n,
                         line);
        } else if (c->other_count < ED_CONFIG_MAX_LINES) {
            memcpy(c->other[c->other_count++], line, ED_CONFIG_LINE_MAX);
            c->other[c->other_count - 1][ED_CONFIG_LINE_MAX - 1] = '\0';
        }
    }
    fclose(f);
    return ERR_OK;
}

int ed_config_save(EdConfig *c, Err *e)
{
    char dir[PATH_MAX_LEN], tmp[PATH_MAX_LEN + 16];
    int rc = cfg_dir(dir, sizeof dir, 1, e);
    if (rc)
        return rc;
    if (snprintf(c->path, sizeof c->path, "%s/%s", dir, CFG_FILE) >= (int)sizeof c->path ||
        snprintf(tmp, sizeof tmp, "%s.%ld.tmp", c->path, (long)getpid()) >= (int)sizeof tmp)
        return err_set(e, ERR_LIMIT, "the config folder's path is too long");
    FILE *f = fopen(tmp, "w");
    if (!f)
        return err_set(e, ERR_IO, "cannot write %s: %s", tmp, strerror(errno));
    int ok = fprintf(f, "# fight's settings (docs/editor.md)\nguide_dismissed %d\n",
                     c->guide_dismissed) > 0;
    for (int i = 0; ok && i < c->other_count; i++)
        ok = fprintf(f, "%s\n", c->other[i]) > 0;
    ok = fflush(f) == 0 && ok;
    ok = fsync(fileno(f)) == 0 && ok;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(tmp, c->path) != 0) {
        int err = errno;
        remove(tmp);
        return err_set(e, ERR_IO, "cannot write %s: %s", c->path, strerror(err));
    }
    return ERR_OK;
}
