/* file: whole-file reads and writes (see file.h). */
#define _POSIX_C_SOURCE 200809L /* fsync, getpid */
#include "base/file.h"

#include "base/mem.h"
#include "base/path.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define FILE_FIRST_CAPACITY ((size_t)1 << 16)

int file_read(const char *path, size_t max_bytes, char **text, size_t *len, Err *e)
{
    *text = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return err_set(e, ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    int rc = file_read_stream(f, path, max_bytes, text, len, e);
    fclose(f);
    return rc;
}

int file_read_stream(FILE *f, const char *path, size_t max_bytes, char **text, size_t *len, Err *e)
{
    *text = NULL;
    *len = 0;
    /* One byte past the limit is room enough to learn that a file is over it. */
    size_t cap = max_bytes + 1 < FILE_FIRST_CAPACITY ? max_bytes + 1 : FILE_FIRST_CAPACITY;
    size_t used = 0;
    char *buf = mem_alloc(cap + 1);
    int rc = buf ? ERR_OK : err_set(e, ERR_NOMEM, "%s: out of memory", path);
    while (rc == ERR_OK) {
        if (used == cap) {
            if (used > max_bytes) {
                rc = err_set(e, ERR_LIMIT, "%s: larger than the limit of %zu bytes", path,
                             max_bytes);
                break;
            }
            size_t grown = cap * 2 < max_bytes + 1 ? cap * 2 : max_bytes + 1;
            char *more = mem_realloc(buf, grown + 1);
            if (!more) {
                rc = err_set(e, ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = more;
            cap = grown;
        }
        size_t n = fread(buf + used, 1, cap - used, f);
        used += n;
        if (n == 0) {
            if (ferror(f))
                rc = err_set(e, ERR_IO, "%s: cannot read: %s", path, strerror(errno));
            break;
        }
    }
    if (rc) {
        mem_free(buf);
        return rc;
    }
    buf[used] = '\0';
    *text = buf;
    *len = used;
    return ERR_OK;
}

int file_write_atomic(const char *path, const void *bytes, size_t len, Err *e)
{
    char tmp[PATH_MAX_LEN + 32];
    if (snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid()) >= (int)sizeof tmp)
        return err_set(e, ERR_LIMIT, "%s: the path is too long", path);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return err_set(e, ERR_IO, "cannot write %s: %s", path, strerror(errno));
    int ok = fwrite(bytes, 1, len, f) == len;
    ok = fflush(f) == 0 && ok;
    ok = fsync(fileno(f)) == 0 && ok;
    int err = errno;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(tmp, path) != 0) {
        err = err ? err : errno;
        remove(tmp);
        return err_set(e, ERR_IO, "cannot write %s: %s", path, strerror(err ? err : EIO));
    }
    return ERR_OK;
}
