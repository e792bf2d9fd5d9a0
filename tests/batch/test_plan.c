/* hoplite batch — plan reading, sweep expansion and metrics, on their own (batch_plan.h,
 * batch_store.h; docs/batch.md). Plans are parsed from text; no model is loaded. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/batch_plan.h>
#include <hoplite/batch_store.h>
#include "testkit.h"

/* Parse `text` as "dir/plan.json" into *p; returns the status, messages in *d. */
static hl_status parse(const char *text, hl_plan *p, hl_diag *d)
{
    return hl_plan_parse(text, strlen(text), "dir/plan.json", p, d);
}

/* The value run r sets for `name` (the last one), or NULL. */
static const char *value_of(const hl_plan_run *r, const char *name)
{
    const char *v = NULL;
    for (size_t k = 0; k < r->nsets; k++)
        if (strcmp(r->sets[k].name, name) == 0)
            v = r->sets[k].value;
    return v;
}

static int test_grid_order_and_names(void)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    ENSURE_OK(parse("{\"model\": \"m.xml\", \"set\": {\"bulk\": \"1.2e9 Pa\"},"
                    " \"variants\": [{\"name\": \"base\"}],"
                    " \"sweeps\": [{\"name\": \"g\", \"grid\": {\"a\": [1, 2],"
                    " \"b\": [\"x\", \"y\", 0.1]}}]}",
                    &p, d),
              d);
    ENSURE(strcmp(p.model, "dir/m.xml") == 0);
    ENSURE(p.nruns == 7);
    ENSURE(strcmp(p.runs[0].name, "base") == 0);
    ENSURE(strcmp(p.runs[0].group, "variants") == 0);
    ENSURE(p.runs[0].nsets == 1 && strcmp(value_of(&p.runs[0], "bulk"), "1.2e9 Pa") == 0);
    /* Nested loops in plan order: the last parameter varies fastest. */
    static const char *const want_a[] = {"1", "1", "1", "2", "2", "2"};
    static const char *const want_b[] = {"x", "y", "0.1", "x", "y", "0.1"};
    for (size_t k = 0; k < 6; k++) {
        const hl_plan_run *r = &p.runs[1 + k];
        char name[16];
        snprintf(name, sizeof name, "g-%zu", k + 1);
        ENSURE(strcmp(r->name, name) == 0);
        ENSURE(strcmp(r->group, "g") == 0);
        ENSURE(r->nsets == 3); /* the common set first, then the swept values */
        ENSURE(strcmp(r->sets[0].name, "bulk") == 0);
        ENSURE(strcmp(value_of(r, "a"), want_a[k]) == 0);
        ENSURE(strcmp(value_of(r, "b"), want_b[k]) == 0);
    }
    hl_plan_free(&p);
    hl_diag_destroy(d);
    return 0;
}

/* Values of parameter `name` over the runs of a plan, as numbers. */
static void values(const hl_plan *p, const char *name, double *out)
{
    for (size_t i = 0; i < p->nruns; i++)
        out[i] = strtod(value_of(&p->runs[i], name), NULL);
}

static const char *const lhs_plan =
    "{\"model\": \"m.xml\", \"sweeps\": [{\"name\": \"h\", \"samples\": 20, \"seed\": SEED,"
    " \"lhs\": {\"kc\": {\"min\": 1e-11, \"max\": 5e-11},"
    " \"v\": {\"min\": 0.5, \"max\": 2, \"unit\": \"L\", \"scale\": \"log\"}}}]}";

static hl_status parse_seed(const char *tmpl, int seed, hl_plan *p, hl_diag *d)
{
    char text[1024];
    const char *at = strstr(tmpl, "SEED");
    snprintf(text, sizeof text, "%.*s%d%s", (int)(at - tmpl), tmpl, seed, at + 4);
    return parse(text, p, d);
}

