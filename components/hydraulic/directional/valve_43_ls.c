/* hydraulic.valve_43_ls — a 4/3 spool valve with a load-sensing port (Q component).
 *
 * Equations: the 4/3 valve of valve_43.c (Hopsan Hydraulic43Valve; shared code in
 * valve43_core.h), plus the load-sensing port PL (Hopsan Hydraulic43LoadSensingValve):
 *   pL = pA if xv >= 0, else pB          (ls_select = 0, Hopsan: the side the spool opens)
 *   pL = max(pA, pB)                     (ls_select = 1, hoplite extension, off by default)
 *   qL = (pL - cL)/ZcL, or 0 when ZcL = 0 (the port imposes pL on the LS line's C component)
 * with pA, pB the port pressures of this step after the valve solve.
 * Defaults as Hopsan's table (rho = 890 kg/m^3 here, 870 in Hydraulic43Valve).
 * Checks: tests/lib/directional/test_directional.c (ls_port).
 */
#include <math.h>

#include <hoplite/component.h>

#include "directional_types.h"
#include "valve43_core.h"

enum { PP, PT, PA, PB, PL, XV, FS };
enum { PAR_LS_SELECT = V43_NPARAMS };

static const hl_port_def ports[] = {
    {"PP", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "supply port P"},
    {"PT", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "tank port T"},
    {"PA", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load port A (P->A for xv > 0)"},
    {"PB", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load port B (P->B for xv < 0)"},
    {"PL", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "load-sensing port (pressure of A or B)"},
    {"xv", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "spool position"},
    {"F_s", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "N", "steady-state flow force on the spool, "
                                                   "positive towards +xv"},
};

static const hl_param_def params[] = {
    V43_PARAM_ROWS(890.0),
    [PAR_LS_SELECT] = {"ls_select", "", 0.0, 0.0, 1.0, HL_PAR_INTEGER,
                       "LS pressure: 0 port on the open side (A if xv >= 0, Hopsan), 1 the "
                       "higher of A and B",
                       NULL},
};
_Static_assert(HL_COUNT(params) == PAR_LS_SELECT + 1, "params[]: one row per parameter index");

typedef struct {
    v43_state v;
    double key_zcl, rzcl; /* 1/ZcL of the last ZcL (the LS line's, constant in a volume) */
} v43ls_state;

static hl_status valve43ls_init(hl_comp *c)
{
    v43ls_state *s = c->state;
    v43_init(c, &s->v, XV, FS);
    s->key_zcl = NAN;
    return HL_OK;
}

static hl_status valve43ls_step(hl_comp *c, double t)
{
    (void)t;
    v43ls_state *s = c->state;
    double *const n[4] = {hl_port(c, PP), hl_port(c, PT), hl_port(c, PA), hl_port(c, PB)};
    double xv = v43_step(c, &s->v, n, XV, FS);
    double pa = n[V43_NA][HL_HYD_P], pb = n[V43_NB][HL_HYD_P];
    double pl;
    if (c->par[PAR_LS_SELECT] != 0.0)
        pl = pa > pb ? pa : pb;
    else
        pl = xv >= 0.0 ? pa : pb;
    double *nl = hl_port(c, PL);
    double zcl = nl[HL_HYD_ZC];
    nl[HL_HYD_P] = pl;
    if (zcl != s->key_zcl) {
        s->key_zcl = zcl;
        s->rzcl = 1.0 / zcl;
    }
    /* (pL - cL)/ZcL as a product with the kept reciprocal (an ulp) */
    nl[HL_HYD_Q] = zcl != 0.0 ? (pl - nl[HL_HYD_C]) * s->rzcl : 0.0;
    return HL_OK;
}

const hl_type hl_type_hydraulic_valve_43_ls = {
    .name = "hydraulic.valve_43_ls",
    .kind = HL_KIND_Q,
    .summary = "4/3 spool valve with load-sensing port PL (pressure of the open load port)",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(v43ls_state),
    .init = valve43ls_init,
    .step = valve43ls_step,
    .equations = V43_EQUATIONS "; LS port: pL = pA if xv >= 0 else pB (ls_select 0, Hopsan "
                               "Hydraulic43LoadSensingValve) or max(pA, pB) (ls_select 1); "
                               "qL = (pL - cL)/ZcL (0 if ZcL = 0)",
};
