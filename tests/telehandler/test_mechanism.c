/* hoplite — tests of the continuous-state service (core/include/hoplite/ode.h) and of
 * mechanic.planar_mechanism (components/mechanic/planar_mechanism.c).
 *
 * Every expected figure is derived here by hand from the geometry (moment balance about
 * the hinge, the linearised equation of motion), never from the component's code.
 * Figures go to stderr ("figure: ...").
 *
 * The single-boom rig: a boom (body 1) hinged to ground at O = (0, 0), centre of mass
 * l_g = 2 m out along the boom, mass m = 1000 kg, J = 1300 kg m^2 about its centre, a point
 * load m_L = 500 kg at l_L = 4 m. One actuator from ground point A = (0.5, -1) m to the
 * boom point b = (1.5, 0) m of the boom's frame, retracted length L0 = 1 m, driven by a
 * hydraulic.cylinder (A_1 = 2e-3 m^2, A_2 = 1e-3 m^2, s_l = 0.8 m, dead volumes 1e-4 m^3,
 * Beta_e = 1e9 Pa) whose two chambers are blocked (flow sources of 0 m^3/s, c_leak = 0):
 * a hydraulic spring of stiffness k_h = Beta_e*(A_1^2/V1 + A_2^2/V2).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/ode.h>

#include "fixture.h"
#include "testkit.h"

static const double PI = 3.14159265358979323846;
static const double G = 9.81;
/* the rig's figures (SI) */
static const double M_B = 1000.0, J_B = 1300.0, LG = 2.0, M_L = 500.0, LL = 4.0;
static const double AX = 0.5, AY = -1.0, BX = 1.5, L0 = 1.0;
static const double A1 = 2e-3, A2 = 1e-3, SL = 0.8, VD = 1e-4, BETA = 1e9;

/* Actuator length and moment arm d = dL/dphi at boom angle phi, by hand: B = R(phi) b,
 * u = (B - A)/|B - A|, and the force F*u at B has the moment F*(B x u) about O, so
 * d = B_x*u_y - B_y*u_x (virtual work: F dL = F d dphi). */
static double rig_len(double phi, double *arm)
{
    double bx = BX * cos(phi), by = BX * sin(phi);
    double dx = bx - AX, dy = by - AY, L = sqrt(dx * dx + dy * dy);
    if (arm)
        *arm = (bx * dy - by * dx) / L;
    return L;
}

/* The rig's cylinder "cyl" with both chambers blocked (flow sources blk1, blk2 of 0 m^3/s),
 * its rod port joined to mech.A1: start stroke x0 (m), chamber start pressures p1, p2 (Pa),
 * friction bp (N s/m). */
static void rig_cylinder(fx *f, double x0, double p1, double p2, double bp)
{
    char buf[64];
    hl_def_comp *cy = fx_add(f, "hydraulic.cylinder", "cyl");
    fx_set(f, cy, "A_1", "2e-3 m^2");
    fx_set(f, cy, "A_2", "1e-3 m^2");
    fx_set(f, cy, "s_l", "0.8 m");
    fx_set(f, cy, "V_1", "1e-4 m^3");
    fx_set(f, cy, "V_2", "1e-4 m^3");
    snprintf(buf, sizeof buf, "%.17g N*s/m", bp);
    fx_set(f, cy, "B_p", buf);
    fx_set(f, cy, "Beta_e", "1e9 Pa");
    fx_set(f, cy, "c_leak", "0 m^3/(s*Pa)");
    snprintf(buf, sizeof buf, "%.17g m", x0);
    fx_start(f, cy, "P3", "x", buf);
    snprintf(buf, sizeof buf, "%.17g Pa", p1);
    fx_start(f, cy, "P1", "p", buf);
    snprintf(buf, sizeof buf, "%.17g Pa", p2);
    fx_start(f, cy, "P2", "p", buf);
    hl_def_comp *q1 = fx_add(f, "hydraulic.flow_source", "blk1");
    fx_set(f, q1, "q", "0 m^3/s");
    hl_def_comp *q2 = fx_add(f, "hydraulic.flow_source", "blk2");
    fx_set(f, q2, "q", "0 m^3/s");
    fx_con(f, "cyl.P1", "blk1.P1");
    fx_con(f, "cyl.P2", "blk2.P1");
    fx_con(f, "cyl.P3", "mech.A1");
}

/* Build the rig; p1, p2: chamber start pressures (Pa); B_p: cylinder friction (N s/m);
 * k: exchange_steps. */
