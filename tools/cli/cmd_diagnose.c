/* hoplite diagnose — find where model and measurement disagree, name the missing effect
 * from the catalogue, add it, show the gap shrink (docs/effects.md, docs/cli.md). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include <hoplite/diagnose.h>
#include <hoplite/plot.h>

void hl_cmd_diagnose_help(FILE *f)
{
    fputs("Usage: hoplite diagnose MODEL DATA -o FOLDER [options]\n"
          "\n"
          "Compare the model MODEL with the measured data DATA (CSV: time column, then\n"
          "columns named by model variables, optional units row), find out whether an\n"
          "effect of the catalogue (docs/effects.md) is missing, fit it, add it to the\n"
          "netlist and repeat while something significant remains. A sensor offset and\n"
          "gain per channel and one time delay are fitted in every model, so they are\n"
          "never named as physics. The report goes to FOLDER: diagnosis.json, patched.xml\n"
          "(the model with the accepted effects) and plot_<variable>.csv per channel;\n"
          "a short summary is printed.\n"
          "\n"
          "Options:\n"
          "  -o FOLDER          report folder (created if missing); required\n"
          "  --map FILE         CSV rows 'column,variable[,unit]': rename columns to model\n"
          "                     variables and give their units\n"
          "  --set NAME=VALUE   override a model parameter first (may be repeated)\n"
          "  --effect ID[@COMP] consider only this effect (on this component)\n"
          "  --jobs N           worker processes for screening and fits (default 1)\n"
          "  --seed N           seed of the random starts (default 1): same seed, same answer\n"
          "  --budget N         simulations per candidate fit, all starts (default 60)\n"
          "  --starts N         starts per fit (default 3)\n"
          "  --fit N            candidates fitted per round after screening (default 4)\n"
          "  --rounds N         at most N rounds, one effect each (default 3)\n"
          "  --max-delay S      largest time shift searched, s (default 5 % of the run)\n"
          "  --tolerance F      NRMSE a channel may keep without counting as unexplained\n"
          "                     (fraction of its range, default 0.01; the noise floor\n"
          "                     counts too: twice the channel's noise NRMSE)\n"
          "  --no-holdout       fit on all samples (skips the held-out confirmation)\n"
          "  --quiet            no progress line\n"
          "  -h, --help         show this help\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

/* The figure of one channel, as the report's PNG: measured, before and after (top),
 * residuals (bottom). */
static hl_status draw_figure(const hl_dx_figure *f, const char *outdir, hl_diag *d)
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
    return hl_plot_write(&spec, path, d);
}

static int parse_count(const char *opt, const char *v, long lo, long hi, long *out)
{
    if (!hl_cli_parse_long(v, out) || *out < lo || *out > hi) {
        hl_cli_usage_error("diagnose", "%s needs a whole number in %ld..%ld, got '%s'", opt, lo,
                           hi, v);
        return 0;
    }
    return 1;
}

