/* fm_keys: key names, the defaults, keys.conf and the input byte (see
 * fm_keys.h). */
#define _POSIX_C_SOURCE 200809L
#include "fight/fm_keys.h"

#include "base/file.h"
#include "sim/input.h"
#include "base/mem.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define FM_KEYS_FILE_MAX (64 * 1024)

static const char *const fm_action_names[FM_ACTIONS] = {
    "attack1", "attack2",  "attack3",    "attack4", "guard", "forward",
    "back",    "hitboxes", "frame_data", "camera",  "menu"};

/* Every key but the letters and digits, whose names are themselves. */
typedef struct FmKeyName {
    int code;
    const char *name, *label;
} FmKeyName;

static const FmKeyName fm_key_names[] = {
    {GLFW_KEY_SPACE, "space", "Space"},
    {GLFW_KEY_APOSTROPHE, "apostrophe", "'"},
    {GLFW_KEY_COMMA, "comma", ","},
    {GLFW_KEY_MINUS, "minus", "-"},
    {GLFW_KEY_PERIOD, "period", "."},
    {GLFW_KEY_SLASH, "slash", "/"},
    {GLFW_KEY_SEMICOLON, "semicolon", ";"},
    {GLFW_KEY_EQUAL, "equal", "="},
    {GLFW_KEY_LEFT_BRACKET, "left_bracket", "["},
    {GLFW_KEY_BACKSLASH, "backslash", "\\"},
    {GLFW_KEY_RIGHT_BRACKET, "right_bracket", "]"},
    {GLFW_KEY_GRAVE_ACCENT, "grave", "`"},
    {GLFW_KEY_ESCAPE, "escape", "Esc"},
    {GLFW_KEY_ENTER, "enter", "Enter"},
    {GLFW_KEY_TAB, "tab", "Tab"},
    {GLFW_KEY_BACKSPACE, "backspace", "Backspace"},
    {GLFW_KEY_INSERT, "insert", "Insert"},
    {GLFW_KEY_DELETE, "delete", "Delete"},
    {GLFW_KEY_RIGHT, "right", "Right"},
    {GLFW_KEY_LEFT, "left", "Left"},
    {GLFW_KEY_DOWN, "down", "Down"},
    {GLFW_KEY_UP, "up", "Up"},
    {GLFW_KEY_PAGE_UP, "page_up", "Page Up"},
    {GLFW_KEY_PAGE_DOWN, "page_down", "Page Down"},
    {GLFW_KEY_HOME, "home", "Home"},
    {GLFW_KEY_END, "end", "End"},
    {GLFW_KEY_F1, "f1", "F1"},
    {GLFW_KEY_F2, "f2", "F2"},
    {GLFW_KEY_F3, "f3", "F3"},
    {GLFW_KEY_F4, "f4", "F4"},
    {GLFW_KEY_F5, "f5", "F5"},
    {GLFW_KEY_F6, "f6", "F6"},
    {GLFW_KEY_F7, "f7", "F7"},
    {GLFW_KEY_F8, "f8", "F8"},
    {GLFW_KEY_F9, "f9", "F9"},
    {GLFW_KEY_F10, "f10", "F10"},
    {GLFW_KEY_F11, "f11", "F11"},
    {GLFW_KEY_F12, "f12", "F12"},
    {GLFW_KEY_KP_0, "kp_0", "keypad 0"},
    {GLFW_KEY_KP_1, "kp_1", "keypad 1"},
    {GLFW_KEY_KP_2, "kp_2", "keypad 2"},
    {GLFW_KEY_KP_3, "kp_3", "keypad 3"},
    {GLFW_KEY_KP_4, "kp_4", "keypad 4"},
    {GLFW_KEY_KP_5, "kp_5", "keypad 5"},
    {GLFW_KEY_KP_6, "kp_6", "keypad 6"},
    {GLFW_KEY_KP_7, "kp_7", "keypad 7"},
    {GLFW_KEY_KP_8, "kp_8", "keypad 8"},
    {GLFW_KEY_KP_9, "kp_9", "keypad 9"},
    {GLFW_KEY_KP_ENTER, "kp_enter", "keypad Enter"},
    {GLFW_KEY_LEFT_SHIFT, "left_shift", "left Shift"},
    {GLFW_KEY_LEFT_CONTROL, "left_ctrl", "left Ctrl"},
    {GLFW_KEY_LEFT_ALT, "left_alt", "left Alt"},
    {GLFW_KEY_RIGHT_SHIFT, "right_shift", "right Shift"},
    {GLFW_KEY_RIGHT_CONTROL, "right_ctrl", "right Ctrl"},
    {GLFW_KEY_RIGHT_ALT, "right_alt", "right Alt"},
    {FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, "mouse_left", "left mouse"},
    {FM_MOUSE + GLFW_MOUSE_BUTTON_RIGHT, "mouse_right", "right mouse"},
    {FM_MOUSE + GLFW_MOUSE_BUTTON_MIDDLE, "mouse_middle", "middle mouse"},
    {FM_MOUSE + GLFW_MOUSE_BUTTON_4, "mouse_4", "mouse button 4"},
    {FM_MOUSE + GLFW_MOUSE_BUTTON_5, "mouse_5", "mouse button 5"},
};
#define FM_KEY_NAMES (int)(sizeof fm_key_names / sizeof fm_key_names[0])

