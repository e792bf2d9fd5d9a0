/* hoplite — the metadata of a MAT-file as a tree, and MAT-file version 5 written by hoplite
 * itself (docs/cli.md, "MAT-file results"; the layout is in results_mat.c).
 *
 * Version 5 is written here, not through matio: loading matio maps HDF5 and its libraries
 * (libcurl, TLS, Kerberos, LDAP: 37 objects), which alone costs about 15 ms of a process,
 * more than the whole budget of writing a MAT-file (issue 18), and matio's version 5
 * writer patches each element's size by seeking back, about 14,000 system calls for the
 * Load Sensing System's results. The format is MathWorks' "MAT-File Format", Level 5: a
 * 128-byte header, then data elements, each an 8-byte tag (type, size in bytes) followed by
 * its data padded to 8 bytes; a variable is an miMATRIX element holding the array flags,
 * the dimensions, the name and the data (or, for a cell or struct, nested miMATRIX
 * elements). The sizes are counted before an element is written (one pass to count, one to
 * write), so the file is written front to back without seeking: a FIFO works. matio still
 * writes version 7.3 and reads every version; the tests read these files back with matio
 * and scipy.io.loadmat.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

#include "results_priv.h"

/* ------------------------------------------------------- the metadata tree ---- */

/* The "hoplite" struct: kids[] in the order of the fields. Strings point into the model
 * (not owned); `own` is a buffer a node owns (the parameter values). */
static hl_mat_node *kids(hl_mat_node *x, hl_mat_kind kind, size_t n)
{
    x->kind = kind;
    x->n = n;
    x->kid = calloc(n ? n : 1, sizeof *x->kid);
    return x->kid;
}

static void text(hl_mat_node *x, const char *name, const char *s)
{
    x->kind = HL_MAT_CHAR;
    x->name = name;
    x->s = s ? s : "";
    x->n = strlen(x->s);
}

static void scalar(hl_mat_node *x, const char *name, double v)
{
    x->kind = HL_MAT_DOUBLE;
    x->name = name;
    x->scalar = v;
    x->v = &x->scalar;
    x->n = 1;
    x->column = 0;
}

/* A cell column of n strings s(i, ctx); 0 when out of memory. */
static int cells(hl_mat_node *x, const char *name, size_t n,
                 const char *(*s)(size_t, const void *), const void *ctx)
{
    x->name = name;
    hl_mat_node *k = kids(x, HL_MAT_CELL, n);
    for (size_t i = 0; k && i < n; i++)
        text(&k[i], NULL, s(i, ctx));
    return k != NULL;
}

typedef struct sig_ctx {
    const hl_model *m;
    char *const *mat;
} sig_ctx;

static const char *sig_var(size_t i, const void *c) { return ((const sig_ctx *)c)->mat[i]; }
static const char *sig_name(size_t i, const void *c)
{
    return hl_results_name(((const sig_ctx *)c)->m, i);
}
static const char *sig_unit(size_t i, const void *c)
{
    const char *u = hl_results_unit(((const sig_ctx *)c)->m, i);
    return u ? u : "";
}
static const char *par_name(size_t i, const void *c)
{
    return hl_model_param_name((const hl_model *)c, i);
}
static const char *par_unit(size_t i, const void *c)
{
    const hl_model *m = c;
    return hl_model_param_text(m, i) ? "" : hl_model_param_unit(m, i);
}
static const char *par_text(size_t i, const void *c)
{
    const char *t = hl_model_param_text((const hl_model *)c, i);
    return t ? t : "";
}

static void node_free(hl_mat_node *x)
{
    if (x->kind == HL_MAT_CELL || x->kind == HL_MAT_STRUCT) {
        for (size_t i = 0; x->kid && i < x->n; i++)
            node_free(&x->kid[i]);
        free(x->kid);
    }
    free(x->own);
}

void hl_mat_meta_free(hl_mat_node *x)
{
    if (!x)
        return;
    node_free(x);
    free(x);
}

