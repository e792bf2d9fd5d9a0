/* hoplite — the order stage of the build (order.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "def.h"
#include "layout.h"
#include "nodes.h"
#include "order.h"

/* The item of system s that contains component c (c itself, or the subsystem holding it). */
static hl_comp *item_in(hl_comp *c, const hl_sys *s)
{
    while (c && c->priv->sys != s)
        c = c->priv->sys->self;
    return c;
}

typedef struct edge_ctx {
    conn_ctx *x;
    size_t *writer_el; /* per node offset: element index of the signal writer, or SIZE_MAX */
} edge_ctx;

/* Writers an S item depends on: for every signal input of the item (its own, or any inside
 * it for a subsystem), the writer's item in the same system if that item is in the S group. */
static int item_deps(hl_model *m, edge_ctx *ec, hl_comp *item, hl_sys *s, hl_comp **deps,
                     int maxdeps)
{
    int nd = 0;
    conn_ctx *x = ec->x;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL)
            continue;
        if (port_dir(el->comp, el->port) != HL_DIR_IN)
            continue;
        if (item_in(el->comp, s) != item)
            continue;
        if (port_flags(el->comp, el->port) & HL_PORT_NO_FEEDTHROUGH)
            continue;
        size_t w = ec->writer_el[el->node];
        if (w == SIZE_MAX)
            continue;
        hl_comp *wi = item_in(x->el[w].comp, s);
        if (!wi || wi == item || wi->priv->group != HL_KIND_S)
            continue;
        int dup = 0;
        for (int k = 0; k < nd; k++)
            dup |= deps[k] == wi;
        if (!dup && nd < maxdeps)
            deps[nd++] = wi;
    }
    (void)m;
    return nd;
}

static int all_inputs_no_feedthrough(const hl_comp *c)
{
    if (c->priv->sub)
        return 0;
    int nin = 0, nnf = 0;
    for (int p = 0; p < c->type->nports; p++) {
        if (c->type->ports[p].dir != HL_DIR_IN)
            continue;
        nin++;
        nnf += (c->type->ports[p].flags & HL_PORT_NO_FEEDTHROUGH) != 0;
    }
    return nin > 0 && nin == nnf;
}

enum { MAX_DEPS = 256 };

static int by_type(const void *a, const void *b)
{
    const hl_comp *x = *(hl_comp *const *)a, *y = *(hl_comp *const *)b;
    int r = strcmp(x->type->name, y->type->name);
    if (r != 0)
        return r;
    return x->priv->index < y->priv->index ? -1 : x->priv->index > y->priv->index;
}


static hl_status sort_s(compile_ctx *cc, edge_ctx *ec, hl_sys *s)
{
    hl_model *m = cc->m;
    size_t n = s->ns;
    if (n == 0)
        return HL_OK;
    hl_comp **in = s->s;
    hl_comp **out = hl_calloc(n, sizeof *out);
    hl_comp ***dep = hl_calloc(n, sizeof *dep);
    int *ndep = hl_calloc(n, sizeof *ndep);
    if (!out || !dep || !ndep) {
        free(out);
        free(dep);
        free(ndep);
        return HL_ERR_NOMEM;
    }
    hl_comp *tmp[MAX_DEPS];
    int lost = 0;
    for (size_t i = 0; i < n; i++) {
        in[i]->priv->sort_mark = 0;
        ndep[i] = item_deps(m, ec, in[i], s, tmp, MAX_DEPS);
        dep[i] = hl_calloc((size_t)(ndep[i] ? ndep[i] : 1), sizeof **dep);
        if (dep[i])
            memcpy(dep[i], tmp, (size_t)ndep[i] * sizeof *tmp);
        else
            lost = 1;
    }
    if (lost) {
        for (size_t i = 0; i < n; i++)
            free(dep[i]);
        free(dep);
        free(ndep);
        free(out);
        return HL_ERR_NOMEM;
    }
    size_t placed = 0;
    /* blocks without feedthrough (unit delays) first: they read last step's inputs */
    for (size_t i = 0; i < n; i++)
        if (all_inputs_no_feedthrough(in[i])) {
            in[i]->priv->sort_mark = 1;
            out[placed++] = in[i];
        }
    /* Hopsan's stable sort: sweep in load order, place every block whose S writers are
     * placed, until a sweep places nothing */
    int progress = 1;
    while (progress && placed < n) {
        progress = 0;
        for (size_t i = 0; i < n; i++) {
            if (in[i]->priv->sort_mark)
                continue;
            int ready = 1;
            for (int k = 0; k < ndep[i] && ready; k++)
                ready = dep[i][k]->priv->sort_mark;
            if (ready) {
                in[i]->priv->sort_mark = 1;
                out[placed++] = in[i];
                progress = 1;
            }
        }
    }
    hl_status st = HL_OK;
    if (placed < n) {
        /* name one loop: walk unplaced dependencies until a block repeats */
        size_t start = 0;
        while (in[start]->priv->sort_mark)
            start++;
        hl_comp *chain[64];
        int nc = 0;
        hl_comp *cur = in[start];
        char msg[2048] = "";
        for (;;) {
            int seen = -1;
            for (int k = 0; k < nc; k++)
                if (chain[k] == cur)
                    seen = k;
            if (seen >= 0 || nc == 64) {
                size_t len = 0;
                for (int k = seen < 0 ? 0 : seen; k < nc && len < sizeof msg; k++)
                    len += (size_t)snprintf(msg + len, sizeof msg - len, "%s -> ", chain[k]->name);
                if (len < sizeof msg)
                    snprintf(msg + len, sizeof msg - len, "%s", cur->name);
                break;
            }
            chain[nc++] = cur;
            size_t ci = 0;
            while (in[ci] != cur)
                ci++;
            hl_comp *next = NULL;
            for (int k = 0; k < ndep[ci]; k++)
                if (!dep[ci][k]->priv->sort_mark)
                    next = dep[ci][k];
            if (!next)
                break;
            cur = next;
        }
        hl_where w = hl_loc_where(&in[start]->priv->def->loc);
        w.component = in[start]->name;
        st = cc_note(cc, hl_diag_error(m->diag, HL_ERR_LOOP, w,
                                    "algebraic loop among signal blocks: %s (each block needs "
                                    "the others' output of the same step; break the loop with "
                                    "a signal.unit_delay)",
                                    msg));
        for (size_t i = 0; i < n; i++)
            if (!in[i]->priv->sort_mark)
                out[placed++] = in[i];
    }
    memcpy(s->s, out, n * sizeof *out);
    for (size_t i = 0; i < n; i++)
        free(dep[i]);
    free(dep);
    free(ndep);
    free(out);
    return st;
}

