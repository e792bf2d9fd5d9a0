/* hoplite batch — reading and expanding a plan (batch_plan.h, docs/batch.md). */
#include <hoplite/alloc.h>
#include <hoplite/batch_plan.h>
#include <hoplite/files.h>

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/results.h>

/* The largest plan file read and the most runs are limits of the one record (hl_limits:
 * max_plan_bytes, default 64 MiB: a plan is a few kB, this only stops a wrong file being
 * slurped; max_plan_runs, default HL_PLAN_MAX_RUNS). */
/* Longest run or sweep name: it becomes a file name. */
#define PLAN_MAX_NAME 100
/* Largest "seed": every integer up to 2^53 is exact in a JSON number read as a double. */
#define PLAN_MAX_SEED 9007199254740992.0

/* ------------------------------------------------------------------ generator ---- */

void hl_plan_rng_seed(hl_plan_rng *r, uint64_t seed)
{
    r->state = seed;
}

uint64_t hl_plan_rng_next(hl_plan_rng *r)
{
    /* SplitMix64: the constants are those of the paper (and of java.util.SplittableRandom). */
    uint64_t z = (r->state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double hl_plan_rng_uniform(hl_plan_rng *r)
{
    return (double)(hl_plan_rng_next(r) >> 11) * 0x1.0p-53;
}

/* ------------------------------------------------------------------- metrics ---- */

static const char *const stat_names[] = {"min",     "max",         "final",      "mean",
                                         "time_to", "time_of_max", "time_of_min"};

const char *hl_metric_stat_name(hl_metric_stat s)
{
    size_t i = (size_t)s;
    return i < sizeof stat_names / sizeof stat_names[0] ? stat_names[i] : "?";
}

/* Time of the first upward (dir = 1) or downward (dir = -1) crossing of thr between two
 * consecutive finite samples (non-finite ones are stepped over). */
static double crossing_time(const double *t, const double *v, size_t n, double thr, int dir)
{
    size_t prev = n; /* the last finite sample so far; n = none yet */
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(v[k]))
            continue;
        if (prev < n) {
            double a = v[prev], b = v[k];
            int crossed = dir > 0 ? (a < thr && thr <= b) : (a > thr && thr >= b);
            if (crossed) {
                /* a != b here, since thr lies strictly beyond a and not beyond b. */
                double f = (thr - a) / (b - a);
                return t[prev] + f * (t[k] - t[prev]);
            }
        }
        prev = k;
    }
    return NAN;
}

/* Time of the first finite sample equal to the extreme (dir = 1 max, -1 min). */
static double extreme_time(const double *t, const double *v, size_t n, int dir)
{
    double best = NAN, when = NAN;
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(v[k]))
            continue;
        if (isnan(best) || (dir > 0 ? v[k] > best : v[k] < best)) {
            best = v[k];
            when = t[k];
        }
    }
    return when;
}

double hl_metric_compute(const hl_plan_metric *m, const double *t, const double *v, size_t n)
{
    if (n == 0 || !t || !v)
        return NAN;
    hl_var_stats st = hl_stats_compute(v, n);
    switch (m->stat) {
    case HL_METRIC_MIN:
        return st.min;
    case HL_METRIC_MAX:
        return st.max;
    case HL_METRIC_FINAL:
        return st.final;
    case HL_METRIC_MEAN:
        return st.mean;
    case HL_METRIC_TIME_TO:
        return crossing_time(t, v, n, m->threshold, m->falling ? -1 : 1);
    case HL_METRIC_TIME_OF_MAX:
        return extreme_time(t, v, n, 1);
    case HL_METRIC_TIME_OF_MIN:
        return extreme_time(t, v, n, -1);
    }
    return NAN;
}

/* ------------------------------------------------------------------- reading ---- */

typedef struct pctx {
    const char *path;
    hl_diag *d;
    hl_status status; /* first failure */
    hl_plan *p;
    size_t caplogs, capruns;
    size_t max_runs; /* hl_limits.max_plan_runs in effect */
} pctx;

/* "the limit of 1000000 runs (max_plan_runs); raise it with --limit plan-runs=N" */
static const char *runs_limit_text(const pctx *c, char *buf, size_t n)
{
    snprintf(buf, n, "the limit of %zu runs; %s", c->max_runs,
             hl_limit_hint(HL_LIMIT_PLAN_RUNS));
    return buf;
}

