/* ed_undo: a ring of document states (see ed_undo.h). */
#include "editor/ed_undo.h"

#include <stdio.h>
#include <string.h>

static int ed_undo_slot(const EdUndo *u, int i)
{
    return (u->first + i) % ED_UNDO_MAX;
}

static int ed_pose_equal(const ArmPose *a, const ArmPose *b)
{
    for (int k = 0; k < ARM_BONES; k++)
        if (a->deg[k].x != b->deg[k].x || a->deg[k].y != b->deg[k].y || a->deg[k].z != b->deg[k].z)
            return 0;
    return 1;
}

int ed_doc_equal(const EdDoc *a, const EdDoc *b)
{
    return strcmp(a->attack.name, b->attack.name) == 0 && a->attack.interp == b->attack.interp &&
           ed_pose_equal(&a->attack.start, &b->attack.start) &&
           ed_pose_equal(&a->attack.end, &b->attack.end) && ed_pose_equal(&a->pose, &b->pose) &&
           a->key == b->key;
}

void ed_undo_reset(EdUndo *u, const EdDoc *doc)
{
    u->first = 0;
    u->count = 1;
    u->at = 0;
    u->doc[0] = *doc;
    u->what[0][0] = '\0';
}

int ed_undo_push(EdUndo *u, const EdDoc *doc, const char *what)
{
    if (ed_doc_equal(&u->doc[ed_undo_slot(u, u->at)], doc))
        return 0;
    u->count = u->at + 1; /* the redo list goes */
    if (u->count == ED_UNDO_MAX) {
        u->first = (u->first + 1) % ED_UNDO_MAX;
        u->count--;
        u->at--;
    }
    u->at++;
    u->count++;
    int s = ed_undo_slot(u, u->at);
    u->doc[s] = *doc;
    snprintf(u->what[s], sizeof u->what[s], "%s", what ? what : "");
    return 1;
}

int ed_undo_undo(EdUndo *u, EdDoc *doc)
{
    if (!ed_undo_can_undo(u))
        return 0;
    u->at--;
    *doc = u->doc[ed_undo_slot(u, u->at)];
    return 1;
}

int ed_undo_redo(EdUndo *u, EdDoc *doc)
{
    if (!ed_undo_can_redo(u))
        return 0;
    u->at++;
    *doc = u->doc[ed_undo_slot(u, u->at)];
    return 1;
}

int ed_undo_can_undo(const EdUndo *u)
{
    return u->at > 0;
}

int ed_undo_can_redo(const EdUndo *u)
{
    return u->at + 1 < u->count;
}

const char *ed_undo_next_undo(const EdUndo *u)
{
    return ed_undo_can_undo(u) ? u->what[ed_undo_slot(u, u->at)] : "";
}

const char *ed_undo_next_redo(const EdUndo *u)
{
    return ed_undo_can_redo(u) ? u->what[ed_undo_slot(u, u->at + 1)] : "";
}

const EdDoc *ed_undo_current(const EdUndo *u)
{
    return &u->doc[ed_undo_slot(u, u->at)];
}
