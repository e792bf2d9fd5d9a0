/* hoplite drawing library — plots of results files (hoplite/plot.h, hl_plot_results):
 * the panels of variables by name, converted to display units, measured data overlaid.
 *
 * Every variable named must be in every results file (an unknown name is an error with a
 * suggestion); a measured CSV column of the same name is overlaid, dashed, in the same
 * colour. Values are converted from the file's unit to the panel's display unit with the
 * registry's unit system (UDUNITS-2, hl_registry_convert). Conversions are affine
 * (a*x + b, e.g. K -> degC), so each is evaluated once at 0 and 1 and applied to the
 * arrays. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <hoplite/plot.h>
#include <hoplite/registry.h>

#define MAX_PANELS HL_PLOT_MAX_PANELS
#define MAX_VARS HL_PLOT_MAX_VARS /* per panel */

typedef struct panel_req {
    const char *vars[MAX_VARS];
    size_t nvars;
    const char *unit; /* display unit, NULL: the file's */
} panel_req;

typedef struct plot_job {
    panel_req panels[MAX_PANELS];
    size_t npanels;
    const char *all_unit;
    const char *xy;
    const char *xunit;
    const hl_dataset *const *files;
    size_t nfiles;
    const hl_dataset *measured;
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
        void **no = hl_realloc(j->owned, n * sizeof *no);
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
    double *out = own(j, hl_malloc((n ? n : 1) * sizeof *out));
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
    char *s = own(j, hl_malloc(n));
    if (s)
        snprintf(s, n, "%s (%s)", var, base_name(ds->source));
    return s;
}

/* The display unit of variable idx of ds from its netlist (JSON "display_unit"), or NULL. */
static const char *file_display_unit(const hl_dataset *ds, long idx)
{
    return idx >= 0 && ds->display_units ? ds->display_units[idx] : NULL;
}

/* A panel without --unit is shown in the netlist's display unit of its first variable
 * that has one (first file), when every variable of the panel can be shown in it; else
 * each in its file's unit, as before. */
static const char *panel_display_unit(const plot_job *j, const hl_registry *reg,
                                      const panel_req *pr)
{
    const hl_dataset *ds = j->files[0];
    const char *du = NULL;
    for (size_t v = 0; v < pr->nvars && !du; v++)
        du = file_display_unit(ds, hl_dataset_find(ds, pr->vars[v]));
    for (size_t v = 0; du && v < pr->nvars; v++) {
        long idx = hl_dataset_find(ds, pr->vars[v]);
        double x;
        if (idx >= 0 && hl_registry_convert(reg, 1.0, ds->units[idx], du, &x) != HL_OK)
            du = NULL;
    }
    return du;
}

/* Build one time-series panel. */
static hl_status build_panel(plot_job *j, const hl_registry *reg, const panel_req *pr,
                             hl_plot_panel *out, hl_diag *d)
{
    size_t cap = pr->nvars * (j->nfiles + 1);
    hl_plot_series *ser = own(j, hl_calloc(cap ? cap : 1, sizeof *ser));
    if (!ser)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    size_t ns = 0;
    const char *unit = pr->unit ? pr->unit : j->all_unit;
    if (!unit)
        unit = panel_display_unit(j, reg, pr);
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
            char *lab = own(j, hl_malloc(n));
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
        char *lab = own(j, hl_malloc(n + 1));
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
    char *xn = own(j, hl_malloc(strlen(j->xy) + 1));
    if (!xn)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    strcpy(xn, j->xy);
    xn[comma - j->xy] = '\0';
    const char *yn = xn + (comma - j->xy) + 1;
    hl_plot_series *ser = own(j, hl_calloc(j->nfiles + 1, sizeof *ser));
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
        /* no --xunit / --unit: the first file's display units (<display>), if any */
        if (s == HL_OK && !ux) {
            ux = j->xunit ? j->xunit : file_display_unit(ds, ix);
            uy = j->all_unit ? j->all_unit : file_display_unit(ds, iy);
        }
        if (s == HL_OK)
            s = unit_map(reg, ds->units[ix], ux, "the X variable", &ax, &bx, d);
        if (s == HL_OK)
            s = unit_map(reg, ds->units[iy], uy, "the Y variable", &ay, &by, d);
        if (s != HL_OK)
            return s;
        sux = ds->units[ix];
        suy = ds->units[iy];
        if (!ux)
            ux = ds->units[ix];
        if (!uy)
            uy = ds->units[iy];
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
        /* a panel per unit shown: the display unit (<display>), else the SI one */
        const char *du = file_display_unit(ds, (long)i), *shown = du ? du : ds->units[i];
        size_t p = 0;
        while (p < j->npanels && strcmp(units[p], shown) != 0)
            p++;
        if (p == j->npanels) {
            if (j->npanels == MAX_PANELS)
                continue; /* more units than panels: the rest is left out */
            units[j->npanels++] = shown;
        }
        if (j->panels[p].nvars < MAX_VARS)
            j->panels[p].vars[j->panels[p].nvars++] = ds->names[i];
    }
    return j->npanels > 0;
}

