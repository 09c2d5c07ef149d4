/* render_util: see render_util.h. */
#define _POSIX_C_SOURCE 200809L
#include "render_util.h"

#include <stb_image.h>
#include <stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void rt_need_display(int argc, char **argv)
{
    const char *d = getenv("DISPLAY");
    if (d && d[0])
        return;
    if (getenv("FIGHT_RT_REEXEC")) {
        fprintf(stderr, "%s: no display even under xvfb-run\n", argv[0]);
        exit(1);
    }
    setenv("FIGHT_RT_REEXEC", "1", 1);
    char **args = calloc((size_t)argc + 5, sizeof *args);
    if (!args)
        exit(1);
    args[0] = "xvfb-run";
    args[1] = "-a";
    args[2] = "-s";
    args[3] = "-screen 0 1280x720x24";
    for (int i = 0; i < argc; i++)
        args[4 + i] = argv[i];
    fprintf(stderr, "%s: no DISPLAY; running under xvfb-run\n", argv[0]);
    execvp("xvfb-run", args);
    fprintf(stderr, "%s: no display, and xvfb-run cannot be run (install xvfb)\n", argv[0]);
    exit(1);
}

int rt_png_size(const char *path, int *width, int *height)
{
    int comp;
    return stbi_info(path, width, height, &comp) ? 0 : -1;
}

int rt_compare_png(const char *actual, const char *golden, int tolerance, long budget,
                   const char *diff_path, RtCompare *out)
{
    memset(out, 0, sizeof *out);
    int aw, ah, gw, gh, comp;
    unsigned char *a = stbi_load(actual, &aw, &ah, &comp, 3);
    unsigned char *g = stbi_load(golden, &gw, &gh, &comp, 3);
    int rc = 0;
    if (!a || !g) {
        fprintf(stderr, "cannot read %s\n", !a ? actual : golden);
        rc = -1;
    } else if (aw != gw || ah != gh) {
        fprintf(stderr, "%s is %dx%d, %s is %dx%d\n", actual, aw, ah, golden, gw, gh);
        rc = -1;
    } else {
        out->width = aw;
        out->height = ah;
        size_t n = (size_t)aw * (size_t)ah;
        unsigned char *diff = malloc(n * 3);
        for (size_t i = 0; i < n; i++) {
            int worst = 0;
            for (size_t c = 0; c < 3; c++) {
                int d = abs((int)a[3 * i + c] - (int)g[3 * i + c]);
                worst = d > worst ? d : worst;
            }
            if (worst > out->worst)
                out->worst = worst;
            int over = worst > tolerance;
            out->over += over;
            if (diff) {
                unsigned char grey = (unsigned char)((g[3 * i] + g[3 * i + 1] + g[3 * i + 2]) / 9);
                diff[3 * i] = over ? 255 : grey;
                diff[3 * i + 1] = over ? 0 : grey;
                diff[3 * i + 2] = over ? 0 : grey;
            }
        }
        if (out->over > budget) {
            rc = -1;
            if (diff && diff_path && stbi_write_png(diff_path, aw, ah, 3, diff, aw * 3))
                snprintf(out->diff, sizeof out->diff, "%s", diff_path);
        }
        free(diff);
    }
    stbi_image_free(a);
    stbi_image_free(g);
    return rc;
}
