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

/* Grow *arr (element size es) so that it holds at least n+1 elements; 0 on failure. */
int hl_grow(void *arrp, size_t *cap, size_t n, size_t es);

#endif
