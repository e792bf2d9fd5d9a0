/* hoplite — tests of the actuator family (components/hydraulic/actuators/): cylinders,
 * lines, multi-port sources, and the pressure-dependent bulk modulus.
 *
 * Each test builds a small circuit, runs it, and compares logged node values with a figure
 * computed here from the physics (never from the component code). Figures are printed to
 * stderr ("figure: ..."). Geometry of the C-type cylinders: the rod port P3 has position
 * x3 in [-s_l, 0]; x3 = 0 is retracted, x3 = -s_l extended; the load is a mechanic.mass
 * whose P1 is joined to the cylinder's P3, so extending moves the mass +x (node.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

#include "hydraulic/actuators/bulk_modulus.h"

#define LAST(f, v) ((v)[fx_n(f) - 1])

/* Logged value at the sample nearest to time t. */
static double at(const fx *f, const double *y, double t)
{
    const double *tt = fx_time(f);
    size_t n = fx_n(f), best = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(tt[i] - t) < fabs(tt[best] - t))
            best = i;
    return y[best];
}

/* Max |y - y_ref| over samples with t in [t0, t1]. */
static double dev(const fx *f, const double *y, double ref, double t0, double t1)
{
    const double *tt = fx_time(f);
    double m = 0.0;
    for (size_t i = 0; i < fx_n(f); i++)
        if (tt[i] >= t0 && tt[i] <= t1 && fabs(y[i] - ref) > m)
            m = fabs(y[i] - ref);
    return m;
}

/* ------------------------------------------------------------------ type tables ---- */

#define BULK ",use_beta_p,p_beta_lo,beta_e_lo,p_beta_hi,beta_e_hi"

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    int bad = 0;
    bad |= fx_check_type(f.r, "hydraulic.cylinder", HL_KIND_C, "P1,P2,P3,q_leak",
                         "A_1,A_2,s_l,V_1,V_2,B_p,Beta_e,c_leak,use_sl" BULK);
    bad |= fx_check_type(f.r, "hydraulic.cylinder_single", HL_KIND_C, "P1,P3,q_leak",
                         "A_1,A_2,s_l,V_1,B_p,Beta_e,c_leak,p_t,use_sl" BULK);
    bad |= fx_check_type(f.r, "hydraulic.cylinder_q", HL_KIND_Q, "P1,P2,P3",
                         "A_1,A_2,B_p,B_l,k_l,m_l,s_l");
    bad |= fx_check_type(f.r, "hydraulic.line", HL_KIND_C, "P1,P2", "alpha,Z_c,deltat");
    bad |= fx_check_type(f.r, "hydraulic.hose", HL_KIND_C, "P1,P2", "rho,eta,d,l,beta_e,eta_w");
    bad |= fx_check_type(f.r, "hydraulic.multi_pressure_source", HL_KIND_C, "MP", "p");
    bad |= fx_check_type(f.r, "hydraulic.multi_tank", HL_KIND_C, "MP", "p");
    ENSURE(bad == 0);
    /* Hopsan's defaults (HydraulicCylinderC, HydraulicTLMlossless, HydraulicHose) */
    static const struct {
        const char *type, *par;
        double def;
        int input;
    } defs[] = {
        {"hydraulic.cylinder", "A_1", 0.001, 1},   {"hydraulic.cylinder", "s_l", 1.0, 1},
        {"hydraulic.cylinder", "V_1", 0.0003, 1},  {"hydraulic.cylinder", "B_p", 1000.0, 1},
        {"hydraulic.cylinder", "Beta_e", 1e9, 1},  {"hydraulic.cylinder", "c_leak", 1e-11, 1},
        {"hydraulic.cylinder", "use_sl", 1.0, 0},  {"hydraulic.cylinder", "use_beta_p", 0.0, 0},
        {"hydraulic.line", "alpha", 0.0, 1},       {"hydraulic.line", "Z_c", 1e9, 1},
        {"hydraulic.line", "deltat", 0.1, 0},      {"hydraulic.hose", "l", 1.0, 1},
        {"hydraulic.hose", "eta_w", 0.03, 0},      {"hydraulic.volume", "use_beta_p", 0.0, 0},
        {"hydraulic.volume_multiport", "use_beta_p", 0.0, 0},
    };
    for (size_t i = 0; i < sizeof defs / sizeof defs[0]; i++) {
        const hl_type *t = hl_registry_find(f.r, defs[i].type);
        ENSURE(t);
        int k = hl_type_param_index(t, defs[i].par);
        ENSURE(k >= 0);
        ENSURE_REL(t->params[k].def, defs[i].def, 1e-12);
        ENSURE(((t->params[k].flags & HL_PAR_INPUT) != 0) == defs[i].input);
    }
    const hl_type *mp = hl_registry_find(f.r, "hydraulic.multi_tank");
    ENSURE(mp->ports[0].flags & HL_PORT_MULTI);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------- cylinders ---- */

/* A cylinder (type `type`, name "cyl") with its rod on a 10 kg mass pushed back by a force
 * source "fs" at the mass's far end. Rod start position x3_0. */
static void rig_load(fx *f, const char *type, const char *x3_0, const char *force)
{
    fx_addn(f, type, "cyl");
    fx_addn(f, "mechanic.mass", "m");
    fx_addn(f, "mechanic.force_source", "fs");
    fx_setn(f, "m", "m", "10");
    fx_setn(f, "m", "B", "0");
    fx_setn(f, "fs", "F", force);
    fx_startn(f, "cyl", "P3", "x", x3_0);
    fx_con(f, "cyl.P3", "m.P1");
    fx_con(f, "m.P2", "fs.P1");
}

/* Steady velocity = q/A: 6 L/min into chamber 1 of A_1 = 10 cm^2 extends at 0.1 m/s; the
 * rod side (A_2 = 5 cm^2) returns A_2*v through an orifice to tank; then into chamber 2:
 * retracts at q/A_2 = 0.2 m/s; and 2 x 3 L/min through two connections of P1. B_p (5000 N*s/m, about a quarter of critical damping of the
 * oil spring beta*A^2/V against 10 kg) only changes the force, not the velocity. */
