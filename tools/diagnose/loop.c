/* hoplite diagnose — the loop: baseline, residual features by regime, screening, fitting
 * (NLopt), selection by BIC on the effective number of samples confirmed on held-out data,
 * identifiability from the Jacobian, rounds, and the final still-needed check.
 * The decision thresholds are documented in docs/effects.md, "How diagnose decides". */
#include "engine_priv.h"

#include <math.h>
#include <nlopt.h>
#include <hoplite/alloc.h>
#include <hoplite/util.h>
#include <hoplite/workers.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


/* Strong evidence on the BIC scale (Kass & Raftery 1995: a difference above 10). */
static const double DBIC_MIN = 10.0;
/* Auto comparison: in features when the baseline's residual is more than noise (weighted
 * mean square per sample above PHASE_EXCESS) and the block features' weighted mean square
 * per feature is below FEATURE_RATIO * (samples per block) times the samples' per sample
 * (dx_phase_share; docs/effects.md, "Features": 1.85 and 3.3 on Hopsan's hunting Position
 * Servo, 11 to 46 on the test models, 8 to 13 on the Load Sensing System, with about 100
 * samples per block). */
static const double PHASE_EXCESS = 2.0, FEATURE_RATIO = 0.05;
/* Candidates within this BIC difference of the winner cannot be told apart ("X or Y"). */
static const double DBIC_AMBIG = 6.0;
/* The winner must lower the held-out residual by at least this fraction. */
static const double HELD_MIN_RED = 0.05;
/* ... and explain at least this fraction of the training residual above the noise floor;
 * otherwise it is only a partial fit of something else and is not named. */
static const double EXPLAIN_MIN = 0.75;
/* A channel whose final NRMSE exceeds this multiple of its noise NRMSE (and the
 * tolerance) is unexplained. */
static const double NOISE_MULT = 2.0;
/* ... and lower the mean gap (NRMSE) by at least this fraction: a change of the residual
 * that nobody would see in a plot is not named. */
static const double GAP_MIN_RED = 0.20;
/* Relative standard error and |correlation| above which a parameter is not identifiable. */
static const double SE_MAX = 0.25, CORR_MAX = 0.95;

/* --------------------------------------------------------------- worker processes ---- */

typedef int (*task_fn)(dx_ctx *x, void *arg, size_t i, double *out);

static void progress(const dx_ctx *x, const char *what, size_t done, size_t n)
{
    if (x->o.progress)
        x->o.progress(x->o.progress_ctx, what, done, n, x->nsims);
}

/* The tasks of one run_tasks call, for the worker pool. */
typedef struct task_set {
    dx_ctx *x;
    task_fn fn;
    void *arg;
    size_t nout;
    double *outs;
    unsigned char *done;
    size_t ndone, n;
    const char *what;
} task_set;

/* In the worker: task i's nout doubles, the last one its number of simulations. */
static int pool_task(void *ctx, size_t i, hl_task_out *out)
{
    task_set *t = ctx;
    double *buf = out->data;
    long before = t->x->nsims;
    memset(buf, 0, t->nout * sizeof *buf);
    t->fn(t->x, t->arg, i, buf);
    buf[t->nout - 1] = (double)(t->x->nsims - before);
    out->n = t->nout * sizeof *buf;
    return 0;
}

/* In this process: a task ended; take its result when it is whole. */
static void pool_end(void *ctx, const hl_task_end *e)
{
    task_set *t = ctx;
    if (!e->exited || e->code != 0 || e->nresult != t->nout * sizeof(double))
        return; /* run here afterwards */
    memcpy(t->outs + e->task * t->nout, e->result, e->nresult);
    t->x->nsims += (long)t->outs[e->task * t->nout + t->nout - 1];
    t->done[e->task] = 1;
    progress(t->x, t->what, ++t->ndone, t->n);
}

/* Run tasks 0..n-1 (each writing nout doubles) on `jobs` worker processes; task i always
 * runs with the same inputs, so results do not depend on the number of jobs. Simulations
 * done by workers are counted from out[nout-1] (each task reports its count there). A task
 * whose worker did not deliver (it crashed, or could not start) runs here. */
static void run_tasks(dx_ctx *x, task_fn fn, void *arg, size_t n, size_t nout, double *outs,
                      const char *what)
{
    int jobs = x->o.jobs < 1 ? 1 : x->o.jobs;
    unsigned char *done = jobs > 1 && n > 1 ? calloc(n, 1) : NULL;
    if (done) {
        task_set t = {x, fn, arg, nout, outs, done, 0, n, what};
        hl_workers w = {jobs, 0.0, 0.0, nout * sizeof(double), &t, NULL, pool_task, pool_end,
                        NULL, 0};
        (void)hl_workers_run(&w, n, NULL);
    }
    for (size_t i = 0; i < n; i++)
        if (!done || !done[i]) {
            long before = x->nsims;
            fn(x, arg, i, outs + i * nout);
            outs[i * nout + nout - 1] = (double)(x->nsims - before);
            if (!done)
                progress(x, what, i + 1, n);
        }
    free(done);
}

/* ------------------------------------------------------------------ candidates ---- */

static void cand_edit(const dx_cand *c, const double *u, hl_dx_edit *ed)
{
    ed->e = c->e;
    snprintf(ed->comp, sizeof ed->comp, "%s", c->comp);
    for (int j = 0; j < HL_EFFECT_MAXPAR; j++)
        ed->theta[j] = j < c->e->npar ? hl_effect_theta(c->e, j, u[j], c->nominal[j]) : 0;
}

/* J_train of the current model plus candidate c at u; HUGE_VAL when the run fails. */
static double eval_at(dx_ctx *x, const dx_cand *c, const double *u, double *sim, dx_eval *ev,
                      double *rvec)
{
    hl_dx_edit ed;
    cand_edit(c, u, &ed);
    if (dx_simulate(x, &ed, sim) != HL_OK) {
        if (ev)
            memset(ev, 0, sizeof *ev);
        return HUGE_VAL;
    }
    dx_eval e;
    dx_evaluate(x, sim, &e, rvec);
    if (ev)
        *ev = e;
    return e.j_train;
}

typedef struct screen_arg {
    dx_cand *cand;
    double j0;
} screen_arg;