static int rig_build(fx *f, const char *name, double p1, double p2, double bp, int k)
{
    if (fx_open(f, name))
        return 1;
    char buf[64];
    /* the rig's figures above, as parameter texts */
    static const char *const mech_pars[][2] = {
        {"n_bodies", "1"},         {"parent_1", "0"},       {"hx_1", "0 m"},
        {"hy_1", "0 m"},           {"phi0_1", "0 rad"},     {"m_1", "1000 kg"},
        {"J_1", "1300 kg*m^2"},    {"gx_1", "2 m"},         {"gy_1", "0 m"},
        {"a_body_1", "0"},         {"ax_1", "0.5 m"},       {"ay_1", "-1 m"},
        {"b_body_1", "1"},         {"bx_1", "1.5 m"},       {"by_1", "0 m"},
        {"L0_1", "1 m"},           {"load_body", "1"},      {"load_x", "4 m"},
        {"load_y", "0 m"},         {"m_load", "500 kg"},    {"rtol", "1e-8"},
        {"atol", "1e-10"},
    };
    hl_def_comp *m = fx_add(f, "mechanic.planar_mechanism", "mech");
    for (size_t i = 0; i < sizeof mech_pars / sizeof mech_pars[0]; i++)
        fx_set(f, m, mech_pars[i][0], mech_pars[i][1]);
    snprintf(buf, sizeof buf, "%d", k);
    fx_set(f, m, "exchange_steps", buf);
    rig_cylinder(f, -(rig_len(0.0, NULL) - L0), p1, p2, bp);
    fx_log(f, "mech.phi_1");
    fx_log(f, "mech.L_1");
    fx_log(f, "mech.ratio_1");
    fx_log(f, "mech.A1.F");
    fx_log(f, "mech.A1.x");
    fx_log(f, "mech.A1.me");
    fx_log(f, "blk1.P1.p");
    fx_log(f, "blk2.P1.p");
    return 0;
}

/* The static actuator force for the rig's weights at boom angle phi (moment balance). */
static double rig_static_force(double phi)
{
    double arm;
    (void)rig_len(phi, &arm);
    return G * (M_B * LG + M_L * LL) * cos(phi) / arm;
}

static double p1_balance(double p2)
{
    return (rig_static_force(0.0) + p2 * A2) / A1;
}

/* Start 20 bar below the balance, damped by B_p (damping ratio ~0.7): the boom settles and
 * the actuator force, from the port and from the chamber pressures, matches the moment
 * balance at the settled angle within 0.5 %; the lever ratio is l_L/arm. */
static int test_mech_static(void)
{
    fx f;
    double p2 = 10e5;
    ENSURE(rig_build(&f, "mech_static", p1_balance(p2) - 20e5, p2, 4e5, 1) == 0);
    fx_sim(&f, 0.0, 3.0, 1e-4, 301);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    const double *phi = fx_var(&f, "mech.phi_1"), *F = fx_var(&f, "mech.A1.F");
    const double *p1 = fx_var(&f, "blk1.P1.p"), *pp2 = fx_var(&f, "blk2.P1.p");
    const double *L = fx_var(&f, "mech.L_1"), *x = fx_var(&f, "mech.A1.x");
    const double *ratio = fx_var(&f, "mech.ratio_1");
    ENSURE(phi && F && p1 && pp2 && L && x && ratio);
    double ph = phi[n - 1], arm;
    double Fexp = rig_static_force(ph);
    double Lexp = rig_len(ph, &arm);
    double Fhyd = p1[n - 1] * A1 - pp2[n - 1] * A2;
    fprintf(stderr, "figure: settled phi = %.6f rad (%.4f deg), F_port = %.2f N, "
                    "F_chambers = %.2f N, moment balance = %.2f N (%.4f %%, %.4f %%)\n",
            ph, ph * 180.0 / PI, F[n - 1], Fhyd, Fexp, 100.0 * (F[n - 1] / Fexp - 1.0),
            100.0 * (Fhyd / Fexp - 1.0));
    ENSURE(fabs(phi[n - 1] - phi[n - 11]) < 1e-6); /* settled */
    ENSURE(ph < 0.0 && ph > -0.02);               /* it sank a little, as 20 bar less does */
    ENSURE_REL(F[n - 1], Fexp, 0.005);
    ENSURE_REL(Fhyd, Fexp, 0.005);
    ENSURE_NEAR(L[n - 1], Lexp, 1e-9);
    ENSURE_NEAR(x[n - 1], -(Lexp - L0), 1e-9);
    fprintf(stderr, "figure: lever ratio = %.6f, expected l_L cos(phi)/arm = %.6f\n",
            ratio[n - 1], LL * cos(ph) / arm);
    ENSURE_REL(ratio[n - 1], LL * cos(ph) / arm, 1e-9);
    fx_close(&f);
    return 0;
}

/* Zero crossings of y - mean(y) over samples [i0, n): the mean period, s. */
static double mean_period(const double *t, const double *y, size_t i0, size_t n)
{
    double mean = 0.0;
    for (size_t i = i0; i < n; i++)
        mean += y[i];
    mean /= (double)(n - i0);
    double first = -1.0, last = -1.0;
    int crossings = 0;
    for (size_t i = i0 + 1; i < n; i++) {
        double a = y[i - 1] - mean, b = y[i] - mean;
        if (a < 0.0 && b >= 0.0) {
            double tc = t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a);
            if (first < 0.0)
                first = tc;
            else
                crossings++;
            last = tc;
        }
    }
    return crossings > 0 ? (last - first) / crossings : -1.0;
}

