/* test_db_name: look-alike player names (server/db/db_name.c, ICU). The names
 * of issue 14 and the confusables of Unicode TR39 share one key; names that
 * read apart keep theirs; invisible characters are refused by code point and
 * offset, and so are names that mix scripts ICU calls suspicious; quoting
 * makes look-alikes read apart. */
#include "test_util.h"

#include "server/db/db_name.h"
#include "base/text.h"

#include <stdio.h>
#include <unicode/uchar.h>
#include <string.h>

static DbNames *names;

static int setup(void **state)
{
    (void)state;
    Err e;
    if (db_names_open(&names, &e))
        fail_msg("%s", e.msg);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    db_names_close(names);
    return 0;
}

static DbNameKeys ka, kb;

/* Whether a and b look alike by their keys. */
static int alike(const char *a, const char *b)
{
    Err e;
    if (db_name_keys(names, a, &ka, &e) || db_name_keys(names, b, &kb, &e))
        fail_msg("the keys of %s or %s: %s", a, b, e.msg);
    return db_name_alike(&ka, &kb);
}

static void assert_alike(const char *a, const char *b)
{
    char qa[DB_NAME_QUOTED_MAX], qb[DB_NAME_QUOTED_MAX];
    if (!alike(a, b))
        fail_msg("%s and %s look alike but have the keys \"%s\" \"%s\" and \"%s\" \"%s\"",
                 db_name_quote(a, qa, sizeof qa), db_name_quote(b, qb, sizeof qb), ka.fold,
                 ka.shape, kb.fold, kb.shape);
}

static void assert_apart(const char *a, const char *b)
{
    char qa[DB_NAME_QUOTED_MAX], qb[DB_NAME_QUOTED_MAX];
    if (alike(a, b))
        fail_msg("%s and %s read apart but share a key (\"%s\" \"%s\", \"%s\" \"%s\")",
                 db_name_quote(a, qa, sizeof qa), db_name_quote(b, qb, sizeof qb), ka.fold,
                 ka.shape, kb.fold, kb.shape);
}

/* name passes text_check_name and db_name_check. */
static void assert_allowed(const char *name)
{
    Err e;
    char q[DB_NAME_QUOTED_MAX];
    if (text_check_name(name, 24, "player name", &e) ||
        db_name_check(names, name, "player name", &e))
        fail_msg("%s is refused: %s", db_name_quote(name, q, sizeof q), e.msg);
}

/* db_name_check refuses name with a message holding each of want. */
static void assert_refused(const char *name, const char *want1, const char *want2)
{
    Err e;
    char q[DB_NAME_QUOTED_MAX];
    assert_int_equal(text_check_name(name, 24, "player name", NULL), 0);
    if (db_name_check(names, name, "player name", &e) != ERR_INVALID)
        fail_msg("%s is allowed", db_name_quote(name, q, sizeof q));
    if (!strstr(e.msg, want1) || (want2 && !strstr(e.msg, want2)))
        fail_msg("%s: \"%s\" does not say \"%s\"%s%s", db_name_quote(name, q, sizeof q), e.msg,
                 want1, want2 ? " and " : "", want2 ? want2 : "");
}

/* The set: case, a Cyrillic o, invisible characters, a zero. */
static void test_lookalikes_of_bob(void **state)
{
    (void)state;
    static const char *const bob[] = {
        "Bob",
        "BOB",
        "b\xD0\xBE"
        "b",                      /* U+043E CYRILLIC SMALL LETTER O */
        "\xD0\x92\xD0\x9E\xD0\x92", /* "ВОВ": Cyrillic capitals */
        "bob\xE2\x80\x8B",        /* U+200B ZERO WIDTH SPACE */
        "bob\xE2\x81\xA0",        /* U+2060 WORD JOINER */
        "\xEF\xBB\xBF"
        "bob",         /* U+FEFF ZERO WIDTH NO-BREAK SPACE */
        "bo\xC2\xAD"
        "b",           /* U+00AD SOFT HYPHEN */
        "bob\xEF\xB8\x8F",     /* U+FE0F VARIATION SELECTOR-16 */
        "bob\xF3\xA0\x81\x81", /* U+E0041 TAG LATIN CAPITAL LETTER A */
        "b\xE2\x80\x8D"
        "ob",          /* U+200D ZERO WIDTH JOINER */
        "B0B",                 /* a zero for the O */
        "\xEF\xBD\x82\xEF\xBD\x8F\xEF\xBD\x82", /* fullwidth "ｂｏｂ" */
    };
    for (size_t i = 0; i < sizeof bob / sizeof bob[0]; i++)
        assert_alike("bob", bob[i]);
    assert_apart("bob", "rob");
    assert_apart("bob", "bobby");
    assert_apart("bob", "bo b");
}

