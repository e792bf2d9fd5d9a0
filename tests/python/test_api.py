"""The API of the package: units on set and get, parameters and components, the registry,
netlist text and Hopsan import, and every error path an exception of the hierarchy
carrying file, line, component and the command line's message lines."""
import glob
import math
import os
import subprocess

import numpy as np
import pytest

import hoplite
from conftest import CLI, EXAMPLES, ROOT, SHARED, STEP

BAD = os.path.join(ROOT, "tests", "cli", "models")


# ---------------------------------------------------------------- units, parameters ---
def test_set_units_and_get(step_model):
    m = step_model
    assert m.get("chamber.V") == pytest.approx(1e-3)           # volume = "1 L"
    m.set("chamber.V", "0.5 L")
    assert m.get("chamber.V") == 0.5e-3                          # SI, exact
    assert m.get("chamber.V", "L") == pytest.approx(0.5, rel=1e-15)
    assert m.get("chamber.V", "cm^3") == pytest.approx(500.0, rel=1e-15)
    m.set("p_supply", "120 bar")
    assert m.get("p_supply") == 120e5 and m.get("p_supply", "bar") == pytest.approx(120)
    m.set("kc", 2e-11)                                           # a float is SI
    p = m.parameters["orifice.Kc"]
    assert p.value == 2e-11 and p.unit
    assert m.parameters["chamber.V"].description and m.parameters["chamber.V"].min > 0
    assert m.overrides["p_supply"] == "120 bar"
    r = m.run()
    assert r.parameters["chamber.V"] == (0.5e-3, "m^3")
    # the run used them: the pressure settles at the 120 bar supply, 1 bar below it before
    # the step (signal.step: y_0 = 1 bar, y_A = p_supply - 1 bar); tau = V/(beta Kc) = 25 ms
    assert r.get("gauge.out", "bar")[-1] == pytest.approx(120.0, rel=1e-6)
    assert r.get("gauge.out", "bar")[-1] == pytest.approx(r["gauge.out"][-1] / 1e5)
    # a float goes through exactly (its repr reads back to the same double)
    m.set("chamber.V", (0.1 + 0.2) * 1e-3)
    assert m.get("chamber.V") == (0.1 + 0.2) * 1e-3
    m.reset("chamber.V")
    assert m.get("chamber.V") == pytest.approx(1e-3)
    m.reset()
    assert m.overrides == {} and m.get("p_supply") == 100e5


def test_results_arrays(step_model):
    r = step_model.run(samples=61, log=["gauge.out", "orifice.P2.q"])
    assert r.names == ["gauge.out", "orifice.P2.q"] and len(r) == 2
    assert r.units == {"gauge.out": "Pa", "orifice.P2.q": "m^3/s"}
    assert r.time.shape == (61,) and r.time[0] == 0.0 and r.time[-1] == pytest.approx(0.6)
    a = r["gauge.out"]
    assert a.dtype == np.float64 and not a.flags.writeable and a.base is not None
    # a view of the run's buffers: the array outlives the Results object
    del r
    assert np.all(np.isfinite(a)) and a[-1] > 90e5
    r = step_model.run()
    with pytest.raises(KeyError, match="did you mean 'gauge.out'"):
        r["gauge.outt"]
    assert "gauge.out" in r and r.complete and r.info["steps_done"] == 6000
    assert "INCOMPLETE" not in repr(r)


def test_components_and_registry(step_model):
    comps = {c.name: c for c in step_model.components}
    assert list(comps) == ["command", "supply", "orifice", "chamber", "gauge"]
    o = comps["orifice"]
    assert o.type == "hydraulic.laminar_orifice" and o.written == {"Kc": "kc"}
    assert [p.name for p in o.ports] == ["P1", "P2", "Kc"] and o.line == 19
    reg = hoplite.components()
    assert len(reg) >= 83 and reg["hydraulic.volume"].kind == "C"
    v = {p["name"]: p for p in reg["hydraulic.volume"].parameters}
    assert v["V"]["unit"] == "m^3" and v["V"]["summary"]
    assert reg["hydraulic.laminar_orifice"].origin == "built-in"


