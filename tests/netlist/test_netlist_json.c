/* hoplite tests — the model and registry documents in JSON (hoplite/netlist_json.h), which
 * hoplite studio serves to its page and builds the models it checks, runs and saves from.
 *
 * json_roundtrip: models/full.xml (every element; a file and an inline subsystem) read,
 * turned into a document and back gives the same definition tree (dc_compare_models), the
 * same netlist text from the writer (the file subsystem still written as a reference) and
 * the same results (hl_results_hash). json_edited: a file subsystem the document marks
 * edited is written inline. json_errors: documents that are not ones, and bad members,
 * are refused with the item they concern. json_registry: every type of the library is in
 * the registry document with its ports and parameters.
 */
#include <hoplite/library.h>
#include <hoplite/netlist_json.h>

#include <cjson/cJSON.h>

#include "def_compare.h"
#include "nl_support.h"

static hl_registry *library_registry(hl_diag *d)
{
    hl_registry *r = hl_registry_create(d);
    if (r && hl_library_register(r, d) != HL_OK) {
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

static int test_json_roundtrip(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    hl_model *m1 = NULL, *m2 = NULL;
    ENSURE_OK(hl_netlist_read(reg, NL_MODEL("full.xml"), NULL, d, &m1), d);
    char *doc = NULL;
    size_t len = 0;
    ENSURE_OK(hl_model_to_json(m1, &doc, &len, d), d);
    ENSURE(len == strlen(doc));
    ENSURE_OK(hl_model_from_json(reg, doc, len, "doc", NULL, d, &m2), d);
    ENSURE(dc_compare_models(m1, m2) == 0);
    /* the document of the rebuilt model is the same document */
    char *doc2 = NULL;
    ENSURE_OK(hl_model_to_json(m2, &doc2, NULL, d), d);
    ENSURE(strcmp(doc, doc2) == 0);
    char *t1 = NULL, *t2 = NULL;
    ENSURE_OK(hl_netlist_write_memory(m1, &t1, NULL, d), d);
    ENSURE_OK(hl_netlist_write_memory(m2, &t2, NULL, d), d);
    ENSURE(strcmp(t1, t2) == 0);
    ENSURE(strstr(t2, "file=\"") != NULL); /* rt_load.xml still a reference */
    hl_run_opts opts = hl_run_opts_default();
    opts.threads = 1;
    ENSURE_OK(hl_model_init(m1, &opts), d);
    ENSURE_OK(hl_model_run(m1), d);
    ENSURE_OK(hl_model_init(m2, &opts), d);
    ENSURE_OK(hl_model_run(m2), d);
    ENSURE(hl_results_nsamples(m1) == 51);
    fprintf(stderr, "results hash %016llx (netlist) %016llx (document)\n",
            hl_results_hash(m1), hl_results_hash(m2));
    ENSURE(hl_results_hash(m1) == hl_results_hash(m2));
    free(doc);
    free(doc2);
    free(t1);
    free(t2);
    hl_model_destroy(m1);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static int test_json_edited(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    hl_model *m1 = NULL, *m2 = NULL;
    ENSURE_OK(hl_netlist_read(reg, NL_MODEL("full.xml"), NULL, d, &m1), d);
    char *doc = NULL;
    ENSURE_OK(hl_model_to_json(m1, &doc, NULL, d), d);
    cJSON *j = cJSON_Parse(doc);
    ENSURE(j != NULL);
    cJSON *items = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "system"), "items");
    cJSON *load = NULL, *e;
    cJSON_ArrayForEach(e, items)
    {
        if (strcmp(cJSON_GetObjectItem(e, "name")->valuestring, "load") == 0)
            load = cJSON_GetObjectItem(e, "system");
    }
    ENSURE(load && cJSON_IsFalse(cJSON_GetObjectItem(load, "edited")));
    cJSON_ReplaceItemInObject(load, "edited", cJSON_CreateTrue());
    char *doc2 = cJSON_PrintUnformatted(j);
    ENSURE_OK(hl_model_from_json(reg, doc2, strlen(doc2), "doc", NULL, d, &m2), d);
    char *t2 = NULL;
    ENSURE_OK(hl_netlist_write_memory(m2, &t2, NULL, d), d);
    ENSURE(strstr(t2, "<subsystem name=\"load\" file=") == NULL);
    ENSURE(strstr(t2, "<subsystem name=\"load\"") != NULL);
    free(t2);
    free(doc);
    free(doc2);
    cJSON_Delete(j);
    hl_model_destroy(m1);
    hl_model_destroy(m2);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* The document is refused with a message holding `needle`; nothing is built. */
static int refused(const hl_registry *reg, const char *text, hl_status want, const char *needle)
{
    hl_diag *d = hl_diag_create();
    hl_model *m = (hl_model *)1;
    hl_status s = hl_model_from_json(reg, text, strlen(text), "page", NULL, d, &m);
    int found = 0;
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char line[1024];
        hl_msg_format(hl_diag_get(d, i), line, sizeof line);
        fprintf(stderr, "  %s\n", line);
        found |= strstr(line, needle) != NULL;
    }
    hl_diag_destroy(d);
    if (s != want || m != NULL || !found) {
        fprintf(stderr, "FAIL: %s -> %s (wanted %s with '%s')\n", text, hl_status_name(s),
                hl_status_name(want), needle);
        return 1;
    }
    return 0;
}

#define DOC(sys) "{\"format\":\"hoplite-model\",\"version\":1,\"system\":" sys "}"

static int test_json_errors(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    int bad = 0;
    bad += refused(reg, "not json", HL_ERR_PARSE, "not a JSON object");
    bad += refused(reg, "{\"format\":\"other\",\"system\":{}}", HL_ERR_PARSE, "hoplite-model");
    bad += refused(reg, DOC("{\"items\":[{\"name\":\"v\",\"type\":\"hydraulic.nope\"}]}"),
                   HL_ERR_UNKNOWN_TYPE, "hydraulic.nope");
    bad += refused(reg, DOC("{\"items\":[{\"name\":\"v\",\"type\":\"hydraulic.volume\","
                            "\"params\":[{\"name\":\"VV\",\"value\":\"1 L\"}]}]}"),
                   HL_ERR_UNKNOWN_NAME, "VV");
    bad += refused(reg, DOC("{\"items\":[{\"name\":\"v\",\"type\":\"hydraulic.volume\"},"
                            "{\"name\":\"v\",\"type\":\"hydraulic.volume\"}]}"),
                   HL_ERR_DUPLICATE, "v");
    bad += refused(reg, DOC("{\"items\":[{\"name\":\"v\",\"type\":\"hydraulic.volume\","
                            "\"x\":\"left\",\"y\":1}]}"),
                   HL_ERR_PARSE, "wrong kind of value");
    bad += refused(reg, DOC("{\"items\":[{\"type\":\"hydraulic.volume\"}]}"), HL_ERR_PARSE,
                   "needs a string 'name'");
    bad += refused(reg, DOC("{\"items\":7}"), HL_ERR_PARSE, "wrong kind of value");
    bad += refused(reg, "{\"format\":\"hoplite-model\",\"simulation\":{\"samples\":1.5},"
                        "\"system\":{}}",
                   HL_ERR_PARSE, "whole number");
    hl_netlist_limits lim = hl_netlist_limits_default();
    lim.max_components = 1;
    hl_model *m = NULL;
    const char *two = DOC("{\"items\":[{\"name\":\"a\",\"type\":\"hydraulic.volume\"},"
                          "{\"name\":\"b\",\"type\":\"hydraulic.volume\"}]}");
    ENSURE(hl_model_from_json(reg, two, strlen(two), "page", &lim, d, &m) == HL_ERR_LIMIT);
    ENSURE(m == NULL);
    lim = hl_netlist_limits_default();
    lim.max_file_bytes = 10;
    ENSURE(hl_model_from_json(reg, two, strlen(two), "page", &lim, d, &m) == HL_ERR_LIMIT);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return bad;
}

static int test_json_registry(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    char *text = NULL;
    ENSURE_OK(hl_registry_to_json(reg, &text, NULL, d), d);
    cJSON *j = cJSON_Parse(text);
    ENSURE(j != NULL);
    cJSON *types = cJSON_GetObjectItem(j, "types");
    ENSURE((size_t)cJSON_GetArraySize(types) == hl_registry_count(reg));
    cJSON *e, *vol = NULL;
    cJSON_ArrayForEach(e, types)
    {
        if (strcmp(cJSON_GetObjectItem(e, "name")->valuestring, "hydraulic.volume") == 0)
            vol = e;
    }
    ENSURE(vol != NULL);
    ENSURE(strcmp(cJSON_GetObjectItem(vol, "kind")->valuestring, "C") == 0);
    const hl_type *t = hl_registry_find(reg, "hydraulic.volume");
    cJSON *ports = cJSON_GetObjectItem(vol, "ports"), *params = cJSON_GetObjectItem(vol, "params");
    ENSURE(cJSON_GetArraySize(ports) == t->nports && cJSON_GetArraySize(params) == t->nparams);
    cJSON *p0 = cJSON_GetArrayItem(params, 0);
    ENSURE(strcmp(cJSON_GetObjectItem(p0, "name")->valuestring, t->params[0].name) == 0);
    ENSURE(strcmp(cJSON_GetObjectItem(p0, "unit")->valuestring, t->params[0].unit) == 0);
    ENSURE(cJSON_GetObjectItem(p0, "default")->valuedouble == t->params[0].def);
    ENSURE(strcmp(cJSON_GetObjectItem(cJSON_GetArrayItem(ports, 0), "domain")->valuestring,
                  "hydraulic") == 0);
    ENSURE(cJSON_GetArraySize(cJSON_GetObjectItem(j, "domains")) == HL_DOMAIN_COUNT);
    cJSON_Delete(j);
    free(text);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"json_roundtrip", test_json_roundtrip},
    {"json_edited", test_json_edited},
    {"json_errors", test_json_errors},
    {"json_registry", test_json_registry},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