/* Undamped (B_p = 0, no leakage), started 10 bar off the balance: the boom oscillates
 * about its equilibrium with omega^2 = K / I_O, I_O = J + m l_g^2 + m_L l_L^2,
 * K = k_h d^2 - F d' - G sin(phi) (linearising F(L(phi)) d(phi) - G cos(phi), G the
 * weights' moment, F' = -k_h), k_h = Beta_e (A_1^2/V1 + A_2^2/V2) at the mean stroke. */
static int test_mech_frequency(void)
{
    fx f;
    double p2 = 10e5;
    ENSURE(rig_build(&f, "mech_frequency", p1_balance(p2) + 10e5, p2, 0.0, 1) == 0);
    fx_sim(&f, 0.0, 2.0, 1e-4, 20001);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    const double *t = fx_time(&f), *phi = fx_var(&f, "mech.phi_1");
    const double *x = fx_var(&f, "mech.A1.x"), *me = fx_var(&f, "mech.A1.me");
    ENSURE(phi && x && me);
    double pm = 0.0, xm = 0.0;
    for (size_t i = 0; i < n; i++) {
        pm += phi[i];
        xm += x[i];
    }
    pm /= (double)n;
    xm /= (double)n;
    double arm, arm_p, arm_m, h = 1e-5;
    (void)rig_len(pm, &arm);
    (void)rig_len(pm + h, &arm_p);
    (void)rig_len(pm - h, &arm_m);
    double darm = (arm_p - arm_m) / (2.0 * h);
    double V1 = VD - A1 * xm, V2 = VD + A2 * (SL + xm);
    double kh = BETA * (A1 * A1 / V1 + A2 * A2 / V2);
    double Gm = G * (M_B * LG + M_L * LL);
    double F = Gm * cos(pm) / arm;
    double K = kh * arm * arm - F * darm - Gm * sin(pm);
    double I = J_B + M_B * LG * LG + M_L * LL * LL;
    double f_exp = sqrt(K / I) / (2.0 * PI);
    double T = mean_period(t, phi, 0, n);
    ENSURE(T > 0.0);
    fprintf(stderr, "figure: oscillation f = %.5f Hz, hand-derived %.5f Hz (%.3f %%); "
                    "k_h = %.4g N/m, geometric term %.3f %% of K\n",
            1.0 / T, f_exp, 100.0 * (1.0 / T / f_exp - 1.0), kh,
            100.0 * F * darm / (kh * arm * arm));
    ENSURE_REL(1.0 / T, f_exp, 0.01);
    /* equivalent mass along the actuator: I_O / d^2 */
    fprintf(stderr, "figure: me = %.2f kg, I_O/d^2 = %.2f kg\n", me[0], I / (arm * arm));
    ENSURE_REL(me[0], I / (arm * arm), 1e-3);
    fx_close(&f);
    return 0;
}

/* End stops in the mechanism: L0_1 = 1.414 m just below the start length 1.4142 m and a soft
 * contact (k_stop = 1e8 N/m): the boom sinks onto the stop and rests there, the contact
 * carrying what the compressed cylinder does not. Expected length L0 - (F_req - F_cyl)/k_stop
 * with F_req from the moment balance and F_cyl from the chamber pressures. */
static int test_mech_end_stop(void)
{
    fx f;
    ENSURE(rig_build(&f, "mech_end_stop", 1e5 + 60e5, 1e5, 4e5, 1) == 0);
    hl_def_comp *m = fx_find(&f, "mech");
    fx_set(&f, m, "L0_1", "1.414 m");
    fx_set(&f, m, "stroke_1", "0.5 m");
    fx_set(&f, m, "k_stop", "1e8 N/m");
    fx_set(&f, m, "b_stop", "2e6 N*s/m");
    hl_def_comp *cy = fx_find(&f, "cyl");
    fx_set(&f, cy, "use_sl", "0"); /* the cylinder's own stop would sit at the same place */
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g m", -(rig_len(0.0, NULL) - 1.414));
    fx_start(&f, cy, "P3", "x", buf);
    fx_sim(&f, 0.0, 3.0, 1e-4, 301);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    const double *phi = fx_var(&f, "mech.phi_1"), *L = fx_var(&f, "mech.L_1");
    const double *p1 = fx_var(&f, "blk1.P1.p"), *p2 = fx_var(&f, "blk2.P1.p");
    ENSURE(phi && L && p1 && p2);
    double Freq = rig_static_force(phi[n - 1]);
    double Fcyl = p1[n - 1] * A1 - p2[n - 1] * A2;
    double pen = (Freq - Fcyl) / 1e8, stop = 1.414;
    fprintf(stderr, "figure: resting length %.7f m, stop at 1.414 m, penetration %.4g m "
                    "(expected %.4g m: %.1f N on the stop)\n",
            L[n - 1], stop - L[n - 1], pen, Freq - Fcyl);
    ENSURE(fabs(phi[n - 1] - phi[n - 11]) < 1e-7); /* at rest */
    ENSURE(pen > 1e-5);                             /* the stop carries a part */
    ENSURE_REL(stop - L[n - 1], pen, 0.01);
    fx_close(&f);
    return 0;
}

