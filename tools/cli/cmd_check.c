/* hoplite check — load a model and check it (hl_model_check) without running it.
 *
 * Prints every message (warnings included) to stderr; on success one line to stdout. The
 * exit code is the class of the first failure's status (hl_status_exit_code): a malformed
 * or inconsistent netlist is invalid input (3), a component whose init() refuses its
 * parameters is a failed check (1).
 */
#include <math.h>
#include <stddef.h>

#include "cli.h"

typedef struct check_args {
    hl_cli_list pos; /* MODEL */
    int strict;      /* --strict */
    double step;     /* --step, s */
    int has_step;
} check_args;

static const hl_cli_opt check_opts[] = {
    {"--strict", NULL, HL_OPT_FLAG, NULL,
     "treat warnings (a step too large for a component, ...) as\nerrors: exit 1 when there are any",
     offsetof(check_args, strict), HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--step", NULL, HL_OPT_DOUBLE, "DT",
     "check at this time step (> 0) instead of the netlist's, as\n'run --step DT' would run: "
     "seconds, or with a unit ('0.1 ms')",
     offsetof(check_args, step), offsetof(check_args, has_step), 0, HUGE_VAL,
     HL_OPT_ABOVE_MIN | HL_OPT_SECONDS,
     "expected a time step > 0: seconds, or with a unit of time (1e-4, '0.1 ms')", NULL, NULL,
     NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};

static int check(const hl_cli *cli, void *vargs)
{
    const check_args *a = vargs;
    const char *model = a->pos.v[0];
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite check: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_job_opts o = hl_cli_job_opts(cli, model);
    o.has_step = a->has_step;
    o.step = a->step;
    hl_job *job = NULL;
    hl_model *m = NULL;
    hl_status s = hl_job_create(&o, d, &job);
    if (s == HL_OK)
        s = hl_job_load(job, NULL, 0, d, &m, NULL);
    if (s == HL_OK)
        s = hl_job_check(job, m);
    /* the plug-ins opening the model loads (those refused are errors of the load, one at
     * each <plugin> element, so every one the model names is told either way) */
    for (size_t i = 0; job && i < o.nplugins; i++)
        printf("%s: loads plug-in '%s' (--plugin)\n", model, o.plugins[i]);
    for (size_t i = 0; m && i < hl_model_nplugins(m); i++) {
        const hl_def_plugin *p = hl_model_plugin(m, i);
        printf("%s:%d: loads plug-in '%s'\n", p->loc.file ? p->loc.file : model, p->loc.line,
               p->path);
    }
    size_t warnings = hl_cli_count_warnings(d);
    int strict_fail = s == HL_OK && a->strict && warnings;
    if (s == HL_OK && !strict_fail) {
        if (warnings)
            printf("%s: model '%s' checked: no errors, %zu warning%s\n", model,
                   hl_model_name(m), warnings, warnings == 1 ? "" : "s");
        else
            printf("%s: model '%s' checked: no problems found\n", model, hl_model_name(m));
    }
    hl_cli_print_diag(d, stderr);
    if (strict_fail)
        fprintf(stderr, "hoplite check: --strict: %zu warning%s treated as errors\n", warnings,
                warnings == 1 ? "" : "s");
    if (m)
        hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return strict_fail ? HL_EXIT_FAILED : hl_cli_exit_code(s);
}

const hl_cli_cmd hl_cmd_check = {
    "check",
    "MODEL\n(a MODEL ending in .hmf is a Hopsan model, imported first)",
    "load and check a netlist, run nothing",
    "Load the netlist MODEL and check it as 'hoplite run' would before running:\n"
    "the XML, component types, ports and connections (one C and one Q port per\n"
    "power node), parameters (units, expressions, ranges), subsystems, log\n"
    "requests, signal ordering, and each component's initialisation. Nothing is\n"
    "run and nothing is written. Every problem found is printed to standard error,\n"
    "one per line, with the file and line, component or variable it concerns.\n"
    "Standard output lists the plug-ins the model loads: --plugin ones, and\n"
    "those its netlists name (which load only with --allow-plugins or from the\n"
    "--plugin-dir folder; one refused is an error at its <plugin> element).",
    check_opts,
    1,
    1,
    offsetof(check_args, pos),
    "missing MODEL (a netlist file)",
    NULL,
    sizeof(check_args),
    NULL,
    check,
};
