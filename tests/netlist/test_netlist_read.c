/* hoplite tests — the netlist reader: the definition tree it builds, and every kind of
 * error with its status, file and line (docs/netlist.md, "Errors").
 * Models: tests/netlist/models/. The registry holds this test's own type tables
 * (nl_support.h); nothing here runs a model.
 */
#include "nl_support.h"

#define ENSURE_STR(a, b)                                                                   \
    do {                                                                                   \
        const char *nl_a_ = (a), *nl_b_ = (b);                                             \
        if (!nl_a_ || !nl_b_ || strcmp(nl_a_, nl_b_) != 0) {                               \
            fprintf(stderr, "%s:%d: %s = '%s', expected '%s'\n", __FILE__, __LINE__, #a,   \
                    nl_a_ ? nl_a_ : "(null)", nl_b_ ? nl_b_ : "(null)");                   \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

/* Read `path` with the test registry; *m NULL on failure. Returns the status. */
static hl_status read_with(const char *path, hl_diag *d, hl_registry **reg, hl_model **m)
{
    *reg = nl_test_registry(d);
    if (!*reg)
        return HL_ERR_INTERNAL;
    return hl_netlist_read(*reg, path, NULL, d, m);
}

/* Expect reading `file` to fail with `st` and a message at file:line containing needle.
 * Prints every message when it does not. */
static int expect_error(const char *file, hl_status st, int line, const char *needle)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    static int sentinel;
    hl_model *m = (hl_model *)&sentinel; /* the reader must set it to NULL */
    hl_status s = read_with(file, d, &reg, &m);
    int bad = 0;
    if (s != st || m != NULL || !nl_find(d, st, file, line, needle) ||
        !nl_formatted_at(d, file, line)) {
        fprintf(stderr, "reading %s: got %s, expected %s with '%s' at line %d\n", file,
                hl_status_name(s), hl_status_name(st), needle, line);
        tk_print_diag(d);
        bad = 1;
    }
    hl_model_destroy(m == (hl_model *)&sentinel ? NULL : m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

/* ------------------------------------------------------------------ good models ---- */

static int test_read_basic(void)
{
    const char *path = NL_MODEL("basic.xml");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    ENSURE_OK(read_with(path, d, &reg, &m), d);
    ENSURE(m != NULL);
    ENSURE(hl_diag_errors(d) == 0);
    ENSURE_STR(hl_model_name(m), "basic");
    ENSURE_STR(hl_model_source(m), path);

    const hl_sim_settings *set = hl_model_settings(m);
    ENSURE(set->start == 0.0);
    ENSURE_REL(set->stop, 2e-3, 1e-15);
    ENSURE(set->step == 1e-5);
    ENSURE(set->samples == 201);
    ENSURE(set->has_log_start == 1);
    ENSURE_REL(set->log_start, 0.5e-3, 1e-15);

    const hl_def_system *root = hl_model_root_c(m);
    ENSURE(root->nparams == 2);
    ENSURE_STR(root->params[0].name, "p_sys");
    ENSURE_STR(root->params[0].value, "200 bar");
    ENSURE_STR(root->params[0].loc.file, path);
    ENSURE(root->params[0].loc.line == 7);
    ENSURE_STR(root->params[1].value, "pi*(10 mm)^2/4");
    ENSURE(root->params[1].loc.line == 8);

    ENSURE(hl_model_nplugins(m) == 1);
    ENSURE_STR(hl_model_plugin(m, 0)->path, MODELS_DIR "/plugins/libdemo.so");
    ENSURE(hl_model_plugin(m, 0)->loc.line == 10);

    ENSURE(root->ncomps == 4);
    const hl_def_comp *sup = root->comps[0];
    ENSURE_STR(sup->type, "hydraulic.pressure_source");
    ENSURE_STR(sup->name, "supply");
    ENSURE(sup->sub == NULL);
    ENSURE(sup->has_xy && sup->x == 10.0 && sup->y == 20.5);
    ENSURE_STR(sup->loc.file, path);
    ENSURE(sup->loc.line == 11);
    ENSURE(sup->nparams == 1 && sup->nstarts == 0);
    ENSURE_STR(sup->params[0].name, "p");
    ENSURE_STR(sup->params[0].value, "p_sys");
    ENSURE(sup->params[0].loc.line == 12);

    const hl_def_comp *orf = root->comps[1];
    ENSURE_STR(orf->name, "orifice");
    ENSURE(!orf->has_xy);
    ENSURE(orf->loc.line == 14);

    const hl_def_comp *vol = root->comps[2];
    ENSURE_STR(vol->type, "hydraulic.volume");
    ENSURE(vol->has_xy && vol->x == -3.0 && vol->y == 400.0);
    ENSURE(vol->nparams == 2);
    ENSURE_STR(vol->params[1].name, "beta_e");
    ENSURE_STR(vol->params[1].value, "1.5e9 Pa");
    ENSURE(vol->nstarts == 2);
    ENSURE_STR(vol->starts[1].port, "P2");
    ENSURE_STR(vol->starts[1].var, "p");
    ENSURE_STR(vol->starts[1].value, "2 bar");
    ENSURE(vol->starts[1].loc.line == 21);

    ENSURE_STR(root->comps[3]->name, "tank");
    ENSURE(root->comps[3]->nparams == 0);

    ENSURE(root->nconnects == 3);
    ENSURE_STR(root->connects[0].from, "supply.P1");
    ENSURE_STR(root->connects[0].to, "orifice.P1");
    ENSURE(root->connects[0].loc.line == 24);
    ENSURE_STR(root->connects[2].to, "tank.P1");
    ENSURE(root->connects[2].loc.line == 26);
    ENSURE(root->nports == 0);

    ENSURE(hl_model_nlogdefs(m) == 2);
    ENSURE_STR(hl_model_logdef(m, 0)->var, "vol.P1.p");
    ENSURE(hl_model_logdef(m, 0)->loc.line == 27);
    ENSURE_STR(hl_model_logdef(m, 1)->var, "orifice.P2.q");

    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_read_subsystems(void)
{
    const char *path = NL_MODEL("sub_main.xml");
    const char *load = NL_MODEL("sub/load.xml");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    ENSURE_OK(read_with(path, d, &reg, &m), d);
    ENSURE(hl_diag_errors(d) == 0);
    /* no name attribute: the file name without extension */
    ENSURE_STR(hl_model_name(m), "sub_main");

    /* the subsystem file's <simulation> and <log> are ignored */
    const hl_sim_settings *set = hl_model_settings(m);
    ENSURE(set->stop == 0.01 && set->step == 1e-4 && set->samples == 11);
    ENSURE(set->start == 0.0 && !set->has_log_start);
    ENSURE(hl_model_nlogdefs(m) == 1);
    ENSURE_STR(hl_model_logdef(m, 0)->var, "load.vol.v.P1.p");

    /* plug-ins: the model's, then the subsystem file's relative to sub/; libmain named by
     * both is listed once */
    ENSURE(hl_model_nplugins(m) == 2);
    ENSURE_STR(hl_model_plugin(m, 0)->path, MODELS_DIR "/plugins/libmain.so");
    ENSURE_STR(hl_model_plugin(m, 1)->path, MODELS_DIR "/plugins/libload.so");
    ENSURE_STR(hl_model_plugin(m, 1)->loc.file, load);
    ENSURE(hl_model_plugin(m, 1)->loc.line == 10);

    const hl_def_system *root = hl_model_root_c(m);
    ENSURE(root->ncomps == 3);
    const hl_def_comp *li = root->comps[1];
    ENSURE_STR(li->name, "load");
    ENSURE(li->type == NULL && li->sub != NULL);
    ENSURE(li->has_xy && li->x == 100.0 && li->y == 50.0);
    ENSURE(li->loc.line == 8);
    ENSURE(li->nparams == 1);
    ENSURE_STR(li->params[0].name, "V_load");
    ENSURE_STR(li->params[0].value, "0.5 L");
    ENSURE(li->params[0].loc.line == 9);
    const hl_def_system *ls = li->sub;
    ENSURE_STR(ls->file_ref, "sub/load.xml");
    ENSURE_STR(ls->source, load);
    ENSURE(ls->step == 5e-5);
    ENSURE(ls->nparams == 2);
    ENSURE_STR(ls->params[0].name, "V_load");
    ENSURE_STR(ls->params[0].value, "1 L");
    ENSURE_STR(ls->params[0].loc.file, load);
    ENSURE(ls->params[0].loc.line == 7);
    ENSURE(ls->nports == 2);
    ENSURE_STR(ls->ports[1].name, "P2");
    ENSURE(!ls->ports[1].has_xy);
    ENSURE(ls->ncomps == 2);
    ENSURE_STR(ls->comps[0]->loc.file, load);
    ENSURE(ls->comps[0]->loc.line == 14);
    ENSURE(ls->nconnects == 3);
    ENSURE_STR(ls->connects[0].from, "P1");
    ENSURE_STR(ls->connects[2].to, "P2");

    /* a file subsystem inside a file subsystem: relative to sub/ */
    const hl_def_comp *vi = ls->comps[1];
    ENSURE(vi->sub != NULL);
    ENSURE_STR(vi->sub->file_ref, "deeper.xml");
    ENSURE_STR(vi->sub->source, MODELS_DIR "/sub/deeper.xml");
    ENSURE(vi->sub->step == 0.0);
    ENSURE(vi->sub->ncomps == 1);
    ENSURE_STR(vi->sub->comps[0]->type, "hydraulic.volume");
    ENSURE_STR(vi->sub->comps[0]->loc.file, MODELS_DIR "/sub/deeper.xml");
    ENSURE(vi->sub->comps[0]->loc.line == 6);

    /* the inline subsystem */
    const hl_def_comp *di = root->comps[2];
    ENSURE_STR(di->name, "drain");
    ENSURE(di->sub && di->sub->file_ref == NULL);
    ENSURE_STR(di->sub->source, path);
    ENSURE(di->nparams == 0);
    const hl_def_system *ds = di->sub;
    ENSURE(ds->nparams == 1);
    ENSURE_STR(ds->params[0].name, "Kc_drain");
    ENSURE(ds->nports == 1);
    ENSURE_STR(ds->ports[0].name, "P1");
    ENSURE(ds->ports[0].has_xy && ds->ports[0].x == 0.0 && ds->ports[0].y == 10.0);
    ENSURE(ds->ports[0].loc.line == 15);
    ENSURE(ds->ncomps == 2 && ds->nconnects == 2);
    ENSURE_STR(ds->connects[0].from, "P1");
    ENSURE_STR(ds->connects[0].to, "orif.P1");
    ENSURE(ds->connects[0].loc.line == 20);

    ENSURE(root->nconnects == 2);
    ENSURE_STR(root->connects[1].from, "load.P2");
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_read_memory(void)
{
    static const char text[] =
        "<model>\n"
        "  <plugin path=\"lib/x.so\"/>\n"
        "  <component type=\"signal.gain\" name=\"g\">\n"
        "    <param name=\"k\" value=\"a &amp; b &lt;c&gt; &#x41;&#10;\"/>\n"
        "  </component>\n"
        "</model>\n";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read_memory(reg, text, strlen(text), "dir/mem.xml", NULL, d, &m), d);
    ENSURE_STR(hl_model_name(m), "mem");
    ENSURE(hl_model_source(m) == NULL);
    /* relative to the current directory, not to the name's folder */
    ENSURE_STR(hl_model_plugin(m, 0)->path, "lib/x.so");
    const hl_def_comp *g = hl_model_root_c(m)->comps[0];
    ENSURE_STR(g->loc.file, "dir/mem.xml");
    ENSURE(g->loc.line == 3);
    /* predefined entities and character references are plain text, not entities */
    ENSURE_STR(g->params[0].value, "a & b <c> A\n");
    hl_model_destroy(m);

    /* NULL name: "<memory>" in messages, "model"-like default name from it */
    static const char broken[] = "<model><component type=\"hydraulic.tank\"/></model>";
    ENSURE(hl_netlist_read_memory(reg, broken, strlen(broken), NULL, NULL, d, &m) ==
           HL_ERR_PARSE);
    ENSURE(m == NULL);
    ENSURE(nl_find(d, HL_ERR_PARSE, "<memory>", 1, "needs a 'name' attribute") != NULL);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* The message list may be NULL: the read still succeeds or fails the same way. */
static int test_read_null_diag(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read(reg, NL_MODEL("sub_main.xml"), NULL, NULL, &m), d);
    ENSURE(m && hl_model_root_c(m)->ncomps == 3);
    hl_model_destroy(m);
    ENSURE(hl_netlist_read(reg, NL_MODEL("bad_many.xml"), NULL, NULL, &m) == HL_ERR_RANGE);
    ENSURE(m == NULL);
    ENSURE(hl_netlist_read(reg, NL_MODEL("billion_laughs.xml"), NULL, NULL, &m) ==
           HL_ERR_PARSE);
    ENSURE(hl_diag_count(d) == 0);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_read_doctype_plain(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    ENSURE_OK(read_with(NL_MODEL("doctype_plain.xml"), d, &reg, &m), d);
    ENSURE(hl_model_root_c(m)->ncomps == 1);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* ------------------------------------------------------------------------ errors ---- */

static int test_err_malformed(void)
{
    /* libxml2 reports the mismatched end tag on line 6 */
    return expect_error(NL_MODEL("bad_malformed.xml"), HL_ERR_PARSE, 6, "malformed XML");
}

static int test_err_unknown_element(void)
{
    const char *f = NL_MODEL("bad_unknown_element.xml");
    int bad = expect_error(f, HL_ERR_PARSE, 4, "unknown element <componnet>");
    bad |= expect_error(f, HL_ERR_PARSE, 4, "did you mean <component>?");
    bad |= expect_error(f, HL_ERR_PARSE, 6, "unknown element <parm> in <component>");
    bad |= expect_error(f, HL_ERR_PARSE, 6, "did you mean <param>?");
    return bad;
}

static int test_err_unknown_attribute(void)
{
    const char *f = NL_MODEL("bad_unknown_attribute.xml");
    int bad = expect_error(f, HL_ERR_PARSE, 3,
                           "unknown attribute 'colour' on <component>; allowed: type, name, x, y");
    bad |= expect_error(f, HL_ERR_PARSE, 4, "unknown attribute 'lable' on <connect>");
    bad |= expect_error(f, HL_ERR_PARSE, 5, "unknown attribute 'vars' on <log>; did you mean 'var'?");
    return bad;
}

static int test_err_missing_attribute(void)
{
    const char *f = NL_MODEL("bad_missing_attribute.xml");
    int bad = expect_error(f, HL_ERR_PARSE, 3, "<component> needs a 'type' attribute");
    bad |= expect_error(f, HL_ERR_PARSE, 5, "<connect> needs a 'to' attribute");
    bad |= expect_error(f, HL_ERR_PARSE, 7, "<parameter> needs a 'value' attribute");
    return bad;
}

static int test_err_unknown_type(void)
{
    return expect_error(NL_MODEL("bad_unknown_type.xml"), HL_ERR_UNKNOWN_TYPE, 4,
                        "did you mean 'hydraulic.volume'?");
}

static int test_err_unknown_param(void)
{
    const char *f = NL_MODEL("bad_unknown_param.xml");
    int bad = expect_error(f, HL_ERR_UNKNOWN_NAME, 5, "no parameter 'Vol'");
    /* the message names the component */
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    read_with(f, d, &reg, &m);
    const hl_msg *msg = nl_find(d, HL_ERR_UNKNOWN_NAME, f, 5, NULL);
    ENSURE(msg && msg->component && strcmp(msg->component, "vol") == 0);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static int test_err_unknown_start_port(void)
{
    return expect_error(NL_MODEL("bad_unknown_start_port.xml"), HL_ERR_UNKNOWN_NAME, 5,
                        "no port 'P3'");
}

static int test_err_duplicate_name(void)
{
    return expect_error(NL_MODEL("bad_duplicate_name.xml"), HL_ERR_DUPLICATE, 5,
                        "duplicate name 'vol'");
}

static int test_err_bad_version(void)
{
    return expect_error(NL_MODEL("bad_version.xml"), HL_ERR_PARSE, 2,
                        "unsupported netlist version '2'");
}

static int test_err_sim_number(void)
{
    const char *f = NL_MODEL("bad_sim_number.xml");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    hl_status s = read_with(f, d, &reg, &m);
    ENSURE(s != HL_OK && m == NULL);
    /* stop="three seconds" (the unit system's message, pointing at the attribute) and
     * samples="1.5", both on line 3 */
    const hl_msg *stop = nl_find(d, HL_OK, f, 3, NULL);
    ENSURE(stop != NULL);
    ENSURE(stop->variable && strcmp(stop->variable, "stop") == 0);
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 3, "'samples' of <simulation> must be a whole number"));
    ENSURE(nl_formatted_at(d, f, 3));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);

    /* a time with a pressure unit; samples below 2 */
    f = NL_MODEL("bad_sim_unit.xml");
    int bad = expect_error(f, HL_ERR_UNIT, 4, "expected a quantity in 's'");
    d = hl_diag_create();
    ENSURE(read_with(f, d, &reg, &m) == HL_ERR_UNIT);
    ENSURE(nl_find(d, HL_ERR_RANGE, f, 4, "samples must be at least 2") != NULL);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static int test_err_missing_subsystem_file(void)
{
    return expect_error(NL_MODEL("bad_missing_subfile.xml"), HL_ERR_IO, 4,
                        "cannot read subsystem file 'sub/nowhere.xml' (looked for '" MODELS_DIR
                        "/sub/nowhere.xml'): No such file or directory");
}

static int test_err_self_include(void)
{
    int bad = expect_error(NL_MODEL("cycle_self.xml"), HL_ERR_PARSE, 5,
                           "includes itself: " MODELS_DIR "/cycle_self.xml -> " MODELS_DIR
                           "/cycle_self.xml");
    /* indirect: the message is at the <subsystem> of sub/cycle_b.xml that closes the
     * circle and lists the chain */
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    ENSURE(read_with(NL_MODEL("cycle_a.xml"), d, &reg, &m) == HL_ERR_PARSE);
    ENSURE(nl_find(d, HL_ERR_PARSE, NL_MODEL("sub/cycle_b.xml"), 4,
                   "includes itself: " MODELS_DIR "/cycle_a.xml -> " MODELS_DIR
                   "/sub/cycle_b.xml -> " MODELS_DIR "/cycle_a.xml"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static int test_err_many(void)
{
    const char *f = NL_MODEL("bad_many.xml");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    hl_status s = read_with(f, d, &reg, &m);
    ENSURE(m == NULL);
    /* the status is that of the first problem (line 4) */
    ENSURE(s == HL_ERR_RANGE);
    ENSURE(nl_find(d, HL_ERR_RANGE, f, 4, "stop (-1 s) must be after start (0 s)"));
    ENSURE(nl_find(d, HL_ERR_RANGE, f, 4, "time step must be positive"));
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 5, "unknown attribute 'size'"));
    ENSURE(nl_find(d, HL_ERR_UNKNOWN_TYPE, f, 6, "hydraulic.volum"));
    ENSURE(nl_find(d, HL_ERR_UNKNOWN_NAME, f, 8, "no parameter 'Vol'"));
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 9, "unexpected text 'some text' in <component>"));
    /* the component of line 5 was built despite its unknown attribute */
    ENSURE(nl_find(d, HL_ERR_DUPLICATE, f, 11, "duplicate name 'tank'"));
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 12, "unknown element <wire>"));
    /* line 14, <param> in the inline subsystem, is an override (its name is checked at
     * initialise) */
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 15, "<log> is not allowed in <subsystem>"));
    ENSURE(nl_find(d, HL_ERR_PARSE, f, 17, "has 'x' without 'y'"));
    ENSURE(hl_diag_errors(d) == 10);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* Memory-read problems that have no file of their own: each text, the status and line
 * its message must have, and a piece of the message. */
static int test_err_misc(void)
{
    static const struct {
        const char *text;
        hl_status st;
        int line;
        const char *needle;
    } cases[] = {
        {"<netlist/>", HL_ERR_PARSE, 1, "the root element of a netlist is <model>"},
        {"<model>\n<x:component xmlns:x=\"urn:x\" type=\"a\" name=\"b\"/></model>",
         HL_ERR_PARSE, 2, "netlist elements have no namespace"},
        {"<model>\n<simulation/>\n<simulation/></model>", HL_ERR_DUPLICATE, 3,
         "a second <simulation>"},
        {"<model>\n<component type=\"hydraulic.tank\" name=\"\"/></model>", HL_ERR_PARSE, 2,
         "attribute 'name' of <component> is empty"},
        {"<model>\n<component type=\"hydraulic.tank\" name=\"t\">\n<param name=\"p\" "
         "value=\"1\"/>\n<param name=\"p\" value=\"2\"/></component></model>",
         HL_ERR_DUPLICATE, 4, "parameter 'p' of 't' is set twice (first at line 3)"},
        {"<model>\n<component type=\"hydraulic.tank\" name=\"t\">\n<start port=\"P1\" "
         "var=\"p\" value=\"1\"/>\n<start port=\"P1\" var=\"p\" value=\"2\"/></component>"
         "</model>",
         HL_ERR_DUPLICATE, 4, "start value P1.p of 't' is set twice"},
        {"<model>\n<component type=\"hydraulic.tank\" name=\"t\" x=\"1\" y=\"one\"/></model>",
         HL_ERR_PARSE, 2, "'y' of <component> must be a number"},
        {"<model>\n<subsystem name=\"s\" file=\"x.xml\">\n<component type=\"hydraulic.tank\" "
         "name=\"t\"/></subsystem></model>",
         HL_ERR_PARSE, 3, "a subsystem read from a file takes only <param> overrides"},
        {"<model>\n<parameters>\n<param name=\"a\" value=\"1\"/></parameters></model>",
         HL_ERR_PARSE, 3, "<param> is not allowed in <parameters>"},
        {"<model>\n<log var=\"a\">\n<log var=\"b\"/></log></model>", HL_ERR_PARSE, 3,
         "<log> takes no child elements"},
        {"<model name=\"\"/>", HL_ERR_PARSE, 1, "attribute 'name' of <model> is empty"},
        {"<model>\n<simulation samples=\"99999999999999999999999\"/></model>", HL_ERR_PARSE, 2,
         "must be a whole number"},
        {"<model>\n<simulation start=\"2\" stop=\"3\" log_start=\"1\"/></model>", HL_ERR_RANGE,
         2, "log_start (1 s) must lie between start (2 s) and stop (3 s)"},
        {"<model>\n<subsystem name=\"s\" step=\"-1 ms\"/></model>", HL_ERR_RANGE, 2,
         "the subsystem's time step must be positive"},
        {"<model>\n<subsystem name=\"s\" file=\"\"/></model>", HL_ERR_PARSE, 2,
         "attribute 'file' of <subsystem> is empty"},
    };
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    int bad = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hl_diag_clear(d);
        hl_model *m = NULL;
        hl_status s = hl_netlist_read_memory(reg, cases[i].text, strlen(cases[i].text),
                                             "case.xml", NULL, d, &m);
        if (s != cases[i].st || m ||
            !nl_find(d, cases[i].st, "case.xml", cases[i].line, cases[i].needle)) {
            fprintf(stderr, "case %zu: got %s, expected %s at line %d with '%s'\n", i,
                    hl_status_name(s), hl_status_name(cases[i].st), cases[i].line,
                    cases[i].needle);
            tk_print_diag(d);
            hl_model_destroy(m);
            bad = 1;
        }
    }
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static const tk_test tests[] = {
    {"read_basic", test_read_basic},
    {"read_subsystems", test_read_subsystems},
    {"read_memory", test_read_memory},
    {"read_null_diag", test_read_null_diag},
    {"read_doctype_plain", test_read_doctype_plain},
    {"err_malformed", test_err_malformed},
    {"err_unknown_element", test_err_unknown_element},
    {"err_unknown_attribute", test_err_unknown_attribute},
    {"err_missing_attribute", test_err_missing_attribute},
    {"err_unknown_type", test_err_unknown_type},
    {"err_unknown_param", test_err_unknown_param},
    {"err_unknown_start_port", test_err_unknown_start_port},
    {"err_duplicate_name", test_err_duplicate_name},
    {"err_bad_version", test_err_bad_version},
    {"err_sim_number", test_err_sim_number},
    {"err_missing_subsystem_file", test_err_missing_subsystem_file},
    {"err_self_include", test_err_self_include},
    {"err_many", test_err_many},
    {"err_misc", test_err_misc},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
