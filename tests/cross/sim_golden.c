/* sim-golden: the golden hashes checked in a build of the simulation alone.
 *
 *   sim-golden FIXTURE GOLDEN_FILE
 *
 * FIXTURE comes from `fight-anim golden --fixture` (the rig and the stock
 * attacks as the JSON reader left them, the bots' scripts); this program
 * links fight_sim and common/io/golden.c (with file.c and mem.c), nothing else, so it builds for a CPU
 * the rest of the project has no libraries for. It compiles the bots, sets
 * every match up and plays it here, and compares each match's length and last
 * hash with GOLDEN_FILE's, as fight-anim golden does. Exit status 0 when every
 * match agrees, 1 otherwise, 2 for bad usage.
 */
#include "io/golden.h"

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: sim-golden FIXTURE GOLDEN_FILE\n");
        return 2;
    }
    static Golden g;
    Err e;
    if (golden_fixture_read(&g, argv[1], &e)) {
        fprintf(stderr, "sim-golden: %s\n", e.msg);
        return 1;
    }
    return golden_check(&g, argv[2], "sim-golden");
}
