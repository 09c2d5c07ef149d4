/* test_util: see test_util.h. */
#include "test_util.h"

#include "base/mem.h"
#include "sim/replay.h"
#include "io/script_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

void test_rng_seed(TestRng *r, uint64_t seed)
{
    r->s = seed ? seed : 0x9E3779B97F4A7C15ull;
}

uint64_t test_rng_next(TestRng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 0x2545F4914F6CDD1Dull;
}

float test_rng_float(TestRng *r, float lo, float hi)
{
    double u = (double)(test_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
    return (float)(lo + (hi - lo) * u);
}

Quat test_rng_quat(TestRng *r)
{
    /* Shoemake's uniform random rotation. */
    double u1 = test_rng_float(r, 0.0f, 1.0f), u2 = test_rng_float(r, 0.0f, 1.0f),
           u3 = test_rng_float(r, 0.0f, 1.0f);
    double a = sqrt(1.0 - u1), b = sqrt(u1), tau = 2.0 * 3.14159265358979323846;
    return quat_normalize(quat_make((float)(a * sin(tau * u2)), (float)(a * cos(tau * u2)),
                                    (float)(b * sin(tau * u3)), (float)(b * cos(tau * u3))));
}

char *test_file_text(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = mem_alloc((size_t)n + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    text[n] = '\0';
    if (len)
        *len = (size_t)n;
    return text;
}

void test_stock_loadout(const Rig *rig, Loadout *lo, int rotate)
{
    static const char *const files[4] = {"overhead_cleave.json", "horizontal_slash.json",
                                         "thrust.json", "rising_cut.json"};
    memset(lo, 0, sizeof *lo);
    lo->count = 4;
    for (int i = 0; i < 4; i++)
        test_load_stock(rig, files[(i + rotate) % 4], &lo->attack[i]);
}

ArmPose test_rng_pose(TestRng *r, const Rig *rig)
{
    ArmPose p;
    /* One draw a statement: argument order is the compiler's. */
    for (int b = 0; b < ARM_BONES; b++) {
        const RigBone *rb = &rig->bone[b];
        float x = test_rng_float(r, rb->min_deg[0], rb->max_deg[0]);
        float y = test_rng_float(r, rb->min_deg[1], rb->max_deg[1]);
        float z = test_rng_float(r, rb->min_deg[2], rb->max_deg[2]);
        p.deg[b] = vec3_make(x, y, z);
    }
    return p;
}

float test_quat_diff(Quat a, Quat b)
{
    if (quat_dot(a, b) < 0.0f)
        b = quat_neg(b);
    float d = fabsf(a.x - b.x);
    d = fmaxf(d, fabsf(a.y - b.y));
    d = fmaxf(d, fabsf(a.z - b.z));
    return fmaxf(d, fabsf(a.w - b.w));
}

void test_load_rig(Rig *rig)
{
    Err e;
    if (rig_load_builtin(rig, &e))
        fail_msg("built-in rig: %s", e.msg);
}

void test_load_stock(const Rig *rig, const char *file, Attack *out)
{
    char path[512];
    snprintf(path, sizeof path, "%s/attacks/%s", FIGHT_DATA_DIR, file);
    Err e;
    if (attack_load_file(rig, path, out, &e))
        fail_msg("%s", e.msg);
}

void test_load_bot(const char *name, ScriptProgram *out)
{
    char path[512];
    snprintf(path, sizeof path, "%s/bots/%s.bot", FIGHT_DATA_DIR, name);
    Err e;
    if (script_load_file(path, out, &e))
        fail_msg("%s", e.msg);
}

uint32_t test_replay_hashes(const char *path, uint64_t *hash)
{
    size_t len;
    char *text = test_file_text(path, &len);
    static Replay r; /* large; tests run one at a time */
    static MatchSetup s;
    Rig rig;
    Err e;
    test_load_rig(&rig);
    if (replay_decode((const uint8_t *)text, len, &r, &e) || replay_setup(&r, &rig, &s, &e))
        fail_msg("%s: %s", path, e.msg);
    mem_free(text);
    MatchState st;
    match_start(&s, &st);
    hash[0] = match_hash(&st);
    for (uint32_t k = 0; k < r.ticks; k++) {
        match_step(&s, &st, r.input[k], NULL);
        hash[k + 1] = match_hash(&st);
    }
    return r.ticks;
}

const char *test_tmp_path(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%ld-%s", FIGHT_TEST_TMP, (long)getpid(), name);
    return buf;
}

void test_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        fail_msg("cannot write %s", path);
    fputs(text, f);
    fclose(f);
}

unsigned test_file_mode(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0)
        fail_msg("%s does not exist", path);
    return (unsigned)(st.st_mode & 0777);
}

int test_file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

long test_count_lines(const char *path, const char *needle)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    static char line[1 << 16];
    long n = 0;
    while (fgets(line, sizeof line, f))
        if (!needle || strstr(line, needle))
            n++;
    fclose(f);
    return n;
}

