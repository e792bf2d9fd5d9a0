/* hoplite benchmark: what `hoplite check` costs as a model grows (issue 25, "Cost must grow
 * no faster than the input"). For each N, the netlist of a chain of about N components
 * (tests/support/chain_netlist.h) is read from memory, checked (hl_model_check) and
 * destroyed, R times; prints the median of each phase in ms, the microseconds per
 * component of read + check, and the process's peak resident memory so far.
 *
 *   bench_check [--reps R] [--kind hydraulic|signal|mixed] [--reverse] [--name-length L]
 *               N...
 *   bench_check --netlist N [--kind ...] [--reverse] [--name-length L] > chain.xml
 *
 * --netlist writes the netlist instead, for timing the whole command:
 * `time build/tools/hoplite check chain.xml`. Cost that grows linearly keeps the
 * microseconds per component flat from N = 10^3 to 10^5.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include <hoplite/hoplite.h>
#include <hoplite/library.h>
#include <hoplite/netlist.h>

#include "chain_netlist.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int usage(const char *arg)
{
    fprintf(stderr, "bench_check: unexpected argument '%s'\n"
                    "usage: bench_check [--reps R] [--kind hydraulic|signal|mixed] "
                    "[--reverse] [--name-length L] [--netlist] N...\n",
            arg);
    return 2;
}

enum { MAX_REPS = 64, MAX_NS = 16 };

int main(int argc, char **argv)
{
    int reps = 3, reverse = 0, netlist_only = 0;
    size_t name_len = 0, ns[MAX_NS];
    int nn = 0;
    chain_kind kind = CHAIN_MIXED;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--reps") == 0 && i + 1 < argc) {
            reps = atoi(argv[++i]);
            if (reps < 1 || reps > MAX_REPS)
                return usage(argv[i]);
        } else if (strcmp(a, "--kind") == 0 && i + 1 < argc) {
            const char *k = argv[++i];
            if (strcmp(k, "hydraulic") == 0)
                kind = CHAIN_HYDRAULIC;
            else if (strcmp(k, "signal") == 0)
                kind = CHAIN_SIGNAL;
            else if (strcmp(k, "mixed") == 0)
                kind = CHAIN_MIXED;
            else
                return usage(k);
        } else if (strcmp(a, "--reverse") == 0) {
            reverse = 1;
        } else if (strcmp(a, "--netlist") == 0) {
            netlist_only = 1;
        } else if (strcmp(a, "--name-length") == 0 && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (end == argv[i] || *end || v < 0 || v > 100000)
                return usage(argv[i]);
            name_len = (size_t)v;
        } else {
            char *end;
            long v = strtol(a, &end, 10);
            if (end == a || *end || v < 1 || v > 10000000 || nn == MAX_NS)
                return usage(a);
            ns[nn++] = (size_t)v;
        }
    }
    if (nn == 0)
        return usage("(no N)");
    if (netlist_only) {
        size_t len;
        char *text = chain_netlist(ns[0], kind, reverse, name_len, &len);
        if (!text)
            return 1;
        fwrite(text, 1, len, stdout);
        free(text);
        return 0;
    }
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    if (!r || hl_library_register(r, d) != HL_OK) {
        fprintf(stderr, "cannot create the registry\n");
        return 1;
    }
    printf("%10s %12s %10s %10s %10s %12s %10s\n", "N", "components", "read ms", "check ms",
           "free ms", "us/comp", "peak MB");
    int status = 0;
    for (int k = 0; k < nn; k++) {
        size_t len;
        char *text = chain_netlist(ns[k], kind, reverse, name_len, &len);
        if (!text)
            return 1;
        double tr[MAX_REPS], tc[MAX_REPS], tf[MAX_REPS];
        size_t ncomp = 0;
        for (int rep = 0; rep < reps; rep++) {
            hl_diag_clear(d);
            hl_model *m = NULL;
            double t0 = now_s();
            hl_status s = hl_netlist_read_memory(r, text, len, "chain.xml", NULL, d, &m);
            double t1 = now_s();
            if (s == HL_OK)
                s = hl_model_check(m);
            double t2 = now_s();
            ncomp = m ? hl_model_root_c(m)->ncomps : 0;
            hl_model_destroy(m);
            double t3 = now_s();
            if (s != HL_OK) {
                for (size_t i = 0; i < hl_diag_count(d); i++) {
                    char buf[1024];
                    hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
                    fprintf(stderr, "%s\n", buf);
                }
                status = 1;
                break;
            }
            tr[rep] = t1 - t0;
            tc[rep] = t2 - t1;
            tf[rep] = t3 - t2;
        }
        free(text);
        if (status)
            break;
        double mr = median(tr, reps), mc = median(tc, reps), mf = median(tf, reps);
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        printf("%10zu %12zu %10.1f %10.1f %10.1f %12.2f %10.1f\n", ns[k], ncomp, 1e3 * mr,
               1e3 * mc, 1e3 * mf, 1e6 * (mr + mc) / (double)(ncomp ? ncomp : 1),
               (double)ru.ru_maxrss / 1024.0);
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return status;
}
