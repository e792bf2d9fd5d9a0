/* hoplite run — load a model, apply the command line's settings, run, write results.
 *
 * Order (docs/cli.md): parse every argument first (a usage error runs nothing and exits
 * 2); load the library and the model; apply --stop/--step/--samples, then each --set in
 * order, then --log (the job layer, hoplite/job.h); initialise; run; write the outputs.
 * When loading or initialising fails, no output file is touched. A run that fails midway
 * still writes what it logged ("complete": false) and exits 1.
 */
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/results.h>

#include "cli.h"

/* Most threads the CLI accepts; more than this is almost certainly a typo. */
#define RUN_MAX_THREADS 4096
/* Rows of the human summary before "… N more". */
#define SUMMARY_MAX_ROWS 40

typedef struct run_args {
    hl_cli_list pos;       /* MODEL */
    const char *json_out;  /* -o FILE, "-" = stdout */
    const char *csv_out;   /* --csv FILE, "-" = stdout */
    hl_cli_list sets;      /* --set NAME=VALUE, in order */
    hl_cli_list logs;      /* --log VAR[,VAR...], in order */
    int has_stop, has_step, has_samples, has_threads, exact_threads;
    int strict;            /* --strict: warnings are errors */
    hl_cli_list units;     /* --unit KEY=UNIT: display units of the summary */
    int gauge;             /* --gauge: pressures of the summary above 1 bar */
    double stop, step;     /* s */
    long samples, threads;
    int mat_version;       /* --mat-version: 5 or 73, 0 = by size */
    int sync;              /* --sync */
    int stream;            /* --stream */
    const char *mat_version_text;
} run_args;

