"""hoplite: the TLM simulator of fluid-power and mechatronic systems, from Python.

    import hoplite
    m = hoplite.load("examples/step-response/model.xml")
    m.set("chamber.V", "0.5 L")          # units, or a float in SI
    r = m.run(stop=0.3)
    r.time, r["gauge.out"]               # numpy arrays, SI

A thin layer over libhoplite (the extension module hoplite._hoplite); docs/python.md
describes it all.
"""

import math
import os
import pkgutil
from collections import namedtuple

# From the build tree the package spans two folders: this one (the .py files) and the
# build's (the extension module). Installed, both are in one folder.
__path__ = pkgutil.extend_path(__path__, __name__)

from . import _hoplite  # noqa: E402
from .errors import (CLASSES, Error, FileError, Interrupted, LimitError,  # noqa: E402
                     ModelError, OutOfMemory, ParameterError, SimulationError, UsageError)

__all__ = ["load", "components", "import_hmf", "batch", "diagnose", "BatchResults",
           "Figure", "Model", "Results",
           "Parameter", "Component", "Port", "ComponentType", "Message", "Error",
           "ModelError", "ParameterError", "LimitError", "FileError", "SimulationError",
           "UsageError", "OutOfMemory", "Interrupted", "version"]

_hoplite.register_errors(CLASSES, Error)

Message = _hoplite.Message


def version():
    """The library's version (``hl_version()``)."""
    return _hoplite.version()


Parameter = namedtuple("Parameter", "name value unit description min max text")
Parameter.__doc__ = """A parameter of a compiled model: ``value`` in SI (``unit``; None for
a text parameter, whose text is ``text``), the type's one-line ``description`` and allowed
range ``min``..``max`` (None for a parameter of the model's or a subsystem's
<parameters>)."""
Port = namedtuple("Port", "name domain direction unit summary optional multi")
Port.__doc__ = """A port of a component type: domain (hydraulic, mechanic, rotational,
signal), direction (power, in, out), the unit of a signal port."""
Component = namedtuple("Component", "name type ports written file line")
Component.__doc__ = """A component of a model: full name, type (None for a subsystem), its
type's ports (its parameters that are also signal inputs among them, direction "in"), the
<param> values as written, and where it was written."""
ComponentType = namedtuple("ComponentType",
                           "name kind summary ports parameters equations origin")
ComponentType.__doc__ = """A type of the registry: kind S, C or Q, ports, parameters (name,
unit, default, min, max, summary, ...), equations and their source, origin (built-in or a
plug-in's path)."""


def _looks_like_xml(s):
    return isinstance(s, str) and s.lstrip().startswith("<")


def _value_text(value):
    """An override's value as the library reads it: a number exactly (repr of a float reads
    back to the same double), a string as written ("0.5 L", "p_sys/2")."""
    if isinstance(value, bool):
        raise TypeError("a parameter value is a number or a string, not a bool")
    if isinstance(value, str):
        return value
    if isinstance(value, int):
        return str(value)
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise TypeError("a parameter value is a number or a string, not %s"
                        % type(value).__name__) from None
    if not math.isfinite(f):
        raise ValueError("a parameter value must be finite, not %r" % f)
    return repr(f)


def load(path_or_xml, plugins=(), limits=None, name=None, allow_plugins=False,
         allow_paths=False, plugin_dir=None):
    """Load a model: a netlist file, a Hopsan model (``.hmf``), or a netlist's text (a
    string starting with ``<``; ``name`` then names it in messages, and relative paths in
    it are relative to the current directory).

    plugins: component plug-ins (paths) loaded first, in order. A netlist's own <plugin>
    elements load only with allow_plugins=True or from within plugin_dir (they run native
    code); subsystem and data files outside the model's folder tree are read only with
    allow_paths=True (docs/robustness.md, "Trust"). limits: {"file-size": bytes or
    "256MiB", "memory": "4GiB", ...}, the command line's ``--limit`` names. Raises
    ModelError (and its subclasses), FileError or LimitError with the file and line of the
    first error."""
    plugins = [os.fspath(p) for p in plugins]
    trust = dict(allow_plugins=bool(allow_plugins), allow_paths=bool(allow_paths),
                 plugin_dir=os.fspath(plugin_dir) if plugin_dir is not None else None)
    if _looks_like_xml(path_or_xml):
        job = _hoplite.Job(name or "<memory>", path_or_xml, plugins, limits, **trust)
        source = None
    else:
        source = os.fspath(path_or_xml)
        job = _hoplite.Job(source, None, plugins, limits, **trust)
    m = Model(job, source)
    m._plugins, m._limits = plugins, limits
    m.load_messages = job.load()
    return m


