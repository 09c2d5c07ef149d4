/* fmath: deterministic float math for the simulation.
 *
 * libm's sin, cos, atan2 and friends may round differently from one C library
 * version to the next, and the combat simulation must give the same bits on
 * every machine that replays a match. These are built from +, -, *, / and sqrt
 * only (exact IEEE operations, evaluated as written under the simulation's
 * float rules, sim_fp.h), with polynomials fitted for float precision. Errors
 * are below 1e-7 (absolute, for results within [-1, 1]; relative for angles).
 * Nothing in the simulation calls a libm transcendental: these replace them.
 */
#ifndef FIGHT_FMATH_H
#define FIGHT_FMATH_H

#include "sim/sim_fp.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define FM_PI 3.14159265358979323846f

/* atan2(y, x) in radians, (-pi, pi]; atan2(0, 0) is 0. */
float fm_atan2(float y, float x);

/* sin and cos of an angle in degrees, any finite value: the reduction of
 * degrees modulo 360 is exact, so -332 and 28 give the same bits. Inline: it
 * sits in the loops that turn poses into rotations. */
/* sin(x) = x + x^3 P(x^2) and cos(x) = 1 + x^2 Q(x^2) on [-pi/4, pi/4]. */
static inline uint32_t fm_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static inline float fm_from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static inline float fm_sin_quarter(float x)
{
    float u = x * x;
    float p = -0.0001950875205574817f;
    p = p * u + 0.008332113120692677f;
    p = p * u - 0.1666665386490662f;
    return x + x * u * p;
}

static inline float fm_cos_quarter(float x)
{
    float u = x * x;
    float q = 2.438225753393676e-05f;
    q = q * u - 0.001388667803131429f;
    q = q * u + 0.041666620670880415f;
    q = q * u - 0.49999999702426395f;
    return 1.0f + u * q;
}

static inline void fm_sincos_deg(float deg, float *s, float *c)
{
    /* Reduce to x in about [-45, 45] degrees and a quadrant. For |deg| < 2^23,
     * k * 360 and k * 90 are integers, multiples of deg's spacing, so each
     * subtraction is exact: equal angles modulo 360 reduce to the same x. Integer
     * conversions instead of fmodf / rintf keep this free of library calls. */
    float r = deg;
    if (fabsf(r) >= 8388608.0f)
        r = fmodf(r, 360.0f); /* exact too; such angles never come from a pose */
    r -= (float)(int)(r * (1.0f / 360.0f)) * 360.0f;               /* about (-360, 360) */
    int quadrant = (int)(r * (1.0f / 90.0f) + copysignf(0.5f, r)); /* -4 .. 4 */
    float x = (r - (float)quadrant * 90.0f) * (FM_PI / 180.0f);
    float sx = fm_sin_quarter(x), cx = fm_cos_quarter(x);
    /* Rotate (cos, sin) by the quadrant with bit masks, not branches: the
     * quadrant of a pose angle is anything but predictable, and the compiler
     * turns selects on it into jumps. */
    uint32_t q = (uint32_t)quadrant & 3u; /* -1 & 3 = 3 */
    uint32_t swap = 0u - (q & 1u);        /* all ones in odd quadrants */
    uint32_t sb = fm_bits(sx), cb = fm_bits(cx);
    uint32_t s1 = (sb & ~swap) | (cb & swap), c1 = (cb & ~swap) | (sb & swap);
    *s = fm_from_bits(s1 ^ ((q & 2u) << 30));
    *c = fm_from_bits(c1 ^ (((q + 1u) & 2u) << 30));
}

/* sin and cos of an angle in radians: converted to degrees (one rounding,
 * a relative 6e-8) and reduced as above. */
static inline void fm_sincos(float rad, float *s, float *c)
{
    fm_sincos_deg(rad * (180.0f / FM_PI), s, c);
}

#endif
