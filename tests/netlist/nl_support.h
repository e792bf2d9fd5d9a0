/* hoplite tests — helpers shared by the netlist tests.
 *
 * nl_test_registry(): a registry holding a few type tables of this test's own, with the
 * names, ports and parameters of library types (hydraulic.volume, ...). Reader tests only
 * read models, never initialise or run them, so these tables need no equations; keeping
 * them here makes the reader tests independent of the component library. Their init/step
 * report HL_ERR_INTERNAL should anything ever run them.
 */
#ifndef HOPLITE_TESTS_NL_SUPPORT_H
#define HOPLITE_TESTS_NL_SUPPORT_H

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/hoplite.h>

#include <hoplite/netlist.h>
#include "testkit.h"

#ifndef MODELS_DIR
#error "MODELS_DIR (tests/netlist/models, absolute) must be defined by meson"
#endif

static inline hl_status nl_unrunnable_init(hl_comp *c)
{
    return hl_comp_fail(c, HL_ERR_INTERNAL, NULL, "reader-test type: not runnable");
}

static inline hl_status nl_unrunnable_step(hl_comp *c, double t)
{
    (void)t;
    return hl_comp_fail(c, HL_ERR_INTERNAL, NULL, "reader-test type: not runnable");
}

static const hl_port_def nl_ports_two[] = {
    {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "port 1"},
    {"P2", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "port 2"},
};
static const hl_port_def nl_ports_one[] = {
    {"P1", HL_DOMAIN_HYDRAULIC, HL_DIR_POWER, 0, NULL, "port"},
};
static const hl_port_def nl_ports_gain[] = {
    {"in", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "", "input"},
    {"out", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "", "output"},
};
static const hl_param_def nl_params_volume[] = {
    {"V", "m^3", 1.0e-3, 1e-15, HUGE_VAL, 0, "volume", NULL},
    {"beta_e", "Pa", 1.0e9, 1.0, HUGE_VAL, 0, "bulk modulus", NULL},
    {"alpha", "", 0.1, 0.0, 0.99, 0, "low-pass coefficient", NULL},
};
static const hl_param_def nl_params_orifice[] = {
    {"Kc", "m^3/(s*Pa)", 1.0e-11, 0.0, HUGE_VAL, 0, "flow coefficient", NULL},
};
static const hl_param_def nl_params_p[] = {
    {"p", "Pa", 1.0e5, 0.0, HUGE_VAL, 0, "pressure", NULL},
};
static const hl_param_def nl_params_gain[] = {
    {"k", "", 1.0, -HUGE_VAL, HUGE_VAL, 0, "gain", NULL},
};

static const hl_type nl_type_volume = {
    .name = "hydraulic.volume", .kind = HL_KIND_C, .summary = "reader-test volume",
    .ports = nl_ports_two, .nports = HL_COUNT(nl_ports_two), .params = nl_params_volume,
    .nparams = HL_COUNT(nl_params_volume), .init = nl_unrunnable_init,
    .step = nl_unrunnable_step};
static const hl_type nl_type_orifice = {
    .name = "hydraulic.laminar_orifice", .kind = HL_KIND_Q, .summary = "reader-test orifice",
    .ports = nl_ports_two, .nports = HL_COUNT(nl_ports_two), .params = nl_params_orifice,
    .nparams = HL_COUNT(nl_params_orifice), .init = nl_unrunnable_init,
    .step = nl_unrunnable_step};
static const hl_type nl_type_source = {
    .name = "hydraulic.pressure_source", .kind = HL_KIND_C, .summary = "reader-test source",
    .ports = nl_ports_one, .nports = HL_COUNT(nl_ports_one), .params = nl_params_p,
    .nparams = HL_COUNT(nl_params_p), .init = nl_unrunnable_init, .step = nl_unrunnable_step};
static const hl_type nl_type_tank = {
    .name = "hydraulic.tank", .kind = HL_KIND_C, .summary = "reader-test tank",
    .ports = nl_ports_one, .nports = HL_COUNT(nl_ports_one), .params = nl_params_p,
    .nparams = HL_COUNT(nl_params_p), .init = nl_unrunnable_init, .step = nl_unrunnable_step};
static const hl_type nl_type_gain = {
    .name = "signal.gain", .kind = HL_KIND_S, .summary = "reader-test gain",
    .ports = nl_ports_gain, .nports = HL_COUNT(nl_ports_gain), .params = nl_params_gain,
    .nparams = HL_COUNT(nl_params_gain), .init = nl_unrunnable_init,
    .step = nl_unrunnable_step};

static const hl_type *const nl_test_types[] = {&nl_type_volume, &nl_type_orifice,
                                               &nl_type_source, &nl_type_tank, &nl_type_gain,
                                               NULL};

static inline hl_registry *nl_test_registry(hl_diag *d)
{
    hl_registry *r = hl_registry_create(d);
    if (r && hl_registry_add_all(r, nl_test_types, "netlist tests", d) != HL_OK) {
        hl_registry_destroy(r);
        return NULL;
    }
    return r;
}

/* The first error message with this status (HL_OK: any), file (NULL: any), line (< 0: any)
 * and text containing needle (NULL: any); NULL when there is none. */
static inline const hl_msg *nl_find(const hl_diag *d, hl_status st, const char *file, int line,
                                    const char *needle)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        const hl_msg *m = hl_diag_get(d, i);
        if (m->level != HL_LEVEL_ERROR)
            continue;
        if (st != HL_OK && m->status != st)
            continue;
        if (file && (!m->file || strcmp(m->file, file) != 0))
            continue;
        if (line >= 0 && m->line != line)
            continue;
        if (needle && !strstr(m->text, needle))
            continue;
        return m;
    }
    return NULL;
}

/* 1 if the formatted form of some message starts with "file:line:" (what a user sees). */
static inline int nl_formatted_at(const hl_diag *d, const char *file, int line)
{
    char want[1024];
    snprintf(want, sizeof want, "%s:%d: ", file, line);
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[4096];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        if (strncmp(buf, want, strlen(want)) == 0)
            return 1;
    }
    return 0;
}

#define NL_MODEL(name) MODELS_DIR "/" name

/* A fresh private folder under $TMPDIR (or /tmp); buf receives its path. 1 on success. */
static inline int nl_tmpdir(char *buf, size_t n)
{
    const char *base = getenv("TMPDIR");
    if (!base || !*base)
        base = "/tmp";
    snprintf(buf, n, "%s/hoplite-netlist-XXXXXX", base);
    return mkdtemp(buf) != NULL;
}

/* Write len bytes to path; 1 on success. */
static inline int nl_write_file(const char *path, const void *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(data, 1, len, f) == len;
    return fclose(f) == 0 && ok;
}

/* Read a whole file into a malloc'd NUL-terminated buffer (NULL on failure). */
static inline char *nl_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t k = fread(buf + n, 1, cap - n - 1, f);
        n += k;
        if (k == 0)
            break;
        if (n + 1 == cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        if (len)
            *len = n;
    }
    return buf;
}

#endif
