/* tests/robust — allocation-failure walk (docs/robustness.md, "Fault injection").
 *
 * Each test takes one piece of work (make the registry; read, initialise, run and write
 * back a real model; import a Hopsan model and run it) and repeats it with the n-th
 * allocation failing, for n = 1, 2, ... until a repetition makes fewer than n allocations
 * (hoplite/alloc.h: hl_alloc_fail_at). libxml2 allocates through the same hook
 * (xmlMemSetup), so the XML parsing is walked too. Every repetition must:
 *   - fail with a status and an error message (or the status HL_ERR_NOMEM itself, when
 *     the message is what could not be allocated); the walk counts how many of those say
 *     that memory ran out and prints the others' first lines: where an allocation failure
 *     is reported as something else (a unit error, when udunits' dimension arithmetic
 *     cannot tell "incompatible" from "no memory"), or
 *   - succeed with exactly the results of the run without injection (FNV hash of every
 *     logged value): a failure may be absorbed (a message that could not be stored) but
 *     must never change a result;
 * and never crash. Leaks are LeakSanitizer's part: the sanitizer build runs these tests
 * and any leak of any repetition fails them. The "sticky" variants make every allocation
 * from the n-th on fail (a process that ran out of memory for good): then only a
 * non-OK status and no crash or leak are required, since no message can be stored.
 */
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <libxml/parser.h>
#include <libxml/xmlmemory.h>

#include <hoplite/hmf.h>
#include <hoplite/library.h>
#include <hoplite/netlist.h>
#include "testkit.h"

#ifndef MODELS_DIR
#error "MODELS_DIR must name tests/robust/models"
#endif

typedef hl_status (*work_fn)(const hl_registry *reg, hl_diag *d, unsigned long long *hash);

/* Read, check the written-back text, initialise (1 thread: injection counts this thread's
 * allocations), run, hash, destroy. */
static hl_status run_model(hl_model *m, hl_diag *d, unsigned long long *hash)
{
    char *text = NULL;
    hl_status s = hl_netlist_write_memory(m, &text, NULL, d);
    free(text);
    hl_run_opts o = hl_run_opts_default();
    o.threads = 1;
    o.exact_threads = 1;
    if (s == HL_OK)
        s = hl_model_init(m, &o);
    if (s == HL_OK)
        s = hl_model_run(m);
    if (s == HL_OK && !hl_model_complete(m))
        s = HL_ERR_INTERNAL;
    if (s == HL_OK)
        *hash = hl_results_hash(m);
    hl_model_destroy(m);
    return s;
}

static hl_status work_netlist(const char *file, const hl_registry *reg, hl_diag *d,
                              unsigned long long *hash)
{
    hl_model *m = NULL;
    hl_status s = hl_netlist_read(reg, file, NULL, d, &m);
    return s == HL_OK ? run_model(m, d, hash) : s;
}

static hl_status work_faults(const hl_registry *reg, hl_diag *d, unsigned long long *hash)
{
    return work_netlist(MODELS_DIR "/faults.xml", reg, d, hash);
}

static hl_status work_step_response(const hl_registry *reg, hl_diag *d,
                                    unsigned long long *hash)
{
    return work_netlist(EXAMPLES_DIR "/step-response/model.xml", reg, d, hash);
}

static hl_status work_hmf(const hl_registry *reg, hl_diag *d, unsigned long long *hash)
{
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    hl_status s = hl_hmf_read(reg, IMPORT_DIR "/tank_fill.hmf", d, &m, &info);
    if (s == HL_OK) {
        char *name = NULL;
        s = hl_hmf_resolve(info, "Hydraulic_Volume#P1#Pressure", &name, d);
        free(name);
        /* a name the model does not have: the failure path allocates too */
        if (s == HL_OK && hl_hmf_resolve(info, "Nothing#P1#Pressure", &name, d) == HL_OK)
            s = HL_ERR_INTERNAL;
    }
    hl_hmf_info_free(info);
    return s == HL_OK ? run_model(m, d, hash) : (hl_model_destroy(m), s);
}

static hl_status work_registry(const hl_registry *reg, hl_diag *d, unsigned long long *hash)
{
    (void)reg;
    hl_registry *r = hl_registry_create(d);
    if (!r)
        return hl_diag_errors(d) ? hl_diag_get(d, 0)->status : HL_ERR_NOMEM;
    hl_status s = hl_library_register(r, d);
    *hash = hl_registry_count(r);
    hl_registry_destroy(r);
    return s;
}

static int said_memory(const hl_diag *d, hl_status s)
{
    if (s == HL_ERR_NOMEM)
        return 1;
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        const hl_msg *msg = hl_diag_get(d, i);
        if (msg->status == HL_ERR_NOMEM || (msg->text && strstr(msg->text, "memory")))
            return 1;
    }
    return 0;
}

