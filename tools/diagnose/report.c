/* hoplite diagnose — the report folder: diagnosis.json, patched.xml, plot data
 * (docs/effects.md, "The report"). Every file is written atomically. */
#include "engine_priv.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <hoplite/alloc.h>
#include <hoplite/netlist.h>
#include <hoplite/results.h>

static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static cJSON *edit_json(const hl_dx_edit *e)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "effect", e->e->id);
    cJSON_AddStringToObject(o, "title", e->e->title);
    cJSON_AddStringToObject(o, "component", e->comp);
    cJSON *p = cJSON_AddObjectToObject(o, "parameters");
    for (int j = 0; j < e->e->npar; j++)
        cJSON_AddItemToObject(p, e->e->par[j].name, num(e->theta[j]));
    return o;
}

static cJSON *gap_json(const dx_ctx *x, const dx_eval *ev)
{
    cJSON *o = cJSON_CreateObject();
    for (size_t c = 0; c < x->nch; c++)
        cJSON_AddItemToObject(o, x->ch[c].mc->var, num(ev->nrmse[c]));
    return o;
}

static cJSON *cand_json(const dx_ctx *x, const dx_cand *c)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "effect", c->e->id);
    cJSON_AddStringToObject(o, "title", c->e->title);
    cJSON_AddStringToObject(o, "component", c->comp);
    cJSON_AddStringToObject(o, "signature", hl_signature_name(c->e->sig));
    cJSON *sc = cJSON_AddObjectToObject(o, "screening");
    cJSON_AddItemToObject(sc, "residual_reduction", num(c->screen_red));
    cJSON_AddItemToObject(sc, "signature_match", num(c->sig_match));
    cJSON_AddBoolToObject(o, "fitted", c->fitted);
    if (c->fitted) {
        cJSON *p = cJSON_AddObjectToObject(o, "parameters");
        for (int j = 0; j < c->e->npar; j++) {
            cJSON *q = cJSON_AddObjectToObject(p, c->e->par[j].name);
            cJSON_AddItemToObject(q, "value", num(c->theta[j]));
            cJSON_AddItemToObject(q, "std_error", num(c->se[j]));
            cJSON_AddStringToObject(q, "unit", c->e->par[j].unit);
        }
        if (c->e->npar == 2)
            cJSON_AddItemToObject(o, "correlation", num(c->corr));
        cJSON_AddBoolToObject(o, "identifiable", c->identifiable);
        cJSON_AddItemToObject(o, "residual_train", num(c->ev.j_train));
        cJSON_AddItemToObject(o, "residual_held_out", num(c->ev.j_held));
        cJSON_AddItemToObject(o, "bic", num(c->bic));
        cJSON_AddItemToObject(o, "bic_improvement", num(c->dbic));
        cJSON_AddItemToObject(o, "gap", num(c->ev.gap));
        cJSON_AddItemToObject(o, "gap_per_channel", gap_json(x, &c->ev));
    }
    cJSON_AddNumberToObject(o, "simulations", (double)c->nsims);
    cJSON_AddBoolToObject(o, "accepted", c->accepted);
    cJSON_AddBoolToObject(o, "ambiguous", c->ambiguous);
    cJSON_AddStringToObject(o, "reason", c->reason);
    return o;
}

static hl_status write_text(const char *path, const char *text, hl_diag *d)
{
    hl_out_file f;
    hl_status s = hl_out_open(&f, path, NULL, d);
    if (s != HL_OK)
        return s;
    fputs(text, f.f);
    return hl_out_commit(&f, d);
}

void hl_dx_result_free(hl_dx_result *res)
{
    if (!res)
        return;
    for (size_t c = 0; c < res->nfigures; c++) {
        hl_dx_figure *f = &res->figures[c];
        free(f->var);
        free(f->unit);
        free(f->stem);
        free(f->t); /* one block: t and the five series after it */
    }
    free(res->figures);
    res->figures = NULL;
    res->nfigures = 0;
}

