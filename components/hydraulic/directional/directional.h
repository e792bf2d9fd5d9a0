/* hoplite — shared formulas of the directional valves (header-only, no global state).
 *
 * Units: positions in m, pressures in Pa, flows in m^3/s, impedances in Pa*s/m^3.
 * The flow laws themselves come from hoplite/tlm.h (hl_hyd_turbulent_flow); this header adds
 * what the spool valves share: Hopsan's second-order spool filter, the rate-limited spool,
 * the multi-path solve with its cavitation guard, and the steady-state flow force.
 */
#ifndef HOPLITE_DIRECTIONAL_H
#define HOPLITE_DIRECTIONAL_H

#include <math.h>

#include <hoplite/node.h>
#include <hoplite/tlm.h>

/* pi; M_PI is not part of ISO C. */
#define DV_PI 3.14159265358979323846

/* Parameter rows the spool valves share (valve_22.c, valve_32.c, valve_42.c, Hopsan's
 * Hydraulic22Valve, Hydraulic32DirectionalValve, Hydraulic42DirectionalValve), for tables
 * whose enum names these indices PAR_IN, PAR_CQ, PAR_RHO, PAR_D (then the opening
 * fractions, the valve's own) and PAR_XVMAX, PAR_OMEGA, PAR_DELTA, PAR_PROP. */
#define DV_ROWS_COMMAND(in_text)                                                              \
    [PAR_IN] = {"in", HL_UNIT_ANY, 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT, in_text, NULL},   \
    [PAR_CQ] = {"C_q", "", 0.67, 0.0, HUGE_VAL, HL_PAR_INPUT, "flow coefficient", NULL},      \
    [PAR_RHO] = {"rho", "kg/m^3", 890.0, 1e-6, HUGE_VAL, HL_PAR_INPUT, "oil density", NULL},  \
    [PAR_D] = {"d", "m", 0.01, 0.0, HUGE_VAL, HL_PAR_INPUT, "spool diameter", NULL}
#define DV_ROWS_SPOOL(prop_default, prop_text)                                                \
    [PAR_XVMAX] = {"x_vmax", "m", 0.01, 1e-12, HUGE_VAL, HL_PAR_INPUT,                       \
                   "maximum spool displacement", NULL},                                      \
    [PAR_OMEGA] = {"omega_h", "rad/s", 100.0, 1e-9, HUGE_VAL, 0, "spool resonance frequency", \
                   NULL},                                                                    \
    [PAR_DELTA] = {"delta_h", "", 1.0, 0.0, HUGE_VAL, 0, "spool damping factor", NULL},       \
    [PAR_PROP] = {"proportional", "", (prop_default), 0.0, 1.0, HL_PAR_INTEGER, prop_text, NULL}
/* The text of PAR_PROP of the 3/2 and 4/2 valves (on/off by default, as Hopsan's) */
#define DV_PROP_ONOFF_TEXT "0 on/off (Hopsan), 1 proportional: in is the spool position"

/* sqrt(2/rho)*pi*d*f*Cq: the coefficient that, times the opening (m), gives Ks of a spool
 * edge, q = Ks*sqrt(dp) [m^3/(s*Pa^0.5)] (Hopsan Hydraulic43Valve: Kc = Cq*f*pi*d*x*sqrt(2/rho)). */
static inline double dv_edge_ks(double cq, double f, double d, double rho, double x_open)
{
    return cq * f * DV_PI * d * x_open * sqrt(2.0 / rho);
}

static inline double dv_clamp(double x, double lo, double hi)
{
    if (x > hi)
        return hi;
    if (x < lo)
        return lo;
    return x;
}

/* Second-order low-pass G(s) = 1 / (1 + 2*delta/omega*s + s^2/omega^2) with Hopsan's
 * bilinear (Tustin) discretisation and output clamp (Hopsan SecondOrderTransferFunction):
 *   a0 = dt^2,  a1 = 2*dt^2,  a2 = dt^2
 *   b0 = dt^2 + 4*delta*dt/omega + 4/omega^2,  b1 = 2*dt^2 - 8/omega^2,
 *   b2 = dt^2 - 4*delta*dt/omega + 4/omega^2
 *   y  = (a0*u + a1*u[-1] + a2*u[-2] - b1*y[-1] - b2*y[-2]) / b0, clamped to [min, max];
 * the delayed outputs hold the clamped value, the delayed inputs the unclamped input. Hopsan
 * starts it with u[-1] = u[-2] = y0 and y[-1] = y[-2] = clamp(y0). The division by b0 is a
 * multiplication by 1/b0 here (an ulp from Hopsan's quotient; the divider's latency is on
 * the path from the spool command to every flow of the valve). */
typedef struct dv_tf2 {
    double a0, a1, a2, b0, b1, b2, rb0;
    double u1, u2, y1, y2;
    double value;
    double lo, hi;
} dv_tf2;

