/* cl_cred: key files (see cl_cred.h). */
#define _POSIX_C_SOURCE 200809L
#include "net/cl_cred.h"

#include "base/path.h"

#include <errno.h>
#include <fcntl.h>
#include <sodium.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

_Static_assert(PROTO_KEY_BYTES == crypto_sign_PUBLICKEYBYTES, "an Ed25519 public key");
_Static_assert(PROTO_SIG_BYTES == crypto_sign_BYTES, "an Ed25519 signature");
_Static_assert(CL_CRED_SECRET_BYTES == crypto_sign_SECRETKEYBYTES, "an Ed25519 secret key");

#define CL_CRED_SEED_BYTES crypto_sign_SEEDBYTES

/* Appends s to out with every byte outside [A-Za-z0-9.-] as %XX. */
static int cl_cred_escape(char *out, size_t size, size_t *used, const char *s)
{
    static const char hex[] = "0123456789ABCDEF";
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        int plain = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                    (*p >= '0' && *p <= '9') || *p == '.' || *p == '-';
        size_t need = plain ? 1 : 3;
        if (*used + need >= size)
            return ERR_LIMIT;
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

int cl_cred_dir(int create, char *dir, size_t size, Err *e)
{
    return path_user_dir(PATH_CONFIG, "fight/keys", create, dir, size, e);
}

int cl_cred_path(const char *name, int create, char *path, size_t size, Err *e)
{
    char dir[PATH_MAX_LEN];
    int rc = cl_cred_dir(create, dir, sizeof dir, e);
    if (rc)
        return rc;
    int n = snprintf(path, size, "%s/", dir);
    size_t used = n > 0 ? (size_t)n : 0;
    if (n < 0 || used >= size || cl_cred_escape(path, size, &used, name) || used + 5 >= size)
        return err_set(e, ERR_LIMIT, "the key file's path for \"%s\" is too long", name);
    memcpy(path + used, ".key", 5);
    return ERR_OK;
}

static int cl_hex_value(int c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    return -1; /* the file is written in lower case only */
}

/* n bytes from 2n hex digits at *p, which must then be at a newline. */
static int cl_hex_bytes(const char **p, uint8_t *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        int hi = cl_hex_value((*p)[2 * i]), lo = hi < 0 ? -1 : cl_hex_value((*p)[2 * i + 1]);
        if (hi < 0 || lo < 0)
            return ERR_INVALID;
        out[i] = (uint8_t)(hi << 4 | lo);
    }
    *p += 2 * n;
    return **p == '\n' ? ERR_OK : ERR_INVALID;
}

static void cl_hex_put(char *out, const uint8_t *b, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    for (size_t i = 0; i < n; i++) {
        out[2 * i] = hex[b[i] >> 4];
        out[2 * i + 1] = hex[b[i] & 15];
    }
}

/* The file's text for key (made from seed) into text; its length. */
static size_t cl_cred_text(const ClKey *key, const uint8_t seed[CL_CRED_SEED_BYTES], char *text,
                           size_t size)
{
    int n = snprintf(text, size, "%s\nname %s\npublic ", CL_CRED_FORMAT, key->name);
    size_t used = n > 0 ? (size_t)n : 0;
    if (used + 2 * PROTO_KEY_BYTES + 7 + 2 * CL_CRED_SEED_BYTES + 2 > size)
        return 0;
    cl_hex_put(text + used, key->public_key, PROTO_KEY_BYTES);
    used += 2 * PROTO_KEY_BYTES;
    memcpy(text + used, "\nseed ", 6);
    used += 6;
    cl_hex_put(text + used, seed, CL_CRED_SEED_BYTES);
    used += 2 * CL_CRED_SEED_BYTES;
    text[used++] = '\n';
    return used;
}

