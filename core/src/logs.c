/* hoplite — the variables and logs stages of the build (logs.h). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "def.h"
#include "layout.h"
#include "logs.h"
#include "memory.h"
#include "nodes.h"
#include "registry.h"

/* name: in m->names (NULL: it could not be made). */
static hl_status add_var(hl_model *m, char *name, const char *unit, double *ptr, int deflog,
                         size_t writer)
{
    if (!name || !hl_grow(&m->vars, &m->capvars, m->nvars, sizeof *m->vars))
        return HL_ERR_NOMEM;
    hl_var_entry *v = &m->vars[m->nvars++];
    v->name = name;
    v->unit = unit ? unit : "";
    v->ptr = ptr;
    v->default_log = deflog;
    v->writer = writer;
    v->pressure = 0;
    return HL_OK;
}

/* A scratch buffer for endpoint names, as long as the longest name needs. */
typedef struct name_buf {
    char *s;
    size_t cap;
} name_buf;

/* The name of endpoint el (hl_el_name) in b, whatever its length; NULL when out of memory. */
static const char *el_name_in(name_buf *b, const element *el)
{
    size_t n = hl_el_name(el, b->s, b->cap);
    if (n < b->cap)
        return b->s;
    char *s = hl_realloc(b->s, 2 * n + 1);
    if (!s)
        return NULL;
    b->s = s;
    b->cap = 2 * n + 1;
    hl_el_name(el, b->s, b->cap);
    return b->s;
}

/* The variables of one endpoint: a signal's value is named after the endpoint (unit
 * sig_unit), a power port's variables "endpoint.var" (p, q, ... of its domain). deflog:
 * logged when no <log> is given (a power port: its flow, intensity and position). */
static hl_status endpoint_vars(hl_model *m, const element *el, int dom, const char *base,
                               const char *sig_unit, int deflog, size_t writer)
{
    double *node = &m->nodes[el->node];
    if (!base)
        return HL_ERR_NOMEM;
    if (dom == HL_DOMAIN_SIGNAL)
        return add_var(m, hl_strpool_cat3(&m->names, base, "", ""), sig_unit, node, deflog,
                       writer);
    hl_status st = HL_OK;
    const hl_domain_info *di = hl_domain_get((hl_domain)dom);
    for (int v = 0; v < di->nvars && st == HL_OK; v++) {
        hl_var_role r = di->vars[v].role;
        int d = deflog && (r == HL_ROLE_FLOW || r == HL_ROLE_INTENSITY ||
                           r == HL_ROLE_POSITION);
        st = add_var(m, hl_strpool_cat3(&m->names, base, ".", di->vars[v].name),
                     di->vars[v].unit, node + v, d, writer);
        if (st == HL_OK && dom == HL_DOMAIN_HYDRAULIC && r == HL_ROLE_INTENSITY)
            m->vars[m->nvars - 1].pressure = 1;
    }
    return st;
}

/* ------------------------------------------------------------- signal units ---- */
/* A signal port declared HL_UNIT_ANY carries a unit found here (docs/netlist.md, "Signal
 * units"): a source's output (signal.constant, step, sine, ...) the unit its any-dimension
 * parameters were given in ("20 mm": m); a pass-through block's output (signal.gain) the
 * unit of its any-dimension inputs when they agree and its own any-dimension parameters
 * (k) are dimensionless; an input the unit of the output that writes it. Anything else,
 * and a loop of such blocks, is unitless (""). */

/* The declared unit of port p of c (a virtual input: its parameter's). */
static const char *declared_unit(const hl_comp *c, int p)
{
    const char *u = p < c->type->nports ? c->type->ports[p].unit
                                        : c->type->params[c->priv->input_param[p]].unit;
    return u ? u : "";
}

static int carries(const hl_comp *c, int p)
{
    return port_domain(c, p) == HL_DOMAIN_SIGNAL && strcmp(declared_unit(c, p), HL_UNIT_ANY) == 0;
}

typedef struct sig_units {
    const compile_ctx *cc;
    const char **unit;     /* [ncomps] the unit of the component's carrying outputs */
    unsigned char *state;  /* [ncomps] 0 not yet, 1 being resolved, 2 done */
} sig_units;