/* Screening: the candidate at a few points of its range (a local sensitivity test that
 * also finds the side of the range the data want). out: red, u0, u1, -, nsims. */
static int screen_task(dx_ctx *x, void *varg, size_t i, double *out)
{
    screen_arg *a = varg;
    dx_cand *c = &a->cand[i];
    double *sim = malloc((x->nch + x->nreg) * x->ngrid * sizeof *sim);
    if (!sim)
        return -1;
    static const double probe2[5][2] = {{0.1, 0.1}, {0.5, 0.5}, {0.9, 0.9}, {0.1, 0.9},
                                        {0.9, 0.1}};
    /* one parameter is probed at 17 points, u = (k + 0.5)/17, in both comparisons: the
     * residual can change abruptly with a parameter, in features (a model that hunts) and
     * sample by sample too (Hopsan's Load Sensing System, issue 22: the pump line's
     * cavitation episodes flip with a 1 % change of the pump's leakage, and three probes
     * at u = 0.1, 0.5, 0.9 all land beside the narrow basins; docs/effects.md) */
    int np = c->e->npar == 1 ? 17 : 5;
    double best = HUGE_VAL, bu[2] = {0.5, 0.5};
    for (int k = 0; k < np; k++) {
        double u[2];
        if (c->e->npar == 1) {
            u[0] = (k + 0.5) / np;
            u[1] = 0;
        } else {
            u[0] = probe2[k][0];
            u[1] = probe2[k][1];
        }
        double j = eval_at(x, c, u, sim, NULL, NULL);
        if (j < best) {
            best = j;
            bu[0] = u[0];
            bu[1] = u[1];
        }
    }
    free(sim);
    out[0] = isfinite(best) ? 1.0 - best / a->j0 : -HUGE_VAL;
    out[1] = bu[0];
    out[2] = bu[1];
    out[3] = isfinite(best) ? 1 : 0;
    return 0;
}

typedef struct fit_data {
    dx_ctx *x;
    const dx_cand *c;
    double *sim;
    long evals, max_evals;
    double best, bestu[2];
    nlopt_opt opt;
} fit_data;

static double objective(unsigned n, const double *u, double *grad, void *vd)
{
    (void)grad;
    fit_data *f = vd;
    double uu[2] = {0, 0};
    for (unsigned k = 0; k < n && k < 2; k++)
        uu[k] = u[k];
    double j = eval_at(f->x, f->c, uu, f->sim, NULL, NULL);
    f->evals++;
    if (j < f->best) {
        f->best = j;
        f->bestu[0] = uu[0];
        f->bestu[1] = uu[1];
    }
    if (f->evals >= f->max_evals)
        nlopt_force_stop(f->opt);
    return isfinite(j) ? j : 1e300;
}

/* Invert a symmetric k x k matrix (k <= 2); returns 0 when singular. */
static int inv_sym(int k, const double *a, double *out)
{
    if (k == 1) {
        if (!(a[0] > 0))
            return 0;
        out[0] = 1.0 / a[0];
        return 1;
    }
    double det = a[0] * a[3] - a[1] * a[2];
    if (!(fabs(det) > 1e-12 * fabs(a[0] * a[3])) || det == 0)
        return 0;
    out[0] = a[3] / det;
    out[1] = -a[1] / det;
    out[2] = -a[2] / det;
    out[3] = a[0] / det;
    return 1;
}

enum { FIT_OUT_FIXED = 16 };

/* Fit a candidate: several starts of a bounded derivative-free local optimiser over u in
 * [0, 1]^k, then standard errors and correlation from the Jacobian of the weighted
 * residuals (Gauss-Newton covariance s^2 (J'J)^-1, inflated by n/n_eff for correlated
 * residuals). out: ok, u0, u1, th0, th1, se0, se1, corr, ident, j_train, j_held, neff,
 * n_train, n_held, gap, -, nrmse[nch]..., nsims. */
