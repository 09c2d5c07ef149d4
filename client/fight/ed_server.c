/* ed_server: the editor's requests to fightd (see ed_server.h). */
#include "ed_server.h"

#include <stdio.h>
#include <string.h>

void ed_server_init(EdServer *s, const char *address, const char *name)
{
    memset(s, 0, sizeof *s);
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
}

/* What every call does with its result: network trouble takes the editor
 * offline (and says so), anything else is the server's verdict. */
static int ed_server_done(EdServer *s, int rc, Err *e)
{
    if (rc == ERR_IO) {
        ed_server_close(s);
        snprintf(s->status, sizeof s->status, "offline: lost %s (%s); working on files", s->address,
                 e ? e->msg : "network error");
    }
    return rc;
}

int ed_server_poll(EdServer *s)
{
    if (!s->online)
        return 0;
    /* The client library's poll: it answers ENet's pings and notices a
     * server that went away, without waiting. */
    if (cl_poll(&s->net, 0, NULL) >= 0)
        return 0;
    ed_server_close(s);
    snprintf(s->status, sizeof s->status,
             "offline: %s closed the connection or stopped answering; working on files",
             s->address);
    return 1;
}

static int ed_server_ready(EdServer *s, Err *e)
{
    if (!s->online)
        return err_set(e, ERR_STATE, "offline: %s",
                       s->address[0] ? "not connected (Connect tries again)" : "no server given");
    return ERR_OK;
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

static int ed_server_list_all(EdServer *s, int which, Err *e)
{
    ProtoAttackListOk page;
    int64_t after = 0;
    do {
        int rc = cl_attack_list(&s->net, which, after, PROTO_LIST_MAX, &page, e);
        if (rc)
            return rc;
        for (int i = 0; i < page.count && s->list_count < ED_SERVER_LIST_MAX; i++)
            s->list[s->list_count++] = page.entry[i];
        after = (int64_t)page.next_after;
    } while (after > 0 && s->list_count < ED_SERVER_LIST_MAX);
    return ERR_OK;
}

int ed_server_refresh(EdServer *s, Err *e)
{
    int rc = ed_server_ready(s, e);
    if (rc)
        return rc;
    s->list_count = 0;
    s->mine_count = 0;
    rc = ed_server_list_all(s, PROTO_LIST_MINE, e);
    s->mine_count = s->list_count;
    if (!rc)
        rc = ed_server_list_all(s, PROTO_LIST_SHARED, e);
    return ed_server_done(s, rc, e);
}

int ed_server_save(EdServer *s, int64_t id, int shared, const Attack *a, int64_t *saved_id,
                   AttackStats *stats, Err *e)
{
    int rc = ed_server_ready(s, e);
    if (rc)
        return rc;
    rc = ed_server_done(s, cl_attack_save(&s->net, id, shared, a, saved_id, stats, e), e);
    if (!rc) {
        Err ignored;
        ed_server_refresh(s, &ignored);
    }
    return rc;
}

int ed_server_get(EdServer *s, int64_t id, ProtoAttackInfo *out, Err *e)
{
    int rc = ed_server_ready(s, e);
    return rc ? rc : ed_server_done(s, cl_attack_get(&s->net, id, out, e), e);
}

int ed_server_delete(EdServer *s, int64_t id, Err *e)
{
    int rc = ed_server_ready(s, e);
    if (rc)
        return rc;
    rc = ed_server_done(s, cl_attack_delete(&s->net, id, e), e);
    if (!rc) {
        Err ignored;
        ed_server_refresh(s, &ignored);
    }
    return rc;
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
