/* hoplite batch — many runs of one model from a plan, in parallel worker processes,
 * resumable (docs/batch.md): the engine behind `hoplite batch`.
 *
 * hl_batch_open() reads and expands the plan and validates everything before the first
 * run: the base model with the plan's settings and log list, the metrics' variables and
 * thresholds, and each run's overrides applied to a fresh copy of the model and checked.
 * hl_batch_execute() then opens the output folder (creates it, locks it against a second
 * batch), takes every run whose record carries its current key as done (batch_store.h),
 * and runs the others on the worker pool (hoplite/workers.h): each run in a process of its
 * own loads the model (hoplite/job.h), runs it, writes DIR/NAME.json and its record. The
 * caller hears of failed runs and progress through callbacks; the library prints nothing.
 */
#ifndef HOPLITE_BATCH_H
#define HOPLITE_BATCH_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/batch_plan.h>
#include <hoplite/batch_store.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Where a batch stands, for progress. */
typedef struct hl_batch_progress {
    size_t total;    /* runs of the plan */
    size_t done;     /* runs with an outcome (those of earlier batches included) */
    size_t failed;   /* of them failed */
    size_t finished; /* runs done by this batch */
    double wall;     /* s since hl_batch_execute began */
} hl_batch_progress;

typedef struct hl_batch_opts {
    const char *plan;     /* the plan file */
    const char *out_dir;  /* output folder; NULL: next to the plan, PLAN-results */
    int jobs;             /* worker processes at a time; 0: one per processor */
    double timeout;       /* s a run may take (wall clock); 0: no limit */
    int redo_failed;      /* do again the runs recorded as failed */
    /* A share of the plan (a Slurm array task, a machine): with nshards > 0, only the runs
     * i (0-based, plan order) with i % nshards == shard - 1, shard 1..nshards. Shards of
     * one count share the output folder (results, records) and may run at once; each
     * writes summary-SHARD-of-NSHARDS.json, which hl_batch_merge joins into summary.json. */
    int shard, nshards;
    /* Leave out the check of every run's overrides (hl_batch_open): the runs were checked
     * by another process of the same batch (hoplite-mpi's rank 0). */
    int skip_run_checks;
    hl_limits limits;     /* the readers' limits (plan, model) and the results memory */
    const char *const *plugins; /* plug-ins loaded before the model, in order */
    size_t nplugins;
    int format;           /* hl_results_format of each run's results: AUTO or JSON
                             NAME.json, CSV NAME.csv, MAT NAME.mat (docs/batch.md) */
    hl_trust trust;       /* what the model may load and read (hl_job_opts.trust) */
    void *ctx;            /* passed to the callbacks */
    /* A run failed (its message, NULL when none); earlier: it failed in an earlier batch
     * and is kept (not done again without redo_failed). May be NULL. */
    void (*on_failed)(void *ctx, const char *run, const char *message, int earlier);
    /* At least every 0.25 s while runs go on, and once at the end. May be NULL. */
    void (*on_progress)(void *ctx, const hl_batch_progress *p);
} hl_batch_opts;

typedef struct hl_batch hl_batch;

/* Read the plan and validate everything (above). On success *out is the batch (close with
 * hl_batch_close); d may also hold warnings and notes of the checks. On failure *out is
 * NULL and d holds every problem found (file, run and parameter named). */
HL_API hl_status hl_batch_open(const hl_batch_opts *o, hl_batch **out, hl_diag *d);
HL_API void hl_batch_close(hl_batch *b);

/* The expanded plan, and the output folder and summary file it writes. */
HL_API const hl_plan *hl_batch_plan(const hl_batch *b);
HL_API const char *hl_batch_out_dir(const hl_batch *b);
HL_API const char *hl_batch_summary_path(const hl_batch *b);
/* DIR/sensitivity.txt, the report of the plan's Sobol and Morris sweeps written when the
 * batch ends (with sensitivity.json beside it); NULL when the plan has none, or for a
 * shard (run the whole plan again after the merge: every run is done, the report is
 * written). */
HL_API const char *hl_batch_sensitivity_path(const hl_batch *b);

/* Take the runs recorded in the output folder with their current key as done (their
 * outcome is then hl_batch_outcome, reused = 1); without taking the folder's lock, for a
 * listing. hl_batch_execute does this itself, under the lock. */
