/* golden: the golden hashes and their fixture (see golden.h). fight_sim,
 * file and mem only (libc): sim-golden builds it for other CPUs without the
 * rest of common/. */
#include "io/golden.h"

#include "sim/botmatch.h"
#include "base/file.h"
#include "sim/hash.h"
#include "base/mem.h"

#include <stdio.h>
#include <string.h>

const char *const golden_bot_names[GOLDEN_BOTS] = {"aggressive", "defensive", "chain_heavy",
                                                   "counter", "random"};
const char *const golden_attack_files[GOLDEN_ATTACKS] = {"overhead_cleave", "horizontal_slash",
                                                         "thrust", "rising_cut", "mocap_jab"};

int golden_play(const Golden *g, GoldenMatch *m, Replay *replay, Err *e)
{
    Loadout lo[2];
    memset(lo, 0, sizeof lo);
    for (int f = 0; f < 2; f++) {
        for (const char *p = m->loadout[f]; *p; p++)
            lo[f].attack[lo[f].count++] = g->attack[*p - '1'];
    }
    MatchOptions o = {m->rounds, m->round_ticks, 0, m->seed};
    MatchSetup *setup = mem_alloc(sizeof *setup); /* tens of KB: not for a stack */
    if (!setup)
        return err_set(e, ERR_NOMEM, "out of memory for a match setup");
    int rc = match_setup(setup, &g->rig, lo, &o, e);
    if (rc) {
        mem_free(setup);
        return rc;
    }
    const ScriptProgram *bots[2] = {&g->bot[m->bot[0]], &g->bot[m->bot[1]]};
    MatchState st;
    m->ticks = botmatch_play(setup, bots, &st, replay, NULL);
    m->hash = match_hash(&st);
    mem_free(setup);
    return ERR_OK;
}

/* The i-th match of a written file (from 1): every pair of bots in turn, the
 * loadouts, rounds and time limits drawn from the seed. */
void golden_describe(int i, GoldenMatch *m)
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

int golden_format_line(const GoldenMatch *m, char *out, size_t size)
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
int golden_parse_bots(const char *bots, GoldenMatch *m, const char *where)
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

int golden_parse_loadouts(const char *loads, GoldenMatch *m, const char *where)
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

