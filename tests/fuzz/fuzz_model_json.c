/* Fuzz target: the model document reader (netlist/json.c, hl_model_from_json), what
 * `hoplite studio` builds every checked, run and saved model from (docs/studio.md).
 *
 * Properties beyond "no crash, no leak, no sanitizer report": status and model agree and a
 * failure has a message; a document that reads writes back (hl_model_to_json), and what was
 * written reads again as the same definition tree, field by field (tests/support/
 * def_compare.h), and writes as the same text; the model also writes as a netlist (or is
 * refused with a status, as for a subsystem file reference the document invents) and is
 * checked, which must return a status whatever the values.
 */
#include <stdlib.h>
#include <string.h>

#include "def_compare.h"
#include "fuzz_common.h"
#include <hoplite/netlist.h>
#include <hoplite/netlist_json.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const hl_registry *reg = fz_registry();
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    hl_model *m = NULL;
    hl_status s = hl_model_from_json(reg, (const char *)data, size, "fuzz.json", NULL, d, &m);
    if ((s == HL_OK) != (m != NULL))
        fz_fail("hl_model_from_json: status and model disagree", d);
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_model_from_json failed without a message", d);
    if (m) {
        hl_diag *d2 = hl_diag_create();
        if (!d2)
            fz_fail("out of memory", d);
        char *text = NULL, *text2 = NULL;
        size_t len = 0, len2 = 0;
        if (hl_model_to_json(m, &text, &len, d2) != HL_OK)
            fz_fail("a model document that reads does not write back", d2);
        hl_model *m2 = NULL;
        if (hl_model_from_json(reg, text, len, "rewritten.json", NULL, d2, &m2) != HL_OK)
            fz_fail("a model document written back does not read again", d2);
        if (dc_compare_models(m, m2) != 0)
            fz_fail("a model document written back reads as a different model", d2);
        if (hl_model_to_json(m2, &text2, &len2, d2) != HL_OK || len2 != len ||
            memcmp(text, text2, len) != 0)
            fz_fail("a model document written twice differs", d2);
        free(text);
        free(text2);
        hl_model_destroy(m2);
        char *xml = NULL;
        (void)hl_netlist_write_memory(m, &xml, NULL, d2);
        free(xml);
        hl_diag_destroy(d2);
        (void)hl_model_check(m);
        hl_model_destroy(m);
    }
    hl_diag_destroy(d);
    return 0;
}