static int fit_task(dx_ctx *x, void *varg, size_t i, double *out)
{
    dx_cand *c = &((dx_cand *)varg)[i];
    int k = c->e->npar;
    size_t nsim = (x->nch + x->nreg) * x->ngrid;
    size_t nres = x->nch * x->ngrid;
    double *sim = malloc(nsim * sizeof *sim);
    double *r0 = malloc(nres * sizeof *r0);
    double *r1 = malloc(2 * nres * sizeof *r1);
    if (!sim || !r0 || !r1) {
        free(sim);
        free(r0);
        free(r1);
        return -1;
    }
    fit_data f = {x, c, sim, 0, 0, HUGE_VAL, {c->screen_u[0], c->screen_u[1]}, NULL};
    unsigned long long rs = x->o.seed * 0x9E3779B97F4A7C15ULL + (unsigned long long)i * 7919ULL;
    int starts = x->o.starts < 1 ? 1 : x->o.starts;
    long per = x->o.budget * k / starts;
    if (per < 4)
        per = 4;
    for (int s = 0; s < starts; s++) {
        double u[2], lb[2] = {0, 0}, ub[2] = {1, 1};
        for (int j = 0; j < k; j++)
            u[j] = s == 0 ? c->screen_u[j] : hl_dx_uniform(&rs);
        nlopt_opt opt = nlopt_create(k >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_COBYLA, (unsigned)k);
        if (!opt)
            break;
        f.opt = opt;
        f.max_evals = f.evals + per;
        nlopt_set_lower_bounds(opt, lb);
        nlopt_set_upper_bounds(opt, ub);
        nlopt_set_min_objective(opt, objective, &f);
        nlopt_set_xtol_abs1(opt, 1e-4);
        nlopt_set_ftol_rel(opt, 1e-7);
        nlopt_set_maxeval(opt, (int)per);
        double step[2] = {0.1, 0.1};
        nlopt_set_initial_step(opt, step);
        double fv;
        nlopt_optimize(opt, u, &fv);
        nlopt_destroy(opt);
    }
    memset(out, 0, (FIT_OUT_FIXED + x->nch) * sizeof *out);
    dx_eval ev;
    double jb = eval_at(x, c, f.bestu, sim, &ev, r0);
    if (!isfinite(jb)) {
        free(sim);
        free(r0);
        free(r1);
        return 0;
    }
    size_t nt = (size_t)ev.n_train;
    /* Jacobian in u by finite differences, h = 0.01 towards the interior */
    double jtj[4] = {0, 0, 0, 0};
    int jac_ok = 1;
    x->lag_fixed = 1;
    for (int j = 0; j < k && jac_ok; j++) {
        double uu[2] = {f.bestu[0], f.bestu[1]};
        double h = uu[j] > 0.5 ? -0.01 : 0.01;
        uu[j] += h;
        dx_eval e2;
        if (!isfinite(eval_at(x, c, uu, sim, &e2, r1 + (size_t)j * nres)) ||
            (size_t)e2.n_train != nt)
            jac_ok = 0;
        for (size_t q = 0; jac_ok && q < nt; q++)
            r1[(size_t)j * nres + q] = (r1[(size_t)j * nres + q] - r0[q]) / h;
    }
    x->lag_fixed = 0;
    double cov[4] = {0, 0, 0, 0};
    if (jac_ok) {
        for (int a = 0; a < k; a++)
            for (int b = 0; b < k; b++) {
                double s = 0;
                for (size_t q = 0; q < nt; q++)
                    s += r1[(size_t)a * nres + q] * r1[(size_t)b * nres + q];
                jtj[a * k + b] = s;
            }
        double inv[4];
        double ntrain_eff = ev.neff * ev.n_train / (ev.n_train + ev.n_held);
        double s2 = ev.j_train / (ev.n_train - k > 1 ? ev.n_train - k : 1);
        double infl = ntrain_eff > 0 ? ev.n_train / ntrain_eff : 1;
        if (inv_sym(k, jtj, inv))
            for (int q = 0; q < k * k; q++)
                cov[q] = s2 * infl * inv[q];
        else
            jac_ok = 0;
    }
    int ident = jac_ok;
    out[0] = 1;
    for (int j = 0; j < k; j++) {
        double th = hl_effect_theta(c->e, j, f.bestu[j], c->nominal[j]);
        const hl_effect_param *p = &c->e->par[j];
        double lo, hi, sh = hl_effect_shift(c->e, j, c->nominal[j]);
        hl_effect_range(c->e, j, c->nominal[j], &lo, &hi);
        double dth = p->log ? (th + sh) * log((hi + sh) / (lo + sh)) : (hi - lo);
        double se = jac_ok ? fabs(dth) * sqrt(cov[j * k + j] > 0 ? cov[j * k + j] : 0) : NAN;
        out[1 + j] = f.bestu[j];
        out[3 + j] = th;
        out[5 + j] = se;
        if (!(se <= SE_MAX * fabs(th)) || f.bestu[j] < 0.005 || f.bestu[j] > 0.995)
            ident = 0;
    }
    double corr = 0;
    if (k == 2 && jac_ok && cov[0] > 0 && cov[3] > 0)
        corr = cov[1] / sqrt(cov[0] * cov[3]);
    if (fabs(corr) > CORR_MAX)
        ident = 0;
    out[7] = corr;
    out[8] = ident;
    out[9] = ev.j_train;
    out[10] = ev.j_held;
    out[11] = ev.neff;
    out[12] = ev.n_train;
    out[13] = ev.n_held;
    out[14] = ev.gap;
    for (size_t ch = 0; ch < x->nch; ch++)
        out[FIT_OUT_FIXED + ch] = ev.nrmse[ch];
    free(sim);
    free(r0);
    free(r1);
    return 0;
}

/* ---------------------------------------------------------------------- regimes ---- */

/* RMS of the weighted base residual in the regime of each signature, divided by the RMS
 * over all samples (1 = no concentration). Regimes come from the regime variables of the
 * base run: valve spool near zero, velocity sign and speed, position near the ends,
 * halves of the run for drift. */
static void regime_features(const dx_ctx *x, const double *sim, const dx_eval *ev,
                            double *feat)
{
    size_t n = x->ngrid;
    double *w = calloc(n, sizeof *w); /* per sample: squared residual, all channels */
    double *cnt = calloc(n, sizeof *cnt);
    for (int s = 0; s < HL_SIG_COUNT; s++)
        feat[s] = NAN;
    if (!w || !cnt) {
        free(w);
        free(cnt);
        return;
    }
    for (size_t c = 0; c < x->nch; c++) {
        const dx_chan *ch = &x->ch[c];
        for (size_t i = 0; i < n; i++)
            if (ch->ok[i]) {
                double r = (ch->y[i] - (ev->gain[c] * sim[c * n + i] + ev->offset[c])) /
                           ch->sigma;
                w[i] += r * r;
                cnt[i] += 1;
            }
    }
    double all = 0, na = 0;
    for (size_t i = 0; i < n; i++) {
        all += w[i];
        na += cnt[i];
    }
    all = na > 0 ? all / na : 0;
    for (int s = 0; s < HL_SIG_COUNT; s++) {
        double sum = 0, m = 0;
        for (size_t i = 0; i < n; i++) {
            int in = 0;
            for (size_t r = 0; r < x->nreg; r++) {
                const double *v = sim + (x->nch + r) * n;
                double vmax = 0;
                for (size_t q = 0; q < n; q++)
                    if (fabs(v[q]) > vmax)
                        vmax = fabs(v[q]);
                double a = vmax > 0 ? fabs(v[i]) / vmax : 0;
                char kind = x->reg_kind[r];
                if (s == HL_SIG_VALVE_CLOSED && kind == 'x' && a < 0.02)
                    in = 1;
                if ((s == HL_SIG_FLOW_ABS || s == HL_SIG_VELOCITY_SIGN) && kind == 'v' && a > 0.2)
                    in = 1;
                if (s == HL_SIG_STROKE_END && kind == 'p' && a > 0.8)
                    in = 1;
                if (s == HL_SIG_EDGE_ASYM && kind == 'x' && i > 0 &&
                    fabs(v[i] - v[i - 1]) > 1e-3 * vmax)
                    in = 1;
                if (s == HL_SIG_PRESSURE_DIFF && kind == 'v' && a < 0.05)
                    in = 1;
            }
            if (s == HL_SIG_DRIFT && i > n / 2)
                in = 1;
            if (s == HL_SIG_TRANSIENT && i > 0) {
                for (size_t r = 0; r < x->nreg; r++)
                    if (x->reg_kind[r] == 'v') {
                        const double *v = sim + (x->nch + r) * n;
                        if (fabs(v[i] - v[i - 1]) > 0)
                            in = in || (i + 1 < n && (v[i + 1] - v[i]) * (v[i] - v[i - 1]) < 0);
                    }
            }
            if (in) {
                sum += w[i];
                m += cnt[i];
            }
        }
        if (m > 0 && all > 0)
            feat[s] = sqrt((sum / m) / all);
    }
    free(w);
    free(cnt);
}

