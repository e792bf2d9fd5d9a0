/* hoplite._hoplite — the CPython binding of libhoplite (docs/python.md).
 *
 * A thin layer over the public API (hoplite/job.h and what it returns): the pure-Python
 * package (tools/python/hoplite/__init__.py) builds the user's API on the two types here.
 *   Job   one hl_job (the model file or text, plug-ins, limits) and a definition model
 *         loaded from it once, for name checks, the component tree and the netlist text.
 *         A job is used by one thread at a time (hoplite/job.h): every call takes the job's
 *         lock, waiting for it with the GIL released.
 *   Run   one model loaded from a Job, compiled and usually run, with its own message list;
 *         it owns the results buffers, and the numpy arrays of its results are views of
 *         them (no copy) that keep the Run (and so the model) alive.
 * While a model loads, compiles and runs the GIL is released, so that other Python threads
 * (and other runs) go on; on the main thread the progress function of hl_job_run takes the
 * GIL back between chunks of steps (about every 10 ms, HL_JOB_CHUNK_SECONDS) to let Python
 * handle signals (PyErr_CheckSignals): Ctrl-C stops the run there, keeping what it logged.
 * Errors: a status and the hl_diag messages go to the Python layer's exception classes
 * (register_errors), which carry the first error's file, line, component and variable.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <pythread.h>
#include <structmember.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/batch.h>
#include <hoplite/diagnose.h>
#include <hoplite/files.h>
#include <hoplite/job.h>
#include <hoplite/netlist.h>
#include <hoplite/results.h>
#include <hoplite/util.h>
#include <hoplite/version.h>

/* ----------------------------------------------------------------- module state ---- */

/* The error classes of the Python layer by status name (register_errors), its default
 * class, the Message type, and the main thread (the one that handles signals). */
static PyObject *error_classes;   /* dict: "HL_ERR_UNIT" -> class */
static PyObject *error_default;   /* hoplite.Error */
static unsigned long main_thread; /* threading.main_thread().ident */

static PyTypeObject MessageType;
static PyStructSequence_Field message_fields[] = {
    {"level", "'info', 'warning' or 'error'"},
    {"status", "the status name, 'HL_ERR_UNIT'"},
    {"file", "the file (or the override's place), or None"},
    {"line", "1-based line in file, 0 when unknown"},
    {"component", "full component name, or None"},
    {"variable", "variable or parameter name, or None"},
    {"time", "simulation time, s (NaN when not during a run)"},
    {"text", "the message itself"},
    {"formatted", "the line the command line prints"},
    {NULL, NULL},
};
static PyStructSequence_Desc message_desc = {
    "hoplite.Message", "One message of the library (hl_msg): what, where, how bad.",
    message_fields, 9};

static const char *const level_names[] = {"info", "warning", "error"};

static PyObject *str_or_none(const char *s)
{
    if (s)
        return PyUnicode_DecodeUTF8(s, (Py_ssize_t)strlen(s), "replace");
    Py_RETURN_NONE;
}

static PyObject *message_new(const hl_msg *m)
{
    PyObject *o = PyStructSequence_New(&MessageType);
    if (!o)
        return NULL;
    char line[2048];
    hl_msg_format(m, line, sizeof line);
    PyObject *v[9] = {
        PyUnicode_FromString(level_names[m->level <= HL_LEVEL_ERROR ? m->level : 2]),
        PyUnicode_FromString(hl_status_name(m->status)),
        str_or_none(m->file),
        PyLong_FromLong(m->line),
        str_or_none(m->component),
        str_or_none(m->variable),
        PyFloat_FromDouble(m->time),
        str_or_none(m->text),
        str_or_none(line),
    };
    int ok = 1;
    for (int i = 0; i < 9; i++) {
        if (!v[i])
            ok = 0;
        PyStructSequence_SetItem(o, i, v[i]); /* steals; NULL left for a failed one */
    }
    if (!ok) {
        Py_DECREF(o);
        return NULL;
    }
    return o;
}

/* A list of n items, item(ctx, i) each (a new reference); NULL with the error set when one
 * fails. Every list the binding returns is made so. */
typedef PyObject *(*item_fn)(const void *ctx, size_t i);

static PyObject *list_of(size_t n, item_fn item, const void *ctx)
{
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *o = item(ctx, i);
        if (!o)
            Py_CLEAR(l);
        else
            PyList_SET_ITEM(l, (Py_ssize_t)i, o);
    }
    return l;
}

/* The messages of d from index `from` on, as a list of Message. */
typedef struct msg_range {
    const hl_diag *d;
    size_t from;
} msg_range;

static PyObject *message_item(const void *ctx, size_t i)
{
    const msg_range *r = ctx;
    return message_new(hl_diag_get(r->d, r->from + i));
}

static PyObject *messages_list(const hl_diag *d, size_t from)
{
    size_t n = d ? hl_diag_count(d) : 0;
    msg_range r = {d, from};
    return list_of(n > from ? n - from : 0, message_item, &r);
}

/* Raise the error class of status s (the first error message's, when there is one) with
 * the messages of d from `from` on. Returns NULL. */
static PyObject *raise_status(hl_status s, const hl_diag *d, size_t from)
{
    size_t n = d ? hl_diag_count(d) : 0;
    hl_status cls_status = s;
    for (size_t i = from; i < n; i++)
        if (hl_diag_get(d, i)->level == HL_LEVEL_ERROR) {
            cls_status = hl_diag_get(d, i)->status;
            break;
        }
    PyObject *msgs = messages_list(d, from);
    if (!msgs)
        return NULL;
    PyObject *cls = error_classes ? PyDict_GetItemString(error_classes,
                                                         hl_status_name(cls_status))
                                  : NULL;
    if (!cls)
        cls = error_default ? error_default : PyExc_RuntimeError;
    PyObject *e = PyObject_CallFunction(cls, "Os", msgs, hl_status_name(s));
    Py_DECREF(msgs);
    if (e) {
        PyErr_SetObject((PyObject *)Py_TYPE(e), e);
        Py_DECREF(e);
    }
    return NULL;
}

static PyObject *register_errors(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *classes, *dflt;
    if (!PyArg_ParseTuple(args, "O!O", &PyDict_Type, &classes, &dflt))
        return NULL;
    Py_INCREF(classes);
    Py_INCREF(dflt);
    Py_XSETREF(error_classes, classes);
    Py_XSETREF(error_default, dflt);
    Py_RETURN_NONE;
}

/* ------------------------------------------------------------ argument helpers ---- */

