/* fm_fight: the fight room, fight mode and replay mode in one window, around
 * a source of states (fm_source.h): a practice match against a bot, a replay,
 * or a match on a server (fought or watched).
 *
 *   fm_fight.c  the room: its frame (the player's keys to the source, the
 *               source's ticks to the screen), the cameras, the scene (both
 *               fighters, the hitbox overlay), the log of events, the pause
 *               menu, the end of a match (rematch, save the replay)
 *   fm_hud.c    the HUD (fm_hud.h): health, the round's clock and the rounds won, the
 *               attack and frame in progress, the chain indicator and its
 *               damage scaling, ping and loss, the frame data panel
 *               (training), the replay's transport and hash check, the
 *               banners and the end screen; what its buttons ask for it
 *               returns to the room (FmHudWants), which does it: the room
 *               calls the HUD, never the other way
 *
 * The camera sits at the player's eyes (fighter `me`, or fighter 0 of a
 * replay): the player's own arm and blade swing through the view from the
 * shoulder, the opponent stands in front. C cycles to the other fighter's
 * eyes and to a side view. Every frame draws the fighters between the
 * source's last two ticks (fm_source.h), at the display's rate.
 *
 * The room's clock is the sum of the frames' dt, so a test that steps frames
 * of 1/60 s plays one tick a frame. A key press is stamped on that clock and
 * so is the first frame that shows what it did (FmLatency): fight-bench's
 * input_to_screen figure reads it.
 */
#ifndef FIGHT_FM_FIGHT_H
#define FIGHT_FM_FIGHT_H

#include "render/cam.h"
#include "render/win.h"
#include "fight/fm_keys.h"
#include "fight/fm_local.h"
#include "fight/fm_net.h"
#include "fight/fm_rules.h"
#include "render/r_scene.h"
#include "replay/rp_replay.h"

#define FM_LOG_MAX 10
#define FM_LOG_TEXT 112
#define FM_MESSAGE_MAX (ERR_MSG_MAX + 128)

typedef enum FmCamera {
    FM_CAM_EYES = 0,  /* the player's eyes (a replay: fighter 0's) */
    FM_CAM_OTHER = 1, /* the other fighter's eyes */
    FM_CAM_SIDE = 2,  /* from the side, both in view */
    FM_CAMS
} FmCamera;

typedef enum FmExit {
    FM_STAY = 0,
    FM_BACK = 1, /* back to the editor */
    FM_QUIT = 2  /* close the program */
} FmExit;

typedef struct FmLogLine {
    uint32_t tick;
    int fighter; /* who it is about, -1 for the match */
    char text[FM_LOG_TEXT];
} FmLogLine;

/* From a key press to the first frame that shows what it did. On a server
 * there are two such frames: the first that draws the attack (predicted,
 * after the input delay) and the first drawn once the server's answer, a
 * snapshot with the attack begun, has come (server_*). */
typedef struct FmLatency {
    int pending;
    double press_s;      /* the room time of the frame that read the press */
    uint32_t press_tick; /* the tick shown then */
    int attacks;         /* the player's attack count before it */
    double last_ms;      /* the last one measured, or < 0 */
    int count;
    double sum_ms;
    int server_pending;
    double server_last_ms; /* or < 0 */
    int server_count;
} FmLatency;

/* Zero fields are the defaults. */
typedef struct FmDesc {
    const Rig *rig;  /* must outlive the room */
    int from_editor; /* "Back to the editor" in the menus instead of quitting */
    int training;    /* the frame data panel open from the start */
    int hitboxes;    /* the overlay on from the start */
    int no_hud;      /* draw the scene alone (golden images) */
    FmCamera camera;
    RMode mode; /* the arms' render mode, when mode_set (else weighted) */
    int mode_set;
    const char *keys;       /* a keys file instead of the default one, or NULL */
    const char *replay_out; /* practice: write the replay here when the match ends */
} FmDesc;

