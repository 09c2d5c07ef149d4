/* sv_queue: a bounded queue of byte records from one thread to another.
 *
 * fightd's network thread and its storage thread talk through two of these:
 * requests and match records one way, replies and log lines the other. A
 * record is a header and a body copied in as one (up to SV_QUEUE_RECORD_MAX
 * bytes), taken out whole, in order. The memory is one ring allocated at
 * init: nothing is allocated per record.
 *
 * Neither side may wait for the other while it holds the lock, and the
 * network thread never waits at all: it puts with sv_queue_try_put (a full
 * queue is its answer: "busy") and takes with sv_queue_try_take, woken by
 * the queue's eventfd, which becomes readable whenever a record is put
 * (poll it beside the sockets; sv_queue_clear_wake after waking). The storage
 * thread waits in sv_queue_take and sv_queue_put (a mutex and two condition
 * variables). sv_queue_close wakes every waiter for good.
 */
#ifndef FIGHT_SV_QUEUE_H
#define FIGHT_SV_QUEUE_H

#include "base/err.h"

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#define SV_QUEUE_RECORD_MAX (256 * 1024) /* header and body of one record */

typedef struct SvQueue {
    pthread_mutex_t lock;
    pthread_cond_t readable, writable;
    uint8_t *ring;
    size_t cap, head, used; /* bytes: each record is a u32 length and its bytes */
    long records;           /* in the queue now */
    long refused;           /* try_put calls that found no room */
    int wake_fd;            /* eventfd: readable while records wait (-1: none) */
    int closed;
} SvQueue;

/* A queue of cap bytes (records plus 4 bytes each); wake: make the eventfd. */
int sv_queue_init(SvQueue *q, size_t cap, int wake, Err *e);
void sv_queue_free(SvQueue *q);

/* Appends head[0..head_len) and body[0..body_len) as one record. try_put: 0,
 * or -1 at once when it does not fit now; put waits for room (-1 when the
 * queue is closed, or the record could never fit). */
int sv_queue_try_put(SvQueue *q, const void *head, size_t head_len, const void *body,
                     size_t body_len);
int sv_queue_put(SvQueue *q, const void *head, size_t head_len, const void *body, size_t body_len);

/* Takes the oldest record into out (cap bytes, at least the longest record
 * put): its length, or 0 when there is none (try_take), or, for take, once
 * the queue is closed and empty. take waits for one. */
size_t sv_queue_try_take(SvQueue *q, void *out, size_t cap);
size_t sv_queue_take(SvQueue *q, void *out, size_t cap);

/* Records waiting now. */
long sv_queue_count(SvQueue *q);

/* The eventfd to poll, and its reset after a wake. */
int sv_queue_wake_fd(const SvQueue *q);
void sv_queue_clear_wake(SvQueue *q);

/* No more waiting: take returns what is left, then 0; put returns -1. */
void sv_queue_close(SvQueue *q);

#endif
