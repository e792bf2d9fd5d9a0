#!/usr/bin/python3
"""Check the pump logic's switching in a demo.xml results file (issue 5, "What it must show").

    check.py RESULTS.json [--cycles N] [--tol-bar B]

The thresholds are read from the results' own parameters (logic.p_low, logic.p_high), so
a --set on the run moves both the switching and what is checked. From the logged
acc.P1.p (Pa) and logic.out (0/1) it checks:
  1. logic.out only takes the values 0 and 1;
  2. every switch-on (0 -> 1) happens within B bar (default 1) of p_low, and every falling
     crossing of p_low by the pressure has a switch-on within B bar of p_low;
  3. every switch-off (1 -> 0) happens within B bar of p_high, and every rising crossing of
     p_high has a switch-off within B bar of p_high;
  4. at least N (default 3) full cycles: a switch-on followed by a switch-off;
  5. the pump is never on while the pressure falls between the thresholds (more than
     B bar inside them).
A switch is judged by the pressure of the samples on both sides of it. Prints the figures
and exits 1 on the first failed criterion.
"""
import argparse
import json
import sys

BAR = 1e5


def check(res, cycles_min=3, tol_bar=1.0, out=sys.stdout):
    """Return a list of failures (empty when all criteria hold); print the figures."""
    par = {k: v["value"] for k, v in res["parameters"].items() if "value" in v}
    p_low, p_high = par["logic.p_low"], par["logic.p_high"]
    tol = tol_bar * BAR
    t = res["time"]
    p = res["variables"]["acc.P1.p"]["values"]
    u = res["variables"]["logic.out"]["values"]
    fails = []
    if not res["simulation"]["complete"]:
        fails.append("the run is not complete")
    if any(v not in (0, 1) for v in u):
        fails.append("logic.out takes values other than 0 and 1")
    ons = [i for i in range(1, len(u)) if u[i - 1] == 0 and u[i] == 1]
    offs = [i for i in range(1, len(u)) if u[i - 1] == 1 and u[i] == 0]
    print(f"p_low {p_low / BAR:.3f} bar, p_high {p_high / BAR:.3f} bar; "
          f"{len(ons)} switch-ons, {len(offs)} switch-offs; "
          f"pressure {min(p) / BAR:.3f} .. {max(p) / BAR:.3f} bar", file=out)

    def near(i, level):
        return abs(p[i - 1] - level) <= tol and abs(p[i] - level) <= tol

    for what, switches, name, level in (("on ", ons, "p_low", p_low),
                                         ("off", offs, "p_high", p_high)):
        for i in switches:
            print(f"  {what} t = {t[i]:9.4f} s  p = {p[i - 1] / BAR:8.3f} -> "
                  f"{p[i] / BAR:8.3f} bar ({name} {(p[i] - level) / BAR:+.3f} bar)", file=out)
            if not near(i, level):
                fails.append(f"switch-{what.strip()} at t = {t[i]:.4f} s at "
                             f"{p[i] / BAR:.3f} bar, not within {tol_bar} bar of {name}")
    # Crossings of the thresholds by the pressure, each answered by a switch close by.
    for i in range(1, len(p)):
        if p[i - 1] >= p_low > p[i]:
            if not any(abs(j - i) <= 2 for j in ons):
                fails.append(f"the pressure fell below p_low at t = {t[i]:.4f} s without a "
                             "switch-on")
        if p[i - 1] < p_high <= p[i]:
            if not any(abs(j - i) <= 2 for j in offs):
                fails.append(f"the pressure reached p_high at t = {t[i]:.4f} s without a "
                             "switch-off")
    full = sum(1 for i in ons if any(j > i for j in offs))
    print(f"  full cycles (on, then off): {full}", file=out)
    if full < cycles_min:
        fails.append(f"{full} full cycles, expected at least {cycles_min}")
    bad = [i for i in range(1, len(p))
           if p[i] < p[i - 1] and p_low + tol < p[i] < p_high - tol and u[i] == 1]
    print(f"  samples with the pump on while the pressure falls inside the band: {len(bad)}",
          file=out)
    if bad:
        fails.append(f"the pump is on while the pressure falls between the thresholds, first "
                     f"at t = {t[bad[0]]:.4f} s ({p[bad[0]] / BAR:.3f} bar)")
    return fails


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--tol-bar", type=float, default=1.0)
    a = ap.parse_args()
    with open(a.results) as f:
        res = json.load(f)
    fails = check(res, a.cycles, a.tol_bar)
    for m in fails:
        print("FAIL:", m, file=sys.stderr)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
