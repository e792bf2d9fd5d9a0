/* hoplite batch — run records, keys and summary.json (batch_store.h). */
#include <hoplite/alloc.h>
#include <hoplite/batch_store.h>
#include <hoplite/files.h>

#include <cjson/cJSON.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/results.h>

/* Largest run record read back (a record is well under a kilobyte per metric). */
#define RECORD_MAX_BYTES ((size_t)4 * 1024 * 1024)

int hl_batch_hash_file(const char *path, char out[17], long long *bytes)
{
    /* O_NONBLOCK: a FIFO put where the results were is refused, not waited on */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return 0;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return 0;
    }
    uint64_t h = HL_FNV_OFFSET;
    long long n = 0;
    char buf[65536];
    for (;;) {
        ssize_t got = read(fd, buf, sizeof buf);
        if (got < 0) {
            close(fd);
            return 0;
        }
        if (got == 0)
            break;
        h = hl_fnv1a(h, buf, (size_t)got);
        n += got;
    }
    close(fd);
    snprintf(out, 17, "%016" PRIx64, h);
    *bytes = n;
    return 1;
}

void hl_run_outcome_clear(hl_run_outcome *o)
{
    free(o->message);
    free(o->metrics);
    memset(o, 0, sizeof *o);
}

uint64_t hl_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = data;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL; /* the 64-bit FNV prime */
    }
    return h;
}

/* A string and its terminator, so that ("ab","c") and ("a","bc") hash apart. */
static uint64_t hash_str(uint64_t h, const char *s)
{
    return hl_fnv1a(h, s ? s : "", strlen(s ? s : "") + 1);
}

static uint64_t hash_num(uint64_t h, int has, double x)
{
    char buf[40];
    return hash_str(h, has ? hl_json_number(x, buf, sizeof buf) : "-");
}

uint64_t hl_batch_base_key(const hl_plan *p, const void *model, size_t nmodel,
                           const char *const *logs, size_t nlogs,
                           const char *const *plugins, size_t nplugins)
{
    uint64_t h = hash_str(HL_FNV_OFFSET, "hoplite-batch-key 1");
    h = hl_fnv1a(h, model, nmodel);
    h = hash_str(h, "settings");
    h = hash_num(h, p->has_stop, p->stop);
    h = hash_num(h, p->has_step, p->step);
    h = hash_num(h, p->has_samples, (double)p->samples);
    h = hash_str(h, "logs");
    for (size_t i = 0; i < nlogs; i++)
        h = hash_str(h, logs[i]);
    h = hash_str(h, "metrics");
    for (size_t i = 0; i < p->nmetrics; i++) {
        const hl_plan_metric *m = &p->metrics[i];
        h = hash_str(h, m->name);
        h = hash_str(h, m->var);
        h = hash_str(h, hl_metric_stat_name(m->stat));
        h = hash_str(h, m->threshold_text);
        h = hash_str(h, m->falling ? "falling" : "rising");
    }
    h = hash_str(h, "plugins");
    for (size_t i = 0; i < nplugins; i++)
        h = hash_str(h, plugins[i]);
    /* another results format is another result (JSON keeps the keys it always had) */
    if (p->results_ext && strcmp(p->results_ext, ".json") != 0)
        h = hash_str(hash_str(h, "format"), p->results_ext);
    return h;
}

void hl_batch_run_key(const hl_plan *p, size_t i, uint64_t base, char out[17])
{
    const hl_plan_run *r = &p->runs[i];
    uint64_t h = hash_str(base, "sets");
    for (size_t k = 0; k < r->nsets; k++) {
        h = hash_str(h, r->sets[k].name);
        h = hash_str(h, r->sets[k].value);
    }
    snprintf(out, 17, "%016llx", (unsigned long long)h);
}

/* ------------------------------------------------------------------- writing ---- */

/* A number member, written exactly (hl_json_number; cJSON's own printer may round the last
 * digit), null when not finite. */
static int put_num(cJSON *o, const char *key, double x)
{
    char buf[40];
    return cJSON_AddRawToObject(o, key, hl_json_number(x, buf, sizeof buf)) != NULL;
}

