/* hoplite — edit distance, suggestions and the clock (hoplite/util.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/util.h>

size_t hl_edit_distance(const char *a, const char *b, size_t cap)
{
    size_t nb = strlen(b);
    if (nb > 255)
        return cap + 1;
    /* One row of the distance table over b; row[j] = distance(a[0..i), b[0..j)). */
    size_t row[256];
    for (size_t j = 0; j <= nb; j++)
        row[j] = j;
    size_t i = 0;
    for (const char *p = a; *p; p++) {
        i++;
        size_t diag = row[0], low = i;
        row[0] = i;
        for (size_t j = 1; j <= nb; j++) {
            size_t up = row[j];
            size_t best = diag + (*p == b[j - 1] ? 0 : 1);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
            if (best < low)
                low = best;
        }
        /* every later row is at least this row's least entry */
        if (low > cap)
            return cap + 1;
    }
    return row[nb] > cap ? cap + 1 : row[nb];
}

size_t hl_suggest_default(const char *name, const char *candidate)
{
    (void)candidate;
    size_t len = strlen(name);
    return len < 6 ? 2 : len / 3;
}

/* Whether cand is name with one connection number "[k]" after a port ("pline.P1[1].p" for
 * "pline.P1.p"): the name a multi-port's variable has (docs/netlist.md, "Variable names"),
 * which an edit distance ranks below shorter names ("pline.P3.v"). */
static int multi_port_form(const char *name, const char *cand)
{
    const char *b = strchr(cand, '[');
    if (!b || (size_t)(b - cand) > strlen(name) || strncmp(name, cand, (size_t)(b - cand)) != 0)
        return 0;
    const char *e = b + 1;
    while (*e >= '0' && *e <= '9')
        e++;
    return e > b + 1 && *e == ']' && strcmp(name + (b - cand), e + 1) == 0;
}

const char *hl_suggest(const char *name, const char *const *names, size_t n,
                       hl_suggest_rule max_dist)
{
    if (!max_dist)
        max_dist = hl_suggest_default;
    for (size_t i = 0; i < n; i++)
        if (multi_port_form(name, names[i]))
            return names[i];
    const char *best = NULL;
    size_t bestd = (size_t)-1;
    for (size_t i = 0; i < n; i++) {
        size_t cap = max_dist(name, names[i]);
        size_t dd = hl_edit_distance(name, names[i], cap);
        if (dd <= cap && dd < bestd) {
            bestd = dd;
            best = names[i];
        }
    }
    return best;
}

double hl_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int hl_parse_double(const char *s, double *out)
{
    if (!s || !*s || strchr(" \t\n\r\f\v", s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

int hl_parse_long(const char *s, long *out)
{
    if (!s || !*s || strchr(" \t\n\r\f\v", s[0]))
        return 0;
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}
