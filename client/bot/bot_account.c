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

static int bot_run_register(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    if (cli->npos > 0)
        return cli_fail(cli, "no arguments, please (\"%s\" is extra)", cli->pos[0]);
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

const CliCommand bot_cmd_register = {
    "register", "register NAME on the server (making this machine's key for it)", "",
    "Registers NAME (--as) on the server with this machine's key for it, making the\n"
    "key first when there is none (~/.config/fight/keys/NAME.key, mode 0600). One\n"
    "key serves the name on every server. Registering again with the same key\n"
    "succeeds, so it is safe to repeat. Prints one line:\n"
    "  registered \"NAME\" on SERVER; its key is PATH\n"
    "  \"NAME\" was already registered on SERVER with this machine's key, PATH\n"
    "A name that another key holds is refused (name_taken), saying whether this\n"
    "machine holds a key for it.\n",
    NULL, NULL, bot_run_register};

/* ---- save ---- */

/* One file of a save: its path and, once read, the attack. */
typedef struct BotFile {
    const char *path;
    Attack attack;
} BotFile;

static int bot_run_save(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    int privacy = CL_KEEP_PRIVACY, nfiles = cli->npos;
    int64_t update = cli_given(cli, "--update") ? (int64_t)cli_int(cli, "--update") : 0;
    if (cli_flag(cli, "--private") && cli_flag(cli, "--shared"))
        return cli_fail(cli, "--private and --shared exclude each other");
    if (cli_flag(cli, "--private") || cli_flag(cli, "--shared"))
        privacy = cli_flag(cli, "--shared");
    if (nfiles == 0)
        return cli_fail(cli, "FILE is missing");
    if (update && nfiles != 1)
        return cli_fail(cli, "--update %lld takes exactly one FILE, not %d", (long long)update,
                        nfiles);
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
    for (int i = 0; i < nfiles; i++) {
        Err e;
        files[good].path = cli->pos[i];
        if (attack_load_file(&bot->rig, cli->pos[i], &files[good].attack, &e))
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

static const CliOption bot_save_options[] = {
    {"--private", CLI_FLAG, NULL, "others cannot see the attack: to them it does not exist", NULL,
     0, 0, NULL, 0, 0, NULL},
    {"--shared", CLI_FLAG, NULL, "every player may read it (the default for a new attack)", NULL,
     0, 0, NULL, 0, 0, NULL},
    {"--update", CLI_INT, "ID",
     "replace your attack ID with the one FILE; without\n"
     "--private or --shared it keeps the privacy it had",
     NULL, 1, CLI_UNBOUNDED, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand bot_cmd_save = {
    "save", "upload attack files (registering NAME on first use)",
    "[--private | --shared] [--update ID] FILE...",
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
    "and lists the others.\n",
    bot_save_options, NULL, bot_run_save};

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

static int bot_run_list(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    int mine = !cli_flag(cli, "--shared"), shared = !cli_flag(cli, "--mine");
    if (cli->npos > 0)
        return cli_fail(cli, "unknown argument \"%s\"", cli->pos[0]);
    if (!mine && !shared)
        return cli_fail(cli, "--mine and --shared exclude each other");
    if (bot_login(bot, 0, NULL))
        return 1;
    if (mine && bot_list_all(bot, PROTO_LIST_MINE))
        return 1;
    if (shared && bot_list_all(bot, PROTO_LIST_SHARED))
        return 1;
    return 0;
}

static const CliOption bot_list_options[] = {
    {"--mine", CLI_FLAG, NULL, "only your own attacks (shared or private)", NULL, 0, 0, NULL, 0, 0,
     NULL},
    {"--shared", CLI_FLAG, NULL, "only the attacks other players share", NULL, 0, 0, NULL, 0, 0,
     NULL},
    CLI_END,
};

const CliCommand bot_cmd_list = {
    "list", "list your attacks and the ones others share, with their stats",
    "[--mine | --shared]",
    "One line per attack, tab-separated, your own first and then the attacks other\n"
    "players share, each group in id order, with the stats the server computed:\n"
    "  ID NAME OWNER PRIVACY STARTUP ACTIVE RECOVERY REACH_M PEAK_TIP_MPS DAMAGE CONTACT\n"
    "PRIVACY is shared or private; STARTUP, ACTIVE and RECOVERY are 60 Hz ticks;\n"
    "CONTACT is where the swing lands on a standing opponent (torso, head, arm)\n"
    "or none.\n",
    bot_list_options, NULL, bot_run_list};

/* ---- get, delete ---- */

/* One positive id argument and nothing else. */
static int64_t bot_one_id(const Cli *cli)
{
    if (cli->npos != 1) {
        cli_fail(cli, "exactly one ID, please");
        return -1;
    }
    return bot_parse_id(cli->pos[0], "ID");
}

static int bot_run_get(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    int64_t id = bot_one_id(cli);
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

const CliCommand bot_cmd_get = {
    "get", "print an attack as JSON", "ID",
    "Prints attack ID (yours, or one another player shares) in the fight-attack/1\n"
    "file form, ready for fight-anim or another save.\n",
    NULL, NULL, bot_run_get};

static int bot_run_delete(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    int64_t id = bot_one_id(cli);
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

const CliCommand bot_cmd_delete = {
    "delete", "delete one of your attacks", "ID",
    "Deletes your attack ID (and takes it out of your loadout). Prints\n"
    "\"deleted ID\". Only an attack's owner may delete it.\n",
    NULL, NULL, bot_run_delete};

/* ---- loadout ---- */

static int bot_run_loadout(void *ctx, Cli *cli)
{
    Bot *bot = ctx;
    int clear = cli_flag(cli, "--clear"), nids = cli->npos;
    if (clear && nids > 0)
        return cli_fail(cli, "--clear or IDs, not both");
    if (nids > PROTO_LOADOUT_MAX)
        return cli_fail(cli, "at most %d attacks, not %d", PROTO_LOADOUT_MAX, nids);
    int64_t ids[PROTO_LOADOUT_MAX];
    for (int i = 0; i < nids; i++)
        if ((ids[i] = bot_parse_id(cli->pos[i], "ID")) < 0)
            return 2;
    if (bot_login(bot, 0, NULL))
        return 1;
    Err e;
    int n = nids;
    if ((nids > 0 || clear) && cl_loadout_set(&bot->net, ids, n, &e))
        return bot_fail("loadout", &e);
    if (cl_loadout_get(&bot->net, ids, &n, &e))
        return bot_fail("loadout", &e);
    printf("loadout");
    for (int i = 0; i < n; i++)
        printf(" %lld", (long long)ids[i]);
    printf("\n");
    return 0;
}

static const CliOption bot_loadout_options[] = {
    {"--clear", CLI_FLAG, NULL, "empty the loadout", NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand bot_cmd_loadout = {
    "loadout", "set or show your chain of attacks", "[ID... | --clear]",
    "With IDs (1 to 4 of your own attacks, in chain order, repeats allowed) sets\n"
    "your loadout; --clear empties it; with neither shows it. Prints the loadout\n"
    "as the server keeps it:\n"
    "  loadout ID ID...\n",
    bot_loadout_options, NULL, bot_run_loadout};
