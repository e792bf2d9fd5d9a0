/* hoplite diagnose — models, simulations, residuals, alignment (engine.h).
 * The loop itself (screening, fitting, selection) is in loop.c, the report in report.c. */
#include "engine_priv.h"

#include <hoplite/alloc.h>
#include <hoplite/hmf.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>


/* ----------------------------------------------------------------------- random ---- */

unsigned long long hl_dx_rand(unsigned long long *state)
{
    /* splitmix64 (Steele, Lea, Flood 2014) */
    unsigned long long z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double hl_dx_uniform(unsigned long long *state)
{
    return (double)(hl_dx_rand(state) >> 11) * (1.0 / 9007199254740992.0);
}

double hl_dx_normal(unsigned long long *state)
{
    double u1 = hl_dx_uniform(state), u2 = hl_dx_uniform(state);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

/* ---------------------------------------------------------------------- models ---- */

hl_status hl_dx_load(hl_job *job, const hl_override *extra, size_t nextra,
                     const hl_dx_edit *edits, size_t nedits, hl_diag *d, hl_model **out)
{
    *out = NULL;
    hl_model *m = NULL;
    hl_status s = hl_job_load(job, extra, nextra, d, &m, NULL);
    if (s != HL_OK)
        return s;
    for (size_t i = 0; i < nedits; i++)
        if ((s = hl_effect_apply(m, edits[i].e, edits[i].comp, edits[i].theta, d)) != HL_OK) {
            hl_model_destroy(m);
            return s;
        }
    *out = m;
    return HL_OK;
}

static hl_status walk(const hl_registry *reg, const hl_def_system *s, const char *prefix,
                      hl_dx_comp **out, size_t *n, size_t *cap)
{
    for (size_t i = 0; i < s->ncomps; i++) {
        const hl_def_comp *c = s->comps[i];
        char full[256];
        snprintf(full, sizeof full, "%s%s%s", prefix, prefix[0] ? "." : "", c->name);
        if (c->sub) {
            hl_status st = walk(reg, c->sub, full, out, n, cap);
            if (st != HL_OK)
                return st;
            continue;
        }
        if (*n == *cap) {
            size_t nc = *cap ? 2 * *cap : 32;
            hl_dx_comp *p = realloc(*out, nc * sizeof *p);
            if (!p)
                return HL_ERR_NOMEM;
            *out = p;
            *cap = nc;
        }
        hl_dx_comp *dc = &(*out)[(*n)++];
        snprintf(dc->name, sizeof dc->name, "%s", full);
        dc->type = hl_registry_find(reg, c->type);
        if (!dc->type)
            (*n)--;
    }
    return HL_OK;
}

hl_status hl_dx_components(hl_model *m, hl_dx_comp **out, size_t *n)
{
    size_t cap = 0;
    *out = NULL;
    *n = 0;
    hl_status s = walk(hl_model_registry(m), hl_model_root(m), "", out, n, &cap);
    if (s != HL_OK) {
        free(*out);
        *out = NULL;
        *n = 0;
    }
    return s;
}

hl_dx_opts hl_dx_opts_default(void)
{
    hl_dx_opts o;
    memset(&o, 0, sizeof o);
    o.jobs = 1;
    o.seed = 1;
    o.budget = 60;
    o.nfit = 4;
    o.starts = 3;
    o.max_rounds = 3;
    o.max_delay = -1;
    o.tolerance = 0.01;
    return o;
}

/* ------------------------------------------------------------------------ bind ---- */

typedef struct bind_ctx {
    hl_model *all;   /* initialised with its own logs: lists the variables */
    hl_model *units; /* initialised logging the channels: gives their units */
} bind_ctx;

static const char *unit_of(void *vctx, const char *var)
{
    bind_ctx *b = vctx;
    int known = 0;
    for (size_t i = 0; i < hl_model_nvariables(b->all) && !known; i++)
        known = strcmp(hl_model_variable_name(b->all, i), var) == 0;
    if (!known)
        return NULL;
    long k = b->units ? hl_results_find(b->units, var) : -1;
    return k >= 0 ? hl_results_unit(b->units, (size_t)k) : "";
}

/* Columns named the way Hopsan names its variables ("Comp#Port#Var", no units row) of an
 * imported model: resolved to hoplite names by the importer's resolver (the one `hoplite
 * validate` uses), a unit given by Hopsan's variable name where the file gives none. */
static hl_status resolve_hopsan(hl_measured *meas, const hl_hmf_info *info, hl_diag *d)
{
    hl_status first = HL_OK;
    hl_diag *why = hl_diag_create();
    if (!why)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < meas->nch; i++) {
        hl_channel *c = &meas->ch[i];
        const char *h2 = strrchr(c->var, '#');
        if (!h2)
            continue;
        char *name = NULL;
        hl_diag_clear(why);
        hl_status s = hl_hmf_resolve(info, c->var, &name, why);
        if (s != HL_OK) {
            const hl_msg *m = hl_diag_count(why) ? hl_diag_get(why, 0) : NULL;
            hl_where w = {meas->file, 1, NULL, c->column, NAN};
            s = hl_diag_error(d, s, w, "column '%s' names no variable of the model: %s",
                              c->column, m ? m->text : hl_status_text(s));
            if (first == HL_OK)
                first = s;
            continue;
        }
        const char *unit = hl_hmf_var_unit(h2 + 1);
        if (!c->unit[0] && unit) {
            char *u = hl_strdup(unit);
            if (!u) {
                free(name);
                first = HL_ERR_NOMEM;
                break;
            }
            free(c->unit);
            c->unit = u;
        }
        free(c->var);
        c->var = name;
    }
    hl_diag_destroy(why);
    return first;
}

hl_status hl_dx_bind(hl_measured *meas, const hl_dx_opts *o, hl_diag *d)
{
    bind_ctx b = {NULL, NULL};
    const hl_registry *reg = hl_job_registry(o->job);
    hl_hmf_info *info = NULL;
    hl_status s = hl_job_load(o->job, NULL, 0, d, &b.all, &info);
    if (s == HL_OK)
        s = hl_job_init(o->job, b.all);
    if (s == HL_OK && info)
        s = resolve_hopsan(meas, info, d);
    hl_hmf_info_free(info);
    if (s != HL_OK) {
        hl_model_destroy(b.all);
        return s;
    }
    /* a second copy logging the known channel variables, for their units */
    hl_diag *quiet = hl_diag_create();
    if (hl_dx_load(o->job, NULL, 0, NULL, 0, quiet, &b.units) == HL_OK) {
        hl_model_clear_logs(b.units);
        hl_where w = {meas->file, 1, NULL, NULL, NAN};
        for (size_t i = 0; i < meas->nch; i++) {
            int known = 0;
            for (size_t k = 0; k < hl_model_nvariables(b.all) && !known; k++)
                known = strcmp(hl_model_variable_name(b.all, k), meas->ch[i].var) == 0;
            if (known)
                hl_def_add_log(b.units, meas->ch[i].var, w);
        }
        if (hl_job_init(o->job, b.units) != HL_OK) {
            hl_model_destroy(b.units);
            b.units = NULL;
        }
    }
    hl_diag_destroy(quiet);
    s = hl_measured_bind(meas, reg, unit_of, &b, d);
    hl_model_destroy(b.units);
    hl_model_destroy(b.all);
    return s;
}

/* ----------------------------------------------------------------- simulations ---- */

hl_status dx_simulate(dx_ctx *x, const hl_dx_edit *cand, double *out)
{
    hl_diag *d = hl_diag_create();
    if (!d)
        return HL_ERR_NOMEM;
    x->nsims++;
    hl_dx_edit edits[9];
    size_t ne = 0;
    for (size_t i = 0; i < x->nacc && ne < 8; i++)
        if (!x->acc_off[i])
            edits[ne++] = x->acc[i];
    if (cand)
        edits[ne++] = *cand;
    hl_model *m = NULL;
    hl_status s = hl_dx_load(x->o.job, NULL, 0, edits, ne, d, &m);
    if (s == HL_OK) {
        hl_model_clear_logs(m);
        hl_where w = {"diagnose", 0, NULL, NULL, NAN};
        for (size_t c = 0; c < x->nch && s == HL_OK; c++)
            s = hl_def_add_log(m, x->ch[c].mc->var, w);
        for (size_t r = 0; r < x->nreg && s == HL_OK; r++)
            s = hl_def_add_log(m, x->reg_var[r], w);
        hl_sim_settings *set = hl_model_settings(m);
        set->samples = (long)x->ngrid;
        hl_run_opts ro = hl_job_run_opts(x->o.job);
        ro.threads = 1;
        if (s == HL_OK)
            s = hl_model_init(m, &ro);
        if (s == HL_OK)
            s = hl_job_run(m, NULL, NULL);
    }
    if (s == HL_OK && hl_results_nsamples(m) != x->ngrid)
        s = HL_ERR_INTERNAL;
    if (s == HL_OK) {
        size_t nv = x->nch + x->nreg;
        for (size_t v = 0; v < nv; v++) {
            const char *name = v < x->nch ? x->ch[v].mc->var : x->reg_var[v - x->nch];
            long k = hl_results_find(m, name);
            if (k < 0) {
                s = HL_ERR_INTERNAL;
                break;
            }
            const double *vals = hl_results_values(m, (size_t)k);
            for (size_t i = 0; i < x->ngrid; i++) {
                out[v * x->ngrid + i] = vals[i];
                if (!isfinite(vals[i]))
                    s = HL_ERR_NUMERIC;
            }
        }
    }
    if (s != HL_OK && x->d && x->first_fail_logged == 0 && cand == NULL) {
        hl_diag_append(x->d, d);
        x->first_fail_logged = 1;
    }
    hl_model_destroy(m);
    hl_diag_destroy(d);
    return s;
}

/* ------------------------------------------------------------------- residuals ---- */

static double align(dx_ctx *x, const double *sim);

/* Offset and gain of one channel: y ~ g*s + o by least squares on the training samples,
 * with a ridge towards g = 1 (weight 1 % of the signal's own variation) so that a channel
 * that barely moves does not get an arbitrary gain. */
/* Sensor gain and offset, measured y ~ g*sim + o, by least squares over the points that are
 * ok and not held out, with a small ridge towards g = 1 and g limited to 0.5 .. 2. */
static void fit_line(const double *sim, const double *y, const unsigned char *ok,
                     const unsigned char *held, size_t n, double *g, double *o)
{
    double ns = 0, ms = 0, my = 0;
    for (size_t i = 0; i < n; i++)
        if (ok[i] && !held[i]) {
            ns += 1;
            ms += sim[i];
            my += y[i];
        }
    if (ns < 2) {
        *g = 1;
        *o = 0;
        return;
    }
    ms /= ns;
    my /= ns;
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; i++)
        if (ok[i] && !held[i]) {
            sxx += (sim[i] - ms) * (sim[i] - ms);
            sxy += (sim[i] - ms) * (y[i] - my);
        }
    double lam = 0.01 * sxx + 1e-300;
    double gg = (sxy + lam) / (sxx + lam);
    if (gg < 0.5)
        gg = 0.5;
    if (gg > 2.0)
        gg = 2.0;
    *g = gg;
    *o = my - gg * ms;
}

