/* hoplite CLI — hoplite's libraries that only some commands load (cli.h): the drawing
 * library (hl_cli_draw; hoplite/draw_api.h) and the studio (cmd_studio.c; studio.h). */
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/draw_api.h>

#include "cli.h"

const void *hl_cli_load_api(const char *env, const char *soname, const char *package,
                            const char *what, const char *symbol, int version,
                            hl_cli_api_call call, hl_diag *d)
{
    /* `env` names another file (tests, an unusual install); otherwise the library is
     * found by its SONAME through the program's run path: next to the program in the build
     * tree, in ../<libdir> when installed, then the system's paths. */
    const char *lib = getenv(env);
    if (!lib || !*lib)
        lib = soname;
    /* Never closed: a library that links LLVM does not like to be unloaded, and the
     * process ends soon after anyway. */
    void *h = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "cannot load the %s library %s, which this command needs: %s "
                      "(install hoplite's %s, or set %s)",
                      what, lib, why ? why : "not found", package, env);
        return NULL;
    }
    void *sym = dlsym(h, symbol);
    const void *api = sym ? call(sym, version) : NULL;
    if (!api)
        hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                      "the %s library %s has no %s of version %d: it belongs to another "
                      "hoplite",
                      what, lib, symbol, version);
    return api;
}

/* POSIX: dlsym's object pointer holds a function pointer; ISO C has no conversion between
 * them, so the bits are copied (as the plug-in loader does). */
static const void *call_draw(void *sym, int version)
{
    hl_draw_api_fn get = NULL;
    _Static_assert(sizeof get == sizeof sym, "function and object pointers differ in size");
    memcpy(&get, &sym, sizeof get);
    return get(version);
}

const hl_draw_api *hl_cli_draw(const hl_cli *cli, hl_diag *d)
{
    (void)cli;
    return hl_cli_load_api("HOPLITE_DRAW_LIBRARY", HL_DRAW_LIBRARY, "libhoplite-draw",
                           "drawing", HL_DRAW_API_SYMBOL, HL_DRAW_API_VERSION, call_draw, d);
}
