/* ed_server: the editor's requests to fightd (see ed_server.h). */
#include "editor/ed_server.h"

#include <stdio.h>
#include <string.h>

void ed_server_init(EdServer *s, const char *address, const char *name)
{
    memset(s, 0, sizeof *s);
    s->call_timeout_ms = ED_SERVER_CALL_TIMEOUT_MS;
    snprintf(s->address, sizeof s->address, "%s", address ? address : "");
    snprintf(s->name, sizeof s->name, "%s", name ? name : "");
    if (s->address[0])
        snprintf(s->status, sizeof s->status, "offline: not connected to %s yet", s->address);
    else
        snprintf(s->status, sizeof s->status,
                 "offline: no server given (--server HOST:PORT); working on files");
}

void ed_server_close(EdServer *s)
{
    if (s->online)
        cl_close(&s->net);
    s->online = 0;
    s->call = ED_CALL_NONE; /* its request went with the connection */
    s->request = 0;
}

/* What every call does with its result: network trouble takes the editor
 * offline (and says so), anything else is the server's verdict. */
static int ed_server_done(EdServer *s, int rc, const Err *e)
{
    if (rc == ERR_IO) {
        ed_server_close(s);
        snprintf(s->status, sizeof s->status, "offline: lost %s (%s); working on files", s->address,
                 e ? e->msg : "network error");
    }
    return rc;
}

/* ---- the call in flight ---- */

/* The call ends: its result waits for ed_server_take; network trouble
 * has taken the editor offline (ed_server_done). */
static void ed_server_finish(EdServer *s, int rc, const Err *e)
{
    s->doing.rc = rc;
    snprintf(s->doing.msg, sizeof s->doing.msg, "%s", rc && e ? e->msg : "");
    s->done = s->doing;
    s->done_ready = 1;
    s->call = ED_CALL_NONE;
    s->request = 0;
    ed_server_done(s, rc, e);
}

/* A call that could not start: nothing to take, the caller says why. */
static int ed_server_abort(EdServer *s, int rc, const Err *e)
{
    s->call = ED_CALL_NONE;
    s->request = 0;
    return ed_server_done(s, rc, e);
}

static int ed_server_ready(EdServer *s, Err *e)
{
    if (!s->online)
        return err_set(e, ERR_STATE, "offline: %s",
                       s->address[0] ? "not connected (Connect tries again)" : "no server given");
    return ERR_OK;
}

/* Sends s->msg as the call's request. */
static int ed_server_send(EdServer *s, Err *e)
{
    s->net.timeout_ms = s->call_timeout_ms; /* taken by the request when it is asked */
    s->request = cl_request(&s->net, &s->msg, e);
    s->net.timeout_ms = ED_SERVER_TIMEOUT_MS;
    return s->request ? ERR_OK : (e->code ? e->code : ERR_IO);
}

static int ed_server_begin(EdServer *s, int call, Err *e)
{
    int rc = ed_server_ready(s, e);
    if (rc)
        return rc;
    if (s->call)
        return err_set(e, ERR_STATE, "the server is busy with the last request: wait for it");
    memset(&s->doing, 0, sizeof s->doing);
    s->doing.call = call;
    s->call = call;
    s->since = cl_now_s();
    return ERR_OK;
}

/* The next page of the list, asked for. */
static int ed_server_ask_page(EdServer *s, Err *e)
{
    int rc = cl_listing_ask(&s->net, &s->listing, &s->msg, e);
    return rc ? rc : ed_server_send(s, e);
}

static int ed_server_start_list(EdServer *s, Err *e)
{
    int rc = ed_server_begin(s, ED_CALL_LIST, e);
    if (rc)
        return rc;
    s->fresh_count = s->fresh_mine = 0;
    cl_listing_init(&s->listing, PROTO_ATTACK_LIST, PROTO_LIST_MINE);
    return (rc = ed_server_ask_page(s, e)) ? ed_server_abort(s, rc, e) : ERR_OK;
}

/* A page of the list came: its entries kept, then the next page, the
 * shared list after the player's own, or the whole list shown. */
