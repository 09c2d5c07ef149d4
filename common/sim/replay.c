/* replay: recording, the blob's codec, and re-simulation (see replay.h and
 * docs/replay.md for the format, byte by byte).
 *
 * The codec walks the blob with a cursor that records the first failure and
 * turns every later call into a no-op (like proto.c's), so the decoder is a
 * straight list of fields with its checks in line, and every failure names
 * the byte offset where the field starts.
 */
#include "sim/replay.h"

#include "sim/hash.h"
#include "sim/input.h"
#include "base/text.h"

#include <math.h>
#include <string.h>

/* ---- Recording ---- */

void replay_begin(Replay *r, const MatchSetup *setup)
{
    memset(r, 0, sizeof *r);
    r->format_version = REPLAY_FORMAT_VERSION;
    r->sim_version = RULES_SIM_VERSION;
    r->rig_digest = setup->rig_digest;
    /* Field by field: a struct copy may carry padding bytes along. */
    r->options.rounds_to_win = setup->options.rounds_to_win;
    r->options.round_ticks = setup->options.round_ticks;
    r->options.health = setup->options.health;
    r->options.seed = setup->options.seed;
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        r->loadout[f].count = setup->loadout_count[f];
        for (int i = 0; i < setup->loadout_count[f]; i++)
            r->loadout[f].attack[i] = setup->attack[f][i].attack;
    }
    r->outcome = REPLAY_UNFINISHED;
    r->winner = -1;
    r->checkpoint_ticks = REPLAY_CHECKPOINT_TICKS;
}

int replay_record(Replay *r, const uint8_t input[MATCH_FIGHTERS], const MatchState *after)
{
    if (r->ticks >= MATCH_MAX_TICKS)
        return ERR_LIMIT;
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        r->input[r->ticks][f] = (uint8_t)(input[f] & INPUT_ALL);
    r->ticks++;
    if (r->checkpoint_ticks > 0 && r->ticks % (uint32_t)r->checkpoint_ticks == 0 &&
        r->checkpoint_count < REPLAY_MAX_CHECKPOINTS)
        r->checkpoint[r->checkpoint_count++] = match_hash(after);
    return ERR_OK;
}

void replay_end(Replay *r, const MatchState *last, int outcome, int winner)
{
    r->round_count = last->round_count;
    for (int i = 0; i < last->round_count; i++)
        r->round[i] = last->rounds[i];
    r->outcome = outcome;
    r->winner = outcome == REPLAY_FINISHED ? last->winner : winner;
    r->final_hash = match_hash(last);
}

const char *replay_outcome_name(int outcome)
{
    switch (outcome) {
    case REPLAY_FINISHED: return "finished";
    case REPLAY_FORFEIT: return "forfeit";
    case REPLAY_UNFINISHED: return "unfinished";
    default: return "?";
    }
}

/* ---- Writing ---- */

typedef struct ReplayWriter {
    uint8_t *buf;
    size_t cap, len;
    int rc;
    Err *e;
} ReplayWriter;

static void replay_w_uint(ReplayWriter *w, uint64_t v, size_t bytes)
{
    if (w->rc)
        return;
    if (bytes > w->cap - w->len) {
        w->rc = err_set(w->e, ERR_LIMIT, "replay: does not fit in %zu bytes", w->cap);
        return;
    }
    for (size_t i = 0; i < bytes; i++)
        w->buf[w->len++] = (uint8_t)(v >> (8 * i));
}

/* LEB128: seven bits a byte, low first, the top bit saying more follow. */
static void replay_w_count(ReplayWriter *w, uint32_t v)
{
    do {
        uint32_t low = v & 0x7Fu;
        v >>= 7;
        replay_w_uint(w, low | (v ? 0x80u : 0u), 1);
    } while (v);
}

static void replay_w_f32(ReplayWriter *w, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    replay_w_uint(w, bits, 4);
}

static int replay_w_fail(ReplayWriter *w, const char *what, long value)
{
    if (!w->rc)
        w->rc =
            err_set(w->e, ERR_INVALID, "replay: %s (%ld) breaks the format's limits", what, value);
    return w->rc;
}