static void perr(pctx *c, hl_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void perr(pctx *c, hl_status s, const char *fmt, ...)
{
    char text[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    hl_diag_error(c->d, s, hl_where_file(c->path, 0), "%s", text);
    if (c->status == HL_OK)
        c->status = s;
}

static void nomem(pctx *c)
{
    perr(c, HL_ERR_NOMEM, "out of memory");
}

static char *dup_printf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

static char *dup_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *s = NULL;
    if (vasprintf(&s, fmt, ap) < 0)
        s = NULL;
    va_end(ap);
    return s;
}

/* Check that obj is an object whose members are all in `allowed` (NULL-terminated) and
 * appear once. `where` names obj in messages ("sweeps[2]"). Returns 0 after an error. */
static int check_members(pctx *c, const cJSON *obj, const char *where,
                         const char *const *allowed)
{
    if (!cJSON_IsObject(obj)) {
        perr(c, HL_ERR_PARSE, "%s: expected an object {...}", where);
        return 0;
    }
    int ok = 1;
    for (const cJSON *m = obj->child; m; m = m->next) {
        int known = 0;
        for (size_t i = 0; allowed[i] && !known; i++)
            known = strcmp(m->string, allowed[i]) == 0;
        if (!known) {
            char list[512] = "";
            for (size_t i = 0; allowed[i]; i++) {
                size_t len = strlen(list);
                snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", allowed[i]);
            }
            perr(c, HL_ERR_PARSE, "%s: unknown member '%s' (expected one of: %s)", where,
                 m->string, list);
            ok = 0;
        }
        for (const cJSON *e = obj->child; e != m; e = e->next)
            if (strcmp(e->string, m->string) == 0) {
                perr(c, HL_ERR_PARSE, "%s: member '%s' appears twice", where, m->string);
                ok = 0;
                break;
            }
    }
    return ok;
}

/* A run or sweep name: letters, digits, '_', '-', '+', '.', not starting with '.' or '-'
 * (it becomes a file name and a command-line-safe word). */
static int check_name(pctx *c, const char *name, const char *where)
{
    size_t n = strlen(name);
    int ok = n > 0 && n <= PLAN_MAX_NAME && name[0] != '.' && name[0] != '-';
    for (size_t i = 0; ok && i < n; i++) {
        char ch = name[i];
        ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
             ch == '_' || ch == '-' || ch == '+' || ch == '.';
    }
    if (!ok)
        perr(c, HL_ERR_PARSE,
             "%s: name '%s' is not usable as a file name (use 1 to %d letters, digits, "
             "'_', '-', '+', '.', not starting with '.' or '-')",
             where, name, PLAN_MAX_NAME);
    else if (strcmp(name, "summary") == 0)
        perr(c, HL_ERR_PARSE, "%s: the name 'summary' is reserved (summary.json)", where);
    return ok && strcmp(name, "summary") != 0;
}

/* A parameter value: a JSON number (written back exactly) or a non-empty string. */
static char *value_text(pctx *c, const cJSON *v, const char *where)
{
    char buf[40];
    char *s = NULL;
    if (cJSON_IsNumber(v))
        s = hl_strdup(hl_json_number(v->valuedouble, buf, sizeof buf));
    else if (cJSON_IsString(v) && v->valuestring[0] != '\0')
        s = hl_strdup(v->valuestring);
    else {
        perr(c, HL_ERR_PARSE, "%s: expected a number or a non-empty string (\"2 bar\")",
             where);
        return NULL;
    }
    if (!s)
        nomem(c);
    return s;
}

/* A whole number in [lo, hi]. */
static int whole_number(pctx *c, const cJSON *v, const char *where, double lo, double hi,
                        double *out)
{
    if (!cJSON_IsNumber(v) || v->valuedouble != floor(v->valuedouble) ||
        v->valuedouble < lo || v->valuedouble > hi) {
        perr(c, HL_ERR_PARSE, "%s: expected a whole number from %.17g to %.17g", where, lo,
             hi);
        return 0;
    }
    *out = v->valuedouble;
    return 1;
}

static void free_sets(hl_plan_set *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(s[i].name);
        free(s[i].value);
    }
    free(s);
}

/* An ordered list of overrides; `base` (nbase) are copied first. */
typedef struct setlist {
    hl_plan_set *v;
    size_t n, cap;
} setlist;

static int setlist_add(pctx *c, setlist *l, const char *name, const char *value)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 8;
        hl_plan_set *g = realloc(l->v, cap * sizeof *g);
        if (!g) {
            nomem(c);
            return 0;
        }
        l->v = g;
        l->cap = cap;
    }
    l->v[l->n].name = hl_strdup(name);
    l->v[l->n].value = hl_strdup(value);
    if (!l->v[l->n].name || !l->v[l->n].value) {
        free(l->v[l->n].name);
        free(l->v[l->n].value);
        nomem(c);
        return 0;
    }
    l->n++;
    return 1;
}

static int setlist_append(pctx *c, setlist *l, const setlist *src)
{
    for (size_t i = 0; i < src->n; i++)
        if (!setlist_add(c, l, src->v[i].name, src->v[i].value))
            return 0;
    return 1;
}

/* Read a "set" object {"NAME": VALUE, ...} into l. */
static int read_set(pctx *c, const cJSON *obj, const char *where, setlist *l)
{
    if (!cJSON_IsObject(obj)) {
        perr(c, HL_ERR_PARSE, "%s: expected an object {\"NAME\": VALUE, ...}", where);
        return 0;
    }
    int ok = 1;
    for (const cJSON *m = obj->child; m; m = m->next) {
        char w[256];
        snprintf(w, sizeof w, "%s.%s", where, m->string);
        if (m->string[0] == '\0') {
            perr(c, HL_ERR_PARSE, "%s: empty parameter name", where);
            ok = 0;
            continue;
        }
        char *v = value_text(c, m, w);
        if (!v) {
            ok = 0;
            continue;
        }
        ok = setlist_add(c, l, m->string, v) && ok;
        free(v);
    }
    return ok;
}

/* Append a run taking ownership of `name` and of the overrides in l (l is emptied). */
static int add_run(pctx *c, char *name, const char *group, setlist *l)
{
    hl_plan *p = c->p;
    if (!name) {
        nomem(c);
        return 0;
    }
    if (p->nruns == c->capruns) {
        size_t cap = c->capruns ? 2 * c->capruns : 16;
        hl_plan_run *g = realloc(p->runs, cap * sizeof *g);
        if (!g) {
            free(name);
            nomem(c);
            return 0;
        }
        p->runs = g;
        c->capruns = cap;
    }
    hl_plan_run *r = &p->runs[p->nruns];
    r->name = name;
    r->group = hl_strdup(group);
    r->sets = l->v;
    r->nsets = l->n;
    l->v = NULL;
    l->n = l->cap = 0;
    p->nruns++;
    if (!r->group) {
        nomem(c);
        return 0;
    }
    return 1;
}

