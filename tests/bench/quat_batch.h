/* quat_batch: many interpolations at one t, and the reference slerp.
 *
 * The batched forms give exactly the bits of quat_slerp and quat_nlerp for each
 * element (tests/unit/test_quat.c checks it) but are built to vectorise, and on
 * x86-64 with GCC once for AVX2 and once for the baseline, picked at run time.
 * That CPU dispatch is why they live in fight_common and not in the
 * simulation, which calls no dispatched code: the simulation interpolates its
 * three bones with the inline scalar forms.
 */
#ifndef FIGHT_QUAT_BATCH_H
#define FIGHT_QUAT_BATCH_H

#include "sim/quat.h"

/* out[i] = interp(a[i], b[i], t) for i < n, one t for all (every bone of a
 * skeleton at one moment). out may alias a or b. */
void quat_slerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n);
void quat_nlerp_batch(const Quat *a, const Quat *b, float t, Quat *out, int n);

/* Plain double-precision slerp, no approximations: the reference the fast path
 * is tested and benchmarked against. */
void quat_slerp_ref(const double a[4], const double b[4], double t, double out[4]);

#endif
