/* ed_server: everything the editor says to a fightd, behind one small
 * interface: connect and log in (registering the name on first use, with a
 * key pair that cl_cred keeps), list the attacks (the player's own, private
 * or shared, then those others share), save, load, delete, the loadout, and
 * the matches (the lists, a stored match's replay).
 *
 * The calls a player makes most, the list, save and delete, never wait: they
 * go through the client library's non-blocking core (cl_request, cl_reply),
 * as a match does. ed_server_refresh, _save and _delete start one (a call:
 * one at a time; another is ERR_STATE while it is in flight) and return;
 * ed_server_poll, once a frame, drives the connection (ENet's pings, a server
 * that goes away) and the call, page after page of a list; the panel shows
 * what is in flight (ed_server_doing) and the result comes to the editor's
 * frame through ed_server_take. A save or a delete that succeeds fetches the
 * list again as its own call; the list shown stays the last whole one until
 * the new one is complete.
 *
 * The other calls (connect, get, the loadout, the matches and a replay) still
 * block (the library's blocking calls), but never for long: the connection
 * and every reply have a deadline of ED_SERVER_TIMEOUT_MS, so a server that
 * is down or stops answering costs the window at most that, once. A network
 * failure (ERR_IO) closes the connection and puts the editor offline: it
 * keeps working on files and says so (status), and ed_server_connect tries
 * again. The server's refusals (a rule broken, not yours) are its verdict
 * and keep the connection; so does a reply the library refuses (cl_check.h).
 */
#ifndef FIGHT_ED_SERVER_H
#define FIGHT_ED_SERVER_H

#include "net/cl_net.h"

/* A connection's handshake and login and a blocking reply: the library's
 * connect deadline. 1.5 s was too short for a loaded machine (the sanitizer
 * build of the UI tests beside a compile left the editor offline). */
#define ED_SERVER_TIMEOUT_MS CL_CONNECT_TIMEOUT_MS
/* The calls that do not wait cost the window nothing while they are out, so
 * they may wait as long as the library's own requests: a busy server (or a
 * busy machine) answers a save in more than ED_SERVER_TIMEOUT_MS. */
#define ED_SERVER_CALL_TIMEOUT_MS CL_REQUEST_TIMEOUT_MS
#define ED_SERVER_LIST_MAX 512

/* The calls that do not wait. */
typedef enum EdCall {
    ED_CALL_NONE = 0,
    ED_CALL_LIST = 1, /* the player's attacks, then those others share */
    ED_CALL_SAVE = 2,
    ED_CALL_DELETE = 3
} EdCall;

/* A call's result, as ed_server_take hands it over. */
typedef struct EdServerDone {
    int call; /* EdCall */
    int rc;   /* ERR_OK, or the error (msg) */
    char msg[ERR_MSG_MAX];
    int64_t id;        /* SAVE: the attack as saved; DELETE: the attack deleted */
    int shared;        /* SAVE: its privacy now */
    AttackStats stats; /* SAVE: the server's stats */
    Attack attack;     /* SAVE: the attack as sent */
} EdServerDone;

typedef struct EdServer {
    char address[CL_SERVER_MAX + 1]; /* "" when the editor was opened without a server */
    char name[PROTO_MAX_NAME + 1];
    int online;
    ClNet net;
    char status[ERR_MSG_MAX + CL_SERVER_MAX +
                96]; /* one line for the panel: where we are, or why offline */
    int list_count;
    ProtoListEntry list[ED_SERVER_LIST_MAX]; /* mine first (by id), then shared by others */
    int mine_count;                          /* list[0 .. mine_count) are the player's */
    int call_timeout_ms;                     /* a call's deadline: ED_SERVER_CALL_TIMEOUT_MS */
    /* The call in flight (call 0: none). */
    int call;
    uint32_t request;  /* its request's handle */
    double since;      /* cl_now_s() when it began */
    ClListing listing; /* LIST: the page being read */
    int fresh_count, fresh_mine;
    ProtoListEntry fresh[ED_SERVER_LIST_MAX]; /* LIST: the list as it comes */
    ProtoMsg msg;                             /* the request, then its reply */
    EdServerDone doing;                       /* what the result will say */
    int done_ready;
    EdServerDone done; /* the last result, until taken */
} EdServer;

