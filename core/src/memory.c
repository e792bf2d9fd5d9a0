/* hoplite — allocation and string helpers (hoplite/alloc.h). Every kernel, reader and
 * component allocation passes through here, the one place the fault-injection hook sits. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "memory.h"

/* Fault injection state, per thread (hoplite/alloc.h): fail_at = 0 is off; else the
 * allocation numbered fail_at (1-based, counted since hl_alloc_fail_at) fails, and with
 * sticky every later one. Thread-local so that a test on one thread never disturbs
 * another thread's allocations; no other code reads or writes it. */
static _Thread_local long fault_fail_at;
static _Thread_local int fault_sticky;
static _Thread_local long fault_count;
static _Thread_local long fault_failed;

void hl_alloc_fail_at(long n, int sticky)
{
    fault_fail_at = n > 0 ? n : 0;
    fault_sticky = sticky != 0;
    fault_count = 0;
    fault_failed = 0;
}

long hl_alloc_count(void) { return fault_count; }
long hl_alloc_failed(void) { return fault_failed; }

/* 1 when this allocation is to fail. */
static int fault_now(void)
{
    if (fault_fail_at == 0)
        return 0;
    long k = ++fault_count;
    if (k == fault_fail_at || (fault_sticky && k > fault_fail_at)) {
        fault_failed++;
        return 1;
    }
    return 0;
}

void *hl_malloc(size_t n)
{
    return fault_now() ? NULL : malloc(n ? n : 1);
}

void *hl_calloc(size_t n, size_t size)
{
    return fault_now() ? NULL : calloc(n ? n : 1, size ? size : 1);
}

void *hl_realloc(void *p, size_t n)
{
    return fault_now() ? NULL : realloc(p, n ? n : 1);
}

/* Mapped rather than allocated from this size up (below it the heap's own pages are few,
 * and mostly touched already). */
enum { BUFFER_MAP_MIN = 128 * 1024 };

#if defined(__SANITIZE_ADDRESS__) || !defined(__linux__) || !defined(MAP_POPULATE)
#define BUFFER_MAPPED(n) 0
#else
#define BUFFER_MAPPED(n) ((n) >= BUFFER_MAP_MIN)
#endif

void *hl_buffer_alloc(size_t n)
{
    if (!BUFFER_MAPPED(n)) {
        void *p = hl_calloc(n, 1);
        /* calloc maps large blocks untouched: touch them now */
        if (p)
            memset(p, 0, n ? n : 1);
        return p;
    }
#if defined(__linux__) && defined(MAP_POPULATE)
    if (fault_now())
        return NULL;
    void *p = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE,
                   -1, 0);
    return p == MAP_FAILED ? NULL : p;
#else
    return NULL;
#endif
}

void hl_buffer_free(void *p, size_t n)
{
    if (!p)
        return;
    if (!BUFFER_MAPPED(n)) {
        free(p);
        return;
    }
#if defined(__linux__) && defined(MAP_POPULATE)
    munmap(p, n);
#endif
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

size_t hl_concat3(char *buf, size_t n, const char *a, const char *b, const char *c)
{
    const char *part[3] = {a, b, c};
    size_t total = 0;
    for (int i = 0; i < 3; i++) {
        size_t len = strlen(part[i]);
        if (total < n) {
            size_t k = len < n - 1 - total ? len : n - 1 - total;
            memcpy(buf + total, part[i], k);
            buf[total + k] = '\0';
        }
        total += len;
    }
    return total;
}

char *hl_strcat3(const char *a, const char *b, const char *c)
{
    size_t n = hl_concat3(NULL, 0, a, b, c) + 1;
    char *r = hl_malloc(n);
    if (r)
        hl_concat3(r, n, a, b, c);
    return r;
}

struct hl_strpool_block {
    struct hl_strpool_block *next;
    size_t used, cap;
    char text[];
};

char *hl_strpool_cat3(hl_strpool *p, const char *a, const char *b, const char *c)
{
    size_t n = hl_concat3(NULL, 0, a, b, c) + 1;
    struct hl_strpool_block *blk = p->head;
    if (!blk || blk->cap - blk->used < n) {
        /* a long string gets a block of its own behind the current one, which goes on
         * serving the short ones */
        int own = n > HL_STRPOOL_BLOCK / 4;
        size_t cap = own ? n : HL_STRPOOL_BLOCK;
        blk = hl_malloc(sizeof *blk + cap);
        if (!blk)
            return NULL;
        blk->used = 0;
        blk->cap = cap;
        if (own && p->head) {
            blk->next = p->head->next;
            p->head->next = blk;
        } else {
            blk->next = p->head;
            p->head = blk;
        }
    }
    char *r = blk->text + blk->used;
    hl_concat3(r, n, a, b, c);
    blk->used += n;
    return r;
}

void hl_strpool_free(hl_strpool *p)
{
    while (p->head) {
        struct hl_strpool_block *next = p->head->next;
        free(p->head);
        p->head = next;
    }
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
