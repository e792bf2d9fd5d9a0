/* hoplite diagnose — measured-data reader (measured.h). */
#include <hoplite/alloc.h>
#include <hoplite/measured.h>

#include <hoplite/csv.h>
#include <hoplite/files.h>
#include <hoplite/results_read.h>
#include <hoplite/util.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>

/* ------------------------------------------------------------------ CSV records ---- */

/* A record: the fields of the scanner's current record (not owned) and its line. */
typedef struct csv_row {
    char **f;
    size_t n;
    int line; /* 1-based line where the record starts */
} csv_row;

/* The shared scanner (csv_scan.h) in its strict form: blanks trimmed, NUL bytes and stray
 * quotes refused, the hl_limits on columns and field length in effect. */
typedef struct csv_in {
    hl_csv c;
    const char *name;
    hl_diag *d;
} csv_in;

static csv_in csv_open(const char *buf, size_t len, const char *name, hl_diag *d,
                       const hl_limits *lim)
{
    csv_in in;
    hl_csv_init(&in.c, buf, len, ',');
    in.c.trim = 1;
    in.c.strict = 1;
    in.c.max_columns = hl_limit_get(lim, HL_LIMIT_MEASURED_COLUMNS);
    in.c.max_field = hl_limit_get(lim, HL_LIMIT_MEASURED_FIELD);
    in.name = name;
    in.d = d;
    return in;
}

static void csv_close(csv_in *in)
{
    hl_csv_free(&in->c);
}

/* Read the next record; returns HL_OK with r->n == 0 at the end of input. */
static hl_status csv_next(csv_in *in, csv_row *r)
{
    hl_csv_error e = hl_csv_next(&in->c);
    r->f = in->c.f;
    r->n = e == HL_CSV_OK ? in->c.n : 0;
    r->line = in->c.rec_line;
    hl_where w = hl_where_file(in->name, in->c.err_line);
    char lt[HL_LIMIT_TEXT];
    switch (e) {
    case HL_CSV_OK:
        return HL_OK;
    case HL_CSV_UNTERMINATED:
        return hl_diag_error(in->d, HL_ERR_PARSE, w, "unterminated quoted field");
    case HL_CSV_TEXT_AFTER_QUOTE:
        return hl_diag_error(in->d, HL_ERR_PARSE, w, "text after a closing quote");
    case HL_CSV_NUL:
        return hl_diag_error(in->d, HL_ERR_PARSE, w, "NUL byte in the data");
    case HL_CSV_QUOTE_IN_FIELD:
        return hl_diag_error(in->d, HL_ERR_PARSE, w, "a quote inside an unquoted field");
    case HL_CSV_FIELD_LIMIT:
        return hl_diag_error(in->d, HL_ERR_LIMIT, w, "a field is longer than the limit of %s; %s",
                             hl_limit_format(HL_LIMIT_MEASURED_FIELD, in->c.max_field, lt,
                                             sizeof lt),
                             hl_limit_hint(HL_LIMIT_MEASURED_FIELD));
    case HL_CSV_COLUMN_LIMIT:
        return hl_diag_error(in->d, HL_ERR_LIMIT, w, "more than the limit of %zu columns; %s",
                             in->c.max_columns, hl_limit_hint(HL_LIMIT_MEASURED_COLUMNS));
    case HL_CSV_NOMEM:
        break;
    }
    return hl_diag_error(in->d, HL_ERR_NOMEM, w, "out of memory");
}

static void row_free(csv_row *r)
{
    r->f = NULL;
    r->n = 0;
}

/* --------------------------------------------------------------------- parsing ---- */

void hl_measured_free(hl_measured *m)
{
    if (!m)
        return;
    for (size_t i = 0; i < m->nch; i++) {
        hl_channel *c = &m->ch[i];
        free(c->column);
        free(c->var);
        free(c->unit);
        free(c->si_unit);
        free(c->t);
        free(c->v);
    }
    free(m->ch);
    free(m->file);
    free(m->time_unit);
    free(m);
}

static hl_status ch_push(hl_channel *c, size_t *cap, double t, double v)
{
    if (c->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        double *nt = realloc(c->t, nc * sizeof *nt);
        if (!nt)
            return HL_ERR_NOMEM;
        c->t = nt;
        double *nv = realloc(c->v, nc * sizeof *nv);
        if (!nv)
            return HL_ERR_NOMEM;
        c->v = nv;
        *cap = nc;
    }
    c->t[c->n] = t;
    c->v[c->n] = v;
    c->n++;
    return HL_OK;
}

