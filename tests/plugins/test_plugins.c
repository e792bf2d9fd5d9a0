/* hoplite plug-in loader tests (core/src/plugin.c, plugin.h): good and bad plug-ins loaded
 * through hl_plugin_load into a registry holding the built-in library.
 *
 * Environment (tests/plugins/meson.build): HOPLITE_PLUGIN_DIR is the build folder holding
 * the test plug-ins (lib<name>.so), HOPLITE_PUMP_LOGIC the example plug-in, and
 * HOPLITE_NOT_A_LIBRARY a text file named like a plug-in. This executable exports the
 * kernel API (link_whole + export_dynamic), as the hoplite program does.
 */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/library.h>
#include "testkit.h"

typedef struct fixture {
    hl_diag *d;
    hl_registry *r;
    size_t ntypes; /* types of the built-in library */
} fixture;

static int fx_open(fixture *f)
{
    f->d = hl_diag_create();
    f->r = f->d ? hl_registry_create(f->d) : NULL;
    if (!f->r || hl_library_register(f->r, f->d) != HL_OK) {
        tk_print_diag(f->d);
        return 0;
    }
    f->ntypes = hl_registry_count(f->r);
    return 1;
}

static void fx_close(fixture *f)
{
    hl_registry_destroy(f->r);
    hl_diag_destroy(f->d);
}

/* Path of the test plug-in lib<name>.so in the build folder. */
static void test_plugin(const char *name, char *buf, size_t n)
{
    const char *dir = getenv("HOPLITE_PLUGIN_DIR");
    snprintf(buf, n, "%s/lib%s.so", dir ? dir : ".", name);
}

/* Load `path`, expect status `want`, one error naming the path and containing `reason`,
 * and the registry exactly as it was (no type, no plug-in added). */
static int expect_refused(const char *path, hl_status want, const char *reason)
{
    fixture f;
    ENSURE(fx_open(&f));
    hl_status s = hl_plugin_load(f.r, path, hl_where_none(), f.d);
    if (s != want || !tk_diag_has(f.d, path) || !tk_diag_has(f.d, reason)) {
        fprintf(stderr, "%s: got %s, want %s with '%s'; messages:\n", path, hl_status_name(s),
                hl_status_name(want), reason);
        tk_print_diag(f.d);
        fx_close(&f);
        return 1;
    }
    ENSURE(hl_diag_errors(f.d) >= 1);
    ENSURE(hl_registry_count(f.r) == f.ntypes);
    ENSURE(hl_registry_nplugins(f.r) == 0);
    fx_close(&f);
    return 0;
}

static int test_good(void)
{
    const char *pump = getenv("HOPLITE_PUMP_LOGIC");
    ENSURE(pump != NULL);
    fixture f;
    ENSURE(fx_open(&f));
    ENSURE_OK(hl_plugin_load(f.r, pump, hl_where_none(), f.d), f.d);
    ENSURE(hl_diag_count(f.d) == 0);
    const hl_type *t = hl_registry_find(f.r, "forklift.pump_logic");
    ENSURE(t != NULL);
    ENSURE(t->kind == HL_KIND_S && t->nports == 2 && t->nparams == 2);
    ENSURE(hl_type_param_index(t, "p_low") == 0 && hl_type_param_index(t, "p_high") == 1);
    ENSURE_NEAR(t->params[0].def, 130e5, 0.0);
    ENSURE_NEAR(t->params[1].def, 230e5, 0.0);
    ENSURE(strcmp(hl_registry_origin(f.r, "forklift.pump_logic"), pump) == 0);
    ENSURE(hl_registry_count(f.r) == f.ntypes + 1);
    ENSURE(hl_registry_nplugins(f.r) == 1);
    ENSURE(strcmp(hl_registry_plugin_path(f.r, 0), pump) == 0);
    ENSURE(hl_registry_plugin_path(f.r, 1) == NULL);
    /* The same path again: nothing happens, no message. */
    ENSURE_OK(hl_plugin_load(f.r, pump, hl_where_none(), f.d), f.d);
    ENSURE(hl_registry_nplugins(f.r) == 1 && hl_diag_count(f.d) == 0);
    fx_close(&f);
    return 0;
}

