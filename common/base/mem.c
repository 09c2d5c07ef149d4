/* mem: allocation wrappers (see mem.h); libc only (mem_init, cJSON's hooks,
 * is in json.c with the rest of what touches cJSON). The counters are not thread-safe by
 * design: they are test instruments, and every program here allocates from one
 * thread. */
#include "base/mem.h"

#include <stdlib.h>
#include <string.h>

static long mem_live_count;
static long mem_fail_countdown = -1;

static int mem_should_fail(void)
{
    if (mem_fail_countdown < 0)
        return 0;
    if (mem_fail_countdown == 0)
        return 1;
    mem_fail_countdown--;
    return 0;
}

void *mem_alloc(size_t size)
{
    if (mem_should_fail())
        return NULL;
    void *p = malloc(size ? size : 1);
    if (p)
        mem_live_count++;
    return p;
}

void *mem_calloc(size_t count, size_t size)
{
    if (mem_should_fail())
        return NULL;
    void *p = calloc(count ? count : 1, size ? size : 1);
    if (p)
        mem_live_count++;
    return p;
}

void *mem_realloc(void *ptr, size_t size)
{
    if (!ptr)
        return mem_alloc(size);
    if (mem_should_fail())
        return NULL;
    return realloc(ptr, size ? size : 1);
}

void mem_free(void *ptr)
{
    if (ptr) {
        mem_live_count--;
        free(ptr);
    }
}

char *mem_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = mem_alloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

long mem_live(void)
{
    return mem_live_count;
}

void mem_fail_after(long n)
{
    mem_fail_countdown = n;
}
