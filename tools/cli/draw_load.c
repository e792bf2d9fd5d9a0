/* hoplite CLI — the drawing library, loaded only by the commands that draw (cli.h,
 * hl_cli_draw; hoplite/draw_api.h). */
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/draw_api.h>

#include "cli.h"

const hl_draw_api *hl_cli_draw(const hl_cli *cli, hl_diag *d)
{
    (void)cli;
    /* HOPLITE_DRAW_LIBRARY names another file (tests, an unusual install); otherwise the
     * library is found by its SONAME through the program's run path: next to the program
     * in the build tree, in ../<libdir> when installed, then the system's paths. */
    const char *lib = getenv("HOPLITE_DRAW_LIBRARY");
    if (!lib || !*lib)
        lib = HL_DRAW_LIBRARY;
    /* Never closed: a library that links LLVM does not like to be unloaded, and the
     * process ends soon after drawing anyway. */
    void *h = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "cannot load the drawing library %s, which this command needs: %s "
                      "(install hoplite's libhoplite-draw, or set HOPLITE_DRAW_LIBRARY)",
                      lib, why ? why : "not found");
        return NULL;
    }
    void *sym = dlsym(h, HL_DRAW_API_SYMBOL);
    /* POSIX: dlsym's object pointer holds a function pointer; ISO C has no conversion
     * between them, so copy the bits (as the plug-in loader does) */
    hl_draw_api_fn get = NULL;
    _Static_assert(sizeof get == sizeof sym, "function and object pointers differ in size");
    if (sym)
        memcpy(&get, &sym, sizeof get);
    const hl_draw_api *api = get ? get(HL_DRAW_API_VERSION) : NULL;
    if (!api)
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "the drawing library %s has no %s of version %d: it belongs to another "
                      "hoplite",
                      lib, HL_DRAW_API_SYMBOL, HL_DRAW_API_VERSION);
    return api;
}
