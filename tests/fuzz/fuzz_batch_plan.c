/* Fuzz target: the batch plan reader (tools/batch_plan.c, docs/batch.md) from a memory
 * buffer (hl_plan_parse), with every sweep expanded into its runs.
 *
 * Properties checked beyond "no crash, no leak, no sanitizer report":
 *   - a plan reads exactly when it has runs; a failure leaves the plan zeroed and has a
 *     message; a plan that reads has a model and every run a name, a group and complete
 *     overrides;
 *   - reading is deterministic (batch_plan.h: "the same plan gives the same runs, names and
 *     values on every machine"): the same text read again gives the same runs, overrides
 *     and metrics;
 *   - each metric, computed over a short series made from the input bytes, is NaN or lies
 *     in the series' finite value range (min, max, mean) or time span (time_to, time_of_*);
 *     final is the last sample.
 */
#include <math.h>
#include <string.h>

#include <hoplite/batch_plan.h>
#include "fuzz_common.h"

static int same_text(const char *a, const char *b)
{
    return (a == NULL) == (b == NULL) && (!a || strcmp(a, b) == 0);
}

static void check_same(const hl_plan *a, const hl_plan *b)
{
    if (a->nruns != b->nruns || a->nmetrics != b->nmetrics || a->nlogs != b->nlogs ||
        !same_text(a->model, b->model))
        fz_fail("the same plan read twice gives different plans", NULL);
    for (size_t i = 0; i < a->nruns; i++) {
        const hl_plan_run *r = &a->runs[i], *q = &b->runs[i];
        if (!same_text(r->name, q->name) || !same_text(r->group, q->group) ||
            r->nsets != q->nsets)
            fz_fail("the same plan read twice gives different runs", NULL);
        for (size_t k = 0; k < r->nsets; k++)
            if (!same_text(r->sets[k].name, q->sets[k].name) ||
                !same_text(r->sets[k].value, q->sets[k].value))
                fz_fail("the same plan read twice gives different overrides", NULL);
    }
    for (size_t i = 0; i < a->nmetrics; i++)
        if (!same_text(a->metrics[i].name, b->metrics[i].name) ||
            a->metrics[i].stat != b->metrics[i].stat)
            fz_fail("the same plan read twice gives different metrics", NULL);
}

static void check_plan(const hl_plan *p)
{
    if (!p->model || !p->model[0] || !p->path)
        fz_fail("a plan that reads has no model or path", NULL);
    if (p->nruns > (size_t)HL_PLAN_MAX_RUNS)
        fz_fail("a plan that reads has more runs than HL_PLAN_MAX_RUNS", NULL);
    for (size_t i = 0; i < p->nlogs; i++)
        if (!p->logs[i] || !p->logs[i][0])
            fz_fail("settings.log holds an empty name", NULL);
    for (size_t i = 0; i < p->nruns; i++) {
        const hl_plan_run *r = &p->runs[i];
        if (!r->name || !r->name[0] || !r->group || (r->nsets && !r->sets))
            fz_fail("a run without a name, a group or its overrides", NULL);
        for (size_t k = 0; k < r->nsets; k++)
            if (!r->sets[k].name || !r->sets[k].name[0] || !r->sets[k].value ||
                !r->sets[k].value[0])
                fz_fail("an override without a name or a value", NULL);
    }
    for (size_t i = 0; i < p->nmetrics; i++) {
        const hl_plan_metric *m = &p->metrics[i];
        if (!m->name || !m->var || (m->stat == HL_METRIC_TIME_TO) != (m->threshold_text != NULL))
            fz_fail("a metric without a name or variable, or a threshold out of place", NULL);
    }
}

/* Each metric over 16 samples taken from the input (a value per byte, some non-finite). */
static void check_metrics(hl_plan *p, const uint8_t *data, size_t size)
{
    enum { N = 16 };
    double t[N], v[N], lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < N; k++) {
        unsigned b = size ? data[(k * 7u) % size] : 0u;
        t[k] = 0.1 * (double)k;
        v[k] = b == 255u ? NAN : b == 254u ? INFINITY : (double)b - 100.0;
        if (isfinite(v[k])) {
            lo = fmin(lo, v[k]);
            hi = fmax(hi, v[k]);
        }
    }
    for (size_t i = 0; i < p->nmetrics; i++) {
        hl_plan_metric *m = &p->metrics[i];
        /* the command converts the threshold text with the variable's unit; here, a value
         * inside the series' range */
        m->threshold = size ? (double)data[i % size] - 100.0 : 0.0;
        double x = hl_metric_compute(m, t, v, N);
        if (isnan(x))
            continue;
        if (m->stat == HL_METRIC_FINAL) {
            if (x != v[N - 1])
                fz_fail("final is not the last sample", NULL);
            continue;
        }
        int is_time = m->stat == HL_METRIC_TIME_TO || m->stat == HL_METRIC_TIME_OF_MAX ||
                      m->stat == HL_METRIC_TIME_OF_MIN;
        /* mean rounding: allow a few ulps beyond the range */
        double a = is_time ? t[0] : lo, b = is_time ? t[N - 1] : hi;
        double slack = 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b)));
        if (!(x >= a - slack && x <= b + slack))
            fz_fail("a metric outside its series' range or time span", NULL);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    hl_plan p;
    /* a path with a folder, so that "model" is resolved against it */
    hl_status s = hl_plan_parse((const char *)data, size, "plans/fuzz.json", &p, d);
    if ((s == HL_OK) != (p.nruns > 0))
        fz_fail("hl_plan_parse: status and runs disagree", d);
    if (s != HL_OK) {
        if (hl_diag_errors(d) == 0)
            fz_fail("hl_plan_parse failed without a message", d);
        if (p.path || p.model || p.runs || p.metrics || p.logs)
            fz_fail("hl_plan_parse failed and left the plan filled", d);
    } else {
        check_plan(&p);
        hl_plan again;
        hl_diag *d2 = hl_diag_create();
        if (d2) {
            if (hl_plan_parse((const char *)data, size, "plans/fuzz.json", &again, d2) !=
                HL_OK)
                fz_fail("a plan that read once does not read again", d2);
            check_same(&p, &again);
            hl_plan_free(&again);
            hl_diag_destroy(d2);
        }
        check_metrics(&p, data, size);
        hl_plan_free(&p);
    }
    hl_diag_destroy(d);
    return 0;
}
