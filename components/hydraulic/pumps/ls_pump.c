/* hydraulic.ls_pump — a pressure-controlled variable pump with a load-sensing port
 * (Q component).
 *
 * Model (Hopsan HydraulicPressureControlledPump, by Petter Krus; TLM_NOTES "Pressure-
 * controlled (load-sensing) pump"). P1 suction, P2 delivery (q2 > 0 delivered), PREF the
 * load-sensing port (read only: q = 0, p = its c). The displacement regulator holds
 *   p2 = p_set - r_p*qp,   p_set = p_dif + c_ref       (margin, "differential" limiter)
 * in steady state, where qp is the pump flow before leakage and r_p its static droop.
 * hoplite's absolute limiter (off by default): p_set = min(p_dif + c_ref, p_max), the
 * pressure cut-off of a real LS pump. With PREF unconnected, c_ref is its start pressure
 * (1 bar) and the pump is a plain pressure-controlled pump at p_dif + 1 bar.
 * Per step, with movement ratio m = omega_p/125 (Hopsan's nominal 125 rad/s), pnom = 7 MPa:
 *   qmaxl = q_max*m, qminl = q_min*m
 *   l_pe  = l_p*sqrt(pnom/p2_o)*125/(omega_p + 0.001)     (p2_o >= 1 Pa, previous step)
 *   gamma = 1/(C_lp*(Zc1 + Zc2) + 1)
 *   c1e   = ((C_lp*Zc2 + 1)*c1 + C_lp*Zc1*c2)*gamma,  c2e = ((C_lp*Zc1 + 1)*c2 + C_lp*Zc2*c1)*gamma
 *   den   = l_pe + r_p*tao_v + Zc2*gamma/omega_p1
 *   u     = p_set - c2e
 *   y     = F(u): (1 + s/omega_p1) / (g1*s^2 + s + g2), g1 = l_pe*tao_v/den,
 *           g2 = (r_p + Zc2*gamma)/den, bilinear (Tustin) transform; the rate of y limited to
 *           [vmin, vmax] = qmaxl*den*sqrt(|p2_o - 1e5|/pnom)*[-1/sqrt(t_m), 1/sqrt(t_p)],
 *           y limited to [qminl*den, qmaxl*den] (Hopsan's fltppu)
 *   qp    = y/den, then limited to [-c2/Zc2, c1/Zc1] (lower bound first; a port with
 *           Zc = 0 sets no bound): Hopsan's cavitation guard, which keeps p1, p2 >= 0
 *           through the flow instead of clamping the pressures
 *   p1    = c1e - Zc1*gamma*qp,  p2 = c2e + Zc2*gamma*qp
 *   q2    = qp - C_lp*(p2 - p1), q1 = -q2
 *   eps   = q2/qmaxl,  a' = a + omega_p*dt  (a = 0 at initialise, Hopsan)
 * Initialise (Hopsan): q2 = q_max*eps_0*m with eps_0 the start value of eps (default 1),
 * the filter starts at rest at y0 = q2*den, u0 = the control error of the start values.
 * The flow limit is that of Hopsan 2.x (the source with the comment "Limit flow to
 * indirectly limit pressures"); an older HydraulicPressureControlledPump clamped p1, p2 at 0
 * and q2 to one sign instead. The validation case load-sensing-system (Hopsan 2.20), whose
 * pump line cavitates when four cylinders retract at once (t = 2.447 s), follows the flow
 * limit to 3e-7 and departs by 10 % with the clamps.
 * Evaluation: the parameter-only factors (1/dt, 2/(omega_p1*dt), 1/sqrt(pnom*t_p), ...) are
 * kept until a parameter changes, and each step divides by den and g once and multiplies,
 * where Hopsan divides 20 times; results differ from Hopsan's order by ulps (the
 * load-sensing-system case agrees to 3e-7 either way).
 * Units: l_p is a regulator inductance [Pa*s^2/m^3], r_p a static droop [Pa*s/m^3].
 * Check: tests/lib/pumps/test_pumps.c (ls_margin, ls_absolute, ls_droop).
 */
