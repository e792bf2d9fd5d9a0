/* hoplite — the plug-in loader (plugin.h, ARCHITECTURE §2 "Plug-ins", docs/plugins.md).
 *
 * Order of the checks, each refusal naming the plug-in's path and the reason:
 *   1. the file exists and is a regular, readable file            (HL_ERR_IO)
 *   2. it starts with an ELF header of a shared object (ET_DYN)    (HL_ERR_PARSE)
 *      -- checked before dlopen(), so that a text file or an object file gets a plain
 *      reason instead of the dynamic loader's wording;
 *   3. dlopen(RTLD_NOW | RTLD_LOCAL) accepts it: RTLD_NOW resolves every symbol at once, so
 *      a plug-in calling a kernel function the host does not export fails here, not in the
 *      middle of a run; RTLD_LOCAL keeps one plug-in's symbols from resolving another's
 *                                                                  (HL_ERR_PARSE)
 *   4. it exports hoplite_plugin_entry                             (HL_ERR_UNKNOWN_NAME)
 *   5. the entry point returns an info block with our ABI version and a registration
 *      function                                                    (HL_ERR_TYPE_TABLE)
 *   6. the registration function's hl_registry_add calls pass the registry's checks
 *      (duplicate names, table contents): on failure every type it registered is removed
 *      again before the library is closed, so a refused plug-in leaves no dangling table.
 * A library dlopen() already returned to this registry (the same file under another path:
 * the dynamic loader compares device and inode) is not registered twice.
 */
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/plugin.h>

#include "memory.h"
#include "registry.h"

/* ELF identification and header fields read by check 2 (System V ABI, "ELF Header"). */
enum { ELF_EI_CLASS = 4, ELF_EI_DATA = 5, ELF_E_TYPE = 16, ELF_HEADER_MIN = 18 };
enum { ELF_DATA_LSB = 1, ELF_DATA_MSB = 2 };
enum { ELF_ET_REL = 1, ELF_ET_EXEC = 2, ELF_ET_DYN = 3, ELF_ET_CORE = 4 };

/* How the registry closes a library it keeps (hl_registry_keep_plugin). */
static void close_handle(void *handle)
{
    if (handle)
        dlclose(handle);
}

/* An error message at `where` (the <plugin> element, or nowhere for --plugin) whose text
 * starts with the plug-in's path. */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static hl_status plugin_error(hl_diag *d, hl_status s, hl_where where, const char *path,
                              const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *reason = hl_vasprintf(fmt, ap);
    va_end(ap);
    hl_diag_error(d, s, where, "plug-in '%s': %s", path, reason ? reason : "refused");
    free(reason);
    return s;
}

/* Checks 1 and 2 on the file `path`; messages name it `shown` (as the caller wrote it). */
static hl_status check_file(const char *path, const char *shown, hl_where where, hl_diag *d)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return plugin_error(d, HL_ERR_IO, where, shown, "cannot read it: %s", strerror(errno));
    if (!S_ISREG(st.st_mode))
        return plugin_error(d, HL_ERR_IO, where, shown, "not a regular file");
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return plugin_error(d, HL_ERR_IO, where, shown, "cannot read it: %s", strerror(errno));
    unsigned char h[ELF_HEADER_MIN];
    ssize_t got = read(fd, h, sizeof h);
    close(fd);
    if (got != (ssize_t)sizeof h || memcmp(h, "\177ELF", 4) != 0)
        return plugin_error(d, HL_ERR_PARSE, where, shown,
                            "not a shared library (no ELF header); build the plug-in with "
                            "-shared -fPIC (docs/plugins.md)");
    unsigned type = h[ELF_EI_DATA] == ELF_DATA_MSB
                        ? (unsigned)h[ELF_E_TYPE] << 8 | h[ELF_E_TYPE + 1]
                        : (unsigned)h[ELF_E_TYPE + 1] << 8 | h[ELF_E_TYPE];
    if (type != ELF_ET_DYN) {
        const char *what = type == ELF_ET_REL    ? "an object file (.o)"
                           : type == ELF_ET_EXEC ? "an executable"
                           : type == ELF_ET_CORE ? "a core dump"
                                                 : "an ELF file of unknown type";
        return plugin_error(d, HL_ERR_PARSE, where, shown,
                            "not a shared library but %s; link the plug-in with -shared -fPIC",
                            what);
    }
    return HL_OK;
}

/* The last component of a path. */
static const char *file_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