/* The letters' and digits' names and labels, in code order. */
static const char *const fm_alnum_name[36] = {
    "a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l", "m", "n", "o", "p", "q", "r",
    "s", "t", "u", "v", "w", "x", "y", "z", "0", "1", "2", "3", "4", "5", "6", "7", "8", "9"};
static const char *const fm_alnum_label[36] = {
    "A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P", "Q", "R",
    "S", "T", "U", "V", "W", "X", "Y", "Z", "0", "1", "2", "3", "4", "5", "6", "7", "8", "9"};

static int fm_alnum_index(int code)
{
    if (code >= GLFW_KEY_A && code <= GLFW_KEY_Z)
        return code - GLFW_KEY_A;
    if (code >= GLFW_KEY_0 && code <= GLFW_KEY_9)
        return 26 + code - GLFW_KEY_0;
    return -1;
}

const char *fm_action_name(int action)
{
    return action >= 0 && action < FM_ACTIONS ? fm_action_names[action] : NULL;
}

const char *fm_key_name(int code)
{
    int i = fm_alnum_index(code);
    if (i >= 0)
        return fm_alnum_name[i];
    for (int k = 0; k < FM_KEY_NAMES; k++)
        if (fm_key_names[k].code == code)
            return fm_key_names[k].name;
    return NULL;
}

const char *fm_key_label(int code)
{
    int i = fm_alnum_index(code);
    if (i >= 0)
        return fm_alnum_label[i];
    for (int k = 0; k < FM_KEY_NAMES; k++)
        if (fm_key_names[k].code == code)
            return fm_key_names[k].label;
    return "?";
}

int fm_key_find(const char *name)
{
    if (name[0] && !name[1]) {
        int c = tolower((unsigned char)name[0]);
        if (c >= 'a' && c <= 'z')
            return GLFW_KEY_A + (c - 'a');
        if (c >= '0' && c <= '9')
            return GLFW_KEY_0 + (c - '0');
    }
    for (int k = 0; k < FM_KEY_NAMES; k++)
        if (strcasecmp(fm_key_names[k].name, name) == 0)
            return fm_key_names[k].code;
    return 0;
}

void fm_keys_default(FmKeys *k)
{
    memset(k, 0, sizeof *k);
    static const int defaults[FM_ACTIONS][FM_KEYS_PER_ACTION] = {
        {FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, GLFW_KEY_J, GLFW_KEY_1},
        {FM_MOUSE + GLFW_MOUSE_BUTTON_RIGHT, GLFW_KEY_K, GLFW_KEY_2},
        {GLFW_KEY_L, GLFW_KEY_3, 0},
        {GLFW_KEY_SEMICOLON, GLFW_KEY_4, 0},
        {GLFW_KEY_SPACE, GLFW_KEY_LEFT_SHIFT, 0},
        {GLFW_KEY_W, GLFW_KEY_UP, 0},
        {GLFW_KEY_S, GLFW_KEY_DOWN, 0},
        {GLFW_KEY_H, 0, 0},
        {GLFW_KEY_F, 0, 0},
        {GLFW_KEY_C, 0, 0},
        {GLFW_KEY_ESCAPE, 0, 0},
    };
    memcpy(k->key, defaults, sizeof k->key);
}

