/* hoplite batch — the engine (hoplite/batch.h): validate a plan, then run it on the
 * worker pool, resumable.
 *
 * Workers (hoplite/workers.h): one process per run, at most `jobs` at a time. The worker
 * inherits the loaded job (registry, plug-ins) and plan, loads the model itself, runs it,
 * writes its results and then its record, and exits; a crash or a kill takes only that
 * process. The caller reads each finished run's record and rewrites summary.json.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include <hoplite/alloc.h>
#include <hoplite/batch.h>
#include <hoplite/files.h>
#include <hoplite/job.h>
#include <hoplite/results.h>
#include <hoplite/util.h>
#include <hoplite/workers.h>

/* Runs whose check fails that validation reports before it stops looking. */
#define BATCH_MAX_REPORTED 3
/* Least time between two rewrites of summary.json while runs complete, s: the records are
 * what resuming trusts, the summary only has to be current to a fraction of a second. */
#define SUMMARY_MIN_INTERVAL 0.1
/* Largest base model file hashed for the run keys. */
#define BATCH_MAX_MODEL_BYTES ((size_t)1 << 30)
/* How often progress is reported, s. */
#define PROGRESS_INTERVAL 0.25
/* Most worker processes; more is almost certainly a typo. */
#define BATCH_MAX_JOBS 1024

struct hl_batch {
    hl_batch_opts o;
    hl_plan plan;
    hl_job *job;
    char *out_dir, *state_dir, *summary_path, *sens_path;
    char **logs;       /* the log list every run uses (model's or plan's, plus metrics') */
    char **metric_units; /* per metric, its SI unit ("" for none) */
    size_t nlogs;
    char (*keys)[17];
    hl_run_outcome *outs;
    hl_summary *summary; /* summary.json's entries, rendered once per change */
    int lock_fd, shard_lock_fd;
    char **own_names; /* a shard's run names, sorted (whose stale files it may remove) */
    unsigned char *lost; /* per run: running when an earlier batch here ended, no record */
    size_t nlost;
    size_t nown;
    int jobs;
    double t0;
    size_t finished_now; /* runs completed by this batch */
    size_t ndone, nfailed; /* runs with an outcome, of them failed (reused included) */
    /* the summary's rewrites while runs complete */
    int dirty;
    double last_summary, summary_gap, last_progress;
    hl_status summary_status;
    hl_diag *d;
    /* In a process that makes runs: its writing mark (writing_mark) and the process it is
     * of (a forked worker inherits none: mark_pid is not its pid); one_shot: the process
     * makes one run (hl_batch_run_isolated) and removes its mark after it. */
    char *mark;
    long mark_pid;
    int one_shot;
};
typedef struct hl_batch batch;

static char *join(const char *dir, const char *name, const char *ext)
{
    size_t n = strlen(dir) + strlen(name) + strlen(ext) + 2;
    char *s = hl_malloc(n);
    if (s)
        snprintf(s, n, "%s/%s%s", dir, name, ext);
    return s;
}

static int owns(const batch *b, size_t i)
{
    return b->o.nshards <= 0 || (int)(i % (size_t)b->o.nshards) == b->o.shard - 1;
}

static int cmp_str(const void *a, const void *c)
{
    return strcmp(*(char *const *)a, *(char *const *)c);
}

/* "dir/plan.json" -> "dir/plan-results" */
static char *default_out_dir(const char *plan)
{
    size_t n = strlen(plan);
    if (n > 5 && strcmp(plan + n - 5, ".json") == 0)
        n -= 5;
    char *s = hl_malloc(n + sizeof "-results");
    if (s) {
        memcpy(s, plan, n);
        memcpy(s + n, "-results", sizeof "-results");
    }
    return s;
}

/* ---------------------------------------------------------------- preparing ---- */

/* "PLAN: run 'NAME'" and the like: the "file" of messages about one part of the plan. */
static char *where_text(const batch *b, const char *what, const char *name)
{
    size_t n = strlen(b->plan.path) + strlen(what) + (name ? strlen(name) : 0) + 16;
    char *s = malloc(n);
    if (s) {
        if (name)
            snprintf(s, n, "%s: %s '%s'", b->plan.path, what, name);
        else
            snprintf(s, n, "%s (%s)", b->plan.path, what);
    }
    return s;
}

static hl_status add_logs(hl_model *m, char *const *names, size_t n, const char *where)
{
    hl_model_clear_logs(m);
    for (size_t i = 0; i < n; i++) {
        hl_where w = hl_where_file(where, 0);
        w.variable = names[i];
        hl_status s = hl_def_add_log(m, names[i], w);
        if (s != HL_OK)
            return s;
    }
    return HL_OK;
}

/* Load a fresh copy of the base model with the plan's settings; then, for run >= 0, its
 * overrides (every one applied, so that all bad ones are reported); then the log list
 * (`logs`, when n > 0). Messages about the plan name it (`where`). */
static hl_status load_model(batch *b, long run, char *const *logs, size_t nlogs,
                            const char *log_where, hl_diag *d, hl_model **out)
{
    *out = NULL;
    hl_model *m = NULL;
    /* The job's first load also loads the netlist's <plugin>s into its registry, which
     * every later load (and every worker, by fork) then shares. The job applies the plan's
     * settings; the run's overrides come here, each naming the run. */
    hl_override *ov = NULL;
    size_t nov = 0;
    char *where = NULL;
    hl_status s = HL_OK;
    if (run >= 0) {
        const hl_plan_run *r = &b->plan.runs[run];
        where = where_text(b, "run", r->name);
        ov = calloc(r->nsets + 1, sizeof *ov);
        if (!where || !ov)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        for (size_t k = 0; s == HL_OK && k < r->nsets; k++) {
            ov[k].name = r->sets[k].name;
            ov[k].value = r->sets[k].value;
            ov[k].where = hl_where_file(where, 0);
        }
        nov = r->nsets;
    }
    if (s == HL_OK)
        s = hl_job_load(b->job, ov, nov, d, &m, NULL);
    free(ov);
    free(where);
    if (s != HL_OK)
        return s;
    if (nlogs > 0)
        s = add_logs(m, logs, nlogs, log_where);
    if (s != HL_OK) {
        hl_model_destroy(m);
        return s;
    }
    *out = m;
    return HL_OK;
}

static int has_name(char *const *list, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(list[i], name) == 0)
            return 1;
    return 0;
}

static hl_status init_serial(const batch *b, hl_model *m)
{
    hl_run_opts o = hl_job_run_opts(b->job);
    o.threads = 1;
    return hl_model_init(m, &o);
}

/* Build the base model with the plan's settings and log list, without initialising its
 * components (their code runs first in the plan check's worker, check_runs_isolated); the
 * final log list is what that logs plus the metrics' variables not among them. Then convert
 * the thresholds into their variables' SI units. */
static hl_status build_uninit(const batch *b, hl_model *m)
{
    hl_run_opts o = hl_job_run_opts(b->job);
    o.threads = 1;
    o.no_init = 1;
    return hl_model_init(m, &o);
}