class Model:
    """A model loaded by :func:`load`: parameters, overrides, components, runs.

    Each :meth:`run` builds a fresh model from the file with the overrides made by
    :meth:`set`, so runs are independent and repeatable. A Model is used by one thread at
    a time (calls from another thread wait); separate Models run on threads at once."""

    def __init__(self, job, source):
        self._job = job
        self.path = source
        self._overrides = {}  # name -> (value text, where), in order of set
        self._compiled = None  # Results of a compile without a run, for parameters
        self._plugins, self._limits = [], None
        self.load_messages = []

    # ------------------------------------------------------------- parameters ---
    def set(self, name, value):
        """Override a parameter by full name ("orifice.Kc", "p_sys", "load.cyl.A_1"):
        a float or int in SI, or a string as a netlist writes it, with units or an
        expression ("0.5 L", "120 bar", "p_sys/2"). The name is checked at once
        (ParameterError, with a suggestion); the value is evaluated when the model is
        next compiled (run, parameters, check), where a bad one raises ParameterError
        naming this call."""
        text = _value_text(value)
        where = "set(%r, %r)" % (name, value if isinstance(value, str) else text)
        try:
            self._job.check_override(name, text, where)
        except ModelError as e:
            if isinstance(e, ParameterError):
                raise
            raise ParameterError(e.messages, e.status) from None
        self._overrides.pop(name, None)
        self._overrides[name] = (text, where)
        self._compiled = None

    def reset(self, name=None):
        """Drop the override of one parameter (or all): the file's value again."""
        if name is None:
            self._overrides.clear()
        else:
            self._overrides.pop(name)
        # the definition holds the overrides applied to it: read it again, apply the rest
        self._job.reload()
        for k, (text, where) in self._overrides.items():
            self._job.check_override(k, text, where)
        self._compiled = None

    @property
    def overrides(self):
        """The overrides made by set, {name: value text}, in order."""
        return {k: v[0] for k, v in self._overrides.items()}

    def _override_list(self):
        return [(k, v[0], v[1]) for k, v in self._overrides.items()]

    def check(self):
        """Check the model with its overrides as ``hoplite check`` does (parameters, nodes,
        sorting, buffers; hl_model_check_opts), run nothing; raise the errors. Returns the
        messages (warnings, notes)."""
        run, _, _ = self._job.run(self._override_list(), run=False, check_only=True)
        return run.messages()

    def _compile(self):
        if self._compiled is None:
            run, _, _ = self._job.run(self._override_list(), run=False)
            self._compiled = Results(run)
        return self._compiled

    @property
    def parameters(self):
        """Every parameter of the compiled model, {full name: Parameter}: value in SI,
        unit, description and range from the component type."""
        r = self._compile()
        docs = self._param_docs()
        out = {}
        for name, value, unit, text in r._run.parameters():
            d = docs.get(name)
            out[name] = Parameter(name, None if text is not None else value,
                                  None if text is not None else unit,
                                  d["summary"] if d else None,
                                  d["min"] if d else None, d["max"] if d else None, text)
        return out

    def get(self, name, unit=None):
        """A parameter's value in SI, or in ``unit`` ("bar", "L")."""
        p = self.parameters.get(name)
        if p is None:
            import difflib
            near = difflib.get_close_matches(name, list(self.parameters), 1)
            raise KeyError("no parameter '%s'%s" % (
                name, "; did you mean '%s'?" % near[0] if near else ""))
        if p.text is not None or unit is None:
            return p.text if p.text is not None else p.value
        return self._job.convert(p.value, p.unit, unit)

    def _param_docs(self):
        types = _types_of(self._job)
        docs = {}
        for c in self._job.components():
            t = types.get(c["type"]) if c["type"] else None
            for p in (t.parameters if t else ()):
                docs[c["name"] + "." + p["name"]] = p
        return docs

    @property
    def components(self):
        """The components of the model (subsystems' included, full names), in load order,
        each with its type's ports."""
        types = _types_of(self._job)
        out = []
        for c in self._job.components():
            t = types.get(c["type"]) if c["type"] else None
            ports = [Port(**p) for p in t.ports] if t else []
            # a parameter that is also a signal input (HL_PAR_INPUT) is a port too
            ports += [Port(p["name"], "signal", "in", p["unit"], p["summary"], True, False)
                      for p in (t.parameters if t else ()) if p["input"]]
            out.append(Component(c["name"], c["type"], ports, c["written"], c["file"],
                                 c["line"]))
        return out

    def to_netlist(self, path=None):
        """The model as a hoplite netlist (the importer's output for a Hopsan model): the
        text, or written atomically to ``path``. Overrides made by set are included."""
        return self._job.netlist(None if path is None else os.fspath(path))

    # ------------------------------------------------------------------- runs ---
    def run(self, stop=None, step=None, samples=None, log=None, threads=None,
            interrupt="raise", interruptible=True):
        """Run the model with its overrides; returns :class:`Results`.

        stop, step (s) and samples (log points, first and last included) replace the
        file's; log: full variable names replacing the model's <log> list; threads: the
        kernel's worker threads (0: one per core). The GIL is released while the model
        runs. A run that fails midway raises SimulationError with ``.results`` (what was
        logged, ``complete`` False). Ctrl-C stops the run between two chunks of steps
        (about 10 ms apart): ``interrupt="raise"`` raises :class:`Interrupted` (a
        KeyboardInterrupt) with ``.results``; ``"return"`` returns those results.
        interruptible=False does not look at signals during the run."""
        if interrupt not in ("raise", "return"):
            raise ValueError("interrupt: 'raise' or 'return', not %r" % (interrupt,))
        if isinstance(log, str):
            log = [log]
        run, exc, status = self._job.run(self._override_list(), stop, step, samples, log,
                                         threads, True, interruptible)
        res = Results(run)
        if exc is not None:
            if isinstance(exc, KeyboardInterrupt):
                if interrupt == "return":
                    return res
                raise Interrupted(res) from exc
            raise exc
        if status != "HL_OK":
            try:
                run.raise_error()
            except Error as e:
                e.results = res
                raise
        return res

    def __repr__(self):
        return "<hoplite.Model %s>" % (self.path or "(text)")


