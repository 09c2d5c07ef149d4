/* script: the bot script compiler and interpreter (see script.h; the
 * language is documented in docs/bots.md).
 *
 * The compiler reads a line at a time into a flat list of operations with
 * jumps: a block leaves a record on a stack until its `end` patches the
 * jumps into and out of it. Reactions (`on`) are compiled into their own list
 * and appended after the main script, their jumps moved with them. The
 * interpreter runs operations that take no time (jumps, conditions, random
 * choices) until one gives the tick's input; a frame keeps where the main
 * script is while a reaction runs.
 */
#include "sim/script.h"

#include "sim/hash.h"
#include "sim/input.h"
#include "base/text.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

enum {
    OP_WAIT = 1,    /* a ticks (or -1 with b a condition): nothing */
    OP_STEP,        /* the same, holding a direction: c = +1 forward, -1 back */
    OP_GUARD,       /* the same, holding the guard */
    OP_ATTACK,      /* a slots in slot[]: the attack and its links */
    OP_REPEAT,      /* b = counter: counter = a */
    OP_REPEAT_NEXT, /* b = counter: if --counter > 0 jump c */
    OP_JUMP,        /* jump c */
    OP_IF,          /* if not condition b, jump c */
    OP_EITHER,      /* a = total weight, c = the first BRANCH */
    OP_BRANCH,      /* a = weight, c = the next BRANCH or -1; its block follows */
    OP_REACTION_END,
    OP_SCRIPT_END /* the main script starts over */
};

enum {
    ATOM_OPPONENT_STATE = 1, /* op = mask of FighterState bits */
    ATOM_SELF_STATE,
    ATOM_DISTANCE, /* op = comparison, value = millimetres */
    ATOM_HEALTH,
    ATOM_OPPONENT_HEALTH,
    ATOM_CHANCE /* value = percent */
};

enum { CMP_LT = 1, CMP_LE, CMP_GT, CMP_GE };

enum { BLOCK_REPEAT = 1, BLOCK_LOOP, BLOCK_IF, BLOCK_ELSE, BLOCK_EITHER, BLOCK_ON };

#define SCRIPT_MAX_TOKENS 16

typedef struct ScriptBlock {
    int kind, line;
    int start;  /* REPEAT, LOOP: the body's first op */
    int patch;  /* IF: the IF op; ELSE: the JUMP over the else block; EITHER: the BRANCH */
    int either; /* EITHER: the EITHER op */
    int jumps[SCRIPT_MAX_BRANCHES]; /* EITHER: each branch's JUMP to the end */
    int branches;
    int ops_at_open; /* ops in the list when the block (or its branch) opened */
    int reaction;    /* ON: its index */
} ScriptBlock;

typedef struct ScriptCompiler {
    ScriptProgram *p;
    const char *source;
    int line;
    Err *e;
    ScriptOp react[SCRIPT_MAX_OPS]; /* reactions' ops, appended at the end */
    int react_count;
    int in_reaction; /* compiling into react[] */
    ScriptBlock block[SCRIPT_MAX_DEPTH];
    int depth;
    char *tok[SCRIPT_MAX_TOKENS];
    int ntok;
} ScriptCompiler;

