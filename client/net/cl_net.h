/* cl_net: the client side of the wire protocol, for fight, fight-bot and tests.
 *
 * A ClNet is one ENet connection to one fightd. cl_connect connects and says
 * hello within a deadline; every call after it sends one request and waits for
 * the reply with the same request id. A server that stops answering is reported
 * within CL_PEER_TIMEOUT_MS (ENet's own timeout, set on the peer) or
 * timeout_ms for a reply, whichever comes first: never a long hang.
 *
 * Errors: a server's error reply becomes the err.h code of proto_code_to_err
 * and the message "server: CODE: text"; c->last_code keeps the wire code
 * (PROTO_E_*, 0 when the last call did not end in an error reply). Network
 * trouble is ERR_IO naming the server. The ClNet owns nothing the caller passes
 * in; cl_close frees what cl_connect made.
 */
#ifndef FIGHT_CL_NET_H
#define FIGHT_CL_NET_H

#include "err.h"
#include "proto.h"

#include <enet/enet.h>
#include <stdint.h>

#define CL_DEFAULT_SERVER "127.0.0.1:7777"
#define CL_SERVER_MAX 96 /* "host:port" */
#define CL_CONNECT_TIMEOUT_MS 3000
#define CL_REQUEST_TIMEOUT_MS 5000
#define CL_PEER_TIMEOUT_MS 3000 /* ENet drops a silent server after this */

typedef struct ClNet {
    ENetHost *host;
    ENetPeer *peer;
    char server[CL_SERVER_MAX + 1];
    int connected;
    int timeout_ms; /* per reply; CL_REQUEST_TIMEOUT_MS after cl_connect */
    uint32_t next_id;
    uint8_t last_code; /* PROTO_E_* of the last error reply, or 0 */
    ProtoHello server_hello;
    uint8_t buf[PROTO_MAX_MESSAGE];
} ClNet;

/* "host:port" or "host" (port 7777) into its parts. */
int cl_parse_server(const char *server, char *host, size_t host_size, uint16_t *port, Err *e);

/* Connects to server ("host:port") and exchanges hellos as software/version
 * ("fight-bot", "0.1.0"). timeout_ms <= 0 means CL_CONNECT_TIMEOUT_MS. */
int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e);
void cl_close(ClNet *c);

/* Low level, for pipelining and for tests. cl_send gives m the next request id
 * and sends it (inputs on the tick channel, the rest reliably). cl_send_raw sends
 * bytes as they are. cl_recv waits up to timeout_ms for the next message. */
int cl_send(ClNet *c, ProtoMsg *m, Err *e);
int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e);
int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e);

/* Sends req and waits for its reply (other ids are skipped). An error reply is
 * returned as an error (see above), any other reply type than expect too. */
int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e);

int cl_register(ClNet *c, const char *name, uint8_t token[PROTO_TOKEN_BYTES], int64_t *player,
                Err *e);
int cl_login(ClNet *c, const char *name, const uint8_t token[PROTO_TOKEN_BYTES], int64_t *player,
             Err *e);
/* Logs in as name with the token stored for this server (cl_cred), or, when
 * none is stored, registers name and stores the new token. *registered says
 * which happened (may be NULL). */
int cl_account(ClNet *c, const char *name, int *registered, Err *e);

/* id 0 creates; the reply's id and server-computed stats come back. */
int cl_attack_save(ClNet *c, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e);
int cl_attack_get(ClNet *c, int64_t id, ProtoAttackInfo *out, Err *e);
int cl_attack_list(ClNet *c, int which, int64_t after, int limit, ProtoAttackListOk *out, Err *e);
int cl_attack_delete(ClNet *c, int64_t id, Err *e);
int cl_loadout_set(ClNet *c, const int64_t *ids, int n, Err *e);
int cl_loadout_get(ClNet *c, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);

#endif