hl_mat_node *hl_mat_meta(const hl_model *m, const hl_results_meta *meta, char *const *mat,
                         size_t nsamples, int complete)
{
    hl_mat_node *h = calloc(1, sizeof *h);
    hl_mat_node *t = h ? kids(h, HL_MAT_STRUCT, 9) : NULL;
    if (!t) {
        free(h);
        return NULL;
    }
    h->name = "hoplite";
    text(&t[0], "format", "hoplite-results");
    scalar(&t[1], "version", 1);
    text(&t[2], "hoplite_version", hl_version());
    text(&t[3], "model", hl_model_name(m));
    text(&t[4], "run_id", meta->run_id);
    t[5].kind = HL_MAT_LOGICAL;
    t[5].name = "complete";
    t[5].truth = complete != 0;
    t[5].n = 1;
    int ok = 1;
    t[6].name = "simulation";
    hl_mat_node *sim = kids(&t[6], HL_MAT_STRUCT, 7);
    if (sim) {
        scalar(&sim[0], "start", meta->settings.start);
        scalar(&sim[1], "stop", meta->settings.stop);
        scalar(&sim[2], "step", meta->settings.step);
        scalar(&sim[3], "steps", (double)hl_model_steps_done(m));
        scalar(&sim[4], "samples", (double)nsamples);
        scalar(&sim[5], "threads", (double)hl_model_threads_used(m));
        scalar(&sim[6], "wall_s", hl_model_wall_seconds(m));
    }
    ok = sim != NULL;
    size_t nv = hl_results_nvars(m), np = hl_model_nparams(m);
    sig_ctx sc = {m, mat};
    t[7].name = "signals";
    hl_mat_node *sig = ok ? kids(&t[7], HL_MAT_STRUCT, 3) : NULL;
    ok = sig && cells(&sig[0], "variable", nv, sig_var, &sc) &&
         cells(&sig[1], "name", nv, sig_name, &sc) && cells(&sig[2], "unit", nv, sig_unit, &sc);
    t[8].name = "parameters";
    hl_mat_node *par = ok ? kids(&t[8], HL_MAT_STRUCT, 4) : NULL;
    double *pv = par ? malloc((np ? np : 1) * sizeof *pv) : NULL;
    ok = pv != NULL;
    if (ok) {
        for (size_t i = 0; i < np; i++)
            pv[i] = hl_model_param_text(m, i) ? NAN : hl_model_param_value(m, i);
        par[1].kind = HL_MAT_DOUBLE;
        par[1].name = "value";
        par[1].v = pv;
        par[1].own = pv;
        par[1].n = np;
        par[1].column = 1;
        ok = cells(&par[0], "name", np, par_name, m) && cells(&par[2], "unit", np, par_unit, m) &&
             cells(&par[3], "text", np, par_text, m);
    }
    if (!ok) {
        hl_mat_meta_free(h);
        return NULL;
    }
    return h;
}

void hl_mat_node_dims(const hl_mat_node *x, size_t dims[2])
{
    switch (x->kind) {
    case HL_MAT_DOUBLE:
        dims[0] = x->column ? x->n : 1;
        dims[1] = x->column ? 1 : x->n;
        break;
    case HL_MAT_CHAR:
        dims[0] = 1;
        dims[1] = x->n;
        break;
    case HL_MAT_CELL:
        dims[0] = x->n;
        dims[1] = 1;
        break;
    case HL_MAT_LOGICAL:
    case HL_MAT_STRUCT:
        dims[0] = dims[1] = 1;
        break;
    }
}

/* ------------------------------------------------------ version 5 writing ---- */

/* Data types and array classes of the Level 5 format (MathWorks, "MAT-File Format",
 * tables 1-1 and 1-3). */
enum { MI_INT8 = 1, MI_UINT8 = 2, MI_INT32 = 5, MI_UINT32 = 6, MI_DOUBLE = 9,
       MI_MATRIX = 14, MI_UTF8 = 16 };
enum { MX_CELL = 1, MX_STRUCT = 2, MX_CHAR = 4, MX_DOUBLE = 6, MX_UINT8 = 9 };
#define MX_LOGICAL_FLAG 0x02u /* in the flags byte of the array flags */

/* A writer through wb, or (wb == NULL) a counter of the bytes a write would take. */
typedef struct m5 {
    hl_wbuf *wb;
    uint64_t n;
} m5;

static void put(m5 *w, const void *p, size_t k)
{
    w->n += k;
    if (w->wb && k)
        hl_wb_put(w->wb, p, k);
}

static void put_pad(m5 *w, uint64_t k)
{
    static const unsigned char zero[8];
    put(w, zero, (size_t)((8 - k % 8) % 8));
}

/* A data element: tag (type, size in bytes), the data, padding to 8 bytes. Sizes fit 32
 * bits: a column that would not is written as version 7.3 (hl_mat_version_for). */
static void element(m5 *w, uint32_t type, const void *p, uint64_t size)
{
    uint32_t tag[2] = {type, (uint32_t)size};
    put(w, tag, sizeof tag);
    put(w, p, (size_t)size);
    put_pad(w, size);
}

static void matrix(m5 *w, const hl_mat_node *x, const char *name);

/* The inside of an miMATRIX element: array flags, dimensions, name, data. A top-level name
 * of at most 4 bytes goes in its tag (the format's "small data element", as matio and
 * MATLAB write it); fields and cells have an empty name. */
