/* Includes every simulation header: compiled by run.cmake under each
 * fast-math flag, where the headers must stop the build (sim_fp.h), and
 * once under the simulation's own rules, where it must compile. */
#include "attack_stats.h"
#include "botmatch.h"
#include "fmath.h"
#include "hash.h"
#include "hit.h"
#include "input.h"
#include "mat4.h"
#include "match.h"
#include "pose.h"
#include "quat.h"
#include "replay.h"
#include "rig.h"
#include "rules.h"
#include "script.h"
#include "skel.h"
#include "swing.h"
#include "vec3.h"

int include_sim_tick_hz(void)
{
    return RULES_TICK_HZ;
}
