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
    int shard, nshards; /* --shard K/N */
    const char *merge;  /* --merge DIR */
    int slurm;          /* --slurm: print an sbatch array script */
    long shards;        /* --shards N of the script */
} batch_args;

/* --shard K/N */
static int take_shard(void *args, const hl_cli_opt *o, const char *value, const char *cmd)
{
    batch_args *a = args;
    int k = 0, n = 0, used = 0;
    if (sscanf(value, "%d/%d%n", &k, &n, &used) != 2 || value[used] != '\0' || n < 1 ||
        n > 100000 || k < 1 || k > n)
        return hl_cli_usage_error(cmd, "%s '%s': expected K/N, a shard K from 1 to N "
                                       "(N up to 100000)",
                                  o->name, value),
               0;
    a->shard = k;
    a->nshards = n;
    return 1;
}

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
    {"--shard", NULL, HL_OPT_CUSTOM, "K/N",
     "do only shard K of N: the runs i (plan order, from 0) with\n"
     "i mod N = K-1; writes DIR/summary-K-of-N.json",
     0, HL_NOFIELD, 0, 0, 0, NULL, "K/N (a shard K from 1 to N)", take_shard, NULL},
    {"--merge", NULL, HL_OPT_STRING, "DIR",
     "join the shard summaries of DIR into DIR/summary.json (no PLAN)", F(merge), HL_NOFIELD,
     0, 0, HL_OPT_NONEMPTY, NULL, "a folder (empty)", NULL, NULL},
    {"--slurm", NULL, HL_OPT_FLAG, NULL,
     "print a Slurm sbatch script: an array job of the shards\n"
     "(--shards N), each running --shard K/N; run nothing",
     F(slurm), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--shards", NULL, HL_OPT_LONG, "N",
     "--slurm: the number of shards (default: one per 100 runs)", F(shards), HL_NOFIELD, 1,
     100000, 0, "expected a whole number from 1 to 100000", NULL, NULL, NULL},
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
        if (!hl_batch_owns(b, i))
            continue;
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

/* A word for the shell, in single quotes. */
static void put_quoted(const char *s)
{
    putchar('\'');
    for (; *s; s++)
        if (*s == '\'')
            fputs("'\\''", stdout);
        else
            putchar(*s);
    putchar('\'');
}

/* An absolute path for the script: realpath of what exists, else the working folder and p. */
static char *absolute(const char *p)
{
    char *r = realpath(p, NULL);
    if (r || p[0] == '/')
        return r ? r : strdup(p);
    char *cwd = getcwd(NULL, 0);
    size_t n = (cwd ? strlen(cwd) : 0) + strlen(p) + 2;
    r = cwd ? malloc(n) : NULL;
    if (r)
        snprintf(r, n, "%s/%s", cwd, p);
    free(cwd);
    return r;
}

/* --slurm: an sbatch script of an array job, task K running shard K of N; the merge runs
 * after the array (a job of its own, --dependency=afterany). */
static int print_slurm(const hl_cli *cli, const batch_args *a, const hl_batch *b)
{
    const hl_plan *plan = hl_batch_plan(b);
    long n = a->shards > 0 ? a->shards : (long)((plan->nruns + 99) / 100);
    if (n > (long)plan->nruns)
        n = (long)plan->nruns;
    if (n < 1)
        n = 1;
    char *exe = realpath("/proc/self/exe", NULL);
    char *planp = absolute(plan->path), *out = absolute(hl_batch_out_dir(b));
    if (!exe || !planp || !out) {
        free(exe);
        free(planp);
        free(out);
        fputs("hoplite batch: cannot make the paths of the script absolute\n", stderr);
        return HL_EXIT_INPUT;
    }
    printf("#!/bin/sh\n"
           "# hoplite batch of %s as a Slurm array job: %zu runs in %ld shards.\n"
           "#   sbatch THIS_SCRIPT                      runs the shards (array tasks 1-%ld)\n"
           "#   sbatch --dependency=afterany:JOBID --wrap \"%s batch --merge %s\"\n"
           "# then joins their summaries into summary.json (or run that line by hand).\n"
           "# A shard exits 1 when one of its runs failed; submitting again redoes only\n"
           "# what is not done.\n",
           plan->path, plan->nruns, n, n, exe, out);
    printf("#SBATCH --job-name=hoplite-batch\n#SBATCH --array=1-%ld\n", n);
    printf("#SBATCH --cpus-per-task=%ld\n", a->jobs > 0 ? a->jobs : 1);
    printf("#SBATCH --output=hoplite-batch-%%A_%%a.out\n");
    fputs("exec ", stdout);
    put_quoted(exe);
    fputs(" batch ", stdout);
    put_quoted(planp);
    fputs(" -o ", stdout);
    put_quoted(out);
    printf(" --shard \"$SLURM_ARRAY_TASK_ID/%ld\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\"", n);
    if (a->timeout > 0)
        printf(" --timeout %.17g", a->timeout);
    if (a->redo_failed)
        fputs(" --redo-failed", stdout);
    if (a->format)
        printf(" --format %s", a->format);
    for (size_t k = 0; k < cli->nplugins; k++) {
        char *pl = absolute(cli->plugins[k]);
        fputs(" --plugin ", stdout);
        put_quoted(pl ? pl : cli->plugins[k]);
        free(pl);
    }
    putchar('\n');
    free(exe);
    free(planp);
    free(out);
    return fflush(stdout) == 0 ? HL_EXIT_OK : HL_EXIT_INPUT;
}

