/* hoplite — tests of the mechanic additions of the component library (components/mechanic/):
 * mechanic.mass_friction, mechanic.free_length_wall, mechanic.lever,
 * mechanic.velocity_transformer.
 *
 * Every expected figure is computed here from its analytic formula (or taken from Hopsan's
 * published validation result), never from the component code. Sign convention
 * (core/include/hoplite/node.h): v is positive out of a node's Q component into its C
 * component, F = c + Zc*v; a two-port Q body writes x2 = x, v2 = v, v1 = -v, so a positive
 * force source at P1 pushes it towards positive x2. Figures go to stderr ("figure: ...").
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "testkit.h"

#define LAST(f, v) ((v)[fx_n(f) - 1])
/* Mean of the last two samples (every step logged): a lossless TLM spring between two ends
 * at rest keeps a wave that alternates every step (the Nyquist mode, which the Tustin
 * filters of a mass do not see and a clamped end reflects), so a settled force is the mean
 * of two consecutive steps. */
#define LAST2(f, v) (0.5 * ((v)[fx_n(f) - 1] + (v)[fx_n(f) - 2]))

static const double PI = 3.14159265358979323846;

/* Index of the logged sample nearest to time t. */
static size_t sample_at(const fx *f, double t)
{
    const double *tt = fx_time(f);
    size_t n = fx_n(f), best = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(tt[i] - t) < fabs(tt[best] - t))
            best = i;
    return best;
}

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    const hl_registry *r = f.r;
    int bad = 0;
    bad |= fx_check_type(r, "mechanic.mass_friction", HL_KIND_Q, "P1,P2",
                         "m,b,f_s,f_k,x_min,x_max,f_scale,theta,g");
    bad |= fx_check_type(r, "mechanic.free_length_wall", HL_KIND_Q, "Pm1", "B,m_e,stop_pos");
    bad |= fx_check_type(r, "mechanic.lever", HL_KIND_Q, "P1,P2", "L_1,L_2,m,B");
    bad |= fx_check_type(r, "mechanic.velocity_transformer", HL_KIND_Q, "Pm1", "v,x,m_e");
    ENSURE(bad == 0);
    /* Hopsan's defaults; which parameters are input variables (+ marks hoplite's) */
    const hl_type *t = hl_registry_find(r, "mechanic.mass_friction");
    static const double fr_def[] = {100.0, 10.0, 50.0, 45.0, 0.0, 1.0, 1.0};
    for (int i = 0; i < 7; i++) {
        ENSURE(t->params[i].def == fr_def[i]);
        ENSURE(((t->params[i].flags & HL_PAR_INPUT) != 0) == (i != 0));
    }
    t = hl_registry_find(r, "mechanic.free_length_wall");
    ENSURE(t->params[0].def == 0.001 && (t->params[0].flags & HL_PAR_INPUT));
    ENSURE(t->params[1].def == 1.0 && !(t->params[1].flags & HL_PAR_INPUT));
    ENSURE(t->params[2].def == 0.0 && !(t->params[2].flags & HL_PAR_INPUT));
    t = hl_registry_find(r, "mechanic.lever");
    static const double lv_def[] = {1.0, 1.0, 1.0, 10.0};
    for (int i = 0; i < 4; i++)
        ENSURE(t->params[i].def == lv_def[i] && (t->params[i].flags & HL_PAR_INPUT));
    t = hl_registry_find(r, "mechanic.velocity_transformer");
    ENSURE(t->params[0].def == 0.0 && (t->params[0].flags & HL_PAR_INPUT));
    ENSURE(t->params[1].def == 0.0 && (t->params[1].flags & HL_PAR_INPUT));
    ENSURE(t->params[2].def == 10.0 && !(t->params[2].flags & HL_PAR_INPUT));
    fx_close(&f);
    return 0;
}

/* force_source(F) at P1 -> mass_friction(m = 10 kg, b = 0, f_s = 50 N, f_k = 45 N, wide
 * limits) -> force_source(0) at P2. Optionally the force follows a ramp from 0 to F_ramp
 * over 0 .. t_ramp, and f_scale follows a constant signal. */
typedef struct {
    const char *F;      /* constant force, or NULL with a ramp */
    double F_ramp;      /* N, ramp end value (F == NULL) */
    double t_ramp;      /* s */
    const char *scale;  /* value of a signal.constant feeding f_scale, or NULL */
    double stop, dt;
    long samples;
} friction_case;

static int build_friction(fx *f, const friction_case *fc)
{
    fx_addn(f, "mechanic.force_source", "push");
    fx_addn(f, "mechanic.mass_friction", "body");
    fx_addn(f, "mechanic.force_source", "free");
    fx_setn(f, "body", "m", "10 kg");
    fx_setn(f, "body", "b", "0");
    fx_setn(f, "body", "f_s", "50 N");
    fx_setn(f, "body", "f_k", "45 N");
    fx_setn(f, "body", "x_min", "-100 m");
    fx_setn(f, "body", "x_max", "100 m");
    fx_setn(f, "free", "F", "0");
    if (fc->F) {
        fx_setn(f, "push", "F", fc->F);
    } else {
        char buf[64];
        fx_addn(f, "signal.ramp", "ramp");
        fx_setn(f, "ramp", "y_0", "0");
        snprintf(buf, sizeof buf, "%.17g", fc->F_ramp);
        fx_setn(f, "ramp", "y_A", buf);
        fx_setn(f, "ramp", "t_start", "0");
        snprintf(buf, sizeof buf, "%.17g", fc->t_ramp);
        fx_setn(f, "ramp", "t_end", buf);
        fx_con(f, "ramp.out", "push.F");
    }
    if (fc->scale) {
        fx_addn(f, "signal.constant", "scale");
        fx_setn(f, "scale", "y", fc->scale);
        fx_con(f, "scale.out", "body.f_scale");
    }
    fx_con(f, "push.P1", "body.P1");
    fx_con(f, "body.P2", "free.P1");
    fx_sim(f, 0.0, fc->stop, fc->dt, fc->samples);
    return 0;
}

