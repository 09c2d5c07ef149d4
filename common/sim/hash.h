/* hash: the 64-bit FNV-1a hashes that pin the simulation's results.
 *
 * Two uses. Digests of setup data (the rig's values, a match's loadouts and
 * options) are plain FNV-1a 64 over their little-endian bytes, fed value by
 * value with the hash_* helpers, so they do not depend on struct layout or on
 * the host's byte order. The match state is hashed every tick (match_hash),
 * so it gets a faster form of the same: hash_words runs FNV-1a 64 a whole
 * 32-bit word at a time (xor the word, multiply by the prime) in four lanes
 * over words 0, 4, 8..., 1, 5, 9..., and so on, then one more such chain over
 * the word count and the four lanes' 32-bit halves (low half first). The
 * words are the state's serialised form read as little-endian numbers
 * (match_serialize), so the hash is the same on every host. Neither is
 * cryptographic: they detect divergence, not tampering.
 */
#ifndef FIGHT_HASH_H
#define FIGHT_HASH_H

#include "sim/sim_fp.h"

#include <stddef.h>
#include <stdint.h>

#define HASH_FNV_OFFSET 14695981039346656037ull
#define HASH_FNV_PRIME 1099511628211ull

/* FNV-1a 64 over len bytes, continuing from h (HASH_FNV_OFFSET to start). */
uint64_t hash_bytes(uint64_t h, const void *data, size_t len);

/* The value's bytes, little-endian, into FNV-1a 64. */
uint64_t hash_u32(uint64_t h, uint32_t v);
uint64_t hash_u64(uint64_t h, uint64_t v);
uint64_t hash_i32(uint64_t h, int32_t v);
/* A float's IEEE-754 bits (so -0 and 0 differ, as they do in results). */
uint64_t hash_f32(uint64_t h, float v);
/* A string's bytes and its length (so "ab", "c" differs from "a", "bc"). */
uint64_t hash_str(uint64_t h, const char *s);

/* count 32-bit words at data (any alignment), four lanes, as above. The words
 * are taken as numbers in the host's order: for a struct of 32-bit fields
 * those are the numbers its little-endian serialisation holds. */
uint64_t hash_words(const void *data, size_t count);

/* A 64-bit value spread into a seed: splitmix64's finaliser. */
uint64_t hash_mix(uint64_t v);

#endif
