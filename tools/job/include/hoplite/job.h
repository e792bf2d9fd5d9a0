/* hoplite — the job layer: load a model, apply overrides, choose logs, initialise, run with
 * progress, read the results. Every command of the `hoplite` program and every embedder goes
 * through it (docs/api.md).
 *
 * A job is what to run and how: one options record, passed explicitly (there is no
 * process-wide setting anywhere in the library), and the registry of component types it
 * made from them (the built-in library, then the plug-ins of the options). Each
 * hl_job_load() builds a fresh model from the model file with the options applied:
 *   1. read the file: a Hopsan model (.hmf, imported) or a hoplite netlist, with the
 *      options' limits; the plug-ins a netlist names are loaded into the job's registry;
 *   2. the simulation settings of the options (stop, step, samples) replace the file's;
 *   3. the options' overrides, then the call's own, in order, each with the place it came
 *      from (messages point there: "--set orifice.Kc=abc: ..."); every one is applied so that
 *      all bad ones are reported at once;
 *   4. the options' log list, when it has names, replaces the model's <log> list.
 * Then hl_job_init() compiles it with the options' run settings and hl_job_run() runs it,
 * calling a progress function between chunks of steps; the function can stop the run,
 * which keeps the samples logged so far (marked incomplete). Results are read with the
 * hl_results_* calls of model.h and written with results.h.
 *
 * Messages go to the hl_diag list the caller passes; nothing is printed. A model keeps its
 * list (it must outlive the model); a job must outlive the models loaded from it.
 *
 * Threads: a job and the models loaded from it are used by one thread at a time (loading
 * may add plug-ins to the job's registry). Separate jobs and their models are independent:
 * two threads may each load and run their own models at the same time.
 */
#ifndef HOPLITE_JOB_H
#define HOPLITE_JOB_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/hmf.h>
#include <hoplite/limits.h>
#include <hoplite/model.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One parameter override. */
typedef struct hl_override {
    const char *name;  /* full parameter name ("orifice.Kc", "p_sys", "load.cyl.A_1");
                          NULL: `value` is the whole "NAME=VALUE" */
    const char *value; /* as a netlist writes it: "2e-11", "200 bar", "p_sys/2" */
    hl_where where;    /* where it came from ("--set ...", "plan.json: run 'r3'") */
} hl_override;

/* Everything a job needs, in one record. Start from hl_job_opts_default(); strings and
 * arrays are copied by hl_job_create, so they need not outlive the call. */
typedef struct hl_job_opts {
    const char *model;          /* the model file: netlist, or Hopsan model (.hmf) */
    hl_limits limits;           /* limits of every reader and of the results buffers (a field
                                   0 takes its default; hoplite/limits.h) */
    const char *const *plugins; /* plug-ins loaded into the registry first, in order: always
                                   loaded (the caller chose them) */
    size_t nplugins;
    /* Trust (docs/robustness.md, "Trust"; hoplite/limits.h): what opening the model may load
     * and read beyond the model file. Zero (the default) is the safe policy: a plug-in a
     * netlist names is refused (HL_ERR_DENIED at its <plugin> element) unless one of the
     * same file name is in `plugins`, and subsystem and data files (tables, lookups)
     * outside the model file's folder tree are refused (HL_ERR_DENIED, naming the path).
     * The command line's --allow-plugins, --plugin-dir DIR and --allow-paths set it. */
    hl_trust trust;
    hl_run_opts run;            /* threads, exact_threads, check_every; a max_log_bytes of 0
                                   takes limits' memory limit */
    int has_stop, has_step, has_samples; /* which settings replace the model file's */
    double stop, step;          /* s */
    long samples;
    const hl_override *overrides; /* applied to every model loaded, in order */
    size_t noverrides;
    const char *const *logs;    /* full variable names; when nlogs > 0 they replace the
                                   model's <log> list */
    size_t nlogs;
    hl_where logs_where;        /* where the log list came from (messages about a name) */
    const char *model_text;     /* a netlist's text to read instead of a file (NULL: read
                                   `model`); `model` then names it in messages (NULL:
                                   "<memory>") and relative paths in it are relative to the
                                   current directory (its folder tree is the one files are
                                   confined to); copied. <plugin> elements of the text are
                                   not loaded: pass the plug-ins in `plugins` */
    size_t model_text_len;      /* bytes of model_text */
} hl_job_opts;

typedef struct hl_job hl_job;

/* Defaults: no model, default limits, no plug-in, hl_run_opts_default(), the model's own
 * settings, no override, the model's own log list. */
