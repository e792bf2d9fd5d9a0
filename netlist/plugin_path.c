/* hoplite netlist — where a plug-in a netlist names is found (docs/plugins.md, "Where a
 * netlist's plug-in is found"). This decides only where the file is; whether a plug-in a
 * netlist names may load at all is the loader's and the job's business.
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <hoplite/alloc.h>

#include "paths.h"
#include "plugin_path.h"

static int regular_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* dir + "/" + name if that is a regular file (malloc'd), else NULL. */
static char *try_in(const char *dir, size_t dlen, const char *name)
{
    if (dlen == 0)
        return NULL;
    size_t n = dlen + 1 + strlen(name) + 1;
    char *p = hl_malloc(n);
    if (!p)
        return NULL;
    snprintf(p, n, "%.*s/%s", (int)dlen, dir, name);
    if (regular_file(p))
        return p;
    free(p);
    return NULL;
}

/* An object of this library, for dladdr (ISO C has no function-to-data pointer cast). */
static const char anchor = 0;

/* The folder of the library (or program) this code is in, malloc'd, or NULL. */
static char *own_dir(void)
{
    Dl_info info;
    if (!dladdr(&anchor, &info) || !info.dli_fname || !strchr(info.dli_fname, '/'))
        return NULL;
    return nl_path_dir(info.dli_fname);
}

char *nl_plugin_find(const char *resolved, const char *netlist, char *searched, size_t n)
{
    if (searched && n)
        searched[0] = '\0';
    if (regular_file(resolved))
        return hl_strdup(resolved);
    const char *name = base_name(resolved);
    char *found = NULL;
    size_t k = 0;
#define SEARCHED(d, len)                                                                        \
    do {                                                                                        \
        if (searched && k < n)                                                                  \
            k += (size_t)snprintf(searched + k, n - k, "%s%.*s", k ? ", " : "", (int)(len), d); \
    } while (0)
    /* 1. beside the netlist that names it */
    char *ndir = nl_path_dir(netlist ? netlist : "x");
    if (ndir) {
        found = try_in(ndir, strlen(ndir), name);
        SEARCHED(ndir, strlen(ndir));
        free(ndir);
    }
    /* 2. each folder of HOPLITE_PLUGIN_PATH (colon-separated) */
    const char *env = getenv("HOPLITE_PLUGIN_PATH");
    for (const char *p = env; !found && p && *p;) {
        const char *colon = strchr(p, ':');
        size_t len = colon ? (size_t)(colon - p) : strlen(p);
        found = try_in(p, len, name);
        if (len)
            SEARCHED(p, len);
        p = colon ? colon + 1 : NULL;
    }
    /* 3. the installed plug-in folder, <libdir>/hoplite/plugins beside libhoplite; 4. the
     * build tree, <build>/examples/plugins beside <build>/tools/libhoplite.so */
    char *lib = found ? NULL : own_dir();
    if (lib) {
        static const char *const rel[2] = {"/hoplite/plugins", "/../examples/plugins"};
        for (int i = 0; i < 2 && !found; i++) {
            size_t len = strlen(lib) + strlen(rel[i]) + 1;
            char *d = hl_malloc(len);
            char *clean = NULL;
            if (d) {
                snprintf(d, len, "%s%s", lib, rel[i]);
                clean = nl_path_clean(d);
                free(d);
            }
            if (clean) {
                found = try_in(clean, strlen(clean), name);
                SEARCHED(clean, strlen(clean));
                free(clean);
            }
        }
        free(lib);
    }
#undef SEARCHED
    return found ? found : hl_strdup(resolved);
}
