"""Results through Python are the command line's, bit for bit: every shared Hopsan model,
the examples' base models and a forklift test run through `hoplite run -o` and through
hoplite.load().run(), compared value by value (time and every logged variable, each as
the exact double; JSON null for a NaN or Inf sample), with the same names and units; and
Results.write_json writes the command line's file (all but the wall time)."""
import glob
import json
import os
import subprocess

import numpy as np
import pytest

import hoplite
from conftest import CLI, EXAMPLES, PLUGIN, SHARED

FORKLIFT = os.path.join(EXAMPLES, "forklift-steering")
# the forklift's test 1 as examples/forklift-steering/forklift.py runs it
FK_TABLES = ["in_y3", "in_y4", "in_y7", "in_y31", "in_fn", "in_p_fn", "in_fric"]
FK_TEST1 = [(t + ".file", "scenarios/test1.csv") for t in FK_TABLES]

CASES = [("hopsan/" + os.path.basename(os.path.dirname(m)), m, [], [], None, None)
         for m in sorted(glob.glob(os.path.join(SHARED, "*", "model.hmf")))]
CASES += [
    ("step-response", os.path.join(EXAMPLES, "step-response", "model.xml"), [], [], None,
     None),
    ("telehandler", os.path.join(EXAMPLES, "telehandler", "model.xml"), [], [], None, None),
    ("forklift-test1", os.path.join(FORKLIFT, "model.xml"), FK_TEST1, [PLUGIN], 34.0,
     FORKLIFT),
]


def cli_json(model, sets, plugins, stop, cwd, out):
    cmd = [CLI, "run", model, "-o", out]
    for k, v in sets:
        cmd += ["--set", f"{k}={v}"]
    for p in plugins:
        cmd += ["--plugin", p]
    if stop is not None:
        cmd += ["--stop", repr(stop)]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return read_json(out)


def read_json(path):
    """A results file, every number a float: "-0" is the double -0.0, not the int 0."""
    with open(path) as f:
        return json.load(f, parse_int=float)


def same(a, json_values):
    """Every value of the array is the JSON's exact double (None: NaN or Inf)."""
    assert len(a) == len(json_values)
    b = np.array([np.nan if v is None else v for v in json_values], dtype=float)
    fin = np.isfinite(a)
    assert np.array_equal(fin, np.isfinite(b))
    # exact: compare the bit patterns of the finite values
    return np.array_equal(a[fin].view(np.uint64), b[fin].view(np.uint64))


@pytest.mark.parametrize("label,model,sets,plugins,stop,cwd", CASES, ids=[c[0] for c in CASES])
def test_identical(label, model, sets, plugins, stop, cwd, tmp_path, monkeypatch):
    ref = cli_json(model, sets, plugins, stop, cwd, str(tmp_path / "cli.json"))
    if cwd:
        monkeypatch.chdir(cwd)
    m = hoplite.load(model, plugins=plugins)
    for k, v in sets:
        m.set(k, v)
    r = m.run(stop=stop)
    assert r.complete and ref["simulation"]["complete"]
    assert same(r.time, ref["time"]), label + ": time"
    assert r.names == list(ref["variables"]), label + ": the logged variables"
    for name in r.names:
        assert r.units[name] == ref["variables"][name]["unit"], name
        assert same(r[name], ref["variables"][name]["values"]), f"{label}: {name}"
    # the evaluated parameters too
    for name, (value, unit) in r.parameters.items():
        p = ref["parameters"][name]
        assert p.get("value", p.get("text")) == value, name
    # the results file written from Python is the command line's
    r.write_json(tmp_path / "py.json")
    mine = read_json(tmp_path / "py.json")
    for d in (mine, ref):
        d["simulation"].pop("wall_s")
        assert len(d["simulation"].pop("run_id")) == 32  # each run has its own id
    assert mine == ref