#define F(x) offsetof(run_args, x)
static const hl_cli_opt run_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FILE",
     "write the results to FILE ('-': standard output): a MAT-file\n"
     "when it ends in .mat, CSV in .csv, else JSON",
     F(json_out), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--csv", NULL, HL_OPT_STRING, "FILE", "write the CSV results to FILE ('-': standard output)",
     F(csv_out), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--set", NULL, HL_OPT_LIST, "NAME=VALUE",
     "override a parameter by full name before the run, e.g.\n"
     "--set orifice.Kc=2e-11 or --set 'p_sys=200 bar';\n"
     "may be repeated (applied in order)",
     F(sets), HL_NOFIELD, 0, 0, 0, NULL, NULL, hl_cli_check_assign, NULL},
    {"--stop", NULL, HL_OPT_DOUBLE, "T", "stop time: seconds, or with a unit ('5 s', '2 min')",
     F(stop), F(has_stop), -HUGE_VAL, HUGE_VAL, HL_OPT_SECONDS,
     "expected a time: seconds, or with a unit of time (5, '5 s', 5s, '20 ms')", NULL, NULL,
     NULL},
    {"--step", NULL, HL_OPT_DOUBLE, "DT", "time step (> 0): seconds, or with a unit ('0.1 ms')",
     F(step), F(has_step), 0, HUGE_VAL, HL_OPT_ABOVE_MIN | HL_OPT_SECONDS,
     "expected a time step > 0: seconds, or with a unit of time (1e-4, '0.1 ms')", NULL, NULL,
     NULL},
    {"--samples", NULL, HL_OPT_LONG, "N", "number of logged samples, first and last included (>= 1)",
     F(samples), F(has_samples), 1, (double)LONG_MAX, 0, "expected a whole number >= 1", NULL,
     NULL, NULL},
    {"--log", NULL, HL_OPT_LIST, "VAR[,VAR...]",
     "log only these variables (full names, e.g. vol.P1.p);\n"
     "replaces the netlist's <log> list; may be repeated",
     F(logs), HL_NOFIELD, 0, 0, 0, NULL, NULL, hl_cli_check_names, NULL},
    {"--threads", NULL, HL_OPT_LONG, "N",
     "worker threads (>= 1; 0 = one per core). The kernel may\n"
     "use fewer for a small model and says so",
     F(threads), F(has_threads), 0, RUN_MAX_THREADS, 0,
     "expected a whole number from 0 (one per core) to 4096", NULL, NULL, NULL},
    {"--mat-version", NULL, HL_OPT_STRING, "V",
     "MAT-file version: 5 (the default) or 7.3 (HDF5; also\n"
     "chosen by itself for a column over 2 GiB)",
     F(mat_version_text), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--stream", NULL, HL_OPT_FLAG, NULL,
     "write the samples to the output (CSV or .mat, 7.3) as the\n"
     "run makes them, in flat memory (also done by itself when\n"
     "the results would pass --max-memory)",
     F(stream), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--sync", NULL, HL_OPT_FLAG, NULL,
     "fsync each output before it replaces the old file, so that\n"
     "it survives a power cut too (slower for large results)",
     F(sync), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--exact-threads", NULL, HL_OPT_FLAG, NULL,
     "use exactly --threads N even for a small model (tests,\nbenchmarks)", F(exact_threads),
     HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--unit", NULL, HL_OPT_LIST, "KEY=UNIT",
     "display unit of the summary: KEY is a variable's full name\n"
     "(cyl.P1[1].p) or its last part (p, q, x, v, F, out), e.g.\n"
     "--unit p=bar --unit q=L/min --unit x=mm; repeatable, a full\n"
     "name wins over a last part; overrides the netlist's <display>",
     F(units), HL_NOFIELD, 0, 0, 0, NULL, NULL, hl_cli_check_assign, NULL},
    {"--gauge", NULL, HL_OPT_FLAG, NULL,
     "show hydraulic pressures (.p) in the summary as gauge\n"
     "pressures: absolute - 1 bar (the default tank pressure)",
     F(gauge), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--strict", NULL, HL_OPT_FLAG, NULL,
     "treat warnings as errors: a warning before the run (a step\n"
     "too large for a component) runs nothing; one during the run\n"
     "(a piston beyond its stroke) still writes the results; exit 1",
     F(strict), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F

/* SIGINT or SIGTERM while the command runs: the number of the signal. The handler only
 * sets it; the progress function below hands it to the job layer, which stops the run
 * after the chunk of steps under way (at most HL_JOB_CHUNK_SECONDS, or one step), and the
 * results so far are written, marked incomplete. A second signal ends the program at
 * once (the default action), for a write that cannot finish (a FIFO nobody reads). */
static volatile sig_atomic_t run_signal;

static void on_signal(int sig)
{
    if (run_signal) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    run_signal = sig;
}

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* no SA_RESTART: an open() of a FIFO nobody reads returns at the first signal */
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* The progress line: on a terminal, a run that lasts longer than half a second shows
 * percent, simulated time, steps per second and time left on stderr, cleared at the end.
 * On a terminal or not, a run whose first 0.2 s say it will take longer than
 * RUN_LONG_SECONDS is announced once with that estimate. */
#define RUN_LONG_SECONDS 30.0
typedef struct progress_line {
    double shown; /* wall time of the last line drawn, s; 0: none on screen */
    int tty;      /* stderr is a terminal: draw the line */
    int estimated; /* the estimate was made */
    const hl_results_stream *stream; /* a streamed output: a failed write stops the run */
} progress_line;

static int show_progress(void *ctx, const hl_progress *p)
{
    progress_line *pl = ctx;
    if (run_signal || (pl->stream && hl_results_stream_failed(pl->stream)))
        return 1;
    if (!pl->estimated && p->wall >= 0.2 && p->steps_done > 0) {
        pl->estimated = 1;
        double left = p->wall * (double)(p->steps_total - p->steps_done) / (double)p->steps_done;
        if (left > RUN_LONG_SECONDS)
            fprintf(stderr, "%sthis run will take about %.2g %s more (%ld steps at %.3g "
                    "steps/s); Ctrl-C stops it\n", pl->shown > 0.0 ? "\r" : "",
                    left > 7200 ? left / 3600 : left > 120 ? left / 60 : left,
                    left > 7200 ? "h" : left > 120 ? "min" : "s", p->steps_total,
                    (double)p->steps_done / p->wall);
    }
    if (pl->tty && p->wall > 0.5 && p->wall - pl->shown > 0.25) {
        double rate = (double)p->steps_done / p->wall;
        fprintf(stderr, "\r  %5.1f %%  t = %-10.6g s  %.3g steps/s  %.0f s left   ",
                100.0 * (double)p->steps_done / (double)p->steps_total, p->time, rate,
                rate > 0 ? (double)(p->steps_total - p->steps_done) / rate : 0.0);
        pl->shown = p->wall;
    }
    return 0;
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

/* The display unit of variable `name` by the --unit rules (hl_display_key_match: a full
 * name wins over a last part, a later rule over an earlier one); NULL: none. */
static const char *cli_unit(const run_args *a, const char *name)
{
    const char *best = NULL;
    int kind = 0;
    for (size_t k = 0; k < a->units.n; k++) {
        const char *r = a->units.v[k], *eq = strchr(r, '=');
        int h = hl_display_key_match(r, (size_t)(eq - r), name);
        if (h && h >= kind) {
            best = eq + 1;
            kind = h;
        }
    }
    return best;
}

/* The unit logged variable i is shown in: the command line's, else the netlist's
 * (<display>), else NULL (SI). */
static const char *display_unit(const run_args *a, const hl_model *m, size_t i)
{
    const char *u = cli_unit(a, hl_results_name(m, i));
    return u ? u : hl_results_display_unit(m, i);
}

/* Gauge pressures are relative to 1 bar, the default tank pressure (hydraulic.tank p). */
#define GAUGE_REF_PA 1e5

/* Check every --unit rule against the logged variables it names (their SI unit); 0 after
 * reporting a rule that names none or a unit of another dimension. */
static int check_units(const run_args *a, const hl_model *m, hl_registry *reg)
{
    for (size_t k = 0; k < a->units.n; k++) {
        const char *r = a->units.v[k], *eq = strchr(r, '=');
        size_t hits = 0;
        for (size_t i = 0; i < hl_results_nvars(m); i++) {
            const char *name = hl_results_name(m, i), *u = cli_unit(a, name);
            if (u != eq + 1)
                continue;
            hits++;
            double x;
            if (hl_registry_convert(reg, 1.0, hl_results_unit(m, i), u, &x) != HL_OK) {
                fprintf(stderr, "hoplite run: --unit %s: cannot show %s (%s) in '%s'\n", r, name,
                        *hl_results_unit(m, i) ? hl_results_unit(m, i) : "1", u);
                return 0;
            }
        }
        if (!hits) {
            fprintf(stderr, "hoplite run: --unit %s: no logged variable is named '%.*s' or ends "
                    "in '.%.*s'\n", r, (int)(eq - r), r, (int)(eq - r), r);
            return 0;
        }
    }
    return 1;
}

static void print_summary(FILE *f, const hl_model *m, const char *path,
                          const hl_sim_settings *st, const run_args *a, hl_registry *reg)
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
        const char *name = hl_results_name(m, i), *unit = hl_results_unit(m, i);
        char shown[64];
        double v[3] = {s.final, s.min, s.max};
        size_t len = strlen(name);
        int gauge = a->gauge && strcmp(unit, "Pa") == 0 && len > 2 &&
                    strcmp(name + len - 2, ".p") == 0;
        const char *du = display_unit(a, m, i);
        for (int k = 0; k < 3 && (gauge || du); k++) {
            double si = v[k] - (gauge ? GAUGE_REF_PA : 0.0);
            if (!du || hl_registry_convert(reg, si, unit, du, &v[k]) != HL_OK)
                v[k] = si; /* check_units() made sure it converts */
        }
        snprintf(shown, sizeof shown, "%s%s", du ? du : (*unit ? unit : "1"),
                 gauge ? " (g)" : "");
        fprintf(f, "%-*s  %-10s %15.7g %15.7g %15.7g\n", w, name, shown, v[0], v[1], v[2]);
    }
    if (nv > rows)
        fprintf(f, "\xe2\x80\xa6 %zu more\n", nv - rows);
}

