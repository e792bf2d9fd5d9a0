/* hoplite CLI — reading results back: hoplite results JSON and CSV (the formats written by
 * results_json.c and results_csv.c, docs/cli.md) and measured data as CSV with a time
 * column. Used by `hoplite plot` and by tools that compare runs with measurements.
 *
 * A dataset is a time vector and named columns of the same length, each with a unit
 * string (SI for hoplite results; as written for measured data; "" when none). JSON null
 * and CSV "nan" read as NaN. Problems go to the diag list with the file and line; these
 * functions never print.
 */
#ifndef HOPLITE_TOOLS_RESULTS_READ_H
#define HOPLITE_TOOLS_RESULTS_READ_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/status.h>

typedef struct hl_dataset {
    char *source;    /* the file read (owned) */
    char *model;     /* model name from a JSON results file, else NULL */
    size_t n;        /* samples */
    double *time;    /* [n], s */
    size_t nvars;
    char **names;    /* [nvars] full names ("gauge.out") or CSV column headers */
    char **units;    /* [nvars] unit strings, "" when unknown or dimensionless */
    double **values; /* [nvars][n] */
    int complete;    /* the run reached its stop time: JSON "simulation.complete", CSV
                        "complete=" of its comment line, MAT hoplite.complete; 1 when the
                        file does not say (measured data) */
    char *run_id;    /* the run's id (hl_run_id_make) when the file has one, else NULL */
    char **display_units; /* [nvars] the netlist's display unit of each variable (JSON
                             "display_unit"), NULL each when none; NULL for files without
                             any (CSV, MAT, measured data) */
} hl_dataset;

/* Read a results file: a MAT-file (version 5 or 7.3) when it starts with MATLAB's header
 * (hoplite's layout, docs/cli.md; or any MAT-file with a double vector 'time' or 't', its
 * other vectors of that length as columns without units); JSON when its first non-blank
 * byte is '{'; else CSV. The CSV form
 * (results_csv.c, and most measured data):
 *   - row 1: column names; the time column is the one named "time" or "t" (any case),
 *     else the first column;
 *   - row 2: units, when its first field is not a number (hoplite writes "s" there);
 *     a header "name [unit]" also gives the unit;
 *   - then one row of numbers per sample ("nan", "inf" accepted), fields separated by
 *     commas (or semicolons when the header has no comma), RFC 4180 quotes allowed.
 * Empty files, files with no samples, ragged rows and times that go backwards are errors
 * naming the file and line. On failure *out is NULL. */
HL_API hl_status hl_dataset_read(const char *path, hl_dataset **out, hl_diag *d);
HL_API void hl_dataset_free(hl_dataset *ds);

/* Column index by name, or -1. */
HL_API long hl_dataset_find(const hl_dataset *ds, const char *name);
/* A column name close to `name` (for "did you mean"), or NULL. */
HL_API const char *hl_dataset_suggest(const hl_dataset *ds, const char *name);

#endif
