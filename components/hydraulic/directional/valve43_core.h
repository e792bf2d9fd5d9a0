/* hoplite — the 4/3 spool valve shared by hydraulic.valve_43 and hydraulic.valve_43_ls.
 *
 * Both types list the parameters below first and in this order (Hopsan Hydraulic43Valve's
 * order, then hoplite's extensions); the LS valve appends its own after them.
 * Equations and sources: see valve_43.c.
 */
#ifndef HOPLITE_VALVE43_CORE_H
#define HOPLITE_VALVE43_CORE_H

#include <math.h>

#include <hoplite/component.h>

#include "directional.h"

enum {
    V43_IN, V43_CQ, V43_RHO, V43_D, V43_FPA, V43_FPB, V43_FAT, V43_FBT,
    V43_XPA, V43_XPB, V43_XAT, V43_XBT, V43_XVMAX, V43_OMEGA, V43_DELTA,
    V43_SPOOL, V43_RRISE, V43_RFALL, V43_FF, V43_KS, V43_THETA,
    V43_NPARAMS
};

/* node order inside the core: supply, tank, load ports */
enum { V43_NP, V43_NT, V43_NA, V43_NB };

/* Parameter rows shared by both tables; `rho_def` is the type's Hopsan default density. */
#define V43_PARAM_ROWS(rho_def)                                                               \
    {"in", "m", 0.0, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,                                       \
     "spool position command (clamped to +-x_vmax)", NULL},                                   \
    {"C_q", "", 0.67, 0.0, HUGE_VAL, HL_PAR_INPUT, "flow coefficient", NULL},                \
    {"rho", "kg/m^3", (rho_def), 1e-6, HUGE_VAL, HL_PAR_INPUT, "oil density", NULL},         \
    {"d", "m", 0.01, 0.0, HUGE_VAL, HL_PAR_INPUT, "spool diameter", NULL},                   \
    {"f_pa", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,                                           \
     "fraction of the spool circumference opening P-A", NULL},                                \
    {"f_pb", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,                                           \
     "fraction of the spool circumference opening P-B", NULL},                                \
    {"f_at", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,                                           \
     "fraction of the spool circumference opening A-T", NULL},                                \
    {"f_bt", "", 1.0, 0.0, HUGE_VAL, HL_PAR_INPUT,                                           \
     "fraction of the spool circumference opening B-T", NULL},                                \
    {"x_pa", "m", -1e-6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,                                  \
     "overlap P-A (negative: underlap, open at centre)", NULL},                               \
    {"x_pb", "m", -1e-6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,                                  \
     "overlap P-B (negative: underlap, open at centre)", NULL},                               \
    {"x_at", "m", -1e-6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,                                  \
     "overlap A-T (negative: underlap, open at centre)", NULL},                               \
    {"x_bt", "m", -1e-6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,                                  \
     "overlap B-T (negative: underlap, open at centre)", NULL},                               \
    {"x_vmax", "m", 0.01, 1e-12, HUGE_VAL, HL_PAR_INPUT, "maximum spool displacement", NULL}, \
    {"omega_h", "rad/s", 100.0, 1e-9, HUGE_VAL, 0,                                           \
     "spool resonance frequency (low-pass spool)", NULL},                                     \
    {"delta_h", "", 1.0, 0.0, HUGE_VAL, 0, "spool damping factor (low-pass spool)", NULL},   \
    {"spool_model", "", 0.0, 0.0, 1.0, HL_PAR_INTEGER,                                       \
     "spool dynamics: 0 second-order low-pass (Hopsan), 1 rate limiter", NULL},               \
    {"r_rise", "m/s", 1.0, 1e-12, HUGE_VAL, HL_PAR_INPUT,                                    \
     "rate limiter: spool speed away from the centre", NULL},                                 \
    {"r_fall", "m/s", 1.0, 1e-12, HUGE_VAL, HL_PAR_INPUT,                                    \
     "rate limiter: spool speed back towards the centre", NULL},                              \
    {"flow_force", "", 0.0, 0.0, 1.0, HL_PAR_INTEGER,                                        \
     "1: the flow force F_s/k_s shifts the spool command (off in Hopsan)", NULL},             \
    {"k_s", "N/m", 1.0e6, 1e-9, HUGE_VAL, HL_PAR_INPUT,                                      \
     "spool centring stiffness the flow force acts against", NULL},                           \
    {"theta_jet", "rad", 1.2042771838760873, 0.0, 1.5707963267948966, 0,                 \
     "jet angle of the metering edges (69 degrees)", NULL}

typedef struct v43_state {
    dv_tf2 tf;     /* low-pass spool, limits fixed at init as Hopsan */
    double xv;     /* spool position of the last step, m */
    double cos_th; /* cos(theta_jet) */
    /* Per edge PA, PB, AT, BT: kq = C_q*f*pi*d*sqrt(2/rho) (m^4/(s*kg^0.5)) and
     * kf = 2*C_q*f*pi*d*cos(theta) (m); then Ks = kq*x and F = kf*x*|dp|, the products of
     * dv_edge_ks() and dv_edge_force() grouped otherwise (an ulp). Computed at init, and
     * again every step when one of C_q, rho, d, f_* follows a signal (live). */
    double kq[4], kf[4];
    int live;
} v43_state;

