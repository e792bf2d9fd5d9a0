/* hoplite — compiling a model definition: the driver (compile.h) and its first stages.
 *
 * The build runs the stages of `stages` below in order. Each reports every problem it
 * finds; a stage marked STOP ends the build after it when any problem was reported, so
 * that later stages never see a half-built model (and a model with several problems in
 * one stage gets them all in one run):
 *   instances (here)   one hl_comp per component, one hl_sys per (sub)system, full names;
 *   times (here)       the step count, every system's step and substeps;
 *   ports (layout.c)   each component's port tables and state;
 *   parameters         system parameters (with subsystem overrides), component parameters,
 *     (params.c)       evaluated with units and expressions (expr.c, units.c);
 *   connections, nodes, slots (nodes.c)  a union-find over port endpoints, each connect
 *                      statement checked as it joins two groups; one node per group, C/Q
 *                      pairing and unconnected-port checks, subsystem kinds; node slots;
 *   order (order.c)    S, C, Q lists per system, S sorted, latches;
 *   start values (nodes.c), inputs (layout.c), variables and logs (logs.c);
 *   compact (layout.c) the hot data of every component in one arena, in stepping order;
 *   init (step.c)      init() of S, C, Q of the top system (subsystems in their slot);
 *   step lists (step.c) without the components that declared constant outputs.
 */
#include <math.h>
#include <stdlib.h>

#include "compile.h"
#include "def.h"
#include "layout.h"
#include "logs.h"
#include "memory.h"
#include "nodes.h"
#include "order.h"
#include "params.h"
#include "registry.h"
#include "step.h"

/* ------------------------------------------------------------------ instances ---------- */

/* A new system of m whose path (in m->names) is `path`. */
static hl_sys *sys_new(hl_model *m, hl_sys *parent, const hl_def_system *def, char *path)
{
    hl_sys *s = hl_calloc(1, sizeof *s);
    if (!s)
        return NULL;
    if (!hl_grow(&m->systems, &m->capsystems, m->nsystems, sizeof *m->systems)) {
        free(s);
        return NULL;
    }
    s->index = m->nsystems;
    m->systems[m->nsystems++] = s;
    s->parent = parent;
    s->def = def;
    s->path = path;
    s->substeps = 1;
    return s;
}

static hl_status instantiate(compile_ctx *cc, hl_sys *sys)
{
    hl_model *m = cc->m;
    const hl_def_system *def = sys->def;
    /* items array sized once: hl_grow with a throwaway capacity would realloc each time */
    sys->items = hl_calloc(def->ncomps ? def->ncomps : 1, sizeof *sys->items);
    if (!sys->items)
        return HL_ERR_NOMEM;
    for (size_t i = 0; i < def->ncomps; i++) {
        const hl_def_comp *dc = def->comps[i];
        const hl_type *t = dc->sub ? &hl_subsystem_type : hl_registry_find(m->reg, dc->type);
        if (!t) {
            hl_where w = hl_loc_where(&dc->loc);
            w.component = dc->name;
            cc_note(cc, hl_diag_error(m->diag, HL_ERR_UNKNOWN_TYPE, w,
                                   "unknown component type '%s'", dc->type));
            continue;
        }
        hl_comp *c = hl_calloc(1, sizeof *c);
        struct hl_comp_priv *p = hl_calloc(1, sizeof *p);
        if (!c || !p || !hl_grow(&m->comps, &m->capcomps, m->ncomps, sizeof *m->comps)) {
            free(c);
            free(p);
            return cc_note(cc, HL_ERR_NOMEM);
        }
        c->type = t;
        c->priv = p;
        c->name = hl_strpool_cat3(&m->names, sys->path, dc->name, "");
        if (!c->name) {
            free(c);
            free(p);
            return cc_note(cc, HL_ERR_NOMEM);
        }
        p->model = m;
        p->sys = sys;
        p->def = dc;
        p->index = m->ncomps;
        m->comps[m->ncomps++] = c;
        sys->items[sys->nitems++] = c;
        if (dc->sub) {
            char *path = hl_strpool_cat3(&m->names, sys->path, dc->name, ".");
            hl_sys *sub = path ? sys_new(m, sys, dc->sub, path) : NULL;
            if (!sub)
                return cc_note(cc, HL_ERR_NOMEM);
            sub->self = c;
            p->sub = sub;
            c->state = sub;
            hl_status s = instantiate(cc, sub);
            if (s == HL_ERR_NOMEM)
                return s;
        }
    }
    return HL_OK;
}

