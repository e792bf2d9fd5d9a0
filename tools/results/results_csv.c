/* hoplite — CSV results (docs/cli.md, "CSV results").
 *
 * Line 1: "# hoplite-results version=1 run_id=ID complete=true|false" (a comment line, as
 * numpy, pandas and hoplite's reader skip them); row 1: "time" and the full names of the
 * logged variables; row 2: their SI units ("s" first; a dimensionless signal has an empty
 * unit); then one row per logged sample. Numbers are the shortest text that reads back to
 * the same double (results_num.c); NaN and Inf are "nan", "inf", "-inf". Lines end in
 * "\n". Written through one 64 KiB buffer, row by row: memory does not grow with the run.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

#include "results_priv.h"

/* A field, quoted as RFC 4180 asks when it holds a separator, a quote or a line break. */
static void csv_field(hl_wbuf *w, const char *s)
{
    if (!s)
        s = "";
    if (!strpbrk(s, ",\"\r\n")) {
        hl_wb_str(w, s);
        return;
    }
    hl_wb_char(w, '"');
    for (const char *p = s; *p; p++) {
        if (*p == '"')
            hl_wb_char(w, '"');
        hl_wb_char(w, *p);
    }
    hl_wb_char(w, '"');
}

void hl_csv_head(hl_wbuf *w, const hl_model *m, const hl_results_meta *meta, int complete)
{
    size_t nv = hl_results_nvars(m);
    hl_wb_str(w, "# hoplite-results version=1");
    if (meta && meta->run_id) {
        hl_wb_str(w, " run_id=");
        hl_wb_str(w, meta->run_id);
    }
    /* "true " and "false": the same width, so that a streamed file can be marked complete
     * in place at the end (hl_results_stream) */
    hl_wb_str(w, complete ? " complete=true \n" : " complete=false\n");
    hl_wb_str(w, "time");
    for (size_t i = 0; i < nv; i++) {
        hl_wb_char(w, ',');
        csv_field(w, hl_results_name(m, i));
    }
    hl_wb_str(w, "\ns");
    for (size_t i = 0; i < nv; i++) {
        hl_wb_char(w, ',');
        csv_field(w, hl_results_unit(m, i));
    }
    hl_wb_char(w, '\n');
}

void hl_csv_rows(hl_wbuf *w, const double *t, const double *const *cols, size_t ncols,
                 size_t k0, size_t k1)
{
    for (size_t k = k0; k < k1 && !w->err; k++) {
        hl_wb_num(w, t[k], 0);
        for (size_t i = 0; i < ncols; i++) {
            hl_wb_char(w, ',');
            hl_wb_num(w, cols[i][k], 0);
        }
        hl_wb_char(w, '\n');
    }
}

int hl_results_csv_to(const hl_model *m, const hl_results_meta *meta, FILE *f)
{
    hl_wbuf *w = malloc(sizeof *w);
    size_t nv = hl_results_nvars(m), ns = hl_results_nsamples(m);
    const double **cols = malloc((nv ? nv : 1) * sizeof *cols);
    if (!w || !cols) {
        free(w);
        free(cols);
        return ENOMEM;
    }
    for (size_t i = 0; i < nv; i++)
        cols[i] = hl_results_values(m, i);
    w->f = f;
    w->n = 0;
    w->err = 0;
    hl_csv_head(w, m, meta, hl_model_complete(m));
    hl_csv_rows(w, hl_results_time(m), cols, nv, 0, ns);
    hl_wb_flush(w);
    int err = w->err;
    free(w);
    free(cols);
    if (!err && ferror(f))
        err = EIO;
    return err;
}

hl_status hl_results_write_csv(const hl_model *m, const hl_results_meta *meta, FILE *f,
                               hl_diag *d)
{
    return hl_results_to_stream(m, meta, f, HL_RESULTS_CSV, d);
}
