/* hoplite synth — "measured" test data from a model with an effect added and hidden
 * (docs/effects.md, "Test data"): effect size drawn in the catalogue's test range,
 * nominal parameters perturbed, a finer time step, white and coloured noise, quantisation,
 * sensor offsets and gains, a time shift, channels at their own rates, gaps. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <hoplite/diagnose.h>
#include <hoplite/results.h>

void hl_cmd_synth_help(FILE *f)
{
    fputs("Usage: hoplite synth MODEL -o DATA.csv [options]\n"
          "\n"
          "Run MODEL with an effect of the catalogue added (docs/effects.md) and write what\n"
          "sensors would have measured, as the CSV that 'hoplite diagnose' reads. All\n"
          "random draws come from --seed.\n"
          "\n"
          "Options:\n"
          "  -o FILE             output CSV (written atomically); required\n"
          "  --log VAR[,VAR...]  measured variables (default: the model's <log> list)\n"
          "  --effect ID[@COMP]  hide this effect (on COMP; default: the first component\n"
          "                      it applies to); none by default\n"
          "  --size V[,V]        effect parameters, SI (default: drawn in the effect's test\n"
          "                      range)\n"
          "  --set NAME=VALUE    override a parameter first (may be repeated)\n"
          "  --perturb-param N[,N...]  parameters (full names) perturbed by up to\n"
          "                      +-F (--perturb F, default 0.1) of their nominal value\n"
          "  --step-div K        simulate with the model's step / K (default 4)\n"
          "  --noise F           white noise, sigma as a fraction of each channel's range\n"
          "                      (default 0.005)\n"
          "  --colour-noise F    coloured (first-order, --colour-time S, default 0.05 s)\n"
          "                      noise, sigma as a fraction of the range (default 0.003)\n"
          "  --quant F           quantisation step as a fraction of the range (default 0.001)\n"
          "  --offset F          sensor offsets drawn in +-F of the range (default 0.02)\n"
          "  --gain F            sensor gains drawn in 1 +- F (default 0.02)\n"
          "  --shift S           time shift: the sensors lag by S seconds (default 0.004)\n"
          "  --rate HZ[,HZ...]   sample rate per channel (default: the model's log rate)\n"
          "  --gap VAR:T0:T1     no samples of VAR between T0 and T1 (may be repeated)\n"
          "  --unit VAR=UNIT     write VAR in UNIT (default SI; may be repeated)\n"
          "  --truth FILE        write what was hidden (JSON)\n"
          "  --seed N            random seed (default 1)\n"
          "  -h, --help          show this help\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

enum { SY_MAXCH = 64, SY_MAXLIST = 64 };

typedef struct sy_opts {
    const char *model, *out, *effect, *truth;
    char *sets[SY_MAXLIST];
    size_t nsets;
    char *logs[SY_MAXCH];
    size_t nlogs;
    char *perturb[SY_MAXLIST];
    size_t nperturb;
    double size[HL_EFFECT_MAXPAR];
    int nsize;
    double perturb_f, noise, cnoise, ctime, quant, offset, gain, shift;
    double rate[SY_MAXCH];
    size_t nrate;
    long step_div;
    unsigned long long seed;
    char *gaps[SY_MAXLIST];
    size_t ngaps;
    char *units[SY_MAXLIST];
    size_t nunits;
} sy_opts;

/* Split a comma list (modifies s) into out[]; returns the count. */
static size_t split(char *s, char **out, size_t max)
{
    size_t n = 0;
    for (char *tok = strtok(s, ","); tok && n < max; tok = strtok(NULL, ","))
        out[n++] = tok;
    return n;
}

static const char *const list_names[] = {"--log", "--perturb-param", "--size", "--rate"};

/* One of the list options; *which is its index in list_names. */
static int list_opt(int argc, char **argv, int *i, const char **v, int *which)
{
    for (int k = 0; k < 4; k++) {
        int r = hl_cli_opt_value(argc, argv, i, list_names[k], v);
        if (r != 0) {
            *which = k;
            return r;
        }
    }
    return 0;
}