static void fm_keys_error(FmKeys *k, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void fm_keys_error(FmKeys *k, const char *fmt, ...)
{
    if (k->error_count < FM_KEYS_MAX_ERRORS) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(k->error[k->error_count], sizeof k->error[0], fmt, ap);
        va_end(ap);
    }
    k->error_count++;
}

static int fm_action_find(const char *name)
{
    for (int a = 0; a < FM_ACTIONS; a++)
        if (strcmp(fm_action_names[a], name) == 0)
            return a;
    return -1;
}

/* One line's words (at most 1 + FM_KEYS_PER_ACTION + 1, to see one too
 * many); the comment cut off. */
static int fm_keys_words(char *line, char **word, int max)
{
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    int n = 0;
    for (char *p = line; *p && n < max;) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (!*p)
            break;
        word[n++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r')
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

int fm_keys_parse(FmKeys *k, const char *text, size_t len, const char *source)
{
    fm_keys_default(k);
    int set_line[FM_ACTIONS] = {0}; /* the line that set each action, 0: its defaults */
    int from_file[FM_ACTIONS][FM_KEYS_PER_ACTION] = {{0}};
    char line[FM_KEYS_LINE_MAX + 2];
    int lineno = 0;
    size_t at = 0;
    while (at < len) {
        size_t end = at;
        while (end < len && text[end] != '\n')
            end++;
        lineno++;
        size_t n = end - at;
        if (n > FM_KEYS_LINE_MAX) {
            fm_keys_error(k, "%s:%d: the line is longer than %d bytes", source, lineno,
                          FM_KEYS_LINE_MAX);
            at = end + 1;
            continue;
        }
        memcpy(line, text + at, n);
        line[n] = '\0';
        at = end + 1;
        char *word[FM_KEYS_PER_ACTION + 2];
        int words = fm_keys_words(line, word, FM_KEYS_PER_ACTION + 2);
        if (words == 0)
            continue;
        int action = fm_action_find(word[0]);
        if (action < 0) {
            fm_keys_error(k,
                          "%s:%d: \"%.40s\" is not an action (attack1 .. attack4, guard, forward, "
                          "back, hitboxes, frame_data, camera, menu)",
                          source, lineno, word[0]);
            continue;
        }
        if (set_line[action]) {
            fm_keys_error(k, "%s:%d: %s is already set on line %d", source, lineno, word[0],
                          set_line[action]);
            continue;
        }
        if (words == 1) {
            fm_keys_error(k, "%s:%d: %s: no key given (at least one, up to %d)", source, lineno,
                          word[0], FM_KEYS_PER_ACTION);
            continue;
        }
        if (words > 1 + FM_KEYS_PER_ACTION) {
            fm_keys_error(k, "%s:%d: %s: more than %d keys", source, lineno, word[0],
                          FM_KEYS_PER_ACTION);
            continue;
        }
        int codes[FM_KEYS_PER_ACTION] = {0}, ok = 1;
        for (int i = 1; i < words && ok; i++) {
            int code = fm_key_find(word[i]);
            if (!code) {
                fm_keys_error(k,
                              "%s:%d: %s: \"%.40s\" is not a key name (a-z, 0-9, space, "
                              "left_shift, mouse_left, ...: docs/fighting.md, \"Keys\")",
                              source, lineno, word[0], word[i]);
                ok = 0;
                break;
            }
            for (int j = 1; j < i && ok; j++)
                if (codes[j - 1] == code) {
                    fm_keys_error(k, "%s:%d: %s: %s is given twice", source, lineno, word[0],
                                  word[i]);
                    ok = 0;
                }
            for (int a = 0; a < FM_ACTIONS && ok; a++)
                for (int j = 0; j < FM_KEYS_PER_ACTION && ok; j++)
                    if (set_line[a] && from_file[a][j] == code) {
                        fm_keys_error(k, "%s:%d: %s: %s is already %s's (line %d)", source, lineno,
                                      word[0], word[i], fm_action_names[a], set_line[a]);
                        ok = 0;
                    }
            codes[i - 1] = code;
        }
        if (!ok)
            continue;
        set_line[action] = lineno;
        memcpy(from_file[action], codes, sizeof codes);
    }
    /* The file's lines win over the defaults of other actions. */
    for (int a = 0; a < FM_ACTIONS; a++) {
        if (set_line[a]) {
            memcpy(k->key[a], from_file[a], sizeof from_file[a]);
            continue;
        }
        int kept[FM_KEYS_PER_ACTION] = {0}, n = 0;
        for (int j = 0; j < FM_KEYS_PER_ACTION; j++) {
            int code = k->key[a][j], taken = 0;
            for (int b = 0; b < FM_ACTIONS && code; b++)
                for (int i = 0; i < FM_KEYS_PER_ACTION; i++)
                    taken |= set_line[b] && from_file[b][i] == code;
            if (code && !taken)
                kept[n++] = code;
        }
        memcpy(k->key[a], kept, sizeof kept);
        if (n == 0)
            fm_keys_error(k,
                          "%s: %s has no key left (the file gave its keys to other actions): "
                          "give it one",
                          source, fm_action_names[a]);
    }
    return k->error_count;
}

int fm_keys_load(FmKeys *k, const char *path, Err *e)
{
    char file[PATH_MAX_LEN];
    fm_keys_default(k);
    if (!path) {
        char dir[PATH_MAX_LEN];
        if (path_user_dir(PATH_CONFIG, "fight", 0, dir, sizeof dir, NULL))
            return ERR_OK; /* no home for a config: the defaults */
        if (snprintf(file, sizeof file, "%s/%s", dir, FM_KEYS_FILE) >= (int)sizeof file)
            return err_set(e, ERR_LIMIT, "the config folder's path is too long");
        FILE *probe = fopen(file, "r");
        if (!probe)
            return ERR_OK; /* no file: the defaults */
        fclose(probe);
        path = file;
    }
    char *text = NULL;
    size_t len = 0;
    int rc = file_read(path, FM_KEYS_FILE_MAX, &text, &len, e);
    if (rc)
        return rc;
    fm_keys_parse(k, text, len, path);
    snprintf(k->path, sizeof k->path, "%s", path);
    mem_free(text);
    return ERR_OK;
}

int fm_keys_action(const FmKeys *k, int code)
{
    if (code <= 0)
        return -1;
    for (int a = 0; a < FM_ACTIONS; a++)
        for (int j = 0; j < FM_KEYS_PER_ACTION; j++)
            if (k->key[a][j] == code)
                return a;
    return -1;
}

void fm_keys_describe(const FmKeys *k, int action, char *out, size_t size)
{
    size_t at = 0;
    int n = 0;
    out[0] = '\0';
    for (int j = 0; j < FM_KEYS_PER_ACTION; j++)
        n += k->key[action][j] != 0;
    for (int j = 0, i = 0; j < FM_KEYS_PER_ACTION && at < size; j++) {
        if (!k->key[action][j])
            continue;
        const char *sep = i == 0 ? "" : (i == n - 1 ? " or " : ", ");
        int w = snprintf(out + at, size - at, "%s%s", sep, fm_key_label(k->key[action][j]));
        at += w > 0 ? (size_t)w : 0;
        i++;
    }
}

int fm_input_event(FmInput *in, const FmKeys *k, int code, int pressed)
{
    for (int a = 0; a < FM_ACTIONS; a++) {
        for (int j = 0; j < FM_KEYS_PER_ACTION; j++) {
            if (k->key[a][j] != code || !code)
                continue;
            uint8_t bit = (uint8_t)(1u << j);
            int was = in->down[a] != 0;
            if (pressed)
                in->down[a] |= bit;
            else
                in->down[a] &= (uint8_t)~bit;
            if (pressed && !was && a <= FM_ACT_ATTACK4)
                in->tapped |= (uint8_t)INPUT_SLOT(a - FM_ACT_ATTACK1);
            return pressed ? a : -1;
        }
    }
    return -1;
}

uint8_t fm_input_byte(const FmInput *in)
{
    unsigned b = in->tapped;
    for (int s = 0; s < 4; s++)
        if (in->down[FM_ACT_ATTACK1 + s])
            b |= (unsigned)INPUT_SLOT(s);
    if (in->down[FM_ACT_GUARD])
        b |= INPUT_GUARD;
    if (in->down[FM_ACT_FORWARD])
        b |= INPUT_FORWARD;
    if (in->down[FM_ACT_BACK])
        b |= INPUT_BACK;
    return (uint8_t)(b & INPUT_ALL);
}

void fm_input_spent(FmInput *in)
{
    in->tapped = 0;
}

void fm_input_release(FmInput *in)
{
    memset(in, 0, sizeof *in);
}
