/* cl_net: the client side of the wire protocol, for fight, fight-bot and tests.
 *
 * A ClNet is one ENet connection to one fightd. cl_connect connects and says
 * hello within a deadline; every call after it sends one request and waits for
 * the reply with the same request id (cl_call, the one place where requests
 * meet their replies). A server that stops answering is reported within
 * CL_PEER_TIMEOUT_MS (ENet's own timeout, set on the peer) or timeout_ms for a
 * reply, whichever comes first: never a long hang.
 *
 * Pacing: hello_ok announces the server's request rate and burst; cl_send
 * keeps under CL_PACE_SHARE of the rate and half the burst (the rest absorbs
 * the network bunching requests up), waiting before a request when it must,
 * so a batch of any size is never refused for its rate. While it waits it
 * keeps servicing ENet (acknowledging, resending); what arrives meanwhile
 * waits in the inbox, which cl_recv reads first.
 *
 * Accounts: a player is a name and a key pair (cl_cred); register and login
 * sign the connection's challenge from hello_ok. cl_account registers when
 * needed (what saving does), cl_login_as never does (what reading does).
 *
 * Retries: every write (attack_save, attack_delete, loadout_set) gets a random
 * write id. When the connection is lost while a call waits, cl_call connects
 * again once (within CL_RECONNECT_MS), logs in with the same key and sends the
 * same request, the same write id included: a write that was done before the
 * loss gets its first answer, not a second copy. So a server that is gone is
 * reported after about CL_PEER_TIMEOUT_MS + CL_RECONNECT_MS.
 *
 * Errors: a server's error reply becomes the err.h code of proto_code_to_err
 * and the message "server: CODE: text"; c->last_code keeps the wire code
 * (PROTO_E_*, 0 when the last call did not end in an error reply). Network
 * trouble is ERR_IO naming the server. The ClNet owns nothing the caller passes
 * in; cl_close frees what cl_connect made (and wipes the key it holds).
 */
#ifndef FIGHT_CL_NET_H
#define FIGHT_CL_NET_H

#include "cl_cred.h"
#include "err.h"
#include "proto.h"

#include <enet/enet.h>
#include <stdint.h>

#define CL_DEFAULT_SERVER "127.0.0.1:7777"
#define CL_SERVER_MAX 96 /* "host:port" */
#define CL_CONNECT_TIMEOUT_MS 3000
#define CL_REQUEST_TIMEOUT_MS 5000
#define CL_PEER_TIMEOUT_MS 2000 /* ENet drops a silent server after this */
#define CL_RECONNECT_MS 1500    /* one attempt to connect again after a lost connection */
#define CL_PACE_SHARE 0.9       /* of the server's announced rate */
#define CL_KEEP_PRIVACY (-1)    /* cl_attack_save: an update keeps the attack's privacy */
#define CL_INBOX_MAX 256        /* messages received while waiting to send */

typedef struct ClNet {
    ENetHost *host;
    ENetPeer *peer;
    char server[CL_SERVER_MAX + 1];
    char software[PROTO_MAX_SOFTWARE + 1];
    int connected;
    int lost;       /* the connection went away (not a reply timeout): worth one reconnect */
    int timeout_ms; /* per reply; CL_REQUEST_TIMEOUT_MS after cl_connect */
    uint32_t next_id;
    uint8_t last_code; /* PROTO_E_* of the last error reply, or 0 */
    ProtoHelloOk server_hello;
    /* Pacing: a token bucket under the server's. */
    double pace_rate, pace_burst, tokens, refill_at;
    long paced_ms; /* time spent waiting for the bucket, for reports */
    ENetPacket *inbox[CL_INBOX_MAX];
    int inbox_head, inbox_count;
    int reconnects;
    /* The account logged in on this connection (has_key 0: none). */
    int has_key;
    ClKey key;
    int64_t player;
    uint8_t buf[PROTO_MAX_MESSAGE];
} ClNet;

/* "host:port" or "host" (port 7777) into its parts. */
int cl_parse_server(const char *server, char *host, size_t host_size, uint16_t *port, Err *e);

/* Connects to server ("host:port") and exchanges hellos as software/version
 * ("fight-bot", "0.1.0"). timeout_ms <= 0 means CL_CONNECT_TIMEOUT_MS. */
int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e);
void cl_close(ClNet *c);

/* Low level, for pipelining and for tests. cl_send gives m the next request id
 * (and a write a random write id when it has none), waits for the pacing
 * bucket and sends it (inputs on the tick channel, the rest reliably).
 * cl_send_raw sends bytes as they are. cl_recv waits up to timeout_ms for the
 * next message. */
int cl_send(ClNet *c, ProtoMsg *m, Err *e);
int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e);
int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e);

/* Sends req and waits for its reply (other ids are skipped). An error reply is
 * returned as an error (see above), any other reply type than expect too. */
int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e);

/* Register key's name with it (*created: a new player, 0 when the name had
 * this key already) or log in with it, signing this connection's challenge. */
int cl_register(ClNet *c, const ClKey *key, int64_t *player, int *created, Err *e);
int cl_login(ClNet *c, const ClKey *key, int64_t *player, Err *e);

/* Logs in as name with this machine's key for it, making the key and
 * registering name when needed (no key here, or no such player there):
 * *registered (may be NULL) is 1 when the server made a new player. A name
 * taken by another key says whether this machine holds a key for it. */
int cl_account(ClNet *c, const char *name, int *registered, Err *e);
/* Logs in as name, never registering: ERR_NOTFOUND "no account ..." when this
 * machine has no key for name, or the server no player of that name. */
int cl_login_as(ClNet *c, const char *name, Err *e);

/* id 0 creates. shared: 1, 0, or CL_KEEP_PRIVACY (an update keeps the
 * attack's privacy; a new attack is shared). The reply's id and
 * server-computed stats come back. */
int cl_attack_save(ClNet *c, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e);
/* The same, with the whole reply: id, privacy as it is now, stats. */
int cl_attack_put(ClNet *c, int64_t id, int shared, const Attack *a, ProtoAttackSaved *out, Err *e);
int cl_attack_get(ClNet *c, int64_t id, ProtoAttackInfo *out, Err *e);
int cl_attack_list(ClNet *c, int which, int64_t after, int limit, ProtoAttackListOk *out, Err *e);
int cl_attack_delete(ClNet *c, int64_t id, Err *e);
int cl_loadout_set(ClNet *c, const int64_t *ids, int n, Err *e);
int cl_loadout_get(ClNet *c, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);

#endif
