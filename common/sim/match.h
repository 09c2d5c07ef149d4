/* match: the fight, tick by tick.
 *
 * Two fighters on one line, each with a loadout of up to four attacks, fight
 * rounds at a fixed RULES_TICK_HZ. A match is two plain structs:
 *
 *   MatchSetup  what does not change: the rig, the options, both loadouts as
 *               the simulation plays them. Made once by match_setup; the
 *               server, a predicting client and a replay all build the same
 *               one from the same inputs. About 6.5 KB; no pointers.
 *   MatchState  everything that changes: the tick, the round, both fighters.
 *               Only 32-bit fields, no pointers: copy it with `=` or memcpy
 *               (rollback: copy, step ahead, compare hashes, step again from
 *               the server's copy), hash it (match_hash, every tick if you
 *               like), serialise it (match_serialize: its words little-endian).
 *
 * match_step advances one tick with one input byte per fighter (input.h) and
 * reports what happened in that tick as events (hits with zone and damage,
 * parries, clashes, guards, round and match ends). Same setup, same state,
 * same inputs: the same bits on every machine and build (sim_fp.h, fmath.h),
 * which the golden hashes (tests/data/sim_golden.txt) pin.
 *
 * The rules, each a constant of rules.h ("How combat works" in docs/combat.md):
 *
 *   Line    Fighter 0 stands at z = +distance/2 facing -Z, fighter 1 at
 *           -distance/2 turned to face +Z; both start each round
 *           RULES_STANDARD_DISTANCE_MM apart. Forward and back step while
 *           idle or guarding; steps keep the distance within [MIN, MAX].
 *   States  IDLE -> (slot) STARTUP -> ACTIVE -> RECOVERY -> IDLE
 *           IDLE -> (guard held) GUARD -> (released) IDLE; GUARD -> (slot) STARTUP
 *           any but KO -> (hit, parried, clash) STAGGER -> IDLE
 *           health 0 -> KO (for the rest of the round)
 *           The arm always moves from the pose it is in: to the attack's start
 *           pose (startup), along the swing (active), back towards rest
 *           (recovery, stagger, idle), to the guard pose (guard).
 *   Hits    In each sub-step of an active window the blade's swept area
 *           (hit.h) is tested against the other fighter's hurt capsules as
 *           posed at that sub-step (their arm moves too), and against their
 *           blade. One contact per attack: the first. Both fighters are tested
 *           against the same sub-step, so a trade lands both ways.
 *           - Both blades active and crossing: a clash, both swings stop, both
 *             stagger.
 *           - The other guarding and their blade touched first (or in the same
 *             sub-step as their body): a parry, the attacker staggers.
 *           - Their body: a hit, damage from the blade's energy at the contact
 *             point, scaled by the chain, reduced if their guard is up (then
 *             no stagger); otherwise they stagger and their attack stops.
 *   Chains  A slot pressed late in the active window (the last
 *           RULES_CHAIN_WINDOW_TICKS) links when the window ends; one pressed
 *           in recovery links at once; at most RULES_CHAIN_MAX attacks.
 *   Rounds  A KO ends the round at the end of its tick; so does the time
 *           limit, won by more health. Draws (a double KO, equal health) count
 *           for both. RULES_ROUND_BREAK_TICKS later the next round starts,
 *           unless someone has won options.rounds_to_win rounds: then the
 *           match is over (a draw if both have).
 */
#ifndef FIGHT_MATCH_H
#define FIGHT_MATCH_H

#include "sim/attack_stats.h"
#include "base/err.h"
#include "sim/pose.h"
#include "sim/rig.h"
#include "sim/rules.h"
#include "sim/sim_fp.h"
#include "sim/swing.h"

#include <stddef.h>
#include <stdint.h>

#define MATCH_FIGHTERS 2
#define MATCH_LOADOUT_MAX 4 /* attacks in a loadout: slots 1 to 4 */
#define MATCH_MAX_ROUNDS (2 * RULES_ROUNDS_TO_WIN_MAX - 1)
/* The longest match the options allow, in ticks. */
#define MATCH_MAX_TICKS (MATCH_MAX_ROUNDS * (RULES_ROUND_MAX_TICKS + RULES_ROUND_BREAK_TICKS))
#define MATCH_MAX_EVENTS 32 /* events one tick can report */

/* Zero fields take the default (sokol-style). */
typedef struct MatchOptions {
    int rounds_to_win; /* 1 .. RULES_ROUNDS_TO_WIN_MAX; 0: RULES_ROUNDS_TO_WIN (best of three) */
    int round_ticks;   /* RULES_ROUND_MIN_TICKS .. MAX; 0: RULES_ROUND_TICKS (60 s) */
    int health;        /* 1 .. RULES_HEALTH_MAX; 0: RULES_HEALTH */
    uint64_t seed;     /* for the bots' random choices and replays; the simulation draws none */
} MatchOptions;