/* Co-simulation: exchange_steps = 10 holds the port's x for 10 steps (zero-order hold),
 * still settles to the same static balance, and deviates from the coupled run by little
 * but not by nothing during the transient. */
static int test_mech_cosim(void)
{
    double p2 = 10e5, p1 = p1_balance(p2) - 20e5;
    fx a, b;
    ENSURE(rig_build(&a, "coupled", p1, p2, 4e5, 1) == 0);
    fx_sim(&a, 0.0, 2.0, 1e-4, 20001);
    ENSURE_OK(fx_run(&a), a.d);
    ENSURE(rig_build(&b, "cosim", p1, p2, 4e5, 10) == 0);
    fx_sim(&b, 0.0, 2.0, 1e-4, 20001);
    ENSURE_OK(fx_run(&b), b.d);
    size_t n = fx_n(&a);
    ENSURE(fx_n(&b) == n);
    const double *xa = fx_var(&a, "mech.A1.x"), *xb = fx_var(&b, "mech.A1.x");
    const double *pa = fx_var(&a, "mech.phi_1"), *pb = fx_var(&b, "mech.phi_1");
    ENSURE(xa && xb && pa && pb);
    int changes_a = 0, changes_b = 0;
    double dev = 0.0, span = 0.0;
    for (size_t i = 1; i < 2001; i++) {
        changes_a += xa[i] != xa[i - 1];
        changes_b += xb[i] != xb[i - 1];
    }
    for (size_t i = 0; i < n; i++) {
        dev = fmax(dev, fabs(pa[i] - pb[i]));
        span = fmax(span, fabs(pa[i] - pa[0]));
    }
    fprintf(stderr, "figure: x changes in the first 2000 steps: coupled %d, k = 10 %d; "
                    "max |phi deviation| = %.3g rad of a %.3g rad transient\n",
            changes_a, changes_b, dev, span);
    ENSURE(changes_a >= 1990);
    ENSURE(changes_b <= 200 && changes_b >= 190);
    ENSURE(dev > 0.0 && dev < 0.05 * span);
    ENSURE_NEAR(pb[n - 1], pa[n - 1], 1e-3 * span);
    fx_close(&a);
    fx_close(&b);
    return 0;
}

/* ---- closed loops: a four-bar on the ground ---------------------------------------------
 * Crank (body 1) hinged to ground at O1 = (0, 0), its centre of mass 0.5 m out, m = 50 kg,
 * J = 5 kg m^2; rocker (body FB_R: 2, or 4 in the assembly test) hinged to ground at
 * O2 = (2, 0), centre 0.6 m out, m = 80 kg, J = 8 kg m^2, the load 200 kg at 1.5 m along it.
 * Coupler 1: a massless rigid link of l = 1.8 m from the crank's point (1, 0) (A) to the
 * rocker's point (1.2, 0) (B). The rocker angle follows from the crank's by the law of
 * cosines in the triangle O2-A-B (the branch with the rocker hanging below the ground line,
 * about 223 deg at the crank's 60 deg):
 *   e = |A - O2|, theta = atan2(A - O2), phi_r = theta + acos((e^2 + b^2 - l^2)/(2 e b)).
 * The actuator (statics test) joins ground (0.5, -1) to the crank's point (0.6, 0),
 * L0 = 1.2 m, on the blocked cylinder of the single-boom rig. */
static const double FB_A = 1.0, FB_B = 1.2, FB_L = 1.8, FB_O2 = 2.0;
static const double FB_M1 = 50.0, FB_G1 = 0.5, FB_M2 = 80.0, FB_G2 = 0.6, FB_ML = 200.0,
                    FB_LL = 1.5;
static const double FB_AX = 0.5, FB_AY = -1.0, FB_BX = 0.6, FB_L0 = 1.2;

static double fb_rocker(double phi1)
{
    double ax = FB_A * cos(phi1) - FB_O2, ay = FB_A * sin(phi1);
    double e = sqrt(ax * ax + ay * ay);
    return atan2(ay, ax) + acos((e * e + FB_B * FB_B - FB_L * FB_L) / (2.0 * e * FB_B));
}

/* Potential energy g * sum m y at the angles (J), the rocker at its own angle phi2. */
static double fb_pe(double phi1, double phi2)
{
    return G * (FB_M1 * FB_G1 * sin(phi1) + (FB_M2 * FB_G2 + FB_ML * FB_LL) * sin(phi2));
}

/* Coupler residual |B - A| - l at the angles, m. */
static double fb_residual(double phi1, double phi2)
{
    double dx = FB_O2 + FB_B * cos(phi2) - FB_A * cos(phi1);
    double dy = FB_B * sin(phi2) - FB_A * sin(phi1);
    return sqrt(dx * dx + dy * dy) - FB_L;
}

static double fb_act_len(double phi1)
{
    double dx = FB_BX * cos(phi1) - FB_AX, dy = FB_BX * sin(phi1) - FB_AY;
    return sqrt(dx * dx + dy * dy);
}

/* The mechanism of the four-bar; rocker = the rocker's body number (2 or 4), phi1 the
 * crank's start angle, phi_r0 the rocker's start angle given, solve: solve_1. */
