/* fuzz_replay: libFuzzer harness for the replay decoder. Any bytes must
 * decode or fail with a message naming where; whatever decodes must encode
 * back to exactly the input (one spelling per replay) and verify without
 * crashing (agreeing or not). */
#include "sim/replay.h"
#include "io/rig_file.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static Replay r;
    static uint8_t buf[REPLAY_MAX_BYTES];
    static Rig rig;
    static int have_rig;
    Err e;
    if (!have_rig) {
        if (rig_load_builtin(&rig, &e))
            abort();
        have_rig = 1;
    }
    e.msg[0] = '\0';
    if (replay_decode(data, size, &r, &e) != 0) {
        if (strncmp(e.msg, "replay: ", 8) != 0)
            abort(); /* every failure says why, and where */
        return 0;
    }
    size_t len = 0;
    if (replay_encode(&r, buf, sizeof buf, &len, &e) != 0)
        abort();
    if (len != size || memcmp(buf, data, size) != 0)
        abort();
    /* Rigs and versions aside, the inputs play through. Long ones are
     * skipped to keep the fuzzer fast: they add ticks, not paths. */
    if (r.ticks <= 4000) {
        r.sim_version = RULES_SIM_VERSION;
        r.rig_digest = rig_digest(&rig);
        ReplayCheck check;
        int rc = replay_verify(&r, &rig, &check, &e);
        if (rc != 0 && e.msg[0] == '\0')
            abort();
        if (rc == 0 && check.hash != r.final_hash)
            abort();
    }
    return 0;
}
