/* hoplite — the connection and node stages of the build (nodes.h). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "def.h"
#include "layout.h"
#include "memory.h"
#include "nodes.h"
#include "params.h"
#include "registry.h"

static size_t new_element(conn_ctx *x)
{
    if (!hl_grow(&x->el, &x->cap, x->n, sizeof *x->el))
        return SIZE_MAX;
    if (x->capta < x->cap) {
        /* only when el grew: a reallocation to the same size each time copies the whole
         * array with allocators that always move (AddressSanitizer's) */
        tally *nt = hl_realloc(x->ta, x->cap * sizeof *nt);
        if (!nt)
            return SIZE_MAX;
        x->ta = nt;
        x->capta = x->cap;
    }
    size_t i = x->n++;
    memset(&x->el[i], 0, sizeof x->el[i]);
    x->el[i].parent = i;
    x->el[i].next = SIZE_MAX;
    x->ta[i].domain = -1;
    x->ta[i].nc = x->ta[i].nq = x->ta[i].nout = 0;
    x->ta[i].c_el = x->ta[i].q_el = x->ta[i].out_el = SIZE_MAX;
    return i;
}

/* Set the tally of a fresh component element. */
static void tally_comp(conn_ctx *x, size_t i)
{
    element *e = &x->el[i];
    tally *t = &x->ta[i];
    t->domain = port_domain(e->comp, e->port);
    if (t->domain == HL_DOMAIN_SIGNAL) {
        if (port_dir(e->comp, e->port) == HL_DIR_OUT) {
            t->nout = 1;
            t->out_el = i;
        }
    } else if (!(port_flags(e->comp, e->port) & HL_PORT_READ)) {
        if (e->comp->type->kind == HL_KIND_C) {
            t->nc = 1;
            t->c_el = i;
        } else if (e->comp->type->kind == HL_KIND_Q) {
            t->nq = 1;
            t->q_el = i;
        }
    }
}

size_t hl_el_name(const element *e, char *buf, size_t n)
{
    if (e->kind != EL_COMP)
        return hl_concat3(buf, n, e->sys->path, e->sys->def->ports[e->bport].name, "");
    unsigned f = port_flags(e->comp, e->port);
    if (!(f & HL_PORT_MULTI) || ((f & HL_PORT_PLAIN_ONE) && e->comp->port_count[e->port] <= 1))
        return hl_concat3(buf, n, e->comp->name, ".", port_name(e->comp, e->port));
    int k = snprintf(buf, n, "%s.%s[%d]", e->comp->name, port_name(e->comp, e->port), e->k + 1);
    return k > 0 ? (size_t)k : 0;
}

static const char *kind_letter(const hl_comp *c)
{
    return c->type->kind == HL_KIND_C ? "C" : c->type->kind == HL_KIND_Q ? "Q" : "S";
}

/* prefix followed by name[0 .. n-1] in x->key; NULL when out of memory. */
static const char *make_key(conn_ctx *x, const char *prefix, const char *name, size_t n)
{
    size_t lp = strlen(prefix);
    if (lp + n + 1 > x->keycap) {
        size_t cap = 2 * (lp + n + 1);
        char *k = hl_realloc(x->key, cap);
        if (!k)
            return NULL;
        x->key = k;
        x->keycap = cap;
    }
    memcpy(x->key, prefix, lp);
    memcpy(x->key + lp, name, n);
    x->key[lp + n] = '\0';
    return x->key;
}

/* The element of boundary port `name` of system s, or SIZE_MAX (*nomem set when the lookup
 * could not be made). */
static size_t boundary_port(conn_ctx *x, const hl_sys *s, const char *name, int *nomem)
{
    const char *key = make_key(x, s->path, name, strlen(name));
    size_t p;
    if (!key) {
        *nomem = 1;
        return SIZE_MAX;
    }
    return hl_map_get(&x->bports, key, &p) ? x->boundary_el[s->index][p] : SIZE_MAX;
}

/* Resolve an endpoint string within system sys: one lookup of the component (or subsystem
 * item) by its full name and, for a subsystem, of its boundary port. Multi-ports get a new
 * element. */
