/* hoplite — variables of a running model for embedding programs (embed.h). */
#include <math.h>
#include <string.h>

#include "model.h"

long hl_model_variable_find(const hl_model *m, const char *name)
{
    if (!m || !name || !m->compiled)
        return -1;
    for (size_t i = 0; i < m->nvars; i++)
        if (strcmp(m->vars[i].name, name) == 0)
            return (long)i;
    return -1;
}

double hl_model_variable_value(const hl_model *m, size_t i)
{
    return m && m->compiled && i < m->nvars ? *m->vars[i].ptr : NAN;
}

/* Whether v is a signal output port of a component that is not stepped (its init declared
 * the output constant): then nothing but the embedder writes that node after init. */
static int settable(const hl_model *m, const hl_var_entry *v)
{
    if (v->writer == SIZE_MAX || v->writer >= m->ncomps)
        return 0;
    const hl_comp *c = m->comps[v->writer];
    if (c->type->kind != HL_KIND_S || !c->priv->constant)
        return 0;
    for (int p = 0; p < c->type->nports; p++) {
        const hl_port_def *pd = &c->type->ports[p];
        if (pd->domain == HL_DOMAIN_SIGNAL && pd->dir == HL_DIR_OUT &&
            hl_port(c, p) + HL_SIG_VALUE == v->ptr)
            return 1;
    }
    return 0;
}

int hl_model_variable_settable(const hl_model *m, size_t i)
{
    return m && m->compiled && i < m->nvars && settable(m, &m->vars[i]);
}

hl_status hl_model_variable_set(hl_model *m, size_t i, double value)
{
    if (!m->compiled || m->failed || m->finished)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_none(),
                             "cannot set a variable: %s",
                             !m->compiled ? "the model is not initialised"
                             : m->failed  ? "the run has failed"
                                          : "the run has finished");
    if (i >= m->nvars)
        return hl_diag_error(m->diag, HL_ERR_RANGE, hl_where_none(),
                             "cannot set variable %zu: the model has %zu variables", i,
                             m->nvars);
    hl_var_entry *v = &m->vars[i];
    hl_where w = hl_where_none();
    w.variable = v->name;
    if (!settable(m, v))
        return hl_diag_error(m->diag, HL_ERR_STATE, w,
                             "'%s' cannot be set: only the output of a signal source that "
                             "is not stepped can (signal.input, signal.constant)",
                             v->name);
    if (!isfinite(value))
        return hl_diag_error(m->diag, HL_ERR_RANGE, w, "cannot set '%s' to %g", v->name,
                             value);
    *v->ptr = value;
    return HL_OK;
}
