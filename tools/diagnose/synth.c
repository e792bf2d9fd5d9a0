/* hoplite diagnose — test data (hoplite/diagnose.h, hl_dx_synth; docs/effects.md, "Test
 * data"): a model with an effect added and hidden, effect size drawn in the catalogue's
 * test range, nominal parameters perturbed, a finer time step, white and coloured noise,
 * quantisation, sensor offsets and gains, a time shift, channels at their own rates, gaps. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/diagnose.h>
#include <hoplite/files.h>
#include <hoplite/hmf.h>

enum { SY_MAXCH = 64, SY_MAXLIST = 64 };

hl_synth_opts hl_synth_opts_default(void)
{
    hl_synth_opts o;
    memset(&o, 0, sizeof o);
    o.perturb_f = 0.1;
    o.noise = 0.005;
    o.cnoise = 0.003;
    o.ctime = 0.05;
    o.quant = 0.001;
    o.offset = 0.02;
    o.gain = 0.02;
    o.shift = 0.004;
    o.step_div = 4;
    o.seed = 1;
    return o;
}

/* Pick the effect edit: the component given or the first one the effect applies to; the
 * size given or drawn in the test range. */
static hl_status pick_edit(hl_job *job, const hl_synth_opts *o, unsigned long long *rs,
                           hl_dx_edit *ed, hl_diag *d)
{
    char id[128];
    const char *at = strchr(o->effect, '@');
    size_t len = at ? (size_t)(at - o->effect) : strlen(o->effect);
    if (len >= sizeof id)
        len = sizeof id - 1;
    memcpy(id, o->effect, len);
    id[len] = '\0';
    const hl_effect *e = hl_effect_find(id);
    if (!e)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                             "--effect: no effect '%s' in the catalogue (docs/effects.md)", id);
    hl_model *m = NULL;
    hl_status s = hl_dx_load(job, NULL, 0, NULL, 0, d, &m);
    if (s != HL_OK)
        return s;
    s = hl_job_init(job, m);
    hl_dx_comp *comps = NULL;
    size_t nc = 0;
    if (s == HL_OK)
        s = hl_dx_components(m, &comps, &nc);
    ed->e = e;
    ed->comp[0] = '\0';
    for (size_t i = 0; s == HL_OK && i < nc && !ed->comp[0]; i++)
        if (hl_effect_applies(e, comps[i].type) && (!at || strcmp(at + 1, comps[i].name) == 0))
            snprintf(ed->comp, sizeof ed->comp, "%s", comps[i].name);
    free(comps);
    if (s == HL_OK && !ed->comp[0])
        s = hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                          "--effect %s: no component of the model it applies to", o->effect);
    for (int j = 0; s == HL_OK && j < e->npar; j++) {
        double nominal = e->par[j].rel ? 1 : 0;
        if (e->par[j].rel || e->par[j].extend) {
            char pn[320];
            snprintf(pn, sizeof pn, "%s.%s", ed->comp, e->set[0].param);
            for (size_t q = 0; q < hl_model_nparams(m); q++)
                if (strcmp(hl_model_param_name(m, q), pn) == 0)
                    nominal = hl_model_param_value(m, q);
        }
        double u = hl_dx_uniform(rs);
        double lo, hi, sh = hl_effect_shift(e, j, nominal);
        hl_effect_synth_range(e, j, nominal, &lo, &hi);
        double th = e->par[j].log ? (lo + sh) * pow((hi + sh) / (lo + sh), u) - sh
                                  : lo + u * (hi - lo);
        ed->theta[j] = j < o->nsize ? o->size[j] : th;
    }
    hl_model_destroy(m);
    return s;
}

typedef struct sy_chan {
    const char *var;   /* the model variable */
    const char *column; /* its column: var, or Hopsan's name of it (names_hopsan) */
    const char *unit;  /* written unit */
    double ua, ub;     /* written = ua*SI + ub */
    double rate;
    double *t, *v;
    size_t n;
    double offset, gain;
} sy_chan;