def test_text_and_netlist(step_model, tmp_path):
    text = step_model.to_netlist()
    assert text.startswith("<?xml") and "laminar_orifice" in text
    m = hoplite.load(text, name="from text")
    a, b = m.run(), step_model.run()
    assert a.hash == b.hash
    step_model.to_netlist(tmp_path / "copy.xml")
    assert hoplite.load(tmp_path / "copy.xml").run().hash == b.hash


def test_import_hmf(tmp_path):
    hmf = os.path.join(SHARED, "position-servo", "model.hmf")
    text = hoplite.import_hmf(hmf)
    out = tmp_path / "servo.xml"
    subprocess.run([CLI, "import", hmf, "-o", str(out)], check=True, capture_output=True)
    assert text == out.read_text()
    a = hoplite.load(hmf).run()
    b = hoplite.load(text).run()
    assert a.hash == b.hash


# -------------------------------------------------------------------------- errors ---
def cli_errors(model, *args):
    """The error lines `hoplite run` prints for a bad model."""
    p = subprocess.run([CLI, "run", model, "-o", os.devnull] + list(args), capture_output=True,
                       text=True, cwd=ROOT)
    assert p.returncode != 0
    return [ln for ln in p.stderr.splitlines() if ": error: " in ln]


BAD_MODELS = {
    "bad_cc": hoplite.ModelError, "bad_duplicate": hoplite.ModelError,
    "bad_malformed": hoplite.ModelError, "bad_missing_subsystem": hoplite.FileError,
    "bad_param_cycle": hoplite.ParameterError, "bad_qq": hoplite.ModelError,
    "bad_unconnected": hoplite.ModelError, "bad_undefined_param": hoplite.ParameterError,
    "bad_unit": hoplite.ParameterError, "bad_unknown_port": hoplite.ModelError,
    "bad_unknown_type": hoplite.ModelError, "bad_tank_through": hoplite.ModelError,
    "bad_unit_defined": hoplite.ParameterError, "bad_gauge": hoplite.ParameterError,
    "bad_port_input": hoplite.ModelError,
}


