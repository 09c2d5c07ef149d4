/* ed_edit: the attack editor, the column's demo made into a tool. One Ed holds
 * its parts: the attack being edited with its undo and its stats (EdWork),
 * the preview (EdPlay), the view (EdView), the selection and the drag
 * (EdSelection), the server panel (EdOnline), the chain, the fight asked for,
 * the panels' own state and the settings. The editor's files:
 *
 *   ed_frame.c   the frame (ed_frame.h): the view, the panels, the scene
 *   ed_view.c    the 3D view (ed_view.h): the mouse and keys there (picking,
 *                dragging a bone, the IK handle, the camera), and the scene
 *                it draws
 *   ed_panels.c  the ImGui panels (ed_panels.h)
 *   ed_edit.c    the document and every action on it (the keys, the panels
 *                and the tests all act through the ed_* calls below)
 *   ed_server.c, ed_chain.c, ed_ik.c, ed_pick.c, ed_undo.c, ed_swing.c: see
 *                their headers
 *
 * They call one way, frame -> view and panels -> edit, never back, so no two
 * of them depend on each other.
 *
 * How an attack is made: the arm holds a working pose. Turning its bones
 * (dragging, typing angles, dragging the blade tip) changes the pose; S sets
 * it as the start key, E as the end key, and Shift+S / Shift+E bring a key
 * back onto the arm. The stats of the attack are live, and beside them what
 * they would be with the pose as either key. The blend slider and play show
 * the swing between the keys (the preview); touching a bone in the preview
 * takes the pose shown as the working pose.
 */
#ifndef FIGHT_ED_EDIT_H
#define FIGHT_ED_EDIT_H

#include "editor/ed_config.h"
#include "render/win.h"
#include "editor/ed_chain.h"
#include "editor/ed_server.h"
#include "editor/ed_swing.h"
#include "editor/ed_undo.h"
#include "sim/match.h"
#include "render/r_scene.h"

#define ED_MESSAGE_MAX (ERR_MSG_MAX + 128)
#define ED_DEG_PER_PIXEL 0.5f
#define ED_SLOW_FACTOR 0.25f
#define ED_LOOP_PAUSE_S 0.4f
/* How deep the Matches window pages: PROTO_MATCH_LIST_MAX (32) a page. */
#define ED_MATCH_PAGES 1024

typedef struct EdArgs {
    const char *file;   /* ATTACK.json to open, or NULL for the stock attack */
    const char *server; /* HOST:PORT, or NULL: offline, on files */
    const char *name;   /* the player on the server */
} EdArgs;

typedef enum EdShow { ED_SHOW_POSE = 0, ED_SHOW_PREVIEW = 1 } EdShow;

typedef enum EdDrag {
    ED_DRAG_NONE = 0,
    ED_DRAG_XY,    /* left button: the selected bone's X (up/down) and Y (left/right) */
    ED_DRAG_Z,     /* right button: its Z (left/right) */
    ED_DRAG_TIP,   /* the blade tip's handle: two-bone IK */
    ED_DRAG_ORBIT, /* middle button, or Alt + left: the camera */
    ED_DRAG_CLICK  /* pressed on nothing; becomes XY on moving */
} EdDrag;

typedef enum EdOpen { ED_OPEN_NONE = 0, ED_OPEN_FILE, ED_OPEN_STOCK, ED_OPEN_SERVER } EdOpen;

/* The attack being edited: the document (the attack, the pose on the arm,
 * the key it is for), its undo history, where it was last saved, and what
 * is derived from it (ed_update when it changes). */
typedef struct EdWork {
    EdDoc doc;
    EdUndo undo;
    Attack saved;            /* the attack as the file or server last had it */
    char path[PATH_MAX_LEN]; /* the file it is saved to, "" when none yet */
    int64_t server_id;       /* the player's server attack this is, or 0 */
    int shared;              /* save to the server shared with everyone */
    EdDoc derived_for;
    int derived_valid;
    AttackStats stats, as_start, as_end;
    EdSwing swing, other;
} EdWork;

/* The preview: the swing between the keys, scrubbed or played, and the arm
 * as this frame draws it. */
