/* test_fm_keys: the fight controls: the defaults, keys.conf (every kind of
 * bad line named with its file and line, the defaults kept for it), where
 * the file is looked for, and the input byte the keys make (held buttons,
 * taps shorter than a tick). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "fight/fm_keys.h"
#include "sim/input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <sys/stat.h>

static int parse(FmKeys *k, const char *text)
{
    return fm_keys_parse(k, text, strlen(text), "keys.conf");
}

static int has_key(const FmKeys *k, int action, int code)
{
    for (int j = 0; j < FM_KEYS_PER_ACTION; j++)
        if (k->key[action][j] == code)
            return 1;
    return 0;
}

static void expect_error(const char *text, const char *message)
{
    FmKeys k, d;
    fm_keys_default(&d);
    int bad = parse(&k, text);
    if (bad != 1 || !strstr(k.error[0], message))
        fail_msg("\"%s\": %d errors, the first \"%s\", expected one with \"%s\"", text, bad,
                 bad ? k.error[0] : "", message);
    /* A refused line changes nothing. */
    assert_memory_equal(k.key, d.key, sizeof k.key);
}

static void test_defaults(void **state)
{
    (void)state;
    FmKeys k;
    fm_keys_default(&k);
    assert_int_equal(fm_keys_action(&k, FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT), FM_ACT_ATTACK1);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_J), FM_ACT_ATTACK1);
    assert_int_equal(fm_keys_action(&k, FM_MOUSE + GLFW_MOUSE_BUTTON_RIGHT), FM_ACT_ATTACK2);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_SPACE), FM_ACT_GUARD);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_W), FM_ACT_FORWARD);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_S), FM_ACT_BACK);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_ESCAPE), FM_ACT_MENU);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_Q), -1);
    /* No key serves two actions. */
    for (int a = 0; a < FM_ACTIONS; a++)
        for (int j = 0; j < FM_KEYS_PER_ACTION; j++)
            if (k.key[a][j])
                assert_int_equal(fm_keys_action(&k, k.key[a][j]), a);
    char text[128];
    fm_keys_describe(&k, FM_ACT_ATTACK1, text, sizeof text);
    assert_string_equal(text, "left mouse, J or 1");
    fm_keys_describe(&k, FM_ACT_GUARD, text, sizeof text);
    assert_string_equal(text, "Space or left Shift");
    /* Every name reads back to its code. */
    for (int a = 0; a < FM_ACTIONS; a++)
        for (int j = 0; j < FM_KEYS_PER_ACTION; j++)
            if (k.key[a][j])
                assert_int_equal(fm_key_find(fm_key_name(k.key[a][j])), k.key[a][j]);
    assert_int_equal(fm_key_find("SPACE"), GLFW_KEY_SPACE);
    assert_int_equal(fm_key_find("Q"), GLFW_KEY_Q);
    assert_int_equal(fm_key_find("kp_7"), GLFW_KEY_KP_7);
    assert_int_equal(fm_key_find("mouse_middle"), FM_MOUSE + GLFW_MOUSE_BUTTON_MIDDLE);
    assert_int_equal(fm_key_find("qq"), 0);
    assert_int_equal(fm_key_find(""), 0);
}

static void test_a_good_file(void **state)
{
    (void)state;
    FmKeys k;
    int bad = parse(&k, "# my keys\n"
                        "attack1 q mouse_middle   # the thrust on Q\n"
                        "\n"
                        "  guard\tG\r\n"
                        "attack2 K\n"
                        "hitboxes f1\n");
    assert_int_equal(bad, 0);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_Q), FM_ACT_ATTACK1);
    assert_int_equal(fm_keys_action(&k, FM_MOUSE + GLFW_MOUSE_BUTTON_MIDDLE), FM_ACT_ATTACK1);
    /* attack1's defaults are gone: the line replaced them. */
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_J), -1);
    assert_int_equal(fm_keys_action(&k, FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT), -1);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_G), FM_ACT_GUARD);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_SPACE), -1);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_F1), FM_ACT_HITBOXES);
    /* Untouched actions keep theirs. */
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_W), FM_ACT_FORWARD);

    /* A key the file gives one action leaves another's defaults. */
    bad = parse(&k, "attack1 k\n");
    assert_int_equal(bad, 0);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_K), FM_ACT_ATTACK1);
    assert_true(has_key(&k, FM_ACT_ATTACK2, FM_MOUSE + GLFW_MOUSE_BUTTON_RIGHT));
    assert_true(has_key(&k, FM_ACT_ATTACK2, GLFW_KEY_2));
    assert_false(has_key(&k, FM_ACT_ATTACK2, GLFW_KEY_K));
}

