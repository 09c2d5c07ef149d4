/* err: formatting of error messages (see err.h). */
#include "base/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int err_set(Err *e, int code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
    }
    return code;
}

int err_prefix(Err *e, const char *fmt, ...)
{
    if (!e)
        return ERR_INVALID;
    char joined[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(joined, sizeof joined, fmt, ap);
    va_end(ap);
    size_t used = n < 0 ? 0 : ((size_t)n < sizeof joined ? (size_t)n : sizeof joined - 1);
    /* Append ": " and the old message, truncating at the buffer's end. */
    const char *tail[2] = {": ", e->msg};
    for (int k = 0; k < 2; k++) {
        size_t len = strlen(tail[k]);
        if (len > sizeof joined - 1 - used)
            len = sizeof joined - 1 - used;
        memcpy(joined + used, tail[k], len);
        used += len;
    }
    joined[used] = '\0';
    memcpy(e->msg, joined, used + 1);
    return e->code;
}

void err_clear(Err *e)
{
    if (e) {
        e->code = ERR_OK;
        e->msg[0] = '\0';
    }
}

const char *err_name(int code)
{
    switch (code) {
    case ERR_OK: return "ok";
    case ERR_INVALID: return "invalid";
    case ERR_RANGE: return "range";
    case ERR_IO: return "io";
    case ERR_NOMEM: return "nomem";
    case ERR_LIMIT: return "limit";
    case ERR_NOTFOUND: return "notfound";
    case ERR_DENIED: return "denied";
    case ERR_VERSION: return "version";
    case ERR_STATE: return "state";
    case ERR_INTERNAL: return "internal";
    case ERR_MISMATCH: return "mismatch";
    default: return "unknown";
    }
}