/* Records the address and name (no network yet); address NULL or "" means no
 * server: offline from the start. */
void ed_server_init(EdServer *s, const char *address, const char *name);
/* Connects and logs in (or registers), then starts fetching the list. */
int ed_server_connect(EdServer *s, Err *e);
void ed_server_close(EdServer *s);

/* Keeps the connection alive (answers the server's pings, hears it close)
 * and drives the call in flight: once a frame. Returns 1 when the server
 * went away just now (the status says so), else 0. */
int ed_server_poll(EdServer *s);
/* 1 with *out when a call has finished since the last take. */
int ed_server_take(EdServer *s, EdServerDone *out);
/* The call in flight in words, for the panel ("saving \"Thrust\"... 0.4 s"),
 * or NULL when there is none. */
const char *ed_server_doing(const EdServer *s, char *buf, size_t size);

/* Start a call (ERR_STATE offline or while another is in flight). refresh:
 * the list again. save: a (id 0: a new attack; else replaces attack id,
 * which must be yours), shared or private; the result has the new id and
 * the server's stats, and the list is fetched again. delete: attack id. */
int ed_server_refresh(EdServer *s, Err *e);
int ed_server_save(EdServer *s, int64_t id, int shared, const Attack *a, Err *e);
int ed_server_delete(EdServer *s, int64_t id, Err *e);

/* Blocking, within ED_SERVER_TIMEOUT_MS. */
int ed_server_get(EdServer *s, int64_t id, ProtoAttackInfo *out, Err *e);
int ed_server_loadout_get(EdServer *s, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);
int ed_server_loadout_set(EdServer *s, const int64_t *ids, int n, Err *e);

/* A page of the server's matches (PROTO_MATCHES_*: live, the player's own
 * stored ones, every stored one), newest first, of ids below before (0: from
 * the newest); and a stored match's replay blob into out[0 ..
 * REPLAY_MAX_BYTES) (fight mode's replay mode plays it). */
int ed_server_matches(EdServer *s, int which, int64_t before, ProtoMatchListOk *out, Err *e);
int ed_server_replay(EdServer *s, int64_t match_id, uint8_t *out, size_t *len, Err *e);

/* What the server panel shows, for the editor and the tests: online or not,
 * the status line, the call in flight (ED_CALL_NONE: none), whether a list
 * entry is one of the player's own (list[0 .. mine_count)), how many are. */
int ed_server_online(const EdServer *s);
const char *ed_server_status(const EdServer *s);
EdCall ed_server_call(const EdServer *s);
int ed_server_is_mine(const EdServer *s, const ProtoListEntry *le);
int ed_server_mine_count(const EdServer *s);
/* List row i (mine first, then shared by others), or NULL; the row of an
 * entry of the list. */
const ProtoListEntry *ed_server_row(const EdServer *s, int i);
int ed_server_row_of(const EdServer *s, const ProtoListEntry *le);
/* The connection (a match the editor opens goes on it). */
ClNet *ed_server_net(EdServer *s);
/* The deadline of the calls that do not wait from now on, and of the
 * blocking calls' replies until the next such call (a test on a busy
 * machine gives a held call longer). */
void ed_server_set_timeout(EdServer *s, int timeout_ms);

/* The list entry of attack id, or NULL. */
const ProtoListEntry *ed_server_find(const EdServer *s, int64_t id);
/* The Server panel's label for list row i: "#ID NAME (shared)" or
 * "(private)" for the player's own, "#ID NAME by OWNER" for the others',
 * with "##rowI" as its widget id (the UI test clicks rows by it). */
void ed_server_row_label(const EdServer *s, int i, char *label, size_t size);

#endif
