/* anim_balance: `fight-anim balance`, the speed-versus-damage frontier of legal
 * attacks, and where the stock attacks stand on it.
 *
 * Every attack is played by attack_stats (the fight against a standing
 * dummy). The search is seeded and mixes four ways of choosing an attack, so
 * that it looks hardest where the balance could break: uniformly within the
 * joint limits; starting near the rest pose (the quick attacks); changes to
 * the most damaging attack found so far; and changes to the most damaging of
 * the quick ones. "Quick" is landing within BALANCE_QUICK_TICKS ticks of the
 * button (startup plus the ticks to contact, the hit's own tick included),
 * and the rules promise that no quick attack deals more than half the best
 * damage of any (tests/unit/test_balance_cli.c holds that on this output).
 */
#include "anim/anim.h"

#include "base/mem.h"
#include "io/attack.h"
#include "sim/hash.h"
#include "sim/rules.h"
#include "sim/swing.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define BALANCE_QUICK_TICKS 8
#define BALANCE_MAX_TICKS (RULES_STARTUP_MAX_TICKS + RULES_ACTIVE_MAX_TICKS + 1)
#define BALANCE_STOCK_MAX 16
#define BALANCE_RANGE_STEP_MM 25

typedef struct BalanceRng {
    uint64_t s;
} BalanceRng;

static float balance_uniform(BalanceRng *r, float lo, float hi)
{
    /* xorshift64*, top 24 bits */
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    uint64_t x = r->s * 2685821657736338717ull;
    return lo + (hi - lo) * (float)(x >> 40) * (1.0f / 16777216.0f);
}

/* Ticks from the press to the hit, the hit's tick included; 0 for a miss. */
static int balance_time_to_hit(const AttackStats *s)
{
    return s->contact_zone >= 0 ? s->startup_ticks + s->contact_tick + 1 : 0;
}

typedef struct BalanceBest {
    int damage;
    Attack attack;
} BalanceBest;

typedef struct Balance {
    const Rig *rig;
    BalanceRng rng;
    long samples, landed;
    BalanceBest at[BALANCE_MAX_TICKS + 1]; /* the most damaging attack landing in exactly t */
    BalanceBest best;                      /* over all */
} Balance;

static void balance_record(Balance *b, const Attack *a)
{
    AttackStats s;
    attack_stats(b->rig, a, NULL, &s);
    b->samples++;
    int t = balance_time_to_hit(&s);
    if (t <= 0 || t > BALANCE_MAX_TICKS)
        return;
    b->landed++;
    if (s.damage > b->at[t].damage) {
        b->at[t].damage = s.damage;
        b->at[t].attack = *a;
    }
    if (s.damage > b->best.damage) {
        b->best.damage = s.damage;
        b->best.attack = *a;
    }
}

static void balance_uniform_pose(Balance *b, ArmPose *p)
{
    /* One draw a statement: the order of a call's arguments is the
     * compiler's, and a search must draw the same numbers in every build. */
    for (int k = 0; k < ARM_BONES; k++) {
        const RigBone *rb = &b->rig->bone[k];
        float x = balance_uniform(&b->rng, rb->min_deg[0], rb->max_deg[0]);
        float y = balance_uniform(&b->rng, rb->min_deg[1], rb->max_deg[1]);
        float z = balance_uniform(&b->rng, rb->min_deg[2], rb->max_deg[2]);
        p->deg[k] = vec3_make(x, y, z);
    }
}

/* Every angle moved by up to `by` degrees, then held within the limits. */
static void balance_nudge(Balance *b, ArmPose *p, float by)
{
    for (int k = 0; k < ARM_BONES; k++) {
        p->deg[k].x += balance_uniform(&b->rng, -by, by);
        p->deg[k].y += balance_uniform(&b->rng, -by, by);
        p->deg[k].z += balance_uniform(&b->rng, -by, by);
    }
    pose_clamp(b->rig, p, NULL);
}

/* The quickest landing time found at or below t with an attack, or 0. */
static int balance_quick_bucket(const Balance *b, int upto)
{
    int found = 0;
    for (int t = 1; t <= upto; t++)
        if (b->at[t].damage > 0)
            found = t;
    return found;
}

