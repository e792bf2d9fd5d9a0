/* hoplite tests — the netlist writer and the read -> write -> read round trip
 * (ARCHITECTURE §3: "reading what was written gives the same model").
 *
 * roundtrip_tree: models/full.xml (every element; a file and an inline subsystem) is read,
 * written, read again; the two definition trees are compared field by field
 * (dc_compare_models, tests/support/def_compare.h) and writing the second gives
 * byte-identical text. roundtrip_run runs both models and compares hl_results_hash. The
 * other tests cover paths rewritten for a new folder, numbers, escaping, refused values
 * and the atomic file write.
 */
#include <dirent.h>
#include <stdarg.h>

#include <hoplite/library.h>

#include "def_compare.h"
#include "nl_support.h"

/* ------------------------------------------------------------------- helpers ---- */

static hl_registry *library_registry(hl_diag *d)
{
    hl_registry *r = hl_registry_create(d);
    if (r && hl_library_register(r, d) != HL_OK) {
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

/* Read full.xml, write it to dir/out1.xml, read that: m1, m2. */
static int read_write_read(const hl_registry *reg, hl_diag *d, const char *dir, hl_model **m1,
                           hl_model **m2, char *out1, size_t n)
{
    ENSURE_OK(hl_netlist_read(reg, NL_MODEL("full.xml"), NULL, d, m1), d);
    snprintf(out1, n, "%s/out1.xml", dir);
    ENSURE_OK(hl_netlist_write(*m1, out1, d), d);
    ENSURE_OK(hl_netlist_read(reg, out1, NULL, d, m2), d);
    return 0;
}

/* Remove dir's files (the tests make only files in it) and dir itself. */
static void remove_dir(const char *dir)
{
    DIR *dp = opendir(dir);
    if (dp) {
        struct dirent *e;
        char p[1024];
        while ((e = readdir(dp)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            dc_subpath(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
        closedir(dp);
    }
    rmdir(dir);
}

/* Number of entries of dir whose name contains needle. */
static int count_entries(const char *dir, const char *needle)
{
    DIR *dp = opendir(dir);
    int n = 0;
    if (!dp)
        return -1;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL)
        n += strstr(e->d_name, needle) != NULL;
    closedir(dp);
    return n;
}

/* A temporary tree dir/{models/sub, out} for tests that write next to and away from the
 * model they read. */
typedef struct tree {
    char dir[256], mdir[512], sdir[600], odir[512];
} tree;

static int tree_make(tree *t)
{
    if (!nl_tmpdir(t->dir, sizeof t->dir))
        return 0;
    snprintf(t->mdir, sizeof t->mdir, "%s/models", t->dir);
    snprintf(t->sdir, sizeof t->sdir, "%s/sub", t->mdir);
    snprintf(t->odir, sizeof t->odir, "%s/out", t->dir);
    return mkdir(t->mdir, 0700) == 0 && mkdir(t->sdir, 0700) == 0 && mkdir(t->odir, 0700) == 0;
}

static void tree_remove(const tree *t)
{
    remove_dir(t->sdir);
    remove_dir(t->mdir);
    remove_dir(t->odir);
    remove_dir(t->dir);
}

/* --------------------------------------------------------------------- tests ---- */

static int test_roundtrip_tree(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    char dir[256], out1[512], out2[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    hl_model *m1 = NULL, *m2 = NULL;
    if (read_write_read(reg, d, dir, &m1, &m2, out1, sizeof out1))
        return 1;
    ENSURE(dc_compare_models(m1, m2) == 0);

    /* what the comparison relies on is really there */
    const hl_def_system *root = hl_model_root_c(m2);
    ENSURE(root->ncomps == 5 && root->nparams == 3 && root->nconnects == 4);
    const hl_def_comp *load = hl_def_find(root, "load");
    ENSURE(load && load->sub && load->sub->file_ref && load->nparams == 1);
    ENSURE(strcmp(load->sub->source, MODELS_DIR "/rt_load.xml") == 0);
    ENSURE(load->sub->ncomps == 4 && load->sub->nports == 1);
    const hl_def_comp *meter = hl_def_find(root, "meter");
    ENSURE(meter && meter->sub && !meter->sub->file_ref && meter->sub->step == 5e-5);
    ENSURE(hl_model_nlogdefs(m2) == 3);

    /* writing the re-read model gives the same bytes */
    snprintf(out2, sizeof out2, "%s/out2.xml", dir);
    ENSURE_OK(hl_netlist_write(m2, out2, d), d);
    size_t n1 = 0, n2 = 0;
    char *t1 = nl_read_file(out1, &n1), *t2 = nl_read_file(out2, &n2);
    ENSURE(t1 && t2);
    if (n1 != n2 || memcmp(t1, t2, n1) != 0) {
        fprintf(stderr, "first write:\n%s\nsecond write:\n%s\n", t1, t2);
        return 1;
    }
    /* the file subsystem is a reference with its override, not inlined */
    ENSURE(strstr(t1, "rt_load.xml\"") != NULL);
    ENSURE(strstr(t1, "<param name=\"V_load\" value=\"0.2 L\"/>") != NULL);
    ENSURE(strstr(t1, "orif_out") == NULL);
    ENSURE(strstr(t1, "<simulation start=\"0\" stop=\"0.02\" step=\"0.0001\" samples=\"51\" "
                      "log_start=\"0.005\"/>") != NULL);
    ENSURE(strstr(t1, "x=\"110.25\" y=\"20\"") != NULL);
    fprintf(stderr, "written netlist: %zu bytes, identical on the second write\n", n1);

    /* the memory form agrees for both models too */
    char *s1 = NULL, *s2 = NULL;
    size_t l1 = 0, l2 = 0;
    ENSURE_OK(hl_netlist_write_memory(m1, &s1, &l1, d), d);
    ENSURE_OK(hl_netlist_write_memory(m2, &s2, &l2, d), d);
    ENSURE(l1 == l2 && strcmp(s1, s2) == 0 && strlen(s1) == l1);
    free(s1);
    free(s2);
    free(t1);
    free(t2);
    hl_model_destroy(m1);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    remove_dir(dir);
    return 0;
}

static int test_roundtrip_run(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    char dir[256], out1[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    hl_model *m1 = NULL, *m2 = NULL;
    if (read_write_read(reg, d, dir, &m1, &m2, out1, sizeof out1))
        return 1;
    hl_run_opts opts = hl_run_opts_default();
    opts.threads = 1;
    ENSURE_OK(hl_model_init(m1, &opts), d);
    ENSURE_OK(hl_model_run(m1), d);
    ENSURE_OK(hl_model_init(m2, &opts), d);
    ENSURE_OK(hl_model_run(m2), d);
    ENSURE(hl_model_complete(m1) && hl_model_complete(m2));
    size_t ns = hl_results_nsamples(m1);
    ENSURE(ns == 51 && hl_results_nsamples(m2) == ns);
    ENSURE(hl_results_nvars(m1) == 3 && hl_results_nvars(m2) == 3);
    unsigned long long h1 = hl_results_hash(m1), h2 = hl_results_hash(m2);
    fprintf(stderr, "results hash %016llx (read) %016llx (written and re-read)\n", h1, h2);
    ENSURE(h1 == h2);

    /* the run did something physical: the volume fills from 1 bar towards the supply's
     * 100 bar, and the meter subsystem reports the same pressure in bar */
    long ip = hl_results_find(m1, "vol.P1.p"), ib = hl_results_find(m1, "meter.bar.out");
    long il = hl_results_find(m1, "load.lvol.P1.p");
    ENSURE(ip >= 0 && ib >= 0 && il >= 0);
    const double *p = hl_results_values(m1, (size_t)ip);
    const double *bar = hl_results_values(m1, (size_t)ib);
    const double *pl = hl_results_values(m1, (size_t)il);
    fprintf(stderr, "t=%g s: vol.P1.p = %.6g Pa, meter.bar.out = %.6g, load.lvol.P1.p = %.6g Pa\n",
            hl_results_time(m1)[ns - 1], p[ns - 1], bar[ns - 1], pl[ns - 1]);
    ENSURE(p[ns - 1] > 1.5e5 && p[ns - 1] < 100e5);
    ENSURE(pl[ns - 1] > 1.0e5 && pl[ns - 1] < p[ns - 1]);
    ENSURE_REL(bar[ns - 1], 1e-5 * p[ns - 1], 1e-4);

    hl_model_destroy(m1);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    remove_dir(dir);
    return 0;
}

/* Copy models/<name> to dir/<name> (sub-folders made by the caller). */
static int copy_model(const char *name, const char *dir)
{
    char src[1024], dst[1024];
    snprintf(src, sizeof src, "%s/%s", MODELS_DIR, name);
    snprintf(dst, sizeof dst, "%s/%s", dir, name);
    size_t n = 0;
    char *t = nl_read_file(src, &n);
    int ok = t && nl_write_file(dst, t, n);
    free(t);
    return ok;
}

static int test_roundtrip_paths(void)
{
    /* tmp/models/{plugins.xml, sub/plugin_sub.xml} written to tmp/out/p.xml: relative paths
     * are rewritten for the new folder, the absolute one is kept */
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    tree t;
    char in[700], out[700];
    ENSURE(tree_make(&t));
    const char *mdir = t.mdir, *odir = t.odir;
    ENSURE(copy_model("plugins.xml", mdir) && copy_model("sub/plugin_sub.xml", mdir));
    snprintf(in, sizeof in, "%s/plugins.xml", mdir);
    snprintf(out, sizeof out, "%s/p.xml", odir);

    hl_model *m1 = NULL, *m2 = NULL;
    ENSURE_OK(hl_netlist_read(reg, in, NULL, d, &m1), d);
    ENSURE(hl_model_nplugins(m1) == 3);
    char want[800];
    snprintf(want, sizeof want, "%s/plugins/libone.so", mdir);
    ENSURE(strcmp(hl_model_plugin(m1, 0)->path, want) == 0);
    ENSURE(strcmp(hl_model_plugin(m1, 1)->path, "/opt/hoplite/plugins/libabs.so") == 0);
    snprintf(want, sizeof want, "%s/plugins/libtwo.so", mdir);
    ENSURE(strcmp(hl_model_plugin(m1, 2)->path, want) == 0);

    ENSURE_OK(hl_netlist_write(m1, out, d), d);
    size_t n = 0;
    char *text = nl_read_file(out, &n);
    ENSURE(text != NULL);
    ENSURE(strstr(text, "<plugin path=\"../models/plugins/libone.so\"/>") != NULL);
    ENSURE(strstr(text, "<plugin path=\"/opt/hoplite/plugins/libabs.so\"/>") != NULL);
    ENSURE(strstr(text, "<plugin path=\"../models/plugins/libtwo.so\"/>") != NULL);
    ENSURE(strstr(text, "file=\"../models/sub/plugin_sub.xml\"") != NULL);
    ENSURE_OK(hl_netlist_read(reg, out, NULL, d, &m2), d);
    ENSURE(dc_compare_models(m1, m2) == 0);
    free(text);

    /* written next to the original, the references stay as they were written */
    hl_model_destroy(m2);
    snprintf(out, sizeof out, "%s/again.xml", mdir);
    ENSURE_OK(hl_netlist_write(m1, out, d), d);
    text = nl_read_file(out, &n);
    ENSURE(text != NULL);
    ENSURE(strstr(text, "file=\"sub/plugin_sub.xml\"") != NULL);
    ENSURE(strstr(text, "<plugin path=\"plugins/libone.so\"/>") != NULL);
    ENSURE_OK(hl_netlist_read(reg, out, NULL, d, &m2), d);
    ENSURE(dc_compare_models(m1, m2) == 0);
    free(text);
    hl_model_destroy(m1);
    hl_model_destroy(m2);
    unlink(out);
    snprintf(out, sizeof out, "%s/p.xml", odir);
    unlink(out);
    tree_remove(&t);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* A file subsystem changed after it was read is written inline, with its overrides, so
 * that the written model runs as the changed one did (diagnose's patched.xml is such a
 * model); one left as read stays a reference to its file. An override of an inline
 * subsystem's parameter is written as its <param>. */
static const char EDIT_MAIN[] =
    "<model version=\"1\">\n"
    "  <simulation stop=\"0.02\" step=\"1e-4\" samples=\"21\"/>\n"
    "  <component type=\"hydraulic.pressure_source\" name=\"supply\">\n"
    "    <param name=\"p\" value=\"100 bar\"/>\n"
    "  </component>\n"
    "  <component type=\"hydraulic.pressure_source\" name=\"supply2\"/>\n"
    "  <subsystem name=\"load\" file=\"sub/load.xml\">\n"
    "    <param name=\"V_load\" value=\"0.5 L\"/>\n"
    "  </subsystem>\n"
    "  <subsystem name=\"spare\" file=\"sub/load.xml\"/>\n"
    "  <subsystem name=\"meter\">\n"
    "    <parameters>\n"
    "      <parameter name=\"Kc_m\" value=\"3e-11\"/>\n"
    "    </parameters>\n"
    "    <port name=\"P1\"/>\n"
    "    <component type=\"hydraulic.laminar_orifice\" name=\"orif\">\n"
    "      <param name=\"Kc\" value=\"Kc_m\"/>\n"
    "    </component>\n"
    "    <component type=\"hydraulic.tank\" name=\"tank\"/>\n"
    "    <connect from=\"P1\" to=\"orif.P1\"/>\n"
    "    <connect from=\"orif.P2\" to=\"tank.P1\"/>\n"
    "  </subsystem>\n"
    "  <component type=\"hydraulic.laminar_orifice\" name=\"os1\"/>\n"
    "  <component type=\"hydraulic.laminar_orifice\" name=\"os2\"/>\n"
    "  <component type=\"hydraulic.laminar_orifice\" name=\"o2\"/>\n"
    "  <component type=\"hydraulic.tank\" name=\"t2\"/>\n"
    "  <connect from=\"supply.P1\" to=\"os1.P1\"/>\n"
    "  <connect from=\"os1.P2\" to=\"load.P1\"/>\n"
    "  <connect from=\"load.P2\" to=\"meter.P1\"/>\n"
    "  <connect from=\"supply2.P1\" to=\"os2.P1\"/>\n"
    "  <connect from=\"os2.P2\" to=\"spare.P1\"/>\n"
    "  <connect from=\"spare.P2\" to=\"o2.P1\"/>\n"
    "  <connect from=\"o2.P2\" to=\"t2.P1\"/>\n"
    "</model>\n";
static const char EDIT_SUB[] =
    "<model version=\"1\">\n"
    "  <parameters>\n"
    "    <parameter name=\"V_load\" value=\"1 L\"/>\n"
    "    <parameter name=\"Kc_load\" value=\"1e-10\"/>\n"
    "  </parameters>\n"
    "  <port name=\"P1\"/>\n"
    "  <port name=\"P2\"/>\n"
    "  <component type=\"hydraulic.volume\" name=\"v1\">\n"
    "    <param name=\"V\" value=\"V_load\"/>\n"
    "  </component>\n"
    "  <component type=\"hydraulic.laminar_orifice\" name=\"orif\">\n"
    "    <param name=\"Kc\" value=\"Kc_load\"/>\n"
    "  </component>\n"
    "  <component type=\"hydraulic.volume\" name=\"v2\">\n"
    "    <param name=\"V\" value=\"V_load\"/>\n"
    "  </component>\n"
    "  <connect from=\"P1\" to=\"v1.P1\"/>\n"
    "  <connect from=\"v1.P2\" to=\"orif.P1\"/>\n"
    "  <connect from=\"orif.P2\" to=\"v2.P1\"/>\n"
    "  <connect from=\"v2.P2\" to=\"P2\"/>\n"
    "</model>\n";

static int run_hash(hl_model *m, hl_diag *d, unsigned long long *h)
{
    hl_run_opts o = hl_run_opts_default();
    o.threads = 1;
    ENSURE_OK(hl_model_init(m, &o), d);
    ENSURE_OK(hl_model_run(m), d);
    ENSURE(hl_model_complete(m));
    *h = hl_results_hash(m);
    return 0;
}

static int test_write_edited_subsystems(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    tree t;
    char in[700], sub[700], out[700];
    ENSURE(tree_make(&t));
    snprintf(in, sizeof in, "%s/main.xml", t.mdir);
    snprintf(sub, sizeof sub, "%s/load.xml", t.sdir);
    snprintf(out, sizeof out, "%s/o.xml", t.odir);
    ENSURE(nl_write_file(in, EDIT_MAIN, sizeof EDIT_MAIN - 1));
    ENSURE(nl_write_file(sub, EDIT_SUB, sizeof EDIT_SUB - 1));

    /* as read: both file subsystems unchanged, written by reference */
    hl_model *m0 = NULL, *m1 = NULL, *m2 = NULL;
    ENSURE_OK(hl_netlist_read(reg, in, NULL, d, &m1), d);
    hl_def_comp *load = hl_def_find(hl_model_root(m1), "load");
    ENSURE(load && load->sub && load->sub->file_ref && !load->sub->edited);
    ENSURE_OK(hl_netlist_write(m1, out, d), d);
    size_t n = 0;
    char *text = nl_read_file(out, &n);
    ENSURE(text);
    ENSURE(strstr(text, "<subsystem name=\"load\" file=\"../models/sub/load.xml\">"));
    ENSURE(strstr(text, "<subsystem name=\"spare\" file=\"../models/sub/load.xml\"/>"));
    free(text);

    /* changed: a component inside "load", an override of the inline subsystem */
    ENSURE_OK(hl_model_override(m1, "load.orif.Kc", "2e-10", hl_where_none()), d);
    ENSURE_OK(hl_model_override(m1, "meter.Kc_m", "4e-11", hl_where_none()), d);
    ENSURE(load->sub->edited);
    ENSURE_OK(hl_netlist_write(m1, out, d), d);
    text = nl_read_file(out, &n);
    ENSURE(text);
    fprintf(stderr, "written:\n%s", text);
    const char *ld = strstr(text, "<subsystem name=\"load\">");
    ENSURE(ld); /* inline now */
    const char *ldend = strstr(ld, "</subsystem>");
    const char *ov = strstr(ld, "<param name=\"V_load\" value=\"0.5 L\"/>");
    const char *kc = strstr(ld, "<param name=\"Kc\" value=\"2e-10\"/>");
    ENSURE(ldend && ov && ov < ldend && kc && kc < ldend);
    ENSURE(strstr(text, "<subsystem name=\"spare\" file=\"../models/sub/load.xml\"/>"));
    const char *me = strstr(text, "<subsystem name=\"meter\">");
    ENSURE(me && strstr(me, "<param name=\"Kc_m\" value=\"4e-11\"/>"));
    free(text);

    /* the written model runs as the changed one, and the changes changed the run */
    ENSURE_OK(hl_netlist_read(reg, out, NULL, d, &m2), d);
    ENSURE_OK(hl_netlist_read(reg, in, NULL, d, &m0), d);
    unsigned long long h0 = 0, h1 = 0, h2 = 0;
    ENSURE(run_hash(m0, d, &h0) == 0 && run_hash(m1, d, &h1) == 0 &&
           run_hash(m2, d, &h2) == 0);
    fprintf(stderr, "results hash: as read %016llx, changed %016llx, written and re-read "
            "%016llx\n", h0, h1, h2);
    ENSURE(h1 == h2);
    ENSURE(h1 != h0);
    hl_model_destroy(m0);
    hl_model_destroy(m1);
    hl_model_destroy(m2);
    unlink(out);
    tree_remove(&t);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_write_numbers(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = hl_model_create(reg, "numbers", d);
    ENSURE(m != NULL);
    hl_sim_settings *set = hl_model_settings(m);
    set->start = 0.1;
    set->stop = 20.0 / 3.0;
    set->step = 1e-300;
    set->samples = 123456789;
    set->log_start = 0.1 + 0.2;
    set->has_log_start = 1;
    hl_def_comp *sub = NULL;
    ENSURE_OK(hl_def_add_subsystem(m, hl_model_root(m), "s", NULL, hl_where_file("code", 1),
                                   &sub),
              d);
    sub->sub->step = 1.0 / 7.0;
    hl_def_set_xy(sub, -0.0, 1e22);
    hl_def_port *port = NULL;
    ENSURE_OK(hl_def_add_port(m, sub->sub, "P1", hl_where_file("code", 2), &port), d);
    port->has_xy = 1;
    port->x = 5e-324; /* the smallest subnormal */
    port->y = 1.7976931348623157e308;

    char *text = NULL;
    size_t len = 0;
    ENSURE_OK(hl_netlist_write_memory(m, &text, &len, d), d);
    fprintf(stderr, "%s", text);
    ENSURE(strstr(text, "start=\"0.1\"") != NULL);
    ENSURE(strstr(text, "stop=\"6.666666666666667\"") != NULL);
    ENSURE(strstr(text, "log_start=\"0.30000000000000004\"") != NULL);
    ENSURE(strstr(text, "samples=\"123456789\"") != NULL);
    hl_model *m2 = NULL;
    ENSURE_OK(hl_netlist_read_memory(reg, text, len, "numbers.xml", NULL, d, &m2), d);
    ENSURE(dc_compare_models(m, m2) == 0);
    /* -0 keeps its sign */
    ENSURE(signbit(hl_model_root_c(m2)->comps[0]->x));
    free(text);
    hl_model_destroy(m);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_write_escaping(void)
{
    static const char value[] = "a&b <c> \"d\" 'e'\ttab\nnewline\rcr \xc3\xbc \xe2\x82\xac "
                                "\xf0\x9f\x94\xa7 &amp;";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = hl_model_create(reg, "esc<&>", d);
    ENSURE(m != NULL);
    ENSURE_OK(hl_def_add_param(m, hl_model_root(m), "p", value, hl_where_file("code", 1)), d);
    ENSURE_OK(hl_def_add_log(m, "a\"b", hl_where_file("code", 2)), d);
    char *text = NULL;
    size_t len = 0;
    ENSURE_OK(hl_netlist_write_memory(m, &text, &len, d), d);
    ENSURE(strstr(text, "value=\"a&amp;b &lt;c&gt; &quot;d&quot; 'e'&#9;tab&#10;newline&#13;cr "
                        "\xc3\xbc \xe2\x82\xac \xf0\x9f\x94\xa7 &amp;amp;\"") != NULL);
    hl_model *m2 = NULL;
    ENSURE_OK(hl_netlist_read_memory(reg, text, len, "esc.xml", NULL, d, &m2), d);
    ENSURE(strcmp(hl_model_root_c(m2)->params[0].value, value) == 0);
    ENSURE(strcmp(hl_model_name(m2), "esc<&>") == 0);
    ENSURE(dc_compare_models(m, m2) == 0);
    free(text);
    hl_model_destroy(m);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_write_refuses(void)
{
    static const char *const values[] = {"bell\x07", "bad \xff utf-8", "overlong \xc0\xaf",
                                         "surrogate \xed\xa0\x80", NULL};
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    for (size_t i = 0; values[i]; i++) {
        hl_model *m = hl_model_create(reg, "m", d);
        ENSURE(m != NULL);
        ENSURE_OK(hl_def_add_param(m, hl_model_root(m), "p", values[i],
                                   hl_where_file("origin.xml", 42)),
                  d);
        hl_diag_clear(d);
        char *text = (char *)d;
        ENSURE(hl_netlist_write_memory(m, &text, NULL, d) == HL_ERR_RANGE);
        ENSURE(text == NULL);
        /* the message points at the value's origin */
        ENSURE(nl_find(d, HL_ERR_RANGE, "origin.xml", 42, "not an XML character") != NULL);
        hl_model_destroy(m);
    }
    /* a non-finite setting */
    hl_model *m = hl_model_create(reg, "m", d);
    hl_model_settings(m)->stop = HUGE_VAL;
    char *text = NULL;
    ENSURE(hl_netlist_write_memory(m, &text, NULL, d) == HL_ERR_RANGE);
    ENSURE(tk_diag_has(d, "cannot write stop = inf"));
    /* nothing is written to a file either */
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/x.xml", dir);
    ENSURE(hl_netlist_write(m, path, d) == HL_ERR_RANGE);
    ENSURE(access(path, F_OK) != 0);
    ENSURE(count_entries(dir, "x.xml") == 0);
    hl_model_destroy(m);
    remove_dir(dir);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_write_atomic(void)
{
    static const char src[] = "<model name=\"a\">\n"
                              "  <component type=\"hydraulic.tank\" name=\"t\" x=\"1\" y=\"2\">\n"
                              "    <param name=\"p\" value=\"2 bar\"/>\n"
                              "  </component>\n"
                              "</model>\n";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read_memory(reg, src, strlen(src), "a.xml", NULL, d, &m), d);
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/a.xml", dir);
    /* an existing file is replaced whole */
    static const char old[] = "old content that is longer than nothing";
    ENSURE(nl_write_file(path, old, sizeof old - 1));
    ENSURE_OK(hl_netlist_write(m, path, d), d);
    char *mem = NULL;
    ENSURE_OK(hl_netlist_write_memory(m, &mem, NULL, d), d);
    size_t n = 0;
    char *disk = nl_read_file(path, &n);
    ENSURE(disk && strcmp(disk, mem) == 0 && n == strlen(mem));
    ENSURE(count_entries(dir, ".tmp.") == 0);
    ENSURE(count_entries(dir, "a.xml") == 1);
    free(disk);
    free(mem);

    /* a folder that does not exist: HL_ERR_WRITE naming the path, nothing left behind */
    char bad[600];
    snprintf(bad, sizeof bad, "%s/missing/b.xml", dir);
    hl_diag_clear(d);
    ENSURE(hl_netlist_write(m, bad, d) == HL_ERR_WRITE);
    ENSURE(nl_find(d, HL_ERR_WRITE, bad, 0, "No such file or directory") != NULL);
    ENSURE(nl_find(d, HL_ERR_WRITE, bad, 0, "cannot write the netlist '") != NULL);
    /* the target is a folder: refused before anything is written */
    char sub[600];
    snprintf(sub, sizeof sub, "%s/folder", dir);
    ENSURE(mkdir(sub, 0700) == 0);
    char probe[800];
    snprintf(probe, sizeof probe, "%s/x", sub);
    ENSURE(nl_write_file(probe, "x", 1));
    ENSURE(hl_netlist_write(m, sub, d) == HL_ERR_WRITE);
    ENSURE(nl_find(d, HL_ERR_WRITE, sub, 0, "Is a directory") != NULL);
    ENSURE(count_entries(dir, ".tmp.") == 0);
    unlink(probe);
    rmdir(sub);
    hl_model_destroy(m);
    remove_dir(dir);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"roundtrip_tree", test_roundtrip_tree},
    {"roundtrip_run", test_roundtrip_run},
    {"roundtrip_paths", test_roundtrip_paths},
    {"write_numbers", test_write_numbers},
    {"write_escaping", test_write_escaping},
    {"write_refuses", test_write_refuses},
    {"write_atomic", test_write_atomic},
    {"write_edited_subsystems", test_write_edited_subsystems},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
