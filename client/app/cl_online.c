/* cl_online: the connection and the match lists of the commands that play
 * on a server (see cl_online.h). */
#include "app/cl_online.h"

#include "base/mem.h"
#include "base/text.h"

#include <stdlib.h>
#include <string.h>

const char *cl_online_name(const char *name)
{
    if (name && name[0])
        return name;
    const char *v = getenv("FIGHT_NAME");
    if (v && v[0])
        return v;
    v = getenv("USER");
    return v && v[0] ? v : "player";
}

ClNet *cl_online_connect(const char *server, const char *name, Err *e)
{
    ClNet *c = mem_calloc(1, sizeof *c);
    if (!c) {
        err_set(e, ERR_NOMEM, "out of memory for the connection");
        return NULL;
    }
    int rc = cl_connect(c, server, "fight", 0, e);
    if (!rc && (rc = cl_account(c, cl_online_name(name), NULL, e)))
        err_prefix(e, "logging in to %s as %s", server, cl_online_name(name));
    if (rc) {
        cl_close(c);
        mem_free(c);
        return NULL;
    }
    return c;
}

void cl_online_free(ClNet *c)
{
    if (!c)
        return;
    cl_close(c);
    mem_free(c);
}

/* A row: the server's names escaped (text_escape), so none makes a row of
 * its own or reaches the terminal as a control. */
static int cl_online_print(const ProtoMatchInfo *m, void *out)
{
    char when[32], what[200], a[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)],
        b[TEXT_ESCAPED_MAX(PROTO_MAX_FIGHTER)], shown[TEXT_ESCAPED_MAX(sizeof what)];
    cl_match_info_when(m, when, sizeof when);
    cl_match_info_result(m, what, sizeof what);
    fprintf(out, "%8llu  %-20s vs %-20s  %-40s %6.1f s  %s\n", (unsigned long long)m->match_id,
            text_escaped(m->name[0], a, sizeof a), text_escaped(m->name[1], b, sizeof b),
            text_escaped(what, shown, sizeof shown), (double)m->ticks / RULES_TICK_HZ, when);
    return 0;
}

long cl_online_list(ClNet *c, int which, FILE *out, Err *e)
{
    return cl_match_list_each(c, which, 0, cl_online_print, out, e);
}

int cl_online_newest_live(ClNet *c, int64_t *id, Err *e)
{
    *id = 0;
    ProtoMatchListOk *page = mem_alloc(sizeof *page); /* a page of 32: not for a stack */
    if (!page)
        return err_set(e, ERR_NOMEM, "out of memory for a page of matches");
    int rc = cl_match_list(c, PROTO_MATCHES_LIVE, 0, 1, page, e);
    if (!rc && page->count > 0)
        *id = (int64_t)page->entry[0].match_id;
    mem_free(page);
    return rc;
}
