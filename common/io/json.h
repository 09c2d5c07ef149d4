/* json: cJSON with the strictness and the messages our file formats need.
 *
 * Every message names the source, the line and the key path of what is wrong,
 * "attack.json:12: end.hand[0]: 410 is outside [-90, 90]". Paths are keys joined
 * by '.', array elements as [i]. cJSON keeps duplicate keys and reads only the
 * first; json_check_keys rejects them, and keys not in the allowed list.
 * Returned cJSON trees are freed with cJSON_Delete (allocated through mem).
 */
#ifndef FIGHT_JSON_H
#define FIGHT_JSON_H

#include "base/err.h"
#include "sim/vec3.h"

#include <cjson/cJSON.h>
#include <stddef.h>

#define JSON_MAX_TEXT (1u << 20) /* bytes; larger documents are refused */
#define JSON_MAX_DEPTH 32
#define JSON_PATH_MAX 128

/* The document being checked, for locating errors. */
typedef struct JsonDoc {
    const char *text;
    size_t len;
    const char *source; /* file name or "stdin" or "message" */
    cJSON *root;
} JsonDoc;

/* Parses text (need not be zero-terminated). A syntax error gives ERR_INVALID
 * and "source:line:col: ...". On success doc->root must be released with
 * json_doc_free. */
int json_doc_parse(JsonDoc *doc, const char *text, size_t len, const char *source, Err *e);
void json_doc_free(JsonDoc *doc);

/* 1-based line where the value at path starts, or 0 if there is none;
 * _nth counts repeats of the same path (a duplicated key) from 0. */
int json_line_of(const char *text, size_t len, const char *path);
int json_line_of_nth(const char *text, size_t len, const char *path, int nth);

/* Records "source:line: path: message" (line omitted when unknown). Returns code. */
int json_fail(const JsonDoc *doc, const char *path, Err *e, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* obj must be an object whose keys are all in allowed (NULL-terminated), none
 * repeated, and every key in required (NULL-terminated, may be NULL) present. */
int json_check_object(const JsonDoc *doc, const cJSON *obj, const char *path,
                      const char *const *allowed, const char *const *required, Err *e);

/* Child path helpers: "a" + "b" -> "a.b"; "a" + 2 -> "a[2]". */
void json_path_key(char *out, const char *path, const char *key);
void json_path_index(char *out, const char *path, int index);

/* A finite number (ERR_INVALID if not a number, ERR_RANGE if not finite). */
int json_get_number(const JsonDoc *doc, const cJSON *item, const char *path, double *out, Err *e);
/* An array of exactly three finite numbers. */
int json_get_vec3(const JsonDoc *doc, const cJSON *item, const char *path, Vec3 *out, Err *e);
/* A string of at most max_bytes bytes, copied with its zero into out. */
int json_get_string(const JsonDoc *doc, const cJSON *item, const char *path, char *out,
                    size_t max_bytes, Err *e);

/* The document's top-level "format" is the string expected, else ERR_VERSION
 * (or ERR_INVALID when it is not a string). */
int json_check_format(const JsonDoc *doc, const char *expected, Err *e);

/* The shortest decimal form of v that reads back as the same float ("0.3", not
 * "0.30000001192092896"); buf holds at least JSON_FLOAT_MAX bytes. */
#define JSON_FLOAT_MAX 32
const char *json_format_float(char *buf, float v);
/* Adds v under key to obj in that shortest form; 0 or ERR_NOMEM. */
int json_add_float(cJSON *obj, const char *key, float v);

/* Reads a whole file (at most JSON_MAX_TEXT bytes; file_read) into a mem_alloc'd,
 * zero-terminated buffer. */
int json_read_file(const char *path, char **text, size_t *len, Err *e);

#endif
