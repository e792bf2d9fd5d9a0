/* hoplite — results streamed to a file as the run makes them (hoplite/results.h,
 * hl_results_stream): the kernel's results sink (hl_results_sink, model.h) hands blocks
 * of samples, written at once to a CSV file or appended to the columns of a MAT-file
 * (version 7.3, whose HDF5 datasets grow). Memory is one block and one 64 KiB buffer,
 * whatever the length of the run. The output is an atomic output file (hoplite/files.h):
 * it replaces an earlier file only when closed complete or stopped.
 *
 * CSV: the comment line is written with complete=false, and rewritten in place to
 * complete=true (same width) when the run completed, if the file is a regular one; to a
 * device, FIFO or standard output a last line "# complete=true" says it instead.
 * MAT-file: the hoplite struct (with complete and the samples' count) is written at the
 * close, after the columns.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/results.h>

#include "results_priv.h"

struct hl_results_stream {
    hl_results_format fmt;
    char *path;   /* the output as given (owned) */
    int sync;     /* hl_write_opts.sync */
    int opened;   /* out is open (start): not before the first block, see open */
    hl_out_file out;
    hl_results_sink sink;
    const hl_results_meta *meta;
    int started;  /* the header (CSV) or the file (MAT) is written */
    int err;      /* errno of the first failure, 0: none */
    char reason[256];
    size_t nsamples;
    /* per variable statistics, for the summary (time is not among them) */
    size_t nvars;
    hl_var_stats *stats;
    double *sum; /* of the finite samples */
    size_t *nfinite;
    /* CSV */
    hl_wbuf *w;
    long complete_at; /* offset of "false" in the comment line, -1: none */
    /* MAT 7.3: samples gathered per column and appended MAT_BLOCK at a time (each append
     * is an HDF5 dataset extension per column: worth doing for many samples at once,
     * whatever block size the kernel hands) */
    hl_mat_stream *mat;
    double *cols; /* [(nvars + 1) * MAT_BLOCK]: time, then each variable */
    size_t ncols_held;
};

enum { MAT_BLOCK = 4096 };

static int fail(hl_results_stream *s, int err, const char *reason);

/* Append the gathered samples to the MAT-file's columns. 0, or -1 with the reason kept. */
static int mat_flush(hl_results_stream *s)
{
    char why[256];
    size_t n = s->ncols_held;
    for (size_t i = 0; n && i <= s->nvars; i++)
        if (hl_mat_stream_append(s->mat, i, s->cols + i * MAT_BLOCK, n, why, sizeof why) != 0)
            return fail(s, EIO, why);
    s->ncols_held = 0;
    return 0;
}

static void stats_block(hl_results_stream *s, size_t nv, size_t n, const double *rows)
{
    for (size_t k = 0; k < n; k++)
        for (size_t i = 0; i < nv; i++) {
            double v = rows[k * nv + i];
            hl_var_stats *st = &s->stats[i];
            st->final = v;
            if (!isfinite(v)) {
                st->nonfinite++;
                continue;
            }
            if (s->nfinite[i] == 0 || v < st->min)
                st->min = v;
            if (s->nfinite[i] == 0 || v > st->max)
                st->max = v;
            s->sum[i] += v;
            s->nfinite[i]++;
        }
}

static int fail(hl_results_stream *s, int err, const char *reason)
{
    if (!s->err) {
        s->err = err ? err : EIO;
        snprintf(s->reason, sizeof s->reason, "%s", reason ? reason : strerror(s->err));
    }
    return -1;
}

