/* anim_golden: `fight-anim golden`, the golden hashes that pin the
 * simulation's bits.
 *
 * A golden file lists seeded bot matches (data/bots/ scripts, stock attacks
 * in the loadouts, options) and the hash of each one's last state, with the
 * simulation version, the rig's digest and a digest of the stock data they
 * were made with. `golden FILE` plays every match again and compares; the
 * sim_golden ctest runs it in the gcc build and in the clang sanitizer
 * build, so the same bits come out of both. `golden --write FILE` makes the
 * file, and refuses to replace one written under the same RULES_SIM_VERSION
 * unless told --force: a result must never change under one version.
 *
 *   format fight-golden/1
 *   sim_version 2
 *   rig_digest 0123456789abcdef
 *   data_digest 0123456789abcdef
 *   seed=1 bots=aggressive,counter loadouts=1234,52 rounds=2 round_ticks=600 ticks=1211 hash=...
 *
 * Loadouts are stock attacks by number: 1 overhead_cleave, 2 horizontal_slash,
 * 3 thrust, 4 rising_cut, 5 mocap_jab (data/attacks/), slot 1 first.
 */
#include "anim.h"

#include "attack.h"
#include "botmatch.h"
#include "file.h"
#include "hash.h"
#include "mem.h"
#include "script_file.h"

#include <stdlib.h>
#include <string.h>

#ifndef FIGHT_DATA_DIR
#define FIGHT_DATA_DIR "data"
#endif

#define GOLDEN_FORMAT "fight-golden/1"
#define GOLDEN_DEFAULT_MATCHES 125
#define GOLDEN_MAX_MATCHES 10000
#define GOLDEN_BOTS 5
#define GOLDEN_ATTACKS 5
#define GOLDEN_LINE_MAX 512

static const char *const golden_bot_names[GOLDEN_BOTS] = {"aggressive", "defensive", "chain_heavy",
                                                          "counter", "random"};
static const char *const golden_attack_files[GOLDEN_ATTACKS] = {
    "overhead_cleave", "horizontal_slash", "thrust", "rising_cut", "mocap_jab"};

typedef struct Golden {
    Rig rig;
    ScriptProgram bot[GOLDEN_BOTS];
    Attack attack[GOLDEN_ATTACKS];
    uint64_t data_digest;
} Golden;

typedef struct GoldenMatch {
    uint64_t seed;
    int bot[2];
    char loadout[2][MATCH_LOADOUT_MAX + 1]; /* digits 1-5 */
    int rounds, round_ticks;
    uint32_t ticks;
    uint64_t hash;
} GoldenMatch;

static int golden_load(Golden *g, const char *dir)
{
    Err e;
    if (rig_load_builtin(&g->rig, &e)) {
        fprintf(stderr, "fight-anim golden: %s\n", e.msg);
        return -1;
    }
    uint64_t h = HASH_FNV_OFFSET;
    char path[1024];
    for (int i = 0; i < GOLDEN_BOTS + GOLDEN_ATTACKS; i++) {
        int is_bot = i < GOLDEN_BOTS;
        snprintf(path, sizeof path, "%s/%s/%s.%s", dir, is_bot ? "bots" : "attacks",
                 is_bot ? golden_bot_names[i] : golden_attack_files[i - GOLDEN_BOTS],
                 is_bot ? "bot" : "json");
        char *text;
        size_t len;
        int rc = file_read(path, SCRIPT_MAX_TEXT, &text, &len, &e);
        if (!rc) {
            h = hash_bytes(hash_u64(h, len), text, len);
            rc = is_bot ? script_compile(text, len, path, &g->bot[i], &e)
                        : attack_parse(&g->rig, text, len, path, &g->attack[i - GOLDEN_BOTS], &e);
            mem_free(text);
        }
        if (rc) {
            fprintf(stderr, "fight-anim golden: %s\n", e.msg);
            return -1;
        }
    }
    g->data_digest = h;
    return 0;
}

/* Plays one match (recorded into replay when not NULL); 0, or -1 with a
 * message when its description is bad. */