static hl_status prepare_logs(batch *b, hl_diag *d)
{
    hl_plan *p = &b->plan;
    char *where = where_text(b, "settings.log", NULL);
    hl_model *m = NULL;
    hl_status s = where ? load_model(b, -1, p->logs, p->nlogs, where, d, &m) : HL_ERR_NOMEM;
    free(where);
    if (s == HL_OK)
        s = build_uninit(b, m);
    if (s != HL_OK)
        goto done;
    size_t nv = hl_results_nvars(m);
    b->logs = calloc(nv + p->nmetrics + 1, sizeof *b->logs);
    if (!b->logs) {
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        goto done;
    }
    for (size_t i = 0; i < nv; i++)
        if (!(b->logs[b->nlogs++] = hl_strdup(hl_results_name(m, i))))
            s = HL_ERR_NOMEM;
    int added = 0;
    for (size_t k = 0; s == HL_OK && k < p->nmetrics; k++)
        if (!has_name(b->logs, b->nlogs, p->metrics[k].var)) {
            if (!(b->logs[b->nlogs++] = hl_strdup(p->metrics[k].var)))
                s = HL_ERR_NOMEM;
            added = 1;
        }
    if (s != HL_OK) {
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        goto done;
    }
    if (added) {
        hl_model_destroy(m);
        m = NULL;
        where = where_text(b, "metrics", NULL);
        s = where ? load_model(b, -1, b->logs, b->nlogs, where, d, &m) : HL_ERR_NOMEM;
        free(where);
        if (s == HL_OK)
            s = build_uninit(b, m);
        if (s != HL_OK)
            goto done;
    }
    b->metric_units = hl_calloc(p->nmetrics + 1, sizeof *b->metric_units);
    for (size_t k = 0; b->metric_units && k < p->nmetrics; k++) {
        hl_plan_metric *mt = &p->metrics[k];
        long vi = hl_results_find(m, mt->var);
        int time = mt->stat == HL_METRIC_TIME_TO || mt->stat == HL_METRIC_TIME_OF_MAX ||
                   mt->stat == HL_METRIC_TIME_OF_MIN;
        b->metric_units[k] = hl_strdup(time ? "s" : vi >= 0 ? hl_results_unit(m, (size_t)vi) : "");
        if (!b->metric_units[k])
            s = HL_ERR_NOMEM;
    }
    if (!b->metric_units || s != HL_OK) {
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        goto done;
    }
    for (size_t k = 0; k < p->nmetrics; k++) {
        hl_plan_metric *mt = &p->metrics[k];
        if (mt->stat != HL_METRIC_TIME_TO)
            continue;
        long vi = hl_results_find(m, mt->var);
        char what[48];
        snprintf(what, sizeof what, "metrics[%zu].threshold", k);
        where = where_text(b, what, NULL);
        if (vi < 0 || !where) {
            free(where);
            s = hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(), "metric variable '%s' "
                              "is not logged", mt->var);
            goto done;
        }
        hl_where w = hl_where_file(where, 0);
        w.variable = mt->var;
        hl_status sq = hl_registry_quantity(hl_job_registry(b->job), mt->threshold_text,
                                            hl_results_unit(m, (size_t)vi), &mt->threshold,
                                            d, w);
        free(where);
        if (s == HL_OK)
            s = sq;
    }
done:
    if (m)
        hl_model_destroy(m);
    return s;
}

/* Check every run's overrides on a fresh copy of the model. A run whose check fails as bad
 * input (an unknown parameter, a bad unit or expression, a value out of its range: exit
 * class 3) makes the plan invalid; one whose components fail their initialisation (class
 * 1) is left to run and be recorded as failed. */
static hl_status check_runs(batch *b, hl_diag *d)
{
    size_t bad = 0;
    hl_status first = HL_OK;
    for (size_t i = 0; i < b->plan.nruns && bad < BATCH_MAX_REPORTED; i++) {
        hl_diag *rd = hl_diag_create();
        if (!rd)
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        hl_model *m = NULL;
        hl_status s = load_model(b, (long)i, NULL, 0, NULL, rd, &m);
        if (s == HL_OK)
            s = hl_job_check(b->job, m);
        if (m)
            hl_model_destroy(m);
        if (s != HL_OK && hl_status_exit_code(s) != 1) {
            /* The kernel's messages point into the model; say which run it was. */
            char *where = where_text(b, "run", b->plan.runs[i].name);
            hl_diag_error(d, s, hl_where_file(where ? where : b->plan.path, 0),
                          "the model does not check with this run's overrides:");
            free(where);
            hl_diag_append(d, rd);
            if (first == HL_OK)
                first = s;
            bad++;
        }
        hl_diag_destroy(rd);
    }
    if (bad >= BATCH_MAX_REPORTED)
        hl_diag_add(d, first, HL_LEVEL_INFO, hl_where_file(b->plan.path, 0),
                    "stopped checking after %d runs with errors", BATCH_MAX_REPORTED);
    return first;
}

/* The plan check in a worker process of its own (hl_workers, one task), so that a plug-in
 * that crashes, exits or hangs in a component's initialisation takes only the worker, and
 * --timeout bounds it as it bounds a run (docs/batch.md). The worker sends back the
 * check's status and messages, packed as: the status (int); then per message the level,
 * status and line (int each), the time (double), and the file, component, variable and
 * text, each a flag byte (1: present) and a NUL-terminated string. Messages that do not fit
 * the result are dropped; the status always fits. */
#define CHECK_RESULT_MAX ((size_t)1 << 20)

typedef struct check_ctx {
    batch *b;
    hl_diag *d;   /* the caller's list: the check's messages go here */
    hl_status s;  /* the check's status, or why there is none */
} check_ctx;

static int pack(hl_task_out *out, const void *p, size_t n)
{
    if (out->n + n > out->cap)
        return 0;
    memcpy((char *)out->data + out->n, p, n);
    out->n += n;
    return 1;
}

static int pack_str(hl_task_out *out, const char *s)
{
    unsigned char has = s != NULL;
    return pack(out, &has, 1) && (!s || pack(out, s, strlen(s) + 1));
}

static int check_task(void *ctx, size_t i, hl_task_out *out)
{
    (void)i;
    check_ctx *c = ctx;
    hl_diag *rd = hl_diag_create();
    int st = rd ? (int)check_runs(c->b, rd) : (int)HL_ERR_NOMEM;
    pack(out, &st, sizeof st);
    for (size_t k = 0; rd && k < hl_diag_count(rd); k++) {
        const hl_msg *m = hl_diag_get(rd, k);
        size_t mark = out->n;
        int head[3] = {(int)m->level, (int)m->status, m->line};
        if (!pack(out, head, sizeof head) || !pack(out, &m->time, sizeof m->time) ||
            !pack_str(out, m->file) || !pack_str(out, m->component) ||
            !pack_str(out, m->variable) || !pack_str(out, m->text)) {
            out->n = mark;
            break;
        }
    }
    hl_diag_destroy(rd);
    return 0;
}

/* The next packed string (NULL when absent), or 0 when the bytes end first. */
static int unpack_str(const char **p, const char *end, const char **s)
{
    if (*p >= end)
        return 0;
    int has = **p;
    (*p)++;
    *s = NULL;
    if (!has)
        return 1;
    const char *nul = memchr(*p, '\0', (size_t)(end - *p));
    if (!nul)
        return 0;
    *s = *p;
    *p = nul + 1;
    return 1;
}

static void check_end(void *ctx, const hl_task_end *e)
{
    check_ctx *c = ctx;
    const char *p = e->result, *end = p ? p + e->nresult : NULL;
    int st;
    if (!e->started) {
        c->s = hl_diag_error(c->d, HL_ERR_IO, hl_where_file(c->b->plan.path, 0),
                             "cannot start a worker process to check the plan: %s",
                             strerror(e->err));
        return;
    }
    if (e->timed_out || !e->exited || e->code != 0 || !p || e->nresult < sizeof st) {
        /* A component's initialisation crashed, exited or hung (a plug-in's, as a rule):
         * as for a run whose components refuse to initialise, that is not a plan error;
         * the runs go on, each in its own worker, and are recorded as they end. */
        char why[160];
        if (e->timed_out)
            snprintf(why, sizeof why, "timed out: stopped after %.6g s (--timeout)",
                     c->b->o.timeout);
        else if (e->signal)
            snprintf(why, sizeof why, "the worker process was killed by signal %d (%s)",
                     e->signal, strsignal(e->signal));
        else
            snprintf(why, sizeof why, "the worker process exited with code %d", e->code);
        hl_diag_add(c->d, HL_OK, HL_LEVEL_WARNING, hl_where_file(c->b->plan.path, 0),
                    "checking the runs' overrides did not finish: %s, in a component's "
                    "initialisation; the runs go on, each in its own worker, and are "
                    "recorded as they end",
                    why);
        c->s = HL_OK;
        return;
    }
    memcpy(&st, p, sizeof st);
    p += sizeof st;
    c->s = st >= 0 && st < HL_STATUS_COUNT ? (hl_status)st : HL_ERR_INTERNAL;
    while (p < end) {
        int head[3];
        double t;
        const char *file, *comp, *var, *text;
        if ((size_t)(end - p) < sizeof head + sizeof t)
            break;
        memcpy(head, p, sizeof head);
        memcpy(&t, p + sizeof head, sizeof t);
        p += sizeof head + sizeof t;
        if (!unpack_str(&p, end, &file) || !unpack_str(&p, end, &comp) ||
            !unpack_str(&p, end, &var) || !unpack_str(&p, end, &text))
            break;
        hl_where w = {file, head[2], comp, var, t};
        hl_level lvl = head[0] == HL_LEVEL_ERROR     ? HL_LEVEL_ERROR
                       : head[0] == HL_LEVEL_WARNING ? HL_LEVEL_WARNING
                                                     : HL_LEVEL_INFO;
        hl_status ms = head[1] >= 0 && head[1] < HL_STATUS_COUNT ? (hl_status)head[1]
                                                                  : HL_ERR_INTERNAL;
        hl_diag_add(c->d, ms, lvl, w, "%s", text ? text : "");
    }
}

