/* text: the rules for names people give things (attacks, players, loadouts),
 * and the escaping of text that reaches a person.
 *
 * A name is 1 to max_bytes bytes of valid UTF-8 (no overlong forms, no
 * surrogates), with no control characters (C0, DEL, C1, and the bidirectional
 * controls U+061C, U+200E, U+200F, U+202A..U+202E, U+2066..U+2069, which would
 * let a name show as another), and no space at either end. These are checked wherever a name
 * enters: files, the wire, the database.
 *
 * Escaping (text_escape), in one place for fightd's log and every message that
 * quotes what someone else wrote (a script's words, a peer's names): a
 * backslash becomes \\; C0 controls, DEL and every byte that is not part of
 * valid UTF-8 become \xNN; C1 controls, the bidirectional controls above,
 * the line and paragraph separators (U+2028, U+2029) and every
 * default-ignorable code point (U+200B, U+FEFF, U+00AD, variation selectors,
 * tags, ...: they show as nothing) become \u{XXXX}.
 * Everything else is kept as it is, so nothing escaped can end a line, forge
 * another one, or reach a terminal as a control sequence.
 */
#ifndef FIGHT_TEXT_H
#define FIGHT_TEXT_H

#include "base/err.h"

#include <stddef.h>

/* 0, or ERR_INVALID / ERR_LIMIT with a message naming what (e.g. "attack name")
 * and the byte offset of the problem. */
int text_check_name(const char *name, size_t max_bytes, const char *what, Err *e);

/* 1 if s[0..len) is valid UTF-8 (no overlongs, surrogates or code points past
 * U+10FFFF); sets *bad to the offset of the first bad byte otherwise. */
int text_is_utf8(const char *s, size_t len, size_t *bad);

/* Escapes in[0..len) into out (cap bytes, always terminated); returns the
 * length written. An escape is never cut in half: what does not fit is left
 * out, whole, and the text ends with "..." when anything was. The worst case
 * is 4 bytes out for each byte in (every byte as \xNN). */
size_t text_escape(const char *in, size_t len, char *out, size_t cap);
/* text_escape for a text someone else wrote that is only shown to a person
 * (a server's error, notice or result): the same, but a backslash stays as
 * it is. Such a text may quote names already escaped by its writer
 * (fightd's "b\u{043E}b"), and a backslash can harm no terminal; what
 * doubles it is a log's need to be read back unambiguously, not a reader's. */
size_t text_escape_shown(const char *in, size_t len, char *out, size_t cap);
/* Unicode's Default_Ignorable_Code_Point property: 1 for a code point that
 * shows as nothing. */
int text_default_ignorable(unsigned cp);
/* The room n bytes need to come out whole, at worst: 4 a byte, and the
 * 4 that text_escape keeps free for a "..." and the terminator. */
#define TEXT_ESCAPED_MAX(n) (4 * (n) + 4)
/* text_escape of a terminated string; returns out, for printf's arguments. */
const char *text_escaped(const char *s, char *out, size_t cap);

#endif
