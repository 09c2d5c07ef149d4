/* test_fm_practice: the practice bots are exactly stock's (common/io/stock):
 * the same names in the same order, the same scripts compiled to the same
 * programs, a dashed spelling of a stock name, a script file by its path, and
 * an unknown name answered with stock's list. */
#include "test_util.h"

#include "fight/fm_practice.h"
#include "io/stock.h"

static ScriptProgram got, want;

static void test_names_are_stock(void **state)
{
    (void)state;
    assert_int_equal(fm_bot_count(), stock_bot_count());
    assert_true(fm_bot_count() >= 5);
    char name[FM_BOT_NAME_MAX];
    for (int i = 0; i < stock_bot_count(); i++)
        assert_string_equal(fm_bot_name(i, name), stock_bot_name(i));
    assert_null(fm_bot_name(stock_bot_count(), name));
    assert_string_equal(name, "");
    int has_default = 0;
    for (int i = 0; i < fm_bot_count(); i++)
        has_default |= strcmp(fm_bot_name(i, name), CL_DEFAULT_BOT) == 0;
    assert_true(has_default);
}

static void test_scripts_are_stock(void **state)
{
    (void)state;
    Err e;
    for (int i = 0; i < stock_bot_count(); i++) {
        char shown[FM_BOT_NAME_MAX];
        memset(&got, 0, sizeof got);
        memset(&want, 0, sizeof want);
        if (fm_bot_load(stock_bot_name(i), &got, shown, &e))
            fail_msg("%s: %s", stock_bot_name(i), e.msg);
        assert_int_equal(stock_bot_compile(stock_bot_name(i), &want, &e), 0);
        assert_memory_equal(&got, &want, sizeof got);
        assert_string_equal(shown, stock_bot_name(i));
    }
    /* A player may write a stock name with dashes. */
    char shown[FM_BOT_NAME_MAX];
    memset(&got, 0, sizeof got);
    memset(&want, 0, sizeof want);
    assert_int_equal(fm_bot_load("chain-heavy", &got, shown, &e), 0);
    assert_int_equal(stock_bot_compile("chain_heavy", &want, &e), 0);
    assert_memory_equal(&got, &want, sizeof got);
    assert_string_equal(shown, "chain_heavy");
}

static void test_a_file_and_an_unknown_name(void **state)
{
    (void)state;
    Err e;
    char shown[FM_BOT_NAME_MAX];
    memset(&got, 0, sizeof got);
    memset(&want, 0, sizeof want);
    assert_int_equal(fm_bot_load(FIGHT_DATA_DIR "/bots/counter.bot", &got, shown, &e), 0);
    assert_string_equal(shown, "counter.bot");
    assert_int_equal(stock_bot_compile("counter", &want, &e), 0);
    assert_memory_equal(&got, &want, sizeof got);
    assert_int_equal(fm_bot_load("berserk", &got, shown, &e), ERR_NOTFOUND);
    char names[256], text[512];
    stock_bot_names(names, sizeof names);
    snprintf(text, sizeof text, "no stock bot \"berserk\" (the stock bots: %s; or a .bot file)",
             names);
    assert_string_equal(e.msg, text);
    assert_int_equal(fm_bot_load("counter.txt", &got, shown, &e), ERR_NOTFOUND);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_are_stock),
        cmocka_unit_test(test_scripts_are_stock),
        cmocka_unit_test(test_a_file_and_an_unknown_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