static void replay_w_attack(ReplayWriter *w, const Attack *a)
{
    size_t n = 0;
    while (n <= ATTACK_NAME_MAX && a->name[n])
        n++;
    if (n == 0 || n > ATTACK_NAME_MAX) {
        replay_w_fail(w, "an attack name's length", (long)n);
        return;
    }
    replay_w_uint(w, n, 1);
    for (size_t i = 0; i < n; i++)
        replay_w_uint(w, (uint8_t)a->name[i], 1);
    replay_w_uint(w, (uint64_t)a->interp, 1);
    const ArmPose *poses[2] = {&a->start, &a->end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            replay_w_f32(w, poses[k]->deg[b].x);
            replay_w_f32(w, poses[k]->deg[b].y);
            replay_w_f32(w, poses[k]->deg[b].z);
        }
}

int replay_encode(const Replay *r, uint8_t *out, size_t cap, size_t *len, Err *e)
{
    ReplayWriter w = {out, cap, 0, ERR_OK, e};
    if (r->ticks > MATCH_MAX_TICKS)
        return replay_w_fail(&w, "the tick count", (long)r->ticks);
    if (r->round_count < 0 || r->round_count > MATCH_MAX_ROUNDS)
        return replay_w_fail(&w, "the round count", r->round_count);
    if (r->checkpoint_count < 0 || r->checkpoint_count > REPLAY_MAX_CHECKPOINTS)
        return replay_w_fail(&w, "the checkpoint count", r->checkpoint_count);
    for (int k = 0; k < 4; k++)
        replay_w_uint(&w, (uint8_t)REPLAY_MAGIC[k], 1);
    replay_w_uint(&w, REPLAY_FORMAT_VERSION, 2);
    replay_w_uint(&w, r->sim_version, 2);
    replay_w_uint(&w, r->rig_digest, 8);
    replay_w_uint(&w, (uint64_t)r->options.rounds_to_win, 1);
    replay_w_uint(&w, (uint64_t)r->options.round_ticks, 2);
    replay_w_uint(&w, (uint64_t)r->options.health, 2);
    replay_w_uint(&w, r->options.seed, 8);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        int n = r->loadout[f].count;
        if (n < 0 || n > MATCH_LOADOUT_MAX)
            return replay_w_fail(&w, "a loadout's size", n);
        replay_w_uint(&w, (uint64_t)n, 1);
        for (int i = 0; i < n; i++)
            replay_w_attack(&w, &r->loadout[f].attack[i]);
    }
    replay_w_uint(&w, r->ticks, 4);
    /* The runs: count them first, then write them. */
    uint32_t runs = 0;
    for (uint32_t t = 0; t < r->ticks; t++)
        runs += t == 0 || memcmp(r->input[t], r->input[t - 1], MATCH_FIGHTERS) != 0;
    replay_w_uint(&w, runs, 4);
    for (uint32_t t = 0; t < r->ticks;) {
        uint32_t n = 1;
        while (t + n < r->ticks && memcmp(r->input[t + n], r->input[t], MATCH_FIGHTERS) == 0)
            n++;
        replay_w_uint(&w, r->input[t][0], 1);
        replay_w_uint(&w, r->input[t][1], 1);
        replay_w_count(&w, n);
        t += n;
    }
    replay_w_uint(&w, (uint64_t)r->round_count, 1);
    for (int i = 0; i < r->round_count; i++) {
        const MatchRound *m = &r->round[i];
        replay_w_uint(&w, (uint8_t)(int8_t)m->winner, 1);
        replay_w_uint(&w, (uint64_t)m->reason, 1);
        replay_w_uint(&w, m->tick, 4);
        replay_w_uint(&w, (uint64_t)m->health[0], 2);
        replay_w_uint(&w, (uint64_t)m->health[1], 2);
    }
    replay_w_uint(&w, (uint64_t)r->outcome, 1);
    replay_w_uint(&w, (uint8_t)(int8_t)r->winner, 1);
    replay_w_uint(&w, r->final_hash, 8);
    replay_w_uint(&w, (uint64_t)r->checkpoint_ticks, 2);
    replay_w_uint(&w, (uint64_t)r->checkpoint_count, 4);
    for (int i = 0; i < r->checkpoint_count; i++)
        replay_w_uint(&w, r->checkpoint[i], 8);
    if (!w.rc)
        *len = w.len;
    return w.rc;
}