/* Above the static force the body slides against the kinetic force:
 * x(t) = (F - f_k) t^2/(2m), v = (F - f_k) t/m, within 1 % at t = 0.25, 0.5 and 1 s, in both
 * directions (the frictionless figure F t^2/(2m) is 1.8 times larger). */
static int test_friction_slide(void)
{
    static const char *const forces[2] = {"100 N", "-100 N"};
    for (int k = 0; k < 2; k++) {
        fx f;
        ENSURE(fx_open(&f, "friction_slide") == 0);
        friction_case fc = {forces[k], 0.0, 0.0, NULL, 1.0, 1e-4, 1001};
        build_friction(&f, &fc);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "body.P2.x"), *v = fx_var(&f, "body.P2.v");
        const double *x1 = fx_var(&f, "body.P1.x"), *t = fx_time(&f);
        ENSURE(x && v && x1);
        const double sgn = k == 0 ? 1.0 : -1.0, m = 10.0, F = 100.0, fk = 45.0;
        static const double times[3] = {0.25, 0.5, 1.0};
        for (int j = 0; j < 3; j++) {
            size_t i = sample_at(&f, times[j]);
            double want = sgn * (F - fk) * t[i] * t[i] / (2.0 * m);
            fprintf(stderr,
                    "figure: F = %s: x(%.2f s) = %.9g m = %.6f x (F - f_k) t^2/(2m)\n",
                    forces[k], t[i], x[i], x[i] / want);
            ENSURE_REL(x[i], want, 0.01);
            ENSURE(x1[i] == -x[i]);
        }
        double vwant = sgn * (F - fk) * t[fx_n(&f) - 1] / m;
        fprintf(stderr, "figure: F = %s: v(1 s) = %.9g m/s = %.6f x (F - f_k) t/m\n",
                forces[k], LAST(&f, v), LAST(&f, v) / vwant);
        ENSURE_REL(LAST(&f, v), vwant, 0.01);
        fx_close(&f);
    }
    return 0;
}

/* A force 0.1 % below the static force f_s = 50 N never moves the body (x and v stay exactly
 * 0 for 1 s, either direction), and the node force is the applied one; 0.1 % above, it
 * slides. */
static int test_friction_hold(void)
{
    static const char *const forces[3] = {"49.95 N", "-49.95 N", "50.05 N"};
    for (int k = 0; k < 3; k++) {
        fx f;
        ENSURE(fx_open(&f, "friction_hold") == 0);
        friction_case fc = {forces[k], 0.0, 0.0, NULL, 1.0, 1e-4, 1001};
        build_friction(&f, &fc);
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "body.P2.x"), *v = fx_var(&f, "body.P2.v");
        const double *F1 = fx_var(&f, "body.P1.F");
        ENSURE(x && v && F1);
        size_t moved = 0;
        double xmax = 0.0;
        for (size_t i = 0; i < fx_n(&f); i++) {
            moved += x[i] != 0.0 || v[i] != 0.0;
            xmax = fmax(xmax, fabs(x[i]));
        }
        fprintf(stderr, "figure: F = %s: %zu of %zu samples moved, max |x| = %.6g m, F1 = %g N\n",
                forces[k], moved, fx_n(&f), xmax, LAST(&f, F1));
        if (k < 2) {
            ENSURE(moved == 0);
            ENSURE(fabs(LAST(&f, F1)) == 49.95);
        } else {
            /* once sliding, the kinetic force acts: x(1 s) = (50.05 - 45)/(2*10) m */
            ENSURE(moved > 0);
            ENSURE_REL(LAST(&f, x), (50.05 - 45.0) / 20.0, 0.01);
        }
        fx_close(&f);
    }
    return 0;
}

/* Breakaway force under a slow force ramp (1000 N/s, every step logged): the force of the
 * last step at rest. */
static int breakaway_force(const char *scale, double *fb)
{
    fx f;
    ENSURE(fx_open(&f, "friction_scale") == 0);
    friction_case fc = {NULL, 200.0, 0.2, scale, 0.2, 1e-4, 2001};
    build_friction(&f, &fc);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "body.P2.x"), *F1 = fx_var(&f, "body.P1.F");
    ENSURE(x && F1);
    size_t i = 1;
    while (i < fx_n(&f) && x[i] == 0.0)
        i++;
    ENSURE(i < fx_n(&f));
    *fb = F1[i - 1];
    fx_close(&f);
    return 0;
}

/* The friction-scale signal input doubles the breakaway force: unconnected (f_scale = 1)
 * the body breaks away at f_s = 50 N, with a constant signal 2 at 100 N (within 1 %,
 * i.e. a few steps of the ramp). */
static int test_friction_scale(void)
{
    double f1, f2;
    ENSURE(breakaway_force(NULL, &f1) == 0);
    ENSURE(breakaway_force("2", &f2) == 0);
    fprintf(stderr,
            "figure: breakaway force %.6g N (%.5f x f_s) unscaled, %.6g N (%.5f x 2 f_s) with "
            "f_scale = 2; ratio %.5f\n",
            f1, f1 / 50.0, f2, f2 / 100.0, f2 / f1);
    ENSURE_REL(f1, 50.0, 0.01);
    ENSURE_REL(f2, 100.0, 0.01);
    ENSURE_REL(f2 / f1, 2.0, 0.01);
    ENSURE(f1 >= 50.0 && f2 >= 100.0); /* never before the static force is reached */
    return 0;
}

