/* hoplite benchmark: Hopsan's own example models, imported from their .hmf files, stepped
 * as Hopsan's command-line simulator would run them (the model's own time step, log
 * samples and log variables). Prints microseconds per step and nanoseconds per
 * component-step, the best of R repetitions of the whole run (init excluded).
 *
 *   bench_models [--reps R] [--steps N | --stop T] [--check K] MODEL.hmf...
 *
 * --steps N: run N steps of the model's own time step (default 300000: the issue's
 * 30 s of the Position Servo at 0.1 ms and 300 s of the Load Sensing System at 1 ms);
 * --stop T: run to T s instead.
 *
 * --check K: hl_run_opts.check_every (default 0, as `hoplite run` does: a full NaN/Inf
 * scan of the node values after a step that raised an IEEE exception flag, before every
 * logged sample and every 32 steps); 1 scans after every step, a large K shows what the
 * scans cost.
 *
 * Reference on this kind of machine (the project brief): Hopsan's CLI runs the Load Sensing
 * System example (53 components) at about 0.67 us per step and the Position Servo
 * (20 components) at about 0.21 us per step.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/hoplite.h>

#include <hoplite/hmf.h>
#include <hoplite/library.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void print_diag(const hl_diag *d)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[1024];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        fprintf(stderr, "%s\n", buf);
    }
}

int main(int argc, char **argv)
{
    int reps = 5;
    double stop = 0;
    long nsteps = 300000;
    int check_every = 0;
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    if (!r || hl_library_register(r, d) != HL_OK) {
        print_diag(d);
        return 1;
    }
    printf("%-28s %6s %9s %8s %12s %16s\n", "model", "comps", "steps", "logged", "us/step",
           "ns/comp-step");
    int fail = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
            reps = atoi(argv[++i]);
            continue;
        }
        if (strcmp(argv[i], "--stop") == 0 && i + 1 < argc) {
            stop = atof(argv[++i]);
            continue;
        }
        if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            nsteps = atol(argv[++i]);
            stop = 0;
            continue;
        }
        if (strcmp(argv[i], "--check") == 0 && i + 1 < argc) {
            check_every = atoi(argv[++i]);
            continue;
        }
        double best = 1e300;
        long steps = 0;
        size_t ncomp = 0, nlog = 0;
        for (int k = 0; k < reps; k++) {
            hl_model *m = NULL;
            hl_diag_clear(d);
            if (hl_hmf_read(r, argv[i], d, &m, NULL) != HL_OK) {
                print_diag(d);
                fail = 1;
                break;
            }
            hl_sim_settings *set = hl_model_settings(m);
            if (stop > 0)
                set->stop = stop;
            else if (nsteps > 0)
                set->stop = set->start + (double)nsteps * set->step;
            hl_run_opts o = hl_run_opts_default();
            o.check_every = check_every;
            if (hl_model_init(m, &o) != HL_OK) {
                print_diag(d);
                hl_model_destroy(m);
                fail = 1;
                break;
            }
            double t0 = now_s();
            hl_status s = hl_model_run(m);
            double t = now_s() - t0;
            if (s != HL_OK) {
                print_diag(d);
                fail = 1;
            }
            steps = hl_model_steps_done(m);
            ncomp = hl_model_ncomponents(m);
            nlog = hl_results_nvars(m);
            if (t < best)
                best = t;
            hl_model_destroy(m);
        }
        if (steps > 0) {
            /* the case folder's name: .../load-sensing-system/model.hmf */
            char name[64];
            const char *end = strrchr(argv[i], '/');
            const char *beg = end;
            while (beg && beg > argv[i] && beg[-1] != '/')
                beg--;
            if (end && beg < end)
                snprintf(name, sizeof name, "%.*s", (int)(end - beg), beg);
            else
                snprintf(name, sizeof name, "%s", argv[i]);
            printf("%-28s %6zu %9ld %8zu %12.3f %16.2f\n", name, ncomp, steps, nlog,
                   best * 1e6 / (double)steps, best * 1e9 / ((double)steps * (double)ncomp));
        }
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return fail;
}