static void read_settings(pctx *c, const cJSON *s)
{
    static const char *const allowed[] = {"stop", "step", "samples", "log", NULL};
    if (!check_members(c, s, "settings", allowed))
        return;
    hl_plan *p = c->p;
    const cJSON *v;
    if ((v = cJSON_GetObjectItemCaseSensitive(s, "stop")) != NULL) {
        if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble))
            perr(c, HL_ERR_PARSE, "settings.stop: expected a number (seconds)");
        p->has_stop = 1;
        p->stop = v->valuedouble;
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(s, "step")) != NULL) {
        if (!cJSON_IsNumber(v) || !(v->valuedouble > 0.0) || !isfinite(v->valuedouble))
            perr(c, HL_ERR_PARSE, "settings.step: expected a time step > 0 (seconds)");
        p->has_step = 1;
        p->step = v->valuedouble;
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(s, "samples")) != NULL) {
        double n = 0;
        if (whole_number(c, v, "settings.samples", 1, 1e9, &n)) {
            p->has_samples = 1;
            p->samples = (long)n;
        }
    }
    if ((v = cJSON_GetObjectItemCaseSensitive(s, "log")) != NULL) {
        int n = cJSON_GetArraySize(v);
        if (!cJSON_IsArray(v) || n == 0) {
            perr(c, HL_ERR_PARSE,
                 "settings.log: expected a non-empty list of variable names [\"vol.P1.p\"]");
            return;
        }
        p->logs = calloc((size_t)n, sizeof *p->logs);
        if (!p->logs) {
            nomem(c);
            return;
        }
        for (const cJSON *e = v->child; e; e = e->next) {
            if (!cJSON_IsString(e) || e->valuestring[0] == '\0') {
                perr(c, HL_ERR_PARSE, "settings.log[%zu]: expected a variable name",
                     p->nlogs);
                return;
            }
            if (!(p->logs[p->nlogs++] = hl_strdup(e->valuestring))) {
                nomem(c);
                return;
            }
        }
    }
}

static void read_variants(pctx *c, const cJSON *arr, const setlist *common)
{
    if (!cJSON_IsArray(arr)) {
        perr(c, HL_ERR_PARSE, "variants: expected a list [{\"name\": ..., \"set\": {...}}]");
        return;
    }
    static const char *const allowed[] = {"name", "set", NULL};
    size_t nvar = (size_t)cJSON_GetArraySize(arr);
    if (nvar > c->max_runs) {
        char lt[128];
        perr(c, HL_ERR_LIMIT, "variants: %zu runs, more than %s", nvar,
             runs_limit_text(c, lt, sizeof lt));
        return;
    }
    size_t k = 0;
    for (const cJSON *v = arr->child; v; v = v->next, k++) {
        char where[64];
        snprintf(where, sizeof where, "variants[%zu]", k);
        if (!check_members(c, v, where, allowed))
            continue;
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(v, "name");
        if (!cJSON_IsString(name)) {
            perr(c, HL_ERR_PARSE, "%s: missing \"name\" (a string)", where);
            continue;
        }
        if (!check_name(c, name->valuestring, where))
            continue;
        setlist l = {0};
        const cJSON *set = cJSON_GetObjectItemCaseSensitive(v, "set");
        int ok = setlist_append(c, &l, common);
        if (ok && set) {
            char w[128];
            snprintf(w, sizeof w, "%s.set", where);
            ok = read_set(c, set, w, &l);
        }
        if (ok)
            ok = add_run(c, hl_strdup(name->valuestring), "variants", &l);
        free_sets(l.v, l.n);
    }
}

/* One swept parameter: its name and, for a grid, its values; for a sampled sweep, its
 * range. */
typedef struct axis {
    const char *name;
    char **values;     /* grid */
    size_t nvalues;
    double lo, hi;     /* range */
    const char *unit;  /* range: appended to each value, NULL for SI */
    int log;           /* range: sample log-uniformly */
} axis;

static void free_axes(axis *a, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < a[i].nvalues; j++)
            free(a[i].values[j]);
        free(a[i].values);
    }
    free(a);
}

static int read_grid_axis(pctx *c, const cJSON *m, const char *where, axis *a)
{
    int n = cJSON_GetArraySize(m);
    if (!cJSON_IsArray(m) || n == 0) {
        perr(c, HL_ERR_PARSE, "%s: empty sweep: expected a non-empty list of values", where);
        return 0;
    }
    a->values = calloc((size_t)n, sizeof *a->values);
    if (!a->values) {
        nomem(c);
        return 0;
    }
    int ok = 1;
    for (const cJSON *e = m->child; e; e = e->next) {
        char w[340];
        snprintf(w, sizeof w, "%s[%zu]", where, a->nvalues);
        char *v = value_text(c, e, w);
        if (!v)
            ok = 0;
        else
            a->values[a->nvalues++] = v;
    }
    return ok;
}