static int parse_args(int argc, char **argv, sy_opts *o, char **owned)
{
    memset(o, 0, sizeof *o);
    o->perturb_f = 0.1;
    o->noise = 0.005;
    o->cnoise = 0.003;
    o->ctime = 0.05;
    o->quant = 0.001;
    o->offset = 0.02;
    o->gain = 0.02;
    o->shift = 0.004;
    o->step_div = 4;
    o->seed = 1;
    size_t nown = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        int r, which = 0;
        double *dst = NULL;
        const char *dname = NULL;
        static const struct {
            const char *opt;
            size_t off;
        } nums[] = {
            {"--perturb", offsetof(sy_opts, perturb_f)}, {"--noise", offsetof(sy_opts, noise)},
            {"--colour-noise", offsetof(sy_opts, cnoise)},
            {"--colour-time", offsetof(sy_opts, ctime)}, {"--quant", offsetof(sy_opts, quant)},
            {"--offset", offsetof(sy_opts, offset)},     {"--gain", offsetof(sy_opts, gain)},
            {"--shift", offsetof(sy_opts, shift)},
        };
        if (hl_cli_is_help(a)) {
            hl_cmd_synth_help(stdout);
            return HL_EXIT_OK;
        }
        for (size_t k = 0; k < sizeof nums / sizeof nums[0] && !dst; k++) {
            r = hl_cli_opt_value(argc, argv, &i, nums[k].opt, &v);
            if (r < 0)
                return hl_cli_usage_error("synth", "%s needs a number", nums[k].opt);
            if (r > 0) {
                dst = (double *)(void *)((char *)o + nums[k].off);
                dname = nums[k].opt;
            }
        }
        if (dst) {
            if (!hl_cli_parse_double(v, dst) || *dst < 0)
                return hl_cli_usage_error("synth", "%s needs a number >= 0, got '%s'", dname, v);
            continue;
        }
        char *copy = NULL;
        if ((r = hl_cli_opt_value(argc, argv, &i, "-o", &v)) != 0) {
            if (r < 0)
                return hl_cli_usage_error("synth", "-o needs a file");
            o->out = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--effect", &v)) != 0) {
            if (r < 0)
                return hl_cli_usage_error("synth", "--effect needs an effect id");
            o->effect = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--truth", &v)) != 0) {
            if (r < 0)
                return hl_cli_usage_error("synth", "--truth needs a file");
            o->truth = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--set", &v)) != 0) {
            if (r < 0 || o->nsets >= SY_MAXLIST)
                return hl_cli_usage_error("synth", "--set needs NAME=VALUE");
            o->sets[o->nsets++] = (char *)v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--gap", &v)) != 0) {
            if (r < 0 || o->ngaps >= SY_MAXLIST)
                return hl_cli_usage_error("synth", "--gap needs VAR:T0:T1");
            o->gaps[o->ngaps++] = (char *)v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--unit", &v)) != 0) {
            if (r < 0 || o->nunits >= SY_MAXLIST || !strchr(v, '='))
                return hl_cli_usage_error("synth", "--unit needs VAR=UNIT");
            o->units[o->nunits++] = (char *)v;
        } else if ((r = list_opt(argc, argv, &i, &v, &which)) != 0) {
            if (r < 0)
                return hl_cli_usage_error("synth", "%s needs a list", a);
            copy = strdup(v);
            if (!copy || nown >= 8) {
                free(copy);
                return HL_EXIT_FAILED;
            }
            owned[nown++] = copy;
            if (which == 0) {
                o->nlogs = split(copy, o->logs, SY_MAXCH);
            } else if (which == 1) {
                o->nperturb = split(copy, o->perturb, SY_MAXLIST);
            } else {
                char *items[SY_MAXCH];
                size_t n = split(copy, items, SY_MAXCH);
                int is_size = which == 2;
                for (size_t k = 0; k < n; k++) {
                    double x;
                    if (!hl_cli_parse_double(items[k], &x) || (!is_size && x <= 0))
                        return hl_cli_usage_error("synth", "%s: bad number '%s'",
                                                  list_names[which], items[k]);
                    if (is_size && k < HL_EFFECT_MAXPAR)
                        o->size[o->nsize++] = x;
                    else if (!is_size)
                        o->rate[o->nrate++] = x;
                }
            }
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--step-div", &v)) != 0) {
            if (r < 0 || !hl_cli_parse_long(v, &o->step_div) || o->step_div < 1 ||
                o->step_div > 1000)
                return hl_cli_usage_error("synth", "--step-div needs a whole number 1..1000");
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--seed", &v)) != 0) {
            long s;
            if (r < 0 || !hl_cli_parse_long(v, &s) || s < 0)
                return hl_cli_usage_error("synth", "--seed needs a whole number >= 0");
            o->seed = (unsigned long long)s;
        } else if (a[0] == '-' && a[1] != '\0') {
            return hl_cli_usage_error("synth", "unknown option '%s'", a);
        } else if (!o->model) {
            o->model = a;
        } else {
            return hl_cli_usage_error("synth", "unexpected argument '%s'", a);
        }
    }
    if (!o->model)
        return hl_cli_usage_error("synth", "expected MODEL");
    if (!o->out)
        return hl_cli_usage_error("synth", "-o FILE is required");
    return -1;
}