/* check_runs in a worker (above); its status, its messages in d. */
static hl_status check_runs_isolated(batch *b, hl_diag *d)
{
    check_ctx c = {b, d, HL_OK};
    hl_workers w = {.jobs = 1, .timeout = b->o.timeout, .result_max = CHECK_RESULT_MAX,
                    .ctx = &c, .task = check_task, .on_end = check_end};
    hl_status s = hl_workers_run(&w, 1, d);
    return s != HL_OK ? s : c.s;
}

/* ------------------------------------------------------------- output folder ---- */

/* mkdir -p; messages name `what` (the output folder). */
static hl_status make_dirs(const char *path, const char *what, hl_diag *d)
{
    char *p = hl_strdup(path);
    if (!p)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    hl_status s = HL_OK;
    for (char *q = p + 1;; q++) {
        if (*q != '/' && *q != '\0')
            continue;
        char c = *q;
        *q = '\0';
        struct stat st;
        if (mkdir(p, 0777) != 0 && errno != EEXIST) {
            s = hl_diag_error(d, HL_ERR_IO, hl_where_file(what, 0),
                              "cannot create the output folder '%s': %s", p, strerror(errno));
            break;
        }
        if (stat(p, &st) != 0 || !S_ISDIR(st.st_mode)) {
            s = hl_diag_error(d, HL_ERR_IO, hl_where_file(what, 0),
                              "cannot use '%s' as an output folder: it is not a folder", p);
            break;
        }
        *q = c;
        if (c == '\0')
            break;
    }
    free(p);
    return s;
}

/* A run named `name` is the batch's to clean up after: always, but for a shard only one of
 * its own runs (the other shards may be writing theirs). */
static int owns_name(const batch *b, const char *name)
{
    return b->o.nshards <= 0 ||
           bsearch(&name, b->own_names, b->nown, sizeof *b->own_names, cmp_str) != NULL;
}

/* A worker marks the run it is writing with "<state>/<run>.writing.<pid>" (an empty file)
 * before it writes the run's results and record: the temporary files hl_out_open names
 * "<file>.tmp.<pid>" that a killed worker may leave are then known exactly. A worker keeps
 * one mark and renames it to each next run (a rename, where a new file and an unlink each
 * run cost an inode each); after a run the mark names files that no longer exist, which
 * is harmless. The marks, and the temporary files they name, are removed when a batch
 * opens the folder and when it ends with no run under way (under the folder's lock, so no
 * live batch is writing them; a shard: only its own runs', under its share's lock); any
 * other file in the folders, whatever its name, is never touched. */
#define WRITING_MARK ".writing."

static char *writing_mark(const batch *b, const char *run, long pid)
{
    char ext[64];
    snprintf(ext, sizeof ext, WRITING_MARK "%ld", pid);
    return join(b->state_dir, run, ext);
}

static void unlink_joined(const char *dir, const char *run, const char *ext, const char *pid)
{
    size_t n = strlen(ext) + strlen(HL_OUT_TMP_MARK) + strlen(pid) + 1;
    char *tail = hl_malloc(n);
    if (!tail)
        return;
    snprintf(tail, n, "%s%s%s", ext, HL_OUT_TMP_MARK, pid);
    char *path = join(dir, run, tail);
    if (path)
        unlink(path);
    free(path);
    free(tail);
}

static void remove_stale_temps(const batch *b)
{
    DIR *dd = opendir(b->state_dir);
    if (!dd)
        return;
    struct dirent *e;
    while ((e = readdir(dd)) != NULL) {
        const char *t = NULL;
        for (const char *q = strstr(e->d_name, WRITING_MARK); q; q = strstr(q + 1, WRITING_MARK))
            t = q;
        if (!t || t == e->d_name)
            continue;
        const char *pid = t + strlen(WRITING_MARK);
        size_t nd = strspn(pid, "0123456789");
        if (nd == 0 || pid[nd] != '\0')
            continue;
        char *run = hl_strndup(e->d_name, (size_t)(t - e->d_name));
        char *mark = join(b->state_dir, e->d_name, "");
        if (run && mark && owns_name(b, run)) {
            unlink_joined(b->out_dir, run, b->plan.results_ext, pid);
            unlink_joined(b->state_dir, run, ".json", pid);
            unlink(mark);
        }
        free(run);
        free(mark);
    }
    closedir(dd);
}

static int is_file(const struct stat *a, const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_dev == a->st_dev && st.st_ino == a->st_ino;
}

/* A run's results must not overwrite the plan or the model (-o naming their folder and a
 * run named like them). */
static hl_status check_no_overwrite(batch *b, hl_diag *d)
{
    struct stat plan, model;
    int has_plan = stat(b->plan.path, &plan) == 0, has_model = stat(b->plan.model, &model) == 0;
    for (size_t i = 0; i < b->plan.nruns; i++) {
        char *res = join(b->out_dir, b->plan.runs[i].name, b->plan.results_ext);
        if (!res)
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        int clash = (has_plan && is_file(&plan, res)) || (has_model && is_file(&model, res));
        free(res);
        if (clash)
            return hl_diag_error(d, HL_ERR_IO, hl_where_file(b->plan.path, 0),
                                 "the results of run '%s' would overwrite the plan or the "
                                 "model; choose another output folder (-o) or run name",
                                 b->plan.runs[i].name);
    }
    return HL_OK;
}

/* Open DIR/NAME and flock it (LOCK_EX or LOCK_SH), without waiting; messages name the
 * output folder `what`. */
static hl_status batch_lock(const char *dir, const char *what, int how, const char *name,
                               int *fd, hl_diag *d)
{
    char *lock = join(dir, name, "");
    if (!lock)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    hl_status s = HL_OK;
    *fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (*fd < 0)
        s = hl_diag_error(d, HL_ERR_IO, hl_where_file(what, 0),
                          "cannot write in the output folder ('%s': %s)", lock, strerror(errno));
    else if (flock(*fd, how | LOCK_NB) != 0)
        s = hl_diag_error(d, HL_ERR_IO, hl_where_file(what, 0),
                          errno != EWOULDBLOCK ? "cannot lock the output folder: %s"
                          : how == LOCK_SH
                              ? "a 'hoplite batch' of the whole plan is writing to this "
                                "output folder"
                          : strcmp(name, "lock") != 0
                              ? "another 'hoplite batch' of this shard is writing to this "
                                "output folder"
                              : "another 'hoplite batch' is writing to this output folder",
                          strerror(errno));
    free(lock);
    return s;
}

static hl_status open_output(batch *b, hl_diag *d)
{
    hl_status s = check_no_overwrite(b, d);
    if (s == HL_OK)
        s = make_dirs(b->state_dir, b->out_dir, d);
    if (s != HL_OK)
        return s;
    /* A whole batch locks the folder; a shard shares that lock with the other shards and
     * locks its own share. */
    int shard = b->o.nshards > 0;
    s = batch_lock(b->state_dir, b->out_dir, shard ? LOCK_SH : LOCK_EX, "lock", &b->lock_fd,
                      d);
    if (s == HL_OK && shard) {
        char name[64];
        snprintf(name, sizeof name, "lock-%d-of-%d", b->o.shard, b->o.nshards);
        s = batch_lock(b->state_dir, b->out_dir, LOCK_EX, name, &b->shard_lock_fd, d);
    }
    if (s != HL_OK)
        return s;
    remove_stale_temps(b);
    return HL_OK;
}