static int ed_server_page(EdServer *s, Err *e)
{
    const ProtoAttackListOk *page = &s->msg.u.list_ok;
    for (int i = 0; i < page->count && s->fresh_count < ED_SERVER_LIST_MAX; i++)
        s->fresh[s->fresh_count++] = page->entry[i];
    int more = cl_listing_next(&s->listing, &s->msg) && s->fresh_count < ED_SERVER_LIST_MAX;
    if (!more && s->listing.which == PROTO_LIST_MINE) {
        s->fresh_mine = s->fresh_count;
        cl_listing_init(&s->listing, PROTO_ATTACK_LIST, PROTO_LIST_SHARED);
        more = s->fresh_count < ED_SERVER_LIST_MAX;
    }
    if (more)
        return ed_server_ask_page(s, e);
    memcpy(s->list, s->fresh, (size_t)s->fresh_count * sizeof s->fresh[0]);
    s->list_count = s->fresh_count;
    s->mine_count = s->fresh_mine;
    ed_server_finish(s, ERR_OK, NULL);
    return ERR_OK;
}

/* The call's reply, if it has come. */
static void ed_server_drive(EdServer *s)
{
    static const int expect[] = {0, PROTO_ATTACK_LIST_OK, PROTO_ATTACK_SAVED, PROTO_OK};
    Err e;
    err_clear(&e);
    int rc = cl_reply(&s->net, s->request, expect[s->call], &s->msg, &e);
    if (rc == CL_PENDING)
        return;
    s->request = 0;
    if (rc) {
        ed_server_finish(s, rc, &e);
        return;
    }
    int call = s->call;
    if (call == ED_CALL_LIST) {
        if ((rc = ed_server_page(s, &e)))
            ed_server_finish(s, rc, &e);
        return;
    }
    if (call == ED_CALL_SAVE) {
        s->doing.id = (int64_t)s->msg.u.saved.attack_id;
        s->doing.shared = s->msg.u.saved.shared;
        s->doing.stats = s->msg.u.saved.stats;
    }
    ed_server_finish(s, ERR_OK, NULL);
    /* What the write changed, shown: the list again, as its own call (one
     * that cannot start leaves the list as it was; a lost connection has
     * said so in the status). */
    if (s->online)
        ed_server_start_list(s, &e);
}

int ed_server_poll(EdServer *s)
{
    if (!s->online)
        return 0;
    /* The client library's poll: it answers ENet's pings and notices a
     * server that went away, without waiting; the call's reply is filed. */
    if (cl_poll(&s->net, 0, NULL) >= 0) {
        if (s->call)
            ed_server_drive(s);
        return s->online ? 0 : 1;
    }
    if (s->call) {
        Err e;
        err_set(&e, ERR_IO, "%s closed the connection or stopped answering", s->address);
        ed_server_finish(s, ERR_IO, &e);
    }
    ed_server_close(s);
    snprintf(s->status, sizeof s->status,
             "offline: %s closed the connection or stopped answering; working on files",
             s->address);
    return 1;
}

int ed_server_take(EdServer *s, EdServerDone *out)
{
    if (!s->done_ready)
        return 0;
    *out = s->done;
    s->done_ready = 0;
    return 1;
}

const char *ed_server_doing(const EdServer *s, char *buf, size_t size)
{
    double t = cl_now_s() - s->since;
    switch (s->call) {
    case ED_CALL_LIST:
        snprintf(buf, size, "fetching the list (page %d)... %.1f s", s->listing.pages, t);
        break;
    case ED_CALL_SAVE:
        snprintf(buf, size, "saving \"%s\"... %.1f s", s->doing.attack.name, t);
        break;
    case ED_CALL_DELETE:
        snprintf(buf, size, "deleting #%lld... %.1f s", (long long)s->doing.id, t);
        break;
    default: return NULL;
    }
    return buf;
}

int ed_server_connect(EdServer *s, Err *e)
{
    if (!s->address[0])
        return err_set(e, ERR_STATE, "no server given: start the editor with --server HOST:PORT");
    ed_server_close(s);
    int registered = 0;
    int rc = cl_connect(&s->net, s->address, "fight", ED_SERVER_TIMEOUT_MS, e);
    if (rc) {
        snprintf(s->status, sizeof s->status, "offline: %s; working on files", e->msg);
        return rc;
    }
    s->net.timeout_ms = ED_SERVER_TIMEOUT_MS;
    s->online = 1;
    if ((rc = cl_account(&s->net, s->name, &registered, e))) {
        ed_server_close(s);
        snprintf(s->status, sizeof s->status, "offline: %s; working on files", e->msg);
        return rc;
    }
    snprintf(s->status, sizeof s->status, "online: %s as %s%s", s->address, s->name,
             registered ? " (registered just now; its key pair is kept on this machine)" : "");
    return ed_server_refresh(s, e);
}

