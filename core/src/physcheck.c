/* hoplite — the kernel's physical checks: the step against what each component can take
 * (hl_type.max_step, after init), and the run-time watch of states leaving their physical
 * range (hl_type.watch, at logged samples). Both only warn; the command line's --strict
 * makes warnings errors (docs/checks.md).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "def.h"
#include "model.h"

/* Warn for every component whose declared largest step is below its system's step. */
void hl_model_check_steps(hl_model *m)
{
    for (size_t i = 0; i < m->ncomps; i++) {
        const hl_comp *c = m->comps[i];
        if (!c || c->priv->sub || !c->type->max_step || !c->priv->inited)
            continue;
        hl_step_limit lim = {HUGE_VAL, NAN, ""};
        if (!c->type->max_step(c, &lim) || !(c->dt > lim.max_step))
            continue;
        hl_where w = hl_loc_where(&c->priv->def->loc);
        w.component = c->name;
        /* a step of at most lim.max_step, rounded down to 2 significant digits */
        double e = pow(10.0, floor(log10(lim.max_step)) - 1.0);
        double use = floor(lim.max_step / e) * e;
        hl_diag_add(m->diag, HL_OK, HL_LEVEL_WARNING, w,
                    "the step %g s is too large for this %s: %s is %.3g s, so the step should "
                    "be at most %.2g s (use --step %.2g or smaller)",
                    c->dt, c->type->name, lim.what, lim.time, lim.max_step, use);
    }
}

/* The components that watch their states, for hl_model_watch (after compact(): the
 * pointers are final). */
hl_status hl_model_watch_init(hl_model *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->ncomps; i++)
        n += !m->comps[i]->priv->sub && m->comps[i]->type->watch != NULL;
    free(m->watch);
    m->watch = NULL;
    m->nwatch = 0;
    if (n == 0)
        return HL_OK;
    m->watch = hl_calloc(n, sizeof *m->watch);
    if (!m->watch)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < m->ncomps; i++)
        if (!m->comps[i]->priv->sub && m->comps[i]->type->watch)
            m->watch[m->nwatch++].comp = m->comps[i];
    return HL_OK;
}

void hl_model_watch(hl_model *m)
{
    for (size_t i = 0; i < m->nwatch; i++) {
        hl_watch_entry *e = &m->watch[i];
        char msg[256];
        if (e->warned || !e->comp->type->watch(e->comp, msg, sizeof msg))
            continue;
        e->warned = 1;
        hl_where w = hl_loc_where(&e->comp->priv->def->loc);
        w.component = e->comp->name;
        w.time = m->t;
        hl_diag_add(m->diag, HL_OK, HL_LEVEL_WARNING, w,
                    "%s; the results are not physical from here (a step too large, or a "
                    "missing end stop or relief valve?)",
                    msg);
    }
}