static int read_range_axis(pctx *c, const cJSON *m, const char *where, axis *a)
{
    static const char *const allowed[] = {"min", "max", "unit", "scale", NULL};
    if (!check_members(c, m, where, allowed))
        return 0;
    const cJSON *lo = cJSON_GetObjectItemCaseSensitive(m, "min");
    const cJSON *hi = cJSON_GetObjectItemCaseSensitive(m, "max");
    const cJSON *unit = cJSON_GetObjectItemCaseSensitive(m, "unit");
    const cJSON *scale = cJSON_GetObjectItemCaseSensitive(m, "scale");
    if (!cJSON_IsNumber(lo) || !cJSON_IsNumber(hi)) {
        perr(c, HL_ERR_PARSE, "%s: expected numbers \"min\" and \"max\"", where);
        return 0;
    }
    a->lo = lo->valuedouble;
    a->hi = hi->valuedouble;
    if (!(a->hi > a->lo)) {
        perr(c, HL_ERR_PARSE, "%s: empty range: max (%.17g) must be greater than min (%.17g)",
             where, a->hi, a->lo);
        return 0;
    }
    if (unit && (!cJSON_IsString(unit) || unit->valuestring[0] == '\0')) {
        perr(c, HL_ERR_PARSE, "%s.unit: expected a unit such as \"bar\" or \"L\"", where);
        return 0;
    }
    a->unit = unit ? unit->valuestring : NULL;
    if (scale) {
        if (!cJSON_IsString(scale) || (strcmp(scale->valuestring, "linear") != 0 &&
                                       strcmp(scale->valuestring, "log") != 0)) {
            perr(c, HL_ERR_PARSE, "%s.scale: expected \"linear\" or \"log\"", where);
            return 0;
        }
        a->log = strcmp(scale->valuestring, "log") == 0;
        if (a->log && !(a->lo > 0.0)) {
            perr(c, HL_ERR_PARSE, "%s: a log scale needs min > 0", where);
            return 0;
        }
    }
    return 1;
}

/* Width of the zero-padded run number for n runs. */
static int digits(size_t n)
{
    int w = 1;
    while (n >= 10) {
        n /= 10;
        w++;
    }
    return w;
}

static char *range_value(const axis *a, double u)
{
    double x = a->log ? exp(log(a->lo) + u * (log(a->hi) - log(a->lo)))
                      : a->lo + u * (a->hi - a->lo);
    /* u < 1, but rounding may still land a hair outside; keep the stated range. */
    if (x < a->lo)
        x = a->lo;
    if (x > a->hi)
        x = a->hi;
    char buf[40];
    hl_json_number(x, buf, sizeof buf);
    return a->unit ? dup_printf("%s %s", buf, a->unit) : hl_strdup(buf);
}

/* Expand one sweep into runs. kind: 0 grid, 1 Latin hypercube, 2 uniform random. u holds
 * the sampled sweeps' unit-cube coordinates, n x naxes, row-major. */
static void emit_runs(pctx *c, const char *sname, const setlist *base, const axis *ax,
                      size_t nax, int kind, size_t n, const double *u)
{
    int w = digits(n);
    for (size_t k = 0; k < n && c->status == HL_OK; k++) {
        setlist l = {0};
        int ok = setlist_append(c, &l, base);
        size_t rest = k;
        /* Grid: the last parameter varies fastest (nested loops in the plan's order). */
        size_t *idx = kind == 0 ? calloc(nax, sizeof *idx) : NULL;
        if (kind == 0 && !idx) {
            nomem(c);
            ok = 0;
        }
        for (size_t j = nax; kind == 0 && ok && j-- > 0;) {
            idx[j] = rest % ax[j].nvalues;
            rest /= ax[j].nvalues;
        }
        for (size_t j = 0; ok && j < nax; j++) {
            if (kind == 0) {
                ok = setlist_add(c, &l, ax[j].name, ax[j].values[idx[j]]);
            } else {
                char *v = range_value(&ax[j], u[k * nax + j]);
                ok = v ? setlist_add(c, &l, ax[j].name, v) : (nomem(c), 0);
                free(v);
            }
        }
        free(idx);
        if (ok)
            add_run(c, dup_printf("%s-%0*zu", sname, w, k + 1), sname, &l);
        free_sets(l.v, l.n);
    }
}

/* The unit-cube samples of a sampled sweep (n x nax). Latin hypercube (McKay, Beckman &
 * Conover, Technometrics 21(2), 1979): each axis is cut into n equal strata and each
 * stratum holds exactly one sample; per axis, in plan order, a Fisher-Yates permutation of
 * the strata is drawn, then one uniform offset per sample. Random: per sample, one uniform
 * per axis in plan order. */
static double *sample_cube(size_t n, size_t nax, int lhs, uint64_t seed)
{
    double *u = malloc(n * nax * sizeof *u);
    size_t *perm = lhs ? malloc(n * sizeof *perm) : NULL;
    if (!u || (lhs && !perm)) {
        free(u);
        free(perm);
        return NULL;
    }
    hl_plan_rng r;
    hl_plan_rng_seed(&r, seed);
    if (!lhs) {
        for (size_t k = 0; k < n * nax; k++)
            u[k] = hl_plan_rng_uniform(&r);
        return u;
    }
    for (size_t j = 0; j < nax; j++) {
        for (size_t k = 0; k < n; k++)
            perm[k] = k;
        for (size_t k = n; k > 1; k--) {
            size_t pick = (size_t)(hl_plan_rng_uniform(&r) * (double)k);
            size_t t = perm[k - 1];
            perm[k - 1] = perm[pick];
            perm[pick] = t;
        }
        for (size_t k = 0; k < n; k++)
            u[k * nax + j] = ((double)perm[k] + hl_plan_rng_uniform(&r)) / (double)n;
    }
    free(perm);
    return u;
}

