/* cam: the two cameras of the game and the math between the screen and the
 * world: view and projection matrices, the ray under a cursor, and where a
 * world point lands on the screen. Pure math, no GL: unit-tested.
 *
 * The orbit camera (editing) circles a target point: yaw turns it about the
 * vertical (0 puts the eye behind the fighter, on +Z; 90 on his right, +X),
 * pitch raises it (positive: looking down from above), distance in metres.
 * The first-person camera sits at the fighter's head above the sword
 * shoulder, looking along yaw and pitch (0, 0: straight down -Z, the way the
 * fighter faces; positive pitch looks up).
 *
 * Screen positions are window units with y down, (0, 0) at the top left;
 * angles in degrees, distances in metres.
 */
#ifndef FIGHT_CAM_H
#define FIGHT_CAM_H

#include "sim/mat4.h"
#include "sim/vec3.h"

#define CAM_MIN_DISTANCE_M 0.5f
#define CAM_MAX_DISTANCE_M 12.0f
#define CAM_MAX_PITCH_DEG 89.0f

typedef enum CamKind { CAM_ORBIT = 0, CAM_FIRST_PERSON = 1, CAM_KINDS } CamKind;

typedef struct Cam {
    CamKind kind;
    Vec3 target;      /* orbit: the point looked at */
    Vec3 eye;         /* first person: where the eye is */
    float yaw_deg;    /* see above */
    float pitch_deg;  /* within +-CAM_MAX_PITCH_DEG */
    float distance_m; /* orbit: eye to target, within the CAM_*_DISTANCE_M */
    float fov_deg;    /* vertical field of view */
    float near_m, far_m;
} Cam;

typedef struct CamRay {
    Vec3 origin;
    Vec3 dir; /* unit */
} CamRay;

/* The editor's starting orbit: the fighter's arm and the dummy opponent
 * (standing distance_m in front) in view, from the front right. */
void cam_orbit_default(Cam *c, float opponent_distance_m);
/* The first-person view from a fighter whose sword shoulder is at shoulder. */
void cam_first_person_default(Cam *c, Vec3 shoulder);
/* "orbit" / "first-person"; cam_kind_find gives CAM_KINDS for anything else. */
const char *cam_kind_name(CamKind kind);
CamKind cam_kind_find(const char *name);

Vec3 cam_eye(const Cam *c);
/* Unit direction the camera looks along, and its right and up. */
void cam_basis(const Cam *c, Vec3 *forward, Vec3 *right, Vec3 *up);
Mat4 cam_view(const Cam *c);
Mat4 cam_projection(const Cam *c, float aspect);
Mat4 cam_view_proj(const Cam *c, float aspect);

/* The ray from the eye through screen point (x, y) of a width x height view. */
CamRay cam_ray_at(const Cam *c, float x, float y, float width, float height);
/* Where p lands on a width x height view; 0 when p is in front of the eye
 * (and *x, *y are set), ERR_RANGE when it is behind or on the eye plane. */
int cam_project(const Cam *c, Vec3 p, float width, float height, float *x, float *y);

/* Orbit: turns by the deltas (pitch held within its limit, yaw wrapped to
 * [0, 360)); first person: looks around the same way. */
void cam_turn(Cam *c, float dyaw_deg, float dpitch_deg);
/* Orbit: distance times factor, held within its limits. */
void cam_zoom(Cam *c, float factor);

#endif