static int put_str_or_null(cJSON *o, const char *key, const char *s)
{
    return (s ? cJSON_AddStringToObject(o, key, s) : cJSON_AddNullToObject(o, key)) != NULL;
}

static const char *state_name(hl_run_state s)
{
    switch (s) {
    case HL_RUN_PENDING:
        return "pending";
    case HL_RUN_RUNNING:
        return "running";
    case HL_RUN_OK:
        return "ok";
    case HL_RUN_FAILED:
        return "failed";
    }
    return "pending";
}

/* The run's overrides as one object: each name once, with the value it ends with (a later
 * override of the same name replaces an earlier one), in the order of those last ones. */
static cJSON *overrides_object(const hl_plan_run *r)
{
    cJSON *o = cJSON_CreateObject();
    for (size_t k = 0; o && k < r->nsets; k++) {
        int later = 0;
        for (size_t j = k + 1; j < r->nsets && !later; j++)
            later = strcmp(r->sets[j].name, r->sets[k].name) == 0;
        if (later)
            continue;
        cJSON *v = cJSON_CreateString(r->sets[k].value);
        if (!v) {
            cJSON_Delete(o);
            return NULL;
        }
        cJSON_AddItemToObject(o, r->sets[k].name, v);
    }
    return o;
}

static cJSON *metrics_object(const hl_plan *p, const hl_run_outcome *o)
{
    cJSON *m = cJSON_CreateObject();
    for (size_t k = 0; m && k < p->nmetrics; k++)
        if (!put_num(m, p->metrics[k].name, o->metrics ? o->metrics[k] : NAN)) {
            cJSON_Delete(m);
            return NULL;
        }
    return m;
}

/* One run as summary.json and the record write it; record adds "format", "key". */
static cJSON *run_object(const hl_plan *p, size_t i, const hl_run_outcome *o,
                         const char *key)
{
    const hl_plan_run *r = &p->runs[i];
    cJSON *j = cJSON_CreateObject();
    int ok = j != NULL;
    if (ok && key) {
        ok = cJSON_AddStringToObject(j, "format", "hoplite-batch-run") != NULL &&
             cJSON_AddNumberToObject(j, "version", 1) != NULL &&
             cJSON_AddStringToObject(j, "key", key) != NULL;
    }
    ok = ok && cJSON_AddStringToObject(j, "name", r->name) != NULL;
    ok = ok && cJSON_AddStringToObject(j, "group", r->group) != NULL;
    cJSON *ov = ok ? overrides_object(r) : NULL;
    ok = ok && ov && cJSON_AddItemToObject(j, "overrides", ov);
    ok = ok && cJSON_AddStringToObject(j, "status", state_name(o->state)) != NULL;
    int done = o->state == HL_RUN_OK || o->state == HL_RUN_FAILED;
    if (ok && done) {
        char file[sizeof ".json" + 256];
        snprintf(file, sizeof file, "%s%s", r->name, p->results_ext ? p->results_ext : ".json");
        ok = cJSON_AddNumberToObject(j, "exit_code", o->exit_code) != NULL &&
             put_str_or_null(j, "message", o->message) && put_num(j, "wall_s", o->wall_s) &&
             put_str_or_null(j, "results", o->has_results ? file : NULL);
        if (ok && key)
            ok = cJSON_AddNumberToObject(j, "results_bytes", (double)o->results_bytes) != NULL &&
                 cJSON_AddStringToObject(j, "results_fnv1a64", o->results_hash) != NULL;
        if (ok && !key)
            ok = cJSON_AddBoolToObject(j, "reused", o->reused) != NULL;
        cJSON *m = ok ? metrics_object(p, o) : NULL;
        ok = ok && m && cJSON_AddItemToObject(j, "metrics", m);
    }
    if (!ok) {
        cJSON_Delete(j);
        return NULL;
    }
    return j;
}

