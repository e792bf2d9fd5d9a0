/* hoplite — what the results writers share inside the library (not installed). */
#ifndef HOPLITE_RESULTS_PRIV_H
#define HOPLITE_RESULTS_PRIV_H

#include <stddef.h>
#include <stdio.h>

/* Longest text hl_num_format writes, with its NUL: "-2.2250738585072014e-308". */
#define HL_NUM_MAX 32

/* Shortest round-trip text of a finite double x into buf (HL_NUM_MAX bytes); its length. */
size_t hl_num_format(double x, char *buf);

/* Output through a 64 KiB buffer of our own: one fwrite per block rather than a locked
 * stdio call per character. err is the errno of the first failed write (0: none); after
 * one, nothing more is written. */
typedef struct hl_wbuf {
    FILE *f;
    size_t n;
    int err;
    char buf[1 << 16];
} hl_wbuf;

void hl_wb_flush(hl_wbuf *w);
void hl_wb_put(hl_wbuf *w, const char *s, size_t n);
static inline void hl_wb_str(hl_wbuf *w, const char *s) { hl_wb_put(w, s, __builtin_strlen(s)); }
static inline void hl_wb_char(hl_wbuf *w, char c)
{
    if (w->n == sizeof w->buf)
        hl_wb_flush(w);
    w->buf[w->n++] = c;
}
/* x in shortest form; NaN and Inf as "null" (json) or "nan", "inf", "-inf" (CSV). */
void hl_wb_num(hl_wbuf *w, double x, int json);

struct hl_model;
struct hl_results_meta;
/* The writers on an open stream: 0, or the errno of the failure (ENOMEM included). */
int hl_results_json_to(const struct hl_model *m, const struct hl_results_meta *meta, FILE *f);
int hl_results_csv_to(const struct hl_model *m, const struct hl_results_meta *meta, FILE *f);
#include <hoplite/results.h>
/* hl_results_write_json / _csv: the writer on f, its failure worded (no path). */
hl_status hl_results_to_stream(const struct hl_model *m, const struct hl_results_meta *meta,
                               FILE *f, hl_results_format fmt, hl_diag *d);
/* CSV pieces, shared with the streamed writer: the comment line and the two header rows;
 * rows k0..k1-1 of columns cols[i][k] (time t[k] first). */
void hl_csv_head(hl_wbuf *w, const struct hl_model *m, const struct hl_results_meta *meta,
                 int complete);
void hl_csv_rows(hl_wbuf *w, const double *t, const double *const *cols, size_t ncols,
                 size_t k0, size_t k1);

/* MAT-files (results_mat.c) */
const char *hl_mat_last_message(void);
char **hl_mat_names(const struct hl_model *m); /* MATLAB names of the logged variables */
void hl_mat_names_free(char **names, size_t n);
int hl_mat_version_for(const struct hl_model *m, int requested);
#include <hoplite/status.h>
int hl_mat_init(hl_diag *d, const char *path);
/* A version 7.3 MAT-file written by name through matio. */
hl_status hl_mat73_write_file(const struct hl_model *m, const struct hl_results_meta *meta,
                              const char *file, const char *shown, hl_diag *d);
/* A version 7.3 MAT-file written column block by column block (results_stream.c). On
 * failure the functions put the reason into why. */
typedef struct hl_mat_stream hl_mat_stream;
hl_mat_stream *hl_mat_stream_open(const char *file, const struct hl_model *m, char *why,
                                  size_t n);
/* Append n values to column col (0: time, i + 1: logged variable i). */
int hl_mat_stream_append(hl_mat_stream *ms, size_t col, const double *v, size_t n, char *why,
                         size_t wn);
/* The metadata, then close; ms is freed either way. */
int hl_mat_stream_close(hl_mat_stream *ms, const struct hl_model *m,
                        const struct hl_results_meta *meta, size_t nsamples, int complete,
                        char *why, size_t wn);
void hl_mat_stream_abort(hl_mat_stream *ms);

/* The metadata of a MAT-file as a tree (results_mat5.c): written by hoplite's own version 5
 * writer and, converted to matio's variables, as version 7.3. A node is an array: a double
 * row (or, `column`, an n x 1 column), a UTF-8 char row, a logical scalar, a cell column or
 * a 1 x 1 struct whose fields are the kids (each with its field name). */
typedef enum { HL_MAT_DOUBLE, HL_MAT_CHAR, HL_MAT_LOGICAL, HL_MAT_CELL, HL_MAT_STRUCT } hl_mat_kind;
typedef struct hl_mat_node {
    hl_mat_kind kind;
    const char *name;   /* field name in a struct; NULL in a cell */
    size_t n;           /* doubles, bytes of text, cells or fields */
    const double *v;    /* HL_MAT_DOUBLE: n values (not owned unless `own`) */
    double scalar;      /* a 1 x 1 double keeps its value here (v points to it) */
    int column;         /* HL_MAT_DOUBLE: n x 1 rather than 1 x n */
    const char *s;      /* HL_MAT_CHAR (not owned) */
    unsigned char truth; /* HL_MAT_LOGICAL */
    struct hl_mat_node *kid; /* HL_MAT_CELL, HL_MAT_STRUCT: n nodes (owned) */
    void *own;          /* a buffer the node owns (freed with it) */
} hl_mat_node;
/* The "hoplite" struct of the layout (results_mat.c); NULL when out of memory. */
hl_mat_node *hl_mat_meta(const struct hl_model *m, const struct hl_results_meta *meta,
                         char *const *mat_names, size_t nsamples, int complete);
void hl_mat_meta_free(hl_mat_node *x);
/* The MATLAB dimensions of a node. */
void hl_mat_node_dims(const hl_mat_node *x, size_t dims[2]);
/* A version 5 MAT-file of the run on f: 0, or the errno of the failure (ENOMEM included). */
int hl_mat5_write(const struct hl_model *m, const struct hl_results_meta *meta, FILE *f);

struct hl_dataset;
/* Read a MAT-file (hoplite's layout, or any with a 'time' vector) into ds (results_read). */
hl_status hl_mat_read(const char *path, struct hl_dataset *ds, hl_diag *d);

#endif