/* The writer of the signal input element e: its component, and its port's unit when that
 * is declared (not carried); NULL when nothing writes it. */
static hl_comp *writer_of(const conn_ctx *x, size_t e, const char **fixed)
{
    size_t w = x->ta[uf_find(x->el, e)].out_el;
    *fixed = NULL;
    if (w == SIZE_MAX || x->el[w].kind != EL_COMP)
        return NULL;
    if (!carries(x->el[w].comp, x->el[w].port))
        *fixed = declared_unit(x->el[w].comp, x->el[w].port);
    return x->el[w].comp;
}

/* The unit of the carrying outputs of c, with its writers' first (an explicit stack, not
 * recursion: a chain of gains is as long as the model makes it). */
static hl_status resolve_units(sig_units *su, hl_comp *c0, hl_comp ***stack, size_t *cap)
{
    conn_ctx *x = su->cc->x;
    size_t n = 0;
    if (!hl_grow(stack, cap, n, sizeof **stack))
        return HL_ERR_NOMEM;
    (*stack)[n++] = c0;
    while (n) {
        hl_comp *c = (*stack)[n - 1];
        size_t ci = c->priv->index;
        if (su->state[ci] == 2) {
            n--;
            continue;
        }
        if (c->priv->sub) { /* a subsystem item: its ports are boundaries, not signals */
            su->unit[ci] = "";
            su->state[ci] = 2;
            n--;
            continue;
        }
        su->state[ci] = 1;
        /* the units of its carrying inputs: a writer not resolved yet goes first */
        const char *in = NULL;
        int pass = 0, agree = 1, pending = 0, par_dim = c->priv->par_mixed || c->priv->par_unit;
        const char *par = c->priv->par_mixed ? NULL : c->priv->par_unit;
        for (int p = 0; p < c->priv->nports_all && !pending; p++) {
            if (!carries(c, p) || port_dir(c, p) != HL_DIR_IN)
                continue;
            int virt = p >= c->type->nports;
            pass |= !virt;
            size_t e = x->port_el[ci][p];
            if (e == SIZE_MAX || !c->port_count[p])
                continue;
            const char *fixed, *u = "";
            hl_comp *w = writer_of(x, e, &fixed);
            if (fixed) {
                u = fixed;
            } else if (w && su->state[w->priv->index] == 0) {
                if (!hl_grow(stack, cap, n, sizeof **stack))
                    return HL_ERR_NOMEM;
                (*stack)[n++] = w;
                pending = 1;
                continue;
            } else if (w && su->state[w->priv->index] == 2) {
                u = su->unit[w->priv->index];
            } /* else being resolved: a loop, unitless */
            if (virt) {
                /* a connected any-dimension parameter counts as that parameter */
                if (*u && !par_dim)
                    par = u, par_dim = 1;
                else if (*u && (!par || strcmp(par, u) != 0))
                    par = NULL;
            } else if (!in) {
                in = u;
            } else if (strcmp(in, u) != 0) {
                agree = 0;
            }
        }
        if (pending)
            continue;
        const char *out;
        if (pass)
            out = !par_dim && agree && in ? in : "";
        else
            out = par ? par : "";
        su->unit[ci] = out;
        su->state[ci] = 2;
        n--;
    }
    return HL_OK;
}

/* The unit of signal element el of c, a carrying port: its own (output) or its writer's. */
static const char *carried_unit(sig_units *su, const hl_comp *c, size_t e)
{
    const element *el = &su->cc->x->el[e];
    if (port_dir(c, el->port) == HL_DIR_OUT)
        return su->unit[c->priv->index];
    const char *fixed;
    hl_comp *w = writer_of(su->cc->x, e, &fixed);
    return fixed ? fixed : w ? su->unit[w->priv->index] : "";
}

