/* forklift.rated_orifice — a turbulent restriction given by its data-sheet point: the flow
 * q_nom at the pressure drop dp_nom (Q component), as a hoplite plug-in on the TLM laws of
 * <hoplite/tlm.h>. docs/plugins.md ("9. The TLM laws") walks through this file.
 *
 * Valve and consumer data sheets rate a restriction by a flow at a pressure drop
 * ("6 L/min at 180 bar") rather than by a discharge coefficient and an area. With
 * q = Ks*sqrt(dp) through the rating point:
 *   Ks = q_nom/sqrt(dp_nom)                                        [m^3/(s*Pa^0.5)]
 * and the flow is the exact solution of q2 = Ks*sqrt(p1 - p2) against the TLM lines
 * p1 = c1 - Zc1*q2, p2 = c2 + Zc2*q2 (hl_hyd_turbulent_flow), q1 = -q2, with the
 * cavitation guard of hl_hyd_restriction (a port whose pressure comes out negative is
 * solved again as vacuum, then both pressures are clamped at >= 0). These are the laws of
 * the built-in hydraulic.turbulent_orifice, from the same header: for the same Ks the two
 * compute the same flows and pressures bit for bit (demo.xml, tests/plugins/user_build).
 * Like the built-in orifices, init() does one step so that the first sample holds the
 * start flow.
 */
#include <math.h>

#include <hoplite/plugin.h>
#include <hoplite/tlm.h>

enum { P1, P2 };             /* port indices, in the order of ports[] */
enum { PAR_QNOM, PAR_DPNOM }; /* parameter indices, in the order of params[] */

typedef struct {
    double ks; /* Ks = q_nom/sqrt(dp_nom), m^3/(s*Pa^0.5) */
} rated_orifice_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet (q1 = -q2)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "outlet (q2 > 0 for flow P1 -> P2)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_QNOM] = {"q_nom", "m^3/s", 1.0e-4, 0.0, HUGE_VAL, 0, "rated flow (default 6 L/min)", NULL},
    [PAR_DPNOM] = {"dp_nom", "Pa", 180.0e5, 1e-6, HUGE_VAL, 0,
                   "pressure drop at the rated flow (default 180 bar)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_DPNOM + 1, "params[]: one row per parameter index");

static hl_status rated_orifice_step(hl_comp *c, double t)
{
    (void)t;
    const rated_orifice_state *s = c->state;
    hl_hyd_restriction(hl_hyd_turbulent_flow, s->ks, hl_port(c, P1), hl_port(c, P2));
    return HL_OK;
}

static hl_status rated_orifice_init(hl_comp *c)
{
    rated_orifice_state *s = c->state;
    s->ks = c->par[PAR_QNOM] / sqrt(c->par[PAR_DPNOM]);
    return rated_orifice_step(c, 0.0);
}

static const hl_type rated_orifice_type = {
    .name = "forklift.rated_orifice",
    .kind = HL_KIND_Q,
    .summary = "turbulent restriction rated q_nom at dp_nom, q = q_nom*sqrt((p1 - p2)/dp_nom)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(rated_orifice_state),
    .init = rated_orifice_init,
    .step = rated_orifice_step,
    .equations = "Ks = q_nom/sqrt(dp_nom); K = Ks*(Zc1 + Zc2); q2 = Ks*(sqrt(c1 - c2 + K^2/4) "
                 "- K/2) if c1 > c2, else -Ks*(sqrt(c2 - c1 + K^2/4) - K/2); q1 = -q2; "
                 "p = c + Zc*q; cavitation guard  [hoplite/tlm.h hl_hyd_restriction, "
                 "hl_hyd_turbulent_flow]",
};

static hl_status rated_orifice_register(hl_registry *r, const char *origin, hl_diag *d)
{
    return hl_registry_add(r, &rated_orifice_type, origin, d);
}

HL_PLUGIN_DEFINE("rated-orifice", rated_orifice_register)
