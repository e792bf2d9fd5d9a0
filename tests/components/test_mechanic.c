/* hoplite — tests of the translational mechanic component types (components/mechanic/).
 *
 * Sign convention under test (core/include/hoplite/node.h): v at a node is positive out of
 * its Q component into its C component, F = c + Zc*v, and a two-port mass writes x2 = x,
 * x1 = -x, v2 = v, v1 = -v. So a positive force source at a mass's P1 pushes the mass
 * towards its P2 side: x2 and v2 grow positive, x1 and v1 negative.
 * Figures are printed to stderr ("figure: ...").
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

#define LAST(f, v) ((v)[fx_n(f) - 1])

static const double PI = 3.14159265358979323846;

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    const hl_registry *r = f.r;
    int bad = 0;
    bad |= fx_check_type(r, "mechanic.mass", HL_KIND_Q, "P1,P2", "m,B,k,x_min,x_max,theta,g");
    bad |= fx_check_type(r, "mechanic.spring", HL_KIND_C, "P1,P2", "k,alpha");
    bad |= fx_check_type(r, "mechanic.force_source", HL_KIND_C, "P1", "F");
    bad |= fx_check_type(r, "mechanic.fixed_position", HL_KIND_Q, "P1", "m_e");
    bad |= fx_check_type(r, "mechanic.position_sensor", HL_KIND_S, "P1,out", "");
    bad |= fx_check_type(r, "mechanic.velocity_sensor", HL_KIND_S, "P1,out", "");
    bad |= fx_check_type(r, "mechanic.force_sensor", HL_KIND_S, "P1,out", "");
    ENSURE(bad == 0);
    const char *sens[3][2] = {{"mechanic.position_sensor", "m"},
                              {"mechanic.velocity_sensor", "m/s"},
                              {"mechanic.force_sensor", "N"}};
    for (int i = 0; i < 3; i++) {
        const hl_type *t = hl_registry_find(r, sens[i][0]);
        ENSURE(t->ports[0].flags & HL_PORT_READ);
        ENSURE(t->ports[0].domain == HL_DOMAIN_MECHANIC);
        ENSURE(strcmp(t->ports[1].unit, sens[i][1]) == 0);
    }
    /* Hopsan's defaults and input variables */
    const hl_type *m = hl_registry_find(r, "mechanic.mass");
    ENSURE(m->params[0].def == 100.0 && !(m->params[0].flags & HL_PAR_INPUT));
    ENSURE(m->params[1].def == 10.0 && (m->params[1].flags & HL_PAR_INPUT));
    ENSURE(m->params[2].def == 0.0 && (m->params[2].flags & HL_PAR_INPUT));
    const hl_type *s = hl_registry_find(r, "mechanic.spring");
    ENSURE(s->params[0].def == 100.0 && (s->params[0].flags & HL_PAR_INPUT));
    ENSURE(s->params[1].def == 0.0);
    const hl_type *fs = hl_registry_find(r, "mechanic.force_source");
    ENSURE(fs->params[0].flags & HL_PAR_INPUT);
    fx_close(&f);
    return 0;
}

/* force_source(F) -> mass(m, B) -> spring(k) -> fixed_position, optionally with sensors on
 * the mass/spring node. */
static int build_oscillator(fx *f, const char *F, const char *m, const char *B, const char *k,
                            int sensors)
{
    const char *src = fx_addn(f, "mechanic.force_source", "src");
    const char *mass = fx_addn(f, "mechanic.mass", "mass");
    const char *spr = fx_addn(f, "mechanic.spring", "spring");
    fx_addn(f, "mechanic.fixed_position", "wall");
    fx_setn(f, src, "F", F);
    fx_setn(f, mass, "m", m);
    fx_setn(f, mass, "B", B);
    fx_setn(f, spr, "k", k);
    fx_con(f, "src.P1", "mass.P1");
    fx_con(f, "mass.P2", "spring.P1");
    fx_con(f, "spring.P2", "wall.P1");
    if (sensors) {
        fx_addn(f, "mechanic.position_sensor", "xs");
        fx_addn(f, "mechanic.velocity_sensor", "vs");
        fx_addn(f, "mechanic.force_sensor", "fs");
        fx_con(f, "xs.P1", "mass.P2");
        fx_con(f, "vs.P1", "spring.P1");
        fx_con(f, "fs.P1", "mass.P2");
    }
    return 0;
}

