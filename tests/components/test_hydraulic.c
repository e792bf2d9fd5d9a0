/* hoplite — tests of the hydraulic component types (components/hydraulic/).
 *
 * Each test builds a small circuit with the hl_def_* API, runs it, and compares logged node
 * values with the closed-form answer. Figures are printed to stderr ("figure: ...").
 * Sign convention under test (core/include/hoplite/node.h): q at a node is positive out of
 * its Q component into its C component, and p = c + Zc*q.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

#define LAST(f, v) ((v)[fx_n(f) - 1])

/* ------------------------------------------------------------------ type tables ---- */

static int param_flags(const hl_registry *r, const char *type, const char *par, unsigned *fl,
                       double *def)
{
    const hl_type *t = hl_registry_find(r, type);
    int i = t ? hl_type_param_index(t, par) : -1;
    if (i < 0)
        return 1;
    *fl = t->params[i].flags;
    *def = t->params[i].def;
    return 0;
}

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    const hl_registry *r = f.r;
    int bad = 0;
    bad |= fx_check_type(r, "hydraulic.volume", HL_KIND_C, "P1,P2", "V,beta_e,alpha,use_beta_p,p_beta_lo,beta_e_lo,p_beta_hi,beta_e_hi");
    bad |= fx_check_type(r, "hydraulic.volume_multiport", HL_KIND_C, "P1", "V,beta_e,alpha,use_beta_p,p_beta_lo,beta_e_lo,p_beta_hi,beta_e_hi");
    bad |= fx_check_type(r, "hydraulic.laminar_orifice", HL_KIND_Q, "P1,P2", "Kc");
    bad |= fx_check_type(r, "hydraulic.turbulent_orifice", HL_KIND_Q, "P1,P2", "A,Cq,rho");
    bad |= fx_check_type(r, "hydraulic.pressure_source", HL_KIND_C, "P1", "p");
    bad |= fx_check_type(r, "hydraulic.tank", HL_KIND_C, "P1", "p");
    bad |= fx_check_type(r, "hydraulic.flow_source", HL_KIND_Q, "P1", "q");
    bad |= fx_check_type(r, "hydraulic.pressure_sensor", HL_KIND_S, "P1,out", "");
    bad |= fx_check_type(r, "hydraulic.flow_sensor", HL_KIND_S, "P1,out", "");
    ENSURE(bad == 0);

    /* signal-capable parameters, and Hopsan's defaults */
    static const struct {
        const char *type, *par;
        double def;
    } inputs[] = {
        {"hydraulic.laminar_orifice", "Kc", 1e-11},
        {"hydraulic.turbulent_orifice", "A", 1e-5},
        {"hydraulic.turbulent_orifice", "Cq", 0.67},
        {"hydraulic.turbulent_orifice", "rho", 870.0},
        {"hydraulic.pressure_source", "p", 1e5},
        {"hydraulic.flow_source", "q", 1e-3},
        {"hydraulic.volume", "alpha", 0.1},
        {"hydraulic.volume_multiport", "V", 1e-3},
    };
    for (size_t i = 0; i < sizeof inputs / sizeof inputs[0]; i++) {
        unsigned fl = 0;
        double def = 0.0;
        ENSURE(param_flags(r, inputs[i].type, inputs[i].par, &fl, &def) == 0);
        ENSURE(fl & HL_PAR_INPUT);
        ENSURE_REL(def, inputs[i].def, 1e-12);
    }
    unsigned fl = 0;
    double def = 0.0;
    ENSURE(param_flags(r, "hydraulic.tank", "p", &fl, &def) == 0);
    ENSURE(!(fl & HL_PAR_INPUT) && def == 1e5);

    const hl_type *mp = hl_registry_find(r, "hydraulic.volume_multiport");
    ENSURE(mp->ports[0].flags & HL_PORT_MULTI);
    const char *sens[2][2] = {{"hydraulic.pressure_sensor", "Pa"},
                              {"hydraulic.flow_sensor", "m^3/s"}};
    for (int i = 0; i < 2; i++) {
        const hl_type *t = hl_registry_find(r, sens[i][0]);
        ENSURE(t->ports[0].flags & HL_PORT_READ);
        ENSURE(t->ports[1].dir == HL_DIR_OUT && t->ports[1].domain == HL_DOMAIN_SIGNAL);
        ENSURE(strcmp(t->ports[1].unit, sens[i][1]) == 0);
    }
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------ orifice, fixed dp ---- */