static inline void v43_coefs(const hl_comp *c, v43_state *s)
{
    static const int fpar[4] = {V43_FPA, V43_FPB, V43_FAT, V43_FBT};
    double cq = hl_pin(c, V43_CQ), d = hl_pin(c, V43_D);
    double sq = sqrt(2.0 / hl_pin(c, V43_RHO));
    for (int e = 0; e < 4; e++) {
        double f = hl_pin(c, fpar[e]);
        s->kq[e] = cq * f * DV_PI * d * sq;
        s->kf[e] = 2.0 * cq * f * DV_PI * d * s->cos_th;
    }
}

/* Initial spool position: the start value of the xv output, clamped (Hopsan initialize()). */
static inline void v43_init(hl_comp *c, v43_state *s, int port_xv, int port_fs)
{
    double xvmax = hl_pin(c, V43_XVMAX);
    double xv0 = dv_clamp(hl_start(c, port_xv, 0, HL_SIG_VALUE), -xvmax, xvmax);
    if (!isfinite(xv0))
        xv0 = 0.0;
    dv_tf2_init(&s->tf, c->dt, c->par[V43_OMEGA], c->par[V43_DELTA], xv0, -xvmax, xvmax);
    s->xv = xv0;
    s->cos_th = cos(c->par[V43_THETA]);
    static const int coef_par[] = {V43_CQ, V43_RHO, V43_D, V43_FPA, V43_FPB, V43_FAT, V43_FBT};
    s->live = 0;
    for (size_t i = 0; i < sizeof coef_par / sizeof coef_par[0]; i++)
        s->live |= hl_pin_live(c, coef_par[i]);
    v43_coefs(c, s);
    hl_out(c, port_xv, xv0);
    hl_out(c, port_fs, 0.0);
}

/* One step of the 4/3 valve on nodes n[V43_NP..V43_NB]; returns the spool position. */
static inline double v43_step(hl_comp *c, v43_state *s, double *const n[4], int port_xv,
                              int port_fs)
{
    if (s->live)
        v43_coefs(c, s);
    double x_pa = hl_pin(c, V43_XPA), x_pb = hl_pin(c, V43_XPB);
    double x_at = hl_pin(c, V43_XAT), x_bt = hl_pin(c, V43_XBT);
    double xvmax = hl_pin(c, V43_XVMAX);
    const double *kq = s->kq, *kf = s->kf;

    /* Flow force of the last step's openings and port pressures (explicit), positive
     * towards +xv: each edge pushes to close itself (dv_edge_force). */
    double x0 = s->xv;
    double pp = n[V43_NP][HL_HYD_P], pt = n[V43_NT][HL_HYD_P];
    double pa = n[V43_NA][HL_HYD_P], pb = n[V43_NB][HL_HYD_P];
    double fs = -kf[0] * hl_hyd_pos(x0 - x_pa) * fabs(pp - pa)
                + kf[1] * hl_hyd_pos(-x0 - x_pb) * fabs(pp - pb)
                + kf[2] * hl_hyd_pos(-x0 - x_at) * fabs(pa - pt)
                - kf[3] * hl_hyd_pos(x0 - x_bt) * fabs(pb - pt);

    double xin = dv_clamp(hl_pin(c, V43_IN), -xvmax, xvmax);
    if (c->par[V43_FF] != 0.0)
        xin = dv_clamp(xin + fs / hl_pin(c, V43_KS), -xvmax, xvmax);

    double xv;
    if (c->par[V43_SPOOL] != 0.0)
        xv = dv_rate_limit(x0, xin, hl_pin(c, V43_RRISE), hl_pin(c, V43_RFALL), c->dt, -xvmax,
                           xvmax);
    else
        xv = dv_tf2_update(&s->tf, xin);
    s->xv = xv;

    const double ks[4] = {kq[0] * hl_hyd_pos(xv - x_pa), kq[1] * hl_hyd_pos(-xv - x_pb),
                          kq[2] * hl_hyd_pos(-xv - x_at), kq[3] * hl_hyd_pos(xv - x_bt)};
    dv_solve4(n, ks);
    hl_out(c, port_xv, xv);
    hl_out(c, port_fs, fs);
    return xv;
}

#define V43_EQUATIONS                                                                         \
    "xin = clamp(in, -x_vmax, x_vmax) [+ F_s/k_s if flow_force]; "                             \
    "xv = LP2(xin), 1/(1 + 2*delta_h/omega_h*s + s^2/omega_h^2), bilinear, clamped to "        \
    "+-x_vmax (spool_model 0) or rate-limited at r_rise away from / r_fall towards the "        \
    "centre (spool_model 1); x_PA = max(xv - x_pa, 0), x_PB = max(-xv - x_pb, 0), "             \
    "x_AT = max(-xv - x_at, 0), x_BT = max(xv - x_bt, 0); Ks_ij = C_q*f_ij*pi*d*x_ij*"          \
    "sqrt(2/rho); q_ij = Ks_ij*(sqrt(c_i - c_j + K^2/4) - K/2), K = Ks_ij*(Zc_i + Zc_j) "       \
    "(mirrored for c_j > c_i); qP = -qPA - qPB, qA = qPA - qAT, qB = qPB - qBT, "               \
    "qT = qAT + qBT; p = c + Zc*q, cavitation guard; F_s = sum of -+2*C_q*f_ij*pi*d*x_ij*"      \
    "|dp_ij|*cos(theta_jet), each edge closing itself  [Hopsan Hydraulic43Valve, "            \
    "SecondOrderTransferFunction, TurbulentFlowFunction; Merritt 1967 section 5.6]"

#endif
