/* hoplite plot — figures from results files (JSON or CSV) and measured data (plot.h).
 *
 * Every variable named must be in every results file (an unknown name is an error with a
 * suggestion); a measured CSV column of the same name is overlaid, dashed, in the same
 * colour. Values are converted from the file's unit to the panel's display unit (--unit)
 * with the registry's unit system (UDUNITS-2, hl_registry_convert). Conversions are affine
 * (a*x + b, e.g. K -> degC), so each is evaluated once at 0 and 1 and applied to the
 * arrays. The figure is written atomically; on any error nothing is written.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/draw_api.h>
#include <hoplite/results_read.h>

#include "cli.h"

#define MAX_PANELS 16
#define MAX_VARS 64 /* per panel */

typedef struct panel_req {
    char *vars[MAX_VARS];
    size_t nvars;
    const char *unit; /* display unit, NULL: the file's */
} panel_req;

typedef struct plot_job {
    panel_req panels[MAX_PANELS];
    size_t npanels;
    int var_panel; /* index of the --var panel, -1 if none */
    const char *all_unit;
    const char *xy;
    const char *xunit;
    hl_dataset **files;
    size_t nfiles;
    hl_dataset *measured;
    /* Everything allocated for the figure, freed together. */
    void **owned;
    size_t nowned, capowned;
    int nomem;
} plot_job;

static void *own(plot_job *j, void *p)
{
    if (!p) {
        j->nomem = 1;
        return NULL;
    }
    if (j->nowned == j->capowned) {
        size_t n = j->capowned ? 2 * j->capowned : 64;
        void **no = realloc(j->owned, n * sizeof *no);
        if (!no) {
            free(p);
            j->nomem = 1;
            return NULL;
        }
        j->owned = no;
        j->capowned = n;
    }
    j->owned[j->nowned++] = p;
    return p;
}

/* Split "a,b,c" into the panel's variable list. Returns 0 on a usage problem. */
static int add_vars(plot_job *j, panel_req *p, const char *list, const char **why)
{
    const char *s = list;
    for (;;) {
        const char *comma = strchr(s, ',');
        size_t n = comma ? (size_t)(comma - s) : strlen(s);
        if (n == 0) {
            *why = "empty variable name in a list";
            return 0;
        }
        if (p->nvars == MAX_VARS) {
            *why = "too many variables in one panel (at most 64)";
            return 0;
        }
        char *v = own(j, malloc(n + 1));
        if (!v) {
            *why = "out of memory";
            return 0;
        }
        memcpy(v, s, n);
        v[n] = '\0';
        p->vars[p->nvars++] = v;
        if (!comma)
            return 1;
        s = comma + 1;
    }
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* y = a*x + b from unit `from` to `to` (identity when to is NULL or equal). */
static hl_status unit_map(const hl_registry *reg, const char *from, const char *to,
                          const char *what, double *a, double *b, hl_diag *d)
{
    *a = 1.0;
    *b = 0.0;
    if (!to || strcmp(from, to) == 0)
        return HL_OK;
    double y0, y1;
    if (hl_registry_convert(reg, 0.0, from, to, &y0) != HL_OK ||
        hl_registry_convert(reg, 1.0, from, to, &y1) != HL_OK)
        return hl_diag_error(d, HL_ERR_UNIT, hl_where_none(),
                             "cannot show %s in '%s': its unit is '%s'%s", what, to,
                             *from ? from : "(none)",
                             hl_registry_units_compatible(reg, from, to) == 0
                                 ? " (another dimension)"
                                 : "");
    *a = y1 - y0;
    *b = y0;
    return HL_OK;
}

/* A converted copy of n values, owned by the job. */
static double *converted(plot_job *j, const double *v, size_t n, double a, double b)
{
    double *out = own(j, malloc((n ? n : 1) * sizeof *out));
    if (!out)
        return NULL;
    for (size_t i = 0; i < n; i++)
        out[i] = a * v[i] + b;
    return out;
}

static hl_status find_var(const hl_dataset *ds, const char *name, long *idx, hl_diag *d)
{
    *idx = hl_dataset_find(ds, name);
    if (*idx >= 0)
        return HL_OK;
    const char *sug = hl_dataset_suggest(ds, name);
    if (sug)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(ds->source, 0),
                             "no variable '%s' in the results (did you mean '%s'?)", name,
                             sug);
    return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(ds->source, 0),
                         "no variable '%s' in the results; 'hoplite run --log %s' logs it",
                         name, name);
}

/* The unit of a measured column: as written, else the simulated variable's. */
static const char *measured_unit(const hl_dataset *m, long col, const char *sim_unit)
{
    return *m->units[col] ? m->units[col] : sim_unit;
}

