/* hoplite tests — the signal blocks of the component library (components/signal/):
 * saturation, dead zone, rate limiter, filters, transfer function, hysteresis, PID,
 * compare, switch, triple route, lookup, min/max/abs, soft step and pulse wave.
 *
 * Each test builds a model in C (tests/components/fixture.h), runs it, and checks the
 * logged results against figures computed here independently of the component code: hand
 * values at chosen samples, closed forms of the discrete (Tustin) recursions, and the
 * continuous responses within 1 %. Time steps are powers of two (dt = 2^-10 s) so each
 * step time is exactly k*dt; runs log every step. Each test prints the figures it saw.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fixture.h"

static const double DT = 1.0 / 1024.0;
static const double PI = 3.14159265358979323846;

/* Simulation from start to stop with dt = DT, every step logged. */
static void sim(fx *f, double start, double stop)
{
    fx_sim(f, start, stop, DT, (long)floor((stop - start) / DT + 0.5) + 1);
}

/* Sample index of time t in a run that starts at t0. */
static size_t at(double t0, double t)
{
    return (size_t)floor((t - t0) / DT + 0.5);
}

/* A triangle wave, amplitude 1, period 1 s, rising from 0 at t = 0 (slope 4/s), made with
 * signal.time -> signal.lookup; the test checks the wave it logs against the formula. */
static const char *TRIANGLE = "0:0, 0.25:1, 0.75:-1, 1.25:1, 1.75:-1, 2:0";

static double triangle(double t)
{
    double p = t - floor(t);
    return p < 0.25 ? 4.0 * p : p < 0.75 ? 2.0 - 4.0 * p : 4.0 * p - 4.0;
}

static void add_triangle(fx *f, const char *name)
{
    char tn[64];
    snprintf(tn, sizeof tn, "%s_t", name);
    fx_addn(f, "signal.time", tn);
    fx_addn(f, "signal.lookup", name);
    fx_setn(f, name, "text", TRIANGLE);
    char a[80], b[80];
    snprintf(a, sizeof a, "%s.out", tn);
    snprintf(b, sizeof b, "%s.in", name);
    fx_con(f, a, b);
}

/* A ramp u = 4*t - 2 from signal.time, gain and add (in2 of the adder is a constant). */
static void add_ramp(fx *f)
{
    fx_addn(f, "signal.time", "t");
    fx_addn(f, "signal.gain", "g");
    fx_setn(f, "g", "k", "4");
    fx_addn(f, "signal.constant", "c");
    fx_setn(f, "c", "y", "-2");
    fx_addn(f, "signal.add", "u");
    fx_con(f, "t.out", "g.in");
    fx_con(f, "g.out", "u.in1");
    fx_con(f, "c.out", "u.in2");
}

/* ------------------------------------------------------------------ types ------------ */

/* fixture.h's fx_check_type, extended to the parameter kinds these blocks use: a unit of
 * HL_UNIT_ANY is not looked up, and a text parameter's NaN default is not range-checked
 * (its default is def_text). Prints what differs; 0 when the table is as listed. */
static int check_type(const hl_registry *r, const char *name, const char *ports,
                      const char *params)
{
    const hl_type *t = hl_registry_find(r, name);
    if (!t) {
        fprintf(stderr, "type %s not registered\n", name);
        return 1;
    }
    int bad = 0;
    if (t->kind != HL_KIND_S || !t->summary || !*t->summary || !t->equations ||
        !*t->equations || !t->init || !t->step) {
        fprintf(stderr, "%s: kind, summary, equations or functions wrong\n", name);
        bad = 1;
    }
    char list[256] = "";
    size_t k = 0;
    for (int i = 0; i < t->nports && k < sizeof list; i++)
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? "," : "", t->ports[i].name);
    if (strcmp(list, ports) != 0) {
        fprintf(stderr, "%s: ports '%s', expected '%s'\n", name, list, ports);
        bad = 1;
    }
    k = 0;
    list[0] = '\0';
    for (int i = 0; i < t->nparams && k < sizeof list; i++) {
        const hl_param_def *p = &t->params[i];
        k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? "," : "", p->name);
        const int text = (p->flags & HL_PAR_TEXT) != 0;
        if (!p->unit || !p->summary || !*p->summary) {
            fprintf(stderr, "%s.%s: unit or summary missing\n", name, p->name);
            bad = 1;
        } else if (!text && *p->unit && strcmp(p->unit, HL_UNIT_ANY) != 0 &&
                   hl_registry_units_compatible(r, p->unit, p->unit) != 1) {
            fprintf(stderr, "%s.%s: unit '%s' unknown\n", name, p->name, p->unit);
            bad = 1;
        }
        if (text ? p->def_text == NULL : !(p->def >= p->min && p->def <= p->max)) {
            fprintf(stderr, "%s.%s: default outside its range\n", name, p->name);
            bad = 1;
        }
    }
    if (strcmp(list, params) != 0) {
        fprintf(stderr, "%s: parameters '%s', expected '%s'\n", name, list, params);
        bad = 1;
    }
    return bad;
}

static int test_types(void)
{
    fx f;
    ENSURE(fx_open(&f, "types") == 0);
    int bad = 0;
    bad += check_type(f.r, "signal.saturation", "in,out", "y_upper,y_lower");
    bad += check_type(f.r, "signal.dead_zone", "in,out", "u_dstart,u_dend");
    bad += check_type(f.r, "signal.rate_limiter", "in,out", "c_up,c_down");
    bad += check_type(f.r, "signal.low_pass", "in,out", "omega,y_min,y_max");
    bad += check_type(f.r, "signal.low_pass_2", "in,out",
                         "omega,delta,y_min,y_max");
    bad += check_type(f.r, "signal.high_pass", "in,out", "omega,y_min,y_max");
    bad += check_type(f.r, "signal.transfer_function", "in,out",
                         "a_1,a_0,b_1,b_0");
    bad += check_type(f.r, "signal.hysteresis", "in,out", "y_h");
    bad += check_type(f.r, "signal.pid", "yref,y,dy,u,Ierr,uI",
                         "Kp,KI,Kd,umin,umax");
    bad += check_type(f.r, "signal.compare", "in,out", "x_limit,x_h,y_on,y_off");
    bad += check_type(f.r, "signal.switch", "in1,in2,ctrl,out", "x_limit");
    bad += check_type(f.r, "signal.lookup", "in,out",
                         "filename,text,inid,outid,numlineskip");
    bad += check_type(f.r, "signal.min", "in1,in2,out", "");
    bad += check_type(f.r, "signal.max", "in1,in2,out", "");
    bad += check_type(f.r, "signal.abs", "in,out", "");
    bad += check_type(f.r, "signal.soft_step", "out", "t_start,t_end,y_0,y_A");
    bad += check_type(f.r, "signal.pulse_wave", "out", "y_0,y_A,t_start,dT,D");
    bad += check_type(f.r, "signal.triple_route", "in1,in2,in3,route,out", "limit12,limit23");
    fx_close(&f);
    fprintf(stderr, "types: 18 tables checked, %d differ\n", bad);
    ENSURE(bad == 0);
    return 0;
}

/* ------------------------------------------------------------------ saturation ------- */