/* Pick the effect edit: the component given or the first one the effect applies to; the
 * size given or drawn in the test range. */
static hl_status pick_edit(const hl_registry *reg, const sy_opts *o, unsigned long long *rs,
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
    hl_status s = hl_dx_load(reg, o->model, o->sets, o->nsets, NULL, 0, d, &m);
    if (s != HL_OK)
        return s;
    hl_run_opts ro = hl_cli_run_opts();
    s = hl_model_init(m, &ro);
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
        double nominal = 1;
        if (e->par[j].rel) {
            char pn[320];
            snprintf(pn, sizeof pn, "%s.%s", ed->comp, e->set[0].param);
            for (size_t q = 0; q < hl_model_nparams(m); q++)
                if (strcmp(hl_model_param_name(m, q), pn) == 0)
                    nominal = hl_model_param_value(m, q);
        }
        double u = hl_dx_uniform(rs);
        double lo = e->par[j].synth_lo, hi = e->par[j].synth_hi;
        double th = e->par[j].log ? lo * pow(hi / lo, u) : lo + u * (hi - lo);
        if (e->par[j].rel)
            th *= nominal;
        ed->theta[j] = j < o->nsize ? o->size[j] : th;
    }
    hl_model_destroy(m);
    return s;
}

typedef struct sy_chan {
    const char *var;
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

static int in_gap(const sy_opts *o, const char *var, double t)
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

static hl_status write_csv(const sy_opts *o, sy_chan *ch, size_t nch, hl_diag *d)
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
    hl_status s = hl_out_open(&f, o->out, d);
    if (s != HL_OK) {
        free(all);
        return s;
    }
    fputs("time", f.f);
    for (size_t c = 0; c < nch; c++)
        fprintf(f.f, ",%s", ch[c].var);
    fputs("\ns", f.f);
    for (size_t c = 0; c < nch; c++)
        fprintf(f.f, ",%s", ch[c].unit);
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

static hl_status write_truth(const sy_opts *o, const hl_dx_edit *ed, int have_edit,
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
    hl_status s = hl_out_open(&f, o->truth, d);
    if (s == HL_OK) {
        fputs(text, f.f);
        fputc('\n', f.f);
        s = hl_out_commit(&f, d);
    }
    free(text);
    return s;
}

static hl_status synth(const hl_registry *reg, sy_opts *o, hl_diag *d)
{
    unsigned long long rs = o->seed * 0xD1B54A32D192ED03ULL + 12345;
    hl_dx_edit ed;
    memset(&ed, 0, sizeof ed);
    hl_status s = HL_OK;
    if (o->effect && (s = pick_edit(reg, o, &rs, &ed, d)) != HL_OK)
        return s;
    /* nominal values of the perturbed parameters */
    hl_model *m = NULL;
    if ((s = hl_dx_load(reg, o->model, o->sets, o->nsets, NULL, 0, d, &m)) != HL_OK)
        return s;
    hl_run_opts ro = hl_cli_run_opts();
    if ((s = hl_model_init(m, &ro)) != HL_OK) {
        hl_model_destroy(m);
        return s;
    }
    char pset[SY_MAXLIST][384];
    char *allsets[2 * SY_MAXLIST];
    size_t nall = 0;
    double pfac[SY_MAXLIST];
    for (size_t i = 0; i < o->nsets; i++)
        allsets[nall++] = o->sets[i];
    for (size_t i = 0; i < o->nperturb; i++) {
        long k = -1;
        for (size_t q = 0; q < hl_model_nparams(m) && k < 0; q++)
            if (strcmp(hl_model_param_name(m, q), o->perturb[i]) == 0)
                k = (long)q;
        if (k < 0) {
            hl_model_destroy(m);
            return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                                 "--perturb-param: the model has no parameter '%s'",
                                 o->perturb[i]);
        }
        pfac[i] = 1 + o->perturb_f * (2 * hl_dx_uniform(&rs) - 1);
        snprintf(pset[i], sizeof pset[i], "%s=%.17g", o->perturb[i],
                 pfac[i] * hl_model_param_value(m, (size_t)k));
        allsets[nall++] = pset[i];
    }
    size_t nlogs = o->nlogs;
    char *logs[SY_MAXCH];
    for (size_t i = 0; i < nlogs; i++)
        logs[i] = o->logs[i];
    if (nlogs == 0)
        for (size_t i = 0; i < hl_model_nlogdefs(m) && nlogs < SY_MAXCH; i++)
            logs[nlogs++] = hl_model_logdef(m, i)->var;
    /* copied before the model goes: the <log> names live in it */
    char logcopy[SY_MAXCH][256];
    for (size_t i = 0; i < nlogs; i++)
        snprintf(logcopy[i], sizeof logcopy[i], "%s", logs[i]);
    hl_model_destroy(m);
    m = NULL;
    if (nlogs == 0)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "nothing to measure: give --log VAR,... or <log> in the model");

    /* the "true" run, on a finer step */
    s = hl_dx_load(reg, o->model, allsets, nall, o->effect ? &ed : NULL, o->effect ? 1 : 0, d,
                   &m);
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
            s = hl_model_init(m, &ro);
        if (s == HL_OK)
            s = hl_model_run(m);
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
            if (in_gap(o, q->var, t))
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

int hl_cmd_synth(int argc, char **argv)
{
    sy_opts o;
    char *owned[8] = {0};
    int rc = parse_args(argc, argv, &o, owned);
    if (rc < 0) {
        hl_diag *d = hl_diag_create();
        hl_registry *reg = NULL;
        hl_status s = hl_cli_registry(&reg, d);
        if (s == HL_OK) {
            /* the first load brings in the plug-ins the netlist names */
            hl_model *first = NULL;
            s = hl_cli_load_model_plugins(reg, o.model, d, &first);
            hl_model_destroy(first);
        }
        if (s == HL_OK)
            s = synth(reg, &o, d);
        if (s != HL_OK) {
            for (size_t i = 0; i < hl_diag_count(d); i++)
                if (hl_diag_get(d, i)->level != HL_LEVEL_INFO)
                    hl_cli_print_msg(hl_diag_get(d, i), stderr);
            rc = hl_status_exit_code(s);
            if (rc == 0)
                rc = HL_EXIT_FAILED;
        } else {
            rc = HL_EXIT_OK;
        }
        hl_registry_destroy(reg);
        hl_diag_destroy(d);
    }
    for (int i = 0; i < 8; i++)
        free(owned[i]);
    return rc;
}
