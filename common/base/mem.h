/* mem: the one place memory is allocated.
 *
 * Every heap allocation in common/, client/ and server/ goes through these, so a
 * test can count them, fail them on purpose, or check that a module frees what
 * it took. cJSON is routed here too (mem_init). Sizes are in bytes; mem_free(NULL)
 * is a no-op. Allocation failure returns NULL; callers report ERR_NOMEM.
 */
#ifndef FIGHT_MEM_H
#define FIGHT_MEM_H

#include <stddef.h>

void *mem_alloc(size_t size);
void *mem_calloc(size_t count, size_t size);
void *mem_realloc(void *ptr, size_t size);
void mem_free(void *ptr);
char *mem_strdup(const char *s);

/* Installs the hooks for cJSON. Idempotent; call once before parsing JSON.
 * (Defined in json.c, so that mem.c needs libc alone.) */
void mem_init(void);

/* Test hooks: live allocation count, and a countdown after which allocations
 * fail (-1, the default, never fails). */
long mem_live(void);
void mem_fail_after(long n);

#endif
