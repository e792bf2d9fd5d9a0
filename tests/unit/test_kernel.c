/* hoplite kernel tests: units, expressions, overrides, time and samples, determinism across
 * runs and thread counts, subsystems, start values, numerical-failure handling and the
 * conformance of every registered type. */
#include <fenv.h>
#include <sched.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixture.h"

/* ---------------------------------------------------------------- units ------------- */

static int quantity(const hl_registry *r, const char *text, const char *unit, double *v)
{
    return hl_registry_quantity(r, text, unit, v, NULL, hl_where_none()) == HL_OK;
}

static int test_units(void)
{
    fx f;
    if (fx_open(&f, "units"))
        return 1;
    double v = 0;
    ENSURE(quantity(f.r, "210 bar", "Pa", &v));
    ENSURE_REL(v, 2.1e7, 1e-12);
    ENSURE(quantity(f.r, "20 L/min", "m^3/s", &v));
    ENSURE_REL(v, 20e-3 / 60.0, 1e-12);
    ENSURE(quantity(f.r, "1.4 L", "m^3", &v));
    ENSURE(v == 1.4e-3); /* decimal values stay decimal (no 1.4000000000000002e-3) */
    ENSURE(quantity(f.r, "1 L", "m^3", &v));
    ENSURE(v == 1e-3);
    ENSURE(quantity(f.r, "6 L/min", "m^3/s", &v));
    ENSURE(v == 1e-4);
    ENSURE(quantity(f.r, "45 mm", "m", &v));
    ENSURE_REL(v, 0.045, 1e-12);
    ENSURE(quantity(f.r, "-0.05 mm", "m", &v));
    ENSURE_REL(v, -5e-5, 1e-12);
    ENSURE(quantity(f.r, "10 cm3/rev", "m^3/rev", &v));
    ENSURE_REL(v, 1e-5, 1e-12);
    ENSURE(quantity(f.r, "10 cm3/rev", "m^3/rad", &v));
    ENSURE_REL(v, 1e-5 / (2 * M_PI), 1e-12);
    ENSURE(quantity(f.r, "1560 rpm", "rad/s", &v));
    ENSURE_REL(v, 1560 * 2 * M_PI / 60, 1e-12);
    ENSURE(quantity(f.r, "90 deg", "rad", &v));
    ENSURE_REL(v, M_PI / 2, 1e-12);
    ENSURE(quantity(f.r, "10 %", "", &v));
    ENSURE_REL(v, 0.1, 1e-12);
    ENSURE(quantity(f.r, "3", "m^3", &v)); /* a plain number is SI */
    ENSURE_REL(v, 3.0, 0);
    ENSURE(quantity(f.r, "2*(1+2)^2", "", &v));
    ENSURE_REL(v, 18.0, 1e-15);
    /* wrong dimension and unknown unit */
    hl_diag_clear(f.d);
    ENSURE(hl_registry_quantity(f.r, "3 bar", "m^3", &v, f.d, hl_where_file("x.xml", 7)) ==
           HL_ERR_UNIT);
    ENSURE(tk_diag_has(f.d, "x.xml:7"));
    /* UDUNITS would convert a reciprocal unit by inverting the value: refused */
    ENSURE(hl_registry_quantity(f.r, "2 Hz", "s", &v, f.d, hl_where_none()) == HL_ERR_UNIT);
    ENSURE(hl_registry_quantity(f.r, "1/(4 s)", "s", &v, f.d, hl_where_none()) == HL_ERR_UNIT);
    ENSURE(quantity(f.r, "1/(4 s)", "Hz", &v));
    ENSURE_REL(v, 0.25, 1e-15);
    ENSURE(quantity(f.r, "p_unused_number * 0 + 3 s", "s", &v) == 0); /* unknown name */
    /* datasheet leakage units */
    ENSURE(quantity(f.r, "0.00035 (L/min)/bar", "m^3/(s*Pa)", &v));
    ENSURE_REL(v, 0.00035e-3 / 60 / 1e5, 1e-12);
    ENSURE(quantity(f.r, "0.00035 L/(min*bar)", "m^3/(s*Pa)", &v));
    ENSURE_REL(v, 0.00035e-3 / 60 / 1e5, 1e-12);
    ENSURE(quantity(f.r, "2*(3 bar)", "Pa", &v));
    ENSURE_REL(v, 6e5, 1e-12);
    ENSURE(quantity(f.r, "200.5 s/1024", "s", &v));
    ENSURE_REL(v, 200.5 / 1024, 1e-15);
    ENSURE(hl_registry_quantity(f.r, "5 furlongz", "m", &v, f.d, hl_where_none()) ==
           HL_ERR_UNIT);
    ENSURE(hl_registry_quantity(f.r, "nan", "m", &v, f.d, hl_where_none()) != HL_OK);
    ENSURE(hl_registry_quantity(f.r, "1e400", "m", &v, f.d, hl_where_none()) != HL_OK);
    ENSURE(hl_registry_quantity(f.r, "(((1)", "", &v, f.d, hl_where_none()) == HL_ERR_EXPR);
    fx_close(&f);
    return 0;
}

/* ---------------------------------------------------------------- a small circuit --- */

/* source --orifice-- volume --orifice-- tank, chained n times. */
static void chain(fx *f, int n)
{
    hl_def_comp *src = fx_add(f, "hydraulic.pressure_source", "src");
    fx_set(f, src, "p", "100 bar");
    char prev[64] = "src.P1";
    for (int i = 0; i < n; i++) {
        char on[32], vn[32], a[64], b[64];
        snprintf(on, sizeof on, "o%d", i);
        snprintf(vn, sizeof vn, "v%d", i);
        hl_def_comp *o = fx_add(f, "hydraulic.laminar_orifice", on);
        fx_set(f, o, "Kc", "1e-11");
        hl_def_comp *v = fx_add(f, "hydraulic.volume", vn);
        fx_set(f, v, "V", "0.5 L");
        snprintf(a, sizeof a, "%s.P1", on);
        fx_con(f, prev, a);
        snprintf(a, sizeof a, "%s.P2", on);
        snprintf(b, sizeof b, "%s.P1", vn);
        fx_con(f, a, b);
        snprintf(prev, sizeof prev, "%s.P2", vn);
    }
    hl_def_comp *o = fx_add(f, "hydraulic.laminar_orifice", "oend");
    fx_set(f, o, "Kc", "1e-11");
    fx_add(f, "hydraulic.tank", "tank");
    fx_con(f, prev, "oend.P1");
    fx_con(f, "oend.P2", "tank.P1");
}