static hl_status parse_body(csv_in *in, csv_row *r, hl_measured *m)
{
    hl_status s = csv_next(in, r);
    /* comment lines before the header: hoplite's own CSV results start with one */
    while (s == HL_OK && r->n > 0 && r->f[0][0] == '#')
        s = csv_next(in, r);
    if (s != HL_OK)
        return s;
    if (r->n == 0)
        return hl_diag_error(in->d, HL_ERR_PARSE, hl_where_file(in->name, 1),
                             "empty file: expected a header row 'time,VARIABLE,...'");
    if (r->n < 2)
        return hl_diag_error(in->d, HL_ERR_PARSE, hl_where_file(in->name, r->line),
                             "the header names no channel: expected 'time,VARIABLE,...'");
    m->nch = r->n - 1;
    m->ch = calloc(m->nch, sizeof *m->ch);
    size_t *cap = calloc(m->nch, sizeof *cap);
    if (!m->ch || !cap) {
        free(cap);
        return hl_diag_error(in->d, HL_ERR_NOMEM, hl_where_file(in->name, 0), "out of memory");
    }
    for (size_t i = 0; i < m->nch; i++) {
        const char *nm = r->f[i + 1];
        if (!*nm) {
            free(cap);
            return hl_diag_error(in->d, HL_ERR_PARSE, hl_where_file(in->name, r->line),
                                 "column %zu has no name", i + 2);
        }
        for (size_t j = 0; j < i; j++)
            if (strcmp(m->ch[j].column, nm) == 0) {
                free(cap);
                return hl_diag_error(in->d, HL_ERR_DUPLICATE, hl_where_file(in->name, r->line),
                                     "column '%s' appears twice", nm);
            }
        m->ch[i].column = hl_strdup(nm);
        m->ch[i].var = hl_strdup(nm);
        m->ch[i].unit = hl_strdup("");
        if (!m->ch[i].column || !m->ch[i].var || !m->ch[i].unit) {
            free(cap);
            return hl_diag_error(in->d, HL_ERR_NOMEM, hl_where_file(in->name, 0),
                                 "out of memory");
        }
    }
    size_t ncols = r->n;
    int first = 1;
    double tprev = 0;
    int prev_line = 0;
    for (;;) {
        if ((s = csv_next(in, r)) != HL_OK)
            break;
        if (r->n == 0)
            break;
        if (r->n != ncols) {
            s = hl_diag_error(in->d, HL_ERR_PARSE, hl_where_file(in->name, r->line),
                              "%zu fields, the header has %zu", r->n, ncols);
            break;
        }
        double t;
        if (!hl_parse_double(r->f[0], &t)) {
            if (first && m->nrows == 0) {
                /* the units row */
                first = 0;
                free(m->time_unit);
                m->time_unit = hl_strdup(r->f[0]);
                for (size_t i = 0; i < m->nch; i++) {
                    free(m->ch[i].unit);
                    m->ch[i].unit = hl_strdup(r->f[i + 1]);
                    if (!m->ch[i].unit)
                        s = HL_ERR_NOMEM;
                }
                if (!m->time_unit || s != HL_OK) {
                    s = hl_diag_error(in->d, HL_ERR_NOMEM, hl_where_file(in->name, 0),
                                      "out of memory");
                    break;
                }
                continue;
            }
            s = hl_diag_error(in->d, HL_ERR_PARSE, hl_where_file(in->name, r->line),
                              "time '%s' is not a number", r->f[0]);
            break;
        }
        first = 0;
        if (m->nrows > 0 && !(t > tprev)) {
            s = hl_diag_error(in->d, HL_ERR_RANGE, hl_where_file(in->name, r->line),
                              "time %.17g is not after the previous row's %.17g (line %d): "
                              "time must increase strictly",
                              t, tprev, prev_line);
            break;
        }
        tprev = t;
        prev_line = r->line;
        m->nrows++;
        for (size_t i = 0; i < m->nch && s == HL_OK; i++) {
            const char *f = r->f[i + 1];
            if (!*f)
                continue; /* no sample of this channel at this time */
            double v;
            if (!hl_parse_double(f, &v)) {
                s = hl_diag_error(in->d, HL_ERR_PARSE,
                                  (hl_where){in->name, r->line, NULL, m->ch[i].column, NAN},
                                  "'%s' is not a number (column '%s')", f, m->ch[i].column);
                break;
            }
            if (ch_push(&m->ch[i], &cap[i], t, v) != HL_OK)
                s = hl_diag_error(in->d, HL_ERR_NOMEM, hl_where_file(in->name, 0),
                                  "out of memory");
        }
        if (s != HL_OK)
            break;
    }
    free(cap);
    if (s == HL_OK && m->nrows == 0)
        s = hl_diag_error(in->d, HL_ERR_RANGE, hl_where_file(in->name, r->line),
                          "no data rows: too few samples");
    return s;
}

