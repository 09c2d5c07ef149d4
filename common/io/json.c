/* json: strict reading helpers over cJSON and error location (see json.h). */
#include "io/json.h"

#include "base/file.h"
#include "base/mem.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mem_init(void)
{
    cJSON_Hooks hooks = {mem_alloc, mem_free};
    cJSON_InitHooks(&hooks);
}

static void json_line_col(const char *text, size_t upto, int *line, int *col)
{
    int l = 1, c = 1;
    for (size_t i = 0; i < upto; i++) {
        if (text[i] == '\n') {
            l++;
            c = 1;
        } else {
            c++;
        }
    }
    *line = l;
    *col = c;
}

static int json_refuse_nul(const JsonDoc *doc, const char *nul, Err *e);

int json_doc_parse(JsonDoc *doc, const char *text, size_t len, const char *source, Err *e)
{
    memset(doc, 0, sizeof *doc);
    doc->text = text;
    doc->len = len;
    doc->source = source;
    if (len > JSON_MAX_TEXT)
        return err_set(e, ERR_LIMIT, "%s: %zu bytes is over the limit of %u", source, len,
                       JSON_MAX_TEXT);
    /* Before cJSON, a walk of the raw text: JSON allows no raw control
     * characters (cJSON would take them as whitespace; a zero byte would also
     * cut the text short), nesting has our limit (cJSON's is 1000, and past it
     * it only says "syntax error"), and a \u0000 escape is noted: cJSON
     * decodes it into a zero that ends the string there, "a\u0000b" read as
     * "a", so it is refused below by the path of the string that holds it. */
    int depth = 0, in_string = 0, escaped = 0;
    const char *nul = NULL;
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)text[i];
        int line, col;
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
            json_line_col(text, i, &line, &col);
            return err_set(e, ERR_INVALID, "%s:%d:%d: control character 0x%02x is not allowed",
                           source, line, col, c);
        }
        if (escaped) {
            escaped = 0;
            if (c == 'u' && !nul && len - i > 4 && memcmp(text + i + 1, "0000", 4) == 0)
                nul = text + i - 1;
        } else if (in_string) {
            escaped = c == '\\';
            in_string = c != '"';
        } else if (c == '"') {
            in_string = 1;
        } else if (c == '[' || c == '{') {
            if (++depth > JSON_MAX_DEPTH) {
                json_line_col(text, i, &line, &col);
                return err_set(e, ERR_LIMIT,
                               "%s:%d:%d: JSON nests deeper than the limit of %d arrays and objects",
                               source, line, col, JSON_MAX_DEPTH);
            }
        } else if (c == ']' || c == '}') {
            depth--;
        }
    }
    mem_init();
    const char *end = NULL;
    doc->root = cJSON_ParseWithLengthOpts(text, len, &end, 0);
    if (!doc->root) {
        size_t at = end && end >= text && end <= text + len ? (size_t)(end - text) : 0;
        /* cJSON reports the position where it gave up; past the end means the
         * document stopped early. */
        int line, col;
        json_line_col(text, at, &line, &col);
        /* Nothing but whitespace after where cJSON stopped: the document is cut
         * short, which deserves a plainer message than a syntax error. */
        size_t rest = at < len ? at + 1 : len;
        while (rest < len && (text[rest] == ' ' || text[rest] == '\t' || text[rest] == '\r' ||
                              text[rest] == '\n'))
            rest++;
        if (rest >= len) {
            json_line_col(text, len, &line, &col);
            return err_set(e, ERR_INVALID,
                           "%s:%d:%d: JSON ends early (missing a value, '}' or ']')", source, line,
                           col);
        }
        /* text need not be zero-terminated: quote at most what is left. */
        int shown = len - at < 12 ? (int)(len - at) : 12;
        return err_set(e, ERR_INVALID, "%s:%d:%d: JSON syntax error near '%.*s'", source, line, col,
                       shown, text + at);
    }
    /* Anything but whitespace after the value is an error. */
    size_t at = (size_t)(end - text);
    while (at < len &&
           (text[at] == ' ' || text[at] == '\t' || text[at] == '\r' || text[at] == '\n'))
        at++;
    if (at < len) {
        int line, col;
        json_line_col(text, at, &line, &col);
        cJSON_Delete(doc->root);
        doc->root = NULL;
        return err_set(e, ERR_INVALID, "%s:%d:%d: unexpected text after the JSON value", source,
                       line, col);
    }
    if (nul) {
        int rc = json_refuse_nul(doc, nul, e);
        cJSON_Delete(doc->root);
        doc->root = NULL;
        return rc;
    }
    return ERR_OK;
}

