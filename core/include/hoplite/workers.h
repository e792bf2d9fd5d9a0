/* hoplite — the worker pool of batch runs and of diagnose's fits: tasks in worker
 * processes, at most `jobs` at a time.
 *
 * Each task runs in a process of its own, forked from the caller, so it starts from the
 * caller's state (the loaded models, plug-ins and plan) and a crash or a kill takes only
 * that task. A worker sends its result back through a pipe; the caller sees each task end
 * (its result, exit code or signal, or that it timed out) and, while it waits, is called
 * back at least every `tick` seconds (progress lines, summaries). A worker dies with the
 * caller (PR_SET_PDEATHSIG), so a killed batch leaves no run going on behind it. The pool
 * uses no signal handler and no process-wide state: it waits on the pipes (poll).
 *
 * With `reuse`, a worker process is not one task's but does task after task: the caller
 * sends it the next task's index when it has sent the last result, and starts a new worker
 * only when one died (a crash, a kill, a timeout: that task is reported as before, the
 * tasks after it go on in the new worker). A task then starts from the caller's state when
 * its worker was forked plus whatever the worker's earlier tasks left in it, so reuse is
 * for tasks that change nothing they do not clean up; it saves a fork(), the copy-on-write
 * faults that follow it in both processes and the first-use costs (lazy binding, caches)
 * per task.
 *
 * fork() copies only the calling thread: call hl_workers_run from a process whose other
 * threads (if any) hold no lock a task needs. Workers end with _exit(): they flush
 * nothing they inherited (the pool flushes stdout and stderr before forking).
 */
#ifndef HOPLITE_WORKERS_H
#define HOPLITE_WORKERS_H

#include <stddef.h>

#include "api.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where a worker puts its result: at most `cap` bytes at `data` (the pool's buffer). */
typedef struct hl_task_out {
    void *data;
    size_t cap;
    size_t n; /* bytes written, set by the task */
} hl_task_out;

/* How a task ended, given to the caller. */
typedef struct hl_task_end {
    size_t task;
    int started;        /* 0: no worker could be started (err holds fork's errno) */
    int err;
    int exited;         /* the worker exited (exit code in code) ... */
    int code;
    int signal;         /* ... or was killed by this signal */
    int timed_out;      /* killed because it ran longer than the timeout */
    const void *result; /* the bytes the worker sent (complete only when it exited) */
    size_t nresult;
    double wall;        /* s, from start to end */
} hl_task_end;

typedef struct hl_workers {
    int jobs;          /* worker processes at a time (< 1: 1) */
    double timeout;    /* s a task may run (wall clock); 0: no limit */
    double tick;       /* s: most time between two calls of on_tick; 0: only on task ends */
    size_t result_max; /* largest result a worker may send, bytes */
    void *ctx;         /* passed to every function below */
    /* In the caller, before task i: 0 leaves the task out (done earlier). May be NULL. */
    int (*want)(void *ctx, size_t i);
    /* In the worker: run task i, write the result to out; returns the exit code. */
    int (*task)(void *ctx, size_t i, hl_task_out *out);
    /* In the caller, for each task that ended (in the order they end). May be NULL. */
    void (*on_end)(void *ctx, const hl_task_end *e);
    /* In the caller, after task ends and at least every `tick` s; nonzero stops starting
     * new tasks (those running are waited for). May be NULL. */
    int (*on_tick)(void *ctx);
    int reuse;         /* a worker does task after task (above); 0: a process per task */
} hl_workers;

/* Run tasks 0..n-1 on the pool, in order of their index, at most w->jobs at a time.
 * Returns HL_OK when every task was run (or left out), or HL_ERR_NOMEM with a message in d
 * when the pool itself could not be set up. A task whose worker cannot be started (out of
 * processes) waits for one to end; when none runs, it ends with started = 0. */
HL_API hl_status hl_workers_run(const hl_workers *w, size_t n, hl_diag *d);

/* Processors this process may run on (its CPU affinity), at least 1. */
HL_API int hl_workers_cpus(void);

#ifdef __cplusplus
}
#endif
#endif