hl_status hl_measured_parse(const char *buf, size_t len, const char *name, hl_diag *d,
                            hl_measured **out)
{
    return hl_measured_parse_with_limits(buf, len, name, NULL, d, out);
}

hl_status hl_measured_parse_with_limits(const char *buf, size_t len, const char *name,
                                        const hl_limits *lim, hl_diag *d, hl_measured **out)
{
    *out = NULL;
    if (!name)
        name = "<memory>";
    hl_measured *m = calloc(1, sizeof *m);
    if (!m)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(name, 0), "out of memory");
    m->file = hl_strdup(name);
    m->time_unit = hl_strdup("");
    if (!m->file || !m->time_unit) {
        hl_measured_free(m);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(name, 0), "out of memory");
    }
    m->lim = hl_limits_effective(lim);
    csv_in in = csv_open(buf, len, name, d, &m->lim);
    /* a UTF-8 byte order mark */
    if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB &&
        (unsigned char)buf[2] == 0xBF)
        in.c.p += 3;
    csv_row r = {0};
    hl_status s = parse_body(&in, &r, m);
    row_free(&r);
    csv_close(&in);
    if (s != HL_OK) {
        hl_measured_free(m);
        return s;
    }
    *out = m;
    return HL_OK;
}

hl_status hl_measured_slurp(const char *path, size_t max, hl_diag *d, char **buf,
                            size_t *len)
{
    hl_file_error e;
    hl_status s = hl_file_read(path, max, buf, len, &e);
    if (s == HL_OK)
        return HL_OK;
    char lt[HL_LIMIT_TEXT];
    hl_where w = hl_where_file(path, 0);
    switch (e.fail) {
    case HL_FILE_TOO_BIG:
        return hl_diag_error(d, HL_ERR_LIMIT, w, "file larger than the limit of %s; %s",
                             hl_limit_format(HL_LIMIT_MEASURED_SIZE, max, lt, sizeof lt),
                             hl_limit_hint(HL_LIMIT_MEASURED_SIZE));
    case HL_FILE_OPEN:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot open: %s", strerror(e.err));
    case HL_FILE_NOT_REGULAR:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot read: not a regular file");
    case HL_FILE_NOMEM:
        return hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
    default:
        return hl_diag_error(d, HL_ERR_IO, w, "read error: %s", strerror(e.err));
    }
}

hl_status hl_measured_read(const char *path, hl_diag *d, hl_measured **out)
{
    return hl_measured_read_with_limits(path, NULL, d, out);
}

/* Measured data from hoplite's own results (a MAT-file or results JSON, read by
 * hl_dataset_read): each column a channel with its unit, time in s; a NaN is no sample.
 * The size limit of measured data holds for these files too. */
