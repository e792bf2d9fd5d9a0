/* hoplite — parallel stepping of the top system's C and Q groups (threads.c). Private to
 * core/src. */
#ifndef HOPLITE_THREADS_H
#define HOPLITE_THREADS_H

#include "model.h"

/* Start nthreads - 1 worker threads for m (the calling thread is the first). Each phase of
 * a step (C group, Q group, node check) is cut into nthreads fixed shares of the top
 * system's lists (or of the node values), which the threads that are running claim and run
 * (threads.c). */
hl_status hl_pool_create(hl_model *m, int nthreads, hl_pool **out);
void hl_pool_destroy(hl_pool *p);
/* Run the C group then the Q group of the top system on the pool; returns the first
 * failing status. With check set, each thread also checks its share of the node values
 * and *nonfinite says whether any was NaN or infinite. *fpflag says whether the
 * arithmetic of any thread raised one of HL_FE_NONFINITE (each thread clears its own). */
hl_status hl_pool_step(hl_pool *p, double t, int check, int *nonfinite, int *fpflag);

#endif
