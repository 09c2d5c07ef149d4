/* fm_practice: the practice bots (see fm_practice.h). The stock ones are
 * common/io/stock's, the same scripts fightd's server bots and fight-bot run;
 * what fight adds is the player's way of naming them. */
#include "fight/fm_practice.h"

#include "io/script_file.h"
#include "io/stock.h"

#include <stdio.h>
#include <string.h>

int fm_bot_count(void)
{
    return stock_bot_count();
}

const char *fm_bot_name(int i, char out[FM_BOT_NAME_MAX])
{
    const char *name = stock_bot_name(i);
    out[0] = '\0';
    if (!name)
        return NULL;
    snprintf(out, FM_BOT_NAME_MAX, "%s", name);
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
    /* A player may spell a stock bot with dashes: "chain-heavy". */
    char want[FM_BOT_NAME_MAX];
    snprintf(want, sizeof want, "%s", name);
    for (char *p = want; *p; p++)
        if (*p == '-')
            *p = '_';
    size_t text_len = 0;
    const char *text = stock_bot_source(want, &text_len);
    if (!text) {
        char list[256];
        stock_bot_names(list, sizeof list);
        return err_set(e, ERR_NOTFOUND, "no stock bot \"%s\" (the stock bots: %s; or a .bot file)",
                       name, list);
    }
    char source[FM_BOT_NAME_MAX + 16];
    snprintf(source, sizeof source, "data/bots/%s.bot", want);
    snprintf(shown, FM_BOT_NAME_MAX, "%s", want);
    return script_compile(text, text_len, source, out, e);
}