static int test_lhs_strata(void)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    ENSURE_OK(parse_seed(lhs_plan, 7, &p, d), d);
    ENSURE(p.nruns == 20);
    ENSURE(strcmp(p.runs[0].name, "h-01") == 0 && strcmp(p.runs[19].name, "h-20") == 0);
    double kc[20], v[20];
    values(&p, "kc", kc);
    values(&p, "v", v);
    /* Each of the 20 equal strata of each axis holds exactly one sample (linear for kc,
     * logarithmic for v); every value is inside its range; v carries its unit. */
    int seen_kc[20] = {0}, seen_v[20] = {0};
    for (size_t i = 0; i < 20; i++) {
        ENSURE(kc[i] >= 1e-11 && kc[i] <= 5e-11);
        ENSURE(v[i] >= 0.5 && v[i] <= 2);
        ENSURE(strstr(value_of(&p.runs[i], "v"), " L") != NULL);
        int sk = (int)floor((kc[i] - 1e-11) / 4e-11 * 20);
        int sv = (int)floor(log(v[i] / 0.5) / log(4.0) * 20);
        ENSURE(sk >= 0 && sk < 20 && sv >= 0 && sv < 20);
        seen_kc[sk]++;
        seen_v[sv]++;
    }
    for (size_t s = 0; s < 20; s++)
        ENSURE(seen_kc[s] == 1 && seen_v[s] == 1);
    hl_plan_free(&p);
    hl_diag_destroy(d);
    return 0;
}

static int test_sampling_deterministic(void)
{
    hl_diag *d = hl_diag_create();
    static const char *const rnd_plan =
        "{\"model\": \"m.xml\", \"sweeps\": [{\"samples\": 50, \"seed\": SEED,"
        " \"random\": {\"a\": {\"min\": -1, \"max\": 1}}}]}";
    const char *const plans[2] = {lhs_plan, rnd_plan};
    for (int k = 0; k < 2; k++) {
        hl_plan p1, p2, p3;
        ENSURE_OK(parse_seed(plans[k], 11, &p1, d), d);
        ENSURE_OK(parse_seed(plans[k], 11, &p2, d), d);
        ENSURE_OK(parse_seed(plans[k], 12, &p3, d), d);
        ENSURE(p1.nruns == p2.nruns && p1.nruns == p3.nruns);
        size_t differ = 0;
        for (size_t i = 0; i < p1.nruns; i++) {
            ENSURE(strcmp(p1.runs[i].name, p2.runs[i].name) == 0);
            for (size_t j = 0; j < p1.runs[i].nsets; j++) {
                ENSURE(strcmp(p1.runs[i].sets[j].value, p2.runs[i].sets[j].value) == 0);
                differ += strcmp(p1.runs[i].sets[j].value, p3.runs[i].sets[j].value) != 0;
            }
        }
        /* Another seed gives other values (all of them, with probability ~1). */
        ENSURE(differ == p1.nruns * p1.runs[0].nsets);
        hl_plan_free(&p1);
        hl_plan_free(&p2);
        hl_plan_free(&p3);
    }
    /* The uniform sweep's default name and its values' spread. */
    hl_plan p;
    ENSURE_OK(parse_seed(rnd_plan, 3, &p, d), d);
    ENSURE(strcmp(p.runs[0].name, "sweep1-01") == 0);
    double a[50], lo = 1, hi = -1;
    values(&p, "a", a);
    for (size_t i = 0; i < 50; i++) {
        ENSURE(a[i] >= -1 && a[i] < 1);
        lo = fmin(lo, a[i]);
        hi = fmax(hi, a[i]);
    }
    ENSURE(lo < -0.5 && hi > 0.5);
    hl_plan_free(&p);
    /* The generator itself: SplitMix64 from seed 0 (reference value of the published
     * algorithm's first output). */
    hl_plan_rng r;
    hl_plan_rng_seed(&r, 0);
    ENSURE(hl_plan_rng_next(&r) == 0xe220a8397b1dcdafULL);
    hl_diag_destroy(d);
    return 0;
}

/* Each bad plan fails with a message containing `needle` and naming the file. */
static int expect_error(const char *text, const char *needle)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    hl_status s = parse(text, &p, d);
    if (s == HL_OK || !tk_diag_has(d, needle) || !tk_diag_has(d, "dir/plan.json")) {
        fprintf(stderr, "plan %s\n  status %s, expected a message with \"%s\":\n", text,
                hl_status_name(s), needle);
        tk_print_diag(d);
        if (s == HL_OK)
            hl_plan_free(&p);
        hl_diag_destroy(d);
        return 1;
    }
    ENSURE(p.nruns == 0 && p.runs == NULL); /* freed and zeroed */
    ENSURE(hl_status_exit_code(s) == 3);
    hl_diag_destroy(d);
    return 0;
}