int ed_server_refresh(EdServer *s, Err *e)
{
    return ed_server_start_list(s, e);
}

int ed_server_save(EdServer *s, int64_t id, int shared, const Attack *a, Err *e)
{
    int rc = ed_server_begin(s, ED_CALL_SAVE, e);
    if (rc)
        return rc;
    s->doing.attack = *a;
    memset(&s->msg, 0, sizeof s->msg);
    s->msg.type = PROTO_ATTACK_SAVE;
    s->msg.u.save.attack_id = (uint64_t)id;
    s->msg.u.save.privacy = shared ? PROTO_PRIVACY_SHARED : PROTO_PRIVACY_PRIVATE;
    s->msg.u.save.attack = *a;
    return (rc = ed_server_send(s, e)) ? ed_server_abort(s, rc, e) : ERR_OK;
}

int ed_server_delete(EdServer *s, int64_t id, Err *e)
{
    int rc = ed_server_begin(s, ED_CALL_DELETE, e);
    if (rc)
        return rc;
    s->doing.id = id;
    memset(&s->msg, 0, sizeof s->msg);
    s->msg.type = PROTO_ATTACK_DELETE;
    s->msg.u.id.id = (uint64_t)id;
    return (rc = ed_server_send(s, e)) ? ed_server_abort(s, rc, e) : ERR_OK;
}

int ed_server_get(EdServer *s, int64_t id, ProtoAttackInfo *out, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc : ed_server_done(s, cl_attack_get(&s->net, id, out, e), e);
}

int ed_server_loadout_get(EdServer *s, int64_t ids[PROTO_LOADOUT_MAX], int *n, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc : ed_server_done(s, cl_loadout_get(&s->net, ids, n, e), e);
}

int ed_server_loadout_set(EdServer *s, const int64_t *ids, int n, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc : ed_server_done(s, cl_loadout_set(&s->net, ids, n, e), e);
}

int ed_server_online(const EdServer *s)
{
    return s->online;
}

const char *ed_server_status(const EdServer *s)
{
    return s->status;
}

EdCall ed_server_call(const EdServer *s)
{
    return (EdCall)s->call;
}

int ed_server_is_mine(const EdServer *s, const ProtoListEntry *le)
{
    return le >= s->list && le - s->list < s->mine_count;
}

int ed_server_mine_count(const EdServer *s)
{
    return s->mine_count;
}

const ProtoListEntry *ed_server_row(const EdServer *s, int i)
{
    return i >= 0 && i < s->list_count ? &s->list[i] : NULL;
}

int ed_server_row_of(const EdServer *s, const ProtoListEntry *le)
{
    return (int)(le - s->list);
}

ClNet *ed_server_net(EdServer *s)
{
    return &s->net;
}

void ed_server_set_timeout(EdServer *s, int timeout_ms)
{
    s->net.timeout_ms = timeout_ms;
    s->call_timeout_ms = timeout_ms;
}

const ProtoListEntry *ed_server_find(const EdServer *s, int64_t id)
{
    for (int i = 0; i < s->list_count; i++)
        if ((int64_t)s->list[i].attack_id == id)
            return &s->list[i];
    return NULL;
}

void ed_server_row_label(const EdServer *s, int i, char *label, size_t size)
{
    const ProtoListEntry *le = &s->list[i];
    if (i < s->mine_count)
        snprintf(label, size, "#%llu %s (%s)##row%d", (unsigned long long)le->attack_id, le->name,
                 le->shared ? "shared" : "private", i);
    else
        snprintf(label, size, "#%llu %s by %s##row%d", (unsigned long long)le->attack_id, le->name,
                 le->owner, i);
}

int ed_server_matches(EdServer *s, int which, int64_t before, ProtoMatchListOk *out, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc
              : ed_server_done(
                    s, cl_match_list(&s->net, which, before, PROTO_MATCH_LIST_MAX, out, e), e);
}

int ed_server_replay(EdServer *s, int64_t match_id, uint8_t *out, size_t *len, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc
              : ed_server_done(s, cl_replay_fetch(&s->net, match_id, out, REPLAY_MAX_BYTES, len, e),
                               e);
}
