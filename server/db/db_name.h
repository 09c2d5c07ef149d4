/* db_name: player names that cannot be confused with one another, after
 * Unicode Technical Standard #39 (security mechanisms), through ICU's spoof
 * checker and normalizer. ICU lives in the server only: common/ checks what
 * any name must be (text_check_name: UTF-8, no controls, no bidirectional
 * controls, no space at the ends), this module what a player's name must be
 * so that it reads as nobody else's.
 *
 * Two parts:
 *
 * - The rules a new name keeps (db_name_check), each refusal naming the code
 *   point and its byte offset: no default-ignorable code point (ICU's
 *   UCHAR_DEFAULT_IGNORABLE_CODE_POINT: U+00AD, U+200B..U+200D, U+2060,
 *   U+FEFF, the variation selectors, the tags, the Hangul fillers, ...), no
 *   white space but U+0020, no unassigned or private-use code point (they show
 *   as anything, or as nothing); and uspoof_check2 with USPOOF_RESTRICTION_LEVEL
 *   at USPOOF_MODERATELY_RESTRICTIVE (one script; or Latin with Han and the
 *   Japanese or Korean scripts; or Latin with one other script but Cyrillic,
 *   Greek or Cherokee: "bоb" with a Cyrillic o is refused), USPOOF_INVISIBLE (a
 *   combining mark repeated on one letter), USPOOF_MIXED_NUMBERS (digits of two
 *   number systems) and USPOOF_HIDDEN_OVERLAY (a dot above a letter that hides
 *   it). Every character ICU knows is allowed otherwise (spaces, punctuation
 *   and symbols included: "good client" is a name).
 *
 * - The keys (db_name_keys) that make a name unique; two names look alike
 *   when either key is the same:
 *     fold   the TR39 skeleton (uspoof_getSkeleton) of the name's NFKC case
 *            folding (unorm2_getNFKCCasefoldInstance): "bob", "Bob", "BOB",
 *            "bоb", "bob" + U+200B, "ｂｏｂ"; "ALICE" and "alice"; "paypal" and
 *            "pаypal"; "ﬁ" and "fi"; "m" and "rn"; "l" and "1".
 *     shape  the same of the name's skeleton: the skeleton first, so that a
 *            capital I is the l it looks like before case folding makes it an
 *            i ("I", "l" and "1"; "biII" and "bill"; "B0B" and "bob").
 *   One key cannot do both: "ALICE" is "alice" by case and "ALlCE" by shape,
 *   and "alice" is not "allce". NFKC case folding removes what is
 *   default-ignorable and folds case and compatibility forms; the skeleton
 *   after it maps what folding produced. Keys are only compared, never shown.
 *
 * A name is kept and shown exactly as its owner wrote it; the keys are
 * stored beside it (db.c). Keys depend on ICU's data, so db_names_version says which
 * ICU and Unicode made them (db.c makes them again when it changes).
 *
 * DbNames holds the spoof checker; one thread uses it at a time (the storage
 * thread, which owns the database). db_names_open allocates, db_names_close
 * frees.
 */
#ifndef FIGHT_DB_NAME_H
#define FIGHT_DB_NAME_H

#include "base/err.h"

#include <stddef.h>

#define DB_NAME_UNITS 512 /* UTF-16 units a name may grow to while its key is made */
/* The largest key, UTF-8, terminator included (what DB_NAME_UNITS units encode to). */
#define DB_NAME_KEY_MAX (3 * DB_NAME_UNITS + 1)
/* A name quoted for a message (db_name_quote), terminator included: enough for a
 * name of PROTO_MAX_NAME bytes however it is escaped. */
#define DB_NAME_QUOTED_MAX 128

typedef struct DbNames DbNames;

int db_names_open(DbNames **out, Err *e);
void db_names_close(DbNames *n);

/* "ICU 72.1, Unicode 15.0": the data the keys are made from. */
const char *db_names_version(const DbNames *n);

/* The rules above for a new name (which passed text_check_name): 0, or
 * ERR_INVALID with what (e.g. "player name"), the code point, its name and
 * its byte offset ("player name has an invisible character, U+200B ZERO
 * WIDTH SPACE, at byte 3"), or the scripts it mixes. */
int db_name_check(const DbNames *n, const char *name, const char *what, Err *e);

typedef struct DbNameKeys {
    char fold[DB_NAME_KEY_MAX];  /* skeleton(NFKC_Casefold(name)) */
    char shape[DB_NAME_KEY_MAX]; /* skeleton(NFKC_Casefold(skeleton(name))) */
} DbNameKeys;

/* name's keys, UTF-8. Any valid UTF-8 has them, a name the rules refuse too
 * (the keys of names from before the rules are made the same way).
 * ERR_INVALID for text that is not UTF-8, ERR_LIMIT for one that grows past
 * DB_NAME_UNITS, ERR_INTERNAL when ICU fails. */
int db_name_keys(const DbNames *n, const char *name, DbNameKeys *out, Err *e);
/* Whether two names' keys say they look alike (either key the same). */
int db_name_alike(const DbNameKeys *a, const DbNameKeys *b);

/* name in double quotes for a message: printable ASCII as it is (a quote
 * and a backslash escaped with a backslash), every other code point as
 * \u{XXXX}, so that two names that look alike read apart
 * ("b\u{043E}b" and "bob") and nothing invisible or controlling reaches the
 * reader. Bytes that are not UTF-8 become \xNN. Always terminated (cut short
 * with "..." when cap is too small); returns out. */
const char *db_name_quote(const char *name, char *out, size_t cap);

#endif