/* Values from which writing the results takes long enough to say so on a terminal: about
 * 0.4 s at the 2.6e6 values/s measured for JSON with 6 variables and 1e6 samples (issue 24:
 * the run's progress line was gone and nothing showed while the file was written). */
#define WRITE_NOTICE_VALUES 1000000.0

static hl_status write_output(const char *path, const hl_model *m,
                              const hl_results_meta *meta, hl_results_format fmt,
                              const run_args *a, int tty, hl_diag *d)
{
    hl_write_opts wo = {fmt, a->mat_version, a->sync};
    int shown = 0;
    if (tty && strcmp(path, "-") != 0 &&
        (double)hl_results_nvars(m) * (double)hl_results_nsamples(m) >= WRITE_NOTICE_VALUES)
        shown = fprintf(stderr, "  writing %s (%zu samples of %zu variables) ...", path,
                        hl_results_nsamples(m), hl_results_nvars(m));
    hl_status s = hl_results_write(m, meta, path, &wo, d);
    if (shown > 0)
        fprintf(stderr, "\r%*s\r", shown, "");
    /* say what was written (not when it went to standard output: that is the output; nor
     * after an interrupt, whose one line names the files) */
    if (s == HL_OK && strcmp(path, "-") != 0 && !run_signal)
        fprintf(stderr, "wrote %s (%s results: %zu variables, %zu samples)\n", path,
                hl_results_format_name(fmt == HL_RESULTS_AUTO ? hl_results_format_of(path) : fmt),
                hl_results_nvars(m), hl_results_nsamples(m));
    return s;
}

