/* bot_account: fight-bot's attack and loadout commands (see bot.h). Each one
 * checks its arguments, logs in, makes its requests and reports each result. */
#include "bot.h"

#include "attack.h"
#include "mem.h"

#include <stdio.h>
#include <string.h>

static int bot_fail(const char *what, const Err *e)
{
    fprintf(stderr, "fight-bot: %s%s%s\n", what ? what : "", what ? ": " : "", e->msg);
    return 1;
}

static int bot_run_save(Bot *bot, int argc, char **argv)
{
    int shared = 1, first = -1;
    int64_t update = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--private") == 0) {
            shared = 0;
        } else if (strcmp(argv[i], "--update") == 0) {
            if (i + 1 >= argc || (update = bot_parse_id(argv[i + 1], "--update")) < 0)
                return 2;
            i++;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "fight-bot save: unknown option \"%s\"\n", argv[i]);
            return 2;
        } else if (first < 0) {
            first = i;
        }
    }
    if (first < 0) {
        fprintf(stderr, "fight-bot save: FILE is missing (see fight-bot save --help)\n");
        return 2;
    }
    if (bot_login(bot))
        return 1;
    int status = 0, files = 0;
    for (int i = first; i < argc; i++) {
        if (strcmp(argv[i], "--private") == 0)
            continue;
        if (strcmp(argv[i], "--update") == 0) {
            i++;
            continue;
        }
        if (update && files++ > 0) {
            fprintf(stderr, "fight-bot: %s: --update takes one FILE\n", argv[i]);
            status = 1;
            continue;
        }
        Attack a;
        Err e;
        int64_t id = update;
        if (attack_load_file(&bot->rig, argv[i], &a, &e) ||
            cl_attack_save(&bot->net, update, shared, &a, &id, NULL, &e)) {
            status = bot_fail(argv[i], &e);
            continue;
        }
        printf("saved %lld %s\n", (long long)id, a.name);
    }
    return status;
}

const BotCommand bot_cmd_save = {
    "save", "upload attack files (registering NAME on first use)",
    "usage: fight-bot save [--private] [--update ID] FILE...\n\n"
    "Uploads each FILE (fight-attack/1 JSON). The server validates it, computes its\n"
    "stats and prints, for each accepted file, one line:\n"
    "  saved ID NAME\n"
    "A rejected file gets the server's message on standard error and the exit status\n"
    "is 1; the other files are still sent.\n\n"
    "  --private    others cannot see the attack (default: shared with every player)\n"
    "  --update ID  replace your attack ID with FILE instead of creating one\n",
    bot_run_save};

/* Prints every page of one list. */
static int bot_list_all(Bot *bot, int which)
{
    static ProtoAttackListOk page;
    int64_t after = 0;
    do {
        Err e;
        if (cl_attack_list(&bot->net, which, after, PROTO_LIST_MAX, &page, &e))
            return bot_fail("list", &e);
        for (int i = 0; i < page.count; i++)
            printf("%llu\t%s\t%s\n", (unsigned long long)page.entry[i].attack_id,
                   page.entry[i].name, page.entry[i].owner);
        after = (int64_t)page.next_after;
    } while (after > 0);
    return 0;
}

static int bot_run_list(Bot *bot, int argc, char **argv)
{
    int mine = 1, shared = 1;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--mine") == 0) {
            shared = 0;
        } else if (strcmp(argv[i], "--shared") == 0) {
            mine = 0;
        } else {
            fprintf(stderr, "fight-bot list: unknown argument \"%s\"\n", argv[i]);
            return 2;
        }
    }
    if (!mine && !shared) {
        fprintf(stderr, "fight-bot list: --mine and --shared exclude each other\n");
        return 2;
    }
    if (bot_login(bot))
        return 1;
    if (mine && bot_list_all(bot, PROTO_LIST_MINE))
        return 1;
    if (shared && bot_list_all(bot, PROTO_LIST_SHARED))
        return 1;
    return 0;
}

