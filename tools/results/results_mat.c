/* hoplite — MAT-files (docs/cli.md, "MAT-file results"): version 7.3 written and every
 * version read through matio; version 5 is written by results_mat5.c.
 *
 * Layout (every array a column, n x 1, as MATLAB keeps time series):
 *   time                  the sample times, s
 *   <signal>              one double column per logged variable, named by mat_name():
 *                         gauge.out -> gauge_out (letters, digits, '_'; a letter first;
 *                         at most 63 characters; a clash gets _2, _3, ...)
 *   hoplite               a struct of the metadata:
 *     .format             'hoplite-results'      .version   1
 *     .hoplite_version    '0.1.0'                .model     the model's name
 *     .run_id             the id shared by the files of one run
 *     .complete           logical: the run reached its stop time
 *     .simulation         struct: start, stop, step (s), steps, samples, threads, wall_s
 *     .signals            struct: variable, name, unit, each a cell column (nvars x 1):
 *                         the MATLAB name, the full name, the SI unit ('' dimensionless)
 *     .parameters         struct: name (cell), value (double column, NaN for a text
 *                         parameter), unit (cell), text (cell, '' for a number)
 * Version 5 by default; 7.3 (HDF5) on request, or when one column would pass version 5's
 * 2 GiB per variable, or for a streamed run (its columns grow as blocks arrive).
 *
 * matio reports through a log function of its own, process-wide: it is set once to one that
 * keeps the last message per thread (nothing is printed), and the messages of a failure
 * quote it.
 */
#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <matio.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>
#include <hoplite/results_read.h>

#include "results_priv.h"

/* matio is loaded when a MAT-file is first written or read (dlopen of its SONAME, as
 * matio.h of the build declares it): a process that never touches one does not map matio
 * and HDF5 with its dozens of libraries (they cost 40 ms and 7 MB at start-up). The table
 * holds every matio function used here; the names below call through it. */
#ifndef HL_MATIO_SONAME
#define HL_MATIO_SONAME "libmatio.so.11"
#endif
#define HL_MATIO_FUNCS(X)                                                                   \
    X(Mat_LogInitFunc) X(Mat_CreateVer) X(Mat_Open) X(Mat_Close) X(Mat_Rewind)               \
    X(Mat_VarCreate) X(Mat_VarCreateStruct) X(Mat_VarFree) X(Mat_VarGetCell)                 \
    X(Mat_VarGetStructFieldByName) X(Mat_VarRead) X(Mat_VarReadNextInfo) X(Mat_VarSetCell)   \
    X(Mat_VarSetStructFieldByName) X(Mat_VarWrite) X(Mat_VarWriteAppend)

static struct {
#define HL_X_PTR(f) __typeof__(&f) p_##f;
    HL_MATIO_FUNCS(HL_X_PTR)
#undef HL_X_PTR
    void *lib;
    char error[256];
} mio;

#define Mat_LogInitFunc (*mio.p_Mat_LogInitFunc)
#define Mat_CreateVer (*mio.p_Mat_CreateVer)
#define Mat_Open (*mio.p_Mat_Open)
#define Mat_Close (*mio.p_Mat_Close)
#define Mat_Rewind (*mio.p_Mat_Rewind)
#define Mat_VarCreate (*mio.p_Mat_VarCreate)
#define Mat_VarCreateStruct (*mio.p_Mat_VarCreateStruct)
#define Mat_VarFree (*mio.p_Mat_VarFree)
#define Mat_VarGetCell (*mio.p_Mat_VarGetCell)
#define Mat_VarGetStructFieldByName (*mio.p_Mat_VarGetStructFieldByName)
#define Mat_VarRead (*mio.p_Mat_VarRead)
#define Mat_VarReadNextInfo (*mio.p_Mat_VarReadNextInfo)
#define Mat_VarSetCell (*mio.p_Mat_VarSetCell)
#define Mat_VarSetStructFieldByName (*mio.p_Mat_VarSetStructFieldByName)
#define Mat_VarWrite (*mio.p_Mat_VarWrite)
#define Mat_VarWriteAppend (*mio.p_Mat_VarWriteAppend)

