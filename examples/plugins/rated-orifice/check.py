#!/usr/bin/python3
"""Check a demo.xml results file of the rated-orifice plug-in (issue 26, hoplite/tlm.h).

    check.py RESULTS.json

Everything is computed from the results' own parameters and logged variables:
  1. the plug-in's branch (rated.*) and the built-in one (builtin.*) have the same
     pressures and flows at every sample, bit for bit, and the same Ks
     (q_nom/sqrt(dp_nom) against Cq*A*sqrt(2/rho));
  2. at every sample the rated orifice's flow is q2 = Ks*sqrt(p1 - p2) (relative 1e-12);
  3. the last sample is the steady state of supply -> laminar feed -> rated orifice -> tank,
     Kc*(p_s - p1) = Ks*sqrt(p1 - p_t), solved here by bisection (relative 1e-9).
Prints the figures and exits 1 when a criterion fails.
"""
import json
import math
import sys


def check(res, out=sys.stdout):
    """Return a list of failures (empty when all criteria hold); print the figures."""
    par = {k: v["value"] for k, v in res["parameters"].items() if "value" in v}
    var = {k: v["values"] for k, v in res["variables"].items()}
    fails = []
    ks = par["rated.q_nom"] / math.sqrt(par["rated.dp_nom"])
    ks_builtin = par["builtin.Cq"] * abs(par["builtin.A"]) * math.sqrt(2.0 / par["builtin.rho"])
    if ks != ks_builtin:
        fails.append(f"the branches' Ks differ: {ks!r} and {ks_builtin!r}")
    for name in ("P1.p", "P2.p", "P2.q"):
        a, b = var["rated." + name], var["builtin." + name]
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        if diff:
            fails.append(f"rated.{name} differs from builtin.{name} at {len(diff)} samples, "
                         f"first {diff[0]}: {a[diff[0]]!r} and {b[diff[0]]!r}")
    p1, p2, q = var["rated.P1.p"], var["rated.P2.p"], var["rated.P2.q"]
    law = max(abs(q[i] - ks * math.sqrt(p1[i] - p2[i])) / max(abs(q[i]), 1e-300)
              for i in range(len(q)) if q[i] != 0.0)
    if not law <= 1e-12:
        fails.append(f"q2 = Ks*sqrt(p1 - p2) off by {law:.3g} (relative)")
    kc, ps, pt = par["feed_a.Kc"], par["supply.p"], p2[-1]
    lo, hi = pt, ps
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if kc * (ps - mid) > ks * math.sqrt(mid - pt):
            lo = mid
        else:
            hi = mid
    steady = abs(p1[-1] - mid) / mid
    if not steady <= 1e-9:
        fails.append(f"last p1 {p1[-1]:.9g} Pa, steady state {mid:.9g} Pa")
    print(f"Ks = {ks:.9g} m^3/(s*Pa^0.5) in both branches; {len(q)} samples, branches "
          f"{'identical' if not any('differs' in f for f in fails) else 'DIFFERENT'}; "
          f"law residual {law:.2g}; p1 at the end {p1[-1] / 1e5:.6f} bar "
          f"(steady state {mid / 1e5:.6f} bar, {steady:.2g}), q {q[-1] * 6e4:.3f} L/min",
          file=out)
    return fails


def main():
    with open(sys.argv[1]) as f:
        fails = check(json.load(f))
    for f in fails:
        print("FAIL:", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
