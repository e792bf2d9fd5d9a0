/* hoplite diagnose — find where model and measurement disagree, name the missing effect
 * from the catalogue, add it, show the gap shrink (docs/effects.md, docs/cli.md). The
 * diagnosis is the library's (hoplite/diagnose.h); its figures are drawn by the drawing
 * library. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/diagnose.h>
#include <hoplite/draw_api.h>

#include "cli.h"

typedef struct diagnose_args {
    hl_cli_list pos; /* MODEL DATA */
    const char *out, *map, *effect, *compare;
    hl_cli_list sets;
    long jobs, seed, budget, starts, fit, rounds;
    double max_delay, tolerance;
    int no_holdout, quiet;
} diagnose_args;

static int check_compare(void *args, const hl_cli_opt *o, const char *v, const char *cmd)
{
    (void)args;
    (void)o;
    if (strcmp(v, "auto") != 0 && strcmp(v, "samples") != 0 && strcmp(v, "features") != 0) {
        hl_cli_usage_error(cmd, "--compare needs auto, samples or features");
        return 0;
    }
    return 1;
}

#define F(x) offsetof(diagnose_args, x)
#define COUNT(opt, field, lo, hi, meta, help)                                                \
    {opt, NULL, HL_OPT_LONG, meta, help, F(field), HL_NOFIELD, lo, hi, 0, NULL, NULL, NULL,     \
     NULL}