static hl_status resolve_endpoint(compile_ctx *cc, conn_ctx *x, hl_sys *sys, const char *text,
                                  const hl_def_connect *dc, size_t *out)
{
    hl_model *m = cc->m;
    hl_where w = hl_loc_where(&dc->loc);
    int nomem = 0;
    const char *dot = strchr(text, '.');
    if (!dot) {
        *out = boundary_port(x, sys, text, &nomem);
        if (*out != SIZE_MAX)
            return HL_OK;
        if (nomem)
            return cc_note(cc, HL_ERR_NOMEM);
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "'%s' is not of the form component.port%s", text,
                                      sys->self ? ", nor a port of this subsystem" : ""));
    }
    size_t n = (size_t)(dot - text);
    const char *pname = dot + 1;
    const char *key = make_key(x, sys->path, text, n);
    if (!key)
        return cc_note(cc, HL_ERR_NOMEM);
    size_t ci;
    hl_comp *c = hl_map_get(&x->items, key, &ci) ? m->comps[ci] : NULL;
    if (!c) {
        const char *names[512];
        size_t nn = sys->nitems < 512 ? sys->nitems : 512;
        for (size_t i = 0; i < nn; i++)
            names[i] = sys->items[i]->priv->def->name;
        char *cname = hl_strndup(text, n);
        const char *sug = cname ? hl_suggest_among(cname, names, nn) : NULL;
        free(cname);
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "connection to '%s': no component '%.*s'%s%s%s", text,
                                      (int)(n < INT_MAX ? n : INT_MAX), text,
                                      sug ? " (did you mean '" : "", sug ? sug : "",
                                      sug ? "'?)" : ""));
    }
    if (c->priv->sub) {
        *out = boundary_port(x, c->priv->sub, pname, &nomem);
        if (*out != SIZE_MAX)
            return HL_OK;
        if (nomem)
            return cc_note(cc, HL_ERR_NOMEM);
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "subsystem '%s' has no port '%s'", c->name, pname));
    }
    int pi = -1;
    for (int i = 0; i < c->priv->nports_all; i++)
        if (strcmp(port_name(c, i), pname) == 0)
            pi = i;
    if (pi < 0) {
        /* the ports, then apart the parameters that are also signal inputs */
        char list[512] = "", inputs[512] = "";
        size_t k = 0, ki = 0;
        for (int i = 0; i < c->type->nports && k < sizeof list; i++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", i ? ", " : "",
                                  port_name(c, i));
        for (int i = c->type->nports; i < c->priv->nports_all && ki < sizeof inputs; i++)
            ki += (size_t)snprintf(inputs + ki, sizeof inputs - ki, "%s%s",
                                   i > c->type->nports ? ", " : "", port_name(c, i));
        const char *sug = NULL;
        {
            const char *cand[256];
            size_t nc = 0;
            for (int i = 0; i < c->priv->nports_all && nc < 256; i++)
                cand[nc++] = port_name(c, i);
            sug = hl_suggest_among(pname, cand, nc);
        }
        w.component = c->name;
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "%s has no port '%s'%s%s%s; its ports are: %s%s%s",
                                      c->type->name, pname, sug ? " (did you mean '" : "",
                                      sug ? sug : "", sug ? "'?)" : "", list,
                                      ki ? "; its parameters that take a signal input: " : "",
                                      inputs));
    }
    if ((port_flags(c, pi) & HL_PORT_MULTI) && !(port_flags(c, pi) & HL_PORT_PLAIN_ONE)) {
        size_t e = new_element(x);
        if (e == SIZE_MAX)
            return cc_note(cc, HL_ERR_NOMEM);
        x->el[e].kind = EL_COMP;
        x->el[e].comp = c;
        x->el[e].port = pi;
        x->el[e].k = ((int *)c->port_count)[pi]++;
        tally_comp(x, e);
        *out = e;
        return HL_OK;
    }
    /* a single port, or the first node of a HL_PORT_PLAIN_ONE port (join() gives it more) */
    if (port_flags(c, pi) & HL_PORT_PLAIN_ONE && c->port_count[pi] == 0)
        ((int *)c->port_count)[pi] = 1;
    *out = x->port_el[c->priv->index][pi];
    return HL_OK;
}