/* Usage checks between options. 0 after reporting one. */
static int check_args(const run_args *a)
{
    static const char *const cmd = "run";
    const char *model = a->pos.v[0];
    if (a->json_out && a->csv_out && strcmp(a->json_out, "-") == 0 &&
        strcmp(a->csv_out, "-") == 0)
        return !hl_cli_usage_error(cmd, "-o - and --csv - cannot both use standard output");
    if (a->json_out && a->csv_out && strcmp(a->json_out, "-") != 0 &&
        strcmp(a->json_out, a->csv_out) == 0)
        return !hl_cli_usage_error(cmd, "-o and --csv name the same file '%s'", a->json_out);
    const char *outs[2] = {a->json_out, a->csv_out};
    for (int k = 0; k < 2; k++)
        if (outs[k] && hl_same_file(outs[k], model))
            return !hl_cli_usage_error(
                cmd, "the output file '%s' is the model itself; choose another name", outs[k]);
    if (a->mat_version_text) {
        if (strcmp(a->mat_version_text, "5") == 0)
            ((run_args *)a)->mat_version = 5;
        else if (strcmp(a->mat_version_text, "7.3") == 0)
            ((run_args *)a)->mat_version = 73;
        else
            return !hl_cli_usage_error(cmd, "--mat-version: expected 5 or 7.3, not '%s'",
                                       a->mat_version_text);
    }
    if (a->stream) {
        const char *one = a->json_out ? a->json_out : a->csv_out;
        if (!one || (a->json_out && a->csv_out))
            return !hl_cli_usage_error(cmd, "--stream writes one output file: -o FILE.csv, "
                                            "-o FILE.mat or --csv FILE");
        if (a->json_out && hl_results_format_of(a->json_out) == HL_RESULTS_JSON)
            return !hl_cli_usage_error(cmd, "--stream: JSON results cannot be streamed; "
                                            "use a CSV file or a MAT-file (-o FILE.mat)");
        if (a->mat_version == 5)
            return !hl_cli_usage_error(cmd, "--stream: a streamed MAT-file is version 7.3");
    }
    if (a->exact_threads && !a->has_threads)
        return !hl_cli_usage_error(cmd, "--exact-threads needs --threads N");
    return 1;
}