/* Keep a sensitivity sweep's design for its report (hl_plan.sens); 1 when u is taken. */
static int add_sens(pctx *c, const char *name, int sobol, const axis *ax, size_t k, size_t n,
                    int levels, size_t first, size_t nrows, double *u)
{
    hl_plan *p = c->p;
    hl_plan_sens *ns = realloc(p->sens, (p->nsens + 1) * sizeof *ns);
    if (!ns) {
        nomem(c);
        return 0;
    }
    p->sens = ns;
    hl_plan_sens *e = &p->sens[p->nsens];
    memset(e, 0, sizeof *e);
    e->name = hl_strdup(name);
    e->params = calloc(k + 1, sizeof *e->params);
    for (size_t i = 0; e->params && i < k; i++)
        if (!(e->params[i] = hl_strdup(ax[i].name))) {
            for (size_t j = 0; j < i; j++)
                free(e->params[j]);
            free(e->params);
            e->params = NULL;
        }
    if (!e->name || !e->params) {
        free(e->name);
        nomem(c);
        return 0;
    }
    e->method = sobol ? HL_SENS_SOBOL : HL_SENS_MORRIS;
    e->nparams = k;
    e->samples = n;
    e->levels = sobol ? 0 : levels;
    e->first_run = first;
    e->nruns = nrows;
    e->u = u;
    p->nsens++;
    return 1;
}

static void read_sweep(pctx *c, const cJSON *sw, size_t k, const setlist *common)
{
    static const char *const allowed[] = {"name", "set", "grid", "lhs", "random", "sobol",
                                          "morris", "samples", "seed", "levels", NULL};
    /* 0 grid, 1 Latin hypercube, 2 uniform random, 3 Sobol (Saltelli), 4 Morris */
    static const char *const kinds[] = {"grid", "lhs", "random", "sobol", "morris"};
    char where[64];
    snprintf(where, sizeof where, "sweeps[%zu]", k);
    if (!check_members(c, sw, where, allowed))
        return;
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(sw, "name");
    char defname[32];
    snprintf(defname, sizeof defname, "sweep%zu", k + 1);
    if (name && !cJSON_IsString(name)) {
        perr(c, HL_ERR_PARSE, "%s.name: expected a string", where);
        return;
    }
    const char *sname = name ? name->valuestring : defname;
    if (!check_name(c, sname, where))
        return;
    if (strcmp(sname, "variants") == 0) {
        perr(c, HL_ERR_PARSE, "%s: the sweep name 'variants' is reserved", where);
        return;
    }
    int kind = -1, nkinds = 0;
    const cJSON *params = NULL;
    for (int i = 0; i < 5; i++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(sw, kinds[i]);
        if (v) {
            kind = i;
            params = v;
            nkinds++;
        }
    }
    if (nkinds != 1) {
        perr(c, HL_ERR_PARSE, "%s: expected exactly one of \"grid\", \"lhs\", \"random\", "
             "\"sobol\", \"morris\"",
             where);
        return;
    }
    char pwhere[96];
    snprintf(pwhere, sizeof pwhere, "%s.%s", where, kinds[kind]);
    int nax = cJSON_GetArraySize(params);
    if (!cJSON_IsObject(params) || nax == 0) {
        perr(c, HL_ERR_PARSE, "%s: empty sweep: expected an object of parameters {\"NAME\": %s}",
             pwhere, kind == 0 ? "[values]" : "{\"min\": A, \"max\": B}");
        return;
    }
    const cJSON *samples = cJSON_GetObjectItemCaseSensitive(sw, "samples");
    const cJSON *seed = cJSON_GetObjectItemCaseSensitive(sw, "seed");
    double nsamp = 0, seedv = 0;
    if (kind == 0 && (samples || seed)) {
        perr(c, HL_ERR_PARSE, "%s: \"samples\" and \"seed\" belong to sampled sweeps; a grid "
             "runs every combination of its values", where);
        return;
    }
    const cJSON *levels = cJSON_GetObjectItemCaseSensitive(sw, "levels");
    double nlev = 4;
    if (levels && kind != 4) {
        perr(c, HL_ERR_PARSE, "%s: \"levels\" belongs to \"morris\" sweeps", where);
        return;
    }
    if (levels) {
        char w[96];
        snprintf(w, sizeof w, "%s.levels", where);
        if (!whole_number(c, levels, w, 2, 1000, &nlev))
            return;
        if ((long)nlev % 2 != 0) {
            perr(c, HL_ERR_PARSE, "%s: expected an even number of levels (4, 6, 8 ...)", w);
            return;
        }
    }
    if (kind != 0) {
        if (!samples || !seed) {
            perr(c, HL_ERR_PARSE,
                 "%s: a %s sweep needs \"samples\" (%s) and \"seed\" (a whole "
                 "number; the same seed gives the same runs)",
                 where, kinds[kind],
                 kind == 3   ? "N: N (k + 2) runs for k parameters"
                 : kind == 4 ? "r, the trajectories: r (k + 1) runs"
                             : "how many runs");
            return;
        }
        char w[96];
        snprintf(w, sizeof w, "%s.samples", where);
        if (!whole_number(c, samples, w, 1, PLAN_MAX_SEED, &nsamp))
            return;
        if (nsamp > (double)c->max_runs) {
            char lt[128];
            perr(c, HL_ERR_LIMIT, "%s: %.17g runs, more than %s", w, nsamp,
                 runs_limit_text(c, lt, sizeof lt));
            return;
        }
        snprintf(w, sizeof w, "%s.seed", where);
        if (!whole_number(c, seed, w, 0, PLAN_MAX_SEED, &seedv))
            return;
    }

    axis *ax = calloc((size_t)nax, sizeof *ax);
    setlist base = {0};
    if (!ax) {
        nomem(c);
        return;
    }
    int ok = setlist_append(c, &base, common);
    const cJSON *set = cJSON_GetObjectItemCaseSensitive(sw, "set");
    if (ok && set) {
        char w[96];
        snprintf(w, sizeof w, "%s.set", where);
        ok = read_set(c, set, w, &base);
    }
    size_t total = 1, j = 0;
    for (const cJSON *m = params->child; m; m = m->next, j++) {
        char w[300];
        snprintf(w, sizeof w, "%s.%s", pwhere, m->string);
        ax[j].name = m->string;
        if (m->string[0] == '\0') {
            perr(c, HL_ERR_PARSE, "%s: empty parameter name", pwhere);
            ok = 0;
            continue;
        }
        for (const cJSON *e = params->child; e != m; e = e->next)
            if (strcmp(e->string, m->string) == 0) {
                perr(c, HL_ERR_PARSE, "%s: parameter '%s' appears twice", pwhere, m->string);
                ok = 0;
            }
        if (kind == 0) {
            if (!read_grid_axis(c, m, w, &ax[j])) {
                ok = 0;
                continue;
            }
            if (total > c->max_runs / ax[j].nvalues) {
                char lt[128];
                perr(c, HL_ERR_LIMIT, "%s: the grid has more runs than %s", where,
                     runs_limit_text(c, lt, sizeof lt));
                ok = 0;
                break;
            }
            total *= ax[j].nvalues;
        } else if (!read_range_axis(c, m, w, &ax[j])) {
            ok = 0;
        }
    }
    if (ok) {
        size_t npar = (size_t)nax;
        /* runs: a sensitivity sweep makes more than its samples */
        double per = kind == 3 ? (double)(npar + 2) : kind == 4 ? (double)(npar + 1) : 1.0;
        size_t n = kind == 0 ? total : (size_t)nsamp;
        double *u = NULL;
        char lt[128];
        if ((double)c->p->nruns + (double)n * per > (double)c->max_runs)
            perr(c, HL_ERR_LIMIT, "the plan has more runs than %s",
                 runs_limit_text(c, lt, sizeof lt));
        else if (kind == 1 || kind == 2) {
            if (!(u = sample_cube(n, npar, kind == 1, (uint64_t)seedv)))
                nomem(c);
        } else if (kind == 3 && !(u = hl_sens_sobol_points(npar, n, (uint64_t)seedv)))
            nomem(c);
        else if (kind == 4 && !(u = hl_sens_morris_points(npar, n, (int)nlev, (uint64_t)seedv)))
            nomem(c);
        if (c->status == HL_OK) {
            size_t first = c->p->nruns, nrows = (size_t)((double)n * per);
            emit_runs(c, sname, &base, ax, npar, kind == 0 ? 0 : 1, nrows, u);
            if (kind >= 3 && c->status == HL_OK && add_sens(c, sname, kind == 3, ax, npar, n,
                                                            (int)nlev, first, nrows, u))
                u = NULL; /* the plan keeps it */
        }
        free(u);
    }
    free_sets(base.v, base.n);
    free_axes(ax, (size_t)nax);
}