/* Two Q ports meeting at the node of a C port (cel): name that node, both Q ports and where
 * the first was connected, and the fix that fits the C component: a tank's or source's port
 * takes any number of connections directly (join() gives each its node, but not one made
 * through another component's port), else a volume between. */
static hl_status qq_at_c(hl_model *m, conn_ctx *x, size_t cel, size_t q1, size_t q2, hl_where w)
{
    char cn[300], n1[300], n2[300], first[400] = "";
    if (!x->el[q1].loc) { /* name the port connected earlier first */
        size_t t = q1;
        q1 = q2;
        q2 = t;
    }
    hl_el_name(&x->el[cel], cn, sizeof cn);
    hl_el_name(&x->el[q1], n1, sizeof n1);
    hl_el_name(&x->el[q2], n2, sizeof n2);
    if (x->el[q1].loc && x->el[q1].loc->file)
        snprintf(first, sizeof first, " (connected at %s:%d)", x->el[q1].loc->file,
                 x->el[q1].loc->line);
    const hl_comp *c = x->el[cel].kind == EL_COMP ? x->el[cel].comp : NULL;
    const char *type = c ? c->type->name : "";
    if (c && (port_flags(c, x->el[cel].port) & HL_PORT_MULTI))
        return hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                             "%s would join two Q (resistive) ports, %s%s and %s: a %s's "
                             "port takes any number of connections, one node each; connect "
                             "%s to %s.%s itself",
                             cn, n1, first, n2, type, n2, c->name, port_name(c, x->el[cel].port));
    return hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                         "%s would join two Q (resistive) ports, %s%s and %s: a node joins one C "
                         "and one Q port (connect them through a C component such as "
                         "hydraulic.volume_multiport)",
                         cn, n1, first, n2);
}

/* Whether element e is a connection of a HL_PORT_PLAIN_ONE port. */
static int plain_one(const conn_ctx *x, size_t e)
{
    const element *el = &x->el[e];
    return el->kind == EL_COMP && (port_flags(el->comp, el->port) & HL_PORT_PLAIN_ONE);
}