int hl_cmd_diagnose(int argc, char **argv)
{
    hl_dx_opts o = hl_dx_opts_default();
    const char *pos[2] = {NULL, NULL};
    int npos = 0;
    const char *outdir = NULL, *map = NULL;
    char **sets = calloc((size_t)argc + 1, sizeof *sets);
    size_t nsets = 0;
    int quiet = 0;
    if (!sets)
        return HL_EXIT_FAILED;
    int rc = -1;
    for (int i = 1; i < argc && rc < 0; i++) {
        const char *a = argv[i], *v = NULL;
        long n;
        int r;
        if (hl_cli_is_help(a)) {
            hl_cmd_diagnose_help(stdout);
            rc = HL_EXIT_OK;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "-o", &v)) != 0) {
            if (r < 0)
                rc = hl_cli_usage_error("diagnose", "-o needs a folder");
            outdir = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--map", &v)) != 0) {
            if (r < 0)
                rc = hl_cli_usage_error("diagnose", "--map needs a file");
            map = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--set", &v)) != 0) {
            if (r < 0)
                rc = hl_cli_usage_error("diagnose", "--set needs NAME=VALUE");
            else
                sets[nsets++] = (char *)v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--effect", &v)) != 0) {
            if (r < 0)
                rc = hl_cli_usage_error("diagnose", "--effect needs an effect id");
            o.only = v;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--jobs", &v)) != 0) {
            if (r < 0 || !parse_count("--jobs", v, 1, 64, &n))
                rc = HL_EXIT_USAGE;
            else
                o.jobs = (int)n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--seed", &v)) != 0) {
            if (r < 0 || !parse_count("--seed", v, 0, 0x7fffffffL, &n))
                rc = HL_EXIT_USAGE;
            else
                o.seed = (unsigned long long)n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--budget", &v)) != 0) {
            if (r < 0 || !parse_count("--budget", v, 4, 100000, &n))
                rc = HL_EXIT_USAGE;
            else
                o.budget = n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--starts", &v)) != 0) {
            if (r < 0 || !parse_count("--starts", v, 1, 100, &n))
                rc = HL_EXIT_USAGE;
            else
                o.starts = (int)n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--fit", &v)) != 0) {
            if (r < 0 || !parse_count("--fit", v, 1, 1000, &n))
                rc = HL_EXIT_USAGE;
            else
                o.nfit = (int)n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--rounds", &v)) != 0) {
            if (r < 0 || !parse_count("--rounds", v, 1, 8, &n))
                rc = HL_EXIT_USAGE;
            else
                o.max_rounds = (int)n;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--max-delay", &v)) != 0) {
            if (r < 0 || !hl_cli_parse_double(v, &o.max_delay) || o.max_delay < 0)
                rc = hl_cli_usage_error("diagnose", "--max-delay needs a time >= 0 in s");
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--tolerance", &v)) != 0) {
            if (r < 0 || !hl_cli_parse_double(v, &o.tolerance) || o.tolerance < 0)
                rc = hl_cli_usage_error("diagnose", "--tolerance needs a fraction >= 0");
        } else if (strcmp(a, "--no-holdout") == 0) {
            o.no_holdout = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            rc = hl_cli_usage_error("diagnose", "unknown option '%s'", a);
        } else if (npos < 2) {
            pos[npos++] = a;
        } else {
            rc = hl_cli_usage_error("diagnose", "unexpected argument '%s'", a);
        }
    }
    if (rc < 0 && npos < 2)
        rc = hl_cli_usage_error("diagnose", "expected MODEL and DATA");
    if (rc < 0 && !outdir)
        rc = hl_cli_usage_error("diagnose", "-o FOLDER is required");
    if (rc >= 0) {
        free(sets);
        return rc;
    }
    o.model_path = pos[0];
    o.sets = sets;
    o.nsets = nsets;
    o.progress = !quiet && isatty(2);

    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_measured *meas = NULL;
    hl_status s = hl_cli_registry(&reg, d);
    if (s == HL_OK) {
        /* the first load brings in the plug-ins the netlist names */
        hl_model *first = NULL;
        s = hl_cli_load_model_plugins(reg, o.model_path, d, &first);
        hl_model_destroy(first);
    }
    if (s == HL_OK)
        s = hl_measured_read_with_limits(pos[1], hl_cli_limits(), d, &meas);
    if (s == HL_OK && map) {
        char *buf = NULL;
        size_t len = 0;
        s = hl_measured_slurp(map, hl_limit_get(hl_cli_limits(), HL_LIMIT_MEASURED_SIZE), d,
                              &buf, &len);
        if (s == HL_OK)
            s = hl_measured_apply_map(meas, buf, len, map, d);
        free(buf);
    }
    if (s == HL_OK)
        s = hl_dx_bind(reg, meas, &o, d);
    hl_dx_result res;
    memset(&res, 0, sizeof res);
    if (s == HL_OK)
        s = hl_dx_run(reg, meas, &o, outdir, &res, d);
    for (size_t c = 0; s == HL_OK && c < res.nfigures; c++)
        s = draw_figure(&res.figures[c], outdir, d);
    int code = HL_EXIT_OK;
    if (s != HL_OK) {
        for (size_t i = 0; i < hl_diag_count(d); i++)
            if (hl_diag_get(d, i)->level != HL_LEVEL_INFO)
                hl_cli_print_msg(hl_diag_get(d, i), stderr);
        code = hl_status_exit_code(s);
        if (code == 0)
            code = HL_EXIT_FAILED;
    } else {
        fputs(res.summary, stdout);
        printf("report: %s/diagnosis.json, %s/patched.xml\n", outdir, outdir);
    }
    hl_dx_result_free(&res);
    hl_measured_free(meas);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(sets);
    return code;
}
