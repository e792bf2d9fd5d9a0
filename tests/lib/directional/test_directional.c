/* hoplite — tests of the directional valves (components/hydraulic/directional/).
 *
 * Each test builds a small circuit, runs it and compares logged values with a figure
 * computed here from its closed form (orifice equation, second-order step response, ramp
 * rates, the leak-filling ODE of a closed chamber), never from the component code.
 * Figures are printed to stderr ("figure: ..."). Sign convention (node.h): q at a node is
 * positive out of the valve (the Q component) into the C component on that node.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

#define PI 3.14159265358979323846
#define LAST(f, v) ((v)[fx_n(f) - 1])
#define BAR 1e5

static void setd(fx *f, const char *comp, const char *par, double v)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", v);
    fx_setn(f, comp, par, buf);
}

/* a pressure source named `name` at p (Pa) on `port` */
static void source(fx *f, const char *name, double p, const char *port)
{
    fx_addn(f, "hydraulic.pressure_source", name);
    setd(f, name, "p", p);
    char from[64];
    snprintf(from, sizeof from, "%s.P1", name);
    fx_con(f, from, port);
}

/* orifice equation of one spool edge, the figure the valves must meet */
static double orifice_q(double cq, double f, double d, double x, double dp, double rho)
{
    if (x <= 0.0)
        return 0.0;
    double s = dp >= 0.0 ? 1.0 : -1.0;
    return s * cq * f * PI * d * x * sqrt(2.0 * fabs(dp) / rho);
}

/* the logged value of v at the sample nearest to time t */
static double at_time(const fx *f, const double *v, double t)
{
    const double *tt = fx_time(f);
    size_t best = 0;
    for (size_t i = 0; i < fx_n(f); i++)
        if (fabs(tt[i] - t) < fabs(tt[best] - t))
            best = i;
    return v[best];
}

/* --------------------------------------------------------------------- tables ---- */

/* fx_check_type() for types whose command `in` takes any unit (HL_UNIT_ANY, which the
 * fixture's unit check does not know): the same checks, `in` checked for "*" instead. */
static int check_any_in(const hl_registry *r, const char *name, hl_kind kind,
                        const char *ports, const char *params)
{
    const hl_type *t = hl_registry_find(r, name);
    if (!t || t->nparams < 1 || strcmp(t->params[0].name, "in") != 0 ||
        strcmp(t->params[0].unit, HL_UNIT_ANY) != 0 || !(t->params[0].flags & HL_PAR_INPUT)) {
        fprintf(stderr, "%s: missing, or 'in' is not the first parameter with any unit\n", name);
        return 1;
    }
    int bad = 0;
    if (t->kind != kind || !t->summary || !*t->summary || !t->equations || !*t->equations)
        bad = 1;
    char plist[256] = "", alist[256] = "";
    size_t k = 0;
    for (int i = 0; i < t->nports; i++)
        k += (size_t)snprintf(plist + k, sizeof plist - k, "%s%s", i ? "," : "",
                              t->ports[i].name);
    k = 0;
    for (int i = 0; i < t->nparams; i++) {
        const hl_param_def *p = &t->params[i];
        k += (size_t)snprintf(alist + k, sizeof alist - k, "%s%s", i ? "," : "", p->name);
        if (i > 0 && *p->unit && hl_registry_units_compatible(r, p->unit, p->unit) != 1)
            bad = 1;
        if (!(p->def >= p->min && p->def <= p->max) || !p->summary || !*p->summary)
            bad = 1;
    }
    if (strcmp(plist, ports) != 0 || strcmp(alist, params) != 0)
        bad = 1;
    if (bad)
        fprintf(stderr, "%s: ports '%s' params '%s' (expected '%s' / '%s'), or a unit, "
                        "default or summary is wrong\n", name, plist, alist, ports, params);
    return bad;
}

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    int bad = 0;
    const char *v43 = "in,C_q,rho,d,f_pa,f_pb,f_at,f_bt,x_pa,x_pb,x_at,x_bt,x_vmax,omega_h,"
                      "delta_h,spool_model,r_rise,r_fall,flow_force,k_s,theta_jet";
    bad |= fx_check_type(f.r, "hydraulic.valve_43", HL_KIND_Q, "PP,PT,PA,PB,xv,F_s", v43);
    char v43ls[300];
    snprintf(v43ls, sizeof v43ls, "%s,ls_select", v43);
    bad |= fx_check_type(f.r, "hydraulic.valve_43_ls", HL_KIND_Q, "PP,PT,PA,PB,PL,xv,F_s",
                         v43ls);
    bad |= check_any_in(f.r, "hydraulic.valve_22", HL_KIND_Q, "PP,PA,xv",
                         "in,C_q,rho,d,f,x_vmax,omega_h,delta_h,proportional");
    bad |= check_any_in(f.r, "hydraulic.valve_32", HL_KIND_Q, "PP,PT,PA,xv",
                         "in,C_q,rho,d,f,x_vmax,omega_h,delta_h,proportional");
    bad |= check_any_in(f.r, "hydraulic.valve_42", HL_KIND_Q, "PP,PT,PA,PB,xv",
                         "in,C_q,rho,d,f_pa,f_bt,f_pb,f_at,x_vmax,omega_h,delta_h,"
                         "proportional");
    /* Hopsan's defaults (Hydraulic43Valve: rho 870, the others 890) */
    const hl_type *t = hl_registry_find(f.r, "hydraulic.valve_43");
    ENSURE(t && t->params[hl_type_param_index(t, "rho")].def == 870.0);
    ENSURE(t->params[hl_type_param_index(t, "x_pa")].def == -1e-6);
    ENSURE(t->params[hl_type_param_index(t, "omega_h")].def == 100.0);
    ENSURE(t->params[hl_type_param_index(t, "spool_model")].def == 0.0);
    ENSURE(t->params[hl_type_param_index(t, "flow_force")].def == 0.0);
    t = hl_registry_find(f.r, "hydraulic.valve_43_ls");
    ENSURE(t && t->params[hl_type_param_index(t, "rho")].def == 890.0);
    ENSURE(t->params[hl_type_param_index(t, "ls_select")].def == 0.0);
    fx_close(&f);
    ENSURE(bad == 0);
    return 0;
}