hl_status hl_stage_vars(compile_ctx *cc)
{
    hl_model *m = cc->m;
    conn_ctx *x = cc->x;
    name_buf nb = {NULL, 0};
    sig_units su = {cc, hl_calloc(m->ncomps ? m->ncomps : 1, sizeof *su.unit),
                    hl_calloc(m->ncomps ? m->ncomps : 1, 1)};
    hl_comp **stack = NULL;
    size_t capstack = 0;
    hl_status st = su.unit && su.state ? HL_OK : HL_ERR_NOMEM;
    for (size_t i = 0; i < m->ncomps && st == HL_OK; i++)
        if (!su.state[i])
            st = resolve_units(&su, m->comps[i], &stack, &capstack);
    free(stack);
    for (size_t e = 0; e < x->n && st == HL_OK; e++) {
        element *el = &x->el[e];
        if (el->kind == EL_COMP) {
            hl_comp *c = el->comp;
            int dom = port_domain(c, el->port);
            const char *unit = NULL;
            int deflog;
            if (dom == HL_DOMAIN_SIGNAL) {
                int out = port_dir(c, el->port) == HL_DIR_OUT;
                if (!out && !c->port_count[el->port])
                    continue; /* an unconnected input is not a model variable */
                unit = carries(c, el->port) ? carried_unit(&su, c, e)
                                            : declared_unit(c, el->port);
                deflog = out;
            } else {
                deflog = (port_flags(c, el->port) & HL_PORT_READ) == 0;
            }
            st = endpoint_vars(m, el, dom, el_name_in(&nb, el), unit, deflog, c->priv->index);
        } else if (el->kind == EL_BOUNDARY) {
            int dom = x->ta[uf_find(x->el, e)].domain;
            if (dom < 0)
                continue;
            st = endpoint_vars(m, el, dom, el_name_in(&nb, el), "", 0, SIZE_MAX);
        }
    }
    free(nb.s);
    free(su.unit);
    free(su.state);
    /* the table is in a stable, readable order: components in load order, ports in table
     * order (elements were created that way, multi-port connections last) */
    return st;
}

static long nearest_step(double t, double start, double dt)
{
    return (long)floor((t - start) / dt + 0.5);
}

/* The variables named by <log>, in their order, each once, into idx (*nlog of them); an
 * unknown name is reported with the closest known one. */
static hl_status log_requests(compile_ctx *cc, size_t *idx, size_t *nlog)
{
    hl_model *m = cc->m;
    hl_map byname = {0};
    unsigned char *taken = hl_calloc(m->nvars ? m->nvars : 1, 1);
    const char **names = NULL; /* every variable's name, for suggestions (made when needed) */
    hl_status st = taken ? HL_OK : HL_ERR_NOMEM;
    for (size_t i = 0; i < m->nvars && st == HL_OK; i++)
        if (hl_map_put(&byname, m->vars[i].name, i) < 0)
            st = HL_ERR_NOMEM;
    for (size_t i = 0; i < m->nlogs && st == HL_OK; i++) {
        size_t v;
        if (!hl_map_get(&byname, m->logs[i].var, &v)) {
            hl_where w = hl_loc_where(&m->logs[i].loc);
            w.variable = m->logs[i].var;
            if (!names && (names = hl_calloc(m->nvars ? m->nvars : 1, sizeof *names)))
                for (size_t k = 0; k < m->nvars; k++)
                    names[k] = m->vars[k].name;
            const char *sug = names ? hl_suggest_among(m->logs[i].var, names, m->nvars) : NULL;
            cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                      "cannot log '%s': no such variable%s%s%s (names are "
                                      "component.port.variable or component.output)",
                                      m->logs[i].var, sug ? "; did you mean '" : "",
                                      sug ? sug : "", sug ? "'?" : ""));
            continue;
        }
        if (!taken[v]) {
            taken[v] = 1;
            idx[(*nlog)++] = v;
        }
    }
    free(names);
    free(taken);
    hl_map_free(&byname);
    return st;
}

/* The last dotted part of a variable's name ("cyl.P1.p" -> "p"). */
static const char *last_part(const char *name)
{
    const char *dot = strrchr(name, '.');
    return dot ? dot + 1 : name;
}

/* Whether a value of SI unit `si` can be shown in `unit` (the model's unit system). */
static int shows_in(const hl_units *u, const char *si, const char *unit)
{
    if (strcmp(si, HL_UNIT_ANY) == 0)
        return 1;
    hl_dim *dim = NULL;
    double x;
    int ok = hl_units_parse(u, si, &dim) == HL_OK &&
             hl_units_from_si(u, dim, 1.0, unit, &x) == HL_OK;
    hl_dim_free(dim);
    return ok;
}