typedef struct Fm {
    FmSource *src;    /* owned: closed and freed by fm_shutdown */
    FmLocal *local;   /* src, when it is a practice match */
    RpReplay *replay; /* src, when it is a replay */
    FmNet *net;       /* src, when it is a match on a server */
    FmDesc desc;
    FmKeys keys;
    FmInput input;
    double now_s;
    FmPresent show;
    int hitboxes, frames_panel, camera, menu_open, exit;
    Cam cam;
    RScene scene;
    FmLogLine log[FM_LOG_MAX];
    int log_count;
    FmEvent last_hit; /* ev.kind 0: none yet */
    /* The last hit each fighter took (its zone drawn red for FM_FLASH_TICKS). */
    int hit_zone[MATCH_FIGHTERS];
    uint32_t hit_tick[MATCH_FIGHTERS];
    int startup_seen[MATCH_FIGHTERS][MATCH_LOADOUT_MAX]; /* each slot's last startup, ticks */
    uint32_t attack_tick[MATCH_FIGHTERS];                /* the tick of each one's last attack */
    FmLatency latency;
    char save_path[PATH_MAX_LEN];
    int saved_auto;
    char message[FM_MESSAGE_MAX];
    int message_error;
    float message_age_s;
    float view_w, view_h;
    char title[WIN_TITLE_MAX];
} Fm;

/* Opens the room on src (which it then owns, even when this fails). Reads
 * the key bindings (their errors go to the message line and to *warnings when
 * not NULL, and change nothing else). */
int fm_init(Fm *fm, FmSource *src, const FmDesc *desc, Err *e);
void fm_shutdown(Fm *fm);

/* One frame of dt seconds: the window's events, the source brought up to the
 * room's clock, the scene and the HUD drawn into the bound framebuffer (the
 * window's size in pixels). */
void fm_frame(Fm *fm, Win *win, R *r, float dt);
/* FM_STAY, or where the player asked to go. */
int fm_exit(const Fm *fm);

/* ---- Actions: what the keys, the buttons and the tests do ---- */
void fm_menu(Fm *fm, int open); /* practice: the menu pauses the match */
int fm_rematch(Fm *fm, Err *e);
/* Writes the practice match's replay (the whole match, or so far) to path,
 * whole or not at all. */
int fm_save_replay(Fm *fm, const char *path, Err *e);
void fm_say(Fm *fm, int error, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* The fighter the HUD speaks of as "you": the player's, or 0 for a replay.
 * Inline: the HUD asks it and links nothing of the room's. */
static inline int fm_me(const Fm *fm)
{
    return fm->src->me >= 0 ? fm->src->me : 0;
}
/* What the room holds, read through calls (the tests alike): the source
 * and which kind it is, what this frame shows, the message line, the menu,
 * the input, the bindings, the latency, the overlays, the camera chosen
 * (FmCamera), the scene, the last hit. */
const FmSource *fm_room_source(const Fm *fm);
FmLocal *fm_room_local(const Fm *fm);
FmNet *fm_room_net(const Fm *fm);
RpReplay *fm_room_replay(const Fm *fm);
const FmPresent *fm_room_shown(const Fm *fm);
const char *fm_room_message(const Fm *fm);
int fm_room_menu_open(const Fm *fm);
const FmInput *fm_room_input(const Fm *fm);
const FmDesc *fm_room_desc(const Fm *fm);
const FmKeys *fm_room_keys(const Fm *fm);
const FmLatency *fm_room_latency(const Fm *fm);
int fm_room_hitboxes(const Fm *fm);
int fm_room_frames_panel(const Fm *fm);
int fm_room_camera_view(const Fm *fm);
const RScene *fm_room_scene(const Fm *fm);
const FmEvent *fm_room_last_hit(const Fm *fm);

/* The camera of this frame. */
const Cam *fm_camera(const Fm *fm);

#endif
