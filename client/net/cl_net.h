/* cl_net: the client side of the wire protocol, for fight, fight-bot and tests.
 *
 * A ClNet is one ENet connection to one fightd. Its core never blocks:
 *
 *   cl_poll(c, timeout_ms)    drives the connection: sends what waits (paced
 *                             requests, delayed datagrams of the test-only
 *                             impairment), services ENet, files what arrives;
 *                             it waits at most timeout_ms for something to
 *                             arrive (0: not at all, for a render loop).
 *   cl_request(c, &req, e)    sends a request (or queues it behind the pacing
 *                             bucket) and returns its handle, the request id.
 *   cl_reply(c, id, ...)      CL_PENDING while the reply has not come; then
 *                             ERR_OK with the reply, or the error it became.
 *
 * Replies are filed by request id the moment they arrive, so a reply to one
 * request is never thrown away while another is awaited: any number (up to
 * CL_PENDING_MAX) may be in flight and be taken in any order. A request gets
 * timeout_ms from its sending for its reply (CL_REQUEST_TIMEOUT_MS after
 * cl_connect); then cl_reply says ERR_IO "no reply". A server that stops
 * answering is noticed within CL_PEER_TIMEOUT_MS (ENet's own timeout).
 * Messages that no request claims (an error with request id 0, telling why
 * the server drops the connection; replies to requests sent with cl_send or
 * cl_send_raw) wait in the inbox for cl_recv.
 *
 * The blocking calls are built on that core, for the command-line tools:
 * cl_connect, cl_call (a request and its reply), cl_recv (the next message of
 * the inbox), and the typed calls (cl_attack_save, ...). They poll in slices
 * until their answer or their deadline.
 *
 * Matches: a connection plays or watches one match at a time, through its
 * session (cl_match.h): cl_queue or cl_watch, then cl_poll files match_start,
 * every snapshot (checked against the match's setup) and match_end into it,
 * and cl_match_input sends the fighter's inputs with their history.
 *
 * Pacing: hello_ok announces the server's request rate and burst; requests
 * leave at under CL_PACE_SHARE of the rate and half the burst (the rest
 * absorbs the network bunching them up): one over the bucket waits in the
 * outbox, in order, and cl_poll sends it when the bucket allows, so a batch
 * of any size is never refused for its rate. Inputs are per-tick traffic and
 * are not paced.
 *
 * Accounts: a player is a name and a key pair (cl_cred); register and login
 * sign the connection's challenge from hello_ok. cl_account registers when
 * needed (what saving does), cl_login_as never does (what reading does).
 *
 * Sealed sessions (seal.h): register and login carry this connection's half
 * of the session keys, under the signature, beside the server's from
 * hello_ok; from the login's answer on, every message each way is sealed.
 * cl_transmit seals what goes out (the one way to ENet), cl_event opens what
 * comes in before anything reads it; what does not open is dropped and
 * counted (c->unopened), never filed. While a login is answered no other
 * request leaves the outbox (the server seals from that answer on); an ok
 * answer that comes clear is refused and the connection dropped (a fightd
 * seals it, so something else answered). cl_drop wipes the keys.
 *
 * Retries: every write (attack_save, attack_delete, loadout_set) gets a random
 * write id. When the connection is lost while cl_call waits, it connects again
 * once (within CL_RECONNECT_MS), logs in with the same key and sends the same
 * request, the same write id included: a write that was done before the loss
 * gets its first answer, not a second copy. So a server that is gone is
 * reported after about CL_PEER_TIMEOUT_MS + CL_RECONNECT_MS. Match traffic is
 * never retried: a queue, watch or leave belongs to its connection, and an
 * input is worth nothing on another (a lost connection forfeits the match).
 *
 * Test-only: cl_impair adds latency and loss to what the connection sends and
 * receives (cl_impair.h). Never in a real client.
 *
 * Trust: every reply is checked against its request before cl_reply hands it
 * over (cl_check.h: ids echoed, counts within what was asked, list cursors
 * that move on, names that obey the name rules, replay chunks of the size
 * due); one that fails is ERR_INVALID naming the server and what it sent.
 * The match session checks the match's pushes the same way (cl_match.h).
 * The listing loops (cl_attack_list_each, cl_match_list_each) read at most
 * CL_LIST_PAGES_MAX pages. A server's free text (errors, match_end's) is
 * escaped where it comes in (text_escape_shown: as fightd's log escapes,
 * but a backslash the server wrote stays one, so its quoted names read as it
 * wrote them), so it can be printed as it is. cl_recv's messages are as they came: raw, for
 * tests and tools.
 *
 * Errors: a server's error reply becomes the err.h code of proto_code_to_err
 * and the message "server: CODE: text" (text escaped); c->last_code keeps the wire code
 * (PROTO_E_*, 0 when the last cl_reply did not end in an error reply).
 * Network trouble is ERR_IO naming the server. The ClNet owns nothing the
 * caller passes in; cl_close frees what cl_connect made (and wipes the keys it
 * holds). One ClNet is for one thread.
 */
