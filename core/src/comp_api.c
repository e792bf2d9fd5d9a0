/* hoplite — services the kernel offers to component functions (component.h). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <hoplite/files.h>

#include "model.h"
#include "status.h"

double hl_start(const hl_comp *c, int port, int k, int var)
{
    const struct hl_comp_priv *p = c->priv;
    int slot = c->port_first[port] + k;
    if (slot < 0 || slot >= p->nslots || var < 0 || var >= HL_MAX_VARS)
        return NAN;
    return p->start[(size_t)slot * HL_MAX_VARS + (size_t)var];
}

double hl_time(const hl_comp *c)
{
    return c->priv->sys->t;
}

const char *hl_text(const hl_comp *c, int param)
{
    if (param < 0 || param >= c->type->nparams || !c->text || !c->text[param])
        return "";
    return c->text[param];
}

const char *hl_comp_source_file(const hl_comp *c)
{
    const hl_def_comp *d = c->priv->def;
    return d ? d->loc.file : NULL;
}

hl_status hl_comp_data_file(hl_comp *c, const char *param, const char *file, char **out)
{
    *out = NULL;
    const char *source = hl_comp_source_file(c);
    const char *slash = source ? strrchr(source, '/') : NULL;
    size_t dirlen = (file[0] == '/' || !slash) ? 0 : (size_t)(slash - source) + 1;
    size_t flen = strlen(file);
    char *p = hl_malloc(dirlen + flen + 1);
    if (!p)
        return hl_comp_fail(c, HL_ERR_NOMEM, param, "out of memory");
    memcpy(p, source ? source : "", dirlen);
    memcpy(p + dirlen, file, flen + 1);
    const char *root = c->priv->model->confine;
    if (root && !hl_path_inside(root, p)) {
        free(p);
        return hl_comp_fail(c, HL_ERR_DENIED, param,
                            "data file '%s' is outside the model's folder tree '%s': a model "
                            "reads files only within its own folder unless paths are allowed "
                            "(--allow-paths, docs/robustness.md \"Trust\")",
                            file, root);
    }
    *out = p;
    return HL_OK;
}

void hl_comp_set_constant(hl_comp *c)
{
    c->priv->constant = 1;
}

static hl_where comp_where(const hl_comp *c, const char *variable)
{
    hl_where w = hl_where_none();
    const hl_def_comp *d = c->priv->def;
    if (d) {
        w.file = d->loc.file;
        w.line = d->loc.line;
    }
    w.component = c->name;
    w.variable = variable;
    const hl_model *m = c->priv->model;
    w.time = m->stepping ? c->priv->sys->t : NAN;
    return w;
}

hl_status hl_comp_fail(hl_comp *c, hl_status s, const char *variable, const char *fmt, ...)
{
    hl_model *m = c->priv->model;
    va_list ap;
    va_start(ap, fmt);
    if (m->fail_lock_ok)
        pthread_mutex_lock(&m->fail_lock);
    hl_diag_addv_internal(m->diag, s, HL_LEVEL_ERROR, comp_where(c, variable), fmt, ap);
    if (m->fail_lock_ok)
        pthread_mutex_unlock(&m->fail_lock);
    va_end(ap);
    return s;
}

void hl_comp_warn(hl_comp *c, const char *variable, const char *fmt, ...)
{
    hl_model *m = c->priv->model;
    va_list ap;
    va_start(ap, fmt);
    if (m->fail_lock_ok)
        pthread_mutex_lock(&m->fail_lock);
    hl_diag_addv_internal(m->diag, HL_OK, HL_LEVEL_WARNING, comp_where(c, variable), fmt, ap);
    if (m->fail_lock_ok)
        pthread_mutex_unlock(&m->fail_lock);
    va_end(ap);
}

int hl_type_port_index(const hl_type *t, const char *name)
{
    for (int i = 0; i < t->nports; i++)
        if (strcmp(t->ports[i].name, name) == 0)
            return i;
    return -1;
}

int hl_type_param_index(const hl_type *t, const char *name)
{
    for (int i = 0; i < t->nparams; i++)
        if (strcmp(t->params[i].name, name) == 0)
            return i;
    return -1;
}