/* Friction raised by position feedback (the thesis' steering end): f_scale = 1 + a*x from a
 * position sensor, a gain and a constant. Sliding under F = 100 N, m x'' = F - f_k (1 + a x)
 * is an oscillator about x_eq = (F - f_k)/(f_k a) started at rest at 0, so the body stops at
 * 2 x_eq after half a period pi*sqrt(m/(f_k a)), where static friction f_s (1 + 2 a x_eq) >
 * F holds it for good. */
static int test_friction_feedback(void)
{
    const double F = 100.0, m = 10.0, fk = 45.0, a = 10.0;
    fx f;
    ENSURE(fx_open(&f, "friction_feedback") == 0);
    friction_case fc = {"100 N", 0.0, 0.0, NULL, 1.0, 1e-4, 10001};
    build_friction(&f, &fc);
    fx_addn(&f, "mechanic.position_sensor", "xs");
    fx_addn(&f, "signal.gain", "ka");
    fx_addn(&f, "signal.add", "plus1");
    fx_setn(&f, "ka", "k", "10");
    fx_startn(&f, "plus1", "in2", "value", "1");
    fx_con(&f, "xs.P1", "body.P2");
    fx_con(&f, "xs.out", "ka.in");
    fx_con(&f, "ka.out", "plus1.in1");
    fx_con(&f, "plus1.out", "body.f_scale");
    fx_log(&f, "body.P2.x");
    fx_log(&f, "body.P2.v");
    fx_log(&f, "plus1.out");
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "body.P2.x"), *v = fx_var(&f, "body.P2.v");
    const double *sc = fx_var(&f, "plus1.out"), *t = fx_time(&f);
    ENSURE(x && v && sc);
    const double x_stop = 2.0 * (F - fk) / (fk * a), t_stop = PI * sqrt(m / (fk * a));
    size_t i = 1;
    while (i < fx_n(&f) && !(v[i] == 0.0 && x[i] > 0.0))
        i++;
    ENSURE(i < fx_n(&f));
    size_t still = 0;
    for (size_t j = i; j < fx_n(&f); j++)
        still += v[j] == 0.0 && x[j] == x[i];
    fprintf(stderr,
            "figure: friction feedback: stops at x = %.6g m (%.5f x 2(F - f_k)/(f_k a)) after "
            "%.6g s (%.5f x pi sqrt(m/(f_k a))), f_scale there %.5g; still for %zu of %zu "
            "samples after\n",
            x[i], x[i] / x_stop, t[i], t[i] / t_stop, sc[fx_n(&f) - 1], still, fx_n(&f) - i);
    ENSURE_REL(x[i], x_stop, 0.01);
    ENSURE_REL(t[i], t_stop, 0.01);
    ENSURE(still == fx_n(&f) - i);
    ENSURE_REL(sc[fx_n(&f) - 1], 1.0 + a * x_stop, 0.01);
    fx_close(&f);
    return 0;
}

/* End stops as for mechanic.mass: 100 N drives the body into x_max = 0.1 m, where it stops
 * (v = 0) and never passes; with Hopsan's default limits (x_min = 0) a force towards P1
 * leaves it at 0. */
static int test_friction_limit(void)
{
    for (int k = 0; k < 2; k++) {
        fx f;
        ENSURE(fx_open(&f, "friction_limit") == 0);
        friction_case fc = {k == 0 ? "100 N" : "-100 N", 0.0, 0.0, NULL, 1.0, 1e-4, 1001};
        build_friction(&f, &fc);
        if (k == 0) {
            fx_setn(&f, "body", "x_max", "0.1 m");
        } else {
            /* back to the type's defaults, x_min = 0 and x_max = 1 m */
            fx_setn(&f, "body", "x_min", "0");
            fx_setn(&f, "body", "x_max", "1");
        }
        ENSURE_OK(fx_run(&f), f.d);
        const double *x = fx_var(&f, "body.P2.x"), *v = fx_var(&f, "body.P2.v");
        const double *t = fx_time(&f);
        ENSURE(x && v);
        double hi = x[0], lo = x[0], t_hit = -1.0;
        for (size_t i = 0; i < fx_n(&f); i++) {
            hi = fmax(hi, x[i]);
            lo = fmin(lo, x[i]);
            if (t_hit < 0.0 && x[i] == 0.1)
                t_hit = t[i];
        }
        fprintf(stderr, "figure: F = %s: final x = %.9g m, v = %g m/s, x in [%g, %g] m, "
                        "stop reached at %g s\n",
                k == 0 ? "100 N" : "-100 N", LAST(&f, x), LAST(&f, v), lo, hi, t_hit);
        if (k == 0) {
            /* reached after travelling 0.1 m at (F - f_k)/m: t = sqrt(2*0.1*m/(F - f_k)) */
            ENSURE(LAST(&f, x) == 0.1 && LAST(&f, v) == 0.0 && hi <= 0.1);
            ENSURE_NEAR(t_hit, sqrt(2.0 * 0.1 * 10.0 / 55.0), 2e-3);
        } else {
            ENSURE(hi == 0.0 && lo == 0.0 && LAST(&f, v) == 0.0);
        }
        fx_close(&f);
    }
    return 0;
}

