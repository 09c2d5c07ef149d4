/* cl_room: the editor, the fight room and the way between them (see
 * cl_room.h). */
#include "app/cl_room.h"

#include "editor/ed_frame.h"
#include "fight/fm_practice.h"
#include "base/mem.h"
#include "io/stock.h"
#include "render/r_target.h"

#include <stdio.h>
#include <string.h>

#define ROOM_MAX_DT_S 0.1f /* a stalled frame does not jump the swing */

void cl_room_init(ClRoom *room, ClApp *app, Ed *ed)
{
    memset(room, 0, sizeof *room);
    room->app = app;
    room->ed = ed;
}

static void cl_room_close_fight(ClRoom *room)
{
    if (room->fm) {
        fm_shutdown(room->fm);
        mem_free(room->fm);
        room->fm = NULL;
    }
    mem_free(room->bot);
    mem_free(room->autopilot);
    room->bot = room->autopilot = NULL;
}

int cl_room_open(ClRoom *room, FmSource *src, const FmDesc *desc, Err *e)
{
    Fm *fm = mem_calloc(1, sizeof *fm);
    if (!fm) {
        src->ops->close(src);
        mem_free(src);
        return err_set(e, ERR_NOMEM, "out of memory for the fight room");
    }
    FmDesc d = *desc;
    d.rig = &room->app->rig;
    d.from_editor = room->ed != NULL;
    int rc = fm_init(fm, src, &d, e);
    if (rc) {
        fm_shutdown(fm);
        mem_free(fm);
        return rc;
    }
    for (int i = 0; i < fm->keys.error_count && i < FM_KEYS_MAX_ERRORS; i++)
        fprintf(stderr, "fight: keys: %s\n", fm->keys.error[i]);
    if (fm->keys.error_count)
        fprintf(stderr, "fight: keys: %d line%s refused; the default keys stand for %s\n",
                fm->keys.error_count, fm->keys.error_count > 1 ? "s" : "",
                fm->keys.error_count > 1 ? "them" : "it");
    room->fm = fm;
    return ERR_OK;
}

int cl_room_practice(ClRoom *room, const ClPractice *p, Err *e)
{
    cl_room_close_fight(room);
    room->bot = mem_alloc(sizeof *room->bot);
    if (p->autopilot)
        room->autopilot = mem_alloc(sizeof *room->autopilot);
    FmLocal *m = mem_calloc(1, sizeof *m);
    if (!room->bot || (p->autopilot && !room->autopilot) || !m) {
        mem_free(m);
        cl_room_close_fight(room);
        return err_set(e, ERR_NOMEM, "out of memory for the practice match");
    }
    char bot_name[FM_BOT_NAME_MAX], pilot_name[FM_BOT_NAME_MAX];
    FmLocalDesc d;
    memset(&d, 0, sizeof d);
    d.rig = &room->app->rig;
    int rc = fm_bot_load(p->bot ? p->bot : CL_DEFAULT_BOT, room->bot, bot_name, e);
    if (!rc && p->autopilot)
        rc = fm_bot_load(p->autopilot, room->autopilot, pilot_name, e);
    if (!rc && p->loadout.count == 0)
        rc = stock_loadout(d.rig, &d.loadout[0], e);
    else
        d.loadout[0] = p->loadout;
    if (!rc)
        rc = stock_loadout(d.rig, &d.loadout[1], e);
    d.options = p->options;
    d.me = 0;
    d.bot = room->bot;
    d.bot_name = bot_name;
    d.autopilot = p->autopilot ? room->autopilot : NULL;
    if (!rc)
        rc = fm_local_open(m, &d, 0.0, e);
    if (rc) {
        mem_free(m);
        cl_room_close_fight(room);
        return rc;
    }
    return cl_room_open(room, &m->src, &p->fight, e);
}

int cl_room_net(ClRoom *room, const FmNetDesc *net, const FmDesc *desc, Err *e)
{
    cl_room_close_fight(room);
    FmNet *m = mem_calloc(1, sizeof *m);
    if (!m) {
        if (net->own_net) {
            cl_close(net->net);
            mem_free(net->net);
        }
        return err_set(e, ERR_NOMEM, "out of memory for the match");
    }
    FmNetDesc d = *net;
    d.rig = &room->app->rig;
    int rc = fm_net_open(m, &d, e);
    if (rc) {
        mem_free(m);
        return rc;
    }
    return cl_room_open(room, &m->src, desc, e);
}