/* The <display> rules (docs/netlist.md): each variable takes the last rule for its full
 * name, else the last for its last part (hl_display_key_match). Every rule must name a
 * variable of the model (logged or not: --log may change what is logged) and show it in a
 * unit of its dimension; the display unit of each logged variable into m->log_display.
 * One map look-up per variable and name part: no search over the rules. */
static hl_status display_units(compile_ctx *cc)
{
    hl_model *m = cc->m;
    if (!m->ndisplays)
        return HL_OK;
    hl_map rules = {0};
    size_t *chosen = hl_calloc(m->nvars ? m->nvars : 1, sizeof *chosen);
    unsigned char *hit = hl_calloc(m->ndisplays, 1); /* 1: names a variable, 2: reported */
    const char **checked = hl_calloc(m->ndisplays, sizeof *checked); /* SI unit seen fine */
    m->log_display = hl_calloc(m->nlog ? m->nlog : 1, sizeof *m->log_display);
    hl_status st = chosen && hit && checked && m->log_display ? HL_OK : HL_ERR_NOMEM;
    for (size_t r = 0; r < m->ndisplays && st == HL_OK; r++) {
        const hl_def_display *e = &m->displays[r];
        if (!hl_units_valid(cc->u, e->unit)) {
            hl_where w = hl_loc_where(&e->loc);
            w.variable = e->var;
            cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNIT, w,
                                      "display unit of '%s': '%s' is not a unit", e->var,
                                      e->unit));
        }
        if (hl_map_put(&rules, e->var, r) < 0)
            st = HL_ERR_NOMEM;
    }
    for (size_t v = 0; v < m->nvars && st == HL_OK; v++) {
        size_t rf = SIZE_MAX, rl = SIZE_MAX, r;
        if (hl_map_get(&rules, m->vars[v].name, &r))
            hit[rf = r] |= 1;
        if (hl_map_get(&rules, last_part(m->vars[v].name), &r))
            hit[rl = r] |= 1;
        r = rf != SIZE_MAX ? rf : rl;
        chosen[v] = r;
        if (r == SIZE_MAX || checked[r] == m->vars[v].unit)
            continue;
        const hl_def_display *e = &m->displays[r];
        if ((hit[r] & 2) || !hl_units_valid(cc->u, e->unit)) {
            chosen[v] = SIZE_MAX; /* reported: above, or at its first variable */
            continue;
        }
        if (!shows_in(cc->u, m->vars[v].unit, e->unit)) {
            hl_where w = hl_loc_where(&e->loc);
            w.variable = e->var;
            cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNIT, w,
                                      "display unit '%s' of '%s' cannot show %s, whose unit "
                                      "is %s (another dimension)",
                                      e->unit, e->var, m->vars[v].name,
                                      *m->vars[v].unit ? m->vars[v].unit : "1"));
            chosen[v] = SIZE_MAX;
            hit[r] |= 2; /* once per rule, not once per variable it names */
            continue;
        }
        checked[r] = m->vars[v].unit;
    }
    for (size_t r = 0; r < m->ndisplays && st == HL_OK; r++) {
        size_t k;
        const hl_def_display *e = &m->displays[r];
        if (hl_map_get(&rules, e->var, &k) && hit[k])
            continue;
        hl_where w = hl_loc_where(&e->loc);
        w.variable = e->var;
        cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_NAME, w,
                                  "display unit of '%s': no variable is named '%s' or ends in "
                                  "'.%s'",
                                  e->var, e->var, e->var));
    }
    for (size_t i = 0; i < m->nlog && st == HL_OK; i++) {
        size_t r = chosen[m->log_var[i]];
        m->log_display[i] = r == SIZE_MAX ? NULL : m->displays[r].unit;
    }
    hl_map_free(&rules);
    free(chosen);
    free(hit);
    free(checked);
    return st;
}

