/* db_name: look-alike player names through ICU (see db_name.h). */
#include "server/db/db_name.h"

#include "base/mem.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unicode/uchar.h>
#include <unicode/unorm2.h>
#include <unicode/uscript.h>
#include <unicode/uspoof.h>
#include <unicode/ustring.h>
#include <unicode/utf8.h>
#include <unicode/uversion.h>

struct DbNames {
    USpoofChecker *spoof;
    const UNormalizer2 *fold; /* ICU's own instance: never freed */
    char version[64];
};

#define DB_NAME_CHECKS                                                                             \
    (USPOOF_RESTRICTION_LEVEL | USPOOF_INVISIBLE | USPOOF_MIXED_NUMBERS | USPOOF_HIDDEN_OVERLAY)

int db_names_open(DbNames **out, Err *e)
{
    *out = NULL;
    DbNames *n = mem_calloc(1, sizeof *n);
    if (!n)
        return err_set(e, ERR_NOMEM, "out of memory for the name rules");
    UErrorCode st = U_ZERO_ERROR;
    n->spoof = uspoof_open(&st);
    n->fold = unorm2_getNFKCCasefoldInstance(&st);
    uspoof_setChecks(n->spoof, DB_NAME_CHECKS, &st);
    uspoof_setRestrictionLevel(n->spoof, USPOOF_MODERATELY_RESTRICTIVE);
    if (U_FAILURE(st)) {
        db_names_close(n);
        return err_set(e, ERR_INTERNAL, "ICU's spoof checker or normalizer failed to open: %s",
                       u_errorName(st));
    }
    UVersionInfo icu, unicode;
    char a[U_MAX_VERSION_STRING_LENGTH], b[U_MAX_VERSION_STRING_LENGTH];
    u_getVersion(icu);
    u_getUnicodeVersion(unicode);
    u_versionToString(icu, a);
    u_versionToString(unicode, b);
    snprintf(n->version, sizeof n->version, "ICU %s, Unicode %s", a, b);
    *out = n;
    return ERR_OK;
}

void db_names_close(DbNames *n)
{
    if (!n)
        return;
    if (n->spoof)
        uspoof_close(n->spoof);
    mem_free(n);
}

const char *db_names_version(const DbNames *n)
{
    return n->version;
}

/* The code point at s[*i] (advancing *i past it), or a negative value for a
 * byte that does not begin valid UTF-8 (*i past it and perhaps more). U8_NEXT,
 * whose insides -Wconversion finds fault with. */
static UChar32 db_name_next(const char *s, int32_t *i, int32_t len)
{
    UChar32 c;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
    U8_NEXT(s, *i, len, c);
#pragma GCC diagnostic pop
    return c;
}

/* "U+200B ZERO WIDTH SPACE" (or the number alone when ICU has no name). */
static void db_name_of(UChar32 c, char *out, size_t cap)
{
    char name[128];
    UErrorCode st = U_ZERO_ERROR;
    int32_t len = u_charName(c, U_UNICODE_CHAR_NAME, name, (int32_t)sizeof name, &st);
    if (U_FAILURE(st) || len <= 0)
        snprintf(out, cap, "U+%04X", (unsigned)c);
    else
        snprintf(out, cap, "U+%04X %s", (unsigned)c, name);
}

/* What makes c unfit for a name on its own, or NULL. */
static const char *db_name_unfit(UChar32 c)
{
    if (u_hasBinaryProperty(c, UCHAR_DEFAULT_IGNORABLE_CODE_POINT))
        return "an invisible character";
    if (c != ' ' && u_hasBinaryProperty(c, UCHAR_WHITE_SPACE))
        return "a space other than U+0020";
    switch (u_charType(c)) {
    case U_UNASSIGNED: return "an unassigned code point";
    case U_PRIVATE_USE_CHAR: return "a private-use character";
    case U_CONTROL_CHAR: return "a control character";
    case U_SURROGATE: return "a surrogate";
    default: return NULL;
    }
}

/* The scripts name mixes ("Latin, Cyrillic"), Common and Inherited left out. */
static void db_name_scripts(const char *name, char *out, size_t cap)
{
    UScriptCode seen[8];
    int nseen = 0;
    out[0] = '\0';
    int32_t len = (int32_t)strlen(name), i = 0;
    while (i < len && nseen < (int)(sizeof seen / sizeof seen[0])) {
        UChar32 c = db_name_next(name, &i, len);
        UErrorCode st = U_ZERO_ERROR;
        UScriptCode s = c < 0 ? USCRIPT_INVALID_CODE : uscript_getScript(c, &st);
        if (U_FAILURE(st) || s == USCRIPT_COMMON || s == USCRIPT_INHERITED ||
            s == USCRIPT_INVALID_CODE)
            continue;
        int known = 0;
        for (int k = 0; k < nseen; k++)
            known |= seen[k] == s;
        if (known)
            continue;
        seen[nseen++] = s;
        size_t used = strlen(out);
        snprintf(out + used, cap - used, "%s%s", used ? ", " : "", uscript_getName(s));
    }
}

