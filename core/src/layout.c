/* hoplite — the layout stages of the build (layout.h). */
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "layout.h"

hl_status hl_stage_ports(compile_ctx *cc)
{
    hl_model *m = cc->m;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        const hl_type *t = c->type;
        int nin = 0;
        for (int k = 0; k < t->nparams; k++)
            nin += (t->params[k].flags & HL_PAR_INPUT) != 0;
        int np = t->nports + nin;
        c->priv->nports_all = np;
        c->priv->input_param = hl_malloc((size_t)(np ? np : 1) * sizeof(int));
        c->port_first = hl_calloc((size_t)(np ? np : 1), sizeof(int));
        c->port_count = hl_calloc((size_t)(np ? np : 1), sizeof(int));
        if (!c->priv->input_param || !c->port_first || !c->port_count)
            return HL_ERR_NOMEM;
        for (int p = 0; p < t->nports; p++)
            c->priv->input_param[p] = -1;
        int p = t->nports;
        for (int k = 0; k < t->nparams; k++)
            if (t->params[k].flags & HL_PAR_INPUT)
                c->priv->input_param[p++] = k;
        if (t->state_size) {
            c->state = hl_calloc(1, t->state_size);
            if (!c->state)
                return HL_ERR_NOMEM;
        }
    }
    return HL_OK;
}

hl_status hl_stage_inputs(compile_ctx *cc)
{
    hl_model *m = cc->m;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        for (int p = c->type->nports; p < c->priv->nports_all; p++) {
            int k = c->priv->input_param[p];
            if (c->port_count[p] > 0)
                c->pin[k] = &c->node[c->port_first[p]][HL_SIG_VALUE];
            else
                c->node[c->port_first[p]][HL_SIG_VALUE] = c->par[k];
        }
    }
    return HL_OK;
}

/* Memory layout for stepping: every component's hot data (the hl_comp itself, its node
 * pointers, parameter values and pointers, port tables and state) is copied into one arena,
 * block after block in the order the groups run (S, C, Q, subsystems' insides after their
 * item), each block cache-line aligned. Stepping then walks memory forward instead of
 * chasing a dozen small allocations per component. */
enum { ARENA_ALIGN = 64 };

static size_t align_up(size_t n)
{
    return (n + ARENA_ALIGN - 1) & ~(size_t)(ARENA_ALIGN - 1);
}

static size_t block_size(const hl_comp *c)
{
    if (c->priv->sub)
        return align_up(sizeof(hl_comp));
    size_t np = (size_t)c->priv->nports_all, npar = (size_t)c->type->nparams;
    size_t n = sizeof(hl_comp);
    n += (size_t)c->priv->nslots * sizeof(double *);
    n += np * sizeof(double *);
    n += npar * (sizeof(double *) + sizeof(double));
    n += 2 * np * sizeof(int);
    n = (n + 15) & ~(size_t)15;
    n += c->type->state_size;
    return align_up(n);
}

static void order_sys(hl_sys *s, hl_comp **out, size_t *k)
{
    hl_comp **lists[3] = {s->s, s->c, s->q};
    size_t ns[3] = {s->ns, s->nc, s->nq};
    for (int g = 0; g < 3; g++)
        for (size_t i = 0; i < ns[g]; i++) {
            out[(*k)++] = lists[g][i];
            if (lists[g][i]->priv->sub)
                order_sys(lists[g][i]->priv->sub, out, k);
        }
}

hl_status hl_stage_compact(compile_ctx *cc)
{
    hl_model *m = cc->m;
    size_t n = m->ncomps;
    hl_comp **order = hl_calloc(n ? n : 1, sizeof *order);
    hl_comp **moved = hl_calloc(n ? n : 1, sizeof *moved);
    if (!order || !moved) {
        free(order);
        free(moved);
        return HL_ERR_NOMEM;
    }
    size_t k = 0;
    order_sys(m->top, order, &k);
    size_t total = 0;
    for (size_t i = 0; i < k; i++)
        total += block_size(order[i]);
    char *arena = aligned_alloc(ARENA_ALIGN, total ? total : ARENA_ALIGN);
    if (!arena) {
        free(order);
        free(moved);
        return HL_ERR_NOMEM;
    }
    memset(arena, 0, total ? total : ARENA_ALIGN);
    char *p = arena;
    for (size_t i = 0; i < k; i++) {
        hl_comp *c = order[i];
        size_t bs = block_size(c);
        hl_comp *nc = (hl_comp *)(void *)p;
        *nc = *c;
        char *q = p + sizeof(hl_comp);
        if (!c->priv->sub) {
            size_t np = (size_t)c->priv->nports_all, npar = (size_t)c->type->nparams;
            size_t nsl = (size_t)c->priv->nslots;
            double **node = (double **)(void *)q;
            memcpy(node, c->node, nsl * sizeof *node);
            q += nsl * sizeof(double *);
            double **port_node = (double **)(void *)q;
            for (size_t j = 0; j < np; j++)
                port_node[j] = node[c->port_first[j]];
            q += np * sizeof(double *);
            const double **pin = (const double **)(void *)q;
            q += npar * sizeof(double *);
            double *par = (double *)(void *)q;
            memcpy(par, c->par, npar * sizeof *par);
            q += npar * sizeof(double);
            for (size_t j = 0; j < npar; j++)
                pin[j] = c->pin[j] == &c->par[j] ? &par[j] : c->pin[j];
            int *first = (int *)(void *)q;
            memcpy(first, c->port_first, np * sizeof *first);
            q += np * sizeof(int);
            int *count = (int *)(void *)q;
            memcpy(count, c->port_count, np * sizeof *count);
            q += np * sizeof(int);
            q = arena + (((size_t)(q - arena) + 15) & ~(size_t)15);
            void *state = NULL;
            if (c->type->state_size) {
                state = q;
                memcpy(state, c->state, c->type->state_size);
            }
            free(c->node);
            free((void *)c->pin);
            free(c->par);
            free((void *)c->port_first);
            free((void *)c->port_count);
            free(c->state);
            nc->node = node;
            nc->port_node = port_node;
            nc->pin = pin;
            nc->par = par;
            nc->port_first = first;
            nc->port_count = count;
            nc->state = state;
        }
        moved[c->priv->index] = nc;
        p += bs;
    }
    for (size_t i = 0; i < n; i++)
        m->comps[i] = moved[i];
    /* the old structs share priv with the new ones; read them before freeing */
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        hl_comp **lists[4] = {s->items, s->s, s->c, s->q};
        size_t ns[4] = {s->nitems, s->ns, s->nc, s->nq};
        for (int g = 0; g < 4; g++)
            for (size_t i = 0; i < ns[g]; i++)
                lists[g][i] = moved[lists[g][i]->priv->index];
        if (s->self)
            s->self = moved[s->self->priv->index];
    }
    for (size_t i = 0; i < k; i++)
        free(order[i]);
    m->arena = arena;
    free(order);
    free(moved);
    return HL_OK;
}

