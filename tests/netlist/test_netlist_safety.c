/* hoplite tests — the netlist reader on hostile and broken input: entities (billion
 * laughs, external entities, external DTDs), limits (file size, attribute length, depth,
 * element and component counts, subsystem nesting), truncated, binary, empty, missing and
 * non-regular files; and that libxml2 never writes to stderr. Every failure must carry
 * the file and the line. Generated inputs go to a private temporary folder.
 */
#include <time.h>

#include "nl_support.h"

/* Read path with the test registry and the given limits (NULL: defaults). */
static hl_status read_limited(const char *path, const hl_netlist_limits *lim, hl_diag *d,
                              hl_model **m)
{
    hl_registry *reg = nl_test_registry(d);
    if (!reg)
        return HL_ERR_INTERNAL;
    hl_status s = hl_netlist_read(reg, path, lim, d, m);
    if (*m) {
        hl_model_destroy(*m);
        *m = (hl_model *)reg; /* non-NULL marker: it was read; never dereferenced */
    }
    hl_registry_destroy(reg);
    return s;
}

/* Expect failure with st and a message at file:line containing needle. */
static int expect(const char *path, const hl_netlist_limits *lim, hl_status st, int line,
                  const char *needle)
{
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    hl_status s = read_limited(path, lim, d, &m);
    int bad = 0;
    if (s != st || m != NULL || !nl_find(d, st, path, line, needle) ||
        (line > 0 && !nl_formatted_at(d, path, line))) {
        fprintf(stderr, "reading %s: got %s, expected %s at line %d with '%s'\n", path,
                hl_status_name(s), hl_status_name(st), line, needle);
        tk_print_diag(d);
        bad = 1;
    }
    hl_diag_destroy(d);
    return bad;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int test_billion_laughs(void)
{
    double t0 = now_s();
    /* stopped at the first <!ENTITY>, line 3: nothing is expanded */
    int bad = expect(NL_MODEL("billion_laughs.xml"), NULL, HL_ERR_PARSE, 3,
                     "entities are not allowed");
    double dt = now_s() - t0;
    fprintf(stderr, "billion laughs rejected in %.3f ms\n", 1e3 * dt);
    ENSURE(dt < 1.0);
    return bad;
}

static int test_external_entity(void)
{
    const char *f = NL_MODEL("xxe.xml");
    int bad = expect(f, NULL, HL_ERR_PARSE, 4, "entities are not allowed");
    /* nothing of /etc/passwd reaches any message */
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    read_limited(f, NULL, d, &m);
    ENSURE(m == NULL);
    for (size_t i = 0; i < hl_diag_count(d); i++)
        ENSURE(strstr(hl_diag_get(d, i)->text, "root:") == NULL);
    hl_diag_destroy(d);
    return bad;
}

static int test_external_dtd(void)
{
    return expect(NL_MODEL("external_dtd.xml"), NULL, HL_ERR_PARSE, 2,
                  "external DTDs are not allowed");
}

/* An entity reference without any declaration is a well-formedness error. */
static int test_undeclared_entity(void)
{
    static const char text[] = "<model>\n<component type=\"&x;\" name=\"a\"/></model>";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE(hl_netlist_read_memory(reg, text, strlen(text), "ent.xml", NULL, d, &m) ==
           HL_ERR_PARSE);
    ENSURE(m == NULL);
    ENSURE(nl_find(d, HL_ERR_PARSE, "ent.xml", 2, "Entity 'x' not defined"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_huge_attribute(void)
{
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/huge_attr.xml", dir);
    /* a 100 KiB value (default limit 64 KiB) on line 3 */
    size_t n = (size_t)100 << 10;
    char *text = malloc(n + 256);
    ENSURE(text != NULL);
    int k = snprintf(text, 256, "<model>\n<parameters>\n<parameter name=\"p\" value=\"");
    memset(text + k, '7', n);
    strcpy(text + (size_t)k + n, "\"/>\n</parameters>\n</model>\n");
    ENSURE(nl_write_file(path, text, strlen(text)));
    int bad = expect(path, NULL, HL_ERR_LIMIT, 3, "attribute 'value' is 102400 bytes long");
    /* the same under a raised limit reads */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_attr_bytes = (size_t)128 << 10;
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    ENSURE_OK(read_limited(path, &lim, d, &m), d);
    ENSURE(m != NULL);
    hl_diag_destroy(d);
    free(text);
    unlink(path);
    rmdir(dir);
    return bad;
}

/* n nested inline subsystems, one a line, starting on line 2 (depth 2). */
static char *nested(int n)
{
    char *t = malloc((size_t)n * 48 + 64);
    if (!t)
        return NULL;
    char *w = t;
    w += sprintf(w, "<model>\n");
    for (int i = 0; i < n; i++)
        w += sprintf(w, "<subsystem name=\"s%d\">\n", i);
    for (int i = 0; i < n; i++)
        w += sprintf(w, "</subsystem>");
    sprintf(w, "</model>\n");
    return t;
}

static int test_deep_nesting(void)
{
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/deep.xml", dir);
    int bad = 0;
    /* 100 levels: the 65th element (limit 64) is on line 65 */
    char *t = nested(99);
    ENSURE(t && nl_write_file(path, t, strlen(t)));
    free(t);
    bad |= expect(path, NULL, HL_ERR_LIMIT, 65, "nested deeper than the limit of 64 levels");
    /* 100000 levels: stopped at the same place, long before libxml2's own limit */
    t = nested(100000);
    ENSURE(t && nl_write_file(path, t, strlen(t)));
    free(t);
    double t0 = now_s();
    bad |= expect(path, NULL, HL_ERR_LIMIT, 65, "nested deeper than the limit");
    fprintf(stderr, "100000 levels rejected in %.3f ms\n", 1e3 * (now_s() - t0));
    /* 20 levels pass the default and fail a limit of 10 */
    t = nested(19);
    ENSURE(t && nl_write_file(path, t, strlen(t)));
    free(t);
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    ENSURE_OK(read_limited(path, NULL, d, &m), d);
    hl_diag_destroy(d);
    hl_netlist_limits lim = {0};
    lim.max_depth = 10;
    bad |= expect(path, &lim, HL_ERR_LIMIT, 11, "deeper than the limit of 10 levels");
    unlink(path);
    rmdir(dir);
    return bad;
}

static int test_truncated(void)
{
    return expect(NL_MODEL("truncated.xml"), NULL, HL_ERR_PARSE, 4, "malformed XML");
}

static int test_binary(void)
{
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/binary.xml", dir);
    unsigned char bytes[1024];
    unsigned x = 12345u;
    for (size_t i = 0; i < sizeof bytes; i++) {
        x = x * 1103515245u + 12345u; /* a fixed pseudo-random byte stream */
        bytes[i] = (unsigned char)(x >> 16);
    }
    bytes[0] = 0x7f; /* not '<' */
    bytes[1] = 0x00;
    ENSURE(nl_write_file(path, bytes, sizeof bytes));
    int bad = expect(path, NULL, HL_ERR_PARSE, 1, "malformed XML");
    unlink(path);
    rmdir(dir);
    return bad;
}

static int test_empty(void)
{
    return expect(NL_MODEL("empty.xml"), NULL, HL_ERR_PARSE, 1, "the file is empty");
}

static int test_missing_file(void)
{
    const char *f = NL_MODEL("no_such_model.xml");
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    ENSURE(read_limited(f, NULL, d, &m) == HL_ERR_IO);
    ENSURE(m == NULL);
    /* no line for a file that could not be opened: "file: error: ..." */
    ENSURE(nl_find(d, HL_ERR_IO, f, 0, "No such file or directory"));
    char want[600];
    snprintf(want, sizeof want, "%s: error: cannot open netlist", f);
    ENSURE(tk_diag_has(d, want));
    hl_diag_destroy(d);
    return 0;
}

static int test_not_regular(void)
{
    int bad = expect(MODELS_DIR, NULL, HL_ERR_IO, 0, "not a regular file");
    /* a character device is refused at once instead of being read forever */
    double t0 = now_s();
    bad |= expect("/dev/zero", NULL, HL_ERR_IO, 0, "not a regular file");
    ENSURE(now_s() - t0 < 1.0);
    return bad;
}

static int test_file_size_limit(void)
{
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_file_bytes = 200;
    int bad = expect(NL_MODEL("basic.xml"), &lim, HL_ERR_LIMIT, 0,
                     "more than the limit of 200 bytes (max_file_bytes)");
    /* a subsystem file over the limit: reported at the <subsystem> naming it */
    static const char text[] = "<model>\n<subsystem name=\"s\" file=\"" MODELS_DIR
                               "/basic.xml\"/>\n</model>";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE(hl_netlist_read_memory(reg, text, strlen(text), "top.xml", &lim, d, &m) ==
           HL_ERR_LIMIT);
    ENSURE(nl_find(d, HL_ERR_LIMIT, "top.xml", 2, "subsystem file"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static int test_component_limit(void)
{
    /* basic.xml has 4 components; with a limit of 3 the 4th (line 23) is refused */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_components = 3;
    int bad = expect(NL_MODEL("basic.xml"), &lim, HL_ERR_LIMIT, 23,
                     "more than the limit of 3 components and subsystems");
    lim.max_components = 4;
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    ENSURE_OK(read_limited(NL_MODEL("basic.xml"), &lim, d, &m), d);
    hl_diag_destroy(d);
    /* subsystem files count too: supply, load, [load.xml: orif, vol, [deeper.xml: v]],
     * drain, drain.orif, drain.tank; the 8th (line 19) is one too many */
    lim.max_components = 7;
    bad |= expect(NL_MODEL("sub_main.xml"), &lim, HL_ERR_LIMIT, 19, "components and subsystems");
    return bad;
}

/* Files s0 .. s30 in dir, each naming the next twice (s30: one gain): s0 stands for 2^30
 * instances in 31 files of some 150 bytes. The files are named once more by top.xml, after
 * `before` gains of its own, as s<first>. */
static int write_bomb(const char *dir, int first, int before)
{
    char path[512], text[512];
    for (int i = 0; i <= 30; i++) {
        if (i < 30)
            snprintf(text, sizeof text,
                     "<model>\n<subsystem name=\"a\" file=\"s%d.xml\"/>\n"
                     "<subsystem name=\"b\" file=\"s%d.xml\"/>\n</model>\n",
                     i + 1, i + 1);
        else
            snprintf(text, sizeof text, "<model><component type=\"signal.gain\" name=\"k\"/>"
                                        "</model>\n");
        snprintf(path, sizeof path, "%s/s%d.xml", dir, i);
        if (!nl_write_file(path, text, strlen(text)))
            return 0;
    }
    size_t k = (size_t)snprintf(text, sizeof text, "<model>\n");
    for (int i = 0; i < before; i++)
        k += (size_t)snprintf(text + k, sizeof text - k,
                              "<component type=\"signal.gain\" name=\"g%d\"/>\n", i);
    snprintf(text + k, sizeof text - k, "<subsystem name=\"s\" file=\"s%d.xml\"/>\n</model>\n",
             first);
    snprintf(path, sizeof path, "%s/top.xml", dir);
    return nl_write_file(path, text, strlen(text));
}

/* Instances are counted as the files are expanded: a file that would pass the component
 * limit is refused before one of its instances is made, naming the file and the limit. */
static int test_include_bomb(void)
{
    char dir[256], top[512], s0[512], s1[512], s25[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(top, sizeof top, "%s/top.xml", dir);
    snprintf(s0, sizeof s0, "%s/s0.xml", dir);
    snprintf(s1, sizeof s1, "%s/s1.xml", dir);
    snprintf(s25, sizeof s25, "%s/s25.xml", dir);
    ENSURE(write_bomb(dir, 25, 10));
    double t0 = now_s();
    char want[1024];
    /* s0's first <subsystem> (line 2) names s1: 2^29 instances, refused at once */
    snprintf(want, sizeof want,
             "subsystem file '%s' expands to more than the limit of 1000000 components and "
             "subsystems (max_components)",
             s1);
    int bad = expect(s0, NULL, HL_ERR_LIMIT, 2, want);
    double dt = now_s() - t0;
    fprintf(stderr, "2^30 instances in 31 files refused in %.3f ms\n", 1e3 * dt);
    /* before: refused at the limit after 12.6 s and 500 MB (the 10^6 instances made) */
    ENSURE(dt < 2.0);
    /* s25 stands for 94 instances; with top's 10 gains and the item itself, 105 > 100 */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_components = 100;
    snprintf(want, sizeof want,
             "subsystem file '%s' expands to 94 components and subsystems, which with the 11 "
             "before it are more than the limit of 100 (max_components)",
             s25);
    bad |= expect(top, &lim, HL_ERR_LIMIT, 12, want);
    /* within the limit the same files read, each instance made */
    lim.max_components = 105;
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg);
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read(reg, top, &lim, d, &m), d);
    const hl_def_system *s = hl_model_root_c(m)->comps[10]->sub;
    ENSURE(s && s->ncomps == 2 && s->comps[0]->sub && s->comps[0]->sub->ncomps == 2);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    for (int i = 0; i <= 30; i++) {
        snprintf(s0, sizeof s0, "%s/s%d.xml", dir, i);
        unlink(s0);
    }
    unlink(top);
    rmdir(dir);
    return bad;
}

static int test_element_limit(void)
{
    /* basic.xml's 12th element is the <param> of line 18 */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_elements = 11;
    return expect(NL_MODEL("basic.xml"), &lim, HL_ERR_LIMIT, 18,
                  "more than the limit of 11 elements");
}

static int test_subsystem_depth_limit(void)
{
    /* sub_main.xml -> sub/load.xml (depth 1) -> sub/deeper.xml (depth 2) */
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_subsystem_depth = 1;
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    ENSURE(read_limited(NL_MODEL("sub_main.xml"), &lim, d, &m) == HL_ERR_LIMIT);
    ENSURE(m == NULL);
    /* at the <subsystem> of sub/load.xml that names deeper.xml */
    ENSURE(nl_find(d, HL_ERR_LIMIT, NL_MODEL("sub/load.xml"), 17,
                   "nested deeper than the limit of 1 (max_subsystem_depth) at '" MODELS_DIR
                   "/sub/deeper.xml'"));
    ENSURE(nl_formatted_at(d, NL_MODEL("sub/load.xml"), 17));
    ENSURE(hl_diag_errors(d) == 1);
    hl_diag_destroy(d);
    lim.max_subsystem_depth = 2;
    d = hl_diag_create();
    ENSURE_OK(read_limited(NL_MODEL("sub_main.xml"), &lim, d, &m), d);
    hl_diag_destroy(d);
    return 0;
}

/* A file of 5000 unknown elements gives at most 1000 messages and a last one saying so. */
static int test_problem_cap(void)
{
    size_t n = 5000;
    char *t = malloc(n * 16 + 32);
    ENSURE(t != NULL);
    char *w = t + sprintf(t, "<model>\n");
    for (size_t i = 0; i < n; i++)
        w += sprintf(w, "<bogus/>\n");
    sprintf(w, "</model>\n");
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    ENSURE(hl_netlist_read_memory(reg, t, strlen(t), "bogus.xml", NULL, d, &m) == HL_ERR_PARSE);
    ENSURE(m == NULL);
    fprintf(stderr, "%zu messages for %zu bad elements\n", hl_diag_count(d), n);
    ENSURE(hl_diag_count(d) == 1001);
    ENSURE(nl_find(d, HL_ERR_PARSE, "bogus.xml", 1000, "unknown element <bogus>"));
    ENSURE(nl_find(d, HL_ERR_PARSE, "bogus.xml", 1002, "stopped reading after 1000 problems"));
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    free(t);
    return 0;
}

/* libxml2 must not print: run the bad inputs with stderr sent to a file, which must stay
 * empty. */
static int test_no_stderr(void)
{
    char dir[256], path[512];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/stderr.txt", dir);
    fflush(stderr);
    int saved = dup(2);
    ENSURE(saved >= 0);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ENSURE(fd >= 0);
    dup2(fd, 2);
    close(fd);
    static const char *const files[] = {"bad_malformed.xml", "billion_laughs.xml", "xxe.xml",
                                        "external_dtd.xml",  "truncated.xml",      "empty.xml",
                                        "bad_many.xml",      NULL};
    size_t messages = 0;
    for (size_t i = 0; files[i]; i++) {
        char f[600];
        snprintf(f, sizeof f, "%s/%s", MODELS_DIR, files[i]);
        hl_diag *d = hl_diag_create();
        hl_model *m = NULL;
        read_limited(f, NULL, d, &m);
        messages += hl_diag_count(d);
        hl_diag_destroy(d);
    }
    static const char junk[] = "<model><a b='1' b='2'/><![CDATA[x]]></c>\x01&#0;</model>";
    hl_diag *d = hl_diag_create();
    hl_registry *reg = nl_test_registry(d);
    hl_model *m = NULL;
    hl_netlist_read_memory(reg, junk, sizeof junk - 1, "junk.xml", NULL, d, &m);
    messages += hl_diag_count(d);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    size_t len = 0;
    char *out = nl_read_file(path, &len);
    ENSURE(out != NULL);
    if (len > 0)
        fprintf(stderr, "stderr got: %s\n", out);
    free(out);
    unlink(path);
    rmdir(dir);
    fprintf(stderr, "%zu messages recorded, 0 bytes printed\n", messages);
    ENSURE(len == 0);
    ENSURE(messages >= 8);
    return 0;
}

static const tk_test tests[] = {
    {"billion_laughs", test_billion_laughs},
    {"external_entity", test_external_entity},
    {"external_dtd", test_external_dtd},
    {"undeclared_entity", test_undeclared_entity},
    {"huge_attribute", test_huge_attribute},
    {"deep_nesting", test_deep_nesting},
    {"truncated", test_truncated},
    {"binary", test_binary},
    {"empty", test_empty},
    {"missing_file", test_missing_file},
    {"not_regular", test_not_regular},
    {"file_size_limit", test_file_size_limit},
    {"component_limit", test_component_limit},
    {"include_bomb", test_include_bomb},
    {"element_limit", test_element_limit},
    {"subsystem_depth_limit", test_subsystem_depth_limit},
    {"problem_cap", test_problem_cap},
    {"no_stderr", test_no_stderr},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
