/* proto_samples: one valid message of every type the codec defines, with
 * fields that exercise it (full-length strings, negative numbers, every list
 * and loadout slot). Shared by the codec tests and the fuzz seed corpus. */
#ifndef FIGHT_PROTO_SAMPLES_H
#define FIGHT_PROTO_SAMPLES_H

#include "net/proto.h"

#define PROTO_SAMPLES_MAX 48

/* Fills out[0..n) and returns n. */
int proto_samples(ProtoMsg *out, int max);

#endif