/* A sequence of str as a tuple (holding the strings while the GIL is released) and an
 * array of their UTF-8 texts (caller frees the array). */
static int str_array(PyObject *seq, const char *what, PyObject **tuple, const char ***out,
                     size_t *n)
{
    *tuple = NULL;
    *out = NULL;
    *n = 0;
    if (!seq || seq == Py_None)
        return 1;
    PyObject *t = PySequence_Tuple(seq);
    if (!t)
        return 0;
    Py_ssize_t k = PyTuple_GET_SIZE(t);
    const char **a = calloc((size_t)k + 1, sizeof *a);
    if (!a) {
        Py_DECREF(t);
        PyErr_NoMemory();
        return 0;
    }
    for (Py_ssize_t i = 0; i < k; i++) {
        PyObject *o = PyTuple_GET_ITEM(t, i);
        if (!PyUnicode_Check(o) || !(a[i] = PyUnicode_AsUTF8(o))) {
            if (!PyErr_Occurred())
                PyErr_Format(PyExc_TypeError, "%s: expected str, got %.80s", what,
                             Py_TYPE(o)->tp_name);
            free(a);
            Py_DECREF(t);
            return 0;
        }
    }
    *tuple = t;
    *out = a;
    *n = (size_t)k;
    return 1;
}

/* A limits dict {"file-size": bytes, ...} into l. */
static int limits_from(PyObject *dict, hl_limits *l)
{
    *l = hl_limits_default();
    if (!dict || dict == Py_None)
        return 1;
    if (!PyDict_Check(dict)) {
        PyErr_SetString(PyExc_TypeError, "limits: expected a dict of name -> int");
        return 0;
    }
    PyObject *k, *v;
    Py_ssize_t pos = 0;
    while (PyDict_Next(dict, &pos, &k, &v)) {
        const char *name = PyUnicode_Check(k) ? PyUnicode_AsUTF8(k) : NULL;
        if (!name) {
            PyErr_SetString(PyExc_TypeError, "limits: the names are str");
            return 0;
        }
        int id = hl_limit_find(name);
        if (id < 0) {
            char all[1024];
            hl_limit_names(all, sizeof all);
            const char *near = hl_limit_suggest(name);
            PyErr_Format(PyExc_ValueError, "limits: unknown limit '%s'%s%s%s (limits: %s)",
                         name, near ? "; did you mean '" : "", near ? near : "",
                         near ? "'?" : "", all);
            return 0;
        }
        size_t value;
        if (PyUnicode_Check(v)) {
            char why[256];
            if (!hl_limit_parse((hl_limit_id)id, PyUnicode_AsUTF8(v), &value, why,
                                sizeof why)) {
                PyErr_Format(PyExc_ValueError, "limits: %s: %s", name, why);
                return 0;
            }
        } else {
            value = PyLong_AsSize_t(v);
            if (value == (size_t)-1 && PyErr_Occurred())
                return 0;
        }
        if (!hl_limit_set(l, (hl_limit_id)id, value)) {
            PyErr_Format(PyExc_ValueError, "limits: %s: %zu is out of range (at most %zu)",
                         name, value, hl_limit_max((hl_limit_id)id));
            return 0;
        }
    }
    return 1;
}

/* The overrides the Python layer passes, a sequence of (name, value, where) str triples,
 * as hl_override records (*out, caller frees) pointing into *tuple, which holds the
 * strings while the GIL is released. */
static int overrides_from(PyObject *seq, PyObject **tuple, hl_override **out, size_t *n)
{
    *tuple = NULL;
    *out = NULL;
    *n = 0;
    if (!seq || seq == Py_None)
        return 1;
    PyObject *t = PySequence_Tuple(seq);
    if (!t)
        return 0;
    size_t k = (size_t)PyTuple_GET_SIZE(t);
    hl_override *ov = calloc(k + 1, sizeof *ov);
    if (!ov) {
        Py_DECREF(t);
        PyErr_NoMemory();
        return 0;
    }
    for (size_t i = 0; i < k; i++) {
        PyObject *e = PyTuple_GET_ITEM(t, (Py_ssize_t)i);
        const char *where = NULL;
        if (!PyTuple_Check(e) || !PyArg_ParseTuple(e, "sss", &ov[i].name, &ov[i].value,
                                                   &where)) {
            if (!PyErr_Occurred())
                PyErr_SetString(PyExc_TypeError, "overrides: (name, value, where) triples");
            free(ov);
            Py_DECREF(t);
            return 0;
        }
        ov[i].where = hl_where_file(where, 0);
    }
    *tuple = t;
    *out = ov;
    *n = k;
    return 1;
}

/* An optional whole number or number argument (None: *out and *given unchanged). 0 on
 * error. */
static int opt_long(PyObject *o, long *out, int *given)
{
    if (o == Py_None)
        return 1;
    long v = PyLong_AsLong(o);
    if (v == -1 && PyErr_Occurred())
        return 0;
    *out = v;
    if (given)
        *given = 1;
    return 1;
}

static int opt_double(PyObject *o, double *out, int *given)
{
    if (o == Py_None)
        return 1;
    double v = PyFloat_AsDouble(o);
    if (v == -1.0 && PyErr_Occurred())
        return 0;
    *out = v;
    if (given)
        *given = 1;
    return 1;
}

/* ------------------------------------------------------------------------- Job ---- */

typedef struct JobObject {
    PyObject_HEAD
    hl_job *job;
    hl_diag *diag;        /* the job's messages (plug-ins loading) */
    hl_model *def;        /* the definition loaded once (name checks, tree, netlist) */
    hl_diag *def_diag;    /* its messages (and those of overrides checked on it) */
    hl_diag *first_diag;  /* the messages of the job's first load (a netlist's plug-ins
                             load then): each run's list starts with them, as the
                             command line's one load gives them */
    PyThread_type_lock lock;
    int hmf;              /* the model is a Hopsan model */
    int loaded_once;      /* first_diag is filled */
} JobObject;

static PyTypeObject JobType;

/* Take the job's lock, with the GIL released while waiting for another thread. */
static void job_lock(JobObject *j)
{
    if (!PyThread_acquire_lock(j->lock, NOWAIT_LOCK)) {
        Py_BEGIN_ALLOW_THREADS
        PyThread_acquire_lock(j->lock, WAIT_LOCK);
        Py_END_ALLOW_THREADS
    }
}

static void job_unlock(JobObject *j)
{
    PyThread_release_lock(j->lock);
}