static const char *legend_label(plot_job *j, const char *var, const hl_dataset *ds)
{
    if (j->nfiles < 2)
        return var;
    size_t n = strlen(var) + strlen(base_name(ds->source)) + 4;
    char *s = own(j, malloc(n));
    if (s)
        snprintf(s, n, "%s (%s)", var, base_name(ds->source));
    return s;
}

/* Build one time-series panel. */
static hl_status build_panel(plot_job *j, const hl_registry *reg, const panel_req *pr,
                             hl_plot_panel *out, hl_diag *d)
{
    size_t cap = pr->nvars * (j->nfiles + 1);
    hl_plot_series *ser = own(j, calloc(cap ? cap : 1, sizeof *ser));
    if (!ser)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    size_t ns = 0;
    const char *unit = pr->unit ? pr->unit : j->all_unit;
    const char *shown_unit = NULL;
    int color = 0;
    for (size_t v = 0; v < pr->nvars; v++) {
        const char *sim_unit = NULL;
        for (size_t f = 0; f < j->nfiles; f++) {
            const hl_dataset *ds = j->files[f];
            long idx;
            hl_status s = find_var(ds, pr->vars[v], &idx, d);
            if (s != HL_OK)
                return s;
            double a, b;
            char what[300];
            snprintf(what, sizeof what, "'%s'", pr->vars[v]);
            s = unit_map(reg, ds->units[idx], unit, what, &a, &b, d);
            if (s != HL_OK)
                return s;
            sim_unit = ds->units[idx];
            if (!shown_unit)
                shown_unit = unit ? unit : ds->units[idx];
            hl_plot_series *se = &ser[ns++];
            se->label = legend_label(j, pr->vars[v], ds);
            se->x = ds->time;
            se->y = converted(j, ds->values[idx], ds->n, a, b);
            se->n = ds->n;
            se->color = color++;
        }
        long mc = j->measured ? hl_dataset_find(j->measured, pr->vars[v]) : -1;
        if (mc >= 0) {
            const hl_dataset *m = j->measured;
            double a, b;
            char what[300];
            snprintf(what, sizeof what, "measured '%s'", pr->vars[v]);
            hl_status s = unit_map(reg, measured_unit(m, mc, sim_unit),
                                   unit ? unit : sim_unit, what, &a, &b, d);
            if (s != HL_OK)
                return s;
            size_t n = strlen(pr->vars[v]) + 16;
            char *lab = own(j, malloc(n));
            if (lab)
                snprintf(lab, n, "%s (measured)", pr->vars[v]);
            hl_plot_series *se = &ser[ns++];
            se->label = lab;
            se->x = m->time;
            se->y = converted(j, m->values[mc], m->n, a, b);
            se->n = m->n;
            /* The simulated trace's colour (of the first file), dashed. */
            se->color = color - (int)j->nfiles;
            se->dashed = 1;
        }
    }
    if (j->nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    out->series = ser;
    out->nseries = ns;
    out->yunit = shown_unit;
    if (pr->nvars == 1) {
        out->ylabel = pr->vars[0];
    } else {
        size_t n = 0;
        for (size_t v = 0; v < pr->nvars; v++)
            n += strlen(pr->vars[v]) + 2;
        char *lab = own(j, malloc(n + 1));
        if (!lab)
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        lab[0] = '\0';
        for (size_t v = 0; v < pr->nvars; v++) {
            if (v)
                strcat(lab, ", ");
            strcat(lab, pr->vars[v]);
        }
        out->ylabel = lab;
    }
    return HL_OK;
}

/* --xy X,Y: one panel of Y against X per file (and measured, when it has both). */
static hl_status build_xy(plot_job *j, const hl_registry *reg, hl_plot_spec *spec,
                          hl_plot_panel *out, hl_diag *d)
{
    const char *comma = strchr(j->xy, ',');
    char *xn = own(j, malloc(strlen(j->xy) + 1));
    if (!xn)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    strcpy(xn, j->xy);
    xn[comma - j->xy] = '\0';
    const char *yn = xn + (comma - j->xy) + 1;
    hl_plot_series *ser = own(j, calloc(j->nfiles + 1, sizeof *ser));
    if (!ser)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    size_t ns = 0;
    const char *ux = NULL, *uy = NULL, *sux = "", *suy = "";
    for (size_t f = 0; f < j->nfiles; f++) {
        const hl_dataset *ds = j->files[f];
        long ix, iy;
        hl_status s = find_var(ds, xn, &ix, d);
        if (s == HL_OK)
            s = find_var(ds, yn, &iy, d);
        double ax, bx, ay, by;
        if (s == HL_OK)
            s = unit_map(reg, ds->units[ix], j->xunit, "the X variable", &ax, &bx, d);
        if (s == HL_OK)
            s = unit_map(reg, ds->units[iy], j->all_unit, "the Y variable", &ay, &by, d);
        if (s != HL_OK)
            return s;
        sux = ds->units[ix];
        suy = ds->units[iy];
        if (!ux) {
            ux = j->xunit ? j->xunit : ds->units[ix];
            uy = j->all_unit ? j->all_unit : ds->units[iy];
        }
        hl_plot_series *se = &ser[ns++];
        se->label = j->nfiles > 1 ? base_name(ds->source) : NULL;
        se->x = converted(j, ds->values[ix], ds->n, ax, bx);
        se->y = converted(j, ds->values[iy], ds->n, ay, by);
        se->n = ds->n;
        se->color = (int)f;
    }
    if (j->measured) {
        const hl_dataset *m = j->measured;
        long mx = hl_dataset_find(m, xn), my = hl_dataset_find(m, yn);
        if (mx >= 0 && my >= 0) {
            double ax, bx, ay, by;
            hl_status s = unit_map(reg, measured_unit(m, mx, sux), ux, "measured X", &ax,
                                   &bx, d);
            if (s == HL_OK)
                s = unit_map(reg, measured_unit(m, my, suy), uy, "measured Y", &ay, &by, d);
            if (s != HL_OK)
                return s;
            hl_plot_series *se = &ser[ns++];
            se->label = "measured";
            se->x = converted(j, m->values[mx], m->n, ax, bx);
            se->y = converted(j, m->values[my], m->n, ay, by);
            se->n = m->n;
            se->color = 0;
            se->dashed = 1;
            if (j->nfiles == 1)
                ser[0].label = "simulated";
        }
    }
    if (j->nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    out->ylabel = yn;
    out->yunit = uy;
    out->series = ser;
    out->nseries = ns;
    spec->xlabel = xn;
    spec->xunit = ux;
    return HL_OK;
}

/* Without --var/--panel/--xy: every variable of the first file, one panel per unit. */
static int default_panels(plot_job *j)
{
    const hl_dataset *ds = j->files[0];
    const char *units[MAX_PANELS];
    for (size_t i = 0; i < ds->nvars; i++) {
        size_t p = 0;
        while (p < j->npanels && strcmp(units[p], ds->units[i]) != 0)
            p++;
        if (p == j->npanels) {
            if (j->npanels == MAX_PANELS)
                continue; /* more units than panels: the rest is left out */
            units[j->npanels++] = ds->units[i];
        }
        if (j->panels[p].nvars < MAX_VARS)
            j->panels[p].vars[j->panels[p].nvars++] = ds->names[i];
    }
    return j->npanels > 0;
}

static void job_free(plot_job *j)
{
    for (size_t i = 0; i < j->nfiles; i++)
        hl_dataset_free(j->files[i]);
    free(j->files);
    hl_dataset_free(j->measured);
    for (size_t i = 0; i < j->nowned; i++)
        free(j->owned[i]);
    free(j->owned);
}

typedef struct plot_args {
    hl_cli_list pos; /* RESULTS... */
    const char *out, *measured, *title, *size;
    plot_job j;
    panel_req *last; /* the panel a following --unit belongs to */
} plot_args;

/* --var VAR[,VAR...] adds to the one --var panel, --panel VAR[,VAR...] starts a panel. */
static int take_panel(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    plot_args *pa = args;
    plot_job *j = &pa->j;
    int is_var = o->name[2] == 'v';
    size_t p;
    const char *why = NULL;
    if (is_var && j->var_panel >= 0) {
        p = (size_t)j->var_panel;
    } else {
        if (j->npanels == MAX_PANELS) {
            hl_cli_usage_error(cmd, "too many panels (at most %d)", MAX_PANELS);
            return 0;
        }
        p = j->npanels++;
        if (is_var)
            j->var_panel = (int)p;
    }
    if (!add_vars(j, &j->panels[p], val, &why)) {
        hl_cli_usage_error(cmd, "%s '%s': %s", o->name, val, why);
        return 0;
    }
    pa->last = &j->panels[p];
    return 1;
}

/* --unit: of the panel given just before it, else of every panel without its own. */
static int take_unit(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)o;
    (void)cmd;
    plot_args *pa = args;
    if (pa->last)
        pa->last->unit = val;
    else
        pa->j.all_unit = val;
    return 1;
}

static int take_xy(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)o;
    const char *c1 = strchr(val, ',');
    if (!c1 || c1 == val || !c1[1] || strchr(c1 + 1, ',')) {
        hl_cli_usage_error(cmd, "--xy wants two variables, X,Y (got '%s')", val);
        return 0;
    }
    ((plot_args *)args)->j.xy = val;
    return 1;
}