/* ------------------------------------------------------------------------ setup ---- */

static hl_status setup(dx_ctx *x, hl_measured *meas, hl_diag *d, dx_cand **cands,
                       size_t *ncand)
{
    /* the grid: the model's own log samples, at least 50 and at most 5000 */
    hl_model *m = NULL;
    hl_status s = hl_dx_load(x->o.job, NULL, 0, NULL, 0, d, &m);
    if (s != HL_OK)
        return s;
    hl_sim_settings *set = hl_model_settings(m);
    if (set->samples < 50)
        set->samples = 50;
    if (set->samples > 5000)
        set->samples = 5000;
    hl_run_opts ro = hl_job_run_opts(x->o.job);
    ro.threads = 1;
    s = hl_model_init(m, &ro);
    if (s == HL_OK)
        s = hl_job_run(m, NULL, NULL);
    if (s != HL_OK) {
        hl_model_destroy(m);
        return hl_diag_error(d, s, hl_where_file(hl_job_options(x->o.job)->model, 0),
                             "the model does not run as it is: nothing to diagnose");
    }
    x->ngrid = hl_results_nsamples(m);
    x->grid = malloc(x->ngrid * sizeof *x->grid);
    if (!x->grid) {
        hl_model_destroy(m);
        return HL_ERR_NOMEM;
    }
    memcpy(x->grid, hl_results_time(m), x->ngrid * sizeof *x->grid);
    double span = x->grid[x->ngrid - 1] - x->grid[0];
    x->max_delay = x->o.max_delay >= 0 ? x->o.max_delay : 0.05 * span;

    /* channels */
    if (meas->nch > DX_MAXCH) {
        hl_model_destroy(m);
        return hl_diag_error(d, HL_ERR_LIMIT, hl_where_file(meas->file, 1),
                             "%zu channels, at most %d", meas->nch, DX_MAXCH);
    }
    x->nch = meas->nch;
    for (size_t c = 0; c < x->nch; c++) {
        dx_chan *ch = &x->ch[c];
        ch->mc = &meas->ch[c];
        ch->y = calloc(x->ngrid, sizeof *ch->y);
        ch->ok = calloc(x->ngrid, 1);
        ch->held = calloc(x->ngrid, 1);
        if (!ch->y || !ch->ok || !ch->held) {
            hl_model_destroy(m);
            return HL_ERR_NOMEM;
        }
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t i = 0; i < ch->mc->n; i++) {
            if (ch->mc->v[i] < lo)
                lo = ch->mc->v[i];
            if (ch->mc->v[i] > hi)
                hi = ch->mc->v[i];
        }
        ch->range = hi - lo;
        double scale = fabs(hi) > fabs(lo) ? fabs(hi) : fabs(lo);
        if (!(ch->range > 1e-9 * scale) || ch->range <= 0)
            ch->range = scale > 0 ? scale : 1;
        ch->noise = dx_noise_sigma(ch->mc);
        ch->sigma = ch->noise > 1e-3 * ch->range ? ch->noise : 1e-3 * ch->range;
        /* held out: every fifth of twenty blocks of the run (blocks 2, 7, 12, 17) */
        for (size_t i = 0; i < x->ngrid; i++) {
            size_t b = i * DX_NBLOCK / x->ngrid;
            ch->held[i] = (unsigned char)(!x->o.no_holdout && b % 5 == 2);
        }
        /* the data must overlap the run */
        size_t nin = 0;
        for (size_t i = 0; i < ch->mc->n; i++)
            if (ch->mc->t[i] >= x->grid[0] && ch->mc->t[i] <= x->grid[x->ngrid - 1])
                nin++;
        if (nin < HL_MEAS_MIN_SAMPLES) {
            hl_model_destroy(m);
            return hl_diag_error(d, HL_ERR_RANGE,
                                 (hl_where){meas->file, 0, NULL, ch->mc->column, NAN},
                                 "column '%s' has %zu samples inside the run's time span "
                                 "%g..%g s, at least %d are needed",
                                 ch->mc->column, nin, x->grid[0], x->grid[x->ngrid - 1],
                                 HL_MEAS_MIN_SAMPLES);
        }
    }

    /* components: regime variables and candidates */
    hl_dx_comp *comps = NULL;
    size_t ncomps = 0;
    s = hl_dx_components(m, &comps, &ncomps);
    if (s != HL_OK) {
        hl_model_destroy(m);
        return s;
    }
    for (size_t i = 0; i < ncomps; i++) {
        const char *tn = comps[i].type->name;
        static const struct {
            const char *type, *suffix;
            char kind;
        } regs[] = {
            {"hydraulic.valve_43", "xv", 'x'},    {"hydraulic.valve_43_ls", "xv", 'x'},
            {"mechanic.mass_friction", "P2.v", 'v'}, {"mechanic.mass_friction", "P2.x", 'p'},
            {"mechanic.mass", "P2.v", 'v'},       {"mechanic.mass", "P2.x", 'p'},
        };
        for (size_t r = 0; r < sizeof regs / sizeof regs[0]; r++) {
            if (strcmp(regs[r].type, tn) != 0 || x->nreg >= DX_MAXREG)
                continue;
            char name[300];
            snprintf(name, sizeof name, "%s.%s", comps[i].name, regs[r].suffix);
            int known = 0;
            for (size_t q = 0; q < hl_model_nvariables(m) && !known; q++)
                known = strcmp(hl_model_variable_name(m, q), name) == 0;
            if (!known)
                continue;
            x->reg_var[x->nreg] = hl_strdup(name);
            x->reg_comp[x->nreg] = hl_strdup(comps[i].name);
            x->reg_kind[x->nreg] = regs[r].kind;
            if (x->reg_var[x->nreg] && x->reg_comp[x->nreg])
                x->nreg++;
        }
    }
    char only_id[128] = "", only_comp[256] = "";
    if (x->o.only) {
        const char *at = strchr(x->o.only, '@');
        size_t len = at ? (size_t)(at - x->o.only) : strlen(x->o.only);
        if (len >= sizeof only_id)
            len = sizeof only_id - 1;
        memcpy(only_id, x->o.only, len);
        only_id[len] = '\0';
        if (at)
            snprintf(only_comp, sizeof only_comp, "%s", at + 1);
        if (!hl_effect_find(only_id)) {
            free(comps);
            hl_model_destroy(m);
            return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                                 "--effect: no effect '%s' in the catalogue "
                                 "(docs/effects.md)", only_id);
        }
    }
    size_t cap = 0;
    *cands = NULL;
    *ncand = 0;
    for (size_t e = 0; e < hl_effects_count(); e++) {
        const hl_effect *ef = hl_effect_at(e);
        if (only_id[0] && strcmp(only_id, ef->id) != 0)
            continue;
        for (size_t i = 0; i < ncomps; i++) {
            if (!hl_effect_applies(ef, comps[i].type))
                continue;
            if (only_comp[0] && strcmp(only_comp, comps[i].name) != 0)
                continue;
            if (*ncand == cap) {
                cap = cap ? 2 * cap : 16;
                dx_cand *p = realloc(*cands, cap * sizeof *p);
                if (!p) {
                    free(comps);
                    hl_model_destroy(m);
                    return HL_ERR_NOMEM;
                }
                *cands = p;
            }
            dx_cand *c = &(*cands)[(*ncand)++];
            memset(c, 0, sizeof *c);
            c->e = ef;
            snprintf(c->comp, sizeof c->comp, "%s", comps[i].name);
            for (int j = 0; j < ef->npar; j++) {
                c->nominal[j] = ef->par[j].rel ? 1 : 0;
                if (!ef->par[j].rel && !ef->par[j].extend)
                    continue;
                char pn[320];
                snprintf(pn, sizeof pn, "%s.%s", comps[i].name, ef->set[0].param);
                for (size_t q = 0; q < hl_model_nparams(m); q++)
                    if (strcmp(hl_model_param_name(m, q), pn) == 0)
                        c->nominal[j] = hl_model_param_value(m, q);
            }
        }
    }
    free(comps);
    hl_model_destroy(m);
    if ((s = dx_prepare_lags(x)) != HL_OK)
        return s;
    if (*ncand == 0 && x->o.only)
        return hl_diag_error(d, HL_ERR_UNKNOWN_NAME, hl_where_none(),
                             "--effect %s: no component of the model it applies to",
                             x->o.only);
    return HL_OK;
}