static hl_status join(compile_ctx *cc, conn_ctx *x, size_t a, size_t b, const hl_def_connect *dc)
{
    hl_model *m = cc->m;
    size_t ra = uf_find(x->el, a), rb = uf_find(x->el, b);
    hl_where w = hl_loc_where(&dc->loc);
    tally *ta = &x->ta[ra], *tb = &x->ta[rb];
    int joined = ra == rb;
    if (joined || (ta->domain >= 0 && tb->domain >= 0 && ta->domain != tb->domain)) {
        char na[300], nb[300];
        hl_el_name(&x->el[a], na, sizeof na);
        hl_el_name(&x->el[b], nb, sizeof nb);
        if (joined) {
            hl_diag_add(m->diag, HL_ERR_CONNECT, HL_LEVEL_WARNING, w,
                        "%s and %s are already connected", na, nb);
            return HL_OK;
        }
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                                      "cannot connect %s (%s) to %s (%s)", na,
                                      hl_domain_get((hl_domain)ta->domain)->name, nb,
                                      hl_domain_get((hl_domain)tb->domain)->name));
    }
    /* A tank's or source's port (HL_PORT_PLAIN_ONE) whose node has its Q port already: the
     * connection gets a node of its own, the port's next connection (as at a multi-port).
     * Read-only ports (sensors) join the port's first node. */
    if (ta->nq + tb->nq > 1 && ta->nc + tb->nc <= 1) {
        size_t e = plain_one(x, a) ? a : plain_one(x, b) ? b : SIZE_MAX;
        if (e != SIZE_MAX) {
            size_t n = new_element(x);
            if (n == SIZE_MAX)
                return cc_note(cc, HL_ERR_NOMEM);
            hl_comp *c = x->el[e].comp;
            x->el[n].kind = EL_COMP;
            x->el[n].comp = c;
            x->el[n].port = x->el[e].port;
            x->el[n].k = ((int *)c->port_count)[x->el[e].port]++;
            tally_comp(x, n);
            return join(cc, x, n, e == a ? b : a, dc);
        }
    }
    /* at most one C port, one Q port and one signal writer per node */
    static const char *const clash[3] = {
        "C-C connection: %s and %s are both C (capacitive) ports; a node joins one C and one "
        "Q port (put a Q component such as an orifice between them)",
        "Q-Q connection: %s and %s are both Q (resistive) ports; a node joins one C and one "
        "Q port (put a C component such as a volume between them)",
        "two signal outputs joined: %s and %s"};
    const size_t ea[3] = {ta->c_el, ta->q_el, ta->out_el}, eb[3] = {tb->c_el, tb->q_el, tb->out_el};
    const int na_[3] = {ta->nc, ta->nq, ta->nout}, nb_[3] = {tb->nc, tb->nq, tb->nout};
    for (int k = 0; k < 3; k++) {
        if (na_[k] + nb_[k] <= 1)
            continue;
        char c1[300], c2[300];
        hl_el_name(&x->el[ea[k]], c1, sizeof c1);
        hl_el_name(&x->el[eb[k]], c2, sizeof c2);
        size_t cel = ta->c_el != SIZE_MAX ? ta->c_el : tb->c_el;
        if (k == 1 && cel != SIZE_MAX)
            return cc_note(cc, qq_at_c(m, x, cel, ea[k], eb[k], w));
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w, clash[k], c1, c2));
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    }
    /* merge b into a */
    x->el[rb].parent = ra;
    if (ta->domain < 0)
        ta->domain = tb->domain;
    ta->nc += tb->nc;
    ta->nq += tb->nq;
    ta->nout += tb->nout;
    if (ta->c_el == SIZE_MAX)
        ta->c_el = tb->c_el;
    if (ta->q_el == SIZE_MAX)
        ta->q_el = tb->q_el;
    if (ta->out_el == SIZE_MAX)
        ta->out_el = tb->out_el;
    if (!x->el[a].loc)
        x->el[a].loc = &dc->loc;
    if (!x->el[b].loc)
        x->el[b].loc = &dc->loc;
    return HL_OK;
}

/* Whether component c runs inside system s (directly or in a nested subsystem). */
static int inside(const hl_comp *c, const hl_sys *s)
{
    for (const hl_sys *p = c->priv->sys; p; p = p->parent)
        if (p == s)
            return 1;
    return 0;
}

