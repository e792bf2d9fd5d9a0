/* hoplite batch — what a batch keeps on disk (docs/batch.md, "Output folder"):
 *
 *   DIR/NAME.json                 the results of run NAME (hoplite-results, results.h)
 *   DIR/.hoplite-batch/NAME.json  the run's record: its key, status, message, wall time,
 *                                 metrics and the size of its results file
 *   DIR/summary.json              every run of the plan, rewritten as runs complete
 *
 * A run is done when its record exists and carries the run's current key: a hash of
 * everything that decides its results (the base model file's bytes, the plan's settings,
 * log list and metrics, the --plugin paths and the run's overrides). Every file is written
 * atomically (hl_out_open / hl_out_commit), the results before the record, so a record
 * never points at a missing or partial results file. Nothing here prints.
 */
#ifndef HOPLITE_TOOLS_BATCH_STORE_H
#define HOPLITE_TOOLS_BATCH_STORE_H

#include <hoplite/api.h>
#include <hoplite/batch_plan.h>

/* Folder of the run records inside the output folder. */
#define HL_BATCH_STATE_DIR ".hoplite-batch"

typedef enum hl_run_state {
    HL_RUN_PENDING,
    HL_RUN_RUNNING,
    HL_RUN_OK,
    HL_RUN_FAILED
} hl_run_state;

typedef struct hl_run_outcome {
    hl_run_state state;
    int exit_code;            /* the run's exit code class (0 ok, 1 failed, 3 bad input) */
    char *message;            /* owned; the first error of a failed run, NULL when none */
    double wall_s;            /* load + run + write, s */
    int has_results;          /* a results file was written (also for a run failed midway) */
    long long results_bytes;  /* its size, checked when the record is reused */
    char results_hash[17];    /* FNV-1a 64 of its bytes, hex (hl_batch_hash_file): checked
                                 too, so that bytes changed in place are not reused */
    double *metrics;          /* owned; one per plan metric, NaN when undefined */
    int reused;               /* taken from an earlier batch's record */
    int recorded;             /* the worker wrote its record (not a crash or timeout) */
} hl_run_outcome;

HL_API void hl_run_outcome_clear(hl_run_outcome *o);

/* FNV-1a, 64 bits (Fowler, Noll, Vo), over n bytes, continuing from h (start with
 * HL_FNV_OFFSET). */
#define HL_FNV_OFFSET 0xcbf29ce484222325ULL
HL_API uint64_t hl_fnv1a(uint64_t h, const void *data, size_t n);
/* The FNV-1a 64 of a regular file's bytes as 16 hex digits into out, and its size into
 * *bytes, read in blocks (a results file may be large). 0 when it is not a regular file or
 * cannot be read. A checksum against accidents (a file overwritten, truncated, edited), not
 * against someone who means to forge one. */
HL_API int hl_batch_hash_file(const char *path, char out[17], long long *bytes);

/* The part of every run's key shared by the whole plan: the model file's bytes, the
 * settings, the final log list, the metrics and the plug-in paths. */
HL_API uint64_t hl_batch_base_key(const hl_plan *p, const void *model, size_t nmodel,
                                  const char *const *logs, size_t nlogs,
                                  const char *const *plugins, size_t nplugins);
/* The key of run i: the base key and the run's overrides, as 16 hex digits. */
HL_API void hl_batch_run_key(const hl_plan *p, size_t i, uint64_t base, char out[17]);

/* Write the record of run i to `path` (atomically). */
HL_API hl_status hl_batch_write_record(const char *path, const hl_plan *p, size_t i,
                                       const char *key, const hl_run_outcome *o, hl_diag *d);
/* Read the record of run i: 1 when it exists, parses, names run i, carries `key` (NULL: any
 * key) and says "ok" or "failed" (o filled, recorded = 1); 0 otherwise (o untouched). */
HL_API int hl_batch_read_record(const char *path, const hl_plan *p, size_t i, const char *key,
                                hl_run_outcome *o);

/* What summary.json says about the batch as a whole. */
typedef struct hl_batch_info {
    const char *out_dir;
    int jobs;
    double wall_s; /* this invocation so far */
    int finished;  /* the scheduler has stopped (every run has an outcome, or it gave up) */
    int shard, nshards; /* a shard's summary (nshards > 0): its runs only */
    const char *const *metric_units; /* per plan metric, its SI unit ("" none); may be NULL */
} hl_batch_info;

/* Write summary.json (atomically): the batch's counts and every run with its overrides,
 * status, message, wall time, results file and metrics. */
HL_API hl_status hl_batch_write_summary(const char *path, const hl_plan *p,
                                        const hl_run_outcome *outs, const hl_batch_info *info,
                                        hl_diag *d);

/* The same, for a batch that rewrites it as runs complete: each run's entry is rendered
 * again only after hl_summary_changed (the plan must outlive the hl_summary). */
typedef struct hl_summary hl_summary;
HL_API hl_summary *hl_summary_create(const hl_plan *p);
HL_API void hl_summary_destroy(hl_summary *s);
HL_API void hl_summary_changed(hl_summary *s, size_t i);
HL_API hl_status hl_summary_write(hl_summary *s, const char *path, const hl_run_outcome *outs,
                                  const hl_batch_info *info, hl_diag *d);

/* summary.csv from summary.json (atomically; docs/batch.md "summary.csv"): a row per run
 * with its name, group, status, exit code, one column per overridden parameter (the
 * number, with its unit in the header when every run's value has the same one; else the
 * value as written), one per metric (with its unit), its wall time and message. */
/* An override's value as written, "0.5 L" or "1e-11": its number and the unit after it
 * ("" for none); 0 for anything else (an expression). */
HL_API int hl_batch_value_number(const char *v, double *x, const char **unit);
HL_API hl_status hl_batch_write_csv(const char *summary_json, const char *csv,
                                    const hl_limits *limits, hl_diag *d);

/* A run's outcome as bytes, from where it ran to the batch (a worker's pipe, an MPI
 * message): hl_run_outcome_pack writes it to buf and returns its size (0 when cap cannot
 * hold even its fixed part; a message too long for cap is cut); hl_run_outcome_unpack
 * reads it back (1; o filled, recorded = 1) or refuses anything else (0). */
HL_API size_t hl_run_outcome_pack_max(size_t nmetrics); /* a cap that cuts no message
                                                          * shorter than 4 KiB */
HL_API size_t hl_run_outcome_pack(const hl_run_outcome *o, size_t nmetrics, void *buf,
                                  size_t cap);
HL_API int hl_run_outcome_unpack(const void *buf, size_t n, size_t nmetrics,
                                 hl_run_outcome *o);

#endif
