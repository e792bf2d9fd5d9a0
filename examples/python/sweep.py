#!/usr/bin/python3
"""A parameter sweep from Python: the step response (examples/step-response) with five
orifice sizes. Each run's time constant is measured from the pressure (the time from the
step to 63.2 % of its rise) and compared with the analytic first-order value
tau = V / (beta_e * Kc), with V, beta_e and Kc read back from the run's own parameters.

Needs: the hoplite package (docs/python.md) and numpy; matplotlib for the figure
(--figure FILE), which is skipped with a note when matplotlib is not installed.

    PYTHONPATH=build/tools/python:tools/python /usr/bin/python3 examples/python/sweep.py \
        --figure sweep.png
"""
import argparse
import math
import os
import sys

import numpy as np

import hoplite

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "step-response", "model.xml")


def time_constant(r):
    """Time from the step to 63.2 % of the pressure's rise towards the supply's new level
    (signal.step: y_0 + y_A), s, interpolated linearly between samples."""
    t, p = r.time, r["gauge.out"]
    par = r.parameters
    t_step = par["command.t_step"][0]
    before = p[t <= t_step][-1]
    final = par["command.y_0"][0] + par["command.y_A"][0]
    target = before + (1.0 - math.exp(-1.0)) * (final - before)
    i = int(np.argmax((t > t_step) & (p >= target)))
    return t[i - 1] + (target - p[i - 1]) * (t[i] - t[i - 1]) / (p[i] - p[i - 1]) - t_step


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", help="write the pressures of every run to this PNG or SVG")
    ap.add_argument("--kc", type=float, nargs="+", default=[0.5e-11, 1e-11, 2e-11, 4e-11,
                                                              8e-11],
                    help="orifice conductances to sweep, m^3/(s Pa)")
    a = ap.parse_args()

    m = hoplite.load(MODEL)
    print(f"{'Kc m^3/(s Pa)':>14} {'tau run ms':>11} {'tau V/(beta Kc) ms':>19} "
          f"{'difference %':>13}")
    runs = []
    for kc in a.kc:
        m.set("kc", kc)
        r = m.run(samples=6001)          # every step logged: 0.1 ms resolution
        par = r.parameters
        tau_a = par["chamber.V"][0] / (par["chamber.beta_e"][0] * par["orifice.Kc"][0])
        tau = time_constant(r)
        runs.append((kc, r))
        print(f"{kc:14.3g} {1e3 * tau:11.3f} {1e3 * tau_a:19.3f} "
              f"{100 * (tau - tau_a) / tau_a:13.2f}")

    if a.figure:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("figure: skipped (matplotlib is not installed: apt install "
                  "python3-matplotlib)")
            return 0
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for kc, r in runs:
            ax.plot(r.time, r.get("gauge.out", "bar"), label=f"Kc = {kc:.2g}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("chamber pressure [bar]")
        ax.set_title("step response: orifice sweep")
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.figure)
        print(f"figure: {a.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
