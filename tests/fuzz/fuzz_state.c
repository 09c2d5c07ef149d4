/* fuzz_state: libFuzzer harness for match_deserialize, the check a client
 * runs on a snapshot from elsewhere. Any bytes must be refused with a
 * message or accepted; an accepted state must serialise back to exactly the
 * input and step on for a second of play (inputs drawn from the bytes)
 * without tripping the sanitizers. Seeded with states of a stock bot match
 * (fuzz_state_seeds). */
#include "fuzz_match.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const MatchSetup *setup = fuzz_match_setup();
    static MatchState st;
    static uint8_t back[MATCH_STATE_BYTES];
    Err e;
    e.msg[0] = '\0';
    if (match_deserialize(setup, data, size, &st, &e) != 0) {
        if (strncmp(e.msg, "match state: ", 13) != 0)
            abort();
        return 0;
    }
    match_serialize(&st, back);
    if (memcmp(back, data, MATCH_STATE_BYTES) != 0)
        abort();
    for (int t = 0; t < RULES_TICK_HZ; t++) {
        uint8_t in[2] = {data[(size_t)t % size], data[(size_t)(t * 7 + 3) % size]};
        MatchEvents ev;
        match_step(setup, &st, in, &ev);
        if (ev.count > MATCH_MAX_EVENTS)
            abort();
    }
    return 0;
}
