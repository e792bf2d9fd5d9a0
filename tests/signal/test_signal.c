/* hoplite tests — the signal component types (components/signal/).
 *
 * Every test builds its model in C with the hl_def_* API, runs it, and checks the logged
 * results against formulas written here independently of the components (index arithmetic
 * instead of the components' time comparisons where the two can differ). Time steps are
 * powers of two (dt = 2^-10 s), so the kernel's accumulated time is exact and each step
 * time is k*dt exactly; runs log every step (samples = steps + 1).
 * Each test prints one line of the figures it saw to stderr.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/library.h>

#include "library_tables.h"
#include "testkit.h"

enum { NSTEPS = 1024 };
static const double DT = 1.0 / 1024.0;

/* ------------------------------------------------------------------ fixture ---------- */

typedef struct {
    hl_diag *d;
    hl_registry *r;
    hl_model *m;
} fx;

static int fx_open(fx *f, double stop)
{
    f->d = hl_diag_create();
    f->r = f->d ? hl_registry_create(f->d) : NULL;
    f->m = NULL;
    if (!f->r)
        return 0;
    if (hl_library_register(f->r, f->d) != HL_OK) {
        tk_print_diag(f->d);
        return 0;
    }
    f->m = hl_model_create(f->r, "signal_test", f->d);
    if (!f->m)
        return 0;
    hl_sim_settings *s = hl_model_settings(f->m);
    s->start = 0.0;
    s->stop = stop;
    s->step = DT;
    s->samples = (long)floor(stop / DT + 0.5) + 1; /* every step */
    return 1;
}

static void fx_close(fx *f)
{
    if (f->m)
        hl_model_destroy(f->m);
    if (f->r)
        hl_registry_destroy(f->r);
    if (f->d)
        hl_diag_destroy(f->d);
}

/* Add a component; NULL (and the messages printed) on failure. */
static hl_def_comp *add(fx *f, const char *type, const char *name)
{
    hl_def_comp *c = NULL;
    if (hl_def_add_component(f->m, hl_model_root(f->m), type, name, hl_where_none(), &c) !=
        HL_OK) {
        tk_print_diag(f->d);
        return NULL;
    }
    return c;
}

static int set(fx *f, hl_def_comp *c, const char *par, const char *value)
{
    if (!c || hl_def_set_param(f->m, c, par, value, hl_where_none()) != HL_OK) {
        tk_print_diag(f->d);
        return 0;
    }
    return 1;
}

static int wire(fx *f, const char *from, const char *to)
{
    if (hl_def_add_connect(f->m, hl_model_root(f->m), from, to, hl_where_none()) != HL_OK) {
        tk_print_diag(f->d);
        return 0;
    }
    return 1;
}

/* Logged values of a variable, or NULL (with a message). */
static const double *vals(const fx *f, const char *name)
{
    long i = hl_results_find(f->m, name);
    if (i < 0) {
        fprintf(stderr, "variable '%s' was not logged\n", name);
        return NULL;
    }
    return hl_results_values(f->m, (size_t)i);
}

static hl_status init_run(fx *f)
{
    hl_run_opts o = hl_run_opts_default();
    hl_status s = hl_model_init(f->m, &o);
    if (s != HL_OK)
        return s;
    return hl_model_run(f->m);
}

/* ------------------------------------------------------------------ step -> integrator - */

/* A step of height A at t_step = (k + 1/2)*dt feeds a trapezoidal integrator: the first
 * step at or after t_step contributes dt/2*A, every later one dt*A, so the output at step
 * n >= k+1 is A*dt*(n - k - 1/2) = A*(t_n - t_step): exactly the analytic ramp. A second
 * integrator starts from the start value 2 of its output. */