static hl_status write_doc(const char *path, cJSON *doc, hl_diag *d)
{
    char *text = doc ? cJSON_Print(doc) : NULL;
    cJSON_Delete(doc);
    if (!text)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    hl_out_file f;
    hl_status s = hl_out_open(&f, path, NULL, d);
    if (s == HL_OK) {
        fputs(text, f.f);
        fputc('\n', f.f);
        /* Renamed into place without an fsync of its own: a kill leaves the old record or
         * the whole new one either way, and against a power cut a record is only as good
         * as the results file it vouches for, which is not fsync'd either (a lost or torn
         * one fails its check on resuming, and the run is done again). The batch fsyncs
         * the records' folder once per summary instead (batch_run.c, write_summary). Two
         * fsyncs a run were a quarter of a small run's cost beyond its simulation. */
        f.no_sync = 1;
        s = hl_out_commit(&f, d);
    }
    cJSON_free(text);
    return s;
}

hl_status hl_batch_write_record(const char *path, const hl_plan *p, size_t i,
                                const char *key, const hl_run_outcome *o, hl_diag *d)
{
    return write_doc(path, run_object(p, i, o, key), d);
}

/* summary.json is the document below with each run's entry rendered once per change of its
 * outcome (a batch of many runs rewrites it often): cJSON_Print of one run object, its
 * lines shifted by the two tabs of its depth in the whole document (cJSON indents an
 * object's members by its depth: root 1, "runs" array 2, a run 3), joined by ", " as
 * cJSON joins array items, so the file is byte for byte what printing the whole document
 * would give. */
struct hl_summary {
    const hl_plan *p;
    char **text; /* per run: its entry, NULL when to be rendered */
};

hl_summary *hl_summary_create(const hl_plan *p)
{
    hl_summary *s = hl_calloc(1, sizeof *s);
    if (s && !(s->text = hl_calloc(p->nruns ? p->nruns : 1, sizeof *s->text))) {
        free(s);
        s = NULL;
    }
    if (s)
        s->p = p;
    return s;
}

void hl_summary_destroy(hl_summary *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->p->nruns; i++)
        free(s->text[i]);
    free(s->text);
    free(s);
}

void hl_summary_changed(hl_summary *s, size_t i)
{
    if (i < s->p->nruns) {
        free(s->text[i]);
        s->text[i] = NULL;
    }
}

/* Run i's entry at its depth in the document; NULL when out of memory. */
static char *render_run(const hl_plan *p, size_t i, const hl_run_outcome *o)
{
    cJSON *j = run_object(p, i, o, NULL);
    char *t = j ? cJSON_Print(j) : NULL;
    cJSON_Delete(j);
    if (!t)
        return NULL;
    size_t n = 0, lines = 0;
    for (; t[n]; n++)
        lines += t[n] == '\n';
    char *r = hl_malloc(n + 2 * lines + 1);
    if (r) {
        char *q = r;
        for (size_t k = 0; k < n; k++) {
            *q++ = t[k];
            if (t[k] == '\n') {
                *q++ = '\t';
                *q++ = '\t';
            }
        }
        *q = '\0';
    }
    cJSON_free(t);
    return r;
}

/* Run i is in the summary: every run, or a shard's. */
static int in_summary(const hl_batch_info *info, size_t i)
{
    return info->nshards <= 0 || (int)(i % (size_t)info->nshards) == info->shard - 1;
}

