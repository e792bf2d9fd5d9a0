/* signal.table — a measured trace read from a CSV file, played back in time (S component).
 *
 * Equation: out(t) = linear interpolation of the chosen column over the time column at the
 * simulation time t; before the first row out = y_first, after the last row out = y_last
 * (ends held). This is Hopsan's 1D lookup table (Signal1DLookupTable: linear, ends held)
 * fed by a time source (TLM_NOTES "Signals"), in one block.
 *
 * File format (read once, at initialise; everything kept in one buffer freed in finish):
 *   - cells separated by ',' (or ';' or a tab, whichever the first content line uses first);
 *     blank lines and lines starting with '#' are skipped; "\r\n" line ends are accepted;
 *     cells may be wrapped in double quotes and padded with blanks;
 *   - an optional header row of column names: the first line, when any of its cells is not
 *     a number;
 *   - an optional units row right after the header: a line none of whose cells is a number
 *     (hoplite's own CSV results have one, ARCHITECTURE §4);
 *   - data rows: the time column and the chosen column must be finite numbers, the time
 *     strictly increasing. Other columns are not read, so they may hold anything.
 * Columns (`column`, `time_column`) are given by header name, or by 1-based number.
 * A relative `file` is relative to the folder of the netlist that defined the component
 * (hl_comp_source_file), or to the current directory for a model built without a file.
 *
 * Look-up: the index of the current interval is kept in the state and walked from there,
 * so a run costs O(rows + steps), not O(rows) per step.
 * Check: tests/signal/test_signal.c, tests "table_interp", "table_relative" and
 * "table_errors".
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/component.h>

#include "signal_init_time.h"
#include "signal_types.h"

enum { OUT };
enum { PAR_FILE, PAR_COLUMN, PAR_TIME_COLUMN };

typedef struct {
    double *tv;  /* [2*n]: t_0, y_0, t_1, y_1, ... (s, column unit); owned, freed in finish */
    size_t n;    /* rows */
    size_t i;    /* current interval: t_i <= t < t_{i+1} at the last look-up (0 <= i < n) */
} table_state;

static const hl_port_def ports[] = {
    {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the column's value at the current time"},
};

static const hl_param_def params[] = {
    {"file", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
     "CSV file; relative to the netlist's folder", ""},
    {"column", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
     "column to play: header name or 1-based number", "2"},
    {"time_column", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
     "time column (s): header name or 1-based number", "1"},
};

/* ------------------------------------------------------------------ look-up ---------- */

static double table_value(table_state *s, double t)
{
    const double *tv = s->tv;
    const size_t n = s->n;
    if (n == 1 || t <= tv[0])
        return tv[1];
    if (t >= tv[2 * (n - 1)])
        return tv[2 * (n - 1) + 1];
    /* Here t_0 < t < t_{n-1}: walk to the interval with t_i <= t < t_{i+1}. */
    size_t i = s->i;
    while (i + 2 < n && t >= tv[2 * (i + 1)])
        i++;
    while (i > 0 && t < tv[2 * i])
        i--;
    s->i = i;
    const double t0 = tv[2 * i], y0 = tv[2 * i + 1];
    const double t1 = tv[2 * i + 2], y1 = tv[2 * i + 3];
    return y0 + (y1 - y0) * (t - t0) / (t1 - t0);
}

/* ------------------------------------------------------------------ reading ---------- */

/* A parsed line: its cells, pointing into the (modified) file buffer. */
typedef struct {
    char **cell;
    size_t n, cap;
} cells;

static int cells_push(cells *cs, char *p)
{
    if (cs->n == cs->cap) {
        size_t cap = cs->cap ? 2 * cs->cap : 16;
        char **nc = realloc(cs->cell, cap * sizeof *nc);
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

/* Read a whole file into a NUL-terminated buffer. Returns NULL with errno set. */
static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 1 >= cap) {
            char *nb = realloc(buf, 2 * cap);
            if (!nb) {
                free(buf);
                buf = NULL;
                errno = ENOMEM;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                int e = errno ? errno : EIO;
                free(buf);
                buf = NULL;
                errno = e;
            }
            break;
        }
    }
    fclose(f);
    if (buf)
        buf[n] = '\0';
    return buf;
}

/* The path to open: `file` as given when absolute or when there is no source file, else
 * joined to the source file's folder. Returns a malloc'd string or NULL. */
