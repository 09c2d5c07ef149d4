/* cl_check: replies checked against their requests, match_starts against
 * their queue or watch (see cl_check.h). */
#include "net/cl_check.h"

#include "io/attack.h"
#include "base/text.h"

#include <stdio.h>
#include <string.h>

void cl_check_ask(const ProtoMsg *req, ClAsk *out)
{
    memset(out, 0, sizeof *out);
    out->type = req->type;
    switch (req->type) {
    case PROTO_ATTACK_SAVE: out->id = req->u.save.attack_id; break;
    case PROTO_ATTACK_GET:
    case PROTO_ATTACK_DELETE: out->id = req->u.id.id; break;
    case PROTO_ATTACK_LIST:
        out->which = req->u.list.which;
        out->limit = req->u.list.limit;
        out->id = req->u.list.after_id;
        break;
    case PROTO_MATCH_LIST:
        out->which = req->u.match_list.which;
        out->limit = req->u.match_list.limit;
        out->id = req->u.match_list.before_id;
        break;
    case PROTO_REPLAY_GET:
        out->id = req->u.replay_get.match_id;
        out->offset = req->u.replay_get.offset;
        break;
    case PROTO_WATCH: out->id = req->u.watch.id; break;
    default: break;
    }
}

uint32_t cl_check_max_ticks(const MatchOptions *o)
{
    uint32_t rounds = 2u * (uint32_t)o->rounds_to_win - 1u;
    return rounds * ((uint32_t)o->round_ticks + RULES_ROUND_BREAK_TICKS);
}

void cl_check_text(char *text, size_t cap)
{
    char raw[PROTO_MAX_TEXT + 1];
    size_t len = strlen(text);
    if (len >= sizeof raw)
        len = sizeof raw - 1;
    memcpy(raw, text, len);
    raw[len] = '\0';
    text_escape_shown(raw, len, text, cap);
}

/* A name as the name rules have it; what says whose ("entry 3's owner"). */
static int cl_check_name(const char *name, size_t max, const char *server, const char *what, Err *e)
{
    Err why;
    if (text_check_name(name, max, what, &why) == 0)
        return ERR_OK;
    return err_set(e, ERR_INVALID, "%s sent a name that is not one: %s", server, why.msg);
}

static int cl_check_stats(const AttackStats *s, const char *server, const char *what, Err *e)
{
    int ticks_ok = s->startup_ticks >= 0 && s->startup_ticks <= CL_STATS_TICKS_MAX &&
                   s->active_ticks >= 0 && s->active_ticks <= CL_STATS_TICKS_MAX &&
                   s->recovery_ticks >= 0 && s->recovery_ticks <= CL_STATS_TICKS_MAX &&
                   s->contact_tick >= -1 && s->contact_tick <= CL_STATS_TICKS_MAX;
    int rest_ok = s->damage >= 0 && s->damage <= RULES_HEALTH_MAX && s->reach_m >= 0.0f &&
                  s->reach_m <= CL_STATS_REACH_MAX && s->peak_tip_speed_mps >= 0.0f &&
                  s->peak_tip_speed_mps <= CL_STATS_SPEED_MAX && s->contact_speed_mps >= 0.0f &&
                  s->contact_speed_mps <= CL_STATS_SPEED_MAX;
    if (ticks_ok && rest_ok)
        return ERR_OK;
    return err_set(e, ERR_INVALID,
                   "%s sent stats for %s that no swing has: startup %d, active %d, recovery %d "
                   "ticks, contact at %d, damage %d, reach %g m, tip %g and %g m/s",
                   server, what, s->startup_ticks, s->active_ticks, s->recovery_ticks,
                   s->contact_tick, s->damage, (double)s->reach_m, (double)s->peak_tip_speed_mps,
                   (double)s->contact_speed_mps);
}

