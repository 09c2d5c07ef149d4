/* assets: lookups in the table of embedded files (see assets.h). */
#include "assets/assets.h"

#include <string.h>

extern const AssetRow asset_table[];
extern const int asset_table_count;

static const char asset_stock_prefix[] = "attacks/";

const char *asset_find(const char *name, size_t *len)
{
    for (int i = 0; i < asset_table_count; i++) {
        if (strcmp(asset_table[i].name, name) == 0) {
            if (len)
                *len = (size_t)*asset_table[i].len;
            return asset_table[i].text;
        }
    }
    return NULL;
}

static int asset_in(int i, const char *folder)
{
    return strncmp(asset_table[i].name, folder, strlen(folder)) == 0;
}

int asset_folder_count(const char *folder)
{
    int n = 0;
    for (int i = 0; i < asset_table_count; i++)
        n += asset_in(i, folder);
    return n;
}

const char *asset_folder_name(const char *folder, int k)
{
    for (int i = 0; i < asset_table_count; i++)
        if (asset_in(i, folder) && k-- == 0)
            return asset_table[i].name;
    return NULL;
}

int asset_stock_count(void)
{
    return asset_folder_count(asset_stock_prefix);
}

const char *asset_stock_name(int k)
{
    return asset_folder_name(asset_stock_prefix, k);
}