static void read_metrics(pctx *c, const cJSON *arr)
{
    static const char *const allowed[] = {"name", "var", "stat", "threshold", "direction",
                                          NULL};
    hl_plan *p = c->p;
    int n = cJSON_GetArraySize(arr);
    if (!cJSON_IsArray(arr)) {
        perr(c, HL_ERR_PARSE, "metrics: expected a list [{\"var\": ..., \"stat\": ...}]");
        return;
    }
    p->metrics = calloc((size_t)n + 1, sizeof *p->metrics);
    if (!p->metrics) {
        nomem(c);
        return;
    }
    size_t k = 0;
    for (const cJSON *e = arr->child; e; e = e->next, k++) {
        char where[64];
        snprintf(where, sizeof where, "metrics[%zu]", k);
        if (!check_members(c, e, where, allowed))
            continue;
        const cJSON *var = cJSON_GetObjectItemCaseSensitive(e, "var");
        const cJSON *stat = cJSON_GetObjectItemCaseSensitive(e, "stat");
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(e, "name");
        const cJSON *thr = cJSON_GetObjectItemCaseSensitive(e, "threshold");
        const cJSON *dir = cJSON_GetObjectItemCaseSensitive(e, "direction");
        if (!cJSON_IsString(var) || var->valuestring[0] == '\0') {
            perr(c, HL_ERR_PARSE, "%s: missing \"var\" (a logged variable, e.g. \"vol.P1.p\")",
                 where);
            continue;
        }
        int s = -1;
        for (size_t i = 0; cJSON_IsString(stat) && i < sizeof stat_names / sizeof stat_names[0];
             i++)
            if (strcmp(stat->valuestring, stat_names[i]) == 0)
                s = (int)i;
        if (s < 0) {
            perr(c, HL_ERR_PARSE,
                 "%s: \"stat\" must be one of min, max, final, mean, time_to, time_of_max, "
                 "time_of_min", where);
            continue;
        }
        if (name && (!cJSON_IsString(name) || name->valuestring[0] == '\0')) {
            perr(c, HL_ERR_PARSE, "%s.name: expected a non-empty string", where);
            continue;
        }
        hl_plan_metric *m = &p->metrics[p->nmetrics];
        m->stat = (hl_metric_stat)s;
        if (m->stat == HL_METRIC_TIME_TO) {
            if (!thr) {
                perr(c, HL_ERR_PARSE, "%s: time_to needs a \"threshold\" (\"63 bar\" or SI)",
                     where);
                continue;
            }
            char w[96];
            snprintf(w, sizeof w, "%s.threshold", where);
            if (!(m->threshold_text = value_text(c, thr, w)))
                continue;
            if (dir && (!cJSON_IsString(dir) || (strcmp(dir->valuestring, "rising") != 0 &&
                                                 strcmp(dir->valuestring, "falling") != 0))) {
                perr(c, HL_ERR_PARSE, "%s.direction: expected \"rising\" or \"falling\"", where);
                free(m->threshold_text);
                m->threshold_text = NULL;
                continue;
            }
            m->falling = dir && strcmp(dir->valuestring, "falling") == 0;
        } else if (thr || dir) {
            perr(c, HL_ERR_PARSE, "%s: \"threshold\" and \"direction\" belong to time_to",
                 where);
            continue;
        }
        m->var = hl_strdup(var->valuestring);
        m->name = name ? hl_strdup(name->valuestring)
                       : dup_printf("%s(%s)", stat_names[s], var->valuestring);
        p->nmetrics++;
        if (!m->var || !m->name) {
            nomem(c);
            return;
        }
        for (size_t i = 0; i + 1 < p->nmetrics; i++)
            if (strcmp(p->metrics[i].name, m->name) == 0)
                perr(c, HL_ERR_PARSE, "%s: a metric named '%s' is already defined", where,
                     m->name);
    }
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

static void check_unique_names(pctx *c)
{
    hl_plan *p = c->p;
    const char **names = malloc(p->nruns * sizeof *names);
    if (!names) {
        nomem(c);
        return;
    }
    for (size_t i = 0; i < p->nruns; i++)
        names[i] = p->runs[i].name;
    qsort(names, p->nruns, sizeof *names, cmp_names);
    for (size_t i = 1; i < p->nruns; i++)
        if (strcmp(names[i - 1], names[i]) == 0 && (i < 2 || strcmp(names[i - 2], names[i])))
            perr(c, HL_ERR_DUPLICATE, "two runs are named '%s' (run names must be unique)",
                 names[i]);
    free(names);
}

/* Resolve the model against the plan's folder (an absolute path stays as it is). */
static char *resolve_model(const char *plan, const char *model)
{
    const char *slash = strrchr(plan, '/');
    if (model[0] == '/' || !slash)
        return hl_strdup(model);
    return dup_printf("%.*s/%s", (int)(slash - plan), plan, model);
}

/* Line (1-based) and a short excerpt of text at pos, for a JSON syntax error. */
static void error_at(pctx *c, const char *text, size_t len, const char *pos)
{
    int line = 1;
    if (!pos || pos < text || pos > text + len)
        pos = text + len;
    for (const char *q = text; q < pos; q++)
        line += *q == '\n';
    char near[24];
    size_t n = 0;
    while (n < sizeof near - 1 && pos + n < text + len && pos[n] != '\n')
        n++;
    memcpy(near, pos, n);
    near[n] = '\0';
    hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(c->path, line),
                  n ? "malformed JSON near '%s'" : "malformed JSON (unexpected end)%s", near);
    c->status = HL_ERR_PARSE;
}