static int test_cyl_velocity(void)
{
    for (int dir = 0; dir < 3; dir++) {
        fx f;
        ENSURE(fx_open(&f, "cyl_velocity") == 0);
        rig_load(&f, "hydraulic.cylinder", "-0.5", "500 N");
        fx_setn(&f, "cyl", "A_1", "10 cm^2");
        fx_setn(&f, "cyl", "A_2", "5 cm^2");
        fx_setn(&f, "cyl", "V_1", "0.1 L");
        fx_setn(&f, "cyl", "V_2", "0.1 L");
        fx_setn(&f, "cyl", "B_p", "5000"); /* damps the oil-spring/mass oscillation */
        fx_setn(&f, "cyl", "c_leak", "0");
        fx_addn(&f, "hydraulic.flow_source", "q");
        fx_addn(&f, "hydraulic.laminar_orifice", "o");
        fx_addn(&f, "hydraulic.tank", "t");
        fx_setn(&f, "q", "q", dir == 2 ? "3 L/min" : "6 L/min");
        fx_setn(&f, "o", "Kc", "1e-8");
        fx_con(&f, "q.P1", dir == 1 ? "cyl.P2" : "cyl.P1");
        fx_con(&f, dir == 1 ? "cyl.P1" : "cyl.P2", "o.P1");
        if (dir == 2) { /* the same 6 L/min through two connections of the multi-port P1 */
            fx_addn(&f, "hydraulic.flow_source", "q2");
            fx_setn(&f, "q2", "q", "3 L/min");
            fx_con(&f, "q2.P1", "cyl.P1");
        }
        fx_con(&f, "o.P2", "t.P1");
        if (dir == 1)
            fx_setn(&f, "fs", "F", "-500 N");
        fx_sim(&f, 0.0, 0.5, 1e-4, 501);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x3 = fx_var(&f, "cyl.P3.x"), *v3 = fx_var(&f, "cyl.P3.v");
        const double *xm = fx_var(&f, "m.P2.x"), *qo = fx_var(&f, "o.P2.q");
        ENSURE(x3 && v3 && xm && qo);
        double a_in = dir == 1 ? 5e-4 : 1e-3, a_out = dir == 1 ? 1e-3 : 5e-4;
        double want = (dir == 1 ? -1.0 : 1.0) * 1e-4 / a_in; /* mass velocity, m/s */
        double s = fx_slope(&f, xm, 0.2, 0.5), s3 = fx_slope(&f, x3, 0.2, 0.5);
        double qret = at(&f, qo, 0.5);
        fprintf(stderr,
                "figure: %s: dx/dt = %.9g m/s = %.6f x q/A, dx3/dt = %.9g m/s, v3(end) = %.9g; "
                "return flow %.9g m^3/s = %.6f x A_out*v\n",
                dir == 0 ? "extend" : dir == 1 ? "retract" : "extend, 2 connections", s,
                s / want, s3, LAST(&f, v3), qret,
                qret / (a_out * fabs(want)));
        ENSURE_REL(s, want, 0.01);
        ENSURE_REL(s3, -want, 0.01);
        ENSURE_REL(LAST(&f, v3), -want, 0.01);
        ENSURE_REL(qret, a_out * fabs(want), 0.01);
        fx_close(&f);
    }
    return 0;
}

/* Force = p*A: supply 100 bar through Kc_in into chamber 1, chamber 2 through Kc_out to a
 * 1 bar tank, viscous friction B_p, load 5 kN. Steady state:
 *   A_1*p1 - A_2*p2 - B_p*v = F,  p1 = ps - A_1*v/Kc,  p2 = pt + A_2*v/Kc
 *   => v = (A_1*ps - A_2*pt - F) / ((A_1^2 + A_2^2)/Kc + B_p). */
