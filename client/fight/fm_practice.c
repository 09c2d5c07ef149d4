/* fm_practice: the stock bots and the stock loadout (see fm_practice.h). */
#include "fight/fm_practice.h"

#include "io/attack.h"
#include "assets/assets.h"
#include "io/script_file.h"

#include <stdio.h>
#include <string.h>

#define CL_BOTS "bots/"

static const char *const cl_stock_attacks[MATCH_LOADOUT_MAX] = {
    "attacks/overhead_cleave.json", "attacks/horizontal_slash.json", "attacks/thrust.json",
    "attacks/rising_cut.json"};

int fm_bot_count(void)
{
    return asset_folder_count(CL_BOTS);
}

const char *fm_bot_name(int i, char out[FM_BOT_NAME_MAX])
{
    const char *full = asset_folder_name(CL_BOTS, i);
    out[0] = '\0';
    if (!full)
        return NULL;
    /* "bots/counter.bot" -> "counter" */
    const char *base = full + strlen(CL_BOTS);
    snprintf(out, FM_BOT_NAME_MAX, "%.*s", (int)strcspn(base, "."), base);
    return out;
}

int fm_bot_load(const char *name, ScriptProgram *out, char shown[FM_BOT_NAME_MAX], Err *e)
{
    size_t len = strlen(name);
    if (strchr(name, '/') || (len > 4 && strcmp(name + len - 4, ".bot") == 0)) {
        const char *base = strrchr(name, '/') ? strrchr(name, '/') + 1 : name;
        snprintf(shown, FM_BOT_NAME_MAX, "%.*s", (int)FM_BOT_NAME_MAX - 1, base);
        return script_load_file(name, out, e);
    }
    char want[FM_BOT_NAME_MAX];
    snprintf(want, sizeof want, "%s", name);
    for (char *p = want; *p; p++)
        if (*p == '-')
            *p = '_';
    char list[256] = "";
    for (int i = 0; i < fm_bot_count(); i++) {
        char stock[FM_BOT_NAME_MAX];
        fm_bot_name(i, stock);
        if (strcmp(stock, want) == 0) {
            char path[96];
            snprintf(path, sizeof path, "%s%s.bot", CL_BOTS, stock);
            size_t text_len = 0;
            const char *text = asset_find(path, &text_len);
            char source[112];
            snprintf(source, sizeof source, "data/%s", path);
            snprintf(shown, FM_BOT_NAME_MAX, "%s", stock);
            return script_compile(text, text_len, source, out, e);
        }
        size_t at = strlen(list);
        snprintf(list + at, sizeof list - at, "%s%s", i ? ", " : "", stock);
    }
    return err_set(e, ERR_NOTFOUND, "no stock bot \"%s\" (the stock bots: %s; or a .bot file)",
                   name, list);
}

int fm_stock_loadout(const Rig *rig, Loadout *out, Err *e)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < MATCH_LOADOUT_MAX; i++) {
        size_t len = 0;
        const char *text = asset_find(cl_stock_attacks[i], &len);
        char source[96];
        snprintf(source, sizeof source, "data/%s", cl_stock_attacks[i]);
        if (!text)
            return err_set(e, ERR_NOTFOUND, "%s is not compiled in", source);
        int rc = attack_parse(rig, text, len, source, &out->attack[i], e);
        if (rc)
            return rc;
        out->count++;
    }
    return ERR_OK;
}
