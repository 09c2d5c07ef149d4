/* cl_file: atomic file writes (see cl_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "cl_file.h"

#include "path.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int cl_write_atomic(const char *path, const void *bytes, size_t len, Err *e)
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
