/* hash: FNV-1a 64 over bytes and over 32-bit words (see hash.h). */
#include "hash.h"

#include <string.h>

uint64_t hash_bytes(uint64_t h, const void *data, size_t len)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= HASH_FNV_PRIME;
    }
    return h;
}

uint64_t hash_u32(uint64_t h, uint32_t v)
{
    for (int k = 0; k < 4; k++) {
        h ^= (v >> (8 * k)) & 0xFFu;
        h *= HASH_FNV_PRIME;
    }
    return h;
}

uint64_t hash_u64(uint64_t h, uint64_t v)
{
    return hash_u32(hash_u32(h, (uint32_t)v), (uint32_t)(v >> 32));
}

uint64_t hash_i32(uint64_t h, int32_t v)
{
    return hash_u32(h, (uint32_t)v);
}

uint64_t hash_f32(uint64_t h, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return hash_u32(h, bits);
}

uint64_t hash_str(uint64_t h, const char *s)
{
    size_t n = strlen(s);
    return hash_bytes(hash_u32(h, (uint32_t)n), s, n);
}

uint64_t hash_words(const void *data, size_t count)
{
    /* Four independent multiply chains: the multiplies overlap, about four
     * times the speed of one chain. */
    const unsigned char *p = data;
    uint64_t lane[4] = {HASH_FNV_OFFSET, HASH_FNV_OFFSET ^ 1u, HASH_FNV_OFFSET ^ 2u,
                        HASH_FNV_OFFSET ^ 3u};
    size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        for (int k = 0; k < 4; k++) {
            uint32_t w;
            memcpy(&w, p + 4 * (i + (size_t)k), 4);
            lane[k] = (lane[k] ^ w) * HASH_FNV_PRIME;
        }
    }
    for (int k = 0; i < count; i++, k++) {
        uint32_t w;
        memcpy(&w, p + 4 * i, 4);
        lane[k] = (lane[k] ^ w) * HASH_FNV_PRIME;
    }
    uint64_t h = hash_u64(HASH_FNV_OFFSET, (uint64_t)count);
    for (int k = 0; k < 4; k++)
        h = hash_u64(h, lane[k]);
    return h;
}

uint64_t hash_mix(uint64_t v)
{
    v += 0x9E3779B97F4A7C15ull;
    v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
    v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
    return v ^ (v >> 31);
}
