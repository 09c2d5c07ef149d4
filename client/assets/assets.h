/* assets: the data files compiled into the fight program, so that it runs
 * from any folder: the shaders (data/shaders/), the stock attacks
 * (data/attacks/) and the list of font files to look for (data/fonts.txt).
 * cmake/embed.cmake turns each file into a zero-terminated array; the bytes
 * are the files' as they were at build time. Nothing here allocates.
 */
#ifndef FIGHT_ASSETS_H
#define FIGHT_ASSETS_H

#include <stddef.h>

/* One row of the generated table (asset_table.c in the build folder). */
typedef struct AssetRow {
    const char *name; /* the file's path under data/: "shaders/arm.vert" */
    const char *text; /* zero-terminated */
    const unsigned long *len;
} AssetRow;

/* The text of the embedded file called name (zero-terminated; *len bytes
 * before the zero when len is not NULL), or NULL. */
const char *asset_find(const char *name, size_t *len);

/* The stock attacks (the .json files of data/attacks/) in file-name order:
 * asset_stock_name(i) for i < asset_stock_count() ("attacks/thrust.json"). */
int asset_stock_count(void);
const char *asset_stock_name(int i);

/* The same for any folder of data/ ("bots/"): the files under it, in the
 * table's order (file-name order). */
int asset_folder_count(const char *folder);
const char *asset_folder_name(const char *folder, int i);

#endif