/* Take the runs whose record carries their current key (and whose results file is there,
 * of the recorded size and checksum) as done. */
static void reuse_records(batch *b)
{
    for (size_t i = 0; i < b->plan.nruns; i++) {
        if (!owns(b, i))
            continue;
        const char *name = b->plan.runs[i].name;
        char *rec = join(b->state_dir, name, ".json");
        char *res = join(b->out_dir, name, b->plan.results_ext);
        hl_run_outcome o;
        memset(&o, 0, sizeof o);
        int ok = rec && res && hl_batch_read_record(rec, &b->plan, i, b->keys[i], &o);
        if (ok && o.state == HL_RUN_FAILED && b->o.redo_failed)
            ok = 0;
        struct stat st;
        char hash[17];
        long long bytes = -1;
        if (ok && o.has_results)
            ok = stat(res, &st) == 0 && (long long)st.st_size == o.results_bytes &&
                 hl_batch_hash_file(res, hash, &bytes) && bytes == o.results_bytes &&
                 strcmp(hash, o.results_hash) == 0;
        if (ok) {
            o.reused = 1;
            hl_run_outcome_clear(&b->outs[i]);
            b->outs[i] = o;
            hl_summary_changed(b->summary, i);
        } else {
            hl_run_outcome_clear(&o);
        }
        free(rec);
        free(res);
    }
}

/* The runs the summary of an earlier batch on this folder left "running" (it ended, was
 * killed, or lost a rank, with them under way) and that have no record now: lost, and
 * done again. Only as exact as that summary was current (it is rewritten at most ten
 * times a second); a summary that cannot be read says nothing. */
static void find_lost(batch *b)
{
    char *text = NULL;
    size_t len = 0;
    if (hl_file_read(b->summary_path, hl_limit_get(&b->o.limits, HL_LIMIT_MEMORY), &text, &len,
                     NULL) != HL_OK)
        return;
    cJSON *doc = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(doc, "runs");
    const cJSON *r;
    /* the summary lists the runs in plan order: walk both, matching names */
    size_t i = 0;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(r, "name");
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(r, "status");
        if (!cJSON_IsString(name) || !cJSON_IsString(st))
            continue;
        while (i < b->plan.nruns && strcmp(b->plan.runs[i].name, name->valuestring) != 0)
            i++;
        if (i >= b->plan.nruns)
            break;
        if (strcmp(st->valuestring, "running") == 0 && b->outs[i].state == HL_RUN_PENDING &&
            owns(b, i)) {
            b->lost[i] = 1;
            b->nlost++;
        }
        i++;
    }
    cJSON_Delete(doc);
}

/* ------------------------------------------------------------------- workers ---- */

/* The first error of d as one line, or NULL. */
static char *first_error(const hl_diag *d)
{
    for (size_t k = 0; k < hl_diag_count(d); k++) {
        const hl_msg *msg = hl_diag_get(d, k);
        if (msg->level != HL_LEVEL_ERROR)
            continue;
        int n = hl_msg_format(msg, NULL, 0);
        char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
        if (s)
            hl_msg_format(msg, s, (size_t)n + 1);
        return s;
    }
    return NULL;
}

static hl_status write_results(const char *path, const hl_model *m, const hl_diag *msgs,
                               hl_diag *d)
{
    char run_id[HL_RUN_ID_SIZE];
    hl_results_meta meta;
    meta.settings = *hl_model_settings_c(m);
    meta.messages = msgs;
    meta.run_id = hl_run_id_make(run_id);
    hl_write_opts wo = {HL_RESULTS_AUTO, 0, 0}; /* by the extension, results_ext */
    return hl_results_write(m, &meta, path, &wo, d);
}

/* One run, in the worker: load, override, run, write the results, compute the metrics,
 * write the record; the outcome in o (cleared by the caller). Returns the worker's exit
 * code: the run's, or 3 when its record could not be written (the batch then reports the
 * run as not recorded). */
