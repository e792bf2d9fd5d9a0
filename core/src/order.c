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

/* The S items each S item depends on: for every signal input of the item (its own, or any
 * inside it for a subsystem) that has feedthrough, the writer's item in the same system if
 * that item is in the S group; each once, in the order of the inputs' endpoints. Stored by
 * component index: the dependencies of m->comps[i] are dep[first[i] .. first[i + 1]). */
typedef struct deps {
    size_t *first;
    hl_comp **dep;
} deps;

typedef struct dep_edge {
    size_t reader; /* component index of the reading item */
    hl_comp *writer;
} dep_edge;

static void deps_free(deps *d)
{
    free(d->first);
    free(d->dep);
    d->first = NULL;
    d->dep = NULL;
}

/* One pass over the endpoints (each input is looked at in every system around it, at most
 * the nesting depth), then the edges bucketed by reader: cost linear in the model. */
static hl_status find_deps(hl_model *m, conn_ctx *x, const size_t *writer_el, deps *d)
{
    dep_edge *edge = NULL;
    size_t nedge = 0, capedge = 0;
    size_t *stamp = NULL;
    d->first = hl_calloc(m->ncomps + 1, sizeof *d->first);
    hl_status st = d->first ? HL_OK : HL_ERR_NOMEM;
    for (size_t e = 0; e < x->n && st == HL_OK; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL ||
            port_dir(el->comp, el->port) != HL_DIR_IN ||
            (port_flags(el->comp, el->port) & HL_PORT_NO_FEEDTHROUGH))
            continue;
        size_t w = writer_el[el->node];
        if (w == SIZE_MAX)
            continue;
        for (hl_sys *s = el->comp->priv->sys; s && st == HL_OK; s = s->parent) {
            hl_comp *ri = item_in(el->comp, s), *wi = item_in(x->el[w].comp, s);
            if (!wi || wi == ri || ri->priv->group != HL_KIND_S ||
                wi->priv->group != HL_KIND_S)
                continue;
            if (!hl_grow(&edge, &capedge, nedge, sizeof *edge))
                st = HL_ERR_NOMEM;
            else
                edge[nedge++] = (dep_edge){ri->priv->index, wi};
        }
    }
    /* bucket by reader (stable: element order kept), dropping repeats */
    d->dep = st == HL_OK ? hl_malloc((nedge ? nedge : 1) * sizeof *d->dep) : NULL;
    stamp = st == HL_OK ? hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *stamp) : NULL;
    if (st == HL_OK && (!d->dep || !stamp))
        st = HL_ERR_NOMEM;
    if (st == HL_OK) {
        for (size_t k = 0; k < nedge; k++)
            d->first[edge[k].reader + 1]++;
        for (size_t i = 0; i < m->ncomps; i++)
            d->first[i + 1] += d->first[i];
        size_t *fill = stamp; /* the next free place of each reader, reused as the stamp */
        for (size_t i = 0; i < m->ncomps; i++)
            fill[i] = d->first[i];
        for (size_t k = 0; k < nedge; k++)
            d->dep[fill[edge[k].reader]++] = edge[k].writer;
        /* repeats: a writer already listed for this reader (mark = reader index + 1) */
        for (size_t i = 0; i < m->ncomps; i++)
            stamp[i] = 0;
        size_t out = 0;
        for (size_t i = 0; i < m->ncomps; i++) {
            size_t lo = d->first[i], hi = d->first[i + 1];
            d->first[i] = out;
            for (size_t k = lo; k < hi; k++) {
                hl_comp *wc = d->dep[k];
                if (stamp[wc->priv->index] == i + 1)
                    continue;
                stamp[wc->priv->index] = i + 1;
                d->dep[out++] = wc;
            }
        }
        d->first[m->ncomps] = out;
    }
    free(edge);
    free(stamp);
    if (st != HL_OK)
        deps_free(d);
    return st;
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

static int by_type(const void *a, const void *b)
{
    const hl_comp *x = *(hl_comp *const *)a, *y = *(hl_comp *const *)b;
    int r = strcmp(x->type->name, y->type->name);
    if (r != 0)
        return r;
    return x->priv->index < y->priv->index ? -1 : x->priv->index > y->priv->index;
}

/* Name one loop among the S items left unplaced: walk unplaced dependencies from the first
 * of them until a block repeats. */
static hl_status report_loop(compile_ctx *cc, const deps *d, hl_sys *s)
{
    hl_comp **in = s->s;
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
        size_t ci = cur->priv->index;
        hl_comp *next = NULL;
        for (size_t k = d->first[ci]; k < d->first[ci + 1]; k++)
            if (!d->dep[k]->priv->sort_mark)
                next = d->dep[k];
        if (!next)
            break;
        cur = next;
    }
    hl_where w = hl_loc_where(&in[start]->priv->def->loc);
    w.component = in[start]->name;
    return cc_note(cc, hl_diag_error(cc->m->diag, HL_ERR_LOOP, w,
                                     "algebraic loop among signal blocks: %s (each block needs "
                                     "the others' output of the same step; break the loop with "
                                     "a signal.unit_delay)",
                                     msg));
}