static void Job_dealloc(JobObject *j)
{
    if (j->def)
        hl_model_destroy(j->def);
    hl_job_destroy(j->job);
    hl_diag_destroy(j->def_diag);
    hl_diag_destroy(j->first_diag);
    hl_diag_destroy(j->diag);
    if (j->lock)
        PyThread_free_lock(j->lock);
    Py_TYPE(j)->tp_free((PyObject *)j);
}

/* Job(model=None, text=None, plugins=(), limits=None, allow_plugins=False,
 * allow_paths=False, plugin_dir=None): model is the file (or, with text, the name messages
 * give the text); None and no text: a job for the registry only. The last three are the
 * job's trust (hl_job_opts.trust). */
static int Job_init(JobObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"model",         "text",        "plugins",    "limits",
                             "allow_plugins", "allow_paths", "plugin_dir", NULL};
    const char *model = NULL, *text = NULL, *plugin_dir = NULL;
    Py_ssize_t text_len = 0;
    PyObject *plugins = NULL, *limits = NULL;
    int allow_plugins = 0, allow_paths = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|zz#OOppz", kwlist, &model, &text, &text_len,
                                     &plugins, &limits, &allow_plugins, &allow_paths,
                                     &plugin_dir))
        return -1;
    if (self->job) {
        PyErr_SetString(PyExc_RuntimeError, "Job.__init__ called twice");
        return -1;
    }
    hl_job_opts o = hl_job_opts_default();
    if (!limits_from(limits, &o.limits))
        return -1;
    PyObject *ptuple = NULL;
    const char **parr = NULL;
    size_t np = 0;
    if (!str_array(plugins, "plugins", &ptuple, &parr, &np))
        return -1;
    o.model = model;
    o.model_text = text;
    o.model_text_len = (size_t)text_len;
    o.plugins = parr;
    o.nplugins = np;
    o.trust.allow_plugins = allow_plugins;
    o.trust.allow_paths = allow_paths;
    o.trust.plugin_dir = plugin_dir;
    self->lock = PyThread_allocate_lock();
    self->diag = hl_diag_create();
    self->def_diag = hl_diag_create();
    self->first_diag = hl_diag_create();
    if (!self->lock || !self->diag || !self->def_diag || !self->first_diag) {
        free(parr);
        Py_XDECREF(ptuple);
        PyErr_NoMemory();
        return -1;
    }
    self->hmf = model && !text && hl_hmf_is_hmf_path(model);
    hl_status s;
    Py_BEGIN_ALLOW_THREADS
    s = hl_job_create(&o, self->diag, &self->job);
    Py_END_ALLOW_THREADS
    free(parr);
    Py_XDECREF(ptuple);
    if (s != HL_OK) {
        raise_status(s, self->diag, 0);
        return -1;
    }
    return 0;
}

/* The definition model, loaded at the first need (the caller holds the lock). On failure
 * the error is raised and NULL returned. */
static hl_model *job_def(JobObject *j)
{
    if (j->def)
        return j->def;
    hl_diag_clear(j->def_diag);
    hl_status s;
    hl_model *m = NULL;
    Py_BEGIN_ALLOW_THREADS
    s = hl_job_load(j->job, NULL, 0, j->def_diag, &m, NULL);
    Py_END_ALLOW_THREADS
    if (s != HL_OK) {
        raise_status(s, j->def_diag, 0);
        return NULL;
    }
    if (!j->loaded_once) {
        j->loaded_once = 1;
        if (hl_diag_append(j->first_diag, j->def_diag) != HL_OK) {
            hl_model_destroy(m);
            PyErr_NoMemory();
            return NULL;
        }
    }
    j->def = m;
    return m;
}

/* Job.load(): read the model once (the definition); raises the load's errors. */
static PyObject *Job_load(JobObject *self, PyObject *noargs)
{
    (void)noargs;
    job_lock(self);
    hl_model *m = job_def(self);
    job_unlock(self);
    if (!m)
        return NULL;
    return messages_list(self->def_diag, 0);
}

/* Job.reload(): forget the definition (and the overrides applied to it); the next need
 * reads the model again. */
static PyObject *Job_reload(JobObject *self, PyObject *noargs)
{
    (void)noargs;
    job_lock(self);
    if (self->def)
        hl_model_destroy(self->def);
    self->def = NULL;
    job_unlock(self);
    Py_RETURN_NONE;
}

/* Job.check_override(name, value, where): apply it to the definition (the name is checked
 * at once, with a suggestion; the value is evaluated when a run compiles the model). */
static PyObject *Job_check_override(JobObject *self, PyObject *args)
{
    const char *name, *value, *where;
    if (!PyArg_ParseTuple(args, "sss", &name, &value, &where))
        return NULL;
    job_lock(self);
    hl_model *m = job_def(self);
    PyObject *r = NULL;
    if (m) {
        size_t from = hl_diag_count(self->def_diag);
        hl_status s = hl_model_override(m, name, value, hl_where_file(where, 0));
        if (s != HL_OK)
            raise_status(s, self->def_diag, from);
        else
            r = Py_NewRef(Py_None);
    }
    job_unlock(self);
    return r;
}

/* One system of the definition, its items appended to `out` as dicts with full names. */
static int walk_system(const hl_registry *reg, const hl_def_system *s, const char *prefix,
                       PyObject *out)
{
    for (size_t i = 0; i < s->ncomps; i++) {
        const hl_def_comp *c = s->comps[i];
        char full[1024];
        if (snprintf(full, sizeof full, "%s%s", prefix, c->name) >= (int)sizeof full) {
            PyErr_Format(PyExc_ValueError, "component name too long: %s%s", prefix, c->name);
            return 0;
        }
        PyObject *params = PyDict_New();
        for (size_t k = 0; params && k < c->nparams; k++) {
            PyObject *v = str_or_none(c->params[k].value);
            if (!v || PyDict_SetItemString(params, c->params[k].name, v) < 0) {
                Py_XDECREF(v);
                Py_CLEAR(params);
            } else {
                Py_DECREF(v);
            }
        }
        if (!params)
            return 0;
        PyObject *d = Py_BuildValue("{s:s,s:z,s:N,s:z,s:i}", "name", full, "type", c->type,
                                    "written", params, "file", c->loc.file, "line",
                                    c->loc.line);
        if (!d || PyList_Append(out, d) < 0) {
            Py_XDECREF(d);
            return 0;
        }
        Py_DECREF(d);
        if (c->sub) {
            char sub[1030];
            if (snprintf(sub, sizeof sub, "%s.", full) >= (int)sizeof sub)
                return 0; /* cannot happen: full is shorter than 1024 */
            if (!walk_system(reg, c->sub, sub, out))
                return 0;
        }
    }
    return 1;
}

