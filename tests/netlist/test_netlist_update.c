/* hoplite tests — a model written over its own netlist file in place
 * (hl_netlist_write_over; docs/netlist.md, "Writing over a file"). The edits are made the
 * way hoplite studio makes them: the model document (netlist_json.h) changed and rebuilt.
 *
 * update_one_param: one parameter changed in examples/step-response/model.xml gives the
 * original text with that one attribute value replaced, byte for byte. update_edits: in a
 * file with comments, a processing instruction, tab indentation, unusual attribute order
 * and a time with a unit, a moved block, a removed component (with its connection and log),
 * an added component, connection, system parameter and start value, a removed
 * parameter and a turned block (rotate=): the file reads back as the edited model (dc_compare_models), every comment
 * and untouched line is still there, and the unit-spelled time is kept. update_fallback:
 * items reordered cannot be expressed element by element: the whole file is written by
 * the netlist writer instead (kept = 0), and reads as the model.
 */
#include <hoplite/library.h>
#include <hoplite/netlist_json.h>

#include <cjson/cJSON.h>

#include "def_compare.h"
#include "nl_support.h"

#ifndef EXAMPLES_DIR
#error "EXAMPLES_DIR must be defined by meson"
#endif

static hl_registry *library_registry(hl_diag *d)
{
    hl_registry *r = hl_registry_create(d);
    if (r && hl_library_register(r, d) != HL_OK) {
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

/* The item named `name` of the document's top system (NULL when none). */
static cJSON *doc_item(cJSON *doc, const char *name)
{
    cJSON *it;
    cJSON_ArrayForEach(it, cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "system"), "items"))
        if (strcmp(cJSON_GetObjectItem(it, "name")->valuestring, name) == 0)
            return it;
    return NULL;
}

static void set_param(cJSON *list, const char *name, const char *value)
{
    cJSON *p;
    cJSON_ArrayForEach(p, list)
        if (strcmp(cJSON_GetObjectItem(p, "name")->valuestring, name) == 0) {
            cJSON_ReplaceItemInObject(p, "value", cJSON_CreateString(value));
            return;
        }
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "name", name);
    cJSON_AddStringToObject(e, "value", value);
    cJSON_AddItemToArray(list, e);
}

/* Read path, let edit() change its document, rebuild and write it over path. */
static int edit_and_write(hl_registry *reg, const char *path, void (*edit)(cJSON *),
                          hl_model **edited, int *kept, hl_diag *d)
{
    hl_model *m = NULL;
    ENSURE_OK(hl_netlist_read(reg, path, NULL, d, &m), d);
    char *text = NULL;
    ENSURE_OK(hl_model_to_json(m, &text, NULL, d), d);
    hl_model_destroy(m);
    cJSON *doc = cJSON_Parse(text);
    free(text);
    ENSURE(doc != NULL);
    edit(doc);
    text = cJSON_PrintUnformatted(doc);
    cJSON_Delete(doc);
    ENSURE_OK(hl_model_from_json(reg, text, strlen(text), "doc", NULL, d, edited), d);
    free(text);
    ENSURE_OK(hl_netlist_write_over(*edited, path, NULL, d, kept), d);
    return 0;
}

static void edit_kc(cJSON *doc)
{
    cJSON *sys = cJSON_GetObjectItem(doc, "system");
    set_param(cJSON_GetObjectItem(doc_item(doc, "orifice"), "params"), "Kc", "2e-11");
    (void)sys;
}

