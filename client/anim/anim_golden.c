/* anim_golden: `fight-anim golden`, the golden hashes that pin the
 * simulation's bits (the file and its checks: common/io/golden.h).
 *
 * `golden FILE` plays every match again and compares; the sim_golden ctest
 * runs it in the gcc build and in the clang sanitizer build, so the same bits
 * come out of both. `golden --write FILE` makes the file, and refuses to
 * replace one written under the same RULES_SIM_VERSION unless told --force: a
 * result must never change under one version. `golden --fixture OUT` writes
 * the matches' inputs for sim-golden, which checks the same file in a build
 * of the simulation alone for another CPU (tests/cross/).
 */
#include "anim/anim.h"

#include "io/attack.h"
#include "base/file.h"
#include "io/golden.h"
#include "sim/hash.h"
#include "base/mem.h"

#include <stdlib.h>
#include <string.h>

#ifndef FIGHT_DATA_DIR
#define FIGHT_DATA_DIR "data"
#endif

#define GOLDEN_DEFAULT_MATCHES 125
#define GOLDEN_MAX_MATCHES 10000

/* The rig, the stock bots and attacks of dir, and their digest; with
 * fixture, the fixture of them written there too. */
static int golden_load(Golden *g, const char *dir, const char *fixture)
{
    Err e;
    if (rig_load_builtin(&g->rig, &e)) {
        fprintf(stderr, "fight-anim golden: %s\n", e.msg);
        return -1;
    }
    uint64_t h = HASH_FNV_OFFSET;
    char path[1024];
    char *bot_text[GOLDEN_BOTS] = {NULL};
    size_t bot_len[GOLDEN_BOTS] = {0};
    int rc = 0;
    for (int i = 0; !rc && i < GOLDEN_BOTS + GOLDEN_ATTACKS; i++) {
        int is_bot = i < GOLDEN_BOTS;
        snprintf(path, sizeof path, "%s/%s/%s.%s", dir, is_bot ? "bots" : "attacks",
                 is_bot ? golden_bot_names[i] : golden_attack_files[i - GOLDEN_BOTS],
                 is_bot ? "bot" : "json");
        char *text;
        size_t len;
        rc = file_read(path, SCRIPT_MAX_TEXT, &text, &len, &e);
        if (rc)
            break;
        h = hash_bytes(hash_u64(h, len), text, len);
        if (is_bot) {
            rc = script_compile(text, len, path, &g->bot[i], &e);
            bot_text[i] = text;
            bot_len[i] = len;
        } else {
            rc = attack_parse(&g->rig, text, len, path, &g->attack[i - GOLDEN_BOTS], &e);
            mem_free(text);
        }
    }
    g->data_digest = h;
    if (!rc && fixture) {
        const char *const texts[GOLDEN_BOTS] = {bot_text[0], bot_text[1], bot_text[2],
                                                bot_text[3], bot_text[4]};
        rc = golden_fixture_write(g, texts, bot_len, fixture, &e);
    }
    for (int i = 0; i < GOLDEN_BOTS; i++)
        mem_free(bot_text[i]);
    if (rc) {
        fprintf(stderr, "fight-anim golden: %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* The simulation version a golden file was written for, or -1. */
static int golden_file_version(const char *path)
{
    char *text;
    size_t len;
    if (file_read(path, GOLDEN_FILE_MAX, &text, &len, NULL))
        return -1;
    const char *at = strstr(text, "\nsim_version ");
    int v = at ? atoi(at + 13) : -1;
    mem_free(text);
    return v;
}

static int golden_write(const Golden *g, const char *path, int matches, int force)
{
    int old = golden_file_version(path);
    if (old == RULES_SIM_VERSION && !force) {
        fprintf(stderr,
                "fight-anim golden: %s already holds golden hashes for simulation version %d; "
                "results never change within a version: bump RULES_SIM_VERSION "
                "(common/sim/rules.h) for a change to the rules, or pass --force "
                "(docs/combat.md, \"Determinism and golden hashes\")\n",
                path, old);
        return 1;
    }
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "w");
    if (!out) {
        perror(tmp);
        return 1;
    }
    fprintf(out, "# Golden hashes of the combat simulation: one seeded bot match a line and the\n"
                 "# hash of its last state. Checked by the sim_golden test (fight-anim golden\n"
                 "# FILE) in the gcc and the clang sanitizer builds; written only by fight-anim\n"
                 "# golden --write FILE (docs/combat.md). Loadouts are stock attacks:\n"
                 "# 1 overhead_cleave, 2 horizontal_slash, 3 thrust, 4 rising_cut, 5 mocap_jab.\n");
    fprintf(out, "format %s\nsim_version %d\nrig_digest %016llx\ndata_digest %016llx\n",
            GOLDEN_FORMAT, RULES_SIM_VERSION, (unsigned long long)rig_digest(&g->rig),
            (unsigned long long)g->data_digest);
    for (int i = 1; i <= matches; i++) {
        GoldenMatch m;
        golden_describe(i, &m);
        Err pe;
        if (golden_play(g, &m, NULL, &pe)) {
            fprintf(stderr, "fight-anim golden: %s\n", pe.msg);
            fclose(out);
            remove(tmp);
            return 1;
        }
        char line[GOLDEN_LINE_MAX];
        golden_format_line(&m, line, sizeof line);
        fputs(line, out);
    }
    if (fclose(out) != 0 || rename(tmp, path) != 0) {
        perror(path);
        remove(tmp);
        return 1;
    }
    printf("fight-anim golden: wrote %d matches to %s (simulation version %d)\n", matches, path,
           RULES_SIM_VERSION);
    return 0;
}

static int anim_run_golden(void *ctx, Cli *cli)
{
    (void)ctx;
    const char *dir = cli_given(cli, "--data") ? cli_string(cli, "--data") : FIGHT_DATA_DIR;
    const char *fixture = cli_string(cli, "--fixture");
    int write = cli_flag(cli, "--write"), force = cli_flag(cli, "--force");
    int matches = (int)cli_int(cli, "--matches");
    if (cli->npos > 1)
        return cli_fail(cli, "one FILE only (\"%s\" is extra)", cli->pos[1]);
    const char *file = cli->npos ? cli->pos[0] : NULL;
    if (fixture && (file || write || force))
        return cli_fail(cli, "--fixture OUT takes no FILE, --write or --force");
    if (!file && !fixture)
        return cli_fail(cli, "FILE is missing");
    if (force && !write)
        return cli_fail(cli, "--force goes with --write");
    Golden *g = mem_calloc(1, sizeof *g); /* the compiled bots: too large for a stack */
    int status = 1;
    if (!g) {
        fprintf(stderr, "fight-anim golden: out of memory\n");
    } else if (golden_load(g, dir, fixture)) {
        status = 1;
    } else if (fixture) {
        printf("fight-anim golden: wrote the fixture %s (rig, attacks, bots; data digest "
               "%016llx)\n",
               fixture, (unsigned long long)g->data_digest);
        status = 0;
    } else {
        status = write ? golden_write(g, file, matches, force)
                       : golden_check(g, file, "fight-anim golden");
    }
    mem_free(g);
    return status;
}

static const CliOption anim_golden_options[] = {
    {"--write", CLI_FLAG, NULL,
     "make FILE: N matches over every pair of stock bots, with\n"
     "loadouts, rounds and time limits drawn from each seed",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--force", CLI_FLAG, NULL,
     "replace a FILE written under this same simulation version\n"
     "(without it that is refused: bump RULES_SIM_VERSION instead)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--matches", CLI_INT, "N", "how many matches --write plays", CLI_TEXT(GOLDEN_DEFAULT_MATCHES),
     1, GOLDEN_MAX_MATCHES, NULL, 0, 0, NULL},
    {"--fixture", CLI_PATH, "OUT",
     "write the matches' inputs (the rig and attacks as read\n"
     "here, the bots' scripts) for sim-golden, which checks FILE in\n"
     "a build of the simulation alone, for another CPU",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--data", CLI_PATH, "DIR", "where the stock bots and attacks are (default the source\n"
     "tree's data/)", NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand anim_cmd_golden = {
    "golden", "check (or write) the simulation's golden hashes",
    "FILE [--data DIR]\n"
    "--write FILE [--matches N] [--force] [--data DIR]\n"
    "--fixture OUT [--data DIR]",
    "Plays every seeded bot match FILE lists (the stock bots of DIR/bots and\n"
    "attacks of DIR/attacks, DIR defaulting to the source tree's data/) and\n"
    "compares its length and the hash of its last state with the recorded ones,\n"
    "after the simulation version, the rig's digest and the stock data's digest.\n"
    "Exit status 0 when every match agrees, 1 otherwise, naming each line.\n",
    anim_golden_options, NULL, anim_run_golden};

/* ---- fight-anim match: one bot match played offline, its replay written ---- */

static int golden_write_blob(const char *path, const uint8_t *blob, size_t len)
{
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "wb");
    int ok = out && fwrite(blob, 1, len, out) == len;
    ok = out && fclose(out) == 0 && ok;
    if (!ok || rename(tmp, path) != 0) {
        perror(path);
        remove(tmp);
        return -1;
    }
    return 0;
}

/* anim_run_match's match: played into replay (blob: the encoded one, when
 * out names a file to write it to). */
static int anim_match_play(Golden *g, Replay *replay, uint8_t *blob, const char *dir,
                           const GoldenMatch *mp, const char *out)
{
    if (!g || !replay || (out && !blob)) {
        fprintf(stderr, "fight-anim match: out of memory\n");
        return 1;
    }
    GoldenMatch m = *mp;
    if (golden_load(g, dir, NULL))
        return 1;
    Err pe;
    if (golden_play(g, &m, replay, &pe)) {
        fprintf(stderr, "fight-anim match: %s\n", pe.msg);
        return 1;
    }
    char line[GOLDEN_LINE_MAX];
    golden_format_line(&m, line, sizeof line);
    fputs(line, stdout);
    for (int r = 0; r < replay->round_count; r++) {
        const MatchRound *mr = &replay->round[r];
        printf("round %d: %s by %s at tick %u, health %d - %d\n", r + 1,
               mr->winner < 0 ? "a draw" : golden_bot_names[m.bot[mr->winner]],
               match_end_name(mr->reason), (unsigned)mr->tick, mr->health[0], mr->health[1]);
    }
    printf("winner: %s\n",
           replay->winner < 0 ? "none (a draw)" : golden_bot_names[m.bot[replay->winner]]);
    if (out) {
        size_t len = 0;
        Err e;
        if (replay_encode(replay, blob, REPLAY_MAX_BYTES, &len, &e)) {
            fprintf(stderr, "fight-anim match: %s\n", e.msg);
            return 1;
        }
        if (golden_write_blob(out, blob, len))
            return 1;
        printf("wrote %s (%zu bytes)\n", out, len);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}

static int anim_run_match(void *ctx, Cli *cli)
{
    (void)ctx;
    GoldenMatch m;
    memset(&m, 0, sizeof m);
    m.rounds = (int)cli_int(cli, "--rounds");
    m.round_ticks = (int)cli_int(cli, "--round-ticks");
    memcpy(m.loadout[0], "1234", 4);
    memcpy(m.loadout[1], "1234", 4);
    const char *dir = cli_given(cli, "--data") ? cli_string(cli, "--data") : FIGHT_DATA_DIR;
    const char *out = cli_string(cli, "--out");
    const char *bots = cli_string(cli, "--bots");
    if (cli->npos > 0)
        return cli_fail(cli, "unexpected argument \"%s\"", cli->pos[0]);
    if (!bots)
        return cli_fail(cli, "--bots A,B is missing");
    if (golden_parse_bots(bots, &m, "fight-anim match: --bots"))
        return 2;
    if (cli_given(cli, "--loadouts") &&
        golden_parse_loadouts(cli_string(cli, "--loadouts"), &m, "fight-anim match: --loadouts"))
        return 2;
    /* A whole number up to UINT64_MAX, wider than a CLI_INT: read here. */
    if (cli_given(cli, "--seed") &&
        anim_parse_uint(cli_string(cli, "--seed"), "--seed", UINT64_MAX, &m.seed))
        return 2;
    /* The compiled bots, the replay and its blob: too large for a stack. */
    Golden *g = mem_calloc(1, sizeof *g);
    Replay *replay = mem_alloc(sizeof *replay);
    uint8_t *blob = out ? mem_alloc(REPLAY_MAX_BYTES) : NULL;
    int status = anim_match_play(g, replay, blob, dir, &m, out);
    mem_free(g);
    mem_free(replay);
    mem_free(blob);
    return status;
}

static const CliOption anim_match_options[] = {
    {"--bots", CLI_STRING, "A,B", "the stock scripts of fighter 0 and fighter 1", NULL, 0, 0, NULL,
     0, 0, NULL},
    {"--seed", CLI_STRING, "S", "the bots' random choices (a whole number)", "0", 0, 0, NULL, 0, 0,
     NULL},
    {"--loadouts", CLI_STRING, "L,L",
     "stock attacks by number, slot 1 first: 1 overhead_cleave,\n"
     "2 horizontal_slash, 3 thrust, 4 rising_cut, 5 mocap_jab",
     "1234,1234", 0, 0, NULL, 0, 0, NULL},
    {"--rounds", CLI_INT, "N", "rounds to win", CLI_TEXT(RULES_ROUNDS_TO_WIN), 1,
     RULES_ROUNDS_TO_WIN_MAX, NULL, 0, 0, NULL},
    {"--round-ticks", CLI_INT, "T", "a round's time limit in ticks", "3600", RULES_ROUND_MIN_TICKS,
     RULES_ROUND_MAX_TICKS, NULL, 0, 0, NULL},
    {"--out", CLI_PATH, "FILE", "write the replay there", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--data", CLI_PATH, "DIR", "where the stock bots and attacks are (default the source\n"
     "tree's data/)", NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand anim_cmd_match = {
    "match", "play two stock bots against each other and write the replay",
    "--bots A,B [--seed S] [--loadouts DIGITS,DIGITS]\n"
    " [--rounds N] [--round-ticks T] [--out FILE] [--data DIR]",
    "Plays one bot match offline, as the golden hashes do (botmatch_play): fighter\n"
    "0 runs the stock script A, fighter 1 the stock script B (aggressive, defensive,\n"
    "chain_heavy, counter, random, from DIR/bots). Prints the match as a golden-hash\n"
    "line (seed, bots, loadouts, rounds, round_ticks, ticks, the last state's\n"
    "hash), each round's result and the winner; --out writes its replay (the blob\n"
    "of docs/replay.md, which `fight replay FILE` plays).\n",
    anim_match_options, NULL, anim_run_match};