static hl_def_comp *fb_mech(fx *f, int rocker, double phi1, double phi_r0, int solve)
{
    char buf[64], name[32];
    hl_def_comp *m = fx_add(f, "mechanic.planar_mechanism", "mech");
    static const char *const pars[][2] = {
        {"parent_1", "0"},      {"hx_1", "0 m"},     {"hy_1", "0 m"},    {"m_1", "50 kg"},
        {"J_1", "5 kg*m^2"},    {"gx_1", "0.5 m"},   {"gy_1", "0 m"},    {"cp_body_1", "1"},
        {"cpx_1", "1 m"},       {"cpy_1", "0 m"},    {"cqx_1", "1.2 m"}, {"cqy_1", "0 m"},
        {"l_1", "1.8 m"},       {"load_x", "1.5 m"}, {"load_y", "0 m"},  {"m_load", "200 kg"},
        {"rtol", "1e-9"},       {"atol", "1e-11"},
    };
    for (size_t i = 0; i < sizeof pars / sizeof pars[0]; i++)
        fx_set(f, m, pars[i][0], pars[i][1]);
    snprintf(buf, sizeof buf, "%d", rocker);
    fx_set(f, m, "n_bodies", buf);
    fx_set(f, m, "cq_body_1", buf);
    fx_set(f, m, "load_body", buf);
    snprintf(buf, sizeof buf, "%d", solve);
    fx_set(f, m, "solve_1", buf);
    snprintf(buf, sizeof buf, "%.17g rad", phi1);
    fx_set(f, m, "phi0_1", buf);
    static const char *const rp[][2] = {{"parent", "0"}, {"hx", "2 m"}, {"hy", "0 m"},
                                        {"m", "80 kg"},  {"J", "8 kg*m^2"}, {"gx", "0.6 m"},
                                        {"gy", "0 m"}};
    for (size_t i = 0; i < sizeof rp / sizeof rp[0]; i++) {
        snprintf(name, sizeof name, "%s_%d", rp[i][0], rocker);
        fx_set(f, m, name, rp[i][1]);
    }
    snprintf(name, sizeof name, "phi0_%d", rocker);
    snprintf(buf, sizeof buf, "%.17g rad", phi_r0);
    fx_set(f, m, name, buf);
    return m;
}

/* Released at rest at 60 deg, undamped and unactuated, the four-bar swings under gravity:
 * (ii) the coupler's residual, computed here from the logged angles, stays below 1e-9 m;
 * (iii) energy is conserved: the potential energy never exceeds its start value and at
 * every turning point of the crank (all bodies at rest together: one degree of freedom)
 * it comes back to it. */
static int test_mech_fourbar_swing(void)
{
    fx f;
    ENSURE(fx_open(&f, "mech_fourbar_swing") == 0);
    double phi1 = 60.0 * PI / 180.0;
    (void)fb_mech(&f, 2, phi1, fb_rocker(phi1), 0);
    fx_log(&f, "mech.phi_1");
    fx_log(&f, "mech.phi_2");
    fx_log(&f, "mech.F_c1");
    fx_sim(&f, 0.0, 6.0, 1e-4, 60001);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    const double *p1 = fx_var(&f, "mech.phi_1"), *p2 = fx_var(&f, "mech.phi_2");
    ENSURE(p1 && p2);
    double pe0 = fb_pe(p1[0], p2[0]), res = 0.0, gain = -HUGE_VAL, lo = HUGE_VAL, swing = 0.0;
    double worst_turn = 0.0;
    int turns = 0;
    for (size_t i = 0; i < n; i++) {
        res = fmax(res, fabs(fb_residual(p1[i], p2[i])));
        double pe = fb_pe(p1[i], p2[i]);
        gain = fmax(gain, pe - pe0);
        swing = fmax(swing, pe0 - pe);
        lo = fmin(lo, p1[i]);
        if (i > 0 && i + 1 < n && (p1[i] - p1[i - 1]) * (p1[i + 1] - p1[i]) <= 0.0 &&
            p1[i] != p1[i - 1]) {
            turns++;
            worst_turn = fmax(worst_turn, fabs(pe - pe0));
        }
    }
    fprintf(stderr, "figure: four-bar swing 6 s: crank %.2f .. %.2f deg, %d turning points, "
                    "max |coupler residual| %.3g m; PE swing %.2f J, max PE gain %.3g J, "
                    "max |PE - PE0| at the turning points %.3g J\n",
            lo * 180.0 / PI, phi1 * 180.0 / PI, turns, res, swing, gain, worst_turn);
    ENSURE(turns >= 3);             /* it swings back and forth */
    ENSURE(swing > 100.0);          /* by a good part of its potential energy */
    ENSURE(res < 1e-9);
    ENSURE(gain < 1e-6 * swing);
    ENSURE(worst_turn < 1e-5 * swing);
    fx_close(&f);
    return 0;
}