/* ---- Reading ---- */

typedef struct ReplayReader {
    const uint8_t *buf;
    size_t len, pos;
    size_t at; /* where the field being read starts */
    int rc;
    Err *e;
} ReplayReader;

static uint64_t replay_r_uint(ReplayReader *r, size_t bytes, const char *field)
{
    if (r->rc)
        return 0;
    r->at = r->pos;
    if (bytes > r->len - r->pos) {
        r->rc = err_set(r->e, ERR_INVALID, "replay: offset %zu: %s: the blob ends (%zu bytes left)",
                        r->pos, field, r->len - r->pos);
        return 0;
    }
    uint64_t v = 0;
    for (size_t i = 0; i < bytes; i++)
        v |= (uint64_t)r->buf[r->pos + i] << (8 * i);
    r->pos += bytes;
    return v;
}

/* A check on the field just read: the first failure names its offset. */
static int replay_r_check(ReplayReader *r, int ok, int code, const char *field, const char *what,
                          long value)
{
    if (!r->rc && !ok)
        r->rc = err_set(r->e, code, "replay: offset %zu: %s %ld %s", r->at, field, value, what);
    return !r->rc && ok;
}

static uint32_t replay_r_count(ReplayReader *r, const char *field)
{
    uint32_t v = 0;
    size_t start = r->pos;
    for (int shift = 0; !r->rc; shift += 7) {
        uint64_t byte = replay_r_uint(r, 1, field);
        if (r->rc)
            break;
        if (shift == 28 && (byte & 0xF0u)) {
            r->at = start;
            replay_r_check(r, 0, ERR_INVALID, field, "bytes: more than a 32-bit count",
                           (long)(r->pos - start));
            break;
        }
        v |= (uint32_t)(byte & 0x7Fu) << shift;
        if (!(byte & 0x80u)) {
            /* One spelling per count: no high bytes of zeros. */
            if (byte == 0 && shift > 0) {
                r->at = start;
                replay_r_check(r, 0, ERR_INVALID, field, "bytes: not the shortest form",
                               (long)(r->pos - start));
            }
            break;
        }
    }
    r->at = start;
    return v;
}

static float replay_r_f32(ReplayReader *r, const char *field)
{
    uint32_t bits = (uint32_t)replay_r_uint(r, 4, field);
    float v;
    memcpy(&v, &bits, sizeof v);
    if (!r->rc && !isfinite(v))
        r->rc =
            err_set(r->e, ERR_RANGE, "replay: offset %zu: %s is not a finite number", r->at, field);
    return v;
}

static void replay_r_attack(ReplayReader *r, Attack *a)
{
    memset(a, 0, sizeof *a);
    long n = (long)replay_r_uint(r, 1, "attack name length");
    if (!replay_r_check(r, n >= 1 && n <= ATTACK_NAME_MAX, ERR_INVALID, "attack name length",
                        "is outside [1, 32]", n))
        return;
    for (long i = 0; i < n; i++) {
        long ch = (long)replay_r_uint(r, 1, "attack name");
        if (!replay_r_check(r, ch != 0, ERR_INVALID, "attack name byte", "is not text", ch))
            return;
        a->name[i] = (char)ch;
    }
    long interp = (long)replay_r_uint(r, 1, "interp");
    replay_r_check(r, interp == INTERP_SLERP || interp == INTERP_NLERP, ERR_INVALID, "interp",
                   "is not 0 (slerp) or 1 (nlerp)", interp);
    a->interp = (Interp)interp;
    ArmPose *poses[2] = {&a->start, &a->end};
    for (int k = 0; k < 2; k++)
        for (int b = 0; b < ARM_BONES; b++) {
            poses[k]->deg[b].x = replay_r_f32(r, "pose angle");
            poses[k]->deg[b].y = replay_r_f32(r, "pose angle");
            poses[k]->deg[b].z = replay_r_f32(r, "pose angle");
        }
}