hl_status hl_stage_connect(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    /* elements of every single (non-multi) port, and of the first connection of a
     * HL_PORT_PLAIN_ONE multi-port (so that with one connection it is where a single port
     * would be: same variable names, same order) */
    x->port_el = hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *x->port_el);
    x->boundary_el = hl_calloc(m->nsystems, sizeof *x->boundary_el);
    if (!x->port_el || !x->boundary_el)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (hl_map_put(&x->items, c->name, i) < 0)
            return HL_ERR_NOMEM;
        if (c->priv->sub)
            continue;
        int np = c->priv->nports_all;
        x->port_el[i] = hl_calloc((size_t)(np ? np : 1), sizeof(size_t));
        if (!x->port_el[i])
            return HL_ERR_NOMEM;
        for (int p = 0; p < np; p++) {
            unsigned f = port_flags(c, p);
            if ((f & HL_PORT_MULTI) && !(f & HL_PORT_PLAIN_ONE)) {
                x->port_el[i][p] = SIZE_MAX;
                continue;
            }
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            x->el[e].kind = EL_COMP;
            x->el[e].comp = c;
            x->el[e].port = p;
            tally_comp(x, e);
            x->port_el[i][p] = e;
        }
    }
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        size_t np = s->def->nports;
        x->boundary_el[si] = hl_calloc(np ? np : 1, sizeof(size_t));
        if (!x->boundary_el[si])
            return HL_ERR_NOMEM;
        for (size_t p = 0; p < np; p++) {
            const char *key = make_key(x, s->path, s->def->ports[p].name,
                                       strlen(s->def->ports[p].name));
            if (!key || hl_map_put(&x->bports, key, p) < 0)
                return HL_ERR_NOMEM;
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            x->el[e].kind = EL_BOUNDARY;
            x->el[e].sys = s;
            x->el[e].bport = (int)p;
            x->boundary_el[si][p] = e;
        }
    }
    for (size_t si = 0; si < m->nsystems; si++) {
        hl_sys *s = m->systems[si];
        for (size_t k = 0; k < s->def->nconnects; k++) {
            const hl_def_connect *dc = &s->def->connects[k];
            size_t a, b;
            if (resolve_endpoint(cc, x, s, dc->from, dc, &a) != HL_OK)
                continue;
            if (resolve_endpoint(cc, x, s, dc->to, dc, &b) != HL_OK)
                continue;
            if (join(cc, x, a, b, dc) == HL_ERR_NOMEM)
                return HL_ERR_NOMEM;
        }
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ nodes -------------- */

static size_t domain_nvars(int d)
{
    return (size_t)hl_domain_get((hl_domain)(d < 0 ? HL_DOMAIN_SIGNAL : d))->nvars;
}

/* Kinds of subsystems from what their power boundary ports touch inside. Innermost first
 * (systems are created parent before child, so walk backwards). */
static hl_status classify_subsystems(compile_ctx *cc, conn_ctx *x, size_t *head)
{
    hl_model *m = cc->m;
    for (size_t si = m->nsystems; si-- > 1;) {
        hl_sys *s = m->systems[si];
        int kind = -1;
        int mixed = 0;
        char first[300] = "", other[300] = "";
        for (size_t p = 0; p < s->def->nports; p++) {
            size_t e = x->boundary_el[si][p];
            size_t r = uf_find(x->el, e);
            if (x->ta[r].domain < 0 || x->ta[r].domain == HL_DOMAIN_SIGNAL)
                continue;
            /* the C or Q member of the group that lies inside s */
            int k = -1;
            for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next) {
                const element *ej = &x->el[j];
                if (ej->kind != EL_COMP || (port_flags(ej->comp, ej->port) & HL_PORT_READ))
                    continue;
                if (!inside(ej->comp, s))
                    continue;
                k = (int)ej->comp->type->kind;
                break;
            }
            if (k < 0)
                continue;
            if (kind < 0) {
                kind = k;
                snprintf(first, sizeof first, "%s", s->def->ports[p].name);
            } else if (k != kind) {
                mixed = 1;
                snprintf(other, sizeof other, "%s", s->def->ports[p].name);
            }
        }
        if (mixed) {
            hl_where w = hl_loc_where(&s->self->priv->def->loc);
            w.component = s->self->name;
            cc_note(cc, hl_diag_error(m->diag, HL_ERR_CONNECT, w,
                                   "subsystem '%s' has both C and Q ports at its boundary "
                                   "(%s and %s); all its power ports must reach C "
                                   "components inside, or all Q",
                                   s->self->name, first, other));
        }
        s->self->priv->group = kind < 0 ? HL_KIND_S : (hl_kind)kind;
    }
    return HL_OK;
}

