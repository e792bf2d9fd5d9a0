/* tests/diagnose — the measured-data reader (hl_measured_parse, map, bind) and the
 * effects catalogue. */
#include <stdlib.h>
#include <string.h>

#include <hoplite/job.h>
#include <hoplite/effects.h>
#include <hoplite/diagnose.h>
#include <hoplite/measured.h>
#include "testkit.h"

#ifndef DIAG_MODELS
#define DIAG_MODELS "."
#endif
#ifndef DIAG_DOCS
#define DIAG_DOCS "."
#endif

static hl_status parse(const char *text, hl_diag *d, hl_measured **m)
{
    return hl_measured_parse(text, strlen(text), "data.csv", d, m);
}

/* the first message contains `what` */
static int says(const hl_diag *d, const char *what)
{
    for (size_t i = 0; i < hl_diag_count(d); i++)
        if (strstr(hl_diag_get(d, i)->text, what))
            return 1;
    fprintf(stderr, "no message containing '%s'; messages:\n", what);
    tk_print_diag(d);
    return 0;
}

static int test_parse_rates_gaps_units(void)
{
    /* two channels at different rates, a units row, quoted header, CRLF */
    const char *text = "time,\"pA.out\",pos.out\r\n"
                       "ms,bar,mm\r\n"
                       "0,1,0\r\n"
                       "10,,1\r\n"
                       "20,3,2\r\n"
                       "30,,3\r\n";
    hl_diag *d = hl_diag_create();
    hl_measured *m = NULL;
    ENSURE(parse(text, d, &m) == HL_OK);
    ENSURE(m->nch == 2 && m->nrows == 4);
    ENSURE(strcmp(m->time_unit, "ms") == 0);
    ENSURE(strcmp(m->ch[0].var, "pA.out") == 0 && strcmp(m->ch[0].unit, "bar") == 0);
    ENSURE(m->ch[0].n == 2 && m->ch[1].n == 4);
    ENSURE_NEAR(m->ch[0].t[1], 20, 0);
    ENSURE_NEAR(m->ch[0].v[1], 3, 0);
    hl_measured_free(m);
    hl_diag_destroy(d);
    return 0;
}

static int test_bad_rows(void)
{
    static const struct {
        const char *text, *what;
        hl_status s;
    } cases[] = {
        {"time,a\n0,1\n0,2\n", "not after the previous row", HL_ERR_RANGE},
        {"time,a\n0,1\n1,2\n0.5,3\n", "time must increase strictly", HL_ERR_RANGE},
        {"time,a\n0,x\n", "is not a number", HL_ERR_PARSE},
        {"time,a\n0,1,2\n", "3 fields, the header has 2", HL_ERR_PARSE},
        {"time,\"a\n0,1\n", "unterminated quoted field", HL_ERR_PARSE},
        {"", "empty file", HL_ERR_PARSE},
        {"time\n0\n", "names no channel", HL_ERR_PARSE},
        {"time,a,a\n0,1,2\n", "appears twice", HL_ERR_DUPLICATE},
        {"time,a\n", "no data rows", HL_ERR_RANGE},
        {"time,a\n0,nan\n", "is not a number", HL_ERR_PARSE},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hl_diag *d = hl_diag_create();
        hl_measured *m = NULL;
        hl_status s = parse(cases[i].text, d, &m);
        if (s != cases[i].s)
            fprintf(stderr, "case %zu: status %s\n", i, hl_status_name(s));
        ENSURE(s == cases[i].s);
        ENSURE(m == NULL);
        ENSURE(says(d, cases[i].what));
        ENSURE(strstr(hl_diag_get(d, 0)->file, "data.csv") != NULL);
        hl_diag_destroy(d);
    }
    return 0;
}