hl_status hl_stage_logs(compile_ctx *cc)
{
    hl_model *m = cc->m;
    size_t nlog = 0;
    size_t *idx = hl_calloc((m->nlogs ? m->nlogs : 0) + m->nvars + 1, sizeof *idx);
    if (!idx)
        return HL_ERR_NOMEM;
    if (m->nlogs) {
        hl_status s = log_requests(cc, idx, &nlog);
        if (s != HL_OK) {
            free(idx);
            return s;
        }
    } else {
        for (size_t i = 0; i < m->nvars; i++)
            if (m->vars[i].default_log)
                idx[nlog++] = i;
    }
    /* samples (TLM_NOTES, "Log samples") */
    const hl_sim_settings *st = &m->set;
    double log_start = st->has_log_start ? st->log_start : st->start;
    long log_steps = nearest_step(st->stop, log_start, st->step);
    if (log_steps < 0)
        log_steps = 0;
    long slots = st->samples < log_steps + 1 ? st->samples : log_steps + 1;
    if (slots < 1)
        slots = 1;
    size_t bytes_limit = m->opts.max_log_bytes ? m->opts.max_log_bytes
                                               : hl_limit_get(NULL, HL_LIMIT_MEMORY);
    /* the results: the time and the variable-major values (the ring of sample-major rows
     * before them is HL_LOG_RING rows, not counted); a run streamed to a sink
     * (hl_results_sink) holds the ring only */
    double need = ((double)nlog + 1.0) * (double)slots * sizeof(double);
    const hl_results_sink *sink = m->opts.sink;
    int stream = sink && (!sink->only_if_needed || need > (double)bytes_limit);
    if (stream)
        need = ((double)nlog + 1.0) * HL_LOG_RING * sizeof(double);
    if (need > (double)bytes_limit) {
        free(idx);
        /* the limit as "1 GiB = 1073741824 bytes", or "20199 bytes (19.7 KiB)" */
        char needt[HL_LIMIT_TEXT], limt[HL_LIMIT_TEXT], limb[HL_LIMIT_TEXT] = "";
        hl_limit_format(HL_LIMIT_MEMORY, bytes_limit, limt, sizeof limt);
        if (strstr(limt, "bytes") == NULL)
            snprintf(limb, sizeof limb, " = %zu bytes", bytes_limit);
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_LIMIT, hl_where_file(m->source, 0),
                                      "the results would need %s for %zu variables x %ld "
                                      "samples, more than the results memory limit of %s%s; "
                                      "%s, or log fewer variables (--log) or fewer samples "
                                      "(--samples), or stream them to a CSV or MAT-file "
                                      "(--stream)",
                                      hl_bytes_format(need, needt, sizeof needt), nlog, slots,
                                      limt, limb, hl_limit_hint(HL_LIMIT_MEMORY)));
    }
    if (m->check_only)
        slots = 1; /* a check never steps: what the run would need was checked above */
    m->nslots = (size_t)slots;
    m->streaming = stream;
    m->nlog = nlog;
    m->log_var = idx;
    m->log_ptr = hl_calloc(nlog ? nlog : 1, sizeof *m->log_ptr);
    /* time and values in one buffer whose pages are in place before the run
     * (hl_buffer_alloc): faulting them in during the run costs more than the logging;
     * streamed, the times of the ring only */
    m->log_bytes = stream ? HL_LOG_RING * sizeof(double)
                          : ((nlog ? nlog : 1) + 1) * (size_t)slots * sizeof(double);
    m->log_time = hl_buffer_alloc(m->log_bytes);
    m->log_values = m->log_time && !stream ? m->log_time + slots : NULL;
    m->log_rows = hl_calloc((nlog ? nlog : 1) * (size_t)HL_LOG_RING, sizeof *m->log_rows);
    if (!m->log_ptr || !m->log_time || !m->log_rows)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < nlog; i++)
        m->log_ptr[i] = m->vars[idx[i]].ptr;
    /* the sample steps are computed as the run goes (run.c): an array of them would be
     * 8 bytes a sample, 800 MB for a streamed run of 10^8 samples */
    m->log_t0 = log_start;
    m->log_every = slots > 1 ? (st->stop - log_start) / (double)(slots - 1) : 0.0;
    return display_units(cc);
}
