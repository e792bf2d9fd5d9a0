/* hydraulic.volume — a two-port oil volume (C component).
 *
 * Equations (TLM, Hopsan's HydraulicVolume; TLM_NOTES "Volume"):
 *   Zc  = beta_e * dt / (V * (1 - alpha))                         [Pa*s/m^3]
 *   c1' = alpha*c1 + (1 - alpha) * (c2 + 2*Zc*q2)
 *   c2' = alpha*c2 + (1 - alpha) * (c1 + 2*Zc*q1)
 * with q positive into the volume (node.h). alpha low-pass filters the wave variables to
 * damp standing waves between the two ports; alpha = 0 is the lossless line of one step's
 * delay. Initial waves from the start values in the nodes: c1 = p2_0 + Zc*q2_0,
 * c2 = p1_0 + Zc*q1_0.
 * Zc is fixed at init() from V, beta_e and the alpha of that moment (Hopsan does the same);
 * alpha may then follow a signal (input port "alpha") and filters with its live value.
 * + Bulk modulus over pressure (hoplite; actuators/bulk_modulus.h): with use_beta_p = 1,
 * beta_e is replaced by beta(p) of the table p_beta_lo/beta_e_lo .. p_beta_hi/beta_e_hi, and
 * Zc is recomputed every step from beta at the mean port pressure of the previous step
 * (p1 + p2)/2 and the live alpha. use_beta_p = 0 (default) is Hopsan's fixed Zc.
 * Check: a flow q into a closed volume raises the pressure at dp/dt = beta_e*q/V
 * (tests/components/test_hydraulic.c, volume_fill); with the table, at beta(p)*q/V
 * (tests/lib/actuators/test_actuators.c, bulk_fill).
 */
#include <math.h>

#include <hoplite/component.h>

#include "actuators/bulk_modulus.h"
#include "hydraulic_types.h"

enum { P1, P2 };
enum { PAR_V, PAR_BETA, PAR_ALPHA, PAR_BULK };

typedef struct {
    double zc;
    hl_bulk bulk;
} volume_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "port 1 (q1 > 0 into the volume)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "port 2 (q2 > 0 into the volume)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_V] = {"V", "m^3", 1.0e-3, 1e-15, HUGE_VAL, 0, "volume", NULL},
    [PAR_BETA] = {"beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, 0, "effective bulk modulus", NULL},
    [PAR_ALPHA] = {"alpha", "", 0.1, 0.0, 0.99, HL_PAR_INPUT,
                   "low-pass coefficient of the wave variables", NULL},
    [PAR_BULK] = HL_BULK_PARAM_ROWS,
};
_Static_assert(HL_COUNT(params) == PAR_BULK + HL_BULK_NPARAMS,
               "params[]: one row per parameter index");

/* Zc = beta*dt/(V*(1 - alpha)) with beta at pressure p (the constant beta_e when off). */
static double volume_zc(const hl_comp *c, const volume_state *s, double p, double alpha)
{
    double beta = hl_bulk_beta(&s->bulk, c->par[PAR_BETA], p);
    return beta * c->dt / (c->par[PAR_V] * (1.0 - alpha));
}

static hl_status volume_init(hl_comp *c)
{
    volume_state *s = c->state;
    double alpha = hl_pin(c, PAR_ALPHA);
    if (!(alpha >= 0.0 && alpha < 1.0)) /* only a connected signal can get here */
        return hl_comp_fail(c, HL_ERR_INIT, "alpha",
                            "alpha = %g at start, needs 0 <= alpha < 1", alpha);
    hl_bulk_read(&s->bulk, c, PAR_BULK);
    hl_status st = hl_bulk_check(c, &s->bulk);
    if (st != HL_OK)
        return st;
    /* The nodes hold the start values here (the kernel merged them: an explicit start on
     * either port of the node wins), so read them rather than this port's own hl_start(). */
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    s->zc = volume_zc(c, s, 0.5 * (n1[HL_HYD_P] + n2[HL_HYD_P]), alpha);
    double c1 = n2[HL_HYD_P] + s->zc * n2[HL_HYD_Q];
    double c2 = n1[HL_HYD_P] + s->zc * n1[HL_HYD_Q];
    n1[HL_HYD_C] = c1;
    n2[HL_HYD_C] = c2;
    n1[HL_HYD_ZC] = s->zc;
    n2[HL_HYD_ZC] = s->zc;
    return HL_OK;
}

static hl_status volume_step(hl_comp *c, double t)
{
    (void)t;
    volume_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double alpha = hl_pin(c, PAR_ALPHA);
    if (s->bulk.on) {
        if (!(alpha >= 0.0 && alpha < 1.0))
            return hl_comp_fail(c, HL_ERR_COMPONENT, "alpha", "alpha = %g, needs 0 <= alpha < 1",
                                alpha);
        s->zc = volume_zc(c, s, 0.5 * (n1[HL_HYD_P] + n2[HL_HYD_P]), alpha);
    }
    double c1 = n1[HL_HYD_C], c2 = n2[HL_HYD_C];
    double c10 = c2 + 2.0 * s->zc * n2[HL_HYD_Q];
    double c20 = c1 + 2.0 * s->zc * n1[HL_HYD_Q];
    n1[HL_HYD_C] = alpha * c1 + (1.0 - alpha) * c10;
    n2[HL_HYD_C] = alpha * c2 + (1.0 - alpha) * c20;
    n1[HL_HYD_ZC] = s->zc;
    n2[HL_HYD_ZC] = s->zc;
    return HL_OK;
}

const hl_type hl_type_hydraulic_volume = {
    .name = "hydraulic.volume",
    .kind = HL_KIND_C,
    .summary = "oil volume between two ports, compressibility beta_e",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(volume_state),
    .init = volume_init,
    .step = volume_step,
    .equations = "Zc = beta_e*dt/(V*(1-alpha)); c1' = alpha*c1 + (1-alpha)*(c2 + 2*Zc*q2); "
                 "c2' = alpha*c2 + (1-alpha)*(c1 + 2*Zc*q1)  [Hopsan HydraulicVolume]; "
                 "+ use_beta_p = 1: beta_e -> beta(p) linear between (p_beta_lo, beta_e_lo) "
                 "and (p_beta_hi, beta_e_hi), held outside, Zc every step from the previous "
                 "step's pressure (p1 + p2)/2",
};