/* ------------------------------------------------------------------- 4/3 valve ---- */

/* A 4/3 valve "v" between four pressure sources; extra (name, value) parameter pairs. */
static int run43(fx *f, const char *type, double pp, double pa, double pb, double pt,
                 const char *const *pars, double stop, double dt)
{
    if (fx_open(f, "v43"))
        return 1;
    fx_addn(f, type, "v");
    for (int i = 0; pars && pars[i]; i += 2)
        fx_setn(f, "v", pars[i], pars[i + 1]);
    source(f, "sp", pp, "v.PP");
    source(f, "sa", pa, "v.PA");
    source(f, "sb", pb, "v.PB");
    source(f, "st", pt, "v.PT");
    fx_sim(f, 0.0, stop, dt, 101);
    return 0;
}

static int test_flow_vs_xv(void)
{
    const double pp = 100 * BAR, pa = 60 * BAR, pb = 30 * BAR, pt = 1 * BAR;
    const double cq = 0.67, rho = 870.0, d = 0.01, ov = 2e-4, xvmax = 0.01;
    const double fpa = 0.5, fpb = 0.6, fat = 0.7, fbt = 0.8;
    /* commands (m), incl. one inside the overlap and one beyond x_vmax */
    const double cmds[] = {-0.012, -0.008, -0.004, -0.001, 1e-4, 0.001, 0.004, 0.008, 0.01};
    double worst = 0.0;
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
        char in[64];
        snprintf(in, sizeof in, "%.17g", cmds[k]);
        const char *pars[] = {"in", in, "x_pa", "0.2 mm", "x_pb", "0.2 mm", "x_at", "0.2 mm",
                              "x_bt", "0.2 mm", "f_pa", "0.5", "f_pb", "0.6", "f_at", "0.7",
                              "f_bt", "0.8", NULL};
        fx f;
        /* the spool settles in 0.15 s (omega_h = 100 rad/s, delta_h = 1: 16*exp(-15)) */
        ENSURE(run43(&f, "hydraulic.valve_43", pp, pa, pb, pt, pars, 0.15, 1e-4) == 0);
        ENSURE_OK(fx_run(&f), f.d);
        double x = fmax(-xvmax, fmin(xvmax, cmds[k]));
        double want_a = orifice_q(cq, fpa, d, x - ov, pp - pa, rho) -
                        orifice_q(cq, fat, d, -x - ov, pa - pt, rho);
        double want_b = orifice_q(cq, fpb, d, -x - ov, pp - pb, rho) -
                        orifice_q(cq, fbt, d, x - ov, pb - pt, rho);
        double qa = LAST(&f, fx_var(&f, "v.PA.q")), qb = LAST(&f, fx_var(&f, "v.PB.q"));
        double qp = LAST(&f, fx_var(&f, "v.PP.q")), qt = LAST(&f, fx_var(&f, "v.PT.q"));
        double xv = LAST(&f, fx_var(&f, "v.xv"));
        fprintf(stderr, "figure: xv %+.4f mm  qA %+.6e (orifice eq. %+.6e)  qB %+.6e "
                        "(%+.6e) m^3/s\n", xv * 1e3, qa, want_a, qb, want_b);
        ENSURE_NEAR(xv, x, 1e-5 * xvmax);
        if (want_a == 0.0 && want_b == 0.0) { /* inside the overlap: closed */
            ENSURE(qa == 0.0 && qb == 0.0 && qp == 0.0 && qt == 0.0);
            fx_close(&f);
            continue;
        }
        double q_main = fabs(want_a) > 0.0 ? want_a : want_b;
        double q_meas = fabs(want_a) > 0.0 ? qa : qb;
        ENSURE_REL(q_meas, q_main, 0.01);
        ENSURE_REL(qa, want_a, 0.01);
        ENSURE_REL(qb, want_b, 0.01);
        worst = fmax(worst, fabs(qa / want_a - 1.0));
        worst = fmax(worst, fabs(qb / want_b - 1.0));
        /* continuity: what enters at P and A/B leaves at A/B and T */
        ENSURE_NEAR(qp + qa + qb + qt, 0.0, 1e-12);
        fx_close(&f);
    }
    fprintf(stderr, "figure: worst flow error against the orifice equation %.3g %%\n",
            worst * 100.0);

    /* A slow ramp command, -10 mm -> +10 mm over 2 s (0.01 m/s): after its start transient
     * the second-order spool follows the ramp with the steady lag 2*delta_h/omega_h*slope
     * = 0.2 mm, so xv(t) = ramp(t - 0.02 s). */
    const char *pars[] = {"x_pa", "0.2 mm", "x_pb", "0.2 mm", "x_at", "0.2 mm", "x_bt", "0.2 mm",
                          "f_pa", "0.5", "f_pb", "0.6", "f_at", "0.7", "f_bt", "0.8", NULL};
    fx f;
    ENSURE(run43(&f, "hydraulic.valve_43", pp, pa, pb, pt, pars, 2.0, 1e-4) == 0);
    hl_model_settings(f.m)->samples = 2001;
    fx_addn(&f, "signal.ramp", "cmd");
    fx_setn(&f, "cmd", "y_0", "-0.01");
    fx_setn(&f, "cmd", "y_A", "0.02");
    fx_setn(&f, "cmd", "t_start", "0");
    fx_setn(&f, "cmd", "t_end", "2");
    fx_con(&f, "cmd.out", "v.in");
    ENSURE_OK(fx_run(&f), f.d);
    const double *vqa = fx_var(&f, "v.PA.q"), *vqb = fx_var(&f, "v.PB.q");
    ENSURE(vqa && vqb);
    const double times[] = {0.3, 0.5, 0.8, 1.2, 1.5, 1.8};
    for (size_t k = 0; k < sizeof times / sizeof times[0]; k++) {
        double x = -0.01 + 0.01 * (times[k] - 0.02);
        double want_a = orifice_q(cq, fpa, d, x - ov, pp - pa, rho) -
                        orifice_q(cq, fat, d, -x - ov, pa - pt, rho);
        double want_b = orifice_q(cq, fpb, d, -x - ov, pp - pb, rho) -
                        orifice_q(cq, fbt, d, x - ov, pb - pt, rho);
        double qa = at_time(&f, vqa, times[k]), qb = at_time(&f, vqb, times[k]);
        fprintf(stderr, "figure: ramp t %.1f s, xv %+.2f mm: qA %.6f x orifice eq., qB %.6f x\n",
                times[k], x * 1e3, qa / want_a, qb / want_b);
        ENSURE_REL(qa, want_a, 0.01);
        ENSURE_REL(qb, want_b, 0.01);
    }
    fx_close(&f);
    return 0;
}

