/* hit: closest points of two segments (see hit.h). */
#include "hit.h"

static float hit_clamp01(float v)
{
    return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
}

float hit_segment_distance2(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1)
{
    /* Minimise |(p0 + s d1) - (q0 + t d2)| over s, t in [0, 1]. */
    Vec3 d1 = vec3_sub(p1, p0), d2 = vec3_sub(q1, q0), r = vec3_sub(p0, q0);
    float a = vec3_dot(d1, d1), e = vec3_dot(d2, d2), f = vec3_dot(d2, r);
    const float eps = 1e-12f;
    float s, t;
    if (a <= eps && e <= eps) {
        s = t = 0.0f;
    } else if (a <= eps) {
        s = 0.0f;
        t = hit_clamp01(f / e);
    } else {
        float c = vec3_dot(d1, r);
        if (e <= eps) {
            t = 0.0f;
            s = hit_clamp01(-c / a);
        } else {
            float b = vec3_dot(d1, d2);
            float denom = a * e - b * b;
            s = denom > eps ? hit_clamp01((b * f - c * e) / denom) : 0.0f;
            t = (b * s + f) / e;
            if (t < 0.0f) {
                t = 0.0f;
                s = hit_clamp01(-c / a);
            } else if (t > 1.0f) {
                t = 1.0f;
                s = hit_clamp01((b - c) / a);
            }
        }
    }
    Vec3 cp = vec3_add(p0, vec3_scale(d1, s));
    Vec3 cq = vec3_add(q0, vec3_scale(d2, t));
    Vec3 d = vec3_sub(cp, cq);
    return vec3_dot(d, d);
}

int hit_segment_capsule(Vec3 p0, Vec3 p1, const Capsule *c)
{
    return hit_segment_distance2(p0, p1, c->a, c->b) <= c->radius * c->radius;
}