static int golden_play(const Golden *g, GoldenMatch *m, const char *where, Replay *replay)
{
    Loadout lo[2];
    memset(lo, 0, sizeof lo);
    for (int f = 0; f < 2; f++) {
        for (const char *p = m->loadout[f]; *p; p++)
            lo[f].attack[lo[f].count++] = g->attack[*p - '1'];
    }
    MatchOptions o = {m->rounds, m->round_ticks, 0, m->seed};
    static MatchSetup setup;
    Err e;
    if (match_setup(&setup, &g->rig, lo, &o, &e)) {
        fprintf(stderr, "%s: %s\n", where, e.msg);
        return -1;
    }
    const ScriptProgram *bots[2] = {&g->bot[m->bot[0]], &g->bot[m->bot[1]]};
    MatchState st;
    m->ticks = botmatch_play(&setup, bots, &st, replay, NULL);
    m->hash = match_hash(&st);
    return 0;
}

/* The i-th match of a written file (from 1): every pair of bots in turn, the
 * loadouts, rounds and time limits drawn from the seed. */
static void golden_describe(int i, GoldenMatch *m)
{
    memset(m, 0, sizeof *m);
    m->seed = (uint64_t)i;
    m->bot[0] = ((i - 1) / GOLDEN_BOTS) % GOLDEN_BOTS;
    m->bot[1] = (i - 1) % GOLDEN_BOTS;
    uint64_t r = hash_mix(m->seed * 0x2545F4914F6CDD1Dull);
    for (int f = 0; f < 2; f++) {
        int n = 1 + (int)(r % MATCH_LOADOUT_MAX);
        r /= MATCH_LOADOUT_MAX;
        for (int k = 0; k < n; k++) {
            m->loadout[f][k] = (char)('1' + (int)(r % GOLDEN_ATTACKS));
            r /= GOLDEN_ATTACKS;
        }
    }
    m->rounds = 1 + (int)(r % RULES_ROUNDS_TO_WIN_MAX);
    r /= RULES_ROUNDS_TO_WIN_MAX;
    m->round_ticks = (5 + (int)(r % 11)) * RULES_TICK_HZ; /* 5 to 15 s */
}

static int golden_format_line(const GoldenMatch *m, char *out, size_t size)
{
    return snprintf(out, size,
                    "seed=%llu bots=%s,%s loadouts=%s,%s rounds=%d round_ticks=%d ticks=%u "
                    "hash=%016llx\n",
                    (unsigned long long)m->seed, golden_bot_names[m->bot[0]],
                    golden_bot_names[m->bot[1]], m->loadout[0], m->loadout[1], m->rounds,
                    m->round_ticks, (unsigned)m->ticks, (unsigned long long)m->hash);
}

static int golden_bot_index(const char *name, size_t len)
{
    for (int b = 0; b < GOLDEN_BOTS; b++)
        if (strlen(golden_bot_names[b]) == len && strncmp(golden_bot_names[b], name, len) == 0)
            return b;
    return -1;
}

/* bots=A,B and loadouts=DIGITS,DIGITS of a match; -1 with a message. */
static int golden_parse_bots(const char *bots, GoldenMatch *m, const char *where)
{
    const char *comma = strchr(bots, ',');
    if (!comma || (m->bot[0] = golden_bot_index(bots, (size_t)(comma - bots))) < 0 ||
        (m->bot[1] = golden_bot_index(comma + 1, strlen(comma + 1))) < 0) {
        fprintf(stderr,
                "%s: bots=%s: expected two of aggressive, defensive, chain_heavy, "
                "counter, random\n",
                where, bots);
        return -1;
    }
    return 0;
}