/* The same file under another name (a symbolic link), and another path with the same file
 * name (a missing file): neither is loaded a second time, neither is an error. */
static int test_same_file(void)
{
    const char *pump = getenv("HOPLITE_PUMP_LOGIC");
    ENSURE(pump != NULL);
    char dir[] = "/tmp/hoplite-plugins-XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char abs[PATH_MAX], link[PATH_MAX], other[PATH_MAX];
    ENSURE(realpath(pump, abs) != NULL);
    snprintf(link, sizeof link, "%s/libother_name.so", dir);
    snprintf(other, sizeof other, "%s/elsewhere/libpump_logic.so", dir);
    ENSURE(symlink(abs, link) == 0);
    fixture f;
    ENSURE(fx_open(&f));
    ENSURE_OK(hl_plugin_load(f.r, pump, hl_where_none(), f.d), f.d);
    ENSURE_OK(hl_plugin_load(f.r, link, hl_where_none(), f.d), f.d);
    ENSURE(hl_registry_nplugins(f.r) == 1);
    ENSURE(hl_diag_count(f.d) == 0);
    ENSURE_OK(hl_plugin_load(f.r, other, hl_where_file("model.xml", 4), f.d), f.d);
    ENSURE(hl_registry_nplugins(f.r) == 1);
    ENSURE(hl_diag_errors(f.d) == 0 && hl_diag_count(f.d) == 1);
    ENSURE(hl_diag_get(f.d, 0)->level == HL_LEVEL_INFO);
    ENSURE(tk_diag_has(f.d, other) && tk_diag_has(f.d, pump));
    ENSURE(tk_diag_has(f.d, "model.xml:4"));
    ENSURE(hl_registry_count(f.r) == f.ntypes + 1);
    fx_close(&f);
    unlink(link);
    rmdir(dir);
    return 0;
}

static int test_missing_file(void)
{
    return expect_refused("/nonexistent/folder/libnothing.so", HL_ERR_IO, "cannot read it");
}

static int test_not_a_library(void)
{
    const char *text = getenv("HOPLITE_NOT_A_LIBRARY");
    ENSURE(text != NULL);
    return expect_refused(text, HL_ERR_PARSE, "not a shared library (no ELF header)");
}

static int test_directory(void)
{
    return expect_refused("/tmp", HL_ERR_IO, "not a regular file");
}

static int test_no_entry(void)
{
    char p[PATH_MAX];
    test_plugin("bad_no_entry", p, sizeof p);
    return expect_refused(p, HL_ERR_UNKNOWN_NAME, "no entry point 'hoplite_plugin_entry'");
}

static int test_wrong_abi(void)
{
    char p[PATH_MAX], want[128];
    test_plugin("bad_wrong_abi", p, sizeof p);
    snprintf(want, sizeof want, "built for plug-in ABI %d, but this hoplite (%s) has ABI %d",
             HL_ABI_VERSION + 1, HL_VERSION_STRING, HL_ABI_VERSION);
    return expect_refused(p, HL_ERR_TYPE_TABLE, want);
}

static int test_duplicate(void)
{
    char p[PATH_MAX];
    test_plugin("bad_duplicate", p, sizeof p);
    if (expect_refused(p, HL_ERR_DUPLICATE, "type 'signal.gain' is already registered (from "
                                            "built-in)"))
        return 1;
    /* The built-in type is still the built-in one. */
    fixture f;
    ENSURE(fx_open(&f));
    const hl_type *before = hl_registry_find(f.r, "signal.gain");
    ENSURE(hl_plugin_load(f.r, p, hl_where_none(), f.d) == HL_ERR_DUPLICATE);
    ENSURE(hl_registry_find(f.r, "signal.gain") == before);
    ENSURE(strcmp(hl_registry_origin(f.r, "signal.gain"), "built-in") == 0);
    fx_close(&f);
    return 0;
}