void json_doc_free(JsonDoc *doc)
{
    if (doc->root)
        cJSON_Delete(doc->root);
    doc->root = NULL;
}

/* A scanner over text that cJSON has already accepted: it only has to follow the
 * structure, track lines, and spot the moment the wanted path begins, or the
 * string (a key or a value) that holds the byte nul. */
typedef struct JsonScan {
    const char *p, *end;
    int line;
    const char *want; /* NULL: looking for nul */
    int skip;         /* matches of want to pass over before the one we report */
    int found;
    int depth; /* arrays and objects open */
    const char *nul;
    int nul_in_key;
    char nul_path[JSON_PATH_MAX]; /* the value's path, or the object's for a key */
} JsonScan;

static void json_scan_ws(JsonScan *s)
{
    while (s->p < s->end && (*s->p == ' ' || *s->p == '\t' || *s->p == '\r' || *s->p == '\n')) {
        if (*s->p == '\n')
            s->line++;
        s->p++;
    }
}

/* Copies the string's raw bytes (escapes left as they are) into out. */
static void json_scan_string(JsonScan *s, char *out, size_t out_size)
{
    size_t n = 0;
    s->p++; /* opening quote */
    while (s->p < s->end && *s->p != '"') {
        if (*s->p == '\\' && s->p + 1 < s->end) {
            if (out && n + 1 < out_size)
                out[n++] = *s->p;
            s->p++;
        }
        if (out && n + 1 < out_size)
            out[n++] = *s->p;
        s->p++;
    }
    if (s->p < s->end)
        s->p++;
    if (out)
        out[n] = '\0';
}

/* After a string that began at start: 1 (and found) if it holds nul. */
static int json_scan_holds_nul(JsonScan *s, const char *start, const char *path, int in_key)
{
    if (!s->nul || s->nul < start || s->nul >= s->p)
        return 0;
    s->found = s->line; /* a string holds no newline */
    s->nul_in_key = in_key;
    snprintf(s->nul_path, sizeof s->nul_path, "%s", path);
    return 1;
}

static void json_scan_value(JsonScan *s, const char *path)
{
    json_scan_ws(s);
    if (s->found || s->p >= s->end)
        return;
    if (s->want && strcmp(path, s->want) == 0 && s->skip-- == 0) {
        s->found = s->line;
        return;
    }
    char child[JSON_PATH_MAX];
    if (*s->p == '{' || *s->p == '[') {
        if (++s->depth > JSON_MAX_DEPTH) {
            s->p = s->end;
            return;
        }
        char close = *s->p == '{' ? '}' : ']';
        s->p++;
        for (int i = 0;; i++) {
            json_scan_ws(s);
            if (s->p >= s->end || *s->p == close)
                break;
            const char *before = s->p;
            if (close == '}') {
                char key[JSON_PATH_MAX];
                json_scan_string(s, key, sizeof key);
                if (json_scan_holds_nul(s, before, path, 1))
                    return;
                json_scan_ws(s);
                if (s->p < s->end && *s->p == ':')
                    s->p++;
                json_path_key(child, path, key);
            } else {
                json_path_index(child, path, i);
            }
            json_scan_value(s, child);
            if (s->found)
                return;
            json_scan_ws(s);
            if (s->p < s->end && *s->p == ',')
                s->p++;
            if (s->p == before)
                break; /* not JSON after all: give up rather than spin */
        }
        if (s->p < s->end)
            s->p++;
        s->depth--;
    } else if (*s->p == '"') {
        const char *start = s->p;
        json_scan_string(s, NULL, 0);
        json_scan_holds_nul(s, start, path, 0);
    } else {
        while (s->p < s->end && !strchr(",]} \t\r\n", *s->p))
            s->p++;
    }
}

