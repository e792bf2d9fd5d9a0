/* hoplite — component plug-ins (ARCHITECTURE §2 "Plug-ins", docs/plugins.md).
 *
 * A plug-in is a shared library that exports ONE symbol, the entry point
 * `hoplite_plugin_entry`, a function returning a pointer to a static hl_plugin_info: the
 * ABI version the plug-in was compiled for (HL_ABI_VERSION of version.h) and the function
 * that registers its component types. Plug-in types are ordinary `static const hl_type`
 * tables (component.h) registered with hl_registry_add / hl_registry_add_all, exactly like
 * the built-in library: there is no second API.
 *
 * Writing one (the whole boilerplate):
 *     #include <hoplite/plugin.h>
 *     static const hl_type my_type = { ... };
 *     static hl_status my_register(hl_registry *r, const char *origin, hl_diag *d)
 *     {
 *         return hl_registry_add(r, &my_type, origin, d);
 *     }
 *     HL_PLUGIN_DEFINE("my-plugin", my_register)
 * Build it position-independent and shared (-fPIC -shared), with the include path of
 * `pkg-config --cflags hoplite`, and without linking the kernel: the kernel functions a
 * component calls (hl_comp_fail, hl_start, hl_registry_add, ...) are resolved at load time
 * from the `hoplite` executable (or whichever program loads the plug-in), which exports
 * them.
 *
 * Loading runs the library's code (its constructors and the registration function): load
 * only plug-ins you trust, as with any shared library.
 */
#ifndef HOPLITE_PLUGIN_H
#define HOPLITE_PLUGIN_H

#include <stddef.h>

#include "api.h"

#include "component.h"
#include "registry.h"
#include "status.h"
#include "version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Registers the plug-in's types into r. `origin` is the plug-in's path: pass it on to
 * hl_registry_add(_all) so that messages and `hoplite components` name the plug-in.
 * Returns HL_OK, or the status of the first failure (with its message in d). The loader
 * removes every type the function registered when it fails. */
typedef hl_status (*hl_plugin_register_fn)(hl_registry *r, const char *origin, hl_diag *d);

/* What the entry point returns. `abi` is the first member in every ABI version, so that a
 * loader of any version can read it and refuse a mismatch before looking at the rest. */
typedef struct hl_plugin_info {
    int abi;                         /* HL_ABI_VERSION the plug-in was compiled with */
    const char *name;                /* short name for messages ("pump-logic"); may be NULL */
    hl_plugin_register_fn register_types; /* required */
} hl_plugin_info;

/* The entry point's name and type. */
#define HL_PLUGIN_ENTRY_SYMBOL "hoplite_plugin_entry"
typedef const hl_plugin_info *(*hl_plugin_entry_fn)(void);

/* Default visibility for the entry point, so that a plug-in may (and should) compile
 * everything else with -fvisibility=hidden. */
#if defined(__GNUC__)
#define HL_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define HL_PLUGIN_EXPORT
#endif

/* Define the entry point: HL_PLUGIN_DEFINE("name", register_fn) at file scope, once per
 * plug-in. The prototype keeps -Wmissing-prototypes quiet. */
#define HL_PLUGIN_DEFINE(NAME, REGISTER_FN)                                                  \
    HL_PLUGIN_EXPORT const hl_plugin_info *hoplite_plugin_entry(void);                     \
    HL_PLUGIN_EXPORT const hl_plugin_info *hoplite_plugin_entry(void)                      \
    {                                                                                        \
        static const hl_plugin_info hl_plugin_info_ = {HL_ABI_VERSION, NAME, REGISTER_FN};  \
        return &hl_plugin_info_;                                                             \
    }

/* Load the plug-in at `path` and register its types into r. `where` says who asked for it
 * (a netlist's <plugin> element: file and line; hl_where_none() for --plugin): messages
 * point there and always name the plug-in's path and the reason. Refuses, with
 * HL_ERR_IO a file that cannot be read, HL_ERR_PARSE a file that is not a shared library
 * (or that the dynamic loader refuses, e.g. an undefined symbol), HL_ERR_UNKNOWN_NAME a
 * library without the entry point, HL_ERR_TYPE_TABLE an ABI mismatch or a missing
 * registration function, and the registry's own status (HL_ERR_DUPLICATE,
 * HL_ERR_TYPE_TABLE) for a type table it refuses; a refused plug-in leaves r as it was.
 * A plug-in whose file name (the last component of its path) is that of a plug-in already
 * in r is not loaded: the first one loaded is used (an info message says so when the paths
 * differ). So `--plugin build/examples/plugins/libpump_logic.so` stands in for a netlist's
 * <plugin path="../plugins/pump-logic/libpump_logic.so"/>, whether that file exists or
 * not. Loading the same file again under another name does nothing either (the dynamic
 * loader knows it by device and inode). Both return HL_OK.
 * A path without a '/' is taken relative to the current directory (never searched for in
 * the system's library path). The registry keeps the library open until
 * hl_registry_destroy(), so every model built from r must be destroyed before r. */
HL_API hl_status hl_plugin_load(hl_registry *r, const char *path, hl_where where, hl_diag *d);

/* Plug-ins loaded into r, in load order: count, and the path of the i-th (as given to
 * hl_plugin_load), NULL when out of range. */
HL_API size_t hl_registry_nplugins(const hl_registry *r);
HL_API const char *hl_registry_plugin_path(const hl_registry *r, size_t i);

/* The plug-in code the calling thread is inside, if any: while the kernel runs a plug-in
 * type's init, step or finish, or a plug-in's entry point and registration function, the
 * result is that phase ("init", "step", "finish", "load"), *component the component's full
 * name (NULL while loading) and *plugin the plug-in's path (either pointer may be NULL);
 * otherwise NULL. It reads thread-local pointers only, so that the handler of a fatal
 * signal (or an atexit function) may call it to name the plug-in that crashed or exited:
 * the hoplite program does (docs/robustness.md, "Plug-ins that crash"). The bookkeeping
 * costs the calls into plug-ins a store or two; built-in types are called as before. */
HL_API const char *hl_plugin_running(const char **component, const char **plugin);

#ifdef __cplusplus
}
#endif
#endif