class Results:
    """The results of one run: ``time`` and each logged variable as numpy arrays (SI),
    read-only views of the library's buffers (no copy; they keep the run alive).

    ``r["gauge.out"]``, ``r.names``, ``r.units``, ``r.complete``, ``r.messages``,
    ``r.info`` (settings, steps, threads, timings), ``r.to_pandas()``, ``r.plot()``,
    ``r.write_json(path)``/``write_csv`` (the command line's files)."""

    def __init__(self, run):
        self._run = run
        self._info = None
        self._vars = None
        self._index = None
        self._cache = {}
        self._time = None

    @property
    def info(self):
        """What the run was: model, start, stop, step, samples, steps_done, steps_total,
        time (reached, s), threads, complete, interrupted, status, ncomponents, and the
        wall time of each library call (load_s, init_s, run_s; wall_s: the stepping)."""
        if self._info is None:
            self._info = self._run.info()
        return self._info

    @property
    def hash(self):
        """hl_results_hash: FNV-1a over the bytes of time and every value (for
        determinism checks: equal runs, equal hashes)."""
        return self._run.hash()

    def _variables(self):
        if self._vars is None:
            self._vars = self._run.variables()
            self._index = {n: i for i, (n, _) in enumerate(self._vars)}
        return self._vars

    @property
    def time(self):
        """The logged times, s."""
        if self._time is None:
            self._time = self._run.time()
        return self._time

    @property
    def names(self):
        """The logged variables' full names, in the results' order."""
        return [n for n, _ in self._variables()]

    @property
    def units(self):
        """{name: SI unit} of the logged variables ("" for none)."""
        return dict(self._variables())

    @property
    def complete(self):
        """True when the run reached its stop time without failure."""
        return self.info["complete"]

    @property
    def messages(self):
        """Every message of the load, the compile and the run (Message)."""
        return self._run.messages()

    @property
    def parameters(self):
        """The evaluated parameters of this run, {full name: (value SI, unit)}."""
        return {n: (v if t is None else t, u) for n, v, u, t in self._run.parameters()}

    def __getitem__(self, name):
        if name == "time":
            return self.time
        a = self._cache.get(name)
        if a is None:
            self._variables()
            i = self._index.get(name)
            if i is None:
                import difflib
                near = difflib.get_close_matches(name, self.names, 1)
                raise KeyError("'%s' is not logged%s" % (
                    name, "; did you mean '%s'?" % near[0] if near else ""))
            a = self._cache[name] = self._run.values(i)
        return a

    def get(self, name, unit=None):
        """A logged variable, in SI or converted to ``unit`` ("bar", "L/min", "degC")."""
        a = self[name]
        if unit is None:
            return a
        si = self.units[name] if name != "time" else "s"
        # units are affine: y = y0 + (y1 - y0) x, from the library's converter
        y0 = _registry().convert(0.0, si, unit)
        y1 = _registry().convert(1.0, si, unit)
        return y0 + (y1 - y0) * a

    def __contains__(self, name):
        self._variables()
        return name in self._index

    def keys(self):
        return self.names

    def __len__(self):
        return len(self._variables())

    def to_pandas(self):
        """A pandas DataFrame indexed by time, one column per variable (needs pandas)."""
        import pandas
        return pandas.DataFrame({n: self[n] for n in self.names},
                                index=pandas.Index(self.time, name="time"))

    def plot(self, *names, ax=None, unit=None):
        """Plot variables (all when none named) against time with matplotlib; returns the
        axes. unit: display unit for every variable plotted."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots()
        for n in names or self.names:
            ax.plot(self.time, self.get(n, unit), label=n)
        ax.set_xlabel("time [s]")
        if unit:
            ax.set_ylabel(unit)
        ax.legend()
        return ax

    def write_json(self, path):
        """Write the results file ``hoplite run -o`` writes (atomically)."""
        self._run.write(os.fspath(path), "json")

    def write_csv(self, path):
        """Write the CSV file ``hoplite run --csv`` writes (atomically)."""
        self._run.write(os.fspath(path), "csv")

    def write_mat(self, path):
        """Write the MAT-file (version 5) ``hoplite run -o FILE.mat`` writes (atomically)."""
        self._run.write(os.fspath(path), "mat")

    def __repr__(self):
        return "<hoplite.Results %s: %d variables, %d samples%s>" % (
            self.info["model"], len(self), len(self.time),
            "" if self.complete else ", INCOMPLETE")


# ------------------------------------------------------------------ the registry ---
_registry_job = None


def _registry():
    """A job without a model: the built-in registry and its unit system."""
    global _registry_job
    if _registry_job is None:
        _registry_job = _hoplite.Job()
    return _registry_job


_types_cache = {}


def _types_of(job):
    t = _types_cache.get(id(job))
    if t is None or t[0] is not job:
        t = (job, {d["name"]: ComponentType(**d) for d in job.types()})
        _types_cache.clear()  # one entry: the last job asked
        _types_cache[id(job)] = t
    return t[1]


def components(plugins=()):
    """The registry: {type name: ComponentType} with each type's ports, parameters (unit,
    default, range, summary), equations and origin; the built-in library and the plug-ins
    given."""
    job = _hoplite.Job(None, None, [os.fspath(p) for p in plugins]) if plugins \
        else _registry()
    return {d["name"]: ComponentType(**d) for d in job.types()}


def import_hmf(path, out=None, plugins=(), limits=None):
    """Import a Hopsan model (``.hmf``) as a hoplite netlist (``hoplite import``): the
    netlist's text, or written atomically to ``out``."""
    return load(path, plugins=plugins, limits=limits).to_netlist(out)