/* The document's members before "runs", printed with "runs": [] last. */
static char *summary_head(const hl_plan *p, const hl_run_outcome *outs,
                          const hl_batch_info *info)
{
    size_t passed = 0, failed = 0, reused = 0, total = 0;
    for (size_t i = 0; i < p->nruns; i++) {
        if (!in_summary(info, i))
            continue;
        total++;
        passed += outs[i].state == HL_RUN_OK;
        failed += outs[i].state == HL_RUN_FAILED;
        reused += outs[i].reused;
    }
    size_t done = passed + failed;
    cJSON *doc = cJSON_CreateObject();
    int ok = doc != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "format", "hoplite-batch-summary") != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "version", 1) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "hoplite_version", hl_version()) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "plan", p->path) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "model", p->model) != NULL;
    ok = ok && cJSON_AddStringToObject(doc, "output", info->out_dir) != NULL;
    if (ok && info->nshards > 0) {
        char sh[48];
        snprintf(sh, sizeof sh, "%d/%d", info->shard, info->nshards);
        ok = cJSON_AddStringToObject(doc, "shard", sh) != NULL;
    }
    ok = ok && cJSON_AddBoolToObject(doc, "complete", done == total) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "total", (double)total) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "done", (double)done) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "passed", (double)passed) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "failed", (double)failed) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "pending", (double)(total - done)) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "reused", (double)reused) != NULL;
    ok = ok && cJSON_AddNumberToObject(doc, "jobs", info->jobs) != NULL;
    ok = ok && put_num(doc, "wall_s", info->wall_s);
    cJSON *names = ok ? cJSON_AddArrayToObject(doc, "metrics") : NULL;
    ok = ok && names;
    for (size_t k = 0; ok && k < p->nmetrics; k++) {
        cJSON *s = cJSON_CreateString(p->metrics[k].name);
        ok = s && cJSON_AddItemToArray(names, s);
    }
    cJSON *units = ok && info->metric_units ? cJSON_AddArrayToObject(doc, "metric_units") : NULL;
    ok = ok && (units || !info->metric_units);
    for (size_t k = 0; ok && units && k < p->nmetrics; k++) {
        cJSON *s = cJSON_CreateString(info->metric_units[k]);
        ok = s && cJSON_AddItemToArray(units, s);
    }
    ok = ok && cJSON_AddArrayToObject(doc, "runs") != NULL;
    char *t = ok ? cJSON_Print(doc) : NULL;
    cJSON_Delete(doc);
    return t;
}

hl_status hl_summary_write(hl_summary *sm, const char *path, const hl_run_outcome *outs,
                           const hl_batch_info *info, hl_diag *d)
{
    const hl_plan *p = sm->p;
    for (size_t i = 0; i < p->nruns; i++)
        if (in_summary(info, i) && !sm->text[i] && !(sm->text[i] = render_run(p, i, &outs[i])))
            return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    char *head = summary_head(p, outs, info);
    /* it ends with "[]\n}": the runs go between the brackets */
    size_t n = head ? strlen(head) : 0;
    if (!head || n < 4 || strcmp(head + n - 4, "[]\n}") != 0) {
        cJSON_free(head);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    }
    hl_out_file f;
    hl_status s = hl_out_open(&f, path, NULL, d);
    if (s == HL_OK) {
        fwrite(head, 1, n - 3, f.f);
        for (size_t i = 0, k = 0; i < p->nruns; i++) {
            if (!in_summary(info, i))
                continue;
            if (k++ > 0)
                fputs(", ", f.f);
            fputs(sm->text[i], f.f);
        }
        fputs("]\n}\n", f.f);
        s = hl_out_commit(&f, d);
    }
    cJSON_free(head);
    return s;
}

hl_status hl_batch_write_summary(const char *path, const hl_plan *p,
                                 const hl_run_outcome *outs, const hl_batch_info *info,
                                 hl_diag *d)
{
    hl_summary *sm = hl_summary_create(p);
    if (!sm)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_file(path, 0), "out of memory");
    hl_status s = hl_summary_write(sm, path, outs, info, d);
    hl_summary_destroy(sm);
    return s;
}

/* ---------------------------------------------------------------- summary.csv ---- */

