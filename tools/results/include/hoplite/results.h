/* hoplite CLI — result writers (JSON, CSV), the run summary, and atomic output files.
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

/* ------------------------------------------------------------------ JSON / CSV ---- */

/* What a results file records about the run besides the model's own data. */
typedef struct hl_results_meta {
    hl_sim_settings settings; /* start, stop, step as used (s) */
    const hl_diag *messages;  /* every message of the run, written to "messages" */
} hl_results_meta;

/* Write the results document (docs/cli.md, "JSON results"):
 *   {"format":"hoplite-results","version":1,"model","hoplite_version","simulation",
 *    "parameters","time","variables","summary","messages"}
 * Numbers are written in the shortest form that reads back to the same double (15, 16 or
 * 17 significant digits); NaN and Inf are written as null and a warning saying how many
 * values that concerned is added to "messages". */
HL_API hl_status hl_results_write_json(const hl_model *m, const hl_results_meta *meta, FILE *f,
                                       hl_diag *d);

/* Write CSV: a header row of full names ("time" first), a row of SI units ("s" first),
 * then one row per sample; numbers with %.17g (NaN and Inf as "nan", "inf", "-inf").
 * Names containing a comma, a quote or a line break are quoted (RFC 4180). */
HL_API hl_status hl_results_write_csv(const hl_model *m, FILE *f, hl_diag *d);

/* Shortest decimal text of x that strtod() reads back to exactly x ("null" for NaN and
 * Inf). buf must hold at least 32 bytes. Returns buf. */
HL_API char *hl_json_number(double x, char *buf, size_t n);

#endif
