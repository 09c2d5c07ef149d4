/* test_undo: the editor's history: undo and redo in order, a new change
 * dropping the redo list, unchanged states not recorded, the oldest states
 * falling off a full history, the names of the steps. */
#include "test_util.h"

#include "editor/ed_undo.h"

static EdDoc doc_with(float upper_x)
{
    EdDoc d;
    memset(&d, 0, sizeof d);
    snprintf(d.attack.name, sizeof d.attack.name, "Test");
    d.pose.deg[ARM_UPPER].x = upper_x;
    return d;
}

static void test_undo_redo(void **state)
{
    (void)state;
    static EdUndo u;
    EdDoc d = doc_with(0.0f), got;
    ed_undo_reset(&u, &d);
    assert_false(ed_undo_can_undo(&u));
    assert_false(ed_undo_can_redo(&u));
    assert_int_equal(ed_undo_undo(&u, &got), 0);
    for (int i = 1; i <= 3; i++) {
        d = doc_with((float)i);
        char what[16];
        snprintf(what, sizeof what, "step %d", i);
        assert_int_equal(ed_undo_push(&u, &d, what), 1);
    }
    assert_string_equal(ed_undo_next_undo(&u), "step 3");
    assert_int_equal(ed_undo_undo(&u, &got), 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, 2.0, 0.0);
    assert_int_equal(ed_undo_undo(&u, &got), 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, 1.0, 0.0);
    assert_string_equal(ed_undo_next_redo(&u), "step 2");
    assert_int_equal(ed_undo_redo(&u, &got), 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, 2.0, 0.0);
    assert_true(ed_doc_equal(ed_undo_current(&u), &got));
    /* a new change drops what could be redone */
    d = doc_with(9.0f);
    assert_int_equal(ed_undo_push(&u, &d, "nine"), 1);
    assert_false(ed_undo_can_redo(&u));
    assert_int_equal(ed_undo_redo(&u, &got), 0);
    assert_int_equal(ed_undo_undo(&u, &got), 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, 2.0, 0.0);
    assert_int_equal(ed_undo_undo(&u, &got), 1);
    assert_int_equal(ed_undo_undo(&u, &got), 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, 0.0, 0.0);
    assert_int_equal(ed_undo_undo(&u, &got), 0);
    assert_string_equal(ed_undo_next_undo(&u), "");
}

static void test_same_state_is_not_a_step(void **state)
{
    (void)state;
    static EdUndo u;
    EdDoc d = doc_with(5.0f);
    ed_undo_reset(&u, &d);
    assert_int_equal(ed_undo_push(&u, &d, "nothing"), 0);
    assert_false(ed_undo_can_undo(&u));
    EdDoc other = d;
    other.key = ED_KEY_END;
    assert_int_equal(ed_undo_push(&u, &other, "key"), 1);
    other = d;
    other.attack.interp = INTERP_NLERP;
    assert_int_equal(ed_undo_push(&u, &other, "interp"), 1);
    other.attack.end.deg[ARM_HAND].z = 1.0f;
    assert_int_equal(ed_undo_push(&u, &other, "end"), 1);
    snprintf(other.attack.name, sizeof other.attack.name, "Renamed");
    assert_int_equal(ed_undo_push(&u, &other, "rename"), 1);
}

static void test_full_history_drops_the_oldest(void **state)
{
    (void)state;
    static EdUndo u;
    EdDoc d = doc_with(0.0f), got;
    ed_undo_reset(&u, &d);
    int pushes = ED_UNDO_MAX + 44;
    for (int i = 1; i <= pushes; i++) {
        d = doc_with((float)i);
        assert_int_equal(ed_undo_push(&u, &d, "step"), 1);
    }
    int undone = 0;
    while (ed_undo_undo(&u, &got))
        undone++;
    assert_int_equal(undone, ED_UNDO_MAX - 1);
    /* the oldest state kept is the one ED_UNDO_MAX - 1 steps back */
    assert_float_near(got.pose.deg[ARM_UPPER].x, (double)(pushes - (ED_UNDO_MAX - 1)), 0.0);
    int redone = 0;
    while (ed_undo_redo(&u, &got))
        redone++;
    assert_int_equal(redone, ED_UNDO_MAX - 1);
    assert_float_near(got.pose.deg[ARM_UPPER].x, (double)pushes, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_undo_redo),
        cmocka_unit_test(test_same_state_is_not_a_step),
        cmocka_unit_test(test_full_history_drops_the_oldest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