/* What cJSON would take silently, refused at its line: a "\u0000" escape (the C string
 * cJSON makes ends there, so a path or name would be cut short) and a number that is not
 * finite as a double (1e999 becomes infinity, which a plan cannot mean and which JSON
 * writes back as null). 0 after reporting. */
static int scan_text(pctx *c, const char *text, size_t len)
{
    int line = 1, in_string = 0, ok = 1;
    for (size_t i = 0; i < len; i++) {
        char ch = text[i];
        if (ch == '\n') {
            line++;
        } else if (in_string && ch == '\\' && i + 1 < len) {
            if (text[i + 1] == 'u' && i + 5 < len && strncmp(text + i + 2, "0000", 4) == 0) {
                hl_diag_error(c->d, HL_ERR_PARSE, hl_where_file(c->path, line),
                              "a string holds \"\\u0000\" (a NUL character): names, paths "
                              "and values cannot contain it");
                ok = 0;
            }
            i++; /* the escaped character */
        } else if (ch == '"') {
            in_string = !in_string;
        } else if (!in_string && (ch == '-' || (ch >= '0' && ch <= '9'))) {
            char *end = NULL;
            double v = strtod(text + i, &end);
            if (end > text + i) {
                if (!isfinite(v)) {
                    hl_diag_error(c->d, HL_ERR_RANGE, hl_where_file(c->path, line),
                                  "the number '%.*s' is out of the range of a double "
                                  "(about 1.8e308)",
                                  (int)((end - (text + i)) < 40 ? end - (text + i) : 40),
                                  text + i);
                    ok = 0;
                }
                i = (size_t)(end - text) - 1;
            }
        }
    }
    if (!ok && c->status == HL_OK)
        c->status = HL_ERR_PARSE;
    return ok;
}

hl_status hl_plan_parse(const char *text, size_t len, const char *path, hl_plan *p,
                        hl_diag *d)
{
    return hl_plan_parse_with_limits(text, len, path, NULL, p, d);
}