/* The figure data of channel c: measured, before and after (top), residuals (bottom). */
static hl_status fill_figure(const dx_ctx *x, size_t c, const double *sim1, const dx_eval *ev,
                             const double *res_before, const char *stem, hl_dx_figure *f)
{
    size_t n = x->ngrid;
    const dx_chan *ch = &x->ch[c];
    const char *u = ch->mc->si_unit ? ch->mc->si_unit : "";
    f->n = n;
    f->var = hl_strdup(ch->mc->var);
    f->unit = hl_strdup(u);
    f->stem = hl_strdup(stem);
    f->t = malloc(6 * (n ? n : 1) * sizeof *f->t);
    if (!f->var || !f->unit || !f->stem || !f->t)
        return HL_ERR_NOMEM;
    f->measured = f->t + n;
    f->before = f->t + 2 * n;
    f->after = f->t + 3 * n;
    f->res_before = f->t + 4 * n;
    f->res_after = f->t + 5 * n;
    memcpy(f->t, x->grid, n * sizeof *f->t);
    for (size_t i = 0; i < n; i++) {
        double a = ev->gain[c] * sim1[c * n + i] + ev->offset[c];
        int ok = ch->ok[i] && isfinite(res_before[i]);
        f->measured[i] = ok ? ch->y[i] : NAN;
        f->before[i] = ok ? ch->y[i] - res_before[i] : NAN;
        f->after[i] = ok ? a : NAN;
        f->res_before[i] = ok ? res_before[i] : NAN;
        f->res_after[i] = ok ? ch->y[i] - a : NAN;
    }
    return HL_OK;
}

/* measured vs simulated before/after, residuals: one CSV per channel, in SI. The
 * measured column is aligned with the final model's delay; "before" is the first model
 * with its own offset, gain and delay. */
static hl_status write_plot_data(dx_ctx *x, const double *sim0, const double *sim1,
                                 const char *outdir, hl_dx_result *res, hl_diag *d)
{
    size_t n = x->ngrid;
    double *before = malloc(x->nch * n * sizeof *before);
    if (!before)
        return HL_ERR_NOMEM;
    dx_eval ev;
    dx_evaluate(x, sim0, &ev, NULL);
    for (size_t c = 0; c < x->nch; c++)
        for (size_t i = 0; i < n; i++)
            before[c * n + i] = x->ch[c].ok[i] ? x->ch[c].y[i] - (ev.gain[c] * sim0[c * n + i] +
                                                                  ev.offset[c])
                                               : NAN;
    dx_evaluate(x, sim1, &ev, NULL);
    hl_status s = HL_OK;
    res->figures = calloc(x->nch ? x->nch : 1, sizeof *res->figures);
    if (!res->figures) {
        free(before);
        return HL_ERR_NOMEM;
    }
    for (size_t c = 0; c < x->nch && s == HL_OK; c++) {
        char path[4096], safe[256];
        const char *v = x->ch[c].mc->var;
        size_t k = 0;
        for (; v[k] && k + 1 < sizeof safe; k++)
            safe[k] = (v[k] == '/' || v[k] == '\\') ? '_' : v[k];
        safe[k] = '\0';
        snprintf(path, sizeof path, "%s/plot_%s.csv", outdir, safe);
        hl_out_file f;
        if ((s = hl_out_open(&f, path, NULL, d)) != HL_OK)
            break;
        fprintf(f.f, "time,measured,before,after,residual_before,residual_after\n");
        const char *u = x->ch[c].mc->si_unit ? x->ch[c].mc->si_unit : "";
        fprintf(f.f, "s,%s,%s,%s,%s,%s\n", u, u, u, u, u);
        const dx_chan *ch = &x->ch[c];
        for (size_t i = 0; i < n; i++) {
            if (!ch->ok[i] || !isfinite(before[c * n + i]))
                continue;
            double a = ev.gain[c] * sim1[c * n + i] + ev.offset[c];
            double rb = before[c * n + i];
            fprintf(f.f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", x->grid[i], ch->y[i], ch->y[i] - rb,
                    a, rb, ch->y[i] - a);
        }
        if ((s = hl_out_commit(&f, d)) != HL_OK)
            break;
        char stem[300];
        snprintf(stem, sizeof stem, "plot_%s", safe);
        res->nfigures = c + 1;
        s = fill_figure(x, c, sim1, &ev, before + c * n, stem, &res->figures[c]);
    }
    free(before);
    return s;
}