static int merge(const hl_cli *cli, const batch_args *a)
{
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite batch: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    int n = 0;
    hl_status s = hl_batch_merge(a->merge, &cli->limits, &n, d);
    hl_cli_print_diag(d, stderr);
    hl_diag_destroy(d);
    if (s != HL_OK)
        return hl_cli_exit_code(s);
    fprintf(stderr, "hoplite batch: %d shards merged into %s/summary.json\n", n, a->merge);
    return HL_EXIT_OK;
}

static int batch(const hl_cli *cli, void *vargs)
{
    const batch_args *a = vargs;
    if (a->merge) {
        if (a->pos.n > 0 || a->shard || a->slurm || a->list || a->out)
            return hl_cli_usage_error("batch", "--merge DIR takes no PLAN, -o, --shard, "
                                               "--slurm or --list");
        return merge(cli, a);
    }
    if (a->pos.n == 0)
        return hl_cli_usage_error("batch", "missing PLAN (a batch plan, .json)");
    if (a->slurm && a->shard)
        return hl_cli_usage_error("batch", "--slurm writes the shards' --shard itself");
    if (a->shards && !a->slurm)
        return hl_cli_usage_error("batch", "--shards N is for --slurm (a shard: --shard K/N)");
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
    o.shard = a->shard;
    o.nshards = a->nshards;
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
    } else if (a->slurm) {
        code = print_slurm(cli, a, b);
    } else if (a->list) {
        hl_batch_reuse(b);
        list_runs(b);
        code = fflush(stdout) == 0 ? HL_EXIT_OK : HL_EXIT_INPUT;
    } else {
        s = hl_batch_execute(b, d);
        clear_line(&view);
        hl_cli_print_diag(d, stderr);
        const hl_plan *plan = hl_batch_plan(b);
        size_t passed = 0, failed = 0, reused = 0, mine = 0;
        for (size_t i = 0; i < plan->nruns; i++) {
            if (!hl_batch_owns(b, i))
                continue;
            mine++;
            const hl_run_outcome *r = hl_batch_outcome(b, i);
            passed += r->state == HL_RUN_OK;
            failed += r->state == HL_RUN_FAILED;
            reused += r->reused;
        }
        if (hl_batch_lost_count(b) > 0) {
            fprintf(stderr, "hoplite batch: %zu runs were lost by an earlier batch (under way "
                            "when it was killed), done again:",
                    hl_batch_lost_count(b));
            for (size_t i = 0; i < plan->nruns; i++)
                if (hl_batch_was_lost(b, i))
                    fprintf(stderr, " %s", plan->runs[i].name);
            fputc('\n', stderr);
        }
        if (s == HL_OK || passed + failed > 0)
            fprintf(stderr,
                    "hoplite batch: %zu runs: %zu passed, %zu failed (%zu done before); "
                    "summary in %s\n",
                    mine, passed, failed, reused, hl_batch_summary_path(b));
        if (s == HL_OK && hl_batch_sensitivity_path(b))
            fprintf(stderr, "hoplite batch: sensitivity indices in %s\n",
                    hl_batch_sensitivity_path(b));
        if (s != HL_OK)
            code = hl_cli_exit_code(s);
        else
            code = failed > 0 || passed != mine ? HL_EXIT_FAILED : HL_EXIT_OK;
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
    "A failed run is recorded with its message and does not stop the batch.\n"
    "On many machines: --shard K/N does one share of the runs (shards may run at\n"
    "once on one output folder), --slurm prints a Slurm array script of the shards,\n"
    "and 'hoplite batch --merge DIR' joins their summaries into DIR/summary.json.",
    batch_opts,
    0, /* PLAN, but none with --merge */
    1,
    offsetof(batch_args, pos),
    "missing PLAN (a batch plan, .json)",
    "On a terminal a progress line shows runs done and failed, runs per second and\n"
    "the time left. Exit code 1 when any run of the plan failed, 0 when all passed.",
    sizeof(batch_args),
    NULL,
    batch,
};