static int walk(const char *what, work_fn fn, int sticky)
{
    hl_diag *rd = hl_diag_create();
    hl_registry *reg = hl_registry_create(rd);
    ENSURE(reg && hl_library_register(reg, rd) == HL_OK);
    unsigned long long ref = 0;
    ENSURE_OK(fn(reg, rd, &ref), rd);
    long n = 1, absorbed = 0, reported = 0, other = 0;
    for (;; n++) {
        hl_diag *d = hl_diag_create();
        ENSURE(d);
        unsigned long long h = 0;
        hl_alloc_fail_at(n, sticky);
        hl_status s = fn(reg, d, &h);
        long failed = hl_alloc_failed(), count = hl_alloc_count();
        hl_alloc_fail_at(0, 0);
        if (failed == 0) {
            /* walked past the last allocation: the work ran unharmed */
            if (s != HL_OK || h != ref)
                tk_print_diag(d);
            ENSURE(s == HL_OK && h == ref);
            hl_diag_destroy(d);
            break;
        }
        if (s == HL_OK) {
            if (h != ref) {
                fprintf(stderr, "%s: allocation %ld of %ld failed and the run succeeded with "
                                "different results\n", what, n, count);
                tk_print_diag(d);
            }
            ENSURE(h == ref);
            absorbed++;
        } else {
            if (!sticky && s != HL_ERR_NOMEM && hl_diag_errors(d) == 0) {
                fprintf(stderr, "%s: allocation %ld failed: %s without any message\n", what,
                        n, hl_status_name(s));
                ENSURE(0);
            }
            if (!sticky && !said_memory(d, s)) {
                char line[300];
                hl_msg_format(hl_diag_get(d, 0), line, sizeof line);
                if (other < 5 || other % 200 == 0)
                    fprintf(stderr, "  allocation %ld: reported as %s: %s\n", n,
                            hl_status_name(s), line);
                other++;
            }
            reported++;
        }
        hl_diag_destroy(d);
    }
    fprintf(stderr, "%s%s: %ld allocations walked: %ld failures reported (%ld of them as "
                    "something other than out of memory), %ld absorbed with identical "
                    "results\n", what, sticky ? " (sticky)" : "", n - 1, reported, other,
            absorbed);
    hl_registry_destroy(reg);
    hl_diag_destroy(rd);
    return 0;
}

static int test_registry(void) { return walk("registry", work_registry, 0); }
static int test_faults(void) { return walk("faults.xml", work_faults, 0); }
static int test_faults_sticky(void) { return walk("faults.xml", work_faults, 1); }
static int test_step_response(void) { return walk("step-response", work_step_response, 0); }
static int test_hmf(void) { return walk("tank_fill.hmf", work_hmf, 0); }

/* The hook itself: counts, fails exactly the n-th (or from the n-th on), and is off at 0. */
static int test_hook(void)
{
    hl_alloc_fail_at(2, 0);
    void *a = hl_malloc(8), *b = hl_malloc(8), *c = hl_strdup("x");
    ENSURE(a && !b && c && hl_alloc_count() == 3 && hl_alloc_failed() == 1);
    void *r = hl_realloc(a, 64);
    ENSURE(r);
    free(r);
    free(c);
    hl_alloc_fail_at(1, 1);
    void *p = hl_calloc(2, 8), *q = hl_malloc(1);
    ENSURE(!p && !q && hl_alloc_failed() == 2);
    char *keep = malloc(4);
    ENSURE(keep);
    strcpy(keep, "abc");
    ENSURE(hl_realloc(keep, 100) == NULL && strcmp(keep, "abc") == 0); /* p untouched */
    free(keep);
    hl_alloc_fail_at(0, 0);
    void *z = hl_malloc(0);
    ENSURE(z && hl_alloc_count() == 0);
    free(z);
    return 0;
}

static const tk_test tests[] = {{"fault_hook", test_hook},
                                {"fault_registry", test_registry},
                                {"fault_faults", test_faults},
                                {"fault_faults_sticky", test_faults_sticky},
                                {"fault_step_response", test_step_response},
                                {"fault_hmf", test_hmf},
                                {NULL, NULL}};

/* libxml2 reports some out-of-memory failures to no parser context, only to its generic
 * handler (which prints): keep the walk's output readable. */
static void quiet(void *ctx, const char *fmt, ...)
{
    (void)ctx;
    (void)fmt;
}

int main(int argc, char **argv)
{
    /* libxml2 allocates through the hook too; set before any parser use. */
    xmlMemSetup(free, hl_malloc, hl_realloc, hl_strdup);
    xmlSetGenericErrorFunc(NULL, quiet);
    xmlInitParser();
    int r = tk_main(argc, argv, tests);
    xmlCleanupParser();
    return r;
}
