/* tests/robust — resource limits (docs/robustness.md, "Limits").
 *
 * The results-buffer check happens in hl_model_init, before anything runs: a model whose
 * logged samples would need more than hl_run_opts.max_log_bytes (default 1 GiB) fails with
 * HL_ERR_LIMIT, a message giving the size needed and the limit, and no step taken. A CSV
 * table that names something other than a regular file (a device that never ends, a FIFO
 * that would block, a folder) fails at once with a message. The netlist reader's own
 * limits (file size, depth, elements, components) are tested in tests/netlist
 * (netlist_safety_*). The one record of every limit (hoplite/limits.h): defaults, names,
 * values and their text (limits_record); each limit set on the command line:
 * limits_cli.py.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/library.h>
#include <hoplite/netlist.h>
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

/* The default limit: 2e8 samples of 2 variables need 4.8 GB of buffers ((2 + 1) x 8 B a
 * sample). */
static int test_results_limit_default(void)
{
    fx f;
    ENSURE(fx_open(&f) == 0);
    ENSURE(build_sine(&f, 2e3, 1e-5, 200000000) == 0);
    hl_status s = hl_model_init(f.m, NULL);
    ENSURE(s == HL_ERR_LIMIT);
    ENSURE(tk_diag_has(f.d, "the results would need"));
    ENSURE(tk_diag_has(f.d, "results memory limit of 1 GiB = 1073741824 bytes"));
    ENSURE(tk_diag_has(f.d, "raise it with --max-memory"));
    ENSURE(hl_model_steps_done(f.m) == 0);
    ENSURE(hl_model_run(f.m) != HL_OK); /* it did not start and cannot */
    ENSURE(hl_model_steps_done(f.m) == 0);
    tk_print_diag(f.d);
    fx_close(&f);
    return 0;
}

