/* hoplite validate — run a Hopsan validation configuration (.hvc) and compare the results
 * with its reference data the way Hopsan's validator does (hoplite/hvc.h: the case reader
 * and the comparison; TLM_NOTES "How Hopsan checks a validation case"; docs/import.md).
 *
 * The run is made three times (1 thread, 1 thread again, exactly 2 threads) and the three
 * must give bit-identical logged values: hoplite is deterministic, so any difference is a
 * defect.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include <hoplite/alloc.h>
#include <hoplite/hmf.h>
#include <hoplite/hvc.h>

#include "cli.h"

/* Runs for the consistency check: thread counts. */
static const int RUN_THREADS[] = {1, 1, 2};
#define NRUNS 3

typedef struct validate_args {
    hl_cli_list pos; /* CASE.hvc */
    int json;
} validate_args;

static const hl_cli_opt validate_opts[] = {
    {"--json", NULL, HL_OPT_FLAG, NULL, "print a machine-readable report to standard output",
     offsetof(validate_args, json), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};

/* One run's logged results, copied out of the model. */
typedef struct run_out {
    int threads_used;
    int complete;
    double stopped_at; /* s, the time reached */
    double wall;
    size_t n;
    double *t;
    double **y; /* [nvars][n] */
} run_out;

static void run_out_free(run_out *r, size_t nvars)
{
    free(r->t);
    if (r->y)
        for (size_t i = 0; i < nvars; i++)
            free(r->y[i]);
    free(r->y);
}

/* One run with `threads` threads (exactly), logging the case's variables: names[i] is the
 * hoplite name of variable i (found by the first run from the import's side table). */
static hl_status do_run(const hl_hvc *c, hl_job *job, int threads, char **names,
                        run_out *out, hl_diag *d)
{
    memset(out, 0, sizeof *out);
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    int resolve = names[0] == NULL; /* the first run */
    hl_status s = hl_job_load(job, NULL, 0, d, &m, resolve ? &info : NULL);
    for (size_t i = 0; s == HL_OK && resolve && i < c->nvars; i++) {
        const char *hopsan = c->vars[i].hopsan;
        if (info)
            s = hl_hmf_resolve(info, hopsan, &names[i], d);
        else
            s = (names[i] = hl_strdup(hopsan)) ? HL_OK : HL_ERR_NOMEM;
        if (s != HL_OK)
            hl_diag_error(d, s, hl_where_file(c->path, 0),
                          "variable '%s' does not name a variable of the model", hopsan);
    }
    if (s == HL_OK)
        hl_model_clear_logs(m);
    for (size_t i = 0; i < c->nvars && s == HL_OK; i++) {
        hl_where w = hl_where_file(c->path, 0);
        w.variable = names[i];
        s = hl_def_add_log(m, names[i], w);
    }
    hl_run_opts opts = hl_job_run_opts(job);
    opts.threads = threads;
    opts.exact_threads = 1;
    if (s == HL_OK)
        s = hl_model_init(m, &opts);
    if (s != HL_OK)
        goto done;
    hl_status srun = hl_job_run(m, NULL, NULL);
    out->complete = hl_model_complete(m) && srun == HL_OK;
    out->stopped_at = hl_model_time(m);
    out->threads_used = hl_model_threads_used(m);
    out->wall = hl_model_wall_seconds(m);
    out->n = hl_results_nsamples(m);
    out->t = malloc((out->n ? out->n : 1) * sizeof *out->t);
    out->y = calloc(c->nvars, sizeof *out->y);
    if (!out->t || !out->y) {
        s = HL_ERR_NOMEM;
        goto done;
    }
    memcpy(out->t, hl_results_time(m), out->n * sizeof *out->t);
    for (size_t i = 0; i < c->nvars; i++) {
        long k = hl_results_find(m, names[i]);
        out->y[i] = malloc((out->n ? out->n : 1) * sizeof **out->y);
        if (!out->y[i] || k < 0) {
            s = k < 0 ? hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(), "'%s' was not logged",
                                      names[i])
                      : HL_ERR_NOMEM;
            goto done;
        }
        memcpy(out->y[i], hl_results_values(m, (size_t)k), out->n * sizeof **out->y);
    }
done:
    hl_hmf_info_free(info);
    if (m)
        hl_model_destroy(m);
    return s;
}

/* Whether two runs logged bit-identical times and values; first difference in *where_t. */
static int identical(const run_out *a, const run_out *b, size_t nvars, double *where_t,
                     size_t *which)
{
    if (a->n != b->n) {
        *where_t = NAN;
        *which = SIZE_MAX;
        return 0;
    }
    for (size_t k = 0; k < a->n; k++)
        if (memcmp(&a->t[k], &b->t[k], sizeof(double)) != 0) {
            *where_t = a->t[k];
            *which = SIZE_MAX;
            return 0;
        }
    for (size_t i = 0; i < nvars; i++)
        for (size_t k = 0; k < a->n; k++)
            if (memcmp(&a->y[i][k], &b->y[i][k], sizeof(double)) != 0) {
                *where_t = a->t[k];
                *which = i;
                return 0;
            }
    return 1;
}