static int script_fail(ScriptCompiler *c, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Every compile error quotes the script's own words through here: escaped
 * (text_escape), since a script's bytes are anyone's, not only UTF-8. */
static int script_fail(ScriptCompiler *c, int code, const char *fmt, ...)
{
    char msg[ERR_MSG_MAX], shown[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    text_escape(msg, strlen(msg), shown, sizeof shown);
    return err_set(c->e, code, "%s:%d: %s", c->source, c->line, shown);
}

static int script_count(const ScriptCompiler *c)
{
    return c->in_reaction ? c->react_count : c->p->op_count;
}

static ScriptOp *script_op_at(ScriptCompiler *c, int i)
{
    return c->in_reaction ? &c->react[i] : &c->p->op[i];
}

/* A new operation in the list being compiled, or NULL (with the error) when
 * the program is full. */
static ScriptOp *script_emit(ScriptCompiler *c, int code, int *index)
{
    int n = script_count(c);
    if (c->p->op_count + c->react_count >= SCRIPT_MAX_OPS - 1) {
        script_fail(c, ERR_LIMIT, "the script is too long: more than %d operations",
                    SCRIPT_MAX_OPS);
        return NULL;
    }
    ScriptOp *op = script_op_at(c, n);
    memset(op, 0, sizeof *op);
    op->code = code;
    op->a = op->b = op->c = -1;
    op->line = c->line;
    if (c->in_reaction)
        c->react_count++;
    else
        c->p->op_count++;
    if (index)
        *index = n;
    return op;
}

/* ---- Numbers ---- */

/* A whole number in [lo, hi]. */
static int script_int(ScriptCompiler *c, const char *tok, const char *what, long lo, long hi,
                      int32_t *out)
{
    long v = 0;
    if (!tok[0])
        return script_fail(c, ERR_INVALID, "%s: expected a whole number", what);
    for (const char *p = tok; *p; p++) {
        if (*p < '0' || *p > '9') {
            char msg[96];
            snprintf(msg, sizeof msg, "%s: \"%.32s\" is not a whole number", what, tok);
            return script_fail(c, ERR_INVALID, "%s", msg);
        }
        v = v * 10 + (*p - '0');
        if (v > hi)
            break;
    }
    if (v < lo || v > hi) {
        char msg[96];
        snprintf(msg, sizeof msg, "%s: %.32s is outside [%ld, %ld]", what, tok, lo, hi);
        return script_fail(c, ERR_RANGE, "%s", msg);
    }
    *out = (int32_t)v;
    return ERR_OK;
}

/* Metres with at most three decimals, as whole millimetres in [0, 10 m]. */
static int script_metres(ScriptCompiler *c, const char *tok, int32_t *mm)
{
    long whole = 0, frac = 0;
    int decimals = 0, digits = 0;
    const char *p = tok;
    for (; *p >= '0' && *p <= '9'; p++, digits++)
        whole = whole < 100 ? whole * 10 + (*p - '0') : 100;
    if (*p == '.') {
        for (p++; *p >= '0' && *p <= '9'; p++, digits++) {
            if (++decimals > 3) {
                char msg[96];
                snprintf(msg, sizeof msg, "distance: %.32s has more than three decimals", tok);
                return script_fail(c, ERR_INVALID, "%s", msg);
            }
            frac = frac * 10 + (*p - '0');
        }
    }
    if (*p || digits == 0) {
        char msg[96];
        snprintf(msg, sizeof msg, "distance: \"%.32s\" is not a number of metres", tok);
        return script_fail(c, ERR_INVALID, "%s", msg);
    }
    while (decimals++ < 3)
        frac *= 10;
    long v = whole * 1000 + frac;
    if (v > 10000) {
        char msg[96];
        snprintf(msg, sizeof msg, "distance: %.32s m is more than 10 m", tok);
        return script_fail(c, ERR_RANGE, "%s", msg);
    }
    *mm = (int32_t)v;
    return ERR_OK;
}

/* ---- Conditions ---- */

static int script_state_mask(const char *tok)
{
    static const char *const names[FIGHTER_STATES] = {"idle",  "startup", "active", "recovery",
                                                      "guard", "stagger", "ko"};
    for (int s = 0; s < FIGHTER_STATES; s++)
        if (strcmp(tok, names[s]) == 0)
            return 1 << s;
    if (strcmp(tok, "attacking") == 0)
        return (1 << FIGHTER_STARTUP) | (1 << FIGHTER_ACTIVE);
    return 0;
}

static int script_cmp(const char *tok)
{
    if (strcmp(tok, "<") == 0)
        return CMP_LT;
    if (strcmp(tok, "<=") == 0)
        return CMP_LE;
    if (strcmp(tok, ">") == 0)
        return CMP_GT;
    if (strcmp(tok, ">=") == 0)
        return CMP_GE;
    return 0;
}

/* The condition in tokens [from, ntok); its index in *cond. */
static int script_cond(ScriptCompiler *c, int from, int32_t *cond)
{
    ScriptProgram *p = c->p;
    if (p->cond_count >= SCRIPT_MAX_CONDS)
        return script_fail(c, ERR_LIMIT, "more than %d conditions", SCRIPT_MAX_CONDS);
    ScriptCond *sc = &p->cond[p->cond_count];
    memset(sc, 0, sizeof *sc);
    int i = from;
    if (i >= c->ntok)
        return script_fail(c, ERR_INVALID, "expected a condition after \"%s\"", c->tok[i - 1]);
    for (;;) {
        if (sc->count >= SCRIPT_MAX_ATOMS)
            return script_fail(c, ERR_LIMIT, "a condition joins at most %d tests with and",
                               SCRIPT_MAX_ATOMS);
        ScriptAtom *a = &sc->atom[sc->count++];
        if (i < c->ntok && strcmp(c->tok[i], "not") == 0) {
            a->negate = 1;
            i++;
        }
        if (i >= c->ntok)
            return script_fail(c, ERR_INVALID, "expected a test after \"%s\"", c->tok[i - 1]);
        const char *w = c->tok[i++];
        int rc;
        if (strcmp(w, "opponent") == 0 || strcmp(w, "self") == 0) {
            int opp = w[0] == 'o';
            if (i >= c->ntok)
                return script_fail(c, ERR_INVALID,
                                   "%s: expected a state (idle, startup, active, recovery, guard, "
                                   "stagger, ko, attacking) or health",
                                   w);
            if (strcmp(c->tok[i], "health") == 0) {
                i++;
                a->kind = opp ? ATOM_OPPONENT_HEALTH : ATOM_HEALTH;
                goto compare;
            }
            a->kind = opp ? ATOM_OPPONENT_STATE : ATOM_SELF_STATE;
            a->op = script_state_mask(c->tok[i]);
            if (!a->op) {
                char msg[160];
                snprintf(msg, sizeof msg,
                         "%s: \"%.32s\" is not a state (idle, startup, active, recovery, guard, "
                         "stagger, ko, attacking) or health",
                         w, c->tok[i]);
                return script_fail(c, ERR_INVALID, "%s", msg);
            }
            i++;
        } else if (strcmp(w, "distance") == 0 || strcmp(w, "health") == 0) {
            a->kind = w[0] == 'd' ? ATOM_DISTANCE : ATOM_HEALTH;
        compare:
            if (i >= c->ntok || !(a->op = script_cmp(c->tok[i])))
                return script_fail(c, ERR_INVALID, "%s: expected <, <=, > or >= and a number",
                                   a->kind == ATOM_DISTANCE ? "distance" : "health");
            i++;
            if (i >= c->ntok)
                return script_fail(c, ERR_INVALID, "%s: expected a number",
                                   a->kind == ATOM_DISTANCE ? "distance" : "health");
            rc = a->kind == ATOM_DISTANCE
                     ? script_metres(c, c->tok[i], &a->value)
                     : script_int(c, c->tok[i], "health", 0, RULES_HEALTH_MAX, &a->value);
            if (rc)
                return rc;
            i++;
        } else if (strcmp(w, "chance") == 0) {
            a->kind = ATOM_CHANCE;
            if (i >= c->ntok)
                return script_fail(c, ERR_INVALID, "chance: expected a percentage");
            if ((rc = script_int(c, c->tok[i++], "chance", 0, 100, &a->value)))
                return rc;
        } else {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "\"%.32s\" is not a test (opponent, self, distance, health, chance)", w);
            return script_fail(c, ERR_INVALID, "%s", msg);
        }
        if (i == c->ntok)
            break;
        if (strcmp(c->tok[i], "and") != 0) {
            char msg[96];
            snprintf(msg, sizeof msg, "expected \"and\" or the end of the line, found \"%.32s\"",
                     c->tok[i]);
            return script_fail(c, ERR_INVALID, "%s", msg);
        }
        i++;
    }
    *cond = p->cond_count++;
    return ERR_OK;
}

/* ---- Statements ---- */

static int script_no_more(ScriptCompiler *c, int from)
{
    if (from < c->ntok) {
        char msg[96];
        snprintf(msg, sizeof msg, "%s: unexpected \"%.32s\"", c->tok[0], c->tok[from]);
        return script_fail(c, ERR_INVALID, "%s", msg);
    }
    return ERR_OK;
}

/* wait / step DIR / guard: T, or until COND. */
static int script_timed(ScriptCompiler *c, int code, int at, int dir)
{
    ScriptOp *op = script_emit(c, code, NULL);
    if (!op)
        return c->e ? c->e->code : ERR_LIMIT;
    op->c = dir;
    if (at >= c->ntok)
        return script_fail(c, ERR_INVALID, "%s: expected a number of ticks or until", c->tok[0]);
    if (strcmp(c->tok[at], "until") == 0) {
        op->a = -1;
        return script_cond(c, at + 1, &op->b);
    }
    int rc = script_int(c, c->tok[at], c->tok[0], 1, SCRIPT_MAX_COUNT, &op->a);
    return rc ? rc : script_no_more(c, at + 1);
}

static int script_attack(ScriptCompiler *c, int chain)
{
    int n = c->ntok - 1;
    if (!chain && n != 1)
        return script_fail(c, ERR_INVALID, "attack: expected one slot (1 to 4)");
    if (chain && (n < 2 || n > RULES_CHAIN_MAX))
        return script_fail(c, ERR_INVALID, "chain: expected 2 to %d slots (1 to 4)",
                           RULES_CHAIN_MAX);
    ScriptOp *op = script_emit(c, OP_ATTACK, NULL);
    if (!op)
        return ERR_LIMIT;
    op->a = n;
    for (int k = 0; k < n; k++) {
        int32_t slot;
        int rc =
            script_int(c, c->tok[1 + k], chain ? "chain" : "attack", 1, MATCH_LOADOUT_MAX, &slot);
        if (rc)
            return rc;
        op->slot[k] = slot - 1;
    }
    return ERR_OK;
}

static ScriptBlock *script_open(ScriptCompiler *c, int kind)
{
    if (c->depth >= SCRIPT_MAX_DEPTH) {
        script_fail(c, ERR_LIMIT, "blocks nested more than %d deep", SCRIPT_MAX_DEPTH);
        return NULL;
    }
    ScriptBlock *b = &c->block[c->depth++];
    memset(b, 0, sizeof *b);
    b->kind = kind;
    b->line = c->line;
    b->ops_at_open = script_count(c);
    return b;
}

static const char *script_block_name(int kind)
{
    switch (kind) {
    case BLOCK_REPEAT: return "repeat";
    case BLOCK_LOOP: return "loop";
    case BLOCK_IF: return "if";
    case BLOCK_ELSE: return "else";
    case BLOCK_EITHER: return "either";
    default: return "on";
    }
}

/* A block (or an either's branch, or an if's half) with nothing in it. */
static int script_empty(ScriptCompiler *c, const ScriptBlock *b)
{
    if (script_count(c) > b->ops_at_open)
        return ERR_OK;
    char msg[96];
    snprintf(msg, sizeof msg, "the %s block opened at line %d is empty", script_block_name(b->kind),
             b->line);
    return script_fail(c, ERR_INVALID, "%s", msg);
}

static int script_end(ScriptCompiler *c)
{
    if (c->depth == 0)
        return script_fail(c, ERR_INVALID, "end without a block to close");
    ScriptBlock *b = &c->block[c->depth - 1];
    int rc = script_empty(c, b);
    if (rc)
        return rc;
    int at;
    ScriptOp *op;
    switch (b->kind) {
    case BLOCK_REPEAT:
        if (!(op = script_emit(c, OP_REPEAT_NEXT, NULL)))
            return ERR_LIMIT;
        op->b = script_op_at(c, b->start - 1)->b;
        op->c = b->start;
        break;
    case BLOCK_LOOP:
        if (!(op = script_emit(c, OP_JUMP, NULL)))
            return ERR_LIMIT;
        op->c = b->start;
        break;
    case BLOCK_IF: script_op_at(c, b->patch)->c = script_count(c); break;
    case BLOCK_ELSE: script_op_at(c, b->patch)->c = script_count(c); break;
    case BLOCK_EITHER:
        if (!(op = script_emit(c, OP_JUMP, &at)))
            return ERR_LIMIT;
        b->jumps[b->branches - 1] = at;
        for (int k = 0; k < b->branches; k++)
            script_op_at(c, b->jumps[k])->c = script_count(c);
        break;
    default:
        if (!script_emit(c, OP_REACTION_END, NULL))
            return ERR_LIMIT;
        c->in_reaction = 0;
        break;
    }
    c->depth--;
    return ERR_OK;
}

static int script_statement(ScriptCompiler *c)
{
    const char *w = c->tok[0];
    int rc, at;
    ScriptOp *op;
    ScriptBlock *b;
    if (strcmp(w, "wait") == 0)
        return script_timed(c, OP_WAIT, 1, 0);
    if (strcmp(w, "guard") == 0)
        return script_timed(c, OP_GUARD, 1, 0);
    if (strcmp(w, "step") == 0) {
        int dir = c->ntok > 1 && strcmp(c->tok[1], "forward") == 0
                      ? 1
                      : (c->ntok > 1 && strcmp(c->tok[1], "back") == 0 ? -1 : 0);
        if (!dir)
            return script_fail(c, ERR_INVALID, "step: expected forward or back");
        return script_timed(c, OP_STEP, 2, dir);
    }
    if (strcmp(w, "attack") == 0 || strcmp(w, "chain") == 0)
        return script_attack(c, w[0] == 'c');
    if (strcmp(w, "repeat") == 0) {
        if (c->ntok != 2)
            return script_fail(c, ERR_INVALID, "repeat: expected a count");
        if (c->p->repeat_count >= SCRIPT_MAX_REPEATS)
            return script_fail(c, ERR_LIMIT, "more than %d repeat statements", SCRIPT_MAX_REPEATS);
        if (!(op = script_emit(c, OP_REPEAT, NULL)))
            return ERR_LIMIT;
        if ((rc = script_int(c, c->tok[1], "repeat", 1, SCRIPT_MAX_COUNT, &op->a)))
            return rc;
        op->b = c->p->repeat_count++;
        if (!(b = script_open(c, BLOCK_REPEAT)))
            return ERR_LIMIT;
        b->start = script_count(c);
        return ERR_OK;
    }
    if (strcmp(w, "loop") == 0) {
        if ((rc = script_no_more(c, 1)) || !(b = script_open(c, BLOCK_LOOP)))
            return rc ? rc : ERR_LIMIT;
        b->start = script_count(c);
        return ERR_OK;
    }
    if (strcmp(w, "if") == 0) {
        if (!(op = script_emit(c, OP_IF, &at)))
            return ERR_LIMIT;
        if ((rc = script_cond(c, 1, &op->b)))
            return rc;
        if (!(b = script_open(c, BLOCK_IF)))
            return ERR_LIMIT;
        b->patch = at;
        return ERR_OK;
    }
    if (strcmp(w, "else") == 0) {
        if ((rc = script_no_more(c, 1)))
            return rc;
        b = c->depth ? &c->block[c->depth - 1] : NULL;
        if (!b || b->kind != BLOCK_IF)
            return script_fail(c, ERR_INVALID, "else without an if");
        if ((rc = script_empty(c, b)))
            return rc;
        if (!(op = script_emit(c, OP_JUMP, &at)))
            return ERR_LIMIT;
        script_op_at(c, b->patch)->c = script_count(c);
        b->kind = BLOCK_ELSE;
        b->patch = at;
        b->ops_at_open = script_count(c);
        return ERR_OK;
    }
    if (strcmp(w, "either") == 0 || strcmp(w, "or") == 0) {
        int32_t weight = 1;
        if (c->ntok > 2)
            return script_fail(c, ERR_INVALID, "%s: expected at most a weight", w);
        if (c->ntok == 2 && (rc = script_int(c, c->tok[1], w, 1, 1000, &weight)))
            return rc;
        if (w[0] == 'e') {
            if (!(op = script_emit(c, OP_EITHER, &at)))
                return ERR_LIMIT;
            op->a = 0;
            if (!(b = script_open(c, BLOCK_EITHER)))
                return ERR_LIMIT;
            b->either = at;
        } else {
            b = c->depth ? &c->block[c->depth - 1] : NULL;
            if (!b || b->kind != BLOCK_EITHER)
                return script_fail(c, ERR_INVALID, "or without an either");
            if ((rc = script_empty(c, b)))
                return rc;
            if (b->branches >= SCRIPT_MAX_BRANCHES)
                return script_fail(c, ERR_LIMIT, "either: more than %d branches",
                                   SCRIPT_MAX_BRANCHES);
            if (!(op = script_emit(c, OP_JUMP, &at)))
                return ERR_LIMIT;
            b->jumps[b->branches - 1] = at;
        }
        ScriptOp *branch = script_emit(c, OP_BRANCH, &at);
        if (!branch)
            return ERR_LIMIT;
        branch->a = weight;
        if (b->branches == 0)
            script_op_at(c, b->either)->c = at;
        else
            script_op_at(c, b->patch)->c = at;
        script_op_at(c, b->either)->a += weight;
        b->patch = at;
        b->branches++;
        b->ops_at_open = script_count(c);
        return ERR_OK;
    }
    if (strcmp(w, "on") == 0) {
        if (c->depth > 0)
            return script_fail(c, ERR_INVALID, "on: a reaction must be at the top level");
        if (c->p->reaction_count >= SCRIPT_MAX_REACTIONS)
            return script_fail(c, ERR_LIMIT, "more than %d reactions", SCRIPT_MAX_REACTIONS);
        int r = c->p->reaction_count;
        if ((rc = script_cond(c, 1, &c->p->reaction_cond[r])))
            return rc;
        c->in_reaction = 1;
        c->p->reaction_pc[r] = c->react_count; /* moved when appended */
        c->p->reaction_count++;
        if (!(b = script_open(c, BLOCK_ON)))
            return ERR_LIMIT;
        b->reaction = r;
        return ERR_OK;
    }
    if (strcmp(w, "end") == 0) {
        if ((rc = script_no_more(c, 1)))
            return rc;
        return script_end(c);
    }
    char msg[200];
    snprintf(msg, sizeof msg,
             "unknown statement \"%.32s\" (expected wait, step, guard, attack, chain, repeat, "
             "loop, if, else, either, or, on, end)",
             w);
    return script_fail(c, ERR_INVALID, "%s", msg);
}

/* Splits line into tokens at spaces and tabs, up to a `#`. */
static int script_tokens(ScriptCompiler *c, char *line)
{
    c->ntok = 0;
    for (char *p = line; *p;) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (!*p || *p == '#')
            break;
        if (c->ntok >= SCRIPT_MAX_TOKENS)
            return script_fail(c, ERR_LIMIT, "more than %d words on a line", SCRIPT_MAX_TOKENS);
        c->tok[c->ntok++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '#')
            p++;
        if (*p == '#') {
            *p = '\0';
            break;
        }
        if (*p)
            *p++ = '\0';
    }
    return ERR_OK;
}