int golden_check(const Golden *g, const char *path, const char *who)
{
    char *text;
    size_t len;
    Err e;
    if (file_read(path, GOLDEN_FILE_MAX, &text, &len, &e)) {
        fprintf(stderr, "%s: %s\n", who, e.msg);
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
                        "(docs/combat.md, \"Determinism and golden hashes\")\n",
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
            Err pe;
            if (golden_play(g, &got, NULL, &pe)) {
                fprintf(stderr, "%s: %s\n", where, pe.msg);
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
        fprintf(stderr, "%s: %d of %d matches differ\n", who, failed, matches);
        return 1;
    }
    printf("%s: %d matches agree (simulation version %d, rig digest %016llx, "
           "data digest %016llx)\n",
           who, matches, RULES_SIM_VERSION, (unsigned long long)rig_digest(&g->rig),
           (unsigned long long)g->data_digest);
    return fflush(stdout) == 0 ? 0 : 1;
}


/* ---- the fixture ---- */

/* Its header: what must be the same where it is read as where it was
 * written for its bytes to mean the same. */
#define GOLDEN_FIXTURE_MAGIC "FGFX"
#define GOLDEN_FIXTURE_VERSION 1u
#define GOLDEN_FIXTURE_ORDER 0x01020304u

typedef struct GoldenFixtureHead {
    char magic[4];
    uint32_t version, order, rig_bytes, attack_bytes, attacks, bots;
    float one_and_a_half; /* 1.5f: the float format */
} GoldenFixtureHead;

static void golden_fixture_head(GoldenFixtureHead *h)
{
    memset(h, 0, sizeof *h);
    memcpy(h->magic, GOLDEN_FIXTURE_MAGIC, 4);
    h->version = GOLDEN_FIXTURE_VERSION;
    h->order = GOLDEN_FIXTURE_ORDER;
    h->rig_bytes = (uint32_t)sizeof(Rig);
    h->attack_bytes = (uint32_t)sizeof(Attack);
    h->attacks = GOLDEN_ATTACKS;
    h->bots = GOLDEN_BOTS;
    h->one_and_a_half = 1.5f;
}

int golden_fixture_write(const Golden *g, const char *const text[GOLDEN_BOTS],
                         const size_t len[GOLDEN_BOTS], const char *path, Err *e)
{
    GoldenFixtureHead h;
    golden_fixture_head(&h);
    FILE *f = fopen(path, "wb");
    if (!f)
        return err_set(e, ERR_IO, "cannot create %s", path);
    int ok = fwrite(&h, sizeof h, 1, f) == 1 && fwrite(&g->rig, sizeof g->rig, 1, f) == 1 &&
             fwrite(g->attack, sizeof g->attack, 1, f) == 1 &&
             fwrite(&g->data_digest, sizeof g->data_digest, 1, f) == 1;
    for (int i = 0; ok && i < GOLDEN_BOTS; i++) {
        uint32_t n = (uint32_t)len[i];
        ok = len[i] <= SCRIPT_MAX_TEXT && fwrite(&n, sizeof n, 1, f) == 1 &&
             fwrite(text[i], 1, len[i], f) == len[i];
    }
    ok = fclose(f) == 0 && ok;
    return ok ? ERR_OK : err_set(e, ERR_IO, "cannot write %s", path);
}

/* The next n bytes of the fixture into out; ERR_INVALID when it is cut short. */
static int golden_take(const char **at, const char *end, void *out, size_t n)
{
    if ((size_t)(end - *at) < n)
        return ERR_INVALID;
    memcpy(out, *at, n);
    *at += n;
    return 0;
}

int golden_fixture_read(Golden *g, const char *path, Err *e)
{
    memset(g, 0, sizeof *g);
    char *bytes;
    size_t len;
    int rc = file_read(path,
                       sizeof(GoldenFixtureHead) + sizeof(Rig) + sizeof g->attack +
                           sizeof(uint64_t) + GOLDEN_BOTS * (sizeof(uint32_t) + SCRIPT_MAX_TEXT),
                       &bytes, &len, e);
    if (rc)
        return rc;
    const char *at = bytes, *end = bytes + len;
    GoldenFixtureHead want, got;
    golden_fixture_head(&want);
    if (golden_take(&at, end, &got, sizeof got) || memcmp(got.magic, want.magic, 4) != 0)
        rc = err_set(e, ERR_INVALID, "%s: not a golden fixture (fight-anim golden --fixture)", path);
    else if (got.version != want.version)
        rc = err_set(e, ERR_VERSION, "%s: fixture version %u, this build reads %u", path,
                     got.version, want.version);
    else if (got.order != want.order || memcmp(&got.one_and_a_half, &want.one_and_a_half,
                                               sizeof want.one_and_a_half) != 0)
        rc = err_set(e, ERR_VERSION,
                     "%s: written on a machine of another byte order or float format", path);
    else if (got.rig_bytes != want.rig_bytes || got.attack_bytes != want.attack_bytes ||
             got.attacks != want.attacks || got.bots != want.bots)
        rc = err_set(e, ERR_VERSION,
                     "%s: written for a Rig of %u bytes and an Attack of %u (%u attacks, %u "
                     "bots); this build's are %u and %u (%u, %u): another layout or version",
                     path, got.rig_bytes, got.attack_bytes, got.attacks, got.bots,
                     want.rig_bytes, want.attack_bytes, want.attacks, want.bots);
    else if (golden_take(&at, end, &g->rig, sizeof g->rig) ||
             golden_take(&at, end, g->attack, sizeof g->attack) ||
             golden_take(&at, end, &g->data_digest, sizeof g->data_digest))
        rc = err_set(e, ERR_INVALID, "%s: cut short in the rig and attacks", path);
    for (int i = 0; !rc && i < GOLDEN_BOTS; i++) {
        uint32_t n;
        char where[1100];
        snprintf(where, sizeof where, "%s: %s.bot", path, golden_bot_names[i]);
        if (golden_take(&at, end, &n, sizeof n) || n > SCRIPT_MAX_TEXT ||
            (size_t)(end - at) < n)
            rc = err_set(e, ERR_INVALID, "%s: cut short in the bot scripts", path);
        else if (!(rc = script_compile(at, n, where, &g->bot[i], e)))
            at += n;
    }
    if (!rc && at != end)
        rc = err_set(e, ERR_INVALID, "%s: %zu bytes past the last bot script", path,
                     (size_t)(end - at));
    mem_free(bytes);
    return rc;
}
