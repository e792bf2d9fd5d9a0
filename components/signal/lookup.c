/* signal.lookup — 1D lookup table y(x) from the netlist or a CSV file (S component).
 *
 * Equation (Hopsan Signal1DLookupTable, LookupTable1D: linear, ends held; TLM_NOTES
 * "Signals"), with the table's points (x_i, y_i), x increasing:
 *   out = y_i + (y_{i+1} - y_i)*(in - x_i)/(x_{i+1} - x_i)   x_i <= in < x_{i+1}
 *   out = y_1   in <= x_1;   out = y_n   in >= x_n
 * Init computes the output from the input's initial value, as Hopsan does.
 *
 * The table (read once, at initialise; kept in one buffer freed in finish):
 *   - `text`, when not empty (it wins over `filename`, as in Hopsan): either points "x:y"
 *     separated by ',', ';', blanks or new lines, e.g. "0:0, 1:10, 2:15", or, when it has
 *     no ':', CSV text read like a file;
 *   - else `filename`, a CSV file read by signal_csv.h (',', ';' or tab separated, '#'
 *     comments, optional header and units rows), relative to the netlist's folder.
 *   Columns `inid` (x) and `outid` (y) are 0-based column numbers and `numlineskip` lines
 *   are dropped from the top first, as in Hopsan (whose `csvsep` and `comment` have no
 *   counterpart: the separator is detected and '#' starts a comment).
 *   Rows in any order are sorted by x (Hopsan sorts too); two rows with the same x are an
 *   error naming both lines. Bad numbers fail with "file:line:column", or "text point N".
 * Look-up: binary search from the interval of the previous step, O(log n) at worst.
 * Check: tests/lib/signal/test_signal_blocks.c, tests "lookup_text", "lookup_file" and
 * "lookup_errors".
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/component.h>
#include <hoplite/alloc.h>

#include "signal_csv.h"
#include "signal_types.h"

enum { IN, OUT };
enum { PAR_FILENAME, PAR_TEXT, PAR_INID, PAR_OUTID, PAR_SKIP };

typedef struct {
    double *xy; /* [2*n]: x_0, y_0, x_1, y_1, ...; owned, freed in finish */
    size_t n;
    size_t i; /* interval of the last look-up */
} lookup_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "table input x"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "y(in), linear, ends held"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_FILENAME] = {"filename", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
                      "CSV file; relative to the netlist's folder", ""},
    [PAR_TEXT] = {"text", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
                  "the table in the netlist: \"x:y, x:y, ...\" or CSV text; wins over filename",
                  ""},
    [PAR_INID] = {"inid", "", 0.0, 0.0, 1e9, HL_PAR_INTEGER, "column of x (0-based)", NULL},
    [PAR_OUTID] = {"outid", "", 1.0, 0.0, 1e9, HL_PAR_INTEGER, "column of y (0-based)", NULL},
    [PAR_SKIP] = {"numlineskip", "", 0.0, 0.0, 1e9, HL_PAR_INTEGER,
                  "lines dropped from the top of the file or CSV text", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_SKIP + 1, "params[]: one row per parameter index");

/* ------------------------------------------------------------------ look-up ---------- */

