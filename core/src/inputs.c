/* hoplite — the files a model was made from (model.h, "Input files"): the netlist, its
 * subsystem files, the tables its components read, the plug-ins it loaded. Kept so that
 * no output ever replaces one of them (hl_results_write refuses such a path). Each file is
 * known by device and inode (the same file under another name or through a link is the
 * same file) and by the path it was read under, for messages. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "model.h"

typedef struct hl_input {
    char *path;
    char *what; /* "subsystem file", "table", "plug-in", ... */
    dev_t dev;
    ino_t ino;
} hl_input;

struct hl_inputs {
    hl_input *v;
    size_t n, cap;
};

void hl_inputs_free(struct hl_inputs *in)
{
    if (!in)
        return;
    for (size_t i = 0; i < in->n; i++) {
        free(in->v[i].path);
        free(in->v[i].what);
    }
    free(in->v);
    free(in);
}

hl_status hl_model_add_input(hl_model *m, const char *path, const char *what)
{
    struct stat st;
    if (!m || !path || stat(path, &st) != 0)
        return HL_OK; /* not a file there: nothing an output could replace */
    if (!m->inputs && !(m->inputs = hl_calloc(1, sizeof *m->inputs)))
        return HL_ERR_NOMEM;
    struct hl_inputs *in = m->inputs;
    for (size_t i = 0; i < in->n; i++)
        if (in->v[i].dev == st.st_dev && in->v[i].ino == st.st_ino)
            return HL_OK;
    if (in->n == in->cap) {
        size_t nc = in->cap ? 2 * in->cap : 8;
        hl_input *nv = hl_realloc(in->v, nc * sizeof *nv);
        if (!nv)
            return HL_ERR_NOMEM;
        in->v = nv;
        in->cap = nc;
    }
    hl_input *e = &in->v[in->n];
    e->path = hl_strdup(path);
    e->what = hl_strdup(what ? what : "input file");
    if (!e->path || !e->what) {
        free(e->path);
        free(e->what);
        return HL_ERR_NOMEM;
    }
    e->dev = st.st_dev;
    e->ino = st.st_ino;
    in->n++;
    return HL_OK;
}

size_t hl_model_ninputs(const hl_model *m) { return m && m->inputs ? m->inputs->n : 0; }

const char *hl_model_input(const hl_model *m, size_t i, const char **what)
{
    if (i >= hl_model_ninputs(m))
        return NULL;
    if (what)
        *what = m->inputs->v[i].what;
    return m->inputs->v[i].path;
}

long hl_model_find_input(const hl_model *m, const char *path)
{
    struct stat st;
    if (hl_model_ninputs(m) == 0 || !path || strcmp(path, "-") == 0 || stat(path, &st) != 0)
        return -1;
    for (size_t i = 0; i < m->inputs->n; i++)
        if (m->inputs->v[i].dev == st.st_dev && m->inputs->v[i].ino == st.st_ino)
            return (long)i;
    return -1;
}

void hl_comp_input_file(hl_comp *c, const char *path, const char *what)
{
    /* out of memory here only weakens the guard; the component's own work goes on */
    (void)hl_model_add_input(c->priv->model, path, what);
}
