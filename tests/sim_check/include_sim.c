/* Includes every simulation header: compiled by run.cmake under each
 * fast-math flag, where the headers must stop the build (sim_fp.h), and
 * once under the simulation's own rules, where it must compile. */
#include "sim/attack_stats.h"
#include "sim/botmatch.h"
#include "sim/fmath.h"
#include "sim/hash.h"
#include "sim/hit.h"
#include "sim/input.h"
#include "sim/mat4.h"
#include "sim/match.h"
#include "sim/pose.h"
#include "sim/quat.h"
#include "sim/replay.h"
#include "sim/rig.h"
#include "sim/rules.h"
#include "sim/script.h"
#include "sim/skel.h"
#include "sim/swing.h"
#include "sim/vec3.h"

int include_sim_tick_hz(void)
{
    return RULES_TICK_HZ;
}
