/* ed_server: everything the editor says to a fightd, behind one small
 * interface: connect and log in (registering the name on first use, with a
 * key pair that cl_cred keeps), list the attacks (the player's own, private
 * or shared, then those others share), save, load, delete, the loadout, and
 * the matches (the lists, a stored match's replay).
 *
 * ed_server_poll, once a frame, keeps the connection alive while the
 * player poses (ENet needs its pings answered): the client library's cl_poll,
 * which never waits. Calls block (the library's blocking calls), but never for long: the connection
 * and every reply have a deadline of ED_SERVER_TIMEOUT_MS, so a server that is down or stops
 * answering costs the window at most that, once. A network failure (ERR_IO) closes the connection
 * and puts the editor offline: it keeps working on files and says so (status), and
 * ed_server_connect tries again. The server's refusals (a rule broken, not yours) are its verdict
 * and keep the connection. Moving them onto the library's request handles (cl_request, cl_reply) is
 * what would make the editor never wait at all.
 */
#ifndef FIGHT_ED_SERVER_H
#define FIGHT_ED_SERVER_H

#include "cl_net.h"

#define ED_SERVER_TIMEOUT_MS 1500
#define ED_SERVER_LIST_MAX 512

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
} EdServer;

/* Records the address and name (no network yet); address NULL or "" means no
 * server: offline from the start. */
void ed_server_init(EdServer *s, const char *address, const char *name);
/* Connects, logs in (or registers) and fetches the list. */
int ed_server_connect(EdServer *s, Err *e);
void ed_server_close(EdServer *s);

/* Keeps the connection alive between requests (answers the server's pings,
 * hears it close): once a frame. Returns 1 when the server went away just
 * now (the status says so), else 0. */
int ed_server_poll(EdServer *s);

int ed_server_refresh(EdServer *s, Err *e);
/* Saves a (id 0: a new attack; else replaces attack id, which must be yours);
 * the new id and the server's stats come back. The list is refreshed. */
int ed_server_save(EdServer *s, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e);
int ed_server_get(EdServer *s, int64_t id, ProtoAttackInfo *out, Err *e);
int ed_server_delete(EdServer *s, int64_t id, Err *e);
int ed_server_loadout_get(EdServer *s, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);
int ed_server_loadout_set(EdServer *s, const int64_t *ids, int n, Err *e);

/* A page of the server's matches (PROTO_MATCHES_*: live, the player's own
 * stored ones, every stored one), newest first, of ids below before (0: from
 * the newest); and a stored match's replay blob into out[0 ..
 * REPLAY_MAX_BYTES) (fight mode's replay mode plays it). */
int ed_server_matches(EdServer *s, int which, int64_t before, ProtoMatchListOk *out, Err *e);
int ed_server_replay(EdServer *s, int64_t match_id, uint8_t *out, size_t *len, Err *e);

/* The list entry of attack id, or NULL. */
const ProtoListEntry *ed_server_find(const EdServer *s, int64_t id);
/* The Server panel's label for list row i: "#ID NAME (shared)" or
 * "(private)" for the player's own, "#ID NAME by OWNER" for the others',
 * with "##rowI" as its widget id (the UI test clicks rows by it). */
void ed_server_row_label(const EdServer *s, int i, char *label, size_t size);

#endif