static int cl_check_attack_list(const ClAsk *ask, const ProtoAttackListOk *p, const char *server,
                                Err *e)
{
    unsigned long long after = ask->id, next = p->next_after;
    if (p->count > ask->limit)
        return err_set(e, ERR_INVALID,
                       "%s sent an attack list page of %u entries, over the %u "
                       "asked for",
                       server, p->count, ask->limit);
    if (next != 0 && next <= after)
        return err_set(e, ERR_INVALID,
                       "%s's attack list did not move on: the page after attack %llu says the "
                       "next one starts after attack %llu",
                       server, after, next);
    uint64_t last = ask->id;
    for (int i = 0; i < p->count; i++) {
        const ProtoListEntry *en = &p->entry[i];
        char what[64];
        if (en->attack_id <= last)
            return err_set(e, ERR_INVALID,
                           "%s sent an attack list page whose entry %d (attack %llu) is not "
                           "after attack %llu",
                           server, i + 1, (unsigned long long)en->attack_id,
                           (unsigned long long)last);
        if (next != 0 && en->attack_id > next)
            return err_set(e, ERR_INVALID,
                           "%s sent an attack list page whose entry %d (attack %llu) is past the "
                           "next page's start (after attack %llu)",
                           server, i + 1, (unsigned long long)en->attack_id, next);
        last = en->attack_id;
        snprintf(what, sizeof what, "attack %llu's name", (unsigned long long)en->attack_id);
        int rc = cl_check_name(en->name, PROTO_MAX_ATTACK_NAME, server, what, e);
        snprintf(what, sizeof what, "attack %llu's owner", (unsigned long long)en->attack_id);
        if (!rc)
            rc = cl_check_name(en->owner, PROTO_MAX_NAME, server, what, e);
        snprintf(what, sizeof what, "attack %llu", (unsigned long long)en->attack_id);
        if (!rc)
            rc = cl_check_stats(&en->stats, server, what, e);
        if (!rc && ask->which == PROTO_LIST_SHARED && !en->shared)
            rc = err_set(e, ERR_INVALID,
                         "%s listed attack %llu, which is private, among the attacks others "
                         "share",
                         server, (unsigned long long)en->attack_id);
        if (rc)
            return rc;
    }
    return ERR_OK;
}

static int cl_check_fighters(const char name[MATCH_FIGHTERS][PROTO_MAX_FIGHTER + 1],
                             const char *server, const char *whose, Err *e)
{
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        char what[96];
        snprintf(what, sizeof what, "%s fighter %d's name", whose, f);
        int rc = cl_check_name(name[f], PROTO_MAX_FIGHTER, server, what, e);
        if (rc)
            return rc;
    }
    return ERR_OK;
}

static int cl_check_match_info(const ClAsk *ask, const ProtoMatchInfo *m, int i, const char *server,
                               Err *e)
{
    unsigned long long id = m->match_id;
    char whose[64];
    snprintf(whose, sizeof whose, "match %llu's", id);
    int rc = cl_check_fighters(m->name, server, whose, e);
    if (rc)
        return rc;
    int live = ask->which == PROTO_MATCHES_LIVE;
    if (m->live != live)
        return err_set(e, ERR_INVALID, "%s listed match %llu (entry %d) as %s in a list of %s",
                       server, id, i + 1, m->live ? "live" : "stored",
                       live ? "live matches" : "stored matches");
    if (m->live && (m->result.winner != -1 || m->result.outcome != PROTO_OUTCOME_UNFINISHED ||
                    m->result.reason != PROTO_END_NONE))
        return err_set(e, ERR_INVALID, "%s listed live match %llu with a result", server, id);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        if (m->result.rounds_won[f] > RULES_ROUNDS_TO_WIN_MAX)
            return err_set(e, ERR_INVALID, "%s listed match %llu with %u rounds won by fighter %d",
                           server, id, m->result.rounds_won[f], f);
    if (m->ticks > MATCH_MAX_TICKS)
        return err_set(e, ERR_INVALID,
                       "%s listed match %llu as %u ticks long, over the %d any "
                       "match can last",
                       server, id, m->ticks, MATCH_MAX_TICKS);
    return ERR_OK;
}

