/* hoplite test: docs/components/<type>.md agrees with every registered type's table.
 *
 * For each built-in type the page must exist, and its "## Parameters" table must list the
 * type's parameters in table order with the same name, a unit of the same dimension ("1"
 * for dimensionless, "text" for text, "any ..." for HL_UNIT_ANY), the same default and the
 * same signal-input flag. So a page cannot drift from the code it documents.
 *   test_docs DOCS_DIR
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/library.h>
#include "testkit.h"

static const char *docs_dir;

static char *trim(char *s)
{
    while (*s == ' ' || *s == '`')
        s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == '`'))
        s[--n] = '\0';
    return s;
}

/* Split a table row "| a | b | ... |" into at most max cells; returns the count. */
static int cells(char *row, char **out, int max)
{
    int n = 0;
    char *p = strchr(row, '|');
    while (p && n < max) {
        char *q = strchr(p + 1, '|');
        if (!q)
            break;
        *q = '\0';
        out[n++] = trim(p + 1);
        p = q;
    }
    return n;
}

static double parse_default(const char *s, int *ok)
{
    char *end;
    if (strcmp(s, "inf") == 0 || strcmp(s, "+inf") == 0) {
        *ok = 1;
        return HUGE_VAL;
    }
    if (strcmp(s, "-inf") == 0) {
        *ok = 1;
        return -HUGE_VAL;
    }
    double v = strtod(s, &end);
    *ok = end != s;
    return v;
}

static int check_type(const hl_registry *r, const hl_type *t)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.md", docs_dir, t->name);
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "%s: no page %s\n", t->name, path);
        return 1;
    }
    char line[4096];
    int in_params = 0, row = 0, bad = 0, header_seen = 0;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "## ", 3) == 0) {
            if (in_params)
                break;
            in_params = strncmp(line, "## Parameters", 13) == 0;
            continue;
        }
        if (!in_params || line[0] != '|')
            continue;
        if (!header_seen) { /* the header row, then the |---| row */
            header_seen = 1;
            continue;
        }
        if (strstr(line, "---"))
            continue;
        char *c[8];
        int nc = cells(line, c, 8);
        if (nc < 5) {
            fprintf(stderr, "%s: malformed parameter row '%s'\n", path, line);
            bad = 1;
            continue;
        }
        if (row >= t->nparams) {
            fprintf(stderr, "%s: row '%s' but the type has %d parameters\n", path, c[0],
                    t->nparams);
            bad = 1;
            row++;
            continue;
        }
        const hl_param_def *p = &t->params[row++];
        if (strcmp(c[0], p->name) != 0) {
            fprintf(stderr, "%s: row %d names '%s', the table '%s'\n", path, row, c[0], p->name);
            bad = 1;
            continue;
        }
        if (p->flags & HL_PAR_TEXT) {
            if (strcmp(c[1], "text") != 0) {
                fprintf(stderr, "%s: %s is a text parameter, page says unit '%s'\n", path,
                        p->name, c[1]);
                bad = 1;
            }
        } else {
            if (strcmp(p->unit, HL_UNIT_ANY) == 0) {
                if (strncmp(c[1], "any", 3) != 0) {
                    fprintf(stderr, "%s: %s takes any unit, page says '%s'\n", path, p->name,
                            c[1]);
                    bad = 1;
                }
            } else {
                const char *pu = *p->unit ? p->unit : "1";
                if (hl_registry_units_compatible(r, c[1], pu) != 1) {
                    fprintf(stderr, "%s: %s unit '%s' does not match the table's '%s'\n",
                            path, p->name, c[1], pu);
                    bad = 1;
                }
            }
            int ok;
            double dv = parse_default(c[2], &ok);
            double want = p->def;
            int same = ok && (dv == want || fabs(dv - want) <= 1e-9 * fabs(want) ||
                              (fabs(want) >= 1e299 && fabs(dv) >= 1e299 && dv * want > 0));
            if (!same) {
                fprintf(stderr, "%s: %s default '%s', the table has %.17g\n", path, p->name,
                        c[2], want);
                bad = 1;
            }
        }
        int input = (p->flags & HL_PAR_INPUT) != 0;
        if (input != (strcmp(c[4], "yes") == 0)) {
            fprintf(stderr, "%s: %s signal input '%s', the table says %s\n", path, p->name,
                    c[4], input ? "yes" : "no");
            bad = 1;
        }
    }
    fclose(f);
    if (row != t->nparams) {
        fprintf(stderr, "%s: the page lists %d parameters, the type has %d\n", path, row,
                t->nparams);
        bad = 1;
    }
    return bad;
}

static int test_pages(void)
{
    hl_diag *d = hl_diag_create();
    hl_registry *r = hl_registry_create(d);
    ENSURE(r && hl_library_register(r, d) == HL_OK);
    int bad = 0;
    for (size_t i = 0; i < hl_registry_count(r); i++)
        bad += check_type(r, hl_registry_at(r, i));
    fprintf(stderr, "%zu types checked, %d with a page that disagrees\n", hl_registry_count(r), bad);
    hl_registry_destroy(r);
    hl_diag_destroy(d);
    ENSURE(bad == 0);
    return 0;
}

static const tk_test tests[] = {{"pages", test_pages}, {NULL, NULL}};

int main(int argc, char **argv)
{
    docs_dir = getenv("HOPLITE_DOCS_DIR");
    if (!docs_dir) {
        fprintf(stderr, "set HOPLITE_DOCS_DIR\n");
        return 2;
    }
    return tk_main(argc, argv, tests);
}
