"""The examples of examples/python run, and the numbers they print are right:
sweep.py's time constants against tau = V/(beta_e Kc) from the model file's values (its
figure written when matplotlib is installed, else its note), forklift_reload.py's charges
and switching pressures against the same run made by the command line and read here from
its JSON, and its oil per charge against the accumulator's gas law."""
import importlib.util
import json
import os
import re
import subprocess
import sys

import pytest

from conftest import CLI, EXAMPLES, PLUGIN

PY = os.path.join(EXAMPLES, "python")
FORKLIFT = os.path.join(EXAMPLES, "forklift-steering")
HAVE_MPL = importlib.util.find_spec("matplotlib") is not None


def run(script, *args, hide_matplotlib=False):
    path = os.path.join(PY, script)
    cmd = [sys.executable, path]
    if hide_matplotlib:  # as on a machine without it: importing it fails
        cmd = [sys.executable, "-c", "import runpy, sys; sys.modules['matplotlib'] = None; "
               f"sys.argv = sys.argv[1:]; runpy.run_path({path!r}, run_name='__main__')",
               path]
    p = subprocess.run(cmd + list(args), capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    print(p.stdout)
    return p.stdout


@pytest.mark.parametrize("mpl", [HAVE_MPL, False], ids=["as installed", "no matplotlib"])
def test_sweep(tmp_path, mpl):
    fig = tmp_path / "sweep.png"
    out = run("sweep.py", "--figure", str(fig), hide_matplotlib=not mpl)
    rows = [ln.split() for ln in out.splitlines() if re.match(r"\s*\d", ln)]
    assert len(rows) == 5
    # examples/step-response/model.xml: volume = 1 L, bulk = 1e9 Pa
    for kc, tau, tau_a, diff in ((float(x) for x in r) for r in rows):
        expect = 1e-3 / (1e9 * kc) * 1e3  # ms
        assert tau_a == pytest.approx(expect, rel=1e-6)
        # the run lags the first-order response by about half a step (0.05 ms)
        assert tau == pytest.approx(expect, rel=0.005)
        assert diff == pytest.approx(100 * (tau - tau_a) / tau_a, abs=0.01)
    if mpl:
        assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "figure: " in out
    else:
        assert not fig.exists() and "matplotlib is not installed" in out


def cli_test1(tmp_path):
    """Test 1 run by the command line, as forklift.py runs it."""
    out = str(tmp_path / "test1.json")
    cmd = [CLI, "run", "model.xml", "-o", out, "--stop", "34.0", "--plugin", PLUGIN]
    for t in ["in_y3", "in_y4", "in_y7", "in_y31", "in_fn", "in_p_fn", "in_fric"]:
        cmd += ["--set", f"{t}.file=scenarios/test1.csv"]
    subprocess.run(cmd, cwd=FORKLIFT, check=True, capture_output=True)
    with open(out) as f:
        d = json.load(f)
    return d["time"], {k: v["values"] for k, v in d["variables"].items()}


def test_forklift_reload(tmp_path):
    out = run("forklift_reload.py", "--plugin", PLUGIN)
    t, v = cli_test1(tmp_path)
    on, p = v["logic.out"], v["acc.P1.p"]
    starts = [i for i in range(1, len(on)) if on[i - 1] < 0.5 <= on[i]]
    stops = [i for i in range(1, len(on)) if on[i] < 0.5 <= on[i - 1]]
    full = sum(1 for i in starts if any(j > i for j in stops))
    assert f"{len(starts)} pump starts, {full} full charges" in out
    sp = [p[i] / 1e5 for i in starts]
    tp = [p[i] / 1e5 for i in stops]
    assert (f"pump starts at {min(sp):.1f}..{max(sp):.1f} bar, stops at "
            f"{min(tp):.1f}..{max(tp):.1f} bar") in out
    # the thesis' thresholds (README row P1) and reloads (row P2)
    assert all(abs(x - 130) <= 1.5 for x in sp) and all(abs(x - 230) <= 1.5 for x in tp)
    assert full >= 2
    law = float(re.search(r"run / law - 1 = ([-+0-9.]+) %", out).group(1))
    assert abs(law) < 2.0
    vo = v["acc.V_oil"]
    dv = [vo[next(j for j in stops if j > i)] - vo[i] for i in starts if any(j > i for j in stops)]
    assert f"oil per charge {1e3 * sum(dv) / len(dv):.4f} L" in out