int db_name_check(const DbNames *n, const char *name, const char *what, Err *e)
{
    int32_t len = (int32_t)strlen(name), i = 0;
    while (i < len) {
        int32_t at = i;
        UChar32 c = db_name_next(name, &i, len);
        if (c < 0)
            return err_set(e, ERR_INVALID, "%s is not valid UTF-8 at byte %d", what, (int)at);
        const char *unfit = db_name_unfit(c);
        if (unfit) {
            char cp[160];
            db_name_of(c, cp, sizeof cp);
            return err_set(e, ERR_INVALID, "%s has %s, %s, at byte %d", what, unfit, cp, (int)at);
        }
    }
    UErrorCode st = U_ZERO_ERROR;
    int32_t failed = uspoof_check2UTF8(n->spoof, name, len, NULL, &st) & USPOOF_ALL_CHECKS;
    if (U_FAILURE(st))
        return err_set(e, ERR_INTERNAL, "%s: ICU's spoof check failed: %s", what, u_errorName(st));
    if (failed & USPOOF_RESTRICTION_LEVEL) {
        char scripts[160];
        db_name_scripts(name, scripts, sizeof scripts);
        return err_set(e, ERR_INVALID,
                       "%s mixes scripts that are not written together (%s): a name is of one "
                       "script, or Latin with Han, Japanese or Korean, or Latin with one other "
                       "script but Cyrillic, Greek or Cherokee (Unicode TR39, moderately "
                       "restrictive)",
                       what, scripts);
    }
    if (failed & USPOOF_MIXED_NUMBERS)
        return err_set(e, ERR_INVALID, "%s mixes digits of different number systems", what);
    if (failed & USPOOF_HIDDEN_OVERLAY)
        return err_set(e, ERR_INVALID,
                       "%s has a combining mark that the letter before it hides (as a dot above "
                       "an i)",
                       what);
    if (failed)
        return err_set(e, ERR_INVALID,
                       "%s has a combining mark repeated on one letter, which does not show twice",
                       what);
    return ERR_OK;
}

/* The skeleton of the NFKC case folding of in[0..len), skeleton first when
 * shape, into out (UTF-8, cap bytes). */
static int db_name_key(const DbNames *n, const UChar *in, int32_t len, int shape, char *out,
                       size_t cap, Err *e)
{
    static const char *const where = "a player name's key";
    UChar a[DB_NAME_UNITS], b[DB_NAME_UNITS];
    UErrorCode st = U_ZERO_ERROR;
    if (shape) {
        len = uspoof_getSkeleton(n->spoof, 0, in, len, b, DB_NAME_UNITS, &st);
        in = b;
    }
    int32_t alen = unorm2_normalize(n->fold, in, len, a, DB_NAME_UNITS, &st);
    int32_t blen = uspoof_getSkeleton(n->spoof, 0, a, alen, b, DB_NAME_UNITS, &st);
    int32_t klen = 0;
    if (U_SUCCESS(st))
        u_strToUTF8(out, (int32_t)cap, &klen, b, blen, &st);
    if (st == U_BUFFER_OVERFLOW_ERROR || st == U_STRING_NOT_TERMINATED_WARNING)
        return err_set(e, ERR_LIMIT, "%s: the name grows past %d UTF-16 units when folded", where,
                       DB_NAME_UNITS);
    if (U_FAILURE(st))
        return err_set(e, ERR_INTERNAL, "%s: ICU failed: %s", where, u_errorName(st));
    return ERR_OK;
}

int db_name_keys(const DbNames *n, const char *name, DbNameKeys *out, Err *e)
{
    UChar u[DB_NAME_UNITS];
    UErrorCode st = U_ZERO_ERROR;
    int32_t len = 0;
    u_strFromUTF8(u, DB_NAME_UNITS, &len, name, -1, &st);
    if (st == U_INVALID_CHAR_FOUND || st == U_ILLEGAL_CHAR_FOUND)
        return err_set(e, ERR_INVALID, "a player name's key: the name is not valid UTF-8");
    if (U_FAILURE(st) || st == U_STRING_NOT_TERMINATED_WARNING)
        return err_set(e, ERR_LIMIT, "a player name's key: the name is longer than %d UTF-16 units",
                       DB_NAME_UNITS);
    int rc = db_name_key(n, u, len, 0, out->fold, sizeof out->fold, e);
    return rc ? rc : db_name_key(n, u, len, 1, out->shape, sizeof out->shape, e);
}

int db_name_alike(const DbNameKeys *a, const DbNameKeys *b)
{
    return strcmp(a->fold, b->fold) == 0 || strcmp(a->shape, b->shape) == 0;
}

const char *db_name_quote(const char *name, char *out, size_t cap)
{
    if (cap < 6) {
        if (cap)
            out[0] = '\0';
        return out;
    }
    size_t o = 0;
    out[o++] = '"';
    int32_t len = (int32_t)strlen(name), i = 0;
    while (i < len) {
        int32_t at = i;
        UChar32 c = db_name_next(name, &i, len);
        char piece[16];
        if (c < 0) {
            /* One bad byte at a time, so the rest is still read. */
            snprintf(piece, sizeof piece, "\\x%02X", (unsigned)(uint8_t)name[at]);
            i = at + 1;
        } else if (c == '"' || c == '\\') {
            snprintf(piece, sizeof piece, "\\%c", (char)c);
        } else if (c >= 0x20 && c < 0x7F) {
            snprintf(piece, sizeof piece, "%c", (char)c);
        } else {
            snprintf(piece, sizeof piece, "\\u{%04X}", (unsigned)c);
        }
        /* Room stays for "...", the closing quote and the terminator. */
        size_t n = strlen(piece);
        if (o + n + (i >= len ? 2 : 5) > cap) {
            memcpy(out + o, "...", 3);
            o += 3;
            break;
        }
        memcpy(out + o, piece, n);
        o += n;
    }
    out[o++] = '"';
    out[o] = '\0';
    return out;
}
