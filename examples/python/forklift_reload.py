#!/usr/bin/python3
"""The forklift's accumulator reload cycle, analysed with numpy: the thesis' test 1
(examples/forklift-steering, README rows P1 and P2), the pump logic charging the 1.4 L
accumulator below 130 bar and stopping above 230 bar while the steering draws from it.

From the run: each charge (logic.out rises) and stop (it falls), the accumulator pressure
at each, the charging and discharging times, the oil the accumulator takes per charge
(acc.V_oil) and the steering's mean draw. The oil per charge is compared with the
polytropic gas law of the accumulator between the measured stop and start pressures,
V_oil(p) = V0 (1 - (p0/p)^(1/kappa)), with V0, p0 and kappa read from the model.

Needs: the hoplite package (docs/python.md), numpy, and the forklift's pump-logic plug-in
(built with hoplite: <build>/examples/plugins/libpump_logic.so).

    PYTHONPATH=build/tools/python:tools/python /usr/bin/python3 \
        examples/python/forklift_reload.py --plugin build/examples/plugins/libpump_logic.so
"""
import argparse
import os
import sys

import numpy as np

import hoplite

HERE = os.path.dirname(os.path.abspath(__file__))
FORKLIFT = os.path.normpath(os.path.join(HERE, "..", "forklift-steering"))
# the inputs of test 1 (forklift.py: the scenario's tables and stop time)
TABLES = ["in_y3", "in_y4", "in_y7", "in_y31", "in_fn", "in_p_fn", "in_fric"]
STOP = 34.0  # s
BAR = 1e5


def edges(on):
    """Indices where a 0/1 signal rises and where it falls."""
    d = np.diff((on > 0.5).astype(int))
    return np.flatnonzero(d == 1) + 1, np.flatnonzero(d == -1) + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plugin", default=os.path.join(HERE, "..", "..", "build", "examples",
                                                     "plugins", "libpump_logic.so"),
                    help="the pump-logic plug-in (default: the build folder's)")
    a = ap.parse_args()

    m = hoplite.load(os.path.join(FORKLIFT, "model.xml"), plugins=[a.plugin])
    for t in TABLES:
        m.set(t + ".file", os.path.join(FORKLIFT, "scenarios", "test1.csv"))
    r = m.run(stop=STOP, log=["acc.P1.p", "acc.V_oil", "logic.out", "pump.P2.q"])
    t, p, v, on = r.time, r["acc.P1.p"], r["acc.V_oil"], r["logic.out"]

    starts, stops = edges(on)
    # full cycles: a charge that ends within the run
    cycles = [(i, stops[stops > i][0]) for i in starts if np.any(stops > i)]
    print(f"test 1: {STOP:.0f} s, {len(t)} samples, {len(starts)} pump starts, "
          f"{len(cycles)} full charges")
    print(f"pump starts at {p[starts].min() / BAR:.1f}..{p[starts].max() / BAR:.1f} bar, "
          f"stops at {p[stops].min() / BAR:.1f}..{p[stops].max() / BAR:.1f} bar")

    charge = np.array([t[j] - t[i] for i, j in cycles])
    dv = np.array([v[j] - v[i] for i, j in cycles])
    # discharging: from a stop to the next start
    dis = np.array([t[starts[starts > j][0]] - t[j] for j in stops if np.any(starts > j)])
    print(f"charging {charge.mean():.2f} s on average ({charge.min():.2f}..{charge.max():.2f}),"
          f" discharging {dis.mean():.2f} s ({dis.min():.2f}..{dis.max():.2f})")
    print(f"oil per charge {1e3 * dv.mean():.4f} L ({1e3 * dv.min():.4f}.."
          f"{1e3 * dv.max():.4f})")

    # the gas law between the pressures the run switched at
    V0, p0, kappa = m.get("V_acc"), m.get("p0_acc"), m.get("kappa_acc")

    def v_oil(pp):
        return V0 * (1.0 - (p0 / pp) ** (1.0 / kappa))
    law = np.array([v_oil(p[j]) - v_oil(p[i]) for i, j in cycles])
    print(f"gas law V0 (1 - (p0/p)^(1/kappa)) between those pressures: "
          f"{1e3 * law.mean():.4f} L per charge; run / law - 1 = "
          f"{100 * (dv.mean() / law.mean() - 1):+.2f} %")

    # the steering's draw while the pump is off: the fall of the oil volume
    off = on < 0.5
    dt = np.diff(t)
    draw = -np.sum(np.diff(v)[off[1:]]) / np.sum(dt[off[1:]])
    print(f"steering draw with the pump off: {draw * 6e4:.3f} L/min on average")
    print(f"pump flow while charging: {np.mean(r['pump.P2.q'][on > 0.5]) * 6e4:.2f} L/min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