HL_API hl_job_opts hl_job_opts_default(void);

/* Make a job (*out): copy the options, create a registry with the built-in library and
 * load the options' plug-ins into it. On failure *out is NULL and the status says why, with
 * the reasons in d (a plug-in that does not load: hl_plugin_load's status; the unit system
 * does not load; out of memory). Destroy with hl_job_destroy after every model loaded
 * from it. */
HL_API hl_status hl_job_create(const hl_job_opts *o, hl_diag *d, hl_job **out);
HL_API void hl_job_destroy(hl_job *j);

/* The job's copy of its options (model, plug-ins, overrides: the job's strings). */
HL_API const hl_job_opts *hl_job_options(const hl_job *j);
/* The registry: the built-in types, the options' plug-ins and those netlists loaded. */
HL_API hl_registry *hl_job_registry(hl_job *j);
/* The run options hl_job_init uses: the options' run record, with max_log_bytes taken
 * from the memory limit when it is 0. For a caller that initialises with other threads. */
HL_API hl_run_opts hl_job_run_opts(const hl_job *j);

/* What one load changes beyond the job's options: more overrides, and settings and a log
 * list that replace the job's (for a caller that runs one job with other settings each time,
 * such as the Python package). Start from hl_job_load_opts_default(): nothing changed. The
 * strings need only live during the call. */
typedef struct hl_job_load_opts {
    const hl_override *overrides; /* applied after the job's, in order */
    size_t noverrides;
    int has_stop, has_step, has_samples; /* which settings replace the job's and the file's */
    double stop, step;            /* s */
    long samples;
    const char *const *logs;      /* when nlogs > 0, replaces the job's and the model's list */
    size_t nlogs;
    hl_where logs_where;
} hl_job_load_opts;

HL_API hl_job_load_opts hl_job_load_opts_default(void);

/* Load the options' model into a new model (*out), applying settings, the options'
 * overrides, then `extra` (nextra of them, may be NULL), then the log list (steps 1-4
 * above). info (may be NULL) receives the import's side table for a Hopsan model
 * (hl_hmf_resolve; NULL for a netlist), freed by the caller with hl_hmf_info_free.
 * On failure *out (and *info) is NULL and d holds every problem found, each with its
 * file:line or the override's place; the status is that of the first. */
HL_API hl_status hl_job_load(hl_job *j, const hl_override *extra, size_t nextra, hl_diag *d,
                             hl_model **out, hl_hmf_info **info);
/* hl_job_load with lo's settings, overrides and log list (lo NULL: hl_job_load's). */
HL_API hl_status hl_job_load_with(hl_job *j, const hl_job_load_opts *lo, hl_diag *d,
                                  hl_model **out, hl_hmf_info **info);

/* Compile m (hl_model_init) with hl_job_run_opts(j). */
HL_API hl_status hl_job_init(const hl_job *j, hl_model *m);
/* Check m as hl_job_init would, without keeping the compiled model (hl_model_check_opts). */
HL_API hl_status hl_job_check(const hl_job *j, hl_model *m);

/* Progress of a run, given to the progress function after every chunk of steps. */
typedef struct hl_progress {
    long steps_done;  /* steps taken so far */
    long steps_total; /* steps of the whole run */
    double time;      /* simulation time reached, s */
    double wall;      /* wall time since hl_job_run began, s */
} hl_progress;

/* Called between chunks of steps; return 0 to go on, nonzero to stop the run there. */
typedef int (*hl_progress_fn)(void *ctx, const hl_progress *p);

/* Wall time hl_job_run aims at per chunk of steps, s: the progress function is called about
 * this often (a chunk is never less than one step, so a model slower than this per step is
 * called after each step). */
#define HL_JOB_CHUNK_SECONDS 0.01

/* Run an initialised model to its stop time, in chunks of steps (hl_model_step), calling
 * fn(ctx, ...) after each chunk (fn may be NULL: no calls). Stepping in chunks gives
 * bit-identical results to one hl_model_run. Then finishes the model (hl_model_finish).
 * Returns HL_OK, the failure of the run (the samples logged up to it are kept and
 * hl_model_complete() is 0), or HL_ERR_STOPPED when fn asked to stop: the samples logged so
 * far are kept, the model is marked incomplete and a warning saying at what time it
 * stopped is in the model's diag list. */
HL_API hl_status hl_job_run(hl_model *m, hl_progress_fn fn, void *ctx);

#ifdef __cplusplus
}
#endif
#endif
