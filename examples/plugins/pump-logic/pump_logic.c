/* forklift.pump_logic — the accumulator charging logic of the forklift thesis, as a
 * hoplite plug-in (S component). docs/plugins.md walks through this file.
 *
 * Source: the forklift steering thesis (/work/shared/seeds/000_f7aa6aeb4914e9d8.txt),
 * section 3.1 ("the Pump Logic is programmed to raise the pressure level to 230 bar in the
 * accumulator, and then let it drop down to 130 bar before refill. The pump should not be
 * activated between 130 and 230 bar when the pressure is decreasing") and Appendix 1 (its
 * Hopsan component Pump_Logic, with the memory constant k).
 *
 * Hysteresis with memory. `charged` is the thesis' k: 0 while charging, 1 from the moment
 * the pressure reached p_high until it falls below p_low. With p the input:
 *   charging (charged = 0): out = 1; when p >= p_high: charged = 1, out = 0
 *   charged  (charged = 1): out = 0; when p <  p_low:  charged = 0, out = 1
 * Between p_low and p_high the output keeps what it was: on while rising, off while falling.
 *
 * Initial state: k starts at 0 in Appendix 1 (no initialize() code, so its first step
 * switches the pump on whenever P1 < p_up). Here too: at init the pump is on if the
 * pressure is below p_high and off otherwise.
 *
 * Differences from Appendix 1, all deliberate:
 *   - p_high defaults to 230 bar as the thesis text and its Figure 12 say; the Appendix 1
 *     code defaults p_up to 210 bar.
 *   - Pressures are in Pa like every hoplite signal (parameters accept "130 bar"); the
 *     Hopsan code compares its input with constants given in bar.
 *   - Appendix 1 resets k when p < p_low but outputs 1 only from the next step; here the
 *     pump switches on in the step that sees p < p_low (one time step earlier).
 *   - p_low < p_high is checked at init (the thesis' code does not check).
 */
#include <math.h>

#include <hoplite/plugin.h>

enum { IN, OUT };         /* port indices, in the order of ports[] */
enum { PAR_LOW, PAR_HIGH }; /* parameter indices, in the order of params[] */

typedef struct {
    int charged; /* the thesis' memory k: 1 = reached p_high, waiting for p < p_low */
} pump_logic_state;

static const hl_port_def ports[] = {
    [IN] = {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "Pa", "accumulator pressure (absolute)"},
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "pump command: 1 run, 0 stop"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_LOW] = {"p_low", "Pa", 130e5, 0.0, HUGE_VAL, 0,
                 "pump starts when the pressure falls below this (thesis 3.1: 130 bar)", NULL},
    [PAR_HIGH] =
        {"p_high", "Pa", 230e5, 0.0, HUGE_VAL, 0,
         "pump stops when the pressure reaches this (thesis 3.1: 230 bar; its Appendix 1 code: "
         "210 bar)",
         NULL},
};
_Static_assert(HL_COUNT(params) == PAR_HIGH + 1, "params[]: one row per parameter index");

static hl_status pump_logic_init(hl_comp *c)
{
    pump_logic_state *s = c->state;
    const double p_low = c->par[PAR_LOW], p_high = c->par[PAR_HIGH];
    if (!(p_low < p_high))
        return hl_comp_fail(c, HL_ERR_RANGE, "p_low",
                            "p_low (%g Pa) must be below p_high (%g Pa)", p_low, p_high);
    s->charged = !(hl_in(c, IN) < p_high);
    hl_out(c, OUT, s->charged ? 0.0 : 1.0);
    return HL_OK;
}

static hl_status pump_logic_step(hl_comp *c, double t)
{
    (void)t;
    pump_logic_state *s = c->state;
    const double p = hl_in(c, IN);
    if (s->charged) {
        if (p < c->par[PAR_LOW])
            s->charged = 0;
    } else if (p >= c->par[PAR_HIGH]) {
        s->charged = 1;
    }
    hl_out(c, OUT, s->charged ? 0.0 : 1.0);
    return HL_OK;
}

static const hl_type pump_logic_type = {
    .name = "forklift.pump_logic",
    .kind = HL_KIND_S,
    .summary = "accumulator pump logic: on below p_low, off at p_high, hysteresis with memory",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(pump_logic_state),
    .init = pump_logic_init,
    .step = pump_logic_step,
    .equations = "charged: out = 0, charged = 0 when in < p_low; charging: out = 1, charged "
                 "= 1 when in >= p_high; init: charged = (in >= p_high)  [forklift thesis "
                 "3.1 and Appendix 1 Pump_Logic]",
};

static hl_status pump_logic_register(hl_registry *r, const char *origin, hl_diag *d)
{
    return hl_registry_add(r, &pump_logic_type, origin, d);
}

HL_PLUGIN_DEFINE("pump-logic", pump_logic_register)