int script_compile(const char *text, size_t len, const char *source, ScriptProgram *out, Err *e)
{
    ScriptCompiler c; /* about 40 KB (the reactions' ops), on the caller's stack */
    memset(out, 0, sizeof *out);
    memset(&c, 0, sizeof c);
    c.p = out;
    c.source = source;
    c.e = e;
    if (len > SCRIPT_MAX_TEXT)
        return err_set(e, ERR_LIMIT, "%s: %zu bytes is more than the limit of %d", source, len,
                       SCRIPT_MAX_TEXT);
    size_t i = 0;
    int rc = ERR_OK;
    while (i < len && !rc) {
        c.line++;
        char line[SCRIPT_MAX_LINE + 1];
        size_t n = 0;
        for (; i < len && text[i] != '\n'; i++) {
            unsigned char ch = (unsigned char)text[i];
            if (n >= SCRIPT_MAX_LINE) {
                rc =
                    script_fail(&c, ERR_LIMIT, "the line is longer than %d bytes", SCRIPT_MAX_LINE);
                break;
            }
            if ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7F) {
                rc = script_fail(&c, ERR_INVALID, "control character 0x%02x is not allowed", ch);
                break;
            }
            line[n++] = (char)ch;
        }
        if (rc)
            break;
        i++; /* the newline */
        line[n] = '\0';
        if ((rc = script_tokens(&c, line)) || c.ntok == 0)
            continue;
        rc = script_statement(&c);
    }
    if (!rc && c.depth > 0) {
        const ScriptBlock *b = &c.block[c.depth - 1];
        char msg[96];
        snprintf(msg, sizeof msg, "the %s block opened at line %d has no end",
                 script_block_name(b->kind), b->line);
        rc = err_set(e, ERR_INVALID, "%s:%d: %s", source, c.line, msg);
    }
    if (!rc && !script_emit(&c, OP_SCRIPT_END, NULL))
        rc = ERR_LIMIT;
    if (rc) {
        memset(out, 0, sizeof *out);
        return rc;
    }
    /* The reactions after the main script, their jumps moved with them. */
    int base = out->op_count;
    for (int k = 0; k < c.react_count; k++) {
        ScriptOp op = c.react[k];
        if (op.code == OP_JUMP || op.code == OP_IF || op.code == OP_REPEAT_NEXT ||
            op.code == OP_EITHER || (op.code == OP_BRANCH && op.c >= 0))
            op.c += base;
        out->op[out->op_count++] = op;
    }
    for (int r = 0; r < out->reaction_count; r++)
        out->reaction_pc[r] += base;
    out->main_pc = 0;
    return ERR_OK;
}

