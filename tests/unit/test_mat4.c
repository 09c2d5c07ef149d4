#include "test_util.h"
static void test_todo(void **s){(void)s;}
int main(void){const struct CMUnitTest t[]={cmocka_unit_test(test_todo)};return cmocka_run_group_tests(t,NULL,NULL);}
