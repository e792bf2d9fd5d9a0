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

void hl_model_pwatch_free(hl_model *m)
{
    free(m->pw_nodes);
    free(m->pw_sets);
    m->pw_nodes = NULL;
    m->pw_sets = NULL;
    m->npw_nodes = m->npw_sets = 0;
    m->pw_max = 0.0;
    m->pw_top = NULL;
}

/* The pressure watch's settings and nodes; none without a setting (a circuit without a
 * relief valve or pressure source has no pressure its nodes should stay under). */
static hl_status pwatch_init(hl_model *m)
{
    hl_model_pwatch_free(m);
    size_t ns = 0;
    for (size_t i = 0; i < m->ncomps; i++)
        for (int k = 0; !m->comps[i]->priv->sub && k < m->comps[i]->type->nparams; k++)
            ns += (m->comps[i]->type->params[k].flags & HL_PAR_PRESSURE_SETTING) != 0;
    if (ns == 0)
        return HL_OK;
    m->pw_sets = hl_calloc(ns, sizeof *m->pw_sets);
    unsigned char *seen = hl_calloc(m->nnodevals ? m->nnodevals : 1, 1);
    size_t nn = 0;
    for (size_t i = 0; seen && i < m->nvars; i++)
        nn += m->vars[i].pressure;
    m->pw_nodes = hl_calloc(nn ? nn : 1, sizeof *m->pw_nodes);
    if (!m->pw_sets || !seen || !m->pw_nodes) {
        free(seen);
        hl_model_pwatch_free(m);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < m->ncomps; i++) {
        const hl_comp *c = m->comps[i];
        for (int k = 0; !c->priv->sub && k < c->type->nparams; k++)
            if (c->type->params[k].flags & HL_PAR_PRESSURE_SETTING)
                m->pw_sets[m->npw_sets++] = (hl_pwatch_set){
                    (c->type->params[k].flags & HL_PAR_INPUT) ? c->pin[k] : &c->par[k], c,
                    c->type->params[k].name};
    }
    /* each node once, under its first name (components in load order) */
    for (size_t i = 0; i < m->nvars; i++) {
        const hl_var_entry *v = &m->vars[i];
        if (!v->pressure || v->ptr < m->nodes || v->ptr >= m->nodes + m->nnodevals)
            continue;
        size_t at = (size_t)(v->ptr - m->nodes);
        if (seen[at])
            continue;
        seen[at] = 1;
        m->pw_nodes[m->npw_nodes++] = (hl_pwatch_node){v->ptr, v->name, v->writer, 0};
    }
    free(seen);
    return HL_OK;
}

/* The components that watch their states, for hl_model_watch (after compact(): the
 * pointers are final), and the pressure watch. */
hl_status hl_model_watch_init(hl_model *m)
{
    if (pwatch_init(m) != HL_OK)
        return HL_ERR_NOMEM;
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

/* A node pressure above HL_PRESSURE_WATCH_FACTOR times the highest pressure setting so
 * far: a step too large (issue 24: the crane circuit at --step 0.1 puts its pump at 2135
 * bar behind a 200 bar relief valve). Warned once per node. */
static void pwatch(hl_model *m)
{
    for (size_t i = 0; i < m->npw_sets; i++)
        if (*m->pw_sets[i].value > m->pw_max) {
            m->pw_max = *m->pw_sets[i].value;
            m->pw_top = &m->pw_sets[i];
        }
    if (!m->pw_top)
        return;
    double limit = HL_PRESSURE_WATCH_FACTOR * m->pw_max;
    for (size_t i = 0; i < m->npw_nodes; i++) {
        hl_pwatch_node *n = &m->pw_nodes[i];
        if (n->warned || !(*n->p > limit))
            continue;
        n->warned = 1;
        const hl_comp *c = n->writer != SIZE_MAX ? m->comps[n->writer] : NULL;
        hl_where w = c ? hl_loc_where(&c->priv->def->loc) : hl_where_none();
        w.component = c ? c->name : NULL;
        w.time = m->t;
        hl_diag_add(m->diag, HL_OK, HL_LEVEL_WARNING, w,
                    "the pressure %s = %.4g Pa (%.4g bar) is more than %g times the highest "
                    "pressure setting in the model, %s.%s = %.4g Pa (%.4g bar); the results "
                    "are not physical from here (a step too large?)",
                    n->name, *n->p, *n->p / 1e5, HL_PRESSURE_WATCH_FACTOR, m->pw_top->comp->name,
                    m->pw_top->param,
                    m->pw_max, m->pw_max / 1e5);
    }
}

void hl_model_watch(hl_model *m)
{
    if (m->npw_sets)
        pwatch(m);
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
