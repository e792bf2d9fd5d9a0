/* hoplite tests — the unit system's lazy database and its list of known unit strings
 * (core/src/units.c, core/src/units_known.c). */
#include <stdlib.h>
#include <string.h>

#include <hoplite/hmf.h>
#include <hoplite/library.h>

#include "testkit.h"

/* kernel-internal (core/src/units.h, registry.h) */
typedef struct hl_units hl_units;
const hl_units *hl_registry_units(const hl_registry *r);
int hl_units_loaded(const hl_units *u);
int hl_units_valid(const hl_units *u, const char *unit);
int hl_units_known(const char *unit);
typedef struct hl_dim hl_dim;
hl_status hl_units_parse(const hl_units *u, const char *unit, hl_dim **dim);
void hl_dim_free(hl_dim *d);
const char *const *hl_units_known_list(size_t *n);
hl_status hl_units_from_si(const hl_units *u, const hl_dim *dim, double si,
                           const char *declared, double *out);
void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n);

static int sorted(const char *const *list, size_t n)
{
    for (size_t i = 1; i < n; i++)
        if (strcmp(list[i - 1], list[i]) >= 0)
            return 0;
    return 1;
}

/* Every known string is a unit UDUNITS-2 parses (with hoplite's additions), the list is
 * sorted (it is searched by bisection), and every unit string of the built-in library is
 * in it: registering the library then never reads the database. */
