/* win: the GLFW window, the GL 3.3 core context and the input queue (see
 * win.h). */
#define _GNU_SOURCE /* dl_iterate_phdr, RTLD_NODELETE (sanitizer builds) */
#include "render/win.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WIN_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define WIN_ASAN 1
#endif

#if defined(WIN_ASAN)
#include <dlfcn.h>
#include <link.h>

/* Sanitizer builds only. glfwTerminate closes the display, and Mesa unloads
 * its driver then; LeakSanitizer reports what the driver keeps until exit
 * only after that, as "<unknown module>", which no suppression can name
 * (tests/render/lsan.supp). Pinning the graphics stack's libraries (never
 * ours) keeps them mapped, so their allocations carry their names. */
static int win_pin_one(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    (void)data;
    const char *n = info->dlpi_name;
    if (n && (strstr(n, "_dri.so") || strstr(n, "libgallium") || strstr(n, "libGLX_mesa") ||
              strstr(n, "libLLVM") || strstr(n, "libglapi")))
        dlopen(n, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    return 0;
}

static void win_pin_driver(void)
{
    dl_iterate_phdr(win_pin_one, NULL);
}
#else
static void win_pin_driver(void) {}
#endif

/* Every way out of GLFW goes through here, the failed opens included: a
 * refused 3.3 context has loaded the driver too (the probe's context, GLX's
 * configs), and its leaks must keep their names as well. */
static void win_terminate(void)
{
    win_pin_driver();
    glfwTerminate();
}

/* GLFW reports errors through a callback with no user pointer, so the last
 * message lives here until win_open turns it into an Err. */
static char win_glfw_error[256];
static int win_glfw_code;
static int win_is_open;

static void win_on_error(int code, const char *text)
{
    win_glfw_code = code;
    snprintf(win_glfw_error, sizeof win_glfw_error, "%s", text ? text : "unknown error");
}

static Win *win_of(GLFWwindow *g)
{
    return (Win *)glfwGetWindowUserPointer(g);
}

static void win_on_key(GLFWwindow *g, int key, int scancode, int action, int mods)
{
    WinEvent ev = {
        .type = WIN_EV_KEY, .key = key, .scancode = scancode, .action = action, .mods = mods};
    win_push(win_of(g), &ev);
}

static void win_on_char(GLFWwindow *g, unsigned codepoint)
{
    WinEvent ev = {.type = WIN_EV_CHAR, .codepoint = codepoint};
    win_push(win_of(g), &ev);
}

static void win_on_button(GLFWwindow *g, int button, int action, int mods)
{
    WinEvent ev = {.type = WIN_EV_BUTTON, .key = button, .action = action, .mods = mods};
    win_push(win_of(g), &ev);
}

static void win_on_move(GLFWwindow *g, double x, double y)
{
    WinEvent ev = {.type = WIN_EV_MOVE, .x = x, .y = y};
    win_push(win_of(g), &ev);
}

static void win_on_scroll(GLFWwindow *g, double x, double y)
{
    WinEvent ev = {.type = WIN_EV_SCROLL, .x = x, .y = y};
    win_push(win_of(g), &ev);
}

static void win_on_focus(GLFWwindow *g, int focused)
{
    WinEvent ev = {.type = WIN_EV_FOCUS, .action = focused ? 1 : 0};
    win_push(win_of(g), &ev);
}

static void win_refresh_sizes(Win *w)
{
    glfwGetWindowSize(w->glfw, &w->width, &w->height);
    glfwGetFramebufferSize(w->glfw, &w->fb_width, &w->fb_height);
    float sx = 1.0f, sy = 1.0f;
    glfwGetWindowContentScale(w->glfw, &sx, &sy);
    w->content_scale = sx > sy ? sx : sy;
    if (!(w->content_scale >= 0.5f && w->content_scale <= 8.0f))
        w->content_scale = 1.0f;
}

/* What the display offers when it refused a 3.3 core context: a context of
 * any version, asked for with no hints, says. */
static void win_probe_version(char *out, size_t size)
{
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    GLFWwindow *g = glfwCreateWindow(64, 64, "Fight (probe)", NULL, NULL);
    if (!g) {
        snprintf(out, size, "no OpenGL context at all (%s)", win_glfw_error);
        return;
    }
    glfwMakeContextCurrent(g);
    const char *version = (const char *)glGetString(GL_VERSION);
    const char *renderer = (const char *)glGetString(GL_RENDERER);
    snprintf(out, size, "OpenGL %s on %s", version ? version : "(unknown version)",
             renderer ? renderer : "(unknown renderer)");
    glfwMakeContextCurrent(NULL);
    glfwDestroyWindow(g);
}

int win_open(Win *w, const WinDesc *desc, Err *e)
{
    memset(w, 0, sizeof *w);
    if (win_is_open)
        return err_set(e, ERR_STATE, "a window is already open");
    win_glfw_error[0] = '\0';
    glfwSetErrorCallback(win_on_error);
    if (!glfwInit()) {
        const char *display = getenv("DISPLAY");
        const char *wayland = getenv("WAYLAND_DISPLAY");
        if ((!display || !display[0]) && (!wayland || !wayland[0]))
            return err_set(e, ERR_IO,
                           "no display: DISPLAY is not set (run it in a desktop session, or "
                           "headless under xvfb-run) (%s)",
                           win_glfw_error);
        return err_set(e, ERR_IO, "cannot open the display %s: %s",
                       display && display[0] ? display : wayland, win_glfw_error);
    }
    int width = desc->width > 0 ? desc->width : 1280;
    int height = desc->height > 0 ? desc->height : 720;
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE); /* high DPI: size in window units */
    glfwWindowHint(GLFW_VISIBLE, desc->hidden ? GLFW_FALSE : GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, desc->samples > 0 ? desc->samples : 0);
    char title[WIN_TITLE_MAX];
    snprintf(title, sizeof title, "%s", desc->title ? desc->title : "Fight");
    win_glfw_code = 0;
    w->glfw = glfwCreateWindow(width, height, title, NULL, NULL);
    if (!w->glfw) {
        int rc;
        if (win_glfw_code == GLFW_VERSION_UNAVAILABLE || win_glfw_code == GLFW_API_UNAVAILABLE ||
            win_glfw_code == GLFW_FORMAT_UNAVAILABLE) {
            char found[300], why[256];
            snprintf(why, sizeof why, "%s", win_glfw_error);
            win_probe_version(found, sizeof found);
            rc = err_set(e, ERR_VERSION,
                         "OpenGL 3.3 core is needed, and this display offers %s (%s)", found, why);
        } else {
            rc = err_set(e, ERR_IO, "cannot open a window: %s", win_glfw_error);
        }
        win_terminate();
        return rc;
    }
    glfwMakeContextCurrent(w->glfw);
    int version = epoxy_gl_version();
    const char *vs = (const char *)glGetString(GL_VERSION);
    const char *rs = (const char *)glGetString(GL_RENDERER);
    snprintf(w->gl_version, sizeof w->gl_version, "%s", vs ? vs : "?");
    snprintf(w->gl_renderer, sizeof w->gl_renderer, "%s", rs ? rs : "?");
    w->software = strstr(w->gl_renderer, "llvmpipe") || strstr(w->gl_renderer, "softpipe") ||
                  strstr(w->gl_renderer, "swrast");
    if (version < 33) {
        int rc = err_set(e, ERR_VERSION,
                         "OpenGL 3.3 core is needed, and this display offers OpenGL %s on %s",
                         w->gl_version, w->gl_renderer);
        glfwDestroyWindow(w->glfw);
        win_terminate();
        w->glfw = NULL;
        return rc;
    }
    win_pin_driver();
    glfwSwapInterval(desc->no_vsync ? 0 : 1);
    glfwSetWindowUserPointer(w->glfw, w);
    glfwSetKeyCallback(w->glfw, win_on_key);
    glfwSetCharCallback(w->glfw, win_on_char);
    glfwSetMouseButtonCallback(w->glfw, win_on_button);
    glfwSetCursorPosCallback(w->glfw, win_on_move);
    glfwSetScrollCallback(w->glfw, win_on_scroll);
    glfwSetWindowFocusCallback(w->glfw, win_on_focus);
    win_refresh_sizes(w);
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(w->glfw, &x, &y);
    w->cursor_x = x;
    w->cursor_y = y;
    win_is_open = 1;
    return ERR_OK;
}

