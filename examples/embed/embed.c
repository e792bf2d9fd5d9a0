/* hoplite embedding example: the simulator as a library (docs/api.md).
 *
 *   embed MODEL [--plugin PLUGIN.so]...
 *
 * MODEL is examples/step-response/model.xml: a pressure step charging an oil volume
 * through a laminar orifice, a first-order response with the time constant
 * tau = V / (beta_e * Kc). The program loads it through the job layer (hoplite/job.h), runs
 * it twice with the orifice coefficient set to 1e-11 and to 2e-11 m^3/(s Pa) (a parameter
 * override per load), finds tau in each run's results as the time the pressure takes to
 * cover 1 - 1/e of the step, and prints it with the analytic value. A run is followed with
 * a progress function. Plug-ins given with --plugin are loaded into the job's registry and
 * their types listed. Every message of the library is printed here: the library prints
 * nothing itself. Exit 0 when both time constants are within 1 % of the analytic ones.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <hoplite/job.h>

/* Print every message of d, one per line. */
static void print_diag(const hl_diag *d)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char line[1024];
        hl_msg_format(hl_diag_get(d, i), line, sizeof line);
        fprintf(stderr, "%s\n", line);
    }
}

/* Called by hl_job_run between chunks of steps: counts the calls (returning 0 goes on). */
static int on_progress(void *ctx, const hl_progress *p)
{
    (void)p;
    ++*(long *)ctx;
    return 0;
}

/* The value of parameter `name` of an initialised model (SI), NaN when it has none. */
static double param(const hl_model *m, const char *name)
{
    for (size_t i = 0; i < hl_model_nparams(m); i++)
        if (strcmp(hl_model_param_name(m, i), name) == 0)
            return hl_model_param_value(m, i);
    return NAN;
}

/* One run with kc = value: load, init, run, then tau from the logged pressure. */
static int run_once(hl_job *job, const char *kc, double *tau, double *tau_analytic,
                    long *calls, hl_diag *d)
{
    hl_override set = {"kc", kc, hl_where_file("embed.c", 0)};
    hl_model *m = NULL;
    hl_status s = hl_job_load(job, &set, 1, d, &m, NULL);
    if (s == HL_OK)
        s = hl_job_init(job, m);
    if (s == HL_OK)
        s = hl_job_run(m, on_progress, calls);
    long ip = s == HL_OK ? hl_results_find(m, "gauge.out") : -1;
    if (ip < 0) {
        print_diag(d);
        hl_model_destroy(m);
        return 0;
    }
    const double *t = hl_results_time(m), *p = hl_results_values(m, (size_t)ip);
    size_t n = hl_results_nsamples(m);
    double p0 = param(m, "command.y_0"), step = param(m, "command.y_A");
    double t_step = param(m, "command.t_step"), target = p0 + step * (1.0 - exp(-1.0));
    *tau_analytic = param(m, "chamber.V") / (param(m, "chamber.beta_e") * param(m, "orifice.Kc"));
    *tau = NAN;
    for (size_t i = 1; i < n && isnan(*tau); i++)
        if (p[i - 1] < target && p[i] >= target) /* linear between the two samples */
            *tau = t[i - 1] + (target - p[i - 1]) / (p[i] - p[i - 1]) * (t[i] - t[i - 1]) -
                   t_step;
    hl_model_destroy(m);
    return 1;
}

int main(int argc, char **argv)
{
    const char *model = NULL, *plugins[16];
    size_t nplugins = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--plugin") == 0 && i + 1 < argc && nplugins < 16)
            plugins[nplugins++] = argv[++i];
        else if (!model && argv[i][0] != '-')
            model = argv[i];
        else {
            fprintf(stderr, "usage: embed MODEL [--plugin PLUGIN.so]...\n");
            return 2;
        }
    }
    if (!model) {
        fprintf(stderr, "usage: embed MODEL [--plugin PLUGIN.so]...\n");
        return 2;
    }
    hl_diag *d = hl_diag_create();
    hl_job_opts o = hl_job_opts_default();
    o.model = model;
    o.plugins = plugins;
    o.nplugins = nplugins;
    hl_job *job = NULL;
    if (!d || hl_job_create(&o, d, &job) != HL_OK) {
        print_diag(d);
        hl_diag_destroy(d);
        return 1;
    }
    const hl_registry *reg = hl_job_registry(job);
    for (size_t i = 0; i < hl_registry_count(reg); i++) {
        const hl_type *t = hl_registry_at(reg, i);
        const char *origin = hl_registry_origin(reg, t->name);
        if (origin && strcmp(origin, "built-in") != 0)
            printf("plug-in type %s from %s\n", t->name, origin);
    }
    static const char *const kcs[2] = {"1e-11", "2e-11"};
    int ok = 1;
    for (int k = 0; k < 2; k++) {
        double tau = NAN, tau_a = NAN;
        long calls = 0;
        if (!run_once(job, kcs[k], &tau, &tau_a, &calls, d)) {
            ok = 0;
            break;
        }
        double err = fabs(tau / tau_a - 1.0);
        printf("kc = %s m^3/(s Pa): tau = %.5f s from the results, %.5f s analytic "
               "(%.2f %% apart); %ld progress calls\n",
               kcs[k], tau, tau_a, 100.0 * err, calls);
        ok = ok && err <= 0.01 && calls > 0;
    }
    print_diag(d); /* warnings and notes of the runs, if any */
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return ok ? 0 : 1;
}