hl_status dx_write_report(dx_ctx *x, const dx_round *rounds, size_t nrounds,
                          const dx_eval *before, const dx_eval *after, const double *sim0,
                          const double *sim1, const char *outdir, hl_dx_result *res)
{
    hl_diag *d = x->d;
    if (mkdir(outdir, 0777) != 0 && errno != EEXIST)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(outdir, 0),
                             "cannot create the report folder: %s", strerror(errno));
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "format", "hoplite-diagnosis");
    cJSON_AddNumberToObject(root, "version", 1);
    cJSON_AddStringToObject(root, "hoplite_version", hl_version());
    cJSON_AddStringToObject(root, "model", hl_job_options(x->o.job)->model);
    static const char *const verdicts[] = {"nothing significant", "missing effect",
                                           "unexplained residual remains"};
    cJSON_AddStringToObject(root, "verdict", verdicts[res->verdict]);
    cJSON_AddStringToObject(root, "summary", res->summary);
    /* "samples", or "features" when the sample-by-sample comparison left the gap
     * unexplained and the features that survive phase drift decided */
    cJSON_AddStringToObject(root, "comparison", x->features ? "features" : "samples");
    cJSON_AddNumberToObject(root, "phase_share", x->phase_share);
    cJSON_AddNumberToObject(root, "feature_ratio", x->feature_ratio);
    cJSON *set = cJSON_AddObjectToObject(root, "settings");
    cJSON_AddNumberToObject(set, "seed", (double)x->o.seed);
    cJSON_AddNumberToObject(set, "jobs", x->o.jobs);
    cJSON_AddNumberToObject(set, "budget", (double)x->o.budget);
    cJSON_AddNumberToObject(set, "starts", x->o.starts);
    cJSON_AddNumberToObject(set, "fitted_per_round", x->o.nfit);
    cJSON_AddNumberToObject(set, "max_delay", x->max_delay);
    cJSON_AddNumberToObject(set, "tolerance", x->o.tolerance);
    cJSON_AddNumberToObject(set, "samples", (double)x->ngrid);
    cJSON *chs = cJSON_AddArrayToObject(root, "channels");
    for (size_t c = 0; c < x->nch; c++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "column", x->ch[c].mc->column);
        cJSON_AddStringToObject(o, "variable", x->ch[c].mc->var);
        cJSON_AddStringToObject(o, "unit", x->ch[c].mc->si_unit ? x->ch[c].mc->si_unit : "");
        cJSON_AddNumberToObject(o, "samples", (double)x->ch[c].mc->n);
        cJSON_AddItemToObject(o, "range", num(x->ch[c].range));
        cJSON_AddItemToObject(o, "noise", num(x->ch[c].noise));
        cJSON_AddItemToObject(o, "offset_final", num(after->offset[c]));
        cJSON_AddItemToObject(o, "gain_final", num(after->gain[c]));
        cJSON_AddItemToArray(chs, o);
    }
    cJSON *rs = cJSON_AddArrayToObject(root, "rounds");
    for (size_t r = 0; r < nrounds; r++) {
        const dx_round *rd = &rounds[r];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "round", (double)(r + 1));
        cJSON_AddItemToObject(o, "delay", num(rd->delay));
        cJSON_AddItemToObject(o, "effective_samples", num(rd->neff));
        cJSON_AddItemToObject(o, "gap", num(rd->base.gap));
        cJSON_AddItemToObject(o, "gap_per_channel", gap_json(x, &rd->base));
        cJSON *f = cJSON_AddObjectToObject(o, "residual_by_regime");
        for (int sg = 0; sg < HL_SIG_COUNT; sg++)
            cJSON_AddItemToObject(f, hl_signature_name((hl_signature)sg),
                                  num(rd->regime_rms[sg]));
        cJSON *cs = cJSON_AddArrayToObject(o, "candidates");
        for (size_t i = 0; i < rd->ncand; i++)
            cJSON_AddItemToArray(cs, cand_json(x, &rd->cand[i]));
        cJSON_AddItemToArray(rs, o);
    }
    cJSON *acc = cJSON_AddArrayToObject(root, "accepted");
    for (size_t i = 0; i < res->naccepted; i++)
        cJSON_AddItemToArray(acc, edit_json(&res->accepted[i]));
    cJSON *dropped = cJSON_AddArrayToObject(root, "dropped_as_not_needed");
    for (size_t i = 0; i < x->nacc; i++)
        if (x->acc_off[i])
            cJSON_AddItemToArray(dropped, edit_json(&x->acc[i]));
    cJSON_AddItemToObject(root, "gap_before", num(before->gap));
    cJSON_AddItemToObject(root, "gap_after", num(after->gap));
    cJSON_AddItemToObject(root, "gap_before_per_channel", gap_json(x, before));
    cJSON_AddItemToObject(root, "gap_after_per_channel", gap_json(x, after));
    cJSON_AddNumberToObject(root, "simulations", (double)res->nsims);
    cJSON_AddNumberToObject(root, "wall_seconds", res->wall);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    char path[4096];
    snprintf(path, sizeof path, "%s/diagnosis.json", outdir);
    hl_status s = write_text(path, text, d);
    free(text);
    if (s != HL_OK)
        return s;

    /* the patched netlist: the model with the accepted effects */
    hl_model *m = NULL;
    s = hl_dx_load(x->o.job, NULL, 0, res->accepted, res->naccepted, d, &m);
    if (s != HL_OK)
        return s;
    snprintf(path, sizeof path, "%s/patched.xml", outdir);
    s = hl_netlist_write(m, path, d);
    hl_model_destroy(m);
    if (s != HL_OK)
        return s;
    return write_plot_data(x, sim0, sim1, outdir, res, d);
}