static int test_map(void)
{
    const char *text = "t,P_cyl,x\n0,1,0\n1,2,1\n";
    hl_diag *d = hl_diag_create();
    hl_measured *m = NULL;
    ENSURE(parse(text, d, &m) == HL_OK);
    const char *map = "# column,variable,unit\nP_cyl,pA.out,bar\nx,pos.out\n";
    ENSURE(hl_measured_apply_map(m, map, strlen(map), "map.csv", d) == HL_OK);
    ENSURE(strcmp(m->ch[0].var, "pA.out") == 0 && strcmp(m->ch[0].unit, "bar") == 0);
    ENSURE(strcmp(m->ch[1].var, "pos.out") == 0 && m->ch[1].unit[0] == '\0');
    const char *bad = "nosuch,pA.out\n";
    ENSURE(hl_measured_apply_map(m, bad, strlen(bad), "map.csv", d) == HL_ERR_UNKNOWN_NAME);
    ENSURE(says(d, "'nosuch'"));
    hl_measured_free(m);
    hl_diag_destroy(d);
    return 0;
}

/* data of n rows for the vcm model, with a given header and units row */
static char *rows(const char *header, const char *units, int n)
{
    size_t cap = 64 + strlen(header) + strlen(units) + (size_t)n * 64;
    char *b = malloc(cap);
    size_t len = (size_t)snprintf(b, cap, "%s\n%s\n", header, units);
    for (int i = 0; i < n; i++)
        len += (size_t)snprintf(b + len, cap - len, "%g,%g,%g\n", i * 0.01, 1.0 + i, 0.001 * i);
    return b;
}

static hl_status bind_text(const char *text, hl_diag *d)
{
    hl_job_opts jo = hl_job_opts_default();
    jo.model = DIAG_MODELS "/vcm.xml";
    hl_dx_opts o = hl_dx_opts_default();
    hl_status s = hl_job_create(&jo, d, &o.job);
    hl_measured *m = NULL;
    if (s == HL_OK)
        s = parse(text, d, &m);
    if (s == HL_OK)
        s = hl_dx_bind(m, &o, d);
    if (s == HL_OK) {
        /* converted to SI: bar -> Pa, mm -> m */
        if (!(fabs(m->ch[0].v[1] - 2e5) < 1e-6 && fabs(m->ch[1].v[1] - 1e-6) < 1e-15))
            s = HL_ERR_INTERNAL;
    }
    hl_measured_free(m);
    hl_job_destroy(o.job);
    return s;
}

