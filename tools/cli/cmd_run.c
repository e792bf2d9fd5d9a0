/* hoplite run — load a netlist, apply the command line's settings, run, write results.
 *
 * Order (docs/cli.md): parse every argument first (a usage error runs nothing and exits
 * 2); load the library and the netlist; apply --stop/--step/--samples, then each --set in
 * order, then --log; initialise; run; write the outputs. When loading or initialising
 * fails, no output file is touched. A run that fails midway still writes what it logged
 * ("complete": false) and exits 1.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include <hoplite/netlist.h>
#include <hoplite/results.h>

/* Most threads the CLI accepts; more than this is almost certainly a typo. */
#define RUN_MAX_THREADS 4096
/* Rows of the human summary before "… N more". */
#define SUMMARY_MAX_ROWS 40

typedef struct run_args {
    const char *model;
    const char *json_out;  /* -o FILE, "-" = stdout */
    const char *csv_out;   /* --csv FILE, "-" = stdout */
    const char **sets;     /* --set NAME=VALUE, in order */
    size_t nsets;
    const char **logs;     /* --log VAR[,VAR...] arguments, in order */
    size_t nlogs;
    int has_stop, has_step, has_samples, has_threads, exact_threads;
    double stop, step;     /* s */
    long samples;
    long threads;
} run_args;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run to stop. On a terminal, a run that lasts longer than a second shows a progress line
 * on stderr (percent, simulated time, steps per second, time left), cleared at the end.
 * Stepping in chunks of 1/200 of the run changes nothing in the results. */
static hl_status run_with_progress(hl_model *m)
{
    if (!isatty(STDERR_FILENO))
        return hl_model_run(m);
    long total = hl_model_steps_total(m);
    long chunk = total / 200 > 0 ? total / 200 : 1;
    double t0 = now_s(), shown = 0.0;
    hl_status s = HL_OK;
    while (s == HL_OK && hl_model_steps_done(m) < total) {
        s = hl_model_step(m, chunk);
        double el = now_s() - t0;
        if (el > 1.0 && el - shown > 0.25) {
            long done = hl_model_steps_done(m);
            double rate = (double)done / el;
            fprintf(stderr, "\r  %5.1f %%  t = %-10.6g s  %.3g steps/s  %.0f s left   ",
                    100.0 * (double)done / (double)total, hl_model_time(m), rate,
                    rate > 0 ? (double)(total - done) / rate : 0.0);
            shown = el;
        }
    }
    if (shown > 0.0)
        fprintf(stderr, "\r%70s\r", "");
    hl_model_finish(m);
    return s;
}