/* A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break. */
static void csv_field(FILE *f, const char *s)
{
    if (!s[strcspn(s, ",\"\r\n")]) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* "0.5 L" -> number "0.5", unit "L"; "1e-11" -> unit "". 0 when not a number (an
 * expression, "p_sys/2"). */
static int split_value(const char *v, char *num, size_t nnum, const char **unit)
{
    char *end = NULL;
    (void)strtod(v, &end);
    if (end == v || (size_t)(end - v) >= nnum)
        return 0;
    memcpy(num, v, (size_t)(end - v));
    num[end - v] = '\0';
    while (*end == ' ')
        end++;
    *unit = end;
    return *end == '\0' || strspn(end, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789^*/()-._ ") == strlen(end);
}

int hl_batch_value_number(const char *v, double *x, const char **unit)
{
    char num[64];
    if (!split_value(v, num, sizeof num, unit))
        return 0;
    *x = strtod(num, NULL);
    return 1;
}

/* One overridden parameter's column: its name and the unit all its values have (NULL:
 * they differ, or one is not a number: the values as written). */
typedef struct csv_col {
    const char *name;
    const char *unit;
    int plain;
} csv_col;

/* A number of the summary as it was written (cJSON reads it back exactly; hl_json_number
 * writes it again the same), empty for null. */
static void csv_number(FILE *f, const cJSON *v)
{
    char buf[40];
    if (cJSON_IsNumber(v))
        fputs(hl_json_number(v->valuedouble, buf, sizeof buf), f);
}

static hl_status write_csv_doc(const cJSON *doc, const char *csv, hl_diag *d)
{
    const cJSON *runs = cJSON_GetObjectItemCaseSensitive(doc, "runs");
    const cJSON *metrics = cJSON_GetObjectItemCaseSensitive(doc, "metrics");
    const cJSON *units = cJSON_GetObjectItemCaseSensitive(doc, "metric_units");
    int nruns = cJSON_GetArraySize(runs);
    /* the columns: each overridden name once, in the order first met */
    size_t ncols = 0, cap = 0;
    csv_col *cols = NULL;
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *ov;
        cJSON_ArrayForEach(ov, cJSON_GetObjectItemCaseSensitive(r, "overrides"))
        {
            if (!cJSON_IsString(ov))
                continue;
            size_t k = 0;
            while (k < ncols && strcmp(cols[k].name, ov->string) != 0)
                k++;
            char num[64];
            const char *unit = NULL;
            int plain = split_value(ov->valuestring, num, sizeof num, &unit);
            if (k == ncols) {
                if (ncols == cap) {
                    cap = cap ? 2 * cap : 8;
                    csv_col *nc = hl_realloc(cols, cap * sizeof *cols);
                    if (!nc) {
                        free(cols);
                        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
                    }
                    cols = nc;
                }
                cols[ncols++] = (csv_col){ov->string, plain ? unit : NULL, plain};
            } else if (cols[k].plain && (!plain || strcmp(cols[k].unit, unit) != 0)) {
                cols[k].plain = 0;
            }
        }
    }
    hl_out_file f;
    hl_status s = hl_out_open(&f, csv, NULL, d);
    if (s != HL_OK) {
        free(cols);
        return s;
    }
    fputs("name,group,status,exit_code", f.f);
    char head[512];
    for (size_t k = 0; k < ncols; k++) {
        if (cols[k].plain && cols[k].unit[0])
            snprintf(head, sizeof head, "%s [%s]", cols[k].name, cols[k].unit);
        else
            snprintf(head, sizeof head, "%s", cols[k].name);
        fputc(',', f.f);
        csv_field(f.f, head);
    }
    int nm = cJSON_GetArraySize(metrics);
    for (int k = 0; k < nm; k++) {
        const cJSON *m = cJSON_GetArrayItem(metrics, k), *u = cJSON_GetArrayItem(units, k);
        if (!cJSON_IsString(m))
            continue;
        if (cJSON_IsString(u) && u->valuestring[0])
            snprintf(head, sizeof head, "%s [%s]", m->valuestring, u->valuestring);
        else
            snprintf(head, sizeof head, "%s", m->valuestring);
        fputc(',', f.f);
        csv_field(f.f, head);
    }
    fputs(",wall_s [s],message\n", f.f);
    for (int i = 0; i < nruns; i++) {
        r = cJSON_GetArrayItem(runs, i);
        const cJSON *ov = cJSON_GetObjectItemCaseSensitive(r, "overrides");
        static const char *const first[3] = {"name", "group", "status"};
        for (int q = 0; q < 3; q++) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(r, first[q]);
            if (q > 0)
                fputc(',', f.f);
            csv_field(f.f, cJSON_IsString(v) ? v->valuestring : "");
        }
        fputc(',', f.f);
        csv_number(f.f, cJSON_GetObjectItemCaseSensitive(r, "exit_code"));
        for (size_t k = 0; k < ncols; k++) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(ov, cols[k].name);
            fputc(',', f.f);
            char num[64];
            const char *unit;
            if (!cJSON_IsString(v))
                continue;
            if (cols[k].plain && split_value(v->valuestring, num, sizeof num, &unit))
                fputs(num, f.f);
            else
                csv_field(f.f, v->valuestring);
        }
        const cJSON *mv = cJSON_GetObjectItemCaseSensitive(r, "metrics");
        for (int k = 0; k < nm; k++) {
            const cJSON *m = cJSON_GetArrayItem(metrics, k);
            fputc(',', f.f);
            if (cJSON_IsString(m))
                csv_number(f.f, cJSON_GetObjectItemCaseSensitive(mv, m->valuestring));
        }
        fputc(',', f.f);
        csv_number(f.f, cJSON_GetObjectItemCaseSensitive(r, "wall_s"));
        fputc(',', f.f);
        const cJSON *msg = cJSON_GetObjectItemCaseSensitive(r, "message");
        csv_field(f.f, cJSON_IsString(msg) ? msg->valuestring : "");
        fputc('\n', f.f);
    }
    free(cols);
    return hl_out_commit(&f, d);
}

