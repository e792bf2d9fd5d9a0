/* hoplite — reading results JSON, CSV and MAT-files back (results_read.h). */
#include <hoplite/alloc.h>
#include <hoplite/results_read.h>
#include <hoplite/csv.h>
#include <hoplite/files.h>
#include <hoplite/util.h>

#include <cjson/cJSON.h>
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "results_priv.h"

/* Results files are read whole; this bounds the memory a wrong file name can cost. */
#define MAX_FILE_BYTES ((size_t)1 << 30)

void hl_dataset_free(hl_dataset *ds)
{
    if (!ds)
        return;
    for (size_t i = 0; i < ds->nvars; i++) {
        free(ds->names ? ds->names[i] : NULL);
        free(ds->units ? ds->units[i] : NULL);
        free(ds->values ? ds->values[i] : NULL);
        free(ds->display_units ? ds->display_units[i] : NULL);
    }
    free(ds->display_units);
    free(ds->names);
    free(ds->units);
    free(ds->values);
    free(ds->time);
    free(ds->source);
    free(ds->model);
    free(ds->run_id);
    free(ds);
}

long hl_dataset_find(const hl_dataset *ds, const char *name)
{
    for (size_t i = 0; i < ds->nvars; i++)
        if (strcmp(ds->names[i], name) == 0)
            return (long)i;
    return -1;
}

/* A third of the name's letters, plus one. */
static size_t dataset_rule(const char *name, const char *cand)
{
    (void)cand;
    return strlen(name) / 3 + 1;
}

const char *hl_dataset_suggest(const hl_dataset *ds, const char *name)
{
    return hl_suggest(name, (const char *const *)ds->names, ds->nvars, dataset_rule);
}

static hl_status read_file(const char *path, char **buf, size_t *len, hl_diag *d)
{
    hl_file_error e;
    hl_status s = hl_file_read(path, MAX_FILE_BYTES, buf, len, &e);
    if (s == HL_OK)
        return HL_OK;
    hl_where w = hl_where_file(path, 0);
    switch (e.fail) {
    case HL_FILE_OPEN:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot open: %s", strerror(e.err));
    case HL_FILE_NOT_REGULAR:
        return hl_diag_error(d, HL_ERR_IO, w, "cannot read: not a regular file");
    case HL_FILE_TOO_BIG:
        return hl_diag_error(d, HL_ERR_LIMIT, w, "file is larger than 1 GiB");
    case HL_FILE_NOMEM:
        return hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
    default:
        return hl_diag_error(d, HL_ERR_IO, w, "read error: %s", strerror(e.err));
    }
}

/* Allocate the columns of a dataset: nvars names/units/values of n samples. */
static int ds_alloc(hl_dataset *ds, size_t nvars, size_t n)
{
    ds->n = n;
    ds->time = calloc(n ? n : 1, sizeof *ds->time);
    ds->names = calloc(nvars ? nvars : 1, sizeof *ds->names);
    ds->units = calloc(nvars ? nvars : 1, sizeof *ds->units);
    ds->values = calloc(nvars ? nvars : 1, sizeof *ds->values);
    if (!ds->time || !ds->names || !ds->units || !ds->values)
        return 0;
    ds->nvars = nvars;
    for (size_t i = 0; i < nvars; i++) {
        ds->values[i] = malloc((n ? n : 1) * sizeof **ds->values);
        if (!ds->values[i])
            return 0;
    }
    return 1;
}

/* ------------------------------------------------------------------------ JSON ---- */

static int json_numbers(const cJSON *arr, double *out, size_t n)
{
    size_t i = 0;
    const cJSON *v;
    cJSON_ArrayForEach(v, arr)
    {
        if (i >= n)
            return 0;
        if (cJSON_IsNumber(v))
            out[i] = v->valuedouble;
        else if (cJSON_IsNull(v))
            out[i] = NAN;
        else
            return 0;
        i++;
    }
    return i == n;
}

