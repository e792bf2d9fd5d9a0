/* hoplite plot — figures from results files (JSON or CSV) and measured data. The figure is
 * built by the drawing library (hoplite/plot.h, hl_plot_results: variables by name,
 * display units, measured overlays); this command reads the files and the options. The
 * figure is written atomically; on any error nothing is written. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <math.h>

#include <hoplite/alloc.h>
#include <hoplite/batch_store.h>
#include <hoplite/draw_api.h>
#include <hoplite/files.h>
#include <hoplite/results_read.h>

#include "cli.h"

typedef struct panel_arg {
    const char *lists[HL_PLOT_MAX_VARS]; /* the VAR[,VAR...] values given (argv's) */
    size_t nlists, nvars;
    const char *unit;
} panel_arg;

typedef struct plot_args {
    hl_cli_list pos; /* RESULTS... */
    const char *out, *measured, *title, *size, *xy, *xunit, *all_unit;
    const char *metric, *sweep_x, *by; /* a batch summary: --metric, --x, --by */
    const char *carpet;                /* ... or --carpet P1,P2 */
    panel_arg panels[HL_PLOT_MAX_PANELS];
    size_t npanels;
    int var_panel;    /* index of the --var panel, -1 if none */
    panel_arg *last;  /* the panel a following --unit belongs to */
} plot_args;

/* --var VAR[,VAR...] adds to the one --var panel, --panel VAR[,VAR...] starts a panel. */
static int take_panel(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    plot_args *a = args;
    int is_var = o->name[2] == 'v';
    if (!hl_cli_check_names(args, o, val, cmd))
        return 0;
    size_t p;
    if (is_var && a->var_panel >= 0) {
        p = (size_t)a->var_panel;
    } else {
        if (a->npanels == HL_PLOT_MAX_PANELS) {
            hl_cli_usage_error(cmd, "too many panels (at most %d)", HL_PLOT_MAX_PANELS);
            return 0;
        }
        p = a->npanels++;
        if (is_var)
            a->var_panel = (int)p;
    }
    panel_arg *pa = &a->panels[p];
    size_t n = 1;
    for (const char *c = val; (c = strchr(c, ',')) != NULL; c++)
        n++;
    pa->nvars += n;
    if (pa->nvars > HL_PLOT_MAX_VARS) {
        hl_cli_usage_error(cmd, "%s '%s': too many variables in one panel (at most %d)",
                           o->name, val, HL_PLOT_MAX_VARS);
        return 0;
    }
    pa->lists[pa->nlists++] = val;
    a->last = pa;
    return 1;
}

/* --unit: of the panel given just before it, else of every panel without its own. */
static int take_unit(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)o;
    (void)cmd;
    plot_args *a = args;
    if (a->last)
        a->last->unit = val;
    else
        a->all_unit = val;
    return 1;
}

/* --xy X,Y and --carpet P1,P2: two names. */
static int check_pair(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)args;
    const char *c1 = strchr(val, ',');
    if (!c1 || c1 == val || !c1[1] || strchr(c1 + 1, ',')) {
        hl_cli_usage_error(cmd, "%s wants two %s (got '%s')", o->name,
                           strcmp(o->name, "--xy") == 0 ? "variables, X,Y"
                                                         : "parameters, P1,P2",
                           val);
        return 0;
    }
    return 1;
}

