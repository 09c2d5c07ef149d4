/* seal: sealed sessions, the authenticated encryption of every message
 * after the login (docs/protocol.md, "Sealed sessions"), for fightd and its
 * clients.
 *
 * Why a library of its own: both sides must agree on the envelope bit for
 * bit, as they do on the codec, so one file is compiled once and linked by
 * fight_server and fight_client, the way common/ is. It cannot live in
 * common/, which keeps to libc, libm and cJSON (DESIGN.md): it needs
 * libsodium. It knows nothing of ENet (bytes in, bytes out), so the unit
 * tests drive it directly and the transport stays the callers' business.
 *
 * Keys: each side makes an X25519 key pair for the connection (seal_kx_new):
 * the server's public key travels in hello_ok, the client's in register or
 * login, and the login's Ed25519 signature covers both (proto_auth_message),
 * so a man in the middle who puts his own in place of either is refused.
 * crypto_kx derives one key per direction from them (seal_start).
 *
 * The envelope: SEAL_TYPE (u8), the counter (u64 little-endian), the message
 * encrypted, a 16-byte tag: SEAL_OVERHEAD bytes more than the message. The
 * cipher is an AEAD of libsodium's: AES-256-GCM when both ends have the
 * instructions for it (AES-NI and PCLMUL: it costs a third of the other
 * here, see docs/protocol.md), else ChaCha20-Poly1305 (IETF), which every
 * end runs. The server says in hello_ok which it runs (seal_ciphers), the
 * client picks (seal_choose) and says so in the login, and the signature
 * covers both, so nobody on the way can make them settle for less. The
 * 96-bit nonce is the channel (u32 little-endian) then the counter (u64
 * little-endian), so no nonce comes twice under a key: each direction has
 * its own key, each channel its own counter from 0. The additional data is
 * the envelope's first SEAL_HEADER_BYTES.
 *
 * SEAL_NONE, the same envelope and counters without the cipher (the message
 * in clear, a zero tag), exists for one thing: fight-bench's measure of what
 * the ciphers cost, beside it in the same run. Only fightd-bench (a build of
 * fightd for fight-bench, never installed) offers it, and a client takes it
 * only when told to, so no real session ever runs it.
 *
 * What is accepted (seal_open): on the reliable channel (0) exactly the next
 * counter, so no message is replayed, reordered or left out unnoticed; on the
 * tick channel (1) a counter newer than every one taken, or one of the
 * SEAL_WINDOW - 1 below the newest that was not taken yet (a sliding bitmap,
 * as IPsec and DTLS keep), so a datagram lost or overtaken costs nothing and
 * none is taken twice. The counter is judged before the tag (a replay costs
 * no decryption), and the counters move only after the tag has verified, so
 * a forgery moves nothing.
 *
 * States: SEAL_OFF until the keys exist, everything clear. The server goes
 * straight to SEAL_ON with its keys (its first sealed message is the login's
 * answer). The client is SEAL_ARMED from sending the login: it still takes a
 * clear answer (a refused login), and the first envelope that opens turns it
 * SEAL_ON. In SEAL_ON everything is sealed both ways and a clear message is
 * refused.
 *
 * Memory: a Seal is a plain value the caller owns; seal_wipe clears its keys
 * (sodium_memzero) and is called when the connection ends, seal_kx_wipe the
 * key pair's. The caller has called sodium_init. Nothing here allocates.
 */
#ifndef FIGHT_SEAL_H
#define FIGHT_SEAL_H

#include "base/err.h"

#include <sodium.h>
#include <stddef.h>
#include <stdint.h>

#define SEAL_TYPE 43 /* the envelope's first byte: a type the codec never decodes (PROTO_SEALED) */
#define SEAL_HEADER_BYTES 9 /* type u8 + counter u64 */
#define SEAL_TAG_BYTES 16
#define SEAL_OVERHEAD (SEAL_HEADER_BYTES + SEAL_TAG_BYTES)
#define SEAL_KX_BYTES 32    /* an X25519 public (or secret) key: crypto_kx */
#define SEAL_KEY_BYTES 32   /* a direction's key (either cipher takes 32 bytes) */
#define SEAL_CHANNELS 2     /* 0 reliable, 1 tick: PROTO_CHANNEL_RELIABLE, PROTO_CHANNEL_TICK */
#define SEAL_WINDOW 64      /* tick-channel counters judged, the newest included */
#define SEAL_COUNTER_MAX ((uint64_t)1 << 62) /* no channel of a session seals this many */

typedef enum SealSide { SEAL_CLIENT = 0, SEAL_SERVER = 1 } SealSide;

/* The ciphers, as bits of a set (hello_ok's ciphers) and as one choice (the
 * login's cipher). */