/* (i) statics: the actuator holds the four-bar and the load, started 20 bar below the
 * balance and damped. At the settled angle the actuator force matches the virtual work
 * F = sum_b W_b (dy_b/dphi1) / (dL/dphi1) (y_b through the four-bar's closed-form rocker
 * angle, derivatives by central differences) within 0.5 %; the lever ratio is
 * (dy_load/dphi1)/(dL/dphi1); the coupler force balances the rocker about O2:
 * f = sum_{rocker, load} W (dy/dphi2) / (dr/dphi2) at the crank angle held. */
static int test_mech_fourbar_static(void)
{
    fx f;
    ENSURE(fx_open(&f, "mech_fourbar_static") == 0);
    double phi1 = 60.0 * PI / 180.0, h = 1e-6;
    /* the virtual-work force at the start, for the start pressures */
    double y0 = fb_pe(phi1 + h, fb_rocker(phi1 + h)) - fb_pe(phi1 - h, fb_rocker(phi1 - h));
    double F0 = y0 / (fb_act_len(phi1 + h) - fb_act_len(phi1 - h));
    hl_def_comp *m = fb_mech(&f, 2, phi1, fb_rocker(phi1) + 0.05, 2);
    static const char *const act[][2] = {{"a_body_1", "0"}, {"ax_1", "0.5 m"},
                                         {"ay_1", "-1 m"},  {"b_body_1", "1"},
                                         {"bx_1", "0.6 m"}, {"by_1", "0 m"},
                                         {"L0_1", "1.2 m"}};
    for (size_t i = 0; i < sizeof act / sizeof act[0]; i++)
        fx_set(&f, m, act[i][0], act[i][1]);
    double p2 = 10e5, p1 = (F0 + p2 * A2) / A1 - 20e5;
    rig_cylinder(&f, -(fb_act_len(phi1) - FB_L0), p1, p2, 1e5);
    fx_log(&f, "mech.phi_1");
    fx_log(&f, "mech.phi_2");
    fx_log(&f, "mech.A1.F");
    fx_log(&f, "mech.F_c1");
    fx_log(&f, "mech.ratio_1");
    fx_log(&f, "blk1.P1.p");
    fx_log(&f, "blk2.P1.p");
    fx_sim(&f, 0.0, 3.0, 1e-4, 301);
    ENSURE_OK(fx_run(&f), f.d);
    size_t n = fx_n(&f);
    const double *ph1 = fx_var(&f, "mech.phi_1"), *ph2 = fx_var(&f, "mech.phi_2");
    const double *F = fx_var(&f, "mech.A1.F"), *fc = fx_var(&f, "mech.F_c1");
    const double *ratio = fx_var(&f, "mech.ratio_1");
    const double *pp1 = fx_var(&f, "blk1.P1.p"), *pp2 = fx_var(&f, "blk2.P1.p");
    ENSURE(ph1 && ph2 && F && fc && ratio && pp1 && pp2);
    double a = ph1[n - 1], r = fb_rocker(a);
    double dL = fb_act_len(a + h) - fb_act_len(a - h);
    double Fexp = (fb_pe(a + h, fb_rocker(a + h)) - fb_pe(a - h, fb_rocker(a - h))) / dL;
    double Fhyd = pp1[n - 1] * A1 - pp2[n - 1] * A2;
    double ry = FB_LL * (sin(fb_rocker(a + h)) - sin(fb_rocker(a - h)));
    /* coupler: rocker's weights about O2 against the link, crank held at a */
    double dpe2 = G * (FB_M2 * FB_G2 + FB_ML * FB_LL) * (sin(r + h) - sin(r - h));
    double dr = fb_residual(a, r + h) - fb_residual(a, r - h);
    double fexp = dpe2 / dr;
    fprintf(stderr, "figure: four-bar settled at crank %.4f deg (rocker %.4f deg, hand %.4f "
                    "deg): F_port = %.2f N, F_chambers = %.2f N, virtual work %.2f N (%.4f "
                    "%%, %.4f %%); coupler force %.2f N, hand %.2f N (%.4f %%); lever ratio "
                    "%.6f, hand %.6f\n",
            a * 180.0 / PI, ph2[n - 1] * 180.0 / PI, r * 180.0 / PI, F[n - 1], Fhyd, Fexp,
            100.0 * (F[n - 1] / Fexp - 1.0), 100.0 * (Fhyd / Fexp - 1.0), fc[n - 1], fexp,
            100.0 * (fc[n - 1] / fexp - 1.0), ratio[n - 1], ry / dL);
    ENSURE(fabs(ph1[n - 1] - ph1[n - 11]) < 1e-7); /* settled */
    ENSURE(a < phi1 && a > phi1 - 0.05);           /* it sank a little */
    ENSURE_NEAR(ph2[n - 1], r, 1e-8);              /* assembled and kept closed */
    ENSURE_REL(F[n - 1], Fexp, 0.005);
    ENSURE_REL(Fhyd, Fexp, 0.005);
    ENSURE_REL(fc[n - 1], fexp, 0.005);
    ENSURE_REL(ratio[n - 1], ry / dL, 1e-6);
    fx_close(&f);
    return 0;
}