/* A fighter's attacks, slot 1 first. count may be 0 (a dummy that never
 * attacks); the server requires at least one. */
typedef struct Loadout {
    int count;
    Attack attack[MATCH_LOADOUT_MAX];
} Loadout;

/* An attack as the simulation plays it, derived once by match_setup. */
typedef struct MatchAttack {
    Attack attack;
    ArmRot start, end;
    SwingProfile swing; /* the active window, start to end */
    int recovery_ticks;
} MatchAttack;

typedef struct MatchSetup {
    Rig rig;
    MatchOptions options; /* resolved: no zero left */
    int loadout_count[MATCH_FIGHTERS];
    MatchAttack attack[MATCH_FIGHTERS][MATCH_LOADOUT_MAX];
    ArmRot rest, guard; /* the rig's rest and guard poses */
    uint64_t rig_digest;
    uint64_t digest; /* of the rules version, the rig, the options and both loadouts */
} MatchSetup;

typedef enum FighterState {
    FIGHTER_IDLE = 0,
    FIGHTER_STARTUP = 1,  /* the arm on its way to the attack's start pose */
    FIGHTER_ACTIVE = 2,   /* the swing: the blade can hit */
    FIGHTER_RECOVERY = 3, /* after the swing; a chain cancels it */
    FIGHTER_GUARD = 4,
    FIGHTER_STAGGER = 5, /* hit, parried or clashed: can do nothing */
    FIGHTER_KO = 6,
    FIGHTER_STATES = 7
} FighterState;

typedef enum MatchPhase {
    MATCH_FIGHT = 0, /* a round is on */
    MATCH_BREAK = 1, /* between rounds */
    MATCH_OVER = 2
} MatchPhase;

/* How a round ended. A forfeit is declared by the server, never by the
 * simulation; replays record it. */
typedef enum MatchEnd { MATCH_END_KO = 0, MATCH_END_TIME = 1, MATCH_END_FORFEIT = 2 } MatchEnd;

typedef struct MatchRound {
    int32_t winner; /* 0, 1, or -1 for a draw */
    int32_t reason; /* MatchEnd */
    uint32_t tick;  /* the match tick it ended on */
    int32_t health[MATCH_FIGHTERS];
} MatchRound;

/* The arm's current movement: from one pose to another by a profile. */
typedef struct FighterMotion {
    ArmRot from, to;
    int32_t interp; /* Interp */
    int32_t tick;   /* ticks of it done */
    SwingProfile profile;
} FighterMotion;

typedef struct Fighter {
    int32_t state;       /* FighterState */
    int32_t state_tick;  /* ticks done in this state */
    int32_t state_ticks; /* its length: startup, active, recovery, stagger; 0 for idle, guard, KO */
    int32_t slot;        /* loadout slot (0-3) of the attack in progress, or -1 */
    int32_t chain;       /* its place in a chain: 0 for a fresh attack */
    int32_t queued_slot; /* a link pressed late in the active window, or -1 */
    int32_t landed;      /* this attack has made its one contact (hit, guarded, parried) */
    int32_t guard_up;    /* guarding with the arm at the guard pose: hits are reduced */
    int32_t health;
    int32_t z_mm;       /* world z of the body's origin, millimetres */
    int32_t held;       /* last tick's input byte: a slot acts when pressed */
    int32_t rounds_won; /* draws count for both */
    /* Whole-match counts, for summaries. */
    int32_t attacks; /* attacks started, links included */
    int32_t hits;    /* contacts with the other's body, guarded ones included */
    int32_t damage;  /* damage dealt */
    int32_t parries; /* the other's swings this fighter's guard parried */
    int32_t clashes;
    FighterMotion motion;
    ArmRot arm;                 /* the pose at the end of the last tick */
    Vec3 blade_base, blade_tip; /* grip and tip then, fighter space (rig_arm of arm) */
} Fighter;

typedef struct MatchState {
    uint32_t setup_digest[2]; /* the setup's digest, low word first: the hash covers it */
    uint32_t tick;            /* ticks simulated */
    int32_t phase;            /* MatchPhase */
    int32_t phase_tick;       /* ticks into the phase: the round's clock while fighting */
    int32_t round;            /* the round in progress (or just ended), from 0 */
    int32_t winner;           /* once over: 0, 1, or -1 for a draw */
    int32_t round_count;      /* rounds finished */
    MatchRound rounds[MATCH_MAX_ROUNDS];
    Fighter fighter[MATCH_FIGHTERS];
} MatchState;