#ifndef FIGHT_CL_NET_H
#define FIGHT_CL_NET_H

#include "net/cl_check.h"
#include "net/cl_cred.h"
#include "net/cl_impair.h"
#include "net/cl_match.h"
#include "base/err.h"
#include "net/proto.h"
#include "seal/seal.h"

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
#define CL_INBOX_MAX 1024       /* unclaimed messages kept; the oldest go first */
#define CL_PENDING_MAX 256      /* requests awaiting their replies */
#define CL_PENDING 1            /* cl_reply: not yet */
#define CL_SOURCE_MAX 47        /* "127.0.0.2": the local address to send from */
#define CL_LIST_PAGES_MAX 4096  /* pages one listing reads at most (204,800 attacks) */

typedef enum ClRequestState {
    CL_REQ_FREE = 0,
    CL_REQ_QUEUED = 1, /* in the outbox, waiting for the pacing bucket */
    CL_REQ_SENT = 2,   /* waiting for its reply */
    CL_REQ_DONE = 3,   /* reply filed */
    CL_REQ_FAILED = 4, /* no reply: the deadline passed, or the connection went */
    CL_REQ_DROPPED = 5 /* cl_forget: its reply is thrown away when it comes */
} ClRequestState;

typedef struct ClPendingReq {
    uint32_t id;
    uint8_t type; /* the request's */
    uint8_t state;
    ClAsk ask;            /* what its reply is checked against */
    uint8_t lost;         /* FAILED: the connection went (else the deadline passed) */
    enet_uint32 since;    /* ENet time it was queued, then sent */
    enet_uint32 deadline; /* ENet time: sent + timeout_ms */
    int timeout_ms;       /* the connection's timeout_ms when it was asked */
    ENetPacket *packet;   /* QUEUED: the request; DONE: the reply */
} ClPendingReq;

typedef struct ClNet {
    ENetHost *host;
    ENetPeer *peer;
    char server[CL_SERVER_MAX + 1];
    char software[PROTO_MAX_SOFTWARE + 1];
    char source[CL_SOURCE_MAX + 1]; /* "" : any local address */
    int connected;
    int lost;       /* the connection went away (not a reply timeout): worth one reconnect */
    int timeout_ms; /* per reply; CL_REQUEST_TIMEOUT_MS after cl_connect */
    uint32_t next_id;
    uint8_t last_code; /* PROTO_E_* of the last error reply taken, or 0 */
    ProtoHelloOk server_hello;
    /* Pacing: a token bucket under the server's. */
    double pace_rate, pace_burst, tokens, refill_at;
    long paced_ms; /* time requests spent in the outbox, for reports */
    /* Requests in flight, and the outbox (their order: ids increase). */
    ClPendingReq pending[CL_PENDING_MAX];
    int pending_count;
    /* Unclaimed messages. */
    ENetPacket *inbox[CL_INBOX_MAX];
    int inbox_head, inbox_count;
    long inbox_dropped;
    char notice[PROTO_MAX_TEXT + 1]; /* the last error with request id 0, or "" */
    int reconnects;
    void (*waiting)(void *ctx); /* cl_while_waiting */
    void *waiting_ctx;
    /* The account logged in on this connection (has_key 0: none). */
    int has_key;
    ClKey key;
    int64_t player;
    /* The sealed session (see "Sealed sessions"). */
    SealKx kx; /* our half of the session keys (its secret wiped once they are made) */
    Seal seal;
    int cipher_wish; /* 0: the fastest both ends run (seal_choose); tests and fight-bench set one */
    long unopened; /* datagrams dropped because they did not open */
    ClMatch match; /* the match session */
    int rig_loaded;
    Rig rig; /* the built-in rig, for the session's match setups */
    ClImpair impair;
    uint64_t impair_rng;
    ClLine line_out, line_in; /* delayed datagrams while impaired */
    ProtoMsg msg;             /* the reply of the calls that return a large one */
    ProtoMsg scratch;         /* what cl_poll decodes, and the session's requests */
    uint8_t buf[PROTO_MAX_MESSAGE];
} ClNet;

