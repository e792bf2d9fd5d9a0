/* hoplite — the kernel's allocation helpers beyond hoplite/alloc.h (memory.c). Private to
 * core/src. All kernel allocation goes through hoplite/alloc.h (hl_malloc ..., the
 * fault-injection hook); these format into a new allocation and grow arrays the same way. */
#ifndef HOPLITE_MEMORY_H
#define HOPLITE_MEMORY_H

#include <stdarg.h>
#include <stddef.h>

#include <hoplite/alloc.h>

char *hl_asprintf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
char *hl_vasprintf(const char *fmt, va_list ap);

/* a, b and c one after the other into buf[0 .. n-1], cut and NUL-terminated as snprintf
 * does (buf may be NULL when n is 0); returns the length of the whole. For names, where
 * "%s%s%s" through snprintf costs a dozen times more. */
size_t hl_concat3(char *buf, size_t n, const char *a, const char *b, const char *c);
/* The same in a new allocation; NULL when out of memory. */
char *hl_strcat3(const char *a, const char *b, const char *c);

/* A pool of strings that live and die together (the names of a compiled model): each is
 * carved from a block of at least HL_STRPOOL_BLOCK bytes, so that a hundred thousand names
 * cost a few allocations instead of a hundred thousand. Zero-initialise to create. */
typedef struct hl_strpool {
    struct hl_strpool_block *head; /* newest block first */
} hl_strpool;
enum { HL_STRPOOL_BLOCK = 64 * 1024 };
/* a, b and c one after the other in p; NULL when out of memory. */
char *hl_strpool_cat3(hl_strpool *p, const char *a, const char *b, const char *c);
void hl_strpool_free(hl_strpool *p);

/* A zeroed buffer of n bytes whose pages are all in place before it returns, for the
 * results buffers that a run writes: a page first touched during the run would cost a page
 * fault there, and faults are slow (tens of microseconds each in a virtual machine, where
 * touching 1 MB page by page took 2 ms and mapping it at once 0.2 ms). Large buffers are
 * mapped with MAP_POPULATE (one call maps and zeroes every page), small ones and those of
 * a sanitizer build (which checks heap bounds) come from hl_calloc and are touched.
 * Counted by the fault-injection hook as one allocation. NULL when out of memory. Free with
 * hl_buffer_free(p, n), n as allocated. */
void *hl_buffer_alloc(size_t n);
void hl_buffer_free(void *p, size_t n);

/* Grow *arr (element size es) so that it holds at least n+1 elements; 0 on failure. */
int hl_grow(void *arrp, size_t *cap, size_t n, size_t es);

#endif
