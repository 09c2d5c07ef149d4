/* seal: the envelope, the counters and the replay window (see seal.h). */
#include "seal/seal.h"

#include <sodium.h>
#include <string.h>

_Static_assert(SEAL_KX_BYTES == crypto_kx_PUBLICKEYBYTES, "an X25519 public key");
_Static_assert(SEAL_KX_BYTES == crypto_kx_SECRETKEYBYTES, "an X25519 secret key");
_Static_assert(SEAL_KEY_BYTES == crypto_kx_SESSIONKEYBYTES, "a session key");
_Static_assert(SEAL_KEY_BYTES == crypto_aead_chacha20poly1305_ietf_KEYBYTES, "a cipher key");
_Static_assert(SEAL_KEY_BYTES == crypto_aead_aes256gcm_KEYBYTES, "a cipher key");
_Static_assert(SEAL_TAG_BYTES == crypto_aead_chacha20poly1305_ietf_ABYTES, "a Poly1305 tag");
_Static_assert(SEAL_TAG_BYTES == crypto_aead_aes256gcm_ABYTES, "a GCM tag");
_Static_assert(crypto_aead_chacha20poly1305_ietf_NPUBBYTES == 12, "a 96-bit nonce");
_Static_assert(crypto_aead_aes256gcm_NPUBBYTES == 12, "a 96-bit nonce");
_Static_assert(SEAL_WINDOW == 64, "the window is one uint64_t bitmap");

void seal_kx_new(SealKx *kx)
{
    crypto_kx_keypair(kx->public_key, kx->secret_key);
}

void seal_kx_wipe(SealKx *kx)
{
    sodium_memzero(kx, sizeof *kx);
}

void seal_wipe(Seal *s)
{
    sodium_memzero(s, sizeof *s);
}

unsigned seal_ciphers(void)
{
    return SEAL_CHACHA20_POLY1305 | (crypto_aead_aes256gcm_is_available() ? SEAL_AES256_GCM : 0u);
}

int seal_choose(unsigned server_ciphers, int wish)
{
    unsigned both = server_ciphers & seal_ciphers();
    if (wish == SEAL_NONE && (server_ciphers & SEAL_NONE))
        return SEAL_NONE;
    if ((wish == SEAL_CHACHA20_POLY1305 || wish == SEAL_AES256_GCM) && (both & (unsigned)wish))
        return wish;
    return both & SEAL_AES256_GCM ? SEAL_AES256_GCM : SEAL_CHACHA20_POLY1305;
}

const char *seal_cipher_name(int cipher)
{
    switch (cipher) {
    case SEAL_CHACHA20_POLY1305: return "ChaCha20-Poly1305";
    case SEAL_AES256_GCM: return "AES-256-GCM";
    case SEAL_NONE: return "none";
    default: return "unknown";
    }
}

int seal_start(Seal *s, int side, int cipher, const SealKx *mine,
               const uint8_t peer_public[SEAL_KX_BYTES], Err *e)
{
    seal_wipe(s);
    int runs = cipher == SEAL_NONE ||
               ((cipher == SEAL_CHACHA20_POLY1305 || cipher == SEAL_AES256_GCM) &&
                (seal_ciphers() & (unsigned)cipher));
    if (!runs)
        return err_set(e, ERR_INVALID, "cipher 0x%02x is not one this machine runs",
                       (unsigned)cipher);
    int rc = side == SEAL_SERVER
                 ? crypto_kx_server_session_keys(s->rx, s->tx, mine->public_key, mine->secret_key,
                                                 peer_public)
                 : crypto_kx_client_session_keys(s->rx, s->tx, mine->public_key, mine->secret_key,
                                                 peer_public);
    if (rc != 0) {
        seal_wipe(s);
        return err_set(e, ERR_INVALID,
                       "the peer's session key is not a usable X25519 public key");
    }
    if (cipher == SEAL_AES256_GCM) {
        crypto_aead_aes256gcm_beforenm(&s->rx_aes, s->rx);
        crypto_aead_aes256gcm_beforenm(&s->tx_aes, s->tx);
    }
    s->cipher = cipher;
    s->state = side == SEAL_SERVER ? SEAL_ON : SEAL_ARMED;
    return ERR_OK;
}

int seal_on(const Seal *s)
{
    return s->state == SEAL_ON;
}