/* f_s below f_k is refused at init. */
static int test_friction_range(void)
{
    fx f;
    ENSURE(fx_open(&f, "friction_range") == 0);
    friction_case fc = {"10 N", 0.0, 0.0, NULL, 0.01, 1e-4, 11};
    build_friction(&f, &fc);
    fx_setn(&f, "body", "f_s", "40 N");
    hl_status s = fx_run(&f);
    fprintf(stderr, "figure: f_s = 40 N < f_k = 45 N -> %s\n", hl_status_name(s));
    ENSURE(s != HL_OK);
    ENSURE(tk_diag_has(f.d, "kinetic friction"));
    fx_close(&f);
    return 0;
}

/* Stick-slip: velocity_transformer(V) -> spring(k) -> mass_friction(m, b = 0, f_s, f_k) ->
 * force_source(0). Analytic cycle (spring force F = k*y, y the spring compression):
 *   stuck, y grows at V until k*y = f_s; sliding, z = y - f_k/k obeys z'' = -w^2 z,
 *   w = sqrt(k/m), from z0 = (f_s - f_k)/k, z0' = V, and the body stops when x' = V - z' = 0:
 *   after t_slip = (pi + 2*phi)/w, phi = atan(V/(w*z0)), with z = -z0, i.e. a spring force
 *   2 f_k - f_s; then it sticks for t_stick = 2 (f_s - f_k)/(k V).
 * Checked on every complete cycle after the first: slip durations within 1 %, stick durations
 * within 0.1 % (8 steps: the discrete breakaway costs one), the spring force at breakaway
 * within 0.05 % of f_s and at sticking within 1 % of f_s of 2 f_k - f_s. (The 0.1 % catches a
 * stale acceleration history at breakaway, which lengthens every stick by a few steps.) */
