/* ui_font: which font file the UI uses (see ui.h): data/fonts.txt, compiled
 * in, lists the candidates; $FIGHT_FONT overrides them. */
#define _POSIX_C_SOURCE 200809L
#include "ui/ui.h"

#include "assets/assets.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int ui_font_readable(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char head[4];
    size_t n = fread(head, 1, sizeof head, f);
    fclose(f);
    /* A TrueType or OpenType file starts 00 01 00 00, "true" or "OTTO". */
    return n == 4 && ((head[0] == 0 && head[1] == 1 && head[2] == 0 && head[3] == 0) ||
                      memcmp(head, "true", 4) == 0 || memcmp(head, "OTTO", 4) == 0);
}

int ui_find_font(char *path, size_t size, Err *e)
{
    const char *env = getenv("FIGHT_FONT");
    if (env && env[0]) {
        if (!ui_font_readable(env))
            return err_set(e, ERR_NOTFOUND,
                           "the font FIGHT_FONT=%s cannot be read as a TrueType file", env);
        snprintf(path, size, "%s", env);
        return ERR_OK;
    }
    const char *list = asset_find("fonts.txt", NULL);
    char tried[ERR_MSG_MAX / 2] = "";
    size_t used = 0;
    for (const char *line = list; line && *line;) {
        const char *end = strchr(line, '\n');
        size_t n = end ? (size_t)(end - line) : strlen(line);
        if (n > 0 && line[0] != '#' && n < size) {
            memcpy(path, line, n);
            path[n] = '\0';
            if (ui_font_readable(path))
                return ERR_OK;
            int w = snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", path);
            if (w > 0 && (size_t)w < sizeof tried - used)
                used += (size_t)w;
        }
        line = end ? end + 1 : line + n;
    }
    path[0] = '\0';
    return err_set(e, ERR_NOTFOUND,
                   "no font for the panels: none of %s can be read (install fonts-dejavu-core, "
                   "or set FIGHT_FONT to a .ttf file)",
                   used ? tried : "the files of data/fonts.txt");
}