static char *resolve_path(const char *file, const char *source)
{
    const char *slash = source ? strrchr(source, '/') : NULL;
    size_t dirlen = (file[0] == '/' || !slash) ? 0 : (size_t)(slash - source) + 1;
    size_t flen = strlen(file);
    char *p = malloc(dirlen + flen + 1);
    if (!p)
        return NULL;
    memcpy(p, source ? source : "", dirlen);
    memcpy(p + dirlen, file, flen + 1);
    return p;
}

/* Everything init needs to free on every exit path. */
typedef struct {
    char *path;
    char *buf;
    cells cs;
    double *tv;
} reader;

static void reader_free(reader *r)
{
    free(r->path);
    free(r->buf);
    free(r->cs.cell);
    free(r->tv);
}

/* Column index (0-based) of `spec` in the header (may be NULL), or -1. A header name
 * match wins over a number, so a column named "2" is found by its name. */
static long find_column(const char *spec, char *const *names, size_t nnames)
{
    for (size_t k = 0; names && k < nnames; k++)
        if (strcmp(names[k], spec) == 0)
            return (long)k;
    char *end = NULL;
    long v = strtol(spec, &end, 10);
    if (end != spec && *end == '\0' && v >= 1 && (size_t)v <= nnames)
        return v - 1;
    return -1;
}

