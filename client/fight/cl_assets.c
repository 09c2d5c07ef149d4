/* cl_assets: lookups in the table of embedded files (see cl_assets.h). */
#include "cl_assets.h"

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

static int asset_is_stock(int i)
{
    return strncmp(asset_table[i].name, asset_stock_prefix, sizeof asset_stock_prefix - 1) == 0;
}

int asset_stock_count(void)
{
    int n = 0;
    for (int i = 0; i < asset_table_count; i++)
        n += asset_is_stock(i);
    return n;
}

const char *asset_stock_name(int k)
{
    for (int i = 0; i < asset_table_count; i++)
        if (asset_is_stock(i) && k-- == 0)
            return asset_table[i].name;
    return NULL;
}