static int run_one(batch *b, size_t i, hl_run_outcome *out)
{
    double t0 = hl_clock_seconds();
    const hl_plan *p = &b->plan;
    const char *name = p->runs[i].name;
    hl_run_outcome o;
    memset(&o, 0, sizeof o);
    o.metrics = calloc(p->nmetrics + 1, sizeof *o.metrics);
    hl_diag *d = hl_diag_create();
    char *res = join(b->out_dir, name, b->plan.results_ext);
    char *rec = join(b->state_dir, name, ".json");
    char *where = where_text(b, "metrics", NULL);
    if (!o.metrics || !d || !res || !rec || !where) {
        free(o.metrics);
        hl_diag_destroy(d);
        free(res);
        free(rec);
        free(where);
        return 1;
    }
    for (size_t k = 0; k < p->nmetrics; k++)
        o.metrics[k] = NAN;

    hl_model *m = NULL;
    hl_status s = load_model(b, (long)i, b->logs, b->nlogs, where, d, &m);
    if (s == HL_OK)
        s = init_serial(b, m);
    /* the mark of the files this worker may leave (remove_stale_temps): its last one,
     * renamed, or a new one */
    long pid = (long)getpid();
    char *mark = writing_mark(b, name, pid);
    if (b->mark_pid != pid) {
        b->mark = NULL; /* the parent's (a fork's copy of the pointer, not ours to free) */
        b->mark_pid = pid;
    }
    int marked = 0;
    if (mark && b->mark && rename(b->mark, mark) == 0) {
        marked = 1;
    } else if (mark) {
        int fd = open(mark, O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
        marked = fd >= 0;
        if (fd >= 0)
            close(fd);
    }
    free(b->mark);
    b->mark = marked ? mark : NULL;
    if (!marked)
        free(mark);
    if (s == HL_OK) {
        hl_status srun = hl_job_run(m, NULL, NULL);
        /* What a run logged is written even when it failed midway ("complete": false). */
        hl_status sout = write_results(res, m, d, d);
        long long bytes = 0;
        if (sout == HL_OK && hl_batch_hash_file(res, o.results_hash, &bytes)) {
            o.has_results = 1;
            o.results_bytes = bytes;
        }
        if (srun == HL_OK && sout == HL_OK)
            for (size_t k = 0; k < p->nmetrics; k++) {
                long vi = hl_results_find(m, p->metrics[k].var);
                if (vi >= 0)
                    o.metrics[k] = hl_metric_compute(&p->metrics[k], hl_results_time(m),
                                                     hl_results_values(m, (size_t)vi),
                                                     hl_results_nsamples(m));
            }
        s = srun != HL_OK ? srun : sout;
    }
    o.state = s == HL_OK ? HL_RUN_OK : HL_RUN_FAILED;
    o.exit_code = hl_status_exit_code(s);
    if (s != HL_OK && o.exit_code == 0)
        o.exit_code = 1;
    if (s != HL_OK)
        o.message = first_error(d);
    o.wall_s = hl_clock_seconds() - t0;
    int code = o.exit_code;
    if (hl_batch_write_record(rec, p, i, b->keys[i], &o, d) != HL_OK)
        code = 3; /* no record: the parent reports the run as not recorded */
    else
        o.recorded = 1;
    if (marked && b->one_shot) {
        unlink(b->mark);
        free(b->mark);
        b->mark = NULL;
    }
    if (m)
        hl_model_destroy(m);
    *out = o;
    hl_diag_destroy(d);
    free(res);
    free(rec);
    free(where);
    return code;
}


/* ------------------------------------------------------------- running ---- */

static void progress(batch *b)
{
    if (!b->o.on_progress)
        return;
    hl_batch_progress p = {b->plan.nruns, b->ndone, b->nfailed, b->finished_now,
                           hl_clock_seconds() - b->t0};
    b->o.on_progress(b->o.ctx, &p);
}

/* Record that run i has an outcome (its b->outs[i] is filled), and say so if it failed. */
static void count_outcome(batch *b, size_t i)
{
    b->ndone++;
    if (b->outs[i].state != HL_RUN_FAILED)
        return;
    b->nfailed++;
    if (b->o.on_failed)
        b->o.on_failed(b->o.ctx, b->plan.runs[i].name, b->outs[i].message, 0);
}

/* The outcome of a run that has no record: state failed, with `msg`. */
static void fail_unrecorded(batch *b, size_t i, const char *msg, double wall)
{
    hl_run_outcome *o = &b->outs[i];
    hl_run_outcome_clear(o);
    o->state = HL_RUN_FAILED;
    o->exit_code = 1;
    o->message = hl_strdup(msg);
    o->wall_s = wall;
    o->metrics = hl_calloc(b->plan.nmetrics + 1, sizeof *o->metrics);
    for (size_t k = 0; o->metrics && k < b->plan.nmetrics; k++)
        o->metrics[k] = NAN;
}

static hl_status write_summary(batch *b, int finished, hl_diag *d)
{
    /* the records written since the last summary are in place before it lists them (one
     * fsync for the lot: records are not fsync'd one by one, batch_store.c) */
    int fd = b->state_dir ? open(b->state_dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC) : -1;
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    hl_batch_info info = {b->out_dir,  b->jobs,    hl_clock_seconds() - b->t0,
                          finished,    b->o.shard, b->o.nshards,
                          (const char *const *)b->metric_units};
    return hl_summary_write(b->summary, b->summary_path, b->outs, &info, d);
}

/* The pool: a run is to be done when it has no outcome yet. */
static int pool_want(void *ctx, size_t i)
{
    batch *b = ctx;
    if (b->outs[i].state != HL_RUN_PENDING || !owns(b, i))
        return 0;
    /* A run done again starts clean: no stale record can pass for its outcome. */
    const char *name = b->plan.runs[i].name;
    char *rec = join(b->state_dir, name, ".json");
    char *res = join(b->out_dir, name, b->plan.results_ext);
    if (rec)
        unlink(rec);
    if (res)
        unlink(res);
    free(rec);
    free(res);
    b->outs[i].state = HL_RUN_RUNNING;
    hl_summary_changed(b->summary, i);
    return 1;
}

/* In the worker: the run, its outcome packed for the batch when it was recorded. */
static int pool_task(void *ctx, size_t i, hl_task_out *out)
{
    batch *b = ctx;
    hl_run_outcome o;
    int code = run_one(b, i, &o);
    out->n = o.recorded ? hl_run_outcome_pack(&o, b->plan.nmetrics, out->data, out->cap) : 0;
    hl_run_outcome_clear(&o);
    return code;
}

/* Why the worker of a run left no outcome (it did not start, timed out, was killed, or
 * exited without a record), in msg. */
static void why_no_outcome(const batch *b, const hl_task_end *e, char *msg, size_t cap)
{
    if (!e->started)
        snprintf(msg, cap, "cannot start a worker process: %s", strerror(e->err));
    else if (e->timed_out)
        snprintf(msg, cap, "timed out: stopped after %.6g s (--timeout)", b->o.timeout);
    else if (e->signal)
        snprintf(msg, cap, "the worker process was killed by signal %d (%s)", e->signal,
                 strsignal(e->signal));
    else
        snprintf(msg, cap, "the worker process exited with code %d without recording the run",
                 e->code);
}

/* The worker of run e->task has ended: take the outcome it sent (that of its record), or
 * say why there is none. */
static void take_end(batch *b, const hl_task_end *e, const char *lost)
{
    size_t i = e->task;
    hl_run_outcome o;
    memset(&o, 0, sizeof o);
    if (e->started && e->exited &&
        hl_run_outcome_unpack(e->result, e->nresult, b->plan.nmetrics, &o)) {
        hl_run_outcome_clear(&b->outs[i]);
        b->outs[i] = o;
    } else {
        char msg[256];
        if (lost)
            snprintf(msg, sizeof msg, "%s", lost);
        else
            why_no_outcome(b, e, msg, sizeof msg);
        fail_unrecorded(b, i, msg, e->wall);
    }
    hl_summary_changed(b->summary, i);
    if (e->started)
        b->finished_now++;
    count_outcome(b, i);
    b->dirty = 1;
}

static void pool_end(void *ctx, const hl_task_end *e)
{
    take_end(ctx, e, NULL);
}

/* summary.json is rewritten after runs complete, but not more often than every
 * SUMMARY_MIN_INTERVAL nor than ten times the last rewrite took (a summary of many runs is
 * large; the records keep every outcome anyway); progress every PROGRESS_INTERVAL. */
static int pool_tick(void *ctx)
{
    batch *b = ctx;
    double now = hl_clock_seconds();
    if (b->dirty && now - b->last_summary >= b->summary_gap) {
        hl_status s = write_summary(b, 0, b->d);
        if (s != HL_OK && b->summary_status == HL_OK)
            b->summary_status = s;
        b->last_summary = hl_clock_seconds();
        b->summary_gap = fmax(SUMMARY_MIN_INTERVAL, 10.0 * (b->last_summary - now));
        b->dirty = 0;
    }
    if (now - b->last_progress >= PROGRESS_INTERVAL) {
        progress(b);
        b->last_progress = now;
    }
    return 0;
}

/* ----------------------------------------------------------------- the API ---- */

void hl_batch_close(hl_batch *b)
{
    if (!b)
        return;
    for (size_t i = 0; b->outs && i < b->plan.nruns; i++)
        hl_run_outcome_clear(&b->outs[i]);
    free(b->outs);
    hl_summary_destroy(b->summary);
    for (size_t i = 0; i < b->nlogs; i++)
        free(b->logs[i]);
    free(b->logs);
    for (size_t k = 0; b->metric_units && k < b->plan.nmetrics; k++)
        free(b->metric_units[k]);
    free(b->metric_units);
    free(b->keys);
    free(b->out_dir);
    free(b->state_dir);
    free(b->summary_path);
    free(b->sens_path);
    hl_plan_free(&b->plan);
    hl_job_destroy(b->job);
    if (b->lock_fd >= 0)
        close(b->lock_fd);
    if (b->shard_lock_fd >= 0)
        close(b->shard_lock_fd);
    free(b->own_names);
    free(b->lost);
    if (b->mark_pid == (long)getpid())
        free(b->mark);
    free(b);
}

/* Read the base model's bytes and compute every run's key. */
static hl_status make_keys(batch *b, hl_diag *d)
{
    size_t n = 0;
    char *buf = NULL;
    hl_file_error fe;
    if (hl_file_read(b->plan.model, BATCH_MAX_MODEL_BYTES, &buf, &n, &fe) != HL_OK)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(b->plan.path, 0),
                             "cannot read the model '%s': %s", b->plan.model,
                             fe.fail == HL_FILE_NOT_REGULAR ? "not a regular file"
                             : fe.err                       ? strerror(fe.err)
                                                            : "too large or out of memory");
    uint64_t base = hl_batch_base_key(&b->plan, buf, n, (const char *const *)b->logs,
                                      b->nlogs, b->o.plugins, b->o.nplugins);
    free(buf);
    for (size_t i = 0; i < b->plan.nruns; i++)
        hl_batch_run_key(&b->plan, i, base, b->keys[i]);
    return HL_OK;
}

