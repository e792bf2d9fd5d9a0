/* tests/robust — resource limits (docs/robustness.md, "Limits").
 *
 * The results-buffer check happens in hl_model_init, before anything runs: a model whose
 * logged samples would need more than hl_run_opts.max_log_bytes (default 1 GiB) fails with
 * HL_ERR_LIMIT, a message giving the size needed and the limit, and no step taken. A CSV
 * table that names something other than a regular file (a device that never ends, a FIFO
 * that would block, a folder) fails at once with a message. The netlist reader's own
 * limits (file size, depth, elements, components) are tested in tests/netlist
 * (netlist_safety_*).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "library.h"
#include "testkit.h"

typedef struct fx {
    hl_diag *d;
    hl_registry *r;
    hl_model *m;
} fx;

static int fx_open(fx *f)
{
    f->d = hl_diag_create();
    f->r = f->d ? hl_registry_create(f->d) : NULL;
    if (!f->r || hl_library_register(f->r, f->d) != HL_OK)
        return 1;
    f->m = hl_model_create(f->r, "limits", f->d);
    return f->m == NULL;
}

static void fx_close(fx *f)
{
    hl_model_destroy(f->m);
    hl_registry_destroy(f->r);
    hl_diag_destroy(f->d);
}

/* A sine into a gain: two logged signals (plus time). */
static int build_sine(fx *f, double stop, double step, long samples)
{
    hl_where w = hl_where_file("limits", 1);
    hl_def_comp *c = NULL;
    if (hl_def_add_component(f->m, hl_model_root(f->m), "signal.sine", "src", w, &c) ||
        hl_def_add_component(f->m, hl_model_root(f->m), "signal.gain", "g", w, &c) ||
        hl_def_add_connect(f->m, hl_model_root(f->m), "src.out", "g.in", w))
        return 1;
    hl_sim_settings *st = hl_model_settings(f->m);
    st->stop = stop;
    st->step = step;
    st->samples = samples;
    return 0;
}

/* The default limit: 2e8 samples of 2 variables need 8 GB of buffers ((2 x 2 + 1) x 8 B a
 * sample). */
static int test_results_limit_default(void)
{
    fx f;
    ENSURE(fx_open(&f) == 0);
    ENSURE(build_sine(&f, 2e3, 1e-5, 200000000) == 0);
    hl_status s = hl_model_init(f.m, NULL);
    ENSURE(s == HL_ERR_LIMIT);
    ENSURE(tk_diag_has(f.d, "the results would need"));
    ENSURE(tk_diag_has(f.d, "limit of 1074 MB"));
    ENSURE(hl_model_steps_done(f.m) == 0);
    ENSURE(hl_model_run(f.m) != HL_OK); /* it did not start and cannot */
    ENSURE(hl_model_steps_done(f.m) == 0);
    tk_print_diag(f.d);
    fx_close(&f);
    return 0;
}

/* A configured limit: 1001 samples x (2 variables x 2 + 1) x 8 B = 40,040 B. */
static int test_results_limit_configured(void)
{
    for (int k = 0; k < 2; k++) {
        fx f;
        ENSURE(fx_open(&f) == 0);
        ENSURE(build_sine(&f, 1.0, 1e-3, 1001) == 0);
        hl_run_opts o = hl_run_opts_default();
        o.max_log_bytes = k == 0 ? 40000 : 40040;
        hl_status s = hl_model_init(f.m, &o);
        if (k == 0) {
            ENSURE(s == HL_ERR_LIMIT);
            ENSURE(tk_diag_has(f.d, "log fewer variables (--log) or fewer samples"));
        } else {
            ENSURE_OK(s, f.d);
            ENSURE_OK(hl_model_run(f.m), f.d);
            ENSURE(hl_results_nsamples(f.m) == 1001);
        }
        fx_close(&f);
    }
    return 0;
}

/* signal.table on something that is not a regular file: refused at init, never read or
 * waited on (a FIFO with no writer would block an open() without O_NONBLOCK forever). */
static int table_on(const char *path, const char *expect)
{
    fx f;
    ENSURE(fx_open(&f) == 0);
    hl_where w = hl_where_file("limits", 1);
    hl_def_comp *c = NULL;
    ENSURE_OK(hl_def_add_component(f.m, hl_model_root(f.m), "signal.table", "t", w, &c), f.d);
    ENSURE_OK(hl_def_set_param(f.m, c, "file", path, w), f.d);
    hl_status s = hl_model_init(f.m, NULL);
    if (s == HL_OK || !tk_diag_has(f.d, expect)) {
        fprintf(stderr, "%s: %s, expected a message with '%s'\n", path, hl_status_name(s),
                expect);
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    fx_close(&f);
    return 0;
}

static int test_table_not_regular(void)
{
    ENSURE(table_on("/dev/zero", "Invalid argument") == 0);
    ENSURE(table_on("/tmp", "Is a directory") == 0);
    char fifo[64];
    snprintf(fifo, sizeof fifo, "/tmp/hoplite-limits-fifo.%ld", (long)getpid());
    ENSURE(mkfifo(fifo, 0600) == 0);
    int r = table_on(fifo, "Invalid argument");
    unlink(fifo);
    ENSURE(r == 0);
    return 0;
}

static const tk_test tests[] = {{"results_limit_default", test_results_limit_default},
                                {"results_limit_configured", test_results_limit_configured},
                                {"table_not_regular", test_table_not_regular},
                                {NULL, NULL}};

int main(int argc, char **argv) { return tk_main(argc, argv, tests); }