static int golden_parse_loadouts(const char *loads, GoldenMatch *m, const char *where)
{
    const char *comma = strchr(loads, ',');
    size_t l0 = comma ? (size_t)(comma - loads) : 0, l1 = comma ? strlen(comma + 1) : 0;
    int ok = comma && l0 >= 1 && l0 <= MATCH_LOADOUT_MAX && l1 >= 1 && l1 <= MATCH_LOADOUT_MAX;
    for (const char *p = loads; ok && *p; p++)
        ok = *p == ',' || (*p >= '1' && *p <= '0' + GOLDEN_ATTACKS);
    if (!ok) {
        fprintf(stderr, "%s: loadouts=%s: expected two lists of 1 to 4 digits from 1 to 5\n", where,
                loads);
        return -1;
    }
    memset(m->loadout, 0, sizeof m->loadout);
    memcpy(m->loadout[0], loads, l0);
    memcpy(m->loadout[1], comma + 1, l1);
    return 0;
}

/* One match line; -1 with a message naming the line when it is malformed. */
static int golden_parse_line(const char *line, GoldenMatch *m, const char *where)
{
    memset(m, 0, sizeof *m);
    char bots[64], loads[32];
    unsigned long long seed, hash;
    unsigned ticks;
    int n = 0;
    if (sscanf(line,
               "seed=%llu bots=%63s loadouts=%31s rounds=%d round_ticks=%d ticks=%u hash=%llx%n",
               &seed, bots, loads, &m->rounds, &m->round_ticks, &ticks, &hash, &n) != 7 ||
        line[n] != '\0') {
        fprintf(stderr,
                "%s: expected seed=N bots=A,B loadouts=DIGITS,DIGITS rounds=N "
                "round_ticks=N ticks=N hash=HEX\n",
                where);
        return -1;
    }
    m->seed = seed;
    m->ticks = ticks;
    m->hash = hash;
    return golden_parse_bots(bots, m, where) || golden_parse_loadouts(loads, m, where) ? -1 : 0;
}

static int golden_check(const Golden *g, const char *path)
{
    char *text;
    size_t len;
    Err e;
    if (file_read(path, 16u << 20, &text, &len, &e)) {
        fprintf(stderr, "fight-anim golden: %s\n", e.msg);
        return 1;
    }
    int status = 0, lineno = 0, matches = 0, failed = 0;
    int have_format = 0, have_version = 0;
    unsigned long long rig = 0, data = 0;
    for (char *line = text, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        lineno++;
        char where[1100];
        snprintf(where, sizeof where, "%s:%d", path, lineno);
        int version;
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (strncmp(line, "format ", 7) == 0) {
            if (strcmp(line + 7, GOLDEN_FORMAT) != 0) {
                fprintf(stderr, "%s: format %s is not %s\n", where, line + 7, GOLDEN_FORMAT);
                status = 1;
                break;
            }
            have_format = 1;
        } else if (sscanf(line, "sim_version %d", &version) == 1) {
            if (version != RULES_SIM_VERSION) {
                fprintf(stderr,
                        "%s: the golden hashes are for simulation version %d, this build is "
                        "version %d: write them again with fight-anim golden --write %s "
                        "(README, \"Golden hashes\")\n",
                        where, version, RULES_SIM_VERSION, path);
                status = 1;
                break;
            }
            have_version = 1;
        } else if (sscanf(line, "rig_digest %llx", &rig) == 1) {
            if (rig != rig_digest(&g->rig)) {
                fprintf(stderr,
                        "%s: the golden hashes were made with rig digest %016llx, this build's "
                        "rig has %016llx: the rig file changed under simulation version %d\n",
                        where, rig, (unsigned long long)rig_digest(&g->rig), RULES_SIM_VERSION);
                status = 1;
                break;
            }
        } else if (sscanf(line, "data_digest %llx", &data) == 1) {
            if (data != g->data_digest) {
                fprintf(stderr,
                        "%s: the golden hashes were made with data digest %016llx, the stock "
                        "bots and attacks here give %016llx: one of them changed\n",
                        where, data, (unsigned long long)g->data_digest);
                status = 1;
                break;
            }
        } else {
            GoldenMatch want, got;
            if (!have_format || !have_version) {
                fprintf(stderr, "%s: expected the format and sim_version lines first\n", where);
                status = 1;
                break;
            }
            if (golden_parse_line(line, &want, where)) {
                status = 1;
                break;
            }
            got = want;
            if (golden_play(g, &got, where, NULL)) {
                status = 1;
                break;
            }
            matches++;
            if (got.ticks != want.ticks || got.hash != want.hash) {
                fprintf(stderr,
                        "%s: seed %llu: recorded %u ticks with hash %016llx, this build plays %u "
                        "ticks with hash %016llx\n",
                        where, (unsigned long long)want.seed, (unsigned)want.ticks,
                        (unsigned long long)want.hash, (unsigned)got.ticks,
                        (unsigned long long)got.hash);
                failed++;
            }
        }
    }
    mem_free(text);
    if (status)
        return status;
    if (failed || matches == 0) {
        fprintf(stderr, "fight-anim golden: %d of %d matches differ\n", failed, matches);
        return 1;
    }
    printf("fight-anim golden: %d matches agree (simulation version %d, rig digest %016llx, "
           "data digest %016llx)\n",
           matches, RULES_SIM_VERSION, (unsigned long long)rig_digest(&g->rig),
           (unsigned long long)g->data_digest);
    return fflush(stdout) == 0 ? 0 : 1;
}