# ------------------------------------------------------------ batch and diagnose ---
class BatchResults(list):
    """The runs of a batch, one dict each, in the plan's order: ``name``, ``group``,
    ``status`` ("ok" or "failed"), ``message``, ``wall_s``, ``results`` (the run's results
    file, None when the batch ran in a temporary folder), ``overrides`` (as the plan wrote
    them) and each metric by name. ``summary`` is the whole summary.json, ``out`` the
    output folder (None: removed)."""

    summary = None
    out = None

    def to_pandas(self):
        """A DataFrame: one row per run, the overrides and metrics as columns."""
        import pandas
        rows = []
        for r in self:
            row = {"name": r["name"], "group": r["group"], "status": r["status"],
                   "message": r["message"], "wall_s": r["wall_s"]}
            row.update(r["overrides"])
            row.update({m: r[m] for m in self.summary["metrics"]})
            rows.append(row)
        return pandas.DataFrame(rows).set_index("name")


def _plan_values(d, what):
    """Overrides as a plan writes them: numbers exactly, strings as written."""
    out = {}
    for k, v in d.items():
        if isinstance(v, str):
            out[k] = v
        else:
            _value_text(v)  # the same checks as Model.set
            out[k] = float(v) if not isinstance(v, int) else v
    return out


def batch(model, variants=None, sweep=None, metrics=(), jobs=None, out=None, stop=None,
          step=None, samples=None, log=None, timeout=None, redo_failed=False, plugins=(),
          limits=None):
    """Many runs of one model through the library's batch (docs/batch.md): worker
    processes, each run checked before any runs, resumable with ``out``.

    model: a model file, or a Model from a file (its overrides apply to every run, its
    plug-ins and limits are used). variants: {name: {parameter: value}} or the plan's list
    [{"name": ..., "set": {...}}]. sweep: one sweep or a list of them, as a plan writes
    them ({"grid": {"kc": [1e-11, 2e-11]}}, {"lhs": {...}, "samples": 8, "seed": 1}).
    metrics: the plan's metrics ({"var": "gauge.out", "stat": "max"}, ...). stop, step,
    samples, log: the plan's settings. jobs: worker processes (None: one per core).
    out: the output folder (results files, summary.json; running again skips what is
    done); None: a temporary folder, removed. Returns BatchResults (a list of dicts).
    Raises the plan's errors (every run is checked first, nothing runs if one is bad)."""
    import json
    import shutil
    import tempfile
    if isinstance(model, Model):
        if model.path is None:
            raise ValueError("batch needs a model file (this Model was loaded from text)")
        base = dict(model.overrides)
        plugins = list(model._plugins) + [os.fspath(p) for p in plugins]
        limits = limits if limits is not None else model._limits
        path = model.path
    else:
        base, path = {}, os.fspath(model)
    plan = {"model": os.path.abspath(path)}
    settings = {k: v for k, v in (("stop", stop), ("step", step), ("samples", samples))
                if v is not None}
    if log is not None:
        settings["log"] = [log] if isinstance(log, str) else list(log)
    if settings:
        plan["settings"] = settings
    if base:
        plan["set"] = _plan_values(base, "set")
    if variants:
        if isinstance(variants, dict):
            variants = [{"name": k, "set": v} for k, v in variants.items()]
        plan["variants"] = [dict(v, set=_plan_values(v.get("set", {}), "variants"))
                            for v in variants]
    if sweep:
        plan["sweeps"] = [sweep] if isinstance(sweep, dict) else list(sweep)
    if metrics:
        plan["metrics"] = list(metrics)
    tmp = tempfile.mkdtemp(prefix="hoplite-batch.")
    try:
        plan_path = os.path.join(tmp, "plan.json")
        with open(plan_path, "w") as f:
            json.dump(plan, f, indent=1)
        out_dir = os.fspath(out) if out is not None else os.path.join(tmp, "results")
        summary_path = _hoplite.batch(plan_path, out_dir, jobs or 0, timeout or 0.0,
                                      redo_failed, [os.fspath(p) for p in plugins], limits)
        with open(summary_path) as f:
            summary = json.load(f)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rows = BatchResults()
    for r in summary["runs"]:
        row = dict(r)
        metrics_of = row.pop("metrics", {}) or {}
        row.update(metrics_of)
        for m in summary["metrics"]:
            row.setdefault(m, None)
        row["results"] = (os.path.join(out_dir, r["results"])
                          if out is not None and r.get("results") else None)
        rows.append(row)
    rows.summary = summary
    rows.out = out_dir if out is not None else None
    return rows