static int test_bad_plans(void)
{
    ENSURE(!expect_error("{\"model\": \"m.xml\",\n \"variants\": [}", "dir/plan.json:2:"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": []", "unexpected end"));
    ENSURE(!expect_error("{\"variants\": [{\"name\": \"a\"}]}", "missing \"model\""));
    ENSURE(!expect_error("{\"model\": \"m.xml\"}", "no runs"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweep\": []}", "unknown member 'sweep'"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"grid\": {}}]}",
                         "empty sweep"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"grid\": {\"a\": []}}]}",
                         "empty sweep"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"lhs\": {\"a\": {\"min\": 1,"
                         " \"max\": 1}}, \"samples\": 3, \"seed\": 1}]}",
                         "empty range"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"lhs\": {\"a\": {\"min\": 0,"
                         " \"max\": 1}}, \"samples\": 0, \"seed\": 1}]}",
                         "sweeps[0].samples"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"random\": {\"a\": {\"min\": 0,"
                         " \"max\": 1}}, \"samples\": 4}]}",
                         "\"seed\""));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"sweeps\": [{\"grid\": {\"a\": [1]},"
                         " \"lhs\": {}}]}",
                         "exactly one of"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\"},"
                         " {\"name\": \"a\"}]}",
                         "two runs are named 'a'"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"../x\"}]}",
                         "not usable as a file name"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\","
                         " \"set\": {\"kc\": true}}]}",
                         "variants[0].set.kc"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\"}],"
                         " \"metrics\": [{\"var\": \"x.out\", \"stat\": \"median\"}]}",
                         "\"stat\" must be one of"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\"}],"
                         " \"metrics\": [{\"var\": \"x.out\", \"stat\": \"time_to\"}]}",
                         "threshold"));
    ENSURE(!expect_error("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\"}],"
                         " \"settings\": {\"step\": -1}}",
                         "settings.step"));
    return 0;
}

static int test_metrics(void)
{
    /* A ramp up to 4 at t = 2, then down to 0 at t = 4, sampled every 0.5 s. */
    double t[9], v[9];
    for (int k = 0; k < 9; k++) {
        t[k] = 0.5 * k;
        v[k] = t[k] <= 2 ? 2 * t[k] : 8 - 2 * t[k];
    }
    hl_plan_metric m;
    memset(&m, 0, sizeof m);
    m.stat = HL_METRIC_MAX;
    ENSURE(hl_metric_compute(&m, t, v, 9) == 4);
    m.stat = HL_METRIC_MIN;
    ENSURE(hl_metric_compute(&m, t, v, 9) == 0);
    m.stat = HL_METRIC_FINAL;
    ENSURE(hl_metric_compute(&m, t, v, 9) == 0);
    m.stat = HL_METRIC_MEAN;
    ENSURE_NEAR(hl_metric_compute(&m, t, v, 9), 16.0 / 9.0, 1e-15);
    m.stat = HL_METRIC_TIME_OF_MAX;
    ENSURE(hl_metric_compute(&m, t, v, 9) == 2);
    m.stat = HL_METRIC_TIME_OF_MIN;
    ENSURE(hl_metric_compute(&m, t, v, 9) == 0); /* the first of the two minima */
    /* Rising through 2.5: between t = 1 (2) and 1.5 (3), linearly at 1.25. */
    m.stat = HL_METRIC_TIME_TO;
    m.threshold = 2.5;
    ENSURE_NEAR(hl_metric_compute(&m, t, v, 9), 1.25, 1e-15);
    m.falling = 1; /* falling through 2.5: 8 - 2t = 2.5 at t = 2.75 */
    ENSURE_NEAR(hl_metric_compute(&m, t, v, 9), 2.75, 1e-15);
    m.falling = 0;
    m.threshold = 5; /* never reached */
    ENSURE(isnan(hl_metric_compute(&m, t, v, 9)));
    m.threshold = 0; /* starts at the threshold: no upward crossing from below */
    ENSURE(isnan(hl_metric_compute(&m, t, v, 9)));
    m.threshold = 4; /* reaching it exactly counts */
    ENSURE_NEAR(hl_metric_compute(&m, t, v, 9), 2.0, 1e-15);
    /* A non-finite sample is stepped over: with v(1.5) unknown, the crossing of 2.5 lies
     * between v(1) = 2 and v(2) = 4, at 1.25 again. No samples gives NaN. */
    v[3] = NAN;
    m.threshold = 2.5;
    ENSURE_NEAR(hl_metric_compute(&m, t, v, 9), 1.25, 1e-15);
    ENSURE(isnan(hl_metric_compute(&m, t, v, 0)));
    return 0;
}

