/* hoplite — the step lists of a system (step.h).
 *
 * A system steps S in dependency order, then its latches, then C, then Q (TLM_NOTES "Step
 * semantics"); a subsystem item runs its system's lists substeps times inside the group
 * its boundary put it in. Stepping allocates nothing and calls no lookups: the lists and
 * node pointers were resolved when the model was built.
 */
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "step.h"

static inline void run_latches(double *const *src, double *const *dst, size_t n)
{
    for (size_t i = 0; i < n; i++)
        *dst[i] = *src[i];
}

hl_status hl_latch_step(hl_comp *self, double t)
{
    (void)t;
    const hl_sys *s = self->state;
    run_latches(s->latch_src_c, s->latch_dst_c, s->nlatch_c);
    run_latches(s->latch_src_q, s->latch_dst_q, s->nlatch_q);
    return HL_OK;
}

static hl_status sys_step(hl_comp *self, double t)
{
    hl_sys *s = self->priv->sub;
    if (s->substeps == 1) {
        s->t = t;
        return hl_sys_groups(s, t);
    }
    for (long k = 0; k < s->substeps; k++) {
        s->t += s->dt;
        hl_status st = hl_sys_groups(s, s->t);
        if (st != HL_OK)
            return st;
    }
    /* keep the subsystem's clock on the parent's at the end of the parent step */
    s->t = t;
    return HL_OK;
}

static hl_status sub_init(hl_comp *c)
{
    return hl_sys_init(c->priv->sub);
}

const hl_type hl_subsystem_type = {
    .name = "core.subsystem",
    .kind = HL_KIND_S,
    .summary = "a subsystem running its own S -> C -> Q inside its parent's group",
    .init = sub_init,
    .step = sys_step,
};

/* The latches of a system as an item of its serial step list, between S and C. */
static const hl_type latch_type = {
    .name = "core.latches",
    .kind = HL_KIND_S,
    .summary = "copies the signals latched between groups",
    .step = hl_latch_step,
};

static hl_status init_list(hl_comp **list, size_t n)
{
    hl_status first = HL_OK;
    for (size_t i = 0; i < n; i++) {
        hl_comp *c = list[i];
        c->priv->inited = 1;
        hl_status s = c->type->init(c);
        if (s != HL_OK && first == HL_OK)
            first = s;
        if (s != HL_OK && hl_diag_errors(c->priv->model->diag) == 0)
            hl_comp_fail(c, s, NULL, "initialisation failed (%s)", hl_status_text(s));
    }
    return first;
}

/* Initialise the items of one group in load order (the C and Q lists are in stepping
 * order, by type). */
static hl_status init_group(hl_sys *s, hl_kind g)
{
    hl_status first = HL_OK;
    for (size_t i = 0; i < s->nitems; i++) {
        hl_comp *c = s->items[i];
        if (c->priv->group != g)
            continue;
        hl_status st = init_list(&c, 1);
        if (first == HL_OK)
            first = st;
    }
    return first;
}

hl_status hl_sys_init(hl_sys *s)
{
    hl_status a = init_list(s->s, s->ns); /* in dependency order */
    hl_status b = init_group(s, HL_KIND_C);
    hl_status c = init_group(s, HL_KIND_Q);
    return a != HL_OK ? a : b != HL_OK ? b : c;
}

/* Leave the components whose init() declared constant outputs (hl_comp_set_constant) out
 * of a step list, keeping the order of the rest. */
static size_t drop_constant(hl_comp **list, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (!list[i]->priv->constant)
            list[k++] = list[i];
    return k;
}

/* The serial step list (hl_sys_groups): S, an item that runs the latches (when there are
 * any), C, Q. */
hl_status hl_step_lists(hl_model *m)
{
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        s->ns = drop_constant(s->s, s->ns);
        s->nc = drop_constant(s->c, s->nc);
        s->nq = drop_constant(s->q, s->nq);
        size_t nl = s->nlatch_c + s->nlatch_q > 0;
        s->nall = s->ns + nl + s->nc + s->nq;
        s->all = hl_calloc(s->nall ? s->nall : 1, sizeof *s->all);
        if (!s->all)
            return HL_ERR_NOMEM;
        s->latch_item.type = &latch_type;
        s->latch_item.name = "(latches)";
        s->latch_item.state = s;
        hl_comp **a = s->all;
        memcpy(a, s->s, s->ns * sizeof *a);
        a += s->ns;
        if (nl)
            *a++ = &s->latch_item;
        memcpy(a, s->c, s->nc * sizeof *a);
        memcpy(a + s->nc, s->q, s->nq * sizeof *a);
    }
    return HL_OK;
}

void hl_finish_inited(hl_model *m)
{
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->type->finish && c->priv->inited)
            c->type->finish(c);
    }
}