hl_status hl_batch_open(const hl_batch_opts *o, hl_batch **out, hl_diag *d)
{
    *out = NULL;
    batch *b = hl_calloc(1, sizeof *b);
    if (!b)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    b->o = *o;
    b->lock_fd = -1;
    b->shard_lock_fd = -1;
    b->t0 = hl_clock_seconds();
    hl_status s = hl_plan_read_with_limits(o->plan, &o->limits, &b->plan, d);
    if (s != HL_OK) {
        hl_batch_close(b);
        return s;
    }
    b->plan.results_ext = o->format == HL_RESULTS_CSV   ? ".csv"
                          : o->format == HL_RESULTS_MAT ? ".mat"
                                                        : ".json";
    size_t n = b->plan.nruns;
    b->keys = hl_calloc(n ? n : 1, sizeof *b->keys);
    b->outs = hl_calloc(n ? n : 1, sizeof *b->outs);
    b->out_dir = o->out_dir ? hl_strdup(o->out_dir) : default_out_dir(o->plan);
    b->state_dir = b->out_dir ? join(b->out_dir, HL_BATCH_STATE_DIR, "") : NULL;
    char summary[64] = "summary";
    if (o->nshards > 0)
        snprintf(summary, sizeof summary, "summary-%d-of-%d", o->shard, o->nshards);
    b->summary_path = b->out_dir ? join(b->out_dir, summary, ".json") : NULL;
    b->summary = hl_summary_create(&b->plan);
    b->sens_path = b->out_dir ? join(b->out_dir, "sensitivity", ".txt") : NULL;
    if (o->nshards > 0 && (o->shard < 1 || o->shard > o->nshards)) {
        hl_batch_close(b);
        return hl_diag_error(d, HL_ERR_USAGE, hl_where_none(),
                             "shard %d of %d: expected a shard from 1 to %d", o->shard,
                             o->nshards, o->nshards);
    }
    b->own_names = hl_calloc(n ? n : 1, sizeof *b->own_names);
    b->lost = hl_calloc(n ? n : 1, 1);
    for (size_t i = 0; b->own_names && o->nshards > 0 && i < n; i++)
        if (owns(b, i))
            b->own_names[b->nown++] = b->plan.runs[i].name;
    if (b->own_names)
        qsort(b->own_names, b->nown, sizeof *b->own_names, cmp_str);
    if (!b->keys || !b->outs || !b->state_dir || !b->summary_path || !b->summary || !b->sens_path ||
        !b->own_names || !b->lost) {
        hl_batch_close(b);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    hl_job_opts jo = hl_job_opts_default();
    jo.model = b->plan.model;
    jo.limits = o->limits;
    jo.plugins = o->plugins;
    jo.nplugins = o->nplugins;
    jo.trust = o->trust;
    jo.has_stop = b->plan.has_stop;
    jo.stop = b->plan.stop;
    jo.has_step = b->plan.has_step;
    jo.step = b->plan.step;
    jo.has_samples = b->plan.has_samples;
    jo.samples = b->plan.samples;
    s = hl_job_create(&jo, d, &b->job);
    if (s == HL_OK)
        s = prepare_logs(b, d);
    if (s == HL_OK && !o->skip_run_checks)
        s = check_runs_isolated(b, d);
    if (s == HL_OK)
        s = make_keys(b, d);
    if (s != HL_OK) {
        hl_batch_close(b);
        return s;
    }
    *out = b;
    return HL_OK;
}

const hl_plan *hl_batch_plan(const hl_batch *b)
{
    return &b->plan;
}

const char *hl_batch_out_dir(const hl_batch *b)
{
    return b->out_dir;
}

const char *hl_batch_summary_path(const hl_batch *b)
{
    return b->summary_path;
}

const hl_run_outcome *hl_batch_outcome(const hl_batch *b, size_t i)
{
    return i < b->plan.nruns ? &b->outs[i] : NULL;
}

int hl_batch_owns(const hl_batch *b, size_t i)
{
    return i < b->plan.nruns && owns(b, i);
}

int hl_batch_was_lost(const hl_batch *b, size_t i)
{
    return i < b->plan.nruns && b->lost[i];
}

size_t hl_batch_lost_count(const hl_batch *b)
{
    return b->nlost;
}

void hl_batch_reuse(hl_batch *b)
{
    reuse_records(b);
}

hl_status hl_batch_begin(hl_batch *b, int jobs, hl_diag *d)
{
    b->t0 = hl_clock_seconds();
    hl_status s = open_output(b, d);
    if (s != HL_OK)
        return s;
    reuse_records(b);
    find_lost(b);
    size_t reused = 0, mine = 0;
    for (size_t i = 0; i < b->plan.nruns; i++) {
        mine += owns(b, i);
        reused += b->outs[i].reused;
        b->ndone += b->outs[i].reused;
        if (b->outs[i].reused && b->outs[i].state == HL_RUN_FAILED) {
            b->nfailed++;
            if (b->o.on_failed)
                b->o.on_failed(b->o.ctx, b->plan.runs[i].name, b->outs[i].message, 1);
        }
    }
    b->jobs = jobs;
    if (b->jobs <= 0) {
        b->jobs = b->o.jobs > 0 ? b->o.jobs : hl_workers_cpus();
        if (b->jobs > BATCH_MAX_JOBS)
            b->jobs = BATCH_MAX_JOBS;
        if ((size_t)b->jobs > mine - reused)
            b->jobs = mine - reused > 0 ? (int)(mine - reused) : 1;
    }
    b->d = d;
    b->last_summary = -1.0;
    b->summary_gap = SUMMARY_MIN_INTERVAL;
    b->last_progress = -1.0;
    b->summary_status = HL_OK;
    return write_summary(b, 0, d);
}

int hl_batch_want(hl_batch *b, size_t i)
{
    return i < b->plan.nruns && pool_want(b, i);
}

size_t hl_batch_result_max(const hl_batch *b)
{
    return hl_run_outcome_pack_max(b->plan.nmetrics);
}

size_t hl_batch_run(hl_batch *b, size_t i, void *buf, size_t cap)
{
    hl_task_out out = {buf, cap, 0};
    (void)pool_task(b, i, &out);
    return out.n;
}

/* hl_batch_run_isolated: the one run on a pool of one worker process. */
typedef struct isolated {
    batch *b;
    size_t run;
    void *buf;
    size_t cap, n;
    char *why;
    size_t whycap;
} isolated;

static int isolated_task(void *ctx, size_t k, hl_task_out *out)
{
    (void)k;
    isolated *r = ctx;
    r->b->one_shot = 1; /* in the forked process: it makes this run only */
    return pool_task(r->b, r->run, out);
}

static void isolated_end(void *ctx, const hl_task_end *e)
{
    isolated *r = ctx;
    if (e->started && e->exited && e->nresult > 0 && e->nresult <= r->cap) {
        memcpy(r->buf, e->result, e->nresult);
        r->n = e->nresult;
    } else {
        why_no_outcome(r->b, e, r->why, r->whycap);
    }
}

size_t hl_batch_run_isolated(hl_batch *b, size_t i, void *buf, size_t cap, char *why,
                             size_t whycap)
{
    isolated r = {b, i, buf, cap, 0, why, whycap};
    if (whycap)
        why[0] = '\0';
    hl_workers w = {.jobs = 1, .timeout = b->o.timeout, .result_max = hl_batch_result_max(b),
                    .ctx = &r, .task = isolated_task, .on_end = isolated_end};
    hl_diag *d = hl_diag_create();
    hl_status s = d ? hl_workers_run(&w, 1, d) : HL_ERR_NOMEM;
    if (s != HL_OK && r.n == 0 && whycap) {
        char *m = d ? first_error(d) : NULL;
        snprintf(why, whycap, "cannot start a worker process: %s", m ? m : "out of memory");
        free(m);
    }
    hl_diag_destroy(d);
    return r.n;
}

void hl_batch_ended(hl_batch *b, size_t i, const void *result, size_t n, const char *lost,
                    double wall)
{
    hl_task_end e;
    memset(&e, 0, sizeof e);
    e.task = i;
    e.started = 1;
    e.exited = lost == NULL;
    e.result = result;
    e.nresult = n;
    e.wall = wall;
    take_end(b, &e, lost);
}

int hl_batch_tick(hl_batch *b)
{
    return pool_tick(b);
}

double hl_batch_cost(const hl_batch *b, size_t i)
{
    if (i >= b->plan.nruns)
        return NAN;
    char *rec = join(b->state_dir, b->plan.runs[i].name, ".json");
    hl_run_outcome o;
    memset(&o, 0, sizeof o);
    double t = rec && hl_batch_read_record(rec, &b->plan, i, NULL, &o) ? o.wall_s : NAN;
    hl_run_outcome_clear(&o);
    free(rec);
    return t;
}

/* summary.csv beside summary.json, from it (a shard writes none: its merge does). */
static hl_status write_csv(const batch *b, const char *summary_json, hl_diag *d)
{
    char *csv = hl_strdup(summary_json);
    size_t n = csv ? strlen(csv) : 0;
    if (!csv || n < 5)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    memcpy(csv + n - 5, ".csv", 5); /* summary.json -> summary.csv */
    hl_status s = hl_batch_write_csv(summary_json, csv, &b->o.limits, d);
    free(csv);
    return s;
}

/* ------------------------------------------------------------ sensitivity ---- */

static cJSON *num_object(const hl_plan_sens *e, const double *v)
{
    cJSON *o = cJSON_CreateObject();
    for (size_t i = 0; o && i < e->nparams; i++) {
        char buf[40];
        if (!cJSON_AddRawToObject(o, e->params[i], hl_json_number(v[i], buf, sizeof buf))) {
            cJSON_Delete(o);
            return NULL;
        }
    }
    return o;
}

/* One sweep's indices for metric m into o (and the table t); 0 when out of memory. */
static int sens_metric(const batch *b, const hl_plan_sens *e, size_t m, cJSON *o, FILE *t)
{
    size_t k = e->nparams;
    double *y = hl_malloc(e->nruns * sizeof *y + 1), *v = hl_malloc(3 * k * sizeof *v + 1);
    if (!y || !v) {
        free(y);
        free(v);
        return 0;
    }
    for (size_t j = 0; j < e->nruns; j++) {
        const hl_run_outcome *out = &b->outs[e->first_run + j];
        y[j] = out->state == HL_RUN_OK && out->metrics ? out->metrics[m] : NAN;
    }
    const char *mname = b->plan.metrics[m].name;
    int got, ok = 1;
    fprintf(t, "\n%s, %s sweep '%s' (%zu runs):\n", mname,
            e->method == HL_SENS_SOBOL ? "Sobol" : "Morris", e->name, e->nruns);
    if (e->method == HL_SENS_SOBOL) {
        got = hl_sens_sobol(k, e->samples, y, v, v + k);
        ok = cJSON_AddItemToObject(o, "S1", num_object(e, v)) &&
             cJSON_AddItemToObject(o, "ST", num_object(e, v + k));
        fprintf(t, "  %-24s %10s %10s\n", "parameter", "S1", "ST");
        for (size_t i = 0; i < k; i++)
            fprintf(t, "  %-24s %10.4f %10.4f\n", e->params[i], v[i], v[k + i]);
    } else {
        got = hl_sens_morris(k, e->samples, e->u, y, v, v + k, v + 2 * k);
        ok = cJSON_AddItemToObject(o, "mu", num_object(e, v)) &&
             cJSON_AddItemToObject(o, "mu_star", num_object(e, v + k)) &&
             cJSON_AddItemToObject(o, "sigma", num_object(e, v + 2 * k));
        fprintf(t, "  %-24s %12s %12s %12s\n", "parameter", "mu", "mu*", "sigma");
        for (size_t i = 0; i < k; i++)
            fprintf(t, "  %-24s %12.6g %12.6g %12.6g\n", e->params[i], v[i], v[k + i],
                    v[2 * k + i]);
    }
    if (!got) {
        fputs("  (not computed: a run of the sweep failed or has no value of the metric, or "
              "the metric does not vary)\n",
              t);
        ok = ok && cJSON_AddStringToObject(o, "note", "not computed: a run failed, a value is "
                                                      "undefined, or the metric does not vary");
    }
    free(y);
    free(v);
    return ok;
}

/* DIR/sensitivity.json and DIR/sensitivity.txt: each sensitivity sweep's indices for each
 * metric (docs/batch.md "Sensitivity"). */
static hl_status write_sensitivity(const batch *b, hl_diag *d)
{
    const hl_plan *p = &b->plan;
    char *jpath = join(b->out_dir, "sensitivity", ".json");
    char *tpath = join(b->out_dir, "sensitivity", ".txt");
    cJSON *doc = cJSON_CreateObject(), *sweeps = doc ? cJSON_AddArrayToObject(doc, "sweeps") : NULL;
    hl_out_file tf;
    hl_status s = jpath && tpath && sweeps ? hl_out_open(&tf, tpath, NULL, d)
                                           : hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                                                           "out of memory");
    int ok = s == HL_OK && cJSON_AddStringToObject(doc, "format", "hoplite-batch-sensitivity") &&
             cJSON_AddNumberToObject(doc, "version", 1);
    if (s == HL_OK)
        fprintf(tf.f, "Sensitivity indices of %s\n", p->path);
    for (size_t q = 0; ok && q < p->nsens; q++) {
        const hl_plan_sens *e = &p->sens[q];
        cJSON *sw = cJSON_CreateObject();
        ok = sw && cJSON_AddItemToArray(sweeps, sw) && cJSON_AddStringToObject(sw, "name", e->name) &&
             cJSON_AddStringToObject(sw, "method", e->method == HL_SENS_SOBOL ? "sobol" : "morris") &&
             cJSON_AddNumberToObject(sw, "samples", (double)e->samples) &&
             cJSON_AddNumberToObject(sw, "runs", (double)e->nruns);
        if (ok && e->method == HL_SENS_MORRIS)
            ok = cJSON_AddNumberToObject(sw, "levels", e->levels) != NULL;
        cJSON *mets = ok ? cJSON_AddObjectToObject(sw, "metrics") : NULL;
        ok = ok && mets;
        for (size_t m = 0; ok && m < p->nmetrics; m++) {
            cJSON *o = cJSON_AddObjectToObject(mets, p->metrics[m].name);
            ok = o && sens_metric(b, e, m, o, tf.f);
        }
    }
    if (s == HL_OK && !ok) {
        hl_out_abort(&tf);
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    } else if (s == HL_OK) {
        s = hl_out_commit(&tf, d);
    }
    char *text = s == HL_OK ? cJSON_Print(doc) : NULL;
    hl_out_file jf;
    if (s == HL_OK && !text)
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (s == HL_OK && (s = hl_out_open(&jf, jpath, NULL, d)) == HL_OK) {
        fputs(text, jf.f);
        fputc('\n', jf.f);
        s = hl_out_commit(&jf, d);
    }
    cJSON_free(text);
    cJSON_Delete(doc);
    free(jpath);
    free(tpath);
    return s;
}

