/* test_util: see test_util.h. */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

void test_rng_seed(TestRng *r, uint64_t seed) { r->s = seed ? seed : 0x9E3779B97F4A7C15ull; }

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
