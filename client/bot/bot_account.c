/* bot_account: fight-bot's account, attack and loadout commands (see bot.h).
 * Each one checks all of its arguments (and save its files) before the first
 * request, logs in, makes its requests and reports each result. */
#include "bot/bot.h"

#include "io/attack.h"
#include "base/mem.h"
#include "base/text.h"

#include <stdio.h>
#include <string.h>

static int bot_fail(const char *what, const Err *e)
{
    fprintf(stderr, "fight-bot: %s%s%s\n", what ? what : "", what ? ": " : "", e->msg);
    return 1;
}

/* Where the swing lands on a standing opponent: torso, head, arm or none. */
static const char *bot_contact(const AttackStats *s)
{
    return rig_hurt_name(s->contact_zone);
}

/* ---- register ---- */

static int bot_run_register(Bot *bot, int argc, char **argv)
{
    if (argc > 0) {
        fprintf(stderr, "fight-bot register: no arguments, please (\"%s\" is extra)\n", argv[0]);
        return 2;
    }
    int created = 0;
    if (bot_login(bot, 1, &created))
        return 1;
    char path[CL_CRED_PATH_MAX];
    Err e;
    if (cl_cred_path(bot->name, 0, path, sizeof path, &e))
        snprintf(path, sizeof path, "?");
    if (created)
        printf("registered \"%s\" on %s; its key is %s\n", bot->name, bot->server, path);
    else
        printf("\"%s\" was already registered on %s with this machine's key, %s\n", bot->name,
               bot->server, path);
    return 0;
}

const BotCommand bot_cmd_register = {
    "register", "register NAME on the server (making this machine's key for it)",
    "usage: fight-bot register\n\n"
    "Registers NAME (--as) on the server with this machine's key for it, making the\n"
    "key first when there is none (~/.config/fight/keys/NAME.key, mode 0600). One\n"
    "key serves the name on every server. Registering again with the same key\n"
    "succeeds, so it is safe to repeat. Prints one line:\n"
    "  registered \"NAME\" on SERVER; its key is PATH\n"
    "  \"NAME\" was already registered on SERVER with this machine's key, PATH\n"
    "A name that another key holds is refused (name_taken), saying whether this\n"
    "machine holds a key for it.\n",
    bot_run_register};

/* ---- save ---- */

/* One file of a save: its path and, once read, the attack. */
typedef struct BotFile {
    const char *path;
    Attack attack;
} BotFile;

static int bot_run_save(Bot *bot, int argc, char **argv)
{
    int privacy = CL_KEEP_PRIVACY, nfiles = 0;
    int64_t update = 0;
    const char *privacy_flag = NULL;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--private") == 0 || strcmp(argv[i], "--shared") == 0) {
            int want = argv[i][2] == 's';
            if (privacy_flag && want != privacy) {
                fprintf(stderr, "fight-bot save: %s and %s exclude each other\n", privacy_flag,
                        argv[i]);
                return 2;
            }
            privacy = want;
            privacy_flag = argv[i];
        } else if (strcmp(argv[i], "--update") == 0) {
            if (update) {
                fprintf(stderr, "fight-bot save: --update is given twice\n");
                return 2;
            }
            if (i + 1 >= argc) {
                fprintf(stderr, "fight-bot save: --update needs an attack ID\n");
                return 2;
            }
            if ((update = bot_parse_id(argv[++i], "--update")) < 0)
                return 2;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "fight-bot save: unknown option \"%s\"\n", argv[i]);
            return 2;
        } else {
            nfiles++;
        }
    }
    if (nfiles == 0) {
        fprintf(stderr, "fight-bot save: FILE is missing (see fight-bot save --help)\n");
        return 2;
    }
    if (update && nfiles != 1) {
        fprintf(stderr, "fight-bot save: --update %lld takes exactly one FILE, not %d\n",
                (long long)update, nfiles);
        return 2;
    }
    /* A new attack without a flag is shared; an update keeps its privacy. */
    if (!update && privacy == CL_KEEP_PRIVACY)
        privacy = 1;
    BotFile *files = mem_alloc((size_t)nfiles * sizeof *files);
    if (!files) {
        fprintf(stderr, "fight-bot: out of memory for %d files\n", nfiles);
        return 1;
    }
    /* Every file is read and checked before the first request; a bad one is
     * reported (its message names the file and line) and the rest still go. */
    int status = 0, good = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--update") == 0) {
            i++;
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1])
            continue;
        Err e;
        files[good].path = argv[i];
        if (attack_load_file(&bot->rig, argv[i], &files[good].attack, &e))
            status = bot_fail(NULL, &e);
        else
            good++;
    }
    int registered = 0;
    if (good == 0 || bot_login(bot, 1, &registered)) {
        mem_free(files);
        return 1;
    }
    if (registered)
        fprintf(stderr, "fight-bot: registered \"%s\" on %s\n", bot->name, bot->server);
    int saved = 0;
    for (int i = 0; i < good; i++) {
        ProtoAttackSaved r;
        Err e;
        int rc = cl_attack_put(&bot->net, update, privacy, &files[i].attack, &r, &e);
        if (rc == ERR_IO) {
            /* The server is gone (cl_net has tried once to reach it again):
             * one report for the whole batch, naming what is not saved. */
            fprintf(stderr, "fight-bot: save: %s: %d of %d files saved, %d not:\n", e.msg, saved,
                    nfiles, nfiles - saved);
            fprintf(stderr, "fight-bot:   %s (sent, not answered: it may have been saved)\n",
                    files[i].path);
            for (int k = i + 1; k < good; k++)
                fprintf(stderr, "fight-bot:   %s\n", files[k].path);
            status = 1;
            break;
        }
        if (rc) {
            status = bot_fail(files[i].path, &e);
            if (bot->net.last_code == PROTO_E_NAME_TAKEN && !update)
                fprintf(stderr, "fight-bot: %s: save --update ID replaces an attack of yours\n",
                        files[i].path);
            continue;
        }
        saved++;
        const AttackStats *s = &r.stats;
        printf("saved %llu %s: %s, startup %d, active %d, recovery %d ticks, reach %.3f m, "
               "peak tip %.1f m/s, damage %d (%s)\n",
               (unsigned long long)r.attack_id, files[i].attack.name,
               r.shared ? "shared" : "private", s->startup_ticks, s->active_ticks,
               s->recovery_ticks, (double)s->reach_m, (double)s->peak_tip_speed_mps, s->damage,
               bot_contact(s));
        fflush(stdout); /* a batch shows its progress as it goes */
    }
    mem_free(files);
    return status;
}