static void test_bad_lines(void **state)
{
    (void)state;
    expect_error("atack1 j\n", "keys.conf:1: \"atack1\" is not an action");
    expect_error("\n\nattack1 mouse_lft\n",
                 "keys.conf:3: attack1: \"mouse_lft\" is not a key name");
    expect_error("guard a b c d\n", "keys.conf:1: guard: more than 3 keys");
    expect_error("guard\n", "keys.conf:1: guard: no key given");
    expect_error("guard q q\n", "keys.conf:1: guard: q is given twice");
    char longline[400];
    memset(longline, 'x', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    expect_error(longline, "keys.conf:1: the line is longer than 256 bytes");

    /* Two lines: the second is refused, the first stands. */
    FmKeys k;
    int bad = parse(&k, "guard g\nguard h\n");
    assert_int_equal(bad, 1);
    assert_non_null(strstr(k.error[0], "keys.conf:2: guard is already set on line 1"));
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_G), FM_ACT_GUARD);
    bad = parse(&k, "guard g\nforward g\n");
    assert_int_equal(bad, 1);
    assert_non_null(strstr(k.error[0], "keys.conf:2: forward: g is already guard's (line 1)"));
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_W), FM_ACT_FORWARD); /* its defaults */

    /* Taking every default key of an action leaves it none: said so. */
    bad = parse(&k, "attack1 l 3\n");
    assert_int_equal(bad, 1);
    assert_non_null(strstr(k.error[0], "attack3 has no key left"));

    /* Several bad lines: every one counted, each named by its line. */
    bad = parse(&k, "nope\nattack1 j\nguard zz\nback\n");
    assert_int_equal(bad, 3);
    assert_non_null(strstr(k.error[0], "keys.conf:1:"));
    assert_non_null(strstr(k.error[1], "keys.conf:3:"));
    assert_non_null(strstr(k.error[2], "keys.conf:4:"));
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_J), FM_ACT_ATTACK1);
}

static void test_the_file(void **state)
{
    (void)state;
    char dir[512], sub[600], path[700];
    test_tmp_path(dir, sizeof dir, "fm_keys_config");
    snprintf(sub, sizeof sub, "%s/fight", dir);
    mkdir(dir, 0700);
    mkdir(sub, 0700);
    snprintf(path, sizeof path, "%s/keys.conf", sub);
    remove(path);
    setenv("XDG_CONFIG_HOME", dir, 1);
    FmKeys k;
    Err e;
    /* No file: the defaults, no error. */
    assert_int_equal(fm_keys_load(&k, NULL, &e), ERR_OK);
    assert_string_equal(k.path, "");
    assert_int_equal(k.error_count, 0);
    test_write_file(path, "attack4 e\nguard nothing\n");
    assert_int_equal(fm_keys_load(&k, NULL, &e), ERR_OK);
    assert_string_equal(k.path, path);
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_E), FM_ACT_ATTACK4);
    assert_int_equal(k.error_count, 1);
    char want[800];
    snprintf(want, sizeof want, "%s:2: guard: \"nothing\" is not a key name", path);
    assert_non_null(strstr(k.error[0], want));
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_SPACE), FM_ACT_GUARD);
    /* A file named on purpose must be there. */
    char missing[700];
    snprintf(missing, sizeof missing, "%s/none.conf", sub);
    assert_int_equal(fm_keys_load(&k, missing, &e), ERR_IO);
    assert_non_null(strstr(e.msg, "none.conf"));
    assert_int_equal(fm_keys_action(&k, GLFW_KEY_J), FM_ACT_ATTACK1);
    unsetenv("XDG_CONFIG_HOME");
}

static void test_input_byte(void **state)
{
    (void)state;
    FmKeys k;
    fm_keys_default(&k);
    FmInput in;
    fm_input_release(&in);
    assert_int_equal(fm_input_byte(&in), 0);
    /* Held: guard and forward. */
    assert_int_equal(fm_input_event(&in, &k, GLFW_KEY_SPACE, 1), FM_ACT_GUARD);
    assert_int_equal(fm_input_event(&in, &k, GLFW_KEY_W, 1), FM_ACT_FORWARD);
    assert_int_equal(fm_input_byte(&in), INPUT_GUARD | INPUT_FORWARD);
    /* Two keys of one action: up only when both are up. */
    fm_input_event(&in, &k, GLFW_KEY_LEFT_SHIFT, 1);
    fm_input_event(&in, &k, GLFW_KEY_SPACE, 0);
    assert_true(fm_input_byte(&in) & INPUT_GUARD);
    fm_input_event(&in, &k, GLFW_KEY_LEFT_SHIFT, 0);
    assert_false(fm_input_byte(&in) & INPUT_GUARD);
    /* A tap between two ticks still presses, once. */
    fm_input_event(&in, &k, FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, 1);
    assert_int_equal(fm_input_event(&in, &k, FM_MOUSE + GLFW_MOUSE_BUTTON_LEFT, 0), -1);
    assert_int_equal(fm_input_byte(&in), INPUT_FORWARD | INPUT_SLOT1);
    fm_input_spent(&in);
    assert_int_equal(fm_input_byte(&in), INPUT_FORWARD);
    /* Held across ticks: set every tick (match_step presses on the edge). */
    fm_input_event(&in, &k, GLFW_KEY_K, 1);
    assert_true(fm_input_byte(&in) & INPUT_SLOT2);
    fm_input_spent(&in);
    assert_true(fm_input_byte(&in) & INPUT_SLOT2);
    fm_input_event(&in, &k, GLFW_KEY_K, 0);
    assert_false(fm_input_byte(&in) & INPUT_SLOT2);
    /* Keys of no action, and a menu key, make no input. */
    assert_int_equal(fm_input_event(&in, &k, GLFW_KEY_Q, 1), -1);
    assert_int_equal(fm_input_event(&in, &k, GLFW_KEY_ESCAPE, 1), FM_ACT_MENU);
    assert_int_equal(fm_input_byte(&in), INPUT_FORWARD);
    fm_input_release(&in);
    assert_int_equal(fm_input_byte(&in), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),   cmocka_unit_test(test_a_good_file),
        cmocka_unit_test(test_bad_lines),  cmocka_unit_test(test_the_file),
        cmocka_unit_test(test_input_byte),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