static int test_stick_slip(void)
{
    const double m = 1.0, k = 1e4, fs = 100.0, fk = 60.0, V = 0.1;
    fx f;
    ENSURE(fx_open(&f, "stick_slip") == 0);
    fx_addn(&f, "mechanic.velocity_transformer", "drive");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.mass_friction", "body");
    fx_addn(&f, "mechanic.force_source", "free");
    fx_setn(&f, "drive", "v", "0.1 m/s");
    fx_setn(&f, "spring", "k", "1e4 N/m");
    fx_setn(&f, "body", "m", "1 kg");
    fx_setn(&f, "body", "b", "0");
    fx_setn(&f, "body", "f_s", "100 N");
    fx_setn(&f, "body", "f_k", "60 N");
    fx_setn(&f, "body", "x_min", "-10 m");
    fx_setn(&f, "body", "x_max", "10 m");
    fx_setn(&f, "free", "F", "0");
    fx_con(&f, "drive.Pm1", "spring.P1");
    fx_con(&f, "spring.P2", "body.P1");
    fx_con(&f, "body.P2", "free.P1");
    fx_log(&f, "body.P2.v");
    fx_log(&f, "body.P1.F");
    fx_sim(&f, 0.0, 1.0, 1e-5, 100001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *v = fx_var(&f, "body.P2.v"), *F = fx_var(&f, "body.P1.F");
    const double *t = fx_time(&f);
    ENSURE(v && F);
    size_t n = fx_n(&f);

    const double w = sqrt(k / m), z0 = (fs - fk) / k, phi = atan(V / (w * z0));
    const double t_slip = (PI + 2.0 * phi) / w, t_stick = 2.0 * (fs - fk) / (k * V);
    const double f_stick = 2.0 * fk - fs;

    /* edges: start of each slip (first v != 0) and of each stick (first v == 0) */
    double slip_at[64], stick_at[64], f_break[64], f_stuck[64];
    int nslip = 0, nstick = 0, moving = 0, backwards = 0;
    for (size_t i = 1; i < n; i++) {
        backwards += v[i] < 0.0;
        if (!moving && v[i] != 0.0 && nslip < 64) {
            slip_at[nslip] = t[i - 1];
            f_break[nslip++] = F[i - 1];
            moving = 1;
        } else if (moving && v[i] == 0.0 && nstick < 64) {
            stick_at[nstick] = t[i];
            f_stuck[nstick++] = F[i];
            moving = 0;
        }
    }
    fprintf(stderr,
            "figure: stick-slip analytic: t_stick %.6g s, t_slip %.6g s, period %.6g s, "
            "F at breakaway %g N, at sticking %g N; simulated %d slips, %d sticks\n",
            t_stick, t_slip, t_stick + t_slip, fs, f_stick, nslip, nstick);
    ENSURE(backwards == 0);
    ENSURE(nslip >= 6 && nstick >= 6);
    /* the first breakaway comes from an unloaded spring: k*V*t = f_s */
    fprintf(stderr, "figure: first breakaway at %.6g s (%.5f x f_s/(k V))\n", slip_at[0],
            slip_at[0] / (fs / (k * V)));
    ENSURE_REL(slip_at[0], fs / (k * V), 0.01);
    for (int c = 0; c + 1 < nslip && c < nstick; c++) {
        double slip = stick_at[c] - slip_at[c], stick = slip_at[c + 1] - stick_at[c];
        fprintf(stderr,
                "figure: cycle %d: slip %.6g s (%.5f x), stick %.6g s (%.5f x), F breakaway "
                "%.6g N, F at stick %.6g N\n",
                c, slip, slip / t_slip, stick, stick / t_stick, f_break[c + 1], f_stuck[c]);
        ENSURE_REL(slip, t_slip, 0.01);
        ENSURE_REL(stick, t_stick, 1e-3);
        ENSURE_REL(f_break[c + 1], fs, 5e-4);
        ENSURE_NEAR(f_stuck[c], f_stick, 0.01 * fs);
    }
    fx_close(&f);
    return 0;
}

/* force_source(F = 100 N) -> mass(m = 1 kg, B = 316 N*s/m) -> spring(k = 1e5 N/m) ->
 * free_length_wall (stop_pos = 0, started 50 mm away from it). While the wall is free the
 * mass runs as without it, x = (F/B)(t - (m/B)(1 - exp(-B t/m))); the wall reaches its stop
 * when the mass has travelled the free length, then holds: the mass settles at
 * 50 mm + F/k and the wall carries F. */
static int test_wall_stop(void)
{
    const double F = 100.0, m = 1.0, B = 316.0, k = 1e5, L = 0.05;
    fx f;
    ENSURE(fx_open(&f, "wall_stop") == 0);
    fx_addn(&f, "mechanic.force_source", "push");
    fx_addn(&f, "mechanic.mass", "mass");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.free_length_wall", "wall");
    fx_setn(&f, "push", "F", "100 N");
    fx_setn(&f, "mass", "m", "1 kg");
    fx_setn(&f, "mass", "B", "316");
    fx_setn(&f, "spring", "k", "1e5");
    fx_startn(&f, "wall", "Pm1", "x", "50 mm");
    fx_con(&f, "push.P1", "mass.P1");
    fx_con(&f, "mass.P2", "spring.P1");
    fx_con(&f, "spring.P2", "wall.Pm1");
    fx_sim(&f, 0.0, 0.5, 1e-5, 50001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *xm = fx_var(&f, "mass.P2.x"), *xw = fx_var(&f, "wall.Pm1.x");
    const double *Fw = fx_var(&f, "wall.Pm1.F"), *vw = fx_var(&f, "wall.Pm1.v");
    const double *t = fx_time(&f);
    ENSURE(xm && xw && Fw && vw);
    size_t n = fx_n(&f);
    /* analytic contact time: x(t) = L, by bisection */
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        double x = F / B * (mid - m / B * (1.0 - exp(-B * mid / m)));
        if (x < L)
            lo = mid;
        else
            hi = mid;
    }
    const double t_contact = 0.5 * (lo + hi);
    size_t ic = 0;
    double xw_min = xw[0], fw_free = 0.0;
    for (size_t i = 0; i < n; i++) {
        xw_min = fmin(xw_min, xw[i]);
        if (!ic && xw[i] == 0.0)
            ic = i;
        if (!ic)
            fw_free = fmax(fw_free, fabs(Fw[i]));
    }
    ENSURE(ic > 0);
    size_t held = 0;
    for (size_t i = ic; i < n; i++)
        held += xw[i] == 0.0 && vw[i] == 0.0;
    fprintf(stderr,
            "figure: wall reaches its stop at %.6g s (%.5f x analytic %.6g s); max |F| while "
            "free %.3g N; min x %.3g m; held %zu of %zu samples after\n",
            t[ic], t[ic] / t_contact, t_contact, fw_free, xw_min, held, n - ic);
    ENSURE_REL(t[ic], t_contact, 0.01);
    ENSURE(xw_min >= 0.0);
    ENSURE(held == n - ic);
    ENSURE(fw_free < 0.01 * F);
    fprintf(stderr,
            "figure: mass settles at %.9g m (%.6f x L + F/k), wall force %.9g N (mean of two "
            "steps; the spring's Nyquist wave alternates it by +-%.3g N)\n",
            LAST(&f, xm), LAST(&f, xm) / (L + F / k), LAST2(&f, Fw),
            0.5 * fabs(Fw[n - 1] - Fw[n - 2]));
    ENSURE_REL(LAST(&f, xm), L + F / k, 1e-3);
    ENSURE_REL(LAST2(&f, Fw), F, 1e-3);
    fx_close(&f);
    return 0;
}

/* Hopsan's validation model "bouncing ball" (Hopsan/hopsan Models/Example Models, reference
 * data from Hopsan's own validation, case.hvd): force_source 9.81 N -> mass (1 kg,
 * B = 0.4) -> spring (1e6 N/m) -> free_length_wall (B = 0, m_e = 1, stop_pos = 0), started 10 m
 * apart; the position of the mass's P1 over 20 s, dt = 1e-5, 2048 samples. Every 64th
 * reference sample, the sample nearest the first bounce and the bottom of a late bounce
 * (k = 1962, -8.5 um after 1.9 million steps) must agree within Hopsan's validation tolerance
 * of 1 %, and all of them within 1e-5: the reference is printed to 7 digits (5e-7), and
 * only Hopsan's own order of floating-point operations in the mass and the wall reproduces
 * it that closely (a different order drifts by about 3e-7 m/s, 0.76 at k = 1962; see
 * components/mechanic/mass.c). */
static int test_wall_bouncing_ball(void)
{
    static const struct {
        int k;
        double t, y;
    } ref[] = {
        {0, 0.000000e+00, 1.000000e+01},    {64, 6.253100e-01, 8.232682e+00},
        {128, 1.250610e+00, 3.463097e+00},  {162, 1.582800e+00, 2.127729e-02},
        {192, 1.875920e+00, 2.780750e+00},  {256, 2.501220e+00, 5.142561e+00},
        {320, 3.126530e+00, 3.588384e+00},  {384, 3.751830e+00, 8.707130e-01},
        {448, 4.377140e+00, 3.146283e+00},  {512, 5.002440e+00, 1.524942e+00},
        {576, 5.627750e+00, 1.792705e+00},  {640, 6.253050e+00, 1.493291e+00},
        {704, 6.878360e+00, 1.248406e+00},  {768, 7.503660e+00, 8.326583e-01},
        {832, 8.128970e+00, 1.149862e+00},  {896, 8.754270e+00, 3.137284e-01},
        {960, 9.379580e+00, 5.203221e-01},  {1024, 1.000489e+01, 6.885163e-01},
        {1088, 1.063019e+01, 5.944206e-01}, {1152, 1.125550e+01, 4.734343e-01},
        {1216, 1.188080e+01, 4.029516e-01}, {1280, 1.250611e+01, 3.629904e-01},
        {1344, 1.313141e+01, 2.790462e-01}, {1408, 1.375672e+01, 5.185281e-02},
        {1472, 1.438202e+01, 1.998003e-01}, {1536, 1.500733e+01, 8.156527e-02},
        {1600, 1.563263e+01, 1.572655e-01}, {1664, 1.625794e+01, 1.174957e-01},
        {1728, 1.688324e+01, 9.152617e-02}, {1792, 1.750855e+01, 9.225122e-02},
        {1856, 1.813385e+01, 6.457782e-02}, {1920, 1.875916e+01, 4.751223e-02},
        {1962, 1.916952e+01, -8.486813e-06}, {1984, 1.938447e+01, 8.326527e-03},
    };
    fx f;
    ENSURE(fx_open(&f, "bouncing_ball") == 0);
    fx_addn(&f, "mechanic.force_source", "fsrc");
    fx_addn(&f, "mechanic.mass", "mass");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.free_length_wall", "wall");
    fx_addn(&f, "mechanic.position_sensor", "pos");
    fx_setn(&f, "fsrc", "F", "9.81");
    fx_startn(&f, "fsrc", "P1", "x", "10");
    fx_setn(&f, "mass", "m", "1");
    fx_setn(&f, "mass", "B", "0.4");
    fx_setn(&f, "mass", "k", "0");
    fx_setn(&f, "mass", "x_min", "-100");
    fx_setn(&f, "mass", "x_max", "100");
    fx_setn(&f, "spring", "k", "1e6");
    fx_startn(&f, "spring", "P1", "x", "10");
    fx_setn(&f, "wall", "B", "0");
    fx_setn(&f, "wall", "m_e", "1");
    fx_setn(&f, "wall", "stop_pos", "0");
    fx_con(&f, "fsrc.P1", "mass.P1");
    fx_con(&f, "mass.P2", "spring.P2");
    fx_con(&f, "spring.P1", "wall.Pm1");
    fx_con(&f, "pos.P1", "mass.P1");
    fx_log(&f, "pos.out");
    fx_log(&f, "wall.Pm1.x");
    fx_sim(&f, 0.0, 20.0, 1e-5, 2048);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "pos.out"), *xw = fx_var(&f, "wall.Pm1.x");
    const double *t = fx_time(&f);
    ENSURE(y && xw);
    ENSURE(fx_n(&f) == 2048);
    double worst = 0.0, worst_early = 0.0, xw_min = xw[0];
    for (size_t i = 0; i < fx_n(&f); i++)
        xw_min = fmin(xw_min, xw[i]);
    for (size_t j = 0; j < sizeof ref / sizeof ref[0]; j++) {
        size_t i = (size_t)ref[j].k;
        ENSURE_NEAR(t[i], ref[j].t, 1e-5);
        double e = fabs(y[i] / ref[j].y - 1.0);
        worst = fmax(worst, e);
        if (ref[j].t <= 3.0)
            worst_early = fmax(worst_early, e);
        ENSURE(e <= 0.01);
    }
    fprintf(stderr,
            "figure: bouncing ball vs Hopsan: worst relative deviation %.3g over 20 s, %.3g in "
            "the first 3 s; first bounce sample %.7g m (Hopsan %.7g m); wall min x %g m\n",
            worst, worst_early, y[162], 2.127729e-02, xw_min);
    ENSURE(worst_early <= 1e-4);
    ENSURE(worst <= 1e-5);
    ENSURE(xw_min >= 0.0);
    fx_close(&f);
    return 0;
}