static int test_update_one_param(void)
{
    char dir[512], path[600];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/model.xml", dir);
    size_t olen = 0;
    char *orig = nl_read_file(EXAMPLES_DIR "/step-response/model.xml", &olen);
    ENSURE(orig != NULL);
    ENSURE(nl_write_file(path, orig, olen));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL;
    int kept = 0;
    if (edit_and_write(reg, path, edit_kc, &m, &kept, d))
        return 1;
    ENSURE(kept == 1);
    /* the expected file: the original with that one value replaced */
    const char *from = "<param name=\"Kc\" value=\"kc\"/>";
    const char *to = "<param name=\"Kc\" value=\"2e-11\"/>";
    char *at = strstr(orig, from);
    ENSURE(at != NULL);
    size_t nlen = 0;
    char *now = nl_read_file(path, &nlen);
    ENSURE(now != NULL);
    size_t pre = (size_t)(at - orig);
    ENSURE(nlen == olen - strlen(from) + strlen(to));
    ENSURE(memcmp(now, orig, pre) == 0);
    ENSURE(memcmp(now + pre, to, strlen(to)) == 0);
    ENSURE(strcmp(now + pre + strlen(to), at + strlen(from)) == 0);
    free(now);
    free(orig);
    hl_model_destroy(m);
    unlink(path);
    rmdir(dir);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static const char edits_model[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<!-- header comment -->\n"
    "<model version=\"1\" name=\"edits\">\n"
    "\t<simulation stop=\"20 ms\" start=\"0\" step=\"1e-4\" samples=\"21\"/>\n"
    "\t<?tool keep-me?>\n"
    "\t<parameters>\n"
    "\t\t<parameter name=\"p_s\" value=\"100 bar\"/> <!-- supply -->\n"
    "\t\t<parameter name=\"unused\" value=\"1\"/>\n"
    "\t</parameters>\n"
    "\n"
    "\t<!-- the circuit -->\n"
    "\t<component name=\"supply\" type=\"hydraulic.pressure_source\" y=\"10\" x=\"1.50\">\n"
    "\t\t<param value=\"p_s\" name=\"p\"/>\n"
    "\t</component>\n"
    "\t<component type=\"hydraulic.laminar_orifice\" name=\"orifice\" x=\"100\" y=\"10\"/>\n"
    "\t<component type=\"hydraulic.volume_multiport\" name=\"chamber\" x=\"200\" y=\"10\"/>\n"
    "\t<component type=\"hydraulic.pressure_sensor\" name=\"gauge\" x=\"200\" y=\"0\"/>\n"
    "\t<connect from=\"supply.P1\" to=\"orifice.P1\"/>\n"
    "\t<connect from=\"orifice.P2\" to=\"chamber.P1\"/> <!-- into the chamber -->\n"
    "\t<connect from=\"gauge.P1\" to=\"chamber.P2\"/>\n"
    "\t<log var=\"gauge.out\"/>\n"
    "\t<log var=\"chamber.P1.p\"/>\n"
    "</model>\n"
    "<!-- trailing comment -->\n";

static void edit_many(cJSON *doc)
{
    cJSON *sys = cJSON_GetObjectItem(doc, "system");
    /* system parameters: one changed, one removed, one added */
    cJSON *params = cJSON_GetObjectItem(sys, "params");
    set_param(params, "p_s", "150 bar");
    cJSON_DeleteItemFromArray(params, 1);
    set_param(params, "v_c", "1 L");
    /* the orifice moved */
    cJSON *o = doc_item(doc, "orifice");
    cJSON_ReplaceItemInObject(o, "x", cJSON_CreateNumber(120));
    cJSON_AddNumberToObject(o, "rotate", 90);
    /* the gauge removed, with its connection and log */
    cJSON *items = cJSON_GetObjectItem(sys, "items");
    cJSON_DeleteItemFromArray(items, 3);
    cJSON_DeleteItemFromArray(cJSON_GetObjectItem(sys, "connects"), 2);
    cJSON_DeleteItemFromArray(cJSON_GetObjectItem(doc, "logs"), 0);
    /* the chamber gets a parameter and a start value */
    cJSON *ch = doc_item(doc, "chamber");
    set_param(cJSON_GetObjectItem(ch, "params"), "V", "v_c");
    cJSON *st = cJSON_CreateObject();
    cJSON_AddStringToObject(st, "port", "P1");
    cJSON_AddStringToObject(st, "var", "p");
    cJSON_AddStringToObject(st, "value", "1e5");
    cJSON_AddItemToArray(cJSON_GetObjectItem(ch, "starts"), st);
    /* a new sensor on the chamber's second port */
    cJSON *g = cJSON_CreateObject();
    cJSON_AddStringToObject(g, "name", "gauge_2");
    cJSON_AddStringToObject(g, "type", "hydraulic.pressure_sensor");
    cJSON_AddNumberToObject(g, "x", 250);
    cJSON_AddNumberToObject(g, "y", 0);
    cJSON_AddItemToObject(g, "params", cJSON_CreateArray());
    cJSON_AddItemToObject(g, "starts", cJSON_CreateArray());
    cJSON_AddItemToArray(items, g);
    cJSON *c = cJSON_CreateObject();
    cJSON_AddStringToObject(c, "from", "gauge_2.P1");
    cJSON_AddStringToObject(c, "to", "chamber.P2");
    cJSON_AddItemToArray(cJSON_GetObjectItem(sys, "connects"), c);
    cJSON_AddItemToArray(cJSON_GetObjectItem(doc, "logs"), cJSON_CreateString("gauge_2.out"));
}

static int test_update_edits(void)
{
    char dir[512], path[600];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/edits.xml", dir);
    ENSURE(nl_write_file(path, edits_model, strlen(edits_model)));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL, *back = NULL;
    int kept = 0;
    if (edit_and_write(reg, path, edit_many, &m, &kept, d))
        return 1;
    ENSURE(kept == 1);
    ENSURE_OK(hl_netlist_read(reg, path, NULL, d, &back), d);
    ENSURE(dc_compare_models(m, back) == 0);
    char *now = nl_read_file(path, NULL);
    ENSURE(now != NULL);
    fprintf(stderr, "%s", now);
    static const char *const still[] = {
        "<!-- header comment -->\n<model version=\"1\" name=\"edits\">\n",
        "\t<simulation stop=\"20 ms\" start=\"0\" step=\"1e-4\" samples=\"21\"/>\n",
        "\t<?tool keep-me?>\n",
        "\t\t<parameter name=\"p_s\" value=\"150 bar\"/> <!-- supply -->\n",
        "\n\n\t<!-- the circuit -->\n",
        "\t<component name=\"supply\" type=\"hydraulic.pressure_source\" y=\"10\" x=\"1.50\">\n"
        "\t\t<param value=\"p_s\" name=\"p\"/>\n\t</component>\n",
        "\t<component type=\"hydraulic.laminar_orifice\" name=\"orifice\" x=\"120\" y=\"10\" "
        "rotate=\"90\"/>\n",
        "\t<connect from=\"orifice.P2\" to=\"chamber.P1\"/> <!-- into the chamber -->\n",
        "\t<component type=\"hydraulic.pressure_sensor\" name=\"gauge_2\" x=\"250\" y=\"0\"/>\n",
        "\t<connect from=\"gauge_2.P1\" to=\"chamber.P2\"/>\n",
        "\t\t<param name=\"V\" value=\"v_c\"/>\n\t\t<start port=\"P1\" var=\"p\" value=\"1e5\"/>\n",
        "\t\t<parameter name=\"v_c\" value=\"1 L\"/>\n\t</parameters>\n",
        "\t<log var=\"chamber.P1.p\"/>\n\t<log var=\"gauge_2.out\"/>\n</model>\n"
        "<!-- trailing comment -->\n",
    };
    for (size_t i = 0; i < sizeof still / sizeof still[0]; i++) {
        if (!strstr(now, still[i]))
            fprintf(stderr, "missing: [%s]\n", still[i]);
        ENSURE(strstr(now, still[i]) != NULL);
    }
    ENSURE(strstr(now, "unused") == NULL);
    ENSURE(strstr(now, "\"gauge\"") == NULL && strstr(now, "gauge.out") == NULL);
    free(now);
    hl_model_destroy(m);
    hl_model_destroy(back);
    unlink(path);
    rmdir(dir);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

/* the last two items swapped */
static void edit_swap(cJSON *doc)
{
    cJSON *items = cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "system"), "items");
    cJSON_AddItemToArray(items, cJSON_DetachItemFromArray(items, cJSON_GetArraySize(items) - 2));
}

static int test_update_fallback(void)
{
    char dir[512], path[600];
    ENSURE(nl_tmpdir(dir, sizeof dir));
    snprintf(path, sizeof path, "%s/edits.xml", dir);
    ENSURE(nl_write_file(path, edits_model, strlen(edits_model)));
    hl_diag *d = hl_diag_create();
    hl_registry *reg = library_registry(d);
    ENSURE(reg != NULL);
    hl_model *m = NULL, *back = NULL;
    int kept = 1;
    if (edit_and_write(reg, path, edit_swap, &m, &kept, d))
        return 1;
    ENSURE(kept == 0);
    ENSURE_OK(hl_netlist_read(reg, path, NULL, d, &back), d);
    ENSURE(dc_compare_models(m, back) == 0);
    char *now = nl_read_file(path, NULL);
    ENSURE(now && strstr(now, "header comment") == NULL); /* the writer's whole file */
    free(now);
    hl_model_destroy(m);
    hl_model_destroy(back);
    unlink(path);
    rmdir(dir);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"update_one_param", test_update_one_param},
    {"update_edits", test_update_edits},
    {"update_fallback", test_update_fallback},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
