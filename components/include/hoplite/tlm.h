/* hoplite — the TLM laws of components, for built-in and plug-in types alike (header only,
 * no state: a filter's state is a field of the caller's instance state).
 *
 * The built-in library includes this header as plug-ins do (docs/plugins.md, "The TLM
 * laws"), so a plug-in's restriction computes bit for bit what a built-in one does.
 *
 * Hydraulic restrictions (hl_hyd_*): pressures in Pa, flows in m^3/s, impedances in
 * Pa*s/m^3. The flow returned is q2, positive from port 1 through the restriction to
 * port 2 (out of the Q component into the C component at P2, node.h); q1 = -q2.
 */
#ifndef HOPLITE_TLM_H
#define HOPLITE_TLM_H

#include <math.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <hoplite/node.h>

#ifdef __cplusplus
extern "C" {
#endif

/* x > 0 ? x : 0, i.e. max(x, 0) with a NaN giving 0 (as fmax(x, 0.0); fmax() itself is a
 * library call under IEEE semantics, which made it a large part of a spool valve's step).
 * On SSE2 one MAXSD: MAXSD(a, b) is a > b ? a : b, its second operand when they are
 * unordered or equal (so -0 gives +0), and it raises "invalid" for a NaN as the comparison
 * does: the same value and flags as the test, without a branch to mispredict. With GCC
 * or Clang on x86-64 the instruction is written directly: the intrinsic first clears the
 * upper half of the register (_mm_set_sd), one more instruction per call. */
static inline double hl_hyd_pos(double x)
{
#if defined(__SSE2__) && defined(__x86_64__) && defined(__GNUC__)
    __asm__("maxsd %1, %0" : "+x"(x) : "x"(0.0));
    return x;
#elif defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
    return x > 0.0 ? x : 0.0;
#endif
}

/* p < 0 ? 0 : p, the cavitation clamp: a NaN stays NaN (it must reach the kernel's check,
 * not become 0) and -0 stays -0. On SSE2 MAXSD(0, p), which is exactly that (see
 * hl_hyd_pos). */
static inline double hl_hyd_clamp0(double p)
{
#if defined(__SSE2__) && defined(__x86_64__) && defined(__GNUC__)
    double z = 0.0;
    __asm__("maxsd %1, %0" : "+x"(z) : "x"(p));
    return z;
#elif defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_setzero_pd(), _mm_set_sd(p)));
#else
    return p < 0.0 ? 0.0 : p;
#endif
}

/* Laminar restriction q = Kc*(p1 - p2), solved against the lines p1 = c1 - Zc1*q2 and
 * p2 = c2 + Zc2*q2 (Hopsan HydraulicLaminarOrifice):
 *   q2 = Kc*(c1 - c2) / (1 + Kc*(Zc1 + Zc2)).
 * kc in m^3/(s*Pa) (>= 0), zc_sum = Zc1 + Zc2. */
static inline double hl_hyd_laminar_flow(double kc, double c1, double c2, double zc_sum)
{
    /* kc = 0 (a cylinder without leakage): the same +-0 as the formula, no division */
    if (kc == 0.0)
        return kc * (c1 - c2);
    return kc * (c1 - c2) / (1.0 + kc * zc_sum);
}

/* Turbulent restriction q = Ks*sqrt(|p1 - p2|)*sign(p1 - p2), solved exactly against the
 * lines (TLM_NOTES "Common discretisations", Hopsan TurbulentFlowFunction): with
 * K = Ks*(Zc1 + Zc2),
 *   q2 =  Ks*(sqrt(c1 - c2 + K^2/4) - K/2)   when c1 > c2,
 *   q2 = -Ks*(sqrt(c2 - c1 + K^2/4) - K/2)   otherwise.
 * ks in m^3/(s*Pa^0.5) (>= 0), zc_sum = Zc1 + Zc2. */
static inline double hl_hyd_turbulent_flow(double ks, double c1, double c2, double zc_sum)
{
    double k = ks * zc_sum;
    double k2 = 0.25 * k * k;
    if (c1 > c2)
        return ks * (sqrt(c1 - c2 + k2) - 0.5 * k);
    return ks * (0.5 * k - sqrt(c2 - c1 + k2));
}

/* A flow law of a restriction: q2 from coefficient k, the wave variables and Zc1 + Zc2. */
typedef double (*hl_hyd_flow_law)(double k, double c1, double c2, double zc_sum);

/* The first half of the cavitation guard (TLM_NOTES "Common discretisations"): after a
 * solve gave the port pressures p1 and p2, a port whose pressure came out negative sees
 * vacuum, its wave variable c and impedance Zc taken as 0. Returns nonzero when one did:
 * the caller then solves again with the new c, Zc and clamps the pressures at >= 0. */
static inline int hl_hyd_vacuum(double p1, double p2, double *c1, double *zc1, double *c2,
                                double *zc2)
{
    if (p1 < 0.0) {
        *c1 = 0.0;
        *zc1 = 0.0;
    }
    if (p2 < 0.0) {
        *c2 = 0.0;
        *zc2 = 0.0;
    }
    return p1 < 0.0 || p2 < 0.0;
}

/* Solve a two-port restriction between hydraulic nodes n1 (P1) and n2 (P2) and write q and
 * p at both: q2 = law(k, ...), q1 = -q2, p = c + Zc*q (node.h).
 * Cavitation guard (Hopsan HydraulicLaminarOrifice / HydraulicTurbulentOrifice; TLM_NOTES
 * "Common discretisations"): if either pressure comes out negative, that port's c and Zc
 * are taken as zero (the port sees vacuum), the flow is solved again, and both pressures
 * are clamped at >= 0. */
static inline void hl_hyd_restriction(hl_hyd_flow_law law, double k, double *n1, double *n2)
{
    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC];
    double c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double q2 = law(k, c1, c2, zc1 + zc2);
    double p1 = c1 - zc1 * q2;
    double p2 = c2 + zc2 * q2;
    if (hl_hyd_vacuum(p1, p2, &c1, &zc1, &c2, &zc2)) {
        q2 = law(k, c1, c2, zc1 + zc2);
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

/* State of a first-order low-pass 1/(1 + s/wc): the previous input and (clamped) output. */
typedef struct hl_lowpass {
    double u, y;
} hl_lowpass;

/* One step of 1/(1 + s/wc) by the bilinear (Tustin) transform, output clamped to [lo, hi];
 * the clamped output and the unclamped input are stored (Hopsan FirstOrderTransferFunction
 * with num = {1, 0}, den = {1, 1/wc}, its update()):
 *   y = (dt*(u + u_prev) - (dt - 2/wc)*y_prev) / (dt + 2/wc).
 * It takes a = 2/wc in s (2*tao for wc = 1/tao), which the callers form without a
 * division; dt in s. a may change from step to step (Hopsan's setNumDen). */
static inline double hl_lowpass_step(hl_lowpass *f, double u, double dt, double a, double lo,
                                     double hi)
{
    double y = (dt * (u + f->u) - (dt - a) * f->y) / (dt + a);
    if (y >= hi)
        y = hi;
    else if (y <= lo)
        y = lo;
    f->y = y;
    f->u = u;
    return y;
}

/* Backlash hysteresis of width xh around xs, from the previous output xd (Hopsan
 * ValveHysteresis::getValue): xd is moved just enough to lie in [xs - xh/2, xs + xh/2].
 * Any unit, the same for the three. */
static inline double hl_hysteresis(double xs, double xh, double xd)
{
    if (xd < xs - 0.5 * xh)
        return xs - 0.5 * xh;
    if (xd > xs + 0.5 * xh)
        return xs + 0.5 * xh;
    return xd;
}

#ifdef __cplusplus
}
#endif
#endif