/* Unicode TR39's own confusables (confusables.txt, through ICU's skeleton). */
static void test_tr39_examples(void **state)
{
    (void)state;
    assert_alike("paypal", "p\xD0\xB0ypal"); /* U+0430 CYRILLIC SMALL LETTER A */
    assert_alike("paypal", "PayPal");
    /* l, 1 and I are one skeleton: the shape key takes it before case
     * folding makes the I an i; the fold key keeps ALICE alice. */
    assert_alike("l", "1");
    assert_alike("l", "I");
    assert_alike("1", "I");
    assert_alike("bill", "biII");
    assert_alike("alice", "ALICE");
    assert_alike("alice", "Alice");
    assert_alike("ALICE", "ALlCE");
    assert_alike("\xEF\xAC\x81", "fi"); /* U+FB01 LATIN SMALL LIGATURE FI */
    assert_alike("\xEF\xAC\x81re", "Fire");
    assert_alike("m", "rn");
    assert_alike("scope", "\xD1\x95\xD1\x81\xD0\xBE\xD1\x80\xD0\xB5"); /* all Cyrillic */
    assert_alike("0", "O");
    assert_alike("K", "\xE2\x84\xAA"); /* U+212A KELVIN SIGN */
    /* Names that read apart stay apart. */
    assert_apart("i", "l");
    assert_apart("alice", "allce");
    assert_apart("alice", "alicia");
    assert_apart("Jos\xC3\xA9", "Jose");
    assert_apart("bob1", "bob2");
    assert_apart("\xE5\xB1\xB1\xE7\x94\xB0", "\xE5\xB1\xB1\xE5\x8F\xA3"); /* 山田, 山口 */
}

static void test_invisible_characters_are_refused(void **state)
{
    (void)state;
    assert_refused("bob\xE2\x80\x8B", "invisible character, U+200B ZERO WIDTH SPACE", "at byte 3");
    assert_refused("bo\xE2\x81\xA0"
                   "b",
                   "U+2060 WORD JOINER", "at byte 2");
    assert_refused("\xEF\xBB\xBF"
                   "bob",
                   "U+FEFF ZERO WIDTH NO-BREAK SPACE", "at byte 0");
    assert_refused("bo\xC2\xAD"
                   "b",
                   "U+00AD SOFT HYPHEN", "at byte 2");
    assert_refused("bob\xEF\xB8\x8F", "U+FE0F VARIATION SELECTOR-16", "at byte 3");
    assert_refused("bob\xF3\xA0\x81\x81", "U+E0041 TAG LATIN CAPITAL LETTER A", "at byte 3");
    assert_refused("b\xE2\x80\x8D"
                   "ob",
                   "U+200D ZERO WIDTH JOINER", NULL);
    assert_refused("\xE3\x85\xA4"
                   "bob",
                   "U+3164 HANGUL FILLER", NULL);
    assert_refused("bo\xC2\xA0"
                   "b",
                   "a space other than U+0020, U+00A0 NO-BREAK SPACE", "at byte 2");
    assert_refused("bob\xE3\x80\x80", "U+3000 IDEOGRAPHIC SPACE", NULL);
    assert_refused("bob\xEE\x80\x80", "a private-use character, U+E000", NULL);
    assert_refused("bob\xCD\xB8", "an unassigned code point, U+0378", NULL);
}