static void balance_search(Balance *b, long samples)
{
    Attack a;
    memset(&a, 0, sizeof a);
    strcpy(a.name, "Sample");
    for (long i = 0; i < samples; i++) {
        int way = (int)(i % 4);
        a.interp = balance_uniform(&b->rng, 0.0f, 1.0f) < 0.5f ? INTERP_SLERP : INTERP_NLERP;
        if (way == 0 || (way == 2 && b->best.damage == 0)) {
            balance_uniform_pose(b, &a.start);
            balance_uniform_pose(b, &a.end);
        } else if (way == 1) {
            a.start = b->rig->rest;
            balance_nudge(b, &a.start, (i / 4) % 2 ? 10.0f : 35.0f);
            balance_uniform_pose(b, &a.end);
        } else if (way == 2) {
            a = b->best.attack;
            float by = balance_uniform(&b->rng, 2.0f, 25.0f);
            balance_nudge(b, &a.start, by);
            balance_nudge(b, &a.end, by);
        } else {
            /* A quick attack, pushed towards more damage: the best one at a
             * landing time of at most a few ticks past the quick limit. */
            int t = balance_quick_bucket(b, BALANCE_QUICK_TICKS + 4);
            if (t == 0) {
                a.start = b->rig->rest;
                balance_nudge(b, &a.start, 20.0f);
                balance_uniform_pose(b, &a.end);
            } else {
                int pick = 1 + (int)balance_uniform(&b->rng, 0.0f, (float)t);
                while (pick > 1 && b->at[pick].damage == 0)
                    pick--;
                a = b->at[pick > 0 && b->at[pick].damage ? pick : t].attack;
                float by = balance_uniform(&b->rng, 1.0f, 20.0f);
                balance_nudge(b, &a.start, by * 0.5f);
                balance_nudge(b, &a.end, by);
            }
        }
        balance_record(b, &a);
    }
}

typedef struct BalanceStock {
    Attack attack;
    AttackStats stats;
    int time_to_hit, total_ticks;
    float range_m, width_m;
} BalanceStock;

enum { MEASURE_DAMAGE, MEASURE_SPEED, MEASURE_RANGE, MEASURE_WIDTH, MEASURE_TOTAL, MEASURES };
static const char *const balance_measure_names[MEASURES] = {
    "damage", "quickest to hit", "longest range", "widest", "shortest commitment"};

/* 1 if stock[i] beats stock[j] on measure m (strictly). */
static int balance_beats(const BalanceStock *i, const BalanceStock *j, int m)
{
    int hi = i->time_to_hit > 0, hj = j->time_to_hit > 0;
    switch (m) {
    case MEASURE_DAMAGE: return i->stats.damage > j->stats.damage;
    case MEASURE_SPEED: return hi && (!hj || i->time_to_hit < j->time_to_hit);
    case MEASURE_RANGE: return i->range_m > j->range_m;
    case MEASURE_WIDTH: return i->width_m > j->width_m;
    default: return i->total_ticks < j->total_ticks;
    }
}

static int balance_load_stock(const Rig *rig, int argc, char **argv, BalanceStock *stock)
{
    int n = 0;
    for (int i = 0; i < argc && n < BALANCE_STOCK_MAX; i++) {
        Err e;
        BalanceStock *s = &stock[n];
        if (attack_load_file(rig, argv[i], &s->attack, &e)) {
            fprintf(stderr, "fight-anim balance: %s\n", e.msg);
            return -1;
        }
        attack_stats(rig, &s->attack, NULL, &s->stats);
        s->time_to_hit = balance_time_to_hit(&s->stats);
        s->total_ticks = s->stats.startup_ticks + s->stats.active_ticks + s->stats.recovery_ticks;
        s->range_m = (float)attack_range_mm(rig, &s->attack, NULL, BALANCE_RANGE_STEP_MM) * 0.001f;
        s->width_m = attack_width_m(rig, &s->attack);
        n++;
    }
    return n;
}

