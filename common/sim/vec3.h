/* vec3: three-component float vectors (metres, or unitless directions).
 *
 * Right-handed, Y up; a fighter faces -Z. Every function is a small inline value
 * operation: no allocation, no hidden state.
 */
#ifndef FIGHT_VEC3_H
#define FIGHT_VEC3_H

#include "sim/sim_fp.h"
#include "base/types.h"

#include <math.h>

static inline Vec3 vec3_make(float x, float y, float z)
{
    Vec3 v = {x, y, z};
    return v;
}
static inline Vec3 vec3_add(Vec3 a, Vec3 b)
{
    return vec3_make(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline Vec3 vec3_sub(Vec3 a, Vec3 b)
{
    return vec3_make(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline Vec3 vec3_scale(Vec3 a, float s)
{
    return vec3_make(a.x * s, a.y * s, a.z * s);
}
static inline Vec3 vec3_neg(Vec3 a)
{
    return vec3_make(-a.x, -a.y, -a.z);
}
static inline float vec3_dot(Vec3 a, Vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline Vec3 vec3_cross(Vec3 a, Vec3 b)
{
    return vec3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline float vec3_length(Vec3 a)
{
    return sqrtf(vec3_dot(a, a));
}
static inline float vec3_distance(Vec3 a, Vec3 b)
{
    return vec3_length(vec3_sub(a, b));
}
/* a + (b - a) * t */
static inline Vec3 vec3_lerp(Vec3 a, Vec3 b, float t)
{
    return vec3_make(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t);
}
/* Unit vector along a; the zero vector stays zero. */
static inline Vec3 vec3_normalize(Vec3 a)
{
    float len = vec3_length(a);
    return len > 0.0f ? vec3_scale(a, 1.0f / len) : a;
}
static inline int vec3_is_finite(Vec3 a)
{
    return isfinite(a.x) && isfinite(a.y) && isfinite(a.z);
}

#endif