/* Job.components(): every item of the definition tree, in load order, subsystems'
 * included: {"name": full name, "type": type or None (a subsystem), "written": the
 * <param> values as written, "file", "line"}. */
static PyObject *Job_components(JobObject *self, PyObject *noargs)
{
    (void)noargs;
    job_lock(self);
    hl_model *m = job_def(self);
    PyObject *out = m ? PyList_New(0) : NULL;
    if (out && !walk_system(hl_model_registry(m), hl_model_root_c(m), "", out))
        Py_CLEAR(out);
    job_unlock(self);
    return out;
}

static PyObject *port_dict(const hl_port_def *p)
{
    static const char *const dirs[] = {"power", "in", "out"};
    const hl_domain_info *di = hl_domain_get(p->domain);
    return Py_BuildValue("{s:s,s:s,s:s,s:z,s:z,s:O,s:O}", "name", p->name, "domain",
                         di ? di->name : "?", "direction", dirs[p->dir <= 2 ? p->dir : 0],
                         "unit", p->unit, "summary", p->summary, "optional",
                         (p->flags & HL_PORT_OPTIONAL) ? Py_True : Py_False, "multi",
                         (p->flags & HL_PORT_MULTI) ? Py_True : Py_False);
}

static PyObject *param_dict(const hl_param_def *p)
{
    return Py_BuildValue("{s:s,s:s,s:d,s:d,s:d,s:z,s:z,s:O,s:O,s:O}", "name", p->name, "unit",
                         p->unit ? p->unit : "", "default", p->def, "min", p->min, "max",
                         p->max, "summary", p->summary, "default_text", p->def_text, "text",
                         (p->flags & HL_PAR_TEXT) ? Py_True : Py_False, "integer",
                         (p->flags & HL_PAR_INTEGER) ? Py_True : Py_False, "input",
                         (p->flags & HL_PAR_INPUT) ? Py_True : Py_False);
}

static PyObject *port_item(const void *ctx, size_t i)
{
    return port_dict(&((const hl_type *)ctx)->ports[i]);
}

static PyObject *param_item(const void *ctx, size_t i)
{
    return param_dict(&((const hl_type *)ctx)->params[i]);
}

static PyObject *type_dict(const hl_registry *reg, const hl_type *t)
{
    static const char *const kinds[] = {"S", "C", "Q"};
    PyObject *ports = list_of((size_t)t->nports, port_item, t);
    PyObject *params = ports ? list_of((size_t)t->nparams, param_item, t) : NULL;
    if (!params) {
        Py_XDECREF(ports);
        return NULL;
    }
    return Py_BuildValue("{s:s,s:s,s:z,s:z,s:z,s:N,s:N}", "name", t->name, "kind",
                         kinds[t->kind <= 2 ? t->kind : 0], "summary", t->summary, "equations",
                         t->equations, "origin", hl_registry_origin(reg, t->name), "ports",
                         ports, "parameters", params);
}

static PyObject *registry_item(const void *ctx, size_t i)
{
    const hl_registry *reg = ctx;
    return type_dict(reg, hl_registry_at(reg, i));
}

/* Job.types(): the registry (built-in types, plug-ins), in name order, as dicts. */
static PyObject *Job_types(JobObject *self, PyObject *noargs)
{
    (void)noargs;
    job_lock(self);
    const hl_registry *reg = hl_job_registry(self->job);
    PyObject *out = list_of(hl_registry_count(reg), registry_item, reg);
    job_unlock(self);
    return out;
}

/* Job.netlist(path=None): the definition written as a netlist (hl_netlist_write): to path
 * (atomically), or returned as text. */
static PyObject *Job_netlist(JobObject *self, PyObject *args)
{
    const char *path = NULL;
    if (!PyArg_ParseTuple(args, "|z", &path))
        return NULL;
    job_lock(self);
    hl_model *m = job_def(self);
    PyObject *r = NULL;
    if (m) {
        size_t from = hl_diag_count(self->def_diag);
        char *text = NULL;
        size_t len = 0;
        hl_status s;
        Py_BEGIN_ALLOW_THREADS
        s = path ? hl_netlist_write(m, path, self->def_diag)
                 : hl_netlist_write_memory(m, &text, &len, self->def_diag);
        Py_END_ALLOW_THREADS
        if (s != HL_OK)
            raise_status(s, self->def_diag, from);
        else if (path)
            r = Py_NewRef(Py_None);
        else
            r = PyUnicode_DecodeUTF8(text, (Py_ssize_t)len, "strict");
        free(text);
    }
    job_unlock(self);
    return r;
}

/* Job.convert(value, from, to): a value between two units (hl_registry_convert). */
static PyObject *Job_convert(JobObject *self, PyObject *args)
{
    double v, out = 0.0;
    const char *from, *to;
    if (!PyArg_ParseTuple(args, "dss", &v, &from, &to))
        return NULL;
    job_lock(self);
    hl_status s = hl_registry_convert(hl_job_registry(self->job), v, from, to, &out);
    job_unlock(self);
    if (s != HL_OK) {
        hl_diag *d = hl_diag_create();
        if (!d)
            return PyErr_NoMemory();
        hl_diag_error(d, s, hl_where_none(), "cannot convert from '%s' to '%s': %s",
                      *from ? from : "1", *to ? to : "1", hl_status_text(s));
        raise_status(s, d, 0);
        hl_diag_destroy(d);
        return NULL;
    }
    return PyFloat_FromDouble(out);
}

/* ------------------------------------------------------------------------- Run ---- */

typedef struct RunObject {
    PyObject_HEAD
    JobObject *job;  /* the job the model came from (must outlive it) */
    hl_model *m;     /* NULL when the load failed */
    hl_diag *diag;   /* every message of the load, the compile and the run */
    hl_status status;
    int compiled, ran, interrupted;
    double load_s, init_s, run_s; /* wall time of each library call, s */
} RunObject;

static PyTypeObject RunType;

static void Run_dealloc(RunObject *r)
{
    if (r->m)
        hl_model_destroy(r->m);
    hl_diag_destroy(r->diag);
    Py_XDECREF(r->job);
    Py_TYPE(r)->tp_free((PyObject *)r);
}