typedef struct EdPlay {
    EdShow show;
    float blend;
    int playing, loop, slow;
    float play_s; /* seconds into the move being played */
    EdPhase phase;
    int phase_tick, phase_ticks;
    ArmRot shown; /* the arm as drawn this frame */
} EdPlay;

/* The 3D view: what the scene shows and from where. */
typedef struct EdView {
    RMode mode;
    int ghosts, trail, opponent, compare;
    int inbetweens;
    CamKind cam_kind;
    Cam cam[CAM_KINDS];
    RScene scene;
    float w, h; /* the window, window units (for picking) */
} EdView;

/* The selected bone, what is under the cursor and the drag in progress. */
typedef struct EdSelection {
    int bone;  /* ARM_*: the selected bone */
    int hover; /* EdPickWhat under the cursor */
    EdDrag drag;
    int drag_button;
    double cursor_x, cursor_y; /* the cursor as the events so far put it */
    double drag_x, drag_y;     /* where the cursor was at the last move */
    double press_x, press_y;   /* where it went down */
    EdDoc drag_before;
    Vec3 ik_target, ik_plane_point;
    float ik_error_m;
} EdSelection;

/* The server panel: the connection and its list of attacks, and the Matches
 * window (F7, online): the server's live matches to watch, the player's and
 * everyone's stored ones to replay. */
typedef struct EdOnline {
    EdServer server;
    int list_pick; /* the server list's selected row, or -1 */
    int matches_open;
    int matches_which;        /* PROTO_MATCHES_*: the list shown */
    ProtoMatchListOk matches; /* the page shown, as last fetched */
    int matches_pick;         /* the selected row, or -1 */
    /* Paging, newest first: page k lists the ids below matches_before[k]
     * (0: from the newest); Older and Newer walk it. */
    int matches_page;
    int64_t matches_before[ED_MATCH_PAGES];
} EdOnline;

/* A fight the editor asks the program to open after the frame. */
typedef struct EdFightAsk {
    int bot;       /* the stock bot the Fight button plays against */
    int request;   /* ED_FIGHT_*: a Fight button was pressed; the program opens the match */
    int64_t match; /* ED_FIGHT_WATCH, ED_FIGHT_REPLAY: the match */
} EdFightAsk;

/* What the panels hold between frames: the fields being typed, the
 * questions and the guide, the message line, the window's title. */
typedef struct EdPanelState {
    char path_field[PATH_MAX_LEN]; /* the File panel's path */
    char name_field[ATTACK_NAME_MAX + 1];
    int stock; /* the stock attack chosen in the File panel */
    int guide_open;
    int quit_dialog;
    int quit;
    EdOpen pending; /* an open that would drop unsaved changes waits for a yes */
    int64_t pending_id;
    char message[ED_MESSAGE_MAX];
    int message_error;
    float message_age_s;
    char title[WIN_TITLE_MAX + 160];
} EdPanelState;

/* The editor: its parts, each owning its own state. Outside the editor's
 * files, the calls below read and change them (tests included). */
typedef struct Ed {
    const Rig *rig;
    EdWork work;
    EdPlay play;
    EdView view;
    EdSelection sel;
    EdOnline online;
    EdChain chain;
    EdFightAsk fight;
    EdPanelState panel;
    EdConfig cfg;
} Ed;

/* Opens the editor on args->file (or the stock Overhead Cleave), and connects
 * to args->server when given (a server that does not answer leaves it
 * offline, never fails it). ERR_* with the file's message when it does not
 * load. The rig must outlive the Ed. */
int ed_init(Ed *ed, const Rig *rig, const EdArgs *args, Err *e);
void ed_shutdown(Ed *ed);

/* 1 when the user has asked to quit (and answered the unsaved-changes
 * question, if any). */
int ed_done(const Ed *ed);

/* ---- Actions: what the keys, the panels and the tests do ---- */
void ed_select_bone(Ed *ed, int bone);
/* In the preview, the arm as shown becomes the working pose (touching a bone
 * grabs the arm where it is); nothing otherwise. */
void ed_grab_shown(Ed *ed);
/* An angle of the working pose, held within its joint limit; commit records
 * an undo step named after the angle. */
