/* ed_ik: the two-bone solve and its refinement (see ed_ik.h). */
#include "editor/ed_ik.h"

#include "mocap/retarget.h"

#include <math.h>

#define ED_IK_DOF 4 /* upper_arm x, y, z, lower_arm x */

Vec3 ed_ik_tip(const Rig *rig, const ArmPose *pose)
{
    ArmRot rot;
    Mat4 world[RIG_NODES];
    Vec3 base, tip;
    pose_to_rot(pose, &rot);
    rig_world(rig, NULL, &rot, world);
    rig_blade(rig, world, &base, &tip);
    return tip;
}

static float *ed_ik_dof(ArmPose *p, int k)
{
    switch (k) {
    case 0: return &p->deg[ARM_UPPER].x;
    case 1: return &p->deg[ARM_UPPER].y;
    case 2: return &p->deg[ARM_UPPER].z;
    default: return &p->deg[ARM_LOWER].x;
    }
}

static float ed_ik_dof_get(const ArmPose *p, int k)
{
    return k < 3 ? (k == 0 ? p->deg[ARM_UPPER].x
                           : (k == 1 ? p->deg[ARM_UPPER].y : p->deg[ARM_UPPER].z))
                 : p->deg[ARM_LOWER].x;
}

static void ed_ik_dof_limits(const Rig *rig, int k, float *lo, float *hi)
{
    int bone = k < 3 ? ARM_UPPER : ARM_LOWER, axis = k < 3 ? k : 0;
    *lo = rig->bone[bone].min_deg[axis];
    *hi = rig->bone[bone].max_deg[axis];
}

/* The tip in the upper arm's frame for an elbow angle: the elbow offset plus
 * the forearm piece turned by the elbow (the twist about the forearm's own
 * axis, which is the upper arm's Y, cannot change the distance). */
static float ed_ik_reach_at(const Rig *rig, const ArmPose *p, float elbow_deg)
{
    ArmPose q = *p;
    q.deg[ARM_UPPER] = vec3_make(0.0f, 0.0f, 0.0f);
    q.deg[ARM_LOWER].x = elbow_deg;
    return vec3_distance(ed_ik_tip(rig, &q), rig->shoulder);
}

/* The elbow angles whose reach is want: every crossing of the limits' range
 * (sampled each degree, then bisected), nearest the current bend first;
 * without one, the angle that comes closest. Returns how many (>= 1). */
static int ed_ik_elbows_for(const Rig *rig, const ArmPose *p, float want, float *out, int max)
{
    float lo = rig->bone[ARM_LOWER].min_deg[0], hi = rig->bone[ARM_LOWER].max_deg[0];
    float now = p->deg[ARM_LOWER].x;
    int steps = (int)ceilf(hi - lo), n = 0;
    float nearest = lo, nearest_gap = INFINITY;
    float prev_a = lo, prev_f = ed_ik_reach_at(rig, p, lo) - want;
    for (int i = 0; i <= steps; i++) {
        float a = i == steps ? hi : lo + (float)i;
        float f = ed_ik_reach_at(rig, p, a) - want;
        if (fabsf(f) < nearest_gap) {
            nearest_gap = fabsf(f);
            nearest = a;
        }
        if (i > 0 && (prev_f <= 0.0f) != (f <= 0.0f) && n < max) {
            float x0 = prev_a, x1 = a, f0 = prev_f;
            for (int k = 0; k < 24; k++) {
                float m = 0.5f * (x0 + x1);
                float fm = ed_ik_reach_at(rig, p, m) - want;
                if ((fm <= 0.0f) == (f0 <= 0.0f)) {
                    x0 = m;
                    f0 = fm;
                } else {
                    x1 = m;
                }
            }
            out[n++] = 0.5f * (x0 + x1);
        }
        prev_a = a;
        prev_f = f;
    }
    if (n == 0)
        out[n++] = nearest;
    /* nearest the current bend first */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && fabsf(out[j] - now) < fabsf(out[j - 1] - now); j--) {
            float t = out[j];
            out[j] = out[j - 1];
            out[j - 1] = t;
        }
    return n;
}

static void ed_ik_clamp(const Rig *rig, ArmPose *p)
{
    for (int k = 0; k < ED_IK_DOF; k++) {
        float lo, hi, *v = ed_ik_dof(p, k);
        ed_ik_dof_limits(rig, k, &lo, &hi);
        *v = *v < lo ? lo : (*v > hi ? hi : *v);
    }
}

/* Damped least squares on the four angles, numeric Jacobian, each step
 * clamped into the limits; returns the final error. */
