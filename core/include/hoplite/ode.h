/* hoplite — the continuous-state service (ARCHITECTURE §2 "Continuous states and SUNDIALS").
 *
 * A component whose own states have stiff or nonlinear dynamics (a planar mechanism: angles
 * and angular rates) declares them to this service instead of discretising them by hand.
 * The service integrates y' = f(t, y) with SUNDIALS CVODE (BDF, Newton iteration with a
 * dense direct linear solver and a difference-quotient Jacobian) across each time step,
 * while the component holds its port wave variables c, Zc constant over the step: that is
 * the TLM coupling, the step being the transmission delay of the lines.
 *
 * Ownership and life:
 *   - hl_ode_create() is called from the component's init(); it allocates everything the
 *     integrator will ever need (its own SUNContext, so components stepped on different
 *     threads never share one, the state vector, the matrix and the linear solver).
 *   - hl_ode_advance() is called from step(): it does not allocate, print or touch anything
 *     but the object; a CVODE failure becomes an hl_status and a message naming the
 *     component, the time and CVODE's own reason (through hl_comp_fail).
 *   - hl_ode_destroy() is called from the component's finish() (which the kernel calls after
 *     every run that reached init, failed or not) and from its init() on a later failure.
 *     Destroying NULL is a no-op, so finish() may call it unconditionally.
 * The right-hand side is called only from inside hl_ode_create/advance/reset, on the thread
 * that calls them.
 */
#ifndef HOPLITE_ODE_H
#define HOPLITE_ODE_H

#include "api.h"
#include "component.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hl_ode hl_ode;

/* Right-hand side ydot = f(t, y), n values each; user is hl_ode_def.user. Return 0 on
 * success, a positive value for a recoverable failure (CVODE retries with a smaller step),
 * a negative value for an unrecoverable one (the step fails). t in s. */
typedef int (*hl_ode_rhs_fn)(double t, const double *y, double *ydot, void *user);

/* What a component asks for. Fill it from hl_ode_def_default() and change what it needs. */
typedef struct hl_ode_def {
    int n;               /* number of states, >= 1 */
    hl_ode_rhs_fn rhs;   /* required */
    void *user;          /* passed to rhs, typically the component's state */
    double rtol;         /* relative tolerance (default 1e-6) */
    double atol;         /* absolute tolerance in the states' units (default 1e-8) */
    const double *atol_v; /* optional: n absolute tolerances (copied), overrides atol */
    double h_max;        /* largest internal step, s; 0 = no limit (default) */
    long max_steps;      /* internal steps allowed in one hl_ode_advance (default 5000) */
} hl_ode_def;

/* Defaults as documented above, with n = 0 and rhs = NULL to be filled in. */
HL_API hl_ode_def hl_ode_def_default(void);

/* Create the integrator for component c (used in messages) with start time t0 (s) and
 * start state y0 (n values, copied). On failure returns a status after hl_comp_fail and
 * leaves *out NULL. Call from init() only: it allocates. */
HL_API hl_status hl_ode_create(hl_comp *c, const hl_ode_def *def, double t0, const double *y0,
                               hl_ode **out);

/* Integrate from the object's current time to t_end (> current time, s) without stepping
 * past t_end, and copy the state at t_end into y (n values). The rhs sees the inputs the
 * component holds in its own state during the call. No allocation. */
HL_API hl_status hl_ode_advance(hl_ode *o, double t_end, double *y);

/* Restart from (t, y) after a discontinuity of the state or of the right-hand side that
 * the integrator's history must not smooth over (an end stop, a reset). No allocation. */
HL_API hl_status hl_ode_reset(hl_ode *o, double t, const double *y);

/* The object's current time, s, and its state there (n values, owned by the object). */
HL_API double hl_ode_time(const hl_ode *o);
HL_API const double *hl_ode_state(const hl_ode *o);

/* Statistics since create: internal steps taken and right-hand-side evaluations (the
 * latter includes those of the difference-quotient Jacobian). */
HL_API long hl_ode_nsteps(const hl_ode *o);
HL_API long hl_ode_nrhs(const hl_ode *o);

/* Free everything; NULL is allowed. */
HL_API void hl_ode_destroy(hl_ode *o);

#ifdef __cplusplus
}
#endif
#endif
