/* num: decimal text to float, correctly rounded, without a terminating zero.
 *
 * Motion capture files are mostly numbers, and strtof is both the bottleneck of
 * reading them and unusable on a buffer that is not zero-terminated. This reads
 * one decimal number from a byte range and gives the float nearest to its exact
 * value (ties to even), bit for bit what glibc's strtof gives for the same
 * text. Short numbers (19 significant digits or fewer, a modest exponent: every
 * number a mocap file holds) take an exact fast path in double precision; the
 * rest fall back to strtof on a zero-terminated copy. No allocation, no locale.
 */
#ifndef FIGHT_NUM_H
#define FIGHT_NUM_H

#include <stddef.h>

/* The longest number read, in bytes; a longer one is refused (ERR_LIMIT). */
#define NUM_TEXT_MAX 128

/* Reads the decimal number at the start of s[0..end - s):
 *   [+-] (digits [. digits] | . digits) [(e|E) [+-] digits]
 * (no hex, no inf or nan, no leading spaces). An 'e' not followed by an
 * exponent ends the number before the 'e', as strtof does. On success returns
 * ERR_OK, *out the correctly rounded float (underflow gives zero or a
 * subnormal) and *stop the first byte after the number; the caller decides what
 * may follow it. ERR_INVALID if s does not start with a number, ERR_RANGE if its
 * magnitude rounds past FLT_MAX, ERR_LIMIT if it is longer than NUM_TEXT_MAX;
 * then *stop is s and *out is untouched. */
int num_parse_float(const char *s, const char *end, float *out, const char **stop);

#endif