static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static int validate(const hl_cli *cli, void *vargs)
{
    const validate_args *a = vargs;
    const char *hvc = a->pos.v[0];
    int json = a->json;
    hl_hvc c;
    memset(&c, 0, sizeof c);
    hl_diag *d = hl_diag_create();
    hl_job *job = NULL;
    char **names = NULL;
    hl_hvc_result *res = NULL;
    run_out runs[NRUNS];
    memset(runs, 0, sizeof runs);
    int code = HL_EXIT_FAILED;
    if (!d) {
        fputs("hoplite validate: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_status s = hl_hvc_read(hvc, &cli->limits, &c, d);
    if (s == HL_OK)
        s = hl_hvc_read_refs(&c, &cli->limits, d);
    if (s == HL_OK) {
        names = calloc(c.nvars + 1, sizeof *names);
        res = calloc(c.nvars + 1, sizeof *res);
        if (!names || !res)
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    if (s == HL_OK) {
        hl_job_opts o = hl_cli_job_opts(cli, c.model);
        s = hl_job_create(&o, d, &job);
    }
    /* the repeats' messages are run 1's again (their results are checked to be identical):
     * kept only when a repeat fails */
    for (int r = 0; r < NRUNS && s == HL_OK; r++) {
        hl_diag *dr = r == 0 ? d : hl_diag_create();
        s = dr ? do_run(&c, job, RUN_THREADS[r], names, &runs[r], dr)
               : hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
        if (dr && dr != d) {
            if (s != HL_OK && hl_diag_append(d, dr) != HL_OK)
                s = HL_ERR_NOMEM;
            hl_diag_destroy(dr);
        }
    }
    if (s != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = hl_cli_exit_code(s);
        goto out;
    }
    int all = 1;
    for (size_t i = 0; i < c.nvars && s == HL_OK; i++) {
        s = hl_hvc_compare(&c, i, runs[0].t, runs[0].y[i], runs[0].n, &res[i], d);
        all &= res[i].pass;
    }
    if (s != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = hl_status_exit_code(s);
        goto out;
    }
    int complete = 1, consistent = 1;
    double diff_t = NAN;
    size_t diff_var = SIZE_MAX;
    int diff_run = -1;
    for (int r = 0; r < NRUNS; r++)
        complete &= runs[r].complete;
    for (int r = 1; r < NRUNS && consistent; r++)
        if (!identical(&runs[0], &runs[r], c.nvars, &diff_t, &diff_var)) {
            consistent = 0;
            diff_run = r;
        }
    /* A variable compared over part of the run only does not pass. */
    if (!complete)
        for (size_t i = 0; i < c.nvars; i++)
            res[i].pass = 0;
    int pass = all && complete && consistent;

    if (json) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "format", "hoplite-validation");
        cJSON_AddNumberToObject(o, "version", 1);
        cJSON_AddStringToObject(o, "case", hvc);
        cJSON_AddStringToObject(o, "hvcversion", c.version);
        cJSON_AddStringToObject(o, "model", c.model);
        cJSON_AddBoolToObject(o, "pass", pass);
        cJSON_AddBoolToObject(o, "complete", complete);
        cJSON_AddItemToObject(o, "stopped_at", complete ? cJSON_CreateNull()
                                                        : num(runs[0].stopped_at));
        cJSON_AddBoolToObject(o, "consistent", consistent);
        cJSON *ra = cJSON_AddArrayToObject(o, "runs");
        for (int r = 0; r < NRUNS; r++) {
            cJSON *ro = cJSON_CreateObject();
            cJSON_AddNumberToObject(ro, "threads", runs[r].threads_used);
            cJSON_AddNumberToObject(ro, "samples", (double)runs[r].n);
            cJSON_AddBoolToObject(ro, "complete", runs[r].complete);
            cJSON_AddItemToObject(ro, "wall_s", num(runs[r].wall));
            cJSON_AddItemToArray(ra, ro);
        }
        cJSON *va = cJSON_AddArrayToObject(o, "variables");
        for (size_t i = 0; i < c.nvars; i++) {
            const hl_hvc_var *cv = &c.vars[i];
            const hl_hvc_result *v = &res[i];
            cJSON *vo = cJSON_CreateObject();
            cJSON_AddStringToObject(vo, "name", cv->hopsan);
            cJSON_AddStringToObject(vo, "hoplite", names[i]);
            cJSON_AddBoolToObject(vo, "pass", v->pass);
            cJSON_AddNumberToObject(vo, "tolerance", cv->tol);
            cJSON_AddNumberToObject(vo, "samples", (double)runs[0].n);
            cJSON_AddNumberToObject(vo, "compared", (double)v->compared);
            cJSON_AddNumberToObject(vo, "failures", (double)v->failures);
            cJSON_AddNumberToObject(vo, "nonfinite", (double)v->nonfinite);
            cJSON_AddItemToObject(vo, "first_failure_time", num(v->first_fail_t));
            cJSON *w = cJSON_CreateObject();
            int has = v->worst_err >= 0.0;
            cJSON_AddItemToObject(w, "time", has ? num(v->worst_t) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "value", has ? num(v->worst_sim) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "reference", has ? num(v->worst_ref) : cJSON_CreateNull());
            cJSON_AddItemToObject(w, "rel_error", has ? num(v->worst_err) : cJSON_CreateNull());
            cJSON_AddItemToObject(vo, "worst", w);
            cJSON_AddItemToArray(va, vo);
        }
        char *text = cJSON_PrintUnformatted(o);
        if (text) {
            puts(text);
            free(text);
        }
        cJSON_Delete(o);
    } else {
        printf("case     %s (hvc %s)\nmodel    %s\n", hvc, c.version, c.model);
        printf("runs     %d: threads", NRUNS);
        for (int r = 0; r < NRUNS; r++)
            printf(" %d", runs[r].threads_used);
        printf(", %zu samples each, %s\n", runs[0].n,
               consistent ? "identical results" : "RESULTS DIFFER");
        if (!complete)
            printf("INCOMPLETE: the run stopped at t = %.9g s\n", runs[0].stopped_at);
        for (size_t i = 0; i < c.nvars; i++) {
            const hl_hvc_var *cv = &c.vars[i];
            const hl_hvc_result *v = &res[i];
            printf("%s  %s (%s): ", v->pass ? "PASS" : "FAIL", cv->hopsan, names[i]);
            if (v->worst_err < 0.0)
                printf("no sample compared (reference below 1e-10 throughout)\n");
            else
                printf("worst |1 - sim/ref| = %.3g at t = %.6g s (sim %.9g, ref %.9g), "
                       "tolerance %g, %zu of %zu samples fail\n",
                       v->worst_err, v->worst_t, v->worst_sim, v->worst_ref, cv->tol,
                       v->failures, v->compared + v->nonfinite);
        }
    }
    if (!complete)
        hl_diag_error(d, HL_ERR_NUMERIC, hl_where_file(hvc, 0),
                      "a run stopped before the stop time");
    if (!consistent) {
        if (diff_var == SIZE_MAX)
            hl_diag_error(d, HL_ERR_INTERNAL, hl_where_file(hvc, 0),
                          "run %d (%d threads) logged other times than run 1", diff_run + 1,
                          RUN_THREADS[diff_run]);
        else
            hl_diag_error(d, HL_ERR_INTERNAL, hl_where_file(hvc, 0),
                          "run %d (%d threads) differs from run 1 in '%s' at t = %g s",
                          diff_run + 1, RUN_THREADS[diff_run], names[diff_var],
                          diff_t);
    }
    hl_cli_print_diag(d, stderr);
    fprintf(stderr, "%s: %s\n", hvc, pass ? "PASS" : "FAIL");
    code = pass ? HL_EXIT_OK : HL_EXIT_FAILED;
out:
    for (int r = 0; r < NRUNS; r++)
        run_out_free(&runs[r], c.nvars);
    for (size_t i = 0; names && i < c.nvars; i++)
        free(names[i]);
    free(names);
    free(res);
    hl_job_destroy(job);
    hl_hvc_free(&c);
    hl_diag_destroy(d);
    return code;
}

const hl_cli_cmd hl_cmd_validate = {
    "validate",
    "CASE.hvc [--json]",
    "run a Hopsan validation case (.hvc) and compare with its reference",
    "Run a Hopsan validation configuration (hvc version 0.1 or 0.2): import its\n"
    "model, run it with the model's own settings, and compare each listed variable\n"
    "with the reference data as Hopsan does: the reference is interpolated at\n"
    "every logged sample and a sample fails when |1 - sim/ref| exceeds the\n"
    "variable's tolerance (default 0.01); samples with |ref| < 1e-10 are skipped.\n"
    "A NaN or Inf fails. The run is repeated (1 thread twice, then exactly 2\n"
    "threads) and the results must be identical. For each variable the worst\n"
    "sample (time, value, reference, relative error) is reported.",
    validate_opts,
    1,
    1,
    offsetof(validate_args, pos),
    "missing CASE.hvc (a Hopsan validation configuration)",
    "Exit code 0 only when every variable passes and the runs agree.",
    sizeof(validate_args),
    NULL,
    validate,
};
