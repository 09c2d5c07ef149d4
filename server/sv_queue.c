/* sv_queue: the ring, its lock and its wake-ups (see sv_queue.h). */
#define _GNU_SOURCE
#include "server/sv_queue.h"

#include "base/mem.h"

#include <errno.h>
#include <string.h>
#include <sys/eventfd.h>
#include <unistd.h>

int sv_queue_init(SvQueue *q, size_t cap, int wake, Err *e)
{
    memset(q, 0, sizeof *q);
    q->wake_fd = -1;
    q->ring = mem_alloc(cap);
    if (!q->ring)
        return err_set(e, ERR_NOMEM, "out of memory for a queue of %zu bytes", cap);
    q->cap = cap;
    if (wake && (q->wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) < 0) {
        int err = errno;
        mem_free(q->ring);
        q->ring = NULL;
        return err_set(e, ERR_IO, "eventfd: %s", strerror(err));
    }
    /* Priority inheritance: the network thread runs at a real-time priority
     * and takes this lock for a memcpy; without it, a storage or log thread
     * preempted while holding the lock (by any busy process on the machine)
     * holds the tick back for as long as the scheduler leaves it waiting:
     * 20 to 37 ms seen in test_load while the swarm verified its replays. */
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&q->lock, &attr);
    pthread_mutexattr_destroy(&attr);
    pthread_cond_init(&q->readable, NULL);
    pthread_cond_init(&q->writable, NULL);
    return ERR_OK;
}

void sv_queue_free(SvQueue *q)
{
    if (!q->ring)
        return;
    pthread_cond_destroy(&q->readable);
    pthread_cond_destroy(&q->writable);
    pthread_mutex_destroy(&q->lock);
    if (q->wake_fd >= 0)
        close(q->wake_fd);
    mem_free(q->ring);
    memset(q, 0, sizeof *q);
    q->wake_fd = -1;
}

/* Copies n bytes in at the ring's tail, wrapping. */
static void sv_queue_write(SvQueue *q, const void *src, size_t n)
{
    size_t at = (q->head + q->used) % q->cap;
    size_t first = n < q->cap - at ? n : q->cap - at;
    memcpy(q->ring + at, src, first);
    memcpy(q->ring, (const uint8_t *)src + first, n - first);
    q->used += n;
}

static void sv_queue_read(SvQueue *q, void *dst, size_t n)
{
    size_t first = n < q->cap - q->head ? n : q->cap - q->head;
    memcpy(dst, q->ring + q->head, first);
    memcpy((uint8_t *)dst + first, q->ring, n - first);
    q->head = (q->head + n) % q->cap;
    q->used -= n;
}

static void sv_queue_append(SvQueue *q, const void *head, size_t head_len, const void *body,
                            size_t body_len)
{
    uint32_t len = (uint32_t)(head_len + body_len);
    sv_queue_write(q, &len, sizeof len);
    sv_queue_write(q, head, head_len);
    if (body_len)
        sv_queue_write(q, body, body_len);
    q->records++;
    pthread_cond_signal(&q->readable);
    if (q->wake_fd >= 0) {
        uint64_t one = 1;
        /* A full counter still wakes the reader; nothing to do on failure. */
        if (write(q->wake_fd, &one, sizeof one) < 0) {
        }
    }
}

int sv_queue_try_put(SvQueue *q, const void *head, size_t head_len, const void *body,
                     size_t body_len)
{
    size_t need = 4 + head_len + body_len;
    pthread_mutex_lock(&q->lock);
    int fits = !q->closed && head_len + body_len <= SV_QUEUE_RECORD_MAX && need <= q->cap - q->used;
    if (fits)
        sv_queue_append(q, head, head_len, body, body_len);
    else
        q->refused++;
    pthread_mutex_unlock(&q->lock);
    return fits ? 0 : -1;
}

int sv_queue_put(SvQueue *q, const void *head, size_t head_len, const void *body, size_t body_len)
{
    size_t need = 4 + head_len + body_len;
    if (head_len + body_len > SV_QUEUE_RECORD_MAX || need > q->cap)
        return -1;
    pthread_mutex_lock(&q->lock);
    while (!q->closed && need > q->cap - q->used)
        pthread_cond_wait(&q->writable, &q->lock);
    int ok = !q->closed;
    if (ok)
        sv_queue_append(q, head, head_len, body, body_len);
    pthread_mutex_unlock(&q->lock);
    return ok ? 0 : -1;
}

/* With the lock held and a record waiting: takes it. */
static size_t sv_queue_pop(SvQueue *q, void *out, size_t cap)
{
    uint32_t len;
    sv_queue_read(q, &len, sizeof len);
    size_t keep = len < cap ? len : cap;
    sv_queue_read(q, out, keep);
    if (keep < len) { /* never, for a caller that sizes out as it must */
        q->head = (q->head + (len - keep)) % q->cap;
        q->used -= len - keep;
    }
    q->records--;
    pthread_cond_signal(&q->writable);
    return keep;
}

size_t sv_queue_try_take(SvQueue *q, void *out, size_t cap)
{
    pthread_mutex_lock(&q->lock);
    size_t n = q->records ? sv_queue_pop(q, out, cap) : 0;
    pthread_mutex_unlock(&q->lock);
    return n;
}

size_t sv_queue_take(SvQueue *q, void *out, size_t cap)
{
    pthread_mutex_lock(&q->lock);
    while (!q->records && !q->closed)
        pthread_cond_wait(&q->readable, &q->lock);
    size_t n = q->records ? sv_queue_pop(q, out, cap) : 0;
    pthread_mutex_unlock(&q->lock);
    return n;
}

long sv_queue_count(SvQueue *q)
{
    pthread_mutex_lock(&q->lock);
    long n = q->records;
    pthread_mutex_unlock(&q->lock);
    return n;
}

int sv_queue_wake_fd(const SvQueue *q)
{
    return q->wake_fd;
}

void sv_queue_clear_wake(SvQueue *q)
{
    uint64_t n;
    if (q->wake_fd >= 0 && read(q->wake_fd, &n, sizeof n) < 0) {
        /* EAGAIN: nothing was pending */
    }
}

void sv_queue_close(SvQueue *q)
{
    pthread_mutex_lock(&q->lock);
    q->closed = 1;
    pthread_cond_broadcast(&q->readable);
    pthread_cond_broadcast(&q->writable);
    pthread_mutex_unlock(&q->lock);
}