static int test_keys(void)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    ENSURE_OK(parse("{\"model\": \"m.xml\", \"variants\": [{\"name\": \"a\", \"set\": {\"x\": 1}},"
                    " {\"name\": \"b\", \"set\": {\"x\": 2}}, {\"name\": \"c\", \"set\":"
                    " {\"x\": 1}}]}",
                    &p, d),
              d);
    const char *logs[] = {"v.P1.p"};
    uint64_t base = hl_batch_base_key(&p, "<model/>", 8, logs, 1, NULL, 0);
    uint64_t other_model = hl_batch_base_key(&p, "<model />", 9, logs, 1, NULL, 0);
    const char *plug[] = {"x.so"};
    uint64_t with_plugin = hl_batch_base_key(&p, "<model/>", 8, logs, 1, plug, 1);
    ENSURE(base != other_model && base != with_plugin);
    char ka[17], kb[17], kc[17], ka2[17];
    hl_batch_run_key(&p, 0, base, ka);
    hl_batch_run_key(&p, 1, base, kb);
    hl_batch_run_key(&p, 2, base, kc);
    hl_batch_run_key(&p, 0, other_model, ka2);
    ENSURE(strlen(ka) == 16);
    ENSURE(strcmp(ka, kb) != 0);  /* other overrides */
    ENSURE(strcmp(ka, kc) == 0);  /* the same overrides: the key does not depend on the name */
    ENSURE(strcmp(ka, ka2) != 0); /* another model */
    hl_plan_free(&p);
    hl_diag_destroy(d);
    return 0;
}


/* Ishigami's function (Ishigami and Homma 1990), a = 7, b = 0.1, on [-pi, pi]^3, and its
 * Sobol indices in closed form (Sobol' and Levitan 1999): V = a^2/8 + b pi^4/5 +
 * b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8/225. */
#define ISHI_A 7.0
#define ISHI_B 0.1

static double ishigami(double x1, double x2, double x3)
{
    return sin(x1) + ISHI_A * sin(x2) * sin(x2) + ISHI_B * pow(x3, 4) * sin(x1);
}

/* The plan's own runs (names, override values as written) evaluated, the indices of
 * hl_sens_sobol against the analytic ones. N = 2^15 base points (163840 runs): the
 * estimators' standard errors there are below 0.01 (Saltelli 2010, fig. 1). */
static int test_sobol_ishigami(void)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    hl_limits lim = hl_limits_default();
    const char *text =
        "{\"model\": \"m.xml\", \"sweeps\": [{\"name\": \"s\", \"sobol\": {"
        " \"x1\": {\"min\": -3.141592653589793, \"max\": 3.141592653589793},"
        " \"x2\": {\"min\": -3.141592653589793, \"max\": 3.141592653589793},"
        " \"x3\": {\"min\": -3.141592653589793, \"max\": 3.141592653589793}},"
        " \"samples\": 32768, \"seed\": 2024}]}";
    ENSURE_OK(hl_plan_parse_with_limits(text, strlen(text), "dir/plan.json", &lim, &p, d), d);
    const size_t n = 32768, k = 3;
    ENSURE(p.nruns == n * (k + 2) && p.nsens == 1);
    ENSURE(p.sens[0].method == HL_SENS_SOBOL && p.sens[0].first_run == 0 &&
           p.sens[0].samples == n && p.sens[0].nruns == p.nruns);
    ENSURE(strcmp(p.runs[0].name, "s-000001") == 0);
    double *y = malloc(p.nruns * sizeof *y);
    ENSURE(y);
    for (size_t j = 0; j < p.nruns; j++) {
        const hl_plan_run *r = &p.runs[j];
        y[j] = ishigami(strtod(value_of(r, "x1"), NULL), strtod(value_of(r, "x2"), NULL),
                        strtod(value_of(r, "x3"), NULL));
    }
    double s1[3], st[3];
    ENSURE(hl_sens_sobol(k, n, y, s1, st));
    const double pi4 = pow(M_PI, 4), pi8 = pow(M_PI, 8);
    const double v = ISHI_A * ISHI_A / 8 + ISHI_B * pi4 / 5 + ISHI_B * ISHI_B * pi8 / 18 + 0.5;
    const double v1 = 0.5 * pow(1 + ISHI_B * pi4 / 5, 2), v2 = ISHI_A * ISHI_A / 8;
    const double v13 = 8 * ISHI_B * ISHI_B * pi8 / 225;
    const double want_s1[3] = {v1 / v, v2 / v, 0.0};
    const double want_st[3] = {(v1 + v13) / v, v2 / v, v13 / v};
    for (size_t i = 0; i < k; i++) {
        fprintf(stderr, "  x%zu: S1 %.4f (analytic %.4f)  ST %.4f (analytic %.4f)\n", i + 1,
                s1[i], want_s1[i], st[i], want_st[i]);
        ENSURE_NEAR(s1[i], want_s1[i], 0.02);
        ENSURE_NEAR(st[i], want_st[i], 0.02);
    }
    free(y);
    hl_plan_free(&p);
    hl_diag_destroy(d);
    return 0;
}

