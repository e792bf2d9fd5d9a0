/* hydraulic.shuttle_valve — a shuttle (OR) valve: P3 joins the inlet at the higher
 * pressure (Q component).
 *
 * Equations (Hopsan HydraulicShuttleValve):
 *   if p1 > p2 (node pressures of the previous step):
 *       q3 = (c1 - c3)/(Zc1 + Zc3),  q1 = -q3,  q2 = 0,  out = -1
 *   else:
 *       q3 = (c2 - c3)/(Zc2 + Zc3),  q2 = -q3,  q1 = 0,  out = +1
 *   p_i = c_i + Zc_i*q_i, each clamped at >= 0 (no recomputation, as Hopsan).
 * The selected inlet is an open connection without resistance to P3, the other inlet is
 * closed. q3 > 0 flows out of the valve into the C component at P3 (node.h). When the
 * selected inlet and P3 both have Zc = 0 (two ideal sources joined) the flow is undefined:
 * q3 = 0 if their c are equal, else the run fails (Hopsan would divide by zero). No
 * parameters.
 * Check: tests/lib/valves/test_valves.c (shuttle_select).
 */
#include <math.h>

#include <hoplite/component.h>
#include <hoplite/tlm.h>

#include "valves_types.h"

enum { P1, P2, P3, OUT };

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet 1"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "inlet 2"},
    [P3] = {"P3", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL,
            "outlet, joined to the inlet at the higher pressure (q3 > 0 out of the valve)"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "-1 when P1 is selected, +1 when P2"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static hl_status shuttle_init(hl_comp *c)
{
    hl_out(c, OUT, 0.0);
    return HL_OK;
}

static hl_status shuttle_step(hl_comp *c, double t)
{
    (void)t;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2), *n3 = hl_port(c, P3);
    int first = n1[HL_HYD_P] > n2[HL_HYD_P];
    /* the inlet by index, not by a branch: the two pressures are often close */
    double *const inlet[2] = {n2, n1};
    double *ni = inlet[first], *no = inlet[!first];
    double zs = ni[HL_HYD_ZC] + n3[HL_HYD_ZC];
    double dc = ni[HL_HYD_C] - n3[HL_HYD_C];
    double q3 = 0.0;
    if (zs > 0.0)
        q3 = dc / zs;
    else if (dc != 0.0)
        return hl_comp_fail(c, HL_ERR_NUMERIC, first ? "P1" : "P2",
                            "the selected inlet and P3 are ideal sources (Zc = 0) at "
                            "different pressures; put a volume or a line at one of them");
    ni[HL_HYD_Q] = -q3;
    ni[HL_HYD_P] = hl_hyd_clamp0(ni[HL_HYD_C] - ni[HL_HYD_ZC] * q3);
    no[HL_HYD_Q] = 0.0;
    no[HL_HYD_P] = hl_hyd_clamp0(no[HL_HYD_C]);
    n3[HL_HYD_Q] = q3;
    n3[HL_HYD_P] = hl_hyd_clamp0(n3[HL_HYD_C] + n3[HL_HYD_ZC] * q3);
    hl_out(c, OUT, first ? -1.0 : 1.0);
    return HL_OK;
}

const hl_type hl_type_hydraulic_shuttle_valve = {
    .name = "hydraulic.shuttle_valve",
    .kind = HL_KIND_Q,
    .summary = "shuttle valve: P3 connected to whichever of P1, P2 has the higher pressure",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .state_size = 0,
    .init = shuttle_init,
    .step = shuttle_step,
    .equations = "if p1 > p2 (previous step): q3 = (c1 - c3)/(Zc1 + Zc3), q1 = -q3, q2 = 0, "
                 "out = -1; else q3 = (c2 - c3)/(Zc2 + Zc3), q2 = -q3, q1 = 0, out = +1; "
                 "p = max(c + Zc*q, 0)  [Hopsan HydraulicShuttleValve]",
};
