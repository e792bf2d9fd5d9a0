/* hydraulic.hose — a line with friction, compliance and visco-elastic walls (C component).
 *
 * Model (Hopsan HydraulicHose, Krus 1991; a TLM line whose transmitted waves are low-pass
 * filtered to represent distributed friction and wall damping):
 *   a = sqrt(beta_e/rho) (wave speed), T_L = l/a, NT = T_L/dt + 0.5 (a real number; the
 *   delay buffer has NTMAX = floor(NT + 1) slots and a wave crosses in floor(NT) steps,
 *   i.e. T_L rounded to whole steps), A = pi*d^2/4,
 *   Zc0 = rho*a/(A*T_L/(NT*dt)) (characteristic impedance, A corrected for the step),
 *   R = 128*eta*l/(pi*d^4) laminar resistance, Rw = 128*eta_w*l/(pi*d^4) wall damping,
 *   kappa = 1.25, den = 2*kappa*NT + 1, BC0 = BC1 = 1/den, AC1 = -(2*kappa*NT - 1)/den.
 * Each step, per end i: the friction factor of the flow, laminar (Re < 2300) R_i = R and
 * RQ_i = R*q_i, else Blasius f = 0.079*Re^-0.25, R_i = 1.75*32*rho*f*l*|q|/(pi^2*d^5) and
 * RQ_i = 32*rho*f*l*|q|*q/(pi^2*d^5) (Re = 4*rho*|q|/(pi*d*eta)); R_i averaged with its
 * previous value; Zc_i = Zc0 + BC0*R_i;
 * the wave sent into the line c_i + 2*Zc0*q_i enters a circular buffer and comes out at the
 * far end after the line delay, through two first-order filters (bilinear)
 *   (1 + s/W2)/(1 + s/W1) with W1 = 1/(kappa*T_N), W2 = W1*exp(R/(2*Zc0)),
 *   (1 + s/W4)/(1 + s/W3) with W3 = Rw/(2*Zc0*T_N), W4 = W3*exp(Rw/(2*Zc0)),
 * and the friction terms are added:
 *   c1 = C2F1 + RQF1 - BC0*R_1*q1 + RQEF1,   c2 = C1F1 + RQF2 - BC0*R_2*q2 + RQEF2
 * with RQF_i, RQEF_i first-order recursions of R_i*q_i and of the turbulent excess
 * RQ_i - R_i*q_i (coefficients AC1, BC0, BC1). The hose's compliance is that of its oil
 * volume: dp/dt = beta_e*q/(A*l) into a closed hose.
 * Initialise as Hopsan: buffers c = p + Zc0*q of the start values, c_i = p_i - Zc_i*q_i.
 * rho, eta, d and l are read every step as in Hopsan (signal inputs), but a, T_L, the
 * buffer, Zc0 and R are fixed at init from their start values (Hopsan does the same).
 * Check: tests/lib/actuators/test_actuators.c (hose_compliance, hose_delay).
 */
#include <math.h>
#include <stdlib.h>

#include <hoplite/component.h>
#include <hoplite/alloc.h>

#include "actuators_types.h"

enum { P1, P2 };
enum { PAR_RHO, PAR_ETA, PAR_D, PAR_L, PAR_BETA, PAR_ETAW };

#define HOSE_PI 3.14159265358979323846
#define HOSE_KAPPA 1.25

/* A bilinear first-order filter (Hopsan FirstOrderTransferFunction without limits). */
typedef struct {
    double u1, y1;
} hose_tf;

static double hose_tf_update(hose_tf *f, double dt, double n0, double n1, double d0, double d1,
                             double u)
{
    double y = ((n0 * dt + 2.0 * n1) * u + (n0 * dt - 2.0 * n1) * f->u1 -
                (d0 * dt - 2.0 * d1) * f->y1) /
               (d0 * dt + 2.0 * d1);
    f->u1 = u;
    f->y1 = y;
    return y;
}