/* "host:port" or "host" (port 7777) into its parts. */
int cl_parse_server(const char *server, char *host, size_t host_size, uint16_t *port, Err *e);

/* Connects to server ("host:port") and exchanges hellos as software/version
 * ("fight-bot", "0.1.0"). timeout_ms <= 0 means CL_CONNECT_TIMEOUT_MS. Blocks
 * until then. cl_connect_from does the same from a local address of this
 * machine (source, "127.0.0.2"; NULL or "": any), so that a load generator
 * can be many hosts on the loopback. */
int cl_connect(ClNet *c, const char *server, const char *software, int timeout_ms, Err *e);
int cl_connect_from(ClNet *c, const char *server, const char *source, const char *software,
                    int timeout_ms, Err *e);
void cl_close(ClNet *c);

/* ---- the core: never blocks longer than asked ---- */

/* Sends what waits and files what arrives, waiting up to timeout_ms (0: not
 * at all) for the first message; returns the count of messages filed (0 or
 * more), or ERR_IO once the connection is lost (c->lost). */
int cl_poll(ClNet *c, int timeout_ms, Err *e);

/* Gives req the next request id (and a write a random write id when it has
 * none) and sends it, or queues it behind the pacing bucket; returns the id
 * (never 0), or 0 with e set (not connected, CL_PENDING_MAX in flight, a
 * message that does not encode). */
uint32_t cl_request(ClNet *c, ProtoMsg *req, Err *e);
/* The reply to request id: CL_PENDING while it has not come; ERR_OK with
 * *reply (may be NULL) when it is of type expect; an error reply as an error
 * (c->last_code its wire code); another type ERR_INVALID; no reply by the
 * deadline, or a lost connection, ERR_IO. Anything but CL_PENDING frees the
 * handle. An unknown id is ERR_NOTFOUND. */
int cl_reply(ClNet *c, uint32_t id, int expect, ProtoMsg *reply, Err *e);
/* Gives up on request id: its reply, when it comes, is thrown away. */
void cl_forget(ClNet *c, uint32_t id);
/* Requests sent or queued whose replies have not been taken. */
int cl_in_flight(const ClNet *c);

/* ---- blocking conveniences, on the core ---- */

/* fn(ctx) runs while a blocking call on c waits for its reply, about every
 * 20 ms: a program that holds many connections services
 * the others there (fight-bot's bots, while one of them logs in on a server
 * slow to commit), or ENet gives them up after CL_PEER_TIMEOUT_MS without a
 * poll. NULL stops it; cl_connect starts without. */
void cl_while_waiting(ClNet *c, void (*fn)(void *ctx), void *ctx);

/* Sends req and polls until its reply (others are filed, never dropped). An
 * error reply is returned as an error (see above), any other reply type than
 * expect too. On a lost connection it connects again once (see "Retries"). */
int cl_call(ClNet *c, ProtoMsg *req, int expect, ProtoMsg *reply, Err *e);

/* Low level, for pipelining tests and tools: cl_send gives m its ids like
 * cl_request, waits for the pacing bucket and sends it, without filing a
 * handle: its reply goes to the inbox. cl_send_raw sends bytes as they are
 * (channel PROTO_CHANNEL_TICK unreliably, the other reliably). cl_recv takes
 * the inbox's oldest message, polling up to timeout_ms for one. */