int replay_decode(const uint8_t *blob, size_t len, Replay *out, Err *e)
{
    memset(out, 0, sizeof *out);
    if (len > REPLAY_MAX_BYTES)
        return err_set(e, ERR_LIMIT, "replay: %zu bytes is more than the limit of %u", len,
                       REPLAY_MAX_BYTES);
    ReplayReader r = {blob, len, 0, 0, ERR_OK, e};
    char magic[5] = {0};
    for (int k = 0; k < 4; k++)
        magic[k] = (char)replay_r_uint(&r, 1, "magic");
    if (!r.rc && memcmp(magic, REPLAY_MAGIC, 4) != 0)
        r.rc = err_set(e, ERR_INVALID, "replay: offset 0: not a replay (it does not start with %s)",
                       REPLAY_MAGIC);
    long version = (long)replay_r_uint(&r, 2, "format version");
    replay_r_check(&r, version == REPLAY_FORMAT_VERSION, ERR_VERSION, "format version",
                   "is not the one this build reads (1)", version);
    out->format_version = (uint32_t)version;
    out->sim_version = (uint32_t)replay_r_uint(&r, 2, "simulation version");
    out->rig_digest = replay_r_uint(&r, 8, "rig digest");
    MatchOptions *o = &out->options;
    o->rounds_to_win = (int)replay_r_uint(&r, 1, "rounds to win");
    replay_r_check(&r, o->rounds_to_win >= 1 && o->rounds_to_win <= RULES_ROUNDS_TO_WIN_MAX,
                   ERR_RANGE, "rounds to win", "is outside [1, 3]", o->rounds_to_win);
    o->round_ticks = (int)replay_r_uint(&r, 2, "round ticks");
    replay_r_check(
        &r, o->round_ticks >= RULES_ROUND_MIN_TICKS && o->round_ticks <= RULES_ROUND_MAX_TICKS,
        ERR_RANGE, "round ticks", "is outside [60, 5940]", o->round_ticks);
    o->health = (int)replay_r_uint(&r, 2, "health");
    replay_r_check(&r, o->health >= 1 && o->health <= RULES_HEALTH_MAX, ERR_RANGE, "health",
                   "is outside [1, 10000]", o->health);
    o->seed = replay_r_uint(&r, 8, "seed");
    for (int f = 0; f < MATCH_FIGHTERS && !r.rc; f++) {
        long n = (long)replay_r_uint(&r, 1, "loadout size");
        if (!replay_r_check(&r, n <= MATCH_LOADOUT_MAX, ERR_RANGE, "loadout size",
                            "is more than 4 attacks", n))
            break;
        out->loadout[f].count = (int)n;
        for (long i = 0; i < n && !r.rc; i++)
            replay_r_attack(&r, &out->loadout[f].attack[i]);
    }
    long ticks = (long)replay_r_uint(&r, 4, "tick count");
    replay_r_check(&r, ticks <= MATCH_MAX_TICKS, ERR_RANGE, "tick count",
                   "is more than the longest match (30150)", ticks);
    long runs = (long)replay_r_uint(&r, 4, "run count");
    replay_r_check(&r, runs <= ticks && (runs > 0 || ticks == 0), ERR_INVALID, "run count",
                   "does not fit the tick count", runs);
    uint32_t t = 0;
    for (long k = 0; k < runs && !r.rc; k++) {
        uint8_t in[MATCH_FIGHTERS];
        size_t run_at = r.pos;
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            in[f] = (uint8_t)replay_r_uint(&r, 1, "input");
            replay_r_check(&r, (in[f] & ~INPUT_ALL) == 0, ERR_INVALID, "input",
                           "has bit 7 set (reserved)", in[f]);
        }
        /* Runs are as long as they can be: one spelling per input stream. */
        r.at = run_at;
        replay_r_check(&r, k == 0 || memcmp(in, out->input[t - 1], MATCH_FIGHTERS) != 0,
                       ERR_INVALID, "run", "repeats the inputs of the run before it", k);
        uint32_t n = replay_r_count(&r, "run length");
        if (!replay_r_check(&r, n >= 1 && n <= (uint32_t)ticks - t, ERR_INVALID, "run length",
                            "is 0 or runs past the tick count", (long)n))
            break;
        for (uint32_t i = 0; i < n; i++)
            memcpy(out->input[t + i], in, MATCH_FIGHTERS);
        t += n;
    }
    r.at = r.pos;
    replay_r_check(&r, (long)t == ticks, ERR_INVALID, "the runs add up to",
                   "ticks, not the tick count", (long)t);
    out->ticks = (uint32_t)ticks;
    long rounds = (long)replay_r_uint(&r, 1, "round count");
    replay_r_check(&r, rounds <= MATCH_MAX_ROUNDS, ERR_RANGE, "round count", "is more than 5",
                   rounds);
    for (long i = 0; i < rounds && !r.rc; i++) {
        MatchRound *m = &out->round[i];
        m->winner = (int8_t)replay_r_uint(&r, 1, "round winner");
        replay_r_check(&r, m->winner >= -1 && m->winner <= 1, ERR_INVALID, "round winner",
                       "is not -1, 0 or 1", m->winner);
        m->reason = (int32_t)replay_r_uint(&r, 1, "round end");
        replay_r_check(&r, m->reason >= MATCH_END_KO && m->reason <= MATCH_END_FORFEIT, ERR_INVALID,
                       "round end", "is not 0 (ko), 1 (time) or 2 (forfeit)", m->reason);
        m->tick = (uint32_t)replay_r_uint(&r, 4, "round end tick");
        replay_r_check(&r, m->tick < (uint32_t)ticks || (m->tick == 0 && ticks == 0), ERR_RANGE,
                       "round end tick", "is past the recorded ticks", (long)m->tick);
        for (int f = 0; f < MATCH_FIGHTERS; f++) {
            m->health[f] = (int32_t)replay_r_uint(&r, 2, "round health");
            replay_r_check(&r, m->health[f] <= o->health, ERR_RANGE, "round health",
                           "is more than the match's health", m->health[f]);
        }
    }
    out->round_count = (int)rounds;
    out->outcome = (int)replay_r_uint(&r, 1, "outcome");
    replay_r_check(&r, out->outcome >= REPLAY_FINISHED && out->outcome <= REPLAY_UNFINISHED,
                   ERR_INVALID, "outcome", "is not 0, 1 or 2", out->outcome);
    out->winner = (int8_t)replay_r_uint(&r, 1, "winner");
    replay_r_check(&r, out->winner >= -1 && out->winner <= 1, ERR_INVALID, "winner",
                   "is not -1, 0 or 1", out->winner);
    out->final_hash = replay_r_uint(&r, 8, "final hash");
    out->checkpoint_ticks = (int)replay_r_uint(&r, 2, "checkpoint spacing");
    replay_r_check(
        &r, out->checkpoint_ticks == 0 || out->checkpoint_ticks >= REPLAY_MIN_CHECKPOINT_TICKS,
        ERR_RANGE, "checkpoint spacing", "ticks is not 0 or at least 10", out->checkpoint_ticks);
    long checkpoints = (long)replay_r_uint(&r, 4, "checkpoint count");
    long want = out->checkpoint_ticks ? ticks / out->checkpoint_ticks : 0;
    replay_r_check(&r, checkpoints == want, ERR_INVALID, "checkpoint count",
                   "is not the tick count over the spacing", checkpoints);
    for (long i = 0; i < checkpoints && !r.rc; i++)
        out->checkpoint[i] = replay_r_uint(&r, 8, "checkpoint");
    out->checkpoint_count = (int)checkpoints;
    if (!r.rc && r.pos != len)
        r.rc = err_set(e, ERR_INVALID, "replay: offset %zu: %zu bytes after the end", r.pos,
                       len - r.pos);
    if (r.rc)
        memset(out, 0, sizeof *out);
    return r.rc;
}