Figure = namedtuple("Figure", "var unit stem time measured before after residual_before "
                              "residual_after")
Figure.__doc__ = """One measured channel of a diagnosis: the data, the model before and
after the accepted effects, and the residuals, on the time grid, SI (numpy arrays)."""


def diagnose(model, data, out, effect=None, map=None, jobs=1, seed=1, budget=None,
             starts=None, fit=None, rounds=None, max_delay=None, tolerance=None,
             holdout=True):
    """The library's diagnosis (docs/effects.md, ``hoplite diagnose``): which effect of the
    catalogue the model misses against the measured data (CSV), fitted and confirmed.

    model: a model file or a Model (its overrides, plug-ins, limits apply). The report goes
    to the folder ``out`` (diagnosis.json, patched.xml, plot_<variable>.csv; no PNG
    figures: draw them from ``figures``). Returns the report as a dict (diagnosis.json)
    with "verdict_code" (0 nothing significant, 1 effects found, 2 unexplained residual),
    "text" (the summary the command prints), "simulations", "wall_s" and "figures" (one
    Figure per channel)."""
    import json
    m = model if isinstance(model, Model) else load(model)
    if m.path is None:
        raise ValueError("diagnose needs a model file (this Model was loaded from text)")
    out = os.fspath(out)
    verdict, text, nsims, wall, figs = m._job.diagnose(
        os.fspath(data), out, m._override_list(), None if map is None else os.fspath(map),
        effect, jobs, seed, budget, starts, fit, rounds, max_delay, tolerance, not holdout)
    with open(os.path.join(out, "diagnosis.json")) as f:
        report = json.load(f)
    report["verdict_code"] = verdict
    report["text"] = text
    report["simulations"] = nsims
    report["wall_s"] = wall
    report["figures"] = [Figure(**fd) for fd in figs]
    return report