static _Thread_local char mat_last[256];

static void mat_log(int level, char *message)
{
    (void)level;
    snprintf(mat_last, sizeof mat_last, "%s", message ? message : "");
}

static pthread_once_t mat_once = PTHREAD_ONCE_INIT;
static void mat_init_once(void)
{
    mio.lib = dlopen(HL_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!mio.lib) {
        const char *e = dlerror();
        snprintf(mio.error, sizeof mio.error, "%s", e ? e : "cannot load " HL_MATIO_SONAME);
        return;
    }
    int missing = 0;
#define HL_X_SYM(f)                                                                         \
    *(void **)&mio.p_##f = dlsym(mio.lib, #f);                                              \
    missing |= mio.p_##f == NULL;
    HL_MATIO_FUNCS(HL_X_SYM)
#undef HL_X_SYM
    if (missing) {
        snprintf(mio.error, sizeof mio.error, "%s lacks a function hoplite needs",
                 HL_MATIO_SONAME);
        return;
    }
    Mat_LogInitFunc("hoplite", mat_log);
}

#define MAT_MISSING "MAT-files need matio (Debian package libmatio11): %s"

/* 0 when matio is there; else a message (why not) is in the diag list. */
int hl_mat_init(hl_diag *d, const char *path)
{
    pthread_once(&mat_once, mat_init_once);
    mat_last[0] = '\0';
    if (!mio.error[0])
        return 0;
    hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                  MAT_MISSING, mio.error);
    return -1;
}

const char *hl_mat_last_message(void) { return mat_last; }

/* ------------------------------------------------------------------ names ---- */

/* FNV-1a of a string, for the set of names taken. */
static uint64_t name_hash(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

typedef struct name_set {
    char **slot;
    size_t cap;
} name_set;

static int set_has(const name_set *t, const char *s)
{
    for (size_t i = name_hash(s) & (t->cap - 1);; i = (i + 1) & (t->cap - 1)) {
        if (!t->slot[i])
            return 0;
        if (strcmp(t->slot[i], s) == 0)
            return 1;
    }
}

static void set_add(name_set *t, char *s)
{
    size_t i = name_hash(s) & (t->cap - 1);
    while (t->slot[i])
        i = (i + 1) & (t->cap - 1);
    t->slot[i] = s;
}

char **hl_mat_names(const hl_model *m)
{
    size_t nv = hl_results_nvars(m);
    char **out = calloc(nv ? nv : 1, sizeof *out);
    name_set t = {NULL, 16};
    while (t.cap < 2 * (nv + 2))
        t.cap *= 2;
    t.slot = calloc(t.cap, sizeof *t.slot);
    if (!out || !t.slot) {
        free(out);
        free(t.slot);
        return NULL;
    }
    /* the fixed variables of the layout */
    set_add(&t, "time");
    set_add(&t, "hoplite");
    for (size_t i = 0; i < nv; i++) {
        const char *src = hl_results_name(m, i);
        char base[64];
        size_t n = 0;
        if (!((src[0] >= 'a' && src[0] <= 'z') || (src[0] >= 'A' && src[0] <= 'Z')))
            base[n++] = 'x';
        for (const char *p = src; *p && n < 56; p++) {
            char c = *p;
            int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
            base[n++] = ok ? c : '_';
        }
        base[n] = '\0';
        char name[80]; /* base (<= 57) + "_" + k: 63 for k < 10^5, MATLAB's limit */
        snprintf(name, sizeof name, "%s", base);
        for (unsigned k = 2; set_has(&t, name); k++)
            snprintf(name, sizeof name, "%s_%u", base, k);
        out[i] = strdup(name);
        if (!out[i]) {
            hl_mat_names_free(out, nv);
            free(t.slot);
            return NULL;
        }
        set_add(&t, out[i]);
    }
    free(t.slot);
    return out;
}

void hl_mat_names_free(char **names, size_t n)
{
    for (size_t i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
}

/* --------------------------------------------------------------- writing ---- */

static matvar_t *mat_column(const char *name, const double *v, size_t n, int copy)
{
    size_t dims[2] = {n, 1};
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)v,
                         copy ? 0 : MAT_F_DONT_COPY_DATA);
}

