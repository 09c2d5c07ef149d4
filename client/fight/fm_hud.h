/* fm_hud: the fight room's HUD (see fm_fight.h). It draws what the room
 * shows this frame and returns what its buttons ask the room to do; the room
 * (fm_fight.c) does it. */
#ifndef FIGHT_FM_HUD_H
#define FIGHT_FM_HUD_H

#include "fight/fm_fight.h"

/* What the HUD's buttons asked for in one frame; zero is nothing. */
typedef struct FmHudWants {
    int resume;      /* close the menu (practice: the match goes on) */
    int rematch;     /* the same opponent again */
    int save_replay; /* the practice match's replay to fm->save_path */
    int exit;        /* FM_BACK or FM_QUIT; FM_STAY: stay */
} FmHudWants;

/* Draws the HUD for the window's size; the state it reads is the frame's
 * (fm->show). Writes only the HUD's own fields (the replay path being typed)
 * and the replay's transport (rp_*). */
FmHudWants fm_hud(Fm *fm, Win *win);

#endif
