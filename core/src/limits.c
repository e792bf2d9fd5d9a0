/* hoplite — the limits record: defaults, names, parsing and formatting of values
 * (hoplite/limits.h, docs/robustness.md "Limits"). */
#include <hoplite/limits.h>

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "registry.h"


/* One row per hl_limit_id, in its order. `off` is the field's offset in hl_limits; `is_int`
 * says the field is an int (the two depths), else a size_t. */
typedef struct limit_row {
    const char *name;
    const char *what;
    size_t off;
    int is_int;
    int bytes;
    size_t deflt;
    size_t max;
} limit_row;

#define NL(f) (offsetof(hl_limits, netlist) + offsetof(hl_netlist_limits, f))
#define LF(f) offsetof(hl_limits, f)

static const limit_row rows[HL_LIMIT_COUNT] = {
    {"file-size", "one netlist, subsystem, .hmf or .hvc file", NL(max_file_bytes), 0,
     1, (size_t)64 << 20, SIZE_MAX},
    {"xml-depth", "XML element nesting of a netlist", NL(max_depth), 1, 0, 64,
     HL_LIMIT_XML_DEPTH_MAX},
    {"attr-size", "one attribute value of a netlist", NL(max_attr_bytes), 0, 1,
     (size_t)64 << 10, SIZE_MAX},
    {"subsystem-depth", "subsystem files within subsystem files",
     NL(max_subsystem_depth), 1, 0, 32, HL_LIMIT_SUBSYSTEM_DEPTH_MAX},
    {"components", "components and subsystems of a model", NL(max_components), 0, 0,
     1000000, SIZE_MAX},
    {"elements", "XML elements of one netlist file", NL(max_elements), 0, 0, 4000000,
     SIZE_MAX},
    {"memory", "results buffers of a run (time, logged samples)", LF(max_log_bytes), 0, 1,
     (size_t)1 << 30, SIZE_MAX},
    {"ref-size", "reference data of a validation case", LF(max_ref_bytes), 0, 1,
     (size_t)256 << 20, SIZE_MAX},
    {"plan-size", "one batch plan file", LF(max_plan_bytes), 0, 1, (size_t)64 << 20,
     SIZE_MAX},
    {"plan-runs", "runs one batch plan expands to", LF(max_plan_runs), 0, 0, 1000000,
     SIZE_MAX},
    {"measured-size", "measured data file of diagnose", LF(max_measured_bytes), 0, 1,
     (size_t)256 << 20, SIZE_MAX},
    {"measured-columns", "columns of measured data", LF(max_measured_columns), 0, 0, 4096,
     SIZE_MAX},
    {"measured-field", "bytes in one field of measured data", LF(max_measured_field), 0, 1,
     4096, SIZE_MAX},
};

static const char *const hints[HL_LIMIT_COUNT] = {
    "raise it with --limit file-size=SIZE",
    "raise it with --limit xml-depth=N",
    "raise it with --limit attr-size=SIZE",
    "raise it with --limit subsystem-depth=N",
    "raise it with --limit components=N",
    "raise it with --limit elements=N",
    "raise it with --max-memory SIZE",
    "raise it with --limit ref-size=SIZE",
    "raise it with --limit plan-size=SIZE",
    "raise it with --limit plan-runs=N",
    "raise it with --limit measured-size=SIZE",
    "raise it with --limit measured-columns=N",
    "raise it with --limit measured-field=SIZE",
};

static int valid(hl_limit_id id)
{
    return (int)id >= 0 && id < HL_LIMIT_COUNT;
}

static size_t field_get(const hl_limits *l, const limit_row *r)
{
    const char *p = (const char *)l + r->off;
    if (r->is_int) {
        int v;
        memcpy(&v, p, sizeof v);
        return v > 0 ? (size_t)v : 0;
    }
    size_t v;
    memcpy(&v, p, sizeof v);
    return v;
}

static void field_put(hl_limits *l, const limit_row *r, size_t v)
{
    char *p = (char *)l + r->off;
    if (r->is_int) {
        int iv = v > (size_t)INT_MAX ? INT_MAX : (int)v;
        memcpy(p, &iv, sizeof iv);
    } else {
        memcpy(p, &v, sizeof v);
    }
}

hl_limits hl_limits_default(void)
{
    hl_limits l;
    memset(&l, 0, sizeof l);
    for (size_t i = 0; i < HL_LIMIT_COUNT; i++)
        field_put(&l, &rows[i], rows[i].deflt);
    return l;
}

hl_limits hl_limits_effective(const hl_limits *in)
{
    hl_limits l = hl_limits_default();
    if (in)
        for (size_t i = 0; i < HL_LIMIT_COUNT; i++) {
            size_t v = field_get(in, &rows[i]);
            if (v > 0)
                field_put(&l, &rows[i], v);
        }
    if (in)
        l.netlist.trust = in->netlist.trust; /* not a limit: carried as it is */
    return l;
}

