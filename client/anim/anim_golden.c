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
                "(README, \"Golden hashes\")\n",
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
                 "# golden --write FILE (README, \"Golden hashes\"). Loadouts are stock attacks:\n"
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

static int anim_run_golden(int argc, char **argv)
{
    const char *file = NULL, *dir = FIGHT_DATA_DIR, *fixture = NULL;
    int write = 0, force = 0;
    uint64_t matches = GOLDEN_DEFAULT_MATCHES;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--write") == 0) {
            write = 1;
        } else if (strcmp(argv[i], "--force") == 0) {
            force = 1;
        } else if (strcmp(argv[i], "--data") == 0 || strcmp(argv[i], "--matches") == 0 ||
                   strcmp(argv[i], "--fixture") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "fight-anim golden: %s needs a value\n", argv[i]);
                return 2;
            }
            if (argv[i][2] == 'd')
                dir = argv[++i];
            else if (argv[i][2] == 'f')
                fixture = argv[++i];
            else if (anim_parse_uint(argv[i + 1], "--matches", GOLDEN_MAX_MATCHES, &matches) ||
                     matches == 0)
                return 2;
            else
                i++;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "fight-anim golden: unknown option \"%s\"\n", argv[i]);
            return 2;
        } else if (!file) {
            file = argv[i];
        } else {
            fprintf(stderr, "fight-anim golden: one FILE only (\"%s\" is extra)\n", argv[i]);
            return 2;
        }
    }
    if (fixture && (file || write || force)) {
        fprintf(stderr, "fight-anim golden: --fixture OUT takes no FILE, --write or --force\n");
        return 2;
    }
    if (!file && !fixture) {
        fprintf(stderr, "fight-anim golden: FILE is missing (see --help)\n");
        return 2;
    }
    if (force && !write) {
        fprintf(stderr, "fight-anim golden: --force goes with --write\n");
        return 2;
    }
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
        status = write ? golden_write(g, file, (int)matches, force)
                       : golden_check(g, file, "fight-anim golden");
    }
    mem_free(g);
    return status;
}

const AnimCommand anim_cmd_golden = {
    "golden", "check (or write) the simulation's golden hashes",
    "usage: fight-anim golden FILE [--data DIR]\n"
    "       fight-anim golden --write FILE [--matches N] [--force] [--data DIR]\n"
    "       fight-anim golden --fixture OUT [--data DIR]\n\n"
    "Plays every seeded bot match FILE lists (the stock bots of DIR/bots and\n"
    "attacks of DIR/attacks, DIR defaulting to the source tree's data/) and\n"
    "compares its length and the hash of its last state with the recorded ones,\n"
    "after the simulation version, the rig's digest and the stock data's digest.\n"
    "Exit status 0 when every match agrees, 1 otherwise, naming each line.\n\n"
    "  --write      make FILE: N matches (default 125) over every pair of stock\n"
    "               bots, with loadouts, rounds and time limits drawn from each seed\n"
    "  --force      replace a FILE written under this same simulation version\n"
    "               (without it that is refused: bump RULES_SIM_VERSION instead)\n"
    "  --matches N  how many matches --write plays\n"
    "  --fixture OUT  write the matches' inputs (the rig and attacks as read\n"
    "               here, the bots' scripts) for sim-golden, which checks FILE in\n"
    "               a build of the simulation alone, for another CPU\n"
    "  --data DIR   where the stock bots and attacks are\n",
    anim_run_golden};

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

static int anim_run_match(int argc, char **argv)
{
    GoldenMatch m;
    memset(&m, 0, sizeof m);
    m.rounds = RULES_ROUNDS_TO_WIN;
    m.round_ticks = RULES_ROUND_TICKS;
    memcpy(m.loadout[0], "1234", 4);
    memcpy(m.loadout[1], "1234", 4);
    const char *dir = FIGHT_DATA_DIR, *out = NULL, *bots = NULL;
    for (int i = 0; i < argc; i++) {
        const char *o = argv[i];
        if (o[0] != '-' || i + 1 >= argc) {
            fprintf(stderr, "fight-anim match: %s \"%s\" (see --help)\n",
                    o[0] == '-' ? "a value is missing after" : "unexpected argument", o);
            return 2;
        }
        const char *v = argv[++i];
        uint64_t n = 0;
        if (strcmp(o, "--bots") == 0) {
            bots = v;
            if (golden_parse_bots(v, &m, "fight-anim match: --bots"))
                return 2;
        } else if (strcmp(o, "--loadouts") == 0) {
            if (golden_parse_loadouts(v, &m, "fight-anim match: --loadouts"))
                return 2;
        } else if (strcmp(o, "--seed") == 0) {
            if (anim_parse_uint(v, o, UINT64_MAX, &m.seed))
                return 2;
        } else if (strcmp(o, "--rounds") == 0) {
            if (anim_parse_uint(v, o, RULES_ROUNDS_TO_WIN_MAX, &n) || n == 0)
                return 2;
            m.rounds = (int)n;
        } else if (strcmp(o, "--round-ticks") == 0) {
            if (anim_parse_uint(v, o, RULES_ROUND_MAX_TICKS, &n) || n < RULES_ROUND_MIN_TICKS) {
                fprintf(stderr, "fight-anim match: --round-ticks takes %d to %d\n",
                        RULES_ROUND_MIN_TICKS, RULES_ROUND_MAX_TICKS);
                return 2;
            }
            m.round_ticks = (int)n;
        } else if (strcmp(o, "--out") == 0) {
            out = v;
        } else if (strcmp(o, "--data") == 0) {
            dir = v;
        } else {
            fprintf(stderr, "fight-anim match: unknown option \"%s\"\n", o);
            return 2;
        }
    }
    if (!bots) {
        fprintf(stderr, "fight-anim match: --bots A,B is missing (see --help)\n");
        return 2;
    }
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

const AnimCommand anim_cmd_match = {
    "match", "play two stock bots against each other and write the replay",
    "usage: fight-anim match --bots A,B [--seed S] [--loadouts DIGITS,DIGITS]\n"
    "                        [--rounds N] [--round-ticks T] [--out FILE] [--data DIR]\n\n"
    "Plays one bot match offline, as the golden hashes do (botmatch_play): fighter\n"
    "0 runs the stock script A, fighter 1 the stock script B (aggressive, defensive,\n"
    "chain_heavy, counter, random, from DIR/bots). Prints the match as a golden-hash\n"
    "line (seed, bots, loadouts, rounds, round_ticks, ticks, the last state's\n"
    "hash), each round's result and the winner; --out writes its replay (the blob\n"
    "of docs/replay.md, which `fight replay FILE` plays).\n\n"
    "  --seed S         the bots' random choices (default 0)\n"
    "  --loadouts L,L   stock attacks by number, slot 1 first: 1 overhead_cleave,\n"
    "                   2 horizontal_slash, 3 thrust, 4 rising_cut, 5 mocap_jab\n"
    "                   (default 1234,1234)\n"
    "  --rounds N       rounds to win, 1 to 3 (default 2)\n"
    "  --round-ticks T  a round's time limit in ticks, 60 to 5940 (default 3600)\n"
    "  --out FILE       write the replay there\n"
    "  --data DIR       where the stock bots and attacks are (default the source\n"
    "                   tree's data/)\n",
    anim_run_match};
