/* hoplite fuzz targets — what every target shares (libFuzzer, docs/robustness.md).
 *
 * A target defines LLVMFuzzerTestOneInput; the same file also builds, without libFuzzer, as
 * a replay program (fuzz_replay.c provides main) that feeds it each file named on the
 * command line: the meson tests of tests/fuzz/regressions/ run the kept crash inputs that
 * way in the normal build. The registry is made once per process (it loads the udunits
 * database, far slower than one input) and is never changed after.
 */
#ifndef HOPLITE_FUZZ_COMMON_H
#define HOPLITE_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include <hoplite/hoplite.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The registry of every built-in type; aborts when it cannot be made (no point fuzzing). */
const hl_registry *fz_registry(void);

/* Write data to this process's scratch file named "<dir>/input<suffix>" (the dir is made
 * once, under $TMPDIR or /tmp, and removed at exit) and return its path (static storage,
 * valid until the next call). Aborts on I/O failure. */
const char *fz_scratch_file(const uint8_t *data, size_t size, const char *suffix);

/* A NUL-terminated copy of data (malloc'd; abort on failure). */
char *fz_cstring(const uint8_t *data, size_t size);

/* A crash-worthy broken invariant: prints and aborts, so libFuzzer keeps the input. */
void fz_fail(const char *what, const hl_diag *d);

#endif