/* A node of the metadata tree (results_mat5.c) as matio's variable, data copied; NULL when
 * out of memory. */
static matvar_t *to_matvar(const hl_mat_node *x, const char *name)
{
    size_t dims[2];
    hl_mat_node_dims(x, dims);
    switch (x->kind) {
    case HL_MAT_DOUBLE:
        return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)x->v, 0);
    case HL_MAT_CHAR:
        return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)x->s, 0);
    case HL_MAT_LOGICAL:
        return Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, (void *)&x->truth,
                             MAT_F_LOGICAL);
    case HL_MAT_CELL: {
        matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
        for (size_t i = 0; c && i < x->n; i++) {
            matvar_t *e = to_matvar(&x->kid[i], NULL);
            if (!e) {
                Mat_VarFree(c);
                return NULL;
            }
            Mat_VarSetCell(c, (int)i, e);
        }
        return c;
    }
    case HL_MAT_STRUCT: {
        const char **fields = malloc((x->n ? x->n : 1) * sizeof *fields);
        for (size_t i = 0; fields && i < x->n; i++)
            fields[i] = x->kid[i].name;
        matvar_t *st = fields ? Mat_VarCreateStruct(name, 2, dims, fields, (unsigned)x->n)
                              : NULL;
        free(fields);
        for (size_t i = 0; st && i < x->n; i++) {
            matvar_t *v = to_matvar(&x->kid[i], NULL);
            if (!v) {
                Mat_VarFree(st);
                return NULL;
            }
            Mat_VarSetStructFieldByName(st, x->kid[i].name, 0, v);
        }
        return st;
    }
    }
    return NULL;
}

/* The "hoplite" struct; NULL when out of memory. */
static matvar_t *meta_struct(const hl_model *m, const hl_results_meta *meta, char *const *mat,
                             size_t nsamples, int complete)
{
    hl_mat_node *h = hl_mat_meta(m, meta, mat, nsamples, complete);
    matvar_t *v = h ? to_matvar(h, "hoplite") : NULL;
    hl_mat_meta_free(h);
    return v;
}

/* The reason of a matio failure: matio's last message, else errno's text. */
static const char *mat_reason(int err)
{
    if (mat_last[0])
        return mat_last;
    return strerror(err ? err : EIO);
}

int hl_mat_version_for(const hl_model *m, int requested)
{
    if (requested == 5 || requested == 73)
        return requested;
    /* version 5 counts a variable's bytes in 32 bits; MATLAB stops at 2 GiB */
    double bytes = (double)hl_results_nsamples(m) * 8.0;
    return bytes > 2147483647.0 - 65536.0 ? 73 : 5;
}

hl_status hl_mat73_write_file(const hl_model *m, const hl_results_meta *meta, const char *file,
                              const char *shown, hl_diag *d)
{
    if (hl_mat_init(d, shown))
        return HL_ERR_IO;
    size_t nv = hl_results_nvars(m), ns = hl_results_nsamples(m);
    char **names = hl_mat_names(m);
    if (!names)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while writing the MAT-file");
    errno = 0;
    mat_t *mat = Mat_CreateVer(file, NULL, MAT_FT_MAT73);
    if (!mat) {
        hl_mat_names_free(names, nv);
        return hl_diag_error(d, HL_ERR_WRITE, hl_where_file(shown, 0),
                             "cannot write the MAT-file '%s': %s", shown, mat_reason(errno));
    }
    int bad = 0;
    matvar_t *v = mat_column("time", hl_results_time(m), ns, 0);
    bad |= !v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0;
    Mat_VarFree(v);
    for (size_t i = 0; !bad && i < nv; i++) {
        v = mat_column(names[i], hl_results_values(m, i), ns, 0);
        bad |= !v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0;
        Mat_VarFree(v);
    }
    if (!bad) {
        v = meta_struct(m, meta, names, ns, hl_model_complete(m));
        bad |= !v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0;
        Mat_VarFree(v);
    }
    int err = errno;
    bad |= Mat_Close(mat) != 0;
    hl_mat_names_free(names, nv);
    if (bad)
        return hl_diag_error(d, HL_ERR_WRITE, hl_where_file(shown, 0),
                             "cannot write the MAT-file '%s': %s", shown, mat_reason(err));
    return HL_OK;
}