const char *hl_batch_sensitivity_path(const hl_batch *b)
{
    return b->plan.nsens > 0 && b->o.nshards <= 0 ? b->sens_path : NULL;
}

hl_status hl_batch_end(hl_batch *b, hl_diag *d)
{
    /* with no run under way no worker writes: the marks go (and what killed workers left) */
    size_t running = 0;
    for (size_t i = 0; i < b->plan.nruns; i++)
        running += b->outs[i].state == HL_RUN_RUNNING;
    if (running == 0)
        remove_stale_temps(b);
    hl_status sw = write_summary(b, 1, d);
    if (sw == HL_OK && b->o.nshards <= 0)
        sw = write_csv(b, b->summary_path, d);
    if (sw == HL_OK && b->o.nshards <= 0 && b->plan.nsens > 0)
        sw = write_sensitivity(b, d);
    progress(b);
    b->d = NULL;
    return b->summary_status != HL_OK ? b->summary_status : sw;
}

hl_status hl_batch_execute(hl_batch *b, hl_diag *d)
{
    hl_status s = hl_batch_begin(b, 0, d);
    if (s == HL_OK) {
        hl_workers w = {b->jobs,
                        b->o.timeout,
                        PROGRESS_INTERVAL,
                        hl_batch_result_max(b),
                        b,
                        pool_want,
                        pool_task,
                        pool_end,
                        pool_tick,
                        1};
        s = hl_workers_run(&w, b->plan.nruns, d);
    }
    hl_status se = b->d ? hl_batch_end(b, d) : HL_OK;
    return s != HL_OK ? s : se;
}

/* ------------------------------------------------------------------ merging ---- */

/* Every number of the tree as hl_json_number writes it (cJSON's own printer may round the
 * last digit): the merged summary then reads as one batch's would, byte for byte. */
static int exact_numbers(cJSON *j)
{
    for (cJSON *c = j ? j->child : NULL; c; c = c->next) {
        if (cJSON_IsNumber(c)) {
            char buf[40];
            cJSON *raw = cJSON_CreateRaw(hl_json_number(c->valuedouble, buf, sizeof buf));
            if (!raw)
                return 0;
            /* the member's key goes with it (ReplaceItemViaPointer keeps the new one's) */
            raw->string = c->string;
            raw->type |= c->type & cJSON_StringIsConst;
            c->string = NULL;
            if (!cJSON_ReplaceItemViaPointer(j, c, raw))
                return 0;
            c = raw;
        } else if (!exact_numbers(c))
            return 0;
    }
    return 1;
}