void hl_cmd_run_help(FILE *f)
{
    fputs("Usage: hoplite run MODEL [options]\n"
          "\n"
          "Load the netlist MODEL, run it from start to stop and write the results.\n"
          "A MODEL ending in .hmf is a Hopsan model, imported first (docs/import.md).\n"
          "Without -o or --csv a short summary (final, min and max of each logged\n"
          "variable) is printed to standard output.\n"
          "\n"
          "Options:\n"
          "  -o FILE            write the JSON results to FILE ('-': standard output)\n"
          "  --csv FILE         write the CSV results to FILE ('-': standard output)\n"
          "  --set NAME=VALUE   override a parameter by full name before the run, e.g.\n"
          "                     --set orifice.Kc=2e-11 or --set 'p_sys=200 bar';\n"
          "                     may be repeated (applied in order)\n"
          "  --stop T           stop time, s\n"
          "  --step DT          time step, s (> 0)\n"
          "  --samples N        number of logged samples, first and last included (>= 1)\n"
          "  --log VAR[,VAR...] log only these variables (full names, e.g. vol.P1.p);\n"
          "                     replaces the netlist's <log> list; may be repeated\n"
          "  --threads N        worker threads (>= 1; 0 = one per core). The kernel may\n"
          "                     use fewer for a small model and says so\n"
          "  --exact-threads    use exactly --threads N even for a small model (tests,\n"
          "                     benchmarks)\n"
          "  -h, --help         show this help\n"
          "\n"
          "Output files are written atomically (to FILE.tmp.PID, then renamed): a run that\n"
          "fails to load leaves an existing FILE untouched. A run that fails midway (NaN)\n"
          "writes what it logged, marked \"complete\": false, and exits 1.\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

enum run_opt { OPT_OUT, OPT_CSV, OPT_SET, OPT_LOG, OPT_STOP, OPT_STEP, OPT_SAMPLES, OPT_THREADS,
               OPT_NVALUE };
/* Options that take a value, indexed by enum run_opt. */
static const char *const value_opts[OPT_NVALUE] = {"-o",     "--csv",  "--set",     "--log",
                                                   "--stop", "--step", "--samples", "--threads"};

/* Store the value of option `id`; 0 (and *exit_code) on a bad value. */
static int take_value(run_args *a, int id, const char *v, int *exit_code)
{
    static const char *const cmd = "run";
    switch (id) {
    case OPT_OUT:
        a->json_out = v;
        return 1;
    case OPT_CSV:
        a->csv_out = v;
        return 1;
    case OPT_SET: {
        const char *eq = strchr(v, '=');
        if (!eq || eq == v) {
            *exit_code = hl_cli_usage_error(
                cmd, "--set '%s': expected NAME=VALUE, e.g. --set orifice.Kc=2e-11", v);
            return 0;
        }
        a->sets[a->nsets++] = v;
        return 1;
    }
    case OPT_LOG: {
        /* Names themselves are checked at init; here only the list's shape. */
        size_t len = strlen(v);
        if (len == 0 || v[0] == ',' || v[len - 1] == ',' || strstr(v, ",,")) {
            *exit_code = hl_cli_usage_error(
                cmd, "--log '%s': empty variable name (expected VAR[,VAR...])", v);
            return 0;
        }
        a->logs[a->nlogs++] = v;
        return 1;
    }
    case OPT_STOP:
        if (!hl_cli_parse_double(v, &a->stop)) {
            *exit_code = hl_cli_usage_error(cmd, "--stop '%s': not a number (seconds)", v);
            return 0;
        }
        a->has_stop = 1;
        return 1;
    case OPT_STEP:
        if (!hl_cli_parse_double(v, &a->step) || !(a->step > 0.0)) {
            *exit_code = hl_cli_usage_error(cmd, "--step '%s': expected a time step > 0 s", v);
            return 0;
        }
        a->has_step = 1;
        return 1;
    case OPT_SAMPLES:
        if (!hl_cli_parse_long(v, &a->samples) || a->samples < 1) {
            *exit_code =
                hl_cli_usage_error(cmd, "--samples '%s': expected a whole number >= 1", v);
            return 0;
        }
        a->has_samples = 1;
        return 1;
    case OPT_THREADS:
        if (!hl_cli_parse_long(v, &a->threads) || a->threads < 0 ||
            a->threads > RUN_MAX_THREADS) {
            *exit_code = hl_cli_usage_error(
                cmd, "--threads '%s': expected a whole number from 0 (one per core) to %d", v,
                RUN_MAX_THREADS);
            return 0;
        }
        a->has_threads = 1;
        return 1;
    default:
        break;
    }
    *exit_code = hl_cli_usage_error(cmd, "internal error: option %d", id);
    return 0;
}

/* Whether two paths name the same existing file. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, "-") == 0 || stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* Parse argv into *a. Returns 1 to go on; 0 to stop with *exit_code (help shown, or a
 * usage error reported). */
static int parse_args(int argc, char **argv, run_args *a, int *exit_code)
{
    static const char *const cmd = "run";
    int opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (opts_done || arg[0] != '-' || arg[1] == '\0') {
            if (a->model) {
                *exit_code = hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
                return 0;
            }
            a->model = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            opts_done = 1;
            continue;
        }
        if (hl_cli_is_help(arg)) {
            hl_cmd_run_help(stdout);
            *exit_code = HL_EXIT_OK;
            return 0;
        }
        if (strcmp(arg, "--exact-threads") == 0) {
            a->exact_threads = 1;
            continue;
        }
        int id = -1;
        const char *v = NULL;
        for (int k = 0; k < OPT_NVALUE && id < 0; k++) {
            int r = hl_cli_opt_value(argc, argv, &i, value_opts[k], &v);
            if (r < 0) {
                *exit_code = hl_cli_usage_error(cmd, "option %s needs a value", value_opts[k]);
                return 0;
            }
            if (r > 0)
                id = k;
        }
        if (id < 0) {
            *exit_code = hl_cli_usage_error(cmd, "unknown option '%s'", arg);
            return 0;
        }
        if (!take_value(a, id, v, exit_code))
            return 0;
    }
    if (!a->model) {
        *exit_code = hl_cli_usage_error(cmd, "missing MODEL (a netlist file)");
        return 0;
    }
    if (a->json_out && a->csv_out && strcmp(a->json_out, "-") == 0 &&
        strcmp(a->csv_out, "-") == 0) {
        *exit_code =
            hl_cli_usage_error(cmd, "-o - and --csv - cannot both use standard output");
        return 0;
    }
    if (a->json_out && a->csv_out && strcmp(a->json_out, "-") != 0 &&
        strcmp(a->json_out, a->csv_out) == 0) {
        *exit_code = hl_cli_usage_error(cmd, "-o and --csv name the same file '%s'", a->json_out);
        return 0;
    }
    const char *outs[2] = {a->json_out, a->csv_out};
    for (int k = 0; k < 2; k++)
        if (outs[k] && same_file(outs[k], a->model)) {
            *exit_code = hl_cli_usage_error(
                cmd, "the output file '%s' is the model itself; choose another name", outs[k]);
            return 0;
        }
    if (a->exact_threads && !a->has_threads) {
        *exit_code = hl_cli_usage_error(cmd, "--exact-threads needs --threads N");
        return 0;
    }
    return 1;
}

/* Apply --log: every comma-separated name of every --log argument, in order (the list's
 * shape was checked by take_value). */
static hl_status apply_logs(hl_model *m, const run_args *a, hl_diag *d)
{
    hl_model_clear_logs(m);
    for (size_t k = 0; k < a->nlogs; k++) {
        const char *p = a->logs[k];
        for (;;) {
            const char *comma = strchr(p, ',');
            size_t len = comma ? (size_t)(comma - p) : strlen(p);
            char *name = malloc(len + 1);
            if (!name)
                return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
            memcpy(name, p, len);
            name[len] = '\0';
            hl_where w = hl_where_file("--log", 0);
            w.variable = name;
            hl_status s = hl_def_add_log(m, name, w);
            free(name);
            if (s != HL_OK)
                return s;
            if (!comma)
                break;
            p = comma + 1;
        }
    }
    return HL_OK;
}

/* Column width of the longest of the first `rows` names. */
static int name_width(const hl_model *m, size_t rows)
{
    size_t w = strlen("variable");
    for (size_t i = 0; i < rows; i++) {
        size_t n = strlen(hl_results_name(m, i));
        if (n > w)
            w = n;
    }
    return (int)(w > 200 ? 200 : w);
}

static void print_summary(FILE *f, const hl_model *m, const char *path,
                          const hl_sim_settings *st)
{
    size_t ns = hl_results_nsamples(m), nv = hl_results_nvars(m);
    fprintf(f, "model    %s (%s)\n", hl_model_name(m), path);
    fprintf(f, "time     %.6g .. %.6g s, step %.6g s\n", st->start, st->stop, st->step);
    if (hl_model_complete(m))
        fprintf(f, "steps    %ld\n", hl_model_steps_done(m));
    else
        fprintf(f, "steps    %ld of %ld (INCOMPLETE: the run stopped at t = %.9g s)\n",
                hl_model_steps_done(m), hl_model_steps_total(m), hl_model_time(m));
    fprintf(f, "samples  %zu\n", ns);
    fprintf(f, "wall     %.3g s\n", hl_model_wall_seconds(m));
    fprintf(f, "threads  %d\n", hl_model_threads_used(m));
    if (nv == 0) {
        fputs("no variables logged\n", f);
        return;
    }
    size_t rows = nv < SUMMARY_MAX_ROWS ? nv : SUMMARY_MAX_ROWS;
    int w = name_width(m, rows);
    fprintf(f, "\n%-*s  %-10s %15s %15s %15s\n", w, "variable", "unit", "final", "min", "max");
    for (size_t i = 0; i < rows; i++) {
        hl_var_stats s = hl_stats_compute(hl_results_values(m, i), ns);
        const char *unit = hl_results_unit(m, i);
        fprintf(f, "%-*s  %-10s %15.7g %15.7g %15.7g\n", w, hl_results_name(m, i),
                unit && *unit ? unit : "-", s.final, s.min, s.max);
    }
    if (nv > rows)
        fprintf(f, "\xe2\x80\xa6 %zu more\n", nv - rows);
}

static hl_status write_output(const char *path, const hl_model *m,
                              const hl_results_meta *meta, int json, hl_diag *d)
{
    hl_out_file o;
    hl_status s = hl_out_open(&o, path, d);
    if (s != HL_OK)
        return s;
    s = json ? hl_results_write_json(m, meta, o.f, d) : hl_results_write_csv(m, o.f, d);
    if (s != HL_OK) {
        hl_out_abort(&o);
        return s;
    }
    return hl_out_commit(&o, d);
}

int hl_cmd_run(int argc, char **argv)
{
    run_args a;
    memset(&a, 0, sizeof a);
    /* At most one --set / --log per argument. */
    a.sets = calloc((size_t)argc + 1, sizeof *a.sets);
    a.logs = calloc((size_t)argc + 1, sizeof *a.logs);
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    int code = HL_EXIT_FAILED;
    if (!a.sets || !a.logs || !d) {
        fputs("hoplite run: out of memory\n", stderr);
        goto done;
    }
    if (!parse_args(argc, argv, &a, &code))
        goto done;

    hl_status s = hl_cli_registry(&reg, d);
    if (s == HL_OK)
        s = hl_cli_load_model_plugins(reg, a.model, d, &m);
    if (s != HL_OK)
        goto fail;

    hl_sim_settings *st = hl_model_settings(m);
    if (a.has_stop)
        st->stop = a.stop;
    if (a.has_step)
        st->step = a.step;
    if (a.has_samples)
        st->samples = a.samples;

    /* Apply every --set, so that all bad ones are reported at once. */
    for (size_t k = 0; k < a.nsets; k++) {
        /* The override's "file" is the argument itself, so every message about it, now or
         * when the value is evaluated at init, names it: "--set orifice.Kc=abc: ...". */
        size_t n = strlen(a.sets[k]) + sizeof "--set ";
        char *src = malloc(n);
        if (!src) {
            s = hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
            break;
        }
        snprintf(src, n, "--set %s", a.sets[k]);
        hl_status so = hl_model_override_arg(m, a.sets[k], hl_where_file(src, 0));
        free(src);
        if (s == HL_OK)
            s = so;
    }
    if (s != HL_OK)
        goto fail;
    if (a.nlogs > 0) {
        s = apply_logs(m, &a, d);
        if (s != HL_OK)
            goto fail;
    }

    hl_run_opts opts = hl_cli_run_opts();
    if (a.has_threads)
        opts.threads = (int)a.threads;
    opts.exact_threads = a.exact_threads;
    s = hl_model_init(m, &opts);
    if (s != HL_OK)
        goto fail;

    hl_status srun = run_with_progress(m);

    hl_results_meta meta;
    meta.settings = *hl_model_settings(m);
    meta.messages = d;
    hl_status sout = HL_OK;
    if (a.json_out)
        sout = write_output(a.json_out, m, &meta, 1, d);
    if (a.csv_out) {
        hl_status sc = write_output(a.csv_out, m, &meta, 0, d);
        if (sout == HL_OK)
            sout = sc;
    }
    if (!a.json_out && !a.csv_out)
        print_summary(stdout, m, a.model, &meta.settings);
    if (fflush(stdout) != 0 && sout == HL_OK)
        sout = hl_diag_error(d, HL_ERR_IO, hl_where_none(), "cannot write to standard output");

    hl_cli_print_diag(d, stderr);
    if (srun != HL_OK)
        code = hl_status_exit_code(srun);
    else
        code = hl_status_exit_code(sout);
    /* A failure status always exits non-zero, whatever its class says. */
    if ((srun != HL_OK || sout != HL_OK) && code == HL_EXIT_OK)
        code = HL_EXIT_FAILED;
    goto done;

fail:
    hl_cli_print_diag(d, stderr);
    code = hl_status_exit_code(s);
    if (code == HL_EXIT_OK)
        code = HL_EXIT_FAILED;
done:
    if (m)
        hl_model_destroy(m);
    if (reg)
        hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(a.sets);
    free(a.logs);
    return code;
}
