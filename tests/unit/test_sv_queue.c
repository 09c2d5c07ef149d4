/* test_sv_queue: the queue between fightd's two threads. Records come out
 * whole and in order across threads, however their sizes wrap the ring; a
 * full queue refuses at once (the network thread's side) and makes the
 * other side wait; the eventfd is readable exactly while records wait;
 * closing wakes a waiter. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "server/sv_queue.h"

#include <poll.h>
#include <pthread.h>

#define RECORDS 20000

static SvQueue q;

/* Record i: its number, then i % 300 bytes of its pattern. */
static size_t make_record(long i, uint8_t *out)
{
    size_t n = (size_t)(i % 300);
    for (size_t k = 0; k < n; k++)
        out[k] = (uint8_t)(i * 7 + (long)k);
    return n;
}

static void *producer(void *arg)
{
    (void)arg;
    uint8_t body[400];
    for (long i = 0; i < RECORDS; i++) {
        size_t n = make_record(i, body);
        if (sv_queue_put(&q, &i, sizeof i, body, n) != 0)
            return (void *)1;
    }
    return NULL;
}

static void test_order_across_threads(void **state)
{
    (void)state;
    /* A small ring: the producer waits for room again and again. */
    assert_int_equal(sv_queue_init(&q, 4096, 1, NULL), 0);
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, producer, NULL), 0);
    uint8_t got[600], want[400];
    for (long i = 0; i < RECORDS; i++) {
        size_t len = sv_queue_take(&q, got, sizeof got);
        size_t n = make_record(i, want);
        assert_int_equal(len, sizeof i + n);
        long id;
        memcpy(&id, got, sizeof id);
        assert_int_equal(id, i);
        assert_memory_equal(got + sizeof id, want, n);
    }
    void *rc = NULL;
    pthread_join(t, &rc);
    assert_null(rc);
    assert_int_equal(sv_queue_count(&q), 0);
    sv_queue_free(&q);
}

static int readable(int fd)
{
    struct pollfd p = {fd, POLLIN, 0};
    return poll(&p, 1, 0) == 1;
}

static void test_full_and_wake(void **state)
{
    (void)state;
    assert_int_equal(sv_queue_init(&q, 100, 1, NULL), 0);
    int fd = sv_queue_wake_fd(&q);
    assert_true(fd >= 0);
    assert_false(readable(fd));
    uint8_t body[60] = {1, 2, 3};
    assert_int_equal(sv_queue_try_put(&q, "a", 1, body, 60), 0); /* 4 + 61 of 100 */
    assert_true(readable(fd));
    assert_int_equal(sv_queue_try_put(&q, "b", 1, body, 60), -1); /* no room: at once */
    assert_int_equal(q.refused, 1);
    assert_int_equal(sv_queue_try_put(&q, "c", 1, body, 20), 0);
    assert_int_equal(sv_queue_count(&q), 2);
    sv_queue_clear_wake(&q);
    assert_false(readable(fd));
    uint8_t out[100];
    assert_int_equal(sv_queue_try_take(&q, out, sizeof out), 61);
    assert_int_equal(out[0], 'a');
    assert_int_equal(out[3], 3);
    assert_int_equal(sv_queue_try_take(&q, out, sizeof out), 21);
    assert_int_equal(out[0], 'c');
    assert_int_equal(sv_queue_try_take(&q, out, sizeof out), 0);
    /* put takes what fits at once; a record that could never fit is refused,
     * not waited on. */
    assert_int_equal(sv_queue_put(&q, "d", 1, body, sizeof body), 0);
    assert_int_equal(sv_queue_try_take(&q, out, sizeof out), 61);
    static uint8_t big[200];
    assert_int_equal(sv_queue_put(&q, "e", 1, big, sizeof big), -1);
    sv_queue_free(&q);
}

static void *taker(void *arg)
{
    uint8_t out[16];
    *(size_t *)arg = sv_queue_take(&q, out, sizeof out);
    return NULL;
}

static void test_close_wakes(void **state)
{
    (void)state;
    assert_int_equal(sv_queue_init(&q, 256, 0, NULL), 0);
    assert_int_equal(sv_queue_wake_fd(&q), -1);
    size_t got = 99;
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, taker, &got), 0);
    struct timespec pause = {0, 20 * 1000000L}; /* let it wait */
    nanosleep(&pause, NULL);
    sv_queue_close(&q);
    pthread_join(t, NULL);
    assert_int_equal(got, 0);
    assert_int_equal(sv_queue_put(&q, "x", 1, NULL, 0), -1);
    assert_int_equal(sv_queue_try_put(&q, "x", 1, NULL, 0), -1);
    sv_queue_free(&q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_across_threads),
        cmocka_unit_test(test_full_and_wake),
        cmocka_unit_test(test_close_wakes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
