/* hoplite benchmark: a chain of N volume-orifice pairs (pressure source -> [laminar orifice
 * -> volume] x N -> orifice -> tank), stepped for a fixed number of steps with 1 and 2
 * threads. Prints nanoseconds per component-step and steps per second.
 *
 *   bench_chain [N ...] [--steps S] [--threads T ...] [--check K]
 *
 * --check K: hl_run_opts.check_every (default 0, the kernel's default: a full NaN/Inf scan
 * after a step that raised an IEEE exception flag, and every 32 steps; 1: every step).
 *
 * Default: N = 10, 100, 1000; threads 1 and 2; steps chosen so each case runs ~0.3 s.
 * Threads are as requested (the kernel's small-model rule is bypassed: exact_threads) and
 * also in "auto" mode, where the kernel picks the count; the auto figure is what users get.
 * Logging: 2 variables, 100 samples, so the figure is the stepping cost.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/hoplite.h>

#include <hoplite/library.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static hl_model *build(hl_registry *r, hl_diag *d, int n, long steps)
{
    hl_model *m = hl_model_create(r, "chain", d);
    hl_def_system *root = hl_model_root(m);
    hl_where w = hl_where_none();
    hl_def_comp *c = NULL;
    hl_def_add_component(m, root, "hydraulic.pressure_source", "src", w, &c);
    hl_def_set_param(m, c, "p", "100 bar", w);
    char prev[64] = "src.P1", a[64], b[64], on[32], vn[32];
    for (int i = 0; i < n; i++) {
        snprintf(on, sizeof on, "o%d", i);
        snprintf(vn, sizeof vn, "v%d", i);
        hl_def_add_component(m, root, "hydraulic.laminar_orifice", on, w, &c);
        hl_def_set_param(m, c, "Kc", "1e-11", w);
        hl_def_add_component(m, root, "hydraulic.volume", vn, w, &c);
        hl_def_set_param(m, c, "V", "0.5 L", w);
        snprintf(a, sizeof a, "%s.P1", on);
        hl_def_add_connect(m, root, prev, a, w);
        snprintf(a, sizeof a, "%s.P2", on);
        snprintf(b, sizeof b, "%s.P1", vn);
        hl_def_add_connect(m, root, a, b, w);
        snprintf(prev, sizeof prev, "%s.P2", vn);
    }
    hl_def_add_component(m, root, "hydraulic.laminar_orifice", "oend", w, &c);
    hl_def_set_param(m, c, "Kc", "1e-11", w);
    hl_def_add_component(m, root, "hydraulic.tank", "tank", w, &c);
    hl_def_add_connect(m, root, prev, "oend.P1", w);
    hl_def_add_connect(m, root, "oend.P2", "tank.P1", w);
    hl_def_add_log(m, "oend.P2.q", w);
    hl_def_add_log(m, "v0.P1.p", w);
    hl_sim_settings *s = hl_model_settings(m);
    s->start = 0;
    s->step = 1e-5;
    s->stop = (double)steps * 1e-5;
    s->samples = 100;
    return m;
}

static int check_every = 0;

/* Returns ns per component-step, or a negative number on failure. */

static double run_case(hl_registry *r, int n, int threads, int exact, long steps, int *used)
{
    hl_diag *d = hl_diag_create();
    hl_model *m = build(r, d, n, steps);
    hl_run_opts o = hl_run_opts_default();
    o.threads = threads;
    o.exact_threads = exact;
    o.check_every = check_every;
    double ns = -1;
    if (hl_model_init(m, &o) == HL_OK) {
        *used = hl_model_threads_used(m);
        double t0 = now_s();
        if (hl_model_run(m) == HL_OK) {
            double t = now_s() - t0;
            ns = t * 1e9 / ((double)hl_model_steps_done(m) * (double)hl_model_ncomponents(m));
        }
    }
    if (ns < 0)
        for (size_t i = 0; i < hl_diag_count(d); i++) {
            char buf[512];
            hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
            fprintf(stderr, "%s\n", buf);
        }
    hl_model_destroy(m);
    hl_diag_destroy(d);
    return ns;
}

int main(int argc, char **argv)
{
    int ns_list[16], nn = 0;
    int th_list[8], nt = 0;
    long steps_opt = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc)
            steps_opt = atol(argv[++i]);
        else if (strcmp(argv[i], "--check") == 0 && i + 1 < argc)
            check_every = atoi(argv[++i]);
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc && nt < 8)
            th_list[nt++] = atoi(argv[++i]);
        else {
            char *end;
            long v = strtol(argv[i], &end, 10);
            if (end == argv[i] || *end != '\0' || v < 1 || v > 100000 || nn == 16) {
                fprintf(stderr, "bench_chain: unexpected argument '%s'\n"
                                "usage: bench_chain [N ...] [--steps S] [--threads T ...] "
                                "[--check K]  (N: 1 to 100000 pairs, at most 16)\n",
                        argv[i]);
                return 2;
            }
            ns_list[nn++] = (int)v;
        }
    }
    if (nn == 0) {
        ns_list[0] = 10;
        ns_list[1] = 100;
        ns_list[2] = 1000;
        nn = 3;
    }
    if (nt == 0) {
        th_list[0] = 1;
        th_list[1] = 2;
        nt = 2;
    }
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    if (!r || hl_library_register(r, d) != HL_OK) {
        fprintf(stderr, "cannot create the registry\n");
        return 1;
    }
    printf("%-6s %-6s %-8s %-8s %10s %14s %14s\n", "pairs", "comps", "threads", "mode",
           "steps", "ns/comp-step", "steps/s");
    int fail = 0;
    for (int i = 0; i < nn; i++) {
        int n = ns_list[i];
        long ncomp = 2L * n + 3;
        /* about 0.3 s at 3 ns per component-step */
        long steps = steps_opt > 0 ? steps_opt : (long)(1e8 / (double)ncomp);
        if (steps < 1000)
            steps = 1000;
        for (int k = 0; k < nt; k++) {
            for (int exact = 1; exact >= 0; exact--) {
                if (!exact && th_list[k] == 1)
                    continue;
                int used = 0;
                double ns = run_case(r, n, th_list[k], exact, steps, &used);
                if (ns < 0) {
                    fail = 1;
                    continue;
                }
                printf("%-6d %-6ld %d (%d)   %-8s %10ld %14.2f %14.0f\n", n, ncomp, th_list[k],
                       used, exact ? "exact" : "auto", steps, ns, 1e9 / (ns * (double)ncomp));
            }
        }
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return fail;
}