/* Open the output file; 0, or -1 with the reason kept. */
static int open_out(hl_results_stream *s)
{
    hl_diag *d = hl_diag_create();
    if (!d)
        return fail(s, ENOMEM, NULL);
    hl_status st = s->fmt == HL_RESULTS_MAT ? hl_out_open_named(&s->out, s->path, "MAT-file", d)
                                            : hl_out_open(&s->out, s->path, "CSV results", d);
    if (st != HL_OK) {
        size_t n = hl_diag_count(d);
        fail(s, st == HL_ERR_NOMEM ? ENOMEM : EIO, n ? hl_diag_get(d, n - 1)->text : NULL);
        hl_diag_destroy(d);
        return -1;
    }
    hl_diag_destroy(d);
    s->opened = 1;
    s->out.no_sync = !s->sync;
    if (s->fmt == HL_RESULTS_CSV) {
        s->w = malloc(sizeof *s->w);
        if (!s->w)
            return fail(s, ENOMEM, NULL);
        s->w->f = s->out.f;
        s->w->n = 0;
        s->w->err = 0;
    }
    return 0;
}

static int start(hl_results_stream *s, const hl_model *m)
{
    if (open_out(s) != 0)
        return -1;
    size_t nv = hl_results_nvars(m);
    s->nvars = nv;
    s->stats = calloc(nv ? nv : 1, sizeof *s->stats);
    s->sum = calloc(nv ? nv : 1, sizeof *s->sum);
    s->nfinite = calloc(nv ? nv : 1, sizeof *s->nfinite);
    if (!s->stats || !s->sum || !s->nfinite)
        return fail(s, ENOMEM, NULL);
    for (size_t i = 0; i < nv; i++)
        s->stats[i].min = s->stats[i].max = s->stats[i].final = s->stats[i].mean = NAN;
    s->started = 1;
    if (s->fmt == HL_RESULTS_CSV) {
        hl_csv_head(s->w, m, s->meta, 0);
        /* the comment line is the file's first: " complete=false\n" ends it */
        const char *eol = memchr(s->w->buf, '\n', s->w->n);
        s->complete_at = eol ? (long)(eol - s->w->buf) - 5 : -1;
        return 0;
    }
    char why[256];
    s->cols = malloc((nv + 1) * MAT_BLOCK * sizeof *s->cols);
    if (!s->cols)
        return fail(s, ENOMEM, NULL);
    s->mat = hl_mat_stream_open(s->out.named, m, why, sizeof why);
    if (!s->mat)
        return fail(s, EIO, why);
    return 0;
}

static int on_block(void *ctx, const hl_model *m, size_t first, size_t n, const double *t,
                    const double *rows)
{
    hl_results_stream *s = ctx;
    (void)first;
    if (s->err)
        return -1;
    if (!s->started && start(s, m) != 0)
        return -1;
    size_t nv = s->nvars;
    stats_block(s, nv, n, rows);
    s->nsamples += n;
    if (s->fmt == HL_RESULTS_CSV) {
        hl_wbuf *w = s->w;
        for (size_t k = 0; k < n && !w->err; k++) {
            hl_wb_num(w, t[k], 0);
            for (size_t i = 0; i < nv; i++) {
                hl_wb_char(w, ',');
                hl_wb_num(w, rows[k * nv + i], 0);
            }
            hl_wb_char(w, '\n');
        }
        if (w->err)
            return fail(s, w->err, NULL);
        return 0;
    }
    /* MAT: gathered per column, appended MAT_BLOCK samples at a time */
    for (size_t k = 0; k < n; k++) {
        double *c = s->cols + s->ncols_held;
        c[0] = t[k];
        for (size_t i = 0; i < nv; i++)
            c[(i + 1) * MAT_BLOCK] = rows[k * nv + i];
        if (++s->ncols_held == MAT_BLOCK && mat_flush(s) != 0)
            return -1;
    }
    return 0;
}