/* ------------------------------------------------------------------------- loop ---- */

static double bic(double j, double n, double neff, int k)
{
    /* -2 log L of Gaussian residuals on neff independent samples (each of the n samples
     * carries neff/n of a sample's information), plus k log(neff) (Schwarz 1978) */
    return neff * log(j / n) + (double)k * log(neff);
}

static int cmp_screen(const void *a, const void *b)
{
    const dx_cand *p = *(dx_cand *const *)a, *q = *(dx_cand *const *)b;
    return (q->screen_red > p->screen_red) - (q->screen_red < p->screen_red);
}

static void free_ctx(dx_ctx *x)
{
    free(x->grid);
    for (size_t c = 0; c < x->nch; c++) {
        free(x->ch[c].y);
        free(x->ch[c].ok);
        free(x->ch[c].held);
        free(x->ch[c].ylag);
        free(x->ch[c].oklag);
    }
    for (size_t r = 0; r < x->nreg; r++) {
        free(x->reg_var[r]);
        free(x->reg_comp[r]);
    }
}

/* One round: base fit, screening, fits, decision. Returns the index of the accepted
 * candidate or -1. */
static int one_round(dx_ctx *x, dx_cand *cands, size_t ncand, dx_round *rd, double *sim)
{
    /* the base model and the alignment */
    if (dx_simulate(x, NULL, sim) != HL_OK)
        return -2;
    dx_evaluate(x, sim, &rd->base, NULL);
    rd->delay = rd->base.delay;
    regime_features(x, sim, &rd->base, rd->regime_rms);
    rd->winner = -1;
    rd->ncand = ncand;
    rd->cand = malloc((ncand ? ncand : 1) * sizeof *rd->cand);
    if (!rd->cand)
        return -2;
    memcpy(rd->cand, cands, ncand * sizeof *cands);
    dx_cand *cs = rd->cand;
    for (size_t i = 0; i < ncand; i++) {
        cs[i].fitted = cs[i].accepted = cs[i].ambiguous = 0;
        cs[i].reason[0] = '\0';
        cs[i].sig_match = rd->regime_rms[cs[i].e->sig];
    }
    if (ncand == 0)
        return -1;

    /* screening */
    size_t nso = 5;
    double *so = calloc(ncand * nso, sizeof *so);
    if (!so)
        return -2;
    screen_arg sa = {cs, rd->base.j_train};
    run_tasks(x, screen_task, &sa, ncand, nso, so, "screening");
    for (size_t i = 0; i < ncand; i++) {
        cs[i].screen_red = so[i * nso];
        cs[i].screen_u[0] = so[i * nso + 1];
        cs[i].screen_u[1] = so[i * nso + 2];
        cs[i].screened_ok = so[i * nso + 3] > 0;
        cs[i].nsims = (long)so[i * nso + 4];
    }
    free(so);
    dx_cand **order = malloc(ncand * sizeof *order);
    if (!order)
        return -2;
    for (size_t i = 0; i < ncand; i++)
        order[i] = &cs[i];
    qsort(order, ncand, sizeof *order, cmp_screen);
    size_t nf = 0;
    dx_cand *tofit = malloc(ncand * sizeof *tofit);
    size_t *fit_idx = malloc(ncand * sizeof *fit_idx);
    if (!tofit || !fit_idx) {
        free(order);
        free(tofit);
        free(fit_idx);
        return -2;
    }
    for (size_t i = 0; i < ncand; i++) {
        dx_cand *c = order[i];
        if (nf < (size_t)x->o.nfit && c->screened_ok && c->screen_red > 0.001) {
            tofit[nf] = *c;
            fit_idx[nf++] = (size_t)(c - cs);
        } else if (!c->screened_ok) {
            snprintf(c->reason, sizeof c->reason, "not fitted: the model fails to run with it");
        } else if (c->screen_red <= 0.001) {
            snprintf(c->reason, sizeof c->reason,
                     "not fitted: no sensitivity (screening lowers the residual by %.2g %%)",
                     100 * (c->screen_red > 0 ? c->screen_red : 0));
        } else {
            snprintf(c->reason, sizeof c->reason,
                     "not fitted: ranked below the %d best in screening", x->o.nfit);
        }
    }
    free(order);

    /* fitting */
    size_t nfo = FIT_OUT_FIXED + x->nch + 1;
    double *fo = calloc((nf ? nf : 1) * nfo, sizeof *fo);
    if (!fo) {
        free(tofit);
        free(fit_idx);
        return -2;
    }
    run_tasks(x, fit_task, tofit, nf, nfo, fo, "fitting");
    /* the end of this round's progress */
    progress(x, NULL, 0, 0);
    double best_j = HUGE_VAL, neff = rd->base.neff;
    for (size_t q = 0; q < nf; q++) {
        dx_cand *c = &cs[fit_idx[q]];
        const double *r = fo + q * nfo;
        c->nsims += (long)r[nfo - 1];
        if (r[0] < 1) {
            snprintf(c->reason, sizeof c->reason, "fit failed: the model fails to run");
            continue;
        }
        c->fitted = 1;
        for (int j = 0; j < c->e->npar; j++) {
            c->u[j] = r[1 + j];
            c->theta[j] = r[3 + j];
            c->se[j] = r[5 + j];
        }
        c->corr = r[7];
        c->identifiable = r[8] > 0;
        memset(&c->ev, 0, sizeof c->ev);
        c->ev.j_train = r[9];
        c->ev.j_held = r[10];
        c->ev.neff = r[11];
        c->ev.n_train = r[12];
        c->ev.n_held = r[13];
        c->ev.gap = r[14];
        for (size_t ch = 0; ch < x->nch; ch++)
            c->ev.nrmse[ch] = r[FIT_OUT_FIXED + ch];
        c->ev.ok = 1;
        if (c->ev.j_train < best_j) {
            best_j = c->ev.j_train;
            neff = c->ev.neff;
        }
    }
    free(fo);
    free(tofit);
    free(fit_idx);

    /* the criterion: BIC on the effective samples of the best fit's residual, the same
     * for every model of the round */
    double ntr = rd->base.n_train, nall = rd->base.n_train + rd->base.n_held;
    double neff_t = neff * ntr / nall;
    if (neff_t < 5)
        neff_t = 5;
    rd->neff = neff_t;
    double bic0 = bic(rd->base.j_train, ntr, neff_t, 0);
    int win = -1;
    for (size_t i = 0; i < ncand; i++) {
        dx_cand *c = &cs[i];
        if (!c->fitted)
            continue;
        c->bic = bic(c->ev.j_train, ntr, neff_t, c->e->npar);
        c->dbic = bic0 - c->bic;
        if (win < 0 || c->bic < cs[win].bic)
            win = (int)i;
    }
    if (win < 0)
        return -1;
    dx_cand *w = &cs[win];
    double held_red = rd->base.j_held > 0 ? 1 - w->ev.j_held / rd->base.j_held : 0;
    /* the fraction of the base residual above the noise floor that the winner explains */
    double excess = rd->base.j_train - rd->base.j_floor;
    double expl = excess > 0 ? (rd->base.j_train - w->ev.j_train) / excess : 0;
    int ok = 1;
    if (w->dbic < DBIC_MIN) {
        ok = 0;
        snprintf(w->reason, sizeof w->reason,
                 "best criterion, but the improvement (BIC %.1f) is below the threshold %.0f: "
                 "not significant", w->dbic, DBIC_MIN);
    } else if (!x->o.no_holdout && held_red < HELD_MIN_RED) {
        ok = 0;
        snprintf(w->reason, sizeof w->reason,
                 "best criterion (BIC %.1f), but the held-out residual falls by only %.1f %% "
                 "(at least %.0f %% needed)", w->dbic, 100 * held_red, 100 * HELD_MIN_RED);
    } else if (rd->base.gap > 0 && 1 - w->ev.gap / rd->base.gap < GAP_MIN_RED) {
        ok = 0;
        snprintf(w->reason, sizeof w->reason,
                 "best criterion (BIC %.1f), but the gap falls only from %.2f %% to %.2f %% "
                 "(at least %.0f %% less needed)", w->dbic, 100 * rd->base.gap,
                 100 * w->ev.gap, 100 * GAP_MIN_RED);
    } else if (expl < EXPLAIN_MIN) {
        ok = 0;
        snprintf(w->reason, sizeof w->reason,
                 "best criterion (BIC %.1f), but it explains only %.0f %% of the residual "
                 "above the noise (at least %.0f %% needed to name it): a partial fit of "
                 "something else",
                 w->dbic, 100 * expl, 100 * EXPLAIN_MIN);
    }
    for (size_t i = 0; i < ncand; i++) {
        dx_cand *c = &cs[i];
        if (!c->fitted || (int)i == win)
            continue;
        if (ok && w->bic - c->bic > -DBIC_AMBIG && c->dbic >= DBIC_MIN) {
            c->ambiguous = 1;
            w->ambiguous = 1;
            snprintf(c->reason, sizeof c->reason,
                     "within %.0f of the winner's BIC (%.1f vs %.1f): the data cannot tell "
                     "them apart", DBIC_AMBIG, c->dbic, w->dbic);
        } else {
            snprintf(c->reason, sizeof c->reason, "BIC %.1f, below the winner's %.1f", c->dbic,
                     w->dbic);
        }
    }
    if (!ok)
        return -1;
    w->accepted = 1;
    snprintf(w->reason, sizeof w->reason,
             "accepted: BIC improves by %.1f, held-out residual falls by %.0f %%, "
             "explains %.0f %% of the residual%s", w->dbic, 100 * held_red, 100 * expl,
             w->identifiable ? "" : "; parameters not identifiable");
    rd->winner = win;
    return win;
}

