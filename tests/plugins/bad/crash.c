/* A plug-in that misbehaves the ways native code can (docs/robustness.md, "Plug-ins that
 * crash"): each type copies in to out like the others of bad/, but one of its functions
 * faults (SIGSEGV), aborts, hangs, or ends the process with exit(0) (test.by_input: as
 * its input says, so that runs of one batch differ). The hoplite
 * program must report each one naming the plug-in and the component, and fail (exit 1). */
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include "table.h"

/* The fault is raised, not made by a null store: a store through a null pointer is
 * undefined behaviour, which the sanitizer build reports (and stops at) before any fault;
 * the signal is what a real fault delivers. */
static hl_status segv_init(hl_comp *c)
{
    raise(SIGSEGV);
    return copy_init(c);
}

static hl_status segv_step(hl_comp *c, double t)
{
    if (t > 0.005)
        raise(SIGSEGV);
    return copy_step(c, t);
}

static hl_status abort_step(hl_comp *c, double t)
{
    if (t > 0.005)
        abort();
    return copy_step(c, t);
}

static hl_status hang_init(hl_comp *c)
{
    while (c)
        pause();
    return HL_OK;
}

/* By its input, one run or another of a batch plan: 0 copies it, 1 hangs in a step, 2
 * faults in a step (an override of the signal feeding it picks the run's fate). */
static hl_status by_input_step(hl_comp *c, double t)
{
    double in = hl_in(c, 0);
    if (t > 0.005 && in > 1.5)
        raise(SIGSEGV);
    while (t > 0.005 && in > 0.5)
        pause();
    return copy_step(c, t);
}

static hl_status exit_init(hl_comp *c)
{
    (void)c;
    exit(0);
}

static const hl_type segv_init_type = {
    .name = "test.segv_init", .kind = HL_KIND_S, .summary = "faults in init",
    .ports = copy_ports, .nports = HL_COUNT(copy_ports), .init = segv_init, .step = copy_step,
};
static const hl_type segv_step_type = COPY_TYPE("test.segv_step", "faults in step", segv_step);
static const hl_type abort_step_type = COPY_TYPE("test.abort_step", "aborts in step", abort_step);
static const hl_type by_input_type =
    COPY_TYPE("test.by_input", "1 at the input: hangs in step; 2: faults in step", by_input_step);
static const hl_type hang_init_type = {
    .name = "test.hang_init", .kind = HL_KIND_S, .summary = "never returns from init",
    .ports = copy_ports, .nports = HL_COUNT(copy_ports), .init = hang_init, .step = copy_step,
};
static const hl_type exit_init_type = {
    .name = "test.exit_init", .kind = HL_KIND_S, .summary = "calls exit(0) in init",
    .ports = copy_ports, .nports = HL_COUNT(copy_ports), .init = exit_init, .step = copy_step,
};

static hl_status crash_register(hl_registry *r, const char *origin, hl_diag *d)
{
    static const hl_type *const all[] = {&segv_init_type, &segv_step_type, &abort_step_type,
                                         &exit_init_type, &hang_init_type, &by_input_type,
                                         NULL};
    return hl_registry_add_all(r, all, origin, d);
}

HL_PLUGIN_DEFINE("crash", crash_register)
