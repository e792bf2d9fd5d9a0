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

static int check_xy(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)args;
    (void)o;
    const char *c1 = strchr(val, ',');
    if (!c1 || c1 == val || !c1[1] || strchr(c1 + 1, ',')) {
        hl_cli_usage_error(cmd, "--xy wants two variables, X,Y (got '%s')", val);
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
     F(xy), HL_NOFIELD, 0, 0, 0, NULL, "a value", check_xy, NULL},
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

/* A metric of summary.json against parameter x (a dot per run), or a line per value of
 * `by` with legends "by = value" as the plan wrote it. Only runs that passed, with a
 * number for x and the metric. */
static hl_status plot_sweep(const plot_args *a, const hl_draw_api *api, int w, int h,
                            hl_diag *d)
{
    const char *path = a->pos.v[0];
    char *text = NULL;
    size_t len = 0;
    hl_file_error fe;
    if (hl_file_read(path, (size_t)1 << 30, &text, &len, &fe) != HL_OK)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0), "cannot read the summary: %s",
                             fe.err ? strerror(fe.err) : "not a regular file, or too large");
    cJSON *doc = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(doc, "format");
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(doc, "runs");
    if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, "hoplite-batch-summary") != 0 ||
        !cJSON_IsArray(runs)) {
        cJSON_Delete(doc);
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                             "--metric plots a batch's summary.json; this is not one");
    }
    /* the metric's unit, and the x parameter (default: the first overridden) */
    const cJSON *names = cJSON_GetObjectItemCaseSensitive(doc, "metrics");
    const cJSON *units = cJSON_GetObjectItemCaseSensitive(doc, "metric_units");
    const char *yunit = NULL;
    int found = 0;
    for (int k = 0; k < cJSON_GetArraySize(names); k++) {
        const cJSON *m = cJSON_GetArrayItem(names, k), *u = cJSON_GetArrayItem(units, k);
        if (cJSON_IsString(m) && strcmp(m->valuestring, a->metric) == 0) {
            found = 1;
            yunit = cJSON_IsString(u) ? u->valuestring : NULL;
        }
    }
    const char *xname = a->sweep_x;
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *ov = cJSON_GetObjectItemCaseSensitive(r, "overrides");
        if (!xname && ov && ov->child)
            xname = ov->child->string;
    }
    hl_status s = HL_OK;
    if (!found)
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(path, 0),
                          "no metric '%s' in the summary", a->metric);
    else if (!xname)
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

static int plot(const hl_cli *cli, void *vargs)
{
    plot_args *a = vargs;
    if (a->metric || a->sweep_x || a->by) {
        if (!a->metric)
            return hl_cli_usage_error("plot", "--x and --by are for --metric plots of a "
                                              "batch's summary.json");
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
            hl_status s = plot_sweep(a, api, w, h, d);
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
    "parameter, a dot per run, or a line per value of --by (docs/batch.md).",
    sizeof(plot_args),
    plot_defaults,
    plot,
};