/* anim_run_balance's search and report, in stock[BALANCE_STOCK_MAX] and b. */
static int anim_balance_report(const Rig *rig, int nfiles, char **files, uint64_t samples,
                               uint64_t seed, BalanceStock *stock, Balance *b)
{
    int nstock = balance_load_stock(rig, nfiles, files, stock);
    if (nstock < 0)
        return 1;
    memset(b, 0, sizeof *b);
    b->rig = rig;
    b->rng.s = hash_mix(seed) | 1u;
    balance_search(b, (long)samples);
    /* The stock attacks are legal attacks too. */
    for (int i = 0; i < nstock; i++)
        balance_record(b, &stock[i].attack);
    printf("fight-anim balance: %llu legal attacks sampled (seed %llu), %ld land on a dummy "
           "standing %.1f m away\n",
           (unsigned long long)samples, (unsigned long long)seed, b->landed,
           (double)RULES_STANDARD_DISTANCE_M);
    printf("frontier: ticks from the button to the hit, and the most damage an attack landing "
           "that soon deals\n");
    printf("ticks damage\n");
    /* A row where the frontier rises: landing in t ticks deals more than
     * anything landing sooner. */
    int run = 0, quick = 0, frontier[BALANCE_MAX_TICKS + 1] = {0};
    for (int t = 1; t <= BALANCE_MAX_TICKS; t++) {
        if (b->at[t].damage > run) {
            run = b->at[t].damage;
            printf("%5d %6d\n", t, run);
        }
        frontier[t] = run;
        if (t <= BALANCE_QUICK_TICKS)
            quick = run;
    }
    printf("best_damage %d\n", b->best.damage);
    printf("quick_ticks %d\n", BALANCE_QUICK_TICKS);
    printf("best_quick_damage %d\n", quick);
    printf("quick_share %.3f (at most 0.5)\n",
           b->best.damage ? (double)quick / (double)b->best.damage : 0.0);
    if (nstock == 0)
        return fflush(stdout) == 0 ? 0 : 1;
    printf("stock: attack, ticks to hit, damage, the frontier there, reach m, range m, width m, "
           "total ticks, best at\n");
    for (int i = 0; i < nstock; i++) {
        const BalanceStock *s = &stock[i];
        char best[128] = "";
        for (int m = 0; m < MEASURES; m++) {
            int wins = nstock > 1;
            for (int j = 0; j < nstock; j++)
                if (j != i && !balance_beats(s, &stock[j], m))
                    wins = 0;
            if (wins) {
                size_t used = strlen(best);
                snprintf(best + used, sizeof best - used, "%s%s", used ? ", " : "",
                         balance_measure_names[m]);
            }
        }
        printf("stock \"%s\" %d %d %d %.3f %.3f %.3f %d best at: %s\n", s->attack.name,
               s->time_to_hit, s->stats.damage,
               s->time_to_hit > 0 && s->time_to_hit <= BALANCE_MAX_TICKS ? frontier[s->time_to_hit]
                                                                         : 0,
               (double)s->stats.reach_m, (double)s->range_m, (double)s->width_m, s->total_ticks,
               best[0] ? best : "nothing");
    }
    return fflush(stdout) == 0 ? 0 : 1;
}

static int anim_run_balance(void *ctx, Cli *cli)
{
    (void)ctx;
    uint64_t samples = 20000, seed = 1;
    /* Whole numbers up to UINT64_MAX, wider than a CLI_INT: read here. */
    if (cli_given(cli, "--samples") &&
        anim_parse_uint(cli_string(cli, "--samples"), "--samples", 10000000u, &samples))
        return 2;
    if (cli_given(cli, "--seed") &&
        anim_parse_uint(cli_string(cli, "--seed"), "--seed", UINT64_MAX, &seed))
        return 2;
    char **files = cli->pos;
    int nfiles = cli->npos;
    if (nfiles > BALANCE_STOCK_MAX)
        return cli_fail(cli, "at most %d attack files", BALANCE_STOCK_MAX);
    Rig rig;
    Err e;
    if (rig_load_builtin(&rig, &e)) {
        fprintf(stderr, "fight-anim balance: %s\n", e.msg);
        return 1;
    }
    /* Too large for a stack: the frontier's attacks, and the stock ones. */
    BalanceStock *stock = mem_calloc(BALANCE_STOCK_MAX, sizeof *stock);
    Balance *b = mem_alloc(sizeof *b);
    int status = 1;
    if (!stock || !b)
        fprintf(stderr, "fight-anim balance: out of memory\n");
    else
        status = anim_balance_report(&rig, nfiles, files, samples, seed, stock, b);
    mem_free(stock);
    mem_free(b);
    return status;
}

static const CliOption anim_balance_options[] = {
    {"--samples", CLI_STRING, "N", "legal attacks to play (0 .. 10000000)", "20000", 0, 0, NULL,
     0, 0, NULL},
    {"--seed", CLI_STRING, "S", "the seed of the samples (a whole number)", "1", 0, 0, NULL, 0, 0,
     NULL},
    CLI_END,
};

const CliCommand anim_cmd_balance = {
    "balance", "the speed-versus-damage frontier of legal attacks, and the stock ones on it",
    "[--samples N] [--seed S] [ATTACK.json...]",
    "Plays N legal attacks (default 20000; seeded by S, default 1) against a dummy\n"
    "standing at the standard distance, with the combat code, and prints the\n"
    "frontier: for each number of ticks from the button to the hit, the most\n"
    "damage an attack landing that soon deals. Then best_damage, best_quick_damage\n"
    "(landing within 8 ticks) and their share, which the rules keep at or below 0.5.\n"
    "Each ATTACK.json given (the stock attacks: data/attacks/*.json) gets a line:\n"
    "its ticks to hit, damage, the frontier at its ticks, reach, range (how far\n"
    "the dummy can stand and still be hit), width (how far sideways its tip\n"
    "travels), total ticks (startup + active + recovery), and what it is the\n"
    "best of the given attacks at: damage, quickest to hit, longest range,\n"
    "widest, shortest commitment.\n",
    anim_balance_options, NULL, anim_run_balance};
