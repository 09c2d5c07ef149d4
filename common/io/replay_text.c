/* replay_text: see replay_text.h. */
#include "io/replay_text.h"

#include <string.h>

static const char *replay_name(const char *const names[MATCH_FIGHTERS], int f, char *buf,
                               size_t cap)
{
    if (names && names[f] && names[f][0])
        return names[f];
    snprintf(buf, cap, "fighter %d", f & 1);
    return buf;
}

void replay_result_text(int winner, const int rounds_won[MATCH_FIGHTERS],
                        const char *const names[MATCH_FIGHTERS], char *out, size_t cap)
{
    char buf[24];
    if (winner == 0 || winner == 1)
        snprintf(out, cap, "%s wins %d-%d", replay_name(names, winner, buf, sizeof buf),
                 rounds_won[winner], rounds_won[1 - winner]);
    else
        snprintf(out, cap, "a draw, %d-%d", rounds_won[0], rounds_won[1]);
}

static const char *replay_how(int reason)
{
    switch (reason) {
    case MATCH_END_KO: return "by KO";
    case MATCH_END_TIME: return "on time";
    case MATCH_END_FORFEIT: return "by forfeit";
    default: return "";
    }
}

const char *replay_verdict(int rc)
{
    switch (rc) {
    case ERR_OK: return "verified";
    case ERR_MISMATCH: return "MISMATCH";
    case ERR_VERSION: return "not re-simulated";
    case ERR_INVALID: return "INVALID";
    default: return "not verified";
    }
}

void replay_print(FILE *out, const char *label, const Replay *r, const ReplayCheck *check, int rc,
                  const char *why, const char *const names[MATCH_FIGHTERS])
{
    char a[24], b[24];
    const char *n0 = replay_name(names, 0, a, sizeof a), *n1 = replay_name(names, 1, b, sizeof b);
    fprintf(out, "%s: %s vs %s, %u ticks (%.1f s), simulation version %u\n", label, n0, n1,
            r->ticks, (double)r->ticks / RULES_TICK_HZ, r->sim_version);
    /* The re-simulation's rounds when it ran (other rules or a malformed
     * replay run nothing). */
    int ran = (rc == ERR_OK || rc == ERR_MISMATCH) && check;
    int count = ran ? check->round_count : r->round_count;
    const MatchRound *round = ran ? check->round : r->round;
    int won[MATCH_FIGHTERS] = {0, 0};
    for (int i = 0; i < count; i++) {
        const MatchRound *m = &round[i];
        char who[24];
        const char *winner =
            m->winner >= 0 ? replay_name(names, m->winner, who, sizeof who) : "a draw";
        fprintf(out, "  round %d: %s %s at tick %u (health %d to %d)\n", i + 1, winner,
                replay_how(m->reason), m->tick, m->health[0], m->health[1]);
        for (int f = 0; f < MATCH_FIGHTERS; f++)
            won[f] += m->winner == f || m->winner < 0;
    }
    char result[160];
    replay_result_text(r->winner, won, names, result, sizeof result);
    fprintf(out, "  %s (%s)\n", result, replay_outcome_name(r->outcome));
    if (rc == ERR_OK)
        fprintf(out, "  final hash %016llx: verified\n", (unsigned long long)r->final_hash);
    else
        fprintf(out, "  final hash %016llx: %s: %s\n", (unsigned long long)r->final_hash,
                replay_verdict(rc), why ? why : "?");
}
