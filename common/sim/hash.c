/* hash: FNV-1a 64 over bytes and over 32-bit words (see hash.h). */
#include "sim/hash.h"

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

static uint32_t hash_word_at(const unsigned char *p, size_t i)
{
    uint32_t w;
    memcpy(&w, p + 4 * i, 4);
    return w;
}

uint64_t hash_words(const void *data, size_t count)
{
    /* Four independent multiply chains in registers: the multiplies
     * overlap, about four times the speed of one chain. */
    const unsigned char *p = data;
    uint64_t l0 = HASH_FNV_OFFSET, l1 = HASH_FNV_OFFSET ^ 1u, l2 = HASH_FNV_OFFSET ^ 2u,
             l3 = HASH_FNV_OFFSET ^ 3u;
    size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        l0 = (l0 ^ hash_word_at(p, i)) * HASH_FNV_PRIME;
        l1 = (l1 ^ hash_word_at(p, i + 1)) * HASH_FNV_PRIME;
        l2 = (l2 ^ hash_word_at(p, i + 2)) * HASH_FNV_PRIME;
        l3 = (l3 ^ hash_word_at(p, i + 3)) * HASH_FNV_PRIME;
    }
    if (i < count)
        l0 = (l0 ^ hash_word_at(p, i++)) * HASH_FNV_PRIME;
    if (i < count)
        l1 = (l1 ^ hash_word_at(p, i++)) * HASH_FNV_PRIME;
    if (i < count)
        l2 = (l2 ^ hash_word_at(p, i++)) * HASH_FNV_PRIME;
    /* Then the count and the lanes' 32-bit halves, a word at a time too. */
    const uint64_t tail[9] = {(uint64_t)count,  l0 & 0xFFFFFFFFu, l0 >> 32,
                              l1 & 0xFFFFFFFFu, l1 >> 32,         l2 & 0xFFFFFFFFu,
                              l2 >> 32,         l3 & 0xFFFFFFFFu, l3 >> 32};
    uint64_t h = HASH_FNV_OFFSET;
    for (int k = 0; k < 9; k++)
        h = (h ^ tail[k]) * HASH_FNV_PRIME;
    return h;
}

uint64_t hash_mix(uint64_t v)
{
    v += 0x9E3779B97F4A7C15ull;
    v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
    v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
    return v ^ (v >> 31);
}
