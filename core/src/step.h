/* hoplite — the step lists of a system (step.c): how its items are initialised in order,
 * the serial list they are stepped from, the latches and the subsystem item that runs a
 * subsystem's own lists (TLM_NOTES "Step semantics"). Private to core/src. */
#ifndef HOPLITE_STEP_H
#define HOPLITE_STEP_H

#include "model.h"

/* Step list[0 .. n-1] at time t in order; the first failing status stops it. */
static inline hl_status hl_run_list(hl_comp *const *list, size_t n, double t)
{
    for (size_t i = 0; i < n; i++) {
        hl_comp *c = list[i];
        hl_status s = c->type->step(c, t);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}

/* One step of a system's groups at time t (serial): S, the latches, C, Q, from the one
 * list s->all (the latches are an item of it), so that every step function is called from
 * one call site: the processor's indirect-branch predictor then learns the model's whole
 * sequence of step functions at that site (an extra site for the S list took the Position
 * Servo 18 % longer). */
static inline hl_status hl_sys_groups(hl_sys *s, double t)
{
    return hl_run_list(s->all, s->nall, t);
}

/* The pseudo-type of a subsystem item: its init() initialises the subsystem's items, its
 * step() runs the subsystem's groups (substeps times) inside the parent's group. */
extern const hl_type hl_subsystem_type;

/* Step of a system's latch item: copies the latched signals (state: the hl_sys). */
hl_status hl_latch_step(hl_comp *self, double t);

/* Initialise the items of system s: S in dependency order, then C, then Q, each in load
 * order; a subsystem item initialises its own items in its slot. The first failing status
 * (every component is still tried). */
hl_status hl_sys_init(hl_sys *s);

/* After every system is initialised: each system's step lists without the components
 * that declared constant outputs, and its serial list s->all. */
hl_status hl_step_lists(hl_model *m);

/* finish() of every component whose init() ran. */
void hl_finish_inited(hl_model *m);

#endif