hl_status hl_stage_nodes(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    size_t n = x->n;
    /* group members: head[root] -> next chain */
    size_t *head = hl_malloc((n ? n : 1) * sizeof *head);
    size_t *node_of_root = hl_malloc((n ? n : 1) * sizeof *node_of_root);
    if (!head || !node_of_root) {
        free(head);
        free(node_of_root);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        head[i] = SIZE_MAX;
        node_of_root[i] = SIZE_MAX;
    }
    for (size_t i = n; i-- > 0;) {
        size_t r = uf_find(x->el, i);
        x->el[i].next = head[r];
        head[r] = i;
    }
    classify_subsystems(cc, x, head);

    /* checks per group, and node offsets */
    size_t off = 0;
    for (size_t r = 0; r < n; r++) {
        if (head[r] == SIZE_MAX)
            continue;
        tally *t = &x->ta[r];
        int ncomp = 0;
        size_t any_comp = SIZE_MAX;
        for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next)
            if (x->el[j].kind == EL_COMP) {
                ncomp++;
                if (any_comp == SIZE_MAX)
                    any_comp = j;
            }
        if (t->domain >= 0 && t->domain != HL_DOMAIN_SIGNAL && (t->nc != 1 || t->nq != 1)) {
            /* a power node without its C or Q side */
            for (size_t j = head[r]; j != SIZE_MAX; j = x->el[j].next) {
                const element *e = &x->el[j];
                if (e->kind != EL_COMP)
                    continue;
                unsigned fl = port_flags(e->comp, e->port);
                int alone = ncomp == 1 && !e->loc;
                if (alone && (fl & HL_PORT_OPTIONAL))
                    break;
                char nm[300];
                hl_el_name(e, nm, sizeof nm);
                hl_where w = e->loc ? hl_loc_where(e->loc) : hl_loc_where(&e->comp->priv->def->loc);
                w.component = e->comp->name;
                w.variable = port_name(e->comp, e->port);
                if (alone) {
                    cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNCONNECTED, w,
                                           "required port %s (%s) is not connected", nm,
                                           hl_domain_get((hl_domain)t->domain)->name));
                } else if (fl & HL_PORT_READ) {
                    continue;
                } else {
                    cc_note(cc, hl_diag_error(
                                 m->diag, HL_ERR_UNCONNECTED, w,
                                 "port %s (%s component) joins no %s port: every %s node "
                                 "needs one C and one Q component",
                                 nm, kind_letter(e->comp), t->nc ? "Q" : "C",
                                 hl_domain_get((hl_domain)t->domain)->name));
                }
                break;
            }
        }
        if (t->domain == HL_DOMAIN_SIGNAL && t->nout == 0 && ncomp > 1) {
            /* inputs joined with no writer: allowed only through boundary ports left open */
            const element *e = &x->el[any_comp];
            hl_where w = e->loc ? hl_loc_where(e->loc) : hl_where_none();
            char nm[300];
            hl_el_name(e, nm, sizeof nm);
            hl_diag_add(m->diag, HL_ERR_UNCONNECTED, HL_LEVEL_WARNING, w,
                        "signal inputs joined at %s have no output writing them; they read "
                        "their start values",
                        nm);
        }
        node_of_root[r] = off;
        off += domain_nvars(t->domain);
    }
    m->nodes = hl_calloc(off ? off : 1, sizeof *m->nodes);
    m->nnodevals = off;
    if (!m->nodes) {
        free(head);
        free(node_of_root);
        return HL_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++)
        x->el[i].node = node_of_root[uf_find(x->el, i)];

    free(head);
    free(node_of_root);
    return HL_OK;
}

/* Per-component slot layout: port_first/port_count, node pointers. */
hl_status hl_stage_slots(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    /* count multi-port connections already in port_count; slots = max(count, 1) */
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        int np = c->priv->nports_all;
        int *first = (int *)c->port_first;
        int *count = (int *)c->port_count;
        int nslots = 0;
        for (int p = 0; p < np; p++) {
            first[p] = nslots;
            if (port_flags(c, p) & HL_PORT_MULTI) {
                nslots += count[p] > 0 ? count[p] : 1;
            } else {
                nslots += 1;
            }
        }
        c->priv->nslots = nslots;
        c->node = hl_calloc((size_t)(nslots ? nslots : 1), sizeof *c->node);
        c->priv->start = hl_calloc((size_t)(nslots ? nslots : 1) * HL_MAX_VARS, sizeof(double));
        if (!c->node || !c->priv->start)
            return HL_ERR_NOMEM;
    }
    /* multi-ports with no connection: count 0 (an optional one gets a private node) */
    for (size_t e = 0; e < x->n; e++) {
        element *el = &x->el[e];
        if (el->kind != EL_COMP)
            continue;
        hl_comp *c = el->comp;
        int slot = c->port_first[el->port] + el->k;
        c->node[slot] = &m->nodes[el->node];
        if (!(port_flags(c, el->port) & HL_PORT_MULTI)) {
            /* a port is connected when a connect statement joined it; a signal input only
             * when its node has a writer (else it reads its start value or parameter) */
            int connected = el->loc != NULL;
            if (port_domain(c, el->port) == HL_DOMAIN_SIGNAL &&
                port_dir(c, el->port) == HL_DIR_IN)
                connected = x->ta[uf_find(x->el, e)].nout > 0;
            ((int *)c->port_count)[el->port] = connected ? 1 : 0;
        }
    }
    /* a multi-port without connections */
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        for (int p = 0; p < c->priv->nports_all; p++) {
            if (!(port_flags(c, p) & HL_PORT_MULTI) || c->port_count[p] > 0)
                continue;
            const hl_def_comp *dc = c->priv->def;
            hl_where w = hl_loc_where(&dc->loc);
            w.component = c->name;
            w.variable = port_name(c, p);
            if (!(port_flags(c, p) & HL_PORT_OPTIONAL)) {
                cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNCONNECTED, w,
                                       "required port %s.%s is not connected", c->name,
                                       port_name(c, p)));
                continue;
            }
            /* private node for an optional multi-port with no connection */
            size_t e = new_element(x);
            if (e == SIZE_MAX)
                return HL_ERR_NOMEM;
            double *priv = hl_calloc(HL_MAX_VARS, sizeof *priv);
            if (!priv)
                return HL_ERR_NOMEM;
            x->el[e].kind = -1; /* not a node of the model */
            c->node[c->port_first[p]] = priv;
        }
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ start values ------- */

