/* hydraulic.line — lossless transmission line with a wave delay (C component).
 *
 * Model (Hopsan HydraulicTLMlossless; TLM_NOTES "Components"): a line of characteristic
 * impedance Z_c (= rho*a/A for oil of density rho and wave speed a = sqrt(beta/rho) in a
 * pipe of area A) and one-way wave time deltat (= L/a for a line of length L):
 *   c1(t) = alpha*c1(t - dt) + (1 - alpha)*(p2 + Z_c*q2)(t - deltat)
 *   c2(t) = alpha*c2(t - dt) + (1 - alpha)*(p1 + Z_c*q1)(t - deltat)
 * Discretisation (Hopsan): the filtered value is pushed through a delay buffer of
 * N = floor((deltat - dt)/dt + 0.5) steps (at least 1), and the TLM step adds one more, so
 * a wave needs N + 1 steps = deltat (when deltat is a whole number of steps, >= 2 dt) to
 * cross. Like Hopsan, the filter's old value is the delayed c written at the port.
 * Initialise: c_k = p_k0 + Z_c*q_k0 at each port, the buffers filled with it.
 * Z_c and alpha may follow signals; deltat fixes the buffer at init.
 * Check: tests/lib/actuators/test_actuators.c (line_delay: a step arrives after deltat,
 * doubles at the closed end and returns at 2*deltat).
 */
#include <math.h>
#include <stdlib.h>

#include <hoplite/component.h>
#include <hoplite/alloc.h>

#include "actuators_types.h"

enum { P1, P2 };
enum { PAR_ALPHA, PAR_ZC, PAR_DELTAT };

typedef struct {
    double *buf; /* 2*n values: the delay of c1 then of c2, circular */
    int n;       /* delay steps N */
    int head;    /* index of the oldest value */
} line_state;

static const hl_port_def ports[] = {
    [P1] = {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "end 1 (q1 > 0 into the line)"},
    [P2] = {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "end 2 (q2 > 0 into the line)"},
};
_Static_assert(HL_COUNT(ports) == P2 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_ALPHA] = {"alpha", "", 0.0, 0.0, 0.99, HL_PAR_INPUT,
                   "low-pass coefficient of the wave variables", NULL},
    [PAR_ZC] = {"Z_c", "Pa*s/m^3", 1.0e9, 0.0, HUGE_VAL, HL_PAR_INPUT,
                "characteristic impedance (rho*a/A)", NULL},
    [PAR_DELTAT] = {"deltat", "s", 0.1, 0.0, HUGE_VAL, 0,
                    "time delay of a wave through the line (L/a)", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_DELTAT + 1, "params[]: one row per parameter index");

static hl_status line_init(hl_comp *c)
{
    line_state *s = c->state;
    double zc = hl_pin(c, PAR_ZC), dt = c->dt, td = c->par[PAR_DELTAT];
    if (td - dt < 0.0)
        hl_comp_warn(c, "deltat", "deltat = %g s is below the time step %g s; the delay is 2 steps",
                     td, dt);
    double steps = (td - dt) / dt + 0.5;
    if (!(steps < 1e8))
        return hl_comp_fail(c, HL_ERR_INIT, "deltat", "deltat = %g s needs %g delay steps",
                            td, steps);
    int n = (int)steps;
    if (n < 1)
        n = 1;
    s->buf = hl_malloc(2 * (size_t)n * sizeof(double));
    if (!s->buf)
        return hl_comp_fail(c, HL_ERR_INIT, "deltat", "out of memory for %d delay steps", n);
    s->n = n;
    s->head = 0;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double c1 = n1[HL_HYD_P] + zc * n1[HL_HYD_Q];
    double c2 = n2[HL_HYD_P] + zc * n2[HL_HYD_Q];
    for (int i = 0; i < n; i++) {
        s->buf[i] = c1;
        s->buf[n + i] = c2;
    }
    n1[HL_HYD_C] = c1;
    n1[HL_HYD_ZC] = zc;
    n2[HL_HYD_C] = c2;
    n2[HL_HYD_ZC] = zc;
    return HL_OK;
}

static hl_status line_step(hl_comp *c, double t)
{
    (void)t;
    line_state *s = c->state;
    double *n1 = hl_port(c, P1), *n2 = hl_port(c, P2);
    double alpha = hl_pin(c, PAR_ALPHA), zc = hl_pin(c, PAR_ZC);
    double c1 = alpha * n1[HL_HYD_C] + (1.0 - alpha) * (n2[HL_HYD_P] + zc * n2[HL_HYD_Q]);
    double c2 = alpha * n2[HL_HYD_C] + (1.0 - alpha) * (n1[HL_HYD_P] + zc * n1[HL_HYD_Q]);
    /* pop the oldest, push the new one in its place */
    int h = s->head;
    double o1 = s->buf[h], o2 = s->buf[s->n + h];
    s->buf[h] = c1;
    s->buf[s->n + h] = c2;
    s->head = h + 1 < s->n ? h + 1 : 0;
    n1[HL_HYD_C] = o1;
    n1[HL_HYD_ZC] = zc;
    n2[HL_HYD_C] = o2;
    n2[HL_HYD_ZC] = zc;
    return HL_OK;
}

static void line_finish(hl_comp *c)
{
    line_state *s = c->state;
    free(s->buf);
    s->buf = NULL;
}

/* A wave crosses in N + 1 >= 2 steps (line_init), so a wave time below two steps is
 * lengthened to 2*dt. */
static int line_max_step(const hl_comp *c, hl_step_limit *lim)
{
    double T = c->par[PAR_DELTAT];
    if (!(T > 0.0))
        return 0;
    lim->time = T;
    lim->max_step = 0.5 * T;
    lim->what = "the wave time deltat, at least two steps (a shorter one becomes 2*dt)";
    return 1;
}

const hl_type hl_type_hydraulic_line = {
    .name = "hydraulic.line",
    .kind = HL_KIND_C,
    .summary = "lossless transmission line, impedance Z_c, wave delay deltat",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(line_state),
    .init = line_init,
    .step = line_step,
    .finish = line_finish,
    .equations = "c1(t) = alpha*c1(t-dt) + (1-alpha)*(p2 + Z_c*q2)(t - deltat); "
                 "c2(t) = alpha*c2(t-dt) + (1-alpha)*(p1 + Z_c*q1)(t - deltat); Zc = Z_c; "
                 "delay buffer of round(deltat/dt - 1) >= 1 steps plus the TLM step  "
                 "[Hopsan HydraulicTLMlossless]",
    .max_step = line_max_step,
};