static int run_chain(int n, int threads, unsigned long long *hash, size_t *nsamples)
{
    fx f;
    if (fx_open(&f, "chain"))
        return 1;
    chain(&f, n);
    fx_sim(&f, 0.0, 0.05, 1e-5, 501);
    ENSURE(f.st == HL_OK);
    hl_run_opts o = hl_run_opts_default();
    o.threads = threads;
    o.exact_threads = 1;
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    ENSURE(hl_model_threads_used(f.m) == threads);
    ENSURE_OK(hl_model_run(f.m), f.d);
    ENSURE(hl_model_complete(f.m));
    *hash = hl_results_hash(f.m);
    *nsamples = hl_results_nsamples(f.m);
    fx_close(&f);
    return 0;
}

static int test_determinism(void)
{
    unsigned long long h1, h2, h3, h4;
    size_t n1, n2, n3, n4;
    ENSURE(run_chain(40, 1, &h1, &n1) == 0);
    ENSURE(run_chain(40, 1, &h2, &n2) == 0);
    ENSURE(run_chain(40, 2, &h3, &n3) == 0);
    ENSURE(run_chain(40, 3, &h4, &n4) == 0);
    ENSURE(n1 == 501 && n2 == n1 && n3 == n1 && n4 == n1);
    ENSURE(h1 == h2);
    ENSURE(h1 == h3);
    ENSURE(h1 == h4);
    return 0;
}

/* On one processor the threads of a pool cannot all run at once: the running thread takes
 * the others' shares (and sometimes waits for a share whose thread lost the processor in
 * the middle of it). The results must be the same. (A pool that met at barriers waited
 * for the scheduler at each: 20,000 steps of Hopsan's bouncing ball on one processor took
 * 39 s against 0.5 s; a test does not time it.) */
static int test_determinism_one_cpu(void)
{
    cpu_set_t one;
    CPU_ZERO(&one);
    cpu_set_t have;
    ENSURE(sched_getaffinity(0, sizeof have, &have) == 0);
    int cpu = 0;
    while (cpu < CPU_SETSIZE && !CPU_ISSET(cpu, &have))
        cpu++;
    CPU_SET(cpu, &one);
    ENSURE(sched_setaffinity(0, sizeof one, &one) == 0);
    unsigned long long h1, h2, h3;
    size_t n1, n2, n3;
    ENSURE(run_chain(40, 1, &h1, &n1) == 0);
    ENSURE(run_chain(40, 2, &h2, &n2) == 0);
    ENSURE(run_chain(40, 3, &h3, &n3) == 0);
    ENSURE(sched_setaffinity(0, sizeof have, &have) == 0);
    ENSURE(n1 == 501 && n2 == n1 && n3 == n1);
    ENSURE(h1 == h2 && h1 == h3);
    return 0;
}

static int test_auto_threads(void)
{
    /* a small model asked for 2 threads uses 1 and says so */
    fx f;
    if (fx_open(&f, "small"))
        return 1;
    chain(&f, 3);
    hl_run_opts o = hl_run_opts_default();
    o.threads = 2;
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    ENSURE(hl_model_threads_used(f.m) == 1);
    ENSURE(tk_diag_has(f.d, "using 1 thread instead of 2"));
    fx_close(&f);
    return 0;
}

static int test_time_and_samples(void)
{
    fx f;
    if (fx_open(&f, "time"))
        return 1;
    hl_def_comp *t = fx_add(&f, "signal.time", "clock");
    (void)t;
    fx_sim(&f, 0.0, 1.0, 1e-3, 11);
    ENSURE_OK(fx_run(&f), f.d);
    ENSURE(hl_model_steps_total(f.m) == 1000);
    ENSURE(hl_model_steps_done(f.m) == 1000);
    ENSURE(fx_n(&f) == 11);
    const double *tv = fx_time(&f);
    const double *clk = fx_var(&f, "clock.out");
    ENSURE(clk);
    /* the time accumulates by repeated addition: compare with the same sum */
    double acc = 0.0;
    size_t k = 0;
    for (long s = 0; s <= 1000; s++) {
        if (s == (long)(k * 100)) {
            ENSURE(tv[k] == acc);
            ENSURE(clk[k] == acc);
            k++;
        }
        acc += 1e-3;
    }
    ENSURE(k == 11);
    fx_close(&f);

    /* more samples than steps: one sample per step, first and last included */
    if (fx_open(&f, "time2"))
        return 1;
    fx_add(&f, "signal.time", "clock");
    fx_sim(&f, 0.0, 0.01, 1e-3, 1000);
    ENSURE_OK(fx_run(&f), f.d);
    ENSURE(fx_n(&f) == 11);
    ENSURE_NEAR(fx_time(&f)[10], 0.01, 1e-15);
    fx_close(&f);

    /* number of steps rounds: (stop-start)/dt = 2.5e-3/1e-3 -> floor(2.5 + 0.5) = 3 */
    if (fx_open(&f, "time3"))
        return 1;
    fx_add(&f, "signal.time", "clock");
    fx_sim(&f, 0.0, 2.5e-3, 1e-3, 100);
    ENSURE_OK(fx_run(&f), f.d);
    ENSURE(hl_model_steps_total(f.m) == 3);
    fx_close(&f);
    return 0;
}

/* ---------------------------------------------------------------- parameters -------- */