/* Assembly at t0, the rocker as body 4 (bodies 2 and 3: a chain on the crank, not in the
 * loop): solve_1 = 4 turns it from a guess 0.3 rad off onto the closed-form angle; with
 * solve_1 = 0 the same guess fails init with a message naming the component and the
 * coupler; a coupler with both ends on one body is refused. */
static int test_mech_loop_assembly(void)
{
    double phi1 = 60.0 * PI / 180.0, r = fb_rocker(phi1);
    fx f;
    ENSURE(fx_open(&f, "mech_loop_assembly") == 0);
    (void)fb_mech(&f, 4, phi1, r - 0.3, 4);
    fx_log(&f, "mech.phi_4");
    fx_sim(&f, 0.0, 1e-3, 1e-4, 2);
    ENSURE_OK(fx_run(&f), f.d);
    const double *p4 = fx_var(&f, "mech.phi_4");
    ENSURE(p4);
    fprintf(stderr, "figure: assembled rocker %.12f rad, closed form %.12f rad\n", p4[0], r);
    ENSURE_NEAR(p4[0], r, 1e-10);
    fx_close(&f);

    ENSURE(fx_open(&f, "mech_loop_open") == 0);
    (void)fb_mech(&f, 4, phi1, r - 0.3, 0);
    fx_sim(&f, 0.0, 1e-3, 1e-4, 2);
    ENSURE(fx_run(&f) != HL_OK);
    tk_print_diag(f.d);
    ENSURE(tk_diag_has(f.d, "mech"));
    ENSURE(tk_diag_has(f.d, "coupler 1 is not closed"));
    fx_close(&f);

    ENSURE(fx_open(&f, "mech_loop_rigid") == 0);
    hl_def_comp *m = fb_mech(&f, 4, phi1, r, 0);
    fx_set(&f, m, "cq_body_1", "1");
    fx_sim(&f, 0.0, 1e-3, 1e-4, 2);
    ENSURE(fx_run(&f) != HL_OK);
    tk_print_diag(f.d);
    ENSURE(tk_diag_has(f.d, "both ends on body 1"));
    fx_close(&f);
    return 0;
}

/* ---- the continuous-state service on its own, through two test-only component types --- */

typedef struct {
    hl_ode *ode;
    double lambda;
    double y[1];
} decay_state;

static int decay_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    const decay_state *s = user;
    ydot[0] = s->lambda * y[0] * (s->lambda > 0.0 ? y[0] : 1.0); /* > 0: y' = y^2 blows up */
    return 0;
}

