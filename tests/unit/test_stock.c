/* test_stock: the compiled-in stock scripts and loadout are the files of
 * data/ as they are, every script compiles, and names are looked up as the
 * server and fight-bot look them up. */
#include "test_util.h"

#include "base/mem.h"
#include "io/stock.h"

#include <dirent.h>

static void test_every_script_is_in(void **state)
{
    (void)state;
    DIR *d = opendir(FIGHT_DATA_DIR "/bots");
    assert_non_null(d);
    int files = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t n = strlen(de->d_name);
        if (n < 5 || strcmp(de->d_name + n - 4, ".bot") != 0)
            continue;
        files++;
        char path[512];
        snprintf(path, sizeof path, "%s/bots/%s", FIGHT_DATA_DIR, de->d_name);
        size_t len = 0, have = 0;
        char *text = test_file_text(path, &len);
        const char *in = stock_bot_source(de->d_name, &have);
        if (!in)
            fail_msg("%s is not compiled in", de->d_name);
        assert_int_equal(have, len);
        assert_memory_equal(in, text, len);
        mem_free(text);
    }
    closedir(d);
    assert_int_equal(stock_bot_count(), files);
    for (int i = 0; i < stock_bot_count(); i++) {
        static ScriptProgram prog;
        Err e;
        if (stock_bot_compile(stock_bot_name(i), &prog, &e))
            fail_msg("%s: %s", stock_bot_name(i), e.msg);
        if (i > 0)
            assert_true(strcmp(stock_bot_name(i - 1), stock_bot_name(i)) < 0);
    }
    assert_null(stock_bot_name(stock_bot_count()));
}

static void test_names(void **state)
{
    (void)state;
    size_t a = 0, b = 0;
    assert_non_null(stock_bot_source("counter", &a));
    assert_ptr_equal(stock_bot_source("counter", &a), stock_bot_source("counter.bot", &b));
    assert_int_equal(a, b);
    assert_null(stock_bot_source("counter.txt", NULL));
    assert_null(stock_bot_source("bots/counter", NULL));
    assert_null(stock_bot_source("count", NULL));
    assert_null(stock_bot_source("", NULL));
    char names[256];
    stock_bot_names(names, sizeof names);
    assert_string_equal(names, "aggressive, chain_heavy, counter, defensive, random");
    static ScriptProgram prog;
    Err e;
    assert_int_equal(stock_bot_compile("berserk", &prog, &e), ERR_NOTFOUND);
    assert_non_null(strstr(e.msg, "\"berserk\""));
    assert_non_null(strstr(e.msg, "aggressive, chain_heavy"));
    assert_int_equal(stock_bot_compile("random.bot", &prog, &e), 0);
}

static void test_loadout(void **state)
{
    (void)state;
    Rig rig;
    test_load_rig(&rig);
    Loadout got, want;
    Err e;
    assert_int_equal(stock_loadout(&rig, &got, &e), 0);
    test_stock_loadout(&rig, &want, 0);
    assert_int_equal(got.count, STOCK_LOADOUT_COUNT);
    assert_int_equal(got.count, want.count);
    for (int i = 0; i < got.count; i++) {
        assert_string_equal(got.attack[i].name, want.attack[i].name);
        assert_int_equal(got.attack[i].interp, want.attack[i].interp);
        assert_memory_equal(&got.attack[i].start, &want.attack[i].start, sizeof(ArmPose));
        assert_memory_equal(&got.attack[i].end, &want.attack[i].end, sizeof(ArmPose));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_script_is_in),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_loadout),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
