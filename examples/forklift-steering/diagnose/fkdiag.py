#!/usr/bin/python3
"""The forklift diagnosis example's two helpers (run.sh calls both; README.md shows the
result).

  fkdiag.py model SRC OUT --stop T --samples N --scenario CSV
      write the diagnosing netlist OUT: the steering circuit SRC (../model.xml) unchanged
      but for its <simulation> (stop time T s, N log samples) and the scenario played by
      its signal.table blocks (CSV, every in_* table). Paths (scenario, plug-in) are made
      absolute so that OUT may live in any folder.
  fkdiag.py check WORK [--tolerance F]
      the example's findings from WORK/truth.json (what `hoplite synth` hid) and
      WORK/report/diagnosis.json (what `hoplite diagnose` found): the named effect is the
      valve leakage on the valve it was hidden in (or among the "X or Y" alternatives), the
      fitted overlap is within F (default 0.2) of the truth when reported identifiable, and
      the cylinder-pressure gap shrinks. Prints each figure; exit 1 if one check fails.
"""
import argparse
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

# the channels whose gap is "the cylinder-pressure gap": the piston-side pressures of
# cylinder 2 (valve port A) and cylinder 1 (valve port B)
CYL_PRESSURES = ("valve.PA.p", "valve.PB.p")


def make_model(src, out, stop, samples, scenario):
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    tree = ET.parse(src, parser)
    root = tree.getroot()
    folder = os.path.dirname(os.path.abspath(src))
    sim = root.find("simulation")
    sim.set("stop", repr(stop))
    sim.set("samples", str(samples))
    for plug in root.findall("plugin"):
        plug.set("path", os.path.normpath(os.path.join(folder, plug.get("path"))))
    tables = 0
    for comp in root.findall("component"):
        if comp.get("type") != "signal.table":
            continue
        for p in comp.findall("param"):
            if p.get("name") == "file":
                p.set("value", os.path.abspath(scenario))
                tables += 1
    if tables == 0:
        sys.exit(f"{src}: no signal.table with a file parameter")
    note = ET.Comment(f" written by fkdiag.py from {os.path.abspath(src)}: stop {stop} s, "
                      f"{samples} samples, scenario {os.path.abspath(scenario)} ")
    note.tail = root.text
    root.insert(0, note)
    tmp = out + ".tmp"
    tree.write(tmp, encoding="UTF-8", xml_declaration=True)
    os.replace(tmp, out)


def report(ok, text):
    print(("ok    " if ok else "FAIL  ") + text)
    return ok


def check_patched(work, comp, fitted):
    """The patched netlist lowers both P edges' overlap of comp by the accepted change,
    relative to the model's: `valve` writes them as the expression ov_p, so the change is
    added to it, "(ov_p) + (change)"; `valve_s` has "0 mm", so the sum is written, the
    change itself."""
    root = ET.parse(os.path.join(work, "report", "patched.xml")).getroot()
    vals = {}
    for c in root.iter("component"):
        if c.get("name") == comp:
            vals = {p.get("name"): p.get("value") for p in c.findall("param")}
    got = [vals.get("x_pa"), vals.get("x_pb")]

    def change(v):
        m = re.fullmatch(r"\((.*)\) \+ \((.*)\)", v or "")
        try:
            return float(m.group(2)) if m else float(v)
        except (TypeError, ValueError):
            return None

    good = all(change(v) is not None and change(v) < 0 and
               abs(change(v) - fitted) <= 1e-9 * abs(fitted) for v in got)
    return report(good, f"patched.xml: {comp} x_pa = {got[0]}, x_pb = {got[1]} (fitted "
                  f"change {fitted:.6g} m accepted)")


def check(work, tol):
    with open(os.path.join(work, "truth.json")) as f:
        truth = json.load(f)
    with open(os.path.join(work, "report", "diagnosis.json")) as f:
        rep = json.load(f)
    key = (truth["effect"], truth["component"])
    print("summary: " + rep["summary"].strip().replace("\n", " | "))
    named = [(a["effect"], a["component"]) for a in rep["accepted"]]
    # the alternatives the data could not tell from the winner ("X or Y") count as named
    for rd in rep["rounds"]:
        named += [(c["effect"], c["component"]) for c in rd["candidates"] if c["ambiguous"]]
    ok = report(rep["verdict"] == "missing effect" and key in named,
                f"verdict '{rep['verdict']}', named {named}; hidden {key[0]} at {key[1]}")
    # the candidate of the hidden effect in the round that accepted it
    cand = None
    for rd in rep["rounds"]:
        for c in rd["candidates"]:
            if (c["effect"], c["component"]) == key and c["fitted"] and \
                    (c["accepted"] or c["ambiguous"]):
                cand = c
    if cand is None:
        ok = report(False, "no accepted fit of the hidden effect") and ok
    else:
        for name, tv in truth["parameters"].items():
            p = cand["parameters"][name]
            err = abs(p["value"] - tv) / abs(tv)
            text = (f"fitted {name} = {p['value'] * 1e3:.5f} mm +- {p['std_error'] * 1e3:.5f} "
                    f"(truth {tv * 1e3:.5f} mm, error {100 * err:.1f} %)")
            if cand["identifiable"]:
                ok = report(err <= tol, text + f", identifiable: within {100 * tol:.0f} %") and ok
            else:
                report(True, text + ", reported as not identifiable (not checked)")
    acc = [a for a in rep["accepted"] if a["effect"] == key[0]]
    if acc:
        ok = check_patched(work, acc[0]["component"], acc[0]["parameters"]["dx_p"]) and ok
    before, after = rep["gap_before_per_channel"], rep["gap_after_per_channel"]
    for ch in CYL_PRESSURES:
        ok = report(after[ch] < before[ch],
                    f"gap of {ch}: {100 * before[ch]:.2f} % -> {100 * after[ch]:.2f} % "
                    "(NRMSE, fraction of the channel's range)") and ok
    for ch in before:
        if ch not in CYL_PRESSURES:
            print(f"      gap of {ch}: {100 * before[ch]:.2f} % -> {100 * after[ch]:.2f} %")
    print(f"      {rep['simulations']} simulations, {rep['wall_seconds']:.1f} s of diagnose "
          "(wall)")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("model")
    m.add_argument("src")
    m.add_argument("out")
    m.add_argument("--stop", type=float, required=True)
    m.add_argument("--samples", type=int, required=True)
    m.add_argument("--scenario", required=True)
    c = sub.add_parser("check")
    c.add_argument("work")
    c.add_argument("--tolerance", type=float, default=0.2)
    a = ap.parse_args()
    if a.cmd == "model":
        make_model(a.src, a.out, a.stop, a.samples, a.scenario)
        return 0
    return 0 if check(a.work, a.tolerance) else 1


if __name__ == "__main__":
    sys.exit(main())