#define F(x) offsetof(plot_args, x)
static const hl_cli_opt plot_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FILE", "output image, .png or .svg (required)", F(out),
     HL_NOFIELD, 0, 0, 0, NULL, "a value", NULL, NULL},
    {"--var", NULL, HL_OPT_CUSTOM, "VAR[,VAR...]",
     "variables of a single panel (repeatable, same panel)", HL_NOFIELD, HL_NOFIELD, 0, 0, 0,
     NULL, "a value", take_panel, NULL},
    {"--panel", NULL, HL_OPT_CUSTOM, "VAR[,VAR...]", "one panel per option, stacked top to bottom",
     HL_NOFIELD, HL_NOFIELD, 0, 0, 0, NULL, "a value", take_panel, NULL},
    {"--unit", NULL, HL_OPT_CUSTOM, "UNIT",
     "display unit of the panel given just before it (bar,\n"
     "L/min, mm, deg, ...); before any --panel/--var: of\n"
     "every panel without its own",
     HL_NOFIELD, HL_NOFIELD, 0, 0, 0, NULL, "a value", take_unit, NULL},
    {"--measured", NULL, HL_OPT_STRING, "FILE.csv",
     "measured data: a CSV with a time column ('time' or 't',\n"
     "else the first); columns named like a plotted variable\n"
     "are drawn dashed over it (units from a unit row or a\n"
     "'name [unit]' header, else SI)",
     F(measured), HL_NOFIELD, 0, 0, 0, NULL, "a value", NULL, NULL},
    {"--xy", NULL, HL_OPT_STRING, "X,Y", "plot Y against X (one panel); --unit sets Y's unit",
     F(xy), HL_NOFIELD, 0, 0, 0, NULL, "a value", check_pair, NULL},
    {"--xunit", NULL, HL_OPT_STRING, "UNIT", "display unit of X with --xy", F(xunit), HL_NOFIELD,
     0, 0, 0, NULL, "a value", NULL, NULL},
    {"--size", NULL, HL_OPT_STRING, "WxH",
     "image size in pixels (default 900 wide, 200 + 250 per\npanel high)", F(size), HL_NOFIELD,
     0, 0, 0, NULL, "a value", NULL, NULL},
    {"--title", NULL, HL_OPT_STRING, "TEXT", "a title above the panels", F(title), HL_NOFIELD, 0,
     0, 0, NULL, "a value", NULL, NULL},
    {"--metric", NULL, HL_OPT_STRING, "NAME",
     "RESULTS is a batch's summary.json: plot this metric\nagainst a swept parameter",
     F(metric), HL_NOFIELD, 0, 0, 0, NULL, "a value", NULL, NULL},
    {"--x", NULL, HL_OPT_STRING, "PARAM",
     "--metric: the parameter on the x axis (default: the\nfirst one the runs override)",
     F(sweep_x), HL_NOFIELD, 0, 0, 0, NULL, "a value", NULL, NULL},
    {"--by", NULL, HL_OPT_STRING, "PARAM",
     "--metric: a line per value of PARAM (else a dot per run)", F(by), HL_NOFIELD, 0, 0, 0,
     NULL, "a value", NULL, NULL},
    {"--carpet", NULL, HL_OPT_STRING, "P1,P2",
     "--metric: a carpet plot of a grid over two parameters:\n"
     "lines of constant P1 and of constant P2",
     F(carpet), HL_NOFIELD, 0, 0, 0, NULL, "a value", check_pair, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F

static void plot_defaults(void *args)
{
    ((plot_args *)args)->var_panel = -1;
}

/* Usage checks between options, with the drawing library's name rules. 0 after one. */
static int check_args(const plot_args *a, const hl_draw_api *api, int *w, int *h)
{
    static const char *const cmd = "plot";
    if (!a->out)
        return !hl_cli_usage_error(cmd, "missing -o FIGURE.png or FIGURE.svg");
    if (!api->format_of(a->out))
        return !hl_cli_usage_error(cmd, "-o '%s': the output must end in .png or .svg",
                                   a->out);
    if (a->size && !api->parse_size(a->size, w, h))
        return !hl_cli_usage_error(cmd, "--size wants WIDTHxHEIGHT in pixels, each 100..8192 "
                                        "(got '%s')",
                                   a->size);
    if (a->xy && a->npanels)
        return !hl_cli_usage_error(cmd, "--xy plots one panel: give it without --var/--panel");
    if (a->xunit && !a->xy)
        return !hl_cli_usage_error(cmd, "--xunit is for --xy plots");
    return 1;
}

/* --------------------------------------------------- a batch's metric, swept ---- */

typedef struct sweep_pt {
    double x, y;
    size_t group; /* index of its --by value */
} sweep_pt;

static int by_group_x(const void *pa, const void *pb)
{
    const sweep_pt *a = pa, *b = pb;
    if (a->group != b->group)
        return a->group < b->group ? -1 : 1;
    return (a->x > b->x) - (a->x < b->x);
}

/* Read a batch's summary.json (*doc, its "runs" in *runs) and find the metric's unit
 * (*yunit, NULL for none). */
static hl_status read_summary(const char *path, const char *metric, cJSON **doc,
                              const cJSON **runs, const char **yunit, hl_diag *d)
{
    char *text = NULL;
    size_t len = 0;
    hl_file_error fe;
    *doc = NULL;
    if (hl_file_read(path, (size_t)1 << 30, &text, &len, &fe) != HL_OK)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0), "cannot read the summary: %s",
                             fe.err ? strerror(fe.err) : "not a regular file, or too large");
    *doc = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(*doc, "format");
    *runs = cJSON_GetObjectItemCaseSensitive(*doc, "runs");
    if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, "hoplite-batch-summary") != 0 ||
        !cJSON_IsArray(*runs))
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                             "--metric plots a batch's summary.json; this is not one");
    const cJSON *names = cJSON_GetObjectItemCaseSensitive(*doc, "metrics");
    const cJSON *units = cJSON_GetObjectItemCaseSensitive(*doc, "metric_units");
    for (int k = 0; k < cJSON_GetArraySize(names); k++) {
        const cJSON *m = cJSON_GetArrayItem(names, k), *u = cJSON_GetArrayItem(units, k);
        if (cJSON_IsString(m) && strcmp(m->valuestring, metric) == 0) {
            *yunit = cJSON_IsString(u) ? u->valuestring : NULL;
            return HL_OK;
        }
    }
    return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(path, 0),
                         "no metric '%s' in the summary", metric);
}

