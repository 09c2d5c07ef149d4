/* cl_cred: token files (see cl_cred.h). */
#define _POSIX_C_SOURCE 200809L
#include "cl_cred.h"

#include "path.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Appends s to out with every byte outside [A-Za-z0-9.-] as %XX. */
static int cl_cred_escape(char *out, size_t size, size_t *used, const char *s)
{
    static const char hex[] = "0123456789ABCDEF";
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        int plain = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                    (*p >= '0' && *p <= '9') || *p == '.' || *p == '-';
        size_t need = plain ? 1 : 3;
        if (*used + need >= size)
            return -1;
        if (plain) {
            out[(*used)++] = (char)*p;
        } else {
            out[(*used)++] = '%';
            out[(*used)++] = hex[*p >> 4];
            out[(*used)++] = hex[*p & 15];
        }
    }
    out[*used] = '\0';
    return 0;
}

int cl_cred_path(const char *server, const char *name, int create, char *path, size_t size, Err *e)
{
    char dir[PATH_MAX_LEN];
    int rc = path_user_dir(PATH_CONFIG, "fight/tokens", create, dir, sizeof dir, e);
    if (rc)
        return rc;
    int n = snprintf(path, size, "%s/", dir);
    size_t used = n > 0 ? (size_t)n : 0;
    if (n < 0 || used >= size || cl_cred_escape(path, size, &used, name) ||
        cl_cred_escape(path, size, &used, "@") || cl_cred_escape(path, size, &used, server) ||
        used + 7 >= size)
        return err_set(e, ERR_LIMIT, "the token file's path for \"%s\" is too long", name);
    memcpy(path + used, ".token", 7);
    return ERR_OK;
}

static int cl_hex_value(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

int cl_cred_load(const char *server, const char *name, uint8_t token[PROTO_TOKEN_BYTES], char *path,
                 size_t size, Err *e)
{
    int rc = cl_cred_path(server, name, 0, path, size, e);
    if (rc)
        return rc;
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return err_set(e, errno == ENOENT ? ERR_NOTFOUND : ERR_IO, "%s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || (st.st_mode & 077)) {
        close(fd);
        return err_set(e, ERR_DENIED,
                       "%s: others may read this token file (mode %03o): "
                       "chmod 600 it",
                       path, (unsigned)(st.st_mode & 0777));
    }
    char text[1024];
    ssize_t n = read(fd, text, sizeof text - 1);
    close(fd);
    if (n < 0)
        return err_set(e, ERR_IO, "%s: %s", path, strerror(errno));
    text[n] = '\0';
    /* Exactly the five lines save writes, in order. */
    char want[512];
    snprintf(want, sizeof want, "%s\nserver %s\nname %s\nplayer ", CL_CRED_FORMAT, server, name);
    size_t wl = strlen(want);
    if (strncmp(text, want, wl) != 0)
        return err_set(e, ERR_INVALID, "%s: not a %s file for \"%s\" on %s", path, CL_CRED_FORMAT,
                       name, server);
    const char *p = text + wl;
    while (*p >= '0' && *p <= '9')
        p++;
    if (strncmp(p, "\ntoken ", 7) != 0)
        return err_set(e, ERR_INVALID, "%s: the token line is missing", path);
    p += 7;
    for (int i = 0; i < PROTO_TOKEN_BYTES; i++) {
        int hi = cl_hex_value(p[2 * i]), lo = hi < 0 ? -1 : cl_hex_value(p[2 * i + 1]);
        if (hi < 0 || lo < 0)
            return err_set(e, ERR_INVALID, "%s: the token is not %d hex digits", path,
                           2 * PROTO_TOKEN_BYTES);
        token[i] = (uint8_t)(hi << 4 | lo);
    }
    return ERR_OK;
}

int cl_cred_save(const char *server, const char *name, const uint8_t token[PROTO_TOKEN_BYTES],
                 int64_t player, char *path, size_t size, Err *e)
{
    int rc = cl_cred_path(server, name, 1, path, size, e);
    if (rc)
        return rc;
    char tmp[CL_CRED_PATH_MAX + 16];
    snprintf(tmp, sizeof tmp, "%s.XXXXXX", path);
    int fd = mkstemp(tmp); /* mode 0600 */
    if (fd < 0)
        return err_set(e, ERR_IO, "%s: cannot create a temporary file: %s", path, strerror(errno));
    char text[512];
    int len = snprintf(text, sizeof text, "%s\nserver %s\nname %s\nplayer %lld\ntoken ",
                       CL_CRED_FORMAT, server, name, (long long)player);
    static const char hex[] = "0123456789abcdef";
    for (int i = 0; i < PROTO_TOKEN_BYTES && len > 0 && (size_t)len + 3 < sizeof text; i++) {
        text[len++] = hex[token[i] >> 4];
        text[len++] = hex[token[i] & 15];
    }
    text[len++] = '\n';
    ssize_t wrote = write(fd, text, (size_t)len);
    int ok = wrote == len && fchmod(fd, 0600) == 0 && fsync(fd) == 0;
    int saved = errno;
    if (close(fd) != 0)
        ok = 0;
    if (ok && rename(tmp, path) != 0) {
        saved = errno;
        ok = 0;
    }
    if (!ok) {
        unlink(tmp);
        return err_set(e, ERR_IO, "%s: cannot write the token: %s", path, strerror(saved));
    }
    return ERR_OK;
}