/* Undamped mass on a spring, started from rest by a constant force: x(t) =
 * (F/k)(1 - cos(w t)), w = sqrt(k/m). The period comes from the zero crossings of x - F/k;
 * the first peak must be 2F/k. (The TLM spring against the trapezoidal mass is not exactly
 * energy-conserving: the amplitude drifts by about pi*w*dt per period, 0.3 % here; the
 * figure is printed, the check uses the first peak.) */
static int test_oscillator(void)
{
    fx f;
    ENSURE(fx_open(&f, "oscillator") == 0);
    build_oscillator(&f, "100 N", "1 kg", "0", "1e4 N/m", 0);
    fx_sim(&f, 0.0, 0.3, 1e-5, 3001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "mass.P2.x");
    const double *t = fx_time(&f);
    ENSURE(x);
    size_t n = fx_n(&f);
    double want = 2.0 * PI * sqrt(1.0 / 1e4);
    double xeq = 100.0 / 1e4, first = -1.0, last = -1.0, peak1 = x[0], peak_end = x[0];
    int crossings = 0;
    for (size_t i = 1; i < n; i++) {
        if (t[i] <= want)
            peak1 = fmax(peak1, x[i]);
        if (t[i] >= t[n - 1] - want)
            peak_end = fmax(peak_end, x[i]);
        double a = x[i - 1] - xeq, b = x[i] - xeq;
        if ((a < 0.0) != (b < 0.0)) {
            double tc = t[i - 1] + (t[i] - t[i - 1]) * a / (a - b);
            if (crossings == 0)
                first = tc;
            last = tc;
            crossings++;
        }
    }
    ENSURE(crossings >= 6);
    double period = 2.0 * (last - first) / (double)(crossings - 1);
    fprintf(stderr,
            "figure: oscillator %d crossings, period %.9g s = %.6f x 2*pi*sqrt(m/k); "
            "first peak %.6g m = %.6f x 2F/k, last peak %.6f x 2F/k\n",
            crossings, period, period / want, peak1, peak1 / (2.0 * xeq),
            peak_end / (2.0 * xeq));
    ENSURE_REL(period, want, 0.01);
    ENSURE_REL(peak1, 2.0 * xeq, 0.01);
    fx_close(&f);
    return 0;
}

/* force_source(F) -> mass a -> spring -> mass b -> force_source(0): both spring ends move,
 * mass a sees the spring's impedance at P2, mass b at P1. */
static void build_two_masses(fx *f, const char *B)
{
    fx_addn(f, "mechanic.force_source", "push");
    fx_addn(f, "mechanic.mass", "ma");
    fx_addn(f, "mechanic.spring", "spring");
    fx_addn(f, "mechanic.mass", "mb");
    fx_addn(f, "mechanic.force_source", "free");
    fx_setn(f, "push", "F", "100");
    fx_setn(f, "free", "F", "0");
    fx_setn(f, "spring", "k", "1e4");
    static const char *const masses[2] = {"ma", "mb"};
    for (int i = 0; i < 2; i++) {
        fx_setn(f, masses[i], "m", "1");
        fx_setn(f, masses[i], "B", B);
    }
    fx_con(f, "push.P1", "ma.P1");
    fx_con(f, "ma.P2", "spring.P1");
    fx_con(f, "spring.P2", "mb.P1");
    fx_con(f, "mb.P2", "free.P1");
}

/* Two 1 kg masses joined by a 1e4 N/m spring, pushed at one end by F = 100 N:
 * the spring's compression d = x_a - x_b swings as (F/2k)(1 - cos(w t)) with
 * w = sqrt(2k/m), and the centre of mass moves as F t^2/(4m). Both spring ends move. */
