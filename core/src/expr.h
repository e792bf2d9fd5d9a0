/* hoplite — parameter expressions with units (expr.c). Private to core/src. */
#ifndef HOPLITE_EXPR_H
#define HOPLITE_EXPR_H

#include <hoplite/status.h>

#include "units.h"

/* Name lookup for expressions: returns HL_OK and sets *v and *dim (owned by the callee's
 * caller: the lookup returns a new dim), HL_ERR_UNKNOWN_NAME, or another error. */
typedef hl_status (*hl_expr_lookup)(void *ctx, const char *name, double *v, hl_dim **dim);

/* Evaluate "expr [unit]". *dim is a new dimension. The message (if any) goes to d at w. */
hl_status hl_expr_eval(const hl_units *u, const char *text, hl_expr_lookup lookup, void *ctx,
                       double *v, hl_dim **dim, hl_diag *d, hl_where w);

#endif
