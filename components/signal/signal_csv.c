/* hoplite — components/signal private: the CSV reader of signal.table and signal.lookup.
 * The format and the interface are described in signal_csv.h.
 */
#include "signal_csv.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>

/* A parsed line: its cells, pointing into the (modified) buffer. */
typedef struct {
    char **cell;
    size_t n, cap;
} cells;

static int cells_push(cells *cs, char *p)
{
    if (cs->n == cs->cap) {
        size_t cap = cs->cap ? 2 * cs->cap : 16;
        char **nc = hl_realloc(cs->cell, cap * sizeof *nc);
        if (!nc)
            return 0;
        cs->cell = nc;
        cs->cap = cap;
    }
    cs->cell[cs->n++] = p;
    return 1;
}

static char *trim_cell(char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    size_t len = strlen(p);
    while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t' || p[len - 1] == '\r'))
        p[--len] = '\0';
    if (len >= 2 && p[0] == '"' && p[len - 1] == '"') {
        p[len - 1] = '\0';
        p++;
    }
    return p;
}

/* Split one NUL-terminated line in place into cells. 0 on allocation failure. */
static int split_line(char *line, char sep, cells *cs)
{
    cs->n = 0;
    char *p = line;
    for (;;) {
        char *e = strchr(p, sep);
        if (e)
            *e = '\0';
        if (!cells_push(cs, trim_cell(p)))
            return 0;
        if (!e)
            return 1;
        p = e + 1;
    }
}

/* A whole cell as a finite number. */
static int parse_number(const char *s, double *v)
{
    if (*s == '\0')
        return 0;
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(x))
        return 0;
    *v = x;
    return 1;
}

static int all_numbers(const cells *cs)
{
    double v;
    for (size_t k = 0; k < cs->n; k++)
        if (!parse_number(cs->cell[k], &v))
            return 0;
    return 1;
}

static int none_numbers(const cells *cs)
{
    double v;
    for (size_t k = 0; k < cs->n; k++)
        if (parse_number(cs->cell[k], &v))
            return 0;
    return 1;
}

char *sig_csv_read_file(const char *path)
{
    /* a regular file within the limit (a FIFO is refused, not waited on); errno says why
     * not, as the callers' messages want it */
    char *buf = NULL;
    size_t n = 0;
    hl_file_error e;
    if (hl_file_read(path, SIG_CSV_MAX_BYTES, &buf, &n, &e) == HL_OK)
        return buf;
    switch (e.fail) {
    case HL_FILE_NOT_REGULAR: {
        struct stat st;
        errno = stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        break;
    }
    case HL_FILE_TOO_BIG:
        errno = EFBIG;
        break;
    case HL_FILE_NOMEM:
        errno = ENOMEM;
        break;
    default:
        errno = e.err ? e.err : EIO;
    }
    return NULL;
}

void sig_csv_xy_free(sig_csv_xy *t)
{
    free(t->xy);
    free(t->line);
    t->xy = NULL;
    t->line = NULL;
    t->n = 0;
}

/* Column index (0-based) of a column choice in the header (names may be NULL), or -1. A
 * header name match wins over a number, so a column named "2" is found by its name. */
static long find_column(const sig_csv_col *col, char *const *names, size_t nnames)
{
    if (!col->spec)
        return col->index >= 0 && (size_t)col->index < nnames ? col->index : -1;
    for (size_t k = 0; names && k < nnames; k++)
        if (strcmp(names[k], col->spec) == 0)
            return (long)k;
    char *end = NULL;
    long v = strtol(col->spec, &end, 10);
    if (end != col->spec && *end == '\0' && v >= 1 && (size_t)v <= nnames)
        return v - 1;
    return -1;
}

/* Failure message for an unknown column, listing the available ones. */
static hl_status unknown_column(hl_comp *c, const sig_csv_col *col, const char *label,
                                int line, char *const *names, size_t nnames, int has_header,
                                int quote)
{
    if (!col->spec)
        return hl_comp_fail(c, HL_ERR_UNKNOWN_NAME, col->param,
                            "%s:%d: no column %ld (0-based); the rows have %zu columns, "
                            "0 to %zu",
                            label, line, col->index, nnames, nnames - 1);
    char list[512];
    size_t used = 0;
    list[0] = '\0';
    if (has_header && !quote) {
        snprintf(list, sizeof list, "the %zu of the header row, by name or number 1 to %zu",
                 nnames, nnames);
    } else if (has_header) {
        for (size_t k = 0; k < nnames && used + 8 < sizeof list; k++) {
            int w = snprintf(list + used, sizeof list - used, "%s%zu '%s'", k ? ", " : "",
                             k + 1, names[k]);
            if (w < 0)
                break;
            used += (size_t)w < sizeof list - used ? (size_t)w : sizeof list - used - 1;
        }
    } else {
        snprintf(list, sizeof list, "numbers 1 to %zu (the file has no header row)", nnames);
    }
    return hl_comp_fail(c, HL_ERR_UNKNOWN_NAME, col->param,
                        "%s:%d: no column '%s'; the columns are %s", label, line, col->spec,
                        list);
}

/* The separator: the first of ',', ';', tab on the first line that is neither blank nor a
 * comment; ',' if none. */
static char detect_separator(const char *ln)
{
    for (;;) {
        const char *q = ln + strspn(ln, " \t\r");
        if (*q != '\n' && *q != '#')
            break;
        const char *nx = strchr(ln, '\n');
        if (!nx)
            break;
        ln = nx + 1;
    }
    char sep = ',';
    size_t eol = strcspn(ln, "\n");
    size_t best = eol;
    for (const char *q = ",;\t"; *q; q++) {
        const char *hit = memchr(ln, *q, eol);
        if (hit && (size_t)(hit - ln) < best) {
            best = (size_t)(hit - ln);
            sep = *q;
        }
    }
    return sep;
}