/* Negative overlap P-A, P-B: leakage at the centre position (the forklift thesis 5.1.3). */
static int test_leakage_flow(void)
{
    const double pp = 100 * BAR, pa = 40 * BAR, pb = 20 * BAR, pt = 1 * BAR;
    const double lap = 5e-5, cq = 0.67, rho = 870.0, d = 0.01;
    const char *pars[] = {"in", "0", "x_pa", "-0.05 mm", "x_pb", "-0.05 mm", "x_at", "0.05 mm",
                          "x_bt", "0.05 mm", NULL};
    fx f;
    ENSURE(run43(&f, "hydraulic.valve_43", pp, pa, pb, pt, pars, 0.05, 1e-4) == 0);
    ENSURE_OK(fx_run(&f), f.d);
    double qa = LAST(&f, fx_var(&f, "v.PA.q")), qb = LAST(&f, fx_var(&f, "v.PB.q"));
    double qt = LAST(&f, fx_var(&f, "v.PT.q")), qp = LAST(&f, fx_var(&f, "v.PP.q"));
    double wa = orifice_q(cq, 1.0, d, lap, pp - pa, rho);
    double wb = orifice_q(cq, 1.0, d, lap, pp - pb, rho);
    fprintf(stderr, "figure: centred leakage P->A %.6e m^3/s = %.6f x orifice eq.; P->B "
                    "%.6e = %.6f x\n", qa, qa / wa, qb, qb / wb);
    ENSURE(LAST(&f, fx_var(&f, "v.xv")) == 0.0);
    ENSURE_REL(qa, wa, 0.01);
    ENSURE_REL(qb, wb, 0.01);
    ENSURE(qt == 0.0);
    ENSURE_NEAR(qp, -(qa + qb), 1e-15);
    fx_close(&f);
    return 0;
}

/* The leakage fills closed chambers on A and B: with the volume law dp/dt = beta*q/V and
 * q = K*sqrt(pP - p), K = Cq*pi*d*|x_pa|*sqrt(2/rho):
 *   sqrt(pP - p(t)) = sqrt(pP - p0) - beta*K*t/(2*V). */
