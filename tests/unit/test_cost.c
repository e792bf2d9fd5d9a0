/* hoplite test: the cost of reading and checking a model grows no faster than the model
 * (issue 25, "Cost must grow no faster than the input"), and names have no length limit.
 *
 * The test is linked with -Wl,--wrap=strcmp, so every string comparison made by hoplite's
 * own code (the kernel, the netlist reader and the components, linked statically) is
 * counted: a name looked up by a linear search costs comparisons in proportion to the
 * model, a lookup in a hash map a constant number. The count per component is compared
 * between a chain of 2,000 and one of 20,000 components; linear cost keeps it the same,
 * a linear search inside a loop over components multiplies it by ten. Work that compares
 * no strings (the sort of the S group) is caught by the 100,000-component case, which must
 * take less than 20 times the processor time measured on the 2-core CI machine (read +
 * check of the mixed chain, cold: 1.4 s, and 5.3 s in the AddressSanitizer build; the
 * quadratic sort took 45 s). Processor time, not wall time: other jobs on the machine
 * stretch the latter.
 */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/library.h>
#include <hoplite/netlist.h>

#include "chain_netlist.h"
#include "testkit.h"

int __real_strcmp(const char *a, const char *b);
int __wrap_strcmp(const char *a, const char *b);

static long compares;

int __wrap_strcmp(const char *a, const char *b)
{
    compares++;
    return __real_strcmp(a, b);
}

/* The processor time of this process so far, s. */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 20 times what the 100,000-component read and check took here (see the top). */
#if defined(__SANITIZE_ADDRESS__)
#define CHECK_100K_BOUND_S (20.0 * 5.3)
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CHECK_100K_BOUND_S (20.0 * 5.3)
#endif
#endif
#ifndef CHECK_100K_BOUND_S
#define CHECK_100K_BOUND_S (20.0 * 1.4)
#endif

/* Read the chain of about n components and check it; *ncomp: how many it has. Returns
 * the string comparisons made, or -1 on failure. */
static long read_and_check(hl_registry *r, size_t n, chain_kind kind, size_t name_len,
                           size_t *ncomp)
{
    size_t len;
    char *text = chain_netlist(n, kind, 1, name_len, &len);
    if (!text)
        return -1;
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    compares = 0;
    hl_status s = hl_netlist_read_memory(r, text, len, "chain.xml", NULL, d, &m);
    if (s == HL_OK) {
        *ncomp = hl_model_root_c(m)->ncomps;
        s = hl_model_check(m);
    }
    long k = compares;
    if (s != HL_OK)
        tk_print_diag(d);
    hl_model_destroy(m);
    hl_diag_destroy(d);
    free(text);
    return s == HL_OK ? k : -1;
}

static hl_registry *registry(hl_diag **d)
{
    *d = hl_diag_create();
    hl_registry *r = hl_registry_create(*d);
    if (!r || hl_library_register(r, *d) != HL_OK) {
        tk_print_diag(*d);
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

static int test_compares_linear(void)
{
    hl_diag *d;
    hl_registry *r = registry(&d);
    ENSURE(r);
    static const chain_kind kinds[] = {CHAIN_HYDRAULIC, CHAIN_SIGNAL, CHAIN_MIXED};
    static const char *const names[] = {"hydraulic", "signal", "mixed"};
    for (int k = 0; k < 3; k++) {
        size_t n1 = 0, n2 = 0;
        long c1 = read_and_check(r, 2000, kinds[k], 0, &n1);
        long c2 = read_and_check(r, 20000, kinds[k], 0, &n2);
        ENSURE(c1 > 0 && c2 > 0);
        double per1 = (double)c1 / (double)n1, per2 = (double)c2 / (double)n2;
        fprintf(stderr, "%-9s %6zu components: %9ld string compares (%.1f each); %6zu: %9ld "
                        "(%.1f each)\n",
                names[k], n1, c1, per1, n2, c2, per2);
        /* the same per component, give or take what does not grow with the model */
        ENSURE(per2 < 1.25 * per1);
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

static int test_check_100k(void)
{
    hl_diag *d;
    hl_registry *r = registry(&d);
    ENSURE(r);
    size_t n = 0;
    double t0 = cpu_s();
    long c = read_and_check(r, 100000, CHAIN_MIXED, 0, &n);
    double t = cpu_s() - t0;
    fprintf(stderr, "%zu components read and checked in %.2f s of processor time (bound "
                    "%.0f s)\n",
            n, t, CHECK_100K_BOUND_S);
    ENSURE(c > 0 && n >= 100000);
    ENSURE(t < CHECK_100K_BOUND_S);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

/* Names longer than any buffer: 300 characters in a whole chain, connected, run, logged by
 * their full names and set by them; two names that differ only in their 700th character
 * are two names. */
static int test_long_names(void)
{
    hl_diag *d;
    hl_registry *r = registry(&d);
    ENSURE(r);
    size_t len;
    char *text = chain_netlist(8, CHAIN_MIXED, 0, 300, &len);
    ENSURE(text);
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read_memory(r, text, len, "long.xml", NULL, d, &m), d);
    free(text);
    char name[400], var[420];
    chain_name(name, "v", 1, 300);
    snprintf(var, sizeof var, "%s.V", name);
    ENSURE_OK(hl_model_override(m, var, "2 L", hl_where_none()), d);
    ENSURE_OK(hl_model_override(m, "u.t_step", "0", hl_where_none()), d);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    snprintf(var, sizeof var, "%s.P1.p", name);
    ENSURE(strlen(var) == 305);
    ENSURE(hl_results_find(m, var) >= 0);
    chain_name(name, "g", 3, 300);
    snprintf(var, sizeof var, "%s.out", name);
    long gi = hl_results_find(m, var);
    ENSURE(gi >= 0);
    /* the step (height 1) through four gains of 1 */
    const double *g = hl_results_values(m, (size_t)gi);
    ENSURE_NEAR(g[hl_results_nsamples(m) - 1], 1.0, 0.0);
    int found = 0;
    for (size_t i = 0; i < hl_model_nparams(m); i++) {
        const char *pn = hl_model_param_name(m, i);
        if (strncmp(pn, "v1_", 3) == 0 && strcmp(pn + strlen(pn) - 2, ".V") == 0) {
            ENSURE_NEAR(hl_model_param_value(m, i), 2e-3, 1e-18);
            found = 1;
        }
    }
    ENSURE(found);
    hl_model_destroy(m);

    m = hl_model_create(r, "twins", d);
    ENSURE(m);
    char a[720], b[720];
    chain_name(a, "twin", 0, 700);
    memcpy(b, a, sizeof a);
    b[699] = 'b';
    hl_def_system *root = hl_model_root(m);
    ENSURE_OK(hl_def_add_component(m, root, "signal.gain", a, hl_where_none(), NULL), d);
    ENSURE_OK(hl_def_add_component(m, root, "signal.gain", b, hl_where_none(), NULL), d);
    ENSURE(hl_def_add_component(m, root, "signal.gain", a, hl_where_none(), NULL) ==
           HL_ERR_DUPLICATE);
    ENSURE(root->ncomps == 2);
    hl_model_destroy(m);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {{"compares_linear", test_compares_linear},
                                {"check_100k", test_check_100k},
                                {"long_names", test_long_names},
                                {NULL, NULL}};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
