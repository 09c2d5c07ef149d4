/* test_impair: the client library's test-only impairment. Over many
 * datagrams the loss comes out at its rate and only on the tick channel,
 * latency and jitter stay within their bounds, the reliable channel keeps
 * its order through the delay line, and a seed replays its losses. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "net/cl_impair.h"
#include "net/proto.h"

static void test_loss_rate_and_channels(void **state)
{
    (void)state;
    ClImpair imp = {2, 40, 10, 12345};
    ClLine line;
    memset(&line, 0, sizeof line);
    uint64_t rng = imp.seed;
    int kept = 0, n = 100000;
    for (int i = 0; i < n; i++) {
        double due = 0.0;
        if (cl_impair_decide(&imp, &rng, &line, PROTO_CHANNEL_TICK, 100.0, &due)) {
            kept++;
            assert_true(due >= 100.0 + 0.030 - 1e-9 && due <= 100.0 + 0.050 + 1e-9);
        }
        assert_int_equal(cl_impair_decide(&imp, &rng, &line, PROTO_CHANNEL_RELIABLE, 5.0, &due), 1);
        assert_float_near(due, 5.040, 1e-9); /* no jitter: the order holds */
    }
    double loss = 1.0 - (double)kept / n;
    printf("loss %.4f over %d datagrams\n", loss, n);
    assert_true(loss > 0.017 && loss < 0.023);
    assert_int_equal(line.dropped, n - kept);
    /* The same seed, the same losses. */
    uint64_t r1 = 99, r2 = 99;
    for (int i = 0; i < 1000; i++) {
        double d1, d2;
        assert_int_equal(cl_impair_decide(&imp, &r1, &line, PROTO_CHANNEL_TICK, 0.0, &d1),
                         cl_impair_decide(&imp, &r2, &line, PROTO_CHANNEL_TICK, 0.0, &d2));
    }
    ClImpair off = {0, 0, 0, 0};
    assert_false(cl_impair_active(&off));
    assert_true(cl_impair_active(&imp));
}

static void test_delay_line(void **state)
{
    (void)state;
    assert_int_equal(enet_initialize(), 0);
    static ClLine line;
    memset(&line, 0, sizeof line);
    /* Reliable messages all due 40 ms after they are held, datagrams with
     * jitter: the reliable ones come out in their order, each when due. */
    double due[6] = {1.040, 1.045, 1.010, 1.050, 1.030, 1.060};
    int channel[6] = {0, 0, 1, 0, 1, 0};
    for (int i = 0; i < 6; i++) {
        uint8_t b = (uint8_t)i;
        assert_int_equal(cl_line_hold(&line, enet_packet_create(&b, 1, 0), channel[i], due[i]), 0);
    }
    assert_float_near(cl_line_next_due(&line), 1.010, 1e-12);
    int ch;
    assert_null(cl_line_take(&line, 1.005, &ch));
    ENetPacket *pk = cl_line_take(&line, 1.040, &ch);
    assert_non_null(pk);
    assert_int_equal(pk->data[0], 0);
    enet_packet_destroy(pk);
    pk = cl_line_take(&line, 1.040, &ch);
    assert_int_equal(pk->data[0], 2);
    assert_int_equal(ch, 1);
    enet_packet_destroy(pk);
    pk = cl_line_take(&line, 1.040, &ch);
    assert_int_equal(pk->data[0], 4);
    enet_packet_destroy(pk);
    assert_null(cl_line_take(&line, 1.040, &ch));
    int order[3] = {1, 3, 5}, got = 0;
    while ((pk = cl_line_take(&line, 2.0, &ch))) {
        assert_int_equal(pk->data[0], order[got++]);
        enet_packet_destroy(pk);
    }
    assert_int_equal(got, 3);
    /* Full: the caller is told, and lets the datagram through. */
    for (int i = 0; i < CL_LINE_MAX; i++)
        assert_int_equal(cl_line_hold(&line, enet_packet_create("x", 1, 0), 1, 3.0), 0);
    ENetPacket *extra = enet_packet_create("y", 1, 0);
    assert_int_equal(cl_line_hold(&line, extra, 1, 3.0), -1);
    enet_packet_destroy(extra);
    cl_line_clear(&line);
    assert_int_equal(line.count, 0);
    enet_deinitialize();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loss_rate_and_channels),
        cmocka_unit_test(test_delay_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
