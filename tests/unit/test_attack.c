/* test_attack: the attack file format (every rule, with file:line and key path
 * in each message), round trips, and the derived stats: pinned for the stock
 * attacks, recomputed independently (cglm quaternions) for the timing rules,
 * and checked against the design's claims about swings. */
#include "test_util.h"

#include "io/attack.h"
#include "base/mem.h"
#include "sim/rules.h"
#include "sim/swing.h"

#include <cglm/cglm.h>

static const char *const GOOD = "{\n"
                                "  \"format\": \"fight-attack/1\",\n"
                                "  \"name\": \"Test Swing\",\n"
                                "  \"interp\": \"slerp\",\n"
                                "  \"start\": { \"upper_arm\": [90, -40, 0], \"lower_arm\": [20, "
                                "0, 0], \"hand\": [-60, 0, 0] },\n"
                                "  \"end\":   { \"upper_arm\": [90, 40, 0], \"lower_arm\": [20, 0, "
                                "0], \"hand\": [-60, 0, 0] }\n"
                                "}\n";

static int parse_text(const char *text, Attack *a, Err *e)
{
    Rig rig;
    test_load_rig(&rig);
    return attack_parse(&rig, text, strlen(text), "attack.json", a, e);
}

/* GOOD with the first occurrence of from replaced by to, parsed. */
static void expect_error(const char *from, const char *to, int code, const char *message)
{
    const char *at = strstr(GOOD, from);
    assert_non_null(at);
    char text[2048];
    size_t head = (size_t)(at - GOOD);
    snprintf(text, sizeof text, "%.*s%s%s", (int)head, GOOD, to, at + strlen(from));
    Attack a;
    Err e;
    int rc = parse_text(text, &a, &e);
    if (rc != code || strcmp(e.msg, message) != 0)
        fail_msg("%s -> %s\n  got      %d \"%s\"\n  expected %d \"%s\"", from, to, rc, e.msg, code,
                 message);
}

static void test_parse_good(void **state)
{
    (void)state;
    Attack a;
    Err e;
    assert_int_equal(parse_text(GOOD, &a, &e), 0);
    assert_string_equal(a.name, "Test Swing");
    assert_int_equal(a.interp, INTERP_SLERP);
    assert_float_near(a.start.deg[ARM_UPPER].y, -40.0f, 0);
    assert_float_near(a.end.deg[ARM_HAND].x, -60.0f, 0);
}