/* ---- Running ---- */

static uint64_t script_random(ScriptBot *bot)
{
    bot->rng ^= bot->rng >> 12;
    bot->rng ^= bot->rng << 25;
    bot->rng ^= bot->rng >> 27;
    return bot->rng * 2685821657736338717ull;
}

/* Uniform in [0, n), n > 0 (the top bits, so no modulo bias worth a name). */
static int32_t script_below(ScriptBot *bot, int32_t n)
{
    return (int32_t)(((script_random(bot) >> 32) * (uint64_t)n) >> 32);
}

static void script_frame_reset(ScriptFrame *f, int pc)
{
    memset(f, 0, sizeof *f);
    f->pc = pc;
    f->ticks_left = -1;
}

void script_bot_init(ScriptBot *bot, const ScriptProgram *prog, uint64_t seed)
{
    memset(bot, 0, sizeof *bot);
    /* xorshift64* must not start at 0; the seed is spread first. */
    bot->rng = hash_mix(seed);
    if (bot->rng == 0)
        bot->rng = HASH_FNV_OFFSET;
    bot->reaction = -1;
    bot->round = -1;
    script_frame_reset(&bot->main, prog->main_pc);
    script_frame_reset(&bot->act, prog->main_pc);
}

static int script_compare(int32_t a, int op, int32_t b)
{
    switch (op) {
    case CMP_LT: return a < b;
    case CMP_LE: return a <= b;
    case CMP_GT: return a > b;
    default: return a >= b;
    }
}