static void fit_nuisance(const dx_chan *c, const double *sim, size_t n, double *g, double *o)
{
    fit_line(sim, c->y, c->ok, c->held, n, g, o);
}

/* One weighted residual r (a sample's or a feature's) into the sums of ev: held out or
 * training (then also into rvec and the noise floor, what white noise of the channel's
 * noise would leave). */
static void add_residual(dx_eval *ev, const dx_chan *ch, double r, int held, double *rvec,
                         size_t *nr)
{
    if (held) {
        ev->j_held += r * r;
        ev->n_held += 1;
        return;
    }
    ev->j_train += r * r;
    ev->n_train += 1;
    ev->j_floor += (ch->noise / ch->sigma) * (ch->noise / ch->sigma);
    if (rvec)
        rvec[(*nr)++] = r;
}

/* The comparison in features that survive phase drift (docs/effects.md, "Features"): per
 * channel and per block of the run (the DX_NBLOCK blocks of the hold-out), the mean (the
 * level of the hold or operating regime), the standard deviation (the envelope of an
 * oscillation) and the RMS of the first differences (with the standard deviation, the mean
 * frequency: for A*sin(w*t) sampled at dt it is about A*w*dt/sqrt(2)). Measured spreads
 * have the white noise's share removed (var - noise^2, var - 2*noise^2). Each feature is
 * weighted by its standard error under white noise of the channel's sigma: sigma/sqrt(n),
 * sigma/sqrt(2n), sigma/sqrt(n) for n samples in the block. The sensor gain and offset are
 * fitted on the block means. Blocks held out are those of the samples' hold-out. */
