/* fuzz_state_seeds: writes serialised states of a match (fuzz_match.h)
 * played by fixed inputs, every 20th tick, into the folder given: the seed
 * corpus of fuzz_state. */
#include "fuzz_match.h"
#include "sim/input.h"
#include "base/mem.h"

#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_state_seeds FOLDER\n");
        return 2;
    }
    mem_init();
    const MatchSetup *setup = fuzz_match_setup();
    MatchState st;
    match_start(setup, &st);
    int n = 0;
    for (int t = 0; t < 600 && st.phase != MATCH_OVER; t++) {
        uint8_t in[2] = {(uint8_t)(t % 40 == 0 ? INPUT_SLOT1 : (t % 40 > 30 ? INPUT_FORWARD : 0)),
                         (uint8_t)(t % 55 == 7 ? INPUT_SLOT1 : (t % 55 > 40 ? INPUT_GUARD : 0))};
        match_step(setup, &st, in, NULL);
        if (t % 20 != 0)
            continue;
        uint8_t bytes[MATCH_STATE_BYTES];
        match_serialize(&st, bytes);
        char path[1024];
        snprintf(path, sizeof path, "%s/state-%03d", argv[1], t);
        FILE *f = fopen(path, "wb");
        if (!f || fwrite(bytes, 1, sizeof bytes, f) != sizeof bytes || fclose(f) != 0) {
            fprintf(stderr, "fuzz_state_seeds: cannot write %s\n", path);
            return 1;
        }
        n++;
    }
    printf("%d seeds in %s\n", n, argv[1]);
    return 0;
}