void ed_set_angle(Ed *ed, int bone, int axis, float deg, int commit);
/* 1 when pose holds that angle at one end of its joint's range (a joint that
 * does not turn about the axis has no limit to show): what the "limit" tag
 * says, taken from the pose itself so that undo, redo, IK and opening a file
 * never leave a tag behind. */
int ed_at_limit(const Rig *rig, const ArmPose *pose, int bone, int axis);
/* An angle of a pose by its axis (0 X, 1 Y, 2 Z). */
float ed_pose_angle(const ArmPose *pose, int bone, int axis);
/* 1 when the joint turns about the axis at all (its range is half a degree
 * or more): the Pose panel's slider is live, and a limit can be shown. */
int ed_axis_turns(const Rig *rig, int bone, int axis);
void ed_set_key(Ed *ed, EdKey key);  /* the working pose becomes that key */
void ed_take_key(Ed *ed, EdKey key); /* that key comes onto the arm */
void ed_set_interp(Ed *ed, Interp mode);
void ed_set_blend(Ed *ed, float s); /* shows the preview at s */
void ed_play(Ed *ed, int on);
void ed_undo(Ed *ed);
void ed_redo(Ed *ed);
/* Records the document as a step called what (after a change made directly
 * to ed->doc). */
void ed_commit(Ed *ed, const char *what);
/* Moves the blade tip toward target (fighter space) by IK; returns the
 * distance left. Not committed (a drag commits when it ends). */
float ed_move_tip(Ed *ed, Vec3 target);

int ed_open_file(Ed *ed, const char *path, Err *e);
int ed_save_file(Ed *ed, const char *path, Err *e);
void ed_open_stock(Ed *ed, int i);
/* Starts saving the document to the server (as_new: a new attack, even when
 * it is one of the player's there) or deleting attack id: the call does not
 * wait (ed_server.h); its verdict comes to the message line, and a save
 * makes the document that attack. Load waits for its answer. */
int ed_server_save_doc(Ed *ed, int as_new, Err *e);
int ed_server_load(Ed *ed, int64_t id, Err *e);
int ed_server_remove(Ed *ed, int64_t id, Err *e);
int ed_chain_save(Ed *ed, Err *e);
int ed_chain_load(Ed *ed, Err *e);