hl_status sig_csv_parse(hl_comp *c, char *buf, const sig_csv_opts *o, const sig_csv_col *x,
                        const sig_csv_col *y, sig_csv_xy *out)
{
    const char *fp = o->file_param, *label = o->label;
    out->xy = NULL;
    out->line = NULL;
    out->n = 0;

    char *p = buf;
    int lineno = 0;
    for (size_t k = 0; k < o->skip_lines && p && *p != '\0'; k++) {
        lineno++;
        char *nl = strchr(p, '\n');
        p = nl ? nl + 1 : NULL;
    }
    const char sep = p ? detect_separator(p) : ',';

    cells cs = {0};
    double *xy = NULL;
    int *lines = NULL;
    /* Header names are kept as pointers into buf (a copy of the list, since cs is reused). */
    char **names = NULL;
    size_t nnames = 0;
    int has_header = 0, header_line = 0, state = 0; /* 0 first line, 1 after header, 2 data */
    long xcol = -1, ycol = -1;
    size_t nrows = 0, caprows = 0;
    hl_status st = HL_OK;

    while (p && *p != '\0' && st == HL_OK) {
        lineno++;
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : NULL;
        char *first = line;
        while (*first == ' ' || *first == '\t' || *first == '\r')
            first++;
        if (*first == '\0' || *first == '#')
            continue;
        if (!split_line(line, sep, &cs)) {
            st = hl_comp_fail(c, HL_ERR_NOMEM, fp, "out of memory reading '%s'", label);
            break;
        }
        if (state == 0) {
            state = 1;
            header_line = lineno;
            if (!all_numbers(&cs)) {
                has_header = 1;
                nnames = cs.n;
                names = hl_malloc(nnames * sizeof *names);
                if (!names) {
                    st = hl_comp_fail(c, HL_ERR_NOMEM, fp, "out of memory");
                    break;
                }
                memcpy(names, cs.cell, nnames * sizeof *names);
            } else {
                nnames = cs.n;
            }
            xcol = find_column(x, names, nnames);
            if (xcol < 0) {
                st = unknown_column(c, x, label, header_line, names, nnames, has_header,
                                    o->quote);
                break;
            }
            ycol = find_column(y, names, nnames);
            if (ycol < 0) {
                st = unknown_column(c, y, label, header_line, names, nnames, has_header,
                                    o->quote);
                break;
            }
            if (has_header)
                continue;
        } else if (state == 1) {
            state = 2;
            if (has_header && none_numbers(&cs))
                continue; /* the units row */
        }
        /* A data row. */
        size_t need = (size_t)(xcol > ycol ? xcol : ycol) + 1;
        if (cs.n < need) {
            st = hl_comp_fail(c, HL_ERR_PARSE, fp,
                              "%s:%d: the row has %zu columns, column %zu is needed", label,
                              lineno, cs.n, need);
            break;
        }
        double xval, yval;
        long bad = !parse_number(cs.cell[xcol], &xval)   ? xcol
                   : !parse_number(cs.cell[ycol], &yval) ? ycol
                                                         : -1;
        if (bad >= 0 && o->quote) {
            st = hl_comp_fail(c, HL_ERR_PARSE, fp, "%s:%d:%ld: '%s' is not a number", label,
                              lineno, bad + 1, cs.cell[bad]);
            break;
        }
        if (bad >= 0) {
            st = hl_comp_fail(c, HL_ERR_PARSE, fp,
                              "%s:%d:%ld: the cell is not a number (%zu characters)", label,
                              lineno, bad + 1, strlen(cs.cell[bad]));
            break;
        }
        if (o->x_name && nrows > 0 && !(xval > xy[2 * (nrows - 1)])) {
            if (o->quote)
                st = hl_comp_fail(c, HL_ERR_PARSE, fp,
                                  "%s:%d: %s %.15g is not greater than %.15g on the row "
                                  "before; the %s column must increase strictly",
                                  label, lineno, o->x_name, xval, xy[2 * (nrows - 1)],
                                  o->x_name);
            else
                st = hl_comp_fail(c, HL_ERR_PARSE, fp,
                                  "%s:%d: the %s is not greater than on the row before; the "
                                  "%s column must increase strictly",
                                  label, lineno, o->x_name, o->x_name);
            break;
        }
        if (nrows == caprows) {
            size_t cap = caprows ? 2 * caprows : 256;
            double *nxy = hl_realloc(xy, 2 * cap * sizeof *nxy);
            if (nxy)
                xy = nxy;
            int *nli = nxy ? hl_realloc(lines, cap * sizeof *nli) : NULL;
            if (nli)
                lines = nli;
            if (!nxy || !nli) {
                st = hl_comp_fail(c, HL_ERR_NOMEM, fp, "out of memory reading '%s'", label);
                break;
            }
            caprows = cap;
        }
        xy[2 * nrows] = xval;
        xy[2 * nrows + 1] = yval;
        lines[nrows] = lineno;
        nrows++;
    }
    free(names);
    free(cs.cell);
    if (st == HL_OK && nrows == 0)
        st = hl_comp_fail(c, HL_ERR_PARSE, fp, "%s: the table has no data rows", label);
    if (st != HL_OK) {
        free(xy);
        free(lines);
        return st;
    }
    /* Keep only what is used; shrinking cannot fail in a way that matters. */
    double *sxy = hl_realloc(xy, 2 * nrows * sizeof *sxy);
    int *sli = hl_realloc(lines, nrows * sizeof *sli);
    out->xy = sxy ? sxy : xy;
    out->line = sli ? sli : lines;
    out->n = nrows;
    return HL_OK;
}
