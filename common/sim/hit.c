/* hit: closest points of segments and triangles, and the blade's sweep (see
 * hit.h). */
#include "sim/hit.h"

static float hit_clamp01(float v)
{
    return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
}

/* Closest points of p0-p1 and q0-q1 at p0 + s (p1 - p0) and q0 + t (q1 - q0);
 * returns their squared distance. */
static float hit_closest_segments(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1, float *ps, float *pt)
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
    *ps = s;
    *pt = t;
    return vec3_dot(d, d);
}

float hit_segment_distance2(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1)
{
    float s, t;
    return hit_closest_segments(p0, p1, q0, q1, &s, &t);
}

int hit_segment_capsule(Vec3 p0, Vec3 p1, const Capsule *c)
{
    return hit_segment_distance2(p0, p1, c->a, c->b) <= c->radius * c->radius;
}

/* Barycentric weights of p (in the triangle's plane) against a-b-c, where
 * e0 = b - a, e1 = c - a, n = e0 x e1 and nn = n . n: each weight is a
 * sub-triangle's area over the whole's, from cross products (well
 * conditioned, unlike the dot-product form for thin triangles). 1 if all are
 * >= 0 (inside or on an edge). */
static int hit_barycentric(Vec3 p, Vec3 a, Vec3 e0, Vec3 e1, Vec3 n, float nn, float w[3])
{
    Vec3 e2 = vec3_sub(p, a);
    float wb = vec3_dot(n, vec3_cross(e2, e1)) / nn;
    float wc = vec3_dot(n, vec3_cross(e0, e2)) / nn;
    w[0] = 1.0f - wb - wc;
    w[1] = wb;
    w[2] = wc;
    return w[0] >= 0.0f && wb >= 0.0f && wc >= 0.0f;
}

float hit_segment_triangle_distance2(Vec3 p0, Vec3 p1, Vec3 a, Vec3 b, Vec3 c, float w[3])
{
    /* The closest pair is a crossing of the face (distance 0), an end of the
     * segment over the face's inside, or the segment against one of the three
     * edges. A sliver (the sine of its widest angle at a below 1e-4) has no
     * face: its edges alone are its area, to within 1e-4 of its length. */
    float best = 1e30f, bw[3] = {1.0f, 0.0f, 0.0f}, cw[3];
    Vec3 e0 = vec3_sub(b, a), e1 = vec3_sub(c, a);
    Vec3 n = vec3_cross(e0, e1);
    float nn = vec3_dot(n, n);
    if (nn > 1e-8f * vec3_dot(e0, e0) * vec3_dot(e1, e1) && nn > 0.0f) {
        float h0 = vec3_dot(n, vec3_sub(p0, a)), h1 = vec3_dot(n, vec3_sub(p1, a));
        if ((h0 <= 0.0f && h1 >= 0.0f) || (h0 >= 0.0f && h1 <= 0.0f)) {
            float dh = h0 - h1;
            float t = dh != 0.0f ? h0 / dh : 0.0f;
            Vec3 x = vec3_add(p0, vec3_scale(vec3_sub(p1, p0), t));
            if (hit_barycentric(x, a, e0, e1, n, nn, cw)) {
                if (w)
                    for (int k = 0; k < 3; k++)
                        w[k] = cw[k];
                return 0.0f;
            }
        }
        const Vec3 ends[2] = {p0, p1};
        const float h[2] = {h0, h1};
        for (int k = 0; k < 2; k++) {
            Vec3 q = vec3_sub(ends[k], vec3_scale(n, h[k] / nn));
            float d2 = h[k] * h[k] / nn;
            if (d2 < best && hit_barycentric(q, a, e0, e1, n, nn, cw)) {
                best = d2;
                for (int i = 0; i < 3; i++)
                    bw[i] = cw[i];
            }
        }
    }
    const Vec3 from[3] = {a, b, c}, to[3] = {b, c, a};
    for (int k = 0; k < 3; k++) {
        float s, t;
        float d2 = hit_closest_segments(p0, p1, from[k], to[k], &s, &t);
        if (d2 < best) {
            best = d2;
            bw[0] = bw[1] = bw[2] = 0.0f;
            bw[k] = 1.0f - t;
            bw[(k + 1) % 3] = t;
        }
    }
    if (w)
        for (int k = 0; k < 3; k++)
            w[k] = bw[k];
    return best;
}

void hit_sweep_init(HitSweep *s, Vec3 base0, Vec3 tip0, Vec3 base1, Vec3 tip1)
{
    s->base0 = base0;
    s->tip0 = tip0;
    s->base1 = base1;
    s->tip1 = tip1;
    Vec3 c = vec3_scale(vec3_add(vec3_add(base0, tip0), vec3_add(base1, tip1)), 0.25f);
    float r2 = vec3_dot(vec3_sub(base0, c), vec3_sub(base0, c));
    const Vec3 rest[3] = {tip0, base1, tip1};
    for (int k = 0; k < 3; k++) {
        Vec3 d = vec3_sub(rest[k], c);
        float d2 = vec3_dot(d, d);
        r2 = d2 > r2 ? d2 : r2;
    }
    s->centre = c;
    s->radius = sqrtf(r2);
}

/* Squared distance from point p to segment a-b. */
static float hit_point_segment2(Vec3 p, Vec3 a, Vec3 b)
{
    Vec3 ab = vec3_sub(b, a), ap = vec3_sub(p, a);
    float len2 = vec3_dot(ab, ab);
    float t = len2 > 1e-12f ? hit_clamp01(vec3_dot(ap, ab) / len2) : 0.0f;
    Vec3 d = vec3_sub(ap, vec3_scale(ab, t));
    return vec3_dot(d, d);
}

int hit_sweep_capsule(const HitSweep *s, const Capsule *c, float *depth, float *along)
{
    /* The quad lies within its corners' bounding sphere. */
    float reach = s->radius + c->radius;
    if (hit_point_segment2(s->centre, c->a, c->b) > reach * reach)
        return 0;
    float w1[3], w2[3];
    float d1 = hit_segment_triangle_distance2(c->a, c->b, s->base0, s->tip0, s->tip1, w1);
    float d2 = hit_segment_triangle_distance2(c->a, c->b, s->base0, s->tip1, s->base1, w2);
    float d = d1 <= d2 ? d1 : d2;
    if (d > c->radius * c->radius)
        return 0;
    if (depth)
        *depth = c->radius - sqrtf(d);
    /* Along the blade: the tips' weights (base0, tip0, tip1 / base0, tip1, base1). */
    if (along)
        *along = hit_clamp01(d1 <= d2 ? w1[1] + w1[2] : w2[1]);
    return 1;
}