int cl_send(ClNet *c, ProtoMsg *m, Err *e);
int cl_send_raw(ClNet *c, const uint8_t *bytes, size_t len, int channel, Err *e);
int cl_recv(ClNet *c, ProtoMsg *out, int timeout_ms, Err *e);

/* The round-trip time ENet measures, milliseconds (0 before the first). */
double cl_ping_ms(const ClNet *c);

/* Test only: impairs the connection (cl_impair.h); NULL turns it off. */
void cl_impair(ClNet *c, const ClImpair *impair);

/* ---- accounts ---- */

/* Register key's name with it (*created: a new player, 0 when the name had
 * this key already) or log in with it, signing this connection's challenge. */
int cl_register(ClNet *c, const ClKey *key, int64_t *player, int *created, Err *e);
int cl_login(ClNet *c, const ClKey *key, int64_t *player, Err *e);
/* What they send: fills m (PROTO_REGISTER or PROTO_LOGIN, with its name and,
 * for register, its public key) with this connection's half of the session
 * keys and its cipher (seal_choose from hello_ok's ciphers and
 * c->cipher_wish), and key's signature over the challenge, both halves, the
 * ciphers, the name and the key; and arms the seal with them (a fresh half
 * each time until the session is sealed): an ok answer comes sealed, and
 * everything after it both ways. For tests that make their own logins too. */
int cl_auth_sign(ClNet *c, ProtoMsg *m, const ClKey *key, Err *e);

/* Logs in as name with this machine's key for it, making the key and
 * registering name when needed (no key here, or no such player there):
 * *registered (may be NULL) is 1 when the server made a new player. A name
 * taken by another key says whether this machine holds a key for it. */
int cl_account(ClNet *c, const char *name, int *registered, Err *e);
/* Logs in as name, never registering: ERR_NOTFOUND "no account ..." when this
 * machine has no key for name, or the server no player of that name. */
int cl_login_as(ClNet *c, const char *name, Err *e);

/* ---- attacks and loadouts (blocking) ---- */

/* id 0 creates. shared: 1, 0, or CL_KEEP_PRIVACY (an update keeps the
 * attack's privacy; a new attack is shared). The reply's id and
 * server-computed stats come back. */
int cl_attack_save(ClNet *c, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e);
/* The same, with the whole reply: id, privacy as it is now, stats. */
int cl_attack_put(ClNet *c, int64_t id, int shared, const Attack *a, ProtoAttackSaved *out, Err *e);
int cl_attack_get(ClNet *c, int64_t id, ProtoAttackInfo *out, Err *e);
int cl_attack_list(ClNet *c, int which, int64_t after, int limit, ProtoAttackListOk *out, Err *e);
/* A listing: the pages of one list, asked one after the other, for a loop
 * that blocks (cl_attack_list_each) or one that does not (the editor's).
 * cl_listing_ask fills req with the next page's request (ERR_LIMIT past
 * CL_LIST_PAGES_MAX pages: a list that moves on but never ends); send it
 * with cl_call, or cl_request and cl_reply (which check that the page moves
 * on: see Trust); cl_listing_next takes the page's cursor and says whether
 * another page follows (1) or the list has ended (0). type is
 * PROTO_ATTACK_LIST or PROTO_MATCH_LIST; which its list. */
typedef struct ClListing {
    uint8_t type, which;
    uint64_t cursor; /* the next page's after_id or before_id */
    int pages;       /* asked for so far */
} ClListing;
void cl_listing_init(ClListing *l, int type, int which);
int cl_listing_ask(ClNet *c, ClListing *l, ProtoMsg *req, Err *e);
int cl_listing_next(ClListing *l, const ProtoMsg *page);

/* The whole list (PROTO_LIST_MINE, _SHARED), page after page, in id order:
 * fn(entry, ctx) for each of the first limit (0: every one) until fn returns
 * nonzero (fn must not use c: the page is c->msg). Returns the count seen,
 * or a negative ERR_* with e set: a page
 * that does not move on (see Trust), or ERR_LIMIT past CL_LIST_PAGES_MAX
 * pages. */