static int test_expressions(void)
{
    fx f;
    if (fx_open(&f, "expr"))
        return 1;
    hl_def_system *root = hl_model_root(f.m);
    ENSURE_OK(hl_def_add_param(f.m, root, "d", "50 mm", hl_where_none()), f.d);
    ENSURE_OK(hl_def_add_param(f.m, root, "area", "pi*d^2/4", hl_where_none()), f.d);
    ENSURE_OK(hl_def_add_param(f.m, root, "p_sys", "200 bar", hl_where_none()), f.d);
    hl_def_comp *src = fx_add(&f, "hydraulic.pressure_source", "src");
    fx_set(&f, src, "p", "p_sys/2");
    hl_def_comp *o = fx_add(&f, "hydraulic.turbulent_orifice", "orif");
    fx_set(&f, o, "A", "area*0.01");
    fx_add(&f, "hydraulic.tank", "tank");
    fx_con(&f, "src.P1", "orif.P1");
    fx_con(&f, "orif.P2", "tank.P1");
    fx_sim(&f, 0, 1e-3, 1e-4, 3);
    ENSURE_OK(fx_run(&f), f.d);
    int found = 0;
    for (size_t i = 0; i < hl_model_nparams(f.m); i++) {
        const char *n = hl_model_param_name(f.m, i);
        if (strcmp(n, "orif.A") == 0) {
            ENSURE_REL(hl_model_param_value(f.m, i), M_PI * 0.05 * 0.05 / 4 * 0.01, 1e-12);
            found++;
        } else if (strcmp(n, "src.p") == 0) {
            ENSURE_REL(hl_model_param_value(f.m, i), 1e7, 1e-12);
            found++;
        } else if (strcmp(n, "p_sys") == 0) {
            ENSURE_REL(hl_model_param_value(f.m, i), 2e7, 1e-12);
            found++;
        }
    }
    ENSURE(found == 3);
    fx_close(&f);
    return 0;
}

static int init_fails(fx *f, hl_status want, const char *needle)
{
    hl_run_opts o = hl_run_opts_default();
    hl_status s = f->st != HL_OK ? f->st : hl_model_init(f->m, &o);
    if (s != want || !tk_diag_has(f->d, needle)) {
        fprintf(stderr, "got %s, expected %s with '%s':\n", hl_status_name(s),
                hl_status_name(want), needle);
        tk_print_diag(f->d);
        return 1;
    }
    return 0;
}

static void one_orifice(fx *f, const char *kc)
{
    hl_def_comp *src = fx_add(f, "hydraulic.pressure_source", "src");
    (void)src;
    hl_def_comp *o = fx_add(f, "hydraulic.laminar_orifice", "orif");
    fx_set(f, o, "Kc", kc);
    fx_add(f, "hydraulic.tank", "tank");
    fx_con(f, "src.P1", "orif.P1");
    fx_con(f, "orif.P2", "tank.P1");
}

static int test_expression_errors(void)
{
    fx f;
    /* undefined name */
    if (fx_open(&f, "e1"))
        return 1;
    one_orifice(&f, "k_undefined*2");
    ENSURE(init_fails(&f, HL_ERR_EXPR, "undefined name 'k_undefined'") == 0);
    ENSURE(tk_diag_has(f.d, "orif"));
    fx_close(&f);
    /* a cycle */
    if (fx_open(&f, "e2"))
        return 1;
    hl_def_add_param(f.m, hl_model_root(f.m), "a", "2*b", hl_where_file("m.xml", 3));
    hl_def_add_param(f.m, hl_model_root(f.m), "b", "a+1", hl_where_file("m.xml", 4));
    one_orifice(&f, "a");
    ENSURE(init_fails(&f, HL_ERR_EXPR, "parameter cycle") == 0);
    ENSURE(tk_diag_has(f.d, "a -> b -> a") || tk_diag_has(f.d, "b -> a -> b"));
    ENSURE(tk_diag_has(f.d, "m.xml:"));
    fx_close(&f);
    /* wrong dimension through a parameter */
    if (fx_open(&f, "e3"))
        return 1;
    hl_def_add_param(f.m, hl_model_root(f.m), "p", "10 bar", hl_where_none());
    one_orifice(&f, "p");
    ENSURE(init_fails(&f, HL_ERR_UNIT, "expected a value in") == 0);
    fx_close(&f);
    /* adding incompatible units */
    if (fx_open(&f, "e4"))
        return 1;
    hl_def_add_param(f.m, hl_model_root(f.m), "p", "10 bar", hl_where_none());
    hl_def_add_param(f.m, hl_model_root(f.m), "l", "1 m", hl_where_none());
    hl_def_add_param(f.m, hl_model_root(f.m), "s", "p + l", hl_where_none());
    one_orifice(&f, "1e-11");
    ENSURE(init_fails(&f, HL_ERR_UNIT, "incompatible units") == 0);
    fx_close(&f);
    /* out of range */
    if (fx_open(&f, "e5"))
        return 1;
    one_orifice(&f, "-1");
    ENSURE(init_fails(&f, HL_ERR_RANGE, "outside its range") == 0);
    fx_close(&f);
    return 0;
}

static int test_override(void)
{
    fx f;
    if (fx_open(&f, "ov"))
        return 1;
    hl_def_add_param(f.m, hl_model_root(f.m), "p_sys", "100 bar", hl_where_none());
    hl_def_comp *src = fx_add(&f, "hydraulic.pressure_source", "src");
    fx_set(&f, src, "p", "p_sys");
    hl_def_comp *o = fx_add(&f, "hydraulic.laminar_orifice", "orif");
    fx_set(&f, o, "Kc", "1e-11");
    fx_add(&f, "hydraulic.tank", "tank");
    fx_con(&f, "src.P1", "orif.P1");
    fx_con(&f, "orif.P2", "tank.P1");
    fx_sim(&f, 0, 1e-3, 1e-4, 3);
    ENSURE_OK(hl_model_override_arg(f.m, "p_sys=51 bar", hl_where_none()), f.d);
    ENSURE_OK(hl_model_override_arg(f.m, "orif.Kc = 2e-11", hl_where_none()), f.d);
    ENSURE(hl_model_override_arg(f.m, "orif.nope=1", hl_where_none()) == HL_ERR_UNKNOWN_NAME);
    ENSURE(hl_model_override_arg(f.m, "nobody.Kc=1", hl_where_none()) == HL_ERR_UNKNOWN_NAME);
    ENSURE(hl_model_override_arg(f.m, "p_other=1", hl_where_none()) == HL_ERR_UNKNOWN_NAME);
    ENSURE(hl_model_override_arg(f.m, "garbage", hl_where_none()) == HL_ERR_USAGE);
    ENSURE_OK(fx_run(&f), f.d);
    const double *q = fx_var(&f, "orif.P2.q");
    ENSURE(q);
    ENSURE_REL(q[fx_n(&f) - 1], 2e-11 * (51e5 - 1e5), 1e-9);
    fx_close(&f);
    return 0;
}

