/* err: status codes and the message buffer every fallible call fills.
 *
 * A fallible function returns ERR_OK (0) or one of the negative codes below and,
 * when given an Err, writes one line a person can act on: where (file:line, key
 * path, peer) and what was wrong. Err may be NULL when the caller only wants the
 * code. Nothing here allocates.
 */
#ifndef FIGHT_ERR_H
#define FIGHT_ERR_H

#include <stddef.h>

enum {
    ERR_OK = 0,
    ERR_INVALID = -1,  /* malformed input: syntax, type, unknown key */
    ERR_RANGE = -2,    /* a well-formed value outside its limits */
    ERR_IO = -3,       /* a file or socket could not be read or written */
    ERR_NOMEM = -4,    /* allocation failed */
    ERR_LIMIT = -5,    /* a fixed maximum would be exceeded */
    ERR_NOTFOUND = -6, /* a named thing does not exist */
    ERR_DENIED = -7,   /* not allowed for this caller */
    ERR_VERSION = -8,  /* a format or protocol version we do not speak */
    ERR_STATE = -9,    /* the call does not fit the current state */
    ERR_INTERNAL = -10 /* a bug or an unexpected failure of a library */
};

/* Recorded results that a check does not reproduce: a replay that diverges. */
enum { ERR_MISMATCH = -11 };

#define ERR_MSG_MAX 512

typedef struct Err {
    int code;
    char msg[ERR_MSG_MAX];
} Err;

/* Records code and a printf-style message in e (if not NULL); returns code so
 * that `return err_set(e, ERR_RANGE, "...")` reads naturally. */
int err_set(Err *e, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Prepends "prefix: " to the message already in e, keeping its code. */
int err_prefix(Err *e, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

void err_clear(Err *e);

/* A short stable name for a code ("invalid", "range", ...). */
const char *err_name(int code);

#endif
