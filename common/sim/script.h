/* script: the bot script language, compiled once and run one tick at a time.
 *
 * Server bots, fight-bot and the offline tools run the same interpreter: a
 * script is compiled into a ScriptProgram, and a ScriptBot (the running
 * script's whole state, a plain struct: copy it beside a MatchState to keep a
 * bot in step with a rollback) turns each tick's match state, seen from its
 * fighter's side, into that fighter's input byte. docs/bots.md is the
 * language's manual, with the stock scripts of data/bots/ as examples.
 *
 * One statement a line; `#` starts a comment; blocks close with `end`.
 *
 *   wait T | wait until COND              do nothing
 *   step forward|back T | ... until COND  hold a direction
 *   guard T | guard until COND            hold the guard
 *   attack N                              press slot N (1-4) as soon as the
 *                                         fighter can, and wait until the
 *                                         attack is over
 *   chain N M ...                         attack N, then link M, ... at the
 *                                         first tick each link can be pressed
 *                                         (a slot the loadout lacks is skipped)
 *   repeat K ... end                      the block K times
 *   loop ... end                          the block until the match ends
 *   if COND ... [else ...] end
 *   either [W] ... or [W] ... end         one branch at random, by weight
 *   on COND ... end                       a reaction (top level only): when
 *                                         COND becomes true, its block runs at
 *                                         once; then the script resumes (one
 *                                         that becomes true while another runs
 *                                         waits for it, if still true)
 *
 *   COND is ATOM [and ATOM]..., each ATOM optionally preceded by `not`:
 *     opponent STATE | self STATE   idle startup active recovery guard stagger
 *                                   ko, or attacking (startup or active)
 *     distance OP METRES            OP one of < <= > >=
 *     health OP N | opponent health OP N
 *     chance P                      true P percent of the times it is asked
 *
 * T and K are whole ticks or counts (1 to SCRIPT_MAX_COUNT); the script
 * starts over from its first statement when it runs off its end. Random
 * choices come from a PRNG in the ScriptBot, seeded explicitly.
 *
 * A script that does not compile gets "FILE:LINE: what is wrong". Nothing here
 * allocates; nothing here uses floats (distances are whole millimetres). A
 * ScriptProgram is about 45 KB (one per script, shared by every bot running
 * it; script_compile also uses about 40 KB of stack), a ScriptBot 592 bytes.
 */
#ifndef FIGHT_SCRIPT_H
#define FIGHT_SCRIPT_H

#include "base/err.h"
#include "sim/match.h"
#include "sim/sim_fp.h"

#include <stddef.h>
#include <stdint.h>

#define SCRIPT_MAX_TEXT 65536  /* bytes of source */
#define SCRIPT_MAX_LINE 256    /* bytes in one line */
#define SCRIPT_MAX_OPS 1024    /* compiled operations */
#define SCRIPT_MAX_CONDS 128   /* conditions (if, until, on) */
#define SCRIPT_MAX_ATOMS 4     /* atoms joined by `and` in one condition */
#define SCRIPT_MAX_REACTIONS 8 /* `on` blocks */
#define SCRIPT_MAX_REPEATS 64  /* `repeat` statements */
#define SCRIPT_MAX_DEPTH 16    /* blocks open at once */
#define SCRIPT_MAX_BRANCHES 8  /* branches of one `either` */
#define SCRIPT_MAX_COUNT 36000 /* the largest T or K: ten minutes of ticks */
/* Operations one tick may run before it must give an input (a loop of
 * statements that take no time cannot hang a match: the bot idles). */
#define SCRIPT_MAX_STEPS 256
/* Ticks an `attack` waits to see its attack start before pressing again (an
 * input lost on the way, or one the fighter could not take). */
#define SCRIPT_PRESS_TICKS 8

typedef struct ScriptAtom {
    int32_t kind;   /* what is asked */
    int32_t op;     /* the comparison, or a mask of FighterState bits */
    int32_t value;  /* the number compared with (millimetres, health, percent) */
    int32_t negate; /* `not` */
} ScriptAtom;

typedef struct ScriptCond {
    int32_t count;
    ScriptAtom atom[SCRIPT_MAX_ATOMS];
} ScriptCond;

typedef struct ScriptOp {
    int32_t code;
    int32_t a, b, c;               /* by code: ticks, a condition, a jump target, a counter */
    int32_t slot[RULES_CHAIN_MAX]; /* attack / chain: loadout slots 0-3 */
    int32_t line;                  /* source line, for messages */
} ScriptOp;

typedef struct ScriptProgram {
    int32_t op_count;
    ScriptOp op[SCRIPT_MAX_OPS];
    int32_t cond_count;
    ScriptCond cond[SCRIPT_MAX_CONDS];
    int32_t reaction_count;
    int32_t reaction_cond[SCRIPT_MAX_REACTIONS]; /* condition index */
    int32_t reaction_pc[SCRIPT_MAX_REACTIONS];   /* first op of its block */
    int32_t repeat_count;
    int32_t main_pc; /* first op of the main script */
} ScriptProgram;

/* Where one thread of the script is: the main script, or a reaction. */
typedef struct ScriptFrame {
    int32_t pc;
    int32_t ticks_left; /* of the timed statement at pc; -1 before it starts */
    int32_t phase;      /* attack and chain: how far along */
    int32_t link;       /* chain: the link being pressed */
    int32_t mark;       /* attack and chain: the fighter's attack count when pressed */
    int32_t waited;     /* ticks waited for the press to take */
    int32_t counter[SCRIPT_MAX_REPEATS];
} ScriptFrame;

typedef struct ScriptBot {
    uint64_t rng;          /* xorshift64* state, never 0 */
    int32_t reaction;      /* the reaction running, or -1 */
    uint32_t cond_was;     /* bit r: reaction r's condition held last tick */
    uint32_t pending;      /* bit r: it became true while another reaction ran */
    int32_t last_input;    /* the byte given last tick (presses need a release between) */
    int32_t round;         /* the round it is playing: a new round starts the script again */
    ScriptFrame main, act; /* act runs the reaction */
} ScriptBot;

/* Compiles source text (len bytes, need not be zero-terminated); source names
 * it in messages ("aggressive.bot:7: ..."). */
int script_compile(const char *text, size_t len, const char *source, ScriptProgram *out, Err *e);

/* A fresh bot at the script's start, its random choices seeded with seed. */
void script_bot_init(ScriptBot *bot, const ScriptProgram *prog, uint64_t seed);

/* One tick: reads st as fighter `side` sees it and returns that fighter's
 * input byte for the tick about to be stepped. */
uint8_t script_bot_tick(const ScriptProgram *prog, ScriptBot *bot, const MatchSetup *setup,
                        const MatchState *st, int side);

#endif
