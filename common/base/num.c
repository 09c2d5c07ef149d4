/* num: decimal to float (see num.h).
 *
 * The fast path is Clinger's: a decimal with a mantissa m <= 2^53 and an
 * exponent |k| <= 22 is exactly m * 10^k or m / 10^-k of two exact doubles, so
 * one IEEE operation gives the correctly rounded double d. Rounding d once more
 * to float is double rounding, which goes wrong only when d lands exactly on a
 * midpoint between two floats (the exact value being a hair off it): rounding
 * to nearest is monotonic and every float midpoint is a double, so when d is not
 * a midpoint it lies strictly on the same side of every midpoint as the exact
 * value, and both round to the same float. Midpoints, and results outside the
 * normal float range, go to strtof.
 */
#include "base/num.h"

#include "base/err.h"

#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Digits kept in the 64-bit mantissa: 10^19 - 1 < 2^64. */
#define NUM_MANTISSA_DIGITS 19
/* Exponent digits beyond this value saturate (any such number under- or
 * overflows anyway). */
#define NUM_EXPONENT_CAP 100000

static const double num_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static inline unsigned num_digit(const char *p)
{
    return (unsigned)(unsigned char)*p - '0';
}

/* strtof on a zero-terminated copy of the validated text s[0..len). */
static int num_slow(const char *s, size_t len, float *out)
{
    char buf[NUM_TEXT_MAX + 1];
    memcpy(buf, s, len);
    buf[len] = '\0';
    float f = strtof(buf, NULL);
    if (f > FLT_MAX || f < -FLT_MAX)
        return ERR_RANGE;
    *out = f;
    return ERR_OK;
}

/* The mantissa of a decimal with more than NUM_MANTISSA_DIGITS digits: its
 * first significant ones in *m and the scale of the rest in *exp10; *lost is
 * nonzero if a dropped digit was not zero. */
static void num_long_mantissa(const char *digits, size_t n_int, const char *frac, size_t n_frac,
                              uint64_t *m, int *exp10, unsigned *lost)
{
    int kept = 0; /* significant digits in m: leading zeros are not */
    *m = 0;
    *exp10 = 0;
    *lost = 0;
    for (size_t i = 0; i < n_int + n_frac; i++) {
        unsigned d = num_digit(i < n_int ? digits + i : frac + (i - n_int));
        if (kept < NUM_MANTISSA_DIGITS) {
            *m = *m * 10u + d;
            kept += *m != 0;
            *exp10 -= i >= n_int;
        } else {
            *exp10 += i < n_int;
            *lost |= d;
        }
    }
}

int num_parse_float(const char *s, const char *end, float *out, const char **stop)
{
    const char *p = s;
    *stop = s;
    int neg = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    /* The common case, 19 digits or fewer, accumulates without a check per
     * digit; longer numbers are read again by num_long_mantissa. */
    uint64_t m = 0;
    const char *digits = p;
    for (; p < end && num_digit(p) < 10; p++)
        m = m * 10u + num_digit(p);
    size_t n_int = (size_t)(p - digits), n_frac = 0;
    const char *frac = p;
    if (p < end && *p == '.') {
        frac = ++p;
        for (; p < end && num_digit(p) < 10; p++)
            m = m * 10u + num_digit(p);
        n_frac = (size_t)(p - frac);
    }
    size_t n_digits = n_int + n_frac;
    int exp10 = -(int)n_frac; /* the value is m * 10^exp10 (plus lost digits) */
    unsigned lost = 0;
    if (n_digits > NUM_MANTISSA_DIGITS) {
        if (p - s > NUM_TEXT_MAX)
            return ERR_LIMIT;
        num_long_mantissa(digits, n_int, frac, n_frac, &m, &exp10, &lost);
    }
    if (n_digits == 0)
        return ERR_INVALID;
    if (p < end && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int exp_neg = 0;
        if (q < end && (*q == '+' || *q == '-')) {
            exp_neg = *q == '-';
            q++;
        }
        if (q < end && num_digit(q) < 10) {
            int e = 0;
            for (; q < end && num_digit(q) < 10; q++)
                if (e < NUM_EXPONENT_CAP)
                    e = e * 10 + (int)num_digit(q);
            exp10 += exp_neg ? -e : e;
            p = q;
        }
    }
    size_t len = (size_t)(p - s);
    if (len > NUM_TEXT_MAX)
        return ERR_LIMIT;
    if (m == 0) {
        *out = neg ? -0.0f : 0.0f;
        *stop = p;
        return ERR_OK;
    }
    if (!lost && m <= (UINT64_C(1) << 53) && exp10 >= -22 && exp10 <= 22) {
        double d = (double)m;
        d = exp10 < 0 ? d / num_pow10[-exp10] : d * num_pow10[exp10];
        uint64_t bits;
        memcpy(&bits, &d, sizeof bits);
        /* The 29 fraction bits a float drops: exactly half means a midpoint. */
        if (d >= (double)FLT_MIN && d <= (double)FLT_MAX && (bits & 0x1FFFFFFFu) != 0x10000000u) {
            float f = (float)d;
            *out = neg ? -f : f;
            *stop = p;
            return ERR_OK;
        }
    }
    int rc = num_slow(s, len, out);
    if (rc == ERR_OK)
        *stop = p;
    return rc;
}