const char *hl_limit_name(hl_limit_id id)
{
    return valid(id) ? rows[id].name : NULL;
}

const char *hl_limit_what(hl_limit_id id)
{
    return valid(id) ? rows[id].what : NULL;
}

int hl_limit_is_bytes(hl_limit_id id)
{
    return valid(id) && rows[id].bytes;
}

size_t hl_limit_max(hl_limit_id id)
{
    return valid(id) ? rows[id].max : 0;
}

size_t hl_limit_get(const hl_limits *l, hl_limit_id id)
{
    if (!valid(id))
        return 0;
    size_t v = l ? field_get(l, &rows[id]) : 0;
    return v > 0 ? v : rows[id].deflt;
}

int hl_limit_set(hl_limits *l, hl_limit_id id, size_t v)
{
    if (!valid(id) || v < 1 || v > rows[id].max)
        return 0;
    field_put(l, &rows[id], v);
    return 1;
}

int hl_limit_find(const char *name)
{
    for (int i = 0; i < HL_LIMIT_COUNT; i++)
        if (strcmp(rows[i].name, name) == 0)
            return i;
    return -1;
}

const char *hl_limit_suggest(const char *name)
{
    const char *names[HL_LIMIT_COUNT];
    for (size_t i = 0; i < HL_LIMIT_COUNT; i++)
        names[i] = rows[i].name;
    return hl_suggest_among(name, names, HL_LIMIT_COUNT);
}

void hl_limit_names(char *buf, size_t n)
{
    size_t used = 0;
    if (n == 0)
        return;
    buf[0] = '\0';
    for (size_t i = 0; i < HL_LIMIT_COUNT && used < n; i++) {
        int w = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", rows[i].name);
        if (w < 0)
            return;
        used += (size_t)w;
    }
}

/* Powers of 1024 by suffix (the IEC prefixes; docs/robustness.md). */
static const struct {
    const char *suffix;
    int shift;
} suffixes[] = {{"", 0}, {"b", 0}, {"kib", 10}, {"mib", 20}, {"gib", 30}, {"tib", 40}};

int hl_limit_parse(hl_limit_id id, const char *text, size_t *out, char *why, size_t n)
{
    if (!valid(id)) {
        snprintf(why, n, "no such limit");
        return 0;
    }
    const limit_row *r = &rows[id];
    const char *want = r->bytes ? "a whole number of bytes, with an optional suffix KiB, MiB, "
                                  "GiB or TiB (1 MiB = 1048576 bytes)"
                                : "a whole number";
    if (!text || !isdigit((unsigned char)text[0])) {
        snprintf(why, n, "'%s' is not %s", text ? text : "", want);
        return 0;
    }
    char *end = NULL;
    errno = 0;
    unsigned long long v = strtoull(text, &end, 10);
    int shift = -1;
    int range = errno == ERANGE;
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++)
        if ((r->bytes || suffixes[i].suffix[0] == '\0') &&
            strcasecmp(end, suffixes[i].suffix) == 0)
            shift = suffixes[i].shift;
    if (shift < 0) {
        snprintf(why, n, "'%s' is not %s", text, want);
        return 0;
    }
    if (range || v > (unsigned long long)(SIZE_MAX >> shift) || ((size_t)v << shift) > r->max ||
        v == 0) {
        char mx[HL_LIMIT_TEXT];
        if (r->max == SIZE_MAX)
            snprintf(why, n, "'%s' is out of range: %s is at least 1%s", text, r->name,
                     v == 0 ? "" : " and below 2^64");
        else
            snprintf(why, n, "'%s' is out of range: %s is from 1 to %s", text, r->name,
                     hl_limit_format(id, r->max, mx, sizeof mx));
        return 0;
    }
    *out = (size_t)v << shift;
    return 1;
}

const char *hl_bytes_format(double b, char *buf, size_t n)
{
    static const char *const units[] = {"KiB", "MiB", "GiB", "TiB"};
    if (!(b >= 0)) {
        snprintf(buf, n, "? bytes");
        return buf;
    }
    int k = -1;
    double scaled = b;
    while (k < 3 && scaled >= 1024.0) {
        scaled /= 1024.0;
        k++;
    }
    if (k < 0 || b >= 18446744073709551616.0)
        snprintf(buf, n, "%.0f bytes", b);
    else if (scaled == (double)(unsigned long long)scaled)
        snprintf(buf, n, "%.0f %s", scaled, units[k]);
    else
        snprintf(buf, n, "%.0f bytes (%.3g %s)", b, scaled, units[k]);
    return buf;
}

const char *hl_limit_format(hl_limit_id id, size_t v, char *buf, size_t n)
{
    if (v == SIZE_MAX)
        snprintf(buf, n, "%zu", v);
    else if (hl_limit_is_bytes(id))
        hl_bytes_format((double)v, buf, n);
    else
        snprintf(buf, n, "%zu", v);
    return buf;
}

const char *hl_limit_hint(hl_limit_id id)
{
    return valid(id) ? hints[id] : "";
}
