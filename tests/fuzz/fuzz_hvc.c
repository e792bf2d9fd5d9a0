/* Fuzz target: the Hopsan validation configuration reader (.hvc) and its reference-data
 * reader (.hvd/.csv rows of numbers), netlist/hvc.c (hoplite/hvc.h).
 *
 * The input is written to a scratch file and read as an .hvc, then the same bytes are read
 * as reference data. Reference files that an .hvc names are not opened: they would be
 * files of this machine, not the input.
 */
#include <stdlib.h>
#include <string.h>

#include <hoplite/hvc.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_scratch_file(data, size, ".hvc");
    hl_diag *d = hl_diag_create();
    if (d) {
        hl_hvc c;
        hl_status s = hl_hvc_read(path, NULL, &c, d);
        if (s != HL_OK && hl_diag_errors(d) == 0 && s != HL_ERR_NOMEM)
            fz_fail("hl_hvc_read failed without a message", d);
        if (s == HL_OK && (c.nvars == 0 || !c.model))
            fz_fail("hl_hvc_read succeeded with no variables or no model", d);
        for (size_t i = 0; i < c.nvars; i++)
            if (c.vars[i].ref >= c.nrefs)
                fz_fail("hl_hvc_read: a variable's reference index is out of range", d);
        hl_hvc_free(&c);
        hl_hvc_ref r;
        memset(&r, 0, sizeof r);
        r.path = (char *)path;
        s = hl_hvc_read_ref(&r, 0, d);
        if (s == HL_OK && (r.nrows == 0 || r.ncols == 0 || !r.v))
            fz_fail("hl_hvc_read_ref succeeded with no data", d);
        free(r.v);
    }
    hl_diag_destroy(d);
    return 0;
}