static void test_parse_errors(void **state)
{
    (void)state;
    expect_error("fight-attack/1", "fight-attack/2", ERR_VERSION,
                 "attack.json:2: format: \"fight-attack/2\" is not \"fight-attack/1\"");
    expect_error("\"hand\": [-60, 0, 0] }\n}", "\"hand\": [410, 0, 0] }\n}", ERR_RANGE,
                 "attack.json:6: end.hand.x = 410 is outside [-90, 90]");
    expect_error("\"lower_arm\": [20, 0, 0]", "\"lower_arm\": [-5, 0, 0]", ERR_RANGE,
                 "attack.json:5: start.lower_arm.x = -5 is outside [0, 150]");
    expect_error("[90, 40, 0]", "[90, 40]", ERR_INVALID,
                 "attack.json:6: end.upper_arm: expected 3 numbers [x, y, z], found 2");
    expect_error("[90, 40, 0]", "[90, \"40\", 0]", ERR_INVALID,
                 "attack.json:6: end.upper_arm[1]: expected a number, found a string");
    expect_error("[90, 40, 0]", "[90, 1e999, 0]", ERR_RANGE,
                 "attack.json:6: end.upper_arm[1]: number is not finite in single precision");
    expect_error("[90, 40, 0]", "{\"x\": 90}", ERR_INVALID,
                 "attack.json:6: end.upper_arm: expected an array [x, y, z], found an object");
    expect_error("\"interp\": \"slerp\"", "\"interp\": \"lerp\"", ERR_INVALID,
                 "attack.json:4: interp: \"lerp\" is not \"slerp\" or \"nlerp\"");
    expect_error("\"interp\": \"slerp\",\n", "", ERR_INVALID,
                 "attack.json:1: (top level): missing key \"interp\"");
    expect_error("\"interp\"", "\"speed\": 3, \"interp\"", ERR_INVALID,
                 "attack.json:4: speed: unknown key (expected one of: format, name, interp, "
                 "start, end)");
    expect_error("\"interp\"", "\"name\": \"Again\", \"interp\"", ERR_INVALID,
                 "attack.json:4: name: key appears twice");
    expect_error("\"hand\": [-60, 0, 0] }\n}", "\"hand\": [-60, 0, 0], \"foot\": [0, 0, 0] }\n}",
                 ERR_INVALID,
                 "attack.json:6: end.foot: unknown key (expected one of: upper_arm, lower_arm, "
                 "hand)");
    expect_error("\"lower_arm\": [20, 0, 0], ", "", ERR_INVALID,
                 "attack.json:5: start: missing key \"lower_arm\"");
    expect_error("\"Test Swing\"", "\"\"", ERR_INVALID,
                 "attack.json:3: name: attack name is empty");
    expect_error("\"Test Swing\"", "\" Test\"", ERR_INVALID,
                 "attack.json:3: name: attack name starts or ends with a space");
    expect_error("\"Test Swing\"", "\"A\\u0001B\"", ERR_INVALID,
                 "attack.json:3: name: attack name has a control character at byte 1");
    /* cJSON decodes \u0000 into a zero that ended the name: "a" was saved. */
    expect_error("\"Test Swing\"", "\"a\\u0000b\"", ERR_INVALID,
                 "attack.json:3: name: contains U+0000 (a NUL character, \\u0000), which no "
                 "string here can hold");
    expect_error("\"slerp\"", "\"slerp\\u0000x\"", ERR_INVALID,
                 "attack.json:4: interp: contains U+0000 (a NUL character, \\u0000), which no "
                 "string here can hold");
    expect_error("\"hand\": [-60, 0, 0] }\n}", "\"hand\\u0000\": [-60, 0, 0] }\n}", ERR_INVALID,
                 "attack.json:6: end: a key contains U+0000 (a NUL character, \\u0000), which "
                 "no string here can hold");
    expect_error("\"Test Swing\"", "\"123456789012345678901234567890123\"", ERR_LIMIT,
                 "attack.json:3: name: 33 bytes is longer than the limit of 32");
    expect_error("\"Test Swing\"", "42", ERR_INVALID,
                 "attack.json:3: name: expected a string, found a number");
    expect_error("\"start\": {", "\"start\": [", ERR_INVALID,
                 "attack.json:5:25: JSON syntax error near ': [90, -40, '");
    expect_error("}\n", "}\n}", ERR_INVALID,
                 "attack.json:7:2: unexpected text after the JSON value");
    expect_error("  \"end\"", "\t\x01\"end\"", ERR_INVALID,
                 "attack.json:6:2: control character 0x01 is not allowed");
    Attack a;
    Err e;
    /* An escaped backslash before "u0000" is text, not an escape. */
    char text[2048];
    const char *name = strstr(GOOD, "Test Swing");
    snprintf(text, sizeof text, "%.*sa\\\\u0000b%s", (int)(name - GOOD), GOOD, name + 10);
    assert_int_equal(parse_text(text, &a, &e), 0);
    assert_string_equal(a.name, "a\\u0000b");
    assert_int_equal(parse_text("", &a, &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack.json:1:1: JSON ends early (missing a value, '}' or ']')");
    assert_int_equal(parse_text("[1, 2]", &a, &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack.json:1: (top level): expected an object, found an array");
    Rig rig;
    test_load_rig(&rig);
    assert_int_equal(attack_load_file(&rig, "/nonexistent.json", &a, &e), ERR_IO);
    assert_string_equal(e.msg, "/nonexistent.json: cannot open: No such file or directory");
    /* A document over the size limit is refused before it is parsed. */
    size_t big = JSON_MAX_TEXT + 10;
    char *huge = malloc(big);
    memset(huge, ' ', big);
    assert_int_equal(attack_parse(&rig, huge, big, "big.json", &a, &e), ERR_LIMIT);
    free(huge);
}

static void test_check_in_memory(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    Err e;
    assert_int_equal(parse_text(GOOD, &a, &e), 0);
    assert_int_equal(attack_check(&rig, &a, &e), 0);
    Attack bad = a;
    bad.start.deg[ARM_HAND].z = NAN;
    assert_int_equal(attack_check(&rig, &bad, &e), ERR_RANGE);
    assert_string_equal(e.msg, "start.hand.z is not a finite number");
    bad = a;
    bad.interp = (Interp)7;
    assert_int_equal(attack_check(&rig, &bad, &e), ERR_INVALID);
    bad = a;
    memcpy(bad.name, "\xC3\x28", 3); /* invalid UTF-8 */
    assert_int_equal(attack_check(&rig, &bad, &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack name is not valid UTF-8 at byte 0");
}

static void test_round_trip(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    TestRng r;
    test_rng_seed(&r, 51);
    for (int i = 0; i < 500; i++) {
        Attack a;
        memset(&a, 0, sizeof a);
        snprintf(a.name, sizeof a.name, "R\xC3\xA9sum\xC3\xA9 %d \"q\" \\", i);
        a.interp = (i & 1) ? INTERP_NLERP : INTERP_SLERP;
        for (int k = 0; k < ARM_BONES; k++) {
            const RigBone *rb = &rig.bone[k];
            a.start.deg[k] = vec3_make(test_rng_float(&r, rb->min_deg[0], rb->max_deg[0]),
                                       test_rng_float(&r, rb->min_deg[1], rb->max_deg[1]),
                                       test_rng_float(&r, rb->min_deg[2], rb->max_deg[2]));
            /* + 0.0f: files have one spelling of zero, so -0 reads back as 0. */
            a.end.deg[k] =
                vec3_make(roundf(test_rng_float(&r, rb->min_deg[0], rb->max_deg[0])) + 0.0f,
                          test_rng_float(&r, rb->min_deg[1], rb->max_deg[1]), rb->max_deg[2]);
        }
        char *text = attack_to_json(&a);
        assert_non_null(text);
        Attack back;
        Err e;
        if (attack_parse(&rig, text, strlen(text), "round trip", &back, &e))
            fail_msg("%s\n%s", e.msg, text);
        assert_memory_equal(&a, &back, sizeof a);
        mem_free(text);
    }
    /* Numbers come out in their shortest exact form. */
    Attack a;
    Err e;
    assert_int_equal(parse_text(GOOD, &a, &e), 0);
    a.start.deg[ARM_UPPER].x = 0.3f;
    char *text = attack_to_json(&a);
    assert_non_null(strstr(text, "[0.3, -40, 0]"));
    mem_free(text);
}

/* cglm's own Euler -> quaternion (three axis rotations). */
static void cglm_quat_of(Vec3 e, versor q)
{
    versor qx, qy, qz, t;
    glm_quat(qx, glm_rad(e.x), 1, 0, 0);
    glm_quat(qy, glm_rad(e.y), 0, 1, 0);
    glm_quat(qz, glm_rad(e.z), 0, 0, 1);
    glm_quat_mul(qz, qy, t);
    glm_quat_mul(t, qx, q);
}

/* The timing rule worked out again in double precision from cglm's
 * quaternions: every joint's travel (times nlerp's peak factor) over its top
 * speed and its acceleration limits s; a strike accelerates then cruises, a
 * move also brakes; the natural time rounded up to whole ticks, held within
 * [lo, hi]. */
static int independent_ticks(const Rig *rig, const ArmPose *a, const ArmPose *b, Interp mode,
                             int strike, int lo, int hi)
{
    double vmax = 1e30, amax = 1e30;
    for (int k = 0; k < ARM_BONES; k++) {
        versor qa, qb;
        cglm_quat_of(a->deg[k], qa);
        cglm_quat_of(b->deg[k], qb);
        double d = fabs((double)glm_quat_dot(qa, qb));
        d = d > 1.0 ? 1.0 : d;
        double psi = acos(d), travel = 2.0 * psi * 180.0 / 3.14159265358979;
        if (mode == INTERP_NLERP && psi > 1e-3)
            travel *= fmax(1.0, 2.0 * tan(psi / 2.0) / psi);
        if (travel > 1e-9) {
            vmax = fmin(vmax, rig->bone[k].top_speed_dps / travel);
            amax = fmin(amax, rig->bone[k].accel_dps2 / travel);
        }
    }
    if (vmax > 1e29)
        return lo;
    double t1 = vmax / amax, T;
    if (strike)
        T = 0.5 * vmax * t1 >= 1.0 ? sqrt(2.0 / amax) : t1 + (1.0 - 0.5 * vmax * t1) / vmax;
    else
        T = vmax * t1 >= 1.0 ? 2.0 * sqrt(1.0 / amax) : 2.0 * t1 + (1.0 - vmax * t1) / vmax;
    int n = (int)ceil(T * RULES_TICK_HZ - 1e-3);
    return n < lo ? lo : (n > hi ? hi : n);
}

typedef struct Pinned {
    const char *file;
    int startup, active, recovery, damage, contact_tick;
    float reach, peak;
    const char *contact;
} Pinned;

/* The stock attacks' stats, pinned: a change here is a change to the game. */
static const Pinned STOCK[] = {
    {"overhead_cleave.json", 24, 15, 17, 36, 13, 1.4165f, 37.884f, "head"},
    {"horizontal_slash.json", 19, 16, 18, 19, 11, 1.4084f, 27.250f, "head"},
    {"thrust.json", 17, 15, 17, 6, 12, 1.4168f, 14.907f, "upper_arm"},
    {"rising_cut.json", 9, 18, 20, 4, 5, 1.3424f, 22.410f, "torso"},
    /* From the CMU boxing take: a punch holds the blade across the fist, so it
     * falls short of the opponent (docs/animation.md, "Motion capture (BVH)"). */
    {"mocap_jab.json", 18, 12, 15, 0, -1, 0.9971f, 6.799f, "none"},
};

static void test_stock_attacks(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    for (size_t i = 0; i < sizeof STOCK / sizeof STOCK[0]; i++) {
        Attack a;
        Err e;
        test_load_stock(&rig, STOCK[i].file, &a);
        assert_int_equal(attack_check(&rig, &a, &e), 0);
        AttackStats s;
        attack_stats(&rig, &a, NULL, &s);
        print_message("%-22s startup %2d active %2d recovery %2d reach %.4f peak %.3f damage %2d "
                      "%s at %d\n",
                      STOCK[i].file, s.startup_ticks, s.active_ticks, s.recovery_ticks,
                      (double)s.reach_m, (double)s.peak_tip_speed_mps, s.damage,
                      rig_hurt_name(s.contact_zone), s.contact_tick);
        assert_int_equal(s.startup_ticks, STOCK[i].startup);
        assert_int_equal(s.active_ticks, STOCK[i].active);
        assert_int_equal(s.recovery_ticks, STOCK[i].recovery);
        assert_int_equal(s.damage, STOCK[i].damage);
        assert_int_equal(s.contact_tick, STOCK[i].contact_tick);
        assert_float_near(s.reach_m, STOCK[i].reach, 1e-3);
        assert_float_near(s.peak_tip_speed_mps, STOCK[i].peak, 1e-2);
        assert_string_equal(rig_hurt_name(s.contact_zone), STOCK[i].contact);
        /* The timing rules, worked out again with cglm's quaternions. */
        assert_int_equal(s.active_ticks,
                         independent_ticks(&rig, &a.start, &a.end, a.interp, 1,
                                           RULES_ACTIVE_MIN_TICKS, RULES_ACTIVE_MAX_TICKS));
        assert_int_equal(s.startup_ticks,
                         independent_ticks(&rig, &rig.rest, &a.start, INTERP_SLERP, 0,
                                           RULES_STARTUP_MIN_TICKS, RULES_STARTUP_MAX_TICKS));
        assert_int_equal(s.recovery_ticks,
                         RULES_RECOVERY_BASE_TICKS +
                             (int)lroundf((float)s.active_ticks * RULES_RECOVERY_PER_ACTIVE));
        /* A hit's energy: the contact point is never faster than the tip. */
        if (s.contact_zone >= 0) {
            assert_true(s.contact_tick >= 0 && s.contact_tick < s.active_ticks);
            assert_true(s.damage <= (int)lroundf(s.contact_speed_mps * s.contact_speed_mps *
                                                 RULES_DAMAGE_PER_MPS2) +
                                        1);
        }
    }
}

/* Reach from a much finer sampling of the same path, and the peak speed from
 * the samples the match sweeps (swing_sample). */
static void test_reach_and_speed_by_fine_sampling(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Attack a;
    test_load_stock(&rig, "overhead_cleave.json", &a);
    AttackStats s;
    attack_stats(&rig, &a, NULL, &s);
    ArmRot r0, r1;
    pose_to_rot(&a.start, &r0);
    pose_to_rot(&a.end, &r1);
    const int n = 20000;
    float reach = 0.0f;
    for (int k = 0; k <= n; k++) {
        Vec3 base, tip;
        swing_blade_at(&rig, NULL, &r0, &r1, a.interp, (float)k / (float)n, &base, &tip);
        reach = fmaxf(reach, vec3_distance(tip, rig.shoulder));
    }
    /* Coarser sampling can only see less of the curve, by a little. */
    assert_true(s.reach_m <= reach + 1e-5f && s.reach_m > reach - 2e-3f);
    SwingProfile p;
    swing_profile(&rig, &r0, &r1, a.interp, SWING_STRIKE, RULES_ACTIVE_MIN_TICKS,
                  RULES_ACTIVE_MAX_TICKS, &p);
    SwingSample smp[SWING_MAX_SAMPLES];
    int count = swing_sample(&rig, &r0, &r1, a.interp, &p, smp, SWING_MAX_SAMPLES);
    float peak = 0.0f;
    for (int k = 0; k < count; k++)
        peak = fmaxf(peak, smp[k].tip_speed_mps);
    assert_float_near(s.peak_tip_speed_mps, peak, 0);
    /* A strike is fastest at its end. */
    assert_float_near(smp[count - 1].tip_speed_mps, peak, 0.05 * peak);
}

static void pose_set(ArmPose *p, float ux, float uy, float uz, float lx, float hx)
{
    memset(p, 0, sizeof *p);
    p->deg[ARM_UPPER] = vec3_make(ux, uy, uz);
    p->deg[ARM_LOWER] = vec3_make(lx, 0, 0);
    p->deg[ARM_HAND] = vec3_make(hx, 0, 0);
}

static void test_design_claims(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    AttackStats big, flick, miss, slerp_s, nlerp_s;
    Attack a;
    memset(&a, 0, sizeof a);
    strcpy(a.name, "Big");
    /* A big extended swing: fast at the tip, slow to come out. */
    pose_set(&a.start, 170, 0, 0, 90, 0);
    pose_set(&a.end, 40, 5, 0, 0, -60);
    attack_stats(&rig, &a, NULL, &big);
    /* A short wrist flick from near the rest pose: quick, weak. */
    pose_set(&a.start, 60, 8, 0, 10, -30);
    pose_set(&a.end, 60, 8, 0, 10, -80);
    attack_stats(&rig, &a, NULL, &flick);
    assert_true(big.startup_ticks > flick.startup_ticks);
    assert_true(big.active_ticks > flick.active_ticks);
    assert_true(big.peak_tip_speed_mps > 2.0f * flick.peak_tip_speed_mps);
    assert_true(big.damage > 2 * flick.damage);
    /* A swing that never reaches the opponent does nothing. */
    pose_set(&a.start, -60, 0, 0, 0, 0);
    pose_set(&a.end, -60, 0, 90, 0, 0);
    attack_stats(&rig, &a, NULL, &miss);
    assert_int_equal(miss.damage, 0);
    assert_int_equal(miss.contact_zone, -1);
    assert_int_equal(miss.contact_tick, -1);
    assert_float_near(miss.contact_speed_mps, 0.0, 0);
    /* NLERP turns faster in the middle of a swing than SLERP; its fastest
     * moment is held to the joints' top speed, so the same swing takes at
     * least as long, and its tip never outruns SLERP's by much. */
    pose_set(&a.start, 10, 0, 0, 0, -60);
    pose_set(&a.end, 170, 0, 0, 0, -60);
    a.interp = INTERP_SLERP;
    attack_stats(&rig, &a, NULL, &slerp_s);
    a.interp = INTERP_NLERP;
    attack_stats(&rig, &a, NULL, &nlerp_s);
    assert_true(nlerp_s.active_ticks > slerp_s.active_ticks);
    assert_true(nlerp_s.peak_tip_speed_mps < slerp_s.peak_tip_speed_mps * 1.05f);
    /* In a chain the startup is measured from the previous end pose: from the
     * cleave's end straight into its own start is a long way back up, and
     * from its start no way at all. */
    Attack cleave;
    test_load_stock(&rig, "overhead_cleave.json", &cleave);
    AttackStats fresh, chained, same;
    attack_stats(&rig, &cleave, NULL, &fresh);
    attack_stats(&rig, &cleave, &cleave.end, &chained);
    attack_stats(&rig, &cleave, &cleave.start, &same);
    assert_int_equal(chained.startup_ticks,
                     independent_ticks(&rig, &cleave.end, &cleave.start, INTERP_SLERP, 0,
                                       RULES_STARTUP_MIN_TICKS, RULES_STARTUP_MAX_TICKS));
    assert_int_equal(same.startup_ticks, RULES_STARTUP_MIN_TICKS);
    assert_int_equal(chained.active_ticks, fresh.active_ticks);
    assert_int_equal(chained.damage, fresh.damage);
    /* An attack that breaks the rules gets no stats at all. */
    Attack bad = cleave;
    bad.end.deg[ARM_HAND].x = 400.0f;
    AttackStats none;
    attack_stats(&rig, &bad, NULL, &none);
    assert_int_equal(none.active_ticks, 0);
    assert_int_equal(none.contact_zone, -1);
    /* The farther the dummy, the later the contact, until it is out of reach. */
    AttackStats near, far, out;
    attack_stats_at(&rig, &cleave, NULL, 1300, &near);
    attack_stats_at(&rig, &cleave, NULL, 1500, &far);
    attack_stats_at(&rig, &cleave, NULL, 2500, &out);
    assert_true(near.contact_zone >= 0 && far.contact_zone >= 0);
    assert_true(far.contact_tick >= near.contact_tick);
    assert_int_equal(out.contact_zone, -1);
    assert_memory_equal(&near, &fresh, sizeof near);
}

static void test_stats_json(void **state)
{
    (void)state;
    AttackStats s = {5, 9, 13, 1.25f, 20.5f, 21, HURT_HEAD, 4, 20.75f};
    char *text = attack_stats_to_json(&s);
    assert_string_equal(text,
                        "{\"startup_ticks\":5,\"active_ticks\":9,\"recovery_ticks\":13,"
                        "\"reach_m\":1.25,\"peak_tip_speed_mps\":20.5,\"damage\":21,"
                        "\"contact\":\"head\",\"contact_tick\":4,\"contact_speed_mps\":20.75}");
    mem_free(text);
    s.contact_zone = -1;
    text = attack_stats_to_json(&s);
    assert_non_null(strstr(text, "\"contact\":null"));
    mem_free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_check_in_memory),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_stock_attacks),
        cmocka_unit_test(test_reach_and_speed_by_fine_sampling),
        cmocka_unit_test(test_design_claims),
        cmocka_unit_test(test_stats_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