hl_status hl_batch_write_csv(const char *summary_json, const char *csv, const hl_limits *limits,
                             hl_diag *d)
{
    char *text = NULL;
    size_t len = 0;
    hl_file_error fe;
    if (hl_file_read(summary_json, hl_limit_get(limits, HL_LIMIT_MEMORY), &text, &len, &fe) !=
        HL_OK)
        return hl_diag_error(d, HL_ERR_IO, hl_where_file(summary_json, 0),
                             "cannot read the summary: %s",
                             fe.err ? strerror(fe.err) : "not a regular file, or too large");
    cJSON *doc = cJSON_ParseWithLength(text, len);
    free(text);
    if (!doc || !cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(doc, "runs"))) {
        cJSON_Delete(doc);
        return hl_diag_error(d, HL_ERR_PARSE, hl_where_file(summary_json, 0),
                             "not a summary of hoplite batch");
    }
    hl_status s = write_csv_doc(doc, csv, d);
    cJSON_Delete(doc);
    return s;
}

/* --------------------------------------------------------- packed outcomes ---- */

/* A run's outcome as bytes, from a worker to the batch (a pipe, an MPI message): fixed
 * fields, the metrics, then the message; in the machine's own byte order (the workers of
 * one batch run one build of hoplite). */
#define PACK_MAGIC 0x686c6f31u /* "hlo1" */
#define PACK_NO_MESSAGE 0xffffffffu

typedef struct pack_head {
    uint32_t magic, state;
    int32_t exit_code, has_results;
    int64_t results_bytes;
    double wall_s;
    uint32_t nmetrics, nmessage;
} pack_head;

size_t hl_run_outcome_pack_max(size_t nmetrics)
{
    return sizeof(pack_head) + nmetrics * sizeof(double) + 4096;
}

size_t hl_run_outcome_pack(const hl_run_outcome *o, size_t nmetrics, void *buf, size_t cap)
{
    size_t nmsg = o->message ? strlen(o->message) : 0;
    size_t fixed = sizeof(pack_head) + nmetrics * sizeof(double);
    if (fixed > cap)
        return 0;
    if (nmsg > cap - fixed)
        nmsg = cap - fixed; /* a message longer than the buffer: its start */
    pack_head h = {PACK_MAGIC,
                   (uint32_t)o->state,
                   o->exit_code,
                   o->has_results,
                   o->results_bytes,
                   o->wall_s,
                   (uint32_t)nmetrics,
                   o->message ? (uint32_t)nmsg : PACK_NO_MESSAGE};
    char *b = buf;
    memcpy(b, &h, sizeof h);
    for (size_t k = 0; k < nmetrics; k++) {
        double x = o->metrics ? o->metrics[k] : NAN;
        memcpy(b + sizeof h + k * sizeof x, &x, sizeof x);
    }
    if (nmsg > 0)
        memcpy(b + fixed, o->message, nmsg);
    return fixed + nmsg;
}