static hl_status read_json(const char *path, const char *buf, size_t len, hl_dataset *ds,
                           hl_diag *d)
{
    hl_where w = hl_where_file(path, 0);
    cJSON *root = cJSON_ParseWithLength(buf, len);
    if (!root) {
        /* cJSON gives the position of the error; count lines up to it. */
        const char *at = cJSON_GetErrorPtr();
        int line = 1;
        if (at && at >= buf && at <= buf + len)
            for (const char *p = buf; p < at; p++)
                line += *p == '\n';
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, line),
                             "malformed JSON");
    }
    hl_status s = HL_OK;
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(root, "format");
    const cJSON *time = cJSON_GetObjectItemCaseSensitive(root, "time");
    const cJSON *vars = cJSON_GetObjectItemCaseSensitive(root, "variables");
    if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, "hoplite-results") != 0) {
        s = hl_diag_error(d, HL_ERR_PARSE, w,
                          "not a hoplite results file (no \"format\": \"hoplite-results\")");
        goto done;
    }
    if (!cJSON_IsArray(time) || !cJSON_IsObject(vars)) {
        s = hl_diag_error(d, HL_ERR_PARSE, w, "results file without \"time\" or \"variables\"");
        goto done;
    }
    size_t n = (size_t)cJSON_GetArraySize(time), nv = (size_t)cJSON_GetArraySize(vars);
    if (!ds_alloc(ds, nv, n)) {
        s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
        goto done;
    }
    if (!json_numbers(time, ds->time, n)) {
        s = hl_diag_error(d, HL_ERR_PARSE, w, "\"time\" must be an array of numbers");
        goto done;
    }
    const cJSON *model = cJSON_GetObjectItemCaseSensitive(root, "model");
    if (cJSON_IsString(model) && !(ds->model = hl_strdup(model->valuestring))) {
        s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
        goto done;
    }
    const cJSON *sim = cJSON_GetObjectItemCaseSensitive(root, "simulation");
    const cJSON *complete = sim ? cJSON_GetObjectItemCaseSensitive(sim, "complete") : NULL;
    ds->complete = complete ? cJSON_IsTrue(complete) : 1;
    const cJSON *rid = sim ? cJSON_GetObjectItemCaseSensitive(sim, "run_id") : NULL;
    if (cJSON_IsString(rid) && !(ds->run_id = hl_strdup(rid->valuestring))) {
        s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
        goto done;
    }
    size_t i = 0;
    const cJSON *v;
    cJSON_ArrayForEach(v, vars)
    {
        const cJSON *unit = cJSON_GetObjectItemCaseSensitive(v, "unit");
        const cJSON *vals = cJSON_GetObjectItemCaseSensitive(v, "values");
        ds->names[i] = hl_strdup(v->string ? v->string : "");
        ds->units[i] = hl_strdup(cJSON_IsString(unit) ? unit->valuestring : "");
        const cJSON *du = cJSON_GetObjectItemCaseSensitive(v, "display_unit");
        if (cJSON_IsString(du) && *du->valuestring) {
            if (!ds->display_units)
                ds->display_units = calloc(ds->nvars, sizeof *ds->display_units);
            if (!ds->display_units ||
                !(ds->display_units[i] = hl_strdup(du->valuestring))) {
                s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
                goto done;
            }
        }
        if (!ds->names[i] || !ds->units[i]) {
            s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
            goto done;
        }
        if (!cJSON_IsArray(vals) || !json_numbers(vals, ds->values[i], n)) {
            s = hl_diag_error(d, HL_ERR_PARSE, w,
                              "variable '%s': \"values\" must be an array of %zu numbers "
                              "(as many as \"time\")",
                              ds->names[i], n);
            goto done;
        }
        i++;
    }
done:
    cJSON_Delete(root);
    return s;
}

/* ------------------------------------------------------------------------- CSV ---- */

/* The shared CSV scanner (csv_scan.h) in its lenient form (blanks kept, no limits), with
 * the fields of the current record. */
typedef struct csv {
    hl_csv s;
    char **fields;
    size_t nfields;
    int nomem;
    int line; /* line of the scan (where an error was found) */
} csv;

/* Read the next non-empty record. Returns 1 with fields, 0 at the end, -1 on a malformed
 * quote or allocation failure (nomem set). *line_out is the record's first line. */
static int csv_record(csv *c, int *line_out)
{
    hl_csv_error e = hl_csv_next(&c->s);
    c->fields = c->s.f;
    c->nfields = e == HL_CSV_OK ? c->s.n : 0;
    c->line = c->s.line;
    if (e == HL_CSV_NOMEM)
        c->nomem = 1;
    if (e != HL_CSV_OK)
        return -1;
    if (c->s.n == 0)
        return 0;
    *line_out = c->s.rec_line;
    return 1;
}

/* A number field: blanks around allowed, "nan"/"inf" accepted, empty = NaN. */
static int csv_number(const char *s, double *out)
{
    while (*s == ' ' || *s == '\t')
        s++;
    if (!*s) {
        *out = NAN;
        return 1;
    }
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return 0;
    *out = v;
    return 1;
}