/* The exception set now, normalised, with its traceback (NULL when none), cleared. */
static PyObject *take_exception(void)
{
    PyObject *t, *v, *tb;
    PyErr_Fetch(&t, &v, &tb);
    if (!t)
        return NULL;
    PyErr_NormalizeException(&t, &v, &tb);
    if (tb && v)
        PyException_SetTraceback(v, tb);
    Py_XDECREF(t);
    Py_XDECREF(tb);
    return v;
}

/* What the progress function needs: the thread state to take the GIL back with. */
typedef struct run_ctx {
    PyThreadState *ts;
    int interrupted;
} run_ctx;

/* Between chunks of steps, on the main thread: let Python run its signal handlers under
 * the GIL; an exception (KeyboardInterrupt) stops the run and stays set for the caller. */
static int check_signals(void *vctx, const hl_progress *p)
{
    (void)p;
    run_ctx *c = vctx;
    PyEval_RestoreThread(c->ts);
    int r = PyErr_CheckSignals();
    c->ts = PyEval_SaveThread();
    if (r < 0) {
        c->interrupted = 1;
        return 1;
    }
    return 0;
}

/* Job.run(overrides=(), stop=None, step=None, samples=None, log=None, threads=None,
 *         run=True, interruptible=True, check_only=False)
 *   -> (Run, exception or None, status name)
 * overrides: (name, value, where) triples applied after the job's. Loads a fresh model,
 * compiles it and (run=True) runs it; check_only: checks it as `hoplite check` does
 * (hl_model_check_opts), keeping nothing compiled. A load or compile failure raises; a run that fails or
 * is interrupted returns the Run (its status says which) and the exception a signal handler
 * raised (KeyboardInterrupt), which the caller decides on. */
static PyObject *Job_run(JobObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"overrides", "stop", "step", "samples", "log", "threads", "run",
                             "interruptible", "check_only", NULL};
    PyObject *overrides = NULL, *stop = Py_None, *step = Py_None, *samples = Py_None,
             *log = Py_None, *threads = Py_None;
    int do_run = 1, interruptible = 1, check_only = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOOOOOppp", kwlist, &overrides, &stop, &step,
                                     &samples, &log, &threads, &do_run, &interruptible,
                                     &check_only))
        return NULL;
    hl_job_load_opts lo = hl_job_load_opts_default();
    long nthreads = -1;
    if (!opt_double(stop, &lo.stop, &lo.has_stop) || !opt_double(step, &lo.step, &lo.has_step) ||
        !opt_long(samples, &lo.samples, &lo.has_samples) || !opt_long(threads, &nthreads, NULL))
        return NULL;
    if (lo.has_step && (!(lo.step > 0.0) || !isfinite(lo.step)))
        return PyErr_Format(PyExc_ValueError, "step: expected a time step > 0 s, got %g",
                            lo.step);
    if (lo.has_samples && lo.samples < 1)
        return PyErr_Format(PyExc_ValueError, "samples: expected a whole number >= 1, got %ld",
                            lo.samples);
    if (threads != Py_None && (nthreads < 0 || nthreads > 4096))
        return PyErr_Format(PyExc_ValueError, "threads: expected a whole number from 0 "
                            "(one per core) to 4096, got %ld", nthreads);
    PyObject *ltuple = NULL;
    const char **larr = NULL;
    size_t nl = 0;
    if (!str_array(log, "log", &ltuple, &larr, &nl))
        return NULL;
    lo.logs = larr;
    lo.nlogs = nl;
    lo.logs_where = hl_where_file("log=", 0);

    PyObject *otuple = NULL;
    hl_override *ov = NULL;
    size_t nov = 0;
    if (!overrides_from(overrides, &otuple, &ov, &nov))
        goto fail;
    lo.overrides = ov;
    lo.noverrides = nov;

    RunObject *r = PyObject_New(RunObject, &RunType);
    if (!r)
        goto fail;
    r->job = (JobObject *)Py_NewRef((PyObject *)self);
    r->m = NULL;
    r->diag = hl_diag_create();
    r->status = HL_OK;
    r->compiled = r->ran = r->interrupted = 0;
    r->load_s = r->init_s = r->run_s = 0.0;
    if (!r->diag) {
        Py_DECREF(r);
        PyErr_NoMemory();
        goto fail;
    }
    int on_main = interruptible && PyThread_get_thread_ident() == main_thread;
    job_lock(self);
    if (!job_def(self)) {
        job_unlock(self);
        Py_DECREF(r);
        goto fail;
    }
    if (hl_diag_append(r->diag, self->first_diag) != HL_OK) {
        job_unlock(self);
        Py_DECREF(r);
        PyErr_NoMemory();
        goto fail;
    }
    run_ctx ctx = {NULL, 0};
    ctx.ts = PyEval_SaveThread();
    double t0 = hl_clock_seconds();
    hl_status s = hl_job_load_with(self->job, &lo, r->diag, &r->m, NULL);
    double t1 = hl_clock_seconds();
    if (s == HL_OK) {
        hl_run_opts ro = hl_job_run_opts(self->job);
        if (nthreads >= 0)
            ro.threads = (int)nthreads;
        if (check_only) {
            s = hl_model_check_opts(r->m, &ro);
            do_run = 0;
        } else {
            s = hl_model_init(r->m, &ro);
            r->compiled = s == HL_OK;
        }
    }
    double t2 = hl_clock_seconds(), t3 = t2;
    if (s == HL_OK && do_run) {
        s = hl_job_run(r->m, on_main ? check_signals : NULL, &ctx);
        t3 = hl_clock_seconds();
        r->ran = 1;
    }
    PyEval_RestoreThread(ctx.ts);
    job_unlock(self);
    r->status = s;
    r->load_s = t1 - t0;
    r->init_s = t2 - t1;
    r->run_s = t3 - t2;
    r->interrupted = ctx.interrupted;
    PyObject *exc = NULL;
    if (ctx.interrupted)
        exc = take_exception();
    free(ov);
    Py_XDECREF(otuple);
    free(larr);
    Py_XDECREF(ltuple);
    if (s != HL_OK && !r->ran) {
        Py_XDECREF(exc);
        raise_status(s, r->diag, 0);
        Py_DECREF(r);
        return NULL;
    }
    return Py_BuildValue("(NNs)", r, exc ? exc : Py_NewRef(Py_None), hl_status_name(s));
fail:
    free(ov);
    Py_XDECREF(otuple);
    free(larr);
    Py_XDECREF(ltuple);
    return NULL;
}