/* A replay from a file (path) or from memory (blob, named name). */
static int cl_room_open_replay(ClRoom *room, const char *path, const uint8_t *blob, size_t len,
                               const char *name, const FmDesc *desc, Err *e)
{
    cl_room_close_fight(room);
    RpReplay *rp = mem_calloc(1, sizeof *rp);
    if (!rp)
        return err_set(e, ERR_NOMEM, "out of memory for the replay");
    int rc = path ? rp_open_file(rp, &room->app->rig, path, e)
                  : rp_open(rp, &room->app->rig, blob, len, name, e);
    if (rc) {
        mem_free(rp);
        return rc;
    }
    return cl_room_open(room, &rp->src, desc, e);
}

int cl_room_replay(ClRoom *room, const char *path, const FmDesc *desc, Err *e)
{
    return cl_room_open_replay(room, path, NULL, 0, NULL, desc, e);
}

int cl_room_replay_blob(ClRoom *room, const uint8_t *blob, size_t len, const char *name,
                        const FmDesc *desc, Err *e)
{
    return cl_room_open_replay(room, NULL, blob, len, name, desc, e);
}

/* The editor's Fight button: its loadout against the bot it chose. */
static void cl_room_editor_fight(ClRoom *room)
{
    Ed *ed = room->ed;
    ClPractice p;
    memset(&p, 0, sizeof p);
    ed_fight_loadout(ed, &p.loadout);
    char bot[FM_BOT_NAME_MAX];
    p.bot = fm_bot_name(ed_fight_bot(ed), bot);
    p.fight = room->editor_fight;
    Err e;
    if (cl_room_practice(room, &p, &e)) {
        ed_say(ed, 1, "fight: %s", e.msg);
        return;
    }
    if (!room->fm->message[0])
        fm_say(room->fm, 0, "%s against bot: %s",
               ed_chain(ed)->count ? "your loadout"
                                   : "the attack being edited alone (the loadout is "
                                     "empty)",
               bot);
}

/* The loadout a server match is queued with: the chain's attacks when every
 * one is saved on the server (the attack being edited when the chain is
 * empty and it is saved there), else the player's stored loadout there (the
 * stock attacks when it is empty). */
static int cl_room_server_loadout(ClRoom *room, ProtoLoadout *out, const char **what, Err *e)
{
    Ed *ed = room->ed;
    const EdChain *chain = ed_chain(ed);
    memset(out, 0, sizeof *out);
    int all = chain->count > 0;
    for (int i = 0; i < chain->count; i++)
        all &= chain->link[i].server_id > 0;
    if (all) {
        out->count = (uint8_t)chain->count;
        for (int i = 0; i < chain->count; i++)
            out->attack_id[i] = (uint64_t)chain->link[i].server_id;
        *what = "your chain";
        return ERR_OK;
    }
    if (chain->count == 0 && ed_attack_server_id(ed) > 0 && !ed_dirty(ed)) {
        out->count = 1;
        out->attack_id[0] = (uint64_t)ed_attack_server_id(ed);
        *what = "the attack being edited";
        return ERR_OK;
    }
    int gave = 0;
    int rc = fm_net_ensure_loadout(ed_server_net(ed_server(ed)), &room->app->rig, &gave, e);
    *what = gave ? "the stock loadout (saved as yours on the server)"
                 : (chain->count ? "your loadout on the server (the chain has attacks not "
                                   "saved there)"
                                 : "your loadout on the server");
    return rc;
}

static void cl_room_editor_server_fight(ClRoom *room)
{
    Ed *ed = room->ed;
    EdServer *sv = ed_server(ed);
    if (!ed_server_online(sv)) {
        ed_say(ed, 1, "fight a server bot: %s", ed_server_status(sv));
        return;
    }
    FmNetDesc d;
    memset(&d, 0, sizeof d);
    d.net = ed_server_net(sv);
    d.queue.mode = PROTO_QUEUE_BOT;
    char bot[FM_BOT_NAME_MAX];
    snprintf(d.queue.bot, sizeof d.queue.bot, "%s", fm_bot_name(ed_fight_bot(ed), bot));
    const char *what = "";
    Err e;
    int rc = cl_room_server_loadout(room, &d.queue.loadout, &what, &e);
    if (!rc)
        rc = cl_room_net(room, &d, &room->editor_fight, &e);
    if (rc) {
        ed_say(ed, 1, "fight a server bot: %s", e.msg);
        if (e.code == ERR_IO)
            ed_server_poll(sv);
        return;
    }
    if (!room->fm->message[0])
        fm_say(room->fm, 0, "%s against the server's bot: %s", what, d.queue.bot);
}

