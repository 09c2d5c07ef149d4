/* text: name validation and escaping (see text.h). */
#include "base/text.h"

#include <stdio.h>
#include <string.h>

int text_is_utf8(const char *str, size_t len, size_t *bad)
{
    const unsigned char *s = (const unsigned char *)str;
    size_t i = 0;
    while (i < len) {
        unsigned c = s[i];
        size_t n;
        unsigned cp;
        if (c < 0x80) {
            i++;
            continue;
        } else if (c >= 0xC2 && c <= 0xDF) {
            n = 1;
            cp = c & 0x1F;
        } else if (c >= 0xE0 && c <= 0xEF) {
            n = 2;
            cp = c & 0x0F;
        } else if (c >= 0xF0 && c <= 0xF4) {
            n = 3;
            cp = c & 0x07;
        } else {
            goto fail;
        }
        if (i + n >= len)
            goto fail;
        for (size_t k = 1; k <= n; k++) {
            if ((s[i + k] & 0xC0) != 0x80)
                goto fail;
            cp = (cp << 6) | (s[i + k] & 0x3F);
        }
        if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF ||
            (cp >= 0xD800 && cp <= 0xDFFF))
            goto fail;
        i += n + 1;
    }
    return 1;
fail:
    if (bad)
        *bad = i;
    return 0;
}

/* The code point of the bidirectional control that starts s[0..left), or 0:
 * the marks U+200E U+200F and U+061C, the embeddings and overrides U+202A ..
 * U+202E and the isolates U+2066 .. U+2069. They reorder the text around
 * them, so a name could show as another ("\u202Eevil" reads "live"). */
static unsigned text_bidi_control(const unsigned char *s, size_t left)
{
    if (left >= 2 && s[0] == 0xD8 && s[1] == 0x9C)
        return 0x061C;
    if (left < 3 || s[0] != 0xE2)
        return 0;
    unsigned cp = 0x2000u | (unsigned)(s[1] & 0x3F) << 6 | (unsigned)(s[2] & 0x3F);
    if (s[1] < 0x80 || s[1] > 0x81)
        return 0;
    if (cp == 0x200E || cp == 0x200F || (cp >= 0x202A && cp <= 0x202E) ||
        (cp >= 0x2066 && cp <= 0x2069))
        return cp;
    return 0;
}

int text_check_name(const char *name, size_t max_bytes, const char *what, Err *e)
{
    size_t len = strlen(name);
    if (len == 0)
        return err_set(e, ERR_INVALID, "%s is empty", what);
    if (len > max_bytes)
        return err_set(e, ERR_LIMIT, "%s is %zu bytes, longer than the limit of %zu", what, len,
                       max_bytes);
    size_t bad = 0;
    if (!text_is_utf8(name, len, &bad))
        return err_set(e, ERR_INVALID, "%s is not valid UTF-8 at byte %zu", what, bad);
    const unsigned char *s = (const unsigned char *)name;
    for (size_t i = 0; i < len; i++) {
        /* C1 controls are U+0080..U+009F, encoded as C2 80..C2 9F. */
        int c1 = s[i] == 0xC2 && i + 1 < len && s[i + 1] >= 0x80 && s[i + 1] <= 0x9F;
        if (s[i] < 0x20 || s[i] == 0x7F || c1)
            return err_set(e, ERR_INVALID, "%s has a control character at byte %zu", what, i);
        unsigned bidi = text_bidi_control(s + i, len - i);
        if (bidi)
            return err_set(e, ERR_INVALID,
                           "%s has a bidirectional control character (U+%04X) at byte %zu", what,
                           bidi, i);
    }
    if (s[0] == ' ' || s[len - 1] == ' ')
        return err_set(e, ERR_INVALID, "%s starts or ends with a space", what);
    return ERR_OK;
}

/* Unicode's Default_Ignorable_Code_Point (DerivedCoreProperties.txt, Unicode
 * 15): what a renderer shows as nothing. A table here and not ICU's property,
 * because common/ is libc only; test_db_name checks it against ICU's for every
 * code point, so the two cannot drift apart unseen. */