static int test_two_masses(void)
{
    fx f;
    ENSURE(fx_open(&f, "two_masses") == 0);
    build_two_masses(&f, "0");
    fx_sim(&f, 0.0, 0.2, 1e-5, 2001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *xa = fx_var(&f, "ma.P2.x"), *xb = fx_var(&f, "mb.P2.x");
    const double *t = fx_time(&f);
    ENSURE(xa && xb);
    size_t n = fx_n(&f);
    double deq = 100.0 / (2.0 * 1e4), first = -1.0, last = -1.0;
    int crossings = 0;
    for (size_t i = 1; i < n; i++) {
        double a = xa[i - 1] - xb[i - 1] - deq, b = xa[i] - xb[i] - deq;
        if ((a < 0.0) != (b < 0.0)) {
            double tc = t[i - 1] + (t[i] - t[i - 1]) * a / (a - b);
            if (crossings == 0)
                first = tc;
            last = tc;
            crossings++;
        }
    }
    ENSURE(crossings >= 6);
    double period = 2.0 * (last - first) / (double)(crossings - 1);
    double want = 2.0 * PI / sqrt(2.0 * 1e4 / 1.0);
    double tend = t[n - 1], cm = 0.5 * (xa[n - 1] + xb[n - 1]);
    double cm_want = 100.0 * tend * tend / 4.0;
    fprintf(stderr,
            "figure: two masses: %d crossings, period %.9g s = %.6f x 2*pi/sqrt(2k/m); "
            "centre of mass %.9g m = %.6f x F t^2/(4m)\n",
            crossings, period, period / want, cm, cm / cm_want);
    ENSURE_REL(period, want, 0.01);
    ENSURE_REL(cm, cm_want, 0.01);
    fx_close(&f);
    return 0;
}

/* Each mass obeys Newton's law with the forces it reports at its nodes, in the trapezoidal
 * form of its discretisation: with v = v2, F1 and F2 the node forces,
 *   2m (v_n - v_{n-1}) = dt [(F1 - F2 - B v)_n + (F1 - F2 - B v)_{n-1}]
 * at every step. This holds only if the line impedances Zc1, Zc2 enter the mass's filters
 * exactly as they enter F = c + Zc*v (so both masses of the two-mass chain are checked: one
 * has the spring at P2, the other at P1). Every step is logged. */
static int test_mass_newton(void)
{
    fx f;
    ENSURE(fx_open(&f, "mass_newton") == 0);
    build_two_masses(&f, "5");
    fx_sim(&f, 0.0, 0.02, 1e-4, 201);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    ENSURE(n == 201);
    static const char *const masses[2] = {"ma", "mb"};
    for (int k = 0; k < 2; k++) {
        char vn[32], f1n[32], f2n[32];
        snprintf(vn, sizeof vn, "%s.P2.v", masses[k]);
        snprintf(f1n, sizeof f1n, "%s.P1.F", masses[k]);
        snprintf(f2n, sizeof f2n, "%s.P2.F", masses[k]);
        const double *v = fx_var(&f, vn), *F1 = fx_var(&f, f1n), *F2 = fx_var(&f, f2n);
        ENSURE(v && F1 && F2);
        const double m = 1.0, B = 5.0, T = 1e-4;
        double worst = 0.0, scale = 0.0;
        for (size_t i = 1; i < n; i++) {
            double lhs = 2.0 * m * (v[i] - v[i - 1]);
            double rhs =
                T * ((F1[i] - F2[i] - B * v[i]) + (F1[i - 1] - F2[i - 1] - B * v[i - 1]));
            worst = fmax(worst, fabs(lhs - rhs));
            scale = fmax(scale, fabs(lhs));
        }
        fprintf(stderr, "figure: momentum balance of %s: max residual %.3g of max 2m*dv %.3g "
                        "(relative %.3g)\n",
                masses[k], worst, scale, worst / scale);
        ENSURE(scale > 0.0);
        ENSURE(worst <= 1e-9 * scale);
    }
    fx_close(&f);
    return 0;
}

/* The same, damped (zeta = 0.5): it settles at x = F/k, and the wall and both spring ends
 * carry F. The mass's filters start as if F had always acted (see mass_accel), which leaves
 * a start-up offset of F*dt/(2*B) in x: 5e-4 relative here, inside the 1e-3 tolerance. */
static int test_spring_static(void)
{
    fx f;
    ENSURE(fx_open(&f, "spring_static") == 0);
    build_oscillator(&f, "100", "1", "100", "1e4", 0);
    fx_sim(&f, 0.0, 0.3, 1e-5, 31);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "mass.P2.x"), *F2 = fx_var(&f, "mass.P2.F");
    const double *Fw = fx_var(&f, "wall.P1.F"), *vw = fx_var(&f, "wall.P1.v");
    const double *xw = fx_var(&f, "wall.P1.x"), *F1 = fx_var(&f, "mass.P1.F");
    ENSURE(x && F2 && Fw && vw && xw && F1);
    fprintf(stderr,
            "figure: spring static x = %.9g m (%.9f x F/k), F at wall %.9g N, at mass P2 "
            "%.9g N, at mass P1 %.9g N\n",
            LAST(&f, x), LAST(&f, x) / 0.01, LAST(&f, Fw), LAST(&f, F2), LAST(&f, F1));
    ENSURE_REL(LAST(&f, x), 0.01, 1e-3);
    ENSURE_REL(LAST(&f, Fw), 100.0, 1e-3);
    ENSURE_REL(LAST(&f, F2), 100.0, 1e-3);
    ENSURE_REL(LAST(&f, F1), 100.0, 1e-12); /* a force source has Zc = 0 */
    for (size_t i = 0; i < fx_n(&f); i++)
        ENSURE(vw[i] == 0.0 && xw[i] == 0.0);
    fx_close(&f);
    return 0;
}

