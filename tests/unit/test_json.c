/* test_json: the strict JSON helpers: locating a key path's line, object
 * checks, numbers, and the shortest exact float form. */
#include "test_util.h"

#include "base/file.h"
#include "base/mem.h"

static const char *const DOC = "{\n"
                               "  \"a\": 1,\n"
                               "  \"b\": { \"c\": [10,\n"
                               "    20, { \"d\": \"x\\\"y\" }] },\n"
                               "  \"e\": \"}{][\",\n"
                               "  \"a\": 2\n"
                               "}\n";

static void test_line_of(void **state)
{
    (void)state;
    size_t n = strlen(DOC);
    assert_int_equal(json_line_of(DOC, n, ""), 1);
    assert_int_equal(json_line_of(DOC, n, "a"), 2);
    assert_int_equal(json_line_of_nth(DOC, n, "a", 1), 6);
    assert_int_equal(json_line_of_nth(DOC, n, "a", 2), 0);
    assert_int_equal(json_line_of(DOC, n, "b.c"), 3);
    assert_int_equal(json_line_of(DOC, n, "b.c[0]"), 3);
    assert_int_equal(json_line_of(DOC, n, "b.c[1]"), 4);
    assert_int_equal(json_line_of(DOC, n, "b.c[2].d"), 4);
    /* Brackets inside strings are not structure. */
    assert_int_equal(json_line_of(DOC, n, "e"), 5);
    assert_int_equal(json_line_of(DOC, n, "nope"), 0);
    /* Not JSON at all: no answer, and no hang. */
    assert_int_equal(json_line_of("[[[[,,,:::", 10, "x"), 0);
    assert_int_equal(json_line_of("{\"a\" \"b\" }", 10, "z"), 0);
}

static void test_doc_and_objects(void **state)
{
    (void)state;
    JsonDoc doc;
    Err e;
    assert_int_equal(json_doc_parse(&doc, DOC, strlen(DOC), "doc.json", &e), 0);
    static const char *const allowed[] = {"a", "b", "e", NULL};
    static const char *const required[] = {"a", "b", NULL};
    assert_int_equal(json_check_object(&doc, doc.root, "", allowed, required, &e), ERR_INVALID);
    assert_string_equal(e.msg, "doc.json:6: a: key appears twice");
    static const char *const fewer[] = {"a", NULL};
    assert_int_equal(json_check_object(&doc, doc.root, "", fewer, NULL, &e), ERR_INVALID);
    assert_string_equal(e.msg, "doc.json:3: b: unknown key (expected one of: a)");
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(doc.root, "b");
    static const char *const need_z[] = {"z", NULL};
    static const char *const c_only[] = {"c", NULL};
    assert_int_equal(json_check_object(&doc, b, "b", c_only, need_z, &e), ERR_INVALID);
    assert_string_equal(e.msg, "doc.json:3: b: missing key \"z\"");
    Vec3 v;
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(b, "c");
    assert_int_equal(json_get_vec3(&doc, c, "b.c", &v, &e), ERR_INVALID);
    assert_string_equal(e.msg, "doc.json:4: b.c[2]: expected a number, found an object");
    char s[8];
    assert_int_equal(
        json_get_string(&doc, cJSON_GetObjectItemCaseSensitive(doc.root, "e"), "e", s, 3, &e),
        ERR_LIMIT);
    assert_int_equal(
        json_get_string(&doc, cJSON_GetObjectItemCaseSensitive(doc.root, "e"), "e", s, 4, &e), 0);
    assert_string_equal(s, "}{][");
    json_doc_free(&doc);
    assert_int_equal(json_doc_parse(&doc, "{\"a\":1}\0", 8, "z.json", &e), ERR_INVALID);
    assert_string_equal(e.msg, "z.json:1:8: control character 0x00 is not allowed");
    assert_int_equal(json_doc_parse(&doc, "{\"a\":", 5, "t.json", &e), ERR_INVALID);
    assert_string_equal(e.msg, "t.json:1:6: JSON ends early (missing a value, '}' or ']')");
    assert_int_equal(mem_live(), 0);
}

