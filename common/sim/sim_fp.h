/* sim_fp: the float rules the simulation is compiled under, checked.
 *
 * The combat simulation must give the same bits on every machine, compiler and
 * build, so its arithmetic is plain IEEE-754 single precision, evaluated as
 * written: no fused multiply-add contraction, no reassociation, no reciprocal
 * approximations, no assumption that values are finite, signed zeros kept.
 * fight_sim's PUBLIC compile options (common/sim/CMakeLists.txt) give those
 * rules to every file that links it. Every sim header includes this one, so a
 * file that includes a sim header under fast-math fails to build here. No
 * macro tells whether contraction is on (-ffp-contract=fast|on), so that is
 * checked by the build instead: cmake/sim_check.cmake walks every target at
 * configure time and stops, naming the file and the header, when a source
 * compiled with contraction on (or fast-math, or -Ofast) includes a sim header.
 */
#ifndef FIGHT_SIM_FP_H
#define FIGHT_SIM_FP_H

#include <float.h>

#if defined(__FAST_MATH__)
#error                                                                                             \
    "the simulation's headers must not be compiled with -ffast-math or -Ofast (common/sim/sim_fp.h)"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "the simulation's headers must not be compiled with -ffinite-math-only (common/sim/sim_fp.h)"
#endif
#if defined(__ASSOCIATIVE_MATH__)
#error "the simulation's headers must not be compiled with -fassociative-math (common/sim/sim_fp.h)"
#endif
#if defined(__RECIPROCAL_MATH__)
#error "the simulation's headers must not be compiled with -freciprocal-math (common/sim/sim_fp.h)"
#endif
#if defined(__NO_SIGNED_ZEROS__)
#error "the simulation's headers must not be compiled with -fno-signed-zeros (common/sim/sim_fp.h)"
#endif
/* x87 evaluates floats in extended precision: another result on every spill. */
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "the simulation needs float expressions evaluated in float (FLT_EVAL_METHOD 0: SSE, not x87)"
#endif

#endif