static float ed_ik_refine(const Rig *rig, ArmPose *p, Vec3 target)
{
    const float h = 0.05f; /* degrees, the finite-difference step */
    /* lambda^2, in the units of J^T J ((metres per degree)^2; a column is
     * about 0.01 m/degree): small enough not to slow a reachable target, big
     * enough to keep a step finite at a singular pose (the arm straight). */
    const float damp = 1e-6f;
    Vec3 tip = ed_ik_tip(rig, p);
    float err = vec3_distance(tip, target);
    for (int it = 0; it < ED_IK_MAX_ITERATIONS && err > ED_IK_TOLERANCE_M; it++) {
        Vec3 col[ED_IK_DOF];
        for (int k = 0; k < ED_IK_DOF; k++) {
            ArmPose q = *p;
            float lo, hi, *v = ed_ik_dof(&q, k);
            ed_ik_dof_limits(rig, k, &lo, &hi);
            float step = *v + h <= hi ? h : -h; /* stay inside at the upper limit */
            *v += step;
            col[k] = vec3_scale(vec3_sub(ed_ik_tip(rig, &q), tip), 1.0f / step);
        }
        /* (J^T J + damp I) dx = J^T r, 4x4, solved by Gaussian elimination. */
        Vec3 r = vec3_sub(target, tip);
        float a[ED_IK_DOF][ED_IK_DOF + 1];
        for (int i = 0; i < ED_IK_DOF; i++) {
            for (int j = 0; j < ED_IK_DOF; j++)
                a[i][j] = vec3_dot(col[i], col[j]) + (i == j ? damp : 0.0f);
            a[i][ED_IK_DOF] = vec3_dot(col[i], r);
        }
        int singular = 0;
        for (int c = 0; c < ED_IK_DOF && !singular; c++) {
            int piv = c;
            for (int i = c + 1; i < ED_IK_DOF; i++)
                if (fabsf(a[i][c]) > fabsf(a[piv][c]))
                    piv = i;
            if (fabsf(a[piv][c]) < 1e-20f) {
                singular = 1;
                break;
            }
            for (int j = 0; j <= ED_IK_DOF; j++) {
                float t = a[c][j];
                a[c][j] = a[piv][j];
                a[piv][j] = t;
            }
            for (int i = 0; i < ED_IK_DOF; i++) {
                if (i == c)
                    continue;
                float f = a[i][c] / a[c][c];
                for (int j = c; j <= ED_IK_DOF; j++)
                    a[i][j] -= f * a[c][j];
            }
        }
        if (singular)
            break;
        /* Take the step, halving it while it makes things worse. */
        ArmPose best = *p;
        float best_err = err;
        for (float scale = 1.0f; scale > 1.0f / 64.0f; scale *= 0.5f) {
            ArmPose q = *p;
            for (int k = 0; k < ED_IK_DOF; k++) {
                float dx = a[k][ED_IK_DOF] / a[k][k] * scale;
                /* No more than 30 degrees a step: the linearisation's range. */
                dx = dx > 30.0f ? 30.0f : (dx < -30.0f ? -30.0f : dx);
                *ed_ik_dof(&q, k) += dx;
            }
            ed_ik_clamp(rig, &q);
            float e2 = vec3_distance(ed_ik_tip(rig, &q), target);
            if (e2 < best_err) {
                best = q;
                best_err = e2;
                break;
            }
        }
        if (!(best_err < err))
            break; /* a minimum within the limits */
        *p = best;
        err = best_err;
        tip = ed_ik_tip(rig, p);
    }
    return err;
}

/* The two-bone seed: the elbow at angle elbow, then the upper arm's
 * shortest turn aiming the tip at the target, then a turn of swivel_deg
 * about the shoulder-to-target line (the same tip, the elbow elsewhere). */
static ArmPose ed_ik_seed(const Rig *rig, const ArmPose *from, Vec3 target, float elbow,
                          float swivel_deg)
{
    ArmPose p = *from;
    p.deg[ARM_LOWER].x = elbow;
    ArmRot rot;
    pose_to_rot(&p, &rot);
    Vec3 now = vec3_sub(ed_ik_tip(rig, &p), rig->shoulder);
    Vec3 to = vec3_sub(target, rig->shoulder);
    if (vec3_length(now) > 1e-6f && vec3_length(to) > 1e-6f) {
        Quat aim = quat_mul(quat_from_axis_angle(to, swivel_deg * (3.14159265f / 180.0f)),
                            quat_from_to(now, to));
        rot.q[ARM_UPPER] = quat_normalize(quat_mul(aim, rot.q[ARM_UPPER]));
        ArmPose aimed;
        retarget_pose_from_rot(rig, &rot, &aimed);
        p.deg[ARM_UPPER] = aimed.deg[ARM_UPPER];
    }
    pose_clamp(rig, &p, NULL);
    return p;
}

static float ed_ik_distance_deg(const ArmPose *a, const ArmPose *b)
{
    float d = 0.0f;
    for (int k = 0; k < ED_IK_DOF; k++)
        d += fabsf(ed_ik_dof_get(a, k) - ed_ik_dof_get(b, k));
    return d;
}

float ed_ik_solve(const Rig *rig, const ArmPose *from, Vec3 target, ArmPose *out)
{
    /* Swivels tried when the plain seed falls short: a limit in the way of
     * one elbow position is often clear of another. */
    static const float swivels[] = {0.0f,  30.0f,  -30.0f, 60.0f,   -60.0f,
                                    90.0f, -90.0f, 135.0f, -135.0f, 180.0f};
    const int swivel_count = (int)(sizeof swivels / sizeof swivels[0]);
    ArmPose start = *from;
    pose_clamp(rig, &start, NULL);
    float elbows[4];
    int elbow_count =
        ed_ik_elbows_for(rig, &start, vec3_distance(target, rig->shoulder), elbows, 4);

    /* The pose itself refined first: a drag's small steps end here. */
    ArmPose best = start;
    float best_err = ed_ik_refine(rig, &best, target);
    for (int s = 0; s < swivel_count && best_err > ED_IK_TOLERANCE_M; s++) {
        for (int k = 0; k < elbow_count; k++) {
            ArmPose p = ed_ik_seed(rig, &start, target, elbows[k], swivels[s]);
            float err = ed_ik_refine(rig, &p, target);
            /* Better by more than the tolerance, or as good and nearer the pose
             * we came from (the arm does not flip between equal answers). */
            if (err < best_err - ED_IK_TOLERANCE_M * 0.1f ||
                (err <= ED_IK_TOLERANCE_M &&
                 ed_ik_distance_deg(&p, &start) < ed_ik_distance_deg(&best, &start))) {
                best = p;
                best_err = err;
            }
        }
    }
    *out = best;
    return best_err;
}
