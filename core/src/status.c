/* hoplite — status texts and the message list. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/status.h>

#include "memory.h"
#include "status.h"

static const struct {
    const char *name;
    int exit_code;
    const char *text;
} status_table[] = {
#define HL_X_ROW(name, exitc, text) {#name, exitc, text},
    HL_STATUS_LIST(HL_X_ROW)
#undef HL_X_ROW
};

const char *hl_status_text(hl_status s)
{
    return (unsigned)s < HL_STATUS_COUNT ? status_table[s].text : "invalid status";
}

const char *hl_status_name(hl_status s)
{
    return (unsigned)s < HL_STATUS_COUNT ? status_table[s].name : "HL_ERR_INVALID";
}

int hl_status_exit_code(hl_status s)
{
    return (unsigned)s < HL_STATUS_COUNT ? status_table[s].exit_code : 1;
}

struct hl_diag {
    hl_msg *msgs;
    size_t n, cap;
};

hl_diag *hl_diag_create(void)
{
    return hl_calloc(1, sizeof(hl_diag));
}

static void msg_free(hl_msg *m)
{
    free(m->file);
    free(m->component);
    free(m->variable);
    free(m->text);
}

void hl_diag_clear(hl_diag *d)
{
    if (!d)
        return;
    for (size_t i = 0; i < d->n; i++)
        msg_free(&d->msgs[i]);
    d->n = 0;
}

void hl_diag_destroy(hl_diag *d)
{
    if (!d)
        return;
    hl_diag_clear(d);
    free(d->msgs);
    free(d);
}

size_t hl_diag_count(const hl_diag *d)
{
    return d ? d->n : 0;
}

const hl_msg *hl_diag_get(const hl_diag *d, size_t i)
{
    return d && i < d->n ? &d->msgs[i] : NULL;
}

size_t hl_diag_errors(const hl_diag *d)
{
    size_t k = 0;
    for (size_t i = 0; d && i < d->n; i++)
        k += d->msgs[i].level == HL_LEVEL_ERROR;
    return k;
}

hl_where hl_where_none(void)
{
    hl_where w = {NULL, 0, NULL, NULL, NAN};
    return w;
}

hl_where hl_where_file(const char *file, int line)
{
    hl_where w = {file, line, NULL, NULL, NAN};
    return w;
}

static hl_status diag_addv(hl_diag *d, hl_status s, hl_level lvl, hl_where w, const char *fmt,
                           va_list ap)
{
    if (!d)
        return s;
    if (d->n == d->cap) {
        size_t cap = d->cap ? 2 * d->cap : 16;
        hl_msg *nm = hl_realloc(d->msgs, cap * sizeof *nm);
        if (!nm)
            return s;
        d->msgs = nm;
        d->cap = cap;
    }
    char *text = hl_vasprintf(fmt, ap);
    if (!text)
        return s;
    hl_msg *m = &d->msgs[d->n++];
    m->level = lvl;
    m->status = s;
    m->file = w.file ? hl_strdup(w.file) : NULL;
    m->line = w.line;
    m->component = w.component ? hl_strdup(w.component) : NULL;
    m->variable = w.variable ? hl_strdup(w.variable) : NULL;
    m->time = w.time;
    m->text = text;
    return s;
}

hl_status hl_diag_add(hl_diag *d, hl_status s, hl_level lvl, hl_where w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    hl_status r = diag_addv(d, s, lvl, w, fmt, ap);
    va_end(ap);
    return r;
}

hl_status hl_diag_error(hl_diag *d, hl_status s, hl_where w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    hl_status r = diag_addv(d, s, HL_LEVEL_ERROR, w, fmt, ap);
    va_end(ap);
    return r;
}

hl_status hl_diag_addv_internal(hl_diag *d, hl_status s, hl_level lvl, hl_where w,
                                const char *fmt, va_list ap)
{
    return diag_addv(d, s, lvl, w, fmt, ap);
}

hl_status hl_diag_append(hl_diag *dst, const hl_diag *src)
{
    for (size_t i = 0; src && i < src->n; i++) {
        const hl_msg *m = &src->msgs[i];
        hl_where w = {m->file, m->line, m->component, m->variable, m->time};
        hl_diag_add(dst, m->status, m->level, w, "%s", m->text);
    }
    return HL_OK;
}

int hl_msg_format(const hl_msg *m, char *buf, size_t n)
{
    static const char *const levels[] = {"info", "warning", "error"};
    char where[512] = "";
    size_t k = 0;
    if (m->file)
        k += (size_t)snprintf(where + k, sizeof where - k, m->line > 0 ? "%s:%d: " : "%s: ",
                              m->file, m->line);
    if (k < sizeof where && m->component)
        k += (size_t)snprintf(where + k, sizeof where - k, "component '%s': ", m->component);
    if (k < sizeof where && m->variable)
        k += (size_t)snprintf(where + k, sizeof where - k, "'%s': ", m->variable);
    if (k < sizeof where && !isnan(m->time))
        k += (size_t)snprintf(where + k, sizeof where - k, "t=%.9g s: ", m->time);
    (void)k;
    return snprintf(buf, n, "%s%s: %s", where, levels[m->level], m->text);
}