/* The simulation version a golden file was written for, or -1. */
static int golden_file_version(const char *path)
{
    char *text;
    size_t len;
    if (file_read(path, 16u << 20, &text, &len, NULL))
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
        if (golden_play(g, &m, "fight-anim golden", NULL)) {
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
    const char *file = NULL, *dir = FIGHT_DATA_DIR;
    int write = 0, force = 0;
    uint64_t matches = GOLDEN_DEFAULT_MATCHES;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--write") == 0) {
            write = 1;
        } else if (strcmp(argv[i], "--force") == 0) {
            force = 1;
        } else if (strcmp(argv[i], "--data") == 0 || strcmp(argv[i], "--matches") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "fight-anim golden: %s needs a value\n", argv[i]);
                return 2;
            }
            if (argv[i][2] == 'd')
                dir = argv[++i];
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
    if (!file) {
        fprintf(stderr, "fight-anim golden: FILE is missing (see --help)\n");
        return 2;
    }
    if (force && !write) {
        fprintf(stderr, "fight-anim golden: --force goes with --write\n");
        return 2;
    }
    static Golden g;
    if (golden_load(&g, dir))
        return 1;
    return write ? golden_write(&g, file, (int)matches, force) : golden_check(&g, file);
}

const AnimCommand anim_cmd_golden = {
    "golden", "check (or write) the simulation's golden hashes",
    "usage: fight-anim golden FILE [--data DIR]\n"
    "       fight-anim golden --write FILE [--matches N] [--force] [--data DIR]\n\n"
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
    static Golden g;
    static Replay replay;
    if (golden_load(&g, dir) || golden_play(&g, &m, "fight-anim match", &replay))
        return 1;
    char line[GOLDEN_LINE_MAX];
    golden_format_line(&m, line, sizeof line);
    fputs(line, stdout);
    for (int r = 0; r < replay.round_count; r++) {
        const MatchRound *mr = &replay.round[r];
        printf("round %d: %s by %s at tick %u, health %d - %d\n", r + 1,
               mr->winner < 0 ? "a draw" : golden_bot_names[m.bot[mr->winner]],
               match_end_name(mr->reason), (unsigned)mr->tick, mr->health[0], mr->health[1]);
    }
    printf("winner: %s\n",
           replay.winner < 0 ? "none (a draw)" : golden_bot_names[m.bot[replay.winner]]);
    if (out) {
        static uint8_t blob[REPLAY_MAX_BYTES];
        size_t len = 0;
        Err e;
        if (replay_encode(&replay, blob, sizeof blob, &len, &e)) {
            fprintf(stderr, "fight-anim match: %s\n", e.msg);
            return 1;
        }
        if (golden_write_blob(out, blob, len))
            return 1;
        printf("wrote %s (%zu bytes)\n", out, len);
    }
    return fflush(stdout) == 0 ? 0 : 1;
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