hl_status hl_stage_order(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (!c->priv->sub)
            c->priv->group = c->type->kind;
    }
    edge_ctx ec = {x, hl_malloc((m->nnodevals ? m->nnodevals : 1) * sizeof(size_t))};
    if (!ec.writer_el)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < m->nnodevals; i++)
        ec.writer_el[i] = SIZE_MAX;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind == EL_COMP && port_domain(el->comp, el->port) == HL_DOMAIN_SIGNAL &&
            port_dir(el->comp, el->port) == HL_DIR_OUT)
            ec.writer_el[el->node] = e;
    }
    hl_status st = HL_OK;
    for (size_t si = 0; si < m->nsystems && st != HL_ERR_NOMEM; si++) {
        hl_sys *s = m->systems[si];
        size_t n = s->nitems;
        s->s = hl_calloc(n ? n : 1, sizeof *s->s);
        s->c = hl_calloc(n ? n : 1, sizeof *s->c);
        s->q = hl_calloc(n ? n : 1, sizeof *s->q);
        if (!s->s || !s->c || !s->q) {
            st = HL_ERR_NOMEM;
            break;
        }
        for (size_t i = 0; i < n; i++) {
            hl_comp *c = s->items[i];
            switch (c->priv->group) {
            case HL_KIND_S: s->s[s->ns++] = c; break;
            case HL_KIND_C: s->c[s->nc++] = c; break;
            case HL_KIND_Q: s->q[s->nq++] = c; break;
            }
        }
        if (sort_s(cc, &ec, s) == HL_ERR_NOMEM)
            st = HL_ERR_NOMEM;
        /* Stepping order within the C and within the Q group: by type name, then load
         * order. The order within a group changes no result (the latches below make every
         * same-group signal one step old), and components of one type in a row step
         * faster, the same code with the same call target (the Load Sensing System: 2 %).
         * The arena (layout.c) follows this order; init keeps load order (hl_sys_init). */
        qsort(s->c, s->nc, sizeof *s->c, by_type);
        qsort(s->q, s->nq, sizeof *s->q, by_type);
    }
    /* latches: a signal written by a C (Q) item and read by another C (Q) item of the same
     * system is read through a copy made before the group runs, i.e. one step old. This
     * keeps results independent of order and thread count. */
    for (size_t e = 0; e < x->n && st == HL_OK; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL ||
            port_dir(el->comp, el->port) != HL_DIR_IN)
            continue;
        size_t w = ec.writer_el[el->node];
        if (w == SIZE_MAX)
            continue;
        hl_comp *reader = el->comp, *writer = x->el[w].comp;
        /* find the lowest common system and the items there */
        hl_sys *s = reader->priv->sys;
        hl_comp *ri = NULL, *wi = NULL;
        for (; s; s = s->parent) {
            ri = item_in(reader, s);
            wi = item_in(writer, s);
            if (ri && wi)
                break;
        }
        if (!s || ri == wi || ri->priv->group != wi->priv->group || ri->priv->group == HL_KIND_S)
            continue;
        double *cell = hl_calloc(1, sizeof *cell);
        if (!cell) {
            st = HL_ERR_NOMEM;
            break;
        }
        double *src = &m->nodes[el->node];
        *cell = *src;
        int slot = reader->port_first[el->port];
        reader->node[slot] = cell;
        double ***srcs = ri->priv->group == HL_KIND_C ? &s->latch_src_c : &s->latch_src_q;
        double ***dsts = ri->priv->group == HL_KIND_C ? &s->latch_dst_c : &s->latch_dst_q;
        size_t *nl = ri->priv->group == HL_KIND_C ? &s->nlatch_c : &s->nlatch_q;
        double **ns_ = hl_realloc(*srcs, (*nl + 1) * sizeof **srcs);
        if (!ns_) {
            free(cell);
            st = HL_ERR_NOMEM;
            break;
        }
        *srcs = ns_;
        double **nd_ = hl_realloc(*dsts, (*nl + 1) * sizeof **dsts);
        if (!nd_) {
            free(cell);
            st = HL_ERR_NOMEM;
            break;
        }
        *dsts = nd_;
        (*srcs)[*nl] = src;
        (*dsts)[*nl] = cell;
        (*nl)++;
    }
    free(ec.writer_el);
    return st;
}