hl_status hl_plan_parse_with_limits(const char *text, size_t len, const char *path,
                                    const hl_limits *lim, hl_plan *p, hl_diag *d)
{
    memset(p, 0, sizeof *p);
    pctx c = {path, d, HL_OK, p, 0, 0, hl_limit_get(lim, HL_LIMIT_PLAN_RUNS)};
    p->path = hl_strdup(path);
    if (!p->path)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    if (memchr(text, '\0', len)) {
        perr(&c, HL_ERR_PARSE, "the plan contains a NUL byte; it is not a JSON text file");
        hl_plan_free(p);
        return c.status;
    }
    if (!scan_text(&c, text, len)) {
        hl_plan_free(p);
        return c.status;
    }
    /* cJSON wants the terminator inside the length to refuse trailing garbage. */
    char *copy = malloc(len + 1);
    if (!copy) {
        hl_plan_free(p);
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    }
    memcpy(copy, text, len);
    copy[len] = '\0';
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(copy, len + 1, &end, 1);
    if (!root) {
        error_at(&c, copy, len, end ? end : cJSON_GetErrorPtr());
        free(copy);
        hl_plan_free(p);
        return c.status;
    }
    free(copy);
    static const char *const allowed[] = {"description", "model", "settings", "set",
                                          "variants", "sweeps", "metrics", NULL};
    if (check_members(&c, root, "the plan", allowed)) {
        const cJSON *model = cJSON_GetObjectItemCaseSensitive(root, "model");
        if (!cJSON_IsString(model) || model->valuestring[0] == '\0')
            perr(&c, HL_ERR_PARSE, "missing \"model\": the base model file, relative to the "
                 "plan's folder");
        else if (!(p->model = resolve_model(path, model->valuestring)))
            nomem(&c);
        const cJSON *v;
        if ((v = cJSON_GetObjectItemCaseSensitive(root, "settings")) != NULL)
            read_settings(&c, v);
        if ((v = cJSON_GetObjectItemCaseSensitive(root, "metrics")) != NULL)
            read_metrics(&c, v);
        setlist common = {0};
        if ((v = cJSON_GetObjectItemCaseSensitive(root, "set")) != NULL)
            read_set(&c, v, "set", &common);
        const cJSON *variants = cJSON_GetObjectItemCaseSensitive(root, "variants");
        const cJSON *sweeps = cJSON_GetObjectItemCaseSensitive(root, "sweeps");
        if (variants)
            read_variants(&c, variants, &common);
        if (sweeps && !cJSON_IsArray(sweeps))
            perr(&c, HL_ERR_PARSE, "sweeps: expected a list [{\"grid\": {...}}, ...]");
        else if (sweeps) {
            size_t k = 0;
            for (const cJSON *s = sweeps->child; s; s = s->next, k++)
                read_sweep(&c, s, k, &common);
        }
        free_sets(common.v, common.n);
        if (c.status == HL_OK && p->nruns == 0)
            perr(&c, HL_ERR_PARSE, "the plan has no runs: add \"variants\" or \"sweeps\"");
        if (c.status == HL_OK)
            check_unique_names(&c);
    }
    cJSON_Delete(root);
    if (c.status != HL_OK)
        hl_plan_free(p);
    return c.status;
}

hl_status hl_plan_read(const char *path, hl_plan *p, hl_diag *d)
{
    return hl_plan_read_with_limits(path, NULL, p, d);
}

hl_status hl_plan_read_with_limits(const char *path, const hl_limits *lim, hl_plan *p,
                                   hl_diag *d)
{
    memset(p, 0, sizeof *p);
    size_t n = 0;
    size_t max = hl_limit_get(lim, HL_LIMIT_PLAN_SIZE);
    char *buf = NULL;
    hl_file_error e;
    hl_status rs = hl_file_read(path, max, &buf, &n, &e);
    if (rs == HL_ERR_LIMIT) {
        char lt[HL_LIMIT_TEXT];
        return hl_diag_error(d, HL_ERR_LIMIT, hl_where_file(path, 0),
                             "cannot read the plan: larger than the limit of %s; is it a "
                             "plan? %s",
                             hl_limit_format(HL_LIMIT_PLAN_SIZE, max, lt, sizeof lt),
                             hl_limit_hint(HL_LIMIT_PLAN_SIZE));
    }
    if (rs != HL_OK)
        return hl_diag_error(d, rs, hl_where_file(path, 0), "cannot read the plan: %s",
                             e.fail == HL_FILE_NOT_REGULAR ? "not a regular file"
                             : e.fail == HL_FILE_NOMEM     ? "out of memory"
                                                           : strerror(e.err));
    hl_status s = hl_plan_parse_with_limits(buf, n, path, lim, p, d);
    free(buf);
    return s;
}

void hl_plan_free(hl_plan *p)
{
    free(p->path);
    free(p->model);
    for (size_t i = 0; i < p->nlogs; i++)
        free(p->logs[i]);
    free(p->logs);
    for (size_t i = 0; i < p->nruns; i++) {
        free(p->runs[i].name);
        free(p->runs[i].group);
        free_sets(p->runs[i].sets, p->runs[i].nsets);
    }
    free(p->runs);
    for (size_t i = 0; i < p->nmetrics; i++) {
        free(p->metrics[i].name);
        free(p->metrics[i].var);
        free(p->metrics[i].threshold_text);
    }
    free(p->metrics);
    for (size_t i = 0; i < p->nsens; i++) {
        free(p->sens[i].name);
        for (size_t j = 0; j < p->sens[i].nparams; j++)
            free(p->sens[i].params[j]);
        free(p->sens[i].params);
        free(p->sens[i].u);
    }
    free(p->sens);
    memset(p, 0, sizeof *p);
}