static const unsigned text_ignorable[][2] = {
    {0x00AD, 0x00AD},   {0x034F, 0x034F},   {0x061C, 0x061C},   {0x115F, 0x1160},
    {0x17B4, 0x17B5},   {0x180B, 0x180F},   {0x200B, 0x200F},   {0x202A, 0x202E},
    {0x2060, 0x206F},   {0x3164, 0x3164},   {0xFE00, 0xFE0F},   {0xFEFF, 0xFEFF},
    {0xFFA0, 0xFFA0},   {0xFFF0, 0xFFF8},   {0x1BCA0, 0x1BCA3}, {0x1D173, 0x1D17A},
    {0xE0000, 0xE0FFF},
};

int text_default_ignorable(unsigned cp)
{
    for (size_t i = 0; i < sizeof text_ignorable / sizeof text_ignorable[0]; i++)
        if (cp >= text_ignorable[i][0] && cp <= text_ignorable[i][1])
            return 1;
    return 0;
}

/* Code points that are printable in UTF-8 but change how a terminal or an
 * editor shows the text around them, or do not show at all (the
 * default-ignorable ones: "bob" and "bob" + U+200B would print alike). */
static int text_hidden(unsigned cp)
{
    return (cp >= 0x80 && cp <= 0x9F) || cp == 0x2028 || cp == 0x2029 ||
           text_default_ignorable(cp);
}

/* The byte count of the UTF-8 sequence a lead byte starts (1 for ASCII, 0 for a
 * byte that cannot start one). */
static size_t text_seq_len(unsigned char c)
{
    return c < 0x80                 ? 1
           : c >= 0xC2 && c <= 0xDF ? 2
           : c >= 0xE0 && c <= 0xEF ? 3
           : c >= 0xF0 && c <= 0xF4 ? 4
                                    : 0;
}

/* text_escape, and with keep_backslash text_escape_shown. */
static size_t text_escape_as(const char *in, size_t len, char *out, size_t cap, int keep_backslash)
{
    static const char hex[] = "0123456789ABCDEF";
    const unsigned char *s = (const unsigned char *)in;
    size_t o = 0;
    if (cap == 0)
        return 0;
    for (size_t i = 0; i < len;) {
        char piece[16];
        size_t n = 0, used = 1;
        size_t seq = text_seq_len(s[i]);
        if (s[i] == '\\' && !keep_backslash) {
            piece[n++] = '\\';
            piece[n++] = '\\';
        } else if (s[i] >= 0x20 && s[i] < 0x7F) {
            piece[n++] = (char)s[i];
        } else if (seq > 1 && i + seq <= len && text_is_utf8(in + i, seq, NULL)) {
            unsigned cp = s[i] & (0x7Fu >> seq);
            for (size_t k = 1; k < seq; k++)
                cp = (cp << 6) | (s[i + k] & 0x3Fu);
            if (text_hidden(cp))
                n = (size_t)snprintf(piece, sizeof piece, "\\u{%X}", cp);
            else
                memcpy(piece, in + i, n = seq);
            used = seq;
        } else {
            piece[n++] = '\\';
            piece[n++] = 'x';
            piece[n++] = hex[s[i] >> 4];
            piece[n++] = hex[s[i] & 0x0F];
        }
        if (o + n + 4 > cap) { /* room for "..." and the terminator */
            if (o + 4 <= cap) {
                memcpy(out + o, "...", 3);
                o += 3;
            }
            break;
        }
        memcpy(out + o, piece, n);
        o += n;
        i += used;
    }
    out[o] = '\0';
    return o;
}

size_t text_escape(const char *in, size_t len, char *out, size_t cap)
{
    return text_escape_as(in, len, out, cap, 0);
}

size_t text_escape_shown(const char *in, size_t len, char *out, size_t cap)
{
    return text_escape_as(in, len, out, cap, 1);
}

const char *text_escaped(const char *s, char *out, size_t cap)
{
    text_escape(s, strlen(s), out, cap);
    return out;
}