/* A metric of summary.json against parameter x (a dot per run), or a line per value of
 * `by` with legends "by = value" as the plan wrote it. Only runs that passed, with a
 * number for x and the metric. */
static hl_status plot_sweep(const plot_args *a, const hl_draw_api *api, int w, int h,
                            hl_diag *d)
{
    const char *path = a->pos.v[0];
    cJSON *doc;
    const cJSON *runs = NULL;
    const char *yunit = NULL;
    hl_status s = read_summary(path, a->metric, &doc, &runs, &yunit, d);
    if (s != HL_OK) {
        cJSON_Delete(doc);
        return s;
    }
    const char *xname = a->sweep_x;
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *ov = cJSON_GetObjectItemCaseSensitive(r, "overrides");
        if (!xname && ov && ov->child)
            xname = ov->child->string;
    }
    if (!xname)
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(path, 0),
                          "the runs override no parameter to plot against");
    size_t n = (size_t)cJSON_GetArraySize(runs), np = 0, ngroups = 0;
    sweep_pt *pt = calloc(n + 1, sizeof *pt);
    const char **groups = calloc(n + 1, sizeof *groups);
    const char *xunit = NULL;
    int mixed = 0;
    if (s == HL_OK && (!pt || !groups))
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    cJSON_ArrayForEach(r, runs)
    {
        if (s != HL_OK)
            break;
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(r, "status");
        const cJSON *ov = cJSON_GetObjectItemCaseSensitive(r, "overrides");
        const cJSON *xv = cJSON_GetObjectItemCaseSensitive(ov, xname);
        const cJSON *yv =
            cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(r, "metrics"),
                                             a->metric);
        const cJSON *bv = a->by ? cJSON_GetObjectItemCaseSensitive(ov, a->by) : NULL;
        double x;
        const char *unit;
        if (!cJSON_IsString(st) || strcmp(st->valuestring, "ok") != 0 || !cJSON_IsString(xv) ||
            !cJSON_IsNumber(yv) || (a->by && !cJSON_IsString(bv)) ||
            !hl_batch_value_number(xv->valuestring, &x, &unit))
            continue;
        if (!xunit)
            xunit = unit;
        else if (strcmp(xunit, unit) != 0)
            mixed = 1;
        size_t g = 0;
        /* the --by values, in the order first met (a few: a linear look-up) */
        while (a->by && g < ngroups && strcmp(groups[g], bv->valuestring) != 0)
            g++;
        if (a->by && g == ngroups)
            groups[ngroups++] = bv->valuestring;
        pt[np++] = (sweep_pt){x, yv->valuedouble, g};
    }
    if (s == HL_OK && mixed)
        s = hl_diag_error(d, HL_ERR_UNIT, hl_where_file(path, 0),
                          "the runs give '%s' in different units: plot needs one", xname);
    if (s == HL_OK && np == 0)
        s = hl_diag_error(d, HL_ERR_RANGE, hl_where_file(path, 0),
                          "no run that passed has a number for '%s' and the metric '%s'%s%s",
                          xname, a->metric, a->by ? " and a value of " : "", a->by ? a->by : "");
    if (!a->by)
        ngroups = 1;
    size_t nser = ngroups;
    hl_plot_series *ser = s == HL_OK ? calloc(nser, sizeof *ser) : NULL;
    double *xs = s == HL_OK ? malloc(np * sizeof *xs) : NULL;
    double *ys = s == HL_OK ? malloc(np * sizeof *ys) : NULL;
    char **labels = s == HL_OK ? calloc(nser, sizeof *labels) : NULL;
    if (s == HL_OK && (!ser || !xs || !ys || !labels))
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (s == HL_OK) {
        qsort(pt, np, sizeof *pt, by_group_x);
        for (size_t k = 0, g = 0; g < nser; g++) {
            size_t k0 = k;
            while (k < np && pt[k].group == g) {
                xs[k] = pt[k].x;
                ys[k] = pt[k].y;
                k++;
            }
            if (a->by) {
                size_t ln = strlen(a->by) + strlen(groups[g]) + 4;
                labels[g] = malloc(ln);
                if (labels[g])
                    snprintf(labels[g], ln, "%s = %s", a->by, groups[g]);
            }
            ser[g] = (hl_plot_series){labels[g], xs + k0, ys + k0, k - k0, (int)g,
                                      a->by ? HL_PLOT_LINE : HL_PLOT_POINTS};
        }
        hl_plot_panel panel = {a->metric, yunit, ser, nser};
        hl_plot_spec spec = {w ? w : 900, h ? h : 600, a->title, xname, xunit, &panel, 1};
        s = api->plot_write(&spec, a->out, d);
    }
    for (size_t g = 0; labels && g < nser; g++)
        free(labels[g]);
    free(labels);
    free(ser);
    free(xs);
    free(ys);
    free(pt);
    free(groups);
    cJSON_Delete(doc);
    return s;
}

