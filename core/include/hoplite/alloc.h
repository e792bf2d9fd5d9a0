/* hoplite — the allocator, and its fault-injection hook for tests.
 *
 * Every allocation of the kernel, the netlist readers and writer, the .hmf importer and the
 * built-in components goes through these functions (docs/robustness.md, "Fault
 * injection"); memory from them is released with free(). A size of 0 allocates 1 byte, so
 * NULL always means "out of memory".
 *
 * Fault injection (the way Lua's test allocator works): hl_alloc_fail_at(n) makes the n-th
 * allocation from now (counting from 1) made ON THE CALLING THREAD fail, and, when
 * `sticky` is nonzero, every one after it too; n = 0 turns injection off. The counter is
 * per thread, so allocations of worker threads (hl_run_opts.threads > 1) and of other
 * threads are neither counted nor failed; a test walks n over a serial run. Outside tests
 * injection is off and costs one thread-local test per allocation.
 */
#ifndef HOPLITE_ALLOC_H
#define HOPLITE_ALLOC_H

#include <stddef.h>

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

HL_API void *hl_malloc(size_t n);
HL_API void *hl_calloc(size_t n, size_t size);
HL_API void *hl_realloc(void *p, size_t n); /* on failure p is untouched (still to be freed) */
HL_API char *hl_strdup(const char *s);      /* NULL for s NULL, too */
HL_API char *hl_strndup(const char *s, size_t n);

HL_API void hl_alloc_fail_at(long n, int sticky);
/* Allocations requested on this thread since the last hl_alloc_fail_at (failed included);
 * counted only while injection is on. */
HL_API long hl_alloc_count(void);
/* Allocations failed on purpose on this thread since the last hl_alloc_fail_at. */
HL_API long hl_alloc_failed(void);

#ifdef __cplusplus
}
#endif
#endif