HL_API void hl_batch_reuse(hl_batch *b);
/* The outcome of run i: state pending, running, ok or failed, with its message. */
HL_API const hl_run_outcome *hl_batch_outcome(const hl_batch *b, size_t i);
/* Run i is this batch's (always, but for a shard: hl_batch_opts.shard). */
HL_API int hl_batch_owns(const hl_batch *b, size_t i);
/* After hl_batch_execute or hl_batch_begin: run i was lost by an earlier batch on the
 * folder (its summary.json said "running": it was under way when that batch was killed or
 * lost a worker or rank) and has no record; it is done again. */
HL_API int hl_batch_was_lost(const hl_batch *b, size_t i);
HL_API size_t hl_batch_lost_count(const hl_batch *b);

/* The engine's steps, for a scheduler of its own (hoplite-mpi: rank 0 hands runs to other
 * processes, which run them in-process). hl_batch_execute is begin, the local worker pool
 * calling want / run / ended / tick, and end.
 *   hl_batch_begin: open the output folder, take the runs already done, write the first
 *     summary; `jobs` is what the summary says (0: as hl_batch_execute would).
 *   hl_batch_want: run i is to be done now (not done, this batch's); its stale results
 *     and record are removed and it shows as running. Call it once per run handed out.
 *   hl_batch_run, where the run is made (any process that opened the same plan): load,
 *     run, write the results and the record; returns the outcome packed into buf (at most
 *     cap bytes; hl_batch_result_max is enough), 0 when the record could not be written.
 *   hl_batch_ended, in the scheduler: the run's packed outcome (n bytes), or lost != NULL:
 *     no outcome came, lost says why (the run is recorded as failed in this batch's
 *     summary, and done again by the next).
 *   hl_batch_tick: rewrite the summary and report progress when due; call it often.
 *   hl_batch_end: the last summary. */
HL_API hl_status hl_batch_begin(hl_batch *b, int jobs, hl_diag *d);
HL_API int hl_batch_want(hl_batch *b, size_t i);
HL_API size_t hl_batch_result_max(const hl_batch *b);
HL_API size_t hl_batch_run(hl_batch *b, size_t i, void *buf, size_t cap);
/* hl_batch_run in a worker process of its own (hoplite/workers.h, forked for this run),
 * bounded by hl_batch_opts.timeout as a run of hl_batch_execute is: a run that crashes,
 * hangs past the timeout or exits takes only that process. Returns what hl_batch_run
 * returns, or 0 with why (at most whycap bytes) saying why there is no outcome, as
 * hl_batch_execute words it ("timed out: stopped after 2 s (--timeout)"); pass it to
 * hl_batch_ended as `lost`. */
HL_API size_t hl_batch_run_isolated(hl_batch *b, size_t i, void *buf, size_t cap, char *why,
                                    size_t whycap);
HL_API void hl_batch_ended(hl_batch *b, size_t i, const void *result, size_t n,
                           const char *lost, double wall);
HL_API int hl_batch_tick(hl_batch *b);
/* What run i is expected to take, s: the wall time an earlier batch recorded for it (with
 * any key: the model or plan may have changed since), NaN when none did. */
HL_API double hl_batch_cost(const hl_batch *b, size_t i);
HL_API hl_status hl_batch_end(hl_batch *b, hl_diag *d);

/* Join the shard summaries in out_dir (summary-K-of-N.json, K = 1..N, every one there, of
 * one plan) into out_dir/summary.json: what one batch of the whole plan writes, runs in
 * plan order, counts summed (jobs: the shards' sum; wall_s: the longest shard's). Takes
 * the folder's lock, so not while a shard still runs. *nshards: N. */
HL_API hl_status hl_batch_merge(const char *out_dir, const hl_limits *limits, int *nshards,
                                hl_diag *d);

/* Open the output folder and run every run not done yet (above). Returns HL_OK when every
 * run has an outcome (failed runs included: see hl_batch_outcome), or the failure that
 * stopped the batch: the folder cannot be created or is locked by another batch
 * (HL_ERR_IO), the summary cannot be written. */
HL_API hl_status hl_batch_execute(hl_batch *b, hl_diag *d);

#ifdef __cplusplus
}
#endif
#endif