/* ------------------------------------------------------ a grid's carpet plot ---- */

typedef struct carpet_pt {
    double v[2];          /* the two parameters' values (numbers as written) */
    const char *text[2];  /* ... as the plan wrote them ("0.5 L") */
    const char *run;      /* the run's name */
    double y;             /* the metric */
    size_t at[2];         /* index of each value among that parameter's distinct values */
} carpet_pt;

static int carpet_axis; /* the parameter the qsort below orders by (0 or 1) */

static int by_value(const void *pa, const void *pb)
{
    const carpet_pt *a = *(const carpet_pt *const *)pa, *b = *(const carpet_pt *const *)pb;
    int k = carpet_axis;
    return (a->v[k] > b->v[k]) - (a->v[k] < b->v[k]);
}

static int by_node(const void *pa, const void *pb)
{
    const carpet_pt *a = pa, *b = pb;
    if (a->at[0] != b->at[0])
        return a->at[0] < b->at[0] ? -1 : 1;
    return (a->at[1] > b->at[1]) - (a->at[1] < b->at[1]);
}

/* Number the distinct values of parameter k over the points (at[k], 0 = smallest) and keep,
 * per distinct value, its number (val) and its text (text); returns how many there are. */
static size_t carpet_levels(carpet_pt *pt, size_t np, int k, carpet_pt **tmp, double *val,
                            const char **text)
{
    for (size_t q = 0; q < np; q++)
        tmp[q] = &pt[q];
    carpet_axis = k;
    qsort(tmp, np, sizeof *tmp, by_value);
    size_t n = 0;
    for (size_t q = 0; q < np; q++) {
        if (q == 0 || tmp[q]->v[k] != tmp[q - 1]->v[k]) {
            val[n] = tmp[q]->v[k];
            text[n] = tmp[q]->text[k];
            n++;
        }
        tmp[q]->at[k] = n - 1;
    }
    return n;
}