/* pressure_source(p_hi) -> orifice -> pressure_source(p_lo); Zc = 0 on both sides, so the
 * flow is the static law exactly. */
static int run_orifice_dp(const char *type, const char *const *pars, double *q1, double *q2,
                          double *p1, double *p2)
{
    fx f;
    ENSURE(fx_open(&f, "orifice_dp") == 0);
    const char *hi = fx_addn(&f, "hydraulic.pressure_source", "hi");
    const char *lo = fx_addn(&f, "hydraulic.pressure_source", "lo");
    const char *o = fx_addn(&f, type, "orif");
    fx_setn(&f, hi, "p", "100 bar");
    fx_setn(&f, lo, "p", "1 bar");
    for (const char *const *p = pars; *p; p += 2)
        fx_setn(&f, o, p[0], p[1]);
    fx_con(&f, "hi.P1", "orif.P1");
    fx_con(&f, "orif.P2", "lo.P1");
    fx_sim(&f, 0.0, 0.01, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *vq1 = fx_var(&f, "orif.P1.q"), *vq2 = fx_var(&f, "orif.P2.q");
    const double *vp1 = fx_var(&f, "orif.P1.p"), *vp2 = fx_var(&f, "orif.P2.p");
    ENSURE(vq1 && vq2 && vp1 && vp2);
    *q1 = LAST(&f, vq1);
    *q2 = LAST(&f, vq2);
    *p1 = LAST(&f, vp1);
    *p2 = LAST(&f, vp2);
    fx_close(&f);
    return 0;
}

static int test_laminar_dp(void)
{
    static const char *const pars[] = {"Kc", "1e-11", NULL};
    double q1, q2, p1, p2;
    ENSURE(run_orifice_dp("hydraulic.laminar_orifice", pars, &q1, &q2, &p1, &p2) == 0);
    double want = 1e-11 * 99e5;
    fprintf(stderr, "figure: laminar q2 = %.10g m^3/s = %.9f x Kc*dp\n", q2, q2 / want);
    ENSURE_REL(q2, want, 1e-3);
    ENSURE(q1 == -q2);
    ENSURE_REL(p1, 100e5, 1e-12);
    ENSURE_REL(p2, 1e5, 1e-12);
    return 0;
}

static int test_turbulent_dp(void)
{
    static const char *const pars[] = {"A", "1 mm^2", "Cq", "0.67", "rho", "870", NULL};
    double q1, q2, p1, p2;
    ENSURE(run_orifice_dp("hydraulic.turbulent_orifice", pars, &q1, &q2, &p1, &p2) == 0);
    double want = 0.67 * 1e-6 * sqrt(2.0 * 99e5 / 870.0);
    fprintf(stderr, "figure: turbulent q2 = %.10g m^3/s = %.9f x Cq*A*sqrt(2*dp/rho)\n", q2,
            q2 / want);
    ENSURE_REL(q2, want, 1e-3);
    ENSURE(q1 == -q2);
    return 0;
}

/* ------------------------------------------- two orifices in series with a volume ---- */

/* source(p_hi) -> orifice 1 -> volume -> orifice 2 -> tank: the steady state through the
 * TLM lines of the volume (Zc != 0) must be the static divider. */
static int run_series(const char *type, const char *par, const char *k1, const char *k2,
                      double *pm_a, double *pm_b, double *qa, double *qb)
{
    fx f;
    ENSURE(fx_open(&f, "series") == 0);
    const char *src = fx_addn(&f, "hydraulic.pressure_source", "src");
    const char *o1 = fx_addn(&f, type, "o1");
    const char *vol = fx_addn(&f, "hydraulic.volume", "vol");
    const char *o2 = fx_addn(&f, type, "o2");
    fx_addn(&f, "hydraulic.tank", "tank");
    fx_setn(&f, src, "p", "200 bar");
    fx_setn(&f, o1, par, k1);
    fx_setn(&f, o2, par, k2);
    fx_setn(&f, vol, "V", "0.1 L");
    fx_setn(&f, vol, "beta_e", "1e9");
    fx_con(&f, "src.P1", "o1.P1");
    fx_con(&f, "o1.P2", "vol.P1");
    fx_con(&f, "vol.P2", "o2.P1");
    fx_con(&f, "o2.P2", "tank.P1");
    fx_sim(&f, 0.0, 0.1, 1e-5, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *a = fx_var(&f, "o1.P2.p"), *b = fx_var(&f, "o2.P1.p");
    const double *c = fx_var(&f, "o1.P2.q"), *d = fx_var(&f, "o2.P2.q");
    ENSURE(a && b && c && d);
    *pm_a = LAST(&f, a);
    *pm_b = LAST(&f, b);
    *qa = LAST(&f, c);
    *qb = LAST(&f, d);
    fx_close(&f);
    return 0;
}

static int test_laminar_series(void)
{
    double pa, pb, qa, qb;
    ENSURE(run_series("hydraulic.laminar_orifice", "Kc", "1e-11", "2e-11", &pa, &pb, &qa,
                      &qb) == 0);
    double pm = (1e-11 * 200e5 + 2e-11 * 1e5) / 3e-11;
    double q = 1e-11 * (200e5 - pm);
    fprintf(stderr,
            "figure: laminar series p_mid = %.9g Pa (%.9f x divider), q = %.9g (%.9f x), "
            "q_out/q_in = %.9f\n",
            pa, pa / pm, qa, qa / q, qb / qa);
    ENSURE_REL(pa, pm, 1e-3);
    ENSURE_REL(pb, pm, 1e-3);
    ENSURE_REL(qa, q, 1e-3);
    ENSURE_REL(qb, q, 1e-3);
    return 0;
}

static int test_turbulent_series(void)
{
    double pa, pb, qa, qb;
    ENSURE(run_series("hydraulic.turbulent_orifice", "A", "1e-6", "2e-6", &pa, &pb, &qa,
                      &qb) == 0);
    /* Ks1^2 (p1 - pm) = Ks2^2 (pm - p2) with Ks2 = 2 Ks1 */
    double pm = (200e5 + 4.0 * 1e5) / 5.0;
    double q = 0.67 * 1e-6 * sqrt(2.0 * (200e5 - pm) / 870.0);
    fprintf(stderr,
            "figure: turbulent series p_mid = %.9g Pa (%.9f x divider), q = %.9g (%.9f x), "
            "q_out/q_in = %.9f\n",
            pa, pa / pm, qa, qa / q, qb / qa);
    ENSURE_REL(pa, pm, 1e-3);
    ENSURE_REL(pb, pm, 1e-3);
    ENSURE_REL(qa, q, 1e-3);
    ENSURE_REL(qb, q, 1e-3);
    return 0;
}

/* ---------------------------------------------------------- filling a closed volume ---- */

/* Two-port volume: flow source q into P1, a zero flow source closing P2. */
static int test_volume_fill(void)
{
    fx f;
    ENSURE(fx_open(&f, "volume_fill") == 0);
    const char *in = fx_addn(&f, "hydraulic.flow_source", "in");
    const char *plug = fx_addn(&f, "hydraulic.flow_source", "plug");
    const char *vol = fx_addn(&f, "hydraulic.volume", "vol");
    fx_setn(&f, in, "q", "0.6 L/min"); /* 1e-5 m^3/s */
    fx_setn(&f, plug, "q", "0");
    fx_setn(&f, vol, "V", "1 L");
    fx_setn(&f, vol, "beta_e", "1e9 Pa");
    fx_con(&f, "in.P1", "vol.P1");
    fx_con(&f, "vol.P2", "plug.P1");
    fx_sim(&f, 0.0, 0.1, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p1 = fx_var(&f, "vol.P1.p"), *p2 = fx_var(&f, "vol.P2.p");
    ENSURE(p1 && p2);
    double want = 1e9 * 1e-5 / 1e-3; /* beta*q/V, Pa/s */
    double s1 = fx_slope(&f, p1, 0.02, 0.1), s2 = fx_slope(&f, p2, 0.02, 0.1);
    fprintf(stderr,
            "figure: volume fill dp/dt = %.9g (P1), %.9g (P2) Pa/s = %.6f, %.6f x beta*q/V; "
            "p(0.1 s) = %.9g Pa\n",
            s1, s2, s1 / want, s2 / want, LAST(&f, p2));
    ENSURE_REL(s1, want, 0.01);
    ENSURE_REL(s2, want, 0.01);
    ENSURE_REL(LAST(&f, p2), 1e5 + want * 0.1, 0.01);
    fx_close(&f);
    return 0;
}

/* Multi-port volume with one connection, fed by a flow source. */
static int test_multiport_fill(void)
{
    fx f;
    ENSURE(fx_open(&f, "multiport_fill") == 0);
    const char *in = fx_addn(&f, "hydraulic.flow_source", "in");
    const char *vol = fx_addn(&f, "hydraulic.volume_multiport", "vol");
    fx_setn(&f, in, "q", "1e-5");
    fx_setn(&f, vol, "V", "1e-3");
    fx_setn(&f, vol, "beta_e", "1e9");
    fx_con(&f, "in.P1", "vol.P1");
    fx_sim(&f, 0.0, 0.1, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p = fx_var(&f, "in.P1.p");
    ENSURE(p);
    double want = 1e7;
    double s = fx_slope(&f, p, 0.02, 0.1);
    fprintf(stderr, "figure: multiport (N=1) fill dp/dt = %.9g Pa/s = %.6f x beta*q/V\n", s,
            s / want);
    ENSURE_REL(s, want, 0.01);
    fx_close(&f);
    return 0;
}

/* Multi-port volume with three connections: in, out and in again. The pressure rise is
 * beta*sum(q)/V at every port (the volume conserves the oil). */
static int test_multiport_conserve(void)
{
    fx f;
    ENSURE(fx_open(&f, "multiport_conserve") == 0);
    const char *a = fx_addn(&f, "hydraulic.flow_source", "a");
    const char *b = fx_addn(&f, "hydraulic.flow_source", "b");
    const char *c = fx_addn(&f, "hydraulic.flow_source", "c");
    const char *vol = fx_addn(&f, "hydraulic.volume_multiport", "vol");
    fx_setn(&f, a, "q", "2e-5");
    fx_setn(&f, b, "q", "-5e-6");
    fx_setn(&f, c, "q", "1e-5");
    fx_setn(&f, vol, "V", "1e-3");
    fx_setn(&f, vol, "beta_e", "1e9");
    fx_con(&f, "a.P1", "vol.P1");
    fx_con(&f, "b.P1", "vol.P1");
    fx_con(&f, "vol.P1", "c.P1");
    fx_sim(&f, 0.0, 0.1, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *pa = fx_var(&f, "a.P1.p"), *pb = fx_var(&f, "b.P1.p"),
                 *pc = fx_var(&f, "c.P1.p");
    const double *qb = fx_var(&f, "b.P1.q");
    ENSURE(pa && pb && pc && qb);
    ENSURE(LAST(&f, qb) == -5e-6);
    double want = 1e9 * (2e-5 - 5e-6 + 1e-5) / 1e-3;
    double sa = fx_slope(&f, pa, 0.02, 0.1), sb = fx_slope(&f, pb, 0.02, 0.1),
           sc = fx_slope(&f, pc, 0.02, 0.1);
    fprintf(stderr,
            "figure: multiport (N=3) dp/dt = %.9g, %.9g, %.9g Pa/s = %.6f, %.6f, %.6f x "
            "beta*sum(q)/V; p(0.1 s) = %.9g, %.9g, %.9g Pa\n",
            sa, sb, sc, sa / want, sb / want, sc / want, LAST(&f, pa), LAST(&f, pb),
            LAST(&f, pc));
    ENSURE_REL(sa, want, 0.01);
    ENSURE_REL(sb, want, 0.01);
    ENSURE_REL(sc, want, 0.01);
    ENSURE_REL(LAST(&f, pa), 1e5 + want * 0.1, 0.01);
    ENSURE_REL(LAST(&f, pb), LAST(&f, pa), 0.01);
    ENSURE_REL(LAST(&f, pc), LAST(&f, pa), 0.01);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------- sign conventions ---- */

/* node.h: an orifice with p1 > p2 writes q2 = +Q (out of the orifice into the C component
 * at P2) and q1 = -Q; with p1 < p2 both signs flip, with the same magnitude. The C side's
 * view of the same node is the same number: positive into the sink, negative "into" the
 * source. Checked for the laminar and the turbulent orifice. */
static int run_sign_orifice(const char *type, const char *par, const char *k,
                            const char *p_at_1, const char *p_at_2, double *q1, double *q2,
                            double *q_src1, double *q_src2)
{
    fx f;
    ENSURE(fx_open(&f, "sign_orifice") == 0);
    const char *s1 = fx_addn(&f, "hydraulic.pressure_source", "s1");
    const char *s2 = fx_addn(&f, "hydraulic.pressure_source", "s2");
    const char *o = fx_addn(&f, type, "orif");
    fx_setn(&f, s1, "p", p_at_1);
    fx_setn(&f, s2, "p", p_at_2);
    fx_setn(&f, o, par, k);
    fx_con(&f, "s1.P1", "orif.P1");
    fx_con(&f, "orif.P2", "s2.P1");
    fx_sim(&f, 0.0, 0.001, 1e-4, 2);
    ENSURE_OK(fx_run(&f), f.d);
    const double *a = fx_var(&f, "orif.P1.q"), *b = fx_var(&f, "orif.P2.q");
    const double *c = fx_var(&f, "s1.P1.q"), *d = fx_var(&f, "s2.P1.q");
    ENSURE(a && b && c && d);
    *q1 = LAST(&f, a);
    *q2 = LAST(&f, b);
    *q_src1 = LAST(&f, c);
    *q_src2 = LAST(&f, d);
    fx_close(&f);
    return 0;
}

static int test_sign_orifice(void)
{
    static const char *const cases[2][3] = {{"hydraulic.laminar_orifice", "Kc", "1e-11"},
                                            {"hydraulic.turbulent_orifice", "A", "1e-6"}};
    for (int i = 0; i < 2; i++) {
        double q1, q2, qs1, qs2, r1, r2, rs1, rs2;
        ENSURE(run_sign_orifice(cases[i][0], cases[i][1], cases[i][2], "100 bar", "10 bar", &q1,
                                &q2, &qs1, &qs2) == 0);
        ENSURE(run_sign_orifice(cases[i][0], cases[i][1], cases[i][2], "10 bar", "100 bar", &r1,
                                &r2, &rs1, &rs2) == 0);
        fprintf(stderr,
                "figure: %s p1 > p2: q1 = %.6g, q2 = %.6g (at s1 %.6g, at s2 %.6g); "
                "p1 < p2: q1 = %.6g, q2 = %.6g m^3/s\n",
                cases[i][0], q1, q2, qs1, qs2, r1, r2);
        ENSURE(q2 > 0.0 && q1 < 0.0);
        ENSURE(qs1 == q1 && qs2 == q2); /* one node, one value */
        ENSURE(r2 < 0.0 && r1 > 0.0);
        ENSURE_REL(r2, -q2, 1e-12);
    }
    return 0;
}

/* node.h: a flow source with q > 0 pushes oil into the volume and raises its pressure;
 * q < 0 draws oil out and lowers it. */
static int run_sign_flow(const char *q, double stop, double *p0, double *p_end, double *q_node)
{
    fx f;
    ENSURE(fx_open(&f, "sign_flow") == 0);
    const char *fs = fx_addn(&f, "hydraulic.flow_source", "fs");
    const char *vol = fx_addn(&f, "hydraulic.volume_multiport", "vol");
    fx_setn(&f, fs, "q", q);
    fx_setn(&f, vol, "V", "1e-3");
    fx_con(&f, "fs.P1", "vol.P1");
    fx_sim(&f, 0.0, stop, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p = fx_var(&f, "fs.P1.p"), *qq = fx_var(&f, "fs.P1.q");
    ENSURE(p && qq);
    *p0 = p[0];
    *p_end = LAST(&f, p);
    *q_node = LAST(&f, qq);
    fx_close(&f);
    return 0;
}

static int test_sign_flow_source(void)
{
    double p0, p1, q;
    ENSURE(run_sign_flow("1e-5", 0.01, &p0, &p1, &q) == 0);
    fprintf(stderr, "figure: q = +1e-5: p %.6g -> %.6g Pa, node q = %.6g\n", p0, p1, q);
    ENSURE(q == 1e-5);
    ENSURE(p1 > p0 + 0.9e5); /* beta*q/V*t = 1e5 Pa */
    ENSURE(run_sign_flow("-1e-5", 0.005, &p0, &p1, &q) == 0);
    fprintf(stderr, "figure: q = -1e-5: p %.6g -> %.6g Pa, node q = %.6g\n", p0, p1, q);
    ENSURE(q == -1e-5);
    ENSURE(p1 < p0 - 0.4e5);
    return 0;
}

/* ------------------------------------------------------------------ start values ---- */

/* A closed volume started at 50 bar stays at 50 bar: its initial wave variables come from
 * the nodes' start pressures, whether the start is set on the volume's ports (C side) or on
 * the plugs' (Q side). */
static int run_start(const char *vtype, int on_volume, double *pmin, double *pmax)
{
    fx f;
    ENSURE(fx_open(&f, "start_values") == 0);
    const char *a = fx_addn(&f, "hydraulic.flow_source", "a");
    const char *b = fx_addn(&f, "hydraulic.flow_source", "b");
    const char *vol = fx_addn(&f, vtype, "vol");
    fx_setn(&f, a, "q", "0");
    fx_setn(&f, b, "q", "0");
    int multi = strcmp(vtype, "hydraulic.volume_multiport") == 0;
    if (on_volume) {
        fx_startn(&f, vol, "P1", "p", "50 bar");
        if (!multi)
            fx_startn(&f, vol, "P2", "p", "50 bar");
    } else {
        fx_startn(&f, a, "P1", "p", "50 bar");
        fx_startn(&f, b, "P1", "p", "50 bar");
    }
    fx_con(&f, "a.P1", "vol.P1");
    fx_con(&f, "b.P1", multi ? "vol.P1" : "vol.P2");
    fx_sim(&f, 0.0, 0.01, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *pa = fx_var(&f, "a.P1.p"), *pb = fx_var(&f, "b.P1.p");
    ENSURE(pa && pb);
    *pmin = *pmax = pa[0];
    for (size_t i = 0; i < fx_n(&f); i++) {
        *pmin = fmin(*pmin, fmin(pa[i], pb[i]));
        *pmax = fmax(*pmax, fmax(pa[i], pb[i]));
    }
    fx_close(&f);
    return 0;
}

static int test_start_values(void)
{
    static const char *const types[] = {"hydraulic.volume", "hydraulic.volume_multiport"};
    for (int t = 0; t < 2; t++) {
        for (int on_volume = 0; on_volume < 2; on_volume++) {
            double lo, hi;
            ENSURE(run_start(types[t], on_volume, &lo, &hi) == 0);
            fprintf(stderr, "figure: %s, start on the %s side: p in [%.12g, %.12g] Pa\n",
                    types[t], on_volume ? "volume" : "plug", lo, hi);
            ENSURE_REL(lo, 50e5, 1e-12);
            ENSURE_REL(hi, 50e5, 1e-12);
        }
    }
    return 0;
}

/* ---------------------------------------------------------------------- sensors ---- */

/* Sensors are S components: they run before C and Q, so after step n they hold what the Q
 * components wrote in step n-1 (TLM_NOTES "Step semantics"). Every step is logged, and the
 * circuit is in a transient, so the comparison is exact and not trivially constant. */
static int test_sensors(void)
{
    fx f;
    ENSURE(fx_open(&f, "sensors") == 0);
    const char *fs = fx_addn(&f, "hydraulic.flow_source", "fs");
    const char *vol = fx_addn(&f, "hydraulic.volume", "vol");
    const char *o = fx_addn(&f, "hydraulic.laminar_orifice", "orif");
    fx_addn(&f, "hydraulic.tank", "tank");
    fx_addn(&f, "hydraulic.pressure_sensor", "ps");
    fx_addn(&f, "hydraulic.flow_sensor", "qs");
    fx_setn(&f, fs, "q", "1e-5");
    fx_setn(&f, vol, "V", "1e-4");
    fx_setn(&f, o, "Kc", "1e-11");
    fx_con(&f, "fs.P1", "vol.P1");
    fx_con(&f, "vol.P2", "orif.P1");
    fx_con(&f, "orif.P2", "tank.P1");
    fx_con(&f, "ps.P1", "vol.P1");
    fx_con(&f, "qs.P1", "orif.P2");
    /* c and Zc are not in the default log: name every variable used */
    static const char *const logs[] = {"vol.P1.p", "ps.out", "qs.out", "orif.P1.p", "orif.P1.c",
                                       "orif.P1.Zc", "orif.P1.q", "orif.P2.p", "orif.P2.c",
                                       "orif.P2.Zc", "orif.P2.q"};
    for (size_t i = 0; i < sizeof logs / sizeof logs[0]; i++)
        fx_log(&f, logs[i]);
    fx_sim(&f, 0.0, 0.01, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p = fx_var(&f, "vol.P1.p"), *q = fx_var(&f, "orif.P2.q");
    const double *ps = fx_var(&f, "ps.out"), *qs = fx_var(&f, "qs.out");
    ENSURE(p && q && ps && qs);
    size_t n = fx_n(&f);
    ENSURE(n == 101);
    size_t diff = 0;
    for (size_t i = 1; i < n; i++)
        diff += ps[i] != p[i - 1] || qs[i] != q[i - 1];
    fprintf(stderr,
            "figure: sensors: %zu of %zu samples differ from the node one step earlier; "
            "p %.6g -> %.6g Pa, q %.6g -> %.6g m^3/s\n",
            diff, n - 1, p[1], p[n - 1], q[1], q[n - 1]);
    ENSURE(diff == 0);
    ENSURE(p[n - 1] > p[1] + 1e5 && q[n - 1] > q[1]); /* a real transient */
    /* the TLM relation at the Q ports, written by the orifice: p = c + Zc*q */
    static const char *const port[2] = {"orif.P1", "orif.P2"};
    double worst = 0.0, zmax = 0.0;
    for (int k = 0; k < 2; k++) {
        char pn[32], cn[32], zn[32], qn[32];
        snprintf(pn, sizeof pn, "%s.p", port[k]);
        snprintf(cn, sizeof cn, "%s.c", port[k]);
        snprintf(zn, sizeof zn, "%s.Zc", port[k]);
        snprintf(qn, sizeof qn, "%s.q", port[k]);
        const double *vp = fx_var(&f, pn), *vc = fx_var(&f, cn), *vz = fx_var(&f, zn),
                     *vq = fx_var(&f, qn);
        ENSURE(vp && vc && vz && vq);
        for (size_t i = 1; i < n; i++) {
            worst = fmax(worst, fabs(vp[i] - (vc[i] + vz[i] * vq[i])) / vp[i]);
            zmax = fmax(zmax, vz[i]);
        }
    }
    fprintf(stderr, "figure: max |p - (c + Zc*q)|/p at the orifice ports = %g (Zc up to %g)\n",
            worst, zmax);
    ENSURE(worst <= 1e-12 && zmax > 0.0);
    fx_close(&f);
    return 0;
}

/* Sensor outputs driving signal-capable parameters: p of a pressure source and q of a flow
 * source (HL_PAR_INPUT), Hopsan's input variables. */
static int test_sensor_input(void)
{
    fx f;
    ENSURE(fx_open(&f, "sensor_input") == 0);
    const char *sa = fx_addn(&f, "hydraulic.pressure_source", "sa");
    const char *oa = fx_addn(&f, "hydraulic.laminar_orifice", "oa");
    fx_addn(&f, "hydraulic.tank", "ta");
    fx_addn(&f, "hydraulic.pressure_sensor", "ps");
    fx_addn(&f, "hydraulic.flow_sensor", "qs");
    const char *sb = fx_addn(&f, "hydraulic.pressure_source", "sb");
    const char *ob = fx_addn(&f, "hydraulic.laminar_orifice", "ob");
    fx_addn(&f, "hydraulic.tank", "tb");
    const char *fc = fx_addn(&f, "hydraulic.flow_source", "fc");
    fx_addn(&f, "hydraulic.tank", "tc");
    fx_setn(&f, sa, "p", "50 bar");
    fx_setn(&f, sb, "p", "300 bar"); /* overridden by the connected signal */
    fx_setn(&f, oa, "Kc", "1e-11");
    fx_setn(&f, ob, "Kc", "1e-11");
    fx_setn(&f, fc, "q", "1");       /* overridden by the connected signal */
    fx_con(&f, "sa.P1", "oa.P1");
    fx_con(&f, "oa.P2", "ta.P1");
    fx_con(&f, "ps.P1", "sa.P1");
    fx_con(&f, "qs.P1", "oa.P2");
    fx_con(&f, "ps.out", "sb.p");
    fx_con(&f, "sb.P1", "ob.P1");
    fx_con(&f, "ob.P2", "tb.P1");
    fx_con(&f, "qs.out", "fc.q");
    fx_con(&f, "fc.P1", "tc.P1");
    fx_sim(&f, 0.0, 0.001, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *pb = fx_var(&f, "sb.P1.p"), *qb = fx_var(&f, "ob.P2.q");
    const double *qc = fx_var(&f, "fc.P1.q");
    ENSURE(pb && qb && qc);
    double want = 1e-11 * 49e5;
    fprintf(stderr, "figure: sensor-driven p = %.9g Pa, q = %.9g m^3/s (%.9f x), q_fc = %.9g\n",
            LAST(&f, pb), LAST(&f, qb), LAST(&f, qb) / want, LAST(&f, qc));
    ENSURE_REL(LAST(&f, pb), 50e5, 1e-12);
    ENSURE_REL(LAST(&f, qb), want, 1e-9);
    ENSURE_REL(LAST(&f, qc), want, 1e-9);
    fx_close(&f);
    return 0;
}

/* An unconnected sensor (Hopsan's read ports are optional) reports its start value. */
static int test_sensor_unconnected(void)
{
    fx f;
    ENSURE(fx_open(&f, "sensor_unconnected") == 0);
    const char *s = fx_addn(&f, "hydraulic.pressure_source", "s");
    fx_addn(&f, "hydraulic.flow_source", "fs");
    fx_addn(&f, "hydraulic.pressure_sensor", "ps");
    fx_setn(&f, s, "p", "20 bar");
    fx_con(&f, "s.P1", "fs.P1");
    fx_sim(&f, 0.0, 0.001, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *ps = fx_var(&f, "ps.out");
    ENSURE(ps);
    fprintf(stderr, "figure: unconnected pressure sensor out = %.9g Pa\n", LAST(&f, ps));
    ENSURE(LAST(&f, ps) == 1e5);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------- cavitation ---- */

/* tank(1 bar) -> orifice -> volume <- flow source drawing far more than the orifice can
 * pass: the volume's wave variable goes far below zero; the orifice's guard sees vacuum at
 * P2 (c2 = Zc2 = 0), so p2 = 0 and q2 = the flow of the full 1 bar drop. */
static int run_cavitation(const char *type, const char *par, const char *k, double *p2min,
                          double *p2, double *q2, double *p_fs)
{
    fx f;
    ENSURE(fx_open(&f, "cavitation") == 0);
    fx_addn(&f, "hydraulic.tank", "tank");
    const char *o = fx_addn(&f, type, "orif");
    const char *vol = fx_addn(&f, "hydraulic.volume", "vol");
    const char *fs = fx_addn(&f, "hydraulic.flow_source", "fs");
    fx_setn(&f, o, par, k);
    fx_setn(&f, vol, "V", "1e-4");
    fx_setn(&f, fs, "q", "-1e-4");
    fx_con(&f, "tank.P1", "orif.P1");
    fx_con(&f, "orif.P2", "vol.P2");
    fx_con(&f, "vol.P1", "fs.P1");
    fx_sim(&f, 0.0, 0.01, 1e-5, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *vp = fx_var(&f, "orif.P2.p"), *vq = fx_var(&f, "orif.P2.q");
    const double *vf = fx_var(&f, "fs.P1.p");
    ENSURE(vp && vq && vf);
    *p2min = vp[0];
    for (size_t i = 0; i < fx_n(&f); i++)
        *p2min = fmin(*p2min, vp[i]);
    *p2 = LAST(&f, vp);
    *q2 = LAST(&f, vq);
    *p_fs = LAST(&f, vf);
    fx_close(&f);
    return 0;
}

static int test_cavitation(void)
{
    double pmin, p2, q2, pfs;
    ENSURE(run_cavitation("hydraulic.laminar_orifice", "Kc", "1e-11", &pmin, &p2, &q2, &pfs) ==
           0);
    fprintf(stderr, "figure: laminar cavitation min p2 = %g, p2 = %g Pa, q2 = %.9g (%.9f x "
                    "Kc*1bar), p at source = %g\n",
            pmin, p2, q2, q2 / (1e-11 * 1e5), pfs);
    ENSURE(pmin >= 0.0 && p2 == 0.0 && pfs == 0.0);
    ENSURE_REL(q2, 1e-11 * 1e5, 1e-9);

    ENSURE(run_cavitation("hydraulic.turbulent_orifice", "A", "1e-6", &pmin, &p2, &q2, &pfs) ==
           0);
    double want = 0.67 * 1e-6 * sqrt(2.0 * 1e5 / 870.0);
    fprintf(stderr, "figure: turbulent cavitation min p2 = %g, p2 = %g Pa, q2 = %.9g (%.9f x "
                    "Ks*sqrt(1bar))\n",
            pmin, p2, q2, q2 / want);
    ENSURE(pmin >= 0.0 && p2 == 0.0);
    ENSURE_REL(q2, want, 1e-9);
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"laminar_dp", test_laminar_dp},
    {"turbulent_dp", test_turbulent_dp},
    {"laminar_series", test_laminar_series},
    {"turbulent_series", test_turbulent_series},
    {"volume_fill", test_volume_fill},
    {"multiport_fill", test_multiport_fill},
    {"multiport_conserve", test_multiport_conserve},
    {"sign_orifice", test_sign_orifice},
    {"sign_flow_source", test_sign_flow_source},
    {"start_values", test_start_values},
    {"sensors", test_sensors},
    {"sensor_input", test_sensor_input},
    {"sensor_unconnected", test_sensor_unconnected},
    {"cavitation", test_cavitation},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