static int parse(const char *text, Err *e)
{
    JsonDoc doc;
    int rc = json_doc_parse(&doc, text, strlen(text), "n.json", e);
    json_doc_free(&doc);
    return rc;
}

/* cJSON decodes \u0000 into a zero that ends its copy of the string there
 * ("a\u0000b" read as "a"): every string that holds one, key or value, is
 * refused by its path and line. */
static void test_nul_escape(void **state)
{
    (void)state;
    Err e;
    assert_int_equal(parse("{\n  \"a\": 1,\n  \"name\": \"a\\u0000b\"\n}", &e), ERR_INVALID);
    assert_string_equal(e.msg, "n.json:3: name: contains U+0000 (a NUL character, \\u0000), which "
                               "no string here can hold");
    assert_int_equal(parse("{\"b\": {\"c\": [\"x\",\n \"\\u0000\"]}}", &e), ERR_INVALID);
    assert_string_equal(e.msg, "n.json:2: b.c[1]: contains U+0000 (a NUL character, \\u0000), "
                               "which no string here can hold");
    assert_int_equal(parse("{\"k\\u0000\": 1}", &e), ERR_INVALID);
    assert_string_equal(e.msg, "n.json:1: (top level): a key contains U+0000 (a NUL character, "
                               "\\u0000), which no string here can hold");
    assert_int_equal(parse("\"\\u0000\"", &e), ERR_INVALID);
    assert_string_equal(e.msg, "n.json:1: (top level): contains U+0000 (a NUL character, "
                               "\\u0000), which no string here can hold");
    /* Text that only looks like the escape, and other escapes, are fine. */
    assert_int_equal(parse("{\"a\": \"x\\\\u0000\", \"b\": \"\\u0001 \\u1000 u0000\"}", &e), 0);
    assert_int_equal(parse("[\"\\\\\", \"\\u00000\"]", &e), ERR_INVALID);
    assert_non_null(strstr(e.msg, "n.json:1: [1]: contains U+0000"));
    assert_int_equal(mem_live(), 0);
}

/* Nesting has a limit of its own, said as such (cJSON's, 1000, only gave
 * "syntax error near '[[[['"). */
static void test_nesting_limit(void **state)
{
    (void)state;
    char text[4 * JSON_MAX_DEPTH + 64];
    size_t n = 0;
    for (int i = 0; i < JSON_MAX_DEPTH; i++) {
        if (i % 2)
            text[n++] = '[';
        else
            n += (size_t)sprintf(text + n, "{\"k\":");
    }
    text[n++] = '7';
    for (int i = JSON_MAX_DEPTH - 1; i >= 0; i--)
        text[n++] = i % 2 ? ']' : '}';
    text[n] = '\0';
    Err e;
    JsonDoc doc;
    /* At the limit: it parses, and the innermost value is still located. */
    assert_int_equal(json_doc_parse(&doc, text, n, "d.json", &e), 0);
    json_doc_free(&doc);
    char path[JSON_PATH_MAX] = "";
    for (int i = 0; i < JSON_MAX_DEPTH; i++)
        strcat(path, i == 0 ? "k" : i % 2 ? "[0]" : ".k");
    assert_int_equal(json_line_of(text, n, path), 1);
    /* One more: refused by name, where it happens. */
    char deeper[JSON_MAX_DEPTH + 8];
    memset(deeper, '[', JSON_MAX_DEPTH + 1);
    strcpy(deeper + JSON_MAX_DEPTH + 1, "1");
    assert_int_equal(parse(deeper, &e), ERR_LIMIT);
    assert_string_equal(e.msg, "n.json:1:33: JSON nests deeper than the limit of 32 arrays and "
                               "objects");
    /* On a later line: the line and column of the bracket past the limit. */
    char later[JSON_MAX_DEPTH + 16];
    strcpy(later, "{\"a\":\n ");
    memset(later + 7, '[', JSON_MAX_DEPTH);
    later[7 + JSON_MAX_DEPTH] = '\0';
    assert_int_equal(parse(later, &e), ERR_LIMIT);
    assert_non_null(strstr(e.msg, "n.json:2:33: JSON nests deeper"));
    /* Brackets in strings are not nesting. */
    char quoted[JSON_MAX_DEPTH + 8];
    quoted[0] = '"';
    memset(quoted + 1, '[', JSON_MAX_DEPTH + 1);
    strcpy(quoted + JSON_MAX_DEPTH + 2, "\"");
    assert_int_equal(parse(quoted, &e), 0);
    assert_int_equal(mem_live(), 0);
}