static const hl_port_def decay_ports[] = {
    {"y", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the state"},
};
static const hl_param_def decay_params[] = {
    {"lambda", "", -1.0, -HUGE_VAL, HUGE_VAL, 0, "< 0: y' = lambda*y; > 0: y' = lambda*y^2",
     NULL},
};

static hl_status decay_init(hl_comp *c)
{
    decay_state *s = c->state;
    s->lambda = c->par[0];
    s->y[0] = 1.0;
    hl_ode_def d = hl_ode_def_default();
    d.n = 1;
    d.rhs = decay_rhs;
    d.user = s;
    d.rtol = 1e-9;
    d.atol = 1e-12;
    hl_out(c, 0, s->y[0]);
    return hl_ode_create(c, &d, hl_time(c), s->y, &s->ode);
}

static hl_status decay_step(hl_comp *c, double t)
{
    decay_state *s = c->state;
    hl_status st = hl_ode_advance(s->ode, t, s->y);
    hl_out(c, 0, s->y[0]);
    return st;
}

static void decay_finish(hl_comp *c)
{
    decay_state *s = c->state;
    hl_ode_destroy(s->ode);
    s->ode = NULL;
}

static const hl_type decay_type = {
    .name = "test.ode_decay",
    .kind = HL_KIND_S,
    .summary = "y' = lambda*y (or lambda*y^2) through the continuous-state service",
    .ports = decay_ports,
    .nports = HL_COUNT(decay_ports),
    .params = decay_params,
    .nparams = HL_COUNT(decay_params),
    .state_size = sizeof(decay_state),
    .init = decay_init,
    .step = decay_step,
    .finish = decay_finish,
    .equations = "y' = lambda*y",
};

static int decay_open(fx *f, const char *name, const char *lambda, double stop)
{
    if (fx_open(f, name))
        return 1;
    if (hl_registry_add(f->r, &decay_type, "test", f->d) != HL_OK) {
        fx_close(f);
        return 1;
    }
    hl_def_comp *c = fx_add(f, "test.ode_decay", "dec");
    fx_set(f, c, "lambda", lambda);
    fx_log(f, "dec.y");
    fx_sim(f, 0.0, stop, 1e-3, 101);
    return 0;
}

/* y' = -2 y from 1: y(t) = exp(-2 t) within the tolerances, at every logged sample. */
static int test_ode_decay(void)
{
    fx f;
    ENSURE(decay_open(&f, "ode_decay", "-2", 2.0) == 0);
    ENSURE_OK(fx_run(&f), f.d);
    const double *t = fx_time(&f), *y = fx_var(&f, "dec.y");
    ENSURE(y);
    double err = 0.0;
    for (size_t i = 0; i < fx_n(&f); i++)
        err = fmax(err, fabs(y[i] - exp(-2.0 * t[i])));
    fprintf(stderr, "figure: max |y - exp(-2t)| = %.3g over 2 s\n", err);
    ENSURE(err < 1e-7);
    fx_close(&f);
    return 0;
}

/* y' = y^2 from 1 blows up at t = 1 s: the run stops there with a numeric failure whose
 * message names the component, says where in time, and keeps the samples before it. */
static int test_ode_failure(void)
{
    fx f;
    ENSURE(decay_open(&f, "ode_failure", "1", 2.0) == 0);
    hl_status s = fx_run(&f);
    ENSURE(s == HL_ERR_NUMERIC);
    tk_print_diag(f.d);
    ENSURE(tk_diag_has(f.d, "dec"));
    ENSURE(tk_diag_has(f.d, "continuous-state service"));
    ENSURE(tk_diag_has(f.d, "t = 0.99") || tk_diag_has(f.d, "t = 1"));
    size_t n = fx_n(&f);
    const double *t = fx_time(&f);
    ENSURE(n > 10 && t[n - 1] < 1.0);
    fx_close(&f);
    return 0;
}

/* Two mechanisms stepped on two threads (one SUNContext each) give the same results as
 * on one thread, bit for bit: every logged variable at every one of 501 samples. */
static int test_ode_threads(void)
{
    double res[2][2];
    size_t nvars[2] = {0, 0}, nsamples[2] = {0, 0};
    double *values[2] = {NULL, NULL};
    unsigned long long hash[2] = {0, 0};
    for (int th = 0; th < 2; th++) {
        fx f;
        ENSURE(rig_build(&f, "threads", p1_balance(10e5) - 20e5, 10e5, 4e5, 1) == 0);
        /* a second, independent rig */
        hl_def_comp *m2 = fx_add(&f, "mechanic.planar_mechanism", "mech2");
        fx_set(&f, m2, "gx_1", "1 m");
        fx_set(&f, m2, "m_1", "50 kg");
        fx_set(&f, m2, "phi0_1", "0.3 rad");
        fx_log(&f, "mech2.phi_1");
        fx_sim(&f, 0.0, 0.5, 1e-4, 501);
        hl_run_opts o = hl_run_opts_default();
        o.threads = th + 1;
        o.exact_threads = 1;
        ENSURE(f.st == HL_OK);
        ENSURE_OK(hl_model_init(f.m, &o), f.d);
        ENSURE(hl_model_threads_used(f.m) == th + 1);
        ENSURE_OK(hl_model_run(f.m), f.d);
        size_t n = fx_n(&f);
        res[th][0] = fx_var(&f, "mech.phi_1")[n - 1];
        res[th][1] = fx_var(&f, "mech2.phi_1")[n - 1];
        /* the whole run: every logged variable, every sample (time first) */
        nvars[th] = hl_results_nvars(f.m);
        nsamples[th] = n;
        values[th] = malloc((nvars[th] + 1) * n * sizeof(double));
        ENSURE(values[th]);
        memcpy(values[th], hl_results_time(f.m), n * sizeof(double));
        for (size_t i = 0; i < nvars[th]; i++)
            memcpy(values[th] + (i + 1) * n, hl_results_values(f.m, i), n * sizeof(double));
        hash[th] = hl_results_hash(f.m);
        fx_close(&f);
    }
    ENSURE(nvars[0] == nvars[1] && nsamples[0] == nsamples[1] && nsamples[0] == 501);
    size_t differ = 0;
    for (size_t k = 0; k < (nvars[0] + 1) * nsamples[0]; k++)
        differ += memcmp(&values[0][k], &values[1][k], sizeof(double)) != 0;
    fprintf(stderr, "figure: %zu variables x %zu samples, %zu values differ between 1 and 2 "
                    "threads; results hash %016llx, %016llx\n",
            nvars[0], nsamples[0], differ, hash[0], hash[1]);
    free(values[0]);
    free(values[1]);
    ENSURE(nvars[0] >= 3);
    ENSURE(differ == 0 && hash[0] == hash[1]);
    /* the free pendulum (no actuator) swings: 0.3 rad start, hinged at its end */
    fprintf(stderr, "figure: phi (1 thread) %.9g, %.9g; (2 threads) %.9g, %.9g\n",
            res[0][0], res[0][1], res[1][0], res[1][1]);
    ENSURE(res[0][0] == res[1][0] && res[0][1] == res[1][1]);
    ENSURE(res[0][1] < 0.3);
    return 0;
}

static const tk_test tests[] = {
    {"ode_decay", test_ode_decay},
    {"ode_failure", test_ode_failure},
    {"ode_threads", test_ode_threads},
    {"mech_static", test_mech_static},
    {"mech_frequency", test_mech_frequency},
    {"mech_cosim", test_mech_cosim},
    {"mech_end_stop", test_mech_end_stop},
    {"mech_fourbar_static", test_mech_fourbar_static},
    {"mech_fourbar_swing", test_mech_fourbar_swing},
    {"mech_loop_assembly", test_mech_loop_assembly},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
