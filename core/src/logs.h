/* hoplite — the variables and logs stages of the build (logs.c): the table of the model's
 * variables, the logged ones and the results buffers. Private to core/src. */
#ifndef HOPLITE_LOGS_H
#define HOPLITE_LOGS_H

#include "compile.h"

/* Stage: m->vars, every endpoint's variables (components in load order, ports in table
 * order, multi-port connections last). */
hl_status hl_stage_vars(compile_ctx *cc);
/* Stage: the logged variables (<log>, else the defaults), the sample steps and the results
 * buffers, checked against the memory limit. */
hl_status hl_stage_logs(compile_ctx *cc);

#endif