static void test_suspicious_names_are_refused(void **state)
{
    (void)state;
    /* Latin and Cyrillic in one name: what "bоb" is. */
    assert_refused("b\xD0\xBE"
                   "b",
                   "mixes scripts", "(Latin, Cyrillic)");
    assert_refused("p\xD0\xB0ypal", "mixes scripts", "Cyrillic");
    assert_refused("\xCE\xB1"
                   "bc",
                   "mixes scripts", "Greek"); /* U+03B1 GREEK SMALL LETTER ALPHA */
    assert_refused("1\xD9\xA1", "digits of different number systems", NULL); /* 1, U+0661 */
    assert_refused("i\xCC\x87", "a combining mark that the letter before it hides", NULL);
    assert_refused("a\xCC\x81\xCC\x81", "a combining mark repeated", NULL);
    /* One script, Latin with Han, spaces, punctuation and accents are names. */
    assert_allowed("bob");
    assert_allowed("good client");
    assert_allowed("bot:counter");
    assert_allowed("Jos\xC3\xA9");
    assert_allowed("\xC5\x81ukasz");
    assert_allowed("\xD1\x95\xD1\x81\xD0\xBE\xD1\x80\xD0\xB5"); /* one script: its key is "scope" */
    assert_allowed("\xCE\x91\xCE\xBB\xCE\xAD\xCE\xBE\xCE\xB1\xCE\xBD\xCE\xB4\xCF\x81\xCE\xBF\xCF\x82");
    assert_allowed("\xE5\xB1\xB1\xE7\x94\xB0\xE5\xA4\xAA\xE9\x83\x8E");      /* 山田太郎 */
    assert_allowed("\xE5\xB1\xB1\xE7\x94\xB0Taro");                          /* 山田Taro */
    assert_allowed("\xE3\x82\xBF\xE3\x83\xAD\xE3\x82\xA6");                  /* タロウ */
    assert_allowed("\xD9\x85\xD8\xAD\xD9\x85\xD8\xAF");                      /* Arabic */
}

static void test_quote(void **state)
{
    (void)state;
    char q[DB_NAME_QUOTED_MAX];
    assert_string_equal(db_name_quote("bob", q, sizeof q), "\"bob\"");
    assert_string_equal(db_name_quote("b\xD0\xBE"
                                      "b",
                                      q, sizeof q),
                        "\"b\\u{043E}b\"");
    assert_string_equal(db_name_quote("bob\xE2\x80\x8B", q, sizeof q), "\"bob\\u{200B}\"");
    assert_string_equal(db_name_quote("say \"hi\" \\o/", q, sizeof q), "\"say \\\"hi\\\" \\\\o/\"");
    assert_string_equal(db_name_quote("a\xFF"
                                      "b\x1B",
                                      q, sizeof q),
                        "\"a\\xFFb\\u{001B}\"");
    assert_string_equal(db_name_quote("bob\xF3\xA0\x81\x81", q, sizeof q), "\"bob\\u{E0041}\"");
    /* Too small: cut whole, with "..." and the closing quote. */
    char small[12];
    assert_string_equal(db_name_quote("abcdefghijkl", small, sizeof small), "\"abcdef...\"");
    assert_string_equal(db_name_quote("\xD0\xBE\xD0\xBE\xD0\xBE", small, sizeof small), "\"...\"");
    /* The worst name of 24 bytes fits the message buffer. */
    char worst[25] = "";
    for (int i = 0; i < 12; i++)
        strcat(worst, "\xD0\xBE");
    db_name_quote(worst, q, sizeof q);
    assert_int_equal(strlen(q), 2 + 12 * 8);
}

static void test_key_limits(void **state)
{
    (void)state;
    Err e;
    assert_int_equal(db_name_keys(names, "a\xFF", &ka, &e), ERR_INVALID);
    /* U+FDFA grows to 18 characters under NFKC: eight of them still fit. */
    char grows[32] = "";
    for (int i = 0; i < 8; i++)
        strcat(grows, "\xEF\xB7\xBA");
    assert_int_equal(db_name_keys(names, grows, &ka, &e), 0);
    assert_true(strlen(ka.fold) > 100 && strlen(ka.shape) > 100);
    assert_non_null(strstr(db_names_version(names), "ICU "));
    assert_non_null(strstr(db_names_version(names), "Unicode "));
}

/* common/base/text.c keeps its own table of Unicode's default-ignorable code
 * points (common/ does not link ICU); it must say what ICU's property says,
 * for every code point, or the log would print a look-alike plain. */
static void test_ignorable_table_is_icus(void **state)
{
    (void)state;
    int differ = 0;
    for (unsigned cp = 0; cp <= 0x10FFFF; cp++) {
        int icu = u_hasBinaryProperty((UChar32)cp, UCHAR_DEFAULT_IGNORABLE_CODE_POINT) ? 1 : 0;
        if (icu != text_default_ignorable(cp)) {
            if (differ++ < 8)
                print_error("U+%04X: ICU says %d, text_default_ignorable %d\n", cp, icu,
                            text_default_ignorable(cp));
        }
    }
    assert_int_equal(differ, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lookalikes_of_bob),
        cmocka_unit_test(test_tr39_examples),
        cmocka_unit_test(test_invisible_characters_are_refused),
        cmocka_unit_test(test_suspicious_names_are_refused),
        cmocka_unit_test(test_quote),
        cmocka_unit_test(test_key_limits),
        cmocka_unit_test(test_ignorable_table_is_icus),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