static void fmt_value(char *buf, size_t n, const hl_effect_param *p, double v, double se,
                      const hl_registry *reg)
{
    double sv = v, ss = se;
    const char *u = p->unit;
    if (p->show_unit && hl_registry_convert(reg, v, p->unit, p->show_unit, &sv) == HL_OK) {
        double z;
        hl_registry_convert(reg, 0.0, p->unit, p->show_unit, &z);
        if (isfinite(se) && hl_registry_convert(reg, se, p->unit, p->show_unit, &ss) == HL_OK)
            ss -= z;
        u = p->show_unit;
    }
    if (isfinite(ss))
        snprintf(buf, n, "%s = %.3g \xc2\xb1 %.2g %s", p->name, sv, ss, u);
    else
        snprintf(buf, n, "%s = %.3g %s", p->name, sv, u);
}

/* The rounds of one comparison (samples or features, x->features) from the candidates
 * cands (taken: accepted ones are removed), then the check that each accepted effect is
 * still needed and the final evaluation. sim0 receives the baseline run, sim1 the last. */
static hl_status run_rounds(dx_ctx *x, dx_cand *cands, size_t ncand, dx_round *rounds,
                            size_t *nr_out, dx_eval *before, dx_eval *after, double *sim0,
                            double *sim1)
{
    const hl_dx_opts *o = &x->o;
    size_t nsim = (x->nch + x->nreg) * x->ngrid;
    size_t nr = 0;
    int maxr = o->max_rounds < 1 ? 1 : (o->max_rounds > 8 ? 8 : o->max_rounds);
    memset(before, 0, sizeof *before);
    memset(after, 0, sizeof *after);
    hl_status s = HL_OK;
    while (s == HL_OK && (int)nr < maxr) {
        int w = one_round(x, cands, ncand, &rounds[nr], sim1);
        if (w == -2) {
            s = hl_diag_error(x->d, HL_ERR_NUMERIC,
                              hl_where_file(hl_job_options(o->job)->model, 0),
                              "the model fails to run during the diagnosis");
            nr++;
            break;
        }
        if (nr == 0) {
            *before = rounds[0].base;
            memcpy(sim0, sim1, nsim * sizeof *sim0);
            /* nothing compared (the data fall between or beside the run's samples once
             * aligned, as with a time column in the wrong unit): "nothing significant"
             * over no samples would be a result it did not compute */
            if (before->n_train + before->n_held <= 0) {
                const hl_channel *mc = x->ch[0].mc;
                s = hl_diag_error(x->d, HL_ERR_RANGE,
                                  hl_where_file(hl_job_options(o->job)->model, 0),
                                  "no sample of the measured data can be compared with the "
                                  "run (the data span %g..%g s, the run %g..%g s): check the "
                                  "time column and its unit in the units row",
                                  mc->n ? mc->t[0] : NAN, mc->n ? mc->t[mc->n - 1] : NAN,
                                  x->grid[0], x->grid[x->ngrid - 1]);
                nr++;
                break;
            }
        }
        nr++;
        if (w < 0 || x->nacc >= DX_MAXACC)
            break;
        const dx_cand *c = &rounds[nr - 1].cand[w];
        hl_dx_edit *ed = &x->acc[x->nacc++];
        ed->e = c->e;
        snprintf(ed->comp, sizeof ed->comp, "%s", c->comp);
        for (int j = 0; j < HL_EFFECT_MAXPAR; j++)
            ed->theta[j] = c->theta[j];
        /* an accepted effect is not a candidate again */
        for (size_t i = 0; i < ncand; i++)
            if (cands[i].e == c->e && strcmp(cands[i].comp, c->comp) == 0) {
                cands[i] = cands[--ncand];
                break;
            }
    }
    *nr_out = nr;
    if (s != HL_OK)
        return s;
    /* still needed? with two or more accepted, drop each in turn */
    if (x->nacc >= 2) {
        dx_evaluate(x, sim1, after, NULL);
        double ntr = after->n_train, neff_t = after->neff * ntr / (after->n_train +
                                                                   after->n_held);
        int kall = 0;
        for (size_t i = 0; i < x->nacc; i++)
            kall += x->acc[i].e->npar;
        if (dx_simulate(x, NULL, sim1) == HL_OK) {
            dx_evaluate(x, sim1, after, NULL);
            double ball = bic(after->j_train, ntr, neff_t, kall);
            for (size_t i = 0; i < x->nacc; i++) {
                x->acc_off[i] = 1;
                dx_eval e;
                if (dx_simulate(x, NULL, sim1) == HL_OK) {
                    dx_evaluate(x, sim1, &e, NULL);
                    double bi = bic(e.j_train, ntr, neff_t, kall - x->acc[i].e->npar);
                    if (bi - ball >= DBIC_MIN)
                        x->acc_off[i] = 0;
                } else {
                    x->acc_off[i] = 0;
                }
            }
        }
    }
    if (dx_simulate(x, NULL, sim1) == HL_OK)
        dx_evaluate(x, sim1, after, NULL);
    else
        s = HL_ERR_NUMERIC;
    return s;
}