/* u = 4t - 2 through saturation [-0.5, 1.5]; a second one with y_upper connected to the
 * time signal gives min(u, t) above -1. */
static int test_saturation(void)
{
    fx f;
    ENSURE(fx_open(&f, "saturation") == 0);
    add_ramp(&f);
    fx_addn(&f, "signal.saturation", "s");
    fx_setn(&f, "s", "y_upper", "1.5");
    fx_setn(&f, "s", "y_lower", "-0.5");
    fx_addn(&f, "signal.saturation", "s2");
    fx_con(&f, "u.out", "s.in");
    fx_con(&f, "u.out", "s2.in");
    fx_con(&f, "t.out", "s2.y_upper");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *u = fx_var(&f, "u.out"), *s = fx_var(&f, "s.out"), *s2 = fx_var(&f, "s2.out");
    ENSURE(u && s && s2);
    /* hand values: u = -2, -1, 0, 1.25, 2 at t = 0, 0.25, 0.5, 0.8125, 1 */
    ENSURE_NEAR(s[at(0, 0.0)], -0.5, 1e-15);
    ENSURE_NEAR(s[at(0, 0.25)], -0.5, 1e-15);
    ENSURE_NEAR(s[at(0, 0.5)], 0.0, 1e-15);
    ENSURE_NEAR(s[at(0, 0.8125)], 1.25, 1e-15);
    ENSURE_NEAR(s[at(0, 1.0)], 1.5, 1e-15);
    /* y_upper = t: at t = 0.5, u = 0 < 0.5 -> 0; at t = 0.75, u = 1 > 0.75 -> 0.75 */
    ENSURE_NEAR(s2[at(0, 0.5)], 0.0, 1e-15);
    ENSURE_NEAR(s2[at(0, 0.75)], 0.75, 1e-15);
    ENSURE_NEAR(s2[at(0, 0.0)], -1.0, 1e-15);
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ref = fmin(fmax(4.0 * t[i] - 2.0, -0.5), 1.5);
        worst = fmax(worst, fabs(s[i] - ref));
    }
    fprintf(stderr, "saturation: out at u=-2,-1,0,1.25,2: %g %g %g %g %g; max error %g "
                    "over %zu samples; y_upper=t gives %g at t=0.75\n",
            s[0], s[at(0, 0.25)], s[at(0, 0.5)], s[at(0, 0.8125)], s[n - 1], worst, n,
            s2[at(0, 0.75)]);
    fx_close(&f);
    ENSURE(worst <= 1e-15);
    return 0;
}

/* ------------------------------------------------------------------ dead zone -------- */