static void test_slurp(const char *path, char *out, size_t size)
{
    if (!out)
        return;
    out[0] = '\0';
    FILE *f = fopen(path, "rb");
    if (!f)
        return;
    size_t n = fread(out, 1, size - 1, f);
    out[n] = '\0';
    fclose(f);
}

int test_run(const char *cmd, const char *stdin_text, char *out, size_t out_size, char *err,
             size_t err_size)
{
    char in_path[512], out_path[512], err_path[512], full[4096];
    static int serial;
    char tag[32];
    snprintf(tag, sizeof tag, "run%d", serial++);
    test_tmp_path(in_path, sizeof in_path, tag);
    strncat(in_path, ".in", sizeof in_path - strlen(in_path) - 1);
    test_tmp_path(out_path, sizeof out_path, tag);
    strncat(out_path, ".out", sizeof out_path - strlen(out_path) - 1);
    test_tmp_path(err_path, sizeof err_path, tag);
    strncat(err_path, ".err", sizeof err_path - strlen(err_path) - 1);
    test_write_file(in_path, stdin_text ? stdin_text : "");
    snprintf(full, sizeof full, "%s <'%s' >'%s' 2>'%s'", cmd, in_path, out_path, err_path);
    int status = system(full);
    test_slurp(out_path, out, out_size);
    test_slurp(err_path, err, err_size);
    remove(in_path);
    remove(out_path);
    remove(err_path);
    if (status == -1 || !WIFEXITED(status))
        return -1;
    return WEXITSTATUS(status);
}

/* Whether every space-separated word of `flags` is on the "flags" line of
 * /proc/cpuinfo: -1 when there is none (not Linux on x86). */
static int test_cpuinfo_has(const char *flags)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return -1;
    static char line[8192];
    int found = -1;
    while (found < 0 && fgets(line, sizeof line, f))
        if (strncmp(line, "flags", 5) == 0)
            found = 1;
    fclose(f);
    if (found < 0)
        return -1;
    char want[128];
    snprintf(want, sizeof want, "%s", flags);
    for (char *w = strtok(want, " "); w; w = strtok(NULL, " ")) {
        char word[64];
        snprintf(word, sizeof word, " %s", w);
        size_t n = strlen(word);
        const char *p = line;
        int seen = 0;
        while (!seen && (p = strstr(p, word)) != NULL) {
            seen = p[n] == ' ' || p[n] == '\n' || p[n] == '\0';
            p += n;
        }
        if (!seen)
            return 0;
    }
    return 1;
}

int test_skin_paths(const char *test, SkinPath *paths)
{
    /* What the kernel must list for a path to be expected (x86 only). */
    static const char *const needs[SKIN_PATH_COUNT] = {
        [SKIN_PATH_AVX2] = "avx2 fma",
        [SKIN_PATH_AVX512] = "avx512f avx512dq avx512vl avx512bw fma",
    };
    static const char *const names[SKIN_PATH_COUNT] = {[SKIN_PATH_BASELINE] = "baseline",
                                                       [SKIN_PATH_AVX2] = "avx2",
                                                       [SKIN_PATH_AVX512] = "avx512"};
    char ran[128] = "", skipped[256] = "";
    int count = 0;
    for (int path = SKIN_PATH_BASELINE; path < SKIN_PATH_COUNT; path++) {
        if (path == SKIN_PATH_REF)
            continue;
        const SkinKernels *k = skin_kernels((SkinPath)path);
        if (k) {
            paths[count++] = (SkinPath)path;
            snprintf(ran + strlen(ran), sizeof ran - strlen(ran), " %s", k->name);
            continue;
        }
        int listed = needs[path] ? test_cpuinfo_has(needs[path]) : -1;
        if (listed == 1)
            fail_msg("%s: /proc/cpuinfo lists %s, yet skin_kernels refuses the %s path", test,
                     needs[path], names[path]);
        snprintf(skipped + strlen(skipped), sizeof skipped - strlen(skipped),
                 " %s (this CPU or OS lacks %s)", names[path], needs[path] ? needs[path] : "it");
    }
    print_message("%s: paths tested:%s; skipped:%s\n", test, ran, skipped[0] ? skipped : " none");
    return count;
}

int test_help_commands(const char *help, char names[][TEST_COMMAND_NAME], int max)
{
    const char *p = strstr(help, "\ncommands:\n");
    if (!p)
        return 0;
    p += strlen("\ncommands:\n");
    int n = 0;
    /* "  NAME  SUMMARY" lines, until the first that is not one. */
    while (n < max && p[0] == ' ' && p[1] == ' ' && p[2] != ' ') {
        size_t len = strcspn(p + 2, " \n");
        if (len == 0 || len >= TEST_COMMAND_NAME)
            break;
        memcpy(names[n], p + 2, len);
        names[n][len] = '\0';
        n++;
        const char *nl = strchr(p, '\n');
        if (!nl)
            break;
        p = nl + 1;
    }
    return n;
}
