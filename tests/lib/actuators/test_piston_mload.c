/* hoplite — tests of hydraulic.piston_mload (components/hydraulic/actuators/piston_mload.c).
 *
 * The piston sits between two pressure sources (C components with Zc = 0, so p1 and p2 are
 * the set pressures) and a force source at Pmp (F > 0 opposes motion towards xmax). Every
 * figure is computed here from the physics: steady velocity of a viscously damped mass
 * under a constant net force, the flows q = A*v plus the leakage Cip*dp, the creep and
 * constant-acceleration sliding of a dry-friction load, and the stroke limits. Figures are
 * printed to stderr ("figure: ...").
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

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

/* The piston between pressure sources p1 (P1) and p2 (P2), started at x0 against the force
 * f0 that balances them, which steps to F at T_STEP (a signal.step drives the force source).
 * Starting balanced keeps the start clear of Hopsan's initialisation, which counts a net
 * force present at t = 0 as having acted before it (piston_mload.c, pml_init). */
#define T_STEP 0.01
static void build(fx *f, double p1, double p2, double f0, double force, const char *x0)
{
    char b[64];
    fx_addn(f, "hydraulic.piston_mload", "pm");
    fx_addn(f, "hydraulic.pressure_source", "s1");
    fx_addn(f, "hydraulic.pressure_source", "s2");
    fx_addn(f, "mechanic.force_source", "fs");
    fx_addn(f, "signal.step", "st");
    snprintf(b, sizeof b, "%.17g", p1);
    fx_setn(f, "s1", "p", b);
    snprintf(b, sizeof b, "%.17g", p2);
    fx_setn(f, "s2", "p", b);
    snprintf(b, sizeof b, "%.17g", f0);
    fx_setn(f, "st", "y_0", b);
    snprintf(b, sizeof b, "%.17g", force - f0);
    fx_setn(f, "st", "y_A", b);
    snprintf(b, sizeof b, "%.17g", T_STEP);
    fx_setn(f, "st", "t_step", b);
    fx_startn(f, "pm", "Pmp", "x", x0);
    fx_con(f, "s1.P1", "pm.P1");
    fx_con(f, "pm.P2", "s2.P1");
    fx_con(f, "pm.Pmp", "fs.P1");
    fx_con(f, "st.out", "fs.F");
}

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    int bad = fx_check_type(f.r, "hydraulic.piston_mload", HL_KIND_Q, "P1,P2,Pmp",
                            "A1,A2,SL,Cip,bp,mL,bL,fc,bfc,xmin,xmax,dry_friction");
    fx_close(&f);
    ENSURE(bad == 0);
    return 0;
}

/* Steady state: (bp + bL)*v = A1*p1 - A2*p2 - F; q1 = -(A1*v + Cip*(p1 - p2)),
 * q2 = A2*v + Cip*(p1 - p2); Pmp carries F. fc = 1000 N is set but, as in Hopsan, has no
 * effect while dry_friction = 0 (the velocity is the frictionless one). */
static int test_velocity(void)
{
    const double a1 = 1e-3, a2 = 5e-4, p1 = 1e7, p2 = 1e5, force = 5e3, b = 2e4, cip = 1e-12;
    fx f;
    ENSURE(fx_open(&f, "velocity") == 0);
    build(&f, p1, p2, a1 * p1 - a2 * p2, force, "0.1");
    fx_setn(&f, "pm", "A1", "1e-3");
    fx_setn(&f, "pm", "A2", "5e-4");
    fx_setn(&f, "pm", "mL", "10");
    fx_setn(&f, "pm", "bp", "15000");
    fx_setn(&f, "pm", "bL", "5000");
    fx_setn(&f, "pm", "Cip", "1e-12");
    fx_setn(&f, "pm", "fc", "1000");
    fx_setn(&f, "pm", "xmax", "1");
    fx_sim(&f, 0.0, 0.5, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "pm.Pmp.x"), *v = fx_var(&f, "pm.Pmp.v"),
                 *q1 = fx_var(&f, "pm.P1.q"), *q2 = fx_var(&f, "pm.P2.q"),
                 *fm = fx_var(&f, "pm.Pmp.F");
    ENSURE(x && v && q1 && q2 && fm);
    double want = (a1 * p1 - a2 * p2 - force) / b; /* 0.24750 m/s */
    double leak = cip * (p1 - p2);
    double sl = fx_slope(&f, x, 0.1, 0.5);
    fprintf(stderr,
            "figure: piston_mload v = %.9g m/s = %.6f x (A1*p1 - A2*p2 - F)/(bp + bL), "
            "slope of x %.6f x; q1 = %.6f x -(A1*v + Cip*dp), q2 = %.6f x (A2*v + Cip*dp), "
            "F = %.9g N\n",
            LAST(&f, v), LAST(&f, v) / want, sl / want, LAST(&f, q1) / -(a1 * want + leak),
            LAST(&f, q2) / (a2 * want + leak), LAST(&f, fm));
    ENSURE_REL(LAST(&f, v), want, 1e-6);
    ENSURE_REL(sl, want, 1e-3);
    ENSURE_REL(LAST(&f, q1), -(a1 * want + leak), 1e-6);
    ENSURE_REL(LAST(&f, q2), a2 * want + leak, 1e-6);
    ENSURE_REL(LAST(&f, fm), force, 1e-9);
    fx_close(&f);
    return 0;
}