const BotCommand bot_cmd_list = {
    "list", "list your attacks and the ones others share",
    "usage: fight-bot list [--mine | --shared]\n\n"
    "One line per attack, tab-separated, your own first and then the attacks other\n"
    "players share, each group in id order:\n"
    "  ID<TAB>NAME<TAB>OWNER\n\n"
    "  --mine    only your own attacks (shared or private)\n"
    "  --shared  only the attacks other players share\n",
    bot_run_list};

/* One positive id argument and nothing else. */
static int64_t bot_one_id(const char *cmd, int argc, char **argv)
{
    if (argc != 1) {
        fprintf(stderr, "fight-bot %s: exactly one ID, please (see fight-bot %s --help)\n", cmd,
                cmd);
        return -1;
    }
    return bot_parse_id(argv[0], "ID");
}

static int bot_run_get(Bot *bot, int argc, char **argv)
{
    int64_t id = bot_one_id("get", argc, argv);
    if (id < 0)
        return 2;
    if (bot_login(bot))
        return 1;
    static ProtoAttackInfo info;
    Err e;
    if (cl_attack_get(&bot->net, id, &info, &e))
        return bot_fail("get", &e);
    char *json = attack_to_json(&info.attack);
    if (!json) {
        fprintf(stderr, "fight-bot: out of memory\n");
        return 1;
    }
    fputs(json, stdout); /* the file form ends with its newline */
    mem_free(json);
    return 0;
}

const BotCommand bot_cmd_get = {
    "get", "print an attack as JSON",
    "usage: fight-bot get ID\n\n"
    "Prints attack ID (yours, or one another player shares) in the fight-attack/1\n"
    "file form, ready for fight-anim or another save.\n",
    bot_run_get};

static int bot_run_delete(Bot *bot, int argc, char **argv)
{
    int64_t id = bot_one_id("delete", argc, argv);
    if (id < 0)
        return 2;
    if (bot_login(bot))
        return 1;
    Err e;
    if (cl_attack_delete(&bot->net, id, &e))
        return bot_fail("delete", &e);
    printf("deleted %lld\n", (long long)id);
    return 0;
}

const BotCommand bot_cmd_delete = {
    "delete", "delete one of your attacks",
    "usage: fight-bot delete ID\n\n"
    "Deletes your attack ID (and takes it out of your loadout). Prints\n"
    "\"deleted ID\". Only an attack's owner may delete it.\n",
    bot_run_delete};

static int bot_run_loadout(Bot *bot, int argc, char **argv)
{
    int clear = argc == 1 && strcmp(argv[0], "--clear") == 0;
    if (clear)
        argc = 0;
    if (argc > PROTO_LOADOUT_MAX) {
        fprintf(stderr, "fight-bot loadout: at most %d attacks, not %d\n", PROTO_LOADOUT_MAX, argc);
        return 2;
    }
    int64_t ids[PROTO_LOADOUT_MAX];
    for (int i = 0; i < argc; i++)
        if ((ids[i] = bot_parse_id(argv[i], "ID")) < 0)
            return 2;
    if (bot_login(bot))
        return 1;
    Err e;
    int n = argc;
    if ((argc > 0 || clear) && cl_loadout_set(&bot->net, ids, n, &e))
        return bot_fail("loadout", &e);
    if (cl_loadout_get(&bot->net, ids, &n, &e))
        return bot_fail("loadout", &e);
    printf("loadout");
    for (int i = 0; i < n; i++)
        printf(" %lld", (long long)ids[i]);
    printf("\n");
    return 0;
}

const BotCommand bot_cmd_loadout = {
    "loadout", "set or show your chain of attacks",
    "usage: fight-bot loadout [ID... | --clear]\n\n"
    "With IDs (1 to 4 of your own attacks, in chain order, repeats allowed) sets\n"
    "your loadout; --clear empties it; with neither shows it. Prints the loadout\n"
    "as the server keeps it:\n"
    "  loadout ID ID...\n",
    bot_run_loadout};
