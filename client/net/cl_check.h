/* cl_check: what a client trusts of what a server says, in one place.
 *
 * The codec checks a message's shape (sizes, caps, enums, finite floats);
 * this checks a reply against the request it answers, and a match's pushes
 * against the queue or watch that asked for them, so that a server that is
 * broken or hostile is refused with a sentence naming what it sent, instead
 * of being followed into a loop, a flood or a forged line on a terminal:
 *
 *   ids        a reply names what was asked: the attack saved (an update's
 *              id, a new one's not 0), fetched, the replay's match and its
 *              offset; a watch's match_start the match watched.
 *   counts     a page holds at most the limit asked; a replay chunk holds
 *              exactly what the blob has left from its offset, up to
 *              PROTO_REPLAY_CHUNK (a short one is named with its match,
 *              offset and the sizes due and sent).
 *   paging     a page's entries lie after its cursor, in order, and the
 *              next page's cursor moves past this one (an attack list's up,
 *              a match list's down): a list that does not move is refused,
 *              not asked again.
 *   names      players', fighters' and attacks' names obey text.h's name
 *              rules (no control, no bidirectional control, valid UTF-8);
 *              an attack fetched is checked whole (attack_check).
 *   numbers    stats, ticks, rounds within what the rules can make.
 *   matches    a match_start fits its request: a fighter's side 0 or 1 at
 *              tick 0, a spectator's side 2 within the rules' ticks; the
 *              rules it asked for; input delay and lead-in within bounds.
 *
 * Text that is not a name (an error's, a match_end's) is escaped
 * (text_escape) where it comes in instead of refused. Nothing here
 * allocates or blocks.
 */
#ifndef FIGHT_CL_CHECK_H
#define FIGHT_CL_CHECK_H

#include "base/err.h"
#include "net/proto.h"
#include "sim/rig.h"

#include <stdint.h>

#define CL_START_DELAY_MAX 60      /* ticks of input delay a match_start may ask for */
#define CL_START_LEAD_MAX 600      /* ticks of lead-in: 10 s */
#define CL_STATS_TICKS_MAX 600     /* a swing's startup, active or recovery ticks, at most */
#define CL_STATS_REACH_MAX 10.0f   /* metres */
#define CL_STATS_SPEED_MAX 1000.0f /* metres a second */

/* What a reply is checked against: the request's fields it must echo or keep
 * within. */
typedef struct ClAsk {
    uint8_t type;    /* the request's type */
    uint8_t which;   /* a list's */
    uint8_t limit;   /* a list's page size */
    uint64_t id;     /* the attack (save: 0 for a new one; get, delete), the match
                        (replay_get, watch), or the list's cursor */
    uint32_t offset; /* replay_get */
} ClAsk;

/* The ask of request req (as sent). */
void cl_check_ask(const ProtoMsg *req, ClAsk *out);

/* m, a reply of the type the request expects, against ask: ERR_OK, or
 * ERR_INVALID (ERR_VERSION for a hello_ok of another protocol) with a message
 * that names server and what is wrong. rig checks an attack fetched. */
int cl_check_reply(const ClAsk *ask, const ProtoMsg *m, const Rig *rig, const char *server, Err *e);

/* A match_start against the request that asked for it: watch_id > 0 for a
 * watch of that match, else the queue q. ERR_INVALID naming the field. */
int cl_check_start(const ProtoMatchStart *s, int64_t watch_id, const ProtoQueue *q, Err *e);

/* The most ticks a match under options (resolved) can last: every round it
 * may have, each to its time limit, with the breaks between. */
uint32_t cl_check_max_ticks(const MatchOptions *o);

/* A server's free text (an error's, a match_end's), escaped in place
 * (text_escape_shown: a backslash the server wrote stays one): it
 * keeps its cap, and a text that no longer fits ends in "...". */
void cl_check_text(char *text, size_t cap);

#endif