static void seal_put_u64(uint8_t *p, uint64_t v)
{
    for (int i = 0; i < 8; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

static uint64_t seal_get_u64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

/* The nonce of a channel's counter: the channel (u32 LE), the counter (u64 LE). */
static void seal_nonce(uint8_t nonce[12], int channel, uint64_t counter)
{
    memset(nonce, 0, 12);
    nonce[0] = (uint8_t)channel;
    seal_put_u64(nonce + 4, counter);
}

size_t seal_wrap(Seal *s, int channel, const uint8_t *msg, size_t len, uint8_t *out, size_t cap)
{
    if (s->state != SEAL_ON || channel < 0 || channel >= SEAL_CHANNELS ||
        cap < SEAL_OVERHEAD || len > cap - SEAL_OVERHEAD || s->tx_next[channel] >= SEAL_COUNTER_MAX)
        return 0;
    uint64_t counter = s->tx_next[channel]++;
    out[0] = SEAL_TYPE;
    seal_put_u64(out + 1, counter);
    uint8_t nonce[12];
    seal_nonce(nonce, channel, counter);
    uint8_t *body = out + SEAL_HEADER_BYTES, *tag = body + len;
    if (s->cipher == SEAL_AES256_GCM) {
        crypto_aead_aes256gcm_encrypt_detached_afternm(body, tag, NULL, msg, len, out,
                                                       SEAL_HEADER_BYTES, NULL, nonce, &s->tx_aes);
    } else if (s->cipher == SEAL_CHACHA20_POLY1305) {
        crypto_aead_chacha20poly1305_ietf_encrypt_detached(body, tag, NULL, msg, len, out,
                                                           SEAL_HEADER_BYTES, NULL, nonce, s->tx);
    } else {
        memcpy(body, msg, len);
        memset(tag, 0, SEAL_TAG_BYTES);
    }
    return len + SEAL_OVERHEAD;
}

/* Whether the tick channel's window would take counter (SEAL_OK), before the
 * tag is looked at. */
static int seal_window_judge(const Seal *s, uint64_t counter)
{
    if (counter >= s->window_top)
        return SEAL_OK;
    uint64_t age = s->window_top - 1 - counter; /* 0: the newest taken */
    if (age >= SEAL_WINDOW)
        return SEAL_E_STALE;
    return (s->window >> age) & 1u ? SEAL_E_REPLAY : SEAL_OK;
}

static void seal_window_take(Seal *s, uint64_t counter)
{
    if (counter >= s->window_top) {
        uint64_t shift = counter + 1 - s->window_top;
        s->window = (shift >= SEAL_WINDOW ? 0 : s->window << shift) | 1u;
        s->window_top = counter + 1;
    } else {
        s->window |= (uint64_t)1 << (s->window_top - 1 - counter);
    }
}

int seal_open(Seal *s, int channel, uint8_t *data, size_t len, size_t *msg_len)
{
    int envelope = len > 0 && data[0] == SEAL_TYPE;
    if (!envelope) {
        if (s->state == SEAL_ON)
            return SEAL_E_CLEAR;
        *msg_len = len;
        return SEAL_OK;
    }
    if (s->state == SEAL_OFF)
        return SEAL_E_UNKEYED;
    if (channel < 0 || channel >= SEAL_CHANNELS)
        return SEAL_E_CHANNEL;
    if (len < SEAL_OVERHEAD)
        return SEAL_E_SHORT;
    uint64_t counter = seal_get_u64(data + 1);
    if (counter >= SEAL_COUNTER_MAX)
        return SEAL_E_FORGED; /* no sender gets there: not a message of the peer's */
    int verdict = SEAL_OK;
    if (channel == 0)
        verdict = counter == s->rx_next ? SEAL_OK
                  : counter < s->rx_next ? SEAL_E_REPLAY
                                         : SEAL_E_ORDER;
    else
        verdict = seal_window_judge(s, counter);
    if (verdict != SEAL_OK)
        return verdict;
    size_t n = len - SEAL_OVERHEAD;
    uint8_t nonce[12];
    seal_nonce(nonce, channel, counter);
    uint8_t *body = data + SEAL_HEADER_BYTES, *tag = body + n;
    static const uint8_t zero_tag[SEAL_TAG_BYTES];
    int rc = s->cipher == SEAL_AES256_GCM
                 ? crypto_aead_aes256gcm_decrypt_detached_afternm(
                       body, NULL, body, n, tag, data, SEAL_HEADER_BYTES, nonce, &s->rx_aes)
             : s->cipher == SEAL_CHACHA20_POLY1305
                 ? crypto_aead_chacha20poly1305_ietf_decrypt_detached(
                       body, NULL, body, n, tag, data, SEAL_HEADER_BYTES, nonce, s->rx)
                 : memcmp(tag, zero_tag, SEAL_TAG_BYTES);
    if (rc != 0)
        return SEAL_E_FORGED;
    if (channel == 0)
        s->rx_next++;
    else
        seal_window_take(s, counter);
    s->state = SEAL_ON; /* an armed client: the server has its keys */
    memmove(data, body, n);
    *msg_len = n;
    return SEAL_OK;
}

const char *seal_verdict_text(int verdict)
{
    switch (verdict) {
    case SEAL_OK: return "opened";
    case SEAL_E_CLEAR: return "a clear message on a sealed session";
    case SEAL_E_UNKEYED: return "sealed before the session has keys";
    case SEAL_E_SHORT: return "too short to be sealed";
    case SEAL_E_CHANNEL: return "on a channel that is not sealed";
    case SEAL_E_REPLAY: return "its counter was taken already (a replay)";
    case SEAL_E_ORDER: return "not the next counter of the reliable channel";
    case SEAL_E_STALE: return "behind the tick channel's window";
    case SEAL_E_FORGED: return "it does not open (another key, or altered)";
    default: return "an unknown verdict";
    }
}