typedef enum SealCipher {
    SEAL_CHACHA20_POLY1305 = 0x01, /* every end runs it */
    SEAL_AES256_GCM = 0x02,        /* where crypto_aead_aes256gcm_is_available() */
    SEAL_NONE = 0x80               /* fight-bench's peer only: see above */
} SealCipher;
#define SEAL_CIPHERS_KNOWN (SEAL_CHACHA20_POLY1305 | SEAL_AES256_GCM | SEAL_NONE)

typedef enum SealState { SEAL_OFF = 0, SEAL_ARMED = 1, SEAL_ON = 2 } SealState;

/* seal_open's verdict on one message: SEAL_OK, or why it is dropped. */
typedef enum SealVerdict {
    SEAL_OK = 0,
    SEAL_E_CLEAR = 1,   /* a clear message on a sealed session */
    SEAL_E_UNKEYED = 2, /* an envelope before the session has keys */
    SEAL_E_SHORT = 3,   /* shorter than an envelope */
    SEAL_E_CHANNEL = 4, /* a channel the session does not seal */
    SEAL_E_REPLAY = 5,  /* its counter was taken already */
    SEAL_E_ORDER = 6,   /* reliable channel: not the next counter */
    SEAL_E_STALE = 7,   /* tick channel: behind the window */
    SEAL_E_FORGED = 8   /* the tag does not verify: another key, or altered */
} SealVerdict;
#define SEAL_VERDICTS 9

typedef struct SealKx {
    uint8_t public_key[SEAL_KX_BYTES];
    uint8_t secret_key[SEAL_KX_BYTES];
} SealKx;

typedef struct Seal {
    int state;                       /* SealState */
    int cipher;                      /* SealCipher */
    uint8_t rx[SEAL_KEY_BYTES];      /* opens what the peer seals */
    uint8_t tx[SEAL_KEY_BYTES];      /* seals what this side sends */
    crypto_aead_aes256gcm_state rx_aes, tx_aes; /* AES-256-GCM: the keys expanded once */
    uint64_t tx_next[SEAL_CHANNELS]; /* the counter of the next message sealed, per channel */
    uint64_t rx_next;                /* reliable channel: the counter expected next */
    uint64_t window_top;             /* tick channel: one past the newest counter taken (0: none) */
    uint64_t window;                 /* bit i: counter window_top - 1 - i was taken */
} Seal;

/* A fresh key pair for one connection. */
void seal_kx_new(SealKx *kx);
void seal_kx_wipe(SealKx *kx);

/* The ciphers this machine runs: ChaCha20-Poly1305, and AES-256-GCM when
 * the CPU has its instructions (sodium_init must have run). */
unsigned seal_ciphers(void);
/* The client's pick from the server's set (hello_ok's ciphers): wish when it
 * is one the server offers and this machine runs, else AES-256-GCM when both
 * run it, else ChaCha20-Poly1305. wish 0: no wish. SEAL_NONE only as a wish. */
int seal_choose(unsigned server_ciphers, int wish);
/* "ChaCha20-Poly1305", "AES-256-GCM", "none", or "unknown". */
const char *seal_cipher_name(int cipher);

/* Derives the session's keys from this side's pair and the peer's public key
 * (side: which end this is) for cipher and starts it: SEAL_ON for the
 * server, SEAL_ARMED for the client, every counter at 0. ERR_INVALID when
 * peer_public is not a usable X25519 key (a low-order point: the shared
 * secret would be known), or cipher is not one cipher this machine runs
 * (SEAL_NONE is taken: whether to offer it is the caller's business). */
int seal_start(Seal *s, int side, int cipher, const SealKx *mine,
               const uint8_t peer_public[SEAL_KX_BYTES], Err *e);
/* Forgets the keys (sodium_memzero) and the counters: SEAL_OFF. */
void seal_wipe(Seal *s);

/* Whether what this side sends must be sealed now (SEAL_ON). */
int seal_on(const Seal *s);

/* Seals msg[0..len) for channel into out[0..cap), out not overlapping msg;
 * returns the envelope's size (len + SEAL_OVERHEAD), or 0 when the session is
 * not on, the channel unknown, cap too small or the channel's counters spent. */
size_t seal_wrap(Seal *s, int channel, const uint8_t *msg, size_t len, uint8_t *out, size_t cap);

/* Judges what arrived on channel, data[0..len): SEAL_OK when it is to be
 * read, with the message in data[0..*msg_len) (an envelope opened in place;
 * a clear message, while the session takes those, as it came), else the
 * verdict (data's contents are then unspecified, and nothing else changed). */
int seal_open(Seal *s, int channel, uint8_t *data, size_t len, size_t *msg_len);

/* "a counter taken already", ... for a log line. */
const char *seal_verdict_text(int verdict);

#endif