/* A 1-D view of n doubles of the run's buffers, read-only, keeping the Run alive. */
static PyObject *view(RunObject *r, const double *data, size_t n)
{
    npy_intp dims[1] = {(npy_intp)n};
    if (!data || n == 0)
        return PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    PyObject *a = PyArray_SimpleNewFromData(1, dims, NPY_DOUBLE, (void *)data);
    if (!a)
        return NULL;
    PyArray_CLEARFLAGS((PyArrayObject *)a, NPY_ARRAY_WRITEABLE);
    if (PyArray_SetBaseObject((PyArrayObject *)a, Py_NewRef((PyObject *)r)) < 0) {
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

static int run_has_model(RunObject *r)
{
    if (r->m)
        return 1;
    PyErr_SetString(PyExc_RuntimeError, "the run has no model");
    return 0;
}

/* Run.time(): the logged times, s. */
static PyObject *Run_time(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    if (!run_has_model(self))
        return NULL;
    return view(self, hl_results_time(self->m), hl_results_nsamples(self->m));
}

/* Run.values(i): the samples of logged variable i (hl_results_values), SI. */
static PyObject *Run_values(RunObject *self, PyObject *arg)
{
    if (!run_has_model(self))
        return NULL;
    Py_ssize_t i = PyLong_AsSsize_t(arg);
    if (i == -1 && PyErr_Occurred())
        return NULL;
    if (i < 0 || (size_t)i >= hl_results_nvars(self->m))
        return PyErr_Format(PyExc_IndexError, "variable index %zd out of range", i);
    return view(self, hl_results_values(self->m, (size_t)i), hl_results_nsamples(self->m));
}

static PyObject *variable_item(const void *ctx, size_t i)
{
    const hl_model *m = ctx;
    return Py_BuildValue("(ss)", hl_results_name(m, i), hl_results_unit(m, i));
}

static PyObject *parameter_item(const void *ctx, size_t i)
{
    const hl_model *m = ctx;
    const char *u = hl_model_param_unit(m, i);
    return Py_BuildValue("(sdsz)", hl_model_param_name(m, i), hl_model_param_value(m, i),
                         u ? u : "", hl_model_param_text(m, i));
}

/* Run.variables(): [(name, unit)] of the logged variables, in the results' order. */
static PyObject *Run_variables(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    if (!run_has_model(self))
        return NULL;
    return list_of(hl_results_nvars(self->m), variable_item, self->m);
}

/* Run.parameters(): [(name, value SI, unit, text or None)] of the compiled model. */
static PyObject *Run_parameters(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    if (!run_has_model(self))
        return NULL;
    return list_of(hl_model_nparams(self->m), parameter_item, self->m);
}

/* Run.messages(): every message of the load, the compile and the run. */
static PyObject *Run_messages(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    return messages_list(self->diag, 0);
}

/* Run.raise_error(): raise the run's failure as the Python layer's exception. */
static PyObject *Run_raise_error(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    return raise_status(self->status, self->diag, 0);
}

/* Run.info(): a dict of what the run was: settings, steps, threads, timings. */
static PyObject *Run_info(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    if (!run_has_model(self))
        return NULL;
    const hl_sim_settings *st = hl_model_settings_c(self->m);
    return Py_BuildValue(
        "{s:s,s:d,s:d,s:d,s:l,s:l,s:l,s:d,s:i,s:O,s:O,s:s,s:d,s:d,s:d,s:d,s:n}", "model",
        hl_model_name(self->m), "start", st->start, "stop", st->stop, "step", st->step,
        "samples", st->samples, "steps_done", hl_model_steps_done(self->m), "steps_total",
        hl_model_steps_total(self->m), "time", hl_model_time(self->m), "threads",
        hl_model_threads_used(self->m), "complete",
        hl_model_complete(self->m) ? Py_True : Py_False, "interrupted",
        self->interrupted ? Py_True : Py_False, "status", hl_status_name(self->status),
        "load_s", self->load_s, "init_s", self->init_s, "run_s", self->run_s, "wall_s",
        hl_model_wall_seconds(self->m), "ncomponents",
        (Py_ssize_t)hl_model_ncomponents(self->m));
}

/* Run.hash(): hl_results_hash of the results (FNV-1a over time and values), for
 * determinism checks; reads every sample. */
static PyObject *Run_hash(RunObject *self, PyObject *noargs)
{
    (void)noargs;
    if (!run_has_model(self))
        return NULL;
    return PyLong_FromUnsignedLongLong(hl_results_hash(self->m));
}

/* Run.write(path, format): the results file the command line writes (hl_results_write:
 * "json", "csv" or "mat"), atomically; "-" is standard output. */
static PyObject *Run_write(RunObject *self, PyObject *args)
{
    const char *path, *format;
    if (!PyArg_ParseTuple(args, "ss", &path, &format))
        return NULL;
    if (!run_has_model(self))
        return NULL;
    hl_write_opts wo = {HL_RESULTS_JSON, 0, 0};
    if (strcmp(format, "csv") == 0)
        wo.format = HL_RESULTS_CSV;
    else if (strcmp(format, "mat") == 0)
        wo.format = HL_RESULTS_MAT;
    else if (strcmp(format, "json") != 0)
        return PyErr_Format(PyExc_ValueError, "format: 'json', 'csv' or 'mat', not '%s'",
                            format);
    hl_diag *d = hl_diag_create();
    if (!d)
        return PyErr_NoMemory();
    char id[HL_RUN_ID_SIZE];
    hl_results_meta meta;
    meta.settings = *hl_model_settings_c(self->m);
    meta.messages = self->diag;
    meta.run_id = hl_run_id_make(id);
    hl_status s;
    Py_BEGIN_ALLOW_THREADS
    s = hl_results_write(self->m, &meta, path, &wo, d);
    Py_END_ALLOW_THREADS
    PyObject *r = s == HL_OK ? Py_NewRef(Py_None) : raise_status(s, d, 0);
    hl_diag_destroy(d);
    return r;
}

static PyMethodDef Run_methods[] = {
    {"time", (PyCFunction)Run_time, METH_NOARGS, "logged times, s (a read-only view)"},
    {"values", (PyCFunction)Run_values, METH_O, "samples of variable i (a read-only view)"},
    {"variables", (PyCFunction)Run_variables, METH_NOARGS, "[(name, unit)]"},
    {"parameters", (PyCFunction)Run_parameters, METH_NOARGS, "[(name, value, unit, text)]"},
    {"messages", (PyCFunction)Run_messages, METH_NOARGS, "[Message]"},
    {"raise_error", (PyCFunction)Run_raise_error, METH_NOARGS, "raise the run's failure"},
    {"info", (PyCFunction)Run_info, METH_NOARGS, "settings, steps, timings"},
    {"hash", (PyCFunction)Run_hash, METH_NOARGS, "hl_results_hash"},
    {"write", (PyCFunction)Run_write, METH_VARARGS, "write(path, 'json' or 'csv')"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject RunType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hoplite._hoplite.Run",
    .tp_doc = "One model loaded from a Job, compiled and run; owns its results.",
    .tp_basicsize = sizeof(RunObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_dealloc = (destructor)Run_dealloc,
    .tp_methods = Run_methods,
};

static PyObject *Job_diagnose(JobObject *self, PyObject *args, PyObject *kw);

static PyMethodDef Job_methods[] = {
    {"load", (PyCFunction)Job_load, METH_NOARGS, "read the model (once); its messages"},
    {"reload", (PyCFunction)Job_reload, METH_NOARGS, "forget the definition"},
    {"check_override", (PyCFunction)Job_check_override, METH_VARARGS,
     "check_override(name, value, where)"},
    {"components", (PyCFunction)Job_components, METH_NOARGS, "the definition tree"},
    {"types", (PyCFunction)Job_types, METH_NOARGS, "the registry"},
    {"netlist", (PyCFunction)Job_netlist, METH_VARARGS, "netlist(path=None)"},
    {"convert", (PyCFunction)Job_convert, METH_VARARGS, "convert(value, from, to)"},
    {"diagnose", (PyCFunction)(void (*)(void))Job_diagnose, METH_VARARGS | METH_KEYWORDS,
     "diagnose(data, outdir, overrides, ...)"},
    {"run", (PyCFunction)(void (*)(void))Job_run, METH_VARARGS | METH_KEYWORDS,
     "run(overrides, stop, step, samples, log, threads, run, interruptible)"},
    {NULL, NULL, 0, NULL},
};

static PyMemberDef Job_members[] = {
    {"hmf", T_INT, offsetof(JobObject, hmf), READONLY, "the model is a Hopsan .hmf"},
    {NULL, 0, 0, 0, NULL},
};

static PyTypeObject JobType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hoplite._hoplite.Job",
    .tp_doc = "Job(model=None, text=None, plugins=(), limits=None): one hl_job.",
    .tp_basicsize = sizeof(JobObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Job_init,
    .tp_dealloc = (destructor)Job_dealloc,
    .tp_methods = Job_methods,
    .tp_members = Job_members,
};

/* --------------------------------------------------------- batch and diagnose ---- */

/* batch(plan, out_dir=None, jobs=0, timeout=0, redo_failed=False, plugins=(), limits=None)
 * -> summary path: the library's batch (hoplite/batch.h) on a plan file, its runs in worker
 * processes, with the GIL released. Raises the plan's errors; failed runs are in the
 * summary. */
static PyObject *mod_batch(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *kwlist[] = {"plan", "out_dir", "jobs", "timeout", "redo_failed", "plugins",
                             "limits", NULL};
    hl_batch_opts bo;
    memset(&bo, 0, sizeof bo);
    int jobs = 0, redo = 0;
    double timeout = 0.0;
    PyObject *plugins = NULL, *limits = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "s|zidpOO", kwlist, &bo.plan, &bo.out_dir, &jobs,
                                     &timeout, &redo, &plugins, &limits))
        return NULL;
    if (jobs < 0 || !(timeout >= 0.0))
        return PyErr_Format(PyExc_ValueError, "jobs >= 0 and timeout >= 0 s");
    if (!limits_from(limits, &bo.limits))
        return NULL;
    PyObject *ptuple = NULL;
    const char **parr = NULL;
    size_t np = 0;
    if (!str_array(plugins, "plugins", &ptuple, &parr, &np))
        return NULL;
    bo.jobs = jobs;
    bo.timeout = timeout;
    bo.redo_failed = redo;
    bo.plugins = parr;
    bo.nplugins = np;
    hl_diag *d = hl_diag_create();
    PyObject *r = NULL;
    if (!d) {
        PyErr_NoMemory();
    } else {
        hl_batch *b = NULL;
        hl_status s;
        Py_BEGIN_ALLOW_THREADS
        s = hl_batch_open(&bo, &b, d);
        if (s == HL_OK)
            s = hl_batch_execute(b, d);
        Py_END_ALLOW_THREADS
        if (s != HL_OK)
            raise_status(s, d, 0);
        else
            r = PyUnicode_FromString(hl_batch_summary_path(b));
        hl_batch_close(b);
        hl_diag_destroy(d);
    }
    free(parr);
    Py_XDECREF(ptuple);
    return r;
}

/* n doubles as a new numpy array (a copy: the figures are freed with the result). */
static PyObject *copy_array(const double *v, size_t n)
{
    npy_intp dims[1] = {(npy_intp)n};
    PyObject *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (a && n > 0)
        memcpy(PyArray_DATA((PyArrayObject *)a), v, n * sizeof *v);
    return a;
}

/* Job.diagnose(data, outdir, overrides=(), map=None, effect=None, jobs=1, seed=1,
 *              budget=None, starts=None, fit=None, rounds=None, max_delay=None,
 *              tolerance=None, no_holdout=False) -> (verdict, summary, nsims, figures)
 * The library's diagnosis (hoplite/diagnose.h) of this job's model with the overrides
 * against the measured data: the report folder written, each channel's figure data
 * returned as arrays. The GIL is released while it works. */
static PyObject *Job_diagnose(JobObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"data", "outdir", "overrides", "map", "effect", "jobs", "seed",
                             "budget", "starts", "fit", "rounds", "max_delay", "tolerance",
                             "no_holdout", NULL};
    const char *data, *outdir, *map = NULL, *effect = NULL;
    PyObject *overrides = NULL, *budget = Py_None, *starts = Py_None, *fit = Py_None,
             *rounds = Py_None, *max_delay = Py_None, *tolerance = Py_None;
    int jobs = 1, no_holdout = 0;
    unsigned long long seed = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "ss|OzziKOOOOOOp", kwlist, &data, &outdir,
                                     &overrides, &map, &effect, &jobs, &seed, &budget, &starts,
                                     &fit, &rounds, &max_delay, &tolerance, &no_holdout))
        return NULL;
    hl_dx_opts o = hl_dx_opts_default();
    o.only = effect;
    o.jobs = jobs;
    o.seed = seed;
    o.no_holdout = no_holdout;
    long n_starts = o.starts, n_fit = o.nfit, n_rounds = o.max_rounds;
    if (!opt_long(budget, &o.budget, NULL) || !opt_long(starts, &n_starts, NULL) ||
        !opt_long(fit, &n_fit, NULL) || !opt_long(rounds, &n_rounds, NULL) ||
        !opt_double(max_delay, &o.max_delay, NULL) || !opt_double(tolerance, &o.tolerance, NULL))
        return NULL;
    if (n_starts > 100 || n_fit > 1000 || n_rounds > 8)
        return PyErr_Format(PyExc_ValueError, "diagnose: starts 1..100, fit 1..1000, "
                            "rounds 1..8");
    o.starts = (int)n_starts;
    o.nfit = (int)n_fit;
    o.max_rounds = (int)n_rounds;
    if (jobs < 1 || jobs > 64 || o.budget < 4 || o.starts < 1 || o.nfit < 1 ||
        o.max_rounds < 1 || o.max_rounds > 8 || !(o.tolerance >= 0.0))
        return PyErr_Format(PyExc_ValueError, "diagnose: jobs 1..64, budget >= 4, starts >= "
                            "1, fit >= 1, rounds 1..8, tolerance >= 0");
    PyObject *otuple = NULL;
    hl_override *ov = NULL;
    size_t nov = 0;
    if (!overrides_from(overrides, &otuple, &ov, &nov))
        return NULL;
    hl_diag *d = hl_diag_create();
    if (!d) {
        free(ov);
        Py_XDECREF(otuple);
        return PyErr_NoMemory();
    }
    hl_dx_result res;
    memset(&res, 0, sizeof res);
    hl_measured *meas = NULL;
    job_lock(self);
    /* a job of its own: this job's model, plug-ins and limits with the overrides as the
     * options' (diagnose builds each of its models from the job) */
    hl_job_opts jo = *hl_job_options(self->job);
    jo.overrides = ov;
    jo.noverrides = nov;
    hl_status s;
    Py_BEGIN_ALLOW_THREADS
    s = hl_job_create(&jo, d, &o.job);
    if (s == HL_OK) {
        hl_model *first = NULL; /* the first load brings in a netlist's plug-ins */
        s = hl_job_load(o.job, NULL, 0, d, &first, NULL);
        hl_model_destroy(first);
    }
    if (s == HL_OK)
        s = hl_measured_read_with_limits(data, &jo.limits, d, &meas);
    if (s == HL_OK && map) {
        char *buf = NULL;
        size_t len = 0;
        s = hl_measured_slurp(map, hl_limit_get(&jo.limits, HL_LIMIT_MEASURED_SIZE), d, &buf,
                              &len);
        if (s == HL_OK)
            s = hl_measured_apply_map(meas, buf, len, map, d);
        free(buf);
    }
    if (s == HL_OK)
        s = hl_dx_bind(meas, &o, d);
    if (s == HL_OK)
        s = hl_dx_run(meas, &o, outdir, &res, d);
    Py_END_ALLOW_THREADS
    job_unlock(self);
    PyObject *r = NULL;
    if (s != HL_OK) {
        raise_status(s, d, 0);
    } else {
        PyObject *figs = PyList_New(0);
        for (size_t i = 0; figs && i < res.nfigures; i++) {
            const hl_dx_figure *f = &res.figures[i];
            PyObject *fd = Py_BuildValue(
                "{s:s,s:s,s:s,s:N,s:N,s:N,s:N,s:N,s:N}", "var", f->var, "unit", f->unit,
                "stem", f->stem, "time", copy_array(f->t, f->n), "measured",
                copy_array(f->measured, f->n), "before", copy_array(f->before, f->n), "after",
                copy_array(f->after, f->n), "residual_before", copy_array(f->res_before, f->n),
                "residual_after", copy_array(f->res_after, f->n));
            if (!fd || PyList_Append(figs, fd) < 0)
                Py_CLEAR(figs);
            Py_XDECREF(fd);
        }
        if (figs)
            r = Py_BuildValue("(isld N)", res.verdict, res.summary, res.nsims, res.wall, figs);
    }
    hl_dx_result_free(&res);
    hl_measured_free(meas);
    hl_job_destroy(o.job);
    hl_diag_destroy(d);
    free(ov);
    Py_XDECREF(otuple);
    return r;
}

