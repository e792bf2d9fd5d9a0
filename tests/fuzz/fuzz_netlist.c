/* Fuzz target: the XML netlist reader (netlist/reader.c) from a memory buffer.
 *
 * Property checked beyond "no crash, no leak, no sanitizer report": a netlist that reads
 * writes back (hl_netlist_write_memory: whatever the reader accepts, the writer can carry),
 * and what was written reads again as the same definition tree, field by field
 * (tests/support/def_compare.h; docs/netlist.md, "Writing": the writer keeps the
 * definition). A model that reads is then checked (hl_model_check: parameters, units,
 * expressions, nodes, component init), which must return a status, whatever the values.
 */
#include <stdlib.h>
#include <string.h>

#include "def_compare.h"
#include "fuzz_common.h"
#include <hoplite/netlist.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const hl_registry *reg = fz_registry();
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    hl_model *m = NULL;
    hl_status s = hl_netlist_read_memory(reg, (const char *)data, size, "fuzz.xml", NULL, d, &m);
    if ((s == HL_OK) != (m != NULL))
        fz_fail("hl_netlist_read_memory: status and model disagree", d);
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_netlist_read_memory failed without a message", d);
    if (m) {
        char *text = NULL;
        size_t len = 0;
        hl_diag *d2 = hl_diag_create();
        if (!d2)
            fz_fail("out of memory", d);
        if (hl_netlist_write_memory(m, &text, &len, d2) != HL_OK)
            fz_fail("a netlist that reads does not write back", d2);
        hl_model *m2 = NULL;
        /* Subsystem files are written as references relative to the current folder, the
         * way they were resolved, so the text reads back from here too. */
        hl_status s2 = hl_netlist_read_memory(reg, text, len, "rewritten.xml", NULL, d2, &m2);
        if (s2 != HL_OK)
            fz_fail("a netlist written back does not read again", d2);
        if (dc_compare_models(m, m2) != 0)
            fz_fail("a netlist written back reads as a different model", d2);
        hl_model_destroy(m2);
        free(text);
        hl_diag_destroy(d2);
        (void)hl_model_check(m);
        hl_model_destroy(m);
    }
    hl_diag_destroy(d);
    return 0;
}