int cl_cred_load(const char *name, ClKey *key, char *path, size_t size, Err *e)
{
    memset(key, 0, sizeof *key);
    int rc = cl_cred_path(name, 0, path, size, e);
    if (rc)
        return rc;
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return err_set(e, errno == ENOENT ? ERR_NOTFOUND : ERR_IO, "%s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || (st.st_mode & 077)) {
        close(fd);
        return err_set(e, ERR_DENIED,
                       "%s: others may read this key file (mode %03o), or it is not a file: "
                       "chmod 600 it",
                       path, (unsigned)(st.st_mode & 0777));
    }
    char text[512];
    ssize_t n = read(fd, text, sizeof text - 1);
    close(fd);
    if (n < 0)
        return err_set(e, ERR_IO, "%s: %s", path, strerror(errno));
    text[n] = '\0';
    /* Exactly the four lines cl_cred_create writes, in order. */
    char want[128];
    snprintf(want, sizeof want, "%s\nname %s\npublic ", CL_CRED_FORMAT, name);
    size_t wl = strlen(want);
    uint8_t seed[CL_CRED_SEED_BYTES], public_key[PROTO_KEY_BYTES];
    const char *p = text + wl, *seed_at = NULL;
    if (strncmp(text, want, wl) != 0)
        rc = err_set(e, ERR_INVALID, "%s: not a %s file for \"%s\"", path, CL_CRED_FORMAT, name);
    else if (cl_hex_bytes(&p, public_key, sizeof public_key) || strncmp(p, "\nseed ", 6) != 0)
        rc = err_set(e, ERR_INVALID, "%s: the public line is not %d hex digits", path,
                     2 * PROTO_KEY_BYTES);
    else
        seed_at = p + 6;
    if (seed_at && (cl_hex_bytes(&seed_at, seed, sizeof seed) || seed_at[1] != '\0'))
        rc = err_set(e, ERR_INVALID, "%s: the seed line is not %d hex digits", path,
                     2 * CL_CRED_SEED_BYTES);
    if (!rc) {
        snprintf(key->name, sizeof key->name, "%s", name);
        crypto_sign_seed_keypair(key->public_key, key->secret, seed);
        if (memcmp(key->public_key, public_key, sizeof public_key) != 0)
            rc = err_set(e, ERR_INVALID,
                         "%s: the public key is not the seed's: the file is damaged", path);
    }
    sodium_memzero(seed, sizeof seed);
    sodium_memzero(text, sizeof text);
    if (rc)
        cl_cred_wipe(key);
    return rc;
}

/* Makes the folder's new entries durable, as a rename or link needs. */
static void cl_cred_sync_dir(const char *path)
{
    char dir[CL_CRED_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (!slash)
        return;
    *slash = '\0';
    int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* A random seed and name's key pair made from it. */
static int cl_cred_seed_key(const char *name, uint8_t seed[CL_CRED_SEED_BYTES], ClKey *key)
{
    if (sodium_init() < 0)
        return ERR_INTERNAL;
    randombytes_buf(seed, CL_CRED_SEED_BYTES);
    snprintf(key->name, sizeof key->name, "%s", name);
    crypto_sign_seed_keypair(key->public_key, key->secret, seed);
    return ERR_OK;
}

int cl_cred_new(const char *name, ClKey *key)
{
    memset(key, 0, sizeof *key);
    uint8_t seed[CL_CRED_SEED_BYTES];
    int rc = strlen(name) > PROTO_MAX_NAME ? ERR_LIMIT : cl_cred_seed_key(name, seed, key);
    sodium_memzero(seed, sizeof seed);
    return rc;
}

int cl_cred_create(const char *name, ClKey *key, char *path, size_t size, int *made, Err *e)
{
    *made = 0;
    int rc = cl_cred_load(name, key, path, size, e);
    if (rc != ERR_NOTFOUND)
        return rc;
    if (strlen(name) > PROTO_MAX_NAME)
        return err_set(e, ERR_LIMIT, "player name \"%s\" is longer than %d bytes", name,
                       PROTO_MAX_NAME);
    if ((rc = cl_cred_path(name, 1, path, size, e)))
        return rc;
    uint8_t seed[CL_CRED_SEED_BYTES];
    if (cl_cred_seed_key(name, seed, key))
        return err_set(e, ERR_INTERNAL, "libsodium failed to initialise");
    char text[512];
    size_t len = cl_cred_text(key, seed, text, sizeof text);
    sodium_memzero(seed, sizeof seed);
    char tmp[CL_CRED_PATH_MAX + 16];
    snprintf(tmp, sizeof tmp, "%s.XXXXXX", path);
    int fd = mkstemp(tmp); /* mode 0600 */
    if (fd < 0) {
        sodium_memzero(text, sizeof text);
        cl_cred_wipe(key);
        return err_set(e, ERR_IO, "%s: cannot create a temporary file: %s", path, strerror(errno));
    }
    ssize_t wrote = len ? write(fd, text, len) : -1;
    sodium_memzero(text, sizeof text);
    int ok = wrote == (ssize_t)len && fchmod(fd, 0600) == 0 && fsync(fd) == 0;
    int saved = errno;
    if (close(fd) != 0)
        ok = 0;
    /* link, unlike rename, never replaces: of two processes making this key
     * at once, the second finds the first one's file and uses it. */
    int linked = ok && link(tmp, path) == 0;
    if (ok && !linked)
        saved = errno;
    unlink(tmp);
    if (linked) {
        cl_cred_sync_dir(path);
        *made = 1;
        return ERR_OK;
    }
    cl_cred_wipe(key);
    if (ok && saved == EEXIST)
        return cl_cred_load(name, key, path, size, e);
    return err_set(e, ERR_IO, "%s: cannot write the key: %s", path, strerror(saved));
}

void cl_cred_remove(const char *path)
{
    if (unlink(path) == 0)
        cl_cred_sync_dir(path);
}

void cl_cred_sign(const ClKey *key, const uint8_t *msg, size_t len,
                  uint8_t signature[PROTO_SIG_BYTES])
{
    crypto_sign_detached(signature, NULL, msg, len, key->secret);
}

void cl_cred_wipe(ClKey *key)
{
    sodium_memzero(key, sizeof *key);
}