static char *trimmed(const char *s, size_t n)
{
    while (n && isspace((unsigned char)*s)) {
        s++;
        n--;
    }
    while (n && isspace((unsigned char)s[n - 1]))
        n--;
    char *r = malloc(n + 1);
    if (r) {
        memcpy(r, s, n);
        r[n] = '\0';
    }
    return r;
}

/* "name [unit]" -> name and unit; otherwise the whole header is the name, unit NULL. */
static int split_header(const char *h, char **name, char **unit)
{
    size_t n = strlen(h);
    const char *open = strrchr(h, '[');
    *unit = NULL;
    while (n && isspace((unsigned char)h[n - 1]))
        n--;
    if (open && n > 0 && h[n - 1] == ']') {
        *name = trimmed(h, (size_t)(open - h));
        *unit = trimmed(open + 1, (size_t)(h + n - 1 - (open + 1)));
        return *name && *unit;
    }
    *name = trimmed(h, n);
    return *name != NULL;
}

/* A comment line of hoplite's CSV ("# hoplite-results version=1 run_id=ID complete=true",
 * or the "# complete=true" a streamed file to a pipe ends with): its fields into ds.
 * Other comment lines are skipped. 0 when out of memory. */
static int csv_comment(const char *p, const char *end, hl_dataset *ds)
{
    for (const char *q = p; q < end; q++) {
        if (end - q > 9 && strncmp(q, "complete=", 9) == 0 && (q == p || q[-1] == ' '))
            ds->complete = end - q >= 13 && strncmp(q + 9, "true", 4) == 0;
        if (end - q > 7 && strncmp(q, "run_id=", 7) == 0 && (q == p || q[-1] == ' ')) {
            size_t n = strcspn(q + 7, " \r\n");
            if ((size_t)(end - q - 7) < n)
                n = (size_t)(end - q - 7);
            free(ds->run_id);
            if (!(ds->run_id = hl_strndup(q + 7, n)))
                return 0;
        }
    }
    return 1;
}

static hl_status read_csv(const char *path, const char *buf, size_t len, hl_dataset *ds,
                          hl_diag *d)
{
    /* Comment lines ("#...") before the header; the reader of the rows skips later ones. */
    ds->complete = 1;
    int skipped = 0;
    while (len > 0 && buf[0] == '#') {
        const char *eol = memchr(buf, '\n', len);
        const char *end = eol ? eol : buf + len;
        if (!csv_comment(buf, end, ds))
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
        size_t k = (size_t)(end - buf) + (eol ? 1 : 0);
        buf += k;
        len -= k;
        skipped++;
    }
    csv c = {0};
    hl_csv_init(&c.s, buf, len, ',');
    c.s.line += skipped;
    /* Separator: a comma, or a semicolon when the first line has none (European CSV). */
    const char *eol = memchr(buf, '\n', len);
    size_t first = eol ? (size_t)(eol - buf) : len;
    if (!memchr(buf, ',', first) && memchr(buf, ';', first))
        c.s.sep = ';';
    hl_status s = HL_OK;
    char **names = NULL, **units = NULL;
    double *rows = NULL;
    size_t ncols = 0, nrows = 0, cap = 0;
    int line = 0, r;
    hl_where w = hl_where_file(path, 0);

    r = csv_record(&c, &line);
    if (r == 0) {
        s = hl_diag_error(d, HL_ERR_PARSE, w, "empty file: no header and no samples");
        goto done;
    }
    if (r < 0)
        goto bad_record;
    ncols = c.nfields;
    names = calloc(ncols, sizeof *names);
    units = calloc(ncols, sizeof *units);
    if (!names || !units)
        goto nomem;
    for (size_t i = 0; i < ncols; i++)
        if (!split_header(c.fields[i], &names[i], &units[i]))
            goto nomem;
    size_t tcol = 0;
    for (size_t i = 0; i < ncols; i++)
        if (strcasecmp(names[i], "time") == 0 || strcasecmp(names[i], "t") == 0) {
            tcol = i;
            break;
        }
    int header_line = line;
    int first_data = 1;
    for (;;) {
        r = csv_record(&c, &line);
        if (r == 0)
            break;
        if (r < 0)
            goto bad_record;
        if (c.fields[0][0] == '#') {
            /* a comment row (the end mark of a streamed file) */
            for (size_t i = 0; i < c.nfields; i++)
                if (!csv_comment(c.fields[i], c.fields[i] + strlen(c.fields[i]), ds))
                    goto nomem;
            continue;
        }
        double probe;
        if (first_data && nrows == 0 && !csv_number(c.fields[0], &probe)) {
            /* The unit row. */
            first_data = 0;
            if (c.nfields != ncols) {
                s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, line),
                                  "the unit row has %zu fields, the header %zu", c.nfields,
                                  ncols);
                goto done;
            }
            for (size_t i = 0; i < ncols; i++) {
                if (units[i])
                    continue;
                units[i] = trimmed(c.fields[i], strlen(c.fields[i]));
                if (!units[i])
                    goto nomem;
            }
            continue;
        }
        first_data = 0;
        if (c.nfields != ncols) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, line),
                              "row has %zu fields, the header (line %d) has %zu", c.nfields,
                              header_line, ncols);
            goto done;
        }
        if (nrows == cap) {
            size_t ncap = cap ? 2 * cap : 1024;
            double *nr = realloc(rows, ncap * ncols * sizeof *nr);
            if (!nr)
                goto nomem;
            rows = nr;
            cap = ncap;
        }
        for (size_t i = 0; i < ncols; i++) {
            if (!csv_number(c.fields[i], &rows[nrows * ncols + i])) {
                s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, line),
                                  "column '%s': '%s' is not a number", names[i], c.fields[i]);
                goto done;
            }
        }
        double t = rows[nrows * ncols + tcol];
        if (!isfinite(t) || (nrows > 0 && t < rows[(nrows - 1) * ncols + tcol])) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, line),
                              "time '%s' is not finite or goes backwards", c.fields[tcol]);
            goto done;
        }
        nrows++;
    }
    if (nrows == 0) {
        s = hl_diag_error(d, HL_ERR_PARSE, w, "no samples: the file has a header but no rows "
                                              "of numbers");
        goto done;
    }
    if (!ds_alloc(ds, ncols - 1, nrows))
        goto nomem;
    for (size_t k = 0; k < nrows; k++)
        ds->time[k] = rows[k * ncols + tcol];
    for (size_t i = 0, j = 0; i < ncols; i++) {
        if (i == tcol)
            continue;
        ds->names[j] = names[i];
        ds->units[j] = units[i] ? units[i] : hl_strdup("");
        names[i] = units[i] = NULL;
        if (!ds->units[j])
            goto nomem;
        for (size_t k = 0; k < nrows; k++)
            ds->values[j][k] = rows[k * ncols + i];
        j++;
    }
    goto done;