static hl_status from_results(const char *path, const hl_limits *lim, hl_diag *d,
                              hl_measured **out)
{
    hl_dataset *ds = NULL;
    hl_status s = hl_dataset_read(path, &ds, d);
    if (s != HL_OK)
        return s;
    hl_measured *m = calloc(1, sizeof *m);
    if (m) {
        m->file = hl_strdup(path);
        m->time_unit = hl_strdup("s");
        m->lim = hl_limits_effective(lim);
        m->nch = ds->nvars;
        m->ch = calloc(ds->nvars ? ds->nvars : 1, sizeof *m->ch);
    }
    if (!m || !m->file || !m->time_unit || !m->ch)
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    for (size_t k = 1; s == HL_OK && k < ds->n; k++)
        if (!(ds->time[k] > ds->time[k - 1]))
            s = hl_diag_error(d, HL_ERR_RANGE, hl_where_file(path, 0),
                              "time %.17g (sample %zu) is not after the previous one: time "
                              "must increase strictly",
                              ds->time[k], k + 1);
    for (size_t i = 0; s == HL_OK && i < ds->nvars; i++) {
        hl_channel *c = &m->ch[i];
        c->column = hl_strdup(ds->names[i]);
        c->var = hl_strdup(ds->names[i]);
        c->unit = hl_strdup(ds->units[i]);
        size_t cap = 0;
        if (!c->column || !c->var || !c->unit)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
        for (size_t k = 0; s == HL_OK && k < ds->n; k++)
            if (!isnan(ds->values[i][k]) && ch_push(c, &cap, ds->time[k], ds->values[i][k]))
                s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    if (m)
        m->nrows = ds->n;
    hl_dataset_free(ds);
    if (s != HL_OK) {
        hl_measured_free(m);
        return s;
    }
    *out = m;
    return HL_OK;
}

/* 1 when path starts as a MAT-file or a JSON document does (hoplite's results). */
static int is_results_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    char h[64];
    size_t n = fread(h, 1, sizeof h, f);
    fclose(f);
    if (n >= 6 && memcmp(h, "MATLAB", 6) == 0)
        return 1;
    size_t k = 0;
    while (k < n && (h[k] == ' ' || h[k] == '\t' || h[k] == '\r' || h[k] == '\n'))
        k++;
    return k < n && h[k] == '{';
}

hl_status hl_measured_read_with_limits(const char *path, const hl_limits *lim, hl_diag *d,
                                       hl_measured **out)
{
    char *buf;
    size_t len;
    *out = NULL;
    /* the checks of a reader first (a regular file within the limit), then the format */
    struct stat st;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode) &&
        (unsigned long long)st.st_size <= hl_limit_get(lim, HL_LIMIT_MEASURED_SIZE) &&
        is_results_file(path))
        return from_results(path, lim, d, out);
    hl_status s =
        hl_measured_slurp(path, hl_limit_get(lim, HL_LIMIT_MEASURED_SIZE), d, &buf, &len);
    if (s != HL_OK)
        return s;
    s = hl_measured_parse_with_limits(buf, len, path, lim, d, out);
    free(buf);
    return s;
}

/* ------------------------------------------------------------------------- map ---- */

hl_status hl_measured_apply_map(hl_measured *m, const char *buf, size_t len, const char *name,
                                hl_diag *d)
{
    csv_in in = csv_open(buf, len, name ? name : "<map>", d, &m->lim);
    csv_row r = {0};
    hl_status s;
    while ((s = csv_next(&in, &r)) == HL_OK && r.n > 0) {
        if (r.f[0][0] == '#')
            continue;
        if (r.n < 2 || r.n > 3) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(in.name, r.line),
                              "expected 'column,variable[,unit]', got %zu fields", r.n);
            break;
        }
        if (strcmp(r.f[0], "column") == 0 && strcmp(r.f[1], "variable") == 0)
            continue; /* a header row */
        int found = 0;
        if (m->nch > 0 && (strcmp(r.f[0], "time") == 0) && r.n == 3 &&
            strcmp(r.f[1], "time") == 0) {
            free(m->time_unit);
            m->time_unit = hl_strdup(r.f[2]);
            found = 1;
        }
        for (size_t i = 0; i < m->nch && !found; i++) {
            hl_channel *c = &m->ch[i];
            if (strcmp(c->column, r.f[0]) != 0)
                continue;
            found = 1;
            char *v = hl_strdup(r.f[1]);
            char *u = r.n == 3 ? hl_strdup(r.f[2]) : NULL;
            if (!v || (r.n == 3 && !u)) {
                free(v);
                free(u);
                s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(in.name, 0), "out of memory");
                break;
            }
            free(c->var);
            c->var = v;
            if (u) {
                free(c->unit);
                c->unit = u;
            }
        }
        if (s != HL_OK)
            break;
        if (!found) {
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(in.name, r.line),
                              "the map names column '%s', which %s does not have", r.f[0],
                              m->file);
            break;
        }
    }
    row_free(&r);
    csv_close(&in);
    return s;
}

/* ------------------------------------------------------------------------ bind ---- */