/* --------------------------------------------------------------- module level ---- */

static PyObject *mod_version(PyObject *self, PyObject *noargs)
{
    (void)self;
    (void)noargs;
    return PyUnicode_FromString(hl_version());
}

static PyMethodDef module_methods[] = {
    {"register_errors", register_errors, METH_VARARGS,
     "register_errors({status name: class}, default class)"},
    {"version", mod_version, METH_NOARGS, "the library's version"},
    {"batch", (PyCFunction)(void (*)(void))mod_batch, METH_VARARGS | METH_KEYWORDS,
     "batch(plan, out_dir, jobs, timeout, redo_failed, plugins, limits) -> summary path"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "hoplite._hoplite",
    "The binding of libhoplite; use the hoplite package.", -1, module_methods,
    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__hoplite(void);
PyMODINIT_FUNC PyInit__hoplite(void)
{
    import_array();
    PyObject *threading = PyImport_ImportModule("threading");
    PyObject *mt = threading ? PyObject_CallMethod(threading, "main_thread", NULL) : NULL;
    PyObject *ident = mt ? PyObject_GetAttrString(mt, "ident") : NULL;
    Py_XDECREF(mt);
    Py_XDECREF(threading);
    if (!ident)
        return NULL;
    main_thread = PyLong_AsUnsignedLong(ident);
    Py_DECREF(ident);
    if (PyErr_Occurred())
        return NULL;
    if (!MessageType.tp_name && PyStructSequence_InitType2(&MessageType, &message_desc) < 0)
        return NULL;
    if (PyType_Ready(&JobType) < 0 || PyType_Ready(&RunType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (!m)
        return NULL;
    if (PyModule_AddObjectRef(m, "Job", (PyObject *)&JobType) < 0 ||
        PyModule_AddObjectRef(m, "Run", (PyObject *)&RunType) < 0 ||
        PyModule_AddObjectRef(m, "Message", (PyObject *)&MessageType) < 0 ||
        PyModule_AddIntConstant(m, "ABI_VERSION", HL_ABI_VERSION) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