/* --------------------------------------------------------------- reading ---- */

/* The text of a char array (UTF-8 bytes, or UTF-16 units as version 7.3 may keep them),
 * malloc'd; NULL when v is not text or out of memory. */
static char *mat_text(const matvar_t *v)
{
    if (!v || v->class_type != MAT_C_CHAR || v->rank != 2)
        return NULL;
    size_t n = v->dims[0] * v->dims[1];
    if (v->data_size == 2) {
        const uint16_t *u = v->data;
        char *out = malloc(3 * n + 1), *p = out;
        for (size_t i = 0; out && i < n; i++) {
            unsigned c = u[i];
            if (c < 0x80) {
                *p++ = (char)c;
            } else if (c < 0x800) {
                *p++ = (char)(0xC0 | (c >> 6));
                *p++ = (char)(0x80 | (c & 0x3F));
            } else {
                *p++ = (char)(0xE0 | (c >> 12));
                *p++ = (char)(0x80 | ((c >> 6) & 0x3F));
                *p++ = (char)(0x80 | (c & 0x3F));
            }
        }
        if (out)
            *p = '\0';
        return out;
    }
    char *out = malloc(n + 1);
    if (out) {
        if (n)
            memcpy(out, v->data, n);
        out[n] = '\0';
    }
    return out;
}

/* Element i of a cell column of text, malloc'd, or NULL. */
static char *cell_text(matvar_t *cell, size_t i)
{
    if (!cell || cell->class_type != MAT_C_CELL)
        return NULL;
    return mat_text(Mat_VarGetCell(cell, (int)i));
}

static size_t numel(const matvar_t *v)
{
    size_t n = 1;
    for (int k = 0; k < v->rank; k++)
        n *= v->dims[k];
    return n;
}

/* A real double vector of n elements (any orientation), or 0. */
static int is_column(const matvar_t *v, size_t n)
{
    return v && v->class_type == MAT_C_DOUBLE && !v->isComplex && v->data && numel(v) == n &&
           (v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1));
}