static hl_status stage_times(compile_ctx *cc)
{
    hl_model *m = cc->m;
    hl_sim_settings *st = &m->set;
    hl_where w = hl_where_file(m->source, m->root->loc.line);
    if (!(isfinite(st->start) && isfinite(st->stop) && isfinite(st->step)) || st->step <= 0 ||
        st->stop < st->start)
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "invalid simulation times: start %g, stop %g, step %g "
                                      "(need step > 0 and stop >= start)",
                                      st->start, st->stop, st->step));
    /* The time advances by adding the step (run.c): where a double cannot tell t + step
     * from t, the run would take every step at the same time. */
    double tmax = fmax(fabs(st->start), fabs(st->stop));
    if (st->stop > st->start &&
        (st->start + st->step == st->start || st->stop + st->step == st->stop))
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "the step %g s cannot advance the time at t = %g s: "
                                      "t + step = t in double precision (doubles there are "
                                      "%g s apart); take a larger step or start the run "
                                      "nearer t = 0",
                                      st->step, tmax, nextafter(tmax, INFINITY) - tmax));
    double exact = (st->stop - st->start) / st->step;
    double nsteps = floor(exact + 0.5);
    if (nsteps > 1e15)
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_LIMIT, w, "too many steps (%g)", nsteps));
    /* a stop that is not a whole number of steps (beyond rounding) ends at the nearest
     * whole one: say which */
    if (fabs(exact - nsteps) > 1e-6)
        hl_diag_add(m->diag, HL_OK, HL_LEVEL_WARNING, w,
                    "the run from %g s to %g s is not a whole number of steps of %g s (%.9g "
                    "steps): it takes %.0f steps and ends at t = %.15g s",
                    st->start, st->stop, st->step, exact, nsteps,
                    st->start + nsteps * st->step);
    if (st->samples < 1)
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "samples must be at least 1 (got %ld)", st->samples));
    if (st->has_log_start && (st->log_start < st->start || st->log_start > st->stop))
        return cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, w,
                                      "log_start %g is outside the run [%g, %g]", st->log_start,
                                      st->start, st->stop));
    m->nsteps = (long)nsteps;
    m->t = st->start;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        s->t = st->start;
        double parent_dt = s->parent ? s->parent->dt : st->step;
        if (s->def->step > 0 && s->parent) {
            double ratio = parent_dt / s->def->step;
            double r = floor(ratio + 0.5);
            /* substeps are counted in a long: a ratio past 1e9 (a step far below the
             * parent's, a model document's 1e-40 s) is refused before the conversion */
            if (r > 1e9) {
                hl_where ws = hl_loc_where(&s->self->priv->def->loc);
                ws.component = s->self->name;
                cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, ws,
                                       "subsystem step %g s is more than 1e9 times smaller "
                                       "than its parent's step %g s",
                                       s->def->step, parent_dt));
                r = 1;
            } else if (r < 1 || fabs(ratio - r) > 1e-9 * r) {
                hl_where ws = hl_loc_where(&s->self->priv->def->loc);
                ws.component = s->self->name;
                cc_note(cc, hl_diag_error(m->diag, HL_ERR_RANGE, ws,
                                       "subsystem step %g s does not divide its parent's step "
                                       "%g s",
                                       s->def->step, parent_dt));
                r = 1;
            }
            s->substeps = (long)r;
            s->dt = parent_dt / r;
        } else {
            s->dt = parent_dt;
            s->substeps = 1;
        }
    }
    for (size_t i = 0; i < m->ncomps; i++)
        m->comps[i]->dt = m->comps[i]->priv->sys->dt;
    return HL_OK;
}

static hl_status stage_instances(compile_ctx *cc)
{
    hl_model *m = cc->m;
    char *path = hl_strpool_cat3(&m->names, "", "", "");
    hl_sys *top = path ? sys_new(m, NULL, m->root, path) : NULL;
    if (!top)
        return HL_ERR_NOMEM;
    m->top = top;
    return instantiate(cc, top);
}

/* ------------------------------------------------------------------ the driver --------- */

static hl_status stage_init(compile_ctx *cc)
{
    hl_model *m = cc->m;
    if (m->opts.no_init)
        return HL_OK;
    m->t = m->set.start;
    hl_status s = hl_sys_init(m->top);
    return s != HL_OK ? cc_note(cc, s) : HL_OK;
}

static hl_status stage_step_lists(compile_ctx *cc)
{
    return hl_step_lists(cc->m);
}

/* A stage's return other than HL_OK or HL_ERR_NOMEM is a problem it reported (and noted). */
enum { GO_ON = 0, STOP = 1 };

