/* stock: the compiled-in stock scripts and attacks (see stock.h). The table
 * of files is generated at build time (common/CMakeLists.txt). */
#include "io/stock.h"

#include "io/attack.h"

#include <stdio.h>
#include <string.h>

/* As stock_table.c defines it. */
typedef struct StockFile {
    const char *name; /* "counter" */
    const char *path; /* under data/: "bots/counter.bot" */
    const char *text;
    const unsigned long *len;
} StockFile;

extern const StockFile stock_bots[];
extern const int stock_bots_count;
extern const StockFile stock_attacks[STOCK_LOADOUT_COUNT];

/* "bots/counter.bot" -> "counter" into out. */
static void stock_name_of(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    size_t n = strcspn(base, ".");
    if (n >= cap)
        n = cap - 1;
    memcpy(out, base, n);
    out[n] = '\0';
}

int stock_bot_count(void)
{
    return stock_bots_count;
}

const char *stock_bot_name(int i)
{
    return i >= 0 && i < stock_bots_count ? stock_bots[i].name : NULL;
}

const char *stock_bot_source(const char *name, size_t *len)
{
    char want[64];
    stock_name_of(name, want, sizeof want);
    if (strcmp(want, name) != 0 && strcmp(name + strlen(want), ".bot") != 0)
        return NULL; /* "counter.txt", "x/counter" */
    for (int i = 0; i < stock_bots_count; i++) {
        if (strcmp(stock_bots[i].name, want) == 0) {
            if (len)
                *len = (size_t)*stock_bots[i].len;
            return stock_bots[i].text;
        }
    }
    return NULL;
}

void stock_bot_names(char *out, size_t cap)
{
    size_t used = 0;
    out[0] = '\0';
    for (int i = 0; i < stock_bots_count && used < cap; i++) {
        int n = snprintf(out + used, cap - used, "%s%s", i ? ", " : "", stock_bot_name(i));
        if (n < 0)
            break;
        used += (size_t)n;
    }
}

int stock_bot_compile(const char *name, ScriptProgram *out, Err *e)
{
    size_t len = 0;
    const char *text = stock_bot_source(name, &len);
    if (!text) {
        char names[256];
        stock_bot_names(names, sizeof names);
        return err_set(e, ERR_NOTFOUND, "there is no stock bot \"%s\" (the stock bots: %s)", name,
                       names);
    }
    char source[64];
    stock_name_of(name, source, sizeof source - 4);
    strcat(source, ".bot");
    return script_compile(text, len, source, out, e);
}

int stock_loadout(const Rig *rig, Loadout *out, Err *e)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < STOCK_LOADOUT_COUNT; i++) {
        int rc = attack_parse(rig, stock_attacks[i].text, (size_t)*stock_attacks[i].len,
                              stock_attacks[i].path, &out->attack[i], e);
        if (rc)
            return rc;
    }
    out->count = STOCK_LOADOUT_COUNT;
    return ERR_OK;
}