static int test_leakage_chamber(void)
{
    const double pp = 100 * BAR, p0 = 1 * BAR, lap = 2e-5, cq = 0.67, rho = 870.0, d = 0.01;
    const double vol = 1e-3, beta = 1e9;
    fx f;
    ENSURE(fx_open(&f, "leak") == 0);
    fx_addn(&f, "hydraulic.valve_43", "v");
    fx_setn(&f, "v", "x_pa", "-0.02 mm");
    fx_setn(&f, "v", "x_pb", "-0.02 mm");
    fx_setn(&f, "v", "x_at", "0.02 mm");
    fx_setn(&f, "v", "x_bt", "0.02 mm");
    source(&f, "sp", pp, "v.PP");
    fx_addn(&f, "hydraulic.tank", "tk");
    fx_con(&f, "tk.P1", "v.PT");
    const char *ch[2] = {"ca", "cb"};
    for (int i = 0; i < 2; i++) {
        fx_addn(&f, "hydraulic.volume_multiport", ch[i]);
        setd(&f, ch[i], "V", vol);
        setd(&f, ch[i], "beta_e", beta);
    }
    fx_con(&f, "ca.P1", "v.PA");
    fx_con(&f, "cb.P1", "v.PB");
    fx_sim(&f, 0.0, 0.25, 1e-5, 251);
    ENSURE_OK(fx_run(&f), f.d);
    const double *t = fx_time(&f), *pa = fx_var(&f, "v.PA.p"), *pb = fx_var(&f, "v.PB.p");
    ENSURE(t && pa && pb);
    double k = cq * PI * d * lap * sqrt(2.0 / rho);
    double worst = 0.0;
    for (size_t i = 1; i < fx_n(&f); i++) {
        double r = sqrt(pp - p0) - beta * k * t[i] / (2.0 * vol);
        if (r < 0.3 * sqrt(pp - p0))
            break; /* near the supply pressure the relative error means little */
        double want = pp - r * r;
        ENSURE(pa[i] > pa[i - 1]); /* the closed chamber's pressure rises */
        ENSURE_NEAR(pb[i], pa[i], 1e-9 * pp); /* equally on both sides */
        worst = fmax(worst, fabs(pa[i] - want) / (want - p0));
        ENSURE_NEAR(pa[i], want, 0.01 * (want - p0));
        if (i % 50 == 0)
            fprintf(stderr, "figure: t %.3f s  pA %.4f bar  analytic %.4f bar\n", t[i],
                    pa[i] / BAR, want / BAR);
    }
    fprintf(stderr, "figure: worst chamber pressure rise error %.3g %%\n", worst * 100.0);
    ENSURE(worst > 0.0);
    fx_close(&f);
    return 0;
}

/* Second-order spool, step command X at t = 0 from rest:
 *   delta < 1: x = X*(1 - exp(-delta*w*t)*(cos(wd*t) + delta/sqrt(1-delta^2)*sin(wd*t)))
 *   delta = 1: x = X*(1 - (1 + w*t)*exp(-w*t)) */
