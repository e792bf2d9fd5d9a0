/* signal.table — a measured trace read from a CSV file, played back in time (S component).
 *
 * Equation: out(t) = linear interpolation of the chosen column over the time column at the
 * simulation time t; before the first row out = y_first, after the last row out = y_last
 * (ends held). This is Hopsan's 1D lookup table (Signal1DLookupTable: linear, ends held)
 * fed by a time source (TLM_NOTES "Signals"), in one block.
 *
 * File format (read once, at initialise, by signal_csv.h; the table is kept in one buffer
 * freed in finish): cells separated by ',', ';' or a tab; '#' comments and blank lines
 * skipped; an optional header row and units row; data rows whose time cell and chosen cell
 * are finite numbers, the time strictly increasing. Other columns are not read.
 * Columns (`column`, `time_column`) are given by header name, or by 1-based number.
 * A relative `file` is relative to the folder of the netlist that defined the component
 * (hl_comp_source_file), or to the current directory for a model built without a file.
 *
 * Look-up: the index of the current interval is kept in the state and walked from there,
 * so a run costs O(rows + steps), not O(rows) per step.
 * Check: tests/signal/test_signal.c, tests "table_interp", "table_relative" and
 * "table_errors".
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/component.h>

#include "signal_csv.h"
#include "signal_init_time.h"
#include "signal_types.h"

enum { OUT };
enum { PAR_FILE, PAR_COLUMN, PAR_TIME_COLUMN };

typedef struct {
    double *tv;  /* [2*n]: t_0, y_0, t_1, y_1, ... (s, column unit); owned, freed in finish */
    size_t n;    /* rows */
    size_t i;    /* current interval: t_i <= t < t_{i+1} at the last look-up (0 <= i < n) */
} table_state;

static const hl_port_def ports[] = {
    [OUT] = {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "the column's value at the current time"},
};
_Static_assert(HL_COUNT(ports) == OUT + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_FILE] = {"file", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
                  "CSV file; relative to the netlist's folder", ""},
    [PAR_COLUMN] = {"column", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
                    "column to play: header name or 1-based number", "2"},
    [PAR_TIME_COLUMN] = {"time_column", "", NAN, -HUGE_VAL, HUGE_VAL, HL_PAR_TEXT,
                         "time column (s): header name or 1-based number", "1"},
};
_Static_assert(HL_COUNT(params) == PAR_TIME_COLUMN + 1, "params[]: one row per parameter index");

/* ------------------------------------------------------------------ look-up ---------- */

static double table_value(table_state *s, double t)
{
    const double *tv = s->tv;
    const size_t n = s->n;
    if (n == 1 || t <= tv[0])
        return tv[1];
    if (t >= tv[2 * (n - 1)])
        return tv[2 * (n - 1) + 1];
    /* Here t_0 < t < t_{n-1}: walk to the interval with t_i <= t < t_{i+1}. */
    size_t i = s->i;
    while (i + 2 < n && t >= tv[2 * (i + 1)])
        i++;
    while (i > 0 && t < tv[2 * i])
        i--;
    s->i = i;
    const double t0 = tv[2 * i], y0 = tv[2 * i + 1];
    const double t1 = tv[2 * i + 2], y1 = tv[2 * i + 3];
    return y0 + (y1 - y0) * (t - t0) / (t1 - t0);
}

/* ------------------------------------------------------------------ reading ---------- */

static hl_status table_init(hl_comp *c)
{
    table_state *s = c->state;
    s->tv = NULL;
    s->n = 0;
    s->i = 0;

    const char *file = hl_text(c, PAR_FILE);
    if (file[0] == '\0')
        return hl_comp_fail(c, HL_ERR_IO, "file", "no file given: set the parameter 'file' "
                                                  "to a CSV file");
    char *path = NULL;
    hl_status sp = hl_comp_data_file(c, "file", file, &path);
    if (sp != HL_OK)
        return sp;
    hl_comp_input_file(c, path, "table");
    char *buf = sig_csv_read_file(path);
    if (!buf) {
        int e = errno;
        hl_status st = hl_comp_fail(c, e == ENOMEM ? HL_ERR_NOMEM : HL_ERR_IO, "file",
                                    "cannot read '%s': %s", path, strerror(e));
        free(path);
        return st;
    }
    const sig_csv_opts o = {.file_param = "file", .label = path, .skip_lines = 0,
                            .x_name = "time"};
    const sig_csv_col tcol = {.param = "time_column", .spec = hl_text(c, PAR_TIME_COLUMN),
                              .index = -1};
    const sig_csv_col ycol = {.param = "column", .spec = hl_text(c, PAR_COLUMN), .index = -1};
    sig_csv_xy t;
    hl_status st = sig_csv_parse(c, buf, &o, &tcol, &ycol, &t);
    free(buf);
    free(path);
    if (st != HL_OK)
        return st;
    free(t.line);
    s->tv = t.xy;
    s->n = t.n;
    s->i = 0;
    /* sample 0 holds the trace at the start time, as the step equation would give */
    hl_out(c, OUT, table_value(s, signal_init_time(c)));
    return HL_OK;
}

static hl_status table_step(hl_comp *c, double t)
{
    hl_out(c, OUT, table_value(c->state, t));
    return HL_OK;
}

static void table_finish(hl_comp *c)
{
    table_state *s = c->state;
    free(s->tv);
    s->tv = NULL;
    s->n = 0;
    s->i = 0;
}

const hl_type hl_type_signal_table = {
    .name = "signal.table",
    .kind = HL_KIND_S,
    .summary = "measured trace from a CSV file, linear in time, ends held",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = sizeof(table_state),
    .init = table_init,
    .step = table_step,
    .finish = table_finish,
    .equations = "out(t) = y_i + (y_{i+1} - y_i)*(t - t_i)/(t_{i+1} - t_i) for t_i <= t < "
                 "t_{i+1}; out = y_1 for t <= t_1, y_n for t >= t_n  [linear 1D table with "
                 "ends held, as Hopsan Signal1DLookupTable fed by a time source]",
};