static const hl_cli_opt diagnose_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FOLDER", "report folder (created if missing); required", F(out),
     HL_NOFIELD, 0, 0, 0, NULL, "a folder", NULL, NULL},
    {"--map", NULL, HL_OPT_STRING, "FILE",
     "CSV rows 'column,variable[,unit]': rename columns to model\n"
     "variables and give their units",
     F(map), HL_NOFIELD, 0, 0, 0, NULL, "a file", NULL, NULL},
    {"--set", NULL, HL_OPT_LIST, "NAME=VALUE", "override a model parameter first (may be repeated)",
     F(sets), HL_NOFIELD, 0, 0, 0, NULL, "NAME=VALUE", NULL, NULL},
    {"--effect", NULL, HL_OPT_STRING, "ID[@COMP]",
     "consider only this effect (on this component)", F(effect), HL_NOFIELD, 0, 0, 0, NULL,
     "an effect id", NULL, NULL},
    COUNT("--jobs", jobs, 1, 64, "N", "worker processes for screening and fits (default 1)"),
    COUNT("--seed", seed, 0, 0x7fffffffL, "N",
          "seed of the random starts (default 1): same seed, same answer"),
    COUNT("--budget", budget, 4, 100000, "N",
          "simulations per candidate fit, all starts (default 60)"),
    COUNT("--starts", starts, 1, 100, "N", "starts per fit (default 3)"),
    COUNT("--fit", fit, 1, 1000, "N", "candidates fitted per round after screening (default 4)"),
    COUNT("--rounds", rounds, 1, 8, "N", "at most N rounds, one effect each (default 3)"),
    {"--max-delay", NULL, HL_OPT_DOUBLE, "S",
     "largest time shift searched, s (default 5 % of the run)", F(max_delay), HL_NOFIELD, 0,
     HUGE_VAL, 0, "needs a time >= 0 in s", NULL, NULL, NULL},
    {"--tolerance", NULL, HL_OPT_DOUBLE, "F",
     "NRMSE a channel may keep without counting as unexplained\n"
     "(fraction of its range, default 0.01; the noise floor\n"
     "counts too: twice the channel's noise NRMSE)",
     F(tolerance), HL_NOFIELD, 0, HUGE_VAL, 0, "needs a fraction >= 0", NULL, NULL, NULL},
    {"--compare", NULL, HL_OPT_STRING, "auto|samples|features",
     "compare sample by sample, in features that survive phase\n"
     "drift (block means, envelopes, rates), or (auto, default)\n"
     "in features where the samples' gap is mostly phase",
     F(compare), HL_NOFIELD, 0, 0, 0, NULL, "auto, samples or features", check_compare,
     NULL},
    {"--no-holdout", NULL, HL_OPT_FLAG, NULL,
     "fit on all samples (skips the held-out confirmation)", F(no_holdout), HL_NOFIELD, 0, 0, 0,
     NULL, NULL, NULL, NULL},
    {"--quiet", NULL, HL_OPT_FLAG, NULL, "no progress line", F(quiet), HL_NOFIELD, 0, 0, 0, NULL,
     NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef COUNT
#undef F

static void diagnose_defaults(void *vargs)
{
    diagnose_args *a = vargs;
    hl_dx_opts o = hl_dx_opts_default();
    a->jobs = o.jobs;
    a->seed = (long)o.seed;
    a->budget = o.budget;
    a->starts = o.starts;
    a->fit = o.nfit;
    a->rounds = o.max_rounds;
    a->max_delay = o.max_delay;
    a->tolerance = o.tolerance;
}

/* The progress line on stderr: "diagnose: screening 3/12 (40 simulations)". */
static void show_progress(void *ctx, const char *what, size_t done, size_t total, long nsims)
{
    (void)ctx;
    if (what)
        fprintf(stderr, "\rdiagnose: %s %zu/%zu (%ld simulations)   ", what, done, total, nsims);
    else
        fputc('\n', stderr);
    fflush(stderr);
}

/* The figure of one channel, as the report's PNG: measured, before and after (top),
 * residuals (bottom). */
static hl_status draw_figure(const hl_draw_api *api, const hl_dx_figure *f, const char *outdir,
                             hl_diag *d)
{
    hl_plot_series top[3] = {{"measured", f->t, f->measured, f->n, 0, 1},
                             {"model before", f->t, f->before, f->n, 1, 0},
                             {"model after", f->t, f->after, f->n, 2, 0}};
    hl_plot_series bot[2] = {{"residual before", f->t, f->res_before, f->n, 1, 0},
                             {"residual after", f->t, f->res_after, f->n, 2, 0}};
    hl_plot_panel panels[2] = {{f->var, f->unit, top, 3}, {"residual", f->unit, bot, 2}};
    hl_plot_spec spec = {900, 600, f->var, "time", "s", panels, 2};
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.png", outdir, f->stem);
    return api->plot_write(&spec, path, d);
}

static int diagnose(const hl_cli *cli, void *vargs)
{
    diagnose_args *a = vargs;
    if (!a->out)
        return hl_cli_usage_error("diagnose", "-o FOLDER is required");
    const char *model = a->pos.v[0], *data = a->pos.v[1], *outdir = a->out;
    hl_override *sets = calloc(a->sets.n + 1, sizeof *sets);
    hl_diag *d = hl_diag_create();
    if (!sets || !d) {
        free(sets);
        hl_diag_destroy(d);
        fputs("hoplite diagnose: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    for (size_t i = 0; i < a->sets.n; i++) {
        sets[i].value = a->sets.v[i];
        sets[i].where = hl_where_file("--set", 0);
    }
    hl_job_opts jo = hl_cli_job_opts(cli, model);
    jo.overrides = sets;
    jo.noverrides = a->sets.n;
    hl_dx_opts o = hl_dx_opts_default();
    o.only = a->effect;
    o.jobs = (int)a->jobs;
    o.seed = (unsigned long long)a->seed;
    o.budget = a->budget;
    o.starts = (int)a->starts;
    o.nfit = (int)a->fit;
    o.max_rounds = (int)a->rounds;
    o.max_delay = a->max_delay;
    o.tolerance = a->tolerance;
    o.no_holdout = a->no_holdout;
    o.compare = !a->compare || strcmp(a->compare, "auto") == 0 ? HL_DX_COMPARE_AUTO
                : strcmp(a->compare, "samples") == 0       ? HL_DX_COMPARE_SAMPLES
                                                           : HL_DX_COMPARE_FEATURES;
    if (!a->quiet && isatty(STDERR_FILENO))
        o.progress = show_progress;

    /* the drawing library first: without it there would be no figures at the end */
    const hl_draw_api *api = hl_cli_draw(cli, d);
    hl_status s = api ? hl_job_create(&jo, d, &o.job) : HL_ERR_IO;
    hl_measured *meas = NULL;
    if (s == HL_OK) {
        /* the first load brings in the plug-ins the netlist names */
        hl_model *first = NULL;
        s = hl_job_load(o.job, NULL, 0, d, &first, NULL);
        hl_model_destroy(first);
    }
    if (s == HL_OK)
        s = hl_measured_read_with_limits(data, &cli->limits, d, &meas);
    if (s == HL_OK && a->map) {
        char *buf = NULL;
        size_t len = 0;
        s = hl_measured_slurp(a->map, hl_limit_get(&cli->limits, HL_LIMIT_MEASURED_SIZE), d,
                              &buf, &len);
        if (s == HL_OK)
            s = hl_measured_apply_map(meas, buf, len, a->map, d);
        free(buf);
    }
    if (s == HL_OK)
        s = hl_dx_bind(meas, &o, d);
    hl_dx_result res;
    memset(&res, 0, sizeof res);
    if (s == HL_OK)
        s = hl_dx_run(meas, &o, outdir, &res, d);
    for (size_t c = 0; s == HL_OK && c < res.nfigures; c++)
        s = draw_figure(api, &res.figures[c], outdir, d);
    int code = HL_EXIT_OK;
    if (s != HL_OK) {
        hl_cli_print_problems(d, stderr);
        code = hl_cli_exit_code(s);
    } else {
        fputs(res.summary, stdout);
        printf("report: %s/diagnosis.json, %s/patched.xml\n", outdir, outdir);
    }
    hl_dx_result_free(&res);
    hl_measured_free(meas);
    hl_job_destroy(o.job);
    hl_diag_destroy(d);
    free(sets);
    return code;
}

const hl_cli_cmd hl_cmd_diagnose = {
    "diagnose",
    "MODEL DATA -o FOLDER [options]",
    "find the effect a model misses against measured data, add it, show the gap shrink",
    "Compare the model MODEL with the measured data DATA (CSV: time column, then\n"
    "columns named by model variables, optional units row), find out whether an\n"
    "effect of the catalogue (docs/effects.md) is missing, fit it, add it to the\n"
    "netlist and repeat while something significant remains. A sensor offset and\n"
    "gain per channel and one time delay are fitted in every model, so they are\n"
    "never named as physics. The report goes to FOLDER: diagnosis.json, patched.xml\n"
    "(the model with the accepted effects), plot_<variable>.csv and .png per\n"
    "channel; a short summary is printed.",
    diagnose_opts,
    2,
    2,
    offsetof(diagnose_args, pos),
    "expected MODEL and DATA",
    NULL,
    sizeof(diagnose_args),
    diagnose_defaults,
    diagnose,
};