/* A shard summary's name: "summary-K-of-N.json" -> K, N. */
static int shard_name(const char *name, int *k, int *n)
{
    int a = 0, c = 0, used = 0;
    if (sscanf(name, "summary-%d-of-%d.json%n", &a, &c, &used) != 2 || name[used] != '\0' ||
        c < 1 || a < 1 || a > c)
        return 0;
    char canon[64];
    snprintf(canon, sizeof canon, "summary-%d-of-%d.json", a, c);
    if (strcmp(canon, name) != 0) /* no "summary-01-of-4.json" */
        return 0;
    *k = a;
    *n = c;
    return 1;
}

static double num_of(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The members that must agree between shards of one plan. */
static int same_plan(const cJSON *a, const cJSON *b)
{
    static const char *const keys[] = {"format", "version", "hoplite_version", "plan",
                                       "model", "output", "metrics"};
    for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
        const cJSON *x = cJSON_GetObjectItemCaseSensitive(a, keys[k]);
        const cJSON *y = cJSON_GetObjectItemCaseSensitive(b, keys[k]);
        if (!x || !y || !cJSON_Compare(x, y, 1))
            return 0;
    }
    return 1;
}

/* Read the shard summaries of dir: docs[K-1] for K = 1..N. */
static hl_status read_shards(const char *dir, const hl_limits *lim, cJSON ***out, int *nout,
                             hl_diag *d)
{
    *out = NULL;
    *nout = 0;
    DIR *dd = opendir(dir);
    if (!dd)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(dir, 0), "cannot open the folder: %s",
                             strerror(errno));
    int n = 0;
    cJSON **docs = NULL;
    hl_status s = HL_OK;
    struct dirent *e;
    while (s == HL_OK && (e = readdir(dd)) != NULL) {
        int k, c;
        if (!shard_name(e->d_name, &k, &c))
            continue;
        if (n == 0) {
            n = c;
            docs = hl_calloc((size_t)n, sizeof *docs);
            if (!docs) {
                s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
                break;
            }
        } else if (c != n) {
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(dir, 0),
                              "shard summaries of %d and of %d shards: merge the shards of one "
                              "batch (remove the others' summary-K-of-N.json)",
                              n, c);
            break;
        }
        char *path = join(dir, e->d_name, "");
        char *text = NULL;
        size_t len = 0;
        hl_file_error fe;
        if (!path || hl_file_read(path, hl_limit_get(lim, HL_LIMIT_MEMORY), &text, &len, &fe) !=
                         HL_OK)
            s = hl_diag_error(d, HL_ERR_IO, hl_where_file(path ? path : dir, 0),
                              "cannot read the shard summary: %s",
                              fe.err ? strerror(fe.err) : "not a regular file, or too large");
        else if (!(docs[k - 1] = cJSON_ParseWithLength(text, len)) ||
                 !cJSON_IsString(cJSON_GetObjectItemCaseSensitive(docs[k - 1], "shard")) ||
                 !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(docs[k - 1], "runs")))
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(path, 0),
                              "not a shard summary of hoplite batch");
        free(text);
        free(path);
    }
    closedir(dd);
    for (int k = 0; s == HL_OK && k < n; k++)
        if (!docs[k])
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(dir, 0),
                              "shard %d of %d has no summary (summary-%d-of-%d.json): run it, "
                              "then merge",
                              k + 1, n, k + 1, n);
    if (s == HL_OK && n == 0)
        s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(dir, 0),
                          "no shard summaries (summary-K-of-N.json) to merge");
    for (int k = 1; s == HL_OK && k < n; k++)
        if (!same_plan(docs[0], docs[k]))
            s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(dir, 0),
                              "shards 1 and %d of %d are of different plans, models, metrics "
                              "or versions of hoplite",
                              k + 1, n);
    if (s != HL_OK) {
        for (int k = 0; docs && k < n; k++)
            cJSON_Delete(docs[k]);
        free(docs);
        return s;
    }
    *out = docs;
    *nout = n;
    return HL_OK;
}

hl_status hl_batch_merge(const char *out_dir, const hl_limits *limits, int *nshards,
                         hl_diag *d)
{
    *nshards = 0;
    char *state = join(out_dir, HL_BATCH_STATE_DIR, "");
    char *path = join(out_dir, "summary", ".json");
    if (!state || !path) {
        free(state);
        free(path);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    int lock = -1, n = 0;
    cJSON **docs = NULL;
    hl_status s = batch_lock(state, out_dir, LOCK_EX, "lock", &lock, d);
    if (s == HL_OK)
        s = read_shards(out_dir, limits, &docs, &n, d);
    cJSON *merged = NULL;
    if (s == HL_OK) {
        /* runs: run i of the plan is entry i / n of shard i % n + 1 */
        size_t total = 0, count[5] = {0, 0, 0, 0, 0};
        static const char *const sums[5] = {"done", "passed", "failed", "pending", "reused"};
        double jobs = 0, wall = 0;
        for (int k = 0; k < n; k++) {
            total += (size_t)cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(docs[k], "runs"));
            for (int q = 0; q < 5; q++)
                count[q] += (size_t)num_of(docs[k], sums[q]);
            jobs += num_of(docs[k], "jobs");
            wall = fmax(wall, num_of(docs[k], "wall_s"));
        }
        for (int k = 0; s == HL_OK && k < n; k++) {
            size_t want = total / (size_t)n + ((size_t)k < total % (size_t)n);
            size_t got = (size_t)cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(docs[k], "runs"));
            if (got != want)
                s = hl_diag_error(d, HL_ERR_PARSE, hl_where_file(out_dir, 0),
                                  "shard %d of %d lists %zu runs, not the %zu of its share of "
                                  "%zu",
                                  k + 1, n, got, want, total);
        }
        merged = s == HL_OK ? cJSON_Duplicate(docs[0], 1) : NULL;
        cJSON *runs = merged ? cJSON_CreateArray() : NULL;
        int ok = s != HL_OK || runs != NULL;
        for (size_t i = 0; ok && runs && i < total; i++) {
            cJSON *from = cJSON_GetObjectItemCaseSensitive(docs[i % (size_t)n], "runs");
            cJSON *r = cJSON_Duplicate(cJSON_GetArrayItem(from, (int)(i / (size_t)n)), 1);
            ok = r && cJSON_AddItemToArray(runs, r);
        }
        if (ok && merged) {
            cJSON_DeleteItemFromObjectCaseSensitive(merged, "shard");
            ok = cJSON_ReplaceItemInObjectCaseSensitive(merged, "runs", runs);
            runs = NULL;
            ok = ok && cJSON_ReplaceItemInObjectCaseSensitive(
                           merged, "complete", cJSON_CreateBool(count[0] == total));
            ok = ok && cJSON_ReplaceItemInObjectCaseSensitive(merged, "total",
                                                              cJSON_CreateNumber((double)total));
            for (int q = 0; ok && q < 5; q++)
                ok = cJSON_ReplaceItemInObjectCaseSensitive(merged, sums[q],
                                                            cJSON_CreateNumber((double)count[q]));
            ok = ok && cJSON_ReplaceItemInObjectCaseSensitive(merged, "jobs",
                                                              cJSON_CreateNumber(jobs));
            ok = ok && cJSON_ReplaceItemInObjectCaseSensitive(merged, "wall_s",
                                                              cJSON_CreateNumber(wall));
            ok = ok && exact_numbers(merged);
        }
        cJSON_Delete(runs);
        if (s == HL_OK && !ok)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    if (s == HL_OK) {
        char *text = cJSON_Print(merged);
        hl_out_file f;
        if (!text)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        else if ((s = hl_out_open(&f, path, NULL, d)) == HL_OK) {
            fputs(text, f.f);
            fputc('\n', f.f);
            s = hl_out_commit(&f, d);
        }
        cJSON_free(text);
    }
    if (s == HL_OK) {
        batch tmp;
        memset(&tmp, 0, sizeof tmp);
        tmp.o.limits = *limits;
        s = write_csv(&tmp, path, d);
    }
    if (s == HL_OK)
        *nshards = n;
    cJSON_Delete(merged);
    for (int k = 0; docs && k < n; k++)
        cJSON_Delete(docs[k]);
    free(docs);
    if (lock >= 0)
        close(lock);
    free(state);
    free(path);
    return s;
}