typedef struct {
    double *c1i, *c2i; /* wave buffers, index 1..ntmax (Hopsan's 1-based indices) */
    int ntmax, ntime;
    double nt, tn, zc0, rw, bc0, bc1, ac1;
    double rl1, rl2, rl1d, rl2d;
    double rqf1d, rqf2d, rqef1d, rqef2d;
    hose_tf f1, f2, f11, f21; /* C1F, C2F, C1F1, C2F1 */
} hose_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "end 1 (q1 > 0 into the hose)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "end 2 (q2 > 0 into the hose)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_RHO] = {"rho", "kg/m^3", 870.0, 1e-6, HUGE_VAL, HL_PAR_INPUT, "oil density", NULL},
    [PAR_ETA] = {"eta", "Pa*s", 0.03, 0.0, HUGE_VAL, HL_PAR_INPUT, "dynamic oil viscosity", NULL},
    [PAR_D] = {"d", "m", 0.03, 1e-9, HUGE_VAL, HL_PAR_INPUT, "line diameter", NULL},
    [PAR_L] = {"l", "m", 1.0, 1e-9, HUGE_VAL, HL_PAR_INPUT, "line length", NULL},
    [PAR_BETA] = {"beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, 0, "bulk modulus (hose and oil)", NULL},
    [PAR_ETAW] = {"eta_w", "Pa*s", 0.03, 0.0, HUGE_VAL, 0, "equivalent wall viscosity", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_ETAW + 1, "params[]: one row per parameter index");

/* Friction of flow q: writes the resistance *rl, returns the pressure drop R*q
 * (Hopsan HydraulicHose rq(): laminar below Re = 2300, Blasius above). */
static double hose_rq(double *rl, double q, double d, double l, double rho, double visc)
{
    double re = fabs(4.0 * rho * q / (HOSE_PI * d * visc));
    if (re < 2300.0 || !(visc > 0.0 && re == re)) {
        *rl = 128.0 * visc * l / (HOSE_PI * d * d * d * d);
        return *rl * q;
    }
    double f = 0.079 * pow(re, -0.25);
    double d5 = d * d * d * d * d;
    *rl = 1.75 * 32.0 * rho * f * l * fabs(q) / (HOSE_PI * HOSE_PI * d5);
    return 32.0 * rho * f * l * fabs(q) * q / (HOSE_PI * HOSE_PI * d5);
}

static hl_status hose_init(hl_comp *c)
{
    hose_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double p1 = n1[HL_HYD_P], q1 = n1[HL_HYD_Q], p2 = n2[HL_HYD_P], q2 = n2[HL_HYD_Q];
    double rho = hl_pin(c, PAR_RHO), visc = hl_pin(c, PAR_ETA), d = hl_pin(c, PAR_D),
           l = hl_pin(c, PAR_L);
    double betae = c->par[PAR_BETA], dt = c->dt;
    double d4 = d * d * d * d;
    double rtot = 128.0 * visc * l / (HOSE_PI * d4);
    s->rl1d = s->rl2d = rtot;
    s->rl1 = s->rl2 = rtot;
    s->rw = 128.0 * c->par[PAR_ETAW] * l / (HOSE_PI * d4);
    double a = sqrt(betae / rho);
    double tl = l / a;
    s->nt = tl / dt + 0.5;
    if (!(s->nt < 1e8))
        return hl_comp_fail(c, HL_ERR_INIT, "l", "the hose needs %g delay steps", s->nt);
    s->ntmax = (int)(s->nt + 1.0);
    s->c1i = hl_malloc((size_t)(s->ntmax + 1) * sizeof(double));
    s->c2i = hl_malloc((size_t)(s->ntmax + 1) * sizeof(double));
    if (!s->c1i || !s->c2i)
        return hl_comp_fail(c, HL_ERR_INIT, "l", "out of memory for %d delay steps", s->ntmax);
    s->tn = s->nt * dt;
    double area = HOSE_PI * d * d / 4.0;
    double areac = area * tl / s->tn;
    s->zc0 = rho * a / areac;
    if (s->nt < 1.0)
        s->nt = 1.0;
    s->tn = s->nt * dt;
    double den = 2.0 * HOSE_KAPPA * s->nt + 1.0;
    s->bc0 = 1.0 / den;
    s->bc1 = 1.0 / den;
    s->ac1 = -(2.0 * HOSE_KAPPA * s->nt - 1.0) / den;
    double zc1 = s->zc0 + s->bc0 * rtot, zc2 = s->zc0 + s->bc0 * rtot;
    for (int i = 1; i <= s->ntmax; i++) {
        s->c1i[i] = p1 + s->zc0 * q1;
        s->c2i[i] = p2 + s->zc0 * q2;
    }
    s->ntime = 1;
    s->rqf1d = rtot * q1 * (1.0 - s->bc0);
    s->rqf2d = rtot * q2 * (1.0 - s->bc0);
    s->rqef1d = 0.0;
    s->rqef2d = 0.0;
    s->f1 = (hose_tf){s->c1i[1], s->c1i[1]};
    s->f2 = (hose_tf){s->c2i[1], s->c2i[1]};
    s->f11 = (hose_tf){s->c1i[1], p1 + s->zc0 * q1};
    s->f21 = (hose_tf){s->c2i[1], p2 + s->zc0 * q2};
    n1[HL_HYD_C] = p1 - zc1 * q1;
    n1[HL_HYD_ZC] = zc1;
    n2[HL_HYD_C] = p2 - zc2 * q2;
    n2[HL_HYD_ZC] = zc2;
    return HL_OK;
}

static hl_status hose_step(hl_comp *c, double t)
{
    (void)t;
    hose_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double q1 = n1[HL_HYD_Q], c1 = n1[HL_HYD_C], q2 = n2[HL_HYD_Q], c2 = n2[HL_HYD_C];
    double rho = hl_pin(c, PAR_RHO), visc = hl_pin(c, PAR_ETA), d = hl_pin(c, PAR_D),
           l = hl_pin(c, PAR_L);
    const double dt = c->dt;

    s->ntime++;
    if (s->ntime > s->ntmax)
        s->ntime = 1;
    /* read the slot written floor(NT) - 1 steps ago: with the TLM step, floor(NT) steps */
    int ntime1 = s->ntime - (int)s->nt + 1;
    if (ntime1 < 1)
        ntime1 += s->ntmax;

    double rq1 = hose_rq(&s->rl1, q1, d, l, rho, visc);
    double rq2 = hose_rq(&s->rl2, q2, d, l, rho, visc);
    s->rl1 = 0.5 * (s->rl1 + s->rl1d);
    s->rl2 = 0.5 * (s->rl2 + s->rl2d);
    s->rl1d = s->rl1;
    s->rl2d = s->rl2;
    double rl = 0.5 * (s->rl1 + s->rl2);
    double zc1 = s->zc0 + s->bc0 * s->rl1, zc2 = s->zc0 + s->bc0 * s->rl2;

    s->c1i[s->ntime] = c1 + 2.0 * s->zc0 * q1;
    s->c2i[s->ntime] = c2 + 2.0 * s->zc0 * q2;

    double w1 = 1.0 / (HOSE_KAPPA * s->tn);
    double w2 = w1 * exp(rl / (2.0 * s->zc0));
    double w3 = s->rw / (2.0 * s->zc0 * s->tn);
    double w4 = w3 * exp(s->rw / (2.0 * s->zc0));
    double c1f = hose_tf_update(&s->f1, dt, 1.0, 1.0 / w2, 1.0, 1.0 / w1, s->c1i[ntime1]);
    double c2f = hose_tf_update(&s->f2, dt, 1.0, 1.0 / w2, 1.0, 1.0 / w1, s->c2i[ntime1]);
    double c1f1 = hose_tf_update(&s->f11, dt, 1.0, 1.0 / w4, 1.0, 1.0 / w3, c1f);
    double c2f1 = hose_tf_update(&s->f21, dt, 1.0, 1.0 / w4, 1.0, 1.0 / w3, c2f);

    s->rqf1d += s->bc0 * s->rl1 * q1;
    s->rqf2d += s->bc0 * s->rl2 * q2;
    double rqf1 = -s->ac1 * s->rqf1d + s->bc1 * s->rl1 * q1;
    double rqf2 = -s->ac1 * s->rqf2d + s->bc1 * s->rl2 * q2;
    s->rqf1d = rqf1;
    s->rqf2d = rqf2;
    double rqef1 = -s->ac1 * s->rqef1d + (s->bc0 + s->bc1) * (rq1 - s->rl1 * q1);
    double rqef2 = -s->ac1 * s->rqef2d + (s->bc0 + s->bc1) * (rq2 - s->rl2 * q2);
    s->rqef1d = rqef1;
    s->rqef2d = rqef2;

    n1[HL_HYD_C] = c2f1 + rqf1 - s->bc0 * s->rl1 * q1 + rqef1;
    n1[HL_HYD_ZC] = zc1;
    n2[HL_HYD_C] = c1f1 + rqf2 - s->bc0 * s->rl2 * q2 + rqef2;
    n2[HL_HYD_ZC] = zc2;
    return HL_OK;
}

static void hose_finish(hl_comp *c)
{
    hose_state *s = c->state;
    free(s->c1i);
    free(s->c2i);
    s->c1i = s->c2i = NULL;
}

const hl_type hl_type_hydraulic_hose = {
    .name = "hydraulic.hose",
    .kind = HL_KIND_C,
    .summary = "hose: TLM line with friction, compliance and visco-elastic wall damping",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(hose_state),
    .init = hose_init,
    .step = hose_step,
    .finish = hose_finish,
    .equations =
        "a = sqrt(beta_e/rho), T_L = l/a, Zc0 = rho*a/A (A corrected to the step), "
        "R = 128*eta*l/(pi*d^4) (Blasius above Re 2300), Rw = 128*eta_w*l/(pi*d^4); waves "
        "c + 2*Zc0*q delayed T_L and filtered by (1+s/W2)/(1+s/W1), (1+s/W4)/(1+s/W3), "
        "W1 = 1/(1.25*T_N), W2 = W1*exp(R/(2*Zc0)), W3 = Rw/(2*Zc0*T_N), "
        "W4 = W3*exp(Rw/(2*Zc0)); friction terms from R*q; Zc = Zc0 + R/(2.5*NT + 1)  "
        "[Hopsan HydraulicHose]",
};