typedef struct ScriptView {
    const Fighter *self, *other;
    int32_t distance_mm;
    int slots; /* attacks in the bot's loadout */
} ScriptView;

static int script_test(ScriptBot *bot, const ScriptCond *cond, const ScriptView *v)
{
    /* Every atom is asked every time (a chance draws even when an earlier
     * one failed), so the random stream does not depend on the others. */
    int all = 1;
    for (int k = 0; k < cond->count; k++) {
        const ScriptAtom *a = &cond->atom[k];
        int r;
        switch (a->kind) {
        case ATOM_OPPONENT_STATE: r = (a->op >> v->other->state) & 1; break;
        case ATOM_SELF_STATE: r = (a->op >> v->self->state) & 1; break;
        case ATOM_DISTANCE: r = script_compare(v->distance_mm, a->op, a->value); break;
        case ATOM_HEALTH: r = script_compare(v->self->health, a->op, a->value); break;
        case ATOM_OPPONENT_HEALTH: r = script_compare(v->other->health, a->op, a->value); break;
        default: r = script_below(bot, 100) < a->value; break;
        }
        all &= r != a->negate;
    }
    return all;
}

/* The fighter may start an attack now. */
static int script_can_attack(const Fighter *f)
{
    return f->state == FIGHTER_IDLE || f->state == FIGHTER_GUARD;
}

