/* test_text: the name rules and the UTF-8 check, against hand-made cases and
 * an independent decoder run over every 1- to 3-byte sequence; the escaping
 * (every control, every byte that is not UTF-8, the bidirectional controls;
 * printable UTF-8 kept; escapes never cut in half). */
#include "test_util.h"

#include "base/text.h"

static void test_names(void **state)
{
    (void)state;
    Err e;
    assert_int_equal(text_check_name("Overhead Cleave", 32, "attack name", &e), 0);
    assert_int_equal(text_check_name("R\xC3\xA9sum\xC3\xA9 \xE2\x9A\x94", 32, "attack name", &e),
                     0);
    assert_int_equal(text_check_name("'; DROP TABLE attacks; --", 32, "attack name", &e), 0);
    assert_int_equal(text_check_name("", 32, "attack name", &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack name is empty");
    assert_int_equal(text_check_name("abcdef", 5, "player name", &e), ERR_LIMIT);
    assert_string_equal(e.msg, "player name is 6 bytes, longer than the limit of 5");
    assert_int_equal(text_check_name(" x", 32, "attack name", &e), ERR_INVALID);
    assert_int_equal(text_check_name("x ", 32, "attack name", &e), ERR_INVALID);
    assert_int_equal(text_check_name("a\tb", 32, "attack name", &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack name has a control character at byte 1");
    assert_int_equal(text_check_name("a\x7f", 32, "attack name", &e), ERR_INVALID);
    assert_int_equal(text_check_name("a\xC2\x85", 32, "attack name", &e), ERR_INVALID); /* NEL */
    assert_int_equal(text_check_name("a\xC2\xA0", 32, "attack name", &e), 0);           /* NBSP */
    assert_int_equal(text_check_name("\xFF", 32, "attack name", &e), ERR_INVALID);
    assert_string_equal(e.msg, "attack name is not valid UTF-8 at byte 0");
}

/* Every bidirectional control is refused wherever it stands; its neighbours in
 * the same blocks are not. */
static void test_bidi_controls(void **state)
{
    (void)state;
    static const unsigned bidi[] = {0x061C, 0x200E, 0x200F, 0x202A, 0x202B, 0x202C,
                                    0x202D, 0x202E, 0x2066, 0x2067, 0x2068, 0x2069};
    static const unsigned fine[] = {0x061B, 0x061D, 0x200D, 0x2010, 0x2029, 0x202F,
                                    0x2065, 0x206A, 0x2070, 0x00E9, 0x2694};
    Err e;
    for (size_t k = 0; k < sizeof bidi / sizeof bidi[0] + sizeof fine / sizeof fine[0]; k++) {
        int bad = k < sizeof bidi / sizeof bidi[0];
        unsigned cp = bad ? bidi[k] : fine[k - sizeof bidi / sizeof bidi[0]];
        char enc[4];
        size_t n;
        if (cp < 0x800) {
            enc[0] = (char)(0xC0 | cp >> 6);
            enc[1] = (char)(0x80 | (cp & 0x3F));
            n = 2;
        } else {
            enc[0] = (char)(0xE0 | cp >> 12);
            enc[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
            enc[2] = (char)(0x80 | (cp & 0x3F));
            n = 3;
        }
        for (int where = 0; where < 3; where++) { /* start, middle, end */
            char name[16];
            size_t at = where == 0 ? 0 : (where == 1 ? 2 : 4);
            memcpy(name, "abcd", 4);
            memmove(name + at + n, name + at, 4 - at);
            memcpy(name + at, enc, n);
            name[4 + n] = '\0';
            int rc = text_check_name(name, 32, "player name", &e);
            if (!bad) {
                if (rc)
                    fail_msg("U+%04X refused: %s", cp, e.msg);
                continue;
            }
            assert_int_equal(rc, ERR_INVALID);
            char want[96];
            snprintf(want, sizeof want,
                     "player name has a bidirectional control character (U+%04X) at byte %zu", cp,
                     at);
            assert_string_equal(e.msg, want);
        }
    }
    /* "\u202Eevil" shows as "live" */
    assert_int_equal(text_check_name("\xE2\x80\xAE"
                                     "evil",
                                     24, "player name", &e),
                     ERR_INVALID);
}

/* Independent decoder: the code point of a well-formed sequence, or -1. */
static long decode(const unsigned char *s, size_t n)
{
    if (n == 1)
        return s[0] < 0x80 ? s[0] : -1;
    unsigned lead_bits = n == 2 ? 0x1F : (n == 3 ? 0x0F : 0x07);
    unsigned lead_tag = n == 2 ? 0xC0 : (n == 3 ? 0xE0 : 0xF0);
    if ((s[0] & ~lead_bits & 0xFF) != lead_tag)
        return -1;
    long cp = s[0] & lead_bits;
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return -1;
        cp = (cp << 6) | (s[i] & 0x3F);
    }
    long min = n == 2 ? 0x80 : (n == 3 ? 0x800 : 0x10000);
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return -1;
    return cp;
}

static void test_utf8_exhaustive(void **state)
{
    (void)state;
    unsigned char s[4];
    for (unsigned a = 0; a < 256; a++) {
        s[0] = (unsigned char)a;
        assert_int_equal(text_is_utf8((char *)s, 1, NULL), decode(s, 1) >= 0);
        for (unsigned b = 0; b < 256; b++) {
            s[1] = (unsigned char)b;
            int ok2 = decode(s, 2) >= 0 || (decode(s, 1) >= 0 && decode(s + 1, 1) >= 0);
            assert_int_equal(text_is_utf8((char *)s, 2, NULL), ok2);
            if (a < 0xE0 || a > 0xEF || b < 0x80 || b > 0xBF)
                continue;
            for (unsigned c = 0; c < 256; c++) {
                s[2] = (unsigned char)c;
                assert_int_equal(text_is_utf8((char *)s, 3, NULL), decode(s, 3) >= 0);
            }
        }
    }
    /* Four bytes: the edges. */
    assert_true(text_is_utf8("\xF0\x90\x80\x80", 4, NULL));  /* U+10000 */
    assert_true(text_is_utf8("\xF4\x8F\xBF\xBF", 4, NULL));  /* U+10FFFF */
    assert_false(text_is_utf8("\xF4\x90\x80\x80", 4, NULL)); /* past U+10FFFF */
    assert_false(text_is_utf8("\xF0\x8F\xBF\xBF", 4, NULL)); /* overlong */
    size_t bad = 99;
    assert_false(text_is_utf8("ab\xF0\x90\x80", 5, &bad)); /* truncated */
    assert_int_equal(bad, 2);
}

static const char *escaped(const char *in, size_t len)
{
    static char out[1024];
    text_escape(in, len, out, sizeof out);
    return out;
}

#define ESC(s) escaped(s, sizeof(s) - 1)

static void test_escape(void **state)
{
    (void)state;
    assert_string_equal(ESC("plain ASCII, \"quotes\" and 'marks'"),
                        "plain ASCII, \"quotes\" and 'marks'");
    assert_string_equal(ESC("a\\b"), "a\\\\b");
    assert_string_equal(ESC("line\nforged 2099-01-01T00:00:00.000Z - x"),
                        "line\\x0Aforged 2099-01-01T00:00:00.000Z - x");
    assert_string_equal(ESC("\r\t\x1b[31mred\x7f"), "\\x0D\\x09\\x1B[31mred\\x7F");
    assert_string_equal(ESC("nul\0byte"), "nul\\x00byte");
    /* Printable UTF-8 stays readable. */
    assert_string_equal(ESC("Épée \xe2\x80\x94 \xf0\x9f\x97\xa1"),
                        "Épée \xe2\x80\x94 \xf0\x9f\x97\xa1");
    /* Bidi controls, C1 controls, line and paragraph separators. */
    assert_string_equal(ESC("x\xe2\x80\xaey"), "x\\u{202E}y");
    assert_string_equal(ESC("\xe2\x81\xa6\xe2\x81\xa9\xe2\x80\x8e\xe2\x80\x8f\xd8\x9c"),
                        "\\u{2066}\\u{2069}\\u{200E}\\u{200F}\\u{61C}");
    assert_string_equal(ESC("\xc2\x85\xc2\x9b"), "\\u{85}\\u{9B}");
    assert_string_equal(ESC("\xe2\x80\xa8\xe2\x80\xa9"), "\\u{2028}\\u{2029}");
    /* What shows as nothing (default-ignorable): "bob" and "bob" + U+200B
     * must not print alike. */
    assert_string_equal(ESC("bob\xe2\x80\x8b"), "bob\\u{200B}");
    assert_string_equal(ESC("\xef\xbb\xbf"
                            "b\xc2\xad"
                            "o\xe2\x81\xa0"
                            "b\xef\xb8\x8f\xf3\xa0\x81\x81"),
                        "\\u{FEFF}b\\u{AD}o\\u{2060}b\\u{FE0F}\\u{E0041}");
    /* Not UTF-8: stray continuation, overlong, surrogate, truncated, past U+10FFFF. */
    assert_string_equal(ESC("\x80"), "\\x80");
    assert_string_equal(ESC("\xc0\xaf"), "\\xC0\\xAF");
    assert_string_equal(ESC("\xed\xa0\x80"), "\\xED\\xA0\\x80");
    assert_string_equal(ESC("ab\xe2\x80"), "ab\\xE2\\x80");
    assert_string_equal(ESC("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");
    assert_string_equal(ESC("\xff\xfe"), "\\xFF\\xFE");
}

/* Every byte value, alone and after every other: the output is printable
 * ASCII or valid UTF-8 without a control, and never longer than its cap. */
static void test_escape_everything(void **state)
{
    (void)state;
    for (int a = 0; a < 256; a++)
        for (int b = 0; b < 256; b++) {
            char in[3] = {(char)a, (char)b, 'z'};
            char out[64];
            size_t n = text_escape(in, sizeof in, out, sizeof out);
            assert_int_equal(n, strlen(out));
            size_t bad = 0;
            if (!text_is_utf8(out, n, &bad))
                fail_msg("%02X %02X: escaped to invalid UTF-8 at %zu", a, b, bad);
            for (size_t i = 0; i < n; i++) {
                unsigned char c = (unsigned char)out[i];
                assert_false(c < 0x20 || c == 0x7F);
                assert_false(c == 0xC2 && i + 1 < n && (unsigned char)out[i + 1] <= 0x9F);
            }
        }
}

static void test_escape_cap(void **state)
{
    (void)state;
    char out[12];
    /* "\x01" is 4 bytes out: 8 + "..." + NUL fit, a ninth byte of escape does not. */
    size_t n = text_escape("\x01\x01\x01\x01\x01\x01", 6, out, sizeof out);
    assert_string_equal(out, "\\x01\\x01...");
    assert_int_equal(n, 11);
    n = text_escape("short", 5, out, sizeof out);
    assert_string_equal(out, "short");
    n = text_escape("exactly 8!", 10, out, 11);
    assert_string_equal(out, "exactly...");
    (void)n;
    /* The worst case fits TEXT_ESCAPED_MAX; text_escaped hands back its buffer. */
    char all[TEXT_ESCAPED_MAX(4)];
    assert_ptr_equal(text_escaped("\x01\x02\x03\x04", all, sizeof all), all);
    assert_string_equal(all, "\\x01\\x02\\x03\\x04");
}

/* What a server wrote for a person: escaped like the log, but its own
 * backslashes kept, so the names it quoted read as it quoted them. */
static void test_escape_shown(void **state)
{
    (void)state;
    char out[128];
    const char *said = "the player name \"b\\u{043E}b\" looks like \"bob\"\n\x1b[2J";
    text_escape_shown(said, strlen(said), out, sizeof out);
    assert_string_equal(out, "the player name \"b\\u{043E}b\" looks like \"bob\"\\x0A\\x1B[2J");
    text_escape(said, strlen(said), out, sizeof out);
    assert_string_equal(out,
                        "the player name \"b\\\\u{043E}b\" looks like \"bob\"\\x0A\\x1B[2J");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_bidi_controls),
        cmocka_unit_test(test_utf8_exhaustive),
        cmocka_unit_test(test_escape_shown),
        cmocka_unit_test(test_escape),
        cmocka_unit_test(test_escape_everything),
        cmocka_unit_test(test_escape_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