/* A line in the message bar; error lines are red and stay longer. */
void ed_say(Ed *ed, int error, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
enum {
    ED_FIGHT_NONE = 0,
    ED_FIGHT_LOCAL = 1,  /* a practice match (F5) */
    ED_FIGHT_SERVER = 2, /* the server's bot (F6) */
    ED_FIGHT_WATCH = 3,  /* spectate live match fight_match */
    ED_FIGHT_REPLAY = 4  /* replay stored match fight_match */
};

/* 1 when the attack differs from the one last saved or opened. */
int ed_dirty(const Ed *ed);
void ed_guide_dismiss(Ed *ed);
/* Asks for a practice match against the chosen bot with this loadout: the
 * chain when it has attacks, else the attack being edited alone. The
 * program (cl_room.h) opens it after the frame. */
void ed_fight(Ed *ed);
/* The same against the chosen bot run by the server (online only: a real
 * match, refereed and stored there, with the player's loadout as the
 * server knows it: the chain's attacks when each is saved there). */
void ed_fight_server(Ed *ed);
/* The Matches window: opens it (online only) on the list it showed last,
 * fetched again, or closes it. */
void ed_matches_toggle(Ed *ed);
/* Fetches list which (PROTO_MATCHES_*) into the window from its newest
 * page; the selection goes. */
int ed_matches_list(Ed *ed, int which, Err *e);
/* The list's next older page (step 1, when there is one), the newer one
 * before it (-1, when not on the newest), or this page again (0). */
int ed_matches_page(Ed *ed, int step, Err *e);
/* Can the window page that way (1 older, -1 newer)? */
int ed_matches_can_page(const Ed *ed, int step);
/* Asks the program to open the selected match: watching a live one,
 * replaying a stored one (replay mode, fetched from the server). */
void ed_matches_open_pick(Ed *ed);

/* That loadout; returns how many attacks it has. */
int ed_fight_loadout(const Ed *ed, Loadout *out);

/* ---- What the editor holds: each part read through a call (the program
 * and the tests alike), never by its fields ---- */

/* The attack being edited (EdWork): the attack, the working pose on the arm
 * and the key it is for, the undo history, the live stats, the file it is
 * saved to ("" none yet), the server attack it is (0 none). */
const Rig *ed_rig(const Ed *ed);
const Attack *ed_attack(const Ed *ed);
const ArmPose *ed_attack_pose(const Ed *ed);
EdKey ed_attack_key(const Ed *ed);
const EdUndo *ed_attack_history(const Ed *ed);
const AttackStats *ed_attack_stats(const Ed *ed);
const char *ed_attack_path(const Ed *ed);
int64_t ed_attack_server_id(const Ed *ed);

/* The preview (EdPlay): pose or swing shown, the blend, play, loop and slow,
 * the seconds into the move played, its phase, the arm as drawn. */
EdShow ed_play_showing(const Ed *ed);
float ed_play_blend(const Ed *ed);
int ed_play_running(const Ed *ed);
int ed_play_looping(const Ed *ed);
int ed_play_slow(const Ed *ed);
float ed_play_time_s(const Ed *ed);
EdPhase ed_play_phase(const Ed *ed);
const ArmRot *ed_play_shown(const Ed *ed);

/* The view (EdView): the camera in use, the window's size in window units. */
const Cam *ed_view_camera(const Ed *ed);
float ed_view_width(const Ed *ed);
float ed_view_height(const Ed *ed);

/* The selection (EdSelection): the selected bone (ARM_*), what the cursor
 * is over (EdPickWhat, -1 when the UI has it), the drag in progress. */
int ed_selected_bone(const Ed *ed);
int ed_selection_hover(const Ed *ed);
EdDrag ed_selection_drag(const Ed *ed);

/* The server panel (EdOnline): its connection (ed_server.h's calls read it
 * and act on it), the list's selected row (-1 none), and the Matches
 * window: open or not, the list shown (PROTO_MATCHES_*), its page as
 * fetched, which page it is (0 the newest), the selected row. */
EdServer *ed_server(Ed *ed);
int ed_server_pick(const Ed *ed);
int ed_matches_is_open(const Ed *ed);
int ed_matches_showing(const Ed *ed);
const ProtoMatchListOk *ed_matches_shown(const Ed *ed);
int ed_matches_page_at(const Ed *ed);
int ed_matches_picked(const Ed *ed);

/* The chain (the loadout being built). */
const EdChain *ed_chain(const Ed *ed);
/* The stock bot the Fight buttons play against (fm_bot_name's index). */
int ed_fight_bot(const Ed *ed);
void ed_fight_choose_bot(Ed *ed, int bot);
/* The fight asked for this frame (ED_FIGHT_*, ED_FIGHT_NONE: none), taken:
 * the program opens it. *match: the match to watch or replay. */
int ed_fight_take(Ed *ed, int64_t *match);
/* The Matches window closes (the match it opened is on screen). */
void ed_matches_close(Ed *ed);
/* The view's extras: the key ghosts, the tip's trail, the dummy. */
void ed_view_extras(Ed *ed, int ghosts, int trail, int opponent);
/* The window's title is set again on the next frame (another room had it). */
void ed_title_forget(Ed *ed);

/* The panels (EdPanelState): the message line and whether it is an error,
 * the guide shown or not (ed_guide_show changes it for this run only;
 * ed_guide_dismiss remembers it), the unsaved-changes question on quitting,
 * an open waiting for a yes (ED_OPEN_NONE: none), the File panel's path,
 * the window's title as last set. */
const char *ed_message(const Ed *ed);
int ed_message_is_error(const Ed *ed);
int ed_guide_is_open(const Ed *ed);
void ed_guide_show(Ed *ed, int open);
int ed_quit_asking(const Ed *ed);
EdOpen ed_open_waiting(const Ed *ed);
const char *ed_path_field(const Ed *ed);
const char *ed_window_title(const Ed *ed);

/* Brings the derived state (stats, swings) up to date with the document. */
void ed_update(Ed *ed);
/* Both cameras back where they start. */
void ed_camera_reset(Ed *ed);
/* Takes what the server's calls that do not wait have come back with (a
 * save makes the document that attack) and says it on the message line. */
void ed_server_results(Ed *ed);

#endif
