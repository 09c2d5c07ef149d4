/* ed_pick: rays against capsules and planes (see ed_pick.h). */
#include "editor/ed_pick.h"

#include "skin/armmesh.h"

#include <math.h>

/* Nearest t >= 0 where the ray meets the sphere, or -1. */
static float ed_pick_ray_sphere(const CamRay *ray, Vec3 centre, float r)
{
    Vec3 oc = vec3_sub(ray->origin, centre);
    float b = vec3_dot(oc, ray->dir);
    float c = vec3_dot(oc, oc) - r * r;
    if (c <= 0.0f)
        return 0.0f; /* inside */
    float h = b * b - c;
    if (h < 0.0f || b > 0.0f)
        return -1.0f;
    return -b - sqrtf(h);
}

float ed_pick_ray_capsule(const CamRay *ray, const Capsule *cap)
{
    Vec3 ba = vec3_sub(cap->b, cap->a);
    float baba = vec3_dot(ba, ba);
    if (baba < 1e-12f)
        return ed_pick_ray_sphere(ray, cap->a, cap->radius);
    /* Inside already? */
    Vec3 pa = vec3_sub(ray->origin, cap->a);
    float s = vec3_dot(pa, ba) / baba;
    s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    Vec3 closest = vec3_add(cap->a, vec3_scale(ba, s));
    if (vec3_distance(ray->origin, closest) <= cap->radius)
        return 0.0f;
    /* The infinite cylinder first (the ray's component across the axis), then
     * the end spheres for hits beyond the segment. */
    Vec3 oa = pa;
    float bard = vec3_dot(ba, ray->dir), baoa = vec3_dot(ba, oa);
    float rdoa = vec3_dot(ray->dir, oa), oaoa = vec3_dot(oa, oa);
    float a = baba - bard * bard;
    float b = baba * rdoa - baoa * bard;
    float c = baba * oaoa - baoa * baoa - cap->radius * cap->radius * baba;
    float best = -1.0f;
    if (a > 1e-12f) {
        float h = b * b - a * c;
        if (h >= 0.0f) {
            float t = (-b - sqrtf(h)) / a;
            float y = baoa + t * bard;
            if (t >= 0.0f && y > 0.0f && y < baba)
                best = t;
        }
    }
    float t0 = ed_pick_ray_sphere(ray, cap->a, cap->radius);
    float t1 = ed_pick_ray_sphere(ray, cap->b, cap->radius);
    if (t0 >= 0.0f && (best < 0.0f || t0 < best))
        best = t0;
    if (t1 >= 0.0f && (best < 0.0f || t1 < best))
        best = t1;
    return best;
}

float ed_pick_ray_plane(const CamRay *ray, Vec3 point, Vec3 n)
{
    float d = vec3_dot(ray->dir, n);
    if (fabsf(d) < 1e-8f)
        return -1.0f;
    float t = vec3_dot(vec3_sub(point, ray->origin), n) / d;
    return t >= 0.0f ? t : -1.0f;
}

void ed_pick_capsules(const Rig *rig, const Mat4 world[RIG_NODES], Capsule out[4])
{
    static const float taper[ARM_BONES] = {ARMMESH_RADIUS_SHOULDER, ARMMESH_RADIUS_ELBOW,
                                           ARMMESH_RADIUS_WRIST};
    for (int b = 0; b < ARM_BONES; b++) {
        out[b].a = mat4_get_translation(&world[b]);
        out[b].b = rig_bone_end(rig, world, b);
        out[b].radius = rig->arm_radius_m * taper[b] * ED_PICK_SLACK;
    }
    rig_blade(rig, world, &out[3].a, &out[3].b);
    out[3].radius = ARMMESH_BLADE_WIDTH_M * 0.5f * ED_PICK_SLACK;
}

EdPickWhat ed_pick(const Rig *rig, const Mat4 world[RIG_NODES], const CamRay *ray, float *t_out)
{
    Capsule cap[4];
    ed_pick_capsules(rig, world, cap);
    EdPickWhat what = ED_PICK_NOTHING;
    float best = -1.0f;
    float tt = ed_pick_ray_sphere(ray, cap[3].b, ED_PICK_TIP_RADIUS_M);
    if (tt >= 0.0f) {
        what = ED_PICK_TIP;
        best = tt;
    }
    for (int k = 0; k < 4; k++) {
        float t = ed_pick_ray_capsule(ray, &cap[k]);
        /* The handle stays on top of what it overlaps (the blade's end). */
        if (t >= 0.0f && (best < 0.0f || t < best - (what == ED_PICK_TIP ? 0.05f : 0.0f))) {
            best = t;
            what = k == 3 ? ED_PICK_HAND : (EdPickWhat)k;
        }
    }
    if (t_out)
        *t_out = best;
    return what;
}