/* The Matches window's Watch and Replay: a live match spectated on the
 * editor's connection, or a stored one fetched and opened in replay mode. */
static void cl_room_editor_match(ClRoom *room, int watch, int64_t id)
{
    Ed *ed = room->ed;
    EdServer *sv = ed_server(ed);
    Err e;
    int rc;
    if (watch) {
        FmNetDesc d;
        memset(&d, 0, sizeof d);
        d.net = ed_server_net(sv);
        d.watch = id;
        rc = cl_room_net(room, &d, &room->editor_fight, &e);
    } else {
        uint8_t *blob = mem_alloc(REPLAY_MAX_BYTES);
        size_t len = 0;
        char name[64];
        snprintf(name, sizeof name, "match %lld", (long long)id);
        rc = !blob ? err_set(&e, ERR_NOMEM, "out of memory for the replay")
                   : ed_server_replay(sv, id, blob, &len, &e);
        if (!rc)
            rc = cl_room_replay_blob(room, blob, len, name, &room->editor_fight, &e);
        mem_free(blob);
    }
    if (rc) {
        ed_say(ed, 1, "%s match %lld: %s", watch ? "watching" : "replaying", (long long)id, e.msg);
        if (e.code == ERR_IO)
            ed_server_poll(sv);
        return;
    }
    ed_matches_close(ed);
}

void cl_room_frame(ClRoom *room, float dt)
{
    ClApp *app = room->app;
    if (dt < 0.0f)
        dt = 0.0f;
    else if (dt > ROOM_MAX_DT_S)
        dt = ROOM_MAX_DT_S;
    if (room->fm) {
        fm_frame(room->fm, &app->win, app->r, dt);
        int to = fm_exit(room->fm);
        if (to == FM_STAY)
            return;
        cl_room_close_fight(room);
        if (!room->ed)
            room->quit = 1;
        else
            ed_title_forget(room->ed); /* the editor's title again */
        /* FM_QUIT with the editor behind: the window's close request stays for
         * the editor, which asks about unsaved changes. */
        return;
    }
    if (!room->ed) {
        room->quit = 1;
        return;
    }
    ed_frame(room->ed, &app->win, app->r, dt);
    if (ed_done(room->ed)) {
        room->quit = 1;
        return;
    }
    int64_t match = 0;
    int ask = ed_fight_take(room->ed, &match);
    if (ask == ED_FIGHT_SERVER)
        cl_room_editor_server_fight(room);
    else if (ask == ED_FIGHT_WATCH || ask == ED_FIGHT_REPLAY)
        cl_room_editor_match(room, ask == ED_FIGHT_WATCH, match);
    else if (ask)
        cl_room_editor_fight(room);
}

int cl_room_done(const ClRoom *room)
{
    return room->quit;
}

void cl_room_run(ClRoom *room, const ClRun *run)
{
    double last = win_time();
    while (!*run->stop && !cl_room_done(room)) {
        win_poll(&room->app->win);
        double now = win_time();
        cl_room_frame(room, (float)(now - last));
        last = now;
        win_swap(&room->app->win);
    }
}

int cl_room_screenshot(ClRoom *room, const char *out, int frames, Err *e)
{
    ClApp *app = room->app;
    RTarget t;
    int rc = r_target_init(&t, app->win.fb_width, app->win.fb_height, e);
    if (rc)
        return rc;
    for (int i = 0; i < frames && !cl_room_done(room); i++) {
        win_poll(&app->win);
        r_target_bind(&t);
        cl_room_frame(room, 1.0f / RULES_TICK_HZ);
    }
    size_t bytes = (size_t)t.width * (size_t)t.height * 4;
    uint8_t *rgba = mem_alloc(bytes);
    rc = rgba ? r_target_read(&t, rgba, e) : err_set(e, ERR_NOMEM, "out of memory");
    if (!rc)
        rc = r_png_write(out, rgba, t.width, t.height, e);
    mem_free(rgba);
    r_target_free(&t);
    return rc;
}

void cl_room_close(ClRoom *room)
{
    cl_room_close_fight(room);
}