/* A spring started with a preload F (start values on its ports) balances a force source of
 * the same F: the mass stays at rest, because the spring's initial waves come from the
 * nodes' start forces. */
static int test_spring_preload(void)
{
    fx f;
    ENSURE(fx_open(&f, "spring_preload") == 0);
    build_oscillator(&f, "100", "1", "0", "1e4", 0);
    fx_startn(&f, "spring", "P1", "F", "100 N");
    fx_startn(&f, "spring", "P2", "F", "100 N");
    fx_sim(&f, 0.0, 0.05, 1e-5, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *v = fx_var(&f, "mass.P2.v"), *Fw = fx_var(&f, "wall.P1.F");
    ENSURE(v && Fw);
    double vmax = 0.0, fmin_ = Fw[1], fmax_ = Fw[1];
    for (size_t i = 1; i < fx_n(&f); i++) {
        vmax = fmax(vmax, fabs(v[i]));
        fmin_ = fmin(fmin_, Fw[i]);
        fmax_ = fmax(fmax_, Fw[i]);
    }
    fprintf(stderr, "figure: preloaded spring: max |v| = %g m/s, wall F in [%.12g, %.12g] N\n",
            vmax, fmin_, fmax_);
    ENSURE(vmax < 1e-9);
    ENSURE_REL(fmin_, 100.0, 1e-9);
    ENSURE_REL(fmax_, 100.0, 1e-9);
    fx_close(&f);
    return 0;
}

/* force_source(F1) -> mass -> force_source(F2), B = k = 0. */
static int run_free_mass(const char *F1, const char *F2, const char *xmin, const char *xmax,
                         double stop, double *x1, double *v1, double *x2, double *v2,
                         double *x2max, double *x2min)
{
    fx f;
    ENSURE(fx_open(&f, "free_mass") == 0);
    const char *a = fx_addn(&f, "mechanic.force_source", "a");
    const char *m = fx_addn(&f, "mechanic.mass", "mass");
    const char *b = fx_addn(&f, "mechanic.force_source", "b");
    fx_setn(&f, a, "F", F1);
    fx_setn(&f, b, "F", F2);
    fx_setn(&f, m, "m", "10 kg");
    fx_setn(&f, m, "B", "0");
    if (xmin)
        fx_setn(&f, m, "x_min", xmin);
    if (xmax)
        fx_setn(&f, m, "x_max", xmax);
    fx_con(&f, "a.P1", "mass.P1");
    fx_con(&f, "mass.P2", "b.P1");
    fx_sim(&f, 0.0, stop, 1e-5, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *vx1 = fx_var(&f, "mass.P1.x"), *vv1 = fx_var(&f, "mass.P1.v");
    const double *vx2 = fx_var(&f, "mass.P2.x"), *vv2 = fx_var(&f, "mass.P2.v");
    ENSURE(vx1 && vv1 && vx2 && vv2);
    *x1 = LAST(&f, vx1);
    *v1 = LAST(&f, vv1);
    *x2 = LAST(&f, vx2);
    *v2 = LAST(&f, vv2);
    *x2max = *x2min = vx2[0];
    for (size_t i = 0; i < fx_n(&f); i++) {
        *x2max = fmax(*x2max, vx2[i]);
        *x2min = fmin(*x2min, vx2[i]);
    }
    fx_close(&f);
    return 0;
}

/* Constant force on a free mass: v = F t/m, x = F t^2/(2m). The force source writes F into
 * the node at init, so the mass's filters start as if F had always acted (Hopsan does the
 * same): v is exact, x = F t (t + dt)/(2m), a relative start-up offset dt/t = 1e-4 here. */
static int test_mass_accel(void)
{
    double x1, v1, x2, v2, hi, lo;
    ENSURE(run_free_mass("100", "0", NULL, NULL, 0.1, &x1, &v1, &x2, &v2, &hi, &lo) == 0);
    fprintf(stderr, "figure: free mass v = %.12g m/s (%.12f x F t/m), x = %.12g m (%.12f x "
                    "F t^2/2m)\n",
            v2, v2 / 1.0, x2, x2 / 0.05);
    ENSURE_REL(v2, 1.0, 1e-3);
    ENSURE_REL(x2, 0.05, 1e-3);
    return 0;
}

/* node.h: F > 0 at P1 moves the mass towards P2 (x2, v2 > 0; x1 = -x2, v1 = -v2); F > 0 at
 * P2 moves it towards P1. */
static int test_sign_force(void)
{
    double x1, v1, x2, v2, hi, lo;
    ENSURE(run_free_mass("100", "0", NULL, NULL, 0.01, &x1, &v1, &x2, &v2, &hi, &lo) == 0);
    fprintf(stderr, "figure: F at P1: x2 = %.6g, v2 = %.6g, x1 = %.6g, v1 = %.6g\n", x2, v2, x1,
            v1);
    ENSURE(x2 > 0.0 && v2 > 0.0 && x1 < 0.0 && v1 < 0.0);
    ENSURE(x1 == -x2 && v1 == -v2);
    ENSURE(run_free_mass("0", "100", NULL, NULL, 0.01, &x1, &v1, &x2, &v2, &hi, &lo) == 0);
    fprintf(stderr, "figure: F at P2: x2 = %.6g, v2 = %.6g\n", x2, v2);
    ENSURE(x2 < 0.0 && v2 < 0.0);
    return 0;
}

/* End stops: the mass stops at x_max (or x_min), with v = 0, and never passes it. */
static int test_mass_limit(void)
{
    double x1, v1, x2, v2, hi, lo;
    ENSURE(run_free_mass("100", "0", "-20 mm", "10 mm", 0.1, &x1, &v1, &x2, &v2, &hi, &lo) ==
           0);
    fprintf(stderr, "figure: stop at x_max: x2 = %.9g m, v2 = %g, max x2 = %.9g\n", x2, v2, hi);
    ENSURE(x2 == 0.01 && v2 == 0.0 && hi <= 0.01);
    ENSURE(run_free_mass("-100", "0", "-20 mm", "10 mm", 0.1, &x1, &v1, &x2, &v2, &hi, &lo) ==
           0);
    fprintf(stderr, "figure: stop at x_min: x2 = %.9g m, v2 = %g, min x2 = %.9g\n", x2, v2, lo);
    ENSURE(x2 == -0.02 && v2 == 0.0 && lo >= -0.02);
    return 0;
}

/* The oscillator of test_oscillator with an end stop at x_max = 15 mm inside its swing
 * (0 .. 20 mm): the stop is inelastic, the mass leaves it from rest, and then swings about
 * x_eq = 10 mm between 15 mm and 2*x_eq - 15 mm = 5 mm. */
static int test_mass_rebound(void)
{
    fx f;
    ENSURE(fx_open(&f, "mass_rebound") == 0);
    build_oscillator(&f, "100", "1", "0", "1e4", 0);
    fx_setn(&f, "mass", "x_max", "15 mm");
    fx_sim(&f, 0.0, 0.2, 1e-5, 2001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "mass.P2.x");
    const double *t = fx_time(&f);
    ENSURE(x);
    size_t n = fx_n(&f);
    double hi = x[0], lo_after = 1.0;
    for (size_t i = 0; i < n; i++) {
        hi = fmax(hi, x[i]);
        if (t[i] > 0.04) /* after the first impact (about 0.023 s) */
            lo_after = fmin(lo_after, x[i]);
    }
    fprintf(stderr, "figure: rebound: max x = %.9g m, min x after the stop = %.6g m "
                    "(%.6f x 5 mm)\n",
            hi, lo_after, lo_after / 0.005);
    ENSURE(hi <= 0.015);
    ENSURE_REL(lo_after, 0.005, 0.02);
    fx_close(&f);
    return 0;
}

/* Sensors run first in each step, so after step n they hold the node values of step n-1;
 * every step is logged during the oscillation, so the comparison is exact. */
static int test_sensors(void)
{
    fx f;
    ENSURE(fx_open(&f, "sensors") == 0);
    build_oscillator(&f, "100", "1", "0", "1e4", 1);
    /* c and Zc are not in the default log: name every variable used */
    static const char *const logs[] = {"mass.P2.x", "mass.P2.v", "mass.P2.F", "mass.P2.c",
                                       "mass.P2.Zc", "xs.out", "vs.out", "fs.out"};
    for (size_t i = 0; i < sizeof logs / sizeof logs[0]; i++)
        fx_log(&f, logs[i]);
    fx_sim(&f, 0.0, 0.01, 1e-4, 101);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "mass.P2.x"), *v = fx_var(&f, "mass.P2.v");
    const double *F = fx_var(&f, "mass.P2.F");
    const double *xs = fx_var(&f, "xs.out"), *vs = fx_var(&f, "vs.out"),
                 *fs = fx_var(&f, "fs.out");
    ENSURE(x && v && F && xs && vs && fs);
    size_t n = fx_n(&f), diff = 0;
    ENSURE(n == 101);
    for (size_t i = 1; i < n; i++)
        diff += xs[i] != x[i - 1] || vs[i] != v[i - 1] || fs[i] != F[i - 1];
    fprintf(stderr,
            "figure: sensors: %zu of %zu samples differ from the node one step earlier; "
            "x %.6g -> %.6g m, v -> %.6g m/s, F -> %.6g N\n",
            diff, n - 1, x[1], x[n - 1], v[n - 1], F[n - 1]);
    ENSURE(diff == 0);
    ENSURE(x[n - 1] > x[1] && F[n - 1] > 10.0); /* it moved */
    /* the TLM relation at the node, written by the mass: F = c + Zc*v */
    const double *c = fx_var(&f, "mass.P2.c"), *zc = fx_var(&f, "mass.P2.Zc");
    ENSURE(c && zc);
    double worst = 0.0;
    for (size_t i = 1; i < n; i++)
        worst = fmax(worst, fabs(F[i] - (c[i] + zc[i] * v[i])));
    fprintf(stderr, "figure: max |F - (c + Zc*v)| at the mass's P2 = %g N (Zc = %g N*s/m)\n",
            worst, zc[n - 1]);
    ENSURE(worst <= 1e-12 * 100.0 && zc[n - 1] > 0.0);
    fx_close(&f);
    return 0;
}

/* A mass whose ports start with velocities that do not agree (v1 != -v2) fails at init
 * with a message naming the start velocities. */
static int test_start_velocity(void)
{
    fx f;
    ENSURE(fx_open(&f, "start_velocity") == 0);
    const char *a = fx_addn(&f, "mechanic.force_source", "a");
    const char *m = fx_addn(&f, "mechanic.mass", "mass");
    fx_addn(&f, "mechanic.force_source", "b");
    fx_startn(&f, a, "P1", "v", "1");
    fx_startn(&f, m, "P1", "v", "1");
    fx_con(&f, "a.P1", "mass.P1");
    fx_con(&f, "mass.P2", "b.P1");
    fx_sim(&f, 0.0, 0.01, 1e-4, 11);
    hl_status s = fx_run(&f);
    fprintf(stderr, "figure: mismatched start velocities -> %s\n", hl_status_name(s));
    ENSURE(s != HL_OK);
    ENSURE(tk_diag_has(f.d, "start velocities"));
    fx_close(&f);
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"oscillator", test_oscillator},
    {"two_masses", test_two_masses},
    {"mass_newton", test_mass_newton},
    {"spring_static", test_spring_static},
    {"spring_preload", test_spring_preload},
    {"mass_accel", test_mass_accel},
    {"sign_force", test_sign_force},
    {"mass_limit", test_mass_limit},
    {"mass_rebound", test_mass_rebound},
    {"sensors", test_sensors},
    {"start_velocity", test_start_velocity},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
