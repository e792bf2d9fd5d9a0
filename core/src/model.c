/* hoplite — a model's life (hoplite/model.h): create, initialise (build, then start the run
 * and its threads), check, destroy. The definition tree is def.c's, the build compile.c's,
 * the run run.c's. */
#include <stdlib.h>
#include <unistd.h>

#include <hoplite/alloc.h>

#include "compile.h"
#include "def.h"
#include "model.h"
#include "run.h"
#include "threads.h"

hl_run_opts hl_run_opts_default(void)
{
    hl_run_opts o = {1, 0, 0, 0, NULL, 0};
    return o;
}

hl_model *hl_model_create(const hl_registry *reg, const char *name, hl_diag *d)
{
    hl_model *m = hl_calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->reg = reg;
    m->diag = d;
    m->name = hl_strdup(name ? name : "model");
    m->root = hl_calloc(1, sizeof *m->root);
    if (!m->name || !m->root) {
        hl_model_destroy(m);
        return NULL;
    }
    m->root->name = hl_strdup(m->name);
    m->set.start = 0.0;
    m->set.stop = 1.0;
    m->set.step = 1e-3;
    m->set.samples = 1024;
    m->set.log_start = 0.0;
    m->fail_lock_ok = pthread_mutex_init(&m->fail_lock, NULL) == 0;
    return m;
}

void hl_model_destroy(hl_model *m)
{
    if (!m)
        return;
    hl_model_finish(m);
    hl_compile_free(m);
    free(m->name);
    free(m->source);
    hl_inputs_free(m->inputs);
    free(m->confine);
    hl_def_system_free(m->root);
    for (size_t i = 0; i < m->nlogs; i++) {
        free(m->logs[i].var);
        free(m->logs[i].loc.file);
    }
    free(m->logs);
    for (size_t i = 0; i < m->nplugins; i++) {
        free(m->plugins[i].path);
        free(m->plugins[i].loc.file);
    }
    free(m->plugins);
    for (size_t i = 0; i < m->ndisplays; i++) {
        free(m->displays[i].var);
        free(m->displays[i].unit);
        free(m->displays[i].loc.file);
    }
    free(m->displays);
    hl_map_free(&m->defnames);
    if (m->fail_lock_ok)
        pthread_mutex_destroy(&m->fail_lock);
    free(m);
}

const hl_registry *hl_model_registry(const hl_model *m) { return m->reg; }
hl_diag *hl_model_diag(const hl_model *m) { return m->diag; }
const char *hl_model_name(const hl_model *m) { return m->name; }
hl_def_system *hl_model_root(hl_model *m) { return m->root; }
const hl_def_system *hl_model_root_c(const hl_model *m) { return m->root; }
hl_sim_settings *hl_model_settings(hl_model *m) { return &m->set; }
const hl_sim_settings *hl_model_settings_c(const hl_model *m) { return &m->set; }
const char *hl_model_source(const hl_model *m) { return m->source; }

void hl_model_set_source(hl_model *m, const char *file)
{
    free(m->source);
    m->source = file ? hl_strdup(file) : NULL;
    free(m->root->source);
    m->root->source = file ? hl_strdup(file) : NULL;
}

hl_status hl_model_confine(hl_model *m, const char *root)
{
    char *c = root ? hl_strdup(root) : NULL;
    if (root && !c)
        return hl_diag_error(m->diag, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    free(m->confine);
    m->confine = c;
    return HL_OK;
}

const char *hl_model_confined_to(const hl_model *m) { return m->confine; }

static int ncores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

/* Fewest components per thread and group for threading to pay. Measured with
 * tests/bench/bench_chain on the 2-core CI machine, with the pool that met at barriers (the
 * claimed phases of threads.c replaced it, with the same number of meetings per step): a
 * step costs about 4 ns per component and the three barriers of a parallel step about
 * 1.5 us, so two threads break even near 500 components per group and win from 700 (1.9x
 * at 3000). */
enum { MIN_COMPONENTS_PER_THREAD = 300 };

hl_status hl_model_init(hl_model *m, const hl_run_opts *opts)
{
    hl_run_opts o = opts ? *opts : hl_run_opts_default();
    hl_status s = hl_compile(m, &o);
    if (s != HL_OK)
        return s;
    hl_model_check_steps(m);
    if (hl_model_watch_init(m) != HL_OK) {
        hl_model_finish(m);
        m->failed = 1;
        return hl_diag_error(m->diag, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while building the model");
    }
    s = hl_run_start(m);
    if (s != HL_OK)
        return s;
    int req = m->opts.threads <= 0 ? ncores() : m->opts.threads;
    int eff = req;
    if (!m->opts.exact_threads) {
        size_t work = m->top->nc < m->top->nq ? m->top->nc : m->top->nq;
        size_t maxt = work / MIN_COMPONENTS_PER_THREAD;
        if (maxt < 1)
            maxt = 1;
        if ((size_t)eff > maxt)
            eff = (int)maxt;
        if (eff < req)
            hl_diag_add(m->diag, HL_OK, HL_LEVEL_INFO, hl_where_none(),
                        "using %d thread%s instead of %d: the model has too few components "
                        "per group (%zu C, %zu Q) for more threads to pay",
                        eff, eff == 1 ? "" : "s", req, m->top->nc, m->top->nq);
    }
    m->threads = eff;
    if (eff > 1) {
        s = hl_pool_create(m, eff, &m->pool);
        if (s != HL_OK) {
            hl_model_finish(m);
            return hl_diag_error(m->diag, s, hl_where_none(), "cannot start %d threads", eff);
        }
    }
    return HL_OK;
}

hl_status hl_model_check(hl_model *m)
{
    return hl_model_check_opts(m, NULL);
}

hl_status hl_model_check_opts(hl_model *m, const hl_run_opts *opts)
{
    hl_run_opts o = opts ? *opts : hl_run_opts_default();
    m->check_only = 1;
    hl_status s = hl_compile(m, &o);
    m->check_only = 0;
    if (s != HL_OK)
        return s;
    hl_model_check_steps(m);
    hl_model_finish(m);
    hl_compile_free(m);
    return HL_OK;
}
