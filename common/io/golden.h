/* golden: the golden hashes that pin the simulation's bits, and the fixture
 * that carries their inputs to a build without the JSON reader.
 *
 * A golden file lists seeded bot matches (data/bots/ scripts, stock attacks
 * in the loadouts, options) and the hash of each one's last state, with the
 * simulation version, the rig's digest and a digest of the stock data they
 * were made with:
 *
 *   format fight-golden/1
 *   sim_version 2
 *   rig_digest 0123456789abcdef
 *   data_digest 0123456789abcdef
 *   seed=1 bots=aggressive,counter loadouts=1234,52 rounds=2 round_ticks=600 ticks=1211 hash=...
 *
 * Loadouts are stock attacks by number: 1 overhead_cleave, 2 horizontal_slash,
 * 3 thrust, 4 rising_cut, 5 mocap_jab (data/attacks/), slot 1 first.
 * fight-anim golden checks and writes them (client/anim/anim_golden.c).
 *
 * The fixture is what the matches are made of, as this build holds it: the
 * rig and the five attacks as the JSON reader left them (their bytes: a
 * fixture is read only where int, float and the structs' layout are the
 * same, which its header checks), the stock data's digest, and the five bot
 * scripts' text, which the reader compiles itself. With it sim-golden
 * (tests/cross/) checks a golden file in a build of fight_sim alone, for
 * another CPU: every step of every match, from match_setup on, is computed
 * there. Nothing here needs more than fight_sim, file and mem (libc alone).
 */
#ifndef FIGHT_GOLDEN_H
#define FIGHT_GOLDEN_H

#include "sim/attack_stats.h"
#include "base/err.h"
#include "sim/match.h"
#include "sim/replay.h"
#include "sim/rig.h"
#include "sim/script.h"

#include <stddef.h>
#include <stdint.h>

#define GOLDEN_FORMAT "fight-golden/1"
#define GOLDEN_BOTS 5
#define GOLDEN_ATTACKS 5
#define GOLDEN_LINE_MAX 512
#define GOLDEN_FILE_MAX (16u << 20)

extern const char *const golden_bot_names[GOLDEN_BOTS];
extern const char *const golden_attack_files[GOLDEN_ATTACKS];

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

/* Plays one match (recorded into replay when not NULL): 0, or an error (a
 * description whose loadouts do not set up, no memory) in e. */
int golden_play(const Golden *g, GoldenMatch *m, Replay *replay, Err *e);
/* The i-th match of a written file (from 1): every pair of bots in turn, the
 * loadouts, rounds and time limits drawn from the seed. */
void golden_describe(int i, GoldenMatch *m);
/* The match's line, newline included; snprintf's count. */
int golden_format_line(const GoldenMatch *m, char *out, size_t size);
/* bots=A,B and loadouts=DIGITS,DIGITS of a match; -1 with a message. */
int golden_parse_bots(const char *bots, GoldenMatch *m, const char *where);
int golden_parse_loadouts(const char *loads, GoldenMatch *m, const char *where);

/* Checks the golden file at path against g, playing every match; who starts
 * the summary line ("fight-anim golden: 125 matches agree ..."). 0 when every
 * match agrees, 1 otherwise, naming each line that does not. */
int golden_check(const Golden *g, const char *path, const char *who);

/* Writes g's fixture to path, text[i] (len[i] bytes) the source of bot i. */
int golden_fixture_write(const Golden *g, const char *const text[GOLDEN_BOTS],
                         const size_t len[GOLDEN_BOTS], const char *path, Err *e);
/* Reads a fixture into g, compiling its bots; ERR_FORMAT naming the file and
 * what is wrong (not a fixture, another layout, cut short). */
int golden_fixture_read(Golden *g, const char *path, Err *e);

#endif
