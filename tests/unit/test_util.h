/* test_util: helpers shared by the unit tests: a seeded random source for
 * property tests, quaternion comparisons, temporary files, running programs. */
#ifndef FIGHT_TEST_UTIL_H
#define FIGHT_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "io/attack.h"
#include "sim/quat.h"
#include "io/json.h"
#include "sim/match.h"
#include "sim/rig.h"
#include "sim/script.h"
#include "skin/skin.h"

/* xorshift64*: deterministic, so a failing property case can be replayed. */
typedef struct TestRng {
    uint64_t s;
} TestRng;

void test_rng_seed(TestRng *r, uint64_t seed);
uint64_t test_rng_next(TestRng *r);
/* Uniform in [lo, hi). */
float test_rng_float(TestRng *r, float lo, float hi);
/* A uniformly distributed random unit quaternion. */
Quat test_rng_quat(TestRng *r);

/* The four hand-made stock attacks as a loadout, slot 1 the Overhead Cleave,
 * then the Horizontal Slash, the Thrust, the Rising Cut, turned by rotate
 * places (slot 1 gets the rotate-th). */
void test_stock_loadout(const Rig *rig, Loadout *lo, int rotate);

/* A pose with every angle uniform within the rig's limits. */
ArmPose test_rng_pose(TestRng *r, const Rig *rig);

/* Largest component difference between two rotations, up to the sign of q. */
float test_quat_diff(Quat a, Quat b);

/* Loads the built-in rig or fails the test. */
void test_load_rig(Rig *rig);

/* Loads data/attacks/FILE (a stock attack) or fails the test with its message. */
void test_load_stock(const Rig *rig, const char *file, Attack *out);

/* Compiles the stock bot script data/bots/NAME.bot or fails the test. */
void test_load_bot(const char *name, ScriptProgram *out);

/* Re-simulates the replay file at path: hash[t] gets match_hash after t
 * ticks (room for MATCH_MAX_TICKS + 1); returns its ticks. Fails the test on
 * a bad file. */
uint32_t test_replay_hashes(const char *path, uint64_t *hash);

/* A path under the test's scratch folder (build/tests/tmp), unique per name. */
const char *test_tmp_path(char *buf, size_t size, const char *name);
/* A whole file, zero-terminated (its length in *len unless NULL), mem_alloc'd
 * (mem_free it), or fails the test. */
char *test_file_text(const char *path, size_t *len);
/* Writes text to path or fails the test. */
void test_write_file(const char *path, const char *text);
/* A file's permission bits (fails the test if it does not exist), whether it
 * exists, and how many of its lines contain needle (every line for NULL; 0
 * for a missing file). */
unsigned test_file_mode(const char *path);
int test_file_exists(const char *path);
long test_count_lines(const char *path, const char *needle);

/* Runs a shell command with stdin_text on its standard input (NULL: empty),
 * captures stdout and stderr (each up to out_size - 1 bytes) and returns the
 * exit status (or -1 if it did not exit normally). */
int test_run(const char *cmd, const char *stdin_text, char *out, size_t out_size, char *err,
             size_t err_size);

/* The command names a program's --help lists under "commands:" (one
 * "  NAME  SUMMARY" line each, common/base/cli's cli_print_commands), into
 * names[0 .. max); their count. Tests take their lists of commands from it. */
#define TEST_COMMAND_NAME 32
int test_help_commands(const char *help, char names[][TEST_COMMAND_NAME], int max);

/* The fast skinning paths to test here (every SkinPath but AUTO and REF that
 * this build and CPU run) into paths[SKIN_PATH_COUNT], and their count. Says
 * on stdout which run and which are skipped because the CPU (or the OS) lacks
 * them, headed by `test`. Fails the test if /proc/cpuinfo, the kernel's own
 * list, shows everything a path needs but skin_kernels refuses it, so that a
 * broken check cannot skip a path in silence. */
int test_skin_paths(const char *test, SkinPath *paths);

#define assert_float_near(a, b, eps)                                                               \
    do {                                                                                           \
        double test_a_ = (double)(a), test_b_ = (double)(b);                                       \
        if (!(test_a_ - test_b_ <= (eps) && test_b_ - test_a_ <= (eps)))                           \
            fail_msg("%s = %.9g, expected %.9g within %g", #a, test_a_, test_b_, (double)(eps));   \
    } while (0)

#define assert_vec3_near(v, X, Y, Z, eps)                                                          \
    do {                                                                                           \
        Vec3 test_v_ = (v);                                                                        \
        assert_float_near(test_v_.x, X, eps);                                                      \
        assert_float_near(test_v_.y, Y, eps);                                                      \
        assert_float_near(test_v_.z, Z, eps);                                                      \
    } while (0)

#endif