/* Start values per slot: domain default, then the type's hl_start_def, then the netlist's
 * <start>. The mask records which were set explicitly in the netlist. */
static hl_status slot_starts(compile_ctx *cc, hl_comp *c, unsigned char *explicit_mask)
{
    const hl_type *t = c->type;
    const hl_def_comp *dc = c->priv->def;
    for (int p = 0; p < c->priv->nports_all; p++) {
        int dom = port_domain(c, p);
        const hl_domain_info *di = hl_domain_get((hl_domain)dom);
        int nk = (port_flags(c, p) & HL_PORT_MULTI) && c->port_count[p] > 0 ? c->port_count[p] : 1;
        for (int k = 0; k < nk; k++) {
            double *st = &c->priv->start[(size_t)(c->port_first[p] + k) * HL_MAX_VARS];
            for (int v = 0; v < di->nvars; v++)
                st[v] = di->vars[v].start;
            if (p >= t->nports) /* virtual input of an input parameter: the parameter */
                st[0] = c->par[c->priv->input_param[p]];
            for (int s = 0; s < t->nstarts; s++)
                if (p < t->nports && strcmp(t->starts[s].port, t->ports[p].name) == 0)
                    st[hl_domain_var_index((hl_domain)dom, t->starts[s].var)] = t->starts[s].value;
        }
    }
    for (size_t s = 0; s < dc->nstarts; s++) {
        const hl_def_start *ds = &dc->starts[s];
        int p = hl_type_port_index(t, ds->port);
        if (p < 0)
            continue; /* checked when the definition was built */
        int dom = port_domain(c, p);
        int v = hl_domain_var_index((hl_domain)dom, ds->var);
        const char *unit = dom == HL_DOMAIN_SIGNAL ? (t->ports[p].unit ? t->ports[p].unit : "")
                                                   : hl_domain_get((hl_domain)dom)->vars[v].unit;
        hl_where w = hl_loc_where(&ds->loc);
        w.component = c->name;
        char vn[200];
        snprintf(vn, sizeof vn, "%s.%s", ds->port, ds->var);
        w.variable = vn;
        double val;
        if (hl_params_eval(cc, c->priv->sys->scope, ds->value, unit, w, &val) != HL_OK)
            continue;
        int nk = (port_flags(c, p) & HL_PORT_MULTI) && c->port_count[p] > 0 ? c->port_count[p] : 1;
        for (int k = 0; k < nk; k++) {
            size_t slot = (size_t)(c->port_first[p] + k);
            c->priv->start[slot * HL_MAX_VARS + (size_t)v] = val;
            explicit_mask[slot] |= (unsigned char)(1u << v);
        }
    }
    return HL_OK;
}