static void job_free(plot_job *j)
{
    for (size_t i = 0; i < j->nowned; i++)
        free(j->owned[i]);
    free(j->owned);
}

hl_status hl_plot_results(const hl_plot_request *r, const hl_registry *reg, const char *path,
                          hl_diag *d)
{
    plot_job j;
    memset(&j, 0, sizeof j);
    if (r->nfiles == 0 || r->npanels > MAX_PANELS)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             r->nfiles ? "too many panels (at most %d)"
                                       : "no results to plot (at most %d panels)",
                             MAX_PANELS);
    for (size_t p = 0; p < r->npanels; p++) {
        if (r->panels[p].nvars > MAX_VARS)
            return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                                 "too many variables in one panel (at most %d)", MAX_VARS);
        for (size_t v = 0; v < r->panels[p].nvars; v++)
            j.panels[p].vars[v] = r->panels[p].vars[v];
        j.panels[p].nvars = r->panels[p].nvars;
        j.panels[p].unit = r->panels[p].unit;
    }
    j.npanels = r->npanels;
    j.all_unit = r->unit;
    j.xy = r->xy;
    j.xunit = r->xunit;
    j.files = r->files;
    j.nfiles = r->nfiles;
    j.measured = r->measured;
    hl_plot_panel panels[MAX_PANELS];
    memset(panels, 0, sizeof panels);
    hl_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    hl_status s = HL_OK;
    if (j.xy) {
        s = build_xy(&j, reg, &spec, &panels[0], d);
        spec.npanels = 1;
    } else {
        if (j.npanels == 0 && !default_panels(&j))
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(r->files[0]->source, 0),
                              "the results hold no variables to plot");
        for (size_t p = 0; s == HL_OK && p < j.npanels; p++)
            s = build_panel(&j, reg, &j.panels[p], &panels[p], d);
        spec.npanels = j.npanels;
        spec.xlabel = "time";
        spec.xunit = "s";
    }
    if (s == HL_OK && j.measured) {
        /* A measured file none of whose columns is plotted is almost surely a mistake. */
        int used = 0;
        for (size_t p = 0; p < spec.npanels; p++)
            for (size_t k = 0; k < panels[p].nseries; k++)
                used |= panels[p].series[k].dashed;
        if (!used)
            s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_file(j.measured->source, 0),
                              "no column of the measured data is named like a plotted "
                              "variable");
    }
    if (s == HL_OK) {
        spec.panels = panels;
        spec.title = r->title;
        spec.width = r->width ? r->width : 900;
        spec.height = r->height ? r->height
                                : 200 + 250 * (int)(spec.npanels < 7 ? spec.npanels : 7);
        s = hl_plot_write(&spec, path, d);
    }
    job_free(&j);
    return s;
}