/* Hopsan's stable sort of the S group: blocks without feedthrough (unit delays: they read
 * last step's inputs) first; then sweeps in load order, each placing every block whose S
 * writers are placed (those placed earlier in the same sweep included), until a sweep
 * places nothing; blocks never placed are an algebraic loop, reported and appended in load
 * order.
 * The same order in linear time: block i is placed in sweep
 *   sweep(i) = max(1, max over its dependencies d of sweep(d) + (d after i ? 1 : 0))
 * (unit delays: sweep 0), found in topological order (Kahn), and the blocks go out by sweep,
 * then load order. pos: scratch of m->ncomps entries. */
static hl_status sort_s(compile_ctx *cc, const deps *d, hl_sys *s, size_t *pos)
{
    size_t n = s->ns;
    if (n == 0)
        return HL_OK;
    hl_comp **in = s->s;
    hl_comp **out = hl_calloc(n, sizeof *out);
    size_t *sweep = hl_calloc(n, sizeof *sweep);   /* then: the number placed in each sweep */
    size_t *left = hl_calloc(n, sizeof *left);     /* dependencies not yet placed */
    size_t *queue = hl_calloc(n, sizeof *queue);   /* blocks ready, in no particular order */
    size_t *ufirst = hl_calloc(n + 1, sizeof *ufirst); /* users: who depends on block i */
    size_t nuse = 0;
    for (size_t i = 0; i < n; i++)
        nuse += d->first[in[i]->priv->index + 1] - d->first[in[i]->priv->index];
    size_t *user = hl_calloc(nuse ? nuse : 1, sizeof *user);
    hl_status st = HL_OK;
    if (!out || !sweep || !left || !queue || !ufirst || !user)
        st = HL_ERR_NOMEM;
    if (st == HL_OK) {
        for (size_t i = 0; i < n; i++) {
            pos[in[i]->priv->index] = i;
            in[i]->priv->sort_mark = 0;
        }
        /* users of each block, from the dependencies of the others (unit delays are placed
         * first whatever they read: their dependencies do not count) */
        for (size_t i = 0; i < n; i++) {
            size_t ci = in[i]->priv->index;
            if (all_inputs_no_feedthrough(in[i]))
                continue;
            left[i] = d->first[ci + 1] - d->first[ci];
            for (size_t k = d->first[ci]; k < d->first[ci + 1]; k++)
                ufirst[pos[d->dep[k]->priv->index] + 1]++;
        }
        for (size_t i = 0; i < n; i++)
            ufirst[i + 1] += ufirst[i];
        size_t *fill = queue; /* the next free place of each block's users, for now */
        for (size_t i = 0; i < n; i++)
            fill[i] = ufirst[i];
        for (size_t i = 0; i < n; i++) {
            size_t ci = in[i]->priv->index;
            if (all_inputs_no_feedthrough(in[i]))
                continue;
            for (size_t k = d->first[ci]; k < d->first[ci + 1]; k++)
                user[fill[pos[d->dep[k]->priv->index]]++] = i;
        }
        size_t nq = 0;
        for (size_t i = 0; i < n; i++)
            if (left[i] == 0) {
                queue[nq++] = i;
                sweep[i] = all_inputs_no_feedthrough(in[i]) ? 0 : 1;
            }
        size_t maxsweep = 0;
        for (size_t h = 0; h < nq; h++) {
            size_t i = queue[h];
            in[i]->priv->sort_mark = 1;
            maxsweep = sweep[i] > maxsweep ? sweep[i] : maxsweep;
            for (size_t k = ufirst[i]; k < ufirst[i + 1]; k++) {
                size_t u = user[k];
                size_t su = sweep[i] + (i > u);
                if (su > sweep[u])
                    sweep[u] = su;
                if (--left[u] == 0) {
                    if (sweep[u] < 1)
                        sweep[u] = 1;
                    queue[nq++] = u;
                }
            }
        }
        /* out: by sweep, then load order (a counting sort over the placed blocks), then the
         * blocks of the loop */
        size_t *at = hl_calloc(maxsweep + 2, sizeof *at);
        if (!at) {
            st = HL_ERR_NOMEM;
        } else {
            for (size_t i = 0; i < n; i++)
                if (in[i]->priv->sort_mark)
                    at[sweep[i] + 1]++;
            for (size_t k = 0; k <= maxsweep; k++)
                at[k + 1] += at[k];
            size_t placed = at[maxsweep + 1];
            for (size_t i = 0; i < n; i++)
                if (in[i]->priv->sort_mark)
                    out[at[sweep[i]]++] = in[i];
            free(at);
            if (placed < n) {
                st = report_loop(cc, d, s);
                for (size_t i = 0; i < n; i++)
                    if (!in[i]->priv->sort_mark)
                        out[placed++] = in[i];
            }
            memcpy(s->s, out, n * sizeof *out);
        }
    }
    free(out);
    free(sweep);
    free(left);
    free(queue);
    free(ufirst);
    free(user);
    return st;
}