static void matrix_body(m5 *w, const hl_mat_node *x, const char *name)
{
    static const uint32_t cls[] = {[HL_MAT_DOUBLE] = MX_DOUBLE, [HL_MAT_CHAR] = MX_CHAR,
                                   [HL_MAT_LOGICAL] = MX_UINT8 | MX_LOGICAL_FLAG << 8,
                                   [HL_MAT_CELL] = MX_CELL, [HL_MAT_STRUCT] = MX_STRUCT};
    uint32_t flags[2] = {cls[x->kind], 0};
    element(w, MI_UINT32, flags, sizeof flags);
    size_t d[2];
    hl_mat_node_dims(x, d);
    int32_t dims[2] = {(int32_t)d[0], (int32_t)d[1]};
    element(w, MI_INT32, dims, sizeof dims);
    size_t len = name ? strlen(name) : 0;
    if (len > 0 && len <= 4) {
        uint32_t tag = MI_INT8 | (uint32_t)len << 16;
        unsigned char b[4] = {0};
        memcpy(b, name, len);
        put(w, &tag, sizeof tag);
        put(w, b, sizeof b);
    } else {
        element(w, MI_INT8, name, len);
    }
    switch (x->kind) {
    case HL_MAT_DOUBLE:
        element(w, MI_DOUBLE, x->v, (uint64_t)x->n * sizeof(double));
        break;
    case HL_MAT_CHAR:
        element(w, MI_UTF8, x->s, x->n);
        break;
    case HL_MAT_LOGICAL:
        element(w, MI_UINT8, &x->truth, 1);
        break;
    case HL_MAT_CELL:
        for (size_t i = 0; i < x->n; i++)
            matrix(w, &x->kid[i], NULL);
        break;
    case HL_MAT_STRUCT: {
        /* field name length (a small element), then the names, each NUL-padded to it */
        size_t fl = 0;
        for (size_t i = 0; i < x->n; i++)
            if (strlen(x->kid[i].name) + 1 > fl)
                fl = strlen(x->kid[i].name) + 1;
        uint32_t small[2] = {MI_INT32 | 4u << 16, (uint32_t)fl};
        put(w, small, sizeof small);
        uint32_t tag[2] = {MI_INT8, (uint32_t)(fl * x->n)};
        put(w, tag, sizeof tag);
        for (size_t i = 0; i < x->n; i++) {
            char field[64] = {0}; /* MATLAB's names are at most 63 characters */
            memcpy(field, x->kid[i].name, strlen(x->kid[i].name));
            put(w, field, fl);
        }
        put_pad(w, fl * x->n);
        for (size_t i = 0; i < x->n; i++)
            matrix(w, &x->kid[i], NULL);
        break;
    }
    }
}

static void matrix(m5 *w, const hl_mat_node *x, const char *name)
{
    m5 count = {NULL, 0};
    matrix_body(&count, x, name);
    uint32_t tag[2] = {MI_MATRIX, (uint32_t)count.n};
    put(w, tag, sizeof tag);
    matrix_body(w, x, name);
}

/* The 128-byte header: text (116 bytes, space-padded), subsystem data offset (8 bytes, none),
 * version 0x0100 and the endian indicator 'IM' written in the machine's order (a reader on
 * the other order sees 'MI' and swaps). No date: the same run writes the same file. */
static void header(m5 *w)
{
    unsigned char h[128];
    memset(h, ' ', 124);
    int k = snprintf((char *)h, 117, "MATLAB 5.0 MAT-file, Created by: hoplite %s",
                     hl_version());
    if (k >= 0 && k < 116)
        h[k] = ' ';
    uint16_t tail[2] = {0x0100, (uint16_t)('M' << 8 | 'I')};
    memcpy(h + 124, tail, sizeof tail);
    put(w, h, sizeof h);
}

int hl_mat5_write(const hl_model *m, const hl_results_meta *meta, FILE *f)
{
    size_t nv = hl_results_nvars(m), ns = hl_results_nsamples(m);
    char **names = hl_mat_names(m);
    hl_mat_node *h = names ? hl_mat_meta(m, meta, names, ns, hl_model_complete(m)) : NULL;
    hl_wbuf *wb = h ? malloc(sizeof *wb) : NULL;
    if (!wb) {
        hl_mat_meta_free(h);
        hl_mat_names_free(names, nv);
        return ENOMEM;
    }
    wb->f = f;
    wb->n = 0;
    wb->err = 0;
    m5 w = {wb, 0};
    header(&w);
    hl_mat_node col = {.kind = HL_MAT_DOUBLE, .column = 1, .n = ns};
    col.v = hl_results_time(m);
    matrix(&w, &col, "time");
    for (size_t i = 0; i < nv; i++) {
        col.v = hl_results_values(m, i);
        matrix(&w, &col, names[i]);
    }
    matrix(&w, h, "hoplite");
    hl_wb_flush(wb);
    int err = wb->err;
    free(wb);
    hl_mat_meta_free(h);
    hl_mat_names_free(names, nv);
    if (!err && ferror(f))
        err = EIO;
    return err;
}
