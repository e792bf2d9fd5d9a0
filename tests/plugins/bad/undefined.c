/* A plug-in calling a kernel function that does not exist: the dynamic loader refuses it
 * at load time (RTLD_NOW), not in the middle of a run. */
#include "table.h"

void hl_no_such_kernel_function(hl_comp *c);

static hl_status undef_step(hl_comp *c, double t)
{
    (void)t;
    hl_no_such_kernel_function(c);
    return HL_OK;
}

static const hl_type undef_type =
    COPY_TYPE("undefined.calls_missing", "calls a function nobody defines", undef_step);

ONE_TYPE_PLUGIN("undefined", undef_type)