static int script_in_attack(const Fighter *f)
{
    return f->state == FIGHTER_STARTUP || f->state == FIGHTER_ACTIVE ||
           f->state == FIGHTER_RECOVERY;
}

/* The fighter would take a link pressed now. */
static int script_can_link(const Fighter *f)
{
    if (f->chain + 1 >= RULES_CHAIN_MAX)
        return 0;
    return f->state == FIGHTER_RECOVERY ||
           (f->state == FIGHTER_ACTIVE &&
            f->state_tick >= f->state_ticks - RULES_CHAIN_WINDOW_TICKS);
}

/* A press of slot, or a release first when it was held last tick. */
static int script_press(ScriptBot *bot, int slot, int *input)
{
    if (bot->last_input & INPUT_SLOT(slot)) {
        *input = 0;
        return 0;
    }
    *input = INPUT_SLOT(slot);
    return 1;
}

/* The attack statement, one tick: 1 and *input when it gives this tick's
 * input, 0 when it is done. */
static int script_attack_tick(ScriptBot *bot, ScriptFrame *fr, const ScriptOp *op,
                              const ScriptView *v, int *input)
{
    const Fighter *me = v->self;
    *input = 0;
    for (;;) {
        switch (fr->phase) {
        case 0: /* the first press, as soon as the fighter can take it */
            if (op->slot[0] >= v->slots)
                return 0; /* the loadout has no such slot: nothing to do */
            if (!script_can_attack(me))
                return 1;
            if (script_press(bot, op->slot[0], input)) {
                fr->phase = 1;
                fr->mark = me->attacks;
                fr->waited = 0;
                fr->link = 1;
            }
            return 1;
        case 1: /* pressed: until it starts */
        case 3: /* a link pressed: until it starts */
            if (me->attacks > fr->mark) {
                if (fr->phase == 3)
                    fr->link++;
                fr->phase = 2;
                continue;
            }
            if (fr->phase == 3 && !script_in_attack(me))
                return 0; /* the attack ended without the link: done */
            if (++fr->waited >= SCRIPT_PRESS_TICKS)
                fr->phase = fr->phase == 1 ? 0 : 2; /* lost: press again */
            return 1;
        default: /* in the attack: the next link when it can be pressed */
            if (!script_in_attack(me))
                return 0;
            if (fr->link < op->a && op->slot[fr->link] >= v->slots)
                fr->link = op->a; /* a link the loadout does not have ends the chain */
            if (fr->link < op->a && script_can_link(me)) {
                if (script_press(bot, op->slot[fr->link], input)) {
                    fr->phase = 3;
                    fr->mark = me->attacks;
                    fr->waited = 0;
                }
            }
            return 1;
        }
    }
}

