/* hoplite — the job layer (hoplite/job.h): the one load -> overrides -> logs -> init -> run
 * sequence of every command and embedder. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <hoplite/hmf.h>
#include <hoplite/job.h>
#include <hoplite/library.h>
#include <hoplite/netlist.h>
#include <hoplite/plugin.h>
#include <hoplite/util.h>

struct hl_job {
    hl_job_opts o;      /* the copy; its strings and arrays are the job's own */
    hl_registry *reg;
    int loaded;         /* a load has loaded the netlist's plug-ins into reg */
    char **strings;     /* every string of the copy, freed with the job */
    size_t nstrings;
    char *text;         /* the copy of o.model_text (its length: o.model_text_len) */
};

hl_job_opts hl_job_opts_default(void)
{
    hl_job_opts o;
    memset(&o, 0, sizeof o);
    o.run = hl_run_opts_default();
    o.logs_where = hl_where_none();
    return o;
}

/* ------------------------------------------------------------------ the copy ---- */

/* A copy of s kept by the job (NULL for NULL); *ok cleared when out of memory. */
static const char *keep(hl_job *j, const char *s, int *ok)
{
    if (!s)
        return NULL;
    char **grown = hl_realloc(j->strings, (j->nstrings + 1) * sizeof *grown);
    char *c = grown ? hl_strdup(s) : NULL;
    if (grown)
        j->strings = grown;
    if (!c) {
        *ok = 0;
        return NULL;
    }
    j->strings[j->nstrings++] = c;
    return c;
}

static hl_where keep_where(hl_job *j, hl_where w, int *ok)
{
    w.file = keep(j, w.file, ok);
    w.component = keep(j, w.component, ok);
    w.variable = keep(j, w.variable, ok);
    return w;
}

/* Copy a string array of n entries (n may be 0). */
static const char *const *keep_list(hl_job *j, const char *const *list, size_t n, int *ok)
{
    if (n == 0)
        return NULL;
    const char **c = hl_calloc(n, sizeof *c);
    if (!c) {
        *ok = 0;
        return NULL;
    }
    for (size_t i = 0; i < n; i++)
        c[i] = keep(j, list[i], ok);
    return c;
}

static int copy_opts(hl_job *j, const hl_job_opts *o)
{
    int ok = 1;
    j->o = *o;
    j->o.model = keep(j, o->model, &ok);
    j->o.plugins = keep_list(j, o->plugins, o->nplugins, &ok);
    j->o.trust.plugin_dir = keep(j, o->trust.plugin_dir, &ok);
    j->o.logs = keep_list(j, o->logs, o->nlogs, &ok);
    j->o.logs_where = keep_where(j, o->logs_where, &ok);
    if (o->model_text) {
        /* one byte more: the copy is a C string too, whatever the caller's text is */
        j->text = hl_malloc(o->model_text_len + 1);
        if (!j->text)
            return 0;
        memcpy(j->text, o->model_text, o->model_text_len);
        j->text[o->model_text_len] = '\0';
        j->o.model_text = j->text;
    }
    j->o.overrides = NULL;
    if (o->noverrides > 0) {
        hl_override *ov = hl_calloc(o->noverrides, sizeof *ov);
        if (!ov)
            return 0;
        for (size_t i = 0; i < o->noverrides; i++) {
            ov[i].name = keep(j, o->overrides[i].name, &ok);
            ov[i].value = keep(j, o->overrides[i].value, &ok);
            ov[i].where = keep_where(j, o->overrides[i].where, &ok);
        }
        j->o.overrides = ov;
    }
    return ok;
}

/* ------------------------------------------------------------------- the job ---- */

