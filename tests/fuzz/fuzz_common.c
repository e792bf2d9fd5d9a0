/* hoplite fuzz targets — shared helpers (fuzz_common.h). */
#include "fuzz_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/library.h>

/* Process-wide harness state: made on first use, read-only afterwards. A fuzz harness is
 * a process of its own; the library itself keeps no such state. */
static hl_registry *fz_reg;
static hl_diag *fz_reg_diag;
static char fz_dir[512];
static char fz_path[600];

static void fz_cleanup(void)
{
    if (fz_path[0])
        unlink(fz_path);
    if (fz_dir[0])
        rmdir(fz_dir);
    hl_registry_destroy(fz_reg);
    hl_diag_destroy(fz_reg_diag);
}

const hl_registry *fz_registry(void)
{
    if (fz_reg)
        return fz_reg;
    fz_reg_diag = hl_diag_create();
    fz_reg = fz_reg_diag ? hl_registry_create(fz_reg_diag) : NULL;
    if (!fz_reg || hl_library_register(fz_reg, fz_reg_diag) != HL_OK)
        fz_fail("cannot make the component registry", fz_reg_diag);
    atexit(fz_cleanup);
    return fz_reg;
}

const char *fz_scratch_file(const uint8_t *data, size_t size, const char *suffix)
{
    if (!fz_dir[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(fz_dir, sizeof fz_dir, "%s/hoplite-fuzz.XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (!mkdtemp(fz_dir)) {
            fz_dir[0] = '\0';
            fz_fail("cannot make the scratch folder", NULL);
        }
        (void)fz_registry(); /* registers the cleanup */
    }
    if (fz_path[0])
        unlink(fz_path);
    snprintf(fz_path, sizeof fz_path, "%s/input%s", fz_dir, suffix);
    FILE *f = fopen(fz_path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0)
        fz_fail("cannot write the scratch file", NULL);
    return fz_path;
}

char *fz_cstring(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (!s)
        fz_fail("out of memory copying the input", NULL);
    if (size)
        memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

void fz_fail(const char *what, const hl_diag *d)
{
    fprintf(stderr, "fuzz invariant broken: %s\n", what);
    for (size_t i = 0; d && i < hl_diag_count(d); i++) {
        char buf[1024];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        fprintf(stderr, "  %s\n", buf);
    }
    abort();
}
