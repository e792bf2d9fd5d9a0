/* Fuzz target: the Hopsan validation configuration reader (.hvc) and its reference-data
 * reader (.hvd/.csv rows of numbers), both in tools/cmd_validate.c.
 *
 * Those readers are private to the command, so this file includes cmd_validate.c itself
 * (its hl_cmd_validate is never called). The input is written to a scratch file and read
 * as an .hvc, then the same bytes are read as reference data. Reference files that an .hvc
 * names are not opened: they would be files of this machine, not the input.
 */
#include "../../tools/cli/cmd_validate.c"

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_scratch_file(data, size, ".hvc");
    vctx c;
    memset(&c, 0, sizeof c);
    c.hvc = path;
    c.d = hl_diag_create();
    c.loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (c.d && c.loc) {
        hl_status s = read_hvc(&c);
        if (s != HL_OK && hl_diag_errors(c.d) == 0 && s != HL_ERR_NOMEM)
            fz_fail("read_hvc failed without a message", c.d);
        if (s == HL_OK && (c.nvars == 0 || !c.model))
            fz_fail("read_hvc succeeded with no variables or no model", c.d);
        for (size_t i = 0; i < c.nvars; i++)
            if (c.vars[i].ref < 0 || (size_t)c.vars[i].ref >= c.nrefs)
                fz_fail("read_hvc: a variable's reference index is out of range", c.d);
        ref_data r;
        memset(&r, 0, sizeof r);
        r.path = (char *)path;
        s = read_ref(&c, &r);
        if (s == HL_OK && (r.nrows == 0 || r.ncols == 0 || !r.v))
            fz_fail("read_ref succeeded with no data", c.d);
        free(r.v);
    }
    hl_diag_destroy(c.d);
    vctx_free(&c);
    return 0;
}
