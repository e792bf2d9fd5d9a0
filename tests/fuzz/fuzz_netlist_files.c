/* Fuzz target: opening a netlist from a folder of files, as a command does (the file
 * reader, <subsystem file>, the trust of docs/robustness.md "Trust", the tables its
 * components read in their init).
 *
 * The input is written as m/model.xml in a scratch folder that also holds, beside it,
 * m/sub.xml (a subsystem file with a port and a signal.gain) and m/data.csv (a table whose
 * header row is the marker TABLE_MARKER), and, outside the model's tree, secret.csv (the
 * marker SECRET_MARKER). It is read with paths confined (hl_trust of all zeros, as a
 * command without --allow-paths) and checked (hl_model_check: every component's init).
 * Properties beyond "no crash, no leak, no sanitizer report": status and model agree, a
 * failure has a message, and no message quotes either file's content (a marker in a
 * message that the input itself does not contain): neither the table read in the tree
 * nor the file outside it, which must not even be read. Plug-ins are not loaded (the input
 * could name any library).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fuzz_common.h"
#include <hoplite/netlist.h>

#define TABLE_MARKER "TableMarker_q7x"
#define SECRET_MARKER "SecretMarker_k3z"

static char dir[512], model_dir[600], model[700], sub[700], table[700], secret[700];

static void cleanup(void)
{
    unlink(model);
    unlink(sub);
    unlink(table);
    unlink(secret);
    rmdir(model_dir);
    rmdir(dir);
}

static void put(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0)
        fz_fail("cannot write a scratch file", NULL);
}

static void setup(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hoplite-fuzz-files.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir))
        fz_fail("cannot make the scratch folder", NULL);
    snprintf(model_dir, sizeof model_dir, "%s/m", dir);
    if (mkdir(model_dir, 0700) != 0)
        fz_fail("cannot make the model folder", NULL);
    snprintf(model, sizeof model, "%s/model.xml", model_dir);
    snprintf(sub, sizeof sub, "%s/sub.xml", model_dir);
    snprintf(table, sizeof table, "%s/data.csv", model_dir);
    snprintf(secret, sizeof secret, "%s/secret.csv", dir);
    atexit(cleanup);
    static const char sub_text[] = "<model name=\"sub\" version=\"1\">\n"
                                   "  <port name=\"u\"/>\n  <port name=\"y\"/>\n"
                                   "  <component type=\"signal.gain\" name=\"g\"/>\n"
                                   "  <connect from=\"u\" to=\"g.in\"/>\n"
                                   "  <connect from=\"g.out\" to=\"y\"/>\n</model>\n";
    static const char table_text[] = TABLE_MARKER ",x" TABLE_MARKER "\n"
                                     "0,1\n1," TABLE_MARKER "\n";
    static const char secret_text[] = SECRET_MARKER "\n0," SECRET_MARKER "\n";
    put(sub, sub_text, sizeof sub_text - 1);
    put(table, table_text, sizeof table_text - 1);
    put(secret, secret_text, sizeof secret_text - 1);
}

static int contains(const uint8_t *data, size_t size, const char *s)
{
    size_t n = strlen(s);
    for (size_t i = 0; i + n <= size; i++)
        if (memcmp(data + i, s, n) == 0)
            return 1;
    return 0;
}

/* Whether a message of d quotes `marker`. */
static int quoted(const hl_diag *d, const char *marker)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[4096];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        if (strstr(buf, marker))
            return 1;
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const hl_registry *reg = fz_registry();
    if (!dir[0])
        setup();
    put(model, data, size);
    hl_diag *d = hl_diag_create();
    if (!d)
        return 0;
    hl_trust trust;
    memset(&trust, 0, sizeof trust);
    hl_netlist_limits lim;
    memset(&lim, 0, sizeof lim);
    lim.trust = &trust;
    hl_model *m = NULL;
    hl_status s = hl_netlist_read(reg, model, &lim, d, &m);
    if ((s == HL_OK) != (m != NULL))
        fz_fail("hl_netlist_read: status and model disagree", d);
    if (s != HL_OK && hl_diag_errors(d) == 0)
        fz_fail("hl_netlist_read failed without a message", d);
    if (m) {
        if (!hl_model_confined_to(m))
            fz_fail("a model read with confined paths is not confined", d);
        hl_status c = hl_model_check(m);
        if (c != HL_OK && hl_diag_errors(d) == 0)
            fz_fail("hl_model_check failed without a message", d);
        hl_model_destroy(m);
    }
    if (!contains(data, size, TABLE_MARKER) && quoted(d, TABLE_MARKER))
        fz_fail("a message quotes the content of a table file", d);
    if (!contains(data, size, SECRET_MARKER) && quoted(d, SECRET_MARKER))
        fz_fail("a message quotes a file outside the model's folder tree", d);
    hl_diag_destroy(d);
    return 0;
}