static int cl_check_match_list(const ClAsk *ask, const ProtoMatchListOk *p, const char *server,
                               Err *e)
{
    uint64_t before = ask->id ? ask->id : UINT64_MAX;
    unsigned long long next = p->next_before;
    if (p->count > ask->limit)
        return err_set(e, ERR_INVALID,
                       "%s sent a match list page of %u entries, over the %u "
                       "asked for",
                       server, p->count, ask->limit);
    if (next != 0 && next >= before)
        return err_set(e, ERR_INVALID,
                       "%s's match list did not move on: the page before match %llu says the "
                       "next one starts before match %llu",
                       server, (unsigned long long)ask->id, next);
    uint64_t last = before;
    for (int i = 0; i < p->count; i++) {
        const ProtoMatchInfo *m = &p->entry[i];
        if (m->match_id == 0 || m->match_id >= last)
            return err_set(e, ERR_INVALID,
                           "%s sent a match list page whose entry %d (match %llu) is not before "
                           "match %llu",
                           server, i + 1, (unsigned long long)m->match_id,
                           (unsigned long long)last);
        if (m->match_id < next)
            return err_set(e, ERR_INVALID,
                           "%s sent a match list page whose entry %d (match %llu) is past the next "
                           "page's start (before match %llu)",
                           server, i + 1, (unsigned long long)m->match_id, next);
        last = m->match_id;
        int rc = cl_check_match_info(ask, m, i, server, e);
        if (rc)
            return rc;
    }
    return ERR_OK;
}

static int cl_check_replay(const ClAsk *ask, const ProtoReplay *r, const char *server, Err *e)
{
    if (r->match_id != ask->id)
        return err_set(e, ERR_INVALID,
                       "%s answered a request for match %llu's replay with match "
                       "%llu's",
                       server, (unsigned long long)ask->id, (unsigned long long)r->match_id);
    if (r->offset != ask->offset)
        return err_set(e, ERR_INVALID,
                       "%s answered a request for match %llu's replay at byte %u with the bytes "
                       "at byte %u",
                       server, (unsigned long long)ask->id, ask->offset, r->offset);
    uint32_t left = r->total - r->offset; /* the codec has offset <= total */
    uint32_t due = left < PROTO_REPLAY_CHUNK ? left : PROTO_REPLAY_CHUNK;
    if (r->count != due)
        return err_set(e, ERR_INVALID,
                       "%s sent %u bytes at byte %u of match %llu's replay (%u bytes in all), not "
                       "the %u due there",
                       server, r->count, r->offset, (unsigned long long)ask->id, r->total, due);
    return ERR_OK;
}

int cl_check_reply(const ClAsk *ask, const ProtoMsg *m, const Rig *rig, const char *server, Err *e)
{
    switch (m->type) {
    case PROTO_HELLO_OK:
        if (m->u.hello_ok.version != PROTO_VERSION)
            return err_set(e, ERR_VERSION,
                           "%s answered the hello of protocol %d with one of protocol %u", server,
                           PROTO_VERSION, m->u.hello_ok.version);
        return ERR_OK;
    case PROTO_REGISTER_OK:
    case PROTO_LOGIN_OK:
        if (m->u.player.player_id == 0)
            return err_set(e, ERR_INVALID, "%s logged this client in as player 0", server);
        return ERR_OK;
    case PROTO_ATTACK_SAVED: {
        unsigned long long got = m->u.saved.attack_id;
        if (ask->id && got != ask->id)
            return err_set(e, ERR_INVALID, "%s answered the save of attack %llu with attack %llu",
                           server, (unsigned long long)ask->id, got);
        if (got == 0)
            return err_set(e, ERR_INVALID, "%s answered the save of a new attack with attack 0",
                           server);
        return cl_check_stats(&m->u.saved.stats, server, "the attack saved", e);
    }
    case PROTO_ATTACK: {
        const ProtoAttackInfo *a = &m->u.attack;
        if (a->attack_id != ask->id)
            return err_set(e, ERR_INVALID,
                           "%s answered the request for attack %llu with attack "
                           "%llu",
                           server, (unsigned long long)ask->id, (unsigned long long)a->attack_id);
        int rc = cl_check_name(a->owner, PROTO_MAX_NAME, server, "the attack's owner", e);
        Err why;
        if (!rc && rig && attack_check(rig, &a->attack, &why))
            rc = err_set(e, ERR_INVALID, "%s sent attack %llu, which breaks the rules: %s", server,
                         (unsigned long long)a->attack_id, why.msg);
        return rc ? rc : cl_check_stats(&a->stats, server, "the attack", e);
    }
    case PROTO_ATTACK_LIST_OK: return cl_check_attack_list(ask, &m->u.list_ok, server, e);
    case PROTO_MATCH_LIST_OK: return cl_check_match_list(ask, &m->u.match_list_ok, server, e);
    case PROTO_REPLAY: return cl_check_replay(ask, &m->u.replay, server, e);
    case PROTO_LOADOUT:
        for (int i = 0; i < m->u.loadout.count; i++)
            if (m->u.loadout.attack_id[i] == 0)
                return err_set(e, ERR_INVALID, "%s sent a loadout whose slot %d is attack 0",
                               server, i + 1);
        return ERR_OK;
    default: return ERR_OK;
    }
}

