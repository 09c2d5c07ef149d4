/* render_util: what the render tests share: a display (each test re-runs
 * itself under xvfb-run when it has none, so `ctest` works by hand as under
 * ./run.sh test), PNG comparison with a per-channel tolerance and a pixel
 * budget that writes a diff image on failure, and running the fight program.
 */
#ifndef FIGHT_RENDER_UTIL_H
#define FIGHT_RENDER_UTIL_H

#include <stddef.h>
#include <stdint.h>

/* Makes sure there is a display: with none, re-executes argv under
 * `xvfb-run -a` (once); returns only when there is one. */
void rt_need_display(int argc, char **argv);

typedef struct RtCompare {
    int width, height;
    long over;      /* pixels with a channel differing by more than the tolerance */
    int worst;      /* the largest channel difference */
    char diff[512]; /* the diff image written when the budget is exceeded, else "" */
} RtCompare;

/* Compares the PNG at actual with the one at golden: 0 when the sizes agree
 * and at most budget pixels differ by more than tolerance in a channel; -1
 * otherwise (a missing or unreadable file too, with why on stderr), after
 * writing diff_path (the golden image dimmed, with the pixels over tolerance
 * in red). */
int rt_compare_png(const char *actual, const char *golden, int tolerance, long budget,
                   const char *diff_path, RtCompare *out);

/* Reads a PNG's size; 0 or -1. */
int rt_png_size(const char *path, int *width, int *height);

#endif
