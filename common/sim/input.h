/* input: what a fighter does in one tick, in one byte.
 *
 * The simulation reads one input byte per fighter per tick (match_step); the
 * wire codec (proto.h) only carries these bytes, and a replay records them.
 *
 *   bit 0-3  INPUT_SLOT1 .. INPUT_SLOT4: the attack in that loadout slot. A slot
 *            acts when it is pressed: set this tick and clear the tick before
 *            (holding it does nothing more). Several slots pressed in one tick:
 *            the lowest wins.
 *   bit 4    INPUT_GUARD, held: raise and hold the guard.
 *   bit 5    INPUT_FORWARD, held: step towards the opponent.
 *   bit 6    INPUT_BACK, held: step away (forward and back together cancel).
 *   bit 7    reserved, must be 0 (INPUT_ALL masks it off).
 */
#ifndef FIGHT_INPUT_H
#define FIGHT_INPUT_H

#include "sim/sim_fp.h"

enum {
    INPUT_SLOT1 = 1 << 0,
    INPUT_SLOT2 = 1 << 1,
    INPUT_SLOT3 = 1 << 2,
    INPUT_SLOT4 = 1 << 3,
    INPUT_GUARD = 1 << 4,
    INPUT_FORWARD = 1 << 5,
    INPUT_BACK = 1 << 6,
    INPUT_SLOTS = 0x0F, /* the four slot bits */
    INPUT_ALL = 0x7F    /* every defined bit */
};

/* The bit of loadout slot `slot`, 0 to 3. */
#define INPUT_SLOT(slot) (1 << (slot))

#endif