int hl_run_outcome_unpack(const void *buf, size_t n, size_t nmetrics, hl_run_outcome *o)
{
    pack_head h;
    if (n < sizeof h)
        return 0;
    memcpy(&h, buf, sizeof h);
    size_t fixed = sizeof h + nmetrics * sizeof(double);
    size_t nmsg = h.nmessage == PACK_NO_MESSAGE ? 0 : h.nmessage;
    if (h.magic != PACK_MAGIC || h.nmetrics != nmetrics || n != fixed + nmsg ||
        (h.state != HL_RUN_OK && h.state != HL_RUN_FAILED))
        return 0;
    hl_run_outcome r;
    memset(&r, 0, sizeof r);
    r.state = (hl_run_state)h.state;
    r.exit_code = h.exit_code;
    r.has_results = h.has_results != 0;
    r.results_bytes = h.results_bytes;
    r.wall_s = h.wall_s;
    r.recorded = 1;
    r.metrics = hl_calloc(nmetrics + 1, sizeof *r.metrics);
    if (r.metrics)
        memcpy(r.metrics, (const char *)buf + sizeof h, nmetrics * sizeof(double));
    if (r.metrics && h.nmessage != PACK_NO_MESSAGE && (r.message = hl_malloc(nmsg + 1))) {
        memcpy(r.message, (const char *)buf + fixed, nmsg);
        r.message[nmsg] = '\0';
    }
    if (!r.metrics || (h.nmessage != PACK_NO_MESSAGE && !r.message)) {
        hl_run_outcome_clear(&r);
        return 0;
    }
    *o = r;
    return 1;
}

/* ------------------------------------------------------------------- reading ---- */

static int is_str(const cJSON *o, const char *key, const char *want)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) && strcmp(v->valuestring, want) == 0;
}

/* A number member, or null (NaN); 0 when missing or of another type. */
static int get_num(const cJSON *o, const char *key, double *out)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (cJSON_IsNull(v)) {
        *out = NAN;
        return 1;
    }
    if (!cJSON_IsNumber(v))
        return 0;
    *out = v->valuedouble;
    return 1;
}

int hl_batch_read_record(const char *path, const hl_plan *p, size_t i, const char *key,
                         hl_run_outcome *o)
{
    size_t len = 0;
    char *text = NULL;
    (void)hl_file_read(path, RECORD_MAX_BYTES, &text, &len, NULL);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    if (!doc)
        return 0;
    hl_run_outcome r;
    memset(&r, 0, sizeof r);
    double code = 0, bytes = 0;
    const cJSON *msg = cJSON_GetObjectItemCaseSensitive(doc, "message");
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(doc, "results");
    const cJSON *mets = cJSON_GetObjectItemCaseSensitive(doc, "metrics");
    const cJSON *hash = cJSON_GetObjectItemCaseSensitive(doc, "results_fnv1a64");
    int ok = is_str(doc, "format", "hoplite-batch-run") && (!key || is_str(doc, "key", key)) &&
             is_str(doc, "name", p->runs[i].name) && get_num(doc, "exit_code", &code) &&
             get_num(doc, "wall_s", &r.wall_s) && get_num(doc, "results_bytes", &bytes) &&
             (cJSON_IsNull(msg) || cJSON_IsString(msg)) &&
             (cJSON_IsNull(res) || cJSON_IsString(res)) && cJSON_IsObject(mets) &&
             cJSON_IsString(hash) && strlen(hash->valuestring) < sizeof r.results_hash;
    if (ok && is_str(doc, "status", "ok"))
        r.state = HL_RUN_OK;
    else if (ok && is_str(doc, "status", "failed"))
        r.state = HL_RUN_FAILED;
    else
        ok = 0;
    if (ok) {
        r.exit_code = (int)code;
        r.has_results = cJSON_IsString(res);
        r.results_bytes = (long long)bytes;
        snprintf(r.results_hash, sizeof r.results_hash, "%s", hash->valuestring);
        r.recorded = 1;
        r.metrics = calloc(p->nmetrics + 1, sizeof *r.metrics);
        ok = r.metrics != NULL;
        for (size_t k = 0; ok && k < p->nmetrics; k++)
            ok = get_num(mets, p->metrics[k].name, &r.metrics[k]);
        if (ok && cJSON_IsString(msg))
            ok = (r.message = hl_strdup(msg->valuestring)) != NULL;
    }
    cJSON_Delete(doc);
    if (!ok) {
        hl_run_outcome_clear(&r);
        return 0;
    }
    *o = r;
    return 1;
}
