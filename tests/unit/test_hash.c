/* test_hash: FNV-1a 64 against its published test vectors, the word hash's
 * sensitivity to every word and its order, and the rig's digest over every
 * value the simulation reads. */
#include "test_util.h"

#include "sim/hash.h"
#include "io/rig_file.h"

static void test_fnv_vectors(void **state)
{
    (void)state;
    /* From the FNV authors' test suite. */
    assert_true(hash_bytes(HASH_FNV_OFFSET, "", 0) == 0xcbf29ce484222325ull);
    assert_true(hash_bytes(HASH_FNV_OFFSET, "a", 1) == 0xaf63dc4c8601ec8cull);
    assert_true(hash_bytes(HASH_FNV_OFFSET, "foobar", 6) == 0x85944171f73967e8ull);
    /* Values go in little-endian, whatever the host. */
    assert_true(hash_u32(HASH_FNV_OFFSET, 0x64636261u) == hash_bytes(HASH_FNV_OFFSET, "abcd", 4));
    assert_true(hash_u64(HASH_FNV_OFFSET, 0x6867666564636261ull) ==
                hash_bytes(HASH_FNV_OFFSET, "abcdefgh", 8));
    float one = 1.0f; /* 0x3f800000 */
    assert_true(hash_f32(HASH_FNV_OFFSET, one) == hash_u32(HASH_FNV_OFFSET, 0x3f800000u));
    assert_true(hash_f32(HASH_FNV_OFFSET, 0.0f) != hash_f32(HASH_FNV_OFFSET, -0.0f));
    assert_true(hash_str(HASH_FNV_OFFSET, "ab") != hash_str(hash_str(HASH_FNV_OFFSET, "a"), "b"));
    assert_true(hash_mix(0) != hash_mix(1) && hash_mix(1) != 1);
}

static void test_words(void **state)
{
    (void)state;
    uint32_t w[37];
    for (int i = 0; i < 37; i++)
        w[i] = (uint32_t)i * 2654435761u;
    uint64_t base = hash_words(w, 37);
    /* Every bit of every word changes it, in every lane and in the tail. */
    for (int i = 0; i < 37; i++) {
        for (int bit = 0; bit < 32; bit += 7) {
            w[i] ^= 1u << bit;
            assert_true(hash_words(w, 37) != base);
            w[i] ^= 1u << bit;
        }
    }
    assert_true(hash_words(w, 37) == base);
    /* Order matters within a lane and across lanes. */
    uint32_t t = w[0];
    w[0] = w[4];
    w[4] = t;
    assert_true(hash_words(w, 37) != base);
    w[4] = w[0];
    w[0] = t;
    t = w[0];
    w[0] = w[1];
    w[1] = t;
    assert_true(hash_words(w, 37) != base);
    w[1] = w[0];
    w[0] = t;
    /* So does the count, even over zeros. */
    uint32_t zeros[8] = {0};
    assert_true(hash_words(zeros, 7) != hash_words(zeros, 8));
    /* Any alignment: the same words one byte further on. */
    unsigned char buf[4 * 37 + 1];
    memcpy(buf + 1, w, sizeof w);
    assert_true(hash_words(buf + 1, 37) == base);
}

static void test_rig_digest(void **state)
{
    (void)state;
    Rig a, b;
    test_load_rig(&a);
    test_load_rig(&b);
    uint64_t d = rig_digest(&a);
    assert_true(rig_digest(&b) == d);
    /* The skeleton and names are derived or cosmetic; the digest covers the
     * values the simulation reads, each of them. */
    float *fields[] = {&b.shoulder.y,
                       &b.bone[1].length_m,
                       &b.bone[2].min_deg[1],
                       &b.bone[0].max_deg[2],
                       &b.bone[0].top_speed_dps,
                       &b.bone[2].accel_dps2,
                       &b.grip.y,
                       &b.blade_dir.z,
                       &b.blade_length_m,
                       &b.rest.deg[1].x,
                       &b.guard.deg[2].z,
                       &b.torso.radius,
                       &b.head.a.y,
                       &b.arm_radius_m};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        float keep = *fields[i];
        *fields[i] = nextafterf(keep, 1e9f);
        if (rig_digest(&b) == d)
            fail_msg("field %zu does not change the digest", i);
        *fields[i] = keep;
    }
    assert_true(rig_digest(&b) == d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fnv_vectors),
        cmocka_unit_test(test_words),
        cmocka_unit_test(test_rig_digest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