static void test_format_float(void **state)
{
    (void)state;
    char buf[JSON_FLOAT_MAX];
    assert_string_equal(json_format_float(buf, 0.3f), "0.3");
    assert_string_equal(json_format_float(buf, 160.0f), "160");
    assert_string_equal(json_format_float(buf, -85.0f), "-85");
    assert_string_equal(json_format_float(buf, -0.0f), "0");
    assert_string_equal(json_format_float(buf, 1.45f), "1.45");
    assert_string_equal(json_format_float(buf, 1e-7f), "1e-07");
    assert_string_equal(json_format_float(buf, 3e20f), "3e+20");
    assert_string_equal(json_format_float(buf, NAN), "null");
    TestRng r;
    test_rng_seed(&r, 71);
    for (int i = 0; i < 100000; i++) {
        uint32_t bits = (uint32_t)test_rng_next(&r);
        float v;
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v))
            continue;
        json_format_float(buf, v);
        assert_true(strlen(buf) < JSON_FLOAT_MAX);
        assert_true(strtof(buf, NULL) == v);
    }
}

static void test_read_file(void **state)
{
    (void)state;
    char *text;
    size_t len;
    Err e;
    assert_int_equal(json_read_file(FIGHT_DATA_DIR "/rig/arm.json", &text, &len, &e), 0);
    assert_true(len > 100 && text[len] == '\0');
    mem_free(text);
    assert_int_equal(json_read_file("/nonexistent", &text, &len, &e), ERR_IO);
    assert_null(text);
    char path[512];
    test_tmp_path(path, sizeof path, "big.json");
    FILE *f = fopen(path, "wb");
    for (unsigned i = 0; i <= JSON_MAX_TEXT / 1024; i++) {
        char block[1024];
        memset(block, ' ', sizeof block);
        fwrite(block, 1, sizeof block, f);
    }
    fclose(f);
    assert_int_equal(json_read_file(path, &text, &len, &e), ERR_LIMIT);
    /* The limit itself: a file of exactly max bytes reads, one more does not,
     * also when the buffer has had to grow past its first size to get there. */
    const size_t sizes[] = {10, 70000};
    for (size_t k = 0; k < 2; k++) {
        size_t n = sizes[k];
        f = fopen(path, "wb");
        for (size_t i = 0; i < n; i++)
            fputc('a' + (int)(i % 26), f);
        fclose(f);
        assert_int_equal(file_read(path, n, &text, &len, &e), 0);
        assert_int_equal(len, n);
        assert_true(text[n - 1] == 'a' + (int)((n - 1) % 26) && text[n] == '\0');
        mem_free(text);
        assert_int_equal(file_read(path, n - 1, &text, &len, &e), ERR_LIMIT);
        assert_null(text);
        assert_non_null(strstr(e.msg, "larger than the limit"));
    }
    remove(path);
    assert_int_equal(mem_live(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_of),
        cmocka_unit_test(test_doc_and_objects),
        cmocka_unit_test(test_nul_escape),
        cmocka_unit_test(test_nesting_limit),
        cmocka_unit_test(test_format_float),
        cmocka_unit_test(test_read_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