/* A carpet plot of the metric over the grid of two parameters P1 (n1 values) and P2 (n2):
 * a solid line per value of P1 through its n2 runs, a dashed line per value of P2 through
 * its n1 runs, so that the lines cross at the runs and draw the metric's surface as a
 * sheared net. The x axis is the carpet's offset, not a quantity: a run (P1 = a, P2 = b)
 * sits at x = u(a) + u(b), u scaling each parameter linearly from 0 (its smallest value)
 * to 1 (its largest), so a line of constant P2 is the metric against P1 shifted right by
 * u(b). Only runs that passed and override both with numbers; one run per pair; a node
 * without a run (a failed run) breaks the lines through it. */
static hl_status plot_carpet(const plot_args *a, const hl_draw_api *api, int w, int h,
                             hl_diag *d)
{
    const char *path = a->pos.v[0];
    const char *comma = strchr(a->carpet, ',');
    size_t l1 = (size_t)(comma - a->carpet);
    char *pname[2] = {malloc(l1 + 1), hl_strdup(comma + 1)};
    cJSON *doc = NULL;
    const cJSON *runs = NULL;
    const char *yunit = NULL;
    hl_status s = pname[0] && pname[1] ? HL_OK
                                       : hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                                                       "out of memory");
    if (s == HL_OK) {
        memcpy(pname[0], a->carpet, l1);
        pname[0][l1] = '\0';
        s = read_summary(path, a->metric, &doc, &runs, &yunit, d);
    }
    size_t n = runs ? (size_t)cJSON_GetArraySize(runs) : 0, np = 0;
    carpet_pt *pt = calloc(n + 1, sizeof *pt);
    carpet_pt **tmp = calloc(n + 1, sizeof *tmp);
    double *val[2] = {calloc(n + 1, sizeof(double)), calloc(n + 1, sizeof(double))};
    const char **text[2] = {calloc(n + 1, sizeof(char *)), calloc(n + 1, sizeof(char *))};
    const char *unit[2] = {NULL, NULL};
    if (s == HL_OK && (!pt || !tmp || !val[0] || !val[1] || !text[0] || !text[1]))
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        if (s != HL_OK)
            break;
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(r, "status");
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(r, "name");
        const cJSON *ov = cJSON_GetObjectItemCaseSensitive(r, "overrides");
        const cJSON *yv =
            cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(r, "metrics"),
                                             a->metric);
        if (!cJSON_IsString(st) || strcmp(st->valuestring, "ok") != 0 || !cJSON_IsNumber(yv) ||
            !isfinite(yv->valuedouble))
            continue;
        carpet_pt q = {{0, 0}, {NULL, NULL}, cJSON_IsString(nm) ? nm->valuestring : "?",
                       yv->valuedouble, {0, 0}};
        int ok = 1;
        for (int k = 0; k < 2 && ok && s == HL_OK; k++) {
            const cJSON *pv = cJSON_GetObjectItemCaseSensitive(ov, pname[k]);
            const char *u;
            ok = cJSON_IsString(pv) && hl_batch_value_number(pv->valuestring, &q.v[k], &u);
            if (!ok)
                break;
            q.text[k] = pv->valuestring;
            if (!unit[k])
                unit[k] = u;
            else if (strcmp(unit[k], u) != 0)
                s = hl_diag_error(d, HL_ERR_UNIT, hl_where_file(path, 0),
                                  "the runs give '%s' in different units: a carpet needs one",
                                  pname[k]);
        }
        if (ok && s == HL_OK)
            pt[np++] = q;
    }
    size_t nv[2] = {0, 0};
    if (s == HL_OK && np > 0) {
        nv[0] = carpet_levels(pt, np, 0, tmp, val[0], text[0]);
        nv[1] = carpet_levels(pt, np, 1, tmp, val[1], text[1]);
        qsort(pt, np, sizeof *pt, by_node);
        for (size_t q = 1; q < np && s == HL_OK; q++)
            if (pt[q].at[0] == pt[q - 1].at[0] && pt[q].at[1] == pt[q - 1].at[1])
                s = hl_diag_error(d, HL_ERR_RANGE, hl_where_file(path, 0),
                                  "runs '%s' and '%s' both have %s = %s and %s = %s: a carpet "
                                  "takes one run per pair of values",
                                  pt[q - 1].run, pt[q].run, pname[0], pt[q].text[0], pname[1],
                                  pt[q].text[1]);
    }
    /* a grid, less some failed runs: at least two values each, half the nodes there */
    if (s == HL_OK && (nv[0] < 2 || nv[1] < 2 || 2 * np < nv[0] * nv[1]))
        s = hl_diag_error(d, HL_ERR_RANGE, hl_where_file(path, 0),
                          "no grid of '%s' and '%s' to draw a carpet of: %zu runs that passed "
                          "give both and the metric '%s', with %zu values of '%s' and %zu of "
                          "'%s' (a carpet needs two values each or more, and a run for at "
                          "least half of the pairs)",
                          pname[0], pname[1], np, a->metric, nv[0], pname[0], nv[1], pname[1]);
    size_t n1 = nv[0], n2 = nv[1], nodes = n1 * n2;
    double *gx = s == HL_OK ? malloc(2 * nodes * sizeof *gx) : NULL; /* by P1 lines */
    double *gy = s == HL_OK ? malloc(2 * nodes * sizeof *gy) : NULL;
    hl_plot_series *ser = s == HL_OK ? calloc(n1 + n2, sizeof *ser) : NULL;
    char **labels = s == HL_OK ? calloc(n1 + n2, sizeof *labels) : NULL;
    if (s == HL_OK && (!gx || !gy || !ser || !labels))
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (s == HL_OK) {
        /* node (i, j) of P1's lines at i * n2 + j, of P2's lines at nodes + j * n1 + i */
        for (size_t k = 0; k < 2 * nodes; k++)
            gx[k] = gy[k] = NAN;
        double span0 = val[0][n1 - 1] - val[0][0], span1 = val[1][n2 - 1] - val[1][0];
        for (size_t q = 0; q < np; q++) {
            size_t i = pt[q].at[0], j = pt[q].at[1];
            double x = (val[0][i] - val[0][0]) / span0 + (val[1][j] - val[1][0]) / span1;
            gx[i * n2 + j] = gx[nodes + j * n1 + i] = x;
            gy[i * n2 + j] = gy[nodes + j * n1 + i] = pt[q].y;
        }
        for (size_t k = 0; k < n1 + n2; k++) {
            int second = k >= n1;
            size_t v = second ? k - n1 : k;
            const char *pn = pname[second], *vt = text[second][v];
            size_t ln = strlen(pn) + strlen(vt) + 4;
            labels[k] = malloc(ln);
            if (labels[k])
                snprintf(labels[k], ln, "%s = %s", pn, vt);
            ser[k] = (hl_plot_series){labels[k],
                                      second ? gx + nodes + v * n1 : gx + v * n2,
                                      second ? gy + nodes + v * n1 : gy + v * n2,
                                      second ? n1 : n2, (int)k,
                                      second ? HL_PLOT_DASHED : HL_PLOT_LINE};
        }
        char xlabel[512];
        snprintf(xlabel, sizeof xlabel,
                 "carpet offset: %s (0 at %s, 1 at %s) + %s (0 at %s, 1 at %s)", pname[0],
                 text[0][0], text[0][n1 - 1], pname[1], text[1][0], text[1][n2 - 1]);
        hl_plot_panel panel = {a->metric, yunit, ser, n1 + n2};
        hl_plot_spec spec = {w ? w : 900, h ? h : 600, a->title, xlabel, NULL, &panel, 1};
        s = api->plot_write(&spec, a->out, d);
    }
    for (size_t k = 0; labels && k < n1 + n2; k++)
        free(labels[k]);
    free(labels);
    free(ser);
    free(gx);
    free(gy);
    for (int k = 0; k < 2; k++) {
        free(val[k]);
        free(text[k]);
        free(pname[k]);
    }
    free(tmp);
    free(pt);
    cJSON_Delete(doc);
    return s;
}