/* Runs frame fr until an operation gives the tick's input (1) or the frame's
 * reaction ends (0). */
static int script_run(const ScriptProgram *prog, ScriptBot *bot, ScriptFrame *fr,
                      const ScriptView *v, int *input, int *budget)
{
    while ((*budget)-- > 0) {
        if (fr->pc < 0 || fr->pc >= prog->op_count) {
            script_frame_reset(fr, prog->main_pc);
            continue;
        }
        const ScriptOp *op = &prog->op[fr->pc];
        switch (op->code) {
        case OP_WAIT:
        case OP_STEP:
        case OP_GUARD: {
            int held = op->code == OP_GUARD
                           ? INPUT_GUARD
                           : (op->code == OP_STEP ? (op->c > 0 ? INPUT_FORWARD : INPUT_BACK) : 0);
            if (op->a < 0) {
                if (script_test(bot, &prog->cond[op->b], v)) {
                    fr->pc++;
                    continue;
                }
                *input = held;
                return 1;
            }
            if (fr->ticks_left < 0)
                fr->ticks_left = op->a;
            if (fr->ticks_left == 0) {
                fr->ticks_left = -1;
                fr->pc++;
                continue;
            }
            fr->ticks_left--;
            *input = held;
            return 1;
        }
        case OP_ATTACK:
            if (script_attack_tick(bot, fr, op, v, input))
                return 1;
            fr->phase = 0;
            fr->pc++;
            continue;
        case OP_REPEAT:
            fr->counter[op->b] = op->a;
            fr->pc++;
            continue;
        case OP_REPEAT_NEXT: fr->pc = --fr->counter[op->b] > 0 ? op->c : fr->pc + 1; continue;
        case OP_JUMP: fr->pc = op->c; continue;
        case OP_IF: fr->pc = script_test(bot, &prog->cond[op->b], v) ? fr->pc + 1 : op->c; continue;
        case OP_EITHER: {
            int32_t r = script_below(bot, op->a), at = op->c;
            while (at >= 0 && r >= prog->op[at].a) {
                r -= prog->op[at].a;
                at = prog->op[at].c;
            }
            fr->pc = at >= 0 ? at + 1 : fr->pc + 1;
            continue;
        }
        case OP_BRANCH: fr->pc++; continue;
        case OP_REACTION_END: return 0;
        default: /* OP_SCRIPT_END: from the top */ script_frame_reset(fr, prog->main_pc); continue;
        }
    }
    *input = 0; /* out of steps this tick: a loop that takes no time idles */
    return 1;
}