int cl_check_start(const ProtoMatchStart *s, int64_t watch_id, const ProtoQueue *q, Err *e)
{
    unsigned long long id = s->match_id;
    if (id == 0)
        return err_set(e, ERR_INVALID, "a match_start of match 0");
    if (watch_id > 0 && (s->side != PROTO_SIDE_SPECTATOR || id != (uint64_t)watch_id))
        return err_set(e, ERR_INVALID,
                       "a match_start of match %llu on side %u, to a watch of match %lld", id,
                       s->side, (long long)watch_id);
    if (watch_id <= 0 && s->side > 1)
        return err_set(e, ERR_INVALID,
                       "a match_start of match %llu on side %u (watching) to a queue request", id,
                       s->side);
    char whose[64];
    snprintf(whose, sizeof whose, "match %llu's", id);
    int rc = cl_check_fighters(s->name, "the server", whose, e);
    if (rc)
        return rc;
    const MatchOptions *o = &s->options;
    if (o->rounds_to_win < 1 || o->rounds_to_win > RULES_ROUNDS_TO_WIN_MAX ||
        o->round_ticks < RULES_ROUND_MIN_TICKS || o->round_ticks > RULES_ROUND_MAX_TICKS ||
        o->health < 1 || o->health > RULES_HEALTH_MAX)
        return err_set(e, ERR_INVALID,
                       "match %llu's rules are none a match has: %d rounds to win of %d ticks, "
                       "health %d",
                       id, o->rounds_to_win, o->round_ticks, o->health);
    if (watch_id <= 0 && ((q->rounds_to_win && o->rounds_to_win != q->rounds_to_win) ||
                          (q->round_seconds && o->round_ticks != q->round_seconds * RULES_TICK_HZ)))
        return err_set(e, ERR_INVALID,
                       "match %llu is %d rounds to win of %d ticks; the queue asked for %u rounds "
                       "of %u s",
                       id, o->rounds_to_win, o->round_ticks, q->rounds_to_win, q->round_seconds);
    if (s->input_delay > CL_START_DELAY_MAX || s->lead_ticks > CL_START_LEAD_MAX)
        return err_set(e, ERR_INVALID,
                       "match %llu's input delay of %u ticks or lead-in of %u is over %d and %d",
                       id, s->input_delay, s->lead_ticks, CL_START_DELAY_MAX, CL_START_LEAD_MAX);
    uint32_t most = cl_check_max_ticks(o);
    if (watch_id <= 0 && s->tick != 0)
        return err_set(e, ERR_INVALID,
                       "match %llu starts at tick %u: a match a fighter is put in starts at 0", id,
                       s->tick);
    if (s->tick > most)
        return err_set(e, ERR_INVALID,
                       "match %llu is at tick %u, past the %u ticks its rules allow", id, s->tick,
                       most);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        if (s->loadout_count[f] < 1)
            return err_set(e, ERR_INVALID, "match %llu's fighter %d has no attacks", id, f);
        for (int i = 0; i < s->loadout_count[f]; i++) {
            char what[96];
            snprintf(what, sizeof what, "match %llu's fighter %d's attack %d's name", id, f, i + 1);
            if ((rc = cl_check_name(s->loadout[f][i].name, PROTO_MAX_ATTACK_NAME, "the server",
                                    what, e)))
                return rc;
        }
    }
    return ERR_OK;
}