static int test_spool_step(void)
{
    const double w = 200.0, X = 0.005, dt = 1e-5;
    const double deltas[2] = {0.5, 1.0};
    for (int j = 0; j < 2; j++) {
        double dl = deltas[j];
        char sd[32];
        snprintf(sd, sizeof sd, "%g", dl);
        const char *pars[] = {"in", "5 mm", "omega_h", "200", "delta_h", sd, NULL};
        fx f;
        ENSURE(run43(&f, "hydraulic.valve_43", 10 * BAR, 5 * BAR, 5 * BAR, 1 * BAR, pars, 0.05,
                     dt) == 0);
        hl_model_settings(f.m)->samples = 501;
        ENSURE_OK(fx_run(&f), f.d);
        const double *t = fx_time(&f), *xv = fx_var(&f, "v.xv");
        ENSURE(t && xv);
        double worst = 0.0, peak = 0.0;
        for (size_t i = 0; i < fx_n(&f); i++) {
            double want;
            if (dl < 1.0) {
                double wd = w * sqrt(1.0 - dl * dl);
                want = X * (1.0 - exp(-dl * w * t[i]) *
                                      (cos(wd * t[i]) + dl / sqrt(1.0 - dl * dl) * sin(wd * t[i])));
            } else {
                want = X * (1.0 - (1.0 + w * t[i]) * exp(-w * t[i]));
            }
            worst = fmax(worst, fabs(xv[i] - want));
            peak = fmax(peak, xv[i]);
        }
        fprintf(stderr, "figure: delta_h %.1f: worst |xv - analytic| = %.3g %% of the step; "
                        "peak %.4f mm\n", dl, worst / X * 100.0, peak * 1e3);
        ENSURE(worst <= 0.005 * X);
        if (dl < 1.0) /* overshoot exp(-pi*delta/sqrt(1-delta^2)) = 16.3 % */
            ENSURE_REL(peak, X * (1.0 + exp(-PI * dl / sqrt(1.0 - dl * dl))), 0.002);
        else
            ENSURE(peak <= X);
        fx_close(&f);
    }
    /* a command beyond x_vmax: the spool stops at x_vmax */
    const char *pars[] = {"in", "30 mm", "delta_h", "0.3", NULL};
    fx f;
    ENSURE(run43(&f, "hydraulic.valve_43", 10 * BAR, 5 * BAR, 5 * BAR, 1 * BAR, pars, 0.2,
                 1e-4) == 0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *xv = fx_var(&f, "v.xv");
    double mx = 0.0;
    for (size_t i = 0; i < fx_n(&f); i++)
        mx = fmax(mx, xv[i]);
    fprintf(stderr, "figure: command 30 mm, x_vmax 10 mm: max xv %.6f mm\n", mx * 1e3);
    ENSURE(mx <= 0.01);
    ENSURE_NEAR(LAST(&f, xv), 0.01, 1e-9);
    fx_close(&f);
    return 0;
}

/* Rate-limited spool: away from the centre at r_rise, back at r_fall, in both directions. */
static int test_rate_limiter(void)
{
    const double rise = 0.1, fall = 0.4, X = 0.008;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        fx f;
        ENSURE(run43(&f, "hydraulic.valve_43", 10 * BAR, 5 * BAR, 5 * BAR, 1 * BAR,
                     (const char *const[]){"spool_model", "1", "r_rise", "0.1", "r_fall",
                                           "0.4", NULL},
                     0.3, 1e-4) == 0);
        hl_model_settings(f.m)->samples = 3001;
        fx_addn(&f, "signal.pulse", "cmd");
        setd(&f, "cmd", "y_A", sgn * X);
        fx_setn(&f, "cmd", "t_start", "0.01");
        fx_setn(&f, "cmd", "t_end", "0.2");
        fx_con(&f, "cmd.out", "v.in");
        ENSURE_OK(fx_run(&f), f.d);
        const double *xv = fx_var(&f, "v.xv");
        ENSURE(xv);
        /* rise: X/rise = 80 ms from 0.01 s; fall: X/fall = 20 ms from 0.2 s */
        double up = fx_slope(&f, xv, 0.02, 0.08), down = fx_slope(&f, xv, 0.203, 0.217);
        double at_top = 0.0;
        const double *t = fx_time(&f);
        for (size_t i = 0; i < fx_n(&f); i++)
            if (fabs(t[i] - 0.15) < 0.5e-4)
                at_top = xv[i];
        fprintf(stderr, "figure: command %+.0f mm: slope away %.5f m/s (r_rise %.2f), back "
                        "%.5f m/s (r_fall %.2f), held %.4f mm\n", sgn * X * 1e3, up, rise,
                down, fall, at_top * 1e3);
        ENSURE_REL(up, sgn * rise, 1e-3);
        ENSURE_REL(down, -sgn * fall, 1e-3);
        ENSURE_NEAR(at_top, sgn * X, 1e-12);
        ENSURE_NEAR(LAST(&f, xv), 0.0, 1e-12);
        fx_close(&f);
    }
    return 0;
}

/* Flow force (off by default): xv settles where in + F_s/k_s = xv, with
 * F_s = -2*Cq*pi*d*xv*(dp_PA + dp_BT)*cos(theta) for zero overlaps and xv > 0:
 *   xv = in / (1 + 2*Cq*pi*d*(dp_PA + dp_BT)*cos(theta)/k_s). */
static int test_flow_force(void)
{
    const double pp = 100 * BAR, pa = 50 * BAR, pb = 50 * BAR, pt = 1 * BAR;
    const double in = 0.005, ks = 1e6, cq = 0.67, d = 0.01, th = 69.0 * PI / 180.0;
    for (int on = 0; on <= 1; on++) {
        const char *pars[] = {"in", "5 mm", "x_pa", "0", "x_pb", "0", "x_at", "0", "x_bt", "0",
                              "flow_force", on ? "1" : "0", "k_s", "1e6", "theta_jet",
                              "69 deg", NULL};
        fx f;
        ENSURE(run43(&f, "hydraulic.valve_43", pp, pa, pb, pt, pars, 0.2, 1e-4) == 0);
        ENSURE_OK(fx_run(&f), f.d);
        double xv = LAST(&f, fx_var(&f, "v.xv")), fs = LAST(&f, fx_var(&f, "v.F_s"));
        double g = 2.0 * cq * PI * d * ((pp - pa) + (pb - pt)) * cos(th);
        double want = on ? in / (1.0 + g / ks) : in;
        fprintf(stderr, "figure: flow_force %d: xv %.6f mm (analytic %.6f), F_s %.2f N "
                        "(analytic %.2f)\n", on, xv * 1e3, want * 1e3, fs, -g * want);
        ENSURE_REL(xv, want, 1e-3);
        ENSURE_REL(fs, -g * want, 2e-3);
        fx_close(&f);
    }
    return 0;
}

/* LS port: Hopsan's rule is pL = pA for xv >= 0, pB otherwise; ls_select = 1 takes the
 * higher of the two. */