static void evaluate_features(dx_ctx *x, const double *sim, dx_eval *ev, double *rvec)
{
    size_t nr = 0;
    for (size_t c = 0; c < x->nch; c++) {
        const dx_chan *ch = &x->ch[c];
        const double *s = sim + c * x->ngrid;
        double n[DX_NBLOCK], my[DX_NBLOCK], ms[DX_NBLOCK], vy[DX_NBLOCK], vs[DX_NBLOCK],
            dy[DX_NBLOCK], ds[DX_NBLOCK], nd[DX_NBLOCK];
        unsigned char have[DX_NBLOCK], held[DX_NBLOCK];
        memset(n, 0, sizeof n);
        memset(my, 0, sizeof my);
        memset(ms, 0, sizeof ms);
        memset(vy, 0, sizeof vy);
        memset(vs, 0, sizeof vs);
        memset(dy, 0, sizeof dy);
        memset(ds, 0, sizeof ds);
        memset(nd, 0, sizeof nd);
        memset(held, 0, sizeof held);
        for (size_t i = 0; i < x->ngrid; i++) {
            size_t b = i * DX_NBLOCK / x->ngrid;
            held[b] = ch->held[i];
            if (!ch->ok[i])
                continue;
            n[b] += 1;
            my[b] += ch->y[i];
            ms[b] += s[i];
            if (i > 0 && ch->ok[i - 1] && (i - 1) * DX_NBLOCK / x->ngrid == b) {
                double a = ch->y[i] - ch->y[i - 1], e = s[i] - s[i - 1];
                dy[b] += a * a;
                ds[b] += e * e;
                nd[b] += 1;
            }
        }
        for (size_t b = 0; b < DX_NBLOCK; b++) {
            have[b] = n[b] >= 4 && nd[b] >= 3;
            if (n[b] > 0) {
                my[b] /= n[b];
                ms[b] /= n[b];
            }
        }
        for (size_t i = 0; i < x->ngrid; i++) {
            size_t b = i * DX_NBLOCK / x->ngrid;
            if (!ch->ok[i])
                continue;
            vy[b] += (ch->y[i] - my[b]) * (ch->y[i] - my[b]);
            vs[b] += (s[i] - ms[b]) * (s[i] - ms[b]);
        }
        double g, o;
        fit_line(ms, my, have, held, DX_NBLOCK, &g, &o);
        ev->gain[c] = g;
        ev->offset[c] = o;
        double nz2 = ch->noise * ch->noise, ss = 0, cnt = 0;
        for (size_t b = 0; b < DX_NBLOCK; b++) {
            if (!have[b])
                continue;
            double sdy = sqrt(fmax(vy[b] / (n[b] - 1) - nz2, 0));
            double sds = fabs(g) * sqrt(vs[b] / (n[b] - 1));
            double rdy = sqrt(fmax(dy[b] / nd[b] - 2 * nz2, 0));
            double rds = fabs(g) * sqrt(ds[b] / nd[b]);
            double f[3] = {my[b] - (g * ms[b] + o), sdy - sds, rdy - rds};
            double se[3] = {ch->sigma / sqrt(n[b]), ch->sigma / sqrt(2 * n[b]),
                            ch->sigma / sqrt(nd[b])};
            for (int k = 0; k < 3; k++) {
                double r = f[k] / se[k];
                ss += f[k] * f[k];
                cnt += 1;
                add_residual(ev, ch, r, held[b], rvec, &nr);
            }
        }
        ev->nrmse[c] = cnt > 0 ? sqrt(ss / cnt) / ch->range : 0;
        ev->neff += cnt;
    }
}

