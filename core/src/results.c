/* hoplite — access to a run's results and the compiled model's tables (model.h). */
#include <math.h>
#include <string.h>

#include "model.h"

long hl_model_steps_total(const hl_model *m) { return m->nsteps; }
long hl_model_steps_done(const hl_model *m) { return m->step_no; }
double hl_model_time(const hl_model *m) { return m->t; }
int hl_model_threads_used(const hl_model *m) { return m->threads ? m->threads : 1; }
int hl_model_complete(const hl_model *m) { return m->complete; }
double hl_model_wall_seconds(const hl_model *m) { return m->wall; }
size_t hl_model_ncomponents(const hl_model *m) { return m->ncomps; }

size_t hl_results_nsamples(const hl_model *m) { return m->nsampled; }
size_t hl_results_nslots(const hl_model *m) { return m->nslots; }
const double *hl_results_time(const hl_model *m) { return m->streaming ? NULL : m->log_time; }
int hl_results_streamed(const hl_model *m) { return m->streaming; }
size_t hl_results_sink_failures(const hl_model *m) { return m->sink_failures; }
size_t hl_results_nvars(const hl_model *m) { return m->nlog; }

const char *hl_results_name(const hl_model *m, size_t i)
{
    return i < m->nlog ? m->vars[m->log_var[i]].name : NULL;
}

const char *hl_results_unit(const hl_model *m, size_t i)
{
    return i < m->nlog ? m->vars[m->log_var[i]].unit : NULL;
}

const char *hl_results_display_unit(const hl_model *m, size_t i)
{
    return i < m->nlog && m->log_display ? m->log_display[i] : NULL;
}

const double *hl_results_values(const hl_model *m, size_t i)
{
    return i < m->nlog && m->log_values ? m->log_values + i * m->nslots : NULL;
}

long hl_results_find(const hl_model *m, const char *name)
{
    for (size_t i = 0; i < m->nlog; i++)
        if (strcmp(m->vars[m->log_var[i]].name, name) == 0)
            return (long)i;
    return -1;
}

size_t hl_model_nparams(const hl_model *m) { return m->nparams; }
const char *hl_model_param_name(const hl_model *m, size_t i)
{
    return i < m->nparams ? m->params[i].name : NULL;
}
double hl_model_param_value(const hl_model *m, size_t i)
{
    return i < m->nparams ? m->params[i].value : NAN;
}
const char *hl_model_param_unit(const hl_model *m, size_t i)
{
    return i < m->nparams && m->params[i].unit ? m->params[i].unit : "";
}
const char *hl_model_param_text(const hl_model *m, size_t i)
{
    return i < m->nparams ? m->params[i].text : NULL;
}

size_t hl_model_nvariables(const hl_model *m) { return m->nvars; }
const char *hl_model_variable_name(const hl_model *m, size_t i)
{
    return i < m->nvars ? m->vars[i].name : NULL;
}

static unsigned long long fnv_bytes(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

unsigned long long hl_results_hash(const hl_model *m)
{
    unsigned long long h = 1469598103934665603ull;
    if (!m->log_time || m->streaming)
        return h;
    h = fnv_bytes(h, m->log_time, m->nsampled * sizeof(double));
    for (size_t i = 0; i < m->nlog; i++)
        h = fnv_bytes(h, m->log_values + i * m->nslots, m->nsampled * sizeof(double));
    return h;
}