static int take_xunit(void *args, const hl_cli_opt *o, const char *val, const char *cmd)
{
    (void)o;
    (void)cmd;
    ((plot_args *)args)->j.xunit = val;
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
    {"--xy", NULL, HL_OPT_CUSTOM, "X,Y", "plot Y against X (one panel); --unit sets Y's unit",
     HL_NOFIELD, HL_NOFIELD, 0, 0, 0, NULL, "a value", take_xy, NULL},
    {"--xunit", NULL, HL_OPT_CUSTOM, "UNIT", "display unit of X with --xy", HL_NOFIELD,
     HL_NOFIELD, 0, 0, 0, NULL, "a value", take_xunit, NULL},
    {"--size", NULL, HL_OPT_STRING, "WxH",
     "image size in pixels (default 900 wide, 200 + 250 per\npanel high)", F(size), HL_NOFIELD,
     0, 0, 0, NULL, "a value", NULL, NULL},
    {"--title", NULL, HL_OPT_STRING, "TEXT", "a title above the panels", F(title), HL_NOFIELD, 0,
     0, 0, NULL, "a value", NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F

static void plot_defaults(void *args)
{
    ((plot_args *)args)->j.var_panel = -1;
}

static int plot(const hl_cli *cli, void *vargs)
{
    static const char *const cmd = "plot";
    plot_args *pa = vargs;
    plot_job *jp = &pa->j;
    const char *out = pa->out, *measured = pa->measured;
    const char **inputs = pa->pos.v;
    size_t ninputs = pa->pos.n;
    int width = 0, height = 0, code = -1;
    hl_diag *d = hl_diag_create();
    const hl_draw_api *api = d ? hl_cli_draw(cli, d) : NULL;
    if (!api) {
        hl_cli_print_diag(d, stderr);
        code = HL_EXIT_FAILED;
    } else if (!out) {
        code = hl_cli_usage_error(cmd, "missing -o FIGURE.png or FIGURE.svg");
    } else if (!api->format_of(out)) {
        code = hl_cli_usage_error(cmd, "-o '%s': the output must end in .png or .svg", out);
    } else if (pa->size && !api->parse_size(pa->size, &width, &height)) {
        code = hl_cli_usage_error(cmd, "--size wants WIDTHxHEIGHT in pixels, each 100..8192 "
                                       "(got '%s')",
                                  pa->size);
    } else if (jp->xy && jp->npanels) {
        code = hl_cli_usage_error(cmd, "--xy plots one panel: give it without --var/--panel");
    } else if (jp->xunit && !jp->xy) {
        code = hl_cli_usage_error(cmd, "--xunit is for --xy plots");
    }
    if (code >= 0) {
        hl_diag_destroy(d);
        job_free(jp);
        return code;
    }
    plot_job *j = jp;
    hl_registry *reg = hl_registry_create(d);
    hl_status s = reg ? HL_OK : HL_ERR_INTERNAL;
    j->files = calloc(ninputs, sizeof *j->files);
    if (!j->files)
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    for (size_t i = 0; s == HL_OK && i < ninputs; i++) {
        s = hl_dataset_read(inputs[i], &j->files[i], d);
        if (s == HL_OK)
            j->nfiles++;
    }
    if (s == HL_OK && measured)
        s = hl_dataset_read(measured, &j->measured, d);
    hl_plot_panel panels[MAX_PANELS];
    memset(panels, 0, sizeof panels);
    hl_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    if (s == HL_OK && j->xy) {
        s = build_xy(j, reg, &spec, &panels[0], d);
        spec.npanels = 1;
    } else if (s == HL_OK) {
        if (j->npanels == 0 && !default_panels(j))
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(inputs[0], 0),
                              "the results hold no variables to plot");
        for (size_t p = 0; s == HL_OK && p < j->npanels; p++)
            s = build_panel(j, reg, &j->panels[p], &panels[p], d);
        spec.npanels = j->npanels;
        spec.xlabel = "time";
        spec.xunit = "s";
    }
    if (s == HL_OK && j->measured) {
        /* A measured file none of whose columns is plotted is almost surely a mistake. */
        int used = 0;
        for (size_t p = 0; p < spec.npanels; p++)
            for (size_t k = 0; k < panels[p].nseries; k++)
                used |= panels[p].series[k].dashed;
        if (!used)
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(measured, 0),
                              "no column of the measured data is named like a plotted "
                              "variable");
    }
    if (s == HL_OK) {
        spec.panels = panels;
        spec.title = pa->title;
        spec.width = width ? width : 900;
        spec.height = height ? height : 200 + 250 * (int)(spec.npanels < 7 ? spec.npanels : 7);
        s = api->plot_write(&spec, out, d);
    }
    hl_cli_print_diag(d, stderr);
    code = hl_cli_exit_code(s);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    job_free(j);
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
    "Without --var, --panel or --xy every variable is plotted, one panel per unit.",
    sizeof(plot_args),
    plot_defaults,
    plot,
};