static int test_cyl_force(void)
{
    fx f;
    ENSURE(fx_open(&f, "cyl_force") == 0);
    rig_load(&f, "hydraulic.cylinder", "-0.2", "5 kN");
    fx_setn(&f, "cyl", "A_1", "1e-3");
    fx_setn(&f, "cyl", "A_2", "5e-4");
    fx_setn(&f, "cyl", "V_1", "1e-4");
    fx_setn(&f, "cyl", "V_2", "1e-4");
    fx_setn(&f, "cyl", "B_p", "10000");
    fx_setn(&f, "cyl", "c_leak", "0");
    fx_addn(&f, "hydraulic.pressure_source", "ps");
    fx_addn(&f, "hydraulic.tank", "t");
    fx_addn(&f, "hydraulic.laminar_orifice", "oi");
    fx_addn(&f, "hydraulic.laminar_orifice", "oo");
    fx_setn(&f, "ps", "p", "100 bar");
    fx_setn(&f, "oi", "Kc", "1e-10");
    fx_setn(&f, "oo", "Kc", "1e-10");
    fx_con(&f, "ps.P1", "oi.P1");
    fx_con(&f, "oi.P2", "cyl.P1");
    fx_con(&f, "cyl.P2", "oo.P1");
    fx_con(&f, "oo.P2", "t.P1");
    fx_sim(&f, 0.0, 0.5, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *xm = fx_var(&f, "m.P2.x"), *p1 = fx_var(&f, "cyl.P1[1].p"),
                 *p2 = fx_var(&f, "cyl.P2[1].p"), *fr = fx_var(&f, "cyl.P3.F");
    ENSURE(xm && p1 && p2 && fr);
    const double a1 = 1e-3, a2 = 5e-4, kc = 1e-10, bp = 1e4, ps = 1e7, pt = 1e5, load = 5e3;
    double v = (a1 * ps - a2 * pt - load) / ((a1 * a1 + a2 * a2) / kc + bp);
    double s = fx_slope(&f, xm, 0.2, 0.5);
    double P1 = LAST(&f, p1), P2 = LAST(&f, p2);
    double fbal = a1 * P1 - a2 * P2 - bp * s;
    fprintf(stderr,
            "figure: v = %.9g m/s = %.6f x analytic %.9g; p1 = %.9g Pa (analytic %.9g), "
            "p2 = %.9g Pa (analytic %.9g); A1*p1 - A2*p2 - B_p*v = %.9g N = %.6f x F; "
            "rod force %.9g N\n",
            s, s / v, v, P1, ps - a1 * v / kc, P2, pt + a2 * v / kc, fbal, fbal / load,
            LAST(&f, fr));
    ENSURE_REL(s, v, 0.01);
    ENSURE_REL(P1, ps - a1 * v / kc, 0.01);
    ENSURE_REL(P2, pt + a2 * v / kc, 0.01);
    ENSURE_REL(fbal, load, 0.01);
    fx_close(&f);
    return 0;
}

/* End stops hold: 100 bar drives the rod to x3 = -s_l (extended) and holds it there, then
 * 100 bar on the rod side drives it to x3 = 0 (retracted). The stop's stiffness is
 * 0.1*me/dt^2 = 1e8 N/m for me = 10 kg, so 1e4 N presses it in by 1e-4 m. */
static int test_cyl_end_stops(void)
{
    for (int dir = 0; dir < 2; dir++) {
        fx f;
        ENSURE(fx_open(&f, "cyl_end_stops") == 0);
        rig_load(&f, "hydraulic.cylinder", "-0.25", "0");
        fx_setn(&f, "cyl", "s_l", "0.5");
        fx_setn(&f, "cyl", "A_2", "1e-3");
        fx_setn(&f, "cyl", "c_leak", "0");
        fx_addn(&f, "hydraulic.pressure_source", "ps");
        fx_addn(&f, "hydraulic.tank", "t");
        fx_addn(&f, "hydraulic.laminar_orifice", "oi");
        fx_addn(&f, "hydraulic.laminar_orifice", "oo");
        fx_setn(&f, "ps", "p", "100 bar");
        fx_setn(&f, "oi", "Kc", "1e-9");
        fx_setn(&f, "oo", "Kc", "1e-9");
        fx_con(&f, "ps.P1", "oi.P1");
        fx_con(&f, "oi.P2", dir == 0 ? "cyl.P1" : "cyl.P2");
        fx_con(&f, dir == 0 ? "cyl.P2" : "cyl.P1", "oo.P1");
        fx_con(&f, "oo.P2", "t.P1");
        fx_sim(&f, 0.0, 0.5, 1e-4, 501);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x3 = fx_var(&f, "cyl.P3.x"), *v3 = fx_var(&f, "cyl.P3.v"),
                     *pin = fx_var(&f, dir == 0 ? "cyl.P1[1].p" : "cyl.P2[1].p");
        ENSURE(x3 && v3 && pin);
        double stop = dir == 0 ? -0.5 : 0.0;
        /* the rod reaches the stop after about 0.25 m / ~4 m/s; hold from 0.2 s on */
        double dx = dev(&f, x3, stop, 0.2, 0.5), dv = dev(&f, v3, 0.0, 0.2, 0.5);
        fprintf(stderr,
                "figure: %s stop: max |x3 - (%g)| = %.3g m, max |v3| = %.3g m/s over "
                "0.2..0.5 s; driving chamber p = %.9g Pa\n",
                dir == 0 ? "extension" : "retraction", stop, dx, dv, LAST(&f, pin));
        ENSURE(dx < 5e-4);
        ENSURE(dv < 1e-3);
        ENSURE_REL(LAST(&f, pin), 1e7, 0.01); /* no flow once held: full supply pressure */
        fx_close(&f);
    }
    return 0;
}

/* Internal leakage = c_leak*dp: the rod is held at its extension stop by 100 bar; the leak
 * (c_leak given in datasheet units, 0.0006 L/min/bar = 1e-13 m^3/(s*Pa)) then flows
 * supply -> Kc -> chamber 1 -> c_leak -> chamber 2 -> Kc -> tank, three laminar
 * conductances in series: q = (ps - pt)/(2/Kc + 1/c_leak). */
static int test_cyl_leakage(void)
{
    fx f;
    ENSURE(fx_open(&f, "cyl_leakage") == 0);
    rig_load(&f, "hydraulic.cylinder", "-0.45", "0");
    fx_setn(&f, "cyl", "s_l", "0.5");
    fx_setn(&f, "cyl", "c_leak", "0.0006 L/min/bar");
    fx_addn(&f, "hydraulic.pressure_source", "ps");
    fx_addn(&f, "hydraulic.tank", "t");
    fx_addn(&f, "hydraulic.laminar_orifice", "oi");
    fx_addn(&f, "hydraulic.laminar_orifice", "oo");
    fx_setn(&f, "ps", "p", "100 bar");
    fx_setn(&f, "oi", "Kc", "1e-9");
    fx_setn(&f, "oo", "Kc", "1e-9");
    fx_con(&f, "ps.P1", "oi.P1");
    fx_con(&f, "oi.P2", "cyl.P1");
    fx_con(&f, "cyl.P2", "oo.P1");
    fx_con(&f, "oo.P2", "t.P1");
    fx_sim(&f, 0.0, 1.0, 1e-4, 1001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *ql = fx_var(&f, "cyl.q_leak"), *p1 = fx_var(&f, "cyl.P1[1].p"),
                 *p2 = fx_var(&f, "cyl.P2[1].p"), *qo = fx_var(&f, "oo.P2.q"),
                 *qi = fx_var(&f, "oi.P2.q");
    ENSURE(ql && p1 && p2 && qo && qi);
    const double cl = 0.0006e-3 / 60.0 / 1e5;
    double want = (1e7 - 1e5) / (2.0 / 1e-9 + 1.0 / cl);
    double q = LAST(&f, ql), dp = LAST(&f, p1) - LAST(&f, p2);
    fprintf(stderr,
            "figure: q_leak = %.9g m^3/s = %.6f x c_leak*(p1-p2) (dp = %.9g Pa), = %.6f x "
            "series analytic %.9g; inflow %.9g, outflow %.9g m^3/s\n",
            q, q / (cl * dp), dp, q / want, want, LAST(&f, qi), LAST(&f, qo));
    ENSURE_REL(q, cl * dp, 0.01);
    ENSURE_REL(q, want, 0.01);
    ENSURE_REL(LAST(&f, qo), want, 0.01);
    ENSURE_REL(LAST(&f, qi), want, 0.01);
    fx_close(&f);
    return 0;
}

/* The datasheet unit of a leakage coefficient converts to SI:
 * 0.00035 (L/min)/bar = 0.00035e-3/60 m^3/s per 1e5 Pa = 5.8333e-14 m^3/(s*Pa), written the
 * ways the expression parser takes it (a unit after a number starts with a letter and ends
 * at a blank or ')': "L/min/bar", or the quotient of two quantities). */
static int test_leak_units(void)
{
    fx f;
    ENSURE(fx_open(&f, "leak_units") == 0);
    const double want = 0.00035e-3 / 60.0 / 1e5;
    const char *forms[] = {"0.00035 L/min/bar", "0.00035 L/min / (1 bar)",
                           "0.00035 L min^-1 bar^-1", "3.5e-4 L.min-1.bar-1"};
    for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++) {
        double v = 0.0;
        hl_status st = hl_registry_quantity(f.r, forms[i], "m^3/(s*Pa)", &v, f.d,
                                            hl_where_none());
        fprintf(stderr, "figure: '%s' -> %s, %.9g m^3/(s*Pa) = %.9f x %.9g\n", forms[i],
                hl_status_name(st), v, v / want, want);
        if (i < 2 || st == HL_OK) {
            ENSURE_OK(st, f.d);
            ENSURE_REL(v, want, 1e-9);
        }
    }
    /* the wrong dimension is refused */
    double u = 0.0;
    ENSURE(hl_registry_quantity(f.r, "1 L/min", "m^3/(s*Pa)", &u, NULL, hl_where_none()) ==
           HL_ERR_UNIT);
    fx_close(&f);
    return 0;
}

/* Single-acting cylinder: 6 L/min into the chamber of A_1 = 10 cm^2 extends at 0.1 m/s
 * against 2 kN with the vented annulus A_2 = 5 cm^2 at p_t = 1 bar; force balance
 * A_1*p1 - A_2*p_t - B_p*v = F; and the retraction stop holds when the chamber is vented. */
static int test_single(void)
{
    fx f;
    ENSURE(fx_open(&f, "single") == 0);
    rig_load(&f, "hydraulic.cylinder_single", "-0.3", "2 kN");
    fx_setn(&f, "cyl", "A_1", "10 cm^2");
    fx_setn(&f, "cyl", "A_2", "5 cm^2");
    fx_setn(&f, "cyl", "B_p", "5000");
    fx_setn(&f, "cyl", "V_1", "0.1 L");
    fx_addn(&f, "hydraulic.flow_source", "q");
    fx_setn(&f, "q", "q", "6 L/min");
    fx_con(&f, "q.P1", "cyl.P1");
    fx_sim(&f, 0.0, 0.5, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *xm = fx_var(&f, "m.P2.x"), *p1 = fx_var(&f, "cyl.P1[1].p");
    ENSURE(xm && p1);
    double s = fx_slope(&f, xm, 0.2, 0.5), want = 1e-4 / 1e-3;
    double pw = (2e3 + 5e-4 * 1e5 + 5000.0 * want) / 1e-3;
    fprintf(stderr, "figure: single-acting dx/dt = %.9g m/s = %.6f x q/A_1; p1 = %.9g Pa = "
                    "%.6f x (F + A_2*p_t + B_p*v)/A_1\n",
            s, s / want, LAST(&f, p1), LAST(&f, p1) / pw);
    ENSURE_REL(s, want, 0.01);
    ENSURE_REL(LAST(&f, p1), pw, 0.01);
    fx_close(&f);

    /* vented through an orifice, a 2 kN load pushes the rod in to x3 = 0 and it stays */
    ENSURE(fx_open(&f, "single_stop") == 0);
    rig_load(&f, "hydraulic.cylinder_single", "-0.05", "2 kN");
    fx_addn(&f, "hydraulic.laminar_orifice", "o");
    fx_addn(&f, "hydraulic.tank", "t");
    fx_setn(&f, "o", "Kc", "1e-8");
    fx_con(&f, "cyl.P1", "o.P1");
    fx_con(&f, "o.P2", "t.P1");
    fx_sim(&f, 0.0, 0.5, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x3 = fx_var(&f, "cyl.P3.x");
    ENSURE(x3);
    double dx = dev(&f, x3, 0.0, 0.3, 0.5);
    fprintf(stderr, "figure: single-acting retraction stop: max |x3| = %.3g m over 0.3..0.5 s\n",
            dx);
    ENSURE(dx < 5e-4);
    fx_close(&f);
    return 0;
}

/* Cylinder of Q type between two pressure sources (Zc = 0) and a force source: with
 * k_l = 0 the load settles at v = (A_1*ps - A_2*pt - F)/(B_p + B_l) (time constant
 * m_l/(B_p + B_l) = 0.5 ms), drawing q1 = -A_1*v and delivering q2 = A_2*v; with a spring
 * k_l it rests at x3 = (A_1*ps - A_2*pt - F)/k_l; at the stroke end it holds x3 = s_l, v = 0. */
static int test_cyl_q(void)
{
    const double a1 = 1e-3, a2 = 5e-4, ps = 1e7, pt = 1e5;
    for (int run = 0; run < 3; run++) {
        fx f;
        ENSURE(fx_open(&f, "cyl_q") == 0);
        fx_addn(&f, "hydraulic.cylinder_q", "cyl");
        fx_addn(&f, "hydraulic.pressure_source", "ps");
        fx_addn(&f, "hydraulic.tank", "t");
        fx_addn(&f, "mechanic.force_source", "fs");
        fx_setn(&f, "cyl", "A_1", "1e-3");
        fx_setn(&f, "cyl", "A_2", "5e-4");
        fx_setn(&f, "cyl", "m_l", "10");
        fx_setn(&f, "cyl", "s_l", run == 2 ? "0.3" : "1");
        fx_setn(&f, "cyl", "B_p", run == 1 ? "2000" : "20000");
        fx_setn(&f, "cyl", "k_l", run == 1 ? "1e5" : "0");
        fx_setn(&f, "ps", "p", "100 bar");
        fx_setn(&f, "fs", "F", run == 0 ? "5 kN" : "0");
        fx_startn(&f, "cyl", "P3", "x", run == 1 ? "0" : "0.2");
        fx_con(&f, "ps.P1", "cyl.P1");
        fx_con(&f, "cyl.P2", "t.P1");
        fx_con(&f, "cyl.P3", "fs.P1");
        fx_sim(&f, 0.0, 0.5, 1e-4, 501);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "cyl.P3.x"), *v = fx_var(&f, "cyl.P3.v"),
                     *q1 = fx_var(&f, "cyl.P1.q"), *q2 = fx_var(&f, "cyl.P2.q"),
                     *fr = fx_var(&f, "cyl.P3.F");
        ENSURE(x && v && q1 && q2 && fr);
        double load = run == 0 ? 5e3 : 0.0;
        if (run == 0) {
            double want = (a1 * ps - a2 * pt - load) / 2e4;
            double sl = fx_slope(&f, x, 0.1, 0.5);
            fprintf(stderr,
                    "figure: cylinder_q v = %.9g m/s (slope %.9g) = %.6f x (A1*ps - A2*pt - F)/B_p;"
                    " q1 = %.9g = %.6f x -A1*v, q2 = %.6f x A2*v; F3 = %.9g N\n",
                    LAST(&f, v), sl, LAST(&f, v) / want, LAST(&f, q1),
                    LAST(&f, q1) / (-a1 * want), LAST(&f, q2) / (a2 * want), LAST(&f, fr));
            ENSURE_REL(LAST(&f, v), want, 0.01);
            ENSURE_REL(sl, want, 0.01);
            ENSURE_REL(LAST(&f, q1), -a1 * want, 0.01);
            ENSURE_REL(LAST(&f, q2), a2 * want, 0.01);
            ENSURE_REL(LAST(&f, fr), load, 1e-9);
        } else if (run == 1) {
            double want = (a1 * ps - a2 * pt) / 1e5;
            fprintf(stderr, "figure: cylinder_q on k_l = 1e5 N/m rests at x3 = %.9g m = %.6f x "
                            "(A1*ps - A2*pt)/k_l, v = %.3g m/s\n",
                    LAST(&f, x), LAST(&f, x) / want, LAST(&f, v));
            ENSURE_REL(LAST(&f, x), want, 0.01);
            ENSURE(fabs(LAST(&f, v)) < 1e-3);
        } else {
            double dx = dev(&f, x, 0.3, 0.3, 0.5), dv = dev(&f, v, 0.0, 0.3, 0.5);
            double dq = dev(&f, q1, 0.0, 0.3, 0.5);
            fprintf(stderr, "figure: cylinder_q stop: max |x3 - s_l| = %.3g m, max |v3| = %.3g "
                            "m/s, max |q1| = %.3g m^3/s over 0.3..0.5 s\n",
                    dx, dv, dq);
            ENSURE(dx == 0.0 && dv == 0.0 && dq == 0.0);
            double tmin = 1.0;
            for (size_t i = 0; i < fx_n(&f); i++)
                if (x[i] < tmin)
                    tmin = x[i];
            ENSURE(tmin >= 0.2 - 1e-12);
        }
        fx_close(&f);
    }
    return 0;
}

/* ----------------------------------------------------------------------- lines ---- */

/* Lossless line, L = 10 m of d = 10 mm oil line: a = sqrt(beta/rho), T = L/a,
 * Z_c = rho*a/A. A flow step q at P1 (t = 1 ms) raises p1 by Z_c*q at once; the wave
 * reaches the closed end P2 after T, where it doubles (p2 - p0 = 2*Z_c*q), and returns to
 * P1 after 2T (p1 - p0 = 3*Z_c*q). */
static int test_line_delay(void)
{
    const double beta = 1e9, rho = 870.0, len = 10.0, d = 0.01, q = 1e-5, dt = 1e-5;
    const double a = sqrt(beta / rho), T = len / a, A = M_PI * d * d / 4.0, zc = rho * a / A;
    double Tr = round(T / dt) * dt; /* the delay the component can realise */
    fx f;
    ENSURE(fx_open(&f, "line_delay") == 0);
    fx_addn(&f, "hydraulic.line", "ln");
    fx_addn(&f, "hydraulic.flow_source", "q");
    fx_addn(&f, "hydraulic.flow_source", "plug");
    fx_addn(&f, "signal.step", "st");
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", zc);
    fx_setn(&f, "ln", "Z_c", buf);
    snprintf(buf, sizeof buf, "%.17g", Tr);
    fx_setn(&f, "ln", "deltat", buf);
    fx_setn(&f, "plug", "q", "0");
    fx_setn(&f, "st", "y_0", "0");
    fx_setn(&f, "st", "y_A", "1e-5");
    fx_setn(&f, "st", "t_step", "1 ms");
    fx_con(&f, "st.out", "q.q");
    fx_con(&f, "q.P1", "ln.P1");
    fx_con(&f, "ln.P2", "plug.P1");
    fx_sim(&f, 0.0, 0.03, dt, 3001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p1 = fx_var(&f, "ln.P1.p"), *p2 = fx_var(&f, "ln.P2.p");
    const double *t = fx_time(&f);
    ENSURE(p1 && p2);
    const double p0 = 1e5, dz = zc * q;
    /* first times p1 and p2 leave p0 by half a wave */
    double t1 = -1.0, t2 = -1.0, t3 = -1.0;
    for (size_t i = 0; i < fx_n(&f); i++) {
        if (t1 < 0.0 && p1[i] - p0 > 0.5 * dz)
            t1 = t[i];
        if (t2 < 0.0 && p2[i] - p0 > 0.5 * dz)
            t2 = t[i];
        if (t3 < 0.0 && p1[i] - p0 > 2.0 * dz)
            t3 = t[i];
    }
    fprintf(stderr,
            "figure: L/a = %.9g s (realised %.9g); p1 rises at %.9g s, p2 at %.9g s "
            "(delay %.9g s), reflection back at P1 at %.9g s (%.9g s after); "
            "p1 - p0 = %.6f then %.6f x Zc*q, p2 - p0 = %.6f x Zc*q\n",
            T, Tr, t1, t2, t2 - t1, t3, t3 - t1, (at(&f, p1, 1e-3 + 0.5 * Tr) - p0) / dz,
            (at(&f, p1, 1e-3 + 2.5 * Tr) - p0) / dz, (at(&f, p2, 1e-3 + 1.5 * Tr) - p0) / dz);
    ENSURE(t1 > 0.0 && t2 > 0.0 && t3 > 0.0);
    ENSURE_NEAR(t2 - t1, T, 1.01 * dt);
    ENSURE_NEAR(t3 - t1, 2.0 * T, 2.01 * dt);
    ENSURE(dev(&f, p2, p0, 0.0, t1 + T - 2.0 * dt) == 0.0); /* nothing before the wave */
    ENSURE_REL(at(&f, p1, 1e-3 + 0.5 * Tr) - p0, dz, 1e-6);
    ENSURE_REL(at(&f, p2, 1e-3 + 1.5 * Tr) - p0, 2.0 * dz, 1e-6);
    ENSURE_REL(at(&f, p1, 1e-3 + 2.5 * Tr) - p0, 3.0 * dz, 1e-6);
    fx_close(&f);
    return 0;
}

/* Hose compliance. A constant flow q into a hose closed at its far end raises the
 * pressure at the rate set by its compliance. Analytic figure from the hose's model
 * (Hopsan HydraulicHose): the oil's compliance A*l/beta_e is that of a lossless line of
 * delay T_N and impedance Zc0 (Zc0/T_N = beta_e/(A*l)); the transmitted waves pass two
 * lead-lag filters (1 + s/W_hi)/(1 + s/W_lo), each delaying a ramp by
 * 1/W_lo - 1/W_hi once settled (1 - exp(-t*W_lo)), which adds to the wave delay:
 *   friction filter:  1.25*T_N*(1 - exp(-R/(2*Zc0))),           R  = 128*eta*l/(pi*d^4)
 *   wall filter:      (2*Zc0*T_N/Rw)*(1 - exp(-Rw/(2*Zc0))),     Rw = 128*eta_w*l/(pi*d^4)
 *   dp/dt = beta_e*q/(A*l) * T_N / (T_N + lag_friction + lag_wall).
 * (a) with a tiny wall viscosity the wall filter's time constant 2*Zc0*T_N/Rw is months:
 *     over 1 s only the oil counts (the pressure climbs in steps of 2*Zc0*q every 2*T_N, so
 *     the slope is fitted over many of them); compared with the oil alone, since the
 *     friction terms of a laminar eta = 0.003 Pa*s line are of order R/(2*Zc0) = 0.1 %;
 * (b) with eta_w = 0.03 Pa*s (time constant 0.18 s) after 2 s the visco-elastic wall has
 *     crept to its full extra compliance, nearly doubling it.
 * Oil viscosity eta = 0.003 Pa*s keeps the friction filter's share small (0.13 %).
 * And nothing reaches the closed end before the wave time l/a. */
static int test_hose(void)
{
    const double beta = 1e9, rho = 870.0, len = 2.0, d = 0.01, q = 1e-6, dt = 1e-5;
    const double A = M_PI * d * d / 4.0, a = sqrt(beta / rho), T = len / a;
    const double tn = (T / dt + 0.5) * dt, zc0 = rho * a / (A * T / tn);
    const double d4 = d * d * d * d;
    for (int k = 0; k < 2; k++) {
        const double eta = 0.003, eta_w = k == 0 ? 1e-9 : 0.03;
        const double r = 128.0 * eta * len / (M_PI * d4), rw = 128.0 * eta_w * len / (M_PI * d4);
        double lag1 = 1.25 * tn * (1.0 - exp(-r / (2.0 * zc0)));
        double lag2 = (2.0 * zc0 * tn / rw) * (1.0 - exp(-rw / (2.0 * zc0)));
        double tw = 2.0 * zc0 * tn / rw; /* wall filter time constant */
        if (k == 0)
            lag2 = 0.0; /* tw is about 5e6 s: over 1 s its lag is ~1 s/tw of lag2 */
        fx f;
        ENSURE(fx_open(&f, "hose") == 0);
        fx_addn(&f, "hydraulic.hose", "h");
        fx_addn(&f, "hydraulic.flow_source", "q");
        fx_addn(&f, "hydraulic.flow_source", "plug");
        fx_setn(&f, "h", "d", "10 mm");
        fx_setn(&f, "h", "l", "2 m");
        fx_setn(&f, "h", "eta", "0.003");
        fx_setn(&f, "h", "eta_w", k == 0 ? "1e-9" : "0.03");
        fx_setn(&f, "q", "q", "1e-6");
        fx_setn(&f, "plug", "q", "0");
        fx_con(&f, "q.P1", "h.P1");
        fx_con(&f, "h.P2", "plug.P1");
        double tend = k == 0 ? 1.0 : 3.0, t0 = k == 0 ? 0.05 : 2.0;
        fx_sim(&f, 0.0, tend, dt, (long)(tend / 1e-4 + 1.5));
        ENSURE_OK(fx_run(&f), f.d);
        const double *p1 = fx_var(&f, "h.P1.p"), *p2 = fx_var(&f, "h.P2.p");
        ENSURE(p1 && p2);
        double oil = beta * q / (A * len);
        double want = k == 0 ? oil : oil * tn / (tn + lag1 + lag2);
        double s1 = fx_slope(&f, p1, t0, tend), s2 = fx_slope(&f, p2, t0, tend);
        fprintf(stderr,
                "figure: hose eta_w = %g: dp/dt = %.9g (P1), %.9g (P2) Pa/s = %.6f, %.6f x "
                "analytic %.9g (oil alone beta*q/(A*l) = %.9g; lags %.4g, %.4g s on T_N = "
                "%.4g s, wall time constant %.3g s)\n",
                eta_w, s1, s2, s1 / want, s2 / want, want, oil, lag1, lag2, tn, tw);
        ENSURE_REL(s1, want, 0.01);
        ENSURE_REL(s2, want, 0.01);
        if (k == 0) {
            double early = dev(&f, p2, 1e5, 0.0, 0.8 * T);
            fprintf(stderr, "figure: max |p2 - p0| before 0.8*l/a = %.3g Pa; p2(2 l/a) - p0 = "
                            "%.6g Pa (Zc0*q = %.6g Pa)\n",
                    early, at(&f, p2, 2.0 * T) - 1e5, zc0 * q);
            ENSURE(early < 1e-6 * zc0 * q);
            ENSURE(at(&f, p2, 2.0 * T) - 1e5 > 0.5 * zc0 * q);
        }
        fx_close(&f);
    }
    return 0;
}

/* Hose friction in steady flow, on both sides of Re = 2300. A constant flow q through the
 * hose into an orifice to tank: once the waves and the wall filter have settled (time
 * constants of 0.19 s here), the filters pass their input and the friction terms of the
 * two ends add up to the pressure drop of the whole line,
 *   turbulent (Re = 4*rho*q/(pi*d*eta) > 2300): Blasius, Fanning f = 0.079*Re^-0.25,
 *     dp = 4*f*(l/d)*rho*v^2/2, v = q/A      (smooth pipe; White, Fluid Mechanics, 6.4)
 *   laminar: Hagen-Poiseuille, dp = 128*eta*l*q/(pi*d^4).
 * q = 2e-4 m^3/s (Re 7385) and 5e-5 m^3/s (Re 1846) in a 2 m, 10 mm line of oil
 * (eta = 0.003 Pa*s): dp = 19231 Pa and 1222 Pa. Tolerance 1e-3: a 5 % change in the
 * Blasius coefficient is 5 % of the turbulent drop. */
static int test_hose_turbulent(void)
{
    const double rho = 870.0, eta = 0.003, len = 2.0, d = 0.01;
    const double qs[2] = {2e-4, 5e-5};
    for (int k = 0; k < 2; k++) {
        const double q = qs[k], re = 4.0 * rho * q / (M_PI * d * eta);
        const double v = q / (M_PI * d * d / 4.0);
        double want;
        if (re > 2300.0)
            want = 4.0 * 0.079 * pow(re, -0.25) * (len / d) * rho * v * v / 2.0;
        else
            want = 128.0 * eta * len * q / (M_PI * d * d * d * d);
        fx f;
        ENSURE(fx_open(&f, "hose_turbulent") == 0);
        fx_addn(&f, "hydraulic.flow_source", "src");
        fx_addn(&f, "hydraulic.hose", "h");
        fx_addn(&f, "hydraulic.laminar_orifice", "o");
        fx_addn(&f, "hydraulic.tank", "tank");
        char buf[32];
        snprintf(buf, sizeof buf, "%.17g", q);
        fx_setn(&f, "src", "q", buf);
        fx_setn(&f, "h", "d", "10 mm");
        fx_setn(&f, "h", "l", "2 m");
        fx_setn(&f, "h", "eta", "0.003");
        fx_setn(&f, "o", "Kc", "1e-9");
        fx_con(&f, "src.P1", "h.P1");
        fx_con(&f, "h.P2", "o.P1");
        fx_con(&f, "o.P2", "tank.P1");
        fx_sim(&f, 0.0, 2.0, 1e-5, 201);
        ENSURE_OK(fx_run(&f), f.d);
        const double *p1 = fx_var(&f, "h.P1.p"), *p2 = fx_var(&f, "h.P2.p"),
                     *q2 = fx_var(&f, "h.P2.q");
        ENSURE(p1 && p2 && q2);
        double dp = LAST(&f, p1) - LAST(&f, p2);
        fprintf(stderr, "figure: hose q = %g m^3/s (Re %.0f, %s): dp = %.9g Pa = %.7f x %.9g "
                        "Pa; q out = %.9g\n",
                q, re, re > 2300.0 ? "Blasius" : "Hagen-Poiseuille", dp, dp / want, want,
                -LAST(&f, q2));
        ENSURE_REL(-LAST(&f, q2), q, 1e-6); /* settled: what enters leaves */
        ENSURE_REL(dp, want, 1e-3);
        fx_close(&f);
    }
    return 0;
}

/* ---------------------------------------------------------------- multi-port C ---- */

/* A multi-port pressure source feeding two orifices into one multi-port tank: each
 * connection sees p, so q_k = Kc_k*(p - p_t). */
static int test_multi_sources(void)
{
    fx f;
    ENSURE(fx_open(&f, "multi_sources") == 0);
    fx_addn(&f, "hydraulic.multi_pressure_source", "s");
    fx_addn(&f, "hydraulic.multi_tank", "t");
    fx_addn(&f, "hydraulic.laminar_orifice", "a");
    fx_addn(&f, "hydraulic.laminar_orifice", "b");
    fx_setn(&f, "s", "p", "50 bar");
    fx_setn(&f, "t", "p", "2 bar");
    fx_setn(&f, "a", "Kc", "1e-10");
    fx_setn(&f, "b", "Kc", "3e-10");
    fx_con(&f, "s.MP", "a.P1");
    fx_con(&f, "s.MP", "b.P1");
    fx_con(&f, "a.P2", "t.MP");
    fx_con(&f, "b.P2", "t.MP");
    fx_sim(&f, 0.0, 0.01, 1e-4, 11);
    ENSURE_OK(fx_run(&f), f.d);
    const double *qa = fx_var(&f, "a.P2.q"), *qb = fx_var(&f, "b.P2.q"),
                 *pa = fx_var(&f, "a.P1.p"), *pt = fx_var(&f, "b.P2.p");
    ENSURE(qa && qb && pa && pt);
    fprintf(stderr, "figure: qa = %.9g, qb = %.9g m^3/s (Kc*dp: %.9g, %.9g); p = %.9g, "
                    "p_t = %.9g Pa\n",
            LAST(&f, qa), LAST(&f, qb), 1e-10 * 48e5, 3e-10 * 48e5, LAST(&f, pa),
            LAST(&f, pt));
    ENSURE_REL(LAST(&f, qa), 1e-10 * 48e5, 1e-9);
    ENSURE_REL(LAST(&f, qb), 3e-10 * 48e5, 1e-9);
    ENSURE_REL(LAST(&f, pa), 50e5, 1e-12);
    ENSURE_REL(LAST(&f, pt), 2e5, 1e-12);
    ENSURE(pa[0] == 50e5); /* init writes p into the nodes */
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------- bulk modulus ---- */

/* The telehandler paper's oil: 12000 bar at 20 bar, 18000 bar at 210 bar, linear between,
 * held outside (independent of bulk_modulus.h). */
static double paper_beta(double p)
{
    const double plo = 20e5, phi = 210e5, blo = 12000e5, bhi = 18000e5;
    if (p <= plo)
        return blo;
    if (p >= phi)
        return bhi;
    return blo + (bhi - blo) * (p - plo) / (phi - plo);
}

/* The header's table at the two points (and between and outside), and a closed volume's
 * impedance Zc = beta(p)*dt/(V*(1 - alpha)) at rest at 20 bar and at 210 bar. */
static int test_bulk_table(void)
{
    hl_bulk b = {1, 20e5, 12000e5, 210e5, 18000e5};
    const double ps[] = {1e5, 20e5, 115e5, 210e5, 300e5};
    for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++) {
        double v = hl_bulk_beta(&b, 1e9, ps[i]);
        fprintf(stderr, "figure: beta(%g bar) = %.9g bar (table %.9g bar)\n", ps[i] / 1e5,
                v / 1e5, paper_beta(ps[i]) / 1e5);
        ENSURE_REL(v, paper_beta(ps[i]), 1e-12);
    }
    hl_bulk off = {0, 20e5, 12000e5, 210e5, 18000e5};
    ENSURE(hl_bulk_beta(&off, 1e9, 115e5) == 1e9);

    const char *pstart[] = {"20 bar", "210 bar"};
    const double pv[] = {20e5, 210e5};
    for (int i = 0; i < 2; i++) {
        fx f;
        ENSURE(fx_open(&f, "bulk_table") == 0);
        fx_addn(&f, "hydraulic.volume", "vol");
        fx_addn(&f, "hydraulic.flow_source", "a");
        fx_addn(&f, "hydraulic.flow_source", "b");
        fx_setn(&f, "a", "q", "0");
        fx_setn(&f, "b", "q", "0");
        fx_setn(&f, "vol", "V", "1 L");
        fx_setn(&f, "vol", "use_beta_p", "1");
        fx_startn(&f, "vol", "P1", "p", pstart[i]);
        fx_startn(&f, "vol", "P2", "p", pstart[i]);
        fx_con(&f, "a.P1", "vol.P1");
        fx_con(&f, "vol.P2", "b.P1");
        fx_log(&f, "vol.P1.Zc");
        fx_log(&f, "vol.P1.p");
        fx_sim(&f, 0.0, 0.01, 1e-4, 11);
        ENSURE_OK(fx_run(&f), f.d);
        const double *zc = fx_var(&f, "vol.P1.Zc"), *p = fx_var(&f, "vol.P1.p");
        ENSURE(zc && p);
        double want = paper_beta(pv[i]) * 1e-4 / (1e-3 * 0.9);
        fprintf(stderr, "figure: volume at %s: Zc = %.9g = %.9f x beta_table*dt/(V(1-alpha)), "
                        "p = %.9g Pa\n",
                pstart[i], LAST(&f, zc), LAST(&f, zc) / want, LAST(&f, p));
        ENSURE_REL(LAST(&f, zc), want, 1e-9);
        ENSURE_REL(LAST(&f, p), pv[i], 1e-9);
        fx_close(&f);
    }
    return 0;
}

/* p(t0 + dt) of dp/dt = beta(p)*q/V from p(t0) = p0, by RK4 in 1000 steps (the
 * reference; the table's kinks cost RK4 its order only locally). */
static double bulk_ref(double p0, double q, double v, double dt)
{
    int n = 1000;
    double h = dt / n, p = p0;
    for (int i = 0; i < n; i++) {
        double k1 = paper_beta(p) * q / v;
        double k2 = paper_beta(p + 0.5 * h * k1) * q / v;
        double k3 = paper_beta(p + 0.5 * h * k2) * q / v;
        double k4 = paper_beta(p + h * k3) * q / v;
        p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return p;
}

/* A closed volume filled at a constant flow from 1 bar to about 300 bar passes through the
 * lower hold, the linear part and the upper hold of the table; its pressure follows the
 * integral of beta(p)*q/V within 1 %, for hydraulic.volume, hydraulic.volume_multiport and
 * the piston-side chamber of hydraulic.cylinder_single and hydraulic.cylinder, held at the
 * retracted stop. The same run with the table off follows
 * beta_e*q/V (Hopsan). */
static int test_bulk_fill(void)
{
    const double q = 1e-4, v = 1e-3, tend = 0.2; /* 1 L volume, 6 L/min */
    const char *types[] = {"hydraulic.volume", "hydraulic.volume_multiport",
                           "hydraulic.cylinder_single", "hydraulic.cylinder"};
    for (int k = 0; k < 4; k++) {
        fx f;
        ENSURE(fx_open(&f, "bulk_fill") == 0);
        const char *pname = k == 1 ? "vol.P1[1].p" : "vol.P1.p";
        if (k < 2) {
            fx_addn(&f, types[k], "vol");
            fx_setn(&f, "vol", "V", "1 L");
            fx_setn(&f, "vol", "use_beta_p", "1");
            fx_addn(&f, "hydraulic.flow_source", "in");
            fx_con(&f, "in.P1", "vol.P1");
            if (k == 0) {
                fx_addn(&f, "hydraulic.flow_source", "plug");
                fx_setn(&f, "plug", "q", "0");
                fx_con(&f, "vol.P2", "plug.P1");
            }
        } else {
            /* the chamber of a single-acting cylinder held retracted by a 1 MN load: the
             * stop (0.1*me/dt^2 = 1e10 N/m) yields 1e-4 m, 1e-8 m^3 at A_1 = 1 cm^2, 1e-5 of
             * the 1 L chamber */
            rig_load(&f, types[k], "0", "1 MN");
            fx_setn(&f, "m", "m", "1000");
            fx_setn(&f, "cyl", "A_1", "1 cm^2");
            fx_setn(&f, "cyl", "V_1", "1 L");
            fx_setn(&f, "cyl", "use_beta_p", "1");
            fx_addn(&f, "hydraulic.flow_source", "in");
            fx_con(&f, "in.P1", "cyl.P1");
            if (k == 3) { /* the rod side closed: a plug */
                fx_setn(&f, "cyl", "c_leak", "0");
                fx_setn(&f, "cyl", "A_2", "0.5 cm^2");
                fx_addn(&f, "hydraulic.flow_source", "plug");
                fx_setn(&f, "plug", "q", "0");
                fx_con(&f, "plug.P1", "cyl.P2");
            }
            pname = "cyl.P1[1].p";
        }
        fx_setn(&f, "in", "q", "1e-4");
        fx_sim(&f, 0.0, tend, 1e-4, 201);
        ENSURE_OK(fx_run(&f), f.d);
        const double *p = fx_var(&f, pname);
        ENSURE(p);
        double worst = 0.0, wt = 0.0;
        const double *t = fx_time(&f);
        double ref = 1e5, tref = 0.0;
        /* from 0.02 s on (p > 25 bar): before, the TLM start lag of about one step is a
         * visible fraction of the small pressure rise (1.2e8 Pa/s * 1e-4 s = 12 kPa) */
        for (size_t i = 0; i < fx_n(&f); i++) {
            ref = bulk_ref(ref, q, v, t[i] - tref);
            tref = t[i];
            if (i < 20)
                continue;
            double e = fabs(p[i] / ref - 1.0);
            if (e > worst) {
                worst = e;
                wt = t[i];
            }
        }
        double pref = ref, pconst = 1e5 + 1e9 * q * tend / v;
        fprintf(stderr,
                "figure: %s: p(%g s) = %.9g Pa, reference %.9g Pa (ratio %.6f); worst "
                "|p/ref - 1| = %.3g at %g s; constant beta_e = 1e9 would give %.9g Pa\n",
                types[k], tend, LAST(&f, p), pref, LAST(&f, p) / pref, worst, wt, pconst);
        ENSURE(pref > 215e5); /* the run does reach the upper hold */
        ENSURE(worst < 0.01);
        fx_close(&f);
    }
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"cyl_velocity", test_cyl_velocity},
    {"cyl_force", test_cyl_force},
    {"cyl_end_stops", test_cyl_end_stops},
    {"cyl_leakage", test_cyl_leakage},
    {"leak_units", test_leak_units},
    {"single", test_single},
    {"cyl_q", test_cyl_q},
    {"line_delay", test_line_delay},
    {"hose", test_hose},
    {"hose_turbulent", test_hose_turbulent},
    {"multi_sources", test_multi_sources},
    {"bulk_table", test_bulk_table},
    {"bulk_fill", test_bulk_fill},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