bad_record:
    if (c.nomem)
        goto nomem;
    s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, c.line),
                      "malformed CSV: an unterminated or misplaced quote");
    goto done;
nomem:
    s = hl_diag_error(d, HL_ERR_NOMEM, w, "out of memory");
done:
    hl_csv_free(&c.s);
    for (size_t i = 0; i < ncols; i++) {
        free(names ? names[i] : NULL);
        free(units ? units[i] : NULL);
    }
    free(names);
    free(units);
    free(rows);
    return s;
}

/* 1 when path is a regular file of at most MAX_FILE_BYTES that starts as a MAT-file does
 * ("MATLAB 5.0 MAT-file" or "MATLAB 7.3 MAT-file" text header); never blocks. */
static int is_mat_file(const char *path)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        return 0;
    struct stat st;
    char h[6];
    int yes = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
              (unsigned long long)st.st_size <= MAX_FILE_BYTES && read(fd, h, 6) == 6 &&
              memcmp(h, "MATLAB", 6) == 0;
    close(fd);
    return yes;
}

hl_status hl_dataset_read(const char *path, hl_dataset **out, hl_diag *d)
{
    *out = NULL;
    char *buf = NULL;
    size_t len = 0;
    hl_status s;
    int mat = is_mat_file(path);
    if (!mat && (s = read_file(path, &buf, &len, d)) != HL_OK)
        return s;
    hl_dataset *ds = calloc(1, sizeof *ds);
    if (!ds || !(ds->source = hl_strdup(path))) {
        free(ds);
        free(buf);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    const char *p = buf;
    while (!mat && p < buf + len && isspace((unsigned char)*p))
        p++;
    if (mat)
        s = hl_mat_read(path, ds, d);
    else if (p == buf + len)
        s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                          "empty file: no results in it");
    else if (*p == '{')
        s = read_json(path, buf, len, ds, d);
    else
        s = read_csv(path, buf, len, ds, d);
    free(buf);
    if (s == HL_OK && ds->n == 0)
        s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                          "no samples: the results hold no time points");
    if (s != HL_OK) {
        hl_dataset_free(ds);
        return s;
    }
    *out = ds;
    return HL_OK;
}