#include <math.h>

#include <hoplite/component.h>

#include "pumps_types.h"

enum { P1, P2, PREF, OUT_EPS, OUT_A };
enum {
    PAR_PDIF,
    PAR_OMEGA,
    PAR_QMAX,
    PAR_LP,
    PAR_RP,
    PAR_OMEGA1,
    PAR_CLP,
    PAR_TAOV,
    PAR_TP,
    PAR_TM,
    PAR_QMIN,
    PAR_PMAX
};

#define LS_PNOM 7.0e6       /* Pa, Hopsan's nominal pressure of l_p */
#define LS_MOVEMENTNOM 125.0 /* rad/s, Hopsan's nominal speed of q_max */

/* What a step derives from parameters alone, formed again only when one of them changes
 * (they are signal inputs, usually constant): the divider and the square root are the
 * slowest units of a step, and Hopsan's form takes 20 divisions and 3 roots per step. */
enum { LK_DT, LK_WP1, LK_TP, LK_TM, LK_QMAXL, LK_MOVEMENT, LK_LP, LK_N };
typedef struct {
    double key[LK_N]; /* dt, omega_p1, t_p, t_m, qmaxl, omega_p, l_p of the values below */
    double ws;        /* 1/dt, 1/s */
    double alf1;      /* 2/(omega_p1*dt) */
    double rwp1;      /* 1/omega_p1, s */
    double stp, stm;  /* 1/sqrt(pnom*t_p), 1/sqrt(pnom*t_m), 1/(sqrt(Pa)*sqrt(s)) */
    double rqmaxl;    /* 1/qmaxl, s/m^3 */
    double lpk;       /* l_p*sqrt(pnom)*125/(omega_p + 0.001), to be divided by sqrt(p2) */
} ls_coef;

typedef struct {
    double y1, y2, u1, u2, yd, ud; /* regulator filter memory (Hopsan's fltppu) */
    double a;                      /* shaft angle, rad */
    double key_clp, key_zs, gamma; /* gamma of the last (C_lp, Zc1 + Zc2) */
    int live_pars; /* a parameter of ls_coef follows a signal (compare its key every step) */
    int update;    /* compare the key in this step: the first, then every step if live */
    ls_coef k;
} ls_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "suction port (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "delivery port (q2 > 0 delivered)"},
    [PREF] = {"PREF", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_OPTIONAL, NULL,
              "load-sensing (reference) pressure; takes no flow"},
    [OUT_EPS] = {"eps", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "displacement setting q2/qmaxl"},
    [OUT_A] = {"a", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad", "shaft angle, integral of omega_p"},
};
_Static_assert(HL_COUNT(ports) == OUT_A + 1, "ports[]: one row per port index");

static const hl_start_def starts[] = {
    {"eps", "value", 1.0},
};

