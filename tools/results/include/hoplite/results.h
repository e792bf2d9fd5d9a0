/* hoplite — result writers (JSON, CSV, MAT-files), the run summary, and atomic output files.
 *
 * These functions read a model after hl_model_run() (or after a run that failed midway:
 * what was logged so far is written, marked incomplete). They never print; problems go to
 * the hl_diag list the caller passes and come back as a status.
 */
#ifndef HOPLITE_TOOLS_RESULTS_H
#define HOPLITE_TOOLS_RESULTS_H

#include <stdio.h>

#include <hoplite/api.h>
#include <hoplite/files.h>
#include <hoplite/hoplite.h>

/* ------------------------------------------------------------------- statistics ---- */

/* Summary of one logged variable over the logged samples. min, max and mean are taken over
 * the finite samples only; final is the last sample as logged (may be NaN or Inf). All are
 * NaN when there is no sample (or, for min/max/mean, no finite one). nonfinite counts the
 * samples that are NaN or Inf. */
typedef struct hl_var_stats {
    double min, max, final, mean;
    size_t nonfinite;
} hl_var_stats;

HL_API hl_var_stats hl_stats_compute(const double *v, size_t n);

/* ------------------------------------------------------------ JSON / CSV / MAT ---- */

/* Length of a run id's text with its NUL: 32 hexadecimal digits. */
#define HL_RUN_ID_SIZE 33

/* What a results file records about the run besides the model's own data. */
typedef struct hl_results_meta {
    hl_sim_settings settings; /* start, stop, step as used (s) */
    const hl_diag *messages;  /* every message of the run, written to "messages" */
    const char *run_id;       /* the id every file of this run carries (hl_run_id_make), or
                                 NULL for none */
} hl_results_meta;

/* A new run id into buf (HL_RUN_ID_SIZE bytes): 128 random bits as 32 lowercase hex
 * digits. The JSON, CSV and MAT-file of one run carry the same one, so files of different
 * runs side by side (a run killed between writing two of them) are told apart. */
HL_API char *hl_run_id_make(char *buf);

typedef enum hl_results_format {
    HL_RESULTS_AUTO = 0, /* by the path's extension: .mat, .csv, else JSON */
    HL_RESULTS_JSON,
    HL_RESULTS_CSV,
    HL_RESULTS_MAT
} hl_results_format;

HL_API hl_results_format hl_results_format_of(const char *path);
HL_API const char *hl_results_format_name(hl_results_format f); /* "JSON", "CSV", ... */

typedef struct hl_write_opts {
    hl_results_format format; /* AUTO: from the extension */
    int mat_version;          /* 5 or 73 (7.3, HDF5); 0: 5 unless a column would pass
                                 version 5's 2 GiB per variable */
    int sync;                 /* fsync the file (and its folder) before the rename: it then
                                 survives a power cut too. Off by default: results can be
                                 made again, and the fsync of a large file costs far more
                                 than writing it; a kill never leaves a part of a file
                                 either way (hoplite/files.h) */
} hl_write_opts;

/* Write the results of m to `path` in one format (wo may be NULL: by the extension,
 * version 5 MAT-files), as an atomic output file (hoplite/files.h: a regular file is
 * replaced only when complete, links and devices are written through, "-" is standard
 * output). Failures name the path and the system's reason: HL_ERR_WRITE (exit code 4),
 * or HL_ERR_NOMEM; an earlier file at `path` is then left as it was. */
HL_API hl_status hl_results_write(const hl_model *m, const hl_results_meta *meta,
                                  const char *path, const hl_write_opts *wo, hl_diag *d);

/* Results streamed to one file as the run makes them, for runs whose samples do not fit in
 * memory (docs/cli.md, "Streamed runs"): CSV, or a MAT-file of version 7.3. Use:
 *   hl_results_stream_open(path, wo, &meta, &st, d);    before hl_job_init
 *   opts.run.sink = hl_results_stream_sink(st);         the kernel's results sink
 *   hl_job_init, hl_job_run ...                         blocks are written as they come
 *   hl_results_stream_close(st, m, d);                  after the run (any outcome)
 * The file is an atomic output file: it replaces an earlier one only at the close (a run
 * stopped or failed midway is written, marked incomplete). meta must outlive the stream.
 * JSON cannot be streamed (HL_ERR_USAGE), nor a MAT-file of version 5. A write that fails
 * during the run is seen with hl_results_stream_failed (stop the run then) and reported
 * by the close, naming the path and the reason. */
typedef struct hl_results_stream hl_results_stream;
HL_API hl_status hl_results_stream_open(const char *path, const hl_write_opts *wo,
                                        const hl_results_meta *meta,
                                        hl_results_stream **out, hl_diag *d);
HL_API const hl_results_sink *hl_results_stream_sink(hl_results_stream *s);
HL_API int hl_results_stream_failed(const hl_results_stream *s);
/* Samples written so far; the statistics of logged variable i over them. */
HL_API size_t hl_results_stream_samples(const hl_results_stream *s);
HL_API hl_var_stats hl_results_stream_stats(const hl_results_stream *s, size_t i);
/* Finish the file (CSV marked complete when the run was; a MAT-file's metadata), commit
 * it, free the stream. */
HL_API hl_status hl_results_stream_close(hl_results_stream *s, const hl_model *m,
                                         hl_diag *d);
/* Remove what was written, free the stream (NULL: nothing). */
HL_API void hl_results_stream_abort(hl_results_stream *s);

/* Write the results document (docs/cli.md, "JSON results"):
 *   {"format":"hoplite-results","version":1,"model","hoplite_version","simulation",
 *    "parameters","time","variables","summary","messages"}
 * to an open stream. Numbers are written in the shortest form that reads back to the same
 * double; NaN and Inf are written as null and a warning saying how many values that
 * concerned is added to "messages". A failed write is HL_ERR_WRITE with the system's
 * reason (hl_results_write also names the file). */
HL_API hl_status hl_results_write_json(const hl_model *m, const hl_results_meta *meta, FILE *f,
                                       hl_diag *d);

/* Write CSV: a comment line "# hoplite-results version=1 run_id=ID complete=true|false",
 * a header row of full names ("time" first), a row of SI units ("s" first), then one row
 * per sample; numbers in the shortest form that reads back (NaN and Inf as "nan", "inf",
 * "-inf"). Names containing a comma, a quote or a line break are quoted (RFC 4180). */
HL_API hl_status hl_results_write_csv(const hl_model *m, const hl_results_meta *meta, FILE *f,
                                      hl_diag *d);

/* Shortest decimal text of x that strtod() reads back to exactly x ("null" for NaN and
 * Inf), laid out as printf's %.Pg with P = max(15, digits). buf must hold at least 32
 * bytes. Returns buf. */
HL_API char *hl_json_number(double x, char *buf, size_t n);

#endif