static int test_ls_port(void)
{
    const double pp = 150 * BAR, pa = 80 * BAR, pb = 50 * BAR, pt = 1 * BAR;
    const struct {
        const char *in, *sel;
        double want;
    } cases[] = {
        {"5 mm", "0", pa}, {"-5 mm", "0", pb}, {"5 mm", "1", pa}, {"-5 mm", "1", pa},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *pars[] = {"in", cases[k].in, "ls_select", cases[k].sel, NULL};
        fx f;
        ENSURE(run43(&f, "hydraulic.valve_43_ls", pp, pa, pb, pt, pars, 0.1, 1e-4) == 0);
        fx_addn(&f, "hydraulic.volume_multiport", "lsv");
        fx_setn(&f, "lsv", "V", "0.1 L");
        fx_con(&f, "lsv.P1", "v.PL");
        ENSURE_OK(fx_run(&f), f.d);
        double pl = LAST(&f, fx_var(&f, "v.PL.p")), ql = LAST(&f, fx_var(&f, "v.PL.q"));
        fprintf(stderr, "figure: in %s ls_select %s: pL %.4f bar (want %.1f), qL %.3g\n",
                cases[k].in, cases[k].sel, pl / BAR, cases[k].want / BAR, ql);
        ENSURE_REL(pl, cases[k].want, 1e-9);
        ENSURE(fabs(ql) < 1e-9); /* the LS volume has filled to pL */
        fx_close(&f);
    }
    return 0;
}

/* Cavitation guard: a small closed chamber on A, drained through A-T into a 0 Pa tank by
 * a fully open spool, would be driven below 0 Pa by the TLM step; the valve must keep every
 * port pressure >= 0 and the chamber must empty to the tank pressure. */