static const hl_param_def params[] = {
    [PAR_PDIF] = {"p_dif", "Pa", 1.0e6, -HUGE_VAL, HUGE_VAL, HL_PAR_INPUT,
                  "pressure margin over PREF (reference pressure difference)", NULL},
    [PAR_OMEGA] = {"omega_p", "rad/s", 125.0, 0.0, HUGE_VAL, HL_PAR_INPUT, "shaft speed", NULL},
    [PAR_QMAX] = {"q_max", "m^3/s", 0.00125, 0.0, HUGE_VAL, HL_PAR_INPUT,
                  "maximum flow at 125 rad/s (full displacement)", NULL},
    [PAR_LP] = {"l_p", "Pa*s^2/m^3", 7.0e7, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "regulator inductance at nominal pressure 7 MPa", NULL},
    [PAR_RP] = {"r_p", "Pa*s/m^3", 1.0e9, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "regulator static characteristic (pressure droop per flow)", NULL},
    [PAR_OMEGA1] = {"omega_p1", "rad/s", 200.0, 1e-12, HUGE_VAL, HL_PAR_INPUT,
                    "lead frequency of the regulator", NULL},
    [PAR_CLP] = {"C_lp", "m^3/(s*Pa)", 1.0e-12, 0.0, HUGE_VAL, HL_PAR_INPUT,
                 "leakage coefficient, q_leak = C_lp*(p2 - p1)", NULL},
    [PAR_TAOV] = {"tao_v", "s", 0.001, 0.0, HUGE_VAL, HL_PAR_INPUT,
                  "time constant of the control valve", NULL},
    [PAR_TP] = {"t_p", "s", 0.15, 1e-12, HUGE_VAL, HL_PAR_INPUT,
                "time from minimum to full displacement (at 7 MPa)", NULL},
    [PAR_TM] = {"t_m", "s", 0.12, 1e-12, HUGE_VAL, HL_PAR_INPUT,
                "time from full to minimum displacement (at 7 MPa)", NULL},
    [PAR_QMIN] = {"q_min", "m^3/s", 0.0, -HUGE_VAL, HUGE_VAL, 0, "minimum flow at 125 rad/s", NULL},
    [PAR_PMAX] = {"p_max", "Pa", 1e300, 0.0, HUGE_VAL, HL_PAR_INPUT,
                  "absolute pressure limit (cut-off) of the set pressure; 1e300 = off", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_PMAX + 1, "params[]: one row per parameter index");

/* Control error u: the set pressure p_dif + c_ref, capped by p_max, minus c2e. The
 * uncapped form keeps Hopsan's order of operations. */
static double ls_error(double pdif, double c2e, double cref, double pmax)
{
    if (pdif + cref > pmax)
        return pmax - c2e;
    return pdif - c2e + cref;
}

/* Refresh the parameter-only coefficients when a parameter they come from has changed
 * (key: LK_* order). */
static void ls_coef_update(ls_coef *k, const double key[LK_N])
{
    int same = 1;
    for (int i = 0; i < LK_N; i++)
        same &= key[i] == k->key[i];
    if (same)
        return;
    for (int i = 0; i < LK_N; i++)
        k->key[i] = key[i];
    double dt = key[LK_DT], wp1 = key[LK_WP1];
    k->ws = 1.0 / dt;
    k->alf1 = 2.0 / (wp1 * dt);
    k->rwp1 = 1.0 / wp1;
    k->stp = 1.0 / sqrt(LS_PNOM * key[LK_TP]);
    k->stm = 1.0 / sqrt(LS_PNOM * key[LK_TM]);
    k->rqmaxl = 1.0 / key[LK_QMAXL];
    k->lpk = key[LK_LP] * sqrt(LS_PNOM) * (LS_MOVEMENTNOM / (key[LK_MOVEMENT] + 0.001));
}

/* Hopsan's fltppu: (1 + s/w01)/(k1*s^2 + s + k2), Tustin, with rate and value limits.
 * Hopsan divides each coefficient by g and the rate by dt; here one reciprocal of g and
 * the cached 1/dt (an ulp's difference). */
static double ls_filter(ls_state *s, const ls_coef *kc, double u, double k1, double k2,
                        double ymin, double ymax, double vmin, double vmax)
{
    s->y2 = s->y1;
    s->y1 = s->yd;
    s->u2 = s->u1;
    s->u1 = s->ud;
    double ws = kc->ws;
    double alf2 = k1 * 4.0 * ws * ws;
    double alf1 = kc->alf1;
    double rg = 1.0 / (k2 + alf2 + ws * 2.0);
    double a1 = (k2 - alf2) * 2.0 * rg;
    double a2 = (k2 + alf2 - ws * 2.0) * rg;
    double b1 = (alf1 + 1.0) * rg;
    double b2 = 2.0 * rg;
    double b3 = (1.0 - alf1) * rg;
    double y = -a1 * s->y1 - a2 * s->y2 + b1 * u + b2 * s->u1 + b3 * s->u2;
    double v = (y - s->y1) * ws;
    double dt = kc->key[LK_DT];
    if (v > vmax)
        y = s->y1 + vmax * dt;
    else if (v <= vmin)
        y = s->y1 + vmin * dt;
    if (y > ymax)
        y = ymax;
    else if (y < ymin)
        y = ymin;
    s->ud = u;
    s->yd = y;
    return y;
}

/* Hopsan's cavitation guard ("limit flow to indirectly limit pressures"): the pump flow
 * is kept in [-c2/Zc2, c1/Zc1], the flows at which p2 = c2 + Zc2*qp or p1 = c1 - Zc1*qp
 * would reach 0 (leakage neglected), lower bound first. A port with Zc = 0 (a tank or an
 * ideal source) sets no bound: Hopsan's c/0 is +-inf there, or NaN, which fmin/fmax
 * ignore; only c < 0 behind Zc = 0 would differ, and that Hopsan run has no meaning. */
static double ls_flow_limit(double qp, double c1, double zc1, double c2, double zc2)
{
    /* qp < -c2/Zc2 as qp*Zc2 < -c2 (Zc2 > 0): no division unless the bound is taken */
    if (zc2 > 0.0 && qp * zc2 < -c2)
        qp = -c2 / zc2;
    if (zc1 > 0.0 && qp * zc1 > c1)
        qp = c1 / zc1;
    return qp;
}

static hl_status ls_init(hl_comp *c)
{
    ls_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *n3 = hl_port(c, PREF);
    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC];
    double c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double p2 = n2[HL_HYD_P];
    double movement = hl_pin(c, PAR_OMEGA);
    double clp = hl_pin(c, PAR_CLP);
    double eps0 = hl_start(c, OUT_EPS, 0, HL_SIG_VALUE);

    double q2 = hl_pin(c, PAR_QMAX) * eps0 * (movement / LS_MOVEMENTNOM);
    double gamma = 1.0 / (clp * (zc1 + zc2) + 1.0);
    if (p2 < 1.0)
        p2 = 1.0;
    double lpe = hl_pin(c, PAR_LP) * sqrt(LS_PNOM / p2) * (LS_MOVEMENTNOM / (movement + 0.001));
    double y0 = q2 * (lpe + hl_pin(c, PAR_RP) * hl_pin(c, PAR_TAOV) +
                      zc2 * gamma / hl_pin(c, PAR_OMEGA1));
    n2[HL_HYD_P] = p2;
    double c2e = (clp * zc1 + 1.0) * gamma * c2 + clp * zc2 * gamma * c1;
    double u = ls_error(hl_pin(c, PAR_PDIF), c2e, n3[HL_HYD_C], hl_pin(c, PAR_PMAX));
    s->yd = y0;
    s->ud = u;
    s->y1 = y0;
    s->u1 = u;
    s->y2 = y0;
    s->u2 = u;
    s->a = 0.0; /* Hopsan's initialize() sets a = 0 whatever its start value */
    s->key_clp = NAN; /* no gamma yet */
    s->k.key[LK_DT] = NAN; /* no coefficients yet */
    static const int coef_par[] = {PAR_OMEGA1, PAR_TP, PAR_TM, PAR_QMAX, PAR_OMEGA, PAR_LP};
    s->live_pars = 0;
    for (size_t i = 0; i < sizeof coef_par / sizeof coef_par[0]; i++)
        s->live_pars |= hl_pin_live(c, coef_par[i]);
    s->update = 1;
    n2[HL_HYD_Q] = q2;
    hl_out(c, OUT_EPS, eps0);
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

static hl_status ls_step(hl_comp *c, double t)
{
    (void)t;
    ls_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *n3 = hl_port(c, PREF);
    double c1 = n1[HL_HYD_C], zc1 = n1[HL_HYD_ZC];
    double c2 = n2[HL_HYD_C], zc2 = n2[HL_HYD_ZC];
    double p2 = n2[HL_HYD_P];
    double c3 = n3[HL_HYD_C];

    double movement = hl_pin(c, PAR_OMEGA);
    double rp = hl_pin(c, PAR_RP);
    double clp = hl_pin(c, PAR_CLP);
    double taov = hl_pin(c, PAR_TAOV);
    double qmaxl = hl_pin(c, PAR_QMAX) * (movement / LS_MOVEMENTNOM);
    double qminl = c->par[PAR_QMIN] * (movement / LS_MOVEMENTNOM);
    ls_coef *kc = &s->k;
    if (s->update) {
        const double key[LK_N] = {c->dt, hl_pin(c, PAR_OMEGA1), hl_pin(c, PAR_TP),
                                  hl_pin(c, PAR_TM), qmaxl, movement, hl_pin(c, PAR_LP)};
        ls_coef_update(kc, key);
        s->update = s->live_pars;
    }
    if (p2 < 1.0)
        p2 = 1.0;
    /* l_p*sqrt(pnom/p2)*125/(omega_p + 0.001), as l_pk/sqrt(p2) */
    double sq2 = sqrt(p2);
    double lpe = kc->lpk / sq2;
    if (c3 < 0.0)
        c3 = 0.0;
    double zs = zc1 + zc2;
    if (clp != s->key_clp || zs != s->key_zs) {
        s->gamma = 1.0 / (clp * zs + 1.0);
        s->key_clp = clp;
        s->key_zs = zs;
    }
    double gamma = s->gamma;
    double c1e = (clp * zc2 + 1.0) * gamma * c1 + clp * zc1 * gamma * c2;
    double c2e = (clp * zc1 + 1.0) * gamma * c2 + clp * zc2 * gamma * c1;

    double den = lpe + rp * taov + zc2 * gamma * kc->rwp1;
    double rden = 1.0 / den;
    double k1 = lpe * taov * rden;
    double k2 = (rp + zc2 * gamma) * rden;
    double u = ls_error(hl_pin(c, PAR_PDIF), c2e, c3, hl_pin(c, PAR_PMAX));
    double ymax = qmaxl * den;
    double ymin = qminl * den;
    /* qmaxl*den*sqrt(|p2 - 1e5|/(pnom*t)) with one root for both rate limits */
    double vs = qmaxl * den * sqrt(fabs(p2 - 1e5));
    double vmax = vs * kc->stp;
    double vmin = -vs * kc->stm;
    double qp = ls_filter(s, kc, u, k1, k2, ymin, ymax, vmin, vmax) * rden;

    qp = ls_flow_limit(qp, c1, zc1, c2, zc2);
    double p1 = c1e - zc1 * gamma * qp;
    p2 = c2e + zc2 * gamma * qp;
    double q2 = qp - clp * (p2 - p1);
    n1[HL_HYD_P] = p1;
    n1[HL_HYD_Q] = -q2;
    n2[HL_HYD_P] = p2;
    n2[HL_HYD_Q] = q2;
    n3[HL_HYD_P] = c3;
    n3[HL_HYD_Q] = 0.0;
    s->a += movement * c->dt;
    hl_out(c, OUT_EPS, q2 * kc->rqmaxl);
    hl_out(c, OUT_A, s->a);
    return HL_OK;
}

const hl_type hl_type_hydraulic_ls_pump = {
    .name = "hydraulic.ls_pump",
    .kind = HL_KIND_Q,
    .summary = "load-sensing pressure-controlled pump: p2 -> min(p(PREF) + p_dif, p_max)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .starts = starts,
    .nstarts = HL_COUNT(starts),
    .state_size = sizeof(ls_state),
    .init = ls_init,
    .step = ls_step,
    .equations = "u = min(p_dif + c_ref, p_max) - c2e; qp = F(u)/den with F = (1 + "
                 "s/omega_p1)/(g1*s^2 + s + g2) (Tustin, rate and value limits from t_p, t_m, "
                 "q_min, q_max), limited to [-c2/Zc2, c1/Zc1]; p1 = c1e - Zc1*gamma*qp; "
                 "p2 = c2e + Zc2*gamma*qp; q2 = qp - "
                 "C_lp*(p2 - p1); eps = q2/qmaxl; steady state p2 = p_set - r_p*qp  "
                 "[Hopsan HydraulicPressureControlledPump]",
};