int json_line_of_nth(const char *text, size_t len, const char *path, int nth)
{
    JsonScan s = {.p = text, .end = text + len, .line = 1, .want = path, .skip = nth};
    json_scan_value(&s, "");
    return s.found;
}

int json_line_of(const char *text, size_t len, const char *path)
{
    return json_line_of_nth(text, len, path, 0);
}

/* A document cJSON accepted with a \u0000 escape at nul: refused by the path
 * of the string that holds it. */
static int json_refuse_nul(const JsonDoc *doc, const char *nul, Err *e)
{
    JsonScan s = {.p = doc->text, .end = doc->text + doc->len, .line = 1, .nul = nul};
    json_scan_value(&s, "");
    char what[JSON_PATH_MAX + 16];
    snprintf(what, sizeof what, "%s: %s", s.nul_path[0] ? s.nul_path : "(top level)",
             s.nul_in_key ? "a key " : "");
    char line[16] = "";
    if (s.found > 0)
        snprintf(line, sizeof line, ":%d", s.found);
    return err_set(e, ERR_INVALID,
                   "%s%s: %scontains U+0000 (a NUL character, \\u0000), which no string here "
                   "can hold",
                   doc->source, line, what);
}

static int json_fail_at(const JsonDoc *doc, const char *path, int nth, Err *e, int code,
                        const char *what)
{
    int line = doc->text ? json_line_of_nth(doc->text, doc->len, path, nth) : 0;
    const char *p = path[0] ? path : "(top level)";
    if (line > 0)
        return err_set(e, code, "%s:%d: %s: %s", doc->source, line, p, what);
    return err_set(e, code, "%s: %s: %s", doc->source, p, what);
}