static int test_cavitation(void)
{
    fx f;
    ENSURE(fx_open(&f, "cav") == 0);
    fx_addn(&f, "hydraulic.valve_43", "v");
    fx_setn(&f, "v", "in", "-10 mm");
    fx_setn(&f, "v", "omega_h", "1000");
    source(&f, "sp", 100 * BAR, "v.PP");
    source(&f, "sb", 50 * BAR, "v.PB");
    fx_addn(&f, "hydraulic.tank", "tk");
    fx_setn(&f, "tk", "p", "0");
    fx_con(&f, "tk.P1", "v.PT");
    fx_addn(&f, "hydraulic.volume_multiport", "ca");
    fx_setn(&f, "ca", "V", "0.01 L");
    fx_con(&f, "ca.P1", "v.PA");
    fx_startn(&f, "ca", "P1", "p", "50 bar");
    fx_sim(&f, 0.0, 0.05, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *pa = fx_var(&f, "v.PA.p"), *pt = fx_var(&f, "v.PT.p");
    ENSURE(pa && pt);
    double lo = HUGE_VAL;
    for (size_t i = 0; i < fx_n(&f); i++) {
        ENSURE(isfinite(pa[i]) && pa[i] >= 0.0 && pt[i] >= 0.0);
        lo = fmin(lo, pa[i]);
    }
    fprintf(stderr, "figure: drained chamber: start %.1f bar, lowest %.3g Pa, end %.3g Pa\n",
            pa[0] / BAR, lo, LAST(&f, pa));
    ENSURE(pa[0] > 49 * BAR);
    ENSURE(LAST(&f, pa) < 0.01 * BAR);
    fx_close(&f);
    return 0;
}

/* Hopsan's validation case hydraulic-43-valve-test (Hopsan 0.6.x reference results,
 * ../shared/hopsan-validation/hydraulic-43-valve-test/case.hvd): a ramp -1 mm -> +1 mm over
 * 1 s drives the valve (omega_h 1000 rad/s, underlaps 0.1 mm, xv starting at -1 mm) between
 * pressure sources P 200 bar, A and B 100 bar, T 1 bar; flow sensors on the four ports.
 * The reference values below are copied from case.hvd (flows in m^3/s). Tolerance 1 % of
 * the largest flow, as the case's own (0.01). */
static int test_hopsan_43_case(void)
{
    static const struct {
        double t, qa, qb, qp, qt;
    } ref[] = {
        {0.1, -0.0028444, 0.00285873, -0.00285873, 0.0028444},
        {0.25, -0.00190254, 0.00191213, -0.00191213, 0.00190254},
        {0.502, -1.10081e-05, 1.41713e-05, -0.000631066, 0.000627903},
        {0.75, 0.00187427, -0.00186487, -0.00187427, 0.00186487},
        {1.0, 0.00345193, -0.00343463, -0.00345193, 0.00343463},
    };
    const double qmax = 0.00347;
    fx f;
    ENSURE(fx_open(&f, "Hydraulic43ValveTest") == 0);
    fx_addn(&f, "signal.ramp", "Ramp");
    fx_setn(&f, "Ramp", "y_0", "-0.001");
    fx_setn(&f, "Ramp", "y_A", "0.002");
    fx_setn(&f, "Ramp", "t_start", "0");
    fx_setn(&f, "Ramp", "t_end", "1");
    fx_addn(&f, "hydraulic.valve_43", "v");
    const char *kv[] = {"C_q", "0.67", "rho", "890", "d", "0.01", "x_pa", "-1e-4", "x_pb",
                        "-1e-4", "x_at", "-1e-4", "x_bt", "-1e-4", "x_vmax", "0.01",
                        "omega_h", "1000", "delta_h", "1", NULL};
    for (int i = 0; kv[i]; i += 2)
        fx_setn(&f, "v", kv[i], kv[i + 1]);
    fx_startn(&f, "v", "xv", "value", "-0.001");
    fx_con(&f, "Ramp.out", "v.in");
    source(&f, "sa", 100 * BAR, "v.PA");
    source(&f, "sb", 100 * BAR, "v.PB");
    source(&f, "sp", 200 * BAR, "v.PP");
    source(&f, "st", 1 * BAR, "v.PT");
    const char *port[4] = {"v.PA", "v.PB", "v.PP", "v.PT"};
    const char *sens[4] = {"fa", "fb", "fp", "ft"};
    for (int i = 0; i < 4; i++) {
        fx_addn(&f, "hydraulic.flow_sensor", sens[i]);
        char from[16];
        snprintf(from, sizeof from, "%s.P1", sens[i]);
        fx_con(&f, from, port[i]);
    }
    fx_sim(&f, 0.0, 1.0, 1e-3, 1001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *qa = fx_var(&f, "fa.out"), *qb = fx_var(&f, "fb.out");
    const double *qp = fx_var(&f, "fp.out"), *qt = fx_var(&f, "ft.out");
    ENSURE(qa && qb && qp && qt);
    double worst = 0.0;
    for (size_t k = 0; k < sizeof ref / sizeof ref[0]; k++) {
        double got[4] = {at_time(&f, qa, ref[k].t), at_time(&f, qb, ref[k].t),
                         at_time(&f, qp, ref[k].t), at_time(&f, qt, ref[k].t)};
        double want[4] = {ref[k].qa, ref[k].qb, ref[k].qp, ref[k].qt};
        fprintf(stderr, "figure: t %.3f s  qA %+.6e (Hopsan %+.6e)  qP %+.6e (Hopsan %+.6e)\n",
                ref[k].t, got[0], want[0], got[2], want[2]);
        for (int i = 0; i < 4; i++) {
            worst = fmax(worst, fabs(got[i] - want[i]) / qmax);
            ENSURE_NEAR(got[i], want[i], 0.01 * qmax);
        }
    }
    fprintf(stderr, "figure: worst difference from Hopsan %.3g %% of the largest flow\n",
            worst * 100.0);
    fx_close(&f);
    return 0;
}

/* --------------------------------------------------------- 2/2, 3/2, 4/2 valves ---- */

/* command signal: a step from 0 to y_A at 0.1 s; valve settles by 0.1 s and by 0.25 s */
static void step_cmd(fx *f, const char *ya)
{
    fx_addn(f, "signal.step", "cmd");
    fx_setn(f, "cmd", "y_A", ya);
    fx_setn(f, "cmd", "t_step", "0.1");
    fx_con(f, "cmd.out", "v.in");
}

static int test_valve_22(void)
{
    const double pp = 100 * BAR, pa = 20 * BAR, cq = 0.67, rho = 890.0, d = 0.01, fr = 0.5;
    const double xvmax = 0.01;
    /* on/off: closed, then open at x_vmax after the step; proportional: opening = in */
    const struct {
        const char *prop, *ya;
        double x_after;
    } cases[] = {{"0", "1", xvmax}, {"0", "0.4", 0.0}, {"1", "0.004", 0.004},
                 {"1", "0.05", xvmax}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fx f;
        ENSURE(fx_open(&f, "v22") == 0);
        fx_addn(&f, "hydraulic.valve_22", "v");
        fx_setn(&f, "v", "proportional", cases[k].prop);
        fx_setn(&f, "v", "f", "0.5");
        source(&f, "sp", pp, "v.PP");
        source(&f, "sa", pa, "v.PA");
        step_cmd(&f, cases[k].ya);
        fx_sim(&f, 0.0, 0.25, 1e-5, 251);
        ENSURE_OK(fx_run(&f), f.d);
        const double *qa = fx_var(&f, "v.PA.q"), *qp = fx_var(&f, "v.PP.q");
        double before = at_time(&f, qa, 0.09), after = LAST(&f, qa);
        double want = orifice_q(cq, fr, d, cases[k].x_after, pp - pa, rho);
        fprintf(stderr, "figure: 2/2 proportional %s, in 0 -> %s: q %.3g before, %.6e after "
                        "(orifice eq. %.6e)\n", cases[k].prop, cases[k].ya, before, after, want);
        ENSURE(before == 0.0);
        if (want == 0.0)
            ENSURE(after == 0.0);
        else
            ENSURE_REL(after, want, 0.01);
        ENSURE(LAST(&f, qp) == -after);
        fx_close(&f);
    }
    return 0;
}

static int test_valve_32(void)
{
    const double pp = 100 * BAR, pa = 40 * BAR, pt = 1 * BAR, cq = 0.67, rho = 890.0;
    const double d = 0.01, xvmax = 0.01;
    const struct {
        const char *prop, *ya;
        double x;
    } cases[] = {{"0", "1", xvmax}, {"1", "0.004", 0.004}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fx f;
        ENSURE(fx_open(&f, "v32") == 0);
        fx_addn(&f, "hydraulic.valve_32", "v");
        fx_setn(&f, "v", "proportional", cases[k].prop);
        source(&f, "sp", pp, "v.PP");
        source(&f, "sa", pa, "v.PA");
        source(&f, "st", pt, "v.PT");
        step_cmd(&f, cases[k].ya);
        fx_sim(&f, 0.0, 0.25, 1e-5, 251);
        ENSURE_OK(fx_run(&f), f.d);
        const double *qa = fx_var(&f, "v.PA.q"), *qp = fx_var(&f, "v.PP.q");
        const double *qt = fx_var(&f, "v.PT.q");
        /* at rest A drains to T through the full opening */
        double rest = -orifice_q(cq, 1.0, d, xvmax, pa - pt, rho);
        double x = cases[k].x;
        double on = orifice_q(cq, 1.0, d, x, pp - pa, rho) -
                    orifice_q(cq, 1.0, d, xvmax - x, pa - pt, rho);
        double b = at_time(&f, qa, 0.09), a = LAST(&f, qa);
        fprintf(stderr, "figure: 3/2 proportional %s: qA at rest %.6e (orifice eq. %.6e), "
                        "switched %.6e (%.6e)\n", cases[k].prop, b, rest, a, on);
        ENSURE_REL(b, rest, 0.01);
        ENSURE(at_time(&f, qp, 0.09) == 0.0);
        ENSURE_REL(a, on, 0.01);
        if (x == xvmax) /* A-T closes as the spool reaches x_vmax */
            ENSURE(fabs(LAST(&f, qt)) < 1e-4 * fabs(a));
        ENSURE_NEAR(LAST(&f, qp) + a + LAST(&f, qt), 0.0, 1e-12);
        fx_close(&f);
    }
    return 0;
}

static int test_valve_42(void)
{
    const double pp = 100 * BAR, pa = 40 * BAR, pb = 30 * BAR, pt = 1 * BAR, cq = 0.67;
    const double rho = 890.0, d = 0.01, xvmax = 0.01;
    const double fpa = 0.9, fbt = 0.8, fpb = 0.7, fat = 0.6;
    const struct {
        const char *prop, *ya;
        double x;
    } cases[] = {{"0", "1", xvmax}, {"1", "0.004", 0.004}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fx f;
        ENSURE(fx_open(&f, "v42") == 0);
        fx_addn(&f, "hydraulic.valve_42", "v");
        fx_setn(&f, "v", "proportional", cases[k].prop);
        setd(&f, "v", "f_pa", fpa);
        setd(&f, "v", "f_bt", fbt);
        setd(&f, "v", "f_pb", fpb);
        setd(&f, "v", "f_at", fat);
        source(&f, "sp", pp, "v.PP");
        source(&f, "sa", pa, "v.PA");
        source(&f, "sb", pb, "v.PB");
        source(&f, "st", pt, "v.PT");
        step_cmd(&f, cases[k].ya);
        fx_sim(&f, 0.0, 0.25, 1e-5, 251);
        ENSURE_OK(fx_run(&f), f.d);
        const double *qa = fx_var(&f, "v.PA.q"), *qb = fx_var(&f, "v.PB.q");
        double x = cases[k].x;
        /* at rest P->B and A->T fully open */
        double ra = -orifice_q(cq, fat, d, xvmax, pa - pt, rho);
        double rb = orifice_q(cq, fpb, d, xvmax, pp - pb, rho);
        double sa = orifice_q(cq, fpa, d, x, pp - pa, rho) -
                    orifice_q(cq, fat, d, xvmax - x, pa - pt, rho);
        double sb = orifice_q(cq, fpb, d, xvmax - x, pp - pb, rho) -
                    orifice_q(cq, fbt, d, x, pb - pt, rho);
        double ba = at_time(&f, qa, 0.09), bb = at_time(&f, qb, 0.09);
        double aa = LAST(&f, qa), ab = LAST(&f, qb);
        fprintf(stderr, "figure: 4/2 proportional %s: at rest qA %.6e (%.6e) qB %.6e (%.6e); "
                        "switched qA %.6e (%.6e) qB %.6e (%.6e)\n", cases[k].prop, ba, ra, bb,
                rb, aa, sa, ab, sb);
        ENSURE_REL(ba, ra, 0.01);
        ENSURE_REL(bb, rb, 0.01);
        ENSURE_REL(aa, sa, 0.01);
        ENSURE_REL(ab, sb, 0.01);
        fx_close(&f);
    }
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"flow_vs_xv", test_flow_vs_xv},
    {"leakage_flow", test_leakage_flow},
    {"leakage_chamber", test_leakage_chamber},
    {"spool_step", test_spool_step},
    {"rate_limiter", test_rate_limiter},
    {"flow_force", test_flow_force},
    {"ls_port", test_ls_port},
    {"cavitation", test_cavitation},
    {"hopsan_43_case", test_hopsan_43_case},
    {"valve_22", test_valve_22},
    {"valve_32", test_valve_32},
    {"valve_42", test_valve_42},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