static int test_start_values(void)
{
    fx f;
    if (fx_open(&f, "start"))
        return 1;
    hl_def_comp *q = fx_add(&f, "hydraulic.flow_source", "fs");
    fx_set(&f, q, "q", "0");
    hl_def_comp *v = fx_add(&f, "hydraulic.volume", "vol");
    fx_start(&f, v, "P1", "p", "50 bar");
    fx_start(&f, v, "P2", "p", "50 bar");
    hl_def_comp *q2 = fx_add(&f, "hydraulic.flow_source", "fs2");
    fx_set(&f, q2, "q", "0");
    fx_con(&f, "fs.P1", "vol.P1");
    fx_con(&f, "vol.P2", "fs2.P1");
    fx_sim(&f, 0, 1e-2, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p = fx_var(&f, "vol.P1.p");
    ENSURE(p);
    for (size_t i = 0; i < fx_n(&f); i++)
        ENSURE_REL(p[i], 50e5, 1e-12);
    fx_close(&f);
    return 0;
}

/* ---------------------------------------------------------------- subsystems -------- */

/* A subsystem holding orifice + volume + orifice with Q boundary ports, fed from outside
 * by a pressure source and drained to a tank; the same circuit flat must give the same
 * steady flow, and a finer subsystem step must also run. */
static int sub_circuit(double sub_step, double *qout, int flat)
{
    fx f;
    if (fx_open(&f, "sub"))
        return 1;
    hl_def_system *root = hl_model_root(f.m);
    hl_def_comp *src = fx_add(&f, "hydraulic.pressure_source", "src");
    fx_set(&f, src, "p", "100 bar");
    fx_add(&f, "hydraulic.tank", "tank");
    hl_def_system *s = root;
    const char *pre = "";
    if (!flat) {
        hl_def_comp *item = NULL;
        ENSURE_OK(hl_def_add_subsystem(f.m, root, "load", NULL, hl_where_none(), &item), f.d);
        s = item->sub;
        s->step = sub_step;
        ENSURE_OK(hl_def_add_param(f.m, s, "kc", "1e-11", hl_where_none()), f.d);
        ENSURE_OK(hl_def_add_port(f.m, s, "A", hl_where_none(), NULL), f.d);
        ENSURE_OK(hl_def_add_port(f.m, s, "B", hl_where_none(), NULL), f.d);
        pre = "load.";
    } else {
        ENSURE_OK(hl_def_add_param(f.m, s, "kc", "1e-11", hl_where_none()), f.d);
    }
    hl_def_comp *c = NULL;
    ENSURE_OK(hl_def_add_component(f.m, s, "hydraulic.laminar_orifice", "o1", hl_where_none(), &c), f.d);
    hl_def_set_param(f.m, c, "Kc", "kc", hl_where_none());
    ENSURE_OK(hl_def_add_component(f.m, s, "hydraulic.volume", "v", hl_where_none(), &c), f.d);
    hl_def_set_param(f.m, c, "V", "0.1 L", hl_where_none());
    ENSURE_OK(hl_def_add_component(f.m, s, "hydraulic.laminar_orifice", "o2", hl_where_none(), &c), f.d);
    hl_def_set_param(f.m, c, "Kc", "kc", hl_where_none());
    hl_def_add_connect(f.m, s, "o1.P2", "v.P1", hl_where_none());
    hl_def_add_connect(f.m, s, "v.P2", "o2.P1", hl_where_none());
    if (!flat) {
        hl_def_add_connect(f.m, s, "A", "o1.P1", hl_where_none());
        hl_def_add_connect(f.m, s, "B", "o2.P2", hl_where_none());
        fx_con(&f, "src.P1", "load.A");
        fx_con(&f, "load.B", "tank.P1");
    } else {
        fx_con(&f, "src.P1", "o1.P1");
        fx_con(&f, "o2.P2", "tank.P1");
    }
    char lv[64];
    snprintf(lv, sizeof lv, "%so2.P2.q", pre);
    fx_log(&f, lv);
    fx_sim(&f, 0, 0.2, 1e-4, 5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *q = fx_var(&f, lv);
    ENSURE(q);
    *qout = q[fx_n(&f) - 1];
    fx_close(&f);
    return 0;
}

static int test_subsystem(void)
{
    double qflat, qsub, qfine;
    ENSURE(sub_circuit(0, &qflat, 1) == 0);
    ENSURE(sub_circuit(0, &qsub, 0) == 0);
    ENSURE(sub_circuit(2.5e-5, &qfine, 0) == 0);
    /* steady state: two equal orifices in series, q = Kc*dp/2 */
    double qa = 1e-11 * (100e5 - 1e5) / 2;
    ENSURE_REL(qflat, qa, 1e-6);
    ENSURE_REL(qsub, qflat, 1e-12);
    ENSURE_REL(qfine, qa, 1e-6);
    return 0;
}

static int test_subsystem_errors(void)
{
    fx f;
    if (fx_open(&f, "suberr"))
        return 1;
    hl_def_system *root = hl_model_root(f.m);
    hl_def_comp *item = NULL;
    hl_def_add_subsystem(f.m, root, "mix", NULL, hl_where_file("top.xml", 9), &item);
    hl_def_system *s = item->sub;
    hl_def_add_port(f.m, s, "A", hl_where_none(), NULL);
    hl_def_add_port(f.m, s, "B", hl_where_none(), NULL);
    hl_def_comp *c = NULL;
    hl_def_add_component(f.m, s, "hydraulic.volume", "v", hl_where_none(), &c);
    hl_def_add_component(f.m, s, "hydraulic.laminar_orifice", "o", hl_where_none(), &c);
    hl_def_add_connect(f.m, s, "v.P2", "o.P1", hl_where_none());
    hl_def_add_connect(f.m, s, "A", "v.P1", hl_where_none());
    hl_def_add_connect(f.m, s, "B", "o.P2", hl_where_none());
    fx_add(&f, "hydraulic.laminar_orifice", "oa");
    fx_add(&f, "hydraulic.tank", "tb");
    fx_add(&f, "hydraulic.pressure_source", "ps");
    fx_con(&f, "ps.P1", "oa.P1");
    fx_con(&f, "oa.P2", "mix.A");
    fx_con(&f, "mix.B", "tb.P1");
    ENSURE(init_fails(&f, HL_ERR_CONNECT, "both C and Q ports at its boundary") == 0);
    ENSURE(tk_diag_has(f.d, "top.xml:9"));
    fx_close(&f);
    /* a step that does not divide the parent's */
    if (fx_open(&f, "substep"))
        return 1;
    root = hl_model_root(f.m);
    hl_def_add_subsystem(f.m, root, "s", NULL, hl_where_file("top.xml", 4), &item);
    item->sub->step = 3e-5;
    fx_add(&f, "signal.time", "clk");
    fx_sim(&f, 0, 1e-3, 1e-4, 3);
    ENSURE(init_fails(&f, HL_ERR_RANGE, "does not divide") == 0);
    fx_close(&f);
    return 0;
}

/* ---------------------------------------------------------------- failures ---------- */

static int test_nan_stops_run(void)
{
    fx f;
    if (fx_open(&f, "nan"))
        return 1;
    hl_def_comp *k = fx_add(&f, "signal.ramp", "ramp");
    fx_set(&f, k, "y_0", "0");
    fx_set(&f, k, "y_A", "1e300");
    fx_set(&f, k, "t_start", "0.005");
    fx_set(&f, k, "t_end", "0.006");
    hl_def_comp *g = fx_add(&f, "signal.gain", "amp");
    fx_set(&f, g, "k", "1e300");
    fx_con(&f, "ramp.out", "amp.in");
    fx_sim(&f, 0, 0.01, 1e-4, 101);
    ENSURE(f.st == HL_OK);
    hl_run_opts o = hl_run_opts_default();
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    hl_status s = hl_model_run(f.m);
    ENSURE(s == HL_ERR_NUMERIC);
    ENSURE(!hl_model_complete(f.m));
    ENSURE(hl_results_nsamples(f.m) > 10 && hl_results_nsamples(f.m) < 101);
    ENSURE(tk_diag_has(f.d, "component 'amp'"));
    ENSURE(tk_diag_has(f.d, "amp.out"));
    ENSURE(tk_diag_has(f.d, "t="));
    fx_close(&f);
    return 0;
}

/* test.fault: a C component on one hydraulic port that writes c = 1 bar, Zc = 1e9 until it
 * is told to fail, in one of three ways from a given time on:
 *   t_overflow: c = big*big, an overflow that the arithmetic flags (FE_OVERFLOW);
 *   t_nan:      its signal output `out` (0 until then, read by nobody) becomes a NaN copied
 *               from its state, which raises no flag at all (a comparison that read it
 *               would: C's < on a NaN raises "invalid");
 *   t_flag:     a division by zero whose infinity it throws away (a flag, no bad value). */
enum { FT_TOVER, FT_TNAN, FT_TFLAG, FT_BIG, FT_CONST };
typedef struct { double nan; long steps; } fault_state;
/* steps taken by test.fault components with constant = 1, and by the others */
static long fault_steps_const, fault_steps_plain;

static hl_status fault_init(hl_comp *c)
{
    fault_state *s = c->state;
    s->nan = NAN;
    double *n = hl_port(c, 0);
    n[HL_HYD_C] = 1e5;
    n[HL_HYD_ZC] = 1e9;
    hl_out(c, 1, 0.0);
    /* what step() writes is constant as long as it is told no failure */
    if (c->par[FT_CONST] != 0.0)
        hl_comp_set_constant(c);
    return HL_OK;
}

static hl_status fault_step(hl_comp *c, double t)
{
    fault_state *s = c->state;
    double *n = hl_port(c, 0);
    double cv = 1e5;
    if (t >= c->par[FT_TFLAG]) {
        volatile double zero = c->par[FT_BIG] * 0.0;
        volatile double inf = 1.0 / zero;
        (void)inf;
    }
    if (t >= c->par[FT_TOVER])
        cv = c->par[FT_BIG] * c->par[FT_BIG];
    n[HL_HYD_C] = cv;
    n[HL_HYD_ZC] = 1e9;
    hl_out(c, 1, t >= c->par[FT_TNAN] ? s->nan : 0.0);
    s->steps++;
    /* atomic: the threads of a 2-thread run both step faults */
    __atomic_add_fetch(c->par[FT_CONST] != 0.0 ? &fault_steps_const : &fault_steps_plain, 1,
                       __ATOMIC_RELAXED);
    return HL_OK;
}

static const hl_port_def fault_ports[] = {
    {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "the port"},
    {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "0, or the copied NaN"},
};
static const hl_param_def fault_params[] = {
    {"t_overflow", "s", HUGE_VAL, -HUGE_VAL, HUGE_VAL, 0, "time of the overflow", NULL},
    {"t_nan", "s", HUGE_VAL, -HUGE_VAL, HUGE_VAL, 0, "time of the copied NaN", NULL},
    {"t_flag", "s", HUGE_VAL, -HUGE_VAL, HUGE_VAL, 0, "time of the harmless flag", NULL},
    {"big", "", 1e200, 0.0, HUGE_VAL, 0, "a large number", NULL},
    {"constant", "", 0.0, 0.0, 1.0, 0, "1: init declares the outputs constant", NULL},
};
static const hl_type fault_type = {
    .name = "test.fault",
    .kind = HL_KIND_C,
    .summary = "fails on request",
    .ports = fault_ports,
    .nports = HL_COUNT(fault_ports),
    .params = fault_params,
    .nparams = HL_COUNT(fault_params),
    .state_size = sizeof(fault_state),
    .init = fault_init,
    .step = fault_step,
};

/* chains fault -- orifice -- tank, k of them; the one named `bad` gets `par` = `value` */
static int fault_model(fx *f, int k, const char *bad, const char *par, const char *value)
{
    if (fx_open(f, "fault"))
        return 1;
    if (hl_registry_add(f->r, &fault_type, "test", f->d) != HL_OK) {
        tk_print_diag(f->d);
        return 1;
    }
    for (int i = 0; i < k; i++) {
        char fn[32], on[32], tn[32], a[64], b[64];
        snprintf(fn, sizeof fn, "f%02d", i);
        snprintf(on, sizeof on, "o%02d", i);
        snprintf(tn, sizeof tn, "t%02d", i);
        hl_def_comp *fc = fx_add(f, "test.fault", fn);
        if (strcmp(fn, bad) == 0)
            fx_set(f, fc, par, value);
        fx_set(f, fx_add(f, "hydraulic.laminar_orifice", on), "Kc", "1e-11");
        fx_add(f, "hydraulic.tank", tn);
        snprintf(a, sizeof a, "%s.P1", fn);
        snprintf(b, sizeof b, "%s.P1", on);
        fx_con(f, a, b);
        snprintf(a, sizeof a, "%s.P2", on);
        snprintf(b, sizeof b, "%s.P1", tn);
        fx_con(f, a, b);
    }
    /* 1000 steps, 3 samples: the scans before samples are far apart */
    fx_sim(f, 0.0, 0.1, 1e-4, 3);
    return f->st != HL_OK;
}

/* Run it with check_every and threads; the step and component of the NaN/Inf message (-1
 * and "" when the run succeeded). */
static int fault_run(int k, const char *bad, const char *par, const char *value, int every,
                     int threads, long *step, char *comp, size_t ncomp, hl_status *st)
{
    fx f;
    if (fault_model(&f, k, bad, par, value)) {
        fx_close(&f);
        return 1;
    }
    hl_run_opts o = hl_run_opts_default();
    o.check_every = every;
    o.threads = threads;
    o.exact_threads = 1;
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    ENSURE(hl_model_threads_used(f.m) == threads);
    *st = hl_model_run(f.m);
    *step = -1;
    comp[0] = '\0';
    for (size_t i = 0; i < hl_diag_count(f.d); i++) {
        const hl_msg *msg = hl_diag_get(f.d, i);
        const char *at = msg->text ? strstr(msg->text, "at step ") : NULL;
        if (msg->status != HL_ERR_NUMERIC || !at)
            continue;
        *step = strtol(at + 8, NULL, 10);
        snprintf(comp, ncomp, "%s/%s", msg->component ? msg->component : "?",
                 msg->variable ? msg->variable : "?");
    }
    ENSURE((*st == HL_OK) == (*step < 0));
    ENSURE(*st == HL_OK || !hl_model_complete(f.m));
    fx_close(&f);
    return 0;
}

/* The default check (check_every 0) reads the exception flags after each step and scans
 * the nodes only when one is raised, before samples and every 32 steps: an overflow is
 * still found in the step that made it, by the same component and variable as a scan of
 * every step finds it, on 1 and on 2 threads (either thread's share). */
static int test_nan_flags(void)
{
    const char *bads[] = {"f00", "f05"};
    for (int b = 0; b < 2; b++) {
        for (int th = 1; th <= 2; th++) {
            long s1, s0;
            char c1[96], c0[96];
            hl_status st1, st0;
            ENSURE(fault_run(6, bads[b], "t_overflow", "0.04235", 1, th, &s1, c1, sizeof c1,
                             &st1) == 0);
            ENSURE(fault_run(6, bads[b], "t_overflow", "0.04235", 0, th, &s0, c0, sizeof c0,
                             &st0) == 0);
            fprintf(stderr, "overflow in %s, %d thread(s): scan every step: step %ld %s; "
                    "flags: step %ld %s\n", bads[b], th, s1, c1, s0, c0);
            ENSURE(st1 == HL_ERR_NUMERIC && st0 == HL_ERR_NUMERIC);
            ENSURE(s1 == 423); /* t = 0.0424 s, the first step at or after 0.04235 s */
            ENSURE(s0 == s1);
            ENSURE(strcmp(c0, c1) == 0);
            ENSURE(strncmp(c0, bads[b], 3) == 0);
        }
    }
    return 0;
}

/* A NaN copied from memory raises no flag: the scan every 32 steps finds it, at most 31
 * steps late, and a scan of every step in its step. After a harmless flag the kernel
 * scans every step, so a later copied NaN is found in its step again. */
static int test_nan_copied(void)
{
    long s1, s0;
    char c1[96], c0[96];
    hl_status st1, st0;
    ENSURE(fault_run(3, "f01", "t_nan", "0.0601", 1, 1, &s1, c1, sizeof c1, &st1) == 0);
    ENSURE(fault_run(3, "f01", "t_nan", "0.0601", 0, 1, &s0, c0, sizeof c0, &st0) == 0);
    fprintf(stderr, "copied NaN: scan every step: step %ld %s; default: step %ld %s\n", s1,
            c1, s0, c0);
    ENSURE(st1 == HL_ERR_NUMERIC && st0 == HL_ERR_NUMERIC);
    ENSURE(s1 == 600); /* t = 0.0601 s, the 601st step */
    ENSURE(s0 > s1 && s0 < s1 + 32); /* no sample near: found by the scan every 32 steps */
    ENSURE(strcmp(c1, "f01/f01.out") == 0 && strcmp(c0, c1) == 0);
    /* a harmless flag alone: the run completes */
    ENSURE(fault_run(3, "f01", "t_flag", "0.02", 0, 1, &s0, c0, sizeof c0, &st0) == 0);
    ENSURE(st0 == HL_OK);
    /* a harmless flag first (every step from 0.02 s), then the copied NaN */
    fx f;
    ENSURE(fault_model(&f, 3, "f01", "t_flag", "0.02") == 0);
    fx_setn(&f, "f01", "t_nan", "0.0601");
    hl_run_opts o = hl_run_opts_default();
    ENSURE_OK(hl_model_init(f.m, &o), f.d);
    /* the caller's flags are its own: one raised before the run is still raised after it,
     * and the flags the run raised are not */
    feclearexcept(FE_ALL_EXCEPT);
    feraiseexcept(FE_OVERFLOW);
    ENSURE(hl_model_run(f.m) == HL_ERR_NUMERIC);
    ENSURE(fetestexcept(FE_OVERFLOW));
    ENSURE(!fetestexcept(FE_DIVBYZERO));
    feclearexcept(FE_ALL_EXCEPT);
    ENSURE(tk_diag_has(f.d, "at step 600;"));
    ENSURE(tk_diag_has(f.d, "component 'f01'"));
    fx_close(&f);
    return 0;
}

/* A component whose init declares constant outputs (hl_comp_set_constant) is left out of
 * the step lists: never stepped, on 1 or 2 threads, and the results are those of stepping
 * it, bit for bit (the tanks of the chains are constant as well). */
static int test_constant_outputs(void)
{
    for (int th = 1; th <= 2; th++) {
        unsigned long long hash[2];
        for (int k = 0; k < 2; k++) {
            fx f;
            ENSURE(fault_model(&f, 4, "f02", "constant", k ? "1" : "0") == 0);
            fx_setn(&f, "t02", "p", "0.5 bar"); /* a flow through o02 */
            fx_log(&f, "f02.P1.c");
            fx_log(&f, "o02.P2.q");
            hl_run_opts o = hl_run_opts_default();
            o.threads = th;
            o.exact_threads = 1;
            ENSURE_OK(hl_model_init(f.m, &o), f.d);
            fault_steps_const = fault_steps_plain = 0;
            ENSURE_OK(hl_model_run(f.m), f.d);
            ENSURE(hl_model_complete(f.m));
            /* 1000 steps of the chain's 4 faults, one of them constant when k = 1 */
            ENSURE(fault_steps_const == 0);
            ENSURE(fault_steps_plain == (k ? 3000 : 4000));
            hash[k] = hl_results_hash(f.m);
            const double *c = fx_var(&f, "f02.P1.c"), *q = fx_var(&f, "o02.P2.q");
            ENSURE(c && q && fx_n(&f) == 3 && c[0] == 1e5 && c[2] == 1e5);
            ENSURE(q[2] > 0.0); /* flow into the tank */
            fx_close(&f);
        }
        fprintf(stderr, "constant outputs, %d thread(s): results hash %016llx stepped, "
                "%016llx constant\n", th, hash[0], hash[1]);
        ENSURE(hash[0] == hash[1]);
    }
    return 0;
}

static int test_connection_errors(void)
{
    fx f;
    /* C-C */
    if (fx_open(&f, "cc"))
        return 1;
    fx_add(&f, "hydraulic.pressure_source", "src");
    fx_add(&f, "hydraulic.volume", "vol");
    hl_def_add_connect(f.m, hl_model_root(f.m), "src.P1", "vol.P1", hl_where_file("n.xml", 12));
    ENSURE(init_fails(&f, HL_ERR_CONNECT, "C-C connection: src.P1 and vol.P1") == 0);
    ENSURE(tk_diag_has(f.d, "n.xml:12"));
    fx_close(&f);
    /* Q-Q */
    if (fx_open(&f, "qq"))
        return 1;
    fx_add(&f, "hydraulic.laminar_orifice", "a");
    fx_add(&f, "hydraulic.laminar_orifice", "b");
    hl_def_add_connect(f.m, hl_model_root(f.m), "a.P2", "b.P1", hl_where_file("n.xml", 5));
    ENSURE(init_fails(&f, HL_ERR_CONNECT, "Q-Q connection") == 0);
    fx_close(&f);
    /* unconnected */
    if (fx_open(&f, "un"))
        return 1;
    fx_add(&f, "hydraulic.pressure_source", "src");
    fx_add(&f, "hydraulic.laminar_orifice", "o");
    fx_con(&f, "src.P1", "o.P1");
    ENSURE(init_fails(&f, HL_ERR_UNCONNECTED, "required port o.P2") == 0);
    fx_close(&f);
    /* domain mismatch and unknown port */
    if (fx_open(&f, "dom"))
        return 1;
    fx_add(&f, "hydraulic.pressure_source", "src");
    fx_add(&f, "mechanic.mass", "m");
    fx_con(&f, "src.P1", "m.P1");
    fx_con(&f, "src.P9", "m.P2");
    ENSURE(init_fails(&f, HL_ERR_CONNECT, "cannot connect src.P1 (hydraulic) to m.P1 (mechanic)") == 0);
    ENSURE(tk_diag_has(f.d, "has no port 'P9'"));
    fx_close(&f);
    /* duplicate names and unknown types at definition time */
    if (fx_open(&f, "dup"))
        return 1;
    hl_def_comp *c = NULL;
    ENSURE(hl_def_add_component(f.m, hl_model_root(f.m), "hydraulic.volume", "x", hl_where_file("d.xml", 2), &c) == HL_OK);
    ENSURE(hl_def_add_component(f.m, hl_model_root(f.m), "hydraulic.tank", "x", hl_where_file("d.xml", 3), &c) == HL_ERR_DUPLICATE);
    ENSURE(tk_diag_has(f.d, "d.xml:3") && tk_diag_has(f.d, "first defined at d.xml:2"));
    ENSURE(hl_def_add_component(f.m, hl_model_root(f.m), "hydraulic.volum", "y", hl_where_none(), &c) == HL_ERR_UNKNOWN_TYPE);
    ENSURE(tk_diag_has(f.d, "did you mean 'hydraulic.volume'"));
    fx_close(&f);
    return 0;
}

/* ---------------------------------------------------------------- conformance ------- */

/* Put one instance of every registered type in a model of its own, give each power port a
 * partner of the other kind, run 200 steps on default parameters and require finite
 * values everywhere. A type that needs an input it cannot default (a table's file) must
 * instead fail at init with an error naming the component. */
static const char *partner(hl_domain d, hl_kind k)
{
    if (d == HL_DOMAIN_HYDRAULIC)
        return k == HL_KIND_C ? "hydraulic.flow_source" : "hydraulic.pressure_source";
    if (d == HL_DOMAIN_MECHANIC)
        return k == HL_KIND_C ? "mechanic.fixed_position" : "mechanic.force_source";
    return NULL;
}

static int conform_one(const hl_type *t)
{
    fx f;
    if (fx_open(&f, "conform"))
        return 1;
    hl_def_comp *dut = fx_add(&f, t->name, "dut");
    for (int p = 0; p < t->nports; p++) {
        const hl_port_def *pd = &t->ports[p];
        if (pd->domain == HL_DOMAIN_SIGNAL) {
            /* unconnected inputs read their start value: 1, so that a divider divides */
            if (pd->dir == HL_DIR_IN)
                fx_start(&f, dut, pd->name, "value", "1");
            continue;
        }
        char a[64], b[64];
        snprintf(a, sizeof a, "dut.%s", pd->name);
        if (pd->flags & HL_PORT_READ) {
            /* a node with a C (source) and a Q (flow/fixed) to read */
            const char *cn = partner(pd->domain, HL_KIND_Q), *qn = partner(pd->domain, HL_KIND_C);
            if (!cn || !qn) {
                fprintf(stderr, "%s: no partner for domain %d\n", t->name, (int)pd->domain);
                return 1;
            }
            char c1[32], q1[32];
            snprintf(c1, sizeof c1, "c_%s", pd->name);
            snprintf(q1, sizeof q1, "q_%s", pd->name);
            fx_add(&f, cn, c1);
            fx_add(&f, qn, q1);
            snprintf(b, sizeof b, "%s.P1", c1);
            char b2[64];
            snprintf(b2, sizeof b2, "%s.P1", q1);
            fx_con(&f, b, b2);
            fx_con(&f, a, b);
            continue;
        }
        const char *pn = partner(pd->domain, t->kind);
        if (!pn) {
            fprintf(stderr, "%s: no partner for port %s\n", t->name, pd->name);
            fx_close(&f);
            return 1;
        }
        char pname[32];
        snprintf(pname, sizeof pname, "p_%s", pd->name);
        fx_add(&f, pn, pname);
        snprintf(b, sizeof b, "%s.P1", pname);
        fx_con(&f, a, b);
    }
    fx_sim(&f, 0, 0.02, 1e-4, 201);
    if (f.st != HL_OK) {
        fprintf(stderr, "%s: building the conformance model failed\n", t->name);
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    int needs_text = 0;
    for (int i = 0; i < t->nparams; i++)
        needs_text |= (t->params[i].flags & HL_PAR_TEXT) && (!t->params[i].def_text || !*t->params[i].def_text);
    hl_run_opts o = hl_run_opts_default();
    hl_status s = hl_model_init(f.m, &o);
    if (needs_text && s != HL_OK) {
        int named = tk_diag_has(f.d, "'dut'");
        fx_close(&f);
        if (!named)
            fprintf(stderr, "%s: init failed without naming the component\n", t->name);
        return named ? 0 : 1;
    }
    if (s != HL_OK) {
        fprintf(stderr, "%s: init on defaults failed\n", t->name);
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    s = hl_model_run(f.m);
    if (s != HL_OK || hl_results_nsamples(f.m) != 201) {
        fprintf(stderr, "%s: run on defaults failed\n", t->name);
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    for (size_t i = 0; i < hl_results_nvars(f.m); i++) {
        const double *v = hl_results_values(f.m, i);
        for (size_t k = 0; k < 201; k++)
            if (!isfinite(v[k])) {
                fprintf(stderr, "%s: %s not finite\n", t->name, hl_results_name(f.m, i));
                fx_close(&f);
                return 1;
            }
    }
    fx_close(&f);
    return 0;
}

static int test_conformance(void)
{
    fx f;
    if (fx_open(&f, "types"))
        return 1;
    size_t n = hl_registry_count(f.r);
    /* the built-in library, exactly: a type added or lost must be seen here (and has its
     * page in docs/components, which test_docs checks against the tables) */
    enum { LIBRARY_TYPES = 83 };
    if (n != LIBRARY_TYPES)
        fprintf(stderr, "the library has %zu types, this test knows %d\n", n, LIBRARY_TYPES);
    ENSURE(n == LIBRARY_TYPES);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        const hl_type *t = hl_registry_at(f.r, i);
        /* the table itself: summary, units, ranges, equations */
        if (!t->summary || !t->equations) {
            fprintf(stderr, "%s: summary or equations missing\n", t->name);
            bad++;
        }
        for (int p = 0; p < t->nparams; p++)
            if (!t->params[p].summary || !t->params[p].unit) {
                fprintf(stderr, "%s.%s: summary or unit missing\n", t->name, t->params[p].name);
                bad++;
            }
        bad += conform_one(t);
    }
    fx_close(&f);
    ENSURE(bad == 0);
    return 0;
}

static int test_registry_checks(void)
{
    fx f;
    if (fx_open(&f, "reg"))
        return 1;
    /* a duplicate name is refused with the origin */
    const hl_type *vol = hl_registry_find(f.r, "hydraulic.volume");
    ENSURE(vol);
    ENSURE(hl_registry_add(f.r, vol, "plugin.so", f.d) == HL_ERR_DUPLICATE);
    ENSURE(tk_diag_has(f.d, "already registered"));
    /* a table without step, a bad name, a default out of range */
    static const hl_param_def bad_par[] = {{"x", "m", 5.0, 0.0, 1.0, 0, "x", NULL}};
    hl_type t = *vol;
    t.name = "test.bad_range";
    t.params = bad_par;
    t.nparams = 1;
    ENSURE(hl_registry_add(f.r, &t, "test", f.d) == HL_ERR_TYPE_TABLE);
    ENSURE(tk_diag_has(f.d, "outside its range"));
    t = *vol;
    t.name = "Bad Name";
    ENSURE(hl_registry_add(f.r, &t, "test", f.d) == HL_ERR_TYPE_TABLE);
    t = *vol;
    t.name = "test.no_step";
    t.step = NULL;
    ENSURE(hl_registry_add(f.r, &t, "test", f.d) == HL_ERR_TYPE_TABLE);
    static const hl_param_def bad_unit[] = {{"x", "furlongz", 0.0, -1.0, 1.0, 0, "x", NULL}};
    t = *vol;
    t.name = "test.bad_unit";
    t.params = bad_unit;
    t.nparams = 1;
    ENSURE(hl_registry_add(f.r, &t, "test", f.d) == HL_ERR_TYPE_TABLE);
    ENSURE(tk_diag_has(f.d, "unknown unit 'furlongz'"));
    fx_close(&f);
    return 0;
}

static const tk_test tests[] = {
    {"units", test_units},
    {"determinism", test_determinism},
    {"determinism_one_cpu", test_determinism_one_cpu},
    {"auto_threads", test_auto_threads},
    {"time_and_samples", test_time_and_samples},
    {"expressions", test_expressions},
    {"expression_errors", test_expression_errors},
    {"override", test_override},
    {"start_values", test_start_values},
    {"subsystem", test_subsystem},
    {"subsystem_errors", test_subsystem_errors},
    {"nan_stops_run", test_nan_stops_run},
    {"nan_flags", test_nan_flags},
    {"nan_copied", test_nan_copied},
    {"constant_outputs", test_constant_outputs},
    {"connection_errors", test_connection_errors},
    {"conformance", test_conformance},
    {"registry_checks", test_registry_checks},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