hl_status hl_plugin_load(hl_registry *r, const char *path, hl_where where, hl_diag *d)
{
    if (!r || !path || !*path)
        return hl_diag_error(d, HL_ERR_USAGE, where, "hl_plugin_load needs a registry and a path");
    /* One plug-in per file name: the first loaded wins (plugin.h), before the file is even
     * looked at, so that --plugin can stand in for a netlist's missing or other copy. */
    for (size_t i = 0; i < hl_registry_nplugins(r); i++) {
        const char *have = hl_registry_plugin_path(r, i);
        if (strcmp(file_name(have), file_name(path)) != 0)
            continue;
        if (strcmp(have, path) != 0)
            hl_diag_add(d, HL_OK, HL_LEVEL_INFO, where,
                        "plug-in '%s': using '%s', loaded before under the same file name",
                        path, have);
        return HL_OK;
    }
    /* dlopen() searches the library path for a name without a slash: a plug-in is a file,
     * so "libx.so" means ./libx.so. */
    char *open_path = strchr(path, '/') ? hl_strdup(path) : hl_asprintf("./%s", path);
    if (!open_path)
        return hl_diag_error(d, HL_ERR_NOMEM, where, "out of memory");
    hl_status s = check_file(open_path, path, where, d);
    if (s != HL_OK) {
        free(open_path);
        return s;
    }
    dlerror();
    hl_plugin_enter(NULL, path, "load"); /* its constructors run now */
    void *h = dlopen(open_path, RTLD_NOW | RTLD_LOCAL);
    hl_plugin_enter(NULL, NULL, NULL);
    free(open_path);
    if (!h) {
        const char *why = dlerror();
        return plugin_error(d, HL_ERR_PARSE, where, path,
                            "the dynamic loader refused it: %s (an undefined hl_* symbol means "
                            "the program loading it does not export the kernel API)",
                            why ? why : "unknown reason");
    }
    if (hl_registry_has_plugin(r, h)) {
        dlclose(h); /* drops the reference this dlopen() added; the first one stays */
        return HL_OK;
    }
    void *sym = dlsym(h, HL_PLUGIN_ENTRY_SYMBOL);
    if (!sym) {
        dlclose(h);
        return plugin_error(d, HL_ERR_UNKNOWN_NAME, where, path,
                            "no entry point '%s' (define it with HL_PLUGIN_DEFINE from "
                            "<hoplite/plugin.h>)",
                            HL_PLUGIN_ENTRY_SYMBOL);
    }
    /* POSIX guarantees that dlsym's object pointer can hold a function pointer; ISO C has no
     * conversion between them, so copy the bits. */
    hl_plugin_entry_fn entry;
    _Static_assert(sizeof entry == sizeof sym, "function and object pointers differ in size");
    memcpy(&entry, &sym, sizeof entry);
    hl_plugin_enter(NULL, path, "load");
    const hl_plugin_info *info = entry();
    hl_plugin_enter(NULL, NULL, NULL);
    if (!info) {
        dlclose(h);
        return plugin_error(d, HL_ERR_TYPE_TABLE, where, path, "its entry point returned NULL");
    }
    if (info->abi != HL_ABI_VERSION) {
        int abi = info->abi;
        dlclose(h);
        return plugin_error(d, HL_ERR_TYPE_TABLE, where, path,
                            "built for plug-in ABI %d, but this hoplite (%s) has ABI %d; "
                            "rebuild it against this hoplite's headers",
                            abi, HL_VERSION_STRING, HL_ABI_VERSION);
    }
    if (!info->register_types) {
        dlclose(h);
        return plugin_error(d, HL_ERR_TYPE_TABLE, where, path,
                            "its info block has no registration function");
    }
    unsigned long mark = hl_registry_mark(r);
    hl_plugin_enter(NULL, path, "load");
    s = info->register_types(r, path, d);
    hl_plugin_enter(NULL, NULL, NULL);
    if (s == HL_OK)
        s = hl_registry_claim(r, mark, path);
    if (s == HL_OK)
        s = hl_registry_keep_plugin(r, h, close_handle, path);
    if (s != HL_OK) {
        hl_registry_rollback(r, mark);
        dlclose(h);
        return plugin_error(d, s, where, path,
                            "refused: registering its component types failed (%s, see the "
                            "message before); none of its types were registered",
                            hl_status_text(s));
    }
    if (hl_registry_mark(r) == mark)
        hl_diag_add(d, HL_OK, HL_LEVEL_WARNING, where,
                    "plug-in '%s' registered no component types", path);
    return HL_OK;
}