static const struct {
    const char *name;
    hl_stage_fn run;
    int stop; /* STOP: end the build after this stage when a problem was reported */
} stages[] = {
    {"instances", stage_instances, STOP},
    {"times", stage_times, STOP},
    {"ports", hl_stage_ports, GO_ON},
    {"parameters", hl_stage_params, STOP},
    {"connections", hl_stage_connect, STOP},
    {"nodes", hl_stage_nodes, GO_ON},
    {"slots", hl_stage_slots, STOP},
    {"order", hl_stage_order, STOP},
    {"start values", hl_stage_starts, STOP},
    {"inputs", hl_stage_inputs, GO_ON},
    {"variables", hl_stage_vars, GO_ON},
    {"logs", hl_stage_logs, STOP},
    {"compact", hl_stage_compact, GO_ON},
    {"init", stage_init, STOP},
    {"step lists", stage_step_lists, GO_ON},
};

static hl_status run_stages(compile_ctx *cc)
{
    cc->m->compiled = 1; /* the definition is frozen from here; reset on failure */
    for (size_t i = 0; i < sizeof stages / sizeof stages[0]; i++) {
        hl_status s = stages[i].run(cc);
        if (s == HL_ERR_NOMEM)
            return s;
        cc_note(cc, s);
        if (stages[i].stop && cc->first != HL_OK)
            return cc->first;
    }
    return cc->first;
}

hl_status hl_compile(hl_model *m, const hl_run_opts *opts)
{
    if (m->compiled)
        return hl_diag_error(m->diag, HL_ERR_STATE, hl_where_file(m->source, 0),
                             "the model is already initialised");
    m->opts = *opts;
    conn_ctx x = {0};
    compile_ctx cc = {m, hl_registry_units(m->reg), HL_OK, {0}, 0, &x};
    hl_status s = run_stages(&cc);
    hl_conn_free(&cc);
    if (s == HL_ERR_NOMEM)
        hl_diag_error(m->diag, HL_ERR_NOMEM, hl_where_file(m->source, 0),
                      "out of memory while building the model");
    if (s != HL_OK) {
        /* components already initialised get their finish() */
        hl_finish_inited(m);
        hl_compile_free(m);
        return s;
    }
    return HL_OK;
}

/* ------------------------------------------------------------------ freeing ------------ */

void hl_compile_free(hl_model *m)
{
    for (size_t i = 0; i < m->ncomps; i++) {
        hl_comp *c = m->comps[i];
        if (!c)
            continue;
        if (!c->priv->sub) {
            /* private nodes of optional multi-ports and latch cells are owned per slot */
            for (int s = 0; s < c->priv->nslots; s++) {
                double *p = c->node ? c->node[s] : NULL;
                if (p && !(p >= m->nodes && p < m->nodes + m->nnodevals))
                    free(p);
            }
        }
        if (!m->arena) {
            /* not yet compacted (a failed init): the pieces are separate allocations */
            if (!c->priv->sub)
                free(c->state);
            free(c->par);
            free((void *)c->pin);
            free(c->node);
            free((void *)c->port_first);
            free((void *)c->port_count);
        }
        free((void *)c->text);
        free(c->priv->start);
        free(c->priv->input_param);
        free(c->priv);
        if (!m->arena)
            free(c);
    }
    free(m->watch);
    m->watch = NULL;
    m->nwatch = 0;
    hl_model_pwatch_free(m);
    free(m->comps);
    m->comps = NULL;
    m->ncomps = m->capcomps = 0;
    free(m->arena);
    m->arena = NULL;
    for (size_t i = 0; i < m->nsystems; i++) {
        hl_sys *s = m->systems[i];
        free(s->s);
        free(s->c);
        free(s->q);
        free(s->all);
        free(s->items);
        free(s->latch_src_c);
        free(s->latch_dst_c);
        free(s->latch_src_q);
        free(s->latch_dst_q);
        hl_scope_free(s->scope);
        free(s);
    }
    free(m->systems);
    m->systems = NULL;
    m->nsystems = m->capsystems = 0;
    m->top = NULL;
    free(m->nodes);
    m->nodes = NULL;
    m->nnodevals = 0;
    free(m->vars);
    m->vars = NULL;
    m->nvars = m->capvars = 0;
    for (size_t i = 0; i < m->nparams; i++)
        free(m->params[i].unit_owned);
    free(m->params);
    m->params = NULL;
    m->nparams = m->capparams = 0;
    free(m->log_ptr);
    free(m->log_var);
    free(m->log_display);
    m->log_display = NULL;
    hl_buffer_free(m->log_time, m->log_bytes);
    m->log_bytes = 0;
    free(m->log_rows);
    m->log_rows = NULL;
    m->ntransposed = 0;
    m->log_ptr = NULL;
    m->log_var = NULL;
    m->log_time = m->log_values = NULL;
    m->nlog = m->nslots = m->nsampled = 0;
    m->streaming = 0;
    m->sink_failures = 0;
    hl_strpool_free(&m->names);
    m->compiled = 0;
    m->complete = 0;
    m->failed = 0;
    m->step_no = 0;
    m->finished = 0;
}