static inline void dv_tf2_init(dv_tf2 *f, double dt, double omega, double delta, double y0,
                               double lo, double hi)
{
    double dt2 = dt * dt, w2 = omega * omega;
    f->a0 = dt2;
    f->a1 = 2.0 * dt2;
    f->a2 = dt2;
    f->b0 = dt2 + 4.0 * delta * dt / omega + 4.0 / w2;
    f->b1 = 2.0 * dt2 - 8.0 / w2;
    f->b2 = dt2 - 4.0 * delta * dt / omega + 4.0 / w2;
    f->rb0 = 1.0 / f->b0;
    f->lo = lo;
    f->hi = hi;
    f->u1 = y0;
    f->u2 = y0;
    f->value = y0;
    f->y1 = dv_clamp(y0, lo, hi);
    f->y2 = f->y1;
}

static inline double dv_tf2_update(dv_tf2 *f, double u)
{
    double y = (f->a0 * u + f->a1 * f->u1 + f->a2 * f->u2 - f->b1 * f->y1 - f->b2 * f->y2) * f->rb0;
    y = dv_clamp(y, f->lo, f->hi);
    f->u2 = f->u1;
    f->u1 = u;
    f->y2 = f->y1;
    f->y1 = y;
    f->value = y;
    return y;
}

/* The spool of the on/off and proportional 2/2, 3/2 and 4/2 valves (Hopsan
 * Hydraulic22Valve, Hydraulic32DirectionalValve, Hydraulic42DirectionalValve): the command
 * `in` clamped to [0, x_vmax] (proportional) or x_vmax when in > 0.5 else 0 (on/off),
 * through the second-order filter clamped to [0, x_vmax]. dv_spool_start() starts the
 * filter at xv0 (clamped; a non-finite one is 0) and returns that start position. */
static inline double dv_spool_start(dv_tf2 *tf, double dt, double omega, double delta,
                                    double xv0, double xvmax)
{
    xv0 = dv_clamp(xv0, 0.0, xvmax);
    if (!isfinite(xv0))
        xv0 = 0.0;
    dv_tf2_init(tf, dt, omega, delta, xv0, 0.0, xvmax);
    return xv0;
}

static inline double dv_spool_step(dv_tf2 *tf, double in, double xvmax, int proportional)
{
    double u;
    if (proportional)
        u = dv_clamp(in, 0.0, xvmax);
    else
        u = in > 0.5 ? xvmax : 0.0;
    return dv_tf2_update(tf, u);
}

/* Rate-limited spool (hoplite extension, the forklift thesis section 5.1.2): the spool
 * follows its command at most at r_rise (m/s) while it moves away from the centre
 * (|x| grows) and at most at r_fall (m/s) while it moves back towards the centre. A move
 * that crosses the centre in one step is limited at r_fall. Clamped to [lo, hi]. */
static inline double dv_rate_limit(double x, double cmd, double r_rise, double r_fall,
                                   double dt, double lo, double hi)
{
    double dx = cmd - x;
    int away = (x >= 0.0 && dx > 0.0) || (x <= 0.0 && dx < 0.0);
    double rmax = (away ? r_rise : r_fall) * dt;
    if (dx > rmax)
        dx = rmax;
    else if (dx < -rmax)
        dx = -rmax;
    return dv_clamp(x + dx, lo, hi);
}

/* One restriction of a multi-path valve: flow from port `from` to port `to`,
 * q = ks*sqrt(p_from - p_to) (mirrored for reverse flow). */
typedef struct dv_path {
    int from, to;
    double ks;
} dv_path;

enum { DV_MAXPORTS = 4 };

/* Solve npaths turbulent restrictions between nports hydraulic nodes n[] (Hopsan
 * Hydraulic43Valve, Hydraulic32DirectionalValve, Hydraulic42DirectionalValve):
 *   q_path = hl_hyd_turbulent_flow(ks, c_from, c_to, Zc_from + Zc_to)  (exact TLM solution)
 *   q_port = sum(q_path into the port) - sum(q_path out of the port)   (out of the valve > 0)
 *   p_port = c_port + Zc_port*q_port
 * Cavitation guard as Hopsan's valves: if any port pressure comes out negative, that port's
 * c and Zc are taken as zero and all paths are solved again; pressures still negative after
 * that are clamped at 0 (as hl_hyd_restriction() in hoplite/tlm.h). Writes q and p of every
 * port. */
