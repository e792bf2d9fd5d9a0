/* hoplite — the NaN/Inf check of a step (finite.c; docs/robustness.md, "Numerical
 * faults"): the exception flags, the scan of the node values and the message that names
 * the first non-finite value. Private to core/src. */
#ifndef HOPLITE_FINITE_H
#define HOPLITE_FINITE_H

#include <fenv.h>
#include <stddef.h>
#if defined(__x86_64__) && defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "model.h"

/* The IEEE exception flags that arithmetic raises when it makes a NaN or an infinity out
 * of finite operands (0/0, Inf-Inf, sqrt(-1): invalid; x/0: divide-by-zero; a result too
 * large: overflow). A value can only become non-finite without one of them by being
 * copied from something already non-finite. Where <fenv.h> lacks them, every test says
 * "raised", which makes the kernel scan the nodes after every step. Flags are per thread. */
#if defined(FE_INVALID) && defined(FE_DIVBYZERO) && defined(FE_OVERFLOW)
#define HL_FE_NONFINITE (FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW)
#else
#define HL_FE_NONFINITE 0
#endif

/* Whether this thread's arithmetic raised one of HL_FE_NONFINITE since the flags were last
 * cleared; clears them if so (clearing costs more than testing, so only then).
 * On x86-64 double arithmetic is SSE2, whose flags are in MXCSR (invalid bit 0,
 * divide-by-zero bit 2, overflow bit 3): one inline read of it per step instead of
 * fetestexcept(), a library call that also reads the x87 status word. Only long double
 * arithmetic uses the x87 unit; a NaN it makes is still found by the periodic scan. */
static inline int hl_fp_take_flags(void)
{
#if HL_FE_NONFINITE
#if defined(__x86_64__) && defined(__SSE2__)
    if (!(_mm_getcsr() & 0x0du))
        return 0;
#else
    if (!fetestexcept(HL_FE_NONFINITE))
        return 0;
#endif
    feclearexcept(HL_FE_NONFINITE);
#endif
    return 1;
}

/* Whether n node values are all finite. */
int hl_nodes_finite(const double *v, size_t n);

/* HL_OK when every node value of m is finite; else an HL_ERR_NUMERIC message naming the
 * variable (of those non-finite, the one whose writer ran first in the step) and its
 * component. */
hl_status hl_model_check_finite(hl_model *m);

#endif
