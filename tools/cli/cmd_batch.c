/* hoplite batch — many runs of one model from a plan, in parallel worker processes,
 * resumable (docs/batch.md).
 *
 * Order of work: parse the arguments (a usage error runs nothing, exit 2); read and expand
 * the plan; load the library; validate everything before the first run: the base model
 * with the plan's settings and log list, the metrics' variables and thresholds, and each
 * run's overrides applied to a fresh copy of the model and checked (hl_model_check). Then
 * open the output folder (create it, lock it against a second batch), take every run whose
 * record carries its current key as done (batch_store.h), and run the others.
 *
 * Workers: one fork()ed process per run, at most --jobs at a time. The child inherits the
 * loaded library and plan, loads the model itself, runs it, writes its results and then its
 * record, and exits; a crash or a kill takes only that process. A child dies with the batch
 * (PR_SET_PDEATHSIG), so a killed batch leaves no run going on behind it. The parent waits
 * for SIGCHLD (blocked, taken with sigtimedwait), reads each finished run's record and
 * rewrites summary.json.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <hoplite/batch_plan.h>
#include <hoplite/batch_store.h>
#include "cli.h"
#include <hoplite/results.h>

/* Most worker processes; more is almost certainly a typo. */
#define BATCH_MAX_JOBS 1024
/* Runs whose check fails that validation reports before it stops looking. */
#define BATCH_MAX_REPORTED 3
/* Least time between two rewrites of summary.json while runs complete, s: the records are
 * what resuming trusts, the summary only has to be current to a fraction of a second. */
#define SUMMARY_MIN_INTERVAL 0.1
/* Largest base model file hashed for the run keys. */
#define BATCH_MAX_MODEL_BYTES ((size_t)1 << 30)
/* How often the progress line is redrawn on a terminal, s. */
#define PROGRESS_INTERVAL 0.25

typedef struct batch_args {
    const char *plan;
    const char *out;   /* -o DIR */
    long jobs;
    int has_jobs;
    double timeout;    /* s, per run; 0 = none */
    int redo_failed;
    int list;
} batch_args;

/* A running worker. */
typedef struct worker_slot {
    pid_t pid;      /* 0: the slot is free */
    size_t run;
    double started; /* s, now_s() */
    int timed_out;  /* killed by --timeout */
} worker_slot;

typedef struct batch {
    batch_args a;
    hl_plan plan;
    hl_registry *reg;
    char *out_dir, *state_dir, *summary_path;
    char **logs;       /* the log list every run uses (model's or plan's, plus metrics') */
    size_t nlogs;
    char (*keys)[17];
    hl_run_outcome *outs;
    worker_slot *slots; /* jobs of them */
    int lock_fd;
    int jobs;
    pid_t parent;
    sigset_t old_mask;
    double t0;
    int tty;
    int shown;         /* the progress line is on screen */
    int loaded;        /* the model has been loaded once (its plug-ins are in reg) */
    size_t finished_now; /* runs completed by this invocation */
    size_t ndone, nfailed; /* runs with an outcome, of them failed (reused included) */
} batch;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *join(const char *dir, const char *name, const char *ext)
{
    size_t n = strlen(dir) + strlen(name) + strlen(ext) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s%s", dir, name, ext);
    return s;
}

