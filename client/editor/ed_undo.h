/* ed_undo: the editor's undo and redo (Ctrl+Z, Ctrl+Shift+Z).
 *
 * The history is a list of whole document states (EdDoc: the attack, the
 * pose being worked on and which key it is for), each with the name of the
 * change that made it. A state is small (about 200 bytes), so a snapshot per
 * change is simpler and safer than inverse operations, and a drag of a bone
 * records one state when it ends, not one per frame. The oldest states fall
 * off after ED_UNDO_MAX changes. Nothing here allocates.
 */
#ifndef FIGHT_ED_UNDO_H
#define FIGHT_ED_UNDO_H

#include "io/attack.h"

#define ED_UNDO_MAX 256
#define ED_UNDO_WHAT_MAX 48

typedef enum EdKey { ED_KEY_START = 0, ED_KEY_END = 1 } EdKey;

/* What undo restores. */
typedef struct EdDoc {
    Attack attack;
    ArmPose pose; /* the pose on the arm, being worked on */
    EdKey key;    /* the key the pose is for: its stats show it in that key's place */
} EdDoc;

typedef struct EdUndo {
    int first; /* ring index of the oldest state */
    int count; /* states held, at least 1 after ed_undo_reset */
    int at;    /* 0 .. count-1: the current state, counted from the oldest */
    EdDoc doc[ED_UNDO_MAX];
    char what[ED_UNDO_MAX][ED_UNDO_WHAT_MAX];
} EdUndo;

/* Starts a fresh history whose only state is doc (a file just opened). */
void ed_undo_reset(EdUndo *u, const EdDoc *doc);
/* Records doc, made by the change named what, as the new current state; the
 * states after the current one (the redo list) are dropped. A doc equal to the
 * current state records nothing and returns 0; else 1. */
int ed_undo_push(EdUndo *u, const EdDoc *doc, const char *what);
/* Steps back (undo) or forward (redo): 1 and *doc set to the state there, or
 * 0 when there is nothing that way. */
int ed_undo_undo(EdUndo *u, EdDoc *doc);
int ed_undo_redo(EdUndo *u, EdDoc *doc);
int ed_undo_can_undo(const EdUndo *u);
int ed_undo_can_redo(const EdUndo *u);
/* The name of the change an undo would take back, or a redo would make
 * again ("" when there is none). */
const char *ed_undo_next_undo(const EdUndo *u);
const char *ed_undo_next_redo(const EdUndo *u);
/* The current state. */
const EdDoc *ed_undo_current(const EdUndo *u);

/* 1 when the two documents are the same (names compared as strings). */
int ed_doc_equal(const EdDoc *a, const EdDoc *b);

#endif
