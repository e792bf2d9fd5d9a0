/* hydraulic.volume_multiport — an oil volume with any number of connections (C component).
 *
 * Port P1 is a multi-port: each of its N connections k = 0..N-1 has its own node.
 * Equations (Hopsan HydraulicVolumeMultiPort; TLM_NOTES "Components"):
 *   Zc    = N*beta_e*dt / (2*V*(1 - alpha))                           [Pa*s/m^3]
 *   p_avg = (1/N) * sum_k (c_k + 2*Zc*q_k)          (the volume pressure)
 *   c_k'  = alpha*c_k + (1 - alpha)*(2*p_avg - c_k - 2*Zc*q_k)
 * with q_k positive into the volume (node.h). Summing c_k + Zc*q_k over the ports shows the
 * volume integrates sum_k q_k with gain beta_e/V: dp/dt = beta_e*sum(q)/V.
 * Initialise (Hopsan): p0 = (1/N) sum_k (p_k0 + Zc*q_k0) from the start values, then
 * c_k = 2*p0 - p_k0 - Zc*q_k0.
 * V, beta_e and alpha may follow signals, as in Hopsan; Zc is then recomputed every step,
 * and otherwise (constant parameters, use_beta_p = 0) once at init.
 * + Bulk modulus over pressure (hoplite; actuators/bulk_modulus.h): with use_beta_p = 1,
 * beta_e is replaced by beta(p) of the table p_beta_lo/beta_e_lo .. p_beta_hi/beta_e_hi at
 * the mean port pressure of the previous step (the start pressures at init).
 * use_beta_p = 0 (default) is Hopsan's model.
 * Check: tests/components/test_hydraulic.c (multiport_fill, multiport_conserve),
 * tests/lib/actuators/test_actuators.c (bulk_fill).
 */
#include <math.h>

#include <hoplite/component.h>

#include "actuators/bulk_modulus.h"
#include "hydraulic_types.h"

enum { P1 };
enum { PAR_V, PAR_BETA, PAR_ALPHA, PAR_BULK };

typedef struct {
    hl_bulk bulk;
    int fixed;    /* Zc is constant: no live V, beta_e, alpha and use_beta_p = 0 */
    double zc;    /* that Zc, Pa*s/m^3 */
    double alpha; /* and alpha */
    double rn;    /* 1/N: the mean as a product (an ulp from Hopsan's division) */
} vmp_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, HL_PORT_MULTI, NULL,
            "connections to the volume (any number, one node each)"},
};
_Static_assert(HL_COUNT(ports) == P1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_V] = {"V", "m^3", 1.0e-3, 1e-15, HUGE_VAL, HL_PAR_INPUT, "volume", NULL},
    [PAR_BETA] = {"beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, HL_PAR_INPUT, "effective bulk modulus",
                  NULL},
    [PAR_ALPHA] = {"alpha", "", 0.1, 0.0, 0.99, HL_PAR_INPUT,
                   "low-pass coefficient of the wave variables", NULL},
    [PAR_BULK] = HL_BULK_PARAM_ROWS,
};
_Static_assert(HL_COUNT(params) == PAR_BULK + HL_BULK_NPARAMS,
               "params[]: one row per parameter index");

/* Zc from the live parameters; fails (returns a negative value) when they are unusable,
 * which only a signal input can cause, the parameter ranges exclude it. */
static double vmp_zc(const hl_comp *c, int n)
{
    const vmp_state *s = c->state;
    double v = hl_pin(c, PAR_V), beta = hl_pin(c, PAR_BETA), alpha = hl_pin(c, PAR_ALPHA);
    if (!(v > 0.0) || !(beta > 0.0) || !(alpha >= 0.0 && alpha < 1.0))
        return -1.0;
    if (s->bulk.on) {
        double p = 0.0;
        for (int k = 0; k < n; k++)
            p += hl_port_k(c, P1, k)[HL_HYD_P];
        beta = hl_bulk_beta(&s->bulk, beta, p / (double)n);
    }
    return (double)n * beta * c->dt / (2.0 * v * (1.0 - alpha));
}

