/* hoplite — the parameters stage of the build (params.c): system parameters with their
 * subsystem overrides, component parameters, evaluated with units and expressions (expr.c,
 * units.c) in the scope chain of their system. Private to core/src. */
#ifndef HOPLITE_PARAMS_H
#define HOPLITE_PARAMS_H

#include "compile.h"

typedef struct hl_scope hl_scope;

/* Stage: a scope per system, every system parameter evaluated (cycles named), every
 * component parameter evaluated, range-checked and listed in m->params. */
hl_status hl_stage_params(compile_ctx *cc);

/* Evaluate `text` in scope sc as a value of unit `unit` (SI); a problem is reported at w
 * and noted. */
hl_status hl_params_eval(compile_ctx *cc, hl_scope *sc, const char *text, const char *unit,
                         hl_where w, double *out);

void hl_scope_free(hl_scope *sc);

#endif
