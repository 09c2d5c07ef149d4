/* attack_stats: an attack's derived stats (see attack_stats.h). */
#include "attack_stats.h"

#include "hit.h"
#include "rules.h"
#include "swing.h"

#include <math.h>
#include <string.h>

void attack_stats(const Rig *rig, const Attack *a, const ArmPose *from, AttackStats *out)
{
    ArmRot from_rot, start, end, opp_rest;
    pose_to_rot(from ? from : &rig->rest, &from_rot);
    pose_to_rot(&a->start, &start);
    pose_to_rot(&a->end, &end);
    pose_to_rot(&rig->rest, &opp_rest);

    memset(out, 0, sizeof *out);
    out->startup_ticks =
        swing_ticks(rig, &from_rot, &start, RULES_STARTUP_MIN_TICKS, RULES_STARTUP_MAX_TICKS);
    out->active_ticks =
        swing_ticks(rig, &start, &end, RULES_ACTIVE_MIN_TICKS, RULES_ACTIVE_MAX_TICKS);
    long recovery =
        RULES_RECOVERY_BASE_TICKS + lroundf((float)out->active_ticks * RULES_RECOVERY_PER_ACTIVE);
    out->recovery_ticks =
        (int)(recovery > RULES_RECOVERY_MAX_TICKS ? RULES_RECOVERY_MAX_TICKS : recovery);
    out->contact_zone = -1;
    out->contact_tick = -1;

    Mat4 opp_body = swing_opponent_body(RULES_STANDARD_DISTANCE_M);
    Capsule hurt[HURT_COUNT];
    rig_hurt_capsules(rig, &opp_body, &opp_rest, hurt);

    int steps = out->active_ticks * RULES_SWING_SUBSTEPS;
    float per_second = (float)(RULES_TICK_HZ * RULES_SWING_SUBSTEPS);
    Vec3 prev_tip = vec3_make(0, 0, 0);
    for (int k = 0; k <= steps; k++) {
        Vec3 base, tip;
        swing_blade_at(rig, NULL, &start, &end, a->interp, (float)k / (float)steps, &base, &tip);
        float reach = vec3_distance(tip, rig->shoulder);
        if (reach > out->reach_m)
            out->reach_m = reach;
        if (k == 0) {
            prev_tip = tip;
            continue;
        }
        float speed = vec3_distance(tip, prev_tip) * per_second;
        if (speed > out->peak_tip_speed_mps)
            out->peak_tip_speed_mps = speed;
        if (out->contact_zone < 0) {
            for (int z = 0; z < HURT_COUNT; z++) {
                if (hit_segment_capsule(base, tip, &hurt[z]) ||
                    hit_segment_capsule(prev_tip, tip, &hurt[z])) {
                    out->contact_zone = z;
                    out->contact_tick = (k - 1) / RULES_SWING_SUBSTEPS;
                    out->contact_speed_mps = speed;
                    break;
                }
            }
        }
        prev_tip = tip;
    }
    if (out->contact_zone >= 0) {
        long d = lroundf(out->contact_speed_mps * RULES_DAMAGE_PER_MPS);
        out->damage = (int)(d < RULES_DAMAGE_MIN ? RULES_DAMAGE_MIN
                                                 : (d > RULES_DAMAGE_MAX ? RULES_DAMAGE_MAX : d));
    }
}
