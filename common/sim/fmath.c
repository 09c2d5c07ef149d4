/* fmath: polynomial sin, cos and atan2 (see fmath.h). Coefficients are
 * Lawson-weighted least-squares fits (near-minimax) on the reduced ranges. */
#include "sim/fmath.h"

#include <math.h>

/* atan(x) = x + x^3 P(x^2) on [0, tan(pi/8)]. */
static float fm_atan_eighth(float x)
{
    float u = x * x;
    float p = -0.06032119475810603f;
    p = p * u + 0.1057630515388391f;
    p = p * u - 0.14241269943680393f;
    p = p * u + 0.19998358040891218f;
    p = p * u - 0.3333331345736036f;
    return x + x * u * p;
}

/* atan of a ratio in [0, 1]: above tan(pi/8), atan(x) = pi/4 + atan((x-1)/(x+1)). */
static float fm_atan01(float x)
{
    if (x > 0.41421356f)
        return FM_PI / 4.0f + fm_atan_eighth((x - 1.0f) / (x + 1.0f));
    return fm_atan_eighth(x);
}

float fm_atan2(float y, float x)
{
    float ay = fabsf(y), ax = fabsf(x);
    if (ay == 0.0f && ax == 0.0f)
        return x < 0.0f || signbit(x) ? (signbit(y) ? -FM_PI : FM_PI) : (signbit(y) ? -0.0f : 0.0f);
    float a = ay <= ax ? fm_atan01(ay / ax) : FM_PI / 2.0f - fm_atan01(ax / ay);
    if (x < 0.0f)
        a = FM_PI - a;
    return y < 0.0f ? -a : a;
}