static int test_dead_zone(void)
{
    fx f;
    ENSURE(fx_open(&f, "dead_zone") == 0);
    add_ramp(&f);
    fx_addn(&f, "signal.dead_zone", "d");
    fx_setn(&f, "d", "u_dstart", "-0.5");
    fx_setn(&f, "d", "u_dend", "1");
    fx_con(&f, "u.out", "d.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *d = fx_var(&f, "d.out");
    ENSURE(d);
    /* u = -2 -> -1.5; u = -0.5 (t = 0.375, the edge) -> 0; u = 0 -> 0; u = 1 -> 0;
     * u = 1.5 (t = 0.875) -> 0.5; u = 2 -> 1 */
    const double tt[] = {0.0, 0.25, 0.375, 0.5, 0.75, 0.875, 1.0};
    const double want[] = {-1.5, -0.5, 0.0, 0.0, 0.0, 0.5, 1.0};
    for (int k = 0; k < 7; k++)
        ENSURE_NEAR(d[at(0, tt[k])], want[k], 1e-15);
    fprintf(stderr, "dead_zone: out at u=-2,-1,-0.5,0,1,1.5,2: %g %g %g %g %g %g %g\n",
            d[at(0, 0.0)], d[at(0, 0.25)], d[at(0, 0.375)], d[at(0, 0.5)], d[at(0, 0.75)],
            d[at(0, 0.875)], d[at(0, 1.0)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ rate limiter ----- */

/* A pulse 0 -> 1 -> 0; c_up = 4/s, c_down = -2/s (Hopsan's sign); a second limiter with
 * c_down = +2 must behave the same (magnitudes). */
static int test_rate_limiter(void)
{
    fx f;
    ENSURE(fx_open(&f, "rate_limiter") == 0);
    fx_addn(&f, "signal.pulse", "p");
    fx_setn(&f, "p", "y_A", "1");
    fx_setn(&f, "p", "t_start", "0.125");
    fx_setn(&f, "p", "t_end", "0.875");
    fx_addn(&f, "signal.rate_limiter", "r");
    fx_setn(&f, "r", "c_up", "4");
    fx_setn(&f, "r", "c_down", "-2");
    fx_addn(&f, "signal.rate_limiter", "r2");
    fx_setn(&f, "r2", "c_up", "4");
    fx_setn(&f, "r2", "c_down", "2");
    fx_con(&f, "p.out", "r.in");
    fx_con(&f, "p.out", "r2.in");
    sim(&f, 0.0, 1.5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *in = fx_var(&f, "p.out"), *r = fx_var(&f, "r.out"),
                 *r2 = fx_var(&f, "r2.out");
    ENSURE(in && r && r2);
    size_t n = fx_n(&f), n0 = 0, n1 = 0;
    for (size_t i = 1; i < n; i++) {
        if (in[i] > 0.5 && in[i - 1] < 0.5)
            n0 = i;
        if (in[i] < 0.5 && in[i - 1] > 0.5)
            n1 = i;
    }
    ENSURE(n0 > 0 && n1 > n0);
    /* rise: out = 4*dt*(i - n0 + 1) up to 1 (256 steps); fall: 1 - 2*dt*(i - n1 + 1) */
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ref;
        if (i < n0)
            ref = 0.0;
        else if (i < n1)
            ref = fmin(1.0, 4.0 * DT * (double)(i - n0 + 1));
        else
            ref = fmax(0.0, 1.0 - 2.0 * DT * (double)(i - n1 + 1));
        worst = fmax(worst, fabs(r[i] - ref));
        ENSURE(r2[i] == r[i]);
    }
    double up = fx_slope(&f, r, (double)n0 * DT + 0.01, (double)n0 * DT + 0.2);
    double down = fx_slope(&f, r, (double)n1 * DT + 0.01, (double)n1 * DT + 0.45);
    fprintf(stderr, "rate_limiter: rise slope %.12g /s, fall slope %.12g /s, max error to "
                    "the hand ramp %g; out 0.25 s after the rise %g, 0.25 s after the fall "
                    "%g\n",
            up, down, worst, r[n0 + 255], r[n1 + 255]);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    ENSURE_REL(up, 4.0, 1e-9);
    ENSURE_REL(down, -2.0, 1e-9);
    return 0;
}

/* ------------------------------------------------------------------ low-pass --------- */

/* A constant input 1 from initialise and out starting at 0: u_{-1} = u = 1, so the Tustin
 * recursion y_n = (2*w*dt - (w*dt - 2)*y_{n-1})/(w*dt + 2) has the closed form
 * y_n = 1 - a^n, a = (2 - w*dt)/(2 + w*dt); and 1 - a^n is within 1 % of 1 - exp(-w*t). */
static int test_low_pass_step(void)
{
    fx f;
    ENSURE(fx_open(&f, "low_pass_step") == 0);
    fx_addn(&f, "signal.constant", "one");
    fx_setn(&f, "one", "y", "1");
    fx_addn(&f, "signal.low_pass", "lp");
    fx_setn(&f, "lp", "omega", "10 rad/s");
    fx_con(&f, "one.out", "lp.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "lp.out");
    ENSURE(y);
    const double w = 10.0, a = (2.0 - w * DT) / (2.0 + w * DT);
    size_t n = fx_n(&f);
    double worst_tustin = 0.0, worst_rel = 0.0;
    for (size_t i = 0; i < n; i++) {
        worst_tustin = fmax(worst_tustin, fabs(y[i] - (1.0 - pow(a, (double)i))));
        if (i > 0) {
            double ex = 1.0 - exp(-w * (double)i * DT);
            worst_rel = fmax(worst_rel, fabs(y[i] / ex - 1.0));
        }
    }
    /* the time constant: y(0.1 s) = 1 - a^102.4 ... at sample 102 (t = 0.0996 s) */
    fprintf(stderr, "low_pass_step: y(0.1 s) %.9f (1 - e^-1 = %.9f), y(1 s) %.9f; max "
                    "|y - (1 - a^n)| %g, max relative error to 1 - exp(-w t) %.3g %%\n",
            y[at(0, 0.1)], 1.0 - exp(-1.0), y[n - 1], worst_tustin, 100.0 * worst_rel);
    fx_close(&f);
    ENSURE(worst_tustin <= 1e-12);
    ENSURE(worst_rel <= 0.01);
    return 0;
}

/* y_max = 0.5 on a pulse: the output clamps at 0.5 and the clamped value is what the
 * recursion continues from after the pulse: y_n = 0.5*a^k exactly (input 0 again,
 * except for the first step after the fall whose previous input is 1). */
static int test_low_pass_limit(void)
{
    fx f;
    ENSURE(fx_open(&f, "low_pass_limit") == 0);
    fx_addn(&f, "signal.pulse", "p");
    fx_setn(&f, "p", "y_A", "1");
    fx_setn(&f, "p", "t_start", "0.25");
    fx_setn(&f, "p", "t_end", "0.75");
    fx_addn(&f, "signal.low_pass", "lp");
    fx_setn(&f, "lp", "omega", "10");
    fx_setn(&f, "lp", "y_max", "0.5");
    fx_setn(&f, "lp", "y_min", "-0.25");
    fx_con(&f, "p.out", "lp.in");
    sim(&f, 0.0, 1.5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *u = fx_var(&f, "p.out"), *y = fx_var(&f, "lp.out");
    ENSURE(u && y);
    size_t n = fx_n(&f), n1 = 0;
    double ymax = -1.0;
    for (size_t i = 1; i < n; i++) {
        ymax = fmax(ymax, y[i]);
        if (u[i] < 0.5 && u[i - 1] > 0.5)
            n1 = i;
    }
    ENSURE(n1 > 0);
    const double wdt = 10.0 * DT, a = (2.0 - wdt) / (2.0 + wdt);
    /* first step after the fall: u = 0, u_prev = 1, y_prev = 0.5 (clamped, stored) */
    const double y1 = (wdt * 1.0 + (2.0 - wdt) * 0.5) / (wdt + 2.0);
    double worst = 0.0;
    for (size_t i = n1; i < n; i++)
        worst = fmax(worst, fabs(y[i] - y1 * pow(a, (double)(i - n1))));
    fprintf(stderr, "low_pass_limit: max out %.17g (y_max 0.5), held at %g just before the "
                    "fall (%.17g), first value after %.12f (hand %.12f), max error of the decay %g\n",
            ymax, y[n1 - 1], y[n1 - 1], y[n1], y1, worst);
    const double held = y[n1 - 1];
    fx_close(&f);
    ENSURE(ymax == 0.5);
    ENSURE(held == 0.5);
    ENSURE(worst <= 1e-12);
    return 0;
}

/* ------------------------------------------------------------------ high-pass -------- */

/* A step 0 -> 1 at t = 0.25: y jumps to 2/(2 + w*dt) and then decays as a^k exactly,
 * within 1 % of the step height of exp(-w*(t - t_step)). */
static int test_high_pass_step(void)
{
    fx f;
    ENSURE(fx_open(&f, "high_pass_step") == 0);
    fx_addn(&f, "signal.step", "s");
    fx_setn(&f, "s", "t_step", "0.25");
    fx_addn(&f, "signal.high_pass", "hp");
    fx_setn(&f, "hp", "omega", "20");
    fx_con(&f, "s.out", "hp.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "hp.out");
    ENSURE(y);
    const double wdt = 20.0 * DT, a = (2.0 - wdt) / (2.0 + wdt);
    const size_t n0 = at(0, 0.25);
    size_t n = fx_n(&f);
    double worst = 0.0, worst_exp = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ref = i < n0 ? 0.0 : 2.0 / (2.0 + wdt) * pow(a, (double)(i - n0));
        worst = fmax(worst, fabs(y[i] - ref));
        if (i >= n0)
            worst_exp = fmax(worst_exp, fabs(y[i] - exp(-20.0 * (double)(i - n0) * DT)));
    }
    fprintf(stderr, "high_pass_step: jump %.9f (hand %.9f), y(t_step + 0.05 s) %.9f "
                    "(e^-1 %.9f); max error to the recursion %g, to exp %.3g of the step\n",
            y[n0], 2.0 / (2.0 + wdt), y[n0 + 51], exp(-20.0 * 51 * DT), worst, worst_exp);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    ENSURE(worst_exp <= 0.01);
    return 0;
}

/* ------------------------------------------------------------------ transfer function */

/* G = (0.5 s + 2)/(0.1 s + 1) with a step at 0.25 s: the discrete closed form
 * y = 2 + (y_0 - 2)*q^k, y_0 = cu1/cy1, q = -cy0/cy1, and the continuous step response
 * 2 + (5 - 2)*exp(-10 (t - t_step)) within 1 % after the first step. */
static int test_transfer_function(void)
{
    fx f;
    ENSURE(fx_open(&f, "transfer_function") == 0);
    fx_addn(&f, "signal.step", "s");
    fx_setn(&f, "s", "t_step", "0.25");
    fx_addn(&f, "signal.transfer_function", "tf");
    fx_setn(&f, "tf", "a_1", "0.5 s");
    fx_setn(&f, "tf", "a_0", "2");
    fx_setn(&f, "tf", "b_1", "100 ms");
    fx_setn(&f, "tf", "b_0", "1");
    fx_con(&f, "s.out", "tf.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "tf.out");
    ENSURE(y);
    const double cu1 = 2.0 * DT + 2.0 * 0.5, cy0 = DT - 0.2, cy1 = DT + 0.2;
    const double y0 = cu1 / cy1, q = -cy0 / cy1;
    const size_t n0 = at(0, 0.25);
    size_t n = fx_n(&f);
    double worst = 0.0, worst_rel = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ref = i < n0 ? 0.0 : 2.0 + (y0 - 2.0) * pow(q, (double)(i - n0));
        worst = fmax(worst, fabs(y[i] - ref));
        if (i > n0) {
            double c = 2.0 + 3.0 * exp(-10.0 * (double)(i - n0) * DT);
            worst_rel = fmax(worst_rel, fabs(y[i] / c - 1.0));
        }
    }
    fprintf(stderr, "transfer_function: jump %.9f (a_1/b_1 = 5, Tustin %.9f), final %.9f "
                    "(a_0/b_0 = 2); max error to the recursion %g, relative to the "
                    "continuous response %.3g %%\n",
            y[n0], y0, y[n - 1], worst, 100.0 * worst_rel);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    ENSURE(worst_rel <= 0.01);
    return 0;
}

/* ------------------------------------------------------------------ low-pass 2 ------- */

/* Critically damped (delta = 1), omega = 20 rad/s, a step at 0.25 s: against a recursion
 * written here from the Tustin coefficients and the continuous 1 - (1 + w t) e^{-w t}
 * within 1 % of the step; a second filter with y_max = 0.8 never exceeds 0.8. */
static int test_low_pass_2(void)
{
    fx f;
    ENSURE(fx_open(&f, "low_pass_2") == 0);
    fx_addn(&f, "signal.step", "s");
    fx_setn(&f, "s", "t_step", "0.25");
    fx_addn(&f, "signal.low_pass_2", "lp");
    fx_setn(&f, "lp", "omega", "20");
    fx_setn(&f, "lp", "delta", "1");
    fx_addn(&f, "signal.low_pass_2", "lim");
    fx_setn(&f, "lim", "omega", "20");
    fx_setn(&f, "lim", "y_max", "0.8");
    fx_con(&f, "s.out", "lp.in");
    fx_con(&f, "s.out", "lim.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *u = fx_var(&f, "s.out"), *y = fx_var(&f, "lp.out"),
                 *yl = fx_var(&f, "lim.out");
    ENSURE(u && y && yl);
    const double w = 20.0, T = DT;
    /* s = (2/T)(z-1)/(z+1): den (2/T)^2 (z-1)^2/w^2 + 2 (2/T)(z-1)(z+1)/w + (z+1)^2 */
    const double A = 4.0 / (T * T * w * w), B = 4.0 / (T * w);
    const double d0 = A + B + 1.0, d1 = 2.0 - 2.0 * A, d2 = A - B + 1.0;
    double y1 = 0.0, y2 = 0.0, u1 = 0.0, u2 = 0.0, worst = 0.0, worst_c = 0.0, ymax = 0.0;
    const size_t n0 = at(0, 0.25);
    size_t n = fx_n(&f);
    for (size_t i = 1; i < n; i++) {
        double yn = (u[i] + 2.0 * u1 + u2 - d1 * y1 - d2 * y2) / d0;
        worst = fmax(worst, fabs(y[i] - yn));
        y2 = y1;
        y1 = yn;
        u2 = u1;
        u1 = u[i];
        if (i >= n0) {
            double tt = (double)(i - n0) * DT + 0.5 * DT; /* Tustin's half-step lag */
            worst_c = fmax(worst_c, fabs(y[i] - (1.0 - (1.0 + w * tt) * exp(-w * tt))));
        }
        ymax = fmax(ymax, yl[i]);
    }
    fprintf(stderr, "low_pass_2: y(t_step + 0.1 s) %.9f (continuous %.9f), final %.9f; max "
                    "error to the recursion %g, to the continuous response %.3g of the "
                    "step; limited filter max %.17g\n",
            y[n0 + 102], 1.0 - 3.0 * exp(-2.0), y[n - 1], worst, worst_c, ymax);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    ENSURE(worst_c <= 0.01);
    ENSURE(ymax == 0.8);
    return 0;
}

/* ------------------------------------------------------------------ hysteresis ------- */

/* y_h = 0.4 on the triangle wave: the output lags 0.2 behind the input while it moves,
 * and stays put for 0.4 of input travel after each reversal. */
static int test_hysteresis(void)
{
    fx f;
    ENSURE(fx_open(&f, "hysteresis") == 0);
    add_triangle(&f, "tri");
    fx_addn(&f, "signal.hysteresis", "h");
    fx_setn(&f, "h", "y_h", "0.4");
    fx_con(&f, "tri.out", "h.in");
    sim(&f, 0.0, 1.5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *in = fx_var(&f, "tri.out"), *h = fx_var(&f, "h.out");
    ENSURE(in && h);
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    double wave = 0.0;
    for (size_t i = 0; i < n; i++)
        wave = fmax(wave, fabs(in[i] - triangle(t[i])));
    ENSURE(wave <= 1e-12);
    /* hand values: (t, in, out) */
    const double tab[][3] = {
        {0.03125, 0.125, 0.0},  /* inside the band from the start */
        {0.125, 0.5, 0.3},      /* rising: in - 0.2 */
        {0.25, 1.0, 0.8},       /* peak */
        {0.3125, 0.75, 0.8},    /* after the reversal: held */
        {0.4375, 0.25, 0.45},   /* falling: in + 0.2 */
        {0.75, -1.0, -0.8},     /* trough */
        {0.8125, -0.75, -0.8},  /* held */
        {1.0, 0.0, -0.2},       /* rising again */
    };
    for (int k = 0; k < 8; k++) {
        size_t i = at(0, tab[k][0]);
        ENSURE_NEAR(in[i], tab[k][1], 1e-12);
        ENSURE_NEAR(h[i], tab[k][2], 1e-12);
    }
    fprintf(stderr, "hysteresis: out at t = 0.03125, 0.125, 0.25, 0.3125, 0.4375, 0.75, "
                    "0.8125, 1: %g %g %g %g %g %g %g %g\n",
            h[at(0, 0.03125)], h[at(0, 0.125)], h[at(0, 0.25)], h[at(0, 0.3125)],
            h[at(0, 0.4375)], h[at(0, 0.75)], h[at(0, 0.8125)], h[at(0, 1.0)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ PID -------------- */

/* yref = t (a ramp), y = 0, dy = 0.1: e = t and the trapezoidal integral of a linear
 * error is exact, so u = Kp*t + KI*t^2/2 - Kd*0.1 at every sample. */
static int test_pid_ramp(void)
{
    fx f;
    ENSURE(fx_open(&f, "pid_ramp") == 0);
    fx_addn(&f, "signal.time", "t");
    fx_addn(&f, "signal.constant", "zero");
    fx_setn(&f, "zero", "y", "0");
    fx_addn(&f, "signal.constant", "dy");
    fx_setn(&f, "dy", "y", "0.1");
    fx_addn(&f, "signal.pid", "pid");
    fx_setn(&f, "pid", "Kp", "2");
    fx_setn(&f, "pid", "KI", "3");
    fx_setn(&f, "pid", "Kd", "0.5");
    fx_setn(&f, "pid", "umin", "-100");
    fx_setn(&f, "pid", "umax", "100");
    fx_con(&f, "t.out", "pid.yref");
    fx_con(&f, "zero.out", "pid.y");
    fx_con(&f, "dy.out", "pid.dy");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *u = fx_var(&f, "pid.u"), *ui = fx_var(&f, "pid.uI"),
                 *ie = fx_var(&f, "pid.Ierr");
    ENSURE(u && ui && ie);
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    double worst = 0.0;
    for (size_t i = 1; i < n; i++) {
        worst = fmax(worst, fabs(u[i] - (2.0 * t[i] + 1.5 * t[i] * t[i] - 0.05)));
        worst = fmax(worst, fabs(ui[i] - 1.5 * t[i] * t[i]));
        worst = fmax(worst, fabs(ie[i] - t[i]));
    }
    /* hand: u(0.5) = 1 + 0.375 - 0.05 = 1.325, u(1) = 2 + 1.5 - 0.05 = 3.45 */
    ENSURE_NEAR(u[at(0, 0.5)], 1.325, 1e-12);
    ENSURE_NEAR(u[n - 1], 3.45, 1e-12);
    fprintf(stderr, "pid_ramp: u(0.5) %.15g (hand 1.325), u(1) %.15g (hand 3.45), uI(1) "
                    "%.15g (1.5); max error %g\n",
            u[at(0, 0.5)], u[n - 1], ui[n - 1], worst);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    return 0;
}

/* Anti-windup: e = 1 (Kp = 0.5, KI = 1, umax = 1, h = KI*dt/2 = dt/2). Unsaturated,
 * uI_n = (n - 1/2)*dt and u = 0.5 + uI. In step 513 (the first with 0.5 + uI >= 1) Hopsan's
 * two Newton steps give, by hand: the first the unsaturated solution uI = 512.5*dt, the
 * second (weight 0.67, now at the limit) Ierr = 0.33 (+ 0.67e-9), uI = 511.5*dt + 1.33*h and
 * u = 1 + 0.33*h, one step above the limit; from step 514 Ierr = 1e-9 and the integral holds
 * at uI = 511.5*dt + 1.66*h = 512.33*dt (creeping by 2e-9*h a step) instead of winding up
 * to 2. When the error flips to -1 at t = 2 the output leaves the limit at once:
 * u = -(t - 2) + 511.83*dt - 0.5. */
static int test_pid_windup(void)
{
    fx f;
    ENSURE(fx_open(&f, "pid_windup") == 0);
    fx_addn(&f, "signal.step", "ref");
    fx_setn(&f, "ref", "y_0", "1");
    fx_setn(&f, "ref", "y_A", "-2");
    fx_setn(&f, "ref", "t_step", "2");
    fx_addn(&f, "signal.constant", "zero");
    fx_setn(&f, "zero", "y", "0");
    fx_addn(&f, "signal.pid", "pid");
    fx_setn(&f, "pid", "Kp", "0.5");
    fx_setn(&f, "pid", "KI", "1");
    fx_setn(&f, "pid", "Kd", "0");
    fx_con(&f, "ref.out", "pid.yref");
    fx_con(&f, "zero.out", "pid.y");
    sim(&f, 0.0, 2.5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *u = fx_var(&f, "pid.u"), *ui = fx_var(&f, "pid.uI");
    const double *ie = fx_var(&f, "pid.Ierr");
    ENSURE(u && ui && ie);
    const double h = 0.5 * DT, hold = 512.33 * DT;
    ENSURE_NEAR(u[at(0, 0.25)], 0.5 + 0.25 - 0.5 * DT, 1e-12);
    ENSURE_NEAR(u[512], 0.5 + 511.5 * DT, 1e-12); /* last unsaturated step */
    ENSURE_NEAR(ie[513], 0.33, 1e-8);              /* the entry step */
    ENSURE_NEAR(ui[513], 511.5 * DT + 1.33 * h, 1e-8);
    ENSURE_NEAR(u[513], 1.0 + 0.33 * h, 1e-8);
    ENSURE_NEAR(u[at(0, 1.0)], 1.0, 1e-15);
    double held_min = 1e9, held_max = -1e9;
    for (size_t i = at(0, 0.6); i < at(0, 2.0); i++) {
        held_min = fmin(held_min, ui[i]);
        held_max = fmax(held_max, ui[i]);
    }
    ENSURE_NEAR(held_min, hold, 1e-8);
    ENSURE_NEAR(held_max, hold, 1e-8);
    ENSURE_NEAR(u[at(0, 2.0)], 511.83 * DT - 0.5, 1e-8);
    ENSURE_NEAR(u[at(0, 2.25)], 511.83 * DT - 0.5 - 0.25, 1e-8);
    fprintf(stderr, "pid_windup: u(0.25) %.12g, entry step: Ierr %.12g u %.12g, u(1) %g, uI "
                    "held in [%.12g, %.12g] (hand 512.33*dt = %.12g) over 0.6..2 s, u(2) "
                    "%.9g (hand %.9g), u(2.25) %.12g\n",
            u[at(0, 0.25)], ie[513], u[513], u[at(0, 1.0)], held_min, held_max, hold,
            u[at(0, 2.0)], 511.83 * DT - 0.5, u[at(0, 2.25)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ compare ---------- */

/* On the triangle wave: x_limit = 0 without a band is in > 0; with x_h = 0.4 it turns on
 * above 0.2 and off at or below -0.2; levels 3 (on) and -1 (off). */
static int test_compare(void)
{
    fx f;
    ENSURE(fx_open(&f, "compare") == 0);
    add_triangle(&f, "tri");
    fx_addn(&f, "signal.compare", "gt");
    fx_addn(&f, "signal.compare", "sch");
    fx_setn(&f, "sch", "x_h", "0.4");
    fx_setn(&f, "sch", "y_on", "3");
    fx_setn(&f, "sch", "y_off", "-1");
    fx_con(&f, "tri.out", "gt.in");
    fx_con(&f, "tri.out", "sch.in");
    sim(&f, 0.0, 1.5);
    ENSURE_OK(fx_run(&f), f.d);
    const double *in = fx_var(&f, "tri.out"), *gt = fx_var(&f, "gt.out"),
                 *sc = fx_var(&f, "sch.out");
    ENSURE(in && gt && sc);
    size_t n = fx_n(&f);
    for (size_t i = 0; i < n; i++)
        ENSURE(gt[i] == (in[i] > 0.0 ? 1.0 : 0.0));
    const double tab[][2] = {
        {0.0, -1.0},    {0.03125, -1.0}, /* in 0.125: not yet above 0.2 */
        {0.0625, 3.0},                   /* in 0.25 */
        {0.5, 3.0},                      /* in 0: still on */
        {0.53125, 3.0},                  /* in -0.125 */
        {0.5625, -1.0},                  /* in -0.25 */
        {1.0, -1.0},                     /* in 0, rising: still off */
        {1.0625, 3.0},                   /* in 0.25 */
    };
    for (int k = 0; k < 8; k++)
        ENSURE_NEAR(sc[at(0, tab[k][0])], tab[k][1], 0.0);
    fprintf(stderr, "compare: in > 0 matched at all %zu samples; with x_h = 0.4 out at "
                    "t = 0, 0.03125, 0.0625, 0.5, 0.53125, 0.5625, 1, 1.0625: %g %g %g %g %g "
                    "%g %g %g\n",
            n, sc[0], sc[at(0, 0.03125)], sc[at(0, 0.0625)], sc[at(0, 0.5)],
            sc[at(0, 0.53125)], sc[at(0, 0.5625)], sc[at(0, 1.0)], sc[at(0, 1.0625)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ switch ----------- */

static int test_switch(void)
{
    fx f;
    ENSURE(fx_open(&f, "switch") == 0);
    fx_addn(&f, "signal.time", "t");
    fx_addn(&f, "signal.constant", "five");
    fx_setn(&f, "five", "y", "5");
    fx_addn(&f, "signal.step", "ctrl");
    fx_setn(&f, "ctrl", "t_step", "0.5");
    fx_addn(&f, "signal.switch", "sw");
    fx_con(&f, "t.out", "sw.in1");
    fx_con(&f, "five.out", "sw.in2");
    fx_con(&f, "ctrl.out", "sw.ctrl");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *o = fx_var(&f, "sw.out");
    ENSURE(o);
    ENSURE_NEAR(o[0], 5.0, 0.0);
    ENSURE_NEAR(o[at(0, 0.25)], 5.0, 0.0);
    ENSURE_NEAR(o[at(0, 0.5) - 1], 5.0, 0.0);
    ENSURE_NEAR(o[at(0, 0.5)], 0.5, 1e-15);
    ENSURE_NEAR(o[at(0, 0.75)], 0.75, 1e-15);
    fprintf(stderr, "switch: out at t = 0, 0.25, 0.5 - dt, 0.5, 0.75: %g %g %g %g %g\n", o[0],
            o[at(0, 0.25)], o[at(0, 0.5) - 1], o[at(0, 0.5)], o[at(0, 0.75)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ min, max, abs ---- */

static int test_min_max_abs(void)
{
    fx f;
    ENSURE(fx_open(&f, "min_max_abs") == 0);
    fx_addn(&f, "signal.sine", "s");
    fx_addn(&f, "signal.constant", "h");
    fx_setn(&f, "h", "y", "0.5");
    fx_addn(&f, "signal.min", "mn");
    fx_addn(&f, "signal.max", "mx");
    fx_addn(&f, "signal.abs", "ab");
    fx_con(&f, "s.out", "mn.in1");
    fx_con(&f, "h.out", "mn.in2");
    fx_con(&f, "h.out", "mx.in1");
    fx_con(&f, "s.out", "mx.in2");
    fx_con(&f, "s.out", "ab.in");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *s = fx_var(&f, "s.out"), *mn = fx_var(&f, "mn.out"),
                 *mx = fx_var(&f, "mx.out"), *ab = fx_var(&f, "ab.out");
    ENSURE(s && mn && mx && ab);
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    for (size_t i = 0; i < n; i++) {
        ENSURE_NEAR(s[i], sin(2.0 * PI * t[i]), 1e-12);
        ENSURE(mn[i] == (s[i] < 0.5 ? s[i] : 0.5));
        ENSURE(mx[i] == (s[i] > 0.5 ? s[i] : 0.5));
        ENSURE(ab[i] == (s[i] < 0.0 ? -s[i] : s[i]));
    }
    ENSURE_NEAR(mn[at(0, 0.25)], 0.5, 0.0);
    ENSURE_NEAR(mx[at(0, 0.25)], 1.0, 1e-12);
    ENSURE_NEAR(mn[at(0, 0.75)], -1.0, 1e-12);
    ENSURE_NEAR(mx[at(0, 0.75)], 0.5, 0.0);
    ENSURE_NEAR(ab[at(0, 0.75)], 1.0, 1e-12);
    fprintf(stderr, "min_max_abs: at t = 0.25 min %g max %g abs %g; at t = 0.75 min %g max "
                    "%g abs %g; %zu samples against fmin/fmax/fabs\n",
            mn[at(0, 0.25)], mx[at(0, 0.25)], ab[at(0, 0.25)], mn[at(0, 0.75)],
            mx[at(0, 0.75)], ab[at(0, 0.75)], n);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ soft step -------- */

static int test_soft_step(void)
{
    fx f;
    ENSURE(fx_open(&f, "soft_step") == 0);
    fx_addn(&f, "signal.soft_step", "ss");
    fx_setn(&f, "ss", "t_start", "0.25");
    fx_setn(&f, "ss", "t_end", "0.75");
    fx_setn(&f, "ss", "y_0", "1");
    fx_setn(&f, "ss", "y_A", "2");
    sim(&f, 0.0, 1.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "ss.out");
    ENSURE(y);
    /* y_0 + y_A/2*(1 - cos(pi*(t - t_start)/(t_end - t_start))) */
    ENSURE_NEAR(y[0], 1.0, 0.0);
    ENSURE_NEAR(y[at(0, 0.125)], 1.0, 0.0);
    ENSURE_NEAR(y[at(0, 0.25)], 1.0, 1e-15);
    ENSURE_NEAR(y[at(0, 0.375)], 2.0 - sqrt(0.5), 1e-12);
    ENSURE_NEAR(y[at(0, 0.5)], 2.0, 1e-12);
    ENSURE_NEAR(y[at(0, 0.625)], 2.0 + sqrt(0.5), 1e-12);
    ENSURE_NEAR(y[at(0, 0.75)], 3.0, 0.0);
    ENSURE_NEAR(y[at(0, 1.0)], 3.0, 0.0);
    fprintf(stderr, "soft_step: out at t = 0, 0.375, 0.5, 0.625, 0.75: %g %.12f %.12f %.12f "
                    "%g (hand 1, 1.292893218813, 2, 2.707106781187, 3)\n",
            y[0], y[at(0, 0.375)], y[at(0, 0.5)], y[at(0, 0.625)], y[at(0, 0.75)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ pulse wave ------- */

/* y_0 = 0.2, y_A = 0.6, t_start = 0.25, dT = 0.5, D = 0.25 (the load-sensing validation
 * model's shape): high for 128 steps from step 256, then every 512 steps; index
 * arithmetic here instead of the block's time arithmetic. */
static int test_pulse_wave(void)
{
    fx f;
    ENSURE(fx_open(&f, "pulse_wave") == 0);
    fx_addn(&f, "signal.pulse_wave", "pw");
    fx_setn(&f, "pw", "y_0", "0.2");
    fx_setn(&f, "pw", "y_A", "0.6");
    fx_setn(&f, "pw", "t_start", "0.25");
    fx_setn(&f, "pw", "dT", "0.5");
    fx_setn(&f, "pw", "D", "0.25");
    sim(&f, 0.0, 2.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "pw.out");
    ENSURE(y);
    size_t n = fx_n(&f), wrong = 0;
    for (size_t i = 1; i < n; i++) {
        int high = i >= 256 && (i - 256) % 512 < 128;
        wrong += y[i] != (high ? 0.8 : 0.2);
    }
    ENSURE_NEAR(y[0], 0.2, 0.0);
    const double tab[][2] = {{0.25 - DT, 0.2}, {0.25, 0.8}, {0.3125, 0.8}, {0.375 - DT, 0.8},
                             {0.375, 0.2},     {0.5, 0.2},  {0.75, 0.8},   {0.875, 0.2}};
    for (int k = 0; k < 8; k++)
        ENSURE_NEAR(y[at(0, tab[k][0])], tab[k][1], 1e-15);
    fprintf(stderr, "pulse_wave: out at t = 0.25 - dt, 0.25, 0.375 - dt, 0.375, 0.75, 0.875: "
                    "%g %g %g %g %g %g; %zu of %zu samples differ from the index rule\n",
            y[at(0, 0.25) - 1], y[at(0, 0.25)], y[at(0, 0.375) - 1], y[at(0, 0.375)],
            y[at(0, 0.75)], y[at(0, 0.875)], wrong, n);
    fx_close(&f);
    ENSURE(wrong == 0);
    return 0;
}

/* The held output (constant parameters: the formula is evaluated only near edges) against
 * the same train with its period fed by a signal, which evaluates it every step: awkward
 * period, duty and start (no edge on a step time), 40 s, 1e-4 s step; every sample equal. */
static int test_pulse_wave_hold(void)
{
    fx f;
    ENSURE(fx_open(&f, "pulse_wave_hold") == 0);
    fx_addn(&f, "signal.pulse_wave", "held");
    fx_addn(&f, "signal.pulse_wave", "live");
    fx_addn(&f, "signal.constant", "period");
    fx_setn(&f, "period", "y", "0.01237");
    fx_con(&f, "period.out", "live.dT");
    const char *names[] = {"held", "live"};
    for (int k = 0; k < 2; k++) {
        fx_setn(&f, names[k], "y_0", "-0.3");
        fx_setn(&f, names[k], "y_A", "1.1");
        fx_setn(&f, names[k], "t_start", "0.03117");
        fx_setn(&f, names[k], "D", "0.37");
    }
    fx_setn(&f, "held", "dT", "0.01237");
    const double dt = 1e-4;
    fx_sim(&f, 0.0, 40.0, dt, 400001);
    ENSURE_OK(fx_run(&f), f.d);
    const double *a = fx_var(&f, "held.out"), *b = fx_var(&f, "live.out");
    ENSURE(a && b);
    size_t n = fx_n(&f), differ = 0, edges = 0;
    for (size_t i = 0; i < n; i++) {
        differ += a[i] != b[i];
        edges += i > 0 && b[i] != b[i - 1];
    }
    fprintf(stderr, "pulse_wave_hold: %zu samples, %zu edges, %zu differ\n", n, edges, differ);
    fx_close(&f);
    ENSURE(differ == 0);
    ENSURE(edges > 6400); /* 2 per period: 40 s / 12.37 ms = 3233 periods */
    return 0;
}

/* ------------------------------------------------------------------ triple route ----- */

/* route = t from 0 to 2 (limits 0.5 and 1.5): in1 = 1, in2 = 2, in3 unconnected with a
 * netlist start value of 3. */
static int test_triple_route(void)
{
    fx f;
    ENSURE(fx_open(&f, "triple_route") == 0);
    fx_addn(&f, "signal.time", "t");
    fx_addn(&f, "signal.constant", "one");
    fx_setn(&f, "one", "y", "1");
    fx_addn(&f, "signal.constant", "two");
    fx_setn(&f, "two", "y", "2");
    fx_addn(&f, "signal.triple_route", "tr");
    fx_startn(&f, "tr", "in3", "value", "3");
    fx_con(&f, "t.out", "tr.route");
    fx_con(&f, "one.out", "tr.in1");
    fx_con(&f, "two.out", "tr.in2");
    sim(&f, 0.0, 2.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "tr.out");
    ENSURE(y);
    const double tab[][2] = {{0.0, 1.0}, {0.5 - DT, 1.0}, {0.5, 2.0}, {1.0, 2.0},
                             {1.5 - DT, 2.0}, {1.5, 3.0}, {2.0, 3.0}};
    for (int k = 0; k < 7; k++)
        ENSURE_NEAR(y[at(0, tab[k][0])], tab[k][1], 0.0);
    fprintf(stderr, "triple_route: out at route = 0, 0.5 - dt, 0.5, 1, 1.5 - dt, 1.5, 2: %g %g "
                    "%g %g %g %g %g\n",
            y[0], y[at(0, 0.5) - 1], y[at(0, 0.5)], y[at(0, 1.0)], y[at(0, 1.5) - 1],
            y[at(0, 1.5)], y[at(0, 2.0)]);
    fx_close(&f);
    return 0;
}

/* ------------------------------------------------------------------ lookup ----------- */

/* Points in the netlist, given out of order: "2:15, 0:0, 1:10" over in = t from -0.5 to
 * 3: ends held, linear between; and the same table as CSV text. */
static int test_lookup_text(void)
{
    fx f;
    ENSURE(fx_open(&f, "lookup_text") == 0);
    fx_addn(&f, "signal.time", "t");
    fx_addn(&f, "signal.lookup", "lk");
    fx_setn(&f, "lk", "text", "2:15, 0:0; 1:10");
    fx_addn(&f, "signal.lookup", "csv");
    fx_setn(&f, "csv", "text", "# x, y\nx,y\n0,0\n1,10\n2,15\n");
    fx_con(&f, "t.out", "lk.in");
    fx_con(&f, "t.out", "csv.in");
    sim(&f, -0.5, 3.0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *y = fx_var(&f, "lk.out"), *yc = fx_var(&f, "csv.out");
    ENSURE(y && yc);
    const double tab[][2] = {{-0.5, 0.0}, {0.0, 0.0}, {0.5, 5.0}, {1.0, 10.0},
                             {1.5, 12.5}, {2.0, 15.0}, {2.5, 15.0}, {3.0, 15.0}};
    for (int k = 0; k < 8; k++) {
        ENSURE_NEAR(y[at(-0.5, tab[k][0])], tab[k][1], 1e-12);
        ENSURE_NEAR(yc[at(-0.5, tab[k][0])], tab[k][1], 1e-12);
    }
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double x = t[i];
        double ref = x <= 0.0 ? 0.0 : x < 1.0 ? 10.0 * x : x < 2.0 ? 10.0 + 5.0 * (x - 1.0)
                                                                  : 15.0;
        worst = fmax(worst, fabs(y[i] - ref));
        ENSURE(yc[i] == y[i]);
    }
    fprintf(stderr, "lookup_text: out at in = -0.5, 0, 0.5, 1, 1.5, 2, 2.5, 3: %g %g %g %g "
                    "%g %g %g %g; max error %g over %zu samples; CSV text identical\n",
            y[0], y[at(-0.5, 0.0)], y[at(-0.5, 0.5)], y[at(-0.5, 1.0)], y[at(-0.5, 1.5)],
            y[at(-0.5, 2.0)], y[at(-0.5, 2.5)], y[n - 1], worst, n);
    fx_close(&f);
    ENSURE(worst <= 1e-12);
    return 0;
}

typedef struct {
    char dir[256];
} tmpdir;

static int tmp_make(tmpdir *td)
{
    snprintf(td->dir, sizeof td->dir, "/tmp/hoplite_lookup_XXXXXX");
    return mkdtemp(td->dir) != NULL;
}

static int write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return 0;
    fputs(text, fp);
    return fclose(fp) == 0;
}

static void tmp_remove(tmpdir *td, const char *const *files)
{
    char p[512];
    for (; *files; files++) {
        snprintf(p, sizeof p, "%s/%s", td->dir, *files);
        remove(p);
    }
    rmdir(td->dir);
}

/* A CSV file: one junk line (numlineskip = 1), a header, a units row, a comment; x in
 * column 0, y in column 2 (outid = 2), rows out of order. */
static int test_lookup_file(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char path[512];
    snprintf(path, sizeof path, "%s/curve.csv", td.dir);
    ENSURE(write_text(path, "exported by a test\n"
                            "p;q;eta\n"
                            "bar;l/min;-\n"
                            "0;5;0.9\n"
                            "# a comment\n"
                            "200;1;0.5\n"
                            "100;2;0.8\n"));
    fx f;
    ENSURE(fx_open(&f, "lookup_file") == 0);
    fx_addn(&f, "signal.time", "t");
    fx_addn(&f, "signal.gain", "g");
    fx_setn(&f, "g", "k", "100");
    fx_addn(&f, "signal.lookup", "lk");
    fx_setn(&f, "lk", "filename", path);
    fx_setn(&f, "lk", "outid", "2");
    fx_setn(&f, "lk", "numlineskip", "1");
    fx_con(&f, "t.out", "g.in");
    fx_con(&f, "g.out", "lk.in");
    sim(&f, 0.0, 2.5);
    hl_status st = fx_run(&f);
    const char *files[] = {"curve.csv", NULL};
    tmp_remove(&td, files);
    ENSURE_OK(st, f.d);
    const double *y = fx_var(&f, "lk.out");
    ENSURE(y);
    /* in = 100 t: 0 -> 0.9, 50 -> 0.85, 100 -> 0.8, 150 -> 0.65, 200 -> 0.5, 250 -> 0.5 */
    const double tab[][2] = {{0.0, 0.9}, {0.5, 0.85}, {1.0, 0.8}, {1.5, 0.65}, {2.0, 0.5},
                             {2.5, 0.5}};
    for (int k = 0; k < 6; k++)
        ENSURE_NEAR(y[at(0, tab[k][0])], tab[k][1], 1e-12);
    fprintf(stderr, "lookup_file: out at in = 0, 50, 100, 150, 200, 250: %g %g %g %g %g %g\n",
            y[0], y[at(0, 0.5)], y[at(0, 1.0)], y[at(0, 1.5)], y[at(0, 2.0)], y[at(0, 2.5)]);
    fx_close(&f);
    return 0;
}

/* Build a lookup with the given text or file and expect init to fail with status s and
 * messages containing every needle. */
static int lookup_fails(const char *text, const char *file, const char *outid, hl_status s,
                        const char *const *needles, const char *what)
{
    fx f;
    ENSURE(fx_open(&f, what) == 0);
    fx_addn(&f, "signal.constant", "c");
    fx_addn(&f, "signal.lookup", "lk");
    if (text)
        fx_setn(&f, "lk", "text", text);
    if (file)
        fx_setn(&f, "lk", "filename", file);
    if (outid)
        fx_setn(&f, "lk", "outid", outid);
    fx_con(&f, "c.out", "lk.in");
    sim(&f, 0.0, 0.01);
    hl_status st = fx_run(&f);
    int bad = st != s;
    /* "!TEXT": no message may contain TEXT (a file's content is never quoted) */
    for (const char *const *n = needles; *n; n++)
        bad |= tk_diag_has(f.d, *n + (**n == '!')) == (**n == '!');
    char msg[1024] = "";
    if (hl_diag_count(f.d) > 0)
        hl_msg_format(hl_diag_get(f.d, 0), msg, sizeof msg);
    fprintf(stderr, "  %s: %s: %s\n", what, hl_status_name(st), msg);
    if (bad)
        tk_print_diag(f.d);
    fx_close(&f);
    return bad;
}

static int test_lookup_errors(void)
{
    tmpdir td;
    ENSURE(tmp_make(&td));
    char bad_num[512], dup[512], missing[512], where1[600], where2[600];
    snprintf(bad_num, sizeof bad_num, "%s/bad.csv", td.dir);
    snprintf(dup, sizeof dup, "%s/dup.csv", td.dir);
    snprintf(missing, sizeof missing, "%s/none.csv", td.dir);
    ENSURE(write_text(bad_num, "x,y\n-,-\n0,1\n1,2\n2,2..5\n"));
    ENSURE(write_text(dup, "0,1\n2,3\n1,2\n# c\n2,4\n"));
    snprintf(where1, sizeof where1, "%s:5:2: the cell is not a number (4 characters)",
             bad_num);
    snprintf(where2, sizeof where2, "%s:5: x repeats the x of line 2", dup);
    int bad = 0;
    {
        const char *n[] = {where1, "!2..5", NULL};
        bad += lookup_fails(NULL, bad_num, NULL, HL_ERR_PARSE, n, "bad number");
    }
    {
        /* the netlist's own text may be quoted */
        const char *n[] = {"text:3:2: '2..5' is not a number", NULL};
        bad += lookup_fails("0,1\n1,2\n2,2..5\n", NULL, NULL, HL_ERR_PARSE, n,
                            "bad number in text");
    }
    {
        const char *n[] = {where2, "!x 2 ", NULL};
        bad += lookup_fails(NULL, dup, NULL, HL_ERR_PARSE, n, "repeated x");
    }
    {
        const char *n[] = {"no column 3 (0-based)", NULL};
        bad += lookup_fails(NULL, dup, "3", HL_ERR_UNKNOWN_NAME, n, "outid out of range");
    }
    {
        const char *n[] = {missing, "No such file", NULL};
        bad += lookup_fails(NULL, missing, NULL, HL_ERR_IO, n, "missing file");
    }
    {
        const char *n[] = {"text point 2 '1:x' is not of the form x:y", NULL};
        bad += lookup_fails("0:0, 1:x, 2:15", NULL, NULL, HL_ERR_PARSE, n, "bad point");
    }
    {
        const char *n[] = {"text points 1 and 3 have the same x 1", NULL};
        bad += lookup_fails("1:0, 2:1, 1:5", NULL, NULL, HL_ERR_PARSE, n, "repeated point");
    }
    {
        const char *n[] = {"no table given", NULL};
        bad += lookup_fails(NULL, NULL, NULL, HL_ERR_IO, n, "no table");
    }
    const char *files[] = {"bad.csv", "dup.csv", NULL};
    tmp_remove(&td, files);
    fprintf(stderr, "lookup_errors: 8 cases, %d wrong\n", bad);
    ENSURE(bad == 0);
    return 0;
}

static const tk_test tests[] = {
    {"types", test_types},
    {"saturation", test_saturation},
    {"dead_zone", test_dead_zone},
    {"rate_limiter", test_rate_limiter},
    {"low_pass_step", test_low_pass_step},
    {"low_pass_limit", test_low_pass_limit},
    {"high_pass_step", test_high_pass_step},
    {"transfer_function", test_transfer_function},
    {"low_pass_2", test_low_pass_2},
    {"hysteresis", test_hysteresis},
    {"pid_ramp", test_pid_ramp},
    {"pid_windup", test_pid_windup},
    {"compare", test_compare},
    {"switch", test_switch},
    {"min_max_abs", test_min_max_abs},
    {"soft_step", test_soft_step},
    {"pulse_wave", test_pulse_wave},
    {"pulse_wave_hold", test_pulse_wave_hold},
    {"triple_route", test_triple_route},
    {"lookup_text", test_lookup_text},
    {"lookup_file", test_lookup_file},
    {"lookup_errors", test_lookup_errors},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