/* A configured limit: 1001 samples x (2 variables + 1) x 8 B = 24,024 B. */
static int test_results_limit_configured(void)
{
    for (int k = 0; k < 2; k++) {
        fx f;
        ENSURE(fx_open(&f) == 0);
        ENSURE(build_sine(&f, 1.0, 1e-3, 1001) == 0);
        hl_run_opts o = hl_run_opts_default();
        o.max_log_bytes = k == 0 ? 24023 : 24024;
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

/* The limits record (hoplite/limits.h): a zero record is the defaults, every name finds
 * its limit, values parse with their suffixes and range, and format back. */
static int parses(hl_limit_id id, const char *text, size_t want)
{
    size_t v = 0;
    char why[256] = "";
    int ok = hl_limit_parse(id, text, &v, why, sizeof why);
    if (ok != (want != 0) || (ok && v != want)) {
        fprintf(stderr, "%s '%s': got %d, %zu (%s), expected %zu\n", hl_limit_name(id), text,
                ok, v, why, want);
        return 0;
    }
    return 1;
}

static int formats(hl_limit_id id, size_t v, const char *want)
{
    char buf[HL_LIMIT_TEXT];
    if (strcmp(hl_limit_format(id, v, buf, sizeof buf), want) != 0) {
        fprintf(stderr, "%zu formats as '%s', expected '%s'\n", v, buf, want);
        return 0;
    }
    return 1;
}

static int test_limits_record(void)
{
    hl_limits zero;
    memset(&zero, 0, sizeof zero);
    hl_limits def = hl_limits_default(), eff = hl_limits_effective(&zero);
    ENSURE(memcmp(&def, &eff, sizeof def) == 0);
    hl_netlist_limits nl = hl_netlist_limits_default();
    ENSURE(memcmp(&nl, &def.netlist, sizeof nl) == 0);
    ENSURE(def.max_log_bytes == (size_t)1 << 30 && def.netlist.max_file_bytes == (size_t)64 << 20);
    ENSURE(def.netlist.max_depth == 64 && def.netlist.max_subsystem_depth == 32);
    ENSURE(def.max_plan_runs == 1000000 && def.max_measured_columns == 4096);
    for (int i = 0; i < HL_LIMIT_COUNT; i++) {
        ENSURE(hl_limit_find(hl_limit_name((hl_limit_id)i)) == i);
        ENSURE(strstr(hl_limit_hint((hl_limit_id)i), "raise it with --") != NULL);
        /* setting a limit changes it and only it */
        hl_limits l = zero;
        ENSURE(hl_limit_set(&l, (hl_limit_id)i, 7));
        for (int k = 0; k < HL_LIMIT_COUNT; k++)
            ENSURE(hl_limit_get(&l, (hl_limit_id)k) ==
                   (k == i ? 7 : hl_limit_get(NULL, (hl_limit_id)k)));
        ENSURE(!hl_limit_set(&l, (hl_limit_id)i, 0));
    }
    ENSURE(hl_limit_find("file_size") == -1 && hl_limit_find("") == -1);
    ENSURE(strcmp(hl_limit_suggest("memroy"), "memory") == 0);
    ENSURE(strcmp(hl_limit_suggest("plan-run"), "plan-runs") == 0);
    ENSURE(hl_limit_suggest("zzzzzzzzzzzz") == NULL);
    ENSURE(strcmp(hl_limit_hint(HL_LIMIT_MEMORY), "raise it with --max-memory SIZE") == 0);
    ENSURE(!hl_limit_set(&zero, HL_LIMIT_XML_DEPTH, 257));
    ENSURE(hl_limit_set(&zero, HL_LIMIT_XML_DEPTH, 256) && zero.netlist.max_depth == 256);

    ENSURE(parses(HL_LIMIT_MEMORY, "1MiB", 1048576) && parses(HL_LIMIT_MEMORY, "64kib", 65536));
    ENSURE(parses(HL_LIMIT_MEMORY, "3B", 3) && parses(HL_LIMIT_MEMORY, "20199", 20199));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "4GiB", (size_t)4 << 30));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "16384TiB", (size_t)1 << 54));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "16777216TiB", 0)); /* 2^64 */
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "18446744073709551616", 0));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "1.5MiB", 0) && parses(HL_LIMIT_FILE_SIZE, "", 0));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "0", 0) && parses(HL_LIMIT_FILE_SIZE, "KiB", 0));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, " 5", 0) && parses(HL_LIMIT_FILE_SIZE, "5 ", 0));
    ENSURE(parses(HL_LIMIT_FILE_SIZE, "1MB", 0) && parses(HL_LIMIT_FILE_SIZE, "-1", 0));
    ENSURE(parses(HL_LIMIT_COMPONENTS, "12", 12) && parses(HL_LIMIT_COMPONENTS, "1KiB", 0));
    ENSURE(parses(HL_LIMIT_XML_DEPTH, "256", 256) && parses(HL_LIMIT_XML_DEPTH, "257", 0));
    ENSURE(parses(HL_LIMIT_SUBSYSTEM_DEPTH, "1000", 1000));
    ENSURE(parses(HL_LIMIT_SUBSYSTEM_DEPTH, "1001", 0));

    ENSURE(formats(HL_LIMIT_FILE_SIZE, (size_t)64 << 20, "64 MiB"));
    ENSURE(formats(HL_LIMIT_MEMORY, (size_t)1 << 30, "1 GiB"));
    ENSURE(formats(HL_LIMIT_MEMORY, 200, "200 bytes"));
    ENSURE(formats(HL_LIMIT_MEMORY, 1536, "1536 bytes (1.5 KiB)"));
    ENSURE(formats(HL_LIMIT_MEMORY, 1024, "1 KiB"));
    ENSURE(formats(HL_LIMIT_COMPONENTS, 1000000, "1000000"));
    ENSURE(formats(HL_LIMIT_COMPONENTS, 1024, "1024"));
    char b[HL_LIMIT_TEXT];
    ENSURE(strcmp(hl_bytes_format(4e10, b, sizeof b), "40000000000 bytes (37.3 GiB)") == 0);
    char names[512];
    hl_limit_names(names, sizeof names);
    ENSURE(strncmp(names, "file-size, xml-depth, ", 22) == 0);
    ENSURE(strstr(names, ", measured-field") != NULL);
    return 0;
}

static const tk_test tests[] = {{"limits_record", test_limits_record},
                                {"results_limit_default", test_results_limit_default},
                                {"results_limit_configured", test_results_limit_configured},
                                {"table_not_regular", test_table_not_regular},
                                {NULL, NULL}};

int main(int argc, char **argv) { return tk_main(argc, argv, tests); }
