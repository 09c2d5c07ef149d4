/* cam: camera matrices, rays and projection (see cam.h). */
#include "render/cam.h"

#include "base/err.h"

#include <math.h>
#include <string.h>

#define CAM_DEG (3.14159265358979f / 180.0f)

void cam_orbit_default(Cam *c, float opponent_distance_m)
{
    memset(c, 0, sizeof *c);
    c->kind = CAM_ORBIT;
    c->target = vec3_make(0.15f, 1.45f, -0.45f * opponent_distance_m);
    c->yaw_deg = 72.0f;
    c->pitch_deg = 10.0f;
    c->distance_m = 3.3f;
    c->fov_deg = 45.0f;
    c->near_m = 0.05f;
    c->far_m = 60.0f;
}

void cam_first_person_default(Cam *c, Vec3 shoulder)
{
    memset(c, 0, sizeof *c);
    c->kind = CAM_FIRST_PERSON;
    /* The eyes: in front of the head, a little toward the sword side, above
     * the shoulder, so the whole arm swings through the view. */
    c->eye = vec3_make(shoulder.x * 0.35f, shoulder.y + 0.21f, shoulder.z - 0.06f);
    c->yaw_deg = 0.0f;
    c->pitch_deg = -14.0f;
    c->distance_m = 1.0f;
    c->fov_deg = 75.0f;
    c->near_m = 0.02f;
    c->far_m = 60.0f;
}

const char *cam_kind_name(CamKind kind)
{
    return kind == CAM_FIRST_PERSON ? "first-person" : "orbit";
}

CamKind cam_kind_find(const char *name)
{
    if (strcmp(name, "orbit") == 0)
        return CAM_ORBIT;
    if (strcmp(name, "first-person") == 0)
        return CAM_FIRST_PERSON;
    return CAM_KINDS;
}

/* The unit look direction for yaw and pitch. Orbit: from the eye toward the
 * target, the eye sitting at yaw about +Z; first person: yaw 0 looks down -Z.
 * Both turn the same way, so a drag to the right turns either view alike. */
static Vec3 cam_forward(const Cam *c)
{
    float cy = cosf(c->yaw_deg * CAM_DEG), sy = sinf(c->yaw_deg * CAM_DEG);
    float cp = cosf(c->pitch_deg * CAM_DEG), sp = sinf(c->pitch_deg * CAM_DEG);
    if (c->kind == CAM_ORBIT)
        return vec3_make(-sy * cp, -sp, -cy * cp);
    return vec3_make(-sy * cp, sp, -cy * cp);
}

Vec3 cam_eye(const Cam *c)
{
    if (c->kind == CAM_FIRST_PERSON)
        return c->eye;
    return vec3_sub(c->target, vec3_scale(cam_forward(c), c->distance_m));
}

void cam_basis(const Cam *c, Vec3 *forward, Vec3 *right, Vec3 *up)
{
    Vec3 f = cam_forward(c);
    /* The pitch limit keeps f off the vertical, so the cross is never zero. */
    Vec3 r = vec3_normalize(vec3_cross(f, vec3_make(0.0f, 1.0f, 0.0f)));
    *forward = f;
    *right = r;
    *up = vec3_cross(r, f);
}

Mat4 cam_view(const Cam *c)
{
    Vec3 f, r, u;
    cam_basis(c, &f, &r, &u);
    Vec3 eye = cam_eye(c);
    return mat4_look_at(eye, vec3_add(eye, f), u);
}

Mat4 cam_projection(const Cam *c, float aspect)
{
    return mat4_perspective(c->fov_deg * CAM_DEG, aspect > 0.0f ? aspect : 1.0f, c->near_m,
                            c->far_m);
}

Mat4 cam_view_proj(const Cam *c, float aspect)
{
    Mat4 p = cam_projection(c, aspect), v = cam_view(c);
    return mat4_mul(&p, &v);
}

CamRay cam_ray_at(const Cam *c, float x, float y, float width, float height)
{
    Vec3 f, r, u;
    cam_basis(c, &f, &r, &u);
    float aspect = height > 0.0f ? width / height : 1.0f;
    float ndc_x = width > 0.0f ? 2.0f * x / width - 1.0f : 0.0f;
    float ndc_y = height > 0.0f ? 1.0f - 2.0f * y / height : 0.0f;
    float th = tanf(0.5f * c->fov_deg * CAM_DEG);
    Vec3 d = vec3_add(f, vec3_add(vec3_scale(r, ndc_x * th * aspect), vec3_scale(u, ndc_y * th)));
    CamRay ray = {cam_eye(c), vec3_normalize(d)};
    return ray;
}

int cam_project(const Cam *c, Vec3 p, float width, float height, float *x, float *y)
{
    Vec3 f, r, u;
    cam_basis(c, &f, &r, &u);
    Vec3 d = vec3_sub(p, cam_eye(c));
    float depth = vec3_dot(d, f);
    if (!(depth > 1e-6f))
        return ERR_RANGE;
    float aspect = height > 0.0f ? width / height : 1.0f;
    float th = tanf(0.5f * c->fov_deg * CAM_DEG);
    float ndc_x = vec3_dot(d, r) / (depth * th * aspect);
    float ndc_y = vec3_dot(d, u) / (depth * th);
    *x = (ndc_x + 1.0f) * 0.5f * width;
    *y = (1.0f - ndc_y) * 0.5f * height;
    return ERR_OK;
}

void cam_turn(Cam *c, float dyaw_deg, float dpitch_deg)
{
    float yaw = fmodf(c->yaw_deg + dyaw_deg, 360.0f);
    c->yaw_deg = yaw < 0.0f ? yaw + 360.0f : yaw;
    float pitch = c->pitch_deg + dpitch_deg;
    c->pitch_deg = pitch > CAM_MAX_PITCH_DEG
                       ? CAM_MAX_PITCH_DEG
                       : (pitch < -CAM_MAX_PITCH_DEG ? -CAM_MAX_PITCH_DEG : pitch);
}

void cam_zoom(Cam *c, float factor)
{
    if (!(factor > 0.0f) || !isfinite(factor))
        return;
    float d = c->distance_m * factor;
    c->distance_m = d < CAM_MIN_DISTANCE_M ? CAM_MIN_DISTANCE_M
                                           : (d > CAM_MAX_DISTANCE_M ? CAM_MAX_DISTANCE_M : d);
}