int json_fail(const JsonDoc *doc, const char *path, Err *e, int code, const char *fmt, ...)
{
    if (!e)
        return code;
    char what[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return json_fail_at(doc, path, 0, e, code, what);
}

/* Paths longer than JSON_PATH_MAX are cut short; they only ever name things in
 * messages. */
void json_path_key(char *out, const char *path, const char *key)
{
    int n = path[0] ? snprintf(out, JSON_PATH_MAX, "%s.%s", path, key)
                    : snprintf(out, JSON_PATH_MAX, "%s", key);
    if (n < 0)
        out[0] = '\0';
}

void json_path_index(char *out, const char *path, int index)
{
    if (snprintf(out, JSON_PATH_MAX, "%s[%d]", path, index) < 0)
        out[0] = '\0';
}

static const char *json_type_name(const cJSON *item)
{
    if (cJSON_IsObject(item))
        return "an object";
    if (cJSON_IsArray(item))
        return "an array";
    if (cJSON_IsString(item))
        return "a string";
    if (cJSON_IsNumber(item))
        return "a number";
    if (cJSON_IsBool(item))
        return "a boolean";
    if (cJSON_IsNull(item))
        return "null";
    return "not a value";
}

static int json_in_list(const char *key, const char *const *list)
{
    for (; list && *list; list++)
        if (strcmp(key, *list) == 0)
            return 1;
    return 0;
}

int json_check_object(const JsonDoc *doc, const cJSON *obj, const char *path,
                      const char *const *allowed, const char *const *required, Err *e)
{
    if (!cJSON_IsObject(obj))
        return json_fail(doc, path, e, ERR_INVALID, "expected an object, found %s",
                         json_type_name(obj));
    char child[JSON_PATH_MAX];
    for (const cJSON *it = obj->child; it; it = it->next) {
        json_path_key(child, path, it->string);
        if (!json_in_list(it->string, allowed)) {
            char list[256] = "";
            for (const char *const *a = allowed; a && *a; a++) {
                size_t used = strlen(list);
                snprintf(list + used, sizeof list - used, "%s%s", used ? ", " : "", *a);
            }
            return json_fail(doc, child, e, ERR_INVALID, "unknown key (expected one of: %s)", list);
        }
        int earlier = 0;
        for (const cJSON *prev = obj->child; prev != it; prev = prev->next)
            earlier += strcmp(prev->string, it->string) == 0;
        if (earlier)
            return e ? json_fail_at(doc, child, earlier, e, ERR_INVALID, "key appears twice")
                     : ERR_INVALID;
    }
    for (; required && *required; required++) {
        if (!cJSON_GetObjectItemCaseSensitive(obj, *required))
            return json_fail(doc, path, e, ERR_INVALID, "missing key \"%s\"", *required);
    }
    return ERR_OK;
}

int json_get_number(const JsonDoc *doc, const cJSON *item, const char *path, double *out, Err *e)
{
    if (!cJSON_IsNumber(item))
        return json_fail(doc, path, e, ERR_INVALID, "expected a number, found %s",
                         json_type_name(item));
    if (!isfinite(item->valuedouble) || fabs(item->valuedouble) > 3.0e38)
        return json_fail(doc, path, e, ERR_RANGE, "number is not finite in single precision");
    *out = item->valuedouble;
    return ERR_OK;
}

int json_get_vec3(const JsonDoc *doc, const cJSON *item, const char *path, Vec3 *out, Err *e)
{
    if (!cJSON_IsArray(item))
        return json_fail(doc, path, e, ERR_INVALID, "expected an array [x, y, z], found %s",
                         json_type_name(item));
    int n = cJSON_GetArraySize(item);
    if (n != 3)
        return json_fail(doc, path, e, ERR_INVALID, "expected 3 numbers [x, y, z], found %d", n);
    float v[3];
    char child[JSON_PATH_MAX];
    int i = 0;
    for (const cJSON *it = item->child; it; it = it->next, i++) {
        double d;
        json_path_index(child, path, i);
        int rc = json_get_number(doc, it, child, &d, e);
        if (rc)
            return rc;
        v[i] = (float)d + 0.0f; /* -0 becomes 0: one spelling per value */
    }
    *out = vec3_make(v[0], v[1], v[2]);
    return ERR_OK;
}

int json_get_string(const JsonDoc *doc, const cJSON *item, const char *path, char *out,
                    size_t max_bytes, Err *e)
{
    if (!cJSON_IsString(item))
        return json_fail(doc, path, e, ERR_INVALID, "expected a string, found %s",
                         json_type_name(item));
    size_t len = strlen(item->valuestring);
    if (len > max_bytes)
        return json_fail(doc, path, e, ERR_LIMIT, "%zu bytes is longer than the limit of %zu", len,
                         max_bytes);
    memcpy(out, item->valuestring, len + 1);
    return ERR_OK;
}

int json_read_file(const char *path, char **text, size_t *len, Err *e)
{
    return file_read(path, JSON_MAX_TEXT, text, len, e);
}

int json_check_format(const JsonDoc *doc, const char *expected, Err *e)
{
    char got[64];
    int rc = json_get_string(doc, cJSON_GetObjectItemCaseSensitive(doc->root, "format"), "format",
                             got, sizeof got - 1, e);
    if (rc)
        return rc;
    if (strcmp(got, expected) != 0)
        return json_fail(doc, "format", e, ERR_VERSION, "\"%s\" is not \"%s\"", got, expected);
    return ERR_OK;
}

const char *json_format_float(char *buf, float v)
{
    if (!isfinite(v)) {
        snprintf(buf, JSON_FLOAT_MAX, "null");
        return buf;
    }
    /* Fixed notation with the fewest decimals that read back exactly, where
     * that is short; otherwise the fewest significant digits. */
    float mag = fabsf(v);
    if (mag == 0.0f || (mag >= 1e-4f && mag < 1e9f)) {
        for (int decimals = 0; decimals <= 12; decimals++) {
            snprintf(buf, JSON_FLOAT_MAX, "%.*f", decimals, (double)v);
            if (strtof(buf, NULL) == v)
                goto done;
        }
    }
    for (int digits = 1; digits <= 9; digits++) {
        snprintf(buf, JSON_FLOAT_MAX, "%.*g", digits, (double)v);
        if (strtof(buf, NULL) == v)
            break;
    }
done:
    if (strcmp(buf, "-0") == 0)
        snprintf(buf, JSON_FLOAT_MAX, "0");
    return buf;
}

int json_add_float(cJSON *obj, const char *key, float v)
{
    char buf[JSON_FLOAT_MAX];
    return cJSON_AddRawToObject(obj, key, json_format_float(buf, v)) ? ERR_OK : ERR_NOMEM;
}
