/* hoplite CLI — the JSON results document (docs/cli.md, "JSON results").
 *
 * The document is streamed: the small objects (simulation, one parameter, one summary row,
 * one message) are built with cJSON and printed unformatted; the long arrays (time, each
 * variable's values) are written number by number, so memory stays one row's worth however
 * long the run. Each top-level member and each variable starts a new line, which keeps
 * diffs of two results files readable.
 *
 * Numbers: cJSON 1.7's own printer tries "%1.15g" and accepts it when it reads back within
 * one DBL_EPSILON (relative), which is not exact: about one value in six of a random sample
 * came back one ulp off (checked with libcjson 1.7.15). So every number here is formatted by
 * hl_json_number() and handed to cJSON as a raw value. The CLI never calls setlocale(), so
 * printf and strtod use the "C" locale's '.' as the decimal point.
 */
#include <hoplite/results.h>

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

char *hl_json_number(double x, char *buf, size_t n)
{
    if (!isfinite(x)) {
        snprintf(buf, n, "null");
        return buf;
    }
    /* 17 significant digits always round-trip an IEEE double; 15 or 16 often suffice and
     * read better ("0.1", not "0.10000000000000001"). */
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return buf;
}

/* Writer state: the stream, and whether anything failed (allocation or write). */
typedef struct jw {
    FILE *f;
    int nomem;
    size_t nonfinite; /* NaN/Inf values written as null */
} jw;

static void jw_number(jw *w, double x)
{
    char buf[40];
    if (!isfinite(x))
        w->nonfinite++;
    fputs(hl_json_number(x, buf, sizeof buf), w->f);
}

/* A JSON string literal, escaped by cJSON. */
static void jw_string(jw *w, const char *s)
{
    cJSON *item = cJSON_CreateStringReference(s ? s : "");
    char *text = item ? cJSON_PrintUnformatted(item) : NULL;
    if (!text) {
        w->nomem = 1;
        fputs("\"\"", w->f);
    } else {
        fputs(text, w->f);
    }
    cJSON_free(text);
    cJSON_Delete(item);
}

/* Print a cJSON value unformatted and free it. */
static void jw_cjson(jw *w, cJSON *item)
{
    char *text = item ? cJSON_PrintUnformatted(item) : NULL;
    if (!text) {
        w->nomem = 1;
        fputs("null", w->f);
    } else {
        fputs(text, w->f);
    }
    cJSON_free(text);
    cJSON_Delete(item);
}

/* Add a number member as a raw value formatted by hl_json_number (see the file comment).
 * Counts non-finite values in w. Returns 0 on allocation failure. */
static int add_num(jw *w, cJSON *obj, const char *key, double x)
{
    char buf[40];
    if (!isfinite(x))
        w->nonfinite++;
    return cJSON_AddRawToObject(obj, key, hl_json_number(x, buf, sizeof buf)) != NULL;
}

static int add_int(cJSON *obj, const char *key, long long v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%lld", v);
    return cJSON_AddRawToObject(obj, key, buf) != NULL;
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
    cJSON *o = cJSON_CreateObject();
    int ok = o != NULL;
    ok = ok && add_num(w, o, "start", meta->settings.start);
    ok = ok && add_num(w, o, "stop", meta->settings.stop);
    ok = ok && add_num(w, o, "step", meta->settings.step);
    /* steps taken: equals the run's total for a complete run, fewer when it failed. */
    ok = ok && add_int(o, "steps", (long long)hl_model_steps_done(m));
    ok = ok && add_int(o, "samples", (long long)hl_results_nsamples(m));
    ok = ok && add_int(o, "threads", (long long)hl_model_threads_used(m));
    ok = ok && add_num(w, o, "wall_s", hl_model_wall_seconds(m));
    ok = ok && cJSON_AddBoolToObject(o, "complete", hl_model_complete(m) ? 1 : 0) != NULL;
    if (!ok)
        w->nomem = 1;
    jw_cjson(w, o);
}

static void write_parameters(jw *w, const hl_model *m)
{
    size_t n = hl_model_nparams(m);
    fputs("{", w->f);
    for (size_t i = 0; i < n; i++) {
        fputs(i ? ",\n" : "\n", w->f);
        jw_string(w, hl_model_param_name(m, i));
        fputc(':', w->f);
        cJSON *o = cJSON_CreateObject();
        int ok = o != NULL;
        const char *text = hl_model_param_text(m, i);
        if (text) {
            ok = ok && cJSON_AddStringToObject(o, "text", text) != NULL;
        } else {
            const char *unit = hl_model_param_unit(m, i);
            ok = ok && add_num(w, o, "value", hl_model_param_value(m, i));
            ok = ok && cJSON_AddStringToObject(o, "unit", unit ? unit : "") != NULL;
        }
        if (!ok)
            w->nomem = 1;
        jw_cjson(w, o);
    }
    fputs(n ? "\n}" : "}", w->f);
}

static void write_array(jw *w, const double *v, size_t n)
{
    fputc('[', w->f);
    for (size_t i = 0; i < n; i++) {
        if (i)
            fputc(',', w->f);
        jw_number(w, v[i]);
    }
    fputc(']', w->f);
}