static inline void dv_solve(double *const *n, int nports, const dv_path *paths, int npaths)
{
    double c[DV_MAXPORTS], zc[DV_MAXPORTS], q[DV_MAXPORTS], p[DV_MAXPORTS];
    for (int i = 0; i < nports; i++) {
        c[i] = n[i][HL_HYD_C];
        zc[i] = n[i][HL_HYD_ZC];
    }
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < nports; i++)
            q[i] = 0.0;
        for (int k = 0; k < npaths; k++) {
            /* a closed edge carries no flow (the law gives +-0); skipping it saves a sqrt
             * for half the edges of a closed-centre spool */
            if (paths[k].ks == 0.0)
                continue;
            int a = paths[k].from, b = paths[k].to;
            double qk = hl_hyd_turbulent_flow(paths[k].ks, c[a], c[b], zc[a] + zc[b]);
            q[a] -= qk;
            q[b] += qk;
        }
        int cav = 0;
        for (int i = 0; i < nports; i++) {
            p[i] = c[i] + zc[i] * q[i];
            if (pass == 0 && p[i] < 0.0) {
                c[i] = 0.0;
                zc[i] = 0.0;
                cav = 1;
            }
        }
        if (!cav)
            break;
    }
    for (int i = 0; i < nports; i++) {
        /* explicit test, not fmax(): a NaN must reach the kernel's check, not become 0 */
        if (p[i] < 0.0)
            p[i] = 0.0;
        n[i][HL_HYD_Q] = q[i];
        n[i][HL_HYD_P] = p[i];
    }
}

/* dv_solve() for the 4/3 valve's four edges P->A, P->B, A->T, B->T on nodes n[0..3] =
 * P, T, A, B with edge coefficients ks[4], written out for the hot path: the same flows,
 * sums (in the same order), cavitation guard and clamp as dv_solve() with those four
 * paths, so the results are bit-identical. Scalars, not arrays, so that everything stays
 * in registers. */
static inline double dv_edge4(double ks, double c1, double c2, double zc_sum)
{
    /* a closed edge carries no flow (the law gives +-0); skipping it saves a square root */
    return ks == 0.0 ? 0.0 : hl_hyd_turbulent_flow(ks, c1, c2, zc_sum);
}

static inline void dv_solve4(double *const *n, const double *ks)
{
    double *nP = n[0], *nT = n[1], *nA = n[2], *nB = n[3];
    double cP = nP[HL_HYD_C], cT = nT[HL_HYD_C], cA = nA[HL_HYD_C], cB = nB[HL_HYD_C];
    double zP = nP[HL_HYD_ZC], zT = nT[HL_HYD_ZC], zA = nA[HL_HYD_ZC], zB = nB[HL_HYD_ZC];
    double qpa = dv_edge4(ks[0], cP, cA, zP + zA), qpb = dv_edge4(ks[1], cP, cB, zP + zB);
    double qat = dv_edge4(ks[2], cA, cT, zA + zT), qbt = dv_edge4(ks[3], cB, cT, zB + zT);
    double qP = -qpa - qpb, qA = qpa - qat, qB = qpb - qbt, qT = qat + qbt;
    double pP = cP + zP * qP, pT = cT + zT * qT, pA = cA + zA * qA, pB = cB + zB * qB;
    if (pP < 0.0 || pT < 0.0 || pA < 0.0 || pB < 0.0) {
        /* cavitation: the ports below zero see vacuum (c = Zc = 0), solved again */
        if (pP < 0.0)
            cP = zP = 0.0;
        if (pT < 0.0)
            cT = zT = 0.0;
        if (pA < 0.0)
            cA = zA = 0.0;
        if (pB < 0.0)
            cB = zB = 0.0;
        qpa = dv_edge4(ks[0], cP, cA, zP + zA);
        qpb = dv_edge4(ks[1], cP, cB, zP + zB);
        qat = dv_edge4(ks[2], cA, cT, zA + zT);
        qbt = dv_edge4(ks[3], cB, cT, zB + zT);
        qP = -qpa - qpb;
        qA = qpa - qat;
        qB = qpb - qbt;
        qT = qat + qbt;
        pP = cP + zP * qP;
        pT = cT + zT * qT;
        pA = cA + zA * qA;
        pB = cB + zB * qB;
    }
    /* a NaN stays NaN through the clamp, for the kernel's check */
    nP[HL_HYD_Q] = qP;
    nP[HL_HYD_P] = hl_hyd_clamp0(pP);
    nT[HL_HYD_Q] = qT;
    nT[HL_HYD_P] = hl_hyd_clamp0(pT);
    nA[HL_HYD_Q] = qA;
    nA[HL_HYD_P] = hl_hyd_clamp0(pA);
    nB[HL_HYD_Q] = qB;
    nB[HL_HYD_P] = hl_hyd_clamp0(pB);
}

/* Steady-state flow force of one metering edge (Merritt, Hydraulic Control Systems, 1967,
 * section 5.6): F = 2*Cq*Cv*A*|dp|*cos(theta) with Cv = 1 and A = f*pi*d*x_open; it always
 * acts to close the edge. N. */
static inline double dv_edge_force(double cq, double f, double d, double x_open, double dp,
                                   double cos_theta)
{
    return 2.0 * cq * f * DV_PI * d * x_open * fabs(dp) * cos_theta;
}

#endif