static double lookup_value(lookup_state *s, double x)
{
    const double *xy = s->xy;
    const size_t n = s->n;
    if (n == 1 || x <= xy[0])
        return xy[1];
    if (x >= xy[2 * (n - 1)])
        return xy[2 * (n - 1) + 1];
    /* Here x_0 < x < x_{n-1}: find i with x_i <= x < x_{i+1}. */
    size_t i = s->i;
    if (!(i + 1 < n && xy[2 * i] <= x && x < xy[2 * (i + 1)])) {
        size_t lo = 0, hi = n - 1; /* invariant: x_lo <= x < x_hi */
        while (hi - lo > 1) {
            size_t mid = lo + (hi - lo) / 2;
            if (xy[2 * mid] <= x)
                lo = mid;
            else
                hi = mid;
        }
        i = lo;
        s->i = i;
    }
    const double x0 = xy[2 * i], y0 = xy[2 * i + 1];
    const double x1 = xy[2 * i + 2], y1 = xy[2 * i + 3];
    return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

/* ------------------------------------------------------------------ reading ---------- */

/* Points "x:y" separated by ',', ';', blanks or new lines. line[k] is the point's number. */
static hl_status parse_points(hl_comp *c, char *text, sig_csv_xy *t)
{
    size_t cap = 0;
    int k = 0;
    char *p = text;
    t->xy = NULL;
    t->line = NULL;
    t->n = 0;
    for (;;) {
        p += strspn(p, ",; \t\r\n");
        if (*p == '\0')
            break;
        char *e = p + strcspn(p, ",; \t\r\n");
        const char save = *e;
        *e = '\0';
        k++;
        char *colon = strchr(p, ':');
        double x = 0.0, y = 0.0;
        char *end = NULL;
        int ok = colon != NULL;
        if (ok) {
            *colon = '\0';
            errno = 0;
            x = strtod(p, &end);
            ok = end != p && *end == '\0' && isfinite(x);
            *colon = ':';
        }
        if (ok) {
            y = strtod(colon + 1, &end);
            ok = end != colon + 1 && *end == '\0' && isfinite(y);
        }
        if (!ok) {
            hl_status st = hl_comp_fail(c, HL_ERR_PARSE, "text",
                                        "text point %d '%s' is not of the form x:y with "
                                        "two finite numbers",
                                        k, p);
            sig_csv_xy_free(t);
            return st;
        }
        if (t->n == cap) {
            cap = cap ? 2 * cap : 16;
            double *nxy = hl_realloc(t->xy, 2 * cap * sizeof *nxy);
            if (nxy)
                t->xy = nxy;
            int *nl = nxy ? hl_realloc(t->line, cap * sizeof *nl) : NULL;
            if (nl)
                t->line = nl;
            if (!nxy || !nl) {
                sig_csv_xy_free(t);
                return hl_comp_fail(c, HL_ERR_NOMEM, "text", "out of memory");
            }
        }
        t->xy[2 * t->n] = x;
        t->xy[2 * t->n + 1] = y;
        t->line[t->n] = k;
        t->n++;
        *e = save;
        p = e;
    }
    if (t->n == 0)
        return hl_comp_fail(c, HL_ERR_PARSE, "text", "text has no points");
    return HL_OK;
}

typedef struct {
    double x, y;
    int line;
} point;

static int point_cmp(const void *a, const void *b)
{
    const point *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->line > q->line) - (p->line < q->line);
}

/* Sort the rows by x when they are not increasing; fail on a repeated x. */
static hl_status sort_rows(hl_comp *c, sig_csv_xy *t, const char *param, const char *label,
                           int points, int quote)
{
    int sorted = 1;
    for (size_t k = 1; k < t->n && sorted; k++)
        sorted = t->xy[2 * k] > t->xy[2 * (k - 1)];
    if (sorted)
        return HL_OK;
    point *pt = hl_malloc(t->n * sizeof *pt);
    if (!pt)
        return hl_comp_fail(c, HL_ERR_NOMEM, param, "out of memory");
    for (size_t k = 0; k < t->n; k++)
        pt[k] = (point){t->xy[2 * k], t->xy[2 * k + 1], t->line[k]};
    qsort(pt, t->n, sizeof *pt, point_cmp);
    hl_status st = HL_OK;
    for (size_t k = 0; k < t->n; k++) {
        t->xy[2 * k] = pt[k].x;
        t->xy[2 * k + 1] = pt[k].y;
        t->line[k] = pt[k].line;
        if (st == HL_OK && k > 0 && pt[k].x == pt[k - 1].x) {
            if (points)
                st = hl_comp_fail(c, HL_ERR_PARSE, param,
                                  "text points %d and %d have the same x %.15g; x must "
                                  "not repeat",
                                  pt[k - 1].line, pt[k].line, pt[k].x);
            else if (quote)
                st = hl_comp_fail(c, HL_ERR_PARSE, param,
                                  "%s:%d: x %.15g repeats the x of line %d; x must not "
                                  "repeat",
                                  label, pt[k].line, pt[k].x, pt[k - 1].line);
            else
                st = hl_comp_fail(c, HL_ERR_PARSE, param,
                                  "%s:%d: x repeats the x of line %d; x must not repeat",
                                  label, pt[k].line, pt[k - 1].line);
        }
    }
    free(pt);
    return st;
}