static void write_variables(jw *w, const hl_model *m, size_t ns)
{
    size_t nv = hl_results_nvars(m);
    fputs("{", w->f);
    for (size_t i = 0; i < nv; i++) {
        fputs(i ? ",\n" : "\n", w->f);
        jw_string(w, hl_results_name(m, i));
        fputs(":{\"unit\":", w->f);
        jw_string(w, hl_results_unit(m, i));
        fputs(",\"values\":", w->f);
        write_array(w, hl_results_values(m, i), ns);
        fputc('}', w->f);
    }
    fputs(nv ? "\n}" : "}", w->f);
}

static void write_summary(jw *w, const hl_model *m, size_t ns)
{
    size_t nv = hl_results_nvars(m);
    fputs("{", w->f);
    for (size_t i = 0; i < nv; i++) {
        fputs(i ? ",\n" : "\n", w->f);
        jw_string(w, hl_results_name(m, i));
        fputc(':', w->f);
        hl_var_stats st = hl_stats_compute(hl_results_values(m, i), ns);
        cJSON *o = cJSON_CreateObject();
        /* Summary nulls are a consequence of the values, not extra non-finite values:
         * count them apart from the arrays (the note below counts array values). */
        size_t before = w->nonfinite;
        int ok = o != NULL;
        ok = ok && add_num(w, o, "min", st.min);
        ok = ok && add_num(w, o, "max", st.max);
        ok = ok && add_num(w, o, "final", st.final);
        ok = ok && add_num(w, o, "mean", st.mean);
        w->nonfinite = before;
        if (!ok)
            w->nomem = 1;
        jw_cjson(w, o);
    }
    fputs(nv ? "\n}" : "}", w->f);
}

static cJSON *message_object(jw *w, const hl_msg *msg)
{
    cJSON *o = cJSON_CreateObject();
    int ok = o != NULL;
    ok = ok && cJSON_AddStringToObject(o, "level", level_name(msg->level)) != NULL;
    ok = ok && cJSON_AddStringToObject(o, "text", msg->text ? msg->text : "") != NULL;
    if (ok && msg->component)
        ok = cJSON_AddStringToObject(o, "component", msg->component) != NULL;
    if (ok && msg->variable)
        ok = cJSON_AddStringToObject(o, "variable", msg->variable) != NULL;
    if (ok && isfinite(msg->time)) {
        size_t before = w->nonfinite;
        ok = add_num(w, o, "time", msg->time);
        w->nonfinite = before;
    }
    if (ok && msg->file)
        ok = cJSON_AddStringToObject(o, "file", msg->file) != NULL;
    if (ok && msg->line > 0)
        ok = add_int(o, "line", msg->line);
    if (!ok)
        w->nomem = 1;
    return o;
}

static void write_messages(jw *w, const hl_diag *d)
{
    size_t n = d ? hl_diag_count(d) : 0, written = 0;
    fputc('[', w->f);
    for (size_t i = 0; i < n; i++) {
        fputs(written++ ? ",\n" : "\n", w->f);
        jw_cjson(w, message_object(w, hl_diag_get(d, i)));
    }
    if (w->nonfinite > 0) {
        char text[200];
        snprintf(text, sizeof text,
                 "%zu logged value%s NaN or Inf; JSON has no such numbers, so %s written "
                 "as null",
                 w->nonfinite, w->nonfinite == 1 ? " is" : "s are",
                 w->nonfinite == 1 ? "it is" : "they are");
        cJSON *o = cJSON_CreateObject();
        int ok = o != NULL;
        ok = ok && cJSON_AddStringToObject(o, "level", "warning") != NULL;
        ok = ok && cJSON_AddStringToObject(o, "text", text) != NULL;
        if (!ok)
            w->nomem = 1;
        fputs(written++ ? ",\n" : "\n", w->f);
        jw_cjson(w, o);
    }
    fputs(written ? "\n]" : "]", w->f);
}

hl_status hl_results_write_json(const hl_model *m, const hl_results_meta *meta, FILE *f,
                                hl_diag *d)
{
    jw w = {f, 0, 0};
    size_t ns = hl_results_nsamples(m);

    fputs("{\"format\":\"hoplite-results\",\"version\":1,\"model\":", f);
    jw_string(&w, hl_model_name(m));
    fputs(",\"hoplite_version\":", f);
    jw_string(&w, hl_version());
    fputs(",\n\"simulation\":", f);
    write_simulation(&w, m, meta);
    fputs(",\n\"parameters\":", f);
    write_parameters(&w, m);
    /* Only the arrays' non-finite values are counted for the note in "messages". */
    w.nonfinite = 0;
    fputs(",\n\"time\":", f);
    write_array(&w, hl_results_time(m), ns);
    fputs(",\n\"variables\":", f);
    write_variables(&w, m, ns);
    fputs(",\n\"summary\":", f);
    write_summary(&w, m, ns);
    fputs(",\n\"messages\":", f);
    write_messages(&w, meta->messages);
    fputs("}\n", f);

    if (w.nomem)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(),
                             "out of memory while writing the JSON results");
    if (ferror(f))
        return hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                             "cannot write the JSON results (write error)");
    return HL_OK;
}