/* Whether the signal input el reads through a latch: a signal written by a C (Q) item and
 * read by another C (Q) item of the same system is read through a copy made before the
 * group runs, i.e. one step old, which keeps results independent of order and thread
 * count. 1 and the system (the lowest holding both) and group when it does. */
static int latched(const conn_ctx *x, const size_t *writer_el, const element *el,
                   hl_sys **sys, hl_kind *group)
{
    if (el->kind != EL_COMP || port_domain(el->comp, el->port) != HL_DOMAIN_SIGNAL ||
        port_dir(el->comp, el->port) != HL_DIR_IN)
        return 0;
    size_t w = writer_el[el->node];
    if (w == SIZE_MAX)
        return 0;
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
        return 0;
    *sys = s;
    *group = ri->priv->group;
    return 1;
}

/* The latch arrays of every system, for the nlatch_c, nlatch_q counted; the counts go back
 * to 0 for filling. */
static hl_status latch_arrays(hl_model *m)
{
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        if (s->nlatch_c) {
            s->latch_src_c = hl_calloc(s->nlatch_c, sizeof *s->latch_src_c);
            s->latch_dst_c = hl_calloc(s->nlatch_c, sizeof *s->latch_dst_c);
        }
        if (s->nlatch_q) {
            s->latch_src_q = hl_calloc(s->nlatch_q, sizeof *s->latch_src_q);
            s->latch_dst_q = hl_calloc(s->nlatch_q, sizeof *s->latch_dst_q);
        }
        if ((s->nlatch_c && (!s->latch_src_c || !s->latch_dst_c)) ||
            (s->nlatch_q && (!s->latch_src_q || !s->latch_dst_q)))
            return HL_ERR_NOMEM;
        s->nlatch_c = s->nlatch_q = 0;
    }
    return HL_OK;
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
    /* per node offset: the element of its signal writer, or SIZE_MAX */
    size_t *writer_el = hl_malloc((m->nnodevals ? m->nnodevals : 1) * sizeof(size_t));
    size_t *pos = hl_malloc((m->ncomps ? m->ncomps : 1) * sizeof *pos);
    deps d = {NULL, NULL};
    if (!writer_el || !pos) {
        free(writer_el);
        free(pos);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < m->nnodevals; i++)
        writer_el[i] = SIZE_MAX;
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind == EL_COMP && port_domain(el->comp, el->port) == HL_DOMAIN_SIGNAL &&
            port_dir(el->comp, el->port) == HL_DIR_OUT)
            writer_el[el->node] = e;
    }
    hl_status st = find_deps(m, x, writer_el, &d);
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
        if (sort_s(cc, &d, s, pos) == HL_ERR_NOMEM)
            st = HL_ERR_NOMEM;
        /* Stepping order within the C and within the Q group: by type name, then load
         * order. The order within a group changes no result (the latches below make every
         * same-group signal one step old), and components of one type in a row step
         * faster, the same code with the same call target (the Load Sensing System: 2 %).
         * The arena (layout.c) follows this order; init keeps load order (hl_sys_init). */
        qsort(s->c, s->nc, sizeof *s->c, by_type);
        qsort(s->q, s->nq, sizeof *s->q, by_type);
    }
    /* latches: counted, then made (one allocation per system and group) */
    for (int pass = 0; pass < 2 && st == HL_OK; pass++) {
        if (pass == 1)
            st = latch_arrays(m);
        for (size_t e = 0; e < x->n && st == HL_OK; e++) {
            hl_sys *s;
            hl_kind g;
            if (!latched(x, writer_el, &x->el[e], &s, &g))
                continue;
            size_t *nl = g == HL_KIND_C ? &s->nlatch_c : &s->nlatch_q;
            if (pass == 0) {
                (*nl)++;
                continue;
            }
            element *el = &x->el[e];
            double *cell = hl_calloc(1, sizeof *cell);
            if (!cell) {
                st = HL_ERR_NOMEM;
                break;
            }
            double *src = &m->nodes[el->node];
            *cell = *src;
            el->comp->node[el->comp->port_first[el->port]] = cell;
            (g == HL_KIND_C ? s->latch_src_c : s->latch_src_q)[*nl] = src;
            (g == HL_KIND_C ? s->latch_dst_c : s->latch_dst_q)[*nl] = cell;
            (*nl)++;
        }
    }
    deps_free(&d);
    free(writer_el);
    free(pos);
    return st;
}
