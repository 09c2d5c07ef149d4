/* cl_app: opening and closing what the modes share (see cl_app.h). */
#include "app/cl_app.h"

#include "base/mem.h"
#include "render/r_target.h"
#include "io/rig_file.h"

#include <string.h>

int cl_app_open(ClApp *app, const ClAppDesc *desc, Err *e)
{
    memset(app, 0, sizeof *app);
    int rc = rig_load_builtin(&app->rig, e);
    if (!rc)
        rc = ui_find_font(app->font, sizeof app->font, e);
    if (rc)
        return rc;
    WinDesc wd = {desc->title, desc->width, desc->height, desc->hidden, desc->no_vsync, 0};
    if ((rc = win_open(&app->win, &wd, e)))
        return rc;
    app->r = mem_calloc(1, sizeof *app->r);
    if (!app->r) {
        win_close(&app->win);
        return err_set(e, ERR_NOMEM, "out of memory for the renderer");
    }
    if ((rc = r_init(app->r, &app->rig, e)) || (rc = ui_init(&app->win, app->font, e))) {
        cl_app_close(app);
        return rc;
    }
    /* Antialiasing in the renderer's own framebuffer, on a GPU: a software
     * rasteriser pays for every sample on the CPU (llvmpipe draws the editor
     * at a third of the frame rate with 4). */
    app->r->msaa = app->win.software ? 0 : R_TARGET_SAMPLES;
    app->ui_on = 1;
    return ERR_OK;
}

void cl_app_close(ClApp *app)
{
    if (app->ui_on)
        ui_shutdown();
    app->ui_on = 0;
    if (app->r) {
        r_shutdown(app->r);
        mem_free(app->r);
        app->r = NULL;
    }
    win_close(&app->win);
}