/* ---- Re-simulating ---- */

static int replay_versions(const Replay *r, const Rig *rig, Err *e)
{
    uint64_t digest = rig_digest(rig);
    if (r->sim_version == RULES_SIM_VERSION && r->rig_digest == digest)
        return ERR_OK;
    return err_set(e, ERR_VERSION,
                   "replay was recorded under simulation version %u with rig digest %016llx, "
                   "this build has simulation version %d with rig digest %016llx",
                   (unsigned)r->sim_version, (unsigned long long)r->rig_digest, RULES_SIM_VERSION,
                   (unsigned long long)digest);
}

int replay_setup(const Replay *r, const Rig *rig, MatchSetup *setup, Err *e)
{
    int rc = replay_versions(r, rig, e);
    if (rc)
        return rc;
    /* The loadouts as recorded cannot be played under this rig: the replay
     * is malformed (not a divergence). Its names are anyone's bytes, so what
     * the message quotes of them is escaped. */
    if ((rc = match_setup(setup, rig, r->loadout, &r->options, e))) {
        if (e) {
            char shown[ERR_MSG_MAX];
            text_escape(e->msg, strlen(e->msg), shown, sizeof shown);
            err_set(e, ERR_INVALID, "replay is invalid: %s", shown);
        }
        return ERR_INVALID;
    }
    return ERR_OK;
}

