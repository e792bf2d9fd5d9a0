/* Fuzz target: the CSV reader of signal.table and signal.lookup
 * (components/signal/signal_csv.c), through the components themselves.
 *
 * The first input byte chooses the columns (signal.table: by number or by a header name;
 * signal.lookup: 0-based indices) and the lines to skip; the rest is the CSV text. It is
 * read three ways: as signal.table's file, as signal.lookup's file and as signal.lookup's
 * `text` parameter (the NUL-free prefix). Each model is initialised (the component reads
 * its table in init) and, when that works, run for ten steps; a failed init or run must
 * say why (a message in the diag list).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

static const char *const column_specs[] = {"2", "1", "3", "y", "time", "t", "0", "-1"};

static void run_one(const char *type, const char *const params[][2], size_t nparams)
{
    const hl_registry *reg = fz_registry();
    hl_diag *d = hl_diag_create();
    hl_model *m = d ? hl_model_create(reg, "fuzz", d) : NULL;
    if (!m) {
        hl_diag_destroy(d);
        return;
    }
    hl_def_comp *c = NULL;
    hl_where w = hl_where_file("fuzz", 1);
    hl_status s = hl_def_add_component(m, hl_model_root(m), type, "tab", w, &c);
    for (size_t i = 0; i < nparams && s == HL_OK; i++)
        s = hl_def_set_param(m, c, params[i][0], params[i][1], w);
    if (s == HL_OK && strcmp(type, "signal.lookup") == 0) {
        /* lookup has an input: feed it a ramp over the table's likely range */
        hl_def_comp *r = NULL;
        s = hl_def_add_component(m, hl_model_root(m), "signal.ramp", "x", w, &r);
        if (s == HL_OK)
            s = hl_def_add_connect(m, hl_model_root(m), "x.out", "tab.in", w);
    }
    if (s == HL_OK) {
        hl_sim_settings *st = hl_model_settings(m);
        st->stop = 0.01;
        st->step = 1e-3;
        st->samples = 11;
        hl_run_opts o = hl_run_opts_default();
        o.threads = 1;
        if (hl_model_init(m, &o) == HL_OK) {
            s = hl_model_run(m);
            if (s != HL_OK && hl_diag_errors(d) == 0)
                fz_fail("a run failed without a message", d);
        } else if (hl_diag_errors(d) == 0) {
            fz_fail("init failed without a message", d);
        }
    }
    hl_model_destroy(m);
    hl_diag_destroy(d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned sel = data[0];
    const char *path = fz_scratch_file(data + 1, size - 1, ".csv");
    char skip[8], inid[8], outid[8];
    snprintf(skip, sizeof skip, "%u", (sel >> 6) & 3u);
    snprintf(inid, sizeof inid, "%u", (sel >> 3) & 1u);
    snprintf(outid, sizeof outid, "%u", ((sel >> 4) & 3u));

    const char *const table[][2] = {{"file", path},
                                    {"column", column_specs[sel & 7u]},
                                    {"time_column", column_specs[(sel >> 3) & 7u]}};
    run_one("signal.table", table, 3);

    const char *const lookup_file[][2] = {
        {"filename", path}, {"inid", inid}, {"outid", outid}, {"numlineskip", skip}};
    run_one("signal.lookup", lookup_file, 4);

    char *text = fz_cstring(data + 1, size - 1);
    if (text[0]) {
        const char *const lookup_text[][2] = {
            {"text", text}, {"inid", inid}, {"outid", outid}, {"numlineskip", skip}};
        run_one("signal.lookup", lookup_text, 4);
    }
    free(text);
    return 0;
}