/* Morris on y = x1 + x2^2 (x3 has no effect), in unit coordinates: every elementary effect
 * of x1 is 1, every one of x3 is 0. */
static int test_morris_no_effect(void)
{
    hl_diag *d = hl_diag_create();
    hl_plan p;
    ENSURE_OK(parse("{\"model\": \"m.xml\", \"sweeps\": [{\"name\": \"m\", \"morris\": {"
                    " \"x1\": {\"min\": 0, \"max\": 1}, \"x2\": {\"min\": 0, \"max\": 1},"
                    " \"x3\": {\"min\": 10, \"max\": 20}}, \"samples\": 20, \"seed\": 5,"
                    " \"levels\": 6}]}",
                    &p, d),
              d);
    const size_t r = 20, k = 3;
    ENSURE(p.nruns == r * (k + 1) && p.nsens == 1 && p.sens[0].levels == 6);
    double *y = malloc(p.nruns * sizeof *y);
    ENSURE(y);
    for (size_t j = 0; j < p.nruns; j++) {
        double x1 = strtod(value_of(&p.runs[j], "x1"), NULL);
        double x2 = strtod(value_of(&p.runs[j], "x2"), NULL);
        y[j] = x1 + x2 * x2;
    }
    double mu[3], mus[3], sg[3];
    ENSURE(hl_sens_morris(k, r, p.sens[0].u, y, mu, mus, sg));
    for (size_t i = 0; i < k; i++)
        fprintf(stderr, "  x%zu: mu %.6g  mu* %.6g  sigma %.6g\n", i + 1, mu[i], mus[i], sg[i]);
    ENSURE_NEAR(mu[0], 1.0, 1e-12);
    ENSURE_NEAR(mus[0], 1.0, 1e-12);
    ENSURE_NEAR(sg[0], 0.0, 1e-9);
    ENSURE(mus[1] > 0.1 && sg[1] > 0.0);
    ENSURE(mus[2] == 0.0 && mu[2] == 0.0);
    /* each trajectory moves each parameter once by D = p / (2 (p - 1)) = 0.6 */
    for (size_t t = 0; t < r; t++)
        for (size_t m = 0; m < k; m++) {
            const double *a = p.sens[0].u + (t * (k + 1) + m) * k, *b = a + k;
            int moved = 0;
            for (size_t i = 0; i < k; i++)
                if (a[i] != b[i]) {
                    moved++;
                    ENSURE_NEAR(fabs(b[i] - a[i]), 0.6, 1e-12);
                    ENSURE(b[i] >= 0.0 && b[i] <= 1.0);
                }
            ENSURE(moved == 1);
        }
    free(y);
    hl_plan_free(&p);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"grid_order_and_names", test_grid_order_and_names},
    {"lhs_strata", test_lhs_strata},
    {"sampling_deterministic", test_sampling_deterministic},
    {"bad_plans", test_bad_plans},
    {"metrics", test_metrics},
    {"keys", test_keys},
    {"sobol_ishigami", test_sobol_ishigami},
    {"morris_no_effect", test_morris_no_effect},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