/* dry_friction = 1, no viscous friction, mL = 10 kg, dt = 1e-4 s, fc = 1000 N.
 * bfc = 1. Below breakaway (net force 500 N) the friction is the numerical slope
 * Bf = bfc*mL/dt = 1e5 N*s/m: the load creeps at v = 500/Bf = 5e-3 m/s, 0.5 mm in 0.1 s,
 * instead of accelerating at 50 m/s^2 (0.25 m). Above it (net force 3000 N) it slides
 * against fc from rest:
 * a = (3000 - fc)/mL = 200 m/s^2, x - x0 = a*t^2/2. */
static int test_friction(void)
{
    const double ml = 10.0, dt = 1e-4, fc = 1e3;
    for (int run = 0; run < 2; run++) {
        fx f;
        ENSURE(fx_open(&f, "friction") == 0);
        /* net force A1*p1 - A2*p2 - F with A1 = A2 = 1e-3 m^2, p2 = 0 */
        double p1 = run == 0 ? 15e5 : 40e5;
        build(&f, p1, 0.0, 1e-3 * p1, 1e3, "0.2");
        fx_setn(&f, "pm", "A1", "1e-3");
        fx_setn(&f, "pm", "A2", "1e-3");
        fx_setn(&f, "pm", "mL", "10");
        fx_setn(&f, "pm", "fc", "1000");
        fx_setn(&f, "pm", "xmax", "10");
        fx_setn(&f, "pm", "dry_friction", "1");
        fx_sim(&f, 0.0, 0.1, dt, 101);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "pm.Pmp.x"), *v = fx_var(&f, "pm.Pmp.v");
        ENSURE(x && v);
        if (run == 0) {
            double creep = 500.0 / (ml / dt);
            double moved = LAST(&f, x) - 0.2;
            fprintf(stderr,
                    "figure: piston_mload below breakaway (500 N < fc): v = %.6g m/s = %.6f x "
                    "F/(bfc*mL/dt); moved %.6g m in 0.09 s = %.6f x v*t (free mass: %.3g m)\n",
                    LAST(&f, v), LAST(&f, v) / creep, moved, moved / (creep * (0.1 - T_STEP)),
                    0.5 * 50.0 * 0.01);
            ENSURE_REL(LAST(&f, v), creep, 1e-3);
            ENSURE_REL(moved, creep * (0.1 - T_STEP), 0.01);
        } else {
            double a = (3000.0 - fc) / ml, t = 0.1 - T_STEP;
            double moved = LAST(&f, x) - 0.2, vs = fx_slope(&f, v, 0.02, 0.1);
            fprintf(stderr,
                    "figure: piston_mload above breakaway (3000 N > fc): dv/dt = %.9g = %.6f x "
                    "(F - fc)/mL, x - x0 = %.9g m = %.6f x a*t^2/2, v(0.05) = %.6f x a*t\n",
                    vs, vs / a, moved, moved / (0.5 * a * t * t), at(&f, v, 0.05) / (a * (0.05 - T_STEP)));
            ENSURE_REL(vs, a, 1e-4);
            /* the step reaches the force source one time step (1e-4 s) after t_step and the
             * friction takes a step to saturate: 0.5 % of the 0.04..0.09 s run */
            ENSURE_REL(moved, 0.5 * a * t * t, 5e-3);
            ENSURE_REL(at(&f, v, 0.05), a * (0.05 - T_STEP), 5e-3);
        }
        fx_close(&f);
    }
    return 0;
}

/* Stroke limits: driven out from x0 = 0.2 m against xmax = 0.3 m (run 0) and in against
 * xmin = 0.1 m (run 1), the load stops exactly at the limit; its velocity there is Hopsan's
 * 1e-9 of the free one (|v| < 1e-8 m/s), so the chamber flows vanish. */
static int test_end_stops(void)
{
    for (int run = 0; run < 2; run++) {
        fx f;
        ENSURE(fx_open(&f, "end_stops") == 0);
        build(&f, run == 0 ? 50e5 : 0.0, run == 0 ? 0.0 : 50e5, 0.0, 0.0, "0.2");
        fx_setn(&f, "pm", "mL", "10");
        fx_setn(&f, "pm", "bp", "1000");
        fx_setn(&f, "pm", "xmin", "0.1");
        fx_setn(&f, "pm", "xmax", "0.3");
        fx_sim(&f, 0.0, 0.5, 1e-4, 501);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "pm.Pmp.x"), *v = fx_var(&f, "pm.Pmp.v"),
                     *q1 = fx_var(&f, "pm.P1.q");
        ENSURE(x && v && q1);
        const double lim = run == 0 ? 0.3 : 0.1;
        const double *tt = fx_time(&f);
        double dx = 0.0, dv = 0.0, dq = 0.0, lo = 1.0, hi = -1.0;
        for (size_t i = 0; i < fx_n(&f); i++) {
            lo = fmin(lo, x[i]);
            hi = fmax(hi, x[i]);
            if (tt[i] < 0.3)
                continue;
            dx = fmax(dx, fabs(x[i] - lim));
            dv = fmax(dv, fabs(v[i]));
            dq = fmax(dq, fabs(q1[i]));
        }
        fprintf(stderr,
                "figure: piston_mload stop at %.1f m: max |x - limit| = %.3g m, max |v| = %.3g "
                "m/s, max |q1| = %.3g m^3/s over 0.3..0.5 s; x in [%.9g, %.9g]\n",
                lim, dx, dv, dq, lo, hi);
        ENSURE(dx == 0.0);
        ENSURE(dv < 1e-8 && dq < 1e-11);
        ENSURE(lo >= 0.1 && hi <= 0.3);
        fx_close(&f);
    }
    return 0;
}

static const tk_test tests[] = {
    {"piston_mload_types", test_types},
    {"piston_mload_velocity", test_velocity},
    {"piston_mload_friction", test_friction},
    {"piston_mload_end_stops", test_end_stops},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