/* Whether some channel keeps a gap above max(tolerance, NOISE_MULT x its noise). */
static int unexplained_gap(const dx_ctx *x, const dx_eval *after)
{
    for (size_t c = 0; c < x->nch; c++) {
        double floor_c = NOISE_MULT * x->ch[c].noise / x->ch[c].range;
        if (after->nrmse[c] > (x->o.tolerance > floor_c ? x->o.tolerance : floor_c))
            return 1;
    }
    return 0;
}

hl_status hl_dx_run(hl_measured *meas, const hl_dx_opts *o, const char *outdir,
                    hl_dx_result *res, hl_diag *d)
{
    const hl_registry *reg = hl_job_registry(o->job);
    double t0 = hl_clock_seconds();
    memset(res, 0, sizeof *res);
    dx_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return HL_ERR_NOMEM;
    x->reg = reg;
    x->o = *o;
    x->d = d;
    dx_cand *cands = NULL;
    size_t ncand = 0;
    hl_status s = setup(x, meas, d, &cands, &ncand);
    if (s != HL_OK) {
        free(cands);
        free_ctx(x);
        free(x);
        return s;
    }
    size_t nsim = (x->nch + x->nreg) * x->ngrid;
    double *sim0 = malloc(nsim * sizeof *sim0);
    double *sim1 = malloc(nsim * sizeof *sim1);
    double *fsim0 = malloc(nsim * sizeof *fsim0);
    double *fsim1 = malloc(nsim * sizeof *fsim1);
    dx_cand *fcands = malloc((ncand ? ncand : 1) * sizeof *fcands);
    dx_round rounds[8], frounds[8];
    size_t nr = 0, fnr = 0;
    memset(rounds, 0, sizeof rounds);
    memset(frounds, 0, sizeof frounds);
    dx_eval before, after, fbefore, fafter;
    s = sim0 && sim1 && fsim0 && fsim1 && fcands ? HL_OK : HL_ERR_NOMEM;
    /* Sample by sample, a model that hunts (a limit cycle) or drifts in phase against the
     * data has a residual that is mostly phase: any parameter that moves the phase seems
     * to explain it. Then the features that survive phase drift are compared instead. */
    double phase = 0, excess = 0;
    if (s == HL_OK && x->ngrid >= 8 * DX_NBLOCK) {
        if (dx_simulate(x, NULL, sim1) == HL_OK)
            phase = dx_phase_share(x, sim1, &excess);
        /* white noise alone: about 1 per feature and per sample; a level or shape error
         * weighs far more in the block features (a mean offset d: n_b*d^2/sigma^2 per mean
         * against d^2/sigma^2 per sample, n_b samples per block, a ratio of about n_b/3);
         * a residual that is phase leaves the features near the noise */
        double nb = (double)x->ngrid / DX_NBLOCK;
        x->features = o->compare == HL_DX_COMPARE_AUTO && excess > PHASE_EXCESS &&
                      x->feature_ratio < nb * FEATURE_RATIO;
    }
    if (o->compare == HL_DX_COMPARE_FEATURES && x->ngrid >= 8 * DX_NBLOCK)
        x->features = 1;
    x->phase_share = phase;
    if (s == HL_OK) {
        memcpy(fcands, cands, ncand * sizeof *fcands);
        s = run_rounds(x, cands, ncand, rounds, &nr, &before, &after, sim0, sim1);
    }
    /* in auto, when the samples name nothing and leave a gap, an effect the features
     * name and that leaves them no gap is the answer */
    if (s == HL_OK && o->compare == HL_DX_COMPARE_AUTO && !x->features && x->nacc == 0 &&
        unexplained_gap(x, &after) && x->ngrid >= 8 * DX_NBLOCK) {
        x->features = 1;
        hl_status fs = run_rounds(x, fcands, ncand, frounds, &fnr, &fbefore, &fafter, fsim0,
                                  fsim1);
        if (fs == HL_OK && x->nacc > 0 && !unexplained_gap(x, &fafter)) {
            for (size_t r = 0; r < nr; r++)
                free(rounds[r].cand);
            memcpy(rounds, frounds, sizeof rounds);
            nr = fnr;
            fnr = 0;
            before = fbefore;
            after = fafter;
            double *t = sim0;
            sim0 = fsim0;
            fsim0 = t;
            t = sim1;
            sim1 = fsim1;
            fsim1 = t;
        } else {
            /* the sample comparison's answer stands */
            x->features = 0;
            x->nacc = 0;
            memset(x->acc_off, 0, sizeof x->acc_off);
        }
    }
    if (s == HL_OK) {
        res->wall = hl_clock_seconds() - t0;
        res->nsims = x->nsims;
        /* verdict */
        int unexplained = unexplained_gap(x, &after);
        size_t na = 0;
        char *p = res->summary;
        size_t left = sizeof res->summary;
        for (size_t i = 0; i < x->nacc; i++) {
            if (x->acc_off[i])
                continue;
            res->accepted[na++] = x->acc[i];
            /* the round that accepted it, for the alternatives and standard errors */
            const dx_cand *wc = NULL;
            const dx_round *wr = NULL;
            for (size_t r = 0; r < nr && !wc; r++)
                if (rounds[r].winner >= 0 && rounds[r].cand[rounds[r].winner].e == x->acc[i].e &&
                    strcmp(rounds[r].cand[rounds[r].winner].comp, x->acc[i].comp) == 0) {
                    wc = &rounds[r].cand[rounds[r].winner];
                    wr = &rounds[r];
                }
            char names[512];
            snprintf(names, sizeof names, "%s", x->acc[i].e->title);
            for (size_t q = 0; wr && q < wr->ncand; q++)
                if (wr->cand[q].ambiguous && (int)q != wr->winner) {
                    size_t l = strlen(names);
                    snprintf(names + l, sizeof names - l, " or %s (%s)", wr->cand[q].e->title,
                             wr->cand[q].comp);
                }
            char vals[256] = "";
            for (int j = 0; j < x->acc[i].e->npar; j++) {
                char one[128];
                fmt_value(one, sizeof one, &x->acc[i].e->par[j], x->acc[i].theta[j],
                          wc && wc->identifiable ? wc->se[j] : NAN, reg);
                size_t l = strlen(vals);
                snprintf(vals + l, sizeof vals - l, "%s%s", j ? ", " : "", one);
            }
            int w = snprintf(p, left, "missing effect: %s at %s (%s%s)\n", names,
                             x->acc[i].comp, vals,
                             wc && !wc->identifiable ? "; not identifiable" : "");
            if (w > 0 && (size_t)w < left) {
                p += w;
                left -= (size_t)w;
            }
        }
        res->naccepted = na;
        res->verdict = unexplained ? 2 : (na > 0 ? 1 : 0);
        int w = snprintf(p, left, "%sgap %.1f %% -> %.1f %% (%ld simulations, %.1f s)\n",
                         unexplained ? "unexplained residual remains; "
                                     : (na ? "" : "nothing significant; "),
                         100 * before.gap, 100 * after.gap, x->nsims, res->wall);
        if (w > 0 && (size_t)w < left && x->features) {
            p += w;
            left -= (size_t)w;
            w = snprintf(p, left,
                         "compared in features that survive phase drift (block means, "
                         "envelopes, rates), not sample by sample: per-block time shifts "
                         "remove %.0f %% of the samples' residual\n",
                         100 * x->phase_share);
        }
        (void)w;
        s = dx_write_report(x, rounds, nr, &before, &after, sim0, sim1, outdir, res);
    }
    for (size_t r = 0; r < nr; r++)
        free(rounds[r].cand);
    for (size_t r = 0; r < fnr; r++)
        free(frounds[r].cand);
    free(sim0);
    free(sim1);
    free(fsim0);
    free(fsim1);
    free(fcands);
    free(cands);
    free_ctx(x);
    free(x);
    return s;
}
