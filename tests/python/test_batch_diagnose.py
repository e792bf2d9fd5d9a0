"""hoplite.batch and hoplite.diagnose are the library's batch and diagnosis: the step
response's plan (examples/step-response/sweep.json) given as Python arguments gives the
runs, overrides and metrics `hoplite batch` gives for the file; a bad plan raises before
anything runs; the forklift-style diagnosis of tests/diagnose's valve model writes the
report `hoplite diagnose` writes, and returns each channel's figure data."""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import hoplite
from conftest import CLI, EXAMPLES, ROOT

STEP_DIR = os.path.join(EXAMPLES, "step-response")


def test_batch_as_the_command(tmp_path):
    for f in ("model.xml", "sweep.json"):
        shutil.copy(os.path.join(STEP_DIR, f), tmp_path)
    subprocess.run([CLI, "batch", str(tmp_path / "sweep.json"), "--jobs", "2"], check=True,
                   capture_output=True)
    with open(tmp_path / "sweep-results" / "summary.json") as f:
        ref = json.load(f)
    with open(tmp_path / "sweep.json") as f:
        plan = json.load(f)
    rows = hoplite.batch(tmp_path / "model.xml", variants=plan["variants"],
                         sweep=plan["sweeps"], metrics=plan["metrics"], jobs=2,
                         out=tmp_path / "py", **plan["settings"])
    assert rows.summary["passed"] == ref["passed"] == 16
    assert [r["name"] for r in rows] == [r["name"] for r in ref["runs"]]
    for mine, theirs in zip(rows, ref["runs"]):
        assert mine["overrides"] == theirs["overrides"]
        for k, v in theirs["metrics"].items():
            assert mine[k] == v, (mine["name"], k)
        assert os.path.isfile(mine["results"])
    # grid-1: V = 0.5 L, Kc = 1e-11, tau = 0.05 s: the step at 0.05 s plus one tau
    assert rows[2]["name"] == "grid-1" and rows[2]["t63"] == pytest.approx(0.1, rel=1e-3)
    # a Model's overrides apply to every run; the temporary folder is removed
    m = hoplite.load(tmp_path / "model.xml")
    m.set("volume", "0.5 L")
    rows = hoplite.batch(m, variants={"a": {"kc": 1e-11}}, metrics=plan["metrics"][:1])
    assert rows.out is None and rows[0]["results"] is None
    assert rows[0]["overrides"] == {"volume": "0.5 L", "kc": 1e-11} or \
        rows[0]["overrides"] == {"volume": "0.5 L", "kc": "1e-11"}
    assert rows[0]["t63"] == pytest.approx(0.1, rel=1e-3)


def test_batch_bad_plan(tmp_path):
    with pytest.raises(hoplite.ModelError) as ei:
        hoplite.batch(os.path.join(STEP_DIR, "model.xml"), variants={"a": {"kcx": 1}},
                      out=tmp_path / "never")
    assert "run 'a'" in str(ei.value) and "'kcx'" in str(ei.value)
    assert not (tmp_path / "never").exists()


def test_diagnose_as_the_command(tmp_path):
    model = os.path.join(ROOT, "tests", "diagnose", "models", "vcm.xml")
    data = tmp_path / "vcm.csv"
    subprocess.run([CLI, "synth", model, "-o", str(data), "--effect", "valve_leakage",
                    "--seed", "1"], check=True, capture_output=True)
    args = ["--jobs", "2", "--effect", "valve_leakage"]
    p = subprocess.run([CLI, "diagnose", model, str(data), "-o", str(tmp_path / "cli")] + args,
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    r = hoplite.diagnose(model, data, tmp_path / "py", jobs=2, effect="valve_leakage")
    with open(tmp_path / "cli" / "diagnosis.json") as f:
        ref = json.load(f)
    with open(tmp_path / "py" / "diagnosis.json") as f:
        mine = json.load(f)
    for d in (ref, mine):
        d.pop("wall_seconds")
        # the summary's last line ends with the wall time: "(63 simulations, 1.4 s)"
        d["summary"] = d["summary"].rsplit(",", 1)[0]
    assert mine == ref
    assert r["verdict_code"] == 1 and r["accepted"] == ref["accepted"]
    assert r["text"].splitlines()[0] == p.stdout.splitlines()[0]
    assert len(r["figures"]) == len(ref["channels"]) == 4
    f = r["figures"][0]
    assert len(f.time) == len(f.measured) == len(f.after) > 100
    # the report's plot CSV holds the figure's samples (its rows with data)
    csv = np.genfromtxt(tmp_path / "py" / (f.stem + ".csv"), delimiter=",", skip_header=2)
    assert 0 < len(csv) <= len(f.time)
    assert np.all(np.isin(np.round(csv[:, 0], 9), np.round(f.time, 9)))
    with pytest.raises(hoplite.Error) as ei:
        hoplite.diagnose(model, tmp_path / "none.csv", tmp_path / "x")
    assert ei.value.file == str(tmp_path / "none.csv")