/* force_source(F = 300 N) -> lever(L_1 = 1 m, L_2 from a step 2 m -> 1 m at 0.5 s, m = 1 kg,
 * B = 200) -> spring(1e5 N/m) -> fixed_position. Static balance of a lever with motion ratio
 * w = (L_1 + L_2)/L_1: the output force is F/w (100 N at w = 3, then 150 N at w = 2), the
 * spring compression F/(w k), and x1 = -x2/w. */
static int test_lever_force(void)
{
    fx f;
    ENSURE(fx_open(&f, "lever_force") == 0);
    fx_addn(&f, "mechanic.force_source", "push");
    fx_addn(&f, "mechanic.lever", "lever");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.fixed_position", "wall");
    fx_addn(&f, "signal.step", "arm");
    fx_setn(&f, "push", "F", "300 N");
    fx_setn(&f, "lever", "L_1", "1 m");
    fx_setn(&f, "lever", "m", "1 kg");
    fx_setn(&f, "lever", "B", "200");
    fx_setn(&f, "spring", "k", "1e5");
    fx_setn(&f, "arm", "y_0", "2");
    fx_setn(&f, "arm", "y_A", "-1");
    fx_setn(&f, "arm", "t_step", "0.5");
    fx_con(&f, "arm.out", "lever.L_2");
    fx_con(&f, "push.P1", "lever.P1");
    fx_con(&f, "lever.P2", "spring.P1");
    fx_con(&f, "spring.P2", "wall.P1");
    fx_sim(&f, 0.0, 1.0, 1e-5, 1001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *F2 = fx_var(&f, "lever.P2.F"), *F1 = fx_var(&f, "lever.P1.F");
    const double *x2 = fx_var(&f, "lever.P2.x"), *x1 = fx_var(&f, "lever.P1.x");
    ENSURE(F2 && F1 && x2 && x1);
    static const double when[2] = {0.499, 1.0}, w[2] = {3.0, 2.0};
    for (int j = 0; j < 2; j++) {
        size_t i = sample_at(&f, when[j]);
        fprintf(stderr,
                "figure: lever w = %g: F2 = %.9g N (%.6f x F1/w), x2 = %.6g m (%.6f x "
                "F1/(w k)), x2/x1 = %.9g, F1 = %g N\n",
                w[j], F2[i], F2[i] / (300.0 / w[j]), x2[i], x2[i] / (300.0 / (w[j] * 1e5)),
                x2[i] / x1[i], F1[i]);
        ENSURE_REL(F2[i], 300.0 / w[j], 1e-3);
        ENSURE_REL(x2[i], 300.0 / (w[j] * 1e5), 1e-3);
        ENSURE_REL(x2[i] / x1[i], -w[j], 1e-12);
        ENSURE(F1[i] == 300.0);
    }
    fx_close(&f);
    return 0;
}

/* velocity_transformer(v = 0.1 m/s) -> spring(1e6 N/m) -> lever(L_1 = 1, L_2 = 2: w = 3,
 * m = 1 kg, B = 100) -> force_source(0). In steady motion the output end moves at w*v = 0.3
 * m/s, the input end at -v (into the spring as the source pushes it), and the input force is
 * w*(B*w*v) = w^2 B v = 90 N (power in = power dissipated, F1*v = B*(w v)^2). */
static int test_lever_velocity(void)
{
    fx f;
    ENSURE(fx_open(&f, "lever_velocity") == 0);
    fx_addn(&f, "mechanic.velocity_transformer", "drive");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.lever", "lever");
    fx_addn(&f, "mechanic.force_source", "free");
    fx_setn(&f, "drive", "v", "0.1");
    fx_setn(&f, "spring", "k", "1e6");
    fx_setn(&f, "lever", "L_1", "1");
    fx_setn(&f, "lever", "L_2", "2");
    fx_setn(&f, "lever", "m", "1");
    fx_setn(&f, "lever", "B", "100");
    fx_setn(&f, "free", "F", "0");
    fx_con(&f, "drive.Pm1", "spring.P1");
    fx_con(&f, "spring.P2", "lever.P1");
    fx_con(&f, "lever.P2", "free.P1");
    fx_sim(&f, 0.0, 0.5, 1e-5, 50001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *v2 = fx_var(&f, "lever.P2.v"), *v1 = fx_var(&f, "lever.P1.v");
    const double *F1 = fx_var(&f, "lever.P1.F"), *Fd = fx_var(&f, "drive.Pm1.F");
    const double *x1 = fx_var(&f, "lever.P1.x"), *x2 = fx_var(&f, "lever.P2.x");
    ENSURE(v2 && v1 && F1 && Fd && x1 && x2);
    fprintf(stderr,
            "figure: lever velocity: v2 = %.9g m/s (%.6f x w v), v1 = %.9g m/s, F1 = %.9g N "
            "(%.6f x w^2 B v, mean of two steps), drive force %.9g N, x2/x1 = %.9g\n",
            LAST(&f, v2), LAST(&f, v2) / 0.3, LAST(&f, v1), LAST2(&f, F1),
            LAST2(&f, F1) / 90.0, LAST2(&f, Fd), LAST(&f, x2) / LAST(&f, x1));
    ENSURE_REL(LAST(&f, v2), 0.3, 1e-4);
    ENSURE_REL(LAST(&f, v1), -0.1, 1e-4);
    ENSURE_REL(LAST2(&f, F1), 90.0, 1e-3);
    ENSURE_REL(LAST2(&f, Fd), 90.0, 1e-3);
    ENSURE_REL(LAST(&f, x2) / LAST(&f, x1), -3.0, 1e-12);
    fx_close(&f);
    return 0;
}

/* velocity_transformer(v = 0.2 m/s, x = 5 mm) -> spring(1e4 N/m) -> fixed_position: the
 * node carries v exactly, x = x0 + v t (trapezoidal integration of a constant is exact), the
 * spring force k*v*t (its compression from the source's travel), me = m_e. */
static int test_vt_spring(void)
{
    fx f;
    ENSURE(fx_open(&f, "vt_spring") == 0);
    fx_addn(&f, "mechanic.velocity_transformer", "drive");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.fixed_position", "wall");
    fx_setn(&f, "drive", "v", "0.2 m/s");
    fx_setn(&f, "drive", "x", "5 mm");
    fx_setn(&f, "drive", "m_e", "3 kg");
    fx_setn(&f, "spring", "k", "1e4");
    fx_con(&f, "drive.Pm1", "spring.P1");
    fx_con(&f, "spring.P2", "wall.P1");
    fx_log(&f, "drive.Pm1.v");
    fx_log(&f, "drive.Pm1.x");
    fx_log(&f, "drive.Pm1.F");
    fx_log(&f, "drive.Pm1.me");
    fx_sim(&f, 0.0, 0.5, 1e-4, 501);
    ENSURE_OK(fx_run(&f), f.d);
    const double *v = fx_var(&f, "drive.Pm1.v"), *x = fx_var(&f, "drive.Pm1.x");
    const double *F = fx_var(&f, "drive.Pm1.F"), *me = fx_var(&f, "drive.Pm1.me");
    const double *t = fx_time(&f);
    ENSURE(v && x && F && me);
    double xerr = 0.0;
    for (size_t i = 0; i < fx_n(&f); i++) {
        ENSURE(v[i] == 0.2 && me[i] == 3.0);
        xerr = fmax(xerr, fabs(x[i] - (0.005 + 0.2 * t[i])));
    }
    double tend = t[fx_n(&f) - 1];
    fprintf(stderr,
            "figure: velocity source: v = %g m/s at every sample, max |x - (x0 + v t)| = %.3g m, "
            "F(%.2g s) = %.9g N (%.6f x k v t)\n",
            v[1], xerr, tend, LAST(&f, F), LAST(&f, F) / (1e4 * 0.2 * tend));
    ENSURE(xerr <= 1e-12);
    ENSURE_REL(LAST(&f, F), 1e4 * 0.2 * tend, 1e-3);
    fx_close(&f);
    return 0;
}

/* v from a signal (sine, 5 Hz, 0.1 m/s amplitude) into a velocity_transformer on a spring:
 * the node follows the signal exactly, and x integrates it, x = A/(2 pi f)(1 - cos 2 pi f t),
 * within 1e-4 of the swing (trapezoidal error ~ (2 pi f dt)^2/12). */
static int test_vt_sine(void)
{
    fx f;
    ENSURE(fx_open(&f, "vt_sine") == 0);
    fx_addn(&f, "mechanic.velocity_transformer", "drive");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.fixed_position", "wall");
    fx_addn(&f, "signal.sine", "sig");
    fx_setn(&f, "sig", "f", "5");
    fx_setn(&f, "sig", "y_A", "0.1");
    fx_setn(&f, "spring", "k", "1e4");
    fx_con(&f, "sig.out", "drive.v");
    fx_con(&f, "drive.Pm1", "spring.P1");
    fx_con(&f, "spring.P2", "wall.P1");
    fx_log(&f, "drive.Pm1.v");
    fx_log(&f, "drive.Pm1.x");
    fx_log(&f, "sig.out");
    fx_sim(&f, 0.0, 0.4, 1e-4, 4001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *v = fx_var(&f, "drive.Pm1.v"), *x = fx_var(&f, "drive.Pm1.x");
    const double *s = fx_var(&f, "sig.out"), *t = fx_time(&f);
    ENSURE(v && x && s);
    const double A = 0.1, w = 2.0 * PI * 5.0, swing = 2.0 * A / w;
    double xerr = 0.0, verr = 0.0;
    for (size_t i = 0; i < fx_n(&f); i++) {
        verr = fmax(verr, fabs(v[i] - s[i]));
        xerr = fmax(xerr, fabs(x[i] - A / w * (1.0 - cos(w * t[i]))));
    }
    fprintf(stderr,
            "figure: sine velocity: max |v - signal| = %g, max |x - A/w (1 - cos w t)| = %.3g m "
            "(%.3g of the swing %.4g m)\n",
            verr, xerr, xerr / swing, swing);
    ENSURE(verr == 0.0);
    ENSURE(xerr <= 1e-4 * swing);
    fx_close(&f);
    return 0;
}

/* With the x input connected the node takes x from it (not the integral of v), and init warns
 * that the kinematic relation is the user's. */
static int test_vt_position_input(void)
{
    fx f;
    ENSURE(fx_open(&f, "vt_position_input") == 0);
    fx_addn(&f, "mechanic.velocity_transformer", "drive");
    fx_addn(&f, "mechanic.spring", "spring");
    fx_addn(&f, "mechanic.fixed_position", "wall");
    fx_addn(&f, "signal.ramp", "pos");
    fx_setn(&f, "pos", "y_0", "0.01");
    fx_setn(&f, "pos", "y_A", "0.02");
    fx_setn(&f, "pos", "t_start", "0");
    fx_setn(&f, "pos", "t_end", "0.1");
    fx_setn(&f, "drive", "v", "7");
    fx_con(&f, "pos.out", "drive.x");
    fx_con(&f, "drive.Pm1", "spring.P1");
    fx_con(&f, "spring.P2", "wall.P1");
    fx_log(&f, "drive.Pm1.x");
    fx_log(&f, "drive.Pm1.v");
    fx_log(&f, "pos.out");
    fx_sim(&f, 0.0, 0.2, 1e-4, 201);
    ENSURE_OK(fx_run(&f), f.d);
    const double *x = fx_var(&f, "drive.Pm1.x"), *v = fx_var(&f, "drive.Pm1.v");
    const double *p = fx_var(&f, "pos.out");
    ENSURE(x && v && p);
    double xerr = 0.0;
    for (size_t i = 0; i < fx_n(&f); i++) {
        xerr = fmax(xerr, fabs(x[i] - p[i]));
        ENSURE(v[i] == 7.0);
    }
    fprintf(stderr, "figure: position input: max |x - input| = %g m, final x = %g m; warned: %d\n",
            xerr, LAST(&f, x), tk_diag_has(f.d, "kinematic"));
    ENSURE(xerr == 0.0);
    ENSURE_NEAR(LAST(&f, x), 0.03, 1e-12);
    ENSURE(tk_diag_has(f.d, "kinematic"));
    fx_close(&f);
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"friction_slide", test_friction_slide},
    {"friction_hold", test_friction_hold},
    {"friction_scale", test_friction_scale},
    {"friction_feedback", test_friction_feedback},
    {"friction_limit", test_friction_limit},
    {"friction_range", test_friction_range},
    {"stick_slip", test_stick_slip},
    {"wall_stop", test_wall_stop},
    {"wall_bouncing_ball", test_wall_bouncing_ball},
    {"lever_force", test_lever_force},
    {"lever_velocity", test_lever_velocity},
    {"vt_spring", test_vt_spring},
    {"vt_sine", test_vt_sine},
    {"vt_position_input", test_vt_position_input},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