void dx_evaluate(dx_ctx *x, const double *sim, dx_eval *ev, double *rvec)
{
    memset(ev, 0, sizeof *ev);
    ev->delay = align(x, sim);
    size_t nr = 0;
    if (x->features)
        evaluate_features(x, sim, ev, rvec);
    for (size_t c = 0; c < x->nch && !x->features; c++) {
        const dx_chan *ch = &x->ch[c];
        const double *s = sim + c * x->ngrid;
        double g, o;
        fit_nuisance(ch, s, x->ngrid, &g, &o);
        ev->gain[c] = g;
        ev->offset[c] = o;
        double ss = 0, cnt = 0, prev = 0, r0 = 0, r1 = 0;
        int have_prev = 0;
        for (size_t i = 0; i < x->ngrid; i++) {
            if (!ch->ok[i]) {
                have_prev = 0;
                continue;
            }
            double r = (ch->y[i] - (g * s[i] + o)) / ch->sigma;
            ss += r * r * ch->sigma * ch->sigma;
            cnt += 1;
            add_residual(ev, ch, r, ch->held[i], rvec, &nr);
            if (have_prev) {
                r0 += prev * prev;
                r1 += prev * r;
            }
            prev = r;
            have_prev = 1;
        }
        ev->nrmse[c] = cnt > 0 ? sqrt(ss / cnt) / ch->range : 0;
        /* lag-1 autocorrelation of the residual: effective samples n(1-rho)/(1+rho)
         * (the AR(1) variance-inflation factor, e.g. Bayley & Hammersley 1946) */
        double rho = r0 > 0 ? r1 / r0 : 0;
        if (rho < 0)
            rho = 0;
        if (rho > 0.999)
            rho = 0.999;
        double ne = cnt * (1 - rho) / (1 + rho);
        ev->neff += ne < 5 ? 5 : ne;
    }
    ev->j_all = ev->j_train + ev->j_held;
    double sum = 0;
    for (size_t c = 0; c < x->nch; c++)
        sum += ev->nrmse[c];
    ev->gap = x->nch ? sum / (double)x->nch : 0;
    ev->ok = 1;
}