/* Write start values into nodes: for each variable, an explicit <start> on any port of the
 * node wins (the C port's first), else the defaults of the C port, else the Q port, else the
 * signal writer, else any port. Then c = intensity and Zc = 0 (TLM_NOTES, Initialise). */
hl_status hl_stage_starts(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    unsigned char **mask = hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *mask);
    if (!mask)
        return HL_ERR_NOMEM;
    hl_status st = HL_OK;
    for (size_t i = 0; i < m->ncomps && st == HL_OK; i++) {
        hl_comp *c = m->comps[i];
        if (c->priv->sub)
            continue;
        mask[i] = hl_calloc((size_t)(c->priv->nslots ? c->priv->nslots : 1), 1);
        if (!mask[i]) {
            st = HL_ERR_NOMEM;
            break;
        }
        slot_starts(cc, c, mask[i]);
    }
    if (st == HL_OK) {
        /* rank: 0 explicit-C, 1 explicit-Q, 2 explicit-other, 3 default-C, 4 default-Q,
         * 5 default-writer, 6 any. For each node and variable keep the best rank seen. */
        unsigned char *rank = hl_malloc(m->nnodevals ? m->nnodevals : 1);
        if (!rank)
            st = HL_ERR_NOMEM;
        else {
            memset(rank, 255, m->nnodevals);
            for (size_t e = 0; e < x->n; e++) {
                element *el = &x->el[e];
                if (el->kind != EL_COMP)
                    continue;
                hl_comp *c = el->comp;
                size_t slot = (size_t)(c->port_first[el->port] + el->k);
                int dom = port_domain(c, el->port);
                size_t nv = domain_nvars(dom);
                int is_c = dom != HL_DOMAIN_SIGNAL && c->type->kind == HL_KIND_C &&
                           !(port_flags(c, el->port) & HL_PORT_READ);
                int is_q = dom != HL_DOMAIN_SIGNAL && c->type->kind == HL_KIND_Q;
                int is_w = dom == HL_DOMAIN_SIGNAL && port_dir(c, el->port) == HL_DIR_OUT;
                for (size_t v = 0; v < nv; v++) {
                    int expl = (mask[c->priv->index][slot] >> v) & 1;
                    int r = expl ? (is_c ? 0 : is_q ? 1 : 2) : (is_c ? 3 : is_q ? 4 : is_w ? 5 : 6);
                    if (r < rank[el->node + v]) {
                        rank[el->node + v] = (unsigned char)r;
                        m->nodes[el->node + v] = c->priv->start[slot * HL_MAX_VARS + v];
                    }
                }
            }
            /* c = intensity, Zc = 0, unless given explicitly (idempotent per node) */
            for (size_t e = 0; e < x->n; e++) {
                element *el = &x->el[e];
                if (el->kind != EL_COMP)
                    continue;
                int dom = port_domain(el->comp, el->port);
                if (dom == HL_DOMAIN_SIGNAL)
                    continue;
                size_t ci = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_C : HL_MEC_C;
                size_t ii = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_P : HL_MEC_F;
                size_t zi = dom == HL_DOMAIN_HYDRAULIC ? HL_HYD_ZC : HL_MEC_ZC;
                if (rank[el->node + ci] > 2)
                    m->nodes[el->node + ci] = m->nodes[el->node + ii];
                if (rank[el->node + zi] > 2)
                    m->nodes[el->node + zi] = 0.0;
            }
            free(rank);
        }
    }
    for (size_t i = 0; i < m->ncomps; i++)
        free(mask[i]);
    free(mask);
    return st;
}

void hl_conn_free(compile_ctx *cc)
{
    conn_ctx *x = cc->x;
    hl_model *m = cc->m;
    if (!x)
        return;
    if (x->port_el)
        for (size_t i = 0; i < m->ncomps; i++)
            free(x->port_el[i]);
    free(x->port_el);
    if (x->boundary_el)
        for (size_t i = 0; i < m->nsystems; i++)
            free(x->boundary_el[i]);
    free(x->boundary_el);
    free(x->el);
    free(x->ta);
    hl_map_free(&x->items);
    hl_map_free(&x->bports);
    free(x->key);
}
