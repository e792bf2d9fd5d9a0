/* hoplite — shared formulas of the pressure and check valves (header-only, no state of its
 * own: the caller keeps the filter state in its instance state).
 *
 * Pressures in Pa, flows in m^3/s, impedances in Pa*s/m^3. Flow coefficients x (Hopsan's
 * "equivalent spool position" of its pressure valves) are turbulent coefficients Ks of
 * q = Ks*sqrt(dp), in (m^3/s)/Pa^0.5. The restriction laws themselves, the cavitation
 * guard, the low-pass filter and the hysteresis are those of <hoplite/tlm.h>.
 */
#ifndef HOPLITE_VALVES_TLM_H
#define HOPLITE_VALVES_TLM_H

#include <math.h>

#include <hoplite/node.h>

#include <hoplite/tlm.h>

/* Hopsan's nominal pressure drop of its pressure valves (HydraulicPressureReliefValve,
 * HydraulicPressureCompensatingValve: mPnom = 7e6; HydraulicOverCenterValve: p_nom). */
#define VLV_P_NOM_DEFAULT 7.0e6

/* The low-pass step of hl_lowpass_step (hoplite/tlm.h) with its input and coefficient given
 * multiplied by a common factor e > 0: ue = e*u and ae = e*a. Multiplying the numerator and
 * denominator of its update by e gives
 *   y = (dt*(ue + e*u_prev) - (dt*e - ae)*y_prev) / (dt*e + ae),
 * so a caller whose u and a share a denominator e (relief_valve.c) skips dividing by it:
 * one division on the step's dependency chain instead of two. The stored input u = ue/e is
 * only read by the next step (off the chain). Equal to hl_lowpass_step(f, ue/e, dt, ae/e)
 * but for rounding. */
static inline double vlv_lowpass_step_scaled(hl_lowpass *f, double ue, double e, double dt,
                                             double ae, double lo, double hi)
{
    double y = (dt * (ue + e * f->u) - (dt * e - ae) * f->y) / (dt * e + ae);
    if (y >= hi)
        y = hi;
    else if (y <= lo)
        y = lo;
    f->y = y;
    f->u = ue / e;
    return y;
}

/* A check valve's law: turbulent flow P1 -> P2 when c1 > c2, none otherwise (Hopsan
 * HydraulicCheckValve). Evaluated again by hl_hyd_restriction()'s cavitation guard with the
 * vacuum-side c = 0, as Hopsan does. */
static inline double vlv_check_law(double ks, double c1, double c2, double zc_sum)
{
    return c1 > c2 ? hl_hyd_turbulent_flow(ks, c1, c2, zc_sum) : 0.0;
}

/* A closed restriction: no flow; used through hl_hyd_restriction() so that p = c with the
 * cavitation clamp at p >= 0. */
static inline double vlv_closed_law(double ks, double c1, double c2, double zc_sum)
{
    (void)ks;
    (void)c1;
    (void)c2;
    (void)zc_sum;
    return 0.0;
}

/* A pilot (signal-like) hydraulic port of a Q component: no flow, p = c clamped at >= 0
 * (Hopsan's P_OPEN, P_CLOSE, P_CONTROL, P_PILOT ports); the cavitation clamp keeps a NaN,
 * so that it reaches the kernel's check. */
static inline void vlv_pilot_port(double *n)
{
    n[HL_HYD_P] = hl_hyd_clamp0(n[HL_HYD_C]);
    n[HL_HYD_Q] = 0.0;
}

/* Smooth laminar-turbulent orifice law (hoplite's own, for the counterbalance valve):
 *   q = Ks*dp / (dp^2 + p_tr^2)^(1/4),
 * laminar q = Ks*dp/sqrt(p_tr) for |dp| << p_tr, turbulent q = Ks*sqrt(dp) for
 * |dp| >> p_tr; odd in dp, strictly increasing, smooth. p_tr > 0 in Pa. */
static inline double vlv_smooth_q(double ks, double p_tr, double dp)
{
    return ks * dp / sqrt(sqrt(dp * dp + p_tr * p_tr));
}

/* dq/d(dp) of vlv_smooth_q: Ks*(dp^2/2 + p_tr^2) / (dp^2 + p_tr^2)^(5/4) (> 0). */
static inline double vlv_smooth_dq(double ks, double p_tr, double dp)
{
    double s = dp * dp + p_tr * p_tr;
    return ks * (0.5 * dp * dp + p_tr * p_tr) / (s * sqrt(sqrt(s)));
}

/* q2 of the smooth law solved against the TLM lines p1 = c1 - Zc1*q2, p2 = c2 + Zc2*q2:
 * the root of g(q) = q - f(c1 - c2 - Zs*q), Zs = Zc1 + Zc2, which is unique because g is
 * strictly increasing. Bracketed Newton on [0, f(c1 - c2)] (mirrored for c1 < c2); at most
 * 60 iterations, relative tolerance 1e-13. With p_tr = 0 it is the exact turbulent
 * solution of hoplite/tlm.h. */
static inline double vlv_smooth_flow(double ks, double p_tr, double c1, double c2,
                                     double zc_sum)
{
    if (!(p_tr > 0.0))
        return hl_hyd_turbulent_flow(ks, c1, c2, zc_sum);
    double dc = c1 - c2;
    double sign = 1.0;
    if (dc < 0.0) {
        dc = -dc;
        sign = -1.0;
    }
    double hi = vlv_smooth_q(ks, p_tr, dc), lo = 0.0;
    if (!(hi > 0.0) || !(zc_sum > 0.0))
        return sign * hi;
    double q = hi;
    for (int it = 0; it < 60; it++) {
        double dp = dc - zc_sum * q;
        double g = q - vlv_smooth_q(ks, p_tr, dp);
        if (fabs(g) <= 1e-13 * hi)
            break;
        if (g > 0.0)
            hi = q;
        else
            lo = q;
        double qn = q - g / (1.0 + zc_sum * vlv_smooth_dq(ks, p_tr, dp));
        q = (qn > lo && qn < hi) ? qn : 0.5 * (lo + hi);
    }
    return sign * q;
}

/* The smooth-law restriction between n1 (P1) and n2 (P2) with the cavitation guard of
 * hl_hyd_restriction() (a port whose pressure comes out negative is solved again with c = Zc
 * = 0 there, then p is clamped at >= 0). Writes q and p at both nodes, q2 > 0 for P1 -> P2.
 * (hl_hyd_restriction() takes a one-coefficient law; this law has two, Ks and p_tr.) */
static inline void vlv_smooth_restriction(double ks, double p_tr, double *n1, double *n2)
{
    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC];
    double c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double q2 = vlv_smooth_flow(ks, p_tr, c1, c2, zc1 + zc2);
    double p1 = c1 - zc1 * q2;
    double p2 = c2 + zc2 * q2;
    if (hl_hyd_vacuum(p1, p2, &c1, &zc1, &c2, &zc2)) {
        q2 = vlv_smooth_flow(ks, p_tr, c1, c2, zc1 + zc2);
        p1 = c1 - zc1 * q2;
        p2 = c2 + zc2 * q2;
        p1 = hl_hyd_clamp0(p1);
        p2 = hl_hyd_clamp0(p2);
    }
    n1[HL_HYD_Q] = -q2;
    n1[HL_HYD_P] = p1;
    n2[HL_HYD_Q] = q2;
    n2[HL_HYD_P] = p2;
}

#endif