static hl_status lookup_init(hl_comp *c)
{
    lookup_state *s = c->state;
    s->xy = NULL;
    s->n = 0;
    s->i = 0;

    const char *text = hl_text(c, PAR_TEXT), *file = hl_text(c, PAR_FILENAME);
    const sig_csv_col xcol = {.param = "inid", .spec = NULL, .index = (long)c->par[PAR_INID]};
    const sig_csv_col ycol = {.param = "outid", .spec = NULL,
                              .index = (long)c->par[PAR_OUTID]};
    sig_csv_xy t = {0};
    hl_status st;
    const char *param, *label;
    char *path = NULL;
    int points = 0;
    if (text[0] != '\0') {
        if (file[0] != '\0')
            hl_comp_warn(c, "filename", "both text and filename are set; text is used");
        char *buf = hl_malloc(strlen(text) + 1);
        if (!buf)
            return hl_comp_fail(c, HL_ERR_NOMEM, "text", "out of memory");
        strcpy(buf, text);
        param = "text";
        label = "text";
        points = strchr(buf, ':') != NULL;
        if (points) {
            st = parse_points(c, buf, &t);
        } else {
            const sig_csv_opts o = {.file_param = "text", .label = "text",
                                    .skip_lines = (size_t)c->par[PAR_SKIP], .x_name = NULL,
                                    .quote = 1};
            st = sig_csv_parse(c, buf, &o, &xcol, &ycol, &t);
        }
        free(buf);
    } else {
        if (file[0] == '\0')
            return hl_comp_fail(c, HL_ERR_IO, "filename",
                                "no table given: set 'text' (\"x:y, x:y, ...\") or "
                                "'filename' (a CSV file)");
        st = hl_comp_data_file(c, "filename", file, &path);
        if (st != HL_OK)
            return st;
        hl_comp_input_file(c, path, "table");
        char *buf = sig_csv_read_file(path);
        if (!buf) {
            int e = errno;
            st = hl_comp_fail(c, e == ENOMEM ? HL_ERR_NOMEM : HL_ERR_IO, "filename",
                              "cannot read '%s': %s", path, strerror(e));
            free(path);
            return st;
        }
        param = "filename";
        label = path;
        const sig_csv_opts o = {.file_param = "filename", .label = path,
                                .skip_lines = (size_t)c->par[PAR_SKIP], .x_name = NULL};
        st = sig_csv_parse(c, buf, &o, &xcol, &ycol, &t);
        free(buf);
    }
    if (st == HL_OK)
        st = sort_rows(c, &t, param, label, points, text[0] != '\0');
    free(path);
    if (st != HL_OK) {
        sig_csv_xy_free(&t);
        return st;
    }
    free(t.line);
    s->xy = t.xy;
    s->n = t.n;
    hl_out(c, OUT, lookup_value(s, hl_in(c, IN)));
    return HL_OK;
}

static hl_status lookup_step(hl_comp *c, double t)
{
    (void)t;
    hl_out(c, OUT, lookup_value(c->state, hl_in(c, IN)));
    return HL_OK;
}

static void lookup_finish(hl_comp *c)
{
    lookup_state *s = c->state;
    free(s->xy);
    s->xy = NULL;
    s->n = 0;
    s->i = 0;
}

const hl_type hl_type_signal_lookup = {
    .name = "signal.lookup",
    .kind = HL_KIND_S,
    .summary = "1D lookup table y(in) from text or a CSV file, linear, ends held",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(lookup_state),
    .init = lookup_init,
    .step = lookup_step,
    .finish = lookup_finish,
    .equations = "out = y_i + (y_{i+1} - y_i)*(in - x_i)/(x_{i+1} - x_i) for x_i <= in < "
                 "x_{i+1}; out = y_1 for in <= x_1, y_n for in >= x_n; rows sorted by x  "
                 "[Hopsan Signal1DLookupTable, LookupTable1D]",
};