hl_status hl_results_stream_open(const char *path, const hl_write_opts *wo,
                                 const hl_results_meta *meta, hl_results_stream **out,
                                 hl_diag *d)
{
    *out = NULL;
    hl_results_format fmt = wo && wo->format != HL_RESULTS_AUTO ? wo->format
                                                                : hl_results_format_of(path);
    if (fmt == HL_RESULTS_JSON)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_file(path, 0),
                             "JSON results cannot be streamed (their arrays are per "
                             "variable); stream to a CSV file or a MAT-file");
    if (fmt == HL_RESULTS_MAT && wo && wo->mat_version == 5)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_file(path, 0),
                             "a streamed MAT-file is version 7.3 (version 5 cannot grow)");
    /* Nothing is opened yet: the output file is opened by the first block (or the close,
     * when no sample came). A sink used only if needed (hl_results_sink.only_if_needed) is
     * dropped when the run fits in memory, and the results are then written at the end:
     * a FIFO or device opened here would have had an end of file already (its reader
     * gone, the final write blocked), and matio need not be loaded for a version 5 file
     * (results_mat5.c). A path that cannot be written is reported at the first block,
     * which stops the run (hl_results_stream_failed). */
    hl_results_stream *s = calloc(1, sizeof *s);
    if (s)
        s->path = strdup(path);
    if (!s || !s->path) {
        free(s);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    s->fmt = fmt;
    s->meta = meta;
    s->sync = wo && wo->sync;
    s->complete_at = -1;
    s->sink.block = on_block;
    s->sink.ctx = s;
    s->sink.block_samples = 4096;
    *out = s;
    return HL_OK;
}

const hl_results_sink *hl_results_stream_sink(hl_results_stream *s) { return &s->sink; }

int hl_results_stream_failed(const hl_results_stream *s) { return s->err != 0; }

size_t hl_results_stream_samples(const hl_results_stream *s) { return s->nsamples; }

hl_var_stats hl_results_stream_stats(const hl_results_stream *s, size_t i)
{
    hl_var_stats st = {NAN, NAN, NAN, NAN, 0};
    if (!s->stats || i >= s->nvars)
        return st;
    st = s->stats[i];
    st.mean = s->nfinite[i] ? s->sum[i] / (double)s->nfinite[i] : NAN;
    return st;
}

static void stream_free(hl_results_stream *s)
{
    free(s->path);
    free(s->w);
    free(s->cols);
    free(s->stats);
    free(s->sum);
    free(s->nfinite);
    free(s);
}

hl_status hl_results_stream_close(hl_results_stream *s, const hl_model *m, hl_diag *d)
{
    const char *path = s->path;
    int complete = hl_model_complete(m);
    if (!s->err && !s->started)
        start(s, m); /* no sample came: the header only */
    if (!s->err && s->fmt == HL_RESULTS_CSV) {
        hl_wbuf *w = s->w;
        if (complete && (s->out.in_place || s->complete_at < 0))
            hl_wb_str(w, "# complete=true\n");
        hl_wb_flush(w);
        if (w->err)
            fail(s, w->err, NULL);
        else if (complete && !s->out.in_place && s->complete_at >= 0) {
            /* the comment line says complete=false: rewrite it in place, same width */
            if (fflush(s->out.f) != 0)
                fail(s, hl_out_error(&s->out) ? hl_out_error(&s->out) : errno, NULL);
            else if (pwrite(hl_out_fd(&s->out), "true ", 5, (off_t)s->complete_at) != 5)
                fail(s, errno, NULL);
        }
    }
    if (!s->err && s->fmt == HL_RESULTS_MAT)
        mat_flush(s);
    if (!s->err && s->fmt == HL_RESULTS_MAT) {
        char why[256];
        if (hl_mat_stream_close(s->mat, m, s->meta, s->nsamples, complete, why, sizeof why) != 0)
            fail(s, EIO, why);
        s->mat = NULL;
    }
    if (s->mat)
        hl_mat_stream_abort(s->mat);
    s->mat = NULL;
    hl_status st;
    if (s->err) {
        st = s->err == ENOMEM
                 ? hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory")
                 : hl_diag_error(d, HL_ERR_WRITE, hl_where_file(path, 0),
                                 "cannot write the streamed results '%s': %s; the file there "
                                 "was left as it was",
                                 path, s->reason);
        if (s->opened)
            hl_out_abort(&s->out);
    } else {
        st = hl_out_commit(&s->out, d);
    }
    stream_free(s);
    return st;
}

void hl_results_stream_abort(hl_results_stream *s)
{
    if (!s)
        return;
    if (s->mat)
        hl_mat_stream_abort(s->mat);
    if (s->opened)
        hl_out_abort(&s->out);
    stream_free(s);
}