static int test_bind(void)
{
    hl_diag *d = hl_diag_create();
    char *ok = rows("time,pA.out,pos.out", "s,bar,mm", 50);
    ENSURE_OK(bind_text(ok, d), d);
    free(ok);
    static const struct {
        const char *header, *units;
        int n;
        hl_status s;
        const char *what;
    } bad[] = {
        /* a column naming no model variable */
        {"time,pA.outt,pos.out", "s,bar,mm", 50, HL_ERR_UNKNOWN_NAME,
         "names no variable of the model ('pA.outt')"},
        /* a unit of the wrong dimension */
        {"time,pA.out,pos.out", "s,mm,mm", 50, HL_ERR_UNIT, "another dimension"},
        /* a time unit that is no time */
        {"time,pA.out,pos.out", "bar,bar,mm", 50, HL_ERR_UNIT, "is not a time"},
        /* too few samples */
        {"time,pA.out,pos.out", "s,bar,mm", 5, HL_ERR_RANGE, "at least 20 are needed"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hl_diag_clear(d);
        char *text = rows(bad[i].header, bad[i].units, bad[i].n);
        hl_status s = bind_text(text, d);
        free(text);
        ENSURE(s == bad[i].s);
        ENSURE(says(d, bad[i].what));
    }
    hl_diag_destroy(d);
    return 0;
}

static int test_channel_at_gap(void)
{
    /* a gap: samples every 0.01 s with 0.5 s missing */
    char text[8192];
    size_t len = (size_t)snprintf(text, sizeof text, "time,a\n");
    for (int i = 0; i <= 100; i++) {
        if (i > 40 && i < 90)
            continue;
        len += (size_t)snprintf(text + len, sizeof text - len, "%g,%d\n", i * 0.01, i);
    }
    hl_diag *d = hl_diag_create();
    hl_measured *m = NULL;
    ENSURE(parse(text, d, &m) == HL_OK);
    m->ch[0].gap = 0.05; /* bind would set 5 x the median spacing */
    double v = 0;
    ENSURE(hl_channel_at(&m->ch[0], 0.105, &v) == 1);
    ENSURE_NEAR(v, 10.5, 1e-9);
    ENSURE(hl_channel_at(&m->ch[0], 0.6, &v) == 0);  /* inside the gap */
    ENSURE(hl_channel_at(&m->ch[0], 1.5, &v) == 0);  /* after the end */
    hl_measured_free(m);
    hl_diag_destroy(d);
    return 0;
}

/* Every catalogue entry: valid ranges, applies to real types with the parameters it sets,
 * and applying it to a model that has such a component gives a model that checks. */
static int test_catalogue(void)
{
    hl_diag *d = hl_diag_create();
    hl_job_opts jo = hl_job_opts_default();
    jo.model = DIAG_MODELS "/vcm.xml";
    hl_job *job = NULL;
    ENSURE_OK(hl_job_create(&jo, d, &job), d);
    const hl_registry *reg = hl_job_registry(job);
    ENSURE(hl_effects_count() >= 12);
    static const char *const required[] = {
        "valve_leakage", "valve_overlap", "cylinder_leakage", "external_leakage_1",
        "viscous_friction",
        "coulomb_friction", "position_friction", "cbv_flow_force", "spool_rate_limit",
        "accumulator_kappa", "accumulator_precharge", "pump_efficiency", "bulk_modulus"};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        ENSURE(hl_effect_find(required[i]) != NULL);
    for (size_t i = 0; i < hl_effects_count(); i++) {
        const hl_effect *e = hl_effect_at(i);
        ENSURE(e->npar >= 1 && e->npar <= HL_EFFECT_MAXPAR);
        int napplies = 0;
        for (int k = 0; e->types[k]; k++) {
            const hl_type *t = hl_registry_find(reg, e->types[k]);
            ENSURE(t != NULL);
            napplies += hl_effect_applies(e, t);
        }
        ENSURE(napplies >= 1);
        for (int j = 0; j < e->npar; j++) {
            const hl_effect_param *p = &e->par[j];
            ENSURE(p->lo < p->hi && p->synth_lo >= p->lo && p->synth_hi <= p->hi);
            ENSURE(!p->log || p->lo * p->hi > 0); /* a log range keeps one sign */
            /* u <-> theta round trip */
            double th = hl_effect_theta(e, j, 0.3, 2.0);
            ENSURE_NEAR(hl_effect_u(e, j, th, 2.0), 0.3, 1e-9);
        }
    }
    /* apply each effect of the vcm model and check the result */
    static const char *const vcm[][2] = {
        {"valve_leakage", "valve"},     {"valve_overlap", "valve"},
        {"cylinder_leakage", "cyl"},
        {"external_leakage_1", "cyl"},  {"external_leakage_2", "cyl"},
        {"viscous_friction", "mass"},   {"coulomb_friction", "mass"},
        {"position_friction", "mass"},  {"spool_rate_limit", "valve"},
        {"bulk_modulus", "cyl"}};
    for (size_t i = 0; i < sizeof vcm / sizeof vcm[0]; i++) {
        hl_dx_edit ed;
        memset(&ed, 0, sizeof ed);
        ed.e = hl_effect_find(vcm[i][0]);
        snprintf(ed.comp, sizeof ed.comp, "%s", vcm[i][1]);
        for (int j = 0; j < ed.e->npar; j++)
            ed.theta[j] = hl_effect_theta(ed.e, j, 0.5, 1.0);
        hl_model *m = NULL;
        ENSURE_OK(hl_dx_load(job, NULL, 0, &ed, 1, d, &m), d);
        ENSURE_OK(hl_model_check(m), d);
        hl_model_destroy(m);
    }
    /* A change relative to the model's value: vcm's valve has 0.01 mm on every edge, so
     * valve_overlap's dx = -0.04 mm leaves -0.03 mm on all four, and valve_leakage only on
     * P-A and P-B; its range reaches past the model's overlap (extend). */
    {
        const hl_effect *e = hl_effect_find("valve_overlap");
        double lo, hi, slo, shi;
        hl_effect_range(e, 0, 1e-4, &lo, &hi);
        ENSURE_NEAR(lo, -0.2e-3, 1e-15);
        ENSURE_NEAR(hi, -0.1001e-3, 1e-15);
        /* log of the overlap left: u = 1/3 leaves -0.1 mm * 1e-3^(1/3) = -0.01 mm */
        ENSURE_NEAR(hl_effect_theta(e, 0, 1.0 / 3.0, 1e-4), -0.11e-3, 1e-15);
        ENSURE_NEAR(hl_effect_u(e, 0, -0.11e-3, 1e-4), 1.0 / 3.0, 1e-12);
        hl_effect_synth_range(e, 0, 1e-4, &slo, &shi);
        ENSURE_NEAR(slo, -0.16e-3, 1e-15);
        ENSURE_NEAR(shi, -0.12e-3, 1e-15);
        static const char *const ids[] = {"valve_overlap", "valve_leakage"};
        for (int k = 0; k < 2; k++) {
            hl_dx_edit ed;
            memset(&ed, 0, sizeof ed);
            ed.e = hl_effect_find(ids[k]);
            snprintf(ed.comp, sizeof ed.comp, "valve");
            ed.theta[0] = -4e-5;
            hl_model *m = NULL;
            ENSURE_OK(hl_dx_load(job, NULL, 0, &ed, 1, d, &m), d);
            hl_def_comp *c = hl_def_find_full(m, "valve", NULL);
            ENSURE(c != NULL);
            static const char *const edges[] = {"x_pa", "x_pb", "x_at", "x_bt"};
            for (int q = 0; q < 4; q++)
                for (size_t i = 0; i < c->nparams; i++)
                    if (strcmp(c->params[i].name, edges[q]) == 0) {
                        double want = (k == 0 || q < 2) ? 1e-5 - 4e-5 : 1e-5;
                        double got = q < 2 || k == 0 ? strtod(c->params[i].value, NULL)
                                                     : 1e-5; /* "0.01 mm", untouched */
                        ENSURE_NEAR(got, want, 1e-18);
                        if (k == 1 && q >= 2)
                            ENSURE(strcmp(c->params[i].value, "0.01 mm") == 0);
                    }
            /* an expression over the model's parameters is kept, the change added */
            hl_where here = {"test", 0, NULL, NULL, NAN};
            ENSURE_OK(hl_def_add_param(m, hl_model_root(m), "ov", "0.02 mm", here), d);
            ENSURE_OK(hl_def_set_param(m, c, "x_pa", "ov/2", here), d);
            ENSURE_OK(hl_effect_apply(m, ed.e, "valve", ed.theta, d), d);
            for (size_t i = 0; i < c->nparams; i++)
                if (strcmp(c->params[i].name, "x_pa") == 0)
                    ENSURE(strcmp(c->params[i].value, "(ov/2) + (-4.0000000000000003e-05)") == 0);
            ENSURE_OK(hl_model_check(m), d);
            hl_model_destroy(m);
        }
    }
    /* docs/effects.md names every entry, with its parameters */
    FILE *f = fopen(DIAG_DOCS "/effects.md", "rb");
    ENSURE(f != NULL);
    char *doc = calloc(1, 65536);
    ENSURE(doc != NULL);
    size_t n = fread(doc, 1, 65535, f);
    fclose(f);
    doc[n] = '\0';
    for (size_t i = 0; i < hl_effects_count(); i++) {
        const hl_effect *e = hl_effect_at(i);
        char want[160];
        snprintf(want, sizeof want, "| `%s` |", e->id);
        if (!strstr(doc, want))
            fprintf(stderr, "docs/effects.md has no row for %s\n", e->id);
        ENSURE(strstr(doc, want) != NULL);
        for (int j = 0; j < e->npar; j++) {
            snprintf(want, sizeof want, "`%s`", e->par[j].name);
            ENSURE(strstr(doc, want) != NULL);
        }
    }
    free(doc);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"parse_rates_gaps_units", test_parse_rates_gaps_units},
    {"bad_rows", test_bad_rows},
    {"map", test_map},
    {"bind", test_bind},
    {"channel_at_gap", test_channel_at_gap},
    {"catalogue", test_catalogue},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
