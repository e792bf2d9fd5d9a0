/* hoplite — the JSON results document (docs/cli.md, "JSON results").
 *
 * Streamed: no document tree. Every byte goes through one 64 KiB buffer (results_priv.h),
 * every number is the shortest text that reads back to the same double (results_num.c),
 * strings are escaped here as cJSON escapes them (so files match those cJSON wrote before:
 * \" \\ \b \f \n \r \t, other control characters \u00xx, other bytes as they are). Memory
 * is the buffer, whatever the size of the run. Each top-level member and each variable
 * starts a new line, which keeps diffs of two results files readable. cJSON stays for
 * reading small documents.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

#include "results_priv.h"

char *hl_json_number(double x, char *buf, size_t n)
{
    char t[HL_NUM_MAX];
    if (!isfinite(x))
        snprintf(buf, n, "null");
    else if (x == 0 && signbit(x))
        snprintf(buf, n, "-0.0"); /* as the writer: see hl_wb_num */
    else {
        hl_num_format(x, t);
        snprintf(buf, n, "%s", t);
    }
    return buf;
}

/* Writer state: the buffer, and the count of NaN/Inf values written as null. */
typedef struct jw {
    hl_wbuf b;
    size_t nonfinite;
} jw;

static void jw_num(jw *w, double x)
{
    if (!isfinite(x))
        w->nonfinite++;
    hl_wb_num(&w->b, x, 1);
}

/* A number that is a consequence of the arrays (summary, message times): not counted. */
static void jw_num_quiet(jw *w, double x) { hl_wb_num(&w->b, x, 1); }

static void jw_str(jw *w, const char *s)
{
    static const char hex[] = "0123456789abcdef";
    hl_wb_char(&w->b, '"');
    const char *run = s ? s : "";
    for (const char *p = run; *p; p++) {
        unsigned char c = (unsigned char)*p;
        if (c >= 0x20 && c != '"' && c != '\\')
            continue;
        hl_wb_put(&w->b, run, (size_t)(p - run));
        run = p + 1;
        char e[6] = {'\\', 0, 0, 0, 0, 0};
        size_t n = 2;
        switch (c) {
        case '"': e[1] = '"'; break;
        case '\\': e[1] = '\\'; break;
        case '\b': e[1] = 'b'; break;
        case '\f': e[1] = 'f'; break;
        case '\n': e[1] = 'n'; break;
        case '\r': e[1] = 'r'; break;
        case '\t': e[1] = 't'; break;
        default:
            e[1] = 'u';
            e[2] = '0';
            e[3] = '0';
            e[4] = hex[c >> 4];
            e[5] = hex[c & 15];
            n = 6;
        }
        hl_wb_put(&w->b, e, n);
    }
    hl_wb_str(&w->b, run);
    hl_wb_char(&w->b, '"');
}

/* ,"key": (first member without the comma) */
static void jw_key(jw *w, const char *key, int first)
{
    if (!first)
        hl_wb_char(&w->b, ',');
    jw_str(w, key);
    hl_wb_char(&w->b, ':');
}

static void jw_int(jw *w, long long v)
{
    char buf[32];
    int n = snprintf(buf, sizeof buf, "%lld", v);
    hl_wb_put(&w->b, buf, (size_t)n);
}

static const char *level_name(hl_level l)
{
    switch (l) {
    case HL_LEVEL_INFO:
        return "info";
    case HL_LEVEL_WARNING:
        return "warning";
    case HL_LEVEL_ERROR:
        return "error";
    }
    return "error";
}

static void write_simulation(jw *w, const hl_model *m, const hl_results_meta *meta)
{
    /* start, stop, step are settings: a non-finite one is not a logged value */
    hl_wb_char(&w->b, '{');
    jw_key(w, "start", 1);
    jw_num_quiet(w, meta->settings.start);
    jw_key(w, "stop", 0);
    jw_num_quiet(w, meta->settings.stop);
    jw_key(w, "step", 0);
    jw_num_quiet(w, meta->settings.step);
    /* steps taken: equals the run's total for a complete run, fewer when it failed. */
    jw_key(w, "steps", 0);
    jw_int(w, (long long)hl_model_steps_done(m));
    jw_key(w, "samples", 0);
    jw_int(w, (long long)hl_results_nsamples(m));
    jw_key(w, "threads", 0);
    jw_int(w, (long long)hl_model_threads_used(m));
    jw_key(w, "wall_s", 0);
    jw_num_quiet(w, hl_model_wall_seconds(m));
    jw_key(w, "complete", 0);
    hl_wb_str(&w->b, hl_model_complete(m) ? "true" : "false");
    if (meta->run_id) {
        jw_key(w, "run_id", 0);
        jw_str(w, meta->run_id);
    }
    hl_wb_char(&w->b, '}');
}

static void write_parameters(jw *w, const hl_model *m)
{
    size_t n = hl_model_nparams(m);
    hl_wb_char(&w->b, '{');
    for (size_t i = 0; i < n; i++) {
        hl_wb_str(&w->b, i ? ",\n" : "\n");
        jw_str(w, hl_model_param_name(m, i));
        hl_wb_str(&w->b, ":{");
        const char *text = hl_model_param_text(m, i);
        if (text) {
            jw_key(w, "text", 1);
            jw_str(w, text);
        } else {
            const char *unit = hl_model_param_unit(m, i);
            jw_key(w, "value", 1);
            jw_num_quiet(w, hl_model_param_value(m, i));
            jw_key(w, "unit", 0);
            jw_str(w, unit ? unit : "");
        }
        hl_wb_char(&w->b, '}');
    }
    hl_wb_str(&w->b, n ? "\n}" : "}");
}