void win_close(Win *w)
{
    if (!w->glfw)
        return;
    glfwDestroyWindow(w->glfw);
    win_terminate();
    w->glfw = NULL;
    win_is_open = 0;
}

void win_poll(Win *w)
{
    glfwPollEvents();
    win_refresh_sizes(w);
}

void win_swap(Win *w)
{
    glfwSwapBuffers(w->glfw);
}

int win_should_close(const Win *w)
{
    return glfwWindowShouldClose(w->glfw);
}

void win_set_should_close(Win *w, int close)
{
    glfwSetWindowShouldClose(w->glfw, close ? GLFW_TRUE : GLFW_FALSE);
}

void win_set_title(Win *w, const char *title)
{
    glfwSetWindowTitle(w->glfw, title);
}

void win_set_title_kept(Win *w, char *kept, size_t cap, const char *title)
{
    if (strcmp(title, kept) == 0)
        return;
    snprintf(kept, cap, "%s", title);
    win_set_title(w, title);
}

void win_push(Win *w, const WinEvent *ev)
{
    if (ev->type == WIN_EV_MOVE) {
        w->cursor_x = ev->x;
        w->cursor_y = ev->y;
    } else if (ev->type == WIN_EV_BUTTON && ev->key >= 0 && ev->key < WIN_BUTTONS) {
        w->button_down[ev->key] = ev->action == GLFW_PRESS;
        w->mods = ev->mods;
    } else if (ev->type == WIN_EV_KEY) {
        w->mods = ev->mods;
    }
    if (w->event_count >= WIN_MAX_EVENTS) {
        w->events_dropped++;
        return;
    }
    w->event[w->event_count++] = *ev;
}

const WinEvent *win_events(Win *w, int *count)
{
    memcpy(w->frame_event, w->event, (size_t)w->event_count * sizeof w->event[0]);
    w->frame_event_count = w->event_count;
    w->event_count = 0;
    w->events_dropped = 0;
    *count = w->frame_event_count;
    return w->frame_event;
}

double win_time(void)
{
    return glfwGetTime();
}
