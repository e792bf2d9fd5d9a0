/* signal.sr_latch — a set-reset latch (S component).
 *
 * Equation (Hopsan SignalSRlatch, P. Krus 2015), with lim(x) = min(max(x, 0), 1):
 *   Q_n = lim( lim(S (1 - lim R)) - lim(R (1 - lim S)) + lim(Q_{n-1} lim((1 - lim R)(1 - lim S))) )
 *   notQ_n = 1 - Q_n
 * For 0/1 inputs: set alone turns Q on, reset alone turns it off, neither holds it, both
 * turn it off. Init: Q and notQ are their own start values (defaults 0 and 1), as Hopsan's
 * initialize leaves its outputs at their start values (Qstate 0, notQstate 1, set apart);
 * the inputs act from the first step, as in Hopsan, and notQ = 1 - Q from then on.
 * Check: tests/lib/signal/test_sr_latch.c.
 */
#include <hoplite/component.h>

#include "signal_types.h"

enum { SET, RESET, Q, NOTQ };

static const hl_port_def ports[] = {
    [SET] = {"set", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "on condition (1 = set)"},
    [RESET] = {"reset", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "off condition (1 = reset)"},
    [Q] = {"Q", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "logical state"},
    [NOTQ] = {"notQ", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "1 - Q"},
};
_Static_assert(HL_COUNT(ports) == NOTQ + 1, "ports[]: one row per port index");

/* Hopsan's start values of Qstate and notQstate */
static const hl_start_def starts[] = {
    {"Q", "value", 0.0},
    {"notQ", "value", 1.0},
};

typedef struct {
    double q;
} latch_state;

static double lim01(double x)
{
    return x < 0.0 ? 0.0 : x > 1.0 ? 1.0 : x;
}

static hl_status latch_step(hl_comp *c, double t)
{
    (void)t;
    latch_state *s = c->state;
    double set = hl_in(c, SET), reset = hl_in(c, RESET);
    double sl = lim01(set), rl = lim01(reset);
    s->q = lim01(lim01(set * (1.0 - rl)) - lim01(reset * (1.0 - sl)) +
                 lim01(s->q * lim01((1.0 - rl) * (1.0 - sl))));
    hl_out(c, Q, s->q);
    hl_out(c, NOTQ, 1.0 - s->q);
    return HL_OK;
}

static hl_status latch_init(hl_comp *c)
{
    latch_state *s = c->state;
    s->q = hl_start(c, Q, 0, HL_SIG_VALUE);
    hl_out(c, Q, s->q);
    hl_out(c, NOTQ, hl_start(c, NOTQ, 0, HL_SIG_VALUE));
    return HL_OK;
}

const hl_type hl_type_signal_sr_latch = {
    .name = "signal.sr_latch",
    .kind = HL_KIND_S,
    .summary = "set-reset latch: Q = 1 after set, 0 after reset, held in between",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = NULL,
    .nparams = 0,
    .starts = starts,
    .nstarts = HL_COUNT(starts),
    .state_size = sizeof(latch_state),
    .init = latch_init,
    .step = latch_step,
    .equations = "Q = lim(lim(S(1-lim R)) - lim(R(1-lim S)) + lim(Q_prev lim((1-lim R)(1-lim S))))"
                 ", notQ = 1 - Q  [Hopsan SignalSRlatch]",
};
