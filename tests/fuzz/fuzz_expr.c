/* Fuzz target: the quantity, unit and parameter-expression parsers (core/src/units.c,
 * core/src/expr.c), through their public entries.
 *
 * The first byte chooses the SI unit the text must convert to; the rest (up to the first
 * NUL) is the text. It is parsed twice: as a quantity (hl_registry_quantity, "210 bar"),
 * and as a system parameter's expression that a component parameter of that unit uses
 * (hl_model_check evaluates it with units: "pi*d^2/4", "p_sys + 2 bar", "sqrt(A) mm").
 * Properties: a successful parse gives a finite number or a clear status; a failure has a
 * message.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

/* Units of real parameters (SI as the type tables write them). */
static const char *const si_units[] = {"",      "Pa",    "m^3/s", "m",  "m^2",
                                       "kg",    "N",     "s",     "1/s", "m^3",
                                       "Pa*s",  "rad/s", "kg/m^3", "N/m", "m^3/rad",
                                       "N*m*s/rad"};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const hl_registry *reg = fz_registry();
    const char *unit = si_units[data[0] % (sizeof si_units / sizeof si_units[0])];
    char *text = fz_cstring(data + 1, size - 1);
    hl_diag *d = hl_diag_create();
    if (!d) {
        free(text);
        return 0;
    }
    double v = NAN;
    hl_status s = hl_registry_quantity(reg, text, unit, &v, d, hl_where_file("fuzz", 1));
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_registry_quantity failed without a message", d);
    if (s == HL_OK && !isfinite(v))
        fz_fail("hl_registry_quantity gave a non-finite value", d);

    /* The same text as an expression: the value of root parameter "k" (next to "a", which
     * the text may name), used by a constant's y, and directly as a gain's k. */
    hl_diag_clear(d);
    hl_model *m = hl_model_create(reg, "fuzz", d);
    if (m) {
        hl_where w = hl_where_file("fuzz", 1);
        hl_def_comp *g = NULL, *k = NULL;
        s = hl_def_add_param(m, hl_model_root(m), "a", "2 mm", w);
        if (s == HL_OK)
            s = hl_def_add_param(m, hl_model_root(m), "k", text, w);
        if (s == HL_OK)
            s = hl_def_add_component(m, hl_model_root(m), "signal.constant", "c", w, &k);
        if (s == HL_OK)
            s = hl_def_set_param(m, k, "y", "k", w);
        if (s == HL_OK)
            s = hl_def_add_component(m, hl_model_root(m), "signal.gain", "g", w, &g);
        if (s == HL_OK)
            s = hl_def_set_param(m, g, "k", text, w);
        if (s == HL_OK)
            s = hl_def_add_connect(m, hl_model_root(m), "c.out", "g.in", w);
        if (s == HL_OK) {
            s = hl_model_check(m);
            if (s != HL_OK && hl_diag_errors(d) == 0)
                fz_fail("hl_model_check failed without a message", d);
        }
        hl_model_destroy(m);
    }
    hl_diag_destroy(d);
    free(text);
    return 0;
}