/* A second plug-in with a type name a first plug-in registered. */
static int test_duplicate_between_plugins(void)
{
    const char *pump = getenv("HOPLITE_PUMP_LOGIC");
    ENSURE(pump != NULL);
    char dir[] = "/tmp/hoplite-plugins-XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char copy[PATH_MAX], cmd[3 * PATH_MAX];
    snprintf(copy, sizeof copy, "%s/libpump_logic_copy.so", dir);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", pump, copy);
    ENSURE(system(cmd) == 0);
    fixture f;
    ENSURE(fx_open(&f));
    ENSURE_OK(hl_plugin_load(f.r, pump, hl_where_none(), f.d), f.d);
    ENSURE(hl_plugin_load(f.r, copy, hl_where_none(), f.d) == HL_ERR_DUPLICATE);
    ENSURE(tk_diag_has(f.d, copy));
    char want[PATH_MAX + 80];
    snprintf(want, sizeof want, "already registered (from %s)", pump);
    ENSURE(tk_diag_has(f.d, want));
    ENSURE(hl_registry_nplugins(f.r) == 1);
    ENSURE(strcmp(hl_registry_origin(f.r, "forklift.pump_logic"), pump) == 0);
    fx_close(&f);
    unlink(copy);
    rmdir(dir);
    return 0;
}

static int test_bad_table(void)
{
    char p[PATH_MAX];
    test_plugin("bad_table", p, sizeof p);
    if (expect_refused(p, HL_ERR_TYPE_TABLE, "lacks a required function (step)"))
        return 1;
    /* The valid type registered before the broken one was removed again. */
    fixture f;
    ENSURE(fx_open(&f));
    ENSURE(hl_plugin_load(f.r, p, hl_where_none(), f.d) == HL_ERR_TYPE_TABLE);
    ENSURE(hl_registry_find(f.r, "badtable.good") == NULL);
    ENSURE(hl_registry_find(f.r, "badtable.broken") == NULL);
    ENSURE(tk_diag_has(f.d, "none of its types were registered"));
    /* The registry still works: the good plug-in loads after the refused one. */
    const char *pump = getenv("HOPLITE_PUMP_LOGIC");
    ENSURE(pump != NULL);
    ENSURE(hl_plugin_load(f.r, pump, hl_where_none(), f.d) == HL_OK);
    ENSURE(hl_registry_count(f.r) == f.ntypes + 1);
    fx_close(&f);
    return 0;
}

static int test_undefined_symbol(void)
{
    char p[PATH_MAX];
    test_plugin("bad_undefined", p, sizeof p);
    return expect_refused(p, HL_ERR_PARSE, "hl_no_such_kernel_function");
}

/* Where the request came from is where the message points (a netlist's <plugin>). */
static int test_where(void)
{
    fixture f;
    ENSURE(fx_open(&f));
    ENSURE(hl_plugin_load(f.r, "libabsent.so", hl_where_file("dir/model.xml", 7), f.d) ==
           HL_ERR_IO);
    ENSURE(tk_diag_has(f.d, "dir/model.xml:7: error: plug-in 'libabsent.so': cannot read it"));
    ENSURE(hl_plugin_load(f.r, "", hl_where_none(), f.d) == HL_ERR_USAGE);
    fx_close(&f);
    return 0;
}

static const tk_test tests[] = {
    {"good", test_good},
    {"same_file", test_same_file},
    {"missing_file", test_missing_file},
    {"not_a_library", test_not_a_library},
    {"directory", test_directory},
    {"no_entry", test_no_entry},
    {"wrong_abi", test_wrong_abi},
    {"duplicate", test_duplicate},
    {"duplicate_between_plugins", test_duplicate_between_plugins},
    {"bad_table", test_bad_table},
    {"undefined_symbol", test_undefined_symbol},
    {"where", test_where},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