long cl_attack_list_each(ClNet *c, int which, long limit,
                         int (*fn)(const ProtoListEntry *en, void *ctx), void *ctx, Err *e);
int cl_attack_delete(ClNet *c, int64_t id, Err *e);
int cl_loadout_set(ClNet *c, const int64_t *ids, int n, Err *e);
int cl_loadout_get(ClNet *c, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e);

/* ---- matches and replays (blocking) ---- */

/* One page of matches (PROTO_MATCHES_LIVE, _MINE, _RECENT), ids below before
 * (0: from the newest). */
int cl_match_list(ClNet *c, int which, int64_t before, int limit, ProtoMatchListOk *out, Err *e);
/* The whole list, page after page, newest first: fn(entry, ctx) for each of
 * the first limit (0: every one) until fn returns nonzero. Requests keep to
 * the server's pace (see Pacing), so a long list never trips its rate limit.
 * Returns the count seen, or a negative ERR_* with e set (as
 * cl_attack_list_each). */
long cl_match_list_each(ClNet *c, int which, long limit,
                        int (*fn)(const ProtoMatchInfo *m, void *ctx), void *ctx, Err *e);
/* ---- the match session (cl_match.h), driven with this connection's clock
 * and socket ---- */

/* Monotonic seconds: the clock of arrival times. */
double cl_now_s(void);

/* Asks for a match (q as the protocol's queue message) or to watch one:
 * returns the request's handle (cl_reply takes its ok), 0 with e set when
 * the session is not NONE or OVER (one match at a time) or the request
 * cannot go. */
uint32_t cl_queue(ClNet *c, const ProtoQueue *q, Err *e);
uint32_t cl_watch(ClNet *c, int64_t match_id, Err *e);
/* Leaves the queue, stops watching (the session goes back to NONE) or
 * concedes the match (match_end follows). A handle, or 0 with e. */
uint32_t cl_leave(ClNet *c, Err *e);

/* The session, to read. */
const ClMatch *cl_match(const ClNet *c);
/* OVER, FAILED (or a refused QUEUED) back to NONE, to queue again. */
void cl_match_done(ClNet *c);

/* The age-th newest snapshot (0 the newest), or NULL. */
const ClSnapshot *cl_match_snapshot(const ClNet *c, int age);
/* The newest state: the newest snapshot's, else the match's initial state. */
const MatchState *cl_match_state(const ClNet *c);

/* The tick the server is at now, as a real number (negative in the lead-in). */
double cl_match_server_tick(const ClNet *c);
/* The tick an input made now is for: the server's tick now plus the input
 * delay (0 in the lead-in). Every tick from input_next up to it is due an
 * input; a caller that gives one a tick calls cl_match_input for each. */
uint32_t cl_match_next_tick(const ClNet *c);
/* Records bits (PROTO_IN_* / INPUT_*) as the input of tick and sends the
 * last PROTO_INPUT_HISTORY ticks. tick must be at least input_next (ticks in
 * between hold the last bits) and at most input_next + CL_INPUT_RING / 2.
 * ERR_STATE when not fighting a live match. */
int cl_match_input(ClNet *c, uint32_t tick, uint8_t bits, Err *e);

/* Of the last CL_LOSS_WINDOW ticks up to the newest snapshot, the share whose
 * snapshot never came (0 .. 1). */
double cl_match_loss(const ClNet *c);

/* A stored match's whole replay blob into out[0..cap) (REPLAY_MAX_BYTES
 * always suffices), asking for CL_REPLAY_WINDOW chunks at a time; *len its
 * size. ERR_LIMIT when cap is too small; ERR_INVALID for a chunk that is
 * not the one asked for, is short, or tells another total than the first
 * (the message names the match, the byte and the sizes). */
#define CL_REPLAY_WINDOW 4
int cl_replay_fetch(ClNet *c, int64_t match_id, uint8_t *out, size_t cap, size_t *len, Err *e);

#endif