const BotCommand bot_cmd_save = {
    "save", "upload attack files (registering NAME on first use)",
    "usage: fight-bot save [--private | --shared] [--update ID] FILE...\n\n"
    "Uploads each FILE (fight-attack/1 JSON). Every argument and every file is\n"
    "checked first: a usage error exits 2 before anything is sent, and a file that\n"
    "does not read is reported (file:line: what) while the others still go. The\n"
    "server validates each attack, computes its stats and, for each accepted file,\n"
    "one line is printed with the stats it computed:\n"
    "  saved ID NAME: shared, startup S, active A, recovery R ticks, reach M m,\n"
    "  peak tip V m/s, damage D (CONTACT)\n"
    "A rejected file gets the server's message on standard error and the exit\n"
    "status is 1. Your attacks have names of their own: a second attack under a\n"
    "name you already use is refused (name_taken) with the id of the first.\n"
    "fight-bot keeps under the server's request rate, so a batch of any size goes\n"
    "through; if the server goes away, one report says how many files were saved\n"
    "and lists the others.\n\n"
    "  --private    others cannot see the attack: to them it does not exist\n"
    "  --shared     every player may read it (the default for a new attack)\n"
    "  --update ID  replace your attack ID with the one FILE; without --private or\n"
    "               --shared it keeps the privacy it had\n",
    bot_run_save};

/* ---- list ---- */

/* One row of a list: the server's names escaped (text_escape), so no name
 * makes a row of its own or reaches the terminal as a control. */
static int bot_list_row(const ProtoListEntry *en, void *ctx)
{
    (void)ctx;
    const AttackStats *s = &en->stats;
    char name[TEXT_ESCAPED_MAX(PROTO_MAX_ATTACK_NAME)], owner[TEXT_ESCAPED_MAX(PROTO_MAX_NAME)];
    printf("%llu\t%s\t%s\t%s\t%d\t%d\t%d\t%.3f\t%.1f\t%d\t%s\n", (unsigned long long)en->attack_id,
           text_escaped(en->name, name, sizeof name), text_escaped(en->owner, owner, sizeof owner),
           en->shared ? "shared" : "private", s->startup_ticks, s->active_ticks, s->recovery_ticks,
           (double)s->reach_m, (double)s->peak_tip_speed_mps, s->damage, bot_contact(s));
    return 0;
}

/* Prints every page of one list. */
static int bot_list_all(Bot *bot, int which)
{
    Err e;
    if (cl_attack_list_each(&bot->net, which, 0, bot_list_row, NULL, &e) < 0)
        return bot_fail("list", &e);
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
    if (bot_login(bot, 0, NULL))
        return 1;
    if (mine && bot_list_all(bot, PROTO_LIST_MINE))
        return 1;
    if (shared && bot_list_all(bot, PROTO_LIST_SHARED))
        return 1;
    return 0;
}

const BotCommand bot_cmd_list = {
    "list", "list your attacks and the ones others share, with their stats",
    "usage: fight-bot list [--mine | --shared]\n\n"
    "One line per attack, tab-separated, your own first and then the attacks other\n"
    "players share, each group in id order, with the stats the server computed:\n"
    "  ID NAME OWNER PRIVACY STARTUP ACTIVE RECOVERY REACH_M PEAK_TIP_MPS DAMAGE CONTACT\n"
    "PRIVACY is shared or private; STARTUP, ACTIVE and RECOVERY are 60 Hz ticks;\n"
    "CONTACT is where the swing lands on a standing opponent (torso, head, arm)\n"
    "or none.\n\n"
    "  --mine    only your own attacks (shared or private)\n"
    "  --shared  only the attacks other players share\n",
    bot_run_list};

/* ---- get, delete ---- */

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
    if (bot_login(bot, 0, NULL))
        return 1;
    ProtoAttackInfo info; /* about 300 bytes */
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
    if (bot_login(bot, 0, NULL))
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

/* ---- loadout ---- */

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
    if (bot_login(bot, 0, NULL))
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
