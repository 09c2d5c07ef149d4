/* fm_keys: the fight controls, which keys and mouse buttons do what, and the
 * player's input byte they make.
 *
 * Bindings come from $XDG_CONFIG_HOME/fight/keys.conf (or
 * ~/.config/fight/keys.conf), one action a line:
 *
 *   # my keys
 *   attack1 mouse_left j
 *   guard   space left_shift
 *
 * An action and one to FM_KEYS_PER_ACTION key names, separated by spaces; '#'
 * starts a comment. A line replaces that action's default keys; the actions a
 * file does not name keep theirs, and a key the file gives to one action is
 * taken from another's defaults. A line that is wrong (an unknown action or
 * key, too many keys, an action or a key given twice) is reported as
 * "FILE:LINE: ..." and changes nothing: that action keeps its defaults. A
 * missing file is no error: the defaults. The README's "Fight mode" has the
 * table of defaults and key names.
 *
 * Codes: GLFW's key codes (GLFW_KEY_*, 32 to 348), and FM_MOUSE + the button
 * (GLFW_MOUSE_BUTTON_*) for the mouse. No GL, no window: unit-tested.
 */
#ifndef FIGHT_FM_KEYS_H
#define FIGHT_FM_KEYS_H

#include "base/err.h"
#include "base/path.h"

#include <stddef.h>
#include <stdint.h>

#define FM_KEYS_FILE "keys.conf"
#define FM_KEYS_PER_ACTION 3
#define FM_KEYS_MAX_ERRORS 8
#define FM_KEYS_LINE_MAX 256
#define FM_MOUSE 1000 /* FM_MOUSE + GLFW_MOUSE_BUTTON_n */
#define FM_MOUSE_BUTTONS 5

typedef enum FmAction {
    FM_ACT_ATTACK1 = 0, /* loadout slots 1 .. 4 */
    FM_ACT_ATTACK2,
    FM_ACT_ATTACK3,
    FM_ACT_ATTACK4,
    FM_ACT_GUARD,    /* held */
    FM_ACT_FORWARD,  /* held */
    FM_ACT_BACK,     /* held */
    FM_ACT_HITBOXES, /* the hitbox overlay on or off */
    FM_ACT_FRAMES,   /* the frame data panel on or off */
    FM_ACT_CAMERA,   /* first person, or the side view */
    FM_ACT_MENU,     /* pause (practice) and the menu */
    FM_ACTIONS
} FmAction;

typedef struct FmKeys {
    int key[FM_ACTIONS][FM_KEYS_PER_ACTION]; /* codes; 0 for none */
    char path[PATH_MAX_LEN];                 /* the file read, "" for the defaults only */
    int error_count;                         /* lines refused (more than the messages kept) */
    char error[FM_KEYS_MAX_ERRORS][ERR_MSG_MAX];
} FmKeys;

/* "attack1", ..., "menu"; NULL for anything else. */
const char *fm_action_name(int action);
/* "j", "space", "mouse_left", ...; NULL for a code without a name. */
const char *fm_key_name(int code);
/* The code of a key name (any case), or 0. */
int fm_key_find(const char *name);
/* How a person reads a key: "J", "Space", "left mouse". */
const char *fm_key_label(int code);

void fm_keys_default(FmKeys *k);
/* The defaults, then text's lines (len bytes, named source in messages).
 * Returns the number of lines refused (their messages in k->error). */
int fm_keys_parse(FmKeys *k, const char *text, size_t len, const char *source);
/* Reads path, or the default file when path is NULL. A missing default file
 * gives the defaults; a missing named one is ERR_IO. A file that cannot be
 * read is ERR_IO with the defaults in k. Lines refused are no error: see
 * k->error_count. */
int fm_keys_load(FmKeys *k, const char *path, Err *e);
/* The action bound to code, or -1. */
int fm_keys_action(const FmKeys *k, int code);
/* The keys of an action as a person reads them ("J, left mouse or 1"). */
void fm_keys_describe(const FmKeys *k, int action, char *out, size_t size);

/* What the player holds, from the key and button events. */
typedef struct FmInput {
    uint8_t down[FM_ACTIONS]; /* bit i: the action's key i is down */
    uint8_t tapped;           /* slot bits pressed since the last tick took the input */
} FmInput;

/* A key or button went down (pressed 1) or up (0). Returns the action it is
 * bound to (-1: none) when it went down, so the room can toggle on it. */
int fm_input_event(FmInput *in, const FmKeys *k, int code, int pressed);
/* The input byte for the next tick: what is held, and the slots tapped since
 * the last tick (a press and release between two ticks still presses). */
uint8_t fm_input_byte(const FmInput *in);
/* A tick took the input: the taps are spent. */
void fm_input_spent(FmInput *in);
/* Everything up (the window lost the keyboard, a menu opened). */
void fm_input_release(FmInput *in);

#endif