static double interp(const double *t, const double *v, size_t n, double x)
{
    if (x <= t[0])
        return v[0];
    if (x >= t[n - 1])
        return v[n - 1];
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (t[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return v[lo] + (v[hi] - v[lo]) * (x - t[lo]) / (t[hi] - t[lo]);
}

static int in_gap(const hl_synth_opts *o, const char *var, double t)
{
    for (size_t g = 0; g < o->ngaps; g++) {
        const char *c2 = strrchr(o->gaps[g], ':');
        if (!c2 || c2 == o->gaps[g])
            continue;
        const char *c1 = c2 - 1;
        while (c1 > o->gaps[g] && *c1 != ':')
            c1--;
        if (*c1 != ':')
            continue;
        size_t len = (size_t)(c1 - o->gaps[g]);
        if (strlen(var) != len || strncmp(var, o->gaps[g], len) != 0)
            continue;
        double t0 = strtod(c1 + 1, NULL), t1 = strtod(c2 + 1, NULL);
        if (t >= t0 && t <= t1)
            return 1;
    }
    return 0;
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static hl_status write_csv(const hl_synth_opts *o, sy_chan *ch, size_t nch, hl_diag *d)
{
    size_t total = 0;
    for (size_t c = 0; c < nch; c++)
        total += ch[c].n;
    double *all = malloc((total ? total : 1) * sizeof *all);
    if (!all)
        return HL_ERR_NOMEM;
    size_t k = 0;
    for (size_t c = 0; c < nch; c++)
        for (size_t i = 0; i < ch[c].n; i++)
            all[k++] = ch[c].t[i];
    qsort(all, total, sizeof *all, cmp_dbl);
    hl_out_file f;
    hl_status s = hl_out_open(&f, o->out, NULL, d);
    if (s != HL_OK) {
        free(all);
        return s;
    }
    fputs("time", f.f);
    for (size_t c = 0; c < nch; c++)
        fprintf(f.f, ",%s", ch[c].column);
    if (!o->names_hopsan) { /* Hopsan writes SI values and no units row */
        fputs("\ns", f.f);
        for (size_t c = 0; c < nch; c++)
            fprintf(f.f, ",%s", ch[c].unit);
    }
    fputc('\n', f.f);
    size_t *pos = calloc(nch, sizeof *pos);
    for (size_t i = 0; i < total && pos; i++) {
        if (i > 0 && all[i] == all[i - 1])
            continue;
        fprintf(f.f, "%.10g", all[i]);
        for (size_t c = 0; c < nch; c++) {
            fputc(',', f.f);
            if (pos[c] < ch[c].n && ch[c].t[pos[c]] == all[i]) {
                fprintf(f.f, "%.10g", ch[c].ua * ch[c].v[pos[c]] + ch[c].ub);
                pos[c]++;
            }
        }
        fputc('\n', f.f);
    }
    free(pos);
    free(all);
    return hl_out_commit(&f, d);
}

static hl_status write_truth(const hl_synth_opts *o, const hl_dx_edit *ed, int have_edit,
                             const char *const *pnames, const double *pfac, size_t np,
                             const sy_chan *ch, size_t nch, hl_diag *d)
{
    cJSON *r = cJSON_CreateObject();
    if (have_edit) {
        cJSON_AddStringToObject(r, "effect", ed->e->id);
        cJSON_AddStringToObject(r, "component", ed->comp);
        cJSON *p = cJSON_AddObjectToObject(r, "parameters");
        for (int j = 0; j < ed->e->npar; j++)
            cJSON_AddNumberToObject(p, ed->e->par[j].name, ed->theta[j]);
    } else {
        cJSON_AddNullToObject(r, "effect");
    }
    cJSON *pp = cJSON_AddObjectToObject(r, "perturbed");
    for (size_t i = 0; i < np; i++)
        cJSON_AddNumberToObject(pp, pnames[i], pfac[i]);
    cJSON_AddNumberToObject(r, "shift", o->shift);
    cJSON *cs = cJSON_AddObjectToObject(r, "sensors");
    for (size_t c = 0; c < nch; c++) {
        cJSON *q = cJSON_AddObjectToObject(cs, ch[c].var);
        cJSON_AddNumberToObject(q, "offset", ch[c].offset);
        cJSON_AddNumberToObject(q, "gain", ch[c].gain);
        cJSON_AddNumberToObject(q, "rate", ch[c].rate);
    }
    cJSON_AddNumberToObject(r, "seed", (double)o->seed);
    char *text = cJSON_Print(r);
    cJSON_Delete(r);
    if (!text)
        return HL_ERR_NOMEM;
    hl_out_file f;
    hl_status s = hl_out_open(&f, o->truth, NULL, d);
    if (s == HL_OK) {
        fputs(text, f.f);
        fputc('\n', f.f);
        s = hl_out_commit(&f, d);
    }
    free(text);
    return s;
}

hl_status hl_dx_synth(hl_job *job, const hl_synth_opts *o, hl_diag *d)
{
    const hl_registry *reg = hl_job_registry(job);
    unsigned long long rs = o->seed * 0xD1B54A32D192ED03ULL + 12345;
    hl_dx_edit ed;
    memset(&ed, 0, sizeof ed);
    hl_status s = HL_OK;
    if (o->nlogs > SY_MAXCH || o->nperturb > SY_MAXLIST)
        return hl_diag_error(d, HL_ERR_LIMIT, hl_where_none(),
                             "at most %d measured variables and %d perturbed parameters",
                             SY_MAXCH, SY_MAXLIST);
    if (o->effect && (s = pick_edit(job, o, &rs, &ed, d)) != HL_OK)
        return s;
    /* nominal values of the perturbed parameters; Hopsan's names of an imported model */
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    if ((s = hl_job_load(job, NULL, 0, d, &m, &info)) != HL_OK)
        return s;
    if (o->names_hopsan && !info)
        s = hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                          "--names hopsan: the model is not a Hopsan model (.hmf), so its "
                          "variables have no Hopsan names");
    if (o->names_hopsan && o->nunits && s == HL_OK)
        s = hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                          "--names hopsan writes SI values without a units row: --unit does "
                          "not go with it");
    if (s == HL_OK)
        s = hl_job_init(job, m);
    if (s != HL_OK) {
        hl_hmf_info_free(info);
        hl_model_destroy(m);
        return s;
    }
    char pset[SY_MAXLIST][384];
    hl_override perturbed[SY_MAXLIST];
    size_t nall = 0;
    double pfac[SY_MAXLIST];
    for (size_t i = 0; i < o->nperturb; i++) {
        long k = -1;
        for (size_t q = 0; q < hl_model_nparams(m) && k < 0; q++)
            if (strcmp(hl_model_param_name(m, q), o->perturb[i]) == 0)
                k = (long)q;
        if (k < 0) {
            hl_hmf_info_free(info);
            hl_model_destroy(m);
            return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                                 "--perturb-param: the model has no parameter '%s'",
                                 o->perturb[i]);
        }
        pfac[i] = 1 + o->perturb_f * (2 * hl_dx_uniform(&rs) - 1);
        snprintf(pset[i], sizeof pset[i], "%s=%.17g", o->perturb[i],
                 pfac[i] * hl_model_param_value(m, (size_t)k));
        perturbed[nall].name = NULL;
        perturbed[nall].value = pset[i];
        perturbed[nall].where = hl_where_file("--set", 0);
        nall++;
    }
    size_t nlogs = o->nlogs;
    const char *logs[SY_MAXCH];
    for (size_t i = 0; i < nlogs; i++)
        logs[i] = o->logs[i];
    if (nlogs == 0)
        for (size_t i = 0; i < hl_model_nlogdefs(m) && nlogs < SY_MAXCH; i++)
            logs[nlogs++] = hl_model_logdef(m, i)->var;
    /* copied before the model goes: the <log> names live in it. A Hopsan name
     * ("Comp#Port#Var") of an imported model is resolved as `hoplite validate` does. */
    char logcopy[SY_MAXCH][256], colcopy[SY_MAXCH][256];
    for (size_t i = 0; i < nlogs && s == HL_OK; i++) {
        char *name = NULL;
        if (info && strchr(logs[i], '#'))
            s = hl_hmf_resolve(info, logs[i], &name, d);
        snprintf(logcopy[i], sizeof logcopy[i], "%s", name ? name : logs[i]);
        free(name);
        char *col = NULL;
        if (s == HL_OK && o->names_hopsan)
            s = hl_hmf_hopsan_name(info, logcopy[i], &col, d);
        snprintf(colcopy[i], sizeof colcopy[i], "%s", col ? col : logcopy[i]);
        free(col);
    }
    hl_hmf_info_free(info);
    hl_model_destroy(m);
    m = NULL;
    if (s != HL_OK)
        return s;
    if (nlogs == 0)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "nothing to measure: give --log VAR,... or <log> in the model");

    /* the "true" run, on a finer step */
    s = hl_dx_load(job, perturbed, nall, o->effect ? &ed : NULL, o->effect ? 1 : 0, d, &m);
    if (s == HL_OK) {
        hl_model_clear_logs(m);
        hl_where w = {"--log", 0, NULL, NULL, NAN};
        for (size_t i = 0; i < nlogs && s == HL_OK; i++)
            s = hl_def_add_log(m, logcopy[i], w);
        hl_sim_settings *set = hl_model_settings(m);
        long base = set->samples > 1 ? set->samples : 2;
        set->step /= (double)o->step_div;
        set->samples = (base - 1) * 4 + 1;
        if (s == HL_OK)
            s = hl_job_init(job, m);
        if (s == HL_OK)
            s = hl_job_run(m, NULL, NULL);
    }
    if (s != HL_OK) {
        hl_model_destroy(m);
        return s;
    }
    size_t nt = hl_results_nsamples(m);
    const double *tt = hl_results_time(m);
    double t0 = tt[0], t1 = tt[nt - 1];
    long base = (long)((nt - 1) / 4 + 1);
    sy_chan ch[SY_MAXCH];
    memset(ch, 0, sizeof ch);
    for (size_t c = 0; c < nlogs && s == HL_OK; c++) {
        sy_chan *q = &ch[c];
        long k = hl_results_find(m, logcopy[c]);
        if (k < 0) {
            s = HL_ERR_INTERNAL;
            break;
        }
        const double *vv = hl_results_values(m, (size_t)k);
        q->var = logcopy[c];
        q->column = colcopy[c];
        q->unit = hl_results_unit(m, (size_t)k);
        q->ua = 1;
        q->ub = 0;
        for (size_t u = 0; u < o->nunits; u++) {
            const char *eq = strchr(o->units[u], '=');
            size_t len = (size_t)(eq - o->units[u]);
            if (strlen(q->var) == len && strncmp(q->var, o->units[u], len) == 0) {
                double y0, y1;
                if (hl_registry_convert(reg, 0, q->unit, eq + 1, &y0) != HL_OK ||
                    hl_registry_convert(reg, 1, q->unit, eq + 1, &y1) != HL_OK) {
                    s = hl_diag_error(d, HL_ERR_UNIT, hl_where_none(),
                                      "--unit %s: cannot write %s in that unit", o->units[u],
                                      q->unit);
                    break;
                }
                q->ua = y1 - y0;
                q->ub = y0;
                q->unit = eq + 1;
            }
        }
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t i = 0; i < nt; i++) {
            lo = vv[i] < lo ? vv[i] : lo;
            hi = vv[i] > hi ? vv[i] : hi;
        }
        double range = hi - lo > 0 ? hi - lo : (fabs(hi) > 0 ? fabs(hi) : 1);
        q->rate = c < o->nrate ? o->rate[c]
                  : o->nrate ? o->rate[o->nrate - 1]
                             : (double)(base - 1) / (t1 - t0);
        size_t n = (size_t)floor((t1 - t0) * q->rate + 1e-9) + 1;
        q->t = malloc(n * sizeof *q->t);
        q->v = malloc(n * sizeof *q->v);
        if (!q->t || !q->v) {
            s = HL_ERR_NOMEM;
            break;
        }
        q->offset = o->offset * range * (2 * hl_dx_uniform(&rs) - 1);
        q->gain = 1 + o->gain * (2 * hl_dx_uniform(&rs) - 1);
        double rho = o->ctime > 0 ? exp(-1.0 / (q->rate * o->ctime)) : 0;
        double ar = o->cnoise * range * hl_dx_normal(&rs);
        double qstep = o->quant * range;
        for (size_t i = 0; i < n; i++) {
            double t = t0 + (double)i / q->rate;
            ar = rho * ar + sqrt(1 - rho * rho) * o->cnoise * range * hl_dx_normal(&rs);
            double white = o->noise * range * hl_dx_normal(&rs);
            double y = q->gain * interp(tt, vv, nt, t - o->shift) + q->offset + ar + white;
            if (qstep > 0)
                y = qstep * nearbyint(y / qstep);
            if (in_gap(o, q->var, t) || in_gap(o, q->column, t))
                continue;
            q->t[q->n] = t;
            q->v[q->n] = y;
            q->n++;
        }
    }
    if (s == HL_OK)
        s = write_csv(o, ch, nlogs, d);
    if (s == HL_OK && o->truth)
        s = write_truth(o, &ed, o->effect != NULL, (const char *const *)o->perturb, pfac,
                        o->nperturb, ch, nlogs, d);
    for (size_t c = 0; c < nlogs; c++) {
        free(ch[c].t);
        free(ch[c].v);
    }
    hl_model_destroy(m);
    return s;
}