static int plot(const hl_cli *cli, void *vargs)
{
    plot_args *a = vargs;
    if (a->metric || a->sweep_x || a->by || a->carpet) {
        if (!a->metric)
            return hl_cli_usage_error("plot", "--x, --by and --carpet are for --metric plots "
                                              "of a batch's summary.json");
        if (a->carpet && (a->sweep_x || a->by))
            return hl_cli_usage_error("plot", "--carpet P1,P2 names both parameters: give it "
                                              "without --x and --by");
        if (a->pos.n != 1 || a->npanels || a->xy || a->measured)
            return hl_cli_usage_error("plot", "--metric plots one summary.json: give it "
                                              "alone, without --var, --panel, --xy, --measured");
        hl_diag *d = hl_diag_create();
        const hl_draw_api *api = d ? hl_cli_draw(cli, d) : NULL;
        int w = 0, h = 0, code;
        if (!api) {
            hl_cli_print_diag(d, stderr);
            code = HL_EXIT_FAILED;
        } else if (!check_args(a, api, &w, &h)) {
            code = HL_EXIT_USAGE;
        } else {
            hl_status s = a->carpet ? plot_carpet(a, api, w, h, d) : plot_sweep(a, api, w, h, d);
            hl_cli_print_diag(d, stderr);
            code = hl_cli_exit_code(s);
        }
        hl_diag_destroy(d);
        return code;
    }
    int code;
    hl_diag *d = hl_diag_create();
    const hl_draw_api *api = d ? hl_cli_draw(cli, d) : NULL;
    hl_plot_request r;
    memset(&r, 0, sizeof r);
    hl_plot_request_panel panels[HL_PLOT_MAX_PANELS];
    char **names[HL_PLOT_MAX_PANELS];
    size_t nnames[HL_PLOT_MAX_PANELS];
    memset(names, 0, sizeof names);
    memset(nnames, 0, sizeof nnames);
    hl_dataset **files = calloc(a->pos.n, sizeof *files);
    hl_dataset *measured = NULL;
    hl_registry *reg = NULL;
    if (!api || !files) {
        hl_cli_print_diag(d, stderr);
        code = HL_EXIT_FAILED;
    } else if (!check_args(a, api, &r.width, &r.height)) {
        code = HL_EXIT_USAGE;
    } else {
        /* a registry only for its unit system (display units) */
        reg = hl_registry_create(d);
        hl_status s = reg ? HL_OK : HL_ERR_INTERNAL;
        for (size_t i = 0; s == HL_OK && i < a->pos.n; i++)
            s = hl_dataset_read(a->pos.v[i], &files[i], d);
        if (s == HL_OK && a->measured)
            s = hl_dataset_read(a->measured, &measured, d);
        for (size_t p = 0; p < a->npanels; p++) {
            hl_cli_list l = {a->panels[p].lists, a->panels[p].nlists};
            names[p] = hl_cli_split_names(&l, &nnames[p]);
            if (!names[p] && s == HL_OK)
                s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
            panels[p].vars = (const char *const *)names[p];
            panels[p].nvars = nnames[p];
            panels[p].unit = a->panels[p].unit;
        }
        r.files = (const hl_dataset *const *)files;
        r.nfiles = a->pos.n;
        r.measured = measured;
        r.panels = panels;
        r.npanels = a->npanels;
        r.unit = a->all_unit;
        r.xy = a->xy;
        r.xunit = a->xunit;
        r.title = a->title;
        if (s == HL_OK)
            s = api->plot_results(&r, reg, a->out, d);
        hl_cli_print_diag(d, stderr);
        code = hl_cli_exit_code(s);
    }
    for (size_t i = 0; files && i < a->pos.n; i++)
        hl_dataset_free(files[i]);
    free(files);
    hl_dataset_free(measured);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    for (size_t p = 0; p < HL_PLOT_MAX_PANELS; p++)
        hl_cli_names_free(names[p], nnames[p]);
    return code;
}

const hl_cli_cmd hl_cmd_plot = {
    "plot",
    "RESULTS... -o FIGURE.png|FIGURE.svg [options]",
    "plot results (and measured data) as PNG or SVG",
    "Plot variables of one or more results files (JSON or CSV, as written by\n"
    "'hoplite run') against time, in panels stacked over one time axis, or one\n"
    "variable against another (--xy). The format follows the output file name.",
    plot_opts,
    1,
    SIZE_MAX,
    offsetof(plot_args, pos),
    "missing RESULTS (a results file, JSON or CSV)",
    "Without --var, --panel or --xy every variable is plotted, one panel per unit.\n"
    "With --metric, RESULTS is a batch's summary.json: the metric against a swept\n"
    "parameter, a dot per run, or a line per value of --by; or --carpet P1,P2: a\n"
    "carpet plot of a grid, lines of constant P1 and of constant P2 (docs/batch.md).",
    sizeof(plot_args),
    plot_defaults,
    plot,
};
