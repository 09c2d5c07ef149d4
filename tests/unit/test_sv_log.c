/* test_sv_log: fightd's log lines. Escaping (every control, every byte that is
 * not UTF-8, the bidirectional controls; printable UTF-8 kept; escapes never
 * cut in half) and metering (per address and global buckets, notices never
 * suppressed), written to a real file and read back. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "sv_log.h"
#include "text.h"

#include <stdio.h>
#include <string.h>

static const char *escaped(const char *in, size_t len)
{
    static char out[1024];
    sv_log_escape(in, len, out, sizeof out);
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
            size_t n = sv_log_escape(in, sizeof in, out, sizeof out);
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
    size_t n = sv_log_escape("\x01\x01\x01\x01\x01\x01", 6, out, sizeof out);
    assert_string_equal(out, "\\x01\\x01...");
    assert_int_equal(n, 11);
    n = sv_log_escape("short", 5, out, sizeof out);
    assert_string_equal(out, "short");
    n = sv_log_escape("exactly 8!", 10, out, 11);
    assert_string_equal(out, "exactly...");
    (void)n;
}

static void test_metering(void **state)
{
    (void)state;
    char path[512];
    test_tmp_path(path, sizeof path, "svlog.log");
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    static SvLog log;
    sv_log_init(&log, f, 2, 5); /* 2 lines/s per address (burst 20), 5/s in all (burst 25) */
    SvAddr a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    double t = 100.0;
    int wrote_a = 0, wrote_b = 0;
    for (int i = 0; i < 100; i++)
        wrote_a += sv_log_line(&log, &a, "10.0.0.1:1", "from a", t);
    assert_int_equal(wrote_a, 2 * SV_LOG_ADDR_BURST_S);
    assert_int_equal(a.log_lost, 100 - wrote_a);
    /* b has its own budget, but the global one runs out first. */
    for (int i = 0; i < 100; i++)
        wrote_b += sv_log_line(&log, &b, "10.0.0.2:1", "from b", t);
    assert_int_equal(wrote_b, 5 * SV_LOG_GLOBAL_BURST_S - wrote_a);
    assert_int_equal(log.lost, 200 - wrote_a - wrote_b);
    assert_int_equal(sv_log_line(&log, NULL, NULL, "global", t), 0);
    sv_log_notice(&log, NULL, "a notice always gets through");
    /* A second later each bucket has refilled by its rate. */
    t += 1.0;
    wrote_a = 0;
    for (int i = 0; i < 10; i++)
        wrote_a += sv_log_line(&log, &a, "10.0.0.1:1", "from a", t);
    assert_int_equal(wrote_a, 2);
    fclose(f);
    assert_int_equal(test_count_lines(path, NULL), log.written);
    assert_int_equal(test_count_lines(path, "from a"), 2 * SV_LOG_ADDR_BURST_S + 2);
    assert_int_equal(test_count_lines(path, "a notice"), 1);
    assert_int_equal(test_count_lines(path, "Z 10.0.0.2:1 from b"), wrote_b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_escape),
        cmocka_unit_test(test_escape_everything),
        cmocka_unit_test(test_escape_cap),
        cmocka_unit_test(test_metering),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