hl_status hl_job_create(const hl_job_opts *o, hl_diag *d, hl_job **out)
{
    *out = NULL;
    hl_job *j = hl_calloc(1, sizeof *j);
    if (!j || !copy_opts(j, o)) {
        hl_job_destroy(j);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    /* hl_registry_create says why it fails (the unit system did not load) */
    j->reg = hl_registry_create(d);
    hl_status s = j->reg ? hl_library_register(j->reg, d) : HL_ERR_INTERNAL;
    for (size_t i = 0; s == HL_OK && i < j->o.nplugins; i++)
        s = hl_plugin_load(j->reg, j->o.plugins[i], hl_where_none(), d);
    if (s != HL_OK) {
        hl_job_destroy(j);
        return s;
    }
    *out = j;
    return HL_OK;
}

void hl_job_destroy(hl_job *j)
{
    if (!j)
        return;
    if (j->reg)
        hl_registry_destroy(j->reg);
    for (size_t i = 0; i < j->nstrings; i++)
        free(j->strings[i]);
    free(j->strings);
    free((void *)j->o.plugins);
    free((void *)j->o.logs);
    free((void *)j->o.overrides);
    free(j->text);
    free(j);
}

const hl_job_opts *hl_job_options(const hl_job *j)
{
    return &j->o;
}

hl_registry *hl_job_registry(hl_job *j)
{
    return j->reg;
}

hl_run_opts hl_job_run_opts(const hl_job *j)
{
    hl_run_opts r = j->o.run;
    if (r.max_log_bytes == 0)
        r.max_log_bytes = hl_limit_get(&j->o.limits, HL_LIMIT_MEMORY);
    return r;
}

/* ---------------------------------------------------------------------- load ---- */

/* Apply one override; a "NAME=VALUE" one when it has no name. */
static hl_status apply_override(hl_model *m, const hl_override *ov)
{
    if (ov->name)
        return hl_model_override(m, ov->name, ov->value ? ov->value : "", ov->where);
    return hl_model_override_arg(m, ov->value ? ov->value : "", ov->where);
}

hl_job_load_opts hl_job_load_opts_default(void)
{
    hl_job_load_opts lo;
    memset(&lo, 0, sizeof lo);
    lo.logs_where = hl_where_none();
    return lo;
}

hl_status hl_job_load(hl_job *j, const hl_override *extra, size_t nextra, hl_diag *d,
                      hl_model **out, hl_hmf_info **info)
{
    hl_job_load_opts lo = hl_job_load_opts_default();
    lo.overrides = extra;
    lo.noverrides = nextra;
    return hl_job_load_with(j, &lo, d, out, info);
}

/* Step 1: read the model file, or the options' text. */
static hl_status read_model(hl_job *j, hl_diag *d, hl_model **m, hl_hmf_info **info)
{
    const char *path = j->o.model;
    hl_netlist_limits trusted = j->o.limits.netlist;
    trusted.trust = &j->o.trust;
    const hl_netlist_limits *lim = &trusted;
    if (j->o.model_text)
        return hl_netlist_read_memory(j->reg, j->o.model_text, j->o.model_text_len, path, lim,
                                      d, m);
    if (!path)
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(), "the job names no model file");
    if (hl_hmf_is_hmf_path(path))
        return hl_hmf_read_with_limits(j->reg, path, lim, d, m, info);
    if (j->loaded)
        /* the netlist's plug-ins are in the registry since the first load: read only */
        return hl_netlist_read(j->reg, path, lim, d, m);
    hl_status s = hl_netlist_read_with_plugins(j->reg, path, lim, d, m);
    j->loaded = s == HL_OK;
    return s;
}