/* How much of the sample-by-sample residual of simulation sim is phase: the fraction of
 * the weighted residual above the noise floor that goes away when each block of the run
 * may take its own time shift (any of the lags searched) instead of the one global delay.
 * A model that hunts in a limit cycle, or drifts in phase against the data, scores near 1;
 * a level, gain or shape error near 0. Fills *excess with the residual's weighted mean
 * square per sample (about 1 when only the noise remains). */
double dx_phase_share(dx_ctx *x, const double *sim, double *excess)
{
    dx_eval ev;
    dx_evaluate(x, sim, &ev, NULL);
    double jg = 0, jl = 0, n = 0;
    for (size_t c = 0; c < x->nch; c++) {
        const dx_chan *ch = &x->ch[c];
        const double *s = sim + c * x->ngrid;
        double g = ev.gain[c], o = ev.offset[c];
        for (size_t b = 0; b < DX_NBLOCK; b++) {
            size_t i0 = b * x->ngrid / DX_NBLOCK, i1 = (b + 1) * x->ngrid / DX_NBLOCK;
            double bg = 0, cnt = 0;
            for (size_t i = i0; i < i1; i++)
                if (ch->ok[i]) {
                    double r = (ch->y[i] - (g * s[i] + o)) / ch->sigma;
                    bg += r * r;
                    cnt += 1;
                }
            double best = bg;
            for (size_t k = 0; k < x->nlag; k++) {
                const double *y = ch->ylag + k * x->ngrid;
                const unsigned char *ok = ch->oklag + k * x->ngrid;
                double bl = 0, cl = 0;
                for (size_t i = i0; i < i1; i++)
                    if (ok[i]) {
                        double r = (y[i] - (g * s[i] + o)) / ch->sigma;
                        bl += r * r;
                        cl += 1;
                    }
                if (cl >= 0.9 * cnt && cl > 0 && bl * cnt / cl < best)
                    best = bl * cnt / cl;
            }
            jg += bg;
            jl += best;
            n += cnt;
        }
    }
    *excess = n > 0 ? jg / n : 0;
    {
        int keep = x->features;
        x->features = 1;
        dx_eval fe;
        dx_evaluate(x, sim, &fe, NULL);
        x->features = keep;
        double qf = fe.n_train > 0 ? fe.j_train / fe.n_train : 0;
        double qs = ev.n_train > 0 ? ev.j_train / ev.n_train : 0;
        x->feature_ratio = qs > 0 ? qf / qs : 0;
    }
    double floor_j = n; /* white noise of the channel's sigma: one per sample */
    return jg > floor_j ? (jg - (jl > floor_j ? jl : floor_j)) / (jg - floor_j) : 0;
}

