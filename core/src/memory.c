/* hoplite — allocation and string helpers. Every kernel allocation passes through here,
 * the one place a fault-injection hook goes (issue: robustness). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

void *hl_malloc(size_t n)
{
    return malloc(n ? n : 1);
}

void *hl_calloc(size_t n, size_t size)
{
    return calloc(n ? n : 1, size ? size : 1);
}

void *hl_realloc(void *p, size_t n)
{
    return realloc(p, n ? n : 1);
}

char *hl_strdup(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s);
    char *r = hl_malloc(n + 1);
    if (r)
        memcpy(r, s, n + 1);
    return r;
}

char *hl_strndup(const char *s, size_t n)
{
    char *r = hl_malloc(n + 1);
    if (r) {
        memcpy(r, s, n);
        r[n] = '\0';
    }
    return r;
}

char *hl_vasprintf(const char *fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0)
        return NULL;
    char *r = hl_malloc((size_t)n + 1);
    if (r)
        vsnprintf(r, (size_t)n + 1, fmt, ap);
    return r;
}

char *hl_asprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *r = hl_vasprintf(fmt, ap);
    va_end(ap);
    return r;
}

int hl_grow(void *arrp, size_t *cap, size_t n, size_t es)
{
    void **arr = arrp;
    if (n < *cap)
        return 1;
    size_t nc = *cap ? *cap * 2 : 8;
    while (nc <= n)
        nc *= 2;
    void *p = hl_realloc(*arr, nc * es);
    if (!p)
        return 0;
    *arr = p;
    *cap = nc;
    return 1;
}