hl_status hl_job_load_with(hl_job *j, const hl_job_load_opts *lo, hl_diag *d, hl_model **out,
                           hl_hmf_info **info)
{
    *out = NULL;
    if (info)
        *info = NULL;
    hl_job_load_opts none = hl_job_load_opts_default();
    if (!lo)
        lo = &none;
    hl_model *m = NULL;
    hl_hmf_info *inf = NULL;
    hl_status s = read_model(j, d, &m, info ? &inf : NULL);
    if (s != HL_OK)
        return s;

    hl_sim_settings *st = hl_model_settings(m);
    if (lo->has_stop || j->o.has_stop)
        st->stop = lo->has_stop ? lo->stop : j->o.stop;
    if (lo->has_step || j->o.has_step)
        st->step = lo->has_step ? lo->step : j->o.step;
    if (lo->has_samples || j->o.has_samples)
        st->samples = lo->has_samples ? lo->samples : j->o.samples;
    /* every override is applied, so that all bad ones are reported at once */
    for (size_t k = 0; k < j->o.noverrides; k++) {
        hl_status so = apply_override(m, &j->o.overrides[k]);
        if (s == HL_OK)
            s = so;
    }
    for (size_t k = 0; k < lo->noverrides; k++) {
        hl_status so = apply_override(m, &lo->overrides[k]);
        if (s == HL_OK)
            s = so;
    }
    /* the files it was made from, which no output may replace (a netlist's own files are
     * recorded by the reader) */
    if (s == HL_OK && !j->o.model_text)
        s = hl_model_add_input(m, j->o.model, "model file");
    for (size_t k = 0; s == HL_OK && k < j->o.nplugins; k++)
        s = hl_model_add_input(m, j->o.plugins[k], "plug-in");
    const char *const *logs = lo->nlogs > 0 ? lo->logs : j->o.logs;
    size_t nlogs = lo->nlogs > 0 ? lo->nlogs : j->o.nlogs;
    if (s == HL_OK && nlogs > 0) {
        hl_model_clear_logs(m);
        for (size_t k = 0; s == HL_OK && k < nlogs; k++) {
            hl_where w = lo->nlogs > 0 ? lo->logs_where : j->o.logs_where;
            w.variable = logs[k];
            s = hl_def_add_log(m, logs[k], w);
        }
    }
    if (s != HL_OK) {
        hl_model_destroy(m);
        hl_hmf_info_free(inf);
        return s;
    }
    *out = m;
    if (info)
        *info = inf;
    return HL_OK;
}

hl_status hl_job_init(const hl_job *j, hl_model *m)
{
    hl_run_opts r = hl_job_run_opts(j);
    return hl_model_init(m, &r);
}

hl_status hl_job_check(const hl_job *j, hl_model *m)
{
    hl_run_opts r = hl_job_run_opts(j);
    return hl_model_check_opts(m, &r);
}

/* ----------------------------------------------------------------------- run ---- */

/* Most steps in one chunk: the step count of a chunk doubles while chunks are quick, so a
 * fast model soon takes HL_JOB_CHUNK_SECONDS per chunk; this only bounds the doubling. */
#define JOB_MAX_CHUNK (1L << 30)

hl_status hl_job_run(hl_model *m, hl_progress_fn fn, void *ctx)
{
    /* zero steps: the state check of hl_model_step (not initialised, failed before) */
    hl_status s = hl_model_step(m, 0);
    long total = hl_model_steps_total(m);
    double t0 = hl_clock_seconds();
    long chunk = 1;
    int stopped = 0;
    while (s == HL_OK && hl_model_steps_done(m) < total) {
        double c0 = hl_clock_seconds();
        s = hl_model_step(m, chunk);
        double c1 = hl_clock_seconds(), el = c1 - c0;
        /* a chunk of about HL_JOB_CHUNK_SECONDS, whatever the model's speed: doubling while
         * chunks are quick, cut in proportion at once when one was slow (a model that
         * slows down midway still calls back within a few chunk times) */
        if (el < 0.5 * HL_JOB_CHUNK_SECONDS && chunk < JOB_MAX_CHUNK)
            chunk *= 2;
        else if (el > 2.0 * HL_JOB_CHUNK_SECONDS && chunk > 1)
            chunk = (long)fmax(1.0, (double)chunk * HL_JOB_CHUNK_SECONDS / el);
        if (s == HL_OK && fn) {
            hl_progress p = {hl_model_steps_done(m), total, hl_model_time(m), c1 - t0};
            if (fn(ctx, &p) != 0) {
                stopped = 1;
                break;
            }
        }
    }
    hl_model_finish(m);
    if (stopped && hl_model_steps_done(m) < total) {
        hl_where w = hl_where_none();
        w.time = hl_model_time(m);
        return hl_diag_add(hl_model_diag(m), HL_ERR_STOPPED, HL_LEVEL_WARNING, w,
                           "the run was stopped after %ld of %ld steps; the results so far "
                           "are kept, marked incomplete",
                           hl_model_steps_done(m), total);
    }
    return s;
}