/* ------------------------------------------------------------------- alignment ---- */

hl_status dx_prepare_lags(dx_ctx *x)
{
    double dt = x->ngrid > 1 ? (x->grid[x->ngrid - 1] - x->grid[0]) / (double)(x->ngrid - 1) : 0;
    long nl = dt > 0 ? (long)ceil(x->max_delay / dt - 1e-9) : 0;
    if (nl > 200)
        nl = 200;
    if (nl < 0)
        nl = 0;
    x->lag0 = nl;
    x->nlag = (size_t)(2 * nl + 1);
    x->lag_dt = nl > 0 ? x->max_delay / (double)nl : 0;
    for (size_t c = 0; c < x->nch; c++) {
        dx_chan *ch = &x->ch[c];
        ch->ylag = malloc(x->nlag * x->ngrid * sizeof *ch->ylag);
        ch->oklag = malloc(x->nlag * x->ngrid);
        if (!ch->ylag || !ch->oklag)
            return HL_ERR_NOMEM;
        for (size_t k = 0; k < x->nlag; k++) {
            double tau = ((double)k - (double)nl) * x->lag_dt;
            for (size_t i = 0; i < x->ngrid; i++) {
                double v = 0;
                int ok = hl_channel_at(ch->mc, x->grid[i] + tau, &v);
                ch->oklag[k * x->ngrid + i] = (unsigned char)ok;
                ch->ylag[k * x->ngrid + i] = ok ? v : 0;
            }
        }
    }
    return HL_OK;
}

/* Sum over channels of the normalised cross-correlation (Pearson) of the first differences
 * of measured and simulated at lag k: differences align the transients (valve edges), so
 * that a level error of the model does not pull the estimate. */
