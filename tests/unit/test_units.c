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

static const tk_test tests[] = {
    {"units_known", test_units_known},
    {"units_lazy", test_units_lazy},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