static int run(const hl_cli *cli, void *vargs)
{
    run_args *a = vargs;
    if (!check_args(a))
        return HL_EXIT_USAGE;
    const char *model = a->pos.v[0];
    hl_diag *d = hl_diag_create();
    hl_override *sets = calloc(a->sets.n + 1, sizeof *sets);
    char **srcs = calloc(a->sets.n + 1, sizeof *srcs);
    size_t nlogs = 0;
    char **logs = hl_cli_split_names(&a->logs, &nlogs);
    hl_job *job = NULL;
    hl_model *m = NULL;
    hl_results_stream *st = NULL;
    int code = HL_EXIT_FAILED;
    if (!d || !sets || !srcs || !logs) {
        fputs("hoplite run: out of memory\n", stderr);
        goto done;
    }
    /* An override's "file" is the argument itself, so every message about it, now or when
     * the value is evaluated at init, names it: "--set orifice.Kc=abc: ...". */
    for (size_t k = 0; k < a->sets.n; k++) {
        size_t n = strlen(a->sets.v[k]) + sizeof "--set ";
        if (!(srcs[k] = malloc(n))) {
            fputs("hoplite run: out of memory\n", stderr);
            goto done;
        }
        snprintf(srcs[k], n, "--set %s", a->sets.v[k]);
        sets[k].value = a->sets.v[k];
        sets[k].where = hl_where_file(srcs[k], 0);
    }
    hl_job_opts o = hl_cli_job_opts(cli, model);
    o.has_stop = a->has_stop;
    o.stop = a->stop;
    o.has_step = a->has_step;
    o.step = a->step;
    o.has_samples = a->has_samples;
    o.samples = a->samples;
    o.overrides = sets;
    o.noverrides = a->sets.n;
    o.logs = (const char *const *)logs;
    o.nlogs = nlogs;
    o.logs_where = hl_where_file("--log", 0);
    if (a->has_threads)
        o.run.threads = (int)a->threads;
    o.run.exact_threads = a->exact_threads;

    /* One CSV or MAT-file output may take the samples as the run makes them: always with
     * --stream, else only when the whole run would not fit in the results memory. */
    char run_id[HL_RUN_ID_SIZE];
    hl_results_meta meta = {{0}, d, hl_run_id_make(run_id)};
    const char *spath = a->csv_out && !a->json_out ? a->csv_out
                        : a->json_out && !a->csv_out &&
                                  hl_results_format_of(a->json_out) != HL_RESULTS_JSON
                            ? a->json_out
                            : NULL;
    hl_write_opts swo = {a->csv_out ? HL_RESULTS_CSV : HL_RESULTS_AUTO,
                         hl_results_format_of(spath) == HL_RESULTS_MAT ? 73 : 0, a->sync};
    hl_results_sink sink = {0};
    if (spath && hl_results_stream_open(spath, &swo, &meta, &st, d) != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = HL_EXIT_OUTPUT;
        goto done;
    }
    if (st) {
        sink = *hl_results_stream_sink(st);
        sink.only_if_needed = !a->stream;
        o.run.sink = &sink;
    }
    catch_signals();
    hl_status s = hl_job_create(&o, d, &job);
    if (s == HL_OK)
        s = hl_job_load(job, NULL, 0, d, &m, NULL);
    if (s == HL_OK)
        s = hl_job_init(job, m);
    /* now that every input file is known (netlist, subsystem files, tables, plug-ins):
     * no output may replace one, refused before the run */
    const char *files[2] = {a->json_out, a->csv_out};
    for (int k = 0; s == HL_OK && k < 2; k++) {
        long in = files[k] ? hl_model_find_input(m, files[k]) : -1;
        if (in >= 0) {
            const char *what = NULL, *read = hl_model_input(m, (size_t)in, &what);
            hl_cli_print_diag(d, stderr);
            code = hl_cli_usage_error("run",
                                      "the output file '%s' is one of the model's inputs (the "
                                      "%s '%s'); choose another name",
                                      files[k], what, read);
            goto done;
        }
    }
    if (s != HL_OK) {
        hl_cli_print_diag(d, stderr);
        code = hl_cli_exit_code(s);
        goto done;
    }
    if (!check_units(a, m, hl_job_registry(job))) {
        code = HL_EXIT_USAGE;
        goto done;
    }
    size_t warned = hl_cli_count_warnings(d);
    if (a->strict && warned) {
        hl_cli_print_diag(d, stderr);
        fprintf(stderr, "hoplite run: --strict: %zu warning%s treated as errors; nothing was run\n",
                warned, warned == 1 ? "" : "s");
        code = HL_EXIT_FAILED;
        goto done;
    }
    int streamed = hl_results_streamed(m);
    if (st && !streamed) {
        hl_results_stream_abort(st); /* it fits in memory: written at the end */
        st = NULL;
    }
    meta.settings = *hl_model_settings(m);
    progress_line pl = {.shown = 0.0, .tty = isatty(STDERR_FILENO), .stream = st};
    hl_status srun = hl_job_run(m, show_progress, &pl);
    if (pl.shown > 0.0)
        fprintf(stderr, "\r%70s\r", "");

    hl_status sout = HL_OK;
    if (streamed) {
        size_t n = hl_results_stream_samples(st);
        hl_diag_add(d, HL_OK, HL_LEVEL_INFO, hl_where_none(),
                    "%zu samples of %zu variables were streamed to '%s' as the run went "
                    "(memory flat)%s",
                    n, hl_results_nvars(m), spath,
                    a->stream ? "" : "; the whole run would not fit in --max-memory");
        sout = hl_results_stream_close(st, m, d);
        st = NULL;
    } else {
        if (a->json_out)
            sout = write_output(a->json_out, m, &meta, HL_RESULTS_AUTO, a, pl.tty, d);
        if (a->csv_out) {
            hl_status sc = write_output(a->csv_out, m, &meta, HL_RESULTS_CSV, a, pl.tty, d);
            if (sout == HL_OK)
                sout = sc;
        }
    }
    if (!a->json_out && !a->csv_out)
        print_summary(stdout, m, model, &meta.settings, a, hl_job_registry(job));
    if (fflush(stdout) != 0 && sout == HL_OK)
        sout = hl_diag_error(d, HL_ERR_WRITE, hl_where_none(), "cannot write to standard output");
    if (srun == HL_ERR_STOPPED && run_signal) {
        /* one line says where it stopped, instead of the job layer's warning */
        for (size_t i = 0; i < hl_diag_count(d); i++)
            if (hl_diag_get(d, i)->status != HL_ERR_STOPPED)
                hl_cli_print_msg(hl_diag_get(d, i), stderr);
        char outs[2 * PATH_MAX + 64];
        if (a->json_out && a->csv_out)
            snprintf(outs, sizeof outs, "the results so far are in %s and %s", a->json_out,
                     a->csv_out);
        else if (a->json_out || a->csv_out)
            snprintf(outs, sizeof outs, "the results so far are in %s",
                     a->json_out ? a->json_out : a->csv_out);
        else
            snprintf(outs, sizeof outs, "the summary is of the results so far");
        fprintf(stderr,
                "hoplite run: interrupted by %s at t = %.9g s, after %ld of %ld steps; %s, "
                "marked incomplete\n",
                run_signal == SIGINT ? "SIGINT" : "SIGTERM", hl_model_time(m),
                hl_model_steps_done(m), hl_model_steps_total(m), outs);
        code = sout != HL_OK ? hl_cli_exit_code(sout) : 128 + run_signal;
        goto done;
    }
    hl_cli_print_diag(d, stderr);
    /* a streamed write that failed stopped the run: the failure is the write's */
    code = hl_cli_exit_code(sout == HL_ERR_WRITE ? sout : srun != HL_OK ? srun : sout);
    if (code == HL_EXIT_OK && a->strict && hl_cli_count_warnings(d)) {
        fprintf(stderr, "hoplite run: --strict: warnings during the run treated as errors\n");
        code = HL_EXIT_FAILED;
    }
done:
    hl_results_stream_abort(st);
    if (m)
        hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    for (size_t k = 0; srcs && k < a->sets.n; k++)
        free(srcs[k]);
    free(srcs);
    free(sets);
    hl_cli_names_free(logs, nlogs);
    return code;
}

const hl_cli_cmd hl_cmd_run = {
    "run",
    "MODEL [options]",
    "run a netlist and write its results",
    "Load the netlist MODEL, run it from start to stop and write the results.\n"
    "A MODEL ending in .hmf is a Hopsan model, imported first (docs/import.md).\n"
    "Without -o or --csv a short summary (final, min and max of each logged\n"
    "variable) is printed to standard output.",
    run_opts,
    1,
    1,
    offsetof(run_args, pos),
    "missing MODEL (a netlist file)",
    "Output files are written atomically (to FILE.tmp.PID, then renamed): a run that\n"
    "fails to load leaves an existing FILE untouched. A run that fails midway (NaN)\n"
    "writes what it logged, marked \"complete\": false, and exits 1. A symbolic link\n"
    "is followed; a device or FIFO (/dev/stdout) is written in place; an output that\n"
    "is one of the model's own files is refused. Ctrl-C (SIGINT) or SIGTERM stops the\n"
    "run: the results so far are written, marked incomplete; exit 130 or 143. A file\n"
    "that cannot be written exits 4.",
    sizeof(run_args),
    NULL,
    run,
};