/* SI value = a*v + b for a unit (affine: degC). */
static hl_status unit_affine(const hl_registry *reg, const char *from, const char *to,
                             double *a, double *b)
{
    double y0, y1;
    if (hl_registry_convert(reg, 0.0, from, to, &y0) != HL_OK ||
        hl_registry_convert(reg, 1.0, from, to, &y1) != HL_OK)
        return HL_ERR_UNIT;
    *a = y1 - y0;
    *b = y0;
    return HL_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

hl_status hl_measured_bind(hl_measured *m, const hl_registry *reg, hl_unit_of_fn unit_of,
                           void *ctx, hl_diag *d)
{
    hl_status first = HL_OK;
    /* time unit */
    double ta = 1, tb = 0;
    if (m->time_unit[0]) {
        if (hl_registry_units_compatible(reg, m->time_unit, "s") != 1 ||
            unit_affine(reg, m->time_unit, "s", &ta, &tb) != HL_OK)
            return hl_diag_error(d, HL_ERR_UNIT, hl_where_file(m->file, 2),
                                 "the time column's unit '%s' is not a time", m->time_unit);
    }
    for (size_t i = 0; i < m->nch; i++) {
        hl_channel *c = &m->ch[i];
        hl_where w = {m->file, 1, NULL, c->column, NAN};
        const char *si = unit_of(ctx, c->var);
        if (!si) {
            hl_status s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, w,
                                        "column '%s' names no variable of the model ('%s'); "
                                        "use full names such as 'cyl.P1.p' or a --map file",
                                        c->column, c->var);
            if (first == HL_OK)
                first = s;
            continue;
        }
        free(c->si_unit);
        c->si_unit = hl_strdup(si);
        double a = 1, b = 0;
        if (c->unit[0] && strcmp(c->unit, si) != 0) {
            int ok = hl_registry_units_compatible(reg, c->unit, si[0] ? si : "1");
            if (ok != 1 || unit_affine(reg, c->unit, si[0] ? si : "1", &a, &b) != HL_OK) {
                w.line = 2;
                hl_status s = hl_diag_error(d, HL_ERR_UNIT, w,
                                            ok < 0 ? "unknown unit '%s' for '%s' (SI unit %s)"
                                                   : "unit '%s' of '%s' has another dimension "
                                                     "than the variable's SI unit '%s'",
                                            c->unit, c->column, si[0] ? si : "1");
                if (first == HL_OK)
                    first = s;
                continue;
            }
        }
        if (c->n < HL_MEAS_MIN_SAMPLES) {
            hl_status s = hl_diag_error(d, HL_ERR_RANGE, w,
                                        "column '%s' has %zu samples, at least %d are needed",
                                        c->column, c->n, HL_MEAS_MIN_SAMPLES);
            if (first == HL_OK)
                first = s;
            continue;
        }
        /* a unit whose scale overflows (or a value it scales past a double's range) would
         * make infinite or NaN samples: refused, never fitted */
        size_t bad = c->n;
        for (size_t k = 0; k < c->n; k++) {
            c->v[k] = a * c->v[k] + b;
            c->t[k] = ta * c->t[k] + tb;
            if (bad == c->n && !(isfinite(c->v[k]) && isfinite(c->t[k])))
                bad = k;
        }
        if (bad < c->n) {
            w.line = 2;
            hl_status s = hl_diag_error(d, HL_ERR_RANGE, w,
                                        "column '%s': sample %zu is not finite once converted "
                                        "to SI (unit '%s' to '%s', time unit '%s' to 's'): the "
                                        "unit's scale is out of a double's range",
                                        c->column, bad + 1, c->unit[0] ? c->unit : si,
                                        si[0] ? si : "1", m->time_unit[0] ? m->time_unit : "s");
            if (first == HL_OK)
                first = s;
            continue;
        }
        /* A gap: neighbours further apart than 5 times the median spacing. */
        double *dt = malloc((c->n - 1) * sizeof *dt);
        if (!dt)
            return hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
        for (size_t k = 0; k + 1 < c->n; k++)
            dt[k] = c->t[k + 1] - c->t[k];
        qsort(dt, c->n - 1, sizeof *dt, cmp_double);
        c->gap = 5.0 * dt[(c->n - 1) / 2];
        free(dt);
    }
    if (first == HL_OK)
        m->bound = 1;
    return first;
}

int hl_channel_at(const hl_channel *c, double t, double *v)
{
    if (c->n == 0 || t < c->t[0] || t > c->t[c->n - 1])
        return 0;
    size_t lo = 0, hi = c->n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (c->t[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    if (lo == hi) {
        *v = c->v[lo];
        return 1;
    }
    double span = c->t[hi] - c->t[lo];
    if (c->gap > 0 && span > c->gap)
        return 0;
    double w = (t - c->t[lo]) / span;
    *v = c->v[lo] + w * (c->v[hi] - c->v[lo]);
    return 1;
}
