/* hoplite — exchanging values with a running model, for programs that embed models.
 *
 * A program that steps a model itself (hl_model_step) and couples it to something else —
 * another model, a co-simulation master, a script — needs two things between steps: the
 * current value of a variable, and a way to set a signal that the model reads. Both work
 * on the variables of the compiled model (the names hl_model_variable_name lists:
 * "valve.PA.p", "cmd.out"), by index:
 *
 *   long i = hl_model_variable_find(m, "cyl.P3.F");       once, after hl_model_init
 *   long u = hl_model_variable_find(m, "force_in.out");
 *   for (...) {
 *       hl_model_step(m, 10);
 *       double f = hl_model_variable_value(m, (size_t)i);
 *       hl_model_variable_set(m, (size_t)u, g(f));         read by the next step
 *   }
 *
 * What can be set: the output of a signal source that the kernel does not step, i.e. one
 * whose init() declared its output constant (hl_comp_set_constant): signal.input, made for
 * this, and signal.constant. Nothing else writes such a node, so a value set stays until it
 * is set again; every block that reads it sees it from the next step on (sample logging
 * included). Setting any other variable (a node a component writes every step, a wave
 * variable) would be overwritten or break the TLM relations, and is refused.
 *
 * Indices stay valid until the model is initialised again. Lookup is linear in the number
 * of variables: find once, keep the index. None of these calls allocates, prints or steps.
 */
#ifndef HOPLITE_EMBED_H
#define HOPLITE_EMBED_H

#include <stddef.h>

#include "api.h"
#include "model.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Index of a variable by full name, or -1 when there is none (or the model is not
 * initialised). */
HL_API long hl_model_variable_find(const hl_model *m, const char *name);

/* Current value of variable i, SI: what the last step (or init) left in it. NaN for an
 * index out of range or a model that is not initialised. */
HL_API double hl_model_variable_value(const hl_model *m, size_t i);

/* 1 when variable i is the output of a signal source the kernel does not step (it can be
 * set with hl_model_variable_set), else 0. */
HL_API int hl_model_variable_settable(const hl_model *m, size_t i);

/* Set variable i to `value` (SI) between steps. Fails, with a message naming the variable,
 * with HL_ERR_STATE when the model is not initialised, has failed or finished, or the
 * variable cannot be set (see above), and HL_ERR_RANGE for an index out of range or a
 * value that is not finite. */
HL_API hl_status hl_model_variable_set(hl_model *m, size_t i, double value);

#ifdef __cplusplus
}
#endif
#endif
