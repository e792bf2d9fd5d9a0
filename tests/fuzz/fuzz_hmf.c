/* Fuzz target: the Hopsan model importer (netlist/hmf.c, hl_hmf_read).
 *
 * The importer reads files, so the input is written to a scratch file first. Beyond "no
 * crash, no leak": status and outputs agree, a failure has a message, and an imported model
 * writes as a netlist (or is refused with a status) and is checked without crashing.
 */
#include <stdlib.h>

#include "fuzz_common.h"
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const hl_registry *reg = fz_registry();
    const char *path = fz_scratch_file(data, size, ".hmf");
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    hl_model *m = NULL;
    hl_hmf_info *info = NULL;
    hl_status s = hl_hmf_read(reg, path, d, &m, &info);
    if ((s == HL_OK) != (m != NULL) || (s != HL_OK && info != NULL))
        fz_fail("hl_hmf_read: status and outputs disagree", d);
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_hmf_read failed without a message", d);
    if (m) {
        for (size_t i = 0; i < hl_hmf_info_ndropped(info); i++)
            if (!hl_hmf_info_dropped(info, i))
                fz_fail("hl_hmf_info_dropped: NULL inside the range", d);
        char *text = NULL;
        (void)hl_netlist_write_memory(m, &text, NULL, d);
        free(text);
        (void)hl_model_check(m);
        hl_model_destroy(m);
    }
    hl_hmf_info_free(info);
    hl_diag_destroy(d);
    return 0;
}