static hl_status vmp_bad(hl_comp *c)
{
    return hl_comp_fail(c, HL_ERR_COMPONENT, NULL,
                        "needs V > 0, beta_e > 0 and 0 <= alpha < 1 (V = %g m^3, "
                        "beta_e = %g Pa, alpha = %g)",
                        hl_pin(c, PAR_V), hl_pin(c, PAR_BETA), hl_pin(c, PAR_ALPHA));
}

static hl_status vmp_init(hl_comp *c)
{
    int n = hl_port_n(c, P1);
    if (n < 1)
        return hl_comp_fail(c, HL_ERR_UNCONNECTED, "P1", "P1 needs at least one connection");
    vmp_state *s = c->state;
    hl_bulk_read(&s->bulk, c, PAR_BULK);
    hl_status st = hl_bulk_check(c, &s->bulk);
    if (st != HL_OK)
        return st;
    double zc = vmp_zc(c, n);
    if (zc < 0.0)
        return vmp_bad(c);
    s->fixed = !s->bulk.on && !hl_pin_live(c, PAR_V) && !hl_pin_live(c, PAR_BETA) &&
               !hl_pin_live(c, PAR_ALPHA);
    s->zc = zc;
    s->alpha = hl_pin(c, PAR_ALPHA);
    s->rn = 1.0 / (double)n;
    /* The nodes hold the start values here (merged by the kernel: an explicit start on
     * either port of a node wins), so read them rather than this port's own hl_start(). */
    double p0 = 0.0;
    for (int k = 0; k < n; k++) {
        const double *nd = hl_port_k(c, P1, k);
        p0 += nd[HL_HYD_P] + zc * nd[HL_HYD_Q];
    }
    p0 /= (double)n;
    for (int k = 0; k < n; k++) {
        double *nd = hl_port_k(c, P1, k);
        nd[HL_HYD_C] = 2.0 * p0 - nd[HL_HYD_P] - zc * nd[HL_HYD_Q];
        nd[HL_HYD_ZC] = zc;
    }
    return HL_OK;
}

static hl_status vmp_step(hl_comp *c, double t)
{
    (void)t;
    const vmp_state *s = c->state;
    int n = hl_port_n(c, P1);
    double zc = s->zc, alpha = s->alpha;
    if (!s->fixed) {
        zc = vmp_zc(c, n);
        if (zc < 0.0)
            return vmp_bad(c);
        alpha = hl_pin(c, PAR_ALPHA);
    }
    double sum = 0.0;
    for (int k = 0; k < n; k++) {
        const double *nd = hl_port_k(c, P1, k);
        sum += nd[HL_HYD_C] + 2.0 * zc * nd[HL_HYD_Q];
    }
    double p_avg = sum * s->rn;
    /* each new c_k needs only p_avg and its own old c_k, q_k: update in place */
    for (int k = 0; k < n; k++) {
        double *nd = hl_port_k(c, P1, k);
        double c0 = 2.0 * p_avg - nd[HL_HYD_C] - 2.0 * zc * nd[HL_HYD_Q];
        nd[HL_HYD_C] = alpha * nd[HL_HYD_C] + (1.0 - alpha) * c0;
        nd[HL_HYD_ZC] = zc;
    }
    return HL_OK;
}

const hl_type hl_type_hydraulic_volume_multiport = {
    .name = "hydraulic.volume_multiport",
    .kind = HL_KIND_C,
    .summary = "oil volume with any number of connections at P1, compressibility beta_e",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(vmp_state),
    .init = vmp_init,
    .step = vmp_step,
    .equations = "Zc = N*beta_e*dt/(2*V*(1-alpha)); p_avg = mean_k(c_k + 2*Zc*q_k); "
                 "c_k' = alpha*c_k + (1-alpha)*(2*p_avg - c_k - 2*Zc*q_k); "
                 "init: p0 = mean_k(p_k0 + Zc*q_k0), c_k = 2*p0 - p_k0 - Zc*q_k0  "
                 "[Hopsan HydraulicVolumeMultiPort]; + use_beta_p = 1: beta_e -> beta(p) "
                 "linear between (p_beta_lo, beta_e_lo) and (p_beta_hi, beta_e_hi), held "
                 "outside, at the mean port pressure of the previous step",
};
