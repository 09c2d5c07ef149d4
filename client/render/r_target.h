/* r_target: an offscreen framebuffer to render into, its pixels read back,
 * and PNG files (stb_image_write): how `fight render`, the golden-image tests
 * and the docs' pictures get their images without a window on screen.
 *
 * The target is multisampled like the window (R_TARGET_SAMPLES, or fewer if
 * the driver has fewer) and resolved into a plain RGBA8 framebuffer on read.
 * Pixels are RGBA8, rows top first. Needs a current GL 3.3 context.
 */
#ifndef FIGHT_R_TARGET_H
#define FIGHT_R_TARGET_H

#include "base/err.h"

#include <epoxy/gl.h>
#include <stdint.h>

#define R_TARGET_SAMPLES 4
#define R_TARGET_MAX_SIZE 4096

typedef struct RTarget {
    int width, height, samples;
    GLuint fbo, color, depth;       /* multisampled */
    GLuint resolve_fbo, resolve_rb; /* single-sampled */
} RTarget;

/* ERR_RANGE for a size outside [1, R_TARGET_MAX_SIZE]; ERR_INTERNAL when the
 * driver refuses the framebuffer. */
int r_target_init(RTarget *t, int width, int height, Err *e);
/* The same with samples (at most the driver's) instead of R_TARGET_SAMPLES. */
int r_target_init_samples(RTarget *t, int width, int height, int samples, Err *e);
void r_target_free(RTarget *t);
/* Binds the target for drawing (viewport included). */
void r_target_bind(const RTarget *t);
/* Resolves the target into the framebuffer fbo (same size; colour only). */
void r_target_resolve_to(const RTarget *t, GLuint fbo);
/* Resolves and reads the pixels into rgba (width * height * 4 bytes). */
int r_target_read(const RTarget *t, uint8_t *rgba, Err *e);

/* Writes RGBA8 pixels (rows top first) as an RGB PNG (the alpha dropped:
 * frames are opaque); ERR_IO naming the path. */
int r_png_write(const char *path, const uint8_t *rgba, int width, int height, Err *e);

#endif
