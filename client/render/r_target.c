/* r_target: offscreen framebuffers and PNG output (see r_target.h). */
#include "render/r_target.h"

#include "base/mem.h"
#include "render/r_gl.h"

#include <errno.h>
#include <stb_image_write.h>
#include <string.h>

int r_target_init(RTarget *t, int width, int height, Err *e)
{
    return r_target_init_samples(t, width, height, R_TARGET_SAMPLES, e);
}

int r_target_init_samples(RTarget *t, int width, int height, int samples, Err *e)
{
    memset(t, 0, sizeof *t);
    if (width < 1 || height < 1 || width > R_TARGET_MAX_SIZE || height > R_TARGET_MAX_SIZE)
        return err_set(e, ERR_RANGE, "image size %dx%d is outside 1x1 .. %dx%d", width, height,
                       R_TARGET_MAX_SIZE, R_TARGET_MAX_SIZE);
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    t->samples = max_samples < samples ? (int)max_samples : samples;
    t->width = width;
    t->height = height;
    glGenRenderbuffers(1, &t->color);
    glBindRenderbuffer(GL_RENDERBUFFER, t->color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, t->samples, GL_RGBA8, width, height);
    glGenRenderbuffers(1, &t->depth);
    glBindRenderbuffer(GL_RENDERBUFFER, t->depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, t->samples, GL_DEPTH_COMPONENT24, width,
                                     height);
    glGenFramebuffers(1, &t->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t->fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t->color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t->depth);
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glGenRenderbuffers(1, &t->resolve_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, t->resolve_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glGenFramebuffers(1, &t->resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t->resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t->resolve_rb);
    GLenum status2 = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE || status2 != GL_FRAMEBUFFER_COMPLETE) {
        r_target_free(t);
        return err_set(e, ERR_INTERNAL,
                       "the driver refuses a %dx%d framebuffer (status 0x%x, 0x%x)", width, height,
                       status, status2);
    }
    return r_gl_check("making the offscreen framebuffer", e);
}

void r_target_free(RTarget *t)
{
    if (t->fbo)
        glDeleteFramebuffers(1, &t->fbo);
    if (t->resolve_fbo)
        glDeleteFramebuffers(1, &t->resolve_fbo);
    GLuint rb[3] = {t->color, t->depth, t->resolve_rb};
    for (int i = 0; i < 3; i++)
        if (rb[i])
            glDeleteRenderbuffers(1, &rb[i]);
    memset(t, 0, sizeof *t);
}

void r_target_bind(const RTarget *t)
{
    glBindFramebuffer(GL_FRAMEBUFFER, t->fbo);
    glViewport(0, 0, t->width, t->height);
}

void r_target_resolve_to(const RTarget *t, GLuint fbo)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
    glBlitFramebuffer(0, 0, t->width, t->height, 0, 0, t->width, t->height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
}

int r_target_read(const RTarget *t, uint8_t *rgba, Err *e)
{
    r_target_resolve_to(t, t->resolve_fbo);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t->resolve_fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, t->width, t->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    /* GL's rows run bottom up; a PNG's top down. */
    size_t row = (size_t)t->width * 4;
    uint8_t *tmp = mem_alloc(row);
    if (!tmp)
        return err_set(e, ERR_NOMEM, "out of memory for a %d-pixel row", t->width);
    for (int y = 0; y < t->height / 2; y++) {
        uint8_t *a = rgba + (size_t)y * row, *b = rgba + (size_t)(t->height - 1 - y) * row;
        memcpy(tmp, a, row);
        memcpy(a, b, row);
        memcpy(b, tmp, row);
    }
    mem_free(tmp);
    return r_gl_check("reading the image back", e);
}

int r_png_write(const char *path, const uint8_t *rgba, int width, int height, Err *e)
{
    /* The frame is opaque: RGB keeps the files a quarter smaller. */
    size_t n = (size_t)width * (size_t)height;
    uint8_t *rgb = mem_alloc(n * 3);
    if (!rgb)
        return err_set(e, ERR_NOMEM, "out of memory for a %dx%d image", width, height);
    for (size_t i = 0; i < n; i++)
        memcpy(rgb + 3 * i, rgba + 4 * i, 3);
    errno = 0;
    int ok = stbi_write_png(path, width, height, 3, rgb, width * 3);
    mem_free(rgb);
    if (!ok)
        return err_set(e, ERR_IO, "%s: cannot write the PNG%s%s", path, errno ? ": " : "",
                       errno ? strerror(errno) : "");
    return ERR_OK;
}