/* The state's serialised form: every field a 32-bit word, in declaration
 * order, little-endian (floats as their IEEE-754 bits). */
#define MATCH_STATE_WORDS (sizeof(MatchState) / 4)
#define MATCH_STATE_BYTES sizeof(MatchState)

typedef enum MatchEventKind {
    MATCH_EV_ROUND_START = 1, /* fighter -1 */
    MATCH_EV_ATTACK = 2,      /* fighter starts an attack (its startup): slot, chain */
    MATCH_EV_SWING = 3,       /* its active window begins */
    MATCH_EV_HIT = 4,         /* fighter's blade met the other's body: zone, damage, speed */
    MATCH_EV_GUARDED = 5,     /* the same on a raised guard, damage reduced */
    MATCH_EV_PARRY = 6,       /* fighter's swing met the other's guarding blade: fighter staggers */
    MATCH_EV_CLASH = 7,       /* the two active blades crossed (fighter 0 named): both stop */
    MATCH_EV_GUARD = 8,       /* fighter raises its guard */
    MATCH_EV_KO = 9,          /* fighter is knocked out */
    MATCH_EV_ROUND_END = 10,  /* fighter is the winner or -1; reason */
    MATCH_EV_MATCH_END = 11   /* fighter is the winner or -1 */
} MatchEventKind;

typedef struct MatchEvent {
    int kind;
    int fighter;     /* who acted; the winner (-1: draw) for ROUND_END and MATCH_END */
    int slot, chain; /* the attack, or -1 */
    int zone;        /* HURT_* for HIT and GUARDED, else -1 */
    int damage;      /* as dealt: chain-scaled, guard-reduced */
    int substep;     /* 1 .. RULES_SWING_SUBSTEPS for contacts, else 0 */
    float speed_mps; /* the blade's speed at the contact point */
    int reason;      /* ROUND_END: MatchEnd */
} MatchEvent;

typedef struct MatchEvents {
    int count;
    MatchEvent event[MATCH_MAX_EVENTS];
} MatchEvents;

/* Builds the setup: options resolved and checked, every attack checked (a
 * name of 1 to ATTACK_NAME_MAX bytes, slerp or nlerp, finite poses within the
 * rig's limits: the checks of attack_check but the name rules, which are
 * fight_common's), swings derived. ERR_RANGE or ERR_INVALID naming the fighter,
 * the slot and the value. */
int match_setup(MatchSetup *setup, const Rig *rig, const Loadout loadout[MATCH_FIGHTERS],
                const MatchOptions *options, Err *e);

/* The state at tick 0: round 0 about to start, both fighters idle at rest. */
void match_start(const MatchSetup *setup, MatchState *st);

/* One tick. input[f] is fighter f's byte (bits outside INPUT_ALL ignored).
 * events (may be NULL) is filled with this tick's events, in order. After the
 * match is over it does nothing (the tick does not advance). */
void match_step(const MatchSetup *setup, MatchState *st, const uint8_t input[MATCH_FIGHTERS],
                MatchEvents *events);

/* hash_words over the serialised state. */
uint64_t match_hash(const MatchState *st);

/* Writes MATCH_STATE_BYTES bytes. */
void match_serialize(const MatchState *st, uint8_t out[MATCH_STATE_BYTES]);

/* Reads a serialised state (a snapshot from elsewhere) and checks it: the
 * length, the setup digest (it must be this setup's match), and every field
 * within its range (states, slots against the loadout, health, positions,
 * finite floats). ERR_INVALID or ERR_RANGE naming the field. */
int match_deserialize(const MatchSetup *setup, const uint8_t *bytes, size_t len, MatchState *out,
                      Err *e);

/* Fighter f's placement for drawing and rig_world: at its position, turned to
 * face the other. */
Mat4 match_body(const MatchState *st, int f);

/* Fighter f's arm as drawn at the end of the last tick: its pose, and the
 * world matrices of the rig's nodes. */
void match_fighter_world(const MatchSetup *setup, const MatchState *st, int f,
                         Mat4 world[RIG_NODES]);

/* Distance between the fighters, millimetres. */
int match_distance_mm(const MatchState *st);

/* Puts fighter f's arm at pose, still (for tools: attack_stats measures a
 * chain's startup from another attack's end pose this way). */
void match_set_arm(const MatchSetup *setup, MatchState *st, int f, const ArmRot *pose);

/* "idle", "startup", ...; "ko". "?" for anything else. */
const char *match_state_name(int state);
/* "round_start", "attack", "hit", ...; "?" for anything else. */
const char *match_event_name(int kind);
/* "ko", "time", "forfeit". */
const char *match_end_name(int reason);

#endif