uint8_t script_bot_tick(const ScriptProgram *prog, ScriptBot *bot, const MatchSetup *setup,
                        const MatchState *st, int side)
{
    ScriptView v = {&st->fighter[side], &st->fighter[1 - side], match_distance_mm(st),
                    setup->loadout_count[side]};
    if (bot->round != st->round) {
        /* Each round starts the script afresh (its random stream goes on). */
        bot->round = st->round;
        bot->reaction = -1;
        bot->cond_was = 0;
        bot->pending = 0;
        script_frame_reset(&bot->main, prog->main_pc);
    }
    uint32_t now = 0;
    for (int r = 0; r < prog->reaction_count; r++)
        if (script_test(bot, &prog->cond[prog->reaction_cond[r]], &v))
            now |= 1u << r;
    bot->pending = (bot->pending | (now & ~bot->cond_was)) & now;
    bot->cond_was = now;
    int input = 0, budget = SCRIPT_MAX_STEPS;
    for (;;) {
        if (bot->reaction < 0 && bot->pending) {
            int r = 0;
            while (!((bot->pending >> r) & 1))
                r++;
            bot->pending &= ~(1u << r);
            bot->reaction = r;
            script_frame_reset(&bot->act, prog->reaction_pc[r]);
        }
        if (bot->reaction < 0) {
            script_run(prog, bot, &bot->main, &v, &input, &budget);
            break;
        }
        if (script_run(prog, bot, &bot->act, &v, &input, &budget))
            break;
        bot->reaction = -1; /* ended: the next pending one, or the main script */
    }
    bot->last_input = input;
    return (uint8_t)input;
}