hl_status hl_mat_read(const char *path, hl_dataset *ds, hl_diag *d)
{
    if (hl_mat_init(d, path))
        return HL_ERR_IO;
    hl_where w = hl_where_file(path, 0);
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat)
        return hl_diag_error(d, HL_ERR_PARSE, w, "cannot read the MAT-file: %s",
                             mat_last[0] ? mat_last : "not a MAT-file matio can open");
    hl_status s = HL_OK;
    matvar_t *meta = Mat_VarRead(mat, "hoplite");
    matvar_t *time = Mat_VarRead(mat, "time");
    if (!time)
        time = Mat_VarRead(mat, "t");
    matvar_t *sig = meta ? Mat_VarGetStructFieldByName(meta, "signals", 0) : NULL;
    matvar_t *vars = sig ? Mat_VarGetStructFieldByName(sig, "variable", 0) : NULL;
    matvar_t *names = sig ? Mat_VarGetStructFieldByName(sig, "name", 0) : NULL;
    matvar_t *units = sig ? Mat_VarGetStructFieldByName(sig, "unit", 0) : NULL;
    if (!time || time->class_type != MAT_C_DOUBLE || time->isComplex || !time->data) {
        s = hl_diag_error(d, HL_ERR_PARSE, w,
                          "a MAT-file of results needs a double vector 'time' (or 't')");
        goto done;
    }
    size_t n = numel(time);
    if (!is_column(time, n)) {
        s = hl_diag_error(d, HL_ERR_PARSE, w, "'time' is not a vector");
        goto done;
    }
    if (vars && vars->class_type == MAT_C_CELL && names && units) {
        /* hoplite's layout: the signals table gives each column's variable, name, unit */
        size_t nv = numel(vars);
        if (numel(names) != nv || numel(units) != nv) {
            s = hl_diag_error(d, HL_ERR_PARSE, w,
                              "hoplite.signals: 'variable', 'name' and 'unit' differ in length");
            goto done;
        }
        ds->n = n;
        ds->time = malloc((n ? n : 1) * sizeof *ds->time);
        ds->names = calloc(nv ? nv : 1, sizeof *ds->names);
        ds->units = calloc(nv ? nv : 1, sizeof *ds->units);
        ds->values = calloc(nv ? nv : 1, sizeof *ds->values);
        if (!ds->time || !ds->names || !ds->units || !ds->values)
            goto nomem;
        memcpy(ds->time, time->data, n * sizeof *ds->time);
        for (size_t i = 0; i < nv; i++) {
            char *var = cell_text(vars, i);
            ds->names[i] = cell_text(names, i);
            ds->units[i] = cell_text(units, i);
            ds->nvars = i + 1;
            if (!var || !ds->names[i] || !ds->units[i]) {
                free(var);
                s = hl_diag_error(d, HL_ERR_PARSE, w,
                                  "hoplite.signals: entry %zu is not text", i + 1);
                goto done;
            }
            matvar_t *col = Mat_VarRead(mat, var);
            if (!is_column(col, n)) {
                s = hl_diag_error(d, HL_ERR_PARSE, w,
                                  "variable '%s' (%s) is missing or not a double vector of "
                                  "%zu values (as many as 'time')",
                                  var, ds->names[i], n);
                free(var);
                Mat_VarFree(col);
                goto done;
            }
            free(var);
            ds->values[i] = malloc((n ? n : 1) * sizeof **ds->values);
            if (!ds->values[i]) {
                Mat_VarFree(col);
                goto nomem;
            }
            memcpy(ds->values[i], col->data, n * sizeof **ds->values);
            Mat_VarFree(col);
        }
        char *model = mat_text(Mat_VarGetStructFieldByName(meta, "model", 0));
        ds->model = model;
        ds->run_id = mat_text(Mat_VarGetStructFieldByName(meta, "run_id", 0));
        matvar_t *c = Mat_VarGetStructFieldByName(meta, "complete", 0);
        ds->complete = 1;
        if (c && c->data && numel(c) == 1)
            ds->complete = c->class_type == MAT_C_DOUBLE ? *(const double *)c->data != 0
                                                         : *(const unsigned char *)c->data != 0;
        goto done;
    }
    /* another program's MAT-file: every other double vector as long as 'time' */
    ds->n = n;
    ds->time = malloc((n ? n : 1) * sizeof *ds->time);
    if (!ds->time)
        goto nomem;
    memcpy(ds->time, time->data, n * sizeof *ds->time);
    Mat_Rewind(mat);
    matvar_t *info;
    size_t cap = 0;
    while ((info = Mat_VarReadNextInfo(mat)) != NULL) {
        int take = info->name && strcmp(info->name, time->name) != 0 &&
                   info->class_type == MAT_C_DOUBLE && numel(info) == n;
        matvar_t *col = take ? Mat_VarRead(mat, info->name) : NULL;
        if (col && is_column(col, n)) {
            if (ds->nvars == cap) {
                size_t nc = cap ? 2 * cap : 16;
                char **nn = realloc(ds->names, nc * sizeof *nn);
                if (nn)
                    ds->names = nn;
                char **nu = nn ? realloc(ds->units, nc * sizeof *nu) : NULL;
                if (nu)
                    ds->units = nu;
                double **nvv = nu ? realloc(ds->values, nc * sizeof *nvv) : NULL;
                if (!nvv) {
                    Mat_VarFree(col);
                    Mat_VarFree(info);
                    goto nomem;
                }
                ds->values = nvv;
                cap = nc;
            }
            size_t i = ds->nvars;
            ds->names[i] = strdup(info->name);
            ds->units[i] = strdup("");
            ds->values[i] = malloc((n ? n : 1) * sizeof **ds->values);
            ds->nvars = i + 1;
            if (!ds->names[i] || !ds->units[i] || !ds->values[i]) {
                Mat_VarFree(col);
                Mat_VarFree(info);
                goto nomem;
            }
            memcpy(ds->values[i], col->data, n * sizeof **ds->values);
        }
        Mat_VarFree(col);
        Mat_VarFree(info);
    }
    ds->complete = 1;
    goto done;
