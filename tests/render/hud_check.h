/* hud_check: the fight room's HUD as it was drawn, held against the state it
 * was drawn from, for the fight UI tests. The UI keeps every panel's text
 * (ui_keep_text, turned on by hud_keep); after a frame, hud_check reads what
 * the HUD drew (ui_drawn) and fails the test unless each panel says what
 * fm->show, the setup, the link and the room's last hit hold: both healths
 * and round pips, the clock and the round, the player's attack and frame
 * (fm_frame_of) with the chain counter and its damage, ping and loss, and,
 * when it is open, the frame data panel's tick, distance, frames and last
 * hit. What it read comes back in a HudSeen, for the tests' own checks over
 * many frames (the clock counts down, a pip fills when a round is won). */
#ifndef FIGHT_HUD_CHECK_H
#define FIGHT_HUD_CHECK_H

#include "fight/fm_fight.h"

typedef struct HudSeen {
    int clock;                      /* the seconds shown, or -1 for "--" */
    int round;                      /* "round N" */
    int health[MATCH_FIGHTERS];     /* the number on each bar */
    int rounds_won[MATCH_FIGHTERS]; /* pips filled */
    int chain_link;                 /* "chain: link N of 4": N, or 0 for "chain: none" */
    int chain_pct;                  /* its damage, percent */
    int online;                     /* the corner shows ping and loss (else "offline") */
    double ping_ms, loss_pct;       /* as shown */
    int frames_open;                /* the frame data panel was drawn */
    int hit_kind;                   /* its last hit: 0 none yet, MATCH_EV_HIT or _GUARDED */
    int hit_by;                     /* who hit */
    unsigned hit_tick;
    int hit_damage;
} HudSeen;

/* What the HUD showed over many frames (zero it first). */
typedef struct HudTally {
    int frames;
    int clock_last, round_last;
    int clock_down, clock_up; /* the clock went down or up from one frame to the next of a round */
    int pips_in_play;         /* frames of a match still on with a round won shown */
    int chain_seen;           /* frames with the chain counter at link 2 or more */
    int ping_shown, loss_shown; /* frames with ping, and with loss, above 0 */
    int frames_shut, frames_open;
} HudTally;

/* Keeps the UI's text from the next frame on. */
void hud_keep(void);
/* The first line the panel titled panel drew in the last frame that starts
 * with prefix, or NULL. */
const char *hud_line(const char *panel, const char *prefix);
/* After a frame of fm's: what its HUD drew against what it drew it from. */
void hud_check(const Fm *fm, HudSeen *seen);
/* hud_check, and what it saw added to ty. */
void hud_tally(HudTally *ty, const Fm *fm, HudSeen *seen);
void hud_tally_print(const HudTally *ty);

#endif