/* Failure message for an unknown column, listing the available ones. */
static hl_status unknown_column(hl_comp *c, const char *param, const char *spec,
                                const char *path, int line, char *const *names,
                                size_t nnames, int has_header)
{
    char list[512];
    size_t used = 0;
    list[0] = '\0';
    if (has_header) {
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
    return hl_comp_fail(c, HL_ERR_UNKNOWN_NAME, param,
                        "%s:%d: no column '%s'; the columns are %s", path, line, spec, list);
}

static hl_status table_init(hl_comp *c)
{
    table_state *s = c->state;
    reader r = {0};
    s->tv = NULL;
    s->n = 0;
    s->i = 0;

    const char *file = hl_text(c, PAR_FILE);
    if (file[0] == '\0')
        return hl_comp_fail(c, HL_ERR_IO, "file", "no file given: set the parameter 'file' "
                                                  "to a CSV file");
    r.path = resolve_path(file, hl_comp_source_file(c));
    if (!r.path)
        return hl_comp_fail(c, HL_ERR_NOMEM, "file", "out of memory");
    r.buf = read_file(r.path);
    if (!r.buf) {
        int e = errno;
        hl_status st = hl_comp_fail(c, e == ENOMEM ? HL_ERR_NOMEM : HL_ERR_IO, "file",
                                    "cannot read '%s': %s", r.path, strerror(e));
        reader_free(&r);
        return st;
    }

    /* The separator: the first of ',', ';', tab on the first line that is neither blank
     * nor a comment; ',' if none. */
    char sep = ',';
    {
        const char *ln = r.buf;
        for (;;) {
            const char *q = ln + strspn(ln, " \t\r");
            if (*q != '\n' && *q != '#')
                break;
            const char *nx = strchr(ln, '\n');
            if (!nx)
                break;
            ln = nx + 1;
        }
        size_t eol = strcspn(ln, "\n");
        size_t best = eol;
        for (const char *q = ",;\t"; *q; q++) {
            const char *hit = memchr(ln, *q, eol);
            if (hit && (size_t)(hit - ln) < best) {
                best = (size_t)(hit - ln);
                sep = *q;
            }
        }
    }

    /* Header names are kept as pointers into buf (a copy of the list, since cs is reused). */
    char **names = NULL;
    size_t nnames = 0;
    int has_header = 0, header_line = 0, state = 0; /* 0 first line, 1 after header, 2 data */
    long tcol = -1, ycol = -1;
    size_t nrows = 0, caprows = 0;
    const char *tspec = hl_text(c, PAR_TIME_COLUMN), *yspec = hl_text(c, PAR_COLUMN);
    hl_status st = HL_OK;

    char *p = r.buf;
    int lineno = 0;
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
        if (!split_line(line, sep, &r.cs)) {
            st = hl_comp_fail(c, HL_ERR_NOMEM, "file", "out of memory reading '%s'", r.path);
            break;
        }
        if (state == 0) {
            state = 1;
            header_line = lineno;
            if (!all_numbers(&r.cs)) {
                has_header = 1;
                nnames = r.cs.n;
                names = malloc(nnames * sizeof *names);
                if (!names) {
                    st = hl_comp_fail(c, HL_ERR_NOMEM, "file", "out of memory");
                    break;
                }
                memcpy(names, r.cs.cell, nnames * sizeof *names);
            } else {
                nnames = r.cs.n;
            }
            tcol = find_column(tspec, names, nnames);
            if (tcol < 0) {
                st = unknown_column(c, "time_column", tspec, r.path, header_line, names,
                                    nnames, has_header);
                break;
            }
            ycol = find_column(yspec, names, nnames);
            if (ycol < 0) {
                st = unknown_column(c, "column", yspec, r.path, header_line, names, nnames,
                                    has_header);
                break;
            }
            if (has_header)
                continue;
        } else if (state == 1) {
            state = 2;
            if (has_header && none_numbers(&r.cs))
                continue; /* the units row */
        }
        /* A data row. */
        size_t need = (size_t)(tcol > ycol ? tcol : ycol) + 1;
        if (r.cs.n < need) {
            st = hl_comp_fail(c, HL_ERR_PARSE, "file",
                              "%s:%d: the row has %zu columns, column %zu is needed", r.path,
                              lineno, r.cs.n, need);
            break;
        }
        double tval, yval;
        if (!parse_number(r.cs.cell[tcol], &tval)) {
            st = hl_comp_fail(c, HL_ERR_PARSE, "file", "%s:%d:%ld: '%s' is not a number",
                              r.path, lineno, tcol + 1, r.cs.cell[tcol]);
            break;
        }
        if (!parse_number(r.cs.cell[ycol], &yval)) {
            st = hl_comp_fail(c, HL_ERR_PARSE, "file", "%s:%d:%ld: '%s' is not a number",
                              r.path, lineno, ycol + 1, r.cs.cell[ycol]);
            break;
        }
        if (nrows > 0 && !(tval > r.tv[2 * (nrows - 1)])) {
            st = hl_comp_fail(c, HL_ERR_PARSE, "file",
                              "%s:%d: time %.15g is not greater than %.15g on the row "
                              "before; the time column must increase strictly",
                              r.path, lineno, tval, r.tv[2 * (nrows - 1)]);
            break;
        }
        if (nrows == caprows) {
            size_t cap = caprows ? 2 * caprows : 256;
            double *ntv = realloc(r.tv, 2 * cap * sizeof *ntv);
            if (!ntv) {
                st = hl_comp_fail(c, HL_ERR_NOMEM, "file", "out of memory reading '%s'",
                                  r.path);
                break;
            }
            r.tv = ntv;
            caprows = cap;
        }
        r.tv[2 * nrows] = tval;
        r.tv[2 * nrows + 1] = yval;
        nrows++;
    }
    free(names);
    if (st == HL_OK && nrows == 0)
        st = hl_comp_fail(c, HL_ERR_PARSE, "file", "%s: the table has no data rows", r.path);
    if (st != HL_OK) {
        reader_free(&r);
        return st;
    }
    /* Keep only the table; shrinking cannot fail in a way that matters. */
    double *tv = realloc(r.tv, 2 * nrows * sizeof *tv);
    s->tv = tv ? tv : r.tv;
    s->n = nrows;
    s->i = 0;
    r.tv = NULL;
    reader_free(&r);
    /* sample 0 holds the trace at the start time, as the step equation would give */
    hl_out(c, OUT, table_value(s, signal_init_time(c)));
    return HL_OK;
}

static hl_status table_step(hl_comp *c, double t)
{
    hl_out(c, OUT, table_value(c->state, t));
    return HL_OK;
}

static void table_finish(hl_comp *c)
{
    table_state *s = c->state;
    free(s->tv);
    s->tv = NULL;
    s->n = 0;
    s->i = 0;
}

const hl_type hl_type_signal_table = {
    .name = "signal.table",
    .kind = HL_KIND_S,
    .summary = "measured trace from a CSV file, linear in time, ends held",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(table_state),
    .init = table_init,
    .step = table_step,
    .finish = table_finish,
    .equations = "out(t) = y_i + (y_{i+1} - y_i)*(t - t_i)/(t_{i+1} - t_i) for t_i <= t < "
                 "t_{i+1}; out = y_1 for t <= t_1, y_n for t >= t_n  [linear 1D table with "
                 "ends held, as Hopsan Signal1DLookupTable fed by a time source]",
};
