/* cl_cred: the player keys a client keeps, one Ed25519 key pair per name.
 *
 * A player is a name and a key pair: the server keeps the public key, this
 * machine the whole pair, and logging in signs the connection's challenge.
 * One key serves its name on every server and under every address, so
 * "localhost" and "127.0.0.1", another port or a restarted server all work;
 * registering the name on another server sends the same public key. Losing the
 * file loses the account (nothing on a server can restore it), so a key is
 * written, synced and linked into place before its registration is sent, and
 * a file is never replaced: two fight-bot processes making the key of one name
 * at once end up with the same one.
 *
 * Files live in $XDG_CONFIG_HOME/fight/keys/ (or ~/.config/fight/keys/), the
 * folders made 0700 and each file 0600; a file that others can read is
 * refused. The file's name is the player's name with every byte outside
 * A-Z a-z 0-9 . - written as %XX, then ".key":
 *
 *   fight-key/1
 *   name Alice
 *   public <64 hex digits: the public key>
 *   seed <64 hex digits: the secret seed the pair is made from>
 *
 * ClKey holds the secret: cl_cred_wipe clears it.
 */
#ifndef FIGHT_CL_CRED_H
#define FIGHT_CL_CRED_H

#include "base/err.h"
#include "net/proto.h"

#include <stddef.h>
#include <stdint.h>

#define CL_CRED_FORMAT "fight-key/1"
#define CL_CRED_PATH_MAX 1024
#define CL_CRED_SECRET_BYTES 64 /* libsodium's crypto_sign secret key: seed and public key */

typedef struct ClKey {
    char name[PROTO_MAX_NAME + 1];
    uint8_t public_key[PROTO_KEY_BYTES];
    uint8_t secret[CL_CRED_SECRET_BYTES];
} ClKey;

/* The key file of name, and its folder (create: make the folders). */
int cl_cred_path(const char *name, int create, char *path, size_t size, Err *e);
int cl_cred_dir(int create, char *dir, size_t size, Err *e);

/* Loads name's key. ERR_NOTFOUND when this machine has none; ERR_DENIED when
 * the file's mode lets others read it; ERR_INVALID when it is not a key file
 * for name (or its two halves do not belong together). path receives the
 * file's name either way. */
int cl_cred_load(const char *name, ClKey *key, char *path, size_t size, Err *e);

/* Loads name's key, or makes one when there is none (*made = 1) and puts it
 * in place durably before returning. Never replaces an existing file. */
int cl_cred_create(const char *name, ClKey *key, char *path, size_t size, int *made, Err *e);

/* A new random key for name in memory only (tests, benchmarks); 0, or
 * ERR_LIMIT when name is too long, ERR_INTERNAL when libsodium cannot start
 * (the code alone: no message). */
int cl_cred_new(const char *name, ClKey *key);

/* Removes a key file made moments ago for a registration the server refused
 * (the name is someone else's): keeping it would claim a name this machine
 * does not own. */
void cl_cred_remove(const char *path);

/* The signature of msg[0..len) by key. */
void cl_cred_sign(const ClKey *key, const uint8_t *msg, size_t len,
                  uint8_t signature[PROTO_SIG_BYTES]);

void cl_cred_wipe(ClKey *key);

#endif