int replay_verify(const Replay *r, const Rig *rig, ReplayCheck *out, Err *e)
{
    ReplayCheck check;
    memset(&check, 0, sizeof check);
    check.diverged_checkpoint = -1;
    check.winner = -1;
    MatchSetup setup;
    int rc = replay_setup(r, rig, &setup, e);
    if (rc) {
        if (out)
            *out = check;
        return rc;
    }
    MatchState st;
    match_start(&setup, &st);
    int next = 0;
    for (uint32_t t = 0; t < r->ticks; t++) {
        match_step(&setup, &st, r->input[t], NULL);
        if (r->checkpoint_ticks > 0 && (t + 1) % (uint32_t)r->checkpoint_ticks == 0 &&
            next < r->checkpoint_count && check.diverged_checkpoint < 0) {
            if (match_hash(&st) == r->checkpoint[next])
                check.agreed_tick = t + 1;
            else
                check.diverged_checkpoint = next;
            next++;
        }
    }
    check.ticks = r->ticks;
    check.hash = match_hash(&st);
    check.round_count = st.round_count;
    for (int i = 0; i < st.round_count; i++)
        check.round[i] = st.rounds[i];
    check.winner = st.phase == MATCH_OVER ? st.winner : -1;
    if (out)
        *out = check;
    if (check.diverged_checkpoint >= 0) {
        uint32_t at = (uint32_t)(check.diverged_checkpoint + 1) * (uint32_t)r->checkpoint_ticks;
        MatchState again;
        match_start(&setup, &again);
        for (uint32_t t = 0; t < at; t++)
            match_step(&setup, &again, r->input[t], NULL);
        return err_set(e, ERR_MISMATCH,
                       "replay diverges: the checkpoint at tick %u differs (recorded %016llx, "
                       "re-simulated %016llx); the last agreement is at tick %u",
                       (unsigned)at, (unsigned long long)r->checkpoint[check.diverged_checkpoint],
                       (unsigned long long)match_hash(&again), (unsigned)check.agreed_tick);
    }
    if (check.hash != r->final_hash)
        return err_set(e, ERR_MISMATCH,
                       "replay diverges: the final hash after %u ticks is %016llx, recorded "
                       "%016llx",
                       (unsigned)r->ticks, (unsigned long long)check.hash,
                       (unsigned long long)r->final_hash);
    if (check.round_count != r->round_count ||
        memcmp(check.round, r->round, sizeof(MatchRound) * (size_t)r->round_count) != 0)
        return err_set(e, ERR_MISMATCH,
                       "replay diverges: %d rounds re-simulated, their results differ from the "
                       "%d recorded",
                       check.round_count, r->round_count);
    if (r->outcome == REPLAY_FINISHED && (st.phase != MATCH_OVER || st.winner != r->winner))
        return err_set(e, ERR_MISMATCH,
                       "replay diverges: recorded as finished with winner %d, the re-simulation "
                       "%s",
                       r->winner, st.phase == MATCH_OVER ? "has another winner" : "is not over");
    return ERR_OK;
}