static double xcorr_lag(const dx_ctx *x, const double *sim, size_t k)
{
    double total = 0;
    for (size_t c = 0; c < x->nch; c++) {
        const dx_chan *ch = &x->ch[c];
        const double *y = ch->ylag + k * x->ngrid;
        const unsigned char *ok = ch->oklag + k * x->ngrid;
        const double *s = sim + c * x->ngrid;
        double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
        for (size_t i = 1; i < x->ngrid; i++) {
            if (!ok[i] || !ok[i - 1])
                continue;
            double a = y[i] - y[i - 1], b = s[i] - s[i - 1];
            n += 1;
            sa += a;
            sb += b;
            saa += a * a;
            sbb += b * b;
            sab += a * b;
        }
        if (n < 3)
            continue;
        double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
        if (va > 0 && vb > 0)
            total += cab / sqrt(va * vb);
    }
    return total;
}

/* Align: the time shift of the measurement against this simulation (the sensors report
 * what happened tau earlier: y(t) = meas(t + tau)), at the lag of the highest
 * cross-correlation refined by a parabola through its neighbours; fills ch->y and ch->ok. */
static double align(dx_ctx *x, const double *sim)
{
    size_t bk = (size_t)x->lag0;
    double frac = 0;
    if (x->lag_fixed) {
        /* keep the alignment of an earlier evaluation (Jacobians: same samples) */
        bk = x->fixed_bk;
        frac = x->fixed_frac;
    } else if (x->nlag > 1) {
        double best = -HUGE_VAL, prev = 0, next = 0;
        double *sc = malloc(x->nlag * sizeof *sc);
        for (size_t k = 0; k < x->nlag && sc; k++) {
            sc[k] = xcorr_lag(x, sim, k);
            if (sc[k] > best) {
                best = sc[k];
                bk = k;
            }
        }
        if (sc && bk > 0 && bk + 1 < x->nlag) {
            prev = sc[bk - 1];
            next = sc[bk + 1];
            double den = prev - 2 * best + next;
            if (den < 0)
                frac = 0.5 * (prev - next) / den;
            if (frac > 0.5)
                frac = 0.5;
            if (frac < -0.5)
                frac = -0.5;
        }
        free(sc);
    }
    size_t k2 = frac >= 0 ? bk + 1 : bk - 1;
    double w = fabs(frac);
    if (k2 >= x->nlag) {
        k2 = bk;
        w = 0;
    }
    for (size_t c = 0; c < x->nch; c++) {
        dx_chan *ch = &x->ch[c];
        const double *y1 = ch->ylag + bk * x->ngrid, *y2 = ch->ylag + k2 * x->ngrid;
        const unsigned char *o1 = ch->oklag + bk * x->ngrid, *o2 = ch->oklag + k2 * x->ngrid;
        for (size_t i = 0; i < x->ngrid; i++) {
            ch->ok[i] = (unsigned char)(o1[i] && o2[i]);
            ch->y[i] = (1 - w) * y1[i] + w * y2[i];
        }
    }
    x->fixed_bk = bk;
    x->fixed_frac = frac;
    return ((double)bk + frac - (double)x->lag0) * x->lag_dt;
}

/* Noise scale of a channel from its own samples: 1.4826*MAD of second differences / sqrt(6)
 * (white noise of sigma gives second differences of sigma*sqrt(6)). */
static int cmp_d(const void *a, const void *b)
{
    double p = *(const double *)a, q = *(const double *)b;
    return (p > q) - (p < q);
}

double dx_noise_sigma(const hl_channel *c)
{
    if (c->n < 5)
        return 0;
    size_t n = c->n - 2;
    double *d2 = malloc(n * sizeof *d2);
    if (!d2)
        return 0;
    for (size_t i = 0; i < n; i++)
        d2[i] = fabs(c->v[i + 2] - 2 * c->v[i + 1] + c->v[i]);
    qsort(d2, n, sizeof *d2, cmp_d);
    double mad = d2[n / 2];
    free(d2);
    return 1.4826 * mad / sqrt(6.0);
}