void hl_cmd_batch_help(FILE *f)
{
    fputs("Usage: hoplite batch PLAN.json [options]\n"
          "\n"
          "Run every run of a batch plan (docs/batch.md): explicit variants and sweeps\n"
          "(grid, Latin hypercube, uniform random) of one base model, in parallel worker\n"
          "processes. The whole plan is checked before the first run. Each run writes its\n"
          "results to DIR/NAME.json; DIR/summary.json lists every run with its overrides,\n"
          "status, message, wall time and metrics, and is rewritten as runs complete.\n"
          "Running the same plan again skips the runs already done (same model, settings\n"
          "and overrides) and does the others, so an interrupted batch loses nothing.\n"
          "A failed run is recorded with its message and does not stop the batch.\n"
          "\n"
          "Options:\n"
          "  -o DIR           output folder (default: next to the plan, PLAN-results/)\n"
          "  -j, --jobs N     worker processes at a time (default: one per core)\n"
          "  --timeout S      stop a run that takes longer than S seconds (wall clock)\n"
          "                   and record it as failed; it is done again next time\n"
          "  --redo-failed    do again the runs recorded as failed (default: keep them)\n"
          "  --list           check the plan and list its runs (done or to do); run nothing\n"
          "  -h, --help       show this help\n"
          "\n"
          "On a terminal a progress line shows runs done and failed, runs per second and\n"
          "the time left. Exit code 1 when any run of the plan failed, 0 when all passed.\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

/* ------------------------------------------------------------------ arguments ---- */

static int parse_args(int argc, char **argv, batch_args *a, int *code)
{
    static const char *const cmd = "batch";
    int opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *v = NULL;
        if (opts_done || arg[0] != '-' || arg[1] == '\0') {
            if (a->plan) {
                *code = hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
                return 0;
            }
            a->plan = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            opts_done = 1;
            continue;
        }
        if (hl_cli_is_help(arg)) {
            hl_cmd_batch_help(stdout);
            *code = HL_EXIT_OK;
            return 0;
        }
        if (strcmp(arg, "--redo-failed") == 0) {
            a->redo_failed = 1;
            continue;
        }
        if (strcmp(arg, "--list") == 0) {
            a->list = 1;
            continue;
        }
        static const char *const names[] = {"-o", "-j", "--jobs", "--timeout"};
        int id = -1;
        for (int k = 0; k < 4 && id < 0; k++) {
            int r = hl_cli_opt_value(argc, argv, &i, names[k], &v);
            if (r < 0) {
                *code = hl_cli_usage_error(cmd, "option %s needs a value", names[k]);
                return 0;
            }
            if (r > 0)
                id = k;
        }
        if (id < 0) {
            *code = hl_cli_usage_error(cmd, "unknown option '%s'", arg);
            return 0;
        }
        if (id == 0) {
            if (!*v) {
                *code = hl_cli_usage_error(cmd, "-o: empty folder name");
                return 0;
            }
            a->out = v;
        } else if (id == 3) {
            if (!hl_cli_parse_double(v, &a->timeout) || !(a->timeout > 0.0)) {
                *code = hl_cli_usage_error(cmd, "--timeout '%s': expected seconds > 0", v);
                return 0;
            }
        } else {
            if (!hl_cli_parse_long(v, &a->jobs) || a->jobs < 1 || a->jobs > BATCH_MAX_JOBS) {
                *code = hl_cli_usage_error(
                    cmd, "--jobs '%s': expected a whole number from 1 to %d", v, BATCH_MAX_JOBS);
                return 0;
            }
            a->has_jobs = 1;
        }
    }
    if (!a->plan) {
        *code = hl_cli_usage_error(cmd, "missing PLAN (a batch plan, .json)");
        return 0;
    }
    return 1;
}

/* The processors this process may run on. */
static int default_jobs(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* "dir/plan.json" -> "dir/plan-results" */
static char *default_out_dir(const char *plan)
{
    size_t n = strlen(plan);
    if (n > 5 && strcmp(plan + n - 5, ".json") == 0)
        n -= 5;
    char *s = malloc(n + sizeof "-results");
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
    /* The first load also loads the netlist's <plugin>s into the registry, which every
     * later load (and every worker, by fork) then shares. */
    hl_status s = b->loaded ? hl_cli_load_model(b->reg, b->plan.model, d, &m)
                            : hl_cli_load_model_plugins(b->reg, b->plan.model, d, &m);
    b->loaded = 1;
    if (s != HL_OK)
        return s;
    hl_sim_settings *st = hl_model_settings(m);
    if (b->plan.has_stop)
        st->stop = b->plan.stop;
    if (b->plan.has_step)
        st->step = b->plan.step;
    if (b->plan.has_samples)
        st->samples = b->plan.samples;
    if (run >= 0) {
        const hl_plan_run *r = &b->plan.runs[run];
        char *where = where_text(b, "run", r->name);
        if (!where)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        for (size_t k = 0; where && k < r->nsets; k++) {
            hl_status so = hl_model_override(m, r->sets[k].name, r->sets[k].value,
                                             hl_where_file(where, 0));
            if (s == HL_OK)
                s = so;
        }
        free(where);
    }
    if (s == HL_OK && nlogs > 0)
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

static hl_status init_serial(hl_model *m)
{
    hl_run_opts o = hl_cli_run_opts();
    o.threads = 1;
    return hl_model_init(m, &o);
}

/* Compile the base model with the plan's settings and log list; the final log list is what
 * that logs plus the metrics' variables not among them. Then convert the thresholds into
 * their variables' SI units. */
static hl_status prepare_logs(batch *b, hl_diag *d)
{
    hl_plan *p = &b->plan;
    char *where = where_text(b, "settings.log", NULL);
    hl_model *m = NULL;
    hl_status s = where ? load_model(b, -1, p->logs, p->nlogs, where, d, &m) : HL_ERR_NOMEM;
    free(where);
    if (s == HL_OK)
        s = init_serial(m);
    if (s != HL_OK)
        goto done;
    size_t nv = hl_results_nvars(m);
    b->logs = calloc(nv + p->nmetrics + 1, sizeof *b->logs);
    if (!b->logs) {
        s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        goto done;
    }
    for (size_t i = 0; i < nv; i++)
        if (!(b->logs[b->nlogs++] = strdup(hl_results_name(m, i))))
            s = HL_ERR_NOMEM;
    int added = 0;
    for (size_t k = 0; s == HL_OK && k < p->nmetrics; k++)
        if (!has_name(b->logs, b->nlogs, p->metrics[k].var)) {
            if (!(b->logs[b->nlogs++] = strdup(p->metrics[k].var)))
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
            s = init_serial(m);
        if (s != HL_OK)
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
        hl_status sq = hl_registry_quantity(b->reg, mt->threshold_text,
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
        hl_run_opts o = hl_cli_run_opts();
        if (s == HL_OK)
            s = hl_model_check_opts(m, &o);
        if (m)
            hl_model_destroy(m);
        if (s != HL_OK && hl_status_exit_code(s) != HL_EXIT_FAILED) {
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

/* ------------------------------------------------------------- output folder ---- */

/* mkdir -p; messages name `what` (the output folder). */
static hl_status make_dirs(const char *path, const char *what, hl_diag *d)
{
    char *p = strdup(path);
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

/* Remove "*.tmp.PID" files a killed batch left (hl_out_open's temporary names). Only done
 * under the folder's lock, so no live batch is writing them. */
static void remove_stale_temps(const char *dir)
{
    DIR *dd = opendir(dir);
    if (!dd)
        return;
    struct dirent *e;
    while ((e = readdir(dd)) != NULL) {
        const char *t = strstr(e->d_name, ".json.tmp.");
        if (!t)
            continue;
        const char *digits = t + strlen(".json.tmp.");
        size_t nd = strspn(digits, "0123456789");
        if (nd == 0 || digits[nd] != '\0')
            continue;
        char *path = join(dir, e->d_name, "");
        if (path)
            unlink(path);
        free(path);
    }
    closedir(dd);
}

static int same_file(const struct stat *a, const char *path)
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
        char *res = join(b->out_dir, b->plan.runs[i].name, ".json");
        if (!res)
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        int clash = (has_plan && same_file(&plan, res)) || (has_model && same_file(&model, res));
        free(res);
        if (clash)
            return hl_diag_error(d, HL_ERR_IO, hl_where_file(b->plan.path, 0),
                                 "the results of run '%s' would overwrite the plan or the "
                                 "model; choose another output folder (-o) or run name",
                                 b->plan.runs[i].name);
    }
    return HL_OK;
}

static hl_status open_output(batch *b, hl_diag *d)
{
    hl_status s = check_no_overwrite(b, d);
    if (s == HL_OK)
        s = make_dirs(b->state_dir, b->out_dir, d);
    if (s != HL_OK)
        return s;
    char *lock = join(b->state_dir, "lock", "");
    if (!lock)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    b->lock_fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (b->lock_fd < 0)
        s = hl_diag_error(d, HL_ERR_IO, hl_where_file(b->out_dir, 0),
                          "cannot write in the output folder ('%s': %s)", lock, strerror(errno));
    else if (flock(b->lock_fd, LOCK_EX | LOCK_NB) != 0)
        s = hl_diag_error(d, HL_ERR_IO, hl_where_file(b->out_dir, 0),
                          errno == EWOULDBLOCK
                              ? "another 'hoplite batch' is writing to this output folder"
                              : "cannot lock the output folder: %s",
                          strerror(errno));
    free(lock);
    if (s != HL_OK)
        return s;
    remove_stale_temps(b->out_dir);
    remove_stale_temps(b->state_dir);
    return HL_OK;
}

/* Take the runs whose record carries their current key (and whose results file is there,
 * of the recorded size) as done. */
static void reuse_records(batch *b)
{
    for (size_t i = 0; i < b->plan.nruns; i++) {
        const char *name = b->plan.runs[i].name;
        char *rec = join(b->state_dir, name, ".json");
        char *res = join(b->out_dir, name, ".json");
        hl_run_outcome o;
        memset(&o, 0, sizeof o);
        int ok = rec && res && hl_batch_read_record(rec, &b->plan, i, b->keys[i], &o);
        if (ok && o.state == HL_RUN_FAILED && b->a.redo_failed)
            ok = 0;
        struct stat st;
        if (ok && o.has_results)
            ok = stat(res, &st) == 0 && (long long)st.st_size == o.results_bytes;
        if (ok) {
            o.reused = 1;
            hl_run_outcome_clear(&b->outs[i]);
            b->outs[i] = o;
        } else {
            hl_run_outcome_clear(&o);
        }
        free(rec);
        free(res);
    }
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
    hl_results_meta meta;
    meta.settings = *hl_model_settings_c(m);
    meta.messages = msgs;
    hl_out_file o;
    hl_status s = hl_out_open(&o, path, d);
    if (s != HL_OK)
        return s;
    s = hl_results_write_json(m, &meta, o.f, d);
    if (s != HL_OK) {
        hl_out_abort(&o);
        return s;
    }
    return hl_out_commit(&o, d);
}

/* One run, in the worker process: load, override, run, write the results, compute the
 * metrics, write the record. Returns the process exit code. */
static int worker(batch *b, size_t i)
{
    double t0 = now_s();
    const hl_plan *p = &b->plan;
    const char *name = p->runs[i].name;
    hl_run_outcome o;
    memset(&o, 0, sizeof o);
    o.metrics = calloc(p->nmetrics + 1, sizeof *o.metrics);
    hl_diag *d = hl_diag_create();
    char *res = join(b->out_dir, name, ".json");
    char *rec = join(b->state_dir, name, ".json");
    char *where = where_text(b, "metrics", NULL);
    if (!o.metrics || !d || !res || !rec || !where) {
        free(o.metrics);
        hl_diag_destroy(d);
        free(res);
        free(rec);
        free(where);
        return HL_EXIT_FAILED;
    }
    for (size_t k = 0; k < p->nmetrics; k++)
        o.metrics[k] = NAN;

    hl_model *m = NULL;
    hl_status s = load_model(b, (long)i, b->logs, b->nlogs, where, d, &m);
    if (s == HL_OK)
        s = init_serial(m);
    if (s == HL_OK) {
        hl_status srun = hl_model_run(m);
        /* What a run logged is written even when it failed midway ("complete": false). */
        hl_status sout = write_results(res, m, d, d);
        struct stat st;
        if (sout == HL_OK && stat(res, &st) == 0) {
            o.has_results = 1;
            o.results_bytes = (long long)st.st_size;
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
    o.exit_code = s == HL_OK ? HL_EXIT_OK : hl_status_exit_code(s);
    if (s != HL_OK && o.exit_code == HL_EXIT_OK)
        o.exit_code = HL_EXIT_FAILED;
    if (s != HL_OK)
        o.message = first_error(d);
    o.wall_s = now_s() - t0;
    int code = o.exit_code;
    if (hl_batch_write_record(rec, p, i, b->keys[i], &o, d) != HL_OK)
        code = HL_EXIT_INPUT; /* no record: the parent reports the run as not recorded */
    if (m)
        hl_model_destroy(m);
    hl_run_outcome_clear(&o);
    hl_diag_destroy(d);
    free(res);
    free(rec);
    free(where);
    return code;
}

/* Start run i in a new process, in the free slot `w`. Returns 0 when fork() failed
 * (errno set). */
static int start_worker(batch *b, worker_slot *w, size_t i)
{
    const char *name = b->plan.runs[i].name;
    /* A run done again starts clean: no stale record can pass for its outcome. */
    char *rec = join(b->state_dir, name, ".json");
    char *res = join(b->out_dir, name, ".json");
    if (rec)
        unlink(rec);
    if (res)
        unlink(res);
    free(rec);
    free(res);
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0) {
        /* The child: die with the batch; take no lock, no signal mask of the parent. */
        if (b->lock_fd >= 0)
            close(b->lock_fd);
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != b->parent)
            _exit(HL_EXIT_FAILED);
        sigprocmask(SIG_SETMASK, &b->old_mask, NULL);
        /* The inherited state (library, plan) is left as it is, and _exit skips the
         * libraries' exit-time destructors: both would only copy pages (copy-on-write)
         * to throw them away, which costs more than a small run. worker() frees what it
         * allocates and has closed its files. */
        _exit(worker(b, i));
    }
    w->pid = pid;
    w->run = i;
    w->started = now_s();
    w->timed_out = 0;
    b->outs[i].state = HL_RUN_RUNNING;
    return 1;
}

static void clear_progress(batch *b)
{
    if (b->shown) {
        fprintf(stderr, "\r%78s\r", "");
        b->shown = 0;
    }
}

static void show_progress(batch *b)
{
    if (!b->tty)
        return;
    size_t done = b->ndone, failed = b->nfailed;
    double el = now_s() - b->t0;
    double rate = el > 0 ? (double)b->finished_now / el : 0.0;
    char left[32] = "...";
    if (rate > 0) {
        double t = (double)(b->plan.nruns - done) / rate;
        if (t < 120)
            snprintf(left, sizeof left, "%.0f s", t);
        else
            snprintf(left, sizeof left, "%.0f min", t / 60);
    }
    fprintf(stderr, "\r  %zu/%zu done  %zu failed  %.3g runs/s  %s left   ", done,
            b->plan.nruns, failed, rate, left);
    b->shown = 1;
}

/* Record that run i has an outcome (its b->outs[i] is filled), and say so if it failed. */
static void count_outcome(batch *b, size_t i)
{
    b->ndone++;
    if (b->outs[i].state != HL_RUN_FAILED)
        return;
    b->nfailed++;
    clear_progress(b);
    fprintf(stderr, "hoplite batch: run '%s' failed: %s\n", b->plan.runs[i].name,
            b->outs[i].message ? b->outs[i].message : "(no message)");
}

/* The outcome of a run that has no record: state failed, with `msg`. */
static void fail_unrecorded(batch *b, size_t i, const char *msg, double wall)
{
    hl_run_outcome *o = &b->outs[i];
    hl_run_outcome_clear(o);
    o->state = HL_RUN_FAILED;
    o->exit_code = HL_EXIT_FAILED;
    o->message = strdup(msg);
    o->wall_s = wall;
    o->metrics = calloc(b->plan.nmetrics + 1, sizeof *o->metrics);
    for (size_t k = 0; o->metrics && k < b->plan.nmetrics; k++)
        o->metrics[k] = NAN;
}

/* The worker in slot w has ended with wait status `ws`: take its record, or say why there
 * is none. Frees the slot. */
static void finish_run(batch *b, worker_slot *w, int ws)
{
    size_t i = w->run;
    hl_run_outcome o;
    memset(&o, 0, sizeof o);
    char *rec = join(b->state_dir, b->plan.runs[i].name, ".json");
    if (rec && hl_batch_read_record(rec, &b->plan, i, b->keys[i], &o)) {
        hl_run_outcome_clear(&b->outs[i]);
        b->outs[i] = o;
    } else {
        char msg[256];
        if (w->timed_out)
            snprintf(msg, sizeof msg, "timed out: stopped after %.6g s (--timeout)",
                     b->a.timeout);
        else if (WIFSIGNALED(ws))
            snprintf(msg, sizeof msg, "the worker process was killed by signal %d (%s)",
                     WTERMSIG(ws), strsignal(WTERMSIG(ws)));
        else
            snprintf(msg, sizeof msg,
                     "the worker process exited with code %d without recording the run",
                     WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
        fail_unrecorded(b, i, msg, now_s() - w->started);
    }
    free(rec);
    w->pid = 0;
    b->finished_now++;
    count_outcome(b, i);
}

static hl_status write_summary(batch *b, int finished, hl_diag *d)
{
    hl_batch_info info = {b->out_dir, b->jobs, now_s() - b->t0, finished};
    return hl_batch_write_summary(b->summary_path, &b->plan, b->outs, &info, d);
}

static worker_slot *free_slot(batch *b)
{
    for (int k = 0; k < b->jobs; k++)
        if (b->slots[k].pid == 0)
            return &b->slots[k];
    return NULL;
}

/* Run every run not done yet, at most b->jobs at a time. summary.json is rewritten after
 * runs complete, but not more often than every SUMMARY_MIN_INTERVAL nor than ten times the
 * last rewrite took (a summary of many runs is large; the records keep every outcome
 * anyway), and once more at the end. */
static hl_status schedule(batch *b, hl_diag *d)
{
    size_t n = b->plan.nruns, next = 0, running = 0;
    sigset_t chld;
    sigemptyset(&chld);
    sigaddset(&chld, SIGCHLD);
    double last_summary = -1.0, summary_gap = SUMMARY_MIN_INTERVAL, last_progress = -1.0;
    int dirty = 0;
    hl_status sw = HL_OK;
    for (;;) {
        worker_slot *w;
        while (next < n && (w = free_slot(b)) != NULL) {
            if (b->outs[next].state != HL_RUN_PENDING) {
                next++;
                continue;
            }
            if (!start_worker(b, w, next)) {
                if (running > 0)
                    break; /* out of processes: wait for one to end, then try again */
                char msg[200];
                snprintf(msg, sizeof msg, "cannot start a worker process: %s",
                         strerror(errno));
                fail_unrecorded(b, next, msg, 0.0);
                count_outcome(b, next);
                next++;
                dirty = 1;
                continue;
            }
            running++;
            next++;
        }
        double now = now_s();
        int last = running == 0 && next >= n;
        if (dirty && (last || now - last_summary >= summary_gap)) {
            hl_status s = write_summary(b, last, d);
            if (s != HL_OK && sw == HL_OK)
                sw = s;
            last_summary = now_s();
            summary_gap = fmax(SUMMARY_MIN_INTERVAL, 10.0 * (last_summary - now));
            dirty = 0;
        }
        if (b->tty && now - last_progress >= PROGRESS_INTERVAL) {
            show_progress(b);
            last_progress = now;
        }
        if (last)
            break;

        /* Wait for a worker to end, at most until the next redraw, summary or timeout. */
        double wait = 3600.0;
        if (b->tty)
            wait = PROGRESS_INTERVAL;
        if (dirty)
            wait = fmin(wait, fmax(0.0, last_summary + summary_gap - now) + 0.001);
        for (int k = 0; b->a.timeout > 0 && k < b->jobs; k++)
            if (b->slots[k].pid > 0)
                wait = fmin(wait, fmax(0.0, b->slots[k].started + b->a.timeout - now) + 0.001);
        struct timespec ts;
        ts.tv_sec = (time_t)wait;
        ts.tv_nsec = (long)((wait - (double)ts.tv_sec) * 1e9);
        (void)sigtimedwait(&chld, NULL, &ts);

        int ws = 0;
        pid_t pid;
        while ((pid = waitpid(-1, &ws, WNOHANG)) > 0)
            for (int k = 0; k < b->jobs; k++)
                if (b->slots[k].pid == pid) {
                    finish_run(b, &b->slots[k], ws);
                    running--;
                    dirty = 1;
                    break;
                }
        now = now_s();
        for (int k = 0; b->a.timeout > 0 && k < b->jobs; k++) {
            w = &b->slots[k];
            if (w->pid > 0 && !w->timed_out && now - w->started > b->a.timeout) {
                kill(w->pid, SIGKILL);
                w->timed_out = 1;
            }
        }
    }
    clear_progress(b);
    return sw;
}

/* ---------------------------------------------------------------------- main ---- */

static void list_runs(const batch *b)
{
    for (size_t i = 0; i < b->plan.nruns; i++) {
        const hl_plan_run *r = &b->plan.runs[i];
        const hl_run_outcome *o = &b->outs[i];
        printf("%s\t%s", r->name,
               o->state == HL_RUN_OK       ? "done"
               : o->state == HL_RUN_FAILED ? "failed"
                                           : "to-do");
        for (size_t k = 0; k < r->nsets; k++)
            printf("\t%s=%s", r->sets[k].name, r->sets[k].value);
        putchar('\n');
    }
}

static void batch_free(batch *b)
{
    for (size_t i = 0; b->outs && i < b->plan.nruns; i++)
        hl_run_outcome_clear(&b->outs[i]);
    free(b->outs);
    for (size_t i = 0; i < b->nlogs; i++)
        free(b->logs[i]);
    free(b->logs);
    free(b->keys);
    free(b->slots);
    free(b->out_dir);
    free(b->state_dir);
    free(b->summary_path);
    hl_plan_free(&b->plan);
    if (b->reg)
        hl_registry_destroy(b->reg);
    if (b->lock_fd >= 0)
        close(b->lock_fd);
    memset(b, 0, sizeof *b);
    b->lock_fd = -1;
}

/* Read the base model's bytes and compute every run's key. */
static hl_status make_keys(batch *b, hl_diag *d)
{
    size_t n = 0;
    char *buf = hl_plan_read_file(b->plan.model, BATCH_MAX_MODEL_BYTES, &n);
    if (!buf)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(b->plan.path, 0),
                             "cannot read the model '%s': %s", b->plan.model, strerror(errno));
    size_t np = hl_cli_nplugins();
    const char **plugins = calloc(np + 1, sizeof *plugins);
    if (!plugins) {
        free(buf);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    for (size_t i = 0; i < np; i++)
        plugins[i] = hl_cli_plugin(i);
    uint64_t base = hl_batch_base_key(&b->plan, buf, n, (const char *const *)b->logs,
                                      b->nlogs, plugins, np);
    free(plugins);
    free(buf);
    for (size_t i = 0; i < b->plan.nruns; i++)
        hl_batch_run_key(&b->plan, i, base, b->keys[i]);
    return HL_OK;
}

static hl_status setup(batch *b, hl_diag *d)
{
    hl_status s = hl_plan_read_with_limits(b->a.plan, hl_cli_limits(), &b->plan, d);
    if (s != HL_OK)
        return s;
    size_t n = b->plan.nruns;
    b->keys = calloc(n, sizeof *b->keys);
    b->outs = calloc(n, sizeof *b->outs);
    b->out_dir = b->a.out ? strdup(b->a.out) : default_out_dir(b->a.plan);
    b->state_dir = b->out_dir ? join(b->out_dir, HL_BATCH_STATE_DIR, "") : NULL;
    b->summary_path = b->out_dir ? join(b->out_dir, "summary", ".json") : NULL;
    if (!b->keys || !b->outs || !b->state_dir ||
        !b->summary_path)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    s = hl_cli_registry(&b->reg, d);
    if (s == HL_OK)
        s = prepare_logs(b, d);
    if (s == HL_OK)
        s = check_runs(b, d);
    if (s == HL_OK)
        s = make_keys(b, d);
    return s;
}

int hl_cmd_batch(int argc, char **argv)
{
    batch b;
    memset(&b, 0, sizeof b);
    b.lock_fd = -1;
    int code = HL_EXIT_FAILED;
    if (!parse_args(argc, argv, &b.a, &code))
        return code;
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite batch: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    b.t0 = now_s();
    hl_status s = setup(&b, d);
    if (s == HL_OK && !b.a.list)
        s = open_output(&b, d);
    if (s != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = hl_status_exit_code(s);
        if (code == HL_EXIT_OK)
            code = HL_EXIT_FAILED;
        goto done;
    }
    /* Warnings and notes of the checks (no errors: those stopped above). */
    hl_cli_print_diag(d, stderr);
    hl_diag_clear(d);
    reuse_records(&b);
    if (b.a.list) {
        list_runs(&b);
        code = fflush(stdout) == 0 ? HL_EXIT_OK : HL_EXIT_INPUT;
        goto done;
    }

    size_t reused = 0;
    for (size_t i = 0; i < b.plan.nruns; i++) {
        reused += b.outs[i].reused;
        b.ndone += b.outs[i].reused;
        if (b.outs[i].reused && b.outs[i].state == HL_RUN_FAILED) {
            b.nfailed++;
            fprintf(stderr,
                    "hoplite batch: run '%s' failed in an earlier batch (kept; "
                    "--redo-failed runs it again): %s\n",
                    b.plan.runs[i].name, b.outs[i].message ? b.outs[i].message : "");
        }
    }
    b.jobs = b.a.has_jobs ? (int)b.a.jobs : default_jobs();
    if ((size_t)b.jobs > b.plan.nruns - reused)
        b.jobs = b.plan.nruns - reused > 0 ? (int)(b.plan.nruns - reused) : 1;
    b.slots = calloc((size_t)b.jobs, sizeof *b.slots);
    if (!b.slots) {
        fputs("hoplite batch: out of memory\n", stderr);
        code = HL_EXIT_FAILED;
        goto done;
    }
    b.parent = getpid();
    b.tty = isatty(STDERR_FILENO);
    sigset_t chld;
    sigemptyset(&chld);
    sigaddset(&chld, SIGCHLD);
    /* SIGCHLD must not be ignored (children would be reaped by the kernel, unseen). */
    signal(SIGCHLD, SIG_DFL);
    sigprocmask(SIG_BLOCK, &chld, &b.old_mask);
    s = write_summary(&b, 0, d);
    if (s == HL_OK)
        s = schedule(&b, d);
    sigprocmask(SIG_SETMASK, &b.old_mask, NULL);

    size_t passed = 0, failed = 0;
    for (size_t i = 0; i < b.plan.nruns; i++) {
        passed += b.outs[i].state == HL_RUN_OK;
        failed += b.outs[i].state == HL_RUN_FAILED;
    }
    hl_cli_print_diag(d, stderr);
    fprintf(stderr, "hoplite batch: %zu runs: %zu passed, %zu failed (%zu done before); "
            "summary in %s\n", b.plan.nruns, passed, failed, reused, b.summary_path);
    if (s != HL_OK)
        code = HL_EXIT_INPUT;
    else
        code = failed > 0 || passed != b.plan.nruns ? HL_EXIT_FAILED : HL_EXIT_OK;
done:
    batch_free(&b);
    hl_diag_destroy(d);
    return code;
}
