/* hoplite batch — many runs of one model from a plan, in parallel worker processes,
 * resumable (docs/batch.md). The engine is the library's (hoplite/batch.h): this command
 * parses the options, shows progress and failures, and prints the outcome. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/batch.h>

#include <hoplite/results.h>

#include "cli.h"

typedef struct batch_args {
    hl_cli_list pos; /* PLAN.json */
    const char *out; /* -o DIR */
    long jobs;
    double timeout;  /* s, per run; 0 = none */
    int redo_failed, list;
    const char *format; /* --format json|csv|mat */
} batch_args;

#define F(x) offsetof(batch_args, x)
static const hl_cli_opt batch_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "DIR", "output folder (default: next to the plan, PLAN-results/)",
     F(out), HL_NOFIELD, 0, 0, HL_OPT_NONEMPTY, NULL, "a folder (empty)", NULL, NULL},
    {"--jobs", "-j", HL_OPT_LONG, "N", "worker processes at a time (default: one per core)",
     F(jobs), HL_NOFIELD, 1, 1024, 0, "expected a whole number from 1 to 1024", NULL, NULL,
     NULL},
    {"--timeout", NULL, HL_OPT_DOUBLE, "S",
     "stop a run that takes longer than S seconds (wall clock)\n"
     "and record it as failed; it is done again next time",
     F(timeout), HL_NOFIELD, 0, HUGE_VAL, HL_OPT_ABOVE_MIN, "expected seconds > 0", NULL, NULL,
     NULL},
    {"--format", NULL, HL_OPT_STRING, "F",
     "each run's results as json (the default), csv or mat\n"
     "(NAME.json, NAME.csv or NAME.mat)",
     F(format), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--redo-failed", NULL, HL_OPT_FLAG, NULL,
     "do again the runs recorded as failed (default: keep them)", F(redo_failed), HL_NOFIELD, 0,
     0, 0, NULL, NULL, NULL, NULL},
    {"--list", NULL, HL_OPT_FLAG, NULL,
     "check the plan and list its runs (done or to do); run nothing", F(list), HL_NOFIELD, 0, 0,
     0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F

/* The progress line: on a terminal, runs done and failed, runs per second, time left. */
typedef struct batch_view {
    int tty;
    int shown; /* the progress line is on screen */
} batch_view;

static void clear_line(batch_view *v)
{
    if (v->shown) {
        fprintf(stderr, "\r%78s\r", "");
        v->shown = 0;
    }
}

static void on_progress(void *ctx, const hl_batch_progress *p)
{
    batch_view *v = ctx;
    if (!v->tty)
        return;
    double rate = p->wall > 0 ? (double)p->finished / p->wall : 0.0;
    char left[32] = "...";
    if (rate > 0) {
        double t = (double)(p->total - p->done) / rate;
        if (t < 120)
            snprintf(left, sizeof left, "%.0f s", t);
        else
            snprintf(left, sizeof left, "%.0f min", t / 60);
    }
    fprintf(stderr, "\r  %zu/%zu done  %zu failed  %.3g runs/s  %s left   ", p->done, p->total,
            p->failed, rate, left);
    v->shown = 1;
}

static void on_failed(void *ctx, const char *run, const char *message, int earlier)
{
    clear_line(ctx);
    if (earlier)
        fprintf(stderr,
                "hoplite batch: run '%s' failed in an earlier batch (kept; --redo-failed runs "
                "it again): %s\n",
                run, message ? message : "");
    else
        fprintf(stderr, "hoplite batch: run '%s' failed: %s\n", run,
                message ? message : "(no message)");
}

static void list_runs(const hl_batch *b)
{
    const hl_plan *plan = hl_batch_plan(b);
    for (size_t i = 0; i < plan->nruns; i++) {
        const hl_plan_run *r = &plan->runs[i];
        const hl_run_outcome *o = hl_batch_outcome(b, i);
        printf("%s\t%s", r->name,
               o->state == HL_RUN_OK       ? "done"
               : o->state == HL_RUN_FAILED ? "failed"
                                           : "to-do");
        for (size_t k = 0; k < r->nsets; k++)
            printf("\t%s=%s", r->sets[k].name, r->sets[k].value);
        putchar('\n');
    }
}

static int batch(const hl_cli *cli, void *vargs)
{
    const batch_args *a = vargs;
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite batch: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    batch_view view = {isatty(STDERR_FILENO), 0};
    hl_batch_opts o;
    memset(&o, 0, sizeof o);
    o.plan = a->pos.v[0];
    o.out_dir = a->out;
    o.jobs = (int)a->jobs;
    o.timeout = a->timeout;
    o.redo_failed = a->redo_failed;
    if (a->format) {
        o.format = strcmp(a->format, "json") == 0  ? HL_RESULTS_JSON
                   : strcmp(a->format, "csv") == 0 ? HL_RESULTS_CSV
                   : strcmp(a->format, "mat") == 0 ? HL_RESULTS_MAT
                                                   : -1;
        if (o.format < 0) {
            hl_diag_destroy(d);
            return hl_cli_usage_error("batch", "--format: expected json, csv or mat, not '%s'",
                                      a->format);
        }
    }
    o.limits = cli->limits;
    o.plugins = cli->plugins;
    o.nplugins = cli->nplugins;
    o.trust = cli->trust;
    o.ctx = &view;
    o.on_failed = on_failed;
    o.on_progress = on_progress;
    hl_batch *b = NULL;
    hl_status s = hl_batch_open(&o, &b, d);
    /* the checks' warnings and notes, or every problem found */
    hl_cli_print_diag(d, stderr);
    hl_diag_clear(d);
    int code;
    if (s != HL_OK) {
        code = hl_cli_exit_code(s);
    } else if (a->list) {
        hl_batch_reuse(b);
        list_runs(b);
        code = fflush(stdout) == 0 ? HL_EXIT_OK : HL_EXIT_INPUT;
    } else {
        s = hl_batch_execute(b, d);
        clear_line(&view);
        hl_cli_print_diag(d, stderr);
        const hl_plan *plan = hl_batch_plan(b);
        size_t passed = 0, failed = 0, reused = 0;
        for (size_t i = 0; i < plan->nruns; i++) {
            const hl_run_outcome *r = hl_batch_outcome(b, i);
            passed += r->state == HL_RUN_OK;
            failed += r->state == HL_RUN_FAILED;
            reused += r->reused;
        }
        if (s == HL_OK || passed + failed > 0)
            fprintf(stderr,
                    "hoplite batch: %zu runs: %zu passed, %zu failed (%zu done before); "
                    "summary in %s\n",
                    plan->nruns, passed, failed, reused, hl_batch_summary_path(b));
        if (s != HL_OK)
            code = hl_cli_exit_code(s);
        else
            code = failed > 0 || passed != plan->nruns ? HL_EXIT_FAILED : HL_EXIT_OK;
    }
    hl_batch_close(b);
    hl_diag_destroy(d);
    return code;
}

const hl_cli_cmd hl_cmd_batch = {
    "batch",
    "PLAN.json [options]",
    "run many variants and sweeps of a model in parallel, resumable",
    "Run every run of a batch plan (docs/batch.md): explicit variants and sweeps\n"
    "(grid, Latin hypercube, uniform random) of one base model, in parallel worker\n"
    "processes. The whole plan is checked before the first run. Each run writes its\n"
    "results to DIR/NAME.json; DIR/summary.json lists every run with its overrides,\n"
    "status, message, wall time and metrics, and is rewritten as runs complete.\n"
    "Running the same plan again skips the runs already done (same model, settings\n"
    "and overrides) and does the others, so an interrupted batch loses nothing.\n"
    "A failed run is recorded with its message and does not stop the batch.",
    batch_opts,
    1,
    1,
    offsetof(batch_args, pos),
    "missing PLAN (a batch plan, .json)",
    "On a terminal a progress line shows runs done and failed, runs per second and\n"
    "the time left. Exit code 1 when any run of the plan failed, 0 when all passed.",
    sizeof(batch_args),
    NULL,
    batch,
};