static void write_array(jw *w, const double *v, size_t n)
{
    hl_wb_char(&w->b, '[');
    for (size_t i = 0; i < n; i++) {
        if (i)
            hl_wb_char(&w->b, ',');
        jw_num(w, v[i]);
    }
    hl_wb_char(&w->b, ']');
}

static void write_variables(jw *w, const hl_model *m, size_t ns)
{
    size_t nv = hl_results_nvars(m);
    hl_wb_char(&w->b, '{');
    for (size_t i = 0; i < nv; i++) {
        hl_wb_str(&w->b, i ? ",\n" : "\n");
        jw_str(w, hl_results_name(m, i));
        hl_wb_str(&w->b, ":{\"unit\":");
        jw_str(w, hl_results_unit(m, i));
        /* the netlist's display unit (<display>), for plot; only when there is one */
        const char *du = hl_results_display_unit(m, i);
        if (du) {
            hl_wb_str(&w->b, ",\"display_unit\":");
            jw_str(w, du);
        }
        hl_wb_str(&w->b, ",\"values\":");
        write_array(w, hl_results_values(m, i), ns);
        hl_wb_char(&w->b, '}');
    }
    hl_wb_str(&w->b, nv ? "\n}" : "}");
}

static void write_summary(jw *w, const hl_model *m, size_t ns)
{
    size_t nv = hl_results_nvars(m);
    hl_wb_char(&w->b, '{');
    for (size_t i = 0; i < nv; i++) {
        hl_wb_str(&w->b, i ? ",\n" : "\n");
        jw_str(w, hl_results_name(m, i));
        hl_wb_char(&w->b, ':');
        hl_var_stats st = hl_stats_compute(hl_results_values(m, i), ns);
        /* Summary nulls are a consequence of the values, not extra non-finite values. */
        hl_wb_char(&w->b, '{');
        jw_key(w, "min", 1);
        jw_num_quiet(w, st.min);
        jw_key(w, "max", 0);
        jw_num_quiet(w, st.max);
        jw_key(w, "final", 0);
        jw_num_quiet(w, st.final);
        jw_key(w, "mean", 0);
        jw_num_quiet(w, st.mean);
        hl_wb_char(&w->b, '}');
    }
    hl_wb_str(&w->b, nv ? "\n}" : "}");
}

static void write_message(jw *w, const hl_msg *msg)
{
    hl_wb_char(&w->b, '{');
    jw_key(w, "level", 1);
    jw_str(w, level_name(msg->level));
    jw_key(w, "text", 0);
    jw_str(w, msg->text ? msg->text : "");
    if (msg->component) {
        jw_key(w, "component", 0);
        jw_str(w, msg->component);
    }
    if (msg->variable) {
        jw_key(w, "variable", 0);
        jw_str(w, msg->variable);
    }
    if (isfinite(msg->time)) {
        jw_key(w, "time", 0);
        jw_num_quiet(w, msg->time);
    }
    if (msg->file) {
        jw_key(w, "file", 0);
        jw_str(w, msg->file);
    }
    if (msg->line > 0) {
        jw_key(w, "line", 0);
        jw_int(w, msg->line);
    }
    hl_wb_char(&w->b, '}');
}

static void write_messages(jw *w, const hl_diag *d)
{
    size_t n = d ? hl_diag_count(d) : 0, written = 0;
    hl_wb_char(&w->b, '[');
    for (size_t i = 0; i < n; i++) {
        hl_wb_str(&w->b, written++ ? ",\n" : "\n");
        write_message(w, hl_diag_get(d, i));
    }
    if (w->nonfinite > 0) {
        char text[200];
        snprintf(text, sizeof text,
                 "%zu logged value%s NaN or Inf; JSON has no such numbers, so %s written "
                 "as null",
                 w->nonfinite, w->nonfinite == 1 ? " is" : "s are",
                 w->nonfinite == 1 ? "it is" : "they are");
        hl_wb_str(&w->b, written++ ? ",\n" : "\n");
        hl_msg note = {0};
        note.level = HL_LEVEL_WARNING;
        note.text = text;
        note.time = NAN;
        write_message(w, &note);
    }
    hl_wb_str(&w->b, written ? "\n]" : "]");
}

int hl_results_json_to(const hl_model *m, const hl_results_meta *meta, FILE *f)
{
    jw *w = malloc(sizeof *w);
    if (!w)
        return ENOMEM;
    w->b.f = f;
    w->b.n = 0;
    w->b.err = 0;
    w->nonfinite = 0;
    size_t ns = hl_results_nsamples(m);

    hl_wb_str(&w->b, "{\"format\":\"hoplite-results\",\"version\":1,\"model\":");
    jw_str(w, hl_model_name(m));
    hl_wb_str(&w->b, ",\"hoplite_version\":");
    jw_str(w, hl_version());
    hl_wb_str(&w->b, ",\n\"simulation\":");
    write_simulation(w, m, meta);
    hl_wb_str(&w->b, ",\n\"parameters\":");
    write_parameters(w, m);
    hl_wb_str(&w->b, ",\n\"time\":");
    write_array(w, hl_results_time(m), ns);
    hl_wb_str(&w->b, ",\n\"variables\":");
    write_variables(w, m, ns);
    hl_wb_str(&w->b, ",\n\"summary\":");
    write_summary(w, m, ns);
    hl_wb_str(&w->b, ",\n\"messages\":");
    write_messages(w, meta->messages);
    hl_wb_str(&w->b, "}\n");
    hl_wb_flush(&w->b);
    int err = w->b.err;
    free(w);
    if (!err && ferror(f))
        err = EIO;
    return err;
}

hl_status hl_results_write_json(const hl_model *m, const hl_results_meta *meta, FILE *f,
                                hl_diag *d)
{
    return hl_results_to_stream(m, meta, f, HL_RESULTS_JSON, d);
}