static int test_step_integrator(void)
{
    fx f;
    int ok = fx_open(&f, 0.5);
    const double A = 3.0, tstep = 200.5 * DT;
    hl_def_comp *st = ok ? add(&f, "signal.step", "src") : NULL;
    ok = ok && st && set(&f, st, "y_A", "3") && set(&f, st, "t_step", "200.5 s/1024");
    ok = ok && add(&f, "signal.integrator", "integ");
    hl_def_comp *i2 = ok ? add(&f, "signal.integrator", "integ2") : NULL;
    ok = ok && i2 && hl_def_set_start(f.m, i2, "out", "value", "2", hl_where_none()) == HL_OK;
    ok = ok && wire(&f, "src.out", "integ.in") && wire(&f, "src.out", "integ2.in");
    if (!ok) {
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *t = hl_results_time(f.m);
    const double *y = vals(&f, "integ.out"), *y2 = vals(&f, "integ2.out");
    ENSURE(y && y2);
    ENSURE(n == 513);
    double worst = 0.0;
    for (size_t k = 0; k < n; k++) {
        ENSURE(t[k] == (double)k * DT);
        double ramp = t[k] >= tstep ? A * (t[k] - tstep) : 0.0;
        if (ramp == 0.0) {
            ENSURE(y[k] == 0.0);
        } else {
            ENSURE_REL(y[k], ramp, 1e-12);
            double e = fabs(y[k] / ramp - 1.0);
            worst = e > worst ? e : worst;
        }
        ENSURE_REL(y2[k], 2.0 + ramp, 1e-12);
    }
    fprintf(stderr,
            "step_integrator: %zu samples, out(0.5 s) = %.15g (analytic %.15g), start-2 "
            "integrator %.15g, worst rel err %.3g\n",
            n, y[n - 1], A * (0.5 - tstep), y2[n - 1], worst);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ sources ----------- */

static int test_sources(void)
{
    fx f;
    int ok = fx_open(&f, 1.0);
    hl_def_comp *k = ok ? add(&f, "signal.constant", "k") : NULL;
    ok = ok && set(&f, k, "y", "4.25");
    hl_def_comp *st = ok ? add(&f, "signal.step", "st") : NULL;
    ok = ok && set(&f, st, "y_0", "-1") && set(&f, st, "y_A", "3") &&
         set(&f, st, "t_step", "0.5 s");
    hl_def_comp *rp = ok ? add(&f, "signal.ramp", "rp") : NULL;
    ok = ok && set(&f, rp, "y_0", "1") && set(&f, rp, "y_A", "2") &&
         set(&f, rp, "t_start", "250 ms") && set(&f, rp, "t_end", "0.75");
    hl_def_comp *sn = ok ? add(&f, "signal.sine", "sn") : NULL;
    ok = ok && set(&f, sn, "f", "3 Hz") && set(&f, sn, "y_A", "2") &&
         set(&f, sn, "y_offset", "10 ms") && set(&f, sn, "t_start", "0.125");
    hl_def_comp *sq = ok ? add(&f, "signal.square", "sq") : NULL;
    ok = ok && set(&f, sq, "y_0", "0.5") && set(&f, sq, "y_A", "1.5") && set(&f, sq, "f", "3") &&
         set(&f, sq, "t_start", "0.1");
    hl_def_comp *pu = ok ? add(&f, "signal.pulse", "pu") : NULL;
    ok = ok && set(&f, pu, "y_0", "-1") && set(&f, pu, "y_A", "4") &&
         set(&f, pu, "t_start", "0.3") && set(&f, pu, "t_end", "0.6");
    ok = ok && add(&f, "signal.time", "tm");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *t = hl_results_time(f.m);
    const double *yk = vals(&f, "k.out"), *yst = vals(&f, "st.out"), *yrp = vals(&f, "rp.out");
    const double *ysn = vals(&f, "sn.out"), *ysq = vals(&f, "sq.out"), *ypu = vals(&f, "pu.out");
    const double *ytm = vals(&f, "tm.out");
    ENSURE(yk && yst && yrp && ysn && ysq && ypu && ytm);
    ENSURE(n == NSTEPS + 1);
    const double two_pi = 2.0 * acos(-1.0);
    int pulse_on = 0, square_hi = 0, at_step = 0;
    double sine_err = 0.0, ramp_err = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double ti = t[i];
        ENSURE(ti == (double)i * DT);
        ENSURE(yk[i] == 4.25);
        /* step: switches at t >= t_step; 0.5 s is step 512 exactly */
        ENSURE(yst[i] == (i >= 512 ? 2.0 : -1.0));
        at_step += i == 512 && yst[i] == 2.0;
        /* ramp */
        double r = ti < 0.25 ? 1.0 : ti < 0.75 ? 1.0 + 2.0 * (ti - 0.25) / 0.5 : 3.0;
        ENSURE_NEAR(yrp[i], r, 1e-12);
        ramp_err = fmax(ramp_err, fabs(yrp[i] - r));
        /* sine: y_offset is a time offset (Hopsan) */
        double s = ti < 0.125 ? 0.0 : 2.0 * sin(two_pi * 3.0 * (ti - 0.125 - 0.010));
        ENSURE_NEAR(ysn[i], s, 1e-12);
        sine_err = fmax(sine_err, fabs(ysn[i] - s));
        /* square: high in the first half of each period 1/f after t_start. No step time
         * lies on a half period (0.1 + j/6 is never a multiple of 2^-10). */
        double q;
        if (ti < 0.1) {
            q = 0.5;
        } else {
            double ph = (ti - 0.1) * 3.0;
            q = ph - floor(ph) < 0.5 ? 2.0 : -1.0;
        }
        ENSURE(ysq[i] == q);
        square_hi += q == 2.0;
        /* pulse: on from the step nearest t_start to the step before the one nearest
         * t_end: round(0.3*1024) = 307, round(0.6*1024) = 614 */
        double p = (i >= 307 && i < 614) ? 3.0 : -1.0;
        ENSURE(ypu[i] == p);
        pulse_on += p == 3.0;
        ENSURE(ytm[i] == ti);
    }
    ENSURE(at_step == 1);
    fprintf(stderr,
            "sources: %zu samples each; constant 4.25; step -1 -> 2 at sample 512 (t = %.6g); "
            "ramp max err %.3g, end %.15g; sine max err %.3g, at 1 s %.15g; square %d samples "
            "high; pulse on for %d samples (307..613); time at 1 s = %.17g\n",
            n, t[512], ramp_err, yrp[n - 1], sine_err, ysn[n - 1], square_hi, pulse_on,
            ytm[n - 1]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ arithmetic -------- */

static int test_arithmetic(void)
{
    fx f;
    int ok = fx_open(&f, 0.25);
    hl_def_comp *a = ok ? add(&f, "signal.sine", "a") : NULL;
    ok = ok && set(&f, a, "f", "2") && set(&f, a, "y_A", "1.5");
    hl_def_comp *b = ok ? add(&f, "signal.ramp", "b") : NULL;
    ok = ok && set(&f, b, "y_0", "1") && set(&f, b, "y_A", "2") && set(&f, b, "t_start", "0") &&
         set(&f, b, "t_end", "0.2");
    hl_def_comp *g = ok ? add(&f, "signal.gain", "g") : NULL;
    ok = ok && set(&f, g, "k", "-2.5");
    ok = ok && add(&f, "signal.gain", "gk") && add(&f, "signal.add", "sum") &&
         add(&f, "signal.subtract", "dif") && add(&f, "signal.multiply", "mul") &&
         add(&f, "signal.divide", "quo") && add(&f, "signal.add", "sum1") &&
         add(&f, "signal.multiply", "mul1");
    ok = ok && wire(&f, "a.out", "g.in") && wire(&f, "a.out", "gk.in") &&
         wire(&f, "b.out", "gk.k") && wire(&f, "a.out", "sum.in1") &&
         wire(&f, "b.out", "sum.in2") && wire(&f, "a.out", "dif.in1") &&
         wire(&f, "b.out", "dif.in2") && wire(&f, "a.out", "mul.in1") &&
         wire(&f, "b.out", "mul.in2") && wire(&f, "a.out", "quo.in1") &&
         wire(&f, "b.out", "quo.in2") && wire(&f, "a.out", "sum1.in1") &&
         wire(&f, "a.out", "mul1.in1");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *va = vals(&f, "a.out"), *vb = vals(&f, "b.out"), *vg = vals(&f, "g.out");
    const double *vgk = vals(&f, "gk.out"), *vs = vals(&f, "sum.out"), *vd = vals(&f, "dif.out");
    const double *vm = vals(&f, "mul.out"), *vq = vals(&f, "quo.out");
    const double *vs1 = vals(&f, "sum1.out"), *vm1 = vals(&f, "mul1.out");
    ENSURE(va && vb && vg && vgk && vs && vd && vm && vq && vs1 && vm1);
    ENSURE(n == 257);
    int nonzero = 0;
    for (size_t i = 0; i < n; i++) {
        const double x = va[i], y = vb[i];
        ENSURE(y >= 1.0);
        nonzero += x != 0.0;
        /* same IEEE operations, so the results are bit-identical */
        ENSURE(vg[i] == -2.5 * x);
        ENSURE(vgk[i] == y * x); /* k as an input variable follows b */
        ENSURE(vs[i] == x + y);
        ENSURE(vd[i] == x - y);
        ENSURE(vm[i] == x * y);
        ENSURE(vq[i] == x / y);
        ENSURE(vs1[i] == x); /* unconnected in2 of add holds 0 */
        ENSURE(vm1[i] == x); /* unconnected in2 of multiply holds 1 */
    }
    ENSURE(nonzero > 200);
    size_t j = 100;
    fprintf(stderr,
            "arithmetic: %zu samples bit-exact; at t = %.6g: a = %.12g, b = %.12g, gain %.12g, "
            "k-input gain %.12g, add %.12g, subtract %.12g, multiply %.12g, divide %.12g\n",
            n, hl_results_time(f.m)[j], va[j], vb[j], vg[j], vgk[j], vs[j], vd[j], vm[j], vq[j]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ divide by zero ---- */

static int test_divide_by_zero(void)
{
    /* 1 / (2 -> 0 at 0.25 s): the run stops at the step in2 becomes 0. */
    fx f;
    int ok = fx_open(&f, 0.5);
    hl_def_comp *one = ok ? add(&f, "signal.constant", "one") : NULL;
    ok = ok && set(&f, one, "y", "1");
    hl_def_comp *den = ok ? add(&f, "signal.step", "den") : NULL;
    ok = ok && set(&f, den, "y_0", "2") && set(&f, den, "y_A", "-2") &&
         set(&f, den, "t_step", "0.25");
    ok = ok && add(&f, "signal.divide", "ratio_blk") && wire(&f, "one.out", "ratio_blk.in1") &&
         wire(&f, "den.out", "ratio_blk.in2");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    hl_run_opts o = hl_run_opts_default();
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    hl_status s = hl_model_run(f.m);
    ENSURE(s == HL_ERR_NUMERIC);
    ENSURE(!hl_model_complete(f.m));
    ENSURE(tk_diag_has(f.d, "ratio_blk"));
    ENSURE(tk_diag_has(f.d, "in2"));
    ENSURE(tk_diag_has(f.d, "division by zero"));
    const size_t n = hl_results_nsamples(f.m);
    const double *q = vals(&f, "ratio_blk.out");
    ENSURE(q);
    ENSURE(n == 256); /* samples 0..255; step 256 (t = 0.25 s) failed */
    ENSURE(hl_results_nslots(f.m) == 513);
    for (size_t i = 0; i < n; i++)
        ENSURE(q[i] == 0.5);
    const hl_msg *msg = NULL;
    for (size_t i = 0; i < hl_diag_count(f.d); i++)
        if (hl_diag_get(f.d, i)->status == HL_ERR_NUMERIC)
            msg = hl_diag_get(f.d, i);
    ENSURE(msg && msg->component && strcmp(msg->component, "ratio_blk") == 0);
    ENSURE(msg->variable && strcmp(msg->variable, "in2") == 0);
    char line[1024];
    hl_msg_format(msg, line, sizeof line);
    fprintf(stderr, "divide_by_zero: %s after %zu of %zu samples, last out %.6g; message: %s\n",
            hl_status_name(s), n, hl_results_nslots(f.m), q[n - 1], line);
    fx_close(&f);

    /* in2 = 0 only at initialise: a warning, out starts at 0, the run completes. */
    ok = fx_open(&f, 0.01);
    den = ok ? add(&f, "signal.step", "den") : NULL;
    ok = ok && set(&f, den, "y_A", "2") && set(&f, den, "t_step", "0.5/1024");
    one = ok ? add(&f, "signal.constant", "one") : NULL;
    ok = ok && add(&f, "signal.divide", "ratio_blk") && wire(&f, "one.out", "ratio_blk.in1") &&
         wire(&f, "den.out", "ratio_blk.in2");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    q = vals(&f, "ratio_blk.out");
    ENSURE(q && q[0] == 0.0 && q[1] == 0.5);
    int warned = 0;
    for (size_t i = 0; i < hl_diag_count(f.d); i++) {
        const hl_msg *m = hl_diag_get(f.d, i);
        warned += m->level == HL_LEVEL_WARNING && m->component &&
                  strcmp(m->component, "ratio_blk") == 0;
    }
    ENSURE(warned == 1);
    fprintf(stderr, "divide_by_zero: in2 = 0 at init only: 1 warning, out %g then %g\n", q[0],
            q[1]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ unit delay -------- */

static int test_unit_delay(void)
{
    fx f;
    int ok = fx_open(&f, 0.125);
    /* the delays are added AFTER their sources, so a load-order run would let them read
     * this step's input; the kernel must run them first */
    hl_def_comp *st = ok ? add(&f, "signal.step", "st") : NULL;
    ok = ok && set(&f, st, "y_A", "1") && set(&f, st, "t_step", "64/1024");
    ok = ok && add(&f, "signal.time", "tm");
    ok = ok && add(&f, "signal.unit_delay", "d1") && add(&f, "signal.unit_delay", "d2");
    ok = ok && wire(&f, "st.out", "d1.in") && wire(&f, "tm.out", "d2.in");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *u = vals(&f, "st.out"), *y = vals(&f, "d1.out");
    const double *tt = vals(&f, "tm.out"), *y2 = vals(&f, "d2.out");
    ENSURE(u && y && tt && y2);
    ENSURE(n == 129);
    ENSURE(y[0] == 0.0 && y2[0] == 0.0);
    size_t first_u = 0, first_y = 0;
    for (size_t k = 1; k < n; k++) {
        ENSURE(y[k] == u[k - 1]);
        ENSURE(y2[k] == tt[k - 1]);
        if (!first_u && u[k] == 1.0)
            first_u = k;
        if (!first_y && y[k] == 1.0)
            first_y = k;
    }
    ENSURE(first_u == 64 && first_y == 65);
    fprintf(stderr,
            "unit_delay: step in at sample %zu, out at sample %zu; time delayed: out(%zu) = "
            "%.10g = t(%zu)\n",
            first_u, first_y, n - 1, y2[n - 1], n - 2);
    fx_close(&f);
    return 0;
}

static int test_unit_delay_loop(void)
{
    /* y = u + 0.5 * delay(y): add -> unit_delay -> gain -> add. Accepted, and
     * y_n = u_n + 0.5*y_{n-1}; for a unit step at step 10, y_n = 2*(1 - 0.5^(n-9)). */
    fx f;
    int ok = fx_open(&f, 0.0625);
    hl_def_comp *st = ok ? add(&f, "signal.step", "u") : NULL;
    ok = ok && set(&f, st, "t_step", "10/1024");
    ok = ok && add(&f, "signal.add", "sum") && add(&f, "signal.unit_delay", "z");
    hl_def_comp *g = ok ? add(&f, "signal.gain", "half") : NULL;
    ok = ok && set(&f, g, "k", "0.5");
    ok = ok && wire(&f, "u.out", "sum.in1") && wire(&f, "sum.out", "z.in") &&
         wire(&f, "z.out", "half.in") && wire(&f, "half.out", "sum.in2");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *y = vals(&f, "sum.out"), *zd = vals(&f, "z.out");
    ENSURE(y && zd);
    ENSURE(n == 65);
    double prev = 0.0;
    for (size_t k = 0; k < n; k++) {
        double uk = k >= 10 ? 1.0 : 0.0;
        double expect = uk + 0.5 * prev;
        ENSURE(y[k] == expect);
        if (k >= 10)
            ENSURE_REL(y[k], 2.0 * (1.0 - pow(0.5, (double)(k - 9))), 1e-15);
        if (k > 0)
            ENSURE(zd[k] == y[k - 1]);
        prev = y[k];
    }
    fprintf(stderr, "unit_delay_loop: accepted; y(10) = %.17g, y(11) = %.17g, y(64) = %.17g "
                    "(closed form 2*(1 - 0.5^(n-9)))\n",
            y[10], y[11], y[n - 1]);
    fx_close(&f);
    return 0;
}

static int test_algebraic_loop(void)
{
    fx f;
    int ok = fx_open(&f, 0.01);
    ok = ok && add(&f, "signal.gain", "gain_a") && add(&f, "signal.gain", "gain_b");
    ok = ok && wire(&f, "gain_a.out", "gain_b.in") && wire(&f, "gain_b.out", "gain_a.in");
    if (!ok) {
        fx_close(&f);
        return 1;
    }
    hl_run_opts o = hl_run_opts_default();
    hl_status s = hl_model_init(f.m, &o);
    ENSURE(s == HL_ERR_LOOP);
    const hl_msg *msg = NULL;
    for (size_t i = 0; i < hl_diag_count(f.d); i++)
        if (hl_diag_get(f.d, i)->status == HL_ERR_LOOP)
            msg = hl_diag_get(f.d, i);
    ENSURE(msg);
    char line[1024];
    hl_msg_format(msg, line, sizeof line);
    ENSURE(strstr(line, "gain_a") && strstr(line, "gain_b"));
    fprintf(stderr, "algebraic_loop: %s: %s\n", hl_status_name(s), line);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ table ------------- */

typedef struct {
    char dir[256];
} tmpdir;

static int tmp_make(tmpdir *td)
{
    const char *base = getenv("TMPDIR");
    snprintf(td->dir, sizeof td->dir, "%s/hl_signal_XXXXXX", base && *base ? base : "/tmp");
    return mkdtemp(td->dir) != NULL;
}

static int write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        fprintf(stderr, "cannot write %s: %s\n", path, strerror(errno));
        return 0;
    }
    int ok = fputs(text, fp) >= 0;
    return fclose(fp) == 0 && ok;
}

/* Remove the files the tests wrote and the folder (names known to the tests). */
static void tmp_remove(tmpdir *td)
{
    static const char *const names[] = {"trace.csv", "fine.csv", "bad.csv", "order.csv",
                                        "empty.csv", "sub/trace.csv"};
    char p[512];
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(p, sizeof p, "%s/%s", td->dir, names[i]);
        remove(p);
    }
    snprintf(p, sizeof p, "%s/sub", td->dir);
    rmdir(p);
    rmdir(td->dir);
}

static const char trace_csv[] = "time,pos,\"force\"\n"
                                "s,m,N\n"
                                "# a comment line and a blank line are skipped\n"
                                "\n"
                                "0.1,1.0,10\r\n"
                                "0.2,3.0,-10\n"
                                "0.4,2.0,0\n";

/* Independent piecewise-linear reference over the trace rows (t, y), ends held. */
static double ref_interp(const double *tr, const double *yr, size_t n, double t)
{
    if (t <= tr[0])
        return yr[0];
    if (t >= tr[n - 1])
        return yr[n - 1];
    size_t lo = 0, hi = n - 1; /* tr[lo] <= t < tr[hi] */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (tr[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return yr[lo] + (yr[hi] - yr[lo]) * (t - tr[lo]) / (tr[hi] - tr[lo]);
}

enum { NFINE = 1000 };

static int test_table_interp(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char trace[512], fine[512];
    snprintf(trace, sizeof trace, "%s/trace.csv", td.dir);
    snprintf(fine, sizeof fine, "%s/fine.csv", td.dir);
    ENSURE(write_text(trace, trace_csv));
    /* a fine trace without a header, after a comment line holding ',' (the separator comes
     * from the first content line): t_i = 0.0005*i + 0.013, y_i = 100*sin(7 t_i) */
    static double ft[NFINE], fy[NFINE];
    {
        FILE *fp = fopen(fine, "w");
        ENSURE(fp);
        fputs("# 1000 rows, ';'-separated, no header, t [s]; 100*sin(7 t), a, b\n", fp);
        for (int i = 0; i < NFINE; i++) {
            ft[i] = 0.0005 * i + 0.013;
            fprintf(fp, "%.17g;%.17g\n", ft[i], 100.0 * sin(7.0 * ft[i]));
        }
        fclose(fp);
        /* the reference reads back exactly what the file holds */
        fp = fopen(fine, "r");
        ENSURE(fp);
        ENSURE(fscanf(fp, "%*[^\n]\n") == 0);
        for (int i = 0; i < NFINE; i++)
            ENSURE(fscanf(fp, "%lf;%lf", &ft[i], &fy[i]) == 2);
        fclose(fp);
    }
    fx f;
    int ok = fx_open(&f, 0.5);
    hl_def_comp *a = ok ? add(&f, "signal.table", "pos") : NULL;
    ok = ok && set(&f, a, "file", trace) && set(&f, a, "column", "pos");
    hl_def_comp *b = ok ? add(&f, "signal.table", "force") : NULL;
    ok = ok && set(&f, b, "file", trace) && set(&f, b, "column", "3") &&
         set(&f, b, "time_column", "time");
    hl_def_comp *c = ok ? add(&f, "signal.table", "fine") : NULL;
    ok = ok && set(&f, c, "file", fine) && set(&f, c, "column", "2");
    if (!ok) {
        tmp_remove(&td);
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const size_t n = hl_results_nsamples(f.m);
    const double *t = hl_results_time(f.m);
    const double *ya = vals(&f, "pos.out"), *yb = vals(&f, "force.out");
    const double *yc = vals(&f, "fine.out");
    ENSURE(ya && yb && yc);
    ENSURE(n == 513);
    const double tr[] = {0.1, 0.2, 0.4}, pa[] = {1.0, 3.0, 2.0}, pb[] = {10.0, -10.0, 0.0};
    double worst_a = 0, worst_b = 0, worst_c = 0;
    for (size_t i = 0; i < n; i++) {
        double ea = ref_interp(tr, pa, 3, t[i]), eb = ref_interp(tr, pb, 3, t[i]);
        double ec = ref_interp(ft, fy, NFINE, t[i]);
        ENSURE_NEAR(ya[i], ea, 1e-12);
        ENSURE_NEAR(yb[i], eb, 1e-11);
        ENSURE_NEAR(yc[i], ec, 1e-11);
        worst_a = fmax(worst_a, fabs(ya[i] - ea));
        worst_b = fmax(worst_b, fabs(yb[i] - eb));
        worst_c = fmax(worst_c, fabs(yc[i] - ec));
    }
    /* ends held, and a point in the middle of the second interval: t = 0.3 -> 2.5 */
    ENSURE(ya[0] == 1.0 && ya[50] == 1.0 && ya[n - 1] == 2.0 && yb[n - 1] == 0.0);
    size_t i03 = (size_t)floor(0.3 / DT + 0.5);
    ENSURE_NEAR(ya[i03], 3.0 - (t[i03] - 0.2) / 0.2, 1e-12);
    fprintf(stderr,
            "table_interp: %zu samples; pos: %.15g at t=0, %.15g at t=%.6g, %.15g at 0.5 s "
            "(held); force max err %.3g; pos max err %.3g; 1000-row trace max err %.3g, "
            "fine(0.25 s) = %.12g\n",
            n, ya[0], ya[i03], t[i03], ya[n - 1], worst_b, worst_a, worst_c, yc[256]);
    fx_close(&f);
    tmp_remove(&td);
    return 0;
}

static int test_table_relative(void)
{
    /* A relative file is relative to the folder of the file that defined the component. */
    tmpdir td;
    ENSURE(tmp_make(&td));
    char sub[512], trace[512], model[512];
    snprintf(sub, sizeof sub, "%s/sub", td.dir);
    ENSURE(mkdir(sub, 0700) == 0);
    snprintf(trace, sizeof trace, "%s/sub/trace.csv", td.dir);
    snprintf(model, sizeof model, "%s/model.hlx", td.dir);
    ENSURE(write_text(trace, trace_csv));
    fx f;
    int ok = fx_open(&f, 0.5);
    hl_def_comp *a = NULL;
    ok = ok && hl_def_add_component(f.m, hl_model_root(f.m), "signal.table", "pos",
                                    hl_where_file(model, 7), &a) == HL_OK;
    ok = ok && set(&f, a, "file", "sub/trace.csv") && set(&f, a, "column", "pos");
    if (!ok) {
        tk_print_diag(f.d);
        tmp_remove(&td);
        fx_close(&f);
        return 1;
    }
    ENSURE_OK(init_run(&f), f.d);
    const double *ya = vals(&f, "pos.out");
    const size_t n = hl_results_nsamples(f.m);
    ENSURE(ya && n == 513);
    ENSURE(ya[0] == 1.0 && ya[n - 1] == 2.0);
    ENSURE_NEAR(ya[154], 1.0 + 2.0 * (154 * DT - 0.1) / 0.1, 1e-12);
    fprintf(stderr, "table_relative: 'sub/trace.csv' from %s read; out(%.6g) = %.15g\n", model,
            154 * DT, ya[154]);
    fx_close(&f);
    tmp_remove(&td);
    return 0;
}

/* Build a one-table model on `file` (column `column`), initialise it, and check the status
 * and that the messages contain every needle. */
static int table_fails(const char *file, const char *column, hl_status want,
                       const char *const *needles, const char *label)
{
    fx f;
    int ok = fx_open(&f, 0.01);
    hl_def_comp *a = ok ? add(&f, "signal.table", "trace_in") : NULL;
    ok = ok && set(&f, a, "file", file) && set(&f, a, "column", column);
    ENSURE(ok);
    hl_run_opts o = hl_run_opts_default();
    hl_status s = hl_model_init(f.m, &o);
    if (s != want) {
        fprintf(stderr, "%s: got %s, expected %s\n", label, hl_status_name(s),
                hl_status_name(want));
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    /* a needle "!TEXT": no message may contain TEXT (a data file's content is never
     * quoted: docs/robustness.md, "Trust") */
    for (const char *const *nd = needles; *nd; nd++) {
        int absent = (*nd)[0] == '!';
        if (tk_diag_has(f.d, *nd + absent) == absent) {
            fprintf(stderr, "%s: %s message contains '%s'\n", label, absent ? "a" : "no",
                    *nd + absent);
            tk_print_diag(f.d);
            fx_close(&f);
            return 1;
        }
    }
    ENSURE(tk_diag_has(f.d, "trace_in"));
    const hl_msg *msg = NULL;
    for (size_t i = 0; i < hl_diag_count(f.d); i++)
        if (hl_diag_get(f.d, i)->status == want)
            msg = hl_diag_get(f.d, i);
    ENSURE(msg);
    char line[1024];
    hl_msg_format(msg, line, sizeof line);
    fprintf(stderr, "%s: %s: %s\n", label, hl_status_name(s), line);
    fx_close(&f);
    return 0;
}

static int test_table_missing(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512];
    snprintf(path, sizeof path, "%s/missing.csv", td.dir);
    const char *needles[] = {path, strerror(ENOENT), NULL};
    int r = table_fails(path, "2", HL_ERR_IO, needles, "table_missing");
    tmp_remove(&td);
    return r;
}

static int test_table_bad_number(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512], where[600];
    snprintf(path, sizeof path, "%s/bad.csv", td.dir);
    ENSURE(write_text(path, "time,pos\ns,m\n0,1\n0.1,2\n0.2,2..5\n0.3,4\n"));
    snprintf(where, sizeof where, "%s:5:2", path);
    const char *needles[] = {where, "not a number (4 characters)", "!2..5", NULL};
    int r = table_fails(path, "pos", HL_ERR_PARSE, needles, "table_bad_number");
    tmp_remove(&td);
    return r;
}

static int test_table_time_order(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512], where[600];
    snprintf(path, sizeof path, "%s/order.csv", td.dir);
    ENSURE(write_text(path, "time,pos\n0,1\n0.1,2\n0.3,3\n0.3,4\n0.5,5\n"));
    snprintf(where, sizeof where, "%s:5:", path);
    const char *needles[] = {where, "increase", "!0.3", NULL};
    int r = table_fails(path, "pos", HL_ERR_PARSE, needles, "table_time_order");
    tmp_remove(&td);
    return r;
}

static int test_table_unknown_column(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512], where[600];
    snprintf(path, sizeof path, "%s/trace.csv", td.dir);
    ENSURE(write_text(path, trace_csv));
    snprintf(where, sizeof where, "%s:1:", path);
    const char *needles[] = {where, "'velocity'", "the 3 of the header row", "!'time'",
                             "!'pos'", "!'force'", NULL};
    int r = table_fails(path, "velocity", HL_ERR_UNKNOWN_NAME, needles,
                        "table_unknown_column");
    tmp_remove(&td);
    return r;
}

static int test_table_empty(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512];
    snprintf(path, sizeof path, "%s/empty.csv", td.dir);
    ENSURE(write_text(path, "time,pos\ns,m\n"));
    const char *needles[] = {path, "no data rows", NULL};
    int r = table_fails(path, "pos", HL_ERR_PARSE, needles, "table_empty");
    tmp_remove(&td);
    return r;
}

/* ------------------------------------------------------------------ type tables ------- */

static int test_types(void)
{
    /* every type registers, is an S block with a summary and equations, and each signal
     * port and parameter has a unit string */
    hl_diag *d = hl_diag_create();
    ENSURE(d);
    hl_registry *r = hl_registry_create(d);
    ENSURE(r);
    ENSURE_OK(hl_registry_add_all(r, hl_signal_types, "built-in", d), d);
    size_t n = 0;
    for (const hl_type *const *t = hl_signal_types; *t; t++, n++) {
        ENSURE(hl_registry_find(r, (*t)->name) == *t);
        ENSURE((*t)->kind == HL_KIND_S);
        ENSURE((*t)->summary && (*t)->equations);
        ENSURE(strncmp((*t)->name, "signal.", 7) == 0);
        for (int p = 0; p < (*t)->nports; p++)
            ENSURE((*t)->ports[p].unit && (*t)->ports[p].summary);
        for (int p = 0; p < (*t)->nparams; p++)
            ENSURE((*t)->params[p].unit && (*t)->params[p].summary);
    }
    /* the 15 blocks of the kernel issue are among them (later issues add more) */
    static const char *const first[] = {"constant", "step", "ramp", "sine", "square", "pulse",
                                        "gain", "add", "subtract", "multiply", "divide",
                                        "integrator", "unit_delay", "time", "table"};
    for (size_t i = 0; i < sizeof first / sizeof first[0]; i++) {
        char nm[64];
        snprintf(nm, sizeof nm, "signal.%s", first[i]);
        ENSURE(hl_registry_find(r, nm) != NULL);
    }
    ENSURE(n >= 15);
    const hl_type *ud = hl_registry_find(r, "signal.unit_delay");
    ENSURE(ud && (ud->ports[hl_type_port_index(ud, "in")].flags & HL_PORT_NO_FEEDTHROUGH));
    fprintf(stderr, "types: %zu signal types registered\n", n);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"step_integrator", test_step_integrator},
    {"sources", test_sources},
    {"arithmetic", test_arithmetic},
    {"divide_by_zero", test_divide_by_zero},
    {"unit_delay", test_unit_delay},
    {"unit_delay_loop", test_unit_delay_loop},
    {"algebraic_loop", test_algebraic_loop},
    {"table_interp", test_table_interp},
    {"table_relative", test_table_relative},
    {"table_missing", test_table_missing},
    {"table_bad_number", test_table_bad_number},
    {"table_time_order", test_table_time_order},
    {"table_unknown_column", test_table_unknown_column},
    {"table_empty", test_table_empty},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