static int test_units_known(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r != NULL);
    size_t n = 0;
    const char *const *list = hl_units_known_list(&n);
    ENSURE(n > 10 && sorted(list, n));
    ENSURE(!hl_units_known("bar") && !hl_units_known("blorgs") && hl_units_known("Pa"));
    /* a fresh registry: the database is not read yet */
    ENSURE(!hl_units_loaded(hl_registry_units(r)));
    ENSURE_OK(hl_library_register(r, d), d);
    ENSURE(!hl_units_loaded(hl_registry_units(r)));
    for (size_t i = 0; i < hl_registry_count(r); i++) {
        const hl_type *t = hl_registry_at(r, i);
        for (int k = 0; k < t->nparams; k++) {
            const char *u = t->params[k].unit;
            if ((t->params[k].flags & HL_PAR_TEXT) || !u || strcmp(u, HL_UNIT_ANY) == 0)
                continue;
            if (!hl_units_known(u)) {
                fprintf(stderr, "%s.%s: unit '%s' is not in units_known.c\n", t->name,
                        t->params[k].name, u);
                return 1;
            }
        }
        for (int k = 0; k < t->nports; k++)
            if (t->ports[k].domain == HL_DOMAIN_SIGNAL && t->ports[k].unit &&
                strcmp(t->ports[k].unit, HL_UNIT_ANY) != 0 &&
                !hl_units_known(t->ports[k].unit)) {
                fprintf(stderr, "%s.%s: unit '%s' is not in units_known.c\n", t->name,
                        t->ports[k].name, t->ports[k].unit);
                return 1;
            }
    }
    /* each known string parses: ask UDUNITS-2 itself through a unit it does not know */
    ENSURE(!hl_units_valid(hl_registry_units(r), "blorgs"));
    ENSURE(hl_units_loaded(hl_registry_units(r)));
    for (size_t i = 0; i < n; i++) {
        hl_dim *dim = NULL;
        if (hl_units_parse(hl_registry_units(r), list[i], &dim) != HL_OK) {
            fprintf(stderr, "known unit '%s' does not parse with UDUNITS-2\n", list[i]);
            return 1;
        }
        hl_dim_free(dim);
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

/* A Hopsan model (bare SI values) is imported, initialised and run without reading the
 * database; a value with a unit reads it. */
static int test_units_lazy(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r != NULL);
    ENSURE_OK(hl_library_register(r, d), d);
    hl_model *m = NULL;
    ENSURE_OK(hl_hmf_read(r, IMPORT_DIR "/tank_fill.hmf", d, &m, NULL), d);
    ENSURE_OK(hl_model_init(m, NULL), d);
    ENSURE_OK(hl_model_run(m), d);
    ENSURE(!hl_units_loaded(hl_registry_units(r)));
    hl_model_destroy(m);
    double v = 0;
    ENSURE_OK(hl_registry_quantity(r, "2 bar", "Pa", &v, d, hl_where_none()), d);
    ENSURE(v == 2e5 && hl_units_loaded(hl_registry_units(r)));
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

/* hoplite's unit spelling (docs/netlist.md, "Units"), checked here on its own terms, not
 * with the formatter's code: symbols (letters), a product with '*', a power with '^' and a
 * whole number from 2 (never ^1, ^-1 or ^0), at most one '/', after which one factor or a
 * parenthesised product of two or more; "1/s" for a bare denominator. No '.', no spaces. */
static const char *term(const char *p)
{
    const char *q = p;
    while ((*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z'))
        q++;
    if (q == p)
        return NULL;
    if (*q == '^') {
        q++;
        if (*q < '2' && !(*q == '1' && q[1] >= '0' && q[1] <= '9'))
            return NULL;
        if (*q < '1' || *q > '9')
            return NULL;
        while (*q >= '0' && *q <= '9')
            q++;
    }
    return q;
}

/* A product of terms from p; *nterms of them; NULL when not one. */
static const char *product(const char *p, int *nterms)
{
    *nterms = 0;
    for (;;) {
        if (!(p = term(p)))
            return NULL;
        ++*nterms;
        if (*p != '*')
            return p;
        p++;
    }
}

static int styled(const char *u)
{
    if (!*u)
        return 1; /* dimensionless, in a table */
    int n = 0;
    const char *p = u;
    if (u[0] == '1' && u[1] == '/')
        p = u + 1;
    else if (!(p = product(u, &n)))
        return 0;
    if (!*p)
        return 1;
    if (*p++ != '/')
        return 0;
    if (*p == '(') {
        const char *q = product(p + 1, &n);
        return q && n >= 2 && q[0] == ')' && q[1] == '\0';
    }
    const char *q = term(p);
    return q && !*q;
}

/* Issue 24: one unit spelling in everything hoplite prints. Every unit of every built-in
 * type (parameters, signal ports, the domains' node variables) follows it and parses with
 * UDUNITS-2; the dimensions the kernel prints itself (model parameters in the results,
 * messages) are spelled so too, and read back as the same dimension. */
static int test_units_style(void)
{
    static const char *const bad[] = {"m3.s-1", "m^3.s^-1", "m^3/s/Pa", "m^3/s*Pa", "m^1",
                                      "m ^3", "kg m", "m^-1", "(m*s)", "1", "m/(s)", "m^0"};
    static const char *const good[] = {"", "Pa", "m^3/(s*Pa)", "N*s/m", "1/s", "kg*m^2",
                                       "Pa*s^2/m^3", "m^12"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        if (styled(bad[i])) {
            fprintf(stderr, "the style check takes '%s'\n", bad[i]);
            return 1;
        }
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
        ENSURE(styled(good[i]));
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r != NULL);
    ENSURE_OK(hl_library_register(r, d), d);
    const hl_units *u = hl_registry_units(r);
    size_t checked = 0;
    for (size_t i = 0; i < hl_registry_count(r); i++) {
        const hl_type *t = hl_registry_at(r, i);
        for (int k = 0; k < t->nparams + t->nports; k++) {
            int is_par = k < t->nparams;
            const char *what = is_par ? t->params[k].name : t->ports[k - t->nparams].name;
            const char *un = is_par ? t->params[k].unit : t->ports[k - t->nparams].unit;
            if (!un || strcmp(un, HL_UNIT_ANY) == 0 ||
                (is_par && (t->params[k].flags & HL_PAR_TEXT)))
                continue;
            hl_dim *dim = NULL;
            if (!styled(un) || hl_units_parse(u, un, &dim) != HL_OK) {
                fprintf(stderr, "%s.%s: unit '%s' %s\n", t->name, what, un,
                        styled(un) ? "does not parse with UDUNITS-2"
                                   : "is not in hoplite's spelling (docs/netlist.md, Units)");
                return 1;
            }
            hl_dim_free(dim);
            checked++;
        }
    }
    for (int dm = 0; dm < HL_DOMAIN_COUNT; dm++) {
        const hl_domain_info *di = hl_domain_get((hl_domain)dm);
        for (int v = 0; v < di->nvars; v++) {
            hl_dim *dim = NULL;
            if (!styled(di->vars[v].unit) ||
                hl_units_parse(u, di->vars[v].unit, &dim) != HL_OK) {
                fprintf(stderr, "domain %d, variable %s: unit '%s'\n", dm, di->vars[v].name,
                        di->vars[v].unit);
                return 1;
            }
            hl_dim_free(dim);
            checked++;
        }
    }
    ENSURE(checked > 300);
    /* what the kernel prints for a dimension: as the tables spell it, else SI base units */
    static const char *const in[][2] = {
        {"bar", "Pa"},           {"L/min", "m^3/s"},       {"m^3/(s*bar)", "m^3/(s*Pa)"},
        {"kN", "N"},             {"kg/(m*s)", "Pa*s"},     {"mm^4", "m^4"},
        {"m^2/s", "m^2/s"},      {"kg/(m^3*s)", "kg/(m^3*s)"}, {"1/min", "1/s"},
        {"s^-2*m^-1", "1/(m*s^2)"}, {"A", "A"},            {"%", "1"},
    };
    for (size_t i = 0; i < sizeof in / sizeof in[0]; i++) {
        hl_dim *dim = NULL;
        char buf[128];
        double x = 0;
        ENSURE_OK(hl_units_parse(u, in[i][0], &dim), d);
        hl_dim_format(u, dim, buf, sizeof buf);
        int back = strcmp(buf, "1") == 0 ||
                   (styled(buf) && hl_units_from_si(u, dim, 1.0, buf, &x) == HL_OK && x == 1.0);
        hl_dim_free(dim);
        if (strcmp(buf, in[i][1]) != 0 || !back) {
            fprintf(stderr, "'%s' is printed as '%s', expected '%s'\n", in[i][0], buf,
                    in[i][1]);
            return 1;
        }
    }
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"units_known", test_units_known},
    {"units_lazy", test_units_lazy},
    {"units_style", test_units_style},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