nomem:
    s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
done:
    Mat_VarFree(meta);
    Mat_VarFree(time);
    Mat_Close(mat);
    return s;
}

/* ------------------------------------------------------------- streaming ---- */

/* A version 7.3 MAT-file whose columns grow block by block (results_stream.c). */
struct hl_mat_stream {
    mat_t *mat;
    char **names; /* the MATLAB names of the logged variables */
    size_t nv;
};

static void why_of(char *why, size_t n, const char *what)
{
    snprintf(why, n, "%s%s%s", what, mat_last[0] ? ": " : "", mat_last);
}

hl_mat_stream *hl_mat_stream_open(const char *file, const hl_model *m, char *why, size_t n)
{
    pthread_once(&mat_once, mat_init_once);
    if (mio.error[0]) {
        snprintf(why, n, MAT_MISSING, mio.error);
        return NULL;
    }
    hl_mat_stream *ms = calloc(1, sizeof *ms);
    if (!ms) {
        snprintf(why, n, "out of memory");
        return NULL;
    }
    ms->nv = hl_results_nvars(m);
    ms->names = hl_mat_names(m);
    mat_last[0] = '\0';
    ms->mat = ms->names ? Mat_CreateVer(file, NULL, MAT_FT_MAT73) : NULL;
    if (!ms->mat) {
        why_of(why, n, ms->names ? "cannot create the MAT-file" : "out of memory");
        hl_mat_names_free(ms->names, ms->nv);
        free(ms);
        return NULL;
    }
    return ms;
}

int hl_mat_stream_append(hl_mat_stream *ms, size_t col, const double *v, size_t n, char *why,
                         size_t wn)
{
    if (n == 0)
        return 0;
    mat_last[0] = '\0';
    matvar_t *var = mat_column(col == 0 ? "time" : ms->names[col - 1], v, n, 0);
    int bad = !var || Mat_VarWriteAppend(ms->mat, var, MAT_COMPRESSION_NONE, 1) != 0;
    Mat_VarFree(var);
    if (bad)
        why_of(why, wn, "cannot append to the MAT-file");
    return bad ? -1 : 0;
}

int hl_mat_stream_close(hl_mat_stream *ms, const hl_model *m, const hl_results_meta *meta,
                        size_t nsamples, int complete, char *why, size_t wn)
{
    mat_last[0] = '\0';
    int bad = 0;
    if (nsamples == 0) {
        /* no block came: empty columns, so that the layout holds */
        matvar_t *v = mat_column("time", NULL, 0, 0);
        bad |= !v || Mat_VarWrite(ms->mat, v, MAT_COMPRESSION_NONE) != 0;
        Mat_VarFree(v);
        for (size_t i = 0; !bad && i < ms->nv; i++) {
            v = mat_column(ms->names[i], NULL, 0, 0);
            bad |= !v || Mat_VarWrite(ms->mat, v, MAT_COMPRESSION_NONE) != 0;
            Mat_VarFree(v);
        }
    }
    matvar_t *h = bad ? NULL : meta_struct(m, meta, ms->names, nsamples, complete);
    bad |= !h || Mat_VarWrite(ms->mat, h, MAT_COMPRESSION_NONE) != 0;
    Mat_VarFree(h);
    bad |= Mat_Close(ms->mat) != 0;
    if (bad)
        why_of(why, wn, "cannot write the MAT-file");
    hl_mat_names_free(ms->names, ms->nv);
    free(ms);
    return bad ? -1 : 0;
}

void hl_mat_stream_abort(hl_mat_stream *ms)
{
    if (!ms)
        return;
    Mat_Close(ms->mat);
    hl_mat_names_free(ms->names, ms->nv);
    free(ms);
}
