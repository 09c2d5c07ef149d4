/* ed_scene: building the scene of an attack (see ed_scene.h). */
#include "editor/ed_scene.h"

#include "sim/swing.h"

#include <string.h>

static const float view_start_color[4] = {0.35f, 0.58f, 1.0f, 0.34f};
static const float view_end_color[4] = {1.0f, 0.55f, 0.22f, 0.34f};
static const float view_between_color[4] = {0.92f, 0.92f, 0.95f, 0.16f};
static const float view_own_marker[4] = {1.0f, 0.85f, 0.25f, 1.0f};
static const float view_other_marker[4] = {0.25f, 0.85f, 1.0f, 1.0f};
static const float view_pair_line[4] = {1.0f, 1.0f, 1.0f, 0.6f};
static const float view_tick_line[4] = {1.0f, 1.0f, 1.0f, 0.22f};
static const float view_contact_color[4] = {1.0f, 0.18f, 0.12f, 1.0f};

static void view_ghost(RScene *out, const ArmRot *pose, const float color[4])
{
    if (out->ghost_count >= R_MAX_GHOSTS)
        return;
    RGhost *g = &out->ghost[out->ghost_count++];
    g->pose = *pose;
    memcpy(g->color, color, sizeof g->color);
}

void ed_scene_swing(RScene *out, const Rig *rig, const Attack *a, const EdSwing *swing,
                const EdScene *v)
{
    ArmRot start, end;
    pose_to_rot(&a->start, &start);
    pose_to_rot(&a->end, &end);
    out->mode = v->mode;
    out->tint_bone = v->tint_bone;
    out->heat_bone = v->heat_bone;
    out->body = v->body;
    if (v->pose)
        out->arm = *v->pose;
    else
        pose_blend(&start, &end, v->blend, a->interp, &out->arm);

    float s[ED_SWING_MAX_GHOSTS];
    int n = v->inbetweens < 0
                ? 0
                : (v->inbetweens > ED_SWING_MAX_GHOSTS ? ED_SWING_MAX_GHOSTS : v->inbetweens);
    ed_swing_ghost_params(n, s);
    if (v->ghosts) {
        for (int k = 0; k < n; k++) {
            ArmRot p;
            pose_blend(&start, &end, s[k], a->interp, &p);
            view_ghost(out, &p, view_between_color);
        }
        view_ghost(out, &start, view_start_color);
        view_ghost(out, &end, view_end_color);
    }
    if (v->compare) {
        Interp other = a->interp == INTERP_SLERP ? INTERP_NLERP : INTERP_SLERP;
        for (int k = 0; k < n; k++) {
            Vec3 base, own, theirs;
            swing_blade_at(rig, NULL, &start, &end, a->interp, s[k], &base, &own);
            swing_blade_at(rig, NULL, &start, &end, other, s[k], &base, &theirs);
            r_scene_marker(out, own, 0.024f, view_own_marker);
            r_scene_marker(out, theirs, 0.02f, view_other_marker);
            r_scene_line(out, own, theirs, view_pair_line);
        }
    }
    if (v->trail && swing->count > 1) {
        int step = swing->count > R_MAX_TRAIL ? (swing->count + R_MAX_TRAIL - 1) / R_MAX_TRAIL : 1;
        int now = 0;
        out->trail_count = 0;
        for (int k = 0; k < swing->count && out->trail_count < R_MAX_TRAIL; k += step) {
            out->trail_base[out->trail_count] = swing->sample[k].base;
            out->trail_tip[out->trail_count] = swing->sample[k].tip;
            if (swing->sample[k].s <= v->trail_s)
                now = out->trail_count;
            out->trail_count++;
        }
        out->trail_now = now;
        /* The sweep: the blade at every tick of the active window. */
        for (int k = 0; k < swing->count; k += RULES_SWING_SUBSTEPS)
            r_scene_line(out, swing->sample[k].base, swing->sample[k].tip, view_tick_line);
    }
    if (v->opponent) {
        out->opponent = 1;
        out->opponent_m = RULES_STANDARD_DISTANCE_M;
        out->opponent_hit_zone = swing->contact_zone;
        if (swing->contact_index >= 0)
            r_scene_marker(out, swing->sample[swing->contact_index].tip, 0.022f,
                           view_contact_color);
    }
}
