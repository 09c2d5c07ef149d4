/* seal: the envelope, the counters and the replay window (see seal.h). */
#include "seal.h"

#include <sodium.h>
#include <string.h>

_Static_assert(SEAL_KX_BYTES == crypto_kx_PUBLICKEYBYTES, "an X25519 public key");
_Static_assert(SEAL_KX_BYTES == crypto_kx_SECRETKEYBYTES, "an X25519 secret key");
_Static_assert(SEAL_KEY_BYTES == crypto_kx_SESSIONKEYBYTES, "a session key");
_Static_assert(SEAL_KEY_BYTES == crypto_aead_chacha20poly1305_ietf_KEYBYTES, "a cipher key");
_Static_assert(SEAL_TAG_BYTES == crypto_aead_chacha20poly1305_ietf_ABYTES, "a Poly1305 tag");
_Static_assert(crypto_aead_chacha20poly1305_ietf_NPUBBYTES == 12, "a 96-bit nonce");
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

int seal_start(Seal *s, int side, const SealKx *mine, const uint8_t peer_public[SEAL_KX_BYTES],
               Err *e)
{
    seal_wipe(s);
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
    crypto_aead_chacha20poly1305_ietf_encrypt_detached(out + SEAL_HEADER_BYTES,
                                                       out + SEAL_HEADER_BYTES + len, NULL, msg,
                                                       len, out, SEAL_HEADER_BYTES, NULL, nonce,
                                                       s->tx);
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
    uint8_t *body = data + SEAL_HEADER_BYTES;
    if (crypto_aead_chacha20poly1305_ietf_decrypt_detached(body, NULL, body, n, body + n, data,
                                                           SEAL_HEADER_BYTES, nonce, s->rx) != 0)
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