@pytest.mark.parametrize("name", sorted(BAD_MODELS))
def test_bad_model(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    path = os.path.join("tests", "cli", "models", name + ".xml")
    with pytest.raises(hoplite.Error) as ei:
        hoplite.load(path).run()
    e = ei.value
    assert type(e) is BAD_MODELS[name], (type(e), str(e))
    assert e.file == path and e.line > 0
    # the exception's text is the command line's error lines, word for word
    assert str(e).splitlines() == cli_errors(path)
    assert all(m.level == "error" for m in e.messages if m.formatted in str(e))


def test_bad_models_cover_the_folder():
    have = {os.path.basename(p)[:-4] for p in glob.glob(os.path.join(BAD, "bad_*.xml"))}
    assert have == set(BAD_MODELS)


def test_missing_file(tmp_path):
    with pytest.raises(hoplite.FileError) as ei:
        hoplite.load(tmp_path / "none.xml")
    assert ei.value.file == str(tmp_path / "none.xml") and "No such file" in str(ei.value)
    with pytest.raises(hoplite.FileError):
        hoplite.load(tmp_path)          # a folder is not a regular file


def test_text_errors_name_the_text():
    with pytest.raises(hoplite.ModelError) as ei:
        hoplite.load("<model name='x'>\n<component type='no.such' name='a'/>\n</model>",
                     name="my text")
    assert ei.value.file == "my text" and ei.value.line == 2
    assert "unknown component type 'no.such'" in str(ei.value)


def test_set_errors(step_model):
    with pytest.raises(hoplite.ParameterError) as ei:
        step_model.set("chamber.VV", 1)
    e = ei.value
    assert e.file == "set('chamber.VV', '1')" and e.component == "chamber"
    assert "did you mean 'V'" in str(e)
    with pytest.raises(hoplite.ParameterError, match="no parameter 'p_suply' in the model"):
        step_model.set("p_suply", "1 bar")
    step_model.set("chamber.V", "0.5 bar")     # the value is evaluated at the run
    with pytest.raises(hoplite.ParameterError) as ei:
        step_model.run()
    e = ei.value
    assert e.file == "set('chamber.V', '0.5 bar')" and e.component == "chamber"
    assert e.variable == "V" and "expected a value in m^3" in e.text
    step_model.set("chamber.V", "2*nothing")
    with pytest.raises(hoplite.ParameterError, match="undefined name 'nothing'"):
        step_model.parameters
    step_model.set("chamber.V", -1.0)
    with pytest.raises(hoplite.ParameterError) as ei:
        step_model.check()
    assert ei.value.status == "HL_ERR_RANGE"
    with pytest.raises(TypeError):
        step_model.set("chamber.V", True)
    with pytest.raises(TypeError):
        step_model.set("chamber.V", [1])
    with pytest.raises(ValueError):
        step_model.set("chamber.V", math.nan)


def test_run_argument_errors(step_model):
    with pytest.raises(hoplite.ModelError) as ei:
        step_model.run(log=["gauge.outt"])
    assert ei.value.file == "log=" and "gauge.out" in str(ei.value)
    with pytest.raises(ValueError):
        step_model.run(step=-1)
    with pytest.raises(ValueError):
        step_model.run(samples=0)
    with pytest.raises(ValueError):
        step_model.run(threads=-2)
    with pytest.raises(ValueError):
        step_model.run(interrupt="maybe")
    with pytest.raises(TypeError):
        step_model.run(log=[1])


def test_limits():
    with pytest.raises(hoplite.LimitError) as ei:
        hoplite.load(STEP, limits={"file-size": 100})
    assert ei.value.file == STEP and "file-size" in str(ei.value)
    m = hoplite.load(STEP, limits={"memory": "1KiB"})
    with pytest.raises(hoplite.Error, match="memory"):
        m.run()
    with pytest.raises(ValueError, match="did you mean 'file-size'"):
        hoplite.load(STEP, limits={"file-sise": 1})
    with pytest.raises(ValueError):
        hoplite.load(STEP, limits={"file-size": "lots"})


def test_plugin_errors(tmp_path):
    with pytest.raises(hoplite.Error) as ei:
        hoplite.load(STEP, plugins=[tmp_path / "libnone.so"])
    assert str(tmp_path / "libnone.so") in str(ei.value)


def test_trust(tmp_path):
    """The trust of the command line (docs/robustness.md, "Trust"): a data file outside the
    model's folder tree only with allow_paths, a netlist's plug-in only with allow_plugins."""
    (tmp_path / "d.csv").write_text("time,y\n0,1\n1,2\n")
    (tmp_path / "m").mkdir()
    model = tmp_path / "m" / "model.xml"
    model.write_text('<model name="t" version="1">\n'
                     '  <simulation start="0" stop="0.01" step="1e-3" samples="11"/>\n'
                     '  <component type="signal.table" name="trace">\n'
                     '    <param name="file" value="../d.csv"/>\n'
                     '    <param name="column" value="y"/>\n  </component>\n'
                     '  <log var="trace.out"/>\n</model>\n')
    with pytest.raises(hoplite.ModelError, match="outside the model's folder tree"):
        hoplite.load(model).run()
    assert hoplite.load(model, allow_paths=True).run()["trace.out"][0] == 1.0
    with_plugin = tmp_path / "m" / "p.xml"
    with_plugin.write_text('<model name="p" version="1">\n'
                           '  <plugin path="libx.so"/>\n</model>\n')
    with pytest.raises(hoplite.ModelError, match="--allow-plugins"):
        hoplite.load(with_plugin)
    with pytest.raises(hoplite.Error, match="cannot read it"):
        hoplite.load(with_plugin, allow_plugins=True)


def test_failure_midway_keeps_results(monkeypatch):
    monkeypatch.chdir(ROOT)
    path = os.path.join("tests", "cli", "models", "nan_divide.xml")
    with pytest.raises(hoplite.SimulationError) as ei:
        hoplite.load(path).run()
    e = ei.value
    assert e.file == path and e.line == 15 and e.component == "div"
    assert e.time == pytest.approx(0.05) and str(e).splitlines() == cli_errors(path)
    r = e.results
    assert not r.complete and 0 < len(r.time) < r.info["samples"]
    assert "INCOMPLETE" in repr(r)


def test_every_status_has_its_class():
    # each status of hoplite/status.h maps to an exception class (a new one must be added)
    import re
    from hoplite import errors
    with open(os.path.join(ROOT, "core", "include", "hoplite", "status.h")) as f:
        names = set(re.findall(r"X\((HL_ERR_\w+),", f.read()))
    assert names and names == set(errors.CLASSES), names ^ set(errors.CLASSES)
